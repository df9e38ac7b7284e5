"""Every seed of an experiment, derived from (experiment seed, learner, seed index).

The SeedSequence tree (spawn keys, never list positions, so a subset of learners or a different
number of workers draws exactly the same numbers)::

    world(food, generation) = SeedSequence(seed, spawn_key=(WORLD, seed_index, food_id, generation))
    policy                  = SeedSequence(seed, spawn_key=(POLICY, learner_id, seed_index))

The world streams (items, poses, lighting, sensor noise: all inside ``Simulator``) do not
depend on the learner: every learner of seed index ``i`` meets the same first items on the same
plates (common random numbers, which sharpens the paired comparisons between learners). They
diverge as soon as the learners' choices do. ``generation`` counts the simulators a food has
had in one trial (a re-placed stuck item starts a new one).
"""

from __future__ import annotations

import numpy as np

from biteband_sim.foods import FOOD_NAMES
from biteband_sim.online.defaults import LEARNERS

_WORLD = 0
_POLICY = 1
_SUBSAMPLE = 2


def _seed_of(seq: np.random.SeedSequence) -> int:
    return int(seq.generate_state(1, dtype=np.uint32)[0])


def world_seed(seed: int, seed_index: int, food: str, generation: int = 0) -> int:
    """The ``Simulator`` seed of ``food``'s ``generation``-th world in trial ``seed_index``."""
    key = (_WORLD, int(seed_index), FOOD_NAMES.index(food), int(generation))
    return _seed_of(np.random.SeedSequence(int(seed), spawn_key=key))


def policy_generator(seed: int, learner: str, seed_index: int) -> np.random.Generator:
    """The policy's own generator for ``learner`` in trial ``seed_index``."""
    key = (_POLICY, LEARNERS.index(learner), int(seed_index))
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=key))


def subsample_generator(seed: int) -> np.random.Generator:
    """The generator of the experiment-wide pretraining subsample (shared by every trial)."""
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(_SUBSAMPLE,)))


def stats_generator(seed: int, purpose: int) -> np.random.Generator:
    """A generator for the summary statistics (bootstrap, permutation tests)."""
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(3, int(purpose))))
