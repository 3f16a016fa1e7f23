"""Orientation conventions of the platform, batched over poses.

Two conventions, each naming its three angles [rad]:

* ``"zxz"``: ``R = Rz(psi) Rx(theta) Rz(phi)`` (precession, nutation, spin), paper eq. 19.
* ``"rpy"``: ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (URDF roll-pitch-yaw).

``R`` is the orientation of the platform frame R0 with respect to the base frame
R (equivalently R', whose axes are parallel to R).  Arrays of angles have shape
``(N, 3)`` in the order of :data:`ORIENTATIONS`; rotations have shape ``(N, 3, 3)``.
"""

from __future__ import annotations

import numpy as np

ORIENTATIONS: dict[str, tuple[str, str, str]] = {
    "zxz": ("psi", "theta", "phi"),
    "rpy": ("roll", "pitch", "yaw"),
}

_AXIS = {"x": 0, "y": 1, "z": 2}
# Elementary rotation sequence (left to right) and, for each factor, which angle drives it.
_SEQUENCE = {"zxz": (("z", 0), ("x", 1), ("z", 2)), "rpy": (("z", 2), ("y", 1), ("x", 0))}


def elementary(axis: str, angle: np.ndarray) -> np.ndarray:
    """Rotations about a base axis by ``angle`` (shape (N,)) -> (N, 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    n = angle.shape[0]
    out = np.zeros((n, 3, 3))
    k = _AXIS[axis]
    i, j = (k + 1) % 3, (k + 2) % 3  # cyclic order: y z for x, z x for y, x y for z
    out[:, k, k] = 1.0
    out[:, i, i] = c
    out[:, j, j] = c
    out[:, i, j] = -s
    out[:, j, i] = s
    return out


def check_convention(convention: str) -> None:
    if convention not in ORIENTATIONS:
        raise ValueError(f"unknown orientation convention '{convention}'; expected one of {sorted(ORIENTATIONS)}")


def rotation(convention: str, angles: np.ndarray) -> np.ndarray:
    """Rotation matrices R_world_platform from angles (N, 3) [rad]; for zxz this is paper eq. 19."""
    check_convention(convention)
    if angles.shape[0] == 1:  # one pose: the same products on floats, without two dozen array calls
        cos, sin = np.cos(angles[0]).tolist(), np.sin(angles[0]).tolist()
        return np.array([_entries(convention, cos, sin)])
    cos = [np.cos(angles[:, k]) for k in range(3)]
    sin = [np.sin(angles[:, k]) for k in range(3)]
    out = np.empty((angles.shape[0], 3, 3))
    for i, row in enumerate(_entries(convention, cos, sin)):
        for j, entry in enumerate(row):
            out[:, i, j] = entry
    return out


def _entries(convention: str, cos, sin) -> list:
    """The rows of R from the cosines and sines of the angles (a, b, c): floats, or arrays of poses."""
    ca, cb, cc = cos
    sa, sb, sc = sin
    if convention == "zxz":  # paper eq. 19 with (a, b, c) = (psi, theta, phi)
        return [
            [ca * cc - sa * cb * sc, -ca * sc - sa * cb * cc, sa * sb],
            [sa * cc + ca * cb * sc, -sa * sc + ca * cb * cc, -ca * sb],
            [sb * sc, sb * cc, cb],
        ]
    # Rz(yaw) Ry(pitch) Rx(roll) with (a, b, c) = (roll, pitch, yaw)
    return [
        [cc * cb, cc * sb * sa - sc * ca, cc * sb * ca + sc * sa],
        [sc * cb, sc * sb * sa + cc * ca, sc * sb * ca - cc * sa],
        [-sb, cb * sa, cb * ca],
    ]


def angular_axes(convention: str, angles: np.ndarray) -> np.ndarray:
    """World angular velocity per unit rate of each angle: (N, 3 angles, 3) [rad/s per rad/s].

    For ``R = R_a R_b R_c`` the rates give ``w = e_a da + R_a e_b db + R_a R_b e_c dc``.
    """
    check_convention(convention)
    n = angles.shape[0]
    out = np.zeros((n, 3, 3))
    partial = np.broadcast_to(np.eye(3), (n, 3, 3))
    for axis, k in _SEQUENCE[convention]:
        out[:, k, :] = partial[:, :, _AXIS[axis]]
        partial = partial @ elementary(axis, angles[:, k])
    return out


def angles_from_rotation(convention: str, R: np.ndarray) -> np.ndarray:
    """Angles (N, 3) [rad] of rotations (N, 3, 3).

    At the gimbal lock of a convention (theta = 0 for zxz, pitch = +-90 deg for
    rpy) the split between the two coupled angles is not defined; the first of
    them is then set to zero.
    """
    check_convention(convention)
    out = np.zeros((R.shape[0], 3))
    if convention == "zxz":
        out[:, 1] = np.arccos(np.clip(R[:, 2, 2], -1.0, 1.0))
        out[:, 0] = np.arctan2(R[:, 0, 2], -R[:, 1, 2])
        out[:, 2] = np.arctan2(R[:, 2, 0], R[:, 2, 1])
        lock = np.abs(np.sin(out[:, 1])) < 1e-9
        out[lock, 0] = 0.0
        out[lock, 2] = np.arctan2(R[lock, 1, 0], R[lock, 0, 0]) * np.sign(R[lock, 2, 2])
    else:
        out[:, 1] = np.arcsin(np.clip(-R[:, 2, 0], -1.0, 1.0))
        out[:, 0] = np.arctan2(R[:, 2, 1], R[:, 2, 2])
        out[:, 2] = np.arctan2(R[:, 1, 0], R[:, 0, 0])
        lock = np.abs(np.cos(out[:, 1])) < 1e-9
        out[lock, 0] = 0.0
        out[lock, 2] = np.arctan2(-R[lock, 0, 1], R[lock, 1, 1])
    return out


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrix ``[v]x`` of one 3-vector, (3, 3)."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def rodrigues(w: np.ndarray) -> np.ndarray:
    """Rotation matrices ``exp([w]x)`` of rotation vectors w (N, 3) [rad], (N, 3, 3).

    SciPy's ``Rotation.from_rotvec`` (measured 5x faster than a numpy
    Rodrigues formula at N = 1024, and exact at small angles).
    """
    from scipy.spatial.transform import Rotation

    return Rotation.from_rotvec(w).as_matrix()


def vee_antisym(E: np.ndarray) -> np.ndarray:
    """``vee((E - E^T) / 2)`` of rotation matrices (N, 3, 3): sin(angle) * axis, (N, 3)."""
    return 0.5 * np.stack([E[:, 2, 1] - E[:, 1, 2], E[:, 0, 2] - E[:, 2, 0], E[:, 1, 0] - E[:, 0, 1]], axis=-1)
