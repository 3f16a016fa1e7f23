"""Small dense linear algebra for one pose, compiled with numba (no allocation on the hot path).

Every function works on one small matrix (at most a few tens of rows) in
place or into a given output, with loops the compiler unrolls; nothing here
knows about mechanisms.  The numpy path (:mod:`pkm_dhj.batched`,
``np.linalg``) computes the same quantities; results agree to rounding.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit, types
from numba.core import cgutils
from numba.core.cpu import CPUTargetOptions
from numba.core.imputils import impl_ret_borrowed, lower_getattr_generic
from numba.core.typing.templates import AttributeTemplate, infer_getattr
from numba.extending import intrinsic, models, register_model

SMALLEST_NORMAL = 2.2250738585072014e-308  # the smallest normal double

# The kernels (the entry points called from Python) are cached on disk; the helpers they call are
# compiled with them (linked in, so a kernel loaded from the cache needs none of them) and have no
# cache and no Python wrapper of their own: the wrapper that unboxes a table of ~45 arrays, generated
# and optimised per helper, was a third of the compile time.
# Every kernel and helper lets the compiler fuse a multiply and an add into one FMA instruction (LLVM's
# ``contract`` flag alone: no reassociation, no approximations, NaN and infinity kept): one rounding instead
# of two in every product sum, 8-12 % off the sweeps; the results differ from the numpy path's by rounding.
CONTRACT: dict[str, Any] = {"fastmath": {"contract"}}
KERNEL: dict[str, Any] = {"cache": True, "nogil": True, "error_model": "numpy", **CONTRACT}
# The helpers allocate nothing and every array they see is owned by a kernel (or unowned): they are compiled
# without reference counting (numba's ``_nrt=False``), which takes a call to NRT_incref / NRT_decref off every
# view they make.  The few that allocate (a kernel's scratch arrays) keep it: ``ALLOC``.
ALLOC: dict[str, Any] = {
    "nogil": True,
    "error_model": "numpy",
    "no_cpython_wrapper": True,
    "no_cfunc_wrapper": True,
    **CONTRACT,
}
JIT: dict[str, Any] = {**ALLOC, "_nrt": False} if hasattr(CPUTargetOptions, "_nrt") else dict(ALLOC)
# Only the tiny leaf helpers (a 3 x 3 product, a cross product) are inlined in numba's IR: their call
# would cost more than their arithmetic.  numba types an inlined function again at every call site:
# inlining every helper made the compilation from scratch three times longer.
INLINE: dict[str, Any] = {**JIT, "inline": "always"}


def _unowned(typingctx, value):
    """The same array (or tuple of arrays and scalars) without a memory owner.

    A kernel works on its argument arrays through these aliases, so that the
    views it takes (``R[j]``, one pose of a batch) are not reference counted:
    an atomic count per view costs more than a 3 x 3 product.  Only for arrays
    that outlive the kernel call (its arguments, or arrays it keeps alive).
    """

    def strip(context, builder, typ, val):
        if isinstance(typ, types.Array):
            src = context.make_array(typ)(context, builder, val)
            out = context.make_array(typ)(context, builder)
            cgutils.copy_struct(out, src)
            out.meminfo = context.get_constant_null(types.MemInfoPointer(types.voidptr))
            return out._getvalue()
        if isinstance(typ, types.BaseTuple):
            members: Any = typ
            for k, member in enumerate(members):
                item = strip(context, builder, member, builder.extract_value(val, k))
                val = builder.insert_value(val, item, k)
        return val

    def codegen(context, builder, sig, args):
        return strip(context, builder, sig.args[0], args[0])

    return value(value), codegen


unowned: Any = intrinsic(_unowned)


class Ref(types.Type):
    """A pointer to a tuple (a table of arrays, a set of scratch arrays) in the frame of the kernel that made it.

    numba passes a tuple to a function that is not inlined member by member
    (each array as its data pointer, shape, strides and owner): about 600
    machine words per call for the solver's tables.  A :func:`byref` of it is
    one pointer; reading a field (``t.parent``) loads that field only.
    """

    def __init__(self, dtype):
        self.dtype = dtype
        super().__init__(name=f"Ref({dtype})")

    @property
    def key(self):
        return self.dtype


@register_model(Ref)
class _RefModel(models.PointerModel):
    pass


@infer_getattr
class _RefAttributes(AttributeTemplate):
    key = Ref

    def generic_resolve(self, typ, attr):  # type: ignore[override]
        fields = getattr(typ.dtype, "fields", ())
        if attr in fields:
            return typ.dtype.types[fields.index(attr)]
        return None


@lower_getattr_generic(Ref)
def _ref_getattr(context, builder, typ, value, attr):
    index = typ.dtype.fields.index(attr)
    member = typ.dtype.types[index]
    zero = context.get_constant(types.int32, 0)
    ptr = builder.gep(value, [zero, context.get_constant(types.int32, index)], inbounds=True)
    item = context.data_model_manager[member].load_from_data_pointer(builder, ptr)
    return impl_ret_borrowed(context, builder, member, item)


def _byref(typingctx, value):
    """A :class:`Ref` to a copy of ``value`` on the caller's stack (valid until the caller returns; the copy
    holds the same arrays, unowned as by :func:`unowned`)."""
    if not isinstance(value, types.BaseTuple):
        return None

    def codegen(context, builder, sig, args):
        model = context.data_model_manager[sig.args[0]]
        data = model.as_data(builder, _unowned(typingctx, sig.args[0])[1](context, builder, sig, args))
        slot = cgutils.alloca_once(builder, data.type)
        builder.store(data, slot)
        return slot

    return Ref(value)(value), codegen


byref: Any = intrinsic(_byref)


@njit(**INLINE)
def cross3(a, b, out) -> None:
    """``out = a x b`` for 3-vectors (``out`` must not alias ``a`` or ``b``)."""
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@njit(**INLINE)
def matmul3(A, B, out) -> None:
    """``out = A B`` for 3 x 3 matrices (no identity shortcut: the same cost for every orientation)."""
    for i in range(3):
        for k in range(3):
            out[i, k] = A[i, 0] * B[0, k] + A[i, 1] * B[1, k] + A[i, 2] * B[2, k]


@njit(**INLINE)
def matvec3(A, v, out) -> None:
    """``out = A v`` for a 3 x 3 matrix and a 3-vector."""
    for i in range(3):
        out[i] = A[i, 0] * v[0] + A[i, 1] * v[1] + A[i, 2] * v[2]


@njit(**INLINE)
def tmatvec3(A, v, out) -> None:
    """``out = A^T v`` for a 3 x 3 matrix and a 3-vector."""
    for i in range(3):
        out[i] = A[0, i] * v[0] + A[1, i] * v[1] + A[2, i] * v[2]


@njit(**JIT)
def lu_factor(A, n, piv) -> bool:
    """LU factorisation with partial pivoting of ``A[:n, :n]`` in place; False on an exactly zero pivot."""
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                p = i
        piv[k] = p
        if big == 0.0 or big != big:
            return big != 0.0 and big == big
        if p != k:
            for j in range(n):
                t = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = t
        inv = 1.0 / A[k, k]
        for i in range(k + 1, n):
            A[i, k] = A[i, k] * inv if big >= SMALLEST_NORMAL else A[i, k] / A[k, k]  # (see lu_solve)
            f = A[i, k]
            if f != 0.0:
                for j in range(k + 1, n):
                    A[i, j] -= f * A[k, j]
    return True


@njit(**INLINE)
def over(c, inv, det) -> float:
    """``c / det`` as ``c * inv`` (inv = 1 / det), or by the division where ``inv`` is 0 (a subnormal
    determinant, whose reciprocal overflows)."""
    return c * inv if inv else c / det


@njit(**INLINE)
def small_inverse(A, n) -> bool:
    """``A[:n, :n]`` (n <= 3) replaced by its inverse, the adjugate over the determinant; False (A unchanged)
    where the determinant is exactly zero or NaN.

    No pivoting and no loops: a tenth of :func:`lu_factor` and :func:`lu_solve`'s branches for the 3 x 3
    blocks of a block Newton step, whose accuracy (eps kappa, as the LU's) is all a Newton step needs.  The
    determinant, a product of three entries, underflows for entries below about 1e-100 and overflows above
    1e100, where the LU would not: a block Newton step's entries are lengths and unit vectors (1e-6 to 1e3).
    """
    if n == 1:
        det = A[0, 0]
    elif n == 2:
        det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    else:
        det = (
            A[0, 0] * (A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1])
            + A[0, 1] * (A[1, 2] * A[2, 0] - A[1, 0] * A[2, 2])
            + A[0, 2] * (A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0])
        )
    if not (det != 0.0 and det == det):
        return False
    inv = 1.0 / det if abs(det) >= SMALLEST_NORMAL else 0.0
    if n == 1:
        A[0, 0] = over(1.0, inv, det)
        return True
    if n == 2:
        a, b, c, d = A[0, 0], A[0, 1], A[1, 0], A[1, 1]
        A[0, 0], A[0, 1], A[1, 0], A[1, 1] = (
            over(d, inv, det),
            over(-b, inv, det),
            over(-c, inv, det),
            over(a, inv, det),
        )
        return True
    a00, a01, a02 = A[0, 0], A[0, 1], A[0, 2]
    a10, a11, a12 = A[1, 0], A[1, 1], A[1, 2]
    a20, a21, a22 = A[2, 0], A[2, 1], A[2, 2]
    for i in range(3):  # (entry (i, j) of the inverse: the cofactor of (j, i) over det, cyclic indices)
        i1, i2 = (i + 1) % 3, (i + 2) % 3
        for j in range(3):
            j1, j2 = (j + 1) % 3, (j + 2) % 3
            # rows j1, j2 and columns i1, i2 of the original (read from the locals: A is being overwritten)
            m = ((a00, a01, a02), (a10, a11, a12), (a20, a21, a22))
            A[i, j] = over(m[j1][i1] * m[j2][i2] - m[j1][i2] * m[j2][i1], inv, det)
    return True


@njit(**JIT)
def cholesky(A, n) -> bool:
    """Cholesky factor L (lower, ``A = L L^T``) of the symmetric ``A[:n, :n]`` into its lower triangle, in place
    (the strict upper triangle is left as it was); False where a pivot is not positive (or NaN): A is not
    numerically positive definite, and its diagonal and lower triangle are spoilt."""
    for j in range(n):
        s = A[j, j]
        for k in range(j):
            s -= A[j, k] * A[j, k]
        if not s > 0.0:
            return False
        d = math.sqrt(s)
        A[j, j] = d
        inv = 1.0 / d
        for i in range(j + 1, n):
            t = A[i, j]
            for k in range(j):
                t -= A[i, k] * A[j, k]
            A[i, j] = t * inv
    return True


@njit(**JIT)
def cholesky_solve(L, n, b) -> None:
    """Solve ``L L^T x = b`` in place (``b`` (n,)) from :func:`cholesky`'s factor."""
    for i in range(n):  # (times the reciprocals, as lu_solve)
        s = b[i]
        for j in range(i):
            s -= L[i, j] * b[j]
        b[i] = s * (1.0 / L[i, i])
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= L[j, i] * b[j]
        b[i] = s * (1.0 / L[i, i])


@njit(**JIT)
def lu_solve(LU, n, piv, b) -> None:
    """Solve ``A x = b`` in place (``b`` (n,)) from :func:`lu_factor`'s output."""
    for k in range(n):
        p = piv[k]
        if p != k:
            t = b[k]
            b[k] = b[p]
            b[p] = t
    for i in range(n):
        s = b[i]
        for j in range(i):
            s -= LU[i, j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):  # (times the reciprocal: the division leaves the chain of dependent steps)
        s = b[i]
        for j in range(i + 1, n):
            s -= LU[i, j] * b[j]
        d = LU[i, i]
        b[i] = s * (1.0 / d) if abs(d) >= SMALLEST_NORMAL else s / d  # (a subnormal pivot's reciprocal overflows)


@njit(**INLINE)
def lu_det(LU, n, piv) -> float:
    """Determinant from :func:`lu_factor`'s output."""
    d = 1.0
    for k in range(n):
        d *= LU[k, k]
        if piv[k] != k:
            d = -d
    return d


@njit(**JIT)
def det(M, k, work, piv) -> float:
    """Determinant of ``M[:k, :k]``: closed forms for k <= 3 (as :func:`pkm_dhj.batched.det`), LU above
    (as ``np.linalg.det``)."""
    if k == 0:
        return 1.0
    if k == 1:
        return M[0, 0]
    if k == 2:
        return M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
    if k == 3:
        return (
            M[0, 0] * (M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1])
            + M[0, 1] * (M[1, 2] * M[2, 0] - M[1, 0] * M[2, 2])
            + M[0, 2] * (M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0])
        )
    for i in range(k):
        for j in range(k):
            work[i, j] = M[i, j]
    if not lu_factor(work, k, piv):
        return 0.0
    return lu_det(work, k, piv)


