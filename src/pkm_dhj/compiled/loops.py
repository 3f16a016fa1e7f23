"""Compiled J from the loop equations (``derivation="graph"``), then eq. 12 or eq. 14, kappa, status and mode per pose.

The arithmetic is that of :func:`pkm_dhj.graph.loop_equations` and
:func:`pkm_dhj.graph.loop_jacobian` (METHOD.md sec. 7), then of
:func:`pkm_dhj.analysis.evaluate` after J, one pose at a time:

* K, T and S (unit-free) from the closure Jacobian of the velocity pose system
  (:func:`pkm_dhj.compiled.pose.jacobian`, the loader's equations);
* the feasible motions N: limb by limb where the limbs meet at a floating platform only
  (:mod:`pkm_dhj.compiled.bordered`, where its certificate holds); otherwise a Householder LQ
  of K, ``K Q = [L 0]``, whose last columns span null(K) when K keeps its generic rank (rates whose columns are
  zero in K, T and S to rounding are left out first: idle motions alone, which
  add zero singular values only); ``C = [T N; S N]``, the last columns of
  ``[T; S] Q`` (the LQ's reflectors applied to the rows of [T; S]).  Whether K lost rank is first decided by a
  certificate (``1 / (||L||_F ||L^-1||_F) <= s_min / s_max``); where it does not
  decide, or where K is generically rank deficient, by the singular values of
  L (one-sided Jacobi, with vectors: the same singular values and right
  singular vectors as ``np.linalg.svd(K)``);
* the idle mobilities: a row-pivoted LQ of C with f steps; a remainder below
  :data:`IDLE_FAST_TOL` certifies that neither idle flag of ``loop_jacobian``
  is raised, and its first f columns span the same motions as numpy's top f
  right singular vectors of C; otherwise the SVDs of numpy, by Jacobi;
* ``J_a = S N' (T N')^+`` from a QR of ``T N'``, whose complement gives J_c.

The null-space bases (N, N', J_c) are not numpy's: any orthonormal basis of
the same span gives the same flags, J_pa, kappa and mode (METHOD.md sec. 4);
J_c rows differ by an orthogonal transformation.  Nothing depends on a
particular model: the tables come from the numpy-path objects
(:func:`loop_tables`).
"""

from __future__ import annotations

import math
from collections import namedtuple
from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from .bordered import bordered_motions, idle_columns, make_border_scratch
from .dexterity import (
    MODE_CHANGE,
    OK,
    SINGULAR_ACTUATION,
    SINGULAR_CONSTRAINT,
    SINGULAR_LIMB,
    SINGULAR_POINTS,
    classify,
    eq12_factored,
    eq14,
    make_scratch,
    store,
)
from .linalg import ALLOC, JIT, KERNEL, byref, singular_values, unowned
from .pose import forget_trig, frame_twists, jacobian, make_work
from .svd import (
    dot_range,
    forward_substitution,
    frobenius,
    jacobi_svd,
    lower_inverse_norm,
    lq_rows,
    pivoted_lq,
)
from .tables import _f, _i, column_components

if TYPE_CHECKING:
    from ..analysis import DhjSpec
    from ..mechanism import Mechanism
    from .tables import SolverTables

SERIAL_TOL = 1e-4  # as graph.SERIAL_TOL
# Remainder eps of C's pivoted LQ (unit-free, entries of order one) below which the idle mobilities are certified
# unchanged (s_C[f] <= eps, below every rank tolerance: graph.RANK_TOL = 1e-9) and the pivoted basis N' is used:
# its [T N'; S N'] differs from that of numpy's top f right singular vectors by O(eps^2 / s_f) only (the idle
# spins of S-S rods written with 12 digits leave eps ~ 1e-12).  Above it: numpy's SVDs, by Jacobi.
IDLE_FAST_TOL = 1e-11

