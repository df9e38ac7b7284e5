"""Geometry of one skewering attempt: fork orientation and the poses along the skewer line.

Pure numpy, computed once before the motion starts. Conventions (see ``types``): world z is up;
the tool frame's z axis runs along the tines from handle to tips, its x axis along the row of
tines.

- **Roll**: the tool x axis is horizontal, at angle ``major_axis_yaw + roll`` in the world xy
  plane (roll 0: the tine row is parallel to the item's major axis; roll 90: perpendicular).
- **Tilt**: the vertical-down tool (z = world -z) is rotated about its own x axis by
  ``+tilt_rad``, so the tines lean across the tine row and tool x stays horizontal. VS has tilt
  0, so its tool z is (0, 0, -1).
- **Approach direction**: world -z for VS and TV; the tool z axis for TA (it moves along its
  tines).
- **Aim**: every pose of the plan lies on the *skewer line*, at a height over the item's top:
  above pose, approach start and lift pose; the lift pulls the tines back along the line they
  went in. For VS and TV the line is vertical through the item's centre. For TA it is the line
  of the lab's data-collection code: it crosses the height of the item's top (where the depth
  camera sees the food) ``TA_AIM_SHORT_M`` short of the centre, on the side the tines come
  from. So on a wide, flat item the tines enter the top near its edge and run under it; on a
  cube, a grape or a narrow strip seen across its width they strike the near side and push.
"""

from __future__ import annotations

import math

import numpy as np

from biteband_sim.actions import Action
from biteband_sim.errors import ConfigError
from biteband_sim.primitives.config import PrimitiveConfig
from biteband_sim.primitives.types import SkewerPlan

# The tilted-angled aim of the Personal Robotics Lab's feeding code as it was when the SPANet
# trials were collected (ada_feeding, src/action/MoveAboveFood.cpp and Skewer.cpp): the fork
# tip starts (-sin(pi/4), +cos(pi/4)) * 0.5 * h from the perceived food point and moves along
# (0.1, -0.18), so it reaches the point's height 0.354 h - 0.197 h = 0.157 h short of it,
# with h = heightAboveFood = 0.08 m (gen2_feeding_demo.yaml). The perceived point is the
# depth camera's point on the item's top. Our TA keeps moving along its own tines
# (``Action.moves_along_tines``, 23 deg from vertical against the code's 29 deg).
TA_AIM_SHORT_M = (0.5 * math.sin(math.pi / 4) - 0.5 * math.cos(math.pi / 4) * 0.1 / 0.18) * 0.08


def plan_skewer(
    action: Action,
    item_center_m: np.ndarray,  # (3,)
    item_top_z_m: float,
    major_axis_yaw_rad: float,
    config: PrimitiveConfig,
) -> SkewerPlan:
    """Plan one attempt of ``action`` on an item.

    Args:
        action: the strategy (pitch, roll, tilt, skewer force).
        item_center_m: item centre in world in [m]. (3,)
        item_top_z_m: world height of the item's top surface in [m], at or above the centre.
        major_axis_yaw_rad: yaw of the item's major axis in the world xy plane in [rad].
        config: speeds, heights and limits.

    Returns:
        A ``SkewerPlan`` whose arrays are read-only.

    Raises:
        ConfigError: non-finite or misshaped inputs, a top below the centre, or a strategy
            force that the config cannot serve (at or above the safety force, or not above the
            skewer hysteresis).
    """
    center = _checked_inputs(action, item_center_m, item_top_z_m, major_axis_yaw_rad, config)
    # A major axis is a line, not a direction, and the fork is symmetric about it, so the row
    # yaw is only defined modulo pi: take the representative in [-pi/2, pi/2), which keeps the
    # wrist within a quarter turn of home.
    row_yaw = major_axis_yaw_rad + math.radians(action.roll_deg)
    row_yaw = (row_yaw + 0.5 * math.pi) % math.pi - 0.5 * math.pi
    R_world_tool = tool_rotation(row_yaw, action.tilt_rad)
    aim, approach_dir = _aim_and_approach(action, center, item_top_z_m, R_world_tool)

    def on_line(height_over_top_m: float) -> np.ndarray:
        # Point of the skewer line at a world height; approach_dir[2] < 0 since tilt < pi/2.
        s = (item_top_z_m + height_over_top_m - aim[2]) / approach_dir[2]
        return aim + s * approach_dir

    return SkewerPlan(
        R_world_tool=_frozen(R_world_tool),
        above_pos_m=_frozen(on_line(config.above_height_m)),
        approach_start_pos_m=_frozen(on_line(config.approach_clearance_m)),
        approach_dir=_frozen(approach_dir),
        max_travel_m=_max_travel_m(center, item_top_z_m, approach_dir, config),
        lift_pos_m=_frozen(on_line(config.lift_height_m)),
        skewer_force_n=float(action.skewer_force_n),
    )


