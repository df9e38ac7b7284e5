"""Running the primitive: the control loop of one attempt.

At the control rate (``AttemptConfig.control_hz``), one tick is: observe (F/T wrench, contacts,
tool pose) -> state machine -> Cartesian set-point -> mink IK -> joint servo targets -> physics
for one control period at 500 Hz, watched by the force guard in the pushing phases. The loop
ends when the state machine says the attempt is done; its last ``Command`` carries the result.
Every tick's observation also goes into the attempt's haptic trace (``haptic``: the F/T
reading, the tool position and the phase the tick ran in, what ``primitives.haptics`` reads).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from biteband_sim.control.cartesian import CartesianSetpoint
from biteband_sim.errors import PlanningError
from biteband_sim.primitives import SkewerPrimitive
from biteband_sim.primitives.haptics import HapticTraceLog
from biteband_sim.primitives.types import Command, Phase, SkewerPlan
from biteband_sim.runner.record_hooks import tick_values
from biteband_sim.runner.wrist_camera import WristRenderer

if TYPE_CHECKING:
    from biteband_sim.runner.recorder import Recorder
    from biteband_sim.runner.world import AttemptWorld

# A set-point counts as reached when the tool is this close to it (servo compliance).
TRACKING_TOLERANCE_M = 0.004
# Phases whose push is stopped at the strategy's force threshold at sensor rate.
GUARDED_PHASES = frozenset({Phase.DESCEND, Phase.SKEWER})
# Ticks in a row the IK may miss its tolerance before the attempt ends as a planning failure.
IK_FAILURE_TICKS = 5
IK_FAILURE_ERROR_M = 0.002


class ControlLoop:
    """One primitive run on a simulator's world, tick by tick, until the state machine is done.

    Constructing it tares the F/T sensor (the arm still, the fork touching nothing) and puts the
    Cartesian set-point at the tool's commanded pose. The loop drives the simulator's servo
    targets (``Simulator._q_cmd`` and the actuators) and steps its physics.

    Args:
        sim: the world (its model, data, sensor, observer, IK and servo targets).
        plan: the planned motion (its force threshold guards the pushing phases).
        primitive: the state machine, fresh.
        planning_error: a planning failure found before motion (the machine ends on it), or None.
        recorder: optional recording sink, called once per tick.
        t0_s: simulated time the attempt started at [s] (for ``max_sim_s``).
    """

    def __init__(self, sim: AttemptWorld, plan: SkewerPlan, primitive: SkewerPrimitive,
                 planning_error: str | None, recorder: Recorder | None, t0_s: float) -> None:
        cfg = sim.config
        m, d = sim.model, sim.data
        self._sim, self._plan, self._primitive, self._recorder = sim, plan, primitive, recorder
        self.planning_error = planning_error
        self._t0_s = t0_s
        # Tare with the arm still and the fork touching nothing (weight compensated per pose).
        sim.ft.tare(d, samples=10)
        tool_pos, tool_R = sim.ik.tool_pose(sim._q_cmd)
        self._setpoint = CartesianSetpoint(tool_pos, tool_R, cfg.motion)
        self._dt_ctrl = 1.0 / cfg.control_hz
        self._n_sub = max(1, int(round(self._dt_ctrl / m.opt.timestep)))
        self._ik_misses = 0
        self._ik_pose: tuple[bytes, bytes] | None = None
        self._reached = False
        self._image_every = max(1, int(round(cfg.control_hz / cfg.image_hz)))
        wants_images = recorder is not None and getattr(recorder, "wants_images", True)
        self._renderer = WristRenderer(m, sim.scene.names.camera) if wants_images else None
        self._tick = 0
        self._tool_site = m.site(sim.scene.names.tool_site).id
        self._peak_wrench: np.ndarray | None = None
        self.haptic = HapticTraceLog(np.asarray(plan.approach_dir, dtype=np.float64))
        self._phase = Phase.MOVE_ABOVE  # the phase the motion before the next tick followed

    def run(self) -> Command:
        """Tick until the state machine is done; returns its last command (with the result)."""
        while True:
            command = self._decide()
            if command.done:
                return command
            self._check_time_limit()
            at_setpoint = self._setpoint.advance(command.target_pos_m, command.R_world_tool,
                                                 command.speed_m_s, self._dt_ctrl)
            self._servo_to_setpoint()
            self._step_physics(command.phase)
            self._track(at_setpoint)
            self._tick += 1

    # -- one tick, in order --------------------------------------------------------------------
    def _decide(self) -> Command:
        """Observe the world and step the state machine; the tick's recorder calls follow."""
        sim, d = self._sim, self._sim.data
        # While a force threshold is watched the machine sees the tick's peak sample.
        wrench = self._peak_wrench if self._peak_wrench is not None else sim.read_wrench()
        obs = sim.observer.observe(d, wrench, self._reached, self.planning_error)
        command = self._primitive.step(obs)
        self.haptic.add(obs, self._phase)
        self._phase = command.phase
        self._log_tick(wrench, command)
        return command

    def _log_tick(self, wrench: np.ndarray, command: Command) -> None:
        """The per-tick recorder calls: the state seen at this tick, and every
        ``image_every``-th tick the wrist images."""
        recorder, d = self._recorder, self._sim.data
        if recorder is None:
            return
        recorder.log_step(d, wrench, command.phase.value)
        if hasattr(recorder, "log_tick"):
            recorder.log_tick(float(d.time), **tick_values(
                self._sim, self._sim._q_cmd, self._setpoint.pos_m, command.target_pos_m))
        if self._renderer is not None and self._tick % self._image_every == 0:
            rgb, depth = self._renderer.render(d)
            recorder.log_images(float(d.time), rgb, depth)

    def _check_time_limit(self) -> None:
        max_sim_s = self._sim.config.max_sim_s
        if self._sim.data.time - self._t0_s > max_sim_s:
            self.planning_error = self.planning_error or f"attempt exceeded {max_sim_s} s"

    def _servo_to_setpoint(self) -> None:
        """IK the set-point into joint servo targets; count the ticks the IK misses."""
        sim, sp = self._sim, self._setpoint
        pose = (sp.pos_m.tobytes(), sp.R_world_tool.tobytes())
        if pose == self._ik_pose:  # a still set-point keeps its converged joint targets
            return
        try:
            result = sim.ik.solve(sim._q_cmd, sp.pos_m, sp.R_world_tool, self._dt_ctrl)
        except PlanningError as exc:
            # No QP solution this tick (e.g. the start posture is outside the joint
            # limits after a violent contact): the arm holds its targets; a few in a
            # row end the attempt as a planning failure.
            self._ik_misses += 1
            if self._ik_misses >= IK_FAILURE_TICKS and self.planning_error is None:
                self.planning_error = f"ik_failed: {exc}"
            self._ik_pose = None
            return
        if result.position_error_m > IK_FAILURE_ERROR_M or not np.isfinite(result.q_rad).all():
            self._ik_misses += 1
            if self._ik_misses >= IK_FAILURE_TICKS and self.planning_error is None:
                self.planning_error = (
                    f"ik_not_converged: {result.position_error_m * 1e3:.1f} mm "
                    f"from the set-point after {self._ik_misses} ticks")
        else:
            self._ik_misses = 0
        self._ik_pose = pose if result.converged else None
        sim._q_cmd = result.q_rad
        sim.data.ctrl[sim._act] = sim._q_cmd

    def _step_physics(self, phase: Phase) -> None:
        """One control period of physics, force-guarded in the pushing phases."""
        sim, d = self._sim, self._sim.data
        guard = self._plan.skewer_force_n if phase in GUARDED_PHASES else None
        self._peak_wrench, tripped = sim._advance_physics(self._n_sub, guard)
        if tripped:
            # Stopped on force: motion resumes from where the tool actually is.
            sim._q_cmd = sim.arm_qpos().copy()
            self._setpoint = CartesianSetpoint(d.site_xpos[self._tool_site].copy(),
                                               self._setpoint.R_world_tool, sim.config.motion)
            self._ik_pose = None

    def _track(self, at_setpoint: bool) -> None:
        """Whether the tool reached the set-point (the machine sees it at the next tick)."""
        d = self._sim.data
        tool_err = np.linalg.norm(d.site_xpos[self._tool_site] - self._setpoint.pos_m)
        self._reached = at_setpoint and tool_err < TRACKING_TOLERANCE_M
