"""Benchmark: the generic URDF pipeline against closed forms and against itself, on one core.

Every row is a ratio against a yardstick measured in the same run (best of
``--repeat`` runs after a warm-up), with the agreement of the compiled path
(numba, :mod:`pkm_dhj.compiled`) and the numpy path (max difference of kappa):

* Fig. 4 grid of the 3-RPS (z 536.4..736.4 mm x theta 0..40 deg x psi
  0..360 deg, 62,853 poses, pose solving included) against a hand-vectorised
  closed form (pose, eq. 17, eq. 12, Gram eigenvalues) and the paper's
  ``pkm_dhj.paper.rps_dhj``;
* one pose, ``solve_pose(...).dexterity()``: cold (continuation from q = 0), warm
  (from a nearby pose) and ``.dexterity()`` alone, at random poses of the Fig. 4
  workspace, median time against a scalar per-pose closed form in Python;
* the 3-RPS written CAD-style (``scripts/cad_3rps.py``: every link frame turned,
  sockets offset) against the bundled file, on the Fig. 4 grid;
* the Stewart platform and the Delta (loop equations), per pose, against the 3-RPS;
* the first call of a session (kernels loaded from the on-disk cache) and, with
  ``--compile``, a compilation from scratch; the peak memory of a 10^6-pose sweep.

    python scripts/bench_sweep.py               # all of it
    python scripts/bench_sweep.py --no-million  # skip the 10^6-pose sweep
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
GRID = ["z=536.4mm:736.4mm:21", "theta=0:40deg:41", "psi=0:360deg:73"]
MILLION = ["z=536.4mm:736.4mm:40", "theta=0:40deg:100", "psi=0:360deg:250"]
STEWART = ["x=-50mm:50mm:5", "y=-50mm:50mm:5", "z=580mm:660mm:5", "roll=-5deg:5deg:4", "pitch=-5deg:5deg:4"]
STEWART += ["yaw=-10deg:10deg:4"]
DELTA = ["x=-100mm:100mm:21", "y=-100mm:100mm:21", "z=-520mm:-440mm:21"]
A, B = 0.250, 0.125  # 3-RPS platform and base joint circle radii [m]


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
    return min(times), out


def median_time(fn, items) -> tuple[float, list]:
    times, outs = [], []
    for item in items:
        t0 = time.perf_counter()
        outs.append(fn(item))
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), outs


def peak_rss_mib() -> float:
    """Peak resident memory of this process [MiB] (VmHWM; unlike ru_maxrss it restarts at exec)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


# ----- closed forms of the 3-RPS (sec. IV.A of the paper, eqs. 12, 15-19) -------------------------

BETA = 11.0 * np.pi / 6.0 - np.arange(3) * 2.0 * np.pi / 3.0
RADIAL = np.stack([np.cos(BETA), np.sin(BETA), np.zeros(3)], axis=-1)  # unit, (3 limbs, 3)
TANGENT = np.stack([-np.sin(BETA), np.cos(BETA), np.zeros(3)], axis=-1)
E_Z = np.array([0.0, 0.0, 1.0])
J_PA0 = np.concatenate([np.broadcast_to(E_Z, (3, 3)), np.cross(A * RADIAL, E_Z)], axis=1)  # rows $i,20


