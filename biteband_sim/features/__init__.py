"""The SPANet-like featurizer: an RGBD crop -> phi(x), the bandit's context (Gordon et al.,
IROS 2020, Sec. III-A; Feng et al., ISRR 2019). The only subpackage that imports torch.

    from biteband_sim.features import Featurizer
    phi = Featurizer.load("models/NAME.pt").featurize(ctx)   # (d,) float32

Modules: ``model`` (the network), ``targets`` (doubly robust targets, masked MSE), ``train``
(the training run), ``checkpoint`` (save/load), ``card`` (model cards), ``featurize``
(``Featurizer``), ``export`` (a data set's features as the learner's ``LoggedDataset``),
``synthetic`` (a drawn data set for tests and benchmarks), ``cli`` (the subcommands).
See ``docs/featurizer.md``. Names are resolved lazily so that importing this package (for the
CLI's parser, say) does not import torch.
"""

from __future__ import annotations

from biteband_sim._lazy import lazy_exports

_EXPORTS = {
    "FeaturizerError": "biteband_sim.features.errors",
    "TrainingDataError": "biteband_sim.features.errors",
    "ModelConfig": "biteband_sim.features.model",
    "SpanetLike": "biteband_sim.features.model",
    "TrainConfig": "biteband_sim.features.train",
    "TrainResult": "biteband_sim.features.train",
    "train_featurizer": "biteband_sim.features.train",
    "CheckpointMeta": "biteband_sim.features.checkpoint",
    "save_checkpoint": "biteband_sim.features.checkpoint",
    "load_checkpoint": "biteband_sim.features.checkpoint",
    "write_model_card": "biteband_sim.features.card",
    "Featurizer": "biteband_sim.features.featurize",
    "feature_checksum": "biteband_sim.features.featurize",
    "export_features": "biteband_sim.features.export",
    "save_compact": "biteband_sim.features.export",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
