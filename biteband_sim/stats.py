"""The project's statistics, in one place, on ``scipy.stats``: intervals, paired tests, Holm.

* ``bootstrap_mean_ci``: percentile bootstrap 95 % interval of a mean (``scipy.stats.bootstrap``);
  ``fraction_ci`` the same for a share of yes/no outcomes (e.g. seeds that converged).
* ``mean_ci95`` (Student t) and ``normal_ci95`` (normal quantile): closed-form intervals.
* ``paired_compare``: two learners run on the same seeds, compared seed by seed. The primary
  test is the paired permutation test of the mean difference (``scipy.stats.permutation_test``,
  ``permutation_type="samples"``: the sign of each seed's difference is flipped; exact when
  ``2^n <= resamples``); the Wilcoxon signed-rank test (``scipy.stats.wilcoxon``, zero
  differences dropped) is reported beside it.
* ``holm``: Holm's step-down adjustment of a family of p-values (scipy has only
  Benjamini-Hochberg, ``false_discovery_control``).

Every resampling draws from the caller's seeded ``np.random.Generator`` (scipy's ``rng``), so
the same generator state gives the same interval and p-value, bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from biteband_sim._lazy import lazy_import

scipy_stats = lazy_import("scipy.stats")  # ~0.5 s to import; only summaries need it

CONFIDENCE = 0.95
PRIMARY_TEST = "paired permutation test of the mean difference (sign flips per seed, two-sided)"


def _finite(samples: np.ndarray, what: str) -> np.ndarray:
    x = np.asarray(samples, dtype=np.float64)
    if x.size == 0 or not np.all(np.isfinite(x)):
        raise ValueError(f"{what} needs at least one sample, all finite")
    return x


def bootstrap_mean_ci(samples: np.ndarray, rng: np.random.Generator, resamples: int,
                      axis: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(mean, low, high)`` along ``axis``: percentile bootstrap 95 % interval of the mean.

    ``samples`` (n, ...) holds one row per trial; with one trial the interval is the mean.

    Raises:
        ValueError: no samples or non-finite values.
    """
    x = np.moveaxis(_finite(samples, "bootstrap"), axis, 0)
    mean = x.mean(axis=0)
    if x.shape[0] == 1:
        return mean, mean.copy(), mean.copy()
    res = scipy_stats.bootstrap((x,), np.mean, n_resamples=int(resamples), axis=0,
                                vectorized=True, confidence_level=CONFIDENCE,
                                method="percentile", rng=rng)
    low, high = res.confidence_interval
    return mean, np.asarray(low, dtype=np.float64), np.asarray(high, dtype=np.float64)


def fraction_ci(flags: Sequence[bool], rng: np.random.Generator,
                resamples: int) -> tuple[float, float, float]:
    """``(fraction, low, high)``: the share of true ``flags`` (n,) and its percentile
    bootstrap 95 % interval (``[1, 1]`` when every flag is true).

    Raises:
        ValueError: no flags.
    """
    mean, low, high = bootstrap_mean_ci(np.asarray(flags, dtype=np.float64), rng, resamples)
    return float(mean), float(low), float(high)


def mean_ci95(samples: np.ndarray) -> tuple[float, float, float]:
    """``(mean, low, high)``: Student-t 95 % interval of the mean of ``samples`` (n,).

    With one sample the interval collapses to the mean (no spread to estimate).

    Raises:
        ValueError: empty or non-finite samples.
    """
    x = _finite(samples, "mean_ci95").ravel()
    mean = float(x.mean())
    if x.size == 1:
        return mean, mean, mean
    half = float(scipy_stats.t.ppf(0.5 + CONFIDENCE / 2, x.size - 1)) * float(x.std(ddof=1))
    half /= math.sqrt(x.size)
    return mean, mean - half, mean + half


def normal_ci95(samples: np.ndarray) -> tuple[float, float, float]:
    """``(mean, low, high)`` with the normal quantile: for large n (per-item losses of pi*)."""
    x = _finite(samples, "normal_ci95").ravel()
    mean = float(x.mean())
    if x.size == 1:
        return mean, mean, mean
    z = float(scipy_stats.norm.ppf(0.5 + CONFIDENCE / 2))
    half = z * float(x.std(ddof=1)) / math.sqrt(x.size)
    return mean, mean - half, mean + half


