"""Building scenes: a mechanism at a pose (:func:`show_pose`), and the kappa map of a sweep (:func:`show_sweep`).

What a scene holds (meshcat paths):

* ``/meshcat/pinocchio/visuals/<geometry>``: the URDF visuals, placed by
  Pinocchio's ``MeshcatVisualizer``.
* ``/meshcat/pkm/platform_frame``: the axes of the platform frame O'
  (x red, y green, z blue).
* ``/meshcat/pkm/sweep/points``: one point per solved pose of a sweep, coloured
  by kappa on a stated colour scale (default viridis, linear, from the smallest
  to the largest kappa of the sweep); ``/meshcat/pkm/sweep/failed``: the cells
  that failed, in :data:`~pkm_dhj.colours.FAILED_RGB`;
  ``/meshcat/pkm/sweep/guides``: outlines of the map;
  ``/meshcat/pkm/sweep/current``: the pose shown.
* ``/Cameras/default/rotated/<object>/legend``: the legend.
* the animation (:mod:`~pkm_dhj.viewer.animation`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..colours import DEFAULT_CMAP, FAILED_RGB, Scale, colour_scale
from . import mechanism as m
from .animation import ANIMATION_NODE, MAX_FRAMES, animate, frame_cells, stop_animation
from .layout import POSITION_NAMES, SYMBOLS, Layout, cell_array, cells, format_value, sweep_layout
from .legend import LEGEND, draw_legend, legend_png
from .objects import loops, points, segments, sphere
from .scene import PKM, ROOT, Scene

if TYPE_CHECKING:
    import xarray as xr

    from ..configuration import Configuration
    from ..model import Mechanism

GUIDE_RGB = (0.35, 0.35, 0.4)
HALO_RGB = (0.05, 0.05, 0.05)


def show_pose(
    mech: Mechanism,
    conf: Configuration | None = None,
    scene: Scene | None = None,
    *,
    legend: bool = True,
    port: int | None = None,
) -> Scene:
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
    _check_conf(mech, conf)
    owned = scene is None
    scene = Scene(port) if scene is None else scene
    try:
        conf = conf if conf is not None else m.solve_reference(mech)
        robot = _reset(scene, mech)
        q = conf.pinocchio_q()
        robot.display(q)
        placements = m.visual_placements(robot, q)
        m.draw_platform_frame(scene, conf.T_world_platform.homogeneous, 0.3 * mech.length_scale)
        kappa, how = _kappa_of(conf)
        scene.kappa, scene.colour_scale, scene.layout = kappa, None, None
        big = f"κ(J_pa) = {kappa:.5g}" if math.isfinite(kappa) else "κ(J_pa) = ∞"
        scene.legend_lines = (
            f"{mech.name} at {_describe_pose(conf)}",
            big,
            how,
            "platform frame O': x red, y green, z blue",
            *_no_visuals_note(placements, scene.missing_meshes, scene.unreadable_meshes),
        )
        if legend:
            draw_legend(scene, legend_png(scene.legend_lines[0], scene.legend_lines[2:], big=big))
        framed = m.framed_points(robot, q, placements)
        m.frame_camera(scene, m.mechanism_box(framed, mech.length_scale), m.floor_height(framed))
    except BaseException:
        if owned:
            scene.close()
        raise
    return scene


def show_sweep(
    mech: Mechanism,
    ds: xr.Dataset,
    scene: Scene | None = None,
    *,
    conf: Configuration | None = None,
    layout: Layout = "auto",
    cmap: str = DEFAULT_CMAP,
    scale: Scale = "auto",
    vmin: float | None = None,
    vmax: float | None = None,
    legend: bool = True,
    animate: bool = True,
    max_frames: int = MAX_FRAMES,
    fps: float = 4.0,
    port: int | None = None,
) -> Scene:
    """Show the poses of a sweep coloured by kappa, with the mechanism, a legend and an animation.

    Args:
        mech: the mechanism the sweep was made with.
        ds: the sweep (``pkm_dhj.workspace.sweep`` or ``open_sweep``).
        scene: draw into this scene (default: a new one, with its own server).
        conf: the pose to show the mechanism at (default: the solved cell
            nearest the middle of the grid).
        layout: ``"auto"``, ``"positions"`` or ``"map"``, see :func:`~pkm_dhj.viewer.sweep_layout`.
        cmap, scale, vmin, vmax: the colour scale, see :func:`pkm_dhj.colours.colour_scale`.
        legend: draw the legend panel.
        animate: add an animation stepping through the solved poses (at most
            ``max_frames``, evenly chosen, ``fps`` poses per second).
        port: port of the new scene's web server.

    Returns:
        the :class:`Scene`; call ``close()`` to stop its server.
    """
    _check_sweep(mech, ds)
    _check_options(mech, conf, cmap, scale, layout, max_frames, fps)
    owned = scene is None
    scene = Scene(port) if scene is None else scene
    try:
        _build_sweep(scene, mech, ds, conf, layout, (cmap, scale, vmin, vmax), legend, animate, max_frames, fps)
    except BaseException:
        if owned:
            scene.close()
        raise
    return scene


@dataclass(frozen=True)
class _Cells:
    """The cells of a sweep, flat in C order of ``ds["kappa"]``: kappa, status, joints, pose and which are solved."""

    kappa: np.ndarray
    status: np.ndarray
    joints: np.ndarray
    pose: np.ndarray
    ok: np.ndarray
    orientation: str
    values: dict[str, np.ndarray]

    @classmethod
    def of(cls, mech: Mechanism, ds: xr.Dataset) -> _Cells:
        kappa = np.asarray(ds["kappa"].values, float).ravel()
        status = np.asarray(ds["status"].values).ravel()
        joints = cell_array(ds, "joints", "joint")
        pose = cell_array(ds, "pose", "pose_coordinate")
        ok = (status == 0) & np.isfinite(kappa) & np.isfinite(joints).all(axis=1) & np.isfinite(pose).all(axis=1)
        orientation = str(ds.attrs.get("orientation", mech.orientation))
        return cls(kappa, status, joints, pose, ok, orientation, cells(ds)[1])

    def platform_T(self, i: int) -> np.ndarray:
        """World placement (4, 4) of the platform frame O' at cell ``i``."""
        from ..rotations import rotation

        T = np.eye(4)
        T[:3, :3], T[:3, 3] = rotation(self.orientation, self.pose[i, 3:][None])[0], self.pose[i, :3]
        return T

    def q(self, mech: Mechanism, i: int) -> np.ndarray:
        """Pinocchio configuration at cell ``i``."""
        T = self.platform_T(i)
        return m.pinocchio_q(mech, self.joints[i], T[:3, :3], T[:3, 3])


