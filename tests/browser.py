"""A real headless Chromium for the viewer tests: screenshots, DOM dumps, pixel checks.

Chromium renders meshcat's WebGL here through SwiftShader (software GL).
Each run gets a fresh profile directory and stops by itself (``--screenshot``
and ``--dump-dom`` exit once the virtual time budget has passed).
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

BROWSERS = ("chromium", "chromium-browser")
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--use-gl=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-dev-shm-usage",
    "--hide-scrollbars",
)
WINDOW = (1024, 768)
RUN_TIMEOUT = 90  # [s]


def find_chromium() -> str | None:
    """Path of a Chromium binary, or None."""
    for name in BROWSERS:
        path = shutil.which(name)
        if path:
            return path
    return None


def _run(url: str, extra: list[str], budget_ms: int) -> subprocess.CompletedProcess:
    binary = find_chromium()
    if binary is None:
        raise RuntimeError("no chromium binary on PATH (Debian package 'chromium')")
    with tempfile.TemporaryDirectory(prefix="pkm-chromium-") as profile:
        cmd = [
            binary,
            *FLAGS,
            f"--user-data-dir={profile}",
            f"--window-size={WINDOW[0]},{WINDOW[1]}",
            f"--virtual-time-budget={int(budget_ms)}",
            *extra,
            url,
        ]
        return subprocess.run(cmd, capture_output=True, timeout=RUN_TIMEOUT, stdin=subprocess.DEVNULL)


def screenshot(url: str, png: Path, budget_ms: int = 5000) -> np.ndarray:
    """Load ``url`` (``file://`` or ``http://``), screenshot it to ``png``; returns the RGB pixels (H, W, 3)."""
    from PIL import Image

    png = Path(png)
    png.unlink(missing_ok=True)
    done = _run(url, [f"--screenshot={png}"], budget_ms)
    if not png.exists():
        raise RuntimeError(
            f"chromium wrote no screenshot (exit {done.returncode}): {done.stderr.decode(errors='replace')[-3000:]}"
        )
    with Image.open(png) as image:
        return np.asarray(image.convert("RGB"))


def dump_dom(url: str, budget_ms: int = 5000) -> str:
    """The page's DOM after the virtual time budget, as HTML text."""
    done = _run(url, ["--dump-dom"], budget_ms)
    if done.returncode != 0:
        raise RuntimeError(
            f"chromium --dump-dom failed (exit {done.returncode}): {done.stderr.decode(errors='replace')[-3000:]}"
        )
    return done.stdout.decode("utf-8", errors="replace")


def distinct_colours(pixels: np.ndarray) -> int:
    """Number of distinct RGB values."""
    flat = pixels.reshape(-1, 3).astype(np.int64)
    return int(np.unique(flat[:, 0] << 16 | flat[:, 1] << 8 | flat[:, 2]).size)


def count_near(pixels: np.ndarray, rgb, tol: int = 6) -> int:
    """Pixels within ``tol`` (per channel, 0..255) of the colour ``rgb`` given in [0, 1]."""
    target = np.round(np.asarray(rgb, float) * 255.0)
    return int((np.abs(pixels.astype(np.int64) - target).max(axis=-1) <= tol).sum())
