"""Orthogonal factorizations with vectors for one small matrix (numba, no allocation): what J from the loop
equations needs beyond :mod:`pkm_dhj.compiled.linalg`.

* :func:`lq_rows`: Householder LQ of a wide matrix, ``A Q = [L 0]``, the same
  reflectors applied to other rows (``X Q``): the null space of the closure
  rows and the feasible motions' platform twists and actuator rates in one sweep;
* :func:`pivoted_lq`: a few steps of the same with row pivoting, and the norm
  left over (the rank of C = [T N; S N] with a certificate);
* :func:`jacobi_svd`: one-sided Jacobi SVD with right singular vectors, sorted
  as ``np.linalg.svd`` sorts them (the exact path where a certificate does not decide);
* :func:`lower_inverse_norm`, :func:`frobenius`, :func:`forward_substitution`.

Rows are the contiguous direction of every matrix here (the inner loops are
dot products and updates along a row).  Conventions as :mod:`~pkm_dhj.compiled.linalg`:
helpers are ``JIT`` (linked into the kernels that call them, not cached on their own).
"""

from __future__ import annotations

import math

from numba import njit

from .linalg import INLINE, JIT, jacobi_rotation, rotate_columns

JACOBI_TOL = 1e-15  # |a_p . a_q| below this times |a_p| |a_q|: the columns are taken as orthogonal
JACOBI_SWEEPS = 60


@njit(**INLINE)
def dot_range(a, b, lo, hi) -> float:
    """``a[lo:hi] . b[lo:hi]`` with four partial sums (independent chains, so the loop is not latency bound)."""
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    s3 = 0.0
    k = lo
    while k + 4 <= hi:
        s0 += a[k] * b[k]
        s1 += a[k + 1] * b[k + 1]
        s2 += a[k + 2] * b[k + 2]
        s3 += a[k + 3] * b[k + 3]
        k += 4
    while k < hi:
        s0 += a[k] * b[k]
        k += 1
    return (s0 + s1) + (s2 + s3)


@njit(**INLINE)
def reflect(row, v, b, lo, hi) -> None:
    """``row[lo:hi] -= b (row . v) v``: the Householder reflector (v, b) applied to one row."""
    s = b * dot_range(row, v, lo, hi)
    if s != 0.0:
        for k in range(lo, hi):
            row[k] -= s * v[k]


@njit(**JIT)
def reflector(x, lo, hi, v) -> tuple[float, float]:
    """The reflector ``H = I - b v v^T`` with ``H x[lo:hi] = alpha e_lo`` (LAPACK's dlarfg signs).

    Writes ``v[lo:hi]``; returns ``(alpha, b)``.  b = 0 (H = I) where x has
    nothing below its first entry.
    """
    tail = dot_range(x, x, lo + 1, hi)
    for k in range(lo, hi):
        v[k] = x[k]
    if tail == 0.0:
        return x[lo], 0.0
    norm = math.sqrt(x[lo] * x[lo] + tail)
    alpha = -norm if x[lo] >= 0.0 else norm
    v[lo] = x[lo] - alpha
    return alpha, 2.0 / (v[lo] * v[lo] + tail)


@njit(**JIT)
def row_reflector(row, lo, hi, v) -> float:
    """The reflector of ``row[lo:hi]`` (:func:`reflector`, into v) applied to that row: ``row[lo] = alpha``, the
    rest of ``row[lo:hi]`` zero; returns b."""
    alpha, b = reflector(row, lo, hi, v)
    row[lo] = alpha
    for c in range(lo + 1, hi):
        row[c] = 0.0
    return b


@njit(**JIT)
def lq_rows(A, m, n, X, n_extra, V, beta) -> int:
    """Householder LQ of ``A[:m, :n]`` in place: ``A Q = [L 0]``, Q = H_0 ... H_(r-1), r = min(m, n).

    On return ``A[:, :r]`` holds L (lower trapezoidal) and ``A[:, r:]`` zeros;
    ``X[:n_extra, :n]`` is replaced by ``X Q``; reflector k is ``(V[k], beta[k])``
    on entries k:n.  Returns r.  With ``A^T = Q [L^T; 0]`` this is the QR
    factorization of ``A^T`` (``np.linalg.qr`` up to the signs of Q's columns).
    """
    r = min(m, n)
    for k in range(r):
        vk = V[k]
        b = row_reflector(A[k], k, n, vk)
        beta[k] = b
        if b == 0.0:
            continue
        for j in range(k + 1, m):
            reflect(A[j], vk, b, k, n)
        for j in range(n_extra):
            reflect(X[j], vk, b, k, n)
    return r


@njit(**JIT)
def largest_row(C, rows, used, lo, hi) -> tuple[float, int]:
    """The row of ``C[:rows]`` not ``used`` with the largest ``||C[r, lo:hi]||^2``: (that square, r); (-1, -1)
    where every row is used."""
    best, at = -1.0, -1
    for r in range(rows):
        if not used[r]:
            norm2 = dot_range(C[r], C[r], lo, hi)
            if norm2 > best:
                best, at = norm2, r
    return best, at


