"""The doubly robust simulated environment (Gordon et al. 2020, Sec. IV-A) for tuning.

It serves contexts of the chosen "unseen" foods, drawn uniformly from their logged items, and
answers an action with a cost from that item's loss vector:

* ``"dr"`` costs: the doubly robust vector (continuous; the paper's tuning costs). A fresh
  context is drawn every round: a continuous cost carries no success signal.
* ``"full"`` costs: the logged counterfactual binary losses (only a simulator can log them).
  Algorithm 1's loop applies: the context is re-drawn only after a success (cost 0), so a
  failed item is retried, as on the robot.

``"auto"`` picks ``"full"`` when the data set carries ``full_loss`` and ``"dr"`` otherwise.
The environment owns its generator, separate from the policy's, so every policy run with the
same environment seed on DR costs sees the same context sequence.

Context order: ``"iid"`` (the tuning environment) draws every new context uniformly with
replacement; ``"passes"`` serves the pool in passes, each a fresh random permutation of all
items, so after ``k`` full passes every item has been served exactly ``k`` times (the bandit
warm start's order, ``warm_start.warm_start_bandit``).
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from biteband_sim.bandit._validate import check_action
from biteband_sim.bandit.doubly_robust import dr_losses
from biteband_sim.bandit.errors import DatasetError
from biteband_sim.bandit.logged_bites import LoggedDataset
from biteband_sim.errors import InvalidChoice

CostSource = Literal["auto", "dr", "full"]
COST_SOURCES: tuple[str, ...] = ("auto", "dr", "full")
ContextOrder = Literal["iid", "passes"]
CONTEXT_ORDERS: tuple[str, ...] = ("iid", "passes")


class BiteEnvironment:
    """Contexts and costs for a pool of items.

    Args:
        features: (m, dim) context features of the pool.
        costs: (m, n_actions) cost of every action on every item.
        binary: whether costs are binary losses (then Algorithm 1's re-draw-on-success rule).
        rng: the environment's generator (context draws only).
        order: ``"iid"`` (uniform draws with replacement) or ``"passes"`` (shuffled passes).

    Raises:
        DatasetError: features and costs disagree in shape.
        InvalidChoice: an unknown ``order``.
    """

    def __init__(
        self,
        features: np.ndarray,
        costs: np.ndarray,
        binary: bool,
        rng: np.random.Generator,
        order: ContextOrder = "iid",
    ) -> None:
        if features.ndim != 2 or costs.shape != (features.shape[0], costs.shape[-1]):
            raise DatasetError(f"features {features.shape} and costs {costs.shape} disagree")
        if order not in CONTEXT_ORDERS:
            raise InvalidChoice("context order", order, CONTEXT_ORDERS)
        self.features = features
        self.costs = costs
        self.binary = binary
        self.rng = rng
        self.order = order
        self._pass: list[int] = []  # items left in the current pass ("passes" order), reversed
        self.context_id = self._draw()

    @property
    def n_contexts(self) -> int:
        return int(self.features.shape[0])

    @property
    def n_actions(self) -> int:
        return int(self.costs.shape[1])

    @property
    def dim(self) -> int:
        return int(self.features.shape[1])

    def context(self) -> np.ndarray:
        """Features of the current item, (dim,) read-only view."""
        view = self.features[self.context_id]
        view.setflags(write=False)
        return view

    def step(self, action: int) -> float:
        """Cost of ``action`` on the current item; then the next item per the re-draw rule.

        Raises:
            InvalidInput: ``action`` outside ``[0, n_actions)``.
        """
        action = check_action(action, self.n_actions)
        cost = float(self.costs[self.context_id, action])
        if not self.binary or cost == 0.0:
            self.context_id = self._draw()
        return cost

    def _draw(self) -> int:
        if self.order == "iid":
            return int(self.rng.integers(self.n_contexts))
        if not self._pass:
            self._pass = [int(i) for i in self.rng.permutation(self.n_contexts)[::-1]]
        return self._pass.pop()


def pool_costs(
    dataset: LoggedDataset, unseen: tuple[str, ...], cost_source: CostSource = "auto"
) -> tuple[np.ndarray, np.ndarray, bool]:
    """``(mask (n,), costs (m, K), binary)`` for the rows of the ``unseen`` foods.

    DR vectors use herding means computed per food, so they only involve the pool's own rows.

    Raises:
        InvalidChoice: an unknown food or cost source.
        DatasetError: ``"full"`` requested on a data set without ``full_loss``.
    """
    if cost_source not in COST_SOURCES:
        raise InvalidChoice("cost source", cost_source, COST_SOURCES)
    mask = dataset.mask_foods(list(unseen))
    if cost_source == "full" and dataset.full_loss is None:
        raise DatasetError("cost source 'full' needs a data set with full_loss")
    use_full = dataset.full_loss is not None and cost_source in ("auto", "full")
    if use_full:
        assert dataset.full_loss is not None
        return mask, np.array(dataset.full_loss[mask]), True
    return mask, dr_losses(dataset)[mask], False


def make_environment(
    dataset: LoggedDataset,
    unseen: tuple[str, ...],
    rng: np.random.Generator,
    cost_source: CostSource = "auto",
) -> BiteEnvironment:
    """The environment over the ``unseen`` foods' items (see ``pool_costs``)."""
    mask, costs, binary = pool_costs(dataset, unseen, cost_source)
    return BiteEnvironment(np.array(dataset.features[mask]), costs, binary, rng)
