"""Independent closed-form oracles for the Delta, Stewart, 3-PRS and spherical 3-RRR models.

Pure numpy: this module imports neither ``pkm_dhj`` nor pinocchio, nor anything
from ``scripts/``.  Each oracle restates the classical kinematics of its
mechanism from scratch and forms the dimensionally homogeneous Jacobian J_pa of
Liu, Huang and Chetwynd (IEEE T-RO 2011) with eq. 12 as restated in
``/work/shared/METHOD.md`` sec. 3.

Conventions (METHOD.md sec. 1):

* twist ``$t = [v; w]``: velocity of the platform point at O' and angular
  velocity, world (base) axes; wrench ``[f; tau]`` with the moment about O';
  pairing = plain dot product of the two 6-vectors;
* R is the platform frame R0 in the base frame; ``"rpy"``:
  ``R = Rz(yaw) Ry(pitch) Rx(roll)``; ``"zxz"``: ``R = Rz(psi) Rx(theta) Rz(phi)``;
* joint values are URDF displacements from the assembled configuration q = 0
  of the generated models (``models/delta.urdf``, ``stewart.urdf``,
  ``3prs.urdf``, ``spm.urdf``); units m and rad.

The dimensions are duplicated here, in the dicts :data:`DELTA`,
:data:`STEWART`, :data:`PRS` and :data:`SPM` (collected in
:data:`DIMENSIONS`).  They MUST match the numbers in
``scripts/make_models.py``; ``tests/test_oracles_selfcheck.py`` checks that
the URDF files close their loops at the poses these oracles compute.

Eq. 12, restated.  Candidate row ``"$i,j0"`` is the unit force along the
platform-fixed axis e through the platform point P (both in R0), ``[e; P x e]``:
P_0 = O' with e = x0, y0, z0 (j = 1, 2, 3); P_i = p [cos b_i, sin b_i, 0]
(i = 1..3) with e_{i,1} = [-sin b_i, cos b_i, 0], e_{i,2} = z0; P_4 = [0, 0, p]
with e = x0, y0.  With ``J = [J_a; J_c]`` (rows: wrenches at O', world axes)::

    J_pa = [ J_pa0 Ad^T (J^T J)^-1 J_a^T ]^-1,   Ad^T [v; w] = [R^T v; R^T w]

Entry points (each returns an :class:`OracleResult`):

* :func:`delta` ``(x, y, z, rows=ROWS_3T, p=None, beta=None)``
* :func:`stewart` ``(x, y, z, roll, pitch, yaw, rows=ROWS_3T3R, p=None, beta=None)``
* :func:`prs` ``(z, theta, psi, rows=ROWS_1T2R, p=None, beta=None)``
* :func:`spm` ``(roll, pitch, yaw, rows=ROWS_3R, p=None, beta=None)``

and the workspace samplers :func:`sample_delta`, :func:`sample_stewart`,
:func:`sample_prs`, :func:`sample_spm` ``(rng, n)`` -> (n, f) task coordinates
in the order of the model's ``<pkm:task coordinates>``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

# =============================================================================================
# Dimensions: MUST match scripts/make_models.py (units m, rad)
# =============================================================================================

TWO_PI_3 = 2.0 * math.pi / 3.0

DELTA = {
    "base_radius": 0.200,  # R_b: shoulder axes' distance from the base centre [m]
    "platform_radius": 0.050,  # R_p: distance of each limb's rod-pair midpoint from O' [m]
    "arm": 0.250,  # L_a: upper arm, shoulder axis to elbow centre [m]
    "rod": 0.550,  # L_b: parallelogram rods, centre to centre [m]
    "width": 0.080,  # w: parallelogram width (distance between the two rods of a limb) [m]
    "z0": -0.450,  # reference O' = (0, 0, z0) [m]; the base plane is z = 0
    "limb_angles": (0.0, TWO_PI_3, 2.0 * TWO_PI_3),  # position angle of limb i [rad]
}

STEWART = {
    "base_radius": 0.500,  # joint circle of the base U joints [m]
    "platform_radius": 0.300,  # joint circle of the platform S joints [m]
    "base_half_angle": math.radians(15.0),  # half the angle between the two joints of a base pair [rad]
    "platform_half_angle": math.radians(15.0),  # same on the platform [rad]
    "z0": 0.600,  # reference O' = (0, 0, z0), platform parallel to the base [m]
    "rows_radius": 0.300,  # p of <pkm:jacobian radius=..> (the platform joint radius) [m]
    "rows_angles": (math.pi / 3.0, math.pi, 5.0 * math.pi / 3.0),  # beta of <pkm:jacobian angles=..> [rad]
}

PRS = {
    "a": 0.150,  # platform joint circle [m]
    "b": 0.300,  # rail circle [m]
    "link": 0.300,  # L: R centre to S centre [m]
    "z0": 0.500,  # reference O' = (0, 0, z0), theta = psi = 0 [m]
    "limb_angles": tuple(11.0 * math.pi / 6.0 - k * TWO_PI_3 for k in range(3)),  # beta_i [rad]
}

SPM = {
    "r": 0.100,  # every joint origin on the sphere of radius r about O' [m]
    "centre_z": 0.300,  # O' = (0, 0, centre_z), the fixed rotation centre [m]
    "tilt": math.radians(60.0),  # angle of the base axes from -z and of the platform axes from +z [rad]
    "base_azimuth": math.radians(-90.0),  # azimuth of base axis u_1; u_i at +120 deg steps [rad]
    # azimuth offset of the platform axis v_i from u_i: cos(offset) = cot(tilt)^2 makes u_i . v_i = 0
    "platform_offset": math.acos(1.0 / math.tan(math.radians(60.0)) ** 2),
    "alpha1": math.pi / 2,  # angle between u_i and w_i (proximal link) [rad]
    "alpha2": math.pi / 2,  # angle between w_i and v_i (distal link) [rad]
}

DIMENSIONS = {"delta": DELTA, "stewart": STEWART, "3prs": PRS, "spm": SPM}

# Documented task workspaces (units m, rad); samplers draw uniformly inside them.
WORKSPACES = {
    "delta": {"radius": 0.150, "z": (-0.550, -0.350)},  # cylinder about the z axis
    "stewart": {"radius": 0.100, "z": (0.500, 0.700), "roll": (-0.2, 0.2), "pitch": (-0.2, 0.2), "yaw": (-0.3, 0.3)},
    "3prs": {"z": (0.450, 0.550), "theta": (0.0, math.radians(25.0)), "psi": (0.0, 2.0 * math.pi)},
    "spm": {"roll": (-0.4, 0.4), "pitch": (-0.4, 0.4), "yaw": (-0.6, 0.6)},
}

TASKS = {
    "delta": ("x", "y", "z"),
    "stewart": ("x", "y", "z", "roll", "pitch", "yaw"),
    "3prs": ("z", "theta", "psi"),
    "spm": ("roll", "pitch", "yaw"),
}

REFERENCE_TASKS = {
    "delta": (0.0, 0.0, DELTA["z0"]),
    "stewart": (0.0, 0.0, STEWART["z0"], 0.0, 0.0, 0.0),
    "3prs": (PRS["z0"], 0.0, 0.0),
    "spm": (0.0, 0.0, 0.0),
}

ACTUATORS = {
    "delta": ("arm1_R", "arm2_R", "arm3_R"),
    "stewart": tuple(f"leg{i}_P" for i in range(1, 7)),
    "3prs": ("leg1_P", "leg2_P", "leg3_P"),
    "spm": ("leg1_R1", "leg2_R1", "leg3_R1"),
}

ROWS_3T = ("$0,10", "$0,20", "$0,30")
ROWS_1T2R = ("$1,20", "$2,20", "$3,20")
ROWS_3T3R = ("$1,10", "$1,20", "$2,10", "$2,20", "$3,10", "$3,20")
# 3R is not in the paper's surviving text: the systematic rule of METHOD.md sec. 3 (p = 1, pure
# rotations) is maximised (smallest singular value 1) by $1,10 $4,10 $4,20, first in candidate order.
ROWS_3R = ("$1,10", "$4,10", "$4,20")
PAPER_BETA = tuple(11.0 * math.pi / 6.0 - k * TWO_PI_3 for k in range(3))

EZ = np.array([0.0, 0.0, 1.0])


# =============================================================================================
# small helpers
# =============================================================================================


def unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def rot_x(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def rotation_zxz(psi: float, theta: float, phi: float) -> np.ndarray:
    """R = Rz(psi) Rx(theta) Rz(phi) (paper eq. 19)."""
    return rot_z(psi) @ rot_x(theta) @ rot_z(phi)


def axis_angle(axis, angle: float) -> np.ndarray:
    """Rotation by ``angle`` about the unit vector ``axis`` (Rodrigues)."""
    k = unit(axis)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * K @ K


def signed_angle(a, b, axis) -> float:
    """Angle about ``axis`` turning ``a`` onto ``b`` (both perpendicular to ``axis``)."""
    return math.atan2(float(np.cross(a, b) @ axis), float(a @ b))


def wrap(angle: float) -> float:
    """Angle in (-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))


