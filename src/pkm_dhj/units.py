"""Quantities with unit suffixes: ``636.4mm``, ``20deg``, ``0.5`` (SI).

URDF and every internal array are in metres and radians.  User input may carry
the suffixes ``mm``, ``cm``, ``m``, ``deg`` and ``rad``.
"""

from __future__ import annotations

import math
import re

_FACTORS = {"": 1.0, "m": 1.0, "mm": 1e-3, "cm": 1e-2, "rad": 1.0, "deg": math.pi / 180.0}
_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-z]*)\s*$")

ANGLE_UNITS = {"deg", "rad"}
LENGTH_UNITS = {"m", "mm", "cm"}


def parse_quantity(text: str) -> float:
    """Value in SI units (m or rad) of ``text`` such as ``"636.4mm"`` or ``"20deg"``."""
    match = _QUANTITY.match(text)
    if match is None or match.group(2) not in _FACTORS:
        raise ValueError(
            f"cannot read '{text}' as a number with an optional unit ({', '.join(sorted(u for u in _FACTORS if u))})"
        )
    return float(match.group(1)) * _FACTORS[match.group(2)]


def unit_of(text: str) -> str:
    """The unit suffix of ``text`` ('' when none)."""
    match = _QUANTITY.match(text)
    return "" if match is None else match.group(2)


def parse_kind(text: str, kind: str, what: str) -> float:
    """Value in SI of ``text``, checking that its unit suits ``kind`` ("length" or "angle").

    Raises:
        ValueError: unreadable, or a length unit on an angle (or the reverse).
    """
    unit = unit_of(text)
    wrong = ANGLE_UNITS if kind == "length" else LENGTH_UNITS
    if unit in wrong:
        expected = "a length (m, mm, cm)" if kind == "length" else "an angle (rad, deg)"
        raise ValueError(f"{what}={text}: {what} is {expected}")
    try:
        return parse_quantity(text)
    except ValueError as exc:
        raise ValueError(f"{what}: {exc}") from None


def coordinate_kind(name: str) -> str:
    """``"length"`` for the position coordinates x, y, z, ``"angle"`` for the others."""
    return "length" if name in ("x", "y", "z") else "angle"


def parse_assignments(items, what: str) -> dict[str, str]:
    """``["z=636.4mm", ...]`` (or one string of them) -> {"z": "636.4mm", ...}."""
    from .errors import CoordinateError

    if isinstance(items, str):
        items = items.replace(",", " ").split()
    out = {}
    for item in items or ():
        name, sep, value = str(item).partition("=")
        if not sep:
            raise CoordinateError(f"{what} '{item}' must look like NAME=VALUE, e.g. z=636.4mm or theta=20deg")
        out[name.strip()] = value.strip()
    return out


def parse_pose(items) -> dict[str, float]:
    """Task coordinates in SI from ``["z=636.4mm", "theta=20deg", ...]``, checking each unit's kind.

    A mapping of names to numbers (SI) or texts is accepted as well.
    """
    from .errors import CoordinateError

    texts = items if hasattr(items, "items") else parse_assignments(items, "pose value")
    out = {}
    for name, text in texts.items():
        try:
            out[name] = parse_kind(text, coordinate_kind(name), name) if isinstance(text, str) else float(text)
        except ValueError as exc:
            raise CoordinateError(str(exc)) from None
    return out
