"""Bad inputs end in one line naming the file and the problem (issue 10, sections 3 to 5).

Each test feeds one kind of bad input, through the Python API (the error is a
:class:`pkm_dhj.PkmError` whose message names the file and the problem) and,
where the command line reads it, through ``pkm_dhj.cli.main`` (status 2 and
exactly one stderr line ``pkm-dhj: error: ...`` naming the file).
"""

from __future__ import annotations

import math
import re
import socket
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import pkm_dhj
from pkm_dhj import ClosureError, CoordinateError, ModelError, PkmError, SweepFileError, TopologyError
from pkm_dhj.cli import MAX_CSV_FIELD, main, read_poses
from pkm_dhj.conventions import MAX_YAML_ALIASES, MAX_YAML_BYTES
from pkm_dhj.grid import MAX_AXIS_VALUES
from pkm_dhj.model import MAX_MODEL_BYTES, MAX_TREE_DEPTH
from pkm_dhj.results import open_sweep
from pkm_dhj.units import ANGLE_LIMIT_TURNS, LENGTH_LIMIT, parse_pose
from pkm_dhj.workspace import sweep, sweep_poses

ROOT = Path(__file__).resolve().parent.parent
RPS = str(ROOT / "models" / "3rps.urdf")
RRR = str(ROOT / "models" / "3rrr.urdf")
POSE = ["--pose", "z=0.6", "theta=0", "psi=0"]
JACOBIAN_3RPS = '<pkm:jacobian method="eq12" motion="1T2R"/>'


def edit(text: str, old: str, new: str) -> str:
    assert old in text, f"the bundled model no longer contains {old!r}"
    return text.replace(old, new, 1)


def one_line_error(capsys, argv, named, *expected) -> str:
    """Run the command line: status 2, one stderr line ``pkm-dhj: error: ...`` naming ``named`` and ``expected``."""
    assert main([str(a) for a in argv]) == 2, argv
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("pkm-dhj: error: "), err
    assert str(named) in lines[0], (named, lines[0])
    for text in expected:
        assert text in lines[0], (text, lines[0])
    return lines[0]


def raises(error, call, *expected):
    """``call()`` raises ``error`` (a PkmError) whose message holds every ``expected`` text; returns the message."""
    assert issubclass(error, PkmError)
    with pytest.raises(error) as info:
        call()
    message = str(info.value)
    for text in expected:
        assert text in message, (text, message)
    return message


@pytest.fixture
def model_dir(tmp_path, model_text):
    """``model_dir("3rps", text=None)``: a folder of its own holding the model (for a robot.yaml beside it)."""

    def make(name: str = "3rps", text: str | None = None) -> Path:
        folder = tmp_path / f"model_{len(list(tmp_path.iterdir()))}"
        folder.mkdir()
        path = folder / f"{name}.urdf"
        path.write_text(text if text is not None else model_text(name))
        return path

    return make


# ---------------------------------------------------------------------------
# 3. values far outside the model's scale, refused up front
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "pose, named",
    [
        ({"z": 1e300, "theta": 0.0, "psi": 0.0}, "pose z"),
        ({"z": -1e20, "theta": 0.0, "psi": 0.0}, "pose z"),
        ({"z": 0.6, "theta": 1e300, "psi": 0.0}, "pose theta"),
        ({"z": 0.6, "theta": 0.0, "psi": 1e20}, "pose psi"),
        ({"z": 0.6, "theta": 0.0, "psi": math.inf}, "pose psi"),
    ],
)
def test_solve_pose_refuses_values_far_outside_the_model(mechanisms, pose, named):
    mech = mechanisms["3rps"]
    message = raises(CoordinateError, lambda: pkm_dhj.solve_pose(mech, **pose), mech.source, named)
    assert "far outside the model" in message or "turns" in message or "not a finite number" in message


def test_solve_forward_refuses_values_far_outside_the_model(mechanisms):
    rps, rrr = mechanisms["3rps"], mechanisms["3rrr"]
    message = raises(
        CoordinateError,
        lambda: pkm_dhj.solve_forward(rps, leg1_P=1e300, leg2_P=0.0, leg3_P=0.0),
        rps.source,
        "leg1_P",
        f"{LENGTH_LIMIT:g} times the model size",
    )
    assert f"{rps.length_scale:.4g} m" in message
    raises(
        CoordinateError,
        lambda: pkm_dhj.solve_forward(rrr, leg1_R1=1e300, leg2_R1=0.0, leg3_R1=0.0),
        rrr.source,
        "leg1_R1",
        f"more than {ANGLE_LIMIT_TURNS} turns",
    )


def test_angles_beyond_a_turn_are_reduced_modulo_a_turn(mechanisms):
    """An orientation angle or a revolute actuator value beyond a turn is the same pose, solved as such."""
    rps, rrr = mechanisms["3rps"], mechanisms["3rrr"]
    near = pkm_dhj.solve_pose(rps, z=0.6, theta=0.2, psi=0.5)
    far = pkm_dhj.solve_pose(rps, z=0.6, theta=0.2, psi=0.5 + 3 * 2 * math.pi)
    np.testing.assert_allclose(far.theta, near.theta, atol=1e-9)
    assert far.coordinates["psi"] == pytest.approx(0.5)
    near = pkm_dhj.solve_forward(rrr, leg1_R1=0.1, leg2_R1=0.0, leg3_R1=-0.05)
    far = pkm_dhj.solve_forward(rrr, leg1_R1=0.1 - 2 * 2 * math.pi, leg2_R1=0.0, leg3_R1=-0.05)
    np.testing.assert_allclose(far.theta, near.theta, atol=1e-9)


@pytest.mark.parametrize(
    "argv, named",
    [
        (["solve", RPS, "--pose", "z=1e300", "theta=0", "psi=0"], "pose z"),
        (["solve", RPS, "--pose", "z=0.6", "theta=1e300", "psi=0"], "pose theta"),
        (["solve", RPS, "--pose", "z=0.6", "theta=0", "psi=1e20"], "pose psi"),
        (["kappa", RRR, "--pose", "x=0", "y=0", "yaw=1e300"], "pose yaw"),
        (["solve", RPS, "--actuators", "leg1_P=1e300", "leg2_P=0", "leg3_P=0"], "leg1_P"),
        (["solve", RRR, "--actuators", "leg1_R1=1e300", "leg2_R1=0", "leg3_R1=0"], "leg1_R1"),
    ],
)
def test_command_line_refuses_values_far_outside_the_model(capsys, argv, named):
    one_line_error(capsys, argv, argv[1], named)


