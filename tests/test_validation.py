"""Bad inputs: every validation error, triggered by a small broken model.

Each broken model is a bundled model with one edit, written to a file so that
the messages can be checked for the file name, the XML element and the names
involved (not only for the exception type).
"""

from __future__ import annotations

import math
import re

import numpy as np
import pinocchio as pin
import pytest

import pkm_dhj
from pkm_dhj import (
    ClosureError,
    CoordinateError,
    JointLimitError,
    MixedActuationError,
    MobilityError,
    ModelError,
    NameNotFound,
    OptionError,
    SingularityError,
    TopologyError,
    UnreachablePoseError,
)

LEG1_P_AXIS = '<axis xyz="0.166913146187 -0.0963673498824 0.981250903442"/>'
CLOSURE_LEG3 = '<pkm:closure name="leg3_S" type="spherical" frame1="leg3_tip" frame2="platform_A3"/>'


def edit(text: str, old: str, new: str) -> str:
    """Replace the first occurrence of ``old``, which must be there."""
    assert old in text, f"the bundled model no longer contains {old!r}"
    return text.replace(old, new, 1)


def load_broken(write_urdf, name: str, text: str, error):
    """Load a broken model from a file; return the exception info and the path."""
    path = write_urdf(name, text)
    with pytest.raises(error) as info:
        pkm_dhj.load(path)
    message = str(info.value)
    assert str(path) in message, f"{name}: the message does not name the file: {message}"
    assert info.value.source == str(path)
    return info.value, message


# ---------------------------------------------------------------------------
# unknown names
# ---------------------------------------------------------------------------


def test_unknown_closure_frame(model_text, write_urdf):
    text = edit(model_text("3rps"), 'frame1="leg1_tip"', 'frame1="leg1_tipx"')
    exc, message = load_broken(write_urdf, "unknown_frame", text, NameNotFound)
    assert exc.kind == "frame" and exc.name == "leg1_tipx"
    assert "<pkm:closure name='leg1_S'>" in message
    assert "'leg1_tipx'" in message
    # the available frames are listed
    assert "leg1_tip" in exc.available and "platform_A1" in exc.available
    assert "leg1_tip, " in message and "platform_A1" in message


def test_unknown_platform_link(model_text, write_urdf):
    text = edit(model_text("3rps"), '<pkm:platform link="platform"/>', '<pkm:platform link="plate"/>')
    exc, message = load_broken(write_urdf, "unknown_platform", text, NameNotFound)
    assert exc.kind == "link" and exc.name == "plate"
    assert "<pkm:platform link='plate'>" in message
    assert "no link named 'plate'" in message
    assert "platform" in exc.available and "leg2_rod" in message


def test_unknown_platform_reference_frame(model_text, write_urdf):
    text = edit(
        model_text("3rps"), '<pkm:platform link="platform"/>', '<pkm:platform link="platform" reference="O_prime"/>'
    )
    exc, message = load_broken(write_urdf, "unknown_reference", text, NameNotFound)
    assert exc.kind == "frame" and exc.name == "O_prime"
    assert "<pkm:platform link='platform'>" in message and "'O_prime'" in message
    assert "platform_A3" in message


def test_unknown_actuated_joint(model_text, write_urdf):
    text = edit(model_text("3rps"), '<pkm:actuated joint="leg2_P"/>', '<pkm:actuated joint="leg2_Q"/>')
    exc, message = load_broken(write_urdf, "unknown_actuator", text, NameNotFound)
    assert exc.name == "leg2_Q"
    assert "<pkm:actuated joint='leg2_Q'>" in message
    assert exc.available == ["leg1_P", "leg1_R", "leg2_P", "leg2_R", "leg3_P", "leg3_R"]
    assert "leg2_P" in message


def test_actuated_fixed_joint_is_not_a_one_dof_joint(model_text, write_urdf):
    text = edit(model_text("3rps"), '<pkm:actuated joint="leg2_P"/>', '<pkm:actuated joint="leg2_tip"/>')
    exc, message = load_broken(write_urdf, "fixed_actuator", text, NameNotFound)
    assert "<pkm:actuated joint='leg2_tip'>" in message
    assert "leg2_tip" not in exc.available  # only movable joints are offered
    assert "one-DOF joint" in message


def test_unknown_parent_link_of_a_urdf_joint(model_text, write_urdf):
    text = edit(model_text("3rps"), '<parent link="leg2_cylinder"/>', '<parent link="leg2_cyl"/>')
    exc, message = load_broken(write_urdf, "unknown_parent", text, NameNotFound)
    assert exc.kind == "link" and exc.name == "leg2_cyl"
    assert "<joint name='leg2_P'>" in message
    assert "leg2_cylinder" in exc.available


# ---------------------------------------------------------------------------
# topology
# ---------------------------------------------------------------------------

SECOND_PARENT = (
    '<joint name="extra" type="fixed"><parent link="leg2_rod"/><child link="leg1_tip"/>'
    '<origin xyz="0 0 0" rpy="0 0 0"/></joint>'
)


def test_link_with_two_parents(model_text, write_urdf):
    text = edit(model_text("3rps"), "<pkm:closure", SECOND_PARENT + "\n  <pkm:closure")
    exc, message = load_broken(write_urdf, "two_parents", text, TopologyError)
    assert "link 'leg1_tip' has two parent joints" in message
    assert "'leg1_tip'" in message and "'extra'" in message
    assert "<joint name='extra'>" in message
    assert "pkm:closure" in message  # says what to do instead


def test_pinocchio_alone_accepts_a_link_with_two_parents(model_text):
    """Why the loader checks: Pinocchio builds a model without complaint (and drops a joint)."""
    text = edit(model_text("3rps"), "<pkm:closure", SECOND_PARENT + "\n  <pkm:closure")
    try:
        model = pin.buildModelFromXML(text)
    except Exception:  # a future Pinocchio may refuse it itself; then there is nothing to show
        pytest.skip("this Pinocchio refuses a link with two parents by itself")
    names = [f.name for f in model.frames]
    assert "extra" not in names, "Pinocchio kept both parents; the corruption this check guards against is gone"


