"""MuJoCo models: MJCF mechanisms give the kappa of their URDF equivalents; connect, weld, actuators, errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj.errors import ModelError
from pkm_dhj.mjcf import is_mjcf, to_urdf

MODELS = Path(__file__).resolve().parent.parent / "models"
N_POSES = 20
TOL = 1e-9
RPS = {"platform": "platform", "task": "z theta psi"}
RRR = {"platform": "platform", "task": "x y yaw", "orientation": "rpy"}
BALL = '<joint name="leg1_S" type="ball" limited="false"/>'  # (MuJoCo reads a ball's range as a cone: none)


def load_mjcf(path: Path, **options) -> pkm_dhj.Mechanism:
    return pkm_dhj.loads(to_urdf(path), source=str(path), **options)


def rps_poses() -> list[dict[str, float]]:
    rng = np.random.default_rng(9)
    return [
        {"z": rng.uniform(0.58, 0.69), "theta": rng.uniform(0.0, 0.6), "psi": rng.uniform(-math.pi, math.pi)}
        for _ in range(N_POSES)
    ]


def rrr_poses() -> list[dict[str, float]]:
    rng = np.random.default_rng(5)
    return [
        {"x": rng.uniform(-0.06, 0.06), "y": rng.uniform(-0.06, 0.06), "yaw": rng.uniform(-0.3, 0.3)}
        for _ in range(N_POSES)
    ]


def assert_same_kappa(mjcf: pkm_dhj.Mechanism, urdf: pkm_dhj.Mechanism, poses) -> None:
    for pose in poses:
        got = pkm_dhj.solve_pose(mjcf, **pose).dexterity().kappa
        want = pkm_dhj.solve_pose(urdf, **pose).dexterity().kappa
        assert abs(got - want) <= TOL * want, (pose, got, want)


@pytest.fixture(scope="module")
def rps() -> pkm_dhj.Mechanism:
    return load_mjcf(MODELS / "3rps_mjcf.xml", **RPS)


@pytest.fixture(scope="module")
def rrr() -> pkm_dhj.Mechanism:
    return load_mjcf(MODELS / "3rrr_mjcf.xml", **RRR)


def test_3rps_connect_gives_the_kappa_of_the_urdf(rps):
    assert_same_kappa(rps, pkm_dhj.load(MODELS / "3rps.urdf"), rps_poses())


def test_3rrr_weld_gives_the_kappa_of_the_urdf(rrr):
    assert_same_kappa(rrr, pkm_dhj.load(MODELS / "3rrr.urdf"), rrr_poses())


def test_connect_is_spherical_and_weld_is_fixed(rps, rrr):
    assert [(c.name, c.type) for c in rps.closures] == [("leg2_S", "spherical"), ("leg3_S", "spherical")]
    assert [(c.name, c.type) for c in rrr.closures] == [("leg2_W", "fixed"), ("leg3_W", "fixed")]


def test_actuators_are_read_from_the_actuator_elements(rps, rrr):
    assert list(rps.actuator_names) == ["leg1_P", "leg2_P", "leg3_P"]
    assert list(rrr.actuator_names) == ["leg1_R1", "leg2_R1", "leg3_R1"]
    other = load_mjcf(MODELS / "3rps_mjcf.xml", actuated="leg3_P leg1_P leg2_P", **RPS)
    assert list(other.actuator_names) == ["leg3_P", "leg1_P", "leg2_P"]


def test_limits_ball_expansion_and_degrees():
    """Ranges through default classes, degrees converted for hinges only, a ball as three continuous joints."""
    text = to_urdf(MODELS / "3rps_mjcf.xml")
    model = pkm_dhj.loads(text, source="3rps_mjcf", **RPS).model
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    for name, limit in (("leg1_P", 0.4), ("leg2_R", 1.57079632679)):
        q = model.joints[model.getJointId(name)].idx_q
        assert (lower[q], upper[q]) == pytest.approx((-limit, limit), abs=1e-12)
    for axis in "xyz":
        assert f'name="leg1_S_{axis}" type="continuous"' in text
    rrr_text = to_urdf(MODELS / "3rrr_mjcf.xml")
    assert 'name="leg1_R3" type="continuous"' in rrr_text  # limited="false" through childclass
    assert f'lower="{-math.pi!r}" upper="{math.pi!r}"' in rrr_text  # range="-180 180" in degrees


def test_several_joints_in_one_body_equal_a_ball(tmp_path, rps):
    """Three hinges in one body (a Pinocchio composite joint) become a chain of three revolute joints."""
    hinges = "".join(
        f'<joint name="leg1_S{k}" type="hinge" axis="{a}" limited="false"/>'
        for k, a in ((1, "1 0 0"), (2, "0 1 0"), (3, "0 0 1"))
    )
    mech = load_mjcf(variant(tmp_path, BALL, hinges), **RPS)
    assert {"leg1_S1", "leg1_S2", "leg1_S3"} <= set(mech.kinematics.dof_names)
    assert_same_kappa(mech, rps, rps_poses()[:3])


def test_is_mjcf(tmp_path):
    assert is_mjcf(MODELS / "3rps_mjcf.xml")
    assert not is_mjcf(MODELS / "3rps.urdf")
    other = tmp_path / "robot.xml"
    other.write_text('<?xml version="1.0"?>\n<!-- <mujoco> -->\n<robot name="r"/>')
    assert not is_mjcf(other)
    assert not is_mjcf(tmp_path / "missing.xml")


def variant(tmp_path: Path, old: str, new: str, name: str = "3rps_mjcf.xml") -> Path:
    text = (MODELS / name).read_text()
    assert old in text
    path = tmp_path / name
    path.write_text(text.replace(old, new))
    return path


def error_of(path: Path) -> str:
    with pytest.raises(ModelError) as info:
        to_urdf(path)
    message = str(info.value)
    assert str(path) in message and "\n" not in message
    return message


def test_not_mujoco_xml_is_refused():
    assert "root element must be <mujoco>" in error_of(MODELS / "3rps.urdf")


def test_actuator_on_a_missing_joint_is_refused(tmp_path):
    path = variant(tmp_path, '<position name="m3" joint="leg3_P"/>', '<position name="m3" joint="leg9_P"/>')
    message = error_of(path)
    assert (
        "<position name='m3' joint='leg9_P'>" in message
        and "no joint named 'leg9_P'" in message
        and "leg3_P" in message
    )


def test_connect_naming_an_unknown_body_is_refused(tmp_path):
    path = variant(tmp_path, 'body1="leg3_tip"', 'body1="leg3_top"')
    message = error_of(path)
    assert "<connect name='leg3_S'>" in message and "no body named 'leg3_top'" in message and "leg3_tip" in message


def test_external_entities_are_refused(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("0.1")
    path = tmp_path / "evil.xml"
    text = (MODELS / "3rps_mjcf.xml").read_text()
    path.write_text(f'<!DOCTYPE mujoco [<!ENTITY x SYSTEM "file://{secret}">]>\n' + text.replace("0.155", "&x;"))
    message = error_of(path)
    assert "external entity 'x'" in message and "0.1" not in message
    unused = tmp_path / "doctype.xml"
    unused.write_text(f'<!DOCTYPE mujoco [<!ENTITY x SYSTEM "file://{secret}">]>\n' + text)
    assert "a <!DOCTYPE> (entity declarations) is not accepted" in error_of(unused)


def test_free_joints_and_several_top_level_bodies_are_refused(tmp_path):
    free = variant(tmp_path, BALL, '<freejoint name="leg1_S"/>')
    assert "'leg1_S' of body 'leg1_tip' is a free joint" in error_of(free)
    two = variant(tmp_path, "  </worldbody>", '    <body name="extra"/>\n  </worldbody>')
    assert "2 top-level bodies" in error_of(two)


def test_unsupported_equality_is_refused(tmp_path):
    path = variant(tmp_path, "</equality>", '<joint joint1="leg1_R" joint2="leg2_R"/></equality>')
    assert "<joint> equality constraints are not supported" in error_of(path)


def test_a_value_outside_a_joints_range_is_named_in_the_words_of_the_mjcf_file(rps):
    """An MJCF joint's limits are its ``range``, not URDF limits (an actuator value, and a solved pose)."""
    with pytest.raises(pkm_dhj.JointLimitError) as info:
        pkm_dhj.solve_forward(rps, leg1_P=0.5, leg2_P=0.0, leg3_P=0.0)
    assert "leg1_P=0.5 m is outside the joint's range in the MJCF file [-0.4, 0.4] m" in str(info.value)
    with pytest.raises(pkm_dhj.JointLimitError) as info:
        pkm_dhj.solve_pose(rps, z=1.2, theta=0.0, psi=0.0)
    assert "outside its range in the MJCF file" in str(info.value) and "URDF" not in str(info.value)
    urdf = pkm_dhj.load(MODELS / "3rps.urdf")
    with pytest.raises(pkm_dhj.JointLimitError, match="outside the joint's URDF limits"):
        pkm_dhj.solve_forward(urdf, leg1_P=0.5, leg2_P=0.0, leg3_P=0.0)


