"""What the command line reads: actuator values, lengths, pose lists (CSV), unit warnings, port and count options."""

from __future__ import annotations

import argparse
import math
import re
import sys
from typing import TYPE_CHECKING

import numpy as np

from .errors import CoordinateError, OptionError, nearest
from .units import coordinate_kind, parse_assignments, parse_kind

if TYPE_CHECKING:
    from .mechanism import Mechanism


def parse_values(mech: Mechanism, items) -> dict[str, float]:
    """Actuator values, in m for prismatic and rad for revolute actuators (a name that is no actuator is
    refused as such, before its value's unit is read against a kind it does not have)."""
    kinds = dict(zip(mech.actuator_names, mech.actuator_kinds))
    out = {}
    for name, text in parse_assignments(items, "actuator value").items():
        if name not in kinds:
            raise CoordinateError(f"{name}: not an actuator; the actuators are {' '.join(mech.actuator_names)}")
        try:
            out[name] = parse_kind(text, "length" if kinds[name] == "prismatic" else "angle", name)
        except ValueError as exc:
            raise CoordinateError(str(exc)) from None
    return out


def parse_length(text: str | None, what: str) -> float | None:
    if text is None:
        return None
    try:
        return parse_kind(text, "length", what)
    except ValueError as exc:
        raise OptionError(str(exc)) from None


MAX_CSV_FIELD = 128 * 1024  # characters in one field of a pose file (the csv module's own limit)


