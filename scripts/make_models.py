"""Write the bundled mechanism models into ``models/``.

The dimension tables of Liu, Huang and Chetwynd (IEEE T-RO 2011) are lost in
the available copy of the paper; the dimensions below are the documented
reconstructions of ``METHOD.md`` section 6:

* 3-RPS: platform joint circle radius a = 250 mm (from the paper), base joint
  circle radius b = 125 mm, reference pose z0 = 636.4 mm (middle of the stroke
  536.4..736.4 mm), theta = 0.
* Tricept (3-UPS&UP): a = 225 mm, b = 500 mm, reference pose z0 = 1100 mm
  (middle of the workspace cylinder z = 1000..1200 mm, radius 500 mm).

Both models are written in metres and radians.  Run from the repository root::

    python scripts/make_models.py
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

MODELS = Path(__file__).resolve().parent.parent / "models"


def beta(i: int) -> float:
    """Position angle of limb ``i`` (1-based): 11 pi/6 - (i - 1) 2 pi/3 [rad]."""
    return 11.0 * math.pi / 6.0 - (i - 1) * 2.0 * math.pi / 3.0


def vec(v) -> str:
    return " ".join(f"{float(x):.12g}" for x in v)


def rpy_z_to(direction) -> np.ndarray:
    """URDF roll-pitch-yaw of a rotation taking the local z axis onto ``direction``."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, d)
    s, c = np.linalg.norm(axis), float(z @ d)
    if s < 1e-12:
        rot = np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    else:
        k = axis / s
        kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        rot = np.eye(3) + s * kx + (1 - c) * kx @ kx
    pitch = math.asin(-max(-1.0, min(1.0, rot[2, 0])))
    roll = math.atan2(rot[2, 1], rot[2, 2])
    yaw = math.atan2(rot[1, 0], rot[0, 0])
    return np.array([roll, pitch, yaw])


class Urdf:
    """A tiny URDF text builder: links with simple visuals, joints, extensions."""

    def __init__(self, name: str, comment: str):
        self.parts = [
            '<?xml version="1.0"?>',
            f"<!-- {comment} -->",
            f'<robot name="{name}" xmlns:pkm="urn:pkm-dhj:1">',
        ]

    def material(self, name: str, rgba) -> None:
        self.parts.append(f'  <material name="{name}"><color rgba="{vec(rgba)}"/></material>')

    def link(self, name: str, visuals=()) -> None:
        if not visuals:
            self.parts.append(f'  <link name="{name}"/>')
            return
        self.parts.append(f'  <link name="{name}">')
        for geometry, xyz, rpy, material in visuals:
            self.parts.append(
                f'    <visual><origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>'
                f"<geometry>{geometry}</geometry>"
                f'<material name="{material}"/></visual>'
            )
        self.parts.append("  </link>")

    def joint(self, name, kind, parent, child, xyz=(0, 0, 0), axis=None, limit=None) -> None:
        body = [f'    <parent link="{parent}"/>', f'    <child link="{child}"/>']
        body.append(f'    <origin xyz="{vec(xyz)}" rpy="0 0 0"/>')
        if axis is not None:
            body.append(f'    <axis xyz="{vec(axis)}"/>')
        if limit is not None:
            body.append(f'    <limit lower="{limit[0]:.12g}" upper="{limit[1]:.12g}" effort="1000" velocity="1"/>')
        self.parts.append(f'  <joint name="{name}" type="{kind}">')
        self.parts.extend(body)
        self.parts.append("  </joint>")

    def raw(self, text: str) -> None:
        self.parts.append("  " + text)

    def write(self, path: Path) -> None:
        path.write_text("\n".join(self.parts + ["</robot>", ""]))
        print(f"wrote {path}")


MATERIALS = {
    "base": (0.35, 0.35, 0.4, 1),
    "leg": (0.75, 0.75, 0.78, 1),
    "rod": (0.9, 0.6, 0.2, 1),
    "joint": (0.2, 0.2, 0.25, 1),
    "platform": (0.25, 0.45, 0.8, 0.9),
    "passive": (0.3, 0.7, 0.4, 1),
}


def add_materials(u: Urdf) -> None:
    for name, rgba in MATERIALS.items():
        u.material(name, rgba)


