"""Design studies: a grid of design arguments of a xacro model times a workspace grid, and figures of merit.

A study evaluates kappa(J_pa) over the same workspace grid for every design
(a set of values of the model's ``<xacro:arg>`` arguments, e.g. the platform
and base radii ``a`` and ``b``).  The work is cut into tasks of one design
and one *block* of the workspace (a sub-grid of about :data:`BLOCK_POSES`
poses, the chunk of the stored maps), computed by :func:`compute_block`
wherever the engine (:mod:`pkm_dhj.engine`) runs it; each block is swept
with the warm start of :func:`pkm_dhj.workspace.sweep_arrays`.

Per task the worker returns, besides the maps, a record of sums
(:data:`SUMS`: the sums of 1/kappa and kappa over the ok cells, their smallest
and largest kappa, and the count of cells of each status code).  The figures
of merit of a design are combined from its records in block order
(:func:`merits`), so they do not depend on the order in which tasks finish:

* ``gci``: the global conditioning index, the mean of 1/kappa over **all the
  cells of the workspace grid**, a cell that is not ok counting 1/kappa = 0
  (singular, or not reached: the design fails to cover that part of the
  prescribed workspace);
* ``gci_ok``: the mean of 1/kappa over the ok cells only (what
  :func:`pkm_dhj.results.figures_of_merit` calls ``gci``);
* ``mean_kappa``, ``best_kappa``, ``worst_kappa``: over the ok cells;
* ``ok_share``: the share of the cells solved and non-singular (status ok);
* ``solved_share``: the share of the cells whose pose was solved within the
  joint limits (status neither ``unreachable`` nor ``joint-limit``), singular or not.
"""

from __future__ import annotations

import functools
import itertools
import math
import time
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from .analysis import STATUS
from .errors import ModelError, OptionError, PkmError
from .grid import Axis, check_listed, range_values
from .units import ANGLE_UNITS, LENGTH_UNITS, parse_quantity, unit_of

if TYPE_CHECKING:
    from .analysis import DhjSpec
    from .mechanism import Mechanism

MAX_TASKS = 10_000_000  # tasks of one study (each has its record, read on a resume; 1.6e11 poses by default)
BLOCK_POSES = 16384  # poses of one task (a block of the workspace grid, one chunk of the stored maps)
MAX_DESIGN_VALUES = 100_000  # values of one design argument
SUMS = ("sum_inv_kappa", "sum_kappa", "min_kappa", "max_kappa") + tuple(f"count_{s}" for s in STATUS)
_COUNTS = slice(4, 4 + len(STATUS))
MERITS = ("gci", "gci_ok", "mean_kappa", "best_kappa", "worst_kappa", "ok_share", "solved_share")
MERIT_ATTRS = {
    "gci": "global conditioning index: mean of 1/kappa over all workspace cells (not ok: 0)",
    "gci_ok": "mean of 1/kappa over the ok cells",
    "mean_kappa": "mean kappa over the ok cells",
    "best_kappa": "smallest kappa over the ok cells",
    "worst_kappa": "largest kappa over the ok cells",
    "ok_share": "share of the workspace cells solved and non-singular (status ok)",
    "solved_share": "share of the workspace cells solved within the joint limits",
}
UNSOLVED = (STATUS.index("unreachable"), STATUS.index("joint-limit"))


# ----- design arguments ---------------------------------------------------------


@dataclass(frozen=True)
class DesignAxis:
    """One design argument of a study and its values [SI]; ``unit`` is ``m``, ``rad`` or ``""`` (written bare)."""

    name: str
    values: np.ndarray
    unit: str = ""


def parse_param(text: str) -> DesignAxis:
    """``"a=200mm:300mm:11"`` (START:STOP:COUNT, inclusive) or ``"a=0.2,0.25,0.3"``: a design grid axis.

    Raises:
        OptionError: naming the option and what is wrong.
    """
    name, items = _split_param(text, "a=200mm:300mm:11")
    try:
        if ":" in items:
            parts = items.split(":")
            if len(parts) != 3:
                raise ValueError("expected START:STOP:COUNT, e.g. a=200mm:300mm:11")
            (start, stop), unit = _quantities(parts[:2])
            values = range_values(start, stop, _count(parts[2]), f"{name}={parts[0].strip()}")
        else:
            listed, unit = _quantities(items.split(","))
            if len(listed) > MAX_DESIGN_VALUES:
                raise ValueError(f"{len(listed)} values are more than {MAX_DESIGN_VALUES:,}")
            values = np.array(listed)
            check_listed(items.split(","), values)
    except ValueError as exc:
        raise OptionError(f"--param '{text}': {exc}") from None
    return DesignAxis(name, values, unit)


