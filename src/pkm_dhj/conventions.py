"""Loop closures and actuators declared the way other tools export them.

Two conventions found in real files are read besides the ``pkm:`` elements,
and turned into them before validation (so every check applies):

* **onshape-to-robot** frame pairs: links named ``closing_<name>_1`` and
  ``closing_<name>_2`` mark a point-to-point loop closure, read as a
  ``spherical`` closure named ``<name>``.
* **Gepetto "extended URDF"**: a ``robot.yaml`` next to the URDF with
  ``closed_loop: [[frameA, frameB], ...]``, optional ``type: ['3d' | '6d', ...]``
  in any case (``3d``: the two frame origins coincide, a spherical closure;
  ``6d``: the two frames coincide entirely, a fixed closure with
  ``placement="coincident"``; default 3d), ``name_mot: [...]``, the actuated
  joints, and ``joint_name: [...]`` / ``joint_type: [...]``: each named URDF
  joint is replaced by a joint of that type, ``FIXED`` (none), ``SPHERICAL``
  (three continuous joints about the joint frame's x, y, z axes, named
  ``<joint>_x``, ``<joint>_y``, ``<joint>_z``) or ``UJOINT_AB`` with A, B among X,
  Y, Z (two continuous joints about those axes, ``<joint>_a``, ``<joint>_b``).

Explicit ``pkm:`` elements win: a convention closure is skipped when a
``pkm:closure`` already joins the same two frames, and ``name_mot`` is used only
when no ``pkm:actuated`` element is given.  The platform and the task
coordinates still come from ``pkm:platform`` and ``pkm:task``.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

from lxml import etree

from .errors import ModelError

NAMESPACE = "urn:pkm-dhj:1"
ONSHAPE_CLOSING = re.compile(r"^closing_(.+)_1$")
GEPETTO_TYPES = {"3d": "spherical", "6d": "fixed"}  # closure types, read in any case
GEPETTO_JOINTS = ("FIXED", "SPHERICAL", "UJOINT_XY", "UJOINT_YX", "UJOINT_XZ", "UJOINT_ZX", "UJOINT_YZ", "UJOINT_ZY")
AXES = {"X": "1 0 0", "Y": "0 1 0", "Z": "0 0 1"}


def _declared_pairs(root) -> set[frozenset]:
    return {frozenset((el.get("frame1"), el.get("frame2"))) for el in root.findall(f"{{{NAMESPACE}}}closure")}


def _add(root, tag: str, origin: str, **attrs) -> None:
    el = etree.SubElement(root, f"{{{NAMESPACE}}}{tag}", {**attrs, "from": origin})
    el.tail = "\n"


def onshape_closures(root) -> int:
    """Add a spherical ``pkm:closure`` for each ``closing_<name>_1/_2`` link pair; returns how many."""
    links = {el.get("name") for el in root.findall("link")}
    declared = _declared_pairs(root)
    names = {el.get("name") for el in root.findall(f"{{{NAMESPACE}}}closure")}
    added = 0
    for link in sorted(links):
        match = ONSHAPE_CLOSING.match(link or "")
        partner = f"closing_{match.group(1)}_2" if match else None
        if not match or partner not in links or frozenset((link, partner)) in declared:
            continue
        name = match.group(1) if match.group(1) not in names else f"closing_{match.group(1)}"
        _add(root, "closure", "onshape-to-robot frames", name=name, type="spherical", frame1=link, frame2=partner)
        added += 1
    return added


MAX_YAML_BYTES = 2**20  # a robot.yaml larger than 1 MiB is refused
MAX_YAML_ALIASES = 20  # aliases (*name) in a robot.yaml: enough for hand-written files, too few for an alias bomb
MAX_YAML_DEPTH = 20  # nesting of lists and mappings in a robot.yaml
MAX_YAML_ENTRIES = 1000  # entries of closed_loop, type or name_mot


def _short(value) -> str:
    """A value for a message, cut to 60 characters."""
    import reprlib

    short = reprlib.Repr()  # keyword arguments only from Python 3.12
    short.maxstring, short.maxother, short.maxlist, short.maxdict, short.maxlevel = 40, 40, 4, 4, 2
    shown = short.repr(value)
    return shown if len(shown) <= 60 else shown[:57] + "..."


def _read_yaml(path: Path):
    """The data of a robot.yaml, read with size, alias and nesting limits (ModelError naming the file)."""
    import yaml

    from .sources import read_limited

    text = read_limited(path, MAX_YAML_BYTES)

    class Limited(yaml.SafeLoader):
        aliases = 0
        depth = 0

        def compose_node(self, parent, index):
            if self.check_event(yaml.AliasEvent):
                self.aliases += 1
                if self.aliases > MAX_YAML_ALIASES:
                    raise ModelError(f"more than {MAX_YAML_ALIASES} aliases (*name): refused", str(path))
            self.depth += 1
            try:
                if self.depth > MAX_YAML_DEPTH:
                    raise ModelError(f"lists or mappings nested more than {MAX_YAML_DEPTH} deep: refused", str(path))
                return super().compose_node(parent, index)
            finally:
                self.depth -= 1

    loader = Limited(text)
    try:
        return loader.get_single_data()
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or (str(exc).splitlines() or ["invalid"])[0]
        raise ModelError(f"cannot read it as YAML{where}: {str(problem)[:200]}", str(path)) from None
    except RecursionError:
        raise ModelError("cannot read it as YAML: nested too deep", str(path)) from None
    finally:
        loader.dispose()


def _names(value, what: str, path: Path) -> list[str]:
    """A YAML list of names (text or whole numbers), or ModelError naming ``what``."""
    if not isinstance(value, list):
        raise ModelError(f"'{what}' must be a list of names, got {_short(value)}", str(path))
    if len(value) > MAX_YAML_ENTRIES:
        raise ModelError(f"'{what}' has {len(value)} entries; at most {MAX_YAML_ENTRIES} are read", str(path))
    for k, item in enumerate(value, start=1):
        if isinstance(item, bool) or not isinstance(item, (str, int)):
            raise ModelError(f"'{what}' entry {k} must be a name, got {_short(item)}", str(path))
    return [str(item) for item in value]


YAML_NAMES = ("robot.yaml", "robot.yml")  # the Gepetto file's name, and its other spelling


def robot_yaml(source: str, warn: bool = True) -> Path | None:
    """The Gepetto file next to the model file ``source``: ``robot.yaml``, else ``robot.yml``; None where there
    is neither (or ``source`` is not a file).  Both there: robot.yaml, with a warning (``warn``) that robot.yml is
    not read."""
    try:
        if not Path(source).is_file():
            return None
    except (OSError, ValueError):  # (a source that is a name, not a path: too long, a NUL)
        return None
    folder = Path(source).resolve().parent
    found = [folder / name for name in YAML_NAMES if (folder / name).is_file()]
    if len(found) == 2 and warn:
        warnings.warn(f"{found[1]} is not read: {found[0].name} beside it is (remove one of them)", stacklevel=4)
    return found[0] if found else None


def robot_yaml_bytes(source: str) -> bytes:
    """The bytes of the Gepetto file read with the model file ``source`` (:func:`robot_yaml`; empty where there
    is none or it cannot be read): part of the model's digest, as it declares closures and actuators."""
    path = robot_yaml(source, warn=False)
    try:
        return b"" if path is None else path.read_bytes()
    except OSError:
        return b""