@njit(**INLINE)
def jacobi_rotation(x) -> tuple[float, float]:
    """Cosine and sine of the Jacobi rotation that zeroes a symmetric pair, from x = (a_qq - a_pp) / (2 a_pq)."""
    t = (1.0 if x >= 0.0 else -1.0) / (abs(x) + math.sqrt(1.0 + x * x))
    c = 1.0 / math.sqrt(1.0 + t * t)
    return c, t * c


@njit(**INLINE)
def rotate_columns(A, rows, p, q, c, s) -> None:
    """Columns p and q of ``A[:rows]`` turned by the rotation (c, s)."""
    for k in range(rows):
        akp = A[k, p]
        akq = A[k, q]
        A[k, p] = c * akp - s * akq
        A[k, q] = s * akp + c * akq


@njit(**JIT)
def gram(M, m, n, out) -> None:
    """``out[:n, :n] = M[:m, :n]^T M[:m, :n]``."""
    for i in range(n):
        for j in range(n):
            acc = 0.0
            for k in range(m):
                acc += M[k, i] * M[k, j]
            out[i, j] = acc


@njit(**JIT)
def product(A, B, m, k, n, out) -> None:
    """``out[:m, :n] = A[:m, :k] B[:k, :n]``."""
    for i in range(m):
        for j in range(n):
            acc = 0.0
            for q in range(k):
                acc += A[i, q] * B[q, j]
            out[i, j] = acc


