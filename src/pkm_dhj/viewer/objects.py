"""The three.js objects the viewer draws, built with ``meshcat.geometry`` and lowered to meshcat's wire form.

Meshcat has classes for spheres, cylinders, point clouds, line segments,
Lambert and basic materials, PNG images and textures; they are used here.  It
has no plane geometry (the legend panel is a textured plane): one is added
here.  Meshcat's objects carry no placement other than their geometry's
intrinsic transform, nor a draw order: :func:`lowered` writes the object's
matrix (three.js, column-major) and extra fields (``renderOrder``, ``name``)
into the lowered object.

Every function returns the lowered object (a dict), ready for
:meth:`pkm_dhj.viewer.Scene.set_object`.  Lengths in metres, colours as RGB
in [0, 1].
"""

from __future__ import annotations

import functools

import numpy as np

from .scene import import_meshcat

THREE_DOUBLE_SIDE = 2
THREE_CLAMP_TO_EDGE = 1001
THREE_LINEAR_FILTER = 1006


def _g():
    return import_meshcat().geometry


def hex_colour(rgb) -> int:
    """``0xRRGGBB`` of an RGB colour in [0, 1]."""
    r, g, b = (int(round(255 * float(np.clip(c, 0.0, 1.0)))) for c in rgb[:3])
    return (r << 16) + (g << 8) + b


def lowered(obj, matrix=None, **extra) -> dict:
    """A meshcat object in wire form, placed by ``matrix`` (4, 4) in its parent, with extra object fields."""
    data = obj.lower()
    if matrix is not None:
        data["object"]["matrix"] = [float(v) for v in np.asarray(matrix, float).T.ravel()]  # three.js: column-major
    data["object"].update(extra)
    return data


def lambert(rgb, opacity: float = 1.0):
    """A matte material (``MeshLambertMaterial``), double-sided, transparent when ``opacity`` < 1."""
    return _g().MeshLambertMaterial(color=hex_colour(rgb), opacity=float(opacity), side=THREE_DOUBLE_SIDE)


def sphere(radius: float, rgb, opacity: float = 1.0) -> dict:
    """A sphere of ``radius`` centred on its node's origin."""
    g = _g()
    return lowered(g.Mesh(g.Sphere(float(radius)), lambert(rgb, opacity)))


def cylinder_along(axis: int, length: float, radius: float, rgb) -> dict:
    """A cylinder from the origin along x, y or z (``axis`` 0, 1, 2; three.js cylinders run along y)."""
    g = _g()
    T = np.eye(4)
    if axis == 0:
        T[:3, :3] = [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]  # y -> x
    elif axis == 2:
        T[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]  # y -> z
    T[:3, 3] = 0.5 * length * np.eye(3)[axis]
    cylinder = g.Cylinder(float(length), float(radius))
    cylinder.radialSegments = 16
    return lowered(g.Mesh(cylinder, lambert(rgb)), matrix=T)


def points(positions: np.ndarray, colours: np.ndarray, size: float, name: str) -> dict:
    """A three.js ``Points`` object: one vertex and one colour per point (N, 3) [m], [0..1]."""
    g = _g()
    geometry = g.PointsGeometry(
        np.ascontiguousarray(np.asarray(positions, np.float32).T),
        np.ascontiguousarray(np.asarray(colours, np.float32).T),
    )
    return lowered(g.Points(geometry, g.PointsMaterial(size=float(size), color=0xFFFFFF)), name=name)


def segments(segments: np.ndarray, rgb, opacity: float = 0.6) -> dict:
    """Line segments (M, 2, 3) [m] in one colour."""
    g = _g()
    vertices = np.asarray(segments, float).reshape(-1, 3).astype(np.float32)
    material = g.LineBasicMaterial(color=hex_colour(rgb), opacity=float(opacity))
    return lowered(g.LineSegments(g.PointsGeometry(np.ascontiguousarray(vertices.T)), material))


def loops(polylines: list[np.ndarray]) -> np.ndarray:
    """Closed polylines (each (M, 3)) as segments (K, 2, 3); a two-point polyline is one segment."""
    out = [
        np.stack([p[:-1], p[1:]], axis=1) if len(p) == 2 else np.stack([p, np.roll(p, -1, axis=0)], axis=1)
        for p in polylines
    ]
    return np.concatenate(out) if out else np.zeros((0, 2, 3))


def image_panel(png: bytes, width: float, height: float, matrix: np.ndarray) -> dict:
    """A plane of ``width`` x ``height`` showing a PNG, drawn over everything (for the legend)."""
    g = _g()
    texture = g.ImageTexture(
        g.PngImage(png),
        wrap=[THREE_CLAMP_TO_EDGE, THREE_CLAMP_TO_EDGE],
        minFilter=THREE_LINEAR_FILTER,
        magFilter=THREE_LINEAR_FILTER,
        generateMipmaps=False,
    )
    material = g.MeshBasicMaterial(
        color=0xFFFFFF,
        map=texture,
        transparent=True,
        opacity=1.0,
        side=THREE_DOUBLE_SIDE,
        depthTest=False,
        depthWrite=False,
    )
    return lowered(g.Mesh(_plane_geometry()(width, height), material), matrix=matrix, renderOrder=1000, name="legend")


@functools.cache
def _plane_geometry():
    """Meshcat has no plane: a ``Geometry`` lowered to a three.js ``PlaneGeometry`` (width along x, height along y)."""

    import_meshcat()
    from meshcat.geometry import Geometry

    class PlaneGeometry(Geometry):
        def __init__(self, width: float, height: float):
            super().__init__()
            self.width, self.height = float(width), float(height)

        def lower(self, object_data):
            return {
                "uuid": self.uuid,
                "type": "PlaneGeometry",
                "width": self.width,
                "height": self.height,
                "widthSegments": 1,
                "heightSegments": 1,
            }

    return PlaneGeometry
