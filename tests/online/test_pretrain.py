import numpy as np
import pytest

from biteband_sim.bandit import LoggedDataset, save_dataset
from biteband_sim.online.errors import ExperimentInputError
from biteband_sim.online.learners import LearnerParams, make_policy
from biteband_sim.online.pretrain import install_oracle, pretrain_rows, pretrained_oracle


def _dataset(n=60, d=5, seed=0):
    rng = np.random.default_rng(seed)
    names = ("apple", "banana", "grape", "kiwi")
    return LoggedDataset(features=rng.random((n, d)), food=np.arange(n) % 4, food_names=names,
                         action=rng.integers(0, 6, n), loss=rng.integers(0, 2, n).astype(float),
                         propensity=np.full(n, 1 / 6))


def test_rows_of_the_allowed_foods_only_and_a_seeded_subsample():
    ds = _dataset()
    sub = pretrain_rows(ds, ("apple", "grape", "carrot"), None, 0)
    assert sub.n == 30 and set(np.asarray(sub.food_names)[sub.food]) == {"apple", "grape"}
    a = pretrain_rows(ds, ("apple", "grape"), 10, seed=3)
    b = pretrain_rows(ds, ("apple", "grape"), 10, seed=3)
    assert a.n == 10 and np.array_equal(a.features, b.features)
    assert not np.array_equal(a.features, pretrain_rows(ds, ("apple", "grape"), 10, seed=4).features)
    with pytest.raises(ExperimentInputError, match="only 30"):
        pretrain_rows(ds, ("apple", "grape"), 31, 0)
    with pytest.raises(ExperimentInputError, match="none of the pretraining foods"):
        pretrain_rows(ds, ("carrot",), None, 0)


def test_every_learner_gets_its_own_copy_of_the_same_fit(tmp_path):
    path = tmp_path / "logged.npz"
    save_dataset(_dataset(), path)
    oracle, n = pretrained_oracle(str(path), ("apple", "banana"), None, 0, dim=5, lam=100.0)
    assert n == 30
    p1 = make_policy("greedy", 5, LearnerParams(), np.random.default_rng(0))
    p2 = make_policy("linucb", 5, LearnerParams(), np.random.default_rng(0))
    install_oracle(p1, oracle)
    install_oracle(p2, oracle)
    assert np.allclose(p1.theta, p2.theta) and np.abs(p1.theta).sum() > 0
    p1.learn(np.ones(5), 0, 1.0, 1.0)
    assert not np.allclose(p1.theta, p2.theta)  # the copies are independent
    with pytest.raises(ExperimentInputError, match="d = 5 features, the checkpoint d = 7"):
        pretrained_oracle(str(path), ("apple",), None, 0, dim=7, lam=100.0)
