"""Design studies: Dask equals serial (also with a worker killed), merits against single sweeps, optimize, refusals."""

from __future__ import annotations

import json
import math
import os
import signal
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import pkm_dhj
from pkm_dhj.analysis import STATUS
from pkm_dhj.cli import main
from pkm_dhj.engine import local_cluster
from pkm_dhj.study import MemorySink, design_study, layout, make_study, run, to_dataset
from pkm_dhj.workspace import sweep

XACRO = str(Path(__file__).resolve().parent.parent / "models" / "3rps.urdf.xacro")
GRID = ["z=536.4mm:736.4mm:3", "theta=0:40deg:4", "psi=0:360deg:9"]
PARAMS = ["a=200mm:300mm:3", "b=100mm:150mm:2"]
GRID_ARGS = [arg for g in GRID for arg in ("--grid", g)]


@pytest.fixture(scope="module")
def study():
    """Six designs of the 3-RPS, three blocks of 36 poses each: 18 tasks."""
    return make_study(XACRO, PARAMS, GRID, block_poses=36)


@pytest.fixture(scope="module")
def serial(study):
    return design_study(study)


@pytest.fixture(scope="module")
def cluster():
    """A real LocalCluster of two worker processes (one thread each)."""
    engine = local_cluster(2)
    yield engine
    engine.close()


def test_local_cluster_equals_serial(study, serial, cluster, tmp_path):
    """Two worker processes, results streamed to a Zarr store: the same values as the serial study."""
    from pkm_dhj.stores import ZarrStore

    assert cluster.workers == 2 and study.n_designs * study.n_blocks == 18
    store = ZarrStore(tmp_path / "study.zarr", study, "study")
    count = run(study, study.designs(), cluster, store, progress=False)
    assert (count.computed, count.skipped) == (18, 0) and store.finish()
    stored = xr.open_zarr(tmp_path / "study.zarr").load()
    for name in serial.data_vars:
        np.testing.assert_array_equal(stored[name].values, serial[name].values, err_msg=name)
    assert stored["kappa"].dims == ("a", "b", "z", "theta", "psi")


def test_killed_worker_still_completes(cluster):
    """A worker process killed by its PID while it holds a task: its tasks are rerun, the study is whole."""
    study = make_study(XACRO, PARAMS, ["z=536.4mm:736.4mm:3", "theta=0:40deg:21", "psi=0:360deg:37"], block_poses=1200)
    killed: list[int] = []

    def kill_a_busy_worker(done: int) -> None:
        """After a completed task, kill a worker that has a task (once)."""
        busy = [address for address, keys in cluster.client.processing().items() if keys]
        if busy and not killed:
            pid = cluster.worker_pids()[busy[0]]
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    sink = MemorySink(study, study.n_designs, layout(study)[0])
    count = run(study, study.designs(), cluster, sink, progress=False, on_done=kill_a_busy_worker)
    assert killed and count.computed == study.n_designs * study.n_blocks == 18
    xr.testing.assert_identical(to_dataset(study, sink), design_study(study))
    assert killed[0] not in cluster.worker_pids().values()


def test_open_engine_starts_no_more_workers_than_tasks():
    """--workers 3 for 2 tasks: a real local cluster of 2 worker processes, started when the tasks come, with a
    warning; none at all for no tasks."""
    from pkm_dhj.engine import open_engine

    with open_engine(3) as engine:
        assert list(engine.imap_unordered(abs, [])) == [] and engine.worker_pids() == {}
        with pytest.warns(UserWarning, match="3 workers asked for 2 tasks: starting 2 worker processes"):
            assert sorted(engine.imap_unordered(abs, [-1, -2])) == [1, 2]
        assert engine.workers == 2 and len(set(engine.worker_pids().values())) == 2
        assert sorted(engine.imap_unordered(abs, [-3, -4, -5])) == [3, 4, 5]  # (the same cluster)


