"""A sweep's warm-started batches on the compiled path: a kernel call solves a batch, one evaluates it.

``workspace._Sweeper`` solves each batch of a sweep from a prediction, redoes
by continuation from q = 0 the poses that failed, jumped, or ended past a joint limit, in another working
mode or at a singular pose (no mode code to check their branch by), evaluates J_pa and stores
kappa, the singular values, the status, the residual, the joints and the pose
of every cell.  On the numpy path each of those steps is a batched array
operation with its result objects (``SolveResult``, ``DhjBatch``); here the
task coordinates and the solve are one kernel call, the evaluation another
(:func:`pkm_dhj.compiled.evaluate_arrays`) and the stores a third
(:func:`store_cells`), with the tests between them on the arrays.  The
decisions are the sweeper's, in the same order: the same poses are redone, in
the same way, and the values are the numpy path's to rounding
(``tests/test_compiled.py``).  A grid's first line, which the numpy path solves
from q = 0 cell by cell, is walked along (:meth:`WarmBatches.walk`, where the
joints' limits allow, :func:`walkable`): each cell from its neighbour, from q = 0
where the walk cannot vouch for its branch (a cell that failed, jumped, or ended
past a joint limit, which has no mode code), and the mode of every walked cell
checked as a predicted cell's.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from ..paths import retry_mode_changes
from ..poses import PoseState
from ..solve import REFINE
from ..workspace import AGAIN_CODES
from . import _arrays, _float64, _outputs, _system_cache, _write_back, evaluate_arrays, evaluation_outputs
from .linalg import KERNEL, rodrigues, unowned
from .pose import CONTINUES, FIRST_START, NO_CARRY, NO_CARRY_START, STARTS, continuation, walk

if TYPE_CHECKING:
    from ..poses import SolveResult
    from ..workspace import _Sweeper

OK, UNREACHABLE, JOINT_LIMIT, MODE_CHANGE = 0, 1, 6, 7  # status codes (analysis.STATUS)
# the extrapolation's polynomials round as ``workspace._extrapolate``'s numpy operations do: no fused multiply-adds
# (a local rotation's predicted R agrees with numpy's, through BLAS and SciPy, to rounding only)
ROUNDED_AS_NUMPY = {**KERNEL, "fastmath": False}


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
        low, high = sys.limit_bounds()  # (the sweep's limits: fixed while it runs)
        self.bounds = (_float64(low), _float64(high), self.jump_limit)
        self.walks = walkable(sys, low, high)
        self._kept: dict[str, tuple] = {}  # (_leading)
        assert STATUS[UNREACHABLE] == "unreachable" and STATUS[JOINT_LIMIT] == "joint-limit"
        assert STATUS[MODE_CHANGE] == "mode-change"

    def solve(
        self, cells: np.ndarray, guess: PoseState, cold: np.ndarray, carry: np.ndarray
    ) -> tuple[PoseState, np.ndarray]:
        """``_Sweeper._solve`` of a batch predicted by ``guess`` (the caller's own arrays, solved in place):
        stores the cells' results in the sweeper; returns the solved poses and which are valid starts.

        ``carry`` (n,): how each cell takes its neighbours' prediction errors (:meth:`carry_codes`; a cold
        cell takes none and passes none on, :func:`pkm_dhj.compiled.pose.continuation`).
        """
        sw = self.sweeper
        sys = sw.sys
        values = _float64(sw.task_values(cells))
        n = len(cells)
        arrays = _arrays(guess)
        predicted = np.ascontiguousarray(arrays[0][:, self.free])  # (see walk)
        out = self._outputs(n)
        # the targets set, then Newton to the sweep's tolerance (``PoseSystem.set_task`` and ``PoseSystem.solve``
        # in one kernel call), each pose's prediction moved by its line neighbour's prediction error
        tol = float(sw.tol)
        carried = np.zeros(0, np.int8)
        if carry is not None:  # (a cold cell takes no error and passes none on)
            carried = np.where(cold, np.where(carry == CONTINUES, np.int8(NO_CARRY), np.int8(NO_CARRY_START)), carry)
        # (one continuation step of length zero: Newton from the predictions)
        (zero,) = self._leading("zero step", n, lambda m: (np.zeros((m, values.shape[1])),))
        continuation(self.cache["tables"], arrays, values, zero, 1, tol, tol, self.stall_tol, REFINE, carried, out)
        fk, residual, done = out[:3], out[3], out[5]
        violation, redo, code = np.empty(n, np.intp), np.empty(n, np.bool_), np.empty(n, np.int8)
        warm_checks(arrays[0], predicted, self.free, self.clamp, self.bounds, cold, done, (violation, redo, code))
        # continuation from q = 0 where there was no neighbour to start from, where Newton failed, where it
        # jumped far from the prediction (it may have left the working mode), or where it ended past a joint limit
        if redo.any():
            idx = np.flatnonzero(redo)
            self._put(idx, arrays, fk, residual, done, violation, sys.solve_from_reference(values[idx], tol))
            code[idx] = np.where(done[idx], np.int8(OK), np.int8(UNREACHABLE))
            code[idx[(violation[idx] >= 0) & done[idx]]] = JOINT_LIMIT
        return self._finish(cells, values, guess, arrays, out, violation, code, redo)

    @staticmethod
    def carry_codes(n: int, lines: tuple[int, int]) -> np.ndarray:
        """How each of ``n`` cells in C order, on grid lines of ``lines[0]`` cells, ``lines[1]`` lines to a plane,
        takes its neighbours' prediction errors (:func:`pkm_dhj.compiled.pose.continuation`): a line's next cell
        from the cells before it (``CONTINUES``), a line's first cell from the previous line's first where both
        lines are of one plane (``STARTS``), the first line of a plane from none (``FIRST_START``)."""
        line, plane = max(int(lines[0]), 1), max(int(lines[1]), 1)
        position = np.arange(n)
        codes = np.full(n, np.int8(CONTINUES))
        starts = position % line == 0
        codes[starts] = np.where((position[starts] // line) % plane == 0, np.int8(FIRST_START), np.int8(STARTS))
        return codes

    def walk(self, cells: np.ndarray) -> tuple[PoseState, np.ndarray]:
        """``_Sweeper._solve`` of a sweep's first line (no earlier slice to predict it from): its first pose
        from q = 0, the others each from the one before it (:func:`pkm_dhj.compiled.pose.walk`), a pose the
        walk stops at (not converged, jumped, or outside the joint limits) from q = 0, the walk going on after
        it from a pose within the limits (after a run of such poses, solved from q = 0 in batches of 1, 2, 4,
        ... poses, from the last of a batch).  Stores the cells' results in the sweeper; returns the solved
        poses and which are valid starts.

        Continuation from q = 0 walks each pose from the reference, in steps of up to 30 deg: tens of Newton
        solves where a step from the neighbour along the line takes one.  Working modes are checked as for
        predicted poses (:meth:`_finish`).
        """
        sw = self.sweeper
        sys = sw.sys
        cells = np.ascontiguousarray(cells)  # (a line of a transposed grid is a strided view)
        values = _float64(sw.task_values(cells))
        n = len(cells)
        tol = float(sw.tol)
        state = sys.reference_state(n)
        arrays = _arrays(state)
        out = self._outputs(n)
        fk, residual, done = out[:3], out[3], out[5]
        violation, redo, code = np.empty(n, np.intp), np.empty(n, np.bool_), np.empty(n, np.int8)
        from_reference = np.zeros(n, np.bool_)
        at, block = 0, 1
        while at < n:
            idx = np.arange(at, min(n, at + block))
            self._put(idx, arrays, fk, residual, done, violation, sys.solve_from_reference(values[idx], tol))
            from_reference[idx] = True
            last = int(idx[-1])
            # no walk from a pose not solved, or outside the joint limits (no mode code to check the branch
            # by): the next ones from q = 0 too, in twice as many at a time (a run of failing cells in few calls)
            if last + 1 == n or not done[last] or violation[last] >= 0:
                at, block = last + 1, 2 * block
                continue
            tols = (tol, self.stall_tol, REFINE)
            at = walk(self.cache["tables"], arrays, values, last + 1, tols, self.jump_limit, self.bounds[:2], out)
            block = 1
        # (every pose is solved: the checks' joint limits and statuses only, no pose redone)
        theta = arrays[0]
        predicted = np.ascontiguousarray(theta[:, self.free])  # (numpy may lay out a column selection in F order)
        warm_checks(
            theta, predicted, self.free, self.clamp, self.bounds, np.zeros(n, np.bool_), done, (violation, redo, code)
        )
        return self._finish(cells, values, state, arrays, out, violation, code, from_reference)

    def _finish(
        self, cells, values, guess, arrays, out, violation, code, from_reference
    ) -> tuple[PoseState, np.ndarray]:
        """Evaluate a solved batch (``arrays``, ``out``: the solve kernel's), redo by continuation from q = 0 the
        poses found in another working mode or singular but for those solved from q = 0 already
        (``from_reference``), store the cells' results; returns the poses (``guess``, written back) and which are
        valid starts."""
        sw = self.sweeper
        sys = sw.sys
        tol = float(sw.tol)
        fk, residual, done = out[:3], out[3], out[5]
        n = len(cells)
        mech, spec = sw.mech, sw.spec
        theta, R, p, angles = arrays
        # cells found in another working mode (flagged mode-change by the kernel), or singular (no mode code to
        # check the branch by): redone from the reference; still in another mode: mode-change
        ref = sw.mode if sw.mode >= 0 else None
        outputs = evaluate_arrays(mech, spec, fk, (R, p, angles), code, False, None, ref, self._evaluation_outputs(n))
        assert outputs is not None  # (checked when the batches were set up)
        _, sv, kappa, _, _ = outputs
        other = np.flatnonzero(np.isin(code, AGAIN_CODES) & ~from_reference)
        if other.size:
            from ..analysis import evaluate

            again = sys.solve_from_reference(values[other], tol)
            self._put(other, arrays, fk, residual, done, violation, again)
            batch = evaluate(mech, spec, again, want_J_pa=False, reference_mode=ref)
            kappa[other], sv[other], code[other] = batch.kappa, batch.singular_values, batch.code
        # still in another mode: the paths moving one coordinate at a time (workspace._Sweeper._evaluate's)
        retried = retry_mode_changes(mech, spec, lambda k: values[k], tol, ref, code)
        if retried is not None:
            idx, solved, batch = retried
            self._put(idx, arrays, fk, residual, done, violation, solved)
            kappa[idx], sv[idx], code[idx] = batch.kappa, batch.singular_values, batch.code
        _write_back(guess, arrays)
        batch_values = (kappa, sv, code, residual, done, theta, p, angles)
        store_cells(cells, batch_values, (sw.kappa, sw.sv, sw.status, sw.residual, sw.joints, sw.pose))
        return guess, done.copy()

    def _leading(self, key: str, n: int, make) -> tuple:
        """Leading slices (n poses) of the arrays ``make(size)`` returns, kept under ``key`` for the largest batch
        so far (fresh arrays of several megabytes per batch cost a page fault per page written)."""
        kept = self._kept.get(key)
        if kept is None or len(kept[0]) < n:
            kept = self._kept[key] = make(n)
        return tuple(a[:n] for a in kept)

    def _outputs(self, n: int) -> tuple:
        """The solve kernel's outputs for a batch of n poses (:func:`_leading`)."""
        return self._leading("solve", n, lambda m: _outputs(self.cache, m))

    def extrapolate(self, history: list[tuple[PoseState, np.ndarray]]) -> tuple[PoseState, np.ndarray]:
        """``workspace._extrapolate`` in one kernel call (:func:`extrapolate_slices`): the prediction of the next
        slice from the last (up to four) solved ones, oldest first, and the cells to solve from q = 0."""
        states = [st for st, _ in history]
        h = len(states)
        last = states[-1]
        padded = [states[0]] * (4 - h) + states  # (the kernel reads the last h only)
        valid = np.zeros((4, len(last.theta)), np.bool_)
        valid[4 - h :] = [v for _, v in history]
        guess = PoseState(*(np.empty_like(a) for a in (last.theta, last.R, last.p, last.angles)))
        cold = np.empty(len(last.theta), np.bool_)
        extrapolate_slices(
            h,
            valid,
            tuple(_float64(st.theta) for st in padded),
            tuple(_float64(st.p) for st in padded),
            tuple(_float64(st.angles) for st in padded),
            (_float64(states[-2].R) if h >= 2 else _float64(last.R), _float64(last.R)),
            bool(self.sweeper.sys.local_rotation),
            (guess.theta, guess.R, guess.p, guess.angles, cold),
        )
        return guess, cold

    def _evaluation_outputs(self, n: int) -> tuple:
        """The evaluation kernel's outputs for n poses, as :func:`~pkm_dhj.compiled.evaluation_outputs` makes them:
        :func:`_leading`, filled again (J_pa, not wanted, is left as it is)."""
        f = self.sweeper.mech.f
        J_pa, sv, kappa, mode, which = self._leading("evaluation", n, lambda m: evaluation_outputs(m, f))
        sv.fill(np.nan)
        kappa.fill(np.nan)
        mode.fill(-1)
        which.fill(0)
        return J_pa, sv, kappa, mode, which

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


def walkable(sys, low: np.ndarray, high: np.ndarray) -> bool:
    """Whether a grid's first line may be walked (:meth:`WarmBatches.walk`): where every free joint has finite
    limits, a revolute one less than a full turn apart.

    A joint free to turn further (a continuous one, a ball joint written as three of them) has solutions a
    full turn apart, or another triple of angles for the same ball rotation, along which a walk and a solve
    from q = 0 part ways (joints 2 pi apart; where the triple changes a limb's branch sign, a cell in the
    reference mode for the walk and in another for the cold solve): such lines are solved from q = 0.
    """
    free = np.asarray(sys.free_dofs, int)
    kinds = np.array([sys.kin.dof_kind[d] for d in free.tolist()], object)
    span = high[free] - low[free]
    revolute = kinds == "revolute"
    return bool(np.all(np.isfinite(span)) and np.all(span[revolute] < 2 * np.pi))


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
    outside its bounds or -1 (``PoseSystem.limit_violations``); ``redo``, cold, not converged, outside the
    bounds (no mode code to check its branch by), or a free joint moved by more than the jump limit times its
    Newton step limit ``clamp`` (the largest such move is NaN, and no jump, where one is NaN, as numpy's max);
    ``code``, the status so far (ok, unreachable, joint-limit).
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
        redo[i] = cold[i] or not done[i] or first >= 0 or (finite and jump > jump_limit)
        code[i] = (JOINT_LIMIT if first >= 0 else OK) if done[i] else UNREACHABLE


@njit(**ROUNDED_AS_NUMPY)
def extrapolate_slices(h, valid, thetas, ps, angles, Rs, local, out) -> None:
    """``workspace._extrapolate``: each cell of the next slice predicted from the last h (1 to 4) solved slices.

    ``valid`` (4, n): which cells of the slices (the last h rows; oldest first) were solved; ``thetas``, ``ps``,
    ``angles``: four slices' joints, positions and angles (the last h used); ``Rs``: the orientations of the
    last two (the last twice where h = 1); ``local``: the orientation is a local rotation (predicted by repeating
    the last relative rotation).  ``out``: the predicted theta, R, p, angles and ``cold`` (no valid last
    solution: to be solved from q = 0).  A cell's polynomial (constant, linear, quadratic, cubic) is the highest
    its trailing valid solutions allow, as numpy's, with the same operations in the same order.
    """
    out_theta, out_R, out_p, out_angles, cold = out
    R_prev, R_last = Rs
    n = out_theta.shape[0]
    E = np.empty((3, 3))
    w = np.empty(3)
    step = np.empty((3, 3))
    for i in range(n):
        run = 0
        for k in range(3, 3 - h, -1):
            if not valid[k, i]:
                break
            run += 1
        cold[i] = run == 0
        order = min(run, 4)
        for a in range(3):
            for b in range(3):
                out_R[i, a, b] = R_last[i, a, b]
        extrapolate_rows(order, thetas, i, out_theta)
        extrapolate_rows(order, ps, i, out_p)
        extrapolate_rows(order, angles, i, out_angles)
        if local and run >= 2:  # R_last (R_last R_prev^T), the step as a rotation vector: vee of its skew part
            for a in range(3):
                for b in range(3):
                    E[a, b] = (
                        R_last[i, a, 0] * R_prev[i, b, 0]
                        + R_last[i, a, 1] * R_prev[i, b, 1]
                        + (R_last[i, a, 2] * R_prev[i, b, 2])
                    )
            w[0] = 0.5 * (E[2, 1] - E[1, 2])
            w[1] = 0.5 * (E[0, 2] - E[2, 0])
            w[2] = 0.5 * (E[1, 0] - E[0, 1])
            rodrigues(w, step)
            for a in range(3):
                for b in range(3):
                    out_R[i, a, b] = (
                        step[a, 0] * R_last[i, 0, b] + step[a, 1] * R_last[i, 1, b] + (step[a, 2] * R_last[i, 2, b])
                    )


@njit(**ROUNDED_AS_NUMPY)
def extrapolate_rows(order, slices, i, out) -> None:
    """Row i of the next slice from the last ``order`` of four (``workspace._linear``, ``_quadratic``,
    ``_cubic``; order 0 or 1: the last)."""
    s0, s1, s2, s3 = slices
    for k in range(out.shape[1]):
        d = s3[i, k]
        if order == 2:
            v = d * 2.0
            v -= s2[i, k]
        elif order == 3:
            v = d - s2[i, k]
            v *= 3.0
            v += s1[i, k]
        elif order == 4:
            v = s1[i, k] + d
            v *= 4.0
            v -= 6.0 * s2[i, k]
            v -= s0[i, k]
        else:
            v = d
        out[i, k] = v