def test_link_defined_twice(model_text, write_urdf):
    link = '<link name="platform_A3"/>'
    text = edit(model_text("3rps"), link, link + link)
    _, message = load_broken(write_urdf, "link_twice", text, TopologyError)
    assert "link 'platform_A3' is defined twice" in message
    assert "<link name='platform_A3'>" in message


def test_two_closures_share_one_leg(model_text, write_urdf):
    """A second closure through leg 1, identical to leg1_S: it adds no constraint to those before it."""
    dup = '<pkm:closure name="leg1_bis" type="spherical" frame1="leg1_tip" frame2="platform_A1"/>\n  '
    text = edit(model_text("3rps"), "<pkm:actuated", dup + "<pkm:actuated")
    _, message = load_broken(write_urdf, "shared_leg", text, ClosureError)
    assert "closure 'leg1_bis' adds no constraint" in message
    assert "<pkm:closure name='leg1_bis'>" in message


def test_moving_joint_on_no_limb(model_text, write_urdf):
    """Without leg 3's closure, leg 3 dangles: its actuator moves without moving the platform."""
    text = edit(model_text("3rps"), CLOSURE_LEG3, "")
    with pytest.warns(UserWarning, match=r"joints \['leg3_R', 'leg3_P'\] move branches that neither a closure"):
        _, message = load_broken(write_urdf, "no_limb", text, MobilityError)
    assert "actuated joints ['leg3_P'] can move while the platform stays still" in message


def test_closure_onto_the_limb_that_carries_the_platform(model_text, write_urdf):
    """Tree layout: a closure from leg 1 (which carries the platform) back onto the platform at its S joint."""
    probe = (
        '<joint name="leg1_probe" type="fixed"><parent link="leg1_rod"/><child link="leg1_probe"/>'
        '<origin xyz="0.108253175473 -0.0625 0.6364" rpy="0 0 0"/></joint><link name="leg1_probe"/>\n  '
        '<pkm:closure name="leg1_S" type="spherical" frame1="leg1_probe" frame2="platform_A1"/>\n  '
    )
    text = edit(model_text("3rps_tree"), "<pkm:closure", probe + "<pkm:closure")
    _, message = load_broken(write_urdf, "tree_shared", text, ClosureError)
    assert "closure 'leg1_S' adds no constraint" in message and "<pkm:closure name='leg1_S'>" in message


def test_closure_with_both_frames_off_the_platform(model_text, write_urdf):
    """A loop between legs 1 and 2 (off the platform): accepted as a graph, it leaves the platform 1 DOF."""
    # A1 seen from leg 2's rod frame, whose origin is B2 = (-0.108253175473, -0.0625, 0)
    probe = (
        '<joint name="leg2_probe" type="fixed"><parent link="leg2_rod"/><child link="leg2_probe"/>'
        '<origin xyz="0.324759526419 -0.0625 0.6364" rpy="0 0 0"/></joint><link name="leg2_probe"/>\n  '
        '<pkm:closure name="legs12" type="spherical" frame1="leg1_tip" frame2="leg2_probe"/>\n  '
    )
    text = edit(model_text("3rps"), "<pkm:actuated", probe + "<pkm:actuated")
    _, message = load_broken(write_urdf, "both_off", text, MobilityError)
    assert "the platform 'platform' has 1 degree of freedom" in message and "2 to 6 degrees of freedom" in message


def test_limb_at_a_serial_singularity_at_q0(model_text, write_urdf):
    """Leg 1's P axis along (B1 - A1) x s1: its R and P screws are dependent at q = 0 but not nearby.

    The mobility is judged at a generic configuration next to the reference, so
    the model loads, and the reference is reported singular, with a warning (assembly branches can cross
    there: the reference mode is a neighbour's, and a regular reference chooses it).
    """
    s1 = np.array([0.5, 0.866025403784, 0.0])
    a_minus_b = np.array([0.108253175473, -0.0625, 0.6364])
    axis = np.cross(a_minus_b, s1)
    axis /= np.linalg.norm(axis)
    text = edit(model_text("3rps"), LEG1_P_AXIS, '<axis xyz="{:.15g} {:.15g} {:.15g}"/>'.format(*axis))
    with pytest.warns(UserWarning, match=r"limb_singular.*: the reference configuration is singular .*--reference-q"):
        mech = pkm_dhj.load(write_urdf("limb_singular", text))
    assert mech.mobility == 3 and mech.structure.reference_singular
    assert mech.structure.idle == 0


# ---------------------------------------------------------------------------
# closures
# ---------------------------------------------------------------------------


def test_closure_frames_apart_at_q0_are_assembled_with_a_warning(model_text, write_urdf):
    old = '<origin xyz="-0.216506350946 -0.125 0" rpy="0 0 0"/>'  # platform_A2
    text = edit(model_text("3rps"), old, '<origin xyz="-0.2 -0.125 0" rpy="0 0 0"/>')
    path = write_urdf("apart", text)
    with pytest.warns(UserWarning, match=r"at q = 0 \(closure 'leg2_S' \(leg2_tip -> platform_A2\) 0.01651 m apart\)"):
        mech = pkm_dhj.load(path)
    gap = {g.closure: g.distance for g in mech.assembly.gaps}
    assert gap["leg2_S"] == pytest.approx(0.216506350946 - 0.2, rel=1e-9)
    assert gap["leg1_S"] < 1e-15 and gap["leg3_S"] < 1e-15
    assert mech.reference.residual[0] < 1e-12 and mech.assembly.needed


def test_an_assembly_that_turns_the_platform_says_so(model_text, write_urdf):
    """The 3-RRR's floating platform written turned 30 deg about z at q = 0: the assembly nearest q = 0 turns
    it back, which the warning says (a turn that puts the reference in another mode than the one meant shows
    nowhere else); a pose whose mode then differs names the assembly and --reference-q."""
    text = edit(model_text("3rrr"), '<origin xyz="0 0 0.05" rpy="0 0 0"/>', '<origin xyz="0 0 0.05" rpy="0 0 0.5236"/>')
    path = write_urdf("turned", text)
    with pytest.warns(UserWarning, match=r"the platform turned 30 deg") as record:
        mech = pkm_dhj.load(path)
    assert "moved" not in str(record[0].message).split("; the platform")[-1]  # (O' stays where it was)
    assert mech.assembly.platform_turn == pytest.approx(0.5236, abs=1e-9) and mech.assembly.platform_shift < 1e-9
    assert "the platform turned 30 deg" in mech.assembly.summary()


