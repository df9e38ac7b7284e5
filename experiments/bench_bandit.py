"""Benchmark biteband_sim.bandit against the libraries users would pick instead.

1. Speed: per-round time of explore + learn for LinUCB at d in {64, 512, 2048}, K = 6, over
   1,000 rounds, ours against MABWiser's LinUCB on the same stream (same contexts; both learn
   the action ours chose and its cost, so their states stay comparable), with the fraction of
   identical decisions. MABWiser re-inverts A (O(d^3)) on every fit, so its per-round time is
   flat; at d = 2048 it is timed on the first ``--mabwiser-rounds-2048`` rounds only (the full
   1,000 would take many minutes) and the ratio compares per-round means.
2. Quality: cumulative loss on the doubly robust environment (synthetic log, unseen banana,
   apple, grape, DR costs): ours (epsilon-greedy 0.1, SquareCB) against Vowpal Wabbit's
   ``cb_explore_adf`` (``--epsilon 0.1``, ``--squarecb``) on the same contexts and costs.

Usage:  python experiments/bench_bandit.py [--rounds 1000] [--seeds 5] [--out runs/bench_bandit]
Needs the ``bench`` extra (mabwiser, vowpalwabbit). Writes ``config.json`` and ``results.json``.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from biteband_sim.bandit import (
    EpsilonGreedy,
    LinUCB,
    SquareCB,
    SyntheticConfig,
    fit_pi_star,
    make_synthetic_log,
    pool_costs,
)
from biteband_sim.bandit.environment import BiteEnvironment
from biteband_sim.seed import seed_arg

N_ACTIONS = 6


@dataclass(frozen=True)
class BenchConfig:
    dims: tuple[int, ...] = (64, 512, 2048)
    rounds: int = 1000
    lam: float = 1.0
    alpha: float = 0.5
    mabwiser_rounds_2048: int = 25
    env_rounds: int = 2000
    seeds: int = 5
    seed: int = 0


def _stream(d: int, rounds: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Contexts (T, d) with unit expected norm and binary costs (T, K) of a logistic model."""
    X = rng.standard_normal((rounds, d)) / np.sqrt(d)
    theta = rng.standard_normal((N_ACTIONS, d))
    p_fail = 1.0 / (1.0 + np.exp(-(X @ theta.T)))
    return X, (rng.random((rounds, N_ACTIONS)) < p_fail).astype(np.float64)


def bench_speed(cfg: BenchConfig, d: int) -> dict:
    from mabwiser.mab import MAB, LearningPolicy

    rng = np.random.default_rng(cfg.seed)
    X, C = _stream(d, cfg.rounds, rng)
    ours = LinUCB(n_actions=N_ACTIONS, dim=d, lam=cfg.lam, alpha=cfg.alpha, seed=cfg.seed)
    actions = np.empty(cfg.rounds, dtype=np.int64)
    start = time.perf_counter()
    for t in range(cfg.rounds):
        a, probs = ours.choose(X[t])
        ours.learn(X[t], a, C[t, a], probs[a])
        actions[t] = a
    ours_s = (time.perf_counter() - start) / cfg.rounds

    n_mab = cfg.rounds if d < 2048 else min(cfg.rounds, cfg.mabwiser_rounds_2048)
    mab = MAB(
        arms=list(range(N_ACTIONS)),
        learning_policy=LearningPolicy.LinUCB(alpha=cfg.alpha, l2_lambda=cfg.lam),
        seed=cfg.seed,
    )
    same = 0
    start = time.perf_counter()
    # Round 0: MABWiser cannot predict before a fit; it learns ours' first action.
    mab.fit(decisions=[int(actions[0])], rewards=[-C[0, actions[0]]], contexts=X[:1])
    for t in range(1, n_mab):
        decision = mab.predict(X[t : t + 1])
        same += int(decision == actions[t])
        # MABWiser maximises reward: reward = -cost gives the same LinUCB rule.
        mab.partial_fit(decisions=[int(actions[t])], rewards=[-C[t, actions[t]]], contexts=X[t : t + 1])
    mab_s = (time.perf_counter() - start) / n_mab
    return {
        "dim": d,
        "ours_ms_per_round": 1e3 * ours_s,
        "mabwiser_ms_per_round": 1e3 * mab_s,
        "speedup": mab_s / ours_s,
        "mabwiser_rounds_timed": n_mab,
        "identical_decisions": same / max(n_mab - 1, 1),
    }


def _vw_adf(phi: np.ndarray, label: tuple[int, float, float] | None) -> list[str]:
    shared = "shared |s " + " ".join(f"{i}:{v:.9g}" for i, v in enumerate(phi))
    lines = [shared]
    for a in range(N_ACTIONS):
        prefix = f"0:{label[1]:.9g}:{label[2]:.9g} " if label is not None and label[0] == a else ""
        lines.append(f"{prefix}|a a{a}")
    return lines


