"""One pose at a time (``solve_pose``, ``solve_forward``, ``.dexterity()``) against the batched path.

A single pose goes through glue of its own (no copies of one-pose states, the
pose text formatted only for an error message, the joint-limit margins computed
once); its results must be those of the same pose solved and evaluated in a
batch: every attribute of the solve result (values, dtypes, shapes, types), the
configuration, J_pa, kappa and the status, on the compiled and the numpy path.
The helpers (limit violations, continuation steps, batch take/put/concatenate)
are held to plain restatements.
"""

from __future__ import annotations

import dataclasses
import math
import re
from contextlib import nullcontext
from pathlib import Path

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj import compiled
from pkm_dhj.analysis import evaluate, make_spec, reference_mode
from pkm_dhj.batch import Batch, field_names
from pkm_dhj.configuration import Configuration
from pkm_dhj.poses import PoseState, SolveResult
from pkm_dhj.solve import MAX_CONTINUATION_STEPS, chord_steps, continuation_step_counts, continuation_steps

PATHS = ["compiled", "numpy"]
NAMES = ("3rps", "tricept", "3rrr", "delta", "spm")  # eq. 12 and eq. 14, limbs and graph, floating and tree


def _path(which: str):
    if which == "compiled" and not compiled.available():
        pytest.skip("numba is not installed")
    return compiled.disabled() if which == "numpy" else nullcontext()


def _poses(mech, n: int, seed: int, spread: float = 0.05) -> list[dict[str, float]]:
    """Task coordinates near the reference configuration's."""
    base = Configuration(mech, mech.reference).task_coordinates
    rng = np.random.default_rng(seed)
    return [
        {k: v + spread * rng.normal() * (mech.length_scale if k in "xyz" else 1.0) for k, v in base.items()}
        for _ in range(n)
    ]


def _same(a, b, path: str, exact: bool) -> None:
    """``a`` and ``b`` are the same value: type, dtype, shape and entries (to rounding unless ``exact``)."""
    assert type(a) is type(b), f"{path}: {type(a)} != {type(b)}"
    if isinstance(a, Batch):
        for name in field_names(type(a)):
            _same(getattr(a, name), getattr(b, name), f"{path}.{name}", exact)
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, f"{path}: {a.dtype}{a.shape} != {b.dtype}{b.shape}"
        if a.dtype == object or a.dtype.kind in "biu" or exact:
            assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), f"{path}: {a} != {b}"
        else:
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12, err_msg=path)
    elif isinstance(a, tuple):
        assert len(a) == len(b), path
        for k, (x, y) in enumerate(zip(a, b)):
            _same(x, y, f"{path}[{k}]", exact)
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


@pytest.mark.parametrize("which", PATHS)
@pytest.mark.parametrize("name", NAMES)
def test_a_cold_single_pose_is_the_batched_pose(mechanisms, name, which):
    """``solve_pose`` from q = 0 and ``.dexterity()`` == the pose solved twice in one batch, and evaluated there."""
    mech = mechanisms[name]
    sys_ = mech.system("inverse")
    spec = make_spec(mech)
    exact = which == "compiled"  # the kernels solve each pose on its own; numpy's batched algebra may round apart
    with _path(which):
        for task in _poses(mech, 4, seed=len(name)):
            conf = pkm_dhj.solve_pose(mech, **task)
            values = np.array([[task[c] for c in mech.task]] * 2)  # the same continuation steps as the single pose
            batched = sys_.solve_from_reference(values)
            _same(conf._result, batched.take(slice(0, 1)), f"{name} result", exact)
            assert isinstance(conf._result, SolveResult) and isinstance(conf._result.state, PoseState)
            _same(conf.theta, batched.state.theta[0], "theta", exact)
            _same(conf.R_world_platform, batched.state.R[0], "R", exact)
            _same(conf.p_world_Oprime, batched.state.p[0], "p", exact)
            assert not conf.theta.flags.writeable and conf.from_reference
            assert conf.residual == pytest.approx(float(batched.residual[0]), abs=1e-15)
            batch = evaluate(mech, spec, batched, check_limits=False, reference_mode=reference_mode(mech, spec))
            if batch.code[0] != 0:
                with pytest.raises(pkm_dhj.PkmError):
                    conf.dexterity()
                continue
            d = conf.dexterity()
            _same(d.J_pa, batch.J_pa[0], "J_pa", exact)
            _same(d.singular_values, batch.singular_values[0], "singular values", exact)
            assert type(d.kappa) is float and d.kappa == pytest.approx(float(batch.kappa[0]), rel=1e-12)
            assert d.spec is spec and d.rows == spec.rows and d.method == spec.method
            # the configuration's own result is left as it was
            _same(conf._result, batched.take(slice(0, 1)), f"{name} result after dexterity", exact)


