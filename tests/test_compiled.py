"""The compiled path (numba) against the numpy path: the same poses, J_pa, kappa, statuses and modes.

Every bundled model is solved and evaluated at random poses and over a small
sweep reaching past its workspace (so that limb, constraint and mode-change
cells occur), once compiled and once with the compiled path disabled; the two
must agree to 1e-12.  The fallback (``PKM_DHJ_COMPILED=0``) must run without
touching the kernels.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj import compiled
from pkm_dhj.analysis import STATUS, evaluate, make_spec
from pkm_dhj.workspace import sweep, sweep_poses

pytestmark = pytest.mark.skipif(not compiled.available(), reason="numba is not installed")

MODELS = sorted(p.stem for p in (Path(__file__).resolve().parent.parent / "models").glob("*.urdf"))

# small grids past each workspace (limbs stretched out, modes changed, unreachable cells)
GRIDS = {
    "3rrr": ["x=-0.2:0.2:7", "y=-0.2:0.2:7", "yaw=0:40deg:3"],
    "3rps": ["z=0.45:0.85:5", "theta=0:60deg:5", "psi=0:360deg:7"],
    "3rps_tree": ["z=0.45:0.85:4", "theta=0:60deg:4", "psi=0:360deg:5"],
    "tricept": ["x=-0.8:0.8:6", "y=-0.8:0.8:6", "z=0.9:1.3:3"],
    "delta": ["x=-0.4:0.4:5", "y=-0.4:0.4:5", "z=-0.75:-0.25:3"],
    "3prs": ["z=0.35:0.65:4", "theta=0:50deg:5", "psi=0:360deg:6"],
    "spm": ["roll=-1.2:1.2:6", "pitch=-1.2:1.2:6", "yaw=-1:1:3"],
    "stewart": ["x=-0.3:0.3:4", "y=0", "z=0.4:0.8:4", "roll=-0.5:0.5:3", "pitch=0", "yaw=-0.8:0.8:3"],
}


def _ranges(name: str) -> list[tuple[float, float]]:
    """Task coordinate ranges of the model's grid, in task order."""
    from pkm_dhj.grid import parse_axis

    return [(float(a.values.min()), float(a.values.max())) for a in map(parse_axis, GRIDS[name])]


@pytest.fixture(scope="module")
def mechanisms():
    root = Path(__file__).resolve().parent.parent / "models"
    return {name: pkm_dhj.load(root / f"{name}.urdf") for name in MODELS}


def _random_poses(mech, name: str, n: int, seed: int = 13) -> np.ndarray:
    rng = np.random.default_rng(seed)
    axes = dict(zip([g.split("=")[0] for g in GRIDS[name]], _ranges(name)))
    return np.column_stack([rng.uniform(*axes[c], n) for c in mech.task])


def _close(a: np.ndarray, b: np.ndarray, what: str, rel: float = 1e-12) -> None:
    assert np.array_equal(np.isnan(a), np.isnan(b)), f"{what}: NaN at different places"
    ok = ~np.isnan(a)
    if ok.any():
        scale = max(1.0, float(np.abs(a[ok]).max()))
        worst = float(np.abs(a[ok] - b[ok]).max())
        assert worst <= rel * scale, f"{what}: compiled and numpy differ by {worst:.3g} (scale {scale:.3g})"


def test_every_bundled_model_is_covered():
    assert set(MODELS) == set(GRIDS), "give every bundled model a grid here"


