"""Pose solving: task coordinates <-> configuration, batched over poses.

Inverse problem: given the f task coordinates, find every joint value and the
6 - f parasitic pose components such that all closures hold.  Forward problem:
given the actuated joint values, find the other joints and the platform pose.
Both are one (square, or consistent over-determined) nonlinear system solved by
damped Gauss-Newton, with analytic Jacobians built from joint screws.

Unknowns: the free one-DOF joint values [rad or m] and the free pose
components of the platform.  Parasitic positions are x, y, z of O' [m];
parasitic angles are those of the model's orientation convention, except when
all three angles are free: the orientation then moves by a world-axes rotation
increment, so that no convention's gimbal lock can stall the solver.

Cold solves go by continuation from the reference configuration q = 0, which
keeps the reference assembly mode along paths that cross no singularity.
Solutions where an orientation constraint holds only up to a half turn are
rejected (``SolveResult.flipped``).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from .batched import cross
from .closure import Closure, FrameRef
from .errors import CoordinateError
from .kinematics import FREEFLYER, PRISMATIC, Placements
from .options import Mode
from .poses import PoseState, SolveResult
from .rotations import angles_from_rotation, angular_axes, rodrigues, rotation

if TYPE_CHECKING:
    from .mechanism import Mechanism

MAX_STEP_ANGLE = 0.3  # [rad] largest change of an angle per iteration
MAX_STEP_LENGTH = 0.3  # [length_scale] largest change of a length per iteration
MAX_CONTINUATION_STEPS = 200  # continuation steps at most (30 deg or 10 % of the model size each)
POSE_EQUATION = "platform pose"  # the name of the equations that hold the platform at its target pose
# Newton goes on below the accepted residual, while it halves it, down to this fraction of it: the joints of a pose
# system an ill-conditioned limb makes stiff (a 6-RSS's, its Jacobian's condition some 500) are the residual times
# that condition off, and kappa up to 1e-10 relative at 1e-14 (tests/test_single_pose.py)
REFINE = 0.001


class PoseSystem:
    """The closure equations of a mechanism, with one choice of unknowns.

    Args:
        mech: the mechanism.
        mode: ``"inverse"`` (task coordinates given), ``"forward"``
            (actuated joint values given) or ``"velocity"`` (nothing given:
            every joint and, for a floating platform, its whole pose are
            unknowns; the columns of its Jacobian are the velocity unknowns of
            :mod:`pkm_dhj.graph`).
    """

    def __init__(self, mech: Mechanism, mode: Mode):
        self.mech = mech
        self.mode = mode
        kin = mech.kinematics
        self.kin = kin
        fixed = set(mech.actuators) if mode == "forward" else set()
        self.free_dofs = np.array([d for d in range(kin.ndof) if d not in fixed], int)
        self.column_of_dof = {int(d): k for k, d in enumerate(self.free_dofs)}
        nd = len(self.free_dofs)
        names = mech.pose_coordinates
        if mode == "inverse":
            free_coords = [k for k, c in enumerate(names) if c not in mech.task]
        elif mech.floating:
            free_coords = list(range(6))
        else:
            free_coords = []
        self.free_positions = [k for k in free_coords if k < 3]
        free_angles = [k - 3 for k in free_coords if k >= 3]
        self.local_rotation = len(free_angles) == 3
        self.free_angles = [] if self.local_rotation else free_angles
        n_rot = 3 if self.local_rotation else len(self.free_angles)
        self.pos_cols = list(range(nd, nd + len(self.free_positions)))
        self.rot_cols = list(range(nd + len(self.free_positions), nd + len(self.free_positions) + n_rot))
        self.n_unknowns = nd + len(self.free_positions) + n_rot
        self.pose_equation = mode == "inverse" and not mech.floating
        # per-unknown step clamp
        clamp = []
        for d in self.free_dofs:
            clamp.append(MAX_STEP_LENGTH * mech.length_scale if kin.dof_kind[d] == PRISMATIC else MAX_STEP_ANGLE)
        clamp += [MAX_STEP_LENGTH * mech.length_scale] * len(self.free_positions) + [MAX_STEP_ANGLE] * n_rot
        self.clamp = np.array(clamp)
        self.equation_names: list[str] = []
        for c in mech.closures:
            self.equation_names += [c.name] * c.n_constraints
        if self.pose_equation:
            self.equation_names += [POSE_EQUATION] * 6
        self.n_equations = len(self.equation_names)
        self._pose_closure = None
        if self.pose_equation:
            target = FrameRef("target", -1, np.eye(3), np.zeros(3))
            self._pose_closure = Closure(
                POSE_EQUATION, "fixed", target, mech.platform, np.array([0, 0, 1.0]), np.array([0, 0, 1.0]), np.eye(3)
            )
        self.tol = 1e-12 * max(1.0, mech.length_scale)
        self.stall_tol = mech.stall_tolerance
        # relative damping of the normal equations: tiny, or, for CAD models whose closures hold only in the
        # least-squares sense, enough that the residual left does not drive the near-misses' directions
        self.damping = 1e-13 if self.stall_tol == 0 else mech.rank_tolerance**2
        self._frame_cols: dict[int, tuple[list[int], list[int], list[int], list[int], bool]] = {}
        self._full_rank: bool | None = None
        self._limits: tuple[np.ndarray, np.ndarray] | None = None
        self._limit_bounds: tuple | None = None  # (limits, lower - margin, upper + margin, the same as lists)
        self._reference_values: np.ndarray | None = None
        self._from_sample: bool | None = None  # (starts_from_sample, decided once)
        self._continuation_scale: np.ndarray | None = None
        self._task_slots: list[tuple[int, int]] | None = None  # (task column, pose coordinate) pairs

    # ----- frames ------------------------------------------------------------
    def _support_columns(self, joint: int):
        if joint not in self._frame_cols:
            model, kin = self.mech.model, self.kin
            rev: list[int] = []
            rev_cols: list[int] = []
            pri: list[int] = []
            pri_cols: list[int] = []
            moves_with_platform = False
            for j in model.supports[joint]:
                if j == 0:
                    continue
                if kin.kind[j] == FREEFLYER:
                    moves_with_platform = True
                    continue
                col = self.column_of_dof.get(kin.dof_of_joint[j])
                if col is None:
                    continue
                (pri if kin.kind[j] == PRISMATIC else rev).append(j)
                (pri_cols if kin.kind[j] == PRISMATIC else rev_cols).append(col)
            self._frame_cols[joint] = (rev, rev_cols, pri, pri_cols, moves_with_platform)
        return self._frame_cols[joint]

    def frame_twists(
        self, joint: int, point: np.ndarray, fk: Placements, pose_axes, linear_only: bool = False
    ) -> np.ndarray:
        """World twists (N, 6, n_unknowns) of a point fixed to the body of ``joint``.

        With ``linear_only`` the angular rows are left zero (point constraints need
        only the point's velocity).
        """
        n = point.shape[0]
        out = np.zeros((n, 6, self.n_unknowns))
        if joint >= 0:
            rev, rev_cols, pri, pri_cols, with_platform = self._support_columns(joint)
            if rev:
                a = fk.axis[:, rev]
                if not linear_only:
                    out[:, 3:, rev_cols] = np.swapaxes(a, 1, 2)
                out[:, :3, rev_cols] = np.swapaxes(cross(a, point[:, None, :] - fk.p[:, rev]), 1, 2)
            if pri:
                out[:, :3, pri_cols] = np.swapaxes(fk.axis[:, pri], 1, 2)
        else:
            with_platform = True
        if with_platform and (self.pos_cols or self.rot_cols):
            p_platform, w_axes = pose_axes
            for k, col in zip(self.free_positions, self.pos_cols):
                out[:, k, col] = 1.0
            if self.rot_cols:
                w = w_axes  # (N, n_rot, 3)
                if not linear_only:
                    out[:, 3:, self.rot_cols] = np.swapaxes(w, 1, 2)
                out[:, :3, self.rot_cols] = np.swapaxes(cross(w, (point - p_platform)[:, None, :]), 1, 2)
        return out

    # ----- evaluation --------------------------------------------------------
    def _freeflyer_placement(self, state: PoseState):
        plat = self.mech.platform
        R_j = state.R @ plat.R.T
        return R_j, state.p - np.einsum("nij,j->ni", R_j, plat.p)

    def placements(self, state: PoseState) -> Placements:
        if self.mech.floating:
            R_j, p_j = self._freeflyer_placement(state)
            return self.kin.forward(state.theta, R_j, p_j)
        return self.kin.forward(state.theta)

    def platform_from_tree(self, fk: Placements) -> tuple[np.ndarray, np.ndarray]:
        plat = self.mech.platform
        return plat.world(fk.R[:, plat.joint], fk.p[:, plat.joint])

    def _rotation_axes(self, state: PoseState) -> np.ndarray:
        n = state.R.shape[0]
        if self.local_rotation:
            return np.broadcast_to(np.eye(3), (n, 3, 3))
        if not self.free_angles:
            return np.zeros((n, 0, 3))
        return angular_axes(self.mech.orientation, state.angles)[:, self.free_angles]

    def _equations(self):
        out = [(c, False) for c in self.mech.closures]
        if self._pose_closure is not None:
            out.append((self._pose_closure, True))
        return out

    def _frame(self, frame: FrameRef, virtual: bool, state: PoseState, fk: Placements):
        if virtual and frame.joint < 0:
            return state.R, state.p
        return frame.world(fk.R[:, frame.joint], fk.p[:, frame.joint])

    def residuals(self, state: PoseState) -> tuple[np.ndarray, Placements]:
        """Residuals (N, m) [m, rad] of all equations and the joint placements.

        The placements carry the frames' world placements for :meth:`jacobian`.
        """
        fk = self.placements(state)
        n = state.theta.shape[0]
        none = np.zeros((n, 6, 0))
        res, frames = [], []
        for closure, virtual in self._equations():
            f1 = self._frame(closure.frame1, virtual, state, fk)
            f2 = self._frame(closure.frame2, virtual, state, fk)
            frames.append((f1, f2))
            res.append(closure.residual_and_jacobian(f1[0], f1[1], none, f2[0], f2[1], none)[0])
        fk.frames = tuple(frames)
        return (np.concatenate(res, axis=1) if res else np.zeros((n, 0))), fk

    def jacobian(self, state: PoseState, fk: Placements) -> np.ndarray:
        """Derivatives (N, m, n_unknowns) of the residuals with respect to the unknowns."""
        pose_axes = (state.p, self._rotation_axes(state))
        jac = []
        frames = fk.frames
        for k, (closure, virtual) in enumerate(self._equations()):
            if frames is not None:
                (R1, p1), (R2, p2) = frames[k]
            else:
                R1, p1 = self._frame(closure.frame1, virtual, state, fk)
                R2, p2 = self._frame(closure.frame2, virtual, state, fk)
            linear = closure.rotation_kind is None and closure.position_kind == "point"
            t1 = self.frame_twists(closure.frame1.joint, p1, fk, pose_axes, linear)
            t2 = self.frame_twists(closure.frame2.joint, p2, fk, pose_axes, linear)
            jac.append(closure.residual_and_jacobian(R1, p1, t1, R2, p2, t2)[1])
        n = state.theta.shape[0]
        return np.concatenate(jac, axis=1) if jac else np.zeros((n, 0, self.n_unknowns))

    def update(self, state: PoseState, step: np.ndarray) -> None:
        nd = len(self.free_dofs)
        state.theta[:, self.free_dofs] += step[:, :nd]
        for k, col in zip(self.free_positions, self.pos_cols):
            state.p[:, k] += step[:, col]
        if self.local_rotation:
            state.R = rodrigues(step[:, self.rot_cols]) @ state.R
        elif self.free_angles:
            state.angles[:, self.free_angles] += step[:, self.rot_cols]
            state.R = rotation(self.mech.orientation, state.angles)

    def finish(self, state: PoseState, fk: Placements) -> None:
        """Pose outputs consistent with the solved joints."""
        tree_pose = not self.mech.floating and self.mode in ("forward", "velocity")
        if tree_pose:
            state.R, state.p = self.platform_from_tree(fk)
        if self.local_rotation or tree_pose:
            state.angles = angles_from_rotation(self.mech.orientation, state.R)

    def flipped(self, state: PoseState, fk: Placements) -> np.ndarray:
        """Poses where a full orientation constraint holds only up to a half turn."""
        bad = np.zeros(state.theta.shape[0], bool)
        for c in self.mech.closures:
            if c.rotation_kind not in ("full", "axis"):
                continue
            R1, _ = c.frame1.world(fk.R[:, c.frame1.joint], fk.p[:, c.frame1.joint])
            R2, _ = c.frame2.world(fk.R[:, c.frame2.joint], fk.p[:, c.frame2.joint])
            bad |= c.flipped(R1, R2)
        if self._pose_closure is not None:
            bad |= self._pose_closure.flipped(state.R, self.platform_from_tree(fk)[0])
        return bad

    # ----- Newton ------------------------------------------------------------
    def solve(
        self,
        state: PoseState,
        max_iter: int = 40,
        tol: float | None = None,
        stall_tol: float | None = None,
        refine: float = REFINE,
    ) -> SolveResult:
        """Drive the residuals of ``state`` (modified in place) to zero.

        Damped Gauss-Newton; once a pose's residual falls quadratically its last
        Jacobian is reused for the final (chord) steps (:func:`chord_steps`), each
        pose deciding on its own residuals, whatever its batch.  A pose is solved when
        its largest residual is below ``refine * tol``, or below ``tol`` (or
        ``stall_tol``) once a step no longer halves it (:func:`converged`): a
        residual just under ``tol`` would leave kappa wrong in its eleventh digit,
        and one step more takes it to rounding.

        Args:
            state: starting poses; on return, the solved poses.
            max_iter: iteration limit (at the last iteration a residual below ``tol`` is accepted).
            tol: largest accepted residual [m or rad] (default ``self.tol``).
            stall_tol: a residual below it is accepted too once Newton stops reducing it (a least-squares
                solution: closures of a CAD model that hold only to its round-off); default
                ``self.stall_tol``, 0 for models whose closures hold exactly.
            refine: the residual aimed at, as a fraction of ``tol`` (1: stop as soon as it is below ``tol``,
                for the intermediate steps of a continuation).
        """
        tol = self.tol if tol is None else tol
        stall_tol = self.stall_tol if stall_tol is None else stall_tol
        from . import compiled

        fast = compiled.solve(self, state, max_iter, tol, stall_tol, refine)
        if fast is not None:
            return fast
        n = state.theta.shape[0]
        residual = np.full(n, np.inf)
        worst = np.zeros(n, int)
        done = np.zeros(n, bool)
        J_count = self.kin.njoints
        out = Placements(np.zeros((n, J_count, 3, 3)), np.zeros((n, J_count, 3)), np.zeros((n, J_count, 3)))
        active = np.arange(n)
        sub = state.take(active)
        iterations = 0
        r, fk = self.residuals(sub)
        factor = None  # the last Jacobian, as needed by _step
        previous = None
        for iterations in range(1, max_iter + 1):
            err = np.abs(r).max(axis=1) if r.shape[1] else np.zeros(len(active))
            ok = converged(err, previous, tol, stall_tol, refine, iterations == max_iter)
            residual[active] = err
            worst[active] = np.abs(r).argmax(axis=1) if r.shape[1] else 0
            if ok.any():
                idx = active[ok]
                finished = sub.take(ok)
                fk_ok = fk.take(ok)
                self.finish(finished, fk_ok)
                state.put(idx, finished)
                out.put(idx, fk_ok)
                done[idx] = True
            if ok.all():
                break
            if ok.any():
                keep = ~ok
                active, sub, r, err = active[keep], sub.take(keep), r[keep], err[keep]
                fk = fk.take(keep)
                if factor is not None:
                    factor = (factor[0],) + tuple(a[keep] for a in factor[1:])
                previous = previous[keep] if previous is not None else None
            if iterations == max_iter:
                self.finish(sub, fk)
                state.put(active, sub)
                out.put(active, fk)
                break
            # a chord step (a pose's last Jacobian again) where the pose's own residual falls quadratically and
            # is small; a new Jacobian elsewhere
            renew = ~chord_steps(err, previous, 1e-6 * max(1.0, self.mech.length_scale))
            if factor is None:
                factor = self._factor(self.jacobian(sub, fk))
            elif renew.any():
                fresh = self._factor(self.jacobian(sub.take(renew), fk.take(renew)))
                for mine, new in zip(factor[1:], fresh[1:]):
                    mine[renew] = new
            previous = err
            self.update(sub, self._step(r, factor))
            r, fk = self.residuals(sub)
        placements = out
        flipped = np.zeros(n, bool)
        if done.any():
            flips = self.flipped(state.take(done), out.take(done))
            idx = np.flatnonzero(done)[flips]
            done[idx] = False
            flipped[idx] = True
        violation = self.limit_violations(state.theta)
        names = np.array(self.equation_names + ["-"], dtype=object)
        worst_names = (
            names[np.where(np.isfinite(residual), worst, len(names) - 1)] if self.n_equations else names[[-1] * n]
        )
        return SolveResult(state, residual, worst_names, done, iterations, placements, violation, flipped)

    def limit_violations(self, theta: np.ndarray) -> np.ndarray:
        """Index of the first joint outside its URDF position limits (N,), -1 where none is."""
        bounds = self._bounds()
        if type(theta) is np.ndarray and theta.dtype == np.float64 and theta.shape == (1, len(bounds[3])):
            # one pose: the same comparisons on the same doubles, without the array calls
            for d, (value, (low, high)) in enumerate(zip(theta[0].tolist(), bounds[3])):
                if value < low or value > high:
                    return np.array([d], np.intp)
            return np.array([-1], np.intp)
        bad = (theta < bounds[1]) | (theta > bounds[2])
        if bad.ndim == 2 and bad.shape[1] and not bad.any():  # the common case, no joint outside: as below
            return np.full(bad.shape[0], -1, np.intp)
        return np.where(bad.any(axis=1), bad.argmax(axis=1), -1)

    def limit_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The bounds (low, high) (ndof,) :meth:`limit_violations` tests the joints against: the URDF limits
        widened by 1e-9 of their range (at least 1e-9) against round-off, infinite where a joint has none."""
        bounds = self._bounds()
        return bounds[1], bounds[2]

    def _bounds(self) -> tuple:
        """The limits, the bounds of :meth:`limit_bounds`, and the same as a list of pairs (computed once)."""
        limits = self.limits
        bounds = self._limit_bounds
        if bounds is None or bounds[0] is not limits:
            lower, upper = limits
            with np.errstate(over="ignore"):
                # (limits too far apart for a double, -1e308..1e308: their range is infinite, as an unlimited
                # joint's, and so gets no margin; a bound the margin takes past the largest double is infinite)
                margin = 1e-9 * np.maximum(1.0, np.abs(upper - lower))
                margin = np.where(np.isfinite(margin), margin, 0.0)
                low, high = lower - margin, upper + margin
            bounds = self._limit_bounds = (limits, low, high, list(zip(low.tolist(), high.tolist())))
        return bounds

    @property
    def limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper position limits (ndof,) of the one-DOF joints [rad or m]."""
        if self._limits is None:
            self._limits = self._read_limits()
        return self._limits

    def _read_limits(self) -> tuple[np.ndarray, np.ndarray]:
        model, kin = self.mech.model, self.kin
        lower = np.full(kin.ndof, -np.inf)
        upper = np.full(kin.ndof, np.inf)
        for d, j in enumerate(kin.joint_of_dof):
            jm = model.joints[j]
            if jm.nq == 1:
                lo, hi = model.lowerPositionLimit[jm.idx_q], model.upperPositionLimit[jm.idx_q]
                if lo < hi:
                    lower[d], upper[d] = lo, hi
        return lower, upper

    def _factor(self, J: np.ndarray):
        """What the Newton steps need of a Jacobian: J itself, or its damped normal matrix.

        Square systems are solved by LU directly (a pose whose J is exactly
        singular by damped normal equations, :meth:`_square_step`); over-determined ones by damped normal
        equations.
        """
        m, n = J.shape[1], J.shape[2]
        if m == n and self.full_rank and self.stall_tol == 0:
            return ("square", J)
        if m <= n:
            return self._minimum_norm_factor(J)
        return self._normal_factor(J)

    @property
    def full_rank(self) -> bool:
        """Whether the equations are independent and determine every unknown (at the reference configuration).

        Decided once, on the Jacobian where cold solves start (:meth:`start_state`: the reference configuration, or
        the generic configuration next to a singular one) scaled to unit rows and step-size columns: a
        square system with idle mobilities balancing redundant equations is
        rank deficient, and LU would step along the idle motion; it gets the
        damped minimum-norm step instead.
        """
        if self._full_rank is None:
            state = self.reference_state(1)
            _, fk = self.residuals(state)
            J = self.jacobian(state, fk)[0] * self.clamp[None, :]
            norms = np.linalg.norm(J, axis=1, keepdims=True)
            J = J / np.where(norms > 0, norms, 1.0)  # unit rows: the rank test does not see units
            s = np.linalg.svd(J, compute_uv=False) if J.size else np.zeros(0)
            self._full_rank = bool(s.size == min(J.shape) and (not s.size or s[-1] > 1e-9 * s[0]))
        return self._full_rank

    def _minimum_norm_factor(self, J: np.ndarray):
        """``("minnorm", J, J J^T + mu I)``: fewer equations than unknowns (idle mobilities).

        The step ``-J^T (J J^T + mu I)^-1 r`` is the minimum-norm Gauss-Newton
        step, so motions the equations do not see (an idle spin) are not moved.
        """
        A = J @ np.swapaxes(J, 1, 2)
        scale = np.trace(A, axis1=1, axis2=2) / max(1, A.shape[1])
        A = A + (self.damping * scale + 1e-300)[:, None, None] * np.eye(A.shape[1])
        return ("minnorm", J, A)

    def _normal_factor(self, J: np.ndarray):
        """``("normal", J, J^T J + mu I)`` with a tiny damping mu relative to the trace."""
        A = np.swapaxes(J, 1, 2) @ J
        scale = np.trace(A, axis1=1, axis2=2) / max(1, A.shape[1])
        A = A + (self.damping * scale + 1e-300)[:, None, None] * np.eye(A.shape[1])
        return ("normal", J, A)

    def _step(self, r: np.ndarray, factor) -> np.ndarray:
        """Damped Gauss-Newton step (N, n_unknowns), each pose's step clamped."""
        if factor[0] == "square":
            step = self._square_step(factor[1], r)
        elif factor[0] == "normal":
            step = self._normal_step(factor, r)
        elif factor[0] == "minnorm":
            _, J, A = factor
            y = np.linalg.solve(A, r[:, :, None])
            step = -(np.swapaxes(J, 1, 2) @ y)[:, :, 0]
        ratio = np.abs(step) / self.clamp
        limit = np.maximum(1.0, ratio.max(axis=1))
        return step / limit[:, None]

    def _square_step(self, J: np.ndarray, r: np.ndarray) -> np.ndarray:
        """The Newton step ``-J^-1 r`` (N, n), by LU; a pose whose J is exactly singular (a zero pivot) takes the
        damped normal-equation step instead, the other poses of its batch keep theirs (as on the compiled path)."""
        try:
            return -np.linalg.solve(J, r[:, :, None])[:, :, 0]
        except np.linalg.LinAlgError:
            pass
        step = np.empty((J.shape[0], J.shape[2]))
        for i in range(J.shape[0]):  # (rare: an exactly singular J in the batch)
            try:
                step[i] = -np.linalg.solve(J[i], r[i])
            except np.linalg.LinAlgError:
                step[i] = self._normal_step(self._normal_factor(J[i : i + 1]), r[i : i + 1])[0]
        return step

    @staticmethod
    def _normal_step(factor, r: np.ndarray) -> np.ndarray:
        """The damped Gauss-Newton step ``-(J^T J + mu I)^-1 J^T r`` (N, n) of ``factor = ("normal", J, A)``."""
        _, J, A = factor
        g = np.einsum("nki,nk->ni", J, r)
        return -np.linalg.solve(A, g[:, :, None])[:, :, 0]

    def solve_from_reference(self, values: np.ndarray, tol: float | None = None) -> SolveResult:
        """Solve from the reference configuration by continuation (see :meth:`continue_from`): from where cold
        solves start (:meth:`start_state`); where that is the generic neighbour of a singular reference, the poses it
        does not reach (the singular reference itself and poses next to it, which Newton from the neighbour does not
        close on) are solved again from the reference (the mode check, the caller's, then says which mode they
        are in)."""
        n = values.shape[0]
        start = self.reference_values() if n == 1 else np.repeat(self.reference_values(), n, 0)  # new arrays
        # reference_state makes new arrays too: they are solved in place, without the copy continue_from makes
        result = self._continue(self.reference_state(n), start, values, tol, False)
        mech = self.mech
        if self.starts_from_sample() and not bool(result.converged.all()):
            idx = np.flatnonzero(~result.converged)
            reference = mech.reference.state
            again = self._continue(
                reference.take(np.zeros(len(idx), np.intp)), self._read_reference_values(reference), values[idx],
                tol, False,
            )  # fmt: skip
            closed = np.flatnonzero(again.converged)
            if closed.size:
                result.put(idx[closed], again.take(closed))
        return result

    def continue_from(
        self, state: PoseState, start: np.ndarray, values: np.ndarray, tol: float | None = None
    ) -> SolveResult:
        """Solve by continuation from solved poses ``state`` at target values ``start``.

        The targets ``values`` (N, f) (task coordinates in inverse mode,
        actuator values in forward mode) are approached in steps of at most
        30 deg or 10 % of the model size, so that the solution stays in the
        assembly mode of the starting poses.
        """
        return self._continue(state, start, values, tol, True)

    def _continue(
        self, state: PoseState, start: np.ndarray, values: np.ndarray, tol: float | None, copy: bool
    ) -> SolveResult:
        """:meth:`continue_from`; with ``copy=False`` ``state`` (the caller's own new arrays) is solved in place.

        Each pose in the number of steps its own target change needs (:func:`continuation_step_counts`): poses
        of one count together, so that a pose's continuation path does not depend on the others of its batch
        (a sweep's first line from q = 0: a cell near the reference in one step, one half a turn away in six).
        """
        if start.shape != values.shape:  # (one start row for every pose)
            start = np.ascontiguousarray(np.broadcast_to(start, values.shape))
        delta = values - start
        groups = step_groups(continuation_step_counts(delta, self.continuation_scale))
        if len(groups) == 1:
            return self._continue_in_steps(state, start, delta, groups[0][0], tol, copy)
        results = [
            self._continue_in_steps(state.take(idx), start[idx], delta[idx], steps, tol, False) for steps, idx in groups
        ]
        order = np.concatenate([idx for _, idx in groups])
        return SolveResult.concatenate(results).take(np.argsort(order))

    def _continue_in_steps(
        self, state: PoseState, start: np.ndarray, delta: np.ndarray, steps: int, tol: float | None, copy: bool
    ) -> SolveResult:
        """Continuation of every pose from targets ``start`` by ``delta`` in ``steps`` equal steps."""
        from . import compiled

        fast = compiled.continue_from(self, state, start, delta, steps, tol, copy)
        if fast is not None:
            return fast
        if copy:
            state = state.take(slice(None))
        result: SolveResult | None = None
        for k in range(1, steps + 1):
            self.set_targets(state, start + delta * (k / steps))
            final = k == steps
            result = self.solve(
                state,
                tol=tol if final else 1e-6 * max(1.0, self.mech.length_scale),
                max_iter=40 if final else 12,
                refine=REFINE if final else 1.0,
            )
            state = result.state
        assert result is not None  # steps >= 1
        return result

    @property
    def continuation_scale(self) -> np.ndarray:
        """Largest change of each target value per continuation step (computed once)."""
        if self._continuation_scale is None:
            self._continuation_scale = self._scale()
        return self._continuation_scale

    def _scale(self) -> np.ndarray:
        mech = self.mech
        if self.mode == "inverse":
            kinds = ["length" if c in ("x", "y", "z") else "angle" for c in mech.task]
        else:
            kinds = ["length" if mech.kinematics.dof_kind[d] == PRISMATIC else "angle" for d in mech.actuators]
        return np.array([0.1 * mech.length_scale if k == "length" else np.radians(30.0) for k in kinds])

    def reference_values(self) -> np.ndarray:
        """Task coordinates (inverse) or actuator values (forward) at the start of cold solves (:meth:`start_state`),
        (1, f)."""
        mech = self.mech
        if not mech.loaded:
            return self._read_reference_values(reference_pose(mech))
        if self._reference_values is None:  # the loader's reference configuration does not change: read once
            self._reference_values = self._read_reference_values(self.start_state())
        return self._reference_values.copy()

    def _read_reference_values(self, ref: PoseState) -> np.ndarray:
        if self.mode == "forward":
            return ref.theta[:, list(self.mech.actuators)]
        coords = ref.coords
        return np.array([[coords[0, i] for _, i in self._task_indices()]])

    def _task_indices(self) -> list[tuple[int, int]]:
        """(k, i): task coordinate k is pose coordinate i (x, y, z, then the three angles)."""
        if self._task_slots is None:
            names = self.mech.pose_coordinates
            self._task_slots = [(k, names.index(c)) for k, c in enumerate(self.mech.task)]
        return self._task_slots

    # ----- starting points -----------------------------------------------------
    def start_state(self) -> PoseState:
        """Where cold solves start (one pose): the loader's reference configuration, assembled nearest q = 0, or,
        where that is singular (branches meet there: a stretched-out arm), the generic configuration next to it
        (``structure.sample``), whose working mode is the reference mode (:func:`pkm_dhj.analysis.reference_mode`):
        continuation from it stays in that mode until a singularity is crossed, where from the singular reference
        it would take either branch."""
        mech = self.mech
        if not mech.loaded:
            return reference_pose(mech)
        return mech.structure.sample.state if self.starts_from_sample() else mech.reference.state

    def starts_from_sample(self) -> bool:
        """Whether cold solves start from the generic configuration next to the reference (:meth:`start_state`):
        where the reference is singular and that configuration is within the joint limits (else from the reference,
        as where it is regular: a start past a limit, as an arm's idle finger moved by the random motion to it,
        would leave every solve there)."""
        mech = self.mech
        if not (mech.loaded and mech.structure.reference_singular):
            return False
        if self._from_sample is None:
            self._from_sample = int(self.limit_violations(mech.structure.sample.state.theta)[0]) < 0
        return self._from_sample

    def reference_state(self, n: int) -> PoseState:
        """The start of cold solves (:meth:`start_state`: the reference configuration), repeated n times."""
        ref = self.start_state()
        if n == 1:  # a copy of the one pose, as ref.take(slice(None)) makes it
            return PoseState(ref.theta.copy(), ref.R.copy(), ref.p.copy(), ref.angles.copy())
        return PoseState.concatenate([ref] * n) if n > 1 else ref.take(slice(0, n))

    def set_task(self, state: PoseState, task_values: np.ndarray) -> None:
        """Write task coordinates (N, f) [SI] into a state."""
        for k, i in self._task_indices():
            if i < 3:
                state.p[:, i] = task_values[:, k]
            else:
                state.angles[:, i - 3] = task_values[:, k]
        if self.local_rotation:
            return
        state.R = rotation(self.mech.orientation, state.angles)

    def set_actuators(self, state: PoseState, values: np.ndarray) -> None:
        """Write actuator values (N, f) [m or rad] into a state."""
        state.theta[:, list(self.mech.actuators)] = values

    def set_targets(self, state: PoseState, values: np.ndarray) -> None:
        """Task coordinates (inverse mode) or actuator values (forward mode) (N, f)."""
        if self.mode == "inverse":
            self.set_task(state, values)
        else:
            self.set_actuators(state, values)


def converged(
    err: np.ndarray, previous: np.ndarray | None, tol: float, stall_tol: float, refine: float, last: bool
) -> np.ndarray:
    """Which poses Newton has solved (the rule of :meth:`PoseSystem.solve`; ``compiled.pose.converged`` for one
    pose): a largest residual ``err`` below ``refine * tol``; below ``tol`` (or ``stall_tol``, where larger)
    once the last step did not halve it (``previous``: the residuals before that step, None before the first;
    with ``refine`` = 1 only a positive ``stall_tol`` counts there); below ``tol`` at the ``last`` iteration.
    """
    ok = err < refine * tol
    plateau = max(tol, stall_tol) if refine < 1.0 else stall_tol
    if plateau > 0 and previous is not None:
        ok |= (err < plateau) & (err > 0.5 * previous)
    if last:
        ok |= err < tol
    return ok


def chord_steps(err: np.ndarray, previous: np.ndarray | None, small: float) -> np.ndarray:
    """Which poses take a chord step (their last Jacobian again, :meth:`PoseSystem.solve`; the rule of
    ``compiled.pose.further_steps`` for one pose): those whose largest residual ``err`` fell quadratically in
    the last step (below 1e-3 of ``previous``, the residuals before it; None before the first step: none)
    and is below ``small``."""
    if previous is None:
        return np.zeros(err.shape, bool)
    return (err < 1e-3 * previous) & (err < small)


def continuation_steps(delta: np.ndarray, scale: np.ndarray) -> int:
    """Number of continuation steps for target changes ``delta`` (N, f), at most ``scale`` (f,) per step: the
    largest of :func:`continuation_step_counts` (1 for no pose)."""
    return int(continuation_step_counts(delta, scale).max(initial=1))


def continuation_step_counts(delta: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """Continuation steps of each pose (N,) for its target changes ``delta`` (N, f), at most ``scale`` (f,) per step.

    Bounded: targets far outside the model's scale are not walked to (they end unconverged, quickly); a
    change that is not finite gets one step.
    """
    if delta.shape[0] == 1:  # (one pose: without the array calls)
        parts = [abs(float(d)) / float(s) for d, s in zip(delta[0], scale)]
        ratio = max(parts, default=0.0) if all(map(math.isfinite, parts)) else math.inf
        count = max(1, min(MAX_CONTINUATION_STEPS, math.ceil(ratio) if math.isfinite(ratio) else 1))
        return np.array([count])
    ratios = (np.abs(delta) / scale).max(axis=1, initial=0.0)
    ratios = np.where(np.isfinite(ratios), np.ceil(np.minimum(ratios, MAX_CONTINUATION_STEPS)), 1.0)
    return np.clip(ratios, 1, MAX_CONTINUATION_STEPS).astype(int)


def step_groups(counts: np.ndarray) -> list[tuple[int, np.ndarray | slice]]:
    """The poses of each step count, ascending: ``(count, indices)``; one group of every pose (``slice(None)``)
    where they all have the same count."""
    if counts.size == 0 or (counts == counts[0]).all():
        return [(int(counts[0]) if counts.size else 1, slice(None))]
    return [(int(c), np.flatnonzero(counts == c)) for c in np.unique(counts)]


def system(mech: Mechanism, mode: Mode) -> PoseSystem:
    """The pose system of a mechanism for ``mode`` (see :meth:`pkm_dhj.mechanism.Mechanism.system`)."""
    return mech.system(mode)


def reference_pose(mech: Mechanism) -> PoseState:
    """The pose at q = 0 (one pose): zero joint values, the platform where the tree puts it."""
    kin = mech.kinematics
    fk = kin.reference()
    plat = mech.platform
    R, p = plat.world(fk.R[:, plat.joint], fk.p[:, plat.joint])
    return PoseState(np.zeros((1, kin.ndof)), R, p, angles_from_rotation(mech.orientation, R))


def task_array(mech: Mechanism, coordinates: dict[str, float]) -> np.ndarray:
    """Task coordinate values (1, f) from a name -> value mapping [SI]."""
    missing = [c for c in mech.task if c not in coordinates]
    extra = [c for c in coordinates if c not in mech.task]
    if missing or extra:
        raise CoordinateError(
            f"{mech.label}: the task coordinates are {' '.join(mech.task)}"
            + (f"; missing {' '.join(missing)}" if missing else "")
            + (f"; not task coordinates: {' '.join(extra)}" if extra else "")
        )
    row = [float(coordinates[c]) for c in mech.task]
    values = np.array([row])
    if not all(map(math.isfinite, row)):
        raise CoordinateError(f"{mech.label}: task coordinates must be finite, got {coordinates}")
    return values
