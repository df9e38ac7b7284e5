"""experiments/strategy_prior_replay.py: a prior over strategies learned across foods, replayed."""

from __future__ import annotations

import numpy as np
import pytest
from script_loader import load_script

from biteband_sim.bandit import LoggedDataset


def _script():
    return load_script("strategy_prior_replay")


def _foods(rates: dict[str, list[float]], n: int = 40) -> LoggedDataset:
    """A logged data set whose food f succeeds with action a in round(n * rate) of n rows."""
    food, action, loss = [], [], []
    for i, per_action in enumerate(rates.values()):
        for a, rate in enumerate(per_action):
            wins = round(n * rate)
            food += [i] * n
            action += [a] * n
            loss += [0.0] * wins + [1.0] * (n - wins)
    m = len(food)
    return LoggedDataset(np.ones((m, 1)), np.array(food), tuple(rates), np.array(action),
                         np.array(loss), np.ones(m))


def test_without_attempts_the_posterior_is_the_prior_and_a_failure_lowers_its_action():
    s = _script()
    mu, cov = np.array([2.0, 1.0, 0.0]), np.array([[1.0, 0.9, 0.0], [0.9, 1.0, 0.0],
                                                   [0.0, 0.0, 1.0]])
    theta, post = s.posterior(mu, cov, [], [])
    assert np.allclose(theta, mu) and np.allclose(post, cov)
    before = s.predictive(theta, post)
    after = s.predictive(*s.posterior(mu, cov, [0], [0.0]))
    assert after[0] < before[0] and after[1] < before[1]  # correlated with the failed one
    assert abs(after[2] - before[2]) < 1e-9  # uncorrelated: unmoved


def test_the_counts_the_best_set_and_a_replay_that_must_leave_the_prior():
    s = _script()
    data = _foods({"a": [0.9, 0.9, 0.8, 0.8, 0.1, 0.3], "b": [0.2, 0.3, 0.1, 0.2, 0.6, 0.9],
                   "c": [0.9, 0.8, 0.85, 0.9, 0.4, 0.2],
                   "odd": [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]})
    k, n = s.food_counts(data, "odd")
    assert list(n) == [40] * 6 and list(k) == [0, 0, 0, 0, 0, 40]
    best = s._best("odd", k, n)
    assert best.actions == ("TA-90",)
    logits = np.array([s.logit(s.jeffreys(*s.food_counts(data, f))) for f in ("a", "b", "c")])
    mu, cov = s.prior(logits, 1.0)
    failures = s.replay(mu, cov, s.jeffreys(k, n), best, 20, np.random.default_rng(0))
    assert 1 <= failures <= 4  # the prior's favourite fails; the foods' correlations
    # then point to the strategy that works where the favourite does not


def test_the_scale_is_scored_leaving_each_food_out():
    s = _script()
    data = _foods({"a": [0.9, 0.9, 0.1], "b": [0.95, 0.85, 0.2], "c": [0.9, 0.8, 0.3]})
    scores = s.choose_scale(data, ("a", "b", "c"), (1.0, 10.0), 2, 10, 0)
    assert set(scores) == {1.0, 10.0}
    assert all(v["mean"] >= 0 and v["worst_food_median"] >= 0 for v in scores.values())


@pytest.mark.parametrize("argv", [["--scales", "1,x"], ["--scales", "0"], ["--replays", "0"]])
def test_bad_options_are_refused_in_one_line(argv, capsys):
    with pytest.raises(SystemExit) as exit_:
        _script().main(argv)
    assert exit_.value.code == 2
    assert "--scales" in capsys.readouterr().err.strip().splitlines()[-1]
