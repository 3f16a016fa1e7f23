"""Parametric models: URDF written with xacro (ROS's macro language), expanded with design arguments.

``pkm:`` elements pass through xacro untouched.  A model ``robot.urdf.xacro``
declares its arguments with ``<xacro:arg name="a" default="0.25"/>``; they are
given as numbers [SI] or as texts with a unit (``"250mm"``, ``"30deg"``).
Arguments the file does not declare are refused by name, so a typing error
never silently leaves a default in place.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from .errors import ModelError

XACRO_NS = "http://www.ros.org/wiki/xacro"


def is_xacro(path: str | Path) -> bool:
    """Whether a model file is a xacro file (``*.xacro``)."""
    return str(path).endswith(".xacro")


def declared_arguments(path: str | Path) -> dict[str, str | None]:
    """The ``<xacro:arg>`` declarations of a file: name -> default text (None without a default)."""
    from lxml import etree

    parser = etree.XMLParser(resolve_entities=False, no_network=True)
    try:
        root = etree.parse(str(path), parser).getroot()
    except (OSError, etree.XMLSyntaxError) as exc:
        raise ModelError(f"cannot read the xacro file: {exc}", str(path)) from None
    return {el.get("name"): el.get("default") for el in root.iter(f"{{{XACRO_NS}}}arg") if el.get("name")}


def argument_text(name: str, value: float | str) -> str:
    """An argument as the text xacro substitutes: SI numbers, unit suffixes converted (``250mm`` -> ``0.25``)."""
    if isinstance(value, bool):
        raise ModelError(f"xacro argument {name}={value!r} must be a number or a quantity with a unit")
    if isinstance(value, int | float):
        return repr(float(value))
    from .units import parse_quantity

    try:
        return repr(float(parse_quantity(str(value))))
    except ValueError:
        return str(value)  # a text argument (a name, a flag): passed as it is


def expand(path: str | Path, args: Mapping[str, float | str] | None = None) -> str:
    """The URDF text of a xacro file with the given arguments.

    Raises:
        ModelError: an argument the file does not declare, or a xacro error (naming the file).
    """
    args = dict(args or {})
    declared = declared_arguments(path)
    unknown = sorted(set(args) - set(declared))
    if unknown:
        listing = ", ".join(f"{k} (default {v})" for k, v in declared.items()) or "none"
        raise ModelError(f"xacro arguments {unknown} are not declared; the file declares: {listing}", str(path))
    try:
        import xacro
    except ImportError as exc:  # pragma: no cover - xacro is a dependency
        raise ModelError("reading .xacro models needs the 'xacro' package (pip install xacro)", str(path)) from exc
    mappings = {k: argument_text(k, v) for k, v in args.items()}
    try:
        doc = xacro.process_file(str(path), mappings=mappings)
    except Exception as exc:  # xacro raises XacroException, NameError, ValueError... with its own text
        raise ModelError(f"xacro could not expand the file: {exc}", str(path)) from None
    return doc.toprettyxml(indent="  ")


__all__ = ["is_xacro", "declared_arguments", "expand", "argument_text"]