def test_grids_far_outside_the_model_are_refused(mechanisms, capsys, tmp_path):
    mech = mechanisms["3rps"]
    raises(CoordinateError, lambda: sweep(mech, ["z=0:1e300:3", "theta=0:0:1", "psi=0:0:1"]), mech.source, "axis z")
    raises(CoordinateError, lambda: sweep(mech, ["z=0.6:0.6:1", "theta=0:1e300:2", "psi=0:0:1"]), "axis theta")
    out = tmp_path / "o.nc"
    grid = ["--grid", "z=0.6:0.6:1", "--grid", "theta=0:0:1"]
    one_line_error(capsys, ["sweep", RPS, *grid, "--grid", "psi=1e20:1e20:1", "-o", out], RPS, "grid axis psi")
    one_line_error(
        capsys,
        ["sweep", RPS, *grid, "--grid", "psi=0:1:1000000000000", "-o", out],
        RPS,
        f"more than {MAX_AXIS_VALUES:,} values",
    )
    assert not out.exists()


def test_csv_poses_far_outside_the_model_are_refused(mechanisms, capsys, tmp_path):
    mech = mechanisms["3rps"]
    for row, named in (("1e300,0,0", "z"), ("0.6,1e300,0", "theta"), ("0.6,0,nan", "psi")):
        path = tmp_path / f"far_{named}.csv"
        path.write_text(f"z,theta,psi\n0.6,0,0\n{row}\n")
        raises(CoordinateError, lambda p=path: read_poses(mech, str(p)), str(path), "line 3", f"{named}:")
        one_line_error(capsys, ["sweep", RPS, "--poses", path, "-o", tmp_path / "o.nc"], path, "line 3")


def test_sweep_poses_from_python_refuses_values_far_outside_the_model(mechanisms):
    mech = mechanisms["3rps"]
    for row, named in (([1e300, 0, 0], "z"), ([0.6, 1e300, 0], "theta"), ([0.6, 0, 1e20], "psi")):
        poses = np.array([[0.6364, 0.1, 0.2], row])
        raises(CoordinateError, lambda p=poses: sweep_poses(mech, p, progress=False), "pose 1", f"{named}:")


def test_sweep_poses_reduces_angles_beyond_a_turn_and_keeps_the_labels(mechanisms):
    mech = mechanisms["3rps"]
    poses = np.array([[0.6364, 0.2, 0.5], [0.6364, 0.2 + 2 * math.tau, 0.5 - 3 * math.tau]])
    ds = sweep_poses(mech, poses, progress=False)
    assert np.isclose(float(ds.kappa[0]), float(ds.kappa[1]), rtol=1e-10, atol=0)
    assert float(ds.theta[1]) == poses[1, 1] and float(ds.psi[1]) == poses[1, 2]


def test_robot_yaml_alias_bomb_is_refused_quickly(model_dir):
    path = model_dir()
    levels = ["a: &a [x, x, x, x, x, x, x, x, x]"]
    for k in range(1, 9):
        prev, name = chr(ord("a") + k - 1), chr(ord("a") + k)
        levels.append(f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 9) + "]")
    (path.parent / "robot.yaml").write_text("\n".join(levels) + "\nclosed_loop: *i\n")
    message = raises(ModelError, lambda: pkm_dhj.load(path), "robot.yaml", f"more than {MAX_YAML_ALIASES} aliases")
    assert len(message) < 300


def test_robot_yaml_size_and_nesting_are_limited(model_dir):
    path = model_dir()
    yaml_path = path.parent / "robot.yaml"
    yaml_path.write_text("# " + "x" * MAX_YAML_BYTES + "\n")
    raises(ModelError, lambda: pkm_dhj.load(path), str(yaml_path), "larger than 1 MiB")
    yaml_path.write_text("closed_loop: " + "[" * 5000 + "]" * 5000 + "\n")
    raises(ModelError, lambda: pkm_dhj.load(path), str(yaml_path), "nested more than")


# ---------------------------------------------------------------------------
# 4. one line naming the file and the problem
# ---------------------------------------------------------------------------


def test_model_that_is_not_utf8(capsys, tmp_path, model_text):
    path = tmp_path / "latin1.urdf"
    path.write_bytes(model_text("3rps").replace("3-RPS", "3-RPS \u00e9", 1).encode("latin-1"))
    raises(ModelError, lambda: pkm_dhj.load(path), str(path), "not UTF-8 text: byte 0xe9 at line 2")
    one_line_error(capsys, ["solve", path, *POSE], path, "not UTF-8")
    raises(ModelError, lambda: pkm_dhj.loads(b"<robot>\xff</robot>", source="bytes.urdf"), "bytes.urdf", "not UTF-8")


def test_a_model_in_the_encoding_its_xml_declaration_names(tmp_path, model_text):
    """A file in ISO-8859-1 that says so (``<?xml ... encoding="ISO-8859-1"?>``, as older CAD exporters write
    it) is valid XML: read in that encoding, accented names and all, with the bundled model's kappa; the same
    text given as a str or as those bytes to loads is the same model (its declaration no longer says how its
    UTF-8 bytes are parsed); undeclared Latin-1 stays refused (above)."""
    text = model_text("3rps").replace("3-RPS", "3-RPS mod\u00e8le", 1)
    text = text.replace('name="leg1_P"', 'name="jambe1_\u00e9"').replace('joint="leg1_P"', 'joint="jambe1_\u00e9"')
    assert text.startswith('<?xml version="1.0"?>') and "jambe1_\u00e9" in text
    latin = text.replace('<?xml version="1.0"?>', '<?xml version="1.0" encoding="ISO-8859-1"?>', 1)
    path = tmp_path / "latin1_declared.urdf"
    path.write_bytes(latin.encode("latin-1"))
    clean = pkm_dhj.solve_pose(pkm_dhj.load(RPS), z=0.6, theta=0.2, psi=0.3).dexterity().kappa
    for mech in (pkm_dhj.load(path), pkm_dhj.loads(latin.encode("latin-1"), source="b"), pkm_dhj.loads(latin)):
        assert "jambe1_\u00e9" in mech.dof_names and "jambe1_\u00e9" in mech.actuator_names
        assert pkm_dhj.solve_pose(mech, z=0.6, theta=0.2, psi=0.3).dexterity().kappa == pytest.approx(clean, rel=1e-12)