@njit(**JIT)
def sym_eigvals(A, n, out) -> None:
    """Eigenvalues of the symmetric ``A[:n, :n]`` (destroyed), descending.

    Householder reduction to tridiagonal form, then implicit QL iterations
    with Wilkinson shifts (the eigenvalues of ``np.linalg.eigvalsh`` to
    rounding: an absolute error of a few eps ||A||).  A is scaled to a largest
    entry of one first, so that the squares the iterations form neither overflow
    nor underflow.
    """
    scale = 0.0
    finite = True
    for i in range(n):
        for j in range(n):
            x = abs(A[i, j])
            if x > scale:
                scale = x
            elif x != x:
                finite = False
    if scale == 0.0 or not finite or scale == np.inf:  # (zero: its diagonal; a NaN or infinite entry: NaN)
        for i in range(n):
            out[i] = A[i, i] if scale == 0.0 and finite else np.nan
        return
    inverse = 1.0 / scale
    for i in range(n):
        for j in range(n):
            A[i, j] *= inverse
    if not (n == 3 and sym_eigvals3(A, out)):
        tridiagonal(A, n, out)
        tridiagonal_eigvals(A, n, out)
    for i in range(n):
        out[i] *= scale
    sort_descending(out, n)


ISOLATED_ROWS = 1e-3  # |m_i x m_j| / max |m_k|^2 of A - lambda I below this: rounding decides, QL instead


