"""The reachability check before any motion: can the arm reach every key pose of a plan?"""

from __future__ import annotations

import numpy as np

from biteband_sim.control.ik import ArmIK
from biteband_sim.errors import PlanningError
from biteband_sim.primitives.types import SkewerPlan

# Positions the state machine targets are checked for reachability with this tolerance.
REACH_TOLERANCE_M = 1e-3
REACH_IK_DT_S = 0.05  # integration step of the offline reachability solves
REACH_IK_ITERATIONS = 300


def check_reachable(ik: ArmIK, q_home_rad: np.ndarray, plan: SkewerPlan) -> str | None:
    """IK every key pose of the plan in the order the motion visits them; a miss is a
    planning error up front (returned as its reason, None when all are reachable). Each solve
    starts from the previous pose's solution (the first from ``q_home_rad``), as the arm will."""
    deep = plan.approach_start_pos_m + plan.max_travel_m * plan.approach_dir
    q = q_home_rad
    for name, pos in (("above", plan.above_pos_m), ("approach", plan.approach_start_pos_m),
                      ("deepest", deep), ("lift", plan.lift_pos_m)):
        try:
            res = ik.solve(q, pos, plan.R_world_tool, REACH_IK_DT_S,
                           max_iterations=REACH_IK_ITERATIONS)
        except PlanningError as exc:
            return f"unreachable: {name} pose ({exc})"
        if res.position_error_m > REACH_TOLERANCE_M:
            return (f"unreachable: {name} pose {np.round(pos, 3).tolist()} "
                    f"({res.position_error_m * 1e3:.1f} mm off)")
        q = res.q_rad
    return None
