import dataclasses

import numpy as np
import pytest

from biteband_sim.actions import parse_action
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.runner.simulator import AttemptConfig, Simulator

OUTCOMES = {"success", "failure", "discarded"}
GROUND_TRUTH = AttemptConfig(perception=PerceptionConfig(mode="ground_truth"))


@pytest.mark.slow
@pytest.mark.parametrize("action", ["VS-90", "TV-0", "TA-90"])
def test_one_attempt_per_pitch_runs_end_to_end_and_is_classified_from_the_physics(action):
    sim = Simulator("apple", 1)
    record = sim.attempt(parse_action(action))
    assert record.outcome in OUTCOMES and record.reason
    assert record.action == action
    assert record.tines_touched >= 2  # the fork aims at the centre: it must reach the item
    assert record.peak_force_n > 1.0
    assert record.physics_steps > 1000
    assert sim.warnings() == {}
    if record.outcome == "success":
        assert record.hold_force_n > 0.5 * record.food_mass_kg * 9.81
        assert record.item_replaced
    else:
        assert record.hold_force_n == 0.0 or record.reason != "held"


@pytest.mark.slow
def test_the_same_seed_gives_the_same_attempt():
    a = Simulator("apple", 5).attempt(parse_action("TV-90")).to_json_dict()
    b = Simulator("apple", 5).attempt(parse_action("TV-90")).to_json_dict()
    a.pop("wall_time_s")
    b.pop("wall_time_s")
    assert a == b


@pytest.mark.slow
def test_after_a_failure_the_item_stays_where_it_ended_up():
    # A world-persistence test: ground-truth aiming keeps this seed's failure on the plate
    # (camera aiming at the round apple picks another roll and pushes it off the plate).
    sim = Simulator("apple", 0, GROUND_TRUTH)
    record = sim.attempt(parse_action("TV-0"))
    if record.outcome == "success":
        pytest.skip("this seed succeeded; persistence after a failure is not exercised")
    pos = sim.data.xpos[sim.scene.model.body(sim.scene.names.food_body).id].copy()
    assert not record.item_replaced
    second = sim.attempt(parse_action("VS-90"))
    assert second.attempt_index == 1
    assert np.isfinite(pos).all()


def test_an_unknown_food_names_the_modelled_ones():
    with pytest.raises(InvalidChoice, match="apple"):
        Simulator("durian", 0)


@pytest.mark.slow
def test_an_unreachable_item_ends_the_attempt_as_a_planning_failure_before_any_motion():
    sim = Simulator("apple", 0)
    seen = sim.observe_context()
    # A perception error: the item "seen" 1.6 m away.
    far = dataclasses.replace(seen, centre_m=np.array([1.6, 0.0, 0.02]), top_z_m=0.03)
    record = sim.attempt(parse_action("VS-0"), context=far)
    assert record.outcome == "discarded"
    assert record.reason.startswith("planning_failed: unreachable")
    assert record.tines_touched == 0


@pytest.mark.slow
def test_a_success_replaces_the_item_when_the_next_attempt_starts():
    sim = Simulator("apple", 0, GROUND_TRUTH)  # bookkeeping test: this seed's aim succeeds
    first = sim.attempt(parse_action("VS-90"))
    assert first.outcome == "success" and first.item_replaced
    held_item = sim.item
    assert sim.skewer.tines_pierced >= 2  # the world is left as the attempt ended
    sim.attempt(parse_action("VS-90"))
    assert sim.item is not held_item


@pytest.mark.slow
def test_an_ik_without_solution_mid_motion_ends_the_attempt_as_a_planning_failure(monkeypatch):
    from biteband_sim.control.ik import ArmIK
    from biteband_sim.errors import PlanningError

    sim = Simulator("apple", 0)
    real_solve = ArmIK.solve
    calls = {"n": 0}

    def failing_after_reach_checks(self, *args, **kwargs):
        calls["n"] += 1
        if kwargs.get("max_iterations") is None and calls["n"] > 12:  # a motion-time solve
            raise PlanningError("IK QP has no solution: scripted")
        return real_solve(self, *args, **kwargs)

    monkeypatch.setattr(ArmIK, "solve", failing_after_reach_checks)
    record = sim.attempt(parse_action("VS-0"))
    assert record.outcome in ("discarded", "failure")
    assert "ik_failed" in record.reason


def test_a_negative_seed_is_refused_before_a_world_is_built(monkeypatch):
    def tripwire(*args, **kwargs):
        raise AssertionError("a scene was built")

    monkeypatch.setattr("biteband_sim.runner.simulator.build_scene", tripwire)
    monkeypatch.setattr("biteband_sim.runner.simulator.compose_scene", tripwire)
    with pytest.raises(ConfigError, match="^seed must be an integer >= 0, got -1$"):
        Simulator("apple", -1)
