"""Design optimisation: a figure of merit over continuous design ranges, by differential evolution.

scipy's :func:`~scipy.optimize.differential_evolution` proposes a population
of designs per generation; the whole population is evaluated at once on the
engine (its ``workers=`` map-like is :class:`_Evaluator`, which runs every
task of every design of the population through :func:`pkm_dhj.study.run`),
so a Dask cluster evaluates the designs in parallel.  Each design's merits
are remembered, so a design proposed twice is computed once.

Objectives (all minimised internally):

* ``gci``: maximise the GCI over all cells of the workspace grid (a cell that
  is not ok counts 1/kappa = 0, see :mod:`pkm_dhj.study`);
* ``worst``: minimise the worst kappa; ``mean``: minimise the mean kappa.
  Both are over a workspace that must be whole: a design with cells that are
  not ok ranks below every design without, by its share of such cells
  (value ``FAILED * (2 - ok_share)``).

The final population is not polished (no gradient steps: the merits are
maxima and means over a grid, not smooth functions of the design).
"""

from __future__ import annotations

import math
import numbers
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import OptionError
from .study import MERITS, MemorySink, Study, design_text, merits, run

OBJECTIVES = ("gci", "worst", "mean")
FAILED = 1e6  # objective value of a design that leaves part of the workspace not ok (worst, mean)
MAX_SEED = 2**32 - 1  # the largest seed differential evolution takes (numpy's RandomState)


def check_search(seed, tol) -> None:
    """Refuse a seed differential evolution would not take (a whole number from 0 to 2**32 - 1, or None, or a
    numpy Generator or RandomState) and a tolerance that is not a positive finite number.

    Raises:
        OptionError: naming the value.
    """
    if seed is not None and not isinstance(seed, (np.random.Generator, np.random.RandomState)):
        if (
            isinstance(seed, (bool, np.bool_))
            or not isinstance(seed, numbers.Integral)
            or not 0 <= int(seed) <= MAX_SEED
        ):
            raise OptionError(f"the seed must be a whole number from 0 to {MAX_SEED} (or None), not {seed!r:.60}")
    if (
        isinstance(tol, (bool, np.bool_))
        or not isinstance(tol, numbers.Real)
        or not (math.isfinite(tol) and float(tol) > 0)
    ):
        raise OptionError(f"the tolerance (tol) must be a positive finite number, not {tol!r:.60}")


def objective_value(found: Mapping[str, float], objective: str) -> float:
    """The value minimised for one design's merits."""
    if objective == "gci":
        gci = found["gci"]
        return -gci if math.isfinite(gci) else 0.0
    if objective not in OBJECTIVES:
        raise OptionError(f"objective must be one of {', '.join(OBJECTIVES)}, not '{objective}'")
    share = found["ok_share"]
    value = found["worst_kappa" if objective == "worst" else "mean_kappa"]
    if not (share >= 1.0 and math.isfinite(value)):
        return FAILED * (2.0 - (share if math.isfinite(share) else 0.0))
    return value


@dataclass(frozen=True)
class Generation:
    """The best design after one generation."""

    number: int
    design: dict[str, float]
    value: float
    evaluations: int


@dataclass(frozen=True)
class Optimum:
    """The result of :func:`optimize`: the best design, its merits, the objective's value and the history."""

    design: dict[str, float]
    merits: dict[str, float]
    value: float
    objective: str
    evaluations: int
    history: list[Generation] = field(default_factory=list)
    message: str = ""

    @property
    def merit(self) -> float:
        """The objective's merit of the best design (GCI, worst or mean kappa), as reported."""
        return -self.value if self.objective == "gci" else self.value


