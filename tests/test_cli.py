"""The command line, run in-process (``pkm_dhj.cli.main``) and once as the installed ``pkm-dhj``."""

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import pkm_dhj
from pkm_dhj import paper
from pkm_dhj.cli import main

ROOT = Path(__file__).resolve().parent.parent
RPS = str(ROOT / "models" / "3rps.urdf")
TRICEPT = str(ROOT / "models" / "tricept.urdf")


def run_json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_solve_json_exact_form(capsys):
    out = run_json(capsys, ["solve", RPS, "--pose", "z=636.4mm", "theta=20deg", "psi=30deg", "--json"])
    r, R = paper.rps_pose(0.6364, np.radians(20), np.radians(30))
    np.testing.assert_allclose(out["position"], r[0], atol=1e-10)
    np.testing.assert_allclose(out["rotation"], R[0], atol=1e-10)
    assert out["coordinates"] == pytest.approx({"z": 0.6364, "theta": np.radians(20), "psi": np.radians(30)})
    assert set(out["actuators"]) == {"leg1_P", "leg2_P", "leg3_P"}
    assert set(out["joints"]) >= set(out["actuators"]) | {"leg1_R"}
    assert out["residual"] < 1e-10


def test_solve_forward_round_trip(capsys):
    pose = run_json(capsys, ["solve", RPS, "--pose", "z=600mm", "theta=10deg", "psi=200deg", "--json"])
    args = [f"{k}={v}" for k, v in pose["actuators"].items()]
    back = run_json(capsys, ["solve", RPS, "--actuators", *args, "--json"])
    np.testing.assert_allclose(back["position"], pose["position"], atol=1e-9)
    np.testing.assert_allclose(back["rotation"], pose["rotation"], atol=1e-9)


def test_kappa_json_3rps(capsys):
    out = run_json(capsys, ["kappa", RPS, "--pose", "z=636.4mm", "theta=20deg", "psi=30deg", "--json"])
    J_pa, kappa = paper.rps_dhj(0.6364, np.radians(20), np.radians(30))
    assert out["kappa"] == pytest.approx(float(kappa[0]), rel=1e-9)
    np.testing.assert_allclose(out["J_pa"], J_pa[0], rtol=1e-9, atol=1e-12)
    assert out["rows"] == ["$1,20", "$2,20", "$3,20"] and out["method"] == "eq12" and out["dimensionless"] is True
    assert len(out["singular_values"]) == 3 and "position" in out and "actuators" in out


def test_kappa_json_tricept(capsys):
    out = run_json(capsys, ["kappa", TRICEPT, "--pose", "x=200mm", "y=-100mm", "z=1100mm", "--json"])
    _, kappa = paper.tricept_dhj(0.2, -0.1, 1.1)
    assert out["kappa"] == pytest.approx(float(kappa[0]), rel=1e-9)
    assert out["method"] == "eq14" and out["rows"] == [] and out["dimensionless"] is True


def test_kappa_options(capsys):
    out = run_json(
        capsys,
        [
            "kappa",
            TRICEPT,
            "--pose",
            "x=200mm",
            "y=-100mm",
            "z=1100mm",
            "--method",
            "eq12",
            "--rows",
            "$0,10 $0,20 $0,30",
            "--json",
        ],
    )
    _, kappa = paper.tricept_dhj(0.2, -0.1, 1.1)
    assert out["kappa"] == pytest.approx(float(kappa[0]), rel=1e-9)
    out = run_json(capsys, ["kappa", RPS, "--pose", "z=636.4mm", "theta=0", "psi=0", "--systematic", "--json"])
    assert out["rows"] == ["$1,20", "$2,20", "$3,20"] and out["rows_chosen_by"] == "systematic rule"
    out = run_json(capsys, ["kappa", RPS, "--pose", "z=636.4mm", "theta=5deg", "psi=0", "--p", "1", "--json"])
    assert out["p"] == 1.0


def test_human_table(capsys):
    assert main(["kappa", RPS, "--pose", "z=636.4mm", "theta=20deg", "psi=30deg"]) == 0
    text = capsys.readouterr().out
    assert "kappa(J_pa)" in text and "phi (parasitic)" in text and "J_pa =" in text