@pytest.mark.parametrize("which", PATHS)
@pytest.mark.parametrize("name", ("3rps", "delta"))
def test_cold_poses_of_a_batch_take_their_own_steps(mechanisms, name, which):
    """``solve_from_reference`` of poses at different distances from q = 0: each in the continuation steps its
    own target change needs (``continuation_step_counts``), so each is the pose solved alone, in the batch's
    order, whatever the other poses of the batch: to the bit on the compiled path (every Newton decision is a
    pose's own), to rounding on numpy's batched algebra."""
    mech = mechanisms[name]
    sys_ = mech.system("inverse")
    coordinate, offsets = {"3rps": ("psi", [0.05, 0.6, 1.2, 2.5, -0.7]), "delta": ("x", [0.01, 0.06, -0.08])}[name]
    tasks = _poses(mech, len(offsets), seed=3, spread=0.01)
    for task, offset in zip(tasks, offsets):
        task[coordinate] += offset
    values = np.array([[task[c] for c in mech.task] for task in tasks])
    counts = continuation_step_counts(values - sys_.reference_values(), sys_.continuation_scale)
    assert len(set(counts.tolist())) >= 2, counts  # (the test needs poses of different step counts)
    with _path(which):
        batched = sys_.solve_from_reference(values)
        assert batched.converged.all()
        for k in range(len(tasks)):
            alone = sys_.solve_from_reference(values[k : k + 1])
            alone.iterations = batched.iterations  # (the batch's count: its largest)
            one = batched.take(slice(k, k + 1))
            if name == "3rps" or which == "compiled":
                _same(one, alone, f"{name} pose {k}", which == "compiled")
            else:  # (the residuals at rounding: which closure holds the largest is arbitrary)
                _same(one.state, alone.state, f"{name} pose {k}", False)
                assert one.converged[0] and alone.converged[0]


@pytest.mark.parametrize("which", PATHS)
@pytest.mark.parametrize("name", ("3rps", "delta", "tricept"))
def test_newton_decides_pose_by_pose(mechanisms, name, which):
    """``PoseSystem.solve`` of poses started at different distances from their solutions (a few iterations to
    many, chord steps after a quadratic fall at some, new Jacobians at others): each is the pose solved alone,
    to the bit on the compiled path, to rounding on numpy's, with the same convergence and iteration count
    (the batch's count is its largest)."""
    mech = mechanisms[name]
    sys_ = mech.system("inverse")
    tasks = _poses(mech, 4, seed=11, spread=0.02)
    values = np.array([[task[c] for c in mech.task] for task in tasks])
    with _path(which):
        solved = sys_.solve_from_reference(values)
        assert solved.converged.all()
        start = solved.state.take(slice(None))
        rng = np.random.default_rng(5)
        scales = np.array([1e-7, 1e-4, 3e-3, 3e-2])[:, None] * sys_.clamp[None, : len(sys_.free_dofs)]
        start.theta[:, sys_.free_dofs] += scales * rng.normal(size=scales.shape)
        batched = sys_.solve(start.take(slice(None)))
        assert batched.converged.all()
        counts = []
        for k in range(len(tasks)):
            alone = sys_.solve(start.take(slice(k, k + 1)))
            counts.append(alone.iterations)
            alone.iterations = batched.iterations
            _same(batched.take(slice(k, k + 1)).state, alone.state, f"{name} pose {k}", which == "compiled")
            assert alone.converged[0]
        assert batched.iterations == max(counts) and len(set(counts)) >= 2, counts


