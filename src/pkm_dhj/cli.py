"""Command line: ``pkm-dhj solve | kappa | sweep | plot | view | describe | design | optimize``.

Values are SI (m, rad); the suffixes ``mm``, ``cm``, ``m``, ``deg`` and ``rad``
are accepted: ``--pose z=636.4mm theta=20deg psi=30deg``.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import sys
import warnings
from typing import TYPE_CHECKING

import numpy as np

from . import study_cli
from .cli_inputs import (  # noqa: F401
    MAX_CSV_FIELD,
    OneLineParser,
    _image_formats,
    json_text,
    parse_length,
    parse_values,
    plural,
    port_number,
    positive_int,
    read_poses,
    warn_unitless,
)
from .errors import CoordinateError, OptionError, PkmError
from .files import check_output, remove_pending
from .units import coordinate_kind, parse_pose

if TYPE_CHECKING:
    from .mechanism import Mechanism


def get_argument_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="pkm-dhj",
        description="Dimensionally homogeneous Jacobians of parallel manipulators (Liu, Huang, Chetwynd 2011).",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {package_version()}")
    sub = parser.add_subparsers(dest="command", required=True)

    def model_arg(p):
        p.add_argument(
            "model",
            help="URDF file with pkm: extension elements (e.g. models/3rps.urdf), or "
            "package://NAME/path of an installed package's file",
        )
        g = p.add_argument_group("model options (instead of, or over, the file's pkm: elements)")
        g.add_argument("--platform", metavar="LINK", help="the platform link")
        g.add_argument("--reference", metavar="FRAME", help="the frame O' on the platform (default: the link's)")
        g.add_argument(
            "--task", metavar="NAMES", help="task coordinates, comma-separated, e.g. y,z or x,y,z,roll,pitch,yaw"
        )
        g.add_argument("--orientation", choices=("zxz", "rpy"), help="orientation angles of the task")
        g.add_argument("--actuated", metavar="J1,J2,...", help="the actuated joints, in actuator order")
        g.add_argument(
            "--reference-q",
            metavar="J1=V1,J2=V2,...",
            help="joint values of the reference configuration (the closures are assembled nearest them; "
            "default q = 0), e.g. leg1_R=10deg,leg2_P=5mm",
        )
        g.add_argument(
            "--arg",
            action="append",
            metavar="NAME=VALUE",
            help="a design argument of a .xacro model, e.g. a=250mm (repeatable)",
        )

    def pose_args(p, required_pose: bool = False):
        g = p.add_mutually_exclusive_group(required=required_pose)
        g.add_argument(
            "--pose", nargs="+", metavar="NAME=VALUE", help="task coordinates, e.g. z=636.4mm theta=20deg psi=30deg"
        )
        g.add_argument(
            "--actuators",
            nargs="+",
            metavar="JOINT=VALUE",
            help="actuated joint values (displacement from q = 0), e.g. leg1_P=10mm (forward problem)",
        )
        p.add_argument("--no-limits", action="store_true", help="ignore the URDF joint limits")
        p.add_argument("--json", action="store_true", help="print one JSON object")

    def dhj_args(p):
        p.add_argument("--method", choices=("eq12", "eq14"), help="eq. 12 (point rows) or eq. 14 (partitioned form)")
        p.add_argument("--rows", help="candidate rows for eq. 12, e.g. '$1,20 $2,20 $3,20'")
        p.add_argument("--motion", help="motion type whose rows to use, e.g. 1T2R, 2T2R, 3T3R")
        p.add_argument(
            "--systematic",
            action="store_true",
            help="choose the rows by the systematic rule (max smallest singular value at the reference)",
        )
        p.add_argument("--p", dest="p", help="size of the point set (default: the platform joint circle radius)")
        p.add_argument("--independent", choices=("translation", "rotation"), help="eq. 14: independent coordinates")

    p = sub.add_parser("describe", help="what was read: topology, closures, actuators, mobility, idle mobilities")
    model_arg(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("solve", help="solve one pose (task coordinates or actuator values)")
    model_arg(p)
    pose_args(p, required_pose=True)

    p = sub.add_parser("kappa", help="J_pa, its singular values and condition number at one pose")
    model_arg(p)
    pose_args(p, required_pose=True)
    dhj_args(p)

    p = sub.add_parser("sweep", help="kappa(J_pa) over a grid of task coordinates, to NetCDF or a Zarr store")
    model_arg(p)
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument(
        "--grid",
        action="append",
        metavar="NAME=START:STOP:COUNT",
        help="one axis per task coordinate (inclusive range), e.g. z=536.4mm:736.4mm:21",
    )
    where.add_argument(
        "--poses",
        metavar="FILE.csv",
        help="an explicit list of poses: CSV with a header naming the task coordinates, SI values",
    )
    p.add_argument(
        "-o", "--output", required=True, help="output file (.nc), or Zarr store (.zarr: streamed, resumable)"
    )
    study_cli.run_options(p)
    dhj_args(p)

    p = sub.add_parser("plot", help="plot a saved sweep or design study (PNG, PDF, SVG, ...)")
    p.add_argument("sweep", help="sweep file written by 'pkm-dhj sweep'")
    p.add_argument("-o", "--output", required=True, help="image file")
    p.add_argument("--panels", type=positive_int, default=3, help="number of panels (slices)")
    p.add_argument("--radius", help="clip x-y maps to a cylinder of this radius, e.g. 500mm")
    p.add_argument(
        "--at",
        nargs="+",
        metavar="NAME=VALUE",
        help="hold coordinates at the grid values nearest these (e.g. --at yaw=0 pitch=5deg) before plotting",
    )

    p = sub.add_parser("view", help="show the mechanism (and a sweep) in the browser with meshcat")
    model_arg(p)
    p.add_argument("--pose", nargs="+", metavar="NAME=VALUE", help="task coordinates of the pose to show")
    p.add_argument("--sweep", help="sweep file whose poses to colour by kappa")
    p.add_argument("--html", help="write a self-contained HTML file of the scene and exit")
    p.add_argument("--open", action="store_true", help="open the page in the default browser")
    p.add_argument("--port", type=port_number, default=None, help="web port of the meshcat server (on 127.0.0.1)")
    p.add_argument("--no-limits", action="store_true", help="ignore the URDF joint limits (of --pose)")
    study_cli.add_parsers(sub, model_arg, dhj_args)
    sub.add_parser("compile", help="compile the numba kernels now (once per installation), or load them from the cache")
    options = {name: command.long_options() for name, command in sub.choices.items()}
    for command in sub.choices.values():
        command.command_options = options  # (to name the commands an option of another belongs to)
    return parser


def package_version() -> str:
    """The version of the installed distribution (the package's own where it is not installed)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("pkm_dhj")
    except PackageNotFoundError:
        from . import __version__

        return __version__


# ----- helpers --------------------------------------------------------------


def load_model(args):
    """The mechanism of ``args.model`` with the model options of the command line."""
    from .model import load

    return load(args.model, **model_options(args))


def model_options(args) -> dict:
    """Keyword arguments of :func:`pkm_dhj.load` from ``--platform`` ... ``--actuated``."""
    out = {}
    for name in ("platform", "reference", "orientation"):
        if getattr(args, name, None):
            out[name] = getattr(args, name)
    if getattr(args, "task", None):  # (coordinate names hold no spaces: "x y" is read as x,y too)
        out["task"] = tuple(args.task.replace(",", " ").split())
    if getattr(args, "actuated", None):  # (joint names may hold spaces: commas only separate them)
        out["actuated"] = tuple(t.strip() for t in args.actuated.split(",") if t.strip())
    if getattr(args, "reference_q", None):
        out["reference_q"] = _joint_values(args.reference_q, "--reference-q")
    if getattr(args, "arg", None):
        design: dict[str, str] = {}
        for item in args.arg:
            name, sep, value = item.partition("=")
            if not sep or not name.strip() or not value.strip():
                raise OptionError(f"--arg '{item}' must look like NAME=VALUE, e.g. a=250mm")
            if name.strip() in design:
                raise OptionError(f"--arg {name.strip()} is given twice")
            design[name.strip()] = value.strip()
        out["args"] = design
    return out


def _joint_values(text: str, option: str) -> dict[str, str]:
    """``"leg1_R=10deg, motor 2=5deg"`` -> ``{"leg1_R": "10deg", "motor 2": "5deg"}`` (commas separate the
    items: a joint's name may hold spaces).

    Raises:
        OptionError: naming the option, for an item that is not JOINT=VALUE or a joint given twice.
    """
    out: dict[str, str] = {}
    for item in (t.strip() for t in text.split(",")):
        if not item:
            continue
        name, sep, value = (t.strip() for t in item.partition("="))
        if not sep or not name or not value:
            raise OptionError(f"{option} '{item}' must look like JOINT=VALUE, e.g. leg1_R=10deg")
        if name in out:
            raise OptionError(f"{option} {name} is given twice ({name}={out[name]} and {name}={value})")
        out[name] = value
    return out


def _solve(mech: Mechanism, args):
    from .configuration import solve_forward, solve_pose

    check = not args.no_limits
    warn_unitless(args.pose, "pose", mech.length_scale)
    if args.pose:
        return solve_pose(mech, None, check, **_in_file(mech.source, parse_pose, args.pose))
    return solve_forward(mech, None, check, **_in_file(mech.source, parse_values, mech, args.actuators))


def _in_file(path: str, parse, *items):
    """``parse(*items)``, its CoordinateError or OptionError naming the model file ``path``."""
    try:
        return parse(*items)
    except (CoordinateError, OptionError) as exc:
        raise type(exc)(f"{path}: {exc}") from None


def _spec_options(args) -> dict:
    options = {}
    if args.method:
        options["method"] = args.method
    if args.rows:
        options["rows"] = _split_rows(args.rows)
    if args.motion:
        options["motion"] = args.motion
    if args.p:
        options["p"] = parse_length(args.p, "p")
    if args.independent:
        options["independent"] = args.independent
    return options


def _split_rows(text: str) -> list[str]:
    """``"$1,20 $2,20"`` or ``"1,20 2,20"`` -> ``["$1,20", "$2,20"]``."""
    return ["$" + t.lstrip("$") for t in text.split()]


def _spec(mech: Mechanism, args):
    from .analysis import make_spec
    from .units import value_problem

    options = _in_file(mech.source, _spec_options, args)
    if options.get("p") is not None:
        problem = value_problem(options["p"], "length", mech.length_scale)
        if problem is not None:
            raise OptionError(f"{mech.source}: the size of the point set (option --p): {problem}")
    return make_spec(mech, systematic=getattr(args, "systematic", False), **options)


def solution_fields(conf) -> dict:
    mech = conf.mechanism
    return {
        "model": mech.source,
        "name": mech.name,
        "position": [float(v) for v in conf.p_world_Oprime],
        "rotation": np.asarray(conf.R_world_platform).tolist(),
        "coordinates": conf.task_coordinates,
        "pose": conf.coordinates,
        "orientation": mech.orientation,
        "joints": conf.joints,
        "actuators": conf.actuators,
        "residual": conf.residual,
    }


def _print_table(rows: list[tuple[str, str]]) -> None:
    width = max(len(k) for k, _ in rows)
    for k, v in rows:
        print(f"{k:<{width}}  {v}")


def _pose_rows(conf) -> list[tuple[str, str]]:
    mech = conf.mechanism
    rows = [("model", mech.label)]
    for name, value in conf.coordinates.items():
        tag = "task" if name in mech.task else "parasitic"
        shown = f"{1000 * value:12.6f} mm" if coordinate_kind(name) == "length" else f"{np.degrees(value):12.6f} deg"
        rows.append((f"{name} ({tag})", shown))
    for name, value in conf.joints.items():
        kind = mech.kinematics.dof_kind[mech.dof_names.index(name)]
        shown = f"{1000 * value:12.6f} mm" if kind == "prismatic" else f"{np.degrees(value):12.6f} deg"
        rows.append((f"joint {name}" + (" (actuated)" if name in conf.actuators else ""), shown))
    rows.append(("closure residual", f"{conf.residual:.3g}"))
    return rows


# ----- commands ---------------------------------------------------------------


def cmd_describe(args) -> int:
    from . import describe

    mech = load_model(args)
    print(json_text(describe.report(mech)) if args.json else describe.text(mech))
    return 0


def cmd_solve(args) -> int:
    conf = _solve(load_model(args), args)
    if args.json:
        print(json_text(solution_fields(conf)))
    else:
        _print_table(_pose_rows(conf))
    return 0


def _show(held) -> None:
    """Show warnings that were held back (``warnings.catch_warnings(record=True)``), as they would have been."""
    for w in held:
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)


