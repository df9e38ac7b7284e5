"""How far a success table is from the real robot, measured against the real data's own noise.

    python experiments/mae_floor.py TABLE.json [MORE.json ...] [--draws 20000] [--seed 0]
                                   [--prior jeffreys] [--alpha 0.05] [--goal 0.12] [--json OUT]

TABLE.json is a ``biteband success-table --json --out FILE`` output. Several tables, one per
background (``--background isolated``, ``wall``, ``lettuce``, each scored against its own
background's real rows), are pooled cell by cell and scored against the real rows of all of
them (``biteband_sim.evaluation.pooled``). Prints the cells whose
simulated rate differs from the real one by more than the two samples' noise (two-sided Fisher
exact p < alpha), then the MAE that a simulator with the real robot's true rates would score
over the same cells (the real rates drawn from their Beta posterior; ``--prior jeffreys`` or
``uniform``), how often it would meet ``--goal``, and how often it would score at least the
table's MAE (``biteband_sim.evaluation.noise_floor``). For one table it also prints how well
the real robot's own rows on the other backgrounds, and on all of them, predict the rows the
table is scored against (``biteband_sim.evaluation.real_reference``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from biteband_sim.atomic import atomic_write
from biteband_sim.errors import ConfigError, OutputPathError
from biteband_sim.evaluation.compare import load_table
from biteband_sim.evaluation.noise_floor import (
    PRIORS,
    format_floor,
    perfect_simulator_floor,
    table_cells,
)
from biteband_sim.evaluation.pooled import pool_tables, table_background
from biteband_sim.evaluation.real_reference import cross_background
from biteband_sim.seed import seed_arg


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("tables", type=Path, nargs="+",
                    help="a success-table JSON document, or one per background to pool")
    ap.add_argument("--draws", type=int, default=20000, help="posterior draws (default 20000)")
    ap.add_argument("--seed", type=seed_arg, default=0, help="seed of the draws (default 0)")
    ap.add_argument("--prior", default="jeffreys", choices=sorted(PRIORS),
                    help="Beta prior of a real cell's rate (default jeffreys)")
    ap.add_argument("--alpha", type=float, default=0.05,
                    help="p-value below which a cell is listed as off (default 0.05)")
    ap.add_argument("--goal", type=float, default=0.12, help="the MAE to meet (default 0.12)")
    ap.add_argument("--json", type=Path, help="also write the result here (atomically)")
    args = ap.parse_args(argv)
    try:
        if not 0.0 < args.alpha < 1.0:
            raise ConfigError(f"--alpha must be in (0, 1), got {args.alpha}")
        if not 0.0 < args.goal < 1.0:
            raise ConfigError(f"--goal must be in (0, 1), got {args.goal}")
        docs = [load_table(t) for t in args.tables]
        cells = table_cells(docs[0]) if len(docs) == 1 else pool_tables(docs)
        floor = perfect_simulator_floor(cells, args.draws, args.seed, args.prior)
        reference = None
        background = table_background(docs[0])
        if len(docs) == 1 and list(docs[0].get("real_backgrounds", ["isolated"])) == [background]:
            try:
                reference = cross_background(cells, background)
            except ConfigError:
                pass  # no cell tried on another background: the floor alone is the answer
        if args.json is not None:
            with atomic_write(args.json, "w") as fh:
                json.dump(floor.to_json_dict(args.alpha), fh, indent=1)
    except (ConfigError, OutputPathError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(format_floor(floor, args.alpha, args.goal))
    if reference is not None:
        print(reference.describe())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
