"""Any loop topology (METHOD.md sec. 7): the graph derivation of J against independent oracles.

* Delta (parallelogram forearms of S-S rods, idle spins), Stewart 6-UPS, 3-PRS
  and a spherical 3-RRR wrist against the closed forms of ``tests/oracles.py``
  (pure numpy, no pkm_dhj) at 50 random poses each: kappa and J_pa to 1e-9.
* Per-limb (sec. 2) and graph (sec. 7) derivations agree on every model made
  of serial limbs.
* A serial arm (the UR5 of example-robot-data, loaded from the installed
  package's own file): J_a is the inverse of Pinocchio's frame Jacobian.
* Internal mobilities, generic mobility at a singular reference, and the
  refusals of the graph analysis.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from oracles import ACTUATORS, ORACLES, SAMPLERS

import pkm_dhj
import pkm_dhj.graph
from pkm_dhj import ClosureError, MobilityError, TopologyError

RTOL = 1e-9
N_POSES = 50
SERIAL_LIMB_MODELS = ("3rps", "3rps_tree", "tricept", "3rrr", "stewart", "3prs", "spm")
UR5 = "package://example-robot-data/robots/ur_description/urdf/ur5_robot.urdf"
UR5_JOINTS = (
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
)


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


@pytest.fixture(scope="module")
def models(mechanisms):
    out = dict(mechanisms)
    for name in ("delta", "stewart", "3prs", "spm"):
        out[name] = pkm_dhj.load(f"models/{name}.urdf")
    return out


@pytest.mark.parametrize("name", ["delta", "stewart", "3prs", "spm"])
def test_model_against_its_closed_form(models, name):
    """kappa, J_pa and the actuator values of the pipeline equal the model's own closed forms."""
    mech = models[name]
    rng = np.random.default_rng(2011)
    for task in SAMPLERS[name](rng, N_POSES):
        pose = dict(zip(mech.task, map(float, task)))
        conf = pkm_dhj.solve_pose(mech, **pose)
        d = conf.dexterity()
        o = ORACLES[name](*task, rows=d.rows, p=d.spec.p, beta=d.spec.beta)
        assert d.kappa == pytest.approx(o.kappa, rel=RTOL), (name, pose)
        assert _relative(d.J_pa, o.J_pa) < RTOL, (name, pose)
        q = np.array([conf.actuators[a] for a in ACTUATORS[name]])
        assert np.abs(q - o.q).max() < 1e-9, (name, pose)


@pytest.mark.parametrize("name", SERIAL_LIMB_MODELS)
def test_limb_and_graph_derivations_agree(models, name):
    """Sec. 2 (limb screw systems) and sec. 7 (loop velocity equations) give the same J_pa."""
    mech = models[name]
    assert mech.topology == "limbs"
    ref = pkm_dhj.analysis.reference_solution(mech)
    rng = np.random.default_rng(7)
    # poses a random feasible motion away from the reference, through the forward problem
    for _ in range(10):
        values = {a: float(v) for a, v in zip(mech.actuator_names, rng.uniform(-0.03, 0.03, mech.f))}
        conf = pkm_dhj.solve_forward(mech, **values)
        limbs = conf.dexterity(derivation="limbs")
        graph = conf.dexterity(derivation="graph")
        assert graph.kappa == pytest.approx(limbs.kappa, rel=RTOL), (name, values)
        assert _relative(graph.J_pa, limbs.J_pa) < RTOL, (name, values)
        J_graph = conf.generalized_jacobian("graph")
        assert J_graph.J.shape[1:] == (6, 6) and J_graph.limbs == []
    assert ref.converged[0]


def test_graph_J_annihilates_feasible_twists_and_returns_rates(models):
    """J $t = [qdot_a; 0] on the feasible twists (eq. 8), checked by the forward problem's finite differences."""
    mech = models["delta"]
    conf = pkm_dhj.solve_pose(mech, x=0.05, y=-0.03, z=-0.48)
    J = conf.generalized_jacobian().J[0]
    h = 1e-6
    for k, name in enumerate(mech.actuator_names):
        moved = []
        for sign in (1, -1):
            values = dict(conf.actuators)
            values[name] += sign * h
            moved.append(pkm_dhj.solve_forward(mech, start=conf, **values))
        v = (moved[0].p_world_Oprime - moved[1].p_world_Oprime) / (2 * h)
        R = moved[0].R_world_platform @ moved[1].R_world_platform.T
        w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / (4 * h)
        rates = J @ np.concatenate([v, w])
        expected = np.zeros(6)
        expected[k] = 1.0
        assert np.abs(rates - expected).max() < 1e-6, (name, rates)


