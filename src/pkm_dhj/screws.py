"""Twist and wrench algebra, batched over poses.

Conventions (METHOD.md sec. 1), written once here:

* A twist ``$t = [v; w]`` (axis coordinates): ``v`` [m/s] is the velocity of the
  body point at the reference point O' (platform centre), ``w`` [rad/s] the
  angular velocity.  Unless said otherwise twists are expressed in frame R':
  origin O', axes parallel to the base frame R (world).
* A wrench ``$w = [f; tau]`` (ray coordinates): force [N] and moment about O' [N m].
* The pairing (virtual work, the reciprocal product) is the plain dot product
  ``<$w, $t> = f.v + tau.w``.  Pinocchio's ``Motion`` and ``Force`` are both
  ``[linear; angular]``, so this is ``np.dot`` on their ``.vector``.
* Unit screw of a revolute joint with unit axis ``s`` through point ``c``:
  ``[(c - O') x s; s]``; of a prismatic joint along ``s``: ``[s; 0]``.

Arrays of screws carry the pose index first: ``(N, 6)`` for one screw per pose,
``(N, 6, n)`` for ``n`` screws as columns.
"""

from __future__ import annotations

import numpy as np

from .batched import apply_q, cross, diagonal_ratio, householder_reflectors, row_of_inverse_upper


def revolute_screw(axis_world: np.ndarray, point_world: np.ndarray, origin_world: np.ndarray) -> np.ndarray:
    """Unit twist ``[(c - O') x s; s]`` of a revolute axis, (N, 6).

    Args:
        axis_world: unit axis ``s`` (N, 3), world axes.
        point_world: a point ``c`` of the axis (N, 3) [m].
        origin_world: the reference point O' (N, 3) [m].
    """
    return np.concatenate([cross(point_world - origin_world, axis_world), axis_world], axis=-1)


def prismatic_screw(axis_world: np.ndarray) -> np.ndarray:
    """Unit twist ``[s; 0]`` of a prismatic axis, (N, 6)."""
    return np.concatenate([axis_world, np.zeros_like(axis_world)], axis=-1)


def pairing(wrench: np.ndarray, twist: np.ndarray) -> np.ndarray:
    """Virtual work ``<$w, $t> = f.v + tau.w`` along the last axis."""
    return np.einsum("...i,...i->...", wrench, twist)


def to_platform_axes(twist_world_axes: np.ndarray, R_world_platform: np.ndarray) -> np.ndarray:
    """``Ad^T $t``: the same twist with its vectors expressed in R0 (paper eq. 10).

    ``Ad = [[R, 0], [0, R]]`` with ``R`` the orientation of R0 with respect to R';
    ``twist_world_axes`` is (N, 6, k); returns (N, 6, k).
    """
    Rt = np.swapaxes(R_world_platform, -1, -2)
    return np.concatenate([Rt @ twist_world_axes[:, :3], Rt @ twist_world_axes[:, 3:]], axis=1)


