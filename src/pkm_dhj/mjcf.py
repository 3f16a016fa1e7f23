"""MuJoCo models (MJCF): loops closed by ``<equality>`` constraints, read with Pinocchio's MJCF parser.

An MJCF file is turned into URDF text with ``pkm:`` elements, then loaded
like any URDF (every check applies).  The kinematic tree, the joint
placements and the constraint placements come from
``pinocchio.buildModelAndConstraintsFromMJCF``; what Pinocchio does not keep
(joint and constraint names, joint limits, actuators) is read from the XML:

* each body is a link named after it (at the body frame; a body without a
  name, and MuJoCo 3's ``<frame>``, are refused: Pinocchio 4.1 leaves out
  a ``<body>`` without attributes, losing or misplacing the bodies in it,
  reads a second unnamed body as a copy of the first, and leaves out what a
  ``<frame>`` holds); a body with one
  joint hangs from its parent on that joint, a body with several joints on a
  chain of them (intermediate links ``<joint>_link``);
* ``hinge`` -> URDF ``revolute`` (``continuous`` when unlimited), ``slide``
  -> ``prismatic``; ``ball`` -> three continuous joints about the ball
  frame's x, y, z axes, named ``<joint>_x``, ``<joint>_y``, ``<joint>_z``
  (a ball's cone limit is not carried over); ``free`` joints are refused;
* ``range`` and ``limited`` as MuJoCo reads them (``<default>`` classes,
  ``childclass``, ``<compiler angle=... autolimits=...>``; hinge ranges in
  degrees unless ``angle="radian"``);
* sites are fixed frames named after them;
* ``<connect>`` -> a ``spherical`` ``pkm:closure``, ``<weld>`` -> ``fixed``
  (``placement="coincident"``), named by their ``name`` attribute (else
  ``connect1``, ``weld1``, ... in file order), between the frames
  ``<name>_frame1`` and ``<name>_frame2``.  Pinocchio must read each of them
  (its constraint models give the two joints); the frames are placed by
  MuJoCo's rules on Pinocchio's body frames (a connect's ``anchor`` in
  body1's frame, a weld's ``relpose`` and ``anchor``), since Pinocchio 4.1
  places a connect anchor in the frame of the body's joint, which differs
  for a body without joints or with a joint ``pos``;
* ``<actuator>`` elements with ``joint=`` -> ``pkm:actuated``, in file order.

The platform and the task coordinates are given as load options
(``platform=``, ``task=``), as MJCF has no element for them.  The URDF is
checked against Pinocchio's MJCF model (forward kinematics of every body,
site and constraint frame at random configurations) before it is returned.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np
import pinocchio as pin
from lxml import etree

from .errors import ModelError, NameNotFound
from .sources import NAMESPACE, describe, read_limited
from .urdf_checks import MAX_MODEL_BYTES, _captured_stderr

HEAD_BYTES = 64 * 1024  # is_mjcf reads at most this much of a file
UNIT_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}
ONE_DOF = ("hinge", "slide")
EQUALITIES = {"connect": "spherical", "weld": "fixed"}
SELF_CHECK_POSES = 5
SELF_CHECK_TOLERANCE = 1e-9  # relative to the model size


def is_mjcf(path: str | Path) -> bool:
    """Whether ``path`` is an ``.xml`` file whose root element is ``<mujoco>`` (reads only its first bytes)."""
    p = Path(path)
    if p.suffix.lower() != ".xml" or not p.is_file():
        return False
    try:
        with open(p, "rb") as handle:
            head = handle.read(HEAD_BYTES)
    except OSError:
        return False
    head = re.sub(rb"<\?.*?\?>|<!--.*?-->|<!DOCTYPE[^>]*>", b"", head, flags=re.S)
    match = re.search(rb"<\s*([A-Za-z_][\w.:-]*)", head)
    return match is not None and match.group(1) == b"mujoco"


# ---------------------------------------------------------------------------
# the XML: what Pinocchio does not keep
# ---------------------------------------------------------------------------


@dataclass
class _Joint:
    """One MJCF joint as MuJoCo reads it: name, type, limits [rad or m] (None: unlimited)."""

    name: str
    kind: str
    element: Any
    limits: tuple[float, float] | None = None


@dataclass
class _Body:
    name: str
    element: Any
    joints: list[_Joint] = field(default_factory=list)


def _parse(path: Path):
    """The MJCF root element, read safely (size limit, no entities, no network, no DOCTYPE)."""
    text = read_limited(path, MAX_MODEL_BYTES)
    parser = etree.XMLParser(resolve_entities=False, no_network=True, remove_comments=True, load_dtd=False)
    try:
        root = etree.fromstring(text.encode("utf-8"), parser)
    except (etree.LxmlError, ValueError, LookupError) as exc:
        raise ModelError(f"not well-formed XML: {exc}", str(path)) from None
    if root is None or etree.QName(root).localname != "mujoco":
        raise ModelError("not a MuJoCo model: the root element must be <mujoco>", str(path))
    docinfo = root.getroottree().docinfo
    if docinfo.doctype or docinfo.internalDTD is not None:
        raise ModelError("a <!DOCTYPE> (entity declarations) is not accepted in an MJCF model; remove it", str(path))
    for el in root.iter("include"):
        raise ModelError("<include> is not supported: merge the included file into the model", str(path), describe(el))
    for el in root.iter("frame"):  # (MuJoCo 3)
        raise ModelError(
            "<frame> is not supported: Pinocchio's MJCF parser leaves out everything in it. Move its bodies (and "
            "sites, geoms) out of it, with the frame's pos and orientation folded into theirs",
            str(path),
            describe(el),
        )
    for el in root.iter("body"):
        if not (el.get("name") or "").strip():
            raise ModelError(
                "a <body> has no name (attribute name=...): Pinocchio's MJCF parser leaves out a <body> without "
                "attributes, with its joints, and loses or misplaces the bodies in it, and it mixes up bodies "
                "without names; give the body a name",
                str(path),
                describe(el),
            )
    return root


def _defaults(root) -> dict[str, dict[str, str]]:
    """Joint attributes of every ``<default>`` class, inherited down the class tree ("main": the top one)."""
    out: dict[str, dict[str, str]] = {"main": {}}

    def visit(el, inherited: dict[str, str], name: str) -> None:
        own = dict(inherited)
        for joint in el.findall("joint"):
            own.update(joint.attrib)
        out[name] = own
        for child in el.findall("default"):
            visit(child, own, child.get("class", name))

    for top in root.findall("default"):
        visit(top, {}, top.get("class", "main"))
    return out


def _joint_class(el) -> str:
    if el.get("class"):
        return str(el.get("class"))
    for ancestor in el.iterancestors("body"):
        if ancestor.get("childclass"):
            return str(ancestor.get("childclass"))
    return "main"


def _limits(attrs: dict[str, str], kind: str, degrees: bool, autolimits: bool, source: str, el):
    """``(lower, upper)`` [rad or m] of a limited joint, or None (MuJoCo's ``limited``/``range`` rules)."""
    limited = attrs.get("limited", "auto")
    if limited not in ("true", "false", "auto"):
        raise ModelError(f"limited='{limited}' must be true, false or auto", source, describe(el))
    if limited == "false" or (limited == "auto" and ("range" not in attrs or not autolimits)):
        return None
    try:
        lower, upper = (float(t) for t in attrs.get("range", "").split())
    except ValueError:
        raise ModelError(
            f"a limited joint needs range='lower upper'; got '{attrs.get('range', '')}'", source, describe(el)
        ) from None
    scale = math.pi / 180 if kind == "hinge" and degrees else 1.0
    return lower * scale, upper * scale


def _bodies(root, source: str) -> list[_Body]:
    """The bodies in document order (Pinocchio's order), with their joints read the MuJoCo way."""
    compiler = {k: v for el in root.findall("compiler") for k, v in el.attrib.items()}
    degrees = compiler.get("angle", "degree") == "degree"
    autolimits = compiler.get("autolimits", "true") == "true"
    classes = _defaults(root)
    tops = [b for w in root.findall("worldbody") for b in w.findall("body")]
    if len(tops) != 1:
        raise ModelError(
            f"<worldbody> has {len(tops)} top-level bodies; Pinocchio's MJCF parser reads only the first one. "
            "Put the whole mechanism in one top-level body (the base, without joints) and hang the platform on "
            "one limb, joining the others to it with <connect> or <weld>",
            source,
        )
    bodies: list[_Body] = []
    for el in tops[0].iter("body"):
        body = _Body(str(el.get("name")), el)  # (every body is named: _parse)
        for n, jel in enumerate(j for j in el if j.tag in ("joint", "freejoint")):
            cls = _joint_class(jel)
            if cls not in classes:
                raise ModelError(f"no <default class='{cls}'> for this joint", source, describe(jel))
            attrs = {**classes[cls], **jel.attrib}
            kind = "free" if jel.tag == "freejoint" else attrs.get("type", "hinge")
            name = str(jel.get("name") or f"{body.name}_joint{n + 1}")
            if kind == "free":
                raise ModelError(
                    f"joint '{name}' of body '{body.name}' is a free joint: MuJoCo allows free joints only on "
                    "top-level bodies and Pinocchio reads one top-level body, so the whole model would float. "
                    "Hang the platform on one limb instead (see models/3rps_mjcf.xml)",
                    source,
                    describe(jel),
                )
            if kind not in ONE_DOF + ("ball",):
                raise ModelError(f"joint '{name}' has the unknown type '{kind}'", source, describe(jel))
            try:
                ref = float(attrs.get("ref", "0"))
            except ValueError:
                ref = math.nan
            if ref != 0.0:
                raise ModelError(
                    f"joint '{name}' has ref='{attrs.get('ref')}': only ref = 0 is supported (the joint "
                    "values would be offset)",
                    source,
                    describe(jel),
                )
            limits = _limits(attrs, kind, degrees, autolimits, source, jel) if kind in ONE_DOF else None
            body.joints.append(_Joint(name, kind, jel, limits))
        bodies.append(body)
    return bodies


def _actuated(root, joints: dict[str, _Joint], source: str) -> list[str]:
    """The joints the ``<actuator>`` elements drive, in file order."""
    out = []
    for group in root.findall("actuator"):
        for el in group:
            if not isinstance(el.tag, str):
                continue
            name = el.get("joint") or el.get("jointinparent")
            if name is None:
                raise ModelError(
                    "this actuator drives no joint (a tendon, site or body actuator); only joint actuators "
                    "are read: give the actuated joints with the actuated option instead",
                    source,
                    describe(el),
                )
            if name not in joints:
                raise NameNotFound("joint", name, joints, source, describe(el))
            if joints[name].kind not in ONE_DOF:
                raise ModelError(
                    f"the actuator drives the {joints[name].kind} joint '{name}'; actuate a hinge or slide joint",
                    source,
                    describe(el),
                )
            out.append(name)
    return out


@dataclass
class _Equality:
    name: str
    kind: str  # "connect" or "weld"
    element: Any
    ends: tuple[tuple[str, str], tuple[str, str]]  # ("body" | "site", name) of each side


def _equalities(root, bodies: set[str], sites: set[str], source: str) -> list[_Equality]:
    """The ``<connect>`` and ``<weld>`` constraints (others refused), with their names."""
    out: list[_Equality] = []
    counts = {"connect": 0, "weld": 0}
    for group in root.findall("equality"):
        for el in group:
            if not isinstance(el.tag, str):
                continue
            if el.tag not in EQUALITIES:
                raise ModelError(
                    f"<{el.tag}> equality constraints are not supported; loops are read from <connect> "
                    "(a spherical joint) and <weld> (a rigid joint)",
                    source,
                    describe(el),
                )
            counts[el.tag] += 1
            if el.get("active", "true") != "true":
                raise ModelError("an inactive constraint (active='false') is not supported", source, describe(el))
            if el.get("site1") or el.get("site2"):
                ends = (("site", str(el.get("site1"))), ("site", str(el.get("site2"))))
            else:
                if el.get("body1") is None:
                    raise ModelError("attribute 'body1' (or site1, site2) is required", source, describe(el))
                ends = (("body", str(el.get("body1"))), ("body", str(el.get("body2", "world"))))
            for kind, name in ends:
                known = sites if kind == "site" else bodies | {"world"}
                if name not in known:
                    raise NameNotFound(kind, name, known, source, describe(el))
            out.append(_Equality(str(el.get("name") or f"{el.tag}{counts[el.tag]}"), el.tag, el, ends))
    names = [e.name for e in out]
    if len(set(names)) != len(names):
        raise ModelError(f"equality constraint names must be unique; got {names}", source)
    return out


# ---------------------------------------------------------------------------
# Pinocchio's model -> URDF
# ---------------------------------------------------------------------------


def _pinocchio(path: Path):
    """Pinocchio's model of the file and its connect (3-D) and weld (6-D) constraint models."""
    failure: Exception | None = None
    with _captured_stderr() as said:
        try:
            model, points, frames = pin.buildModelAndConstraintsFromMJCF(str(path))
        except Exception as exc:  # Pinocchio raises ValueError/RuntimeError with its own text
            failure = exc
    if failure is not None:
        said_text = " ".join(said.text.split())[:500]
        extra = f" ({said_text})" if said_text else ""
        raise ModelError(f"Pinocchio's MJCF parser could not read the model: {failure}{extra}", str(path)) from None
    return model, list(points), list(frames)


def _origin(M: pin.SE3) -> str:
    xyz = " ".join(repr(float(v)) for v in M.translation)
    rpy = " ".join(repr(float(v)) for v in pin.rpy.matrixToRpy(M.rotation))
    return f'<origin xyz="{xyz}" rpy="{rpy}"/>'


class _Writer:
    """Collects URDF links and joints with unique names."""

    def __init__(self, root_link: str, model: pin.Model):
        self.model = model
        self.lines: list[str] = [f"  <link name={quoteattr(root_link)}/>"]
        self.links = {root_link}
        self.joints: set[str] = set()

    def unique(self, name: str, taken: set[str]) -> str:
        out, k = name, 1
        while out in taken:
            k += 1
            out = f"{name}_{k}"
        taken.add(out)
        return out

    def joint(self, name, kind, parent, child, M, axis=None, limits=None, exact_name=False) -> str:
        name = name if exact_name else self.unique(name, self.joints)
        self.joints.add(name)
        self.links.add(child)
        body = [f"<parent link={quoteattr(parent)}/>", f"<child link={quoteattr(child)}/>", _origin(M)]
        if axis is not None:
            body.append(f'<axis xyz="{" ".join(repr(float(v)) for v in axis)}"/>')
        if kind == "revolute" or kind == "prismatic":
            lo, hi = limits if limits is not None else (0.0, 0.0)  # 0 0: no limit
            body.append(f'<limit lower="{lo!r}" upper="{hi!r}" effort="0" velocity="0"/>')
        self.lines.append(f"  <joint name={quoteattr(name)} type={quoteattr(kind)}>" + "".join(body) + "</joint>")
        self.lines.append(f"  <link name={quoteattr(child)}/>")
        return name


def _axis(jm, name: str, source: str) -> tuple[str, np.ndarray]:
    """(``"revolute"`` | ``"prismatic"``, unit axis) of a one-DOF Pinocchio joint model."""
    short = jm.shortname()
    for prefix, kind in (("JointModelR", "revolute"), ("JointModelP", "prismatic")):
        if short in (prefix + "X", prefix + "Y", prefix + "Z"):
            return kind, np.array(UNIT_AXES[short[-1]])
    if short in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned"):
        axis = np.asarray(jm.extract().axis, float)
        return ("revolute" if "Revolute" in short else "prismatic"), axis / np.linalg.norm(axis)
    raise ModelError(f"joint '{name}' became a Pinocchio {short}, which cannot be written as URDF", source)


@dataclass
class _Dof:
    """How one MJCF joint maps onto the URDF: its Pinocchio q index and its URDF joint names."""

    kind: str  # hinge, slide, ball
    idx_q: int
    urdf: list[str]


def _components(model: pin.Model, j: int) -> list[tuple[Any, pin.SE3]]:
    jm = model.joints[j]
    if jm.shortname() == "JointModelComposite":
        comp = jm.extract()
        return list(zip(comp.joints, comp.jointPlacements))
    return [(jm, pin.SE3.Identity())]


def _write(
    path: Path, root, model: pin.Model, points, frames
) -> tuple[str, list[_Dof], list[tuple[str, int, pin.SE3]]]:
    """The URDF text, the joint map, and the frames to check: [(URDF link, Pinocchio joint, placement in it)]."""
    source = str(path)
    bodies = _bodies(root, source)
    jointed = [b for b in bodies if b.joints]
    if len(jointed) != model.njoints - 1:
        raise ModelError(
            f"Pinocchio read {model.njoints - 1} jointed bodies, the file has {len(jointed)}; cannot match them",
            source,
        )
    body_frames = {f.name: f for f in model.frames if f.type == pin.FrameType.BODY}
    site_frames = {f.name: f for f in model.frames if f.type == pin.FrameType.OP_FRAME}
    root_link = "world"
    while root_link in body_frames or root_link in site_frames:
        root_link = "mjcf_" + root_link
    w = _Writer(root_link, model)
    w.links |= set(body_frames) | set(site_frames)
    link_of: list[str] = [root_link]  # the URDF link of every Pinocchio joint's frame
    dofs: list[_Dof] = []
    for j, body in enumerate(jointed, start=1):
        comps = _components(model, j)
        if len(comps) != len(body.joints):
            raise ModelError(
                f"body '{body.name}': Pinocchio read {len(comps)} joints, the file has {len(body.joints)}", source
            )
        frame = body_frames.get(body.name)
        at_joint = frame is not None and int(frame.parentJoint) == j and frame.placement.isIdentity(1e-14)
        parent = link_of[int(model.parents[j])]
        idx_q = int(model.joints[j].idx_q)
        for k, ((jm, placement), joint) in enumerate(zip(comps, body.joints)):
            M = model.jointPlacements[j] * placement if k == 0 else placement
            last = k == len(comps) - 1
            end = body.name if last and at_joint else w.unique(f"{joint.name}_link", w.links)
            if joint.kind == "ball":
                expanded = []
                for n, letter in enumerate("xyz"):
                    child = end if n == 2 else w.unique(f"{joint.name}_{letter}_link", w.links)
                    step = M if n == 0 else pin.SE3.Identity()
                    expanded.append(
                        w.joint(f"{joint.name}_{letter}", "continuous", parent, child, step, UNIT_AXES[letter.upper()])
                    )
                    parent = child
                dofs.append(_Dof("ball", idx_q, expanded))
                idx_q += 4
                continue
            kind, axis = _axis(jm, joint.name, source)
            if (kind == "revolute") != (joint.kind == "hinge"):
                raise ModelError(f"joint '{joint.name}' ({joint.kind}) became a Pinocchio {jm.shortname()}", source)
            if joint.name in w.joints:
                raise ModelError(f"joint name '{joint.name}' is used twice", source, describe(joint.element))
            urdf_kind = "continuous" if kind == "revolute" and joint.limits is None else kind
            w.joint(joint.name, urdf_kind, parent, end, M, axis, joint.limits, exact_name=True)
            dofs.append(_Dof(joint.kind, idx_q, [joint.name]))
            idx_q += 1
            parent = end
        link_of.append(parent)
    checks: list[tuple[str, int, pin.SE3]] = []
    for f in model.frames:
        if f.type not in (pin.FrameType.BODY, pin.FrameType.OP_FRAME):
            continue
        j = int(f.parentJoint)
        if link_of[j] != f.name:  # not already the link of its joint frame
            w.joint(f"{f.name}_fixed", "fixed", link_of[j], f.name, f.placement)
        checks.append((f.name, j, f.placement))
    checks += _closures(source, root, bodies, site_frames, body_frames, points, frames, link_of, w)
    actuated = _actuated(root, {jt.name: jt for b in bodies for jt in b.joints}, source)
    name = root.get("model") or path.stem
    lines = [
        '<?xml version="1.0"?>',
        f"<!-- made from the MJCF model {path.name} by pkm_dhj.mjcf -->",
        f'<robot name={quoteattr(name)} xmlns:pkm="{NAMESPACE}">',
        *w.lines,
        *[f"  <pkm:actuated joint={quoteattr(a)}/>" for a in actuated],
        "</robot>",
        "",
    ]
    return "\n".join(lines), dofs, checks


def _constraint_frames(eq: _Equality, model: pin.Model, frames: dict, source: str):
    """``((joint1, M1), (joint2, M2))``: the two frames a constraint makes coincide, placed by MuJoCo's rules.

    A body connect's anchor is in body1's frame; the second frame is the same
    point (and orientation) on body2 at the reference configuration.  A weld
    holds body2's frame (moved by ``anchor``) at ``relpose`` in body1's frame,
    or where it is at the reference configuration when ``relpose``'s
    quaternion is zero (MuJoCo's default).  Site constraints join the sites.
    """
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))

    def end(side: int) -> tuple[int, pin.SE3]:
        kind, name = eq.ends[side]
        if kind == "body" and name == "world":
            return 0, pin.SE3.Identity()
        f = frames[kind][name]
        return int(f.parentJoint), pin.SE3(f.placement)

    (j1, B1), (j2, B2) = end(0), end(1)
    if eq.ends[0][0] == "site":
        return (j1, B1), (j2, B2)

    def vector(attr: str, default: str, size: int) -> np.ndarray:
        values = _numbers(eq.element.get(attr, default))
        if values is None or len(values) != size or not np.all(np.isfinite(values)):
            raise ModelError(f"{attr}='{eq.element.get(attr)}' must be {size} numbers", source, describe(eq.element))
        return np.array(values)

    if eq.kind == "connect":
        M1 = B1 * pin.SE3(np.eye(3), vector("anchor", "0 0 0", 3))
        return (j1, M1), (j2, data.oMi[j2].inverse() * data.oMi[j1] * M1)
    M2 = B2 * pin.SE3(np.eye(3), vector("anchor", "0 0 0", 3))
    relpose = vector("relpose", "0 1 0 0 0 0 0", 7)
    if not np.any(relpose[3:]):
        return (j1, data.oMi[j1].inverse() * data.oMi[j2] * M2), (j2, M2)
    w, x, y, z = relpose[3:] / np.linalg.norm(relpose[3:])
    rel = pin.SE3(pin.Quaternion(w, x, y, z).toRotationMatrix(), relpose[:3])
    return (j1, B1 * rel * pin.SE3(np.eye(3), M2.translation - B2.translation)), (j2, M2)


