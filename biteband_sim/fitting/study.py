"""A calibration study: its folder, its identity, and the loop that evaluates points.

The study folder (``--out DIR``) holds:

- ``config.json``: the study's identity (foods, backgrounds, strategies, fitted parameters and
  ranges, sampler, the model's trials and seed, the real counts it is scored on), the code that
  runs it (``code_version``) and the options that do not change results (target evaluations);
- ``optuna.journal``: the Optuna study (``JournalStorage``), so a fit survives an interruption;
- ``evaluations.jsonl`` / ``evaluations.csv``: every evaluated point (``evaluations``);
- ``best.json``: the point of largest log-likelihood; ``search.png``, ``parameters.png``;
- ``running/``: the finished trials of the evaluation in progress (gone when it finishes).

Policy, checked before any work: a folder with a study and neither ``resume`` nor ``force`` is
refused naming both; ``force`` deletes the study's files and starts over; ``resume`` refuses a
study of another identity or of other code, and otherwise keeps every finished evaluation,
re-runs the one in progress (its finished trials reused) and runs the rest. The first point of a
new study is today's physics (every parameter at its default) when the ranges hold it.
"""

from __future__ import annotations

import hashlib
import json
import shutil
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from biteband_sim.atomic import remove_temp_files, write_text_atomic
from biteband_sim.code_version import CodeIdentity, code_identity
from biteband_sim.errors import ConfigError
from biteband_sim.fitting.cells import RealCounts, make_cells
from biteband_sim.fitting.errors import CalibrationError
from biteband_sim.fitting.evaluations import (Evaluation, append_evaluation, best_evaluation,
                                              evaluations_csv, read_evaluations)
from biteband_sim.fitting.model import CellModel
from biteband_sim.fitting.search import SearchSpace, check_sampler, import_optuna, make_sampler
from biteband_sim.runner.physics_params import PARAMETERS, PhysicsParams

FORMAT_NAME = "biteband-calibration"
FORMAT_VERSION = 1
STUDY_NAME = "calibration"
CONFIG, JOURNAL, LOG, CSV, BEST, RUNNING = ("config.json", "optuna.journal", "evaluations.jsonl",
                                            "evaluations.csv", "best.json", "running")
PLOTS = ("search.png", "parameters.png")
STUDY_FILES = (CONFIG, JOURNAL, LOG, CSV, BEST, *PLOTS, "cv.json", "cv.md")


@dataclass(frozen=True)
class StudyConfig:
    """What a study fits and how long it runs.

    Attributes:
        space: the fitted parameters and their ranges.
        sampler: ``tpe`` or ``cmaes``.
        seed: the sampler's seed (the model carries the trials' seed).
        evaluations: the number of points to evaluate in all (may grow on a resume).
    """

    space: SearchSpace
    sampler: str = "tpe"
    seed: int = 0
    evaluations: int = 50

    def __post_init__(self) -> None:
        check_sampler(self.sampler)
        if self.evaluations < 1:
            raise ConfigError(f"evaluations must be >= 1, got {self.evaluations}")


def study_identity(config: StudyConfig, model: CellModel, real: RealCounts) -> dict[str, Any]:
    """What determines a study's evaluations (not how many: that may grow)."""
    return {"space": config.space.to_json_dict(), "sampler": config.sampler,
            "sampler_seed": config.seed, "model": model.identity, "real": real.to_json_list()}


