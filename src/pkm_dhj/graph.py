"""J = [J_a; J_c] of any loop topology, from the closed-loop velocity equations (METHOD.md sec. 7).

No limb decomposition is needed: parallelograms, shared joints, idle spins,
loops between limbs and serial arms are all one system.

Velocity unknowns ``qdot`` (n): the rate of every one-DOF tree joint [rad/s or
m/s] and, when the platform sits on a floating joint, its twist at O' in world
axes [m/s, rad/s] (six more).  At a solved pose:

* ``K qdot = 0``: the constraint rows of every closure, the derivatives of its
  residuals (:meth:`pkm_dhj.closure.Closure.residual_and_jacobian`, checked
  against finite differences); at an assembled pose their null space is the
  relative motion the implicit joint permits, ``Wx^T (Jac_F2 - Jac_F1) qdot = 0``;
* ``$t = T qdot``: the platform twist at O' (world axes, ``[v; w]``);
* ``qdot_a = S qdot``: the actuated joint rates.

With ``N`` a basis of null(K) (the feasible motions, ``qdot = N lam``):

* internal (idle) mobilities are the ``lam`` with ``T N lam = 0`` and
  ``S N lam = 0``; they are removed by keeping the complement ``N'``;
* the mobility is ``f = rank(T N)``;
* ``J_c`` is a basis of the ``6 - f`` wrenches ``w`` with ``w^T T N' = 0``;
* ``J_a = S N' (T N')^+`` solves ``J_a (T N') = S N'``;
* ``J = [J_a; J_c]`` is 6 x 6 and ``J $t = [qdot_a; 0]`` on the feasible twists:
  paper eq. 8, to which eqs. 12 and 14 apply unchanged.

Every rank decision is taken on unit-free copies: lengths in units of the
model size L (position residual rows divided by L; prismatic rates and the
platform's linear velocity multiplied by L), so no decision depends on the
unit of length.  The generic dimensions (``dim null K``, f, the idle count) are
found once per mechanism near the reference configuration
(:func:`analyse_structure`), since the reference itself may be singular (a 6R
arm stretched out at q = 0); at each pose a loss of rank against them is a
singularity, reported by kind, never a number.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .kinematics import PRISMATIC, Placements
from .solve import PoseState, SolveResult, system

if TYPE_CHECKING:
    from .mechanism import Mechanism

RANK_TOL = 1e-9  # relative singular value (unit-free) below which a direction is taken as lost
# the same for models whose closures hold only to the CAD tolerance (a least-squares reference): their
# near-misses (axes meant to meet that miss by micrometres) leave singular values of about the miss / L
INEXACT_RANK_TOL = 1e-4
SERIAL_TOL = 1e-4  # the same for the serial test (as jacobian.LIMB_TOL: a fold is met only to ~1e-5)
WELL_CONDITIONED = 1e-4  # relative singular value a generic sample must keep to be called well conditioned
N_SAMPLES = 6  # configurations near the reference examined for the generic ranks
SAMPLE_STEP = 0.1  # size of the random feasible motion to each sample [rad, or L for lengths]


@dataclass(frozen=True)
class LoopEquations:
    """Unit-free velocity equations at N poses: ``K`` (N, m, n), ``T`` (N, 6, n), ``S`` (N, f_a, n).

    ``twist_scale`` (6,) and ``actuator_scale`` (f_a,) undo the scaling: a
    unit-free twist is ``twist_scale * $t``, unit-free actuator rates are
    ``actuator_scale * qdot_a``.
    """

    K: np.ndarray
    T: np.ndarray
    S: np.ndarray
    twist_scale: np.ndarray
    actuator_scale: np.ndarray


@dataclass(frozen=True)
class LoopStructure:
    """Generic dimensions of the closed-loop velocity equations near the reference configuration.

    Attributes:
        n_rates: number of velocity unknowns n (joint rates, plus 6 for a floating platform).
        n_constraints: number of closure constraint rows m.
        n_feasible: dim null(K), the feasible motions (mobility plus idle mobilities).
        mobility: f = rank(T N), the platform's degrees of freedom.
        idle: number of internal mobilities (motions moving neither platform nor actuator).
        actuator_rank: rank(S N), independent actuator rates.
        platform_actuator_rank: rank([T N; S N]).
        idle_joints: for each idle mobility, the joints it turns most (names), for reports.
        reference_singular: the reference configuration has other ranks than the generic ones.
        conditioning: smallest relative singular value kept at the generic sample (unit-free).
        sample: the generic configuration (a one-pose solve), the reference itself when it is generic (else the
            best conditioned generic sample within the joint limits, where one is: cold solves start there).
        closure_rank_gain: {closure name: rank its rows add to K over the closures declared before it}.
    """

    n_rates: int
    n_constraints: int
    n_feasible: int
    mobility: int
    idle: int
    actuator_rank: int
    platform_actuator_rank: int
    idle_joints: tuple[tuple[str, ...], ...]
    reference_singular: bool
    conditioning: float
    sample: SolveResult = field(repr=False)
    closure_rank_gain: dict = field(default_factory=dict, repr=False)


def _column_is_length(mech: Mechanism) -> np.ndarray:
    """Which velocity unknowns are lengths per unit time (prismatic rates, platform linear velocity)."""
    sys = system(mech, "velocity")
    kinds = mech.kinematics.dof_kind
    cols = np.zeros(sys.n_unknowns, bool)
    for k, d in enumerate(sys.free_dofs):
        cols[k] = kinds[d] == PRISMATIC
    cols[sys.pos_cols] = True
    return cols


def _row_is_length(mech: Mechanism) -> np.ndarray:
    """Which closure constraint rows are position residuals [m] (the others are angles)."""
    rows: list[bool] = []
    for c in mech.closures:
        rows += [True] * c.n_position_constraints + [False] * (c.n_constraints - c.n_position_constraints)
    return np.array(rows, bool)


def loop_equations(mech: Mechanism, state: PoseState, fk: Placements) -> LoopEquations:
    """K, T and S (unit-free) at solved poses (METHOD.md sec. 7).

    Args:
        state: the solved poses (joint values, platform placement at O').
        fk: the joint placements at those poses.
    """
    sys = system(mech, "velocity")
    n_poses = state.theta.shape[0]
    L = mech.length_scale
    K = sys.jacobian(state, fk)  # (N, m, n): d residual / d unknown
    T = np.zeros((n_poses, 6, sys.n_unknowns))
    if mech.floating:  # the platform twist is among the unknowns
        for k, col in enumerate(sys.pos_cols):
            T[:, k, col] = 1.0
        for k, col in enumerate(sys.rot_cols):
            T[:, 3 + k, col] = 1.0
    else:
        plat = mech.platform
        pose_axes = (state.p, np.zeros((n_poses, 0, 3)))
        T = sys.frame_twists(plat.joint, state.p, fk, pose_axes)
    S = np.zeros((n_poses, mech.f, sys.n_unknowns))
    for a, d in enumerate(mech.actuators):
        S[:, a, sys.column_of_dof[d]] = 1.0
    col_scale = np.where(_column_is_length(mech), L, 1.0)
    row_scale = np.where(_row_is_length(mech), 1.0 / L, 1.0)
    twist_scale = np.array([1.0 / L] * 3 + [1.0] * 3)
    actuator_scale = np.array([1.0 / L if k == PRISMATIC else 1.0 for k in mech.actuator_kinds])
    K = K * row_scale[None, :, None] * col_scale[None, None, :]
    T = T * twist_scale[None, :, None] * col_scale[None, None, :]
    S = S * actuator_scale[None, :, None] * col_scale[None, None, :]
    return LoopEquations(K, T, S, twist_scale, actuator_scale)


def feasible_motions(K: np.ndarray, n_feasible: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``n_feasible`` right singular vectors of K (N, m, n) with the smallest singular values.

    Returns the basis (N, n, n_feasible) and all singular values (N, min(m, n)),
    descending.  Without constraint rows the basis is the identity.
    """
    n_poses, m, n = K.shape
    if m == 0:
        return np.broadcast_to(np.eye(n), (n_poses, n, n)).copy(), np.zeros((n_poses, 0))
    _, s, Vt = np.linalg.svd(K, full_matrices=True)
    return np.swapaxes(Vt[:, n - n_feasible :, :], 1, 2), s


def pose_rates(mech: Mechanism, solved: SolveResult) -> np.ndarray | None:
    """Unit-free rates (6, n_feasible) of the six pose coordinates (x, y, z of O' over L, then the three angles)
    along the feasible motions at one solved configuration; None where the angles are at a gimbal lock (their
    rates are not defined by the angular velocity there)."""
    from .rotations import angular_axes

    st = mech.structure
    eq = loop_equations(mech, solved.state, solved.placements)
    N, _ = feasible_motions(eq.K, st.n_feasible)
    twists = (eq.T @ N)[0]  # unit-free: v / L and w of O', world axes
    A = angular_axes(mech.orientation, solved.state.angles)[0]  # w = A^T (angle rates)
    if np.linalg.svd(A, compute_uv=False)[-1] < 1e-6:
        return None
    return np.concatenate([twists[:3], np.linalg.solve(A.T, twists[3:])])


def _relative(s: np.ndarray, k: int, scale: float = 0.0) -> np.ndarray:
    """``s[:, k] / max(s[:, 0], scale)`` (0 where there is no k-th value or s vanishes).

    ``scale`` as in :func:`_rank`: 1 for products of the unit-free T or S with an orthonormal basis.
    """
    if k < 0 or k >= s.shape[1]:
        return np.zeros(s.shape[0]) if k >= 0 else np.ones(s.shape[0])
    top = np.maximum(s[:, 0], scale)
    return np.where(top > 0, s[:, k] / np.where(top > 0, top, 1.0), 0.0)


def _rank(s: np.ndarray, scale: float = 0.0, tol: float = RANK_TOL) -> int:
    """Numerical rank of one matrix from its singular values (descending).

    Values below ``tol`` times the largest of ``s[0]`` and ``scale`` do not
    count; ``scale`` = 1 for products of the unit-free T or S with an
    orthonormal basis, whose entries are of order one even when the product
    vanishes (a zero matrix has rank 0, not the rank of its rounding noise).
    """
    top = max(float(s[0]) if s.size else 0.0, scale)
    return int((s > tol * top).sum()) if top > 0 else 0


@dataclass
class LoopJacobian:
    """J_a (N, f, 6) and J_c (N, 6 - f, 6) of eq. 8 from the loop equations, and the singular poses.

    ``flags`` lists ``(mask (N,), status, message)``: poses that lose a rank
    against the generic structure, by kind (see :func:`loop_jacobian`).
    """

    J_a: np.ndarray
    J_c: np.ndarray
    flags: list


def loop_jacobian(mech: Mechanism, state: PoseState, fk: Placements) -> LoopJacobian:
    """J = [J_a; J_c] (eq. 8) at solved poses, by METHOD.md sec. 7.

    A pose is flagged, against the mechanism's generic structure, as

    * ``singular-constraint`` where the platform gains a degree of freedom
      (the loops allow a platform motion beyond the f generic ones);
    * ``singular-limb`` where the loop equations lose rank without that, or an
      actuator can move while the platform stays still (a serial singularity);
    * ``singular-actuation`` where the platform can move with every actuator locked.
    """
    st = mech.structure
    f, n_feasible = mech.f, st.n_feasible
    tol = mech.pose_rank_tolerance
    eq = loop_equations(mech, state, fk)
    n_poses = state.theta.shape[0]
    flags = []
    N, s_K = feasible_motions(eq.K, n_feasible)
    n_rank = eq.K.shape[2] - n_feasible  # generic rank of K
    if eq.K.shape[1]:
        lost_K = _relative(s_K, n_rank - 1) < tol if n_rank > 0 else np.zeros(n_poses, bool)
        if lost_K.any():
            gains = _platform_gain(eq, np.flatnonzero(lost_K), n_feasible + 1, f, tol)
            idx = np.flatnonzero(lost_K)
            flags.append(
                (
                    _mask(n_poses, idx[gains]),
                    "singular-constraint",
                    "constraint singularity: the loops let the platform move beyond its degrees of freedom",
                )
            )
            flags.append(
                (
                    _mask(n_poses, idx[~gains]),
                    "singular-limb",
                    "the loop closure equations lose rank here (joints of a loop become dependent)",
                )
            )
    A = eq.T @ N  # (N, 6, n_feasible): platform twists of the feasible motions
    B = eq.S @ N  # (N, f, n_feasible): actuator rates of the feasible motions
    if n_feasible > f:
        s_A = np.linalg.svd(A, compute_uv=False)
        gained = _relative(s_A, f, 1.0) > tol
        flags.append((gained, "singular-constraint", "constraint singularity: the platform gains a degree of freedom"))
        _, s_C, Vt_C = np.linalg.svd(np.concatenate([A, B], axis=1), full_matrices=True)
        flags.append(
            (
                _relative(s_C, f, 1.0) > tol,
                "singular-limb",
                "an idle motion of the joints moves an actuator here (the idle mobilities change)",
            )
        )
        keep = np.swapaxes(Vt_C[:, :f, :], 1, 2)  # (N, n_feasible, f): complement of the idle mobilities
        A, B = A @ keep, B @ keep
    U_A, s_Ap, Vt_A = np.linalg.svd(A, full_matrices=True)  # A: (N, 6, f)
    flags.append(
        (
            _relative(s_Ap, f - 1, 1.0) < SERIAL_TOL,
            "singular-limb",
            "serial singularity: an actuator can move while the platform stays still",
        )
    )
    s_B = np.linalg.svd(B, compute_uv=False)
    flags.append(
        (
            _relative(s_B, f - 1, 1.0) < tol,
            "singular-actuation",
            "actuation singularity: the platform can move with every actuator locked",
        )
    )
    safe = np.where(s_Ap > 0, s_Ap, 1.0)
    pinv_A = np.swapaxes(Vt_A, 1, 2) @ (np.swapaxes(U_A[:, :, :f], 1, 2) / safe[:, :, None])  # (N, f, 6)
    J_a_free = B @ pinv_A  # unit-free: maps unit-free twists to unit-free actuator rates
    J_c_free = np.swapaxes(U_A[:, :, f:], 1, 2)  # (N, 6 - f, 6): w^T A = 0
    J_a = J_a_free / eq.actuator_scale[None, :, None] * eq.twist_scale[None, None, :]
    J_c = J_c_free * eq.twist_scale[None, None, :]
    return LoopJacobian(J_a, J_c, flags)


def _mask(n: int, idx: np.ndarray) -> np.ndarray:
    out = np.zeros(n, bool)
    out[idx] = True
    return out


def _platform_gain(eq: LoopEquations, idx: np.ndarray, n_null: int, f: int, tol: float) -> np.ndarray:
    """At poses ``idx`` where K lost rank: do the enlarged feasible motions move the platform in > f ways?"""
    N, _ = feasible_motions(eq.K[idx], min(n_null, eq.K.shape[2]))
    s = np.linalg.svd(eq.T[idx] @ N, compute_uv=False)
    return _relative(s, f, 1.0) > tol


# ---------------------------------------------------------------------------
# generic structure, once per mechanism
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class _Ranks:
    """Ranks of the loop equations at one configuration (unit-free)."""

    K: int
    T: int
    S: int
    TS: int
    conditioning: float
    idle_basis: np.ndarray  # (n, idle) joint-rate directions of the idle mobilities (unit-free)


def _ranks(mech: Mechanism, solved: SolveResult) -> _Ranks:
    eq = loop_equations(mech, solved.state, solved.placements)
    tol = mech.rank_tolerance
    K, T, S = eq.K[0], eq.T[0], eq.S[0]
    n = K.shape[1]
    s_K = np.linalg.svd(K, compute_uv=False) if K.shape[0] else np.zeros(0)
    rank_K = _rank(s_K, tol=tol)
    N, _ = feasible_motions(eq.K, n - rank_K)
    N = N[0]
    A, B = T @ N, S @ N
    s_A = np.linalg.svd(A, compute_uv=False) if N.shape[1] else np.zeros(0)
    s_B = np.linalg.svd(B, compute_uv=False) if N.shape[1] and B.shape[0] else np.zeros(0)
    C = np.concatenate([A, B])
    if N.shape[1]:
        _, s_C, Vt_C = np.linalg.svd(C, full_matrices=True)
    else:
        s_C, Vt_C = np.zeros(0), np.zeros((0, 0))
    rank_T, rank_S, rank_TS = (
        _rank(s_A, 1.0, tol=tol),
        _rank(s_B, 1.0, tol=tol),
        _rank(s_C, 1.0, tol=tol),
    )
    idle = N @ Vt_C[rank_TS:].T if N.shape[1] else np.zeros((n, 0))
    kept = [
        s_K[rank_K - 1] / s_K[0] if rank_K else 1.0,
        s_A[rank_T - 1] / s_A[0] if rank_T else 1.0,
        s_C[rank_TS - 1] / s_C[0] if rank_TS else 1.0,
    ]
    if rank_S and rank_S == rank_TS:
        kept.append(s_B[rank_S - 1] / s_B[0])
    return _Ranks(rank_K, rank_T, rank_S, rank_TS, float(min(kept)), idle)


def samples_near_generic(mech: Mechanism) -> list[SolveResult]:
    """:func:`_nearby_samples` of the loader's generic configuration (``structure.sample``), found once per
    mechanism: the configurations the load-time checks of task coordinates and point rows look at."""
    from .memo import per_object

    memo = per_object(mech)
    if "samples near generic" not in memo:
        memo["samples near generic"] = _nearby_samples(mech, mech.structure.sample, N_SAMPLES)
    return memo["samples near generic"]


def _nearby_samples(mech: Mechanism, reference: SolveResult, count: int) -> list[SolveResult]:
    """Assembled configurations a small random feasible motion away from the reference (fixed seed)."""
    sys = system(mech, "velocity")
    eq = loop_equations(mech, reference.state, reference.placements)
    s_K = np.linalg.svd(eq.K[0], compute_uv=False) if eq.K.shape[1] else np.zeros(0)
    n = eq.K.shape[2]
    N, _ = feasible_motions(eq.K, n - _rank(s_K, tol=mech.rank_tolerance))
    col_scale = np.where(_column_is_length(mech), mech.length_scale, 1.0)
    rng = np.random.default_rng(20110101)
    out = []
    for _ in range(count):
        lam = rng.standard_normal(N.shape[2])
        step_free = N[0] @ lam
        step_free *= SAMPLE_STEP / max(np.abs(step_free).max(initial=0.0), 1e-300)
        state = reference.state.take(slice(None))
        sys.update(state, (step_free * col_scale)[None])
        solved = sys.solve(state)
        if solved.converged[0]:
            out.append(solved)
    return out


def analyse_structure(mech: Mechanism, reference: SolveResult) -> LoopStructure:
    """Generic dimensions of the loop equations near the reference configuration (METHOD.md sec. 7).

    The reference and a few assembled configurations a small random feasible
    motion away are examined; the generic values are the largest ranks found
    (rank can only drop at special configurations), taken at the best
    conditioned sample that has them.
    """
    sys = system(mech, "velocity")
    samples = [reference] + _nearby_samples(mech, reference, N_SAMPLES)
    ranks = [_ranks(mech, s) for s in samples]
    best_key = max((r.K, r.TS, r.T, r.S) for r in ranks)
    generic = [k for k, r in enumerate(ranks) if (r.K, r.TS, r.T, r.S) == best_key]
    # (a singular reference: the best conditioned generic sample within the joint limits, where cold solves start)
    within = [int(sys.limit_violations(samples[k].state.theta)[0]) < 0 for k in range(len(samples))]
    pick = 0 if 0 in generic else max(generic, key=lambda k: (within[k], ranks[k].conditioning))
    r = ranks[pick]
    n = sys.n_unknowns
    gains = _closure_rank_gains(mech, samples[pick])
    idle = _localised(r.idle_basis, len(sys.free_dofs))
    idle_joints = tuple(sorted(joints_moved_by(mech, idle[:, k]) for k in range(idle.shape[1])))
    return LoopStructure(
        n_rates=n,
        n_constraints=sys.n_equations,
        n_feasible=n - r.K,
        mobility=r.T,
        idle=n - r.K - r.TS,
        actuator_rank=r.S,
        platform_actuator_rank=r.TS,
        idle_joints=idle_joints,
        reference_singular=pick != 0,
        conditioning=r.conditioning,
        sample=samples[pick],
        closure_rank_gain=gains,
    )


def _closure_rank_gains(mech: Mechanism, solved: SolveResult) -> dict:
    """For each closure, the rank its rows add to K over the closures declared before it (0: no constraint)."""
    eq = loop_equations(mech, solved.state, solved.placements)
    K = eq.K[0]
    out, row, previous = {}, 0, 0
    for c in mech.closures:
        row += c.n_constraints
        rank = _rank(np.linalg.svd(K[:row], compute_uv=False), tol=mech.rank_tolerance)
        out[c.name] = rank - previous
        previous = rank
    return out


def _localised(basis: np.ndarray, n_joints: int) -> np.ndarray:
    """The same space as ``basis`` (n, k), each vector pinned to one joint (reduced echelon form).

    Pivot joints are chosen by QR with column pivoting; the basis is then
    recombined so that vector j is 1 at pivot j and 0 at the other pivots, so
    idle motions that are separate (one spin per rod) come out separate.
    """
    import scipy.linalg

    k = basis.shape[1]
    if k == 0:
        return basis
    _, _, pivots = scipy.linalg.qr(basis[:n_joints].T, pivoting=True, mode="economic")
    pivots = pivots[:k]
    return basis @ np.linalg.inv(basis[pivots])


def joints_moved_by(mech: Mechanism, direction: np.ndarray) -> tuple[str, ...]:
    """Names of the joints a motion with the platform still turns (components above 10 % of the largest)."""
    sys = system(mech, "velocity")
    nd = len(sys.free_dofs)
    weights = np.abs(direction[:nd])
    if weights.max(initial=0.0) == 0:
        return ()
    names = mech.kinematics.dof_names
    return tuple(names[sys.free_dofs[k]] for k in np.flatnonzero(weights > 0.1 * weights.max()))


def null_of_platform_map(mech: Mechanism, structure: LoopStructure) -> tuple[np.ndarray, np.ndarray]:
    """At the generic sample: feasible motions that leave the platform still, and their actuator rates.

    Returns ``(Z, SZ)``: Z (n, k) unit-free joint-rate directions with ``T Z = 0``
    and ``SZ`` (f_a, k) the actuator rates they produce.
    """
    solved = structure.sample
    eq = loop_equations(mech, solved.state, solved.placements)
    N, _ = feasible_motions(eq.K, structure.n_feasible)
    N = N[0]
    A = eq.T[0] @ N
    if not N.shape[1]:
        return np.zeros((N.shape[0], 0)), np.zeros((mech.f, 0))
    _, s, Vt = np.linalg.svd(A, full_matrices=True)
    Z = N @ Vt[_rank(s, 1.0, tol=mech.rank_tolerance) :].T
    return Z, eq.S[0] @ Z
