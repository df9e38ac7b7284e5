"""Warm start (the paper's Experiment 2): pretrain a policy's oracle on a logged data set.

Two ways, which differ in what each action's regression sees.

**By bandit feedback** (``warm_start_bandit``; Experiment 2's default): the policy is run in
the doubly robust simulated environment (``environment.BiteEnvironment`` with DR costs) over
the data set's logged contexts, with its own choices and propensities, exactly as Algorithm 1
runs it: each round it explores, draws an action, and learns only that action's DR cost
``l_DR(x_i, a)`` with its own propensity (weight ``1 / p`` for the importance-weighted
policies). Each action's ``A`` and ``b`` then reflect how often the policy tried it, so the
actions it rarely chose keep a wide confidence ``phi^T A_a^{-1} phi``: the mechanism the paper
credits for LinUCB adapting to an unseen food ("LinUCB could capitalize on the uncertainty
introduced by seeing a significantly different context", Sec. V). This is our reading of
"a theta that has already been trained on many previously seen dissimilar food items from the
doubly robust simulated environment" (Sec. IV-B): the environment serves contexts and answers
one action per round. Default rounds: one pass, every logged row served exactly once in a
seeded random order (the data budget of the paper's "trained on all ~8000 attempts"; a second
pass would re-serve the same DR noise, which a policy cannot tell from signal).

**By full feedback** (``warm_start``), two estimates; ``"dr"`` is the default:

* ``"dr"``: full-feedback regression on the doubly robust loss vectors: every logged item
  updates every action ``a`` with cost ``l_DR(x_i, a)`` and weight 1 (the DR vector is already
  an unbiased estimate of the whole loss vector, so no importance weight is applied).
* ``"ips"``: Algorithm 2 applied to the log as it is: item ``i`` updates only its logged action
  with its observed loss and weight ``1 / p_i`` (weight 1 for policies whose oracle is
  unweighted, LinTS and SquareCB).

The batch is added in O(n d^2 + d^3); the policy's round counter and generator are untouched.
Under ``"dr"`` every action gets every row with the same weight, so all actions share one ``A``
and a confidence bonus cannot tell them apart (LinUCB then chooses what greedy chooses).
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from biteband_sim.bandit._validate import require_int
from biteband_sim.bandit.doubly_robust import dr_losses
from biteband_sim.bandit.environment import BiteEnvironment
from biteband_sim.bandit.logged_bites import LoggedDataset
from biteband_sim.bandit.policy import Policy
from biteband_sim.bandit.run import RunResult, run_policy
from biteband_sim.errors import ConfigError, InvalidChoice

WarmStartEstimate = Literal["dr", "ips"]
ESTIMATES: tuple[str, ...] = ("dr", "ips")


def warm_start(policy: Policy, dataset: LoggedDataset, estimate: WarmStartEstimate = "dr") -> None:
    """Add ``dataset`` to ``policy``'s oracle with the chosen estimate (see module docstring).

    Raises:
        InvalidChoice: an unknown ``estimate``.
        ConfigError: the data set's dim or n_actions differs from the policy's.
    """
    if estimate not in ESTIMATES:
        raise InvalidChoice("warm-start estimate", estimate, ESTIMATES)
    _check_fit(policy, dataset)
    X = np.asarray(dataset.features)
    if estimate == "dr":
        L = dr_losses(dataset)  # (n, K)
        ones = np.ones(dataset.n)
        for a in range(policy.n_actions):
            policy.oracle.fit_batch(X, np.full(dataset.n, a), L[:, a], ones)
        return
    weights = 1.0 / dataset.propensity if policy.importance_weighted else np.ones(dataset.n)
    policy.oracle.fit_batch(X, dataset.action, dataset.loss, weights)


def warm_start_bandit(
    policy: Policy, dataset: LoggedDataset, rng: np.random.Generator, rounds: int | None = None
) -> RunResult:
    """Run ``policy`` for ``rounds`` rounds in the DR environment over ``dataset``'s rows.

    Args:
        policy: the learner; its own generator draws its choices (and breaks its ties), its
            oracle learns one action per round, its round counter advances by ``rounds``.
        dataset: the logged rows; their DR loss vectors (herding means per food) are the
            environment's costs.
        rng: the environment's generator (the order the rows are served in).
        rounds: rounds to run (>= 1); None is one pass, ``dataset.n`` rounds. Rows are served
            in passes, each a fresh random permutation (``order="passes"``).

    Returns:
        The run (actions, rows served, DR costs); ``np.bincount(result.actions)`` is how often
        each action was tried.

    Raises:
        ConfigError: ``rounds < 1``, or the data set's dim or n_actions differs from the
            policy's.
    """
    _check_fit(policy, dataset)
    horizon = dataset.n if rounds is None else require_int(rounds, "rounds", 1)
    env = BiteEnvironment(np.array(dataset.features, dtype=np.float64), dr_losses(dataset),
                          binary=False, rng=rng, order="passes")
    return run_policy(policy, env, horizon)


def _check_fit(policy: Policy, dataset: LoggedDataset) -> None:
    if dataset.dim != policy.dim or dataset.n_actions != policy.n_actions:
        raise ConfigError(
            f"data set has dim={dataset.dim}, n_actions={dataset.n_actions}; "
            f"policy has dim={policy.dim}, n_actions={policy.n_actions}"
        )
