"""The posthoc learner in the experiments: its name, its haptic model, its refusal, the loop."""

from __future__ import annotations

import numpy as np
import pytest

from biteband_sim.bandit import HapticModel, LinUCB, LoggedDataset, PostHocLinUCB, save_dataset
from biteband_sim.errors import ConfigError
from biteband_sim.online.config import exp1_config, exp2_config
from biteband_sim.online.errors import ExperimentInputError
from biteband_sim.online.haptic import haptic_model, training_foods
from biteband_sim.online.learner_names import learner_kind, pretrain_learner
from biteband_sim.online.learners import LearnerParams, check_learners, label, make_policy
from biteband_sim.online.loop import run_online
from biteband_sim.online.seeding import policy_generator
from biteband_sim.online.worlds import FoodWorlds

from .fakes import FakeSim, featurize

H = 3
READ = np.array([0.9, 0.1, 0.8, 0.7, 0.6, 0.5])


def _model() -> HapticModel:
    weights = np.zeros((6, H + 1, 6))
    weights[:, 0, :] = READ
    return HapticModel(np.zeros(H), np.ones(H), weights, np.ones(6, dtype=np.int64))


def _logged(path, haptic: bool):
    foods = ("apple", "grape", "kiwi", "banana")
    n = 60
    rng = np.random.default_rng(0)
    food, action = np.arange(n) % 4, np.arange(n) % 6
    data = LoggedDataset(rng.random((n, 4)), food, foods, action, (food == action % 4) * 1.0,
                         np.full(n, 1 / 6), haptic=rng.random((n, H)) if haptic else None)
    save_dataset(data, path)
    return str(path)


def test_posthoc_is_an_opt_in_learner_on_linucbs_streams():
    assert check_learners(["linucb_a3", "posthoc", "greedy"]) == ("greedy", "posthoc", "linucb_a3")
    assert learner_kind("posthoc") == "linucb" and pretrain_learner("posthoc") == "linucb"
    assert pretrain_learner("greedy") == "greedy" and label("posthoc") == "post hoc LinUCB"
    assert policy_generator(0, "posthoc", 1).random() == policy_generator(0, "linucb", 1).random()
    assert "posthoc" not in exp1_config().learners


def test_make_policy_builds_it_with_its_haptic_model_and_refuses_it_without():
    policy = make_policy("posthoc", 4, LearnerParams(alpha=0.3), np.random.default_rng(0), _model())
    assert isinstance(policy, PostHocLinUCB) and policy.alpha == 0.3
    with pytest.raises(ConfigError, match="haptic model"):
        make_policy("posthoc", 4, LearnerParams(), np.random.default_rng(0))


def test_a_logged_data_set_without_haptic_features_is_refused_in_one_line(tmp_path):
    config = exp2_config("banana", linucb_alphas=(), learners=("posthoc",),
                         logged=_logged(tmp_path / "old.npz", haptic=False))
    with pytest.raises(ExperimentInputError, match="the data set has no haptic features: "
                                                   "re-collect with this code"):
        haptic_model(config)
    with pytest.raises(ExperimentInputError, match="--logged"):
        haptic_model(exp1_config(learners=("posthoc",)))


def test_the_haptic_model_is_trained_on_the_foods_the_experiment_does_not_test(tmp_path):
    config = exp2_config("banana", linucb_alphas=(), learners=("posthoc",),
                         logged=_logged(tmp_path / "new.npz", haptic=True))
    assert training_foods(config, ("apple", "grape", "kiwi", "banana")) == ("apple", "grape", "kiwi")
    exp1 = exp1_config(learners=("posthoc",), logged=config.logged)
    assert training_foods(exp1, ("apple", "grape", "kiwi", "banana")) == ("kiwi",)
    model = haptic_model(config)
    assert model.n_features == H and model.rows.sum() == 45  # banana's 15 rows left out


def _run(policy, haptic=(0.0,) * H):
    sims = {}

    def make(food, seed):
        sims[food] = FakeSim(food, seed, {"apple": "ff"}, haptic)
        return sims[food]

    worlds = FoodWorlds(seed=0, seed_index=0, stuck_discards=3, make_sim=make)
    return run_online(policy, featurize, worlds, ["apple"] * 2, max_tries=2)


def test_the_loop_feeds_the_post_hoc_features_to_the_update_and_logs_them():
    policy = PostHocLinUCB(dim=4, lam=1.0, alpha=0.0, seed=0, haptic_model=_model())
    base = LinUCB(dim=4, lam=1.0, alpha=0.0, seed=0)
    log, base_log = _run(policy), _run(base)
    assert log.rows[0].haptic == (0.0,) * H and log.rows[0].to_row()["haptic"] == (0.0,) * H
    phi = featurize(type("C", (), {"food": "apple"})())

    def untried(rows):
        return [a for a in range(6) if a not in {r.action for r in rows}]

    assert np.all(policy.oracle.predict(phi)[untried(log.rows)] > 0)  # moved, never tried
    assert np.all(base.oracle.predict(phi)[untried(base_log.rows)] == 0)


def test_without_haptic_features_the_posthoc_learner_runs_as_linucb():
    policy = PostHocLinUCB(dim=4, lam=1.0, seed=0, haptic_model=_model())
    base = LinUCB(dim=4, lam=1.0, seed=0)
    a, b = _run(policy, haptic=()), _run(base, haptic=())
    assert [r.action for r in a.rows] == [r.action for r in b.rows]
    assert np.array_equal(policy.theta, base.theta)