def closed_form_vectorised(z: np.ndarray, theta: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """kappa(J_pa) of the 3-RPS at N poses: matrix products and the eigenvalues of J_pa^-T J_pa^-1."""
    n = z.shape[0]
    cps, sps, cth, sth = np.cos(psi), np.sin(psi), np.cos(theta), np.sin(theta)
    cph, sph = cps, -sps  # phi = -psi
    R = np.empty((n, 3, 3))
    R[:, 0, 0] = cps * cph - sps * cth * sph
    R[:, 0, 1] = -cps * sph - sps * cth * cph
    R[:, 0, 2] = sps * sth
    R[:, 1, 0] = sps * cph + cps * cth * sph
    R[:, 1, 1] = -sps * sph + cps * cth * cph
    R[:, 1, 2] = -cps * sth
    R[:, 2, 0] = sth * sph
    R[:, 2, 1] = sth * cph
    R[:, 2, 2] = cth
    half = 0.5 * A * (1.0 - cth)
    r = np.stack([-half * np.sin(2 * psi), -half * np.cos(2 * psi), z], axis=-1)
    a = A * RADIAL @ np.swapaxes(R, 1, 2)  # a_i = R a_i0, (N, 3, 3)
    leg = r[:, None, :] + a - B * RADIAL
    q = np.sqrt(np.einsum("nij,nij->ni", leg, leg))
    s2 = leg / q[..., None]
    J = np.empty((n, 6, 6))
    J[:, :3, :3] = s2
    J[:, :3, 3:] = np.cross(a, s2)
    J[:, 3:, :3] = TANGENT / q[..., None]
    J[:, 3:, 3:] = np.cross(a, TANGENT) / q[..., None]
    rhs = np.zeros((n, 6, 3))
    rhs[:, [0, 1, 2], [0, 1, 2]] = 1.0
    G = np.linalg.solve(J, rhs)  # J^-1 [I; 0] = (J^T J)^-1 J_a^T
    rows = np.concatenate([J_PA0[:, :3] @ np.swapaxes(R, 1, 2), J_PA0[:, 3:] @ np.swapaxes(R, 1, 2)], axis=2)
    M = rows @ G  # J_pa^-1
    eig = np.linalg.eigvalsh(np.swapaxes(M, 1, 2) @ M)
    return np.sqrt(eig[:, 2] / eig[:, 0])


def closed_form_scalar(z: float, theta: float, psi: float) -> float:
    """The same closed form for one pose, scalar Python with 6 x 6 numpy algebra."""
    return float(closed_form_vectorised(np.array([z]), np.array([theta]), np.array([psi]))[0])


# ----- measurements -----------------------------------------------------------------------------


def sweep_both(mech, grid, repeat: int):
    """Best time of a compiled sweep, and the largest difference of kappa to the numpy path."""
    from pkm_dhj import compiled
    from pkm_dhj.workspace import sweep

    sweep(mech, grid, progress=False)  # warm-up at full size (the first large sweep of a process pays page faults)
    t, ds = best_time(lambda: sweep(mech, grid, progress=False), repeat)
    with compiled.disabled():
        t_numpy, ref = best_time(lambda: sweep(mech, grid, progress=False), 1)
    same = bool(np.array_equal(ds["status"].values, ref["status"].values))
    k, k_ref = ds["kappa"].values, ref["kappa"].values
    diff = float(np.nanmax(np.abs(k - k_ref))) if np.isfinite(k).any() else 0.0
    return t, ds, t_numpy, diff, same


def alternating(mech_a, mech_b, grid, repeat: int, best_a: float) -> tuple[float, float]:
    """Best sweep times of two mechanisms run one after the other in turn (so that neither gains from the order)."""
    from pkm_dhj.workspace import sweep

    best_b = np.inf
    for _ in range(repeat):
        best_b = min(best_b, best_time(lambda: sweep(mech_b, grid, progress=False), 1)[0])
        best_a = min(best_a, best_time(lambda: sweep(mech_a, grid, progress=False), 1)[0])
    return best_a, best_b


def row(name: str, value: str, yardstick: str, ratio: float, goal: str, agreement: str) -> None:
    print(f"| {name} | {value} | {yardstick} | {ratio:.2f} | {goal} | {agreement} |", flush=True)


def single_poses(mech, repeat_poses: int = 200):
    """Median times [s] of cold, warm and dexterity-only single poses, the scalar closed form, agreement."""
    import pkm_dhj
    from pkm_dhj import compiled

    rng = np.random.default_rng(2011)
    poses = np.column_stack(
        [rng.uniform(0.5364, 0.7364, repeat_poses), rng.uniform(0, np.radians(40), repeat_poses)]
        + [rng.uniform(0, 2 * np.pi, repeat_poses)]
    )
    tasks = [dict(z=z, theta=th, psi=ps) for z, th, ps in poses]
    pkm_dhj.solve_pose(mech, **tasks[0]).dexterity()  # warm-up
    t_cold, cold = median_time(lambda task: pkm_dhj.solve_pose(mech, **task).dexterity(), tasks)
    confs = [pkm_dhj.solve_pose(mech, **task) for task in tasks]
    nearby = [(conf, {k: v + 1e-3 for k, v in task.items()}) for conf, task in zip(confs, tasks)]
    t_warm, _ = median_time(lambda item: pkm_dhj.solve_pose(mech, start=item[0], **item[1]).dexterity(), nearby)
    # (on warm-solved poses: a cold solve checks the pose's working mode, and its dexterity() reuses that J_pa)
    warm = [pkm_dhj.solve_pose(mech, start=conf, **task) for conf, task in nearby]
    t_dex, _ = median_time(lambda conf: conf.dexterity(), warm)
    closed_form_scalar(*poses[0])
    t_scalar, scalar = median_time(lambda p: closed_form_scalar(*p), poses)
    with compiled.disabled():
        slow = [pkm_dhj.solve_pose(mech, **task).dexterity() for task in tasks]
        t_cold_numpy, _ = median_time(lambda task: pkm_dhj.solve_pose(mech, **task).dexterity(), tasks[:50])
    diff = max(abs(a.kappa - b.kappa) for a, b in zip(cold, slow))
    diff_J = max(float(np.abs(a.J_pa - b.J_pa).max()) for a, b in zip(cold, slow))
    oracle = max(abs(a.kappa - s) / s for a, s in zip(cold, scalar))
    return t_cold, t_warm, t_dex, t_scalar, t_cold_numpy, diff, diff_J, oracle


def first_call(compile_from_scratch: bool) -> None:
    """A fresh process: import, load, first sweep and single pose (kernels from the disk cache, or compiled)."""
    code = (
        "import time; t0 = time.perf_counter(); import pkm_dhj; "
        f"m = pkm_dhj.load({str(ROOT / 'models' / '3rps.urdf')!r}); t1 = time.perf_counter(); "
        "pkm_dhj.solve_pose(m, z=0.6364, theta=0.3, psi=0.5).dexterity(); t2 = time.perf_counter(); "
        "from pkm_dhj.workspace import sweep; sweep(m, ['z=0.6:0.65:2', 'theta=0:0.1:2', 'psi=0:1:2']); "
        "t3 = time.perf_counter(); "
        "print(f'import + load {t1 - t0:.2f} s, first single pose {t2 - t1:.2f} s, first sweep {t3 - t2:.2f} s')"
    )
    env = dict(os.environ)
    label = "first call of a session, kernels from the on-disk cache"
    with tempfile.TemporaryDirectory() as cache:
        if compile_from_scratch:
            env["NUMBA_CACHE_DIR"] = cache
            label = "first call compiling every kernel from scratch (empty cache)"
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    print(f"{label}: {out.stdout.strip()}", flush=True)


def million() -> None:
    """Child process: sweep 10^6 poses and report the peak resident memory."""
    import pkm_dhj
    from pkm_dhj.workspace import sweep

    mech = pkm_dhj.load(ROOT / "models" / "3rps.urdf")
    sweep(mech, ["z=0.6:0.65:2", "theta=0:0.1:2", "psi=0:1:2"])
    base = peak_rss_mib()
    t0 = time.perf_counter()
    ds = sweep(mech, MILLION, progress=False)
    elapsed = time.perf_counter() - t0
    peak = peak_rss_mib()
    ok = int((ds["status"].values == 0).sum())
    print(
        f"10^6-pose sweep: {ds['kappa'].size} poses in {elapsed:.1f} s ({ok} ok); peak RSS {peak:.0f} MiB "
        f"(after imports and model loading: {base:.0f} MiB; the result dataset itself: "
        f"{ds.nbytes / 2**20:.0f} MiB)"
    )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--no-million", action="store_true", help="skip the 10^6-pose memory measurement")
    parser.add_argument("--compile", action="store_true", help="also time a compilation from scratch (minutes)")
    parser.add_argument("--million-child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    print(pin_to_one_core())
    if hasattr(os, "getloadavg"):
        print("load average at the start: {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))
    if args.million_child:
        million()
        return 0

    from cad_3rps import cad_style

    import pkm_dhj
    from pkm_dhj import compiled, paper

    print(f"compiled path: {'on' if compiled.enabled() else 'OFF (numba missing or PKM_DHJ_COMPILED=0)'}")
    mech = pkm_dhj.load(ROOT / "models" / "3rps.urdf")
    t_generic, ds, t_numpy, diff, same = sweep_both(mech, GRID, args.repeat)
    Z, T, P = np.meshgrid(ds["z"].values, ds["theta"].values, ds["psi"].values, indexing="ij")
    z, theta, psi = Z.ravel(), T.ravel(), P.ravel()
    closed_form_vectorised(z[:10], theta[:10], psi[:10])
    from pkm_dhj.workspace import sweep

    t_closed = t_paper = np.inf
    for _ in range(args.repeat):  # in turn, so that a burst of other load does not fall on one side only
        t_generic = min(t_generic, best_time(lambda: sweep(mech, GRID, progress=False), 1)[0])
        t, kappa_closed = best_time(lambda: closed_form_vectorised(z, theta, psi), 1)
        t_closed = min(t_closed, t)
        t, (_, kappa_paper) = best_time(lambda: paper.rps_dhj(z, theta, psi), 1)
        t_paper = min(t_paper, t)
    kappa = ds["kappa"].values.ravel()
    rel = float(np.max(np.abs(kappa - kappa_closed) / kappa_closed))
    rel_paper = float(np.max(np.abs(kappa - kappa_paper) / kappa_paper))
    n = kappa.size
    agree = f"{diff:.1e}, statuses {'equal' if same else 'DIFFER'}"
    print(
        f"Fig. 4 grid: {n} poses; kappa against the closed forms: {rel:.1e} (hand-vectorised), {rel_paper:.1e} (paper)"
    )
    print("| case | generic | yardstick | ratio | goal | compiled vs numpy (max abs. diff. of kappa) |")
    print("| --- | --- | --- | --- | --- | --- |")
    row("Fig. 4 grid, generic vs hand-vectorised closed form (runs alternating)", f"{t_generic:.3f} s",
        f"{t_closed:.3f} s",
        t_generic / t_closed, "<= 1.0", agree)  # fmt: skip
    row("Fig. 4 grid, generic vs `paper.rps_dhj`", f"{t_generic:.3f} s", f"{t_paper:.3f} s", t_generic / t_paper,
        "-", agree)  # fmt: skip
    row("Fig. 4 grid, numpy path vs hand-vectorised closed form", f"{t_numpy:.3f} s", f"{t_closed:.3f} s",
        t_numpy / t_closed, "-", "(reference)")  # fmt: skip

    t_cold, t_warm, t_dex, t_scalar, t_cold_numpy, d_k, d_J, oracle = single_poses(mech)
    one = f"{d_k:.1e} (J_pa {d_J:.1e}); closed form {oracle:.1e} rel."
    row("one pose cold, `solve_pose(...).dexterity()` (median)", f"{t_cold * 1e3:.3f} ms",
        f"{t_scalar * 1e3:.3f} ms", t_cold / t_scalar, "< 1 ms and <= 2.0", one)  # fmt: skip
    row("one pose cold on the numpy path (median)", f"{t_cold_numpy * 1e3:.3f} ms", f"{t_scalar * 1e3:.3f} ms",
        t_cold_numpy / t_scalar, "-", "(reference)")  # fmt: skip
    row("one pose, warm start from a nearby pose, then `.dexterity()`", f"{t_warm * 1e3:.3f} ms",
        f"{t_scalar * 1e3:.3f} ms", t_warm / t_scalar, "< 0.3 ms", "")  # fmt: skip
    row("`.dexterity()` alone on a solved pose", f"{t_dex * 1e3:.3f} ms", f"{t_scalar * 1e3:.3f} ms",
        t_dex / t_scalar, "< 0.1 ms", "")  # fmt: skip

    with tempfile.TemporaryDirectory() as folder:
        cad_file = Path(folder) / "3rps_cad.urdf"
        cad_file.write_text(cad_style((ROOT / "models" / "3rps.urdf").read_text()))
        cad = pkm_dhj.load(cad_file)
    t_cad, ds_cad, _, diff_cad, same_cad = sweep_both(cad, GRID, args.repeat)
    t_cad, t_file = alternating(cad, mech, GRID, args.repeat, t_cad)
    cad_vs_file = float(np.nanmax(np.abs(ds_cad["kappa"].values - ds["kappa"].values)))
    row("3-RPS CAD-style vs the bundled file (Fig. 4 grid, runs alternating)", f"{t_cad:.3f} s", f"{t_file:.3f} s",
        t_cad / t_file, "<= 1.05", f"{diff_cad:.1e}, statuses {'equal' if same_cad else 'DIFFER'}; "
        f"CAD vs bundled kappa {cad_vs_file:.1e}")  # fmt: skip
    per_pose_rps = t_generic / n
    for name, grid, goal in (("stewart", STEWART, "<= 1.5"), ("delta", DELTA, "<= 2.0")):
        other = pkm_dhj.load(ROOT / "models" / f"{name}.urdf")
        t_other, ds_other, _, d_other, same_other = sweep_both(other, grid, args.repeat)
        per_pose = t_other / ds_other["kappa"].size
        ok = int((ds_other["status"].values == 0).sum())
        row(f"{name} sweep per pose ({ds_other['kappa'].size} poses, {ok} ok) vs the 3-RPS per pose",
            f"{per_pose * 1e6:.1f} us", f"{per_pose_rps * 1e6:.1f} us", per_pose / per_pose_rps, goal,
            f"{d_other:.1e}, statuses {'equal' if same_other else 'DIFFER'}")  # fmt: skip
    first_call(False)
    if hasattr(os, "getloadavg"):
        print("load average at the end: {:.2f} {:.2f} {:.2f}".format(*os.getloadavg()))
    if args.compile:
        first_call(True)
    if rel > 1e-9 or rel_paper > 1e-9 or not same or not same_cad:
        print("FAIL: the pipelines disagree", file=sys.stderr)
        return 1
    if not args.no_million:
        subprocess.run([sys.executable, __file__, "--million-child"], check=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
