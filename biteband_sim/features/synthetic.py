"""A synthetic logged-attempt data set for tests and benchmarks of the featurizer.

``write_synthetic_dataset`` writes a real ``biteband-attempts`` directory (the format
``biteband_sim.dataset.AttemptDataset`` reads) whose crops are drawn, not rendered: each food
is an ellipse of its own colour and size at a random position and orientation, raised above a
plate plane in the depth channel, on a background of random shade, with pixel noise and a few
invalid (0) depth pixels. Each food has its own success probability per action, so a
featurizer that learns to tell the foods apart from the crop learns their best actions: the
features carry the information a good SPANet carries. Logged actions are uniform
(propensity 1/6), a few attempts are discarded, and with ``all_actions`` every row also
carries the counterfactual loss of all six actions.

Nothing is simulated, so a few thousand attempts take seconds; same seed, same bytes.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

import biteband_sim
from biteband_sim.actions import ACTION_NAMES, N_ACTIONS
from biteband_sim.dataset.chunk_io import write_chunk
from biteband_sim.dataset.layout import ChunkId, row_id
from biteband_sim.dataset.manifest import Manifest, write_manifest
from biteband_sim.dataset.names import BACKGROUNDS, CROP_SIZE_PX
from biteband_sim.errors import ConfigError
from biteband_sim.foods import FOOD_NAMES, get_food
from biteband_sim.primitives.types import Outcome

PLATE_DEPTH_M = 0.335  # camera-to-plate distance [m], as in the simulator's view (model.py)
_DISCARD_PROBABILITY = 0.03
_INVALID_DEPTH_FRACTION = 0.02


@dataclass(frozen=True)
class SyntheticDatasetConfig:
    """What to draw: ``n_per_food`` attempts of every food in ``foods`` (one background each
    attempt, drawn uniformly from ``backgrounds``)."""

    foods: tuple[str, ...] = FOOD_NAMES
    n_per_food: int = 24
    backgrounds: tuple[str, ...] = BACKGROUNDS
    all_actions: bool = False
    seed: int = 0

    def __post_init__(self) -> None:
        for food in self.foods:
            get_food(food)
        if not self.foods:
            raise ConfigError("foods must not be empty")
        for b in self.backgrounds:
            if b not in BACKGROUNDS:
                raise ConfigError(f"unknown background {b!r}; valid: {', '.join(BACKGROUNDS)}")
        if self.n_per_food < 1:
            raise ConfigError(f"n_per_food must be >= 1, got {self.n_per_food}")


def food_success_profile(food: str, seed: int) -> np.ndarray:
    """The synthetic success probability of each action on ``food``, (6,) in [0.05, 0.95]."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(FOOD_NAMES.index(food), 7)))
    return np.clip(rng.beta(0.8, 0.8, size=N_ACTIONS), 0.05, 0.95)


def _food_look(food: str) -> tuple[np.ndarray, float, float]:
    """Colour (3,) uint8-range, semi-axes in px, height [m]: fixed per food."""
    rng = np.random.default_rng(np.random.SeedSequence(0, spawn_key=(FOOD_NAMES.index(food), 3)))
    colour = rng.uniform(30.0, 230.0, size=3)
    major_px = float(rng.uniform(18.0, 50.0))
    height_m = float(rng.uniform(0.008, 0.04))
    return colour, major_px, height_m


