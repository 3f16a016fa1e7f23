"""The f x f dimensionally homogeneous Jacobian J_pa (paper eqs. 9-14).

Candidate point rows (eq. 10): a tetrahedron with an equilateral base of
circumradius ``p`` in the x0-y0 plane of the platform frame R0 (centre O') and
apex at height ``p``, plus O' itself; each row is the zero-pitch unit wrench
``$_{i,j0} = [e_{i,j0}; p_{i0} x e_{i,j0}]`` expressed in R0, so that
``v_{i,j} = $_{i,j0}^T Ad^T $t`` is the velocity of point P_i along the
platform-fixed axis e_{i,j}:

=======  =======================  ==================================
row      point P_i0               axis e_{i,j0}
=======  =======================  ==================================
$0,10    O'                       x0
$0,20    O'                       y0
$0,30    O'                       z0
$i,10    p [cos b_i, sin b_i, 0]  [-sin b_i, cos b_i, 0]  (i = 1..3)
$i,20    p [cos b_i, sin b_i, 0]  z0                      (i = 1..3)
$4,10    [0, 0, p]                x0
$4,20    [0, 0, p]                y0
=======  =======================  ==================================

Motion types and their rows (:data:`MOTION_ROWS`): every combination of at
most three translations and three rotations with 2 to 6 degrees of freedom
(2T, 1T1R, 2R; 3T, 2T1R, 1T2R, 3R; 3T1R, 2T2R, 1T3R; 3T2R, 2T3R; 3T3R).  The
paper's Table I is lost; the 1T2R and 2T2R rows are attested in its text, the
others are reconstructed by the 3-2-1 principle with as much axial symmetry as
possible, and every one is checked against the systematic rule (tests): full
rank on its motion type's twist space, and within 0.85 of the best smallest
singular value.  With p = 1 and the default beta, 2T, 1T1R, 2R, 3T, 3R, 1T2R,
2T1R, 3T1R, 1T3R, 3T2R, 2T3R and 3T3R attain the best; the attested 2T2R set
reaches 0.618 against 0.707 (ratio 0.874).  The 2-DOF sets use the points on
the axis z0 wherever they can: 2T the pair at O' along x0, y0; 2R the pair at
the apex along x0, y0 (together they are the attested 2T2R set); 1T1R the row
at O' along z0 plus one tangential row for the rotation about z0; 3R the apex
pair plus that tangential row (a spherical wrist has no three-fold symmetric
set: the three tangential rows see only the rotation about z0, the three z0
rows only those about x0 and y0).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from .errors import MixedActuationError, OptionError
from .kinematics import PRISMATIC
from .options import Independent

CANDIDATE_ROWS = ("$0,10", "$0,20", "$0,30", "$1,10", "$1,20", "$2,10", "$2,20", "$3,10", "$3,20", "$4,10", "$4,20")

# Translations along / rotations about the axes of R0 for each motion type.
MOTION_TWISTS: dict[str, tuple[int, ...]] = {
    "2T": (0, 1),
    "1T1R": (2, 5),
    "2R": (3, 4),
    "3T": (0, 1, 2),
    "3R": (3, 4, 5),
    "1T2R": (2, 3, 4),
    "2T1R": (0, 1, 5),
    "2T2R": (0, 1, 3, 4),
    "3T1R": (0, 1, 2, 5),
    "1T3R": (2, 3, 4, 5),
    "3T2R": (0, 1, 2, 3, 4),
    "2T3R": (0, 1, 3, 4, 5),
    "3T3R": (0, 1, 2, 3, 4, 5),
}

MOTION_ROWS: dict[str, tuple[str, ...]] = {
    "2T": ("$0,10", "$0,20"),
    "1T1R": ("$0,30", "$1,10"),
    "2R": ("$4,10", "$4,20"),
    "3T": ("$0,10", "$0,20", "$0,30"),
    "3R": ("$1,10", "$4,10", "$4,20"),
    "1T2R": ("$1,20", "$2,20", "$3,20"),  # attested (paper eq. 18)
    "2T1R": ("$1,10", "$2,10", "$3,10"),
    "2T2R": ("$0,10", "$0,20", "$4,10", "$4,20"),  # attested (paper sec. III)
    "3T1R": ("$0,30", "$1,10", "$2,10", "$3,10"),
    "1T3R": ("$1,10", "$1,20", "$2,20", "$3,20"),
    "3T2R": ("$0,10", "$0,20", "$1,20", "$2,20", "$3,20"),
    "2T3R": ("$1,10", "$1,20", "$2,10", "$2,20", "$3,10"),
    "3T3R": ("$1,10", "$1,20", "$2,10", "$2,20", "$3,10", "$3,20"),
}

DEFAULT_BETA = tuple(11.0 * math.pi / 6.0 - k * 2.0 * math.pi / 3.0 for k in range(3))


def canonical_motion(text: str) -> str:
    """``"2R2T"`` -> ``"2T2R"``, ``"3r"`` -> ``"3R"``; raises ValueError for an unknown motion type.

    Case, spaces and the order of the T and R parts are free; each letter may
    appear once, with a count of 1 to 3 (``"1T1T"`` and ``"0T3R"`` are refused).
    """
    t = text.upper().replace(" ", "")
    counts: dict[str, int] = {}
    valid = len(t) in (2, 4)
    for number, letter in zip(t[::2], t[1::2]):
        if number not in ("1", "2", "3") or letter not in ("T", "R") or letter in counts:
            valid = False
            break
        counts[letter] = int(number)
    if valid:
        name = "".join(f"{counts[letter]}{letter}" for letter in "TR" if letter in counts)
        if name in MOTION_ROWS:
            return name
    raise OptionError(f"unknown motion type '{text}'; expected one of {', '.join(MOTION_ROWS)}")


def candidate_wrenches(p: float, beta=DEFAULT_BETA) -> np.ndarray:
    """The 11 candidate rows ``$_{i,j0}`` in R0 (eq. 10 and Fig. 2), (11, 6).

    Args:
        p: circumradius of the tetrahedron base, equal to its height [m].
        beta: position angles of P_1, P_2, P_3 in the x0-y0 plane [rad].
    """
    rows = []

    def wrench(e, point):
        e, point = np.asarray(e, float), np.asarray(point, float)
        return np.concatenate([e, np.cross(point, e)])

    o = np.zeros(3)
    rows += [wrench([1, 0, 0], o), wrench([0, 1, 0], o), wrench([0, 0, 1], o)]
    for b in beta:
        point = p * np.array([math.cos(b), math.sin(b), 0.0])
        rows += [wrench([-math.sin(b), math.cos(b), 0.0], point), wrench([0, 0, 1], point)]
    apex = np.array([0.0, 0.0, p])
    rows += [wrench([1, 0, 0], apex), wrench([0, 1, 0], apex)]
    return np.array(rows)


def row_indices(rows) -> list[int]:
    bad = [r for r in rows if r not in CANDIDATE_ROWS]
    if bad:
        raise OptionError(f"unknown candidate rows {bad}; expected names among {' '.join(CANDIDATE_ROWS)}")
    return [CANDIDATE_ROWS.index(r) for r in rows]


def check_distinct(rows) -> None:
    """Refuse a candidate row given twice (J_pa would be singular at every pose)."""
    twice = sorted({r for r in rows if list(rows).count(r) > 1})
    if twice:
        raise OptionError(f"candidate row {' '.join(twice)} is given twice: J_pa needs {len(rows)} different rows")


def rows_measure(permitted_twists_R0: np.ndarray, rows, beta=DEFAULT_BETA, radius: float = 1.0) -> np.ndarray:
    """Singular values (descending) of the chosen rows, for points at ``radius``, applied to an orthonormal basis
    of the permitted twists (lengths in one unit, ``radius`` in the same): how well the rows measure the
    platform's motions (in units of p, radius 1: the systematic rule's score, its smallest value); 0 where a
    motion the platform has moves none of the chosen point components."""
    B, _ = np.linalg.qr(permitted_twists_R0)
    return np.linalg.svd(candidate_wrenches(radius, beta)[row_indices(rows)] @ B, compute_uv=False)


def best_rows(permitted_twists_R0: np.ndarray, f: int, beta=DEFAULT_BETA) -> tuple[tuple[str, ...], float]:
    """The systematic rule: the f rows maximising the smallest singular value.

    ``permitted_twists_R0`` (6, f) is a basis of the permitted twists in R0 axes,
    with lengths already expressed in units of p (so that p = 1).  The basis is
    orthonormalised here.  Ties within 1e-9 go to the first subset in
    :data:`CANDIDATE_ROWS` order.
    """
    B, _ = np.linalg.qr(permitted_twists_R0)
    rows = candidate_wrenches(1.0, beta) @ B
    best: tuple[int, ...] = ()
    best_value = -1.0
    for subset in itertools.combinations(range(len(CANDIDATE_ROWS)), f):
        value = float(np.linalg.svd(rows[list(subset)], compute_uv=False)[-1])
        if value > best_value + 1e-9:
            best, best_value = subset, value
    return tuple(CANDIDATE_ROWS[k] for k in best), best_value


def twist_map(J: np.ndarray, J_a: np.ndarray) -> np.ndarray:
    """``(J^T J)^-1 J_a^T`` (N, 6, f): platform twist at O' per unit actuator rate (eq. 12)."""
    if J.shape[1] == 6:  # square J: (J^T J)^-1 J^T = J^-1, and J^T [I; 0] = J_a^T
        rhs = np.zeros((J.shape[0], 6, J_a.shape[1]))
        rhs[:, np.arange(J_a.shape[1]), np.arange(J_a.shape[1])] = 1.0
        return np.linalg.solve(J, rhs)
    Jt = np.swapaxes(J, 1, 2)
    return np.linalg.solve(Jt @ J, np.swapaxes(J_a, 1, 2))