def test_pose_file_that_is_not_utf8(capsys, tmp_path, mechanisms):
    path = tmp_path / "poses.csv"
    path.write_bytes(b"z,theta,psi\n0.6,0,0\n\xff0.6,0,0\n")
    raises(CoordinateError, lambda: read_poses(mechanisms["3rps"], str(path)), str(path), "byte 0xff at line 3")
    one_line_error(capsys, ["sweep", RPS, "--poses", path, "-o", tmp_path / "o.nc"], path, "not UTF-8")


def test_robot_yaml_that_is_not_utf8(capsys, model_dir):
    path = model_dir()
    (path.parent / "robot.yaml").write_bytes(b"closed_loop: [[leg1_tip\xff, platform_A1]]\n")
    raises(ModelError, lambda: pkm_dhj.load(path), "robot.yaml", "not UTF-8 text: byte 0xff at line 1, column 24")
    one_line_error(capsys, ["solve", path, *POSE], path.parent / "robot.yaml", "not UTF-8")


@pytest.mark.parametrize("old, new", [('<link name="leg1_rod">', "<link>"), ('<link name="base">', '<link name=" ">')])
def test_link_without_a_name(capsys, model_text, write_urdf, old, new):
    path = write_urdf("nameless", edit(model_text("3rps"), old, new))
    raises(ModelError, lambda: pkm_dhj.load(path), str(path), "a <link> has no name", "(line ")
    one_line_error(capsys, ["solve", path, *POSE], path, "no name")


def test_joint_without_a_name(model_text, write_urdf):
    path = write_urdf("nameless", edit(model_text("3rps"), '<joint name="leg1_P" type="prismatic">', "<joint>"))
    raises(ModelError, lambda: pkm_dhj.load(path), str(path), "a <joint> has no name")


@pytest.mark.parametrize("axis", ["nan 0 1", "0 inf 1", "-inf 0 0", "0 0 1e999"])
def test_closure_axis_not_finite(capsys, model_text, write_urdf, axis):
    old = 'frame2="platform_C1" axis="0 0 1"'
    path = write_urdf("axis", edit(model_text("3rrr"), old, f'frame2="platform_C1" axis="{axis}"'))
    raises(ClosureError, lambda: pkm_dhj.load(path), str(path), "leg1_R3", f"axis='{axis}'", "finite")
    one_line_error(capsys, ["solve", path, "--pose", "x=0", "y=0", "yaw=0"], path, "finite")


def test_point_set_size_far_outside_the_model(capsys, mechanisms, model_text, write_urdf):
    one_line_error(capsys, ["kappa", RPS, *POSE, "--p", "1e300"], RPS, "option --p", "far outside the model")
    one_line_error(capsys, ["kappa", RPS, *POSE, "--p", "inf"], RPS, "p: cannot read 'inf'")
    for radius in ("1e300", "-1mm", "0"):
        path = write_urdf(
            "radius", edit(model_text("3rps"), JACOBIAN_3RPS, JACOBIAN_3RPS[:-2] + f' radius="{radius}"/>')
        )
        raises(ModelError, lambda p=path: pkm_dhj.load(p), str(path), "<pkm:jacobian>", f"radius={radius}")
        one_line_error(capsys, ["kappa", path, *POSE], path, "radius")


@pytest.mark.parametrize(
    "text, expected",
    [
        ("closed_loop: 5\n", "'closed_loop' must be a list of pairs of frame names, got 5"),
        ("name_mot: 7\n", "'name_mot' must be a list of names, got 7"),
        ("closed_loop: [[leg1_tip, platform_A1, x]]\n", "closed_loop entry 1 must be a pair"),
        ("closed_loop: [[leg1_tip, platform_A1]]\ntype: 5\n", "'type' must be a list"),
        ("name_mot: [[leg1_P]]\n", "'name_mot' entry 1 must be a name"),
        ("[1, 2]\n", "expected a mapping"),
    ],
)
def test_robot_yaml_of_the_wrong_shape(capsys, model_dir, text, expected):
    path = model_dir()
    (path.parent / "robot.yaml").write_text(text)
    raises(ModelError, lambda: pkm_dhj.load(path), str(path.parent / "robot.yaml"), expected)
    one_line_error(capsys, ["solve", path, *POSE], path.parent / "robot.yaml", expected)


def test_pose_file_field_over_128_kb(capsys, tmp_path, mechanisms):
    path = tmp_path / "big.csv"
    path.write_text("z,theta,psi\n0.6,0,0\n" + "0" * (MAX_CSV_FIELD + 10) + ",0,0\n")
    raises(CoordinateError, lambda: read_poses(mechanisms["3rps"], str(path)), str(path), "line 3", "field larger")
    one_line_error(capsys, ["sweep", RPS, "--poses", path, "-o", tmp_path / "o.nc"], path, "field larger")
    assert MAX_CSV_FIELD == 128 * 1024


@pytest.fixture(scope="module")
def good_sweep(tmp_path_factory):
    path = tmp_path_factory.mktemp("sweeps") / "good.nc"
    grid = ["--grid", "z=0.55:0.65:3", "--grid", "theta=0:10deg:2", "--grid", "psi=0:0:1"]
    assert main(["sweep", RPS, *grid, "-o", str(path)]) == 0
    return path


def _set(var, change):
    def apply(ds):
        ds[var] = (ds[var].dims, change(ds[var].values.copy()), ds[var].attrs)
        return ds

    return apply


def _drop_attr(name):
    def apply(ds):
        del ds.attrs[name]
        return ds

    return apply


