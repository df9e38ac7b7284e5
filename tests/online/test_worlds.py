"""The world persists between a food's turns: replaced only after a success (physics)."""

import pytest

from biteband_sim.actions import ACTIONS
from biteband_sim.online.worlds import REPLACED_SUCCESS, FoodWorlds

pytestmark = pytest.mark.slow  # builds Simulators and runs attempts


@pytest.fixture(scope="module")
def worlds():
    from biteband_sim.runner.simulator import Simulator

    # Seed 1 (found by trying): the banana coin slides off vertical tines (VS-0); the apple is
    # held with VS-90. (The stuck-item rule is tested with scripted worlds.)
    w = FoodWorlds(seed=0, seed_index=0, stuck_discards=3, make_sim=lambda food, seed: Simulator(food, 1))
    yield w
    w.close()


def test_after_a_failure_the_same_item_is_attempted_again(worlds):
    sim = worlds.sim("banana")
    item = sim.item
    rec = sim.attempt(ACTIONS[0], context=sim.observe_context())
    assert rec.outcome == "failure" and not rec.item_replaced
    assert worlds.after_attempt("banana", rec) == ""
    sim.observe_context()
    assert sim.item is item and worlds.item_index("banana") == 0


def test_after_a_success_a_fresh_item_comes(worlds):
    sim = worlds.sim("apple")
    item = sim.item
    rec = sim.attempt(ACTIONS[1], context=sim.observe_context())
    assert rec.outcome == "success" and rec.item_replaced
    assert worlds.after_attempt("apple", rec) == REPLACED_SUCCESS
    sim.observe_context()
    assert sim.item is not item and worlds.item_index("apple") == 1
