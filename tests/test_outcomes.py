"""Outcomes are ``Outcome`` in memory and plain strings on disk."""

import json

from biteband_sim.online.loop import AttemptRow
from biteband_sim.primitives.types import Outcome
from biteband_sim.runner.simulator import AttemptRecord


def _record(outcome: object) -> AttemptRecord:
    return AttemptRecord(
        food="apple", action="TA-90", action_id=5, seed=3, attempt_index=0, outcome=outcome,
        reason="not_pierced", tines_touched=2, tines_pierced=0, peak_force_n=12.5,
        food_mass_kg=0.016, hold_force_n=0.0, sim_time_s=4.0, wall_time_s=0.4,
        physics_steps=2000, item_replaced=False)


def test_an_attempt_record_holds_the_enum_and_writes_its_string():
    record = _record("failure")  # the string is read back as the enum
    assert record.outcome is Outcome.FAILURE
    written = record.to_json_dict()["outcome"]
    assert type(written) is str and written == "failure"
    assert json.loads(json.dumps(record.to_json_dict()))["outcome"] == "failure"


def test_an_outcome_formats_as_its_string():
    assert f"{Outcome.SUCCESS}" == "success" and Outcome("discarded") is Outcome.DISCARDED
    assert json.dumps({Outcome.SUCCESS: Outcome.FAILURE}) == '{"success": "failure"}'


def test_an_online_row_writes_the_outcome_as_its_string():
    row = AttemptRow(step=0, counted_step=0, counted=True, food="apple", item=0, action=5,
                     action_name="TA-90", probs=(1.0,), propensity=1.0, loss=1.0, outcome=Outcome.FAILURE,
                     reason="not_pierced", tines_touched=2, replaced="", features_checksum="0",
                     cost_estimates=(0.0,), cost_lower_bounds=None, world_seed=1, wall_time_s=0.1)
    assert type(row.to_row()["outcome"]) is str and row.to_row()["outcome"] == "failure"
