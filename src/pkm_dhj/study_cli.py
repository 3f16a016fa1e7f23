"""Command line of design studies: ``pkm-dhj design | optimize``, ``sweep -o X.zarr``, ``plot X.zarr``.

A study's output is a Zarr store (:mod:`pkm_dhj.stores`), written as tasks
finish; an interrupted command leaves the tasks done so far in it, and the
same command run again computes only the rest.  The tasks run on the engine
of ``--workers`` / ``--scheduler`` (:mod:`pkm_dhj.engine`).
"""

from __future__ import annotations

import argparse
import errno
import math
import sys
from collections.abc import Callable
from typing import Any

import numpy as np

from .cli_inputs import json_text, plural, positive_int
from .errors import OptionError
from .optimize import MAX_SEED
from .study import BLOCK_POSES, FIRST_DESIGN, MERITS, Study, best_design, design_text, merits, status_counts


def run_options(p) -> None:
    """How a sweep or a study runs: ``--workers``, ``--scheduler``, ``--block``, ``--chunk``, progress, ``--json``."""
    from .workspace import CHUNK_SIZE, COMPILED_CHUNK_SIZE

    p.add_argument("--workers", type=positive_int, default=1, help="processes to use (default 1: this one)")
    p.add_argument(
        "--scheduler",
        metavar="tcp://HOST:PORT",
        help="run the tasks on the existing Dask cluster of this scheduler (a Zarr store's sweep or study)",
    )
    p.add_argument(
        "--block",
        type=positive_int,
        default=None,
        help=f"poses per task and per stored chunk of a Zarr store (default {BLOCK_POSES})",
    )
    p.add_argument(
        "--chunk",
        type=positive_int,
        default=None,
        help=f"poses solved per batch (default {COMPILED_CHUNK_SIZE} on the compiled path, {CHUNK_SIZE} on numpy's)",
    )
    p.add_argument("--progress", dest="progress", action="store_true", default=None, help="show a progress bar")
    p.add_argument("--no-progress", dest="progress", action="store_false", help="hide the progress bar")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")


def seed_number(text: str) -> int:
    """``--seed``: a whole number from 0 to 2**32 - 1 (what differential evolution takes as a seed)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a seed is a whole number from 0 to {MAX_SEED}, got '{text}'") from None
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"a seed is a whole number from 0 to {MAX_SEED}, got {text}")
    return value


def positive_number(text: str) -> float:
    """``--tol``: a finite number above 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive number, got '{text}'") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text}")
    return value


def add_parsers(sub, model_arg: Callable, dhj_args: Callable) -> None:
    """The ``design`` and ``optimize`` subcommands."""

    def common(p, param_help: str) -> None:
        model_arg(p)
        p.add_argument("--param", action="append", required=True, metavar="NAME=VALUES", help=param_help)
        p.add_argument(
            "--grid",
            action="append",
            required=True,
            metavar="NAME=START:STOP:COUNT",
            help="workspace grid: one axis per task coordinate, e.g. z=536.4mm:736.4mm:5",
        )
        run_options(p)
        dhj_args(p)

    p = sub.add_parser("design", help="figures of merit (and kappa maps) over a grid of design arguments, to Zarr")
    common(p, "a design argument of the .xacro model and its values, e.g. a=200mm:300mm:11 (repeatable)")
    p.add_argument("-o", "--output", required=True, help="output Zarr store (.zarr), resumed when rerun")
    p.add_argument("--merits-only", action="store_true", help="keep the figures of merit only, not the kappa maps")

    p = sub.add_parser("optimize", help="optimise a figure of merit over design ranges (differential evolution)")
    common(p, "a design argument of the .xacro model and its range, e.g. a=200mm:300mm (repeatable)")
    p.add_argument("--objective", choices=("gci", "worst", "mean"), default="gci", help="merit to optimise")
    p.add_argument("--write-best", metavar="FILE.urdf", help="write the best design's expanded model (URDF)")
    p.add_argument("--maxiter", type=positive_int, default=30, help="generations at most (default 30)")
    p.add_argument("--popsize", type=positive_int, default=10, help="population size per design argument")
    p.add_argument("--seed", type=seed_number, default=0, help=f"random seed, 0 to {MAX_SEED} (default 0)")
    p.add_argument(
        "--tol", type=positive_number, default=0.01, help="relative convergence tolerance, above 0 (default 0.01)"
    )


