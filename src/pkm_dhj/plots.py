"""Figures of sweeps (matplotlib): conditioning maps with labelled colour bars.

* :func:`plot_tilt_disc`: kappa over the tilt disc ``theta_x = theta cos psi``,
  ``theta_y = theta sin psi`` of a (z, theta, psi) sweep, one panel per z
  (the paper's Fig. 4).
* :func:`plot_xy_maps`: kappa over x, y of an (x, y, z) sweep, one panel per z,
  optionally clipped to a cylinder (the paper's Fig. 6).
* :func:`plot_slices`: kappa over the first two coordinates that vary (the
  first horizontal), one panel per value of the others; a line over the one
  coordinate that varies.
* :func:`plot_sweep`: picks one of the above from the coordinates that vary.
* :func:`plot_study`: the figures of merit of a design study over its design
  grid, the best design marked.

Every panel is titled with the values of the coordinates not on its axes (a
6-D Stewart sweep over x and y says ``z = 600 mm, roll = 0°, pitch = 0°,
yaw = 0°``).  Positions are drawn in mm, angles in degrees.

Colours come from :mod:`pkm_dhj.colours`, as in the browser viewer: the same
colour scale (viridis, linear, or log when kappa spans more than a factor of
100), and failed cells (status other than ok) in :data:`~pkm_dhj.colours.FAILED_RGB`,
with a legend entry and a count in the panel titles.  When no cell shown is ok
there is no colour bar (nothing to scale): the figure's title says so and which
statuses the cells have (``no cell is ok: every cell is joint-limit (27 cells)``),
and a warning repeats it (``pkm-dhj plot`` prints it).

A coarse tilt disc (psi more than 45° apart, or a single theta or psi) is drawn
cell by cell, each pose's cell an annular sector up to half-way to its
neighbours (failed cells tinted in the failed colour); finer ones are drawn
smoothly (Gouraud shading) with contour lines.

The figure's and the panels' titles are wrapped to the space they have,
measured on the rendered text: never cut at the figure's edges, whatever the
number of panels.

Texts are drawn as given: a ``$`` (the J_pa rows are named ``$1,10``) is never
read as matplotlib math text.
"""

from __future__ import annotations

import functools
import math
import warnings
from pathlib import Path

import numpy as np

from .colours import DEFAULT_CMAP, FAILED_RGB, ColourScale, Scale, colour_scale

DPI = 130
PANEL_SIZE = (4.2, 4.4)  # [in]
FAILED_MARKER_SIZE = 6
COARSE_PSI_STEP = math.radians(45.0)  # tilt discs with psi further apart than this are drawn cell by cell
ARC_STEP = math.radians(2.0)  # the arcs of a coarse disc's cells are drawn in steps of at most this
TITLE_MARGIN = 0.02  # share of the figure's width kept free of titles at each side
KAPPA_LABEL = "kappa(J_pa) [-]"


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _plain_text(function):
    """Build the figure with math text off: titles and labels holding ``$`` are shown as written."""

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        import matplotlib

        with matplotlib.rc_context({"text.parse_math": False}):
            return function(*args, **kwargs)

    return wrapper


# ----- texts -------------------------------------------------------------------


def _title(ds) -> str:
    rows = ds.attrs.get("rows", "")
    how = f"eq. 12, rows {rows}" if ds.attrs.get("method") == "eq12" else "eq. 14"
    return f"kappa(J_pa) of {ds.attrs.get('model_name', '?')} ({how})"


def _display(ds, name: str) -> tuple[float, str]:
    """Factor and unit a coordinate is drawn in: m as mm, rad as degrees, others as stored."""
    units = str(ds[name].attrs.get("units", "")) if name in ds.variables else ""
    if units == "m":
        return 1e3, "mm"
    if units == "rad":
        return 180.0 / math.pi, "deg"
    return 1.0, units


def _axis_label(ds, name: str) -> str:
    unit = _display(ds, name)[1]
    return f"{name} [{unit}]" if unit and unit != "1" else name


def _value_text(ds, name: str, value: float) -> str:
    """``"z = 636.4 mm"``, ``"roll = 0°"``."""
    factor, unit = _display(ds, name)
    shown = f"{float(value) * factor:.4g}"
    if unit == "deg":
        return f"{name} = {shown}°"
    return f"{name} = {shown}" + (f" {unit}" if unit and unit != "1" else "")


