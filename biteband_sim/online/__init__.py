"""Online learning of skewering strategies in the physics: the paper's Experiments 1 and 2
(Gordon et al., IROS 2020, Sec. IV-B and V, Figs. 6-8).

    from biteband_sim.online import exp1_config, run_experiment
    summary = run_experiment(exp1_config(seeds=3), Path("runs/exp1"), workers=2)

Modules, one concept each: ``defaults`` (every default: checkpoints, data, PAPER_16,
hyper-parameters), ``seeding`` (the SeedSequence tree), ``learner_names`` (the six kinds and
LinUCB's ``linucb_a<alpha>`` sweep), ``learners`` (the policies by name), ``schedule``,
``worlds`` (one persistent Simulator per food), ``loop`` (Algorithm 1), ``trial`` (one learner
x seed as a pure job), ``pretrain`` (Experiment 2's warm start: bandit or full feedback),
``best_sets`` and ``convergence`` (the Fig. 6 metrics), ``summary`` (its intervals and
paired tests come from ``biteband_sim.stats``), ``table`` (attempts.parquet), ``run_folder``,
``figures``, ``recording``,
``experiment`` (end to end), ``cli``. See ``docs/experiments.md``. Names resolve lazily so the
CLI parser does not import MuJoCo or torch.
"""

from __future__ import annotations

from biteband_sim._lazy import lazy_exports

_EXPORTS = {
    "ExperimentConfig": "biteband_sim.online.config",
    "exp1_config": "biteband_sim.online.config",
    "exp2_config": "biteband_sim.online.config",
    "run_experiment": "biteband_sim.online.experiment",
    "run_online": "biteband_sim.online.loop",
    "AttemptRow": "biteband_sim.online.loop",
    "TrialLog": "biteband_sim.online.loop",
    "FoodWorlds": "biteband_sim.online.worlds",
    "TrialJob": "biteband_sim.online.trial",
    "run_trial": "biteband_sim.online.trial",
    "BestSet": "biteband_sim.online.best_sets",
    "BestSetTable": "biteband_sim.online.best_sets",
    "load_best_sets": "biteband_sim.online.best_sets",
    "convergence": "biteband_sim.online.convergence",
    "LearnerParams": "biteband_sim.online.learners",
    "make_policy": "biteband_sim.online.learners",
    "RunFolderError": "biteband_sim.online.errors",
    "ExperimentInputError": "biteband_sim.online.errors",
    "PAPER_16": "biteband_sim.online.defaults",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
