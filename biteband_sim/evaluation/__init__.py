"""Studies that run many simulated attempts: success tables, stress tests, contact probes, and
the simulator scored against the real robot.

    from biteband_sim.evaluation import TableConfig, run_success_table
    table = run_success_table(TableConfig(foods=("apple",), trials=10, workers=2))

Modules: ``trials`` (one attempt as a pure function of its spec), ``success_table``,
``stress``, ``pre_puncture`` (per-step contact probe), ``proportions`` (Wilson intervals),
``compare`` (two tables, Fisher's exact test), ``noise_floor`` (the MAE a perfect simulator
would score), ``pooled``, ``by_background`` and ``real_reference`` (scores against the real
rows), ``cli``. Names resolve lazily, so importing this package does not import MuJoCo.
"""

from __future__ import annotations

from biteband_sim._lazy import lazy_exports

_EXPORTS = {
    "TrialSpec": "biteband_sim.evaluation.trials",
    "run_trial": "biteband_sim.evaluation.trials",
    "SuccessTable": "biteband_sim.evaluation.success_table",
    "TableConfig": "biteband_sim.evaluation.success_table",
    "format_table": "biteband_sim.evaluation.success_table",
    "run_success_table": "biteband_sim.evaluation.success_table",
    "StressConfig": "biteband_sim.evaluation.stress",
    "run_stress": "biteband_sim.evaluation.stress",
    "PrePuncture": "biteband_sim.evaluation.pre_puncture",
    "probe_trial": "biteband_sim.evaluation.pre_puncture",
    "wilson_interval": "biteband_sim.evaluation.proportions",
    "Comparison": "biteband_sim.evaluation.compare",
    "compare_tables": "biteband_sim.evaluation.compare",
    "fisher_exact_p": "biteband_sim.evaluation.compare",
    "format_comparison": "biteband_sim.evaluation.compare",
    "load_table": "biteband_sim.evaluation.compare",
    "Floor": "biteband_sim.evaluation.noise_floor",
    "RealCell": "biteband_sim.evaluation.noise_floor",
    "cells_with_real_data": "biteband_sim.evaluation.noise_floor",
    "format_floor": "biteband_sim.evaluation.noise_floor",
    "perfect_simulator_floor": "biteband_sim.evaluation.noise_floor",
    "perfect_draws": "biteband_sim.evaluation.noise_floor",
    "agreeing_foods": "biteband_sim.evaluation.noise_floor",
    "pool_tables": "biteband_sim.evaluation.pooled",
    "BackgroundScore": "biteband_sim.evaluation.by_background",
    "score_backgrounds": "biteband_sim.evaluation.by_background",
    "CrossBackground": "biteband_sim.evaluation.real_reference",
    "cross_background": "biteband_sim.evaluation.real_reference",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
