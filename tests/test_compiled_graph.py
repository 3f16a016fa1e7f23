"""The compiled J from the loop equations (``derivation="graph"``, :mod:`pkm_dhj.compiled.loops`) against numpy.

The oracle is the numpy path (``graph.loop_jacobian`` then ``analysis.evaluate``):
the same solved poses go through both, and kappa, J_pa, the singular values,
statuses, reasons and modes must agree (values to 1e-12).  J_c's basis is not
unique; J_pa and everything reported are, so those are compared.  Covered: the
Delta (floating platform, idle spins) on the benchmark grid and past its
workspace, every bundled model of serial limbs through the graph derivation
(tree platforms, planar loops with more closure rows than rates), single poses,
and the fallback with ``PKM_DHJ_COMPILED=0``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj import compiled
from pkm_dhj.analysis import STATUS, evaluate, make_spec
from pkm_dhj.workspace import sweep

pytestmark = pytest.mark.skipif(not compiled.available(), reason="numba is not installed")

MODELS = Path(__file__).resolve().parent.parent / "models"
BENCH_GRID = ["x=-100mm:100mm:21", "y=-100mm:100mm:21", "z=-520mm:-440mm:21"]  # scripts/bench_sweep.py
# task ranges past each workspace (unreachable, stretched and folded cells), in task order
RANGES = {
    "delta": [(-0.4, 0.4), (-0.4, 0.4), (-0.75, -0.25)],
    "3rps": [(0.45, 0.85), (0.0, 1.05), (0.0, 6.28)],
    "3rps_tree": [(0.45, 0.85), (0.0, 1.05), (0.0, 6.28)],
    "3prs": [(0.35, 0.65), (0.0, 0.87), (0.0, 6.28)],
    "3rrr": [(-0.2, 0.2), (-0.2, 0.2), (0.0, 0.7)],
    "spm": [(-1.2, 1.2), (-1.2, 1.2), (-1.0, 1.0)],
    "tricept": [(-0.8, 0.8), (-0.8, 0.8), (0.9, 1.3)],
    "stewart": [(-0.3, 0.3), (-0.1, 0.1), (0.4, 0.8), (-0.5, 0.5), (-0.2, 0.2), (-0.8, 0.8)],
}


@pytest.fixture(scope="module")
def delta():
    return pkm_dhj.load(MODELS / "delta.urdf")


def _close(a: np.ndarray, b: np.ndarray, what: str, rel: float = 1e-12) -> None:
    assert np.array_equal(np.isnan(a), np.isnan(b)), f"{what}: NaN at different places"
    ok = ~np.isnan(a)
    if ok.any():
        scale = np.maximum(1.0, np.abs(b[ok]))
        worst = float((np.abs(a[ok] - b[ok]) / scale).max())
        assert worst <= rel, f"{what}: compiled and numpy differ by {worst:.3g} (relative)"


def _random_poses(mech, ranges, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(lo, hi, n) for lo, hi in ranges])


def _both(mech, solved, derivation="graph", reference_mode=None):
    fast = evaluate(mech, make_spec(mech), solved, derivation=derivation, reference_mode=reference_mode)
    with compiled.disabled():
        slow = evaluate(mech, make_spec(mech), solved, derivation=derivation, reference_mode=reference_mode)
    return fast, slow


def _agree(fast, slow, what: str) -> None:
    differ = fast.code != slow.code
    assert not differ.any(), (what, [STATUS[c] for c in fast.code[differ]], [STATUS[c] for c in slow.code[differ]])
    assert fast.reasons == slow.reasons, what
    assert np.array_equal(fast.mode, slow.mode), what
    _close(fast.kappa, slow.kappa, f"{what} kappa")
    _close(fast.J_pa, slow.J_pa, f"{what} J_pa")
    _close(fast.singular_values, slow.singular_values, f"{what} singular values")


def test_the_kernel_is_warmed_up():
    from pkm_dhj.compiled import loops, warmup

    assert loops.evaluate_graph in warmup.kernels()
    assert "loops" in warmup.MODULES and "svd" in warmup.MODULES


def test_delta_benchmark_sweep_agrees(delta):
    """The benchmark's Delta grid: every status, kappa and singular value as on the numpy path."""
    fast = sweep(delta, BENCH_GRID, progress=False)
    with compiled.disabled():
        slow = sweep(delta, BENCH_GRID, progress=False)
    assert np.array_equal(fast["status"].values, slow["status"].values)
    assert (fast["status"].values == 0).all()
    for variable in ("kappa", "singular_values"):
        _close(fast[variable].values, slow[variable].values, f"delta {variable}")


