"""The compiled numerics against the numpy path: the block Newton's singular-block fallback and the eigenvalues.

The oracles are the numpy path (``compiled.disabled()``: one LU or damped normal
step of the whole system, LAPACK) and ``np.linalg.eigvalsh``.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj import compiled

pytestmark = pytest.mark.skipif(not compiled.available(), reason="numba is not installed")

MODELS = Path(__file__).resolve().parent.parent / "models"


def _replace_joint(xml: str, name: str, origin: str, axis: str | None = None, limit: str | None = None) -> str:
    """``xml`` with joint ``name``'s origin (and axis, limits) replaced."""
    match = re.search(rf'<joint name="{re.escape(name)}".*?</joint>', xml, re.S)
    assert match is not None, name
    joint = re.sub(r'<origin xyz="[^"]*"', f'<origin xyz="{origin}"', match.group(0))
    if axis is not None:
        joint = re.sub(r'<axis xyz="[^"]*"', f'<axis xyz="{axis}"', joint)
    if limit is not None:
        joint = re.sub(r'lower="[^"]*" upper="[^"]*"', limit, joint)
    return xml[: match.start()] + joint + xml[match.end() :]


@pytest.fixture(scope="module")
def centred_stewart():
    """The bundled 6-UPS with leg 1 moved to the base origin, vertical, up to the platform centre O'.

    Its U axes are x and y and its prismatic axis z, all exact, so at leg1_P = -0.6 the leg tip is exactly on the
    U centre (0 + q z + 0.6 z = 0 in floating point): both U columns of leg 1's 3 x 3 block are exact zeros.
    """
    xml = (MODELS / "stewart.urdf").read_text()
    xml = _replace_joint(xml, "leg1_U1", "0 0 0", "1 0 0")
    xml = _replace_joint(xml, "leg1_U2", "0 0 0", "0 1 0")
    xml = _replace_joint(xml, "leg1_P", "0 0 0", "0 0 1", 'lower="-0.7" upper="0.7"')
    xml = _replace_joint(xml, "leg1_tip", "0 0 0.6")
    xml = _replace_joint(xml, "platform_A1", "0 0 0")
    return pkm_dhj.loads(xml, source="centred_stewart")


def test_a_singular_block_falls_back_to_the_whole_system_step(centred_stewart):
    """Block Newton (6-UPS, inverse mode) from a start where one block is exactly singular: the step of the whole
    system (damped normal equations, as numpy's after LinAlgError) is taken there, and the solve is numpy's."""
    from pkm_dhj.solve import system

    mech = centred_stewart
    sys_ = system(mech, "inverse")
    tables = compiled._system_cache(sys_)["tables"]
    assert tables.n_blocks == 6 and list(np.diff(tables.b_ptr)) == [3] * 6

    names = list(mech.dof_names)
    leg1 = [names.index(n) for n in ("leg1_U1", "leg1_U2", "leg1_P")]
    targets = np.array([[0.0, 0.0, 0.6, 0.0, 0.0, 0.0], [0.02, -0.01, 0.62, 0.05, -0.03, 0.1]])
    for values in targets:
        state = sys_.reference_state(2)
        sys_.set_task(state, np.array([values, values]))
        state.theta[0, leg1[2]] = -0.6  # pose 0: leg 1 folded onto its U centre; pose 1: the regular start
        # the start's Jacobian (numpy): leg 1's block has two exact zero columns, the other blocks are regular
        residual, fk = sys_.residuals(state)
        J = sys_.jacobian(state, fk)[0]
        rows = tables.b_rows[tables.b_ptr[0] : tables.b_ptr[1]]
        cols = tables.b_cols[tables.b_ptr[0] : tables.b_ptr[1]]
        assert sorted(cols) == sorted(sys_.column_of_dof[d] for d in leg1)
        block = J[np.ix_(rows, cols)]
        assert np.count_nonzero(np.all(block == 0.0, axis=0)) == 2, block
        with pytest.raises(np.linalg.LinAlgError):
            np.linalg.solve(J, residual[0])
        # numpy: the folded pose's step from the normal equations, the regular one's its LU step, as each alone
        J_both = sys_.jacobian(state, fk)
        steps = sys_._step(residual, sys_._factor(J_both))
        assert sys_._factor(J_both)[0] == "square"
        alone = [sys_._step(residual[k : k + 1], sys_._factor(J_both[k : k + 1]))[0] for k in (0, 1)]
        np.testing.assert_array_equal(steps, np.array(alone))
        regular = -np.linalg.solve(J_both[1], residual[1])
        np.testing.assert_allclose(steps[1], regular / max(1.0, np.max(np.abs(regular) / sys_.clamp)), rtol=1e-14)
        fast = sys_.solve(state.take(slice(None)))
        with compiled.disabled():
            slow = sys_.solve(state.take(slice(None)))
        assert fast.converged.all() and slow.converged.all()
        assert fast.iterations == slow.iterations
        np.testing.assert_allclose(fast.state.theta, slow.state.theta, rtol=0, atol=1e-12)
        np.testing.assert_allclose(fast.state.p, slow.state.p, rtol=0, atol=1e-12)
        np.testing.assert_allclose(fast.residual, slow.residual, rtol=0, atol=1e-12)
        # (the worst equation's name is not compared: at residuals of 1e-17 it is rounding noise)
        # both reach the pose from the folded start: the leg is unfolded again
        assert fast.state.theta[0, leg1[2]] == pytest.approx(fast.state.theta[1, leg1[2]], abs=1e-9)