def _run_vw(args: str, X: np.ndarray, L: np.ndarray, horizon: int, seed: int) -> float:
    import vowpalwabbit

    ws = vowpalwabbit.Workspace(f"--cb_explore_adf {args} -q sa --quiet --random_seed {seed}")
    env = BiteEnvironment(X, L, False, np.random.default_rng([seed, 0]))
    draw = np.random.default_rng([seed, 1])
    total = 0.0
    for _ in range(horizon):
        phi = env.context()
        pmf = np.asarray(ws.predict(_vw_adf(phi, None)), dtype=np.float64)
        pmf /= pmf.sum()
        a = int(draw.choice(N_ACTIONS, p=pmf))
        cost = env.step(a)
        ws.learn(_vw_adf(phi, (a, cost, float(pmf[a]))))
        total += cost
    ws.finish()
    return total


def _run_ours(policy, X: np.ndarray, L: np.ndarray, horizon: int, seed: int) -> float:  # type: ignore[no-untyped-def]
    env = BiteEnvironment(X, L, False, np.random.default_rng([seed, 0]))
    total = 0.0
    for _ in range(horizon):
        phi = env.context()
        a, probs = policy.choose(phi)
        cost = env.step(a)
        policy.learn(phi, a, cost, probs[a])
        total += cost
    return total


def bench_quality(cfg: BenchConfig) -> dict:
    log = make_synthetic_log(SyntheticConfig(), np.random.default_rng(cfg.seed))
    ds = log.dataset
    mask, L, _ = pool_costs(ds, ("banana", "apple", "grape"), "dr")
    X = np.array(ds.features[mask])
    pi_star = fit_pi_star(X, L, 100.0)
    rows = {}
    pairs = {
        "epsilon_greedy_0.1": (
            lambda s: EpsilonGreedy(dim=ds.dim, lam=100.0, epsilon=0.1, seed=s),
            "--epsilon 0.1",
        ),
        "squarecb": (lambda s: SquareCB(dim=ds.dim, lam=100.0, seed=s), "--squarecb"),
    }
    for name, (make, vw_args) in pairs.items():
        ours = [_run_ours(make(s), X, L, cfg.env_rounds, s) for s in range(cfg.seeds)]
        vw = [_run_vw(vw_args, X, L, cfg.env_rounds, s) for s in range(cfg.seeds)]
        rows[name] = {
            "ours_mean_cumulative_loss": float(np.mean(ours)),
            "vw_mean_cumulative_loss": float(np.mean(vw)),
            "ratio_ours_over_vw": float(np.mean(ours) / np.mean(vw)),
            "ours_per_seed": ours,
            "vw_per_seed": vw,
        }
    return {
        "horizon": cfg.env_rounds,
        "seeds": cfg.seeds,
        "pi_star_cumulative_loss": pi_star.mean_loss * cfg.env_rounds,
        "policies": rows,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=BenchConfig.rounds)
    parser.add_argument("--dims", type=int, nargs="+", default=list(BenchConfig.dims))
    parser.add_argument("--mabwiser-rounds-2048", type=int, default=BenchConfig.mabwiser_rounds_2048)
    parser.add_argument("--env-rounds", type=int, default=BenchConfig.env_rounds)
    parser.add_argument("--seeds", type=int, default=BenchConfig.seeds)
    parser.add_argument("--seed", type=seed_arg, default=BenchConfig.seed)
    parser.add_argument("--out", type=Path, default=Path("runs/bench_bandit"))
    parser.add_argument("--skip-quality", action="store_true")
    args = parser.parse_args(argv)
    cfg = BenchConfig(
        dims=tuple(args.dims),
        rounds=args.rounds,
        mabwiser_rounds_2048=args.mabwiser_rounds_2048,
        env_rounds=args.env_rounds,
        seeds=args.seeds,
        seed=args.seed,
    )
    results: dict = {"speed": []}
    print(f"LinUCB explore+learn, K={N_ACTIONS}, {cfg.rounds} rounds, lam={cfg.lam}, alpha={cfg.alpha}")
    print(f"{'d':>6} {'ours ms/round':>14} {'MABWiser ms/round':>18} {'speedup':>8} {'identical':>10}")
    for d in cfg.dims:
        row = bench_speed(cfg, d)
        results["speed"].append(row)
        print(
            f"{d:>6} {row['ours_ms_per_round']:>14.3f} {row['mabwiser_ms_per_round']:>18.3f} "
            f"{row['speedup']:>7.1f}x {row['identical_decisions']:>9.1%}"
            + (f"  (MABWiser timed on {row['mabwiser_rounds_timed']} rounds)" if row["mabwiser_rounds_timed"] < cfg.rounds else "")
        )
    if not args.skip_quality:
        q = bench_quality(cfg)
        results["quality"] = q
        print(
            f"\nDR environment (synthetic, unseen banana/apple/grape), {q['horizon']} rounds, "
            f"{q['seeds']} seeds; pi* x T = {q['pi_star_cumulative_loss']:.1f}"
        )
        print(f"{'policy':>20} {'ours':>10} {'VW':>10} {'ours/VW':>8}")
        for name, r in q["policies"].items():
            print(
                f"{name:>20} {r['ours_mean_cumulative_loss']:>10.1f} "
                f"{r['vw_mean_cumulative_loss']:>10.1f} {r['ratio_ours_over_vw']:>8.3f}"
            )
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "config.json").write_text(json.dumps(asdict(cfg), indent=2) + "\n")
    tmp = args.out / ".results.json.tmp"
    tmp.write_text(json.dumps(results, indent=2) + "\n")
    tmp.replace(args.out / "results.json")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
