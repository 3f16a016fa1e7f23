"""The mechanism in the scene: its URDF visuals, the platform frame, and a camera framed on it.

The visuals are placed by Pinocchio's ``MeshcatVisualizer``; a URDF without
``<visual>`` elements shows the platform frame only, and the camera is then
framed on the joint placements.  A visual whose mesh file cannot be found (a CAD export's
``package://..._description/meshes``, not installed) or cannot be read (a Git LFS pointer, an empty or
corrupt file) is left out, with one warning: its link is drawn without it.
"""

from __future__ import annotations

import contextlib
import math
import os
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .objects import cylinder_along, segments, sphere
from .scene import CAMERA, PKM, ROOT

if TYPE_CHECKING:
    from ..configuration import Configuration
    from ..model import Mechanism
    from .scene import Scene

VISUALS = f"{ROOT}/pinocchio/visuals"
AXIS_RGB = ((0.85, 0.1, 0.1), (0.1, 0.7, 0.1), (0.1, 0.2, 0.9))  # platform frame x, y, z
FLOOR_RGB = (0.55, 0.57, 0.6)
MAX_LISTED = 5  # missing (or unreadable) meshes named in the warning; the others are counted
LFS_POINTER = b"version https://git-lfs.github.com/spec/"  # how a Git LFS pointer file begins


def geometry_model(mech: Mechanism, kind=None):
    """Pinocchio visual (or collision) geometry of the mechanism's URDF, meshes found beside the file.

    A mesh that cannot be found (see :func:`find_mesh`) or read (see :func:`unreadable_reason`) is left out, with
    one warning naming them: its link is drawn without it, as a link without visuals.
    """
    return _geometry(mech, kind)[0]


def _geometry(mech: Mechanism, kind=None) -> tuple[Any, list[tuple[str, str]], list[tuple[str, str, str]]]:
    """:func:`geometry_model`, the (link, mesh file name) of the meshes left out as not found and the (link, mesh
    file name, why) of those left out as unreadable."""
    import pinocchio as pin

    kind = pin.GeometryType.VISUAL if kind is None else kind
    tag = "collision" if kind == pin.GeometryType.COLLISION else "visual"
    dirs = mesh_dirs(mech)
    xml, missing, unreadable = found_meshes_only(mech.xml, mech.source, tag, dirs)
    try:
        geometry = pin.buildGeomFromUrdfString(mech.model, xml, kind, package_dirs=dirs)
    except Exception:  # (a mesh found but not loadable, whatever the loader raises): each tried, failing ones left out
        xml, missing, unreadable = found_meshes_only(mech.xml, mech.source, tag, dirs, mesh_loader())
        geometry = pin.buildGeomFromUrdfString(mech.model, xml, kind, package_dirs=dirs)
    texts = [missing_text(missing, tag)] if missing else []
    texts += [unreadable_text(unreadable, tag)] if unreadable else []
    if texts:
        warnings.warn(f"{mech.source}: {'; '.join(texts)}", stacklevel=2)
    return geometry, missing, unreadable


def missing_text(missing: list[tuple[str, str]], tag: str = "visual") -> str:
    """``2 visual meshes not found, their links are drawn without them: 'meshes/a.stl' of link 'a', ...`` (the
    first :data:`MAX_LISTED` named, the others counted)."""
    listed = _listed([f"{name!r} of link {link!r}" for link, name in missing])
    return (
        f"{_left_out(len(missing), tag, 'not found')}: {listed} (meshes are looked for relative to the URDF file "
        "and in ROS_PACKAGE_PATH; package://NAME/... also in this environment's share/NAME folders)"
    )


def unreadable_text(unreadable: list[tuple[str, str, str]], tag: str = "visual") -> str:
    """``visual mesh unreadable, its link is drawn without it: 'meshes/a.stl' of link 'a' (an empty file)`` (the
    first :data:`MAX_LISTED` named, with why, the others counted)."""
    listed = _listed([f"{name!r} of link {link!r} ({why})" for link, name, why in unreadable])
    return f"{_left_out(len(unreadable), tag, 'unreadable')}: {listed}"