def _mean_difference(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
    return np.mean(a - b, axis=axis)


def paired_permutation_p(a: np.ndarray, b: np.ndarray, rng: np.random.Generator,
                         resamples: int) -> float:
    """Two-sided paired permutation p-value of ``mean(a - b)`` (a, b: (n,), paired by index):
    1.0 when every difference is zero, or for a single pair (both of its sign flips are as
    extreme as the observed difference)."""
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    if not np.any(a != b) or len(a) < 2:
        return 1.0
    res = scipy_stats.permutation_test((a, b), _mean_difference, permutation_type="samples",
                                       vectorized=True, n_resamples=int(resamples),
                                       alternative="two-sided", rng=rng)
    return float(min(1.0, res.pvalue))


def wilcoxon(a: np.ndarray, b: np.ndarray) -> tuple[float | None, float | None]:
    """``(statistic, p)`` of the two-sided Wilcoxon signed-rank test of ``a - b`` (zero
    differences dropped); ``(None, None)`` when fewer than two differences are non-zero."""
    d = np.asarray(a, np.float64) - np.asarray(b, np.float64)
    if np.count_nonzero(d) < 2:
        return None, None
    res = scipy_stats.wilcoxon(d, alternative="two-sided")
    return float(res.statistic), float(res.pvalue)


def holm(p_values: Sequence[float | None]) -> list[float | None]:
    """Holm's step-down adjusted p-values, in the order given; ``None`` (no test) stays
    ``None`` and is not counted in the family.

    The i-th smallest of m p-values becomes ``max_{j <= i} min(1, (m - j + 1) p_(j))``.
    """
    idx = [i for i, p in enumerate(p_values) if p is not None]
    order = sorted(idx, key=lambda i: float(p_values[i]))  # type: ignore[arg-type]
    out: list[float | None] = [None] * len(p_values)
    running, m = 0.0, len(order)
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * float(p_values[i])))  # type: ignore[arg-type]
        out[i] = running
    return out


@dataclass(frozen=True)
class PairedTest:
    """Two-sided paired tests of ``a`` vs ``b`` over the seeds both completed.

    ``mean_difference`` is mean(a - b) over the pairs; the ``*_holm`` fields are filled by
    ``with_holm`` once the whole family of pairs is known.
    """

    a: str
    b: str
    seeds: tuple[int, ...]  # the seed indices paired, in order
    mean_a: float
    mean_b: float
    mean_difference: float
    permutation_p: float
    permutation_resamples: int
    wilcoxon_statistic: float | None
    wilcoxon_p: float | None
    permutation_p_holm: float | None = None
    wilcoxon_p_holm: float | None = None

    @property
    def n_pairs(self) -> int:
        return len(self.seeds)

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["seeds"] = list(self.seeds)
        d["n_pairs"] = self.n_pairs
        return d


def paired_compare(name_a: str, a: dict[int, float], name_b: str, b: dict[int, float],
                   rng: np.random.Generator, resamples: int) -> PairedTest | None:
    """Paired tests of two learners' per-seed values (seed index -> value); ``None`` when
    they share no seed. Seeds missing on either side (incomplete trials) are left out."""
    seeds = tuple(sorted(set(a) & set(b)))
    if not seeds:
        return None
    x = np.array([a[s] for s in seeds], np.float64)
    y = np.array([b[s] for s in seeds], np.float64)
    w_stat, w_p = wilcoxon(x, y)
    return PairedTest(name_a, name_b, seeds, float(x.mean()), float(y.mean()),
                      float(np.mean(x - y)), paired_permutation_p(x, y, rng, resamples),
                      int(resamples), w_stat, w_p)


def with_holm(tests: Sequence[PairedTest]) -> list[PairedTest]:
    """``tests`` with Holm-adjusted p-values, the family being all of ``tests`` (each test's
    permutation and Wilcoxon p-values adjusted separately)."""
    perm = holm([t.permutation_p for t in tests])
    wil = holm([t.wilcoxon_p for t in tests])
    return [PairedTest(**{**asdict(t), "seeds": t.seeds, "permutation_p_holm": p,
                          "wilcoxon_p_holm": w}) for t, p, w in zip(tests, perm, wil)]
