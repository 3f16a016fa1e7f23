"""The animation of a sweep: the mechanism stepping through its solved poses, in the kappa colours.

One clip per moving node (the visuals, the platform frame, the marker of the
current pose), one key per solved pose, held until the next (discrete: every
frame is a solved pose, never an interpolation between two).  The platform and
the marker take the kappa colour of each pose.  In the browser: Controls >
Animations > play, or drag *time*.

Meshcat's ``Animation`` classes have no interpolation mode nor clip duration
and are stored at the root; the command is written here in meshcat's wire form
and stored at a top-level node created last, so that the server replays it
after the objects it animates.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from .mechanism import visual_placements
from .scene import PKM

if TYPE_CHECKING:
    from .layout import SweepLayout
    from .scene import Scene

ANIMATION_NODE = "/pkm_animation"
MAX_FRAMES = 240
INTERPOLATE_DISCRETE = 2300  # THREE.InterpolateDiscrete
LOOP_REPEAT = 2201  # THREE.LoopRepeat


def frame_cells(ok: np.ndarray, max_frames: int) -> np.ndarray:
    """The solved cells to animate (flat indices, in order): all, or ``max_frames`` evenly chosen."""
    cells = np.flatnonzero(ok)
    if cells.size > max_frames > 0:
        cells = cells[np.unique(np.linspace(0, cells.size - 1, max_frames).round().astype(int))]
    return cells


def stop_animation(scene: Scene) -> None:
    """Stop a previous animation, in the browsers already open too."""
    if scene.animation is not None and scene.animation["animations"]:
        scene.send("set_animation", ANIMATION_NODE, animations=[], options={"play": False})


def animate(
    scene: Scene,
    robot,
    frames: np.ndarray,
    cell_q: Callable[[int], np.ndarray],
    platform_T: Callable[[int], np.ndarray],
    colours: np.ndarray,
    layout: SweepLayout,
    platform: list[str],
    fps: float,
) -> None:
    """Send the animation of the sweep cells ``frames``.

    Args:
        scene: the scene.
        robot: Pinocchio's ``MeshcatVisualizer`` of the mechanism.
        frames: the cells to show, in order (flat indices).
        cell_q: the Pinocchio configuration of a cell.
        platform_T: the world placement (4, 4) of the platform frame O' at a cell.
        colours: the kappa colour (N, 3) of every cell.
        layout: where the marker of a cell goes.
        platform: scene paths of the platform's visuals (they take the kappa colour).
        fps: poses per second.
    """
    import pinocchio as pin

    tracks: dict[str, list[dict]] = {}

    def add(path: str, name: str, kind: str, values: list) -> None:
        keys = [{"time": float(k), "value": v} for k, v in enumerate(values)]
        tracks.setdefault(path, []).append(
            {"name": name, "type": kind, "keys": keys, "interpolation": INTERPOLATE_DISCRETE}
        )

    def add_placements(path: str, Ts: list[np.ndarray]) -> None:
        add(path, ".position", "vector", [[float(v) for v in T[:3, 3]] for T in Ts])
        add(
            path, ".quaternion", "quaternion", [[float(v) for v in pin.Quaternion(T[:3, :3]).coeffs()] for T in Ts]
        )  # x, y, z, w

    placements = [visual_placements(robot, cell_q(int(i))) for i in frames]
    for path in placements[0]:
        add_placements(path, [p[path] for p in placements])
    add_placements(f"{PKM}/platform_frame", [platform_T(int(i)) for i in frames])
    marker = f"{PKM}/sweep/current"
    add(marker, ".position", "vector", [[float(v) for v in layout.positions[i]] for i in frames])
    rgb = [[float(v) for v in colours[i]] for i in frames]
    for path in [*platform, f"{marker}/ball"]:
        add(f"{path}/<object>", ".material.color", "color", rgb)
    duration = frames.size / float(fps)
    animations = [
        {"path": path, "clip": {"fps": float(fps), "name": "default", "duration": duration, "tracks": t}}
        for path, t in tracks.items()
    ]
    scene.animation_cells = np.asarray(frames, int)
    scene.send(
        "set_animation",
        ANIMATION_NODE,
        animations=animations,
        options={"play": False, "repetitions": 1000, "loopMode": LOOP_REPEAT, "clampWhenFinished": True},
    )
