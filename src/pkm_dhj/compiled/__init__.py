"""The compiled hot path (numba): pose solving and J_pa per pose, with the numpy path as reference and fallback.

What is compiled, one pose at a time in a loop over the batch:

* pose solving in the inverse and forward modes of every model the loader
  accepts (any tree of revolute and prismatic joints, a floating or a tree
  platform, the seven closure types, every orientation convention): tree
  forward kinematics, closure residuals and their Jacobians, the damped
  Gauss-Newton steps (square, normal-equation and minimum-norm steps) and
  continuation from the reference configuration;
* J_pa where J comes from the limbs' screw systems (``derivation="limbs"``,
  every model of serial limbs): tree screws, closure wrenches, the reciprocal
  bases of eq. 8, eq. 12 or eq. 14, the singular values, kappa, the status
  (limb, constraint, actuation and point-row singularities) and the working
  mode of each pose (:mod:`~pkm_dhj.compiled.dexterity`);
* J_pa where J comes from the loop equations (``derivation="graph"``: the
  Delta and every other mechanism that is not made of serial limbs), with the
  same statuses and modes (:mod:`~pkm_dhj.compiled.loops`).

Decoupled pose systems (the inverse mode of a 6-UPS: one small block of
equations and joints per limb) are solved block by block.  Newton runs pose by
pose, in one pose's scratch, every decision (convergence, chord steps) the
pose's own.  A sweep's warm-started batches run on arrays from
kernel to kernel, without the result objects of the numpy path
(:mod:`pkm_dhj.compiled.sweeps`).

What stays on numpy: the velocity-mode solves of the loader, ``keep_jacobian``
evaluations (the bases of every limb, for study), and everything when numba is
missing or the environment variable ``PKM_DHJ_COMPILED=0`` is set (or
:func:`set_enabled` ``(False)`` is called).  Both paths give the same values
(kappa, J_pa, statuses and modes) to rounding; ``tests/test_compiled.py`` and
``tests/test_compiled_graph.py`` hold them to 1e-12.

The kernels are compiled once per installation and cached on disk (numba's
``cache=True``, in the package's ``__pycache__``), so later sessions only load
them.  :func:`warm` (``pkm-dhj compile``) compiles them ahead of use; a process
about to use kernels that are not cached yet compiles them all first, with a
one-line notice on stderr (:mod:`pkm_dhj.compiled.warmup`).
"""

from __future__ import annotations

import os
import sys
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

import numpy as np

from ..memo import per_object

if TYPE_CHECKING:
    from collections.abc import Iterator

    from ..analysis import DhjBatch, DhjSpec
    from ..mechanism import Mechanism
    from ..poses import PoseState, SolveResult
    from ..solve import PoseSystem

ENVIRONMENT_VARIABLE = "PKM_DHJ_COMPILED"
_forced: bool | None = None
_available: bool | None = None
_checked = False  # whether this process has made sure the kernels are compiled


def available() -> bool:
    """Whether numba can be imported (the compiled path can run at all)."""
    global _available
    if _available is None:
        try:
            import numba  # noqa: F401
        except ImportError:
            _available = False
        else:
            _available = True
    return _available


def enabled() -> bool:
    """Whether the compiled path is used: numba is there, and neither :func:`set_enabled` nor
    ``PKM_DHJ_COMPILED=0`` (also ``false``, ``no``, ``off``) turned it off."""
    if _forced is not None:
        return _forced and available()
    flag = os.environ.get(ENVIRONMENT_VARIABLE, "1").strip().lower()
    return flag not in ("0", "false", "no", "off") and available()


def warm(notice: bool = True) -> float:
    """Compile every kernel (or load it from the disk cache); returns the seconds taken.

    With ``notice``, a compilation is announced on stderr, and its time
    reported (see :mod:`pkm_dhj.compiled.warmup`).
    """
    global _checked
    _checked = True
    from .warmup import warm as run

    return run(sys.stderr if notice else None)


def _ensure_compiled() -> None:
    """Before the first kernel call of a process: compile every kernel, with a notice, unless they are cached."""
    global _checked
    if _checked:
        return
    _checked = True
    from .warmup import ready, warm

    if not ready():
        warm(sys.stderr)


def set_enabled(flag: bool | None) -> None:
    """Turn the compiled path on or off for this process; None: follow ``PKM_DHJ_COMPILED`` again."""
    global _forced
    _forced = flag


@contextmanager
def disabled() -> Iterator[None]:
    """Run a block on the numpy path."""
    global _forced
    before = _forced
    _forced = False
    try:
        yield
    finally:
        _forced = before


# ----- pose solving -----------------------------------------------------------------------------