def cmd_kappa(args) -> int:
    from .errors import ModeChangeWarning

    mech = load_model(args)
    spec = _spec(mech, args)
    # a pose found in another mode (under the model's own J_pa): the ModeChangeError of dexterity says it, where it
    # comes; the solve's warnings are shown after it otherwise (the J_pa options given may see the same mode)
    try:
        with warnings.catch_warnings(record=True) as held:
            warnings.simplefilter("always")
            conf = _solve(mech, args)
    except BaseException:
        _show(held)
        raise
    try:
        d = conf.dexterity(spec)
    except PkmError:
        _show(w for w in held if not issubclass(w.category, ModeChangeWarning))
        raise
    _show(held)
    out = solution_fields(conf)
    out.update(
        {
            "kappa": d.kappa,
            "singular_values": [float(s) for s in d.singular_values],
            "J_pa": np.asarray(d.J_pa).tolist(),
            "rows": list(d.rows),
            "method": d.method,
            "dimensionless": d.dimensionless,
            "J_pa_units": spec.units.unit,
            "units_note": spec.units.note,
            "p": spec.p,
            "beta": [float(b) for b in spec.beta],
            "beta_from": spec.beta_from,
            "rows_chosen_by": spec.chosen_by,
        }
    )
    if args.json:
        print(json_text(out))
        return 0
    rows = _pose_rows(conf)
    rows += [
        (
            "method",
            d.method
            + (
                f", rows {' '.join(d.rows)} ({spec.chosen_by}), p = {1000 * spec.p:.3f} mm"
                if d.method == "eq12"
                else f" ({spec.independent} coordinates)"
            ),
        ),
        *(
            [("beta", "  ".join(f"{math.degrees(b):.6g}" for b in spec.beta) + f" deg ({spec.beta_from})")]
            if d.method == "eq12"
            else []
        ),
        ("kappa(J_pa)", f"{d.kappa:.12g}"),
        ("singular values", "  ".join(f"{s:.9g}" for s in d.singular_values) + f"  [{spec.units.unit}]"),
        ("units", spec.units.note),
    ]
    _print_table(rows)
    print("J_pa =")
    for r in d.J_pa:
        print("  [" + "  ".join(f"{v:13.9f}" for v in r) + " ]")
    return 0


