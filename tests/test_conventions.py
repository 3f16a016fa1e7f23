"""Closures declared the onshape-to-robot way (frame pairs) and the Gepetto way (robot.yaml)."""

import re
from pathlib import Path

import pytest

import pkm_dhj

MODELS = Path(__file__).resolve().parent.parent / "models"
RPS = (MODELS / "3rps.urdf").read_text()
TASK = {"z": 0.62, "theta": 0.3, "psi": 1.1}


def without(text: str, tag: str) -> str:
    return re.sub(rf"\s*<pkm:{tag} [^>]*/>", "", text)


@pytest.fixture(scope="module")
def reference_kappa():
    return pkm_dhj.solve_pose(pkm_dhj.load(MODELS / "3rps.urdf"), **TASK).dexterity().kappa


def test_onshape_closing_frames(reference_kappa):
    text = without(RPS, "closure")
    for i in (1, 2, 3):
        text = text.replace(f'"leg{i}_tip"', f'"closing_leg{i}_1"').replace(f'"platform_A{i}"', f'"closing_leg{i}_2"')
    mech = pkm_dhj.loads(text, source="3rps_onshape")
    assert sorted(c.name for c in mech.closures) == ["leg1", "leg2", "leg3"]
    assert all(c.type == "spherical" for c in mech.closures)
    assert pkm_dhj.solve_pose(mech, **TASK).dexterity().kappa == pytest.approx(reference_kappa, rel=1e-12)


def test_onshape_pair_already_declared_is_not_doubled():
    text = RPS
    for i in (1, 2, 3):
        text = text.replace(f'"leg{i}_tip"', f'"closing_leg{i}_1"').replace(f'"platform_A{i}"', f'"closing_leg{i}_2"')
    mech = pkm_dhj.loads(text, source="3rps_onshape_declared")
    assert sorted(c.name for c in mech.closures) == ["leg1_S", "leg2_S", "leg3_S"]


def test_gepetto_robot_yaml(tmp_path, reference_kappa):
    folder = tmp_path / "robot"
    folder.mkdir()
    (folder / "3rps.urdf").write_text(without(without(RPS, "closure"), "actuated"))
    (folder / "robot.yaml").write_text(
        "closed_loop:\n"
        + "".join(f"  - [leg{i}_tip, platform_A{i}]\n" for i in (1, 2, 3))
        + "type: ['3d', '3d', '3d']\n"
        + "name_mot: [leg1_P, leg2_P, leg3_P]\n"
    )
    mech = pkm_dhj.load(folder / "3rps.urdf")
    assert [c.name for c in mech.closures] == ["loop1", "loop2", "loop3"]
    assert mech.actuator_names == ["leg1_P", "leg2_P", "leg3_P"]
    assert pkm_dhj.solve_pose(mech, **TASK).dexterity().kappa == pytest.approx(reference_kappa, rel=1e-12)


def _gepetto_text() -> str:
    return (
        "closed_loop:\n"
        + "".join(f"  - [leg{i}_tip, platform_A{i}]\n" for i in (1, 2, 3))
        + "type: ['3d', '3d', '3d']\nname_mot: [leg1_P, leg2_P, leg3_P]\n"
    )


def test_gepetto_robot_yml_is_read_too(tmp_path, reference_kappa):
    """robot.yml (the other spelling) where there is no robot.yaml: read, and its errors name it; both there:
    robot.yaml is read, with a warning naming robot.yml as not read."""
    folder = tmp_path / "yml"
    folder.mkdir()
    (folder / "3rps.urdf").write_text(without(without(RPS, "closure"), "actuated"))
    (folder / "robot.yml").write_text(_gepetto_text())
    mech = pkm_dhj.load(folder / "3rps.urdf")
    assert [c.name for c in mech.closures] == ["loop1", "loop2", "loop3"]
    assert pkm_dhj.solve_pose(mech, **TASK).dexterity().kappa == pytest.approx(reference_kappa, rel=1e-12)
    (folder / "robot.yml").write_text("closed_loop:\n  - [leg1_tip, platform_A1]\ntype: ['4d']\n")
    with pytest.raises(pkm_dhj.ModelError, match=r"robot\.yml.*'4d'"):
        pkm_dhj.load(folder / "3rps.urdf")
    (folder / "robot.yaml").write_text(_gepetto_text())
    with pytest.warns(UserWarning, match=r"robot\.yml is not read: robot\.yaml beside it is"):
        assert pkm_dhj.load(folder / "3rps.urdf").actuator_names == ["leg1_P", "leg2_P", "leg3_P"]


def test_the_model_digest_covers_its_robot_yaml(tmp_path):
    """Another robot.yaml beside the same URDF is another model (it declares the closures and actuators): its
    digest differs (a sweep or a study's store records it); the same robot.yaml gives the same digest."""
    folder = tmp_path / "digest"
    folder.mkdir()
    (folder / "3rps.urdf").write_text(without(without(RPS, "closure"), "actuated"))
    (folder / "robot.yaml").write_text(_gepetto_text())
    first = pkm_dhj.load(folder / "3rps.urdf").digest
    assert pkm_dhj.load(folder / "3rps.urdf").digest == first
    (folder / "robot.yaml").write_text(_gepetto_text().replace("type: ['3d', '3d', '3d']", "type: ['3D', '3D', '3D']"))
    second = pkm_dhj.load(folder / "3rps.urdf")
    assert second.digest != first
    assert [c.name for c in second.closures] == ["loop1", "loop2", "loop3"]


def test_gepetto_errors_name_the_yaml_file(tmp_path):
    folder = tmp_path / "bad"
    folder.mkdir()
    (folder / "3rps.urdf").write_text(without(RPS, "closure"))
    (folder / "robot.yaml").write_text("closed_loop:\n  - [leg1_tip, platform_A1]\ntype: ['4d']\n")
    with pytest.raises(pkm_dhj.ModelError, match=r"robot.yaml.*'4d'"):
        pkm_dhj.load(folder / "3rps.urdf")
    (folder / "robot.yaml").write_text("closed_loop:\n  - [leg1_tip, nowhere]\n")
    with pytest.raises(pkm_dhj.NameNotFound, match=r"from robot.yaml.*no frame named 'nowhere'"):
        pkm_dhj.load(folder / "3rps.urdf")


def test_convention_closures_are_validated_like_the_others(tmp_path):
    """A convention closure is checked as a pkm:closure is, and the message says where it came from."""
    text = without(RPS, "closure").replace('"platform_A1"', '"closing_x_1"').replace('"platform_A2"', '"closing_x_2"')
    with pytest.raises(pkm_dhj.ClosureError, match=r"\(from onshape-to-robot frames\).*are on the same body"):
        pkm_dhj.loads(text, source="same_body")


def test_a_misspelt_robot_yaml_key_is_warned_of(tmp_path):
    """name_mots (for name_mot) would be ignored: warned of with the key meant; a key of another tool is not."""
    folder = tmp_path / "typo"
    folder.mkdir()
    (folder / "3rps.urdf").write_text(without(RPS, "closure"))
    text = _gepetto_text().replace("name_mot:", "name_mots:") + "robot_description: a 3-RPS\n"
    (folder / "robot.yaml").write_text(text)
    with pytest.warns(UserWarning) as caught:
        mech = pkm_dhj.load(folder / "3rps.urdf")
    messages = [str(w.message) for w in caught]
    assert any("key 'name_mots' is not read; did you mean 'name_mot'?" in m for m in messages), messages
    assert not any("robot_description" in m for m in messages)
    assert mech.actuator_names == ["leg1_P", "leg2_P", "leg3_P"]  # (the file's pkm:actuated elements)
