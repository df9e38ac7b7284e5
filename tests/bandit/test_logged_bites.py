import numpy as np
import pytest

from biteband_sim.bandit import DatasetError, LoggedDataset, load_dataset, save_dataset
from biteband_sim.errors import InvalidChoice


def _equal(a, b):
    for f in ("features", "food", "action", "loss", "propensity"):
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f))
    assert a.food_names == b.food_names
    if a.full_loss is None:
        assert b.full_loss is None
    else:
        np.testing.assert_array_equal(a.full_loss, b.full_loss)


@pytest.mark.parametrize("suffix", [".npz", ".parquet"])
def test_round_trip(tmp_path, small_log, suffix):
    if suffix == ".parquet":
        pytest.importorskip("pyarrow")
    ds = small_log.dataset
    full = LoggedDataset(ds.features, ds.food, ds.food_names, ds.action, ds.loss,
                         ds.propensity, np.where(np.eye(6)[ds.action] > 0, ds.loss[:, None], 0.5))
    for data in (ds, full):
        path = tmp_path / f"log{suffix}"
        save_dataset(data, path)
        _equal(data, load_dataset(path))


def test_arrays_are_read_only_copies(small_log):
    with pytest.raises(ValueError):
        small_log.dataset.loss[0] = 3.0


def _kwargs(n=4):
    return dict(features=np.ones((n, 2)), food=np.zeros(n, int), food_names=("apple",),
                action=np.zeros(n, int), loss=np.zeros(n), propensity=np.full(n, 1 / 6))


@pytest.mark.parametrize(
    "change, message",
    [
        (dict(propensity=np.array([0.5, 0.0, 0.5, 0.5])), r"propensity must be in \(0, 1\]"),
        (dict(action=np.array([0, 6, 0, 0])), r"action must be in \[0, 6\)"),
        (dict(food=np.array([0, 1, 0, 0])), "food indices"),
        (dict(loss=np.array([0, np.nan, 0, 0])), "loss must be finite"),
        (dict(features=np.ones((3, 2))), "shape"),
        (dict(full_loss=np.ones((4, 6))), r"full_loss\[i, action\[i\]\] must equal loss\[i\]"),
    ],
)
def test_invalid_fields_are_rejected(change, message):
    with pytest.raises(DatasetError, match=message):
        LoggedDataset(**(_kwargs() | change))


def test_unknown_food_lists_the_valid_ones(small_log):
    with pytest.raises(InvalidChoice, match="valid: apple, banana"):
        small_log.dataset.food_ids(["durian"])


def test_loader_rejects_unknown_suffix_and_version(tmp_path, small_log):
    with pytest.raises(DatasetError, match="valid: .npz, .parquet"):
        save_dataset(small_log.dataset, tmp_path / "x.csv")
    path = tmp_path / "x.npz"
    np.savez(path, format_version=np.array(9), **{k: v for k, v in _kwargs().items() if k != "food_names"})
    with pytest.raises(DatasetError, match="format_version 9 unsupported"):
        load_dataset(path)
    with pytest.raises(DatasetError, match="does not exist"):
        load_dataset(tmp_path / "nope.npz")


@pytest.mark.parametrize("suffix", [".npz", ".parquet"])
def test_haptic_features_round_trip_and_an_older_file_has_none(tmp_path, suffix):
    n = 5
    haptic = np.arange(n * 3, dtype=np.float64).reshape(n, 3)
    haptic[1] = np.nan  # a row logged before the haptic features
    data = LoggedDataset(np.ones((n, 2)), np.zeros(n, dtype=np.int64), ("apple",),
                         np.arange(n) % 6, np.zeros(n), np.full(n, 1 / 6), haptic=haptic)
    save_dataset(data, tmp_path / f"h{suffix}")
    back = load_dataset(tmp_path / f"h{suffix}")
    np.testing.assert_array_equal(back.haptic, haptic)
    assert back.has_haptic and back.subset(np.arange(n) != 1).haptic.shape == (n - 1, 3)
    save_dataset(data.with_features(np.zeros((n, 1))), tmp_path / f"f{suffix}")
    assert load_dataset(tmp_path / f"f{suffix}").haptic is not None
    old = LoggedDataset(data.features, data.food, data.food_names, data.action, data.loss,
                        data.propensity)
    save_dataset(old, tmp_path / f"old{suffix}")
    assert load_dataset(tmp_path / f"old{suffix}").haptic is None and not old.has_haptic