def cmd_sweep(args) -> int:
    from .grid import parse_axis
    from .results import figures_of_merit, save
    from .workspace import sweep, sweep_poses

    if str(args.output).lower().rstrip("/").endswith(".zarr"):
        return study_cli.sweep_to_zarr(args)
    study_cli.refuse_store_options(args)
    # (a .zarr output is streamed above; it is named here as the other format of grid sweeps)
    check_output(args.output, ("nc",) if args.poses else ("nc", "zarr"), inputs=(args.model, args.poses))
    axes = [_in_file(args.model, parse_axis, text) for text in args.grid] if args.grid else None
    mech = load_model(args)
    warn_unitless(args.grid, "grid", mech.length_scale)
    spec = _spec(mech, args)
    if args.poses:
        ds = sweep_poses(mech, read_poses(mech, args.poses), spec, chunk_size=args.chunk, progress=args.progress)
    else:
        ds = sweep(mech, axes, spec, chunk_size=args.chunk, workers=args.workers, progress=args.progress)
    ds.attrs["command"] = "pkm-dhj " + " ".join(args.argv)
    save(ds, args.output)
    merit = figures_of_merit(ds)
    from .analysis import STATUS

    counts = np.bincount(np.asarray(ds["status"].values).ravel(), minlength=len(STATUS))
    summary = {"output": args.output, **merit, "status": {s: int(c) for s, c in zip(STATUS, counts) if c}}
    if args.json:
        print(json_text(summary))
    else:
        size = plural(int(merit["cells"]), "pose")
        wrote = ("wrote", f"{args.output} ({size}, dims ({', '.join(ds['kappa'].dims)}))")
        _print_table([wrote, *sweep_merit_rows(merit, summary["status"])])
    return 0


