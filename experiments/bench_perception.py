"""Benchmark the perception chain (issue 4, section 1): time per context, by stage.

Per context: the view-pose move (joint-space servo move from a displaced posture plus settle,
physically simulated), then render (one RGB + depth pass and a 1/4-resolution segmentation
pass), detect (box from the segmentation), crop (depth noise on the crop window, 144 x 144
resample of RGB and depth) and localize (back-projection, foreground, centroid, PCA). Pinned to
one CPU core, with llvmpipe limited to one thread (LP_NUM_THREADS=1), medians over many
repeats, several foods and all three backgrounds. Goal: render + detect + crop < 20 ms.

Usage:  MUJOCO_GL=egl python experiments/bench_perception.py [--seed 0] [--repeats 30]
            [--foods carrot,apple,broccoli] [--core 0] [--out runs/bench_perception]
"""

from __future__ import annotations

import os

os.environ.setdefault("LP_NUM_THREADS", "1")  # llvmpipe's rasterizer threads: one core
os.environ.setdefault("MUJOCO_GL", "egl")

import argparse  # noqa: E402
import csv  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402
from collections.abc import Sequence  # noqa: E402
from dataclasses import asdict, dataclass  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from biteband_sim.atomic import atomic_write  # noqa: E402
from biteband_sim.errors import BitebandError, ConfigError  # noqa: E402
from biteband_sim.foods import get_food  # noqa: E402
from biteband_sim.scene.background import BACKGROUNDS  # noqa: E402
from biteband_sim.seed import seed_arg  # noqa: E402

GOAL_MS = 20.0
# The arm is displaced by up to this much per joint before each view-pose move [rad] (about
# where an attempt's lift leaves the wrist).
DISPLACEMENT_RAD = 0.15
STAGES = ("view_move", "render", "detect", "crop", "localize")


@dataclass(frozen=True)
class PerceptionBenchConfig:
    seed: int = 0
    repeats: int = 30
    foods: tuple[str, ...] = ("carrot", "apple", "broccoli", "banana")
    core: int = 0
    width_px: int = 640
    height_px: int = 360

    def __post_init__(self) -> None:
        for f in self.foods:
            get_food(f)
        from biteband_sim.perception.config import PerceptionConfig

        PerceptionConfig(width_px=self.width_px, height_px=self.height_px)  # validates the size
        if self.repeats < 3:
            raise ConfigError(f"repeats must be >= 3, got {self.repeats}")


def measure(cfg: PerceptionBenchConfig, food: str, background: str) -> dict[str, object]:
    """Median stage times [ms] of ``cfg.repeats`` contexts of one food on one background."""
    from biteband_sim.perception.config import PerceptionConfig
    from biteband_sim.runner.simulator import AttemptConfig, Simulator

    pcfg = PerceptionConfig(width_px=cfg.width_px, height_px=cfg.height_px)
    sim = Simulator(food, cfg.seed, AttemptConfig(perception=pcfg), background=background)
    rng = np.random.default_rng(cfg.seed)
    sim.observe_context()  # builds the renderer (once per model; not a per-context cost)
    times: dict[str, list[float]] = {s: [] for s in STAGES}
    detected = 0
    for _ in range(cfg.repeats):
        q = sim.scene.home_qpos_rad + rng.uniform(-DISPLACEMENT_RAD, DISPLACEMENT_RAD, 6)
        sim.data.ctrl[sim._act] = q
        sim._q_cmd = q.copy()
        sim._step_for(0.3)
        t0 = time.perf_counter()
        ctx = sim.observe_context()
        total = time.perf_counter() - t0
        stage_s = sim.last_perception.timings_s
        times["view_move"].append(total - sum(stage_s.values()))
        for s in STAGES[1:]:
            times[s].append(stage_s[s])
        detected += int(ctx.detected)
    row: dict[str, object] = {"food": food, "background": background}
    for s in STAGES:
        row[f"{s}_ms"] = round(1e3 * statistics.median(times[s]), 2)
    per_context = [r + d + c for r, d, c in zip(times["render"], times["detect"], times["crop"])]
    row["render_detect_crop_ms"] = round(1e3 * statistics.median(per_context), 2)
    row["render_detect_crop_p90_ms"] = round(1e3 * float(np.percentile(per_context, 90)), 2)
    row["detected"] = f"{detected}/{cfg.repeats}"
    sim.close()
    return row


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seed", type=seed_arg, default=0)
    p.add_argument("--repeats", type=int, default=30)
    p.add_argument("--foods", default="carrot,apple,broccoli,banana")
    p.add_argument("--core", type=int, default=0, help="CPU core to pin to (default 0)")
    p.add_argument("--width", type=int, default=640, help="rendered width [px] (height 9/16)")
    p.add_argument("--out", type=Path, default=None, help="run folder for config + table")
    args = p.parse_args(argv)
    try:
        cfg = PerceptionBenchConfig(args.seed, args.repeats, tuple(args.foods.split(",")),
                                    args.core, args.width, args.width * 9 // 16)
    except BitebandError as exc:
        print(f"bench_perception: error: {exc}")
        return 2
    os.sched_setaffinity(0, {cfg.core})
    rows = [measure(cfg, f, b) for f in cfg.foods for b in BACKGROUNDS]
    cols = list(rows[0])
    print(" ".join(f"{c:>12}" for c in cols))
    for r in rows:
        print(" ".join(f"{str(r[c]):>12}" for c in cols))
    overall = statistics.median(float(r["render_detect_crop_ms"]) for r in rows)  # type: ignore[arg-type]
    verdict = "meets" if overall < GOAL_MS else "misses"
    print(f"render + detect + crop, median over foods x backgrounds: {overall:.1f} ms "
          f"({verdict} the {GOAL_MS:.0f} ms goal) at {cfg.width_px}x{cfg.height_px}, "
          f"1 core, LP_NUM_THREADS={os.environ['LP_NUM_THREADS']}")
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        with atomic_write(args.out / "config.json", "w") as f:
            json.dump(asdict(cfg), f, indent=2)
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=cols)
        writer.writeheader()
        writer.writerows(rows)
        with atomic_write(args.out / "results.csv", "w") as f:
            f.write(buf.getvalue())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