@njit(**JIT)
def sym_eigvals3(A, out) -> bool:
    """Eigenvalues of a symmetric 3 x 3 ``A`` (largest entry one, not changed) into ``out``, unsorted, without
    iterations; False (nothing written) where rounding would decide the deflation (:func:`sym_eigvals`'s QL
    then).

    The eigenvalue farthest from the other two first, by the trigonometric solution of the characteristic
    cubic (its error is a few eps ||A|| there: the formula loses accuracy only for the two that come close
    together), then its eigenvector v, the largest cross product of two rows of A - lambda I (rank two, its
    other eigenvalues on one side of zero and within a factor of about two of each other, so that a cross
    product of norm below :data:`ISOLATED_ROWS` times the largest squared row norm means rounding dominates;
    the rows are those of (A - lambda I) / p, p the eigenvalues' spread, so that their products neither
    underflow nor lose their normalisation however close the eigenvalues); the other two are those of the
    2 x 2 block ``U^T A U`` on the plane normal to v, in closed form (v's error couples them to v by a few
    eps ||A|| only), and lambda the Rayleigh quotient v^T A v.
    """
    a00, a11, a22, a01, a02, a12 = A[0, 0], A[1, 1], A[2, 2], A[0, 1], A[0, 2], A[1, 2]
    q = (a00 + a11 + a22) / 3.0
    b00, b11, b22 = a00 - q, a11 - q, a22 - q
    p2 = (b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * (a01 * a01 + a02 * a02 + a12 * a12)) / 6.0
    if p2 == 0.0:  # A = q I
        out[0] = out[1] = out[2] = q
        return True
    p = math.sqrt(p2)
    det_b = b00 * (b11 * b22 - a12 * a12) - a01 * (a01 * b22 - a12 * a02) + a02 * (a01 * a12 - b11 * a02)
    r = min(1.0, max(-1.0, det_b / (2.0 * p2 * p)))
    phi = math.acos(r) / 3.0
    # r >= 0: the largest is the farthest from the others; r < 0: the smallest
    lam = q + 2.0 * p * (math.cos(phi) if r >= 0.0 else math.cos(phi + 2.0943951023931957))
    inv_p = 1.0 / p
    m00, m11, m22 = (a00 - lam) * inv_p, (a11 - lam) * inv_p, (a22 - lam) * inv_p
    m01, m02, m12 = a01 * inv_p, a02 * inv_p, a12 * inv_p
    # the rows' cross products (rows 0 x 1, 0 x 2, 1 x 2 of the symmetric (A - lambda I) / p)
    c0 = (m01 * m12 - m02 * m11, m02 * m01 - m00 * m12, m00 * m11 - m01 * m01)
    c1 = (m01 * m22 - m02 * m12, m02 * m02 - m00 * m22, m00 * m12 - m01 * m02)
    c2 = (m11 * m22 - m12 * m12, m12 * m02 - m01 * m22, m01 * m12 - m11 * m02)
    n0 = c0[0] * c0[0] + c0[1] * c0[1] + c0[2] * c0[2]
    n1 = c1[0] * c1[0] + c1[1] * c1[1] + c1[2] * c1[2]
    n2 = c2[0] * c2[0] + c2[1] * c2[1] + c2[2] * c2[2]
    v, nv = c0, n0
    if n1 > nv:
        v, nv = c1, n1
    if n2 > nv:
        v, nv = c2, n2
    rows = max(m00 * m00 + m01 * m01 + m02 * m02, m01 * m01 + m11 * m11 + m12 * m12, m02 * m02 + m12 * m12 + m22 * m22)
    if not (nv > (ISOLATED_ROWS * rows) ** 2):  # (NaN too)
        return False
    inv = 1.0 / math.sqrt(nv)
    v0, v1, v2 = v[0] * inv, v[1] * inv, v[2] * inv
    # u = v x e_k (k: v's smallest entry), normalised; w = v x u
    if abs(v0) <= abs(v1) and abs(v0) <= abs(v2):
        u0, u1, u2 = 0.0, v2, -v1
    elif abs(v1) <= abs(v2):
        u0, u1, u2 = -v2, 0.0, v0
    else:
        u0, u1, u2 = v1, -v0, 0.0
    inv = 1.0 / math.sqrt(u0 * u0 + u1 * u1 + u2 * u2)
    u0, u1, u2 = u0 * inv, u1 * inv, u2 * inv
    w0, w1, w2 = v1 * u2 - v2 * u1, v2 * u0 - v0 * u2, v0 * u1 - v1 * u0
    # A u, A w, A v
    au0, au1, au2 = a00 * u0 + a01 * u1 + a02 * u2, a01 * u0 + a11 * u1 + a12 * u2, a02 * u0 + a12 * u1 + a22 * u2
    aw0, aw1, aw2 = a00 * w0 + a01 * w1 + a02 * w2, a01 * w0 + a11 * w1 + a12 * w2, a02 * w0 + a12 * w1 + a22 * w2
    av0, av1, av2 = a00 * v0 + a01 * v1 + a02 * v2, a01 * v0 + a11 * v1 + a12 * v2, a02 * v0 + a12 * v1 + a22 * v2
    buu = u0 * au0 + u1 * au1 + u2 * au2
    bww = w0 * aw0 + w1 * aw1 + w2 * aw2
    buw = 0.5 * ((u0 * aw0 + u1 * aw1 + u2 * aw2) + (w0 * au0 + w1 * au1 + w2 * au2))
    half, mean = 0.5 * (buu - bww), 0.5 * (buu + bww)
    root = math.sqrt(half * half + buw * buw)
    out[0] = v0 * av0 + v1 * av1 + v2 * av2
    out[1] = mean + root
    out[2] = mean - root
    return True


