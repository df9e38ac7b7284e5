import pytest

from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.online import defaults
from biteband_sim.online.config import exp1_config, exp2_config
from biteband_sim.online.schedule import block_schedule, cycle_schedule


def test_experiment_1_cycles_three_foods_twenty_times():
    s = cycle_schedule(defaults.EXP1_FOODS, 20)
    assert len(s) == 60 and s[:4] == ("apple", "banana", "grape", "apple")
    assert exp1_config().schedule == s and exp1_config().max_tries == 180


def test_experiment_2_blocks():
    assert block_schedule(defaults.EXP2_SCHEDULES["banana"]) == ("banana",) * 20 + ("grape",) * 5 + ("banana",) * 5
    cfg = exp2_config("carrot")
    assert cfg.schedule[20:25] == ("banana",) * 5 and cfg.pretrain_rows == 3000
    assert set(cfg.pretrain_foods) == set(defaults.PAPER_16) - {"carrot", "apple", "bell_pepper", "celery"}
    assert len(exp2_config("banana").pretrain_foods) == 15


def test_paper_16_is_the_modelled_foods_minus_pineapple_and_red_grape():
    from biteband_sim.foods import FOOD_NAMES

    assert set(defaults.PAPER_16) == set(FOOD_NAMES) - {"pineapple", "red_grape"}
    assert len(defaults.PAPER_16) == 16


def test_bad_schedules_and_foods_are_refused():
    with pytest.raises(InvalidChoice, match="apple"):
        cycle_schedule(["mango"], 2)
    with pytest.raises(ConfigError):
        cycle_schedule(["apple"], 0)
    with pytest.raises(ConfigError):
        block_schedule([("apple", 0)])
    with pytest.raises(InvalidChoice, match="banana, carrot"):
        exp2_config("kiwi")


def test_config_round_trips_through_its_dict():
    from biteband_sim.online.config import ExperimentConfig

    cfg = exp2_config("banana", seeds=4, learners=("linucb", "greedy"))
    again = ExperimentConfig.from_dict(cfg.to_dict())
    assert again == cfg and again.learners == ("greedy", "linucb", "linucb_a0.1", "linucb_a1",
                                               "linucb_a3", "linucb_a10")
    assert again.warm_start == "bandit" and again.pretrain_rounds is None