def test_idle_spins_of_ss_rods(models):
    """Delta: six S-S rods, one idle spin each, mobility 3; the spins are reported rod by rod."""
    mech = models["delta"]
    st = mech.structure
    assert mech.topology == "graph" and mech.mobility == 3 and mech.f == 3
    assert st.idle == 6 and mech.idle == 6
    rods = sorted({name.split("_")[0] for joints in st.idle_joints for name in joints})
    assert rods == [f"rod{i}{j}" for i in (1, 2, 3) for j in (1, 2)]
    assert all(len({n.split("_")[0] for n in joints}) == 1 for joints in st.idle_joints)
    assert st.n_feasible == 9


def test_delta_sweep_cells_equal_single_poses(models):
    """Sweeps run unchanged on the graph path; every ok cell equals an independent cold single-pose solve."""
    from pkm_dhj.workspace import sweep

    mech = models["delta"]
    ds = sweep(mech, ["x=-0.1:0.1:5", "y=-0.1:0.1:4", "z=-0.5:-0.4:3"], progress=False)
    status = ds["status"].values
    assert (status == 0).all()
    kappa = ds["kappa"].values
    for idx in np.ndindex(kappa.shape):
        pose = {name: float(ds[name].values[i]) for name, i in zip(ds["kappa"].dims, idx)}
        single = pkm_dhj.solve_pose(mech, **pose).dexterity().kappa
        assert kappa[idx] == pytest.approx(single, rel=1e-9), pose


def test_delta_forward_of_inverse(models):
    mech = models["delta"]
    conf = pkm_dhj.solve_pose(mech, x=0.08, y=0.02, z=-0.52)
    back = pkm_dhj.solve_forward(mech, **conf.actuators)
    assert np.abs(back.p_world_Oprime - conf.p_world_Oprime).max() < 1e-10
    assert np.abs(back.R_world_platform - np.eye(3)).max() < 1e-10


# ---------------------------------------------------------------------------
# a serial arm from example-robot-data, loaded from the package's own file
# ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def ur5():
    return pkm_dhj.load(UR5, platform="tool0", task="x y z roll pitch yaw", orientation="rpy", actuated=UR5_JOINTS)


def test_ur5_loads_at_its_singular_reference(ur5):
    st = ur5.structure
    assert ur5.topology == "graph" and ur5.mobility == 6 and ur5.idle == 0
    assert st.reference_singular  # stretched out at q = 0: rank 5 there
    assert st.n_constraints == 0 and st.n_rates == 6


def _J_a_is_the_inverse_frame_jacobian(mech, joints, frame_name: str, seed: int) -> None:
    """One limb, all joints actuated: N = I, T = the frame Jacobian, S = I, so J_a = T^-1 (METHOD.md sec. 7)."""
    model = mech.model
    data = model.createData()
    frame = model.getFrameId(frame_name)
    rng = np.random.default_rng(seed)
    idx_q = [model.joints[model.getJointId(j)].idx_q for j in joints]
    lower, upper = model.lowerPositionLimit[idx_q], model.upperPositionLimit[idx_q]
    checked = 0
    for _ in range(N_POSES):
        q = rng.uniform(np.maximum(lower, -np.pi), np.minimum(upper, np.pi))
        conf = pkm_dhj.solve_forward(mech, **dict(zip(joints, q)))
        J_a = conf.generalized_jacobian().J_a[0]
        pin.computeJointJacobians(model, data, conf.pinocchio_q())
        pin.updateFramePlacements(model, data)
        jac = pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)[
            :, [model.joints[model.getJointId(j)].idx_v for j in joints]
        ]
        if np.linalg.cond(jac) > 1e6:
            continue
        assert _relative(J_a, np.linalg.inv(jac)) < RTOL
        assert np.abs(conf.p_world_Oprime - data.oMf[frame].translation).max() < 1e-12
        checked += 1
    assert checked > N_POSES // 2


def test_ur5_J_a_is_the_inverse_frame_jacobian(ur5):
    _J_a_is_the_inverse_frame_jacobian(ur5, UR5_JOINTS, "tool0", seed=3)


