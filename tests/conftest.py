"""Shared fixtures: the bundled models, broken-model files, and the point-row oracle.

The point-row oracle restates METHOD.md sec. 3 independently of
``pkm_dhj.homogeneous``: row ``$i,j0`` is the platform point ``P_i0`` (in the
platform frame R0) with the platform-fixed unit axis ``e_{i,j0}``.
"""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import pkm_dhj

MODELS = Path(__file__).resolve().parent.parent / "models"
MODEL_NAMES = ("3rps", "3rps_tree", "tricept", "3rrr", "delta", "stewart", "3prs", "spm")


def point_and_axis(row: str, p: float, beta) -> tuple[np.ndarray, np.ndarray]:
    """``(P_i0, e_{i,j0})`` in R0 of candidate row ``"$i,j0"`` [m], [-] (METHOD.md sec. 3)."""
    assert row.startswith("$") and row.endswith("0") and row[2] == ",", row
    i, j = int(row[1]), int(row[3])
    if i == 0:
        return np.zeros(3), np.eye(3)[j - 1]
    if i == 4:
        return np.array([0.0, 0.0, p]), np.eye(3)[j - 1]
    b = beta[i - 1]
    point = p * np.array([math.cos(b), math.sin(b), 0.0])
    axis = np.array([-math.sin(b), math.cos(b), 0.0]) if j == 1 else np.array([0.0, 0.0, 1.0])
    return point, axis


def point_rows(rows, p: float, beta) -> np.ndarray:
    """The chosen rows ``[e; P x e]`` in R0, (f, 6): unit forces along e through P."""
    out = []
    for row in rows:
        point, axis = point_and_axis(row, p, beta)
        out.append(np.concatenate([axis, np.cross(point, axis)]))
    return np.array(out)


@pytest.fixture(scope="session")
def oracle():
    """The point-row oracle: ``oracle.point_and_axis(row, p, beta)``, ``oracle.point_rows(rows, p, beta)``."""
    return SimpleNamespace(point_and_axis=point_and_axis, point_rows=point_rows)


@pytest.fixture(scope="session")
def model_text():
    """``model_text("3rps")``: the text of a bundled model."""

    def read(name: str) -> str:
        return (MODELS / f"{name}.urdf").read_text()

    return read


@pytest.fixture(scope="session")
def mechanisms():
    """The bundled mechanisms, loaded once per session."""
    return {name: pkm_dhj.load(MODELS / f"{name}.urdf") for name in MODEL_NAMES}


@pytest.fixture
def write_urdf(tmp_path):
    """``write_urdf("name", text)``: a broken model written to a file; returns its path."""

    def write(name: str, text: str) -> Path:
        path = tmp_path / f"{name}.urdf"
        path.write_text(text)
        return path

    return write