def test_unknown_closure_type(model_text, write_urdf):
    text = edit(model_text("3rps"), 'type="spherical" frame1="leg2_tip"', 'type="ball" frame1="leg2_tip"')
    _, message = load_broken(write_urdf, "closure_type", text, ClosureError)
    assert "<pkm:closure name='leg2_S'>" in message
    assert "unknown closure type 'ball'" in message
    for kind in ("fixed", "revolute", "universal", "spherical", "cylindrical", "prismatic", "planar"):
        assert kind in message


def test_closure_frames_on_one_body(model_text, write_urdf):
    text = edit(model_text("3rps"), 'frame1="leg3_tip" frame2="platform_A3"', 'frame1="platform" frame2="platform_A3"')
    _, message = load_broken(write_urdf, "same_body", text, ClosureError)
    assert "<pkm:closure name='leg3_S'>" in message
    assert "'platform'" in message and "'platform_A3'" in message and "same body" in message


def test_universal_closure_axes_not_perpendicular(model_text, write_urdf):
    universal = 'name="leg1_S" type="universal" axis="1 0 0" axis2="1 0 0"'
    text = edit(model_text("3rps"), 'name="leg1_S" type="spherical"', universal)
    _, message = load_broken(write_urdf, "universal_axes", text, ClosureError)
    assert "<pkm:closure name='leg1_S'>" in message and "perpendicular" in message


def test_universal_closure_needs_both_axes(model_text, write_urdf):
    """Without ``axis`` a universal closure would take frame1's z axis unasked: refused, naming the attribute."""
    universal = 'name="leg1_S" type="universal" axis2="1 0 0"'
    text = edit(model_text("3rps"), 'name="leg1_S" type="spherical"', universal)
    _, message = load_broken(write_urdf, "universal_one_axis", text, ClosureError)
    assert "<pkm:closure name='leg1_S'>" in message and "attribute 'axis' is required" in message


@pytest.mark.parametrize(
    "old, new, expected",
    [
        (
            '<pkm:jacobian method="eq12"',
            '<pkm:jacobain method="eq12"',
            "unknown element <pkm:jacobain>: did you mean 'jacobian'?",
        ),
        (
            '<pkm:jacobian method="eq12"',
            '<pkm:jacobian mehtod="eq12"',
            "unknown attribute 'mehtod' of <pkm:jacobian>: did you mean 'method'?",
        ),
        (
            '<pkm:platform link="platform"',
            '<pkm:platform lnk="platform"',
            "unknown attribute 'lnk' of <pkm:platform>: did you mean 'link'?",
        ),
        ('name="leg2_S" type="spherical"', 'name="leg2_S" typ="spherical"', "unknown attribute 'typ' of <pkm:closure>"),
    ],
    ids=["element", "jacobian attribute", "platform attribute", "closure attribute"],
)
def test_unknown_pkm_names_are_refused(model_text, write_urdf, old, new, expected):
    """A misspelt pkm: element or attribute would be ignored (the defaults used instead): refused, with the file,
    the element and the nearest known name."""
    text = edit(model_text("3rps"), old, new)
    _, message = load_broken(write_urdf, "unknown_name", text, ModelError)
    assert expected in message


@pytest.mark.parametrize(
    "new, expected",
    [
        (
            'name="leg1_S" type="spherical" pkm:placement="reference"',
            "'pkm:placement' of <pkm:closure> is read without",
        ),
        ('name="leg1_S" type="spherical" from="elsewhere"', "unknown attribute 'from' of <pkm:closure>"),
    ],
    ids=["qualified", "from"],
)
def test_qualified_and_loader_attributes_are_refused(model_text, write_urdf, new, expected):
    text = edit(model_text("3rps"), 'name="leg1_S" type="spherical"', new)
    _, message = load_broken(write_urdf, "attribute", text, ModelError)
    assert expected in message


def test_a_pkm_element_holding_an_element_is_refused(model_text, write_urdf):
    text = edit(
        model_text("3rps"), '<pkm:actuated joint="leg2_P"/>', '<pkm:actuated joint="leg2_P"><axis/></pkm:actuated>'
    )
    _, message = load_broken(write_urdf, "inner", text, ModelError)
    assert "<pkm:actuated joint='leg2_P'>" in message and "holds an element <axis>" in message


def test_a_pkm_element_below_robot_is_refused(model_text, write_urdf):
    """A pkm: element inside a link would not be read: refused."""
    text = edit(model_text("3rps"), '<pkm:actuated joint="leg2_P"/>', "")
    text = edit(text, '<link name="base">', '<link name="base"><pkm:actuated joint="leg2_P"/>')
    _, message = load_broken(write_urdf, "nested", text, ModelError)
    assert "<pkm:actuated joint='leg2_P'>" in message and "must be a child of <robot>" in message


def test_a_closure_axis_its_type_does_not_use_is_warned_of(model_text, write_urdf):
    text = edit(model_text("3rps"), 'name="leg1_S" type="spherical"', 'name="leg1_S" type="spherical" axis="1 0 0"')
    path = write_urdf("spherical_axis", text)
    with pytest.warns(UserWarning, match=r"<pkm:closure name='leg1_S'>.*'axis' is not used by a spherical closure"):
        pkm_dhj.load(path)


def test_jacobian_angles_are_three(model_text, write_urdf):
    text = edit(model_text("3rps"), '<pkm:jacobian method="eq12"', '<pkm:jacobian angles="0deg 120deg" method="eq12"')
    _, message = load_broken(write_urdf, "two_angles", text, ModelError)
    assert "<pkm:jacobian>" in message and "2 values given" in message


def test_closure_axis_zero_vector(model_text, write_urdf):
    text = edit(model_text("3rps"), 'name="leg1_S" type="spherical"', 'name="leg1_S" type="revolute" axis="0 0 0"')
    _, message = load_broken(write_urdf, "zero_axis", text, ClosureError)
    assert "<pkm:closure name='leg1_S'>" in message and "axis='0 0 0'" in message


# ---------------------------------------------------------------------------
# actuators, mobility and task coordinates
# ---------------------------------------------------------------------------


