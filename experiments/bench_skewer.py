"""Benchmark the simulator with the skewer model running (issue 3, section 5).

Measured side by side in one run:
  1. attempts per second over one attempt per food x strategy (108 fresh worlds), with 1 and
     with 2 worker processes (the success table's own machinery), and the time a full
     18 x 6 x 30 table would take at the 2-worker rate (goal: under 10 minutes);
  2. the overhead ratio against bare ``mj_step`` (attempt wall / bare stepping of the same
     number of steps on the same model, as in ``bench_attempt.py``) for a sample of foods.

Usage:  MUJOCO_GL=egl python experiments/bench_skewer.py [--seed 0] [--ratio-foods a,b]
            [--out runs/bench_skewer]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_attempt import BenchConfig, _write_json_atomic, measure  # noqa: E402

from biteband_sim.actions import ACTIONS, N_ACTIONS  # noqa: E402
from biteband_sim.evaluation.trials import TrialSpec, run_trial  # noqa: E402
from biteband_sim.foods import FOOD_NAMES, get_food  # noqa: E402
from biteband_sim.seed import seed_arg  # noqa: E402
from biteband_sim.worker_pool import map_trials  # noqa: E402

FULL_TABLE_ATTEMPTS = len(FOOD_NAMES) * N_ACTIONS * 30
GOAL_FULL_TABLE_S = 600.0


@dataclass(frozen=True)
class SkewerBenchConfig:
    seed: int = 0
    ratio_foods: tuple[str, ...] = ("apple", "banana", "carrot", "grape", "broccoli", "spinach")

    def __post_init__(self) -> None:
        for f in self.ratio_foods:
            get_food(f)


def _outcome(spec: TrialSpec) -> str:
    return run_trial(spec).outcome


def throughput(cfg: SkewerBenchConfig, workers: int) -> dict[str, float]:
    specs = [TrialSpec(f, a, 0, cfg.seed) for f in FOOD_NAMES for a in range(N_ACTIONS)]
    start = time.perf_counter()
    outcomes = map_trials(_outcome, specs, workers, f"{workers} worker(s)", progress=False)
    wall = time.perf_counter() - start
    return {"workers": workers, "attempts": len(outcomes), "wall_s": wall,
            "attempts_per_s": len(outcomes) / wall}


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seed", type=seed_arg, default=0)
    p.add_argument("--ratio-foods", default=",".join(SkewerBenchConfig().ratio_foods))
    p.add_argument("--out", type=Path)
    args = p.parse_args(argv)
    cfg = SkewerBenchConfig(args.seed, tuple(x for x in args.ratio_foods.split(",") if x))
    rates = [throughput(cfg, 1), throughput(cfg, 2)]
    for r in rates:
        print(f"{r['workers']} worker(s): {r['attempts']} attempts in {r['wall_s']:.1f} s = "
              f"{r['attempts_per_s']:.2f} attempts/s")
    speedup = rates[1]["attempts_per_s"] / rates[0]["attempts_per_s"]
    full_s = FULL_TABLE_ATTEMPTS / rates[1]["attempts_per_s"]
    print(f"2 vs 1 workers: x{speedup:.2f}; full 18 x 6 x 30 table at 2 workers: "
          f"{full_s / 60:.1f} min (goal < {GOAL_FULL_TABLE_S / 60:.0f} min: "
          f"{'met' if full_s < GOAL_FULL_TABLE_S else 'NOT met'})")
    ratios = []
    for food in cfg.ratio_foods:
        rows = [measure(BenchConfig(seed=cfg.seed, food=food), a, 0) for a in range(N_ACTIONS)]
        mean_ratio = statistics.fmean(r.overhead_ratio for r in rows)
        mean_wall = statistics.fmean(r.attempt_wall_s for r in rows)
        ratios.append({"food": food, "mean_attempt_wall_s": mean_wall,
                       "mean_overhead_ratio": mean_ratio})
        print(f"{food:12s} wall {mean_wall:.3f} s/attempt, overhead ratio vs bare mj_step "
              f"{mean_ratio:.2f}")
    overall = statistics.fmean(r["mean_overhead_ratio"] for r in ratios)
    print(f"mean overhead ratio over {len(ratios)} foods x {N_ACTIONS} strategies: {overall:.2f}")
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        _write_json_atomic(args.out / "config.json", asdict(cfg))
        _write_json_atomic(args.out / "results.json", {
            "throughput": rates, "speedup_2_vs_1": speedup, "full_table_s": full_s,
            "overhead": ratios, "mean_overhead_ratio": overall})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
