"""Work is bounded: continuation walks a bounded number of steps, sweeps refuse what would not fit in memory."""

from __future__ import annotations

import pytest

import pkm_dhj
from pkm_dhj.solve import MAX_CONTINUATION_STEPS
from pkm_dhj.workspace import sweep


def test_continuation_to_a_far_target_is_bounded(mechanisms):
    """z = 1e4 m would take about 1e5 steps of 10 % of the model size: it ends after at most the bound."""
    sys_ = mechanisms["3rps"].system("inverse")
    calls = []
    original = sys_.solve

    def counting(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    sys_.solve = counting  # count the continuation steps of this one system
    try:
        with pytest.raises(pkm_dhj.UnreachablePoseError, match="cannot reach z=10000"):
            pkm_dhj.solve_pose(mechanisms["3rps"], z=1e4, theta=0.0, psi=0.0)
    finally:
        del sys_.solve
    assert len(calls) <= MAX_CONTINUATION_STEPS


def test_sweep_too_big_for_memory_is_refused_before_allocating(mechanisms):
    with pytest.raises(pkm_dhj.CoordinateError, match=r"1,000,000,000 poses needs about 135 GiB .* smaller grid"):
        sweep(mechanisms["3rps"], ["z=0.5:0.7:1000", "theta=0:0.5:1000", "psi=0:6:1000"])


def test_absurd_point_set_size_is_refused_in_the_python_api(mechanisms):
    with pytest.raises(pkm_dhj.OptionError, match="the size p = 1e\\+300 m of the point set is beyond"):
        pkm_dhj.make_spec(mechanisms["3rps"], p=1e300)