def two_axis_angles(u1, s0, s_new) -> tuple[float, float]:
    """Angles (t1, t2) with Rot(u1, t1) Rot(u2, t2) s0 = s_new, u2 = s0 x u1 (u1 perpendicular to s0).

    The decomposition of a universal joint (or of the first two axes of a spherical joint) whose
    first axis u1 and second axis u2 are both perpendicular to the link direction s0 at q = 0.
    """
    u2 = np.cross(s0, u1)
    t2 = math.asin(max(-1.0, min(1.0, float(u1 @ s_new))))
    t1 = math.atan2(-float(s_new @ u2), float(s_new @ s0))
    return t1, t2


# =============================================================================================
# eq. 12
# =============================================================================================

CANDIDATE_ROWS = ("$0,10", "$0,20", "$0,30", "$1,10", "$1,20", "$2,10", "$2,20", "$3,10", "$3,20", "$4,10", "$4,20")


def point_and_axis(row: str, p: float, beta) -> tuple[np.ndarray, np.ndarray]:
    """(P_i0, e_{i,j0}) in R0 of candidate row ``"$i,j0"``."""
    if row not in CANDIDATE_ROWS:
        raise ValueError(f"unknown candidate row {row!r}")
    i, j = int(row[1]), int(row[3])
    if i == 0:
        return np.zeros(3), np.eye(3)[j - 1]
    if i == 4:
        return np.array([0.0, 0.0, p]), np.eye(3)[j - 1]
    b = beta[i - 1]
    point = p * np.array([math.cos(b), math.sin(b), 0.0])
    axis = np.array([-math.sin(b), math.cos(b), 0.0]) if j == 1 else EZ.copy()
    return point, axis