def test_delta_past_its_workspace_agrees(delta):
    """Random poses reaching unreachable and singular cells, with and without the reference mode check."""
    solved = delta.system("inverse").solve_from_reference(_random_poses(delta, RANGES["delta"], 300, seed=7))
    assert (~solved.converged).any() and solved.converged.any()
    from pkm_dhj.analysis import reference_mode

    for mode in (None, reference_mode(delta, make_spec(delta), "graph")):
        fast, slow = _both(delta, solved, reference_mode=mode)
        _agree(fast, slow, f"delta (reference mode {mode})")


def test_delta_sweep_with_singular_cells_agrees(delta):
    """A sweep past the workspace (mode changes and singularities included): statuses cell for cell."""
    grid = ["x=-0.4:0.4:5", "y=-0.4:0.4:5", "z=-0.75:-0.25:5"]
    fast = sweep(delta, grid, progress=False)
    with compiled.disabled():
        slow = sweep(delta, grid, progress=False)
    assert np.array_equal(fast["status"].values, slow["status"].values)
    assert len(set(fast["status"].values.ravel())) > 1
    _close(fast["kappa"].values, slow["kappa"].values, "delta kappa")


@pytest.mark.parametrize("name", sorted(set(RANGES) - {"delta"}))
def test_limbs_models_through_the_graph_agree(name):
    """Models of serial limbs evaluated with derivation="graph" (floating and tree platforms, planar loops)."""
    mech = pkm_dhj.load(MODELS / f"{name}.urdf")
    assert mech.topology == "limbs"
    solved = mech.system("inverse").solve_from_reference(_random_poses(mech, RANGES[name], 40, seed=11))
    fast, slow = _both(mech, solved)
    _agree(fast, slow, name)
    assert (fast.code == 0).any(), name
    # and the graph J gives the limbs' J_pa (METHOD.md sec. 7), on the compiled path too
    limbs = evaluate(mech, make_spec(mech), solved, derivation="limbs")
    both = (fast.code == 0) & (limbs.code == 0)
    _close(fast.kappa[both], limbs.kappa[both], f"{name} graph vs limbs kappa", rel=1e-9)


def test_single_poses_agree(delta):
    rng = np.random.default_rng(3)
    for x, y, z in zip(rng.uniform(-0.1, 0.1, 5), rng.uniform(-0.1, 0.1, 5), rng.uniform(-0.52, -0.44, 5)):
        outcomes = []
        for use in (True, False):
            compiled.set_enabled(use)
            try:
                d = pkm_dhj.solve_pose(delta, x=float(x), y=float(y), z=float(z)).dexterity()
                outcomes.append((d.kappa, d.J_pa))
            finally:
                compiled.set_enabled(None)
        (k1, J1), (k2, J2) = outcomes
        assert k1 == pytest.approx(k2, rel=1e-12)
        _close(J1, J2, "delta single pose J_pa")


def test_five_bar_graph_derivation_agrees():
    """The warm-up's five-bar (tree platform, a revolute closure: more closure rows than rates)."""
    from pkm_dhj.compiled.warmup import FIVE_BAR

    mech = pkm_dhj.loads(FIVE_BAR, source="five_bar")
    solved = mech.system("inverse").solve_from_reference(np.array([[0.01, 0.31], [0.05, 0.25], [0.0, 0.4], [0.3, 0.1]]))
    fast, slow = _both(mech, solved)
    _agree(fast, slow, "five-bar")
    assert (fast.code == 0).any()


