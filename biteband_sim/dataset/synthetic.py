"""A fabricated data set in the real on-disk format, for testing consumers without physics.

``write_synthetic(root, ...)`` writes, in seconds, a directory that ``AttemptDataset.open``
reads exactly like a collected one: crops are a food-coloured disc on a plate-grey background
(disc radius and depth vary per row), outcomes are Bernoulli draws from a seeded per
(food, action) success table shifted per background, about 3 % of rows are discarded. Nothing
in it is simulated: the haptic columns are noisy functions of the food's success table (so a
haptic model can learn from them; ``haptic=False`` writes the format before them). Its manifest
says so (``attempt_config = {"synthetic": ...}``), so
``collect`` refuses to append real attempts to it. Use it to test a featurizer or a reader,
never to report results.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from biteband_sim import __version__
from biteband_sim.actions import ACTIONS
from biteband_sim.dataset.chunk_io import write_chunk
from biteband_sim.dataset.columns import HAPTIC_COLUMNS
from biteband_sim.dataset.layout import ChunkId, committed_chunks
from biteband_sim.dataset.manifest import Manifest, write_manifest
from biteband_sim.dataset.names import BACKGROUNDS, CROP_SIZE_PX, N_ACTIONS
from biteband_sim.dataset.rows import depth_to_mm, make_row
from biteband_sim.dataset.units import WorkUnit
from biteband_sim.errors import ConfigError
from biteband_sim.foods import FOOD_NAMES
from biteband_sim.primitives.haptics import N_HAPTIC
from biteband_sim.primitives.types import Outcome

_PLATE_RGB = np.array([200, 200, 195], dtype=np.float64)
_PLATE_DEPTH_M = 0.30
_DISCARD_RATE = 0.03
_BACKGROUND_SHIFT = {"isolated": 0.0, "wall": -0.15, "lettuce": -0.3}


def _food_colour(food_index: int) -> np.ndarray:
    rng = np.random.default_rng(np.random.SeedSequence(0, spawn_key=(food_index,)))
    return rng.uniform(20, 255, 3)


def _crop(food_index: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    size = CROP_SIZE_PX
    yy, xx = np.mgrid[0:size, 0:size] - (size - 1) / 2.0
    radius = rng.uniform(0.2, 0.4) * size
    disc = (xx**2 + yy**2) <= radius**2
    rgb = np.where(disc[..., None], _food_colour(food_index), _PLATE_RGB)
    rgb = np.clip(rgb + rng.normal(0.0, 4.0, rgb.shape), 0, 255).astype(np.uint8)
    height_m = rng.uniform(0.01, 0.03)
    depth = np.where(disc, _PLATE_DEPTH_M - height_m, _PLATE_DEPTH_M).astype(np.float32)
    return rgb, depth


def _haptic(p_success: np.ndarray, unit_seed: int) -> tuple[float, ...]:
    """Fabricated haptic features: the food's success rates (6,) tiled to N_HAPTIC, plus
    noise from a stream of its own (the other draws of a unit stay as they were)."""
    rng = np.random.default_rng(np.random.SeedSequence(unit_seed, spawn_key=(7,)))
    values = np.resize(p_success, N_HAPTIC) * 10.0 + rng.normal(0.0, 0.5, N_HAPTIC)
    return tuple(float(v) for v in values)


def write_synthetic(root: str | Path, foods: Sequence[str] = FOOD_NAMES[:3],
                    backgrounds: Sequence[str] = ("isolated",), units_per: int = 12,
                    seed: int = 0, all_actions: bool = False, chunk_units: int = 30,
                    haptic: bool = True) -> Path:
    """Write a synthetic data set of ``units_per`` rows per (food, background) into ``root``;
    ``haptic=False``: without the haptic columns (a data set of the format before them).

    Raises:
        ConfigError: ``root`` exists and is not empty, or ``units_per`` < 1.
    """
    out = Path(root)
    if units_per < 1:
        raise ConfigError(f"units_per must be >= 1, got {units_per}")
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise ConfigError(f"{out} exists and is not an empty directory")
    out.mkdir(parents=True, exist_ok=True)
    manifest = Manifest(seed=seed, attempt_config={"synthetic": {"seed": seed}},
                        all_actions=all_actions, package_version=__version__)
    write_manifest(out, manifest)
    table_rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(999,)))
    p_success = table_rng.uniform(0.05, 0.95, (len(FOOD_NAMES), N_ACTIONS))
    for food in foods:
        fi = FOOD_NAMES.index(food)
        for background in backgrounds:
            for k0 in range(0, units_per, chunk_units):
                chunk = ChunkId(food, background, k0, min(units_per, k0 + chunk_units))
                rows, rgbs, depths = [], [], []
                for k in chunk.units:
                    unit = WorkUnit(food, background, k, seed)
                    rng = np.random.default_rng(unit.seed)
                    rgb, depth = _crop(fi, rng)
                    p = np.clip(p_success[fi] + _BACKGROUND_SHIFT[background], 0.0, 1.0)
                    success = rng.random(N_ACTIONS) < p
                    discarded = rng.random(N_ACTIONS) < _DISCARD_RATE
                    records = [SimpleNamespace(
                        action=a.name, action_id=a.action_id,
                        outcome=Outcome.DISCARDED if discarded[a.action_id] else
                        (Outcome.SUCCESS if success[a.action_id] else Outcome.FAILURE),
                        reason="synthetic", tines_touched=4, tines_pierced=4,
                        peak_force_n=10.0, food_mass_kg=0.01, sim_time_s=0.0,
                        haptic=_haptic(p, unit.seed)) for a in ACTIONS]
                    ctx = SimpleNamespace(detected=True, box_px=(248, 108, 392, 252),
                                          centre_m=np.zeros(3), top_z_m=0.02, yaw_rad=0.0)
                    row = make_row(unit, ctx, records[unit.action_id], 0.0,
                                   manifest.config_hash, records if all_actions else None)
                    rows.append(row if haptic else _without_haptic(row))
                    rgbs.append(rgb)
                    depths.append(depth_to_mm(depth))
                write_chunk(out, chunk, rows, np.stack(rgbs), np.stack(depths), all_actions,
                            haptic)
    assert committed_chunks(out)
    return out


def _without_haptic(row: dict[str, object]) -> dict[str, object]:
    return {k: v for k, v in row.items() if k not in HAPTIC_COLUMNS}


__all__ = ["write_synthetic"]
