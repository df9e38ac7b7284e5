"""Differential inverse kinematics with mink: Cartesian tool targets -> joint targets.

The solver runs on a kinematic copy of the arm + fork (no food), so its configuration holds
exactly the six arm joints. Tasks: a frame task on the tool site, a low-cost posture task that
keeps the redundant wrist near home; limits: joint ranges and joint velocity limits (the Kinova
firmware's 36 deg/s for the large joints and 48 deg/s for the small ones).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import daqp
import mink
import mujoco
import numpy as np

from biteband_sim.errors import ConfigError, PlanningError

# Kinova firmware joint speed limits (dm_control jaco_arm.py, from Kinova's documentation).
LARGE_JOINT_MAX_SPEED_RAD_S = np.deg2rad(36.0)
SMALL_JOINT_MAX_SPEED_RAD_S = np.deg2rad(48.0)
SOLVER = "daqp"
# What qpsolvers passes daqp for "no lower bound".
_NO_LOWER_BOUND = -1e30


class _FixedStepVelocityLimit(mink.VelocityLimit):
    """mink's joint velocity limit, its (G, h) kept per time step: they depend on nothing
    else, and rebuilding them cost a tenth of each IK iteration."""

    def __init__(self, model: mujoco.MjModel, speeds_rad_s: dict[str, float]) -> None:
        super().__init__(model, speeds_rad_s)
        self._memo: dict[float, mink.Constraint] = {}

    def compute_qp_inequalities(self, configuration: mink.Configuration,
                                dt: float) -> mink.Constraint:
        out = self._memo.get(dt)
        if out is None:
            out = self._memo[dt] = super().compute_qp_inequalities(configuration, dt)
        return out


@dataclass(frozen=True)
class IKConfig:
    """IK parameters.

    Attributes:
        position_cost: frame task cost on position [1/m].
        orientation_cost: frame task cost on orientation [1/rad].
        posture_cost: posture task cost (keeps the redundant wrist near home).
        damping: Levenberg-Marquardt damping of the QP.
        position_tolerance_m: a solve has converged when the position error is below this.
        orientation_tolerance_rad: ... and the orientation error below this.
        max_iterations: iterations allowed per control tick before the solve counts as failed.
    """

    position_cost: float = 1.0
    orientation_cost: float = 0.5
    posture_cost: float = 1e-3
    damping: float = 1e-4
    position_tolerance_m: float = 2e-4
    orientation_tolerance_rad: float = 2e-3
    max_iterations: int = 20

    def __post_init__(self) -> None:
        for name in ("position_cost", "orientation_cost", "position_tolerance_m",
                     "orientation_tolerance_rad"):
            if not getattr(self, name) > 0:
                raise ConfigError(f"IKConfig.{name} must be > 0, got {getattr(self, name)}")
        if self.posture_cost < 0 or self.damping < 0:
            raise ConfigError("IKConfig.posture_cost and damping must be >= 0")
        if self.max_iterations < 1:
            raise ConfigError(f"IKConfig.max_iterations must be >= 1, got {self.max_iterations}")


@dataclass(frozen=True)
class IKResult:
    q_rad: np.ndarray  # (6,)
    position_error_m: float
    orientation_error_rad: float
    converged: bool
    iterations: int


class ArmIK:
    """mink IK for the tool site of an arm-only model.

    Args:
        model: kinematic model whose qpos is exactly the arm's joints (nq == nv == 6).
        tool_site: name of the tool site in ``model``.
        home_q_rad: posture target. (6,)
        large_joints: how many leading joints are large actuators (speed limits).
    """

    def __init__(self, model: mujoco.MjModel, tool_site: str, home_q_rad: np.ndarray,
                 config: IKConfig | None = None, large_joints: int = 3) -> None:
        if model.nq != model.nv:
            raise ConfigError("the IK model must have only hinge joints, "
                              f"nq={model.nq} nv={model.nv}")
        self.config = config or IKConfig()
        self.model = model
        self.configuration = mink.Configuration(model)
        self.tool_site = tool_site
        self.frame_task = mink.FrameTask(tool_site, "site",
                                         position_cost=self.config.position_cost,
                                         orientation_cost=self.config.orientation_cost)
        self.posture_task = mink.PostureTask(model, cost=self.config.posture_cost)
        self.posture_task.set_target(np.asarray(home_q_rad, dtype=float))
        speeds = {}
        for j in range(model.njnt):
            name = model.joint(j).name
            speeds[name] = (LARGE_JOINT_MAX_SPEED_RAD_S if j < large_joints
                            else SMALL_JOINT_MAX_SPEED_RAD_S)
        self.limits = [mink.ConfigurationLimit(model), _FixedStepVelocityLimit(model, speeds)]
        self._tasks = [self.frame_task, self.posture_task]
        self.configuration.update(np.asarray(home_q_rad, dtype=float))

    def tool_pose(self, q_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Tool position (3,) and rotation matrix (3, 3) in world at joint angles ``q_rad``."""
        self.configuration.update(np.asarray(q_rad, dtype=float))
        T = self.configuration.get_transform_frame_to_world(self.tool_site, "site")
        return T.translation(), T.rotation().as_matrix()

    def solve(self, q_start_rad: np.ndarray, target_pos_m: np.ndarray, R_world_tool: np.ndarray,
              dt_s: float, max_iterations: int | None = None) -> IKResult:
        """Iterate differential IK from ``q_start_rad`` towards the target tool pose.

        Each iteration is one velocity-level QP over ``dt_s`` with the velocity limits, so a
        single iteration never moves the joints faster than the firmware allows.
        """
        cfg = self.configuration
        cfg.update(np.asarray(q_start_rad, dtype=float))
        target = mink.SE3.from_rotation_and_translation(
            mink.SO3.from_matrix(np.asarray(R_world_tool, dtype=float)),
            np.asarray(target_pos_m, dtype=float))
        self.frame_task.set_target(target)
        n = max_iterations or self.config.max_iterations
        tol_pos, tol_rot = self.config.position_tolerance_m, self.config.orientation_tolerance_rad
        pos_err = rot_err = np.inf
        it = 0
        for it in range(1, n + 1):
            pos_err, rot_err = self._errors()
            if pos_err < tol_pos and rot_err < tol_rot:
                return IKResult(cfg.q.copy(), pos_err, rot_err, True, it - 1)
            cfg.integrate_inplace(self._velocity(dt_s), dt_s)
        pos_err, rot_err = self._errors()
        converged = pos_err < tol_pos and rot_err < tol_rot
        return IKResult(cfg.q.copy(), pos_err, rot_err, converged, it)

    def _errors(self) -> tuple[float, float]:
        """Position [m] and orientation [rad] error of the frame task (the Euclidean norms, as
        ``np.linalg.norm`` computes them: the square root of the dot product)."""
        err = self.frame_task.compute_error(self.configuration)
        p, r = err[:3], err[3:]
        return math.sqrt(float(p.dot(p))), math.sqrt(float(r.dot(r)))

    def _velocity(self, dt_s: float) -> np.ndarray:
        """One differential IK step: mink builds the QP and ``SOLVER`` solves it, called as
        ``mink.solve_ik`` calls it through qpsolvers for an inequality-only problem, without
        that path's per-call bookkeeping (the result is the same to the bit; tested)."""
        problem = mink.build_ik(self.configuration, self._tasks, dt_s,
                                damping=self.config.damping, limits=self.limits)
        G, h = problem.G, problem.h
        x, _, exitflag, _ = daqp.solve(problem.P, problem.q, G, h,
                                       np.full(h.shape[0], _NO_LOWER_BOUND),
                                       np.zeros(h.shape[0], dtype=np.intc))
        if exitflag <= 0:
            raise PlanningError(f"IK QP has no solution: daqp exit flag {exitflag}")
        return x / dt_s