TAMPERED = {
    "no kappa": (lambda ds: ds.drop_vars("kappa"), "no variable kappa"),
    "no status": (lambda ds: ds.drop_vars("status"), "no variable status"),
    "no joints": (lambda ds: ds.drop_vars("joints"), "no variable joints"),
    "no coordinate z": (lambda ds: ds.drop_vars("z"), "no coordinate z"),
    "no coordinate joint": (lambda ds: ds.drop_vars("joint"), "no coordinate joint"),
    "float status": (_set("status", lambda v: v.astype(float) + 0.5), "not integer codes"),
    "status 99": (_set("status", lambda v: np.full_like(v, 99)), "codes outside 0 to"),
    "inf kappa": (_set("kappa", lambda v: np.full_like(v, np.inf)), "has kappa inf"),
    "negative kappa": (_set("kappa", lambda v: -v), "not a condition number"),
    "NaN kappa": (_set("kappa", lambda v: np.full_like(v, np.nan)), "has kappa nan"),
    "NaN joints": (_set("joints", lambda v: np.full_like(v, np.nan)), "joints that are not finite"),
    "no model_sha256": (_drop_attr("model_sha256"), "no model_sha256"),
    "status of another shape": (lambda ds: ds.assign(status=(("psi",), np.zeros(1, np.int8))), "dimensions (psi)"),
}


@pytest.mark.parametrize("case", sorted(TAMPERED))
def test_tampered_sweep_is_refused_by_plot_and_view(capsys, tmp_path, good_sweep, case):
    change, expected = TAMPERED[case]
    with xr.open_dataset(good_sweep) as ds:
        tampered = change(ds.load())
    path = tmp_path / "tampered.nc"
    tampered.to_netcdf(path)
    raises(SweepFileError, lambda: open_sweep(path), str(path), expected)
    image, page = tmp_path / "p.png", tmp_path / "v.html"
    one_line_error(capsys, ["plot", path, "-o", image], path, expected)
    one_line_error(capsys, ["view", RPS, "--sweep", path, "--html", page], path, expected)
    assert not image.exists() and not page.exists()


def test_foreign_or_empty_sweep_is_refused(capsys, tmp_path):
    foreign = tmp_path / "foreign.nc"
    xr.Dataset({"a": ("t", np.arange(3.0))}).to_netcdf(foreign)
    empty = tmp_path / "empty.nc"
    xr.Dataset().to_netcdf(empty)
    nothing = tmp_path / "nothing.nc"
    nothing.write_bytes(b"")
    for path, expected in ((foreign, "no variable kappa"), (empty, "no variable kappa"), (nothing, "cannot read")):
        raises(SweepFileError, lambda p=path: open_sweep(p), str(path), expected)
        one_line_error(capsys, ["plot", path, "-o", tmp_path / "p.png"], path, expected)


def test_the_good_sweep_is_accepted(good_sweep):
    assert open_sweep(good_sweep)["kappa"].shape == (3, 2, 1)


@pytest.mark.skipif(not hasattr(__import__("os"), "fork"), reason="the damaged-file guard needs os.fork")
def test_a_sweep_file_that_crashes_or_hangs_the_netcdf_library_is_refused(good_sweep, monkeypatch):
    """The HDF5 library can crash (SIGSEGV) or loop on a damaged file: a forked child reads it first."""
    import os
    import signal

    from pkm_dhj import results

    monkeypatch.setattr(xr, "open_dataset", lambda *args, **kwargs: os.kill(os.getpid(), signal.SIGSEGV))
    raises(SweepFileError, lambda: open_sweep(good_sweep), str(good_sweep), "damaged", "crashed", "signal 11")
    monkeypatch.setattr(xr, "open_dataset", lambda *args, **kwargs: time.sleep(30))
    assert "did not end within 0.5 s" in results._read_in_a_child(good_sweep, timeout=0.5)


@pytest.mark.skipif(not hasattr(__import__("os"), "fork"), reason="the damaged-file guard needs os.fork")
def test_only_the_child_reads_a_sweep_file(good_sweep, monkeypatch):
    """The dataset comes from the forked child: the command never reads the file with the NetCDF library
    (a check in a child followed by a read of its own crashed, now and then, on damaged files), and an error
    raised by the child's read is the command's, naming the file."""
    calls = []
    real = xr.open_dataset

    def counted(*args, **kwargs):
        calls.append(args)  # (counted in this process only: the child's calls stay in the child)
        return real(*args, **kwargs)

    monkeypatch.setattr(xr, "open_dataset", counted)
    ds = open_sweep(good_sweep)
    assert calls == [] and ds["kappa"].shape == (3, 2, 1)

    def broken(*args, **kwargs):
        raise OSError("NetCDF: HDF error")

    monkeypatch.setattr(xr, "open_dataset", broken)
    raises(SweepFileError, lambda: open_sweep(good_sweep), str(good_sweep), "HDF error")


def test_viewer_port_already_taken(capsys):
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        line = one_line_error(capsys, ["view", RPS, "--port", port], "--port", f"port {port}", "already in use")
    assert "Traceback" not in line


def test_viewer_child_reports_a_taken_port_in_one_line():
    """The race the parent's check cannot close: the child says it in one line, which the parent shows."""
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        env = {"PYTHONPATH": str(ROOT / "src"), "PATH": "/usr/bin:/bin"}
        done = subprocess.run(
            [sys.executable, "-m", "pkm_dhj.viewer", "--serve", "--port", str(port)],
            capture_output=True,
            text=True,
            timeout=60,
            env=env,
            stdin=subprocess.DEVNULL,
        )
    assert done.returncode == 3
    assert done.stderr.strip().count("\n") == 0 and f"port {port}" in done.stderr, done.stderr


def test_urdf_parser_messages_are_folded_into_the_error(capfd, model_text, write_urdf):
    path = write_urdf("bogus", edit(model_text("3rps"), 'name="leg1_P" type="prismatic"', 'name="leg1_P" type="bogus"'))
    raises(ModelError, lambda: pkm_dhj.load(path), str(path), "not a valid URDF", "Joint [leg1_P] has no known type")
    assert capfd.readouterr().err == ""  # nothing of urdfdom's own printing is left on stderr


def test_urdf_parser_messages_on_a_model_built_anyway_become_one_warning(capfd, model_text, write_urdf):
    path = write_urdf("radiusless", edit(model_text("3rps"), '<sphere radius="0.02"/>', "<sphere/>"))
    with pytest.warns(UserWarning, match="Sphere shape must have a radius attribute"):
        pkm_dhj.load(path)
    assert capfd.readouterr().err == ""


