import copy

import numpy as np
import pytest

from biteband_sim.bandit import (EpsilonGreedy, Greedy, LinUCB, SquareCB, UniformRandom, dr_losses,
                                 warm_start, warm_start_bandit)
from biteband_sim.errors import ConfigError, InvalidChoice


def test_dr_warm_start_is_full_feedback_regression_on_dr_vectors(small_log):
    ds = small_log.dataset
    policy = EpsilonGreedy(dim=ds.dim, lam=10.0, seed=0)
    state = policy.rng.bit_generator.state
    warm_start(policy, ds, "dr")
    L = dr_losses(ds)
    A = 10.0 * np.eye(ds.dim) + ds.features.T @ ds.features
    np.testing.assert_allclose(policy.theta, np.linalg.solve(A, ds.features.T @ L).T, atol=1e-9)
    assert policy.rounds == 0 and policy.rng.bit_generator.state == state


@pytest.mark.parametrize("cls, weighted", [(EpsilonGreedy, True), (SquareCB, False)])
def test_ips_warm_start_is_algorithm_2_on_the_log(small_log, cls, weighted):
    ds = small_log.dataset
    policy = cls(dim=ds.dim, lam=10.0, seed=0)
    warm_start(policy, ds, "ips")
    m = ds.action == 3
    w = 6.0 if weighted else 1.0
    X = ds.features[m]
    A = 10.0 * np.eye(ds.dim) + w * X.T @ X
    np.testing.assert_allclose(policy.theta[3], np.linalg.solve(A, w * X.T @ ds.loss[m]), atol=1e-9)


def test_mismatch_and_unknown_estimate(small_log):
    with pytest.raises(ConfigError, match="dim"):
        warm_start(EpsilonGreedy(dim=3, seed=0), small_log.dataset)
    with pytest.raises(InvalidChoice, match="valid: dr, ips"):
        warm_start(EpsilonGreedy(dim=8, seed=0), small_log.dataset, "mean")


def _bandit_warm(cls, ds, seed=0, rounds=None, **kw):
    policy = cls(dim=ds.dim, lam=10.0, seed=seed, **kw)
    result = warm_start_bandit(policy, ds, np.random.default_rng(seed + 100), rounds)
    return policy, result


def test_bandit_warm_start_runs_one_pass_learning_only_the_chosen_actions(small_log):
    ds = small_log.dataset
    policy, result = _bandit_warm(LinUCB, ds, alpha=0.1)
    assert policy.rounds == ds.n and result.actions.shape == (ds.n,)
    assert sorted(result.context_ids) == list(range(ds.n))  # every row served exactly once
    counts = np.bincount(result.actions, minlength=6)
    assert np.array_equal(policy.oracle.counts(), counts)
    np.testing.assert_array_equal(result.costs, dr_losses(ds)[result.context_ids, result.actions])
    a = int(np.argmax(counts))
    X = ds.features[result.context_ids[result.actions == a]]
    np.testing.assert_allclose(policy.oracle.gram(a), 10.0 * np.eye(ds.dim) + X.T @ X, atol=1e-9)


def test_under_bandit_feedback_the_actions_matrices_differ_and_rare_ones_stay_wide(small_log):
    ds = small_log.dataset
    policy, result = _bandit_warm(Greedy, ds)
    counts = np.bincount(result.actions, minlength=6)
    grams = [policy.oracle.gram(a) for a in range(6)]
    assert not all(np.allclose(grams[0], g) for g in grams[1:])
    phi = ds.features.mean(axis=0)
    widths = policy.oracle.predict_with_width(phi)[1]
    rare, often = int(np.argmin(counts)), int(np.argmax(counts))
    assert counts[rare] < counts[often] and widths[rare] > widths[often]
    full = Greedy(dim=ds.dim, lam=10.0, seed=0)
    warm_start(full, ds, "dr")
    assert np.allclose(full.oracle.predict_with_width(phi)[1], full.oracle.predict_with_width(phi)[1][0])


def test_after_a_bandit_warm_start_linucb_can_choose_otherwise_than_greedy(small_log):
    ds = small_log.dataset
    greedy, _ = _bandit_warm(Greedy, ds)
    ucb = LinUCB(dim=ds.dim, lam=10.0, alpha=10.0, seed=1)
    ucb.oracle = copy.deepcopy(greedy.oracle)  # the same pretrained state, only the bonus differs
    contexts = np.random.default_rng(3).normal(size=(50, ds.dim))
    picks = [(greedy.choose(x)[0], ucb.choose(x)[0]) for x in contexts]
    assert any(g != u for g, u in picks)
    full = LinUCB(dim=ds.dim, lam=10.0, alpha=10.0, seed=1)
    warm_start(full, ds, "dr")  # one shared A: the bonus is the same for every action
    np.testing.assert_array_equal([int(np.argmin(full.lower_bounds(x))) for x in contexts],
                                  [int(np.argmin(full.oracle.predict(x))) for x in contexts])


def test_same_seeds_same_bandit_warm_start_bit_for_bit(small_log):
    ds = small_log.dataset
    (p1, r1), (p2, r2) = _bandit_warm(EpsilonGreedy, ds), _bandit_warm(EpsilonGreedy, ds)
    np.testing.assert_array_equal(r1.actions, r2.actions)
    for a in range(6):
        np.testing.assert_array_equal(p1.oracle.gram(a), p2.oracle.gram(a))
        np.testing.assert_array_equal(p1.oracle.rhs(a), p2.oracle.rhs(a))
    p3, r3 = _bandit_warm(EpsilonGreedy, ds, seed=5)
    assert not np.array_equal(r1.context_ids, r3.context_ids)


def test_bandit_warm_start_rounds_run_further_passes_and_are_checked(small_log):
    ds = small_log.dataset
    policy, result = _bandit_warm(UniformRandom, ds, rounds=2 * ds.n + 3)
    assert np.array_equal(np.bincount(result.context_ids[: 2 * ds.n]), np.full(ds.n, 2))
    assert policy.rounds == 2 * ds.n + 3
    with pytest.raises(ConfigError, match="rounds must be an integer >= 1"):
        _bandit_warm(UniformRandom, ds, rounds=0)
    with pytest.raises(ConfigError, match="dim"):
        warm_start_bandit(Greedy(dim=3, seed=0), ds, np.random.default_rng(0))
