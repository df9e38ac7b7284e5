"""Rerun recordings of online attempts, with the learner's view of each strategy alongside.

Each try of a recorded trial becomes ``<learner>_seed<NNN>_try<NNN>_<food>.rrd`` in the record
folder: the attempt as ``biteband attempt --record`` writes it (physics, images, wrench,
phases, outcome) plus, at the moment of the choice, scalar series per strategy::

    learner/cost_estimate/<strategy>   theta_a . phi (predicted loss)
    learner/success_ucb/<strategy>     1 - LinUCB's lower bound on the loss (LinUCB only)
    learner/probability/<strategy>     the exploration distribution
    learner/choice                     text log: the drawn strategy

so a reader can scrub through the files of a trial and watch the learner change its mind.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from biteband_sim.actions import ACTION_NAMES
from biteband_sim.errors import OutputPathError
from biteband_sim.recording.rerun_recorder import SIM_TIMELINE, AttemptRecorder, _strict
from biteband_sim.runner.record_hooks import plate_point_m, recorded_bodies


class LearnerAttemptRecorder(AttemptRecorder):
    """An ``AttemptRecorder`` that also logs the learner's per-strategy estimates."""

    def _extra_blueprint_tabs(self) -> list[rrb.View | rrb.Container]:
        return [rrb.TimeSeriesView(origin="/learner", name="Learner")]

    def log_learner(self, time_s: float, estimates: np.ndarray, bounds: np.ndarray | None,
                    probs: np.ndarray, action: int) -> None:
        self._check_open()
        with _strict():
            # Uses the parent's stream: biteband_sim.recording has no public scalar logger yet.
            self._rec.set_time(SIM_TIMELINE, duration=float(time_s))
            for a, name in enumerate(ACTION_NAMES):
                self._rec.log(f"learner/cost_estimate/{name}", rr.Scalars(float(estimates[a])), strict=True)
                self._rec.log(f"learner/probability/{name}", rr.Scalars(float(probs[a])), strict=True)
                if bounds is not None:
                    self._rec.log(f"learner/success_ucb/{name}", rr.Scalars(1.0 - float(bounds[a])),
                                  strict=True)
            self._rec.log("learner/choice", rr.TextLog(f"chose {ACTION_NAMES[action]} "
                                                       f"(p = {float(probs[action]):.3f})"), strict=True)


class LearnerRecording:
    """The loop's recording hook (``loop.RecorderHook``) for one trial."""

    def __init__(self, folder: str | Path, learner: str, seed_index: int) -> None:
        self.folder = Path(folder)
        if not self.folder.is_dir():
            raise OutputPathError(f"--record-dir {self.folder} does not exist")
        self.learner = learner
        self.seed_index = seed_index
        self._time_s = 0.0

    def open(self, step: int, food: str, sim: Any) -> LearnerAttemptRecorder:
        path = self.folder / f"{self.learner}_seed{self.seed_index:03d}_try{step:03d}_{food}.rrd"
        self._time_s = float(sim.data.time)  # the choice is made at the view pose, now
        return LearnerAttemptRecorder(path, sim.model, recorded_bodies(sim),
                                      camera=sim.scene.names.camera,
                                      look_at_m=plate_point_m(sim))

    def log_learner(self, recorder: LearnerAttemptRecorder, estimates: np.ndarray,
                    bounds: np.ndarray | None, probs: np.ndarray, action: int) -> None:
        recorder.log_learner(self._time_s, estimates, bounds, probs, action)

    def close(self, recorder: LearnerAttemptRecorder, failed: bool) -> None:
        if failed:
            recorder.discard()
        else:
            recorder.close()
