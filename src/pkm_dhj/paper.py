"""Closed forms of the paper's two examples, used as oracles and by the benchmark.

Liu, Huang and Chetwynd (IEEE T-RO 27(1), 2011), section IV works two examples
by hand: the 3-RPS mechanism (IV.A, eqs. 15-19 with eq. 12) and the Tricept
3-UPS&UP module (IV.B, eq. 20).  This module writes those formulas straight
from the paper, vectorised over N poses with plain numpy, and deliberately
imports nothing from the rest of :mod:`pkm_dhj`: it is an independent oracle
for the generic URDF pipeline (``tests/test_paper_oracles.py``) and a fast
reference for the benchmark.

Conventions (METHOD.md sec. 1): lengths in metres, angles in radians.  Twists
are ``[v; w]`` with ``v`` the velocity of the platform point at O' and ``w``
the angular velocity, both in world axes (frame R'); wrenches are ``[f; tau]``
with the moment about O'; the pairing is the plain dot product.  Every array
has the pose index first: vectors are ``(N, 3)``, per-limb vectors
``(N, 3, 3)`` indexed ``[pose, limb, component]``, matrices ``(N, 3, 3)``
and Jacobians ``(N, rows, 6)``.

Dimensions are the reconstructions of METHOD.md sec. 6 (the paper's tables are
lost): 3-RPS a = 0.250 m, b = 0.125 m; Tricept a = 0.225 m, b = 0.500 m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

RPS_A = 0.250  # 3-RPS platform joint circle radius [m]
RPS_B = 0.125  # 3-RPS base joint circle radius [m]
TRICEPT_A = 0.225  # Tricept platform joint circle radius [m]
TRICEPT_B = 0.500  # Tricept base joint circle radius [m]

E_Z = np.array([0.0, 0.0, 1.0])


def limb_angles() -> np.ndarray:
    """beta_i = 11 pi/6 - (i - 1) 2 pi/3, i = 1, 2, 3 (after eq. 18) [rad], shape (3,)."""
    i = np.arange(1, 4)
    return 11.0 * np.pi / 6.0 - (i - 1) * 2.0 * np.pi / 3.0


def radial(radius: float) -> np.ndarray:
    """Joint centres on a circle: radius [cos beta_i, sin beta_i, 0] [m], shape (3 limbs, 3)."""
    beta = limb_angles()
    return radius * np.stack([np.cos(beta), np.sin(beta), np.zeros(3)], axis=-1)


def tangent() -> np.ndarray:
    """Unit tangents [-sin beta_i, cos beta_i, 0] of the joint circles, shape (3 limbs, 3)."""
    beta = limb_angles()
    return np.stack([-np.sin(beta), np.cos(beta), np.zeros(3)], axis=-1)


def _unit(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = np.linalg.norm(v, axis=-1)
    return v / n[..., None], n


def _rows(f: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Stack force and moment parts into wrench rows [f; tau], (..., 6)."""
    return np.concatenate([f, tau], axis=-1)