def _oracle_merits(ds) -> dict[str, float]:
    """The merits of one single sweep, from its cells (the definitions of pkm_dhj.study, restated)."""
    kappa, status = ds["kappa"].values.ravel(), ds["status"].values.ravel()
    ok = status == 0
    solved = ~np.isin(status, [1, 6])  # neither unreachable nor joint-limit
    return {
        "gci": float(np.where(ok, 1.0 / np.where(ok, kappa, 1.0), 0.0).mean()),
        "gci_ok": float((1.0 / kappa[ok]).mean()),
        "mean_kappa": float(kappa[ok].mean()),
        "best_kappa": float(kappa[ok].min()),
        "worst_kappa": float(kappa[ok].max()),
        "ok_share": float(ok.mean()),
        "solved_share": float(solved.mean()),
    }


@pytest.mark.parametrize("design", [{"a": 0.2, "b": 0.1}, {"a": 0.3, "b": 0.15}])
def test_merits_and_maps_equal_single_sweeps(serial, design):
    """Each design against a plain sweep of the model expanded with its arguments (the block warm start differs)."""
    single = sweep(pkm_dhj.load(XACRO, args=design), GRID, progress=False)
    cut = serial.sel(design)
    np.testing.assert_array_equal(cut["status"].values, single["status"].values)
    np.testing.assert_allclose(cut["kappa"].values, single["kappa"].values, rtol=1e-8)
    for name, value in _oracle_merits(single).items():
        assert float(cut[name]) == pytest.approx(value, rel=1e-8), name


@pytest.fixture(scope="module")
def design_store(tmp_path_factory):
    """Where ``pkm-dhj design`` writes a study (serially), and its command line."""
    path = tmp_path_factory.mktemp("design") / "study.zarr"
    argv = ["design", XACRO, *[a for p in PARAMS for a in ("--param", p)], *GRID_ARGS, "-o", str(path)]
    return path, argv


def _run(argv, capsys) -> tuple[int, str, str]:
    status = main(argv)
    out, err = capsys.readouterr()
    return status, out, err


def test_design_command_writes_a_store_and_resumes(design_store, serial, capsys):
    path, argv = design_store
    status, out, err = _run([*argv, "--block", "36", "--json"], capsys)
    assert status == 0, err
    summary = json.loads(out)
    assert (summary["tasks"], summary["computed"], summary["skipped"]) == (18, 18, 0)
    best = int(np.nanargmax(serial["gci"].values))
    a, b = np.unravel_index(best, serial["gci"].shape)
    assert summary["best"]["design"] == pytest.approx({"a": serial["a"].values[a], "b": serial["b"].values[b]})
    stored = xr.open_zarr(path)
    np.testing.assert_array_equal(stored["gci"].values, serial["gci"].values)
    status, out, err = _run([*argv, "--block", "36", "--json"], capsys)
    assert status == 0 and (json.loads(out)["computed"], json.loads(out)["skipped"]) == (0, 18)


def test_plot_of_a_study_marks_the_best_design(design_store, serial, tmp_path, capsys):
    from pkm_dhj.plots import plot_study
    from pkm_dhj.stores import open_store

    path, argv = design_store
    if not path.exists():
        assert _run([*argv, "--block", "36"], capsys)[0] == 0
    assert _run(["plot", str(path), "-o", str(tmp_path / "study.png")], capsys)[0] == 0
    assert (tmp_path / "study.png").stat().st_size > 0
    fig = plot_study(open_store(path))
    stars = [line for ax in fig.axes for line in ax.get_lines() if line.get_marker() == "*"]
    a, b = np.unravel_index(int(np.nanargmax(serial["gci"].values)), serial["gci"].shape)
    assert len(stars) == 3
    for star in stars:
        assert star.get_xdata()[0] == pytest.approx(1e3 * serial["a"].values[a])
        assert star.get_ydata()[0] == pytest.approx(1e3 * serial["b"].values[b])