def _chain(text: str, depth: int) -> str:
    links = "".join(
        f'<link name="c{k}"/><joint name="f{k}" type="fixed"><parent link="{"base" if k == 0 else f"c{k - 1}"}"/>'
        f'<child link="c{k}"/></joint>'
        for k in range(depth)
    )
    return edit(text, "<pkm:closure", links + "<pkm:closure")


def test_deep_chain_of_fixed_joints_is_refused_before_pinocchio(capsys, model_text, write_urdf):
    path = write_urdf("deep", _chain(model_text("3rps"), 5000))
    raises(TopologyError, lambda: pkm_dhj.load(path), str(path), f"more than {MAX_TREE_DEPTH} joints deep")
    one_line_error(capsys, ["solve", path, *POSE], path, "joints deep")
    assert pkm_dhj.load(write_urdf("shallow", _chain(model_text("3rps"), MAX_TREE_DEPTH - 10))).f == 3


def test_model_size_is_limited(tmp_path):
    path = tmp_path / "huge.urdf"
    path.write_bytes(b"<robot>" + b" " * MAX_MODEL_BYTES + b"</robot>")
    raises(ModelError, lambda: pkm_dhj.load(path), str(path), "larger than 64 MiB")


# ---------------------------------------------------------------------------
# 5. accepted silently before, refused or handled now
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "attrs, expected",
    [('radius="30deg"', "radius is a length"), ('angles="0mm 120mm 240mm"', "angles is an angle")],
)
def test_jacobian_settings_of_the_wrong_unit_kind(capsys, model_text, write_urdf, attrs, expected):
    path = write_urdf("units", edit(model_text("3rps"), JACOBIAN_3RPS, JACOBIAN_3RPS[:-2] + f" {attrs}/>"))
    raises(ModelError, lambda: pkm_dhj.load(path), str(path), "<pkm:jacobian>", expected)
    one_line_error(capsys, ["kappa", path, *POSE], path, expected)


def test_jacobian_settings_with_units_of_the_right_kind_are_read(model_text):
    text = edit(model_text("3rps"), JACOBIAN_3RPS, JACOBIAN_3RPS[:-2] + ' radius="250mm" angles="0 120deg 240deg"/>')
    settings = pkm_dhj.loads(text, source="units.urdf").jacobian
    assert settings.radius == pytest.approx(0.25)
    np.testing.assert_allclose(settings.angles, np.radians([0.0, 120.0, 240.0]))


def test_coordinate_given_twice(capsys):
    raises(CoordinateError, lambda: parse_pose(["z=0.6", "z=0.7", "theta=0"]), "z is given twice", "z=0.6", "z=0.7")
    one_line_error(capsys, ["solve", RPS, "--pose", "z=0.6", "z=0.7", "theta=0", "psi=0"], RPS, "z is given twice")
    argv = ["solve", RPS, "--actuators", "leg1_P=0", "leg1_P=1mm", "leg2_P=0", "leg3_P=0"]
    one_line_error(capsys, argv, RPS, "leg1_P is given twice")
    one_line_error(capsys, ["view", RPS, "--pose", "z=0.6", "psi=0", "psi=1deg", "theta=0"], RPS, "psi is given twice")


def test_pose_file_with_a_byte_order_mark(tmp_path, mechanisms, capsys):
    plain, marked = tmp_path / "plain.csv", tmp_path / "marked.csv"
    plain.write_text("z,theta,psi\n0.6,0.1,0.2\n0.62,0,0\n")
    marked.write_bytes(b"\xef\xbb\xbf" + plain.read_bytes())
    np.testing.assert_array_equal(read_poses(mechanisms["3rps"], str(marked)), [[0.6, 0.1, 0.2], [0.62, 0.0, 0.0]])
    assert main(["sweep", RPS, "--poses", str(marked), "-o", str(tmp_path / "m.nc")]) == 0
    assert "error" not in capsys.readouterr().err


def test_pose_files_separated_by_tabs_or_by_semicolons_with_decimal_commas_are_read(tmp_path, mechanisms, capsys):
    """A tab-separated file, and a European spreadsheet's export (';' separators, decimal commas), read as the
    comma-separated file: the separator is the one the header uses (a header of task names holds no other)."""
    mech = mechanisms["3rps"]
    expected = [[0.6364, 0.1, 0.2], [0.64, -0.2, 0.3]]
    texts = {
        "tabs": "z\ttheta\tpsi\n0.6364\t0.1\t0.2\n0.64\t-0.2\t0.3\n",
        "excel_eu": "\ufeffz;theta;psi\r\n0,6364;0,1;0,2\r\n0,64;-0,2;0,3\r\n",
        "semicolons": "z;theta;psi\n0.6364;0.1;0.2\n0.64;-0.2;0.3\n",
    }
    for name, text in texts.items():
        path = tmp_path / f"{name}.csv"
        path.write_bytes(text.encode())
        np.testing.assert_array_equal(read_poses(mech, str(path)), expected, err_msg=name)
        assert main(["sweep", RPS, "--poses", str(path), "-o", str(tmp_path / f"{name}.nc"), "--no-progress"]) == 0
        assert "error" not in capsys.readouterr().err


def test_pose_file_values_may_carry_the_command_lines_units(tmp_path, mechanisms, capsys):
    """``636.4mm``, ``20deg`` in a pose file mean what they mean on ``--pose``; a unit of the wrong kind or an unknown
    one is refused naming the line, the coordinate and the value; an angle with a unit draws no "no unit" warning."""
    mech = mechanisms["3rps"]
    path = tmp_path / "units.csv"
    path.write_text("z,theta,psi\n636.4mm,10deg,0.2\n63.64 cm,0.1rad,400deg\n")
    poses = read_poses(mech, str(path))
    np.testing.assert_allclose(
        poses, [[0.6364, math.radians(10), 0.2], [0.6364, 0.1, math.radians(40)]], rtol=1e-15, atol=1e-15
    )
    assert capsys.readouterr().err == ""
    for row, expected in (
        ("0.6,10mm,0", "theta=10mm: theta is an angle (rad, deg)"),
        ("0.6,0,0.2in", "psi: cannot read '0.2in' as a number with an optional unit (cm, deg, m, mm, rad)"),
        ("0.6,,0", "theta: no value"),
    ):
        bad = tmp_path / "bad.csv"
        bad.write_text(f"z,theta,psi\n0.6,0,0\n{row}\n")
        raises(CoordinateError, lambda b=bad: read_poses(mech, str(b)), str(bad), "line 3", expected, f"got {row}")
        one_line_error(capsys, ["sweep", RPS, "--poses", bad, "-o", tmp_path / "o.nc"], bad, "line 3", expected)