def _fixed_text(ds, names: list[str], index: tuple[int, ...]) -> str:
    """The values of the coordinates ``names`` at ``index`` (one index per name)."""
    return ", ".join(_value_text(ds, n, ds[n].values[i]) for n, i in zip(names, index, strict=True))


def _panel_title(fixed: str, failed: int) -> str:
    parts = [fixed] if fixed else []
    if failed:
        parts.append(f"{failed} failed")
    text = ", ".join(parts)
    if len(text) > 48 and fixed:  # a long list of fixed coordinates: lines of a few values, the failed count last
        lines, line = [], ""
        for item in fixed.split(", "):
            if line and len(line) + len(item) > 40:
                lines.append(line)
                line = ""
            line = f"{line}, {item}" if line else item
        lines.append(line)
        text = ",\n".join(lines) + (f"\n{failed} failed" if failed else "")
    return text


def _status_names(ds) -> list[str]:
    names = str(ds["status"].attrs.get("flag_meanings", "")).split()
    if not names:
        from .analysis import STATUS

        names = list(STATUS)
    return names


def _status_counts(ds, status: np.ndarray) -> str:
    """``"every cell is joint-limit"`` or ``"20 joint-limit, 7 unreachable"`` (most first)."""
    names = _status_names(ds)
    codes, counts = np.unique(np.asarray(status).ravel(), return_counts=True)
    named = [(int(c), names[int(k)] if 0 <= int(k) < len(names) else f"status {int(k)}") for k, c in zip(codes, counts)]
    named.sort(key=lambda item: -item[0])
    if len(named) == 1:
        return f"every cell is {named[0][1]}"
    return ", ".join(f"{c} {name}" for c, name in named)


def _no_ok_note(ds, shown_status: np.ndarray, shown_kappa: np.ndarray) -> str | None:
    """The note of a figure without a single ok cell shown (None when some cell shown has a kappa)."""
    if ((np.asarray(shown_status) == 0) & np.isfinite(shown_kappa)).any():
        return None
    status = np.asarray(ds["status"].values)
    n = int(status.size)
    if not ((status == 0) & np.isfinite(np.asarray(ds["kappa"].values, float))).any():
        return f"no cell is ok: {_status_counts(ds, status)} ({n} cells)"
    shown = int(np.asarray(shown_status).size)
    return f"no cell shown is ok: {_status_counts(ds, shown_status)} ({shown} of {n} cells shown)"


def _text_width(renderer, text: str, props) -> float:
    return renderer.get_text_width_height_descent(text, props, ismath=False)[0]


def _wrap_to(renderer, text: str, props, width: float) -> str:
    """``text`` with each of its lines broken to fit ``width`` pixels: after commas (between the values of a
    title) where it can, else at spaces, a word wider than the room at characters."""

    def fits(line: str) -> bool:
        return _text_width(renderer, line, props) <= width

    out: list[str] = []
    for paragraph in text.split("\n"):
        items = paragraph.split(", ")
        line = ""
        for k, item in enumerate(items):
            comma = "," if k < len(items) - 1 else ""  # a comma follows every item but the last
            candidate = f"{line}, {item}" if line else item
            if fits(candidate + comma):
                line = candidate
                continue
            if line:
                out.append(line + ",")
            line = item
            if not fits(line + comma):
                *full, line = _wrap_words(line, lambda text, comma=comma: fits(text + comma))
                out += full
        out.append(line)
    return "\n".join(out)


def _wrap_words(text: str, fits) -> list[str]:
    """``text`` broken at spaces, a word too wide for a line at characters, into lines that fit."""
    out: list[str] = []
    line = ""
    for word in text.split(" "):
        candidate = f"{line} {word}" if line else word
        if fits(candidate) or not candidate:
            line = candidate
            continue
        if line:
            out.append(line)
        line = word
        while len(line) > 1 and not fits(line):  # one word wider than the room
            cut = len(line) - 1
            while cut > 1 and not fits(line[:cut]):
                cut -= 1
            out.append(line[:cut])
            line = line[cut:]
    out.append(line)
    return out


