"""Compiled feasible motions of loop equations block by block, where the limbs meet at a floating platform only.

The unit-free closure rows K of such a mechanism (:func:`pkm_dhj.compiled.loops.loop_equations`) are
bordered block diagonal: the rows of a limb's closures move that limb's own rates and the platform's
(the border columns, x) only,

    K = [D_1          B_1]
        [     ...     ...]
        [         D_k B_k]    (plus columns no closure moves: free rates).

``graph.feasible_motions`` takes null(K) from one factorization of the whole K (a Delta's 18 x 27: an LQ of
some 30 000 flops); here it is taken limb by limb (METHOD.md sec. 7, the same span):

* each block, a row-pivoted Householder LQ ``Pi D_i Q_i = [L_i 0; W_i L_i R_i]``, its rank r_i found as it
  goes (a pivot row of negligible norm ends it: a Delta's parallelogram rows have rank five of six), the
  remainder R_i negligible;
* the rows below the pivots, less W_i times the pivot rows, move the border alone: ``E_i x = 0``,
  ``E_i = B_bot - W_i B_top``;
* x = N_E u (N_E: the last columns of the LQ of the stacked E), and each limb's rates
  ``q_i = -Q_i[:, :r_i] Y_i x + Q_i[:, r_i:] z_i`` with ``Y_i = L_i^-1 B_top``;
* the columns ``Q_i[:, r_i:]`` are orthonormal and orthogonal to the x part ``[-Q Y N_E; N_E]``, which is made
  orthonormal by the Cholesky factor of its Gram matrix ``I + N_E^T (sum Y_i^T Y_i) N_E`` (eigenvalues >= 1).

C = [T N; S N] comes from the same pieces: each step's reflector is applied to the rows of [T; S] as it
comes (``G_i Q_i``), the x part is ``(G_B - sum G_i Q_i[:, :r_i] Y_i) N_E L_M^-T`` (``M = L_M L_M^T``).

Numpy decides whether K kept its rank from its singular values.  Here a certificate decides it: with
``a = max ||L_i^-1||_F``, ``w = max ||W_i||_F``, ``e = ||L_E^-1||_F``, ``b = ||B||_F``, every e with
``||e|| = 1`` has a solution of ``K' [q; x] = e`` (K' = K without the remainders) of norm at most
``xb = a (1 + b e (1 + w)) + e (1 + w)``, so ``s_min(K) >= 1 / xb - ||R||_F`` (Weyl) and
``s_max(K) <= ||K||_F``.  Where it does not decide, or the remainders, ``||K||_F xb`` or M's trace are too
large for the span to be the whole-matrix path's to rounding (see :data:`FAST_COND`, :data:`GRAM_MAX`), the
caller takes the whole-matrix path.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from .linalg import ALLOC, JIT, cholesky
from .svd import dot_range, largest_row, lower_inverse_norm, lq_rows, reflect, row_reflector

IDLE_COLUMN_TOL = 1e-14  # a rate moving no closure row, platform or actuator by more: an idle mobility alone
# a pivot row of norm below this times ||K||_F ends a block's LQ: the rest of its rows depend on the pivot rows,
# to rounding (a Delta's parallelogram rows leave 1e-18 to 6e-17); their remainder counts against the same bound
REMAINDER_TOL = 1e-14
# the block path's span must be the whole-matrix path's to rounding.  The block LQs and eliminations amplify
# rounding by at most about ||K||_F xb (an overestimate of K's condition number, by some 20 to 130 on random
# bordered matrices); the Cholesky factor of the x part's Gram matrix M by about lambda_max(M) <= trace(M),
# large where a limb's own block is nearly singular while K is not (a limb near its serial singularity)
FAST_COND = 1e6
GRAM_MAX = 1e3

BorderScratch = namedtuple("BorderScratch", "idle kept g_row Kb Gb Bb Vb used order Lw Xw Y w E PM S VE betaE XE M")


@njit(**ALLOC)
def make_border_scratch(m, n, rows, mb, nbc, nb) -> BorderScratch:
    """Scratch of :func:`bordered_motions`: K (m, n), [T; S] with ``rows`` rows, blocks of at most mb rows
    and nbc own columns, nb border columns."""
    mb1, nbc1, nb1 = max(mb, 1), max(nbc, 1), max(nb, 1)
    return BorderScratch(
        np.zeros(n, np.bool_),  # idle columns
        np.zeros(nb1, np.intp),  # the kept border columns
        np.zeros(rows, np.intp),  # the rows of [T; S] a block moves
        np.zeros((mb1, nbc1)),  # D_i, then its LQ
        np.zeros((rows, nbc1)),  # G_i, then G_i Q_i
        np.zeros((mb1, nb1)),  # B_i
        np.zeros((mb1, nbc1)),  # reflectors
        np.zeros(mb1, np.bool_),
        np.zeros(mb1, np.intp),  # pivot rows in order
        np.zeros((mb1, mb1)),  # L_i, rows in pivot order
        np.zeros((max(mb1, nb1), max(mb1, nb1))),  # work of lower_inverse_norm
        np.zeros((mb1, nb1)),  # Y_i
        np.zeros(mb1),  # a row of W_i
        np.zeros((max(m, 1), nb1)),  # E
        np.zeros((rows + nb1, nb1)),  # [P; sum Y^T Y], then times Q_E
        np.zeros((nb1, nb1)),
        np.zeros((max(m, 1), nb1)),  # reflectors of E's LQ
        np.zeros(max(m, 1)),
        np.zeros((nb1, nb1)),
        np.zeros((nb1, nb1)),  # the Gram matrix of the x part, then its Cholesky factor
    )


@njit(**JIT)
def idle_columns(K, G, idle) -> int:
    """Flag in ``idle`` the rates whose columns are zero in K and [T; S] (G) to rounding (none of their entries
    above :data:`IDLE_COLUMN_TOL`, NaN counting as above; a column's scan ends at its first such entry);
    returns the number of the others."""
    m, n = K.shape
    kept = 0
    for c in range(n):
        moves = False
        for i in range(m):
            if not abs(K[i, c]) <= IDLE_COLUMN_TOL:
                moves = True
                break
        if not moves:
            for a in range(G.shape[0]):
                if not abs(G[a, c]) <= IDLE_COLUMN_TOL:
                    moves = True
                    break
        idle[c] = not moves
        if moves:
            kept += 1
    return kept


@njit(**JIT)
def block_lq(Kb, mi, ni, Gb, rows, b, limit) -> int:
    """Row-pivoted Householder LQ of ``Kb[:mi, :ni]`` in place, its reflectors applied to ``Gb[:rows]``; stops
    where no remaining row has a norm above ``limit``.  Returns the rank r (pivot rows in ``b.order[:r]``;
    the other rows hold ``W L`` in their first r columns and the remainder after).

    :func:`~pkm_dhj.compiled.svd.pivoted_lq` with a stop on the remaining norm instead of a number of steps,
    and the pivot order kept.
    """
    used, order, V = b.used, b.order, b.Vb
    for r in range(mi):
        used[r] = False
    for k in range(min(mi, ni)):
        best, at = largest_row(Kb, mi, used, k, ni)
        if not best > limit * limit:
            return k
        used[at] = True
        order[k] = at
        vk = V[k]
        beta = row_reflector(Kb[at], k, ni, vk)
        if beta == 0.0:
            continue
        for r in range(mi):
            if not used[r]:
                reflect(Kb[r], vk, beta, k, ni)
        for r in range(rows):
            reflect(Gb[r], vk, beta, k, ni)
    return min(mi, ni)


@njit(**JIT)
def bordered_motions(lt, g, b) -> int:
    """C = [T N; S N] into g.Cb from the blocks of K (g.K, g.G as ``loop_equations`` left them; read only);
    returns its number of columns, or -1 where the certificate or the accuracy guards do not hold (the caller
    then takes the whole-matrix path).  ``lt``: the loop tables (blocks ``bb_*``, ``border``, ``free_cols``)."""
    K, G, Cb = g.K, g.G, g.Cb
    m, n = K.shape
    rows = G.shape[0]
    idle, kept, g_row = b.idle, b.kept, b.g_row
    Kb, Gb, Bb, Lw, Y, w, E, PM = b.Kb, b.Gb, b.Bb, b.Lw, b.Y, b.w, b.E, b.PM
    row_ptr, brows, col_ptr, bcols = lt.bb_row_ptr, lt.bb_rows, lt.bb_col_ptr, lt.bb_cols
    border, free_cols = lt.border, lt.free_cols
    n_kept = idle_columns(K, G, idle)
    norm2 = 0.0
    for i in range(m):
        for c in range(n):
            norm2 += K[i, c] * K[i, c]
    normK = math.sqrt(norm2)
    nb = 0
    for c in border:
        if not idle[c]:
            kept[nb] = c
            nb += 1
    P, Mx = PM[:rows], PM[rows : rows + nb]
    for a in range(rows + nb):
        for c in range(nb):
            PM[a, c] = 0.0
    nf, ne = 0, 0
    a_max, w_max, rem2, bnorm2 = 0.0, 0.0, 0.0, 0.0
    for blk in range(row_ptr.shape[0] - 1):
        mi = row_ptr[blk + 1] - row_ptr[blk]
        lo, hi = col_ptr[blk], col_ptr[blk + 1]
        ni = 0
        for kk in range(lo, hi):
            c = bcols[kk]
            if not idle[c]:
                for i in range(mi):
                    Kb[i, ni] = K[brows[row_ptr[blk] + i], c]
                ni += 1
        # the rows of [T; S] that the block's rates move (its actuator's: T moves the border only), compacted:
        # the other rows stay zero under the block's reflectors
        ng = 0
        for a in range(rows):
            moved = False
            for kk in range(lo, hi):
                if G[a, bcols[kk]] != 0.0 and not idle[bcols[kk]]:
                    moved = True
            if moved:
                g_row[ng] = a
                j = 0
                for kk in range(lo, hi):
                    if not idle[bcols[kk]]:
                        Gb[ng, j] = G[a, bcols[kk]]
                        j += 1
                ng += 1
        for i in range(mi):
            row = brows[row_ptr[blk] + i]
            for c in range(nb):
                Bb[i, c] = K[row, kept[c]]
                bnorm2 += Bb[i, c] * Bb[i, c]
        r = block_lq(Kb, mi, ni, Gb, ng, b, REMAINDER_TOL * normK)
        order, used = b.order, b.used
        if nf + ni - r > Cb.shape[1]:  # more motions than the generic structure has
            return -1
        # the null motions of the block alone: (G_i Q_i)[:, r:]
        for j in range(r, ni):
            for a in range(rows):
                Cb[a, nf] = 0.0
            for k in range(ng):
                Cb[g_row[k], nf] = Gb[k, j]
            nf += 1
        # L_i (pivot order), ||L_i^-1||_F, Y_i = L_i^-1 B_top
        for k in range(r):
            for j in range(k + 1):
                Lw[k, j] = Kb[order[k], j]
        if r:
            inv = lower_inverse_norm(Lw, r, b.Xw)
            if not inv < math.inf:
                return -1
            a_max = max(a_max, inv)
        for c in range(nb):
            for k in range(r):
                acc = Bb[order[k], c]
                for j in range(k):
                    acc -= Lw[k, j] * Y[j, c]
                Y[k, c] = acc / Lw[k, k]
        # the x part: P -= (G_i Q_i)[:, :r] Y_i, sum Y_i^T Y_i
        for a in range(ng):
            for c in range(nb):
                acc = 0.0
                for k in range(r):
                    acc += Gb[a, k] * Y[k, c]
                P[g_row[a], c] -= acc
        for c1 in range(nb):
            for c2 in range(nb):
                acc = 0.0
                for k in range(r):
                    acc += Y[k, c1] * Y[k, c2]
                Mx[c1, c2] += acc
        # the rows below the pivots: their remainder, W (w L = their first r entries) and E = B_bot - W B_top
        wn2 = 0.0
        for i in range(mi):
            if used[i]:  # a pivot row
                continue
            rem2 += dot_range(Kb[i], Kb[i], r, ni)
            for k in range(r - 1, -1, -1):
                acc = Kb[i, k]
                for j in range(k + 1, r):
                    acc -= w[j] * Lw[j, k]
                w[k] = acc / Lw[k, k]
                wn2 += w[k] * w[k]
            if ne >= E.shape[0]:
                return -1
            for c in range(nb):
                acc = Bb[i, c]
                for k in range(r):
                    acc -= w[k] * Bb[order[k], c]
                E[ne, c] = acc
            ne += 1
        w_max = max(w_max, math.sqrt(wn2))
    for kk in range(free_cols.shape[0]):
        c = free_cols[kk]
        if not idle[c] and nf < Cb.shape[1]:
            for a in range(rows):
                Cb[a, nf] = G[a, c]
            nf += 1
    if ne > nb or nf + nb - ne != n_kept - lt.n_rank:
        return -1
    for a in range(rows):
        for c in range(nb):
            P[a, c] += G[a, kept[c]]
    # x in null(E): the LQ of E, its reflectors applied to the rows of P and of sum Y^T Y
    e_inv = 0.0
    if ne:
        lq_rows(E, ne, nb, PM, rows + nb, b.VE, b.betaE)
        e_inv = lower_inverse_norm(E, ne, b.XE)
        if not e_inv < math.inf:
            return -1
    rem = math.sqrt(rem2)
    bound = a_max * (1.0 + math.sqrt(bnorm2) * e_inv * (1.0 + w_max)) + e_inv * (1.0 + w_max)
    # the certificate (K keeps its rank: s_min / s_max >= tol), and the accuracy guards
    if not (1.0 / bound - rem >= lt.tol * normK and rem <= REMAINDER_TOL * normK and bound * normK <= FAST_COND):
        return -1
    # M = I + (Q_E^T (sum Y^T Y) Q_E)[ne:, ne:]: the rows of (sum Y^T Y) Q_E, transposed, times Q_E again
    S, M = b.S, b.M
    for c1 in range(nb):
        for c2 in range(nb):
            S[c1, c2] = Mx[c2, c1]
    for k in range(ne):
        if b.betaE[k] != 0.0:
            for c in range(nb):
                reflect(S[c], b.VE[k], b.betaE[k], k, nb)
    k_E = nb - ne
    trace = 0.0
    for i in range(k_E):
        for j in range(k_E):
            M[i, j] = S[ne + i, ne + j] + (1.0 if i == j else 0.0)
        trace += M[i, i]
    if not trace <= GRAM_MAX or not cholesky(M, k_E):  # (its rounding, eps lambda_max(M), would reach C)
        return -1
    # C's x part: (P Q_E)[:, ne:] L^-T, row by row (c L^T = p)
    for a in range(rows):
        for j in range(k_E):
            acc = P[a, ne + j]
            for k in range(j):
                acc -= M[j, k] * Cb[a, nf + k]
            Cb[a, nf + j] = acc / M[j, j]
    return nf + k_E