def test_ur5_kappa_from_the_command_line(capsys):
    from pkm_dhj.cli import main

    values = [f"{j}={v}" for j, v in zip(UR5_JOINTS, (0.3, -1.0, 1.2, -0.5, 0.7, 0.1))]
    status = main(
        [
            "kappa",
            UR5,
            "--platform",
            "tool0",
            "--task",
            "x,y,z,roll,pitch,yaw",
            "--orientation",
            "rpy",
            "--actuated",
            ",".join(UR5_JOINTS),
            "--actuators",
            *values,
            "--p",
            "100mm",
            "--json",
        ]
    )
    assert status == 0
    import json

    out = json.loads(capsys.readouterr().out)
    assert out["kappa"] == pytest.approx(np.linalg.cond(np.array(out["J_pa"])), rel=1e-12)
    assert out["J_pa_units"] == "1/m"


def test_reference_singular_without_well_conditioned_neighbour(monkeypatch):
    """With samples only 0.005 rad from the stretched-out UR5, no well-conditioned configuration is found."""
    monkeypatch.setattr(pkm_dhj.graph, "SAMPLE_STEP", 0.005)
    with pytest.raises(MobilityError, match="reference configuration q = 0 is singular and no well-conditioned"):
        pkm_dhj.load(UR5, platform="tool0", task="x y z roll pitch yaw", orientation="rpy", actuated=UR5_JOINTS)


# ---------------------------------------------------------------------------
# refusals of the graph analysis, each naming the file and the element
# ---------------------------------------------------------------------------


def _delta_text() -> str:
    with open("models/delta.urdf") as fh:
        return fh.read()


def test_actuator_on_an_idle_spin(write_urdf):
    text = _delta_text().replace('<pkm:actuated joint="arm3_R"/>', '<pkm:actuated joint="rod11_S3"/>')
    with pytest.raises(MobilityError, match=r"actuated joints \['rod11_S3'\] can move while the platform stays still"):
        pkm_dhj.load(write_urdf("idle_actuator", text))


def test_delta_with_a_missing_actuator(write_urdf):
    text = _delta_text().replace('<pkm:actuated joint="arm3_R"/>', "")
    with pytest.raises(MobilityError, match="3 degrees of freedom, but 2 joints are declared actuated"):
        pkm_dhj.load(write_urdf("delta_two", text))


def test_closure_that_adds_no_constraint(write_urdf):
    dup = '<pkm:closure name="again" type="spherical" frame1="rod11_tip" frame2="platform_P11"/>\n'
    text = _delta_text().replace("</robot>", dup + "</robot>")
    with pytest.raises(ClosureError, match="closure 'again' adds no constraint") as info:
        pkm_dhj.load(write_urdf("no_constraint", text))
    assert "no_constraint.urdf" in str(info.value) and "<pkm:closure name='again'>" in str(info.value)


def test_platform_that_cannot_move(write_urdf):
    weld = (
        '<joint name="anchor_joint" type="fixed"><parent link="base"/><child link="anchor"/>'
        '<origin xyz="0 0 -0.45" rpy="0 0 0"/></joint><link name="anchor"/>'
        '<pkm:closure name="weld" type="fixed" frame1="anchor" frame2="platform"/>\n'
    )
    text = _delta_text().replace("</robot>", weld + "</robot>")
    with pytest.raises(TopologyError, match="the platform 'platform' cannot move"):
        pkm_dhj.load(write_urdf("welded", text))


def test_detached_cycle_of_links(write_urdf):
    cycle = (
        '<link name="loose_a"/><link name="loose_b"/>'
        '<joint name="ab" type="fixed"><parent link="loose_a"/><child link="loose_b"/></joint>'
        '<joint name="ba" type="fixed"><parent link="loose_b"/><child link="loose_a"/></joint>\n'
    )
    text = _delta_text().replace("</robot>", cycle + "</robot>")
    with pytest.raises(TopologyError, match=r"links \['loose_a', 'loose_b'\] are not connected to the base link"):
        pkm_dhj.load(write_urdf("detached", text))


# ---------------------------------------------------------------------------
# idle mobilities inside serial limbs, rank-deficient pose systems, refusals (review findings)
# ---------------------------------------------------------------------------


def _model(name: str) -> str:
    with open(f"models/{name}.urdf") as fh:
        return fh.read()