def read_poses(mech: Mechanism, path: str) -> np.ndarray:
    """Task poses (P, f) from a CSV file whose header names the task coordinates.

    The file is UTF-8 (a byte-order mark is allowed).  Its fields are separated by
    commas, by tabs or by semicolons: the header's separator, since task names hold
    none; in a ';'-separated file (a European spreadsheet's export) a decimal
    comma is read as a decimal point.  A value is an SI number (m, rad) or carries
    one of the units ``--pose`` takes (``636.4mm``, ``20deg``).  Values must be
    finite and within the model's scale (see
    :func:`pkm_dhj.configuration.checked_task`); angles beyond a full turn are
    reduced modulo a turn, and draw the warning a bare number on ``--pose`` draws
    when they have no unit.

    Raises:
        CoordinateError: naming the file (and the line) and the problem.
    """
    from .sources import not_utf8
    from .units import ANGLE_LIMIT, LENGTH_LIMIT, reduce_angle, value_problem

    try:
        with open(path, "rb") as handle:
            data = handle.read()
    except OSError as exc:
        raise CoordinateError(f"{path}: cannot read the pose file ({exc.strerror})") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise CoordinateError(f"{path}: {not_utf8(data, exc)}") from None
    rows = _csv_rows(path, text, ",")
    separator = ","
    if rows and len(rows[0]) == 1:  # no comma in the header: a tab- or ';'-separated file (or one of one column)
        separator = next((s for s in ("\t", ";") if s in rows[0][0]), ",")
        if separator != ",":
            rows = _csv_rows(path, text, separator)
    if not rows:
        raise CoordinateError(f"{path}: empty pose file")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in mech.task if c not in header]
    if missing:
        shown = _shown([h[:40] for h in header[:20]], separator)
        hint = ""
        if len(header) == 1 and re.search(r"\s", header[0]):
            hint = "; the header is one field: fields are separated by commas, tabs or ';', not spaces"
        else:
            hint = _header_hint(header, missing, mech.task)
        raise CoordinateError(
            f"{path}: the header must name the task coordinates {' '.join(mech.task)}; missing {' '.join(missing)} "
            f"(the header is '{shown[:200]}'){hint}"
        )
    twice = [c for c in mech.task if header.count(c) > 1]
    if twice:
        raise CoordinateError(f"{path}: the header names {' '.join(twice)} more than once")
    columns = [header.index(c) for c in mech.task]
    kinds = [coordinate_kind(c) for c in mech.task]
    ignored = [h for h in header if h not in mech.task]
    if ignored:
        import warnings

        warnings.warn(f"{path}: columns {ignored} are not task coordinates: ignored", stacklevel=2)
    out, bare, lines = [], [], []
    for number, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) > len(header) and any(field.strip() for field in row[len(header) :]):
            # (a value without a column would be dropped; empty fields after the last column are none)
            raise CoordinateError(
                f"{path}, line {number}: {len(row)} fields, more than the {len(header)} columns the header names "
                f"({_shown(header, separator)}); got {_shown(row, separator)}"
            )
        if len(row) <= max(columns):
            raise CoordinateError(
                f"{path}, line {number}: needs a value for each of {' '.join(mech.task)}, got {_shown(row, separator)}"
            )
        try:
            read = [_pose_value(row[k], name, kind, separator) for k, name, kind in zip(columns, mech.task, kinds)]
        except ValueError as exc:
            raise CoordinateError(f"{path}, line {number}: {exc}; got {_shown(row, separator)}") from None
        out.append([value for value, _ in read])
        bare.append([unitless for _, unitless in read])
        lines.append(number)
    if not out:
        raise CoordinateError(f"{path}: no pose in the file (a header only)")
    poses = np.array(out, float).reshape(-1, len(mech.task))
    for k, name in enumerate(mech.task):
        kind = kinds[k]
        limit = LENGTH_LIMIT * mech.length_scale if kind == "length" else ANGLE_LIMIT
        bad = np.flatnonzero(~(np.abs(poses[:, k]) <= limit))  # NaN too
        if bad.size:
            problem = value_problem(float(poses[bad[0], k]), kind, mech.length_scale)
            raise CoordinateError(f"{path}, line {lines[bad[0]]}: {name}: {problem} (model {mech.source})")
    unitless = np.array(bare, bool).reshape(poses.shape)
    for k, name in enumerate(mech.task):  # warnings once every value is known to be accepted
        if kinds[k] == "length":
            meant = [
                i for i in range(len(poses)) if unitless[i, k] and millimetres_meant(poses[i, k], mech.length_scale)
            ]
            if meant:
                first = float(poses[meant[0], k])
                others = len(meant) - 1
                more = f" (and {others} more value{'s' * (others != 1)} of {name} like it)" if others else ""
                print(
                    f"pkm-dhj: warning: {path}, line {lines[meant[0]]}: {name}: {first:g} has no unit and is read "
                    f"as {first:g} m, {abs(first) / mech.length_scale:,.0f} times the model's size "
                    f"({mech.length_scale:.3g} m); did you mean {first:g}mm?{more}",
                    file=sys.stderr,
                )
        if kinds[k] != "angle":
            continue
        outside = np.abs(poses[:, k]) > 2 * math.pi
        beyond = np.flatnonzero(outside & unitless[:, k])  # (with a unit, as --pose psi=400deg: no warning)
        if beyond.size:
            first = float(poses[beyond[0], k])
            more = f" ({beyond.size - 1} more values of {name} beyond a turn)" if beyond.size > 1 else ""
            print(
                f"pkm-dhj: warning: {path}, line {lines[beyond[0]]}: {name}: {first:g} has no unit and is read as "
                f"{first:g} rad (a number without a unit is SI); did you mean {first:g}deg = "
                f"{math.radians(first):.6g} rad?{more}",
                file=sys.stderr,
            )
        if outside.any():
            poses[:, k] = [reduce_angle(float(v)) for v in poses[:, k]]
    return poses


def _csv_rows(path: str, text: str, separator: str) -> list[list[str]]:
    """The rows of a pose file's text, fields separated by ``separator``."""
    import csv
    import io

    reader = csv.reader(io.StringIO(text, newline=""), delimiter=separator)
    previous = csv.field_size_limit(MAX_CSV_FIELD)
    try:
        return list(reader)
    except csv.Error as exc:
        raise CoordinateError(f"{path}, line {reader.line_num}: cannot read it as CSV ({exc})") from None
    finally:
        csv.field_size_limit(previous)


def _pose_value(field: str, name: str, kind: str, separator: str) -> tuple[float, bool]:
    """A pose file's value in SI, and whether it has no unit: a number (SI) or a number with a unit of ``kind``
    (``636.4mm``, as ``--pose`` takes); in a ';'-separated file a decimal comma stands for the point.

    Raises:
        ValueError: naming the coordinate and what is wrong.
    """
    text = field.strip()
    if not text:
        raise ValueError(f"{name}: no value (an empty field)")
    if "," in text:
        if separator != ";":
            raise ValueError(
                f"{name}: '{text}' has a decimal comma; the decimal mark is a point, except in a file separated by "
                f"';' (a European spreadsheet's export)"
            )
        if "." in text or text.count(",") > 1:
            raise ValueError(
                f"{name}: '{text}' is not a number with one decimal comma; write numbers without thousands separators"
            )
        text = text.replace(",", ".")
    try:
        return float(text), True
    except ValueError:
        pass
    try:
        return parse_kind(text, kind, name), False
    except ValueError as exc:
        raise ValueError(f"{exc}; pose files take SI numbers (m, rad) or these units") from None