@pytest.mark.parametrize(
    "old, new",
    [
        ('<body name="leg2_rod">', "<body>"),  # Pinocchio leaves it out, with leg2_tip
        ('<body name="leg2_rod">', '<body pos="0 0 0">'),  # Pinocchio names it leg2_cylinderBis
        ('<body name="leg2_rod">', '<body name="">'),
    ],
    ids=["bare", "with_pos", "empty_name"],
)
def test_a_body_without_a_name_is_refused_with_its_line(tmp_path, old, new):
    """Pinocchio 4.1 leaves out a ``<body>`` without attributes (losing or misplacing the bodies in it) and reads
    a second unnamed body as a copy of the first: an unnamed body is refused, by its line, with the fix."""
    path = variant(tmp_path, old, new)
    line = path.read_text().splitlines().index(f"        {new}") + 1
    message = error_of(path)
    assert f" (line {line}): a <body> has no name" in message and "give the body a name" in message


def test_a_frame_is_refused_with_its_line(tmp_path):
    """Pinocchio 4.1 leaves out everything inside a MuJoCo 3 ``<frame>``."""
    text = (MODELS / "3rps_mjcf.xml").read_text()
    start = '      <body name="leg3_cylinder" pos="0 0.125 0">'
    assert start in text and text.count("    </body>\n  </worldbody>") == 1
    text = text.replace(start, '      <frame pos="0 0.1 0">\n  <body name="leg3_cylinder" pos="0 0.025 0">')
    text = text.replace("    </body>\n  </worldbody>", "    </frame>\n    </body>\n  </worldbody>")
    text = text.replace("      </body>\n    </frame>", "      </body>\n      </frame>")
    path = tmp_path / "frame.xml"
    path.write_text(text)
    line = text.splitlines().index('      <frame pos="0 0.1 0">') + 1
    message = error_of(path)
    assert f"<frame> (line {line}): <frame> is not supported" in message
    assert "Move its bodies" in message and "pos and orientation folded into theirs" in message