def test_one_actuator_missing(model_text, write_urdf):
    text = edit(model_text("3rps"), '<pkm:actuated joint="leg2_P"/>', "")
    _, message = load_broken(write_urdf, "two_actuators", text, MobilityError)
    assert "3 degrees of freedom" in message and "2 joints are declared actuated" in message
    assert "leg1_P, leg3_P" in message and "declare 3" in message


def test_one_actuator_too_many(model_text, write_urdf):
    """Tricept: actuating the passive UP limb's slider gives 4 actuators for 3 DOF."""
    text = edit(
        model_text("tricept"),
        '<pkm:actuated joint="leg3_P"/>',
        '<pkm:actuated joint="leg3_P"/><pkm:actuated joint="center_P"/>',
    )
    _, message = load_broken(write_urdf, "four_actuators", text, MobilityError)
    assert "3 degrees of freedom" in message and "4 joints are declared actuated" in message
    assert "center_P" in message and "declare 3" in message


def test_two_actuators_in_one_limb(model_text, write_urdf):
    """Four actuators on a 3-DOF mechanism: redundant actuation, refused with the count."""
    text = edit(
        model_text("3rps"),
        '<pkm:actuated joint="leg2_P"/>',
        '<pkm:actuated joint="leg2_P"/><pkm:actuated joint="leg2_R"/>',
    )
    _, message = load_broken(write_urdf, "limb_two_actuators", text, MobilityError)
    assert "3 degrees of freedom, but 4 joints are declared actuated" in message
    assert "leg2_R" in message and "leg2_P" in message and "1 would be redundant actuation" in message


def test_actuator_declared_twice(model_text, write_urdf):
    text = edit(
        model_text("3rps"),
        '<pkm:actuated joint="leg2_P"/>',
        '<pkm:actuated joint="leg2_P"/><pkm:actuated joint="leg2_P"/>',
    )
    _, message = load_broken(write_urdf, "actuator_twice", text, ModelError)
    assert "joint 'leg2_P' is declared actuated twice" in message
    assert "<pkm:actuated joint='leg2_P'>" in message


def test_no_actuators(model_text, write_urdf):
    text = model_text("3rps")
    for k in (1, 2, 3):
        text = edit(text, f'<pkm:actuated joint="leg{k}_P"/>', "")
    _, message = load_broken(write_urdf, "no_actuators", text, ModelError)
    assert "<pkm:actuated" in message


@pytest.mark.parametrize(
    ("coordinates", "count"),
    [("z theta", 2), ("x y z theta", 4)],
)
def test_task_coordinate_count(model_text, write_urdf, coordinates, count):
    text = edit(model_text("3rps"), 'coordinates="z theta psi"', f'coordinates="{coordinates}"')
    exc, message = load_broken(write_urdf, f"task_{count}", text, ModelError)
    assert not isinstance(exc, MobilityError | TopologyError | ClosureError)
    assert f"<pkm:task> names {count} coordinates ({coordinates})" in message
    assert "3 degrees of freedom" in message


@pytest.mark.parametrize(
    ("model", "old", "coordinates", "still", "suggested"),
    [
        ("delta", 'coordinates="x y z"', "x y yaw", "yaw never changes", "e.g. x y z"),  # a translational platform
        ("3rrr", 'coordinates="x y yaw"', "x y z", "z never changes", "e.g. x y yaw"),  # a planar one
    ],
)
def test_task_coordinates_that_do_not_locate_the_platform(
    model_text, write_urdf, model, old, coordinates, still, suggested
):
    """Task coordinates of the right number whose rates over the motions the loops permit have rank < f (at the
    reference configuration and next to it): a pose would leave a free coordinate to the solver (z of the
    Delta given x y yaw) or name one the platform cannot change; refused with the coordinates that do change."""
    text = edit(model_text(model), old, f'coordinates="{coordinates}"')
    _, message = load_broken(write_urdf, f"task_{model}", text, ModelError)
    assert f"the task coordinates {coordinates} do not locate the platform" in message
    assert still in message and suggested in message


def test_task_coordinate_unknown_name(model_text, write_urdf):
    text = edit(model_text("3rps"), 'coordinates="z theta psi"', 'coordinates="z theta yaw"')
    _, message = load_broken(write_urdf, "task_name", text, ModelError)
    assert "<pkm:task>" in message and "'yaw'" in message
    for name in ("x", "y", "z", "psi", "theta", "phi"):
        assert f"'{name}'" in message


def test_unknown_orientation_convention(model_text, write_urdf):
    text = edit(model_text("3rps"), 'orientation="zxz"', 'orientation="xyz"')
    _, message = load_broken(write_urdf, "orientation", text, ModelError)
    assert "<pkm:task>" in message and "'xyz'" in message and "rpy" in message and "zxz" in message


def test_unknown_jacobian_method(model_text, write_urdf):
    text = edit(model_text("3rps"), 'method="eq12"', 'method="eq13"')
    _, message = load_broken(write_urdf, "method", text, ModelError)
    assert "<pkm:jacobian>" in message and "'eq13'" in message


def test_missing_platform_element(model_text, write_urdf):
    text = edit(model_text("3rps"), '<pkm:platform link="platform"/>', "")
    _, message = load_broken(write_urdf, "no_platform", text, ModelError)
    assert "<pkm:platform>" in message and "urn:pkm-dhj:1" in message


def test_malformed_xml(model_text, write_urdf):
    text = edit(model_text("3rps"), "</robot>", "")
    _, message = load_broken(write_urdf, "malformed", text, ModelError)
    assert "not well-formed XML" in message


def test_loads_names_its_source(model_text):
    text = edit(model_text("3rps"), 'frame1="leg1_tip"', 'frame1="nowhere"')
    with pytest.raises(NameNotFound) as info:
        pkm_dhj.loads(text, source="my_string_model")
    assert str(info.value).startswith("my_string_model: <pkm:closure name='leg1_S'>")


def test_wrong_task_and_actuator_names(mechanisms):
    mech = mechanisms["3rps"]
    with pytest.raises(CoordinateError) as info:
        pkm_dhj.solve_pose(mech, x=0.0, theta=0.1, psi=0.2)
    message = str(info.value)
    assert message.startswith("3rps (") and "z theta psi" in message and "missing z" in message and "x" in message
    with pytest.raises(CoordinateError) as info:
        pkm_dhj.solve_forward(mech, leg1_P=0.0, leg2_P=0.0, leg3_R=0.0)
    message = str(info.value)
    assert message.endswith("the actuators are leg1_P leg2_P leg3_P; missing leg3_P; not actuators: leg3_R")


