"""Meshcat viewer: a mechanism at a pose, and kappa(J_pa) maps of sweeps, in the browser.

The scene is served by a meshcat server that this module starts on the
loopback interface only (``127.0.0.1``: meshcat's own server would also listen
on every other interface); a :class:`Scene` owns that server and stops it on
:meth:`Scene.close`.  The same scene exports to one self-contained HTML file
(meshcat's ``static_html``, with the viewer's JavaScript inlined), which opens
without a server or a network.

    >>> from pkm_dhj import viewer                                # doctest: +SKIP
    >>> scene = viewer.show_sweep(mech, open_sweep("sweep.nc"))   # doctest: +SKIP
    >>> scene.url, scene.save_html("sweep.html"); scene.close()   # doctest: +SKIP

What the scene holds (meshcat paths):

* ``/meshcat/pinocchio/visuals/<geometry>``: the URDF visuals, placed by
  Pinocchio's ``MeshcatVisualizer``.
* ``/meshcat/pkm/platform_frame``: the axes of the platform frame O'
  (x red, y green, z blue).
* ``/meshcat/pkm/sweep/points``: one point per solved pose of a sweep, coloured
  by kappa on a stated colour scale (default viridis, linear, from the smallest
  to the largest kappa of the sweep); ``/meshcat/pkm/sweep/failed``: the cells
  that failed, in red; ``/meshcat/pkm/sweep/guides``: outlines of the map;
  ``/meshcat/pkm/sweep/current``: the pose shown.
* ``/Cameras/default/rotated/<object>/legend``: the legend, a textured panel
  that moves with the camera.
* An animation (meshcat's *Animations* folder: play, or drag *time*) steps the
  mechanism through the solved poses of a sweep, one pose per frame; the
  platform and the marker take the kappa colour of each pose.

Where the sweep's poses are: at the positions of the platform reference point
O' when the sweep varies positions only (the tricept over x, y, z); otherwise
(the 3-RPS over z, theta, psi, whose O' barely moves) on a map of the task
coordinates beside the mechanism: radius ~ theta and angle = psi for the zxz
angles (other pairs: a square), stacked in layers by the other coordinates.

Units: metres and radians inside; the legend writes mm and degrees.
"""

from __future__ import annotations

import atexit
import contextlib
import io
import math
import os
import subprocess
import sys
import threading
import time
import uuid
from dataclasses import dataclass
from pathlib import Path

import numpy as np

LOCALHOST = "127.0.0.1"
FAILED_RGB = (0.84, 0.08, 0.10)  # failed cells: red, outside the viridis range
BACKGROUND_TOP = (1.0, 1.0, 1.0)
BACKGROUND_BOTTOM = (0.86, 0.88, 0.91)
AXIS_RGB = ((0.85, 0.1, 0.1), (0.1, 0.7, 0.1), (0.1, 0.2, 0.9))  # platform frame x, y, z
POSITION_NAMES = ("x", "y", "z")
MAX_FRAMES = 240
SERVER_START_TIMEOUT = 30.0  # [s]
REPLY_TIMEOUT_MS = 60000

ROOT = "/meshcat"
VISUALS = f"{ROOT}/pinocchio/visuals"
PKM = f"{ROOT}/pkm"
CAMERA = "/Cameras/default/rotated/<object>"
LEGEND = f"{CAMERA}/legend"
ANIMATION_NODE = "/pkm_animation"  # a top-level node created last, so the animation replays after the objects

_SYMBOLS = {"theta": "θ", "psi": "ψ", "phi": "φ", "roll": "roll", "pitch": "pitch", "yaw": "yaw"}


# ---------------------------------------------------------------------------
# the server (loopback only) and the scene that owns it
# ---------------------------------------------------------------------------


class _Server:
    """A meshcat server in a child process, listening on 127.0.0.1 only.

    The child stops by itself when this process goes away (its standard input
    closes).
    """

    def __init__(self, port: int | None = None):
        cmd = [sys.executable, "-u", "-m", "pkm_dhj.viewer", "--serve"]
        if port is not None:
            cmd += ["--port", str(int(port))]
        env = dict(os.environ)
        src = str(Path(__file__).resolve().parent.parent)
        env["PYTHONPATH"] = src + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
        self._stderr = _TempLog()
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self._stderr.file,
                                     env=env, start_new_session=True)
        try:
            self.zmq_url, self.web_url = self._read_urls()
        except BaseException:  # Ctrl-C during the start too: no server is left behind
            self.stop()
            raise

    def _read_urls(self) -> tuple[str, str]:
        import queue

        lines: queue.Queue = queue.Queue()
        threading.Thread(target=_forward_lines, args=(self.proc.stdout, lines), daemon=True).start()
        urls: dict[str, str] = {}
        deadline = time.monotonic() + SERVER_START_TIMEOUT
        while len(urls) < 2:
            left = deadline - time.monotonic()
            if left <= 0:
                break
            try:
                line = lines.get(timeout=min(left, 0.5))
            except queue.Empty:
                if self.proc.poll() is not None:
                    break
                continue
            if line is None:  # end of output: the server exited
                break
            key, _, value = line.partition("=")
            if key in ("zmq_url", "web_url"):
                urls[key] = value
        if len(urls) < 2:
            if self.proc.poll() is None:
                self.proc.kill()
            self.proc.wait()
            from .errors import ViewerError

            raise ViewerError(
                f"the meshcat server did not start (exit code {self.proc.returncode}): "
                f"{self._stderr.text().strip()[-2000:] or 'no message'}"
            )
        return urls["zmq_url"], urls["web_url"]

    @property
    def running(self) -> bool:
        return self.proc.poll() is None

    def stop(self) -> None:
        proc = self.proc
        if proc.poll() is None:
            with contextlib.suppress(OSError):
                proc.stdin.close()  # the server's watchdog exits on end of input
            try:
                proc.wait(timeout=3)
            except subprocess.TimeoutExpired:
                proc.terminate()
                try:
                    proc.wait(timeout=3)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
        for stream in (proc.stdin, proc.stdout):
            with contextlib.suppress(OSError, ValueError):
                stream.close()
        self._stderr.close()


class _TempLog:
    """The server's standard error, kept in a temporary file for error messages."""

    def __init__(self):
        import tempfile

        self.file = tempfile.TemporaryFile()

    def text(self) -> str:
        with contextlib.suppress(OSError, ValueError):
            self.file.seek(0)
            return self.file.read().decode("utf-8", "replace")
        return ""

    def close(self) -> None:
        with contextlib.suppress(OSError):
            self.file.close()


def _forward_lines(stream, lines) -> None:
    """Pass the server's output lines to ``lines`` (None at the end), so that its pipe never fills."""
    with contextlib.suppress(OSError, ValueError):
        for raw in stream:
            lines.put(raw.decode("utf-8", "replace").strip())
    lines.put(None)


class _Lowered:
    """A meshcat command already in its wire form."""

    def __init__(self, data: dict):
        self.data = data

    def lower(self) -> dict:
        return self.data


