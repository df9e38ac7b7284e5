"""A synthetic logged data set with known true losses, standing in for the simulator's log.

It mimics the structure of the paper's tuning data (Feng et al. 2019, 16 food types, actions
logged uniformly, ``p = 1/6``): each food has a base failure probability per action, and each
item varies around it through two latent item properties (think size and orientation) that
also show in its features. So a per-food average (herding) is biased per item while the
doubly robust estimate is not, and a linear model of the features fits only approximately,
as with real SPANet features.

The base profiles are illustrative, chosen to match the paper's qualitative description
(Sec. IV-A), not measured: banana is pitch-sensitive with TA best by a wide margin; apple is
easy with VS-90 best by a slight margin; grape is hard everywhere; carrot, celery and bell
pepper are roll-sensitive (90 deg best).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biteband_sim.actions import N_ACTIONS
from biteband_sim.bandit._validate import require_int, require_real
from biteband_sim.bandit.logged_bites import LoggedDataset

# Base failure probability per action, in ACTION_NAMES order (VS-0, VS-90, TV-0, TV-90, TA-0,
# TA-90). Illustrative values following the paper's Sec. IV-A description (see module docstring).
FOOD_PROFILES: dict[str, tuple[float, ...]] = {
    "apple": (0.25, 0.10, 0.30, 0.20, 0.35, 0.30),
    "banana": (0.80, 0.80, 0.55, 0.55, 0.15, 0.15),
    "bell_pepper": (0.65, 0.30, 0.65, 0.35, 0.70, 0.50),
    "broccoli": (0.40, 0.40, 0.35, 0.35, 0.50, 0.50),
    "cantaloupe": (0.15, 0.15, 0.25, 0.25, 0.30, 0.30),
    "carrot": (0.80, 0.20, 0.80, 0.25, 0.85, 0.50),
    "cauliflower": (0.45, 0.45, 0.40, 0.40, 0.50, 0.50),
    "celery": (0.70, 0.25, 0.70, 0.30, 0.80, 0.50),
    "cherry_tomato": (0.50, 0.50, 0.40, 0.40, 0.30, 0.30),
    "grape": (0.60, 0.60, 0.65, 0.65, 0.70, 0.70),
    "honeydew": (0.15, 0.15, 0.20, 0.20, 0.30, 0.30),
    "kale": (0.50, 0.50, 0.45, 0.45, 0.60, 0.60),
    "kiwi": (0.35, 0.35, 0.30, 0.30, 0.25, 0.25),
    "lettuce": (0.55, 0.55, 0.50, 0.50, 0.60, 0.60),
    "spinach": (0.55, 0.55, 0.50, 0.50, 0.65, 0.65),
    "strawberry": (0.30, 0.30, 0.40, 0.40, 0.45, 0.45),
}
# Keep true probabilities away from 0 and 1, as no real strategy is certain.
_PROB_FLOOR = 0.02
_PROB_CEIL = 0.98
# Latent item properties that move the loss within a food and also show in the features.
_N_ITEM_LATENTS = 2


@dataclass(frozen=True)
class SyntheticConfig:
    """Shape of the synthetic log.

    Attributes:
        n_per_food: logged attempts per food type (>= 1).
        dim: feature dimension, including the constant-1 last feature (>= 2).
        food_embedding_dim: latent food-identity dimensions behind the features (>= 1); below
            the number of foods, food effects are only approximately linear in the features.
        item_effect: how far the item latents move a failure probability (>= 0).
        feature_noise: std of the isotropic noise added to the features (>= 0).
        full_loss: also log the counterfactual binary loss of every action (a simulator can).
    """

    n_per_food: int = 120
    dim: int = 32
    food_embedding_dim: int = 8
    item_effect: float = 0.15
    feature_noise: float = 0.3
    full_loss: bool = False

    def __post_init__(self) -> None:
        require_int(self.n_per_food, "n_per_food", 1)
        require_int(self.dim, "dim", 2)
        require_int(self.food_embedding_dim, "food_embedding_dim", 1)
        require_real(self.item_effect, "item_effect", low=0.0)
        require_real(self.feature_noise, "feature_noise", low=0.0)


@dataclass(frozen=True, eq=False)
class SyntheticLog:
    """The data set and its ground truth.

    Attributes:
        dataset: the logged data (uniform logging, propensity 1/K).
        expected_loss: (n, K) true failure probability of every action on every item.
    """

    dataset: LoggedDataset
    expected_loss: np.ndarray


def make_synthetic_log(config: SyntheticConfig, rng: np.random.Generator) -> SyntheticLog:
    """Draw a synthetic log; same ``rng`` state, same log, bit for bit."""
    names = tuple(FOOD_PROFILES)
    n_foods = len(names)
    base = np.array([FOOD_PROFILES[f] for f in names])  # (F, K)
    k = N_ACTIONS
    food = np.repeat(np.arange(n_foods), config.n_per_food)  # (n,)
    n = food.shape[0]
    embed = rng.standard_normal((n_foods, config.food_embedding_dim))  # (F, e)
    item = rng.standard_normal((n, _N_ITEM_LATENTS))  # (n, 2)
    # How each latent property moves each action's loss on each food, unit-norm per (food, a).
    sens = rng.standard_normal((n_foods, k, _N_ITEM_LATENTS))
    sens /= np.linalg.norm(sens, axis=2, keepdims=True)
    shift = np.einsum("nl,nkl->nk", item, sens[food])  # (n, K)
    expected = np.clip(base[food] + config.item_effect * shift, _PROB_FLOOR, _PROB_CEIL)
    latent = np.concatenate([embed[food], item], axis=1)  # (n, e + 2)
    mix = rng.standard_normal((latent.shape[1], config.dim - 1)) / np.sqrt(latent.shape[1])
    features = latent @ mix + config.feature_noise * rng.standard_normal((n, config.dim - 1))
    features = np.concatenate([features, np.ones((n, 1))], axis=1)  # featurizer's bias term
    action = rng.integers(0, k, size=n)
    outcomes = (rng.random((n, k)) < expected).astype(np.float64)  # (n, K) binary losses
    loss = outcomes[np.arange(n), action]
    dataset = LoggedDataset(
        features=features,
        food=food,
        food_names=names,
        action=action,
        loss=loss,
        propensity=np.full(n, 1.0 / k),
        full_loss=outcomes if config.full_loss else None,
        source="synthetic",
    )
    expected.setflags(write=False)
    return SyntheticLog(dataset, expected)
