import numpy as np
import pytest

from biteband_sim.bandit import LoggedDataset, UniformRandom, load_dataset, save_dataset, warm_start
from biteband_sim.online import pretrain as pretrain_module
from biteband_sim.online.errors import ExperimentInputError
from biteband_sim.online.learners import LearnerParams, make_policy
from biteband_sim.online.pretrain import install_oracle, pretrain, pretrain_rows, pretrained_oracle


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


def _logged(tmp_path, n=120, d=5):
    path = tmp_path / "logged.npz"
    save_dataset(_dataset(n=n, d=d), path)
    return str(path)


def test_full_warm_start_is_todays_fit_matrix_for_matrix(tmp_path):
    path = _logged(tmp_path)
    fit = pretrain(path, ("apple", "banana"), None, 0, 5, "linucb", LearnerParams(), "full")
    reference = UniformRandom(dim=5, lam=100.0, seed=0)
    warm_start(reference, pretrain_rows(load_dataset(path), ("apple", "banana"), None, 0), "dr")
    for a in range(6):
        np.testing.assert_array_equal(fit.oracle.gram(a), reference.oracle.gram(a))
        np.testing.assert_array_equal(fit.oracle.inverse(a), reference.oracle.inverse(a))
        np.testing.assert_array_equal(fit.oracle.rhs(a), reference.oracle.rhs(a))
    assert fit.rounds == 0 and fit.action_counts == (60,) * 6
    assert pretrain(path, ("apple", "banana"), None, 0, 5, "greedy", LearnerParams(), "full") is fit


def test_bandit_warm_start_is_each_learners_own_and_flows_from_the_seed(tmp_path):
    path = _logged(tmp_path)
    foods, params = ("apple", "banana", "grape"), LearnerParams(lam=1.0)

    def fit(learner, seed=0, rounds=None):
        f = pretrain(path, foods, None, seed, 5, learner, params, "bandit", rounds)
        return f, [f.oracle.gram(a) for a in range(6)]

    greedy, g1 = fit("greedy")
    assert greedy.rows == greedy.rounds == 90 and sum(greedy.action_counts) == 90
    assert not all(np.array_equal(g1[0], g) for g in g1[1:])  # each action its own A
    pretrain_module._CACHE.clear()
    _, fresh = fit("greedy", seed=0)
    assert all(np.array_equal(x, y) for x, y in zip(g1, fresh))  # same seed, same matrices
    uniform, _ = fit("uniform")
    assert uniform.action_counts != greedy.action_counts
    other, _ = fit("uniform", seed=1)
    assert other.action_counts != uniform.action_counts or \
        not np.array_equal(other.oracle.gram(0), uniform.oracle.gram(0))
    assert fit("greedy", rounds=200)[0].rounds == 200


def test_a_stored_fit_is_read_back_whole_and_a_foreign_one_is_made_afresh(tmp_path, monkeypatch):
    path = _logged(tmp_path)
    foods, params, store = ("apple", "banana"), LearnerParams(lam=1.0), tmp_path / "fit.pkl"
    made = pretrain(path, foods, None, 0, 5, "linucb", params, "bandit", store=store)
    assert store.is_file()
    pretrain_module._CACHE.clear()

    def no_fit(*args, **kwargs):
        raise AssertionError("the stored fit should have been read")

    monkeypatch.setattr(pretrain_module, "_bandit_fit", no_fit)
    read = pretrain(path, foods, None, 0, 5, "linucb", params, "bandit", store=store)
    assert read.action_counts == made.action_counts and read.rounds == made.rounds
    for a in range(6):
        np.testing.assert_array_equal(read.oracle.gram(a), made.oracle.gram(a))
        np.testing.assert_array_equal(read.oracle.inverse(a), made.oracle.inverse(a))
    monkeypatch.undo()
    pretrain_module._CACHE.clear()
    other = pretrain(path, foods, None, 1, 5, "linucb", params, "bandit", store=store)  # another seed
    assert other.action_counts != made.action_counts or \
        not np.array_equal(other.oracle.gram(0), made.oracle.gram(0))
    store.write_bytes(b"not a pickle")
    pretrain_module._CACHE.clear()
    again = pretrain(path, foods, None, 0, 5, "linucb", params, "bandit", store=store)
    np.testing.assert_array_equal(again.oracle.gram(0), made.oracle.gram(0))