def test_the_centred_stewart_agrees_over_random_poses(centred_stewart):
    """The same model solved from q = 0 over random poses (block LU throughout): compiled == numpy."""
    mech = centred_stewart
    rng = np.random.default_rng(5)
    values = np.column_stack(
        [rng.uniform(lo, hi, 30) for lo, hi in [(-0.1, 0.1)] * 2 + [(0.5, 0.7)] + [(-0.2, 0.2)] * 3]
    )
    sys_ = mech.system("inverse")
    fast = sys_.solve_from_reference(values)
    with compiled.disabled():
        slow = sys_.solve_from_reference(values)
    assert np.array_equal(fast.converged, slow.converged) and fast.converged.any()
    np.testing.assert_allclose(fast.state.theta, slow.state.theta, rtol=0, atol=1e-12)


def _eigenvalues_kernel():
    from numba import njit

    from pkm_dhj.compiled.linalg import sym_eigvals

    @njit(cache=False)
    def eigenvalues(A):
        n = A.shape[0]
        out = np.zeros(n)
        sym_eigvals(A.copy(), n, out)
        return out

    return eigenvalues


def _rotation(rng, n: int) -> np.ndarray:
    Q, R = np.linalg.qr(rng.normal(size=(n, n)))
    return Q * np.sign(np.diag(R))