# ---------------------------------------------------------------------------
# mixed actuation
# ---------------------------------------------------------------------------


@pytest.fixture
def mixed_3rps(model_text):
    """3-RPS with leg 1 driven at its R joint instead of its P joint."""
    text = edit(model_text("3rps"), '<pkm:actuated joint="leg1_P"/>', '<pkm:actuated joint="leg1_R"/>')
    return pkm_dhj.loads(text, source="mixed_3rps.urdf")


def test_mixed_actuation(mixed_3rps):
    mech = mixed_3rps
    # still a valid mechanism: the mobility does not depend on which joints are driven
    assert mech.mobility == mech.f == 3
    assert mech.actuator_names == ["leg1_R", "leg2_P", "leg3_P"]
    assert sorted(set(mech.actuator_kinds)) == ["prismatic", "revolute"]
    conf = pkm_dhj.solve_pose(mech, z=0.6364, theta=0.2, psi=0.3)
    assert conf.residual < 1e-10
    assert conf.generalized_jacobian().J.shape == (1, 6, 6)
    with pytest.raises(MixedActuationError) as info:
        conf.dexterity()
    message = str(info.value)
    assert "prismatic and revolute" in message and "no J_pa" in message
    with pytest.raises(MixedActuationError):
        pkm_dhj.make_spec(mech)


def test_mixed_actuation_message_names_the_joints(mixed_3rps):
    conf = pkm_dhj.solve_pose(mixed_3rps, z=0.6364, theta=0.2, psi=0.3)
    with pytest.raises(MixedActuationError) as info:
        conf.dexterity()
    message = str(info.value)
    assert "leg1_R" in message and "leg2_P" in message


# ---------------------------------------------------------------------------
# unreachable poses
# ---------------------------------------------------------------------------


def test_unreachable_forward_problem(mechanisms):
    """Leg 1 three metres longer than legs 2 and 3: no triangle closes."""
    mech = mechanisms["3rps"]
    with pytest.raises(UnreachablePoseError) as info:
        pkm_dhj.solve_forward(mech, check_limits=False, leg1_P=3.0, leg2_P=0.0, leg3_P=0.0)
    exc = info.value
    message = str(exc)
    assert exc.closure in {"leg1_S", "leg2_S", "leg3_S"}
    assert exc.residual > 0.1  # metres: the legs miss the platform by a lot
    assert f"closure '{exc.closure}'" in message and f"{exc.residual:.3g}" in message
    assert "3rps" in message and mech.source in message and "leg1_P=3" in message
    with pytest.raises(JointLimitError, match=r"actuator value leg1_P=3 m is outside the joint's URDF limits"):
        pkm_dhj.solve_forward(mech, leg1_P=3.0, leg2_P=0.0, leg3_P=0.0)  # (before any solve: no pose has it)


@pytest.fixture
def tricept_2dof(model_text):
    """Tricept whose passive limb is U only (no slider): O' stays on a sphere of radius 1.1 m about O."""
    text = model_text("tricept")
    text = edit(text, '<joint name="center_P" type="prismatic">', '<joint name="center_P" type="fixed">')
    text = edit(text, '<pkm:actuated joint="leg3_P"/>', "")
    text = edit(text, 'coordinates="x y z"', 'coordinates="x y"')
    text = edit(text, '<pkm:jacobian method="eq14" independent="translation"/>', "")
    return pkm_dhj.loads(text, source="tricept_2dof.urdf")


def test_unreachable_inverse_problem(tricept_2dof):
    mech = tricept_2dof
    assert mech.f == mech.mobility == 2
    conf = pkm_dhj.solve_pose(mech, x=0.3, y=-0.2)  # reachable: on the sphere
    assert np.linalg.norm(conf.p_world_Oprime) == pytest.approx(1.1, rel=1e-9)
    with pytest.raises(UnreachablePoseError) as info:
        pkm_dhj.solve_pose(mech, x=2.0, y=0.0)  # outside the sphere
    exc = info.value
    message = str(exc)
    # the solver reports whichever equation keeps the largest residual when it gives up
    assert exc.closure in {c.name for c in mech.closures}
    assert exc.residual > 0.1
    assert f"closure '{exc.closure}'" in message and f"{exc.residual:.3g}" in message
    assert message.startswith("tricept (tricept_2dof.urdf): ") and "x=2" in message


# ---------------------------------------------------------------------------
# singular poses
# ---------------------------------------------------------------------------


def test_actuation_singularity_platform_in_the_base_plane(mechanisms):
    """3-RPS at z = 0: the three legs and the three constraint forces all lie in the plane z = 0.

    Six coplanar lines span at most three dimensions, so J loses rank, while the
    three constraint forces (tangent to the platform circle) stay independent.
    """
    mech = mechanisms["3rps"]
    conf = pkm_dhj.solve_pose(mech, z=0.0, theta=0.0, psi=0.0, check_limits=False)
    gj = conf.generalized_jacobian()
    s = np.linalg.svd(gj.J[0], compute_uv=False)
    s_c = np.linalg.svd(gj.J_c[0], compute_uv=False)
    assert s[3] < 1e-12 * s[0] and s_c[-1] > 0.1 * s_c[0]  # independent oracle: rank J = 3, rank J_c = 3
    with pytest.raises(SingularityError) as info:
        conf.dexterity()
    assert info.value.kind == "actuation"
    message = str(info.value)
    assert message.startswith("3rps (") and "actuation singularity" in message and "z=0" in message
    # a little above the base plane the pose is regular again
    assert np.isfinite(pkm_dhj.solve_pose(mech, z=0.01, theta=0.0, psi=0.0, check_limits=False).dexterity().kappa)


def test_point_rows_that_cannot_see_the_motion(mechanisms):
    """3-RPS at its home pose: O' moves only along z, so rows $0,10 $0,20 $0,30 are rank 1."""
    mech = mechanisms["3rps"]
    conf = pkm_dhj.solve_pose(mech, z=0.6364, theta=0.0, psi=0.0)
    with pytest.raises(SingularityError) as info:
        conf.dexterity(rows=["$0,10", "$0,20", "$0,30"])
    assert info.value.kind == "points"
    assert "point rows" in str(info.value) and "theta=0" in str(info.value)


