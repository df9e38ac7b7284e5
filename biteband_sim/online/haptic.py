"""The ``posthoc`` learner's haptic model, trained on the experiment's logged data set.

Training rows: the logged attempts of the pretraining foods (Experiment 2: the paper's 16 types
minus the held-out foods), or, without pretraining (Experiment 1 with ``logged`` given), of
every logged food outside the schedule; so the model never saw the food it is tested on. The
fit (``bandit.fit_haptic_model``, default ``HapticModelConfig``) is cached per process.

A logged data set exported from an attempt data set collected before the haptic columns (the
shipped ones have them since the generation of 21 Dec 2026) has no haptic features: the
learner is refused in one line.
"""

from __future__ import annotations

from pathlib import Path

from biteband_sim.bandit import DatasetError, HapticModel, fit_haptic_model
from biteband_sim.online.config import ExperimentConfig
from biteband_sim.online.errors import ExperimentInputError

_CACHE: dict[tuple[object, ...], HapticModel] = {}


def training_foods(config: ExperimentConfig, logged_foods: tuple[str, ...]) -> tuple[str, ...]:
    """The foods whose logged rows train the haptic model (see the module docstring)."""
    if config.pretrain_foods:
        return tuple(f for f in config.pretrain_foods if f in logged_foods)
    return tuple(f for f in logged_foods if f not in config.foods)


def haptic_model(config: ExperimentConfig) -> HapticModel:
    """The haptic model of ``config``'s ``posthoc`` learner (cached per process).

    Raises:
        ExperimentInputError: no logged data set, none of the training foods in it, or a
            data set without haptic features ("re-collect with this code").
    """
    from biteband_sim.online.pretrain import load_logged

    if config.logged is None:
        raise ExperimentInputError("the posthoc learner needs a logged data set with haptic "
                                   "features (--logged PATH)")
    path = Path(config.logged)
    key = (str(path.resolve()), path.stat().st_mtime_ns if path.is_file() else None,
           config.pretrain_foods, config.foods)
    if key not in _CACHE:
        data = load_logged(config.logged)
        foods = training_foods(config, data.food_names)
        if not foods:
            raise ExperimentInputError(f"logged data set {config.logged} has no food to train "
                                       f"the haptic model on outside {', '.join(config.foods)}")
        try:
            model = fit_haptic_model(data.subset(data.mask_foods(foods)))
        except DatasetError as exc:
            raise ExperimentInputError(str(exc)) from None
        _CACHE.clear()
        _CACHE[key] = model
    return _CACHE[key]


__all__ = ["haptic_model", "training_foods"]
