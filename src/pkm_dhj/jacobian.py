"""The generalized Jacobian J = [J_a; J_c] of paper eq. 8, batched over poses.

For each limb i at a pose: its joint unit screws Ta_i (tree joints with the
sign of their traversal, then the closure's implicit joints), the constraint
wrenches Wc_i = Ta_i^perp, the actuation wrench of its actuated joint, and the
restriction screws Tc_i dual to Wc_i.  All screws are expressed at O' in world
axes (frame R'), twists ``[v; w]`` and wrenches ``[f; tau]`` (see :mod:`screws`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kinematics import PRISMATIC, Placements
from .screws import actuation_wrenches, prismatic_screw, reciprocal_bases, revolute_screw

LIMB_TOL = 1e-9  # relative singular value below which a limb's screws are dependent


@dataclass
class LimbBases:
    """Screw systems of one limb at N poses (all at O', world axes).

    Attributes:
        Ta: joint unit twists as columns (N, 6, n_i) - the twist space of permissions.
        Wc: constraint wrenches as columns (N, 6, 6 - n_i), orthonormal.
        Tc: restriction twists (N, 6, 6 - n_i), ``Wc^T Tc = I``.
        Wa: normalised actuation wrench (N, 6) or None for a passive limb;
            ``Wa . Ta[:, :, g] = 1`` and ``Wa . Ta[:, :, j] = 0`` for j != g.
        conditioning: smallest / largest singular value of Ta (N,).
    """

    name: str
    Ta: np.ndarray
    Wc: np.ndarray
    Tc: np.ndarray
    Wa: np.ndarray | None
    conditioning: np.ndarray


@dataclass
class GeneralizedJacobian:
    """J = [J_a; J_c] (eq. 8) at N poses.

    ``J_a`` (N, f, 6): row k maps the platform twist at O' to the rate of
    actuator k.  ``J_c`` (N, sum(6 - n_i), 6): constraint rows, zero on feasible
    twists.  ``limbs``: the bases of every limb, for study.
    """

    J_a: np.ndarray
    J_c: np.ndarray
    limbs: list[LimbBases]

    @property
    def J(self) -> np.ndarray:
        return np.concatenate([self.J_a, self.J_c], axis=1)


def limb_screws(mech, limb, fk: Placements, origin: np.ndarray) -> np.ndarray:
    """Joint unit twists of a limb at O' (``origin`` (N, 3) [m]), (N, 6, n_i)."""
    kin = mech.kinematics
    cols = []
    for d, sign in zip(limb.dofs, limb.signs):
        j = kin.joint_of_dof[d]
        axis = fk.axis[:, j]
        if kin.dof_kind[d] == PRISMATIC:
            screw = prismatic_screw(axis)
        else:
            screw = revolute_screw(axis, fk.p[:, j], origin)
        cols.append(sign * screw)
    S = np.stack(cols, axis=-1) if cols else np.zeros((origin.shape[0], 6, 0))
    c = limb.closure
    if c is not None:
        R1, _ = c.frame1.world(fk.R[:, c.frame1.joint], fk.p[:, c.frame1.joint])
        R2, p2 = c.frame2.world(fk.R[:, c.frame2.joint], fk.p[:, c.frame2.joint])
        S = np.concatenate([S, c.screws(R1, R2, p2, origin)], axis=-1)
    return S


def limb_bases(mech, limb, fk: Placements, origin: np.ndarray) -> LimbBases:
    """Ta, Wc, Tc and the actuation wrench of one limb (METHOD.md sec. 2)."""
    S = limb_screws(mech, limb, fk, origin)
    n = S.shape[-1]
    if n > 6:
        raise ValueError(f"limb '{limb.name}' has {n} joints; at most 6 are supported")
    U, s, Vt = reciprocal_bases(S)
    Wc = U[:, :, n:]
    conditioning = s[:, -1] / s[:, 0] if n else np.ones(S.shape[0])
    Wa = None
    if limb.actuated is not None:
        Wa = actuation_wrenches(U, np.where(s > 0, s, np.inf), Vt, limb.actuated)
    return LimbBases(limb.name, S, Wc, Wc, Wa, conditioning)


def generalized_jacobian(mech, fk: Placements, origin: np.ndarray) -> GeneralizedJacobian:
    """J_a and J_c of eq. 8 at O' for the poses of ``fk``.

    J_a row k is ``$wa,g_k,k^T / ($wa^T $ta,g_k,k)``, J_c rows are
    ``$wc,j,i^T / ($wc^T $tc,j,i)``; with the bases of :func:`limb_bases`
    both normalisations are 1.
    """
    limbs = [limb_bases(mech, limb, fk, origin) for limb in mech.limbs]
    n = origin.shape[0]
    J_a = np.zeros((n, mech.f, 6))
    for limb, bases in zip(mech.limbs, limbs):
        if limb.actuated is not None:
            k = mech.actuators.index(limb.dofs[limb.actuated])
            J_a[:, k] = bases.Wa
    J_c = np.concatenate([np.swapaxes(b.Wc, 1, 2) for b in limbs], axis=1)
    return GeneralizedJacobian(J_a, J_c, limbs)


def constraint_rank_at_reference(mech) -> int:
    """Rank of J_c at q = 0: the platform has ``6 - rank`` degrees of freedom."""
    kin = mech.kinematics
    theta = np.zeros((1, kin.ndof))
    if mech.floating:
        fk = kin.forward(theta, np.asarray(kin.R_place[kin.freeflyer])[None], kin.p_place[kin.freeflyer][None])
    else:
        fk = kin.forward(theta)
    plat = mech.platform
    _, origin = plat.world(fk.R[:, plat.joint], fk.p[:, plat.joint])
    rows = []
    for limb in mech.limbs:
        S = limb_screws(mech, limb, fk, origin)[0]
        if S.shape[1] == 0:
            rows.append(np.eye(6))
            continue
        U, s, _ = np.linalg.svd(S)
        rank = int((s > LIMB_TOL * s[0]).sum())
        if rank < S.shape[1]:
            from .errors import TopologyError

            raise TopologyError(
                f"limb '{limb.name}': its {S.shape[1]} joint screws are dependent at q = 0 (rank {rank}); "
                "a limb must not sit at a serial singularity in the reference configuration",
                mech.source,
            )
        rows.append(U[:, rank:].T)
    Jc = np.concatenate(rows, axis=0)
    if Jc.shape[0] == 0:
        return 0
    s = np.linalg.svd(Jc, compute_uv=False)
    return int((s > 1e-9 * max(1.0, s[0])).sum())