def test_errors_are_one_line_with_exit_code_2(capsys):
    assert main(["solve", RPS, "--pose", "z=636.4mm", "theta=20deg", "yaw=1deg"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("pkm-dhj: error:") and "z theta psi" in err and "yaw" in err
    assert main(["solve", str(ROOT / "models" / "missing.urdf"), "--pose", "z=1"]) == 2
    assert "missing.urdf" in capsys.readouterr().err
    assert main(["solve", RPS, "--pose", "z=20deg", "theta=0", "psi=0"]) == 2
    assert "is a length" in capsys.readouterr().err
    assert main(["solve", RPS, "--actuators", "leg1_P=1deg", "leg2_P=0", "leg3_P=0"]) == 2
    assert "leg1_P" in capsys.readouterr().err
    # a name that is no actuator, with a length: refused as no actuator (it was "is an angle")
    assert main(["solve", RPS, "--actuators", "leg1_P=1mm", "leg2_P=0", "leg3_P=0", "leg4_P=1mm"]) == 2
    err = capsys.readouterr().err
    assert "leg4_P: not an actuator; the actuators are leg1_P leg2_P leg3_P" in err and "angle" not in err, err
    assert main(["kappa", RPS, "--pose", "z=0.6", "theta=0", "psi=0", "--p", "abc"]) == 2
    assert main(["kappa", RPS, "--pose", "z=0.6", "theta=0", "psi=0", "--p=-250mm"]) == 2
    assert "positive" in capsys.readouterr().err
    assert (
        main(["kappa", TRICEPT, "--pose", "x=0", "y=0", "z=1.1", "--rows", "$1,20 $2,20 $3,20", "--method", "eq14"])
        == 2
    )
    assert main(["kappa", RPS, "--pose", "z=0.6", "theta=0", "psi=0", "--systematic", "--motion", "1T2R"]) == 2
    assert (
        main(
            ["sweep", RPS, "--grid", "z=0.6:700mm:3", "--grid", "theta=0:0:1", "--grid", "psi=0:0:1", "-o", "unused.nc"]
        )
        == 2
    )
    assert "has no unit" in capsys.readouterr().err
    assert (
        main(
            [
                "sweep",
                RPS,
                "--grid",
                "z=0.6:0.7:2",
                "--grid",
                "theta=0:40mm:3",
                "--grid",
                "psi=0:0:1",
                "-o",
                "unused.nc",
            ]
        )
        == 2
    )
    assert "angle" in capsys.readouterr().err


def test_rows_imply_eq12(capsys):
    """Choosing rows on a model whose default is eq. 14 switches to eq. 12 (not silently ignored)."""
    out = run_json(
        capsys, ["kappa", TRICEPT, "--pose", "x=200mm", "y=-100mm", "z=1100mm", "--rows", "$0,10 $0,20 $0,30", "--json"]
    )
    assert out["method"] == "eq12" and out["rows"] == ["$0,10", "$0,20", "$0,30"]


def test_sweep_and_plot(tmp_path, capsys):
    out = tmp_path / "sweep.nc"
    assert (
        main(
            [
                "sweep",
                RPS,
                "--grid",
                "z=536.4mm:736.4mm:3",
                "--grid",
                "theta=0:40deg:5",
                "--grid",
                "psi=0:360deg:9",
                "-o",
                str(out),
                "--no-progress",
                "--json",
            ]
        )
        == 0
    )
    summary = json.loads(capsys.readouterr().out)
    assert summary["cells"] == 135 and summary["status"] == {"ok": 135}
    with xr.open_dataset(out) as ds:
        assert ds["kappa"].dims == ("z", "theta", "psi")
        assert ds["theta"].values[-1] == pytest.approx(np.radians(40))
        Z, T, P = np.meshgrid(ds["z"].values, ds["theta"].values, ds["psi"].values, indexing="ij")
        np.testing.assert_allclose(
            ds["kappa"].values.ravel(), paper.rps_dhj(Z.ravel(), T.ravel(), P.ravel())[1], rtol=1e-9
        )
    png = tmp_path / "map.png"
    assert main(["plot", str(out), "-o", str(png)]) == 0
    assert png.stat().st_size > 10_000


def test_installed_entry_point():
    assert shutil.which("pkm-dhj") is not None, "the pkm-dhj entry point is not installed (pip install -e .)"
    done = subprocess.run(
        ["pkm-dhj", "kappa", RPS, "--pose", "z=636.4mm", "theta=20deg", "psi=30deg", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert json.loads(done.stdout)["kappa"] == pytest.approx(
        pkm_dhj.solve_pose(pkm_dhj.load(RPS), z=0.6364, theta=np.radians(20), psi=np.radians(30)).dexterity().kappa
    )


def test_sweep_of_a_pose_list(tmp_path, capsys):
    poses = tmp_path / "poses.csv"
    poses.write_text("psi,theta,z\n0.5,0.2,0.62\n2.0,0.6,0.7\n")
    out = tmp_path / "list.nc"
    assert main(["sweep", RPS, "--poses", str(poses), "-o", str(out), "--no-progress"]) == 0
    with xr.open_dataset(out) as ds:
        assert ds["kappa"].dims == ("sample",)
        _, kappa = paper.rps_dhj(np.array([0.62, 0.7]), np.array([0.2, 0.6]), np.array([0.5, 2.0]))
        np.testing.assert_allclose(ds["kappa"].values, kappa, rtol=1e-9)
        np.testing.assert_allclose(ds["theta"].values, [0.2, 0.6])
    poses.write_text("x,y\n1,2\n")
    assert main(["sweep", RPS, "--poses", str(poses), "-o", str(out)]) == 2
    assert "z theta psi" in capsys.readouterr().err


def test_view_port_must_be_a_port_number():
    with pytest.raises(SystemExit) as info:
        main(["view", RPS, "--port", "70000", "--html", "unused.html"])
    assert info.value.code == 2


def test_sweep_records_its_command(tmp_path):
    out = tmp_path / "s.nc"
    argv = ["sweep", RPS, "--grid", "z=0.6:0.6:1", "--grid", "theta=0:0:1", "--grid", "psi=0:0:1", "-o", str(out)]
    assert main(argv) == 0
    with xr.open_dataset(out) as ds:
        assert ds.attrs["command"] == "pkm-dhj " + " ".join(argv)
        assert ds.attrs["model_sha256"] == pkm_dhj.load(RPS).digest


def test_more_user_mistakes_give_one_line(tmp_path, capsys):
    sweep_file = tmp_path / "s.nc"
    assert (
        main(
            [
                "sweep",
                RPS,
                "--grid",
                "z=0.6:0.6:1",
                "--grid",
                "theta=0:0:1",
                "--grid",
                "psi=0:0:1",
                "-o",
                str(sweep_file),
            ]
        )
        == 0
    )
    capsys.readouterr()
    cases = [
        (["plot", str(sweep_file), "-o", str(tmp_path / "p.xyz")], "unknown format 'xyz'"),
        (
            [
                "sweep",
                RPS,
                "--grid",
                "z=0.6:0.6:1",
                "--grid",
                "theta=0:0:1",
                "--grid",
                "psi=0:0:1",
                "-o",
                str(tmp_path / "missing" / "x.nc"),
            ],
            "does not exist",
        ),
        (
            [
                "sweep",
                RPS,
                "--grid",
                "z=0.6:0.7:2.5",
                "--grid",
                "theta=0:0:1",
                "--grid",
                "psi=0:0:1",
                "-o",
                str(tmp_path / "x.nc"),
            ],
            "COUNT must be a whole number",
        ),
        (["plot", RPS, "-o", str(tmp_path / "p.png")], "cannot read it as a sweep"),
        (["plot", str(tmp_path / "none.nc"), "-o", str(tmp_path / "p.png")], "no such sweep file"),
        (["solve", RPS, "--pose", "z=2m", "theta=0", "psi=0"], "--no-limits"),
        (["kappa", RPS, "--pose", "z=0.6", "theta=0", "psi=0", "--motion", "2T2R"], "motion type 2T2R"),
        (["kappa", RPS, "--pose", "z=0.6", "theta=0", "psi=0", "--method", "eq14"], "x y z"),
    ]
    for argv, expected in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err.startswith("pkm-dhj: error:") and expected in err and err.count("\n") == 1, (argv, err)


def test_unitless_angle_beyond_a_turn_warns(capsys):
    assert main(["kappa", RPS, "--pose", "z=0.5364", "theta=33", "psi=335deg", "--no-limits", "--json"]) == 0
    captured = capsys.readouterr()
    assert "did you mean 33deg" in captured.err
    # read as 33 rad, the same orientation as 33 rad less five whole turns, to which it is reduced
    assert json.loads(captured.out)["pose"]["theta"] == pytest.approx(33.0 - 5 * 2 * np.pi)  # 90.76 deg


def _strict_json(text: str):
    """JSON as strict parsers read it: NaN and Infinity are no JSON."""

    def refuse(constant):
        raise ValueError(f"not JSON: {constant}")

    return json.loads(text, parse_constant=refuse)


def test_json_of_a_sweep_where_no_cell_is_ok_is_strict(capsys, tmp_path):
    grid = ["--grid", "z=100mm:200mm:3", "--grid", "theta=0:40deg:3", "--grid", "psi=0:360deg:3"]
    assert main(["sweep", RPS, *grid, "-o", str(tmp_path / "none.nc"), "--json", "--no-progress"]) == 0
    out = _strict_json(capsys.readouterr().out)
    assert out["mean_kappa"] is None and out["worst_kappa"] is None and out["gci"] is None
    assert "ok" not in out["status"]


def test_view_takes_a_zarr_sweep_and_checks_its_page_path_first(capsys, tmp_path):
    grid = ["--grid", "z=536.4mm:736.4mm:2", "--grid", "theta=0:40deg:3", "--grid", "psi=0:360deg:4"]
    store = tmp_path / "sweep.zarr"
    assert main(["sweep", RPS, *grid, "-o", str(store), "--no-progress"]) == 0
    page = tmp_path / "page.html"
    assert main(["view", RPS, "--sweep", str(store), "--html", str(page)]) == 0
    ds = pkm_dhj.workspace.open_sweep(str(store))
    assert ds["kappa"].shape == (2, 3, 4) and page.stat().st_size > 0
    capsys.readouterr()
    assert main(["view", RPS, "--sweep", str(store), "--html", str(tmp_path / "no" / "page.html")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"pkm-dhj: error: {tmp_path / 'no' / 'page.html'}: the folder") and "does not exist" in err
    assert main(["sweep", RPS, *grid, "-o", str(tmp_path / "x.txt")]) == 2
    assert "unknown format 'txt'; use one of nc, zarr" in capsys.readouterr().err


def test_view_of_a_pose_past_the_limits_with_no_limits(capsys, tmp_path):
    pose = ["--pose", "z=2m", "theta=0", "psi=0"]
    assert main(["view", RPS, *pose, "--html", str(tmp_path / "a.html")]) == 2
    assert "use --no-limits to ignore them" in capsys.readouterr().err
    assert main(["view", RPS, *pose, "--no-limits", "--html", str(tmp_path / "a.html")]) == 0
    assert (tmp_path / "a.html").stat().st_size > 0


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["kappa", RPS, "--pose", "z=0.6", "theta=0", "psi=0", "--metod", "eq14"], "--metod: did you mean --method?"),
        (["sweep", RPS, "--gird", "z=0.6", "-o", "x.nc"], "unknown options: --gird: did you mean --grid?"),
        (["design", RPS, "--workers", "two"], "argument --workers: must be a positive integer, got 'two'"),
        (
            ["sweep", RPS, "--grid", "z=0.6", "--no-limits", "-o", "x.nc"],
            "unrecognized arguments: --no-limits; --no-limits is an option of pkm-dhj solve, pkm-dhj kappa, "
            "pkm-dhj view, not of pkm-dhj sweep (see",
        ),
    ],
)
def test_option_errors_are_one_line_with_the_nearest_option(capsys, argv, expected):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("pkm-dhj: error: ") and expected in lines[0], lines
    assert lines[0].endswith(f"(see pkm-dhj {argv[0]} --help)")


def test_a_misspelt_command_gets_the_nearest_command(capsys):
    with pytest.raises(SystemExit) as info:
        main(["kapa", RPS, "--pose", "z=0.6"])
    assert info.value.code == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and "invalid choice: 'kapa'" in lines[0] and "did you mean 'kappa'?" in lines[0]
    assert "--pose" not in lines[0]  # (the command's options are not the top parser's to judge)


def test_joint_names_with_spaces_in_actuated_and_reference_q(capsys, tmp_path):
    """Commas alone separate the joints of --actuated and --reference-q: a joint's name may hold spaces."""
    text = (ROOT / "models" / "3rrr.urdf").read_text()
    path = tmp_path / "spaced.urdf"
    path.write_text(text.replace("leg1_R1", "leg 1 R1").replace("leg2_R1", "leg 2 R1").replace("leg3_R1", "leg 3 R1"))
    argv = ["describe", str(path), "--actuated", "leg 3 R1, leg 1 R1,leg 2 R1", "--json"]
    report = run_json(capsys, [*argv, "--reference-q", "leg 1 R1=5deg, leg 2 R1=-3deg"])
    assert [a["joint"] for a in report["actuators"]] == ["leg 3 R1", "leg 1 R1", "leg 2 R1"]
    assert report["assembly"]["start"] == pytest.approx({"leg 1 R1": np.radians(5), "leg 2 R1": np.radians(-3)})
    assert main([*argv, "--reference-q", "leg 1 R1=5deg,leg 1 R1"]) == 2
    assert capsys.readouterr().err.strip() == (
        "pkm-dhj: error: --reference-q 'leg 1 R1' must look like JOINT=VALUE, e.g. leg1_R=10deg"
    )
    assert main([*argv, "--reference-q", "leg 1 R1=5deg,leg 1 R1=6deg"]) == 2
    assert "--reference-q leg 1 R1 is given twice (leg 1 R1=5deg and leg 1 R1=6deg)" in capsys.readouterr().err


def test_version(capsys):
    from importlib.metadata import version

    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"pkm-dhj {version('pkm_dhj')}"


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["kappa", RPS, "--pose", "z=0.6", "theta=0", "psi=0", "--p", "-1mm"], "must be a positive length, got"),
        (["kappa", RPS, "--pose", "z=0.6", "theta=0", "psi=0", "--p", "-1.5e-3m"], "must be a positive length"),
        (["kappa", RPS, "--pose", "z=0.6", "theta=0", "psi=0", "--p", "-20deg"], "p=-20deg: p is a length"),
        (["plot", "unused.nc", "-o", "unused.png", "--radius", "-5mm"], "--radius: the radius the x-y maps are"),
        (["plot", "unused.nc", "-o", "unused.png", "--rad", "-5mm"], "must be a positive length, got -5mm"),
    ],
)
def test_a_negative_value_after_its_option_reaches_its_check(capsys, argv, expected):
    """``--p -1mm`` is the value -1mm of --p (argparse would take -1mm for an option, and --p as given no value)."""
    assert main(argv) == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("pkm-dhj: error: ") and expected in lines[0], lines