def _fit_titles(fig) -> None:
    """Wrap the figure's title to its width and each panel's title to the room about its panel.

    The layout is made first (constrained layout places the panels), then each
    title's lines are measured with the renderer: a panel's title may take the
    width about its panel's centre up to half-way to the next panel and to the
    figure's margins.
    """
    renderer = fig.canvas.get_renderer()
    fig.draw_without_rendering()
    width = fig.bbox.width
    margin = TITLE_MARGIN * width
    suptitle = getattr(fig, "_suptitle", None)
    if suptitle is not None and suptitle.get_text():
        suptitle.set_text(_wrap_to(renderer, suptitle.get_text(), suptitle.get_fontproperties(), width - 2 * margin))
    titled = [ax for ax in fig.axes if ax.get_title()]
    centres = [0.5 * (ax.bbox.x0 + ax.bbox.x1) for ax in titled]
    for ax, centre in zip(titled, centres, strict=True):
        half = min(centre - margin, width - margin - centre)
        for other in centres:
            if other != centre:
                half = min(half, 0.5 * abs(other - centre) - 0.25 * margin)
        title = ax.title
        title.set_text(_wrap_to(renderer, title.get_text(), title.get_fontproperties(), max(2 * half, 0.1 * width)))


# ----- panels --------------------------------------------------------------------


class _Panels:
    """A sweep cut into 2-D panels over ``axes`` (a, b), one panel per combination of the other coordinates."""

    def __init__(self, ds, axes: tuple[str, str], panels: int):
        dims = list(ds["kappa"].dims)
        absent = [a for a in axes if a not in dims]
        if absent:
            from .errors import OptionError

            raise OptionError(
                f"this figure draws {' and '.join(axes)}; the sweep has no {' '.join(absent)} (its coordinates: "
                f"{' '.join(dims)}); plot_sweep picks the figure from the coordinates that vary"
            )
        self.rest = [d for d in dims if d not in axes]
        d = ds.transpose(*self.rest, *axes, ...)
        n_a, n_b = (ds.sizes[a] for a in axes)
        self.rest_shape = tuple(ds.sizes[r] for r in self.rest)
        self.kappa = np.asarray(d["kappa"].values, float).reshape((-1, n_a, n_b))
        self.status = np.asarray(d["status"].values).reshape((-1, n_a, n_b))
        self.indices = _panel_indices(self.kappa.shape[0], panels)
        self.ds = ds

    def fixed(self, k: int) -> str:
        """The values of the other coordinates at panel ``k``."""
        return _fixed_text(self.ds, self.rest, tuple(int(i) for i in np.unravel_index(k, self.rest_shape)))


def _panel_indices(n: int, panels: int) -> list[int]:
    return sorted(set(np.linspace(0, n - 1, min(panels, n)).round().astype(int).tolist()))


def _figure(plt, count: int, figsize):
    return plt.subplots(
        1,
        count,
        figsize=figsize or (PANEL_SIZE[0] * count + 1.2, PANEL_SIZE[1]),
        squeeze=False,
        constrained_layout=True,
    )


def _contour(ax, X, Y, kappa: np.ndarray, scale: ColourScale, clip=None) -> None:
    """Contour lines at the colour scale's levels that fall inside this panel's values."""
    finite = kappa[np.isfinite(kappa)]
    if finite.size < 4:
        return
    levels = [v for v in scale.levels(8) if finite.min() < v < finite.max()]
    if not levels:
        return
    lines = ax.contour(X, Y, np.ma.masked_invalid(kappa), levels=levels, colors="k", linewidths=0.4, alpha=0.5)
    if clip is not None:
        lines.set_clip_path(clip)


def _failed(ax, X, Y, failed: np.ndarray, size: float = FAILED_MARKER_SIZE) -> int:
    """Mark the failed cells of a panel; returns how many."""
    if failed.any():
        ax.scatter(X[failed], Y[failed], s=size, color=FAILED_RGB, zorder=3)
    return int(failed.sum())