def point_rows(rows, p: float, beta) -> np.ndarray:
    """J_pa0 (f, 6): the chosen rows [e; P x e] in R0."""
    out = []
    for row in rows:
        point, axis = point_and_axis(row, p, beta)
        out.append(np.concatenate([axis, np.cross(point, axis)]))
    return np.array(out)


def adjoint_transpose(R: np.ndarray) -> np.ndarray:
    """Ad^T: world-axes twist [v; w] at O' -> platform axes [R^T v; R^T w]."""
    out = np.zeros((6, 6))
    out[:3, :3] = R.T
    out[3:, 3:] = R.T
    return out


def twist_per_rate(J: np.ndarray, J_a: np.ndarray) -> np.ndarray:
    """(J^T J)^-1 J_a^T (6, f): platform twist per unit actuator rate."""
    return np.linalg.solve(J.T @ J, J_a.T)


def eq12(J: np.ndarray, J_a: np.ndarray, R: np.ndarray, rows, p: float, beta) -> np.ndarray:
    """J_pa = [J_pa0 Ad^T (J^T J)^-1 J_a^T]^-1 (f, f)."""
    M = point_rows(rows, p, beta) @ adjoint_transpose(R) @ twist_per_rate(J, J_a)
    return np.linalg.inv(M)


def unit_force(direction, point, origin) -> np.ndarray:
    """Wrench [f; (point - O') x f] of a unit force along ``direction`` through ``point``."""
    f = unit(direction)
    return np.concatenate([f, np.cross(np.asarray(point) - np.asarray(origin), f)])


