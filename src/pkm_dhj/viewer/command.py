"""``pkm-dhj view``: build the scene of a model, a pose or a sweep, serve it until Ctrl-C or write it as HTML."""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from .show import show_pose, show_sweep

if TYPE_CHECKING:
    from ..model import Mechanism
    from .scene import Scene


def parse_pose(mech: Mechanism, pose: Mapping | Sequence[str] | str) -> dict[str, float]:
    """Task coordinates [m, rad] from a mapping or from ``["z=636.4mm", "theta=20deg", ...]``.

    Raises:
        CoordinateError: a coordinate is missing or unknown, or a value unreadable.
    """
    from ..errors import CoordinateError
    from ..units import parse_pose as parse

    out = parse(pose)
    unknown = sorted(set(out) - set(mech.task))
    missing = [n for n in mech.task if n not in out]
    if unknown or missing:
        raise CoordinateError(
            f"{mech.name}: a pose (option --pose) needs the task coordinates {' '.join(mech.task)}; "
            f"missing {missing}, unknown {unknown}"
        )
    return out


def _model_of_sweep(sweep_path, ds) -> str:
    """The model file a sweep names (its ``model`` attribute), checked to exist."""
    from ..errors import SweepFileError

    model = ds.attrs.get("model")
    if not model:
        raise SweepFileError(
            "the sweep does not name its model (no attribute 'model'): "
            f"give the model file, pkm-dhj view MODEL --sweep {sweep_path}",
            str(sweep_path),
        )
    if not str(model).startswith("package://") and not Path(model).exists():
        raise SweepFileError(
            f"the sweep was made with the model {model}, which does not exist (any more): "
            f"give the model file, pkm-dhj view MODEL --sweep {sweep_path}",
            str(sweep_path),
        )
    return str(model)


def build_scene(
    model_path=None,
    pose=None,
    sweep_path=None,
    port: int | None = None,
    model_options=None,
    check_limits: bool = True,
    **options,
) -> Scene:
    """The scene of ``pkm-dhj view``: a pose, or a sweep (and, if given, a pose in it).

    ``model_path`` may be omitted with a sweep (its ``model`` attribute is used);
    ``model_options`` are the keyword arguments of :func:`pkm_dhj.load`.
    Extra options go to :func:`~pkm_dhj.viewer.show_sweep` or :func:`~pkm_dhj.viewer.show_pose`.

    Raises:
        OptionError: neither a model nor a sweep.
        SweepFileError: the sweep cannot be read, names no model, or was made with another model.
    """
    from ..configuration import solve_pose
    from ..errors import OptionError
    from ..model import load
    from ..results import open_sweep

    ds = open_sweep(sweep_path) if sweep_path is not None else None
    if model_path is None:
        if ds is None:
            raise OptionError("view needs a model file (argument MODEL), or a sweep that names its model (--sweep)")
        model_path = _model_of_sweep(sweep_path, ds)
    mech = load(model_path, **(model_options or {}))
    conf = None
    if pose is not None:
        conf = solve_pose(mech, start=None, check_limits=check_limits, **parse_pose(mech, pose))
    if ds is not None:
        return show_sweep(mech, ds, conf=conf, port=port, **options)
    return show_pose(mech, conf, port=port, **options)


def view(
    model_path=None,
    pose=None,
    sweep_path=None,
    html=None,
    open_browser: bool = False,
    port: int | None = None,
    out=None,
    model_options=None,
    check_limits: bool = True,
) -> int:
    """``pkm-dhj view``: serve the scene on 127.0.0.1 until Ctrl-C, or write it as HTML.

    Args:
        model_path: the URDF (optional with a sweep).
        pose: task coordinates, a mapping or ``["z=636.4mm", "theta=20deg", "psi=30deg"]``.
        sweep_path: a sweep saved by ``pkm-dhj sweep`` (NetCDF).
        html: write a self-contained HTML file there and return (no server left running).
        open_browser: open the page in the default browser.
        port: web server port (default: the first free from 7000).
        out: where to print (default: standard output).
        model_options: keyword arguments of :func:`pkm_dhj.load` (platform, task, actuated...).
        check_limits: refuse a pose that puts a joint outside its URDF limits (``--no-limits``: False).

    Returns:
        the exit status: 0 (written, or the server stopped by Ctrl-C, its normal end), or 1 when the server
        stopped by itself.
    """
    out = out if out is not None else sys.stdout
    scene = build_scene(model_path, pose, sweep_path, port=port, model_options=model_options, check_limits=check_limits)
    try:
        if html is not None:
            path = scene.save_html(html)
            print(
                f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB): open it in a browser, no server needed", file=out
            )
            return 0
        name = scene.mechanism.name if scene.mechanism is not None else "the scene"
        print(f"meshcat viewer of {name}: {scene.url}", file=out)
        print("(served on 127.0.0.1 only; press Ctrl-C to stop)", file=out, flush=True)
        if open_browser:
            scene.open()
        if threading.current_thread() is threading.main_thread():  # Ctrl-C stops it even when started with '&'
            import signal

            signal.signal(signal.SIGINT, signal.default_int_handler)
        try:
            while scene.server_running:
                time.sleep(0.5)
            print("pkm-dhj: error: the meshcat server stopped by itself", file=sys.stderr)
            return 1
        except KeyboardInterrupt:
            return 0
    finally:
        scene.close()
