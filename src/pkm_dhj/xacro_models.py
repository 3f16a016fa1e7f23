"""Parametric models: URDF written with xacro (ROS's macro language), expanded with design arguments.

``pkm:`` elements pass through xacro untouched.  A model ``robot.urdf.xacro``
declares its arguments with ``<xacro:arg name="a" default="0.25"/>``; they are
given as numbers [SI] or as texts with a unit (``"250mm"``, ``"30deg"``).
Arguments the file does not declare are refused by name, so a typing error
never silently leaves a default in place.  ``$(find NAME)`` is resolved as
``package://NAME/...`` paths are (:func:`pkm_dhj.sources.find_package`), and an
error in an included file names that file and the files that include it.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Mapping
from pathlib import Path

from .errors import ModelError
from .sources import find_package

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
        with _packages_found_as_package_uris():
            doc = xacro.process_file(str(path), mappings=mappings)
    except Exception as exc:  # xacro raises XacroException, NameError, ValueError... with its own text
        raise _expansion_error(exc, path) from None
    return doc.toprettyxml(indent="  ")


@contextlib.contextmanager
def _packages_found_as_package_uris() -> Iterator[None]:
    """xacro's ``$(find NAME)`` (and ``find()`` in ``$(eval ...)``) resolved by :func:`find_package` during the
    block; a package found nowhere there is looked up with xacro's own lookup (ROS 2's ament index), when that is
    installed.  (xacro's module state is global anyway: it expands one file at a time.)"""
    from xacro import substitution_args

    own = getattr(substitution_args, "_eval_find", None)
    table = getattr(substitution_args, "_eval_dict", None)
    if own is None or not isinstance(table, dict):  # another xacro: its own lookup
        yield
        return

    def find(name: str) -> str:
        try:
            return str(find_package(str(name)))
        except ModelError as missing:
            try:
                return own(name)
            except Exception:  # ament_index_python missing, or the package unknown to it too
                raise ModelError(f"$(find {name}): {missing}") from None

    saved = table.get("find")
    substitution_args._eval_find = find
    table["find"] = find
    try:
        yield
    finally:
        substitution_args._eval_find = own
        table["find"] = saved


def _expansion_error(exc: BaseException, path: str | Path) -> ModelError:
    """The error of a failed expansion of ``path``, against the file being read when it failed (an included one:
    its line numbers are that file's), with the files that include it and the macro being instantiated."""
    import xacro

    files = [str(f) for f in (getattr(xacro, "filestack", None) or []) if f]
    where = files[-1] if files else str(path)
    context = [f"included from {f}" for f in reversed(files[:-1])]
    macros = getattr(xacro, "macrostack", None) or []
    if macros:
        macro = macros[-1]
        try:
            name = macro.body.getAttribute("name")
            defined = macro.history[-1][-1]
        except (AttributeError, IndexError):
            name, defined = "?", None
        context.insert(0, f"in macro '{name}'" + (f" defined in {defined}" if defined and defined != where else ""))
    within = f" ({', '.join(context)})" if context else ""
    missing = _cause(exc, ModelError)  # a package $(find) could not find
    problem = str(missing) if missing is not None else (str(exc) or type(exc).__name__)
    problem = " ".join(problem.split())  # (one line)
    return ModelError(f"xacro could not expand the file{within}: {problem}", where)


def _cause(exc: BaseException | None, kind: type[ModelError]) -> ModelError | None:
    """The ``kind`` error that ``exc`` wraps (xacro's ``exc`` attribute, or Python's cause or context), if any."""
    seen: set[int] = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, kind):
            return exc
        seen.add(id(exc))
        exc = getattr(exc, "exc", None) or exc.__cause__ or exc.__context__
    return None


__all__ = ["is_xacro", "declared_arguments", "expand", "argument_text"]
