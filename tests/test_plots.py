"""The figures of ``pkm-dhj plot``: texts shown as written, panels titled and oriented, colours shared with the viewer.

Sweeps are small real sweeps of the bundled models; the figures are read back
through matplotlib's objects (titles, labels, the colour mesh's coordinates and
values, the failed-cell markers) and, for the colours, from the saved PNG.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from matplotlib.collections import PathCollection, QuadMesh
from matplotlib.text import Text

from pkm_dhj import colours, viewer
from pkm_dhj.analysis import STATUS
from pkm_dhj.cli import main
from pkm_dhj.errors import OptionError
from pkm_dhj.plots import plot_sweep
from pkm_dhj.workspace import save, sweep

# Stewart-Gough platform, task x y z roll pitch yaw: x, y and z vary, the orientation is held (pitch tilted)
STEWART_GRID = ["x=-50mm:50mm:5", "y=-20mm:20mm:3", "z=550mm:650mm:3", "roll=0:0:1", "pitch=0.1:0.1:1", "yaw=0:0:1"]
# the same with roll varying too: four coordinates vary
STEWART_ROLL_GRID = [
    "x=-50mm:50mm:3",
    "y=-20mm:20mm:3",
    "z=600mm:600mm:1",
    "roll=-0.1:0.1:3",
    "pitch=0:0:1",
    "yaw=0:0:1",
]
# 3-RPS: z = 1100 mm and part of z = 300 mm are beyond the joint limits (failed cells)
RPS_GRID = ["z=300mm:1100mm:3", "theta=0:40deg:5", "psi=0:360deg:9"]
# 3-RPS below its stroke: every cell is past the joint limits
RPS_LOW_GRID = ["z=100mm:200mm:3", "theta=0:40deg:3", "psi=0:360deg:3"]
# 3-RPS, three values an axis: psi = 0, 180, 360 deg put every pose on the theta_x axis
RPS_COARSE_GRID = ["z=536.4mm:736.4mm:3", "theta=0:40deg:3", "psi=0:360deg:3"]


@pytest.fixture(autouse=True)
def _close_figures():
    """Each test's figures closed after it (pyplot keeps them open)."""
    yield
    import matplotlib.pyplot as plt

    plt.close("all")


@pytest.fixture(scope="module")
def stewart_sweep(mechanisms):
    return sweep(mechanisms["stewart"], STEWART_GRID)


@pytest.fixture(scope="module")
def rps_sweep(mechanisms):
    return sweep(mechanisms["3rps"], RPS_GRID)


def texts(fig) -> list[Text]:
    return [t for t in fig.findobj(Text) if t.get_text()]


def read_as_math(text: Text) -> bool:
    """Whether matplotlib draws this text as math text (an even number of unescaped ``$``)."""
    return bool(text.get_parse_math()) and matplotlib.cbook.is_math_text(text.get_text())


def panels(fig) -> list:
    """The axes that hold a colour mesh (the colour bar excluded), left to right."""
    return [
        ax for ax in fig.axes if any(isinstance(c, QuadMesh) for c in ax.collections) and ax.get_label() != "<colorbar>"
    ]


def mesh_of(ax) -> QuadMesh:
    return next(c for c in ax.collections if isinstance(c, QuadMesh))


def colour_bars(fig) -> list:
    return [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]


def one_line(text: str) -> str:
    """A text with its line breaks (and runs of spaces) as single spaces."""
    return " ".join(text.split())


def drawn_titles(fig) -> list[Text]:
    """The figure's title and the panels' titles, after drawing the figure."""
    fig.canvas.draw()
    suptitle = [t for t in fig.texts if t.get_text() and t.get_text() == fig.get_suptitle()]
    return suptitle + [ax.title for ax in fig.axes if ax.get_title()]


