"""The skewering state machine: a pure transition function over plain observations.

``step(state, obs, plan, config) -> (state, command)`` is called once per control tick. It
never sees the simulator: a thin adapter builds each ``Observation`` and applies each
``Command``. At most one phase transition happens per tick, and phases only move forward
(MOVE_ABOVE -> APPROACH -> DESCEND -> SKEWER -> LIFT -> HOLD -> DONE, or any of them ->
RETRACT -> DONE), so a phase can never chatter; debounce counts and hysteresis bands keep noise
from ending a phase early.

Phases and what each commands (target, speed from ``PrimitiveConfig``; orientation always
``plan.R_world_tool``):

- MOVE_ABOVE: ``plan.above_pos_m`` at ``free_speed``; ends when the target is reached.
- APPROACH: ``plan.approach_start_pos_m`` at ``approach_speed``; ends on reaching it, or on
  contact (then straight to SKEWER).
- DESCEND: the *deep point* ``approach_start + max_travel * approach_dir`` at
  ``insert_speed``; ends on contact (debounced force >= ``contact_force_n``), or with reason
  ``missed`` (then RETRACT) once the deep point is reached without contact.
- SKEWER: the deep point at ``insert_speed``; ends when the debounced force reaches
  ``plan.skewer_force_n``, when the travel past first contact reaches
  ``skewer_depth_limit_m``, or when the deep point is reached.
- LIFT: ``plan.lift_pos_m`` at ``lift_speed``. Liftoff is the first of
  ``liftoff_debounce_ticks`` ticks with the item *carried* (``item_on_fork and not
  item_on_support``). Once lifted, ``item_lost_debounce_ticks`` ticks not carried end with
  ``slipped_off_during_lift``. At the lift pose: HOLD, or DONE with ``not_pierced`` /
  ``not_lifted`` if the item never came up and is not on the fork.
- HOLD: ``plan.lift_pos_m`` at ``lift_speed``; DONE with ``held`` once the item is carried
  ``hold_s`` after liftoff, ``fell_during_hold`` if it is lost first, ``not_pierced`` /
  ``not_lifted`` if no liftoff began within ``liftoff_grace_s``.
- RETRACT (after an abort or a miss): ``retract_distance_m`` back along ``-approach_dir`` from
  where the tool was, at ``retract_speed``; DONE when reached, on its timeout, or on a planning
  error. Force and sensor faults are ignored here (the force that caused a safety abort is
  still there when the retract starts); the reason that started it is kept.
- DONE: the last finite tool position with speed 0 (hold still); ``Command.done`` and
  ``Command.result`` are set, and further steps return the same.

Aborts, checked every tick before the phase logic (not in RETRACT): a non-finite or missing
reading -> ``sensor_fault``; ``obs.planning_error`` -> ``planning_failed: ...``; force above
``safety_force_n`` for ``safety_debounce_ticks`` -> ``safety_abort``; the item out of the plate
area (debounced) before the lift -> ``item_left_plate``. After the phase logic, a phase past
its timeout aborts with ``timeout_<phase>``. Aborts go to RETRACT, or straight to DONE when no
finite tool position or time is known to retract from.

Observation contract: ``target_reached`` and ``planning_error`` refer to the target of the
last command ``step`` returned (``target_reached`` is ignored on the first tick of the
attempt, when no command was issued yet). Forces are magnitudes of the tared force in [N], so
the frame of ``force_n`` does not matter here.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields

import numpy as np

from biteband_sim.primitives import outcome as reasons
from biteband_sim.primitives.config import PrimitiveConfig
from biteband_sim.primitives.outcome import classify_outcome
from biteband_sim.primitives.types import (
    AttemptResult,
    Command,
    Observation,
    Phase,
    SkewerPlan,
)

N_TINES = 4
_PRE_LIFT = (Phase.MOVE_ABOVE, Phase.APPROACH, Phase.DESCEND, Phase.SKEWER)
_Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class MachineState:
    """Everything the state machine remembers between ticks. Immutable; ``step`` returns a new one.

    Attributes:
        phase: current phase.
        phase_start_s: simulation time the phase was entered in [s].
        ticks_in_phase: commands issued in this phase so far.
        contact_count: debounce count towards contact (APPROACH, DESCEND).
        contact_run_travel_m: travel along approach_dir at the first tick of the current
            contact count in [m].
        contact_travel_m: travel along approach_dir past the approach start at first contact
            in [m]; None before contact.
        skewer_count: debounce count towards the skewer force (SKEWER).
        safety_count: consecutive ticks above the safety force.
        liftoff_count: consecutive ticks carried before liftoff (LIFT, HOLD).
        liftoff_run_start_s: time of the first tick of that run in [s].
        liftoff_time_s: confirmed liftoff time in [s]; None before.
        lost_count: consecutive ticks not carried after liftoff.
        left_plate_count: consecutive ticks with ``obs.item_left_plate``.
        item_left_plate: the item was seen out of the plate area (debounced); sticky.
        max_tines_touched: distinct tines that have touched the item so far.
        max_tines_pierced: most tines inside the item at once so far.
        peak_force_n: largest finite tared force magnitude so far in [N].
        hold_force_sum_n: sum of the force magnitude over HOLD ticks with the item carried
            after liftoff in [N].
        hold_force_ticks: number of those ticks.
        reason: why the attempt ended or is ending (set on abort, miss or end); None before.
        detail: a human-readable detail for ``sensor_fault``; None otherwise.
        retract_target_m: RETRACT target in world in [m]; None unless retracting.
        last_tool_pos_m: last finite tool position in world in [m]; None before the first.
        phase_log: ((time_s, phase entered), ...), starting with MOVE_ABOVE.
        result: the classified attempt once DONE.
    """

    phase: Phase
    phase_start_s: float
    ticks_in_phase: int = 0
    contact_count: int = 0
    contact_run_travel_m: float | None = None
    contact_travel_m: float | None = None
    skewer_count: int = 0
    safety_count: int = 0
    liftoff_count: int = 0
    liftoff_run_start_s: float | None = None
    liftoff_time_s: float | None = None
    lost_count: int = 0
    left_plate_count: int = 0
    item_left_plate: bool = False
    max_tines_touched: int = 0
    max_tines_pierced: int = 0
    peak_force_n: float = 0.0
    hold_force_sum_n: float = 0.0
    hold_force_ticks: int = 0
    reason: str | None = None
    detail: str | None = None
    retract_target_m: _Vec3 | None = None
    last_tool_pos_m: _Vec3 | None = None
    phase_log: tuple[tuple[float, Phase], ...] = ()
    result: AttemptResult | None = None

    @property
    def done(self) -> bool:
        return self.phase is Phase.DONE

    @property
    def hold_force_mean_n(self) -> float:
        """Mean tared force magnitude while the item was carried during HOLD in [N]; 0 if none."""
        if self.hold_force_ticks == 0:
            return 0.0
        return self.hold_force_sum_n / self.hold_force_ticks


_STATE_FIELDS = frozenset(f.name for f in fields(MachineState))


def _evolve(s: MachineState, **changes: object) -> MachineState:
    """``dataclasses.replace`` without re-running ``__init__``: this runs several times a tick."""
    assert _STATE_FIELDS.issuperset(changes), set(changes) - _STATE_FIELDS
    new = object.__new__(MachineState)
    new.__dict__.update(s.__dict__)
    new.__dict__.update(changes)
    return new


def initial_state(time_s: float) -> MachineState:
    """The state at the start of an attempt, entering MOVE_ABOVE at ``time_s`` [s].

    Raises:
        ValueError: ``time_s`` is not finite.
    """
    if not math.isfinite(time_s):
        raise ValueError(f"time_s must be finite, got {time_s!r}")
    t = float(time_s)
    return MachineState(
        phase=Phase.MOVE_ABOVE, phase_start_s=t, phase_log=((t, Phase.MOVE_ABOVE),)
    )


@dataclass(frozen=True)
class _Tick:
    """The parts of one observation the machine uses, each None when missing or not finite."""

    time_s: float | None
    force_n: float | None  # magnitude
    tool_pos_m: np.ndarray | None  # (3,)
    tines_touched: int | None
    tines_pierced: int | None
    fault: str | None  # every problem found, for sensor_fault


def step(
    state: MachineState, obs: Observation, plan: SkewerPlan, config: PrimitiveConfig
) -> tuple[MachineState, Command]:
    """Advance the machine by one control tick.

    Args:
        state: the state after the previous tick (``initial_state`` at the start).
        obs: this tick's observation (see the module docstring for its contract).
        plan: the attempt's geometry.
        config: thresholds, speeds and timeouts.

    Returns:
        The new state and the command for the controller until the next tick.
    """
    if state.phase is Phase.DONE:
        return state, _command(state, plan, config)

    tick = _read(obs)
    s = _track(state, obs, tick, config)
    phase, s = _decide(s, obs, tick, plan, config)
    if phase is None:
        s = _evolve(s, ticks_in_phase=s.ticks_in_phase + 1)
    else:
        s = _enter(s, phase, tick, plan, config)
    return s, _command(s, plan, config)


class SkewerPrimitive:
    """Stateful convenience wrapper over ``step`` for one attempt.

    The first ``step`` starts the attempt at that observation's time.
    """

    def __init__(self, plan: SkewerPlan, config: PrimitiveConfig | None = None) -> None:
        self.plan = plan
        self.config = config if config is not None else PrimitiveConfig()
        self._state: MachineState | None = None

    @property
    def state(self) -> MachineState | None:
        """The state after the last step; None before the first."""
        return self._state

    @property
    def done(self) -> bool:
        return self._state is not None and self._state.done

    @property
    def result(self) -> AttemptResult | None:
        return None if self._state is None else self._state.result

    def step(self, obs: Observation) -> Command:
        """Feed one observation; return the command until the next tick."""
        if self._state is None:
            start_s = obs.time_s if _is_finite_number(obs.time_s) else 0.0
            self._state = initial_state(start_s)
        self._state, command = step(self._state, obs, self.plan, self.config)
        return command


# --- reading and tracking -------------------------------------------------------------------


def _is_finite_number(x: object) -> bool:
    return isinstance(x, (int, float, np.floating, np.integer)) and not isinstance(x, bool) and (
        math.isfinite(float(x))
    )


def _vec3(value: object) -> tuple[np.ndarray | None, str | None]:
    if value is None:
        return None, "missing"
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return None, f"not numeric: {value!r}"
    if a.shape != (3,):
        return None, f"shape {a.shape}, valid: (3,)"
    x, y, z = a.tolist()
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        return None, f"not finite: {[x, y, z]}"
    return a, None


def _tines(value: object) -> int | None:
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool) and (
        0 <= value <= N_TINES
    ):
        return int(value)
    return None


def _read(obs: Observation) -> _Tick:
    faults = []
    time_s = float(obs.time_s) if _is_finite_number(obs.time_s) else None
    if time_s is None:
        faults.append(f"time_s not finite: {obs.time_s!r}")
    force, why = _vec3(obs.force_n)
    if why:
        faults.append(f"force_n {why}")
    _, why = _vec3(obs.torque_nm)
    if why:
        faults.append(f"torque_nm {why}")
    pos, why = _vec3(obs.tool_pos_m)
    if why:
        faults.append(f"tool_pos_m {why}")
    touching, pierced = _tines(obs.tines_touched), _tines(obs.tines_pierced)
    if touching is None:
        faults.append(f"tines_touched {obs.tines_touched!r}, valid: 0..{N_TINES}")
    if pierced is None:
        faults.append(f"tines_pierced {obs.tines_pierced!r}, valid: 0..{N_TINES}")
    return _Tick(
        time_s=time_s,
        force_n=None if force is None else float(np.sqrt(force @ force)),
        tool_pos_m=pos,
        tines_touched=touching,
        tines_pierced=pierced,
        fault="; ".join(faults) or None,
    )


def _track(
    state: MachineState, obs: Observation, tick: _Tick, config: PrimitiveConfig
) -> MachineState:
    """Update what is recorded in every phase: maxima, last pose, item out of the plate."""
    changes: dict[str, object] = {}
    if tick.tool_pos_m is not None:
        changes["last_tool_pos_m"] = tuple(tick.tool_pos_m.tolist())
    if tick.force_n is not None and tick.force_n > state.peak_force_n:
        changes["peak_force_n"] = tick.force_n
    if tick.tines_touched is not None and tick.tines_touched > state.max_tines_touched:
        changes["max_tines_touched"] = tick.tines_touched
    if tick.tines_pierced is not None and tick.tines_pierced > state.max_tines_pierced:
        changes["max_tines_pierced"] = tick.tines_pierced
    left = state.left_plate_count + 1 if obs.item_left_plate else 0
    changes["left_plate_count"] = left
    if left >= config.item_lost_debounce_ticks:
        changes["item_left_plate"] = True
    return _evolve(state, **changes)


# --- decisions ------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Reading:
    """This tick's readings once known to be present and finite."""

    time_s: float
    force_n: float  # magnitude
    tool_pos_m: np.ndarray  # (3,)
    reached: bool  # the target of a command of this phase was reached


