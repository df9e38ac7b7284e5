"""Benchmark the SPANet-like featurizer on this machine's CPUs.

1. Featurize: ms per crop at batch 1 with ``torch.set_num_threads(1)`` (the per-attempt cost
   on the robot; goal < 10 ms), and at batch 32 (the export's cost), for the default network
   (d = 2048) in eval mode. Weights do not change the cost, so an untrained network is timed.
2. Training: seconds per epoch per 1,000 contexts with ``--train-threads`` threads (default 2),
   on a drawn data set (``biteband_sim.features.synthetic``) of ``--train-samples`` attempts
   written to a temporary directory (or ``--data DIR``), through the real ``train_featurizer``
   (crop loading, DR targets, batches, validation), and the projected time of a full training
   run of ``--project-samples`` contexts for the default epochs (goal < 15 minutes).

Usage:  python experiments/bench_featurizer.py [--train-samples 1000] [--epochs 1]
            [--project-samples 8000] [--out runs/bench_featurizer]
Writes ``config.json`` and ``results.json`` to the run folder and prints a summary.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch

from biteband_sim.features.defaults import DEFAULT_BATCH_SIZE, DEFAULT_EPOCHS
from biteband_sim.features.featurize import Featurizer
from biteband_sim.features.inputs import depth_mm_to_m
from biteband_sim.features.checkpoint import CheckpointMeta
from biteband_sim.features.model import ModelConfig, SpanetLike
from biteband_sim.features.synthetic import SyntheticDatasetConfig, draw_crop, write_synthetic_dataset
from biteband_sim.features.train import TrainConfig, train_featurizer
from biteband_sim.foods import FOOD_NAMES
from biteband_sim.seed import seed_arg


@dataclass(frozen=True)
class BenchConfig:
    dim: int = 2048
    featurize_repeats: int = 200
    train_samples: int = 1000
    epochs: int = 1
    batch_size: int = DEFAULT_BATCH_SIZE
    train_threads: int = 2
    project_samples: int = 8000
    project_epochs: int = DEFAULT_EPOCHS
    data: str | None = None
    keep: str | None = None
    seed: int = 0


def bench_featurize(config: BenchConfig) -> dict[str, float]:
    torch.set_num_threads(1)
    torch.manual_seed(config.seed)
    model_config = ModelConfig(dim=config.dim)
    fz = Featurizer(SpanetLike(model_config), CheckpointMeta(model_config))
    rng = np.random.default_rng(config.seed)
    crops = [draw_crop(FOOD_NAMES[i % len(FOOD_NAMES)], rng) for i in range(128)]
    rgb = np.stack([c[0] for c in crops])
    depth = depth_mm_to_m(np.stack([c[1] for c in crops]))
    for i in range(10):  # warm-up (oneDNN primitive caches)
        fz.featurize((rgb[i], depth[i]))
    times = []
    for i in range(config.featurize_repeats):
        t = time.perf_counter()
        fz.featurize((rgb[i % 128], depth[i % 128]))
        times.append(time.perf_counter() - t)
    fz.featurize_batch(rgb, depth)
    t = time.perf_counter()
    for _ in range(3):
        fz.featurize_batch(rgb, depth)
    batch_ms = (time.perf_counter() - t) / (3 * rgb.shape[0]) * 1e3
    return {"ms_per_crop_batch1_median": float(np.median(times) * 1e3),
            "ms_per_crop_batch1_p90": float(np.percentile(times, 90) * 1e3),
            "ms_per_crop_batched": batch_ms}


def bench_training(config: BenchConfig) -> dict[str, float]:
    from biteband_sim.dataset.reader import AttemptDataset

    with tempfile.TemporaryDirectory(prefix="bench_featurizer_") as tmp:
        root = Path(config.data) if config.data else Path(config.keep or tmp) / "attempts"
        t0 = time.perf_counter()
        if not config.data and not (root / "manifest.json").is_file():
            per_food = int(np.ceil(config.train_samples / 0.85 / len(FOOD_NAMES)))  # 15 % validation
            write_synthetic_dataset(root, SyntheticDatasetConfig(n_per_food=per_food, seed=config.seed))
        write_s = time.perf_counter() - t0
        dataset = AttemptDataset.open(root)
        train_config = TrainConfig(dim=config.dim, epochs=config.epochs, batch_size=config.batch_size,
                                   num_threads=config.train_threads, seed=config.seed,
                                   max_train=config.train_samples)
        result = train_featurizer(dataset, train_config, data_path=str(root), progress=True)
        if config.keep:  # keep the drawn data set and the checkpoint (for export-size checks)
            from biteband_sim.features.checkpoint import save_checkpoint

            save_checkpoint(result.model, result.meta, Path(config.keep) / "bench.pt")
    timing = result.report["timing"]
    per_1000 = timing["s_per_epoch_per_1000"]
    val_s = result.report["data"]["n_val"]  # validation pass cost is included in wall, not train_s
    projected = (per_1000 * config.project_samples / 1000.0 * config.project_epochs
                 + timing["load_s"] * config.project_samples / max(result.report["data"]["n_train"], 1))
    return {"n_train": result.report["data"]["n_train"], "n_val": val_s,
            "dataset_write_s": write_s, "load_s": timing["load_s"], "train_s": timing["train_s"],
            "wall_time_s": timing["wall_time_s"], "s_per_epoch_per_1000": per_1000,
            "projected_full_run_s": projected,
            "projected_full_run_min": projected / 60.0,
            "cpu_s_per_epoch_per_1000": timing["cpu_s_per_epoch_per_1000"],
            "projected_full_run_min_free_cores": (timing["cpu_s_per_epoch_per_1000"] / config.train_threads
                                                  * config.project_samples / 1000.0 * config.project_epochs
                                                  ) / 60.0}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--dim", type=int, default=2048)
    p.add_argument("--train-samples", type=int, default=1000)
    p.add_argument("--epochs", type=int, default=1)
    p.add_argument("--batch-size", type=int, default=DEFAULT_BATCH_SIZE)
    p.add_argument("--train-threads", type=int, default=2)
    p.add_argument("--project-samples", type=int, default=8000)
    p.add_argument("--project-epochs", type=int, default=DEFAULT_EPOCHS)
    p.add_argument("--data", default=None, help="time training on this data set instead of a drawn one")
    p.add_argument("--keep", default=None, metavar="DIR",
                   help="write the drawn data set to DIR/attempts (reused if there) and the checkpoint to DIR/bench.pt")
    p.add_argument("--skip-training", action="store_true")
    p.add_argument("--seed", type=seed_arg, default=0)
    p.add_argument("--out", type=Path, default=Path("runs/bench_featurizer"))
    args = p.parse_args(argv)
    config = BenchConfig(dim=args.dim, train_samples=args.train_samples, epochs=args.epochs,
                         batch_size=args.batch_size, train_threads=args.train_threads,
                         project_samples=args.project_samples, project_epochs=args.project_epochs,
                         data=args.data, keep=args.keep, seed=args.seed)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "config.json").write_text(json.dumps(asdict(config), indent=1) + "\n")
    results: dict[str, object] = {"torch": torch.__version__, "cpus": os.cpu_count(),
                                  "load_average": os.getloadavg()}
    results["featurize"] = bench_featurize(config)
    f = results["featurize"]
    print(f"featurize (d = {config.dim}, 1 thread): {f['ms_per_crop_batch1_median']:.2f} ms/crop at batch 1 "
          f"(p90 {f['ms_per_crop_batch1_p90']:.2f}), {f['ms_per_crop_batched']:.2f} ms/crop batched (featurize_batch)")
    if not args.skip_training:
        results["training"] = bench_training(config)
        t = results["training"]
        print(f"training ({config.train_threads} threads, batch {config.batch_size}, {t['n_train']} contexts, "
              f"{config.epochs} epoch(s)): {t['s_per_epoch_per_1000']:.1f} s/epoch per 1000 contexts; "
              f"crop loading {t['load_s']:.1f} s")
        print(f"projected: {config.project_samples} contexts x {config.project_epochs} epochs = "
              f"{t['projected_full_run_min']:.1f} min at this run's load; "
              f"{t['projected_full_run_min_free_cores']:.1f} min with the cores free (CPU time / threads)")
    results["load_average_after"] = os.getloadavg()
    (args.out / "results.json").write_text(json.dumps(results, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
