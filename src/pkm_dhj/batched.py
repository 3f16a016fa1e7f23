"""Small dense linear algebra, vectorised over a leading batch axis.

NumPy's stacked LAPACK calls (``svd``, ``qr``) cost a few microseconds per
6 x 6 matrix; the loops here run over the (at most six) columns instead of
over the poses.  For the QR of the limb screw problems this is only modestly
faster: measured at N = 1024 (factor and apply Q to the needed columns,
against ``np.linalg.qr(mode="complete")`` and a product), 1.07x for 6 x 5,
1.15x for 5 x 3 and 1.6x for 6 x 2 matrices.
"""

from __future__ import annotations

import numpy as np


def cross(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
    """Cross product of 3-vectors along ``axis`` (broadcasting), like ``np.cross``."""
    if axis in (-1, a.ndim - 1) and axis in (-1, b.ndim - 1):
        a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
        b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
        out = np.empty(np.broadcast_shapes(a.shape, b.shape))
        out[..., 0] = a1 * b2 - a2 * b1
        out[..., 1] = a2 * b0 - a0 * b2
        out[..., 2] = a0 * b1 - a1 * b0
        return out
    a = np.moveaxis(a, axis, 0)
    b = np.moveaxis(b, axis, 0)
    out = np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])
    return np.moveaxis(out, 0, axis)


def det(M: np.ndarray) -> np.ndarray:
    """Determinants of square matrices M (N, k, k): closed forms for k <= 3, LAPACK above."""
    k = M.shape[-1]
    if k == 1:
        return M[:, 0, 0].copy()
    if k == 2:
        return M[:, 0, 0] * M[:, 1, 1] - M[:, 0, 1] * M[:, 1, 0]
    if k == 3:
        return np.einsum("ni,ni->n", M[:, 0], cross(M[:, 1], M[:, 2]))
    return np.linalg.det(M)


def row_of_inverse_upper(R: np.ndarray, row: int) -> np.ndarray:
    """Row ``row`` of the inverse of upper-triangular matrices R (N, n, n) -> (N, n).

    Solves ``R^T x = e_row`` by forward substitution.
    """
    N, n, _ = R.shape
    x = np.zeros((N, n))
    diag = np.einsum("nii->ni", R)
    for i in range(n):
        rhs = (1.0 if i == row else 0.0) - np.einsum("nj,nj->n", R[:, :i, i], x[:, :i])
        x[:, i] = np.divide(rhs, diag[:, i], out=np.full(N, np.nan), where=diag[:, i] != 0.0)
    return x


def diagonal_ratio(R: np.ndarray) -> np.ndarray:
    """Smallest over largest |R_kk| of triangular factors (N, n, n): a rank indicator."""
    d = np.abs(np.einsum("nii->ni", R))
    top = d.max(axis=1)
    return np.divide(d.min(axis=1), top, out=np.zeros_like(top), where=top > 0)


def householder_reflectors(A: np.ndarray):
    """Householder QR of A (N, m, n), n <= m, without forming Q.

    Returns ``(V, beta, R)``: reflector vectors ``V[:, k]`` (N, m) (zero above
    row k), their factors ``beta`` (N, n) and the triangle R (N, n, n), with
    ``Q = H_0 H_1 ... H_{n-1}``, ``H_k = I - beta_k v_k v_k^T``.
    """
    N, m, n = A.shape
    R = np.array(A, dtype=float, copy=True)
    V = np.zeros((N, n, m))
    beta = np.zeros((N, n))
    for k in range(min(n, m - 1)):
        x = R[:, k:, k]
        norm = np.sqrt(np.einsum("ni,ni->n", x, x))
        alpha = -np.where(x[:, 0] >= 0.0, 1.0, -1.0) * norm
        v = x.copy()
        v[:, 0] -= alpha
        vv = np.einsum("ni,ni->n", v, v)
        b = np.divide(2.0, vv, out=np.zeros_like(vv), where=vv > 0.0)
        R[:, k:, k:] -= (b[:, None] * v)[:, :, None] * np.einsum("ni,nij->nj", v, R[:, k:, k:])[:, None, :]
        V[:, k, k:] = v
        beta[:, k] = b
    return V, beta, np.triu(R[:, :n, :n])


def apply_q(V: np.ndarray, beta: np.ndarray, X: np.ndarray) -> np.ndarray:
    """``Q X`` for the Q of :func:`householder_reflectors` and X (N, m, k)."""
    out = np.array(X, dtype=float, copy=True)
    for k in range(V.shape[1] - 1, -1, -1):
        v = V[:, k]
        out -= (beta[:, k, None] * v)[:, :, None] * np.einsum("ni,nij->nj", v, out)[:, None, :]
    return out