@pytest.mark.parametrize("name", MODELS)
def test_random_poses_agree(mechanisms, name):
    """Cold solves (continuation from q = 0) and J_pa at random poses: compiled == numpy to 1e-12."""
    mech = mechanisms[name]
    values = _random_poses(mech, name, 40)
    system = mech.system("inverse")
    fast = system.solve_from_reference(values)
    with compiled.disabled():
        slow = system.solve_from_reference(values)
    assert np.array_equal(fast.converged, slow.converged), name
    assert np.array_equal(fast.flipped, slow.flipped), name
    assert np.array_equal(fast.limit_violation, slow.limit_violation), name
    assert fast.converged.any(), f"{name}: no random pose was reached"
    ok = fast.converged
    _close(fast.state.theta[ok], slow.state.theta[ok], f"{name} joints")
    _close(fast.state.coords[ok], slow.state.coords[ok], f"{name} pose")
    _close(fast.placements.R[ok], slow.placements.R[ok], f"{name} placements")
    spec = make_spec(mech)
    # the same solved poses through both evaluations, then each path end to end
    for solved_fast, solved_slow in ((slow, slow), (fast, slow)):
        a = evaluate(mech, spec, solved_fast)
        with compiled.disabled():
            b = evaluate(mech, spec, solved_slow)
        assert np.array_equal(a.code, b.code), (name, a.status[a.code != b.code], b.status[a.code != b.code])
        assert np.array_equal(a.mode, b.mode), name
        assert a.reasons == b.reasons, name
        _close(a.kappa, b.kappa, f"{name} kappa")
        _close(a.J_pa, b.J_pa, f"{name} J_pa")
        _close(a.singular_values, b.singular_values, f"{name} singular values")


@pytest.mark.parametrize("name", MODELS)
def test_sweeps_agree(mechanisms, name):
    """A sweep past the workspace: every cell's status (mode changes and singularities included) and value."""
    mech = mechanisms[name]
    fast = sweep(mech, GRIDS[name], progress=False)
    with compiled.disabled():
        slow = sweep(mech, GRIDS[name], progress=False)
    status_fast, status_slow = fast["status"].values, slow["status"].values
    differ = status_fast != status_slow
    assert not differ.any(), (
        name,
        [STATUS[s] for s in status_fast[differ]],
        [STATUS[s] for s in status_slow[differ]],
    )
    assert (status_fast == 0).any(), name
    for variable in ("kappa", "singular_values", "joints", "pose"):
        _close(fast[variable].values, slow[variable].values, f"{name} {variable}")
    ok = status_fast == 0  # (the residual a failed solve stops at depends on its path's round-off)
    _close(fast["residual"].values[ok], slow["residual"].values[ok], f"{name} residual")


def test_sweeps_run_the_compiled_batches(mechanisms, monkeypatch):
    """The warm-started batches of a sweep take the compiled lane (``compiled.sweeps``), its redoes included
    (cells that failed, jumped or changed mode, past the workspace), on a limbs and on a graph model."""
    from pkm_dhj.compiled import sweeps

    counts = {"batches": 0, "redone": 0}
    solve, put = sweeps.WarmBatches.solve, sweeps.WarmBatches._put

    def counted_solve(self, cells, guess, cold, carry):
        counts["batches"] += 1
        return solve(self, cells, guess, cold, carry)

    def counted_put(idx, *args):
        counts["redone"] += len(idx)
        return put(idx, *args)

    monkeypatch.setattr(sweeps.WarmBatches, "solve", counted_solve)
    monkeypatch.setattr(sweeps.WarmBatches, "_put", staticmethod(counted_put))
    for name in ("3rrr", "delta"):
        counts.update(batches=0, redone=0)
        sweep(mechanisms[name], GRIDS[name], progress=False)
        assert counts["batches"] > 0 and counts["redone"] > 0, (name, counts)
    with compiled.disabled():
        counts.update(batches=0)
        sweep(mechanisms["3rps"], GRIDS["3rps"], progress=False)
        assert counts["batches"] == 0


