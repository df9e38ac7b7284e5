from __future__ import annotations

import numpy as np
import pytest

from biteband_sim.bandit.logged_bites import LoggedDataset, load_dataset
from biteband_sim.features.errors import FeaturizerError
from biteband_sim.features.export import export_features, round_mantissa, save_compact
from biteband_sim.features.featurize import Featurizer
from biteband_sim.features.inputs import depth_mm_to_m


def test_export_writes_a_loadable_logged_dataset(tiny_dataset, checkpoint_path, tmp_path):
    fz = Featurizer.load(checkpoint_path)
    out = tmp_path / "tiny.npz"
    summary = export_features(tiny_dataset, fz, out, progress=False)
    logged = load_dataset(out)
    keep = tiny_dataset.logged_positions(True)
    assert logged.n == keep.size == summary.n_exported
    assert logged.dim == fz.dim
    assert logged.full_loss is not None  # the data set was collected with all actions
    rgb, depth_mm = tiny_dataset.crops(keep[:5])
    expected = fz.featurize_batch(rgb, depth_mm_to_m(depth_mm))
    np.testing.assert_allclose(logged.features[:5], expected, rtol=2e-3, atol=1e-3)  # float16
    reference = tiny_dataset.to_logged(np.zeros((keep.size, 1)))
    np.testing.assert_array_equal(logged.action, reference.action)
    np.testing.assert_array_equal(logged.loss, reference.loss)
    assert logged.food_names == reference.food_names
    assert summary.size_bytes == out.stat().st_size


def test_export_without_full_loss_keeps_every_non_discarded_row(tiny_dataset, checkpoint_path, tmp_path):
    out = tmp_path / "bandit.npz"
    export_features(tiny_dataset, Featurizer.load(checkpoint_path), out, with_full_loss=False, progress=False)
    logged = load_dataset(out)
    assert logged.full_loss is None
    assert logged.n == int((~tiny_dataset.table["discarded"]).sum())


def test_compact_file_is_much_smaller_than_float64(tmp_path):
    rng = np.random.default_rng(0)
    n, d = 400, 256
    x = np.maximum(rng.normal(size=(n, d)), 0.0)
    x[:, : d // 4] = 0.0  # dead units
    log = LoggedDataset(x, rng.integers(0, 2, n), ("apple", "banana"), rng.integers(0, 6, n),
                        rng.integers(0, 2, n).astype(float), np.full(n, 1 / 6))
    size, bits = save_compact(log, tmp_path / "x.npz")
    assert bits == 10 and size < x.nbytes / 5
    back = load_dataset(tmp_path / "x.npz")
    np.testing.assert_allclose(back.features, x, rtol=1e-3, atol=1e-3)


def test_a_size_cap_rounds_mantissas_only_as_far_as_needed(tmp_path):
    rng = np.random.default_rng(1)
    n, d = 300, 128
    x = np.abs(rng.normal(size=(n, d)))
    log = LoggedDataset(x, np.zeros(n, int), ("apple",), rng.integers(0, 6, n), np.zeros(n), np.full(n, 1 / 6))
    full, _ = save_compact(log, tmp_path / "full.npz")
    size, bits = save_compact(log, tmp_path / "capped.npz", max_bytes=int(full * 0.8))
    assert size <= full * 0.8 and bits < 10
    back = load_dataset(tmp_path / "capped.npz")
    np.testing.assert_allclose(back.features, x, rtol=2.0 ** -bits)
    with np.load(tmp_path / "capped.npz") as z:
        assert int(z["feature_mantissa_bits"]) == bits
    with pytest.raises(FeaturizerError, match="limit"):
        save_compact(log, tmp_path / "tiny.npz", max_bytes=1000)
    assert not (tmp_path / "tiny.npz").exists()


def test_round_mantissa_rounds_to_nearest_with_carry_into_the_exponent():
    x = np.array([1.0 + 2.0 ** -10, 1.0 + 3 * 2.0 ** -10, 1.0 + 2.0 ** -9, 1023 / 1024 + 1.0, 0.0], dtype=np.float16)
    expected = np.array([1.0 + 2.0 ** -9, 1.0 + 2.0 ** -8, 1.0 + 2.0 ** -9, 2.0, 0.0], dtype=np.float16)
    np.testing.assert_array_equal(round_mantissa(x, 9), expected)
    y = np.abs(np.random.default_rng(0).normal(size=1000)).astype(np.float16)
    np.testing.assert_allclose(round_mantissa(y, 6).astype(float), y.astype(float), rtol=2.0 ** -7)


def test_compact_refuses_other_suffixes_and_overflowing_features(tmp_path):
    log = LoggedDataset(np.array([[1e6]]), np.array([0]), ("apple",), np.array([0]), np.array([0.0]), np.array([1.0]))
    with pytest.raises(FeaturizerError, match=".npz"):
        save_compact(log, tmp_path / "x.parquet")
    with pytest.raises(FeaturizerError, match="float16"):
        save_compact(log, tmp_path / "x.npz")
