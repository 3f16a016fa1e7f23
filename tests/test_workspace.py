"""Sweeps: labelled results, agreement with the closed form and the single-pose API, failures, files, workers."""

import contextlib
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import pkm_dhj
from pkm_dhj import paper
from pkm_dhj.analysis import STATUS
from pkm_dhj.grid import Axis
from pkm_dhj.rotations import rotation
from pkm_dhj.solve import PoseState, system
from pkm_dhj.workspace import figures_of_merit, open_sweep, parse_axis, save, sweep, sweep_poses

MODELS = Path(__file__).resolve().parent.parent / "models"
RPS_GRID = ["z=536.4mm:736.4mm:5", "theta=0:40deg:9", "psi=0:360deg:25"]
TRICEPT_GRID = ["x=-500mm:500mm:9", "y=-500mm:500mm:9", "z=1000mm:1200mm:3"]
SMALL_GRID = ["z=0.6", "theta=0:40deg:3", "psi=0:360deg:3"]


@pytest.fixture(scope="module")
def rps():
    return pkm_dhj.load(MODELS / "3rps.urdf")


@pytest.fixture(scope="module")
def tricept():
    return pkm_dhj.load(MODELS / "tricept.urdf")


@pytest.fixture(scope="module")
def rps_sweep(rps):
    return sweep(rps, RPS_GRID)


@pytest.fixture(scope="module")
def tricept_sweep(tricept):
    return sweep(tricept, TRICEPT_GRID)


def test_parse_axis_units_and_counts():
    axis = parse_axis("z=536.4mm:736.4mm:21")
    assert axis.name == "z" and len(axis.values) == 21
    assert axis.values[0] == pytest.approx(0.5364) and axis.values[-1] == pytest.approx(0.7364)
    theta = parse_axis("theta=0:40deg:41")  # the unit of STOP applies to a bare START
    assert theta.values[-1] == pytest.approx(np.radians(40)) and theta.values[1] == pytest.approx(np.radians(1))
    assert np.allclose(parse_axis("psi=0,90deg,180deg").values, np.radians([0, 90, 180]))
    with pytest.raises(pkm_dhj.CoordinateError, match="START:STOP:COUNT"):
        parse_axis("z=1:2")


def test_parse_axis_refuses_a_dropped_stop_and_duplicate_values():
    """COUNT 1 with STOP != START would drop STOP; equal values would label two slices alike."""
    refused = {
        "z=0.6:0.7:1": "one value: write z=0.6",
        "theta=0:40deg:1": "one value: write theta=0",
        "z=0.6:0.6:3": "duplicate values; one value: write z=0.6",
        "z=0.6:0.6000000000000001:3": "duplicate values",
        "psi=0,0,0": "duplicate values (0 is given 3 times)",
        "psi=0,0deg,90deg": "duplicate values (0 and 0deg are equal)",
    }
    for text, expected in refused.items():
        with pytest.raises(pkm_dhj.CoordinateError, match=r"grid '.*': .*") as info:
            parse_axis(text)
        assert str(info.value).startswith(f"grid '{text}': ") and expected in str(info.value), text
    assert parse_axis("z=0.6:0.6:1").values.tolist() == [0.6]  # START = STOP, one value: as z=0.6
    assert parse_axis("z=0.7:0.6:3").values == pytest.approx([0.7, 0.65, 0.6])  # a reversed range stays valid
    assert parse_axis("psi=360deg:0:5").values == pytest.approx(np.radians([360, 270, 180, 90, 0]))


