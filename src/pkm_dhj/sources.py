"""Where a model comes from: the ``pkm:`` XML namespace, load options that stand in for its elements, package URIs."""

from __future__ import annotations

import contextlib
import re
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from .errors import ModelError

NAMESPACE = "urn:pkm-dhj:1"


def tag(name: str) -> str:
    """The qualified name of a ``pkm:`` element."""
    return f"{{{NAMESPACE}}}{name}"


# the ``pkm:`` elements and their attributes (the loader marks the elements it writes with ``from``, after the check)
ATTRIBUTES: dict[str, tuple[str, ...]] = {
    "closure": ("name", "type", "frame1", "frame2", "axis", "axis2", "placement"),
    "actuated": ("joint",),
    "platform": ("link", "reference"),
    "task": ("coordinates", "orientation"),
    "jacobian": ("method", "motion", "rows", "radius", "angles", "independent"),
    "reference": ("joint", "value"),
}
# closure attributes that mean something for some closure types only
CLOSURE_AXES = {"axis": ("revolute", "universal", "cylindrical", "prismatic", "planar"), "axis2": ("universal",)}


def check_vocabulary(root, source: str) -> None:
    """Refuse ``pkm:`` elements and attributes the format does not have (a misspelt one would be ignored), also
    ``pkm:``-qualified attributes, ``pkm:`` elements that are not children of ``<robot>`` or that hold elements
    (they would not be read); warn of a closure axis that its type does not use.  Raises ModelError naming the
    file, the element and the nearest known name."""
    import warnings

    from .closure import CLOSURE_TYPES
    from .errors import did_you_mean

    def nearest(word: str, known) -> str:
        return did_you_mean(word, known, cutoff=0.6)

    for el in root.iter(f"{{{NAMESPACE}}}*"):
        name = etree.QName(el).localname
        if name not in ATTRIBUTES:
            known = ", ".join(f"<pkm:{k}>" for k in ATTRIBUTES)
            raise ModelError(
                f"unknown element <pkm:{name}>: {nearest(name, ATTRIBUTES)}the pkm: elements are {known}",
                source,
                describe(el),
            )
        if el.getparent() is not root:
            raise ModelError(
                f"a <pkm:{name}> element must be a child of <robot>, where it is read", source, describe(el)
            )
        inner = [child for child in el if isinstance(child.tag, str)]  # (comments are no elements)
        if inner:
            held = etree.QName(inner[0]).localname
            message = f"<pkm:{name}> holds an element <{held}>: pkm: elements hold attributes only"
            raise ModelError(message, source, describe(el))
        allowed = ATTRIBUTES[name]
        for attribute in el.attrib:
            space = etree.QName(attribute).namespace
            if (space is not None and space != NAMESPACE) or (space is None and attribute in allowed):
                continue
            local = etree.QName(attribute).localname
            if space is not None and local in allowed:  # (read unqualified only)
                problem = f"attribute 'pkm:{local}' of <pkm:{name}> is read without the prefix: write {local}=..."
            else:
                shown = f"pkm:{local}" if space else local
                problem = (
                    f"unknown attribute '{shown}' of <pkm:{name}>: {nearest(local, allowed)}"
                    f"its attributes are {', '.join(allowed)}"
                )
            raise ModelError(problem, source, describe(el))
        kind = el.get("type")
        for attribute, types in CLOSURE_AXES.items():
            if name == "closure" and kind in CLOSURE_TYPES and attribute in el.attrib and kind not in types:
                warnings.warn(
                    f"{source}: {describe(el)}: attribute '{attribute}' is not used by a {kind} closure "
                    f"(only by {', '.join(types)})",
                    stacklevel=4,
                )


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
class Overrides:
    """What the caller says of a model instead of (or over) its ``pkm:`` elements.

    Attributes:
        platform: the platform link (``<pkm:platform link=...>``).
        reference: the frame O' on it (``reference=...``).
        task: the task coordinate names (``<pkm:task coordinates=...>``).
        orientation: ``"zxz"`` or ``"rpy"``.
        actuated: the actuated joints, in actuator order (``<pkm:actuated>``).
        reference_q: joint values (name, value text) of the reference configuration (``<pkm:reference>``).
        locked: joints whose ``<limit>`` of lower = upper = 0 is a zero range the xacro arguments set, locked at 0
            (:func:`pkm_dhj.urdf_checks.zero_ranges_set_by`), not the exporters' "no limits".
    """

    platform: str | None = None
    reference: str | None = None
    task: tuple[str, ...] | None = None
    orientation: str | None = None
    actuated: tuple[str, ...] | None = None
    reference_q: tuple[tuple[str, str], ...] | None = None
    locked: tuple[str, ...] | None = None

    def as_kwargs(self) -> dict:
        """The options given, as keyword arguments of :func:`load`."""
        return {k: v for k, v in self.__dict__.items() if v is not None}

    def apply(self, root) -> None:
        """Write the overrides into the parsed model as ``pkm:`` elements (replacing the file's)."""
        if self.platform is not None or self.reference is not None:
            old = root.findall(tag("platform"))
            link = self.platform or (old[0].get("link") if old else None)
            reference = self.reference or (old[0].get("reference") if old and self.platform is None else None)
            for el in old:
                root.remove(el)
            el = etree.SubElement(root, tag("platform"), link=link or "")
            if reference:
                el.set("reference", reference)
            el.set("from", "the platform options")
        if self.task is not None or self.orientation is not None:
            old = root.findall(tag("task"))
            coords = " ".join(self.task) if self.task is not None else (old[0].get("coordinates", "") if old else "")
            orientation = self.orientation or (old[0].get("orientation", "zxz") if old else "zxz")
            for el in old:
                root.remove(el)
            etree.SubElement(root, tag("task"), coordinates=coords, orientation=orientation).set(
                "from", "the task options"
            )
        if self.actuated is not None:
            for el in root.findall(tag("actuated")):
                root.remove(el)
            for name in self.actuated:
                etree.SubElement(root, tag("actuated"), joint=name).set("from", "the actuated option")
        if self.reference_q is not None:
            for el in root.findall(tag("reference")):
                root.remove(el)
            for name, value in self.reference_q:
                etree.SubElement(root, tag("reference"), joint=name, value=value).set("from", "the reference-q option")