def parse_range(text: str) -> DesignAxis:
    """``"a=200mm:300mm"``: a continuous design range, returned as an axis of its two bounds.

    Raises:
        OptionError: not NAME=LOW:HIGH with LOW < HIGH.
    """
    name, items = _split_param(text, "a=200mm:300mm")
    try:
        parts = items.split(":")
        if len(parts) != 2:
            raise ValueError("expected LOW:HIGH, e.g. a=200mm:300mm")
        (low, high), unit = _quantities(parts)
        if not low < high:
            raise ValueError(f"LOW must be below HIGH, got {low:g} and {high:g} [SI]")
    except ValueError as exc:
        raise OptionError(f"--param '{text}': {exc}") from None
    return DesignAxis(name, np.array([low, high]), unit)


def _split_param(text: str, example: str) -> tuple[str, str]:
    name, sep, items = text.partition("=")
    if not sep or not name.strip() or not items.strip():
        raise OptionError(f"--param '{text}' must look like NAME=VALUES, e.g. {example}")
    return name.strip(), items.strip()


def _count(text: str) -> int:
    try:
        count = int(text)
    except ValueError:
        raise ValueError(f"COUNT must be a whole number, got '{text}'") from None
    if not 1 <= count <= MAX_DESIGN_VALUES:
        raise ValueError(f"COUNT must be from 1 to {MAX_DESIGN_VALUES:,}, got {count}")
    return count


def _quantities(items: list[str]) -> tuple[list[float], str]:
    """SI values of ``items`` and their unit (``m``, ``rad`` or ``""``); one kind of unit, a bare 0 takes it."""
    units = {unit_of(t.strip()) for t in items} - {""}
    kinds = {"m" if u in LENGTH_UNITS else "rad" if u in ANGLE_UNITS else u for u in units}
    if len(kinds) > 1:
        raise ValueError(f"mixed units {sorted(units)}")
    values = []
    for t in items:
        value = parse_quantity(t.strip())
        if kinds and unit_of(t.strip()) == "" and value != 0.0:
            raise ValueError(f"'{t}' has no unit while the other values have one")
        if not math.isfinite(value):
            raise ValueError(f"'{t}' is not a finite number")
        values.append(value)
    return values, kinds.pop() if kinds else ""


def check_params(model: str, params: Sequence[DesignAxis], fixed: Mapping[str, Any]) -> None:
    """Refuse design arguments the model does not declare, given twice, or also fixed with ``--arg``.

    Raises:
        OptionError: naming the model file and the argument.
    """
    from .xacro_models import declared_arguments, is_xacro

    if not is_xacro(model):
        raise OptionError(f"{model}: --param needs a parametric model (.xacro); this is a plain URDF")
    declared = declared_arguments(model)
    seen: set[str] = set()
    for p in params:
        if p.name not in declared:
            listing = ", ".join(declared) or "none"
            raise OptionError(f"{model}: --param {p.name}: the file declares no argument {p.name} (it has: {listing})")
        if p.name in seen:
            raise OptionError(f"{model}: --param {p.name} is given twice")
        if p.name in fixed:
            raise OptionError(f"{model}: {p.name} is given both as --param and as --arg")
        if np.unique(np.asarray(p.values, float)).size < len(p.values):  # (an axis made in Python)
            raise OptionError(f"{model}: --param {p.name} has duplicate values; give each design once")
        seen.add(p.name)


def designs_of(params: Sequence[DesignAxis]) -> list[dict[str, float]]:
    """The designs of a grid of design arguments, in C order (the last argument varies fastest)."""
    names = [p.name for p in params]
    return [dict(zip(names, (float(v) for v in combo))) for combo in itertools.product(*(p.values for p in params))]


def design_text(design: Mapping[str, float], units: Mapping[str, str] | None = None) -> str:
    """``"a = 250 mm, b = 125 mm"``: a design for messages (lengths in mm, angles in degrees)."""
    parts = []
    for name, value in design.items():
        unit = (units or {}).get(name, "")
        if unit == "m":
            parts.append(f"{name} = {value * 1e3:.6g} mm")
        elif unit == "rad":
            parts.append(f"{name} = {math.degrees(value):.6g} deg")
        else:
            parts.append(f"{name} = {value:.6g}")
    return ", ".join(parts)


# ----- the study ---------------------------------------------------------------------