def test_axis_takes_real_sequences_and_refuses_other_values(rps):
    """Lists, tuples and int arrays are float axes; complex, bool, object and text values are refused by name."""
    axes = [Axis("z", [0.6]), Axis("theta", (0, 0.1)), Axis("psi", np.array([0]))]
    assert all(a.values.dtype == np.float64 for a in axes)
    ds = sweep(rps, axes, progress=False)
    assert ds["kappa"].shape == (1, 2, 1) and ds["theta"].values.tolist() == [0.0, 0.1]
    refused = [
        (np.array([0.6 + 0j]), "not complex numbers"),
        ([0.6, 1j], "not complex numbers"),
        (np.array([False, True]), "not booleans"),
        ([True, 0.5], "not booleans"),
        (np.array([0.6], dtype=object), "got Python objects"),
        ([None], "got Python objects"),
        (["600mm"], "got text"),
        ("0.6", "got the text '0.6'"),
        (0.6, "one-dimensional"),
        ([[0.6, 0.7]], "one-dimensional"),
    ]
    for values, expected in refused:
        with pytest.raises(pkm_dhj.CoordinateError, match="grid axis 'theta'") as info:
            Axis("theta", values)
        assert expected in str(info.value), values
    with pytest.raises(pkm_dhj.CoordinateError, match=r"grid axis 'psi' has duplicate values \(0\)"):
        sweep(rps, [Axis("z", [0.6]), Axis("theta", [0.0]), Axis("psi", [0.0, 0.0])], progress=False)


def test_grid_must_cover_the_task_coordinates(rps):
    with pytest.raises(pkm_dhj.CoordinateError, match="z theta psi"):
        sweep(rps, ["z=0.6:0.7:2", "theta=0:0.1:2"])


def test_dataset_is_labelled_in_si(rps_sweep):
    ds = rps_sweep
    assert ds["kappa"].dims == ("z", "theta", "psi")
    assert ds["z"].attrs["units"] == "m" and ds["theta"].attrs["units"] == "rad"
    assert ds["theta"].values[-1] == pytest.approx(np.radians(40))
    assert ds.attrs["rows"] == "$1,20 $2,20 $3,20" and ds.attrs["method"] == "eq12"
    assert ds["status"].attrs["flag_meanings"].split() == list(STATUS)
    assert (ds["status"].values == 0).all()


def test_rps_sweep_matches_the_closed_form(rps_sweep):
    """Every cell against the paper's eq. 12 with eqs. 17-19 (pkm_dhj.paper)."""
    Z, T, P = np.meshgrid(rps_sweep["z"].values, rps_sweep["theta"].values, rps_sweep["psi"].values, indexing="ij")
    _, kappa = paper.rps_dhj(Z.ravel(), T.ravel(), P.ravel())
    np.testing.assert_allclose(rps_sweep["kappa"].values.ravel(), kappa, rtol=1e-12)
    np.testing.assert_allclose(rps_sweep["pose"].sel(pose_coordinate="phi").values, -P, atol=1e-9)


def test_tricept_sweep_matches_single_poses(tricept, tricept_sweep):
    """Every ok cell is the pose ``solve_pose`` gives (both solved to the same closure tolerance, 1e-12 m):
    joints to 1e-11, kappa to 1e-12 relative (a sweep tolerance of 1e-10 m left joints 1e-10 apart)."""
    ds = tricept_sweep
    for i, j, k in zip(*np.nonzero(ds["status"].values == 0)):
        x, y, z = (float(ds[c].values[n]) for c, n in zip("xyz", (i, j, k)))
        conf = pkm_dhj.solve_pose(tricept, x=x, y=y, z=z, check_limits=False)
        assert ds["kappa"].values[i, j, k] == pytest.approx(conf.dexterity().kappa, rel=1e-12)
        np.testing.assert_allclose(ds["joints"].values[i, j, k], conf.theta, rtol=0, atol=1e-11)


def _cold_status(mech, task: dict) -> str:
    """A pose's status from ``solve_pose`` (continuation from q = 0) and ``.dexterity()``."""
    from pkm_dhj.errors import JointLimitError, ModeChangeError, SingularityError, UnreachablePoseError

    try:
        with warnings.catch_warnings():  # (a pose found in another mode is warned of, then refused below)
            warnings.filterwarnings("ignore", ".* only in another working or assembly mode")
            pkm_dhj.solve_pose(mech, **task).dexterity()
    except JointLimitError:  # (before its base class)
        return "joint-limit"
    except UnreachablePoseError:
        return "unreachable"
    except ModeChangeError:
        return "mode-change"
    except SingularityError as error:
        return f"singular-{error.kind}"
    return "ok"


