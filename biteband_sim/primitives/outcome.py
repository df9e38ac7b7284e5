"""Classify a finished attempt as the paper does (Gordon et al. 2020, Section IV-B).

- **success**: the item is still on the fork ``hold_s`` (5 s) after it left the plate;
- **failure**: at least 2 of the 4 tines touched the item, but it was not picked up or fell
  off;
- **discarded**: fewer than 2 tines touched the item (a perception or planning error), so the
  attempt does not count.

The state machine ends every attempt with one reason; the outcome follows from the reason and
how many of the fork's tines touched the item at some point of the attempt
(``tines_touched``; a person watching the paper's trials counts every tine that hit the item,
not only those touching it together, so an item that rolls from tine to tine counts them all):

==========================  ====================================================================
reason                      meaning (outcome)
==========================  ====================================================================
``held``                    carried hold_s after liftoff (success, whatever the tine count)
``missed``                  descended the full max travel without feeling contact (tine rule)
``not_pierced``             skewered and lifted, but no tine ever went into the item, and it
                            did not come up (tine rule)
``not_lifted``              at least one tine pierced the item, but it did not come up with the
                            fork (tine rule)
``slipped_off_during_lift`` came up with the fork, then fell off before the lift pose (tine rule)
``fell_during_hold``        came up, then fell off during the hold, before hold_s (tine rule)
``safety_abort``            tared force above the safety limit; aborted and retracted (tine rule)
``item_left_plate``         the item left the plate area before the lift, e.g. pushed off by the
                            fork; the caller should replace it (tine rule)
``timeout_<phase>``         a phase (``move_above``, ``approach``, ``descend``, ``skewer``,
                            ``lift``, ``hold``) lasted longer than its timeout (tine rule)
``sensor_fault``            NaN/Inf or missing force, torque, pose or time, or an observation
                            outside its valid range (always discarded: a simulator fault)
``planning_failed: <why>``  the controller could not track a target (unreachable, IK did not
                            converge) (always discarded: a system-level error, as in the paper)
==========================  ====================================================================

*Tine rule*: failure if ``tines_touched >= 2``, else discarded. A retract that times out keeps
the reason that started it.
"""

from __future__ import annotations

from biteband_sim.errors import InvalidChoice
from biteband_sim.primitives.types import Outcome, Phase

MIN_TINES_TOUCHED = 2  # paper, Section IV-B: fewer tines touching means the attempt is discarded

HELD = "held"
MISSED = "missed"
NOT_PIERCED = "not_pierced"
NOT_LIFTED = "not_lifted"
SLIPPED_OFF_DURING_LIFT = "slipped_off_during_lift"
FELL_DURING_HOLD = "fell_during_hold"
SAFETY_ABORT = "safety_abort"
ITEM_LEFT_PLATE = "item_left_plate"
SENSOR_FAULT = "sensor_fault"
PLANNING_FAILED = "planning_failed"

TIMED_PHASES: tuple[Phase, ...] = (
    Phase.MOVE_ABOVE, Phase.APPROACH, Phase.DESCEND, Phase.SKEWER, Phase.LIFT, Phase.HOLD
)


def timeout_reason(phase: Phase) -> str:
    """The reason for ``phase`` running out of time, e.g. ``timeout_skewer``."""
    if phase not in TIMED_PHASES:
        raise InvalidChoice("timed phase", phase, [p.value for p in TIMED_PHASES])
    return f"timeout_{phase.value}"


def planning_failed_reason(detail: str) -> str:
    """The reason for a planning error, carrying the controller's message."""
    return f"{PLANNING_FAILED}: {detail.strip() or 'no detail given'}"


REASON_KINDS: tuple[str, ...] = (
    HELD, MISSED, NOT_PIERCED, NOT_LIFTED, SLIPPED_OFF_DURING_LIFT, FELL_DURING_HOLD,
    SAFETY_ABORT, ITEM_LEFT_PLATE, SENSOR_FAULT, PLANNING_FAILED,
    *(timeout_reason(p) for p in TIMED_PHASES),
)
_ALWAYS_DISCARDED = frozenset({SENSOR_FAULT, PLANNING_FAILED})


def reason_kind(reason: str) -> str:
    """The reason without its detail: ``"planning_failed: unreachable"`` -> ``"planning_failed"``.

    Raises:
        InvalidChoice: ``reason`` is not one of ``REASON_KINDS`` (with or without detail).
    """
    kind = reason.split(":", 1)[0].strip()
    if kind not in REASON_KINDS or (":" in reason and kind != PLANNING_FAILED):
        raise InvalidChoice("attempt reason", reason, REASON_KINDS)
    return kind


def classify_outcome(reason: str, tines_touched: int) -> Outcome:
    """Outcome of an attempt that ended for ``reason`` after ``tines_touched`` distinct tines
    touched the item (0..4).

    Raises:
        InvalidChoice: an unknown reason, or a tine count outside 0..4.
    """
    kind = reason_kind(reason)
    if isinstance(tines_touched, bool) or tines_touched not in range(5):
        raise InvalidChoice("tines_touched", tines_touched, range(5))
    if kind == HELD:
        return Outcome.SUCCESS
    if kind in _ALWAYS_DISCARDED:
        return Outcome.DISCARDED
    return Outcome.FAILURE if tines_touched >= MIN_TINES_TOUCHED else Outcome.DISCARDED