class _Evaluator:
    """The merits of designs, computed a population at a time on the engine, and remembered."""

    def __init__(self, study: Study, engine, names: Sequence[str], objective: str):
        self.study, self.engine, self.names, self.objective = study, engine, list(names), objective
        self.found: dict[tuple[float, ...], dict[str, float]] = {}
        self.failed = 0

    def __call__(self, function, population) -> list[float]:
        """The map-like of differential evolution: evaluate the population, then ``function`` on each member."""
        members = [np.asarray(x, float) for x in population]
        self.evaluate([self.key(x) for x in members])
        return [function(x) for x in members]

    def key(self, x) -> tuple[float, ...]:
        return tuple(float(v) for v in np.asarray(x, float).ravel())

    def design(self, key: tuple[float, ...]) -> dict[str, float]:
        return dict(zip(self.names, key))

    def evaluate(self, keys: Sequence[tuple[float, ...]]) -> None:
        """Compute the merits of the designs not seen yet (all their tasks at once on the engine)."""
        missing = [k for k in dict.fromkeys(keys) if k not in self.found]
        if not missing:
            return
        designs = [self.design(k) for k in missing]
        sink = MemorySink(self.study, len(designs))
        run(self.study, designs, self.engine, sink, progress=False, on_error=self._warn)
        found = merits(sink.sums)
        for i, k in enumerate(missing):
            self.found[k] = {name: float(found[name][i]) for name in MERITS}

    def value(self, x) -> float:
        """The objective's value of one design (computed here if the map did not)."""
        key = self.key(x)
        self.evaluate([key])
        return objective_value(self.found[key], self.objective)

    def _warn(self, result, design) -> None:
        if result.block == 0:
            self.failed += 1
            if self.failed == 1:
                warnings.warn(
                    f"design {design_text(design)} does not load ({result.error}); designs that do not load "
                    "count as failing the whole workspace",
                    stacklevel=2,
                )


def optimize(
    study: Study,
    ranges: Sequence,
    engine,
    objective: str = "gci",
    maxiter: int = 30,
    popsize: int = 10,
    seed: int | None = 0,
    tol: float = 0.01,
    progress: bool | None = None,
) -> Optimum:
    """Optimise a merit over the design ranges (:class:`~pkm_dhj.study.DesignAxis` of two bounds each).

    Args:
        study: the study (model, fixed arguments, workspace grid, J_pa options; merits only).
        ranges: one axis ``(low, high)`` per design argument.
        engine: where the tasks run (:mod:`pkm_dhj.engine`).
        objective: ``"gci"``, ``"worst"`` or ``"mean"``.
        maxiter, popsize, seed, tol: those of :func:`scipy.optimize.differential_evolution` (a seed from 0 to
            2**32 - 1, a positive finite tol).
        progress: a progress bar over the generations (default: when stderr is a terminal).

    Raises:
        OptionError: an unknown objective, a seed or tol differential evolution would not take.
    """
    from scipy.optimize import differential_evolution

    from .workspace import _progress_bar

    if objective not in OBJECTIVES:
        raise OptionError(f"objective must be one of {', '.join(OBJECTIVES)}, not '{objective}'")
    check_search(seed, tol)
    names = [r.name for r in ranges]
    bounds = [(float(r.values[0]), float(r.values[-1])) for r in ranges]
    evaluator = _Evaluator(study, engine, names, objective)
    history: list[Generation] = []
    bar = _progress_bar(maxiter, progress, f"optimize {study.mech.name}")
    if bar is not None:
        bar.unit = "generation"

    def record(intermediate_result: Any) -> None:
        key = evaluator.key(intermediate_result.x)
        history.append(
            Generation(len(history) + 1, evaluator.design(key), float(intermediate_result.fun), len(evaluator.found))
        )
        if bar is not None:
            bar.update(1)

    try:
        result = differential_evolution(
            evaluator.value,
            bounds,
            workers=evaluator,
            updating="deferred",
            polish=False,
            seed=seed,
            maxiter=int(maxiter),
            popsize=int(popsize),
            tol=float(tol),
            callback=record,
            init="latinhypercube",
        )
    finally:
        if bar is not None:
            bar.close()
    key = evaluator.key(result.x)
    return Optimum(
        evaluator.design(key),
        evaluator.found[key],
        float(result.fun),
        objective,
        len(evaluator.found),
        history,
        str(result.message),
    )


__all__ = ["FAILED", "MAX_SEED", "OBJECTIVES", "check_search", "Generation", "Optimum", "objective_value", "optimize"]
