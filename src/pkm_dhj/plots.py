"""Figures of sweeps (matplotlib): conditioning maps with labelled colour bars.

* :func:`plot_tilt_disc`: kappa over the tilt disc ``theta_x = theta cos psi``,
  ``theta_y = theta sin psi`` of a (z, theta, psi) sweep, one panel per z
  (the paper's Fig. 4).
* :func:`plot_xy_maps`: kappa over x, y of an (x, y, z) sweep, one panel per z,
  optionally clipped to a cylinder (the paper's Fig. 6).
* :func:`plot_sweep`: picks one of the above from the sweep's coordinates, or
  draws 2-D slices of the first two grid axes.

Failed cells (status other than ok) are drawn in grey and counted in the title.
"""

from __future__ import annotations

import numpy as np

FAILED_COLOUR = "#b0b0b0"
CMAP = "viridis"


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _panel_indices(n: int, panels: int) -> list[int]:
    return sorted(set(np.linspace(0, n - 1, min(panels, n)).round().astype(int).tolist()))


def _title(ds) -> str:
    rows = ds.attrs.get("rows", "")
    how = f"eq. 12, rows {rows}" if ds.attrs.get("method") == "eq12" else "eq. 14"
    return f"kappa(J_pa) of {ds.attrs.get('model_name', '?')} ({how})"


def _colour_limits(kappa: np.ndarray) -> tuple[float, float]:
    finite = kappa[np.isfinite(kappa)]
    if finite.size == 0:
        return 1.0, 2.0
    lo, hi = float(finite.min()), float(finite.max())
    return lo, hi if hi > lo else lo + 1e-9


def plot_tilt_disc(ds, path=None, z_panels: int = 3, figsize=None):
    """Fig. 4 style maps of a sweep with dimensions (z, theta, psi).

    Returns the matplotlib figure; saves it to ``path`` when given.
    """
    plt = _pyplot()
    d = ds.transpose("z", "theta", "psi", ...)
    kappa = np.asarray(d["kappa"].values, float)
    status = np.asarray(d["status"].values)
    theta = np.degrees(d["theta"].values)
    psi = d["psi"].values
    T, P = np.meshgrid(theta, psi, indexing="ij")
    X, Y = T * np.cos(P), T * np.sin(P)
    idx = _panel_indices(kappa.shape[0], z_panels)
    vmin, vmax = _colour_limits(kappa[idx])
    fig, axes = plt.subplots(
        1, len(idx), figsize=figsize or (4.2 * len(idx) + 1.2, 4.4), squeeze=False, constrained_layout=True
    )
    mesh = None
    for ax, k in zip(axes[0], idx):
        failed = status[k] != 0
        if failed.any():
            ax.scatter(X[failed], Y[failed], s=6, c=FAILED_COLOUR, label="failed", zorder=3)
        mesh = ax.pcolormesh(X, Y, np.ma.masked_invalid(kappa[k]), shading="gouraud", cmap=CMAP, vmin=vmin, vmax=vmax)
        ax.contour(X, Y, kappa[k], levels=8, colors="k", linewidths=0.4, alpha=0.5)
        ax.set_aspect("equal")
        ax.set_xlabel("theta_x = theta cos psi [deg]")
        ax.set_ylabel("theta_y = theta sin psi [deg]")
        z_mm = 1000 * float(d["z"].values[k])
        ax.set_title(f"z = {z_mm:.1f} mm" + (f", {int(failed.sum())} failed" if failed.any() else ""))
    cbar = fig.colorbar(mesh, ax=axes[0].tolist(), shrink=0.85)
    cbar.set_label(
        "kappa(J_pa) [-]"
        if ds.attrs.get("dimensionless", 1)
        else f"kappa(J_pa) [-] (J_pa in {ds.attrs.get('J_pa_units')})"
    )
    fig.suptitle(_title(ds))
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig


