"""``pkm-dhj describe``: what the loader read and derived."""

from __future__ import annotations

import json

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
