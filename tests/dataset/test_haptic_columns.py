"""The haptic columns: written by this code, absent from older data sets, which still read."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from biteband_sim.dataset import AttemptDataset
from biteband_sim.dataset.columns import BASE_COLUMNS, HAPTIC_COLUMNS, columns
from biteband_sim.dataset.layout import committed_chunks, crops_path, table_path
from biteband_sim.dataset.rows import haptic_values
from biteband_sim.dataset.synthetic import write_synthetic
from biteband_sim.primitives.haptics import HAPTIC_NAMES, N_HAPTIC


def test_there_is_one_haptic_column_per_feature_after_the_base_columns():
    assert HAPTIC_COLUMNS == tuple(f"haptic_{n}" for n in HAPTIC_NAMES)
    assert columns(False) == BASE_COLUMNS + HAPTIC_COLUMNS
    assert columns(True, haptic=False)[-3:] == ("full_loss", "full_outcome", "full_reason")


def test_a_data_set_with_the_columns_has_finite_haptic_features(tmp_path: Path):
    ds = AttemptDataset.open(write_synthetic(tmp_path / "ds", units_per=6))
    assert ds.has_haptic
    assert ds.haptic().shape == (len(ds), N_HAPTIC) and np.isfinite(ds.haptic()).all()
    assert set(HAPTIC_COLUMNS) <= set(ds.table.columns)


@pytest.mark.parametrize("all_actions", [False, True])
def test_an_older_data_set_without_the_columns_still_reads(tmp_path: Path, all_actions: bool):
    root = write_synthetic(tmp_path / "old", units_per=6, haptic=False, all_actions=all_actions)
    import pyarrow.parquet as pq

    chunk = committed_chunks(root)[0]
    assert not set(HAPTIC_COLUMNS) & set(pq.read_table(table_path(root, chunk)).column_names)
    ds = AttemptDataset.open(root)
    assert not ds.has_haptic and np.isnan(ds.haptic()).all()
    assert ds.to_logged(np.zeros((len(ds), 2))).haptic is None
    if all_actions:
        assert ds.full_loss().shape == (len(ds), 6)


def test_a_mixed_data_set_reads_nan_for_the_older_chunks(tmp_path: Path):
    old = write_synthetic(tmp_path / "old", foods=("apple",), units_per=6, haptic=False)
    new = write_synthetic(tmp_path / "new", foods=("banana",), units_per=6)
    for chunk in committed_chunks(new):  # same manifest, so the chunks can move over
        table_path(old, chunk).write_bytes(table_path(new, chunk).read_bytes())
        crops_path(old, chunk).write_bytes(crops_path(new, chunk).read_bytes())
    ds = AttemptDataset.open(old)
    known = np.isfinite(ds.haptic()).all(axis=1)
    assert ds.has_haptic
    assert set(ds.table.loc[known, "food"]) == {"banana"}
    assert set(ds.table.loc[~known, "food"]) == {"apple"}
    logged = ds.to_logged(np.zeros((len(ds), 1)))
    assert logged.haptic is not None and logged.has_haptic


def test_to_logged_carries_the_haptic_features_of_the_kept_rows(tmp_path: Path):
    ds = AttemptDataset.open(write_synthetic(tmp_path / "ds", units_per=12))
    logged = ds.to_logged(np.zeros((len(ds), 1)))
    assert np.array_equal(logged.haptic, ds.haptic()[ds.logged_positions()])


def test_a_record_without_haptic_features_gives_nan_columns():
    assert all(math.isnan(v) for v in haptic_values(SimpleNamespace()).values())
    values = haptic_values(SimpleNamespace(haptic=tuple(range(N_HAPTIC))))
    assert list(values) == list(HAPTIC_COLUMNS) and values[HAPTIC_COLUMNS[1]] == 1.0
    with pytest.raises(ValueError, match=f"must have {N_HAPTIC} values"):
        haptic_values(SimpleNamespace(haptic=(1.0, 2.0)))


@pytest.mark.slow
def test_a_physical_attempt_row_carries_finite_haptic_columns():
    from biteband_sim.dataset.attempts import run_unit
    from biteband_sim.dataset.units import WorkUnit
    from biteband_sim.runner.attempt import AttemptConfig

    unit = WorkUnit("banana", "isolated", 0, 7)  # one food, one action, one attempt
    row = run_unit(unit, AttemptConfig(), "h", all_actions=False).row
    values = np.array([row[c] for c in HAPTIC_COLUMNS])
    assert np.isfinite(values).all()
    if not row["discarded"]:
        assert values[HAPTIC_NAMES.index("peak_force_n")] == pytest.approx(row["peak_force_n"],
                                                                           rel=0.5)