def _finish(fig, axes, mesh, scale: ColourScale, ds, any_failed: bool, path, note: str | None = None):
    """Colour bar (none when ``note``: no cell shown is ok), failed-cell legend, title and note; saves to ``path``."""
    if note is None:
        cbar = fig.colorbar(mesh, ax=list(axes), shrink=0.85)
        units = ds.attrs.get("J_pa_units")
        label = KAPPA_LABEL if ds.attrs.get("dimensionless", 1) else f"{KAPPA_LABEL} (J_pa in {units})"
        cbar.set_label(label + (", log scale" if scale.log else ""))
        if scale.log:  # plain tick labels (1, 10, 100): matplotlib's default ones are math text, shown as written
            from matplotlib.ticker import LogFormatter

            cbar.ax.yaxis.set_major_formatter(LogFormatter())
            cbar.ax.yaxis.set_minor_formatter(LogFormatter(labelOnlyBase=False))
    if any_failed:
        from matplotlib.lines import Line2D

        marker = Line2D([], [], ls="none", marker="o", markersize=4, color=FAILED_RGB, label="failed cell (no kappa)")
        fig.legend(handles=[marker], loc="outside lower left", fontsize="small", frameon=False)
    return _titled(fig, ds, path, note)


def _titled(fig, ds, path, note: str | None):
    """The figure's title (and the note, on a line of its own, warned about too), wrapped; saved to ``path``."""
    fig.suptitle(_title(ds) + (f"\n{note}" if note else ""))
    if note:
        warnings.warn(f"{ds.attrs.get('model_name', '?')} sweep: {note}; the figure shows where they are", stacklevel=3)
    _fit_titles(fig)
    if path is not None:
        save_figure(fig, path)
    return fig


def save_figure(fig, path) -> None:
    """Write a figure atomically (the format from the file's suffix): an old image is replaced only whole.

    Raises:
        OptionError: a folder that does not exist, or a format matplotlib does not write (naming the path).
    """
    from .cli_inputs import _image_formats
    from .files import atomic_output, check_output

    check_output(path, _image_formats())
    with atomic_output(path) as temporary:
        fig.savefig(temporary, dpi=DPI, format=Path(path).suffix.lstrip(".").lower() or None)


def _extra_fixed(ds, keep: set[str]):
    """``ds`` without its single-valued dimensions outside ``keep`` (their values stay as scalar coordinates)."""
    extra = {d: 0 for d, n in ds["kappa"].sizes.items() if d not in keep and n == 1}
    return ds.isel(extra) if extra else ds, list(extra)


# ----- figures ---------------------------------------------------------------------


@_plain_text
def plot_tilt_disc(ds, path=None, z_panels: int = 3, figsize=None, cmap: str = DEFAULT_CMAP, scale: Scale = "auto"):
    """Fig. 4 style maps of a sweep over (z, theta, psi), one panel per z (other coordinates single-valued).

    Returns the matplotlib figure; saves it to ``path`` when given.
    """
    plt = _pyplot()
    d, extra = _extra_fixed(ds, {"z", "theta", "psi"})
    cut = _Panels(d, ("theta", "psi"), z_panels)
    theta, psi = np.degrees(np.asarray(d["theta"].values, float)), np.asarray(d["psi"].values, float)
    T, P = np.meshgrid(theta, psi, indexing="ij")
    X, Y = T * np.cos(P), T * np.sin(P)
    colours = colour_scale(cut.kappa[cut.indices], cmap, scale)
    note = _no_ok_note(d, cut.status[cut.indices], cut.kappa[cut.indices])
    cells = _DiscCells(theta, psi) if _coarse_disc(theta, psi) else None
    fig, axes = _figure(plt, len(cut.indices), figsize)
    mesh, any_failed = None, False
    for ax, k in zip(axes[0], cut.indices, strict=True):
        if cells is None:
            failed = _failed(ax, X, Y, cut.status[k] != 0)
            mesh = ax.pcolormesh(
                X, Y, np.ma.masked_invalid(cut.kappa[k]), shading="gouraud", cmap=colours.cmap, norm=colours.norm()
            )
            _contour(ax, X, Y, cut.kappa[k], colours)
        else:
            mesh = cells.draw(ax, cut.kappa[k], colours)
            failed = _failed(ax, X, Y, cut.status[k] != 0, size=3 * FAILED_MARKER_SIZE)
        any_failed |= failed > 0
        ax.set_aspect("equal")
        ax.set_xlabel("theta_x = theta cos psi [deg]")
        ax.set_ylabel("theta_y = theta sin psi [deg]")
        fixed = ", ".join(t for t in (cut.fixed(k), *(_value_text(d, n, d[n].values) for n in extra)) if t)
        ax.set_title(_panel_title(fixed, failed))
    return _finish(fig, axes[0], mesh, colours, ds, any_failed, path, note)


