"""Checks of a model's text and URDF tree before Pinocchio sees it: encoding, size, well-formed XML, one connected
tree of named links, sane joints (limits, axes), a bounded depth, and urdfdom's own messages folded in.
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import os
import re
import sys
import tempfile
import warnings

import numpy as np
import pinocchio as pin
from lxml import etree

from .errors import ModelError, NameNotFound, TopologyError
from .sources import NAMESPACE, as_utf8, decoded, describe, not_utf8

MAX_MODEL_BYTES = 64 * 2**20  # a model file larger than this is refused
MAX_TREE_DEPTH = 500  # joints from the base link to the farthest link (Pinocchio's parser recurses, and crashes
#                       on chains of a few thousand)
MIN_AXIS_NORM = 1e-9  # a joint or closure axis shorter than this is refused as zero; others are normalised

# the joints whose <limit> a design study's arguments set (:func:`zero_range_locked`)
_LOCKED_AT_ZERO: contextvars.ContextVar[frozenset[str]] = contextvars.ContextVar("locked_at_zero", default=frozenset())


@contextlib.contextmanager
def zero_range_locked(names):
    """Inside the block, the joints ``names`` with a ``<limit>`` of lower = upper = 0 (or neither given) are locked
    at 0, not unlimited: a design study's joints whose limits its design arguments set, at a design that gives them
    no range (a zero stroke), where the CAD exporters' convention (0 0: no limits) would read the design as the
    least limited of all."""
    token = _LOCKED_AT_ZERO.set(_LOCKED_AT_ZERO.get() | frozenset(names))  # (nested: the joints of both)
    try:
        yield
    finally:
        _LOCKED_AT_ZERO.reset(token)


def joint_limit_texts(root) -> dict[str, tuple[str | None, str | None]]:
    """The ``lower`` and ``upper`` attributes of each one-DOF joint's ``<limit>`` (None where not given), by joint
    name: what :func:`zero_range_locked` compares between designs."""
    out: dict[str, tuple[str | None, str | None]] = {}
    for joint in root.findall("joint"):
        if joint.get("type") in ("revolute", "prismatic"):
            limit = joint.find("limit")
            out[str(joint.get("name"))] = (None, None) if limit is None else (limit.get("lower"), limit.get("upper"))
    return out


def limit_values(texts: tuple[str | None, str | None]) -> tuple:
    """A ``<limit>``'s lower and upper as numbers where they read as one (``0.4`` and ``0.40`` are the same)."""
    out: list = []
    for text in texts:
        try:
            out.append(float(text) if text is not None else None)
        except ValueError:
            out.append(text)
    return tuple(out)


NO_RANGE = ((0.0, 0.0), (None, None), (0.0, None), (None, 0.0))  # limit_values of a <limit> that gives no range


def zero_ranges_set_by(source: str, text: str) -> tuple[str, ...]:
    """The joints of ``text`` (a xacro model ``source`` expanded with arguments) whose ``<limit>`` gives no range
    (lower = upper = 0) where the expansion with the file's default arguments gives them another: a zero range the
    arguments set (a zero stroke), locked at 0 (:func:`zero_range_locked`), as a design study of that argument
    locks it.  None where the defaults do not expand (an argument without a default)."""
    from lxml import etree

    from .xacro_models import expand

    try:
        given = joint_limit_texts(etree.fromstring(text.encode("utf-8")))
        defaults = joint_limit_texts(etree.fromstring(expand(source, {}).encode("utf-8")))
    except Exception:  # (the defaults do not expand or parse: nothing to compare with)
        return ()
    return tuple(
        name
        for name, limits in given.items()
        if limit_values(limits) in NO_RANGE and name in defaults and limit_values(defaults[name]) not in NO_RANGE
    )


def _lock(limit, value: float) -> None:
    """Give a ``<limit>`` of lower = upper = ``value`` the least range Pinocchio's limits hold (the solver reads a
    joint whose limits are equal as unlimited; its tests widen the limits by 1e-9 against round-off anyway)."""
    value = float(value) + 0.0  # (-0.0, as ${-stroke} gives at a zero stroke, is 0)
    upper = value + abs(value) * 1e-15 if value != 0.0 else 1e-300
    limit.set("lower", repr(float(value)))
    limit.set("upper", repr(float(upper)))


