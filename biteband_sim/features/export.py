"""Export a logged data set's features: featurize every kept attempt, write a ``LoggedDataset``.

The file is the bandit's ``.npz`` format (``biteband_sim.bandit.logged_bites``, version 1: the
learner's ``load_dataset`` reads it unchanged) written compactly: ``features`` as float16
(about 3 significant digits, plenty for ridge regression on features of this scale), stored
column-major so that each unit's values lie together (ReLU units that are zero on many items,
and units that are dead everywhere, become long zero runs), and deflate-compressed
(``np.savez_compressed``). Two extra keys say where the features came from:
``featurizer_checkpoint`` (file name) and ``featurizer_sha256``; the loader ignores them.
An attempt data set with the haptic columns also gives ``haptic`` (float32, (n, H)): the post
hoc haptic features the ``posthoc`` learner's haptic model is trained on.

A size cap (``max_bytes``; the CLI's ``--max-mb``, default 20 MB) is kept by rounding the
float16 mantissa (10 bits) to fewer bits, round-to-nearest, only when the full-precision file
would exceed it: 8 bits is a relative error under 0.2 %, 6 bits under 0.8 %, far below the
noise of the doubly robust costs the features are regressed on. The bits kept are stored as
``feature_mantissa_bits``.
"""

from __future__ import annotations

import hashlib
import io
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from biteband_sim.actions import ACTION_NAMES, N_ACTIONS
from biteband_sim.atomic import atomic_write
from biteband_sim.bandit.logged_bites import FORMAT_VERSION, LoggedDataset
from biteband_sim.features.defaults import DEFAULT_EXPORT_MAX_MB
from biteband_sim.features.errors import FeaturizerError
from biteband_sim.features.featurize import Featurizer
from biteband_sim.features.inputs import depth_mm_to_m

_FLOAT16_MAX = float(np.finfo(np.float16).max)
_FLOAT16_MANTISSA_BITS = 10
_MANTISSA_STEPS = (10, 8, 7, 6)  # tried in this order until the file fits
DEFAULT_EXPORT_BLOCK = 512  # crops read and featurized at a time (bounds memory)


@dataclass(frozen=True)
class ExportSummary:
    path: Path
    n_rows: int  # attempts in the data set
    n_exported: int  # rows of the LoggedDataset
    dim: int
    size_bytes: int
    zero_fraction: float  # of the exported features (ReLU zeros)
    mantissa_bits: int  # float16 mantissa bits kept (10 = full float16)
    wall_time_s: float


def round_mantissa(x: np.ndarray, bits: int) -> np.ndarray:
    """float16 ``x`` with its mantissa rounded (to nearest) to ``bits`` of its 10 bits."""
    if bits >= _FLOAT16_MANTISSA_BITS:
        return x
    drop = _FLOAT16_MANTISSA_BITS - bits
    u = np.ascontiguousarray(x, dtype=np.float16).view(np.uint16).astype(np.uint32)
    u = (u + (1 << (drop - 1))) & ~np.uint32((1 << drop) - 1)  # a carry moves up the exponent
    out = u.astype(np.uint16).view(np.float16)
    if not np.all(np.isfinite(out)):
        raise FeaturizerError("features overflow float16 when rounded; cannot export compactly")
    return out.reshape(x.shape)


