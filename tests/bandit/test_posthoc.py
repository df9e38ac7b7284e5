"""The post hoc learner: LinUCB plus the haptic model's pseudo-observations."""

from __future__ import annotations

import numpy as np
import pytest

from biteband_sim.bandit import HapticModel, LinUCB, PostHocLinUCB, load_policy
from biteband_sim.bandit.errors import InvalidInput
from biteband_sim.errors import ConfigError

K, H, D = 6, 3, 4
READ = np.array([0.9, 0.1, 0.8, 0.7, 0.6, 0.5])  # what the synthetic model reads, any trace


def _model() -> HapticModel:
    """A synthetic haptic model predicting READ whatever was tried or felt."""
    weights = np.zeros((K, H + 1, K))
    weights[:, 0, :] = READ
    return HapticModel(np.zeros(H), np.ones(H), weights, np.ones(K, dtype=np.int64))


def _pair(seed: int = 3) -> tuple[PostHocLinUCB, LinUCB]:
    return (PostHocLinUCB(dim=D, lam=1.0, alpha=0.5, seed=seed, haptic_model=_model()),
            LinUCB(dim=D, lam=1.0, alpha=0.5, seed=seed))


def test_post_hoc_features_move_the_estimates_of_the_actions_not_taken():
    policy, base = _pair()
    phi = np.array([1.0, 0.5, -0.2, 0.3])
    policy.learn(phi, 0, 1.0, 1.0, posthoc=np.zeros(H))
    base.learn(phi, 0, 1.0, 1.0)
    after, plain = policy.oracle.predict(phi), base.oracle.predict(phi)
    assert after[0] == pytest.approx(plain[0])  # the tried action: its own loss only
    assert np.all(after[1:] > 0) and np.all(plain[1:] == 0)
    # each moved toward what the model read: larger where it read a larger loss
    assert np.argsort(after[1:]).tolist() == np.argsort(READ[1:]).tolist()
    counts = policy.oracle.counts()
    assert counts.tolist() == [1] * K and policy.rounds == 1


def test_without_post_hoc_features_it_is_linucb_draw_for_draw():
    policy, base = _pair()
    rng = np.random.default_rng(0)
    for _ in range(30):
        phi = rng.standard_normal(D)
        (a, p), (b, q) = policy.choose(phi), base.choose(phi)
        assert a == b and np.array_equal(p, q)
        cost = float(rng.random() < 0.4)
        policy.learn(phi, a, cost, p[a])
        base.learn(phi, b, cost, q[b])
    assert np.array_equal(policy.theta, base.theta)


def test_without_a_haptic_model_post_hoc_features_are_ignored():
    policy = PostHocLinUCB(dim=D, lam=1.0, seed=0)
    base = LinUCB(dim=D, lam=1.0, seed=0)
    phi = np.ones(D)
    policy.learn(phi, 2, 1.0, 1.0, posthoc=np.zeros(H))
    base.learn(phi, 2, 1.0, 1.0)
    assert np.array_equal(policy.theta, base.theta)


def test_other_learners_ignore_post_hoc_features():
    a, b = LinUCB(dim=D, seed=0), LinUCB(dim=D, seed=0)
    a.learn(np.ones(D), 1, 0.0, 1.0, posthoc=np.zeros(H))
    b.learn(np.ones(D), 1, 0.0, 1.0)
    assert np.array_equal(a.theta, b.theta)


def test_the_pseudo_observations_weigh_posthoc_weight():
    light = PostHocLinUCB(dim=1, lam=1.0, seed=0, haptic_model=_model(), posthoc_weight=0.5)
    heavy = PostHocLinUCB(dim=1, lam=1.0, seed=0, haptic_model=_model(), posthoc_weight=4.0)
    for policy in (light, heavy):
        policy.learn(np.ones(1), 0, 1.0, 1.0, posthoc=np.zeros(H))
    # ridge in one dimension: theta = w c / (lam + w)
    assert light.theta[1, 0] == pytest.approx(0.5 * READ[1] / 1.5)
    assert heavy.theta[1, 0] == pytest.approx(4.0 * READ[1] / 5.0)


def test_bad_post_hoc_features_change_nothing():
    policy, _ = _pair()
    before = policy.theta
    with pytest.raises(InvalidInput, match="haptic"):
        policy.learn(np.ones(D), 0, 1.0, 1.0, posthoc=np.zeros(H + 2))
    with pytest.raises(InvalidInput):
        policy.learn(np.ones(D), 0, float("nan"), 1.0, posthoc=np.zeros(H))
    assert np.array_equal(policy.theta, before) and policy.rounds == 0


def test_bad_hyper_parameters_are_refused():
    with pytest.raises(ConfigError, match="posthoc_weight"):
        PostHocLinUCB(dim=D, seed=0, posthoc_weight=0.0)
    with pytest.raises(ConfigError, match="haptic model"):
        PostHocLinUCB(n_actions=3, dim=D, seed=0, haptic_model=_model())


def test_the_same_seed_and_data_give_the_same_learner(tmp_path):
    runs = []
    for _ in range(2):
        policy, _ = _pair(seed=11)
        rng = np.random.default_rng(5)
        for _ in range(20):
            phi = rng.standard_normal(D)
            a, p = policy.choose(phi)
            policy.learn(phi, a, float(rng.random() < 0.5), p[a], posthoc=rng.random(H))
        runs.append(policy)
    assert np.array_equal(runs[0].theta, runs[1].theta)
    runs[0].save(tmp_path / "p.npz")
    loaded = load_policy(tmp_path / "p.npz")
    assert isinstance(loaded, PostHocLinUCB) and loaded.haptic_model is None
    assert np.array_equal(loaded.theta, runs[0].theta) and loaded.posthoc_weight == 0.5
