"""Regenerate the paper's Fig. 6: kappa(J_pa) of the Tricept (3-UPS&UP) over its cylinder.

Sweeps O' over the task workspace of METHOD.md sec. 6 (a cylinder of radius
500 mm, z 1000..1200 mm) on an x-y grid, and draws kappa over the disc at
three heights (eq. 14, translations of O' as independent coordinates)::

    python scripts/fig6_tricept.py         # writes docs/figures/fig6_tricept.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import pkm_dhj
from pkm_dhj.plots import plot_xy_maps
from pkm_dhj.workspace import save, sweep

ROOT = Path(__file__).resolve().parent.parent
RADIUS = 0.5  # [m]


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default=str(ROOT / "docs" / "figures" / "fig6_tricept.png"))
    parser.add_argument("--sweep", default=None, help="also save the sweep to this NetCDF file")
    args = parser.parse_args(argv)
    mech = pkm_dhj.load(ROOT / "models" / "tricept.urdf")
    ds = sweep(mech, ["x=-500mm:500mm:51", "y=-500mm:500mm:51", "z=1000mm:1200mm:11"], workers=2)
    if args.sweep:
        save(ds, args.sweep)
    plot_xy_maps(ds, args.output, z_panels=3, radius=RADIUS)
    inside = np.hypot(*np.meshgrid(ds["x"].values, ds["y"].values, indexing="ij")) <= RADIUS + 1e-9
    kappa = ds["kappa"].transpose("z", "x", "y").values[:, inside]
    print(f"wrote {args.output}: kappa {np.nanmin(kappa):.4f}..{np.nanmax(kappa):.4f} inside the cylinder")


if __name__ == "__main__":
    main()
