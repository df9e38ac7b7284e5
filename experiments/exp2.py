"""Experiment 2 of Gordon et al. 2020 (Sec. IV-B), headless: a thin wrapper over ``biteband exp2``.

Every argument is passed through; see ``python experiments/exp2.py --help`` and docs/experiments.md.
Writes a run folder (config.json, attempts.parquet, summary.json, figures) and prints the table.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering

from biteband_sim.cli import main  # noqa: E402


def run(argv: list[str] | None = None) -> int:
    """Run ``biteband exp2 ARGV``; returns the exit status (2 on bad input)."""
    return main(["exp2", *(sys.argv[1:] if argv is None else argv)])


if __name__ == "__main__":
    raise SystemExit(run())
