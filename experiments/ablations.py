"""Does each mechanism added for particular cells earn its place? Its held-out log-likelihood.

    MUJOCO_GL=egl python experiments/ablations.py --study runs/cal/fixed
        [--evaluation best] [--mechanisms all] [--workers 2] [--out runs/ablations.json]

Six mechanisms of the physics were added because they moved particular cells of the bare-plate
table (issue 30, point 4). Five stay: the lettuce vein, the arch's give, the bearing couple, the
TA aim and the leaf die; the sixth, the torn slot's grip at 0.5, lost and was taken back to
0.15 (docs/validation.md). Each is switched off here exactly as if it had never
been added (``MECHANISMS``: a textual edit of the package, exported with ``git archive`` from
HEAD into a temporary folder with this checkout's compiled hot loop copied in, so the switch
reaches worker processes and the compiled loop alike). The cells it can act on (its foods and
strategies, on every background of the study) are then run at one evaluated point of a
calibration study, with the study's seed and trial count (common random numbers: the same
trial seeds as the study's own simulations, which are the mechanism-on side).

A mechanism has no parameter of its own, so in a cross-validation over foods it changes only
the predicted cells: its effect on a held-out food's log-likelihood is the difference printed
here, to first order (each fold's point was chosen on the other foods with the mechanism on;
with it off the choice could move, which this does not re-run). A mechanism stays if the
summed log-likelihood of its cells is higher with it (``delta`` > 0), beside the spread of that
difference that the trial counts alone give (``noise_sd``: the real counts' binomial spread
under the mechanism-on rates, summed over the cells).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from io import BytesIO
from pathlib import Path

import numpy as np

from biteband_sim.atomic import write_text_atomic
from biteband_sim.fitting.evaluations import Evaluation, best_evaluation
from biteband_sim.fitting.likelihood import cell_log_likelihood, predicted_rate
from biteband_sim.fitting.study import StudyFolder

REPO = Path(__file__).resolve().parent.parent
ALL = "all"


@dataclass(frozen=True)
class Mechanism:
    """One mechanism and how to switch it off.

    Attributes:
        name: its short name.
        what: one line on what it does.
        edits: ``(path, old, new)`` replacements; each ``old`` must occur exactly once.
        foods: the foods it can act on (None: every food).
        actions: the strategies it can act on (None: every strategy).
        backgrounds: the backgrounds it can act on (None: every background).
    """

    name: str
    what: str
    edits: tuple[tuple[str, str, str], ...]
    foods: tuple[str, ...] | None = None
    actions: tuple[str, ...] | None = None
    backgrounds: tuple[str, ...] | None = None


MECHANISMS: dict[str, Mechanism] = {m.name: m for m in (
    Mechanism("vein", "lettuce's vein: a thicker strip along the leaf that the tines pierce",
              (("biteband_sim/foods/shapes.py",
                "vein_m: tuple[float, float] = LETTUCE_VEIN_M,",
                "vein_m: tuple[float, float] | None = None,"),),
              foods=("lettuce",)),
    Mechanism("arch_give", "an arched strip's crown gives, so more tines share the push",
              (("biteband_sim/foods/library.py",
                "self.spec.modulus_pa(ripeness)) if self.spec.arches else 0.0)",
                "self.spec.modulus_pa(ripeness)) if False else 0.0)"),),
              foods=("bell_pepper",)),
    Mechanism("bearing_couple", "a moment about the tine row loads the channels' bearing",
              (("biteband_sim/physics/skewer.py", "BEARING_COUPLE_FACTOR = 3.0",
                "BEARING_COUPLE_FACTOR = 0.0"),)),
    Mechanism("ta_aim", "TA aims short of the centre, at the item's top, along its tines",
              (("biteband_sim/primitives/plan.py",
                "        aim = center - TA_AIM_SHORT_M * across\n        aim[2] = item_top_z_m\n",
                ""),),
              actions=("TA-0", "TA-90")),
    Mechanism("leaf_die", "a leaf on the lettuce bed is punched through as over a die",
              (("biteband_sim/physics/skewer.py",
                "        self._soft_supports: list[int] = []\n        if item.sheet:\n",
                "        self._soft_supports: list[int] = []\n        if False:\n"),),
              foods=("kale", "lettuce", "spinach"), backgrounds=("lettuce",)),
)}


def export_without(mechanism: Mechanism, into: Path) -> Path:
    """HEAD exported into ``into`` with ``mechanism`` switched off and this checkout's compiled
    hot loop copied in; returns the exported root.

    Raises:
        SystemExit: an edit whose text is not found exactly once (the code moved on).
    """
    tar = subprocess.run(["git", "-C", str(REPO), "archive", "HEAD"], check=True,
                         capture_output=True).stdout
    with tarfile.open(fileobj=BytesIO(tar)) as archive:
        archive.extractall(into, filter="data")
    for path, old, new in mechanism.edits:
        target = into / path
        text = target.read_text()
        if text.count(old) != 1:
            raise SystemExit(f"ablations: {mechanism.name}: the text to switch off is not in "
                             f"{path} exactly once; update MECHANISMS")
        target.write_text(text.replace(old, new))
    for lib in (REPO / "biteband_sim" / "physics").glob("_hot_loop*.so"):
        shutil.copy2(lib, into / "biteband_sim" / "physics" / lib.name)
    return into


def _cells_of(mechanism: Mechanism, evaluation: Evaluation) -> list:
    return [c for c in evaluation.cells
            if (mechanism.foods is None or c.food in mechanism.foods)
            and (mechanism.actions is None or c.action in mechanism.actions)
            and (mechanism.backgrounds is None or c.background in mechanism.backgrounds)]


def _run_table(root: Path, foods: Sequence[str], actions: Sequence[str], background: str,
               config: dict, params: dict, workers: int) -> dict:
    model = config["identity"]["model"]
    physics = [f"--physics={k}={v!r}" for k, v in params.items()]
    fixes = ["--contact-fixes"] if model.get("contact_fixes") else []
    cmd = [sys.executable, "-m", "biteband_sim", "success-table", "--foods", ",".join(foods),
           "--actions", ",".join(actions), "--background", background, "--trials",
           str(model["trials"]), "--seed", str(model["seed"]),
           "--workers", str(workers), "--json", "--no-progress", *physics, *fixes]
    env = {**os.environ, "PYTHONPATH": str(root)}
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env, cwd=root)
    return json.loads(out.stdout)


def ablate(mechanism: Mechanism, evaluation: Evaluation, config: dict, workers: int) -> dict:
    """The mechanism's cells with it on (the study's) and off (run now), and their scores."""
    cells = _cells_of(mechanism, evaluation)
    off: dict[tuple[str, str, str], tuple[int, int]] = {}
    with tempfile.TemporaryDirectory(prefix=f"ablation-{mechanism.name}-") as tmp:
        root = export_without(mechanism, Path(tmp))
        for background in dict.fromkeys(c.background for c in cells):
            here = [c for c in cells if c.background == background]
            foods = tuple(dict.fromkeys(c.food for c in here))
            actions = tuple(dict.fromkeys(c.action for c in here))
            table = _run_table(root, foods, actions, background, config, evaluation.params,
                               workers)
            for c in here:
                outcomes = table["outcomes"][c.food][c.action]
                s = outcomes.get("success", 0)
                off[(c.food, c.background, c.action)] = (s, s + outcomes.get("failure", 0))
    return _score(mechanism, cells, off)


def _score(mechanism: Mechanism, cells: list, off: dict) -> dict:
    k = np.array([c.real_successes for c in cells])
    n = np.array([c.real_trials for c in cells])
    s_on = np.array([c.sim_successes for c in cells])
    m_on = np.array([c.sim_counted for c in cells])
    s_off = np.array([off[(c.food, c.background, c.action)][0] for c in cells])
    m_off = np.array([off[(c.food, c.background, c.action)][1] for c in cells])
    ll_on = cell_log_likelihood(k, n, s_on, m_on)
    ll_off = cell_log_likelihood(k, n, s_off, m_off)
    p_on, p_off = predicted_rate(s_on, m_on), predicted_rate(s_off, m_off)
    # var of sum_k [k log(p_on/p_off) + (n-k) log((1-p_on)/(1-p_off))] under k ~ Bin(n, p_on)
    step = np.log(p_on / p_off) - np.log((1 - p_on) / (1 - p_off))
    noise_sd = float(np.sqrt(np.sum(n * p_on * (1 - p_on) * step**2)))
    real = k / n
    return {"mechanism": mechanism.name, "what": mechanism.what, "cells": len(cells),
            "log_likelihood_on": float(ll_on.sum()), "log_likelihood_off": float(ll_off.sum()),
            "delta": float(ll_on.sum() - ll_off.sum()), "noise_sd": noise_sd,
            "mae_on": float(np.mean(np.abs(s_on / np.maximum(m_on, 1) - real))),
            "mae_off": float(np.mean(np.abs(s_off / np.maximum(m_off, 1) - real))),
            "moved_cells": int(np.sum((s_on != s_off) | (m_on != m_off))),
            "kept": bool(ll_on.sum() > ll_off.sum())}


def _evaluation(folder: StudyFolder, which: str) -> Evaluation:
    evaluations = folder.load_evaluations()
    if which == "best":
        return best_evaluation(evaluations)
    try:
        return next(e for e in evaluations if e.index == int(which))
    except (ValueError, StopIteration):
        raise SystemExit(f"ablations: --evaluation takes best or an index 0-"
                         f"{len(evaluations) - 1}, got {which!r}") from None


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--study", type=Path, required=True, help="a 'biteband calibrate' folder")
    parser.add_argument("--evaluation", default="best", help="best (default) or an index")
    parser.add_argument("--mechanisms", default=ALL,
                        help=f"comma-separated, or all (default): {', '.join(MECHANISMS)}")
    parser.add_argument("--check", action="store_true",
                        help="run each mechanism's cells with nothing switched off: the study's "
                             "own counts must come back (0 cells moved)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, help="also write the results as JSON (atomically)")
    args = parser.parse_args(argv)
    names = list(MECHANISMS) if args.mechanisms == ALL else args.mechanisms.split(",")
    for name in names:
        if name not in MECHANISMS:
            parser.error(f"unknown mechanism {name!r}; valid: {', '.join(MECHANISMS)}")
    folder = StudyFolder(args.study)
    config = folder.read_config()
    evaluation = _evaluation(folder, args.evaluation)
    print(f"point: evaluation {evaluation.index} of {args.study}: "
          + ", ".join(f"{k} {v:.3g}" for k, v in evaluation.params.items()))
    results = []
    for name in names:
        mechanism = MECHANISMS[name]
        if args.check:
            mechanism = Mechanism(name, "nothing switched off (--check)", (), mechanism.foods,
                                  mechanism.actions, mechanism.backgrounds)
        r = ablate(mechanism, evaluation, config, args.workers)
        results.append(r)
        print(f"{name:15s} {r['cells']:3d} cells  log-lik on {r['log_likelihood_on']:8.2f}  off "
              f"{r['log_likelihood_off']:8.2f}  delta {r['delta']:+7.2f} (noise sd "
              f"{r['noise_sd']:.2f})  MAE on {r['mae_on']:.3f} off {r['mae_off']:.3f}  "
              f"{r['moved_cells']} cells moved  {'kept' if r['kept'] else 'DROP'}", flush=True)
    if args.out is not None:
        doc = {"study": str(args.study), "evaluation": evaluation.index,
               "params": evaluation.params, "results": results}
        write_text_atomic(args.out, json.dumps(doc, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