@dataclass(frozen=True)
class _Shown:
    """The pose the mechanism is shown at: configuration, kappa, platform placement, task coordinates, text."""

    q: np.ndarray
    kappa: float
    T_platform: np.ndarray
    task: dict[str, float]
    text: str


def _shown_pose(mech: Mechanism, ds: xr.Dataset, grid: _Cells, conf: Configuration | None) -> _Shown:
    """The given pose, else the solved cell nearest the middle of the grid, else the reference configuration."""
    if conf is None and grid.ok.any():
        i = _middle_cell(grid.values, grid.ok)
        task = {n: float(v[i]) for n, v in grid.values.items()}
        text = ", ".join(f"{SYMBOLS.get(n, n)} = {format_value(n, v)}" for n, v in task.items())
        return _Shown(grid.q(mech, i), float(grid.kappa[i]), grid.platform_T(i), task, text)
    from ..results import spec_of

    conf = conf if conf is not None else m.solve_reference(mech)
    kappa, _ = _kappa_of(conf, spec_of(mech, ds))  # with the sweep's rows and point set
    task = dict(conf.task_coordinates)
    for c, v in zip(POSITION_NAMES, conf.p_world_Oprime, strict=True):
        task.setdefault(c, float(v))
    return _Shown(conf.pinocchio_q(), kappa, conf.T_world_platform.homogeneous, task, _describe_pose(conf))