@njit(**JIT)
def tridiagonal(A, n, d) -> None:
    """Reduce the symmetric ``A[:n, :n]`` to tridiagonal form by Householder reflections H A H.

    Leaves the diagonal in ``d[:n]`` and the subdiagonal in ``A[k + 1, k]`` (k < n - 1); the rest of A is
    work space.  Each reflection H = I - b v v^T (b = 2 / v^T v) updates the trailing block as
    ``A - v q^T - q v^T`` with p = b A v and q = p - (b v^T p / 2) v.
    """
    for k in range(n - 2):
        norm2 = 0.0
        for i in range(k + 1, n):
            norm2 += A[i, k] * A[i, k]
        d[k] = A[k, k]
        if norm2 == 0.0:
            continue
        alpha = math.sqrt(norm2)
        if A[k + 1, k] > 0.0:
            alpha = -alpha
        # v = x - alpha e_1 is kept in column k below the diagonal; the subdiagonal becomes alpha
        A[k + 1, k] -= alpha
        vv = 0.0
        for i in range(k + 1, n):
            vv += A[i, k] * A[i, k]
        b = 2.0 / vv
        vp = 0.0
        for i in range(k + 1, n):  # p = b A v into row k (its entries right of the diagonal are free)
            acc = 0.0
            for j in range(k + 1, n):
                acc += A[i, j] * A[j, k]
            A[k, i] = b * acc
            vp += A[i, k] * A[k, i]
        half = 0.5 * b * vp
        for i in range(k + 1, n):
            A[k, i] -= half * A[i, k]  # q
        for i in range(k + 1, n):
            for j in range(k + 1, n):
                A[i, j] -= A[i, k] * A[k, j] + A[k, i] * A[j, k]
        A[k + 1, k] = alpha
    if n >= 2:
        d[n - 2] = A[n - 2, n - 2]
    if n >= 1:
        d[n - 1] = A[n - 1, n - 1]


