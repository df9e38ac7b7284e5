import numpy as np
import pytest

from biteband_sim.bandit import BiteEnvironment, DatasetError, make_environment, pool_costs
from biteband_sim.bandit import InvalidInput
from biteband_sim.errors import InvalidChoice


def test_binary_costs_redraw_only_after_a_success():
    costs = np.array([[1.0, 0.0], [1.0, 0.0], [1.0, 0.0]])
    env = BiteEnvironment(np.eye(3), costs, True, np.random.default_rng(0))
    first = env.context_id
    assert env.step(0) == 1.0 and env.context_id == first  # failure: same item again
    seen = set()
    for _ in range(50):
        env.step(1)
        seen.add(env.context_id)
    assert seen == {0, 1, 2}


def test_dr_costs_redraw_every_round_and_streams_do_not_depend_on_actions():
    costs = np.random.default_rng(1).random((50, 6))
    a = BiteEnvironment(np.eye(50), costs, False, np.random.default_rng(4))
    b = BiteEnvironment(np.eye(50), costs, False, np.random.default_rng(4))
    ids_a, ids_b = [], []
    for t in range(30):
        ids_a.append(a.context_id), ids_b.append(b.context_id)
        a.step(0), b.step(t % 6)
    assert ids_a == ids_b


def test_pool_uses_full_losses_when_logged(small_log):
    mask, costs, binary = pool_costs(small_log.dataset, ("banana",))
    assert not binary and mask.sum() == 40 and costs.shape == (40, 6)
    with pytest.raises(DatasetError, match="full_loss"):
        pool_costs(small_log.dataset, ("banana",), "full")


def test_environment_context_is_read_only_and_actions_are_checked(small_log):
    env = make_environment(small_log.dataset, ("apple", "grape"), np.random.default_rng(0))
    assert env.n_contexts == 80
    with pytest.raises(ValueError):
        env.context()[0] = 1.0
    with pytest.raises(InvalidInput, match=r"\[0, 6\)"):
        env.step(6)


def test_passes_serve_every_item_once_per_pass_in_a_seeded_order():
    n = 7
    features, costs = np.arange(2.0 * n).reshape(n, 2), np.zeros((n, 6))
    env = BiteEnvironment(features, costs, binary=False, rng=np.random.default_rng(0), order="passes")
    served = []
    for _ in range(3 * n):
        served.append(env.context_id)
        env.step(0)
    assert all(sorted(served[k * n:(k + 1) * n]) == list(range(n)) for k in range(3))
    assert served[:n] != served[n:2 * n]  # a fresh permutation each pass
    again = BiteEnvironment(features, costs, False, np.random.default_rng(0), order="passes")
    assert again.context_id == served[0]
    with pytest.raises(InvalidChoice, match="valid: iid, passes"):
        BiteEnvironment(features, costs, False, np.random.default_rng(0), order="sorted")
