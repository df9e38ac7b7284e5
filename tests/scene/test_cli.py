"""``biteband scene``: the assembled scene as one MJCF file that recompiles on its own."""

import mujoco
import numpy as np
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
    assert model.neq == 0  # the skewer weld is the simulator's (physics), not the scene's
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


@pytest.mark.parametrize("food,background,seed", [("apple", "lettuce", 2), ("carrot", "wall", 1)])
def test_the_written_item_is_the_one_the_simulator_starts_from(food, background, seed):
    from biteband_sim.foods import get_food
    from biteband_sim.runner.simulator import AttemptConfig, Simulator
    from biteband_sim.scene.cli import world_item

    item, layout = world_item(get_food(food), seed, background)
    sim = Simulator(food, seed, AttemptConfig(settle_s=0.0), background=background)
    assert layout == sim.scene.background
    assert np.array_equal(item.pos_m, sim.item.pos_m) and item.yaw_rad == sim.item.yaw_rad
    assert item.mass_kg == sim.item.mass_kg
