"""Where the tuning tools get their logged data set.

Resolution order for ``resolve_dataset(spec)``:

1. ``spec`` is a path: that file (``.npz`` or ``.parquet``, see ``dataset.py``).
2. ``spec`` is ``"synthetic"``: the synthetic log (``synthetic.py``) with ``synthetic_seed``.
3. ``spec`` is None: ``$BITEBAND_LOGGED_DATASET`` if set, else ``DEFAULT_LOGGED_DATASET``
   (relative to the working directory) if that file exists, else the synthetic log.

So once the simulator writes its logged data set to ``data/logged/spanet_no_apple_banana_grape.npz`` (or the
variable points at it), ``biteband tune`` uses it with no flag.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from biteband_sim.bandit.logged_bites import LoggedDataset, load_dataset
from biteband_sim.bandit.synthetic import SyntheticConfig, make_synthetic_log

DEFAULT_LOGGED_DATASET = Path("data/logged/spanet_no_apple_banana_grape.npz")
DATASET_ENV_VAR = "BITEBAND_LOGGED_DATASET"
SYNTHETIC = "synthetic"


def resolve_dataset(spec: str | None, synthetic_seed: int = 0) -> LoggedDataset:
    """The data set named by ``spec`` (see module docstring).

    Raises:
        DatasetError: a named file that is missing or invalid.
    """
    if spec is None:
        env = os.environ.get(DATASET_ENV_VAR)
        if env:
            return load_dataset(env)
        if DEFAULT_LOGGED_DATASET.is_file():
            return load_dataset(DEFAULT_LOGGED_DATASET)
        spec = SYNTHETIC
    if spec == SYNTHETIC:
        log = make_synthetic_log(SyntheticConfig(), np.random.default_rng(synthetic_seed))
        return log.dataset
    return load_dataset(spec)
