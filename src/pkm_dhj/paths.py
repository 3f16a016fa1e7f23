"""Continuation paths from the reference configuration that reach a pose in the reference working mode.

Continuation from q = 0 follows the straight line in task space from the
reference's task coordinates to the pose's (:meth:`pkm_dhj.solve.PoseSystem.solve_from_reference`).
Where that line crosses a singular curve the grid or the workspace goes round (a
spherical five-bar's roll and pitch: the straight path turns a leg to its other
branch), the pose is reached only in another working mode, though it lies in the
reference one.  The other paths tried here move one task coordinate at a time,
in each order (every order for up to three coordinates; the cyclic orders and
their reverses for more): the first that ends in the reference mode, regular
and within the joint limits, is the pose's solution.  A pose no such path
reaches in the reference mode stays ``mode-change``.  A pose the straight path
does not reach at all (Newton fails) is not tried: most such poses lie outside
the workspace, where every path fails, at a dozen continuations each.
"""

from __future__ import annotations

from collections.abc import Callable
from itertools import permutations
from typing import TYPE_CHECKING

import numpy as np

from .analysis import STATUS, DhjBatch, evaluate
from .solve import SolveResult, system

if TYPE_CHECKING:
    from .analysis import DhjSpec
    from .mechanism import Mechanism

OK, MODE_CHANGE = STATUS.index("ok"), STATUS.index("mode-change")


def coordinate_orders(f: int) -> list[tuple[int, ...]]:
    """The orders in which the task coordinates are moved: all of them for f <= 3, else the f cyclic orders
    and their reverses."""
    if f <= 3:
        return list(permutations(range(f)))
    cyclic = [tuple((k + i) % f for i in range(f)) for k in range(f)]
    return cyclic + [order[::-1] for order in cyclic]


def along_coordinates(
    mech: Mechanism, values: np.ndarray, order: tuple[int, ...], tol: float
) -> tuple[SolveResult, np.ndarray]:
    """Poses (n, f) reached from the reference by continuation moving the task coordinates one at a time in
    ``order`` (each leg a continuation from the last, :meth:`~pkm_dhj.solve.PoseSystem.continue_from`), and
    which of them every leg reached (a pose dragged on from a leg that did not converge could end on another
    branch with the same mode code)."""
    sys = system(mech, "inverse")
    n = values.shape[0]
    at = np.repeat(sys.reference_values(), n, axis=0)
    result: SolveResult | None = None
    state = sys.reference_state(n)
    reached = np.ones(n, bool)
    for k in order:
        if np.array_equal(at[:, k], values[:, k]):  # (this coordinate is at the pose's already)
            continue
        target = at.copy()
        target[:, k] = values[:, k]
        result = sys.continue_from(state, at, target, tol)
        reached &= result.converged
        state, at = result.state, target
    if result is None:
        result = sys.solve(state, tol=tol)
        reached &= result.converged
    return result, reached


def reach_in_reference_mode(
    mech: Mechanism, spec: DhjSpec, values: np.ndarray, tol: float, mode: int, check_limits: bool = True
) -> tuple[SolveResult, DhjBatch, np.ndarray]:
    """The poses (n, f) reached along the coordinate paths (:func:`coordinate_orders`) ok in the reference mode
    ``mode`` (within the joint limits where ``check_limits``): their solutions, J_pa batch (want_J_pa False)
    and which poses were reached (the others' entries are those of the last path tried, not to be used)."""
    n = values.shape[0]
    found = np.zeros(n, bool)
    best: SolveResult | None = None
    batch: DhjBatch | None = None
    for order in coordinate_orders(mech.f):
        idx = np.flatnonzero(~found)
        if not idx.size:
            break
        trial, reached = along_coordinates(mech, values[idx], order, tol)
        tried = evaluate(mech, spec, trial, want_J_pa=False, check_limits=check_limits, reference_mode=mode)
        if best is None or batch is None:  # (the first order sets every pose's entries)
            best, batch = trial, tried
        else:
            best.put(idx, trial)
            batch.put(idx, tried)
        found[idx[(tried.code == OK) & reached]] = True
    assert best is not None and batch is not None
    return best, batch, found


def retry_mode_changes(
    mech: Mechanism, spec: DhjSpec, values_of: Callable[[np.ndarray], np.ndarray], tol: float, mode: int | None,
    code: np.ndarray, check_limits: bool = True,
) -> tuple[np.ndarray, SolveResult, DhjBatch] | None:  # fmt: skip
    """Of the poses whose ``code`` is ``mode-change``, those the coordinate paths reach ok in the reference
    mode: (their indices, their solutions, their batch), or None where there are none (or no reference mode to
    check).  ``values_of``: the task coordinates (k, f) of poses given by index."""
    idx = np.flatnonzero(code == MODE_CHANGE)
    if mode is None or mode < 0 or not idx.size:
        return None
    solved, batch, found = reach_in_reference_mode(mech, spec, values_of(idx), tol, mode, check_limits)
    if not found.any():
        return None
    keep = np.flatnonzero(found)
    return idx[keep], solved.take(keep), _batch_take(batch, keep)


def _batch_take(batch: DhjBatch, keep: np.ndarray) -> DhjBatch:
    """The rows ``keep`` of a batch (its reasons are those of flagged poses: none of the rows kept, all ok)."""
    return DhjBatch(
        batch.J_pa[keep],
        batch.singular_values[keep],
        batch.kappa[keep],
        batch.code[keep],
        {},
        None,
        None if batch.mode is None else batch.mode[keep],
    )


__all__ = ["along_coordinates", "coordinate_orders", "reach_in_reference_mode", "retry_mode_changes"]
