"""Contract shared by every policy: shapes, validation without side effects, determinism."""

import numpy as np
import pytest

from biteband_sim.bandit import (
    EpsilonGreedy,
    Greedy,
    InvalidInput,
    LinTS,
    LinUCB,
    SquareCB,
    UniformRandom,
)

FACTORIES = {
    "greedy": lambda s: Greedy(dim=4, lam=1.0, seed=s),
    "epsilon_greedy": lambda s: EpsilonGreedy(dim=4, lam=1.0, epsilon=0.2, seed=s),
    "linucb": lambda s: LinUCB(dim=4, lam=1.0, alpha=0.5, seed=s),
    "uniform": lambda s: UniformRandom(dim=4, lam=1.0, seed=s),
    "lints": lambda s: LinTS(dim=4, lam=1.0, v=0.3, seed=s),
    "squarecb": lambda s: SquareCB(dim=4, lam=1.0, seed=s),
}


def _play(policy, n, seed=99):
    rng = np.random.default_rng(seed)
    actions = []
    for _ in range(n):
        phi = rng.standard_normal(policy.dim)
        a, probs = policy.choose(phi)
        policy.learn(phi, a, float(rng.random() < 0.4), probs[a])
        actions.append(a)
    return actions


def _snapshot(policy):
    return (policy.theta.copy(), policy.rounds, policy.rng.bit_generator.state,
            [m.n_updates for m in policy.oracle.models])


@pytest.mark.parametrize("kind", FACTORIES)
def test_explore_returns_a_distribution(kind):
    policy = FACTORIES[kind](0)
    _play(policy, 20)
    probs = policy.explore(np.arange(4.0))
    assert probs.shape == (6,)
    assert np.all(probs >= 0) and probs.sum() == pytest.approx(1.0, abs=1e-12)
    assert policy.theta.shape == (6, 4)


@pytest.mark.parametrize("kind", FACTORIES)
def test_same_seed_same_decisions(kind):
    assert _play(FACTORIES[kind](3), 60) == _play(FACTORIES[kind](3), 60)


@pytest.mark.parametrize("kind", FACTORIES)
def test_explore_without_a_tie_consumes_no_randomness(kind):
    policy = FACTORIES[kind](0)
    _play(policy, 30)
    before = policy.rng.bit_generator.state
    policy.explore(np.ones(4))
    assert policy.rng.bit_generator.state == before


BAD_CALLS = [
    ("phi", dict(phi=np.array([1.0, np.nan, 0, 0])), r"phi must be finite"),
    ("phi", dict(phi=np.array([1.0, np.inf, 0, 0])), r"phi must be finite"),
    ("phi", dict(phi=np.ones(5)), r"phi must have shape \(4,\)"),
    ("phi", dict(phi=np.ones((4, 1))), r"phi must have shape \(4,\)"),
    ("action", dict(action=6), r"action must be in \[0, 6\)"),
    ("action", dict(action=-1), r"action must be in \[0, 6\)"),
    ("action", dict(action=1.5), r"action must be an integer in \[0, 6\)"),
    ("cost", dict(cost=float("nan")), r"cost must be finite"),
    ("cost", dict(cost=float("inf")), r"cost must be finite"),
    ("prob", dict(prob=0.0), r"prob must be in \(0, 1\]"),
    ("prob", dict(prob=1.5), r"prob must be in \(0, 1\]"),
    ("prob", dict(prob=float("nan")), r"prob must be in \(0, 1\]"),
]


@pytest.mark.parametrize("kind", FACTORIES)
@pytest.mark.parametrize("arg, override, message", BAD_CALLS, ids=[b[1].__repr__()[:30] for b in BAD_CALLS])
def test_bad_learn_input_raises_and_leaves_state_untouched(kind, arg, override, message):
    policy = FACTORIES[kind](0)
    _play(policy, 10)
    before = _snapshot(policy)
    call = dict(phi=np.ones(4), action=1, cost=1.0, prob=0.5) | override
    with pytest.raises(InvalidInput, match=message):
        policy.learn(**call)
    after = _snapshot(policy)
    np.testing.assert_array_equal(before[0], after[0])
    assert before[1:] == after[1:]


@pytest.mark.parametrize("kind", FACTORIES)
def test_bad_phi_in_explore_and_choose_raises_and_draws_nothing(kind):
    policy = FACTORIES[kind](0)
    before = policy.rng.bit_generator.state
    with pytest.raises(ValueError, match="phi"):
        policy.choose(np.full(4, np.nan))
    with pytest.raises(ValueError, match="phi"):
        policy.explore(np.ones(3))
    assert policy.rng.bit_generator.state == before


