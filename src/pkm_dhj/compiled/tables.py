"""Flat tables of a mechanism for the compiled kernels, built once per pose system and per J_pa spec.

Everything the kernels need is read here from the numpy-path objects (the
:class:`~pkm_dhj.kinematics.TreeKinematics`, the
:class:`~pkm_dhj.solve.PoseSystem`'s unknowns and equations, the limbs, the
:class:`~pkm_dhj.analysis.DhjSpec`), so the two paths cannot describe a
mechanism differently.  Nothing depends on a particular model.
"""

from __future__ import annotations

from collections import namedtuple
from typing import TYPE_CHECKING

import numpy as np

from ..closure import CLOSURE_WRENCHES, Closure, FrameRef
from ..kinematics import FREEFLYER, PRISMATIC, REVOLUTE

if TYPE_CHECKING:
    from ..analysis import DhjSpec
    from ..mechanism import Mechanism
    from ..solve import PoseSystem

JOINT_KINDS = {REVOLUTE: 0, PRISMATIC: 1, FREEFLYER: 2}
POSITION_KINDS = {"point": 0, "line": 1, "plane": 2}
ROTATION_KINDS = {None: 0, "full": 1, "axis": 2, "normal": 3}
DIRECTIONS = {"ex": 0, "ey": 1, "ez": 2, "axis": 3, "u": 4, "v": 5, "axis2": 6, "normal12": 7}

SolverTables = namedtuple(
    "SolverTables",
    [
        # tree (TreeKinematics)
        "parent",
        "kind",
        "dof",
        "R_place",
        "p_place",
        # R_place [u]x and R_place [u]x^2 of a joint's unit axis u, and R_place u: a revolute joint's rotation
        # R_place exp([u]x theta) = R_place + sin(theta) R_place [u]x + (1 - cos(theta)) R_place [u]x^2 (a
        # prismatic joint's: R_place; its axis R_place u either way)
        "R_cross",
        "R_cross2",
        "place_axis",
        # the platform frame O' on its joint
        "plat_joint",
        "plat_R",
        "plat_p",
        "floating",
        "tree_pose",
        # frames of the equations and the joints that move them (support columns)
        "f_joint",
        "f_R",
        "f_p",
        "f_with_platform",
        "s_ptr",
        "s_joint",
        "s_col",
        "s_kind",
        # equations (closures, then the pose equation of the tree layout)
        "e_frame1",
        "e_frame2",
        "e_pos",
        "e_rot",
        "e_row",
        "e_axis",
        "e_axis2",
        "e_u",
        "e_v",
        "e_R12",
        "e_b0",
        "e_ref",
        # the unknowns each equation depends on (CSR), those two residual rows i <= j both depend on (p_, CSR
        # over the pairs, row-major; built for minimum-norm systems only, the others never form J J^T), and the
        # blocks of a block-diagonal square system
        "e_ptr",
        "e_cols",
        "p_ptr",
        "p_cols",
        "n_blocks",
        "b_ptr",
        "b_rows",
        "b_cols",
        # unknowns
        "n_unknowns",
        "n_equations",
        "square_step",
        "damping",
        "free_dofs",
        "pos_coord",
        "pos_cols",
        "rot_cols",
        "free_angles",
        "local_rotation",
        "convention",
        "clamp",
        "length_scale",
        # targets: pose coordinate indices (inverse) or actuated dofs (forward)
        "forward_mode",
        "targets",
    ],
)

LimbTables = namedtuple(
    "LimbTables",
    [
        "f",
        "n_constraint_rows",
        "length_scale",
        "method",
        "independent",
        "J_pa0",
        # f = 6 without constraint rows: J_pa0^-1 and the sign of det J_pa0 (0: eq. 12 through M, J_pa0 singular
        # or f < 6; dexterity.eq12_square)
        "J_pa0_inverse",
        "J_pa0_sign",
        "plat_joint",
        "plat_R",
        "plat_p",
        # limbs: tree joints (CSR), closure, actuation, working-mode basis
        "l_ptr",
        "l_joint",
        "l_sign",
        "l_kind",
        "l_closure",
        "l_actuated",
        "l_act_row",
        "l_has_mode",
        "l_mode_basis",
        "l_mode_rows",
        # closures: frames, axes and the wrench table (CSR)
        "c_joint1",
        "c_R1",
        "c_p1",
        "c_joint2",
        "c_R2",
        "c_p2",
        "c_axis",
        "c_axis2",
        "c_u",
        "c_v",
        "w_ptr",
        "w_dir",
        "w_couple",
    ],
)