def _coarse_disc(theta_deg: np.ndarray, psi: np.ndarray) -> bool:
    """Whether a tilt disc is too coarse for a smooth (Gouraud) map: one theta or psi, or psi over 45° apart.

    With psi = 0, 180, 360° every pose lies on the theta_x axis: a smooth map
    has no area there (and its y axis collapses to rounding errors).
    """
    if theta_deg.size < 2 or psi.size < 2:
        return True
    return bool(np.max(np.diff(np.sort(psi))) > COARSE_PSI_STEP + 1e-9)


def _cell_edges(values: np.ndarray, lower: float | None = None, period: float | None = None) -> np.ndarray:
    """Edges (n + 1) of the cells about sorted ``values``: half-way to each neighbour, half a step past the ends.

    ``lower`` clips the first edge (theta >= 0).  With a ``period`` (psi), the
    end cells reach at most half-way across the rest of the turn, and not past
    the ends when the values span a whole turn (0 and 360° are one direction:
    their two half-cells make its cell).
    """
    v = np.asarray(values, float)
    if v.size == 1:
        half = period / 8 if period else (0.25 * abs(float(v[0])) or 1.0)
        edges = np.array([v[0] - half, v[0] + half])
    else:
        first, last = v[1] - v[0], v[-1] - v[-2]
        start, stop = v[0] - first / 2, v[-1] + last / 2
        if period is not None:
            gap = max(period - (v[-1] - v[0]), 0.0)
            if gap < (first + last) / 2:
                start, stop = v[0] - gap * first / (first + last), v[-1] + gap * last / (first + last)
        edges = np.concatenate([[start], (v[1:] + v[:-1]) / 2, [stop]])
    if lower is not None:
        edges = np.maximum(edges, lower)
    return edges


class _DiscCells:
    """A coarse tilt disc drawn cell by cell: each pose's cell an annular sector (theta in degrees, psi in rad)."""

    def __init__(self, theta_deg: np.ndarray, psi: np.ndarray):
        self.theta_order, self.psi_order = np.argsort(theta_deg), np.argsort(psi)
        t, p = theta_deg[self.theta_order], psi[self.psi_order]
        self.theta_edges = _cell_edges(t, lower=0.0)
        self.psi_edges = _cell_edges(p, period=2 * math.pi)
        self.closed = bool(self.psi_edges[-1] - self.psi_edges[0] >= 2 * math.pi - 1e-9)
        fine, column = [self.psi_edges[0]], []
        for j in range(p.size):  # each cell's arc in steps of at most ARC_STEP
            n = max(1, math.ceil((self.psi_edges[j + 1] - self.psi_edges[j]) / ARC_STEP))
            fine.extend(np.linspace(self.psi_edges[j], self.psi_edges[j + 1], n + 1)[1:])
            column.extend([j] * n)
        self.column = np.array(column)
        R, F = np.meshgrid(self.theta_edges, np.array(fine), indexing="ij")
        self.X, self.Y = R * np.cos(F), R * np.sin(F)

    def draw(self, ax, kappa: np.ndarray, colours: ColourScale):
        """The cells of one panel (kappa over (theta, psi)), their edges and the axis limits; returns the mesh."""
        import matplotlib
        from matplotlib.collections import LineCollection

        values = np.asarray(kappa, float)[np.ix_(self.theta_order, self.psi_order)][:, self.column]
        r, g, b = (0.78 + 0.22 * c for c in FAILED_RGB)  # failed cells: the failed colour, pale (opaque: no seams)
        tint = (r, g, b)
        cmap = matplotlib.colormaps[colours.cmap].with_extremes(bad=tint)
        mesh = ax.pcolormesh(
            self.X, self.Y, np.ma.masked_invalid(values), shading="flat", cmap=cmap, norm=colours.norm()
        )
        arcs = np.linspace(self.psi_edges[0], self.psi_edges[-1], 2 + int(np.ptp(self.psi_edges) / ARC_STEP))
        lines = [np.column_stack([r * np.cos(arcs), r * np.sin(arcs)]) for r in self.theta_edges if r > 0]
        rays = self.psi_edges if not self.closed else self.psi_edges[1:-1]
        inner = self.theta_edges[1] if self.theta_edges.size > 2 and self.theta_edges[0] == 0 else self.theta_edges[0]
        inner = min(inner, self.theta_edges[-1])
        outer = self.theta_edges[-1]
        lines += [
            np.array([[inner * math.cos(a), inner * math.sin(a)], [outer * math.cos(a), outer * math.sin(a)]])
            for a in rays
        ]
        ax.add_collection(LineCollection(lines, colors="0.35", linewidths=0.6, zorder=2))
        pad = 0.04 * outer
        ax.set_xlim(self.X.min() - pad, self.X.max() + pad)
        ax.set_ylim(self.Y.min() - pad, self.Y.max() + pad)
        return mesh