# the reasons a pose is flagged, by index (``which``): graph.loop_jacobian's flags, then analysis.evaluate's
GRAPH_REASONS = (
    "constraint singularity: the loops let the platform move beyond its degrees of freedom",
    "the loop closure equations lose rank here (joints of a loop become dependent)",
    "constraint singularity: the platform gains a degree of freedom",
    "an idle motion of the joints moves an actuator here (the idle mobilities change)",
    "serial singularity: an actuator can move while the platform stays still",
    "actuation singularity: the platform can move with every actuator locked",
)
LOOPS_GAIN, LOOPS_RANK, GAINS_DOF, IDLE_CHANGE, SERIAL, ACTUATION = range(6)
J_CONSTRAINT, J_ACTUATION, POINTS, EQ14, MODE = range(6, 11)  # analysis.evaluate's reasons, see reasons()

LoopTables = namedtuple(
    "LoopTables",
    [
        "f",
        "n_feasible",
        "n_rank",  # generic rank of K: n - n_feasible
        "tol",  # mech.pose_rank_tolerance
        "length_scale",
        "method",
        "independent",
        "J_pa0",
        # the platform twist T: the frame of O' (joint -1: the floating platform's own pose unknowns)
        "t_joint",
        "t_with_platform",
        "t_s_joint",
        "t_s_col",
        "t_s_kind",
        # the actuated joint rates S
        "act_cols",
        # unit-free scaling (graph.loop_equations)
        "col_scale",
        "row_scale",
        "twist_scale",
        "actuator_scale",
        # K bordered block diagonal (compiled.bordered): each block's rows and own columns (CSR), the border
        # (the floating platform's rates) and the free columns (in no closure); no blocks: the whole K
        "bb_row_ptr",
        "bb_rows",
        "bb_col_ptr",
        "bb_cols",
        "border",
        "free_cols",
    ],
)


def loop_tables(mech: Mechanism, spec: DhjSpec, vt: SolverTables) -> LoopTables:
    """The tables of :func:`evaluate_graph` for one mechanism and J_pa spec (from ``graph.loop_equations``'s
    pose system, scaling and structure; ``vt``: that system's tables)."""
    from ..graph import _column_is_length, _row_is_length
    from ..kinematics import PRISMATIC
    from ..solve import system

    sys = system(mech, "velocity")
    L = mech.length_scale
    n_rank = int(sys.n_unknowns - mech.structure.n_feasible)
    blocks = _border_blocks(vt) if n_rank == sys.n_equations else None
    block_rows, block_cols, border, free = blocks if blocks is not None else ([], [], [], [])
    if mech.floating:  # T selects the platform's own twist unknowns
        joint, rev, rev_cols, pri, pri_cols, moves = -1, [], [], [], [], True
    else:  # T: the twist of the platform body's joint at O'
        joint = int(mech.platform.joint)
        rev, rev_cols, pri, pri_cols, moves = sys._support_columns(joint)
    return LoopTables(
        f=int(mech.f),
        n_feasible=int(mech.structure.n_feasible),
        n_rank=n_rank,
        tol=float(mech.pose_rank_tolerance),
        length_scale=float(L),
        method=0 if spec.method == "eq12" else 1,
        independent=0 if spec.independent == "translation" else 1,
        J_pa0=_f(spec.J_pa0) if spec.method == "eq12" else np.zeros((mech.f, 6)),
        t_joint=joint,
        t_with_platform=bool(moves),
        t_s_joint=_i(list(rev) + list(pri)),
        t_s_col=_i(list(rev_cols) + list(pri_cols)),
        t_s_kind=_i([0] * len(rev) + [1] * len(pri)),
        act_cols=_i([sys.column_of_dof[d] for d in mech.actuators]),
        col_scale=_f(np.where(_column_is_length(mech), L, 1.0)),
        row_scale=_f(np.where(_row_is_length(mech), 1.0 / L, 1.0)),
        twist_scale=_f([1.0 / L] * 3 + [1.0] * 3),
        actuator_scale=_f([1.0 / L if k == PRISMATIC else 1.0 for k in mech.actuator_kinds]),
        bb_row_ptr=_i(np.cumsum([0] + [len(r) for r in block_rows])),
        bb_rows=_i([k for r in block_rows for k in r]),
        bb_col_ptr=_i(np.cumsum([0] + [len(c) for c in block_cols])),
        bb_cols=_i([k for c in block_cols for k in c]),
        border=_i(border),
        free_cols=_i(free),
    )