def test_coaxial_revolutes_in_a_limb_go_to_the_graph(mechanisms, write_urdf):
    """3-RPS with leg 1's R joint doubled (R-R-P-S, six joints): one idle mobility, the same kappa as the 3-RPS."""
    text = _model("3rps")
    old = '<joint name="leg1_P" type="prismatic">\n    <parent link="leg1_cylinder"/>'
    assert old in text
    dup = (
        '<joint name="leg1_R_twin" type="revolute"><parent link="leg1_cylinder"/><child link="leg1_twin"/>'
        '<origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0.5 0.866025403784 0"/>'
        '<limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint><link name="leg1_twin"/>\n  '
    )
    text = text.replace(old, dup + '<joint name="leg1_P" type="prismatic">\n    <parent link="leg1_twin"/>')
    mech = pkm_dhj.load(write_urdf("twin", text))
    assert mech.topology == "graph" and mech.idle == 1 and mech.mobility == 3
    assert "idle" in mech.topology_note and "leg1_R" in mech.topology_note
    pose = {"z": 0.62, "theta": 0.3, "psi": 1.0}
    assert pkm_dhj.solve_pose(mech, **pose).dexterity().kappa == pytest.approx(
        pkm_dhj.solve_pose(mechanisms["3rps"], **pose).dexterity().kappa, rel=1e-9
    )


def test_square_rank_deficient_pose_system(mechanisms, write_urdf):
    """3-RRR with each passive joint tripled: 15 equations, 15 unknowns, rank 9; the steps must be minimum-norm."""
    text = _model("3rrr")
    for i in (1, 2, 3):
        old = (
            f'<joint name="leg{i}_R2" type="revolute">\n    <parent link="leg{i}_crank"/>\n'
            f'    <child link="leg{i}_rod"/>'
        )
        assert old in text
        text = text.replace(old, old.replace(f'<child link="leg{i}_rod"/>', f'<child link="leg{i}_d0"/>'))
        chain = [f"leg{i}_d0", f"leg{i}_d1", f"leg{i}_rod"]
        twins = f'<link name="{chain[0]}"/><link name="{chain[1]}"/>' + "".join(
            f'<joint name="leg{i}_R2_d{k}" type="revolute"><parent link="{chain[k]}"/><child link="{chain[k + 1]}"/>'
            '<origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>'
            '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>'
            for k in (0, 1)
        )
        text = text.replace("</robot>", twins + "\n</robot>")
    mech = pkm_dhj.load(write_urdf("tripled", text))
    sys_ = mech.system("inverse")
    assert sys_.n_equations == sys_.n_unknowns == 15 and not sys_.full_rank
    assert mech.idle == 6 and mech.topology == "graph"
    rng = np.random.default_rng(9)
    for _ in range(8):
        pose = {"x": rng.uniform(-0.04, 0.04), "y": rng.uniform(-0.04, 0.04), "yaw": rng.uniform(-0.3, 0.3)}
        got = pkm_dhj.solve_pose(mech, **pose).dexterity().kappa
        assert got == pytest.approx(pkm_dhj.solve_pose(mechanisms["3rrr"], **pose).dexterity().kappa, rel=1e-9)


def test_one_dof_platform_is_refused():
    with pytest.raises(MobilityError, match="1 degree of freedom.*2 to 6 degrees of freedom"):
        pkm_dhj.load(UR5, platform="shoulder_link", task="yaw", orientation="rpy", actuated="shoulder_pan_joint")


def test_floating_platform_held_by_no_closure(write_urdf):
    text = _model("stewart")
    import re

    text = re.sub(r"<pkm:closure [^>]*/>", "", text)
    with pytest.raises(TopologyError, match="no closure reaches it: it floats freely"):
        pkm_dhj.load(write_urdf("free", text))


def test_second_floating_joint_is_named(write_urdf):
    junk = (
        '<link name="junk"/><joint name="junk_joint" type="floating"><parent link="base"/><child link="junk"/>'
        "</joint>\n"
    )
    text = _model("delta").replace("</robot>", junk + "</robot>")
    with pytest.raises(pkm_dhj.ModelError, match="more than one floating joint \\('[a-z_]+' and '[a-z_]+'\\)"):
        pkm_dhj.load(write_urdf("two_floating", text))