def cylinder_between(start, end, radius, material):
    """Visual tuple of a cylinder from ``start`` to ``end`` (link-frame points)."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    length = float(np.linalg.norm(end - start))
    geometry = f'<cylinder radius="{radius}" length="{length:.12g}"/>'
    return geometry, (start + end) / 2, rpy_z_to(end - start), material


def sphere(center, radius, material):
    return f'<sphere radius="{radius}"/>', center, (0, 0, 0), material


def disc(radius, thickness, material):
    return f'<cylinder radius="{radius}" length="{thickness}"/>', (0, 0, 0), (0, 0, 0), material


REVOLUTE_LIMIT = (-math.pi / 2, math.pi / 2)
STROKE = (-0.4, 0.4)  # 3-RPS leg stroke [m]
TRICEPT_STROKE = (-0.5, 0.5)  # Tricept leg stroke [m]: covers the workspace cylinder


def rps_leg(u: Urdf, i: int, a: float, b: float, z0: float) -> tuple[np.ndarray, np.ndarray]:
    """R joint at B_i (axis s_1 tangent to the base circle), actuated P along s_2."""
    bi = beta(i)
    B = np.array([b * math.cos(bi), b * math.sin(bi), 0.0])
    A = np.array([a * math.cos(bi), a * math.sin(bi), z0])
    s1 = np.array([-math.sin(bi), math.cos(bi), 0.0])
    L0 = float(np.linalg.norm(A - B))
    s2 = (A - B) / L0
    u.joint(f"leg{i}_R", "revolute", "base", f"leg{i}_cylinder", B, s1, REVOLUTE_LIMIT)
    u.link(
        f"leg{i}_cylinder",
        [sphere((0, 0, 0), 0.02, "joint"), cylinder_between((0, 0, 0), 0.55 * L0 * s2, 0.018, "leg")],
    )
    u.joint(f"leg{i}_P", "prismatic", f"leg{i}_cylinder", f"leg{i}_rod", (0, 0, 0), s2, STROKE)
    u.link(f"leg{i}_rod", [cylinder_between(0.4 * L0 * s2, L0 * s2, 0.011, "rod")])
    return A - B, s2


def write_3rps(path: Path, layout: str) -> None:
    a, b, z0 = 0.250, 0.125, 0.6364
    u = Urdf(
        "3rps" if layout == "floating" else "3rps_tree",
        "3-RPS parallel mechanism (Liu, Huang, Chetwynd 2011, sec. IV.A). Dimensions "
        "reconstruct the lost Table II (METHOD.md sec. 6): platform joint circle a = 250 mm, "
        "base joint circle b = 125 mm; reference pose z0 = 636.4 mm, theta = 0. Units: m, rad. "
        + (
            "Layout: platform on a floating joint, every leg closes on it through a spherical closure."
            if layout == "floating"
            else "Layout: platform at the end of leg 1 (its S joint as three revolutes); legs 2, 3 close on it."
        ),
    )
    add_materials(u)
    u.link("base", [disc(b + 0.03, 0.01, "base")])
    for i in (1, 2, 3):
        tip_offset, _ = rps_leg(u, i, a, b, z0)
        if layout == "tree" and i == 1:
            u.joint("leg1_S1", "revolute", "leg1_rod", "leg1_s1", tip_offset, (1, 0, 0), REVOLUTE_LIMIT)
            u.link("leg1_s1", [sphere((0, 0, 0), 0.025, "joint")])
            u.joint("leg1_S2", "revolute", "leg1_s1", "leg1_s2", (0, 0, 0), (0, 1, 0), REVOLUTE_LIMIT)
            u.link("leg1_s2")
            u.joint("leg1_S3", "revolute", "leg1_s2", "leg1_s3", (0, 0, 0), (0, 0, 1), (-math.pi, math.pi))
            u.link("leg1_s3")
            A1 = np.array([a * math.cos(beta(1)), a * math.sin(beta(1)), 0.0])
            u.joint("platform_mount", "fixed", "leg1_s3", "platform", -A1)
        else:
            u.joint(f"leg{i}_tip", "fixed", f"leg{i}_rod", f"leg{i}_tip", tip_offset)
            u.link(f"leg{i}_tip", [sphere((0, 0, 0), 0.025, "joint")])
    if layout == "floating":
        u.joint("platform_joint", "floating", "base", "platform", (0, 0, z0))
    u.link("platform", [disc(a + 0.02, 0.012, "platform")])
    for i in (1, 2, 3):
        bi = beta(i)
        u.joint(f"platform_A{i}", "fixed", "platform", f"platform_A{i}", (a * math.cos(bi), a * math.sin(bi), 0))
        u.link(f"platform_A{i}")
    for i in (1, 2, 3):
        if layout == "tree" and i == 1:
            continue
        u.raw(f'<pkm:closure name="leg{i}_S" type="spherical" frame1="leg{i}_tip" frame2="platform_A{i}"/>')
    for i in (1, 2, 3):
        u.raw(f'<pkm:actuated joint="leg{i}_P"/>')
    u.raw('<pkm:platform link="platform"/>')
    u.raw('<pkm:task coordinates="z theta psi" orientation="zxz"/>')
    u.raw('<pkm:jacobian method="eq12" motion="1T2R"/>')
    u.write(path)


def write_tricept(path: Path) -> None:
    a, b, z0 = 0.225, 0.500, 1.100
    u = Urdf(
        "tricept",
        "3-UPS&UP parallel mechanism, the Tricept module (Liu, Huang, Chetwynd 2011, sec. IV.B). "
        "Dimensions reconstruct the lost Table III (METHOD.md sec. 6): platform joint circle "
        "a = 225 mm, base joint circle b = 500 mm; reference pose O' = (0, 0, 1100 mm); "
        "task workspace: cylinder of radius 500 mm, z = 1000..1200 mm. Units: m, rad.",
    )
    add_materials(u)
    u.link("base", [disc(b + 0.04, 0.012, "base")])
    for i in (1, 2, 3):
        bi = beta(i)
        B = np.array([b * math.cos(bi), b * math.sin(bi), 0.0])
        A = np.array([a * math.cos(bi), a * math.sin(bi), z0])
        L0 = float(np.linalg.norm(A - B))
        s3 = (A - B) / L0
        s1 = np.array([-math.sin(bi), math.cos(bi), 0.0])
        s2 = np.cross(s3, s1)
        s2 /= np.linalg.norm(s2)
        u.joint(f"leg{i}_U1", "revolute", "base", f"leg{i}_cross", B, s1, REVOLUTE_LIMIT)
        u.link(f"leg{i}_cross", [sphere((0, 0, 0), 0.03, "joint")])
        u.joint(f"leg{i}_U2", "revolute", f"leg{i}_cross", f"leg{i}_cylinder", (0, 0, 0), s2, REVOLUTE_LIMIT)
        u.link(f"leg{i}_cylinder", [cylinder_between((0, 0, 0), 0.55 * L0 * s3, 0.028, "leg")])
        u.joint(f"leg{i}_P", "prismatic", f"leg{i}_cylinder", f"leg{i}_rod", (0, 0, 0), s3, TRICEPT_STROKE)
        u.link(f"leg{i}_rod", [cylinder_between(0.4 * L0 * s3, L0 * s3, 0.018, "rod")])
        u.joint(f"leg{i}_tip", "fixed", f"leg{i}_rod", f"leg{i}_tip", A - B)
        u.link(f"leg{i}_tip", [sphere((0, 0, 0), 0.03, "joint")])
    u.joint("center_U1", "revolute", "base", "center_cross", (0, 0, 0), (1, 0, 0), REVOLUTE_LIMIT)
    u.link("center_cross", [sphere((0, 0, 0), 0.04, "joint")])
    u.joint("center_U2", "revolute", "center_cross", "center_tube", (0, 0, 0), (0, 1, 0), REVOLUTE_LIMIT)
    u.link("center_tube", [cylinder_between((0, 0, 0), (0, 0, 0.5 * z0), 0.04, "passive")])
    u.joint("center_P", "prismatic", "center_tube", "center_rod", (0, 0, 0), (0, 0, 1), (-0.6, 0.6))
    u.link("center_rod", [cylinder_between((0, 0, 0.35 * z0), (0, 0, z0), 0.025, "passive")])
    u.joint("center_tip", "fixed", "center_rod", "center_tip", (0, 0, z0))
    u.link("center_tip")
    u.joint("platform_joint", "floating", "base", "platform", (0, 0, z0))
    u.link("platform", [disc(a + 0.03, 0.015, "platform")])
    for i in (1, 2, 3):
        bi = beta(i)
        u.joint(f"platform_A{i}", "fixed", "platform", f"platform_A{i}", (a * math.cos(bi), a * math.sin(bi), 0))
        u.link(f"platform_A{i}")
    for i in (1, 2, 3):
        u.raw(f'<pkm:closure name="leg{i}_S" type="spherical" frame1="leg{i}_tip" frame2="platform_A{i}"/>')
    u.raw('<pkm:closure name="center_sleeve" type="fixed" frame1="center_tip" frame2="platform"/>')
    for i in (1, 2, 3):
        u.raw(f'<pkm:actuated joint="leg{i}_P"/>')
    u.raw('<pkm:platform link="platform"/>')
    u.raw('<pkm:task coordinates="x y z" orientation="rpy"/>')
    u.raw('<pkm:jacobian method="eq14" independent="translation"/>')
    u.write(path)


def write_3rrr(path: Path) -> None:
    """Planar 3-RRR: base joints actuated, every axis along z; an overconstrained 2T1R mechanism.

    Each limb R-R-R closes on the platform through a revolute closure, so each
    limb leaves 3 constraint wrenches (9 rows of J_c, rank 3). Base joint circle
    0.5 m, platform joint circle 0.15 m, links 0.25 m; at q = 0 the platform
    centre is at (0, 0, 0.05) m with no rotation, each elbow turned the same way.
    """
    rb, rp, link, z0 = 0.5, 0.15, 0.25, 0.05
    u = Urdf(
        "3rrr",
        "Planar 3-RRR parallel mechanism (actuated base joints, all axes along z): base joint circle 0.5 m, "
        "platform joint circle 0.15 m, links 0.25 m; reference pose O' = (0, 0, 50 mm), yaw 0. "
        "An overconstrained 2T1R mechanism with revolute actuators. Units: m, rad.",
    )
    add_materials(u)
    u.link("base", [disc(rb + 0.04, 0.01, "base")])
    full_turn = (-math.pi, math.pi)
    for i in (1, 2, 3):
        angle = math.pi / 2 + (i - 1) * 2 * math.pi / 3
        radial = np.array([math.cos(angle), math.sin(angle), 0.0])
        A = rb * radial + np.array([0, 0, z0])
        C = rp * radial + np.array([0, 0, z0])
        half = (rb - rp) / 2
        normal = np.array([-radial[1], radial[0], 0.0])
        B = (A + C) / 2 + math.sqrt(link**2 - half**2) * normal
        u.joint(f"leg{i}_R1", "revolute", "base", f"leg{i}_crank", A, (0, 0, 1), full_turn)
        u.link(f"leg{i}_crank", [sphere((0, 0, 0), 0.02, "joint"), cylinder_between((0, 0, 0), B - A, 0.012, "leg")])
        u.joint(f"leg{i}_R2", "revolute", f"leg{i}_crank", f"leg{i}_rod", B - A, (0, 0, 1), full_turn)
        u.link(f"leg{i}_rod", [sphere((0, 0, 0), 0.018, "joint"), cylinder_between((0, 0, 0), C - B, 0.01, "rod")])
        u.joint(f"leg{i}_tip", "fixed", f"leg{i}_rod", f"leg{i}_tip", C - B)
        u.link(f"leg{i}_tip", [sphere((0, 0, 0), 0.016, "joint")])
    u.joint("platform_joint", "floating", "base", "platform", (0, 0, z0))
    u.link("platform", [disc(rp + 0.02, 0.008, "platform")])
    for i in (1, 2, 3):
        angle = math.pi / 2 + (i - 1) * 2 * math.pi / 3
        u.joint(
            f"platform_C{i}", "fixed", "platform", f"platform_C{i}", (rp * math.cos(angle), rp * math.sin(angle), 0)
        )
        u.link(f"platform_C{i}")
    for i in (1, 2, 3):
        u.raw(
            f'<pkm:closure name="leg{i}_R3" type="revolute" frame1="leg{i}_tip" frame2="platform_C{i}" axis="0 0 1"/>'
        )
    for i in (1, 2, 3):
        u.raw(f'<pkm:actuated joint="leg{i}_R1"/>')
    u.raw('<pkm:platform link="platform"/>')
    u.raw('<pkm:task coordinates="x y yaw" orientation="rpy"/>')
    u.raw('<pkm:jacobian method="eq12" motion="2T1R"/>')
    u.write(path)


def main() -> None:
    MODELS.mkdir(exist_ok=True)
    write_3rps(MODELS / "3rps.urdf", "floating")
    write_3rps(MODELS / "3rps_tree.urdf", "tree")
    write_tricept(MODELS / "tricept.urdf")
    write_3rrr(MODELS / "3rrr.urdf")


if __name__ == "__main__":
    main()