def _shown(row: list[str], separator: str = ",") -> str:
    """A CSV row as its text (a tab shown as \\t), cut after 200 characters."""
    text = ("\\t" if separator == "\t" else separator).join(row)
    return text if len(text) <= 200 else text[:200] + " ..."


def _image_formats() -> set[str]:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.backend_bases import FigureCanvasBase

    return set(FigureCanvasBase.get_supported_filetypes())


UNITLESS_LENGTHS = 50.0  # a bare length beyond this many model sizes, which in mm would be within them: a mm value?


def millimetres_meant(number: float, length_scale: float) -> bool:
    """Whether a bare length [m] is far outside the model (beyond :data:`UNITLESS_LENGTHS` model sizes) while
    the same number in mm would be inside it: a value written in mm without its unit."""
    limit = UNITLESS_LENGTHS * length_scale
    return abs(number) > limit and abs(number) * 1e-3 <= limit


def _header_hint(header: list[str], missing: list[str], task) -> str:
    """Why a pose file's header misses task coordinates, where it can be told: a name in other case (``Z``), with
    a unit (``z [mm]``: units go with the values), or a coordinate named twice."""
    cased, united = [], []
    for name in missing:
        for h in header:
            if h != name and h.lower() == name.lower():
                cased.append(f"'{h}' is not '{name}'")
            elif h != name and re.split(r"[\s\[(/_]", h, maxsplit=1)[0] == name:
                united.append(f"'{h}'")
    hints = [f"names are case-sensitive: {', '.join(cased)}"] if cased else []
    if united:
        hints.append(f"{', '.join(united)}: name the column alone and give the unit with each value (636.4mm)")
    twice = [c for c in task if header.count(c) > 1]
    if twice:
        hints.append(f"{' '.join(twice)} {'is' if len(twice) == 1 else 'are'} named twice")
    return f"; {'; '.join(hints)}" if hints else ""


def warn_unitless(items, what: str, length_scale: float | None = None) -> None:
    """Warn about bare numbers that are probably missing a unit: angles beyond a turn, and, given the model's
    ``length_scale`` [m], lengths far outside the model that in mm would be inside it."""
    from .units import ANGLE_LIMIT

    for item in items or ():
        name, _, text = str(item).partition("=")
        kind = coordinate_kind(name.strip())
        if kind not in ("angle", "length") or (kind == "length" and length_scale is None):
            continue
        for value in text.replace(",", ":").split(":")[:2]:
            try:
                number = float(value)
            except ValueError:
                continue
            if kind == "angle" and 2 * math.pi < abs(number) <= ANGLE_LIMIT:  # (beyond the limit: refused anyway)
                print(
                    f"pkm-dhj: warning: {what} {name.strip()}: {value} has no unit and is read as {value} rad; "
                    f"did you mean {value}deg?",
                    file=sys.stderr,
                )
            if kind == "length" and length_scale is not None and millimetres_meant(number, length_scale):
                print(
                    f"pkm-dhj: warning: {what} {name.strip()}: {value} has no unit and is read as {value} m, "
                    f"{abs(number) / length_scale:,.0f} times the model's size ({length_scale:.3g} m); "
                    f"did you mean {value}mm?",
                    file=sys.stderr,
                )


def _whole(text: str, what: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what}, got '{text}'") from None


def port_number(text: str) -> int:
    value = _whole(text, "a port is a number from 1 to 65535")
    if not 1 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"a port is a number from 1 to 65535, got {text}")
    return value


def positive_int(text: str) -> int:
    value = _whole(text, "must be a positive integer")
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
    return value


NEGATIVE_VALUE = re.compile(
    r"-(?:(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?|inf|infinity|nan)\s*[a-z]*", re.IGNORECASE
)  # a negative number, its unit after it (-5mm, -1.5e-3 m, -20deg), as a value given after its option