def _checked_inputs(action: Action, item_center_m: np.ndarray, item_top_z_m: float,
                    major_axis_yaw_rad: float, config: PrimitiveConfig) -> np.ndarray:
    """The item centre as a float array (3,), after checking ``plan_skewer``'s inputs.

    Raises:
        ConfigError: as ``plan_skewer``.
    """
    center = np.asarray(item_center_m, dtype=float)
    if center.shape != (3,) or not np.all(np.isfinite(center)):
        raise ConfigError(f"item_center_m must be 3 finite numbers [m], got {item_center_m!r}")
    if not (math.isfinite(item_top_z_m) and item_top_z_m >= center[2]):
        raise ConfigError(
            f"item_top_z_m must be finite and >= the centre's z ({center[2]:.4f} m), "
            f"got {item_top_z_m!r}"
        )
    if not math.isfinite(major_axis_yaw_rad):
        raise ConfigError(f"major_axis_yaw_rad must be finite, got {major_axis_yaw_rad!r}")
    if not config.skewer_hysteresis_n < action.skewer_force_n < config.safety_force_n:
        raise ConfigError(
            f"action {action.name} skewer_force_n must be in ({config.skewer_hysteresis_n}, "
            f"{config.safety_force_n}) N (skewer hysteresis, safety force), "
            f"got {action.skewer_force_n}"
        )
    return center


def _aim_and_approach(action: Action, center: np.ndarray, item_top_z_m: float,
                      R_world_tool: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The point the skewer line passes through (3,) and its direction (3,), both world.

    Vertical strategies come straight down through the centre; a strategy that moves along
    its tilted tines aims short of the centre on the top surface (``TA_AIM_SHORT_M``).
    """
    aim = center
    if action.moves_along_tines:
        approach_dir = R_world_tool[:, 2].copy()
        across = approach_dir.copy()
        across[2] = 0.0
        across /= np.linalg.norm(across)  # tilt > 0: the tines lean this way
        aim = center - TA_AIM_SHORT_M * across
        aim[2] = item_top_z_m
    else:
        approach_dir = np.array([0.0, 0.0, -1.0])
    return aim, approach_dir


def _max_travel_m(center: np.ndarray, item_top_z_m: float, approach_dir: np.ndarray,
                  config: PrimitiveConfig) -> float:
    """Travel past the approach start down to ``below_bottom_m`` under the item's bottom.

    The bottom is mirrored from the top through the centre; the result never exceeds
    ``config.max_travel_m``.
    """
    bottom_z = 2.0 * float(center[2]) - item_top_z_m
    drop_m = config.approach_clearance_m + (item_top_z_m - bottom_z) + config.below_bottom_m
    return float(min(config.max_travel_m, drop_m / -float(approach_dir[2])))


def tool_rotation(row_yaw_rad: float, tilt_rad: float) -> np.ndarray:  # (3, 3)
    """Tool orientation in world with the tine row at ``row_yaw_rad`` and tines tilted.

    Columns are the tool x, y, z axes in world: x = (cos yaw, sin yaw, 0), and the tool z is
    world -z rotated about x by ``tilt_rad``.
    """
    c, s = math.cos(row_yaw_rad), math.sin(row_yaw_rad)
    x = np.array([c, s, 0.0])
    z_down = np.array([0.0, 0.0, -1.0])
    y_down = np.cross(z_down, x)
    R_down = np.column_stack([x, y_down, z_down])
    ct, st = math.cos(tilt_rad), math.sin(tilt_rad)
    R_x = np.array([[1.0, 0.0, 0.0], [0.0, ct, -st], [0.0, st, ct]])
    return R_down @ R_x


def _frozen(a: np.ndarray) -> np.ndarray:
    out = np.array(a, dtype=float)
    out.setflags(write=False)
    return out
