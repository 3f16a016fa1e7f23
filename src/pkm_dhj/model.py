"""Mechanism descriptions: a URDF tree plus loop-closure extension elements.

The URDF stays a valid URDF; the parallel structure is declared in elements of
the namespace ``urn:pkm-dhj:1`` that URDF parsers ignore::

    <robot name="3rps" xmlns:pkm="urn:pkm-dhj:1">
      ... links and joints: each limb a serial chain from the base ...
      <pkm:closure name="leg2_S" type="spherical" frame1="leg2_tip" frame2="platform_A2"/>
      <pkm:actuated joint="leg1_P"/>
      <pkm:platform link="platform" reference="O_prime"/>
      <pkm:task coordinates="z theta psi" orientation="zxz"/>
      <pkm:jacobian method="eq12" motion="1T2R"/>
    </robot>

Loading validates the description (names, a single parent per link, serial
limbs, coincident closure frames at q = 0, mobility against actuators) and
returns a :class:`Mechanism`.  Closures declared the onshape-to-robot or the
Gepetto way are read too (:mod:`pkm_dhj.conventions`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import cast

import numpy as np
import pinocchio as pin
from lxml import etree

from .closure import CLOSURE_TYPES, Closure, FrameRef, perpendiculars
from .conventions import adopt as adopt_conventions
from .errors import ClosureError, MobilityError, ModelError, NameNotFound, TopologyError
from .graph import WELL_CONDITIONED, LoopStructure, analyse_structure, null_of_platform_map
from .kinematics import FREEFLYER, PRISMATIC, REVOLUTE, TreeKinematics
from .options import Independent, Method, Mode, Orientation, Topology
from .rotations import ORIENTATIONS
from .solve import PoseSystem, SolveResult
from .units import parse_quantity

NAMESPACE = "urn:pkm-dhj:1"
POSITION_NAMES = ("x", "y", "z")


def _tag(name: str) -> str:
    return f"{{{NAMESPACE}}}{name}"


def describe(element) -> str:
    """``<pkm:closure name='leg1_S'> (line 12)`` for messages."""
    tag = etree.QName(element).localname
    prefix = "pkm:" if etree.QName(element).namespace == NAMESPACE else ""
    attrs = " ".join(f"{k}='{v}'" for k, v in element.attrib.items() if k in ("name", "joint", "link"))
    text = f"<{prefix}{tag}{' ' + attrs if attrs else ''}>"
    if element.get("from"):
        return f"{text} (from {element.get('from')})"
    return f"{text} (line {element.sourceline})" if element.sourceline else text


@dataclass(frozen=True)
class Limb:
    """A serial chain from the base to the platform.

    Attributes:
        name: the closure's name, or the platform link's parent chain name.
        dofs: indices of the limb's one-DOF tree joints (base to platform order).
        signs: +1 where a joint is traversed from its parent to its child on the
            way to the platform, -1 where it is traversed backwards.
        closure: the implicit joint at the end of the limb (None for the limb
            that carries the platform in the tree layout).
        actuated: position of the actuated joint in ``dofs`` or None (passive).
        attachment: frame whose origin is the limb's joint centre on the platform.
    """

    name: str
    dofs: tuple[int, ...]
    signs: tuple[int, ...]
    closure: Closure | None
    actuated: int | None
    attachment: FrameRef | None

    @property
    def connectivity(self) -> int:
        """Number of one-DOF joints n_i, implicit closure joints included."""
        return len(self.dofs) + (self.closure.n_permissions if self.closure else 0)


@dataclass(frozen=True)
class JacobianSettings:
    """How J_pa is formed for this mechanism (``<pkm:jacobian>``)."""

    method: Method = "eq12"
    motion: str | None = None
    rows: tuple[str, ...] | None = None
    radius: float | None = None
    angles: tuple[float, ...] | None = None
    independent: Independent = "translation"


@dataclass(frozen=True)
class Mechanism:
    """A loaded, validated parallel mechanism (immutable).

    Besides the description read from the file (model, closures, limbs,
    actuators, task), the loader stores what follows from it: ``structure``,
    the generic dimensions of the loop velocity equations (mobility, idle
    mobilities, METHOD.md sec. 7), and ``reference``, the solved reference
    configuration q = 0 (joint placements included).  Pose solvers are built
    on first use by :meth:`system`.
    """

    name: str
    source: str
    xml: str
    model: pin.Model
    kinematics: TreeKinematics
    platform: FrameRef
    floating: bool
    closures: list[Closure]
    limbs: list[Limb]
    actuators: tuple[int, ...]
    task: tuple[str, ...]
    orientation: Orientation
    jacobian: JacobianSettings
    length_scale: float
    platform_link: str = ""
    mobility: int = 0
    topology: Topology = "limbs"
    topology_note: str = ""
    overrides: Overrides = field(default_factory=lambda: Overrides())
    _structure: LoopStructure | None = field(default=None, repr=False)
    _reference: SolveResult | None = field(default=None, repr=False)
    _systems: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def structure(self) -> LoopStructure:
        """Generic dimensions of the loop velocity equations (mobility, idle mobilities), found by the loader."""
        if self._structure is None:
            raise RuntimeError(f"{self.name}: the loop structure is computed by the loader; use pkm_dhj.load")
        return self._structure

    @property
    def reference(self) -> SolveResult:
        """The solved reference configuration q = 0 (one pose), found by the loader."""
        if self._reference is None:
            raise RuntimeError(f"{self.name}: the reference configuration is solved by the loader; use pkm_dhj.load")
        return self._reference

    @property
    def loaded(self) -> bool:
        """Whether the loader has completed this mechanism (structure and reference known)."""
        return self._structure is not None and self._reference is not None

    def system(self, mode: Mode) -> PoseSystem:
        """The pose solver of this mechanism for ``mode`` (``"inverse"``, ``"forward"`` or ``"velocity"``)."""
        if mode not in self._systems:
            if mode not in ("inverse", "forward", "velocity"):
                raise ValueError(f"mode must be 'inverse', 'forward' or 'velocity', not '{mode}'")
            self._systems[mode] = PoseSystem(self, mode)
        return self._systems[mode]

    @property
    def digest(self) -> str:
        """SHA-256 of the model text: sweeps record it, so a sweep is never shown with another model."""
        import hashlib

        given = self.overrides.as_kwargs()
        text = self.xml if not given else self.xml + "\n<!-- load options: " + repr(sorted(given.items())) + " -->"
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    # ----- names -----------------------------------------------------------
    @property
    def pose_coordinates(self) -> tuple[str, ...]:
        """The six pose coordinates: x, y, z of O' [m] and three angles [rad]."""
        return POSITION_NAMES + ORIENTATIONS[self.orientation]

    @property
    def parasitic(self) -> tuple[str, ...]:
        """Pose coordinates that are not task coordinates."""
        return tuple(c for c in self.pose_coordinates if c not in self.task)

    @property
    def dof_names(self) -> list[str]:
        return self.kinematics.dof_names

    @property
    def actuator_names(self) -> list[str]:
        return [self.kinematics.dof_names[d] for d in self.actuators]

    @property
    def actuator_kinds(self) -> list[str]:
        return [self.kinematics.dof_kind[d] for d in self.actuators]

    @property
    def f(self) -> int:
        """Degrees of freedom of the mechanism (number of actuators)."""
        return len(self.actuators)

    @property
    def idle(self) -> int:
        """Number of internal (idle) mobilities: joint motions that move neither the platform nor an actuator."""
        return self.structure.idle

    def __repr__(self) -> str:
        parts = f"limbs={len(self.limbs)}" if self.topology == "limbs" else "graph"
        idle = f", idle={self.idle}" if self.idle else ""
        return (
            f"Mechanism('{self.name}', f={self.f}, {parts}{idle}, "
            f"task={' '.join(self.task)}, layout={'floating' if self.floating else 'tree'})"
        )