def _build_sweep(
    scene: Scene,
    mech: Mechanism,
    ds: xr.Dataset,
    conf: Configuration | None,
    layout: Layout,
    colours: tuple,
    legend: bool,
    animated: bool,
    max_frames: int,
    fps: float,
) -> None:
    grid = _Cells.of(mech, ds)
    ok = grid.ok
    robot = _reset(scene, mech)
    shown = _shown_pose(mech, ds, grid, conf)
    robot.display(shown.q)
    placements = m.visual_placements(robot, shown.q)
    m.draw_platform_frame(scene, shown.T_platform, 0.3 * mech.length_scale)

    framed = m.framed_points(robot, shown.q, placements)
    box = m.mechanism_box(framed, mech.length_scale)
    size = 0.5 * mech.length_scale
    anchor = np.array([0.5 * (box[0, 0] + box[1, 0]), box[1, 1] + 1.25 * size, box[0, 2] + 0.1 * size])
    lay = sweep_layout(mech, ds, layout, anchor=anchor, size=size)
    cmap, scale, vmin, vmax = colours
    scales = colour_scale(grid.kappa[ok], cmap, scale, vmin, vmax)
    scene.colour_scale, scene.layout, scene.kappa = scales, lay, shown.kappa
    rgb = scales.rgb(grid.kappa)

    base = f"{PKM}/sweep"
    if ok.any():
        scene.set_object(f"{base}/points", points(lay.positions[ok], rgb[ok], lay.point_size, "kappa"))
    if (~ok).any():
        failed_rgb = np.tile(FAILED_RGB, ((~ok).sum(), 1))
        scene.set_object(f"{base}/failed", points(lay.positions[~ok], failed_rgb, lay.point_size, "failed"))
    if lay.guides:
        scene.set_object(f"{base}/guides", segments(loops(list(lay.guides)), GUIDE_RGB))
    marker = f"{base}/current"
    marker_rgb = scales.rgb([shown.kappa])[0] if math.isfinite(shown.kappa) else FAILED_RGB
    scene.set_object(f"{marker}/ball", sphere(0.75 * lay.point_size, marker_rgb))
    scene.set_object(f"{marker}/halo", sphere(1.0 * lay.point_size, HALO_RGB, opacity=0.35))
    T_marker = np.eye(4)
    T_marker[:3, 3] = lay.position_of(shown.task) if lay.kind == "map" else shown.T_platform[:3, 3]
    scene.set_transform(marker, T_marker)
    platform = m.platform_visuals(mech, robot)
    if math.isfinite(shown.kappa):
        for path in platform:
            scene.set_property(f"{path}/<object>", "color", [*map(float, marker_rgb), 0.95])

    frames = frame_cells(ok, max_frames) if animated else np.zeros(0, int)
    _sweep_legend(scene, mech, ds, grid, scales, lay.description, shown, placements, frames.size, legend)

    points_box = np.array([lay.positions.min(axis=0) - lay.point_size, lay.positions.max(axis=0) + lay.point_size])
    whole = np.array([np.minimum(box[0], points_box[0]), np.maximum(box[1], points_box[1])])
    m.frame_camera(scene, whole, min(m.floor_height(framed), float(points_box[0, 2])))

    if frames.size:
        animate(scene, robot, frames, lambda i: grid.q(mech, i), grid.platform_T, rgb, lay, platform, fps)