def sweep_merit_rows(merit: dict, status: dict) -> list[tuple[str, str]]:
    """Summary rows of a sweep: its figures of merit (:func:`pkm_dhj.results.figures_of_merit`) and cell counts."""
    return [
        ("mean kappa", f"{merit['mean_kappa']:.6g}"),
        ("best / worst kappa", f"{merit['best_kappa']:.6g} / {merit['worst_kappa']:.6g}"),
        ("GCI (mean 1/kappa)", f"{merit['gci']:.6g}"),
        ("cells", ", ".join(f"{k}: {v}" for k, v in status.items())),
    ]


def held_at(ds, items: list[str] | None):
    """The sweep at the grid values nearest ``NAME=VALUE`` items (each coordinate kept as a dimension of one)."""
    from .errors import CoordinateError

    if not items:
        return ds
    from .units import parse_kind

    chosen = {}
    for item in items:
        name, sep, text = item.partition("=")
        if not sep or name not in ds["kappa"].dims:
            dims = " ".join(str(d) for d in ds["kappa"].dims)
            raise CoordinateError(f"--at {item}: expected NAME=VALUE with NAME one of the sweep's coordinates: {dims}")
        if name in chosen:
            raise CoordinateError(f"--at {item}: {name} is held twice")
        try:
            value = parse_kind(text, coordinate_kind(name), name)
        except ValueError as exc:
            raise CoordinateError(f"--at {item}: {exc}") from None
        grid = np.asarray(ds[name].values, float)
        step = float(np.diff(np.sort(grid)).max()) if grid.size > 1 else 0.0
        if not grid.min() - step / 2 <= value <= grid.max() + step / 2:  # (beyond half a step: not a nearest value)
            shown = "m" if coordinate_kind(name) == "length" else "rad"
            raise CoordinateError(
                f"--at {item}: {value:.6g} {shown} is outside the sweep's {name} values "
                f"{grid.min():.6g}..{grid.max():.6g} {shown} (numbers without a unit are SI)"
            )
        k = int(np.abs(grid - value).argmin())
        chosen[name] = slice(k, k + 1)
    return ds.isel(chosen)


