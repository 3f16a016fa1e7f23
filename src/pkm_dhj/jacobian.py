"""The generalized Jacobian J = [J_a; J_c] of paper eq. 8, batched over poses.

For each limb i at a pose: its joint unit screws Ta_i (tree joints with the
sign of their traversal, then the closure's implicit joints), the constraint
wrenches Wc_i = Ta_i^perp, the actuation wrench of its actuated joint, and the
restriction screws Tc_i dual to Wc_i.  All screws are expressed at O' in world
axes (frame R'), twists ``[v; w]`` and wrenches ``[f; tau]`` (see :mod:`screws`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .batched import det
from .kinematics import PRISMATIC, Placements
from .options import Derivation
from .screws import prismatic_screw, reciprocal_bases, revolute_screw

if TYPE_CHECKING:
    from .mechanism import Mechanism
    from .solve import SolveResult

# Rank measure of a limb's (column-normalised) screw system below which it is called singular.  At a
# fold of the limb (a leg stretched out) the solved configuration is only determined to about the square
# root of the solver tolerance (1e-12, single poses and sweeps), so the measure there is about 1e-6,
# never 0: 1e-4 catches it.
LIMB_TOL = 1e-4


@dataclass
class LimbBases:
    """Screw systems of one limb at N poses (all at O', world axes).

    Attributes:
        Ta: joint unit twists as columns (N, 6, n_i) - the twist space of permissions.
        Wc: constraint wrenches as columns (N, 6, 6 - n_i).
        Tc: restriction twists (N, 6, 6 - n_i), ``Tc = Wc (Wc^T Wc)^-1`` so that
            ``Wc^T Tc = I`` and every J_c row is normalised to unit work.
        Wa: normalised actuation wrench (N, 6) or None for a passive limb;
            ``Wa . Ta[:, :, g] = 1`` and ``Wa . Ta[:, :, j] = 0`` for j != g.
        conditioning: a rank measure in [0, 1] of the limb's screw system (N,),
            zero where its joint screws are dependent.
    """

    name: str
    Ta: np.ndarray | None  # None when computed without twists
    Wc: np.ndarray
    Tc: np.ndarray | None  # None when computed without twists
    Wa: np.ndarray | None
    conditioning: np.ndarray
    mode: np.ndarray | None = None  # (N,) working mode of the limb: the sign of det(basis^T M), 0 where undefined


@dataclass
class GeneralizedJacobian:
    """J = [J_a; J_c] (eq. 8) at N poses.

    ``J_a`` (N, f, 6): row k maps the platform twist at O' to the rate of
    actuator k.  ``J_c`` (N, sum(6 - n_i), 6): constraint rows, zero on feasible
    twists.  ``limbs``: the bases of every limb, for study (empty when J comes
    from the loop equations, ``derivation == "graph"``).  ``flags``: poses
    where a limb or the loops are singular, ``(mask, status, message)``.
    """

    J_a: np.ndarray
    J_c: np.ndarray
    limbs: list[LimbBases]
    flags: list = field(default_factory=list)  # (mask (N,), status, message) of singular poses
    derivation: Derivation = "limbs"

    @property
    def J(self) -> np.ndarray:
        return np.concatenate([self.J_a, self.J_c], axis=1)


def tree_screws(mech: Mechanism, limb, fk: Placements, origin: np.ndarray) -> np.ndarray:
    """Unit twists of a limb's tree joints at O' (``origin`` (N, 3) [m]), (N, 6, n_t).

    A joint traversed from child to parent on the way to the platform counts
    with the opposite sign.
    """
    kin = mech.kinematics
    cols = []
    for d, sign in zip(limb.dofs, limb.signs):
        j = kin.joint_of_dof[d]
        axis = fk.axis[:, j]
        if kin.dof_kind[d] == PRISMATIC:
            screw = prismatic_screw(axis)
        else:
            screw = revolute_screw(axis, fk.p[:, j], origin)
        cols.append(screw if sign > 0 else -screw)
    return np.stack(cols, axis=-1) if cols else np.zeros((origin.shape[0], 6, 0))


def _closure_frames(limb, fk: Placements):
    c = limb.closure
    R1, _ = c.frame1.world(fk.R[:, c.frame1.joint], fk.p[:, c.frame1.joint])
    R2, p2 = c.frame2.world(fk.R[:, c.frame2.joint], fk.p[:, c.frame2.joint])
    return R1, R2, p2


def limb_screws(mech: Mechanism, limb, fk: Placements, origin: np.ndarray) -> np.ndarray:
    """All joint unit twists of a limb at O', tree joints then closure joints, (N, 6, n_i)."""
    S = tree_screws(mech, limb, fk, origin)
    if limb.closure is not None:
        R1, R2, p2 = _closure_frames(limb, fk)
        S = np.concatenate([S, limb.closure.screws(R1, R2, p2, origin)], axis=-1)
    return S


def limb_bases(mech: Mechanism, limb, fk: Placements, origin: np.ndarray, with_twists: bool = True) -> LimbBases:
    """Ta, Wc, Tc and the actuation wrench of one limb (METHOD.md sec. 2).

    With ``with_twists=False`` the twist bases ``Ta`` and ``Tc`` are left out
    (None): J needs only the wrenches.
    """
    S_tree = tree_screws(mech, limb, fk, origin)
    W_closure = None
    if limb.closure is not None:
        R1, R2, p2 = _closure_frames(limb, fk)
        W_closure = limb.closure.wrenches(R1, R2, p2, origin)
    m = 6 if W_closure is None else W_closure.shape[-1]
    if S_tree.shape[-1] > m:
        raise ValueError(f"limb '{limb.name}' has {S_tree.shape[-1] + 6 - m} joints; at most 6 are supported")
    M = np.swapaxes(W_closure, 1, 2) @ S_tree if W_closure is not None else None
    Wc, Wa, conditioning = reciprocal_bases(W_closure, S_tree, limb.actuated, M)
    mode = None
    if limb.mode_basis is not None and S_tree.shape[-1]:
        M_local = M if M is not None else limb_mode_matrix(None, S_tree, fk, mech, limb.mode_rows)
        mode = np.sign(det(limb.mode_basis.T @ M_local)).astype(np.int8)
        if limb.mode_rows is not None:  # stretched out or folded: O' not moved along every task coordinate
            conditioning = np.minimum(conditioning, task_conditioning(M_local))
    Ta = Tc = None
    if with_twists:
        Ta = limb_screws(mech, limb, fk, origin)
        gram = np.swapaxes(Wc, 1, 2) @ Wc
        Tc = Wc @ np.linalg.inv(gram) if Wc.shape[-1] else Wc
    return LimbBases(limb.name, Ta, Wc, Tc, Wa, conditioning, mode)


def limb_mode_matrix(
    W_closure: np.ndarray | None,
    S_tree: np.ndarray,
    fk: Placements,
    mech: Mechanism,
    rows: tuple[int, ...] | None = None,
) -> np.ndarray:
    """``M = W^T S`` (N, m, n_t): the limb's tree joint screws against its closure's constraint wrenches.

    The wrenches are along the closure frame's own axes, so M is in
    limb-local coordinates.  A limb without a closure (it carries the
    platform) uses the ``rows`` of its twists at O' that are the task
    coordinates' rates (``Limb.mode_rows``: every task coordinate a position
    of O', as many as the limb's joints), else its screws in platform axes.
    The limb's branches (an elbow up or down, a knee in or out) are told apart
    by the sign of ``det(B^T M)``, B a fixed basis of M's columns at the
    reference.  For a square M that is zero only where M loses rank, at a
    serial singularity of the limb; a tall M whose column space turns (a
    platform limb's screws in platform axes turn with its joints) can also
    meet B's complement away from one, which the task rows avoid: a five-bar's
    working mode read on its platform limb's screws in platform axes changed
    where its elbow turned a right angle from the reference.
    """
    if W_closure is not None:
        return np.swapaxes(W_closure, 1, 2) @ S_tree
    if rows is not None:
        return S_tree[:, list(rows), :]
    plat = mech.platform
    R, _ = plat.world(fk.R[:, plat.joint], fk.p[:, plat.joint])
    Rt = np.swapaxes(R, 1, 2)
    return np.concatenate([Rt @ S_tree[:, :3], Rt @ S_tree[:, 3:]], axis=1)


def task_conditioning(M: np.ndarray) -> np.ndarray:
    """Unit-free rank measure in [0, 1] of square matrices M (N, n, n): |det M| over the product of its column
    norms (each column's unit drops out); 0 where a column is zero."""
    norms = np.prod(np.linalg.norm(M, axis=1), axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(norms > 0.0, np.abs(det(M)) / np.where(norms > 0.0, norms, 1.0), 0.0)


def limb_mode_bases(mech: Mechanism, solved: SolveResult) -> list[tuple[np.ndarray | None, tuple[int, ...] | None]]:
    """Per limb, the basis B (m, n_t) of M's column space at a (reference) configuration (None for no joints)
    and the limb's ``mode_rows`` (where they apply and their M is regular there, see :func:`limb_mode_matrix`)."""
    origin = solved.state.p
    from .mechanism import POSITION_NAMES

    out: list[tuple[np.ndarray | None, tuple[int, ...] | None]] = []
    positions_only = all(c in POSITION_NAMES for c in mech.task)
    task_rows = tuple(POSITION_NAMES.index(c) for c in mech.task) if positions_only else None
    for limb in mech.limbs:
        S_tree = tree_screws(mech, limb, solved.placements, origin)
        if not S_tree.shape[-1]:
            out.append((None, None))
            continue
        W = None
        if limb.closure is not None:
            R1, R2, p2 = _closure_frames(limb, solved.placements)
            W = limb.closure.wrenches(R1, R2, p2, origin)
        rows = None
        if W is None and task_rows is not None and len(task_rows) == S_tree.shape[-1]:
            regular = task_conditioning(S_tree[:1][:, list(task_rows)])[0] > LIMB_TOL
            rows = task_rows if regular else None  # (where that Jacobian is regular at the reference)
        M = limb_mode_matrix(W, S_tree, solved.placements, mech, rows)[0]
        U, _, _ = np.linalg.svd(M, full_matrices=False)
        out.append((U, rows))
    return out


def generalized_jacobian(
    mech: Mechanism, fk: Placements, origin: np.ndarray, with_twists: bool = True
) -> GeneralizedJacobian:
    """J_a and J_c of eq. 8 at O' for the poses of ``fk``.

    J_a row k is ``$wa,g_k,k^T / ($wa^T $ta,g_k,k)``, J_c rows are
    ``$wc,j,i^T / ($wc^T $tc,j,i)``; with the bases of :func:`limb_bases`
    both normalisations are 1 (``Wa . $ta,g = 1`` and ``Wc^T Tc = I``).
    """
    limbs = [limb_bases(mech, limb, fk, origin, with_twists) for limb in mech.limbs]
    n = origin.shape[0]
    J_a = np.zeros((n, mech.f, 6))
    for limb, bases in zip(mech.limbs, limbs):
        if limb.actuated is not None:
            k = mech.actuators.index(limb.dofs[limb.actuated])
            J_a[:, k] = bases.Wa
    J_c = np.concatenate([np.swapaxes(b.Wc, 1, 2) for b in limbs], axis=1)
    flags = [
        (b.conditioning < LIMB_TOL, "singular-limb", f"the joint screws of limb '{b.name}' are dependent")
        for b in limbs
    ]
    return GeneralizedJacobian(J_a, J_c, limbs, flags)


def jacobian_at(
    mech: Mechanism, solved: SolveResult, with_twists: bool = True, derivation: Derivation | None = None
) -> GeneralizedJacobian:
    """J = [J_a; J_c] (eq. 8) at the poses of a solve result, at O' in world axes.

    ``derivation``: ``"limbs"`` (the limbs' screw systems, METHOD.md sec. 2;
    only for mechanisms of serial limbs), ``"graph"`` (the loop velocity
    equations, sec. 7; any mechanism), or None: limbs where the mechanism has
    them, else the graph.
    """
    from .errors import OptionError
    from .graph import loop_jacobian

    derivation = derivation or mech.topology
    if derivation == "limbs":
        if mech.topology != "limbs":
            raise OptionError(
                f"{mech.label} is not made of serial limbs ({mech.topology_note}); use the loop equations "
                '(derivation="graph", the default for this model)'
            )
        return generalized_jacobian(mech, solved.placements, solved.state.p, with_twists)
    if derivation != "graph":
        raise OptionError(f"derivation must be 'limbs' or 'graph', not '{derivation}'")
    lj = loop_jacobian(mech, solved.state, solved.placements)
    return GeneralizedJacobian(lj.J_a, lj.J_c, [], lj.flags, "graph")
