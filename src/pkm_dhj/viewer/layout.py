"""Where the poses of a sweep go in the scene, and how task coordinates are written.

At the positions of the platform reference point O' when the sweep varies
positions only (the tricept over x, y, z); otherwise (the 3-RPS over z, theta,
psi, whose O' barely moves) on a map of the task coordinates beside the
mechanism: radius ~ theta and angle = psi for the zxz angles (other pairs: a
square), stacked in layers by the other coordinates.

Units: metres and radians inside; the texts write mm and degrees.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

if TYPE_CHECKING:
    import xarray as xr

    from ..model import Mechanism

POSITION_NAMES = ("x", "y", "z")
SYMBOLS = {"theta": "θ", "psi": "ψ", "phi": "φ", "roll": "roll", "pitch": "pitch", "yaw": "yaw"}
LAYOUTS = ("auto", "positions", "map")
Layout = Literal["auto", "positions", "map"]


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
    _place: Callable[[dict[str, float]], np.ndarray] | None = None

    def position_of(self, task: dict[str, float]) -> np.ndarray:
        """Where a pose with these task coordinates [m, rad] (and O' for ``"positions"``) goes."""
        assert self._place is not None
        return self._place(task)


def cells(ds: xr.Dataset) -> tuple[tuple[str, ...], dict[str, np.ndarray]]:
    """Task coordinate names and their value at every cell (N,), C order of ``ds["kappa"]``."""
    kappa = ds["kappa"]
    names = tuple(str(ds.attrs.get("task_coordinates", " ".join(map(str, kappa.dims)))).split())
    values = {}
    for name in names:
        if name in ds.variables:
            values[name] = np.asarray(ds[name].broadcast_like(kappa).transpose(*kappa.dims).values, float).ravel()
    return names, values


def cell_array(ds: xr.Dataset, name: str, inner: str) -> np.ndarray:
    """Variable ``name`` as (N, len(inner)), one row per cell in C order of ``ds["kappa"]``."""
    kappa = ds["kappa"]
    var = ds[name].transpose(*kappa.dims, inner)
    return np.asarray(var.values, float).reshape(kappa.size, var.shape[-1])


def format_value(name: str, value: float) -> str:
    """A task coordinate [m or rad] as text: positions in mm, angles in degrees."""
    if name in POSITION_NAMES:
        return f"{value * 1e3:.4g} mm"
    return f"{math.degrees(value):.4g}°"


def range_text(name: str, levels: np.ndarray) -> str:
    """``"θ = 0° … 40° (5 values)"``, or ``"z = 600 mm"`` for a single level."""
    if levels.size == 1:
        return f"{SYMBOLS.get(name, name)} = {format_value(name, float(levels[0]))}"
    return (
        f"{SYMBOLS.get(name, name)} = {format_value(name, float(levels[0]))} … "
        f"{format_value(name, float(levels[-1]))} ({levels.size} values)"
    )


def sweep_layout(
    mech: Mechanism, ds: xr.Dataset, layout: Layout = "auto", anchor=None, size: float | None = None
) -> SweepLayout:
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
    if layout not in LAYOUTS:
        from ..errors import OptionError

        raise OptionError(f"layout '{layout}' (option layout): expected 'auto', 'positions' or 'map'")
    names, values = cells(ds)
    levels = {n: np.unique(v[np.isfinite(v)]) for n, v in values.items()}
    varying = [n for n in names if n in levels and levels[n].size > 1]
    if layout == "auto":
        layout = "positions" if varying and all(n in POSITION_NAMES for n in varying) else "map"
    if layout == "positions":
        return _positions_layout(mech, ds, names, values, levels, varying)
    size = float(size if size is not None else 0.5 * max(mech.length_scale, 1e-3))
    anchor = np.zeros(3) if anchor is None else np.asarray(anchor, float)
    return _map_layout(ds, names, values, levels, varying, anchor, size)


def _positions_layout(mech, ds, names, values, levels, varying) -> SweepLayout:
    pose = cell_array(ds, "pose", "pose_coordinate")[:, :3]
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

    description = ("points: O' (platform reference point) of each pose", *(range_text(n, levels[n]) for n in varying))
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
        description.append(f"radius ∝ {range_text('theta', levels['theta'])}")
        description.append(f"angle = {range_text('psi', levels['psi'])} (from the line to +x)")
    else:
        for axis, n in zip(("x", "y"), planar, strict=False):
            description.append(f"{axis} axis: {range_text(n, levels[n])}")
    if rest:
        description.append("layers, bottom to top: " + ", then ".join(range_text(n, levels[n]) for n in rest))
    fixed = [n for n in names if n in levels and levels[n].size == 1 and n not in planar]
    description += [range_text(n, levels[n]) for n in fixed]
    return SweepLayout(
        "map",
        positions,
        point_size,
        tuple(description),
        tuple(guides),
        lambda task: place_many({k: np.asarray(v, float) for k, v in task.items()}),
    )
