"""One trial (one learner, one seed index) as a pure function, for the worker pool.

``run_trial(TrialJob)`` builds the learner from its seed, pretrains it if the experiment says
so (``pretrain``: the learner's own bandit warm start, or the shared full-feedback fit; the
``posthoc`` learner starts from LinUCB's and gets its haptic model, ``online.haptic``), builds
the trial's per-food worlds and runs the online loop. The featurizer and the
pretrained oracle are loaded once per process; ``run_pretraining(TrialJob)`` makes the
pretraining alone, into the file the job names, so that the experiment makes each one once. Results depend only on the job, never on the
process or the number of workers.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from biteband_sim.online.config import ExperimentConfig
from biteband_sim.online.defaults import POSTHOC
from biteband_sim.online.learner_names import pretrain_learner
from biteband_sim.online.learners import make_policy
from biteband_sim.online.seeding import policy_generator

_FEATURIZERS: dict[str, Any] = {}


@dataclass(frozen=True)
class TrialJob:
    config: ExperimentConfig
    learner: str
    seed_index: int
    record_dir: str | None = None  # recordings of this trial's attempts go here (None: none)
    pretrain_store: str | None = None  # the file its pretrained oracle is kept in (None: none)


@dataclass(frozen=True)
class TrialResult:
    learner: str
    seed_index: int
    rows: list[dict[str, Any]]
    completed: bool
    stop_reason: str
    pretrain_rows: int
    wall_time_s: float
    pretrain_rounds: int = 0  # rounds of the bandit warm start (0: full-feedback or none)
    pretrain_action_counts: tuple[int, ...] = ()  # (K,) tries per action in the pretraining


def load_featurizer(path: str) -> Any:
    """The checkpoint's ``Featurizer``, loaded once per process, torch on one thread."""
    if path not in _FEATURIZERS:
        import torch

        from biteband_sim.features import Featurizer

        torch.set_num_threads(1)  # one trial per core; results do not depend on the count
        _FEATURIZERS.clear()
        _FEATURIZERS[path] = Featurizer.load(path)
    return _FEATURIZERS[path]


def _haptic_model(config: ExperimentConfig, learner: str) -> Any:
    """The ``posthoc`` learner's haptic model; None for the others."""
    if learner != POSTHOC:
        return None
    from biteband_sim.online.haptic import haptic_model

    return haptic_model(config)


def _pretraining(job: TrialJob, dim: int) -> Any:
    """The job's ``Pretraining`` (``online.pretrain``, kept in ``job.pretrain_store`` when it
    names one); None when the experiment pretrains nothing."""
    cfg = job.config
    if not cfg.pretrain_foods:
        return None
    from biteband_sim.online.pretrain import pretrain

    assert cfg.logged is not None and cfg.warm_start is not None  # ExperimentConfig sees to both
    return pretrain(cfg.logged, cfg.pretrain_foods, cfg.pretrain_rows, cfg.seed, dim,
                    pretrain_learner(job.learner), cfg.params, cfg.warm_start,
                    cfg.pretrain_rounds, job.pretrain_store)


def run_pretraining(job: TrialJob) -> int:
    """Make (or find) the job's pretraining and keep it in ``job.pretrain_store``, so that its
    trials load it; returns the rows it saw. For the worker pool, before the trials."""
    fit = _pretraining(job, load_featurizer(job.config.checkpoint).dim)
    return 0 if fit is None else int(fit.rows)


def run_trial(job: TrialJob) -> TrialResult:
    """Run one trial; raises what the loop raises (typed ``BitebandError`` on bad input)."""
    from biteband_sim.online.loop import run_online
    from biteband_sim.online.worlds import FoodWorlds

    wall0 = time.perf_counter()
    cfg = job.config
    featurizer = load_featurizer(cfg.checkpoint)
    policy = make_policy(job.learner, featurizer.dim, cfg.params,
                         policy_generator(cfg.seed, job.learner, job.seed_index),
                         _haptic_model(cfg, job.learner))
    fit = _pretraining(job, featurizer.dim)
    if fit is not None:
        from biteband_sim.online.pretrain import install_oracle

        install_oracle(policy, fit.oracle)
    worlds = FoodWorlds(cfg.seed, job.seed_index, cfg.stuck_discards, background=cfg.background)
    hook = None
    if job.record_dir is not None:
        from biteband_sim.online.recording import LearnerRecording

        hook = LearnerRecording(job.record_dir, job.learner, job.seed_index)
    try:
        log = run_online(policy, featurizer.featurize, worlds, cfg.schedule, cfg.max_tries, hook)
    finally:
        worlds.close()
    rows = [{"learner": job.learner, "seed": job.seed_index, **r.to_row()} for r in log.rows]
    return TrialResult(job.learner, job.seed_index, rows, log.completed, log.stop_reason,
                       0 if fit is None else fit.rows, round(time.perf_counter() - wall0, 3),
                       0 if fit is None else fit.rounds, () if fit is None else fit.action_counts)