def _recording_window(zmq_url: str):
    """A meshcat ``ViewerWindow`` on ``zmq_url`` that also records what it sends."""
    import zmq
    from meshcat.visualizer import ViewerWindow

    class RecordingWindow(ViewerWindow):
        def __init__(self, url):
            self.record: dict[str, dict] = {}
            self.animation: dict | None = None
            with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL; the caller decides
                super().__init__(zmq_url=url, start_server=False, server_args=[])

        def connect_zmq(self):
            old = getattr(self, "zmq_socket", None)
            super().connect_zmq()
            self.zmq_socket.setsockopt(zmq.RCVTIMEO, REPLY_TIMEOUT_MS)
            self.zmq_socket.setsockopt(zmq.LINGER, 0)
            if old is not None:
                old.close(linger=0)

        def send(self, command):
            data = command.lower()
            self._keep(data)
            super().send(_Lowered(data))

        def _keep(self, data: dict) -> None:
            kind, path = data["type"], data.get("path", "")
            if kind == "set_animation":
                self.animation = data
                return
            if kind == "delete":
                prefix = path.rstrip("/") + "/"
                for key in [k for k in self.record if k == path or k.startswith(prefix)]:
                    del self.record[key]
                return
            node = self.record.setdefault(path, {"object": None, "transform": None, "properties": {}})
            if kind == "set_object":
                node["object"] = data["object"]
                node["properties"] = {}
            elif kind == "set_transform":
                node["transform"] = data["matrix"]
            elif kind == "set_property":
                node["properties"][data["property"]] = data["value"]

        def close(self):
            with contextlib.suppress(Exception):
                self.zmq_socket.close(linger=0)

    return RecordingWindow(zmq_url)


class Scene:
    """A meshcat scene served on 127.0.0.1, with what was drawn in it.

    Attributes:
        vis: the ``meshcat.Visualizer`` (draw more with ``scene.vis["path"]``).
        url: the page to open in a browser, ``http://127.0.0.1:PORT/static/``.
        robot: Pinocchio's ``MeshcatVisualizer`` of the mechanism, once shown.
        mechanism: the mechanism shown, or ``None``.
        legend_lines: the text of the legend.
        kappa: kappa of the pose shown (``inf`` at a singularity), or ``None``.
        colour_scale: the :class:`ColourScale` of a sweep, or ``None``.
        layout: the :class:`SweepLayout` of a sweep, or ``None``.
        animation_cells: the sweep cells (flat indices, C order of ``ds["kappa"]``)
            of the animation frames, in order.
    """

    def __init__(self, port: int | None = None):
        import warnings

        with warnings.catch_warnings():  # meshcat 0.3.2 imports the deprecated zmq.eventloop.ioloop
            warnings.simplefilter("ignore", DeprecationWarning)
            import meshcat
            import meshcat.visualizer  # noqa: F401

        self._server = _Server(port)
        try:
            self._window = _recording_window(self._server.zmq_url)
            self.vis = meshcat.Visualizer(window=self._window)
        except BaseException:
            self._server.stop()
            raise
        self.url: str = self._server.web_url
        self.robot = None
        self.mechanism = None
        self.legend_lines: tuple[str, ...] = ()
        self.kappa: float | None = None
        self.colour_scale: ColourScale | None = None
        self.layout: SweepLayout | None = None
        self.animation_cells = np.zeros(0, int)
        self._closed = False
        atexit.register(self.close)
        self.send("set_property", "/Background", property="top_color", value=list(BACKGROUND_TOP))
        self.send("set_property", "/Background", property="bottom_color", value=list(BACKGROUND_BOTTOM))

    # ----- what is in the scene ------------------------------------------
    @property
    def record(self) -> dict[str, dict]:
        """Every path drawn: ``{"object": lowered object or None, "transform": ..., "properties": {...}}``."""
        return self._window.record

    @property
    def animation(self) -> dict | None:
        """The last animation command sent (lowered), or ``None``."""
        return self._window.animation

    def objects(self, prefix: str = "") -> dict[str, str]:
        """Paths under ``prefix`` that hold an object, with the object's three.js type."""
        return {path: node["object"]["object"]["type"] for path, node in self.record.items()
                if node["object"] is not None and path.startswith(prefix)}

    # ----- output -----------------------------------------------------------
    def html(self) -> str:
        """The scene as one self-contained HTML page (meshcat's ``static_html``)."""
        self._check_open()
        return self.vis.static_html()

    def save_html(self, path) -> Path:
        """Write :meth:`html` to ``path``; returns the path."""
        path = Path(path)
        path.write_text(self.html(), encoding="utf-8")
        return path

    def open(self) -> Scene:
        """Open :attr:`url` in the default web browser."""
        import webbrowser

        webbrowser.open(self.url, new=2)
        return self

    @property
    def server_running(self) -> bool:
        return self._server.running

    @property
    def server_pid(self) -> int:
        return self._server.proc.pid

    def close(self) -> None:
        """Stop the server (idempotent)."""
        if self._closed:
            return
        self._closed = True
        self._window.close()
        self._server.stop()
        with contextlib.suppress(Exception):
            atexit.unregister(self.close)

    def __enter__(self) -> Scene:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self._closed else self.url
        what = self.mechanism.name if self.mechanism is not None else "empty"
        return f"Scene({what}, {state})"

    # ----- drawing ------------------------------------------------------------
    def send(self, kind: str, path: str, **fields) -> None:
        """Send one meshcat command (``set_object``, ``set_transform``, ``set_property``, ``delete``)."""
        self._check_open()
        self._window.send(_Lowered({"type": kind, "path": path, **fields}))

    def set_object(self, path: str, obj: dict) -> None:
        self.send("set_object", path, object=obj)

    def set_transform(self, path: str, T: np.ndarray) -> None:
        self.send("set_transform", path, matrix=[float(v) for v in np.asarray(T, float).T.ravel()])

    def delete(self, path: str) -> None:
        self.send("delete", path)

    def _check_open(self) -> None:
        if self._closed:
            from .errors import ViewerError

            raise ViewerError("this scene is closed: its meshcat server was stopped")


def export_html(scene: Scene, path) -> Path:
    """Write the scene as a self-contained HTML file (openable without a server)."""
    return scene.save_html(path)


# ---------------------------------------------------------------------------
# three.js objects in meshcat's wire form
# ---------------------------------------------------------------------------


def _uuid() -> str:
    return str(uuid.uuid4())


def _hex(rgb) -> int:
    r, g, b = (int(round(255 * float(np.clip(c, 0.0, 1.0)))) for c in rgb[:3])
    return (r << 16) + (g << 8) + b


def _object(geometry: dict, material: dict, kind: str = "Mesh", matrix=None, textures=(), images=(), **extra) -> dict:
    geometry = {"uuid": _uuid(), **geometry}
    material = {"uuid": _uuid(), **material}
    obj = {"uuid": _uuid(), "type": kind, "geometry": geometry["uuid"], "material": material["uuid"],
           "matrix": list(np.eye(4).ravel() if matrix is None else np.asarray(matrix, float).T.ravel()), **extra}
    data = {"metadata": {"version": 4.5, "type": "Object"}, "geometries": [geometry], "materials": [material],
            "object": obj}
    if textures:
        data["textures"] = list(textures)
    if images:
        data["images"] = list(images)
    return data


def _lambert(rgb, opacity: float = 1.0) -> dict:
    return {"type": "MeshLambertMaterial", "color": _hex(rgb), "transparent": opacity < 1.0, "opacity": opacity,
            "side": 2}