@pytest.mark.parametrize("name", ["3rps", "stewart", "delta", "3rrr", "spm"])
def test_carried_prediction_errors_leave_a_sweep_unchanged(mechanisms, name, monkeypatch):
    """A sweep past the workspace whose poses start from their predictions moved by their neighbours' prediction
    errors (the default: along grid lines and from line start to line start) has the statuses, kappa, joints and
    poses of the same sweep without."""
    from pkm_dhj.workspace import _Sweeper

    mech = mechanisms[name]
    carried = sweep(mech, GRIDS[name], progress=False)
    solve_cells = _Sweeper.solve_cells

    def without(self, cells, start, cold=None, lines=(1, 1)):
        return solve_cells(self, cells, start, cold, (1, 1))  # (every cell a plane's first: nothing carried)

    monkeypatch.setattr(_Sweeper, "solve_cells", without)
    plain = sweep(mech, GRIDS[name], progress=False)
    assert np.array_equal(carried["status"].values, plain["status"].values), name
    for variable in ("kappa", "singular_values", "joints", "pose"):
        _close(carried[variable].values, plain[variable].values, f"{name} {variable}")
    if name in ("3rps", "stewart"):  # (the carried errors are used: other Newton paths, other last digits)
        assert not np.array_equal(carried["joints"].values, plain["joints"].values, equal_nan=True), name

        def along_lines_only(self, cells, start, cold=None, lines=(1, 1)):
            return solve_cells(self, cells, start, cold, (lines[0], 1))  # (no line's first cell from another's)

        monkeypatch.setattr(_Sweeper, "solve_cells", along_lines_only)
        lines_only = sweep(mech, GRIDS[name], progress=False)
        assert np.array_equal(carried["status"].values, lines_only["status"].values), name
        _close(carried["kappa"].values, lines_only["kappa"].values, f"{name} kappa")
        assert not np.array_equal(carried["joints"].values, lines_only["joints"].values, equal_nan=True), name


@pytest.mark.parametrize("name", ["3rps", "delta"])
def test_the_compiled_extrapolation_is_numpys(mechanisms, name):
    """``WarmBatches.extrapolate`` (one kernel call) == ``workspace._extrapolate`` on random histories of one to
    four slices with failed cells: the same cold cells, joints, positions and angles to the bit (the same
    operations in the same order), the orientation of a local rotation (the Delta's) to rounding."""
    from pkm_dhj.grid import parse_axis
    from pkm_dhj.poses import PoseState
    from pkm_dhj.rotations import rodrigues
    from pkm_dhj.workspace import _extrapolate, _Sweeper

    mech = mechanisms[name]
    sweeper = _Sweeper(mech, make_spec(mech), [parse_axis(a) for a in GRIDS[name]], None, None)
    assert sweeper.warm is not None
    rng = np.random.default_rng(12)
    n, ndof = 300, mech.kinematics.ndof
    for trial in range(40):
        history = []
        for _ in range(1 + trial % 4):
            state = PoseState(
                rng.normal(size=(n, ndof)), rodrigues(rng.normal(size=(n, 3))), rng.normal(size=(n, 3)),
                rng.normal(size=(n, 3)),
            )  # fmt: skip
            history.append((state, rng.random(n) < 0.8))
        expected, expected_cold = _extrapolate(history, sweeper.sys)
        guess, cold = sweeper.warm.extrapolate(history)
        assert np.array_equal(cold, expected_cold) and cold.any() and not cold.all()
        for field in ("theta", "p", "angles"):
            assert np.array_equal(getattr(guess, field), getattr(expected, field)), (trial, field)
        np.testing.assert_allclose(guess.R, expected.R, rtol=0, atol=4e-15)
    assert sweeper.sys.local_rotation == (name == "delta")
    empty = [(state.take(slice(0, 0)), valid[:0]) for state, valid in history]
    guess, cold = sweeper.warm.extrapolate(empty)
    assert guess.theta.shape == (0, ndof) and cold.shape == (0,)