def _text_of(xml, source: str) -> str:
    """The model text: ``str``, or UTF-8 ``bytes``; at most :data:`MAX_MODEL_BYTES`."""
    if isinstance(xml, (bytes, bytearray)):
        data = bytes(xml)
        try:
            xml = decoded(data)
        except UnicodeDecodeError as exc:
            raise ModelError(not_utf8(data, exc), source) from None
    if not isinstance(xml, str):
        raise ModelError(f"a model is URDF text, not {type(xml).__name__}", source)
    xml = as_utf8(xml)  # (text: whatever its declaration says, it is parsed from its UTF-8 bytes)
    if len(xml) > MAX_MODEL_BYTES:
        raise ModelError(f"the model is larger than {MAX_MODEL_BYTES / 2**20:g} MiB, the limit for a model", source)
    return xml


def _parse_xml(xml: str, source: str):
    """The ``<robot>`` element of the text, without comments and processing instructions (``<?foo bar?>``, which
    Pinocchio's URDF parser refuses inside ``<robot>``); :func:`_urdf_text` keeps the elements on their lines."""
    parser = etree.XMLParser(resolve_entities=False, no_network=True, remove_comments=True, remove_pis=True)
    try:
        root = etree.fromstring(xml.encode("utf-8"), parser)
    except UnicodeEncodeError as exc:
        raise ModelError(f"not valid text: {exc.reason} at character {exc.start}", source) from None
    except (etree.LxmlError, ValueError, LookupError) as exc:  # LookupError: an unknown declared encoding
        raise ModelError(f"not well-formed XML: {exc}", source) from None
    if root is None:
        raise ModelError("not well-formed XML: no root element", source)
    if etree.QName(root).localname != "robot":
        raise ModelError("the root element must be <robot>", source, describe(root))
    return root


def _urdf_text(root) -> str:
    """The tree as URDF text for Pinocchio, with every element read from the file on its line in the file.

    Serialising writes each start tag on one line and leaves out what the tree does not hold (what comes before
    ``<robot>``, comments, processing instructions), so the line numbers of Pinocchio's parser (TinyXML) would not
    be the file's: newlines are added to the whitespace before each element that would come too early (that of
    the element's ``sourceline``, as in the messages naming elements; elements added to the tree, or without
    lines, are left where they fall).  The tree itself is left unchanged.
    """
    text = etree.tostring(root, encoding="unicode")
    if not root.sourceline:  # (the text of a tree made from another file: no lines to keep)
        return text
    # the common case, checked at C speed: serialising only loses lines (it adds some only for a newline written
    # as a character reference in text), so when the last element is on its line, so is every element
    last = root  # (the last element in document order)
    while (child := next((c for c in reversed(last) if isinstance(c.tag, str)), None)) is not None:
        last = child
    after = etree.tostring(last, encoding="unicode", with_tail=False).count("\n")
    after += sum((el.tail or "").count("\n") for el in (last, *last.iterancestors()) if el is not root)
    if last.sourceline and root.sourceline + text.count("\n") - after == last.sourceline:
        return "\n" * (root.sourceline - 1) + text
    changed: list[tuple[object, str, str | None]] = []
    line, prefix = 1, 0

    def pad(slot: tuple[object, str] | None, count: int) -> bool:
        nonlocal prefix
        if slot is None:  # before the root element
            prefix += count
            return True
        node, attr = slot
        old = getattr(node, attr)
        if old is not None and old.strip():  # text that is not layout: left as it is
            return False
        changed.append((node, attr, old))
        setattr(node, attr, "\n" * count + (old or ""))
        return True

    def visit(el, before: tuple[object, str] | None) -> None:
        nonlocal line
        target = el.sourceline  # (lxml: the line that ends a start tag, a comment, a PI)
        if target and not isinstance(el.tag, str):  # a comment or a PI left in the tree: the line it starts on
            target -= (el.text or "").count("\n")
        if target and target > line and pad(before, target - line):
            line = target
        line += (el.text or "").count("\n")  # (an element's text, or a comment's, a PI's, an entity's)
        if not isinstance(el.tag, str):
            return
        slot = (el, "text")
        for child in el:
            visit(child, slot)
            line += (child.tail or "").count("\n")
            slot = (child, "tail")

    try:
        visit(root, None)
        return "\n" * prefix + etree.tostring(root, encoding="unicode")
    finally:
        for node, attr, old in reversed(changed):
            setattr(node, attr, old)