def plot_radius(text: str | None) -> float | None:
    """``--radius`` of ``plot`` in m (None where it is not given).

    Raises:
        OptionError: unreadable, an angle, or not a positive length.
    """
    radius = parse_length(text, "--radius")
    if radius is not None and not (math.isfinite(radius) and radius > 0):
        raise OptionError(f"--radius: the radius the x-y maps are clipped to must be a positive length, got {text}")
    return radius


def cmd_plot(args) -> int:
    from .plots import plot_sweep
    from .results import open_sweep

    radius = plot_radius(args.radius)  # (before any file is read)
    if str(args.sweep).lower().rstrip("/").endswith(".zarr"):
        return study_cli.plot_store(args)
    check_output(args.output, _image_formats(), inputs=(args.sweep,))
    ds = open_sweep(args.sweep)
    ds = held_at(ds, args.at)
    plot_sweep(ds, args.output, panels=args.panels, radius=radius)
    print(f"wrote {args.output}")
    return 0


def cmd_view(args) -> int:
    from . import viewer

    if args.html is not None:
        check_output(args.html, ("html", "htm"), inputs=(args.model, args.sweep))
    warn_unitless(args.pose, "pose")  # (angles; lengths need the model's size, which the viewer loads)
    return (
        viewer.view(
            args.model,
            pose=_in_file(args.model, parse_pose, args.pose) if args.pose else None,
            sweep_path=args.sweep,
            html=args.html,
            open_browser=args.open,
            port=args.port,
            model_options=model_options(args),
            check_limits=not args.no_limits,
        )
        or 0
    )


def cmd_compile(args) -> int:
    from .compiled.warmup import command

    return command()


COMMANDS = {
    "describe": cmd_describe,
    "solve": cmd_solve,
    "kappa": cmd_kappa,
    "sweep": cmd_sweep,
    "plot": cmd_plot,
    "view": cmd_view,
    "design": study_cli.cmd_design,
    "optimize": study_cli.cmd_optimize,
    "compile": cmd_compile,
}


class Terminated(BaseException):
    """SIGTERM received: unwinds like Ctrl-C, so files being written are discarded, then exits with 143."""