@pytest.mark.parametrize("compiled_path", [True, False], ids=["compiled", "numpy"])
@pytest.mark.parametrize(
    "model, grid",
    [
        # an arm of the Delta folds past its limit on a branch next to the reference one's: predicted from
        # the slice before, the arm followed that branch along a row of cells solved within the limits from q = 0
        ("delta.urdf", ["x=0:0.5:11", "y=-0.2:0.2:9", "z=-0.3"]),
        ("spm.urdf", ["roll=-80deg:80deg:5", "pitch=-80deg:80deg:5", "yaw=-90deg:90deg:4"]),
        # tilted up to a half turn: a warm start reached a constraint singularity at a cell that continuation from
        # q = 0 does not reach
        (
            "3rps.urdf",
            [
                "z=0.5575925796497713:0.7507019918873221:3",
                "psi=-0.2607295316135011:2.6989208223790735:3",
                "theta=1.7780270878997912:3.141592653589793:3",
            ],
        ),
    ],
)
def test_each_cell_has_the_status_of_its_pose_from_q0(model, grid, compiled_path):
    """A warm-started cell that ends past a joint limit, or at a singular pose, has no mode code to check its
    branch by: it is solved again from q = 0, so that every cell's status is the one ``solve_pose`` and
    ``.dexterity()`` give there (on the same path)."""
    from pkm_dhj import compiled

    mech = pkm_dhj.load(MODELS / model)
    with contextlib.nullcontext() if compiled_path else compiled.disabled():
        ds = sweep(mech, grid, progress=False)
        names = [axis.split("=")[0] for axis in grid]
        status = ds["status"].values
        seen = set()
        for idx in np.ndindex(status.shape):
            task = {name: float(ds[name].values[i]) for name, i in zip(names, idx)}
            expected = _cold_status(mech, task)
            assert STATUS[status[idx]] == expected, (idx, task)
            seen.add(expected)
    assert "ok" in seen and len(seen) > 1


@pytest.mark.parametrize("name", ["rps", "tricept"])
def test_stored_joints_and_poses_close_the_loops(name, request, rps, tricept):
    """Recompute the closure residuals from what the file stores: the cells are self-consistent."""
    mech = {"rps": rps, "tricept": tricept}[name]
    ds = request.getfixturevalue(f"{name}_sweep")
    ok = ds["status"].values == 0
    theta, pose = ds["joints"].values[ok], ds["pose"].values[ok]
    state = PoseState(theta, rotation(mech.orientation, pose[:, 3:]), pose[:, :3].copy(), pose[:, 3:].copy())
    residual, _ = system(mech, "inverse").residuals(state)
    assert np.abs(residual).max() < 1e-9


def test_failed_cells_are_nan_and_flagged(rps):
    """Cells outside the leg strokes are flagged joint-limit; their kappa is NaN, never a number."""
    ds = sweep(rps, ["z=0.3:1.2:4", "theta=0:0.3:2", "psi=0:1:2"])
    status = ds["status"].values
    assert (status == STATUS.index("joint-limit")).any() and (status == 0).any()
    assert np.isnan(ds["kappa"].values[status != 0]).all()
    assert np.isfinite(ds["kappa"].values[status == 0]).all()


def test_unreachable_cells(tricept):
    """The Tricept's passive leg is a slider: O' far above the base cannot be reached with the legs' strokes."""
    ds = sweep(tricept, ["x=0:0:1", "y=0:0:1", "z=1.1:3.0:3"])
    assert ds["status"].values[0, 0, 0] == 0
    assert (ds["status"].values[0, 0, 1:] != 0).all()
    assert np.isnan(ds["kappa"].values[0, 0, 1:]).all()


def test_netcdf_round_trip(tmp_path, rps_sweep):
    path = tmp_path / "s.nc"
    save(rps_sweep, path)
    with xr.open_dataset(path) as ds:  # a standard reader opens it
        np.testing.assert_array_equal(ds["kappa"].values, rps_sweep["kappa"].values)
        assert ds["kappa"].dims == ("z", "theta", "psi")
    back = open_sweep(path)
    assert back.attrs["model_name"] == "3rps"
    assert list(back["joint"].values) == list(rps_sweep["joint"].values)