def test_row_names_with_dollars_are_not_read_as_math_text(stewart_sweep, tmp_path):
    """Six J_pa rows ``$1,10 ... $3,20`` (an even number of ``$``) were drawn as garbled math text."""
    ds = stewart_sweep
    assert len(ds.attrs["rows"].split()) % 2 == 0 and "$" in ds.attrs["rows"]
    fig = plot_sweep(ds, tmp_path / "stewart.png")
    title = fig.get_suptitle()
    assert f"rows {ds.attrs['rows']}" in title, title
    drawn_as_math = [t.get_text() for t in texts(fig) if read_as_math(t)]
    assert not drawn_as_math, f"texts drawn as math text: {drawn_as_math}"


def test_six_dimensional_sweep_titles_panels_with_the_fixed_coordinates_and_puts_x_across(stewart_sweep, tmp_path):
    ds = stewart_sweep
    fig = plot_sweep(ds, tmp_path / "stewart.png", panels=3)
    axes = panels(fig)
    assert len(axes) == 3
    for ax, z in zip(axes, ds["z"].values, strict=True):
        title = ax.get_title()
        for part in (f"z = {1000 * z:.4g} mm", "roll = 0°", f"pitch = {math.degrees(0.1):.4g}°", "yaw = 0°"):
            assert part in title, f"panel title {title!r} lacks {part!r}"
        assert "slice" not in title
        assert ax.get_xlabel().startswith("x") and ax.get_ylabel().startswith("y"), (ax.get_xlabel(), ax.get_ylabel())
        # x (5 values over 100 mm) across, y (3 values over 40 mm) up, and kappa where its (x, y) is
        mesh = mesh_of(ax)
        xy = mesh.get_coordinates()
        assert np.ptp(xy[..., 0]) == pytest.approx(100) and np.ptp(xy[..., 1]) == pytest.approx(40)
        values = np.asarray(mesh.get_array()).reshape(xy.shape[:2])
        cell = ds["kappa"].sel(z=z).squeeze()
        for i, j in ((0, 0), (4, 0), (1, 2)):
            at = np.argwhere(
                np.isclose(xy[..., 0], 1000 * ds["x"].values[i]) & np.isclose(xy[..., 1], 1000 * ds["y"].values[j])
            )
            assert len(at) == 1
            assert values[tuple(at[0])] == pytest.approx(float(cell.isel(x=i, y=j)), rel=1e-12)


def test_sweep_with_four_coordinates_varying_has_a_panel_per_roll(mechanisms, tmp_path):
    ds = sweep(mechanisms["stewart"], STEWART_ROLL_GRID)
    nc, png = tmp_path / "roll.nc", tmp_path / "roll.png"
    save(ds, nc)
    assert main(["plot", str(nc), "-o", str(png)]) == 0  # as the command line draws it
    fig = plot_sweep(ds, panels=3)
    axes = panels(fig)
    assert [ax.get_xlabel() for ax in axes] == ["x [mm]"] * 3 and [ax.get_ylabel() for ax in axes] == ["y [mm]"] * 3
    for ax, roll in zip(axes, ds["roll"].values, strict=True):
        assert f"roll = {math.degrees(roll):.4g}°" in ax.get_title()
        assert "z = 600 mm" in ax.get_title() and "pitch = 0°" in ax.get_title()
        xy = mesh_of(ax).get_coordinates()
        assert np.ptp(xy[..., 0]) > np.ptp(xy[..., 1])  # x (100 mm) across, y (40 mm) up


