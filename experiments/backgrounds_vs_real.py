"""A logged data set against the real robot, background by background.

    python experiments/backgrounds_vs_real.py DATA_DIR [--alpha 0.05] [--draws 20000]
                                             [--summary] [--json OUT]

DATA_DIR is a ``biteband collect`` data set (e.g. the one ``experiments/regenerate.py``
collects: 18 foods x 3 backgrounds x 6 strategies x 25). For each of the real data set's
backgrounds (bare plate, against the rim, on a lettuce bed) prints the MAE of the simulated
success rates against the real ones over the cells with real data, the MAE a perfect simulator
would score on those cells given the real trials' noise, and how many cells differ at
p < alpha (two-sided Fisher exact); then those cells (``--summary``: not them).
``biteband_sim.evaluation.by_background`` does the work.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from biteband_sim.atomic import atomic_write
from biteband_sim.bandit.errors import DatasetError
from biteband_sim.dataset.reader import AttemptDataset
from biteband_sim.errors import ConfigError, OutputPathError
from biteband_sim.evaluation.by_background import format_scores, score_backgrounds, scores_json


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("data", type=Path, help="a logged data set directory")
    ap.add_argument("--alpha", type=float, default=0.05,
                    help="p-value below which a cell is listed (default 0.05)")
    ap.add_argument("--draws", type=int, default=20000,
                    help="posterior draws for the perfect simulator (default 20000)")
    ap.add_argument("--summary", action="store_true", help="only the per-background lines")
    ap.add_argument("--json", type=Path, help="also write the scores here (atomically)")
    args = ap.parse_args(argv)
    try:
        if not 0.0 < args.alpha < 1.0:
            raise ConfigError(f"--alpha must be in (0, 1), got {args.alpha}")
        scores = score_backgrounds(AttemptDataset.open(args.data).table, args.draws)
        if args.json is not None:
            with atomic_write(args.json, "w") as fh:
                json.dump(scores_json(scores, args.alpha), fh, indent=1)
    except (ConfigError, DatasetError, OutputPathError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(format_scores(scores, args.alpha, not args.summary))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
