"""Assembly: the configuration nearest a start configuration where every closure holds.

Models exported by other tools are seldom assembled at q = 0: their closure
frames are apart by micrometres (CAD round-off) to decimetres (a Gepetto robot
drawn with its legs straight), or turned by a half turn (a Gepetto ``6d``
closure whose frames must coincide).  The loader then takes as the reference
configuration (of continuation, of the mobility analysis and of the systematic
rule) the assembled configuration nearest the start: q = 0, or the joint values
the user gives (``pkm:reference`` elements, ``--reference-q``).

Two stages, both on the closure equations of :class:`~pkm_dhj.solve.PoseSystem`
(``"velocity"`` mode: every joint free, a floating platform free):

1. **Homotopy.**  Each closure's second frame is given an offset ``O(t)`` that
   makes the closure hold exactly at the start for t = 0 and vanishes at t = 1;
   t goes from 0 to 1 in steps of at most 5 % of the model size and 15 deg, with
   Newton's method between steps.  The path from the start is followed, so the
   assembly found is the one connected to the start (for frames a half turn
   apart, the turn is taken about the axis of the relative rotation).
2. **Nearest point.**  Gauss-Newton on ``min |D (theta - theta_start)|^2``
   subject to the closures, D = 1 for angles and 1 / L for lengths (L the model
   size): each step is the minimum-norm solution of the linearised closures, so
   it converges to the assembled configuration at a stationary distance from
   the start.  Joints that end outside their URDF limits are held at the limit
   and the problem is solved again (an active set).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from .closure import Closure, FrameRef
from .errors import ClosureError
from .kinematics import PRISMATIC

if TYPE_CHECKING:
    from .mechanism import Mechanism
    from .poses import PoseState, SolveResult
    from .solve import PoseSystem

CAD_TOLERANCE = 1e-5  # closure gaps and geometric near-misses accepted, relative to the model size (CAD round-off)
HOMOTOPY_STEP_LENGTH = 0.05  # largest closure-offset change per homotopy step, in model sizes
HOMOTOPY_STEP_ANGLE = math.radians(15.0)  # largest closure-rotation change per homotopy step
MAX_HOMOTOPY_STEPS = 200
MAX_NEAREST_ITERATIONS = 60


@dataclass(frozen=True)
class ClosureGap:
    """How far a closure is from holding at the start configuration."""

    closure: str
    distance: float  # between the frame origins, along the directions the closure constrains [m]
    turn: float  # of the relative rotation from the one the closure holds [rad] (0 for point closures)
    frames: str = ""  # "frame1 -> frame2"


@dataclass(frozen=True)
class Assembly:
    """How the reference configuration was found (reported by ``pkm-dhj describe``)."""

    start: dict[str, float] = field(default_factory=dict)  # joint -> given start value; empty: q = 0
    gaps: tuple[ClosureGap, ...] = ()  # at the start
    moved: dict[str, float] = field(default_factory=dict)  # joint -> reference value minus start value [rad or m]
    at_limit: tuple[str, ...] = ()  # joints held at a URDF limit
    residual: float = 0.0  # largest closure residual at the reference [m or rad]
    tolerance: float = 0.0  # closure gap accepted as assembled [m]
    prismatic: frozenset[str] = frozenset()  # joints whose values are lengths (for the report's units)
    platform_shift: float = 0.0  # how far the assembly moved O' from its place at the start [m]
    platform_turn: float = 0.0  # and turned the platform [rad]

    @property
    def largest_gap(self) -> ClosureGap | None:
        return max(self.gaps, key=lambda g: g.distance, default=None)

    @property
    def needed(self) -> bool:
        """Whether some closure was apart at the start by more than the tolerance (or turned)."""
        return any(g.distance > self.tolerance or g.turn > CAD_TOLERANCE for g in self.gaps)

    def summary(self) -> str:
        """One line: what was apart and how far the joints moved."""
        start = "q = 0" if not self.start else "the given reference configuration"
        worst = self.largest_gap
        if worst is None:
            return f"no closures: nothing to assemble at {start}"
        names = ", ".join(self.at_limit)
        held = f"{names} at {'their limits' if len(self.at_limit) > 1 else 'its limit'}"
        moves = [kv for kv in sorted(self.moved.items(), key=lambda kv: -abs(kv[1])) if abs(kv[1]) > 0]
        platform = self.platform_move()
        if not self.needed:
            gap = f"{worst.distance:.3g} m" if worst is not None else "0 m"
            hold = f"the closures hold at {start} (largest gap {gap}, tolerance {self.tolerance:.3g} m)"
            if not (self.at_limit and moves):
                return hold
            head = (
                f"{hold}, but {start} is outside the joint limits of {names}: assembled nearest it within them ({held})"
            )
        else:
            turned = [g for g in self.gaps if g.turn > CAD_TOLERANCE]
            apart = f"closure '{worst.closure}' ({worst.frames}) {worst.distance:.4g} m apart"
            if turned:
                t = max(turned, key=lambda g: g.turn)
                apart += f", '{t.closure}' turned {math.degrees(t.turn):.4g} deg"
            head = f"the closures do not hold at {start} ({apart}); assembled nearest it" + (
                f" within the joint limits ({held})" if self.at_limit else ""
            )
        if not moves:  # (only the floating platform moved)
            return f"{head} by placing the platform" + (f" ({platform})" if platform else "")
        shown = ", ".join(self.shown(name, value) for name, value in moves[:4])
        more = f" and {len(moves) - 4} more ({', '.join(name for name, _ in moves[4:])})" if len(moves) > 4 else ""
        return f"{head}, joints moved: {shown}{more}" + (f"; {platform}" if platform else "")

    def platform_move(self) -> str:
        """``the platform moved 3.2 mm and turned 87.3 deg``, or "" where it stayed (to the tolerance)."""
        parts = []
        if self.platform_shift > self.tolerance:
            parts.append(f"moved {self.platform_shift * 1e3:.4g} mm")
        if self.platform_turn > CAD_TOLERANCE:
            parts.append(f"turned {math.degrees(self.platform_turn):.4g} deg")
        return f"the platform {' and '.join(parts)}" if parts else ""

    def shown(self, joint: str, value: float) -> str:
        """A joint's move with its unit (mm or deg)."""
        if joint in self.prismatic:
            return f"{joint} {value * 1e3:+.4g} mm"
        return f"{joint} {math.degrees(value):+.4g} deg"


