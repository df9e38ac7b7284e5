"""The learners of the experiments, built by name with the recorded hyper-parameters: the six
kinds, LinUCB's alpha sweep (``linucb_a<alpha>``, see ``learner_names``) and the opt-in
``posthoc`` (``bandit.PostHocLinUCB`` at LinUCB's alpha, with its haptic model and the default
``bandit.posthoc.DEFAULT_POSTHOC_WEIGHT``)."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from biteband_sim.actions import N_ACTIONS
from biteband_sim.bandit import (EpsilonGreedy, Greedy, HapticModel, LinTS, LinUCB, Policy,
                                 PostHocLinUCB, SquareCB, UniformRandom)
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.online import defaults
from biteband_sim.online.defaults import LEARNERS, OPT_IN_LEARNERS, POSTHOC
from biteband_sim.online.learner_names import SWEEP_PATTERN, canonical_learner, sweep_alpha

LABELS: dict[str, str] = {
    "greedy": "greedy", "epsilon_greedy": "epsilon-greedy", "linucb": "LinUCB",
    "lints": "LinTS", "squarecb": "SquareCB", "uniform": "uniform random",
    POSTHOC: "post hoc LinUCB",
}



def label(name: str) -> str:
    """The learner's name in tables and figures (``LinUCB a=0.1`` for a sweep member)."""
    alpha = sweep_alpha(name)
    return LABELS[name] if alpha is None else f"LinUCB a={alpha:g}"


@dataclass(frozen=True)
class LearnerParams:
    """Hyper-parameters of every learner (defaults: the paper's, see ``defaults``)."""

    lam: float = defaults.LAMBDA
    epsilon: float = defaults.EPSILON
    alpha: float = defaults.ALPHA
    lints_v: float = defaults.LINTS_V
    squarecb_gamma_scale: float = defaults.SQUARECB_GAMMA_SCALE
    squarecb_gamma_exponent: float = defaults.SQUARECB_GAMMA_EXPONENT

    def __post_init__(self) -> None:
        if not self.lam > 0:
            raise ConfigError(f"lambda must be > 0, got {self.lam}")
        if not 0 <= self.epsilon < 1:
            raise ConfigError(f"epsilon must be in [0, 1), got {self.epsilon}")
        if not self.alpha >= 0:
            raise ConfigError(f"alpha must be >= 0, got {self.alpha}")

    def to_dict(self) -> dict[str, Any]:
        return {**asdict(self), "source": defaults.HYPERPARAMETER_SOURCE}


def check_learners(names: tuple[str, ...] | list[str]) -> tuple[str, ...]:
    """Validate learner names; returns them in the canonical order (the kinds in ``LEARNERS``
    order, then ``posthoc``, then the sweep members by alpha), spelled canonically, without
    repeats.

    Raises:
        InvalidChoice: an unknown name (the message lists the valid ones).
        ConfigError: no learner at all.
    """
    given = {canonical_learner(n) for n in names}
    if not given:
        raise ConfigError(f"give at least one learner; valid: "
                          f"{', '.join((*LEARNERS, *OPT_IN_LEARNERS, SWEEP_PATTERN))}")
    named = (*LEARNERS, *OPT_IN_LEARNERS)
    sweep = sorted((n for n in given if n not in named), key=lambda n: sweep_alpha(n) or 0.0)
    return tuple(n for n in named if n in given) + tuple(sweep)


def linucb_alpha(name: str, params: LearnerParams) -> float | None:
    """The confidence width the learner ``name`` runs LinUCB at; None for the other kinds."""
    alpha = sweep_alpha(name)
    if alpha is not None:
        return alpha
    return params.alpha if name == "linucb" else None


def make_policy(name: str, dim: int, params: LearnerParams, rng: np.random.Generator,
                haptic_model: HapticModel | None = None) -> Policy:
    """A fresh policy (theta = 0) called ``name`` over ``dim`` features, drawing from ``rng``;
    ``haptic_model``: the ``posthoc`` learner's (required for it, unused by the others).

    Raises:
        InvalidChoice: an unknown name. ConfigError: ``posthoc`` without a haptic model.
    """
    common = {"n_actions": N_ACTIONS, "dim": int(dim), "lam": params.lam, "seed": rng}
    if name == POSTHOC:
        if haptic_model is None:
            raise ConfigError("the posthoc learner needs a haptic model (trained on a logged "
                              "data set with haptic features)")
        return PostHocLinUCB(**common, alpha=params.alpha, haptic_model=haptic_model)
    if sweep_alpha(name) is not None:
        return LinUCB(**common, alpha=sweep_alpha(name))
    if name == "greedy":
        return Greedy(**common)
    if name == "epsilon_greedy":
        return EpsilonGreedy(**common, epsilon=params.epsilon)
    if name == "linucb":
        return LinUCB(**common, alpha=params.alpha)
    if name == "lints":
        return LinTS(**common, v=params.lints_v)
    if name == "squarecb":
        return SquareCB(**common, gamma_scale=params.squarecb_gamma_scale,
                        gamma_exponent=params.squarecb_gamma_exponent)
    if name == "uniform":
        return UniformRandom(**common)
    raise InvalidChoice("learner", name, (*LEARNERS, *OPT_IN_LEARNERS, SWEEP_PATTERN))


def learner_estimates(policy: Policy, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """The policy's current cost estimates theta_a . phi, (K,), and for LinUCB its lower
    confidence bounds on the cost, (K,) (None for the other learners). No randomness used."""
    x = np.asarray(phi, dtype=np.float64)
    estimates = np.asarray(policy.oracle.predict(x), dtype=np.float64)
    bounds = np.asarray(policy.lower_bounds(x), dtype=np.float64) \
        if isinstance(policy, LinUCB) else None  # PostHocLinUCB is one
    return estimates, bounds