@dataclass
class OracleResult:
    """What an oracle computes at one task pose.

    Attributes:
        task: the task coordinates {name: value} (m, rad).
        pose: all six pose coordinates: x, y, z of O' and the three angles of the convention.
        q: actuator displacements from q = 0, in actuator order (m or rad).
        joints: {URDF joint name: displacement from q = 0} for every tree joint the oracle
            determines (actuated and passive; idle spins are set to 0).
        origin: O' in the base frame [m].
        R: platform orientation in the base frame.
        J_a: (f, 6) actuation wrenches at O' (world axes), normalised so that J_a $t = qdot_a;
            defined up to adding rows of J_c.
        J_c: (6 - f, 6) constraint wrenches at O' (world axes), or an empty (0, 6) array.
        J: [J_a; J_c].
        J_pa: (f, f) eq. 12, rows in actuator order, columns in the order of ``rows``.
        kappa: condition number of J_pa (2-norm).
        rows, p, beta: the point rows used.
        points: named points/vectors of the loops (world frame) for loop-closure checks.
        extra: model-specific quantities (classical Jacobians, parasitic motions, ...).
    """

    task: dict
    pose: dict
    q: np.ndarray
    joints: dict
    origin: np.ndarray
    R: np.ndarray
    J_a: np.ndarray
    J_c: np.ndarray
    J: np.ndarray
    J_pa: np.ndarray
    kappa: float
    rows: tuple
    p: float
    beta: tuple
    points: dict = field(default_factory=dict)
    extra: dict = field(default_factory=dict)


def _finish(task, pose, q, joints, origin, R, J_a, J_c, rows, p, beta, points, extra) -> OracleResult:
    J = np.vstack([J_a, J_c]) if J_c.shape[0] else J_a
    J_pa = eq12(J, J_a, R, rows, p, beta)
    return OracleResult(
        task=task,
        pose=pose,
        q=np.asarray(q, float),
        joints=joints,
        origin=origin,
        R=R,
        J_a=J_a,
        J_c=J_c,
        J=J,
        J_pa=J_pa,
        kappa=float(np.linalg.cond(J_pa)),
        rows=tuple(rows),
        p=float(p),
        beta=tuple(beta),
        points=points,
        extra=extra,
    )


# =============================================================================================
# 1. Delta (Clavel): 3 R-(SS)2, actuated shoulders, translating platform
# =============================================================================================


def delta_limb(i: int) -> dict:
    """Fixed geometry of Delta limb i (1-based): radial r, shoulder axis u, shoulder centre C."""
    a = DELTA["limb_angles"][i - 1]
    r = np.array([math.cos(a), math.sin(a), 0.0])
    u = np.array([-math.sin(a), math.cos(a), 0.0])  # tangent; a positive turn lowers the arm
    return {"r": r, "u": u, "C": DELTA["base_radius"] * r}


def _delta_arm_angle(i: int, origin: np.ndarray) -> float:
    """Arm angle theta_i below the horizontal (elbow-out branch) for O' at ``origin``.

    Elbow E = C + L_a (cos t r - sin t z); |P - E| = L_b with P = O' + R_p r gives
    A cos t + B sin t = K, A = d.r, B = -d.z, K = (|d|^2 + L_a^2 - L_b^2) / (2 L_a), d = P - C.
    The elbow-out root is the one with the larger radial reach (the smaller t).
    """
    g = delta_limb(i)
    La, Lb = DELTA["arm"], DELTA["rod"]
    d = origin + DELTA["platform_radius"] * g["r"] - g["C"]
    A, B = float(d @ g["r"]), -float(d @ EZ)
    K = (float(d @ d) + La**2 - Lb**2) / (2.0 * La)
    rho = math.hypot(A, B)
    if abs(K) > rho:
        raise ValueError(f"Delta limb {i}: O' = {origin} is out of reach")
    return math.atan2(B, A) - math.acos(K / rho)


def delta_reference_angles() -> np.ndarray:
    """Arm angles below the horizontal at the reference O' = (0, 0, z0) [rad]."""
    origin = np.array([0.0, 0.0, DELTA["z0"]])
    return np.array([_delta_arm_angle(i, origin) for i in (1, 2, 3)])


def delta_elbow(i: int, theta: float) -> np.ndarray:
    g = delta_limb(i)
    return g["C"] + DELTA["arm"] * (math.cos(theta) * g["r"] - math.sin(theta) * EZ)


def delta_rod_ends(i: int, j: int, origin, theta: float) -> tuple[np.ndarray, np.ndarray]:
    """(elbow end, platform end) of rod j (1: +w/2 along u_i, 2: -w/2) of limb i."""
    g = delta_limb(i)
    offset = (0.5 if j == 1 else -0.5) * DELTA["width"] * g["u"]
    return delta_elbow(i, theta) + offset, np.asarray(origin) + DELTA["platform_radius"] * g["r"] + offset