def test_point_rows_blind_at_the_reference_only_are_accepted(mechanisms):
    """The same rows see every motion once the platform tilts (the parasitic motions move O'): a regular J_pa."""
    conf = pkm_dhj.solve_pose(mechanisms["3rps"], z=0.62, theta=0.3, psi=0.7)
    assert np.isfinite(conf.dexterity(rows=["$0,10", "$0,20", "$0,30"]).kappa)


def test_point_rows_blind_everywhere_are_refused(mechanisms, model_text, write_urdf):
    """A translational Delta measured with the rows of motion type 1T2R (z velocities of three points: equal
    for every translation) would be singular at every pose: refused, naming where the rows came from and the
    systematic rule's rows; a row given twice too."""
    delta = mechanisms["delta"]
    with pytest.raises(OptionError) as info:
        pkm_dhj.make_spec(delta, motion="1T2R")
    message = str(info.value)
    assert message.startswith(f"{delta.label}: the point rows $1,20 $2,20 $3,20 (motion type 1T2R, the motion option)")
    assert (
        "they see at most 1 of its 3 degrees of freedom" in message
        and "the systematic rule picks $0,10 $0,20 $0,30" in message
    )
    text = model_text("delta")
    start = text.index("<pkm:jacobian")
    path = write_urdf(
        "delta_1t2r", text[:start] + '<pkm:jacobian motion="1T2R"/>' + text[text.index("/>", start) + 2 :]
    )
    with pytest.raises(OptionError, match=rf"\(motion type 1T2R, <pkm:jacobian motion=...> in {path}\) cannot"):
        pkm_dhj.solve_pose(pkm_dhj.load(path), x=0.0, y=0.0, z=-0.48).dexterity()
    with pytest.raises(OptionError, match=r"candidate row \$0,10 is given twice"):
        pkm_dhj.make_spec(delta, rows=("$0,10", "$0,10", "$0,30"))


def _constraint_singular_3rps(a=0.25, b3=0.125, h=0.6, mu=0.12, theta_ref=0.25):
    """A 3-RPS whose horizontal pose at height h is a constraint singularity.

    Mirror-symmetric about the plane x = 0.  Platform joints A_i on a circle of
    radius a at the paper's angles; at the singular pose S (O' = (0, 0, h),
    platform level) the revolute axes s_i are horizontal and the lines through
    A_i along s_i (the constraint forces of the legs) all pass through A_3, so
    the three constraint wrenches are coplanar and concurrent: rank 2.  The model
    is assembled at a regular pose tilted by theta_ref about x.

    Returns the URDF text, the platform joint centres A_i in the platform
    frame, and the revolute axes s_i (world) [m], [-].
    """
    ez = np.array([0.0, 0.0, 1.0])
    angles = [11 * math.pi / 6 - k * 2 * math.pi / 3 for k in range(3)]
    m = [a * np.array([math.cos(t), math.sin(t), 0.0]) for t in angles]  # A_i in the platform frame
    A_S = [h * ez + mi for mi in m]
    s = [(A_S[2] - A_S[k]) / np.linalg.norm(A_S[2] - A_S[k]) for k in (0, 1)] + [np.array([-1.0, 0.0, 0.0])]
    B = []
    for k in (0, 1):
        inward = np.cross(ez, s[k])
        inward = inward if inward @ m[k] < 0 else -inward
        B.append(A_S[k] - h * ez + mu * inward)
    B.append(np.array([0.0, b3, 0.0]))
    # reference pose: R = Rx(theta_ref), O' = (0, y0, h) with leg 1 (and by symmetry leg 2) in its plane
    c, sn = math.cos(theta_ref), math.sin(theta_ref)
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, c, -sn], [0.0, sn, c]])
    y0 = (s[0] @ B[0] - s[0] @ (Rx @ m[0])) / s[0][1]
    O_ref = np.array([0.0, y0, h])
    A_ref = [O_ref + Rx @ mi for mi in m]
    for k in range(3):
        assert abs(s[k] @ (A_ref[k] - B[k])) < 1e-14
    v = lambda x: " ".join(f"{c:.17g}" for c in x)
    out = ['<?xml version="1.0"?>', '<robot name="cs_3rps" xmlns:pkm="urn:pkm-dhj:1">', '<link name="base"/>']
    for k in range(3):
        i, leg = k + 1, A_ref[k] - B[k]
        out += [
            f'<joint name="leg{i}_R" type="revolute"><parent link="base"/><child link="leg{i}_cylinder"/>'
            f'<origin xyz="{v(B[k])}" rpy="0 0 0"/><axis xyz="{v(s[k])}"/>'
            '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>',
            f'<link name="leg{i}_cylinder"/>',
            f'<joint name="leg{i}_P" type="prismatic"><parent link="leg{i}_cylinder"/><child link="leg{i}_rod"/>'
            f'<origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="{v(leg / np.linalg.norm(leg))}"/>'
            '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>',
            f'<link name="leg{i}_rod"/>',
            f'<joint name="leg{i}_tip" type="fixed"><parent link="leg{i}_rod"/><child link="leg{i}_tip"/>'
            f'<origin xyz="{v(leg)}" rpy="0 0 0"/></joint>',
            f'<link name="leg{i}_tip"/>',
        ]
    out += [
        '<joint name="platform_joint" type="floating"><parent link="base"/><child link="platform"/>'
        f'<origin xyz="{v(O_ref)}" rpy="{theta_ref!r} 0 0"/></joint>',
        '<link name="platform"/>',
    ]
    for k in range(3):
        out += [
            f'<joint name="platform_A{k + 1}" type="fixed"><parent link="platform"/><child link="platform_A{k + 1}"/>'
            f'<origin xyz="{v(m[k])}" rpy="0 0 0"/></joint>',
            f'<link name="platform_A{k + 1}"/>',
        ]
    out += [
        f'<pkm:closure name="leg{k}_S" type="spherical" frame1="leg{k}_tip" frame2="platform_A{k}"/>' for k in (1, 2, 3)
    ]
    out += [f'<pkm:actuated joint="leg{k}_P"/>' for k in (1, 2, 3)]
    out += [
        '<pkm:platform link="platform"/>',
        '<pkm:task coordinates="z theta psi" orientation="zxz"/>',
        '<pkm:jacobian method="eq12" motion="1T2R"/>',
        "</robot>",
    ]
    return "\n".join(out), m, s