def test_dangling_branch_is_reported(write_urdf):
    flap = (
        '<link name="flap"/><joint name="flap_joint" type="revolute"><parent link="platform"/><child link="flap"/>'
        '<origin xyz="0.02 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n'
    )
    text = _model("delta").replace("</robot>", flap + "</robot>")
    with pytest.warns(UserWarning, match=r"joints \['flap_joint'\] move branches that neither a closure"):
        mech = pkm_dhj.load(write_urdf("flap", text))
    assert mech.idle == 7
    # the flap is no attachment point: the default point set is that of the Delta
    assert pkm_dhj.make_spec(mech).p == pytest.approx(pkm_dhj.make_spec(pkm_dhj.load("models/delta.urdf")).p)


def test_cold_solves_of_a_singular_reference_start_from_its_generic_neighbour(ur5):
    """The README's UR5 pose: its q = 0 is singular (stretched out), so cold solves start from the generic
    configuration next to it, whose mode is the reference mode: the pose is found in that mode (the other elbow
    and wrist branch than the forward solution's) and analysed, its kappa that of the forward problem at the
    joints found; solved from the forward solution's configuration it keeps that one's branch."""
    sys = ur5.system("inverse")
    np.testing.assert_array_equal(sys.reference_state(1).theta, ur5.structure.sample.state.theta)
    q = dict(zip(UR5_JOINTS, (0.3, -1.0, 1.2, -0.5, 0.7, 0.1)))
    forward = pkm_dhj.solve_forward(ur5, **q)
    assert forward.dexterity(p=0.1).kappa == pytest.approx(22.1209843613, rel=1e-9)
    task = forward.task_coordinates
    inverse = pkm_dhj.solve_pose(ur5, **task)
    assert inverse.theta[2] == pytest.approx(-1.2, abs=1e-9)  # (elbow turned: the reference mode's branch)
    again = pkm_dhj.solve_forward(ur5, **dict(zip(UR5_JOINTS, inverse.theta)))
    for name, value in task.items():
        assert again.task_coordinates[name] == pytest.approx(value, abs=1e-9)
    assert inverse.dexterity(p=0.1).kappa == pytest.approx(again.dexterity(p=0.1).kappa, rel=1e-12)
    assert inverse.dexterity(p=0.1).kappa == pytest.approx(16.8721714414, rel=1e-9)
    assert pkm_dhj.solve_pose(ur5, start=forward, **task).dexterity(p=0.1).kappa == pytest.approx(22.1209843613)


def test_a_mode_change_next_to_a_singular_reference_says_how_to_choose_the_mode(ur5, monkeypatch):
    """A cold solve of the UR5 found in another mode than the reference mode (made so here: the reference mode is
    given another code): the error names the file, says that q = 0 is singular and how to choose the mode."""
    from pkm_dhj import configuration
    from pkm_dhj.errors import ModeChangeError

    task = pkm_dhj.solve_forward(ur5, **dict(zip(UR5_JOINTS, (0.3, -1.0, 1.2, -0.5, 0.7, 0.1)))).task_coordinates
    found = pkm_dhj.solve_pose(ur5, **task)
    mode = configuration.reference_mode(ur5, pkm_dhj.make_spec(ur5, p=0.1))
    monkeypatch.setattr(configuration, "reference_mode", lambda *args: mode ^ 1)  # (det J_pa's sign bit)
    with pytest.raises(ModeChangeError) as info:
        found.dexterity(p=0.1)
    message = str(info.value)
    assert "ur5_robot.urdf" in message and "q = 0 is singular" in message and "--reference-q" in message


# ---------------------------------------------------------------------------
# a redundant arm with a gripper: the Panda of example-robot-data
# ---------------------------------------------------------------------------

PANDA = "package://example-robot-data/robots/panda_description/urdf/panda.urdf"
PANDA_JOINTS = tuple(f"panda_joint{k}" for k in range(1, 8))
PANDA_OPTIONS = {"platform": "panda_hand", "task": "x y z roll pitch yaw", "orientation": "rpy"}


