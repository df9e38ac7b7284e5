import json

import pytest

from biteband_sim.errors import InvalidChoice
from biteband_sim.evaluation.proportions import wilson_interval
from biteband_sim.online.best_sets import DEFINITION, best_set_from_rates, load_best_sets
from biteband_sim.online.errors import ExperimentInputError

ACTS = ("VS-0", "VS-90", "TV-0", "TV-90", "TA-0", "TA-90")


def test_best_set_is_every_rate_within_the_top_rates_wilson_interval():
    rates = dict(zip(ACTS, (0.9, 0.8, 0.7, 0.5, 0.76, None)))
    counts = {a: 30 for a in ACTS}
    low, _ = wilson_interval(0.9, 30)  # about 0.744
    bs = best_set_from_rates("kiwi", rates, counts)
    assert bs.top == "VS-0" and bs.wilson_low == pytest.approx(low)
    assert bs.actions == ("VS-0", "VS-90", "TA-0")
    assert bs.contains(4) and not bs.contains("TV-0")


def test_fewer_trials_widen_the_best_set():
    rates = dict(zip(ACTS, (0.9, 0.8, 0.7, 0.5, 0.6, 0.1)))
    narrow = best_set_from_rates("x", rates, {a: 300 for a in ACTS})
    wide = best_set_from_rates("x", rates, {a: 10 for a in ACTS})
    assert narrow.actions == ("VS-0",)
    assert set(wide.actions) == {"VS-0", "VS-90", "TV-0", "TA-0"}


def test_ties_at_the_top_go_to_the_lower_id():
    rates = dict(zip(ACTS, (0.5, 0.9, 0.9, 0.1, 0.1, 0.1)))
    assert best_set_from_rates("x", rates, {a: 30 for a in ACTS}).top == "VS-90"


def test_loaded_table_recomputes_the_sets_and_records_its_hash(best_sets_file):
    table = load_best_sets(best_sets_file)
    assert table.for_food("apple").actions == ("TV-90",)
    assert table.for_food("banana").actions == ("TA-0", "TA-90")
    assert len(table.sha256) == 64
    assert json.loads(best_sets_file.read_text())["definition"] == DEFINITION
    with pytest.raises(InvalidChoice, match="kiwi"):
        table.for_food("kiwi")
    with pytest.raises(ExperimentInputError, match="has no kiwi"):
        table.require(["apple", "kiwi"])


def test_missing_or_malformed_tables_are_refused(tmp_path):
    with pytest.raises(ExperimentInputError, match="does not exist"):
        load_best_sets(tmp_path / "nope.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "something else"}')
    with pytest.raises(ExperimentInputError, match="malformed"):
        load_best_sets(bad)
