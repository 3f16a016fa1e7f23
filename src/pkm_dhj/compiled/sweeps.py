"""A sweep's warm-started batches on the compiled path: a kernel call solves a batch, one evaluates it.

``workspace._Sweeper`` solves each batch of a sweep from a prediction, redoes
by continuation the poses that failed or jumped, evaluates J_pa and stores
kappa, the singular values, the status, the residual, the joints and the pose
of every cell.  On the numpy path each of those steps is a batched array
operation with its result objects (``SolveResult``, ``DhjBatch``); here the
task coordinates and the solve are one kernel call, the evaluation another
(:func:`pkm_dhj.compiled.evaluate_arrays`) and the stores a third
(:func:`store_cells`), with the tests between them on the arrays.  The
decisions are the sweeper's, in the same order: the same poses are redone, in
the same way, and the values are the numpy path's to rounding
(``tests/test_compiled.py``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from ..solve import REFINE
from . import _arrays, _float64, _outputs, _system_cache, _write_back, evaluate_arrays
from .linalg import KERNEL, unowned

if TYPE_CHECKING:
    from ..poses import PoseState, SolveResult
    from ..workspace import _Sweeper

OK, UNREACHABLE, JOINT_LIMIT = 0, 1, 6  # status codes (analysis.STATUS)


class WarmBatches:
    """The compiled solve-and-evaluate of a sweeper's warm-started batches (see the module docstring)."""

    def __init__(self, sweeper: _Sweeper, cache: dict, jump_limit: float):
        from ..analysis import STATUS

        self.sweeper = sweeper
        self.cache = cache
        self.jump_limit = float(jump_limit)
        sys = sweeper.sys
        self.free = np.ascontiguousarray(sys.free_dofs, np.intp)
        self.clamp = np.ascontiguousarray(sys.clamp[: len(self.free)], float)
        self.stall_tol = float(sys.stall_tol)
        self._last: tuple | None = None
        assert STATUS[UNREACHABLE] == "unreachable" and STATUS[JOINT_LIMIT] == "joint-limit"

    def solve(
        self, cells: np.ndarray, guess: PoseState, cold: np.ndarray, carry: np.ndarray
    ) -> tuple[PoseState, np.ndarray]:
        """``_Sweeper._solve`` of a batch predicted by ``guess`` (the caller's own arrays, solved in place):
        stores the cells' results in the sweeper; returns the solved poses and which are valid starts.

        ``carry`` (n,): the cells that follow the previous one along a grid line (its prediction error is
        carried over, :func:`pkm_dhj.compiled.pose.continuation`).
        """
        from .pose import continuation

        sw = self.sweeper
        sys = sw.sys
        values = _float64(sw.task_values(cells))
        n = len(cells)
        arrays = _arrays(guess)
        predicted = arrays[0][:, self.free]
        out = self._outputs(n)
        # the targets set, then Newton to the sweep's tolerance (``PoseSystem.set_task`` and ``PoseSystem.solve``
        # in one kernel call), each pose's prediction moved by its line neighbour's prediction error
        tol = float(sw.tol)
        carried = carry & ~cold  # (neither the cell nor the one before it cold)
        carried[1:] &= ~cold[:-1]
        zero = np.zeros_like(values)  # (one continuation step of length zero: Newton from the predictions)
        continuation(self.cache["tables"], arrays, values, zero, 1, tol, tol, self.stall_tol, REFINE, carried, out)
        fk, residual, done = out[:3], out[3], out[5]
        violation, redo, code = np.empty(n, np.intp), np.empty(n, np.bool_), np.empty(n, np.int8)
        low, high = sys.limit_bounds()
        bounds = (_float64(low), _float64(high), self.jump_limit)
        warm_checks(arrays[0], predicted, self.free, self.clamp, bounds, cold, done, (violation, redo, code))
        # continuation from q = 0 where there was no neighbour to start from, where Newton failed, or where it
        # jumped far from the prediction (it may have left the working mode)
        if redo.any():
            idx = np.flatnonzero(redo)
            self._put(idx, arrays, fk, residual, done, violation, sys.solve_from_reference(values[idx], tol))
            code[idx] = np.where(done[idx], np.int8(OK), np.int8(UNREACHABLE))
            code[idx[(violation[idx] >= 0) & done[idx]]] = JOINT_LIMIT
        mech, spec = sw.mech, sw.spec
        theta, R, p, angles = arrays
        outputs = evaluate_arrays(mech, spec, fk, (R, p, angles), code, False)
        assert outputs is not None  # (checked when the batches were set up)
        _, sv, kappa, mode, _ = outputs
        if sw.mode >= 0:  # cells found in another working mode: redone from the reference; still other: mode-change
            other = np.flatnonzero((code == 0) & (mode >= 0) & (mode != sw.mode))
            if other.size:
                from ..analysis import evaluate

                again = sys.solve_from_reference(values[other], tol)
                self._put(other, arrays, fk, residual, done, violation, again)
                batch = evaluate(mech, spec, again, want_J_pa=False, reference_mode=sw.mode)
                kappa[other], sv[other], code[other] = batch.kappa, batch.singular_values, batch.code
        _write_back(guess, arrays)
        batch_values = (kappa, sv, code, residual, done, theta, p, angles)
        store_cells(cells, batch_values, (sw.kappa, sw.sv, sw.status, sw.residual, sw.joints, sw.pose))
        return guess, done.copy()

    def _outputs(self, n: int) -> tuple:
        """The solve kernel's outputs for a batch of n poses: leading slices of arrays kept for the largest batch
        so far (fresh arrays of several megabytes per batch cost a page fault per page written)."""
        if self._last is None or len(self._last[3]) < n:
            self._last = _outputs(self.cache, n)
        return tuple(a[:n] for a in self._last)

    @staticmethod
    def _put(idx, arrays, fk, residual, done, violation, solved: SolveResult) -> None:
        """Write poses solved elsewhere (by continuation from q = 0) into the batch's arrays at ``idx``."""
        state = solved.state
        for target, source in zip(arrays, (state.theta, state.R, state.p, state.angles)):
            target[idx] = source
        for target, source in zip(fk, (solved.placements.R, solved.placements.p, solved.placements.axis)):
            target[idx] = source
        residual[idx] = solved.residual
        done[idx] = solved.converged
        violation[idx] = -1 if solved.limit_violation is None else solved.limit_violation


