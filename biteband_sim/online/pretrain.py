"""Experiment 2's pretraining: the logged attempts theta is warm-started from (DR estimate).

The rows are the logged data set's attempts on ``pretrain_foods`` (the paper's 16-type set
minus the held-out foods); with ``pretrain_rows`` a subsample of that size is drawn without
replacement from the experiment seed (the same rows for every learner and trial). Every
learner then starts from the same doubly robust fit (``bandit.warm_start``, ``"dr"``): the fit
is made once per process and copied into each trial's policy.
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np

from biteband_sim.bandit import LoggedDataset, Policy, UniformRandom, load_dataset, warm_start
from biteband_sim.bandit.oracle import RegressionOracle
from biteband_sim.online.errors import ExperimentInputError
from biteband_sim.online.seeding import subsample_generator

_CACHE: dict[tuple[object, ...], tuple[RegressionOracle, int]] = {}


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
    """The DR warm-started oracle and the number of rows it saw (cached per process)."""
    key = (str(Path(logged).resolve()), Path(logged).stat().st_mtime_ns, foods, rows, seed, dim, lam)
    if key not in _CACHE:
        data = pretrain_rows(load_logged(logged), foods, rows, seed)
        if data.dim != dim:
            raise ExperimentInputError(
                f"logged data set {logged} has d = {data.dim} features, the checkpoint d = {dim}; "
                "export the data set with the experiment's checkpoint")
        proto = UniformRandom(dim=dim, lam=lam, seed=0)
        warm_start(proto, data, "dr")
        _CACHE.clear()  # one fit per process: each holds K (d x d) matrices
        _CACHE[key] = (proto.oracle, data.n)
    return _CACHE[key]


def install_oracle(policy: Policy, oracle: RegressionOracle) -> None:
    """Give ``policy`` its own copy of a fitted ``oracle`` (same K, d and lambda)."""
    if oracle.config.dim != policy.dim or oracle.config.lam != policy.config.lam or \
            oracle.config.n_actions != policy.n_actions:
        raise ExperimentInputError("the pretrained oracle does not fit the policy (K, d, lambda)")
    policy.oracle = copy.deepcopy(oracle)