_Next = tuple[Phase | None, MachineState]  # (phase to enter or None to stay, updated state)


def _schmitt(count: int, value: float, high: float, low: float) -> int:
    """Debounce count with hysteresis: up at or above ``high``, reset below ``low``, else hold."""
    if value >= high:
        return count + 1
    if value < low:
        return 0
    return count


def _travel_m(pos: np.ndarray, plan: SkewerPlan) -> float:
    """Distance of ``pos`` past the approach start along the approach direction in [m]."""
    return float((pos - plan.approach_start_pos_m) @ plan.approach_dir)


def _not_lifted_reason(s: MachineState) -> str:
    return reasons.NOT_PIERCED if s.max_tines_pierced == 0 else reasons.NOT_LIFTED


def _decide(
    s: MachineState, obs: Observation, tick: _Tick, plan: SkewerPlan, config: PrimitiveConfig
) -> _Next:
    """The phase to enter this tick (None to stay) and the state updated by this tick."""
    if s.phase is Phase.RETRACT:
        return _decide_retract(s, obs, tick, config)

    if tick.fault is not None:
        return _abort(s, reasons.SENSOR_FAULT, detail=tick.fault)
    if obs.planning_error is not None:
        return _abort(s, reasons.planning_failed_reason(str(obs.planning_error)))
    assert tick.time_s is not None and tick.force_n is not None and tick.tool_pos_m is not None
    r = _Reading(
        time_s=tick.time_s,
        force_n=tick.force_n,
        tool_pos_m=tick.tool_pos_m,
        reached=bool(obs.target_reached) and s.ticks_in_phase >= 1,
    )

    safety = s.safety_count + 1 if r.force_n > config.safety_force_n else 0
    s = _evolve(s, safety_count=safety)
    if safety >= config.safety_debounce_ticks:
        return _abort(s, reasons.SAFETY_ABORT)
    if s.item_left_plate and s.phase in _PRE_LIFT:
        return _abort(s, reasons.ITEM_LEFT_PLATE)

    phase, s = _PHASE_LOGIC[s.phase](s, obs, r, plan, config)
    if phase is not None:
        return phase, s
    if r.time_s - s.phase_start_s >= config.timeout_s(s.phase):
        return _abort(s, reasons.timeout_reason(s.phase))
    return None, s


