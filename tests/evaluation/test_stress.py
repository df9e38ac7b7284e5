import mujoco
import numpy as np
import pytest

from biteband_sim.actions import parse_action
from biteband_sim.cli import main
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.evaluation.stress import (
    STRESS_AIM_NOISE_M, StressConfig, _Monitor, _one, run_stress)
from biteband_sim.runner.simulator import AttemptConfig, Simulator


@pytest.mark.slow
def test_a_short_stress_run_counts_no_faults_and_classifies_every_attempt():
    report = run_stress(StressConfig(attempts=3, seed=1), progress=False)
    assert report["attempts"] == 3
    for key in ("non_finite", "mujoco_warnings", "item_tunnelled", "tines_in_plate", "crashes",
                "unclassified"):
        assert report[key] == 0, report["problems"]
    assert sum(report["outcomes"].values()) == 3


@pytest.mark.slow
def test_a_stress_run_over_every_background_counts_no_faults_and_reports_each_background():
    report = run_stress(StressConfig(attempts=6, seed=3, foods=("kale", "banana"),
                                     backgrounds=("isolated", "wall", "lettuce")), progress=False)
    for key in ("non_finite", "mujoco_warnings", "item_tunnelled", "tines_in_plate", "crashes",
                "unclassified"):
        assert report[key] == 0, report["problems"]
    by_background = report["outcomes_by_background"]
    assert set(by_background) == {"isolated", "wall", "lettuce"}
    assert sum(sum(c.values()) for c in by_background.values()) == 6


@pytest.mark.slow
def test_the_background_is_drawn_after_the_rest_so_a_bare_plate_run_draws_as_before():
    # One attempt each: the same index and seed give the same food, strategy and world seed
    # whether or not backgrounds are drawn; with one background, that one is used.
    bare = _one((5, 0, ("kale", "banana", "apple"), ("isolated",)))
    mixed = _one((5, 0, ("kale", "banana", "apple"), ("isolated", "wall", "lettuce")))
    only = _one((5, 0, ("kale", "banana", "apple"), ("lettuce",)))
    assert (bare.food, bare.action, bare.seed) == (mixed.food, mixed.action, mixed.seed)
    assert (bare.food, bare.action, bare.seed) == (only.food, only.action, only.seed)
    assert bare.background == "isolated" and only.background == "lettuce"
    assert only.crash is None and only.reason


def test_stress_config_rejects_an_unknown_or_empty_background_list():
    with pytest.raises(InvalidChoice, match="isolated"):
        StressConfig(attempts=1, backgrounds=("moon",))
    with pytest.raises(ConfigError):
        StressConfig(attempts=1, backgrounds=())