@pytest.mark.filterwarnings("ignore:.*panda_finger_joint1")  # the gripper's fingers, counted as idle mobilities
def test_a_redundant_arm_is_refused_with_its_self_motion():
    """Seven joints for six degrees of freedom: the count, the self-motion and the way out are named."""
    with pytest.raises(MobilityError) as caught:
        pkm_dhj.load(PANDA, actuated=PANDA_JOINTS, **PANDA_OPTIONS)
    message = str(caught.value)
    assert "the loops leave the platform 6 degrees of freedom, but 7 joints are declared actuated" in message
    assert "1 would be redundant actuation" in message
    assert "self-motion that turns panda_joint1, panda_joint3" in message
    assert "make 1 of its joints fixed in the URDF" in message
    six = tuple(j for j in PANDA_JOINTS if j != "panda_joint3")  # joint 3 left passive: the self-motion stays
    with pytest.raises(
        MobilityError, match=r"actuated joints \['panda_joint1'\] can move while the platform stays still"
    ):
        pkm_dhj.load(PANDA, actuated=six, **PANDA_OPTIONS)


def test_a_locked_redundant_arm_loads_and_its_gripper_mimic_is_ignored():
    """Joint 3 made fixed: a 6R arm. The fingers (one a <mimic> of the other) carry nothing: the coupling
    cannot change J_pa, so it is accepted, with the fingers counted as idle mobilities."""
    from pkm_dhj.model import resolve_package_uri

    path = resolve_package_uri(PANDA)
    text = path.read_text().replace(
        '<joint name="panda_joint3" type="revolute"', '<joint name="panda_joint3" type="fixed"'
    )
    assert "<mimic" in text
    six = tuple(j for j in PANDA_JOINTS if j != "panda_joint3")
    with pytest.warns(UserWarning, match=r"\['panda_finger_joint1', 'panda_finger_joint2'\] move branches"):
        mech = pkm_dhj.loads(text, str(path), actuated=six, **PANDA_OPTIONS)
    assert mech.mobility == 6
    _J_a_is_the_inverse_frame_jacobian(mech, six, "panda_hand", seed=5)


def test_a_mimic_element_left_on_a_fixed_joint_couples_nothing():
    """Joint 3 and both fingers made fixed (the fingers' <mimic> left in place): the arm loads, no idle mobility."""
    import re

    from pkm_dhj.model import resolve_package_uri

    path = resolve_package_uri(PANDA)
    text = path.read_text().replace(
        '<joint name="panda_joint3" type="revolute"', '<joint name="panda_joint3" type="fixed"'
    )
    text = re.sub(r'(<joint name="panda_finger_joint\d" type=")prismatic"', r'\1fixed"', text)
    assert text.count('type="fixed"') >= 5 and "<mimic" in text
    six = tuple(j for j in PANDA_JOINTS if j != "panda_joint3")
    mech = pkm_dhj.loads(text, str(path), actuated=six, **PANDA_OPTIONS)
    assert mech.mobility == 6 and mech.idle == 0


ARM4 = Path(__file__).resolve().parent / "data" / "arm4_stretched.urdf"


def test_a_stretched_out_arm_is_swept_in_its_reference_branch():
    """A 4-R arm stretched out at q = 0 (singular: its elbow branches meet there): every cell of a sweep inside its
    reach is ok, in the branch of the generic configuration next to q = 0 (the reference mode's), and its kappa is
    the forward problem's at the joints found (from q = 0 itself, cold solves took either branch: cells refused as
    mode changes)."""
    from pkm_dhj.analysis import STATUS
    from pkm_dhj.workspace import sweep

    mech = pkm_dhj.load(ARM4)
    assert mech.structure.reference_singular
    elbow = mech.dof_names.index("elbow")
    branch = np.sign(mech.structure.sample.state.theta[0, elbow])
    ds = sweep(mech, ["x=300mm:550mm:4", "y=-200mm:200mm:3", "z=250mm:500mm:3", "pitch=-30deg:0:2"], progress=False)
    assert (ds["status"].values == STATUS.index("ok")).all()
    joints = ds["joints"].values.reshape(-1, len(mech.dof_names))
    assert (np.sign(joints[:, elbow]) == branch).all()
    kappa = ds["kappa"].values.ravel()
    for k in range(0, len(joints), 7):
        forward = pkm_dhj.solve_forward(mech, **dict(zip(mech.dof_names, joints[k])))
        assert kappa[k] == pytest.approx(forward.dexterity().kappa, rel=1e-12)


