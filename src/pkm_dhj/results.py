"""The sweep dataset: its schema (variables, coordinates, attributes), NetCDF I/O and figures of merit.

A sweep is an ``xarray.Dataset`` labelled by the task coordinates, in SI
units: ``kappa``, ``singular_values``, ``status`` (codes of
:data:`pkm_dhj.analysis.STATUS`), ``residual``, ``joints`` and ``pose``, with
attributes recording the model (path, SHA-256), the J_pa settings and units.
"""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING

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
    """Open a saved sweep as an ``xarray.Dataset`` (loaded into memory)."""
    import xarray as xr

    from .errors import SweepFileError

    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            return ds.load()
    except FileNotFoundError:
        raise SweepFileError("no such sweep file", str(path)) from None
    except (OSError, ValueError) as exc:
        message = f"cannot read it as a sweep (NetCDF written by 'pkm-dhj sweep'): {exc}"
        raise SweepFileError(message, str(path)) from None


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


__all__ = ["coordinate_attrs", "make_dataset", "spec_of", "save", "open_sweep", "figures_of_merit"]
