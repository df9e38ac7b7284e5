import numpy as np
import pytest

from biteband_sim.errors import ConfigError
from biteband_sim.online.learners import LearnerParams, make_policy
from biteband_sim.online.loop import run_online
from biteband_sim.online.worlds import REPLACED_STUCK, REPLACED_SUCCESS, FoodWorlds
from biteband_sim.primitives.types import Outcome

from .fakes import FakeSim, featurize


def _worlds(script, stuck=3):
    sims = {}

    def make(food, seed):
        sims.setdefault(food, []).append(FakeSim(food, seed, script))
        return sims[food][-1]

    return FoodWorlds(seed=0, seed_index=0, stuck_discards=stuck, make_sim=make), sims


def _policy(name="greedy"):
    return make_policy(name, 4, LearnerParams(), np.random.default_rng(0))


def test_discarded_tries_are_logged_but_neither_counted_nor_learned():
    worlds, _ = _worlds({"apple": "dsf", "banana": "s"})
    policy = _policy()
    log = run_online(policy, featurize, worlds, ["apple", "banana", "apple"], max_tries=9)
    S, F, D = Outcome.SUCCESS, Outcome.FAILURE, Outcome.DISCARDED
    assert [r.outcome for r in log.rows] == [D, S, S, F]
    assert all(type(r.outcome) is Outcome for r in log.rows)
    assert [r.food for r in log.rows] == ["apple", "apple", "banana", "apple"]
    assert [r.counted_step for r in log.rows] == [-1, 0, 1, 2]
    assert log.rows[0].loss is None and [r.loss for r in log.counted_rows] == [0.0, 0.0, 1.0]
    assert policy.rounds == 3  # the discard taught nothing
    assert log.completed


def test_the_item_persists_after_a_failure_and_changes_after_a_success():
    worlds, _ = _worlds({"apple": "ffsf"})
    log = run_online(_policy(), featurize, worlds, ["apple"] * 4, max_tries=4)
    assert [r.item for r in log.rows] == [0, 0, 0, 1]
    assert [r.replaced for r in log.rows] == ["", "", REPLACED_SUCCESS, ""]


def test_the_try_cap_ends_a_trial_with_a_reason():
    worlds, _ = _worlds({"apple": "d"}, stuck=100)
    log = run_online(_policy(), featurize, worlds, ["apple", "apple"], max_tries=6)
    assert len(log.rows) == 6 and not log.completed
    assert "try cap reached: 6 tries made, 0 of 2 counted" in log.stop_reason
    with pytest.raises(ConfigError, match="max_tries"):
        run_online(_policy(), featurize, worlds, ["apple"] * 3, max_tries=2)


def test_a_stuck_item_is_re_placed_on_a_fresh_world():
    sims = []

    def make(food, seed):  # the first world's item is never detected, the second's succeeds
        sims.append(FakeSim(food, seed, {"apple": "d" if not sims else "s"}))
        return sims[-1]

    worlds = FoodWorlds(seed=0, seed_index=0, stuck_discards=2, make_sim=make)
    log = run_online(_policy(), featurize, worlds, ["apple"], max_tries=5)
    assert [r.outcome for r in log.rows] == [Outcome.DISCARDED, Outcome.DISCARDED, Outcome.SUCCESS]
    assert [r.replaced for r in log.rows] == ["", REPLACED_STUCK, REPLACED_SUCCESS]
    assert len(sims) == 2 and sims[0].closed
    assert log.rows[0].world_seed != log.rows[2].world_seed  # the fresh world has its own seed
    assert [r.item for r in log.rows] == [0, 0, 1]


def test_rows_carry_probabilities_estimates_and_linucb_bounds():
    worlds, _ = _worlds({"apple": "f", "banana": "s"})
    log = run_online(_policy("linucb"), featurize, worlds, ["apple", "banana", "apple"], max_tries=3)
    r = log.rows[2]
    assert len(r.probs) == 6 and sum(r.probs) == pytest.approx(1.0)
    assert r.cost_lower_bounds is not None and len(r.cost_estimates) == 6
    assert r.cost_estimates[log.rows[0].action] > 0  # learned the apple failure
    assert len(r.features_checksum) == 16


def test_the_learner_never_sees_the_food_name():
    # Two foods with identical features are indistinguishable to the learner.
    worlds, _ = _worlds({"apple": "s", "banana": "s"})
    seen = []

    def spy(ctx):
        seen.append(ctx)
        return np.ones(4)

    run_online(_policy(), spy, worlds, ["apple", "banana"], max_tries=2)
    assert len(seen) == 2  # featurize gets the context only; the policy gets phi only


def test_the_logged_propensity_counts_a_random_tie_break():
    # a fresh greedy learner: all six estimates tie, so each action is drawn with 1 / 6; the
    # draw's own distribution (probs) still puts 1 on the action the tie-break picked
    worlds, _ = _worlds({"apple": "s"})
    row = run_online(_policy("greedy"), featurize, worlds, ["apple"], max_tries=1).rows[0]
    assert row.probs[row.action] == 1.0
    assert row.propensity == pytest.approx(1 / 6)
    assert row.to_row()["propensity"] == pytest.approx(1 / 6)
