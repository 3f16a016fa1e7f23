"""Files as other tools write them: Gepetto URDF + robot.yaml, onshape-style CAD exports, models not assembled at
q = 0, given reference configurations, and near-misses of the geometry.

Each foreign file is built here from a bundled model with the defect put in on purpose; it loads with options
only (no pkm: elements) and must give the kappa of the clean model at the same task poses.
"""

from __future__ import annotations

import json
import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj import ClosureError, MobilityError, ModelError, NameNotFound
from pkm_dhj.assembly import CAD_TOLERANCE, _nearest, _weights, closure_gaps
from pkm_dhj.cli import main
from pkm_dhj.near_misses import near_misses

MODELS = Path(__file__).resolve().parent.parent / "models"
RPS = (MODELS / "3rps.urdf").read_text()
RRR = (MODELS / "3rrr.urdf").read_text()
SPM = (MODELS / "spm.urdf").read_text()
RPS_POSES = [
    {"z": 0.62, "theta": 0.3, "psi": 1.1},
    {"z": 0.7, "theta": 0.1, "psi": -0.5},
    {"z": 0.56, "theta": 0.5, "psi": 2.5},
]
SPM_POSES = [{"roll": 0.1, "pitch": -0.2, "yaw": 0.3}, {"roll": -0.25, "pitch": 0.1, "yaw": -0.4}]


def without_pkm(text: str) -> str:
    return re.sub(r"\s*<pkm:[^>]*/>", "", text)


