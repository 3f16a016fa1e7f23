"""Parametric models with xacro: the expanded defaults equal the bundled URDFs; arguments reach the geometry."""

from __future__ import annotations

import numpy as np
import pytest

import pkm_dhj
from pkm_dhj.workspace import sweep

GRIDS = {
    "3rps": ["z=536.4mm:736.4mm:5", "theta=0:40deg:5", "psi=0:360deg:9"],
    "tricept": ["x=-0.5:0.5:5", "y=-0.5:0.5:5", "z=1.0:1.2:3"],
}


@pytest.mark.parametrize("name", sorted(GRIDS))
def test_expanded_defaults_equal_the_bundled_model(mechanisms, name):
    mech = pkm_dhj.load(f"models/{name}.urdf.xacro")
    a = sweep(mech, GRIDS[name], progress=False)
    b = sweep(mechanisms[name], GRIDS[name], progress=False)
    np.testing.assert_array_equal(a["status"].values, b["status"].values)
    ok = a["status"].values == 0
    assert ok.any()
    np.testing.assert_allclose(a["kappa"].values[ok], b["kappa"].values[ok], rtol=1e-12, atol=0)


def test_arguments_with_units_reach_the_geometry():
    """a = 300 mm: the platform joint circle is wider, so the point set p (its radius) follows."""
    wide = pkm_dhj.load("models/3rps.urdf.xacro", args={"a": "300mm"})
    assert pkm_dhj.make_spec(wide).p == pytest.approx(0.3, rel=1e-12)
    same = pkm_dhj.load("models/3rps.urdf.xacro", args={"a": 0.25})
    assert pkm_dhj.make_spec(same).p == pytest.approx(0.25, rel=1e-12)


def test_undeclared_argument_is_refused():
    with pytest.raises(pkm_dhj.ModelError, match=r"xacro arguments \['radius'\] are not declared.*a \(default 0.25\)"):
        pkm_dhj.load("models/3rps.urdf.xacro", args={"radius": 0.3})


def test_cli_arg_option(capsys):
    import json

    from pkm_dhj.cli import main

    argv = [
        "kappa",
        "models/3rps.urdf.xacro",
        "--arg",
        "a=300mm",
        "--pose",
        "z=636.4mm",
        "theta=10deg",
        "psi=0",
        "--json",
    ]
    assert main(argv) == 0
    assert json.loads(capsys.readouterr().out)["p"] == pytest.approx(0.3)


def test_messages_name_elements_without_the_expanded_texts_line_numbers(tmp_path):
    """The expanded URDF's line numbers are not the file's (macros, includes): an element is named without one."""
    text = open("models/3rps.urdf.xacro").read()
    macro = 'frame2="platform_A${i}"/>'
    assert macro in text
    path = tmp_path / "bad.urdf.xacro"
    path.write_text(text.replace(macro, 'frame2="platform_B${i}"/>'))
    with pytest.raises(pkm_dhj.NameNotFound) as info:
        pkm_dhj.load(path)
    message = str(info.value)
    assert message.startswith(f"{path}: <pkm:closure name='leg1_S'>: no frame named 'platform_B1'"), message
    assert "(line" not in message
    assert "(line " in pkm_dhj.load("models/3rps.urdf").closures[0].element  # (a URDF's own lines are named)


def test_a_workers_reload_of_a_xacro_design_has_no_line_numbers_either(tmp_path):
    """What a study's worker loads (the expanded text, ``model.reload``) is named as the main process names it."""
    from pkm_dhj.model import reload
    from pkm_dhj.xacro_models import expand

    text = open("models/3rps.urdf.xacro").read().replace('frame2="platform_A${i}"/>', 'frame2="platform_B${i}"/>')
    path = tmp_path / "bad.urdf.xacro"
    path.write_text(text)
    with pytest.raises(pkm_dhj.NameNotFound) as info:
        reload(expand(path, {}), str(path))
    assert "<pkm:closure name='leg1_S'>: no frame named 'platform_B1'" in str(info.value)
    assert "(line" not in str(info.value)


def test_an_error_in_an_included_file_names_that_file_and_the_files_including_it(tmp_path):
    """xacro's line numbers are those of the file being read: the message names it, then its includers."""
    (tmp_path / "parts").mkdir()
    inner = tmp_path / "parts" / "leg.xacro"
    inner.write_text(
        '<?xml version="1.0"?>\n<robot xmlns:xacro="http://www.ros.org/wiki/xacro">\n  <pkm:x/>\n</robot>\n'
    )
    middle = tmp_path / "parts" / "legs.xacro"
    middle.write_text(
        '<robot xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:include filename="leg.xacro"/></robot>'
    )
    main = tmp_path / "main.urdf.xacro"
    main.write_text(
        '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        '  <xacro:include filename="parts/legs.xacro"/>\n</robot>\n'
    )
    with pytest.raises(pkm_dhj.ModelError) as info:
        pkm_dhj.load(main)
    message = str(info.value)
    assert message.startswith(f"{inner}: xacro could not expand the file"), message
    assert f"(included from {middle}, included from {main})" in message, message
    assert "line 3" in message and "\n" not in message, message


def test_find_resolves_a_package_as_package_uris_are_resolved(tmp_path, monkeypatch):
    """``$(find NAME)`` is the folder NAME of ROS_PACKAGE_PATH (or of this environment's share folders); a package
    found nowhere is named with the folders searched."""
    from pkm_dhj.xacro_models import expand

    rod = '<material name="rod"><color rgba="0.9 0.6 0.2 1"/></material>'
    text = open("models/3rps.urdf.xacro").read()
    assert rod in text
    folder = tmp_path / "pkgs" / "rps_parts" / "urdf"
    folder.mkdir(parents=True)
    (folder / "rod.xacro").write_text(f'<robot xmlns:xacro="http://www.ros.org/wiki/xacro">{rod}</robot>')
    main = tmp_path / "main.urdf.xacro"
    main.write_text(text.replace(rod, '<xacro:include filename="$(find rps_parts)/urdf/rod.xacro"/>'))
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "pkgs"))
    assert '<material name="rod">' in expand(main)
    assert pkm_dhj.load(main).dof_names == pkm_dhj.load("models/3rps.urdf.xacro").dof_names

    main.write_text(text.replace(rod, '<xacro:include filename="$(find no_such_pkg)/urdf/rod.xacro"/>'))
    with pytest.raises(pkm_dhj.ModelError) as info:
        pkm_dhj.load(main)
    message = str(info.value)
    assert message.startswith(f"{main}: "), message
    assert "$(find no_such_pkg): package 'no_such_pkg' not found" in message, message
    assert str(tmp_path / "pkgs") in message and "ament_index_python" not in message and "\n" not in message