def test_fallback_runs_without_the_kernel(delta, monkeypatch):
    """With PKM_DHJ_COMPILED=0 the graph kernel does not run and the values are the numpy path's."""
    from pkm_dhj.compiled import loops

    expected = pkm_dhj.solve_pose(delta, x=0.01, y=0.02, z=-0.47).dexterity().kappa

    def refuse(*args, **kwargs):
        raise AssertionError("the graph kernel ran with PKM_DHJ_COMPILED=0")

    monkeypatch.setenv(compiled.ENVIRONMENT_VARIABLE, "0")
    monkeypatch.setattr(loops, "evaluate_graph", refuse)
    assert not compiled.enabled()
    d = pkm_dhj.solve_pose(delta, x=0.01, y=0.02, z=-0.47).dexterity()
    assert d.kappa == pytest.approx(expected, rel=1e-12)
    ds = sweep(delta, ["x=-0.01:0.01:2", "y=0", "z=-0.47"], progress=False)
    assert (ds["status"].values == 0).all()


def test_five_bar_serial_singularities_agree():
    """Limb 1 of the five-bar stretched out (and just short of it): singular-limb cells, cell for cell.

    Next to the fold J_pa is ill conditioned (kappa ~ 1e5): both paths' kappa carry rounding errors of about
    kappa * eps there, so the comparison allows a relative 1e-14 kappa.
    """
    from pkm_dhj.compiled.warmup import FIVE_BAR

    mech = pkm_dhj.loads(FIVE_BAR, source="five_bar")
    reach = 2 * np.sqrt(0.05)  # |A1 B1| + |B1 P| [m]
    angles = np.linspace(0.9, 2.2, 12)
    points = [
        [centre + (reach - d) * np.cos(a), (reach - d) * np.sin(a)]
        for d in (0.0, 1e-9, 1e-6, 1e-4)
        for centre, side in ((-0.1, angles), (0.1, np.pi - angles))
        for a in side
    ]
    solved = mech.system("inverse").solve_from_reference(np.array(points))
    spec = make_spec(mech)
    fast = evaluate(mech, spec, solved, derivation="graph", check_limits=False)
    with compiled.disabled():
        slow = evaluate(mech, spec, solved, derivation="graph", check_limits=False)
    assert np.array_equal(fast.code, slow.code)
    assert fast.reasons == slow.reasons and np.array_equal(fast.mode, slow.mode)
    assert (fast.status == "singular-limb").any() and (fast.code == 0).any()
    ok = fast.code == 0
    rel = np.abs(fast.kappa[ok] - slow.kappa[ok]) / slow.kappa[ok]
    assert (rel <= np.maximum(1e-12, 1e-14 * slow.kappa[ok])).all()


# Actuation singularities reached by the inverse kinematics, and the offsets of the task coordinate from them:
# the Stewart at yaw = 90 deg (Fichter's singularity; K of full row rank, the certified null space), the
# 3-RRR at x = y = 0 and the yaw where its three distal links meet (more closure rows than rates: the
# singular values of K by Jacobi), and the warm-up five-bar with both distal links on one line.
SINGULAR_POSES = {
    "stewart": ([0.0, 0.0, 0.6, 0.0, 0.0, np.pi / 2], 5),
    "3rrr": ([0.0, 0.0, 0.5181235936482351], 2),
    "five_bar": ([0.0, float(np.sqrt(0.05 - (np.sqrt(0.05) - 0.1) ** 2))], 1),
}
OFFSETS = (0.0, 1e-13, 1e-12, 1e-11, 1e-10, 3e-10, 1e-9, 1e-8, 1e-6, 1e-3)


def _model(name: str):
    if name == "five_bar":
        from pkm_dhj.compiled.warmup import FIVE_BAR

        return pkm_dhj.loads(FIVE_BAR, source="five_bar")
    return pkm_dhj.load(MODELS / f"{name}.urdf")


def _graph_both(mech, solved):
    spec = make_spec(mech)
    fast = evaluate(mech, spec, solved, derivation="graph", check_limits=False)
    with compiled.disabled():
        slow = evaluate(mech, spec, solved, derivation="graph", check_limits=False)
    return fast, slow