def _pinocchio_model(xml: str, source: str) -> pin.Model:
    """Pinocchio's model of the URDF; what its URDF parser (urdfdom) prints on stderr is folded into the error."""
    failure: Exception | None = None
    with _captured_stderr() as said:
        try:
            model = pin.buildModelFromXML(xml)
        except Exception as exc:  # pinocchio raises RuntimeError/ValueError with its own text
            failure = exc
    errors, others = _parser_messages(said.text)
    if failure is not None:
        why = (
            f"not a valid URDF: the URDF parser says: {errors}"
            if errors
            else f"Pinocchio could not build the model: {failure}"
        )
        raise ModelError(why, source) from None
    if errors or others:  # the model was built all the same (e.g. a visual element was skipped): kept, said once
        warnings.warn(f"{source}: the URDF parser says: {'; '.join(m for m in (errors, others) if m)}", stacklevel=3)
    return model


class _Captured:
    text = ""


@contextlib.contextmanager
def _captured_stderr():
    """Capture what C and C++ code writes to file descriptor 2 (``said.text`` after the block)."""
    said = _Captured()
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError, AttributeError):  # no usable stderr: nothing to capture
        yield said
        return
    with tempfile.TemporaryFile() as log:
        os.dup2(log.fileno(), 2)
        try:
            yield said
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            log.seek(0)
            said.text = log.read(1 << 16).decode("utf-8", "replace")


def _parser_messages(text: str) -> tuple[str, str]:
    """The errors and the other messages of urdfdom's console output, each as one line (source lines dropped)."""
    errors: list[str] = []
    others: list[str] = []
    for line in re.sub(r"\x1b\[[0-9;]*m", "", text).splitlines():
        line = line.strip()
        if not line or re.match(r"^at line \d+ in ", line):
            continue
        kind, sep, message = line.partition(":")
        target = errors if sep and kind.strip().lower() == "error" else others
        message = " ".join((message if sep and kind.strip().lower() in ("error", "warning", "info") else line).split())
        if message and message not in target:
            target.append(message)
    return "; ".join(errors)[:1000], "; ".join(others)[:1000]


def _looks_like_pkm(namespace: str, prefix: str | None) -> bool:
    """Whether a namespace other than the ``pkm:`` one was meant to be it: bound to the prefix ``pkm``, starting
    with ``urn:pkm``, or one or two characters off it."""
    import difflib

    text = namespace.strip().lower()
    return (
        prefix == "pkm" or text.startswith("urn:pkm") or difflib.SequenceMatcher(None, text, NAMESPACE).ratio() >= 0.85
    )


def _check_namespaces(root, source: str) -> None:
    """Refuse elements and attributes in a namespace that looks like the ``pkm:`` one but is not (``urn:pkm-dhj:2``,
    a typo): the loader would ignore every one of them and complain of a missing ``<pkm:platform>`` instead."""

    def spaces(el) -> set[str]:  # the namespaces of an element and of its attributes
        names = [el.tag, *(a for a in el.attrib if a.startswith("{"))]
        return {etree.QName(n).namespace for n in names if n.startswith("{")}

    for el in root.iter():
        if not isinstance(el.tag, str) or not (el.tag.startswith("{") or any(a[0] == "{" for a in el.attrib)):
            continue  # (a processing instruction, or nothing qualified: the common case, checked fast)
        prefixes = {uri: prefix for prefix, uri in el.nsmap.items()}
        names = [el.tag, *(a for a in el.attrib if a.startswith("{"))]
        for name in names:
            namespace, local = etree.QName(name).namespace, etree.QName(name).localname
            prefix = el.prefix if name is el.tag else prefixes.get(namespace)
            if namespace is None or namespace == NAMESPACE or not _looks_like_pkm(namespace, prefix):
                continue
            count = sum(1 for e in root.iter() if isinstance(e.tag, str) and namespace in spaces(e))
            written = f"{prefix}:{local}" if prefix else f"{{{namespace}}}{local}"
            what = "the element is" if name is el.tag else f"attribute '{written}' is"
            others = f", and {count - 1} more elements," if count > 1 else ""
            where = describe(el).replace("<", f"<{prefix}:", 1) if name is el.tag and prefix else describe(el)
            raise ModelError(
                f"{what} in the namespace '{namespace}', not the pkm: namespace '{NAMESPACE}': it{others} would be "
                f'ignored; declare xmlns:{prefix or "pkm"}="{NAMESPACE}"',
                source,
                where,
            )


