"""The same attempts on the local process pool and on a local Ray instance, side by side.

Runs one success-table slice (``--attempts`` attempts, default 216: 18 foods x 6 strategies x
2 trials; seed ``--seed``) with ``--workers`` processes on each backend, in alternating rounds,
and prints
attempts per second for each, the ratio, and whether the two gave the same table. Ray's time
includes starting and stopping its local instance, as a user's run does; a third run on a Ray
instance started (and its workers warmed) beforehand, as on a cluster, and a separate timing of
that start and stop, split Ray's overhead into what it costs once and what it costs per task.
Goal (issue 29): Ray's overhead on one machine at most 10 %.

Usage:  MUJOCO_GL=egl python experiments/bench_backends.py [--attempts 216] [--workers 2]
            [--rounds 1] [--seed 0] [--out runs/bench_backends]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from biteband_sim.actions import ACTION_NAMES
from biteband_sim.atomic import write_text_atomic
from biteband_sim.cli_support import OneLineParser, fail
from biteband_sim.errors import BitebandError, ConfigError
from biteband_sim.evaluation.success_table import TableConfig, run_success_table
from biteband_sim.foods import FOOD_NAMES
from biteband_sim.seed import seed_arg
from biteband_sim.worker_pool import Backend

GOAL_RAY_OVERHEAD = 0.10


@dataclass(frozen=True)
class BackendBenchConfig:
    attempts: int = 216  # 18 foods x 6 strategies x 2 trials
    workers: int = 2
    rounds: int = 1
    seed: int = 0

    def __post_init__(self) -> None:
        per_food = len(ACTION_NAMES)
        if self.attempts < per_food or self.attempts % per_food:
            raise ConfigError(f"--attempts must be a positive multiple of {per_food}, got {self.attempts}")
        if self.workers < 1 or self.rounds < 1:
            raise ConfigError("--workers and --rounds must be >= 1")

    def table(self) -> TableConfig:
        """Foods in catalogue order, all six strategies, as many trials as fill ``attempts``."""
        cells = self.attempts // len(ACTION_NAMES)
        n_foods = min(cells, len(FOOD_NAMES))
        trials = cells // n_foods
        if n_foods * trials != cells:
            raise ConfigError(f"--attempts {self.attempts} does not split into foods x 6 x trials")
        return TableConfig(foods=FOOD_NAMES[:n_foods], trials=trials, seed=self.seed,
                           workers=self.workers)


def _timed(config: TableConfig, backend: Backend) -> tuple[float, dict[str, object]]:
    t0 = time.perf_counter()
    table = run_success_table(config, progress=False, backend=backend).to_json_dict()
    return time.perf_counter() - t0, table


def _timed_on_running_ray(config: TableConfig) -> tuple[float, dict[str, object]]:
    """The run on a Ray instance started before it (as on a cluster): its start-up and its
    workers' start excluded, so what is left is Ray's cost per task."""
    import ray

    ray.init(num_cpus=config.workers, include_dashboard=False, log_to_driver=False)
    try:
        # Start the workers and import the simulator in them, untimed (a cluster's warm pool).
        warm = ray.remote(_warm_worker)
        ray.get([warm.remote() for _ in range(config.workers)])
        return _timed(config, Backend("ray"))
    finally:
        ray.shutdown()


def _warm_worker() -> None:
    import biteband_sim.evaluation.trials  # noqa: F401  (the modules a trial needs)


def _ray_start_stop_s(workers: int) -> float:
    """Wall time of what a run on a local Ray instance pays once: starting the instance and
    its workers (a no-op task on each) and stopping it."""
    import ray

    t0 = time.perf_counter()
    ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    ray.get([ray.remote(_warm_worker).remote() for _ in range(workers)])
    ray.shutdown()
    return time.perf_counter() - t0


def run(config: BackendBenchConfig) -> dict[str, object]:
    table = config.table()
    runs = {"local": lambda: _timed(table, Backend("local")),
            "ray": lambda: _timed(table, Backend("ray")),
            "ray_running": lambda: _timed_on_running_ray(table)}
    wall: dict[str, list[float]] = {name: [] for name in runs}
    tables: dict[str, dict[str, object]] = {}
    for r in range(config.rounds):
        order = list(runs) if r % 2 == 0 else list(reversed(runs))
        for name in order:
            seconds, tables[name] = runs[name]()
            wall[name].append(seconds)
    rate = {name: config.attempts * len(w) / sum(w) for name, w in wall.items()}
    overhead = rate["local"] / rate["ray"] - 1.0
    return {"config": asdict(config), "foods": list(table.foods), "trials": table.trials,
            "wall_s": wall, "attempts_per_s": rate, "ray_overhead": overhead,
            "ray_overhead_on_a_running_instance": rate["local"] / rate["ray_running"] - 1.0,
            "ray_start_stop_s": _ray_start_stop_s(config.workers),
            "goal_ray_overhead": GOAL_RAY_OVERHEAD, "meets_goal": overhead <= GOAL_RAY_OVERHEAD,
            "same_table": all(json.dumps(t, sort_keys=True)
                              == json.dumps(tables["local"], sort_keys=True)
                              for t in tables.values())}


def main(argv: list[str] | None = None) -> int:
    p = OneLineParser(description=__doc__.split("\n")[0])
    p.add_argument("--attempts", type=int, default=216)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--rounds", type=int, default=1)
    p.add_argument("--seed", type=seed_arg, default=0)
    p.add_argument("--out", type=Path, default=Path("runs/bench_backends"))
    args = p.parse_args(argv)
    try:
        config = BackendBenchConfig(args.attempts, args.workers, args.rounds, args.seed)
        config.table()
        args.out.mkdir(parents=True, exist_ok=True)
    except (BitebandError, OSError) as exc:
        return fail(exc, "bench_backends.py")
    result = run(config)
    r = result["attempts_per_s"]
    print(f"{config.attempts} attempts x {config.rounds} round(s), {config.workers} workers: "
          f"local {r['local']:.2f} attempts/s, ray {r['ray']:.2f} attempts/s; "
          f"Ray's overhead {100 * result['ray_overhead']:+.1f} % (goal <= "
          f"{100 * GOAL_RAY_OVERHEAD:.0f} %); same table: {result['same_table']}")
    print(f"on a Ray instance already running (workers warm): "
          f"{r['ray_running']:.2f} attempts/s, overhead "
          f"{100 * result['ray_overhead_on_a_running_instance']:+.1f} %; starting and stopping "
          f"a local instance with its workers: {result['ray_start_stop_s']:.1f} s")
    write_text_atomic(args.out / "bench_backends.json", json.dumps(result, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
