"""The policy base class: validated explore / choose / learn around a regression oracle.

A policy holds three things and nothing else: its frozen config (hyper-parameters), the
oracle (learned state) and its own seeded ``np.random.Generator``. It never sees the
environment; the caller runs the loop (``run.py`` has Algorithm 1).

Contract shared by every policy:

* ``explore(phi)`` returns the action distribution, an (n_actions,) float array summing to 1.
  When the greedy choice is tied (equal scores, e.g. every action at ``theta = 0``), one of
  the tied actions is picked uniformly at random with the policy's own generator and gets
  the greedy mass, as Algorithms 3 and 4 define a single argmin (so LinUCB still returns its
  action with probability 1, and ``1 / prob`` stays the paper's weight). Without a tie,
  ``explore`` uses no randomness.
* ``choose(phi)`` calls ``explore`` and draws ``(action, probs)`` with the same generator
  (one uniform variate per call).
* ``propensities(phi)`` is the probability with which ``choose`` draws each action, the
  random tie-break included: a tie among k greedy actions gives each of them the greedy mass
  over k (1/k for greedy and LinUCB). It is what a log records as the propensity of the
  drawn action; it uses no randomness and changes nothing. ``explore``'s ``probs[action]``
  (1 for greedy and LinUCB) stays the weight ``learn`` is given, as the paper's algorithms
  define it.
* ``learn(phi, action, cost, prob, posthoc=None)`` feeds the oracle; ``prob = probs[action]``
  is the propensity of the drawn action (used as ``1 / prob`` importance weight by the paper's
  policies, checked but unused by those whose reference fits the oracle unweighted).
  ``posthoc`` is the attempt's post hoc context (its haptic features), known only after the
  action: a policy that learns from it (``posthoc.PostHocLinUCB``) uses it, every other one
  ignores it.
* Bad input raises ``ValueError`` (``InvalidInput``) naming the argument and its valid range,
  before anything changes: the policy's state, generator included, is exactly as it was.
"""

from __future__ import annotations

import abc
import dataclasses
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from biteband_sim.bandit._validate import check_action, check_cost, check_phi, check_prob
from biteband_sim.bandit.oracle import OracleConfig, RegressionOracle
from biteband_sim.bandit.policy_file import write_policy_file
from biteband_sim.errors import ConfigError
from biteband_sim.seed import check_seed

# Scores within this relative distance of the minimum count as tied: equal-by-symmetry scores
# can differ in the last bits after different summation orders.
TIE_RTOL = 1e-12

SeedLike = int | np.random.Generator

# kind -> class, filled by Policy.__init_subclass__; persistence.load_policy looks classes up here.
REGISTRY: dict[str, type[Policy]] = {}


def make_generator(seed: SeedLike) -> np.random.Generator:
    """The policy's generator: a fresh PCG64 from an int seed, or the caller's generator."""
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)):
        raise ConfigError(f"seed must be a non-negative int or np.random.Generator, got {seed!r}")
    return np.random.default_rng(check_seed(seed))


def argmin_mask(scores: np.ndarray) -> np.ndarray:
    """Boolean (n,) mask of the actions whose score ties the minimum (see ``TIE_RTOL``)."""
    low = float(np.min(scores))
    return scores <= low + TIE_RTOL * max(1.0, abs(low))


def tie_break_argmin(scores: np.ndarray, rng: np.random.Generator) -> int:
    """Index of the minimum of ``scores`` (n,); a tie is broken uniformly with ``rng``.

    ``rng`` is only drawn from when there is a tie.
    """
    tied = np.flatnonzero(argmin_mask(scores))
    if tied.size == 1:
        return int(tied[0])
    return int(tied[rng.integers(tied.size)])


def tie_shared_probs(scores: np.ndarray) -> np.ndarray:
    """Probability 1/k on each of the k actions tying the minimum of ``scores`` (n,): the
    chance that the uniform tie-break of ``tie_break_argmin`` picks it."""
    mask = argmin_mask(scores)
    return mask / np.count_nonzero(mask)


