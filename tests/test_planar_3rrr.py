"""The planar 3-RRR (models/3rrr.urdf): revolute actuators, revolute closures, an overconstrained J.

Oracle: the classical planar velocity equations of the 3-RRR (for leg i with
base joint A_i, elbow B_i and platform joint C_i, all axes along z):
``(C_i - B_i) . v_C = k . ((B_i - A_i) x (C_i - B_i)) qdot_i``.
"""

from pathlib import Path

import numpy as np
import pytest

import pkm_dhj

MODEL = Path(__file__).resolve().parent.parent / "models" / "3rrr.urdf"
RB, RP, LINK, Z0 = 0.5, 0.15, 0.25, 0.05
K = np.array([0.0, 0.0, 1.0])


@pytest.fixture(scope="module")
def mech():
    return pkm_dhj.load(MODEL)


def leg_points(x, y, yaw):
    """A_i, B_i, C_i (3, 3) from the platform pose, elbows on the reference side."""
    out = []
    for i in range(3):
        angle = np.pi / 2 + i * 2 * np.pi / 3
        radial = np.array([np.cos(angle), np.sin(angle), 0.0])
        A = RB * radial + [0, 0, Z0]
        c0 = RP * radial
        C = np.array([x, y, Z0]) + np.array(
            [np.cos(yaw) * c0[0] - np.sin(yaw) * c0[1], np.sin(yaw) * c0[0] + np.cos(yaw) * c0[1], 0.0]
        )
        d = np.linalg.norm(C - A)
        u = (C - A) / d
        B = (A + C) / 2 - np.sqrt(LINK**2 - d**2 / 4) * np.cross(K, u)
        out.append((A, B, C))
    return out


def closed_form_J_pa(x, y, yaw):
    """J_pa with rows $1,10 $2,10 $3,10 (tangential velocities of the platform joints)."""
    Jx, Jq, P = np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3))
    for i, (A, B, C) in enumerate(leg_points(x, y, yaw)):
        c = C - np.array([x, y, Z0])
        Jx[i] = [(C - B)[0], (C - B)[1], np.cross(c, C - B)[2]]
        Jq[i, i] = K @ np.cross(B - A, C - B)
        e = np.cross(K, c) / np.linalg.norm(c)  # tangential axis at P_i = C_i (p = RP)
        P[i] = [e[0], e[1], RP]
    return np.linalg.inv(Jq) @ Jx @ np.linalg.inv(P)


POSES = [(0.0, 0.0, 0.0), (0.03, -0.02, 0.1), (-0.04, 0.01, -0.25), (0.02, 0.04, 0.3)]


@pytest.mark.parametrize("pose", POSES)
def test_kappa_and_J_pa_match_the_planar_closed_form(mech, pose):
    x, y, yaw = pose
    conf = pkm_dhj.solve_pose(mech, x=x, y=y, yaw=yaw)
    assert conf.coordinates["z"] == pytest.approx(Z0, abs=1e-12)
    assert abs(conf.coordinates["roll"]) < 1e-12 and abs(conf.coordinates["pitch"]) < 1e-12
    d = conf.dexterity()
    expected = closed_form_J_pa(x, y, yaw)
    np.testing.assert_allclose(d.J_pa, expected, rtol=1e-9, atol=1e-9)
    assert d.kappa == pytest.approx(np.linalg.cond(expected), rel=1e-9)
    assert d.rows == ("$1,10", "$2,10", "$3,10")


def test_overconstrained_generalized_jacobian(mech):
    conf = pkm_dhj.solve_pose(mech, x=0.03, y=-0.02, yaw=0.1)
    gj = conf.generalized_jacobian()
    assert gj.J.shape == (1, 12, 6)  # 3 actuation rows + 3 limbs x 3 constraint rows
    assert np.linalg.matrix_rank(gj.J_c[0], tol=1e-9) == 3
    # the least-squares twist map of eq. 12 solves J t = [qdot; 0] exactly
    from pkm_dhj.homogeneous import twist_map

    G = twist_map(gj.J, gj.J_a)[0]
    np.testing.assert_allclose(gj.J[0] @ G, np.vstack([np.eye(3), np.zeros((9, 3))]), atol=1e-10)


def test_revolute_actuation_units(mech):
    d = pkm_dhj.solve_pose(mech, x=0.0, y=0.0, yaw=0.0).dexterity()
    assert not d.dimensionless and d.spec.units.unit == "1/m"


@pytest.mark.filterwarnings("ignore:.* m across:UserWarning")  # (a model in mm read as metres: on purpose)
def test_kappa_invariant_to_the_unit_of_length(mech):
    """J_pa is in 1/m: its singular values scale with the unit, its condition number does not."""
    import re

    text = MODEL.read_text()

    def scale(match):
        values = [float(v) * 1000 for v in match.group(2).split()]
        return f'{match.group(1)}="{" ".join(repr(v) for v in values)}"'

    scaled = re.sub(
        r'(xyz|radius|length)="([^"]+)"',
        lambda m: (
            scale(m) if m.group(1) != "xyz" or "axis" not in text[max(0, m.start() - 8) : m.start()] else m.group(0)
        ),
        text,
    )
    mm = pkm_dhj.loads(scaled, source="3rrr-mm")
    a = pkm_dhj.solve_pose(mech, x=0.03, y=-0.02, yaw=0.1).dexterity()
    b = pkm_dhj.solve_pose(mm, x=30.0, y=-20.0, yaw=0.1).dexterity()
    assert b.kappa == pytest.approx(a.kappa, rel=1e-9)
    np.testing.assert_allclose(b.singular_values * 1000, a.singular_values, rtol=1e-9)