def block_shape(shape: Sequence[int], target: int = BLOCK_POSES) -> tuple[int, ...]:
    """A block (chunk) shape over a grid: trailing axes kept whole, leading ones cut, about ``target`` cells."""
    block = list(shape)
    for k in range(len(block)):
        rest = int(np.prod(block[k + 1 :], dtype=np.int64))
        if block[k] * rest <= target:
            break
        block[k] = max(1, target // rest)
    return tuple(block)


@dataclass(frozen=True, eq=False)
class Study:
    """What is computed: a model, its designs' arguments, a workspace grid, how J_pa is formed, what is kept.

    Attributes:
        mech: the first design, loaded (its schema: task, joints, f; its digest).
        params: the design grid axes (none for a plain sweep).
        axes: the workspace grid axes, in the order of the maps' dimensions.
        fixed_args: design arguments held fixed (``--arg``), as given.
        spec_options: keyword arguments of :func:`pkm_dhj.make_spec` for every design.
        maps: what is kept per cell: ``"all"`` (a sweep: every variable of a
            sweep dataset), ``"kappa"`` (kappa and status) or ``"none"`` (merits only).
        block: the block (chunk) shape over the workspace grid.
        chunk_size: poses solved in one batch inside a block (None: the solver path's default,
            :func:`pkm_dhj.workspace.batch_size`).
        locked: the joints whose ``<limit>`` the design arguments set (:func:`design_limited_joints`): at a
            design that gives one of them lower = upper = 0 (a zero stroke) it is locked at 0, not unlimited
            as a CAD export's ``0 0`` would be.
    """

    mech: Mechanism
    params: tuple[DesignAxis, ...]
    axes: tuple[Axis, ...]
    fixed_args: Mapping[str, Any] = field(default_factory=dict)
    spec_options: Mapping[str, Any] = field(default_factory=dict)
    maps: str = "kappa"
    block: tuple[int, ...] = ()
    chunk_size: int | None = None
    locked: tuple[str, ...] = ()

    @property
    def model_digest(self) -> str:
        """SHA-256 of the model: a sweep's (the model text and load options), or, for a study, of the model
        file's bytes with the load options and the fixed arguments (the same for every design grid); both with
        the robot.yaml read with the model, where there is one."""
        if not self.params:
            return self.mech.digest
        import hashlib
        from pathlib import Path

        from .conventions import robot_yaml_bytes

        given = repr((sorted(self.mech.overrides.as_kwargs().items()), sorted(self.fixed_args.items())))
        digest = hashlib.sha256(Path(self.mech.source).read_bytes() + given.encode("utf-8"))
        yaml = robot_yaml_bytes(self.mech.source)
        if yaml:  # (it declares closures and actuators: another robot.yaml is another study)
            digest.update(b"\n<!-- robot.yaml -->\n" + yaml)
        return digest.hexdigest()

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the workspace grid."""
        return tuple(len(a.values) for a in self.axes)

    @property
    def design_shape(self) -> tuple[int, ...]:
        """Shape of the design grid (``()`` for a single design)."""
        return tuple(len(p.values) for p in self.params)

    @property
    def block_grid(self) -> tuple[int, ...]:
        """Number of blocks along each workspace axis."""
        return tuple(-(-s // b) for s, b in zip(self.shape, self.block))

    @property
    def n_blocks(self) -> int:
        return int(np.prod(self.block_grid, dtype=np.int64))

    @property
    def n_designs(self) -> int:
        return int(np.prod(self.design_shape, dtype=np.int64))

    @property
    def poses(self) -> int:
        """Poses of one design (cells of the workspace grid)."""
        return int(np.prod(self.shape, dtype=np.int64))

    def block_slices(self, block: int) -> tuple[slice, ...]:
        """The cells of block ``block`` (flat index, C order of the block grid), one slice per workspace axis."""
        multi = np.unravel_index(block, self.block_grid)
        return tuple(slice(int(m) * b, min((int(m) + 1) * b, s)) for m, b, s in zip(multi, self.block, self.shape))

    def block_poses(self, block: int) -> int:
        """Cells of block ``block``."""
        return int(np.prod([s.stop - s.start for s in self.block_slices(block)], dtype=np.int64))

    def block_axes(self, block: int) -> tuple[Axis, ...]:
        return tuple(Axis(a.name, a.values[s]) for a, s in zip(self.axes, self.block_slices(block)))

    def region(self, design: int, block: int) -> tuple[slice | int, ...]:
        """Where a task's maps go in the stored arrays: design indices, then the block's cells."""
        head = tuple(int(i) for i in np.unravel_index(design, self.design_shape)) if self.params else ()
        return head + self.block_slices(block)

    def designs(self) -> list[dict[str, float]]:
        """The designs of the grid, in C order."""
        return designs_of(self.params)

    def urdf(self, design: Mapping[str, float]) -> str:
        """The URDF text of a design (the xacro model expanded with the fixed and the design arguments)."""
        if not design:
            return self.mech.xml
        from .xacro_models import expand

        return expand(self.mech.source, {**self.fixed_args, **design})

    def locks_any(self) -> bool:
        """Whether a design of the grid gives one of the :attr:`locked` joints lower = upper = 0 (a zero range: locked
        there, not unlimited); each design's model is expanded to see (only a store written before such joints were
        locked needs to know: its cells are those of this study unless one is)."""
        from lxml import etree

        from .urdf_checks import NO_RANGE, joint_limit_texts, limit_values

        for design in self.designs() if self.locked else ():
            try:
                limits = joint_limit_texts(etree.fromstring(self.urdf(design).encode("utf-8")))
            except Exception:  # (a design that does not expand: unreachable cells, with or without locking)
                continue
            if any(limit_values(limits.get(n, ("", ""))) in NO_RANGE for n in self.locked):
                return True
        return False

    def jobs(
        self, designs: Sequence[Mapping[str, float]], skip: np.ndarray | None = None, ship_text: bool = True
    ) -> Iterator[BlockJob]:
        """The tasks of ``designs`` (every block of each), less those marked in ``skip`` (n_designs, n_blocks).

        With ``ship_text`` each design's URDF text is expanded here and sent
        with its tasks; without, the tasks carry the design arguments and the
        xacro model is expanded where they run (workers that share this
        machine's files), so the expansion runs in parallel.
        """
        options = tuple(sorted(self.mech.overrides.as_kwargs().items()))
        spec = tuple(sorted(_hashable(self.spec_options).items()))
        for d, design in enumerate(designs):
            todo = [b for b in range(self.n_blocks) if skip is None or not skip[d, b]]
            if not todo:
                continue
            args = tuple(sorted({**self.fixed_args, **design}.items()))
            text = self.urdf(design) if ship_text or not design else None
            for b in todo:
                axes = self.block_axes(b)
                yield BlockJob(
                    d, b, self.mech.source, text, args, options, spec, axes, self.chunk_size, self.maps, self.locked
                )


def _hashable(options: Mapping[str, Any]) -> dict[str, Any]:
    return {k: tuple(v) if isinstance(v, list) else v for k, v in options.items()}


FIRST_DESIGN = "the first of the design grid"  # what a message calls the design a study is set up at


def make_study(
    model: str,
    params: Sequence[DesignAxis | str] = (),
    grid: Sequence[Axis | str] = (),
    args: Mapping[str, Any] | None = None,
    load_options: Mapping[str, Any] | None = None,
    spec_options: Mapping[str, Any] | None = None,
    maps: str = "kappa",
    block_poses: int = BLOCK_POSES,
    chunk_size: int | None = None,
    first_is: str = FIRST_DESIGN,
) -> Study:
    """A checked study: the design arguments declared by the model, the first design loaded, the grid checked
    (``first_is``: what a message calls the first design where it does not load).

    Args:
        model: a ``.xacro`` model (a plain URDF for a study without ``params``).
        params: design grid axes (:class:`DesignAxis` or ``"a=200mm:300mm:11"``).
        grid: workspace grid axes (:class:`~pkm_dhj.grid.Axis` or ``"z=536.4mm:736.4mm:5"``).
        args: design arguments held fixed; load_options: keywords of :func:`pkm_dhj.load`;
        spec_options: keywords of :func:`pkm_dhj.make_spec`; maps: ``"all"``,
        ``"kappa"`` or ``"none"``; block_poses: poses per task; chunk_size: poses per solver batch
        (default: the solver path's).

    Raises:
        OptionError, CoordinateError, ModelError: naming the model file and the argument or axis.
    """
    from .analysis import make_spec
    from .grid import check_axes, parse_axis
    from .model import load
    from .urdf_checks import zero_range_locked

    design_axes = tuple(parse_param(p) if isinstance(p, str) else p for p in params)
    axes = tuple(parse_axis(a) if isinstance(a, str) else a for a in grid)
    fixed = dict(args or {})
    if design_axes:
        check_params(str(model), design_axes, fixed)
    if int(block_poses) < 1 or (chunk_size is not None and int(chunk_size) < 1):
        raise OptionError(f"poses per task and per batch must be positive, got {block_poses} and {chunk_size}")
    first = {p.name: float(p.values[0]) for p in design_axes}
    locked = design_limited_joints(str(model), fixed, design_axes) if design_axes else ()
    try:
        with zero_range_locked(locked):
            mech = load(model, args={**fixed, **first} or None, **dict(load_options or {}))
    except ModelError as exc:
        if design_axes:  # (the message says which design: the first of the grid)
            units = {p.name: p.unit for p in design_axes}
            exc.args = (f"design {design_text(first, units)} ({first_is}): {exc.args[0]}",)
        raise
    check_axes(mech, list(axes))
    options = dict(spec_options or {})
    make_spec(mech, **options)  # refuse bad J_pa options before any work
    shape = tuple(len(a.values) for a in axes)
    study = Study(
        mech,
        design_axes,
        axes,
        fixed,
        options,
        maps,
        block_shape(shape, int(block_poses)),
        None if chunk_size is None else int(chunk_size),
        locked,
    )
    tasks = study.n_designs * study.n_blocks
    if tasks > MAX_TASKS:
        raise OptionError(
            f"{mech.label}: {study.n_designs:,} design(s) of {study.poses:,} poses make {tasks:,} tasks of "
            f"{int(block_poses):,} poses, more than {MAX_TASKS:,}; use a smaller grid (or a larger --block)"
        )
    return study


def design_limited_joints(model: str, fixed: Mapping[str, Any], params: Sequence[DesignAxis]) -> tuple[str, ...]:
    """The joints whose ``<limit>`` the arguments set: those whose lower or upper differs between the model expanded
    at the first design of the grid, at the last one, at the fixed arguments alone and at the file's defaults (a
    range the arguments give no value within is left out, as a reference that does not expand).

    Where a design gives one of these joints lower = upper = 0 (``lower="${-stroke}" upper="${stroke}"`` at a
    zero stroke), the study locks it there (:func:`pkm_dhj.urdf_checks.zero_range_locked`), and the design comes
    out as the most limited, not as unlimited as the CAD exporters' ``0 0`` (no limits) would read it; a
    ``0 0`` the arguments do not change stays the exporters' convention.
    """
    from lxml import etree

    from .urdf_checks import joint_limit_texts, limit_values
    from .xacro_models import expand

    first = {p.name: float(p.values[0]) for p in params}
    last = {p.name: float(p.values[-1]) for p in params}
    found: list[dict[str, tuple[str | None, str | None]]] = []
    for given in ({**fixed, **first}, {**fixed, **last}, dict(fixed), {}):  # (a fixed --arg stroke=0 too)
        try:
            root = etree.fromstring(expand(model, given).encode("utf-8"))
        except Exception:  # (a design that does not expand or parse: refused, naming it, where it is loaded)
            continue
        found.append(joint_limit_texts(root))
    if len(found) < 2:
        return ()
    names = [n for n in found[0] if all(n in f for f in found[1:])]
    return tuple(n for n in names if any(limit_values(f[n]) != limit_values(found[0][n]) for f in found[1:]))


# ----- the tasks ---------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class BlockJob:
    """One task: one design (its URDF text, or its xacro arguments) and one block of the workspace grid."""

    design: int
    block: int
    source: str
    urdf: str | None  # None: expand the xacro model ``source`` with ``args`` where the task runs
    args: tuple
    load_options: tuple
    spec_options: tuple
    axes: tuple[Axis, ...]
    chunk_size: int | None
    maps: str
    locked: tuple[str, ...] = ()  # the joints a zero range locks (:attr:`Study.locked`)

    @property
    def poses(self) -> int:
        return int(np.prod([len(a.values) for a in self.axes], dtype=np.int64))

    @property
    def group(self) -> int:
        """Tasks of one group (design) are best run by one worker, which loads the design once."""
        return self.design


@dataclass(eq=False)
class BlockResult:
    """What a task returns: its sums (:data:`SUMS`), its maps (block-shaped), compute time [s], a load error."""

    design: int
    block: int
    sums: np.ndarray
    arrays: dict[str, np.ndarray]
    seconds: float
    error: str | None = None


SWEEP_ARRAYS = ("kappa", "singular_values", "status", "residual", "joints", "pose")


def compute_block(job: BlockJob) -> BlockResult:
    """Sweep one block of one design (runs on a worker); a design that does not load returns its error."""
    start = time.perf_counter()
    shape = tuple(len(a.values) for a in job.axes)
    try:
        mech, spec = _mechanism(job.source, job.urdf, job.args, job.load_options, job.spec_options, job.locked)
    except PkmError as exc:  # (its cells unreachable, kappa NaN; the other maps keep their NaN fill)
        failed = {"kappa": np.full(shape, np.nan), "status": np.full(shape, STATUS.index("unreachable"), np.int8)}
        sums = block_sums(failed["kappa"], failed["status"])
        kept = {k: failed[k] for k in _kept(job.maps) if k in failed}
        return BlockResult(job.design, job.block, sums, kept, time.perf_counter() - start, str(exc))
    from .workspace import sweep_arrays

    flat = sweep_arrays(mech, spec, list(job.axes), job.chunk_size)
    arrays = {name: a.reshape(shape + a.shape[1:]) for name, a in zip(SWEEP_ARRAYS, flat)}
    sums = block_sums(arrays["kappa"], arrays["status"])
    return BlockResult(
        job.design, job.block, sums, {k: arrays[k] for k in _kept(job.maps)}, time.perf_counter() - start
    )


def _kept(maps: str) -> tuple[str, ...]:
    """The maps a study keeps (``maps``: all, kappa or none)."""
    return {"all": SWEEP_ARRAYS, "kappa": ("kappa", "status"), "none": ()}[maps]


@functools.lru_cache(maxsize=8)
def _mechanism(
    source: str, urdf: str | None, args: tuple, load_options: tuple, spec_options: tuple, locked: tuple = ()
) -> tuple[Mechanism, DhjSpec]:
    """A design loaded once per worker process, with its J_pa settings (the blocks of a design share it);
    ``locked``: the joints a zero range locks (:attr:`Study.locked`)."""
    from .analysis import make_spec
    from .model import reload
    from .urdf_checks import zero_range_locked
    from .xacro_models import expand

    with zero_range_locked(locked):
        mech = reload(expand(source, dict(args)) if urdf is None else urdf, source, **dict(load_options))
    return mech, make_spec(mech, **dict(spec_options))


# ----- figures of merit ------------------------------------------------------------------


def block_sums(kappa: np.ndarray, status: np.ndarray) -> np.ndarray:
    """The record of one block (:data:`SUMS`): sums and extremes of kappa over its ok cells, status counts."""
    k = np.asarray(kappa, float)[np.asarray(status) == 0]
    counts = np.bincount(np.asarray(status, np.int64).ravel(), minlength=len(STATUS))
    low, high = (float(k.min()), float(k.max())) if k.size else (math.nan, math.nan)
    return np.concatenate([[float((1.0 / k).sum()), float(k.sum()), low, high], counts.astype(float)])


def merits(sums: np.ndarray) -> dict[str, np.ndarray]:
    """Figures of merit (:data:`MERITS`) from the records (..., n_blocks, len(SUMS)), combined in block order."""
    sums = np.asarray(sums, float)
    counts = sums[..., _COUNTS].sum(axis=-2)
    cells = counts.sum(axis=-1)
    ok = counts[..., 0]
    solved = cells - counts[..., list(UNSOLVED)].sum(axis=-1)
    inv, total = sums[..., 0].sum(axis=-1), sums[..., 1].sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        has_ok = ok > 0
        return {
            "gci": inv / cells,
            "gci_ok": np.where(has_ok, inv / ok, np.nan),
            "mean_kappa": np.where(has_ok, total / ok, np.nan),
            "best_kappa": np.fmin.reduce(sums[..., 2], axis=-1),
            "worst_kappa": np.fmax.reduce(sums[..., 3], axis=-1),
            "ok_share": ok / cells,
            "solved_share": solved / cells,
        }


def status_counts(sums: np.ndarray) -> dict[str, int]:
    """Cells of each status over the records given (all designs and blocks together)."""
    counts = np.asarray(sums, float)[..., _COUNTS].reshape(-1, len(STATUS)).sum(axis=0)
    return {s: int(c) for s, c in zip(STATUS, counts) if c}


def best_design(values: np.ndarray, largest: bool = True) -> int | None:
    """Flat index of the best design by a merit (largest or smallest; NaN never wins), None when all are NaN."""
    flat = np.asarray(values, float).ravel()
    if not np.isfinite(flat).any():
        return None
    return int(np.nanargmax(flat) if largest else np.nanargmin(flat))


# ----- running --------------------------------------------------------------------------


class Engine(Protocol):
    """Runs tasks somewhere and yields their results as they finish (see :mod:`pkm_dhj.engine`)."""

    @property
    def workers(self) -> int:
        """Tasks run at once."""
        ...

    @property
    def shares_files(self) -> bool:
        """Whether the tasks run where this machine's files are (the model file can be read there)."""
        ...

    def imap_unordered(self, function: Callable[[BlockJob], BlockResult], jobs: Iterable[BlockJob]) -> Iterator:
        """The results of ``function(job)`` for every job, in any order."""
        ...


class Sink(Protocol):
    """Where the results of tasks go: memory or a Zarr store (:mod:`pkm_dhj.stores`)."""

    def done(self) -> np.ndarray:
        """Which tasks are already done, (n_designs, n_blocks) booleans."""
        ...

    def write(self, result: BlockResult) -> None:
        """Store one task's maps, then its record (the record marks the task done)."""
        ...


@dataclass(frozen=True)
class RunCount:
    """Tasks of a run: all of them, those computed now, those found done."""

    tasks: int
    computed: int
    skipped: int


def run(
    study: Study,
    designs: Sequence[Mapping[str, float]],
    engine: Engine,
    sink: Sink,
    progress: bool | None = None,
    on_done: Callable[[int], None] | None = None,
    on_error: Callable[[BlockResult, Mapping[str, float]], None] | None = None,
) -> RunCount:
    """Compute the tasks of ``designs`` not yet done in ``sink``, writing each result as it arrives.

    Memory is bounded by the results in flight (the engine's window), not by
    the study.  ``on_done(k)`` is called after the k-th result is written;
    a design that does not load (a degenerate geometry of the grid) is ``on_error``'s, by default
    warned of once, naming it, and its cells are ``unreachable`` (the study goes on and can be finished).
    """
    from .files import signals_held
    from .workspace import _progress_bar

    skip = sink.done()
    todo = int((~skip).sum())
    total = len(designs) * study.n_blocks
    sizes = np.array([study.block_poses(b) for b in range(study.n_blocks)], dtype=np.int64)
    label = f"{'study' if study.params else 'sweep'} {study.mech.name}"
    bar = _progress_bar(int((~skip * sizes).sum()), progress, label)
    computed = 0
    failed = FailedDesigns(study)
    try:
        jobs = study.jobs(designs, skip, ship_text=not engine.shares_files)
        for result in engine.imap_unordered(compute_block, jobs):
            if result.error is not None:
                (on_error or failed)(result, designs[result.design])
            with signals_held():
                sink.write(result)
            computed += 1
            if bar is not None:
                bar.update(int(sizes[result.block]))
            if on_done is not None:
                on_done(computed)
    finally:
        if bar is not None:
            bar.close()
    return RunCount(total, computed, total - todo)


class FailedDesigns:
    """The default ``on_error`` of :func:`run`: a warning per design that does not load (at its first task), naming
    it with the units its values were given in, for the first :data:`SHOWN` of them (the last saying that further
    ones are not named)."""

    SHOWN = 3

    def __init__(self, study: Study):
        self.units = {p.name: p.unit for p in study.params}
        self.seen: set[int] = set()

    def __call__(self, result: BlockResult, design: Mapping[str, float]) -> None:
        import warnings

        if result.design in self.seen:
            return
        self.seen.add(result.design)
        if len(self.seen) <= self.SHOWN:
            more = "" if len(self.seen) < self.SHOWN else " (further designs that do not load are not named)"
            warnings.warn(
                f"design {design_text(design, self.units)} does not load ({result.error}); its cells are "
                f"unreachable{more}",
                stacklevel=3,
            )


class MemorySink:
    """Results kept in memory: the records of every task and, if the study keeps maps, the maps."""

    def __init__(self, study: Study, n_designs: int, layout: dict[str, Variable] | None = None):
        self.study = study
        self.sums = np.full((n_designs, study.n_blocks, len(SUMS)), np.nan)
        self.arrays = {
            name: np.full(v.shape, v.fill, dtype=v.dtype) for name, v in (layout or {}).items() if v.per_task
        }

    def done(self) -> np.ndarray:
        return ~np.isnan(self.sums[..., -1])

    def write(self, result: BlockResult) -> None:
        if self.arrays:
            region = self.study.region(result.design, result.block)
            for name, values in result.arrays.items():
                self.arrays[name][region] = values
        self.sums[result.design, result.block] = result.sums


# ----- the dataset's layout ----------------------------------------------------------------


@dataclass(frozen=True)
class Variable:
    """One variable of a study dataset: dimensions, shape, chunk shape, type, fill value, attributes."""

    dims: tuple[str, ...]
    shape: tuple[int, ...]
    chunks: tuple[int, ...]
    dtype: str
    fill: float
    attrs: dict
    per_task: bool = True  # written block by block (maps); else once, at the end (merits)


def layout(study: Study) -> tuple[dict[str, Variable], dict[str, tuple], dict[str, Any]]:
    """The variables, coordinates and attributes of a study's dataset (a sweep's when ``maps == "all"``).

    Maps have the design arguments, then the workspace axes as dimensions
    (then the inner dimension of ``singular_values``, ``joints``, ``pose``),
    chunked one design and one block at a time; merits the design arguments.
    """
    from .results import coordinate_attrs

    template = _template(study)
    design_dims = tuple(p.name for p in study.params)
    grid_dims = tuple(a.name for a in study.axes)
    kept = {"all": SWEEP_ARRAYS, "kappa": ("kappa", "status"), "none": ()}[study.maps]
    variables: dict[str, Variable] = {}
    for name in kept:
        var = template[name]
        inner = tuple(str(d) for d in var.dims[len(grid_dims) :])
        inner_shape = tuple(int(var.sizes[d]) for d in inner)
        variables[name] = Variable(
            design_dims + grid_dims + inner,
            study.design_shape + study.shape + inner_shape,
            (1,) * len(design_dims) + study.block + inner_shape,
            str(var.dtype),
            -1 if name == "status" else math.nan,
            _plain(dict(var.attrs)),
        )
    if study.params:
        for name in MERITS:
            attrs = {"long_name": MERIT_ATTRS[name], "units": "1"}
            variables[name] = Variable(
                design_dims, study.design_shape, study.design_shape, "float64", math.nan, attrs, per_task=False
            )
    coords: dict[str, tuple] = {}
    for p in study.params:
        coords[p.name] = (p.name, p.values, {"units": p.unit or "1", "long_name": f"design argument {p.name}"})
    for a in study.axes:
        coords[a.name] = (a.name, a.values, coordinate_attrs(a.name))
    used = {d for v in variables.values() for d in v.dims}
    for name in ("singular_value", "joint", "pose_coordinate"):
        if name in used:
            coords[name] = (name, template[name].values, {})
    attrs = _plain(dict(template.attrs))
    if study.params:
        for key in ("p", "p_units", "beta", "beta_from"):  # they follow each design's dimensions
            attrs.pop(key, None)
        attrs["title"] = f"design study of {study.mech.name}: kappa(J_pa) over a workspace grid per design"
        attrs["model_sha256"] = study.model_digest
        attrs["design_arguments"] = " ".join(design_dims)
        attrs["fixed_arguments"] = " ".join(f"{k}={v}" for k, v in study.fixed_args.items())
        attrs["gci_definition"] = MERIT_ATTRS["gci"]
    return variables, coords, attrs


def _template(study: Study):
    """A one-cell sweep dataset of the first design: the variables' types and attributes, the file attributes."""
    from .analysis import make_spec
    from .results import make_dataset

    mech = study.mech
    spec = make_spec(mech, **study.spec_options)
    one = [Axis(a.name, a.values[:1]) for a in study.axes]
    f, ndof = mech.f, mech.kinematics.ndof
    arrays = (
        np.ones(1),
        np.ones((1, f)),
        np.zeros(1, np.int8),
        np.zeros(1),
        np.zeros((1, ndof)),
        np.zeros((1, 6)),
    )
    return make_dataset(mech, spec, one, (1,) * len(one), arrays)


def _plain(attrs: dict) -> dict:
    """Attributes as JSON values (numpy arrays and numbers to lists and Python numbers)."""
    out = {}
    for k, v in attrs.items():
        if isinstance(v, np.ndarray):
            out[k] = v.tolist()
        elif isinstance(v, np.generic):
            out[k] = v.item()
        else:
            out[k] = v
    return out


def to_dataset(study: Study, sink: MemorySink):
    """The study's dataset from results held in memory (as a Zarr store of the study would hold them)."""
    import xarray as xr

    variables, coords, attrs = layout(study)
    found = merits(sink.sums.reshape(study.design_shape + sink.sums.shape[1:]))
    data = {}
    for name, v in variables.items():
        values = sink.arrays[name] if v.per_task else found[name]
        data[name] = (v.dims, values, v.attrs)
    return xr.Dataset(data, coords=coords, attrs=attrs)


def design_study(study: Study, engine: Engine | None = None, progress: bool | None = False):
    """Run a study in memory and return its dataset (see :func:`layout`); serially without an engine."""
    from .engine import SerialEngine
    from .workspace import check_memory

    if study.maps != "none":
        check_memory(study.mech, study.n_designs * study.poses)
    sink = MemorySink(study, study.n_designs, layout(study)[0])
    run(study, study.designs(), engine or SerialEngine(), sink, progress)
    return to_dataset(study, sink)


__all__ = [
    "BLOCK_POSES",
    "MERITS",
    "SUMS",
    "BlockJob",
    "BlockResult",
    "DesignAxis",
    "MemorySink",
    "RunCount",
    "Study",
    "Variable",
    "best_design",
    "block_shape",
    "block_sums",
    "check_params",
    "compute_block",
    "design_limited_joints",
    "design_study",
    "design_text",
    "designs_of",
    "layout",
    "make_study",
    "merits",
    "parse_param",
    "parse_range",
    "run",
    "status_counts",
    "to_dataset",
]