def greedy_probs(scores: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Probability 1 on the minimising action (ties broken with ``rng``), (n,)."""
    probs = np.zeros(scores.shape[0])
    probs[tie_break_argmin(scores, rng)] = 1.0
    return probs


class Policy(abc.ABC):
    """Base of every policy. Subclasses set ``kind``, ``config_type`` and ``_probs``."""

    kind: ClassVar[str]
    config_type: ClassVar[type[OracleConfig]]
    # Whether ``learn`` weights a sample by 1 / prob (the paper's oracle, Alg. 2) or by 1.
    importance_weighted: ClassVar[bool] = True

    config: OracleConfig
    oracle: RegressionOracle
    rng: np.random.Generator
    rounds: int

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "kind" in cls.__dict__:
            REGISTRY[cls.kind] = cls

    def _setup(self, config: OracleConfig, seed: SeedLike) -> None:
        if not isinstance(config, self.config_type):
            raise ConfigError(
                f"{type(self).__name__} needs a {self.config_type.__name__}, "
                f"got {type(config).__name__}"
            )
        self.config = config
        self.rng = make_generator(seed)
        self.oracle = RegressionOracle(config)
        self.rounds = 0  # learn() calls so far (SquareCB's schedule reads it)

    @classmethod
    def from_config(cls, config: OracleConfig, seed: SeedLike) -> Policy:
        """Build the policy from a ready config (used by ``load`` and the tuning sweep)."""
        policy = cls.__new__(cls)
        policy._setup(config, seed)
        return policy

    # ----------------------------------------------------------------- interface
    @property
    def n_actions(self) -> int:
        return self.config.n_actions

    @property
    def dim(self) -> int:
        return self.config.dim

    @property
    def theta(self) -> np.ndarray:
        """Current estimate, a fresh (n_actions, dim) array; row a predicts action a's cost."""
        return self.oracle.theta

    def explore(self, phi: np.ndarray) -> np.ndarray:
        """Action probabilities for features ``phi`` (dim,), an (n_actions,) array summing to 1.

        Raises:
            InvalidInput: ``phi`` of the wrong shape or with NaN/Inf.
        """
        return self._probs(check_phi(phi, self.dim))

    def propensities(self, phi: np.ndarray) -> np.ndarray:
        """P(``choose(phi)`` draws a) for every action, ties broken at random included,
        an (n_actions,) array summing to 1; no randomness is used.

        Raises:
            InvalidInput: ``phi`` of the wrong shape or with NaN/Inf.
        """
        return self._propensities(check_phi(phi, self.dim))

    def choose(self, phi: np.ndarray) -> tuple[int, np.ndarray]:
        """Draw ``(action, probs)``: ``probs = explore(phi)``, ``action ~ probs``.

        One uniform variate is taken from the policy's generator per call.
        """
        probs = self.explore(phi)
        cdf = np.cumsum(probs)
        u = self.rng.random() * cdf[-1]
        # side="right" never lands on a zero-probability action
        action = int(np.searchsorted(cdf, u, side="right"))
        return min(action, self.n_actions - 1), probs

    def learn(self, phi: np.ndarray, action: int, cost: float, prob: float,
              posthoc: np.ndarray | None = None) -> None:
        """Feed back the observed ``cost`` of ``action`` taken with probability ``prob``.

        Args:
            phi: (dim,) features the action was chosen for.
            action: in ``[0, n_actions)``.
            cost: finite loss (0 success, 1 failure; DR costs may be any real).
            prob: propensity in ``(0, 1]``, ``probs[action]`` from ``explore``/``choose``.
            posthoc: the attempt's post hoc context (H,), or None; ignored here (a policy
                that learns from it overrides ``learn``).

        Raises:
            InvalidInput: any argument outside its range; nothing changes then.
        """
        phi = check_phi(phi, self.dim)
        action = check_action(action, self.n_actions)
        cost = check_cost(cost)
        prob = check_prob(prob)
        weight = 1.0 / prob if self.importance_weighted else 1.0
        self.oracle.models[action].update(phi, cost, weight)
        self.rounds += 1

    def save(self, path: str | Path) -> None:
        """Write hyper-parameters, learned state and generator state atomically to ``path``.

        See ``policy_file.py`` for the format; ``persistence.load_policy`` reads it back.
        Raises ``OutputPathError`` if unwritable.
        """
        write_policy_file(path, self.kind, dataclasses.asdict(self.config), self.rounds,
                          self.rng.bit_generator.state,
                          [model.state() for model in self.oracle.models])

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.config!r}, rounds={self.rounds})"

    # ----------------------------------------------------------------- subclass hook
    @abc.abstractmethod
    def _probs(self, phi: np.ndarray) -> np.ndarray:
        """Probabilities for validated (dim,) float64 features."""

    def _propensities(self, phi: np.ndarray) -> np.ndarray:
        """The draw's marginal probabilities; ``_probs`` itself for a policy whose ``_probs``
        draws nothing (a policy that breaks ties with its generator overrides this)."""
        return self._probs(phi)
