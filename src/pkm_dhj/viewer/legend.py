"""The legend: a PNG drawn with matplotlib, shown on a panel that moves with the camera.

The legend holds a title, an optional big line (kappa of a pose), the colour
bar of the sweep's :class:`~pkm_dhj.colours.ColourScale` with its range, the
failed-cell entry in :data:`~pkm_dhj.colours.FAILED_RGB` (the colour of the
failed points), and notes (what the map shows, the pose shown, how to play the
animation).
"""

from __future__ import annotations

import io
from typing import TYPE_CHECKING

import numpy as np

from ..colours import FAILED_RGB, ColourScale
from .objects import image_panel
from .scene import CAMERA

if TYPE_CHECKING:
    from .scene import Scene

LEGEND = f"{CAMERA}/legend"


LEGEND_DPI = 100
TITLE_WIDTH = 58  # characters on a line of the legend (title: bold, larger)
TEXT_WIDTH = 72


def _wrap(text: str, width: int) -> list[str]:
    """A long line cut after commas (the pose's coordinates), or at spaces, to ``width`` characters."""
    import textwrap

    if len(text) <= width:
        return [text]
    out, line = [], ""
    for part in text.split(", "):
        candidate = f"{line}, {part}" if line else part
        if len(candidate) > width and line:
            out.append(line + ",")
            line = "    " + part
        else:
            line = candidate
    out.append(line)
    return [w for piece in out for w in (textwrap.wrap(piece, width, subsequent_indent="    ") or [piece])]


def legend_png(
    title: str, lines, scale: ColourScale | None = None, failed: str | None = None, big: str | None = None
) -> bytes:
    """The legend as a PNG: title, optional big line, colour bar with its range, failed entry, notes."""
    fig = legend_figure(title, lines, scale, failed, big)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=LEGEND_DPI, facecolor=fig.get_facecolor())
    return buf.getvalue()


def legend_figure(
    title: str, lines, scale: ColourScale | None = None, failed: str | None = None, big: str | None = None
):
    """The legend as a matplotlib ``Figure`` (see :func:`legend_png`).

    Texts are shown as given: a ``$`` (in the names of J_pa rows, ``$1,10``) is
    never read as matplotlib math text.
    """
    import matplotlib

    with matplotlib.rc_context({"text.parse_math": False}):
        return _figure(title, list(lines), scale, failed, big)


def _figure(title: str, lines: list[str], scale: ColourScale | None, failed: str | None, big: str | None):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    width, dpi, margin = 5.6, LEGEND_DPI, 0.14  # [in]
    rows: list[tuple[str, str, float]] = [("title", t, 0.34) for t in _wrap(title, TITLE_WIDTH)]
    if big:
        rows.append(("big", big, 0.42))
    if scale is not None:
        rows.append(("bar", "", 0.80))
    if failed:
        rows.append(("failed", failed, 0.27))
    rows += [("text", part, 0.25) for t in lines for part in _wrap(t, TEXT_WIDTH)]
    height = 2 * margin + sum(h for *_, h in rows)
    fig = Figure(figsize=(width, height), dpi=dpi, facecolor=(1, 1, 1, 0.9))
    FigureCanvasAgg(fig)
    fig.patches.append(Rectangle((0, 0), 1, 1, transform=fig.transFigure, fill=False, edgecolor="0.5", lw=2))

    def at(x_in: float, y_in: float) -> tuple[float, float]:  # figure fraction of a point, inches from top left
        return x_in / width, 1 - y_in / height

    y = margin
    for kind, text, h in rows:
        if kind == "title":
            fig.text(*at(margin, y), text, fontsize=12.5, fontweight="bold", va="top")
        elif kind == "big":
            fig.text(*at(margin, y), text, fontsize=18, fontweight="bold", va="top")
        elif kind == "bar" and scale is not None:
            x0, x1 = at(0.35, y + 0.26)[0], at(width - 0.35, 0)[0]
            ax = fig.add_axes((x0, at(0, y + 0.28)[1], x1 - x0, 0.24 / height))
            lo, hi = scale.limits()
            edges = (np.geomspace if scale.log else np.linspace)(lo, hi, 257)
            middles = np.sqrt(edges[:-1] * edges[1:]) if scale.log else 0.5 * (edges[:-1] + edges[1:])
            ax.pcolormesh(edges, [0, 1], middles[None, :], cmap=scale.cmap, norm=scale.norm(), shading="flat")
            ax.set_xscale("log" if scale.log else "linear")
            ax.set_xlim(edges[0], edges[-1])
            ax.set_yticks([])
            ticks = [scale.vmin, scale.vmax] if scale.vmax > scale.vmin else [scale.vmin]
            ax.set_xticks(ticks, [f"{t:.4g}" for t in ticks], fontsize=11)
            ax.minorticks_off()
            ax.tick_params(length=3, pad=1)
            fig.text(*at(width / 2, y + 0.54), scale.describe(), fontsize=11, ha="center", va="top")
        elif kind == "failed":
            fig.patches.append(
                Rectangle(
                    at(margin, y + 0.19),
                    0.17 / width,
                    0.17 / height,
                    transform=fig.transFigure,
                    facecolor=FAILED_RGB,
                    edgecolor="none",
                )
            )
            fig.text(*at(margin + 0.25, y), text, fontsize=11, va="top")
        else:
            fig.text(*at(margin, y), text, fontsize=11, va="top")
        y += h
    return fig


def draw_legend(scene: Scene, png: bytes) -> None:
    """The legend panel, fixed in the top left corner of the view (it moves with the camera)."""
    from PIL import Image

    w_px, h_px = Image.open(io.BytesIO(png)).size
    width = 0.8  # camera-local units at distance 1 (the view is 2 tan(75 deg / 2) = 1.53 high)
    height = width * h_px / w_px
    if height > 1.3:
        width, height = width * 1.3 / height, 1.3
    T = np.eye(4)
    T[:3, 3] = [-0.99 + width / 2, 0.74 - height / 2, -1.0]
    scene.set_object(LEGEND, image_panel(png, width, height, T))
