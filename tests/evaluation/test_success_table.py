import json

import pytest

from biteband_sim.evaluation.success_table import TableConfig, run_success_table
from biteband_sim.evaluation.trials import TrialSpec


def test_each_trial_has_its_own_seed_from_the_study_seed_and_its_coordinates():
    seeds = {TrialSpec("apple", a, t, 0).seed for a in range(6) for t in range(20)}
    assert len(seeds) == 120
    assert TrialSpec("apple", 1, 3, 0).seed == TrialSpec("apple", 1, 3, 0).seed
    assert TrialSpec("apple", 1, 3, 0).seed != TrialSpec("apple", 1, 3, 1).seed


def test_the_table_does_not_depend_on_the_number_of_workers():
    cfg = dict(foods=("apple",), actions=("VS-90", "TA-0"), trials=2, seed=4)
    one = run_success_table(TableConfig(**cfg, workers=1), progress=False).to_json_dict()
    two = run_success_table(TableConfig(**cfg, workers=2), progress=False).to_json_dict()
    one.pop("config")
    two.pop("config")
    assert json.dumps(one, sort_keys=True) == json.dumps(two, sort_keys=True)


def test_the_json_carries_rates_counts_discards_real_rates_and_the_mae():
    table = run_success_table(TableConfig(foods=("apple",), actions=("VS-90",), trials=2),
                              progress=False)
    out = table.to_json_dict()
    assert set(out) >= {"rates", "counts", "discarded", "real", "mae"}
    n = out["counts"]["apple"]["VS-90"] + out["discarded"]["apple"]["VS-90"]
    assert n == 2
    assert out["real"]["apple"]["VS-90"] == pytest.approx(1.0)
    rate = out["rates"]["apple"]["VS-90"]
    assert out["mae"] == pytest.approx(abs(rate - 1.0))
