"""The online loop, Algorithm 1 of Gordon et al. 2020 run physically in the simulator.

Per try: the food's world moves to the view pose and perceives its item (render, detect, crop),
the featurizer maps the crop to phi (the learner never sees the food's name), the policy
explores and draws a strategy, the simulator executes it, the binary loss (0 success, 1
failure) is fed back with the drawn action's probability. The row logs, beside the
distribution the draw used (``probs``), the drawn action's propensity: the probability with which
it was drawn, a tie broken at random included (``Policy.propensities``). A discarded attempt (fewer than two
tines touched the item, or no item detected) is logged but neither counted nor learned from,
and the same schedule step is tried again. The schedule counts counted attempts only; at most
``max_tries`` tries are made, and a trial that hits that cap ends early with the reason logged.

The attempt's post hoc haptic features (``AttemptRecord.haptic``) go to the policy's update
(``learn(..., posthoc=...)``: the ``posthoc`` learner uses them, the others ignore them) and
into the row (``haptic``).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any, Protocol

import numpy as np

from biteband_sim.actions import ACTIONS
from biteband_sim.bandit import Policy
from biteband_sim.errors import ConfigError
from biteband_sim.online.learners import learner_estimates
from biteband_sim.online.worlds import FoodWorlds
from biteband_sim.primitives.types import Outcome

SUCCESS_LOSS = 0.0
FAILURE_LOSS = 1.0

Featurize = Callable[[Any], np.ndarray]


class RecorderHook(Protocol):
    """Optional per-attempt recording (see ``biteband_sim.online.recording``)."""

    def open(self, step: int, food: str, sim: Any) -> Any | None: ...

    def log_learner(self, recorder: Any, estimates: np.ndarray, bounds: np.ndarray | None,
                    probs: np.ndarray, action: int) -> None: ...

    def close(self, recorder: Any, failed: bool) -> None: ...


@dataclass(frozen=True)
class AttemptRow:
    """One try of the loop (a row of ``attempts.parquet``)."""

    step: int  # try index in the trial, 0-based, discards included
    counted_step: int  # index among counted attempts (-1 for a discarded try)
    counted: bool
    food: str
    item: int  # the food's item id within the trial
    action: int
    action_name: str
    probs: tuple[float, ...]  # the distribution the draw used, after any tie was broken
    propensity: float  # P(this action was drawn), the random tie-break included
    loss: float | None  # None for a discarded try
    outcome: Outcome
    reason: str
    tines_touched: int
    replaced: str  # why the item was replaced after this try ("" if it stays)
    features_checksum: str
    cost_estimates: tuple[float, ...]  # theta_a . phi before the choice
    cost_lower_bounds: tuple[float, ...] | None  # LinUCB only
    world_seed: int
    wall_time_s: float
    haptic: tuple[float, ...] = ()  # the attempt's post hoc haptic features (empty: none)

    def to_row(self) -> dict[str, Any]:
        """The row as ``attempts.parquet`` stores it (the outcome as its string)."""
        row = asdict(self)
        row["outcome"] = self.outcome.value
        return row


@dataclass
class TrialLog:
    """Everything one trial produced."""

    rows: list[AttemptRow] = field(default_factory=list)
    completed: bool = True
    stop_reason: str = ""

    @property
    def counted_rows(self) -> list[AttemptRow]:
        return [r for r in self.rows if r.counted]


def run_online(policy: Policy, featurize: Featurize, worlds: FoodWorlds, schedule: Sequence[str],
               max_tries: int, recorder: RecorderHook | None = None,
               checksum: Callable[[np.ndarray], str] | None = None) -> TrialLog:
    """Run ``schedule`` (one food per counted attempt) with ``policy``; return the log.

    Args:
        policy: the learner (its state is updated in place).
        featurize: context -> (d,) features with d = ``policy.dim``.
        worlds: the trial's persistent per-food worlds.
        schedule: foods of the counted attempts, in order.
        max_tries: cap on tries (discards included), >= len(schedule).
        recorder: optional per-attempt recording hook.
        checksum: phi -> short hex digest logged per try (default: SHA-256 of float32 bytes).

    Raises:
        ConfigError: ``max_tries`` below the schedule's length or a feature vector of the
            wrong dimension.
    """
    if max_tries < len(schedule):
        raise ConfigError(f"max_tries ({max_tries}) must be >= the schedule length ({len(schedule)})")
    digest = checksum or _checksum
    log = TrialLog()
    counted = 0
    while counted < len(schedule):
        step = len(log.rows)
        if step >= max_tries:
            log.completed = False
            log.stop_reason = (f"try cap reached: {max_tries} tries made, {counted} of "
                               f"{len(schedule)} counted (too many discarded attempts)")
            break
        food = schedule[counted]
        row = _one_try(policy, featurize, worlds, food, step, counted, recorder, digest)
        log.rows.append(row)
        if row.counted:
            counted += 1
    return log


def _one_try(policy: Policy, featurize: Featurize, worlds: FoodWorlds, food: str, step: int,
             counted: int, recorder: RecorderHook | None,
             digest: Callable[[np.ndarray], str]) -> AttemptRow:
    """One try on ``food``'s world: perceive, featurize, choose, attempt, learn; its row."""
    sim = worlds.sim(food)
    item = worlds.item_index(food)
    wall0 = time.perf_counter()
    ctx = sim.observe_context()
    phi = np.asarray(featurize(ctx), dtype=np.float64)
    if phi.shape != (policy.dim,):
        raise ConfigError(f"featurizer gave shape {phi.shape}, the learner needs ({policy.dim},)")
    estimates, bounds = learner_estimates(policy, phi)
    propensities = policy.propensities(phi)  # before choose: no draw, no state change
    action, probs = policy.choose(phi)
    record = _recorded_attempt(sim, action, ctx, recorder, step, food,
                               (estimates, bounds, probs))
    outcome = Outcome(record.outcome)
    is_counted = outcome is not Outcome.DISCARDED
    haptic = tuple(float(v) for v in getattr(record, "haptic", ()) or ())
    loss = None
    if is_counted:
        loss = SUCCESS_LOSS if outcome is Outcome.SUCCESS else FAILURE_LOSS
        policy.learn(phi, action, loss, float(probs[action]),
                     posthoc=np.array(haptic) if haptic else None)
    replaced = worlds.after_attempt(food, record)
    return AttemptRow(
        step=step, counted_step=counted if is_counted else -1, counted=is_counted,
        food=food, item=item, action=action, action_name=ACTIONS[action].name,
        probs=tuple(float(p) for p in probs), propensity=float(propensities[action]), loss=loss, outcome=outcome,
        reason=record.reason, tines_touched=int(record.tines_touched), replaced=replaced,
        features_checksum=digest(phi),
        cost_estimates=tuple(float(e) for e in estimates),
        cost_lower_bounds=None if bounds is None else tuple(float(b) for b in bounds),
        world_seed=int(sim.seed), wall_time_s=round(time.perf_counter() - wall0, 4),
        haptic=haptic)


def _recorded_attempt(sim: Any, action: int, ctx: Any, recorder: RecorderHook | None,
                      step: int, food: str,
                      learner: tuple[np.ndarray, np.ndarray | None, np.ndarray]) -> Any:
    """``sim.attempt`` of ``action`` on the perceived ``ctx``, recorded when a recorder is
    given (``learner``: the estimates, bounds and probabilities the choice came from)."""
    rec_handle = recorder.open(step, food, sim) if recorder is not None else None
    if rec_handle is not None:
        estimates, bounds, probs = learner
        recorder.log_learner(rec_handle, estimates, bounds, probs, action)
    try:
        record = sim.attempt(ACTIONS[action], recorder=rec_handle, context=ctx)
    except BaseException:
        if rec_handle is not None:
            recorder.close(rec_handle, failed=True)
        raise
    if rec_handle is not None:
        recorder.close(rec_handle, failed=False)
    return record


def _checksum(phi: np.ndarray) -> str:
    import hashlib

    data = np.ascontiguousarray(np.asarray(phi, dtype="<f4")).tobytes()
    return hashlib.sha256(data).hexdigest()[:16]