def test_two_workers_give_the_same_result(rps):
    grid = ["z=536.4mm:736.4mm:3", "theta=0:40deg:5", "psi=0:360deg:8"]
    one = sweep(rps, grid)
    two = sweep(rps, grid, workers=2)
    np.testing.assert_allclose(two["kappa"].values, one["kappa"].values, rtol=1e-9)
    np.testing.assert_array_equal(two["status"].values, one["status"].values)


class _Bar:
    """A progress bar that records its updates (the sweep's own bar is made by ``_progress_bar``)."""

    def __init__(self, total):
        self.total, self.updates, self.closed = total, [], False

    def update(self, n):
        self.updates.append(int(n))

    def close(self):
        self.closed = True


def test_the_progress_bar_of_workers_follows_their_batches(rps, monkeypatch):
    """With workers, the bar moves as their batches are solved (a count shared with the worker processes), not
    once per worker's part; the results are the serial sweep's (the workers are slowed down here, by a sleep
    before each batch they solve, so that the bar is read while they work)."""
    import time

    from pkm_dhj import workspace

    grid = ["z=536.4mm:736.4mm:3", "theta=0:40deg:5", "psi=0:360deg:8"]  # 120 poses, 60 a worker
    one = sweep(rps, grid, chunk_size=4, progress=False)
    bars: list[_Bar] = []
    monkeypatch.setattr(workspace, "_progress_bar", lambda total, progress, desc: bars.append(_Bar(total)) or bars[-1])
    monkeypatch.setattr(workspace, "PROGRESS_POLL", 0.02, raising=False)
    solve = workspace._Sweeper._solve

    def slow(self, *args, **kwargs):
        time.sleep(0.05)
        return solve(self, *args, **kwargs)

    monkeypatch.setattr(workspace._Sweeper, "_solve", slow)  # (inherited by the forked workers)
    two = sweep(rps, grid, chunk_size=4, workers=2, progress=True)
    (bar,) = bars
    assert bar.closed and sum(bar.updates) == bar.total == 120
    assert len(bar.updates) > 2, bar.updates  # (once per worker's part: [60, 60])
    np.testing.assert_allclose(two["kappa"].values, one["kappa"].values, rtol=1e-9)
    np.testing.assert_array_equal(two["status"].values, one["status"].values)


def test_workers_are_capped_at_the_last_axis_and_the_cores_with_a_warning(rps, monkeypatch):
    """More workers than values on the split axis: as many as there are values, a warning says so; one value:
    this process; more workers than CPU cores: a warning too (the cores are the process's affinity mask)."""
    from pkm_dhj import engine

    grid = ["z=536.4mm:736.4mm:3", "theta=0:40deg:3", "psi=0:90deg:2"]
    one = sweep(rps, grid)
    with pytest.warns(
        UserWarning, match="5 workers asked for a grid whose last axis, psi, .* has 2 values: starting 2"
    ):
        two = sweep(rps, grid, workers=5)
    xr.testing.assert_allclose(two, one)
    with pytest.warns(UserWarning, match="4 workers asked for .* has 1 value: running in this process"):
        sweep(rps, [*grid[:2], "psi=0"], workers=4)
    monkeypatch.setattr(engine, "cpu_cores", lambda: 1)
    with pytest.warns(UserWarning, match="2 worker processes on 1 CPU core .*: they share them"):
        sweep(rps, grid, workers=2)


