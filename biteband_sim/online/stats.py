"""Statistics over trials: bootstrap intervals of means and two-sample tests (seeded)."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from biteband_sim._lazy import lazy_import

scipy_stats = lazy_import("scipy.stats")

CONFIDENCE = 0.95


def bootstrap_mean_ci(samples: np.ndarray, rng: np.random.Generator, resamples: int,
                      axis: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(mean, low, high)`` along ``axis``: percentile bootstrap 95 % interval of the mean.

    ``samples`` (n, ...) holds one row per trial; with one trial the interval is the mean.

    Raises:
        ValueError: no samples or non-finite values.
    """
    x = np.moveaxis(np.asarray(samples, dtype=np.float64), axis, 0)
    if x.shape[0] == 0 or not np.all(np.isfinite(x)):
        raise ValueError("bootstrap needs at least one finite sample")
    mean = x.mean(axis=0)
    if x.shape[0] == 1:
        return mean, mean.copy(), mean.copy()
    idx = rng.integers(0, x.shape[0], size=(int(resamples), x.shape[0]))
    means = x[idx].mean(axis=1)  # (resamples, ...)
    tail = (1 - CONFIDENCE) / 2 * 100
    low, high = np.percentile(means, [tail, 100 - tail], axis=0)
    return mean, low, high


@dataclass(frozen=True)
class TwoSampleTest:
    """Two-sided tests of ``a`` vs ``b`` (e.g. per-seed cumulative losses of two learners)."""

    a: str
    b: str
    n_a: int
    n_b: int
    mean_a: float
    mean_b: float
    mean_difference: float  # mean_a - mean_b
    permutation_p: float  # two-sided, difference of means, with the +1 correction
    permutation_resamples: int
    mann_whitney_u: float | None
    mann_whitney_p: float | None

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def permutation_p(a: np.ndarray, b: np.ndarray, rng: np.random.Generator, resamples: int) -> float:
    """Two-sided permutation p-value of the difference of means, (1 + hits) / (1 + resamples)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    pooled = np.concatenate([a, b])
    observed = abs(a.mean() - b.mean())
    perms = rng.permuted(np.tile(pooled, (int(resamples), 1)), axis=1)  # (resamples, n)
    diffs = np.abs(perms[:, : a.size].mean(axis=1) - perms[:, a.size:].mean(axis=1))
    hits = int(np.count_nonzero(diffs >= observed - 1e-12))
    return (1 + hits) / (1 + int(resamples))


def compare(name_a: str, a: np.ndarray, name_b: str, b: np.ndarray, rng: np.random.Generator,
            resamples: int) -> TwoSampleTest:
    """Permutation test and Mann-Whitney U (two-sided; None when either side has < 2 values
    or every value is equal)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.size == 0 or b.size == 0:
        raise ValueError("both samples need at least one value")
    u = p_mw = None
    if a.size >= 2 and b.size >= 2 and np.ptp(np.concatenate([a, b])) > 0:
        res = scipy_stats.mannwhitneyu(a, b, alternative="two-sided")
        u, p_mw = float(res.statistic), float(res.pvalue)
    return TwoSampleTest(name_a, name_b, int(a.size), int(b.size), float(a.mean()),
                         float(b.mean()), float(a.mean() - b.mean()),
                         permutation_p(a, b, rng, resamples), int(resamples), u, p_mw)