def test_a_stretched_out_arm_limited_to_one_branch_starts_in_it(tmp_path):
    """The same arm with its elbow limited to one side ([-2.8, 0] or [0, 2.8]): the generic configuration cold
    solves start from is within the limits (on the allowed branch), and every cell of the sweep is ok there."""
    from pkm_dhj.analysis import STATUS
    from pkm_dhj.workspace import sweep

    text = ARM4.read_text()
    at = text.index('name="elbow"')
    start = text.index('lower="-2.8" upper="2.8"', at)
    for lower, upper in (("-2.8", "0"), ("0", "2.8")):
        path = tmp_path / f"elbow_{lower}.urdf"
        path.write_text(
            text[:start] + f'lower="{lower}" upper="{upper}"' + text[start + len('lower="-2.8" upper="2.8"') :]
        )
        mech = pkm_dhj.load(path)
        elbow = mech.dof_names.index("elbow")
        assert float(lower) <= mech.structure.sample.state.theta[0, elbow] <= float(upper)
        grid = ["x=300mm:550mm:4", "y=-200mm:200mm:3", "z=250mm:500mm:3", "pitch=-30deg:0:2"]
        ds = sweep(mech, grid, progress=False)
        assert (ds["status"].values == STATUS.index("ok")).all(), (lower, upper)


def test_the_singular_reference_pose_itself_is_singular_not_unreachable(ur5):
    """The UR5's own q = 0 pose (stretched out): cold solves start from the generic neighbour, which Newton does not
    bring back onto the singular pose; solved again from the reference, it is found (joints 0) and refused as
    singular, in a single pose and in a sweep of poses, not called unreachable."""
    from pkm_dhj.analysis import STATUS
    from pkm_dhj.errors import SingularityError
    from pkm_dhj.workspace import sweep_poses

    before = ur5.reference.state.theta.copy()
    task = dict(zip(ur5.task, ur5.reference.state.coords[0]))
    conf = pkm_dhj.solve_pose(ur5, **task)
    np.testing.assert_allclose(conf.theta, 0.0, atol=1e-9)
    with pytest.raises(SingularityError):
        conf.dexterity(p=0.1)
    ds = sweep_poses(ur5, [list(task.values())], p=0.1, progress=False)
    assert STATUS[int(ds["status"].values[0])].startswith("singular")
    np.testing.assert_array_equal(ur5.reference.state.theta, before)  # (the reference is not solved in place)


@pytest.mark.filterwarnings("ignore:.*they are counted as idle mobilities")  # (the gripper's fingers)
def test_an_arm_whose_generic_neighbour_leaves_its_limits_starts_from_its_reference(tmp_path):
    """The Panda with joint 7 fixed (6 actuated joints): q = 0 is singular, and the generic configuration next to it
    moves the idle fingers past their limits; cold solves start from the reference then (not from a start that
    would leave every solve past a limit), and the forward problem at a regular pose is solved and evaluated."""
    from pkm_dhj.sources import resolve_package_uri

    text = Path(resolve_package_uri(PANDA)).read_text()
    old = 'joint name="panda_joint7" type="revolute"'
    assert text.count(old) == 1
    path = tmp_path / "panda6.urdf"
    path.write_text(text.replace(old, 'joint name="panda_joint7" type="fixed"'))
    six = ",".join(PANDA_JOINTS[:6])
    mech = pkm_dhj.load(path, platform="panda_hand_tcp", task="x y z roll pitch yaw", orientation="rpy", actuated=six)
    sys = mech.system("forward")
    assert mech.structure.reference_singular and not sys.starts_from_sample()
    assert int(sys.limit_violations(mech.structure.sample.state.theta)[0]) >= 0
    np.testing.assert_array_equal(sys.start_state().theta, mech.reference.state.theta)
    q = dict(zip(PANDA_JOINTS[:6], (0.3, -0.5, 0.2, -2.0, 0.4, 1.5)))
    assert pkm_dhj.solve_forward(mech, **q).dexterity(p=0.1).kappa == pytest.approx(27.0835350810, rel=1e-9)


def test_an_unreachable_pose_of_an_arm_with_a_singular_reference_says_how_to_help(ur5):
    """A pose the cold solve does not reach, on an arm whose q = 0 is singular: the error adds that the reference
    is singular and how to give one nearer the pose (the straight path from it may fail where the arm reaches)."""
    with pytest.raises(pkm_dhj.UnreachablePoseError) as info:
        pkm_dhj.solve_pose(ur5, x=2.0, y=0.0, z=0.3, roll=0.0, pitch=0.0, yaw=0.0)  # (2 m: past its reach)
    message = str(info.value)
    assert "the reference configuration is singular" in message and "--reference-q" in message