@pytest.mark.parametrize(
    "call, error, message",
    [
        (
            lambda m: sweep(m, SMALL_GRID, chunk_size=float("nan")),
            "OptionError",
            "sweep: chunk_size must be a positive",
        ),
        (lambda m: sweep(m, SMALL_GRID, chunk_size=2.5), "OptionError", "chunk_size must be a positive whole .* 2.5"),
        (lambda m: sweep(m, SMALL_GRID, chunk_size=True), "OptionError", "chunk_size must be .*, not True"),
        (lambda m: sweep(m, SMALL_GRID, chunk_size=0), "OptionError", "chunk_size must be .*, not 0"),
        (lambda m: sweep(m, SMALL_GRID, workers=None), "OptionError", "sweep: workers must be a positive whole number"),
        (lambda m: sweep(m, SMALL_GRID, workers=2.7), "OptionError", "workers must be .*, not 2.7"),
        (lambda m: sweep(m, SMALL_GRID, workers="2"), "OptionError", "workers must be .*, not '2'"),
        (lambda m: sweep(m, SMALL_GRID, progress="no"), "OptionError", "progress must be True, False or None"),
        (
            lambda m: sweep(m, [("z", ["600mm"]), ("theta", [0.0]), ("psi", [0.0])]),
            "CoordinateError",
            "grid axis 'z': the values of a .* must be numbers .* not the text '600mm'; .* 'z=600mm'",
        ),
        (lambda m: sweep(m, [("z",), "theta=0", "psi=0"]), "CoordinateError", r"axes\[0\] must be a text"),
        (lambda m: sweep(m, [(3, [0.6]), "theta=0", "psi=0"]), "CoordinateError", r"axes\[0\]: the name .* not 3"),
        (lambda m: sweep(m, "z=0.6"), "CoordinateError", "axes must be a list of grid axes"),
        (
            lambda m: sweep_poses(m, np.zeros((2, 3, 1)) + 0.6),
            "CoordinateError",
            r"poses must be a table of P poses by 3 columns \(z theta psi\) .* shape \(2, 3, 1\)",
        ),
        (lambda m: sweep_poses(m, [[True, False, False]]), "CoordinateError", "poses must be numbers"),
        (lambda m: sweep_poses(m, [[0.6364, 0, 0], [True, 0, 0]]), "CoordinateError", "poses must be numbers"),
        (lambda m: sweep_poses(m, [[0.6364, 0, "0"]]), "CoordinateError", "poses must be numbers"),
        (lambda m: sweep_poses(m, np.array([[0.6364, 0, 1j]])), "CoordinateError", "poses must be numbers"),
        (lambda m: sweep_poses(m, [[0.6, 0, 0], [0.6, 0.1]]), "CoordinateError", "rows are of different lengths"),
        (lambda m: sweep_poses(m, [[0.6, 0.0, 0.0]], chunk_size=2.5), "OptionError", "sweep_poses: chunk_size must"),
        (lambda m: sweep_poses(m, [[0.6, 0.0, 0.0]], progress="no"), "OptionError", "progress must be True"),
    ],
)
def test_sweep_arguments_are_refused_by_name(rps, call, error, message):
    """Arguments of the Python API that are not what they should be: refused naming the argument and what it takes
    (no raw numpy or int() errors, nothing truncated or taken as true)."""
    with pytest.raises(getattr(pkm_dhj, error), match=message):
        call(rps)


def test_sweep_arguments_of_the_right_kinds_are_taken(rps):
    """Whole numbers of numpy's types, bools of numpy's for progress, (name, values) pairs of numbers."""
    grid = [("z", [0.6]), ("theta", np.radians([0.0, 10.0])), ("psi", (0.0, 1.0))]
    ds = sweep(rps, grid, chunk_size=np.int64(3), workers=np.int32(1), progress=np.bool_(False))
    assert ds["kappa"].shape == (1, 2, 2)
    np.testing.assert_allclose(sweep(rps, grid, chunk_size=4)["kappa"].values, ds["kappa"].values, rtol=1e-12)


def test_sweep_poses_list(rps):
    poses = np.array([[0.6364, 0.0, 0.0], [0.6364, 0.3, 2.0], [0.7, 0.6, 4.0]])
    ds = sweep_poses(rps, poses)
    assert ds["kappa"].dims == ("sample",)
    for row, kappa in zip(poses, ds["kappa"].values):
        conf = pkm_dhj.solve_pose(rps, z=row[0], theta=row[1], psi=row[2])
        assert kappa == pytest.approx(conf.dexterity().kappa, rel=1e-9)


def test_figures_of_merit(rps_sweep):
    merit = figures_of_merit(rps_sweep)
    kappa = rps_sweep["kappa"].values
    assert merit["gci"] == pytest.approx(np.mean(1 / kappa))
    assert merit["worst_kappa"] == pytest.approx(kappa.max()) and merit["best_kappa"] == pytest.approx(1.0)
    assert merit["mean_kappa"] == pytest.approx(kappa.mean())