def identity_key(identity: dict[str, Any]) -> str:
    text = json.dumps(identity, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


class StudyFolder:
    """The files of one study folder and the resume policy (module docstring)."""

    def __init__(self, root: Path) -> None:
        self.root = Path(root)

    def path(self, name: str) -> Path:
        return self.root / name

    def has_study(self) -> bool:
        return self.path(CONFIG).exists()

    def open(self, identity: dict[str, Any], config: StudyConfig, resume: bool,
             force: bool) -> None:
        """Apply the policy; (re)write ``config.json``.

        Raises:
            CalibrationError: see the module docstring.
        """
        if self.root.exists() and not self.root.is_dir():
            raise CalibrationError(f"{self.root} is not a folder")
        if self.has_study() and force:
            self.clear()
        elif self.has_study():
            if not resume:
                raise CalibrationError(f"{self.root} holds a calibration study: pass --resume "
                                       "to continue it or --force to start over")
            self._check_same(identity)
        self.root.mkdir(parents=True, exist_ok=True)
        for name in STUDY_FILES:
            remove_temp_files(self.path(name))
        write_text_atomic(self.path(CONFIG), json.dumps(
            {"format": FORMAT_NAME, "format_version": FORMAT_VERSION,
             "identity_key": identity_key(identity), "identity": identity,
             "code": code_identity().to_json_dict(), "evaluations": config.evaluations},
            indent=1) + "\n")

    def clear(self) -> None:
        """Delete the study's files (nothing else in the folder)."""
        for name in STUDY_FILES:
            self.path(name).unlink(missing_ok=True)
        self.path(JOURNAL + ".lock").unlink(missing_ok=True)
        shutil.rmtree(self.path(RUNNING), ignore_errors=True)

    def read_config(self) -> dict[str, Any]:
        """``config.json``.

        Raises:
            CalibrationError: missing, unreadable or not a study's.
        """
        try:
            data = json.loads(self.path(CONFIG).read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as exc:
            raise CalibrationError(f"{self.root} has no readable {CONFIG} (is it a study "
                                   f"folder of 'biteband calibrate'?): {exc}") from None
        if not isinstance(data, dict) or data.get("format") != FORMAT_NAME:
            raise CalibrationError(f"{self.path(CONFIG)} is not a {FORMAT_NAME} file")
        return data

    def _check_same(self, identity: dict[str, Any]) -> None:
        old = self.read_config()
        if old.get("identity_key") != identity_key(identity):
            was = old.get("identity", {})
            differ = sorted(k for k in {*was, *identity} if was.get(k) != identity.get(k))
            raise CalibrationError(f"{self.root} holds a study of another configuration "
                                   f"(differs in: {', '.join(differ)}); pass --force to start "
                                   "over, or use another --out")
        recorded = CodeIdentity.from_json_dict(old.get("code"))
        current = code_identity()
        if recorded is None or not recorded.same_code(current):
            label = "unknown code" if recorded is None else recorded.label()
            raise CalibrationError(f"{self.root} was evaluated by other code, {label}, this is "
                                   f"{current.label()}: its points are not comparable; pass "
                                   "--force to start over, or use another --out")

    def load_evaluations(self) -> list[Evaluation]:
        return read_evaluations(self.path(LOG))

    def write_tables(self, evaluations: Sequence[Evaluation]) -> None:
        """``evaluations.csv`` and ``best.json``, atomically."""
        write_text_atomic(self.path(CSV), evaluations_csv(evaluations))
        best = best_evaluation(evaluations)
        write_text_atomic(self.path(BEST), json.dumps(
            {"index": best.index, "trial": best.trial, "params": best.params,
             "log_likelihood": best.log_likelihood, "mae": best.mae,
             "food_log_likelihoods": best.food_log_likelihoods(),
             "evaluations": len(evaluations)}, indent=1) + "\n")


def run_study(root: Path, config: StudyConfig, model: CellModel, real: RealCounts,
              resume: bool = False, force: bool = False, plots: bool = True) -> list[Evaluation]:
    """Evaluate points until the study has ``config.evaluations``; returns them all.

    Raises:
        CalibrationError: the folder policy (module docstring).
    """
    import_optuna()  # before the folder is touched: a missing Optuna leaves nothing behind
    folder = StudyFolder(root)
    folder.open(study_identity(config, model, real), config, resume, force)
    study = _optuna_study(folder, config)
    evaluations = folder.load_evaluations()
    pending = _reconcile(study, evaluations, config.space)
    while len(evaluations) < config.evaluations:
        trial, fitted = pending if pending is not None else _ask(study, config, len(evaluations))
        pending = None
        params = PhysicsParams.from_dict(fitted)
        counts = model.simulate(params, real.keys, folder.path(RUNNING))
        evaluation = Evaluation(len(evaluations), trial, params.to_dict(),
                                make_cells(real, counts))
        append_evaluation(folder.path(LOG), evaluation)
        study.tell(trial, evaluation.log_likelihood)
        evaluations.append(evaluation)
        folder.write_tables(evaluations)
        shutil.rmtree(folder.path(RUNNING), ignore_errors=True)
    if plots:
        from biteband_sim.fitting.plots import write_plots

        write_plots(root, evaluations, config.space)
    return evaluations


def _optuna_study(folder: StudyFolder, config: StudyConfig) -> Any:
    optuna = import_optuna()
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = JournalStorage(JournalFileBackend(str(folder.path(JOURNAL))))
    new = not any(s.study_name == STUDY_NAME for s in storage.get_all_studies())
    study = optuna.create_study(storage=storage, study_name=STUDY_NAME, direction="maximize",
                                load_if_exists=True)
    if new and config.space.contains_defaults():
        study.enqueue_trial({n: PARAMETERS[n].default for n in config.space.names})
    return study


def _ask(study: Any, config: StudyConfig, done: int) -> tuple[int, dict[str, float]]:
    """A new trial and the fitted values it suggests, from a sampler seeded by ``done``."""
    study.sampler = make_sampler(config.sampler, config.seed, done)
    trial = study.ask()
    return trial.number, config.space.suggest(trial)


def _reconcile(study: Any, evaluations: Sequence[Evaluation],
               space: SearchSpace) -> tuple[int, dict[str, float]] | None:
    """Settle the trials an interruption left running: a trial already logged is told its
    value; one with all its parameters is returned to be evaluated again; one without them
    is marked failed (its point was never chosen)."""
    from optuna.trial import TrialState

    logged = {e.trial: e for e in evaluations}
    pending = None
    for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING, TrialState.WAITING)):
        if t.state is TrialState.WAITING:
            continue
        if t.number in logged:
            study.tell(t.number, logged[t.number].log_likelihood)
        elif pending is None and set(space.names) <= set(t.params):
            pending = (t.number, {n: float(t.params[n]) for n in space.names})
        else:
            study.tell(t.number, state=TrialState.FAIL)
    return pending


__all__ = ["BEST", "CONFIG", "CSV", "FORMAT_NAME", "JOURNAL", "LOG", "PLOTS", "RUNNING",
           "StudyConfig", "StudyFolder", "identity_key", "run_study", "study_identity"]