def test_failed_cells_and_colour_scale_are_the_viewers(rps_sweep, tmp_path):
    """One colour for failed cells (in the markers, the legend and the saved image), one colour scale."""
    from PIL import Image

    ds = rps_sweep
    kappa = np.asarray(ds["kappa"].values).ravel()
    ok = (np.asarray(ds["status"].values).ravel() == 0) & np.isfinite(kappa)
    assert 0 < ok.sum() < ok.size
    png = tmp_path / "rps.png"
    fig = plot_sweep(ds, png)
    assert colours.FAILED_RGB == viewer.FAILED_RGB

    markers = [c for ax in panels(fig) for c in ax.collections if isinstance(c, PathCollection)]
    assert sum(len(c.get_offsets()) for c in markers) == (~ok).sum()
    for c in markers:
        face = c.get_facecolor()[:, :3]
        np.testing.assert_allclose(face, np.broadcast_to(colours.FAILED_RGB, face.shape))
    handles = [h for legend in fig.legends for h in legend.legend_handles]
    assert any(np.allclose(matplotlib.colors.to_rgb(h.get_color()), colours.FAILED_RGB) for h in handles), (
        "the legend has no entry in the failed colour"
    )

    scale = colours.colour_scale(kappa[ok])  # what the viewer colours this sweep with
    for ax in panels(fig):
        mesh = mesh_of(ax)
        assert mesh.get_cmap().name == scale.cmap
        assert (mesh.norm.vmin, mesh.norm.vmax) == pytest.approx((scale.vmin, scale.vmax))
    with Image.open(png) as image:
        pixels = np.asarray(image.convert("RGB")).astype(int)
    red = (np.abs(pixels - np.round(np.array(colours.FAILED_RGB) * 255)).max(axis=-1) <= 6).sum()
    assert red > 50, "the failed cells are not drawn in the failed colour"


@pytest.mark.parametrize("which", ["stewart", "3rps"])
def test_log_scale_ticks_are_plain_numbers(stewart_sweep, rps_sweep, tmp_path, which):
    """A log colour scale's tick labels read 1, 10, 100 (matplotlib's own are math text, which these figures
    show as written: ``$\\mathdefault{10^{2}}$``); over less than a decade the minor ticks carry the numbers."""
    ds = stewart_sweep if which == "stewart" else rps_sweep
    fig = plot_sweep(ds, tmp_path / f"{which}.png", scale="log")
    fig.canvas.draw()
    bar = next(ax for ax in fig.axes if ax.get_label() == "<colorbar>")
    lo, hi = bar.get_ylim()
    ticks = [
        (loc, label.get_text())
        for minor in (False, True)
        for loc, label in zip(bar.yaxis.get_ticklocs(minor=minor), bar.yaxis.get_ticklabels(minor=minor))
    ]
    assert not any("$" in text or "mathdefault" in text for _, text in ticks), ticks
    shown = [(loc, text) for loc, text in ticks if text and lo <= loc <= hi]
    assert shown, (ticks, lo, hi)
    for loc, text in shown:  # each label is its tick's value
        assert float(text.replace("\u2212", "-")) == pytest.approx(loc, rel=0.02), (loc, text)


def test_colour_scale_options_are_refused_with_their_names():
    with pytest.raises(OptionError, match="option scale"):
        colours.colour_scale([1.0, 2.0], scale="logarithmic")
    with pytest.raises(OptionError, match="colormap 'nope'"):
        colours.colour_scale([1.0, 2.0], cmap="nope")
    with pytest.raises(OptionError, match="needs kappa > 0"):
        colours.colour_scale([1.0, 2.0], scale="log", vmin=0.0)
    wide = colours.colour_scale([1.0, 500.0])
    assert wide.log and (wide.norm().vmin, wide.norm().vmax) == (1.0, 500.0)
    assert np.all(np.diff(np.log(wide.levels(4)), 2) == pytest.approx(0, abs=1e-12))  # evenly spaced on the log


def test_single_pose_sweep_is_refused(mechanisms):
    ds = sweep(mechanisms["tricept"], ["x=0:0:1", "y=0:0:1", "z=1.1:1.1:1"])
    with pytest.raises(OptionError, match="single pose"):
        plot_sweep(ds)


def test_plot_of_the_readme_sweeps_still_draws(mechanisms, tmp_path):
    """The paper's two figures: tilt discs of the 3-RPS, x-y maps of the tricept clipped to a cylinder."""
    ds = sweep(mechanisms["tricept"], ["x=-500mm:500mm:5", "y=-500mm:500mm:5", "z=300mm:1200mm:3"])
    fig = plot_sweep(ds, Path(tmp_path / "tri.png"), radius=0.5)
    assert [ax.get_xlabel() for ax in panels(fig)] == ["x of O' [mm]"] * 3
    assert [ax.get_title().split(",")[0] for ax in panels(fig)] == ["z = 300 mm", "z = 750 mm", "z = 1200 mm"]
    fig = plot_sweep(sweep(mechanisms["3rps"], ["z=536.4mm:736.4mm:3", "theta=0:40deg:3", "psi=0:360deg:5"]))
    assert [ax.get_title() for ax in panels(fig)] == ["z = 536.4 mm", "z = 636.4 mm", "z = 736.4 mm"]


