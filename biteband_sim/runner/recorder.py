"""What an attempt needs from a recording sink (``biteband_sim.recording.AttemptRecorder`` is one).

The simulator and its control loop call the three methods below; the optional hooks are looked
up with ``hasattr``, so a recorder implements only what it records.
"""

from __future__ import annotations

from typing import Protocol

import mujoco
import numpy as np


class Recorder(Protocol):
    """What the simulator needs from a recorder (see biteband_sim.recording).

    A recorder with a false ``wants_images`` attribute gets no wrist images (nothing is
    rendered for it), e.g. a monitor that only checks the state at each control tick.
    """

    def log_step(self, data: mujoco.MjData, wrench_tared: np.ndarray, phase: str) -> None: ...

    def log_images(self, time_s: float, rgb: np.ndarray, depth_m: np.ndarray, **kw: object) -> None: ...

    def log_outcome(self, time_s: float, result: dict[str, object]) -> None: ...

    # Optional (looked up with hasattr): log_context(time_s, rgb, box_px, crop_rgb, crop_depth_m),
    # log_plan(time_s, **runner.record_hooks.plan_values(...)) once after planning, and
    # log_tick(time_s, **runner.record_hooks.tick_values(...)) at every control tick.


__all__ = ["Recorder"]