def gepetto_yaml(root, source: str) -> Path | None:
    """Read ``robot.yaml`` (or ``robot.yml``, :func:`robot_yaml`) next to ``source`` (if any) into ``pkm:closure``
    / ``pkm:actuated`` elements.

    The file is UTF-8 of at most 1 MiB, with at most 20 aliases and 20 levels
    of nesting; ``closed_loop`` is a list of pairs of frame names, ``type`` a
    list of ``3d`` / ``6d`` (one per pair) and ``name_mot`` a list of joint
    names.  Anything else is refused with a ModelError naming the file.
    """
    path = robot_yaml(source)
    if path is None:
        return None
    data = _read_yaml(path)
    data = {} if data is None else data
    if not isinstance(data, dict):
        raise ModelError(f"expected a mapping with closed_loop, type and name_mot, got {_short(data)}", str(path))
    _warn_misspelt_keys(data, path)
    loops = data.get("closed_loop")
    loops = [] if loops is None else loops
    if not isinstance(loops, list):
        raise ModelError(f"'closed_loop' must be a list of pairs of frame names, got {_short(loops)}", str(path))
    if len(loops) > MAX_YAML_ENTRIES:
        raise ModelError(f"'closed_loop' has {len(loops)} entries; at most {MAX_YAML_ENTRIES} are read", str(path))
    pairs = []
    for k, pair in enumerate(loops, start=1):
        if not (isinstance(pair, list) and len(pair) == 2):
            raise ModelError(f"closed_loop entry {k} must be a pair of frame names, got {_short(pair)}", str(path))
        pairs.append(_names(pair, f"closed_loop entry {k}", path))
    types = data.get("type")
    types = ["3d"] * len(pairs) if types is None or types == [] else _names(types, "type", path)
    if len(types) != len(pairs):
        raise ModelError(f"'type' has {len(types)} entries for {len(pairs)} closed_loop pairs", str(path))
    motors = data.get("name_mot")
    motors = [] if motors is None else _names(motors, "name_mot", path)
    replace_joints(root, data, path)
    declared = _declared_pairs(root)
    for k, (pair, kind) in enumerate(zip(pairs, types), start=1):
        if kind.lower() not in GEPETTO_TYPES:
            raise ModelError(f"type entry {k} is {_short(kind)}; expected '3d' or '6d' (in any case)", str(path))
        if frozenset(pair) in declared:
            continue
        attrs = {"name": f"loop{k}", "type": GEPETTO_TYPES[kind.lower()], "frame1": pair[0], "frame2": pair[1]}
        if kind.lower() == "6d":
            attrs["placement"] = "coincident"
        _add(root, "closure", path.name, **attrs)
    if motors and not root.findall(f"{{{NAMESPACE}}}actuated"):
        for joint in motors:
            _add(root, "actuated", path.name, joint=joint)
    return path