def closure_gaps(system: PoseSystem, state: PoseState) -> tuple[ClosureGap, ...]:
    """Origin distance and rotation mismatch of every closure at one pose."""
    _, fk = system.residuals(state)
    out = []
    for c in system.mech.closures:
        R1, p1 = c.frame1.world(fk.R[:, c.frame1.joint], fk.p[:, c.frame1.joint])
        R2, p2 = c.frame2.world(fk.R[:, c.frame2.joint], fk.p[:, c.frame2.joint])
        turn = 0.0
        if c.rotation_kind is not None:
            E = R1[0].T @ R2[0] @ c.R12_ref.T
            if c.rotation_kind == "full":
                turn = float(np.linalg.norm(pin.log3(E)))
            elif c.rotation_kind == "axis":
                turn = float(np.arccos(np.clip((E @ c.axis) @ c.axis, -1.0, 1.0)))
            else:
                b = R1[0].T @ R2[0] @ c.axis2
                ref = float(c.axis @ (c.R12_ref @ c.axis2))
                turn = abs(float(np.arcsin(np.clip(b @ c.axis, -1, 1)) - np.arcsin(np.clip(ref, -1, 1))))
        none = np.zeros((1, 6, 0))
        position = c.residual_and_jacobian(R1, p1, none, R2, p2, none)[0][0, : c.n_position_constraints]
        distance = float(np.linalg.norm(position))  # the constrained components only
        out.append(ClosureGap(c.name, distance, turn, f"{c.frame1.name} -> {c.frame2.name}"))
    return tuple(out)


