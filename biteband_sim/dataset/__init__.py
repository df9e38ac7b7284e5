"""The logged-attempt data set: collect simulated skewering attempts, store and read them.

On disk (``biteband_sim.dataset.layout``): ``manifest.json``, ``table/<chunk>.parquet`` (one
row per attempt, ``biteband_sim.dataset.columns``) and ``crops/<chunk>.npz`` (RGB-D crops).
``collect`` (``biteband collect``) writes it append-only and resumable; ``AttemptDataset``
reads it; ``bias`` measures herding vs doubly robust imputation against the counterfactual
ground truth of an ``--all-actions`` collection; ``info`` counts what it holds; ``synthetic``
fabricates one in the real format for tests. ``collect``, ``bias``, ``info`` and
``synthetic`` resolve lazily (the CLI's parser imports this package).
"""

from __future__ import annotations

from biteband_sim._lazy import lazy_exports
from biteband_sim.bandit.errors import DatasetError
from biteband_sim.dataset.layout import FORMAT_NAME, FORMAT_VERSION
from biteband_sim.dataset.reader import AttemptDataset

_EXPORTS = {
    "CollectConfig": "biteband_sim.dataset.collect",
    "CollectReport": "biteband_sim.dataset.collect",
    "collect": "biteband_sim.dataset.collect",
    "format_bias": "biteband_sim.dataset.bias",
    "measure_bias": "biteband_sim.dataset.bias",
    "format_summary": "biteband_sim.dataset.info",
    "summarize": "biteband_sim.dataset.info",
    "write_synthetic": "biteband_sim.dataset.synthetic",
}

__all__ = sorted(["FORMAT_NAME", "FORMAT_VERSION", "AttemptDataset", "DatasetError", *_EXPORTS])
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