def _border_blocks(vt: SolverTables) -> tuple[list, list, list, list] | None:
    """The blocks of a bordered block-diagonal K (:mod:`pkm_dhj.compiled.bordered`): the rows and the own
    columns of each block, the border (the floating platform's rate columns) and the columns in no equation;
    None where there is no border, an equation moves the border alone, or fewer than two blocks are left.

    Equations sharing a rate other than the border's belong to one block (connected components of the
    equation-rate graph without the border columns).
    """
    border = sorted({int(c) for c in vt.pos_cols} | {int(c) for c in vt.rot_cols})
    if not border:
        return None
    on_border = set(border)
    n, m = int(vt.n_unknowns), int(vt.n_equations)
    starts = [int(r) for r in vt.e_row] + [m]
    equations = []
    for e in range(len(vt.e_row)):
        own = [int(c) for c in vt.e_cols[vt.e_ptr[e] : vt.e_ptr[e + 1]] if int(c) not in on_border]
        if not own:
            return None
        equations.append((range(starts[e], starts[e + 1]), own))
    root = column_components([own for _, own in equations], n)
    groups: dict[int, tuple[list[int], set[int]]] = {}
    for rows, own in equations:
        block_rows, block_cols = groups.setdefault(root[own[0]], ([], set()))
        block_rows.extend(rows)
        block_cols.update(own)
    if len(groups) < 2:
        return None
    used = set(on_border).union(*(c for _, c in groups.values()))
    free = [c for c in range(n) if c not in used]
    return [sorted(r) for r, _ in groups.values()], [sorted(c) for _, c in groups.values()], border, free


GraphScratch = namedtuple("GraphScratch", "K G Kc Gc V beta X Lw W sK P Cb Cx Vc bc used work s At Q Vq bq y border")


@njit(**ALLOC)
def make_graph_scratch(m, n, f, nf, lt) -> GraphScratch:
    """Scratch arrays of one pose (m closure rows, n rate unknowns, f DOF, nf feasible motions, the blocks of
    the loop tables ``lt``), once per batch."""
    r = max(min(m, n), 1)
    big = max(n, m, 6 + f, nf)
    mb, nbc = 0, 0
    for k in range(lt.bb_row_ptr.shape[0] - 1):
        mb = max(mb, lt.bb_row_ptr[k + 1] - lt.bb_row_ptr[k])
        nbc = max(nbc, lt.bb_col_ptr[k + 1] - lt.bb_col_ptr[k])
    return GraphScratch(
        np.zeros((m, n)),  # K
        np.zeros((6 + f, n)),  # [T; S]
        np.zeros((m, n)),  # K without its idle columns, then the LQ's L
        np.zeros((6 + f, n)),  # [T; S] without them, then [T; S] Q
        np.zeros((r, n)),
        np.zeros(r),
        np.zeros((max(m, 1), max(m, 1))),
        np.zeros((max(m, 1), r)),
        np.zeros((r, r)),
        np.zeros(r),
        np.zeros((6, n)),
        np.zeros((6 + f, nf)),  # C = [T N; S N], then C Q_C: [T N'; S N'] in its first f columns
        np.zeros((6 + f, nf)),
        np.zeros((nf, nf)),
        np.zeros(nf),
        np.zeros(6 + f, np.bool_),
        np.zeros((big, big)),
        np.zeros(big),
        np.zeros((f, 6)),
        np.zeros((6, 6)),
        np.zeros((f, 6)),
        np.zeros(6),
        np.zeros(6),
        make_border_scratch(m, n, 6 + f, mb, nbc, lt.border.shape[0]),
    )


