"""Zarr stores of studies and sweeps: streamed as tasks finish, resumable, opened with ``xarray.open_zarr``.

A store (Zarr format 3, a folder ``NAME.zarr``) holds the dataset of
:func:`pkm_dhj.study.layout`: coordinates, the maps chunked one design and
one block at a time, and, for a design study, the figures of merit.  Its
attribute ``pkm_dhj_store`` records what was asked (:func:`fingerprint`: the
kind, the SHA-256 of the model (:attr:`pkm_dhj.study.Study.model_digest`), the
design arguments, the grid, the J_pa options, what is kept, the block shape).

Besides the dataset, the group ``_progress`` holds ``records``: one record
(:data:`pkm_dhj.study.SUMS`) per task, in a chunk (a file) of its own,
written **after** the task's maps, so that a record marks its task done.  A
rerun of the same command computes only the tasks without a record; a store
of another study is refused.  Chunk files are written atomically by Zarr's
local store; the store itself is created in a temporary folder and renamed
into place, so a store either has its whole layout or does not exist.
Once every task is done the figures of merit are written from the records
(in block order) and the metadata is consolidated.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import OptionError, SweepFileError
from .study import SUMS, Variable, layout, merits

if TYPE_CHECKING:
    from .study import BlockResult, Study

FINGERPRINT = "pkm_dhj_store"
PROGRESS = "_progress"
RECORDS = "records"


def check_store_path(path: str | os.PathLike, inputs=()) -> Path:
    """The store's path, after refusing a bad one before any work.

    A new store is checked as any output (:func:`pkm_dhj.files.check_output`:
    the folder, the ``.zarr`` suffix, not an input of the command); an existing
    one must be a writable folder named ``*.zarr``.

    Raises:
        OptionError: naming the path.
    """
    from .files import check_output

    target = Path(path)
    if not target.exists():
        return check_output(target, ("zarr",), inputs)
    if not target.is_dir():
        raise OptionError(f"{path}: is a file, not a Zarr store; remove it or choose another name")
    if target.suffix.lower() != ".zarr":
        raise OptionError(f"{path}: a Zarr store's name must end in .zarr")
    if not os.access(target, os.W_OK | os.X_OK):
        raise OptionError(f"{path}: the store is not writable")
    return target


def fingerprint(study: Study, kind: str) -> dict[str, Any]:
    """What identifies a study: a rerun with the same fingerprint resumes its store, another is refused.

    The batch size recorded is the one the tasks use (the path's default where none is given): batches set
    where continuation restarts and which cells carry a neighbour's prediction error, so the cells' last
    digits depend on it.  The J_pa options are recorded in one spelling (:func:`spec_key`: ``--motion 1t2r``
    and ``1T2R`` are one study).  The joints a zero range locks (:attr:`pkm_dhj.study.Study.locked`) are
    recorded where there are any (an older store of such a study read them as unlimited).
    """
    from . import compiled
    from .workspace import batch_size

    found = {
        "kind": kind,
        "model_sha256": study.model_digest,
        "args": {k: str(v) for k, v in study.fixed_args.items()},
        "params": {p.name: [float(v) for v in p.values] for p in study.params},
        "grid": {a.name: [float(v) for v in a.values] for a in study.axes},
        "options": spec_key(study.spec_options),
        "maps": study.maps,
        "block": list(study.block),
        "chunk_size": batch_size(study.chunk_size, compiled.enabled()),
    }
    if study.locked:
        found["locked"] = list(study.locked)
    return _json(found)


def spec_key(options: Any) -> Any:
    """The J_pa options (:func:`pkm_dhj.make_spec`'s keywords) in one spelling, as JSON values: a motion type in
    its canonical name (``1t2r``, ``2R1T`` -> ``1T2R``), rows as a list of names (``"$1,20 $2,20"`` or a
    sequence), ``p`` and ``beta`` as numbers [m, rad] (``"100mm"`` -> 0.1).  Options that do not read are left
    as they are (refused where the spec is made)."""
    if not isinstance(options, dict):
        return options
    from .analysis import _given_forms
    from .homogeneous import canonical_motion

    out = {k: list(v) if isinstance(v, tuple) else v for k, v in options.items()}
    try:
        motion = out.get("motion")
        if isinstance(motion, str):
            out["motion"] = canonical_motion(motion)
        rows, p, beta = _given_forms(out.get("rows"), out.get("p"), out.get("beta"))
    except (OptionError, TypeError, ValueError):
        return out
    for key, value in (("rows", rows), ("p", p), ("beta", beta)):
        if out.get(key) is not None:
            out[key] = list(value) if isinstance(value, tuple) else value
    return out


def recorded_chunk(path: str | os.PathLike) -> int | None:
    """The batch size an existing store of pkm-dhj records (None: no such store, or no batch size in it).

    A rerun that gives no batch size resumes with this one: the default batch size depends on the solver path
    (compiled or numpy), which may not be the one the store was written on.
    """
    if not Path(path).is_dir():
        return None
    try:
        value = read_fingerprint(path).get("chunk_size")
    except SweepFileError:  # (refused, naming the store, when it is opened for writing)
        return None
    return value if type(value) is int and value >= 1 else None


def _json(value):
    """``value`` as JSON would give it back (tuples as lists, floats as they round-trip)."""
    return json.loads(json.dumps(value))


class ZarrStore:
    """A study's Zarr store, opened for writing: created, or resumed when it holds the same study."""

    def __init__(self, path: str | os.PathLike, study: Study, kind: str):
        import zarr

        self.path = Path(path)
        self.study = study
        self.variables, coords, attrs = layout(study)
        want = fingerprint(study, kind)
        self.fresh = not os.path.lexists(self.path)  # (a new store: no task is done, nothing to read)
        if not self.fresh:
            _check_same(self.path, _as_recorded(self.path, want, study))
        else:
            _check_room(self.path, study, self.variables)
            self.fresh = _create(
                self.path, self.variables, coords, {**attrs, FINGERPRINT: want}, study.n_designs, study.n_blocks
            )
            if not self.fresh:  # another run created it as this one was laying it out: resumed, if the same study
                try:
                    _check_same(self.path, want)
                except SweepFileError as exc:
                    reason = str(exc).removeprefix(f"{self.path}: ")
                    raise SweepFileError(
                        f"another run created it at the same moment; {reason}", str(self.path)
                    ) from None
        group: Any = zarr.open_group(str(self.path), mode="r+")
        self.arrays: dict[str, Any] = {name: group[name] for name, v in self.variables.items() if v.per_task}
        self.records: Any = group[f"{PROGRESS}/{RECORDS}"]
        if self.records.shape != (study.n_designs, study.n_blocks, len(SUMS)):
            raise SweepFileError("the store's task records do not match its study: it is damaged", str(self.path))

    def done(self) -> np.ndarray:
        """Which tasks have their record, (n_designs, n_blocks) booleans (read once: a resume reads every
        record, a new store none)."""
        shape = (self.study.n_designs, self.study.n_blocks)
        return np.zeros(shape, bool) if self.fresh else ~np.isnan(np.asarray(self.records[...])[..., -1])

    def write(self, result: BlockResult) -> None:
        """The task's maps, then its record (which marks it done)."""
        region = self.study.region(result.design, result.block)
        for name, values in result.arrays.items():
            self.arrays[name][region] = values
        self.records[result.design, result.block] = result.sums

    def finish(self) -> bool:
        """Write the figures of merit and consolidate the metadata once every task is done; whether it is."""
        import zarr

        records = np.asarray(self.records[...])
        if np.isnan(records[..., -1]).any():
            return False
        found = merits(records.reshape(self.study.design_shape + records.shape[1:]))
        group: Any = zarr.open_group(str(self.path), mode="r+")
        for name, v in self.variables.items():
            if not v.per_task:
                group[name][...] = found[name]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # consolidated metadata is not (yet) part of the Zarr 3 spec
            zarr.consolidate_metadata(str(self.path))
        return True


def _check_room(path: Path, study: Study, variables: dict[str, Variable]) -> None:
    """Refuse, before creating it, a store that would not fit on its disk (its arrays uncompressed)."""
    needed = sum(float(np.prod(v.shape, dtype=np.float64)) * np.dtype(v.dtype).itemsize for v in variables.values())
    needed += 8.0 * study.n_designs * study.n_blocks * len(SUMS)
    try:
        free = float(shutil.disk_usage(path.resolve().parent).free)
    except OSError:
        return
    if needed > free:
        raise SweepFileError(
            f"the store would take up to {needed / 2**30:.3g} GiB and {free / 2**30:.3g} GiB are free on its disk; "
            "use a smaller grid, keep fewer maps (--merits-only), or write it elsewhere",
            str(path),
        )


def _as_recorded(path: Path, want: dict, study: Study) -> dict:
    """``want`` without its ``locked`` entry where the store at ``path`` records none (written before joints a
    zero range locks were recorded) and no design of the study gives them a zero range (the same cells either
    way: the store is resumed)."""
    if "locked" not in want:
        return want
    try:
        recorded = read_fingerprint(path)
    except SweepFileError:  # (refused by _check_same, saying why)
        return want
    if "locked" in recorded or study.locks_any():
        return want
    return {k: v for k, v in want.items() if k != "locked"}


def _check_same(path: Path, want: dict) -> None:
    """Refuse a store of another study (one line naming what differs) or a folder that is not a store."""
    have = dict(read_fingerprint(path))
    if "options" in have:  # (an older store recorded the options as given: --motion 1t2r)
        have["options"] = _json(spec_key(have["options"]))
    # (the order of the grid's axes and of the design arguments lays out the maps: a dict's == ignores it)
    reordered = [k for k in ("grid", "params") if _names(have.get(k)) != _names(want.get(k))]
    if have == want and not reordered:
        return
    differs = [k for k in [*want, *(k for k in have if k not in want)] if not _same_entry(k, have.get(k), want.get(k))]
    if not differs and not reordered and have.keys() == want.keys():
        return
    for k in reordered:  # (the same names in another order: said so, with both orders)
        if set(_names(have.get(k))) == set(_names(want.get(k))):
            differs = [d for d in differs if d != k] + [f"{k} order"]
    differs = differs or ["its layout"]
    if ("grid" in differs or "grid order" in differs) and "block" in differs:
        differs.remove("block")  # the blocks follow the grid
    words = {
        "kind": "it is of another kind",
        "model_sha256": "the model differs",
        "args": "the --arg values differ",
        "params": "the design arguments differ",
        "grid": "the grid differs",
        "options": "the J_pa options differ",
        "maps": "what is kept differs (--merits-only)",
        "block": "the block size differs",
        "chunk_size": "the batch size (--chunk) differs",
        "locked": "a design gives joints a zero range, which locks them: the store was written when it left them "
        "unlimited",
        "grid order": "the grid's axes are in another order (recorded "
        f"{' '.join(_names(have.get('grid')))}, given {' '.join(_names(want.get('grid')))})",
        "params order": "the design arguments are in another order (recorded "
        f"{' '.join(_names(have.get('params')))}, given {' '.join(_names(want.get('params')))})",
    }
    if "chunk_size" in differs:  # (what to give to resume: the batch size the store was written with)
        words["chunk_size"] = (
            f"the batch size differs: recorded --chunk {have.get('chunk_size')}, given {want['chunk_size']}: "
            f"give --chunk {have.get('chunk_size')} to resume"
        )
    what = "; ".join(words.get(k, k) for k in differs)
    raise SweepFileError(
        f"holds another study ({what}); remove it or write to another store to start a new one", str(path)
    )


def _names(entry: Any) -> list[str]:
    """The names of a fingerprint's grid or design arguments, in their order ([] where there are none)."""
    return [str(k) for k in entry] if isinstance(entry, dict) else []


ROUNDING = 1e-12
"""Grid and design values that differ by less than this (relative to the axis's largest value) are the same.
The grid writes 0.0 for a value that is zero but for linspace rounding; a store written before that keeps
the rounded value (1e-17), and resumes."""


def _same_entry(key: str, have: Any, want: Any) -> bool:
    """Whether one fingerprint entry matches: exactly, or for the grid, the design values and the J_pa options'
    numbers (``p``, ``beta``: ``--p 9mm`` is 0.009000000000000001 m, ``--p 0.009`` 0.009) to rounding."""
    if have == want:
        return True
    if key not in ("grid", "params", "options") or not isinstance(have, dict) or not isinstance(want, dict):
        return False
    if have.keys() != want.keys():
        return False
    if key == "options":
        return all(have[k] == v or _close_numbers(have[k], v) for k, v in want.items())
    # (each axis a list of numbers: a damaged or foreign fingerprint's other values differ)
    return all(isinstance(have[name], list) and _close_numbers(have[name], values) for name, values in want.items())


def _close_numbers(have: Any, want: Any) -> bool:
    """Two numbers, or two lists of numbers of one length, equal to rounding (:data:`ROUNDING` of the largest)."""
    old, new = (v if isinstance(v, list) else [v] for v in (have, want))
    if len(old) != len(new) or not all(
        isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in old + new
    ):
        return False
    scale = max((abs(v) for v in new), default=0.0)
    return all(abs(a - b) <= ROUNDING * max(scale, 1e-300) for a, b in zip(old, new))


def read_fingerprint(path: str | os.PathLike, output: bool = True) -> dict:
    """The ``pkm_dhj_store`` attribute of a store (``output``: one to be written, else one to be read).

    Raises:
        SweepFileError: the folder is not a Zarr store written by pkm-dhj.
    """
    import zarr

    try:
        group = zarr.open_group(str(path), mode="r")
        value = dict(group.attrs).get(FINGERPRINT)
    except Exception:  # zarr raises several kinds on a folder that is not a store
        value = None
    if not isinstance(value, dict):
        what = "remove it or choose another name" if output else "give a store written by 'pkm-dhj sweep' or 'design'"
        raise SweepFileError(f"exists and is not a Zarr store of pkm-dhj; {what}", str(path))
    return value


def _create(path: Path, variables: dict[str, Variable], coords: dict, attrs: dict, designs: int, blocks: int) -> bool:
    """Write an empty store (coordinates, arrays, records) in a temporary folder, then rename it into place;
    whether it was (False: another run, started at the same moment, put its own store there first, which is left
    as it is: the caller resumes it, or refuses it when it holds another study)."""
    import xarray as xr
    import zarr

    temporary = Path(tempfile.mkdtemp(prefix=f".{path.stem}.", suffix=".part.zarr", dir=path.resolve().parent))
    try:
        xr.Dataset(coords=coords, attrs=attrs).to_zarr(str(temporary), mode="w", zarr_format=3, consolidated=False)
        group = zarr.open_group(str(temporary), mode="r+")
        for name, v in variables.items():
            group.create_array(
                name,
                shape=v.shape,
                chunks=v.chunks,
                dtype=v.dtype,
                fill_value=v.fill,
                dimension_names=v.dims,
                attributes=v.attrs,
            )
        progress = group.create_group(PROGRESS)
        progress.create_array(
            RECORDS, shape=(designs, blocks, len(SUMS)), chunks=(1, 1, len(SUMS)), dtype="float64", fill_value=np.nan
        )
        try:
            os.rename(temporary, path)
        except OSError:
            if not (os.path.isdir(path) and not os.path.islink(path)):  # (not a race: the folder cannot be renamed)
                raise
            shutil.rmtree(temporary, ignore_errors=True)
            return False
    except BaseException:
        shutil.rmtree(temporary, ignore_errors=True)
        raise
    return True


def progress_of(path: str | os.PathLike) -> tuple[int, int]:
    """Tasks done and tasks in all of a store."""
    done = ~np.isnan(records_of(path)[..., -1])
    return int(done.sum()), int(done.size)


def records_of(path: str | os.PathLike) -> np.ndarray:
    """The task records of a store, (n_designs, n_blocks, len(SUMS)); NaN where a task is not done."""
    import zarr

    records: Any = zarr.open_group(str(path), mode="r")[f"{PROGRESS}/{RECORDS}"]
    return np.asarray(records[...])


def _consolidated(path: str | os.PathLike) -> bool:
    """Whether a store's metadata was consolidated: :meth:`ZarrStore.finish` does that last, after the figures
    of merit (a run stopped after its last task but before that has every task done and no merits)."""
    try:
        root = json.loads((Path(path) / "zarr.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(root, dict) and isinstance(root.get("consolidated_metadata"), dict)


def open_store(path: str | os.PathLike):
    """A whole store as an ``xarray.Dataset`` (lazy, Dask arrays), with its fingerprint in ``attrs``.

    Raises:
        SweepFileError: not a pkm-dhj store, or not finished (with how many tasks are done).
    """
    import xarray as xr

    if not Path(path).is_dir():
        raise SweepFileError("no such Zarr store", str(path))
    read_fingerprint(path, output=False)
    done, total = progress_of(path)
    if done < total or not _consolidated(path):
        merits = "" if done < total else ", its figures of merit not written"
        raise SweepFileError(
            f"the store is not finished ({done} of {total} tasks done{merits}); rerun the command that made it",
            str(path),
        )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return xr.open_zarr(str(path))


__all__ = [
    "ZarrStore",
    "check_store_path",
    "fingerprint",
    "open_store",
    "progress_of",
    "read_fingerprint",
    "records_of",
]