@pytest.mark.parametrize("name", ["3rps", "delta", "stewart"])
def test_mode_change_redoes_agree(mechanisms, name, monkeypatch):
    """With a reference mode no cell has, every good cell goes through the mode-change redo (from q = 0, then
    mode-change): the compiled batches (the evaluation kernel flags them, limbs and graph paths) and the numpy
    sweeper give the same statuses and NaNs; without a reference mode (-1) both keep the plain sweep's."""
    from pkm_dhj import workspace

    mech = mechanisms[name]
    plain = sweep(mech, GRIDS[name], progress=False)
    ok = plain["status"].values == 0
    assert ok.any()
    for wrong in (10_000, -1):
        monkeypatch.setattr(workspace, "reference_mode", lambda mech, spec, wrong=wrong: wrong)
        fast = sweep(mech, GRIDS[name], progress=False)
        with compiled.disabled():
            slow = sweep(mech, GRIDS[name], progress=False)
        assert np.array_equal(fast["status"].values, slow["status"].values), (name, wrong)
        assert np.array_equal(np.isnan(fast["kappa"].values), np.isnan(slow["kappa"].values)), (name, wrong)
        if wrong > 0:
            assert (fast["status"].values[ok] == STATUS.index("mode-change")).all(), name
        else:
            _close(fast["kappa"].values[ok], plain["kappa"].values[ok], f"{name} kappa without a reference mode")


def test_six_dof_rows_of_either_sign_and_the_fallback(mechanisms):
    """eq12_square (J_pa = J diag(R, R) J_pa0^-1) at poses with a turned platform: the numpy path's J_pa, kappa,
    statuses and modes, with the model's rows, with two rows swapped (det J_pa0 < 0: the mode's sign from it)
    and with rows that cannot make J_pa0 regular (eq. 12 through M, every pose singular-points)."""
    from pkm_dhj.compiled.tables import _square_rows

    mech = mechanisms["stewart"]
    base = make_spec(mech)
    swapped = make_spec(mech, rows=(base.rows[1], base.rows[0]) + tuple(base.rows[2:]))
    # (make_spec refuses a row given twice: the spec made directly, as the kernels may still be given one)
    repeated = dataclasses.replace(base, rows=(base.rows[0],) * 2 + tuple(base.rows[2:]))
    assert _square_rows(base, 6, 0)[1] == 1 and _square_rows(swapped, 6, 0)[1] == -1
    assert _square_rows(repeated, 6, 0)[1] == 0
    values = _random_poses(mech, "stewart", 40)
    sys_ = mech.system("inverse")
    for spec in (base, swapped, repeated):
        fast_solved = sys_.solve_from_reference(values)
        fast = evaluate(mech, spec, fast_solved, check_limits=False)
        with compiled.disabled():
            slow = evaluate(mech, spec, sys_.solve_from_reference(values), check_limits=False)
        assert np.array_equal(fast.code, slow.code) and np.array_equal(fast.mode, slow.mode), spec.rows
        _close(fast.kappa, slow.kappa, f"kappa {spec.rows}")
        _close(fast.J_pa.reshape(len(values), -1), slow.J_pa.reshape(len(values), -1), f"J_pa {spec.rows}")
        if spec is repeated:
            assert (fast.code == STATUS.index("singular-points")).all()
        else:
            assert (fast.code == 0).sum() >= 30
            turned = np.degrees(np.arccos(np.clip((np.trace(fast_solved.state.R, axis1=1, axis2=2) - 1) / 2, -1, 1)))
            assert turned.max() > 5.0  # (the platform turned: diag(R, R) matters)