def test_panels_differ_in_one_coordinate_the_further_ones_held_at_their_middle(mechanisms, tmp_path):
    """Five coordinates vary: the panels go along the third (z), roll and yaw are held at their middle values in
    every panel (before, the panels' combinations moved every other coordinate at once); ``--at`` holds others."""
    grid = ["x=-50mm:50mm:3", "y=-20mm:20mm:3", "z=550mm:650mm:3", "roll=-0.1:0.1:3", "pitch=0:0:1", "yaw=-0.2:0.2:5"]
    ds = sweep(mechanisms["stewart"], grid)
    fig = plot_sweep(ds, panels=3)
    axes = panels(fig)
    assert len(axes) == 3
    for ax, z in zip(axes, ds["z"].values, strict=True):
        title = ax.get_title()
        for part in (f"z = {1000 * z:.4g} mm", "roll = 0°", "yaw = 0°", "pitch = 0°"):
            assert part in title, f"panel title {title!r} lacks {part!r}"
        assert all(len(line) <= 48 for line in title.split("\n")), title
        values = np.ma.masked_invalid(np.ma.getdata(mesh_of(ax).get_array())).compressed()
        held = ds["kappa"].sel(z=z, roll=0.0, yaw=0.0).squeeze().values.ravel()
        np.testing.assert_allclose(np.sort(values), np.sort(held[np.isfinite(held)]), rtol=1e-12)
    nc, png = tmp_path / "five.nc", tmp_path / "five.png"
    save(ds, nc)
    assert main(["plot", str(nc), "-o", str(png), "--at", "yaw=0.2", "roll=-100mrad"]) == 2  # (no mrad unit)
    assert main(["plot", str(nc), "-o", str(png), "--at", "yaw=11.4deg", "roll=-0.1"]) == 0  # nearest: 0.2 rad
    assert main(["plot", str(nc), "-o", str(png), "--at", "spin=0"]) == 2
    assert main(["plot", str(nc), "-o", str(png), "--at", "z=600"]) == 2  # (600 m: off the grid)
    assert main(["plot", str(nc), "-o", str(png), "--at", "yaw=0", "yaw=0.1"]) == 2


def test_a_sweep_without_an_ok_cell_says_so_and_has_no_colour_bar(mechanisms, tmp_path, capsys):
    """Every cell past the joint limits: there was a colour bar over nothing (1 ... 1 + 1e-9) and no word of it."""
    ds = sweep(mechanisms["3rps"], RPS_LOW_GRID)
    assert (ds["status"].values == STATUS.index("joint-limit")).all()
    note = "no cell is ok: every cell is joint-limit (27 cells)"
    with pytest.warns(UserWarning, match=re.escape(note)):
        fig = plot_sweep(ds)
    assert not colour_bars(fig)
    assert note in one_line(fig.get_suptitle())
    markers = [c for ax in panels(fig) for c in ax.collections if isinstance(c, PathCollection)]
    assert sum(len(c.get_offsets()) for c in markers) == 27  # the failed cells are still drawn, where they are

    mixed = ds.copy(deep=True)  # two statuses: both counted, the larger first
    mixed["status"].values[:, :, 1] = STATUS.index("unreachable")
    with pytest.warns(UserWarning):
        fig = plot_sweep(mixed)
    assert "no cell is ok: 18 joint-limit, 9 unreachable (27 cells)" in one_line(fig.get_suptitle())

    nc, png = tmp_path / "low.nc", tmp_path / "low.png"
    save(ds, nc)
    capsys.readouterr()
    assert main(["plot", str(nc), "-o", str(png)]) == 0
    assert note in capsys.readouterr().err  # what the command prints says it too

    fig = plot_sweep(sweep(mechanisms["3rps"], RPS_COARSE_GRID))  # ok cells: a colour bar, no note
    assert len(colour_bars(fig)) == 1 and "no cell" not in fig.get_suptitle()


