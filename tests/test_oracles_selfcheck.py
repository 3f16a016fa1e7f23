"""Self-checks of the closed-form oracles (tests/oracles.py) and of the generated URDF assemblies.

Nothing here imports pkm_dhj: the URDF files are checked with pinocchio directly, the oracles
against themselves (loop closure, finite differences of their own inverse kinematics, eq. 12
invariance) and against the URDF files (the oracle's joint values close the URDF loops at random
task poses, so the duplicated dimensions agree with scripts/make_models.py).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import oracles as o
import pinocchio as pin
import pytest

MODELS = Path(__file__).resolve().parent.parent / "models"
NAMES = ("delta", "stewart", "3prs", "spm")
NS = "{urn:pkm-dhj:1}"
FD_STEP = 1e-6
FD_POSES = 8
KAPPA_MAX = 50.0


def rel_err(got, want) -> float:
    got, want = np.asarray(got, float), np.asarray(want, float)
    return float(np.abs(got - want).max() / max(float(np.abs(want).max()), 1e-300))


# ---------------------------------------------------------------------------------------------
# URDF helpers (pinocchio only)
# ---------------------------------------------------------------------------------------------


class Urdf:
    """A generated model: pinocchio model, the pkm: elements, frame lookups."""

    def __init__(self, name: str):
        self.name = name
        self.text = (MODELS / f"{name}.urdf").read_text()
        self.model = pin.buildModelFromXML(self.text)
        self.data = self.model.createData()
        root = ET.fromstring(self.text)
        self.closures = [el.attrib for el in root.findall(f"{NS}closure")]
        self.actuated = [el.get("joint") for el in root.findall(f"{NS}actuated")]
        self.task = root.find(f"{NS}task").attrib
        self.jacobian = root.find(f"{NS}jacobian").attrib
        self.platform = root.find(f"{NS}platform").get("link")
        self.joint_types = {el.get("name"): el.get("type") for el in root.findall("joint")}
        self.ff = self.model.getJointId("platform_joint")
        self.fk(pin.neutral(self.model))
        # closure frame2 axis in frame2 coordinates, from the assembled configuration
        self.axis2 = {}
        for c in self.closures:
            if c["type"] == "revolute":
                R1, R2 = self.pose(c["frame1"]).rotation, self.pose(c["frame2"]).rotation
                self.axis2[c["name"]] = R2.T @ R1 @ self.axis(c)

    @staticmethod
    def axis(closure) -> np.ndarray:
        return o.unit([float(t) for t in closure["axis"].split()])

    def frame(self, name: str) -> int:
        return self.model.getFrameId(name, pin.BODY)

    def fk(self, q) -> None:
        pin.framesForwardKinematics(self.model, self.data, q)

    def pose(self, frame: str) -> pin.SE3:
        return self.data.oMf[self.frame(frame)]

    def one_dof_joints(self) -> list[str]:
        return [self.model.names[j] for j in range(1, self.model.njoints) if j != self.ff]

    def configuration(self, result: o.OracleResult, spins=None) -> np.ndarray:
        """Pinocchio configuration of an oracle result: its joint values plus the platform pose."""
        model = self.model
        q = pin.neutral(model)
        assert set(result.joints) == set(self.one_dof_joints())
        for name, value in result.joints.items():
            q[model.joints[model.getJointId(name)].idx_q] = value
        for name, value in (spins or {}).items():
            q[model.joints[model.getJointId(name)].idx_q] = value
        placement = model.jointPlacements[self.ff]
        assert np.allclose(placement.rotation, np.eye(3), atol=0)
        k = model.joints[self.ff].idx_q
        q[k : k + 3] = result.origin - placement.translation
        q[k + 3 : k + 7] = pin.Quaternion(result.R).coeffs()
        return q

    def closure_gaps(self) -> tuple[float, float]:
        """Largest origin gap [m] and revolute axis disagreement over all closures."""
        gap, axis_gap = 0.0, 0.0
        for c in self.closures:
            M1, M2 = self.pose(c["frame1"]), self.pose(c["frame2"])
            gap = max(gap, float(np.linalg.norm(M1.translation - M2.translation)))
            if c["type"] == "revolute":
                a1 = M1.rotation @ self.axis(c)
                a2 = M2.rotation @ self.axis2[c["name"]]
                axis_gap = max(axis_gap, float(np.linalg.norm(a1 - a2)))
        return gap, axis_gap

    def world_axis(self, joint: str, q) -> np.ndarray:
        """Unit axis of a one-DOF joint in the world frame at configuration q."""
        jid = self.model.getJointId(joint)
        pin.computeJointJacobians(self.model, self.data, q)
        col = pin.getJointJacobian(self.model, self.data, jid, pin.ReferenceFrame.WORLD)[
            :, self.model.joints[jid].idx_v
        ]
        vec = col[3:] if np.linalg.norm(col[3:]) > 1e-12 else col[:3]
        return vec / np.linalg.norm(vec)


@pytest.fixture(scope="module", params=NAMES)
def urdf(request) -> Urdf:
    return Urdf(request.param)


def poses(name: str, n: int, seed: int = 2011) -> np.ndarray:
    return o.SAMPLERS[name](np.random.default_rng(seed), n)


# ---------------------------------------------------------------------------------------------
# (a) the URDF files: build, assembled at q = 0, the declared structure
# ---------------------------------------------------------------------------------------------


def test_urdf_builds_and_closes_at_neutral(urdf):
    model = urdf.model
    assert model.joints[urdf.ff].shortname() == "JointModelFreeFlyer"
    assert model.parents[urdf.ff] == 0
    assert model.frames[urdf.frame(urdf.platform)].parentJoint == urdf.ff
    kinds = {t for n, t in urdf.joint_types.items() if n != "platform_joint"}
    assert kinds <= {"revolute", "prismatic", "fixed"}
    assert model.nq == len(urdf.one_dof_joints()) + 7
    gap, axis_gap = urdf.closure_gaps()
    assert gap < 1e-12
    assert axis_gap < 1e-12
    for c in urdf.closures:
        if c["type"] == "revolute":  # frames parallel at q = 0: the axis is the same in both
            assert np.linalg.norm(urdf.axis2[c["name"]] - urdf.axis(c)) < 1e-12


def test_urdf_declares_what_the_oracle_assumes(urdf):
    name = urdf.name
    assert tuple(urdf.actuated) == o.ACTUATORS[name]
    assert tuple(urdf.task["coordinates"].split()) == o.TASKS[name]
    assert urdf.jacobian["method"] == "eq12"
    expected_closures = {"delta": 6, "stewart": 6, "3prs": 3, "spm": 3}[name]
    assert len(urdf.closures) == expected_closures
    ref = o.ORACLES[name](*o.REFERENCE_TASKS[name])
    if "radius" in urdf.jacobian:
        assert float(urdf.jacobian["radius"]) == pytest.approx(ref.p, abs=1e-12)
    if "angles" in urdf.jacobian:
        assert np.allclose([float(t) for t in urdf.jacobian["angles"].split()], ref.beta, atol=1e-11)
    # the platform frame O' at q = 0 is the oracle's reference O', with no rotation
    M = urdf.pose(urdf.platform)
    assert np.abs(M.translation - ref.origin).max() < 1e-12
    assert np.abs(M.rotation - np.eye(3)).max() == 0.0


def test_urdf_geometry_matches_oracle_dimensions(urdf):
    """Joint placements and axes at q = 0 against the oracle's reference geometry."""
    name, q0 = urdf.name, pin.neutral(urdf.model)
    ref = o.ORACLES[name](*o.REFERENCE_TASKS[name])
    urdf.fk(q0)
    oMi = {n: urdf.data.oMi[urdf.model.getJointId(n)].translation for n in urdf.one_dof_joints()}
    tol = 1e-11
    if name == "delta":
        theta0 = o.delta_reference_angles()
        assert np.all(np.cos(theta0) > 0.9)  # elbows out, arms near the horizontal
        for i in (1, 2, 3):
            g = o.delta_limb(i)
            assert np.abs(oMi[f"arm{i}_R"] - g["C"]).max() < tol
            assert np.abs(urdf.world_axis(f"arm{i}_R", q0) - g["u"]).max() < tol
            for j in (1, 2):
                elbow, tip = o.delta_rod_ends(i, j, ref.origin, theta0[i - 1])
                assert np.abs(oMi[f"rod{i}{j}_S1"] - elbow).max() < tol
                assert np.abs(urdf.pose(f"platform_P{i}{j}").translation - tip).max() < tol
                s0 = (tip - elbow) / o.DELTA["rod"]
                assert np.abs(urdf.world_axis(f"rod{i}{j}_S1", q0) - g["u"]).max() < tol
                assert np.abs(urdf.world_axis(f"rod{i}{j}_S3", q0) - s0).max() < tol
                assert abs(urdf.world_axis(f"rod{i}{j}_S2", q0) @ s0) < tol
    elif name == "stewart":
        B, _ = o.stewart_joints()
        _, S0 = o.stewart_reference_legs()
        for i in range(1, 7):
            assert np.abs(oMi[f"leg{i}_U1"] - B[i - 1]).max() < tol
            assert np.abs(urdf.pose(f"platform_A{i}").translation - ref.points[f"A{i}"]).max() < tol
            assert np.abs(urdf.world_axis(f"leg{i}_P", q0) - S0[i - 1]).max() < tol
            assert np.abs(urdf.world_axis(f"leg{i}_U1", q0) - o.stewart_u1(S0[i - 1])).max() < tol
    elif name == "3prs":
        for i in (1, 2, 3):
            g = o.prs_limb(i)
            assert np.abs(oMi[f"leg{i}_P"] - ref.points[f"R{i}"]).max() < tol
            assert np.abs(urdf.world_axis(f"leg{i}_P", q0) - o.EZ).max() < tol
            assert np.abs(urdf.world_axis(f"leg{i}_R", q0) - g["u"]).max() < tol
            assert np.abs(urdf.pose(f"platform_A{i}").translation - ref.points[f"A{i}"]).max() < tol
    else:
        U, W, V = o.spm_axes()
        centre, r = o.spm_centre(), o.SPM["r"]
        for k in range(3):
            i = k + 1
            assert np.abs(oMi[f"leg{i}_R1"] - (centre + r * U[k])).max() < tol
            assert np.abs(oMi[f"leg{i}_R2"] - (centre + r * W[k])).max() < tol
            assert np.abs(urdf.pose(f"platform_C{i}").translation - (centre + r * V[k])).max() < tol
            assert np.abs(urdf.world_axis(f"leg{i}_R1", q0) - U[k]).max() < tol
            assert np.abs(urdf.world_axis(f"leg{i}_R2", q0) - W[k]).max() < tol
            closure = next(c for c in urdf.closures if c["name"] == f"leg{i}_R3")
            assert np.abs(urdf.axis(closure) - V[k]).max() < tol
            # every axis passes through the centre, at right angles within the limb
            assert abs(U[k] @ W[k]) < 1e-15 and abs(W[k] @ V[k]) < 1e-15 and abs(U[k] @ V[k]) < 1e-15