def _check_tree(root, source: str) -> None:
    """Names exist, every link has at most one parent, one tree of bounded depth (Pinocchio does not check);
    no element in a namespace mistaken for the ``pkm:`` one (:func:`_check_namespaces`)."""
    _check_namespaces(root, source)
    for el in root.findall("link"):
        if not (el.get("name") or "").strip():
            raise ModelError("a <link> has no name (attribute name=...)", source, describe(el))
    for el in root.findall("joint"):
        if not (el.get("name") or "").strip():
            raise ModelError("a <joint> has no name (attribute name=...)", source, describe(el))
    links = [el.get("name") for el in root.findall("link")]
    link_set = set(links)
    seen = set()
    for name, el in zip(links, root.findall("link")):
        if name in seen:
            raise TopologyError(f"link '{name}' is defined twice", source, describe(el))
        seen.add(name)
    joints_seen: set[str] = set()
    for el in root.findall("joint"):
        if el.get("name") in joints_seen:
            raise TopologyError(f"joint '{el.get('name')}' is defined twice", source, describe(el))
        joints_seen.add(el.get("name"))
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
    depth = {roots[0]: 0}
    todo = [roots[0]]
    while todo:
        link = todo.pop()
        for child in children.get(link, []):
            if child not in depth:
                depth[child] = depth[link] + 1
                if depth[child] > MAX_TREE_DEPTH:
                    raise TopologyError(
                        f"the tree is more than {MAX_TREE_DEPTH} joints deep (at link '{child}'); the limit is "
                        f"{MAX_TREE_DEPTH} joints from the base link to any link",
                        source,
                    )
                todo.append(child)
    reached = set(depth)
    detached = [name for name in links if name not in reached]
    if detached:
        raise TopologyError(
            f"links {detached} are not connected to the base link '{roots[0]}' (their joints form a cycle "
            "of their own); a URDF must be one tree",
            source,
        )


def _numbers(text: str | None) -> list[float] | None:
    """The numbers of an attribute such as ``xyz="0 0 1"``, or None when it is missing or unreadable."""
    if text is None:
        return None
    try:
        return [float(t) for t in text.split()]
    except ValueError:
        return None  # the URDF parser reports it, with its own words


def _check_joints(root, source: str) -> None:
    """What Pinocchio accepts but would compute wrongly: zero or non-finite axes, reversed limits.

    Mimic joints are checked once the platform is known (``model._Builder.check_mimic_joints``).  A joint whose
    ``<limit>`` has equal nonzero lower and upper is locked at that value.  Warns of joints whose ``<limit>`` gives no
    range at all (lower = upper = 0, or neither given: urdfdom reads [0, 0], as some CAD exports write it for a
    joint without limits), which are treated as unlimited, unless they are among the joints
    :func:`zero_range_locked` locks (a design study's, whose limits a design argument set to 0): locked at 0."""
    no_range = []
    locked = _LOCKED_AT_ZERO.get()
    for joint in root.findall("joint"):
        name, kind = joint.get("name"), joint.get("type")
        where = describe(joint)
        if kind not in ("revolute", "continuous", "prismatic"):
            continue
        axis_el = joint.find("axis")
        axis = _numbers(axis_el.get("xyz")) if axis_el is not None else None
        if axis is not None and len(axis) == 3:
            norm = float(np.linalg.norm(axis)) if np.all(np.isfinite(axis)) else math.nan
            if not norm >= MIN_AXIS_NORM:
                raise ModelError(
                    f"joint '{name}' has the axis xyz='{axis_el.get('xyz')}': an axis must be a non-zero 3-vector of "
                    "finite numbers (it is normalised)",
                    source,
                    where,
                )
        limit = joint.find("limit")
        if limit is not None and kind != "continuous":
            lower, upper = _numbers(limit.get("lower")), _numbers(limit.get("upper"))
            if lower and upper and len(lower) == len(upper) == 1 and lower[0] > upper[0]:
                raise ModelError(
                    f"joint '{name}' has reversed limits: lower {lower[0]:g} is above upper {upper[0]:g} (swap them)",
                    source,
                    where,
                )
            low, high = (lower or [0.0])[0], (upper or [0.0])[0]
            one_each = all(v is None or len(v) == 1 for v in (lower, upper))  # (else urdfdom says what is wrong)
            if low == high and one_each and math.isfinite(low) and (low != 0.0 or name in locked):  # locked there
                _lock(limit, low)
            elif low == high:
                no_range.append(name)
    if no_range:
        warnings.warn(
            f"{source}: joints {no_range} have a <limit> without a range (lower = upper = 0, or not given: read as "
            "0, as CAD exports write it for a joint without limits): they are treated as unlimited; give lower and "
            "upper to limit them (equal nonzero ones lock the joint)",
            stacklevel=4,
        )