def test_prediction_is_exact_for_polynomials_up_to_its_order(rps):
    """The warm-start prediction of a slice from the last four: a cell with k trailing valid solutions
    extrapolates with the polynomial of order min(k, 4) (degree k - 1), exact on polynomials of that degree;
    a cell whose last solution failed is cold."""
    from pkm_dhj.workspace import _extrapolate

    sys = system(rps, "inverse")
    rng = np.random.default_rng(3)
    n, d = 5, rps.kinematics.ndof
    coefficients = rng.normal(size=(4, n, d))  # theta_k = sum_j c_j k^j (cubic in the slice index k)

    def theta(k: int, degree: int) -> np.ndarray:
        return sum(coefficients[j] * float(k) ** j for j in range(degree + 1))

    for degree in range(4):
        history = []
        for k in range(4):
            state = sys.reference_state(n)
            state.theta = theta(k, degree)
            valid = np.ones(n, bool)
            history.append((state, valid))
        # cell 1: only its last two solutions valid (linear); cell 2: its last one failed (cold)
        history[1][1][1] = False
        history[3][1][2] = False
        guess, cold = _extrapolate(history, sys)
        assert cold.tolist() == [False, False, True, False, False]
        exact = theta(4, degree)
        for cell in (0, 3, 4):  # cubic: exact for every degree up to 3
            np.testing.assert_allclose(guess.theta[cell], exact[cell], rtol=1e-9, atol=1e-9)
        if degree <= 1:  # the linear cell: exact for lines only
            np.testing.assert_allclose(guess.theta[1], exact[1], rtol=1e-9, atol=1e-9)
        else:
            assert not np.allclose(guess.theta[1], exact[1], rtol=1e-6)
        np.testing.assert_array_equal(guess.theta[2], history[3][0].theta[2])  # cold: the last value, unused


@pytest.mark.parametrize("compiled_path", [True, False], ids=["compiled", "numpy"])
def test_no_pose_is_solved_twice_from_q0(rps, monkeypatch, compiled_path):
    """Singular and mode-change cells are solved again from q = 0 only where they were warm-started: a list of poses
    (each solved from q = 0), a third of them singular (theta = 90 deg: the point rows see no motion), is solved from
    q = 0 once per pose; a grid line through them likewise (its cells from q = 0 or walked)."""
    from pkm_dhj import compiled
    from pkm_dhj.solve import PoseSystem

    solved = []
    original = PoseSystem.solve_from_reference

    def counting(self, values, tol=None):
        solved.append(len(values))
        return original(self, values, tol)

    monkeypatch.setattr(PoseSystem, "solve_from_reference", counting)
    poses = np.array([[z, theta, psi] for z in (0.55, 0.65) for theta in (0.3, np.pi / 2, 0.5) for psi in (0.1, 2.0)])
    with contextlib.nullcontext() if compiled_path else compiled.disabled():
        ds = sweep_poses(rps, poses)
    status = ds["status"].values
    assert (status == STATUS.index("singular-points")).sum() == 4 and (status == 0).sum() == 8
    assert sum(solved) == len(poses)


def test_a_sweep_takes_make_specs_options(rps):
    """``sweep(mech, grid, p=...)`` is ``sweep(mech, grid, spec=make_spec(mech, p=...))``; not both at once."""
    from pkm_dhj import make_spec
    from pkm_dhj.errors import OptionError

    grid = ["z=0.6:0.65:2", "theta=0:20deg:3", "psi=0:90deg:2"]
    by_options = sweep(rps, grid, p=0.3, method="eq12")
    by_spec = sweep(rps, grid, spec=make_spec(rps, p=0.3, method="eq12"))
    plain = sweep(rps, grid)
    np.testing.assert_array_equal(by_options["kappa"].values, by_spec["kappa"].values)
    assert not np.allclose(by_options["kappa"].values[:, 1:], plain["kappa"].values[:, 1:])  # (p matters off theta 0)
    listed = sweep_poses(rps, np.array([[0.6, 0.2, 0.5]]), p=0.3, method="eq12")
    assert listed["kappa"].values[0] == pytest.approx(
        pkm_dhj.solve_pose(rps, z=0.6, theta=0.2, psi=0.5).dexterity(p=0.3).kappa
    )
    with pytest.raises(OptionError, match="either spec or make_spec's options"):
        sweep(rps, grid, spec=make_spec(rps), p=0.3)


