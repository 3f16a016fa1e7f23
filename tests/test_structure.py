"""The code's organisation: import boundaries, immutable values, batches, error classes, stated defaults."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj.errors import JointLimitError, PkmError, SweepFileError, UnreachablePoseError
from pkm_dhj.grid import parse_axis
from pkm_dhj.solve import SolveResult


def test_the_paper_module_is_never_imported_by_the_pipeline(tmp_path):
    """``pkm_dhj.paper`` holds the test oracles: loading, solving, sweeping, the CLI and the viewer never import it."""
    code = f"""
import sys
import pkm_dhj, pkm_dhj.cli, pkm_dhj.viewer, pkm_dhj.workspace, pkm_dhj.plots
from pkm_dhj.cli import main
assert main(["kappa", "models/3rps.urdf", "--pose", "z=636.4mm", "theta=20deg", "psi=30deg", "--json"]) == 0
assert main(["sweep", "models/tricept.urdf", "--grid", "x=0:0.1:2", "--grid", "y=0", "--grid", "z=1.1",
             "-o", r"{tmp_path / "s.nc"}", "--no-progress"]) == 0
assert main(["plot", r"{tmp_path / "s.nc"}", "-o", r"{tmp_path / "s.png"}"]) == 0
pkm_dhj.viewer.build_scene("models/3rps.urdf", ["z=636.4mm", "theta=0", "psi=0"]).close()
assert "pkm_dhj.paper" not in sys.modules, "the pipeline imported pkm_dhj.paper"
"""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]


def test_mechanism_is_immutable_and_complete(mechanisms):
    mech = mechanisms["3rps"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        mech.mobility = 5
    assert not hasattr(mech, "_cache")
    assert mech.structure is not None and mech.reference is not None and mech.reference.converged[0]
    assert mech.system("inverse") is mech.system("inverse")
    with pytest.raises(ValueError, match="mode must be"):
        mech.system("sideways")


def test_batches_take_put_and_concatenate_themselves(mechanisms):
    mech = mechanisms["3rps"]
    sys_ = mech.system("inverse")
    values = np.array([[0.6, 0.1, 0.2], [0.62, 0.2, 1.0], [0.65, 0.3, 2.0]])
    result = sys_.solve_from_reference(values)
    assert len(result) == 3 and len(result.placements) == 3
    first, rest = result.take(slice(0, 1)), result.take(np.array([False, True, True]))
    joined = SolveResult.concatenate([first, rest])
    for name in ("residual", "converged", "limit_violation", "flipped"):
        np.testing.assert_array_equal(getattr(joined, name), getattr(result, name))
    np.testing.assert_array_equal(joined.state.theta, result.state.theta)
    np.testing.assert_array_equal(joined.placements.R, result.placements.R)
    copy = result.take(slice(None))
    copy.put(np.array([2]), first)  # pose 0 written over pose 2
    np.testing.assert_array_equal(copy.state.theta[2], result.state.theta[0])
    np.testing.assert_array_equal(copy.placements.p[2], result.placements.p[0])
    np.testing.assert_array_equal(result.state.theta[2], joined.state.theta[2])  # the original is untouched


def test_joint_limit_error_is_a_full_unreachable_pose_error():
    exc = JointLimitError("3rps: z = 2 m puts joint 'leg1_P' at 1.4", "leg1_P", 1.4, -0.4, 0.4)
    assert isinstance(exc, UnreachablePoseError) and isinstance(exc, PkmError)
    assert exc.residual == 0.0 and exc.closure == ""
    assert str(exc).endswith("pass check_limits=False to ignore the limits")
    cli = exc.with_remedy("use --no-limits to ignore them")
    assert str(cli) == "3rps: z = 2 m puts joint 'leg1_P' at 1.4; use --no-limits to ignore them"
    assert (cli.joint, cli.value, cli.lower, cli.upper) == ("leg1_P", 1.4, -0.4, 0.4)


def test_missing_sweep_file_is_a_sweep_file_error(tmp_path):
    from pkm_dhj.results import open_sweep

    with pytest.raises(SweepFileError, match="no such sweep file") as info:
        open_sweep(tmp_path / "none.nc")
    assert info.value.path == str(tmp_path / "none.nc")


def test_default_beta_says_where_it_came_from(mechanisms):
    assert "three platform joint centres" in pkm_dhj.make_spec(mechanisms["3rps"]).beta_from
    delta = pkm_dhj.make_spec(mechanisms["delta"])
    assert "paper's default" in delta.beta_from and "6 joint centres" in delta.beta_from
    assert pkm_dhj.make_spec(mechanisms["stewart"]).beta_from == "model file"
    assert pkm_dhj.make_spec(mechanisms["3rps"], beta=(0.0, 2.0, 4.0)).beta_from == "user"


def test_a_fixed_coordinate_is_one_value(mechanisms):
    """``roll=0`` is a one-value axis (no need for roll=0:0:1)."""
    axis = parse_axis("roll=0")
    assert axis.name == "roll" and axis.values.tolist() == [0.0]
    from pkm_dhj.workspace import sweep

    ds = sweep(
        mechanisms["stewart"],
        ["x=-0.05:0.05:3", "y=0", "z=600mm", "roll=0", "pitch=0", "yaw=0:10deg:2"],
        progress=False,
    )
    assert ds["kappa"].shape == (3, 1, 1, 1, 1, 2) and (ds["status"].values == 0).all()


def test_results_and_shared_specs_are_read_only(mechanisms):
    """A result's arrays, and the rows of the spec a mechanism's analyses share, cannot be changed in place:
    kappa after an attempt equals kappa before (the paper's closed form at this pose)."""
    mech = mechanisms["3rps"]
    conf = pkm_dhj.solve_pose(mech, z=0.62, theta=0.3, psi=0.7)
    d = conf.dexterity()
    for array in (d.spec.J_pa0, d.J_pa, d.singular_values, conf.theta, conf.R_world_platform, conf.p_world_Oprime):
        with pytest.raises(ValueError, match="read-only"):
            array[0] *= 2.0
    for name in ("theta", "R_world_platform", "p_world_Oprime"):
        with pytest.raises(AttributeError):
            setattr(conf, name, np.zeros(3))
    assert isinstance(mech.dof_names, tuple)
    again = pkm_dhj.solve_pose(mech, z=0.62, theta=0.3, psi=0.7).dexterity()
    from pkm_dhj import paper

    assert again.kappa == d.kappa == pytest.approx(float(paper.rps_dhj(0.62, 0.3, 0.7)[1][0]), rel=1e-10)


def test_a_spec_of_another_mechanism_is_refused(mechanisms):
    """The Tricept's eq. 14 spec (x y z task) and the Stewart's six rows mean nothing for the 3-RPS."""
    rps = mechanisms["3rps"]
    conf = pkm_dhj.solve_pose(rps, z=0.62, theta=0.3, psi=0.7)
    with pytest.raises(pkm_dhj.OptionError, match="eq. 14 with translation coordinates needs the task coordinates"):
        conf.dexterity(spec=pkm_dhj.make_spec(mechanisms["tricept"]))
    with pytest.raises(pkm_dhj.OptionError, match="6 rows given"):
        pkm_dhj.workspace.sweep(rps, ["z=0.62", "theta=0.3", "psi=0.7"], spec=pkm_dhj.make_spec(mechanisms["stewart"]))
    with pytest.raises(TypeError, match="spec must be a DhjSpec"):
        conf.dexterity(spec="eq12")
    # a spec that fits is taken with this mechanism's units verdict (the Delta's actuators are revolute: 1/m)
    rows = ("$0,10", "$0,20", "$0,30")
    prismatic = pkm_dhj.make_spec(mechanisms["tricept"], rows=rows, p=0.1)
    delta = pkm_dhj.solve_pose(mechanisms["delta"], x=0.05, y=0.0, z=-0.48).dexterity(spec=prismatic)
    assert prismatic.units.unit == "1" and delta.spec.units.unit == "1/m" and not delta.dimensionless
    assert delta.kappa == pytest.approx(
        pkm_dhj.solve_pose(mechanisms["delta"], x=0.05, y=0.0, z=-0.48).dexterity(rows=rows, p=0.1).kappa, rel=1e-14
    )
    with pytest.raises(TypeError, match="unknown option 'metod'; did you mean 'method'?"):
        conf.dexterity(metod="eq14")


def test_api_misuse_is_refused_by_name(mechanisms, tmp_path):
    import pkm_dhj.describe
    import pkm_dhj.plots
    import pkm_dhj.workspace

    rps, tricept = mechanisms["3rps"], mechanisms["tricept"]
    for call in (
        lambda: pkm_dhj.solve_pose("models/3rps.urdf", z=0.6, theta=0, psi=0),
        lambda: pkm_dhj.make_spec("3rps"),
        lambda: pkm_dhj.describe.text("models/3rps.urdf"),
    ):
        with pytest.raises(TypeError, match="the mechanism must be a Mechanism"):
            call()
    with pytest.raises(TypeError, match="start must be a Configuration"):
        pkm_dhj.solve_pose(rps, start=3, z=0.6, theta=0, psi=0)
    with pytest.raises(pkm_dhj.CoordinateError, match="start is a configuration of tricept"):
        pkm_dhj.solve_pose(rps, start=pkm_dhj.solve_pose(tricept, x=0, y=0, z=1.1), z=0.6, theta=0, psi=0)
    with pytest.raises(pkm_dhj.CoordinateError, match="z=True is not a number"):
        pkm_dhj.solve_pose(rps, z=True, theta=0, psi=0)
    with pytest.raises(pkm_dhj.CoordinateError, match="poses must be numbers"):
        pkm_dhj.workspace.sweep_poses(rps, [["a", 0.1, 0.2]])
    conf = pkm_dhj.solve_pose(rps, z=0.62, theta=0.3, psi=0.7)
    with pytest.raises(pkm_dhj.OptionError, match="p .* must be a number or a text with a unit"):
        conf.dexterity(p=[0.2])
    # the command line's texts are read as it reads them
    by_text = conf.dexterity(p="250mm", rows="$1,20 $2,20 $3,20", beta="330deg 210deg 90deg")
    assert by_text.kappa == pytest.approx(conf.dexterity().kappa, rel=1e-13)
    ds = pkm_dhj.workspace.sweep(rps, ["z=0.62", "theta=0:0.3:2", "psi=0:1:2"], progress=False)
    with pytest.raises(pkm_dhj.OptionError, match="unknown format 'xyz'"):
        pkm_dhj.plots.plot_sweep(ds, tmp_path / "x.xyz")
    with pytest.raises(pkm_dhj.OptionError, match="does not exist"):
        pkm_dhj.plots.plot_sweep(ds, tmp_path / "no" / "x.png")
    with pytest.raises(pkm_dhj.OptionError, match="the sweep has no x y"):
        pkm_dhj.plots.plot_xy_maps(ds)


def test_errors_pickle_with_their_attributes():
    """A worker's error reaches the process that started the work whole (Dask and process pools pickle it)."""
    import pickle

    from pkm_dhj.errors import NameNotFound, SingularityError

    for error in (
        SingularityError("3rps: actuation singularity at z=0 m", "actuation"),
        JointLimitError("3rps: z=2 m puts joint 'leg1_P' at 1.4 m", "leg1_P", 1.4, -0.4, 0.4),
        NameNotFound("joint", "leg3_p", ["leg3_P"], "3rps.urdf"),
        UnreachablePoseError("3rps: cannot reach z=2 m", "leg1_S", 0.3),
    ):
        back = pickle.loads(pickle.dumps(error))
        assert type(back) is type(error) and str(back) == str(error) and back.__dict__ == error.__dict__


H4 = Path(__file__).resolve().parent / "data" / "h4_schoenflies.urdf"  # four arms, rod pairs, platform in 3 parts


def test_an_ill_conditioned_exact_loop_is_not_named_a_near_miss():
    """The H4 (Schoenflies, 4 DOF, eight idle rod spins) declared with three actuators: refused with the mobility
    and the actuators to declare, without a near-miss note (its loops are merely ill-conditioned at q = 0,
    relative singular value 6e-3: 'miss concurrency by 554 mm, fix the model' misled)."""
    text = H4.read_text()
    mech = pkm_dhj.loads(text, source="h4")
    assert mech.mobility == 4 and mech.structure.idle == 8 and mech.topology == "graph"
    assert '<pkm:actuated joint="sh4"/>' in text
    with pytest.raises(pkm_dhj.MobilityError) as info:
        pkm_dhj.loads(text.replace('<pkm:actuated joint="sh4"/>', ""), source="h4_three")
    message = str(info.value)
    assert "4 degrees of freedom, but 3 joints are declared actuated" in message and "declare 4" in message
    assert "miss concurrency" not in message and "fix the model" not in message