def test_pose_file_decimal_commas_and_separators_that_cannot_be_read_are_named(tmp_path, mechanisms, capsys):
    """A decimal comma outside a ';'-separated file, a thousands separator, a header of one field separated by
    spaces: refused saying which separator or decimal mark was found and what the reader takes."""
    mech = mechanisms["3rps"]
    cases = {
        "z\ttheta\tpsi\n0,6364\t0,1\t0,2\n": ("line 2", "z: '0,6364' has a decimal comma", "separated by ';'"),
        'z,theta,psi\n"0,6364",0.1,0.2\n': ("line 2", "z: '0,6364' has a decimal comma", "separated by ';'"),
        "z;theta;psi\n0,6364;1.000,5;0\n": ("line 2", "theta: '1.000,5'", "thousands"),
        "z theta psi\n0.6364 0.1 0.2\n": ("the header is one field", "commas, tabs or ';'"),
    }
    for k, (text, expected) in enumerate(cases.items()):
        path = tmp_path / f"bad{k}.csv"
        path.write_text(text)
        raises(CoordinateError, lambda p=path: read_poses(mech, str(p)), str(path), *expected)
        one_line_error(capsys, ["sweep", RPS, "--poses", path, "-o", tmp_path / "o.nc"], path, *expected)


def test_a_length_in_millimetres_without_its_unit_is_warned_of(tmp_path, mechanisms, capsys):
    """z = 636.4 without a unit is 636.4 m, a thousand times the 3-RPS's size, where 636.4 mm is inside it: warned
    of, with the fix, in --pose, in --grid and in a pose file (the values are still read as metres); a length
    within 50 model sizes is not."""
    path = tmp_path / "mm.csv"
    path.write_text("z,theta,psi\n0.6364,0,0\n636.4,0,0\n600,0,0\n")
    read_poses(mechanisms["3rps"], str(path))
    err = capsys.readouterr().err
    expected = (
        f"{path}, line 3: z: 636.4 has no unit and is read as 636.4 m, 1,000 times the model's size (0.636 m); "
        "did you mean 636.4mm? (and 1 more value of z like it)"
    )
    assert err.count("\n") == 1 and expected in err
    assert main(["solve", RPS, "--pose", "z=636.4", "theta=0", "psi=0"]) == 2
    assert "pose z: 636.4 has no unit and is read as 636.4 m" in capsys.readouterr().err
    out = str(tmp_path / "g.nc")
    assert main(["sweep", RPS, "--grid", "z=500:700:2", "--grid", "theta=0", "--grid", "psi=0", "-o", out]) == 0
    assert "grid z: 500 has no unit and is read as 500 m" in capsys.readouterr().err
    assert main(["solve", RPS, "--pose", "z=0.6364", "theta=0", "psi=0"]) == 0
    assert "has no unit" not in capsys.readouterr().err


def test_pose_file_angle_beyond_a_turn_warns_as_the_pose_option_does(tmp_path, mechanisms, capsys):
    path = tmp_path / "poses.csv"
    path.write_text("z,theta,psi\n0.6,0,0\n0.6,0,20\n0.6,0,-30\n")
    poses = read_poses(mechanisms["3rps"], str(path))
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("pkm-dhj: warning: ")
    assert f"{path}, line 3: psi: 20 has no unit and is read as 20 rad" in err and "did you mean 20deg" in err
    assert "1 more values of psi beyond a turn" in err
    np.testing.assert_allclose(
        poses[:, 2], [0.0, math.remainder(20.0, 2 * math.pi), math.remainder(-30.0, 2 * math.pi)]
    )
    assert main(["solve", RPS, "--pose", "z=0.6", "theta=0", "psi=20", "--no-limits"]) == 0
    assert "psi: 20 has no unit and is read as 20 rad; did you mean 20deg?" in capsys.readouterr().err


@pytest.mark.parametrize(
    "old, new, joint",
    [
        ('lower="-0.4" upper="0.4"', 'lower="0.4" upper="-0.4"', "leg1_P"),
        ('lower="-1.57079632679" upper="1.57079632679"', 'lower="1" upper="-1"', "leg1_R"),
    ],
)
def test_reversed_joint_limits(capsys, model_text, write_urdf, old, new, joint):
    path = write_urdf("reversed", edit(model_text("3rps"), old, new))
    raises(ModelError, lambda: pkm_dhj.load(path), str(path), f"joint '{joint}' has reversed limits")
    one_line_error(capsys, ["solve", path, *POSE], path, joint, "reversed limits")


def test_mimic_joint_is_refused(capsys, model_text, write_urdf):
    limit = '<limit lower="-0.4" upper="0.4" effort="1000" velocity="1"/>'
    path = write_urdf("mimic", edit(model_text("3rps"), limit, limit + '<mimic joint="leg2_P" multiplier="1"/>'))
    raises(ModelError, lambda: pkm_dhj.load(path), str(path), "joint 'leg1_P' has a <mimic> element", "not supported")
    one_line_error(capsys, ["solve", path, *POSE], path, "mimic")


def test_non_unit_axes_are_normalised(mechanisms, model_text):
    """A joint axis or a closure axis of any non-zero length means its direction (README, Failure behaviour)."""
    leg = '<axis xyz="0.166913146187 -0.0963673498824 0.981250903442"/>'
    longer = '<axis xyz="0.333826292374 -0.1927346997648 1.962501806884"/>'
    scaled = pkm_dhj.loads(edit(model_text("3rps"), leg, longer), source="scaled.urdf")
    for mech in (scaled, mechanisms["3rps"]):
        conf = pkm_dhj.solve_pose(mech, z=0.62, theta=0.1, psi=0.2)
        np.testing.assert_allclose(conf.theta, pkm_dhj.solve_pose(mechanisms["3rps"], z=0.62, theta=0.1, psi=0.2).theta)
    closure = 'frame2="platform_C1" axis="0 0 1"'
    scaled = pkm_dhj.loads(edit(model_text("3rrr"), closure, 'frame2="platform_C1" axis="0 0 7"'), source="c.urdf")
    a = pkm_dhj.solve_pose(scaled, x=0.01, y=0.02, yaw=0.1)
    b = pkm_dhj.solve_pose(mechanisms["3rrr"], x=0.01, y=0.02, yaw=0.1)
    np.testing.assert_allclose(a.theta, b.theta, atol=1e-12)


