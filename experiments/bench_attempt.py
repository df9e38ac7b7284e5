"""Benchmark one skewering attempt per strategy against bare ``mj_step`` (issue 2, section 8).

For each of the six strategies (and each repeat) a fresh ``Simulator(food, seed)`` is built
(timed separately: scene compilation and settling are not part of an attempt), one attempt is
run without recording, and then, right after it, the same number of physics steps
(``record.physics_steps``) is run as bare ``mujoco.mj_step`` calls on a fresh ``MjData`` of the
same model, started from the state the attempt started from, with the servo targets held. The
two are interleaved so that machine noise hits both alike.

Reported per strategy: wall seconds per attempt, simulated seconds per wall second, bare
``mj_step`` seconds, and the overhead ratio = attempt wall / bare ``mj_step`` wall (the physical
limit is 1.0: everything that is not MuJoCo stepping costs the difference). Goals: under 0.5 s
wall per attempt and an overhead ratio under 2.

The bare steps are an approximation of the physical limit: with the controls held the arm stays
at its start pose and the fork touches nothing, so contact counts differ from the attempt's.

Each attempt runs twice by default, interleaved: on the Python reference of the per-step loop
and on the compiled hot loop (``physics/hot_loop.py``); the two tables and the ratio of their
wall times are printed.

Usage:  MUJOCO_GL=egl python experiments/bench_attempt.py [--seed 0] [--food apple]
            [--repeats 1] [--pin-cpu N] [--hot-loop {python,compiled,both}]
            [--out runs/bench_attempt]
Writes (with ``--out``) ``config.json`` and ``results.json``, each atomically.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from biteband_sim.actions import ACTIONS
from biteband_sim.atomic import atomic_write
from biteband_sim.errors import ConfigError
from biteband_sim.foods import FOOD_NAMES, get_food
from biteband_sim.physics.hot_loop import available as hot_loop_available
from biteband_sim.runner.simulator import Simulator
from biteband_sim.seed import seed_arg

# Goals of issue 2, section 8.
GOAL_WALL_S_PER_ATTEMPT = 0.5
GOAL_OVERHEAD_RATIO = 2.0
HOT_LOOPS = ("python", "compiled")


@dataclass(frozen=True)
class BenchConfig:
    """What the benchmark runs.

    Attributes:
        seed: seed of every Simulator (each strategy starts from the same world).
        food: a modelled food name.
        repeats: attempts per strategy (each on a fresh Simulator); the table reports means.
        pin_cpu: pin the process to this CPU (one core, as the goal states), or None.
        hot_loops: the per-step loops to time, each attempt run once with each, interleaved:
            "python" (the reference) and "compiled" (``physics/hot_loop.py``).
    """

    seed: int = 0
    food: str = "apple"
    repeats: int = 1
    pin_cpu: int | None = None
    hot_loops: tuple[str, ...] = HOT_LOOPS

    def __post_init__(self) -> None:
        bad = [h for h in self.hot_loops if h not in HOT_LOOPS]
        if bad or not self.hot_loops:
            raise ConfigError(f"hot loops must be among {', '.join(HOT_LOOPS)}, got {bad or 'none'}")
        get_food(self.food)  # raises InvalidChoice naming the modelled foods
        if self.repeats < 1:
            raise ConfigError(f"repeats must be >= 1, got {self.repeats}")
        if self.pin_cpu is not None and self.pin_cpu not in os.sched_getaffinity(0):
            raise ConfigError(f"pin_cpu {self.pin_cpu} is not one of {sorted(os.sched_getaffinity(0))}")


@dataclass(frozen=True)
class Measurement:
    """One attempt and its bare-stepping twin (times in [s])."""

    action: str
    repeat: int
    hot_loop: str
    construction_s: float
    attempt_wall_s: float
    sim_time_s: float
    physics_steps: int
    bare_step_s: float
    outcome: str
    reason: str
    warnings: dict[str, int]

    @property
    def sim_per_wall(self) -> float:
        return self.sim_time_s / self.attempt_wall_s

    @property
    def overhead_ratio(self) -> float:
        return self.attempt_wall_s / self.bare_step_s


def _bare_steps_s(model: mujoco.MjModel, qpos: np.ndarray, qvel: np.ndarray, ctrl: np.ndarray,
                  n_steps: int) -> float:
    """Wall time of ``n_steps`` bare mj_step calls from (qpos, qvel) with ``ctrl`` held."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    data.qvel[:] = qvel
    data.ctrl[:] = ctrl
    mujoco.mj_forward(model, data)
    start = time.perf_counter()
    for _ in range(n_steps):
        mujoco.mj_step(model, data)
    return time.perf_counter() - start