def _abort(s: MachineState, reason: str, detail: str | None = None) -> _Next:
    return Phase.RETRACT, _evolve(s, reason=reason, detail=detail)


def _decide_retract(
    s: MachineState, obs: Observation, tick: _Tick, config: PrimitiveConfig
) -> _Next:
    # Sensor faults and forces are ignored here: the retract is already the safe reaction.
    if tick.time_s is None or obs.planning_error is not None:
        return Phase.DONE, s
    if bool(obs.target_reached) and s.ticks_in_phase >= 1:
        return Phase.DONE, s
    if tick.time_s - s.phase_start_s >= config.timeout_retract_s:
        return Phase.DONE, s
    return None, s


def _contact(
    s: MachineState, r: _Reading, plan: SkewerPlan, config: PrimitiveConfig
) -> MachineState:
    count = _schmitt(
        s.contact_count,
        r.force_n,
        config.contact_force_n,
        config.contact_force_n - config.contact_hysteresis_n,
    )
    run_travel = s.contact_run_travel_m
    if count == 0:
        run_travel = None
    elif run_travel is None:
        run_travel = _travel_m(r.tool_pos_m, plan)
    return _evolve(s, contact_count=count, contact_run_travel_m=run_travel)


def _move_above(
    s: MachineState, obs: Observation, r: _Reading, plan: SkewerPlan, config: PrimitiveConfig
) -> _Next:
    return (Phase.APPROACH, s) if r.reached else (None, s)


