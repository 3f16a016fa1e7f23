"""Regenerate the paper's Fig. 4: kappa(J_pa) of the 3-RPS over its tilt disc.

Sweeps the task workspace of METHOD.md sec. 6 (theta 0..40 deg, psi 0..360 deg,
z 536.4..736.4 mm), saves the sweep, and draws the tilt disc
``theta_x = theta cos psi``, ``theta_y = theta sin psi`` at three heights::

    python scripts/fig4_3rps.py            # writes docs/figures/fig4_3rps.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pkm_dhj
from pkm_dhj.plots import plot_tilt_disc
from pkm_dhj.workspace import figures_of_merit, save, sweep

ROOT = Path(__file__).resolve().parent.parent


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default=str(ROOT / "docs" / "figures" / "fig4_3rps.png"))
    parser.add_argument("--sweep", default=None, help="also save the sweep to this NetCDF file")
    args = parser.parse_args(argv)
    mech = pkm_dhj.load(ROOT / "models" / "3rps.urdf")
    ds = sweep(mech, ["z=536.4mm:736.4mm:21", "theta=0:40deg:41", "psi=0:360deg:73"])
    if args.sweep:
        save(ds, args.sweep)
    plot_tilt_disc(ds, args.output, z_panels=3)
    merit = figures_of_merit(ds)
    print(f"wrote {args.output}: kappa {merit['best_kappa']:.4f}..{merit['worst_kappa']:.4f}, GCI {merit['gci']:.4f}")


if __name__ == "__main__":
    main()