def _sweep_legend(
    scene: Scene,
    mech: Mechanism,
    ds: xr.Dataset,
    grid: _Cells,
    scales,
    description,
    shown: _Shown,
    placements: dict,
    n_frames: int,
    draw: bool,
) -> None:
    """The legend lines of a sweep (kept in ``scene.legend_lines``), drawn when ``draw``."""
    failed_text = _failed_summary(ds, grid.status, grid.ok)
    shown_k = f"κ = {shown.kappa:.4g}" if math.isfinite(shown.kappa) else "κ = ∞"
    lost = _no_visuals_note(placements, scene.missing_meshes, scene.unreadable_meshes)
    lines = [*description, f"shown: {shown.text}, {shown_k}", *lost]
    if n_frames:
        lines.append(f"Open Controls ▸ Animations ▸ play / time: {n_frames} poses")
    dims = " × ".join(f"{n} {s}" for n, s in zip(ds["kappa"].dims, ds["kappa"].shape, strict=True))
    title = f"κ(J_pa) of {mech.name}: {ds.attrs.get('method', '')} sweep {dims}"
    failed = [failed_text] if failed_text else []
    if grid.ok.any():
        scene.legend_lines = (title, scales.describe(), *failed, *lines)
    else:
        lines.insert(0, "no solved pose in this sweep: no kappa to colour")
        scene.legend_lines = (title, *failed, *lines)
    if draw:
        draw_legend(scene, legend_png(title, lines, scale=scales if grid.ok.any() else None, failed=failed_text))


def _reset(scene: Scene, mech: Mechanism):
    """Clear what a previous show_* drew, stop its animation and load the URDF visuals."""
    robot = m.load_visuals(scene, mech, clear=(f"{ROOT}/pinocchio", PKM, LEGEND, ANIMATION_NODE))
    stop_animation(scene)
    scene.animation_cells = np.zeros(0, int)
    return robot


def _no_visuals_note(placements: dict, missing=(), unreadable=()) -> list[str]:
    """What is not drawn: the visuals whose mesh was not found (``missing``: (link, file)) or could not be read
    (``unreadable``: (link, file, why)), or every visual."""
    n = len(missing) + len(unreadable)
    if n:
        what = " or ".join(w for meshes, w in ((missing, "not found"), (unreadable, "unreadable")) if meshes)
        lost = f"{n} mesh file{'s' if n > 1 else ''} {what}"
        if not placements:
            return [f"{lost}: only the platform frame is drawn"]
        return [f"{lost}: {'their links are' if n > 1 else 'its link is'} drawn without"]
    return [] if placements else ["the model has no <visual> elements: only the platform frame is drawn"]


def _middle_cell(values: dict[str, np.ndarray], ok: np.ndarray) -> int:
    """The solved cell nearest the middle of the grid (task coordinates scaled by their spread)."""
    if not values:
        return int(np.flatnonzero(ok)[0])
    grid = np.stack(list(values.values()), axis=1)
    spread = np.where(np.ptp(grid, axis=0) > 0, np.ptp(grid, axis=0), 1.0)
    distance = np.linalg.norm((grid - grid.mean(axis=0)) / spread, axis=1)
    return int(np.argmin(np.where(ok, distance, np.inf)))


def _failed_summary(ds: xr.Dataset, status: np.ndarray, ok: np.ndarray) -> str | None:
    """``"failed: 62 of 135 cells (joint-limit 62)"``, or None when every cell was solved."""
    if ok.all():
        return None
    meanings = str(ds["status"].attrs.get("flag_meanings", "")).split()
    codes, counts = np.unique(status[~ok], return_counts=True)
    why = ", ".join(
        f"{meanings[c] if 0 <= c < len(meanings) else f'status {c}'} {n}" for c, n in zip(codes, counts, strict=True)
    )
    return f"failed: {int((~ok).sum())} of {ok.size} cells ({why})"


def _kappa_of(conf: Configuration, spec=None) -> tuple[float, str]:
    from ..errors import SingularityError

    try:
        d = conf.dexterity(spec)
    except SingularityError as exc:
        return math.inf, f"singular ({getattr(exc, 'kind', '') or exc})"
    rows = f", rows {' '.join(d.rows)}" if d.rows else ""
    return float(d.kappa), f"{d.method}{rows}"


