import pytest

from biteband_sim.online.best_sets import best_set_from_rates
from biteband_sim.online.convergence import convergence

ACTS = ("VS-0", "VS-90", "TV-0", "TV-90", "TA-0", "TA-90")
# Best set {TA-0 (4), TA-90 (5)}.
BEST = best_set_from_rates("banana", dict(zip(ACTS, (0.1, 0.1, 0.2, 0.2, 0.9, 0.85))), {a: 30 for a in ACTS})


def test_best_set_used_here():
    assert BEST.actions == ("TA-0", "TA-90")


def test_all_choices_in_the_best_set_converge_at_zero():
    c = convergence("banana", [4, 5, 4], [0, 1, 0], [1, 4, 7], BEST)
    assert (c.attempt, c.counted_step, c.failures_before, c.converged) == (0, 0, 0, True)


def test_convergence_is_after_the_last_choice_outside_the_set():
    # attempts on banana at global counted steps 1, 4, 7, 10, 13
    actions = [0, 4, 2, 5, 4]
    losses = [1, 0, 1, 1, 0]
    c = convergence("banana", actions, losses, [1, 4, 7, 10, 13], BEST)
    assert c.attempt == 3  # the 3rd attempt (TV-0) is the last one outside
    assert c.counted_step == 8  # after the global counted attempt with 0-based index 7
    assert c.failures_before == 2
    assert c.converged


def test_a_last_choice_outside_the_set_is_not_converged():
    c = convergence("banana", [4, 4, 1], [0, 0, 1], [0, 1, 2], BEST)
    assert (c.attempt, c.failures_before, c.converged) == (3, 1, False)


def test_no_attempts_is_not_converged_and_lengths_must_agree():
    assert not convergence("banana", [], [], [], BEST).converged
    with pytest.raises(ValueError):
        convergence("banana", [1], [], [0], BEST)
