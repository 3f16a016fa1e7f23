"""The feasible motions of a bordered block-diagonal K, limb by limb (:mod:`pkm_dhj.compiled.bordered`).

The oracle is numpy's SVD of the whole K at the same pose: its right singular
vectors past the rank span null(K), so ``C = [T; S] N`` has the same ``C C^T``
for every orthonormal basis N of that span.  Covered: the Delta (parallelogram
blocks of rank five in six rows, idle spins) in and past its workspace, limbs
with more closure rows than rates (the 3-RPS through the graph derivation), the
Stewart and the Tricept, the tables' block structure, and the refusals that
send a pose to the whole-matrix path.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj import compiled
from pkm_dhj.analysis import make_spec

pytestmark = pytest.mark.skipif(not compiled.available(), reason="numba is not installed")

MODELS = Path(__file__).resolve().parent.parent / "models"
RANGES = {  # task ranges in and past each workspace
    "delta": [(-0.4, 0.4), (-0.4, 0.4), (-0.75, -0.25)],
    "3rps": [(0.45, 0.85), (0.0, 1.05), (0.0, 6.28)],
    "stewart": [(-0.3, 0.3), (-0.1, 0.1), (0.4, 0.8), (-0.5, 0.5), (-0.2, 0.2), (-0.8, 0.8)],
    "tricept": [(-0.8, 0.8), (-0.8, 0.8), (0.9, 1.3)],
}


@pytest.fixture(scope="module")
def kernel():
    """A kernel returning K, [T; S] and the block path's C (and its column count, -1: refused) at one pose."""
    from numba import njit

    from pkm_dhj.compiled import bordered, loops
    from pkm_dhj.compiled.linalg import byref
    from pkm_dhj.compiled.pose import make_work

    @njit
    def run(vt, lt, R, p, axis, R_s, p_s, angles):
        owned_w = make_work(vt.n_unknowns, vt.parent.shape[0])
        owned_g = loops.make_graph_scratch(vt.n_equations, vt.n_unknowns, lt.f, lt.n_feasible, lt)
        g = byref(owned_g)
        loops.loop_equations(byref(vt), byref(lt), R, p, axis, R_s, p_s, angles, byref(owned_w), g)
        nf = bordered.bordered_motions(byref(lt), g, owned_g.border)
        return nf, owned_g.Cb[:, : max(nf, 0)].copy(), owned_g.K.copy(), owned_g.G.copy()

    return run


def _solved(name: str, n: int, seed: int):
    mech = pkm_dhj.load(MODELS / f"{name}.urdf")
    rng = np.random.default_rng(seed)
    values = np.column_stack([rng.uniform(lo, hi, n) for lo, hi in RANGES[name]])
    solved = mech.system("inverse").solve_from_reference(values, tol=1e-12)
    return mech, solved


def _numpy_C(K: np.ndarray, G: np.ndarray, n_rank: int) -> np.ndarray:
    """C = [T; S] N from numpy's SVD of K without its idle columns (as the whole-matrix path leaves them out)."""
    keep = np.maximum(np.abs(K).max(axis=0), np.abs(G).max(axis=0)) > 1e-14
    _, _, Vt = np.linalg.svd(K[:, keep])
    return G[:, keep] @ Vt[n_rank:].T


def _poses(kernel, mech, solved):
    from pkm_dhj.compiled.loops import graph_tables

    vt, lt = graph_tables(mech, make_spec(mech))
    fk, st = solved.placements, solved.state
    for i in np.flatnonzero(solved.converged):
        yield lt, kernel(vt, lt, fk.R[i], fk.p[i], fk.axis[i], st.R[i], st.p[i], st.angles[i])


def _split(kernel, mech, solved) -> tuple[list, int]:
    """The converged poses the block path takes, each as (its column count, its C, numpy's C), and the number
    of those it leaves to the whole-matrix path."""
    taken, refused = [], 0
    for lt, (nf, C, K, G) in _poses(kernel, mech, solved):
        if nf < 0:
            refused += 1
        else:
            taken.append((nf, C, _numpy_C(K, G, lt.n_rank)))
    return taken, refused


def _assert_same_span(C: np.ndarray, expected: np.ndarray, what: str) -> None:
    """C C^T (the same for every orthonormal basis of the span) as numpy's, to 1e-13 of its scale."""
    scale = max(1.0, float(np.abs(expected).max()) ** 2)
    assert np.abs(C @ C.T - expected @ expected.T).max() <= 1e-13 * scale, what