def test_optimize_lands_within_the_grid_spacing(tmp_path, capsys):
    """One argument, the worst kappa: the optimum of a fine design grid (spacing 10 mm) is found by DE."""
    grid = ["--grid", "z=536.4mm:736.4mm:3", "--grid", "theta=0:40deg:5", "--grid", "psi=0:360deg:7"]
    oracle_path = tmp_path / "oracle.zarr"
    argv = ["design", XACRO, "--param", "a=100mm:350mm:26", *grid, "-o", str(oracle_path), "--merits-only"]
    assert _run(argv, capsys)[0] == 0
    oracle = xr.open_zarr(oracle_path)
    assert "kappa" not in oracle.data_vars
    worst = oracle["worst_kappa"].values
    best_a = float(oracle["a"].values[int(np.argmin(worst))])
    assert 0.12 < best_a < 0.33  # the grid brackets the optimum
    urdf = tmp_path / "best.urdf"
    argv = ["optimize", XACRO, "--param", "a=100mm:350mm", *grid, "--objective", "worst", "--write-best", str(urdf)]
    status, out, err = _run([*argv, "--popsize", "6", "--maxiter", "20", "--seed", "1", "--json"], capsys)
    assert status == 0, err
    found = json.loads(out)
    assert abs(found["design"]["a"] - best_a) <= 0.010 + 1e-12
    assert found["value"] <= float(np.sort(worst)[1])  # no worse than the second best design of the grid
    assert found["history"] and found["history"][-1]["design"] == found["design"]
    assert pkm_dhj.make_spec(pkm_dhj.load(urdf)).p == pytest.approx(found["design"]["a"], rel=1e-12)
    assert math.isclose(found["merits"]["worst_kappa"], found["value"])


@pytest.mark.parametrize(
    "params, model, message",
    [
        (["c=1:2:3"], XACRO, "--param c: the file declares no argument c (it has: a, b, z0, stroke, tilt)"),
        (["a=200mm:300mm"], XACRO, "--param 'a=200mm:300mm': expected START:STOP:COUNT"),
        (["a=200mm:1rad:3"], XACRO, "mixed units"),
        (["a=200mm:300mm:0"], XACRO, "COUNT must be from 1"),
        (["a"], XACRO, "--param 'a' must look like NAME=VALUES"),
        (["a=0.2,0.3", "a=0.25"], XACRO, "--param a is given twice"),
        (["a=0.2,0.3"], XACRO.replace(".urdf.xacro", ".urdf"), "--param needs a parametric model (.xacro)"),
    ],
)
def test_bad_param_is_refused(tmp_path, capsys, params, model, message):
    argv = ["design", model, *[a for p in params for a in ("--param", p)], *GRID_ARGS, "-o", str(tmp_path / "s.zarr")]
    status, _, err = _run(argv, capsys)
    lines = err.strip().splitlines()
    assert status == 2 and len(lines) == 1 and lines[0].startswith("pkm-dhj: error: "), err
    assert message in lines[0]
    assert not (tmp_path / "s.zarr").exists()


def test_param_also_given_as_arg_is_refused(tmp_path, capsys):
    argv = ["design", XACRO, "--param", "a=0.2,0.3", "--arg", "a=0.25", *GRID_ARGS, "-o", str(tmp_path / "s.zarr")]
    status, _, err = _run(argv, capsys)
    assert status == 2 and "a is given both as --param and as --arg" in err


