"""One persistent simulated world and the skewering attempts made in it.

``Simulator(food, seed, background=...)`` samples an item and a background, composes the scene
and settles it. Each ``attempt(action)`` runs the full loop: perceive (by default the wrist camera:
view pose, RGBD render, detection box, crop, localization from depth, see
``biteband_sim.perception``; or ground truth plus a few mm of noise), plan, then at the control
rate: observe -> state machine -> Cartesian set-point -> mink IK -> joint servo targets, with the
physics (and the skewer model) stepping at 500 Hz.
The world persists: after a failure the item stays where it ended; after a success, or when the
item left the plate, a fresh item is sampled when the next attempt starts.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from typing import Protocol

import mujoco
import numpy as np

from biteband_sim.actions import Action
from biteband_sim.control.cartesian import CartesianSetpoint, MotionLimits
from biteband_sim.control.ik import ArmIK, IKConfig
from biteband_sim.errors import ConfigError, PlanningError
from biteband_sim.foods import get_food
from biteband_sim.foods.base import FoodItem, FoodType
from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.perception.context import PerceivedContext
from biteband_sim.perception.domain import Domain, apply_domain, sample_domain
from biteband_sim.physics.skewer import SkewerModel
from biteband_sim.primitives import PrimitiveConfig, SkewerPrimitive, plan_skewer
from biteband_sim.primitives.outcome import planning_failed_reason
from biteband_sim.primitives.types import Outcome, Phase, SkewerPlan
from biteband_sim.runner.observe import SceneObserver
from biteband_sim.scene.background import check_background, place_item, sample_layout
from biteband_sim.scene.compose import Scene, build_scene
from biteband_sim.scene.ft_sensor import ForceTorqueSensor
from biteband_sim.seed import check_seed

# Positions the state machine targets are checked for reachability with this tolerance.
REACH_TOLERANCE_M = 1e-3
REACH_IK_DT_S = 0.05  # integration step of the offline reachability solves
REACH_IK_ITERATIONS = 300
# A set-point counts as reached when the tool is this close to it (servo compliance).
TRACKING_TOLERANCE_M = 0.004
# Time constant of the F/T signal's first-order low-pass filter that the force threshold
# watches [s]: a 5 Hz cutoff, within the range of the Nano25's Net F/T filter settings (ATI Net
# F/T manual: 2.9 Hz to 838 Hz), and the same time constant as the skin's response
# (``physics.skewer.SKIN_RESPONSE_TIME_S``): an impact spike of a few milliseconds neither
# stops the arm nor pierces the skin, a sustained push does either.
FT_FILTER_TIME_S = 0.030
# Phases whose push is stopped at the strategy's force threshold at sensor rate.
GUARDED_PHASES = frozenset({Phase.DESCEND, Phase.SKEWER})
# Ticks in a row the IK may miss its tolerance before the attempt ends as a planning failure.
IK_FAILURE_TICKS = 5
IK_FAILURE_ERROR_M = 0.002
# View pose move before a context is rendered: joint-space ramp at this joint speed (the JACO's
# joints turn up to ~0.8 rad/s; a gentle 0.6), then the servos settle for VIEW_SETTLE_S.
VIEW_JOINT_SPEED_RAD_S = 0.6
VIEW_SETTLE_S = 0.25
VIEW_POSE_TOLERANCE_RAD = 1e-3


@dataclass(frozen=True)
class AttemptConfig:
    """Everything an attempt depends on besides food, action and seed.

    Attributes:
        control_hz: rate of state machine + IK in [Hz]; physics runs at 500 Hz.
        settle_s: simulated time the world settles before the first attempt in [s].
        aim_noise_m: std dev of the perceived item centre (xy) in [m] (ground-truth mode).
        axis_noise_rad: std dev of the perceived major-axis yaw in [rad] (ground-truth mode).
        ft_noise: add ATI Nano25-level noise to the F/T readings.
        max_sim_s: hard limit on one attempt's simulated time in [s].
        image_hz: rate of wrist images in a recording in [Hz].
        perception: how the item is perceived (default: the wrist camera).
    """

    control_hz: float = 50.0
    settle_s: float = 0.3
    aim_noise_m: float = 0.002
    axis_noise_rad: float = 0.05
    ft_noise: bool = True
    max_sim_s: float = 40.0
    image_hz: float = 5.0
    primitive: PrimitiveConfig = field(default_factory=PrimitiveConfig)
    ik: IKConfig = field(default_factory=IKConfig)
    motion: MotionLimits = field(default_factory=MotionLimits)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)

    def __post_init__(self) -> None:
        if not 10.0 <= self.control_hz <= 250.0:
            raise ConfigError(f"control_hz must be in [10, 250], got {self.control_hz}")
        if self.aim_noise_m < 0 or self.axis_noise_rad < 0:
            raise ConfigError("aim_noise_m and axis_noise_rad must be >= 0")
        if not self.max_sim_s > 0 or self.settle_s < 0 or not self.image_hz > 0:
            raise ConfigError("max_sim_s and image_hz must be > 0, settle_s >= 0")


@dataclass(frozen=True)
class AttemptRecord:
    """What one attempt produced (the CLI's JSON, plus the physical facts behind it)."""

    food: str
    action: str
    action_id: int
    seed: int
    attempt_index: int
    outcome: Outcome  # a string (its value) is accepted and converted
    reason: str
    tines_touched: int
    tines_pierced: int
    peak_force_n: float
    food_mass_kg: float
    hold_force_n: float
    sim_time_s: float
    wall_time_s: float
    physics_steps: int
    item_replaced: bool
    item_split: bool = False  # the item is split along a tine row (now or in an earlier attempt)
    background: str = "isolated"

    def __post_init__(self) -> None:
        object.__setattr__(self, "outcome", Outcome(self.outcome))

    def to_json_dict(self) -> dict[str, object]:
        """The record as JSON-ready values; the outcome as its string."""
        out = asdict(self)
        out["outcome"] = self.outcome.value
        return out


class Recorder(Protocol):
    """What the simulator needs from a recorder (see biteband_sim.recording).

    A recorder with a false ``wants_images`` attribute gets no wrist images (nothing is
    rendered for it), e.g. a monitor that only checks the state at each control tick.
    """

    def log_step(self, data: mujoco.MjData, wrench_tared: np.ndarray, phase: str) -> None: ...

    def log_images(self, time_s: float, rgb: np.ndarray, depth_m: np.ndarray, **kw: object) -> None: ...

    def log_outcome(self, time_s: float, result: dict[str, object]) -> None: ...

    # Optional (looked up with hasattr): log_context(time_s, rgb, box_px, crop_rgb, crop_depth_m)


_IK_MODEL_CACHE: dict[str, tuple[mujoco.MjModel, str]] = {}


def _ik_model() -> tuple[mujoco.MjModel, str]:
    """The arm + fork without food, compiled once per process, for the IK."""
    if "arm" not in _IK_MODEL_CACHE:
        scene = build_scene(None)
        _IK_MODEL_CACHE["arm"] = (scene.model, scene.names.tool_site)
    return _IK_MODEL_CACHE["arm"]


class Simulator:
    """A persistent world with one food item; run attempts on it one after another.

    Args:
        food: a modelled food name (see ``biteband_sim.foods.FOOD_NAMES``), or a ``FoodType``
            of the caller's own (e.g. a material variant for a study).
        seed: the seed every random choice (item, noise, aim) flows from.
        config: attempt parameters.
        background: one of ``biteband_sim.scene.background.BACKGROUNDS``.

    Raises:
        InvalidChoice: for an unknown food or background.
    """

    def __init__(self, food: str | FoodType, seed: int, config: AttemptConfig | None = None,
                 background: str = "isolated") -> None:
        self.food_type = food if isinstance(food, FoodType) else get_food(food)
        self.background = check_background(background)
        self.seed = check_seed(seed)
        self.config = config or AttemptConfig()
        root = np.random.SeedSequence(self.seed)
        # The first three streams predate perception and stay as they were.
        item_seq, noise_seq, aim_seq, perception_seq = root.spawn(4)
        domain_seq, sensor_seq = perception_seq.spawn(2)
        self._item_rng = np.random.default_rng(item_seq)
        self._noise_rng = np.random.default_rng(noise_seq)
        self._aim_rng = np.random.default_rng(aim_seq)
        self._domain_rng = np.random.default_rng(domain_seq)  # background, lighting, plate
        self._sensor_rng = np.random.default_rng(sensor_seq)  # depth noise, detection error
        self._perceiver = None
        self.last_perception = None
        ik_model, ik_tool = _ik_model()
        self._ik_model = ik_model
        self._ik_tool = ik_tool
        self.attempts_made = 0
        self._replace_pending = False
        self._new_item(initial=True)

    # -- world management ----------------------------------------------------------------------
    def _new_item(self, initial: bool = False) -> None:
        self._replace_pending = False
        q_now = None if initial else self.arm_qpos().copy()
        item = self.food_type.sample(self._item_rng)
        layout = sample_layout(self.background, self._domain_rng)
        self.item: FoodItem = place_item(item, layout, self._domain_rng)
        self.scene: Scene = build_scene(self.item, layout)
        m = self.scene.model
        self.domain: Domain = sample_domain(self._domain_rng, self.config.perception)
        apply_domain(m, self.domain, self.scene.names.plate_geoms)
        if self._perceiver is not None:
            self._perceiver.close()
            self._perceiver = None
        self.model = m
        self.data = mujoco.MjData(m)
        names = self.scene.names
        self._qadr = np.array([m.joint(j).qposadr[0] for j in names.arm_joints])
        self._dofadr = np.array([m.joint(j).dofadr[0] for j in names.arm_joints])
        self._act = np.array([m.actuator(a).id for a in names.arm_actuators])
        q0 = self.scene.home_qpos_rad if q_now is None else q_now
        self.data.qpos[self._qadr] = q0
        self.data.ctrl[self._act] = q0
        self.skewer = SkewerModel(m, names, self.item)
        self.ft = ForceTorqueSensor(m, names.force_sensor, names.torque_sensor, names.ft_site,
                                    names.fork_body, self._noise_rng,
                                    *(() if self.config.ft_noise else (0.0, 0.0)))
        self.observer = SceneObserver(self.scene, self.skewer)
        self.ik = ArmIK(self._ik_model, self._ik_tool, self.scene.home_qpos_rad, self.config.ik)
        self._food_body = m.body(names.food_body).id
        self._physics_steps = 0
        self._ft_filtered: np.ndarray | None = None
        self._step_for(self.config.settle_s)
        self._q_cmd = self.data.qpos[self._qadr].copy()

    def arm_qpos(self) -> np.ndarray:
        return self.data.qpos[self._qadr]

    def _step_for(self, duration_s: float) -> None:
        self._advance_physics(int(round(duration_s / self.model.opt.timestep)))

    def _advance_physics(self, n_steps: int, guard_force_n: float | None = None
                         ) -> tuple[np.ndarray | None, bool]:
        """Step the physics ``n_steps`` times with the skewer model acting before each step.

        While the skewer model is idle (no tine inside the item, fork far from it) the steps
        run in one call into MuJoCo; the model cannot become active within one control tick.

        With ``guard_force_n`` the F/T sensor is watched at every step, as ADA's force-threshold
        controller does at sensor rate, through the sensor's low-pass filter
        (``FT_FILTER_TIME_S``): the moment the filtered, tared force reaches the threshold the
        servo targets are frozen at the joints' current angles (the arm stops pushing). Returns
        the filtered sample of largest force magnitude seen (None without a guard) and whether
        the guard tripped.
        """
        m, d = self.model, self.data
        if guard_force_n is None:
            self._ft_filtered = None
        if guard_force_n is None and self.skewer.is_idle(d):
            self.skewer.apply(d)  # clears any force left from the last active step
            mujoco.mj_step(m, d, n_steps)
            self._physics_steps += n_steps
            return None, False
        apply = self.skewer.apply
        peak, peak_n2, tripped = None, -1.0, False
        gain = min(1.0, float(m.opt.timestep) / FT_FILTER_TIME_S)
        for _ in range(n_steps):
            apply(d)
            mujoco.mj_step(m, d)
            if guard_force_n is not None:
                raw = self.ft.read(d)
                if self._ft_filtered is None:
                    self._ft_filtered = raw.copy()
                else:
                    self._ft_filtered += gain * (raw - self._ft_filtered)
                wrench = self._ft_filtered.copy()
                f2 = float(wrench[0] ** 2 + wrench[1] ** 2 + wrench[2] ** 2)
                if f2 > peak_n2:
                    peak, peak_n2 = wrench, f2
                if not tripped and f2 >= guard_force_n**2:
                    d.ctrl[self._act] = d.qpos[self._qadr]
                    tripped = True
        self._physics_steps += n_steps
        return peak, tripped

    def warnings(self) -> dict[str, int]:
        """MuJoCo warning counters that fired (name -> count); empty when clean."""
        out = {}
        for i, w in enumerate(self.data.warning):
            if w.number:
                out[mujoco.mjtWarning(i).name] = int(w.number)
        return out

    # -- perception ----------------------------------------------------------------------------
    def perceive(self) -> tuple[np.ndarray, float, float]:
        """Ground-truth mode: item centre (3,), top height [m] and major-axis yaw [rad], read
        from the simulator with aim noise (no camera)."""
        R = self.data.xmat[self._food_body].reshape(3, 3)
        pos = self.data.xpos[self._food_body].copy()
        verts = np.concatenate([p.vertices_m for p in self.item.parts])
        top_z = float(np.max(verts @ R.T[:, 2] + pos[2]))
        yaw = float(np.arctan2(R[1, 0], R[0, 0]))
        cfg = self.config
        centre = pos + np.array([*self._aim_rng.normal(0.0, cfg.aim_noise_m, 2), 0.0])
        yaw += float(self._aim_rng.normal(0.0, cfg.axis_noise_rad))
        return centre, max(top_z, float(centre[2])), yaw

    def move_to_view_pose(self) -> None:
        """Joint-space move of the arm to the view pose (home) with the servos, then settle.

        Physically simulated: the item stays wherever the last attempt left it (or falls off
        the fork). No motion if the arm already holds the pose."""
        q_view = self.scene.home_qpos_rad
        q0 = self._q_cmd.copy()
        span = float(np.max(np.abs(q_view - q0)))
        if span > VIEW_POSE_TOLERANCE_RAD:
            dt = 1.0 / self.config.control_hz
            n_sub = max(1, int(round(dt / self.model.opt.timestep)))
            n_ticks = max(1, int(np.ceil(span / VIEW_JOINT_SPEED_RAD_S / dt)))
            for k in range(1, n_ticks + 1):
                self.data.ctrl[self._act] = q0 + (q_view - q0) * (k / n_ticks)
                self._advance_physics(n_sub)
            self._q_cmd = q_view.copy()
            self._step_for(VIEW_SETTLE_S)
        self.data.ctrl[self._act] = q_view
        self._q_cmd = q_view.copy()

    def observe_context(self) -> PerceivedContext:
        """Move to the view pose, render the wrist camera and perceive the item.

        Starts a fresh item first if the last attempt succeeded or lost the item. The whole
        result (frame, timings) stays in ``self.last_perception``.
        """
        from biteband_sim.perception.perceive import ContextPerceiver  # the GL context: lazily

        if self._replace_pending:
            self._new_item()
        self.move_to_view_pose()
        mujoco.mj_forward(self.model, self.data)
        if self._perceiver is None:
            self._perceiver = ContextPerceiver(self.scene, self.config.perception,
                                               self._sensor_rng)
        self.last_perception = self._perceiver.perceive(self.data)
        return self.last_perception.context

    def close(self) -> None:
        """Free the renderer's GPU resources (the simulator stays usable; it re-creates it)."""
        if self._perceiver is not None:
            self._perceiver.close()
            self._perceiver = None

    # -- one attempt ---------------------------------------------------------------------------
    def attempt(self, action: Action, recorder: Recorder | None = None,
                context: PerceivedContext | None = None) -> AttemptRecord:
        """Run one skewering attempt with ``action`` and classify it from the physics.

        Args:
            action: the strategy.
            recorder: optional recording sink.
            context: the perceived item to plan from (as ``observe_context()`` returned it,
                with the world not advanced since); None: perceive now (camera mode calls
                ``observe_context()``, ground-truth mode ``perceive()``).

        An item the camera does not detect ends the attempt as discarded
        (``planning_failed: not_detected``) before any motion.

        Raises:
            ConfigError: ``context`` given while the item it showed has since been replaced.
        """
        if self._replace_pending:
            if context is not None:
                raise ConfigError("context is stale: the item was replaced after the last "
                                  "attempt; call observe_context() again")
            self._new_item()
        wall0 = time.perf_counter()
        cfg = self.config
        if context is None and cfg.perception.mode == "camera":
            context = self.observe_context()
        m, d = self.model, self.data
        if context is not None and recorder is not None and self.last_perception is not None \
                and self.last_perception.context is context and hasattr(recorder, "log_context"):
            seen = self.last_perception
            recorder.log_context(float(d.time), seen.frame.rgb, context.box_px, context.crop_rgb,
                                 context.crop_depth_m)
        if context is not None and not context.detected:
            return self._discard_undetected(action, context, recorder, wall0)
        steps0 = self._physics_steps
        t0 = float(d.time)
        self.skewer.reset_contacts()
        if context is not None:
            centre, top_z, yaw = context.centre_m, context.top_z_m, context.yaw_rad
        else:
            centre, top_z, yaw = self.perceive()
        plan = plan_skewer(action, centre, top_z, yaw, cfg.primitive)
        planning_error = self._check_reachable(plan)
        primitive = SkewerPrimitive(plan, cfg.primitive)
        # Tare with the arm still and the fork touching nothing (weight compensated per pose).
        self.ft.tare(d, samples=10)
        tool_pos, tool_R = self.ik.tool_pose(self._q_cmd)
        setpoint = CartesianSetpoint(tool_pos, tool_R, cfg.motion)
        dt_ctrl = 1.0 / cfg.control_hz
        n_sub = max(1, int(round(dt_ctrl / m.opt.timestep)))
        ik_misses = 0
        ik_pose: tuple[bytes, bytes] | None = None
        reached = False
        image_every = max(1, int(round(cfg.control_hz / cfg.image_hz)))
        wants_images = recorder is not None and getattr(recorder, "wants_images", True)
        renderer = _WristRenderer(m, self.scene.names.camera) if wants_images else None
        tick = 0
        command = None
        tool_site = m.site(self.scene.names.tool_site).id
        peak_wrench: np.ndarray | None = None
        while True:
            # While a force threshold is watched the machine sees the tick's peak sample.
            wrench = peak_wrench if peak_wrench is not None else self.ft.read(d)
            obs = self.observer.observe(d, wrench, reached, planning_error)
            command = primitive.step(obs)
            if recorder is not None:
                recorder.log_step(d, wrench, command.phase.value)
                if renderer is not None and tick % image_every == 0:
                    rgb, depth = renderer.render(d)
                    recorder.log_images(float(d.time), rgb, depth)
            if command.done:
                break
            if d.time - t0 > cfg.max_sim_s:
                planning_error = planning_error or f"attempt exceeded {cfg.max_sim_s} s"
            at_setpoint = setpoint.advance(command.target_pos_m, command.R_world_tool,
                                           command.speed_m_s, dt_ctrl)
            pose = (setpoint.pos_m.tobytes(), setpoint.R_world_tool.tobytes())
            if pose != ik_pose:  # a still set-point keeps its converged joint targets
                try:
                    result = self.ik.solve(self._q_cmd, setpoint.pos_m, setpoint.R_world_tool,
                                           dt_ctrl)
                except PlanningError as exc:
                    # No QP solution this tick (e.g. the start posture is outside the joint
                    # limits after a violent contact): the arm holds its targets; a few in a
                    # row end the attempt as a planning failure.
                    ik_misses += 1
                    if ik_misses >= IK_FAILURE_TICKS and planning_error is None:
                        planning_error = f"ik_failed: {exc}"
                    ik_pose = None
                    result = None
                bad = result is not None and (result.position_error_m > IK_FAILURE_ERROR_M
                                              or not np.isfinite(result.q_rad).all())
                if result is None:
                    pass
                elif bad:
                    ik_misses += 1
                    if ik_misses >= IK_FAILURE_TICKS and planning_error is None:
                        planning_error = (
                            f"ik_not_converged: {result.position_error_m * 1e3:.1f} mm "
                            f"from the set-point after {ik_misses} ticks")
                else:
                    ik_misses = 0
                if result is not None:
                    ik_pose = pose if result.converged else None
                    self._q_cmd = result.q_rad
                    d.ctrl[self._act] = self._q_cmd
            guard = plan.skewer_force_n if command.phase in GUARDED_PHASES else None
            peak_wrench, tripped = self._advance_physics(n_sub, guard)
            if tripped:
                # Stopped on force: motion resumes from where the tool actually is.
                self._q_cmd = self.arm_qpos().copy()
                setpoint = CartesianSetpoint(d.site_xpos[tool_site].copy(),
                                             setpoint.R_world_tool, cfg.motion)
                ik_pose = None
            tool_err = np.linalg.norm(d.site_xpos[tool_site] - setpoint.pos_m)
            reached = at_setpoint and tool_err < TRACKING_TOLERANCE_M
            tick += 1
        res = command.result
        assert res is not None
        state = primitive.state
        record = AttemptRecord(
            food=self.item.food, action=action.name, action_id=action.action_id, seed=self.seed,
            attempt_index=self.attempts_made, outcome=res.outcome.value, reason=res.reason,
            tines_touched=res.tines_touched, tines_pierced=res.tines_pierced,
            peak_force_n=round(float(res.peak_force_n), 6),
            food_mass_kg=round(self.item.mass_kg, 6),
            hold_force_n=round(float(state.hold_force_mean_n) if state else 0.0, 6),
            sim_time_s=round(float(d.time) - t0, 6),
            wall_time_s=round(time.perf_counter() - wall0, 4),
            physics_steps=self._physics_steps - steps0,
            item_replaced=False,
            item_split=self.skewer.split,
            background=self.background,
        )
        if recorder is not None:
            recorder.log_outcome(float(d.time), record.to_json_dict())
        self.attempts_made += 1
        if res.outcome is Outcome.SUCCESS or self.observer.item_left_plate(d):
            # The fresh item is built when the next attempt starts, so the world can still be
            # inspected as this attempt left it (the item on the fork, or wherever it fell).
            self._replace_pending = True
            record = AttemptRecord(**{**asdict(record), "item_replaced": True})
        return record

    def _discard_undetected(self, action: Action, context: PerceivedContext,
                            recorder: Recorder | None, wall0: float) -> AttemptRecord:
        """The record of an attempt that never started: the camera found no item."""
        box = "no item pixels" if context.box_px == (0, 0, 0, 0) else \
            f"no item depth in box {list(context.box_px)}"
        record = AttemptRecord(
            food=self.item.food, action=action.name, action_id=action.action_id, seed=self.seed,
            attempt_index=self.attempts_made, outcome=Outcome.DISCARDED.value,
            reason=planning_failed_reason(f"not_detected: {box}"), tines_touched=0,
            tines_pierced=0, peak_force_n=0.0, food_mass_kg=round(self.item.mass_kg, 6),
            hold_force_n=0.0, sim_time_s=0.0, wall_time_s=round(time.perf_counter() - wall0, 4),
            physics_steps=0, item_replaced=False, item_split=self.skewer.split,
            background=self.background)
        if recorder is not None:
            recorder.log_outcome(float(self.data.time), record.to_json_dict())
        self.attempts_made += 1
        if self.observer.item_left_plate(self.data):
            self._replace_pending = True
            record = AttemptRecord(**{**asdict(record), "item_replaced": True})
        return record

    def _check_reachable(self, plan: SkewerPlan) -> str | None:
        """IK every key pose of the plan in the order the motion visits them; a miss is a
        planning error up front. Each solve starts from the previous pose's solution (the
        first from home), as the arm will."""
        deep = plan.approach_start_pos_m + plan.max_travel_m * plan.approach_dir
        q = self.scene.home_qpos_rad
        for name, pos in (("above", plan.above_pos_m), ("approach", plan.approach_start_pos_m),
                          ("deepest", deep), ("lift", plan.lift_pos_m)):
            try:
                res = self.ik.solve(q, pos, plan.R_world_tool, REACH_IK_DT_S,
                                    max_iterations=REACH_IK_ITERATIONS)
            except PlanningError as exc:
                return f"unreachable: {name} pose ({exc})"
            if res.position_error_m > REACH_TOLERANCE_M:
                return (f"unreachable: {name} pose {np.round(pos, 3).tolist()} "
                        f"({res.position_error_m * 1e3:.1f} mm off)")
            q = res.q_rad
        return None


class _WristRenderer:
    """Renders the wrist camera's RGB and metric depth (only used when recording)."""

    def __init__(self, model: mujoco.MjModel, camera: str) -> None:
        from biteband_sim.scene.camera import D415_HEIGHT_PX, D415_WIDTH_PX

        self._rgb = mujoco.Renderer(model, D415_HEIGHT_PX, D415_WIDTH_PX)
        self._depth = mujoco.Renderer(model, D415_HEIGHT_PX, D415_WIDTH_PX)
        self._depth.enable_depth_rendering()
        self._camera = camera

    def render(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        self._rgb.update_scene(data, camera=self._camera)
        self._depth.update_scene(data, camera=self._camera)
        return self._rgb.render().copy(), self._depth.render().astype(np.float32)
