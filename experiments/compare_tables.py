"""Compare two success tables cell by cell, e.g. before and after a change to the physics.

    python experiments/compare_tables.py BASE.json NEW.json [--all] [--alpha 0.05] [--json OUT]

Both files are ``biteband success-table --json --out FILE`` outputs scored against the same real
rows. Prints every cell whose rate changed (``--all``: every cell) with both rates and counts,
the real rate, and the two-sided Fisher exact p-value of the difference; then how many cells
changed, and the MAE, the summed absolute error and the best-strategy agreement of each table,
over the cells with real data that both tables counted. Run both tables with the same
``--seed`` and ``--trials``, so that a cell holds the same items in both and only the change
differs (``biteband_sim.evaluation.compare``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from biteband_sim.atomic import atomic_write
from biteband_sim.errors import ConfigError, OutputPathError
from biteband_sim.evaluation.compare import compare_tables, format_comparison, load_table


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("base", type=Path, help="the reference table (JSON)")
    ap.add_argument("new", type=Path, help="the table to compare with it (JSON)")
    ap.add_argument("--all", action="store_true", help="list unchanged cells too")
    ap.add_argument("--alpha", type=float, default=0.05,
                    help="p-value below which a change is marked (default 0.05)")
    ap.add_argument("--json", type=Path, help="also write the comparison here (atomically)")
    args = ap.parse_args(argv)
    try:
        if not 0.0 < args.alpha < 1.0:
            raise ConfigError(f"--alpha must be in (0, 1), got {args.alpha}")
        cmp = compare_tables(load_table(args.base), load_table(args.new))
        if args.json is not None:
            with atomic_write(args.json, "w") as fh:
                json.dump(cmp.to_json_dict(), fh, indent=1)
    except (ConfigError, OutputPathError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(format_comparison(cmp, args.all, args.alpha))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