@njit(**JIT)
def loop_equations(vt, lt, R, p, axis, R_s, p_s, angles, w, g) -> None:
    """Unit-free K (g.K) and [T; S] (g.G) of one pose (``graph.loop_equations``)."""
    K, G = g.K, g.G
    m, n = K.shape
    f = lt.f
    col_scale, row_scale, twist_scale = lt.col_scale, lt.row_scale, lt.twist_scale
    act_cols, actuator_scale = lt.act_cols, lt.actuator_scale
    forget_trig(w.trig)  # (another pose's)
    jacobian(vt, R_s, p_s, angles, R, p, axis, K, w)
    for i in range(m):
        ri = K[i]
        for c in range(n):
            ri[c] *= row_scale[i] * col_scale[c]
    T = w.t1
    frame_twists(
        lt.t_joint, lt.t_with_platform, 0, lt.t_s_joint.shape[0], lt.t_s_joint, lt.t_s_col, lt.t_s_kind,
        vt.pos_coord, vt.pos_cols, vt.rot_cols, p_s, p_s, p, axis, w.waxes, False, T,
    )  # fmt: skip
    for a in range(6):
        for c in range(n):
            G[a, c] = T[a, c] * twist_scale[a] * col_scale[c]
    for a in range(f):
        for c in range(n):
            G[6 + a, c] = 0.0
        col = act_cols[a]
        G[6 + a, col] = actuator_scale[a] * col_scale[col]


@njit(**JIT)
def drop_idle_columns(g) -> int:
    """Copy into g.Kc and g.Gc the columns of K and [T; S] that are not zero in both; returns their number.

    A rate whose column is zero in K, T and S (below ``IDLE_COLUMN_TOL``, unit-free:
    :func:`~pkm_dhj.compiled.bordered.idle_columns`) is a feasible motion that moves nothing, an idle mobility (the
    spin of an S-S rod): it adds zero singular values only, and removing it
    perturbs K, T and S by less than that.
    """
    K, G, Kc, Gc, idle = g.K, g.G, g.Kc, g.Gc, g.border.idle
    m, n = K.shape
    rows = G.shape[0]
    idle_columns(K, G, idle)
    kept = 0
    for c in range(n):
        if not idle[c]:
            for i in range(m):
                Kc[i, kept] = K[i, c]
            for a in range(rows):
                Gc[a, kept] = G[a, c]
            kept += 1
    return kept


@njit(**JIT)
def relative(s, k, count, scale) -> float:
    """``graph._relative`` of one pose: ``s[k] / max(s[0], scale)`` of ``count`` values (0 beyond, 1 for k < 0)."""
    if k < 0:
        return 1.0
    if k >= count:
        return 0.0
    top = max(s[0], scale)
    return s[k] / top if top > 0.0 else 0.0


@njit(**JIT)
def right_vectors_times(G, rows, W, r, c, out, col) -> None:
    """Column ``col`` of out = ``(G[:rows] Q V)[:, c]``, V = [W, I] the right singular vectors in Q's basis
    (G holds ``[T; S] Q``)."""
    if c >= r:
        for a in range(rows):
            out[a, col] = G[a, c]
        return
    for a in range(rows):
        acc = 0.0
        for k in range(r):
            acc += G[a, k] * W[k, c]
        out[a, col] = acc


@njit(**JIT)
def platform_gain(lt, n, r, dropped, g) -> bool:
    """Where K lost rank: do the ``n_feasible + 1`` least constrained motions move the platform in more than f
    ways (``graph._platform_gain``)?  ``dropped``: idle columns left out (they move nothing); g.Gc holds
    ``[T; S] Q``."""
    f = lt.f
    n_null = max(min(lt.n_feasible + 1, n + dropped) - dropped, 0)
    P = g.P
    for j in range(n_null):
        right_vectors_times(g.Gc, 6, g.W, r, n - n_null + j, P, j)
    k = singular_values(P, 6, n_null, g.work, g.s) if n_null else 0
    return relative(g.s, f, k, 1.0) > lt.tol


