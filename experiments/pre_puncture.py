"""How the tines meet the item before the first puncture, per food x strategy.

    MUJOCO_GL=egl python experiments/pre_puncture.py --foods banana,cantaloupe --actions TA-0 \
        --trials 10 --workers 2 [--json OUT.json]

Runs the success table's own trials (same seeds, so the same attempts as ``biteband
success-table --seed S``) with ``biteband_sim.evaluation.pre_puncture``'s probe and prints, per
cell, the medians over the attempts in which a tine touched the item: milliseconds from the
first touch to the first puncture, the item's horizontal travel meanwhile, the peak tine force
and its horizontal share (against ``tan(tilt)``, what a tip stuck in its dimple and moving along
tilted tines would transmit), the share of attempts in which the item slid on its support
before any puncture, and the success rate.

This is the measurement behind the "Rigid contacts before a puncture" limit of docs/physics.md.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

from biteband_sim.actions import ACTIONS, parse_action
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.evaluation.pre_puncture import probe_trial, summarize
from biteband_sim.evaluation.trials import TrialSpec
from biteband_sim.foods import FOOD_NAMES
from biteband_sim.seed import seed_arg
from biteband_sim.worker_pool import map_trials


def _fmt(x: object, spec: str) -> str:
    return "--" if x is None else format(x, spec)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--foods", default="banana,cantaloupe,bell_pepper,apple")
    ap.add_argument("--actions", default="TA-0,TA-90,VS-0")
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--seed", type=seed_arg, default=0)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--json", type=Path, help="also write the summary here (atomically)")
    args = ap.parse_args(argv)
    try:
        foods = [f.strip() for f in args.foods.split(",") if f.strip()]
        for f in foods:
            if f not in FOOD_NAMES:
                raise ConfigError(f"unknown food {f!r}; valid: {', '.join(FOOD_NAMES)}")
        actions = [parse_action(a.strip()) for a in args.actions.split(",") if a.strip()]
        if args.trials < 1 or args.workers < 1:
            raise ConfigError("--trials and --workers must be >= 1")
    except (ConfigError, InvalidChoice) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    specs = [TrialSpec(f, a.action_id, t, args.seed)
             for f in foods for a in actions for t in range(args.trials)]
    results = map_trials(probe_trial, specs, args.workers, "pre-puncture")
    n = args.trials
    summary: dict[str, dict[str, object]] = {}
    print(f"{'food':<12} {'action':<6} {'touch':>5} {'pierce':>6} {'ms':>5} {'travel':>7} "
          f"{'peak N':>7} {'H/V':>5} {'tan':>5} {'slid':>5} {'success':>7}")
    for i, spec in enumerate(specs[::n]):
        cell = summarize(results[i * n:(i + 1) * n])
        name = ACTIONS[spec.action_id].name
        summary.setdefault(spec.food, {})[name] = cell
        print(f"{spec.food:<12} {name:<6} {cell['touched']:>5} {cell['pierced']:>6} "
              f"{_fmt(cell['touch_to_puncture_ms'], '5.0f')} "
              f"{_fmt(cell['item_travel_mm'], '6.2f')}m "
              f"{_fmt(cell['peak_tine_force_n'], '7.2f')} "
              f"{_fmt(cell['horizontal_share'], '5.2f')} {_fmt(cell['tan_tilt'], '5.2f')} "
              f"{_fmt(cell['slid_before_puncture'], '5.2f')} "
              f"{_fmt(cell['success_rate'], '7.2f')}")
    if args.json is not None:
        fd, tmp = tempfile.mkstemp(dir=args.json.parent or ".", suffix=".tmp")
        with os.fdopen(fd, "w") as fh:
            json.dump({"config": vars(args) | {"json": str(args.json)}, "cells": summary}, fh,
                      indent=1)
        os.replace(tmp, args.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
