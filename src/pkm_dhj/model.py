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

Loading validates the description (names, a single parent per link, one
connected tree, coincident closure frames at q = 0), decomposes it into serial
limbs where it can (:mod:`pkm_dhj.limbs`), derives the loop structure
(mobility, idle mobilities, :mod:`pkm_dhj.graph`), checks the actuators against
it, and returns an immutable :class:`~pkm_dhj.mechanism.Mechanism`.  Closures declared the onshape-to-robot or the
Gepetto way are read too (:mod:`pkm_dhj.conventions`).
"""

from __future__ import annotations

import warnings
from dataclasses import replace
from pathlib import Path
from typing import cast

import numpy as np
import pinocchio as pin

from .assembly import assemble
from .closure import CLOSURE_TYPES, Closure, FrameRef, perpendiculars
from .conventions import adopt as adopt_conventions
from .errors import ClosureError, MobilityError, ModelError, NameNotFound, PkmError, TopologyError, did_you_mean
from .graph import INEXACT_RANK_TOL, WELL_CONDITIONED, analyse_structure, joints_moved_by, null_of_platform_map
from .jacobian import limb_mode_bases
from .kinematics import PRISMATIC, REVOLUTE, TreeKinematics
from .limbs import Limb, NotSerial, serial_limbs
from .mechanism import POSITION_NAMES, JacobianSettings, Mechanism
from .mjcf import is_mjcf, to_urdf
from .near_misses import near_miss_note, near_misses
from .options import Orientation, Topology
from .rotations import ORIENTATIONS
from .sources import (
    NAMESPACE,
    Overrides,
    check_vocabulary,
    describe,
    joint_values_of,
    names_of,
    read_limited,
    resolve_package_uri,
    tag,
)
from .units import ANGLE_LIMIT_TURNS, parse_kind, value_problem
from .urdf_checks import (  # noqa: F401
    MAX_MODEL_BYTES,
    MAX_TREE_DEPTH,
    MIN_AXIS_NORM,
    _Captured,
    _captured_stderr,
    _check_joints,
    _check_tree,
    _numbers,
    _parse_xml,
    _parser_messages,
    _pinocchio_model,
    _text_of,
    _urdf_text,
    zero_range_locked,
    zero_ranges_set_by,
)
from .xacro_models import expand, is_xacro

# ---------------------------------------------------------------------------
# loading
# ---------------------------------------------------------------------------

# what a closure's orientation constraint holds: the frames' relative orientation at q = 0, or coincident frames
PLACEMENTS = ("reference", "coincident")


def load(
    path: str | Path,
    *,
    platform: str | None = None,
    reference: str | None = None,
    task=None,
    orientation: str | None = None,
    actuated=None,
    reference_q=None,
    args=None,
) -> Mechanism:
    """Load and validate a mechanism from a URDF file with ``pkm:`` elements.

    The keyword arguments stand in for (or override) the file's elements, so a
    URDF written by someone else loads unedited: ``platform`` (link) and
    ``reference`` (frame O'), ``task`` (coordinate names, e.g. ``"x y z"`` or a
    sequence), ``orientation`` (``"zxz"`` or ``"rpy"``) and ``actuated`` (joint
    names in actuator order) and ``reference_q`` (joint values of the reference
    configuration: a mapping name -> value [SI] or text with a unit, or
    ``"j1=10deg,j2=5mm"``; the closures are assembled nearest it).  A ``*.xacro`` file is expanded first with the
    design arguments ``args`` (name -> number [SI] or text with a unit, see
    :mod:`pkm_dhj.xacro_models`).
    """
    path = resolve_package_uri(path)
    generated = is_xacro(path) or is_mjcf(path)  # (its lines are those of the URDF made from the file)
    if is_xacro(path):
        text = expand(path, args)
    elif args:
        raise ModelError(f"design arguments {sorted(args)} are for .xacro models; this is not one", str(path))
    elif is_mjcf(path):
        text = to_urdf(path)
    else:
        text = read_limited(path, MAX_MODEL_BYTES)
    overrides = _overrides(platform, reference, task, orientation, actuated, reference_q)
    if is_xacro(path) and args:  # (a zero stroke the arguments set: locked, as a design study of them locks it)
        overrides = replace(overrides, locked=zero_ranges_set_by(str(path), text) or None)
    return _load_text(text, str(path), overrides, generated)


def loads(
    xml: str | bytes,
    source: str = "<string>",
    *,
    platform: str | None = None,
    reference: str | None = None,
    task=None,
    orientation: str | None = None,
    actuated=None,
    reference_q=None,
) -> Mechanism:
    """Load and validate a mechanism from URDF text, or UTF-8 bytes (keyword arguments as for :func:`load`)."""
    overrides = _overrides(platform, reference, task, orientation, actuated, reference_q)
    return _load_text(xml, source, overrides, False)


def _overrides(
    platform=None, reference=None, task=None, orientation=None, actuated=None, reference_q=None, locked=None
):
    """The load options as :class:`Overrides` (names and joint values in their one form); ``locked``: the joints a
    zero range of the xacro arguments locks (what a worker's :func:`reload` of the expanded text is told)."""
    return Overrides(
        platform,
        reference,
        names_of(task),
        orientation,
        names_of(actuated),
        joint_values_of(reference_q),
        tuple(locked) if locked else None,
    )


def _load_text(xml: str | bytes, source: str, overrides: Overrides, generated: bool) -> Mechanism:
    """:func:`loads`; ``generated``: the text was made from ``source`` (xacro, MJCF), so the messages name its
    elements without line numbers (those of the text made, not of the file)."""
    xml = _text_of(xml, source)
    root = _parse_xml(xml, source)
    if generated:
        for element in root.iter():
            element.sourceline = 0  # (lxml: no line)
    _check_tree(root, source)
    with zero_range_locked(overrides.locked or ()):
        _check_joints(root, source)
    check_vocabulary(root, source)
    adopt_conventions(root, source)
    overrides.apply(root)
    # the tree as read (robot.yaml may have replaced joints); ``xml`` stays the text given, which reloads the same
    model = _pinocchio_model(_urdf_text(root), source)  # (the file's line numbers in its messages)
    return _Builder(root, xml, source, model, overrides).build()


def reload(xml: str, source: str, **options) -> Mechanism:
    """:func:`loads` in a worker process: the same mechanism, without repeating the load warnings (the process
    that started the work has shown them)."""
    generated = is_xacro(source) or is_mjcf(source)  # (the text was made from the file: no line numbers)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return _load_text(xml, source, _overrides(**options), generated)


def dangling_joints(mech: Mechanism) -> list[str]:
    """Moving joints whose subtree holds no closure frame and not the platform (a branch that carries nothing)."""
    model, kin = mech.model, mech.kinematics
    anchored = {fr.joint for c in mech.closures for fr in (c.frame1, c.frame2)} | {mech.platform.joint}
    out = []
    for j in kin.joint_of_dof:
        subtree = [k for k in range(1, model.njoints) if j in model.supports[k]]
        if not anchored.intersection(subtree):
            out.append(str(model.names[j]))
    return out


# the largest relative singular value of the loop equations taken as axes rounded while the closures hold at
# q = 0 (six digits leave 1e-8 to 1e-6): its misfit, that value times the model size, is the closure residual of a
# unit motion, and over a workspace's motions the residual grows to a few times it, within the CAD tolerance 1e-5
# for values up to about 1e-6 (a tilt of 3e-5 rad would leave most of a 3-RRR's workspace unreachable)
ROUNDED_AXES_MAX = 1e-6
LARGE_MODEL = 100.0  # [m] a model larger than this is warned of (a file in millimetres, read as metres)


class _Builder:
    """Reads the ``pkm:`` elements and assembles a Mechanism."""

    def __init__(self, root, xml: str, source: str, model: pin.Model, overrides: Overrides | None = None):
        self.root, self.xml, self.source, self.model = root, xml, source, model
        self.overrides = overrides or Overrides()
        self.data = model.createData()
        self.q0 = pin.neutral(model)
        pin.framesForwardKinematics(model, self.data, self.q0)
        positions = [np.asarray(self.data.oMi[j].translation) for j in range(1, model.njoints)]
        self.scale = max([1e-3] + [float(np.linalg.norm(p)) for p in positions])  # the model size L [m]
        try:
            self.kin = TreeKinematics(model)
        except ValueError as exc:
            raise ModelError(
                f"unsupported joint ({exc}); limbs may use revolute, continuous and prismatic joints, "
                "and the platform one floating joint (a planar or floating joint on a branch that carries "
                "nothing, as a free object in a scene: make it fixed or remove it)",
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
        found = self.root.findall(tag(name))
        if len(found) > 1:
            raise self.error(ModelError, f"only one <pkm:{name}> element is allowed", found[1])
        if not found and required:
            option = {"platform": " or the --platform option", "task": " or the --task option"}.get(name, "")
            hint = {"platform": self.platform_candidates, "task": self.task_candidates}.get(name, lambda: "")()
            raise ModelError(f"missing <pkm:{name}> element (namespace {NAMESPACE}){option}{hint}", self.source)
        return found[0] if found else None

    def platform_candidates(self) -> str:
        """The links at the ends of the moving chains, as a hint for a missing platform.

        A candidate has no moving joint below it and either moves on its own joint or carries other links.
        """
        joints = [
            el for el in self.root.findall("joint") if el.find("parent") is not None and el.find("child") is not None
        ]
        children: dict[str, list] = {}
        parent_joint = {}
        for el in joints:
            children.setdefault(el.find("parent").get("link"), []).append(el)
            parent_joint[el.find("child").get("link")] = el

        def moves_below(link: str, depth: int = 0) -> bool:
            below = children.get(link, [])
            return depth < MAX_TREE_DEPTH and any(
                el.get("type") != "fixed" or moves_below(el.find("child").get("link"), depth + 1) for el in below
            )

        found = []
        for el in self.root.findall("link"):
            name = el.get("name")
            joint = parent_joint.get(name)
            if joint is None or moves_below(name):
                continue
            if joint.get("type") != "fixed" or children.get(name):
                found.append(name)
        shown = ", ".join(found[:12]) + (" ..." if len(found) > 12 else "")
        return f"; candidates (links at the ends of the moving chains): {shown}" if found else ""

    def task_candidates(self) -> str:
        return "; name the f task coordinates among x y z and the angles (zxz: phi theta psi, rpy: roll pitch yaw)"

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
        if self.scale > LARGE_MODEL:  # (a file in millimetres reads as metres: a robot hundreds of metres across)
            warnings.warn(
                f"{self.source}: the model is {self.scale:.4g} m across (its joint farthest from the base frame): "
                "URDF lengths are metres; if the file is in millimetres, scale its lengths (origins, prismatic "
                "limits, pkm: radius) by 0.001",
                stacklevel=4,
            )
        platform_el = self.one("platform")
        link = self.attr(platform_el, "link")
        if link not in [el.get("name") for el in self.root.findall("link")]:
            raise NameNotFound(
                "link", link, [el.get("name") for el in self.root.findall("link")], self.source, describe(platform_el)
            )
        platform = self.frame(platform_el.get("reference", link), platform_el)
        floating = self.kin.freeflyer is not None
        self.check_platform_joint(platform, platform_el)
        closures = [self.closure(el) for el in self.root.findall(tag("closure"))]
        names = [c.name for c in closures]
        if len(set(names)) != len(names):
            raise ModelError(f"closure names must be unique; got {names}", self.source)
        actuated = self.actuated()
        try:
            topology: Topology = "limbs"
            limbs, note = serial_limbs(self.model, self.kin, platform, closures, actuated), ""
        except NotSerial as exc:
            limbs, topology, note = [], "graph", str(exc)
        task, orientation = self.task()
        scale = self.scale
        jac = self.jacobian_settings(scale)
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
        state, assembly = assemble(mech, self.reference_start())
        if assembly.needed and not assembly.start:  # a given reference configuration is assembled as asked
            warnings.warn(f"{self.source}: {assembly.summary()}", stacklevel=4)
        mech = replace(mech, assembly=assembly)
        if assembly.residual > mech.system("velocity").tol:  # the closures hold only to CAD round-off
            note = (
                f"the closures hold only to {assembly.residual:.3g} m (within the CAD tolerance "
                f"{assembly.tolerance:.3g} m): derived from the loop equations with rank tolerance "
                f"{INEXACT_RANK_TOL:g}"
            )
            warnings.warn(f"{self.source}: {note}; `pkm-dhj describe` shows the near-misses", stacklevel=4)
            mech = replace(mech, misfit=assembly.residual, topology="graph", limbs=[], topology_note=note)
        try:
            mech = self.structured(mech, state)
        except (MobilityError, TopologyError, ClosureError) as exc:
            rounded = self.with_rounded_axes(mech, state)
            if rounded is None:
                raise
            try:
                mech = self.structured(rounded, state)
            except PkmError:
                raise exc from None
            note = f"{self.source}: {mech.topology_note}; `pkm-dhj describe` shows the near-misses"
            warnings.warn(note, stacklevel=4)
        if mech.closures and mech.structure.reference_singular:
            warnings.warn(
                f"{self.source}: the reference configuration is singular (the loops lose rank there, where "
                "assembly branches can cross): the reference working mode is that of a generic configuration "
                "next to it; to choose it, give a regular reference configuration (pkm:reference, --reference-q)",
                stacklevel=4,
            )
        return mech

    def structured(self, mech: Mechanism, state) -> Mechanism:
        """``mech`` with its reference solved and its loop structure found and checked (:meth:`check_structure`)."""
        velocity = mech.system("velocity")
        reference = velocity.solve(state)
        structure = analyse_structure(mech, reference)
        mech = replace(mech, _structure=structure, _reference=reference, mobility=structure.mobility)
        if mech.topology == "limbs":  # the bases on which each limb's working mode is read
            at = structure.sample if structure.reference_singular else reference
            bases = limb_mode_bases(mech, at)
            limbs = [replace(limb, mode_basis=b, mode_rows=rows) for limb, (b, rows) in zip(mech.limbs, bases)]
            mech = replace(mech, limbs=limbs)
        if mech.topology == "limbs" and structure.idle:
            # a limb whose joints have a motion of their own (an S-S leg's spin) has dependent screws
            spins = "; ".join(" ".join(joints) for joints in structure.idle_joints)
            note = f"{structure.idle} idle mobilities inside the limbs ({spins})"
            mech = replace(mech, topology="graph", limbs=[], topology_note=note)
        self.check_structure(mech)
        return mech

    def with_rounded_axes(self, mech: Mechanism, state) -> Mechanism | None:
        """A model that closes exactly at q = 0 but whose axes miss (meeting or being parallel) by CAD round-off,
        as an inexact one (the closures' misfit taken as the near-miss, so that its rank tolerance leaves those
        directions out, as a model with gaps); None where it has no such near-misses (or closes inexactly).

        Axis directions written to six digits leave the joint centres, and so the closures at q = 0, exact,
        while the loop equations gain a relative singular value of about 1e-6: a mobility the design does not
        have would be counted lost.
        """
        if mech.misfit > 0:
            return None
        reference = mech.system("velocity").solve(state)
        misses = near_misses(mech, reference, band=INEXACT_RANK_TOL)
        if misses is None or max(misses.relative) > ROUNDED_AXES_MAX:
            return None
        note = (
            f"the closures hold at q = 0, but {misses.describe()}: taken as CAD round-off (relative singular "
            f"values up to {ROUNDED_AXES_MAX:g}) and derived from the loop equations"
        )
        misfit = max(misses.relative) * mech.length_scale  # (the closure residual a unit motion along them leaves)
        return replace(
            mech, misfit=misfit, topology="graph", limbs=[], topology_note=note, _structure=None, _reference=None
        )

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
            guess = did_you_mean(str(kind), CLOSURE_TYPES)
            raise self.error(
                ClosureError, f"unknown closure type '{kind}'; {guess}expected one of {sorted(CLOSURE_TYPES)}", el
            )
        f1 = self.frame(self.attr(el, "frame1"), el)
        f2 = self.frame(self.attr(el, "frame2"), el)
        if f1.joint == f2.joint:
            raise self.error(ClosureError, f"frames '{f1.name}' and '{f2.name}' are on the same body", el)
        M1, M2 = self.world(f1), self.world(f2)
        # (a universal closure names both its axes; the others' axis is frame1's z axis unless given)
        axis = self.vector(el, "axis", (0.0, 0.0, 1.0) if kind != "universal" else None)
        axis2 = self.vector(el, "axis2", (0.0, 0.0, 1.0) if kind != "universal" else None)
        placement = el.get("placement", "reference")
        if placement not in PLACEMENTS:
            raise self.error(ClosureError, f"placement '{placement}' must be one of {list(PLACEMENTS)}", el)
        # the relative orientation held: the one at q = 0 (pkm:closure), or none (the frames coincide: Gepetto 6d)
        R12 = np.asarray(M1.rotation.T @ M2.rotation) if placement == "reference" else np.eye(3)
        if kind == "universal" and abs(float(axis @ (R12 @ axis2))) > 1e-6:
            raise self.error(ClosureError, "the two axes of a universal closure must be perpendicular at q = 0", el)
        return Closure(name, kind, f1, f2, axis, axis2, R12, describe(el), placement=placement)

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
        if v.shape != (3,) or not np.all(np.isfinite(v)) or not np.linalg.norm(v) >= MIN_AXIS_NORM:
            raise self.error(
                ClosureError, f"attribute {name}='{text}' must be a non-zero 3-vector of finite numbers", el
            )
        return v / np.linalg.norm(v)  # a non-unit axis is normalised

    def reference_start(self) -> dict[str, float]:
        """The joint values given by ``<pkm:reference joint=... value=...>`` elements (start of the assembly)."""
        out: dict[str, float] = {}
        for el in self.root.findall(tag("reference")):
            name, text = self.attr(el, "joint"), self.attr(el, "value")
            if name not in self.kin.dof_names:
                note = self.joint_note(name)
                raise NameNotFound("one-DOF joint", name, self.kin.dof_names, self.source, describe(el), note)
            if name in out:
                raise self.error(ModelError, f"joint '{name}' is given a reference value twice", el)
            kind = "length" if self.kin.dof_kind[self.kin.dof_names.index(name)] == PRISMATIC else "angle"
            try:
                value = parse_kind(text, kind, f"reference value of {name}")
            except ValueError as exc:
                raise self.error(ModelError, str(exc), el) from None
            problem = value_problem(value, kind, self.scale)
            if problem is not None:
                raise self.error(ModelError, f"reference value of {name}: {problem}", el)
            jm = self.model.joints[self.kin.joint_of_dof[self.kin.dof_names.index(name)]]
            lower, upper = (float(v[jm.idx_q]) for v in (self.model.lowerPositionLimit, self.model.upperPositionLimit))
            if jm.nq == 1 and lower < upper and not lower <= value <= upper:
                raise self.error(
                    ModelError,
                    f"reference value {name}={text} is outside the joint's limits [{lower:g}, {upper:g}]",
                    el,
                )
            out[name] = value
        return out

    def joint_note(self, name: str) -> str:
        """Why a joint of the file is not a one-DOF joint (``'leg3_tip' is a fixed joint``), or ""."""
        for el in self.root.findall("joint"):
            if el.get("name") == name:
                return f"'{name}' is a {el.get('type')} joint"
        return ""

    def actuated(self) -> dict[int, int]:
        """Actuated joints: {order of declaration: dof index}."""
        out: dict[int, int] = {}
        for k, el in enumerate(self.root.findall(tag("actuated"))):
            name = self.attr(el, "joint")
            if name not in self.kin.dof_names:
                movable = self.kin.dof_names
                raise NameNotFound("one-DOF joint", name, movable, self.source, describe(el), self.joint_note(name))
            d = self.kin.dof_names.index(name)
            if d in out.values():
                raise self.error(ModelError, f"joint '{name}' is declared actuated twice", el)
            out[k] = d
        if not out:
            joints = ", ".join(self.kin.dof_names[:12]) + (" ..." if len(self.kin.dof_names) > 12 else "")
            raise ModelError(
                "no <pkm:actuated joint=...> element (nor robot.yaml name_mot): declare the actuated joints, or give "
                f"them with --actuated J1,J2,... (load(..., actuated=[...])); the one-DOF joints are: {joints}",
                self.source,
            )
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
            other = [o for o, names in ORIENTATIONS.items() if o != orientation and all(c in names for c in bad)]
            hint = ""
            if bad and other:
                hint = f' ({", ".join(bad)}: angles of orientation="{other[0]}", --orientation {other[0]})'
            raise self.error(
                ModelError,
                f"task coordinates {list(coords)} must be distinct names among {list(allowed)}{hint}",
                el,
            )
        return coords, cast(Orientation, orientation)

    def jacobian_settings(self, scale: float) -> JacobianSettings:
        """The ``<pkm:jacobian>`` settings; ``scale`` is the model size [m] that bounds the radius."""
        el = self.one("jacobian", required=False)
        if el is None:
            return JacobianSettings()
        method = el.get("method", "eq12")
        if method not in ("eq12", "eq14"):
            raise self.error(ModelError, f"method '{method}' must be 'eq12' or 'eq14'", el)
        rows = tuple(el.get("rows").split()) if el.get("rows") else None
        motion = el.get("motion")
        if motion is not None:
            from .homogeneous import canonical_motion

            try:
                canonical_motion(motion)
            except ValueError as exc:
                raise self.error(ModelError, f"motion='{motion[:40]}': {exc}", el) from None
        try:
            radius = parse_kind(el.get("radius"), "length", "radius") if el.get("radius") else None
            angles = (
                tuple(parse_kind(t, "angle", "angles") for t in el.get("angles").split()) if el.get("angles") else None
            )
        except ValueError as exc:
            raise self.error(ModelError, str(exc), el) from None
        if radius is not None:
            problem = "must be positive" if radius <= 0 else value_problem(radius, "length", scale)
            if problem is not None:
                raise self.error(ModelError, f"radius={el.get('radius')}: the size of the point set {problem}", el)
        if angles is not None and len(angles) != 3:
            raise self.error(ModelError, f"angles: {len(angles)} values given; beta_1..3 are three angles", el)
        for text, angle in zip(el.get("angles", "").split(), angles or ()):
            if value_problem(angle, "angle", scale) is not None:
                raise self.error(
                    ModelError, f"angles: {text} is more than {ANGLE_LIMIT_TURNS} turns (or not finite)", el
                )
        independent = el.get("independent", "translation")
        if independent not in ("translation", "rotation"):
            raise self.error(ModelError, "independent must be 'translation' or 'rotation'", el)
        return JacobianSettings(method, el.get("motion"), rows, radius, angles, independent)

    def check_platform_is_held(self, mech: Mechanism) -> None:
        """A floating platform must be reached by some closure (else it floats freely)."""
        if not mech.floating:
            return
        body = mech.platform.joint
        supports = self.model.supports
        held = any(body in supports[fr.joint] for c in mech.closures for fr in (c.frame1, c.frame2))
        if not held:
            raise TopologyError(
                f"the platform '{mech.platform_link}' is on a floating joint but no closure reaches it: it floats "
                "freely; add the closures that join the limbs to it",
                self.source,
            )

    def check_mimic_joints(self, dangling: list[str]) -> None:
        """Refuse a ``<mimic>`` joint on a branch that carries the platform or a closure: its coupling would be
        ignored. On a branch that carries nothing (a gripper's fingers) the coupling cannot change J_pa."""
        for joint in self.root.findall("joint"):
            moves = joint.get("type") not in ("fixed", None)  # (a fixed joint's mimic couples nothing)
            if moves and joint.find("mimic") is not None and joint.get("name") not in dangling:
                raise ModelError(
                    f"joint '{joint.get('name')}' has a <mimic> element and its branch carries the platform or a "
                    "closure: mimic joints are not supported there (their coupling would be ignored); model the "
                    "coupling with a closure, or remove the element",
                    self.source,
                    describe(joint),
                )

    def check_structure(self, mech: Mechanism) -> None:
        """Mobility, idle mobilities and actuation from the loop velocity equations (METHOD.md sec. 7).

        Refuses, naming the closure or joints: a closure that adds no
        constraint, a platform that cannot move, an actuator that cannot move
        or moves without the platform, too few or too many (redundant)
        actuators, a task of the wrong size, and a singular reference
        configuration with no well-conditioned one nearby.
        """
        st = mech.structure
        self.check_platform_is_held(mech)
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
                f"the platform '{mech.platform_link}' cannot move: the loops hold it fixed to the base"
                + near_miss_note(mech, mech.reference),
                self.source,
            )
        if st.mobility < 2:
            raise MobilityError(
                f"the platform '{mech.platform_link}' has {st.mobility} degree of freedom; J_pa would be 1 x 1 with "
                "condition number 1: the method is for mechanisms of 2 to 6 degrees of freedom",
                self.source,
            )
        dangling = dangling_joints(mech)
        self.check_mimic_joints(dangling)
        if dangling:
            warnings.warn(
                f"{self.source}: joints {dangling} move branches that neither a closure nor the platform holds; "
                "they are counted as idle mobilities (as the fingers of a gripper do; else a closure is missing)",
                stacklevel=4,
            )
        Z, SZ = null_of_platform_map(mech, st)
        names = mech.actuator_names
        idle = [names[k] for k in range(mech.f) if np.abs(SZ[k]).max(initial=0.0) > 1e-6]
        driven = [k for k in range(Z.shape[1]) if np.abs(SZ[:, k]).max(initial=0.0) > 1e-6]
        turned = sorted({j for k in driven for j in joints_moved_by(mech, Z[:, k])})
        f, count = st.mobility, mech.f
        # actuators on a branch that carries nothing, or as many too many as move idly: the idle message
        idle_first = bool(idle) and (set(idle) <= set(dangling) or count - len(idle) == f)
        if count > f and not idle_first:
            what = (
                f"the loops leave the platform {f} degrees of freedom, but {count} joint{'s' * (count != 1)} "
                f"{'are' if count != 1 else 'is'} declared actuated"
            )
            arm = (
                f": with the platform still, the joints keep a self-motion that turns {', '.join(turned)} near the "
                f"reference configuration (a redundant chain: make {count - f} of its joints fixed in the URDF)"
                if idle
                else ""
            )
            raise MobilityError(
                f"{what} ({', '.join(names)}); declare {f}; {count - f} would be redundant actuation, which the method "
                f"does not treat{arm}{near_miss_note(mech, mech.reference)}",
                self.source,
            )
        if idle:
            raise MobilityError(
                f"actuated joints {idle} can move while the platform stays still, in a motion that turns "
                f"{', '.join(turned)} near the reference configuration (a branch that carries nothing, an idle spin, "
                "or the self-motion of a chain with more joints than the platform has degrees of freedom); actuate "
                "joints whose motion moves the platform, or make a joint of that motion fixed in the URDF",
                self.source,
            )
        if count < f:
            what = (
                f"the loops leave the platform {f} degrees of freedom, but {count} joint{'s' * (count != 1)} "
                f"{'are' if count != 1 else 'is'} declared actuated"
            )
            loose = (
                f" (the task names {len(mech.task)}: if the mechanism should have {len(mech.task)}, a closure type "
                "too loose or joints that coincide leave the platform more freedom)"
                if len(mech.task) == count
                else ""
            )
            note = near_miss_note(mech, mech.reference)
            raise MobilityError(f"{what} ({', '.join(names)}); declare {f}{loose}{note}", self.source)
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
        self.check_task_locates(mech)

    def check_task_locates(self, mech: Mechanism) -> None:
        """Refuse task coordinates that do not locate the platform: over the motions the loops permit, their
        rates have rank below f at the reference configuration and at every configuration next to it (x y yaw
        of a translational platform: yaw never changes, and z would be left for the solver to pick)."""
        from .graph import pose_rates, samples_near_generic

        names, f = mech.pose_coordinates, mech.f
        rows = [names.index(c) for c in mech.task]

        def rank(P: np.ndarray, which: list[int]) -> int:
            s = np.linalg.svd(P[which], compute_uv=False)
            return int((s > 1e-8 * max(float(s[0]) if s.size else 0.0, 1.0)).sum())

        rates = [P for P in [pose_rates(mech, mech.structure.sample)] if P is not None]
        if rates and rank(rates[0], rows) == f:
            return
        rates += [P for P in (pose_rates(mech, sample) for sample in samples_near_generic(mech)) if P is not None]
        if not rates or max(rank(P, rows) for P in rates) == f:
            return  # (no configuration where the angles have rates to tell: the poses will say)
        P = max(rates, key=lambda P: rank(P, list(range(6))))
        moving = [k for k in range(6) if rank(P, [k]) == 1]
        still = [names[k] for k in rows if k not in moving]
        chosen: list[int] = []
        for k in rows + [k for k in moving if k not in rows]:  # (the task's own coordinates first)
            if k in moving and len(chosen) < f and rank(P, chosen + [k]) == len(chosen) + 1:
                chosen.append(k)
        why = f"{', '.join(still)} never change{'s' if len(still) == 1 else ''}" if still else "they are dependent"
        hint = f"; e.g. {' '.join(names[k] for k in sorted(chosen))}" if len(chosen) == f else ""
        raise ModelError(
            f"the task coordinates {' '.join(mech.task)} do not locate the platform: over the motions the loops "
            f"permit (at the reference configuration and next to it) {why}, so a pose would leave the others to "
            f"the solver; name {f} coordinates that change independently among {' '.join(names[k] for k in moving)}"
            + hint,
            self.source,
        )


__all__ = [
    "Mechanism",
    "Limb",
    "JacobianSettings",
    "Overrides",
    "NAMESPACE",
    "describe",
    "load",
    "loads",
    "resolve_package_uri",
    "REVOLUTE",
    "PRISMATIC",
    "perpendiculars",
]