@njit(**JIT)
def feasible_motions(lt, g) -> tuple[int, int]:
    """C = [T N; S N] (g.Cb) of one pose, N a basis of null(K) (``graph.feasible_motions``) without the idle
    columns; returns (the reason index where K lost its generic rank, ``LOOPS_GAIN`` or ``LOOPS_RANK``, else -1;
    the number of columns of C).

    Reads g.K and g.G as :func:`loop_equations` left them.
    """
    if lt.bb_row_ptr.shape[0] > 2:  # K bordered block diagonal: block by block, where its certificate holds
        nf = bordered_motions(lt, g, g.border)
        if nf >= 0:
            return -1, nf
    n_rank, tol = lt.n_rank, lt.tol
    m = g.K.shape[0]
    n = drop_idle_columns(g)
    dropped = g.K.shape[1] - n
    Kc, Gc, Cb = g.Kc, g.Gc, g.Cb
    rows = Gc.shape[0]
    nf = n - n_rank
    if m == 0 or n_rank == 0:  # every motion is feasible: N = I
        for a in range(rows):
            for j in range(n):
                Cb[a, j] = Gc[a, j]
        return -1, n
    # the LQ K Q = [L 0], its reflectors applied to [T; S] as they come: g.Gc = [T; S] Q, whose last n - m
    # columns are [T; S] N, N = Q[:, m:] a basis of null(K) where K has full row rank
    r = lq_rows(Kc, m, n, Gc, rows, g.V, g.beta)
    decided = False
    if n_rank == m and m == r:  # generically of full row rank: try the certificate
        top = frobenius(Kc, m, m)
        inv = lower_inverse_norm(Kc, m, g.X)
        decided = top > 0.0 and inv < math.inf and 1.0 / (inv * top) >= tol
    if decided:
        for a in range(rows):
            for j in range(nf):
                Cb[a, j] = Gc[a, m + j]
        return -1, nf
    # the singular values and right singular vectors of K, from those of L: numpy's decision and basis
    Lw = g.Lw
    for i in range(m):
        for j in range(r):
            Lw[i, j] = Kc[i, j]
    jacobi_svd(Lw, m, r, g.W, g.sK)
    if relative(g.sK, n_rank - 1, r, 0.0) < tol:
        return (LOOPS_GAIN if platform_gain(lt, n, r, dropped, g) else LOOPS_RANK), 0
    for j in range(nf):
        right_vectors_times(Gc, rows, g.W, r, n_rank + j, Cb, j)
    return -1, nf


@njit(**JIT)
def without_idle(lt, g, nf) -> int:
    """Remove the idle mobilities from C (``loop_jacobian``, ``n_feasible > f``): afterwards the first f columns
    of g.Cb are ``[T N'; S N']``.  Returns the reason index of an idle flag (``GAINS_DOF``, ``IDLE_CHANGE``), of
    a serial singularity where fewer than f motions are left (those left out move nothing), or -1.

    ``nf``: the columns of C (the feasible motions but the idle columns left out).
    """
    f, tol = lt.f, lt.tol
    Cb, Cx = g.Cb, g.Cx
    rows = Cb.shape[0]
    if nf < f:  # A = T N has rank < f: numpy's idle flags stay off (s[f] = 0), its serial flag is raised
        return SERIAL
    if nf == f:
        return -1
    for a in range(rows):
        for j in range(nf):
            Cx[a, j] = Cb[a, j]
    left = pivoted_lq(Cb, rows, nf, f, g.Vc, g.bc, g.used)
    if left <= min(IDLE_FAST_TOL, tol):
        return -1
    # not certified: numpy's singular values of T N and SVD of C
    k = singular_values(Cx, 6, nf, g.work, g.s)
    if relative(g.s, f, k, 1.0) > tol:
        return GAINS_DOF
    jacobi_svd(Cx, rows, nf, g.Vc, g.s)
    if relative(g.s, f, min(rows, nf), 1.0) > tol:
        return IDLE_CHANGE
    for a in range(rows):  # C V[:, :f] = (U diag(s))[:, :f]
        for j in range(f):
            Cb[a, j] = Cx[a, j]
    return -1


