"""What the tines do to an item before the first puncture: a per-physics-step contact probe.

An angled approach can only push an item away if the tips transmit a sideways force and the
item is free to slide before any tine pierces it. This probe measures both in the simulator,
for one attempt, from the physics step at which a tine first touches the item until the first
tine is inside it (or the attempt ends):

- ``touch_to_puncture_ms``: how long the tips pressed before the skin gave way;
- ``item_travel_mm``: how far the item's origin moved horizontally meanwhile;
- ``peak_tine_force_n``: the largest total force of the tine contacts on the item;
- ``horizontal_share``: that force's horizontal over vertical component at the peak. A tip
  stuck in its dimple and driven along tilted tines (TA) pushes with ``tan(tilt_rad)``
  (0.42 at 0.4 rad); a vertical motion (VS, TV) with about 0;
- ``support_friction_use``: the largest ratio, over those steps, of the tangential to the
  friction-limited force of the item's other contacts (plate, wall, leaf bed): 1 means the
  item is sliding on its support.

The probe wraps the skewer model's per-step hook of one ``Simulator`` and only reads the state,
so the attempt is the same with and without it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from biteband_sim.actions import ACTIONS
from biteband_sim.evaluation.trials import TrialSpec
from biteband_sim.primitives.types import Outcome
from biteband_sim.runner.simulator import AttemptConfig, AttemptRecord, Simulator

SLIDING_USE = 0.99  # support friction use at which an item counts as sliding on its support


@dataclass(frozen=True)
class PrePuncture:
    """One attempt's contact before the first puncture (see the module docstring)."""

    touched: bool
    pierced: bool
    touch_to_puncture_ms: float | None  # None: no tine touched, or none pierced
    item_travel_mm: float
    peak_tine_force_n: float
    horizontal_share: float | None  # None: no tine force
    support_friction_use: float
    tilt_rad: float
    outcome: Outcome
    reason: str


class PrePunctureProbe:
    """Attach to ``sim`` (before its attempt) to record its tine and support contacts at every
    physics step from the first touch to the first puncture."""

    def __init__(self, sim: Simulator) -> None:
        self._model = m = sim.model
        self._skewer = sim.skewer
        self._food = m.body(sim.scene.names.food_body).id
        self._tine_geoms = {m.geom(g).id for tine in sim.scene.names.tine_geoms for g in tine}
        self._buf = np.empty(6)
        self.t_touch_s: float | None = None
        self.t_puncture_s: float | None = None
        self._xy0: np.ndarray | None = None
        self.item_travel_m = 0.0
        self.peak_tine_force_n = 0.0
        self.peak_share: float | None = None
        self.support_friction_use = 0.0
        inner = self._skewer.apply

        def apply(data: mujoco.MjData) -> None:
            inner(data)
            self._sample(data)

        self._skewer.apply = apply  # instance attribute: the simulator looks it up per call

    def _sample(self, d: mujoco.MjData) -> None:
        if self.t_puncture_s is not None:
            return
        sk = self._skewer
        pierced = sk.tines_pierced > 0
        if not (sk.tines_touching or pierced):
            return
        if self.t_touch_s is None:
            self.t_touch_s = float(d.time)
            self._xy0 = d.xpos[self._food][:2].copy()
        assert self._xy0 is not None
        travel = float(np.hypot(*(d.xpos[self._food][:2] - self._xy0)))
        self.item_travel_m = max(self.item_travel_m, travel)
        m = self._model
        tine = np.zeros(3)
        tangential, friction_limit = 0.0, 0.0
        for k in range(d.ncon):
            c = d.contact[k]
            g1, g2 = int(c.geom[0]), int(c.geom[1])
            b1, b2 = int(m.geom_bodyid[g1]), int(m.geom_bodyid[g2])
            if self._food not in (b1, b2):
                continue
            mujoco.mj_contactForce(m, d, k, self._buf)
            # The force in the contact frame acts from geom1 on geom2: negate it for the item
            # as geom1.
            sign = -1.0 if b1 == self._food else 1.0
            other = g2 if b1 == self._food else g1
            if other in self._tine_geoms:
                tine += sign * (c.frame.reshape(3, 3).T @ self._buf[:3])
            else:
                tangential += math.hypot(self._buf[1], self._buf[2])
                friction_limit += float(c.friction[0]) * max(float(self._buf[0]), 0.0)
        if friction_limit > 0.0:
            self.support_friction_use = max(self.support_friction_use,
                                            tangential / friction_limit)
        total = float(np.linalg.norm(tine))
        if total > self.peak_tine_force_n:
            self.peak_tine_force_n = total
            vertical = abs(float(tine[2]))
            self.peak_share = math.hypot(tine[0], tine[1]) / vertical if vertical > 0 else None
        if pierced:  # this step's contacts (the last physics step's) made the first puncture
            self.t_puncture_s = float(d.time)

    def result(self, record: AttemptRecord, tilt_rad: float) -> PrePuncture:
        t0, t1 = self.t_touch_s, self.t_puncture_s  # a puncture is sampled as a touch too
        ms = 1000.0 * (t1 - t0) if t0 is not None and t1 is not None else None
        return PrePuncture(t0 is not None, t1 is not None, ms, 1000.0 * self.item_travel_m,
                           self.peak_tine_force_n, self.peak_share, self.support_friction_use,
                           tilt_rad, Outcome(record.outcome), record.reason)


def probe_trial(spec: TrialSpec, config: AttemptConfig | None = None) -> PrePuncture:
    """The success table's trial ``spec`` (same world, same attempt), probed."""
    sim = Simulator(spec.food, spec.seed, config)
    probe = PrePunctureProbe(sim)
    action = ACTIONS[spec.action_id]
    record = sim.attempt(action)
    return probe.result(record, action.tilt_rad)


def _median(values: list[float]) -> float | None:
    return float(np.median(values)) if values else None


def summarize(results: list[PrePuncture]) -> dict[str, object]:
    """One cell's attempts: medians over those in which a tine touched the item, the share of
    those in which the item slid on its support before any puncture, and the success rate over
    the counted (not discarded) attempts."""
    touched = [r for r in results if r.touched]
    pierced = [r for r in touched if r.pierced]
    counted = [r for r in results if r.outcome is not Outcome.DISCARDED]
    shares = [r.horizontal_share for r in touched if r.horizontal_share is not None]
    return {
        "attempts": len(results),
        "touched": len(touched),
        "pierced": len(pierced),
        "touch_to_puncture_ms": _median([r.touch_to_puncture_ms for r in pierced
                                         if r.touch_to_puncture_ms is not None]),
        "item_travel_mm": _median([r.item_travel_mm for r in touched]),
        "peak_tine_force_n": _median([r.peak_tine_force_n for r in touched]),
        "horizontal_share": _median(shares),
        "tan_tilt": math.tan(results[0].tilt_rad) if results else None,
        "slid_before_puncture": (sum(r.support_friction_use >= SLIDING_USE for r in touched)
                                 / len(touched)) if touched else None,
        "success_rate": (sum(r.outcome is Outcome.SUCCESS for r in counted) / len(counted))
        if counted else None,
    }


__all__ = ["PrePuncture", "PrePunctureProbe", "SLIDING_USE", "probe_trial", "summarize"]
