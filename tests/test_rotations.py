"""Orientation conventions against Pinocchio and scipy, and their round trips."""

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

from pkm_dhj.rotations import angles_from_rotation, angular_axes, elementary, rotation

RNG = np.random.default_rng(7)


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_elementary_rotations_are_right_handed(axis):
    angle = RNG.uniform(-3, 3, 5)
    expected = Rotation.from_euler(axis, angle[:, None]).as_matrix()
    np.testing.assert_allclose(elementary(axis, angle), expected, atol=1e-15)


def test_rpy_matches_pinocchio():
    angles = RNG.uniform(-1.2, 1.2, (20, 3))
    R = rotation("rpy", angles)
    for k in range(20):
        np.testing.assert_allclose(R[k], pin.rpy.rpyToMatrix(*angles[k]), atol=1e-14)


def test_zxz_matches_paper_eq19():
    psi, theta, phi = RNG.uniform(-3, 3, (3, 10))
    c, s = np.cos, np.sin
    R = rotation("zxz", np.stack([psi, theta, phi], axis=1))
    eq19 = np.array(
        [
            [
                c(psi) * c(phi) - s(psi) * c(theta) * s(phi),
                -c(psi) * s(phi) - s(psi) * c(theta) * c(phi),
                s(psi) * s(theta),
            ],
            [
                s(psi) * c(phi) + c(psi) * c(theta) * s(phi),
                -s(psi) * s(phi) + c(psi) * c(theta) * c(phi),
                -c(psi) * s(theta),
            ],
            [s(theta) * s(phi), s(theta) * c(phi), c(theta)],
        ]
    ).transpose(2, 0, 1)
    np.testing.assert_allclose(R, eq19, atol=1e-14)


@pytest.mark.parametrize(
    "convention, limits", [("zxz", [(-3, 3), (0.05, 3.0), (-3, 3)]), ("rpy", [(-3, 3), (-1.5, 1.5), (-3, 3)])]
)
def test_angles_round_trip(convention, limits):
    angles = np.stack([RNG.uniform(lo, hi, 50) for lo, hi in limits], axis=1)
    back = angles_from_rotation(convention, rotation(convention, angles))
    np.testing.assert_allclose(rotation(convention, back), rotation(convention, angles), atol=1e-13)
    np.testing.assert_allclose(back, angles, atol=1e-12)


@pytest.mark.parametrize("convention", ["zxz", "rpy"])
def test_angular_axes_by_finite_differences(convention):
    angles = RNG.uniform(-1, 1, (5, 3))
    axes = angular_axes(convention, angles)
    h = 1e-6
    for k in range(3):
        step = np.zeros(3)
        step[k] = h
        dR = (rotation(convention, angles + step) - rotation(convention, angles - step)) / (2 * h)
        W = dR @ np.swapaxes(rotation(convention, angles), 1, 2)  # [w]x
        w = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], axis=1)
        np.testing.assert_allclose(w, axes[:, k], atol=1e-8)


@pytest.mark.parametrize("convention", ["zxz", "rpy"])
def test_one_pose_is_rotated_as_in_a_batch(convention):
    """The one-pose path of ``rotation`` (floats) gives the batch's matrices (numpy arrays) to rounding."""
    angles = np.random.default_rng(3).uniform(-7.0, 7.0, (200, 3))
    batch = rotation(convention, angles)
    one = np.concatenate([rotation(convention, angles[i : i + 1]) for i in range(len(angles))])
    assert one.shape == batch.shape == (200, 3, 3)
    np.testing.assert_allclose(one, batch, rtol=0, atol=4e-16)