@njit(**JIT)
def actuation_rows(lt, g, J) -> int:
    """J = [J_a; J_c] (6 x 6, with units) from ``A = T N'`` and ``B = S N'`` (the first f columns of g.Cb), or
    the reason index of a serial or actuation singularity (``loop_jacobian``'s last two flags)."""
    f, tol = lt.f, lt.tol
    twist_scale, actuator_scale = lt.twist_scale, lt.actuator_scale
    Cb, At, Q, s, y = g.Cb, g.At, g.Q, g.s, g.y
    singular_values(Cb, 6, f, g.work, s)
    if relative(s, f - 1, f, 1.0) < SERIAL_TOL:
        return SERIAL
    B = Cb[6:]
    singular_values(B, f, f, g.work, s)
    if relative(s, f - 1, f, 1.0) < tol:
        return ACTUATION
    # A = Q [L^T; 0] (the LQ of A^T); A^+ = L^-T Q[:, :f]^T, and Q[:, f:] spans the wrenches w^T A = 0
    six = Q.shape[0]
    for j in range(f):
        for k in range(six):
            At[j, k] = Cb[k, j]
    for a in range(six):
        for k in range(six):
            Q[a, k] = 1.0 if a == k else 0.0
    lq_rows(At, f, six, Q, six, g.Vq, g.bq)
    for i in range(f):  # row i of J_a = B[i] L^-T Q[:, :f]^T
        forward_substitution(At, f, B[i], y)
        for k in range(six):
            J[i, k] = dot_range(Q[k], y, 0, f) / actuator_scale[i] * twist_scale[k]
    for c in range(six - f):
        for k in range(six):
            J[f + c, k] = Q[k, f + c] * twist_scale[k]
    return -1


@njit(**JIT)
def loop_jacobian(vt, lt, R, p, axis, R_s, p_s, angles, w, g, J) -> int:
    """J = [J_a; J_c] of one pose into J (``graph.loop_jacobian``); returns -1, or the reason index of the first
    flag ``loop_jacobian`` raises there."""
    loop_equations(vt, lt, R, p, axis, R_s, p_s, angles, w, g)
    reason, nf = feasible_motions(lt, g)
    if reason < 0:
        reason = without_idle(lt, g, nf)
    if reason < 0:
        reason = actuation_rows(lt, g, J)
    return reason


@njit(**JIT)
def loop_status(reason) -> int:
    """The status of a ``loop_jacobian`` flag (by reason index)."""
    if reason == LOOPS_GAIN or reason == GAINS_DOF:
        return SINGULAR_CONSTRAINT
    if reason == ACTUATION:
        return SINGULAR_ACTUATION
    return SINGULAR_LIMB