def _closures(source, root, bodies, site_frames, body_frames, points, frames, link_of, w: _Writer):
    """Write the constraint frames and the ``pkm:closure`` elements; returns the frames to check."""
    equalities = _equalities(root, {b.name for b in bodies}, set(site_frames), source)
    pools = {"connect": list(points), "weld": list(frames)}
    model_frames = {"body": body_frames, "site": site_frames}
    checks: list[tuple[str, int, pin.SE3]] = []
    for eq in equalities:
        ends = _constraint_frames(eq, w.model, model_frames, source)
        pair = {ends[0][0], ends[1][0]}
        pool = [c for c in pools[eq.kind] if {int(c.joint1_id), int(c.joint2_id)} == pair]
        if not pool:
            raise ModelError("Pinocchio did not read this constraint", source, describe(eq.element))
        pools[eq.kind].remove(pool[0])
        links = []
        for side, (j, M) in enumerate(ends, start=1):
            link = w.unique(f"{eq.name}_frame{side}", w.links)
            w.joint(f"{eq.name}_frame{side}", "fixed", link_of[j], link, M)
            links.append(link)
            checks.append((link, j, M))
        extra = ' placement="coincident"' if eq.kind == "weld" else ""
        w.lines.append(
            f"  <pkm:closure name={quoteattr(eq.name)} type={quoteattr(EQUALITIES[eq.kind])} "
            f"frame1={quoteattr(links[0])} frame2={quoteattr(links[1])}{extra}/>"
        )
    left = sum(len(pool) for pool in pools.values())
    if left:
        raise ModelError(f"Pinocchio read {left} constraints that match no <connect> or <weld> element", source)
    return checks


