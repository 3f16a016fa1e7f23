"""Quantities with unit suffixes: ``636.4mm``, ``20deg``, ``0.5`` (SI).

URDF and every internal array are in metres and radians.  User input may carry
the suffixes ``mm``, ``cm``, ``m``, ``deg`` and ``rad``.
"""

from __future__ import annotations

import math
import re

import numpy as np

_FACTORS = {"": 1.0, "m": 1.0, "mm": 1e-3, "cm": 1e-2, "rad": 1.0, "deg": math.pi / 180.0}
_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-z]*)\s*$")

ANGLE_UNITS = {"deg", "rad"}
LENGTH_UNITS = {"m", "mm", "cm"}

TURN = 2.0 * math.pi
LENGTH_LIMIT = 1e5  # lengths (task positions, prismatic actuators, p, radius) up to this many model sizes
ANGLE_LIMIT_TURNS = 100  # angles up to this many turns; beyond, a value means nothing (and would not end)
ANGLE_LIMIT = ANGLE_LIMIT_TURNS * TURN  # [rad]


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
    """``["z=636.4mm", ...]`` (or one string of them) -> {"z": "636.4mm", ...}.

    Raises:
        CoordinateError: an item is not NAME=VALUE, or a name is given twice.
    """
    from .errors import CoordinateError

    if isinstance(items, str):
        items = items.replace(",", " ").split()
    out: dict[str, str] = {}
    for item in items or ():
        name, sep, value = str(item).partition("=")
        if not sep:
            raise CoordinateError(f"{what} '{item}' must look like NAME=VALUE, e.g. z=636.4mm or theta=20deg")
        name = name.strip()
        if name in out:
            raise CoordinateError(f"{what} {name} is given twice ({name}={out[name]} and {name}={value.strip()})")
        out[name] = value.strip()
    return out


def value_problem(value: float, kind: str, length_scale: float) -> str | None:
    """Why a value is refused (not finite, or far outside the model's scale), or None when it is acceptable.

    ``kind`` is ``"length"`` [m] (limit: :data:`LENGTH_LIMIT` times ``length_scale``,
    the model size) or ``"angle"`` [rad] (limit: :data:`ANGLE_LIMIT_TURNS` turns).
    """
    if not math.isfinite(value):
        return f"{value} is not a finite number"
    if kind == "length":
        limit = LENGTH_LIMIT * length_scale
        if abs(value) > limit:
            return (
                f"{value:.6g} m is far outside the model: lengths are limited to {LENGTH_LIMIT:g} times the "
                f"model size ({length_scale:.4g} m), i.e. to +-{limit:.4g} m"
            )
    elif abs(value) > ANGLE_LIMIT:
        return f"{value:.6g} rad is more than {ANGLE_LIMIT_TURNS} turns: angles are limited to +-{ANGLE_LIMIT:.6g} rad"
    return None


def reduce_angle(value: float) -> float:
    """An angle beyond a full turn, reduced modulo a turn to [-180 deg, 180 deg] (370 deg -> 10 deg, 710 deg -> -10
    deg); an angle within a turn is left as it is (200 deg stays 200 deg)."""
    return math.remainder(value, TURN) if abs(value) > TURN else value


def reduce_angles(values: np.ndarray, beyond_turns: float = 1.0) -> np.ndarray:
    """:func:`reduce_angle` of an array (a copy): the angles beyond ``beyond_turns`` turns (a full one) reduced
    modulo a turn."""
    out = np.array(values, dtype=float)
    beyond = np.flatnonzero(np.abs(out) > beyond_turns * TURN)
    flat = out.reshape(-1)
    flat[beyond] = [math.remainder(float(v), TURN) for v in flat[beyond]]  # (reduce_angle's own rounding)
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
        except (TypeError, ValueError) as exc:
            raise CoordinateError(f"{name}: {exc}" if isinstance(exc, TypeError) else str(exc)) from None
    return out