# ---------------------------------------------------------------------------
# loading
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Overrides:
    """What the caller says of a model instead of (or over) its ``pkm:`` elements.

    Attributes:
        platform: the platform link (``<pkm:platform link=...>``).
        reference: the frame O' on it (``reference=...``).
        task: the task coordinate names (``<pkm:task coordinates=...>``).
        orientation: ``"zxz"`` or ``"rpy"``.
        actuated: the actuated joints, in actuator order (``<pkm:actuated>``).
    """

    platform: str | None = None
    reference: str | None = None
    task: tuple[str, ...] | None = None
    orientation: str | None = None
    actuated: tuple[str, ...] | None = None

    def as_kwargs(self) -> dict:
        """The options given, as keyword arguments of :func:`load`."""
        return {k: v for k, v in self.__dict__.items() if v is not None}

    def apply(self, root) -> None:
        """Write the overrides into the parsed model as ``pkm:`` elements (replacing the file's)."""
        if self.platform is not None or self.reference is not None:
            old = root.findall(_tag("platform"))
            link = self.platform or (old[0].get("link") if old else None)
            reference = self.reference or (old[0].get("reference") if old and self.platform is None else None)
            for el in old:
                root.remove(el)
            el = etree.SubElement(root, _tag("platform"), link=link or "")
            if reference:
                el.set("reference", reference)
            el.set("from", "the platform options")
        if self.task is not None or self.orientation is not None:
            old = root.findall(_tag("task"))
            coords = " ".join(self.task) if self.task is not None else (old[0].get("coordinates", "") if old else "")
            orientation = self.orientation or (old[0].get("orientation", "zxz") if old else "zxz")
            for el in old:
                root.remove(el)
            etree.SubElement(root, _tag("task"), coordinates=coords, orientation=orientation).set(
                "from", "the task options"
            )
        if self.actuated is not None:
            for el in root.findall(_tag("actuated")):
                root.remove(el)
            for name in self.actuated:
                etree.SubElement(root, _tag("actuated"), joint=name).set("from", "the actuated option")