def _numbers(text: str) -> list[float] | None:
    try:
        return [float(t) for t in text.split()]
    except ValueError:
        return None


def _self_check(source: str, text: str, model: pin.Model, dofs: list[_Dof], checks) -> None:
    """The URDF must place every body, site and constraint frame where Pinocchio's MJCF model does."""
    with _captured_stderr():
        try:
            urdf = pin.buildModelFromXML(text)
        except Exception as exc:  # pragma: no cover - a writer bug
            raise ModelError(f"the URDF made from the MJCF model does not load: {exc}", source) from None
    data, udata = model.createData(), urdf.createData()
    rng = np.random.default_rng(0)
    scale = max([1.0] + [float(np.linalg.norm(M.translation)) for M in model.jointPlacements])
    for _ in range(SELF_CHECK_POSES):
        q, qu = pin.neutral(model), pin.neutral(urdf)
        for dof in dofs:
            values = rng.uniform(-1.0, 1.0, len(dof.urdf))
            for name, value in zip(dof.urdf, values):
                jm = urdf.joints[urdf.getJointId(name)]
                if jm.nq == 1:
                    qu[jm.idx_q] = value
                else:
                    qu[jm.idx_q : jm.idx_q + 2] = (math.cos(value), math.sin(value))
            if dof.kind == "ball":
                a, b, c = values
                R = pin.utils.rotate("x", a) @ pin.utils.rotate("y", b) @ pin.utils.rotate("z", c)
                q[dof.idx_q : dof.idx_q + 4] = pin.Quaternion(R).coeffs()
            else:
                q[dof.idx_q] = values[0]
        pin.forwardKinematics(model, data, q)
        pin.framesForwardKinematics(urdf, udata, qu)
        for link, j, M in checks:
            want = data.oMi[j] * M
            got = udata.oMf[urdf.getFrameId(link, pin.FrameType.BODY)]
            gap = max(
                float(np.abs(want.rotation - got.rotation).max()),
                float(np.abs(want.translation - got.translation).max()) / scale,
            )
            if gap > SELF_CHECK_TOLERANCE:
                raise ModelError(
                    f"the URDF made from the MJCF model places '{link}' {gap:.3g} away from Pinocchio's MJCF "
                    "model (a joint this reader does not translate faithfully)",
                    source,
                )


def to_urdf(path: str | Path) -> str:
    """The URDF text, with ``pkm:closure`` and ``pkm:actuated`` elements, of an MJCF model file.

    Raises:
        ModelError: one line naming the file (and the element): not MuJoCo XML,
            unsafe XML, an unsupported joint or constraint, an actuator on an
            unknown joint, a constraint naming an unknown body, or a URDF that
            does not reproduce Pinocchio's placements.
    """
    path = Path(path)
    root = _parse(path)
    source = str(path)
    bodies = _bodies(root, source)  # the XML's own checks first, with their messages
    sites = {str(el.get("name")) for el in root.iter("site") if el.get("name")}
    _equalities(root, {b.name for b in bodies}, sites, source)
    _actuated(root, {jt.name: jt for b in bodies for jt in b.joints}, source)
    model, points, frames = _pinocchio(path)
    text, dofs, checks = _write(path, root, model, points, frames)
    _self_check(source, text, model, dofs, checks)
    return text


__all__ = ["is_mjcf", "to_urdf"]