@pytest.mark.parametrize(
    "name, line",
    [
        ("3rps", ["z=0.6", "theta=35deg", "psi=0:360deg:37"]),
        ("tricept", ["x=-0.9:0.9:33", "y=0.05", "z=1.1"]),
        # the first cell from q = 0 past a joint limit, in another mode: the cells after it from q = 0 too
        ("3rps", ["z=0.15:0.37:12", "theta=-113deg", "psi=-352deg"]),
        ("spm", ["roll=-70deg", "pitch=-30deg:60deg:31", "yaw=-50deg"]),
    ],
)
def test_first_lines_are_walked(mechanisms, name, line, monkeypatch):
    """A sweep's first line on the compiled path: its first cell from q = 0, the others each from the one before
    it (``WarmBatches.walk``), a cell the walk stops at (past the workspace, past a joint limit) from q = 0 and
    the walk on after it from a cell within the limits; the numpy path's cells each from q = 0 (statuses,
    kappa, joints), whatever the batch size.  With a jump limit that stops the walk at every cell, every cell
    from q = 0: the same sweep."""
    import pkm_dhj.workspace as workspace
    from pkm_dhj.compiled import sweeps

    mech = mechanisms[name]
    walked = []
    walk = sweeps.walk

    def counted(t, arrays, values, first, tols, jump_limit, bounds, out):
        stop = walk(t, arrays, values, first, tols, jump_limit, bounds, out)
        walked.append(stop - first)  # (poses first .. stop - 1 walked)
        return stop

    monkeypatch.setattr(sweeps, "walk", counted)
    fast = sweep(mech, line, progress=False)
    n = fast["status"].size
    with compiled.disabled():
        slow = sweep(mech, line, progress=False)
    status = fast["status"].values.ravel()
    if (status == 0).all():  # a full turn of psi inside the workspace: walked all along
        assert sum(walked) == n - 1, walked
    else:  # past the reach or the limits: walked where it can, the other cells from q = 0
        assert sum(walked) < n - 1 and (status == 0).any(), (walked, status)
        if name == "tricept":  # (two cells past a limit from q = 0, then walked on: resumed after a stop)
            assert sum(walked) > 0, walked
    small = sweep(mech, line, chunk_size=5, progress=False)
    monkeypatch.setattr(workspace, "JUMP_LIMIT", 0.0)  # (any move is a jump: the walk stops at every cell)
    walked.clear()
    stopped = sweep(mech, line, progress=False)
    assert sum(walked) == 0, walked
    if (status == 0).all():  # (each cell tried from the one before it, and solved from q = 0 at once)
        assert len(walked) == n - 1, walked
    for other in (slow, stopped, small):
        assert np.array_equal(status, other["status"].values.ravel()), (status, other["status"].values.ravel())
        for variable in ("kappa", "singular_values", "joints", "pose"):
            _close(fast[variable].values, other[variable].values, f"{name} {variable}")


def test_lines_of_joints_that_turn_further_are_not_walked(mechanisms):
    """A first line is walked only where every free joint has finite limits, a revolute one less than a turn
    apart (``compiled.sweeps.walkable``): a ball joint written as three continuous joints (the MJCF 3-RPS) has
    another triple of angles for each rotation, which a walk follows where a solve from q = 0 takes the other
    (a limb branch sign apart: ok against mode-change); its lines are solved from q = 0, as on numpy."""
    from pkm_dhj.compiled import sweeps
    from pkm_dhj.mjcf import to_urdf

    root = Path(__file__).resolve().parent.parent / "models"
    ball = pkm_dhj.loads(
        to_urdf(root / "3rps_mjcf.xml"), source="3rps_mjcf.xml", platform="platform", task="z theta psi"
    )
    for mech, expected in ((ball, False), (mechanisms["3rrr"], False), (mechanisms["3rps"], True)):
        sys_ = mech.system("inverse")
        assert sweeps.walkable(sys_, *sys_.limit_bounds()) is expected, mech.name
    line = ["z=0.5850", "theta=-105.6036deg", "psi=-150.6243deg:-7.7364deg:45"]
    fast = sweep(ball, line, progress=False)
    with compiled.disabled():
        slow = sweep(ball, line, progress=False)
    assert np.array_equal(fast["status"].values, slow["status"].values)
    assert (fast["status"].values == STATUS.index("mode-change")).any()  # (the cold solves' other triples)
    for variable in ("kappa", "joints"):
        _close(fast[variable].values, slow[variable].values, f"ball {variable}")


