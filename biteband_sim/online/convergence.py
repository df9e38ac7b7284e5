"""When a learner settles on a food's best set, from its counted attempts.

For one food and one trial, take the counted attempts on that food in order, with their chosen
strategies ``a_1 .. a_n``. The convergence attempt ``k`` is the smallest ``k`` in ``0..n`` such
that every later choice ``a_{k+1} .. a_n`` lies in the food's best set: the attempt after which
100 % of chosen strategies are in the best set. ``k = 0``: every choice was in the set;
``k = n`` with the last choice outside the set: not converged within the horizon. The failures
before convergence are the failures among attempts ``1 .. k`` on that food.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from biteband_sim.online.best_sets import BestSet


@dataclass(frozen=True)
class Convergence:
    """One food's convergence in one trial.

    Attributes:
        food: the food.
        attempts: counted attempts on the food in the trial (n).
        attempt: k, on the food's own attempt count (0..n).
        counted_step: k in the trial's counted-attempt count (1-based global index of the
            food's k-th attempt; 0 when k = 0), where Fig. 6 draws its vertical line.
        failures_before: failures among the food's first k attempts.
        converged: False when the last choice lies outside the best set.
    """

    food: str
    attempts: int
    attempt: int
    counted_step: int
    failures_before: int
    converged: bool


def convergence(food: str, actions: Sequence[int], losses: Sequence[float],
                counted_steps: Sequence[int], best: BestSet) -> Convergence:
    """Convergence of one food from its counted attempts (parallel sequences, in order).

    ``counted_steps`` are the attempts' 0-based indices among all counted attempts of the trial.
    """
    if not len(actions) == len(losses) == len(counted_steps):
        raise ValueError("actions, losses and counted_steps must have the same length")
    n = len(actions)
    k = 0
    for i, a in enumerate(actions):
        if not best.contains(int(a)):
            k = i + 1
    converged = n > 0 and best.contains(int(actions[-1]))
    failures = int(sum(1 for loss in losses[:k] if loss > 0.5))
    step = int(counted_steps[k - 1]) + 1 if k > 0 else 0
    return Convergence(food, n, k, step, failures, bool(converged))


CONVERGENCE_DEFINITION = (
    "per food and trial: the convergence attempt k is the smallest k (0..n, counted attempts on "
    "that food) after which every chosen strategy lies in the food's best set; failures before "
    "convergence = failures among the food's first k attempts; not converged when the last "
    "choice lies outside the best set (then k = n)"
)
