"""Near-misses of a model's geometry: joint axes meant to meet (or be parallel) that miss by a little.

CAD exports round the joint placements to about a micrometre, so axes that
the design makes concurrent (the revolute axes of a spherical wrist, the three
axes of a ball joint) miss one another by that much.  The loop velocity
equations then have singular values of about the miss over the model size
instead of zero, and a rank count would see a mobility the mechanism does not
have.  This module finds those directions: the right singular vectors of the
unit-free closure Jacobian K (METHOD.md sec. 7) whose relative singular values
lie between the exact rank tolerance and a band edge, the joints they move,
and by how much the revolute axes among those joints miss a common point.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .graph import RANK_TOL, loop_equations
from .kinematics import REVOLUTE

if TYPE_CHECKING:
    from .mechanism import Mechanism
    from .poses import SolveResult

NEAR_MISS_BAND = 1e-2  # relative singular values in (RANK_TOL, this) are reported as near-misses
INVOLVED = 0.1  # a joint moves in a near-miss direction when its rate is above this share of the largest


@dataclass(frozen=True)
class NearMisses:
    """The nearly dependent directions of the closure equations and the geometry behind them."""

    relative: tuple[float, ...]  # their singular values over the largest (unit-free K), smallest first
    joints: tuple[str, ...]  # the joints (tree joints and closures) that move along them
    concurrency: float | None  # largest distance [m] of their axes from the point nearest all, if they nearly meet
    farthest: str | None  # the axis at fault: the one the others meet without (or the farthest from the point)
    others: float | None = None  # how closely the other axes meet without it [m]
    fault: float | None = None  # how far the axis at fault misses the point where the others meet [m]

    def describe(self) -> str:
        joints = ", ".join(self.joints[:8]) + (" ..." if len(self.joints) > 8 else "")
        sizes = ", ".join(f"{r:.2g}" for r in self.relative[:4])
        if self.concurrency is not None and self.fault is not None and self.others is not None:
            return (
                f"the axes of {joints} miss concurrency by {_length(self.concurrency)}: {self.farthest} miss "
                f"the point where the others meet (to {_length(self.others)}) by {_length(self.fault)} "
                f"(relative singular values {sizes})"
            )
        if self.concurrency is not None:
            return (
                f"the axes of {joints} miss concurrency by {_length(self.concurrency)} ({self.farthest} farthest; "
                f"relative singular values {sizes})"
            )
        return f"{joints} are nearly dependent (relative singular values {sizes})"


def _length(value: float) -> str:
    """A length with a readable unit (um, mm or m)."""
    if value < 1e-3:
        return f"{value * 1e6:.3g} um"
    if value < 1.0:
        return f"{value * 1e3:.3g} mm"
    return f"{value:.4g} m"


def _nearest_point(points: np.ndarray, directions: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """The point nearest lines (k, 3) and its distance from each [m]; None if they are near parallel.

    The point minimises the sum of squared distances, ``sum_j (I - a_j a_j^T) (x - p_j) = 0``.
    """
    a = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    P = np.eye(3)[None] - a[:, :, None] * a[:, None, :]
    M, rhs = P.sum(axis=0), np.einsum("kij,kj->i", P, points)
    s = np.linalg.svd(M, compute_uv=False)
    if s[-1] < 1e-3 * s[0]:  # parallel lines have no common point
        return None
    x = np.linalg.solve(M, rhs)
    return x, np.linalg.norm(np.einsum("kij,kj->ki", P, x[None] - points), axis=1)


def _distances(x: np.ndarray, points: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """Distances of lines (k, 3) from the point x [m]."""
    a = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    v = x[None] - points
    return np.linalg.norm(v - np.einsum("ki,ki->k", v, a)[:, None] * a, axis=1)


def concurrency_miss(points: np.ndarray, directions: np.ndarray) -> tuple[float, int] | None:
    """Largest distance of lines (k, 3) from the point nearest them all [m] and the line at that distance;
    None if they are near parallel (or fewer than two)."""
    found = _nearest_point(points, directions) if len(points) >= 2 else None
    if found is None:
        return None
    distances = found[1]
    return float(distances.max()), int(distances.argmax())


def _axis_at_fault(
    points: np.ndarray, directions: np.ndarray, miss: float
) -> tuple[tuple[int, ...], float, float] | None:
    """The one or two axes without which the others meet much more closely: (indices, how closely the others
    meet, how far the first misses their point) [m]; None when no such axes explain the miss."""
    from itertools import combinations

    n = len(points)
    for size in (1, 2):
        if n - size < 2:
            return None
        best: tuple[tuple[int, ...], float] | None = None
        for out in combinations(range(n), size):
            keep = np.array([k not in out for k in range(n)])
            found = concurrency_miss(points[keep], directions[keep])
            if found is not None and (best is None or found[0] < best[1]):
                best = (out, found[0])
        if best is not None and best[1] < 0.25 * miss:
            out, others = best
            keep = np.array([k not in out for k in range(n)])
            nearest = _nearest_point(points[keep], directions[keep])
            assert nearest is not None  # the search above found these axes meeting
            idx = list(out)
            return out, others, float(_distances(nearest[0], points[idx], directions[idx]).max())
    return None


def near_misses(mech: Mechanism, solved: SolveResult, band: float = NEAR_MISS_BAND) -> NearMisses | None:
    """The near-miss directions of the closure equations at one solved configuration (None when there are none)."""
    eq = loop_equations(mech, solved.state, solved.placements)
    K = eq.K[0]
    if not K.size:
        return None
    _, s, Vt = np.linalg.svd(K)
    top = float(s[0]) if s.size else 0.0
    relative = s / top if top > 0 else np.zeros(0)
    picked = [k for k in range(len(relative)) if RANK_TOL < relative[k] < band]
    if not picked:
        return None
    kin, sys = mech.kinematics, mech.system("velocity")
    nd = len(sys.free_dofs)
    rates = np.abs(Vt[picked, :nd]).max(axis=0)
    dofs = [int(sys.free_dofs[i]) for i in np.flatnonzero(rates > INVOLVED * rates.max(initial=0.0))]
    names = [kin.dof_names[d] for d in dofs]
    fk = solved.placements
    points = [fk.p[0, kin.joint_of_dof[d]] for d in dofs if kin.dof_kind[d] == REVOLUTE]
    axes = [fk.axis[0, kin.joint_of_dof[d]] for d in dofs if kin.dof_kind[d] == REVOLUTE]
    labels = [kin.dof_names[d] for d in dofs if kin.dof_kind[d] == REVOLUTE]
    for c in mech.closures:  # the closures' own revolute axes meet there too
        R1, p1 = c.frame1.world(fk.R[:, c.frame1.joint], fk.p[:, c.frame1.joint])
        if c.type in ("revolute", "cylindrical", "universal") and any(
            c.frame1.joint in mech.model.supports[kin.joint_of_dof[d]]
            or kin.joint_of_dof[d] in mech.model.supports[c.frame1.joint]
            for d in dofs
        ):
            points.append(p1[0])
            axes.append(R1[0] @ c.axis)
            labels.append(c.name)
            names.append(c.name)
    miss = others = fault = None
    farthest = None
    if len(points) >= 2:
        found = concurrency_miss(np.array(points), np.array(axes))
        if found is not None:
            miss, far = found
            farthest = labels[far]
            culprit = _axis_at_fault(np.array(points), np.array(axes), miss)
            if culprit is not None:
                at_fault, others, fault = culprit
                farthest = " and ".join(labels[k] for k in at_fault)
    return NearMisses(
        tuple(float(relative[k]) for k in sorted(picked, key=lambda k: relative[k])),
        tuple(names),
        miss,
        farthest,
        others,
        fault,
    )


NOTE_BAND = 1e-3  # near-misses named in an error message: a loop merely ill-conditioned (1e-2) is not a CAD miss


def near_miss_note(mech: Mechanism, solved: SolveResult) -> str:
    """A clause for an error message naming the near-misses found (relative singular values below
    :data:`NOTE_BAND`), or an empty string."""
    misses = near_misses(mech, solved, band=NOTE_BAND)
    if misses is None:
        return ""
    return f" ({misses.describe()}: if they are meant to meet exactly, fix the model)"


__all__ = ["NearMisses", "NEAR_MISS_BAND", "concurrency_miss", "near_misses", "near_miss_note"]
