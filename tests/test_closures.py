"""Closure types: residual Jacobians against finite differences, screws reciprocal to wrenches."""

import numpy as np
import pinocchio as pin
import pytest

from pkm_dhj.closure import CLOSURE_TYPES, Closure, FrameRef
from pkm_dhj.screws import pairing

RNG = np.random.default_rng(21)


def make(kind: str) -> Closure:
    frame = FrameRef("f", 0, np.eye(3), np.zeros(3))
    axis = RNG.normal(size=3)
    axis /= np.linalg.norm(axis)
    R12_ref = pin.exp3(RNG.normal(size=3))
    helper = np.cross(R12_ref.T @ axis, RNG.normal(size=3))  # axis2 (frame2) normal to axis at q = 0
    axis2 = helper / np.linalg.norm(helper)
    return Closure("c", kind, frame, frame, axis, axis2, R12_ref)


def moved(R, p, twist, h):
    """Frame moved by h times the world twist [v; w] of its origin."""
    return pin.exp3(h * twist[3:]) @ R, p + h * twist[:3]


@pytest.mark.parametrize("kind", sorted(CLOSURE_TYPES))
def test_residual_jacobian_by_finite_differences(kind):
    closure = make(kind)
    R1, p1 = pin.exp3(RNG.normal(size=3)), RNG.normal(size=3)
    R2 = R1 @ closure.R12_ref @ pin.exp3(0.1 * RNG.normal(size=3))  # near, not at, the constraint
    p2 = p1 + 0.05 * RNG.normal(size=3)
    k = 4
    t1, t2 = RNG.normal(size=(6, k)), RNG.normal(size=(6, k))
    _, J = closure.residual_and_jacobian(R1[None], p1[None], t1[None], R2[None], p2[None], t2[None])
    h = 1e-6
    for col in range(k):
        res = []
        for sign in (1, -1):
            a = moved(R1, p1, t1[:, col], sign * h)
            b = moved(R2, p2, t2[:, col], sign * h)
            r, _ = closure.residual_and_jacobian(
                a[0][None], a[1][None], np.zeros((1, 6, 0)), b[0][None], b[1][None], np.zeros((1, 6, 0))
            )
            res.append(r[0])
        np.testing.assert_allclose(J[0, :, col], (res[0] - res[1]) / (2 * h), atol=1e-7)
    assert J.shape[1] == closure.n_constraints


@pytest.mark.parametrize("kind", sorted(CLOSURE_TYPES))
def test_implicit_joint_screws_are_reciprocal_to_its_wrenches(kind):
    closure = make(kind)
    R1 = pin.exp3(RNG.normal(size=3))[None]
    R2 = (R1[0] @ closure.R12_ref)[None]
    point, origin = RNG.normal(size=(1, 3)), RNG.normal(size=(1, 3))
    S = closure.screws(R1, R2, point, origin)[0]
    W = closure.wrenches(R1, R2, point, origin)[0]
    assert S.shape[1] + W.shape[1] == 6 and S.shape[1] == closure.n_permissions
    np.testing.assert_allclose(pairing(W.T[:, None, :], S.T[None, :, :]), 0.0, atol=1e-12)
    assert np.linalg.matrix_rank(np.hstack([S, W])) == 6
