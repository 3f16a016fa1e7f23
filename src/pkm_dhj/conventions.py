"""Loop closures and actuators declared the way other tools export them.

Two conventions found in real files are read besides the ``pkm:`` elements,
and turned into them before validation (so every check applies):

* **onshape-to-robot** frame pairs: links named ``closing_<name>_1`` and
  ``closing_<name>_2`` mark a point-to-point loop closure, read as a
  ``spherical`` closure named ``<name>``.
* **Gepetto "extended URDF"**: a ``robot.yaml`` next to the URDF with
  ``closed_loop: [[frameA, frameB], ...]``, optional ``type: ['3d' | '6d', ...]``
  (``3d``: spherical, ``6d``: fixed; default 3d) and ``name_mot: [...]``, the
  actuated joints.

Explicit ``pkm:`` elements win: a convention closure is skipped when a
``pkm:closure`` already joins the same two frames, and ``name_mot`` is used only
when no ``pkm:actuated`` element is given.  The platform and the task
coordinates still come from ``pkm:platform`` and ``pkm:task``.
"""

from __future__ import annotations

import re
from pathlib import Path

from lxml import etree

from .errors import ModelError

NAMESPACE = "urn:pkm-dhj:1"
ONSHAPE_CLOSING = re.compile(r"^closing_(.+)_1$")
GEPETTO_TYPES = {"3d": "spherical", "6d": "fixed"}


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


def gepetto_yaml(root, source: str) -> Path | None:
    """Read ``robot.yaml`` next to ``source`` (if any) into ``pkm:closure`` / ``pkm:actuated`` elements."""
    path = Path(source).resolve().parent / "robot.yaml" if Path(source).is_file() else None
    if path is None or not path.is_file():
        return None
    import yaml

    try:
        data = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ModelError(f"cannot read it as YAML{where}: {problem}", str(path)) from None
    if not isinstance(data, dict):
        raise ModelError("expected a mapping with closed_loop, type and name_mot", str(path))
    loops = data.get("closed_loop") or []
    types = data.get("type") or ["3d"] * len(loops)
    if len(types) != len(loops):
        raise ModelError(f"'type' has {len(types)} entries for {len(loops)} closed_loop pairs", str(path))
    declared = _declared_pairs(root)
    for k, (pair, kind) in enumerate(zip(loops, types), start=1):
        if not (isinstance(pair, (list, tuple)) and len(pair) == 2):
            raise ModelError(f"closed_loop entry {k} must be a pair of frame names, got {pair!r}", str(path))
        if str(kind) not in GEPETTO_TYPES:
            raise ModelError(f"type entry {k} is '{kind}'; expected '3d' or '6d'", str(path))
        if frozenset(map(str, pair)) in declared:
            continue
        _add(
            root,
            "closure",
            path.name,
            name=f"loop{k}",
            type=GEPETTO_TYPES[str(kind)],
            frame1=str(pair[0]),
            frame2=str(pair[1]),
        )
    if data.get("name_mot") and not root.findall(f"{{{NAMESPACE}}}actuated"):
        for joint in data["name_mot"]:
            _add(root, "actuated", path.name, joint=str(joint))
    return path


def adopt(root, source: str) -> None:
    """Turn both conventions into ``pkm:`` elements of ``root`` (in place)."""
    onshape_closures(root)
    gepetto_yaml(root, source)
