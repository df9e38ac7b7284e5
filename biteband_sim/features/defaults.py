"""Training defaults, sized for this machine (2 CPU cores; timings in docs/featurizer.md).

A torch-free module, so the CLI can show them in ``--help`` without importing torch.
"""

from __future__ import annotations

DEFAULT_DIM = 2048  # SPANet's penultimate width (Gordon et al. 2020, Sec. IV-A)
DEFAULT_EPOCHS = 6  # 8,000 contexts: ~4.5-8 min with the 2 cores free (docs/featurizer.md)
DEFAULT_BATCH_SIZE = 64
DEFAULT_LEARNING_RATE = 1e-3
DEFAULT_WEIGHT_DECAY = 1e-4
DEFAULT_VAL_FRACTION = 0.15
DEFAULT_NUM_THREADS = 2
DEFAULT_EXPORT_MAX_MB = 20.0  # size cap of an exported feature file (issue 4)
