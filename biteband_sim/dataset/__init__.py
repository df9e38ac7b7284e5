"""The logged-attempt data set: collect simulated skewering attempts, store and read them.

On disk (``biteband_sim.dataset.layout``): ``manifest.json``, ``table/<chunk>.parquet`` (one
row per attempt, ``biteband_sim.dataset.columns``) and ``crops/<chunk>.npz`` (RGB-D crops).
``collect`` (``biteband collect``) writes it append-only and resumable; ``AttemptDataset``
reads it; ``bias`` measures herding vs doubly robust imputation against the counterfactual
ground truth of an ``--all-actions`` collection.
"""

from __future__ import annotations

from biteband_sim.bandit.errors import DatasetError
from biteband_sim.dataset.layout import FORMAT_NAME, FORMAT_VERSION
from biteband_sim.dataset.reader import AttemptDataset

__all__ = ["FORMAT_NAME", "FORMAT_VERSION", "AttemptDataset", "DatasetError"]
