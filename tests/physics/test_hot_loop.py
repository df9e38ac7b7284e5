"""The compiled hot loop against the Python reference, on states recorded along real attempts.

Every physics step of an attempt (the reference driving it) is run twice from the same recorded
state: once by the compiled loop (``physics/hot_loop.py``), once by the Python reference
(``Simulator._advance_physics`` with ``compiled`` off), one physics step at a time; the two
resulting states (MuJoCo's, the skewer model's, the weld's, the force guard's, the F/T noise
stream's) must agree to 1e-9.
"""

from __future__ import annotations

import copy
from dataclasses import replace

import mujoco
import numpy as np
import pytest

from biteband_sim.actions import parse_action
from biteband_sim.foods.apple import Apple
from biteband_sim.foods.base import FoodItem
from biteband_sim.physics import hot_loop
from biteband_sim.physics.hot_loop import HotLoop
from biteband_sim.runner.simulator import Simulator

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not hot_loop.available(), reason="the hot loop library is not built"),
]

TOLERANCE = 1e-9
_SKEWER_SCALARS = ("_n_inserted", "_any_touching", "_any_ghost", "_any_push", "split",
                   "tear_events", "slot_m", "_hold_scale", "_split_force_n")
_GUARD_FIELDS = ("_filtered", "_gain", "_threshold_n", "_peak", "_peak_n2", "_tripped")


def _snapshot(sim: Simulator) -> dict:
    """Everything one tick reads or writes, copied."""
    m, d, sk = sim.model, sim.data, sim.skewer
    saved = mujoco.MjData(m)
    mujoco.mj_copyData(saved, m, d)
    arrays = {k: v.copy() for k, v in vars(sk).items()
              if isinstance(v, np.ndarray) and k != "_force_buf"}  # not state: a scratch buffer
    return {
        "data": saved, "arrays": arrays,
        "scalars": {k: getattr(sk, k) for k in _SKEWER_SCALARS},
        "fresh": sk._weld._fresh,
        "guard": {k: copy.deepcopy(getattr(sim._force_guard, k)) for k in _GUARD_FIELDS},
        "rng": copy.deepcopy(sim.ft._rng.bit_generator.state),
        "conaffinity": m.geom_conaffinity.copy(), "eq_data": m.eq_data.copy(),
        "steps": sim._physics_steps,
    }


def _restore(sim: Simulator, s: dict) -> None:
    """Put a snapshot back in place (arrays keep their memory: the hot loop points into it)."""
    m, sk = sim.model, sim.skewer
    mujoco.mj_copyData(sim.data, m, s["data"])
    for k, v in s["arrays"].items():
        getattr(sk, k)[...] = v
    for k, v in s["scalars"].items():
        setattr(sk, k, v)
    sk._weld._fresh = s["fresh"]
    for k, v in s["guard"].items():
        setattr(sim._force_guard, k, copy.deepcopy(v))
    sim.ft._rng.bit_generator.state = s["rng"]
    m.geom_conaffinity[:] = s["conaffinity"]
    m.eq_data[:] = s["eq_data"]
    sim._physics_steps = s["steps"]


def _difference(a: dict, b: dict) -> dict[str, float]:
    """Largest absolute difference per part of two snapshots (NaN where shapes differ)."""
    out = {}
    # Not qacc_warmstart: the solver's starting guess, which it refines to its tolerance.
    for name in ("qpos", "qvel", "ctrl", "act", "time"):
        out[name] = float(np.max(np.abs(getattr(a["data"], name) - getattr(b["data"], name)),
                                 initial=0.0))
    for k, v in a["arrays"].items():
        out[k] = float(np.max(np.abs(v.astype(float) - b["arrays"][k].astype(float)),
                              initial=0.0))
    for k in _SKEWER_SCALARS:
        x, y = a["scalars"][k], b["scalars"][k]
        out[k] = 0.0 if x == y else abs(float(x or 0.0) - float(y or 0.0)) or np.inf
    for k in ("_filtered", "_peak"):
        x, y = a["guard"][k], b["guard"][k]
        out["guard" + k] = (0.0 if x is None and y is None else
                            np.inf if (x is None) != (y is None) else float(np.max(np.abs(x - y))))
    out["tripped"] = float(a["guard"]["_tripped"] != b["guard"]["_tripped"]) * np.inf
    out["fresh"] = float(a["fresh"] != b["fresh"]) * np.inf
    out["rng"] = 0.0 if a["rng"] == b["rng"] else np.inf
    out["conaffinity"] = float(np.max(np.abs(a["conaffinity"] - b["conaffinity"])))
    out["eq_data"] = float(np.max(np.abs(a["eq_data"] - b["eq_data"])))
    return out


