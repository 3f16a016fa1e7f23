"""Sweeps streamed to Zarr: interrupted by SIGINT and resumed, equal to an uninterrupted one; refusals; plots."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import pkm_dhj
from pkm_dhj.cli import main
from pkm_dhj.results import check_sweep
from pkm_dhj.stores import progress_of
from pkm_dhj.workspace import sweep

MODEL = str(Path(__file__).resolve().parent.parent / "models" / "3rps.urdf")
GRID = ["z=536.4mm:736.4mm:21", "theta=0:40deg:21", "psi=0:360deg:37"]  # 16,317 poses
ARGV = ["sweep", MODEL, *[a for g in GRID for a in ("--grid", g)], "--block", "300", "--no-progress"]  # 63 chunks


def _wait_for_first_chunk(proc: subprocess.Popen, path: Path) -> None:
    """Block until the store records a finished chunk (the sweep is writing its results)."""
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline:
        if (path / "zarr.json").exists() and progress_of(path)[0] >= 1:
            return
        if proc.poll() is not None:
            raise AssertionError(f"the sweep ended before a chunk was seen: {proc.communicate()[1][-2000:]}")
        time.sleep(0.002)
    raise AssertionError("no chunk written")


@pytest.fixture(scope="module")
def interrupted(tmp_path_factory):
    """A sweep to Zarr stopped by SIGINT after its first chunk: the store and the chunks it kept."""
    path = tmp_path_factory.mktemp("zarr") / "sweep.zarr"
    proc = subprocess.Popen(
        [sys.executable, "-m", "pkm_dhj", *ARGV, "-o", str(path)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        _wait_for_first_chunk(proc, path)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == 130, err[-2000:]
    done, total = progress_of(path)
    assert "Traceback" not in err, err[-3000:]
    assert err.strip().splitlines()[-1] == (
        f"pkm-dhj: interrupted; {path} keeps {done} of {total} tasks; run the same command again to compute the rest"
    )
    assert 1 <= done < total == 63
    return path, done


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    path = tmp_path_factory.mktemp("zarr") / "whole.zarr"
    assert main([*ARGV, "-o", str(path)]) == 0
    return path


def _load(path: Path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # consolidated metadata: xarray opens the store without a warning
        return xr.open_zarr(path).load()


def test_an_unfinished_store_is_not_plotted(interrupted, tmp_path, capsys):
    path, done = interrupted
    assert main(["plot", str(path), "-o", str(tmp_path / "x.png")]) == 2
    assert f"the store is not finished ({done} of 63 tasks done)" in capsys.readouterr().err


def test_resumed_sweep_equals_the_uninterrupted_one(interrupted, uninterrupted, capsys):
    path, done = interrupted
    capsys.readouterr()
    assert main([*ARGV, "-o", str(path), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["computed"], summary["skipped"], summary["tasks"]) == (63 - done, done, 63)
    resumed, whole = _load(path), _load(uninterrupted)
    xr.testing.assert_identical(resumed, whole)
    assert summary["cells"] == 16317 and summary["status"] == {"ok": int((whole["status"].values == 0).sum())}


def test_zarr_sweep_is_a_sweep_like_the_netcdf_one(uninterrupted, tmp_path, capsys):
    """The same schema and (within the Newton tolerance: the blocks warm-start on their own) the same values."""
    stored = _load(uninterrupted)
    check_sweep(stored, str(uninterrupted))
    single = sweep(pkm_dhj.load(MODEL), GRID, progress=False)
    assert set(stored.data_vars) == set(single.data_vars)
    assert stored.attrs["model_sha256"] == single.attrs["model_sha256"]
    for name in single.data_vars:
        assert stored[name].dims == single[name].dims, name
    np.testing.assert_array_equal(stored["status"].values, single["status"].values)
    np.testing.assert_allclose(stored["kappa"].values, single["kappa"].values, rtol=1e-8)
    np.testing.assert_allclose(stored["joints"].values, single["joints"].values, atol=1e-8)
    assert main(["plot", str(uninterrupted), "-o", str(tmp_path / "sweep.png")]) == 0
    assert (tmp_path / "sweep.png").stat().st_size > 0


def test_another_study_in_the_store_is_refused(uninterrupted, tmp_path, capsys):
    capsys.readouterr()
    other = [a.replace("psi=0:360deg:37", "psi=0:360deg:36") for a in ARGV]
    assert main([*other, "-o", str(uninterrupted)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        f"pkm-dhj: error: {uninterrupted}: holds another study (the grid differs); "
        "remove it or write to another store to start a new one"
    )
    stranger = tmp_path / "stranger.zarr"
    stranger.mkdir()
    assert main([*ARGV, "-o", str(stranger)]) == 2
    assert "exists and is not a Zarr store of pkm-dhj" in capsys.readouterr().err


def test_pose_lists_and_netcdf_refuse_store_options(tmp_path, capsys):
    poses = tmp_path / "poses.csv"
    poses.write_text("z,theta,psi\n0.6364,0.1,0.2\n")
    assert main(["sweep", MODEL, "--poses", str(poses), "-o", str(tmp_path / "p.zarr")]) == 2
    assert "a Zarr store holds grid sweeps (--grid)" in capsys.readouterr().err
    netcdf = tmp_path / "p.nc"
    assert main(["sweep", MODEL, "--poses", str(poses), "-o", str(netcdf), "--block", "100"]) == 2
    assert f"{netcdf}: --block is for sweeps written to a Zarr store (-o NAME.zarr)" in capsys.readouterr().err


def _with_theta_zero_as(store: Path, value: float) -> None:
    """Rewrite a store's recorded grid as an older grid would have it: theta's 0 written as ``value``."""
    import zarr

    group = zarr.open_group(str(store), mode="r+")
    recorded = dict(group.attrs)
    fingerprint = recorded["pkm_dhj_store"]
    assert fingerprint["grid"]["theta"][0] == 0.0
    fingerprint["grid"]["theta"][0] = value
    group.attrs["pkm_dhj_store"] = fingerprint


def test_a_store_whose_grid_differs_by_rounding_resumes(uninterrupted, tmp_path, capsys):
    """A grid value that is zero but for linspace rounding (1e-17) is the same grid; 1e-6 rad is another."""
    import shutil

    rounded, moved = tmp_path / "rounded.zarr", tmp_path / "moved.zarr"
    shutil.copytree(uninterrupted, rounded)
    shutil.copytree(uninterrupted, moved)
    _with_theta_zero_as(rounded, 1.2e-17)
    _with_theta_zero_as(moved, 1e-6)
    capsys.readouterr()
    assert main([*ARGV, "-o", str(rounded), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["computed"], summary["skipped"]) == (0, 63)
    assert main([*ARGV, "-o", str(moved)]) == 2
    assert "holds another study (the grid differs)" in capsys.readouterr().err


def test_a_grid_of_too_many_tasks_is_refused_before_any_store(tmp_path, capsys):
    path = tmp_path / "huge.zarr"
    huge = ["sweep", MODEL, "--grid", "z=536.4mm:736.4mm:100000", "--grid", "theta=0:40deg:100000"]
    assert main([*huge, "--grid", "psi=0:360deg:100000", "-o", str(path)]) == 2
    err = capsys.readouterr().err
    assert "make 70,000,000,000 tasks of 16,384 poses, more than 10,000,000" in err and not path.exists()


def test_a_store_larger_than_its_disk_is_refused_before_it_is_created(tmp_path, capsys, monkeypatch):
    """(The disk's free space is made small: a full disk cannot be had here.)"""
    import shutil

    real = shutil.disk_usage
    monkeypatch.setattr(shutil, "disk_usage", lambda p: real(p)._replace(free=1_000_000))
    path = tmp_path / "big.zarr"
    assert main([*ARGV, "-o", str(path)]) == 2
    err = capsys.readouterr().err
    assert "the store would take up to" in err and "GiB are free on its disk" in err and not path.exists()


def test_an_interrupt_reports_what_the_store_keeps(tmp_path, capsys, monkeypatch):
    """Ctrl-C while a resume reads the records (before this run has counted anything), and Ctrl-C before a
    later run's store is made: each line says what is on disk (the interrupts are raised where they would land:
    a real SIGINT cannot be timed to those moments)."""
    from pkm_dhj import stores

    path = tmp_path / "keep.zarr"
    argv = ["sweep", MODEL, "--grid", "z=536.4mm:736.4mm:3", "--grid", "theta=0:40deg:3", "--grid", "psi=0:360deg:4"]
    argv += ["--block", "4", "--no-progress", "-o", str(path)]
    assert main(argv) == 0
    import zarr

    records = zarr.open_group(str(path), mode="r+")[f"{stores.PROGRESS}/{stores.RECORDS}"]
    values = np.asarray(records[...])
    values[0, 0, :] = np.nan
    records[...] = values
    capsys.readouterr()

    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(stores.ZarrStore, "done", interrupt)
    assert main(argv) == 130
    assert (
        capsys.readouterr()
        .err.strip()
        .endswith(f"{path} keeps 8 of 9 tasks; run the same command again to compute the rest")
    )
    monkeypatch.undo()
    import shutil

    shutil.rmtree(path)
    monkeypatch.setattr(stores.ZarrStore, "__init__", interrupt)
    assert main(argv) == 130
    assert capsys.readouterr().err.strip().endswith(f"{path} was not created")


def test_a_store_resumes_with_its_batch_size_when_no_chunk_is_given(tmp_path, capsys, monkeypatch):
    """The default batch size is the solver path's (1024 on numpy's, 4096 compiled): a store written on one path
    resumes on the other when --chunk is not given (the defaults are changed here, as another path would have
    them); a --chunk given that differs is refused naming both."""
    from pkm_dhj import workspace

    path = tmp_path / "batch.zarr"
    argv = ["sweep", MODEL, "--grid", "z=536.4mm:736.4mm:3", "--grid", "theta=0:40deg:3", "--grid", "psi=0:360deg:4"]
    argv += ["--block", "4", "--no-progress", "-o", str(path)]
    monkeypatch.setattr(workspace, "CHUNK_SIZE", 5)
    monkeypatch.setattr(workspace, "COMPILED_CHUNK_SIZE", 5)
    assert main(argv) == 0
    monkeypatch.undo()
    capsys.readouterr()
    assert main([*argv, "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["computed"], summary["skipped"], summary["tasks"]) == (0, 9, 9)
    assert main([*argv, "--chunk", "4096"]) == 2
    assert capsys.readouterr().err.strip() == (
        f"pkm-dhj: error: {path}: holds another study (the batch size differs: recorded --chunk 5, given 4096: "
        "give --chunk 5 to resume); remove it or write to another store to start a new one"
    )
    assert main([*argv, "--chunk", "5", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["skipped"] == 9


def test_a_store_stopped_after_its_last_task_is_finished_by_a_rerun(uninterrupted, tmp_path, capsys):
    """Every task done but the run stopped before its figures of merit and consolidated metadata (a Ctrl-C as the
    workers shut down): not plotted as if finished (its merits would read NaN), and the same command finishes it
    without computing a task."""
    import json
    import shutil

    path = tmp_path / "stopped.zarr"
    shutil.copytree(uninterrupted, path)
    root = json.loads((path / "zarr.json").read_text())
    del root["consolidated_metadata"]
    (path / "zarr.json").write_text(json.dumps(root))
    capsys.readouterr()
    assert main(["plot", str(path), "-o", str(tmp_path / "x.png")]) == 2
    assert "not finished (63 of 63 tasks done, its figures of merit not written)" in capsys.readouterr().err
    assert main([*ARGV, "-o", str(path), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["computed"] == 0 and summary["skipped"] == 63
    assert main(["plot", str(path), "-o", str(tmp_path / "x.png")]) == 0


SMALL = ["sweep", MODEL, "--grid", "z=536.4mm:736.4mm:3", "--grid", "theta=0:40deg:3", "--grid", "psi=0:360deg:4"]
SMALL += ["--block", "4", "--no-progress"]  # 9 tasks


def test_an_interrupt_after_the_last_task_says_a_rerun_finishes_the_store(tmp_path, capsys, monkeypatch):
    """Ctrl-C once every task is done, before the figures of merit: the line says a rerun finishes the store (not
    that it computes the rest), and it does, computing nothing."""
    from pkm_dhj import stores

    path = tmp_path / "last.zarr"

    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(stores.ZarrStore, "finish", interrupt)
    assert main([*SMALL, "-o", str(path)]) == 130
    err = capsys.readouterr().err.strip()
    assert err.endswith(f"{path} keeps all 9 tasks; run the same command again to finish the store"), err
    monkeypatch.undo()
    assert main([*SMALL, "-o", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["computed"] == 0
    assert progress_of(path) == (9, 9)


def test_a_full_disk_names_the_store_and_what_it_keeps(tmp_path, capsys, monkeypatch):
    """No space left on the store's disk after 3 tasks (made so here: a full disk cannot be had): one line naming
    the store, the finished tasks it keeps and that the same command resumes it, which it does."""
    import errno

    from pkm_dhj import stores

    path = tmp_path / "full.zarr"
    real = stores.ZarrStore.write
    written = []

    def write(self, result):
        if len(written) == 3:
            raise OSError(errno.ENOSPC, "No space left on device")
        real(self, result)
        written.append(result)

    monkeypatch.setattr(stores.ZarrStore, "write", write)
    assert main([*SMALL, "-o", str(path)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0] == (
        f"pkm-dhj: error: {path}: No space left on device ([Errno 28]) while writing the store; the store keeps "
        "the 3 finished tasks of 9: free some space and run the same command again to compute the rest"
    )
    monkeypatch.undo()
    assert main([*SMALL, "-o", str(path), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["computed"], summary["skipped"]) == (6, 3)


def test_two_runs_creating_one_store_at_once(tmp_path, capsys, monkeypatch):
    """Another run puts its store in place as this one lays out its own: of the same study, it is resumed (this
    run computes the tasks, the store ends whole); of another, refused saying so (not a bare 'Directory not
    empty')."""
    from pkm_dhj import stores

    real = stores._create
    other: dict = {}

    def racing(path, variables, coords, attrs, designs, blocks):
        theirs = {**attrs, stores.FINGERPRINT: {**attrs[stores.FINGERPRINT], **other}}
        assert real(path, variables, coords, theirs, designs, blocks)  # (the other run's, first)
        return real(path, variables, coords, attrs, designs, blocks)

    monkeypatch.setattr(stores, "_create", racing)
    path = tmp_path / "race.zarr"
    assert main([*SMALL, "-o", str(path), "--json"]) == 0, capsys.readouterr().err
    assert json.loads(capsys.readouterr().out)["computed"] == 9 and progress_of(path) == (9, 9)
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".part.zarr")]
    other["block"] = [1, 1, 1]
    path = tmp_path / "race2.zarr"
    assert main([*SMALL, "-o", str(path)]) == 2
    assert capsys.readouterr().err.strip() == (
        f"pkm-dhj: error: {path}: another run created it at the same moment; holds another study (the block size "
        "differs); remove it or write to another store to start a new one"
    )


def test_workers_are_capped_at_the_tasks_and_a_finished_store_starts_none(tmp_path, capsys, monkeypatch):
    """--workers beyond the tasks of a Zarr sweep: a cluster of as many workers as tasks, a warning says so; one task
    runs in this process; a finished store resumed starts nothing (the cluster is a stand-in here, which records the
    workers asked of it: a real one is started in test_design.py)."""
    from pkm_dhj import engine

    started: list[int] = []

    def cluster(workers: int):
        started.append(workers)
        return engine.SerialEngine()

    monkeypatch.setattr(engine, "local_cluster", cluster)
    argv = ["sweep", MODEL, "--grid", "z=0.6", "--grid", "theta=0", "--grid", "psi=0:10deg:5", "--no-progress"]
    assert main([*argv, "-o", str(tmp_path / "one.zarr"), "--workers", "6"]) == 0
    assert started == []
    assert "pkm-dhj: warning: 6 workers asked for 1 task: running in this process" in capsys.readouterr().err
    argv = ["sweep", MODEL, "--grid", "z=0.6:0.7:3", "--grid", "theta=0:10deg:3", "--grid", "psi=0:10deg:5"]
    argv += ["--block", "15", "--no-progress", "-o", str(tmp_path / "three.zarr"), "--workers", "6"]
    assert main(argv) == 0
    assert started == [3]
    assert "pkm-dhj: warning: 6 workers asked for 3 tasks: starting 3 worker processes" in capsys.readouterr().err
    assert main([*argv, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["skipped"] == 3 and started == [3]
