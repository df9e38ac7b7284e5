"""The featurizer generalization study (paper Figs. 2 and 3), headless.

    MUJOCO_GL=egl python experiments/generalization.py --data DIR --out runs/generalization
        [--workers N] [--backend {local,ray}] [--ray-address ADDR]

Trains one network on every food, one without each study food, and networks without all study
foods on growing numbers of other foods and of attempts; writes generalization.json / .md and
generalization_fig2.png / _fig3.png (see ``biteband_sim.features.generalization``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from biteband_sim.cli_support import add_workers, backend_of
from biteband_sim.errors import BitebandError
from biteband_sim.seed import seed_arg


def _ints(text: str) -> tuple[int, ...]:
    return tuple(int(v) for v in text.split(",") if v)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--data", required=True, help="logged-attempt data set directory")
    p.add_argument("--out", default="runs/generalization", help="output folder")
    p.add_argument("--foods", default=None, help="comma-separated study foods")
    p.add_argument("--food-counts", type=_ints, default=None, help="e.g. 3,6,9,12")
    p.add_argument("--attempt-counts", type=_ints, default=None, help="e.g. 500,1000,2000,4000")
    p.add_argument("--dim", type=int, default=256, help="feature dimension of the study networks")
    p.add_argument("--epochs", type=int, default=3)
    p.add_argument("--seed", type=seed_arg, default=0)
    add_workers(p)  # each training one task: --workers N, --backend ray, --ray-address
    args = p.parse_args(argv)
    try:
        from biteband_sim.dataset import AttemptDataset
        from biteband_sim.features.generalization import StudyConfig, run_study, write_outputs
        from biteband_sim.features.train import TrainConfig

        kw = {}
        if args.foods:
            kw["study_foods"] = tuple(args.foods.split(","))
        if args.food_counts:
            kw["food_counts"] = args.food_counts
        if args.attempt_counts:
            kw["attempt_counts"] = args.attempt_counts
        config = StudyConfig(train=TrainConfig(dim=args.dim, epochs=args.epochs, seed=args.seed),
                             seed=args.seed, **kw)
        dataset = AttemptDataset.open(args.data)
        result = run_study(dataset, config, log=lambda m: print(m, file=sys.stderr, flush=True),
                           workers=args.workers, backend=backend_of(args))
        for path in write_outputs(result, Path(args.out)):
            print(path)
        print((Path(args.out) / "generalization.md").read_text())
    except BitebandError as exc:
        print(f"generalization: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