def save_compact(dataset: LoggedDataset, path: str | Path, extra: dict[str, str] | None = None,
                 max_bytes: int | None = None) -> tuple[int, int]:
    """Write ``dataset`` as a compressed float16 ``.npz``; return (file size in bytes,
    mantissa bits kept).

    Raises:
        FeaturizerError: a suffix other than ``.npz``, a feature outside float16's range, or
            a file over ``max_bytes`` even at the coarsest rounding.
        OutputPathError: the folder is missing or unwritable.
    """
    target = Path(path)
    if target.suffix != ".npz":
        raise FeaturizerError(f"--out must end in .npz, got {target.name}")
    if np.abs(dataset.features).max() > _FLOAT16_MAX:
        raise FeaturizerError(f"features exceed float16's range ({_FLOAT16_MAX}); cannot export compactly")
    half = dataset.features.astype(np.float16)
    arrays: dict[str, Any] = {
        "format_version": np.array(FORMAT_VERSION, dtype=np.int64),
        "food": dataset.food.astype(np.int16 if len(dataset.food_names) < 2**15 else np.int64),
        "food_names": np.array(dataset.food_names, dtype=np.str_),
        "action": dataset.action.astype(np.int8),
        "loss": dataset.loss,
        "propensity": dataset.propensity,
        "action_names": np.array(ACTION_NAMES if dataset.n_actions == N_ACTIONS else
                                 [str(a) for a in range(dataset.n_actions)], dtype=np.str_),
    }
    if dataset.full_loss is not None:
        arrays["full_loss"] = dataset.full_loss
    if dataset.haptic is not None:  # the post hoc haptic features, for the posthoc learner
        arrays["haptic"] = dataset.haptic.astype(np.float32)
    for key, value in (extra or {}).items():
        arrays[key] = np.array(value, dtype=np.str_)
    for bits in _MANTISSA_STEPS:
        arrays["features"] = np.asfortranarray(round_mantissa(half, bits))
        arrays["feature_mantissa_bits"] = np.array(bits, dtype=np.int64)
        buffer = io.BytesIO()
        np.savez_compressed(buffer, **arrays)
        data = buffer.getvalue()
        if max_bytes is None or len(data) <= max_bytes:
            break
    else:
        raise FeaturizerError(f"features take {len(data) / 1e6:.1f} MB even at {bits} mantissa bits; "
                              f"limit {max_bytes / 1e6:.1f} MB")
    with atomic_write(target) as handle:
        handle.write(data)
    return len(data), bits


def export_features(dataset: Any, featurizer: Featurizer, out: str | Path, *,
                    with_full_loss: bool | None = None, progress: bool = True,
                    block: int = DEFAULT_EXPORT_BLOCK,
                    max_bytes: int | None = int(DEFAULT_EXPORT_MAX_MB * 1e6)) -> ExportSummary:
    """Featurize the rows ``dataset.to_logged`` keeps and write them with ``save_compact``.

    Args:
        dataset: a ``biteband_sim.dataset.AttemptDataset``.
        with_full_loss: passed to ``to_logged`` (default: when the data set has it).
        max_bytes: size cap of the file (see the module docstring); None: no cap.

    Raises:
        DatasetError: no row to export; unreadable crops.
        FeaturizerError: see ``save_compact``.
    """
    import time

    from tqdm.auto import tqdm

    t0 = time.perf_counter()
    if with_full_loss is None:
        with_full_loss = bool(dataset.manifest.all_actions)
    keep = dataset.logged_positions(with_full_loss)
    features = np.zeros((keep.size, featurizer.dim), dtype=np.float32)
    with tqdm(total=int(keep.size), desc="export-features", unit="crop", disable=not progress,
              leave=False) as bar:
        for s in range(0, keep.size, block):
            rgb, depth_mm = dataset.crops(keep[s:s + block])
            features[s:s + block] = featurizer.featurize_batch(rgb, depth_mm_to_m(depth_mm))
            bar.update(rgb.shape[0])
    logged = dataset.to_logged(features, with_full_loss=with_full_loss)
    source = Path(featurizer.source)
    extra = {"featurizer_checkpoint": source.name}
    if source.is_file():
        extra["featurizer_sha256"] = hashlib.sha256(source.read_bytes()).hexdigest()
    size, bits = save_compact(logged, out, extra, max_bytes)
    zero_fraction = float(np.mean(features == 0.0)) if features.size else 0.0
    return ExportSummary(Path(out), int(len(dataset)), logged.n, featurizer.dim, size,
                         zero_fraction, bits, time.perf_counter() - t0)
