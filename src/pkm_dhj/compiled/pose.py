"""Compiled pose solving: tree kinematics, closure residuals and Jacobians, damped Newton, continuation.

One pose at a time inside a loop over the batch; the arithmetic is that of
:mod:`pkm_dhj.kinematics`, :mod:`pkm_dhj.closure` and :mod:`pkm_dhj.solve`
(see there for the equations and units), driven by the flat tables of
:mod:`pkm_dhj.compiled.tables`.  Newton takes the numpy solver's decisions
(convergence, chord steps), each pose on its own residuals: a pose's iterations
do not depend on the others of its batch.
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
    cholesky,
    cholesky_solve,
    cross3,
    lu_factor,
    lu_solve,
    matmul3,
    matvec3,
    rodrigues,
    small_inverse,
    tmatvec3,
    unowned,
)

# joint kinds (tables.JOINT_KINDS)
REVOLUTE, PRISMATIC, FREEFLYER = 0, 1, 2
# closure position kinds and rotation kinds (tables.POSITION_KINDS, tables.ROTATION_KINDS)
POINT, LINE, PLANE = 0, 1, 2
ROT_NONE, ROT_FULL, ROT_AXIS, ROT_NORMAL = 0, 1, 2, 3
# factor kinds of the Newton step
# (NORMAL and MINNORM: Cholesky factors of the damped Gram matrix; the _LU kinds: its LU, where Cholesky failed)
SQUARE, NORMAL, MINNORM, BLOCK, NORMAL_LU, MINNORM_LU = 0, 1, 2, 3, 4, 5
# a sweep's pose starts from its prediction moved by its neighbours' prediction errors where that move shifts no
# unknown by more than this many Newton step limits (:func:`continuation`)
CARRY_LIMIT = 0.5
# how a sweep's pose takes its neighbours' prediction errors (:func:`continuation`'s ``carry`` codes): not at all
# (a cell solved from q = 0: its error is not carried either, and its line's chain ends at it; NO_CARRY_START: a
# line's first cell so, which ends the chain of the lines' first cells too), as the next cell of a grid line, as a
# line's first cell next to the previous line's first, or as a line's first cell without one
NO_CARRY, CONTINUES, STARTS, FIRST_START, NO_CARRY_START = 0, 1, 2, 3, 4


TRIG_STEP = 2.0**-5  # (rad) the series of sin_cos: truncated below 1e-21
TRIG_CHAIN = 4


@njit(**INLINE)
def sin_cos(x, slot, trig) -> tuple[float, float]:
    """sin x and cos x, from the values last found in row ``slot`` of ``trig`` (x, sin, cos, additions) where
    x is the same or within :data:`TRIG_STEP` of it, else from libm; the row then holds x.

    Near the last value (a Newton step on, or nearly the same angle at a neighbouring pose) by angle addition
    with the series of sin d and cos d - 1 (truncated below 1e-21), each addition within about eps of libm's
    value (an absolute error: what the rotation formulas need; near a zero of sin or cos that is many ulps of
    the value), at most :data:`TRIG_CHAIN` additions in a row.  The sweeps' joints and angles change by such steps: a
    third of the sines and cosines of a pose, which cost more than its 3 x 3 products.
    """
    last = trig[slot, 0]
    if x == last:
        return trig[slot, 1], trig[slot, 2]
    d = x - last
    if abs(d) < TRIG_STEP and trig[slot, 3] < TRIG_CHAIN:
        d2 = d * d
        sd = d + d * d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0 + d2 * (-1.0 / 5040.0 + d2 * (1.0 / 362880.0))))
        cd = d2 * (-0.5 + d2 * (1.0 / 24.0 + d2 * (-1.0 / 720.0 + d2 * (1.0 / 40320.0))))
        s0, c0 = trig[slot, 1], trig[slot, 2]
        s = s0 + (c0 * sd + s0 * cd)
        c = c0 + (c0 * cd - s0 * sd)
        trig[slot, 3] += 1.0
    else:
        s, c = math.sin(x), math.cos(x)
        trig[slot, 3] = 0.0
    trig[slot, 0] = x
    trig[slot, 1] = s
    trig[slot, 2] = c
    return s, c


@njit(**INLINE)
def forget_trig(trig) -> None:
    """Forget the sines and cosines :func:`sin_cos` found (for another pose: a pose's values come from its own
    computations only, whatever its batch)."""
    for k in range(trig.shape[0]):
        trig[k, 0] = np.nan


@njit(**INLINE)
def start_trig(trig, angle_trig, i) -> None:
    """:func:`forget_trig`, then rows 0-2 (the angles') from ``angle_trig[i]`` where given (the sines and cosines
    :func:`set_targets` found for pose i)."""
    forget_trig(trig)
    if angle_trig.shape[0]:
        for k in range(3):
            for c in range(4):
                trig[k, c] = angle_trig[i, k, c]


@njit(**INLINE)
def rotation(convention, a, out, trig) -> None:
    """R_world_platform from three angles (:func:`pkm_dhj.rotations.rotation`); convention 0 zxz, 1 rpy.

    ``trig``: the sines and cosines last found (:func:`sin_cos`; rows 0-2 of ``trig`` for the angles).
    """
    sa, ca = sin_cos(a[0], 0, trig)
    sb, cb = sin_cos(a[1], 1, trig)
    sc, cc = sin_cos(a[2], 2, trig)
    if convention == 0:
        out[0, 0] = ca * cc - sa * cb * sc
        out[0, 1] = -ca * sc - sa * cb * cc
        out[0, 2] = sa * sb
        out[1, 0] = sa * cc + ca * cb * sc
        out[1, 1] = -sa * sc + ca * cb * cc
        out[1, 2] = -ca * sb
        out[2, 0] = sb * sc
        out[2, 1] = sb * cc
        out[2, 2] = cb
    else:
        out[0, 0] = cc * cb
        out[0, 1] = cc * sb * sa - sc * ca
        out[0, 2] = cc * sb * ca + sc * sa
        out[1, 0] = sc * cb
        out[1, 1] = sc * sb * sa + cc * ca
        out[1, 2] = sc * sb * ca - cc * sa
        out[2, 0] = -sb
        out[2, 1] = cb * sa
        out[2, 2] = cb * ca


@njit(**INLINE)
def angles_from_rotation(convention, R, out) -> None:
    """Angles of a rotation (:func:`pkm_dhj.rotations.angles_from_rotation`, the same gimbal-lock rule)."""
    if convention == 0:
        out[1] = math.acos(min(max(R[2, 2], -1.0), 1.0))
        out[0] = math.atan2(R[0, 2], -R[1, 2])
        out[2] = math.atan2(R[2, 0], R[2, 1])
        if abs(math.sin(out[1])) < 1e-9:
            out[0] = 0.0
            sign = 1.0 if R[2, 2] > 0.0 else (-1.0 if R[2, 2] < 0.0 else 0.0)
            out[2] = math.atan2(R[1, 0], R[0, 0]) * sign
    else:
        out[1] = math.asin(min(max(-R[2, 0], -1.0), 1.0))
        out[0] = math.atan2(R[2, 1], R[2, 2])
        out[2] = math.atan2(R[1, 0], R[0, 0])
        if abs(math.cos(out[1])) < 1e-9:
            out[0] = 0.0
            out[2] = math.atan2(-R[0, 1], R[1, 1])


@njit(**JIT)
def angular_axes(convention, a, out, trig) -> None:
    """World angular velocity per unit rate of each angle, rows (:func:`pkm_dhj.rotations.angular_axes`).

    For ``R = R_1 R_2 R_3`` the rates give ``w = e_1 d1 + R_1 e_2 d2 + R_1 R_2 e_3 d3``, in closed form:
    zxz (R_z(a0) R_x(a1) R_z(a2)): rows z, ``(c0, s0, 0)``, ``(s0 s1, -c0 s1, c1)``; rpy (R_z(a2) R_y(a1)
    R_x(a0)): row 2 z, row 1 ``(-s2, c2, 0)``, row 0 ``(c2 c1, s2 c1, -s1)``.
    """
    if convention == 0:
        s0, c0 = sin_cos(a[0], 0, trig)
        s1, c1 = sin_cos(a[1], 1, trig)
        out[0, 0], out[0, 1], out[0, 2] = 0.0, 0.0, 1.0
        out[1, 0], out[1, 1], out[1, 2] = c0, s0, 0.0
        out[2, 0], out[2, 1], out[2, 2] = s0 * s1, -c0 * s1, c1
    else:
        s1, c1 = sin_cos(a[1], 1, trig)
        s2, c2 = sin_cos(a[2], 2, trig)
        out[2, 0], out[2, 1], out[2, 2] = 0.0, 0.0, 1.0
        out[1, 0], out[1, 1], out[1, 2] = -s2, c2, 0.0
        out[0, 0], out[0, 1], out[0, 2] = c2 * c1, s2 * c1, -s1


@njit(**JIT)
def forward(parent, kind, dof, place, theta, R_ff, p_ff, R, p, axis, trig) -> None:
    """World placements R (J, 3, 3), p (J, 3) and joint axes (J, 3) of one pose (``TreeKinematics.forward``).

    ``place``: the joints' placement tables (R_place, p_place, R_cross, R_cross2, place_axis of
    :data:`~pkm_dhj.compiled.tables.SolverTables`); a revolute joint's frame is
    ``R_parent (R_place + sin(theta) R_place [u]x + (1 - cos(theta)) R_place [u]x^2)`` (Rodrigues'
    formula, its products with R_place taken once in the tables), composed with full 3 x 3 products,
    whatever its orientation (a prismatic joint's: R_parent R_place).  ``trig``: the sines and cosines last
    found (:func:`sin_cos`; row 3 + j for joint j).
    """
    R_place, p_place, R_cross, R_cross2, place_axis = place
    for i in range(3):
        p[0, i] = 0.0
        axis[0, i] = 0.0
        for j in range(3):
            R[0, i, j] = 1.0 if i == j else 0.0
    for j in range(1, parent.shape[0]):
        if kind[j] == FREEFLYER:
            for a in range(3):
                p[j, a] = p_ff[a]
                axis[j, a] = 0.0
                for b in range(3):
                    R[j, a, b] = R_ff[a, b]
            continue
        # the parent's placement in locals, read once (the writes to R[j] below could alias R[par] for the
        # compiler, which would then read it again after each)
        par = parent[j]
        r00, r01, r02 = R[par, 0, 0], R[par, 0, 1], R[par, 0, 2]
        r10, r11, r12 = R[par, 1, 0], R[par, 1, 1], R[par, 1, 2]
        r20, r21, r22 = R[par, 2, 0], R[par, 2, 1], R[par, 2, 2]
        x, y, z = p_place[j, 0], p_place[j, 1], p_place[j, 2]
        px = r00 * x + r01 * y + r02 * z + p[par, 0]
        py = r10 * x + r11 * y + r12 * z + p[par, 1]
        pz = r20 * x + r21 * y + r22 * z + p[par, 2]
        x, y, z = place_axis[j, 0], place_axis[j, 1], place_axis[j, 2]
        ax, ay, az = r00 * x + r01 * y + r02 * z, r10 * x + r11 * y + r12 * z, r20 * x + r21 * y + r22 * z
        axis[j, 0], axis[j, 1], axis[j, 2] = ax, ay, az
        value = theta[dof[j]]
        if kind[j] == REVOLUTE:
            s, c = sin_cos(value, 3 + j, trig)
            c = 1.0 - c
        else:
            s, c = 0.0, 0.0
            px, py, pz = px + value * ax, py + value * ay, pz + value * az
        p[j, 0], p[j, 1], p[j, 2] = px, py, pz
        for b in range(3):  # column b of R_place exp([u]x theta), then of R_parent times it
            k0 = R_place[j, 0, b] + s * R_cross[j, 0, b] + c * R_cross2[j, 0, b]
            k1 = R_place[j, 1, b] + s * R_cross[j, 1, b] + c * R_cross2[j, 1, b]
            k2 = R_place[j, 2, b] + s * R_cross[j, 2, b] + c * R_cross2[j, 2, b]
            R[j, 0, b] = r00 * k0 + r01 * k1 + r02 * k2
            R[j, 1, b] = r10 * k0 + r11 * k1 + r12 * k2
            R[j, 2, b] = r20 * k0 + r21 * k1 + r22 * k2


@njit(**INLINE)
def frame_world(joint, fR, fp, R, p, R_state, p_state, R_out, p_out) -> None:
    """World placement of a frame fixed to ``joint`` (joint < 0: the pose itself, a virtual target frame)."""
    if joint < 0:
        for a in range(3):
            p_out[a] = p_state[a]
            for b in range(3):
                R_out[a, b] = R_state[a, b]
        return
    for a in range(3):  # (a row of R read into locals once per output row)
        r0, r1, r2 = R[joint, a, 0], R[joint, a, 1], R[joint, a, 2]
        p_out[a] = r0 * fp[0] + r1 * fp[1] + r2 * fp[2] + p[joint, a]
        for b in range(3):
            R_out[a, b] = r0 * fR[0, b] + r1 * fR[1, b] + r2 * fR[2, b]


@njit(**INLINE)
def frame_point(joint, f_p, f, R, p, p_state, p_out) -> None:
    """The world origin of frame ``f`` (its offset ``f_p[f]``) fixed to ``joint`` (:func:`frame_world` without
    the orientation)."""
    if joint < 0:
        for a in range(3):
            p_out[a] = p_state[a]
        return
    x, y, z = f_p[f, 0], f_p[f, 1], f_p[f, 2]
    for a in range(3):
        p_out[a] = R[joint, a, 0] * x + R[joint, a, 1] * y + R[joint, a, 2] * z + p[joint, a]


@njit(**INLINE)
def platform_world(t, R, p, R_out, p_out) -> None:
    """The platform frame O' from the tree placements (``PoseSystem.platform_from_tree``)."""
    frame_world(t.plat_joint, t.plat_R, t.plat_p, R, p, R_out, p_out, R_out, p_out)


# The per-pose functions below read the tables' fields into locals once, before any loop: reading a
# field of a tuple of arrays inside a loop costs a reference count per read.


@njit(**JIT)
def pose_forward(t, theta, R_state, p_state, R, p, axis, w) -> None:
    """Tree placements of one pose; a floating platform's free-flyer is placed from the pose."""
    R_ff, p_ff = w.R_ff, w.p_ff
    if t.floating:
        plat_R = t.plat_R
        for a in range(3):
            for b in range(3):
                R_ff[a, b] = R_state[a, 0] * plat_R[b, 0] + R_state[a, 1] * plat_R[b, 1] + R_state[a, 2] * plat_R[b, 2]
        matvec3(R_ff, t.plat_p, p_ff)
        for a in range(3):
            p_ff[a] = p_state[a] - p_ff[a]
    place = (t.R_place, t.p_place, t.R_cross, t.R_cross2, t.place_axis)
    forward(t.parent, t.kind, t.dof, place, theta, R_ff, p_ff, R, p, axis, w.trig)


@njit(**JIT)
def residuals(t, theta, R_state, p_state, R, p, axis, r, w) -> None:
    """Tree placements and every closure residual r (m,) [m, rad] of one pose (``PoseSystem.residuals``)."""
    pose_forward(t, theta, R_state, p_state, R, p, axis, w)
    e_frame1, e_frame2, e_pos, e_rot, e_row = t.e_frame1, t.e_frame2, t.e_pos, t.e_rot, t.e_row
    e_u, e_v, e_axis, e_axis2, e_R12, e_b0, e_ref = t.e_u, t.e_v, t.e_axis, t.e_axis2, t.e_R12, t.e_b0, t.e_ref
    f_joint, f_R, f_p = t.f_joint, t.f_R, t.f_p
    R1, p1, R2, p2, d, v3, b3, A3, E = w.R1, w.p1, w.R2, w.p2, w.d3, w.v3, w.b3, w.A3, w.B3
    for e in range(e_frame1.shape[0]):
        f1, f2 = e_frame1[e], e_frame2[e]
        row = e_row[e]
        pos, rot = e_pos[e], e_rot[e]
        if pos == POINT and rot == ROT_NONE:  # coincident points: the frames' origins only
            frame_point(f_joint[f1], f_p, f1, R, p, p_state, p1)
            frame_point(f_joint[f2], f_p, f2, R, p, p_state, p2)
            for a in range(3):
                r[row + a] = p2[a] - p1[a]
            continue
        frame_world(f_joint[f1], f_R[f1], f_p[f1], R, p, R_state, p_state, R1, p1)
        frame_world(f_joint[f2], f_R[f2], f_p[f2], R, p, R_state, p_state, R2, p2)
        for a in range(3):
            d[a] = p2[a] - p1[a]
        tmatvec3(R1, d, v3)
        if pos == POINT:
            for a in range(3):
                r[row + a] = v3[a]
            row += 3
        elif pos == LINE:
            r[row] = v3[0] * e_u[e, 0] + v3[1] * e_u[e, 1] + v3[2] * e_u[e, 2]
            r[row + 1] = v3[0] * e_v[e, 0] + v3[1] * e_v[e, 1] + v3[2] * e_v[e, 2]
            row += 2
        else:
            r[row] = v3[0] * e_axis[e, 0] + v3[1] * e_axis[e, 1] + v3[2] * e_axis[e, 2]
            row += 1
        if rot == ROT_NONE:
            continue
        relative_rotation(R1, R2, A3)  # R12 = R1^T R2
        if rot == ROT_FULL:
            reference_error(A3, e_R12[e], E)
            r[row] = 0.5 * (E[2, 1] - E[1, 2])
            r[row + 1] = 0.5 * (E[0, 2] - E[2, 0])
            r[row + 2] = 0.5 * (E[1, 0] - E[0, 1])
        elif rot == ROT_AXIS:
            matvec3(A3, e_b0[e], b3)
            r[row] = b3[0] * e_u[e, 0] + b3[1] * e_u[e, 1] + b3[2] * e_u[e, 2]
            r[row + 1] = b3[0] * e_v[e, 0] + b3[1] * e_v[e, 1] + b3[2] * e_v[e, 2]
        else:
            matvec3(A3, e_axis2[e], b3)
            r[row] = b3[0] * e_axis[e, 0] + b3[1] * e_axis[e, 1] + b3[2] * e_axis[e, 2] - e_ref[e]


@njit(**INLINE)
def relative_rotation(R1, R2, out) -> None:
    """``out = R1^T R2``."""
    for i in range(3):
        for k in range(3):
            out[i, k] = R1[0, i] * R2[0, k] + R1[1, i] * R2[1, k] + R1[2, i] * R2[2, k]


@njit(**INLINE)
def reference_error(R12, R12_ref, out) -> None:
    """``out = R12 R12_ref^T``: the rotation away from the reference relative orientation."""
    for i in range(3):
        for k in range(3):
            out[i, k] = R12[i, 0] * R12_ref[k, 0] + R12[i, 1] * R12_ref[k, 1] + R12[i, 2] * R12_ref[k, 2]


@njit(**JIT)
def frame_twists(
    joint, with_platform, s_lo, s_hi, s_joint, s_col, s_kind, pos_coord, pos_cols, rot_cols, point, p_state, p, axis,
    waxes, linear_only, out,
) -> None:  # fmt: skip
    """World twists (6, n_unknowns) of a point fixed to a frame's body per unit rate of each unknown.

    ``joint`` is the frame's joint (< 0: the pose itself), ``s_lo:s_hi`` its support entries.
    """
    out[:, :] = 0.0
    support_twists(
        joint, with_platform, s_lo, s_hi, s_joint, s_col, s_kind, pos_coord, pos_cols, rot_cols, point, p_state, p,
        axis, waxes, linear_only, out,
    )  # fmt: skip


@njit(**INLINE)  # (inlined: twice per equation and Newton step, its call cost as much as its arithmetic)
def support_twists(
    joint, with_platform, s_lo, s_hi, s_joint, s_col, s_kind, pos_coord, pos_cols, rot_cols, point, p_state, p, axis,
    waxes, linear_only, out,
) -> None:  # fmt: skip
    """:func:`frame_twists` in the columns of the unknowns that move the frame only (the others are left
    as they are: the caller zeroes those it reads)."""
    if joint < 0:
        with_platform = True
    else:
        for s in range(s_lo, s_hi):
            j, col = s_joint[s], s_col[s]
            if s_kind[s] == REVOLUTE:
                ax, ay, az = axis[j, 0], axis[j, 1], axis[j, 2]
                if not linear_only:
                    out[3, col] = ax
                    out[4, col] = ay
                    out[5, col] = az
                dx, dy, dz = point[0] - p[j, 0], point[1] - p[j, 1], point[2] - p[j, 2]
                out[0, col] = ay * dz - az * dy
                out[1, col] = az * dx - ax * dz
                out[2, col] = ax * dy - ay * dx
            else:
                out[0, col] = axis[j, 0]
                out[1, col] = axis[j, 1]
                out[2, col] = axis[j, 2]
    if with_platform:
        for k in range(pos_cols.shape[0]):
            out[pos_coord[k], pos_cols[k]] = 1.0
        dx, dy, dz = point[0] - p_state[0], point[1] - p_state[1], point[2] - p_state[2]
        for k in range(rot_cols.shape[0]):
            col = rot_cols[k]
            wx, wy, wz = waxes[k, 0], waxes[k, 1], waxes[k, 2]
            if not linear_only:
                out[3, col] = wx
                out[4, col] = wy
                out[5, col] = wz
            out[0, col] = wy * dz - wz * dy
            out[1, col] = wz * dx - wx * dz
            out[2, col] = wx * dy - wy * dx


@njit(**JIT)
def rotation_axes(t, angles, w) -> None:
    """w.waxes rows: world axes of the rotation unknowns (``PoseSystem._rotation_axes``)."""
    waxes = w.waxes
    free_angles = t.free_angles
    if t.local_rotation:
        for k in range(3):
            for a in range(3):
                waxes[k, a] = 1.0 if k == a else 0.0
    elif free_angles.shape[0]:
        all_axes = w.all_axes
        angular_axes(t.convention, angles, all_axes, w.trig)
        for k in range(free_angles.shape[0]):
            for a in range(3):
                waxes[k, a] = all_axes[free_angles[k], a]


@njit(**JIT)
def jacobian(t, R_state, p_state, angles, R, p, axis, J, w) -> None:
    """Derivatives J (m, n_unknowns) of the residuals of one pose (``PoseSystem.jacobian``)."""
    rotation_axes(t, angles, w)
    t1, t2, waxes = w.t1, w.t2, w.waxes
    e_frame1, e_frame2, e_pos, e_rot, e_row = t.e_frame1, t.e_frame2, t.e_pos, t.e_rot, t.e_row
    e_u, e_v, e_axis, e_axis2, e_R12, e_b0 = t.e_u, t.e_v, t.e_axis, t.e_axis2, t.e_R12, t.e_b0
    f_joint, f_R, f_p, f_with = t.f_joint, t.f_R, t.f_p, t.f_with_platform
    s_ptr, s_joint, s_col, s_kind = t.s_ptr, t.s_joint, t.s_col, t.s_kind
    pos_coord, pos_cols, rot_cols = t.pos_coord, t.pos_cols, t.rot_cols
    e_ptr, e_cols = t.e_ptr, t.e_cols
    R1, p1, R2, p2, d, v3, b3, A3, B3, C3 = w.R1, w.p1, w.R2, w.p2, w.d3, w.v3, w.b3, w.A3, w.B3, w.C3
    bu, bv, dp, wr = w.bu, w.bv, w.dp, w.wr
    J[:, :] = 0.0
    for e in range(e_frame1.shape[0]):
        f1, f2 = e_frame1[e], e_frame2[e]
        pos, rot = e_pos[e], e_rot[e]
        linear = rot == ROT_NONE and pos == POINT
        if linear:  # coincident points: the frames' origins only
            frame_point(f_joint[f1], f_p, f1, R, p, p_state, p1)
            frame_point(f_joint[f2], f_p, f2, R, p, p_state, p2)
        else:
            frame_world(f_joint[f1], f_R[f1], f_p[f1], R, p, R_state, p_state, R1, p1)
            frame_world(f_joint[f2], f_R[f2], f_p[f2], R, p, R_state, p_state, R2, p2)
        lo, hi = e_ptr[e], e_ptr[e + 1]  # the unknowns that move either frame: the row's support
        for kk in range(lo, hi):
            k = e_cols[kk]
            for a in range(6):
                t1[a, k] = 0.0
                t2[a, k] = 0.0
        support_twists(
            f_joint[f1], f_with[f1], s_ptr[f1], s_ptr[f1 + 1], s_joint, s_col, s_kind, pos_coord, pos_cols, rot_cols,
            p1, p_state, p, axis, waxes, linear, t1,
        )  # fmt: skip
        support_twists(
            f_joint[f2], f_with[f2], s_ptr[f2], s_ptr[f2 + 1], s_joint, s_col, s_kind, pos_coord, pos_cols, rot_cols,
            p2, p_state, p, axis, waxes, linear, t2,
        )  # fmt: skip
        row = e_row[e]
        if linear:
            for kk in range(lo, hi):
                k = e_cols[kk]
                for a in range(3):
                    J[row + a, k] = t2[a, k] - t1[a, k]
            continue
        for a in range(3):
            d[a] = p2[a] - p1[a]
        relative_rotation(R1, R2, A3)
        if rot == ROT_FULL:
            reference_error(A3, e_R12[e], B3)
            trace = B3[0, 0] + B3[1, 1] + B3[2, 2]
            for i in range(3):
                for k in range(3):
                    C3[i, k] = 0.5 * ((trace if i == k else 0.0) - B3[i, k])
        elif rot == ROT_AXIS:
            matvec3(A3, e_b0[e], b3)
            cross3(b3, e_u[e], bu)
            cross3(b3, e_v[e], bv)
        elif rot == ROT_NORMAL:
            matvec3(A3, e_axis2[e], b3)
            cross3(b3, e_axis[e], bu)
        for kk in range(lo, hi):
            k = e_cols[kk]
            # relative velocity of frame2's origin and relative angular velocity, frame1 axes
            w1x, w1y, w1z = t1[3, k], t1[4, k], t1[5, k]
            v3[0] = t2[0, k] - t1[0, k] - (w1y * d[2] - w1z * d[1])
            v3[1] = t2[1, k] - t1[1, k] - (w1z * d[0] - w1x * d[2])
            v3[2] = t2[2, k] - t1[2, k] - (w1x * d[1] - w1y * d[0])
            tmatvec3(R1, v3, dp)
            v3[0] = t2[3, k] - w1x
            v3[1] = t2[4, k] - w1y
            v3[2] = t2[5, k] - w1z
            tmatvec3(R1, v3, wr)
            rr = row
            if pos == POINT:
                J[rr, k] = dp[0]
                J[rr + 1, k] = dp[1]
                J[rr + 2, k] = dp[2]
                rr += 3
            elif pos == LINE:
                J[rr, k] = e_u[e, 0] * dp[0] + e_u[e, 1] * dp[1] + e_u[e, 2] * dp[2]
                J[rr + 1, k] = e_v[e, 0] * dp[0] + e_v[e, 1] * dp[1] + e_v[e, 2] * dp[2]
                rr += 2
            else:
                J[rr, k] = e_axis[e, 0] * dp[0] + e_axis[e, 1] * dp[1] + e_axis[e, 2] * dp[2]
                rr += 1
            if rot == ROT_FULL:
                for i in range(3):
                    J[rr + i, k] = C3[i, 0] * wr[0] + C3[i, 1] * wr[1] + C3[i, 2] * wr[2]
            elif rot == ROT_AXIS:
                J[rr, k] = bu[0] * wr[0] + bu[1] * wr[1] + bu[2] * wr[2]
                J[rr + 1, k] = bv[0] * wr[0] + bv[1] * wr[1] + bv[2] * wr[2]
            elif rot == ROT_NORMAL:
                J[rr, k] = bu[0] * wr[0] + bu[1] * wr[1] + bu[2] * wr[2]


@njit(**JIT)
def factor(kind, J, A, piv, p_ptr, p_cols, damping) -> int:
    """Factor the Newton system of one pose; returns the factor kind used (``PoseSystem._factor``).

    SQUARE: LU of J (an exactly singular J falls back to NORMAL, as the numpy step does); NORMAL:
    ``J^T J + mu I``; MINNORM: ``J J^T + mu I``, mu = damping trace / size + 1e-300
    (``PoseSystem.damping``).  Those are symmetric positive definite: their Cholesky factor (half the
    work of the numpy path's LU, the same solution to rounding), or their LU where Cholesky finds a pivot
    that is not positive (NORMAL_LU, MINNORM_LU).
    ``p_cols[p_ptr[q]:p_ptr[q + 1]]``: the columns where rows i and j of J can both be nonzero (ascending), for
    the q-th pair i <= j (row-major), the only terms of their product in J J^T (the others are exact zeros,
    so the sums are the same).
    """
    m, n = J.shape
    if kind == SQUARE:
        for i in range(n):
            for j in range(n):
                A[i, j] = J[i, j]
        if lu_factor(A, n, piv):
            return SQUARE
        kind = NORMAL
    k = damped_gram(kind, J, A, p_ptr, p_cols, damping)
    if cholesky(A, k):
        return kind
    damped_gram(kind, J, A, p_ptr, p_cols, damping)  # (the failed Cholesky spoilt A's lower triangle)
    lu_factor(A, k, piv)
    return NORMAL_LU if kind == NORMAL else MINNORM_LU


@njit(**JIT)
def damped_gram(kind, J, A, p_ptr, p_cols, damping) -> int:
    """``J^T J + mu I`` (NORMAL) or ``J J^T + mu I`` (MINNORM) into ``A[:k, :k]``; returns k."""
    m, n = J.shape
    k = n if kind == NORMAL else m
    trace = 0.0
    pair = 0
    for i in range(k):
        for j in range(i, k):
            s = 0.0
            if kind == NORMAL:
                for q in range(m):
                    s += J[q, i] * J[q, j]
            else:
                for qq in range(p_ptr[pair], p_ptr[pair + 1]):
                    q = p_cols[qq]
                    s += J[i, q] * J[j, q]
                pair += 1
            A[i, j] = s
            A[j, i] = s
        trace += A[i, i]
    mu = damping * trace / max(1, k) + 1e-300
    for i in range(k):
        A[i, i] += mu
    return k


@njit(**JIT)
def newton_step(kind, J, A, piv, r, clamp, step, y) -> None:
    """The damped Gauss-Newton step of one pose, clamped to the step limits (``PoseSystem._step``)."""
    m, n = J.shape
    if kind == SQUARE:
        for i in range(n):
            step[i] = r[i]
        lu_solve(A, n, piv, step)
    elif kind == NORMAL or kind == NORMAL_LU:
        for i in range(n):
            s = 0.0
            for q in range(m):
                s += J[q, i] * r[q]
            step[i] = s
        if kind == NORMAL:
            cholesky_solve(A, n, step)
        else:
            lu_solve(A, n, piv, step)
    else:
        for i in range(m):
            y[i] = r[i]
        if kind == MINNORM:
            cholesky_solve(A, m, y)
        else:
            lu_solve(A, m, piv, y)
        for i in range(n):
            s = 0.0
            for q in range(m):
                s += J[q, i] * y[q]
            step[i] = s
    limited_step(step, clamp)


@njit(**JIT)
def limited_step(step, clamp) -> None:
    """``step = -step``, scaled down where an entry exceeds its step limit (``PoseSystem._step``)."""
    n = step.shape[0]
    within = True
    for i in range(n):
        step[i] = -step[i]
        if not abs(step[i]) <= clamp[i]:  # (NaN too)
            within = False
    if within:  # every |step_i| / clamp_i <= 1 (a correctly rounded quotient of numbers a <= b is <= 1): unscaled
        return
    ratio = 0.0
    for i in range(n):
        x = abs(step[i]) / clamp[i]
        if x > ratio or x != x:
            ratio = x
    limit = max(1.0, ratio) if ratio == ratio else ratio
    for i in range(n):
        step[i] = step[i] / limit


@njit(**JIT)
def block_factor(b_ptr, b_rows, b_cols, J, Ab, pivb) -> bool:
    """Factor each diagonal block ``J[rows_b][:, cols_b]`` into ``Ab[b]``: its inverse where it has at most
    three rows (:func:`~pkm_dhj.compiled.linalg.small_inverse`), else its LU; False on an exactly singular block.

    The blocks (:func:`pkm_dhj.compiled.tables._blocks`) are the equations that
    share unknowns: J is block diagonal up to a permutation, and the Newton
    step is the solution of each block's system (as the whole LU's, to rounding).
    """
    for b in range(b_ptr.shape[0] - 1):
        lo, hi = b_ptr[b], b_ptr[b + 1]
        nb = hi - lo
        A = Ab[b]
        for i in range(nb):
            row = b_rows[lo + i]
            for j in range(nb):
                A[i, j] = J[row, b_cols[lo + j]]
        if not (small_inverse(A, nb) if nb <= 3 else lu_factor(A, nb, pivb[b])):
            return False
    return True


@njit(**JIT)
def block_step(b_ptr, b_rows, b_cols, Ab, pivb, r, clamp, step, y) -> None:
    """The Newton step from :func:`block_factor`'s blocks, clamped as :func:`newton_step`'s."""
    for b in range(b_ptr.shape[0] - 1):
        lo, hi = b_ptr[b], b_ptr[b + 1]
        nb = hi - lo
        A = Ab[b]
        if nb <= 3:  # (the inverse)
            for i in range(nb):
                s = 0.0
                for j in range(nb):
                    s += A[i, j] * r[b_rows[lo + j]]
                step[b_cols[lo + i]] = s
            continue
        for i in range(nb):
            y[i] = r[b_rows[lo + i]]
        lu_solve(A, nb, pivb[b], y)
        for i in range(nb):
            step[b_cols[lo + i]] = y[i]
    limited_step(step, clamp)


@njit(**JIT)
def update(t, theta, R_state, p_state, angles, step, w) -> None:
    """Apply a step to one pose (``PoseSystem.update``)."""
    free_dofs, pos_coord, pos_cols, rot_cols, free_angles = (
        t.free_dofs,
        t.pos_coord,
        t.pos_cols,
        t.rot_cols,
        t.free_angles,
    )
    for k in range(free_dofs.shape[0]):
        theta[free_dofs[k]] += step[k]
    for k in range(pos_cols.shape[0]):
        p_state[pos_coord[k]] += step[pos_cols[k]]
    if t.local_rotation:
        v3, A3, B3 = w.v3, w.A3, w.B3
        for k in range(3):
            v3[k] = step[rot_cols[k]]
        rodrigues(v3, A3)
        matmul3(A3, R_state, B3)
        for a in range(3):
            for b in range(3):
                R_state[a, b] = B3[a, b]
    elif free_angles.shape[0]:
        for k in range(free_angles.shape[0]):
            angles[free_angles[k]] += step[rot_cols[k]]
        rotation(t.convention, angles, R_state, w.trig)


@njit(**JIT)
def finish(t, R_state, p_state, angles, R, p, w) -> None:
    """Pose outputs consistent with the solved joints (``PoseSystem.finish``)."""
    tree_pose = t.tree_pose
    if tree_pose:
        A3, v3 = w.A3, w.v3
        platform_world(t, R, p, A3, v3)
        for a in range(3):
            p_state[a] = v3[a]
            for b in range(3):
                R_state[a, b] = A3[a, b]
    if t.local_rotation or tree_pose:
        angles_from_rotation(t.convention, R_state, angles)


@njit(**JIT)
def is_flipped(t, R_state, p_state, R, p, w) -> bool:
    """Whether a full or axis orientation constraint holds only up to a half turn (``PoseSystem.flipped``)."""
    e_frame1, e_frame2, e_rot, e_axis, e_R12 = t.e_frame1, t.e_frame2, t.e_rot, t.e_axis, t.e_R12
    f_joint, f_R, f_p = t.f_joint, t.f_R, t.f_p
    R1, p1, R2, p2, A3, B3, b3 = w.R1, w.p1, w.R2, w.p2, w.A3, w.B3, w.b3
    for e in range(e_frame1.shape[0]):
        rot = e_rot[e]
        if rot != ROT_FULL and rot != ROT_AXIS:
            continue
        f1, f2 = e_frame1[e], e_frame2[e]
        frame_world(f_joint[f1], f_R[f1], f_p[f1], R, p, R_state, p_state, R1, p1)
        frame_world(f_joint[f2], f_R[f2], f_p[f2], R, p, R_state, p_state, R2, p2)
        relative_rotation(R1, R2, A3)
        reference_error(A3, e_R12[e], B3)
        if rot == ROT_FULL:
            if B3[0, 0] + B3[1, 1] + B3[2, 2] < 1.0:
                return True
        else:
            matvec3(B3, e_axis[e], b3)
            if b3[0] * e_axis[e, 0] + b3[1] * e_axis[e, 1] + b3[2] * e_axis[e, 2] < 0.0:
                return True
    return False


@njit(**INLINE)
def converged(e, e_prev, stepped, tol, stall_tol, refine, last) -> bool:
    """Whether one pose is solved, its largest residual ``e`` (``e_prev`` before the last step, where
    ``stepped``): ``pkm_dhj.solve.converged``, the rule of both paths."""
    if e < refine * tol:
        return True
    plateau = max(tol, stall_tol) if refine < 1.0 else stall_tol
    if plateau > 0.0 and stepped and e < plateau and e > 0.5 * e_prev:
        return True
    return last and e < tol


@njit(**INLINE)
def max_abs(r) -> tuple[float, int]:
    """Largest |r_k| and its first index, NaN (and its index) if any entry is NaN; (0, 0) when empty."""
    best, at = 0.0, 0
    for k in range(r.shape[0]):
        x = abs(r[k])
        if x != x:
            return x, k
        if x > best:
            best, at = x, k
    return best, at


Work = namedtuple(
    "Work",
    "R_ff p_ff A3 B3 C3 v3 d3 b3 bu bv dp wr R1 R2 p1 p2 waxes all_axes t1 t2 trig",
)


@njit(**ALLOC)
def make_work(n_unknowns, njoints) -> Work:
    """Scratch arrays of one pose, allocated once per batch (``trig``: see :func:`sin_cos`, none found yet)."""
    return Work(
        np.eye(3),
        np.zeros(3),
        np.zeros((3, 3)),
        np.zeros((3, 3)),
        np.zeros((3, 3)),
        np.zeros(3),
        np.zeros(3),
        np.zeros(3),
        np.zeros(3),
        np.zeros(3),
        np.zeros(3),
        np.zeros(3),
        np.zeros((3, 3)),
        np.zeros((3, 3)),
        np.zeros(3),
        np.zeros(3),
        np.zeros((3, 3)),
        np.zeros((3, 3)),
        np.zeros((6, n_unknowns)),
        np.zeros((6, n_unknowns)),
        np.full((3 + njoints, 4), np.nan),
    )


@njit(**ALLOC)
def make_newton_scratch(t, base) -> NewtonScratch:
    """The residuals, factors and steps of one pose's Newton iterations (:func:`first_steps`,
    :func:`further_steps`)."""
    m, nu = t.n_equations, t.n_unknowns
    size = max(m, nu)
    b_ptr = t.b_ptr
    b_size = 0
    for b in range(b_ptr.shape[0] - 1):
        b_size = max(b_size, b_ptr[b + 1] - b_ptr[b])
    return NewtonScratch(
        np.empty((1, m)),
        np.empty((1, m, nu)),
        np.empty((1, size, size)),
        np.zeros((1, size), np.int64),
        np.empty((1, max(t.n_blocks, 1), b_size, b_size)),
        np.zeros((1, max(t.n_blocks, 1), b_size), np.int64),
        np.empty(nu),
        np.empty(max(m, 1)),
    )


@njit(**JIT)
def base_kind(t) -> int:
    """The factor kind of a system's Newton steps: SQUARE (BLOCK where it splits into blocks), NORMAL or MINNORM."""
    m, nu = t.n_equations, t.n_unknowns
    base = SQUARE if t.square_step else (MINNORM if m <= nu else NORMAL)
    if base == SQUARE and t.n_blocks > 1:
        base = BLOCK
    return base


@njit(**KERNEL)
def newton(t, state, tol, stall_tol, refine, max_iter, out) -> int:
    """Damped Gauss-Newton on a batch of poses (``PoseSystem.solve``), in place; returns the iterations.

    ``state``: the poses (theta, R, p, angles), solved in place.  A pose leaves when its
    largest residual is below ``refine * tol``, or below ``tol`` (``stall_tol``, for
    models that close only to a CAD tolerance, where larger) once a step no longer
    halves it (:func:`converged`).  Pose by pose: the first two iterations
    (:func:`first_steps`), then those of a pose that goes on (:func:`further_steps`), which reuse its
    last Jacobian (chord steps) while its residual falls quadratically, as in the numpy
    solver.  ``out``: the placements at the solved poses (R, p, axes), the residual and the
    index of the worst equation, converged (``done``) and ``flipped`` flags.
    """
    none = np.zeros((0, 3, 4))
    return newton_batch(byref(t), state, np.zeros(0, np.int8), none, (tol, stall_tol, refine), max_iter, out)


@njit(**ALLOC)
def newton_batch(t, state, carry, angle_trig, tols, max_iter, out) -> int:
    """:func:`newton` with its scratch arrays (the kernels' shared body); ``tols``: tol, stall_tol and refine;
    ``carry``: see :func:`continuation` (empty: no pose moved); ``angle_trig`` (n, 3, 4) or empty: each pose's
    sines and cosines of its angles (:func:`start_trig`)."""
    tol, stall_tol, refine = tols
    n = state[0].shape[0]
    base = base_kind(t)
    work = make_work(t.n_unknowns, t.parent.shape[0])
    one = make_newton_scratch(t, base)
    shift = np.empty((6, t.n_unknowns))
    w, s1 = byref(work), byref(one)
    loop_state, loop_out = unowned(state), unowned(out)
    iterations = newton_loop(
        t, loop_state, loop_out, tol, stall_tol, refine, max_iter, base, w, s1, carry, angle_trig, shift
    )  # fmt: skip
    # the arrays behind the unowned aliases stay alive up to here
    return iterations + 0 * (work.t1.size + one.J.size + shift.size + n)


NewtonScratch = namedtuple("NewtonScratch", "r J A piv Ab pivb step y")


@njit(**JIT)
def newton_loop(t, state, out, tol, stall_tol, refine, max_iter, base, w, s1, carry, angle_trig, shift) -> int:
    """The iterations of :func:`newton` over the batch, pose by pose (no allocation, no reference counting);
    ``s1``: one pose's :data:`NewtonScratch`, ``base``: the factor kind of the system; ``carry`` (n,) or empty:
    see :func:`continuation`; ``shift`` (6, n_unknowns): work space (a pose's predicted unknowns, its
    prediction error, the errors of the two cells before it on its line and of the previous line's first cell,
    the move of its start).  Returns the most iterations a pose made.

    Every decision is the pose's own (its convergence, its chord steps), so that a pose's iterations do not
    depend on the others of its batch; a pose's residuals and factors stay in ``s1`` (in cache)."""
    theta, R_s, p_s, angles = state
    fkR, fkp, fkax, residual, worst, done, flipped = out
    n = theta.shape[0]
    if max_iter < 1:  # no iteration: nothing checked, nothing converged, no placements (as the numpy solver)
        for i in range(n):
            fkR[i, :, :, :] = 0.0
            fkp[i, :, :] = 0.0
            fkax[i, :, :] = 0.0
            residual[i] = np.inf
            worst[i] = 0
            done[i] = False
            flipped[i] = False
        return 0
    iterations = 1
    carrying = carry.shape[0] > 0
    predicted, error, before, before2, first, move = shift[0], shift[1], shift[2], shift[3], shift[4], shift[5]
    on_line = 0  # how many cells before this one on its grid line have their prediction errors in before, before2
    has_first = False  # whether ``first`` holds the prediction error of the previous line's first cell
    for i in range(n):
        start_trig(w.trig, angle_trig, i)
        code = carry[i] if carrying else NO_CARRY
        if carrying:
            read_unknowns(t, theta[i], p_s[i], angles[i], predicted)
            if code == CONTINUES and on_line == 2 and extrapolated_error(before, before2, t.clamp, move):
                update(t, theta[i], R_s[i], p_s[i], angles[i], move, w)
            elif code == CONTINUES and on_line > 0:
                update(t, theta[i], R_s[i], p_s[i], angles[i], before, w)
            elif code == STARTS and has_first:
                update(t, theta[i], R_s[i], p_s[i], angles[i], first, w)
        stop, ok, turned, e, at = newton_pose(
            t, theta[i], R_s[i], p_s[i], angles[i], fkR[i], fkp[i], fkax[i], s1, tol, stall_tol, refine, max_iter,
            base, w,
        )  # fmt: skip
        if carrying:  # (a pose turned half a turn, a spurious solution, or not solved, has no error to carry)
            measured = (
                code != NO_CARRY
                and code != NO_CARRY_START
                and ok
                and not turned
                and prediction_error(t, theta[i], p_s[i], angles[i], predicted, error)
            )
            starts = code != CONTINUES and code != NO_CARRY  # (a line's first cell: its chains start again)
            if starts:
                on_line = 0
                has_first = measured
            for k in range(error.shape[0] if measured else 0):  # (the errors moved along: no array copies)
                if starts:
                    first[k] = error[k]
                before2[k] = before[k]
                before[k] = error[k]
            if measured:
                on_line = min(on_line + 1, 2)
            else:
                on_line = 0
        residual[i] = e
        worst[i] = at
        done[i] = ok and not turned
        flipped[i] = turned
        if stop > iterations:
            iterations = stop
    return iterations


@njit(**JIT)
def newton_pose(
    t, theta, R_s, p_s, angles, fkR, fkp, fkax, s1, tol, stall_tol, refine, max_iter, base, w
) -> tuple[int, bool, bool, float, int]:  # fmt: skip
    """One pose's Newton iterations in ``s1`` (one pose's :data:`NewtonScratch`): :func:`first_steps`, then
    :func:`further_steps` where it goes on.  Returns the last iteration, whether it converged, whether it
    turned half a turn (:func:`is_flipped`: a spurious solution), its largest residual and the index of the
    worst equation."""
    r1, J1, A1, piv1, Ab1, pivb1, step, y = s1.r[0], s1.J[0], s1.A[0], s1.piv[0], s1.Ab[0], s1.pivb[0], s1.step, s1.y
    it, ok, e, at, e_prev, kind = first_steps(
        t, theta, R_s, p_s, angles, fkR, fkp, fkax, r1, J1, A1, piv1, Ab1, pivb1, tol, stall_tol, refine, max_iter,
        base, w, step, y,
    )  # fmt: skip
    if it == 0:
        it, ok, e, at = further_steps(
            t, theta, R_s, p_s, angles, fkR, fkp, fkax, r1, J1, A1, piv1, Ab1, pivb1, e, e_prev, kind, tol,
            stall_tol, refine, max_iter, base, w, step, y,
        )  # fmt: skip
    turned = ok and is_flipped(t, R_s, p_s, fkR, fkp, w)
    return it, ok, turned, e, at


@njit(**JIT)
def read_unknowns(t, theta, p_state, angles, x) -> None:
    """The unknowns of one pose in Newton's columns (x, n_unknowns): its free joints, positions and angles
    (0 for the columns of a local rotation, which has no coordinates: a prediction error of none is carried);
    the columns are those :func:`update` steps."""
    free_dofs = t.free_dofs
    for k in range(free_dofs.shape[0]):
        x[k] = theta[free_dofs[k]]
    pos_coord, pos_cols = t.pos_coord, t.pos_cols
    for k in range(pos_cols.shape[0]):
        x[pos_cols[k]] = p_state[pos_coord[k]]
    rot_cols, free_angles, local = t.rot_cols, t.free_angles, t.local_rotation
    for k in range(rot_cols.shape[0]):
        x[rot_cols[k]] = 0.0 if local else angles[free_angles[k]]


@njit(**JIT)
def prediction_error(t, theta, p_state, angles, predicted, error) -> bool:
    """A solved pose's unknowns less their ``predicted`` values, into ``error``; whether every entry is within
    :data:`CARRY_LIMIT` step limits (and finite)."""
    read_unknowns(t, theta, p_state, angles, error)
    clamp = t.clamp
    small = True
    for k in range(error.shape[0]):
        error[k] -= predicted[k]
        if not abs(error[k]) <= CARRY_LIMIT * clamp[k]:
            small = False
    return small


@njit(**JIT)
def extrapolated_error(before, before2, clamp, out) -> bool:
    """The prediction error of a grid line's next cell extrapolated from its two previous cells' (``before``, then
    ``before2`` further back), ``2 before - before2``, into ``out``; whether every entry is within
    :data:`CARRY_LIMIT` step limits (else the last error alone is carried)."""
    small = True
    for k in range(out.shape[0]):
        out[k] = 2.0 * before[k] - before2[k]
        if not abs(out[k]) <= CARRY_LIMIT * clamp[k]:
            small = False
    return small


@njit(**JIT)
def first_steps(
    t, theta, R_s, p_s, angles, fkR, fkp, fkax, r, J, A, piv, Ab, pivb, tol, stall_tol, refine, max_iter, base, w,
    step, y,
) -> tuple[int, bool, float, int, float, int]:  # fmt: skip
    """Newton's first two iterations of one pose (no chord step can come before the second): the residual at
    the start, a step with a new Jacobian, the residual after it.

    Returns where the pose stopped (1 or 2: that iteration's check; 0: it goes on, :func:`further_steps`),
    whether it converged, its largest residual and the index of the worst equation, the residual before the
    step and the factor kind of the step.  ``r``, ``J``, ``A``, ``piv``, ``Ab``, ``pivb``: its
    residuals and factors (those of the step, reused by a chord step).
    """
    residuals(t, theta, R_s, p_s, fkR, fkp, fkax, r, w)
    e, at = max_abs(r)
    ok = converged(e, 0.0, False, tol, stall_tol, refine, max_iter <= 1)
    if ok or max_iter <= 1:
        finish(t, R_s, p_s, angles, fkR, fkp, w)
        return 1, ok, e, at, 0.0, 0
    jacobian(t, R_s, p_s, angles, fkR, fkp, fkax, J, w)
    if base == BLOCK and block_factor(t.b_ptr, t.b_rows, t.b_cols, J, Ab, pivb):
        kind = BLOCK
    else:  # an exactly singular block: the whole system's step, as without blocks
        kind = factor(SQUARE if base == BLOCK else base, J, A, piv, t.p_ptr, t.p_cols, t.damping)
    if kind == BLOCK:
        block_step(t.b_ptr, t.b_rows, t.b_cols, Ab, pivb, r, t.clamp, step, y)
    else:
        newton_step(kind, J, A, piv, r, t.clamp, step, y)
    update(t, theta, R_s, p_s, angles, step, w)
    residuals(t, theta, R_s, p_s, fkR, fkp, fkax, r, w)
    e_prev = e
    e, at = max_abs(r)
    ok = converged(e, e_prev, True, tol, stall_tol, refine, max_iter <= 2)
    if ok or max_iter <= 2:
        finish(t, R_s, p_s, angles, fkR, fkp, w)
        return 2, ok, e, at, e_prev, kind
    return 0, False, e, at, e_prev, kind


@njit(**JIT)
def further_steps(
    t, theta, R_s, p_s, angles, fkR, fkp, fkax, r, J, A, piv, Ab, pivb, e, e_prev, kind, tol, stall_tol, refine,
    max_iter, base, w, step, y,
) -> tuple[int, bool, float, int]:  # fmt: skip
    """The iterations of one pose after its second (its residuals ``r``, largest ``e`` (``e_prev`` before), the
    factors and factor ``kind`` of its last step as :func:`first_steps` left them): a chord step (the last
    factors again) while its residual falls quadratically and is small, else a step with a new Jacobian, as in
    the numpy solver.  Returns the last iteration, whether the pose converged, its largest residual and the
    index of the worst equation."""
    quadratic_below = 1e-6 * max(1.0, t.length_scale)
    b_ptr, b_rows, b_cols, clamp = t.b_ptr, t.b_rows, t.b_cols, t.clamp
    it = 2
    while True:
        if not (e < 1e-3 * e_prev and e < quadratic_below):
            jacobian(t, R_s, p_s, angles, fkR, fkp, fkax, J, w)
            if base == BLOCK and block_factor(b_ptr, b_rows, b_cols, J, Ab, pivb):
                kind = BLOCK
            else:  # an exactly singular block: the whole system's step, as without blocks
                kind = factor(SQUARE if base == BLOCK else base, J, A, piv, t.p_ptr, t.p_cols, t.damping)
        if kind == BLOCK:
            block_step(b_ptr, b_rows, b_cols, Ab, pivb, r, clamp, step, y)
        else:
            newton_step(kind, J, A, piv, r, clamp, step, y)
        update(t, theta, R_s, p_s, angles, step, w)
        residuals(t, theta, R_s, p_s, fkR, fkp, fkax, r, w)
        it += 1
        e_prev = e
        e, at = max_abs(r)
        last = it >= max_iter
        ok = converged(e, e_prev, True, tol, stall_tol, refine, last)
        if ok or last:
            finish(t, R_s, p_s, angles, fkR, fkp, w)
            return it, ok, e, at


@njit(**JIT)
def set_targets(t, values, theta, R_s, angles_s, p_s, trig) -> None:
    """Task coordinates (inverse mode) or actuator values (forward mode) of one pose (``set_targets``);
    ``trig``: see :func:`rotation`."""
    targets = t.targets
    if t.forward_mode:
        for c in range(values.shape[0]):
            theta[targets[c]] = values[c]
        return
    for c in range(values.shape[0]):
        k = targets[c]
        if k < 3:
            p_s[k] = values[c]
        else:
            angles_s[k - 3] = values[c]
    if not t.local_rotation:
        rotation(t.convention, angles_s, R_s, trig)


@njit(**KERNEL)
def continuation(t, state, start, delta, steps, tol, step_tol, stall_tol, refine, carry, out) -> int:
    """Solve by continuation from solved poses at targets ``start`` to ``start + delta`` (``continue_from``).

    ``steps`` equal steps; the intermediate ones to ``step_tol`` in at most 12
    iterations, the last to ``tol`` (and ``refine``, see :func:`converged`) in at most 40.  ``state`` and ``out``
    as :func:`newton`'s.  Returns the last solve's iterations.

    ``carry`` (n,) int8 or empty: in the last solve, how each pose of a sweep's batch
    (``workspace._Sweeper._solve``, one step of length zero from its predictions) takes its neighbours' prediction
    errors (their solved unknowns less their predicted values), codes :data:`NO_CARRY`, :data:`CONTINUES`,
    :data:`STARTS`, :data:`FIRST_START` and :data:`NO_CARRY_START`: the next cell of a grid line starts from its
    prediction moved by the errors of the two cells before it extrapolated linearly (by the last one's alone after
    one cell, or where the extrapolation would move an unknown by more than :data:`CARRY_LIMIT` step limits), a
    line's first cell by the error of the previous line's first cell where that line is its neighbour; an error that
    exceeds :data:`CARRY_LIMIT` step limits, or of a pose not solved or turned half a turn, is not carried.  A
    prediction extrapolated along the sweep misses by nearly the same amount at neighbouring cells, and by amounts
    that change smoothly along a line: on the first slices after a sweep's start (constant and linear predictions),
    and on coarse grids, a Newton step or two fewer.
    """
    start, delta = unowned(start), unowned(delta)
    theta, R_s, p_s, angles = unowned(state)
    tr = byref(t)
    n, f = start.shape
    values = np.empty(f)
    trig = np.full((n, 3, 4), np.nan)  # (set_targets' sines and cosines of each pose's angles)
    none = carry[:0]
    iterations = 0
    for k in range(1, steps + 1):
        fraction = k / steps
        for i in range(n):
            for c in range(f):
                values[c] = start[i, c] + delta[i, c] * fraction
            set_targets(tr, values, theta[i], R_s[i], angles[i], p_s[i], trig[i])
        final = k == steps
        tols = (tol, stall_tol, refine) if final else (step_tol, stall_tol, 1.0)
        iterations = newton_batch(tr, state, carry if final else none, trig, tols, 40 if final else 12, out)
    return iterations


@njit(**KERNEL)
def walk(t, state, values, first, tols, jump_limit, bounds, out) -> int:
    """Solve poses ``first``.. of a grid line, each from the pose before it on the line (solved), where a
    sweep's line has no earlier slice to be predicted from (its first line).

    A pose starts from the one before it, moved by that pose's own move from the one before it where both
    converged (a linear prediction, within :data:`CARRY_LIMIT` step limits per unknown), and goes to ``tols``
    (tol, stall_tol, refine) in at most 40 iterations, as :func:`newton`'s poses.  The walk stops at the first
    pose that did not converge, turned half a turn, moved a free joint by more than ``jump_limit`` times its
    Newton step limit from its start (it may have left the working mode), or put a joint outside ``bounds``
    (low, high: ``PoseSystem.limit_bounds``; such a pose has no mode code, so a branch walked past the limits
    would go unchecked): returns its index (the caller solves it from q = 0 and walks on after it, from a
    pose within the limits only), or n where every pose is walked.  ``state``, ``values`` (n, f) and ``out``
    as :func:`continuation`'s; rows before ``first`` are read, not written.
    """
    theta, R_s, p_s, angles = unowned(state)
    values = unowned(values)
    fkR, fkp, fkax, residual, worst, done, flipped = unowned(out)
    tr = byref(t)
    tol, stall_tol, refine = tols
    n = theta.shape[0]
    base = base_kind(tr)
    work = make_work(tr.n_unknowns, tr.parent.shape[0])
    one = make_newton_scratch(tr, base)
    shift = np.empty((3, tr.n_unknowns))  # the pose two before, the start and the move carried
    trig = np.full((1, 3, 4), np.nan)
    w, s1 = byref(work), byref(one)
    older, start, move = shift[0], shift[1], shift[2]
    free, clamp = tr.free_dofs, tr.clamp
    low, high = bounds
    stop = n
    for i in range(max(first, 1), n):
        for d in range(theta.shape[1]):
            theta[i, d] = theta[i - 1, d]
        for a in range(3):
            p_s[i, a] = p_s[i - 1, a]
            angles[i, a] = angles[i - 1, a]
            for b in range(3):
                R_s[i, a, b] = R_s[i - 1, a, b]
        set_targets(tr, values[i], theta[i], R_s[i], angles[i], p_s[i], trig[0])
        start_trig(w.trig, trig, 0)
        if i >= 2 and done[i - 1] and done[i - 2]:
            read_unknowns(tr, theta[i - 2], p_s[i - 2], angles[i - 2], older)
            # (the move of the pose before, as a prediction error from the one before it)
            if prediction_error(tr, theta[i - 1], p_s[i - 1], angles[i - 1], older, move):
                update(tr, theta[i], R_s[i], p_s[i], angles[i], move, w)
        read_unknowns(tr, theta[i], p_s[i], angles[i], start)
        it, ok, turned, e, at = newton_pose(
            tr, theta[i], R_s[i], p_s[i], angles[i], fkR[i], fkp[i], fkax[i], s1, tol, stall_tol, refine, 40, base, w
        )  # fmt: skip
        jumped = False
        for k in range(free.shape[0]):
            if not abs(theta[i, free[k]] - start[k]) <= jump_limit * clamp[k]:
                jumped = True
        for d in range(theta.shape[1]):
            if theta[i, d] < low[d] or theta[i, d] > high[d]:
                jumped = True
        residual[i] = e
        worst[i] = at
        done[i] = ok and not turned
        flipped[i] = turned
        if not done[i] or jumped:
            done[i] = False
            stop = i
            break
    # the arrays behind the unowned aliases stay alive up to here
    return stop + 0 * (work.t1.size + one.J.size + shift.size + trig.size)