class _TwinSteps:
    """Wraps a simulator's ``_advance_physics``. At each tick, each of its physics steps is run
    twice from the state the reference reached: one step compiled, one by the reference (each
    with the tick's guard); the worst differences are kept. Then the tick itself is run by the
    reference from its start, so the attempt takes its undisturbed course.

    Whole ticks are not compared: within ten steps MuJoCo's solver turns a rounding difference
    of 1e-13 into an active-set change now and then (a step where qvel jumps by 1e-3 on both
    sides of the same state), which says nothing about the two implementations.
    """

    def __init__(self, sim: Simulator) -> None:
        self.sim, self.worst, self.steps, self.active_steps = sim, {}, 0, 0
        self.events: set[str] = set()
        self._inner = sim._advance_physics
        sim._advance_physics = self  # type: ignore[method-assign]

    def _one_step(self, guard_force_n: float | None) -> None:
        sim = self.sim
        start = _snapshot(sim)
        sim.compiled = True
        compiled = self._inner(1, guard_force_n)
        after_compiled = _snapshot(sim)
        _restore(sim, start)
        sim.compiled = False
        reference = self._inner(1, guard_force_n)
        diff = _difference(_snapshot(sim), after_compiled)
        diff["tripped_returned"] = float(compiled[1] != reference[1]) * np.inf
        for k, v in diff.items():
            self.worst[k] = max(self.worst.get(k, 0.0), v)
        self.steps += 1
        self.active_steps += bool(sim.skewer.tines_touching or sim.skewer.tines_pierced)
        self._note_events(start, reference[1])

    def _note_events(self, start: dict, tripped: bool) -> None:
        """Which of the model's events this step covered."""
        sk, before = self.sim.skewer, start["scalars"]
        events = {"touch": sk._any_touching, "pierce": sk._n_inserted > before["_n_inserted"],
                  "release": sk._n_inserted < before["_n_inserted"],
                  "tear": sk.tear_events > before["tear_events"],
                  "split": sk.split and not before["split"], "trip": tripped,
                  "ghost": bool(sk._any_ghost)}
        if before["_n_inserted"] and sk._n_inserted:  # the weld held before and after
            eq = sk._weld.eq_id
            moved = self.sim.model.eq_data[eq] != start["eq_data"][eq]
            events["slide"], events["turn"] = bool(moved[3:6].any()), bool(moved[6:10].any())
        self.events.update(k for k, v in events.items() if v)

    def __call__(self, n_steps: int, guard_force_n: float | None = None):
        sim = self.sim
        start = _snapshot(sim)
        for _ in range(n_steps):
            self._one_step(guard_force_n)
        _restore(sim, start)
        sim.compiled = False
        return self._inner(n_steps, guard_force_n)


CASES = (
    ("apple", "VS-0", 0),  # pierced, lifted: the hold
    ("carrot", "TA-90", 1),  # a tilted approach, hard skin
    ("banana", "TV-0", 0),  # soft, slides
    ("lettuce", "VS-90", 0),  # a leaf on the leaf bed: the soft supports
    ("brittle_apple", "VS-0", 0),  # splits as two tines are in
    ("cantaloupe", "TA-0", 3),
)


class _BrittleApple(Apple):
    """An apple slice a hundred times weaker in tension: it splits under the first push."""

    def sample(self, rng: np.random.Generator) -> FoodItem:
        item = super().sample(rng)
        return replace(item, material=replace(item.material, fracture_stress_pa=3.0e3))


@pytest.fixture(scope="module")
def twins() -> dict[tuple[str, str, int], _TwinSteps]:
    out = {}
    for food, action, seed in CASES:
        sim = Simulator(_BrittleApple() if food == "brittle_apple" else food, seed)
        out[food, action, seed] = twin = _TwinSteps(sim)
        sim.attempt(parse_action(action))
    return out


@pytest.mark.parametrize("case", CASES, ids=lambda c: "-".join(map(str, c)))
def test_compiled_steps_agree_with_the_reference_on_recorded_states(twins, case):
    twin = twins[case]
    assert twin.active_steps > 20
    worst = {k: v for k, v in twin.worst.items() if not v <= TOLERANCE}
    assert not worst, f"compiled and reference differ: {worst}"


def test_the_recorded_states_cover_every_event_of_the_model(twins):
    seen = set().union(*(t.events for t in twins.values()))
    assert seen >= {"touch", "pierce", "release", "tear", "split", "trip", "ghost",
                    "slide", "turn"}, seen


def test_the_struct_layouts_match_the_library():
    # _library() checks every struct's size against C's sizeof; a mismatch raises ImportError.
    assert hot_loop._library() is not None


def test_a_rebuilt_world_gets_a_new_hot_loop():
    sim = Simulator("apple", 0)
    sim._step_for(0.01)
    first = sim._hot
    assert isinstance(first, HotLoop) and first.skewer is sim.skewer
    sim._new_item()
    sim._step_for(0.01)
    assert sim._hot is not first and sim._hot.skewer is sim.skewer


def test_python_can_be_forced_by_the_environment(monkeypatch):
    monkeypatch.setenv(hot_loop.ENV_VAR, "python")
    assert not hot_loop.available()
    sim = Simulator("apple", 0)
    sim._step_for(0.01)
    assert sim._hot is None


def test_the_compiled_wrench_reading_is_the_sensors():
    sim = Simulator("apple", 3)
    sim._step_for(0.05)
    sim.ft.tare(sim.data, samples=3)
    sim._step_for(0.05)
    hot = sim._hot_loop()
    assert hot is not None
    state = copy.deepcopy(sim.ft._rng.bit_generator.state)
    reference = sim.ft.read(sim.data)
    after_reference = copy.deepcopy(sim.ft._rng.bit_generator.state)
    sim.ft._rng.bit_generator.state = state
    compiled = hot.read_ft()
    assert sim.ft._rng.bit_generator.state == after_reference  # the same noise drawn
    np.testing.assert_allclose(compiled, reference, rtol=0, atol=1e-12)
    assert np.abs(reference).max() > 0  # noisy, not trivially zero