def edit(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


def with_limits(text: str, joint: str, lower: float, upper: float) -> str:
    """The model with the URDF limits of ``joint`` replaced."""
    pattern = rf'(<joint name="{joint}" type="revolute">.*?)<limit [^>]*/>'
    limit = f'<limit lower="{lower}" upper="{upper}" effort="1" velocity="1"/>'
    out, count = re.subn(pattern, lambda m: m.group(1) + limit, text, count=1, flags=re.S)
    assert count == 1, joint
    return out


def kappa(mech, pose) -> float:
    return pkm_dhj.solve_pose(mech, **pose).dexterity().kappa


def quiet_load(path, **options):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return pkm_dhj.load(path, **options)


# ---------------------------------------------------------------------------
# a Gepetto-style 3-RPS: S joints given by joint_type, a 6D weld a half turn apart, a leg 3 cm short at q = 0
# ---------------------------------------------------------------------------

GEPETTO = MODELS / "foreign" / "gepetto_3rps"  # robot.urdf + robot.yaml
GEPETTO_YAML = (GEPETTO / "robot.yaml").read_text()
ONSHAPE = MODELS / "foreign" / "onshape_3rps.urdf"


def gepetto_3rps(folder: Path, yaml: str = GEPETTO_YAML) -> Path:
    """A copy of the bundled Gepetto-style 3-RPS with its own robot.yaml."""
    folder.mkdir(exist_ok=True)
    (folder / "robot.urdf").write_text((GEPETTO / "robot.urdf").read_text())
    (folder / "robot.yaml").write_text(yaml)
    return folder / "robot.urdf"


def test_bundled_foreign_files_have_no_pkm_elements():
    for path in (GEPETTO / "robot.urdf", ONSHAPE):
        assert "pkm:" not in re.sub(r"<!--.*?-->", "", path.read_text(), flags=re.S)
    assert "floating" not in (GEPETTO / "robot.urdf").read_text()


@pytest.fixture(scope="module")
def gepetto(tmp_path_factory):
    path = GEPETTO / "robot.urdf"
    with pytest.warns(
        UserWarning,
        match=r"at q = 0 \(closure 'loop1' \(platform_weld -> platform_b_weld\) 0.5 m apart, 'loop1' turned",
    ):
        mech = pkm_dhj.load(path, platform="platform", task="z,theta,psi")
    return path, mech


@pytest.fixture(scope="module")
def clean_rps():
    return pkm_dhj.load(MODELS / "3rps.urdf")


def test_gepetto_file_loads_with_options_only_and_gives_the_clean_kappa(gepetto, clean_rps):
    _, mech = gepetto
    assert mech.mobility == 3 and mech.actuator_names == ["leg1_P", "leg2_P", "leg3_P"]
    for pose in RPS_POSES:
        assert kappa(mech, pose) == pytest.approx(kappa(clean_rps, pose), rel=1e-9)


def test_gepetto_6d_means_coincident_frames_and_3d_coincident_origins(gepetto):
    _, mech = gepetto
    closures = {c.name: c for c in mech.closures}
    assert closures["loop1"].type == "fixed" and closures["loop1"].placement == "coincident"
    np.testing.assert_array_equal(closures["loop1"].R12_ref, np.eye(3))
    assert closures["loop2"].type == "spherical"
    turns = {g.closure: g.turn for g in mech.assembly.gaps}
    assert turns["loop1"] == pytest.approx(math.pi, abs=1e-9)
    # at the reference the welded frames coincide entirely (not merely keep their q = 0 half turn)
    sysv = mech.system("velocity")
    assert all(g.distance < 1e-12 and g.turn < 1e-9 for g in closure_gaps(sysv, mech.reference.state))


def test_gepetto_joint_types_replace_the_named_joints(gepetto):
    _, mech = gepetto
    names = mech.kinematics.dof_names
    for leg in ("leg1_S", "leg2_S"):
        assert [n for n in names if n.startswith(leg)] == [f"{leg}_x", f"{leg}_y", f"{leg}_z"]
    assert "spare" not in names  # FIXED: no joint
    model = mech.model
    for axis, name in zip(np.eye(3), ("leg1_S_x", "leg1_S_y", "leg1_S_z")):
        joint = model.joints[model.getJointId(name)]
        assert joint.shortname().startswith(("JointModelR", "JointModelRUB"))
        np.testing.assert_allclose(np.asarray(model.jointPlacements[model.getJointId(name)].rotation), np.eye(3))
        assert axis is not None


def test_gepetto_ujoint_is_two_joints_about_the_named_axes(tmp_path):
    yaml = GEPETTO_YAML.replace("joint_name: [leg1_S, leg2_S, spare]", "joint_name: [leg1_S, leg2_S, spare, leg3_R]")
    yaml = yaml.replace(
        "joint_type: [SPHERICAL, spherical, FIXED]", "joint_type: [SPHERICAL, SPHERICAL, FIXED, UJOINT_ZX]"
    )
    path = gepetto_3rps(tmp_path / "u", yaml)
    with pytest.raises(MobilityError) as info:  # leg 3 now an U-P-S chain: 4 degrees of freedom, 3 actuators
        quiet_load(path, platform="platform", task="z,theta,psi")
    assert "leave the platform 4 degrees of freedom" in str(info.value)
    mech = quiet_load(path, platform="platform", task="x,z,theta,psi", actuated="leg1_P,leg2_P,leg3_P,leg3_R_z")
    assert [n for n in mech.kinematics.dof_names if n.startswith("leg3_R")] == ["leg3_R_z", "leg3_R_x"]
    data = mech.model.createData()
    import pinocchio as pin

    q = pin.neutral(mech.model)
    pin.forwardKinematics(mech.model, data, q)
    jz, jx = mech.model.getJointId("leg3_R_z"), mech.model.getJointId("leg3_R_x")
    J = pin.computeJointJacobians(mech.model, data, q)
    np.testing.assert_allclose(J[3:, mech.model.joints[jz].idx_v], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(J[3:, mech.model.joints[jx].idx_v], [1, 0, 0], atol=1e-12)


@pytest.mark.parametrize(
    "yaml_edit, expected",
    [
        (("joint_name: [leg1_S, leg2_S, spare]", "joint_name: [leg1_s, leg2_S, spare]"), "no joint named 'leg1_s'"),
        (("joint_type: [SPHERICAL, spherical, FIXED]", "joint_type: [BALL, SPHERICAL, FIXED]"), "'BALL'; expected"),
        (("joint_type: [SPHERICAL, spherical, FIXED]", "joint_type: [SPHERICAL]"), "'joint_type' has 1 entries"),
        (("type: ['6D', '3D']", "type: ['6D', '4D']"), "type entry 2 is '4D'"),
    ],
)
def test_gepetto_yaml_errors_name_the_entry(tmp_path, yaml_edit, expected):
    path = gepetto_3rps(tmp_path / "bad", GEPETTO_YAML.replace(*yaml_edit))
    with pytest.raises(ModelError) as info:
        quiet_load(path, platform="platform", task="z,theta,psi")
    assert expected in str(info.value) and "robot.yaml" in str(info.value)


def test_gepetto_kappa_and_describe_from_the_command_line(gepetto, clean_rps, capsys):
    path, _ = gepetto
    pose = RPS_POSES[0]
    argv = ["kappa", str(path), "--platform", "platform", "--task", "z,theta,psi", "--pose"]
    argv += [f"{k}={v}" for k, v in pose.items()] + ["--json"]
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["kappa"] == pytest.approx(kappa(clean_rps, pose), rel=1e-9)
    assert "closures do not hold at q = 0" in captured.err
    assert main(["describe", str(path), "--platform", "platform", "--task", "z,theta,psi"]) == 0
    out = capsys.readouterr().out
    assert "assembled nearest q = 0" in out and "loop1        0.5 m apart at the start, turned 180 deg" in out
    assert "holds coincident origins and coincident frames" in out and "(from robot.yaml)" in out


# ---------------------------------------------------------------------------
# assembly: the configuration nearest q = 0, against a brute-force multi-start
# ---------------------------------------------------------------------------

RRR_TURNED = edit(
    RRR,
    '<origin xyz="3.06161699787e-17 0.5 0.05" rpy="0 0 0"/>',
    '<origin xyz="3.06161699787e-17 0.5 0.05" rpy="0 0 0.2"/>',
)


def test_assembly_is_the_nearest_to_q0_of_a_brute_force_multistart():
    with pytest.warns(UserWarning, match=r"closure 'leg1_R3' \(leg1_tip -> platform_C1\) 0.06988 m apart"):
        mech = pkm_dhj.loads(RRR_TURNED, source="rrr_turned")
    sysv = mech.system("velocity")
    D = _weights(sysv)
    ours = float(np.linalg.norm(D * mech.reference.state.theta[0]))
    assert mech.reference.residual[0] < CAD_TOLERANCE * mech.length_scale and mech.reference.residual[0] < 1e-12
    rng = np.random.default_rng(7)
    found = []
    for _ in range(40):
        state = mech.reference.state.take(slice(None))
        state.theta[0] = rng.uniform(-1.2, 1.2, state.theta.shape[1])
        solved = sysv.solve(state, max_iter=60)
        if not solved.converged[0]:
            continue
        near, _ = _nearest(sysv, solved.state, np.zeros(len(D)), sysv.tol, 0.0)
        if sysv.solve(near).converged[0]:
            found.append(float(np.linalg.norm(D * near.theta[0])))
    assert len(found) >= 10
    assert ours <= min(found) + 1e-9
    # and the same mechanism: kappa as the untouched model at task poses
    clean = pkm_dhj.load(MODELS / "3rrr.urdf")
    for pose in ({"x": 0.05, "y": -0.03, "yaw": 0.1}, {"x": -0.1, "y": 0.02, "yaw": -0.2}):
        assert kappa(mech, pose) == pytest.approx(kappa(clean, pose), rel=1e-10)


def test_assembly_holds_joints_at_their_limits(model_text):
    limited = with_limits(RRR_TURNED, "leg1_R1", -0.01, 0.01)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mech = pkm_dhj.loads(limited, source="rrr_limited")
    theta = dict(zip(mech.kinematics.dof_names, mech.reference.state.theta[0]))
    assert -0.01 - 1e-12 <= theta["leg1_R1"] <= 0.01 + 1e-12
    assert mech.assembly.at_limit == ("leg1_R1",)
    assert mech.reference.residual[0] < 1e-12


def test_reference_configuration_given_by_option_and_element(clean_rps):
    start = {"leg1_R1": "-20deg", "leg2_R1": "15deg"}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        by_option = pkm_dhj.loads(RRR_TURNED, source="rrr", reference_q=start)
        element = "".join(f'<pkm:reference joint="{j}" value="{v}"/>' for j, v in start.items())
        by_element = pkm_dhj.loads(RRR_TURNED.replace("</robot>", element + "</robot>"), source="rrr")
        default = pkm_dhj.loads(RRR_TURNED, source="rrr")
    np.testing.assert_allclose(by_option.reference.state.theta, by_element.reference.state.theta, atol=1e-14)
    assert by_option.assembly.start == {
        "leg1_R1": pytest.approx(-math.radians(20)),
        "leg2_R1": pytest.approx(math.radians(15)),
    }
    theta = dict(zip(by_option.kinematics.dof_names, by_option.reference.state.theta[0]))
    assert abs(theta["leg1_R1"] + math.radians(20)) < abs(theta["leg1_R1"] - default.reference.state.theta[0][0])
    assert "the given reference configuration" in by_option.assembly.summary()


@pytest.mark.parametrize(
    "value, expected",
    [
        ({"nowhere": "1deg"}, "no one-DOF joint named 'nowhere'"),
        ({"leg1_R1": "3mm"}, "angle"),
        ({"leg1_R1": "1e9"}, "turns"),
    ],
)
def test_reference_configuration_errors(value, expected):
    with pytest.raises((ModelError, NameNotFound)) as info:
        pkm_dhj.loads(RRR, source="rrr_ref", reference_q=value)
    assert expected in str(info.value)


def test_reference_q_on_the_command_line(capsys):
    argv = ["describe", str(MODELS / "3rrr.urdf"), "--reference-q", "leg1_R1=5deg,leg2_R1=-3deg"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "assembled nearest the given reference configuration" in out


def test_closures_that_cannot_be_assembled_are_named():
    text = edit(RPS, '<origin xyz="-0.216506350946 -0.125 0" rpy="0 0 0"/>', '<origin xyz="-30 -0.125 0" rpy="0 0 0"/>')
    with pytest.raises(ClosureError) as info:
        pkm_dhj.loads(text, source="far")
    assert "cannot be assembled near q = 0 within the joint limits: joint" in str(info.value)


# ---------------------------------------------------------------------------
# CAD tolerances: 0.5 um gaps, near-concurrent axes, frames as CAD exports them
# ---------------------------------------------------------------------------


def test_cad_gaps_are_accepted_and_reported(clean_rps, capsys):
    options = {"platform": "platform", "task": "z theta psi", "actuated": "leg1_P,leg2_P,leg3_P"}
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # 0.5 um: within the CAD tolerance, no warning
        mech = pkm_dhj.load(ONSHAPE, **options)
    assert not mech.assembly.needed and mech.misfit == 0.0
    assert sorted(c.name for c in mech.closures) == ["leg1", "leg2", "leg3"]
    worst = mech.assembly.largest_gap
    assert worst.closure in ("leg2", "leg3") and worst.distance == pytest.approx(0.5e-6, rel=1e-6)
    for pose in RPS_POSES:
        assert kappa(mech, pose) == pytest.approx(kappa(clean_rps, pose), rel=1e-5)
    argv = ["describe", str(ONSHAPE), "--platform", "platform", "--task", "z,theta,psi"]
    assert main(argv + ["--actuated", "leg1_P,leg2_P,leg3_P"]) == 0
    out = capsys.readouterr().out
    assert "the closures hold at q = 0 (largest gap 5e-07 m" in out


def cad_spm(miss: float) -> str:
    """The spherical 3-RRR with leg 2's middle axis moved off the centre by ``miss`` [m] (CAD round-off)."""
    old = '<origin xyz="-0.0107771474812 -0.072888855666 0.120710678119" rpy="0 0 0"/>'
    return edit(SPM, old, f'<origin xyz="{-0.0107771474812 + miss!r} -0.072888855666 0.120710678119" rpy="0 0 0"/>')


def test_near_concurrent_axes_within_the_cad_tolerance(capsys, tmp_path):
    with pytest.warns(UserWarning, match=r"cad_spm: the closures hold only to 3.97e-07 m \(within the CAD tolerance"):
        mech = pkm_dhj.loads(cad_spm(0.6e-6), source="cad_spm")
    clean = pkm_dhj.load(MODELS / "spm.urdf")
    assert mech.mobility == 3 and mech.misfit > 0 and mech.topology == "graph"
    for pose in SPM_POSES:
        assert kappa(mech, pose) == pytest.approx(kappa(clean, pose), rel=1e-5)
    misses = near_misses(mech, mech.reference)
    assert misses is not None and "leg2_R2" in misses.joints
    assert 0.1e-6 < misses.concurrency < 1e-6  # the axes miss a common point by a fraction of a micrometre
    assert misses.farthest == "leg2_R2 and leg2_R3" and misses.fault == pytest.approx(0.6e-6, rel=0.05)
    path = tmp_path / "cad_spm.urdf"
    path.write_text(cad_spm(0.6e-6))
    assert main(["describe", str(path)]) == 0
    out = capsys.readouterr().out
    assert "miss concurrency by" in out and " um " in out and "accepted as round-off" in out


def test_near_concurrent_axes_beyond_the_tolerance_are_named():
    with pytest.raises(ClosureError) as info:
        pkm_dhj.loads(cad_spm(60e-6), source="cad_spm_far")
    message = str(info.value)
    assert "closure 'leg2_R3' (leg2_tip -> platform_C2) stays" in message and "<pkm:closure name='leg2_R3'>" in message
    assert "leg2_R2 and leg2_R3 miss the point where the others meet" in message and "by 59.3 um" in message
    assert "the CAD tolerance is" in message


def test_rounded_axis_directions_that_leave_the_closures_exact_are_cad_round_off(capsys, tmp_path):
    """Axis directions written to six digits leave every joint centre, and so every closure at q = 0, exact,
    while the loop equations gain relative singular values of 1e-8 to 1e-6 (the SPM's closure axis, a 3-RRR
    axis tilted by 1e-6 rad): taken as the CAD round-off they are, as a model with gaps would be, not as lost
    mobility (which refused both, wrongly asking for two actuators)."""
    spm = edit(SPM, 'axis="0.816496580928 -0.288675134595 0.5"', 'axis="0.816497 -0.288675 0.5"')
    rrr = edit(RRR, '<axis xyz="0 0 1"/>', '<axis xyz="1e-6 0 1"/>')  # (the first axis: leg 1's actuator)
    cases = [(spm, "spm.urdf", SPM_POSES), (rrr, "3rrr.urdf", [dict(x=0.02, y=-0.03, yaw=0.2), dict(x=0, y=0, yaw=0)])]
    for text, clean_name, poses in cases:
        with pytest.warns(UserWarning, match=r"rounded: the closures hold at q = 0, but .*taken as CAD round-off"):
            mech = pkm_dhj.loads(text, source="rounded")
        clean = pkm_dhj.load(MODELS / clean_name)
        assert mech.mobility == clean.mobility == 3 and mech.topology == "graph"
        assert 0 < mech.misfit < 1e-6 * mech.length_scale and mech.assembly.residual < 1e-12  # (exact: 1e-12 m)
        for pose in poses:
            assert kappa(mech, pose) == pytest.approx(kappa(clean, pose), rel=1e-5)
    path = tmp_path / "rounded_spm.urdf"
    path.write_text(spm)
    assert main(["describe", str(path)]) == 0
    assert "miss concurrency by" in capsys.readouterr().out
    # a tilt beyond round-off is the design's: the mobility it leaves is refused, naming the near-miss (1e-4 rad
    # taken as round-off would leave most of the workspace unreachable: residuals beyond the CAD tolerance)
    for tilt in ("1e-4", "0.05"):
        with pytest.raises(MobilityError, match="2 degrees of freedom, but 3 joints are declared actuated"):
            pkm_dhj.loads(edit(RRR, '<axis xyz="0 0 1"/>', f'<axis xyz="{tilt} 0 1"/>'), source="tilted")


def test_exact_models_are_not_affected_by_the_cad_tolerance():
    for name in ("3rps", "spm", "delta", "stewart"):
        mech = pkm_dhj.load(MODELS / f"{name}.urdf")
        assert mech.misfit == 0.0 and not mech.assembly.needed
        assert near_misses(mech, mech.reference, band=1e-6) is None


# ---------------------------------------------------------------------------
# what is still missing: candidates
# ---------------------------------------------------------------------------


def test_missing_platform_lists_the_candidates():
    with pytest.raises(ModelError) as info:
        pkm_dhj.loads(re.sub(r"\s*<pkm:platform[^>]*/>", "", RPS), source="no_platform")
    message = str(info.value)
    assert "--platform" in message and "candidates" in message
    assert "platform" in message.split("candidates")[1] and "leg1_rod" in message


def test_missing_actuators_list_the_joints():
    with pytest.raises(ModelError) as info:
        pkm_dhj.loads(re.sub(r"\s*<pkm:actuated[^>]*/>", "", RPS), source="no_actuators")
    message = str(info.value)
    assert "--actuated" in message and "leg1_R, leg1_P, leg2_R" in message


@pytest.mark.parametrize(
    "options, expected",
    [
        ({"platform": "nowhere"}, ["no link named 'nowhere'", "platform"]),
        ({"reference": "nowhere"}, ["no frame named 'nowhere'"]),
        ({"task": "z theta w"}, ["task coordinates ['z', 'theta', 'w'] must be distinct names among"]),
        ({"task": "z theta"}, ["names 2 coordinates (z theta) but the mechanism has 3 degrees of freedom"]),
        ({"orientation": "xyz"}, ["orientation 'xyz' is not one of ['rpy', 'zxz']"]),
        ({"actuated": "leg1_P,nowhere,leg3_P"}, ["no one-DOF joint named 'nowhere'", "leg2_P"]),
        ({"actuated": "leg1_P,leg2_P"}, ["but 2 joints are declared actuated", "declare 3"]),
    ],
)
def test_option_errors_name_the_option_value(options, expected):
    with pytest.raises(pkm_dhj.PkmError) as info:
        pkm_dhj.load(MODELS / "3rps.urdf", **options)
    for text in expected:
        assert text in str(info.value), (text, str(info.value))
    assert str(MODELS / "3rps.urdf") in str(info.value)


def test_option_errors_on_the_command_line_are_one_line(capsys):
    argv = ["kappa", str(MODELS / "3rps.urdf"), "--actuated", "leg1_P,nowhere,leg3_P", "--pose", "z=0.6", "theta=0"]
    assert main(argv + ["psi=0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no one-DOF joint named 'nowhere'" in err[0]


def test_cad_model_sweep_has_the_statuses_of_the_exact_one():
    """Near-singular and unreachable poses of an inexact (CAD) model are classified as the exact model's are."""
    from pkm_dhj.workspace import parse_axis, sweep

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cad = pkm_dhj.loads(cad_spm(0.6e-6), source="cad_spm")
    clean = pkm_dhj.load(MODELS / "spm.urdf")
    assert cad.pose_rank_tolerance == pytest.approx(10 * cad.misfit / cad.length_scale)
    assert cad.stall_tolerance == pytest.approx(min(10 * cad.misfit, CAD_TOLERANCE * cad.length_scale))
    axes = [parse_axis("roll=-80deg:80deg:9"), parse_axis("pitch=-80deg:80deg:9"), parse_axis("yaw=-60deg:60deg:3")]
    a, b = sweep(clean, axes, progress=False), sweep(cad, axes, progress=False)
    np.testing.assert_array_equal(a.status.values, b.status.values)
    assert len(np.unique(a.status.values)) >= 2  # the grid reaches past the workspace
    ok = a.status.values == 0
    np.testing.assert_allclose(b.kappa.values[ok], a.kappa.values[ok], rtol=1e-4)


def test_line_and_plane_closures_offset_along_their_free_directions_are_assembled():
    text = edit(
        RRR,
        '<pkm:closure name="leg1_R3" type="revolute"',
        '<pkm:closure name="leg1_R3" type="cylindrical"',
    )
    text = edit(text, 'xyz="9.18485099361e-18 0.15 0"', 'xyz="9.18485099361e-18 0.15 0.02"')  # along the axis (z)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mech = pkm_dhj.loads(text, source="cylindrical_offset")
    assert not mech.assembly.needed and mech.assembly.moved == {}


def test_exact_models_keep_their_reference_configuration():
    for name in ("3rps", "3rrr", "delta", "stewart", "spm", "tricept"):
        mech = pkm_dhj.load(MODELS / f"{name}.urdf")
        assert mech.assembly.moved == {}, name
        assert np.abs(mech.reference.state.theta).max() < 1e-10, name  # their gaps at q = 0 are round-off


def test_reference_values_are_kept_and_checked():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mech = pkm_dhj.loads(RRR, source="rrr", reference_q={"leg1_R1": "5deg"})
    theta = dict(zip(mech.kinematics.dof_names, mech.reference.state.theta[0]))
    assert theta["leg1_R1"] == pytest.approx(math.radians(5), abs=1e-12)  # kept as given
    assert mech.reference.residual[0] < 1e-12 and "leg1_R1" not in mech.assembly.moved
    limited = with_limits(RRR, "leg1_R1", -0.5, 0.5)
    with pytest.raises(ModelError) as info:
        pkm_dhj.loads(limited, source="rrr_limited", reference_q={"leg1_R1": "40deg"})
    assert "reference value leg1_R1=40deg is outside the joint's limits [-0.5, 0.5]" in str(info.value)


def test_closures_from_robot_yaml_are_named_in_errors(tmp_path):
    yaml = GEPETTO_YAML.replace("  - [leg3_tip, platform_A3]", "  - [leg3_tip, platform_A2]")
    path = gepetto_3rps(tmp_path / "wrong_pair", yaml)
    with pytest.raises(pkm_dhj.PkmError) as info:
        quiet_load(path, platform="platform", task="z,theta,psi")
    message = str(info.value)
    assert "robot.urdf" in message


def test_worker_processes_do_not_repeat_the_load_warnings(capfd, tmp_path, clean_rps):
    out = tmp_path / "gepetto.nc"
    argv = ["sweep", str(GEPETTO / "robot.urdf"), "--platform", "platform", "--task", "z,theta,psi"]
    argv += ["--grid", "z=0.6:0.65:2", "--grid", "theta=0:20deg:2", "--grid", "psi=0:90deg:4", "-o", str(out)]
    assert main(argv + ["--workers", "2"]) == 0
    err = capfd.readouterr().err
    assert err.count("closures do not hold at q = 0") == 1, err
    import xarray as xr

    with xr.open_dataset(out) as ds:
        assert (ds.status.values == 0).all()
        pose = {"z": 0.65, "theta": math.radians(20), "psi": math.radians(90)}
        assert float(ds.kappa.sel(**pose)) == pytest.approx(kappa(clean_rps, pose), rel=1e-8)


def test_cad_model_compiled_and_numpy_paths_agree():
    """An inexact (least-squares) model is solved by the kernels with the numpy solver's damping and step rule:
    the two paths agree on every cell of a sweep past the workspace."""
    from pkm_dhj import compiled
    from pkm_dhj.solve import system
    from pkm_dhj.workspace import parse_axis, sweep

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cad = pkm_dhj.loads(cad_spm(0.6e-6), source="cad_spm")
    sys_ = system(cad, "inverse")
    assert sys_.stall_tol > 0 and sys_.damping == cad.rank_tolerance**2
    tables = compiled._system_cache(sys_)["tables"]
    assert tables.damping == sys_.damping and not tables.square_step
    axes = [parse_axis("roll=-80deg:80deg:5"), parse_axis("pitch=-80deg:80deg:5"), parse_axis("yaw=-60deg:60deg:3")]
    fast = sweep(cad, axes, progress=False)
    with compiled.disabled():
        slow = sweep(cad, axes, progress=False)
    np.testing.assert_array_equal(fast.status.values, slow.status.values)
    ok = fast.status.values == 0
    assert ok.any()
    np.testing.assert_allclose(fast.kappa.values[ok], slow.kappa.values[ok], rtol=1e-12)
    np.testing.assert_allclose(fast.joints.values, slow.joints.values, atol=1e-10, equal_nan=True)
