"""The trends the paper reports (Figs. 4 and 6, METHOD.md sec. 6), on freshly computed sweeps."""

from pathlib import Path

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj.workspace import sweep

MODELS = Path(__file__).resolve().parent.parent / "models"


@pytest.fixture(scope="module")
def rps_map():
    mech = pkm_dhj.load(MODELS / "3rps.urdf")
    return sweep(mech, ["z=536.4mm:736.4mm:6", "theta=0:40deg:11", "psi=0:360deg:73"])


@pytest.fixture(scope="module")
def tricept_map():
    mech = pkm_dhj.load(MODELS / "tricept.urdf")
    return sweep(mech, ["x=-500mm:500mm:21", "y=-500mm:500mm:21", "z=1000mm:1200mm:5"])


def test_rps_best_at_theta_zero(rps_map):
    kappa = rps_map["kappa"].values  # (z, theta, psi)
    assert np.isfinite(kappa).all()
    for kz in kappa:
        assert kz.min() == pytest.approx(kz[0].min())
        np.testing.assert_allclose(kz[0], 1.0, atol=1e-9)  # isotropic at the home orientation


def test_rps_worst_on_the_rim_near_0_120_240_deg(rps_map):
    kappa = rps_map["kappa"].values
    psi_deg = np.degrees(rps_map["psi"].values)
    for kz in kappa:
        theta_idx, _ = np.unravel_index(kz.argmax(), kz.shape)
        assert theta_idx == kz.shape[0] - 1  # theta = 40 deg
        rim = kz[-1]
        top = psi_deg[np.argsort(rim)[-6:]] % 360.0
        distance = np.min(np.abs(((top[:, None] - np.array([0, 120, 240, 360])) + 180) % 360 - 180), axis=1)
        assert distance.max() <= 20.0, top
        assert rim.max() > 1.5 * kz[1].max()  # the rim is much worse than near the centre


def test_rps_three_fold_symmetry(rps_map):
    kappa = rps_map["kappa"].values
    step = 24  # 120 deg on a 5 deg grid
    np.testing.assert_allclose(kappa[:, :, step:-1], kappa[:, :, : -1 - step], rtol=1e-8)


def test_rps_worst_falls_slightly_as_z_rises(rps_map):
    worst = rps_map["kappa"].max(("theta", "psi")).values
    z = rps_map["z"].values
    slope = np.polyfit(z, worst, 1)[0]
    assert slope < 0 and worst[-1] < worst[0]
    assert (worst[0] - worst[-1]) / worst[0] < 0.05  # "slightly"


def test_tricept_best_on_the_axis_worst_on_the_boundary(tricept_map):
    ds = tricept_map.transpose("z", "x", "y", ...)
    X, Y = np.meshgrid(ds["x"].values, ds["y"].values, indexing="ij")
    r = np.hypot(X, Y)
    inside = r <= 0.5 + 1e-9
    centre = (np.abs(X) < 1e-12) & (np.abs(Y) < 1e-12)
    for kz in ds["kappa"].values:
        values = np.where(inside, kz, np.nan)
        assert np.isfinite(values[inside]).all()
        assert kz[centre][0] == pytest.approx(np.nanmin(values))
        assert r[np.unravel_index(np.nanargmax(values), values.shape)] >= 0.45  # on (the grid's) boundary


def test_tricept_worse_as_z_rises(tricept_map):
    ds = tricept_map
    axis = ds["kappa"].sel(x=0.0, y=0.0, method="nearest").values
    assert np.all(np.diff(axis) > 0)
    r = np.hypot(ds["x"], ds["y"])
    worst = ds["kappa"].where(r <= 0.5 + 1e-9).max(("x", "y")).values
    assert np.all(np.diff(worst) > 0)
