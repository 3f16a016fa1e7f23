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
            f"cannot read '{text}' as a number with an optional unit "
            f"({', '.join(sorted(u for u in _FACTORS if u))})"
        )
    return float(match.group(1)) * _FACTORS[match.group(2)]


def unit_of(text: str) -> str:
    """The unit suffix of ``text`` ('' when none)."""
    match = _QUANTITY.match(text)
    return "" if match is None else match.group(2)