def warm_batches(sweeper: _Sweeper, jump_limit: float) -> WarmBatches | None:
    """The compiled warm batches of a sweeper (the compiled path on), or None where the kernels do not cover its
    model (numpy path)."""
    cache = _system_cache(sweeper.sys)
    if cache is None or sweeper.sys.mode != "inverse":
        return None
    njoints = cache["njoints"]
    fk = np.empty((0, njoints, 3, 3)), np.empty((0, njoints, 3)), np.empty((0, njoints, 3))
    poses = np.empty((0, 3, 3)), np.empty((0, 3)), np.empty((0, 3))
    if evaluate_arrays(sweeper.mech, sweeper.spec, fk, poses, np.zeros(0, np.int8), False) is None:
        return None  # a derivation or method the numpy path refuses, with its message
    return WarmBatches(sweeper, cache, jump_limit)


@njit(**KERNEL)
def store_cells(cells, batch, sweep) -> None:
    """Store a batch's results in the sweep's arrays at its flat cell indices (the joints and pose of converged
    cells only; the others keep their NaN).

    ``batch``: kappa, singular values, status, residual, converged, joints, p and angles of the batch's poses;
    ``sweep``: the sweep's kappa, singular values, status, residual, joints and pose (x, y, z, angles).
    """
    kappa, sv, code, residual, done, theta, p, angles = unowned(batch)
    out_kappa, out_sv, out_status, out_residual, out_joints, out_pose = unowned(sweep)
    for i in range(cells.shape[0]):
        c = cells[i]
        out_kappa[c] = kappa[i]
        for k in range(sv.shape[1]):
            out_sv[c, k] = sv[i, k]
        out_status[c] = code[i]
        out_residual[c] = residual[i]
        if done[i]:
            for k in range(theta.shape[1]):
                out_joints[c, k] = theta[i, k]
            for k in range(3):
                out_pose[c, k] = p[i, k]
                out_pose[c, 3 + k] = angles[i, k]


@njit(**KERNEL)
def warm_checks(theta, predicted, free, clamp, bounds, cold, done, checks) -> None:
    """The tests of a solved warm batch (``workspace._Sweeper._solve``'s, pose by pose).

    ``theta`` (n, ndof): the solved joints; ``predicted`` (n, nfree): the free joints as predicted; ``bounds``:
    the widened joint limits (low, high) (``PoseSystem.limit_bounds``) and the jump limit; ``cold``, ``done``
    (n,): poses without a prediction, converged poses.  Writes ``checks``: ``violation``, the first joint
    outside its bounds or -1 (``PoseSystem.limit_violations``); ``redo``, cold, not converged, or a free
    joint moved by more than the jump limit times its Newton step limit ``clamp`` (the largest such move is
    NaN, and no jump, where one is NaN, as numpy's max); ``code``, the status so far (ok, unreachable,
    joint-limit).
    """
    low, high, jump_limit = bounds
    violation, redo, code = checks
    for i in range(theta.shape[0]):
        first = -1
        for d in range(theta.shape[1]):
            if theta[i, d] < low[d] or theta[i, d] > high[d]:
                first = d
                break
        violation[i] = first
        jump, finite = 0.0, True
        for k in range(free.shape[0]):
            x = abs(theta[i, free[k]] - predicted[i, k]) / clamp[k]
            if x != x:
                finite = False
            elif x > jump:
                jump = x
        redo[i] = cold[i] or not done[i] or (finite and jump > jump_limit)
        code[i] = (JOINT_LIMIT if first >= 0 else OK) if done[i] else UNREACHABLE