def _cond(M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    sv = np.linalg.svd(M, compute_uv=False)
    return sv, sv[..., 0] / sv[..., -1]


# ----------------------------------------------------------------------------------------------
# 3-RPS (section IV.A)
# ----------------------------------------------------------------------------------------------


def euler_zxz(psi, theta, phi) -> np.ndarray:
    """Eq. 19: R = Rz(psi) Rx(theta) Rz(phi), orientation of R0 w.r.t. R' (dimensionless), (N, 3, 3).

    psi precession, theta nutation, phi body rotation [rad], broadcast to (N,).
    """
    psi, theta, phi = np.broadcast_arrays(*(np.atleast_1d(np.asarray(x, float)) for x in (psi, theta, phi)))
    cps, sps = np.cos(psi), np.sin(psi)
    cth, sth = np.cos(theta), np.sin(theta)
    cph, sph = np.cos(phi), np.sin(phi)
    R = np.empty(psi.shape + (3, 3))
    R[..., 0, 0] = cps * cph - sps * cth * sph
    R[..., 0, 1] = -cps * sph - sps * cth * cph
    R[..., 0, 2] = sps * sth
    R[..., 1, 0] = sps * cph + cps * cth * sph
    R[..., 1, 1] = -sps * sph + cps * cth * cph
    R[..., 1, 2] = -cps * sth
    R[..., 2, 0] = sth * sph
    R[..., 2, 1] = sth * cph
    R[..., 2, 2] = cth
    return R


def rps_pose(z, theta, psi, a: float = RPS_A, b: float = RPS_B) -> tuple[np.ndarray, np.ndarray]:
    """Platform pose of the 3-RPS from its task coordinates (sec. IV.A, eq. 19 with phi = -psi).

    Each S centre A_i = r + R a_i0 must stay in the plane of its leg, the plane
    through B_i normal to the R axis s_1,i.  Since B_i . s_1,i = 0 this reads
    ``(r + R a_i0) . s_1,i = 0``: three equations, linear in the parasitic
    x, y (s_1,i has no z component), consistent when phi = -psi.  The
    least-squares solution is closed-form because sum_i s_1,i s_1,i^T = 3/2 diag(1, 1, 0)::

        [x, y] = -2/3 sum_i ((R a_i0) . s_1,i) s_1,i[:2]

    which for these beta_i works out to x = -(a/2)(1 - cos theta) sin 2 psi,
    y = -(a/2)(1 - cos theta) cos 2 psi.

    Args:
        z: height of O' [m]; theta, psi: nutation and precession [rad]; broadcast to (N,).
        a, b: platform and base joint circle radii [m] (b does not enter the pose).

    Returns:
        r (N, 3) position of O' [m], R (N, 3, 3) platform orientation.
    """
    z, theta, psi = np.broadcast_arrays(*(np.atleast_1d(np.asarray(x, float)) for x in (z, theta, psi)))
    R = euler_zxz(psi, theta, -psi)
    s1 = tangent()  # (3 limbs, 3)
    a_i = np.einsum("njk,ik->nij", R, radial(a))  # R a_i0, (N, 3 limbs, 3)
    c = np.einsum("nik,ik->ni", a_i, s1)  # (R a_i0) . s_1,i
    xy = -2.0 / 3.0 * np.einsum("ni,ik->nk", c, s1[:, :2])
    r = np.concatenate([xy, z[:, None]], axis=-1)
    return r, R


@dataclass
class RpsGeometry:
    """Vectors of the 3-RPS at N poses, world axes, [m] or unit; limb index second.

    Attributes:
        r: O' (N, 3).  R: orientation (N, 3, 3).
        a: a_i = O'A_i = R a_i0 (N, 3, 3).  A: joint centres A_i (N, 3, 3).
        B: base joint centres B_i (3, 3).
        q: leg lengths q_i = |A_i - B_i| (N, 3).
        s1: R joint axes s_1,i (3, 3), fixed in the base.  s2: leg axes s_2,i (N, 3, 3).
    """

    r: np.ndarray
    R: np.ndarray
    a: np.ndarray
    A: np.ndarray
    B: np.ndarray
    q: np.ndarray
    s1: np.ndarray
    s2: np.ndarray


def rps_geometry(z, theta, psi, a: float = RPS_A, b: float = RPS_B) -> RpsGeometry:
    """Sec. IV.A after eq. 15: a_i = O'A_i, q_i s_2,i = B_iA_i, s_1,i tangent at B_i [m]."""
    r, R = rps_pose(z, theta, psi, a, b)
    a_i = np.einsum("njk,ik->nij", R, radial(a))
    A = r[:, None, :] + a_i
    B = radial(b)
    s2, q = _unit(A - B[None])
    return RpsGeometry(r, R, a_i, A, B, q, tangent(), s2)


def rps_generalized_jacobian(z, theta, psi, a: float = RPS_A, b: float = RPS_B) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 17 (from eq. 16): J_a rows [s_2,i; a_i x s_2,i], J_c rows [s_1,i; a_i x s_1,i] / q_i.

    J_a is dimensionless on the force part and [m] on the moment part; J_c is
    [1/m] and [dimensionless].  Both are (N, 3, 6), rows ordered by limb.
    """
    g = rps_geometry(z, theta, psi, a, b)
    J_a = _rows(g.s2, np.cross(g.a, g.s2))
    s1 = np.broadcast_to(g.s1, g.a.shape)
    J_c = _rows(s1, np.cross(g.a, s1)) / g.q[..., None]
    return J_a, J_c


def rps_J_pa0(a: float = RPS_A) -> np.ndarray:
    """Eq. 18: rows $_i,20 = [e; a_i0 x e], e = [0, 0, 1], points A_i (p = a) in R0, (3, 6)."""
    e = np.broadcast_to(E_Z, (3, 3))
    return _rows(e, np.cross(radial(a), e))


def adjoint_transpose(R: np.ndarray) -> np.ndarray:
    """Ad^T of eq. 10: twist [v; w] in R' -> [R^T v; R^T w] in R0, (N, 6, 6)."""
    N = R.shape[0]
    out = np.zeros((N, 6, 6))
    Rt = np.swapaxes(R, -1, -2)
    out[:, :3, :3] = Rt
    out[:, 3:, 3:] = Rt
    return out


def rps_dhj(z, theta, psi, a: float = RPS_A, b: float = RPS_B) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 12 with eqs. 17-19: J_pa = [J_pa0 Ad^T (J^T J)^-1 J_a^T]^-1 and kappa = cond(J_pa).

    ``J_pa v_pa = qdot_a`` with v_pa the velocities of the A_i along the
    platform normal and qdot_a the leg rates, so J_pa is dimensionless.

    Returns:
        J_pa (N, 3, 3), kappa (N,) (2-norm condition number).
    """
    J_a, J_c = rps_generalized_jacobian(z, theta, psi, a, b)
    _, R = rps_pose(z, theta, psi, a, b)
    J = np.concatenate([J_a, J_c], axis=1)  # (N, 6, 6)
    JtJ = np.swapaxes(J, -1, -2) @ J
    twists = np.linalg.solve(JtJ, np.swapaxes(J_a, -1, -2))  # (J^T J)^-1 J_a^T, (N, 6, 3)
    inv_J_pa = rps_J_pa0(a)[None] @ adjoint_transpose(R) @ twists
    J_pa = np.linalg.inv(inv_J_pa)
    return J_pa, _cond(J_pa)[1]


# ----------------------------------------------------------------------------------------------
# Tricept 3-UPS&UP (section IV.B)
# ----------------------------------------------------------------------------------------------


def rot_x(angle) -> np.ndarray:
    """Rotation about x by ``angle`` [rad], (N, 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    R = np.zeros(np.shape(angle) + (3, 3))
    R[..., 0, 0] = 1.0
    R[..., 1, 1], R[..., 1, 2] = c, -s
    R[..., 2, 1], R[..., 2, 2] = s, c
    return R


def rot_y(angle) -> np.ndarray:
    """Rotation about y by ``angle`` [rad], (N, 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    R = np.zeros(np.shape(angle) + (3, 3))
    R[..., 1, 1] = 1.0
    R[..., 0, 0], R[..., 0, 2] = c, s
    R[..., 2, 0], R[..., 2, 2] = -s, c
    return R


def tricept_universal_angles(x, y, z) -> tuple[np.ndarray, np.ndarray]:
    """Angles of the passive UP limb's universal joint at O pointing its sleeve at O' [rad], (N,) each.

    R = Rx(alpha) Ry(beta) maps z onto [sin beta, -sin alpha cos beta,
    cos alpha cos beta] = OO'/|OO'|, so alpha = atan2(-y, z) and
    beta = atan2(x, sqrt(y^2 + z^2)).
    """
    x, y, z = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, float)) for v in (x, y, z)))
    return np.arctan2(-y, z), np.arctan2(x, np.hypot(y, z))


def tricept_pose(x, y, z) -> tuple[np.ndarray, np.ndarray]:
    """Platform pose of the Tricept from O' = (x, y, z) [m] (sec. IV.B).

    The UP limb's sleeve is fixed to the platform, which is parallel to the
    base at x = y = 0, so R = Rx(alpha) Ry(beta) (:func:`tricept_universal_angles`).

    Returns:
        r (N, 3) [m], R (N, 3, 3).
    """
    x, y, z = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, float)) for v in (x, y, z)))
    alpha, beta = tricept_universal_angles(x, y, z)
    return np.stack([x, y, z], axis=-1), rot_x(alpha) @ rot_y(beta)


@dataclass
class TriceptGeometry:
    """Vectors of the Tricept at N poses, world axes, [m] or unit.

    Attributes:
        r: O' (N, 3).  R: orientation (N, 3, 3).
        a: a_i = O'A_i (N, 3, 3).  A: S centres (N, 3, 3).  B: U centres (3, 3).
        s3: UPS leg axes s_3,i = (A_i - B_i)/q_i (N, 3, 3).  q: leg lengths (N, 3).
        s14, s24, s34: UP limb axes (N, 3): U axes and the prismatic axis OO'/|OO'|.
        q4: |OO'| (N,).  n14 = s_1,4 x s_2,4, n24 = s_2,4 x s_3,4 (N, 3).
    """

    r: np.ndarray
    R: np.ndarray
    a: np.ndarray
    A: np.ndarray
    B: np.ndarray
    s3: np.ndarray
    q: np.ndarray
    s14: np.ndarray
    s24: np.ndarray
    s34: np.ndarray
    q4: np.ndarray
    n14: np.ndarray
    n24: np.ndarray


def tricept_geometry(x, y, z, a: float = TRICEPT_A, b: float = TRICEPT_B) -> TriceptGeometry:
    """Sec. IV.B after eq. 20: a_i, s_3,i, q_i; s_1,4 = x, s_2,4 = Rx(alpha) y, q_4 s_3,4 = OO'."""
    r, R = tricept_pose(x, y, z)
    alpha, _ = tricept_universal_angles(x, y, z)
    a_i = np.einsum("njk,ik->nij", R, radial(a))
    A = r[:, None, :] + a_i
    B = radial(b)
    s3, q = _unit(A - B[None])
    s34, q4 = _unit(r)
    s14 = np.broadcast_to(np.array([1.0, 0.0, 0.0]), r.shape).copy()
    s24 = np.stack([np.zeros_like(alpha), np.cos(alpha), np.sin(alpha)], axis=-1)
    return TriceptGeometry(r, R, a_i, A, B, s3, q, s14, s24, s34, q4, np.cross(s14, s24), np.cross(s24, s34))


def tricept_blocks(x, y, z, a: float = TRICEPT_A, b: float = TRICEPT_B) -> dict[str, np.ndarray]:
    """The four blocks of eq. 20 (eq. 13 partition), each (N, 3, 3).

    J_vv rows s_3,i (dimensionless), J_vw rows a_i x s_3,i [m] (the UPS
    actuation wrenches [s_3,i; a_i x s_3,i]); J_wv rows [0, s_2,4, n_2,4] and
    J_ww rows [n_1,4, -q_4 s_3,4 x s_2,4, -q_4 s_3,4 x n_2,4] [m] (the UP
    limb's constraint wrenches: a couple along n_1,4 and forces along s_2,4 and
    n_2,4 through O).
    """
    g = tricept_geometry(x, y, z, a, b)
    zero = np.zeros_like(g.s24)
    return {
        "vv": g.s3,
        "vw": np.cross(g.a, g.s3),
        "wv": np.stack([zero, g.s24, g.n24], axis=1),
        "ww": np.stack(
            [g.n14, -g.q4[:, None] * np.cross(g.s34, g.s24), -g.q4[:, None] * np.cross(g.s34, g.n24)], axis=1
        ),
    }


def tricept_generalized_jacobian(x, y, z, a: float = TRICEPT_A, b: float = TRICEPT_B) -> tuple[np.ndarray, np.ndarray]:
    """J_a = [J_vv, J_vw] (N, 3, 6) and the UP constraint rows J_c = [J_wv, J_ww] (N, 3, 6) of eq. 20."""
    k = tricept_blocks(x, y, z, a, b)
    return np.concatenate([k["vv"], k["vw"]], axis=-1), np.concatenate([k["wv"], k["ww"]], axis=-1)


def tricept_dhj(x, y, z, a: float = TRICEPT_A, b: float = TRICEPT_B) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 20: J_pa = J_vv - J_vw J_ww^-1 J_wv, with J_pa v = qdot_a (v of O' in world axes).

    Dimensionless (leg rates per velocity of O').

    Returns:
        J_pa (N, 3, 3), kappa (N,).
    """
    k = tricept_blocks(x, y, z, a, b)
    J_pa = k["vv"] - k["vw"] @ np.linalg.solve(k["ww"], k["wv"])
    return J_pa, _cond(J_pa)[1]
