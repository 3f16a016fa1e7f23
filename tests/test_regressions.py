"""Layouts and joint models beyond the bundled files: CAD-style limbs, continuous joints, spurious branches."""

import re
from pathlib import Path

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj.analysis import attachment_points, make_spec
from pkm_dhj.closure import Closure, FrameRef
from pkm_dhj.rotations import elementary

MODELS = Path(__file__).resolve().parent.parent / "models"
RPS = (MODELS / "3rps.urdf").read_text()
A2 = np.array([-0.25 * np.cos(np.pi / 6), -0.125, 0.0])  # leg 2's S centre in the platform frame [m]


def remove(text: str, kind: str, name: str) -> str:
    pattern = re.compile(rf'\s*<{kind} name="{name}"[^>]*?(/>|>.*?</{kind}>)', re.S)
    assert pattern.search(text), (kind, name)
    return pattern.sub("", text, count=1)


def joint(name, kind, parent, child, xyz=(0, 0, 0), axis=None):
    axis_el = f'<axis xyz="{" ".join(map(str, axis))}"/>' if axis is not None else ""
    limit = '<limit lower="-3" upper="3" effort="1" velocity="1"/>' if kind != "fixed" else ""
    return (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{" ".join(map(str, xyz))}" rpy="0 0 0"/>{axis_el}{limit}</joint><link name="{child}"/>'
    )


def cad_layout_3rps() -> str:
    """Leg 2 exported CAD-style: R on the base, then its S (three revolutes) and P hanging from the platform,
    closed by a fixed closure at the R joint."""
    B2 = np.array([-0.125 * np.cos(np.pi / 6), -0.0625, 0.0])
    leg = B2 - (A2 + [0, 0, 0.6364])  # from A2 down to B2, world axes at q = 0
    text = RPS
    for kind, name in (
        ("joint", "leg2_P"),
        ("link", "leg2_rod"),
        ("joint", "leg2_tip"),
        ("link", "leg2_tip"),
        ("joint", "platform_A2"),
        ("link", "platform_A2"),
    ):
        text = remove(text, kind, name)
    chain = (
        joint("leg2_S3", "revolute", "platform", "leg2_s3", A2, (0, 0, 1))
        + joint("leg2_S2", "revolute", "leg2_s3", "leg2_s2", axis=(0, 1, 0))
        + joint("leg2_S1", "revolute", "leg2_s2", "leg2_s1", axis=(1, 0, 0))
        + joint("leg2_P", "prismatic", "leg2_s1", "leg2_slider", axis=tuple(leg / np.linalg.norm(leg)))
        + joint("leg2_foot", "fixed", "leg2_slider", "leg2_foot", tuple(leg))
    )
    return text.replace(
        '<pkm:closure name="leg2_S" type="spherical" frame1="leg2_tip" frame2="platform_A2"/>',
        chain + '<pkm:closure name="leg2_R" type="fixed" frame1="leg2_cylinder" frame2="leg2_foot"/>',
    )


def test_limb_hanging_from_the_platform_meets_it_at_its_first_joint():
    """The point set comes from where each limb meets the platform, whatever the export layout."""
    ref = pkm_dhj.load(MODELS / "3rps.urdf")
    cad = pkm_dhj.loads(cad_layout_3rps(), source="3rps_cad")
    np.testing.assert_allclose(attachment_points(cad)[1], A2, atol=1e-12)
    assert make_spec(cad).p == pytest.approx(make_spec(ref).p)
    for task in ({"z": 0.6364, "theta": 0.0, "psi": 0.0}, {"z": 0.62, "theta": 0.3, "psi": 0.7}):
        a = pkm_dhj.solve_pose(ref, **task).dexterity()
        b = pkm_dhj.solve_pose(cad, **task).dexterity()
        np.testing.assert_allclose(b.J_pa, a.J_pa, atol=1e-9)


