"""Jacobians against finite differences of the forward problem.

For each bundled model and a few random poses (fixed seed), every actuator k is
moved by +-h with ``solve_forward`` started from the pose.  From the two
neighbouring poses:

* the displacement of each chosen platform point P_i = R p_i0 + O' along its
  platform-fixed axis R e_i0 (taken at the centre pose), divided by 2h, is
  column k of ``inv(J_pa)`` (eq. 12; for eq. 14 the velocity of O' itself);
* the platform twist at O' (world axes), ``v = dO'/dt`` and ``w`` from
  ``R(+h) R(-h)^T = exp(2h [w]x)``, satisfies ``J $t = [e_k; 0]`` (eq. 8).

Step h = 1e-6 [m]; central differences are then accurate to ~1e-10 relative,
far inside the stated tolerance of 1e-6 relative.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from oracles import SAMPLERS, TASKS

import pkm_dhj

H = 1e-6  # actuator step [m or rad]
RTOL = 1e-6  # relative to the largest entry of the matrix compared
N_POSES = 4


def _poses(model: str, seed: int) -> list[dict[str, float]]:
    """Random task coordinates inside the paper's workspaces, or the documented ones of the oracles [m, rad]."""
    rng = np.random.default_rng(seed)
    if model in SAMPLERS:
        return [dict(zip(TASKS[model], map(float, task))) for task in SAMPLERS[model](rng, N_POSES)]
    out = []
    for _ in range(N_POSES):
        if model == "3rrr":  # planar: x, y within 40 mm, yaw within 0.3 rad
            out.append({"x": rng.uniform(-0.04, 0.04), "y": rng.uniform(-0.04, 0.04), "yaw": rng.uniform(-0.3, 0.3)})
        elif model == "tricept":  # cylinder r 500 mm, z 1000..1200 mm
            r, a = 0.5 * math.sqrt(rng.uniform()), rng.uniform(0.0, 2 * math.pi)
            out.append({"x": r * math.cos(a), "y": r * math.sin(a), "z": rng.uniform(1.0, 1.2)})
        else:  # theta 0..40 deg, psi 0..360 deg, z 536.4..736.4 mm
            out.append(
                {
                    "z": rng.uniform(0.5364, 0.7364),
                    "theta": rng.uniform(0.0, math.radians(40.0)),
                    "psi": rng.uniform(0.0, 2 * math.pi),
                }
            )
    return out


# (model, dexterity options): every bundled model with its own settings, plus other point sets
CASES = [
    ("3rps", {}),
    ("3rps_tree", {}),
    ("tricept", {}),  # eq. 14: J_pa maps the velocity of O' to the actuator rates
    ("tricept", {"method": "eq12", "rows": ("$0,30", "$4,10", "$4,20")}),
    ("3rps", {"rows": ("$1,20", "$2,20", "$4,10"), "p": 0.1, "beta": (0.0, 2 * math.pi / 3, 4 * math.pi / 3)}),
    ("3rrr", {}),  # revolute actuators (h in rad), revolute closures, overconstrained J
    ("delta", {}),  # graph path: parallelograms of S-S rods with idle spins, revolute actuators
    ("stewart", {}),  # 6-UPS, six task coordinates
    ("3prs", {}),  # actuated vertical rails
    ("spm", {}),  # pure rotations, overconstrained spherical wrist
]
SEEDS = {"3rps": 11, "3rps_tree": 12, "tricept": 13, "3rrr": 14, "delta": 15, "stewart": 16, "3prs": 17, "spm": 18}
POSES = {name: _poses(name, seed) for name, seed in SEEDS.items()}
PARAMS = [
    pytest.param(model, options, k, id=f"{model}-{'-'.join(options.get('rows', [options.get('method', 'model')]))}-{k}")
    for model, options in CASES
    for k in range(N_POSES)
]


def _neighbours(mech, conf):
    """For each actuator, the configurations at its value +h and -h."""
    pairs = []
    for name, value in conf.actuators.items():
        plus = pkm_dhj.solve_forward(mech, start=conf, **{**conf.actuators, name: value + H})
        minus = pkm_dhj.solve_forward(mech, start=conf, **{**conf.actuators, name: value - H})
        pairs.append((plus, minus))
    return pairs


@pytest.fixture(scope="module")
def solved(mechanisms):
    """Cache: (model, pose index) -> (configuration, neighbours)."""
    cache = {}

    def get(model, k):
        if (model, k) not in cache:
            mech = mechanisms[model]
            conf = pkm_dhj.solve_pose(mech, **POSES[model][k])
            cache[model, k] = conf, _neighbours(mech, conf)
        return cache[model, k]

    return get


def _assert_close(got, expected, what):
    err = np.abs(got - expected).max()
    scale = np.abs(expected).max()
    assert err <= RTOL * scale, f"{what}: max error {err:.3g} against entries up to {scale:.3g}\n{got}\n{expected}"


@pytest.mark.parametrize(("model", "options", "k"), PARAMS)
def test_inverse_dhj_against_finite_differences(solved, oracle, model, options, k):
    conf, pairs = solved(model, k)
    d = conf.dexterity(**options)
    for key in ("p", "beta"):
        if key in options:
            assert getattr(d.spec, key) == pytest.approx(options[key])
    R = conf.R_world_platform
    f = len(pairs)
    fd = np.zeros((f, f))
    for col, (plus, minus) in enumerate(pairs):
        if d.method == "eq14":
            fd[:, col] = (plus.p_world_Oprime - minus.p_world_Oprime) / (2 * H)
            continue
        for row, name in enumerate(d.rows):
            point, axis = oracle.point_and_axis(name, d.spec.p, d.spec.beta)
            P_plus = plus.R_world_platform @ point + plus.p_world_Oprime
            P_minus = minus.R_world_platform @ point + minus.p_world_Oprime
            fd[row, col] = (P_plus - P_minus) @ (R @ axis) / (2 * H)
    _assert_close(fd, np.linalg.inv(d.J_pa), f"{model} {options} pose {POSES[model][k]}: inv(J_pa)")


@pytest.mark.parametrize("k", range(N_POSES))
@pytest.mark.parametrize("model", ["3rps", "3rps_tree", "tricept", "delta", "stewart", "3prs", "spm"])
def test_generalized_jacobian_against_finite_differences(solved, model, k):
    conf, pairs = solved(model, k)
    gj = conf.generalized_jacobian()
    f = len(pairs)
    twists = np.zeros((6, f))  # platform twist at O', world axes, per unit rate of each actuator
    for col, (plus, minus) in enumerate(pairs):
        twists[:3, col] = (plus.p_world_Oprime - minus.p_world_Oprime) / (2 * H)
        twists[3:, col] = pin.log3(plus.R_world_platform @ minus.R_world_platform.T) / (2 * H)
    J = gj.J[0]
    assert J.shape == (f + gj.J_c.shape[1], 6)
    expected = np.vstack([np.eye(f), np.zeros((J.shape[0] - f, f))])
    _assert_close(J @ twists, expected, f"{model} pose {POSES[model][k]}: J $t = [qdot_a; 0]")
    _assert_close(gj.J_a[0] @ twists, np.eye(f), f"{model}: J_a $t = qdot_a")