def _describe_pose(conf: Configuration) -> str:
    return ", ".join(f"{SYMBOLS.get(k, k)} = {format_value(k, v)}" for k, v in conf.task_coordinates.items())


# ----- checks, before a server is started ---------------------------------------


def _check_conf(mech: Mechanism, conf) -> None:
    from ..configuration import Configuration
    from ..mechanism import require_mechanism

    require_mechanism(mech, "the viewer")
    if conf is not None and not isinstance(conf, Configuration):
        raise TypeError(f"conf must be a Configuration (pkm_dhj.solve_pose(...)), not {type(conf).__name__}")
    if conf is not None and conf.mechanism is not mech:
        from ..errors import CoordinateError

        raise CoordinateError(f"the configuration belongs to '{conf.mechanism.name}', not to '{mech.name}'")


def _check_sweep(mech: Mechanism, ds: xr.Dataset) -> None:
    """Refuse a dataset that is not a sweep, or a sweep made with another model (SweepFileError)."""
    from ..errors import SweepFileError

    path = ds.encoding.get("source")
    missing = [v for v in ("kappa", "status", "joints", "pose") if v not in ds.variables]
    if missing:
        raise SweepFileError(f"this dataset is not a pkm-dhj sweep: it has no {', '.join(missing)}", path)
    digest = ds.attrs.get("model_sha256")
    if digest is not None and digest != mech.digest:
        import os

        from ..xacro_models import is_xacro

        recorded = str(ds.attrs.get("model", "?"))
        same_file = os.path.exists(mech.source) and os.path.abspath(mech.source) == recorded
        if same_file:  # (the same path: another expansion, other load options, or the file changed since)
            made = f" (it was made by: {str(ds.attrs['command'])[:300]})" if "command" in ds.attrs else ""
            why = (
                "the model expanded with other arguments (--arg), other load options or robot.yaml, or the file "
                "changed since"
                if is_xacro(mech.source)
                else "other load options (--platform, --task, --actuated, ...) or robot.yaml, or the file changed since"
            )
            raise SweepFileError(
                f"the sweep was made with another model than {mech.source} as loaded now: {why}{made}; view it with "
                "the model as it was made with",
                path,
            )
        raise SweepFileError(
            f"the sweep was made with another model ('{ds.attrs.get('model_name', '?')}', "
            f"{recorded}) than '{mech.name}' ({mech.source}): the files differ; "
            "view the sweep with the model it was made with",
            path,
        )
    joints = [str(j) for j in ds["joint"].values]
    if joints != list(mech.dof_names):
        raise SweepFileError(
            f"the sweep was made with model '{ds.attrs.get('model_name', '?')}' whose joints ({' '.join(joints)}) "
            f"differ from those of '{mech.name}' ({' '.join(mech.dof_names)}); view it with its own model "
            f"({ds.attrs.get('model', 'see the sweep attribute model')})",
            path,
        )


def _check_options(mech: Mechanism, conf, cmap: str, scale: str, layout: str, max_frames: int, fps: float) -> None:
    """Refuse bad drawing options (OptionError, naming the option) before a server is started."""
    import matplotlib

    from ..colours import SCALES
    from ..errors import OptionError
    from .layout import LAYOUTS

    if cmap not in matplotlib.colormaps:
        raise OptionError(f"unknown colormap '{cmap}' (option cmap; matplotlib names, e.g. viridis, cividis)")
    if scale not in SCALES:
        raise OptionError(f"colour scale '{scale}' (option scale): expected 'linear', 'log' or 'auto'")
    if layout not in LAYOUTS:
        raise OptionError(f"layout '{layout}' (option layout): expected 'auto', 'positions' or 'map'")
    if int(max_frames) < 1 or not float(fps) > 0:
        raise OptionError(
            f"options max_frames and fps: max_frames must be at least 1 and fps positive, got {max_frames} and {fps}"
        )
    _check_conf(mech, conf)
