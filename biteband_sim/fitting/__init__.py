"""Calibration of the global physics parameters by likelihood, and cross-validation over foods.

    biteband calibrate --out study/ --trials 10 --evaluations 60
    biteband cv study/

A study (``study``) evaluates points of the parameter space (``search``; the registry is
``runner.physics_params``), each one a real physics run of the success table on every
background (``physics_model``), scores each cell's real trials by their binomial log-likelihood
(``likelihood``, ``cells``, ``scores``) and keeps every point's per-cell counts
(``evaluations``), so that the cross-validation over foods (``cross_validation``, with the noise
floor of each figure: ``floor``; ``report``) reuses them without simulating. ``model`` holds the
interface and a cheap synthetic stand-in for tests; ``plots`` the search's figures; ``cli`` the
commands. It sits in the evaluation layer, above the success table it runs. Optuna is imported
only when a study runs; names resolve lazily, so importing this package imports neither it nor
MuJoCo.
"""

from __future__ import annotations

from biteband_sim._lazy import lazy_exports

_EXPORTS = {
    "CalibrationError": "biteband_sim.fitting.errors",
    "Cell": "biteband_sim.fitting.cells",
    "RealCounts": "biteband_sim.fitting.cells",
    "calibration_foods": "biteband_sim.fitting.cells",
    "real_counts": "biteband_sim.fitting.cells",
    "cell_log_likelihood": "biteband_sim.fitting.likelihood",
    "Figures": "biteband_sim.fitting.scores",
    "figures": "biteband_sim.fitting.scores",
    "CellModel": "biteband_sim.fitting.model",
    "SyntheticModel": "biteband_sim.fitting.model",
    "PhysicsModel": "biteband_sim.fitting.physics_model",
    "Evaluation": "biteband_sim.fitting.evaluations",
    "read_evaluations": "biteband_sim.fitting.evaluations",
    "SearchSpace": "biteband_sim.fitting.search",
    "SAMPLERS": "biteband_sim.fitting.search",
    "StudyConfig": "biteband_sim.fitting.study",
    "StudyFolder": "biteband_sim.fitting.study",
    "run_study": "biteband_sim.fitting.study",
    "CrossValidation": "biteband_sim.fitting.cross_validation",
    "cross_validate": "biteband_sim.fitting.cross_validation",
    "make_folds": "biteband_sim.fitting.cross_validation",
    "noise_floor": "biteband_sim.fitting.floor",
    "write_report": "biteband_sim.fitting.report",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
