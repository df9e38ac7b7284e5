"""What one attempt's control loop and the recorder hooks use of a world (``Simulator`` is one).

A protocol, so ``runner.control_loop`` and ``runner.record_hooks`` depend on this contract and
not on the simulator module that drives them (no import cycle). The two underscored members are
the servo state the simulator shares with its loop.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    import mujoco
    import numpy as np

    from biteband_sim.control.ik import ArmIK
    from biteband_sim.physics.skewer import SkewerModel
    from biteband_sim.runner.attempt import AttemptConfig
    from biteband_sim.runner.observe import SceneObserver
    from biteband_sim.scene.compose import Scene
    from biteband_sim.scene.ft_sensor import ForceTorqueSensor


class AttemptWorld(Protocol):
    """The world an attempt runs in: model, data, sensors, IK and the arm's servo targets."""

    config: AttemptConfig
    model: mujoco.MjModel
    data: mujoco.MjData
    scene: Scene
    ft: ForceTorqueSensor
    ik: ArmIK
    observer: SceneObserver
    skewer: SkewerModel
    _q_cmd: np.ndarray  # (n_joints,) the servo targets the arm tracks [rad]
    _act: np.ndarray  # (n_joints,) actuator ids of the arm's servos

    def arm_qpos(self) -> np.ndarray:
        """(n_joints,) the arm's joint angles [rad], a view into ``data.qpos``."""
        ...

    def read_wrench(self) -> np.ndarray:
        """(6,) the F/T sensor's tared reading now [N, N m]."""
        ...

    def _advance_physics(self, n_steps: int, guard_force_n: float | None = None
                         ) -> tuple[np.ndarray | None, bool]:
        """Step the physics; with a guard, the tick's peak filtered wrench and whether the
        force threshold tripped."""
        ...


__all__ = ["AttemptWorld"]