def test_eigenvalues_of_near_degenerate_and_graded_matrices():
    """sym_eigvals against LAPACK to 1e-14 ||A||_2 (no size factor): clusters 1e-6..1e-15 wide, exact repeats,
    graded matrices D S D (D = diag(10^-k)), Gram matrices M^T M of 3 x 3 to 6 x 6 M with kappa(M) up to 100 (the
    use in gram_singular_values), and the same at 1e+-150."""
    eigenvalues = _eigenvalues_kernel()
    rng = np.random.default_rng(27)
    cases = []
    for n in range(2, 7):
        for width in (1e-6, 1e-9, 1e-12, 1e-15, 0.0):
            lam = 1.0 + width * rng.uniform(-1, 1, n)
            lam[: n // 2] = rng.uniform(-3, 3, n // 2)  # a cluster of the rest
            Q = _rotation(rng, n)
            cases.append(Q @ np.diag(lam) @ Q.T)
        for ratio in (1e-2, 1e-4, 1e-8):
            D = np.diag(ratio ** np.arange(n))
            S = rng.normal(size=(n, n))
            cases.append(D @ (S + S.T) @ D)
        for kappa in (1.0 + 1e-9, 10.0, 99.0):
            U, V = _rotation(rng, n), _rotation(rng, n)
            s = np.geomspace(1.0, 1.0 / kappa, n)
            M = U @ np.diag(s) @ V.T
            cases.append(M.T @ M)
    for A in list(cases):
        cases += [A * 1e150, A * 1e-150]
    for A in cases:
        A = np.ascontiguousarray((A + A.T) / 2)
        expected = np.linalg.eigvalsh(A)[::-1]
        got = eigenvalues(A)
        norm = np.abs(expected).max()
        assert np.all(np.abs(got - expected) <= 1e-14 * norm), (A.shape[0], got - expected, norm)
        assert np.all(np.diff(got) <= 0.0)


def test_eigenvalues_of_special_matrices():
    """Zero, diagonal, one-entry, already tridiagonal and exactly repeated matrices, and a NaN entry (NaN out)."""
    eigenvalues = _eigenvalues_kernel()
    for A in (
        np.zeros((4, 4)),
        np.diag([3.0, -1.0, 2.0, 2.0]),
        np.eye(5) * 7.0,
        np.array([[0.0, 1e-300], [1e-300, 0.0]]),
        np.diag([1.0, 2.0, 3.0]) + np.diag([1e-20, 1e-20], 1) + np.diag([1e-20, 1e-20], -1),
        np.array([[2.0, 1.0, 0.0], [1.0, 2.0, 1.0], [0.0, 1.0, 2.0]]),
        np.ones((6, 6)),
    ):
        expected = np.linalg.eigvalsh(A)[::-1]
        got = eigenvalues(np.ascontiguousarray(A))
        assert np.all(np.abs(got - expected) <= 1e-14 * max(np.abs(expected).max(), 1e-300)), (A, got, expected)
    nan = np.eye(3)
    nan[0, 1] = nan[1, 0] = np.nan
    assert np.isnan(eigenvalues(nan)).all()
    infinite = np.eye(4)
    infinite[2, 3] = infinite[3, 2] = np.inf
    assert np.isnan(eigenvalues(infinite)).all()


def test_three_by_three_eigenvalues_without_iterations():
    """sym_eigvals3 (the isolated eigenvalue, its eigenvector, the 2 x 2 rest) against LAPACK to 16 eps ||A|| on
    3 x 3 matrices with exact and near double and triple eigenvalues, rank one and two, and spreads of 1e-16 to
    1: no case falls back to the QL iterations; a NaN entry does (False, nothing written)."""
    from numba import njit

    from pkm_dhj.compiled.linalg import sym_eigvals3

    @njit(cache=False)
    def direct(A, out):
        return sym_eigvals3(A, out)

    @njit(cache=False)
    def closed(A):
        out = np.full(3, 7.0)
        ok = sym_eigvals3(A / np.abs(A).max(), out)
        return ok, np.sort(out)[::-1] * np.abs(A).max()

    rng = np.random.default_rng(33)
    worst = 0.0
    for k in range(6000):
        kind = k % 6
        if kind == 0:
            lam = rng.uniform(-1, 1, 3)
        elif kind == 1:  # an exact double
            lam = np.array([1.0, 1.0, rng.uniform(-1, 1)]) * rng.choice([1.0, -1.0])
        elif kind == 2:  # three within 1e-16 .. 1e-2 of one another
            lam = 1.0 + rng.uniform(-1, 1, 3) * 10.0 ** rng.uniform(-16, -2)
        elif kind == 3:  # a near double
            lam = np.array([1.0, 1.0 + 10.0 ** rng.uniform(-16, -1), rng.uniform(0, 1)])
        elif kind == 4:  # graded, as Gram matrices of kappa up to 1e8
            lam = np.array([1.0, 10.0 ** rng.uniform(-16, 0), 10.0 ** rng.uniform(-16, 0)])
        else:  # rank one
            lam = np.array([1.0, 0.0, 0.0]) * rng.choice([1.0, -1.0])
        A = _rotation(rng, 3) @ np.diag(lam * 10.0 ** rng.uniform(-100, 100)) @ _rotation(rng, 3).T
        A = np.ascontiguousarray((A + A.T) / 2)
        ok, got = closed(A)
        expected = np.linalg.eigvalsh(A)[::-1]
        assert ok, (kind, lam)
        worst = max(worst, float(np.abs(got - expected).max() / np.abs(expected).max()))
    assert worst <= 16 * np.finfo(float).eps, worst
    for k in range(17, 301, 7):  # eigenvalues within 1e-17 .. 1e-300 of one another, exactly (no rotation)
        E = rng.normal(size=(3, 3))
        A = np.ascontiguousarray(np.eye(3) + 10.0**-k * (E + E.T))
        ok, got = closed(A)
        expected = np.linalg.eigvalsh(A)[::-1]
        assert np.abs(got - expected).max() <= 16 * np.finfo(float).eps, (k, got, expected)
    nan = np.eye(3)
    nan[1, 2] = nan[2, 1] = np.nan
    out = np.full(3, 7.0)
    assert not direct(nan, out) and (out == 7.0).all()


def test_sines_and_cosines_by_angle_addition():
    """pose.sin_cos: the same value again from the cache bit for bit; a step below TRIG_STEP by angle addition,
    within 2 eps (absolute) of libm after TRIG_CHAIN additions in a row; a larger step, or one after the chain,
    from libm exactly; a forgotten row (NaN) from libm."""
    import math

    from numba import njit

    from pkm_dhj.compiled.pose import TRIG_CHAIN, TRIG_STEP, forget_trig, sin_cos

    @njit(cache=False)
    def walk(xs, forget_at):
        trig = np.full((1, 4), np.nan)
        out = np.empty((xs.shape[0], 3))
        for k in range(xs.shape[0]):
            if k == forget_at:
                forget_trig(trig)
            s, c = sin_cos(xs[k], 0, trig)
            out[k, 0], out[k, 1], out[k, 2] = s, c, trig[0, 3]
        return out

    rng = np.random.default_rng(5)
    eps = np.finfo(float).eps
    for _ in range(2000):
        x0 = rng.uniform(-10, 10)
        steps = rng.uniform(0.1, 1, 8) * rng.choice([-1, 1], 8) * TRIG_STEP * rng.choice([1e-9, 1e-6, 1e-2, 0.999])
        xs = x0 + np.concatenate([[0.0], np.cumsum(steps)])
        xs = np.concatenate([xs[:3], xs[2:3], xs[3:]])  # (one value twice)
        out = walk(xs, -1)
        exact = np.array([[math.sin(x), math.cos(x)] for x in xs])
        assert np.all(np.abs(out[:, :2] - exact) <= 2 * eps), np.abs(out[:, :2] - exact).max() / eps
        assert out[3, 2] == out[2, 2] and np.array_equal(out[3, :2], out[2, :2])  # the same value: the same bits
        libm = out[:, 2] == 0.0
        assert libm[0] and libm[TRIG_CHAIN + 2] and out[:, 2].max() <= TRIG_CHAIN  # (counting the repeat)
        assert np.array_equal(out[libm, :2], exact[libm])
    far = walk(np.array([0.3, 0.3 + 1.01 * TRIG_STEP, 0.3 + 1.01 * TRIG_STEP + 1e-9]), 2)
    assert (far[:, 2] == 0.0).all() and far[1, 0] == math.sin(0.3 + 1.01 * TRIG_STEP)


def test_symmetric_eigenvalues_equal_lapack():
    """The tridiagonal QL eigenvalues equal LAPACK's (``np.linalg.eigvalsh``) to a few eps ||A||, on random,
    Gram, diagonal, repeated-eigenvalue, zero and badly scaled matrices of sizes 1 to 8."""
    eigenvalues = _eigenvalues_kernel()
    rng = np.random.default_rng(2011)
    for trial in range(3000):
        n = int(rng.integers(1, 9))
        X = rng.normal(size=(n, n))
        kind = trial % 5
        if kind == 0:
            A = X + X.T
        elif kind == 1:
            A = X.T @ X * 10.0 ** rng.integers(-150, 150)
        elif kind == 2:
            A = np.diag(rng.normal(size=n))
        elif kind == 3:
            Q, _ = np.linalg.qr(X)
            A = Q @ np.diag(rng.choice([0.0, 1.0, 2.0], size=n)) @ Q.T
        else:
            A = np.zeros((n, n))
        A = np.ascontiguousarray(A)
        expected = np.linalg.eigvalsh(A)[::-1]
        got = eigenvalues(A)
        scale = np.abs(A).max()
        assert np.all(np.abs(got - expected) <= 1e-14 * max(scale, 1e-300) * n), (n, kind, got, expected)


def _singular_values_kernel():
    from numba import njit

    from pkm_dhj.compiled.dexterity import gram_singular_values

    @njit(cache=False)
    def singular_values(M):
        k = M.shape[0]
        out, G, work = np.zeros(k), np.zeros((k, k)), np.zeros((k, k))
        gram_singular_values(M.copy(), k, G, work, out)
        return out

    return singular_values


def test_singular_values_keep_relative_accuracy():
    """The singular values of J_pa's inverse (both paths: ``analysis.singular_values`` and the kernels'
    ``gram_singular_values``) against matrices U diag(s) V^T of known s, kappa 1.5 to 1e4: every s_i to a
    relative 3e-15 kappa (14 eps kappa).  The Gram matrix's eigenvalues (error up to eps kappa^2 / 2 in s_min)
    are used below kappa = 10 only; used up to kappa 100 they missed this by a factor of three at kappa 99."""
    from pkm_dhj.analysis import GRAM_KAPPA_MAX, singular_values
    from pkm_dhj.compiled import dexterity

    assert dexterity.GRAM_KAPPA_MAX == GRAM_KAPPA_MAX
    compiled_values = _singular_values_kernel()
    rng = np.random.default_rng(41)
    for n in (3, 6):
        for kappa in (1.5, 9.9, 10.1, 30.0, 99.0, 1e3, 1e4):
            for _ in range(20):
                s = np.geomspace(1.0, 1.0 / kappa, n)
                M = _rotation(rng, n) @ np.diag(s) @ _rotation(rng, n).T * rng.uniform(0.1, 10.0)
                exact = s * np.linalg.norm(M, 2)  # (s[0] = 1: the norm is the scale factor)
                for got in (singular_values(M[None])[0], compiled_values(np.ascontiguousarray(M))):
                    relative = np.abs(got - exact) / exact
                    assert relative.max() <= 3e-15 * kappa, (n, kappa, relative.max())


def _factor_kernel():
    from numba import njit

    from pkm_dhj.compiled.pose import factor, newton_step

    @njit(cache=False)
    def step_of(kind, J, r, damping):
        m, n = J.shape
        size = max(m, n)
        A, piv = np.zeros((size, size)), np.zeros(size, np.int64)
        pairs = m * (m + 1) // 2
        p_ptr = np.arange(pairs + 1) * n  # every column in the support of every pair of rows
        p_cols = np.zeros(pairs * n, np.int64)
        for q in range(pairs):
            for j in range(n):
                p_cols[q * n + j] = j
        used = factor(kind, J, A, piv, p_ptr, p_cols, damping)
        step, y = np.zeros(n), np.zeros(m)
        newton_step(used, J, A, piv, r, np.full(n, np.inf), step, y)
        return used, step, y

    return step_of


def test_damped_gram_steps_by_cholesky_and_its_lu_fallback():
    """The normal-equation and minimum-norm Newton steps (Cholesky of the damped Gram matrix) against numpy's
    solve of the same damped systems; a rank-deficient J without damping, whose Gram matrix rounds to an
    indefinite one, takes the LU instead (the ``_LU`` kinds) and still solves its system."""
    from pkm_dhj.compiled import pose

    step_of = _factor_kernel()
    rng = np.random.default_rng(8)
    for m, n, kind in ((9, 6, pose.NORMAL), (6, 9, pose.MINNORM), (18, 24, pose.MINNORM), (24, 18, pose.NORMAL)):
        for _ in range(20):
            J, r = rng.normal(size=(m, n)), rng.normal(size=m)
            used, step, _ = step_of(kind, J, r, 1e-13)
            assert used == kind
            G = J.T @ J if kind == pose.NORMAL else J @ J.T
            G = G + (1e-13 * np.trace(G) / len(G) + 1e-300) * np.eye(len(G))
            expected = -np.linalg.solve(G, J.T @ r) if kind == pose.NORMAL else -J.T @ np.linalg.solve(G, r)
            np.testing.assert_allclose(step, expected, rtol=1e-10, atol=1e-12 * np.abs(expected).max())
    fallbacks = 0
    for _ in range(200):
        J = rng.normal(size=(6, 2)) @ rng.normal(size=(2, 9))  # rank 2: J J^T (6 x 6) singular
        r = J @ rng.normal(size=9)  # a consistent right-hand side
        used, step, y = step_of(pose.MINNORM, J, r, 0.0)
        assert used in (pose.MINNORM, pose.MINNORM_LU)
        if used == pose.MINNORM_LU:  # y solves (J J^T + 1e-300 I) y = r, backward stably (A rebuilt for the LU)
            fallbacks += 1
            G = J @ J.T
            if np.isfinite(y).all():
                assert np.linalg.norm(G @ y - r) <= 1e-12 * np.linalg.norm(G) * np.linalg.norm(y) + 1e-12
            bound = np.abs(J.T) @ np.abs(y)  # a dot product rounds relative to its terms, not to its sum
            np.testing.assert_allclose(step, -J.T @ y, rtol=0, atol=1e-14 * bound.max() + 1e-300)
    assert fallbacks > 0, "no damped Gram matrix rounded to an indefinite one: the LU fallback went untested"


def test_lu_solve_with_a_subnormal_pivot():
    """A nonzero pivot below the smallest normal double: its reciprocal overflows, so the solve divides there;
    the solution is the exact one (1e-300 / 1e-310 = 1e10) and the other pivots' reciprocals are used."""
    from numba import njit

    from pkm_dhj.compiled.linalg import lu_factor, lu_solve

    @njit(cache=False)
    def factor_and_solve(A, b):
        piv = np.zeros(A.shape[0], np.int64)
        regular = lu_factor(A, A.shape[0], piv)
        lu_solve(A, A.shape[0], piv, b)
        return regular, b

    def solve(A, b):
        regular, x = factor_and_solve(A, b)
        assert regular
        return x

    x = solve(np.array([[1e-310, 0.0], [0.0, 4.0]]), np.array([1e-300, 1.0]))
    assert np.isfinite(x).all()
    assert x[0] == pytest.approx(1e10, rel=1e-12) and x[1] == 0.25
    rng = np.random.default_rng(4)  # and ordinary systems to rounding
    for _ in range(20):
        A = rng.standard_normal((7, 7))
        b = rng.standard_normal(7)
        assert np.allclose(solve(A.copy(), b.copy()), np.linalg.solve(A, b), rtol=1e-10, atol=1e-12)


def test_small_inverses_equal_numpy_and_refuse_exactly_singular_blocks():
    """The block Newton's inverses of 1 x 1 to 3 x 3 blocks (adjugate over determinant): numpy's inverse to a few
    eps kappa, False (the block unchanged) where the determinant is exactly zero or NaN, and a subnormal
    determinant divided by rather than inverted (its reciprocal would overflow)."""
    from numba import njit

    from pkm_dhj.compiled.linalg import small_inverse

    @njit(cache=False)
    def inverse(A):
        B = A.copy()
        return small_inverse(B, A.shape[0]), B

    rng = np.random.default_rng(8)
    for _ in range(300):
        n = int(rng.integers(1, 4))
        A = rng.standard_normal((n, n)) * 10.0 ** rng.integers(-3, 4)
        regular, B = inverse(A)
        assert regular
        kappa = np.linalg.cond(A)
        assert np.abs(B - np.linalg.inv(A)).max() <= 1e-14 * kappa * np.abs(np.linalg.inv(A)).max(), (A, B)
    for A in (np.zeros((1, 1)), np.array([[1.0, 2.0], [2.0, 4.0]]), np.array([[1.0, 0, 0], [0, 0, 0], [0, 0, 1.0]])):
        regular, B = inverse(A)
        assert not regular and np.array_equal(B, A)
    regular, B = inverse(np.array([[np.nan, 0.0], [0.0, 1.0]]))
    assert not regular
    for tiny in (np.diag([1e-155, 1e-155]), np.diag([1e-155, 1e-155, 1.0])):  # det 1e-310, subnormal
        regular, B = inverse(tiny)
        assert regular and np.isfinite(B).all()
        np.testing.assert_allclose(np.diag(B), 1.0 / np.diag(tiny), rtol=1e-10)  # (1e-310 keeps 13 digits)
