"""Herding is biased per context, doubly robust is not (replayed logging draws)."""

from __future__ import annotations

from pathlib import Path

import pytest

from biteband_sim.bandit.errors import DatasetError
from biteband_sim.dataset import AttemptDataset
from biteband_sim.dataset.bias import measure_bias
from biteband_sim.dataset.synthetic import write_synthetic
from biteband_sim.errors import ConfigError


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> dict:
    # backgrounds shift the synthetic success rates: within-food variation herding cannot see
    root = write_synthetic(tmp_path_factory.mktemp("bias") / "ds", foods=("apple", "kiwi"),
                           backgrounds=("isolated", "lettuce"), units_per=90, seed=5,
                           all_actions=True)
    return measure_bias(AttemptDataset.open(root), replicates=300, seed=1)


@pytest.mark.slow
def test_herding_is_biased_per_background_and_dr_is_not(report: dict) -> None:
    herd, dr = report["estimators"]["herding"], report["estimators"]["dr"]
    assert herd["food_background"]["rms_bias"] > 0.08  # the background shifts are 0.3
    assert dr["food_background"]["rms_bias"] < 3 * dr["mc_se"] / (90 / 2) ** 0.5 + 0.01
    assert dr["food_background"]["rms_bias"] < herd["food_background"]["rms_bias"] / 5
    # per single context DR's bias is within its Monte Carlo noise; herding's is not
    assert dr["context"]["rms_bias"] < 1.5 * dr["mc_se"]
    assert herd["context"]["rms_bias"] > 5 * herd["mc_se"]


@pytest.mark.slow
def test_both_are_unbiased_for_a_food_average(report: dict) -> None:
    for e in ("herding", "dr"):
        assert abs(report["estimators"][e]["food_action"]["mean_bias"]) < 0.02


@pytest.mark.slow
def test_the_price_of_dr_is_variance(report: dict) -> None:
    assert report["estimators"]["dr"]["row_rmse"] > report["estimators"]["herding"]["row_rmse"]


def test_without_true_losses_bias_is_refused(tmp_path: Path) -> None:
    root = write_synthetic(tmp_path / "ds", units_per=6, all_actions=False)
    with pytest.raises(DatasetError, match="without --all-actions"):
        measure_bias(AttemptDataset.open(root))


def test_a_negative_seed_is_refused(tmp_path: Path) -> None:
    root = write_synthetic(tmp_path / "ds", units_per=6, all_actions=True)
    with pytest.raises(ConfigError, match="integer >= 0"):
        measure_bias(AttemptDataset.open(root), seed=-1)
