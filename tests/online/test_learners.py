import numpy as np
import pytest

from biteband_sim.bandit import LinUCB
from biteband_sim.bandit.tuning import PAPER_ALPHA, PAPER_EPSILON, PAPER_LAMBDA
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.online import defaults
from biteband_sim.online.learners import LearnerParams, check_learners, learner_estimates, make_policy


def test_defaults_are_the_papers_recorded_values():
    assert (defaults.LAMBDA, defaults.EPSILON, defaults.ALPHA) == (PAPER_LAMBDA, PAPER_EPSILON, PAPER_ALPHA)


def test_unknown_learner_is_refused_naming_the_valid_ones():
    with pytest.raises(InvalidChoice, match="linucb"):
        check_learners(["greedy", "thompson"])
    with pytest.raises(ConfigError):
        check_learners([])
    assert check_learners(["uniform", "greedy", "greedy"]) == ("greedy", "uniform")


@pytest.mark.parametrize("name", defaults.LEARNERS)
def test_every_learner_starts_at_theta_zero_and_learns(name):
    p = make_policy(name, 4, LearnerParams(), np.random.default_rng(0))
    phi = np.array([1.0, 0.5, 0.0, 2.0])
    assert np.all(p.theta == 0)
    a, probs = p.choose(phi)
    assert probs.sum() == pytest.approx(1.0)
    p.learn(phi, a, 1.0, probs[a])
    est, bounds = learner_estimates(p, phi)
    assert est.shape == (6,) and est[a] > 0
    assert (bounds is not None) == isinstance(p, LinUCB)


def test_paper_hyperparameters_reach_the_policies():
    p = make_policy("linucb", 3, LearnerParams(alpha=0.5), np.random.default_rng(0))
    assert p.alpha == 0.5 and p.config.lam == 100.0
    e = make_policy("epsilon_greedy", 3, LearnerParams(), np.random.default_rng(0))
    assert e.epsilon == 0.1


def test_linucb_at_an_alpha_is_a_learner_of_its_own_on_linucbs_streams():
    from biteband_sim.online.learner_names import learner_kind, sweep_name
    from biteband_sim.online.learners import label, linucb_alpha
    from biteband_sim.online.seeding import policy_generator, pretrain_generators

    assert [sweep_name(a) for a in (0.01, 0.1, 1.0, 3.0, 10.0)] == [
        "linucb_a0.01", "linucb_a0.1", "linucb_a1", "linucb_a3", "linucb_a10"]
    assert check_learners(["linucb_a10", "linucb_a1.0", "greedy", "linucb_a1"]) == (
        "greedy", "linucb_a1", "linucb_a10")
    p = make_policy("linucb_a3", 4, LearnerParams(), np.random.default_rng(0))
    assert isinstance(p, LinUCB) and p.alpha == 3.0 and learner_kind("linucb_a3") == "linucb"
    assert linucb_alpha("linucb", LearnerParams(alpha=0.5)) == 0.5 and linucb_alpha("greedy", LearnerParams()) is None
    assert label("linucb_a0.1") == "LinUCB a=0.1"
    assert policy_generator(0, "linucb_a3", 2).random() == policy_generator(0, "linucb", 2).random()
    env_a, pol_a = pretrain_generators(0, "greedy")
    env_b, pol_b = pretrain_generators(0, "linucb_a3")
    assert env_a.random() == env_b.random() and pol_a.random() != pol_b.random()
    for bad in ("linucb_a", "linucb_a-1", "linucb_anan", "linucb_ainf"):
        with pytest.raises(InvalidChoice, match=r"valid: greedy, .*, linucb_a<alpha>"):
            check_learners([bad])