def test_oracle_joint_values_close_the_urdf_loops(urdf):
    """At random task poses, the oracle's joint values and platform pose close every URDF closure."""
    name = urdf.name
    for task in poses(name, 25, seed=7):
        res = o.ORACLES[name](*task)
        urdf.fk(urdf.configuration(res))
        gap, axis_gap = urdf.closure_gaps()
        assert gap < 1e-10, (name, task, gap)
        assert axis_gap < 1e-10, (name, task, axis_gap)
        M = urdf.pose(urdf.platform)
        assert np.abs(M.translation - res.origin).max() < 1e-12
        assert np.abs(M.rotation - res.R).max() < 1e-12


def test_delta_rod_spins_are_idle():
    urdf = Urdf("delta")
    rng = np.random.default_rng(3)
    for task in poses("delta", 5, seed=8):
        res = o.delta(*task)
        spins = {f"rod{i}{j}_S3": rng.uniform(-3.0, 3.0) for i in (1, 2, 3) for j in (1, 2)}
        urdf.fk(urdf.configuration(res, spins))
        assert urdf.closure_gaps()[0] < 1e-10


def test_joint_limits_contain_the_workspace(urdf):
    """Every joint value over the documented workspace is inside its URDF limits, with 5 % margin."""
    name, model = urdf.name, urdf.model
    values: dict[str, list[float]] = {}
    samples = poses(name, 400, seed=11)
    for task in samples:
        for joint, value in o.ORACLES[name](*task).joints.items():
            values.setdefault(joint, []).append(value)
    for joint, vals in values.items():
        k = model.joints[model.getJointId(joint)].idx_q
        lo, hi = float(model.lowerPositionLimit[k]), float(model.upperPositionLimit[k])
        margin = 0.05 * (hi - lo)
        assert lo + margin < min(vals) and max(vals) < hi - margin, (joint, lo, hi, min(vals), max(vals))


