"""Every seed of an experiment, derived from (experiment seed, learner, seed index).

The SeedSequence tree (spawn keys, never list positions, so a subset of learners or a different
number of workers draws exactly the same numbers)::

    world(food, generation) = SeedSequence(seed, spawn_key=(WORLD, seed_index, food_id, generation))
    policy                  = SeedSequence(seed, spawn_key=(POLICY, kind_id, seed_index))
    pretraining rows order  = SeedSequence(seed, spawn_key=(PRETRAIN, 0))
    pretraining policy      = SeedSequence(seed, spawn_key=(PRETRAIN, 1, kind_id))

``kind_id`` is the index of the learner's kind in ``LEARNERS``; a member of LinUCB's alpha sweep
(``linucb_a<alpha>``) is a LinUCB and shares LinUCB's streams (common random numbers across
the alphas; LinUCB only draws to break exact ties).

The world streams (items, poses, lighting, sensor noise: all inside ``Simulator``) do not
depend on the learner: every learner of seed index ``i`` meets the same first items on the same
plates (common random numbers, which sharpens the paired comparisons between learners). They
diverge as soon as the learners' choices do. ``generation`` counts the simulators a food has
had in one trial (a re-placed stuck item starts a new one).

The bandit warm start (Experiment 2) is run once per learner and experiment seed, not per
trial: every trial of a learner starts from the same pretrained state, as every trial starts
from the same full-feedback fit (the paper pretrained one theta). Every learner is served the
pretraining rows in the same order; its choices there flow from its pretraining stream.
"""

from __future__ import annotations

import numpy as np

from biteband_sim.foods import FOOD_NAMES
from biteband_sim.online.defaults import LEARNERS
from biteband_sim.online.learner_names import learner_kind

_WORLD = 0
_POLICY = 1
_SUBSAMPLE = 2
_PRETRAIN = 4  # 3 is the statistics'


def _seed_of(seq: np.random.SeedSequence) -> int:
    return int(seq.generate_state(1, dtype=np.uint32)[0])


def world_seed(seed: int, seed_index: int, food: str, generation: int = 0) -> int:
    """The ``Simulator`` seed of ``food``'s ``generation``-th world in trial ``seed_index``."""
    key = (_WORLD, int(seed_index), FOOD_NAMES.index(food), int(generation))
    return _seed_of(np.random.SeedSequence(int(seed), spawn_key=key))


def policy_generator(seed: int, learner: str, seed_index: int) -> np.random.Generator:
    """The policy's own generator for ``learner`` in trial ``seed_index``."""
    key = (_POLICY, LEARNERS.index(learner_kind(learner)), int(seed_index))
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=key))


def pretrain_generators(seed: int, learner: str) -> tuple[np.random.Generator, np.random.Generator]:
    """``(environment, policy)`` generators of ``learner``'s bandit warm start: the order the
    pretraining rows are served in (the same for every learner) and the learner's own draws."""
    env = np.random.SeedSequence(int(seed), spawn_key=(_PRETRAIN, 0))
    policy = np.random.SeedSequence(int(seed), spawn_key=(_PRETRAIN, 1, LEARNERS.index(learner_kind(learner))))
    return np.random.default_rng(env), np.random.default_rng(policy)


def subsample_generator(seed: int) -> np.random.Generator:
    """The generator of the experiment-wide pretraining subsample (shared by every trial)."""
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(_SUBSAMPLE,)))


def stats_generator(seed: int, purpose: int) -> np.random.Generator:
    """A generator for the summary statistics (bootstrap, permutation tests)."""
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(3, int(purpose))))