def inverse_dhj_eq12(J: np.ndarray, J_a: np.ndarray, J_pa0: np.ndarray, R: np.ndarray) -> np.ndarray:
    """``J_pa^-1 = J_pa0 Ad^T (J^T J)^-1 J_a^T`` (eqs. 11-12), (N, f, f).

    Maps actuator rates [m/s or rad/s] to the velocities of the chosen platform
    points along their axes [m/s].  ``J_pa0`` (f, 6) holds the chosen rows in R0,
    ``R`` (N, 3, 3) the platform orientation.
    """
    G = twist_map(J, J_a)
    rows_world = np.concatenate([J_pa0[:, :3] @ np.swapaxes(R, 1, 2), J_pa0[:, 3:] @ np.swapaxes(R, 1, 2)], axis=2)
    return rows_world @ G  # the point rows expressed in R' axes, applied to the twist map


def dhj_eq14(J_a: np.ndarray, J_c: np.ndarray, independent: Independent = "translation") -> np.ndarray:
    """Partitioned form, eqs. 13-14: ``J_pa = J_vv - J_vw J_ww^-1 J_wv`` (N, 3, 3).

    Requires a square J (f = 3 actuation rows and 3 constraint rows).  With
    ``independent="rotation"`` the roles of v and w are exchanged.
    """
    a, b = (slice(0, 3), slice(3, 6)) if independent == "translation" else (slice(3, 6), slice(0, 3))
    J_vv, J_vw = J_a[:, :, a], J_a[:, :, b]
    J_wv, J_ww = J_c[:, :, a], J_c[:, :, b]
    return J_vv - J_vw @ np.linalg.solve(J_ww, J_wv)


