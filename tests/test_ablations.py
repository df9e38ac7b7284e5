"""experiments/ablations.py: each switch still finds its text, and the scoring."""

from __future__ import annotations

import subprocess

from script_loader import REPO, load_script, needs_git

from biteband_sim.fitting.cells import Cell


def _script():
    return load_script("ablations")


def test_every_switch_finds_its_text_exactly_once_in_the_checkout():
    ablations = _script()
    assert len(ablations.MECHANISMS) == 5  # the torn slot's grip was taken back
    for mechanism in ablations.MECHANISMS.values():
        for path, old, new in mechanism.edits:
            assert (REPO / path).read_text().count(old) == 1, (mechanism.name, path)
            assert old != new


@needs_git
def test_an_export_switches_the_mechanism_off_and_nothing_else(tmp_path):
    ablations = _script()
    mechanism = ablations.MECHANISMS["bearing_couple"]
    root = ablations.export_without(mechanism, tmp_path)
    skewer = (root / "biteband_sim/physics/skewer.py").read_text()
    assert "BEARING_COUPLE_FACTOR = 0.0" in skewer and "BEARING_COUPLE_FACTOR = 3.0" not in skewer
    plan = subprocess.run(["git", "-C", str(REPO), "show", "HEAD:biteband_sim/primitives/plan.py"],
                          capture_output=True, text=True, check=True).stdout
    assert (root / "biteband_sim/primitives/plan.py").read_text() == plan

def test_the_score_is_the_log_likelihood_difference_of_the_mechanisms_cells():
    ablations = _script()
    mechanism = ablations.MECHANISMS["leaf_die"]
    cells = [Cell("kale", "lettuce", "VS-0", 9, 10, 5, 5),
             Cell("kale", "lettuce", "TV-0", 1, 10, 0, 5)]
    same = ablations._score(mechanism, cells, {c.key: (c.sim_successes, c.sim_counted)
                                               for c in cells})
    assert same["delta"] == 0.0 and same["moved_cells"] == 0
    worse = ablations._score(mechanism, cells, {cells[0].key: (0, 5), cells[1].key: (5, 5)})
    assert worse["delta"] > 0 and worse["kept"] and worse["moved_cells"] == 2
    assert worse["noise_sd"] > 0 and worse["mae_off"] > worse["mae_on"]