def _approach(
    s: MachineState, obs: Observation, r: _Reading, plan: SkewerPlan, config: PrimitiveConfig
) -> _Next:
    s = _contact(s, r, plan, config)
    if s.contact_count >= config.contact_debounce_ticks:
        return Phase.SKEWER, _evolve(s, contact_travel_m=s.contact_run_travel_m)
    return (Phase.DESCEND, s) if r.reached else (None, s)


def _descend(
    s: MachineState, obs: Observation, r: _Reading, plan: SkewerPlan, config: PrimitiveConfig
) -> _Next:
    s = _contact(s, r, plan, config)
    if s.contact_count >= config.contact_debounce_ticks:
        return Phase.SKEWER, _evolve(s, contact_travel_m=s.contact_run_travel_m)
    at_depth = r.reached or _travel_m(r.tool_pos_m, plan) >= plan.max_travel_m
    # A force still above the contact threshold may be a contact being debounced: wait.
    if at_depth and r.force_n < config.contact_force_n:
        return _abort(s, reasons.MISSED)
    return None, s


def _skewer(
    s: MachineState, obs: Observation, r: _Reading, plan: SkewerPlan, config: PrimitiveConfig
) -> _Next:
    count = _schmitt(
        s.skewer_count,
        r.force_n,
        plan.skewer_force_n,
        plan.skewer_force_n - config.skewer_hysteresis_n,
    )
    s = _evolve(s, skewer_count=count)
    contact_travel_m = s.contact_travel_m if s.contact_travel_m is not None else 0.0
    depth_m = _travel_m(r.tool_pos_m, plan) - contact_travel_m
    if count >= config.skewer_debounce_ticks or depth_m >= config.skewer_depth_limit_m:
        return Phase.LIFT, s
    return (Phase.LIFT, s) if r.reached else (None, s)