@pytest.mark.parametrize("compiled_path", [True, False], ids=["compiled", "numpy"])
def test_grid_angles_beyond_a_turn_are_the_orientation_less_whole_turns(compiled_path):
    """yaw = +-400 deg is the orientation of +-40 deg: the same status and kappa (as solve_pose, which reduces it),
    the grid keeping its values as labels."""
    from pkm_dhj import compiled

    mech = pkm_dhj.load(MODELS / "3rrr.urdf")
    with contextlib.nullcontext() if compiled_path else compiled.disabled():
        ds = sweep(mech, ["x=-0.1:0.1:5", "y=-0.1:0.1:5", "yaw=-400deg,-40deg,40deg,400deg"], progress=False)
        for a, b in ((0, 1), (3, 2)):  # -400 with -40, 400 with 40
            np.testing.assert_array_equal(ds["status"].values[..., a], ds["status"].values[..., b])
            np.testing.assert_allclose(ds["kappa"].values[..., a], ds["kappa"].values[..., b], rtol=1e-9)
        assert (ds["status"].values == 0).any()
        np.testing.assert_allclose(np.degrees(ds["yaw"].values), [-400.0, -40.0, 40.0, 400.0])
        for i, j in ((0, 0), (2, 3), (4, 1)):
            cell = {"x": float(ds["x"][i]), "y": float(ds["y"][j]), "yaw": np.radians(-400.0)}
            assert STATUS[ds["status"].values[i, j, 0]] == _cold_status(mech, cell), cell


def test_the_stored_pose_angles_are_those_of_a_single_pose():
    """psi = 420 deg is solved as 60 deg; its parasitic phi is stored as the single pose gives it (not a turn off,
    as the warm start from the psi = 300 deg cells would carry it)."""
    mech = pkm_dhj.load(MODELS / "3rps.urdf")
    ds = sweep(mech, ["psi=300deg:420deg:3", "z=0.55:0.65:3", "theta=0.1:0.4:3"], progress=False)
    ok = ds["status"].values == 0
    assert ok.all()
    pose = ds["pose"].values
    assert np.abs(pose[..., 3:]).max() <= 2 * np.pi  # (within a turn: as given)
    for j in range(3):
        for k in range(3):
            cell = {"psi": np.radians(420.0), "z": float(ds["z"][j]), "theta": float(ds["theta"][k])}
            single = pkm_dhj.solve_pose(mech, **cell).coordinates
            np.testing.assert_allclose(pose[2, j, k, 3:], [single[n] for n in mech.pose_coordinates[3:]], atol=1e-9)


def test_an_error_in_a_worker_is_the_sweeps(rps, monkeypatch):
    """A worker process that raises: the sweep raises the same error in this process (one that does not survive
    pickling, as an error of its text), and no worker is left running."""
    import multiprocessing

    from pkm_dhj import workspace
    from pkm_dhj.errors import JointLimitError, ModelError

    grid = ["z=0.6:0.65:2", "theta=0", "psi=0:10deg:4"]

    def fails(job):
        raise ModelError("a part that cannot be loaded", "elsewhere.urdf")

    monkeypatch.setattr(workspace, "_run_block", fails)  # (inherited by the forked workers)
    with pytest.raises(ModelError, match=r"^elsewhere.urdf: a part that cannot be loaded$"):
        sweep(rps, grid, workers=2, progress=False)

    def fails_unpicklable(job):
        raise JointLimitError("leg1_P at 0.5 m is outside its limits", "leg1_P", 0.5, -0.4, 0.4)

    monkeypatch.setattr(workspace, "_run_block", fails_unpicklable)
    with pytest.raises(pkm_dhj.PkmError, match=r"^leg1_P at 0.5 m is outside its limits; pass check_limits"):
        sweep(rps, grid, workers=2, progress=False)
    assert multiprocessing.active_children() == []
