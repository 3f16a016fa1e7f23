"""Grid axes of a workspace sweep: parsing ``NAME=START:STOP:COUNT`` and checking them against a mechanism."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .errors import CoordinateError, did_you_mean
from .units import coordinate_kind, parse_kind, parse_quantity, unit_of, value_problem

if TYPE_CHECKING:
    from .mechanism import Mechanism

MAX_AXIS_VALUES = 1_000_000  # values on one grid axis (the whole grid is bounded by the sweep's memory estimate)


@dataclass(frozen=True)
class Axis:
    """One grid axis: a task coordinate name and its values [m or rad].

    ``values`` may be any one-dimensional sequence of real numbers (a list, a
    tuple, a numpy array of ints or floats); it is kept as a float array.

    Raises:
        CoordinateError: naming the axis, for values that are not real numbers
            (complex, bool, text, objects) or not one-dimensional.
    """

    name: str
    values: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "values", _real_values(self.name, self.values))


def _real_values(name: str, values) -> np.ndarray:
    """``values`` as a 1-D float array, refusing what is not a sequence of real numbers (see :class:`Axis`)."""
    what = f"grid axis '{name}'"
    if isinstance(values, (str, bytes)):
        raise CoordinateError(
            f"{what}: values must be real numbers [m or rad], got the text {values!r} "
            f"(parse_axis reads text such as '{name}=START:STOP:COUNT')"
        )
    try:
        array = np.asarray(values)
    except (ValueError, TypeError):  # (ragged nested lists)
        raise CoordinateError(f"{what}: values must be a one-dimensional sequence of real numbers [m or rad]") from None
    kind = array.dtype.kind
    scalars = np.asarray(values, dtype=object).ravel() if not isinstance(values, np.ndarray) else ()
    if kind == "b" or any(isinstance(v, (bool, np.bool_)) for v in scalars):
        raise CoordinateError(f"{what}: values must be real numbers [m or rad], not booleans (True/False)")
    if kind == "c":
        raise CoordinateError(f"{what}: values must be real numbers [m or rad], not complex numbers")
    if kind not in "iuf":
        got = {"U": "text", "S": "bytes", "O": "Python objects"}.get(kind, f"values of type {array.dtype}")
        example = f" such as {str(array.ravel()[0])!r}" if array.size else ""
        raise CoordinateError(f"{what}: values must be real numbers [m or rad], got {got}{example}")
    if array.ndim != 1:
        shape = "a single number" if array.ndim == 0 else f"an array of shape {array.shape}"
        raise CoordinateError(f"{what}: values must be a one-dimensional sequence, got {shape}")
    return np.array(array, dtype=float)


def parse_axis(text: str) -> Axis:
    """``"z=536.4mm:736.4mm:21"`` (START:STOP:COUNT, inclusive) or ``"psi=0,90deg,180deg"``.

    Values are SI unless they carry a unit; a bare ``0`` takes the unit of the
    others (``theta=0:40deg:41``).  Units must suit the coordinate: lengths for
    x, y, z, angles for the others.
    """
    if "=" not in text:
        raise CoordinateError(f"grid '{text}' must look like NAME=START:STOP:COUNT, e.g. z=536.4mm:736.4mm:21")
    name, spec = text.split("=", 1)
    name = name.strip()
    known = coordinate_names()
    if name not in known:
        guess = did_you_mean(name, known, cutoff=0.5)
        what = f"unknown coordinate '{name}'" if name else "no coordinate name"
        raise CoordinateError(f"grid '{text}': {what}; {guess}task coordinates are among {' '.join(known)}")
    try:
        if ":" in spec:
            parts = spec.split(":")
            if len(parts) != 3:
                raise ValueError("expected START:STOP:COUNT")
            start, stop = _values(name, parts[:2])
            try:
                count = int(parts[2])
            except ValueError:
                raise ValueError(f"COUNT must be a whole number, got '{parts[2]}'") from None
            if count < 1:
                raise ValueError("COUNT must be at least 1")
            if count > MAX_AXIS_VALUES:
                raise ValueError(f"COUNT {count} is more than {MAX_AXIS_VALUES:,} values on one axis")
            values = range_values(start, stop, count, f"{name}={parts[0].strip()}")
        else:
            items = spec.split(",")
            if len(items) > MAX_AXIS_VALUES:
                raise ValueError(f"{len(items)} values are more than {MAX_AXIS_VALUES:,} on one axis")
            values = np.array(_values(name, items))
            check_listed(items, values)
    except ValueError as exc:
        raise CoordinateError(f"grid '{text}': {exc}") from None
    return Axis(name, values)


def range_values(start: float, stop: float, count: int, one: str) -> np.ndarray:
    """START:STOP:COUNT as ``count`` distinct values, START and STOP included (a zero but for rounding made
    zero); ``one``: how one value is written (``z=0.6``), for the messages.

    Raises:
        ValueError: COUNT 1 with STOP other than START (STOP would be dropped), START = STOP with COUNT above 1,
            or START and STOP too close for COUNT distinct values.
    """
    if count == 1 and start != stop:
        raise ValueError(f"COUNT 1 gives START alone and drops STOP; one value: write {one}, a range: COUNT 2 or more")
    if count > 1 and start == stop:
        raise ValueError(f"START and STOP are equal: {count} duplicate values; one value: write {one}")
    values = np.linspace(start, stop, count)
    # a value that is zero but for linspace's rounding (-1.1e-16 at the middle of -0.9:0.9:7) is zero
    values[np.abs(values) <= 1e-14 * max(abs(start), abs(stop))] = 0.0
    if np.unique(values).size < count:
        raise ValueError(f"duplicate values: START and STOP are too close for {count} distinct values")
    return values


def check_listed(items: list[str], values: np.ndarray) -> None:
    """Refuse (ValueError) a list of values with equal ones, naming them (``0 is given 3 times``)."""
    if np.unique(values).size < values.size:
        raise ValueError(f"duplicate values ({_repeated(items, values)}); list each value once")


def _repeated(items: list[str], values: np.ndarray) -> str:
    """The items of equal values, e.g. ``0 is given 3 times; 0deg and 0 are equal``."""
    out = []
    for v in dict.fromkeys(values.tolist()):
        texts = [t.strip() for t, w in zip(items, values) if w == v]
        if len(texts) > 1:
            same = len(set(texts)) == 1
            out.append(f"{texts[0]} is given {len(texts)} times" if same else f"{' and '.join(texts)} are equal")
    return "; ".join(out)


def _values(name: str, items: list[str]) -> list[float]:
    """Values of one axis; a bare zero takes the unit written on the other items."""
    units = {unit_of(t) for t in items} - {""}
    if len(units) > 1:
        raise ValueError(f"mixed units {sorted(units)}")
    unit = units.pop() if units else ""
    out = []
    for t in items:
        if unit and unit_of(t) == "":
            if parse_quantity(t) != 0.0:
                raise ValueError(f"'{t}' has no unit while the other values are in {unit}: write {t}{unit}")
            t = t + unit
        out.append(parse_kind(t, coordinate_kind(name), name))
    return out


def check_axes(mech: Mechanism, axes: list[Axis]) -> None:
    """One axis per task coordinate, each of finite values within the model's scale.

    Raises:
        CoordinateError: naming the axis, the value and the model file (lengths
            beyond :data:`~pkm_dhj.units.LENGTH_LIMIT` times ``mech.length_scale``,
            angles beyond :data:`~pkm_dhj.units.ANGLE_LIMIT_TURNS` turns; grid values
            label the sweep, so angles are not reduced modulo a turn).
    """
    names = [a.name for a in axes]
    for a in axes:
        if a.values.ndim != 1 or a.values.size == 0 or not np.all(np.isfinite(a.values)):
            raise CoordinateError(f"{mech.source}: grid axis '{a.name}' needs at least one value, all finite")
        if a.values.size > MAX_AXIS_VALUES:
            raise CoordinateError(f"{mech.source}: grid axis '{a.name}' has more than {MAX_AXIS_VALUES:,} values")
        unique, counts = np.unique(a.values, return_counts=True)
        if unique.size < a.values.size:
            repeated = ", ".join(f"{v:.6g}" for v in unique[counts > 1][:5])
            raise CoordinateError(
                f"{mech.source}: grid axis '{a.name}' has duplicate values ({repeated}); "
                "each value labels one slice of the grid: give each once"
            )
        if a.name in mech.task:
            kind = coordinate_kind(a.name)
            worst = float(a.values[np.argmax(np.abs(a.values))])
            problem = value_problem(worst, kind, mech.length_scale)
            if problem is not None:
                raise CoordinateError(f"{mech.source}: grid axis {a.name}: {problem}")
    if sorted(names) != sorted(mech.task):
        twice = sorted({n for n in names if names.count(n) > 1})
        problems = (
            [f"missing {' '.join(n for n in mech.task if n not in names)}"] if set(mech.task) - set(names) else []
        )
        problems += [f"not task coordinates: {' '.join(n for n in names if n not in mech.task)}"] * bool(
            set(names) - set(mech.task)
        )
        problems += [f"given twice: {' '.join(twice)}"] * bool(twice)
        raise CoordinateError(
            f"{mech.label}: a sweep grid needs one axis for each task coordinate ({' '.join(mech.task)}); "
            f"got {' '.join(names) or 'none'}: {'; '.join(problems)}"
        )


def coordinate_names() -> tuple[str, ...]:
    """Every name a task coordinate can have: x y z and the angles of each orientation convention."""
    from .rotations import ORIENTATIONS

    angles = [a for names in ORIENTATIONS.values() for a in names]
    return ("x", "y", "z", *dict.fromkeys(angles))


__all__ = ["Axis", "parse_axis", "check_axes"]