def _carry(
    s: MachineState, obs: Observation, r: _Reading, config: PrimitiveConfig
) -> MachineState:
    """Update the liftoff count (before liftoff) or the lost count (after it)."""
    carried = bool(obs.item_on_fork) and not bool(obs.item_on_support)
    if s.liftoff_time_s is not None:
        return _evolve(s, lost_count=0 if carried else s.lost_count + 1)
    if not carried:
        return _evolve(s, liftoff_count=0, liftoff_run_start_s=None)
    run_start = r.time_s if s.liftoff_count == 0 else s.liftoff_run_start_s
    count = s.liftoff_count + 1
    liftoff = run_start if count >= config.liftoff_debounce_ticks else None
    return _evolve(s, liftoff_count=count, liftoff_run_start_s=run_start, liftoff_time_s=liftoff)


def _lift(
    s: MachineState, obs: Observation, r: _Reading, plan: SkewerPlan, config: PrimitiveConfig
) -> _Next:
    s = _carry(s, obs, r, config)
    if s.liftoff_time_s is not None and s.lost_count >= config.item_lost_debounce_ticks:
        return Phase.DONE, _evolve(s, reason=reasons.SLIPPED_OFF_DURING_LIFT)
    if not r.reached:
        return None, s
    # At the lift pose with nothing on the fork and no liftoff pending: nothing to wait for.
    if s.liftoff_time_s is None and s.liftoff_count == 0 and not bool(obs.item_on_fork):
        return Phase.DONE, _evolve(s, reason=_not_lifted_reason(s))
    return Phase.HOLD, s