def _offsets(mech: Mechanism, system: PoseSystem, state: PoseState) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per closure, the offset (rotation vector, translation) of frame2 making it hold at ``state``."""
    _, fk = system.residuals(state)
    out = []
    for c in mech.closures:
        R1, p1 = c.frame1.world(fk.R[:, c.frame1.joint], fk.p[:, c.frame1.joint])
        R2, p2 = c.frame2.world(fk.R[:, c.frame2.joint], fk.p[:, c.frame2.joint])
        R12 = R1[0].T @ R2[0]
        rotation = _rotation_vector(R12.T @ c.R12_ref) if c.rotation_kind is not None else np.zeros(3)
        out.append((np.asarray(rotation), R2[0].T @ (p1[0] - p2[0])))
    return out


def _rotation_vector(R: np.ndarray) -> np.ndarray:
    """log3 of R; for a half turn, the axis whose first non-zero component is positive (not round-off's pick)."""
    w = np.asarray(pin.log3(R))
    angle = float(np.linalg.norm(w))
    if angle > math.pi - 1e-6:
        axis = w / angle
        first = axis[np.flatnonzero(np.abs(axis) > 1e-9)[0]]
        w = w if first > 0 else -w
    return w


def _the_other_way(w: np.ndarray) -> np.ndarray:
    """The rotation vector of the same rotation turning the other way round, for half turns (else ``w``)."""
    angle = float(np.linalg.norm(w))
    return w - (2.0 * math.pi / angle) * w if angle > math.pi - 1e-6 else w


def _shifted(closure: Closure, rotation: np.ndarray, translation: np.ndarray) -> Closure:
    """The closure with its frame2 moved by the offset (frame2 coordinates)."""
    f2 = closure.frame2
    R_offset = pin.exp3(rotation)
    frame2 = FrameRef(f2.name, f2.joint, f2.R @ R_offset, f2.p + f2.R @ translation)
    return replace(closure, frame2=frame2)


def _half_turn(offsets: list[tuple[np.ndarray, np.ndarray]]) -> bool:
    """Whether some closure's frames are (within 1e-6 rad) a half turn from the orientation it holds."""
    return any(float(np.linalg.norm(r)) > math.pi - 1e-6 for r, _ in offsets)


def _homotopy(
    mech: Mechanism, state: PoseState, offsets: list[tuple[np.ndarray, np.ndarray]], tol: float, stall: float
) -> PoseState:
    """Follow the closures from holding at ``state`` with frame2 moved by ``offsets`` (see :func:`_offsets`) to
    holding as declared."""
    from .solve import PoseSystem

    system = mech.system("velocity")
    length = max((float(np.linalg.norm(t)) for _, t in offsets), default=0.0)
    angle = max((float(np.linalg.norm(r)) for r, _ in offsets), default=0.0)
    steps = math.ceil(max(length / (HOMOTOPY_STEP_LENGTH * mech.length_scale), angle / HOMOTOPY_STEP_ANGLE, 1.0))
    steps = min(steps, MAX_HOMOTOPY_STEPS)
    for k in range(1, steps):
        left = 1.0 - k / steps
        closures = [_shifted(c, left * r, left * t) for c, (r, t) in zip(mech.closures, offsets)]
        step_system = PoseSystem(replace(mech, closures=closures), "velocity")
        state = step_system.solve(state, max_iter=20, tol=1e-6 * max(1.0, mech.length_scale), refine=1.0).state
    return system.solve(state, max_iter=60, tol=tol, stall_tol=stall).state


def _weights(system: PoseSystem) -> np.ndarray:
    """D: 1 per radian, 1 / L per metre, over the joint unknowns."""
    kin, L = system.kin, system.mech.length_scale
    return np.array([1.0 / L if kin.dof_kind[d] == PRISMATIC else 1.0 for d in system.free_dofs])


def _nearest_step(system: PoseSystem, state: PoseState, target: np.ndarray, held: dict[int, float]) -> np.ndarray:
    """One Gauss-Newton step towards the assembled configuration nearest ``target`` (joint values)."""
    nd = len(system.free_dofs)
    r, fk = system.residuals(state)
    J = system.jacobian(state, fk)[0]
    r = r[0]
    J_theta, J_pose = J[:, :nd], J[:, nd:]
    D = _weights(system)
    theta = state.theta[0, system.free_dofs]
    if J_pose.shape[1]:  # the platform pose is free: its columns are projected out of the equations
        U, s, _ = np.linalg.svd(J_pose, full_matrices=False)
        U = U[:, s > 1e-12 * max(1.0, float(s.max(initial=0.0)))]
        P = np.eye(len(r)) - U @ U.T
    else:
        P = np.eye(len(r))
    # in y = D (theta_new - target): linearised closures A y = b, held joints pinned
    A = P @ J_theta / D[None, :]
    b = A @ (D * (theta - target)) - P @ r
    rows = [(system.column_of_dof[d], value) for d, value in held.items()]
    if rows:
        E = np.zeros((len(rows), nd))
        for i, (col, _) in enumerate(rows):
            E[i, col] = 1.0
        A = np.vstack([A, E])
        b = np.concatenate([b, [D[col] * (value - target[col]) for col, value in rows]])
    rcond = 1e-10 if system.stall_tol == 0 else system.mech.rank_tolerance
    y = np.linalg.lstsq(A, b, rcond=rcond)[0]
    d_theta = target + y / D - theta
    d_pose = -np.linalg.lstsq(J_pose, r + J_theta @ d_theta, rcond=1e-12)[0] if J_pose.shape[1] else np.zeros(0)
    return np.concatenate([d_theta, d_pose])


def _nearest(
    system: PoseSystem,
    state: PoseState,
    target: np.ndarray,
    tol: float,
    stall: float,
    held: dict[int, float] | None = None,
) -> tuple[PoseState, list[int]]:
    """Refine an assembled ``state`` to the one nearest ``target``, within the joint limits (``held``: dof ->
    value, joints kept at a value)."""
    lower, upper = system.limits
    lower, upper = lower[system.free_dofs], upper[system.free_dofs]
    held = {} if held is None else held
    D = _weights(system)
    for _ in range(len(system.free_dofs) + 1):
        for _ in range(MAX_NEAREST_ITERATIONS):
            step = _nearest_step(system, state, target, held)
            ratio = np.abs(step) / system.clamp
            system.update(state, (step / max(1.0, float(ratio.max(initial=0.0))))[None])
            if float(np.abs(D * step[: len(D)]).max(initial=0.0)) < 1e-13:
                break
        state = system.solve(state, max_iter=20, tol=tol, stall_tol=stall).state
        theta = state.theta[0, system.free_dofs]
        out = [
            k
            for k in range(len(theta))
            if int(system.free_dofs[k]) not in held and not lower[k] - 1e-12 <= theta[k] <= upper[k] + 1e-12
        ]
        if not out:
            break
        for k in out:
            held[int(system.free_dofs[k])] = float(np.clip(theta[k], lower[k], upper[k]))
    return state, sorted(held)


def assemble(mech: Mechanism, start: dict[str, float] | None = None) -> tuple[PoseState, Assembly]:
    """The assembled configuration nearest ``start`` (joint name -> value; missing joints at 0), and its report.

    Raises:
        ClosureError: naming the closure that cannot be closed (and how far it stays apart).
    """
    from .near_misses import near_miss_note
    from .solve import reference_pose

    system = mech.system("velocity")
    state = reference_pose(mech)
    names = mech.kinematics.dof_names
    for name, value in (start or {}).items():
        state.theta[0, names.index(name)] = value
    if start:
        state = _with_tree_platform(system, state)
    theta_start = state.theta[0].copy()
    gaps = closure_gaps(system, state)
    tolerance = CAD_TOLERANCE * mech.length_scale
    pinned = {names.index(name): value for name, value in (start or {}).items()}
    where = "q = 0" if not start else "the given reference configuration"
    result, held = _exact_or_least_squares(mech, state, theta_start, pinned, tolerance)
    if pinned and not _acceptable(system, result):
        result, held = _exact_or_least_squares(mech, state, theta_start, {}, tolerance)
        if _acceptable(system, result):
            warnings.warn(
                f"{mech.source}: the closures cannot hold with the given reference values "
                f"({', '.join(f'{n}={v:g}' for n, v in (start or {}).items())}) kept; the reference configuration is "
                "the assembled one nearest them",
                stacklevel=5,
            )
    if not bool(result.converged[0]):
        left = closure_gaps(system, result.state)
        k = max(range(len(left)), key=lambda i: left[i].distance + left[i].turn * mech.length_scale)
        worst, closure = left[k], mech.closures[k]
        flipped = " (it closes only with its frames a half turn from the declared relative orientation)"
        raise ClosureError(
            f"the closures cannot be assembled near {where}: closure '{worst.closure}' "
            f"({closure.frame1.name} -> {closure.frame2.name}) stays {worst.distance:.4g} m apart"
            + (f" and turned {math.degrees(worst.turn):.4g} deg" if worst.turn > CAD_TOLERANCE else "")
            + (flipped if result.flipped is not None and bool(result.flipped[0]) else "")
            + f" (the CAD tolerance is {tolerance:.3g} m)"
            + near_miss_note(mech, result)
            + "; check its frames, or give a reference configuration (pkm:reference, --reference-q)",
            mech.source,
            closure.element or None,
        )
    held = [d for d in held if d not in pinned]
    theta = result.state.theta[0]
    lengths = {n for d, n in enumerate(names) if mech.kinematics.dof_kind[d] == PRISMATIC}
    bad = int(system.limit_violations(result.state.theta)[0])
    if bad >= 0:
        lower, upper = system.limits
        raise ClosureError(
            f"the closures cannot be assembled near {'q = 0' if not start else 'the given reference configuration'} "
            f"within the joint limits: joint '{names[bad]}' would be at {theta[bad]:.6g} (limits "
            f"[{lower[bad]:.6g}, {upper[bad]:.6g}]); check the closures' frames, or give a reference configuration "
            "(pkm:reference, --reference-q)",
            mech.source,
        )
    moved = {
        names[d]: float(theta[d] - theta_start[d])
        for d in range(len(names))
        if abs(theta[d] - theta_start[d]) > 1e-10 * (mech.length_scale if names[d] in lengths else 1.0)
    }
    turn = result.state.R[0] @ state.R[0].T  # (the platform's rotation from its place at the start)
    report = Assembly(
        start=dict(start or {}),
        gaps=gaps,
        moved=moved,
        at_limit=tuple(names[d] for d in held),
        residual=float(result.residual[0]),
        tolerance=tolerance,
        prismatic=frozenset(lengths),
        platform_shift=float(np.linalg.norm(result.state.p[0] - state.p[0])),
        platform_turn=float(np.linalg.norm(pin.log3(turn))),
    )
    return result.state, report


def _acceptable(system: PoseSystem, result: SolveResult) -> bool:
    """Converged, and within the joint limits."""
    return bool(result.converged[0]) and int(system.limit_violations(result.state.theta)[0]) < 0


def _exact_or_least_squares(
    mech: Mechanism, state: PoseState, theta_start: np.ndarray, pinned: dict[int, float], tolerance: float
) -> tuple[SolveResult, list[int]]:
    """Assemble exactly; failing that, in the least-squares sense within the CAD tolerance."""
    result, held = _assembled(mech, state, theta_start, pinned)
    if not bool(result.converged[0]):  # closures that hold only to the CAD tolerance: a least-squares reference
        result, held = _assembled(replace(mech, misfit=tolerance / 10.0), state, theta_start, pinned)
    return result, held


def _assembled(
    mech: Mechanism, state: PoseState, theta_start: np.ndarray, pinned: dict[int, float]
) -> tuple[SolveResult, list[int]]:
    """Homotopy, then the nearest assembled configuration (``pinned`` dofs held at their values), with ``mech``'s
    solver settings (exact or CAD)."""
    system = mech.system("velocity")
    tol, stall = system.tol, system.stall_tol
    D = _weights(system)
    best: tuple[SolveResult, list[int]] | None = None
    offsets = _offsets(mech, system, state)
    ways = [offsets, [(_the_other_way(r), t) for r, t in offsets]] if _half_turn(offsets) else [offsets]
    for way in ways:  # for frames a half turn apart, both ways round; the nearer assembly is kept
        start = _homotopy(mech, state.take(slice(None)), way, tol, stall)
        result = system.solve(start, max_iter=40)
        held: list[int] = []
        if bool(result.converged[0]):
            near, held = _nearest(system, result.state, theta_start[system.free_dofs], tol, stall, dict(pinned))
            result = system.solve(near, max_iter=40)
        if best is None or (_acceptable(system, result) and not _acceptable(system, best[0])):
            best = (result, held)
        elif _acceptable(system, result):  # both assemble: the nearer
            d_new = np.linalg.norm(D * (result.state.theta[0] - theta_start)[system.free_dofs])
            d_old = np.linalg.norm(D * (best[0].state.theta[0] - theta_start)[system.free_dofs])
            best = (result, held) if d_new < d_old else best
    assert best is not None
    return best


def _with_tree_platform(system: PoseSystem, state: PoseState) -> PoseState:
    """A start state whose tree-carried platform pose follows its joint values."""
    _, fk = system.residuals(state)
    if not system.mech.floating:
        system.finish(state, fk)
    return state


__all__ = ["Assembly", "ClosureGap", "CAD_TOLERANCE", "assemble", "closure_gaps"]
