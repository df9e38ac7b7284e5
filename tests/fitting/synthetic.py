"""A synthetic calibration target shared by the fitting tests: known parameters, cheap model."""

from __future__ import annotations

import numpy as np

from biteband_sim.fitting.cells import CellKey, RealCounts
from biteband_sim.fitting.model import SyntheticModel
from biteband_sim.runner.physics_params import PhysicsParams

FOODS = ("apple", "banana", "carrot", "grape", "kale", "melon")
ACTIONS = ("VS-0", "TV-0", "TA-0")
KEYS: tuple[CellKey, ...] = tuple((f, "isolated", a) for f in FOODS for a in ACTIONS)
TRUE = PhysicsParams(aim_error_scale=0.7, grip_scale=1.8)

_rng = np.random.default_rng(7)
_COEF = {key: (_rng.normal(0.0, 1.0), _rng.uniform(1.0, 2.5), -_rng.uniform(1.0, 2.5))
         for key in KEYS}


def probability(params: PhysicsParams, key: CellKey) -> float:
    """A logistic cell: more grip helps, more aim error hurts."""
    a, b, c = _COEF[key]
    z = a + b * np.log(params.grip_scale) + c * np.log(params.aim_error_scale)
    return float(1.0 / (1.0 + np.exp(-z)))


def target(trials: int = 200) -> RealCounts:
    """'Real' counts: the expected successes of ``trials`` at the true parameters."""
    return RealCounts({k: (int(round(trials * probability(TRUE, k))), trials) for k in KEYS})


def model(trials: int = 400, seed: int = 0) -> SyntheticModel:
    return SyntheticModel(probability, trials, seed, name="tests.fitting.synthetic")