def _hold(
    s: MachineState, obs: Observation, r: _Reading, plan: SkewerPlan, config: PrimitiveConfig
) -> _Next:
    s = _carry(s, obs, r, config)
    if s.liftoff_time_s is None:
        waited_s = r.time_s - s.phase_start_s
        if waited_s >= config.liftoff_grace_s and s.liftoff_count == 0:
            return Phase.DONE, _evolve(s, reason=_not_lifted_reason(s))
        return None, s
    if s.lost_count >= config.item_lost_debounce_ticks:
        return Phase.DONE, _evolve(s, reason=reasons.FELL_DURING_HOLD)
    if s.lost_count == 0:  # carried this tick
        s = _evolve(
            s,
            hold_force_sum_n=s.hold_force_sum_n + r.force_n,
            hold_force_ticks=s.hold_force_ticks + 1,
        )
        if r.time_s - s.liftoff_time_s >= config.hold_s:
            return Phase.DONE, _evolve(s, reason=reasons.HELD)
    return None, s


_PhaseLogic = Callable[
    [MachineState, Observation, _Reading, SkewerPlan, PrimitiveConfig], _Next
]
_PHASE_LOGIC: dict[Phase, _PhaseLogic] = {
    Phase.MOVE_ABOVE: _move_above,
    Phase.APPROACH: _approach,
    Phase.DESCEND: _descend,
    Phase.SKEWER: _skewer,
    Phase.LIFT: _lift,
    Phase.HOLD: _hold,
}


# --- entering phases and commanding ---------------------------------------------------------


def _enter(
    s: MachineState, phase: Phase, tick: _Tick, plan: SkewerPlan, config: PrimitiveConfig
) -> MachineState:
    """Enter ``phase`` at this tick's time; one command of it is issued this tick."""
    time_s = tick.time_s
    if phase is Phase.RETRACT and (time_s is None or s.last_tool_pos_m is None):
        phase = Phase.DONE  # nothing finite to time or aim a retract from
    if time_s is None:
        time_s = s.phase_log[-1][0] if s.phase_log else s.phase_start_s
    s = _evolve(
        s,
        phase=phase,
        phase_start_s=time_s,
        ticks_in_phase=1,
        phase_log=s.phase_log + ((time_s, phase),),
    )
    if phase is Phase.RETRACT:
        assert s.last_tool_pos_m is not None
        start = np.asarray(s.last_tool_pos_m)
        target = start - config.retract_distance_m * plan.approach_dir
        s = _evolve(s, retract_target_m=tuple(float(v) for v in target))
    elif phase is Phase.DONE:
        assert s.reason is not None
        s = _evolve(s, result=_result(s))
    return s


def _result(s: MachineState) -> AttemptResult:
    assert s.reason is not None
    return AttemptResult(
        outcome=classify_outcome(s.reason, s.max_tines_touched),
        reason=s.reason,
        tines_touched=s.max_tines_touched,
        tines_pierced=s.max_tines_pierced,
        peak_force_n=s.peak_force_n,
        liftoff_time_s=s.liftoff_time_s,
        phase_log=s.phase_log,
        hold_force_n=s.hold_force_mean_n,
        item_left_plate=s.item_left_plate,
    )


def _deep_point(plan: SkewerPlan) -> np.ndarray:  # (3,)
    return plan.approach_start_pos_m + plan.max_travel_m * plan.approach_dir


def _command(s: MachineState, plan: SkewerPlan, config: PrimitiveConfig) -> Command:
    phase = s.phase
    if phase is Phase.MOVE_ABOVE:
        target, speed = plan.above_pos_m, config.free_speed_m_s
    elif phase is Phase.APPROACH:
        target, speed = plan.approach_start_pos_m, config.approach_speed_m_s
    elif phase in (Phase.DESCEND, Phase.SKEWER):
        target, speed = _deep_point(plan), config.insert_speed_m_s
    elif phase in (Phase.LIFT, Phase.HOLD):
        target, speed = plan.lift_pos_m, config.lift_speed_m_s
    elif phase is Phase.RETRACT:
        assert s.retract_target_m is not None
        target, speed = np.array(s.retract_target_m), config.retract_speed_m_s
    else:  # DONE: hold still where the tool last was
        last = s.last_tool_pos_m
        target = plan.above_pos_m if last is None else np.array(last)
        speed = 0.0
    return Command(
        phase=phase,
        target_pos_m=np.array(target, dtype=float),
        R_world_tool=plan.R_world_tool,
        speed_m_s=float(speed),
        done=phase is Phase.DONE,
        result=s.result,
    )