@njit(**JIT)
def tridiagonal_eigvals(A, n, d) -> None:
    """Eigenvalues (into ``d[:n]``, unsorted) of the tridiagonal matrix of :func:`tridiagonal`.

    Implicit QL with Wilkinson shifts on the diagonal ``d`` and the subdiagonal,
    copied to ``A[0, :n]`` (e_i couples d_i and d_i+1; e_(n-1) = 0).
    """
    e = A[0]
    for i in range(n - 1):
        e[i] = A[i + 1, i]
    if n >= 1:
        e[n - 1] = 0.0
    for lo in range(n):
        for _iteration in range(60):
            m = lo
            while m < n - 1:
                scale = abs(d[m]) + abs(d[m + 1])
                if abs(e[m]) <= 2.2e-16 * scale:
                    break
                m += 1
            if m == lo:
                break
            if m == lo + 1:  # an unreduced 2 x 2 block: its eigenvalues in closed form (each to eps ||A||)
                half = 0.5 * (d[lo] - d[lo + 1])
                mean = 0.5 * (d[lo] + d[lo + 1])
                root = math.sqrt(half * half + e[lo] * e[lo])  # (A scaled to a largest entry of one)
                d[lo] = mean + root
                d[lo + 1] = mean - root
                e[lo] = 0.0
                break
            g = (d[lo + 1] - d[lo]) / (2.0 * e[lo])
            r = math.sqrt(g * g + 1.0)
            g = d[m] - d[lo] + e[lo] / (g + (r if g >= 0.0 else -r))
            s, c, p = 1.0, 1.0, 0.0
            deflated = False
            for i in range(m - 1, lo - 1, -1):
                f = s * e[i]
                b = c * e[i]
                r = math.sqrt(f * f + g * g)
                e[i + 1] = r
                if r == 0.0:  # an underflow: the split is at i + 1
                    d[i + 1] -= p
                    e[m] = 0.0
                    deflated = True
                    break
                inv = 1.0 / r  # (one division for both: s and c are rounded twice, c^2 + s^2 = 1 to a few ulp)
                s = f * inv
                c = g * inv
                g = d[i + 1] - p
                r = (d[i] - g) * s + 2.0 * c * b
                p = s * r
                d[i + 1] = g + p
                g = c * r - b
            if deflated:
                continue
            d[lo] -= p
            e[lo] = g
            e[m] = 0.0