def _f(a) -> np.ndarray:
    """``a`` as a table: C-contiguous, writeable float64 (a read-only array would be another type to numba)."""
    a = np.ascontiguousarray(np.asarray(a, dtype=np.float64))
    return a if a.flags.writeable else a.copy()


def _i(a) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(a, dtype=np.int64).reshape(-1))


def solver_tables(sys: PoseSystem) -> SolverTables:
    """The tables of a pose system (inverse or forward mode)."""
    mech = sys.mech
    kin = sys.kin
    J = kin.njoints
    kind = [-1] + [JOINT_KINDS[str(k)] for k in kin.kind[1:]]
    axes = np.array([np.zeros(3) if a is None else a for a in kin.local_axis], dtype=float).reshape(J, 3)
    R_place = np.asarray(kin.R_place, dtype=float).reshape(J, 3, 3)
    cross = np.array([_cross_matrix(u) for u in axes]).reshape(J, 3, 3)
    dof = [max(d, 0) for d in kin.dof_of_joint]
    equations = sys._equations()
    frames: list[FrameRef] = []
    frame_index: dict[int, int] = {}

    def frame_id(frame: FrameRef) -> int:
        if id(frame) not in frame_index:
            frame_index[id(frame)] = len(frames)
            frames.append(frame)
        return frame_index[id(frame)]

    e1, e2 = [], []
    for closure, _virtual in equations:
        e1.append(frame_id(closure.frame1))
        e2.append(frame_id(closure.frame2))
    s_ptr, s_joint, s_col, s_kind, with_platform = [0], [], [], [], []
    for frame in frames:
        if frame.joint >= 0:
            rev, rev_cols, pri, pri_cols, moves = sys._support_columns(frame.joint)
            for j, col in zip(rev, rev_cols):
                s_joint.append(j)
                s_col.append(col)
                s_kind.append(0)
            for j, col in zip(pri, pri_cols):
                s_joint.append(j)
                s_col.append(col)
                s_kind.append(1)
        else:
            moves = True
        with_platform.append(bool(moves))
        s_ptr.append(len(s_joint))
    rows, row = [], 0
    for closure, _virtual in equations:
        rows.append(row)
        row += closure.n_constraints
    e_cols = [_equation_columns(sys, e, s_ptr, s_col, with_platform) for e in zip(e1, e2)]
    counts = [closure.n_constraints for closure, _ in equations]
    blocks = _blocks(e_cols, rows, counts, sys.n_unknowns)
    square_step = bool(sys.n_equations == sys.n_unknowns and sys.full_rank and sys.stall_tol == 0)
    pairs: list[list[int]] = []
    if not square_step and sys.n_equations <= sys.n_unknowns:  # minimum-norm steps (pose.base_kind): J J^T
        row_cols = [set(c) for c, n in zip(e_cols, counts) for _ in range(n)]
        pairs = [sorted(row_cols[i] & row_cols[j]) for i in range(len(row_cols)) for j in range(i, len(row_cols))]
    names = mech.pose_coordinates
    if sys.mode == "forward":
        targets = list(mech.actuators)
    else:
        targets = [names.index(c) for c in mech.task]
    plat = mech.platform
    return SolverTables(
        parent=_i(kin.parent),
        kind=_i(kind),
        dof=_i(dof),
        R_place=_f(R_place),
        p_place=_f(kin.p_place).reshape(J, 3),
        R_cross=_f(R_place @ cross),
        R_cross2=_f(R_place @ cross @ cross),
        place_axis=_f(np.einsum("jab,jb->ja", R_place, axes)),
        plat_joint=int(plat.joint),
        plat_R=_f(plat.R),
        plat_p=_f(plat.p),
        floating=bool(mech.floating),
        tree_pose=bool(not mech.floating and sys.mode in ("forward", "velocity")),
        f_joint=_i([fr.joint for fr in frames]),
        f_R=_f([fr.R for fr in frames]).reshape(-1, 3, 3),
        f_p=_f([fr.p for fr in frames]).reshape(-1, 3),
        f_with_platform=np.array(with_platform, dtype=np.bool_),
        s_ptr=_i(s_ptr),
        s_joint=_i(s_joint),
        s_col=_i(s_col),
        s_kind=_i(s_kind),
        e_frame1=_i(e1),
        e_frame2=_i(e2),
        e_pos=_i([POSITION_KINDS[c.position_kind] for c, _ in equations]),
        e_rot=_i([ROTATION_KINDS[c.rotation_kind] for c, _ in equations]),
        e_row=_i(rows),
        e_axis=_f([c.axis for c, _ in equations]).reshape(-1, 3),
        e_axis2=_f([c.axis2 for c, _ in equations]).reshape(-1, 3),
        e_u=_f([c._u_v()[0] for c, _ in equations]).reshape(-1, 3),
        e_v=_f([c._u_v()[1] for c, _ in equations]).reshape(-1, 3),
        e_R12=_f([c.R12_ref for c, _ in equations]).reshape(-1, 3, 3),
        e_b0=_f([c.R12_ref.T @ c.axis for c, _ in equations]).reshape(-1, 3),
        e_ref=_f([_normal_reference(c) for c, _ in equations]),
        e_ptr=_i(np.cumsum([0] + [len(c) for c in e_cols])),
        e_cols=_i([k for c in e_cols for k in c]),
        p_ptr=_i(np.cumsum([0] + [len(c) for c in pairs])),
        p_cols=_i([k for c in pairs for k in c]),
        n_blocks=len(blocks),
        b_ptr=_i(np.cumsum([0] + [len(cols) for _, cols in blocks])),
        b_rows=_i([k for block_rows, _ in blocks for k in block_rows]),
        b_cols=_i([k for _, cols in blocks for k in cols]),
        n_unknowns=int(sys.n_unknowns),
        n_equations=int(sys.n_equations),
        square_step=square_step,
        damping=float(sys.damping),
        free_dofs=_i(sys.free_dofs),
        pos_coord=_i(sys.free_positions),
        pos_cols=_i(sys.pos_cols),
        rot_cols=_i(sys.rot_cols),
        free_angles=_i(sys.free_angles),
        local_rotation=bool(sys.local_rotation),
        convention=0 if mech.orientation == "zxz" else 1,
        clamp=_f(sys.clamp),
        length_scale=float(mech.length_scale),
        forward_mode=sys.mode == "forward",
        targets=_i(targets),
    )