# ---------------------------------------------------------------------------------------------
# (b) loop closure of the oracles' own inverse kinematics
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
def test_inverse_kinematics_closes_the_loops(name):
    for task in poses(name, 40, seed=5):
        res = o.ORACLES[name](*task)
        if name == "delta":
            theta0 = o.delta_reference_angles()
            for i in (1, 2, 3):
                g = o.delta_limb(i)
                turn = o.axis_angle(g["u"], res.q[i - 1])
                for j in (1, 2):
                    elbow0, _ = o.delta_rod_ends(i, j, [0.0, 0.0, o.DELTA["z0"]], theta0[i - 1])
                    elbow = g["C"] + turn @ (elbow0 - g["C"])  # forward kinematics of the arm
                    offset = (0.5 if j == 1 else -0.5) * o.DELTA["width"] * g["u"]
                    tip = res.origin + o.DELTA["platform_radius"] * g["r"] + offset
                    assert abs(np.linalg.norm(tip - elbow) - o.DELTA["rod"]) < 1e-12
            assert np.abs(res.R - np.eye(3)).max() == 0.0
        elif name == "stewart":
            B, A0 = o.stewart_joints()
            L0, _ = o.stewart_reference_legs()
            for i in range(6):
                A = res.origin + res.R @ A0[i]
                assert abs(np.linalg.norm(A - B[i]) - (L0[i] + res.q[i])) < 1e-12
        elif name == "3prs":
            h0 = o.prs_reference_height()
            x, y, phi = res.extra["parasitic"]
            assert abs(o.wrap(phi + task[2])) < 1e-12  # phi = -psi for this geometry
            for i in (1, 2, 3):
                g = o.prs_limb(i)
                A = res.origin + res.R @ g["A0"]
                centre = g["rail"] + (h0 + res.q[i - 1]) * o.EZ
                assert abs(np.linalg.norm(A - centre) - o.PRS["link"]) < 1e-12
                assert abs(g["u"] @ (A - centre)) < 1e-12  # A_i in the plane of its R joint
        else:
            U, W0, V0 = o.spm_axes()
            for k in range(3):
                w = o.axis_angle(U[k], res.q[k]) @ W0[k]
                v = res.R @ V0[k]
                assert abs(U[k] @ w - math.cos(o.SPM["alpha1"])) < 1e-12
                assert abs(w @ v - math.cos(o.SPM["alpha2"])) < 1e-12
            assert np.abs(res.origin - o.spm_centre()).max() == 0.0