def _on_sigterm(signum, frame) -> None:
    raise Terminated()


MAX_MESSAGE = 2000  # characters of an error message printed; the rest is cut

OUTPUT_OPTIONS = {"output": "-o", "html": "--html", "write_best": "--write-best"}  # (argparse dest: option)


def _refuse_empty_outputs(args) -> None:
    """Refuse an output option given as an empty name (``-o ""``), which would name the current folder."""
    for dest, option in OUTPUT_OPTIONS.items():
        if getattr(args, dest, None) == "":
            raise OptionError(f"{option}: the output name is empty; give the name of the file to write")


def _file_identity(path: str) -> tuple[int, int, int, int] | None:
    """What is at ``path`` now (device, inode, mtime, size; None for nothing): a new file renamed over it differs."""
    import os

    try:
        st = os.lstat(path)
    except OSError:
        return None
    return (st.st_dev, st.st_ino, st.st_mtime_ns, st.st_size)


def _file_outputs(args) -> dict[str, tuple[int, int, int, int] | None]:
    """The files the command may write, each with what is there before it runs (:func:`_file_identity`).

    A Zarr store is left out: the commands writing one report what it keeps when interrupted.
    """
    paths = [getattr(args, dest, None) for dest in OUTPUT_OPTIONS]
    files = [str(p) for p in paths if p and not str(p).lower().rstrip("/").endswith(".zarr")]
    return {path: _file_identity(path) for path in files}


def _interrupted_line(what: str, before: dict[str, tuple[int, int, int, int] | None]) -> str:
    """The line of an interrupted command: which outputs were already renamed into place, else that none was."""
    written = [path for path, identity in before.items() if _file_identity(path) != identity]
    if written:
        return f"pkm-dhj: {what} after writing {' and '.join(written)}, which is complete"
    return f"pkm-dhj: {what}; no output was written or changed"


def main(argv=None) -> int:
    """Run one command; errors end in one line on stderr and status 2, Ctrl-C in 130, SIGTERM in 143."""
    import signal
    import threading
    import warnings

    from .errors import JointLimitError

    argv = sys.argv[1:] if argv is None else list(argv)
    parser = get_argument_parser()
    args, extra = parser.parse_known_args(argv)
    if extra:  # (refused by the command's own parser, which knows its options)
        commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        commands.choices[args.command].refuse_unknown(extra)
    args.argv = argv
    previous = None
    shown = warnings.showwarning
    warnings.showwarning = _warning_line
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _on_sigterm)
    before: dict[str, tuple[int, int, int, int] | None] = {}
    try:
        _refuse_empty_outputs(args)
        before = _file_outputs(args)
        return COMMANDS[args.command](args)
    except PkmError as exc:
        if isinstance(exc, JointLimitError):
            exc = exc.with_remedy("use --no-limits to ignore them")
        _error(str(exc))
        return 2
    except BrokenPipeError:  # the reader went away (``pkm-dhj ... | head``): stop quietly
        import os

        with contextlib.suppress(OSError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except OSError as exc:
        _error(str(exc))
        return 2
    except KeyboardInterrupt:
        remove_pending()
        print(_interrupted_line("interrupted", before), file=sys.stderr)
        return 130
    except Terminated:
        remove_pending()
        print(_interrupted_line("terminated", before), file=sys.stderr)
        return 143
    finally:
        warnings.showwarning = shown
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _warning_line(message, category, filename, lineno, file=None, line=None) -> None:
    """A Python warning (the loader's, the URDF parser's) as one line ``pkm-dhj: warning: ...`` on stderr."""
    text = " ".join(str(message).split())
    if len(text) > MAX_MESSAGE:
        text = text[:MAX_MESSAGE] + f" ... ({len(text) - MAX_MESSAGE} more characters)"
    print(f"pkm-dhj: warning: {text}", file=sys.stderr)


def _error(text: str) -> None:
    """Print an error as one line (newlines folded, long texts cut)."""
    line = " ".join(text.split())
    if len(line) > MAX_MESSAGE:
        line = line[:MAX_MESSAGE] + f" ... ({len(line) - MAX_MESSAGE} more characters)"
    print(f"pkm-dhj: error: {line}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