def test_the_chord_step_rule():
    """A chord step where a pose's residual fell below 1e-3 of the last and is below the bound; none before a
    first step."""
    err = np.array([1e-9, 1e-9, 1e-5, np.nan, 2e-7])
    previous = np.array([1e-5, 1e-7, 1e-1, 1.0, 1e-3])
    np.testing.assert_array_equal(chord_steps(err, previous, 1e-6), [True, False, False, False, True])
    np.testing.assert_array_equal(chord_steps(err, previous, 1e-7), [True, False, False, False, False])
    assert not chord_steps(err, None, 1e-6).any()


@pytest.mark.parametrize("which", PATHS)
@pytest.mark.parametrize("name", ("3rps", "delta"))
def test_a_warm_start_is_newton_from_the_given_configuration(mechanisms, name, which):
    """``solve_pose(start=conf)`` == ``PoseSystem.solve`` from conf's pose with the new targets, in a batch of two."""
    mech = mechanisms[name]
    sys_ = mech.system("inverse")
    with _path(which):
        for task in _poses(mech, 3, seed=7):
            conf = pkm_dhj.solve_pose(mech, **task)
            near = {k: v + 1e-3 for k, v in task.items()}
            warm = pkm_dhj.solve_pose(mech, start=conf, **near)
            assert not warm.from_reference
            one = conf._one().state
            state = PoseState.concatenate([one, one])
            sys_.set_targets(state, np.array([[near[c] for c in mech.task]] * 2))
            batched = sys_.solve(state)
            _same(warm._result, batched.take(slice(0, 1)), f"{name} warm", which == "compiled")
            batch = evaluate(mech, make_spec(mech), batched, check_limits=False)  # no mode check from a start
            if batch.code[0] == 0:
                d = warm.dexterity()
                _same(d.J_pa, batch.J_pa[0], "warm J_pa", which == "compiled")
                assert d.kappa == pytest.approx(float(batch.kappa[0]), rel=1e-12)


@pytest.mark.parametrize("which", PATHS)
def test_a_forward_single_pose_is_the_batched_pose(mechanisms, which):
    mech = mechanisms["3rps"]
    sys_ = mech.system("forward")
    with _path(which):
        conf = pkm_dhj.solve_pose(mech, z=0.62, theta=0.2, psi=0.7)
        actuators = {k: v + 1e-3 for k, v in conf.actuators.items()}
        fwd = pkm_dhj.solve_forward(mech, **actuators)
        assert not fwd.from_reference
        batched = sys_.solve_from_reference(np.array([[actuators[n] for n in mech.actuator_names]] * 2))
        _same(fwd._result, batched.take(slice(0, 1)), "forward", which == "compiled")


def test_messages_name_the_pose(mechanisms):
    """The pose text of the errors (formatted only when one is raised) is as given, to six digits, SI units named."""
    mech = mechanisms["3rps"]
    named = re.escape(mech.label)  # (every message names the model and its file)
    with pytest.raises(
        pkm_dhj.JointLimitError, match=rf"^{named}: z=2\.5 m, theta=0\.1 rad, psi=0\.2 rad puts joint 'leg1_P' at "
    ):
        pkm_dhj.solve_pose(mech, z=2.5, theta=0.1, psi=0.2)
    with pytest.raises(
        pkm_dhj.UnreachablePoseError,
        match=rf"^{re.escape(mechanisms['delta'].label)}: cannot reach x=2 m, y=1e-07 m, z=-0\.512346 m: ",
    ):
        pkm_dhj.solve_pose(mechanisms["delta"], check_limits=False, x=2.0, y=1e-7, z=-0.5123456789)
    with pytest.raises(pkm_dhj.CoordinateError, match="not task coordinates: foo"):
        pkm_dhj.solve_pose(mech, z=0.6, theta=0.1, psi=0.2, foo=1.0)
    with pytest.raises(pkm_dhj.CoordinateError, match="missing psi"):
        pkm_dhj.solve_pose(mech, z=0.6, theta=0.1)
    with pytest.raises(
        pkm_dhj.JointLimitError,
        match=rf"^{named}: actuator value leg1_P=0\.9 m is outside the joint's URDF limits \[-0\.4, 0\.4\] m",
    ):
        pkm_dhj.solve_forward(mech, **{n: 0.9 for n in mech.actuator_names})


