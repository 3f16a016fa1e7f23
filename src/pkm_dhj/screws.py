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


def revolute_screw(axis_world: np.ndarray, point_world: np.ndarray, origin_world: np.ndarray) -> np.ndarray:
    """Unit twist ``[(c - O') x s; s]`` of a revolute axis, (N, 6).

    Args:
        axis_world: unit axis ``s`` (N, 3), world axes.
        point_world: a point ``c`` of the axis (N, 3) [m].
        origin_world: the reference point O' (N, 3) [m].
    """
    return np.concatenate([np.cross(point_world - origin_world, axis_world), axis_world], axis=-1)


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


def reciprocal_bases(screws: np.ndarray):
    """Permission / constraint split of a limb's screw system (METHOD.md sec. 2).

    Args:
        screws: joint unit twists of the limb as columns, (N, 6, n).

    Returns:
        ``(U, s, Vt)`` of the SVD ``screws = U diag(s) Vt`` with ``U`` (N, 6, 6).
        The constraint wrenches ``Wc = Ta^perp`` are the columns ``U[:, :, n:]``
        (orthonormal, so the restriction screws ``Tc = Wc (Wc^T Wc)^-1 = Wc``).
    """
    return np.linalg.svd(screws, full_matrices=True)


def actuation_wrenches(U: np.ndarray, s: np.ndarray, Vt: np.ndarray, joint: int) -> np.ndarray:
    """Actuation wrench of joint ``joint`` of a limb, normalised (paper eq. 8, J_a row).

    The wrench is the row ``joint`` of the pseudo-inverse of the screw matrix:
    it does unit work on that joint's screw and none on the limb's other joints,
    and it is orthogonal to the constraint wrenches (any other representative
    differs by a constraint wrench and gives the same J_pa, METHOD.md sec. 4).
    Returns (N, 6).
    """
    n = s.shape[-1]
    return np.einsum("pk,pik->pi", Vt[:, :, joint] / s, U[:, :, :n])