def draw_crop(food: str, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """One synthetic crop: rgb (144, 144, 3) uint8, depth_mm (144, 144) uint16 (0 = invalid)."""
    size = CROP_SIZE_PX
    colour, major_px, height_m = _food_look(food)
    yy, xx = np.mgrid[0:size, 0:size].astype(np.float64)
    cx, cy = rng.uniform(0.35 * size, 0.65 * size, size=2)
    angle = rng.uniform(0.0, np.pi)
    a = major_px * rng.uniform(0.85, 1.15)
    b = a * rng.uniform(0.35, 0.9)
    u = (xx - cx) * np.cos(angle) + (yy - cy) * np.sin(angle)
    v = -(xx - cx) * np.sin(angle) + (yy - cy) * np.cos(angle)
    r2 = (u / a) ** 2 + (v / b) ** 2
    inside = r2 <= 1.0
    shade = rng.uniform(150.0, 250.0)
    rgb = np.full((size, size, 3), shade)
    rgb[inside] = colour * rng.uniform(0.85, 1.15)
    rgb += rng.normal(0.0, 8.0, size=rgb.shape)
    depth_m = np.full((size, size), PLATE_DEPTH_M + rng.normal(0.0, 0.01))
    depth_m[inside] -= height_m * np.sqrt(np.clip(1.0 - r2[inside], 0.0, 1.0))
    depth_m += rng.normal(0.0, 0.001, size=depth_m.shape)
    depth_mm = np.rint(depth_m * 1000.0)
    depth_mm[rng.random(depth_mm.shape) < _INVALID_DEPTH_FRACTION] = 0
    return np.clip(rgb, 0, 255).astype(np.uint8), depth_mm.astype(np.uint16)


def _outcome(loss: float) -> str:
    """The table's outcome string of a drawn loss (NaN: discarded)."""
    outcome = Outcome.DISCARDED if np.isnan(loss) else (
        Outcome.SUCCESS if loss == 0.0 else Outcome.FAILURE)
    return outcome.value


def write_synthetic_dataset(root: str | Path, config: SyntheticDatasetConfig) -> Path:
    """Write the data set to ``root`` (created; must not hold another data set's manifest).

    Returns:
        the data set directory.
    """
    out = Path(root)
    out.mkdir(parents=True, exist_ok=True)
    attempt_config: dict[str, Any] = {"synthetic": True, **asdict(config)}
    attempt_config["foods"] = list(config.foods)
    attempt_config["backgrounds"] = list(config.backgrounds)
    manifest = Manifest(seed=config.seed, attempt_config=attempt_config,
                        all_actions=config.all_actions, package_version=biteband_sim.__version__)
    write_manifest(out, manifest)
    size = CROP_SIZE_PX
    for food in config.foods:
        rng = np.random.default_rng(np.random.SeedSequence(config.seed, spawn_key=(FOOD_NAMES.index(food),)))
        profile = food_success_profile(food, config.seed)
        per_bg: dict[str, list[tuple[dict[str, Any], np.ndarray, np.ndarray]]] = {b: [] for b in config.backgrounds}
        for _ in range(config.n_per_food):
            background = config.backgrounds[int(rng.integers(len(config.backgrounds)))]
            rgb, depth_mm = draw_crop(food, rng)
            full = np.where(rng.random(N_ACTIONS) < profile, 0.0, 1.0)
            full[rng.random(N_ACTIONS) < _DISCARD_PROBABILITY] = np.nan
            action = int(rng.integers(N_ACTIONS))
            k = len(per_bg[background])
            loss = float(full[action])
            row: dict[str, Any] = {
                "row_id": row_id(food, background, k), "food": food, "background": background,
                "unit": k, "seed": int(rng.integers(2**32)), "action": ACTION_NAMES[action],
                "action_id": action, "propensity": 1.0 / N_ACTIONS, "loss": loss,
                "outcome": _outcome(loss), "reason": "synthetic", "discarded": bool(np.isnan(loss)),
                "detected": True, "tines_touched": 4, "tines_pierced": 4, "peak_force_n": 0.0,
                "food_mass_kg": 0.01, "sim_time_s": 0.0, "box_px": [0, 0, size, size],
                "centre_m": [0.0, 0.0, 0.0], "top_z_m": 0.0, "yaw_rad": 0.0,
                "wall_time_s": 0.0, "config_hash": manifest.config_hash,
            }
            if config.all_actions:
                row["full_loss"] = [float(v) for v in full]
                row["full_outcome"] = [_outcome(float(v)) for v in full]
                row["full_reason"] = ["synthetic"] * N_ACTIONS
            per_bg[background].append((row, rgb, depth_mm))
        for background, items in per_bg.items():
            if not items:
                continue
            chunk = ChunkId(food, background, 0, len(items))
            write_chunk(out, chunk, [r for r, _, _ in items], np.stack([c for _, c, _ in items]),
                        np.stack([d for _, _, d in items]), config.all_actions)
    return out
