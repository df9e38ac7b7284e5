from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from biteband_sim.bandit.errors import DatasetError
from biteband_sim.dataset import AttemptDataset
from biteband_sim.dataset.chunk_io import write_chunk
from biteband_sim.dataset.layout import ChunkId, table_path
from biteband_sim.dataset.manifest import Manifest, write_manifest
from biteband_sim.dataset.units import WorkUnit


def _row(unit: WorkUnit, manifest: Manifest, outcome: str, loss: float) -> dict:
    return {"row_id": unit.row_id, "food": unit.food, "background": unit.background,
            "unit": unit.k, "seed": unit.seed, "action": "TV-0", "action_id": 2,
            "propensity": 1 / 6, "loss": loss, "outcome": outcome, "reason": "held",
            "discarded": outcome == "discarded", "detected": True, "tines_touched": 4,
            "tines_pierced": 3, "peak_force_n": 12.5, "food_mass_kg": 0.01, "sim_time_s": 9.0,
            "box_px": [1, 2, 3, 4], "centre_m": [0.4, 0.0, 0.02], "top_z_m": 0.03,
            "yaw_rad": 0.1, "wall_time_s": 0.5, "config_hash": manifest.config_hash}


def _write(root: Path) -> tuple[list[dict], np.ndarray, np.ndarray]:
    root.mkdir()
    manifest = Manifest(seed=1, attempt_config={"a": 1}, all_actions=False, package_version="x")
    write_manifest(root, manifest)
    rng = np.random.default_rng(0)
    rows, rgbs, depths = [], [], []
    # written in reverse storage order: the reader must sort by food, background, k
    for chunk in (ChunkId("kiwi", "isolated", 0, 3), ChunkId("apple", "wall", 3, 5),
                  ChunkId("apple", "wall", 0, 3)):
        outs = [("success", 0.0), ("failure", 1.0), ("discarded", math.nan)]
        r = [_row(WorkUnit(chunk.food, chunk.background, k, 1), manifest, *outs[k % 3])
             for k in chunk.units]
        rgb = rng.integers(0, 256, (len(r), 144, 144, 3), dtype=np.uint8)
        depth = rng.integers(0, 2000, (len(r), 144, 144), dtype=np.uint16)
        write_chunk(root, chunk, r, rgb, depth, all_actions=False)
        rows += r
        rgbs.append(rgb)
        depths.append(depth)
    return rows, np.concatenate(rgbs), np.concatenate(depths)


def test_round_trip_reads_back_rows_and_crops_identically(tmp_path: Path) -> None:
    rows, rgb, depth = _write(tmp_path / "ds")
    ds = AttemptDataset.open(tmp_path / "ds")
    assert len(ds) == len(rows)
    order = sorted(range(len(rows)), key=lambda i: rows[i]["row_id"])
    assert list(ds.table["food"]) == ["apple"] * 5 + ["kiwi"] * 3
    assert list(ds.table["unit"]) == [0, 1, 2, 3, 4, 0, 1, 2]
    for pos, i in enumerate(order):
        got = ds.table.iloc[pos].to_dict()
        for key, value in rows[i].items():
            if isinstance(value, list):
                assert list(got[key]) == value
            elif isinstance(value, float) and math.isnan(value):
                assert math.isnan(got[key])
            else:
                assert got[key] == value, key
    pick = [7, 0, 3, 3]
    got_rgb, got_depth = ds.crops(pick)
    src = [order[p] for p in pick]
    assert np.array_equal(got_rgb, rgb[src]) and np.array_equal(got_depth, depth[src])
    assert got_rgb.dtype == np.uint8 and got_depth.dtype == np.uint16


def test_to_logged_keeps_non_discarded_rows(tmp_path: Path) -> None:
    _write(tmp_path / "ds")
    ds = AttemptDataset.open(tmp_path / "ds")
    features = np.arange(len(ds) * 2, dtype=float).reshape(-1, 2)
    logged = ds.to_logged(features)
    keep = ds.logged_positions()
    assert logged.n == int((~ds.table["discarded"]).sum()) == keep.size
    assert np.array_equal(logged.features, features[keep])
    assert logged.food_names == ("apple", "kiwi")
    assert set(logged.loss.tolist()) <= {0.0, 1.0} and logged.full_loss is None
    with pytest.raises(DatasetError):
        ds.to_logged(np.zeros((len(ds) + 1, 2)))


def test_to_logged_carries_full_loss(synthetic_dir: Path) -> None:
    ds = AttemptDataset.open(synthetic_dir)
    logged = ds.to_logged(np.zeros((len(ds), 3)))
    keep = ds.logged_positions(with_full_loss=True)
    assert logged.n == keep.size < len(ds)  # some rows have a discarded counterfactual
    assert np.array_equal(logged.full_loss[np.arange(logged.n), logged.action], logged.loss)
    assert ds.to_logged(np.zeros((len(ds), 3)), with_full_loss=False).full_loss is None


@pytest.mark.parametrize("damage", ["no_dir", "no_manifest", "bad_manifest", "bad_parquet",
                                    "bad_crops", "overlap"])
def test_missing_or_corrupt_data_set_is_refused_in_one_line(tmp_path: Path, damage: str) -> None:
    root = tmp_path / "ds"
    _write(root)
    chunk = ChunkId("apple", "wall", 0, 3)
    if damage == "no_dir":
        root = tmp_path / "absent"
    elif damage == "no_manifest":
        (root / "manifest.json").unlink()
    elif damage == "bad_manifest":
        (root / "manifest.json").write_text('{"format": "biteband-attempts", "version": 1}')
    elif damage == "bad_parquet":
        table_path(root, chunk).write_bytes(b"not parquet")
    elif damage == "bad_crops":
        (root / "crops" / f"{chunk.name}.npz").write_bytes(b"garbage")
    elif damage == "overlap":
        src = table_path(root, chunk)
        (src.parent / "apple__wall__000001-000003.parquet").write_bytes(src.read_bytes())
    with pytest.raises(DatasetError) as err:
        ds = AttemptDataset.open(root)
        ds.crops(range(len(ds)))
    assert "\n" not in str(err.value)