def test_a_pose_file_row_with_more_fields_than_the_header_is_refused(capsys, tmp_path):
    poses = tmp_path / "poses.csv"
    poses.write_text("z,theta,psi\n0.6364,0.1,0.2\n\n0.6364,0.1,0.2,9\n")
    assert main(["sweep", RPS, "--poses", str(poses), "-o", str(tmp_path / "p.nc")]) == 2
    assert capsys.readouterr().err.strip() == (
        f"pkm-dhj: error: {poses}, line 4: 4 fields, more than the 3 columns the header names (z,theta,psi); "
        "got 0.6364,0.1,0.2,9"
    )
    poses.write_text("z,theta,psi\n0.6364,0.1,0.2,\n")  # (an empty field after the last column: no value lost)
    assert main(["sweep", RPS, "--poses", str(poses), "-o", str(tmp_path / "p.nc"), "--no-progress"]) == 0


def test_an_empty_output_name_is_refused_as_such(tmp_path, capsys):
    """``-o ""`` names the current folder to the file checks: the line says the name is empty."""
    grid = ["--grid", "z=0.6", "--grid", "theta=0", "--grid", "psi=0"]
    nc = tmp_path / "s.nc"
    assert main(["sweep", RPS, *grid, "-o", str(nc)]) == 0
    capsys.readouterr()
    cases = [
        (["sweep", RPS, *grid, "-o", ""], "-o"),
        (["plot", str(nc), "-o", ""], "-o"),
        (["view", RPS, "--sweep", str(nc), "--html", ""], "--html"),
        (
            [
                "optimize",
                str(ROOT / "models" / "3rps.urdf.xacro"),
                "--param",
                "a=200mm:300mm",
                *grid,
                "--write-best",
                "",
            ],
            "--write-best",
        ),
    ]
    for argv, option in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err == f"pkm-dhj: error: {option}: the output name is empty; give the name of the file to write\n"