class OneLineParser(argparse.ArgumentParser):
    """argparse whose errors are one line on stderr (as every error of the command line), naming the nearest
    option of a misspelt one, and where to read the usage."""

    given: list[str] = []
    command_options: dict[str, list[str]] = {}  # every command's long options (set on each command's parser)

    def parse_known_args(self, args=None, namespace=None):
        # (a subcommand's parser gets its own part)
        self.given = self.joined_negatives(list(sys.argv[1:] if args is None else args))
        return super().parse_known_args(self.given, namespace)

    def joined_negatives(self, words: list[str]) -> list[str]:
        """``--p -1mm`` as ``--p=-1mm``: a negative number (with or without a unit) after an option that takes one
        value is that value (argparse would read it as an option and refuse the option as given no value), so it
        reaches the option's own check.  An abbreviated option is written out; ``--`` ends the options."""
        options = self.long_options()
        single = {
            s for action in self._actions if action.nargs is None for s in action.option_strings if s.startswith("--")
        }
        out: list[str] = []
        k = 0
        while k < len(words):
            word = words[k]
            if word == "--":
                out += words[k:]
                break
            if word.startswith("--") and k + 1 < len(words) and NEGATIVE_VALUE.fullmatch(words[k + 1]):
                named = [word] if word in options else [o for o in options if o.startswith(word)]
                if len(named) == 1 and named[0] in single:
                    out.append(f"{named[0]}={words[k + 1]}")
                    k += 2
                    continue
            out.append(word)
            k += 1
        return out

    def error(self, message: str):
        commands = [a for a in self._actions if isinstance(a, argparse._SubParsersAction)]
        if commands:  # the top parser: a misspelt command (its options are the command parser's to name)
            words = [w for w in self.given if not w.startswith("-")]
            near = nearest(words[0], list(commands[0].choices), cutoff=0.6) if words else None
            if near and words[0] not in commands[0].choices:
                message += f"; did you mean '{near}'?"
        else:
            hints = self._misspelt(self.given)
            if hints and "unrecognized arguments" not in message:
                message += f"; unknown options: {'; '.join(hints)}"
        # (the program's name alone before 'error', as every error of the command line; the command's help after)
        sys.stderr.write(f"{self.prog.split()[0]}: error: {message} (see {self.prog} --help)\n")
        raise SystemExit(2)

    def long_options(self) -> list[str]:
        return [s for action in self._actions for s in action.option_strings if s.startswith("--")]

    def refuse_unknown(self, extra: list[str]) -> None:
        """Refuse arguments the command does not take, suggesting the nearest option of each misspelt one, or
        naming the commands that take it."""
        hints = [hint for hint in self._misspelt(extra, named_only=True)]
        self.error(f"unrecognized arguments: {' '.join(extra)}" + (f"; {'; '.join(hints)}" if hints else ""))

    def _misspelt(self, words: list[str], named_only: bool = False) -> list[str]:
        """``--gird: did you mean --grid?`` for each option among ``words`` that this parser does not take, or
        ``--no-limits: an option of pkm-dhj kappa, ...`` where other commands take it (``named_only``: no hint
        for an option that is neither)."""
        options = self.long_options()
        command = self.prog.split()[-1]
        hints = []
        for word in words:
            if word == "--":  # (the end of the options: what follows are values)
                break
            name = word.split("=", 1)[0]
            if name.startswith("--") and name not in options:
                owners = [c for c, taken in self.command_options.items() if c != command and name in taken]
                near = nearest(name, options, cutoff=0.7)
                if owners:
                    taken_by = ", ".join(f"pkm-dhj {c}" for c in owners)
                    hints.append(f"{name} is an option of {taken_by}, not of pkm-dhj {command}")
                elif near:
                    hints.append(f"{name}: did you mean {near}?")
                elif not named_only:
                    hints.append(name)
        return hints


def plural(count: int, noun: str) -> str:
    """``1 pose``, ``2 poses``."""
    return f"{count:,} {noun}{'' if count == 1 else 's'}"


def json_text(value) -> str:
    """``value`` as strict JSON text (indented): NaN and infinities, which JSON has no words for, as null."""
    import json

    def strict(x):
        if isinstance(x, np.ndarray):
            x = x.tolist()
        elif isinstance(x, np.generic):
            x = x.item()
        if isinstance(x, float) and not math.isfinite(x):
            return None
        if isinstance(x, dict):
            return {k: strict(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [strict(v) for v in x]
        return x

    return json.dumps(strict(value), indent=2, allow_nan=False)