@pytest.mark.parametrize("kind", FACTORIES)
def test_bad_shared_hyper_parameters_are_rejected(kind):
    cls = type(FACTORIES[kind](0))
    with pytest.raises(ValueError, match=r"lam must be in \(0, inf\)"):
        cls(dim=2, lam=0.0, seed=0)
    with pytest.raises(ValueError, match=r"dim must be an integer >= 1"):
        cls(dim=0, seed=0)


def test_choose_never_draws_a_zero_probability_action():
    policy = LinUCB(dim=2, lam=1.0, alpha=0.0, seed=0)
    phi = np.array([1.0, 0.0])
    policy.learn(phi, 4, -1.0, 1.0)
    assert all(policy.choose(phi)[0] == 4 for _ in range(200))


def test_a_shared_generator_is_used_as_is():
    gen = np.random.default_rng(5)
    policy = Greedy(dim=2, seed=gen)
    assert policy.rng is gen


@pytest.mark.parametrize("seed", [-1, True, 2.0])
def test_a_policy_seed_must_be_an_integer_from_zero_up_or_a_generator(seed):
    from biteband_sim.bandit.policy import make_generator
    from biteband_sim.errors import ConfigError

    with pytest.raises(ConfigError, match="seed must be"):
        make_generator(seed)
    rng = np.random.default_rng(3)
    assert make_generator(rng) is rng
    assert make_generator(np.int64(4)).integers(1000) == np.random.default_rng(4).integers(1000)


def _tied(policy, tied=(4, 5)):
    """Teach every action but ``tied`` a loss of 1 on phi, so ``tied`` share the minimum."""
    phi = np.array([1.0, 0.0, 0.0, 0.0])
    for a in range(6):
        if a not in tied:
            policy.learn(phi, a, 1.0, 1.0)
    return phi


@pytest.mark.parametrize("kind", FACTORIES)
def test_propensities_are_a_distribution_that_draws_nothing_and_changes_nothing(kind):
    policy = FACTORIES[kind](0)
    phi = _tied(policy)
    before = _snapshot(policy)
    p = policy.propensities(phi)
    assert p.shape == (6,) and np.all(p >= 0) and p.sum() == pytest.approx(1.0, abs=1e-12)
    after = _snapshot(policy)
    np.testing.assert_array_equal(after[0], before[0])
    assert after[1:] == before[1:]


@pytest.mark.parametrize("make", [lambda s: Greedy(dim=4, lam=1.0, seed=s),
                                  lambda s: LinUCB(dim=4, lam=1.0, alpha=0.01, seed=s)])
def test_a_tie_of_two_gives_each_tied_action_propensity_one_half(make):
    policy = make(0)
    phi = _tied(policy)
    np.testing.assert_allclose(policy.propensities(phi), [0, 0, 0, 0, 0.5, 0.5], atol=1e-15)
    a, probs = policy.choose(phi)
    assert a in (4, 5) and probs[a] == 1.0  # the draw's own distribution, after the tie-break


@pytest.mark.parametrize("make", [lambda s: Greedy(dim=4, lam=1.0, seed=s),
                                  lambda s: LinUCB(dim=4, lam=1.0, alpha=0.01, seed=s)])
def test_untrained_greedy_and_linucb_draw_each_of_six_tied_actions_with_one_sixth(make):
    np.testing.assert_allclose(make(0).propensities(np.ones(4)), np.full(6, 1 / 6))


def test_epsilon_greedy_shares_its_greedy_mass_among_the_tied_actions():
    policy = EpsilonGreedy(dim=4, lam=1.0, epsilon=0.3, seed=0)
    phi = _tied(policy)
    np.testing.assert_allclose(policy.propensities(phi),
                               [0.05] * 4 + [0.05 + 0.7 / 2] * 2, atol=1e-15)


def test_the_propensity_is_the_frequency_with_which_choose_draws_the_action():
    policies = [Greedy(dim=4, lam=1.0, seed=s) for s in range(2000)]
    phis = [_tied(p, tied=(1, 3, 5)) for p in policies]
    drawn = np.bincount([p.choose(phi)[0] for p, phi in zip(policies, phis)], minlength=6)
    expected = policies[0].propensities(phis[0])
    np.testing.assert_allclose(expected, [0, 1 / 3, 0, 1 / 3, 0, 1 / 3], atol=1e-15)
    np.testing.assert_allclose(drawn / drawn.sum(), expected, atol=0.04)


@pytest.mark.parametrize("kind", ["uniform", "lints", "squarecb"])
def test_policies_that_share_tied_mass_already_log_what_explore_gives(kind):
    policy = FACTORIES[kind](0)
    phi = _tied(policy)
    np.testing.assert_allclose(policy.propensities(phi), policy.explore(phi), atol=0)