def delta(x: float, y: float, z: float, rows=ROWS_3T, p: float | None = None, beta=None) -> OracleResult:
    """Delta at O' = (x, y, z): shoulder displacements, J_a, J_c, J_pa (eq. 12).

    Classical velocity equations: per limb, s_i . v = s_i . v_E, v_E = qdot_i u_i x (E_i - C_i), so
    J_x v = J_q qdot with J_x rows s_i^T, J_q = diag(s_i . (u_i x (E_i - C_i))); with rows
    $0,10 $0,20 $0,30, J_pa = J_q^-1 J_x (``extra["J_pa_classical"]``).
    J_a row i: unit force along s_i through the limb's rod-pair midpoint, divided by J_q[i];
    J_c: the three unit couples [0; e_k] (the platform cannot turn).
    Defaults: p = distance of the rod ends from O' in the x0-y0 plane, beta = paper angles
    (the default point set for six attachments); neither matters for the rows $0,j0.
    """
    origin = np.array([x, y, z], float)
    R = np.eye(3)
    theta0 = delta_reference_angles()
    Jx, Jq, q, joints, points = [], [], [], {}, {}
    J_a = []
    for i in (1, 2, 3):
        g = delta_limb(i)
        th = _delta_arm_angle(i, origin)
        E = delta_elbow(i, th)
        P = origin + DELTA["platform_radius"] * g["r"]
        s = (P - E) / DELTA["rod"]
        rate = float(s @ np.cross(g["u"], E - g["C"]))
        Jx.append(s)
        Jq.append(rate)
        q.append(th - theta0[i - 1])
        J_a.append(unit_force(s, P, origin) / rate)
        joints[f"arm{i}_R"] = th - theta0[i - 1]
        E0 = delta_elbow(i, theta0[i - 1])
        s0 = (np.array([0.0, 0.0, DELTA["z0"]]) + DELTA["platform_radius"] * g["r"] - E0) / DELTA["rod"]
        t1, t2 = two_axis_angles(g["u"], s0, s)
        points[f"E{i}"], points[f"P{i}"], points[f"C{i}"] = E, P, g["C"]
        for j in (1, 2):
            elbow, tip = delta_rod_ends(i, j, origin, th)
            points[f"rod{i}{j}_elbow"], points[f"rod{i}{j}_tip"] = elbow, tip
            joints[f"rod{i}{j}_S1"] = t1 - (th - theta0[i - 1])
            joints[f"rod{i}{j}_S2"] = t2
            joints[f"rod{i}{j}_S3"] = 0.0  # idle spin of the rod about its axis
    Jx, Jq = np.array(Jx), np.array(Jq)
    J_c = np.hstack([np.zeros((3, 3)), np.eye(3)])
    if p is None:
        p = math.hypot(DELTA["platform_radius"], DELTA["width"] / 2)
    beta = PAPER_BETA if beta is None else beta
    extra = {
        "J_x": Jx,
        "J_q": np.diag(Jq),
        "J_pa_classical": Jx / Jq[:, None],
        "theta": np.array(q) + theta0,
        "theta0": theta0,
    }
    return _finish(
        {"x": x, "y": y, "z": z},
        {"x": x, "y": y, "z": z, "roll": 0.0, "pitch": 0.0, "yaw": 0.0},
        q,
        joints,
        origin,
        R,
        np.array(J_a),
        J_c,
        rows,
        p,
        beta,
        points,
        extra,
    )


def sample_delta(rng: np.random.Generator, n: int) -> np.ndarray:
    """(n, 3) task poses (x, y, z) uniform in the workspace cylinder :data:`WORKSPACES` ``["delta"]``."""
    w = WORKSPACES["delta"]
    radius = w["radius"] * np.sqrt(rng.uniform(0.0, 1.0, n))
    angle = rng.uniform(0.0, 2.0 * math.pi, n)
    return np.column_stack([radius * np.cos(angle), radius * np.sin(angle), rng.uniform(*w["z"], n)])


# =============================================================================================
# 2. Stewart-Gough 6-UPS
# =============================================================================================