# ----- building a study from the command line ----------------------------------------------


def _study(args, params, maps: str, store: str | None = None, first_is: str = FIRST_DESIGN) -> Study:
    """The study of a command: the model with its options, the design axes, the grid, the J_pa options; without
    ``--chunk``, the batch size an existing ``store`` records (so that it resumes on either solver path);
    ``first_is``: what a message calls the first design (:func:`~pkm_dhj.study.make_study`)."""
    from .cli import _in_file, _spec_options, model_options
    from .cli_inputs import warn_unitless
    from .engine import check_options
    from .grid import parse_axis
    from .stores import recorded_chunk
    from .study import make_study

    check_options(args.workers, args.scheduler)
    chunk = args.chunk if args.chunk is not None or store is None else recorded_chunk(store)
    axes = [_in_file(args.model, parse_axis, text) for text in args.grid]
    options = model_options(args)
    fixed = options.pop("args", {})
    spec_options = _in_file(args.model, _spec_options, args)
    if getattr(args, "systematic", False):
        spec_options["systematic"] = True
    study = make_study(
        args.model,
        params,
        axes,
        fixed,
        options,
        spec_options,
        maps=maps,
        block_poses=args.block or BLOCK_POSES,
        chunk_size=chunk,
        first_is=first_is,
    )
    warn_unitless(args.grid, "grid", study.mech.length_scale)
    return study


def _run_to_store(args, study: Study, kind: str) -> tuple[Any, Any]:
    """Run a study into the store ``args.output``: (the run's counts, the store); Ctrl-C keeps what is done."""
    from .engine import open_engine
    from .stores import ZarrStore
    from .study import run

    with open_engine(args.workers, args.scheduler) as engine:  # (first: a scheduler not reached leaves no store;
        # local workers are started with the first tasks, after the store is made)
        store = ZarrStore(args.output, study, kind)
        count = run(study, study.designs(), engine, store, args.progress)
    store.finish()
    return count, store


def _state(path: str) -> tuple[int, int, bool] | None:
    """Tasks done and in all of a store, and whether it is finished (its figures of merit written), read back from
    it (a task written as the command stopped may land after it, the Zarr library writing from a thread of its
    own); None where there is no store."""
    from .stores import _consolidated, progress_of

    try:
        done, total = progress_of(path)
    except Exception:
        return None
    return done, total, _consolidated(path)


def _interrupted(path: str, status: int, what: str) -> int:
    """The one line of an interrupted study (what the store keeps, and what to do: run the same command again to
    compute the rest, or only to finish the store when every task is done), and the exit status."""
    state = _state(path)
    if state is None:
        kept = f"{path} was not created"
    elif state[0] < state[1]:
        kept = f"{path} keeps {state[0]} of {state[1]} tasks; run the same command again to compute the rest"
    elif not state[2]:
        kept = f"{path} keeps all {state[1]} tasks; run the same command again to finish the store"
    else:
        kept = f"{path} is finished"
    print(f"pkm-dhj: {what}; {kept}", file=sys.stderr)
    # the store's writes are whole (signals are held while a task is written), but the Zarr library's event loop
    # may still hold tasks of its own when the process ends: asyncio's "Task was destroyed" lines would follow
    # the one line above
    import logging

    logging.getLogger("asyncio").setLevel(logging.CRITICAL)
    return status


DISK_FULL = (errno.ENOSPC, errno.EDQUOT)  # a write refused for want of room: the store keeps the tasks done


def _disk_full(path: str, exc: OSError):
    """The error of a store whose disk filled up: naming the store, the tasks it keeps, how to resume."""
    from .errors import SweepFileError

    why = f"{exc.strerror or exc} ([Errno {exc.errno}])"
    state = _state(path)
    if state is None:
        kept = "the store was not created; free some space and run the same command again"
    elif state[0] < state[1]:
        kept = (
            f"the store keeps the {state[0]} finished tasks of {state[1]}: free some space and run the same "
            "command again to compute the rest"
        )
    elif not state[2]:
        kept = f"the store keeps all {state[1]} tasks: free some space and run the same command again to finish it"
    else:
        kept = "the store is finished"
    return SweepFileError(f"{why} while writing the store; {kept}", path)


