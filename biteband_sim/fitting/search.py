"""The search: which parameters are fitted over which ranges, and the Optuna sampler.

``SearchSpace`` names the fitted parameters (a subset of ``runner.physics_params.PARAMETERS``;
the rest stay at their defaults) and each one's range: its physical range, or a narrower one
inside it. Samplers: ``tpe`` (Optuna's TPE, the default) and ``cmaes`` (Optuna's CMA-ES, which
needs the ``cmaes`` package). The sampler is made afresh, seeded from the study seed and the
number of evaluations done, before each new point: its choice is then a function of the
finished evaluations alone, so a resumed study asks for the same points an undisturbed one does.
Optuna is imported only here, and only when a study runs.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.fitting.errors import CalibrationError
from biteband_sim.runner.physics_params import MAX_PARAMETERS, PARAMETERS

SAMPLERS = ("tpe", "cmaes")


@dataclass(frozen=True)
class SearchSpace:
    """The fitted parameters and their ranges.

    Attributes:
        names: the fitted parameters, in ``PARAMETERS`` order.
        ranges: ``(name, low, high)`` per fitted parameter, inside its physical range.
    """

    names: tuple[str, ...]
    ranges: tuple[tuple[str, float, float], ...]

    @classmethod
    def build(cls, names: Sequence[str] | None = None,
              narrowed: dict[str, tuple[float, float]] | None = None) -> SearchSpace:
        """``names`` (default: every parameter) over their physical ranges, ``narrowed``
        where given.

        Raises:
            InvalidChoice: a name that is not a parameter.
            ConfigError: no name, too many, a repeated one, a range outside the physical range
                or empty, a range of a parameter that is not fitted.
        """
        chosen = tuple(PARAMETERS) if names is None else tuple(names)
        for name in (*chosen, *(narrowed or {})):
            if name not in PARAMETERS:
                raise InvalidChoice("physics parameter", name, tuple(PARAMETERS))
        if not chosen or len(set(chosen)) != len(chosen) or len(chosen) > MAX_PARAMETERS:
            raise ConfigError(f"fit 1 to {MAX_PARAMETERS} distinct parameters of "
                              f"{', '.join(PARAMETERS)}, got {', '.join(chosen) or 'none'}")
        narrowed = dict(narrowed or {})
        for name in narrowed:
            if name not in chosen:
                raise ConfigError(f"a range for {name}, which is not fitted (--params "
                                  f"{','.join(chosen)})")
        ordered = tuple(n for n in PARAMETERS if n in chosen)
        return cls(ordered, tuple((n, *_checked_range(n, narrowed.get(n))) for n in ordered))

    def bounds(self, name: str) -> tuple[float, float]:
        return next((lo, hi) for n, lo, hi in self.ranges if n == name)

    def contains_defaults(self) -> bool:
        return all(lo <= PARAMETERS[n].default <= hi for n, lo, hi in self.ranges)

    def suggest(self, trial: Any) -> dict[str, float]:
        """The fitted values an Optuna trial suggests."""
        return {n: float(trial.suggest_float(n, lo, hi, log=PARAMETERS[n].log))
                for n, lo, hi in self.ranges}

    def to_json_dict(self) -> dict[str, object]:
        return {n: [lo, hi] for n, lo, hi in self.ranges}


def _checked_range(name: str, bounds: tuple[float, float] | None) -> tuple[float, float]:
    spec = PARAMETERS[name]
    if bounds is None:
        return spec.low, spec.high
    low, high = (float(b) for b in bounds)
    if not (spec.low <= low < high <= spec.high):
        raise ConfigError(f"range of {name} must satisfy {spec.low:g} <= low < high <= "
                          f"{spec.high:g} ({spec.unit}, its physical range), got {low:g}:{high:g}")
    return low, high


def check_sampler(kind: str) -> str:
    """``kind`` if it is a sampler that can run here.

    Raises:
        InvalidChoice: not one of ``SAMPLERS``.
        CalibrationError: ``cmaes`` without the ``cmaes`` package.
    """
    if kind not in SAMPLERS:
        raise InvalidChoice("sampler", kind, SAMPLERS)
    if kind == "cmaes" and importlib.util.find_spec("cmaes") is None:
        raise CalibrationError("the cmaes sampler needs the cmaes package: pip install cmaes "
                               "(or use --sampler tpe)")
    return kind


def sampler_seed(study_seed: int, evaluations_done: int) -> int:
    """The seed of the sampler that picks evaluation ``evaluations_done``."""
    seq = np.random.SeedSequence(study_seed, spawn_key=(evaluations_done,))
    return int(seq.generate_state(1, dtype=np.uint32)[0])


def import_optuna() -> Any:
    """The ``optuna`` module.

    Raises:
        CalibrationError: Optuna is not installed (the message names the extra).
    """
    try:
        import optuna
    except ImportError:
        raise CalibrationError("biteband calibrate needs Optuna: pip install -e "
                               "'.[calibrate]'") from None
    return optuna


def make_sampler(kind: str, study_seed: int, evaluations_done: int) -> Any:
    """The Optuna sampler for the next point."""
    optuna = import_optuna()

    seed = sampler_seed(study_seed, evaluations_done)
    if check_sampler(kind) == "cmaes":
        return optuna.samplers.CmaEsSampler(seed=seed, warn_independent_sampling=False)
    return optuna.samplers.TPESampler(seed=seed)


__all__ = ["SAMPLERS", "SearchSpace", "check_sampler", "import_optuna", "make_sampler",
           "sampler_seed"]
