"""experiments/posthoc_diagnosis.py: why the post hoc learner ends where LinUCB ends."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from script_loader import load_script

from biteband_sim.bandit import LoggedDataset, fit_haptic_model


def _script():
    return load_script("posthoc_diagnosis")


def _logged() -> LoggedDataset:
    """Two foods: 'hard' (stiff traces, VS works) and 'soft' (soft traces, TA works), 20 rows
    of each action."""
    rng = np.random.default_rng(0)
    food, action, loss, haptic = [], [], [], []
    for i, (stiff, good) in enumerate(((10.0, {0, 1, 2, 3}), (1.0, {4, 5}))):
        for a in range(6):
            food += [i] * 20
            action += [a] * 20
            loss += [0.0 if a in good else 1.0] * 20
            haptic += [[stiff + rng.normal(0, 0.1), rng.normal()] for _ in range(20)]
    m = len(food)
    return LoggedDataset(np.ones((m, 1)), np.array(food), ("hard", "soft"), np.array(action),
                         np.array(loss), np.ones(m), haptic=np.array(haptic))


def _rows(trace: list[float]) -> pd.DataFrame:
    rows = []
    for seed in range(2):
        for step in range(4):
            for learner, action in (("posthoc", step % 2), ("linucb", 0)):
                rows.append({"learner": learner, "seed": seed, "step": step, "food": "new",
                             "action": action, "loss": 1.0, "haptic": list(trace)})
    return pd.DataFrame(rows)


def test_the_margin_is_how_much_a_food_prefers_the_set():
    s = _script()
    assert s.preference_margin(np.array([0.9, 0.1, 0.5]), [1]) == pytest.approx(0.4)
    assert s.preference_margin(np.array([0.1, 0.3, 0.5]), [1]) == pytest.approx(-0.2)
    assert s.preference_margin(np.array([0.1, 0.3]), [0, 1]) == 0.0


def test_agreement_pairs_by_seed_and_step():
    a = _script().agreement(_rows([5.0, 0.0]), "new", "linucb")
    assert a["pairs"] == 8 and a["other_choice"] == 4 and a["other_loss"] == 0


def test_a_new_food_that_feels_like_the_hard_one_is_read_as_the_hard_one():
    s = _script()
    data = _logged()
    model = fit_haptic_model(data)
    rates = {"VS-0": 0.0, "VS-90": 0.0, "TV-0": 0.0, "TV-90": 0.0, "TA-0": 1.0, "TA-90": 1.0}
    out = s.diagnose_food("new", _rows([10.0, 0.0]), data, model, ["hard", "soft"], rates,
                          ["TA-0", "TA-90"], "linucb")
    assert out["nearest"][0]["food"] == "hard"
    assert out["predicted_loss"][0] < 0.2 and out["predicted_loss"][4] > 0.8
    assert out["own_margin"] == 1.0
    assert out["largest_training_margin"]["food"] == "soft"


def test_a_folder_without_a_run_is_refused_in_one_line(tmp_path, capsys):
    assert _script().main([str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "attempts.parquet" in err[0]
