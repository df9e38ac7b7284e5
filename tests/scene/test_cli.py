"""``biteband scene``: the assembled scene as one MJCF file that recompiles on its own."""

import mujoco
import pytest

from biteband_sim.cli import main


def test_the_scene_command_writes_an_xml_that_recompiles_and_steps_without_warnings(tmp_path,
                                                                                     capsys):
    out = tmp_path / "world.xml"
    assert main(["scene", "--xml", str(out), "--food", "apple", "--background", "lettuce",
                 "--seed", "2"]) == 0
    assert str(out) in capsys.readouterr().out
    assert sorted(p.name for p in (tmp_path / "world_meshes").iterdir()) == [
        "arm.stl", "base.stl", "forearm.stl", "shoulder.stl", "wrist.stl"]
    model = mujoco.MjModel.from_xml_path(str(out))
    data = mujoco.MjData(model)
    for _ in range(200):
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning)
    names = {model.body(i).name for i in range(model.nbody)}
    assert {"food", "jaco/b_6", "jaco/forque/fork", "plate"} <= names
    assert any(model.geom(i).name.startswith("lettuce_leaf") for i in range(model.ngeom))
    assert model.neq == 1 and not model.eq_active0[0]  # the skewer weld, off
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp file left


@pytest.mark.parametrize("args,message", [
    (["--food", "pizza"], "unknown food 'pizza'; valid: apple, banana"),
    (["--food", "apple", "--background", "sand"], "unknown background 'sand'; valid: isolated"),
    (["--food", "apple", "--seed", "-1"], "seed must be an integer >= 0"),
])
def test_bad_input_is_one_line_naming_the_valid_choices_and_writes_nothing(tmp_path, capsys,
                                                                           args, message):
    out = tmp_path / "world.xml"
    assert main(["scene", "--xml", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
    assert not list(tmp_path.iterdir())


def test_an_output_in_a_missing_folder_or_without_xml_suffix_is_refused(tmp_path, capsys):
    assert main(["scene", "--xml", str(tmp_path / "no" / "w.xml"), "--food", "apple"]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["scene", "--xml", str(tmp_path / "w.txt"), "--food", "apple"]) == 2
    assert "must name a .xml file" in capsys.readouterr().err
