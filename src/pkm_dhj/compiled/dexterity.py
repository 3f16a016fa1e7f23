"""Compiled J_pa from the limbs' screw systems: eq. 8, eq. 12 or eq. 14, kappa, status and mode per pose.

The arithmetic is that of :mod:`pkm_dhj.jacobian` (tree screws, closure
wrenches, :func:`pkm_dhj.screws.reciprocal_bases`), :mod:`pkm_dhj.homogeneous`
and :func:`pkm_dhj.analysis.evaluate` (see there for the equations, units and
status rules), one pose at a time, from the flat tables of
:mod:`pkm_dhj.compiled.tables`.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from .linalg import (
    ALLOC,
    INLINE,
    JIT,
    KERNEL,
    byref,
    det,
    gram,
    householder_bases,
    lu_det,
    lu_factor,
    lu_solve,
    product,
    singular_values,
    sym_eigvals,
    unowned,
    upper_ratio,
)
from .pose import REVOLUTE, frame_world

SINGULAR_TOL = 1e-10  # as analysis.SINGULAR_TOL
KAPPA_MAX = 1e10  # as analysis.KAPPA_MAX
GRAM_KAPPA_MAX = 10.0  # as analysis.GRAM_KAPPA_MAX
LIMB_TOL = 1e-4  # as jacobian.LIMB_TOL
# status codes (analysis.STATUS)
OK, SINGULAR_LIMB, SINGULAR_CONSTRAINT, SINGULAR_ACTUATION, SINGULAR_POINTS, MODE_CHANGE = 0, 2, 3, 4, 5, 7
# direction codes of the closure wrench table (tables.DIRECTIONS)
EX, EY, EZ, AXIS, U, V, AXIS2, NORMAL12 = 0, 1, 2, 3, 4, 5, 6, 7


@njit(**INLINE)
def direction(axis, axis2, u, v, code, R1, R2, a1, a2, out) -> None:
    """World direction named in the closure wrench table (``Closure._direction``); a1, a2: work space."""
    if code <= EZ:
        for a in range(3):
            out[a] = R1[a, code]
        return
    if code == AXIS2:
        for a in range(3):
            out[a] = R2[a, 0] * axis2[0] + R2[a, 1] * axis2[1] + R2[a, 2] * axis2[2]
        return
    if code == NORMAL12:
        for a in range(3):
            a1[a] = R1[a, 0] * axis[0] + R1[a, 1] * axis[1] + R1[a, 2] * axis[2]
            a2[a] = R2[a, 0] * axis2[0] + R2[a, 1] * axis2[1] + R2[a, 2] * axis2[2]
        out[0] = a1[1] * a2[2] - a1[2] * a2[1]
        out[1] = a1[2] * a2[0] - a1[0] * a2[2]
        out[2] = a1[0] * a2[1] - a1[1] * a2[0]
        norm = math.sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2])
        for a in range(3):
            out[a] /= norm
        return
    local = axis if code == AXIS else (u if code == U else v)
    for a in range(3):
        out[a] = R1[a, 0] * local[0] + R1[a, 1] * local[1] + R1[a, 2] * local[2]


@njit(**INLINE)  # (one call site: inlined, its call cost more than its arithmetic)
def tree_screws(lo, hi, l_joint, l_sign, l_kind, R, p, axis, origin, S) -> int:
    """Unit twists of a limb's tree joints (entries lo:hi) at O' as the columns of S (6, n_t); returns n_t."""
    n = 0
    for s in range(lo, hi):
        j = l_joint[s]
        sign = l_sign[s]
        ax, ay, az = axis[j, 0], axis[j, 1], axis[j, 2]
        if l_kind[s] == REVOLUTE:
            dx, dy, dz = p[j, 0] - origin[0], p[j, 1] - origin[1], p[j, 2] - origin[2]
            S[0, n] = sign * (dy * az - dz * ay)
            S[1, n] = sign * (dz * ax - dx * az)
            S[2, n] = sign * (dx * ay - dy * ax)
            S[3, n] = sign * ax
            S[4, n] = sign * ay
            S[5, n] = sign * az
        else:
            S[0, n], S[1, n], S[2, n] = sign * ax, sign * ay, sign * az
            S[3, n], S[4, n], S[5, n] = 0.0, 0.0, 0.0
        n += 1
    return n


@njit(**INLINE)  # (one call site: inlined, its call cost more than its arithmetic)
def closure_wrenches(lo, hi, w_dir, w_couple, axis, axis2, u, v, R1, R2, p2, origin, W, d, a1, a2) -> int:
    """The implicit joint's constraint wrenches (table entries lo:hi) at O' as the columns of W (6, m)."""
    m = 0
    ax, ay, az = p2[0] - origin[0], p2[1] - origin[1], p2[2] - origin[2]
    for k in range(lo, hi):
        direction(axis, axis2, u, v, w_dir[k], R1, R2, a1, a2, d)
        if w_couple[k]:
            for a in range(3):
                W[a, m] = 0.0
                W[3 + a, m] = d[a]
        else:
            for a in range(3):
                W[a, m] = d[a]
            W[3, m] = ay * d[2] - az * d[1]
            W[4, m] = az * d[0] - ax * d[2]
            W[5, m] = ax * d[1] - ay * d[0]
        m += 1
    return m


@njit(**INLINE)  # (one call site: inlined, its call cost more than its arithmetic)
def three_row_bases(M, n, actuated, Y, y_a, C) -> float:
    """Closed forms of ``_three_row_bases`` for 3 x n matrices (n = 2, 3); returns the rank measure.

    C (3, 3): work space for the columns' cross products.
    """
    c0, c1 = M[:3, 0], M[:3, 1]
    n0 = math.sqrt(c0[0] * c0[0] + c0[1] * c0[1] + c0[2] * c0[2])
    n1 = math.sqrt(c1[0] * c1[0] + c1[1] * c1[1] + c1[2] * c1[2])
    c01, c12, c20 = C[0], C[1], C[2]
    c01[0] = c0[1] * c1[2] - c0[2] * c1[1]
    c01[1] = c0[2] * c1[0] - c0[0] * c1[2]
    c01[2] = c0[0] * c1[1] - c0[1] * c1[0]
    if n == 2:
        area = math.sqrt(c01[0] * c01[0] + c01[1] * c01[1] + c01[2] * c01[2])
        scale = area if area > 0.0 else 1.0
        for a in range(3):
            Y[a, 0] = c01[a] / scale
        if actuated >= 0:
            g00, g11 = n0**2, n1**2
            g01 = c0[0] * c1[0] + c0[1] * c1[1] + c0[2] * c1[2]
            det = g00 * g11 - g01 * g01
            a_, b_ = (g11, -g01) if actuated == 0 else (-g01, g00)
            for a in range(3):
                y_a[a] = (a_ * c0[a] + b_ * c1[a]) / det
        return area / (n0 * n1)
    c2 = M[:3, 2]
    n2 = math.sqrt(c2[0] * c2[0] + c2[1] * c2[1] + c2[2] * c2[2])
    c12[0] = c1[1] * c2[2] - c1[2] * c2[1]
    c12[1] = c1[2] * c2[0] - c1[0] * c2[2]
    c12[2] = c1[0] * c2[1] - c1[1] * c2[0]
    c20[0] = c2[1] * c0[2] - c2[2] * c0[1]
    c20[1] = c2[2] * c0[0] - c2[0] * c0[2]
    c20[2] = c2[0] * c0[1] - c2[1] * c0[0]
    det = c0[0] * c12[0] + c0[1] * c12[1] + c0[2] * c12[2]
    if actuated >= 0:
        row = c12 if actuated == 0 else (c20 if actuated == 1 else c01)
        for a in range(3):
            y_a[a] = row[a] / det
    return abs(det) / (n0 * n1 * n2)


@njit(**JIT)
def unit_free(J, m, L, out) -> None:
    """J (m, 6) with its linear columns times L and unit rows (``analysis._unit_free``)."""
    for i in range(m):
        s = 0.0
        for k in range(6):
            x = J[i, k] * L if k < 3 else J[i, k]
            out[i, k] = x
            s += x * x
        norm = math.sqrt(s)
        if norm > 0.0:
            for k in range(6):
                out[i, k] /= norm


@njit(**JIT)
def gram_singular_values(M, k, G, work, out) -> None:
    """Singular values of ``M[:k, :k]``, descending (``analysis.singular_values``).

    From the eigenvalues of M^T M where the condition number is below
    :data:`GRAM_KAPPA_MAX` (relative accuracy eps kappa^2 / 2), by a one-sided
    Jacobi SVD of M elsewhere.
    """
    gram(M, k, k, G)
    sym_eigvals(G, k, out)
    for i in range(k):
        out[i] = math.sqrt(max(out[i], 0.0))
    if not (out[k - 1] * GRAM_KAPPA_MAX > out[0]):
        singular_values(M, k, k, work, out)


Scratch = namedtuple(
    "Scratch",
    "C a1 a2 S W M Y Rq V beta x y_a d R1 R2 p1 p2 Rpl ppl D Dw piv J Jn A G rhs Mm Gram work s s_ok limb_sign",
)


@njit(**ALLOC)
def make_scratch(m_J, n_limbs) -> Scratch:
    """Scratch arrays of one pose (``m_J`` rows of J, ``n_limbs`` limbs), allocated once per batch."""
    return Scratch(
        np.zeros((3, 3)),
        np.zeros(3),
        np.zeros(3),
        np.zeros((6, 6)),
        np.zeros((6, 6)),
        np.zeros((6, 6)),
        np.zeros((6, 7)),
        np.zeros((6, 6)),
        np.zeros((6, 6)),
        np.zeros(6),
        np.zeros(6),
        np.zeros(6),
        np.zeros(3),
        np.zeros((3, 3)),
        np.zeros((3, 3)),
        np.zeros(3),
        np.zeros(3),
        np.zeros((3, 3)),
        np.zeros(3),
        np.zeros((6, 6)),
        np.zeros((6, 6)),
        np.zeros(max(m_J, 6), np.int64),
        np.zeros((m_J, 6)),
        np.zeros((m_J, 6)),
        np.zeros((6, 6)),
        np.zeros((6, 6)),
        np.zeros(6),
        np.zeros((6, 6)),
        np.zeros((6, 6)),
        np.zeros((max(m_J, 6), 6)),
        np.zeros(6),
        np.zeros(6),
        np.zeros(max(n_limbs, 1), np.int64),
    )


@njit(**JIT)
def limb_rows(lt, R, p, axis, R_p, origin, w) -> int:
    """The rows of J (w.J) from every limb's screw system, and each limb's branch sign (w.limb_sign).

    Returns the first limb whose joint screws are dependent (-1 if none: the
    rows are then complete).
    """
    f = lt.f
    l_ptr, l_joint, l_sign, l_kind = lt.l_ptr, lt.l_joint, lt.l_sign, lt.l_kind
    l_closure, l_actuated, l_act_row, l_has_mode, l_mode_basis, l_mode_rows = (
        lt.l_closure,
        lt.l_actuated,
        lt.l_act_row,
        lt.l_has_mode,
        lt.l_mode_basis,
        lt.l_mode_rows,
    )
    c_joint1, c_R1, c_p1, c_joint2, c_R2, c_p2 = lt.c_joint1, lt.c_R1, lt.c_p1, lt.c_joint2, lt.c_R2, lt.c_p2
    c_axis, c_axis2, c_u, c_v, w_ptr, w_dir, w_couple = (
        lt.c_axis,
        lt.c_axis2,
        lt.c_u,
        lt.c_v,
        lt.w_ptr,
        lt.w_dir,
        lt.w_couple,
    )
    plat_joint, plat_R, plat_p = lt.plat_joint, lt.plat_R, lt.plat_p
    C, a1, a2, S, W, M, Y, Rq, V = w.C, w.a1, w.a2, w.S, w.W, w.M, w.Y, w.Rq, w.V
    beta, x, y_a, d, R1, R2, p1, p2 = w.beta, w.x, w.y_a, w.d, w.R1, w.R2, w.p1, w.p2
    Rpl, ppl, D, Dw, A, piv, J, limb_sign = w.Rpl, w.ppl, w.D, w.Dw, w.A, w.piv, w.J, w.limb_sign
    J[:, :] = 0.0
    row_c = f
    for limb in range(l_ptr.shape[0] - 1):
        nt = tree_screws(l_ptr[limb], l_ptr[limb + 1], l_joint, l_sign, l_kind, R, p, axis, origin, S)
        c = l_closure[limb]
        act = l_actuated[limb]
        if c >= 0:
            frame_world(c_joint1[c], c_R1[c], c_p1[c], R, p, R_p, origin, R1, p1)
            frame_world(c_joint2[c], c_R2[c], c_p2[c], R, p, R_p, origin, R2, p2)
            m = closure_wrenches(
                w_ptr[c], w_ptr[c + 1], w_dir, w_couple, c_axis[c], c_axis2[c], c_u[c], c_v[c], R1, R2, p2,
                origin, W, d, a1, a2,
            )  # fmt: skip
            for a in range(m):
                for b in range(nt):
                    acc = 0.0
                    for k in range(6):
                        acc += W[k, a] * S[k, b]
                    M[a, b] = acc
        else:
            m = 6
            for a in range(6):
                for b in range(nt):
                    M[a, b] = S[a, b]
        n_c = m - nt
        if c >= 0 and m == 3 and (nt == 2 or nt == 3):
            conditioning = three_row_bases(M, nt, act, Y, y_a, C)
            if act >= 0:
                for a in range(m):
                    Y[a, n_c] = y_a[a]
        else:
            householder_bases(M, m, nt, act, Y, Rq, V, beta, x)
            conditioning = upper_ratio(Rq, M, m, nt) if nt else 1.0
        # the limb's wrenches W Y (Y alone without a closure): constraint rows, then the actuation row
        for col in range(n_c + (1 if act >= 0 else 0)):
            target = row_c + col if col < n_c else l_act_row[limb]
            for k in range(6):
                if c >= 0:
                    acc = 0.0
                    for a in range(m):
                        acc += W[k, a] * Y[a, col]
                    J[target, k] = acc
                else:
                    J[target, k] = Y[k, col]
        row_c += n_c
        limb_sign[limb] = 0
        if l_has_mode[limb] and nt:
            m_mode = m
            task_rows = c < 0 and l_mode_rows[limb, 0] >= 0  # (Limb.mode_rows)
            if c >= 0:
                Ml = M
            elif task_rows:  # the rows of the tree screws that are the task coordinates' rates
                for b in range(nt):
                    for a in range(nt):
                        D[a, b] = S[l_mode_rows[limb, a], b]
                Ml = D
                m_mode = nt
            else:  # the tree screws in platform axes
                frame_world(plat_joint, plat_R, plat_p, R, p, Rpl, ppl, Rpl, ppl)
                for b in range(nt):
                    for a in range(3):
                        D[a, b] = Rpl[0, a] * S[0, b] + Rpl[1, a] * S[1, b] + Rpl[2, a] * S[2, b]
                        D[3 + a, b] = Rpl[0, a] * S[3, b] + Rpl[1, a] * S[4, b] + Rpl[2, a] * S[5, b]
                Ml = D
            for a in range(nt):
                for b in range(nt):
                    acc = 0.0
                    for k in range(m_mode):
                        acc += l_mode_basis[limb, k, a] * Ml[k, b]
                    Dw[a, b] = acc
            dt = det(Dw, nt, A, piv)
            limb_sign[limb] = 1 if dt > 0.0 else (-1 if dt < 0.0 else 0)
            if task_rows:  # (jacobian.task_conditioning: |det D| = |det B^T D|)
                norms = 1.0
                for b in range(nt):
                    s2 = 0.0
                    for a in range(nt):
                        s2 += D[a, b] * D[a, b]
                    norms *= math.sqrt(s2)
                conditioning = min(conditioning, abs(dt) / norms if norms > 0.0 else 0.0)
        if conditioning < LIMB_TOL:
            return limb
    return -1


@njit(**JIT)
def classify(f, m_J, L, w) -> tuple[int, bool]:
    """OK, or the kind of singularity of J (w.J, m_J x 6) at a pose (``analysis._maybe_singular``, then which),
    and whether w.A and w.piv hold the LU factors of a square J (for :func:`eq12_factored`)."""
    J, Jn, Gram, A, piv, work, s = w.J, w.Jn, w.Gram, w.A, w.piv, w.work, w.s
    six = J.shape[1]  # a variable, not the literal 6: a literal argument would compile the helpers again
    if m_J == 6:
        prod = 1.0
        for a in range(6):
            r2 = 0.0
            w2 = 0.0
            for k in range(3):
                r2 += J[a, k] * J[a, k]
                w2 += J[a, 3 + k] * J[a, 3 + k]
            norm = math.sqrt(L**2 * r2 + w2)
            prod *= norm if norm > 0.0 else 1.0
        determinant = det(J, six, A, piv)
        factored = determinant != 0.0  # (det is 0 where the LU met a zero pivot)
        measure = abs(determinant) * L**3 / prod
    else:
        factored = False
        unit_free(J, m_J, L, Jn)
        gram(Jn, m_J, six, Gram)
        measure = math.sqrt(abs(det(Gram, six, A, piv)))
    if not measure < 1e3 * SINGULAR_TOL * m_J**3:
        return OK, factored
    unit_free(J, m_J, L, Jn)
    k_s = singular_values(Jn, m_J, six, work, s)
    if not s[k_s - 1] < SINGULAR_TOL * s[0]:
        return OK, factored
    lost = False
    rc = 6 - f
    n_c_rows = m_J - f
    if n_c_rows and rc > 0:
        unit_free(J[f:], n_c_rows, L, Jn)
        k_c = singular_values(Jn, n_c_rows, six, work, s)
        lost = s[min(rc, k_c) - 1] / s[0] < SINGULAR_TOL
    return (SINGULAR_CONSTRAINT if lost else SINGULAR_ACTUATION), factored


@njit(**JIT)
def eq12_factored(J_pa0, f, m_J, R_p, want_J_pa, factored, w) -> tuple[bool, int]:
    """Eq. 12 at a pose: M = J_pa0 Ad^T (J^T J)^-1 J_a^T, its singular values (w.s_ok, those of J_pa)
    and J_pa = M^-1 (w.Mm, when wanted); returns whether J_pa is regular and the sign of det(M).

    ``factored``: w.A and w.piv hold the LU factors of the square J already (:func:`classify`'s).
    """
    J, A, piv, rhs, G, D = w.J, w.A, w.piv, w.rhs, w.G, w.D
    Mm, Gram, work, s, s_ok, Dw = w.Mm, w.Gram, w.work, w.s, w.s_ok, w.Dw
    six = A.shape[0]  # 6, as a variable (see classify)
    if not factored:
        if m_J == 6:
            for a in range(6):
                for b in range(6):
                    A[a, b] = J[a, b]
        else:
            gram(J, m_J, six, A)
        lu_factor(A, six, piv)
    for col in range(f):
        for a in range(6):
            rhs[a] = (1.0 if a == col else 0.0) if m_J == 6 else J[col, a]
        lu_solve(A, six, piv, rhs)
        for a in range(6):
            G[a, col] = rhs[a]
    for q in range(f):
        for a in range(3):  # the point row in R' axes: [R e; R (p x e)]
            D[q, a] = R_p[a, 0] * J_pa0[q, 0] + R_p[a, 1] * J_pa0[q, 1] + R_p[a, 2] * J_pa0[q, 2]
            D[q, 3 + a] = R_p[a, 0] * J_pa0[q, 3] + R_p[a, 1] * J_pa0[q, 4] + R_p[a, 2] * J_pa0[q, 5]
    product(D, G, f, six, f, Mm)
    gram_singular_values(Mm, f, Gram, work, s)
    good = s[f - 1] > s[0] / KAPPA_MAX
    for k in range(f):
        s_ok[k] = 1.0 / s[f - 1 - k]
    # the sign of det(M) from its LU (as np.linalg.det): a cofactor expansion of M, whose entries grow as
    # 1 / s_min next to a singularity while det(M) does not, would lose its sign to cancellation there
    for a in range(f):
        for b in range(f):
            Dw[a, b] = Mm[a, b]
    dt = lu_det(Dw, f, piv) if lu_factor(Dw, f, piv) else 0.0
    if good and want_J_pa:
        for col in range(f):
            for a in range(f):
                rhs[a] = 1.0 if a == col else 0.0
            lu_solve(Dw, f, piv, rhs)
            for a in range(f):
                Mm[a, col] = rhs[a]
    return good, 1 if dt > 0.0 else (-1 if dt < 0.0 else 0)


@njit(**JIT)
def eq12_square(lt, R_p, w) -> tuple[bool, int]:
    """Eq. 12 of a 6-DOF mechanism (J = J_a square, w.A and w.piv its LU from :func:`classify`): J_pa itself
    (w.Mm) and its singular values (w.s_ok); returns whether J_pa is regular and the sign of det(M).

    With J square, M = J_pa0 Ad^T J^-1, so J_pa = M^-1 = J Ad^-T J_pa0^-1, Ad^-T = diag(R, R) (R: the
    platform's orientation) and J_pa0^-1 computed once (``tables._square_rows``): one 6 x 6 product where
    :func:`eq12_factored` solves six systems, and det(M) = det(J_pa0) / det(J) (the sign of det J from its LU).
    """
    J, D, Mm, Gram, work, s_ok = w.J, w.D, w.Mm, w.Gram, w.work, w.s_ok
    inverse = lt.J_pa0_inverse
    f = lt.f  # 6, as a variable (see classify)
    for i in range(6):  # J diag(R, R)
        for a in range(3):
            D[i, a] = J[i, 0] * R_p[0, a] + J[i, 1] * R_p[1, a] + J[i, 2] * R_p[2, a]
            D[i, 3 + a] = J[i, 3] * R_p[0, a] + J[i, 4] * R_p[1, a] + J[i, 5] * R_p[2, a]
    product(D, inverse, f, f, f, Mm)
    gram_singular_values(Mm, f, Gram, work, s_ok)
    good = s_ok[f - 1] > s_ok[0] / KAPPA_MAX
    dt = lu_det(w.A, f, w.piv) * lt.J_pa0_sign
    return good, 1 if dt > 0.0 else (-1 if dt < 0.0 else 0)


@njit(**JIT)
def eq14(f, independent, w) -> tuple[bool, int]:
    """Eq. 14 at a pose: J_pa = J_vv - J_vw J_ww^-1 J_wv (w.Mm) and its singular values (w.s_ok); returns
    whether J_pa is regular and the sign of its determinant (0 where J_ww is singular)."""
    J, D, work, s, piv = w.J, w.D, w.work, w.s, w.piv
    rhs, G, Mm, Gram, s_ok, Dw = w.rhs, w.G, w.Mm, w.Gram, w.s_ok, w.Dw
    # f = 3 (eq. 14 is for 3-DOF mechanisms), passed as a variable (see classify)
    v0, w0 = (0, 3) if independent == 0 else (3, 0)
    for a in range(3):
        for b in range(3):
            D[a, b] = J[f + a, w0 + b]
    singular_values(D, f, f, work, s)
    if not s[2] > 1e-12 * s[0]:
        return False, 0
    lu_factor(D, f, piv)
    for col in range(3):
        for a in range(3):
            rhs[a] = J[f + a, v0 + col]
        lu_solve(D, f, piv, rhs)
        for a in range(3):
            G[a, col] = rhs[a]
    for a in range(3):
        for b in range(3):
            acc = J[a, v0 + b]
            for k in range(3):
                acc -= J[a, w0 + k] * G[k, b]
            Mm[a, b] = acc
    gram_singular_values(Mm, f, Gram, work, s_ok)
    good = s_ok[2] > s_ok[0] / KAPPA_MAX
    dt = det(Mm, f, Dw, piv)
    return good, 1 if dt > 0.0 else (-1 if dt < 0.0 else 0)


@njit(**INLINE)
def mode_code(sign, l_ptr, l_has_mode, limb_sign) -> int:
    """The mode code (``analysis._mode_code``): det(J_pa) sign, then one bit per limb branch sign; -1 if
    any sign is 0."""
    mc = 1 if sign < 0 else 0
    undetermined = sign == 0
    bit = 2
    for limb in range(l_ptr.shape[0] - 1):
        if not (l_has_mode[limb] and l_ptr[limb + 1] > l_ptr[limb]):
            continue
        if limb_sign[limb] < 0:
            mc += bit
        if limb_sign[limb] == 0:
            undetermined = True
        bit *= 2
    return -1 if undetermined else mc


@njit(**KERNEL)
def evaluate_limbs(lt, fk, state, code, out, want_J_pa, ref_mode) -> None:
    """J_pa, singular values, kappa, status code and mode code of every pose whose code is still 0.

    ``fk``: the placements (R, p, axes) and ``state`` the platform poses (R, p, angles) of the solved poses;
    ``out``: J_pa, the singular values, kappa, the mode and ``which`` (see :func:`evaluate_limb_pose`).
    """
    ltr = byref(lt)
    fkR, fkp, fkax = unowned(fk)
    R_s, p_s, _ = unowned(state)
    code = unowned(code)
    out = unowned(out)
    owned = make_scratch(ltr.f + ltr.n_constraint_rows, ltr.l_ptr.shape[0] - 1)
    w = byref(owned)
    for i in range(fkR.shape[0]):
        if code[i] == OK:
            evaluate_limb_pose(ltr, w, fkR[i], fkp[i], fkax[i], R_s[i], p_s[i], i, code, out, want_J_pa, ref_mode)
    # the arrays behind the unowned aliases stay alive up to here
    if fkR.shape[0]:
        code[0] += 0 * owned.J.size


@njit(**JIT)
def evaluate_limb_pose(lt, w, R, p, axis, R_p, p_p, i, code, out, want_J_pa, ref_mode) -> None:
    """Pose ``i`` of :func:`evaluate_limbs`: placements R, p, axis, platform pose R_p, p_p; ``w``: the scratch.

    Writes ``code[i]`` and row i of ``out`` (J_pa, singular values, kappa, mode, ``which``: the limb of a
    ``singular-limb``; for ``singular-actuation`` 0 (J loses rank) or 1 (eq. 14: J_ww singular)).
    """
    J_pa, sv, kappa, mode, which = out
    f, m_J, L, method = lt.f, lt.f + lt.n_constraint_rows, lt.length_scale, lt.method
    limb = limb_rows(lt, R, p, axis, R_p, p_p, w)
    if limb >= 0:
        code[i] = SINGULAR_LIMB
        which[i] = limb
        return
    kind, factored = classify(f, m_J, L, w)
    if kind != OK:
        code[i] = kind
        which[i] = 0
        return
    if method == 0 and factored and lt.J_pa0_sign != 0:
        good, sign = eq12_square(lt, R_p, w)
    elif method == 0:
        good, sign = eq12_factored(lt.J_pa0, f, m_J, R_p, want_J_pa, factored, w)
    else:
        good, sign = eq14(f, lt.independent, w)
    mc = mode_code(sign, lt.l_ptr, lt.l_has_mode, w.limb_sign)
    if good:
        mode[i] = mc
    if good and ref_mode >= 0 and mc >= 0 and mc != ref_mode:
        code[i] = MODE_CHANGE
        return
    if not good:
        code[i] = SINGULAR_POINTS if method == 0 else SINGULAR_ACTUATION
        which[i] = 1
        return
    store(f, w.s_ok, w.Mm, want_J_pa, sv[i], kappa, i, J_pa)


@njit(**INLINE)
def store(f, s_ok, Mm, want_J_pa, sv_i, kappa, i, J_pa) -> None:
    """The singular values, kappa and (when wanted) J_pa of a regular pose ``i`` into the outputs."""
    for k in range(f):
        sv_i[k] = s_ok[k]
    kappa[i] = s_ok[0] / s_ok[f - 1]
    if want_J_pa:
        for a in range(f):
            for b in range(f):
                J_pa[i, a, b] = Mm[a, b]