def _sphere(radius: float, rgb, opacity: float = 1.0) -> dict:
    return _object({"type": "SphereGeometry", "radius": float(radius), "widthSegments": 24, "heightSegments": 16},
                   _lambert(rgb, opacity))


def _cylinder_along(axis: int, length: float, radius: float, rgb) -> dict:
    """A cylinder from the origin along x, y or z (three.js cylinders run along y)."""
    T = np.eye(4)
    if axis == 0:
        T[:3, :3] = [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]  # y -> x
    elif axis == 2:
        T[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]  # y -> z
    T[:3, 3] = 0.5 * length * np.eye(3)[axis]
    return _object({"type": "CylinderGeometry", "radiusTop": float(radius), "radiusBottom": float(radius),
                    "height": float(length), "radialSegments": 16}, _lambert(rgb), matrix=T)


def _points(positions: np.ndarray, colours: np.ndarray, size: float, name: str) -> dict:
    """A three.js ``Points`` object: one vertex and one colour per point [m], [0..1]."""
    from meshcat.geometry import pack_numpy_array

    attributes = {"position": pack_numpy_array(np.ascontiguousarray(positions, np.float32).T),
                  "color": pack_numpy_array(np.ascontiguousarray(colours, np.float32).T)}
    return _object({"type": "BufferGeometry", "data": {"attributes": attributes}},
                   {"type": "PointsMaterial", "color": 0xFFFFFF, "size": float(size), "vertexColors": True,
                    "sizeAttenuation": True},
                   kind="Points", name=name)


def _segments(segments: np.ndarray, rgb, opacity: float = 0.6) -> dict:
    """Line segments (M, 2, 3) [m]."""
    from meshcat.geometry import pack_numpy_array

    vertices = np.asarray(segments, float).reshape(-1, 3)
    return _object({"type": "BufferGeometry",
                    "data": {"attributes": {"position": pack_numpy_array(vertices.astype(np.float32).T)}}},
                   {"type": "LineBasicMaterial", "color": _hex(rgb), "linewidth": 1.0, "transparent": opacity < 1,
                    "opacity": opacity},
                   kind="LineSegments")


def _loops(loops: list[np.ndarray]) -> np.ndarray:
    """Closed polylines (each (M, 3)) as segments (K, 2, 3); a two-point polyline is one segment."""
    out = [np.stack([p[:-1], p[1:]], axis=1) if len(p) == 2 else np.stack([p, np.roll(p, -1, axis=0)], axis=1)
           for p in loops]
    return np.concatenate(out) if out else np.zeros((0, 2, 3))


def _image_panel(png: bytes, width: float, height: float, matrix: np.ndarray) -> dict:
    """A plane showing a PNG, drawn over everything (for the legend)."""
    import base64

    image = {"uuid": _uuid(), "url": "data:image/png;base64," + base64.b64encode(png).decode("ascii")}
    texture = {"uuid": _uuid(), "image": image["uuid"], "wrap": [1001, 1001], "repeat": [1, 1],
               "minFilter": 1006, "magFilter": 1006, "generateMipmaps": False}
    material = {"type": "MeshBasicMaterial", "color": 0xFFFFFF, "map": texture["uuid"], "transparent": True,
                "opacity": 1.0, "depthTest": False, "depthWrite": False, "side": 2}
    return _object({"type": "PlaneGeometry", "width": float(width), "height": float(height), "widthSegments": 1,
                    "heightSegments": 1}, material, matrix=matrix, textures=[texture], images=[image],
                   renderOrder=1000, name="legend")


# ---------------------------------------------------------------------------
# colours
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class ColourScale:
    """How kappa maps to colour: a matplotlib colormap over ``[vmin, vmax]``, linear or log."""

    cmap: str
    vmin: float
    vmax: float
    log: bool = False

    def normalise(self, kappa) -> np.ndarray:
        """Position of kappa on the scale, clipped to [0, 1] (NaN stays NaN)."""
        k = np.asarray(kappa, float)
        lo, hi = self.vmin, self.vmax
        if self.log:
            k, lo, hi = np.log(k), math.log(lo), math.log(hi)
        if not hi > lo:
            return np.where(np.isnan(k), np.nan, 0.5)
        return np.clip((k - lo) / (hi - lo), 0.0, 1.0)

    def rgb(self, kappa) -> np.ndarray:
        """Colours (..., 3) in [0, 1] of kappa values; NaN (failed) gets :meth:`failed_rgb`."""
        import matplotlib

        u = self.normalise(kappa)
        out = np.asarray(matplotlib.colormaps[self.cmap](np.nan_to_num(u, nan=0.0)), float)[..., :3]
        out[np.isnan(u)] = self.failed_rgb()
        return out

    def failed_rgb(self) -> tuple[float, float, float]:
        """The colour of failed cells: of red, magenta, grey and black, the farthest from the colormap."""
        import matplotlib

        ramp = np.asarray(matplotlib.colormaps[self.cmap](np.linspace(0, 1, 256)), float)[:, :3]
        candidates = (FAILED_RGB, (0.9, 0.0, 0.9), (0.5, 0.5, 0.5), (0.0, 0.0, 0.0))
        distance = [np.abs(ramp - np.array(c)).max(axis=1).min() for c in candidates]
        if distance[0] >= 0.5:  # red stands out (viridis, cividis, ...)
            return FAILED_RGB
        return candidates[int(np.argmax(distance))]

    def describe(self) -> str:
        return f"{self.cmap}, {'log' if self.log else 'linear'} scale, κ = {self.vmin:.4g} … {self.vmax:.4g}"


def colour_scale(kappa, cmap: str = "viridis", scale: str = "auto", vmin: float | None = None,
                 vmax: float | None = None) -> ColourScale:
    """The colour scale of a set of kappa values (NaN ignored).

    ``scale`` is ``"linear"``, ``"log"`` or ``"auto"`` (log when the largest
    kappa is more than 100 times the smallest).  The range defaults to the
    smallest and largest finite kappa.
    """
    k = np.asarray(kappa, float)
    k = k[np.isfinite(k)]
    lo = float(k.min()) if vmin is None and k.size else (1.0 if vmin is None else float(vmin))
    hi = float(k.max()) if vmax is None and k.size else (lo if vmax is None else float(vmax))
    if scale not in ("auto", "linear", "log"):
        raise ValueError(f"colour scale '{scale}': expected 'linear', 'log' or 'auto'")
    log = scale == "log" or (scale == "auto" and lo > 0 and hi / lo > 100.0)
    if log and lo <= 0:
        raise ValueError(f"a log colour scale needs kappa > 0; the range starts at {lo}")
    return ColourScale(cmap, lo, hi, log)


# ---------------------------------------------------------------------------
# where the poses of a sweep go in the scene
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class SweepLayout:
    """Where each cell of a sweep is drawn.

    Attributes:
        kind: ``"positions"`` (at O') or ``"map"`` (a map of the task coordinates).
        positions: (N, 3) [m], one per cell in C order of ``ds["kappa"]``.
        point_size: size of a point [m].
        description: what the map shows, for the legend.
        guides: closed polylines (M, 3) [m] outlining the map.
    """

    kind: str
    positions: np.ndarray
    point_size: float
    description: tuple[str, ...]
    guides: tuple[np.ndarray, ...]
    _place: object = None

    def position_of(self, task: dict[str, float]) -> np.ndarray:
        """Where a pose with these task coordinates [m, rad] (and O' for ``"positions"``) goes."""
        return self._place(task)