@_plain_text
def plot_xy_maps(
    ds,
    path=None,
    z_panels: int = 3,
    radius: float | None = None,
    figsize=None,
    cmap: str = DEFAULT_CMAP,
    scale: Scale = "auto",
):
    """Fig. 6 style maps of a sweep over (x, y, z), x horizontal, clipped to ``radius`` [m].

    One panel per z (and per value of any other coordinate that varies); the
    panel titles give the values of the coordinates not on the axes.
    """
    from matplotlib.patches import Circle

    plt = _pyplot()
    d, extra = _extra_fixed(ds, {"x", "y", "z"})
    cut = _Panels(d, ("x", "y"), z_panels)
    x_mm, y_mm = 1000 * d["x"].values, 1000 * d["y"].values
    X, Y = np.meshgrid(x_mm, y_mm, indexing="ij")
    cell = max(np.ptp(x_mm) / max(1, len(x_mm) - 1), np.ptp(y_mm) / max(1, len(y_mm) - 1))
    inside = np.ones_like(X, bool) if radius is None else np.hypot(X, Y) <= 1000 * radius + 1e-9
    near = np.ones_like(X, bool) if radius is None else np.hypot(X, Y) <= 1000 * radius + 1.5 * cell
    kappa = cut.kappa.copy()
    kappa[:, ~near] = np.nan  # cells just outside the cylinder are kept to draw up to its edge
    colours = colour_scale(np.where(inside, kappa, np.nan)[cut.indices], cmap, scale)
    note = _no_ok_note(d, cut.status[cut.indices][:, inside], np.where(inside, kappa, np.nan)[cut.indices][:, inside])
    fig, axes = _figure(plt, len(cut.indices), figsize)
    mesh, any_failed = None, False
    for ax, k in zip(axes[0], cut.indices, strict=True):
        mesh = ax.pcolormesh(
            X, Y, np.ma.masked_invalid(kappa[k]), shading="gouraud", cmap=colours.cmap, norm=colours.norm()
        )
        edge = None
        if radius is not None:
            edge = Circle((0, 0), 1000 * radius, transform=ax.transData, fill=False, color="k", lw=0.8)
            ax.add_patch(edge)
            mesh.set_clip_path(edge)
        _contour(ax, X, Y, kappa[k], colours, clip=edge)
        failed = _failed(ax, X, Y, (cut.status[k] != 0) & inside)
        any_failed |= failed > 0
        ax.set_aspect("equal")
        ax.set_xlabel("x of O' [mm]")
        ax.set_ylabel("y of O' [mm]")
        fixed = ", ".join(t for t in (cut.fixed(k), *(_value_text(d, n, d[n].values) for n in extra)) if t)
        ax.set_title(_panel_title(fixed, failed))
    return _finish(fig, axes[0], mesh, colours, ds, any_failed, path, note)