@njit(**INLINE)
def sort_descending(v, n) -> None:
    for i in range(1, n):
        x = v[i]
        j = i - 1
        while j >= 0 and v[j] < x:
            v[j + 1] = v[j]
            j -= 1
        v[j + 1] = x


@njit(**JIT)
def singular_values(A, m, n, work, out) -> int:
    """Singular values of ``A[:m, :n]``, descending, into ``out``; returns their number min(m, n).

    One-sided Jacobi (Hestenes) on the columns of A, or of A^T when m < n:
    every singular value to high relative accuracy.  ``work`` holds at least
    max(m, n) x min(m, n)... as (rows, cols) = (max, min).
    """
    if m >= n:
        rows, cols = m, n
        for i in range(m):
            for j in range(n):
                work[i, j] = A[i, j]
    else:
        rows, cols = n, m
        for i in range(n):
            for j in range(m):
                work[i, j] = A[j, i]
    for _sweep in range(60):
        rotated = False
        for p in range(cols - 1):
            for q in range(p + 1, cols):
                alpha = 0.0
                beta = 0.0
                gamma = 0.0
                for k in range(rows):
                    alpha += work[k, p] * work[k, p]
                    beta += work[k, q] * work[k, q]
                    gamma += work[k, p] * work[k, q]
                if gamma == 0.0 or abs(gamma) <= 1e-16 * math.sqrt(alpha * beta):
                    continue
                rotated = True
                c, s = jacobi_rotation((beta - alpha) / (2.0 * gamma))
                rotate_columns(work, rows, p, q, c, s)
        if not rotated:
            break
    for j in range(cols):
        s2 = 0.0
        for k in range(rows):
            s2 += work[k, j] * work[k, j]
        out[j] = math.sqrt(s2)
    sort_descending(out, cols)
    return cols