YAML_KEYS = ("closed_loop", "type", "name_mot", "joint_name", "joint_type")  # the keys read from robot.yaml


def _warn_misspelt_keys(data: dict, path: Path) -> None:
    """Warn of keys close to one that is read (``name_mots``: did you mean ``name_mot``?), which would be ignored;
    other keys (another tool's) are left alone."""
    from .errors import nearest

    for key in data:
        if isinstance(key, str) and key not in YAML_KEYS:
            near = nearest(key, YAML_KEYS, cutoff=0.8)
            if near is not None:
                warnings.warn(f"{path}: key '{key}' is not read; did you mean '{near}'?", stacklevel=5)


def replace_joints(root, data: dict, path: Path) -> None:
    """Apply robot.yaml's ``joint_name`` / ``joint_type`` lists to the URDF tree (in place)."""
    names = data.get("joint_name")
    kinds = data.get("joint_type")
    names = [] if names is None else _names(names, "joint_name", path)
    kinds = [] if kinds is None else _names(kinds, "joint_type", path)
    if len(names) != len(kinds):
        raise ModelError(f"'joint_type' has {len(kinds)} entries for {len(names)} joint_name entries", str(path))
    joints = {el.get("name"): el for el in root.findall("joint")}
    for k, (name, kind) in enumerate(zip(names, kinds), start=1):
        if name not in joints:
            from difflib import get_close_matches

            near = get_close_matches(name, [str(n) for n in joints], n=3)
            hint = f"; did you mean {', '.join(near)}?" if near else ""
            raise ModelError(f"joint_name entry {k}: the URDF has no joint named {_short(name)}{hint}", str(path))
        kind = kind.upper()
        if kind not in GEPETTO_JOINTS:
            raise ModelError(
                f"joint_type entry {k} is {_short(kind)}; expected one of {', '.join(GEPETTO_JOINTS)}", str(path)
            )
        _expand_joint(root, joints[name], kind, path)


def _expand_joint(root, joint, kind: str, path: Path) -> None:
    """Turn one URDF joint into a fixed joint, or a chain of continuous joints about its frame's axes."""
    name = joint.get("name")
    for child in [c for c in joint if c.tag in ("axis", "limit", "mimic", "dynamics", "safety_controller")]:
        joint.remove(child)
    if kind == "FIXED":
        joint.set("type", "fixed")
        return
    axes = "XYZ" if kind == "SPHERICAL" else kind.split("_")[1]
    taken = {el.get("name") for el in root.findall("joint")} | {el.get("name") for el in root.findall("link")}
    made = [f"{name}_{a.lower()}" for a in axes] + [f"{name}_{a.lower()}_link" for a in axes[:-1]]
    clash = sorted(n for n in made if n in taken)
    if clash:
        raise ModelError(
            f"joint_type {kind} of '{name}' would add {', '.join(clash)}, which the URDF already has", str(path)
        )
    child = joint.find("child")
    final_link = child.get("link") if child is not None else None
    previous = joint
    index = list(root).index(joint)
    for n, axis in enumerate(axes):
        el = joint if n == 0 else etree.Element("joint")
        el.set("name", f"{name}_{axis.lower()}")
        el.set("type", "continuous")
        if n > 0:
            etree.SubElement(el, "parent", link=f"{name}_{axes[n - 1].lower()}_link")
            etree.SubElement(el, "child", link=final_link or "")
            root.insert(index + 2 * n, el)
            previous_child = previous.find("child")
            if previous_child is not None:
                previous_child.set("link", f"{name}_{axes[n - 1].lower()}_link")
            link = etree.Element("link", name=f"{name}_{axes[n - 1].lower()}_link")
            root.insert(index + 2 * n - 1, link)
        etree.SubElement(el, "axis", xyz=AXES[axis])
        previous = el


def adopt(root, source: str) -> None:
    """Turn both conventions into ``pkm:`` elements of ``root`` (in place)."""
    onshape_closures(root)
    gepetto_yaml(root, source)