def stewart_joints() -> tuple[np.ndarray, np.ndarray]:
    """Base points B_i (world) and platform points A_i0 (platform frame), (6, 3) each.

    Pairs: base joints 2k+1, 2k+2 at 120 k deg -/+ the base half angle; leg 2k+1 goes to the
    platform joint at 120 k - 60 deg + the platform half angle, leg 2k+2 to 120 k + 60 deg minus it.
    """
    gb, gp = STEWART["base_half_angle"], STEWART["platform_half_angle"]
    rb, rp = STEWART["base_radius"], STEWART["platform_radius"]
    B, A = [], []
    for k in range(3):
        c = k * TWO_PI_3
        for sign in (-1.0, 1.0):
            B.append(rb * np.array([math.cos(c + sign * gb), math.sin(c + sign * gb), 0.0]))
            ap = c + sign * (math.pi / 3.0 - gp)
            A.append(rp * np.array([math.cos(ap), math.sin(ap), 0.0]))
    return np.array(B), np.array(A)


def stewart_reference_legs() -> tuple[np.ndarray, np.ndarray]:
    """Reference leg lengths (6,) and unit directions (6, 3)."""
    B, A0 = stewart_joints()
    legs = np.array([0.0, 0.0, STEWART["z0"]]) + A0 - B
    lengths = np.linalg.norm(legs, axis=1)
    return lengths, legs / lengths[:, None]


def stewart_u1(s0) -> np.ndarray:
    """First U axis of a leg: horizontal, perpendicular to the reference leg direction s0."""
    return unit(np.cross(EZ, s0))


def stewart(x, y, z, roll, pitch, yaw, rows=ROWS_3T3R, p: float | None = None, beta=None) -> OracleResult:
    """6-UPS at pose (x, y, z, roll, pitch, yaw): leg displacements, J = J_a (6 x 6), J_pa.

    J_a rows [s_i; a_i x s_i] (s_i unit leg direction, a_i = A_i - O', world axes).
    Defaults: p = platform joint radius, beta = 60, 180, 300 deg (the <pkm:jacobian> of the model).
    """
    origin = np.array([x, y, z], float)
    R = rotation_rpy(roll, pitch, yaw)
    B, A0 = stewart_joints()
    L0, S0 = stewart_reference_legs()
    q, joints, points, J_a = [], {}, {}, []
    for i in range(6):
        A = origin + R @ A0[i]
        leg = A - B[i]
        L = float(np.linalg.norm(leg))
        s = leg / L
        J_a.append(unit_force(s, A, origin))
        q.append(L - L0[i])
        t1, t2 = two_axis_angles(stewart_u1(S0[i]), S0[i], s)
        n = i + 1
        joints[f"leg{n}_U1"], joints[f"leg{n}_U2"], joints[f"leg{n}_P"] = t1, t2, L - L0[i]
        points[f"B{n}"], points[f"A{n}"] = B[i], A
    p = STEWART["rows_radius"] if p is None else p
    beta = STEWART["rows_angles"] if beta is None else beta
    task = {"x": x, "y": y, "z": z, "roll": roll, "pitch": pitch, "yaw": yaw}
    return _finish(
        task,
        dict(task),
        q,
        joints,
        origin,
        R,
        np.array(J_a),
        np.zeros((0, 6)),
        rows,
        p,
        beta,
        points,
        {"L0": L0, "L": L0 + np.array(q)},
    )


def sample_stewart(rng: np.random.Generator, n: int) -> np.ndarray:
    """(n, 6) poses (x, y, z, roll, pitch, yaw): x, y in a disc, z, angles in boxes (:data:`WORKSPACES`)."""
    w = WORKSPACES["stewart"]
    radius = w["radius"] * np.sqrt(rng.uniform(0.0, 1.0, n))
    angle = rng.uniform(0.0, 2.0 * math.pi, n)
    cols = [radius * np.cos(angle), radius * np.sin(angle), rng.uniform(*w["z"], n)]
    cols += [rng.uniform(*w[k], n) for k in ("roll", "pitch", "yaw")]
    return np.column_stack(cols)


# =============================================================================================
# 3. 3-PRS: vertical actuated rails, R tangent to the rail circle, S on the platform
# =============================================================================================


def prs_limb(i: int) -> dict:
    b = PRS["limb_angles"][i - 1]
    r = np.array([math.cos(b), math.sin(b), 0.0])
    u = np.array([-math.sin(b), math.cos(b), 0.0])  # R axis, tangent to the rail circle
    return {"r": r, "u": u, "rail": PRS["b"] * r, "A0": PRS["a"] * r}


def prs_reference_height() -> float:
    """Height of the R centres (sliders) at q = 0: z0 - sqrt(L^2 - (b - a)^2) [m]."""
    return PRS["z0"] - math.sqrt(PRS["link"] ** 2 - (PRS["b"] - PRS["a"]) ** 2)