def _level_pose(mech, z_values=(0.6, 0.55, 0.65), start_thetas=(None, 0.1, 0.05, 0.02, 0.001)):
    """A solved level pose (theta = 0) of the constraint-singular 3-RPS, or None.

    Every level pose of this mechanism is singular (a one-parameter family), so
    the pose solver iterates on a singular system there and may give up; try a
    few heights and warm starts, and return the first that converges.
    """
    for z in z_values:
        for theta in start_thetas:
            try:
                start = None if theta is None else pkm_dhj.solve_pose(mech, z=z, theta=theta, psi=0.0)
                return pkm_dhj.solve_pose(mech, start=start, z=z, theta=0.0, psi=0.0)
            except UnreachablePoseError:
                continue
    return None


def test_constraint_singularity():
    text, attachments, r_axes = _constraint_singular_3rps(h=0.6)
    mech = pkm_dhj.loads(text, source="cs_3rps.urdf")
    assert mech.mobility == 3  # regular where it is assembled
    # approaching the level pose, kappa grows like 1 / theta
    k1 = pkm_dhj.solve_pose(mech, z=0.6, theta=0.01, psi=0.0).dexterity().kappa
    k2 = pkm_dhj.solve_pose(mech, z=0.6, theta=0.001, psi=0.0).dexterity().kappa
    assert 50 < k1 < k2 and k2 / k1 == pytest.approx(10.0, rel=0.05)
    conf = _level_pose(mech)
    assert conf is not None, "the pose solver converged onto none of the (singular) level poses"
    assert abs(conf.coordinates["theta"]) < 1e-9
    # independent oracle: the constraint force lines through A_i along the R axes s_i have rank 2
    R = conf.R_world_platform
    lines = np.array([np.concatenate([s, np.cross(R @ a, s)]) for a, s in zip(attachments, r_axes, strict=True)])
    sv = np.linalg.svd(lines, compute_uv=False)
    assert sv[-1] < 1e-9 * sv[0] and sv[1] > 0.1 * sv[0]
    with pytest.raises(SingularityError) as info:
        conf.dexterity()
    assert info.value.kind == "constraint"
    message = str(info.value)
    assert (
        message.startswith("cs_3rps (cs_3rps.urdf): ") and "constraint singularity" in message and "theta=0" in message
    )


def test_joint_limits_make_a_pose_unreachable(mechanisms):
    """A pose whose legs would leave their URDF strokes is refused, naming the joint and its limits."""
    with pytest.raises(pkm_dhj.JointLimitError) as info:
        pkm_dhj.solve_pose(mechanisms["3rps"], z=5.0, theta=0.0, psi=0.0)
    err = info.value
    assert err.joint.endswith("_P") and err.value > err.upper
    assert err.joint in str(err) and "limits" in str(err)
    conf = pkm_dhj.solve_pose(mechanisms["3rps"], z=5.0, theta=0.0, psi=0.0, check_limits=False)
    assert conf.residual < 1e-10


def test_task_angles_of_the_other_orientation_are_named(model_text):
    with pytest.raises(ModelError) as info:
        pkm_dhj.loads(model_text("3rps"), source="rps.urdf", task=["z", "roll", "pitch"])
    assert '(roll, pitch: angles of orientation="rpy", --orientation rpy)' in str(info.value)


def test_an_export_assembled_by_placing_the_platform_says_so(model_text):
    """Only the floating platform moves to assemble the file: the warning says so (no empty list of joints)."""
    text = edit(
        model_text("3rps"), '<origin xyz="0 0 0.6364" rpy="0 0 0"/>', '<origin xyz="0 0 0.6564" rpy="0.1 0 0"/>'
    )
    ending = r"assembled nearest it by placing the platform \(the platform moved 20 mm and turned 5.73 deg\)$"
    with pytest.warns(UserWarning, match=rf"tilt.urdf: .* apart\); {ending}"):
        mech = pkm_dhj.loads(text, source="tilt.urdf")
    assert mech.reference.residual[0] < 1e-12


def test_solve_forward_refuses_a_dict_as_its_start(model_text):
    mech = pkm_dhj.loads(model_text("3rps"), source="rps.urdf")
    with pytest.raises(TypeError, match="start must be a Configuration, not dict"):
        pkm_dhj.solve_forward(mech, {"leg1_P": 0.1, "leg2_P": 0.1, "leg3_P": 0.1})


def test_the_row_check_does_not_depend_on_p(mechanisms):
    """Blind rows stay refused at any p (the twists' round-off is not scaled by p), seeing rows stay accepted."""
    for p in (1e-6, 1e-3, 10.0, 1e3):
        with pytest.raises(OptionError, match="cannot measure every motion"):
            pkm_dhj.make_spec(mechanisms["delta"], motion="1T2R", p=p)
        with pytest.raises(OptionError, match="cannot measure every motion"):  # O' of a wrist never moves
            pkm_dhj.make_spec(mechanisms["spm"], rows=("$0,10", "$0,20", "$0,30"), p=p)
        assert pkm_dhj.make_spec(mechanisms["delta"], rows=("$0,10", "$0,20", "$0,30"), p=p).p == p


def test_an_actuated_branch_that_carries_nothing_is_named_as_such(model_text, write_urdf):
    """One actuator too many, on a finger of the platform: the finger is named (not a redundant chain)."""
    finger = (
        '<link name="finger"/><joint name="finger_j" type="prismatic"><parent link="platform"/>'
        '<child link="finger"/><origin xyz="0 0 0.05"/><axis xyz="1 0 0"/>'
        '<limit lower="-0.1" upper="0.1" effort="1" velocity="1"/></joint><pkm:actuated joint="finger_j"/>'
    )
    text = model_text("3rps").replace('<pkm:platform link="platform"/>', finger + '<pkm:platform link="platform"/>')
    path = write_urdf("finger", text)
    with pytest.warns(UserWarning, match=r"\['finger_j'\] move branches that neither a closure nor the platform"):
        with pytest.raises(MobilityError, match=r"actuated joints \['finger_j'\] can move while the platform"):
            pkm_dhj.load(path)