def test_zero_joint_axis_is_refused(model_text, write_urdf):
    leg = '<axis xyz="0.166913146187 -0.0963673498824 0.981250903442"/>'
    path = write_urdf("zero_axis", edit(model_text("3rps"), leg, '<axis xyz="0 0 0"/>'))
    raises(ModelError, lambda: pkm_dhj.load(path), str(path), "joint 'leg1_P'", "non-zero 3-vector")


# ---------------------------------------------------------------------------
# the README states the limits the code applies
# ---------------------------------------------------------------------------


def test_readme_failure_behaviour_states_the_limits():
    text = (ROOT / "README.md").read_text()
    match = re.search(r"^## Failure behaviour\n(.*?)(?=^## )", text, flags=re.S | re.M)
    assert match, "the README has no 'Failure behaviour' section"
    section = match.group(1)
    for figure in (
        f"{LENGTH_LIMIT:,.0f}",
        f"{ANGLE_LIMIT_TURNS} turns",
        f"{MAX_TREE_DEPTH} joints",
        "64 MiB",
        "1 MiB",
        f"{MAX_YAML_ALIASES} aliases",
        "128 KiB",
        f"{MAX_AXIS_VALUES:,}",
        "2,000 characters",
        "normalised",
    ):
        assert figure in section, figure
    for status in ("`0`", "`2`", "`130`", "`143`"):
        assert status in section, status


def test_limits_without_a_range_are_unlimited_with_a_warning(model_text, write_urdf):
    """A <limit> with effort and velocity only (urdfdom reads [0, 0], as CAD exports write it): unlimited, said so."""
    limit = '<limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>'
    path = write_urdf("no_range", edit(model_text("3rps"), limit, '<limit effort="1000" velocity="1"/>'))
    with pytest.warns(UserWarning, match=r"joints \['leg1_R'\] have a <limit> without a range .* treated as unlimited"):
        mech = pkm_dhj.load(path)
    lower, upper = mech.system("inverse").limits
    k = mech.dof_names.index("leg1_R")
    assert lower[k] == -np.inf and upper[k] == np.inf


