"""One independent attempt as a pure function of (food, action, seed, trial, background, physics).

Used by the success table and the benchmarks: every trial gets a fresh world whose seed is
derived from the study seed and the trial's coordinates, so results do not depend on the number
of worker processes or the order the trials run in. The background does not enter the seed: the
same trial on another background samples the same item (placed where that background puts it).
Nor do the physics parameters: the same trial at other parameters draws the same item and the
same noise (common random numbers, what a calibration compares its points with).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biteband_sim.actions import ACTIONS
from biteband_sim.foods import FOOD_NAMES
from biteband_sim.runner.physics_params import DEFAULT_PHYSICS, PhysicsParams
from biteband_sim.runner.simulator import AttemptConfig, AttemptRecord, Simulator


@dataclass(frozen=True)
class TrialSpec:
    food: str
    action_id: int
    trial: int
    study_seed: int
    background: str = "isolated"
    physics: PhysicsParams = DEFAULT_PHYSICS  # not in the seed: common random numbers

    @property
    def seed(self) -> int:
        """The trial's world seed, derived from the study seed and the trial's coordinates."""
        seq = np.random.SeedSequence(
            self.study_seed, spawn_key=(FOOD_NAMES.index(self.food), self.action_id, self.trial))
        return int(seq.generate_state(1, dtype=np.uint32)[0])


def run_trial(spec: TrialSpec, config: AttemptConfig | None = None) -> AttemptRecord:
    """Run the trial in a fresh world (the item placed on ``spec.background``), with
    ``config`` or, without one, the default attempt config at ``spec.physics``."""
    config = config or AttemptConfig(physics=spec.physics)
    sim = Simulator(spec.food, spec.seed, config, spec.background)
    return sim.attempt(ACTIONS[spec.action_id])
