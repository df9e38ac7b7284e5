"""Wall time of attempts with MuJoCo's GJK/EPA against libccd's MPR, interleaved in one run.

    MUJOCO_GL=egl python experiments/bench_ccd.py

The same success-table trials (6 foods x 6 strategies x 2, seed 0) run twice each, once per
convex collider (MPR by setting ``mjDSBL_NATIVECCD`` on the fresh model before the attempt),
alternating which goes first, so that machine noise hits both alike. Prints the summed attempt
wall times and their ratio.
"""

from __future__ import annotations

import time

import mujoco

from biteband_sim.actions import ACTIONS
from biteband_sim.evaluation.trials import TrialSpec
from biteband_sim.runner.simulator import Simulator

FOODS = ("apple", "banana", "carrot", "grape", "kale", "broccoli")
MPR_BIT = int(mujoco.mjtDisableBit.mjDSBL_NATIVECCD)


def main() -> int:
    total_s = {"gjk": 0.0, "mpr": 0.0}
    for food in FOODS:
        for action in ACTIONS:
            for trial in range(2):
                seed = TrialSpec(food, action.action_id, trial, 0).seed
                for mode in (("gjk", "mpr") if trial % 2 == 0 else ("mpr", "gjk")):
                    sim = Simulator(food, seed)
                    if mode == "mpr":
                        sim.model.opt.disableflags |= MPR_BIT
                    t0 = time.perf_counter()
                    sim.attempt(action)
                    total_s[mode] += time.perf_counter() - t0
    print(f"GJK/EPA {total_s['gjk']:.2f} s, MPR {total_s['mpr']:.2f} s, "
          f"MPR / GJK {total_s['mpr'] / total_s['gjk']:.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