def test_another_study_in_the_store_is_refused(tmp_path, capsys):
    path = tmp_path / "s.zarr"
    base = ["design", XACRO, "--param", "a=0.2,0.3", "-o", str(path), "--merits-only"]
    assert _run([*base, *GRID_ARGS], capsys)[0] == 0
    other_grid = ["--grid", "z=536.4mm:736.4mm:2", *GRID_ARGS[2:]]
    two = tmp_path / "two.zarr"
    pair = ["--param", "b=0.12,0.13", "--param", "a=0.2,0.3"]
    assert _run(["design", XACRO, *pair, "-o", str(two), "--merits-only", *GRID_ARGS], capsys)[0] == 0
    for argv, what in [
        ([*base, *other_grid], "the grid differs"),
        # the same names in another order lay the maps out otherwise: refused, with both orders
        (
            [
                "design",
                XACRO,
                "--param",
                "a=0.2,0.3",
                "--param",
                "b=0.12,0.13",
                "-o",
                str(two),
                "--merits-only",
                *GRID_ARGS,
            ],
            "the design arguments are in another order (recorded b a, given a b)",
        ),
        ([*base, *GRID_ARGS[2:4], *GRID_ARGS[:2], *GRID_ARGS[4:]], "the grid's axes are in another order"),
        ([*base, *GRID_ARGS, "--arg", "b=0.13"], "the model differs; the --arg values differ"),
        ([*base[:-1], *GRID_ARGS], "what is kept differs (--merits-only)"),
    ]:
        status, _, err = _run(argv, capsys)
        assert status == 2, err
        where = two if str(two) in argv else path
        assert f"{where}: holds another study ({what}" in err and "remove it or write to another store" in err


def test_a_design_that_does_not_load_inside_the_grid_is_warned_of_and_unreachable(tmp_path, capsys):
    """a = 0 among the designs (the platform joints meet at O'): the study goes on with one warning naming the
    design in the units it was given (mm), every cell of that design is unreachable with NaN merits, the others'
    merits are those of their own sweeps, and the store is finished (it plots)."""
    path = tmp_path / "bad.zarr"
    argv = ["design", XACRO, "--param", "a=250mm,0,200mm", "-o", str(path), *GRID_ARGS, "--json"]
    status, out, err = _run(argv, capsys)
    assert status == 0, err
    warned = [line for line in err.splitlines() if "does not load" in line]
    assert len(warned) == 1 and "design a = 0 mm does not load (" in warned[0] and "unreachable" in warned[0]
    ds = xr.open_zarr(path)
    assert bool(np.all(ds["status"].sel(a=0.0).values == STATUS.index("unreachable")))
    assert np.isnan(float(ds["gci"].sel(a=0.0))) or float(ds["gci"].sel(a=0.0)) == 0.0
    single = sweep(pkm_dhj.load(XACRO, args={"a": 0.2}), GRID)
    np.testing.assert_allclose(ds["kappa"].sel(a=0.2).values, single["kappa"].values, rtol=1e-12, equal_nan=True)
    assert _run(["plot", str(path), "-o", str(tmp_path / "bad.png")], capsys)[0] == 0


def test_a_first_design_that_does_not_load_is_named():
    """a = 0: the platform joints meet at O', the legs leave it four degrees of freedom; the message says which
    design, and that a degenerate geometry (not a missing actuator) may be the cause."""
    with pytest.raises(pkm_dhj.MobilityError) as info:
        make_study(XACRO, ["a=0:300mm:3"], GRID)
    message = str(info.value)
    assert message.startswith("design a = 0 mm (the first of the design grid): ")
    assert "leave the platform 4 degrees of freedom" in message and "joints that coincide" in message


def test_an_optimize_range_whose_lower_bound_does_not_load_says_so(capsys):
    """optimize sets its study up at the lower bounds of the ranges: a = 0 there is named as such (it has no
    design grid to be the first of)."""
    status, _, err = _run(["optimize", XACRO, "--param", "a=0:300mm", *GRID_ARGS], capsys)
    assert status == 2
    assert "design a = 0 mm (the lower bounds of the --param ranges, which set up the search): " in err