def prs_parasitic(z: float, theta: float, psi: float, tol: float = 1e-15) -> tuple[float, float, float]:
    """(x, y, phi) keeping every A_i in the plane through its rail perpendicular to its R axis.

    Constraints u_i . (O' + R a_i0) = 0 (the planes contain the z axis), i = 1..3: Newton on
    (x, y, phi) from the closed form phi = -psi, x = y = 0.
    """
    limbs = [prs_limb(i) for i in (1, 2, 3)]
    sol = np.array([0.0, 0.0, -psi])
    for _ in range(50):
        R = rotation_zxz(psi, theta, sol[2])
        res = np.array([g["u"] @ (np.array([sol[0], sol[1], z]) + R @ g["A0"]) for g in limbs])
        jac = np.array([[g["u"][0], g["u"][1], g["u"] @ (R @ np.cross(EZ, g["A0"]))] for g in limbs])
        step = np.linalg.solve(jac, -res)
        sol += step
        if np.abs(step).max() < tol:
            break
    return float(sol[0]), float(sol[1]), float(sol[2])


def prs(z: float, theta: float, psi: float, rows=ROWS_1T2R, p: float | None = None, beta=None) -> OracleResult:
    """3-PRS at task (z, theta, psi) (Z-X-Z angles): slider displacements, J_a, J_c, J_pa.

    J_a row i: unit force along the link (R centre -> A_i) through A_i, divided by its work on the
    rail twist [e_z; 0]; J_c row i: unit force through A_i along the R axis u_i.
    Defaults: p = a, beta = the limb angles (the model's default point set).
    """
    x, y, phi = prs_parasitic(z, theta, psi)
    origin = np.array([x, y, z])
    R = rotation_zxz(psi, theta, phi)
    h0 = prs_reference_height()
    q, joints, points, J_a, J_c = [], {}, {}, [], []
    for i in (1, 2, 3):
        g = prs_limb(i)
        A = origin + R @ g["A0"]
        rho = float(A @ g["r"])
        h = float(A[2]) - math.sqrt(PRS["link"] ** 2 - (rho - PRS["b"]) ** 2)
        centre = g["rail"] + h * EZ
        d = (A - centre) / PRS["link"]
        d0 = (np.array([0.0, 0.0, PRS["z0"]]) + g["A0"] - (g["rail"] + h0 * EZ)) / PRS["link"]
        J_a.append(unit_force(d, A, origin) / float(d @ EZ))
        J_c.append(unit_force(g["u"], A, origin))
        q.append(h - h0)
        joints[f"leg{i}_P"], joints[f"leg{i}_R"] = h - h0, signed_angle(d0, d, g["u"])
        points[f"A{i}"], points[f"R{i}"] = A, centre
    p = PRS["a"] if p is None else p
    beta = PRS["limb_angles"] if beta is None else beta
    pose = {"x": x, "y": y, "z": z, "psi": psi, "theta": theta, "phi": phi}
    return _finish(
        {"z": z, "theta": theta, "psi": psi},
        pose,
        q,
        joints,
        origin,
        R,
        np.array(J_a),
        np.array(J_c),
        rows,
        p,
        beta,
        points,
        {"parasitic": (x, y, phi), "slider_height0": h0},
    )


def sample_prs(rng: np.random.Generator, n: int) -> np.ndarray:
    """(n, 3) task poses (z, theta, psi) uniform in the box :data:`WORKSPACES` ``["3prs"]``."""
    w = WORKSPACES["3prs"]
    return np.column_stack([rng.uniform(*w[k], n) for k in ("z", "theta", "psi")])


# =============================================================================================
# 4. Spherical 3-RRR wrist
# =============================================================================================


