import pytest

from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.online.config import ExperimentConfig, exp1_config, exp2_config
from biteband_sim.online.learners import LearnerParams


def test_experiment_2_warm_starts_by_bandit_feedback_unless_told_full():
    cfg = exp2_config("banana")
    assert cfg.warm_start == "bandit" and cfg.pretrain_rounds is None
    assert cfg.warm_start_label == "bandit-feedback warm start (one pass in the DR environment)"
    assert exp2_config("banana", pretrain_rounds=500).warm_start_label.startswith(
        "bandit-feedback warm start (500 rounds")
    full = exp2_config("banana", warm_start="full")
    assert full.warm_start_label.startswith("full-feedback warm start")
    assert exp1_config().warm_start is None and "no warm start" in exp1_config().warm_start_label


def test_experiment_2_reports_linucb_at_five_alphas_without_running_one_twice():
    cfg = exp2_config("banana")
    assert cfg.learners == ("greedy", "epsilon_greedy", "linucb", "lints", "squarecb", "uniform",
                            "linucb_a0.1", "linucb_a1", "linucb_a3", "linucb_a10")
    moved = exp2_config("banana", params=LearnerParams(alpha=1.0), learners=("greedy",))
    assert moved.learners == ("greedy", "linucb", "linucb_a0.01", "linucb_a0.1", "linucb_a3",
                              "linucb_a10")
    assert exp2_config("banana", linucb_alphas=(), learners=("greedy",)).learners == ("greedy",)
    with pytest.raises(ConfigError, match="LinUCB alphas must be >= 0"):
        exp2_config("banana", linucb_alphas=(-1.0,))


def test_bad_warm_starts_are_refused_naming_what_is_valid():
    with pytest.raises(InvalidChoice, match="unknown warm start 'ips'; valid: bandit, full"):
        exp2_config("banana", warm_start="ips")
    with pytest.raises(ConfigError, match="bandit warm start only, not --warm-start full"):
        exp2_config("banana", warm_start="full", pretrain_rounds=10)
    with pytest.raises(ConfigError, match="integer >= 1, got 0"):
        exp2_config("banana", pretrain_rounds=0)
    with pytest.raises(ConfigError, match="need pretrain_foods"):
        exp1_config(warm_start="bandit")


def test_a_config_written_before_the_bandit_warm_start_reads_back_as_full():
    raw = exp2_config("banana", warm_start="full").to_dict()
    del raw["warm_start"], raw["pretrain_rounds"]
    assert ExperimentConfig.from_dict(raw).warm_start == "full"