def _cells(ds) -> tuple[tuple[str, ...], dict[str, np.ndarray]]:
    """Task coordinate names and their value at every cell (N,), C order of ``ds["kappa"]``."""
    kappa = ds["kappa"]
    names = tuple(str(ds.attrs.get("task_coordinates", " ".join(kappa.dims))).split())
    values = {}
    for name in names:
        if name in ds.variables:
            values[name] = np.asarray(ds[name].broadcast_like(kappa).transpose(*kappa.dims).values, float).ravel()
    return names, values


def _cell_array(ds, name: str, inner: str) -> np.ndarray:
    kappa = ds["kappa"]
    var = ds[name].transpose(*kappa.dims, inner)
    return np.asarray(var.values, float).reshape(kappa.size, var.shape[-1])


def _format_value(name: str, value: float) -> str:
    if name in POSITION_NAMES:
        return f"{value * 1e3:.4g} mm"
    return f"{math.degrees(value):.4g}°"


def _range_text(name: str, levels: np.ndarray) -> str:
    if levels.size == 1:
        return f"{_SYMBOLS.get(name, name)} = {_format_value(name, float(levels[0]))}"
    return (f"{_SYMBOLS.get(name, name)} = {_format_value(name, float(levels[0]))} … "
            f"{_format_value(name, float(levels[-1]))} ({levels.size} values)")


def sweep_layout(mech, ds, layout: str = "auto", anchor=None, size: float | None = None) -> SweepLayout:
    """Where to draw each cell of a sweep.

    Args:
        mech: the mechanism of the sweep.
        ds: the sweep dataset.
        layout: ``"positions"`` (points at O'), ``"map"`` (map of the task
            coordinates) or ``"auto"``: positions when the sweep varies
            position coordinates only, else the map.
        anchor: (3,) centre of the bottom of the map [m] (default: beside the
            origin).
        size: radius of the map [m] (default: the mechanism's length scale / 2).
    """
    names, values = _cells(ds)
    levels = {n: np.unique(v[np.isfinite(v)]) for n, v in values.items()}
    varying = [n for n in names if n in levels and levels[n].size > 1]
    if layout == "auto":
        layout = "positions" if varying and all(n in POSITION_NAMES for n in varying) else "map"
    if layout == "positions":
        return _positions_layout(mech, ds, names, values, levels, varying)
    if layout != "map":
        raise ValueError(f"layout '{layout}': expected 'positions', 'map' or 'auto'")
    size = float(size if size is not None else 0.5 * max(mech.length_scale, 1e-3))
    anchor = np.zeros(3) if anchor is None else np.asarray(anchor, float)
    return _map_layout(ds, names, values, levels, varying, anchor, size)


def _positions_layout(mech, ds, names, values, levels, varying) -> SweepLayout:
    pose = _cell_array(ds, "pose", "pose_coordinate")[:, :3]
    fill = np.nanmean(pose, axis=0) if np.isfinite(pose).any() else np.zeros(3)
    fill = np.where(np.isfinite(fill), fill, 0.0)
    target = np.tile(fill, (pose.shape[0], 1))
    for k, c in enumerate(POSITION_NAMES):
        if c in values:
            target[:, k] = values[c]
    positions = np.where(np.isfinite(pose), pose, target)  # failed cells: at their target position
    steps = [float(np.min(np.diff(levels[n]))) for n in varying]
    size = 0.25 * min(steps) if steps else 0.02 * mech.length_scale

    def place(task):
        p = fill.copy()
        for k, c in enumerate(POSITION_NAMES):
            if c in task:
                p[k] = task[c]
        return p

    description = ("points: O' (platform reference point) of each pose",
                   *(_range_text(n, levels[n]) for n in varying))
    return SweepLayout("positions", positions, size, description, (), place)


def _map_layout(ds, names, values, levels, varying, anchor, R) -> SweepLayout:
    orientation = str(ds.attrs.get("orientation", ""))
    polar = orientation == "zxz" and "theta" in levels and "psi" in levels
    if polar:
        planar = ["theta", "psi"]
    else:
        planar = [n for n in varying][:2]
        planar += [n for n in names if n in levels and n not in planar][: 2 - len(planar)]
    rest = [n for n in varying if n not in planar]
    sizes = [levels[n].size for n in rest]
    n_layers = int(np.prod(sizes)) if rest else 1
    H = min(3.0, max(1.4, 0.7 * (n_layers - 1))) * R if n_layers > 1 else 0.0  # layers 0.7 R apart or more
    theta_max = float(np.max(np.abs(levels["theta"]))) if polar else 0.0

    def unit(name, v):  # [-1, 1] over the name's range
        lv = levels[name]
        lo, hi = float(lv[0]), float(lv[-1])
        return np.zeros_like(v) if hi <= lo else 2.0 * (v - lo) / (hi - lo) - 1.0

    def layer(task_or_cells) -> np.ndarray:
        flat = 0.0
        for n, m in zip(rest, sizes, strict=True):
            flat = flat * m + np.interp(np.asarray(task_or_cells[n], float), levels[n], np.arange(m))
        return np.asarray(flat, float) / max(n_layers - 1, 1)

    def place_many(v: dict) -> np.ndarray:
        count = np.asarray(next(iter(v.values()))).shape
        if polar:
            r = R * np.asarray(v["theta"], float) / theta_max if theta_max > 0 else np.zeros(count)
            x, y = r * np.cos(v["psi"]), r * np.sin(v["psi"])
        else:
            x = R * unit(planar[0], np.asarray(v[planar[0]], float)) if planar else np.zeros(count)
            y = R * unit(planar[1], np.asarray(v[planar[1]], float)) if len(planar) > 1 else np.zeros(count)
        z = H * layer(v) if rest else np.zeros(count)
        return np.stack([x, y, z], axis=-1) + anchor

    positions = place_many(values)
    # point size: a fraction of the smallest spacing of the map
    spacing = []
    if polar:
        if levels["theta"].size > 1:
            spacing.append(R * float(np.min(np.diff(levels["theta"]))) / theta_max)
        psi = levels["psi"]
        if psi.size > 1:
            spacing.append(R * float(np.min(np.diff(psi))))
    else:
        for n in planar:
            if levels[n].size > 1:
                lv = levels[n]
                spacing.append(2 * R * float(np.min(np.diff(lv))) / float(lv[-1] - lv[0]))
    point_size = max(0.5 * min(spacing), 0.01 * R) if spacing else 0.05 * R

    heights = np.linspace(0.0, H, n_layers) if n_layers <= 12 else np.array([0.0, H])
    t = np.linspace(0.0, 2 * math.pi, 64, endpoint=False)
    guides = []
    for h in heights:
        if polar:
            guides.append(anchor + np.stack([R * np.cos(t), R * np.sin(t), np.full_like(t, h)], axis=1))
        else:
            guides.append(anchor + np.array([[-R, -R, h], [R, -R, h], [R, R, h], [-R, R, h]]))
    if polar:
        guides.append(anchor + np.array([[0.0, 0.0, 0.0], [R, 0.0, 0.0]]))  # psi = 0
    description = ["points: a map of the task coordinates beside the mechanism"]
    if polar:
        description.append(f"radius ∝ {_range_text('theta', levels['theta'])}")
        description.append(f"angle = {_range_text('psi', levels['psi'])} (from the line to +x)")
    else:
        for axis, n in zip(("x", "y"), planar, strict=False):
            description.append(f"{axis} axis: {_range_text(n, levels[n])}")
    if rest:
        description.append("layers, bottom to top: " + ", then ".join(_range_text(n, levels[n]) for n in rest))
    fixed = [n for n in names if n in levels and levels[n].size == 1 and n not in planar]
    description += [_range_text(n, levels[n]) for n in fixed]
    return SweepLayout("map", positions, point_size, tuple(description), tuple(guides),
                       lambda task: place_many({k: np.asarray(v, float) for k, v in task.items()}))


