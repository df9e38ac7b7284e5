"""The plain values a recorder's optional hooks get from an attempt: the plan, and each tick.

``Simulator.attempt`` calls ``recorder.log_plan(time_s, **plan_values(...))`` once after
planning and ``recorder.log_tick(time_s, **tick_values(...))`` at every control tick, each only
if the recorder has the method (``hasattr``). The values are numbers, arrays and strings, so a
recorder (``biteband_sim.recording``, a lower layer) needs nothing from ``runner``, ``physics``
or ``primitives``.

Both functions only read: no random draws, no ``mj_forward``, no writes to the model, the data
or the simulator; the attempt's outcome is the same with or without a recorder.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from biteband_sim.physics.hold_kernel import AXIAL, AXIAL_CAP, LATERAL, LATERAL_CAP, TORQUE, TORQUE_CAPS
from biteband_sim.primitives.types import SkewerPlan

if TYPE_CHECKING:
    from biteband_sim.runner.world import AttemptWorld


# Bodies a recording shows besides the fork and the food: the JACO links (dm_control names them
# "b_base", "b_1".."b_6", under the "jaco/" prefix the scene attaches them with) and the plate.
ARM_LINK_PREFIX = "jaco/b_"
PLATE_BODY = "plate"


def recorded_bodies(sim: AttemptWorld) -> list[str]:
    """Fork, food, arm links and plate: the bodies an attempt's recording shows."""
    model, names = sim.model, sim.scene.names
    arm = [model.body(i).name for i in range(model.nbody)
           if model.body(i).name.startswith(ARM_LINK_PREFIX)]
    return [names.fork_body, names.food_body, *arm, PLATE_BODY]


def plate_point_m(sim: AttemptWorld) -> tuple[float, float, float]:
    """(3,) the centre of the plate's surface [m, world]: where a recording's 3D view looks."""
    x_m, y_m = sim.scene.plate_centre_xy_m
    return float(x_m), float(y_m), float(sim.scene.plate_surface_z_m)


def plan_values(plan: SkewerPlan, planning_error: str | None) -> dict[str, object]:
    """The plan's key tool positions in the order the motion visits them, its tool orientation,
    the strategy's force threshold and the reachability verdict, as ``log_plan``'s keywords."""
    deepest_pos_m = plan.approach_start_pos_m + plan.max_travel_m * plan.approach_dir
    return {
        "key_positions_m": {
            "above": plan.above_pos_m.copy(),
            "approach": plan.approach_start_pos_m.copy(),
            "deepest": deepest_pos_m,
            "lift": plan.lift_pos_m.copy(),
        },
        "R_world_tool": plan.R_world_tool.copy(),
        "force_threshold_n": float(plan.skewer_force_n),
        "planning_error": planning_error,
    }


def tick_values(sim: AttemptWorld, q_command_rad: np.ndarray, setpoint_pos_m: np.ndarray,
                target_pos_m: np.ndarray) -> dict[str, object]:
    """One control tick as ``log_tick``'s keywords: joint angles (commanded, measured), the
    tool's set-point, the state machine's target and the tool's actual position, each tine's
    contact state and the hold's last evaluation (None while no tine is inside the item).

    Args:
        sim: the world (a ``Simulator``), its data as the tick observes it.
        q_command_rad: (n_joints,) the servo targets the arm is tracking [rad].
        setpoint_pos_m: (3,) the Cartesian set-point the IK solved for [m], world.
        target_pos_m: (3,) the state machine's target for the tool [m], world.
    """
    names = sim.scene.names
    data = sim.data
    skewer = sim.skewer
    load = skewer.last_hold_load
    hold = None
    if load is not None:
        hold = {
            "lateral_n": float(load[LATERAL]), "lateral_cap_n": float(load[LATERAL_CAP]),
            "axial_n": float(load[AXIAL]), "axial_cap_n": float(load[AXIAL_CAP]),
            "torque_n_m": load[TORQUE].copy(), "torque_cap_n_m": load[TORQUE_CAPS].copy(),
        }
    return {
        "joint_names": tuple(name.rsplit("/", 1)[-1] for name in names.arm_joints),
        "q_measured_rad": sim.arm_qpos().copy(),
        "q_command_rad": np.array(q_command_rad, dtype=float),
        "setpoint_pos_m": np.array(setpoint_pos_m, dtype=float),
        "target_pos_m": np.array(target_pos_m, dtype=float),
        "tool_pos_m": data.site_xpos[sim.model.site(names.tool_site).id].copy(),
        "tine_touching": skewer.touching.copy(),
        "tine_touched": skewer.ever_touched | skewer.inserted,
        "tine_pierced": skewer.inserted.copy(),
        "tine_inside_m": skewer.inside_m.copy(),
        "hold": hold,
    }