INTERRUPTING_DRIVER = """
import os, signal, sys, time
import pkm_dhj.files, pkm_dhj.results
from pkm_dhj.cli import main

where, sig = sys.argv[1], getattr(signal, sys.argv[2])


def signalled(*args, **kwargs):  # the signal, sent at the step patched, lands while it sleeps
    os.kill(os.getpid(), sig)
    time.sleep(60)


if where == "after save":  # (the sweep's summary, after save() has renamed its file into place)
    pkm_dhj.results.figures_of_merit = signalled
elif where == "after rename":  # (inside the atomic write, the rename done, the folder not yet fsynced)
    pkm_dhj.files._fsync_folder = signalled
else:  # before the write
    pkm_dhj.results.save = signalled
sys.exit(main(sys.argv[3:]))
"""


@pytest.mark.parametrize(
    "command, where, sig",
    [
        ("sweep", "after save", "SIGINT"),
        ("sweep", "after save", "SIGTERM"),
        ("sweep", "after rename", "SIGTERM"),
        ("sweep", "before write", "SIGINT"),
        ("plot", "after rename", "SIGINT"),
        ("optimize", "after rename", "SIGTERM"),
    ],
)
def test_an_interrupt_after_the_output_is_written_says_so(tmp_path, command, where, sig):
    """A real Ctrl-C or SIGTERM, sent by the process to itself at a patched step (so that it lands there every
    time): once the new output is in place the line names it as written, before that the old file is kept."""
    import sys

    driver = tmp_path / "driver.py"
    driver.write_text(INTERRUPTING_DRIVER)
    grid = ["--grid", "z=0.6", "--grid", "theta=0:10deg:2", "--grid", "psi=0"]
    sweep_file = tmp_path / "s.nc"
    assert main(["sweep", RPS, *grid, "-o", str(sweep_file), "--no-progress"]) == 0
    out = {"sweep": tmp_path / "out.nc", "plot": tmp_path / "out.png", "optimize": tmp_path / "best.urdf"}[command]
    out.write_text("old")
    argv = {
        "sweep": ["sweep", RPS, *grid, "--no-progress", "-o", str(out)],
        "plot": ["plot", str(sweep_file), "-o", str(out)],
        "optimize": [
            "optimize",
            str(ROOT / "models" / "3rps.urdf.xacro"),
            "--param",
            "a=200mm:300mm",
            *grid,
            "--popsize",
            "3",
            "--maxiter",
            "1",
            "--no-progress",
            "--write-best",
            str(out),
        ],
    }[command]
    run = subprocess.run(
        [sys.executable, str(driver), where, sig, *argv], capture_output=True, text=True, timeout=300, cwd=tmp_path
    )
    what, status = {"SIGINT": ("interrupted", 130), "SIGTERM": ("terminated", 143)}[sig]
    assert run.returncode == status, run.stderr
    last = run.stderr.strip().splitlines()[-1]
    if where == "before write":
        assert last == f"pkm-dhj: {what}; no output was written or changed" and out.read_text() == "old"
    else:
        assert last == f"pkm-dhj: {what} after writing {out}, which is complete", run.stderr
        assert out.read_bytes() != b"old" and out.stat().st_size > 100
    assert not [p for p in tmp_path.iterdir() if ".part" in p.name]
