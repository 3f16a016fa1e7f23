"""The legend: a PNG drawn with matplotlib, shown on a panel that moves with the camera.

The legend holds a title, an optional big line (kappa of a pose), the colour
bar of the sweep's :class:`~pkm_dhj.colours.ColourScale` with its range, the
failed-cell entry in :data:`~pkm_dhj.colours.FAILED_RGB` (the colour of the
failed points), and notes (what the map shows, the pose shown, how to play the
animation).

Lines are wrapped to the legend's width as drawn (each candidate line measured
with the renderer, in its font), after commas or at spaces, so no text runs
past the legend's box.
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
WIDTH = 5.6  # [in] the legend's width
MARGIN = 0.14  # [in] free on each side of the texts
FAILED_INDENT = 0.25  # [in] the failed entry's text starts right of its colour swatch
INDENT = "    "  # the continuation lines of a wrapped line
FONTS = {"title": (12.5, "bold"), "big": (18, "bold"), "failed": (11, "normal"), "text": (11, "normal")}


def _wrap(text: str, fits) -> list[str]:
    """A long line cut after commas (the pose's coordinates), or at spaces, into lines for which ``fits(line)``.

    Continuation lines are indented; a word longer than a whole line is cut
    at characters.
    """
    if fits(text):
        return [text]
    out, line = [], ""
    for part in text.split(", "):
        candidate = f"{line}, {part}" if line else part
        if line and not fits(candidate + ","):
            out.append(line + ",")
            line = INDENT + part
        else:
            line = candidate
    out.append(line)
    return [piece for item in out for piece in _wrap_words(item, fits)]


def _wrap_words(text: str, fits) -> list[str]:
    """``text`` cut at spaces (a too long word at characters) into lines for which ``fits(line)``."""
    if fits(text):
        return [text]
    indent = INDENT if text.startswith(INDENT) else ""
    out, line = [], indent
    for word in text[len(indent) :].split(" "):
        candidate = f"{line} {word}" if line.strip() else line + word
        if fits(candidate):
            line = candidate
            continue
        if line.strip():
            out.append(line)
            line = INDENT
        line += word
        while len(line.strip()) > 1 and not fits(line):
            cut = len(line) - 1
            while cut > len(INDENT) + 1 and not fits(line[:cut]):
                cut -= 1
            out.append(line[:cut])
            line = INDENT + line[cut:]
    out.append(line)
    return out


def _measure(renderer, kind: str, room: float):
    """``fits(text)``: whether ``text`` in the font of a ``kind`` row is at most ``room`` pixels wide."""
    from matplotlib.font_manager import FontProperties

    size, weight = FONTS[kind]
    font = FontProperties(size=size, weight=weight)

    def fits(text: str) -> bool:
        return renderer.get_text_width_height_descent(text, font, ismath=False)[0] <= room

    return fits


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

    width, dpi, margin = WIDTH, LEGEND_DPI, MARGIN  # [in]
    fig = Figure(figsize=(width, 1.0), dpi=dpi, facecolor=(1, 1, 1, 0.9))
    renderer = FigureCanvasAgg(fig).get_renderer()
    room = 0.98 * (width - 2 * margin) * dpi  # [px] (a hair kept for rounding)

    def wrapped(kind: str, text: str, indent: float = 0.0) -> list[str]:
        return _wrap(text, _measure(renderer, kind, room - indent * dpi))

    rows: list[tuple[str, str, float]] = [("title", t, 0.34) for t in wrapped("title", title)]
    if big:
        rows += [("big", t, 0.42) for t in wrapped("big", big)]
    if scale is not None:
        rows.append(("bar", "", 0.80))
    if failed:
        rows += [
            ("failed" if k == 0 else "failed-more", t, 0.27)
            for k, t in enumerate(wrapped("failed", failed, FAILED_INDENT))
        ]
    rows += [("text", part, 0.25) for t in lines for part in wrapped("text", t)]
    height = 2 * margin + sum(h for *_, h in rows)
    fig.set_size_inches(width, height)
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
        elif kind in ("failed", "failed-more"):  # the colour swatch, then the text (further lines under it)
            if kind == "failed":
                swatch = Rectangle(
                    at(margin, y + 0.19),
                    0.17 / width,
                    0.17 / height,
                    transform=fig.transFigure,
                    facecolor=FAILED_RGB,
                    edgecolor="none",
                )
                fig.patches.append(swatch)
            fig.text(*at(margin + FAILED_INDENT, y), text, fontsize=11, va="top")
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