def test_a_zero_stroke_design_is_the_most_limited_not_unlimited(tmp_path, capsys):
    """stroke = 0 writes the legs' <limit lower="0" upper="0"/>, the CAD exporters' spelling of "no limits": in a
    study whose stroke argument set them, the legs are locked at their reference length, the design ranks last
    (joint-limit cells), not as good as the longest stroke, and nothing says "treated as unlimited"; the same on
    workers that are sent each design's URDF text (a remote cluster)."""
    from pkm_dhj.engine import SerialEngine

    path = tmp_path / "stroke.zarr"
    argv = ["design", XACRO, "--param", "stroke=0,1mm,400mm", *GRID_ARGS, "-o", str(path), "--json"]
    status, out, err = _run(argv, capsys)
    assert status == 0, err
    assert "unlimited" not in err
    assert json.loads(out)["best"]["design"] == {"stroke": pytest.approx(0.4)}
    ds = xr.open_zarr(path)
    gci = ds["gci"].values
    assert gci[0] <= gci[1] < gci[2] and gci[0] < 0.1
    status_zero = ds["status"].sel(stroke=0.0).values
    assert np.mean(status_zero == STATUS.index("joint-limit")) > 0.9
    study = make_study(XACRO, ["stroke=0,1mm,400mm"], GRID)
    assert study.locked == ("leg1_P", "leg2_P", "leg3_P")

    class Remote(SerialEngine):
        shares_files = False  # (the tasks carry each design's URDF text)

    remote = design_study(study, Remote())
    np.testing.assert_array_equal(remote["gci"].values, gci)


def test_a_zero_range_the_design_arguments_do_not_set_stays_unlimited(tmp_path):
    """A xacro model whose R joints carry the exporters' literal 0 0 (no limits) in every design: a study over a
    keeps them unlimited, and says so, as a plain load does."""
    text = Path(XACRO).read_text().replace('lower="${-tilt}" upper="${tilt}"', 'lower="0" upper="0"')
    model = tmp_path / "open_r.urdf.xacro"
    model.write_text(text)
    with pytest.warns(UserWarning, match=r"joints \['leg1_R', 'leg2_R', 'leg3_R'\] .* treated as unlimited"):
        study = make_study(str(model), ["a=200mm,300mm"], GRID)
    assert study.locked == ()
    lower, upper = study.mech.system("inverse").limits
    assert np.isinf(lower[study.mech.dof_names.index("leg1_R")])


@pytest.mark.parametrize(
    "option, value, message",
    [
        ("--seed", "-1", "argument --seed: a seed is a whole number from 0 to 4294967295, got -1"),
        ("--seed", "4294967296", "argument --seed: a seed is a whole number from 0 to 4294967295, got 4294967296"),
        ("--tol", "-1", "argument --tol: must be a positive finite number, got -1"),
        ("--tol", "nan", "argument --tol: must be a positive finite number, got nan"),
        ("--tol", "0", "argument --tol: must be a positive finite number, got 0"),
    ],
)
def test_optimize_refuses_a_bad_seed_or_tol(capsys, option, value, message):
    """(scipy's differential evolution raised on a negative seed; a negative or NaN tol was taken.)"""
    with pytest.raises(SystemExit) as info:  # (argparse's refusal: one line, status 2)
        main(["optimize", XACRO, "--param", "a=200mm:300mm", *GRID_ARGS, option, value])
    lines = capsys.readouterr().err.strip().splitlines()
    assert info.value.code == 2 and len(lines) == 1 and lines[0].startswith("pkm-dhj: error: "), lines
    assert message in lines[0]


@pytest.mark.parametrize(
    "keywords, message",
    [
        ({"seed": -1}, "the seed must be a whole number from 0 to 4294967295"),
        ({"seed": 2**32}, "the seed must be a whole number from 0 to 4294967295"),
        ({"seed": 1.5}, "the seed must be a whole number"),
        ({"tol": -1.0}, "the tolerance (tol) must be a positive finite number"),
        ({"tol": math.nan}, "the tolerance (tol) must be a positive finite number"),
        ({"tol": math.inf}, "the tolerance (tol) must be a positive finite number"),
    ],
)
def test_optimize_api_refuses_a_bad_seed_or_tol(keywords, message):
    from pkm_dhj.optimize import optimize
    from pkm_dhj.study import parse_range

    ranges = [parse_range("a=200mm:300mm")]
    study = make_study(XACRO, ranges, ["z=636.4mm", "theta=0", "psi=0"], maps="none")
    with pytest.raises(pkm_dhj.OptionError) as info:
        optimize(study, ranges, None, **keywords)
    assert message in str(info.value)