def plot_xy_maps(ds, path=None, z_panels: int = 3, radius: float | None = None, figsize=None):
    """Fig. 6 style maps of a sweep with dimensions (x, y, z), clipped to ``radius`` [m]."""
    plt = _pyplot()
    d = ds.transpose("z", "x", "y", ...)
    kappa = np.array(d["kappa"].values, float)
    status = np.asarray(d["status"].values)
    x_mm, y_mm = 1000 * d["x"].values, 1000 * d["y"].values
    X, Y = np.meshgrid(x_mm, y_mm, indexing="ij")
    cell = max(np.ptp(x_mm) / max(1, len(x_mm) - 1), np.ptp(y_mm) / max(1, len(y_mm) - 1))
    inside = np.ones_like(X, bool) if radius is None else np.hypot(X, Y) <= 1000 * radius + 1e-9
    near = np.ones_like(X, bool) if radius is None else np.hypot(X, Y) <= 1000 * radius + 1.5 * cell
    kappa[:, ~near] = np.nan  # cells just outside the cylinder are kept to draw up to its edge
    idx = _panel_indices(kappa.shape[0], z_panels)
    vmin, vmax = _colour_limits(np.where(inside, kappa, np.nan)[idx])
    fig, axes = plt.subplots(
        1, len(idx), figsize=figsize or (4.2 * len(idx) + 1.2, 4.4), squeeze=False, constrained_layout=True
    )
    mesh = None
    for ax, k in zip(axes[0], idx):
        failed = (status[k] != 0) & inside
        mesh = ax.pcolormesh(X, Y, np.ma.masked_invalid(kappa[k]), shading="gouraud", cmap=CMAP, vmin=vmin, vmax=vmax)
        lines = ax.contour(X, Y, np.ma.masked_invalid(kappa[k]), levels=8, colors="k", linewidths=0.4, alpha=0.5)
        if radius is not None:
            from matplotlib.patches import Circle

            edge = Circle((0, 0), 1000 * radius, transform=ax.transData, fill=False, color="k", lw=0.8)
            ax.add_patch(edge)
            mesh.set_clip_path(edge)
            lines.set_clip_path(edge)
        if failed.any():
            ax.scatter(X[failed], Y[failed], s=6, c=FAILED_COLOUR, zorder=3)
        ax.set_aspect("equal")
        ax.set_xlabel("x of O' [mm]")
        ax.set_ylabel("y of O' [mm]")
        ax.set_title(
            f"z = {1000 * float(d['z'].values[k]):.1f} mm" + (f", {int(failed.sum())} failed" if failed.any() else "")
        )
    cbar = fig.colorbar(mesh, ax=axes[0].tolist(), shrink=0.85)
    cbar.set_label("kappa(J_pa) [-]")
    fig.suptitle(_title(ds))
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig


def plot_slices(ds, path=None, panels: int = 3):
    """kappa over the first two grid axes, one panel per value of the third (if any)."""
    plt = _pyplot()
    dims = [d for d in ds["kappa"].dims]
    if len(dims) == 1:
        fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
        x = ds[dims[0]].values
        ax.plot(x, ds["kappa"].values, ".-")
        ax.set_xlabel(f"{dims[0]} [{ds[dims[0]].attrs.get('units', '')}]")
        ax.set_ylabel("kappa(J_pa) [-]")
        fig.suptitle(_title(ds))
        if path is not None:
            fig.savefig(path, dpi=130)
        return fig
    a, b = dims[:2]
    rest = dims[2:]
    d = ds.transpose(*(rest + [a, b]), ...)
    kappa = np.asarray(d["kappa"].values, float).reshape((-1, len(ds[a]), len(ds[b])))
    idx = _panel_indices(kappa.shape[0], panels)
    vmin, vmax = _colour_limits(kappa[idx])
    fig, axes = plt.subplots(1, len(idx), figsize=(4.2 * len(idx) + 1.2, 4.2), squeeze=False, constrained_layout=True)
    mesh = None
    for ax, k in zip(axes[0], idx):
        mesh = ax.pcolormesh(
            ds[b].values,
            ds[a].values,
            np.ma.masked_invalid(kappa[k]),
            cmap=CMAP,
            vmin=vmin,
            vmax=vmax,
            shading="nearest",
        )
        ax.set_xlabel(f"{b} [{ds[b].attrs.get('units', '')}]")
        ax.set_ylabel(f"{a} [{ds[a].attrs.get('units', '')}]")
        if rest:
            ax.set_title(f"slice {k}")
    fig.colorbar(mesh, ax=axes[0].tolist(), shrink=0.85).set_label("kappa(J_pa) [-]")
    fig.suptitle(_title(ds))
    if path is not None:
        fig.savefig(path, dpi=130)
    return fig


def plot_sweep(ds, path=None, panels: int = 3, radius: float | None = None):
    """The natural figure of a sweep, chosen from its dimensions.

    Raises:
        OptionError: the sweep has a single pose (nothing to map).
    """
    from .errors import OptionError

    sizes = dict(ds["kappa"].sizes)
    if set(sizes) == {"z", "theta", "psi"} and sizes["theta"] > 1 and sizes["psi"] > 1:
        return plot_tilt_disc(ds, path, panels)
    if set(sizes) == {"x", "y", "z"} and sizes["x"] > 1 and sizes["y"] > 1:
        return plot_xy_maps(ds, path, panels, radius)
    varying = ds.squeeze(drop=True) if any(n == 1 for n in sizes.values()) else ds
    if varying["kappa"].ndim == 0:
        raise OptionError("the sweep holds a single pose: there is nothing to map (use 'pkm-dhj kappa' for one pose)")
    if varying["kappa"].ndim >= 2 and min(varying["kappa"].shape[:2]) < 2:
        raise OptionError("a map needs at least two values along each of its first two axes")
    return plot_slices(varying, path, panels)
