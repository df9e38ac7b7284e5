"""Plain data exchanged between the simulator adapter and the skewering state machine.

Nothing here imports mujoco: the state machine sees the world only through ``Observation``.

Frames: world z is up. The *tool frame* sits at the centre of the four tine tips; its z axis
points along the tines from handle to tips, its x axis along the row of tines.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np


class Phase(enum.Enum):
    """Phases of one skewering primitive, in their nominal order."""

    MOVE_ABOVE = "move_above"  # free motion to the pose above the item
    APPROACH = "approach"  # slow motion to just above the item's top surface
    DESCEND = "descend"  # along the approach direction until first contact (force)
    SKEWER = "skewer"  # keep pushing until the strategy's force threshold or depth limit
    LIFT = "lift"  # extract: move up to the lift pose
    HOLD = "hold"  # stay still until hold_s after the item left the plate
    RETRACT = "retract"  # after an abort: move away from the plate
    DONE = "done"


class Outcome(enum.StrEnum):
    """Attempt outcome as defined in the paper (Section IV-B).

    The in-memory outcome everywhere. Its value is the string written to disk (JSON, Parquet);
    ``Outcome(text)`` reads it back. A ``StrEnum``, so it formats and serialises as that string.
    """

    SUCCESS = "success"  # item still on the fork hold_s after it left the plate
    FAILURE = "failure"  # >= 2 tines touched the item, but it was not picked up or fell
    DISCARDED = "discarded"  # < 2 tines touched the item: a perception/planning error


@dataclass(frozen=True)
class Observation:
    """What the state machine sees at one control tick.

    Attributes:
        time_s: simulation time in [s].
        force_n: tared force exerted on the fork, in the fork (tool) frame, in [N]. (3,)
        torque_nm: tared torque in the fork frame in [N m]. (3,)
        tool_pos_m: tool-frame origin in world in [m]. (3,)
        target_reached: the last commanded Cartesian target has been reached.
        planning_error: None, or why the last target cannot be tracked (unreachable, IK
            did not converge).
        tines_touched: distinct tines that have touched the item since the attempt began (0..4):
            the count the discard rule reads (a person watching counts every tine that hit).
        tines_pierced: tines currently inside the item (0..4).
        item_on_support: the item touches the plate, mat or table.
        item_on_fork: the item touches, or is pierced by, at least one tine.
        item_left_plate: the item has left the plate area (fell on the table, off the table).
    """

    time_s: float
    force_n: np.ndarray  # (3,)
    torque_nm: np.ndarray  # (3,)
    tool_pos_m: np.ndarray  # (3,)
    target_reached: bool
    planning_error: str | None
    tines_touched: int
    tines_pierced: int
    item_on_support: bool
    item_on_fork: bool
    item_left_plate: bool = False


@dataclass(frozen=True)
class SkewerPlan:
    """Geometry of one attempt in world coordinates, computed before the motion starts.

    Attributes:
        R_world_tool: tool orientation held throughout the attempt. (3, 3)
        above_pos_m: tool position above the item where the approach starts. (3,)
        approach_start_pos_m: tool position just short of the item's top surface. (3,)
        approach_dir: unit vector of the descent/skewer motion in world. (3,)
        max_travel_m: furthest the tool may travel along approach_dir past
            approach_start_pos_m before the skewer phase stops on depth. 
        lift_pos_m: tool position at the end of the lift. (3,)
        skewer_force_n: tared force magnitude that ends the skewer phase in [N].
    """

    R_world_tool: np.ndarray  # (3, 3)
    above_pos_m: np.ndarray  # (3,)
    approach_start_pos_m: np.ndarray  # (3,)
    approach_dir: np.ndarray  # (3,)
    max_travel_m: float
    lift_pos_m: np.ndarray  # (3,)
    skewer_force_n: float


@dataclass(frozen=True)
class Command:
    """What the state machine asks of the controller for the next control tick.

    Attributes:
        phase: the phase after this tick's transition.
        target_pos_m: Cartesian target of the tool origin in world. (3,)
        R_world_tool: target tool orientation. (3, 3)
        speed_m_s: maximum tool speed towards the target in [m/s].
        done: the attempt is over; ``result`` is set.
        result: the classified attempt, only when ``done``.
    """

    phase: Phase
    target_pos_m: np.ndarray  # (3,)
    R_world_tool: np.ndarray  # (3, 3)
    speed_m_s: float
    done: bool = False
    result: "AttemptResult | None" = None


@dataclass(frozen=True)
class AttemptResult:
    """The classified outcome of one attempt with the facts it rests on."""

    outcome: Outcome
    reason: str
    tines_touched: int  # distinct tines that touched the item during the attempt
    tines_pierced: int  # most tines inside the item at once during the attempt
    peak_force_n: float  # largest tared force magnitude seen in [N]
    liftoff_time_s: float | None  # when the item left the plate on the fork, if it did
    phase_log: tuple[tuple[float, Phase], ...] = field(default=())  # (time_s, phase entered)
    hold_force_n: float = 0.0  # mean tared |force| while carried in HOLD in [N]; 0 if none
    item_left_plate: bool = False  # the item was seen outside the plate area: replace it