def test_a_motion_type_spelt_otherwise_resumes_the_store(tmp_path, capsys):
    """Motion types are case- and order-insensitive: --motion 1t2r, then 1T2R or 2R1T, is one study (the store
    records 1T2R); so is a store an older version wrote with the motion as given; other rows are another study."""
    import zarr

    from pkm_dhj.stores import FINGERPRINT

    path = tmp_path / "motion.zarr"
    base = ["design", XACRO, "--param", "a=0.2,0.3", *GRID_ARGS, "-o", str(path), "--merits-only", "--json"]
    assert _run([*base, "--motion", "1t2r"], capsys)[0] == 0
    group = zarr.open_group(str(path), mode="r+")
    assert group.attrs[FINGERPRINT]["options"] == {"motion": "1T2R"}
    for spelling in ("1T2R", "2r1t"):
        status, out, err = _run([*base, "--motion", spelling], capsys)
        assert status == 0, err
        assert (json.loads(out)["computed"], json.loads(out)["skipped"]) == (0, 2)
    group.attrs[FINGERPRINT] = {**group.attrs[FINGERPRINT], "options": {"motion": "1t2r"}}  # (as written before)
    status, out, err = _run([*base, "--motion", "1T2R"], capsys)
    assert status == 0 and json.loads(out)["skipped"] == 2, err
    status, _, err = _run([*base, "--rows", "1,10 2,10 3,10"], capsys)
    assert status == 2 and "holds another study (the J_pa options differ)" in err


def test_rows_spelt_otherwise_are_one_study():
    """Rows as one text or as a sequence, p as a text with a unit or in metres: one fingerprint."""
    from pkm_dhj.stores import fingerprint

    grid = ["z=636.4mm", "theta=0", "psi=0"]
    one = make_study(XACRO, ["a=0.2,0.3"], grid, spec_options={"rows": "$1,20 $2,20 $3,20", "p": "250mm"})
    two = make_study(XACRO, ["a=0.2,0.3"], grid, spec_options={"rows": ["$1,20", "$2,20", "$3,20"], "p": 0.25})
    assert fingerprint(one, "study") == fingerprint(two, "study")
    other = make_study(XACRO, ["a=0.2,0.3"], grid, spec_options={"rows": ["$2,20", "$1,20", "$3,20"], "p": 0.25})
    assert fingerprint(other, "study") != fingerprint(one, "study")  # (the rows' order is J_pa's)


def test_a_store_written_before_zero_ranges_were_locked(tmp_path, capsys):
    """A store whose fingerprint has no ``locked`` entry (written before joints a zero range locks were recorded):
    resumed where no design of the study gives them a zero range (its cells are this study's), refused, saying
    why, where one does."""
    import zarr

    from pkm_dhj.stores import FINGERPRINT

    def older(path):
        group = zarr.open_group(str(path), mode="r+")
        recorded = dict(group.attrs[FINGERPRINT])
        assert recorded.pop("locked") == ["leg1_P", "leg2_P", "leg3_P"]
        group.attrs[FINGERPRINT] = recorded

    for strokes, resumed in (("200mm,400mm", True), ("0,400mm", False)):
        path = tmp_path / f"older{resumed}.zarr"
        argv = ["design", XACRO, "--param", f"stroke={strokes}", *GRID_ARGS, "-o", str(path), "--merits-only", "--json"]
        assert _run(argv, capsys)[0] == 0
        older(path)
        status, out, err = _run(argv, capsys)
        if resumed:
            assert status == 0 and json.loads(out)["skipped"] == 2, err
        else:
            assert status == 2 and "a design gives joints a zero range, which locks them" in err, err