def test_the_mjcf_models_load_in_mujoco():
    """The bundled MJCF models are MuJoCo models (masses, a ball's range), with MuJoCo's constraints met at the
    reference configuration and its body placements those of Pinocchio's model."""
    mujoco = pytest.importorskip("mujoco")
    import pinocchio as pin

    for name in ("3rps_mjcf.xml", "3rrr_mjcf.xml"):
        model = mujoco.MjModel.from_xml_path(str(MODELS / name))
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        assert model.neq == 2 and np.all(model.body_mass[model.body_weldid != 0] > 0)  # (the moving bodies)
        assert np.abs(data.efc_pos[data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY]).max() < 1e-9
        pmodel = pin.buildModelFromMJCF(str(MODELS / name))
        pdata = pmodel.createData()
        pin.framesForwardKinematics(pmodel, pdata, pin.neutral(pmodel))
        for b in range(1, model.nbody):
            body = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b)
            placement = pdata.oMf[pmodel.getFrameId(body, pin.FrameType.BODY)]
            assert np.allclose(placement.translation, data.xpos[b], atol=1e-12), body
            assert np.allclose(placement.rotation, data.xmat[b].reshape(3, 3), atol=1e-12), body
    ball = mujoco.MjModel.from_xml_path(str(MODELS / "3rps_mjcf.xml")).joint("leg1_S")
    assert ball.type == mujoco.mjtJoint.mjJNT_BALL and not ball.limited