def test_batch_sizes_leave_a_sweep_unchanged(mechanisms, monkeypatch):
    """Batches that do not divide the slices (the solve kernel's outputs reused as leading slices of the
    largest batch's) give the default batches' sweep; the default batch size is the path's."""
    from pkm_dhj.compiled import sweeps
    from pkm_dhj.workspace import CHUNK_SIZE, COMPILED_CHUNK_SIZE, _Sweeper, batch_size

    mech = mechanisms["3rps"]
    sizes: list[int] = []
    solve = sweeps.WarmBatches.solve

    def recorded(self, cells, guess, cold, carry):
        sizes.append(len(cells))
        return solve(self, cells, guess, cold, carry)

    monkeypatch.setattr(sweeps.WarmBatches, "solve", recorded)
    default = sweep(mech, GRIDS["3rps"], progress=False)
    assert max(sizes) == 35  # (slices of 5 x 7 cells, each one batch)
    sizes.clear()
    small = sweep(mech, GRIDS["3rps"], chunk_size=8, progress=False)
    assert max(sizes) == 8 and 3 in sizes  # 35 = 4 x 8 + 3
    assert np.array_equal(default["status"].values, small["status"].values)
    for variable in ("kappa", "singular_values", "joints", "pose"):
        _close(default[variable].values, small[variable].values, f"3rps {variable}")
    assert batch_size(None, True) == COMPILED_CHUNK_SIZE and batch_size(None, False) == CHUNK_SIZE
    assert batch_size(7, True) == 7
    from pkm_dhj.analysis import make_spec
    from pkm_dhj.grid import parse_axis

    axes = [parse_axis(a) for a in GRIDS["3rps"]]
    assert _Sweeper(mech, make_spec(mech), axes, None, None).chunk_size == COMPILED_CHUNK_SIZE
    with compiled.disabled():
        assert _Sweeper(mech, make_spec(mech), axes, None, None).chunk_size == CHUNK_SIZE


@pytest.mark.parametrize("name", ["3rps", "stewart", "3rrr"])
def test_single_poses_agree(mechanisms, name):
    """``solve_pose(...).dexterity()``, cold and warm, and the forward problem, on both paths."""
    mech = mechanisms[name]
    values = _random_poses(mech, name, 6, seed=5)
    for row in values:
        task = dict(zip(mech.task, map(float, row)))
        outcomes = []
        for use in (True, False):
            compiled.set_enabled(use)
            try:
                conf = pkm_dhj.solve_pose(mech, **task)
                d = conf.dexterity()
                warm = pkm_dhj.solve_pose(mech, start=conf, **{k: v * 1.001 for k, v in task.items()})
                back = pkm_dhj.solve_forward(mech, **conf.actuators)
                outcomes.append((d.kappa, d.J_pa, warm.theta, back.theta, None))
            except pkm_dhj.PkmError as exc:
                outcomes.append((None, None, None, None, type(exc)))
            finally:
                compiled.set_enabled(None)
        (k1, J1, w1, f1, e1), (k2, J2, w2, f2, e2) = outcomes
        assert e1 == e2, (name, task)
        if e1 is None:
            assert k1 == pytest.approx(k2, rel=1e-12), (name, task)
            _close(J1, J2, f"{name} J_pa")
            _close(w1, w2, f"{name} warm start")
            _close(f1, f2, f"{name} forward")


def test_explicit_pose_lists_agree(mechanisms):
    mech = mechanisms["tricept"]
    poses = _random_poses(mech, "tricept", 30, seed=3)
    fast = sweep_poses(mech, poses, progress=False)
    with compiled.disabled():
        slow = sweep_poses(mech, poses, progress=False)
    assert np.array_equal(fast["status"].values, slow["status"].values)
    _close(fast["kappa"].values, slow["kappa"].values, "tricept kappa")


