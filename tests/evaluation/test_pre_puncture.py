import math

import pytest

from biteband_sim.actions import parse_action
from biteband_sim.evaluation.pre_puncture import (
    SLIDING_USE, PrePuncture, PrePunctureProbe, probe_trial, summarize)
from biteband_sim.evaluation.trials import TrialSpec, run_trial
from biteband_sim.physics import hot_loop
from biteband_sim.primitives.types import Outcome
from biteband_sim.runner.simulator import Simulator


@pytest.mark.slow
def test_the_probe_only_reads_the_attempt_stays_the_same(monkeypatch):
    # The probe watches every physics step, so its attempt runs the Python reference of the
    # per-step loop; the plain attempt is run on it too (the compiled loop rounds differently).
    monkeypatch.setenv(hot_loop.ENV_VAR, "python")
    spec = TrialSpec("cantaloupe", parse_action("TA-0").action_id, 1, 0)
    plain = run_trial(spec)
    sim = Simulator(spec.food, spec.seed)
    PrePunctureProbe(sim)
    probed = sim.attempt(parse_action("TA-0"))
    a, b = plain.to_json_dict(), probed.to_json_dict()
    a.pop("wall_time_s")
    b.pop("wall_time_s")
    assert a == b


@pytest.mark.slow
def test_a_pierced_item_shows_the_time_and_force_of_its_first_puncture():
    sim_spec = TrialSpec("cantaloupe", parse_action("VS-0").action_id, 0, 0)
    r = probe_trial(sim_spec)
    assert r.touched and r.pierced
    assert r.touch_to_puncture_ms is not None and 0.0 < r.touch_to_puncture_ms < 100.0
    # Four tips pierced at once: the push was at least four puncture forces.
    sim = Simulator("cantaloupe", sim_spec.seed)
    assert r.peak_tine_force_n > 4 * sim.skewer.material.puncture_force_n
    assert r.horizontal_share is not None and 0.0 <= r.horizontal_share < 1.0
    assert r.tilt_rad == 0.0 and r.outcome is Outcome.SUCCESS


@pytest.mark.slow
def test_a_grape_pushed_by_tilted_tines_is_seen_sliding_away_unpierced():
    r = probe_trial(TrialSpec("red_grape", parse_action("TA-90").action_id, 0, 0))
    assert r.touched and not r.pierced
    assert r.touch_to_puncture_ms is None
    assert r.item_travel_mm > 1.0  # it moved ahead of the tips
    assert r.support_friction_use >= SLIDING_USE  # its plate contact was at the friction limit
    assert r.tilt_rad == pytest.approx(0.4)


def _r(touched=True, pierced=True, ms=2.0, travel=0.1, peak=10.0, share=0.2, use=0.5,
       outcome=Outcome.SUCCESS):
    return PrePuncture(touched, pierced, ms if pierced else None, travel, peak, share, use, 0.4,
                       outcome, "held" if outcome is Outcome.SUCCESS else "not_pierced")


def test_summarize_takes_medians_over_touched_attempts_and_rates_over_counted_ones():
    cell = summarize([
        _r(ms=2.0, travel=0.0, peak=10.0, share=0.1),
        _r(ms=6.0, travel=0.2, peak=20.0, share=0.3),
        _r(pierced=False, travel=5.0, peak=0.2, share=1.0, use=1.0, outcome=Outcome.FAILURE),
        _r(touched=False, pierced=False, travel=0.0, peak=0.0, share=None, use=0.0,
           outcome=Outcome.DISCARDED),
    ])
    assert cell["attempts"] == 4 and cell["touched"] == 3 and cell["pierced"] == 2
    assert cell["touch_to_puncture_ms"] == 4.0  # over the two pierced attempts
    assert cell["item_travel_mm"] == 0.2 and cell["peak_tine_force_n"] == 10.0
    assert cell["horizontal_share"] == 0.3
    assert cell["tan_tilt"] == pytest.approx(math.tan(0.4))
    assert cell["slid_before_puncture"] == pytest.approx(1 / 3)
    assert cell["success_rate"] == pytest.approx(2 / 3)  # the discarded attempt is not counted
    empty = summarize([_r(touched=False, pierced=False, share=None, outcome=Outcome.DISCARDED)])
    assert empty["touched"] == 0 and empty["item_travel_mm"] is None
    assert empty["slid_before_puncture"] is None and empty["success_rate"] is None
