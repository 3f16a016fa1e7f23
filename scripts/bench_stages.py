"""Benchmark: where a sweep's time goes, stage by stage, on one core (compiled path).

Each kernel call a warm-started sweep makes (``compiled.sweeps``: the continuation
that solves a batch, the evaluation of J_pa, the extrapolation of the next slice,
the mode and jump checks, the stores) is timed around the call, and what is left of
the sweep's wall time is the Python around the batches.  The sweep is run
``--repeat`` times after a warm-up; the fastest run is shown, per pose.

    python scripts/bench_stages.py                 # 3-RPS Fig. 4 grid, Stewart, Delta
    python scripts/bench_stages.py stewart --repeat 9
"""

from __future__ import annotations

import argparse
import collections
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))

GRIDS = {
    "3rps": ["z=536.4mm:736.4mm:21", "theta=0:40deg:41", "psi=0:360deg:73"],
    "stewart": [
        "x=-50mm:50mm:5",
        "y=-50mm:50mm:5",
        "z=580mm:660mm:5",
        "roll=-5deg:5deg:4",
        "pitch=-5deg:5deg:4",
        "yaw=-10deg:10deg:4",
    ],
    "delta": ["x=-100mm:100mm:21", "y=-100mm:100mm:21", "z=-520mm:-440mm:21"],
}
STAGES = ("continuation", "evaluate_arrays", "extrapolate_slices", "warm_checks", "store_cells", "walk")


def timed_stages(totals: collections.Counter) -> None:
    """Wrap the kernel calls of ``compiled.sweeps`` so that each adds its time to ``totals`` [s]."""
    from pkm_dhj.compiled import sweeps

    def wrap(name: str):
        call = getattr(sweeps, name)

        def timed(*args, **kwargs):
            start = time.perf_counter()
            try:
                return call(*args, **kwargs)
            finally:
                totals[name] += time.perf_counter() - start

        setattr(sweeps, name, timed)

    for name in STAGES:
        wrap(name)


def stages(model: str, repeat: int) -> tuple[float, dict[str, float], int]:
    """The fastest sweep's wall time [s], its stages' times [s] and its number of poses."""
    import pkm_dhj
    from pkm_dhj.workspace import sweep

    totals: collections.Counter = collections.Counter()
    timed_stages(totals)
    mech = pkm_dhj.load(ROOT / "models" / f"{model}.urdf")
    sweep(mech, GRIDS[model], progress=False)  # (warm-up: kernels loaded, caches filled)
    best: tuple[float, dict[str, float]] | None = None
    n = 0
    for _ in range(repeat):
        totals.clear()
        start = time.perf_counter()
        ds = sweep(mech, GRIDS[model], progress=False)
        elapsed = time.perf_counter() - start
        n = int(ds["kappa"].size)
        if best is None or elapsed < best[0]:
            best = (elapsed, dict(totals))
    assert best is not None
    return best[0], best[1], n


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("models", nargs="*", metavar="MODEL", help=f"among {', '.join(GRIDS)} (default: all)")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)
    from pkm_dhj import compiled

    if not compiled.enabled():
        print("the compiled path is off (numba missing or PKM_DHJ_COMPILED=0): nothing to time", file=sys.stderr)
        return 1
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    print(f"load average at the start: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print("| model | poses | sweep | " + " | ".join(STAGES) + " | Python around the batches |")
    print("| --- | --- | --- | " + " | ".join("---" for _ in STAGES) + " | --- |")
    unknown = [m for m in args.models if m not in GRIDS]
    if unknown:
        parser.error(f"unknown models {unknown}; choose among {', '.join(GRIDS)}")
    for model in args.models or list(GRIDS):
        wall, times, n = stages(model, args.repeat)
        per = [times.get(name, 0.0) / n * 1e6 for name in STAGES]
        rest = (wall - sum(times.values())) / n * 1e6
        cells = " | ".join(f"{t:.2f} us" for t in per)
        print(f"| {model} | {n} | {wall / n * 1e6:.2f} us | {cells} | {rest:.2f} us |")
    print(f"load average at the end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