def test_a_coarse_tilt_disc_is_drawn_cell_by_cell(mechanisms, tmp_path):
    """psi = 0, 180, 360 deg: the smooth map had no area (every pose on the theta_x axis, the y axis ~1e-15 wide).

    Each pose is drawn as its cell, an annular sector up to half-way to its neighbours: every piece of the mesh
    has the kappa of the pose nearest to it (in theta, and in psi around the circle), over the whole disc.
    """
    ds = sweep(mechanisms["3rps"], RPS_COARSE_GRID)
    fig = plot_sweep(ds, tmp_path / "coarse.png")
    theta, psi = np.degrees(ds["theta"].values), ds["psi"].values
    axes = panels(fig)
    assert len(axes) == 3
    for ax, z in zip(axes, ds["z"].values, strict=True):
        for lo, hi in (ax.get_xlim(), ax.get_ylim()):
            assert np.isfinite([lo, hi]).all() and 2 * theta.max() <= hi - lo <= 3 * theta.max(), (lo, hi)
        mesh = mesh_of(ax)
        corners = mesh.get_coordinates()
        values = np.ma.masked_invalid(np.ma.asarray(mesh.get_array()).reshape(np.subtract(corners.shape[:2], 1)))
        assert values.count() == values.size  # every cell ok here
        centres = 0.25 * (corners[:-1, :-1] + corners[1:, :-1] + corners[:-1, 1:] + corners[1:, 1:])
        radius, direction = np.hypot(centres[..., 0], centres[..., 1]), np.arctan2(centres[..., 1], centres[..., 0])
        assert np.hypot(corners[..., 0], corners[..., 1]).max() > theta.max()  # the whole disc, every direction
        assert np.ptp(centres[..., 0]) > theta.max() and np.ptp(centres[..., 1]) > theta.max()
        i = np.abs(radius[..., None] - theta).argmin(axis=-1)
        j = np.abs(np.angle(np.exp(1j * (direction[..., None] - psi)))).argmin(axis=-1)
        kappa = ds["kappa"].sel(z=z).transpose("theta", "psi").values
        np.testing.assert_allclose(values.filled(np.nan), kappa[i, j], rtol=1e-9)


@pytest.mark.parametrize(("which", "count"), [("stewart", 1), ("stewart", 3), ("3rps", 1)])
def test_titles_wrap_to_the_figure_and_are_never_cut(stewart_sweep, rps_sweep, which, count):
    """A single panel's figure is narrower than the Stewart title (six J_pa rows): it was cut at both sides."""
    ds = stewart_sweep if which == "stewart" else rps_sweep
    fig = plot_sweep(ds, panels=count)
    assert len(panels(fig)) == count
    titles = drawn_titles(fig)
    assert len(titles) == 1 + count
    rows = ds.attrs["rows"]
    assert one_line(titles[0].get_text()) == f"kappa(J_pa) of {ds.attrs['model_name']} (eq. 12, rows {rows})"
    renderer = fig.canvas.get_renderer()
    boxes = [t.get_window_extent(renderer) for t in titles]
    for text, box in zip(titles, boxes, strict=True):
        assert fig.bbox.x0 <= box.x0 and box.x1 <= fig.bbox.x1, (text.get_text(), box, fig.bbox)
        assert fig.bbox.y0 <= box.y0 and box.y1 <= fig.bbox.y1, (text.get_text(), box, fig.bbox)
    panel_boxes = sorted(boxes[1:], key=lambda b: b.x0)
    assert all(a.x1 < b.x0 for a, b in zip(panel_boxes, panel_boxes[1:])), "panel titles overlap"