@njit(**KERNEL)
def evaluate_graph(vt, lt, fk, state, code, out, want_J_pa, ref_mode) -> None:
    """J_pa, singular values, kappa, status and mode code of every pose whose code is still 0 (graph derivation).

    ``vt``: the tables of the velocity pose system (:func:`pkm_dhj.compiled.tables.solver_tables`);
    ``lt``: :func:`loop_tables`; ``fk``: the placements (R, p, axes) and ``state``
    (R, p, angles) of the solved poses; ``out``: J_pa, the singular values,
    kappa, the mode and ``which`` (the reason index of a flagged pose, see :func:`reasons`).
    """
    vt, lt = byref(vt), byref(lt)
    fkR, fkp, fkax = unowned(fk)
    R_s, p_s, angles = unowned(state)
    code = unowned(code)
    out = unowned(out)
    owned_w = make_work(vt.n_unknowns, vt.parent.shape[0])
    owned_g = make_graph_scratch(vt.n_equations, vt.n_unknowns, lt.f, lt.n_feasible, lt)
    owned_d = make_scratch(6, 0)
    w, g, d = byref(owned_w), byref(owned_g), byref(owned_d)
    et, ew = (vt, lt), (w, g, d)
    for i in range(fkR.shape[0]):
        if code[i] == OK:
            evaluate_graph_pose(
                et, ew, fkR[i], fkp[i], fkax[i], R_s[i], p_s[i], angles[i], i, code, out, want_J_pa, ref_mode
            )
    # the arrays behind the unowned aliases stay alive up to here
    if fkR.shape[0]:
        code[0] += 0 * (owned_w.t1.size + owned_g.K.size + owned_d.J.size)


@njit(**JIT)
def evaluate_graph_pose(et, ew, R, p, axis, R_p, p_p, angles, i, code, out, want_J_pa, ref_mode) -> None:
    """Pose ``i`` of :func:`evaluate_graph`: placements R, p, axis, platform pose R_p, p_p, angles; ``et``: the
    tables (velocity system, loops), ``ew``: the scratch (pose work, graph scratch, J_pa scratch).

    Writes ``code[i]`` and row i of ``out`` (J_pa, singular values, kappa, mode, ``which``: the reason index of
    a flagged pose, see :func:`reasons`).
    """
    vt, lt = et
    w, g, d = ew
    J_pa, sv, kappa, mode, which = out
    f, L, method = lt.f, lt.length_scale, lt.method
    six = d.J.shape[0]  # 6, as a variable (see dexterity.classify)
    reason = loop_jacobian(vt, lt, R, p, axis, R_p, p_p, angles, w, g, d.J)
    if reason >= 0:
        code[i] = loop_status(reason)
        which[i] = reason
        return
    kind, factored = classify(f, six, L, d)
    if kind != OK:
        code[i] = kind
        which[i] = J_CONSTRAINT if kind == SINGULAR_CONSTRAINT else J_ACTUATION
        return
    if method == 0:
        good, sign = eq12_factored(lt.J_pa0, f, six, R_p, want_J_pa, factored, d)
    else:
        good, sign = eq14(f, lt.independent, d)
    mc = -1 if sign == 0 else (1 if sign < 0 else 0)  # analysis._mode_code without limbs
    if good:
        mode[i] = mc
    if good and ref_mode >= 0 and mc >= 0 and mc != ref_mode:
        code[i] = MODE_CHANGE
        which[i] = MODE
        return
    if not good:
        code[i] = SINGULAR_POINTS if method == 0 else SINGULAR_ACTUATION
        which[i] = POINTS if method == 0 else EQ14
        return
    store(f, d.s_ok, d.Mm, want_J_pa, sv[i], kappa, i, J_pa)


def reasons() -> tuple[str, ...]:
    """The message of each reason index ``which`` of :func:`evaluate_graph` (as the numpy path words them)."""
    from .. import analysis

    return GRAPH_REASONS + (
        analysis.CONSTRAINT_LOST,
        analysis.ACTUATION_LOST,
        analysis.POINTS_SINGULAR,
        analysis.EQ14_SINGULAR,
        analysis.MODE_CHANGE,
    )


def graph_tables(mech: Mechanism, spec: DhjSpec) -> tuple:
    """The tables of :func:`evaluate_graph` for a mechanism and spec: those of the velocity pose system and
    :func:`loop_tables`, built once."""
    from ..memo import per_object
    from ..solve import system
    from .tables import solver_tables

    cache = per_object(mech)
    key = ("loop tables", spec)
    if key not in cache:
        vt = solver_tables(system(mech, "velocity"))
        cache[key] = (vt, loop_tables(mech, spec, vt))
    return cache[key]