@pytest.mark.parametrize("name", sorted(SINGULAR_POSES))
def test_actuation_singularities_through_the_graph_agree(name):
    """Poses at and next to an actuation singularity, on both sides: the statuses and reasons cell for cell.

    kappa grows to ~1e9 next to the singularity, where both paths carry rounding errors of about kappa * eps; the
    mode (the sign of det M) is compared where kappa < 1e6 (see test_modes_agree_next_to_a_singularity).
    """
    mech = _model(name)
    centre, k = SINGULAR_POSES[name]
    values = np.array([centre] * (2 * len(OFFSETS)))
    values[:, k] += [s * d for d in OFFSETS for s in (1.0, -1.0)]
    solved = mech.system("inverse").solve_from_reference(values)
    assert solved.converged.all()
    fast, slow = _graph_both(mech, solved)
    assert np.array_equal(fast.code, slow.code), [STATUS[c] for c in fast.code]
    assert fast.reasons == slow.reasons
    assert (fast.status == "singular-actuation").any() and (fast.code == 0).any()
    assert "actuation singularity: the platform can move with every actuator locked" in fast.reasons.values()
    ok = fast.code == 0
    rel = np.abs(fast.kappa[ok] - slow.kappa[ok]) / slow.kappa[ok]
    assert (rel <= np.maximum(1e-12, 1e-14 * slow.kappa[ok])).all(), rel
    regular = ok & (slow.kappa < 1e6)
    assert regular.any() and np.array_equal(fast.mode[regular], slow.mode[regular])


def _stewart_states(mech, u2: np.ndarray):
    """Reference poses of the Stewart with leg1_U2 set to ``u2`` (the closures are not solved: K, T and S are
    those of the given joint values, the same matrices on both paths)."""
    from pkm_dhj.poses import SolveResult

    n = len(u2)
    state = mech.reference.state.take(np.zeros(n, int))
    state.theta[:, list(mech.dof_names).index("leg1_U2")] = u2
    placements = mech.system("velocity").placements(state)
    zeros = np.zeros(n)
    return SolveResult(state, zeros, np.array(["-"] * n, object), np.ones(n, bool), 0, placements)


def test_a_gimbal_locked_leg_is_a_serial_singularity_on_both_paths():
    """Leg 1 of the Stewart turned by its second U joint until the leg lies along the first U axis (a gimbal
    lock: the U-P chain loses a direction at the tip), and next to it: ``singular-limb`` with the serial
    singularity's reason where numpy says so, on the certified null-space path (K keeps its full row rank)."""
    mech = pkm_dhj.load(MODELS / "stewart.urdf")
    fk = mech.reference.placements
    joints = list(mech.kinematics.joint_of_dof)
    names = list(mech.dof_names)
    s1, s2, u = (fk.axis[0, joints[names.index(n)]] for n in ("leg1_U1", "leg1_U2", "leg1_P"))
    lock = float(np.arctan2(np.cross(u, s1) @ s2, u @ s1))  # the U2 angle that turns the leg onto s1
    offsets = np.array([0.0, 1e-12, 1e-9, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.3])
    solved = _stewart_states(mech, lock + np.concatenate([offsets, -offsets[1:]]))
    fast, slow = _graph_both(mech, solved)
    assert np.array_equal(fast.code, slow.code) and fast.reasons == slow.reasons
    assert "serial singularity: an actuator can move while the platform stays still" in fast.reasons.values()
    assert (fast.code == 0).any()
    _close(fast.kappa, slow.kappa, "gimbal kappa", rel=1e-9)


def test_modes_agree_next_to_a_singularity():
    """Next to an actuation singularity M = J_pa^-1 has entries of ~5e7 and det M ~1e7: its sign (the working
    mode) comes from an LU factorization on both paths (a cofactor expansion loses it to cancellation), so both
    give one mode on one side of the singularity, the same on both paths."""
    mech = _model("3rrr")
    centre, k = SINGULAR_POSES["3rrr"]
    values = np.array([centre] * 8)
    values[:, k] -= [1e-10, 3e-10, 1e-9, 3e-9, 1e-8, 3e-8, 1e-7, 1e-6]  # the regular side: kappa 6e8 .. 6e5
    fast, slow = _graph_both(mech, mech.system("inverse").solve_from_reference(values))
    assert (fast.code == 0).all() and (slow.code == 0).all()
    assert np.array_equal(fast.mode, slow.mode), (fast.mode, slow.mode)
    assert len(set(slow.mode)) == 1  # one side of the singularity: one mode