def test_fallback_runs_without_the_kernels(mechanisms, monkeypatch):
    """With PKM_DHJ_COMPILED=0 nothing compiled runs, and the values are those of the numpy path."""
    from pkm_dhj.compiled import dexterity, pose

    def refuse(*args, **kwargs):
        raise AssertionError("a compiled kernel ran with PKM_DHJ_COMPILED=0")

    expected = pkm_dhj.solve_pose(mechanisms["3rps"], z=0.6364, theta=0.3, psi=0.5).dexterity().kappa
    monkeypatch.setenv(compiled.ENVIRONMENT_VARIABLE, "0")
    for module, kernel in ((pose, "newton"), (pose, "continuation"), (dexterity, "evaluate_limbs")):
        monkeypatch.setattr(module, kernel, refuse)
    assert not compiled.enabled()
    d = pkm_dhj.solve_pose(mechanisms["3rps"], z=0.6364, theta=0.3, psi=0.5).dexterity()
    assert d.kappa == pytest.approx(expected, rel=1e-12)
    ds = sweep(mechanisms["3rps"], ["z=0.6:0.65:2", "theta=0:0.2:2", "psi=0:1:2"], progress=False)
    assert (ds["status"].values == 0).all()
    monkeypatch.delenv(compiled.ENVIRONMENT_VARIABLE)
    assert compiled.enabled()


def test_default_spec_and_reference_mode_are_computed_once(monkeypatch):
    """``.dexterity()`` reuses the mechanism's default spec and reference mode, equal to fresh computations."""
    from pkm_dhj import analysis

    mech = pkm_dhj.load(Path(__file__).resolve().parent.parent / "models" / "3rps.urdf")
    spec = make_spec(mech)
    assert make_spec(mech) is spec
    assert analysis._make_spec(mech) == spec
    mode = analysis.reference_mode(mech, spec)
    assert mode == analysis._reference_mode(mech, spec, None) >= 0

    def refuse(*args, **kwargs):
        raise AssertionError("recomputed")

    monkeypatch.setattr(analysis, "_make_spec", refuse)
    monkeypatch.setattr(analysis, "_reference_mode", refuse)
    for theta in (0.1, 0.3):
        d = pkm_dhj.solve_pose(mech, z=0.6364, theta=theta, psi=0.5).dexterity()
        assert d.spec is spec
    assert analysis.reference_mode(mech, spec) == mode
    monkeypatch.undo()
    assert make_spec(mech, method="eq12") == spec  # options: resolved afresh, the same values


def test_warm_up_marks_the_cache_and_the_command_reports_it(capsys):
    from pkm_dhj import cli
    from pkm_dhj.compiled import warmup

    assert compiled.warm(notice=False) >= 0.0
    assert warmup.ready()
    assert cli.main(["compile"]) == 0
    assert "loaded from the cache" in capsys.readouterr().out


