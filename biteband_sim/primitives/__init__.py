"""The skewering primitive: plan, state machine and outcome, in pure Python (no mujoco).

Data flows one way: ``plan_skewer`` turns a strategy and the item's pose into a
``SkewerPlan``; ``step`` (or ``SkewerPrimitive``) turns each ``Observation`` into a ``Command``
until the command is ``done`` and carries an ``AttemptResult`` classified by
``classify_outcome``. ``haptics`` turns the ticks' F/T readings into the attempt's post hoc
haptic features (``haptic_features``).
"""

from biteband_sim.primitives.config import PrimitiveConfig
from biteband_sim.primitives.haptics import (
    HAPTIC_FEATURES,
    HAPTIC_NAMES,
    N_HAPTIC,
    HapticTrace,
    HapticTraceLog,
    haptic_features,
)
from biteband_sim.primitives.machine import MachineState, SkewerPrimitive, initial_state, step
from biteband_sim.primitives.outcome import (
    MIN_TINES_TOUCHED,
    REASON_KINDS,
    classify_outcome,
    reason_kind,
)
from biteband_sim.primitives.plan import plan_skewer, tool_rotation
from biteband_sim.primitives.types import (
    AttemptResult,
    Command,
    Observation,
    Outcome,
    Phase,
    SkewerPlan,
)

__all__ = [
    "HAPTIC_FEATURES",
    "HAPTIC_NAMES",
    "MIN_TINES_TOUCHED",
    "N_HAPTIC",
    "REASON_KINDS",
    "AttemptResult",
    "Command",
    "HapticTrace",
    "HapticTraceLog",
    "MachineState",
    "Observation",
    "Outcome",
    "Phase",
    "PrimitiveConfig",
    "SkewerPlan",
    "SkewerPrimitive",
    "classify_outcome",
    "haptic_features",
    "initial_state",
    "plan_skewer",
    "reason_kind",
    "step",
    "tool_rotation",
]