def load(
    path: str | Path,
    *,
    platform: str | None = None,
    reference: str | None = None,
    task=None,
    orientation: str | None = None,
    actuated=None,
) -> Mechanism:
    """Load and validate a mechanism from a URDF file with ``pkm:`` elements.

    The keyword arguments stand in for (or override) the file's elements, so a
    URDF written by someone else loads unedited: ``platform`` (link) and
    ``reference`` (frame O'), ``task`` (coordinate names, e.g. ``"x y z"`` or a
    sequence), ``orientation`` (``"zxz"`` or ``"rpy"``) and ``actuated`` (joint
    names in actuator order).
    """
    path = resolve_package_uri(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ModelError(f"cannot read the file ({exc.strerror})", str(path)) from exc
    return loads(
        text,
        source=str(path),
        platform=platform,
        reference=reference,
        task=task,
        orientation=orientation,
        actuated=actuated,
    )


def resolve_package_uri(path: str | Path) -> Path:
    """A file path, or a ROS-style ``package://NAME/relative/path`` resolved to an installed package's file.

    Packages are looked for in the ``share/NAME`` folders of this Python
    environment (where ``example-robot-data`` installs its robots) and in the
    folders of ``ROS_PACKAGE_PATH``.
    """
    text = str(path)
    if not text.startswith("package://"):
        return Path(path)
    import os
    import site
    import sys

    name, _, relative = text[len("package://") :].partition("/")
    roots = [Path(sys.prefix) / "share"]
    for folder in site.getsitepackages() + [site.getusersitepackages()]:
        roots += [Path(folder) / "cmeel.prefix" / "share"]
    roots += [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
    for root in roots:
        candidate = root / name / relative
        if candidate.is_file():
            return candidate
    raise ModelError(f"package '{name}' has no file '{relative}' in {', '.join(str(r) for r in roots)}", text)


def _names(value) -> tuple[str, ...] | None:
    if value is None:
        return None
    if isinstance(value, str):
        value = value.replace(",", " ").split()
    return tuple(str(v) for v in value)


def loads(
    xml: str,
    source: str = "<string>",
    *,
    platform: str | None = None,
    reference: str | None = None,
    task=None,
    orientation: str | None = None,
    actuated=None,
) -> Mechanism:
    """Load and validate a mechanism from URDF text (keyword arguments as for :func:`load`)."""
    root = _parse_xml(xml, source)
    _check_tree(root, source)
    adopt_conventions(root, source)
    overrides = Overrides(platform, reference, _names(task), orientation, _names(actuated))
    overrides.apply(root)
    try:
        model = pin.buildModelFromXML(xml)
    except Exception as exc:  # pinocchio raises RuntimeError/ValueError with its own text
        raise ModelError(f"Pinocchio could not build the model: {exc}", source) from exc
    return _Builder(root, xml, source, model, overrides).build()


def _parse_xml(xml: str, source: str):
    parser = etree.XMLParser(resolve_entities=False, no_network=True, remove_comments=True)
    try:
        root = etree.fromstring(xml.encode() if isinstance(xml, str) else xml, parser)
    except etree.XMLSyntaxError as exc:
        raise ModelError(f"not well-formed XML: {exc}", source) from exc
    if etree.QName(root).localname != "robot":
        raise ModelError("the root element must be <robot>", source, describe(root))
    return root


def _check_tree(root, source: str) -> None:
    """Names exist and every link has at most one parent (Pinocchio does not check)."""
    links = [el.get("name") for el in root.findall("link")]
    link_set = set(links)
    seen = set()
    for name, el in zip(links, root.findall("link")):
        if name in seen:
            raise TopologyError(f"link '{name}' is defined twice", source, describe(el))
        seen.add(name)
    parent_of: dict[str, str] = {}
    for joint in root.findall("joint"):
        jname = joint.get("name")
        for role in ("parent", "child"):
            el = joint.find(role)
            if el is None or el.get("link") is None:
                raise ModelError(f"joint '{jname}' has no <{role} link=...>", source, describe(joint))
            if el.get("link") not in link_set:
                raise NameNotFound("link", el.get("link"), link_set, source, describe(joint))
        child = joint.find("child").get("link")
        if child in parent_of:
            raise TopologyError(
                f"link '{child}' has two parent joints, '{parent_of[child]}' and '{jname}'. A URDF must be a "
                "tree: describe the second connection as a <pkm:closure> between two frames instead",
                source,
                describe(joint),
            )
        parent_of[child] = jname
    roots = [name for name in links if name not in parent_of]
    if len(roots) != 1:
        raise TopologyError(f"the URDF must have exactly one root link; it has {roots}", source)
    children: dict[str, list[str]] = {}
    for joint in root.findall("joint"):
        children.setdefault(joint.find("parent").get("link"), []).append(joint.find("child").get("link"))
    reached, todo = {roots[0]}, [roots[0]]
    while todo:
        for child in children.get(todo.pop(), []):
            if child not in reached:
                reached.add(child)
                todo.append(child)
    detached = [name for name in links if name not in reached]
    if detached:
        raise TopologyError(
            f"links {detached} are not connected to the base link '{roots[0]}' (their joints form a cycle "
            "of their own); a URDF must be one tree",
            source,
        )


class _Builder:
    """Reads the ``pkm:`` elements and assembles a Mechanism."""

    def __init__(self, root, xml: str, source: str, model: pin.Model, overrides: Overrides | None = None):
        self.root, self.xml, self.source, self.model = root, xml, source, model
        self.overrides = overrides or Overrides()
        self.data = model.createData()
        self.q0 = pin.neutral(model)
        pin.framesForwardKinematics(model, self.data, self.q0)
        try:
            self.kin = TreeKinematics(model)
        except ValueError as exc:
            raise ModelError(
                f"unsupported joint ({exc}); limbs may use revolute, continuous and prismatic joints, "
                "and the platform one floating joint",
                source,
            ) from exc

    def check_kinematics(self) -> None:
        """The batched forward kinematics must reproduce Pinocchio's (a self-check of the joint models)."""
        kin, model = self.kin, self.model
        rng = np.random.default_rng(0)
        theta = rng.uniform(-0.5, 0.5, (1, kin.ndof))
        ff_q, R_ff, p_ff = None, None, None
        if kin.freeflyer is not None:
            M = pin.SE3(pin.exp3(np.array([0.1, -0.2, 0.3])), np.array([0.01, 0.02, 0.03]))
            placed = pin.SE3(kin.R_place[kin.freeflyer], kin.p_place[kin.freeflyer]) * M
            ff_q, R_ff, p_ff = pin.SE3ToXYZQUAT(M), placed.rotation[None], placed.translation[None]
        fk = kin.forward(theta, R_ff, p_ff)
        data = model.createData()
        pin.forwardKinematics(model, data, kin.pin_configuration(theta[0], ff_q))
        for j in range(1, model.njoints):
            gap = max(
                float(np.abs(fk.R[0, j] - data.oMi[j].rotation).max()),
                float(np.abs(fk.p[0, j] - data.oMi[j].translation).max()),
            )
            if gap > 1e-9 * max(1.0, float(np.linalg.norm(data.oMi[j].translation))):
                raise ModelError(
                    f"joint '{model.names[j]}' ({model.joints[j].shortname()}) is not modelled as Pinocchio "
                    f"models it (placement differs by {gap:.3g}); use revolute, continuous or prismatic joints",
                    self.source,
                )

    def error(self, cls, message, element=None):
        return cls(message, self.source, describe(element) if element is not None else None)

    def one(self, name: str, required: bool = True):
        found = self.root.findall(_tag(name))
        if len(found) > 1:
            raise self.error(ModelError, f"only one <pkm:{name}> element is allowed", found[1])
        if not found and required:
            raise ModelError(f"missing <pkm:{name}> element (namespace {NAMESPACE})", self.source)
        return found[0] if found else None

    def attr(self, element, name: str, default=None):
        value = element.get(name, default)
        if value is None:
            raise self.error(ModelError, f"attribute '{name}' is required", element)
        return value

    # ----- frames ----------------------------------------------------------
    def frame(self, name: str, element) -> FrameRef:
        model = self.model
        ids = [i for i, f in enumerate(model.frames) if f.name == name]
        if not ids:
            raise NameNotFound("frame", name, [f.name for f in model.frames], self.source, describe(element))
        bodies = [i for i in ids if model.frames[i].type == pin.FrameType.BODY]
        fid = (bodies or ids)[0]
        frame = model.frames[fid]
        return FrameRef(
            name,
            int(frame.parentJoint),
            np.asarray(frame.placement.rotation).copy(),
            np.asarray(frame.placement.translation).copy(),
        )

    def world(self, frame: FrameRef) -> pin.SE3:
        return self.data.oMi[frame.joint] * pin.SE3(frame.R, frame.p)

    # ----- elements --------------------------------------------------------
    def build(self) -> Mechanism:
        self.check_kinematics()
        platform_el = self.one("platform")
        link = self.attr(platform_el, "link")
        if link not in [el.get("name") for el in self.root.findall("link")]:
            raise NameNotFound(
                "link", link, [el.get("name") for el in self.root.findall("link")], self.source, describe(platform_el)
            )
        platform = self.frame(platform_el.get("reference", link), platform_el)
        floating = self.kin.freeflyer is not None
        self.check_platform_joint(platform, platform_el)
        closures = [self.closure(el) for el in self.root.findall(_tag("closure"))]
        names = [c.name for c in closures]
        if len(set(names)) != len(names):
            raise ModelError(f"closure names must be unique; got {names}", self.source)
        actuated = self.actuated()
        try:
            topology: Topology = "limbs"
            limbs, note = self.limbs(platform, closures, actuated), ""
        except _NotSerial as exc:
            limbs, topology, note = [], "graph", str(exc)
        task, orientation = self.task()
        jac = self.jacobian_settings()
        positions = [np.asarray(self.data.oMi[j].translation) for j in range(1, self.model.njoints)]
        scale = max([1e-3] + [float(np.linalg.norm(p)) for p in positions])
        mech = Mechanism(
            name=self.root.get("name", Path(self.source).stem),
            source=self.source,
            xml=self.xml,
            model=self.model,
            kinematics=self.kin,
            platform=platform,
            floating=floating,
            closures=closures,
            limbs=limbs,
            actuators=tuple(actuated[k] for k in sorted(actuated)),
            task=task,
            orientation=orientation,
            jacobian=jac,
            length_scale=scale,
            platform_link=link,
            topology=topology,
            topology_note=note,
            overrides=self.overrides,
        )
        velocity = mech.system("velocity")
        reference = velocity.solve(velocity.reference_state(1))
        structure = analyse_structure(mech, reference)
        mech = replace(mech, _structure=structure, _reference=reference, mobility=structure.mobility)
        self.check_structure(mech)
        return mech

    def check_platform_joint(self, platform: FrameRef, element) -> None:
        kin = self.kin
        if platform.joint == 0:
            raise self.error(TopologyError, "the platform is fixed to the base; it must move", element)
        if kin.freeflyer is not None:
            if kin.freeflyer != platform.joint:
                raise self.error(
                    TopologyError,
                    f"the floating joint '{self.model.names[kin.freeflyer]}' must carry the platform link",
                    element,
                )
            if kin.parent[kin.freeflyer] != 0:
                raise self.error(TopologyError, "the platform's floating joint must hang from the base link", element)

    def closure(self, el) -> Closure:
        name = self.attr(el, "name")
        kind = self.attr(el, "type")
        if kind not in CLOSURE_TYPES:
            raise self.error(
                ClosureError, f"unknown closure type '{kind}'; expected one of {sorted(CLOSURE_TYPES)}", el
            )
        f1 = self.frame(self.attr(el, "frame1"), el)
        f2 = self.frame(self.attr(el, "frame2"), el)
        if f1.joint == f2.joint:
            raise self.error(ClosureError, f"frames '{f1.name}' and '{f2.name}' are on the same body", el)
        M1, M2 = self.world(f1), self.world(f2)
        gap = float(np.linalg.norm(M1.translation - M2.translation))
        tol = 1e-9 * max(1.0, float(np.linalg.norm(M1.translation)))
        if gap > tol:
            raise self.error(
                ClosureError,
                f"frames '{f1.name}' and '{f2.name}' are {gap:.6g} m apart at the reference configuration "
                "q = 0; a closure joins two frames whose origins coincide there (assemble the model at q = 0)",
                el,
            )
        axis = self.vector(el, "axis", (0.0, 0.0, 1.0))
        axis2 = self.vector(el, "axis2", (0.0, 0.0, 1.0) if kind != "universal" else None)
        R12 = np.asarray(M1.rotation.T @ M2.rotation)
        if kind == "universal" and abs(float(axis @ (R12 @ axis2))) > 1e-6:
            raise self.error(ClosureError, "the two axes of a universal closure must be perpendicular at q = 0", el)
        return Closure(name, kind, f1, f2, axis, axis2, R12, describe(el))

    def vector(self, el, name, default):
        text = el.get(name)
        if text is None:
            if default is None:
                raise self.error(ClosureError, f"attribute '{name}' is required for this closure type", el)
            return np.array(default, float)
        try:
            v = np.array([float(t) for t in text.split()])
        except ValueError:
            v = np.zeros(0)
        if v.shape != (3,) or np.linalg.norm(v) < 1e-12:
            raise self.error(ClosureError, f"attribute {name}='{text}' must be a non-zero 3-vector", el)
        return v / np.linalg.norm(v)

    def actuated(self) -> dict[int, int]:
        """Actuated joints: {order of declaration: dof index}."""
        out: dict[int, int] = {}
        for k, el in enumerate(self.root.findall(_tag("actuated"))):
            name = self.attr(el, "joint")
            if name not in self.kin.dof_names:
                movable = self.kin.dof_names
                raise NameNotFound("one-DOF joint", name, movable, self.source, describe(el))
            d = self.kin.dof_names.index(name)
            if d in out.values():
                raise self.error(ModelError, f"joint '{name}' is declared actuated twice", el)
            out[k] = d
        if not out:
            raise ModelError("no <pkm:actuated joint=...> element: declare the actuated joints", self.source)
        return out

    def limbs(self, platform: FrameRef, closures: list[Closure], actuated: dict[int, int]) -> list[Limb]:
        model, kin = self.model, self.kin
        supports = [list(model.supports[j]) for j in range(model.njoints)]
        jP = platform.joint
        platform_chain = set(supports[jP]) - {0}

        def movable(joints):
            return [j for j in joints if j != 0 and kin.kind[j] != FREEFLYER]

        limbs: list[tuple[str, list[int], list[int], Closure | None, FrameRef | None]] = []
        tree_chain = movable(supports[jP])
        if tree_chain:
            last = tree_chain[-1]
            att = FrameRef(model.names[last], last, np.eye(3), np.zeros(3))
            limbs.append(
                (f"{model.names[tree_chain[0]]}..{model.names[last]}", tree_chain, [1] * len(tree_chain), None, att)
            )
        for c in closures:
            in1, in2 = jP in supports[c.frame1.joint], jP in supports[c.frame2.joint]
            if in1 == in2:
                where = "both on" if in1 else "both off"
                raise _NotSerial(
                    f"closure '{c.name}': frames '{c.frame1.name}' and '{c.frame2.name}' are {where} the "
                    "platform side (a loop that does not run from the base to the platform)"
                )
            ground, plat = (c.frame2, c.frame1) if in1 else (c.frame1, c.frame2)
            ground_chain = supports[ground.joint]
            shared = [j for j in ground_chain if j in platform_chain]
            if shared:
                raise _NotSerial(
                    f"closure '{c.name}': the limb through '{ground.name}' shares joint "
                    f"'{model.names[shared[-1]]}' with the limb carrying the platform"
                )
            down = [j for j in supports[plat.joint] if j not in supports[jP]]
            joints = movable(ground_chain) + movable(reversed(down))
            signs = [1] * len(movable(ground_chain)) + [-1] * len(movable(down))
            # the limb meets the platform at the closure frame, or at the first joint below the platform
            first_below = next(iter(movable(down)), None)
            att = (
                plat if first_below is None else FrameRef(model.names[first_below], first_below, np.eye(3), np.zeros(3))
            )
            limbs.append((c.name, joints, signs, c, att))
        owner: dict[int, str] = {}
        for name, joints, *_ in limbs:
            for j in joints:
                if j in owner:
                    raise _NotSerial(f"joint '{model.names[j]}' belongs to limbs '{owner[j]}' and '{name}'")
                owner[j] = name
        for j in kin.joint_of_dof:
            if j not in owner:
                raise _NotSerial(f"joint '{model.names[j]}' lies on no serial path from the base to the platform")
        out = []
        declared = set(actuated.values())
        for name, joints, signs, closure, attachment in limbs:
            dofs = [kin.dof_of_joint[j] for j in joints]
            act = [k for k, d in enumerate(dofs) if d in declared]
            if len(act) > 1:
                names = [kin.dof_names[dofs[k]] for k in act]
                raise _NotSerial(f"limb '{name}' has more than one actuated joint: {names}")
            limb = Limb(name, tuple(dofs), tuple(signs), closure, act[0] if act else None, attachment)
            if limb.connectivity > 6:
                raise _NotSerial(f"limb '{name}' has {limb.connectivity} one-DOF joints (closure included)")
            out.append(limb)
        return out

    def task(self) -> tuple[tuple[str, ...], Orientation]:
        el = self.one("task")
        orientation = el.get("orientation", "zxz")
        if orientation not in ORIENTATIONS:
            raise self.error(ModelError, f"orientation '{orientation}' is not one of {sorted(ORIENTATIONS)}", el)
        coords = tuple(self.attr(el, "coordinates").split())
        allowed = POSITION_NAMES + ORIENTATIONS[orientation]
        bad = [c for c in coords if c not in allowed]
        if bad or len(set(coords)) != len(coords) or not coords:
            raise self.error(
                ModelError,
                f"task coordinates {list(coords)} must be distinct names among {list(allowed)}",
                el,
            )
        return coords, cast(Orientation, orientation)

    def jacobian_settings(self) -> JacobianSettings:
        el = self.one("jacobian", required=False)
        if el is None:
            return JacobianSettings()
        method = el.get("method", "eq12")
        if method not in ("eq12", "eq14"):
            raise self.error(ModelError, f"method '{method}' must be 'eq12' or 'eq14'", el)
        rows = tuple(el.get("rows").split()) if el.get("rows") else None
        try:
            radius = parse_quantity(el.get("radius")) if el.get("radius") else None
            angles = tuple(parse_quantity(t) for t in el.get("angles").split()) if el.get("angles") else None
        except ValueError as exc:
            raise self.error(ModelError, str(exc), el) from exc
        independent = el.get("independent", "translation")
        if independent not in ("translation", "rotation"):
            raise self.error(ModelError, "independent must be 'translation' or 'rotation'", el)
        return JacobianSettings(method, el.get("motion"), rows, radius, angles, independent)

    def check_structure(self, mech: Mechanism) -> None:
        """Mobility, idle mobilities and actuation from the loop velocity equations (METHOD.md sec. 7).

        Refuses, naming the closure or joints: a closure that adds no
        constraint, a platform that cannot move, an actuator that cannot move
        or moves without the platform, too few or too many (redundant)
        actuators, a task of the wrong size, and a singular reference
        configuration with no well-conditioned one nearby.
        """
        st = mech.structure
        if st.reference_singular and st.conditioning < WELL_CONDITIONED:
            raise MobilityError(
                "the reference configuration q = 0 is singular and no well-conditioned configuration was found "
                f"near it (best relative singular value {st.conditioning:.2g}); assemble the model at a "
                "non-singular configuration",
                self.source,
            )
        elements = {c.name: c.element for c in mech.closures}
        for name, gain in st.closure_rank_gain.items():
            if gain == 0:
                raise ClosureError(
                    f"closure '{name}' adds no constraint: the joints and the closures declared before it already "
                    "hold its two frames as it would (remove it, or check its frames and type)",
                    self.source,
                    elements[name],
                )
        if st.mobility == 0:
            raise TopologyError(
                f"the platform '{mech.platform_link}' cannot move: the loops hold it fixed to the base", self.source
            )
        Z, SZ = null_of_platform_map(mech, st)
        names = mech.actuator_names
        idle = [names[k] for k in range(mech.f) if np.abs(SZ[k]).max(initial=0.0) > 1e-6]
        if idle:
            raise MobilityError(
                f"actuated joints {idle} can move while the platform stays still (they drive a branch that "
                "carries nothing, or an idle motion); actuate joints whose motion moves the platform",
                self.source,
            )
        f, count = st.mobility, mech.f
        what = f"the loops leave the platform {f} degrees of freedom, but {count} joints are declared actuated"
        if count != f:
            extra = f"; {count - f} would be redundant actuation, which the method does not treat" if count > f else ""
            raise MobilityError(f"{what} ({', '.join(names)}); declare {f}{extra}", self.source)
        if st.actuator_rank < st.platform_actuator_rank:
            raise MobilityError(
                f"the actuated joints ({', '.join(names)}) are not independent: with them locked the platform "
                f"keeps {st.platform_actuator_rank - st.actuator_rank} degree(s) of freedom; actuate other joints",
                self.source,
            )
        if len(mech.task) != f:
            raise ModelError(
                f"<pkm:task> names {len(mech.task)} coordinates ({' '.join(mech.task)}) but the mechanism has "
                f"{f} degrees of freedom",
                self.source,
            )


class _NotSerial(Exception):
    """The mechanism is not a set of serial limbs: it is analysed as a graph (METHOD.md sec. 7)."""


__all__ = ["Mechanism", "Limb", "JacobianSettings", "load", "loads", "REVOLUTE", "PRISMATIC", "perpendiculars"]