def _cross_matrix(u: np.ndarray) -> np.ndarray:
    """``[u]x``: the matrix of ``v -> u x v``."""
    return np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])


def _equation_columns(sys: PoseSystem, frames: tuple[int, int], s_ptr, s_col, with_platform) -> list[int]:
    """The unknowns (columns, ascending) that move either frame of an equation: its Jacobian row's support."""
    cols: set[int] = set()
    for f in frames:
        cols.update(s_col[s_ptr[f] : s_ptr[f + 1]])
        if with_platform[f]:
            cols.update(int(c) for c in sys.pos_cols)
            cols.update(int(c) for c in sys.rot_cols)
    return sorted(cols)


def column_components(column_lists: list[list[int]], n: int) -> list[int]:
    """The connected component (a representative column) of each of n columns, where the columns of one list
    are connected (union-find)."""
    owner = list(range(n))

    def root(k: int) -> int:
        while owner[k] != k:
            owner[k] = owner[owner[k]]
            k = owner[k]
        return k

    for cols in column_lists:
        for k in cols[1:]:
            owner[root(k)] = root(cols[0])
    return [root(k) for k in range(n)]


def _blocks(e_cols: list[list[int]], rows: list[int], counts: list[int], n_unknowns: int) -> list:
    """The diagonal blocks ``(rows, columns)`` of a square system that decouples, or [] when it does not.

    Equations sharing an unknown belong to one block (connected components of
    the equation-unknown graph).  A pose of a 6-UPS in the inverse mode splits
    into one small block per limb, solved as six small LU factorisations
    instead of one of the whole system.  [] where there is one block, or a
    block is not square (the system is then solved whole).
    """
    if not all(e_cols):
        return []
    root = column_components(e_cols, n_unknowns)
    groups: dict[int, tuple[list[int], set[int]]] = {}
    for cols, row, count in zip(e_cols, rows, counts):
        block_rows, block_cols = groups.setdefault(root[cols[0]], ([], set()))
        block_rows.extend(range(row, row + count))
        block_cols.update(cols)
    blocks = [(sorted(r), sorted(c)) for r, c in groups.values()]
    covered = sum(len(c) for _, c in blocks)
    if len(blocks) < 2 or covered != n_unknowns or any(len(r) != len(c) for r, c in blocks):
        return []
    return blocks


SQUARE_ROWS_COND = 1e8  # J_pa0's condition number up to which eq12_square inverts it once


def _square_rows(spec: DhjSpec, f: int, n_constraint_rows: int) -> tuple[np.ndarray, int]:
    """J_pa0^-1 and the sign of det J_pa0 for ``dexterity.eq12_square`` (a 6-DOF mechanism, eq. 12, J_pa0 well
    conditioned), else zeros and 0."""
    if spec.method != "eq12" or f != 6 or n_constraint_rows:
        return np.zeros((6, 6)), 0
    J_pa0 = np.asarray(spec.J_pa0, float)
    if not np.linalg.cond(J_pa0) < SQUARE_ROWS_COND:
        return np.zeros((6, 6)), 0
    return np.linalg.inv(J_pa0), int(np.sign(np.linalg.det(J_pa0)))