# ---------------------------------------------------------------------------
# mechanism configurations
# ---------------------------------------------------------------------------


def pinocchio_q(mech, theta, R_world_platform, p_world_Oprime) -> np.ndarray:
    """Pinocchio configuration vector from joint values and the platform pose, as stored in a sweep.

    See :func:`pkm_dhj.configuration.pinocchio_configuration`.
    """
    from .configuration import pinocchio_configuration

    return pinocchio_configuration(mech, theta, R_world_platform, p_world_Oprime)


def _platform_link(mech) -> str:
    """Name of the platform link (``<pkm:platform link=...>``)."""
    return mech.platform_link


def _solve_reference(mech):
    """The configuration at q = 0 (all actuators at zero displacement)."""
    from .configuration import solve_forward

    return solve_forward(mech, **{name: 0.0 for name in mech.actuator_names})


def _kappa_of(conf, spec=None) -> tuple[float, str]:
    from .errors import SingularityError

    try:
        d = conf.dexterity(spec)
    except SingularityError as exc:
        return math.inf, f"singular ({getattr(exc, 'kind', '') or exc})"
    rows = f", rows {' '.join(d.rows)}" if d.rows else ""
    return float(d.kappa), f"{d.method}{rows}"


def _describe_pose(conf) -> str:
    return ", ".join(f"{_SYMBOLS.get(k, k)} = {_format_value(k, v)}" for k, v in conf.task_coordinates.items())


# ---------------------------------------------------------------------------
# building scenes
# ---------------------------------------------------------------------------


def geometry_model(mech, kind=None):
    """Pinocchio visual (or collision) geometry of the mechanism's URDF, meshes found beside the file."""
    import pinocchio as pin

    kind = pin.GeometryType.VISUAL if kind is None else kind
    dirs = [str(Path(mech.source).resolve().parent)] if Path(mech.source).exists() else []
    return pin.buildGeomFromUrdfString(mech.model, mech.xml, kind, package_dirs=dirs)


def _reset(scene: Scene, mech):
    """Clear what a previous show_* drew and (re)load the URDF visuals; returns Pinocchio's visualizer."""
    from pinocchio.visualize import MeshcatVisualizer

    for path in (f"{ROOT}/pinocchio", PKM, LEGEND, ANIMATION_NODE):
        if any(p == path or p.startswith(path + "/") for p in scene.record):
            scene.delete(path)
    if scene.animation is not None and scene.animation["animations"]:  # stop it in open browsers too
        scene.send("set_animation", ANIMATION_NODE, animations=[], options={"play": False})
    robot = MeshcatVisualizer(mech.model, None, geometry_model(mech))
    robot.initViewer(viewer=scene.vis, open=False, loadModel=False)
    robot.loadViewerModel(rootNodeName="pinocchio")
    scene.robot, scene.mechanism = robot, mech
    scene.animation_cells = np.zeros(0, int)
    return robot


def _platform_visuals(mech, robot) -> list[str]:
    """Scene paths of the visuals of the platform link."""
    link = _platform_link(mech)
    frames = mech.model.frames
    return [f"{VISUALS}/{g.name}" for g in robot.visual_model.geometryObjects if frames[g.parentFrame].name == link]


def _visual_placements(robot, q) -> dict[str, np.ndarray]:
    """World transforms (4, 4) of every visual at configuration q."""
    import pinocchio as pin

    pin.forwardKinematics(robot.model, robot.data, q)
    pin.updateGeometryPlacements(robot.model, robot.data, robot.visual_model, robot.visual_data)
    return {f"{VISUALS}/{g.name}": robot.visual_data.oMg[k].homogeneous
            for k, g in enumerate(robot.visual_model.geometryObjects)}


def _draw_platform_frame(scene: Scene, T_world_platform: np.ndarray, length: float) -> None:
    base = f"{PKM}/platform_frame"
    for axis, name in enumerate("xyz"):
        scene.set_object(f"{base}/{name}", _cylinder_along(axis, length, 0.04 * length, AXIS_RGB[axis]))
    scene.set_object(f"{base}/origin", _sphere(0.07 * length, (0.1, 0.1, 0.1)))
    scene.set_transform(base, T_world_platform)


def _floor_height(placements: dict[str, np.ndarray]) -> float:
    """Just below the lowest visual origin [m]."""
    return float(min(T[2, 3] for T in placements.values())) - 0.006


def _mechanism_box(placements: dict[str, np.ndarray], length_scale: float) -> np.ndarray:
    p = np.array([T[:3, 3] for T in placements.values()]).reshape(-1, 3)
    pad = 0.15 * length_scale
    return np.array([p.min(axis=0) - pad, p.max(axis=0) + pad])