def measure(cfg: BenchConfig, action_index: int, repeat: int, hot_loop: str) -> Measurement:
    """Build a Simulator, run one attempt with ACTIONS[action_index] on the ``hot_loop``, then
    its bare steps."""
    action = ACTIONS[action_index]
    start = time.perf_counter()
    sim = Simulator(cfg.food, cfg.seed)
    sim.compiled = hot_loop == "compiled"
    if sim.compiled and not hot_loop_available():
        raise ConfigError("the compiled hot loop is not built (pip install -e .)")
    construction_s = time.perf_counter() - start
    # The attempt may replace the item (a new model) when it ends: keep the one it ran on.
    model = sim.model
    qpos, qvel, ctrl = sim.data.qpos.copy(), sim.data.qvel.copy(), sim.data.ctrl.copy()
    start = time.perf_counter()
    record = sim.attempt(action)
    attempt_wall_s = time.perf_counter() - start
    warnings = sim.warnings()  # of the world after the attempt (a fresh one if replaced)
    bare_s = _bare_steps_s(model, qpos, qvel, ctrl, record.physics_steps)
    return Measurement(
        action=action.name, repeat=repeat, hot_loop=hot_loop, construction_s=construction_s,
        attempt_wall_s=attempt_wall_s, sim_time_s=record.sim_time_s,
        physics_steps=record.physics_steps, bare_step_s=bare_s,
        outcome=record.outcome, reason=record.reason, warnings=warnings,
    )


def _mean(values: Sequence[float]) -> float:
    return statistics.fmean(values)


def summarise(rows: Sequence[Measurement]) -> dict[str, Any]:
    """Per-strategy means and the overall summary with the goal checks."""
    per_action = []
    for action in ACTIONS:
        mine = [r for r in rows if r.action == action.name]
        per_action.append({
            "action": action.name,
            "attempts": len(mine),
            "construction_s": _mean([r.construction_s for r in mine]),
            "attempt_wall_s": _mean([r.attempt_wall_s for r in mine]),
            "sim_time_s": _mean([r.sim_time_s for r in mine]),
            "sim_per_wall": _mean([r.sim_per_wall for r in mine]),
            "physics_steps": _mean([r.physics_steps for r in mine]),
            "bare_step_s": _mean([r.bare_step_s for r in mine]),
            "overhead_ratio": _mean([r.overhead_ratio for r in mine]),
            "outcomes": sorted({f"{r.outcome}:{r.reason}" for r in mine}),
        })
    wall = _mean([r.attempt_wall_s for r in rows])
    ratio = _mean([r.overhead_ratio for r in rows])
    return {
        "per_action": per_action,
        "mean_attempt_wall_s": wall,
        "max_attempt_wall_s": max(r.attempt_wall_s for r in rows),
        "mean_sim_per_wall": _mean([r.sim_per_wall for r in rows]),
        "mean_bare_step_s": _mean([r.bare_step_s for r in rows]),
        "mean_overhead_ratio": ratio,
        "mean_construction_s": _mean([r.construction_s for r in rows]),
        "goal_wall_met": wall < GOAL_WALL_S_PER_ATTEMPT,
        "goal_overhead_met": ratio < GOAL_OVERHEAD_RATIO,
        "warnings": {f"{r.action}#{r.repeat}": r.warnings for r in rows if r.warnings},
    }


def summarise_loops(rows: Sequence[Measurement]) -> dict[str, Any]:
    """``summarise`` per hot loop, and the compiled loop's wall time over the reference's
    (same attempts, interleaved) where both ran."""
    out: dict[str, Any] = {h: summarise([r for r in rows if r.hot_loop == h])
                           for h in HOT_LOOPS if any(r.hot_loop == h for r in rows)}
    if len(out) == 2:
        out["compiled_over_python_wall"] = (out["compiled"]["mean_attempt_wall_s"]
                                            / out["python"]["mean_attempt_wall_s"])
    return out


