"""Experiment 2's pretraining: the logged attempts theta is warm-started from.

The rows are the logged data set's attempts on ``pretrain_foods`` (the paper's 16-type set
minus the held-out foods); with ``pretrain_rows`` a subsample of that size is drawn without
replacement from the experiment seed (the same rows for every learner and trial). Two modes
(``ExperimentConfig.warm_start``):

* ``"bandit"`` (the default): each learner is run in the doubly robust environment over those
  rows (``bandit.warm_start_bandit``: one pass in a seeded random order unless
  ``pretrain_rounds`` says otherwise), with its own choices and propensities, so each action's
  ``A`` and ``b`` reflect how often that learner tried it. The run is made once per learner
  and experiment seed (``seeding.pretrain_generators``) and copied into each of its trials.
* ``"full"``: every learner starts from the same doubly robust full-feedback fit
  (``bandit.warm_start``, ``"dr"``), made once and copied into each trial's policy.

Either fit is cached per process (one at a time: each holds K (d x d) matrices) and, given a
``store`` path, kept in that file (``tagged_pickle``, tagged with the fit's inputs): the experiment makes
each fit once, in parallel, before its trials (``experiment.py``), and every trial on the
machine loads it instead of making it again; a missing or foreign file is made afresh, with the
same result. Only the oracle is copied: a trial's policy keeps its own generator and starts its round counter at 0
in both modes (so SquareCB's schedule starts afresh on the unseen food either way).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from biteband_sim.bandit import (LoggedDataset, Policy, UniformRandom, load_dataset, warm_start,
                                 warm_start_bandit)
from biteband_sim.bandit.oracle import RegressionOracle
from biteband_sim.online.errors import ExperimentInputError
from biteband_sim.online.learners import LearnerParams, make_policy
from biteband_sim.online.seeding import pretrain_generators, subsample_generator
from biteband_sim.tagged_pickle import read_tagged, write_tagged


@dataclass(frozen=True, eq=False)
class Pretraining:
    """A pretrained oracle and what went into it.

    Attributes:
        oracle: the fitted oracle (copy it with ``install_oracle``).
        rows: logged rows it was pretrained on.
        rounds: rounds of the bandit warm start (0 for the full-feedback one).
        action_counts: (K,) how often each action was tried (bandit) or fitted (full: rows each).
    """

    oracle: RegressionOracle
    rows: int
    rounds: int
    action_counts: tuple[int, ...]


_CACHE: dict[tuple[object, ...], Pretraining] = {}
STORE_FORMAT = "biteband-pretraining"


def pretrain_rows(dataset: LoggedDataset, foods: tuple[str, ...], rows: int | None,
                  seed: int) -> LoggedDataset:
    """The logged rows of ``foods``, subsampled to ``rows`` from the experiment seed.

    Raises:
        ExperimentInputError: none of ``foods`` is in the data set, or fewer rows than asked.
    """
    present = [f for f in foods if f in dataset.food_names]
    if not present:
        raise ExperimentInputError(
            f"logged data set {dataset.source} has none of the pretraining foods "
            f"{', '.join(foods)}; it has {', '.join(dataset.food_names)}")
    subset = dataset.subset(dataset.mask_foods(present))
    if rows is None or rows == subset.n:
        return subset
    if rows > subset.n:
        raise ExperimentInputError(
            f"{rows} pretraining rows asked for, but {dataset.source} holds only {subset.n} "
            f"attempts of {', '.join(present)}")
    pick = np.sort(subsample_generator(seed).choice(subset.n, size=rows, replace=False))
    mask = np.zeros(subset.n, dtype=bool)
    mask[pick] = True
    return subset.subset(mask)


def load_logged(path: str | Path) -> LoggedDataset:
    if not Path(path).is_file():
        raise ExperimentInputError(f"logged data set {path} does not exist (export it with biteband export-features)")
    return load_dataset(path)


def pretrained_oracle(logged: str, foods: tuple[str, ...], rows: int | None, seed: int,
                      dim: int, lam: float) -> tuple[RegressionOracle, int]:
    """The full-feedback (DR) warm-started oracle and the number of rows it saw (cached per
    process); ``pretrain(..., "full", ...)`` without the bookkeeping."""
    fit = pretrain(logged, foods, rows, seed, dim, "uniform", LearnerParams(lam=lam), "full")
    return fit.oracle, fit.rows


def pretrain(logged: str, foods: tuple[str, ...], rows: int | None, seed: int, dim: int,
             learner: str, params: LearnerParams, mode: str,
             rounds: int | None = None, store: str | Path | None = None) -> Pretraining:
    """``learner``'s pretrained oracle under warm start ``mode`` (cached per process, and in
    ``store`` when given: read from it if it holds this fit, else made and written there).

    ``"full"`` fits are shared by every learner (only lambda matters); ``"bandit"`` runs are
    the learner's own, drawn from ``seeding.pretrain_generators(seed, learner)``.

    Raises:
        ExperimentInputError: a missing data set, too few rows, or features of another d.
    """
    path = Path(logged)
    who = (learner, params) if mode == "bandit" else ()
    key = (str(path.resolve()), path.stat().st_mtime_ns if path.is_file() else None, foods,
           rows, seed, dim, params.lam, mode, rounds, who)
    if key in _CACHE:
        return _CACHE[key]
    fit = None if store is None else read_tagged(store, STORE_FORMAT, key, Pretraining)
    if fit is None:
        data = pretrain_rows(load_logged(logged), foods, rows, seed)
        if data.dim != dim:
            raise ExperimentInputError(
                f"logged data set {logged} has d = {data.dim} features, the checkpoint d = {dim}; "
                "export the data set with the experiment's checkpoint")
        fit = _bandit_fit(data, seed, learner, params, rounds) if mode == "bandit" \
            else _full_fit(data, params.lam)
        if store is not None:
            write_tagged(store, STORE_FORMAT, key, fit)
    _CACHE.clear()  # one fit per process: each holds K (d x d) matrices
    _CACHE[key] = fit
    return fit


def store_name(learner: str, mode: str) -> str:
    """The file name of a stored fit: the learner's own (bandit) or the shared one (full)."""
    return f"{learner if mode == 'bandit' else 'full'}.pkl"


def _full_fit(data: LoggedDataset, lam: float) -> Pretraining:
    proto = UniformRandom(dim=data.dim, lam=lam, seed=0)
    warm_start(proto, data, "dr")
    return Pretraining(proto.oracle, data.n, 0, tuple([data.n] * proto.n_actions))


def _bandit_fit(data: LoggedDataset, seed: int, learner: str, params: LearnerParams,
                rounds: int | None) -> Pretraining:
    env_rng, policy_rng = pretrain_generators(seed, learner)
    policy = make_policy(learner, data.dim, params, policy_rng)
    result = warm_start_bandit(policy, data, env_rng, rounds)
    counts = np.bincount(result.actions, minlength=policy.n_actions)
    return Pretraining(policy.oracle, data.n, int(result.actions.size), tuple(int(c) for c in counts))


def install_oracle(policy: Policy, oracle: RegressionOracle) -> None:
    """Give ``policy`` its own copy of a fitted ``oracle`` (same K, d and lambda)."""
    if oracle.config.dim != policy.dim or oracle.config.lam != policy.config.lam or \
            oracle.config.n_actions != policy.n_actions:
        raise ExperimentInputError("the pretrained oracle does not fit the policy (K, d, lambda)")
    policy.oracle = copy.deepcopy(oracle)
