"""Featurizer checkpoints: the network's weights plus everything needed to trust them.

A checkpoint is a ``torch.save`` file (a zip) holding one dict, read back with
``torch.load(weights_only=True)`` (no arbitrary pickles)::

    format          "biteband-featurizer"
    format_version  1
    model_config    ModelConfig.to_dict() (dim, widths, depth centring, dropout, n_actions)
    dim             d, the feature dimension (duplicated for a cheap check)
    excluded_foods  foods held out of training (list of str)
    included_foods  foods trained on (list of str)
    train_config    the training configuration (JSON-compatible dict)
    metrics         a small JSON-compatible summary (losses, timings)
    state_dict      the weights, contiguous float32 tensors

Failure modes, each a one-line ``FeaturizerError``: a missing file, a file that is not a
torch zip (corrupt, truncated, another kind of file), a dict of another format or version,
a dimension other than the one asked for, weights that do not fit the architecture.
"""

from __future__ import annotations

import io
import json
import pickle
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import torch

from biteband_sim.atomic import atomic_write
from biteband_sim.errors import ConfigError
from biteband_sim.features.errors import FeaturizerError
from biteband_sim.features.model import ModelConfig, SpanetLike

FORMAT_NAME = "biteband-featurizer"
FORMAT_VERSION = 1
SUFFIX = ".pt"


@dataclass(frozen=True)
class CheckpointMeta:
    """What a checkpoint says about itself besides its weights."""

    model_config: ModelConfig
    excluded_foods: tuple[str, ...] = ()
    included_foods: tuple[str, ...] = ()
    train_config: dict[str, Any] = field(default_factory=dict)
    metrics: dict[str, Any] = field(default_factory=dict)

    @property
    def dim(self) -> int:
        return self.model_config.dim


def save_checkpoint(model: SpanetLike, meta: CheckpointMeta, path: str | Path) -> int:
    """Write ``model`` and ``meta`` to ``path`` atomically; return the size in bytes.

    Raises:
        OutputPathError: the folder is missing or unwritable.
        FeaturizerError: metadata that is not JSON-compatible.
    """
    for name, value in (("train_config", meta.train_config), ("metrics", meta.metrics)):
        try:
            json.dumps(value)
        except (TypeError, ValueError) as exc:
            raise FeaturizerError(f"checkpoint {name} must be JSON-compatible: {exc}") from None
    state = {k: v.detach().to("cpu").contiguous().clone() for k, v in model.state_dict().items()}
    payload = {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "model_config": meta.model_config.to_dict(),
        "dim": meta.dim,
        "excluded_foods": list(meta.excluded_foods),
        "included_foods": list(meta.included_foods),
        "train_config": meta.train_config,
        "metrics": meta.metrics,
        "state_dict": state,
    }
    buffer = io.BytesIO()
    torch.save(payload, buffer)
    data = buffer.getvalue()
    with atomic_write(Path(path)) as handle:
        handle.write(data)
    return len(data)


def load_checkpoint(path: str | Path, expected_dim: int | None = None) -> tuple[SpanetLike, CheckpointMeta]:
    """Read a checkpoint; the network comes back in eval mode on the CPU.

    Args:
        expected_dim: refuse a checkpoint whose feature dimension differs (None: any).

    Raises:
        FeaturizerError: see the module docstring.
    """
    source = Path(path)
    if not source.is_file():
        raise FeaturizerError(f"checkpoint {source} does not exist")
    if not zipfile.is_zipfile(source):
        raise FeaturizerError(
            f"{source} is not a featurizer checkpoint (not a torch zip archive: corrupt, truncated "
            "or another kind of file)"
        )
    try:
        payload = torch.load(source, map_location="cpu", weights_only=True)
    except (RuntimeError, EOFError, OSError, ValueError, pickle.UnpicklingError,
            zipfile.BadZipFile, AttributeError, KeyError, TypeError, IndexError) as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        if first.startswith("Weights only load failed"):  # torch's boilerplate hides the cause
            first = "its contents are not a plain dict of tensors and numbers"
        raise FeaturizerError(f"{source} is a corrupt featurizer checkpoint ({first[:100]})") from None
    if not isinstance(payload, dict) or payload.get("format") != FORMAT_NAME:
        raise FeaturizerError(f"{source} is not a {FORMAT_NAME} checkpoint")
    version = payload.get("format_version")
    if version != FORMAT_VERSION:
        raise FeaturizerError(f"{source}: format_version {version!r} unsupported; valid: {FORMAT_VERSION}")
    try:
        config = ModelConfig.from_dict(dict(payload["model_config"]))
        meta = CheckpointMeta(
            model_config=config,
            excluded_foods=tuple(str(f) for f in payload.get("excluded_foods", ())),
            included_foods=tuple(str(f) for f in payload.get("included_foods", ())),
            train_config=dict(payload.get("train_config", {})),
            metrics=dict(payload.get("metrics", {})),
        )
        state = payload["state_dict"]
    except (KeyError, TypeError, ValueError, ConfigError) as exc:
        raise FeaturizerError(f"{source}: malformed checkpoint metadata ({exc})") from None
    if payload.get("dim") != config.dim:
        raise FeaturizerError(f"{source}: dim {payload.get('dim')!r} disagrees with model_config dim {config.dim}")
    if expected_dim is not None and config.dim != expected_dim:
        raise FeaturizerError(
            f"{source} has feature dimension d = {config.dim}, but d = {expected_dim} was asked for"
        )
    model = SpanetLike(config)
    try:
        model.load_state_dict(state, strict=True)
    except (RuntimeError, TypeError, AttributeError) as exc:
        first = str(exc).strip().splitlines()[0]
        raise FeaturizerError(f"{source}: weights do not fit the architecture ({first[:120]})") from None
    model.eval()
    return model, meta