def _guarded(path: str, body: Callable[[], int]) -> int:
    """``body()``, with Ctrl-C and SIGTERM reported as what the store keeps (status 130 and 143), and a full disk as
    an error naming the store and what it keeps (:class:`~pkm_dhj.errors.SweepFileError`, status 2)."""
    from .cli import Terminated

    try:
        return body()
    except KeyboardInterrupt:
        return _interrupted(path, 130, "interrupted")
    except Terminated:
        return _interrupted(path, 143, "terminated")
    except OSError as exc:
        if exc.errno not in DISK_FULL:
            raise
        raise _disk_full(path, exc) from None


# ----- design ----------------------------------------------------------------------------------


def cmd_design(args) -> int:
    """``pkm-dhj design``: merits (and kappa maps) per design of a grid of design arguments, to a Zarr store."""
    from .stores import check_store_path
    from .study import parse_param

    check_store_path(args.output, inputs=(args.model,))
    params = [parse_param(text) for text in args.param]
    study = _study(args, params, "none" if args.merits_only else "kappa", store=args.output)
    return _guarded(args.output, lambda: _design(args, study))


def _design(args, study: Study) -> int:
    count, store = _run_to_store(args, study, "study")
    records = np.asarray(store.records[...])
    found = merits(records.reshape(study.design_shape + records.shape[1:]))
    best = best_design(found["gci"])
    designs = study.designs()
    units = {p.name: p.unit for p in study.params}
    summary: dict[str, Any] = {
        "output": args.output,
        "designs": study.n_designs,
        "poses_per_design": study.poses,
        "tasks": count.tasks,
        "computed": count.computed,
        "skipped": count.skipped,
        "status": status_counts(records),
        "best": None
        if best is None
        else {"design": designs[best], **{k: float(found[k].ravel()[best]) for k in MERITS}},
    }
    if args.json:
        print(json_text(summary))
        return 0
    dims = "(" + ", ".join([p.name for p in study.params] + [a.name for a in study.axes]) + ")"
    size = f"{plural(study.n_designs, 'design')} of {plural(study.poses, 'pose')}"
    rows = [
        ("wrote", f"{args.output} ({size}, dims {dims})"),
        ("tasks", f"{count.computed} computed, {count.skipped} already done (of {count.tasks})"),
    ]
    if best is None:
        rows.append(("best design", "none: no design has an ok cell"))
    else:
        rows += _merit_rows(designs[best], units, {k: float(found[k].ravel()[best]) for k in MERITS}, "largest GCI")
    rows.append(("cells", ", ".join(f"{k}: {v}" for k, v in summary["status"].items())))
    _table(rows)
    return 0


def _merit_rows(design: dict, units: dict, found: dict, why: str) -> list[tuple[str, str]]:
    """Table rows of a design and its figures of merit."""
    return [
        ("best design", f"{design_text(design, units)} ({why})"),
        ("GCI", f"{found['gci']:.6g} over all cells ({found['gci_ok']:.6g} over the ok cells)"),
        ("mean kappa", f"{found['mean_kappa']:.6g}"),
        ("best / worst kappa", f"{found['best_kappa']:.6g} / {found['worst_kappa']:.6g}"),
        ("ok / solved share", f"{found['ok_share']:.6g} / {found['solved_share']:.6g}"),
    ]


def _table(rows: list[tuple[str, str]]) -> None:
    from .cli import _print_table

    _print_table(rows)


# ----- sweep to Zarr ----------------------------------------------------------------------------


def refuse_store_options(args) -> None:
    """Refuse ``--scheduler`` and ``--block`` for a sweep written to NetCDF (they are for Zarr stores)."""
    for option, value in (("--scheduler", getattr(args, "scheduler", None)), ("--block", getattr(args, "block", None))):
        if value is not None:
            raise OptionError(f"{args.output}: {option} is for sweeps written to a Zarr store (-o NAME.zarr)")


def sweep_to_zarr(args) -> int:
    """``pkm-dhj sweep ... -o X.zarr``: a sweep streamed to a Zarr store, resumable."""
    from .stores import check_store_path

    if args.poses:
        raise OptionError(f"{args.output}: a Zarr store holds grid sweeps (--grid); write a pose list to .nc")
    check_store_path(args.output, inputs=(args.model,))
    study = _study(args, [], "all", store=args.output)
    return _guarded(args.output, lambda: _sweep(args, study))