def reciprocal_bases(
    closure_wrenches: np.ndarray | None,
    tree_screws: np.ndarray,
    actuated: int | None = None,
    M: np.ndarray | None = None,
):
    """Constraint wrenches and actuation wrench of a limb (METHOD.md sec. 2, paper eq. 8).

    The limb's wrenches reciprocal to its implicit closure joint are the
    combinations ``W y`` of that joint's own constraint wrenches ``W``
    (6 x m).  Of those, the constraint wrenches of the limb are the ones also
    reciprocal to its tree joints: ``y`` in the left null space of the small
    matrix ``M = W^T S`` (m x n_t, S the tree joint screws).  With the QR
    factorisation ``M = Q [R; 0]``:

    * ``Wc = W Q[:, n_t:]``: a basis of ``Ta^perp``, dimension ``6 - n_i``;
    * the actuation wrench of tree joint ``actuated`` is ``W y_a`` with ``y_a``
      row ``actuated`` of the pseudo-inverse ``R^-1 Q_n^T``: it does unit work
      on that joint's screw and none on the limb's other joints.  Any other
      representative differs by a constraint wrench and gives the same J_pa
      (METHOD.md sec. 4).

    Args:
        closure_wrenches: ``W`` (N, 6, m), or None for a limb without closure
            (then ``W = I``).
        tree_screws: ``S`` (N, 6, n_t) unit twists of the limb's tree joints.
        actuated: index of the actuated joint among the tree joints, or None.

    Returns:
        ``Wc`` (N, 6, m - n_t), ``Wa`` (N, 6) or None, and a rank measure (N,) of
        M in [0, 1], zero where the limb's joint screws are dependent.
    """
    N, _, n = tree_screws.shape
    if M is None:  # the caller may pass M = W^T S when it has it
        M = tree_screws if closure_wrenches is None else np.swapaxes(closure_wrenches, 1, 2) @ tree_screws
    m = M.shape[1]
    if closure_wrenches is not None and m == 3 and n in (2, 3):  # a spherical closure: closed forms of 3 x n
        Y, Wa_y, conditioning = _three_row_bases(M, actuated)
        Wc = closure_wrenches @ Y
        Wa = None if Wa_y is None else np.einsum("nij,nj->ni", closure_wrenches, Wa_y)
        return Wc, Wa, conditioning
    V, beta, R = householder_reflectors(M)
    X = np.zeros((N, m, m - n + (actuated is not None)))
    X[:, n:, : m - n] = np.eye(m - n)
    if actuated is not None:
        X[:, :n, -1] = row_of_inverse_upper(R, actuated)
    Y = apply_q(V, beta, X)
    WY = Y if closure_wrenches is None else closure_wrenches @ Y
    Wa = WY[:, :, -1] if actuated is not None else None
    if not n:
        return WY[:, :, : m - n], Wa, np.ones(N)
    # R of the column-normalised M is R D (D = 1 / column norms): a rank measure free of the unit of length
    norms = np.linalg.norm(M, axis=1)
    scaled = R / np.where(norms > 0, norms, 1.0)[:, None, :]
    return WY[:, :, : m - n], Wa, diagonal_ratio(scaled)


def _three_row_bases(M: np.ndarray, actuated: int | None):
    """Left null space, pseudo-inverse row and a rank measure of 3 x n matrices (n = 2, 3).

    For n = 2 the null space is spanned by ``M_0 x M_1``; for n = 3 it is empty and
    the pseudo-inverse is the inverse, whose rows are cross products of columns
    over the determinant.  The rank measure is ``|M_0 x M_1| / (|M_0| |M_1|)``
    (n = 2) or ``|det M| / prod |M_j|`` (n = 3), in [0, 1], zero when the
    columns are dependent.
    """
    cols = [M[:, :, j] for j in range(M.shape[2])]
    norms = [np.linalg.norm(c, axis=1) for c in cols]
    if len(cols) == 2:
        c01 = cross(cols[0], cols[1])
        area = np.linalg.norm(c01, axis=1)
        conditioning = area / (norms[0] * norms[1])
        Y = (c01 / np.where(area > 0, area, 1.0)[:, None])[:, :, None]
        Wa_y = None
        if actuated is not None:  # row of (M^T M)^-1 M^T
            g00, g11 = norms[0] ** 2, norms[1] ** 2
            g01 = np.einsum("ni,ni->n", cols[0], cols[1])
            det = g00 * g11 - g01 * g01
            a, b = (g11, -g01) if actuated == 0 else (-g01, g00)
            Wa_y = (a[:, None] * cols[0] + b[:, None] * cols[1]) / det[:, None]
        return Y, Wa_y, conditioning
    c12, c20, c01 = cross(cols[1], cols[2]), cross(cols[2], cols[0]), cross(cols[0], cols[1])
    det = np.einsum("ni,ni->n", cols[0], c12)
    conditioning = np.abs(det) / (norms[0] * norms[1] * norms[2])
    Wa_y = None if actuated is None else (c12, c20, c01)[actuated] / det[:, None]
    return np.zeros((M.shape[0], 3, 0)), Wa_y, conditioning