def spm_axes() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit axes at q = 0 through O': base u_i, intermediate w_i, platform v_i0 (3, 3) each.

    u_i at ``tilt`` from -z (pointing down and out), azimuth base_azimuth + 120 (i-1) deg;
    v_i0 at ``tilt`` from +z, azimuth that + platform_offset; w_i = unit(u_i x v_i0).
    """
    eta = SPM["tilt"]
    U, W, V = [], [], []
    for k in range(3):
        lam = SPM["base_azimuth"] + k * TWO_PI_3
        mu = lam + SPM["platform_offset"]
        u = np.array([math.sin(eta) * math.cos(lam), math.sin(eta) * math.sin(lam), -math.cos(eta)])
        v = np.array([math.sin(eta) * math.cos(mu), math.sin(eta) * math.sin(mu), math.cos(eta)])
        U.append(u)
        V.append(v)
        W.append(unit(np.cross(u, v)))
    return np.array(U), np.array(W), np.array(V)


def spm_centre() -> np.ndarray:
    return np.array([0.0, 0.0, SPM["centre_z"]])


def spm(roll: float, pitch: float, yaw: float, rows=ROWS_3R, p: float | None = None, beta=None) -> OracleResult:
    """Spherical 3-RRR at orientation (roll, pitch, yaw): base joint displacements, J_a, J_c, J_pa.

    Per limb, w(t) = Rot(u, t) w_0 must keep the distal angle: w . v = w_0 . v_0, i.e.
    a cos t + b sin t = c; the root on the reference branch keeps the sign of (u x w) . v.
    Velocity: (w x v) . omega = (w x v) . u tdot; J_a row [0; w x v] / ((w x v) . u);
    J_c: unit forces through the centre, [I3 | 0].
    Defaults: p = r, beta = azimuths of the platform joint centres r v_i0 (what the model's
    default point set gives); with ROWS_3R beta does not matter.
    """
    centre = spm_centre()
    R = rotation_rpy(roll, pitch, yaw)
    U, W0, V0 = spm_axes()
    q, joints, points, J_a = [], {}, {}, []
    J_x, J_q = [], []
    for k in range(3):
        u, w0, v0 = U[k], W0[k], V0[k]
        v = R @ v0
        sign = math.copysign(1.0, float(np.cross(u, w0) @ v0))
        kk = float(u @ w0) * float(u @ v)
        a = float(w0 @ v) - kk
        b = float(np.cross(u, w0) @ v)
        c = float(w0 @ v0) - kk
        rho = math.hypot(a, b)
        if abs(c) > rho:
            raise ValueError(f"SPM limb {k + 1}: orientation out of reach")
        best = None
        for root in (math.atan2(b, a) + math.acos(c / rho), math.atan2(b, a) - math.acos(c / rho)):
            w = axis_angle(u, root) @ w0
            if math.copysign(1.0, float(np.cross(u, w) @ v)) == sign:
                best = (wrap(root), w)
        if best is None:
            raise ValueError(f"SPM limb {k + 1}: no root on the reference branch")
        t, w = best
        v_local = axis_angle(u, -t) @ v
        phi = signed_angle(v0, v_local, w0)
        nvec = np.cross(w, v)
        rate = float(nvec @ u)
        J_a.append(np.concatenate([np.zeros(3), nvec / rate]))
        J_x.append(nvec)
        J_q.append(rate)
        q.append(t)
        n = k + 1
        joints[f"leg{n}_R1"], joints[f"leg{n}_R2"] = t, phi
        points[f"u{n}"], points[f"w{n}"], points[f"v{n}"] = u, w, v
    J_c = np.hstack([np.eye(3), np.zeros((3, 3))])
    p = SPM["r"] if p is None else p
    if beta is None:
        beta = tuple(float(math.atan2(v0[1], v0[0])) for v0 in V0)
    J_x, J_q = np.array(J_x), np.array(J_q)
    task = {"roll": roll, "pitch": pitch, "yaw": yaw}
    pose = {"x": 0.0, "y": 0.0, "z": float(centre[2]), **task}
    return _finish(
        task,
        pose,
        q,
        joints,
        centre,
        R,
        np.array(J_a),
        J_c,
        rows,
        p,
        beta,
        points,
        {"J_x": J_x, "J_q": np.diag(J_q), "classical": J_x / J_q[:, None]},
    )


def sample_spm(rng: np.random.Generator, n: int) -> np.ndarray:
    """(n, 3) orientations (roll, pitch, yaw) uniform in the box :data:`WORKSPACES` ``["spm"]``."""
    w = WORKSPACES["spm"]
    return np.column_stack([rng.uniform(*w[k], n) for k in ("roll", "pitch", "yaw")])


ORACLES = {"delta": delta, "stewart": stewart, "3prs": prs, "spm": spm}
SAMPLERS = {"delta": sample_delta, "stewart": sample_stewart, "3prs": sample_prs, "spm": sample_spm}
