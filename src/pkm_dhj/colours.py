"""How kappa is coloured, in the figures (:mod:`pkm_dhj.plots`) and in the browser viewer.

One colour scale (:class:`ColourScale`, made by :func:`colour_scale`) maps
kappa to a matplotlib colormap over ``[vmin, vmax]``, linearly or on a log
scale; both front ends draw with it, so a sweep has the same colours in a
figure and in the viewer.  Cells that failed (no kappa) are drawn in one
colour, :data:`FAILED_RGB` (red), in both, and both legends show it.

Red is not on the default colormap (viridis) nor on cividis, Blues, Greens or
Greys; colormaps that pass through red (plasma, inferno, magma, turbo...) make
failed cells harder to tell apart, and the legends say which colour they are.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

FAILED_RGB = (0.84, 0.08, 0.10)  # failed cells, in figures and in the viewer: red, outside viridis
DEFAULT_CMAP = "viridis"
AUTO_LOG_RATIO = 100.0  # "auto": log scale when the largest kappa is more than this times the smallest

Scale = Literal["auto", "linear", "log"]
SCALES = ("auto", "linear", "log")


@dataclass(frozen=True)
class ColourScale:
    """How kappa maps to colour: a matplotlib colormap over ``[vmin, vmax]``, linear or log."""

    cmap: str
    vmin: float
    vmax: float
    log: bool = False

    def normalise(self, kappa) -> np.ndarray:
        """Position of kappa on the scale, clipped to [0, 1] (NaN stays NaN)."""
        k = np.asarray(kappa, float)
        lo, hi = self.vmin, self.vmax
        if self.log:
            with np.errstate(divide="ignore", invalid="ignore"):
                k = np.log(k)
            lo, hi = math.log(lo), math.log(hi)
        if not hi > lo:
            return np.where(np.isnan(k), np.nan, 0.5)
        return np.clip((k - lo) / (hi - lo), 0.0, 1.0)

    def rgb(self, kappa) -> np.ndarray:
        """Colours (..., 3) in [0, 1] of kappa values; NaN (failed) gets :data:`FAILED_RGB`."""
        import matplotlib

        u = self.normalise(kappa)
        out = np.asarray(matplotlib.colormaps[self.cmap](np.nan_to_num(u, nan=0.0)), float)[..., :3]
        out[np.isnan(u)] = FAILED_RGB
        return out

    def failed_rgb(self) -> tuple[float, float, float]:
        """The colour of failed cells, :data:`FAILED_RGB` whatever the colormap."""
        return FAILED_RGB

    def limits(self) -> tuple[float, float]:
        """``(vmin, vmax)``, widened by a hair when they are equal (colour bars need a range)."""
        if self.vmax > self.vmin:
            return self.vmin, self.vmax
        return self.vmin, self.vmin * (1 + 1e-9) + 1e-12

    def norm(self):
        """The matplotlib ``Normalize`` (or ``LogNorm``) of this scale, for ``pcolormesh`` and colour bars."""
        from matplotlib.colors import LogNorm, Normalize

        lo, hi = self.limits()
        return LogNorm(lo, hi, clip=True) if self.log else Normalize(lo, hi, clip=True)

    def levels(self, n: int = 8) -> np.ndarray:
        """``n`` contour levels strictly inside the range, evenly spaced on the scale."""
        lo, hi = self.limits()
        edges = np.geomspace(lo, hi, n + 2) if self.log else np.linspace(lo, hi, n + 2)
        return edges[1:-1]

    def describe(self) -> str:
        return f"{self.cmap}, {'log' if self.log else 'linear'} scale, κ = {self.vmin:.4g} … {self.vmax:.4g}"


def colour_scale(
    kappa, cmap: str = DEFAULT_CMAP, scale: Scale = "auto", vmin: float | None = None, vmax: float | None = None
) -> ColourScale:
    """The colour scale of a set of kappa values (NaN and inf ignored).

    ``scale`` is ``"linear"``, ``"log"`` or ``"auto"`` (log when the largest
    kappa is more than 100 times the smallest).  The range defaults to the
    smallest and largest finite kappa (1 … 1 when there is none).

    Raises:
        OptionError: an unknown colormap or scale, or a log scale over kappa <= 0.
    """
    import matplotlib

    from .errors import OptionError

    if cmap not in matplotlib.colormaps:
        raise OptionError(f"colormap '{cmap}': not a matplotlib colormap (e.g. viridis, plasma, cividis)")
    if scale not in SCALES:
        raise OptionError(f"colour scale '{scale}' (option scale): expected 'linear', 'log' or 'auto'")
    k = np.asarray(kappa, float)
    k = k[np.isfinite(k)]
    lo = float(vmin) if vmin is not None else (float(k.min()) if k.size else 1.0)
    hi = float(vmax) if vmax is not None else (float(k.max()) if k.size else lo)
    if not hi >= lo:
        raise OptionError(f"colour range vmin = {lo:.4g} … vmax = {hi:.4g} (options vmin, vmax): vmin is above vmax")
    log = scale == "log" or (scale == "auto" and lo > 0 and hi / lo > AUTO_LOG_RATIO)
    if log and lo <= 0:
        raise OptionError(f"a log colour scale (option scale='log') needs kappa > 0; the range starts at {lo:.4g}")
    return ColourScale(cmap, lo, hi, log)


def failed_hex() -> str:
    """:data:`FAILED_RGB` as ``"#rrggbb"`` (for matplotlib)."""
    return "#" + "".join(f"{int(round(255 * c)):02x}" for c in FAILED_RGB)


__all__ = ["FAILED_RGB", "DEFAULT_CMAP", "ColourScale", "colour_scale", "failed_hex"]