@_plain_text
def plot_slices(ds, path=None, panels: int = 3, cmap: str = DEFAULT_CMAP, scale: Scale = "auto"):
    """kappa over the first two coordinates that vary (the first horizontal), the panels along the third (``panels``
    of its values, first to last); a fourth and further ones held at their middle values.

    Panels are titled with the values of the other coordinates (those that vary
    and those held fixed).  With one coordinate varying: kappa along it.  Other
    cuts: select them first (``ds.sel(yaw=0.0, method="nearest")``, ``pkm-dhj plot --at yaw=0``).
    """
    plt = _pyplot()
    sizes = dict(ds["kappa"].sizes)
    varying = [n for n, s in sizes.items() if s > 1]
    if len(varying) == 1:
        return _plot_line(plt, ds, varying[0], path)
    a, b = varying[:2]
    # the panels go along the next coordinate that varies; any further one is held at its middle value (named in
    # the titles): the panels then differ in one coordinate only
    whole = ds
    ds = ds.isel({name: slice(sizes[name] // 2, sizes[name] // 2 + 1) for name in varying[3:]})
    cut = _Panels(ds, (a, b), panels)
    (fa, _), (fb, _) = _display(ds, a), _display(ds, b)
    A, B = np.meshgrid(fa * ds[a].values, fb * ds[b].values, indexing="ij")
    colours = colour_scale(cut.kappa[cut.indices], cmap, scale)
    note = _no_ok_note(whole, cut.status[cut.indices], cut.kappa[cut.indices])
    fig, axes = _figure(plt, len(cut.indices), None)
    mesh, any_failed = None, False
    for ax, k in zip(axes[0], cut.indices, strict=True):
        mesh = ax.pcolormesh(
            A, B, np.ma.masked_invalid(cut.kappa[k]), cmap=colours.cmap, norm=colours.norm(), shading="nearest"
        )
        failed = _failed(ax, A, B, cut.status[k] != 0)
        any_failed |= failed > 0
        ax.set_xlabel(_axis_label(ds, a))
        ax.set_ylabel(_axis_label(ds, b))
        ax.set_title(_panel_title(cut.fixed(k), failed))
    return _finish(fig, axes[0], mesh, colours, ds, any_failed, path, note)


def _plot_line(plt, ds, name: str, path):
    """kappa along the one coordinate that varies; failed cells marked on the axis."""
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    others = [n for n in ds["kappa"].dims if n != name]
    d = ds.isel({n: 0 for n in others}) if others else ds
    factor, _ = _display(ds, name)
    x = factor * np.asarray(d[name].values, float)
    kappa = np.asarray(d["kappa"].values, float)
    ax.plot(x, kappa, ".-")
    failed = np.asarray(d["status"].values) != 0
    if failed.any():
        low = np.nanmin(kappa) if np.isfinite(kappa).any() else 1.0
        ax.scatter(
            x[failed],
            np.full(int(failed.sum()), low),
            s=FAILED_MARKER_SIZE * 2,
            color=FAILED_RGB,
            zorder=3,
            label="failed cell (no kappa)",
        )
        ax.legend(loc="best", fontsize="small", frameon=False)
    ax.set_xlabel(_axis_label(ds, name))
    ax.set_ylabel(KAPPA_LABEL)
    ax.set_title(_panel_title(", ".join(_value_text(d, n, d[n].values) for n in others), int(failed.sum())))
    return _titled(fig, ds, path, _no_ok_note(ds, np.asarray(d["status"].values), kappa))


def plot_sweep(
    ds, path=None, panels: int = 3, radius: float | None = None, cmap: str = DEFAULT_CMAP, scale: Scale = "auto"
):
    """The natural figure of a sweep, chosen from the coordinates that vary.

    * theta and psi vary, and at most z besides: :func:`plot_tilt_disc`;
    * x and y vary, and at most z besides: :func:`plot_xy_maps`;
    * otherwise :func:`plot_slices`.

    Coordinates held fixed (a single value) are named with their value in
    every panel title.

    Raises:
        OptionError: the sweep has a single pose (nothing to map), or a bad colour option.
    """
    from .errors import OptionError

    sizes = dict(ds["kappa"].sizes)
    varying = {n for n, s in sizes.items() if s > 1}
    if not varying:
        raise OptionError("the sweep holds a single pose: there is nothing to map (use 'pkm-dhj kappa' for one pose)")
    colour_scale([], cmap, scale)  # refuse bad colour options before drawing
    if {"theta", "psi"} <= varying <= {"z", "theta", "psi"}:
        return plot_tilt_disc(ds, path, panels, cmap=cmap, scale=scale)
    if {"x", "y"} <= varying <= {"x", "y", "z"}:
        return plot_xy_maps(ds, path, panels, radius, cmap=cmap, scale=scale)
    return plot_slices(ds, path, panels, cmap=cmap, scale=scale)


# ----- design studies ----------------------------------------------------------------

STUDY_PANELS = (
    ("gci", "GCI: mean 1/kappa over all cells [-]"),
    ("worst_kappa", "worst kappa over the ok cells [-]"),
    ("ok_share", "share of the cells ok [-]"),
)


@_plain_text
def plot_study(ds, path=None, cmap: str = DEFAULT_CMAP):
    """Figures of merit of a design study over its design grid, the best design (largest GCI) marked.

    Panels: GCI, worst kappa, share of the workspace ok.  Two design arguments
    (the first horizontal): heat maps; one: lines.  With more than two, the
    maps are over the first two with the others at the best design's values
    (named in the title).

    Raises:
        OptionError: the dataset is not a design study.
    """
    from .errors import OptionError

    names = str(ds.attrs.get("design_arguments", "")).split()
    if not names or "gci" not in ds.data_vars:
        raise OptionError("not a design study (no design arguments or no figures of merit)")
    plt = _pyplot()
    gci = np.asarray(ds["gci"].transpose(*names).values, float)
    best = None if not np.isfinite(gci).any() else np.unravel_index(int(np.nanargmax(gci)), gci.shape)
    fixed = {n: (int(best[k]) if best is not None else 0) for k, n in enumerate(names) if k >= 2}
    d = ds[[name for name, _ in STUDY_PANELS]].isel(fixed) if fixed else ds[[name for name, _ in STUDY_PANELS]]
    fig, axes = _figure(plt, len(STUDY_PANELS), (PANEL_SIZE[0] * len(STUDY_PANELS) + 1.2, PANEL_SIZE[1]))
    for ax, (name, label) in zip(axes[0], STUDY_PANELS, strict=True):
        if len(names) == 1:
            _study_line(ax, d, names[0], name, label, None if best is None else int(best[0]))
        else:
            _study_map(fig, ax, d, names[:2], name, label, None if best is None else best[:2], cmap)
    best_text = "no design has an ok cell"
    if best is not None:
        design = ", ".join(_value_text(ds, n, ds[n].values[int(i)]) for n, i in zip(names, best))
        best_text = f"best (largest GCI, marked): {design}, GCI {float(gci[best]):.4g}"
    held = ", ".join(_value_text(ds, n, ds[n].values[i]) for n, i in fixed.items())
    fig.suptitle(f"design study of {ds.attrs.get('model_name', '?')}: {best_text}" + (f"\n({held})" if held else ""))
    _fit_titles(fig)
    if path is not None:
        save_figure(fig, path)
    return fig


def _study_line(ax, d, arg: str, name: str, label: str, best: int | None) -> None:
    """One merit along the one design argument; the best design marked."""
    factor, _ = _display(d, arg)
    x = factor * np.asarray(d[arg].values, float)
    y = np.asarray(d[name].values, float)
    ax.plot(x, y, ".-")
    if best is not None:
        ax.plot([x[best]], [y[best]], marker="*", ms=14, mfc="white", mec="k", ls="none", label="best design")
        ax.legend(loc="best", fontsize="small", frameon=False)
    ax.set_xlabel(_axis_label(d, arg))
    ax.set_ylabel(label)


def _study_map(fig, ax, d, args: list[str], name: str, label: str, best, cmap: str) -> None:
    """One merit over two design arguments (the first horizontal); the best design marked."""
    (fa, _), (fb, _) = _display(d, args[0]), _display(d, args[1])
    a = fa * np.asarray(d[args[0]].values, float)
    b = fb * np.asarray(d[args[1]].values, float)
    A, B = np.meshgrid(a, b, indexing="ij")
    values = np.asarray(d[name].transpose(*args).values, float)
    limits = {"vmin": 0.0, "vmax": 1.0} if name.endswith("_share") else {}
    mesh = ax.pcolormesh(A, B, np.ma.masked_invalid(values), shading="nearest", cmap=cmap, **limits)
    fig.colorbar(mesh, ax=ax, shrink=0.85, label=label)
    if best is not None:
        i, j = int(best[0]), int(best[1])
        ax.plot([a[i]], [b[j]], marker="*", ms=16, mfc="white", mec="k", ls="none", label="best design")
        ax.legend(loc="upper right", fontsize="small", framealpha=0.8)
    ax.set_xlabel(_axis_label(d, args[0]))
    ax.set_ylabel(_axis_label(d, args[1]))
    ax.set_title(label.split(":")[0].split(" [")[0])
