"""``pkm-dhj describe``: what the loader read and derived."""

from __future__ import annotations

import json
from pathlib import Path

import pkm_dhj
from pkm_dhj.cli import main

UR5 = "package://example-robot-data/robots/ur_description/urdf/ur5_robot.urdf"
UR5_JOINTS = "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint"


def test_describe_a_delta(capsys):
    assert main(["describe", "models/delta.urdf"]) == 0
    out = capsys.readouterr().out
    assert "topology      graph (joint 'arm1_R' belongs to limbs 'rod11_S' and 'rod12_S')" in out
    assert "mobility      3  (feasible motions 9, idle 6;" in out
    assert out.count("    idle        rod") == 6
    assert "rod11_S        spherical    rod11_tip -> platform_P11" in out


def test_describe_json_of_a_serial_arm(capsys):
    argv = [
        "describe",
        UR5,
        "--platform",
        "tool0",
        "--task",
        "x,y,z,roll,pitch,yaw",
        "--orientation",
        "rpy",
        "--actuated",
        UR5_JOINTS,
        "--json",
    ]
    assert main(argv) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["structure"]["mobility"] == 6 and report["structure"]["reference_singular"] is True
    assert report["topology"] == "graph" and report["closures"] == []
    assert "error" in report["jacobian"] and "--p" in report["jacobian"]["error"]  # no default point set size


def test_describe_names_no_closures_and_lists_only_real_gaps(capsys):
    """A serial arm has no closures to assemble (not a largest gap of 0 m); the 3-RPS's closures meet at q = 0 to
    round-off (4e-29 m), which is not listed as a gap."""
    argv = ["describe", UR5, "--platform", "tool0", "--task", "x,y,z,roll,pitch,yaw", "--orientation", "rpy"]
    assert main([*argv, "--actuated", UR5_JOINTS]) == 0
    assert "    assembly    no closures: nothing to assemble at q = 0" in capsys.readouterr().out
    assert main(["describe", "models/3rps.urdf"]) == 0
    out = capsys.readouterr().out
    assert "the closures hold at q = 0" in out and "apart at the start" not in out


def test_describe_says_when_q0_is_outside_the_joint_limits(tmp_path, capsys):
    """A leg whose limits exclude q = 0 (lower 100 mm): the reference is assembled nearest q = 0 within them, and
    describe says so (not only that the closures hold at q = 0), with the leg at its limit and the joints moved;
    the platform's pose follows (the leg at 100 mm tilts it)."""
    text = Path("models/3rps.urdf").read_text()
    at = text.index('name="leg1_P"')
    start = text.index("<limit", at)
    end = text.index("/>", start) + 2
    path = tmp_path / "lifted.urdf"
    path.write_text(text[:start] + '<limit lower="0.1" upper="0.4" effort="1000" velocity="1"/>' + text[end:])
    assert main(["describe", str(path)]) == 0
    out = capsys.readouterr().out
    assert (
        "but q = 0 is outside the joint limits of leg1_P: assembled nearest it within them (leg1_P at its limit), "
        "joints moved: leg1_P +100 mm"
    ) in out
    mech = pkm_dhj.load(path)
    k = mech.dof_names.index("leg1_P")
    assert abs(mech.reference.state.theta[0, k] - 0.1) < 1e-12


def test_describe_says_where_cold_solves_of_a_singular_reference_start(capsys):
    """A 4-R arm stretched out at q = 0: describe names the generic configuration cold solves start from (the JSON
    gives its joints, those of the loader's structure sample); a regular reference gets no such line."""
    path = Path(__file__).resolve().parent / "data" / "arm4_stretched.urdf"
    assert main(["describe", str(path)]) == 0
    out = capsys.readouterr().out
    assert "    start       the generic configuration next to it, where cold solves start: turn=" in out
    assert main(["describe", str(path), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    mech = pkm_dhj.load(path)
    assert list(report["start"]["joints"].values()) == list(map(float, mech.structure.sample.state.theta[0]))
    assert main(["describe", "models/3rps.urdf"]) == 0
    assert "    start  " not in capsys.readouterr().out
