"""Meshcat viewer: a mechanism at a pose, and kappa(J_pa) maps of sweeps, in the browser.

The scene is served by a meshcat server that this package starts on the
loopback interface only (``127.0.0.1``); a :class:`Scene` owns that server and
stops it on :meth:`Scene.close`.  The same scene exports to one
self-contained HTML file (meshcat's ``static_html``, with the viewer's
JavaScript inlined), which opens without a server or a network.

    >>> from pkm_dhj import viewer                                # doctest: +SKIP
    >>> scene = viewer.show_sweep(mech, open_sweep("sweep.nc"))   # doctest: +SKIP
    >>> scene.url, scene.save_html("sweep.html"); scene.close()   # doctest: +SKIP

Modules, one job each:

* :mod:`~pkm_dhj.viewer.server`: the meshcat server process (loopback only);
* :mod:`~pkm_dhj.viewer.scene`: the connection to it, :class:`Scene`, and the
  record of what was drawn;
* :mod:`~pkm_dhj.viewer.objects`: three.js objects, with ``meshcat.geometry``;
* :mod:`~pkm_dhj.viewer.layout`: where the poses of a sweep go;
* :mod:`~pkm_dhj.viewer.legend`: the legend panel;
* :mod:`~pkm_dhj.viewer.mechanism`: the URDF visuals, the platform frame, the camera;
* :mod:`~pkm_dhj.viewer.animation`: the mechanism stepping through a sweep;
* :mod:`~pkm_dhj.viewer.show`: :func:`show_pose` and :func:`show_sweep`;
* :mod:`~pkm_dhj.viewer.command`: ``pkm-dhj view`` (:func:`build_scene`, :func:`view`).

The colour scale and the colour of failed cells are shared with the figures:
:mod:`pkm_dhj.colours`.  Units: metres and radians inside; the legend writes
mm and degrees.
"""

from __future__ import annotations

from ..colours import FAILED_RGB, ColourScale, colour_scale
from .animation import ANIMATION_NODE, MAX_FRAMES
from .command import build_scene, parse_pose, view
from .layout import SweepLayout, sweep_layout
from .legend import LEGEND
from .mechanism import AXIS_RGB, VISUALS, geometry_model, pinocchio_q
from .scene import CAMERA, PKM, ROOT, Scene
from .server import LOCALHOST
from .show import show_pose, show_sweep

__all__ = [
    "ANIMATION_NODE",
    "AXIS_RGB",
    "CAMERA",
    "FAILED_RGB",
    "LEGEND",
    "LOCALHOST",
    "MAX_FRAMES",
    "PKM",
    "ROOT",
    "VISUALS",
    "ColourScale",
    "Scene",
    "SweepLayout",
    "build_scene",
    "colour_scale",
    "geometry_model",
    "parse_pose",
    "pinocchio_q",
    "show_pose",
    "show_sweep",
    "sweep_layout",
    "view",
]