def test_equal_nonzero_limits_lock_the_joint(model_text, write_urdf):
    """lower = upper = 0.05 m is a leg locked at 5 mm, not the exporters' 0 0 (no limits): silent, the bounds hold
    that value, and a pose that needs another leg length is past the joint's limits."""
    limit = '<limit lower="-0.4" upper="0.4" effort="1000" velocity="1"/>'
    path = write_urdf(
        "locked", edit(model_text("3rps"), limit, '<limit lower="0.05" upper="0.05" effort="1000" velocity="1"/>')
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mech = pkm_dhj.load(path)
    low, high = mech.system("inverse").limit_bounds()
    k = mech.dof_names.index("leg1_P")
    assert low[k] == pytest.approx(0.05, abs=2e-9) and high[k] == pytest.approx(0.05, abs=2e-9)
    with pytest.raises(pkm_dhj.JointLimitError, match=r"'leg1_P' .* outside its URDF limits \[0.05, 0.05\] m"):
        pkm_dhj.solve_pose(mech, z=0.6364, theta=math.radians(20), psi=math.radians(30))


def test_zero_limits_are_locked_where_a_design_study_set_them(model_text, write_urdf):
    """0 0 on joints a design study's arguments set (zero_range_locked: a zero stroke) locks them at 0, silently;
    outside it, the same 0 0 stays the exporters' convention (unlimited, warned of)."""
    from pkm_dhj.urdf_checks import zero_range_locked

    text = model_text("3rps").replace('lower="-0.4" upper="0.4"', 'lower="0" upper="0"')
    path = write_urdf("stroke0", text)
    legs = ["leg1_P", "leg2_P", "leg3_P"]
    with zero_range_locked(legs), warnings.catch_warnings():
        warnings.simplefilter("error")
        mech = pkm_dhj.load(path)
    low, high = mech.system("inverse").limit_bounds()
    for name in legs:
        k = mech.dof_names.index(name)
        assert -2e-9 < low[k] <= 0.0 <= high[k] < 2e-9
    assert pkm_dhj.solve_pose(mech, z=0.6364, theta=0, psi=0).dexterity().kappa == pytest.approx(1.0)
    with pytest.raises(pkm_dhj.JointLimitError):
        pkm_dhj.solve_pose(mech, z=0.6364, theta=math.radians(20), psi=math.radians(30))
    with pytest.warns(UserWarning, match=r"joints \['leg1_P', 'leg2_P', 'leg3_P'\] .* treated as unlimited"):
        lower, _ = pkm_dhj.load(path).system("inverse").limits
    assert np.isinf(lower[mech.dof_names.index("leg1_P")])


@pytest.mark.parametrize("lower, upper", [("-1e308", "1e308"), ("-1.7e308", "1.7e308"), ("0", "1.79769313486e308")])
def test_limits_too_far_apart_for_a_double_are_silent(capsys, mechanisms, model_text, write_urdf, lower, upper):
    """Limits whose range overflows a double (upper - lower = inf) or whose margin does (upper + 1e-9 of the range):
    no numpy overflow warning; the bounds hold the limits, as wide as an unlimited joint's where they overflow, and
    the pose is solved as with the model's own limits."""
    limit = '<limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>'
    huge = f'<limit lower="{lower}" upper="{upper}" effort="1000" velocity="1"/>'
    path = write_urdf("huge", edit(model_text("3rps"), limit, huge))
    pose = dict(z=0.6364, theta=math.radians(20), psi=math.radians(30))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mech = pkm_dhj.load(path)
        kappa = pkm_dhj.solve_pose(mech, **pose).dexterity().kappa
        low, high = mech.system("inverse").limit_bounds()
    k = mech.dof_names.index("leg1_R")
    assert low[k] <= float(lower) and high[k] >= float(upper) and not np.isnan([low[k], high[k]]).any()
    assert kappa == pytest.approx(pkm_dhj.solve_pose(mechanisms["3rps"], **pose).dexterity().kappa, rel=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert main(["kappa", str(path), "--pose", "z=636.4mm", "theta=20deg", "psi=30deg"]) == 0
    assert "overflow" not in capsys.readouterr().err


def test_names_one_letter_off_get_a_suggestion(capsys, model_text, write_urdf):
    text = model_text("3rps")
    path = write_urdf("typo", edit(text, '<pkm:actuated joint="leg3_P"/>', '<pkm:actuated joint="leg3_p"/>'))
    one_line_error(capsys, ["describe", path], path, "no one-DOF joint named 'leg3_p'; did you mean 'leg3_P'?")
    path = write_urdf("fixed", edit(text, '<pkm:actuated joint="leg3_P"/>', '<pkm:actuated joint="leg3_tip"/>'))
    one_line_error(capsys, ["describe", path], path, "no one-DOF joint named 'leg3_tip' ('leg3_tip' is a fixed joint)")
    path = write_urdf("kind", edit(text, 'name="leg3_S" type="spherical"', 'name="leg3_S" type="sperical"'))
    one_line_error(capsys, ["describe", path], path, "unknown closure type 'sperical'; did you mean 'spherical'?")


def test_a_utf16_file_is_named_as_such(capsys, model_text, tmp_path):
    path = tmp_path / "utf16.urdf"
    path.write_bytes(model_text("3rps").encode("utf-16"))
    one_line_error(capsys, ["describe", path], path, "the file is UTF-16", "save it as UTF-8")


@pytest.mark.parametrize(
    "grid, expected",
    [
        (["Z=536.4mm:736.4mm:5", "theta=0:40deg:3", "psi=0"], "unknown coordinate 'Z'; did you mean 'z'?"),
        (["=1:2:3", "theta=0:40deg:3", "psi=0"], "grid '=1:2:3': no coordinate name"),
        (["z=0.6", "z=0.7", "theta=0", "psi=0"], "got z z theta psi: given twice: z"),
        (["x=0", "theta=0", "psi=0"], "got x theta psi: missing z; not task coordinates: x"),
    ],
)
def test_grid_names_say_what_is_wrong(capsys, tmp_path, grid, expected):
    argv = ["sweep", RPS, *[a for g in grid for a in ("--grid", g)], "-o", tmp_path / "g.nc"]
    one_line_error(capsys, argv, "3rps.urdf", expected)


def test_pose_file_extra_columns_warn_and_a_header_alone_is_refused(tmp_path, mechanisms, capsys):
    extra, header = tmp_path / "extra.csv", tmp_path / "header.csv"
    extra.write_text("label,z,theta,psi\nA,0.6,0.1,0.2\n")
    header.write_text("z,theta,psi\n")
    with pytest.warns(UserWarning, match=r"columns \['label'\] are not task coordinates: ignored"):
        np.testing.assert_array_equal(read_poses(mechanisms["3rps"], str(extra)), [[0.6, 0.1, 0.2]])
    one_line_error(capsys, ["sweep", RPS, "--poses", header, "-o", tmp_path / "h.nc"], header, "no pose in the file")


def test_a_name_looked_for_among_no_names_says_there_are_none(capsys, model_text, write_urdf):
    """Every joint fixed (the platform's floating joint aside): no empty list after "the model has:"."""
    text = model_text("3rps").replace('type="revolute"', 'type="fixed"').replace('type="prismatic"', 'type="fixed"')
    path = write_urdf("all_fixed", text)
    line = one_line_error(capsys, ["describe", path], path, "no one-DOF joint named 'leg1_P'")
    assert line.endswith("the model has no one-DOF joints"), line
    from pkm_dhj.errors import NameNotFound

    assert str(NameNotFound("body", "b1", [], "m.xml")) == "m.xml: no body named 'b1'; the model has no bodies"
    assert str(NameNotFound("link", "b", ["a"])).endswith("the model has: a")


@pytest.mark.parametrize(
    "old, new, expected",
    [
        ('xmlns:pkm="urn:pkm-dhj:1"', 'xmlns:pkm="urn:pkm-dhj:2"', "<pkm:closure name='leg1_S'>"),
        ('xmlns:pkm="urn:pkm-dhj:1"', 'xmlns:pkm="urn:pkm_dhj:1"', "<pkm:closure name='leg1_S'>"),
        ('<joint name="leg1_R"', '<joint xmlns:p="urn:pkm-dhj" p:note="x" name="leg1_R"', "attribute 'p:note'"),
    ],
)
def test_a_namespace_mistaken_for_the_pkm_one_is_refused(capsys, model_text, write_urdf, old, new, expected):
    """A typo in the namespace URI would drop every pkm: element (then "missing <pkm:platform>"): refused, naming the
    URI found and the one expected."""
    found = re.search(r'"(urn:[^"]*)"', new).group(1)
    path = write_urdf("namespace", edit(model_text("3rps"), old, new))
    line = one_line_error(capsys, ["describe", path], path, expected, f"'{found}'", "'urn:pkm-dhj:1'")
    assert "missing <pkm:platform>" not in line


def test_other_namespaces_are_left_alone(model_text):
    """Elements of other tools' namespaces (here Gazebo's) are no mistyped pkm: elements."""
    text = edit(model_text("3rps"), '<robot name="3rps"', '<robot xmlns:gz="http://gazebosim.org/schema" name="3rps"')
    text = edit(text, "</robot>", '<gz:plugin name="x" gz:filename="libx.so"/></robot>')
    assert pkm_dhj.loads(text).dof_names == pkm_dhj.load(RPS).dof_names


@pytest.mark.parametrize(
    "header, hint",
    [
        ("Z,Theta,Psi", "names are case-sensitive: 'Z' is not 'z', 'Theta' is not 'theta', 'Psi' is not 'psi'"),
        ("z [mm],theta,psi", "'z [mm]': name the column alone and give the unit with each value (636.4mm)"),
        ("z,z,psi", "missing theta (the header is 'z,z,psi'); z is named twice"),
    ],
)
def test_a_pose_file_header_missing_a_coordinate_says_why(tmp_path, mechanisms, header, hint):
    path = tmp_path / "poses.csv"
    path.write_text(f"{header}\n0.6,0,0\n")
    with pytest.raises(CoordinateError) as info:
        read_poses(mechanisms["3rps"], str(path))
    assert hint in str(info.value)