def test_an_actuator_value_at_its_limit_written_to_fewer_digits_is_accepted(model_text, write_urdf):
    """Limits of 1 deg written to 12 digits, the actuator given 1deg: within the limits, as the solved joints
    are tested (widened by 1e-9 of the range against round-off); 1.001 deg is refused before any solve."""
    text = model_text("3rrr")
    limits = re.findall(r'<limit lower="[^"]*" upper="[^"]*"', text)
    assert limits
    for old in set(limits):
        text = text.replace(old, '<limit lower="-0.0174532925199" upper="0.0174532925199"')
    mech = pkm_dhj.load(write_urdf("one_degree", text))
    first = mech.actuator_names[0]
    rest = {n: 0.0 for n in mech.actuator_names[1:]}
    conf = pkm_dhj.solve_forward(mech, **{first: math.radians(1.0)}, **rest)
    assert conf.actuators[first] == pytest.approx(math.radians(1.0), abs=1e-15)
    beyond = f"{math.radians(1.001):.12g}"
    with pytest.raises(JointLimitError, match=rf"actuator value {first}={beyond} rad is outside"):
        pkm_dhj.solve_forward(mech, **{first: math.radians(1.001)}, **rest)


def test_a_model_in_millimetres_is_warned_of(model_text):
    """A file written in millimetres reads as a robot hundreds of metres across: warned of at load, naming the
    size and the fix; the bundled file, in metres, loads without it."""
    import warnings

    from lxml import etree

    root = etree.fromstring(model_text("3rps").encode())
    for el in root.iter():
        if el.get("xyz") is not None:
            el.set("xyz", " ".join(repr(1000.0 * float(v)) for v in el.get("xyz").split()))
    for joint in root.iter("joint"):
        limit = joint.find("limit")
        if joint.get("type") == "prismatic" and limit is not None:
            for side in ("lower", "upper"):
                limit.set(side, repr(1000.0 * float(limit.get(side))))
    with pytest.warns(UserWarning, match=r"mm_3rps.urdf: the model is 6\d\d.\d m across .* millimetres"):
        pkm_dhj.loads(etree.tostring(root).decode(), "mm_3rps.urdf")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        pkm_dhj.loads(model_text("3rps"), "3rps.urdf")


# ---------------------------------------------------------------------------
# processing instructions, and the file's line numbers in what Pinocchio's parser reads
# ---------------------------------------------------------------------------

PI_EDITS = (
    ('<joint name="leg3_R" type="revolute">', '<?foo bar?>\n<joint name="leg3_R" type="revolute">'),
    ("  </link>", "  <?editor\n   fold?>\n  </link>"),
    ("</robot>", "<?end?>\n</robot>"),
)
LAYOUT_EDITS = (
    (
        '<robot name="3rps"',
        '<!-- a comment\n     before the robot -->\n<?xml-stylesheet href="u.xsl"?>\n<robot name="3rps"',
    ),
    ('  <link name="leg1_cylinder">', '  <!-- a\n\n  comment -->\n  <link\n     name="leg1_cylinder"\n  >'),
    ('<joint name="leg2_R" type="revolute">', '<joint name="leg2_R"\n    type="revolute"\n  >'),
)


def test_processing_instructions_inside_robot_are_accepted(model_text, write_urdf, mechanisms):
    """A ``<?foo bar?>`` inside ``<robot>`` (which Pinocchio's URDF parser refuses) is left out, like one before it."""
    text = model_text("3rps")
    for old, new in PI_EDITS:
        text = edit(text, old, new)
    mech = pkm_dhj.load(write_urdf("pi_inner", text))
    pose = {"z": 0.6364, "theta": 0.35, "psi": 0.5}
    want = pkm_dhj.solve_pose(mechanisms["3rps"], **pose).dexterity().kappa
    assert pkm_dhj.solve_pose(mech, **pose).dexterity().kappa == pytest.approx(want, rel=1e-12)


@pytest.mark.parametrize(
    "edits", [LAYOUT_EDITS[:1], LAYOUT_EDITS, LAYOUT_EDITS + PI_EDITS], ids=["prolog", "comments_and_tags", "with_pis"]
)
def test_pinocchio_reads_each_element_on_its_line_of_the_file(model_text, write_urdf, monkeypatch, edits):
    """The text given to Pinocchio holds every element on its line of the file (the line of the end of its start
    tag, as in the messages naming elements), however many lines the prolog, comments, processing instructions
    and start tags take: the line numbers in its parser's messages are the file's."""
    from lxml import etree

    text = model_text("3rps")
    for old, new in edits:
        text = edit(text, old, new)
    read: list[str] = []
    build = pin.buildModelFromXML

    def spy(xml, *args, **kwargs):
        read.append(xml)
        return build(xml, *args, **kwargs)

    monkeypatch.setattr(pin, "buildModelFromXML", spy)
    pkm_dhj.load(write_urdf("layout", text))
    parser = etree.XMLParser(remove_comments=True, remove_pis=True)
    want = [(e.tag, e.get("name"), e.sourceline) for e in etree.fromstring(text.encode(), parser).iter()]
    got = [(e.tag, e.get("name"), e.sourceline) for e in etree.fromstring(read[0].encode()).iter()]
    assert got == want
    assert got[0][2] == 6  # (<robot> after the two lines of a comment and a PI)


def test_pinocchios_line_numbers_are_those_of_the_file():
    """A node Pinocchio's parser refuses, left in the tree, is reported on its line of the file."""
    from lxml import etree

    from pkm_dhj.urdf_checks import _captured_stderr, _urdf_text

    text = '<?xml version="1.0"?>\n<!-- a\n comment -->\n<robot name="r">\n  <link\n    name="a"/>\n'
    text += "  <?foo bar\n baz?>\n</robot>"
    root = etree.fromstring(text.encode(), etree.XMLParser(remove_comments=True))
    tree = etree.tostring(root)
    with _captured_stderr() as said, pytest.raises(ValueError):
        pin.buildModelFromXML(_urdf_text(root))
    assert "XML_ERROR_PARSING_DECLARATION" in said.text and "Line number=7:" in said.text
    assert etree.tostring(root) == tree  # (the newlines were added to the text made, not to the tree)