def _normal_reference(c: Closure) -> float:
    """The reference angle cosine held by a universal closure (``Closure.residual_and_jacobian``)."""
    return float(c.axis @ (c.R12_ref @ c.axis2)) if c.rotation_kind == "normal" else 0.0


def limb_tables(mech: Mechanism, spec: DhjSpec) -> LimbTables:
    """The tables of a mechanism of serial limbs for one J_pa spec."""
    kin = mech.kinematics
    l_ptr, l_joint, l_sign, l_kind = [0], [], [], []
    l_closure, l_actuated, l_act_row, l_has_mode = [], [], [], []
    bases = np.zeros((max(len(mech.limbs), 1), 6, 6))
    mode_rows = np.full((max(len(mech.limbs), 1), 6), -1)  # (Limb.mode_rows; -1: none)
    closures: list[Closure] = []
    n_rows = 0
    for k, limb in enumerate(mech.limbs):
        for d, sign in zip(limb.dofs, limb.signs):
            l_joint.append(kin.joint_of_dof[d])
            l_sign.append(float(sign))
            l_kind.append(1 if kin.dof_kind[d] == PRISMATIC else 0)
        l_ptr.append(len(l_joint))
        nt = len(limb.dofs)
        if limb.closure is not None:
            l_closure.append(len(closures))
            closures.append(limb.closure)
            m = len(CLOSURE_WRENCHES[limb.closure.type])
        else:
            l_closure.append(-1)
            m = 6
        if nt > m:
            raise ValueError(f"limb '{limb.name}' has more tree joints than its closure's wrenches")
        n_rows += m - nt
        l_actuated.append(-1 if limb.actuated is None else int(limb.actuated))
        l_act_row.append(-1 if limb.actuated is None else mech.actuators.index(limb.dofs[limb.actuated]))
        has_mode = limb.mode_basis is not None and nt > 0
        l_has_mode.append(has_mode)
        if has_mode:
            assert limb.mode_basis is not None
            bases[k, : limb.mode_basis.shape[0], : limb.mode_basis.shape[1]] = limb.mode_basis
            if limb.mode_rows is not None:
                mode_rows[k, : len(limb.mode_rows)] = limb.mode_rows
    w_ptr, w_dir, w_couple = [0], [], []
    for c in closures:
        for kind, name, _ in CLOSURE_WRENCHES[c.type]:
            w_dir.append(DIRECTIONS[name])
            w_couple.append(kind == "couple")
        w_ptr.append(len(w_dir))
    plat = mech.platform
    inverse, sign = _square_rows(spec, int(mech.f), n_rows)
    return LimbTables(
        f=int(mech.f),
        n_constraint_rows=int(n_rows),
        length_scale=float(mech.length_scale),
        method=0 if spec.method == "eq12" else 1,
        independent=0 if spec.independent == "translation" else 1,
        J_pa0=_f(spec.J_pa0) if spec.method == "eq12" else np.zeros((mech.f, 6)),
        J_pa0_inverse=_f(inverse),
        J_pa0_sign=sign,
        plat_joint=int(plat.joint),
        plat_R=_f(plat.R),
        plat_p=_f(plat.p),
        l_ptr=_i(l_ptr),
        l_joint=_i(l_joint),
        l_sign=_f(l_sign),
        l_kind=_i(l_kind),
        l_closure=_i(l_closure),
        l_actuated=_i(l_actuated),
        l_act_row=_i(l_act_row),
        l_has_mode=np.array(l_has_mode, dtype=np.bool_),
        l_mode_basis=_f(bases),
        l_mode_rows=np.ascontiguousarray(mode_rows, dtype=np.int64),
        c_joint1=_i([c.frame1.joint for c in closures]),
        c_R1=_f([c.frame1.R for c in closures]).reshape(-1, 3, 3),
        c_p1=_f([c.frame1.p for c in closures]).reshape(-1, 3),
        c_joint2=_i([c.frame2.joint for c in closures]),
        c_R2=_f([c.frame2.R for c in closures]).reshape(-1, 3, 3),
        c_p2=_f([c.frame2.p for c in closures]).reshape(-1, 3),
        c_axis=_f([c.axis for c in closures]).reshape(-1, 3),
        c_axis2=_f([c.axis2 for c in closures]).reshape(-1, 3),
        c_u=_f([c._u_v()[0] for c in closures]).reshape(-1, 3),
        c_v=_f([c._u_v()[1] for c in closures]).reshape(-1, 3),
        w_ptr=_i(w_ptr),
        w_dir=_i(w_dir),
        w_couple=np.array(w_couple, dtype=np.bool_),
    )
