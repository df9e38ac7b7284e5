"""Run an experiment end to end: validate, claim the run folder, run every trial, summarise.

    from biteband_sim.online import exp1_config, run_experiment
    summary = run_experiment(exp1_config(seeds=3), Path("runs/exp1"), workers=2)

Trials (learner x seed index) run in worker processes (``biteband_sim.worker_pool.map_trials``,
spawn pool); each is a pure function of its job, so the attempts table does not depend on the
number of workers. A pretrained theta (Experiment 2) is made once per learner before the
trials, the fits spread over the workers, and kept under ``trials/pretrain/`` for every trial to load
(``online.pretrain``). The run folder receives ``config.json`` first (it claims the folder), then
each finished trial under ``trials/`` (``online.trial_cache``: what ``resume`` picks up after an
interruption), then ``attempts.parquet``, ``summary.json`` and the figures, each written
atomically; ``trials/`` goes once they are written.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import biteband_sim
from biteband_sim.online.best_sets import BestSetTable, load_best_sets
from biteband_sim.online.config import ExperimentConfig, canonical_key, file_sha256
from biteband_sim.online.defaults import POSTHOC
from biteband_sim.online.errors import ExperimentInputError
from biteband_sim.online.run_folder import (FORMAT_NAME, FORMAT_VERSION, check_run_folder,
                                           remove_debris, write_json)
from biteband_sim.online.learner_names import pretrain_learner
from biteband_sim.online.trial import TrialJob, TrialResult, run_pretraining, run_trial
from biteband_sim.online.trial_cache import TrialCache
from biteband_sim.worker_pool import LOCAL, Backend, map_trials

SEEDING = ("world(food, generation) = SeedSequence(seed, spawn_key=(0, seed_index, FOOD_NAMES.index(food), "
           "generation)); policy = SeedSequence(seed, spawn_key=(1, LEARNERS.index(kind), seed_index)); "
           "pretraining subsample = SeedSequence(seed, spawn_key=(2,)); statistics = spawn_key (3, k); "
           "bandit warm start: row order = spawn_key (4, 0), the learner's draws = spawn_key "
           "(4, 1, LEARNERS.index(kind)), once per learner (kind: linucb for linucb_a<alpha>)")
RECORDED_SEED_INDEX = 0  # --record-dir records every try of seed index 0 of each learner


def check_inputs(config: ExperimentConfig) -> tuple[BestSetTable, dict[str, Any]]:
    """Fail before any work on a missing or mismatched input; returns the best sets and the
    input fingerprints (paths and sha256) for config.json.

    Raises:
        ExperimentInputError, FeaturizerError: see the messages.
    """
    if not Path(config.checkpoint).is_file():
        raise ExperimentInputError(f"checkpoint {config.checkpoint} does not exist (train one with "
                                   "biteband train-featurizer, or pass --checkpoint PATH)")
    from biteband_sim.online.trial import load_featurizer

    featurizer = load_featurizer(config.checkpoint)  # refuses a corrupt file, in one line
    inputs: dict[str, Any] = {
        "checkpoint": {"path": config.checkpoint, "sha256": file_sha256(config.checkpoint),
                       "dim": featurizer.dim,
                       "excluded_foods": list(featurizer.meta.excluded_foods)},
    }
    if config.logged is not None and config.pretrain_foods:
        if not Path(config.logged).is_file():
            raise ExperimentInputError(f"logged data set {config.logged} does not exist (export it "
                                       "with biteband export-features, or pass --logged PATH)")
        inputs["logged"] = {"path": config.logged, "sha256": file_sha256(config.logged)}
    if POSTHOC in config.learners:
        from biteband_sim.online.haptic import haptic_model

        haptic_model(config)  # refuses a data set without haptic features, in one line
        assert config.logged is not None
        inputs["logged"] = {"path": config.logged, "sha256": file_sha256(config.logged)}
    best = load_best_sets(config.best_sets)
    best.require(config.foods)
    inputs["best_set_table"] = {"path": best.path, "sha256": best.sha256, "provenance": best.provenance}
    return best, inputs


# Config fields added after run folders were written, and the values those folders had: at
# such a value a field stays out of the key, so an earlier folder keeps its identity (Exp. 1:
# no warm start; Exp. 2: the full-feedback one).
LATER_FIELDS: dict[str, tuple[object, ...]] = {"warm_start": (None, "full"), "pretrain_rounds": (None,)}


def experiment_key(config: ExperimentConfig, inputs: dict[str, Any]) -> str:
    """The identity of a run: config plus the content hashes of its inputs (paths aside)."""
    cfg = config.to_dict()
    for name in ("checkpoint", "logged", "best_sets"):
        cfg.pop(name, None)
    for name, earlier in LATER_FIELDS.items():
        if cfg.get(name) in earlier:
            cfg.pop(name)
    hashes = {k: v["sha256"] for k, v in inputs.items()}
    return canonical_key({"config": cfg, "inputs": hashes})


def run_experiment(config: ExperimentConfig, out: Path, workers: int = 1, force: bool = False,
                   record_dir: Path | None = None, progress: bool = True,
                   command: str | None = None, resume: bool = False,
                   resume_any_code: bool = False, backend: Backend = LOCAL) -> dict[str, Any]:
    """Run ``config`` into the run folder ``out``; returns the summary (also in summary.json).

    With ``resume``, the trials an interrupted run of the same experiment finished are reused
    and only the others run; a run already complete is returned as it is. A folder written by
    other code (``config.json`` → ``code``: package version and source hash) is refused unless
    ``resume_any_code``.

    Raises:
        ExperimentInputError, FeaturizerError: a missing or mismatched input.
        RunFolderError: ``out`` holds another experiment, this one without ``force`` or
            ``resume``, or (``resume``) a run of other code without ``resume_any_code``.
        OutputPathError: ``out`` or ``record_dir`` cannot be written.
        ConfigError: ``workers < 1``.
    """
    from biteband_sim.errors import ConfigError, OutputPathError

    if workers < 1:
        raise ConfigError(f"workers must be >= 1, got {workers}")
    if record_dir is not None and not Path(record_dir).is_dir():
        raise OutputPathError(f"--record-dir {record_dir} does not exist")
    best, inputs = check_inputs(config)
    key = experiment_key(config, inputs)
    out = Path(out)
    code_fields = check_run_folder(out, key, force, resume and not force, resume_any_code)
    cache = TrialCache(out, key)
    for folder in (out, cache.folder):
        remove_debris(folder)  # temp files of writes a killed run did not finish
    if resume and not force and (out / "attempts.parquet").is_file() \
            and (out / "summary.json").is_file():
        cache.clear()  # a run killed after its results, before its trials went
        return json.loads((out / "summary.json").read_text())  # complete: nothing to resume
    if not resume or force:
        cache.clear()
    for stale in ("attempts.parquet", "summary.json"):
        (out / stale).unlink(missing_ok=True)  # a forced rerun never leaves old results beside new config
    _write_config(out, config, key, inputs, command, record_dir, code_fields)
    jobs = [TrialJob(config, learner, s,
                     str(record_dir) if record_dir is not None and s == RECORDED_SEED_INDEX else None,
                     _pretrain_store(config, cache, learner))
            for learner in config.learners for s in range(config.seeds)]
    results, wall_s, resumed = _run_trials(config, jobs, cache, workers, progress, backend)
    summary = _write_results(config, out, results, best, workers, wall_s, resumed)
    cache.clear()
    return summary


def _write_config(out: Path, config: ExperimentConfig, key: str, inputs: dict[str, Any],
                  command: str | None, record_dir: Path | None,
                  code_fields: dict[str, Any]) -> None:
    """The run folder's ``config.json``: what the run is (and which code runs it, see
    ``run_folder.check_run_folder``), before any trial runs."""
    write_json(out / "config.json", {
        "format": FORMAT_NAME, "format_version": FORMAT_VERSION, "experiment_key": key,
        "package_version": biteband_sim.__version__, **code_fields, "command": command,
        "config": config.to_dict(), "inputs": inputs, "schedule": list(config.schedule),
        "max_tries": config.max_tries, "seeding": SEEDING,
        "recorded": None if record_dir is None else {"dir": str(record_dir), "seed_index": RECORDED_SEED_INDEX},
    })


def _run_trials(config: ExperimentConfig, jobs: list[TrialJob], cache: TrialCache, workers: int,
                progress: bool, backend: Backend) -> tuple[list[TrialResult], float, int]:
    """Every job's result, in job order (cached trials reused, each fresh one cached as it
    ends); the wall time of the fresh ones [s] and how many were reused."""
    done = {i: r for i, r in enumerate(cache.load(j) for j in jobs) if r is not None}
    todo = [i for i in range(len(jobs)) if i not in done]
    wall0 = time.perf_counter()
    _pretrain_first(config, [jobs[i] for i in todo], workers, progress, backend)
    fresh: list[TrialResult] = map_trials(
        run_trial, [jobs[i] for i in todo], workers, f"{config.experiment} trials", progress,
        unit="trial", on_result=lambda k, result: cache.save(jobs[todo[k]], result),
        chunksize=1, backend=backend)  # trials take tens of seconds: hand them out (and save them) one by one
    wall_s = time.perf_counter() - wall0
    done.update(zip(todo, fresh))
    return [done[i] for i in range(len(jobs))], wall_s, len(jobs) - len(todo)


def _pretrain_store(config: ExperimentConfig, cache: TrialCache, learner: str) -> str | None:
    """Where ``learner``'s pretraining is kept while the run lasts (None: no pretraining)."""
    if not config.pretrain_foods:
        return None
    from biteband_sim.online.pretrain import store_name

    assert config.warm_start is not None  # ExperimentConfig sets it with pretrain_foods
    return str(cache.folder / "pretrain" / store_name(pretrain_learner(learner), config.warm_start))