# ---------------------------------------------------------------------------------------------
# (c) velocity relations against finite differences of the oracles' own inverse kinematics
# ---------------------------------------------------------------------------------------------


def vee(S: np.ndarray) -> np.ndarray:
    return np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]]) / 2.0


@pytest.mark.parametrize("name", NAMES)
def test_velocities_against_finite_differences(name):
    oracle = o.ORACLES[name]
    for task in poses(name, FD_POSES, seed=13):
        res = oracle(*task)
        f = len(task)
        dq, twist, v_pa = np.zeros((f, f)), np.zeros((6, f)), np.zeros((f, f))
        for k in range(f):
            step = np.zeros(f)
            step[k] = FD_STEP
            plus, minus = oracle(*(task + step)), oracle(*(task - step))
            dq[:, k] = (plus.q - minus.q) / (2 * FD_STEP)
            twist[:3, k] = (plus.origin - minus.origin) / (2 * FD_STEP)
            twist[3:, k] = vee((plus.R - minus.R) / (2 * FD_STEP) @ res.R.T)
            for row_index, row in enumerate(res.rows):  # point velocities along platform-fixed axes
                point, axis = o.point_and_axis(row, res.p, res.beta)
                moved = (plus.origin + plus.R @ point) - (minus.origin + minus.R @ point)
                v_pa[row_index, k] = (res.R @ axis) @ moved / (2 * FD_STEP)
        assert rel_err(res.J_a @ twist, dq) < 1e-6, name
        if res.J_c.shape[0]:
            assert np.abs(res.J_c @ twist).max() < 1e-6 * np.abs(twist).max()
        assert rel_err(res.J_pa @ v_pa, dq) < 1e-6, name
        if name == "delta":
            assert np.abs(twist[3:]).max() == 0.0
            assert rel_err(res.extra["J_pa_classical"] @ twist[:3], dq) < 1e-6
        if name == "spm":
            assert np.abs(twist[:3]).max() == 0.0
            assert rel_err(res.extra["classical"] @ twist[3:], dq) < 1e-6