@dataclass(frozen=True)
class Units:
    """Units verdict of METHOD.md sec. 5."""

    dimensionless: bool
    unit: str  # unit of the entries of J_pa: "1", "1/m" or "m"
    note: str


def units_verdict(
    actuator_kinds, method: str, independent: str = "translation", actuator_names=None, mechanism: str = "the mechanism"
) -> Units:
    """Units of J_pa (METHOD.md sec. 5); refuses mixed prismatic and revolute actuation."""
    kinds = set(actuator_kinds)
    if len(kinds) > 1:
        names = actuator_names or [str(k) for k in range(len(actuator_kinds))]
        listing = ", ".join(f"{n} ({k})" for n, k in zip(names, actuator_kinds))
        raise MixedActuationError(
            f"{mechanism} mixes prismatic and revolute actuators ({listing}); the dimensionally homogeneous "
            "Jacobian of the paper needs one type of actuator (sec. V: special treatment needed), so no J_pa is "
            "formed. Actuate joints of one type only"
        )
    prismatic = kinds == {PRISMATIC}
    linear_outputs = method == "eq12" or independent == "translation"
    if prismatic == linear_outputs:
        return Units(True, "1", "J_pa is dimensionless: its condition number and singular values are all valid indices")
    if linear_outputs:
        return Units(
            False, "1/m", "revolute actuators: J_pa is homogeneous in 1/m; only its condition number is a valid index"
        )
    return Units(
        False,
        "m",
        "prismatic actuators with rotation coordinates: J_pa is homogeneous in m; only its "
        "condition number is a valid index",
    )