def test_p_in_millimetres_and_in_metres_is_one_study(tmp_path, capsys):
    """--p 9mm (9 * 1e-3 = 0.009000000000000001 m) and --p 0.009: one study to rounding, the store resumed."""
    path = tmp_path / "p.zarr"
    base = ["design", XACRO, "--param", "a=0.2,0.3", *GRID_ARGS, "-o", str(path), "--merits-only", "--json"]
    assert _run([*base, "--p", "9mm"], capsys)[0] == 0
    status, out, err = _run([*base, "--p", "0.009"], capsys)
    assert status == 0 and json.loads(out)["skipped"] == 2, err
    status, _, err = _run([*base, "--p", "0.0091"], capsys)
    assert status == 2 and "the J_pa options differ" in err


def test_a_dangling_link_at_the_store_path_is_not_a_race(tmp_path, capsys):
    """-o naming a symbolic link to nothing: refused as not a store (not as another run's store made at the same
    moment)."""
    path = tmp_path / "link.zarr"
    path.symlink_to(tmp_path / "nowhere")
    argv = ["design", XACRO, "--param", "a=0.2,0.3", *GRID_ARGS, "-o", str(path), "--merits-only"]
    status, _, err = _run(argv, capsys)
    assert status == 2 and "at the same moment" not in err and str(path) in err, err


@pytest.mark.parametrize(
    "param, message",
    [
        ("a=120mm:120mm:3", "START and STOP are equal: 3 duplicate values; one value: write a=120mm"),
        ("a=120mm,120mm,130mm", "duplicate values (120mm is given 2 times); list each value once"),
        ("a=0.12,120mm", "'0.12' has no unit while the other values have one"),
        ("a=120mm:130mm:1", "COUNT 1 gives START alone and drops STOP"),
    ],
)
def test_design_values_given_twice_are_refused(param, message):
    """A design argument's values are refused as the grid's are: equal ones (the same design twice), or a range of
    one value that drops STOP."""
    from pkm_dhj.study import parse_param

    with pytest.raises(pkm_dhj.OptionError) as info:
        parse_param(param)
    assert message in str(info.value)


def test_design_axes_made_in_python_with_equal_values_are_refused():
    from pkm_dhj.study import DesignAxis

    with pytest.raises(pkm_dhj.OptionError, match="--param a has duplicate values"):
        make_study(XACRO, [DesignAxis("a", np.array([0.2, 0.2]), "m")], GRID)


def test_a_zero_stroke_given_as_an_argument_is_locked_as_in_a_study(tmp_path, capsys):
    """--arg stroke=0 on its own (a single pose, a sweep on two workers, a study over another argument): the legs
    are locked at 0 as a design study over stroke locks them, with no "treated as unlimited" warning; the cell of
    the study and the single pose agree (joint-limit where a leg must move)."""
    import warnings

    from pkm_dhj.workspace import sweep

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mech = pkm_dhj.load(XACRO, args={"stroke": 0})
    assert mech.overrides.locked == ("leg1_P", "leg2_P", "leg3_P")
    assert pkm_dhj.solve_pose(mech, z=0.6364, theta=0, psi=0).dexterity().kappa == pytest.approx(1.0)
    with pytest.raises(pkm_dhj.JointLimitError, match=r"outside its URDF limits \[0, 0\] m"):
        pkm_dhj.solve_pose(mech, z=0.6364, theta=math.radians(10), psi=0)
    grid = ["z=636.4mm", "theta=0:10deg:3", "psi=0:90deg:4"]
    one, two = sweep(mech, grid, progress=False), sweep(mech, grid, workers=2, progress=False)
    np.testing.assert_array_equal(one["status"].values, two["status"].values)
    assert (one["status"].values[1:] == STATUS.index("joint-limit")).all()
    study = make_study(XACRO, ["a=0.25,0.3"], grid, {"stroke": 0})
    assert set(study.locked) == {"leg1_P", "leg2_P", "leg3_P"}
    np.testing.assert_array_equal(design_study(study)["status"].values[0], one["status"].values)
    assert pkm_dhj.load(XACRO, args={"stroke": 0.4}).overrides.locked is None