# ---------------------------------------------------------------------------------------------
# (d) the reference pose is q = 0; eq. 12 properties; conditioning over the workspaces
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
def test_reference_pose_is_q_zero(name):
    res = o.ORACLES[name](*o.REFERENCE_TASKS[name])
    assert np.abs(res.q).max() < 1e-12
    assert max(abs(v) for v in res.joints.values()) < 1e-12
    assert np.abs(res.R - np.eye(3)).max() < 1e-15
    assert res.kappa < 3.0


@pytest.mark.parametrize("name", NAMES)
def test_eq12_ignores_the_representative_of_the_actuation_wrenches(name):
    """METHOD.md sec. 4: adding constraint wrenches to J_a or scaling J_c leaves J_pa unchanged."""
    rng = np.random.default_rng(17)
    for task in poses(name, 5, seed=19):
        res = o.ORACLES[name](*task)
        if not res.J_c.shape[0]:
            continue
        J_a = res.J_a + rng.normal(size=(res.J_a.shape[0], res.J_c.shape[0])) @ res.J_c
        J_c = np.diag(rng.uniform(0.5, 2.0, res.J_c.shape[0])) @ res.J_c
        J_pa = o.eq12(np.vstack([J_a, J_c]), J_a, res.R, res.rows, res.p, res.beta)
        assert rel_err(J_pa, res.J_pa) < 1e-10


def test_eq12_partitioned_cross_check_for_pure_translation():
    """Delta: rows $0,10 $0,20 $0,30 give J_q^-1 J_x exactly (eq. 14 with no rotation)."""
    for task in poses("delta", 10, seed=23):
        res = o.delta(*task)
        assert rel_err(res.J_pa, res.extra["J_pa_classical"]) < 1e-12


@pytest.mark.parametrize("name", NAMES)
def test_workspace_is_well_conditioned(name):
    kappas = []
    for task in poses(name, 300, seed=29):
        res = o.ORACLES[name](*task)
        assert np.linalg.matrix_rank(res.J) == 6
        if res.J_c.shape[0]:
            assert np.linalg.matrix_rank(res.J_c) == 6 - len(task)
        kappas.append(res.kappa)
    assert np.all(np.isfinite(kappas))
    assert max(kappas) < KAPPA_MAX, (name, max(kappas))


def test_candidate_rows_are_unit_forces():
    beta = o.PAPER_BETA
    rows = o.point_rows(o.CANDIDATE_ROWS, 0.3, beta)
    assert rows.shape == (11, 6)
    assert np.allclose(np.linalg.norm(rows[:, :3], axis=1), 1.0)
    assert np.allclose(np.einsum("ij,ij->i", rows[:, :3], rows[:, 3:]), 0.0)  # zero pitch
    # the 3R row set is the systematic choice: orthonormal moments at p = 1
    moments = o.point_rows(o.ROWS_3R, 1.0, beta)[:, 3:]
    assert np.allclose(np.linalg.svd(moments, compute_uv=False), 1.0)


def test_rotation_conventions():
    a, b, c = 0.3, -0.4, 0.5
    assert np.allclose(o.rotation_rpy(a, b, c), o.rot_z(c) @ o.rot_y(b) @ o.rot_x(a))
    assert np.allclose(o.rotation_zxz(a, b, c), o.rot_z(a) @ o.rot_x(b) @ o.rot_z(c))
    assert np.allclose(o.axis_angle([0, 0, 1], 0.7), o.rot_z(0.7))
    R = o.rotation_rpy(a, b, c)
    assert np.allclose(pin.rpy.rpyToMatrix(a, b, c), R)  # URDF roll-pitch-yaw, as pinocchio reads it