def _system_cache(sys: PoseSystem) -> dict[str, Any] | None:
    """The compiled tables and constants of a pose system, or None when the kernels do not cover it."""
    if not enabled() or sys.mode not in ("inverse", "forward") or not sys.mech.loaded:
        return None
    _ensure_compiled()
    cache = per_object(sys)
    if "tables" not in cache:
        from ..kinematics import Placements
        from ..poses import SolveResult
        from .tables import solver_tables

        cache["tables"] = solver_tables(sys)
        cache["names"] = np.array(sys.equation_names + ["-"], dtype=object)
        # constants of every call: the placements' shape, the tolerance of the intermediate continuation steps
        cache["njoints"] = sys.kin.njoints
        cache["step tol"] = 1e-6 * max(1.0, sys.mech.length_scale)
        cache["classes"] = Placements, SolveResult  # (no import statements per call)
    return cache


def _float64(a: np.ndarray) -> np.ndarray:
    """``a`` as the kernels take it: C-contiguous, writeable float64 (one compiled specialization per kernel)."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    return a if a.flags.writeable else a.copy()


def _arrays(state: PoseState) -> tuple[np.ndarray, ...]:
    return (_float64(state.theta), _float64(state.R), _float64(state.p), _float64(state.angles))


def _write_back(state: PoseState, arrays: tuple[np.ndarray, ...]) -> None:
    theta, R, p, angles = arrays
    if state.theta is not theta:
        state.theta[...] = theta
    if state.R is not R:
        state.R[...] = R
    if state.p is not p:
        state.p[...] = p
    if state.angles is not angles:
        state.angles[...] = angles


def _result(sys: PoseSystem, cache: dict[str, Any], state: PoseState, out: tuple, iterations: int) -> SolveResult:
    Placements, SolveResult = cache["classes"]
    fkR, fkp, fkax, residual, worst, done, flipped = out
    violation = sys.limit_violations(state.theta)
    names = cache["names"]
    n = len(residual)
    if n == 1 and sys.n_equations:  # one pose: the selection below (a new object array) without its array calls
        finite = -np.inf < residual[0] < np.inf  # (isfinite)
        worst_names = np.array([names[int(worst[0]) if finite else len(names) - 1]], object)
    else:
        worst_names = (
            names[np.where(np.isfinite(residual), worst, len(names) - 1)] if sys.n_equations else names[[-1] * n]
        )
    return SolveResult(state, residual, worst_names, done, iterations, Placements(fkR, fkp, fkax), violation, flipped)


def _outputs(cache: dict[str, Any], n: int) -> tuple:
    J = cache["njoints"]
    return (
        np.empty((n, J, 3, 3)),
        np.empty((n, J, 3)),
        np.empty((n, J, 3)),
        np.empty(n),
        np.empty(n, np.int64),
        np.empty(n, np.bool_),
        np.empty(n, np.bool_),
    )


def solve(
    sys: PoseSystem, state: PoseState, max_iter: int, tol: float, stall_tol: float, refine: float
) -> SolveResult | None:
    """``PoseSystem.solve`` on the compiled path; None where it does not apply (the caller runs numpy)."""
    cache = _system_cache(sys)
    if cache is None:
        return None
    from .pose import newton

    arrays = _arrays(state)
    out = _outputs(cache, state.theta.shape[0])
    iterations = newton(cache["tables"], arrays, float(tol), float(stall_tol), float(refine), int(max_iter), out)
    _write_back(state, arrays)
    return _result(sys, cache, state, out, int(iterations))


def continue_from(
    sys: PoseSystem,
    state: PoseState,
    start: np.ndarray,
    delta: np.ndarray,
    steps: int,
    tol: float | None,
    copy: bool = True,
) -> SolveResult | None:
    """``PoseSystem._continue_in_steps`` on the compiled path: continuation from targets ``start`` by ``delta``
    in ``steps`` equal steps; None where it does not apply.

    ``copy=False``: ``state`` is the caller's own fresh copy, solved in place (no second copy).
    """
    cache = _system_cache(sys)
    if cache is None:
        return None
    from ..solve import REFINE
    from .pose import continuation

    if copy:
        state = state.take(slice(None))
    arrays = _arrays(state)
    out = _outputs(cache, state.theta.shape[0])
    iterations = continuation(
        cache["tables"],
        arrays,
        _float64(start),
        _float64(delta),
        int(steps),
        float(sys.tol if tol is None else tol),
        cache["step tol"],
        float(sys.stall_tol),
        REFINE,
        np.zeros(0, np.int8),
        out,
    )
    _write_back(state, arrays)
    return _result(sys, cache, state, out, int(iterations))


# ----- J_pa -------------------------------------------------------------------------------------

LIMB_DEPENDENT = "the joint screws of limb '{}' are dependent"  # as pkm_dhj.jacobian.generalized_jacobian


def evaluate(
    mech: Mechanism,
    spec: DhjSpec,
    solved: SolveResult,
    code: np.ndarray,
    reasons: dict[int, str],
    want_J_pa: bool,
    derivation: str | None,
    reference_mode: int | None,
) -> DhjBatch | None:
    """The rest of :func:`pkm_dhj.analysis.evaluate` (after the unreachable and joint-limit flags in ``code``)
    on the compiled path; None where it does not apply (numba off; a derivation the numpy path refuses)."""
    fk, state = solved.placements, solved.state
    before = code.copy()
    outputs = evaluate_arrays(
        mech,
        spec,
        (_float64(fk.R), _float64(fk.p), _float64(fk.axis)),
        (_float64(state.R), _float64(state.p), _float64(state.angles)),
        code,
        want_J_pa,
        derivation,
        reference_mode,
    )
    if outputs is None:
        return None
    J_pa, sv, kappa, mode, which = outputs
    from .. import analysis

    changed = np.flatnonzero(code != before)
    if (derivation or mech.topology) == "graph":
        from .loops import reasons as graph_reasons

        messages = graph_reasons()
        for k in changed:
            reasons[int(k)] = messages[which[k]]
        return analysis.DhjBatch(J_pa, sv, kappa, code, reasons, None, mode)
    status = analysis.STATUS
    for k in changed:
        name = status[code[k]]
        if name == "singular-limb":
            reasons[int(k)] = LIMB_DEPENDENT.format(mech.limbs[which[k]].name)
        elif name == "singular-actuation":
            reasons[int(k)] = analysis.ACTUATION_LOST if which[k] == 0 else analysis.EQ14_SINGULAR
        else:
            reasons[int(k)] = {
                "singular-constraint": analysis.CONSTRAINT_LOST,
                "singular-points": analysis.POINTS_SINGULAR,
                "mode-change": analysis.MODE_CHANGE,
            }[name]
    return analysis.DhjBatch(J_pa, sv, kappa, code, reasons, None, mode)


def evaluate_arrays(
    mech: Mechanism,
    spec: DhjSpec,
    fk: tuple[np.ndarray, np.ndarray, np.ndarray],
    state: tuple[np.ndarray, np.ndarray, np.ndarray],
    code: np.ndarray,
    want_J_pa: bool,
    derivation: str | None = None,
    reference_mode: int | None = None,
    outputs: tuple[np.ndarray, ...] | None = None,
) -> tuple[np.ndarray, ...] | None:
    """The evaluation kernel of solved poses given as arrays; None where it does not apply (as :func:`evaluate`).

    ``fk``: the joint placements (R, p, axis), ``state``: the platform poses (R, p, angles), all
    C-contiguous float64; ``code`` (n,) int8: the statuses so far (0: to evaluate), updated in place.
    Returns J_pa, the singular values, kappa, the mode code and ``which`` (what a flag refers to: a limb,
    a reason index), without naming the reasons: ``outputs`` where given (as :func:`evaluation_outputs` makes
    them), else new arrays.
    """
    if not enabled() or not mech.loaded:
        return None
    if outputs is None:
        outputs = evaluation_outputs(len(code), mech.f)
    ref = -1 if reference_mode is None else int(reference_mode)
    if (derivation or mech.topology) == "graph":  # J from the loop equations: every mechanism
        _ensure_compiled()
        from .loops import evaluate_graph, graph_tables

        vt, lt = graph_tables(mech, spec)
        evaluate_graph(vt, lt, fk, state, code, outputs, bool(want_J_pa), ref)
        return outputs
    if mech.topology != "limbs" or (derivation or mech.topology) != "limbs":
        return None  # derivation="limbs" of a graph model, or an unknown one: the numpy path raises
    _ensure_compiled()
    tables = _limb_tables(mech, spec)
    if spec.method == "eq14" and tables.f + tables.n_constraint_rows != 6:
        return None  # the numpy path says why eq. 14 does not apply
    from .dexterity import evaluate_limbs

    evaluate_limbs(tables, fk, state, code, outputs, bool(want_J_pa), ref)
    return outputs


def warm_batches(sweeper: Any, jump_limit: float) -> Any:
    """The compiled warm-started batches of a ``workspace._Sweeper`` (:mod:`pkm_dhj.compiled.sweeps`), or None
    where they do not apply."""
    if not enabled():
        return None
    from .sweeps import warm_batches as make

    return make(sweeper, jump_limit)


def evaluation_outputs(n: int, f: int) -> tuple[np.ndarray, ...]:
    """The output arrays of an evaluation kernel for n poses: J_pa, singular values and kappa (NaN), the mode
    (-1) and ``which`` (0)."""
    return (
        np.full((n, f, f), np.nan),
        np.full((n, f), np.nan),
        np.full(n, np.nan),
        np.full(n, -1, np.int64),
        np.zeros(n, np.int64),
    )


def _limb_tables(mech: Mechanism, spec: DhjSpec) -> Any:
    """The limb tables of a mechanism for a spec, built once (the spec last used is found without hashing it)."""
    cache = per_object(mech)
    last = cache.get("limb tables, last")
    if last is not None and last[0] is spec:
        return last[1]
    key = ("limb tables", spec)
    if key not in cache:
        from .tables import limb_tables

        cache[key] = limb_tables(mech, spec)
    cache["limb tables, last"] = (spec, cache[key])
    return cache[key]


__all__ = ["ENVIRONMENT_VARIABLE", "available", "disabled", "enabled", "set_enabled", "warm"]
