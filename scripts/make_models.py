"""Write the bundled mechanism models into ``models/``.

The dimension tables of Liu, Huang and Chetwynd (IEEE T-RO 2011) are lost in
the available copy of the paper; the dimensions below are the documented
reconstructions of ``METHOD.md`` section 6:

* 3-RPS: platform joint circle radius a = 250 mm (from the paper), base joint
  circle radius b = 125 mm, reference pose z0 = 636.4 mm (middle of the stroke
  536.4..736.4 mm), theta = 0.
* Tricept (3-UPS&UP): a = 225 mm, b = 500 mm, reference pose z0 = 1100 mm
  (middle of the workspace cylinder z = 1000..1200 mm, radius 500 mm).

Further models (dimensions chosen for this project, well conditioned at q = 0;
each writer's docstring states them):

* Delta (``delta.urdf``), 6-UPS Stewart-Gough (``stewart.urdf``), 3-PRS
  (``3prs.urdf``) and a spherical 3-RRR wrist (``spm.urdf``).  Their
  dimensions MUST match the dicts ``DELTA``, ``STEWART``, ``PRS`` and ``SPM``
  of ``tests/oracles.py``, whose closed-form oracles check these files
  (``tests/test_oracles_selfcheck.py``); change both together.

All models are written in metres and radians.  Run from the repository root::

    python scripts/make_models.py
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from pkm_dhj.files import write_text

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
        write_text(path, "\n".join(self.parts + ["</robot>", ""]))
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


# ---------------------------------------------------------------------------------------------
# Delta, Stewart-Gough, 3-PRS and spherical 3-RRR.  Their dimensions MUST match the dicts DELTA,
# STEWART, PRS and SPM of tests/oracles.py.
# ---------------------------------------------------------------------------------------------

HALF_TURN = (-math.pi / 2, math.pi / 2)
FULL_TURN = (-math.pi, math.pi)
EZ = np.array([0.0, 0.0, 1.0])


def written(v) -> np.ndarray:
    """``v`` rounded the way :func:`vec` writes it (12 significant digits).

    The new writers chain joint origins from written values and compute the last offset of each
    loop from them, so that the closure frames coincide at q = 0 to rounding of one number.
    """
    return np.array([float(f"{float(x):.12g}") for x in np.atleast_1d(v)])


def unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def arc(center, start, end, radius, material, segments=6):
    """Visual tuples of a polyline along the great circle from ``start`` to ``end`` (unit axes)."""
    start, end = unit(start), unit(end)
    angle = math.acos(max(-1.0, min(1.0, float(start @ end))))
    normal = unit(np.cross(start, end))
    pts = []
    for k in range(segments + 1):
        t = angle * k / segments
        pts.append(center + radius * (math.cos(t) * start + math.sin(t) * np.cross(normal, start)))
    return [cylinder_between(pts[k], pts[k + 1], 0.006, material) for k in range(segments)]


def write_delta(path: Path) -> None:
    """Spatial Delta (Clavel): three actuated shoulders, parallelogram S-S forearms, 3T.

    Dimensions (MUST match ``DELTA`` in tests/oracles.py): shoulder axes at R_b = 200 mm from the
    base centre (base plane z = 0), limb i at position angle (i - 1) 120 deg, shoulder axis u_i
    tangent to the base circle (a positive shoulder turn lowers the arm); upper arm L_a = 250 mm;
    rods L_b = 550 mm, parallelogram width w = 80 mm (rods at +-w/2 along u_i, rod j = 1 at +w/2);
    platform rod-pair midpoints at R_p = 50 mm from O'.  Reference pose O' = (0, 0, -450 mm), the
    arms 14.81 deg below the horizontal (elbows out).  Task workspace: cylinder of radius 150 mm,
    z = -550..-350 mm.  Each elbow spherical joint is rod{i}{j}_S1 (along u_i), _S2 (u_i x rod),
    _S3 (along the rod: an idle spin); 6 idle spins, mobility 3.
    """
    Rb, Rp, La, Lb, w, z0 = 0.200, 0.050, 0.250, 0.550, 0.080, -0.450
    u = Urdf(
        "delta",
        "Spatial Delta (Clavel): 3 actuated shoulder revolutes arm{i}_R, parallelogram forearms of two "
        "S-S rods each, translating platform. Dimensions: shoulder circle R_b = 200 mm (base plane z = 0), "
        "limbs at 0, 120, 240 deg, shoulder axes tangent; upper arm L_a = 250 mm; rods L_b = 550 mm; "
        "parallelogram width w = 80 mm; platform rod-pair midpoints at R_p = 50 mm. Reference pose "
        "O' = (0, 0, -450 mm), arms 14.81 deg below the horizontal (elbows out). Task workspace: cylinder "
        "radius 150 mm, z = -550..-350 mm. Elbow spherical joints as three revolutes (axes: shoulder "
        "direction, normal, rod); the rod spins are idle. Units: m, rad.",
    )
    add_materials(u)
    u.link("base", [disc(Rb + 0.05, 0.01, "base")])
    origin = written([0.0, 0.0, z0])
    platform_frames = []
    for i in (1, 2, 3):
        angle = (i - 1) * 2.0 * math.pi / 3.0
        r = np.array([math.cos(angle), math.sin(angle), 0.0])
        t = np.array([-math.sin(angle), math.cos(angle), 0.0]) + 0.0  # + 0.0: no "-0" in the file
        C = written(Rb * r)
        # reference arm angle below the horizontal: |O' + R_p r - E| = L_b, elbow-out root
        d = np.array([0.0, 0.0, z0]) + Rp * r - Rb * r
        A, B = float(d @ r), -float(d @ EZ)
        K = (float(d @ d) + La**2 - Lb**2) / (2.0 * La)
        theta0 = math.atan2(B, A) - math.acos(K / math.hypot(A, B))
        E = Rb * r + La * (math.cos(theta0) * r - math.sin(theta0) * EZ)
        s0 = (np.array([0.0, 0.0, z0]) + Rp * r - E) / Lb
        n = unit(np.cross(s0, t))
        u.joint(f"arm{i}_R", "revolute", "base", f"arm{i}", C, t, HALF_TURN)
        u.link(
            f"arm{i}",
            [
                sphere((0, 0, 0), 0.02, "joint"),
                cylinder_between((0, 0, 0), E - C, 0.014, "leg"),
                cylinder_between(E - C - 0.5 * w * t, E - C + 0.5 * w * t, 0.008, "leg"),
            ],
        )
        for j in (1, 2):
            offset = (0.5 if j == 1 else -0.5) * w * t
            elbow = written(E + offset - C)
            elbow_world = C + elbow
            name = f"rod{i}{j}"
            u.joint(f"{name}_S1", "revolute", f"arm{i}", f"{name}_s1", elbow, t, HALF_TURN)
            u.link(f"{name}_s1", [sphere((0, 0, 0), 0.011, "joint")])
            u.joint(f"{name}_S2", "revolute", f"{name}_s1", f"{name}_s2", (0, 0, 0), n, HALF_TURN)
            u.link(f"{name}_s2")
            u.joint(f"{name}_S3", "revolute", f"{name}_s2", name, (0, 0, 0), s0, FULL_TURN)
            attach = written(Rp * r + offset)
            platform_frames.append((f"platform_P{i}{j}", attach))
            tip = written(origin + attach - elbow_world)
            u.link(name, [cylinder_between((0, 0, 0), tip, 0.005, "rod")])
            u.joint(f"{name}_tip", "fixed", name, f"{name}_tip", tip)
            u.link(f"{name}_tip", [sphere((0, 0, 0), 0.01, "joint")])
    u.joint("platform_joint", "floating", "base", "platform", origin)
    u.link("platform", [disc(Rp + 0.035, 0.01, "platform")])
    for name, attach in platform_frames:
        u.joint(name, "fixed", "platform", name, attach)
        u.link(name)
    for i in (1, 2, 3):
        for j in (1, 2):
            u.raw(
                f'<pkm:closure name="rod{i}{j}_S" type="spherical" frame1="rod{i}{j}_tip" frame2="platform_P{i}{j}"/>'
            )
    for i in (1, 2, 3):
        u.raw(f'<pkm:actuated joint="arm{i}_R"/>')
    u.raw('<pkm:platform link="platform"/>')
    u.raw('<pkm:task coordinates="x y z" orientation="rpy"/>')
    u.raw('<pkm:jacobian method="eq12" motion="3T"/>')
    u.write(path)


def write_stewart(path: Path) -> None:
    """6-UPS Stewart-Gough platform, semi-regular hexagons, floating layout, 3T3R.

    Dimensions (MUST match ``STEWART`` in tests/oracles.py): base U joints on a circle of 500 mm,
    in pairs at 120 k -+ 15 deg (k = 0, 1, 2; legs 2k+1, 2k+2); platform S joints on a circle of
    300 mm, leg 2k+1 at 120 k - 45 deg, leg 2k+2 at 120 k + 45 deg (pairs at 60, 180, 300 deg
    -+ 15 deg); reference pose O' = (0, 0, 600 mm), platform parallel to the
    base (legs 663.5 mm).  U axes: leg{i}_U1 horizontal and perpendicular to the leg, leg{i}_U2 =
    leg x U1.  J_pa point set: radius 300 mm, angles 60, 180, 300 deg.  Task workspace:
    x, y in a disc of radius 100 mm, z = 500..700 mm, roll, pitch within +-0.2 rad, yaw +-0.3 rad.
    """
    rb, rp, gb, gp, z0 = 0.500, 0.300, math.radians(15.0), math.radians(15.0), 0.600
    stroke = (-0.3, 0.3)
    u = Urdf(
        "stewart",
        "6-UPS Stewart-Gough platform (semi-regular hexagons). Dimensions: base U joints on a 500 mm circle in "
        "pairs at 0, 120, 240 deg -+ 15 deg; platform S joints on a 300 mm circle in pairs at 60, 180, 300 deg "
        "-+ 15 deg (leg 2k+1 at 120k - 45 deg, leg 2k+2 at 120k + 45 deg); reference pose O' = (0, 0, 600 mm), "
        "platform parallel to the base. Actuated prismatic legs leg{i}_P. Task workspace: x, y in a disc of "
        "radius 100 mm, z = 500..700 mm, |roll|, |pitch| <= 0.2 rad, |yaw| <= 0.3 rad. Units: m, rad.",
    )
    add_materials(u)
    u.link("base", [disc(rb + 0.04, 0.012, "base")])
    origin = written([0.0, 0.0, z0])
    attachments = []
    for k in range(3):
        c = k * 2.0 * math.pi / 3.0
        for sign in (-1.0, 1.0):
            i = 2 * k + (1 if sign < 0 else 2)
            B = written(rb * np.array([math.cos(c + sign * gb), math.sin(c + sign * gb), 0.0]))
            ap = c + sign * (math.pi / 3.0 - gp)
            attach = written(rp * np.array([math.cos(ap), math.sin(ap), 0.0]))
            attachments.append((i, attach))
            leg = origin + attach - B
            L0 = float(np.linalg.norm(leg))
            s = leg / L0
            s1 = unit(np.cross(EZ, s))
            s2 = unit(np.cross(s, s1))
            u.joint(f"leg{i}_U1", "revolute", "base", f"leg{i}_cross", B, s1, HALF_TURN)
            u.link(f"leg{i}_cross", [sphere((0, 0, 0), 0.025, "joint")])
            u.joint(f"leg{i}_U2", "revolute", f"leg{i}_cross", f"leg{i}_cylinder", (0, 0, 0), s2, HALF_TURN)
            u.link(f"leg{i}_cylinder", [cylinder_between((0, 0, 0), 0.55 * L0 * s, 0.022, "leg")])
            u.joint(f"leg{i}_P", "prismatic", f"leg{i}_cylinder", f"leg{i}_rod", (0, 0, 0), s, stroke)
            tip = written(leg)
            u.link(f"leg{i}_rod", [cylinder_between(0.4 * tip, tip, 0.014, "rod")])
            u.joint(f"leg{i}_tip", "fixed", f"leg{i}_rod", f"leg{i}_tip", tip)
            u.link(f"leg{i}_tip", [sphere((0, 0, 0), 0.022, "joint")])
    u.joint("platform_joint", "floating", "base", "platform", origin)
    u.link("platform", [disc(rp + 0.03, 0.015, "platform")])
    for i, attach in sorted(attachments):
        u.joint(f"platform_A{i}", "fixed", "platform", f"platform_A{i}", attach)
        u.link(f"platform_A{i}")
    for i in range(1, 7):
        u.raw(f'<pkm:closure name="leg{i}_S" type="spherical" frame1="leg{i}_tip" frame2="platform_A{i}"/>')
    for i in range(1, 7):
        u.raw(f'<pkm:actuated joint="leg{i}_P"/>')
    u.raw('<pkm:platform link="platform"/>')
    u.raw('<pkm:task coordinates="x y z roll pitch yaw" orientation="rpy"/>')
    angles = vec([math.pi / 3.0, math.pi, 5.0 * math.pi / 3.0])
    u.raw(f'<pkm:jacobian method="eq12" motion="3T3R" radius="{rp:.12g}" angles="{angles}"/>')
    u.write(path)


def write_3prs(path: Path) -> None:
    """3-PRS (1T2R): vertical actuated rails, R tangent to the rail circle, S on the platform.

    Dimensions (MUST match ``PRS`` in tests/oracles.py): rails on a circle b = 300 mm, platform
    joint circle a = 150 mm, links L = 300 mm (R centre to S centre); limb angles
    beta_i = 11 pi/6 - (i - 1) 2 pi/3 (as the 3-RPS).  Reference pose O' = (0, 0, 500 mm),
    theta = psi = 0; the R centres (slider origins) are then at z = 500 - sqrt(300^2 - 150^2) =
    240.19 mm.  Task workspace: z = 450..550 mm, theta = 0..25 deg, psi = 0..360 deg.
    """
    a, b, L, z0 = 0.150, 0.300, 0.300, 0.500
    h0 = z0 - math.sqrt(L**2 - (b - a) ** 2)
    stroke = (-0.2, 0.2)
    u = Urdf(
        "3prs",
        "3-PRS parallel mechanism (1T2R): vertical actuated rails leg{i}_P on a circle b = 300 mm, revolute "
        "leg{i}_R tangent to that circle on each slider, links L = 300 mm to the platform S joints on a circle "
        "a = 150 mm; limb angles 11 pi/6 - (i-1) 2 pi/3. Reference pose O' = (0, 0, 500 mm), theta = psi = 0 "
        "(sliders at z = 240.19 mm). Task workspace: z = 450..550 mm, theta = 0..25 deg, psi = 0..360 deg. "
        "Units: m, rad.",
    )
    add_materials(u)
    rails = []
    for i in (1, 2, 3):
        r = np.array([math.cos(beta(i)), math.sin(beta(i)), 0.0])
        rails.append(cylinder_between(b * r, b * r + (h0 + 0.25) * EZ, 0.01, "base"))
    u.link("base", [disc(b + 0.04, 0.01, "base")] + rails)
    origin = written([0.0, 0.0, z0])
    for i in (1, 2, 3):
        bi = beta(i)
        r = np.array([math.cos(bi), math.sin(bi), 0.0])
        t = np.array([-math.sin(bi), math.cos(bi), 0.0]) + 0.0
        centre = written(b * r + h0 * EZ)
        attach = written(a * r)
        u.joint(f"leg{i}_P", "prismatic", "base", f"leg{i}_slider", centre, (0, 0, 1), stroke)
        u.link(f"leg{i}_slider", [sphere((0, 0, 0), 0.02, "joint")])
        u.joint(f"leg{i}_R", "revolute", f"leg{i}_slider", f"leg{i}_link", (0, 0, 0), t, HALF_TURN)
        tip = written(origin + attach - centre)
        u.link(f"leg{i}_link", [cylinder_between((0, 0, 0), tip, 0.012, "leg")])
        u.joint(f"leg{i}_tip", "fixed", f"leg{i}_link", f"leg{i}_tip", tip)
        u.link(f"leg{i}_tip", [sphere((0, 0, 0), 0.02, "joint")])
    u.joint("platform_joint", "floating", "base", "platform", origin)
    u.link("platform", [disc(a + 0.02, 0.012, "platform")])
    for i in (1, 2, 3):
        bi = beta(i)
        attach = written(a * np.array([math.cos(bi), math.sin(bi), 0.0]))
        u.joint(f"platform_A{i}", "fixed", "platform", f"platform_A{i}", attach)
        u.link(f"platform_A{i}")
    for i in (1, 2, 3):
        u.raw(f'<pkm:closure name="leg{i}_S" type="spherical" frame1="leg{i}_tip" frame2="platform_A{i}"/>')
    for i in (1, 2, 3):
        u.raw(f'<pkm:actuated joint="leg{i}_P"/>')
    u.raw('<pkm:platform link="platform"/>')
    u.raw('<pkm:task coordinates="z theta psi" orientation="zxz"/>')
    u.raw('<pkm:jacobian method="eq12" motion="1T2R"/>')
    u.write(path)


def write_spm(path: Path) -> None:
    """Spherical 3-RRR wrist (3R): every revolute axis through the rotation centre O'.

    Dimensions (MUST match ``SPM`` in tests/oracles.py): O' = (0, 0, 300 mm), the platform link
    origin; every joint origin on the sphere of radius r = 100 mm about O'.  Link angles
    alpha1 = alpha2 = 90 deg.  Base axes u_i at 60 deg from -z (pointing down and out), azimuths
    -90, 30, 150 deg; platform axes v_i (at q = 0) at 60 deg from +z, azimuths those of u_i plus
    acos(cot(60 deg)^2) = 70.53 deg, so that u_i . v_i = 0; intermediate axes w_i = u_i x v_i
    (unit).  At q = 0 (identity orientation) each limb's u, w, v are mutually orthogonal.
    Task workspace: |roll|, |pitch| <= 0.4 rad, |yaw| <= 0.6 rad.  J_pa point set radius r.
    """
    r, zc, eta = 0.100, 0.300, math.radians(60.0)
    offset = math.acos(1.0 / math.tan(eta) ** 2)
    u = Urdf(
        "spm",
        "Spherical 3-RRR parallel wrist (3R), all axes through the centre O' = (0, 0, 300 mm) (platform "
        "origin). Joint origins on a sphere r = 100 mm about O'. Link angles alpha1 = alpha2 = 90 deg; base "
        "axes 60 deg from -z at azimuths -90, 30, 150 deg (actuated leg{i}_R1); platform axes 60 deg from +z "
        "at azimuths +70.53 deg from the base ones (u_i . v_i = 0); intermediate axes w_i = u_i x v_i. "
        "Reference orientation: identity. Task workspace: |roll|, |pitch| <= 0.4 rad, |yaw| <= 0.6 rad. "
        "Units: m, rad.",
    )
    add_materials(u)
    origin = written([0.0, 0.0, zc])
    axes = []
    for k in range(3):
        lam = -math.pi / 2 + k * 2.0 * math.pi / 3.0
        mu = lam + offset
        uu = np.array([math.sin(eta) * math.cos(lam), math.sin(eta) * math.sin(lam), -math.cos(eta)])
        vv = np.array([math.sin(eta) * math.cos(mu), math.sin(eta) * math.sin(mu), math.cos(eta)])
        axes.append((uu, unit(np.cross(uu, vv)), vv))
    base_visuals = [disc(0.16, 0.01, "base")]
    for uu, _, _ in axes:
        joint_point = origin + r * uu
        base_visuals.append(cylinder_between(joint_point * np.array([1.0, 1.0, 0.0]), joint_point, 0.008, "base"))
    u.link("base", base_visuals)
    for k, (uu, ww, vv) in enumerate(axes):
        i = k + 1
        B = written(origin + r * uu)
        Wp = written(r * ww - r * uu)
        u.joint(f"leg{i}_R1", "revolute", "base", f"leg{i}_proximal", B, uu, HALF_TURN)
        u.link(f"leg{i}_proximal", [sphere((0, 0, 0), 0.012, "joint")] + arc(-r * uu, uu, ww, r, "leg"))
        u.joint(f"leg{i}_R2", "revolute", f"leg{i}_proximal", f"leg{i}_distal", Wp, ww, HALF_TURN)
        attach = written(r * vv)
        tip = written(origin + attach - (B + Wp))
        u.link(f"leg{i}_distal", [sphere((0, 0, 0), 0.012, "joint")] + arc(-r * ww, ww, vv, r, "rod"))
        u.joint(f"leg{i}_tip", "fixed", f"leg{i}_distal", f"leg{i}_tip", tip)
        u.link(f"leg{i}_tip", [sphere((0, 0, 0), 0.012, "joint")])
    u.joint("platform_joint", "floating", "base", "platform", origin)
    attachments = [written(r * vv) for _, _, vv in axes]
    u.link(
        "platform",
        [sphere((0, 0, 0), 0.01, "platform")]
        + [cylinder_between(attachments[k], attachments[(k + 1) % 3], 0.008, "platform") for k in range(3)],
    )
    for k, attach in enumerate(attachments):
        u.joint(f"platform_C{k + 1}", "fixed", "platform", f"platform_C{k + 1}", attach)
        u.link(f"platform_C{k + 1}")
    for k, (_, _, vv) in enumerate(axes):
        i = k + 1
        u.raw(
            f'<pkm:closure name="leg{i}_R3" type="revolute" frame1="leg{i}_tip" frame2="platform_C{i}" '
            f'axis="{vec(vv)}"/>'
        )
    for i in (1, 2, 3):
        u.raw(f'<pkm:actuated joint="leg{i}_R1"/>')
    u.raw('<pkm:platform link="platform"/>')
    u.raw('<pkm:task coordinates="roll pitch yaw" orientation="rpy"/>')
    u.raw(f'<pkm:jacobian method="eq12" motion="3R" radius="{r:.12g}"/>')
    u.write(path)


def main() -> None:
    MODELS.mkdir(exist_ok=True)
    write_3rps(MODELS / "3rps.urdf", "floating")
    write_3rps(MODELS / "3rps_tree.urdf", "tree")
    write_tricept(MODELS / "tricept.urdf")
    write_3rrr(MODELS / "3rrr.urdf")
    write_delta(MODELS / "delta.urdf")
    write_stewart(MODELS / "stewart.urdf")
    write_3prs(MODELS / "3prs.urdf")
    write_spm(MODELS / "spm.urdf")


if __name__ == "__main__":
    main()