def _frame_camera(scene: Scene, box: np.ndarray, ground: float) -> None:
    """Centre the scene on the orbit target (the origin), draw a floor grid and aim the camera at ``box``.

    Meshcat's own grid and axes (at the orbit target) are hidden.
    """
    radius = 0.5 * float(np.linalg.norm(box[1] - box[0]))
    direction = np.array([1.0, -0.45, 0.42])
    direction /= np.linalg.norm(direction)
    right = np.cross(-direction, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    # the orbit target, a little above and left of the centre: the scene sits below and right of the legend
    target = box.mean(axis=0) + radius * (0.15 * np.array([0.0, 0.0, 1.0]) - 0.12 * right)
    shift = np.eye(4)
    shift[:3, 3] = -target
    scene.set_transform(ROOT, shift)
    scene.send("set_property", "/Grid", property="visible", value=False)
    scene.send("set_property", "/Axes", property="visible", value=False)
    step = 10 ** math.floor(math.log10(max(radius, 1e-3) / 2))  # 0.1 m for a mechanism of about 1 m
    lo = np.floor(box[0, :2] / step - 1) * step
    hi = np.ceil(box[1, :2] / step + 1) * step
    xs, ys = np.arange(lo[0], hi[0] + step / 2, step), np.arange(lo[1], hi[1] + step / 2, step)
    lines = [[[x, ys[0], ground], [x, ys[-1], ground]] for x in xs] + [[[xs[0], y, ground], [xs[-1], y, ground]]
                                                                       for y in ys]
    scene.set_object(f"{PKM}/floor", _segments(np.array(lines), (0.55, 0.57, 0.6), opacity=0.5))
    eye = direction * (1.15 * radius / math.sin(math.radians(37.5)))
    # meshcat's camera lives in a frame rotated by +90 deg about x (three.js y up): local = (x, z, -y)
    scene.send("set_property", CAMERA, property="position", value=[float(eye[0]), float(eye[2]), float(-eye[1])])


def _legend_png(title: str, lines, scale: ColourScale | None = None, failed: str | None = None,
                big: str | None = None) -> bytes:
    """The legend as a PNG: title, optional big line, colour bar with its range, failed entry, notes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    width, dpi, margin = 5.6, 100, 0.14  # [in]
    rows = [("title", title, 0.34)]
    if big:
        rows.append(("big", big, 0.42))
    if scale is not None:
        rows.append(("bar", None, 0.80))
    if failed:
        rows.append(("failed", failed, 0.27))
    rows += [("text", t, 0.25) for t in lines]
    height = 2 * margin + sum(h for *_, h in rows)
    fig = Figure(figsize=(width, height), dpi=dpi, facecolor=(1, 1, 1, 0.9))
    FigureCanvasAgg(fig)
    fig.patches.append(Rectangle((0, 0), 1, 1, transform=fig.transFigure, fill=False, edgecolor="0.5", lw=2))

    def at(x_in, y_in):  # figure fraction of a point given in inches from the top left
        return x_in / width, 1 - y_in / height

    y = margin
    for kind, text, h in rows:
        if kind == "title":
            fig.text(*at(margin, y), text, fontsize=12.5, fontweight="bold", va="top")
        elif kind == "big":
            fig.text(*at(margin, y), text, fontsize=18, fontweight="bold", va="top")
        elif kind == "bar":
            x0, x1 = at(0.35, y + 0.26)[0], at(width - 0.35, 0)[0]
            ax = fig.add_axes((x0, at(0, y + 0.28)[1], x1 - x0, 0.24 / height))
            hi = scale.vmax if scale.vmax > scale.vmin else scale.vmin * (1 + 1e-9) + 1e-12
            edges = (np.geomspace if scale.log else np.linspace)(scale.vmin, hi, 257)
            ax.pcolormesh(edges, [0, 1], np.linspace(0, 1, 256)[None, :], cmap=scale.cmap, norm=Normalize(0, 1),
                          shading="flat")
            ax.set_xscale("log" if scale.log else "linear")
            ax.set_xlim(edges[0], edges[-1])
            ax.set_yticks([])
            ticks = [scale.vmin, scale.vmax] if scale.vmax > scale.vmin else [scale.vmin]
            ax.set_xticks(ticks, [f"{t:.4g}" for t in ticks], fontsize=11)
            ax.minorticks_off()
            ax.tick_params(length=3, pad=1)
            fig.text(*at(width / 2, y + 0.54), scale.describe(), fontsize=11, ha="center", va="top")
        elif kind == "failed":
            fig.patches.append(Rectangle(at(margin, y + 0.19), 0.17 / width, 0.17 / height,
                                         transform=fig.transFigure,
                                         facecolor=scale.failed_rgb() if scale is not None else FAILED_RGB,
                                         edgecolor="none"))
            fig.text(*at(margin + 0.25, y), text, fontsize=11, va="top")
        else:
            fig.text(*at(margin, y), text, fontsize=11, va="top")
        y += h
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, facecolor=fig.get_facecolor())
    return buf.getvalue()


def _draw_legend(scene: Scene, png: bytes) -> None:
    """The legend panel, fixed in the top left corner of the view (it moves with the camera)."""
    from PIL import Image

    w_px, h_px = Image.open(io.BytesIO(png)).size
    width = 0.8  # camera-local units at distance 1 (the view is 2 tan(75 deg / 2) = 1.53 high)
    height = width * h_px / w_px
    if height > 1.3:
        width, height = width * 1.3 / height, 1.3
    T = np.eye(4)
    T[:3, 3] = [-0.99 + width / 2, 0.74 - height / 2, -1.0]
    scene.set_object(LEGEND, _image_panel(png, width, height, T))


def show_pose(mech, conf=None, scene: Scene | None = None, *, legend: bool = True, port: int | None = None) -> Scene:
    """Show the mechanism at a solved pose, its platform frame and kappa of that pose.

    Args:
        mech: the mechanism.
        conf: a :class:`pkm_dhj.Configuration` (default: the reference
            configuration q = 0).
        scene: draw into this scene (default: a new one, with its own server).
        legend: draw the legend panel (model, pose, kappa).
        port: port of the new scene's web server (default: the first free from 7000).

    Returns:
        the :class:`Scene`; call ``close()`` to stop its server.
    """
    owned = scene is None
    if conf is not None and conf.mechanism is not mech:
        from .errors import CoordinateError

        raise CoordinateError(f"the configuration belongs to '{conf.mechanism.name}', not to '{mech.name}'")
    scene = Scene(port) if owned else scene
    try:
        conf = conf if conf is not None else _solve_reference(mech)
        robot = _reset(scene, mech)
        q = conf.pinocchio_q()
        robot.display(q)
        placements = _visual_placements(robot, q)
        _draw_platform_frame(scene, conf.T_world_platform.homogeneous, 0.3 * mech.length_scale)
        kappa, how = _kappa_of(conf)
        scene.kappa, scene.colour_scale, scene.layout = kappa, None, None
        big = f"κ(J_pa) = {kappa:.5g}" if math.isfinite(kappa) else "κ(J_pa) = ∞"
        scene.legend_lines = (f"{mech.name} at {_describe_pose(conf)}", big, how,
                              "platform frame O': x red, y green, z blue")
        if legend:
            _draw_legend(scene, _legend_png(scene.legend_lines[0], scene.legend_lines[2:], big=big))
        box = _mechanism_box(placements, mech.length_scale)
        _frame_camera(scene, box, _floor_height(placements))
    except BaseException:
        if owned:
            scene.close()
        raise
    return scene


def show_sweep(mech, ds, scene: Scene | None = None, *, conf=None, layout: str = "auto", cmap: str = "viridis",
               scale: str = "auto", vmin: float | None = None, vmax: float | None = None, legend: bool = True,
               animate: bool = True, max_frames: int = MAX_FRAMES, fps: float = 4.0,
               port: int | None = None) -> Scene:
    """Show the poses of a sweep coloured by kappa, with the mechanism, a legend and an animation.

    Args:
        mech: the mechanism the sweep was made with.
        ds: the sweep (``pkm_dhj.workspace.sweep`` or ``open_sweep``).
        scene: draw into this scene (default: a new one, with its own server).
        conf: the pose to show the mechanism at (default: the solved cell
            nearest the middle of the grid).
        layout: ``"auto"``, ``"positions"`` or ``"map"``, see :func:`sweep_layout`.
        cmap, scale, vmin, vmax: the colour scale, see :func:`colour_scale`.
        legend: draw the legend panel.
        animate: add an animation stepping through the solved poses (at most
            ``max_frames``, evenly chosen, ``fps`` poses per second).
        port: port of the new scene's web server.

    Returns:
        the :class:`Scene`; call ``close()`` to stop its server.
    """
    _check_sweep(mech, ds)
    _check_options(mech, conf, cmap, layout, max_frames, fps)
    owned = scene is None
    scene = Scene(port) if owned else scene
    try:
        _build_sweep(scene, mech, ds, conf, layout, cmap, scale, vmin, vmax, legend, animate, max_frames, fps)
    except BaseException:
        if owned:
            scene.close()
        raise
    return scene


def _check_options(mech, conf, cmap: str, layout: str, max_frames: int, fps: float) -> None:
    """Refuse bad drawing options before a server is started."""
    import matplotlib

    from .errors import CoordinateError, OptionError

    if cmap not in matplotlib.colormaps:
        raise OptionError(f"unknown colormap '{cmap}' (matplotlib names, e.g. viridis, plasma, cividis)")
    if layout not in ("auto", "positions", "map"):
        raise OptionError(f"layout '{layout}': expected 'auto', 'positions' or 'map'")
    if int(max_frames) < 1 or not float(fps) > 0:
        raise OptionError(f"max_frames must be at least 1 and fps positive, got {max_frames} and {fps}")
    if conf is not None and conf.mechanism is not mech:
        raise CoordinateError(f"the configuration belongs to '{conf.mechanism.name}', not to '{mech.name}'")


def _check_sweep(mech, ds) -> None:
    from .errors import CoordinateError

    missing = [v for v in ("kappa", "status", "joints", "pose") if v not in ds.variables]
    if missing:
        raise CoordinateError(f"this dataset is not a pkm-dhj sweep: it has no {', '.join(missing)}")
    digest = ds.attrs.get("model_sha256")
    if digest is not None and digest != mech.digest:
        raise CoordinateError(
            f"the sweep was made with another model ('{ds.attrs.get('model_name', '?')}', "
            f"{ds.attrs.get('model', '?')}) than '{mech.name}' ({mech.source}): the files differ; "
            "view the sweep with the model it was made with"
        )
    joints = [str(j) for j in ds["joint"].values]
    if joints != list(mech.dof_names):
        raise CoordinateError(
            f"the sweep was made with model '{ds.attrs.get('model_name', '?')}' whose joints ({' '.join(joints)}) "
            f"differ from those of '{mech.name}' ({' '.join(mech.dof_names)}); view it with its own model "
            f"({ds.attrs.get('model', 'see the sweep attribute model')})"
        )


def _build_sweep(scene, mech, ds, conf, layout, cmap, scale, vmin, vmax, legend, animate, max_frames, fps) -> None:
    from .rotations import rotation

    kappa = np.asarray(ds["kappa"].values, float).ravel()
    status = np.asarray(ds["status"].values).ravel()
    joints = _cell_array(ds, "joints", "joint")
    pose = _cell_array(ds, "pose", "pose_coordinate")
    ok = (status == 0) & np.isfinite(kappa) & np.isfinite(joints).all(axis=1) & np.isfinite(pose).all(axis=1)
    orientation = str(ds.attrs.get("orientation", mech.orientation))
    names, values = _cells(ds)

    def cell_q(i: int) -> np.ndarray:
        R = rotation(orientation, pose[i, 3:][None])[0]
        return pinocchio_q(mech, joints[i], R, pose[i, :3])

    robot = _reset(scene, mech)
    if conf is None and ok.any():
        i = _middle_cell(values, ok)
        q, shown_kappa = cell_q(i), float(kappa[i])
        shown_task = {n: float(v[i]) for n, v in values.items()}
        shown_text = ", ".join(f"{_SYMBOLS.get(n, n)} = {_format_value(n, v)}" for n, v in shown_task.items())
        T_platform = np.eye(4)
        T_platform[:3, :3], T_platform[:3, 3] = rotation(orientation, pose[i, 3:][None])[0], pose[i, :3]
    else:
        conf = conf if conf is not None else _solve_reference(mech)
        q = conf.pinocchio_q()
        from .workspace import spec_of

        shown_kappa, _ = _kappa_of(conf, spec_of(mech, ds))
        shown_task = dict(conf.task_coordinates)
        for c, v in zip(POSITION_NAMES, conf.p_world_Oprime, strict=True):
            shown_task.setdefault(c, float(v))
        shown_text = _describe_pose(conf)
        T_platform = conf.T_world_platform.homogeneous
    robot.display(q)
    placements = _visual_placements(robot, q)
    frame_length = 0.3 * mech.length_scale
    _draw_platform_frame(scene, T_platform, frame_length)

    box = _mechanism_box(placements, mech.length_scale)
    size = 0.5 * mech.length_scale
    anchor = np.array([0.5 * (box[0, 0] + box[1, 0]), box[1, 1] + 1.25 * size, box[0, 2] + 0.1 * size])
    lay = sweep_layout(mech, ds, layout, anchor=anchor, size=size)
    scales = colour_scale(kappa[ok], cmap, scale, vmin, vmax)
    scene.colour_scale, scene.layout, scene.kappa = scales, lay, shown_kappa
    colours = scales.rgb(kappa)

    base = f"{PKM}/sweep"
    if ok.any():
        scene.set_object(f"{base}/points", _points(lay.positions[ok], colours[ok], lay.point_size, "kappa"))
    if (~ok).any():
        scene.set_object(f"{base}/failed",
                         _points(lay.positions[~ok], np.tile(scales.failed_rgb(), ((~ok).sum(), 1)), lay.point_size,
                                 "failed"))
    if lay.guides:
        scene.set_object(f"{base}/guides", _segments(_loops(list(lay.guides)), (0.35, 0.35, 0.4)))
    marker = f"{base}/current"
    marker_rgb = scales.rgb([shown_kappa])[0] if math.isfinite(shown_kappa) else scales.failed_rgb()
    scene.set_object(f"{marker}/ball", _sphere(0.75 * lay.point_size, marker_rgb))
    scene.set_object(f"{marker}/halo", _sphere(1.0 * lay.point_size, (0.05, 0.05, 0.05), opacity=0.35))
    T_marker = np.eye(4)
    T_marker[:3, 3] = lay.position_of(shown_task) if lay.kind == "map" else T_platform[:3, 3]
    scene.set_transform(marker, T_marker)
    platform = _platform_visuals(mech, robot)
    if math.isfinite(shown_kappa):
        for path in platform:
            scene.send("set_property", f"{path}/<object>", property="color", value=[*map(float, marker_rgb), 0.95])

    failed_text = _failed_summary(ds, status, ok)
    frames = _frame_cells(ok, max_frames) if animate else np.zeros(0, int)
    shown_k = f"κ = {shown_kappa:.4g}" if math.isfinite(shown_kappa) else "κ = ∞"
    lines = [*lay.description, f"shown: {shown_text}, {shown_k}"]
    if frames.size:
        lines.append(f"Open Controls ▸ Animations ▸ play / time: {frames.size} poses")
    dims = " × ".join(f"{n} {s}" for n, s in zip(ds["kappa"].dims, ds["kappa"].shape, strict=True))
    title = f"κ(J_pa) of {mech.name}: {ds.attrs.get('method', '')} sweep {dims}"
    if ok.any():
        scene.legend_lines = (title, scales.describe(), *([failed_text] if failed_text else []), *lines)
    else:
        lines.insert(0, "no solved pose in this sweep: no kappa to colour")
        scene.legend_lines = (title, *([failed_text] if failed_text else []), *lines)
    if legend:
        _draw_legend(scene, _legend_png(title, lines, scale=scales if ok.any() else None, failed=failed_text))

    points_box = np.array([lay.positions.min(axis=0) - lay.point_size, lay.positions.max(axis=0) + lay.point_size])
    whole = np.array([np.minimum(box[0], points_box[0]), np.maximum(box[1], points_box[1])])
    _frame_camera(scene, whole, min(_floor_height(placements), float(points_box[0, 2])))

    if frames.size:
        _animate(scene, robot, mech, frames, cell_q, rotation, orientation, pose, colours, lay, platform, fps)


def _middle_cell(values: dict[str, np.ndarray], ok: np.ndarray) -> int:
    """The solved cell nearest the middle of the grid (task coordinates scaled by their spread)."""
    if not values:
        return int(np.flatnonzero(ok)[0])
    cells = np.stack(list(values.values()), axis=1)
    spread = np.where(np.ptp(cells, axis=0) > 0, np.ptp(cells, axis=0), 1.0)
    distance = np.linalg.norm((cells - cells.mean(axis=0)) / spread, axis=1)
    return int(np.argmin(np.where(ok, distance, np.inf)))


def _failed_summary(ds, status: np.ndarray, ok: np.ndarray) -> str | None:
    """``"failed: 62 of 135 cells (joint-limit 62)"``, or None when every cell was solved."""
    if ok.all():
        return None
    meanings = str(ds["status"].attrs.get("flag_meanings", "")).split()
    codes, counts = np.unique(status[~ok], return_counts=True)
    why = ", ".join(f"{meanings[c] if 0 <= c < len(meanings) else f'status {c}'} {n}"
                    for c, n in zip(codes, counts, strict=True))
    return f"failed: {int((~ok).sum())} of {ok.size} cells ({why})"


def _frame_cells(ok: np.ndarray, max_frames: int) -> np.ndarray:
    cells = np.flatnonzero(ok)
    if cells.size > max_frames > 0:
        cells = cells[np.unique(np.linspace(0, cells.size - 1, max_frames).round().astype(int))]
    return cells


def _animate(scene, robot, mech, frames, cell_q, rotation, orientation, pose, colours, lay, platform, fps) -> None:
    """One animation clip per moving node, a key per solved pose, held until the next (discrete)."""
    import pinocchio as pin

    discrete = 2300  # THREE.InterpolateDiscrete: each frame is a solved pose, never an interpolation
    tracks: dict[str, list[dict]] = {}

    def add(path: str, name: str, kind: str, values: list) -> None:
        keys = [{"time": float(k), "value": v} for k, v in enumerate(values)]
        tracks.setdefault(path, []).append({"name": name, "type": kind, "keys": keys, "interpolation": discrete})

    placements = []
    frame_T = []
    for i in frames:
        placements.append(_visual_placements(robot, cell_q(int(i))))
        T = np.eye(4)
        T[:3, :3] = rotation(orientation, pose[i, 3:][None])[0]
        T[:3, 3] = pose[i, :3]
        frame_T.append(T)

    def add_placements(path: str, Ts: list[np.ndarray]) -> None:
        add(path, ".position", "vector", [[float(v) for v in T[:3, 3]] for T in Ts])
        add(path, ".quaternion", "quaternion",
            [[float(v) for v in pin.Quaternion(T[:3, :3]).coeffs()] for T in Ts])  # x, y, z, w

    for path in placements[0]:
        add_placements(path, [p[path] for p in placements])
    add_placements(f"{PKM}/platform_frame", frame_T)
    marker = f"{PKM}/sweep/current"
    add(marker, ".position", "vector", [[float(v) for v in lay.positions[i]] for i in frames])
    rgb = [[float(v) for v in colours[i]] for i in frames]
    for path in platform + [f"{marker}/ball"]:
        add(f"{path}/<object>", ".material.color", "color", rgb)
    duration = frames.size / float(fps)
    animations = [{"path": path, "clip": {"fps": float(fps), "name": "default", "duration": duration,
                                          "tracks": t}} for path, t in tracks.items()]
    # stored at a top-level node created last: the server replays it after the objects it animates
    scene.animation_cells = np.asarray(frames, int)
    scene.send("set_animation", ANIMATION_NODE, animations=animations,
               options={"play": False, "repetitions": 1000, "loopMode": 2201, "clampWhenFinished": True})


# ---------------------------------------------------------------------------
# the CLI entry
# ---------------------------------------------------------------------------


def parse_pose(mech, pose) -> dict[str, float]:
    """Task coordinates [m, rad] from a mapping or from ``["z=636.4mm", "theta=20deg", ...]``."""
    from .errors import CoordinateError
    from .units import parse_pose as parse

    out = parse(pose)
    unknown = sorted(set(out) - set(mech.task))
    missing = [n for n in mech.task if n not in out]
    if unknown or missing:
        raise CoordinateError(f"{mech.name}: a pose needs the task coordinates {' '.join(mech.task)}; "
                              f"missing {missing}, unknown {unknown}")
    return out


def build_scene(model_path=None, pose=None, sweep_path=None, port: int | None = None, model_options=None,
                **options) -> Scene:
    """The scene of ``pkm-dhj view``: a pose, or a sweep (and, if given, a pose in it).

    ``model_path`` may be omitted with a sweep (its ``model`` attribute is used);
    ``model_options`` are the keyword arguments of :func:`pkm_dhj.load`.
    Extra options go to :func:`show_sweep` or :func:`show_pose`.
    """
    from .configuration import solve_pose
    from .model import load
    from .workspace import open_sweep

    ds = open_sweep(sweep_path) if sweep_path is not None else None
    if model_path is None:
        if ds is None:
            raise ValueError("view needs a model file, or a sweep that names its model")
        model_path = ds.attrs["model"]
    mech = load(model_path, **(model_options or {}))
    conf = solve_pose(mech, **parse_pose(mech, pose)) if pose is not None else None
    if ds is not None:
        return show_sweep(mech, ds, conf=conf, port=port, **options)
    return show_pose(mech, conf, port=port, **options)


def view(model_path=None, pose=None, sweep_path=None, html=None, open_browser: bool = False,
         port: int | None = None, out=None, model_options=None) -> int:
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

    Returns:
        the exit status: 0, or 1 when the server stopped by itself.
    """
    out = out if out is not None else sys.stdout
    scene = build_scene(model_path, pose, sweep_path, port=port, model_options=model_options)
    try:
        if html is not None:
            path = scene.save_html(html)
            print(f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB): open it in a browser, no server needed",
                  file=out)
            return 0
        print(f"meshcat viewer of {scene.mechanism.name}: {scene.url}", file=out)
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


# ---------------------------------------------------------------------------
# the server process
# ---------------------------------------------------------------------------


def _serve(argv=None) -> None:
    """Run meshcat's ZMQ/websocket bridge with its web server on 127.0.0.1 only."""
    import argparse

    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    parser = argparse.ArgumentParser(prog="python -m pkm_dhj.viewer --serve")
    parser.add_argument("--serve", action="store_true")
    parser.add_argument("--port", type=int, default=None)
    args = parser.parse_args(argv)

    class LoopbackBridge(ZMQWebSocketBridge):
        def make_app(self):
            app = super().make_app()
            listen = app.listen

            def listen_on_loopback(port, address=None, **kwargs):
                return listen(port, address=LOCALHOST, **kwargs)

            app.listen = listen_on_loopback
            return app

    def watchdog():  # stop when the parent goes away (end of standard input)
        with contextlib.suppress(Exception):
            while sys.stdin.buffer.read(1024):
                pass
        os._exit(0)

    bridge = LoopbackBridge(host=LOCALHOST, port=args.port)
    threading.Thread(target=watchdog, daemon=True).start()
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    with contextlib.suppress(KeyboardInterrupt):
        bridge.run()


if __name__ == "__main__":
    _serve()