def package_roots() -> list[Path]:
    """The folders a package ``NAME`` is looked for in (as ``ROOT/NAME``), in order: the ``share`` folders of this
    Python environment (where ``example-robot-data`` installs its robots), then those of ``ROS_PACKAGE_PATH``."""
    import os
    import site
    import sys

    roots = [Path(sys.prefix) / "share"]
    for folder in site.getsitepackages() + [site.getusersitepackages()]:
        roots += [Path(folder) / "cmeel.prefix" / "share"]
    roots += [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
    return roots


def resolve_package_uri(path: str | Path) -> Path:
    """A file path, or a ROS-style ``package://NAME/relative/path`` resolved to an installed package's file.

    Packages are looked for in the folders of :func:`package_roots`.
    """
    text = str(path)
    if not text.startswith("package://"):
        return Path(path)
    name, _, relative = text[len("package://") :].partition("/")
    roots = package_roots()
    for root in roots:
        candidate = root / name / relative
        if candidate.is_file():
            return candidate
    raise ModelError(f"package '{name}' has no file '{relative}' in {', '.join(str(r) for r in roots)}", text)


def find_package(name: str) -> Path:
    """The folder of the package ``NAME`` (xacro's ``$(find NAME)``): the first ``ROOT/NAME`` folder of
    :func:`package_roots`, as ``package://NAME/...`` is resolved.

    Raises:
        ModelError: naming the package and the folders searched (and no file: the caller names it).
    """
    if not name or name in (".", "..") or any(c in name for c in "/\\"):
        raise ModelError(f"'{name}' is not a package name (a folder name, without '/')")
    roots = package_roots()
    for root in roots:
        if (root / name).is_dir():
            return root / name
    raise ModelError(
        f"package '{name}' not found: no folder '{name}' in {', '.join(str(r) for r in roots)} "
        "(add the folder that holds it to ROS_PACKAGE_PATH)"
    )


def not_utf8(data: bytes, exc: UnicodeDecodeError) -> str:
    """``not UTF-8 text: byte 0xe9 at line 3, column 7 ...``: the problem of a failed decoding of ``data``."""
    if data[:2] in (b"\xff\xfe", b"\xfe\xff"):
        return "not UTF-8 text: the file is UTF-16 (it starts with a UTF-16 byte-order mark); save it as UTF-8"
    line = data.count(b"\n", 0, exc.start) + 1
    column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
    return (
        f"not UTF-8 text: byte 0x{data[exc.start]:02x} at line {line}, column {column} cannot be decoded "
        "(save the file as UTF-8)"
    )


# an XML declaration's encoding (its first bytes are ASCII in every encoding it can name but UTF-16/32)
XML_ENCODING = re.compile(rb"""\A(?:\xef\xbb\xbf)?\s*<\?xml\s[^>]*?encoding\s*=\s*["']([A-Za-z][A-Za-z0-9._-]*)["']""")
TEXT_ENCODING = re.compile(r"""\A(\ufeff?\s*<\?xml\s[^>]*?encoding\s*=\s*["'])([A-Za-z][A-Za-z0-9._-]*)(["'])""")


def decoded(data: bytes) -> str:
    """The text of a file's bytes: UTF-8 (a byte-order mark allowed), or the encoding its XML declaration names
    (``encoding="ISO-8859-1"``, as older CAD exporters write), the declaration then saying UTF-8 as the text is
    parsed (:func:`as_utf8`).

    Raises:
        UnicodeDecodeError: neither decodes it (that of UTF-8).
    """
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as not_utf8_error:
        codec = _declared_codec(data)
        if codec is not None:
            with contextlib.suppress(UnicodeDecodeError):
                return as_utf8(data.decode(codec))
        raise not_utf8_error from None


def _declared_codec(data: bytes) -> str | None:
    """The codec an XML declaration at the start of ``data`` names, where Python knows it and it is not a UTF
    (UTF-8 failed already; UTF-16 and 32 declarations are not ASCII bytes); else None."""
    import codecs

    match = XML_ENCODING.match(data[:1024])
    try:
        codec = codecs.lookup(match.group(1).decode("ascii")).name if match else None
    except LookupError:
        return None
    return None if codec is None or codec.startswith("utf") else codec


def as_utf8(text: str) -> str:
    """``text`` with its XML declaration's encoding, if any, saying UTF-8 (the text is parsed from its UTF-8
    bytes: a declared ISO-8859-1 would decode them again wrongly)."""
    return TEXT_ENCODING.sub(lambda m: m.group(1) + "UTF-8" + m.group(3), text, count=1)


def read_limited(path: Path, limit: int, error=ModelError) -> str:
    """The text of a file of at most ``limit`` bytes: UTF-8 (a byte-order mark allowed), or XML in the encoding
    its declaration names (:func:`decoded`).

    Raises:
        error: naming the file: unreadable, too large, or not UTF-8.
    """
    try:
        with open(path, "rb") as handle:
            data = handle.read(limit + 1)
    except OSError as exc:
        raise error(f"cannot read the file ({exc.strerror})", str(path)) from None
    if len(data) > limit:
        raise error(f"the file is larger than {limit / 2**20:g} MiB, the limit for this kind of file", str(path))
    try:
        return decoded(data)
    except UnicodeDecodeError as exc:
        raise error(not_utf8(data, exc), str(path)) from None


def joint_values_of(value) -> tuple[tuple[str, str], ...] | None:
    """Joint values given as a mapping, (name, value) pairs or text ``"j1=10deg,j2=0.1"`` -> ((name, text), ...)."""
    from .units import parse_assignments

    if value is None:
        return None
    if isinstance(value, str):
        return tuple(parse_assignments(value, "reference joint value").items())
    pairs = value.items() if hasattr(value, "items") else value
    return tuple((str(name), str(v)) for name, v in pairs)


def names_of(value) -> tuple[str, ...] | None:
    if value is None:
        return None
    if isinstance(value, str):
        value = value.replace(",", " ").split()
    return tuple(str(v) for v in value)


__all__ = [
    "NAMESPACE",
    "describe",
    "Overrides",
    "package_roots",
    "resolve_package_uri",
    "find_package",
    "names_of",
    "not_utf8",
    "read_limited",
]