def _left_out(n: int, tag: str, what: str) -> str:
    """``visual mesh not found, its link is drawn without it``, or for n > 1 ``2 visual meshes not found, ...``."""
    if n == 1:
        return f"{tag} mesh {what}, its link is drawn without it"
    return f"{n} {tag} meshes {what}, their links are drawn without them"


def _listed(names: list[str]) -> str:
    """The first :data:`MAX_LISTED` of ``names``, comma separated, then ``and 3 more``."""
    more = f" and {len(names) - MAX_LISTED} more" if len(names) > MAX_LISTED else ""
    return ", ".join(names[:MAX_LISTED]) + more


def mesh_dirs(mech: Mechanism) -> list[str]:
    """The folders meshes are looked for in: the URDF file's, then those of ``ROS_PACKAGE_PATH`` and of
    ``AMENT_PREFIX_PATH`` (``share``), as Pinocchio does."""
    dirs = [str(Path(mech.source).resolve().parent)] if Path(mech.source).exists() else []
    dirs += [p for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
    dirs += [str(Path(p) / "share") for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    return dirs


def find_mesh(filename: str, dirs: list[str]) -> Path | None:
    """The file a URDF ``<mesh filename=...>`` names, or None when there is none.

    As Pinocchio resolves it: ``package://`` and ``model://`` paths, and relative paths, below one of ``dirs``;
    ``file://`` and absolute paths as they are; ``package://NAME/...`` also as :func:`pkm_dhj.model.resolve_package_uri`
    finds it (an installed package's ``share/NAME`` folder).
    """
    from ..errors import ModelError
    from ..sources import resolve_package_uri

    scheme, separator, rest = filename.partition("://")
    if not separator:
        candidates = [Path(filename)] if Path(filename).is_absolute() else [Path(d) / filename for d in dirs]
    elif scheme in ("package", "model"):
        candidates = [Path(d) / rest for d in dirs]
    elif scheme == "file":
        candidates = [Path(rest)]
    else:
        return None  # (a scheme Pinocchio does not handle)
    found = next((c for c in candidates if c.is_file()), None)
    if found is None and scheme == "package":
        with contextlib.suppress(ModelError, OSError):
            found = resolve_package_uri(filename)
    return found.resolve() if found is not None and found.is_file() else None


def mesh_loader() -> Any:
    """The mesh loader Pinocchio's URDF parser uses by default (coal's ``MeshLoader``, hpp-fcl's before Pinocchio
    3.4), to try the meshes with before Pinocchio loads them; None when neither is installed (Pinocchio built
    without them loads no meshes)."""
    for module in ("coal", "hppfcl"):
        with contextlib.suppress(ImportError):
            return __import__(module).MeshLoader()
    return None


def unreadable_reason(path: Path, scale: np.ndarray, loader) -> str | None:
    """Why the mesh file ``path`` cannot be loaded by ``loader`` (see :func:`mesh_loader`) at ``scale`` (3,), or
    None when it can (or there is no loader)."""
    if loader is None:
        return None
    try:
        loader.load(str(path), scale)
    except Exception as error:  # whatever the mesh loader (assimp) raises, the mesh is not drawn
        return _why_unreadable(path, error)
    return None


def _why_unreadable(path: Path, error: Exception) -> str:
    """``an empty file``, ``a Git LFS pointer, not the mesh: run git lfs pull``, or ``not a readable mesh: ``
    and the loader's message (without its source location and hints)."""
    with contextlib.suppress(OSError), path.open("rb") as file:
        head = file.read(len(LFS_POINTER))
        if not head:
            return "an empty file"
        if head == LFS_POINTER:
            return "a Git LFS pointer, not the mesh: run git lfs pull"
    skipped = ("From file:", "in function:", "at line:", "Hint:", "Could not load resource")
    lines = [line.strip().removeprefix("message:").strip() for line in str(error).splitlines()]
    said = "; ".join(line for line in lines if line and not line.startswith(skipped))
    return f"not a readable mesh: {said[:200] or type(error).__name__}"


def mesh_scale(mesh) -> np.ndarray:
    """The (3,) ``scale`` of a URDF ``<mesh>`` element (ones when it has none, or not three numbers)."""
    try:
        scale = np.array(mesh.get("scale", "1 1 1").split(), float)
    except ValueError:
        return np.ones(3)
    return scale if scale.shape == (3,) else np.ones(3)


def found_meshes_only(
    xml: str, source: str, tag: str, dirs: list[str], loader=None
) -> tuple[str, list[tuple[str, str]], list[tuple[str, str, str]]]:
    """The URDF text without the ``<visual>`` (or ``<collision>``: ``tag``) elements whose mesh file cannot be
    found, or (given a ``loader``, see :func:`unreadable_reason`) cannot be read, the others naming the file found
    (absolute path); the (link, mesh file name) left out as not found; and the (link, mesh file name, why) left out
    as unreadable.

    The text is returned unchanged when it names no mesh.
    """
    from ..urdf_checks import _parse_xml

    root = _parse_xml(xml, source)
    missing: list[tuple[str, str]] = []
    unreadable: list[tuple[str, str, str]] = []
    changed = False
    for link in _children(root, "link"):
        for element in _children(link, tag):
            mesh = next((m for g in _children(element, "geometry") for m in _children(g, "mesh")), None)
            if mesh is None:
                continue
            name = mesh.get("filename", "")
            found = find_mesh(name, dirs) if name.strip() else None
            why = unreadable_reason(found, mesh_scale(mesh), loader) if found is not None else None
            if found is None:
                link.remove(element)
                missing.append((link.get("name", ""), name))
            elif why is not None:
                link.remove(element)
                unreadable.append((link.get("name", ""), name, why))
            else:
                mesh.set("filename", str(found))
            changed = True
    if not changed:
        return xml, missing, unreadable
    from lxml import etree

    return etree.tostring(root, encoding="unicode"), missing, unreadable


def _children(element, name: str) -> list:
    """The child elements named ``name`` (any namespace: the URDF parser ignores them)."""
    return [c for c in element if isinstance(c.tag, str) and c.tag.rpartition("}")[2] == name]


def pinocchio_q(mech: Mechanism, theta, R_world_platform, p_world_Oprime) -> np.ndarray:
    """Pinocchio configuration vector from joint values and the platform pose, as stored in a sweep.

    See :func:`pkm_dhj.configuration.pinocchio_configuration`.
    """
    from ..configuration import pinocchio_configuration

    return pinocchio_configuration(mech, theta, R_world_platform, p_world_Oprime)


def load_visuals(scene: Scene, mech: Mechanism, clear: tuple[str, ...]) -> Any:
    """Clear ``clear`` (paths a previous drawing made) and (re)load the URDF visuals; returns the visualizer."""
    from pinocchio.visualize import MeshcatVisualizer

    for path in clear:
        if any(p == path or p.startswith(path + "/") for p in scene.record):
            scene.delete(path)
    geometry, missing, unreadable = _geometry(mech)
    robot = MeshcatVisualizer(mech.model, None, geometry)
    robot.initViewer(viewer=scene.vis, open=False, loadModel=False)
    robot.loadViewerModel(rootNodeName="pinocchio")
    scene.robot, scene.mechanism = robot, mech
    scene.missing_meshes, scene.unreadable_meshes = tuple(missing), tuple(unreadable)
    return robot


def platform_visuals(mech: Mechanism, robot) -> list[str]:
    """Scene paths of the visuals of the platform link."""
    frames = mech.model.frames
    return [
        f"{VISUALS}/{g.name}"
        for g in robot.visual_model.geometryObjects
        if frames[g.parentFrame].name == mech.platform_link
    ]


def visual_placements(robot, q: np.ndarray) -> dict[str, np.ndarray]:
    """World transforms (4, 4) of every visual at configuration q (empty without visuals)."""
    import pinocchio as pin

    pin.forwardKinematics(robot.model, robot.data, q)
    pin.updateGeometryPlacements(robot.model, robot.data, robot.visual_model, robot.visual_data)
    return {
        f"{VISUALS}/{g.name}": robot.visual_data.oMg[k].homogeneous
        for k, g in enumerate(robot.visual_model.geometryObjects)
    }


def joint_positions(robot, q: np.ndarray) -> np.ndarray:
    """World positions (njoints, 3) of the joints at configuration q (the universe first) [m]."""
    import pinocchio as pin

    pin.forwardKinematics(robot.model, robot.data, q)
    return np.array([M.translation for M in robot.data.oMi])


def framed_points(robot, q: np.ndarray, placements: dict[str, np.ndarray]) -> np.ndarray:
    """The points (N, 3) [m] the camera and the floor are fitted to: the visual origins, or the joints."""
    if placements:
        return np.array([T[:3, 3] for T in placements.values()])
    return joint_positions(robot, q)


def draw_platform_frame(scene: Scene, T_world_platform: np.ndarray, length: float) -> None:
    """The axes of the platform frame O' (x red, y green, z blue) and its origin."""
    base = f"{PKM}/platform_frame"
    for axis, name in enumerate("xyz"):
        scene.set_object(f"{base}/{name}", cylinder_along(axis, length, 0.04 * length, AXIS_RGB[axis]))
    scene.set_object(f"{base}/origin", sphere(0.07 * length, (0.1, 0.1, 0.1)))
    scene.set_transform(base, T_world_platform)


def floor_height(points: np.ndarray) -> float:
    """Just below the lowest point [m]."""
    return float(np.min(points[:, 2])) - 0.006


def mechanism_box(points: np.ndarray, length_scale: float) -> np.ndarray:
    """The box (2, 3) [m] around ``points`` (N, 3), padded by 15 % of the mechanism's size."""
    p = np.asarray(points, float).reshape(-1, 3)
    if p.size == 0:
        p = np.zeros((1, 3))
    pad = 0.15 * max(length_scale, 1e-3)
    return np.array([p.min(axis=0) - pad, p.max(axis=0) + pad])


def frame_camera(scene: Scene, box: np.ndarray, ground: float) -> None:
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
    scene.set_property("/Grid", "visible", False)
    scene.set_property("/Axes", "visible", False)
    step = 10 ** math.floor(math.log10(max(radius, 1e-3) / 2))  # 0.1 m for a mechanism of about 1 m
    lo = np.floor(box[0, :2] / step - 1) * step
    hi = np.ceil(box[1, :2] / step + 1) * step
    xs, ys = np.arange(lo[0], hi[0] + step / 2, step), np.arange(lo[1], hi[1] + step / 2, step)
    lines = [[[x, ys[0], ground], [x, ys[-1], ground]] for x in xs] + [
        [[xs[0], y, ground], [xs[-1], y, ground]] for y in ys
    ]
    scene.set_object(f"{PKM}/floor", segments(np.array(lines), FLOOR_RGB, opacity=0.5))
    eye = direction * (1.15 * radius / math.sin(math.radians(37.5)))
    # meshcat's camera lives in a frame rotated by +90 deg about x (three.js y up): local = (x, z, -y)
    scene.set_property(CAMERA, "position", [float(eye[0]), float(eye[2]), float(-eye[1])])


def solve_reference(mech: Mechanism) -> Configuration:
    """The reference configuration (q = 0, or the assembled configuration nearest it)."""
    from ..configuration import solve_forward

    values = mech.reference.state.theta[0, list(mech.actuators)]
    return solve_forward(
        mech, start=None, check_limits=True, **{name: float(v) for name, v in zip(mech.actuator_names, values)}
    )