@njit(**JIT)
def pivoted_lq(C, rows, cols, steps, V, beta, used) -> float:
    """``steps`` Householder LQ steps on ``C[:rows, :cols]`` in place, each on the remaining row of largest norm.

    Afterwards ``C`` is ``C Q`` (Q = H_0 ... H_(steps-1)); its columns ``steps:``
    hold what the first ``steps`` pivot rows do not explain.  Returns the
    Frobenius norm of ``(C Q)[:, steps:]``, an upper bound of singular value
    ``steps`` of C (Weyl: ``(C Q)[:, :steps]`` has rank <= steps).
    """
    for r in range(rows):
        used[r] = False
    for k in range(min(steps, cols)):
        _, at = largest_row(C, rows, used, k, cols)
        if at < 0:
            break
        used[at] = True
        vk = V[k]
        b = row_reflector(C[at], k, cols, vk)
        beta[k] = b
        if b == 0.0:
            continue
        for r in range(rows):
            if not used[r]:  # a pivot row is zero from its step on
                reflect(C[r], vk, b, k, cols)
    left = 0.0
    for r in range(rows):
        left += dot_range(C[r], C[r], steps, cols)
    return math.sqrt(left)


@njit(**JIT)
def frobenius(A, m, n) -> float:
    """``||A[:m, :n]||_F``."""
    s = 0.0
    for i in range(m):
        s += dot_range(A[i], A[i], 0, n)
    return math.sqrt(s)


@njit(**JIT)
def lower_inverse_norm(L, m, X) -> float:
    """``||L^-1||_F`` of the lower triangle of ``L[:m, :m]`` (X (m, m): work, receives L^-1); inf if singular.

    Row by row: ``X[i] = (e_i - sum_k<i L[i, k] X[k]) / L[i, i]``.
    """
    total = 0.0
    for i in range(m):
        d = L[i, i]
        if d == 0.0 or d != d:
            return math.inf
        xi = X[i]
        for j in range(i + 1):
            xi[j] = 0.0
        xi[i] = 1.0
        for k in range(i):
            c = L[i, k]
            if c != 0.0:
                xk = X[k]
                for j in range(k + 1):
                    xi[j] -= c * xk[j]
        for j in range(i + 1):
            xi[j] /= d
        total += dot_range(xi, xi, 0, i + 1)
    return math.sqrt(total)


@njit(**JIT)
def forward_substitution(L, m, b, x) -> None:
    """Solve ``L[:m, :m] x = b`` (L lower triangular)."""
    for j in range(m):
        x[j] = (b[j] - dot_range(L[j], x, 0, j)) / L[j, j]


@njit(**JIT)
def _swap_columns(A, rows, p, q) -> None:
    for k in range(rows):
        t = A[k, p]
        A[k, p] = A[k, q]
        A[k, q] = t


@njit(**JIT)
def jacobi_svd(A, m, n, V, s) -> None:
    """SVD of ``A[:m, :n]`` by one-sided Jacobi (Hestenes) on its columns: ``A V = U diag(s)``.

    In place: A becomes ``U diag(s)`` (column j has norm s[j]); ``V[:n, :n]``
    receives the right singular vectors, ``s[:n]`` the singular values,
    descending, as ``np.linalg.svd`` orders them (for m < n the last n - m are
    zero to rounding and their vectors span the null space).  Every singular
    value to high relative accuracy.
    """
    for i in range(n):
        for j in range(n):
            V[i, j] = 1.0 if i == j else 0.0
    for _sweep in range(JACOBI_SWEEPS):
        rotated = False
        for p in range(n - 1):
            for q in range(p + 1, n):
                alpha = 0.0
                beta = 0.0
                gamma = 0.0
                for k in range(m):
                    alpha += A[k, p] * A[k, p]
                    beta += A[k, q] * A[k, q]
                    gamma += A[k, p] * A[k, q]
                if gamma == 0.0 or abs(gamma) <= JACOBI_TOL * math.sqrt(alpha * beta):
                    continue
                rotated = True
                c, sn = jacobi_rotation((beta - alpha) / (2.0 * gamma))
                rotate_columns(A, m, p, q, c, sn)
                rotate_columns(V, n, p, q, c, sn)
        if not rotated:
            break
    for j in range(n):
        acc = 0.0
        for k in range(m):
            acc += A[k, j] * A[k, j]
        s[j] = math.sqrt(acc)
    for j in range(n - 1):  # selection sort, descending, carrying the columns of A and V
        at = j
        for k in range(j + 1, n):
            if s[k] > s[at]:
                at = k
        if at != j:
            t = s[j]
            s[j] = s[at]
            s[at] = t
            _swap_columns(A, m, j, at)
            _swap_columns(V, n, j, at)