def test_stale_cache_files_are_this_packages_only(tmp_path):
    from pkm_dhj.compiled import warmup

    ours = ["pose.newton-596.py311.nbi", "dexterity.evaluate_limbs-482.py311.1.nbc", "pkm_dhj-kernels-0123.ready"]
    theirs = ["other.kernel-10.py311.nbi", "pose.cpython-311.pyc", "notes.txt"]
    for name in ours + theirs:
        (tmp_path / name).write_text("x")
    warmup._forget(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(theirs)


def test_each_kernel_is_compiled_once(mechanisms):
    """After the warm-up and a pose (solved cold, then warm, then evaluated) of every bundled model: one
    specialization per kernel, so that no model or call path compiles a kernel again after the warm-up."""
    from pkm_dhj.compiled import warmup

    compiled.warm(notice=False)
    for name in MODELS:
        mech = mechanisms[name]
        task = dict(zip(mech.task, map(float, _random_poses(mech, name, 1)[0])))
        try:
            conf = pkm_dhj.solve_pose(mech, check_limits=False, **task)
            pkm_dhj.solve_pose(mech, start=conf, check_limits=False, **task)
            conf.dexterity()
        except pkm_dhj.PkmError:
            pass
    for kernel in warmup.kernels():
        assert len(kernel.signatures) == 1, (kernel.py_func.__name__, kernel.signatures)


def test_decoupled_systems_are_solved_in_blocks(mechanisms):
    """The inverse mode of the 6-UPS decouples into one 3 x 3 block per limb (each closure and the joints of
    its limb), solved block by block; the 3-RPS couples its limbs through the free platform coordinates."""
    from pkm_dhj.solve import system

    stewart = compiled._system_cache(system(mechanisms["stewart"], "inverse"))
    rps = compiled._system_cache(system(mechanisms["3rps"], "inverse"))
    assert stewart is not None and rps is not None
    t = stewart["tables"]
    assert t.n_blocks == 6 and list(np.diff(t.b_ptr)) == [3] * 6
    assert sorted(t.b_rows) == list(range(18)) and sorted(t.b_cols) == list(range(18))
    assert rps["tables"].n_blocks == 0
    mech = mechanisms["stewart"]
    poses = _random_poses(mech, "stewart", 64)
    fast = sweep_poses(mech, poses, progress=False)
    with compiled.disabled():
        slow = sweep_poses(mech, poses, progress=False)
    assert np.array_equal(fast["status"].values, slow["status"].values)
    _close(fast["kappa"].values, slow["kappa"].values, "kappa")
    _close(fast["joints"].values, slow["joints"].values, "joints", rel=1e-10)


def test_no_iteration_allowed_checks_nothing(mechanisms):
    """``solve(max_iter=0)``: no residual checked, nothing converged, on both paths."""
    mech = mechanisms["3rps"]
    system = mech.system("inverse")
    values = np.array([[0.6364, 0.0, 0.0], [0.7, 0.3, 1.0]])
    results = []
    for use in (True, False):
        compiled.set_enabled(use)
        try:
            state = system.reference_state(2)
            system.set_task(state, values)
            results.append(system.solve(state, max_iter=0))
        finally:
            compiled.set_enabled(None)
    for result in results:
        assert result.iterations == 0
        assert not result.converged.any()
        assert np.isinf(result.residual).all()
        assert not result.placements.p.any() and not result.placements.R.any()


def test_the_compile_command_announces_a_compilation_once(capsys, monkeypatch, tmp_path):
    """A compilation (here: a marker not yet written, the kernels already in memory) is announced once, before,
    and reported once, after; the first kernel call inside the warm-up does not start a second warm-up."""
    from pkm_dhj import cli
    from pkm_dhj.compiled import warmup

    monkeypatch.setattr(warmup, "marker", lambda: tmp_path / "pkm_dhj-kernels-test.ready")
    monkeypatch.setattr(warmup, "_forget", lambda folder: None)  # (the real cache stays)
    monkeypatch.setattr(compiled, "_checked", False)
    assert cli.main(["compile"]) == 0
    captured = capsys.readouterr()
    both = captured.out + captured.err
    assert both.count("compiling the kernels") == 1, both
    assert both.count("compiled the kernels in") == 1, both
    assert (tmp_path / "pkm_dhj-kernels-test.ready").is_file()


def test_carry_codes_follow_the_grid_lines():
    """Cells in C order on lines of 3 cells, 2 lines to a plane: each line's next cells continue it, the first cell
    of a plane's second line starts from the first line's first, each plane's first line from none."""
    from pkm_dhj.compiled.pose import CONTINUES, FIRST_START, STARTS
    from pkm_dhj.compiled.sweeps import WarmBatches

    codes = WarmBatches.carry_codes(12, (3, 2))
    first, start, on = FIRST_START, STARTS, CONTINUES
    assert codes.dtype == np.int8
    assert codes.tolist() == [first, on, on, start, on, on, first, on, on, start, on, on]
    assert WarmBatches.carry_codes(4, (1, 1)).tolist() == [first] * 4  # (lines of one cell, planes of one line)
    assert WarmBatches.carry_codes(4, (1, 4)).tolist() == [first, start, start, start]
