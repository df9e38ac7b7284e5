"""The finished-trial files of a run in progress: exact round trip, nothing foreign read."""

from biteband_sim.online.config import exp1_config
from biteband_sim.online.trial import TrialJob, TrialResult
from biteband_sim.online.trial_cache import TrialCache


def _job(learner="greedy", seed=3):
    return TrialJob(exp1_config(cycles=1, learners=(learner,), seeds=4), learner, seed)


def _result(learner="greedy", seed=3):
    rows = [{"learner": learner, "seed": seed, "probs": (0.1, 0.9), "loss": None, "x": 1 / 3}]
    return TrialResult(learner, seed, rows, True, "", 0, 1.25)


def test_a_saved_trial_loads_back_exactly(tmp_path):
    cache = TrialCache(tmp_path, "key-a")
    cache.save(_job(), _result())
    assert cache.path(_job()).name == "greedy-seed003.pkl"
    assert cache.load(_job()) == _result()
    assert cache.load(_job(seed=2)) is None


def test_a_trial_of_another_run_or_a_corrupt_file_is_not_used(tmp_path):
    TrialCache(tmp_path, "key-a").save(_job(), _result())
    assert TrialCache(tmp_path, "key-b").load(_job()) is None
    cache = TrialCache(tmp_path, "key-a")
    cache.path(_job("linucb")).write_bytes(b"not a pickle")
    assert cache.load(_job("linucb")) is None
    cache.clear()
    assert not cache.folder.exists()