def format_table(summary: dict[str, Any]) -> str:
    head = (f"{'action':<7} {'n':>2} {'wall s':>8} {'sim s':>7} {'sim/wall':>8} {'steps':>7} "
            f"{'bare s':>8} {'overhead':>8} {'build s':>8}  outcome")
    lines = [head, "-" * len(head)]
    for row in summary["per_action"]:
        lines.append(
            f"{row['action']:<7} {row['attempts']:>2} {row['attempt_wall_s']:>8.3f} "
            f"{row['sim_time_s']:>7.2f} {row['sim_per_wall']:>8.2f} {row['physics_steps']:>7.0f} "
            f"{row['bare_step_s']:>8.3f} {row['overhead_ratio']:>8.2f} {row['construction_s']:>8.3f}  "
            f"{', '.join(row['outcomes'])}"
        )
    s = summary
    lines.append(
        f"mean: {s['mean_attempt_wall_s']:.3f} s wall/attempt (goal < {GOAL_WALL_S_PER_ATTEMPT}: "
        f"{'met' if s['goal_wall_met'] else 'NOT met'}), {s['mean_sim_per_wall']:.2f} sim s per wall s, "
        f"bare mj_step {s['mean_bare_step_s']:.3f} s, overhead ratio {s['mean_overhead_ratio']:.2f} "
        f"(goal < {GOAL_OVERHEAD_RATIO}: {'met' if s['goal_overhead_met'] else 'NOT met'}); "
        f"construction {s['mean_construction_s']:.3f} s (not in the attempt time)"
    )
    if s["warnings"]:
        lines.append(f"MuJoCo warnings fired: {s['warnings']}")
    return "\n".join(lines)


def _write_json_atomic(path: Path, payload: Any) -> None:
    """Write ``payload`` as JSON to ``path`` atomically (temporary file, then rename)."""
    with atomic_write(path, "w") as handle:
        json.dump(payload, handle, indent=2)
        handle.write("\n")


def run(cfg: BenchConfig) -> dict[str, Any]:
    if cfg.pin_cpu is not None:
        os.sched_setaffinity(0, {cfg.pin_cpu})
    # One untimed attempt first: the IK model cache, imports and JIT-like warm-ups (page faults,
    # allocator) would otherwise land on the first strategy only.
    Simulator(cfg.food, cfg.seed).attempt(ACTIONS[0])
    rows = [measure(cfg, i, rep, h) for rep in range(cfg.repeats) for i in range(len(ACTIONS))
            for h in cfg.hot_loops]
    return {
        "config": asdict(cfg),
        "mujoco_version": mujoco.__version__,
        "cpus_available": sorted(os.sched_getaffinity(0)),
        "load_average_1min": os.getloadavg()[0],
        "rows": [asdict(r) | {"sim_per_wall": r.sim_per_wall, "overhead_ratio": r.overhead_ratio}
                 for r in rows],
        "summary": summarise_loops(rows),
    }


def parse_args(argv: Sequence[str] | None = None) -> tuple[BenchConfig, Path | None]:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seed", type=seed_arg, default=0, help="seed of every Simulator (default %(default)s)")
    p.add_argument("--food", default="apple", choices=FOOD_NAMES, help="food (default %(default)s)")
    p.add_argument("--repeats", type=int, default=1, help="attempts per strategy (default %(default)s)")
    p.add_argument("--pin-cpu", type=int, default=None, help="pin the process to this CPU")
    p.add_argument("--hot-loop", choices=(*HOT_LOOPS, "both"), default="both",
                   help="the per-step loop to time (default %(default)s: each attempt on both, "
                        "interleaved)")
    p.add_argument("--out", type=Path, default=None, help="run folder for config.json, results.json")
    args = p.parse_args(argv)
    try:
        loops = HOT_LOOPS if args.hot_loop == "both" else (args.hot_loop,)
        cfg = BenchConfig(seed=args.seed, food=args.food, repeats=args.repeats,
                          pin_cpu=args.pin_cpu, hot_loops=loops)
    except ConfigError as exc:
        p.error(str(exc))
    return cfg, args.out


def main(argv: Sequence[str] | None = None) -> int:
    cfg, out = parse_args(argv)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)  # fail before the minutes of work, not after
        _write_json_atomic(out / "config.json", asdict(cfg))
    result = run(cfg)
    summary = result["summary"]
    for hot_loop in cfg.hot_loops:
        print(f"-- {hot_loop} hot loop")
        print(format_table(summary[hot_loop]))
    if "compiled_over_python_wall" in summary:
        print(f"compiled / python wall per attempt: {summary['compiled_over_python_wall']:.3f}")
    print(f"(load average {result['load_average_1min']:.2f} on CPUs {result['cpus_available']})")
    if out is not None:
        _write_json_atomic(out / "results.json", result)
        print(f"wrote {out / 'config.json'}, {out / 'results.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
