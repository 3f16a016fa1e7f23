"""Forward(inverse(pose)) returns the pose, for every bundled model, from q = 0 and from a nearby start."""

import math
from pathlib import Path

import numpy as np
import pytest
from oracles import SAMPLERS, TASKS

import pkm_dhj

MODELS = Path(__file__).resolve().parent.parent / "models"


def random_tasks(name: str, n: int, seed: int) -> list[dict[str, float]]:
    rng = np.random.default_rng(seed)
    if name in SAMPLERS:
        return [dict(zip(TASKS[name], map(float, task))) for task in SAMPLERS[name](rng, n)]
    out = []
    for _ in range(n):
        if name == "tricept":
            r, a = 0.5 * math.sqrt(rng.uniform()), rng.uniform(0, 2 * math.pi)
            out.append({"x": r * math.cos(a), "y": r * math.sin(a), "z": rng.uniform(1.0, 1.2)})
        elif name == "3rrr":
            out.append({"x": rng.uniform(-0.04, 0.04), "y": rng.uniform(-0.04, 0.04), "yaw": rng.uniform(-0.3, 0.3)})
        else:
            out.append(
                {
                    "z": rng.uniform(0.5364, 0.7364),
                    "theta": rng.uniform(0, math.radians(40)),
                    "psi": rng.uniform(0, 2 * math.pi),
                }
            )
    return out


@pytest.mark.parametrize("name", ["3rps", "3rps_tree", "tricept", "3rrr", "delta", "stewart", "3prs", "spm"])
def test_forward_of_inverse_is_the_pose(name):
    mech = pkm_dhj.load(MODELS / f"{name}.urdf")
    # idle spins (the Delta's rods) move nothing: the two solves need not agree on them
    idle = {n for joints in mech.structure.idle_joints for n in joints}
    kept = [k for k, n in enumerate(mech.dof_names) if n not in idle]
    for task in random_tasks(name, 5, seed=len(name)):
        pose = pkm_dhj.solve_pose(mech, **task)
        back = pkm_dhj.solve_forward(mech, **pose.actuators)
        np.testing.assert_allclose(back.R_world_platform, pose.R_world_platform, atol=1e-9)
        np.testing.assert_allclose(back.p_world_Oprime, pose.p_world_Oprime, atol=1e-9)
        np.testing.assert_allclose(back.theta[kept], pose.theta[kept], atol=1e-8)
        near = pkm_dhj.solve_forward(mech, start=pose, **pose.actuators)
        np.testing.assert_allclose(near.theta, pose.theta, atol=1e-9)
        assert back.residual < 1e-10 and near.residual < 1e-10