def _limit_oracle(theta: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> list[int]:
    """The first joint outside [lower - margin, upper + margin] of each pose (margin 1e-9 of the range), or -1."""
    out = []
    for row in theta:
        first = -1
        for d, value in enumerate(row):
            margin = 1e-9 * max(1.0, abs(upper[d] - lower[d]))
            margin = margin if math.isfinite(margin) else 0.0
            if value < lower[d] - margin or value > upper[d] + margin:
                first = d
                break
        out.append(first)
    return out


@pytest.mark.parametrize("name", ("3rps", "delta", "stewart"))
def test_limit_violations(mechanisms, name):
    sys_ = mechanisms[name].system("inverse")
    lower, upper = sys_.limits
    rng = np.random.default_rng(3)
    finite = np.where(np.isfinite(lower), lower, -1.0), np.where(np.isfinite(upper), upper, 1.0)
    for n in (1, 2, 5):
        for spread in (0.0, 0.5, 2.0):
            theta = rng.uniform(finite[0] - spread, finite[1] + spread, (n, len(lower)))
            got = sys_.limit_violations(theta)
            assert got.dtype == np.intp and got.shape == (n,)
            assert got.tolist() == _limit_oracle(theta, lower, upper)
    edge = np.where(np.isfinite(upper), upper + 0.5e-9 * np.maximum(1.0, upper - lower), 0.0)[None]
    assert sys_.limit_violations(edge).tolist() == [-1]  # within the margin


def test_continuation_steps():
    scale = np.array([0.1, np.radians(30.0), np.radians(30.0)])
    for delta, expected in (
        (np.zeros((1, 3)), 1),
        (np.array([[0.1, 0.0, 0.0]]), 1),
        (np.array([[0.1000001, 0.0, 0.0]]), 2),
        (np.array([[0.0, -np.radians(95.0), 0.0], [0.05, 0.0, 0.0]]), 4),
        (np.array([[1e9, 0.0, 0.0]]), MAX_CONTINUATION_STEPS),
        (np.array([[np.nan, 0.0, 0.0]]), 1),
        (np.array([[0.5, np.nan, 0.0]]), 1),
        (np.array([[np.inf, 0.0, 0.0]]), 1),
        (np.zeros((0, 3)), 1),
    ):
        steps = continuation_steps(delta, scale)
        assert type(steps) is int and steps == expected, (delta, steps)
        if len(delta) == 1:  # the one-pose shortcut == the rows of a batch
            both = continuation_step_counts(np.concatenate([delta, np.zeros((1, 3))]), scale)
            assert both.tolist() == [expected, 1], (delta, both)


@pytest.mark.parametrize("which", PATHS)
def test_continuation_leaves_the_given_state(mechanisms, which):
    """``continue_from`` solves a copy: the caller's starting poses are not modified."""
    mech = mechanisms["3rps"]
    sys_ = mech.system("inverse")
    with _path(which):
        state = sys_.reference_state(2)
        before = state.take(slice(None))
        start = np.repeat(sys_.reference_values(), 2, 0)
        result = sys_.continue_from(state, start, np.array([[0.6, 0.1, 0.3], [0.62, 0.2, 0.5]]))
        assert result.converged.all() and result.state is not state
        _same(state, before, "starting state", True)
        one = sys_.reference_state(1)
        _same(one, mech.reference.state.take(slice(None)), "reference state", True)
        assert one.theta is not mech.reference.state.theta


@pytest.mark.parametrize("which", PATHS)
def test_continuation_from_one_start_row_and_of_no_pose(mechanisms, which):
    """``continue_from`` with one start row for every pose == the row repeated (each pose moved to its own
    target, in its own step count); ``solve_from_reference`` of no pose is an empty result."""
    mech = mechanisms["3rps"]
    sys_ = mech.system("inverse")
    targets = np.array([[0.6, 0.1, 0.3], [0.62, 0.2, 2.5], [0.65, 0.05, 1.2]])  # (different step counts)
    with _path(which):
        state = sys_.reference_state(3)
        one_row = sys_.continue_from(state, sys_.reference_values(), targets)
        repeated = sys_.continue_from(state, np.repeat(sys_.reference_values(), 3, 0), targets)
        assert one_row.converged.all()
        _same(one_row, repeated, "one start row", True)
        np.testing.assert_allclose(one_row.state.p[:, 2], targets[:, 0], atol=1e-12)
        empty = sys_.solve_from_reference(targets[:0])
        assert len(empty) == 0 and empty.state.theta.shape == (0, mech.kinematics.ndof)


def test_batch_take_put_concatenate(mechanisms):
    """Batches are taken, put and concatenated field by field (nested batches, None and counts carried)."""
    ref = mechanisms["3rps"].reference
    assert field_names(SolveResult) == tuple(f.name for f in dataclasses.fields(SolveResult))
    both = SolveResult.concatenate([ref, ref])
    assert len(both) == 2 and both.iterations == ref.iterations
    _same(both.take(slice(0, 1)), ref, "first of two", True)
    for name in field_names(PoseState):
        assert np.array_equal(getattr(both.state, name), np.concatenate([getattr(ref.state, name)] * 2))
    for idx in (slice(1, 2), np.array([1]), np.array([False, True])):
        part = both.take(idx)
        assert type(part) is SolveResult and len(part) == 1
        _same(part, ref, f"take {idx}", True)
        assert part.state.theta is not both.state.theta
    target = both.take(slice(None))
    target.state.theta[:] = 7.0
    target.put(np.array([0]), ref)
    assert np.array_equal(target.state.theta[0], ref.state.theta[0]) and (target.state.theta[1] == 7.0).all()
    assert len(PoseState(np.zeros((3, 2)), np.zeros((3, 3, 3)), np.zeros((3, 3)), np.zeros((3, 3)))) == 3


def test_the_convergence_rule():
    """``solve.converged``: below refine x tol at once; below tol (or the CAD stall tolerance) once a step no
    longer halves the residual; below tol at the last iteration; refine = 1 is the plain test."""
    from pkm_dhj.solve import converged

    err = np.array([5e-15, 5e-13, 5e-13, 2e-12, 2e-12, np.nan])
    before = np.array([1e-8, 6e-13, 1e-8, 3e-12, 3e-12, 1e-3])
    assert converged(err, None, 1e-12, 0.0, 0.01, False).tolist() == [True] + [False] * 5
    assert converged(err, before, 1e-12, 0.0, 0.01, False).tolist() == [True, True, False, False, False, False]
    assert converged(err, before, 1e-12, 0.0, 0.01, True).tolist() == [True, True, True, False, False, False]
    assert converged(err, before, 1e-12, 1e-11, 0.01, False).tolist() == [True, True, False, True, True, False]
    assert converged(err, before, 1e-12, 0.0, 1.0, False).tolist() == [True, True, True, False, False, False]


@pytest.mark.parametrize("which", ["compiled", "numpy"])
def test_newton_goes_on_below_the_tolerance(mechanisms, which):
    """Poses solved to the refined residual: kappa of a sweep of the 3-RRR (its kappa the most sensitive to the
    residual of the bundled models: 5e-11 off at a residual just below the tolerance) equals that of the same
    sweep solved to a hundredth of the tolerance, to 1e-12; and a model whose closures hold only to ~2e-13 (the
    spherical manipulator) is still solved, its residuals accepted where Newton stalls."""
    from pkm_dhj.grid import parse_axis
    from pkm_dhj.workspace import _Sweeper

    for name, grid in (
        ("3rrr", ["x=-0.2:0.2:7", "y=-0.2:0.2:7", "yaw=0:40deg:3"]),
        ("spm", ["roll=-1.2:1.2:6", "pitch=-1.2:1.2:6", "yaw=-1:1:3"]),
    ):
        mech = mechanisms[name]
        axes = [parse_axis(a) for a in grid]
        tol = 1e-12 * max(1.0, mech.length_scale)
        with compiled.disabled() if which == "numpy" else nullcontext():
            default = _Sweeper(mech, make_spec(mech), axes, None, None)
            default.run()
            fine = _Sweeper(mech, make_spec(mech), axes, None, None, tol=tol / 100)
            fine.run()
        ok = default.status == 0
        assert ok.sum() >= 30 and (default.residual[ok] < tol).all(), name
        if name == "3rrr":
            assert np.array_equal(default.status, fine.status)
            rel = np.abs(default.kappa[ok] - fine.kappa[ok]) / fine.kappa[ok]
            assert rel.max() < 1e-12, rel.max()
        else:
            assert np.median(default.residual[ok]) > tol / 100  # (the floor this case is about)


@pytest.mark.parametrize("which", ["compiled", "numpy"])
def test_a_stiff_pose_system_is_solved_to_the_last_digits(which):
    """A 6-RSS whose pose system is ill-conditioned at some cells (condition ~500): a residual of 1e-14 left
    the joints 4e-12 rad and kappa 1.6e-10 relative off there; Newton going on to 1e-15 leaves every ok cell
    of a sweep within 1e-12 of the single pose solved at it (cells sampled, the stiffest among them)."""
    from pkm_dhj.workspace import sweep

    mech = pkm_dhj.load(Path(__file__).parent / "data" / "rss6_hexa.urdf")
    grid = ["x=-60mm:60mm:7", "y=-60mm:60mm:7", "z=300mm:420mm:7", "roll=-0.1:0.1:3", "pitch=0", "yaw=-0.2:0.2:3"]
    with _path(which):
        ds = sweep(mech, grid, progress=False)
        kappa = ds["kappa"].values
        names = list(ds["kappa"].dims)
        ok = np.argwhere(np.isfinite(kappa))
        assert len(ok) > 1000
        stiff = ok[np.argsort(kappa[tuple(ok.T)])[-5:]]  # (the largest kappa: the ill-conditioned cells)
        for cell in [*stiff, *ok[::97]]:
            pose = {n: float(ds[n].values[i]) for n, i in zip(names, cell)}
            single = pkm_dhj.solve_pose(mech, **pose).dexterity().kappa
            assert single == pytest.approx(kappa[tuple(cell)], rel=1e-12), pose


def test_coordinates_and_actuators_may_be_texts_with_units(mechanisms):
    """solve_pose and solve_forward take the command line's texts with units ("636.4mm", "20deg"), as load's
    arguments and dexterity's p do: the same configuration as the numbers [SI]; a unit of the other kind, or a
    text that is no value, is refused naming the coordinate."""
    import math

    mech = mechanisms["3rps"]
    texts = pkm_dhj.solve_pose(mech, z="636.4mm", theta="20deg", psi=" 30deg ")
    numbers = pkm_dhj.solve_pose(mech, z=0.6364, theta=math.radians(20), psi=math.radians(30))
    np.testing.assert_allclose(texts.theta, numbers.theta, rtol=0, atol=1e-15)
    assert texts.dexterity().kappa == numbers.dexterity().kappa
    forward = pkm_dhj.solve_forward(mech, leg1_P="10mm", leg2_P=0, leg3_P="0mm")
    np.testing.assert_allclose(forward.theta, pkm_dhj.solve_forward(mech, leg1_P=0.01, leg2_P=0, leg3_P=0).theta)
    with pytest.raises(pkm_dhj.CoordinateError, match=r"pose z=636.4deg: z is a length \(m, mm, cm\)"):
        pkm_dhj.solve_pose(mech, z="636.4deg", theta=0, psi=0)
    with pytest.raises(pkm_dhj.CoordinateError, match=r"pose z: cannot read 'abc'"):
        pkm_dhj.solve_pose(mech, z="abc", theta=0, psi=0)
    with pytest.raises(pkm_dhj.CoordinateError, match=r"leg1_P=5deg: leg1_P is a length"):
        pkm_dhj.solve_forward(mech, leg1_P="5deg", leg2_P=0, leg3_P=0)