def test_the_delta_splits_into_its_limbs():
    from pkm_dhj.compiled.loops import graph_tables

    mech = pkm_dhj.load(MODELS / "delta.urdf")
    vt, lt = graph_tables(mech, make_spec(mech))
    assert list(lt.bb_row_ptr) == [0, 6, 12, 18]  # two point closures (six rows) per limb
    assert list(np.diff(lt.bb_col_ptr)) == [7, 7, 7]  # each limb's own seven rates
    assert sorted(lt.border) == sorted(set(vt.pos_cols) | set(vt.rot_cols))  # the platform's six
    assert len(lt.free_cols) == 0
    # every column once: the blocks' own, the border, the free ones
    every = sorted([*lt.bb_cols, *lt.border, *lt.free_cols])
    assert every == list(range(vt.n_unknowns))


def test_a_platform_in_the_tree_has_no_border():
    from pkm_dhj.compiled.loops import graph_tables

    mech = pkm_dhj.load(MODELS / "3rps_tree.urdf")
    _, lt = graph_tables(mech, make_spec(mech))
    assert len(lt.bb_row_ptr) <= 2 and len(lt.border) == 0  # the whole-matrix path


@pytest.mark.parametrize("name", sorted(RANGES))
def test_the_limb_by_limb_span_is_the_null_space(kernel, name):
    """C C^T of the block path equals that of numpy's null-space basis, and the block path takes (nearly) every
    pose in and past the workspace."""
    mech, solved = _solved(name, 120, seed=5)
    taken, refused = _split(kernel, mech, solved)
    for nf, C, expected in taken:
        assert nf == expected.shape[1], name
        _assert_same_span(C, expected, name)
        # and the same singular values (basis-invariant for an orthonormal basis)
        s1, s2 = np.linalg.svd(C, compute_uv=False), np.linalg.svd(expected, compute_uv=False)
        assert np.allclose(s1, s2, rtol=0.0, atol=1e-12 * max(1.0, s2.max())), name
    assert len(taken) >= 0.9 * (len(taken) + refused) and len(taken) > 20, (name, len(taken), refused)


def test_refused_where_the_certificate_cannot_hold(kernel):
    """A rank tolerance no K can meet: every pose goes to the whole-matrix path (which then raises numpy's
    rank flag from the singular values)."""
    from pkm_dhj.compiled.loops import graph_tables

    mech = pkm_dhj.load(MODELS / "delta.urdf")
    rng = np.random.default_rng(2)  # inside the workspace (the benchmark's box), where every pose is taken
    values = np.column_stack([rng.uniform(-0.1, 0.1, 10), rng.uniform(-0.1, 0.1, 10), rng.uniform(-0.52, -0.44, 10)])
    solved = mech.system("inverse").solve_from_reference(values, tol=1e-12)
    assert solved.converged.all()
    vt, lt = graph_tables(mech, make_spec(mech))
    strict = lt._replace(tol=0.9)
    fk, st = solved.placements, solved.state
    for i in np.flatnonzero(solved.converged):
        nf, *_ = kernel(vt, strict, fk.R[i], fk.p[i], fk.axis[i], st.R[i], st.p[i], st.angles[i])
        assert nf == -1
        nf, *_ = kernel(vt, lt, fk.R[i], fk.p[i], fk.axis[i], st.R[i], st.p[i], st.angles[i])
        assert nf >= 0


def test_next_to_the_workspace_boundary(kernel):
    """Delta poses 1e-8 to 1e-4 m inside its workspace boundary (found by bisection on rays from the centre): a
    limb's own block is nearly singular there while K is not, so the x part's Gram matrix grows large; the block
    path either keeps numpy's span to 1e-13 or leaves the pose to the whole-matrix path (those 1e-2 m inside
    it takes)."""
    mech = pkm_dhj.load(MODELS / "delta.urdf")
    inverse = mech.system("inverse")
    rng = np.random.default_rng(7)
    centre = np.array([0.0, 0.0, -0.5])
    rays = rng.standard_normal((8, 3))
    rays /= np.linalg.norm(rays, axis=1)[:, None]
    inside, outside = np.zeros(len(rays)), np.full(len(rays), 2.0)
    for _ in range(40):
        mid = 0.5 * (inside + outside)
        reached = inverse.solve_from_reference(centre + mid[:, None] * rays, tol=1e-12).converged
        inside, outside = np.where(reached, mid, inside), np.where(reached, outside, mid)
    depths = (1e-8, 1e-6, 1e-4, 1e-2)
    poses = np.concatenate([centre + (inside - d)[:, None] * rays for d in depths])
    solved = inverse.solve_from_reference(poses, tol=1e-12)
    assert solved.converged.sum() >= 0.9 * len(poses)
    taken, refused = _split(kernel, mech, solved)
    for _, C, expected in taken:
        _assert_same_span(C, expected, "next to the boundary")
    assert refused > 0 and taken  # the poses closest to the boundary go to the whole-matrix path
