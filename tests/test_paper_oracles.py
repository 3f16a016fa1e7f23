"""The generic URDF pipeline against the paper's closed forms (:mod:`pkm_dhj.paper`).

3-RPS (sec. IV.A, eqs. 15-19 with eq. 12) and Tricept 3-UPS&UP (sec. IV.B,
eq. 20) at random poses of their task workspaces (fixed seed).  The oracle
module imports nothing else from pkm_dhj, so agreement here is evidence that
the generic pipeline (URDF -> closure solve -> screw bases -> J -> J_pa)
reproduces the paper.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj import paper

MODELS = Path(__file__).resolve().parent.parent / "models"
N_POSES = 30
TOL = 1e-9
RPS_ROWS = ["$1,20", "$2,20", "$3,20"]
LEGS = ("leg1_P", "leg2_P", "leg3_P")


def rel_err(got, want) -> float:
    got, want = np.asarray(got, float), np.asarray(want, float)
    return float(np.abs(got - want).max() / max(np.abs(want).max(), 1e-300))


def wrap(angle):
    return np.angle(np.exp(1j * np.asarray(angle)))


# ---------------------------------------------------------------------------------------------
# poses
# ---------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def rps_tasks():
    rng = np.random.default_rng(20110101)
    z = rng.uniform(0.5364, 0.7364, N_POSES)
    theta = rng.uniform(0.0, np.radians(40.0), N_POSES)
    psi = rng.uniform(0.0, 2.0 * np.pi, N_POSES)
    return z, theta, psi


@pytest.fixture(scope="module")
def tricept_tasks():
    rng = np.random.default_rng(20110102)
    radius = 0.5 * np.sqrt(rng.uniform(0.0, 1.0, N_POSES))
    angle = rng.uniform(0.0, 2.0 * np.pi, N_POSES)
    z = rng.uniform(1.0, 1.2, N_POSES)
    return radius * np.cos(angle), radius * np.sin(angle), z


PSI_STEP = np.radians(30.0)  # continuation step in psi [rad]


def _solve_by_continuation(mech, z, theta, psi, step=PSI_STEP):
    """Solve at (z, theta, psi) walking psi up from 0 in steps <= ``step``, each from the last solution.

    A direct solve starts from q = 0, where the parasitic phi is 0, so once
    psi passes about 90 deg Newton is nearer phi = pi - psi than the working
    mode phi = -psi: the floating layout then silently returns the other
    assembly mode (platform turned half a turn about its normal), and the tree
    layout lands on the half-turn zero of its pose closure and raises
    (see ``test_rps_direct_solve``).  Continuation in psi keeps phi near -psi.
    """
    conf = None
    for p in np.linspace(0.0, psi, max(1, int(np.ceil(psi / step))) + 1)[1:]:
        conf = pkm_dhj.solve_pose(mech, start=conf, z=z, theta=theta, psi=p)
    return conf


def _solve_rps(model: str, tasks):
    mech = pkm_dhj.load(MODELS / model)
    return [_solve_by_continuation(mech, z, t, p) for z, t, p in zip(*tasks, strict=True)]


@pytest.fixture(scope="module")
def rps_confs(rps_tasks):
    return {model: _solve_rps(model, rps_tasks) for model in ("3rps.urdf", "3rps_tree.urdf")}


@pytest.fixture(scope="module")
def tricept_confs(tricept_tasks):
    mech = pkm_dhj.load(MODELS / "tricept.urdf")
    return [pkm_dhj.solve_pose(mech, x=x, y=y, z=z) for x, y, z in zip(*tricept_tasks, strict=True)]


RPS_MODELS = pytest.mark.parametrize("model", ["3rps.urdf", "3rps_tree.urdf"])


# ---------------------------------------------------------------------------------------------
# the oracle itself (no generic code involved)
# ---------------------------------------------------------------------------------------------


def test_rps_oracle_closes_the_loops(rps_tasks):
    g = paper.rps_geometry(*rps_tasks)
    # every A_i in the plane of its leg, leg axis perpendicular to the R axis
    assert np.abs(np.einsum("nik,ik->ni", g.A, g.s1)).max() < 1e-15
    assert np.abs(np.einsum("nik,ik->ni", g.s2, g.s1)).max() < 1e-15
    _, theta, psi = rps_tasks
    half = paper.RPS_A / 2 * (1 - np.cos(theta))
    np.testing.assert_allclose(g.r[:, 0], -half * np.sin(2 * psi), atol=1e-15)
    np.testing.assert_allclose(g.r[:, 1], -half * np.cos(2 * psi), atol=1e-15)


def test_rps_oracle_wrenches_are_reciprocal_to_the_joint_screws(rps_tasks):
    g = paper.rps_geometry(*rps_tasks)
    J_a, J_c = paper.rps_generalized_jacobian(*rps_tasks)
    s1 = np.broadcast_to(g.s1, g.a.shape)
    screws = [np.concatenate([np.cross(g.a - g.q[..., None] * g.s2, s1), s1], -1)]  # R at B_i (eq. 15)
    for axis in np.eye(3):  # the S joint: any three independent axes through A_i
        e = np.broadcast_to(axis, g.a.shape)
        screws.append(np.concatenate([np.cross(g.a, e), e], -1))
    prismatic = np.concatenate([g.s2, np.zeros_like(g.s2)], -1)
    for screw in screws:
        assert np.abs((J_a * screw).sum(-1)).max() < 1e-14
        assert np.abs((J_c * screw).sum(-1)).max() < 1e-14
    np.testing.assert_allclose((J_a * prismatic).sum(-1), 1.0, atol=1e-14)
    assert np.abs((J_c * prismatic).sum(-1)).max() < 1e-14


def test_rps_oracle_J_pa_matches_finite_differences(rps_tasks):
    """J_pa maps the A_i velocities along the platform normal to the leg rates."""
    z, theta, psi = rps_tasks
    J_pa, _ = paper.rps_dhj(z, theta, psi)
    g0 = paper.rps_geometry(z, theta, psi)
    normal, h = g0.R[:, :, 2], 1e-6
    dq, dv = [], []
    for d in np.eye(3):
        gp = paper.rps_geometry(z + h * d[0], theta + h * d[1], psi + h * d[2])
        gm = paper.rps_geometry(z - h * d[0], theta - h * d[1], psi - h * d[2])
        dq.append((gp.q - gm.q) / (2 * h))
        dv.append(np.einsum("nik,nk->ni", (gp.A - gm.A) / (2 * h), normal))
    dq, dv = np.stack(dq, -1), np.stack(dv, -1)
    assert np.abs(J_pa @ dv - dq).max() < 1e-8


def test_tricept_oracle_constraints_and_finite_differences(tricept_tasks):
    g = paper.tricept_geometry(*tricept_tasks)
    np.testing.assert_allclose(g.R[:, :, 2], g.s34, atol=1e-15)
    np.testing.assert_allclose(g.r, g.q4[:, None] * g.s34, atol=1e-15)
    _, J_c = paper.tricept_generalized_jacobian(*tricept_tasks)
    to_o = -g.r  # O - O'
    up = [
        np.concatenate([np.cross(to_o, g.s14), g.s14], -1),
        np.concatenate([np.cross(to_o, g.s24), g.s24], -1),
        np.concatenate([g.s34, np.zeros_like(g.s34)], -1),
    ]
    for screw in up:
        assert np.abs(np.einsum("nrk,nk->nr", J_c, screw)).max() < 1e-14
    assert (np.linalg.matrix_rank(J_c) == 3).all()
    J_pa, _ = paper.tricept_dhj(*tricept_tasks)
    x, y, z = tricept_tasks
    h = 1e-6
    fd = []
    for d in np.eye(3):
        qp = paper.tricept_geometry(x + h * d[0], y + h * d[1], z + h * d[2]).q
        qm = paper.tricept_geometry(x - h * d[0], y - h * d[1], z - h * d[2]).q
        fd.append((qp - qm) / (2 * h))
    assert np.abs(J_pa - np.stack(fd, -1)).max() < 1e-8


# ---------------------------------------------------------------------------------------------
# (a) 3-RPS pose: parasitic motion, leg lengths, both layouts
# ---------------------------------------------------------------------------------------------


@RPS_MODELS
def test_rps_parasitic_motion(model, rps_confs, rps_tasks):
    r, R = paper.rps_pose(*rps_tasks)
    for k, conf in enumerate(rps_confs[model]):
        c = conf.coordinates
        assert abs(wrap(c["phi"] + c["psi"])) < TOL
        assert abs(c["x"] - r[k, 0]) < TOL and abs(c["y"] - r[k, 1]) < TOL
        np.testing.assert_allclose(conf.p_world_Oprime, r[k], rtol=0, atol=TOL)
        np.testing.assert_allclose(conf.R_world_platform, R[k], rtol=0, atol=TOL)


@RPS_MODELS
def test_rps_leg_lengths(model, rps_confs, rps_tasks):
    reference = paper.rps_geometry(0.6364, 0.0, 0.0).q[0]  # leg lengths at the URDF q = 0
    q = paper.rps_geometry(*rps_tasks).q
    for k, conf in enumerate(rps_confs[model]):
        got = reference + np.array([conf.actuators[leg] for leg in LEGS])
        np.testing.assert_allclose(got, q[k], rtol=0, atol=TOL)


@RPS_MODELS
@pytest.mark.parametrize("theta_deg, psi_deg", [(0.6, 100.0), (17.2, 180.0), (29.7, 268.9)])
def test_rps_direct_solve(model, theta_deg, psi_deg):
    """A cold solve stays in the reference assembly mode (phi = -psi) for any psi."""
    mech = pkm_dhj.load(MODELS / model)
    conf = pkm_dhj.solve_pose(mech, z=0.6364, theta=np.radians(theta_deg), psi=np.radians(psi_deg))
    _, R = paper.rps_pose(0.6364, np.radians(theta_deg), np.radians(psi_deg))
    np.testing.assert_allclose(conf.R_world_platform, R[0], rtol=0, atol=TOL)


def test_rps_direct_solve_small_psi():
    """Below the half-way point the direct solve finds the working mode in both layouts."""
    for model in ("3rps.urdf", "3rps_tree.urdf"):
        mech = pkm_dhj.load(MODELS / model)
        for psi in np.radians([0.0, 45.0, 80.0, 290.0, 340.0]):
            conf = pkm_dhj.solve_pose(mech, z=0.6364, theta=np.radians(20.0), psi=psi)
            _, R = paper.rps_pose(0.6364, np.radians(20.0), psi)
            np.testing.assert_allclose(conf.R_world_platform, R[0], rtol=0, atol=TOL)


def test_rps_layouts_agree(rps_confs):
    for floating, tree in zip(rps_confs["3rps.urdf"], rps_confs["3rps_tree.urdf"], strict=True):
        for key, value in floating.coordinates.items():
            if key in ("psi", "phi"):
                assert abs(wrap(value - tree.coordinates[key])) < TOL
            else:
                assert abs(value - tree.coordinates[key]) < TOL
        for leg in LEGS:
            assert abs(floating.actuators[leg] - tree.actuators[leg]) < TOL
        df, dt = floating.dexterity(), tree.dexterity()
        assert rel_err(dt.J_pa, df.J_pa) < TOL
        assert abs(dt.kappa - df.kappa) < TOL * df.kappa


# ---------------------------------------------------------------------------------------------
# (b) 3-RPS eq. 17 and eq. 12
# ---------------------------------------------------------------------------------------------


def _null_space(M: np.ndarray) -> np.ndarray:
    _, sv, vt = np.linalg.svd(M)
    return vt[np.sum(sv > 1e-12 * sv[0]) :].T


@RPS_MODELS
def test_rps_generalized_jacobian(model, rps_confs, rps_tasks):
    J_a, J_c = paper.rps_generalized_jacobian(*rps_tasks)
    for k, conf in enumerate(rps_confs[model]):
        gj = conf.generalized_jacobian()
        B = _null_space(J_c[k])  # permitted twists (6, 3)
        assert B.shape == (6, 3)
        # actuation rows: equal on the permitted twists (they may differ by a constraint wrench)
        np.testing.assert_allclose(gj.J_a[0] @ B, J_a[k] @ B, rtol=0, atol=TOL)
        # constraint rows: same line, any scale, limb by limb
        limbs = {limb.name.split("_")[0]: limb for limb in gj.limbs}
        assert sorted(limbs) == ["leg1", "leg2", "leg3"]
        for i in range(3):
            Wc = limbs[f"leg{i + 1}"].Wc[0]
            assert Wc.shape == (6, 1)
            w = Wc[:, 0]
            cos = w @ J_c[k, i] / (np.linalg.norm(w) * np.linalg.norm(J_c[k, i]))
            assert abs(abs(cos) - 1.0) < TOL
        # all generic constraint rows lie in the paper's constraint space, and span it
        assert gj.J_c.shape == (1, 3, 6)
        assert np.abs(gj.J_c[0] @ B).max() < TOL * np.abs(gj.J_c[0]).max()
        assert np.linalg.matrix_rank(gj.J_c[0], tol=1e-9) == 3


@RPS_MODELS
def test_rps_dhj_default(model, rps_confs, rps_tasks):
    J_pa, kappa = paper.rps_dhj(*rps_tasks)
    for k, conf in enumerate(rps_confs[model]):
        d = conf.dexterity()
        assert d.method == "eq12" and tuple(d.rows) == tuple(RPS_ROWS)
        assert rel_err(d.J_pa, J_pa[k]) < TOL
        assert abs(d.kappa - kappa[k]) < TOL * kappa[k]


def test_rps_dhj_explicit_eq12_rows(rps_confs, rps_tasks):
    J_pa, kappa = paper.rps_dhj(*rps_tasks)
    for k, conf in enumerate(rps_confs["3rps.urdf"]):
        d = conf.dexterity(method="eq12", rows=RPS_ROWS, p=paper.RPS_A)
        assert rel_err(d.J_pa, J_pa[k]) < TOL
        assert abs(d.kappa - kappa[k]) < TOL * kappa[k]
        np.testing.assert_allclose(d.singular_values, np.linalg.svd(J_pa[k], compute_uv=False), rtol=TOL)


# ---------------------------------------------------------------------------------------------
# (c) Tricept
# ---------------------------------------------------------------------------------------------


def test_tricept_orientation_from_the_universal_joint(tricept_confs, tricept_tasks):
    r, R = paper.tricept_pose(*tricept_tasks)
    for k, conf in enumerate(tricept_confs):
        p = conf.p_world_Oprime
        np.testing.assert_allclose(p, r[k], rtol=0, atol=TOL)
        np.testing.assert_allclose(conf.R_world_platform[:, 2], p / np.linalg.norm(p), rtol=0, atol=TOL)
        np.testing.assert_allclose(conf.R_world_platform, R[k], rtol=0, atol=TOL)


def test_tricept_leg_lengths(tricept_confs, tricept_tasks):
    reference = paper.tricept_geometry(0.0, 0.0, 1.1).q[0]
    g = paper.tricept_geometry(*tricept_tasks)
    for k, conf in enumerate(tricept_confs):
        got = reference + np.array([conf.actuators[leg] for leg in LEGS])
        np.testing.assert_allclose(got, g.q[k], rtol=0, atol=TOL)
        assert abs(conf.joints["center_P"] - (g.q4[k] - 1.1)) < TOL


def test_tricept_generalized_jacobian(tricept_confs, tricept_tasks):
    J_a, J_c = paper.tricept_generalized_jacobian(*tricept_tasks)
    for k, conf in enumerate(tricept_confs):
        gj = conf.generalized_jacobian()
        # UPS limbs have no constraint wrench: the actuation wrench is unique
        np.testing.assert_allclose(gj.J_a[0], J_a[k], rtol=0, atol=1e-12)
        # the UP limb's constraint space equals the span of the eq. 20 constraint rows
        assert gj.J_c.shape == (1, 3, 6)
        B = _null_space(J_c[k])
        assert np.abs(gj.J_c[0] @ B).max() < TOL * np.abs(gj.J_c[0]).max()
        assert np.linalg.matrix_rank(gj.J_c[0], tol=1e-9) == 3


def test_tricept_dhj_eq20(tricept_confs, tricept_tasks):
    J_pa, kappa = paper.tricept_dhj(*tricept_tasks)
    for k, conf in enumerate(tricept_confs):
        d = conf.dexterity()
        assert d.method == "eq14"
        assert rel_err(d.J_pa, J_pa[k]) < TOL
        assert abs(d.kappa - kappa[k]) < TOL * kappa[k]


def test_tricept_eq12_with_O_prime_rows_is_eq20_rotated(tricept_confs, tricept_tasks):
    """Rows $0,10 $0,20 $0,30 give v_pa = R^T v, so J_pa(eq. 12) = J_pa(eq. 20) R (METHOD.md sec. 3)."""
    J_pa, kappa = paper.tricept_dhj(*tricept_tasks)
    _, R = paper.tricept_pose(*tricept_tasks)
    for k, conf in enumerate(tricept_confs):
        d = conf.dexterity(method="eq12", rows=["$0,10", "$0,20", "$0,30"])
        assert rel_err(d.J_pa, J_pa[k] @ R[k]) < TOL
        assert abs(d.kappa - kappa[k]) < TOL * kappa[k]
