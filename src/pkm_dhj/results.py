"""The sweep dataset: its schema (variables, coordinates, attributes), NetCDF I/O and figures of merit.

A sweep is an ``xarray.Dataset`` labelled by the task coordinates, in SI
units: ``kappa``, ``singular_values``, ``status`` (codes of
:data:`pkm_dhj.analysis.STATUS`), ``residual``, ``joints`` and ``pose``, with
attributes recording the model (path, SHA-256), the J_pa settings and units.
"""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any

import numpy as np

from .analysis import STATUS, DhjSpec, make_spec

if TYPE_CHECKING:
    from .mechanism import Mechanism


def coordinate_attrs(name: str) -> dict:
    """CF attributes of a task coordinate (or of the pose index of a pose list)."""
    if name == "sample":
        return {"units": "1", "long_name": "pose index"}
    return {"units": "m" if name in ("x", "y", "z") else "rad", "long_name": f"task coordinate {name}"}


def make_dataset(mech: Mechanism, spec: DhjSpec, axes, shape, arrays):
    """The sweep dataset from the result arrays (kappa, singular values, status, residual, joints, pose)."""
    import xarray as xr

    from . import __version__

    kappa, sv, status, residual, joints, pose = arrays
    dims = tuple(a.name for a in axes)
    coords: dict[str, tuple] = {a.name: (a.name, a.values, coordinate_attrs(a.name)) for a in axes}
    coords["singular_value"] = ("singular_value", np.arange(1, mech.f + 1))
    coords["joint"] = ("joint", np.array(mech.dof_names, dtype=object))
    coords["pose_coordinate"] = ("pose_coordinate", np.array(mech.pose_coordinates, dtype=object))
    unit = spec.units.unit
    data = {
        "kappa": (dims, kappa.reshape(shape), {"long_name": "condition number of J_pa", "units": "1"}),
        "singular_values": (
            dims + ("singular_value",),
            sv.reshape(shape + (mech.f,)),
            {"long_name": "singular values of J_pa, descending", "units": unit},
        ),
        "status": (
            dims,
            status.reshape(shape),
            {
                "long_name": "cell status",
                "flag_values": np.arange(len(STATUS), dtype=np.int8),
                "flag_meanings": " ".join(STATUS),
            },
        ),
        "residual": (dims, residual.reshape(shape), {"long_name": "largest closure residual", "units": "m or rad"}),
        "joints": (
            dims + ("joint",),
            joints.reshape(shape + (joints.shape[1],)),
            {"long_name": "joint values (displacement from q = 0)", "units": "m or rad"},
        ),
        "pose": (
            dims + ("pose_coordinate",),
            pose.reshape(shape + (6,)),
            {"long_name": "platform pose: O' position and orientation angles", "units": "m, rad"},
        ),
    }
    attrs = {
        "title": f"kappa(J_pa) of {mech.name}",
        "model": os.path.abspath(mech.source) if os.path.exists(mech.source) else mech.source,
        "model_name": mech.name,
        "model_sha256": mech.digest,
        "task_coordinates": " ".join(mech.task),
        "orientation": mech.orientation,
        "method": spec.method,
        "rows": " ".join(spec.rows),
        "rows_chosen_by": spec.chosen_by,
        "independent": spec.independent if spec.method == "eq14" else "",
        "dimensionless": int(spec.units.dimensionless),
        "J_pa_units": unit,
        "units_note": spec.units.note,
        **(
            {"p": spec.p, "p_units": "m", "beta": np.array(spec.beta), "beta_from": spec.beta_from}
            if spec.method == "eq12"
            else {}
        ),
        "pkm_dhj_version": __version__,
        "Conventions": "CF-1.8",
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def spec_of(mech: Mechanism, ds) -> DhjSpec:
    """The J_pa settings a sweep was made with, rebuilt from its attributes."""
    attrs = ds.attrs
    method = str(attrs.get("method", "")) or None
    if method == "eq14":
        return make_spec(mech, method="eq14", independent=str(attrs.get("independent") or "translation"))
    rows = str(attrs.get("rows", "")).split() or None
    beta = attrs.get("beta")
    return make_spec(
        mech,
        method=method,
        rows=rows,
        p=float(attrs["p"]) if "p" in attrs else None,
        beta=None if beta is None else [float(b) for b in np.atleast_1d(beta)],
    )


def save(ds, path) -> None:
    """Write a sweep to NetCDF (netCDF4 format), atomically: a previous file is replaced only by a whole new one."""
    from .files import atomic_output

    try:
        with atomic_output(path) as temporary:
            try:
                ds.to_netcdf(temporary, engine="netcdf4")
            except BaseException:
                _close_netcdf_files()  # an interrupted write leaves its file open; closed, it can be removed
                raise
    except (OSError, RuntimeError, ValueError) as exc:  # netCDF4 reports a full disk as "HDF error"
        import shutil

        from .errors import SweepFileError

        free = shutil.disk_usage(os.path.dirname(os.path.abspath(path))).free
        raise SweepFileError(
            f"cannot write the sweep ({exc}; {free / 1e6:.3g} MB free there); any previous file is unchanged",
            str(path),
        ) from None


def _close_netcdf_files() -> None:
    """Close the files xarray keeps open (an interrupted ``to_netcdf`` leaves its target among them)."""
    import contextlib

    from xarray.backends.file_manager import FILE_CACHE

    for key in list(FILE_CACHE.keys()):
        with contextlib.suppress(Exception):
            FILE_CACHE[key].close()
    FILE_CACHE.clear()


def open_sweep(path):
    """Open a saved sweep (NetCDF, or a finished Zarr store) as an ``xarray.Dataset`` (loaded into memory),
    checked by :func:`check_sweep`.

    Raises:
        SweepFileError: naming the file: missing, unreadable, not a sweep, or damaged.
    """
    import xarray as xr

    from .errors import PkmError, SweepFileError

    if not os.path.exists(path):
        raise SweepFileError("no such sweep file", str(path))
    if os.path.isdir(path):  # a Zarr store streamed by 'pkm-dhj sweep -o NAME.zarr'
        return _open_sweep_store(path)
    read = _read_in_a_child(path)
    if isinstance(read, str):
        raise SweepFileError(f"cannot read it as a sweep: the file is damaged ({read})", str(path))
    try:
        if read is not None:  # the child's dataset, or the error its read raised
            loaded, error = read
            if error is not None:
                raise error
            ds = loaded
        else:
            with xr.open_dataset(path, engine="netcdf4") as ds:
                ds = ds.load()
    except FileNotFoundError:
        raise SweepFileError("no such sweep file", str(path)) from None
    except PkmError:
        raise
    except Exception as exc:  # netCDF4 and xarray raise many kinds on a file that is not theirs
        text = " ".join(str(exc).split())[:300] or type(exc).__name__
        message = f"cannot read it as a sweep (NetCDF written by 'pkm-dhj sweep'): {text}"
        raise SweepFileError(message, str(path)) from None
    check_sweep(ds, str(path))
    return ds


def _open_sweep_store(path):
    """A finished Zarr store of a sweep, loaded and checked as a NetCDF sweep is."""
    from .errors import SweepFileError
    from .stores import FINGERPRINT, open_store

    ds = open_store(path)
    if ds.attrs[FINGERPRINT].get("kind") != "sweep":
        raise SweepFileError("is a design study's store, not a sweep's ('pkm-dhj plot' draws it)", str(path))
    ds = ds.load()
    check_sweep(ds, str(path))
    return ds


READ_TIMEOUT = 120.0  # [s] a sweep file whose reading takes longer is taken for damaged


def _read_in_a_child(path, timeout: float = READ_TIMEOUT):
    """Read the file in a forked child, which hands the loaded dataset (or the error its read raised) back
    through a pipe: ``(dataset, None)`` or ``(None, error)``; why it could not (a crash or a hang) as a string;
    None without ``os.fork`` (the caller reads the file itself).

    The HDF5 library under netCDF4 can crash or loop on a damaged file, or be left in a state in which a
    later read crashes: the child takes that risk instead of the command, which never reads the file with
    it (a check in a child followed by a read of its own still crashed the parent now and then).
    """
    if not hasattr(os, "fork"):
        return None
    import pickle
    import select
    import signal
    import time

    import xarray as xr

    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: read, send, and leave at once whatever happens
        try:
            os.close(read_end)
            import faulthandler

            faulthandler.disable()  # a crash of the child is the parent's to report
            quiet = os.open(os.devnull, os.O_WRONLY)
            os.dup2(quiet, 1)
            os.dup2(quiet, 2)
            result: tuple[Any, Exception | None]
            try:
                with xr.open_dataset(path, engine="netcdf4") as ds:
                    result = (ds.load(), None)
            except Exception as exc:  # (reported by the parent, as its own read's would be)
                result = (None, exc if _picklable(exc) else RuntimeError(str(exc)))
            with os.fdopen(write_end, "wb") as out:
                pickle.dump(result, out, protocol=pickle.HIGHEST_PROTOCOL)
        except BaseException:
            pass
        os._exit(0)
    os.close(write_end)
    chunks: list[bytes] = []
    deadline, done, status = time.monotonic() + timeout, 0, 0
    try:
        while True:
            left = deadline - time.monotonic()
            ready, _, _ = select.select([read_end], [], [], max(left, 0.0))
            if not ready:
                return f"reading it did not end within {timeout:g} s"
            chunk = os.read(read_end, 1 << 20)
            if not chunk:  # the child closed its end: it is done sending
                done, status = os.waitpid(pid, 0)
                break
            chunks.append(chunk)
    finally:
        os.close(read_end)
        if not done:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
    if os.WIFSIGNALED(status):
        return f"the NetCDF library crashed reading it, signal {os.WTERMSIG(status)}"
    try:
        return pickle.loads(b"".join(chunks))
    except Exception:
        return "its reader ended without a result"


def _picklable(exc: BaseException) -> bool:
    import pickle

    try:
        pickle.loads(pickle.dumps(exc))
        return True
    except Exception:
        return False


SWEEP_VARIABLES = ("kappa", "singular_values", "status", "residual", "joints", "pose")


def check_sweep(ds, path: str | None = None) -> None:
    """Refuse a dataset that is not a whole, consistent sweep: nothing is drawn from a foreign or tampered file.

    Checked: the variables of :func:`make_dataset` and their dimensions, a
    finite coordinate for every dimension and task coordinate, integer status
    codes of :data:`~pkm_dhj.analysis.STATUS`, finite kappa >= 1, singular
    values, joints and pose in every ok cell, and the attributes a reader uses
    (``model_sha256``, ``task_coordinates``, ``orientation``, ``method``, ``p``, ``beta``).

    Raises:
        SweepFileError: naming the file and the first problem found.
    """
    from .errors import SweepFileError
    from .rotations import ORIENTATIONS

    def refuse(problem: str):
        return SweepFileError(f"not a pkm-dhj sweep, or a damaged one: {problem}", path)

    missing = [v for v in SWEEP_VARIABLES if v not in ds.data_vars]
    if missing:
        raise refuse(f"it has no variable {', '.join(missing)}")
    kappa = ds["kappa"]
    dims = tuple(str(d) for d in kappa.dims)
    if not dims or kappa.size == 0:
        raise refuse("kappa has no cells")
    inner = {"singular_values": "singular_value", "joints": "joint", "pose": "pose_coordinate"}
    for name in SWEEP_VARIABLES:
        want = dims + ((inner[name],) if name in inner else ())
        got = tuple(str(d) for d in ds[name].dims)
        if got != want:
            raise refuse(f"variable {name} has the dimensions ({', '.join(got)}), expected ({', '.join(want)})")
        if name != "status" and ds[name].dtype.kind != "f":
            raise refuse(f"variable {name} is of type {ds[name].dtype}, not floating point")
    if ds["pose"].sizes["pose_coordinate"] != 6:
        raise refuse("variable pose needs 6 pose coordinates")
    if ds["singular_values"].sizes["singular_value"] < 1:
        raise refuse("there are no singular values")
    for name in dims + ("joint", "pose_coordinate"):
        if name not in ds.coords:
            raise refuse(f"it has no coordinate {name}")
    names = str(ds.attrs.get("task_coordinates", " ".join(dims))).split()
    for name in [d for d in dims if d != "sample"] + [n for n in names if n not in dims]:
        if name not in ds.coords:
            raise refuse(f"it has no coordinate {name}")
        values = ds.coords[name]
        if not set(values.dims) <= set(dims) or values.dtype.kind not in "fiu":
            raise refuse(f"coordinate {name} is not a number along the sweep's dimensions")
        if not np.all(np.isfinite(np.asarray(values.values, float))):
            raise refuse(f"coordinate {name} has values that are not finite")
    status = ds["status"]
    if status.dtype.kind not in "iu":
        raise refuse(f"variable status is of type {status.dtype}, not integer codes")
    codes = np.asarray(status.values)
    if codes.min() < 0 or codes.max() >= len(STATUS):
        raise refuse(f"variable status has codes outside 0 to {len(STATUS) - 1} ({', '.join(STATUS)})")
    ok = codes == 0
    k = np.asarray(kappa.values)[ok]
    if not np.all(np.isfinite(k) & (k >= 1.0 - 1e-12)):
        bad = k[~(np.isfinite(k) & (k >= 1.0 - 1e-12))][0]
        raise refuse(f"a cell of status ok has kappa {bad}, not a condition number (finite, at least 1)")
    for name in ("singular_values", "joints", "pose"):
        values = np.asarray(ds[name].values)[ok]
        if not np.all(np.isfinite(values)):
            raise refuse(f"a cell of status ok has {name} that are not finite")
    if not np.all(np.asarray(ds["singular_values"].values)[ok] >= 0):
        raise refuse("a cell of status ok has a negative singular value")
    attrs = ds.attrs
    digest = str(attrs.get("model_sha256", ""))
    if len(digest) != 64 or any(c not in "0123456789abcdef" for c in digest):
        raise refuse("it has no model_sha256 attribute (the SHA-256 of the model it was made with)")
    if str(attrs.get("orientation", "zxz")) not in ORIENTATIONS:
        raise refuse(
            f"attribute orientation is '{str(attrs.get('orientation'))[:40]}', not one of {sorted(ORIENTATIONS)}"
        )
    if str(attrs.get("method", "eq12")) not in ("eq12", "eq14"):
        raise refuse(f"attribute method is '{str(attrs.get('method'))[:40]}', not eq12 or eq14")
    try:
        p = float(attrs["p"]) if "p" in attrs else 1.0
        beta = np.asarray(attrs["beta"], float).ravel() if "beta" in attrs else np.zeros(3)
    except (TypeError, ValueError):
        raise refuse("attribute p or beta is not a number") from None
    if not (math.isfinite(p) and p > 0) or beta.shape != (3,) or not np.all(np.isfinite(beta)):
        raise refuse("attribute p must be a positive length and beta three finite angles")


def figures_of_merit(ds) -> dict[str, float]:
    """Global indices over the cells that are ok.

    ``mean_kappa``, ``worst_kappa``, ``best_kappa``, and the global conditioning
    index ``gci`` = workspace mean of 1/kappa (over the grid cells; cells are
    equally weighted), plus the fraction of cells that failed.
    """
    kappa = np.asarray(ds["kappa"].values, float).ravel()
    ok = np.asarray(ds["status"].values).ravel() == 0
    values = kappa[ok]
    if values.size == 0:
        return {
            "mean_kappa": math.nan,
            "worst_kappa": math.nan,
            "best_kappa": math.nan,
            "gci": math.nan,
            "failed_fraction": 1.0,
            "cells": int(kappa.size),
        }
    return {
        "mean_kappa": float(values.mean()),
        "worst_kappa": float(values.max()),
        "best_kappa": float(values.min()),
        "gci": float((1.0 / values).mean()),
        "failed_fraction": float(1.0 - ok.mean()),
        "cells": int(kappa.size),
    }


__all__ = ["coordinate_attrs", "make_dataset", "spec_of", "save", "open_sweep", "check_sweep", "figures_of_merit"]