def welded_plate_3rps(leg3_on_plate: bool) -> str:
    """The tree-layout 3-RPS with its platform in two parts: leg 2 ends in its S (three revolutes) carrying a
    plate, welded to the platform by a fixed closure whose frames lie 5 cm off the S centre. With
    ``leg3_on_plate``, leg 3's S closes on the plate instead of the platform (no serial limbs: a graph)."""
    tree = (MODELS / "3rps_tree.urdf").read_text()
    off = np.array([0.04, -0.03, 0.01])  # the plate's origin from leg 2's S centre [m]
    A3 = np.array([0.0, 0.25, 0.0])  # leg 3's S centre in the platform frame
    plate = (
        joint("leg2_S1", "revolute", "leg2_tip", "leg2_s1", axis=(1, 0, 0))
        + joint("leg2_S2", "revolute", "leg2_s1", "leg2_s2", axis=(0, 1, 0))
        + joint("leg2_S3", "revolute", "leg2_s2", "leg2_s3", axis=(0, 0, 1))
        + joint("plate_mount", "fixed", "leg2_s3", "plate", tuple(off))
        + joint("plate_A3", "fixed", "plate", "plate_A3", tuple(A3 - A2 - off))
        + joint("platform_weld", "fixed", "platform", "platform_weld", tuple(A2 + off))
        + '<pkm:closure name="plate_weld" type="fixed" frame1="platform_weld" frame2="plate"/>'
    )
    text = tree.replace('<pkm:closure name="leg2_S" type="spherical" frame1="leg2_tip" frame2="platform_A2"/>', plate)
    assert text != tree and 'name="platform_A3"' in text
    if leg3_on_plate:
        text = text.replace('frame1="leg3_tip" frame2="platform_A3"', 'frame1="leg3_tip" frame2="plate_A3"')
    return text


@pytest.mark.parametrize("leg3_on_plate", [False, True], ids=["limbs", "graph"])
def test_a_part_welded_to_the_platform_gives_its_joint_centre(leg3_on_plate):
    """A platform in two parts (a fixed closure): the point set comes from the limbs' joint centres, not from
    where the weld's frames happen to lie, so p, beta and kappa are the one-part model's."""
    ref = pkm_dhj.load(MODELS / "3rps.urdf")
    welded = pkm_dhj.loads(welded_plate_3rps(leg3_on_plate), source="3rps_welded")
    assert welded.topology == ("graph" if leg3_on_plate else "limbs")
    spec, want = make_spec(welded), make_spec(ref)
    assert spec.p == pytest.approx(want.p, abs=1e-12)
    # (the graph's points come in another order: closure frames first; the same points, J_pa's rows permuted)
    angles = np.sort(np.mod(spec.beta, 2 * np.pi))
    np.testing.assert_allclose(angles, np.sort(np.mod(want.beta, 2 * np.pi)), atol=1e-12)
    assert spec.beta_from == "the angles of the three platform joint centres"
    for task in ({"z": 0.6364, "theta": 0.0, "psi": 0.0}, {"z": 0.62, "theta": 0.3, "psi": 0.7}):
        a = pkm_dhj.solve_pose(ref, **task).dexterity()
        b = pkm_dhj.solve_pose(welded, **task).dexterity()
        assert b.kappa == pytest.approx(a.kappa, rel=1e-10)
        np.testing.assert_allclose(b.singular_values, a.singular_values, rtol=1e-10)
        if not leg3_on_plate:
            np.testing.assert_allclose(b.J_pa, a.J_pa, atol=1e-9)


def test_continuous_joint_on_any_axis():
    text = RPS.replace('<joint name="leg3_R" type="revolute">', '<joint name="leg3_R" type="continuous">')
    cont = pkm_dhj.loads(text, source="3rps_continuous")
    ref = pkm_dhj.load(MODELS / "3rps.urdf")
    task = {"z": 0.62, "theta": 0.3, "psi": 2.0}
    assert pkm_dhj.solve_pose(cont, **task).dexterity().kappa == pytest.approx(
        pkm_dhj.solve_pose(ref, **task).dexterity().kappa, rel=1e-12
    )


def test_tree_layout_forward_solve_reports_the_orientation_angles():
    acts = {"leg1_P": 0.01, "leg2_P": 0.0, "leg3_P": -0.005}
    a = pkm_dhj.solve_forward(pkm_dhj.load(MODELS / "3rps.urdf"), **acts).coordinates
    b = pkm_dhj.solve_forward(pkm_dhj.load(MODELS / "3rps_tree.urdf"), **acts).coordinates
    for name in a:
        assert b[name] == pytest.approx(a[name], abs=1e-9), name


def test_axis_closure_half_turn_is_flagged():
    """The axis residual of a revolute closure vanishes with the axis reversed too: that branch is refused."""
    frame = FrameRef("f", 0, np.eye(3), np.zeros(3))
    closure = Closure("c", "revolute", frame, frame, np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, 1.0]), np.eye(3))
    R1 = np.broadcast_to(np.eye(3), (3, 3, 3))
    R2 = np.stack(
        [
            elementary("z", np.array([2.0]))[0],
            elementary("x", np.array([np.pi]))[0],
            elementary("y", np.array([0.3]))[0],
        ]
    )
    np.testing.assert_array_equal(closure.flipped(R1, R2), [False, True, False])