@njit(**JIT)
def householder_bases(M, m, n, actuated, Y, R, V, beta, x) -> None:
    """Left null space and a pseudo-inverse row of ``M[:m, :n]`` (n <= m) by Householder QR.

    As :func:`pkm_dhj.screws.reciprocal_bases` (the same reflectors, signs and
    order): ``Y[:, :m - n]`` spans the left null space, and, when
    ``actuated >= 0``, ``Y[:, m - n]`` is row ``actuated`` of ``R^-1 Q_n^T``.
    ``R`` receives the triangle (n x n).  V, beta, x: work space.
    """
    for i in range(m):
        for j in range(n):
            R[i, j] = M[i, j]
    nref = min(n, m - 1)
    for k in range(nref):
        norm2 = 0.0
        for i in range(k, m):
            norm2 += R[i, k] * R[i, k]
        norm = math.sqrt(norm2)
        alpha = -norm if R[k, k] >= 0.0 else norm
        vv = 0.0
        for i in range(m):
            V[k, i] = 0.0
        for i in range(k, m):
            V[k, i] = R[i, k]
        V[k, k] -= alpha
        for i in range(k, m):
            vv += V[k, i] * V[k, i]
        b = 2.0 / vv if vv > 0.0 else 0.0
        beta[k] = b
        for j in range(k, n):
            s = 0.0
            for i in range(k, m):
                s += V[k, i] * R[i, j]
            s *= b
            for i in range(k, m):
                R[i, j] -= s * V[k, i]
    ncol = m - n + (1 if actuated >= 0 else 0)
    for i in range(m):
        for j in range(ncol):
            Y[i, j] = 0.0
    for j in range(m - n):
        Y[n + j, j] = 1.0
    if actuated >= 0:  # row `actuated` of R^-1: forward substitution on R^T x = e
        for i in range(n):
            rhs = 1.0 if i == actuated else 0.0
            for j in range(i):
                rhs -= R[j, i] * x[j]
            d = R[i, i]
            x[i] = rhs / d if d != 0.0 else np.nan
        for i in range(n):
            Y[i, ncol - 1] = x[i]
    for k in range(nref - 1, -1, -1):
        b = beta[k]
        for j in range(ncol):
            s = 0.0
            for i in range(m):
                s += V[k, i] * Y[i, j]
            s *= b
            for i in range(m):
                Y[i, j] -= s * V[k, i]


@njit(**JIT)
def upper_ratio(R, M, m, n) -> float:
    """Smallest over largest ``|R_kk| / |M_k|`` (M's column norms): the unit-free rank measure of QR."""
    lo = np.inf
    hi = 0.0
    for k in range(n):
        s = 0.0
        for i in range(m):
            s += M[i, k] * M[i, k]
        norm = math.sqrt(s)
        d = abs(R[k, k] / norm) if norm > 0.0 else abs(R[k, k])
        lo = min(lo, d)
        hi = max(hi, d)
    return lo / hi if hi > 0.0 else 0.0


@njit(**INLINE)
def rodrigues(w, out) -> None:
    """``exp([w]x)`` of a rotation vector w [rad], via the unit quaternion (as SciPy's ``from_rotvec``)."""
    angle = math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
    if angle <= 1e-3:
        a2 = angle * angle
        scale = 0.5 - a2 / 48.0 + a2 * a2 / 3840.0
    else:
        scale = math.sin(0.5 * angle) / angle
    x, y, z, qw = scale * w[0], scale * w[1], scale * w[2], math.cos(0.5 * angle)
    xx, yy, zz, ww = x * x, y * y, z * z, qw * qw
    xy, zw, xz, yw, yz, xw = x * y, z * qw, x * z, y * qw, y * z, x * qw
    out[0, 0] = xx - yy - zz + ww
    out[1, 0] = 2.0 * (xy + zw)
    out[2, 0] = 2.0 * (xz - yw)
    out[0, 1] = 2.0 * (xy - zw)
    out[1, 1] = -xx + yy - zz + ww
    out[2, 1] = 2.0 * (yz + xw)
    out[0, 2] = 2.0 * (xz + yw)
    out[1, 2] = 2.0 * (yz - xw)
    out[2, 2] = -xx - yy + zz + ww