def _pretrain_first(config: ExperimentConfig, jobs: list[TrialJob], workers: int,
                    progress: bool, backend: Backend) -> None:
    """Make each pretraining the pending ``jobs`` need once, one per worker at a time, before
    the trials: otherwise every worker would make every learner's again. A store already on
    disk (a resumed run: the run folder's key is the run's) is left to the trials, which read
    it; one that does not hold their fit after all is made by each trial afresh, the same."""
    first: dict[str, TrialJob] = {}
    for job in jobs:
        if job.pretrain_store is not None and not Path(job.pretrain_store).is_file():
            first.setdefault(job.pretrain_store, job)
    if first:
        map_trials(run_pretraining, list(first.values()), workers,
                   f"{config.experiment} pretraining", progress, unit="fit", chunksize=1,
                   backend=backend)


def _write_results(config: ExperimentConfig, out: Path, results: list[TrialResult],
                   best: BestSetTable,
                   workers: int, wall_s: float, resumed: int) -> dict[str, Any]:
    """Write ``attempts.parquet``, the figures and ``summary.json``; returns the summary."""
    rows = [row for res in results for row in res.rows]
    from biteband_sim.online.table import write_attempts

    write_attempts(rows, out / "attempts.parquet")
    info = [{"learner": r.learner, "seed": r.seed_index, "completed": r.completed,
             "stop_reason": r.stop_reason, "pretrain_rows": r.pretrain_rows,
             "pretrain_rounds": r.pretrain_rounds,
             "pretrain_action_counts": list(r.pretrain_action_counts),
             "wall_time_s": r.wall_time_s} for r in results]
    from biteband_sim.online.figures import write_figures
    from biteband_sim.online.summary import summarize

    summary = summarize(config, rows, best, info)
    summary["timing"] = {"workers": workers, "wall_time_s": round(wall_s, 2),
                         "trial_wall_time_s": [r.wall_time_s for r in results],
                         "resumed_trials": resumed}
    summary["pretrain_rows"] = results[0].pretrain_rows if results else 0
    figures = write_figures(config, summary, out)
    summary["figures"] = [p.name for p in figures]
    write_json(out / "summary.json", summary)
    return summary