def _sweep(args, study: Study) -> int:
    count, store = _run_to_store(args, study, "sweep")
    records = np.asarray(store.records[...])
    found = {k: float(v.ravel()[0]) for k, v in merits(records).items()}
    cells = study.poses
    merit = {
        "mean_kappa": found["mean_kappa"],
        "worst_kappa": found["worst_kappa"],
        "best_kappa": found["best_kappa"],
        "gci": found["gci_ok"],
        "failed_fraction": 1.0 - found["ok_share"],
        "cells": cells,
    }
    summary = {
        "output": args.output,
        **merit,
        "status": status_counts(records),
        "tasks": count.tasks,
        "computed": count.computed,
        "skipped": count.skipped,
    }
    if args.json:
        print(json_text(summary))
        return 0
    from .cli import sweep_merit_rows

    _table(
        [
            ("wrote", f"{args.output} ({plural(cells, 'pose')}, dims ({', '.join(a.name for a in study.axes)}))"),
            ("chunks", f"{count.computed} computed, {count.skipped} already done (of {count.tasks})"),
            *sweep_merit_rows(merit, summary["status"]),
        ]
    )
    return 0


# ----- plot ---------------------------------------------------------------------------------------


def plot_store(args) -> int:
    """``pkm-dhj plot X.zarr``: a study's merits over its design grid, or a streamed sweep's maps."""
    from .cli import held_at, plot_radius
    from .cli_inputs import _image_formats
    from .files import check_output
    from .plots import plot_study, plot_sweep
    from .results import check_sweep
    from .stores import FINGERPRINT, open_store

    check_output(args.output, _image_formats())
    ds = open_store(args.sweep)
    if ds.attrs[FINGERPRINT].get("kind") == "sweep":
        ds = ds.load()
        check_sweep(ds, args.sweep)
        ds = held_at(ds, getattr(args, "at", None))
        plot_sweep(ds, args.output, panels=args.panels, radius=plot_radius(args.radius))
    else:
        if getattr(args, "at", None):
            from .errors import OptionError

            raise OptionError("--at holds the coordinates of a sweep; a design study is plotted over its design grid")
        plot_study(ds, args.output)
    print(f"wrote {args.output}")
    return 0


# ----- optimize ------------------------------------------------------------------------------------


def cmd_optimize(args) -> int:
    """``pkm-dhj optimize``: differential evolution of a figure of merit over design ranges."""
    from .engine import open_engine
    from .files import check_output, write_text
    from .optimize import optimize
    from .study import parse_range

    if args.write_best:
        check_output(args.write_best, ("urdf",), inputs=(args.model,))
    ranges = [parse_range(text) for text in args.param]
    study = _study(args, ranges, "none", first_is="the lower bounds of the --param ranges, which set up the search")
    with open_engine(args.workers, args.scheduler) as engine:
        best = optimize(
            study,
            ranges,
            engine,
            args.objective,
            maxiter=args.maxiter,
            popsize=args.popsize,
            seed=args.seed,
            tol=args.tol,
            progress=args.progress,
        )
    if args.write_best:
        write_text(args.write_best, study.urdf(best.design))
    units = {r.name: r.unit for r in ranges}
    if args.json:
        out = {
            "design": best.design,
            "objective": best.objective,
            "value": best.merit,
            "merits": best.merits,
            "evaluations": best.evaluations,
            "message": best.message,
            "history": [
                {"generation": g.number, "design": g.design, "value": g.value, "evaluations": g.evaluations}
                for g in best.history
            ],
            "wrote": args.write_best,
        }
        print(json_text(out))
        return 0
    why = {"gci": "largest GCI", "worst": "smallest worst kappa", "mean": "smallest mean kappa"}[best.objective]
    rows = _merit_rows(best.design, units, best.merits, why)
    rows.append(("evaluations", f"{best.evaluations} designs, {len(best.history)} generations ({best.message})"))
    if args.write_best:
        rows.append(("wrote", args.write_best))
    _table(rows)
    print("history (best after each generation):")
    sign = -1.0 if best.objective == "gci" else 1.0
    for g in best.history:
        print(
            f"  {g.number:4d}  {design_text(g.design, units)}  {best.objective} {sign * g.value:.6g}  ({g.evaluations})"
        )
    return 0


__all__ = [
    "add_parsers",
    "cmd_design",
    "cmd_optimize",
    "run_options",
    "plot_store",
    "refuse_store_options",
    "sweep_to_zarr",
]
