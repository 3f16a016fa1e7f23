"""The connection to the meshcat server: a :class:`Scene`, and a record of what was drawn in it.

A :class:`Scene` starts its own :class:`~pkm_dhj.viewer.server.Server`, talks
to it through meshcat's ``Visualizer`` and keeps every command it sent (by
path), so that tests and callers can read the scene back without a browser.
It exports itself as one self-contained HTML page (meshcat's ``static_html``).
"""

from __future__ import annotations

import atexit
import contextlib
import io
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .server import Server

if TYPE_CHECKING:
    from ..colours import ColourScale
    from ..model import Mechanism
    from .layout import SweepLayout

REPLY_TIMEOUT_MS = 60000
ROOT = "/meshcat"  # meshcat's scene root
PKM = f"{ROOT}/pkm"  # what this package draws besides the URDF visuals
CAMERA = "/Cameras/default/rotated/<object>"  # meshcat's camera
BACKGROUND_TOP = (1.0, 1.0, 1.0)
BACKGROUND_BOTTOM = (0.86, 0.88, 0.91)


def import_meshcat():
    """``meshcat``, imported without the DeprecationWarning of meshcat 0.3.2 (zmq.eventloop.ioloop)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        import meshcat
        import meshcat.geometry  # noqa: F401
        import meshcat.visualizer  # noqa: F401
    return meshcat


class _Lowered:
    """A meshcat command already in its wire form."""

    def __init__(self, data: dict):
        self.data = data

    def lower(self) -> dict:
        return self.data


def _recording_window(zmq_url: str):
    """A meshcat ``ViewerWindow`` on ``zmq_url`` that also records what it sends."""
    import zmq

    import_meshcat()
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
        colour_scale: the :class:`~pkm_dhj.colours.ColourScale` of a sweep, or ``None``.
        layout: the :class:`~pkm_dhj.viewer.layout.SweepLayout` of a sweep, or ``None``.
        animation_cells: the sweep cells (flat indices, C order of ``ds["kappa"]``)
            of the animation frames, in order.
    """

    def __init__(self, port: int | None = None):
        meshcat = import_meshcat()
        self._server = Server(port)
        try:
            self._window = _recording_window(self._server.zmq_url)
            self.vis = meshcat.Visualizer(window=self._window)
        except BaseException:
            self._server.stop()
            raise
        self.url: str = self._server.web_url
        self.robot: Any = None
        self.mechanism: Mechanism | None = None
        self.missing_meshes: tuple[tuple[str, str], ...] = ()  # (link, mesh file) not found, not drawn
        self.unreadable_meshes: tuple[tuple[str, str, str], ...] = ()  # (link, mesh file, why) not drawn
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
        return {
            path: node["object"]["object"]["type"]
            for path, node in self.record.items()
            if node["object"] is not None and path.startswith(prefix)
        }

    # ----- output -----------------------------------------------------------
    def html(self) -> str:
        """The scene as one self-contained HTML page (meshcat's ``static_html``)."""
        self._check_open()
        return self.vis.static_html()

    def save_html(self, path) -> Path:
        """Write :meth:`html` to ``path``; returns the path."""
        from ..errors import ViewerError
        from ..files import write_text

        path = Path(path)
        try:
            write_text(path, self.html())
        except OSError as exc:
            raise ViewerError(f"{path}: cannot write the HTML page (option --html): {exc.strerror or exc}") from None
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
        """Send one meshcat command (``set_object``, ``set_transform``, ``set_property``, ``delete``...)."""
        self._check_open()
        self._window.send(_Lowered({"type": kind, "path": path, **fields}))

    def set_object(self, path: str, obj) -> None:
        """Draw ``obj`` (a ``meshcat.geometry`` object, or one already lowered to a dict) at ``path``."""
        self.send("set_object", path, object=obj.lower() if hasattr(obj, "lower") else obj)

    def set_transform(self, path: str, T: np.ndarray) -> None:
        self.send("set_transform", path, matrix=[float(v) for v in np.asarray(T, float).T.ravel()])

    def set_property(self, path: str, name: str, value) -> None:
        self.send("set_property", path, property=name, value=value)

    def delete(self, path: str) -> None:
        self.send("delete", path)

    def _check_open(self) -> None:
        if self._closed:
            from ..errors import ViewerError

            raise ViewerError("this scene is closed: its meshcat server was stopped")
