"""Sweeps across singular and mode-changing regions agree with single poses cell by cell.

Each bundled model is swept over a grid reaching beyond its workspace, into
regions where limbs stretch out and working modes change.  Every cell the
sweep reports ok must equal an independent cold single-pose solve (and that
solve must succeed); cells reached only in another mode are flagged
``mode-change``, limb singularities ``singular-limb``, never a number.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj.analysis import STATUS
from pkm_dhj.workspace import sweep

GRIDS = {
    "3rrr": ["x=-0.2:0.2:9", "y=-0.2:0.2:9", "yaw=0:40deg:3"],  # elbows flip, legs stretch out
    "3rps": ["z=0.45:0.85:5", "theta=0:60deg:5", "psi=0:360deg:7"],
    "3rps_tree": ["z=0.45:0.85:4", "theta=0:60deg:4", "psi=0:360deg:5"],
    "tricept": ["x=-0.8:0.8:7", "y=-0.8:0.8:7", "z=0.9:1.3:3"],
    "delta": ["x=-0.4:0.4:7", "y=-0.4:0.4:7", "z=-0.75:-0.25:4"],
    "3prs": ["z=0.35:0.65:4", "theta=0:50deg:5", "psi=0:360deg:6"],
    "spm": ["roll=-1.2:1.2:7", "pitch=-1.2:1.2:7", "yaw=-1:1:3"],
    "stewart": ["x=-0.3:0.3:5", "y=0", "z=0.4:0.8:4", "roll=-0.5:0.5:3", "pitch=0", "yaw=-0.8:0.8:3"],
}


@pytest.mark.parametrize("name", sorted(GRIDS))
def test_every_ok_cell_equals_a_single_pose(mechanisms, name):
    mech = mechanisms[name]
    ds = sweep(mech, GRIDS[name], progress=False)
    status = ds["status"].values
    kappa = ds["kappa"].values
    names = list(ds["kappa"].dims)
    checked = 0
    for idx in np.ndindex(status.shape):
        if status[idx] != 0:
            assert np.isnan(kappa[idx])
            continue
        pose = {n: float(ds[n].values[i]) for n, i in zip(names, idx)}
        single = pkm_dhj.solve_pose(mech, **pose, check_limits=True).dexterity().kappa
        assert kappa[idx] == pytest.approx(single, rel=1e-9 * max(1.0, single)), (name, pose)
        checked += 1
    assert checked > 0


def test_3rrr_sweep_leaves_no_flipped_elbow_and_no_stretched_leg(mechanisms):
    """The issue's cells: (-0.19, -0.07, 20 deg) and (0.14, -0.13, 10 deg) equal the single poses; the
    stretched leg at (0, -0.15, 0) is a limb singularity, in the sweep and as a single pose."""
    mech = mechanisms["3rrr"]
    ds = sweep(mech, ["x=-0.19,0,0.14", "y=-0.15,-0.13,-0.07", "yaw=0,10deg,20deg"], progress=False)
    for x, y, yaw in ((-0.19, -0.07, np.radians(20)), (0.14, -0.13, np.radians(10))):
        cell = ds.sel(x=x, y=y, yaw=yaw)
        assert STATUS[int(cell["status"])] == "ok"
        single = pkm_dhj.solve_pose(mech, x=x, y=y, yaw=yaw).dexterity().kappa
        # before: 64.62 against 85.76 and 7.46 against 8.82 (flipped elbows); now equal up to the solver tolerances
        assert float(cell["kappa"]) == pytest.approx(single, rel=1e-6)
    stretched = ds.sel(x=0.0, y=-0.15, yaw=0.0)
    assert STATUS[int(stretched["status"])] == "singular-limb" and np.isnan(float(stretched["kappa"]))
    with pytest.raises(pkm_dhj.SingularityError) as info:
        pkm_dhj.solve_pose(mech, x=0.0, y=-0.15, yaw=0.0).dexterity()
    assert info.value.kind == "limb"


def test_a_flipped_elbow_is_another_mode(mechanisms):
    """An elbow flipped by hand (from another start) is another mode: the mode code differs (here det(J_pa)
    keeps its sign, the limb's branch sign does not), and a sweep or a cold solve never reports it."""
    from pkm_dhj.analysis import evaluate, reference_mode

    mech = mechanisms["3rrr"]
    spec = pkm_dhj.make_spec(mech)
    ref = reference_mode(mech, spec)
    assert ref >= 0
    conf = pkm_dhj.solve_pose(mech, x=0.02, y=0.01, yaw=0.1)
    assert evaluate(mech, spec, conf._one()).mode[0] == ref
    # the other elbow of leg 1: mirror its middle joint about the line from its base joint to its platform joint
    flipped = mech.system("inverse")
    state = conf._one().state.take(slice(None))
    k1, k2 = mech.dof_names.index("leg1_R1"), mech.dof_names.index("leg1_R2")
    # for two equal-length-free links the mirror is theta1' = theta1 + 2 a, theta2' = -theta2 (relative angles)
    state.theta[0, k2] = -state.theta[0, k2] - 2 * _rest_angle(mech)
    state.theta[0, k1] += _mirror_shift(mech, conf)
    state.theta[0, [k1, k2]] = (state.theta[0, [k1, k2]] + np.pi) % (2 * np.pi) - np.pi  # within the URDF limits
    result = flipped.solve(state)
    assert result.converged[0]
    other = evaluate(mech, spec, result)
    assert other.code[0] == 0 and other.mode[0] >= 0 and other.mode[0] != ref
    flagged = evaluate(mech, spec, result, reference_mode=ref)
    assert flagged.status[0] == "mode-change" and np.isnan(flagged.kappa[0])


def _rest_angle(mech) -> float:
    """The middle joint's angle at q = 0 between crank and rod (relative), [rad]."""
    ref = mech.reference
    fk = ref.placements
    j1 = mech.kinematics.joint_of_dof[mech.dof_names.index("leg1_R1")]
    j2 = mech.kinematics.joint_of_dof[mech.dof_names.index("leg1_R2")]
    crank = fk.p[0, j2] - fk.p[0, j1]
    tip = [c for c in mech.closures if c.name == "leg1_R3"][0].frame1
    _, p_tip = tip.world(fk.R[:, tip.joint], fk.p[:, tip.joint])
    rod = p_tip[0] - fk.p[0, j2]
    return float(np.arctan2(np.cross(crank, rod)[2], crank @ rod))


def _mirror_shift(mech, conf) -> float:
    """Change of leg 1's crank angle that mirrors its elbow about the base-to-platform-joint line."""
    fk = conf._one().placements
    j1 = mech.kinematics.joint_of_dof[mech.dof_names.index("leg1_R1")]
    j2 = mech.kinematics.joint_of_dof[mech.dof_names.index("leg1_R2")]
    tip = [c for c in mech.closures if c.name == "leg1_R3"][0].frame1
    _, p_tip = tip.world(fk.R[:, tip.joint], fk.p[:, tip.joint])
    a, b, c = fk.p[0, j1], fk.p[0, j2], p_tip[0]
    line, crank = c - a, b - a
    return float(-2 * np.arctan2(np.cross(line, crank)[2], line @ crank))


FIVE_BAR = Path(__file__).resolve().parent / "data" / "spherical_five_bar.urdf"  # 2-DOF, roll pitch


def _walked(mech, roll: float, pitch: float, step: float = np.radians(1.0)):
    """The pose reached from q = 0 in steps of 1 deg, roll first, then pitch, each from the one before (start=):
    an independent path that stays in the reference mode (kappa at most 13 along it)."""
    conf = pkm_dhj.solve_pose(mech, roll=0.0, pitch=0.0)
    for r in np.linspace(0.0, roll, int(abs(roll) / step) + 2)[1:]:
        conf = pkm_dhj.solve_pose(mech, start=conf, roll=r, pitch=0.0)
    for p in np.linspace(0.0, pitch, int(abs(pitch) / step) + 2)[1:]:
        conf = pkm_dhj.solve_pose(mech, start=conf, roll=roll, pitch=p)
    return conf


@pytest.mark.filterwarnings("ignore::pkm_dhj.ModeChangeWarning")  # (cells in another mode, refused below)
def test_a_pose_the_straight_path_reaches_in_another_mode_is_reached_along_the_coordinates():
    """The spherical five-bar at roll 20 deg, pitch -20 deg: the straight continuation from q = 0 goes round
    the other side of a singular curve and ends with leg 2 on its other branch (another mode); moving roll
    first, then pitch, reaches the pose in the reference mode, as the 1-deg walk does.  A single pose and a
    sweep (both paths, compiled and numpy) find that solution, and a sweep's statuses are the single poses'."""
    from pkm_dhj import compiled
    from pkm_dhj.solve import system

    mech = pkm_dhj.load(FIVE_BAR)
    roll, pitch = np.radians(20.0), np.radians(-20.0)
    straight = system(mech, "inverse").solve_from_reference(np.array([[roll, pitch]]))
    walked = _walked(mech, roll, pitch)
    leg2 = mech.dof_names.index("leg2_A")
    assert abs(straight.state.theta[0, leg2] - walked.theta[leg2]) > 1.0  # (the other branch: 1.017 vs -0.770)
    conf = pkm_dhj.solve_pose(mech, roll=roll, pitch=pitch)
    np.testing.assert_allclose(conf.theta, walked.theta, atol=1e-10)
    assert conf.dexterity().kappa == pytest.approx(walked.dexterity().kappa, rel=1e-10)
    grid = ["roll=-30deg:30deg:13", "pitch=-30deg:30deg:13"]
    ds = sweep(mech, grid, progress=False)
    with compiled.disabled():
        slow = sweep(mech, grid, progress=False)
    np.testing.assert_array_equal(ds["status"].values, slow["status"].values)
    np.testing.assert_allclose(ds["kappa"].values, slow["kappa"].values, rtol=1e-10, equal_nan=True)
    cell = ds["kappa"].sel(roll=roll, pitch=pitch, method="nearest")
    assert float(cell) == pytest.approx(conf.dexterity().kappa, rel=1e-10)
    for i, j in np.ndindex(ds["status"].shape):  # every cell's status is the single pose's there
        r, p = float(ds["roll"][i]), float(ds["pitch"][j])
        try:
            pkm_dhj.solve_pose(mech, roll=r, pitch=p).dexterity()
            single = "ok"
        except pkm_dhj.ModeChangeError:
            single = "mode-change"
        except pkm_dhj.JointLimitError:
            single = "joint-limit"
        except pkm_dhj.UnreachablePoseError:
            single = "unreachable"
        assert STATUS[int(ds["status"][i, j])] == single, (np.degrees([r, p]), single)
    assert int((ds["status"].values == 0).sum()) == 47  # (42 by the straight paths alone)
