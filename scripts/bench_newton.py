"""Benchmark: what the sweep's Newton refinements cost and save, on one core, in one process.

Four variants of the same sweep, each the best of ``--repeat`` runs, taken in
turn ``--rounds`` times (so that a drift of the machine hits them alike):

* ``refine``: Newton goes on below the accepted residual while it halves it,
  to ``solve.REFINE`` times it (the default), or stops at the first residual
  below the tolerance (``REFINE = 1``, the rule before);
* ``carry``: each cell starts from its prediction moved by its neighbours' prediction
  errors (the two cells before it on its grid line, extrapolated; a line's first cell
  the previous line's first: the default), or from its prediction.

The grids are those of ``scripts/bench_sweep.py`` (Fig. 4 of the 3-RPS, the
Stewart's and the Delta's).  Compiled path only (the numpy path carries no
errors).

    python scripts/bench_newton.py               # 3-RPS, Stewart, Delta
    python scripts/bench_newton.py 3rps --rounds 5
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))


def variants(mech, grid, repeat: int, rounds: int) -> dict[tuple[bool, bool], float]:
    """Best sweep time [s] of each (refine, carry) variant."""
    from pkm_dhj.compiled import sweeps
    from pkm_dhj.solve import REFINE
    from pkm_dhj.workspace import _Sweeper, sweep

    solve_cells = _Sweeper.solve_cells

    def without_carry(self, cells, start, cold=None, lines=(1, 1)):
        return solve_cells(self, cells, start, cold, (1, 1))

    best: dict[tuple[bool, bool], float] = {}
    try:
        for _ in range(rounds):
            for refine in (True, False):
                for carry in (True, False):
                    sweeps.REFINE = REFINE if refine else 1.0  # (what the sweep batches pass to the kernel)
                    _Sweeper.solve_cells = solve_cells if carry else without_carry  # type: ignore[method-assign]
                    sweep(mech, grid, progress=False)  # (warm-up at full size)
                    for _ in range(repeat):
                        t0 = time.perf_counter()
                        sweep(mech, grid, progress=False)
                        elapsed = time.perf_counter() - t0
                        best[refine, carry] = min(best.get((refine, carry), elapsed), elapsed)
    finally:
        sweeps.REFINE = REFINE
        _Sweeper.solve_cells = solve_cells  # type: ignore[method-assign]
    return best


def main(argv=None) -> int:
    from bench_sweep import DELTA, GRID, STEWART, pin_to_one_core

    import pkm_dhj
    from pkm_dhj import compiled

    grids = {"3rps": GRID, "stewart": STEWART, "delta": DELTA}
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("models", nargs="*", help=f"of {' '.join(grids)} (default: all)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args(argv)
    unknown = [m for m in args.models if m not in grids]
    if unknown:
        parser.error(f"unknown models {unknown}; choose from {' '.join(grids)}")
    print(pin_to_one_core())
    if not compiled.enabled():
        print("the compiled path is off: nothing to measure")
        return 1
    print("| model | refined, carried | refined only | carried only | neither |")
    print("| --- | --- | --- | --- | --- |")
    for name in args.models or list(grids):
        mech = pkm_dhj.load(ROOT / "models" / f"{name}.urdf")
        best = variants(mech, grids[name], args.repeat, args.rounds)
        cells = [f"{best[key] * 1e3:.1f} ms" for key in ((True, True), (True, False), (False, True), (False, False))]
        print(f"| {name} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
