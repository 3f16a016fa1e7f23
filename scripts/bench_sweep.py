"""Benchmark: the generic URDF pipeline against the paper's closed form, on one core.

(a) ``pkm_dhj.workspace.sweep`` on the 3-RPS model (URDF + closures, pose
    solving included) over the Fig. 4 grid: z 536.4..736.4 mm (21), theta
    0..40 deg (41), psi 0..360 deg (73) = 62,853 poses;
(b) ``pkm_dhj.paper.rps_dhj``, the hand-written vectorised closed form of the
    same mechanism (eqs. 12 and 17-19), on the same poses.

It checks that both give the same kappa, prints both times (best of
``--repeat`` runs after a warm-up) and their ratio, then the peak memory of a
sweep of 10^6 poses, run in a child process::

    python scripts/bench_sweep.py               # all of it
    python scripts/bench_sweep.py --no-million  # skip the 10^6-pose sweep
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
GRID = ["z=536.4mm:736.4mm:21", "theta=0:40deg:41", "psi=0:360deg:73"]
MILLION = ["z=536.4mm:736.4mm:40", "theta=0:40deg:100", "psi=0:360deg:250"]


def pin_to_one_core() -> str:
    if hasattr(os, "sched_setaffinity"):
        core = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {core})
        return f"pinned to core {core}"
    return "not pinned (no sched_setaffinity)"


def best_time(fn, repeat: int):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), times, out


def peak_rss_mib() -> float:
    """Peak resident memory of this process [MiB] (VmHWM; unlike ru_maxrss it restarts at exec)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def million(args) -> None:
    """Child process: sweep 10^6 poses and report the peak resident memory."""
    import pkm_dhj
    from pkm_dhj.workspace import sweep

    mech = pkm_dhj.load(ROOT / "models" / "3rps.urdf")
    base = peak_rss_mib()
    t0 = time.perf_counter()
    ds = sweep(mech, MILLION, progress=False)
    elapsed = time.perf_counter() - t0
    peak = peak_rss_mib()
    ok = int((ds["status"].values == 0).sum())
    print(
        f"{ds['kappa'].size} poses in {elapsed:.1f} s ({ok} ok); peak RSS {peak:.0f} MiB "
        f"(after imports and model loading: {base:.0f} MiB; the result dataset itself: "
        f"{ds.nbytes / 2**20:.0f} MiB)"
    )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--no-million", action="store_true", help="skip the 10^6-pose memory measurement")
    parser.add_argument("--million-child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    print(pin_to_one_core())
    if args.million_child:
        million(args)
        return 0

    import pkm_dhj
    from pkm_dhj import paper
    from pkm_dhj.workspace import sweep

    mech = pkm_dhj.load(ROOT / "models" / "3rps.urdf")
    sweep(mech, ["z=0.6:0.65:2", "theta=0:0.1:2", "psi=0:1:2"])  # warm-up (caches, first calls)

    t_generic, runs_generic, ds = best_time(lambda: sweep(mech, GRID, progress=False), args.repeat)
    Z, T, P = np.meshgrid(ds["z"].values, ds["theta"].values, ds["psi"].values, indexing="ij")
    z, theta, psi = Z.ravel(), T.ravel(), P.ravel()
    paper.rps_dhj(z[:10], theta[:10], psi[:10])  # warm-up
    t_closed, runs_closed, (_, kappa_closed) = best_time(lambda: paper.rps_dhj(z, theta, psi), args.repeat)

    kappa = ds["kappa"].values.ravel()
    ok = ds["status"].values.ravel() == 0
    rel = float(np.max(np.abs(kappa[ok] - kappa_closed[ok]) / kappa_closed[ok]))
    print(f"poses: {kappa.size} ({int(ok.sum())} ok)")
    print(f"(a) generic URDF pipeline : {t_generic:.3f} s  (runs {', '.join(f'{t:.3f}' for t in runs_generic)})")
    print(f"(b) closed form (paper)   : {t_closed:.3f} s  (runs {', '.join(f'{t:.3f}' for t in runs_closed)})")
    print(f"agreement: max relative difference of kappa {rel:.2e}")
    print(f"ratio generic / closed form: {t_generic / t_closed:.2f}")
    if rel > 1e-9 or not ok.all():
        print("FAIL: the two pipelines disagree", file=sys.stderr)
        return 1
    if not args.no_million:
        print("10^6-pose sweep (child process):", flush=True)
        subprocess.run([sys.executable, __file__, "--million-child"], check=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
