"""How biased herding imputation is, and that doubly robust is not, against the true losses.

An ``--all-actions`` data set holds, per logged context, the true loss of all six actions
(``full_loss``), which no real robot can observe. From the logged part alone (one action per
context, propensity 1/6) the bandit's estimators impute the whole loss vector:

- herding (``bandit.doubly_robust.herding_losses``): the food's mean logged loss per action;
- doubly robust (``dr_losses``): herding corrected by the observed loss over its propensity.

Bias is an expectation over the logging draw, and the true losses let us replay that draw:
each replicate draws every context's logged action again uniformly (seeded), takes its loss
from ``full_loss``, and recomputes both estimates. Averaged over R replicates, ``est - truth``
per context and action is the estimator's conditional bias at that context (up to a Monte
Carlo error we report, ``mc_se``). Summaries:

- ``context``: over all (context, action) entries, the mean, mean absolute and RMS bias. Herding
  imputes the food's mean for every item, so it is off wherever an item differs from its food's
  average (background, size, pose); DR's expectation is each context's own loss: ~0.
- ``food_background`` / ``food_action``: the bias averaged within (food, background, action) /
  (food, action) first. Under uniform logging herding's food mean is unbiased for the food's
  average, so at ``food_action`` both are ~0; per background herding's bias remains.
- ``row_rmse``: the error of single entries, averaged over replicates: DR's price in variance.

``logged`` gives the same errors for the one draw that was actually logged.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from biteband_sim.bandit.errors import DatasetError
from biteband_sim.dataset.names import N_ACTIONS
from biteband_sim.dataset.reader import AttemptDataset
from biteband_sim.errors import ConfigError
from biteband_sim.seed import check_seed

ESTIMATORS = ("herding", "dr")
DEFAULT_REPLICATES = 200
GROUP_LEVELS = {"food_background": ("food", "background"), "food_action": ("food",)}


def _estimate(logged: Any) -> dict[str, np.ndarray]:
    from biteband_sim.bandit.doubly_robust import dr_losses, herding_losses

    return {"herding": herding_losses(logged), "dr": dr_losses(logged)}


def _group_bias(bias: np.ndarray, keys: list[tuple[str, ...]]) -> np.ndarray:
    """Mean of ``bias`` (n, K) within each group of rows, broadcast back to (n, K)."""
    out = np.empty_like(bias)
    index: dict[tuple[str, ...], list[int]] = {}
    for i, key in enumerate(keys):
        index.setdefault(key, []).append(i)
    for idx in index.values():
        out[idx] = bias[idx].mean(axis=0)
    return out


def _summary(bias: np.ndarray) -> dict[str, float]:
    return {"mean_bias": float(bias.mean()), "mean_abs_bias": float(np.abs(bias).mean()),
            "rms_bias": float(np.sqrt(np.mean(bias**2)))}


def measure_bias(ds: AttemptDataset, replicates: int = DEFAULT_REPLICATES,
                 seed: int = 0) -> dict[str, Any]:
    """Bias of herding and DR vs the true ``full_loss``; JSON-ready (see the module docstring).

    Args:
        replicates: replayed logging draws R.
        seed: seed of the replayed draws.

    Raises:
        DatasetError: a data set without ``--all-actions``, or no context with six
            non-discarded attempts.
        ConfigError: ``replicates`` < 2.
    """
    if replicates < 2:
        raise ConfigError(f"replicates must be >= 2, got {replicates}")
    check_seed(seed)
    if not ds.manifest.all_actions:
        raise DatasetError(f"{ds.root} was collected without --all-actions: no true losses to "
                           "compare with")
    keep = ds.logged_positions(with_full_loss=True)
    if keep.size == 0:
        raise DatasetError(f"{ds.root}: no context with six non-discarded attempts")
    logged = ds.to_logged(np.zeros((keep.size, 1)), with_full_loss=True)
    truth = np.asarray(logged.full_loss)  # (n, K)
    n = truth.shape[0]
    rows = ds.table.iloc[keep]
    keys = {level: list(zip(*(rows[c].tolist() for c in cols)))
            for level, cols in GROUP_LEVELS.items()}
    sums, squares, used = _replay(logged, truth, replicates, seed)
    if used < 2:
        raise DatasetError(f"{ds.root}: too few contexts to replay the logging draw")
    out: dict[str, Any] = {"path": str(ds.root), "contexts": n,
                           "contexts_dropped": int(len(ds) - n), "replicates": used,
                           "seed": seed, "true_mean_loss": float(truth.mean()),
                           "estimators": {}}
    actual = _estimate(logged)
    for e in ESTIMATORS:
        out["estimators"][e] = _estimator_entry(sums[e], squares[e], used, actual[e] - truth,
                                                keys)
    return out


def _replay(logged: Any, truth: np.ndarray, replicates: int, seed: int
            ) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray], int]:
    """Replay the uniform logging draw ``replicates`` times: per estimator the sums of
    ``est - truth`` and of its squares (n, K), and how many replicates were used (a draw that
    misses an action has nothing to impute and is skipped)."""
    from biteband_sim.bandit.logged_bites import LoggedDataset

    n = truth.shape[0]
    rng = np.random.default_rng(np.random.SeedSequence(seed))
    sums = {e: np.zeros((n, N_ACTIONS)) for e in ESTIMATORS}
    squares = {e: np.zeros((n, N_ACTIONS)) for e in ESTIMATORS}
    used = 0
    for _ in range(replicates):
        action = rng.integers(N_ACTIONS, size=n)
        try:
            replay = LoggedDataset(logged.features, logged.food, logged.food_names, action,
                                   truth[np.arange(n), action], logged.propensity, truth)
            est = _estimate(replay)
        except DatasetError:  # an action never drawn in this replicate: nothing to impute
            continue
        used += 1
        for e in ESTIMATORS:
            err = est[e] - truth
            sums[e] += err
            squares[e] += err**2
    return sums, squares, used


def _estimator_entry(sums: np.ndarray, squares: np.ndarray, used: int, logged_err: np.ndarray,
                     keys: dict[str, list[tuple[str, ...]]]) -> dict[str, Any]:
    """One estimator's report from its replay sums (n, K) and its error on the logged draw."""
    bias = sums / used  # (n, K): E[est - truth | context], per action
    var = np.maximum(squares / used - bias**2, 0.0)
    entry: dict[str, Any] = {
        "context": _summary(bias),
        **{level: _summary(_group_bias(bias, keys[level])) for level in GROUP_LEVELS},
        "mc_se": float(np.sqrt(np.mean(var / used))),
        "row_rmse": float(np.sqrt(np.mean(squares / used))),
    }
    err = logged_err
    entry["logged"] = {"context": _summary(err),
                       "food_background": _summary(_group_bias(err, keys["food_background"])),
                       "row_rmse": float(np.sqrt(np.mean(err**2)))}
    return entry


def format_bias(report: dict[str, Any]) -> str:
    """A table of ``measure_bias``'s report (replayed draws; the logged draw's RMS last)."""
    lines = [
        f"{report['path']}: {report['contexts']} contexts with six true losses "
        f"({report['contexts_dropped']} dropped: an attempt discarded), mean true loss "
        f"{report['true_mean_loss']:.3f}, {report['replicates']} replayed logging draws",
        f"{'estimator':<9} {'bias level':<16} {'mean':>8} {'mean |.|':>9} {'rms':>7}",
    ]
    for name, entry in report["estimators"].items():
        for level in ("context", *GROUP_LEVELS):
            s = entry[level]
            lines.append(f"{name:<9} {level:<16} {s['mean_bias']:>+8.4f} "
                         f"{s['mean_abs_bias']:>9.4f} {s['rms_bias']:>7.4f}")
        lines.append(f"{name:<9} {'':<16} Monte Carlo se {entry['mc_se']:.4f}; single-entry "
                     f"RMSE {entry['row_rmse']:.3f} (logged draw: "
                     f"{entry['logged']['row_rmse']:.3f})")
    return "\n".join(lines)
