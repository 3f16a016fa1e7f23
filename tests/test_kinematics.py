"""The batched kinematics and joint screws against Pinocchio itself."""

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import pkm_dhj
from pkm_dhj.jacobian import tree_screws

MODELS = Path(__file__).resolve().parent.parent / "models"
NAMES = ["3rps", "3rps_tree", "tricept"]


def random_configuration(mech, rng):
    """A random joint vector and free-flyer placement, as our arrays and as Pinocchio's q."""
    kin = mech.kinematics
    theta = rng.uniform(-0.4, 0.4, (1, kin.ndof))
    R_ff = p_ff = ff_q = None
    if kin.freeflyer is not None:
        M = pin.SE3(pin.exp3(rng.normal(size=3) * 0.3), rng.normal(size=3) * 0.2)
        M_joint = pin.SE3(kin.R_place[kin.freeflyer], kin.p_place[kin.freeflyer]) * M
        R_ff, p_ff = M_joint.rotation[None], M_joint.translation[None]
        ff_q = pin.SE3ToXYZQUAT(M)
    return theta, R_ff, p_ff, kin.pin_configuration(theta[0], ff_q)


@pytest.mark.parametrize("name", NAMES)
def test_forward_kinematics_matches_pinocchio(name):
    mech = pkm_dhj.load(MODELS / f"{name}.urdf")
    rng = np.random.default_rng(11)
    data = mech.model.createData()
    for _ in range(5):
        theta, R_ff, p_ff, q = random_configuration(mech, rng)
        fk = mech.kinematics.forward(theta, R_ff, p_ff)
        pin.forwardKinematics(mech.model, data, q)
        for j in range(1, mech.model.njoints):
            np.testing.assert_allclose(fk.R[0, j], data.oMi[j].rotation, atol=1e-12)
            np.testing.assert_allclose(fk.p[0, j], data.oMi[j].translation, atol=1e-12)


@pytest.mark.parametrize("name", NAMES)
def test_joint_screws_are_pinocchio_joint_jacobians(name):
    """Tree joint unit twists at O' (world axes) equal Pinocchio's WORLD joint Jacobian columns moved to O'."""
    mech = pkm_dhj.load(MODELS / f"{name}.urdf")
    rng = np.random.default_rng(5)
    data = mech.model.createData()
    kin = mech.kinematics
    for _ in range(3):
        theta, R_ff, p_ff, q = random_configuration(mech, rng)
        fk = kin.forward(theta, R_ff, p_ff)
        origin = rng.normal(size=(1, 3))
        J_world = pin.computeJointJacobians(mech.model, data, q)  # spatial twists at the world origin
        for limb in mech.limbs:
            S = tree_screws(mech, limb, fk, origin)[0]
            for col, (d, sign) in enumerate(zip(limb.dofs, limb.signs)):
                j = kin.joint_of_dof[d]
                v0, w = J_world[:3, mech.model.joints[j].idx_v], J_world[3:, mech.model.joints[j].idx_v]
                expected = np.concatenate([v0 + np.cross(w, origin[0]), w])  # v at O' = v at 0 + w x O'
                np.testing.assert_allclose(S[:, col], sign * expected, atol=1e-12)