def test_stress_cli_refuses_an_unknown_background_in_one_line(capsys):
    assert main(["stress", "--attempts", "1", "--backgrounds", "isolated,moon"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "moon" in err[0] and "lettuce" in err[0]


@pytest.mark.slow
def test_the_monitor_flags_an_item_sunk_into_a_leaf_of_the_lettuce_bed():
    sim = Simulator("banana", 0, background="lettuce")
    monitor = _Monitor(sim)
    d = sim.data
    monitor.log_step(d, np.zeros(6), "hold")
    assert not monitor.item_tunnelled  # resting on the bed
    leaf = sim.model.geom(sim.scene.names.soft_support_geoms[0]).id
    food = sim.model.body(sim.scene.names.food_body)
    qadr = sim.model.jnt_qposadr[food.jntadr[0]]
    # The item's centre inside the leaf's dome, 1 mm above the plate (its top is 2.5 mm up).
    d.qpos[qadr:qadr + 3] = [*d.geom_xpos[leaf][:2], sim.scene.plate_surface_z_m + 0.001]
    mujoco.mj_kinematics(sim.model, d)
    monitor.log_step(d, np.zeros(6), "hold")
    assert monitor.item_tunnelled


@pytest.mark.slow
def test_the_monitor_flags_an_item_pushed_into_the_plate_and_non_finite_state():
    sim = Simulator("apple", 0)
    monitor = _Monitor(sim)
    d = sim.data
    monitor.log_step(d, np.zeros(6), "hold")
    assert not (monitor.item_tunnelled or monitor.non_finite or monitor.tines_in_plate)
    food = sim.model.body(sim.scene.names.food_body)
    qadr = sim.model.jnt_qposadr[food.jntadr[0]]
    d.qpos[qadr + 2] = sim.scene.plate_surface_z_m - 0.005  # 5 mm into the ceramic
    mujoco.mj_kinematics(sim.model, d)
    monitor.log_step(d, np.array([np.nan, 0, 0, 0, 0, 0]), "hold")
    assert monitor.item_tunnelled and monitor.non_finite


# Attempts in which a wrong, deep contact threw the item in the 5,000-attempt stress run: kale
# pressed flat (libccd's MPR: 94 mm; replayed with MPR on today's scene, 39 mm deep and 3.9 m/s)
# and a celery stick pressed by the tines (GJK/EPA against the cylinder the well used to be:
# 93 mm through its side; replayed with that cylinder, 94 mm and through the plate). The third,
# a kale part landing on edge (MPR: 36 mm), no longer replays its throw with MPR (2-3 mm): it
# stays as a check that a thin leaf landing on edge meets a shallow contact.
THROWN = [("kale", "TA-90", 1441645165), ("kale", "VS-90", 1274180394),
          ("celery", "VS-90", 1910911945)]


@pytest.mark.slow
@pytest.mark.parametrize("food,action,seed", THROWN)
def test_an_item_pressed_on_or_landing_on_the_plate_gets_a_shallow_contact(food, action, seed):
    sim = Simulator(food, seed, AttemptConfig(aim_noise_m=STRESS_AIM_NOISE_M))
    monitor = _Monitor(sim)
    m = sim.model
    food_geoms = {m.geom(g).id for g in sim.scene.names.food_geoms}
    body = m.body(sim.scene.names.food_body).id
    deepest_m, fastest_m_s = [0.0], [0.0]

    def watch(_m: mujoco.MjModel, d: mujoco.MjData) -> None:
        # MuJoCo's control callback runs inside every mj_step, after the collision, so it also
        # sees the steps the simulator takes in one batch while the skewer is idle (a leaf in
        # flight or landing), which a wrapper around the skewer's per-step apply would not.
        for i in range(d.ncon):
            c = d.contact[i]
            if int(c.geom[0]) in food_geoms or int(c.geom[1]) in food_geoms:
                deepest_m[0] = min(deepest_m[0], float(c.dist))
        fastest_m_s[0] = max(fastest_m_s[0], float(np.linalg.norm(d.cvel[body][3:])))

    mujoco.set_mjcb_control(watch)
    try:
        sim.attempt(parse_action(action), recorder=monitor)
    finally:
        mujoco.set_mjcb_control(None)
    assert not monitor.item_tunnelled
    assert deepest_m[0] > -0.005, deepest_m[0]
    assert fastest_m_s[0] < 2.0, fastest_m_s[0]


# The four attempts of the 5,000-attempt stress run over all three backgrounds (seed 0) in which
# a spinach leaf slipping off the fork fell onto the lettuce bed, sank past the mid-plane of the
# thin bed leaves and was driven through the plate. The bed's leaves are now domes whose
# ellipsoids lie deep in the plate (``scene/background.py``).
SUNK_THROUGH_THE_BED = [41, 633, 1764, 2916]


@pytest.mark.slow
@pytest.mark.parametrize("index", SUNK_THROUGH_THE_BED)
def test_a_leaf_falling_onto_the_lettuce_bed_stays_above_the_plate(index):
    from biteband_sim.foods import FOOD_NAMES

    res = _one((index, 0, FOOD_NAMES, ("isolated", "wall", "lettuce")))
    assert (res.food, res.background) == ("spinach", "lettuce")
    assert res.crash is None and res.reason
    assert not res.item_tunnelled and not res.tines_in_plate


# Leaves pressed into the bed's soft domes by about a millimetre, as into the plate (the replay
# of that run's bed attempts on the domes): a centre inside a dome but within the plate's limit
# of its surface is not counted as tunnelled.
PRESSED_INTO_THE_BED = [804, 2629]


@pytest.mark.slow
@pytest.mark.parametrize("index", PRESSED_INTO_THE_BED)
def test_a_leaf_pressed_into_the_soft_bed_is_not_counted_as_tunnelled(index):
    from biteband_sim.foods import FOOD_NAMES

    res = _one((index, 0, FOOD_NAMES, ("isolated", "wall", "lettuce")))
    assert res.background == "lettuce" and res.food in ("kale", "spinach")
    assert res.crash is None and res.reason
    assert not res.item_tunnelled


def test_stress_refuses_a_negative_seed_in_one_line():
    with pytest.raises(ConfigError, match="integer >= 0"):
        StressConfig(attempts=1, seed=-1)


def test_stress_cli_names_the_seed_in_its_one_line_error(capsys):
    assert main(["stress", "--attempts", "1", "--seed", "-4"]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [
        "biteband: error: seed must be an integer >= 0, got -4"]


def test_a_stress_result_survives_its_json_round_trip():
    from biteband_sim.evaluation.stress import StressResult
    from biteband_sim.primitives.types import Outcome

    for r in (StressResult(3, "kiwi", "TA-0", 12, "wall", Outcome.FAILURE, "slip", warnings={"ncon": 2},
                           max_tip_depth_m=0.1 + 0.2),
              StressResult(4, "kiwi", "TA-0", 13, crash="ValueError: x")):
        assert StressResult.from_json_dict(r.to_json_dict()) == r


@pytest.mark.slow
def test_a_stress_run_whose_driver_is_killed_resumes_to_the_undisturbed_report(tmp_path, kill_when):
    out = tmp_path / "stress.json"
    partial = tmp_path / "stress.json.partial.jsonl"
    args = ["stress", "--attempts", "3", "--seed", "2", "--foods", "banana,kiwi", "--json",
            "--no-progress", "--out"]
    kill_when([*args, str(out)],
              lambda: partial.is_file() and len(partial.read_text().splitlines()) >= 2)
    assert not out.exists() and len(partial.read_text().splitlines()) - 1 in (1, 2, 3)
    assert main([*args, str(out), "--resume"]) == 0
    assert not partial.exists()
    assert main([*args, str(tmp_path / "whole.json")]) == 0
    assert out.read_text() == (tmp_path / "whole.json").read_text()
