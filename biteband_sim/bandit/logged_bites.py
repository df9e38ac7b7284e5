"""The bandit's logged bites: (features, food, action, loss, propensity) rows.

(Not the simulator's logged-attempt data set, ``biteband_sim.dataset``: that one holds the raw
attempts and their RGBD crops; ``biteband export-features`` turns it into this file.)

In memory a ``LoggedDataset``; on disk a NumPy ``.npz`` or an Apache Parquet file (format
``biteband-logged-bites`` version 1), chosen by the file suffix.

``.npz`` keys (``allow_pickle=False``):
    ``format_version`` int64 scalar = 1;
    ``features`` float (n, d);  ``food`` int (n,) indexing ``food_names``;
    ``food_names`` unicode (F,);  ``action`` int (n,) in [0, K);  ``loss`` float (n,);
    ``propensity`` float (n,) in (0, 1], the logging policy's probability of ``action``;
    ``action_names`` unicode (K,), must equal ``biteband_sim.actions.ACTION_NAMES`` when K = 6;
    optional ``full_loss`` float (n, K): the loss every action would have had on that item (a
    simulator can log it; real robots cannot), with ``full_loss[i, action[i]] == loss[i]``;
    optional ``haptic`` float (n, H): the logged attempt's post hoc haptic features
    (``primitives.haptics.HAPTIC_FEATURES``), NaN in a row whose attempt was logged without
    them. A file written before the haptic features has no ``haptic`` and reads as before.

Parquet columns (schema metadata ``biteband_format_version = "1"``):
    ``food`` string, ``action`` int, ``loss`` double, ``propensity`` double,
    ``features`` fixed-size or variable list<double> (all rows length d),
    optional ``full_loss`` list<double> (length K), optional ``haptic`` list<double> (length H).
Parquet needs ``pyarrow`` (optional; imported only when reading or writing Parquet).

Losses are 0 for a success and 1 for a failure (the paper's binary loss).
"""

from __future__ import annotations

import io
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from biteband_sim.actions import ACTION_NAMES, N_ACTIONS
from biteband_sim.atomic import atomic_write
from biteband_sim.bandit.errors import DatasetError
from biteband_sim.errors import InvalidChoice

FORMAT_NAME = "biteband-logged-bites"
FORMAT_VERSION = 1
SUFFIXES = (".npz", ".parquet")


def _readonly(arr: np.ndarray) -> np.ndarray:
    arr = np.array(arr)  # own copy, so freezing it cannot affect the caller
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class LoggedDataset:
    """A validated, read-only logged data set (see the module docstring for the fields).

    Raises:
        DatasetError: inconsistent shapes, non-finite values, an action outside [0, K), a
            propensity outside (0, 1], a food index outside ``food_names``, a ``full_loss``
            row that disagrees with the logged ``loss``, or ``haptic`` of another n or with Inf.
    """

    features: np.ndarray  # (n, d) float64
    food: np.ndarray  # (n,) int64, index into food_names
    food_names: tuple[str, ...]
    action: np.ndarray  # (n,) int64 in [0, n_actions)
    loss: np.ndarray  # (n,) float64
    propensity: np.ndarray  # (n,) float64 in (0, 1]
    full_loss: np.ndarray | None = None  # (n, n_actions) float64
    n_actions: int = N_ACTIONS
    source: str = field(default="memory", compare=False)
    haptic: np.ndarray | None = None  # (n, H) float64, NaN where unknown

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        try:
            X = np.asarray(self.features, dtype=np.float64)
            loss = np.asarray(self.loss, dtype=np.float64)
            prop = np.asarray(self.propensity, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise DatasetError(f"non-numeric field: {exc}") from None
        food, action = np.asarray(self.food), np.asarray(self.action)
        if X.ndim != 2 or X.shape[0] == 0 or X.shape[1] == 0:
            raise DatasetError(f"features must have shape (n, d) with n, d >= 1, got {X.shape}")
        n = X.shape[0]
        for name, arr in (("food", food), ("action", action), ("loss", loss), ("propensity", prop)):
            if arr.shape != (n,):
                raise DatasetError(f"{name} must have shape ({n},), got {arr.shape}")
        for name, arr in (("food", food), ("action", action)):
            if not np.issubdtype(arr.dtype, np.integer):
                raise DatasetError(f"{name} must hold integers, got dtype {arr.dtype}")
        names = tuple(str(s) for s in self.food_names)
        if len(set(names)) != len(names) or not names:
            raise DatasetError("food_names must be non-empty and unique")
        if np.any((food < 0) | (food >= len(names))):
            raise DatasetError(f"food indices must be in [0, {len(names)})")
        if np.any((action < 0) | (action >= self.n_actions)):
            raise DatasetError(f"action must be in [0, {self.n_actions})")
        if not np.all(np.isfinite(X)):
            raise DatasetError("features must be finite (no NaN/Inf)")
        if not np.all(np.isfinite(loss)):
            raise DatasetError("loss must be finite")
        if not np.all((prop > 0.0) & (prop <= 1.0)):
            raise DatasetError("propensity must be in (0, 1]")
        full = None
        if self.full_loss is not None:
            full = np.asarray(self.full_loss, dtype=np.float64)
            if full.shape != (n, self.n_actions):
                raise DatasetError(f"full_loss must have shape ({n}, {self.n_actions}), got {full.shape}")
            if not np.all(np.isfinite(full)):
                raise DatasetError("full_loss must be finite")
            if not np.array_equal(full[np.arange(n), action], loss):
                raise DatasetError("full_loss[i, action[i]] must equal loss[i]")
            full = _readonly(full)
        set_(self, "haptic", _checked_haptic(self.haptic, n))
        set_(self, "features", _readonly(X))
        set_(self, "food", _readonly(food.astype(np.int64)))
        set_(self, "food_names", names)
        set_(self, "action", _readonly(action.astype(np.int64)))
        set_(self, "loss", _readonly(loss))
        set_(self, "propensity", _readonly(prop))
        set_(self, "full_loss", full)

    @property
    def n(self) -> int:
        return int(self.features.shape[0])

    @property
    def dim(self) -> int:
        return int(self.features.shape[1])

    def food_ids(self, names: tuple[str, ...] | list[str]) -> np.ndarray:
        """Indices of the named foods, (len(names),).

        Raises:
            InvalidChoice: a name not in ``food_names`` (the message lists the valid ones).
        """
        ids = []
        for name in names:
            if name not in self.food_names:
                raise InvalidChoice("food", name, self.food_names)
            ids.append(self.food_names.index(name))
        return np.array(ids, dtype=np.int64)

    def mask_foods(self, names: tuple[str, ...] | list[str]) -> np.ndarray:
        """Boolean (n,) mask of the rows whose food is one of ``names``."""
        return np.isin(self.food, self.food_ids(names))

    def subset(self, mask: np.ndarray) -> LoggedDataset:
        """The rows where ``mask`` (n,) is true, keeping every food name."""
        if not np.any(mask):
            raise DatasetError("subset selects no rows")
        return LoggedDataset(
            self.features[mask],
            self.food[mask],
            self.food_names,
            self.action[mask],
            self.loss[mask],
            self.propensity[mask],
            None if self.full_loss is None else self.full_loss[mask],
            self.n_actions,
            self.source,
            haptic=None if self.haptic is None else self.haptic[mask],
        )

    def with_features(self, features: np.ndarray) -> LoggedDataset:
        """The same rows with other (n, d') features (e.g. a lower-dimensional projection)."""
        return LoggedDataset(
            features,
            self.food,
            self.food_names,
            self.action,
            self.loss,
            self.propensity,
            self.full_loss,
            self.n_actions,
            self.source,
            haptic=self.haptic,
        )

    @property
    def has_haptic(self) -> bool:
        """Some row carries its post hoc haptic features."""
        return self.haptic is not None and bool(np.isfinite(self.haptic).all(axis=1).any())


def _checked_haptic(haptic: np.ndarray | None, n: int) -> np.ndarray | None:
    """``haptic`` as a read-only (n, H) float64 array (NaN allowed: unknown), or None."""
    if haptic is None:
        return None
    try:
        h = np.asarray(haptic, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise DatasetError(f"non-numeric haptic features: {exc}") from None
    if h.ndim != 2 or h.shape[0] != n or h.shape[1] == 0:
        raise DatasetError(f"haptic must have shape ({n}, H) with H >= 1, got {h.shape}")
    if np.isinf(h).any():
        raise DatasetError("haptic features must be finite or NaN (unknown), not Inf")
    return _readonly(h)


def _check_action_names(names: object, n_actions: int) -> None:
    if n_actions == N_ACTIONS and tuple(str(s) for s in np.asarray(names).tolist()) != ACTION_NAMES:
        raise DatasetError(f"action_names must be {list(ACTION_NAMES)} in this order")


def save_dataset(dataset: LoggedDataset, path: str | Path) -> None:
    """Write ``dataset`` to ``path`` (``.npz`` or ``.parquet``) atomically.

    Raises:
        DatasetError: another suffix, or Parquet without pyarrow.
        OutputPathError: the folder is missing or unwritable.
    """
    target = Path(path)
    if target.suffix == ".npz":
        arrays = {
            "format_version": np.array(FORMAT_VERSION, dtype=np.int64),
            "features": dataset.features,
            "food": dataset.food,
            "food_names": np.array(dataset.food_names, dtype=np.str_),
            "action": dataset.action,
            "loss": dataset.loss,
            "propensity": dataset.propensity,
            "action_names": np.array(
                ACTION_NAMES if dataset.n_actions == N_ACTIONS else
                [str(a) for a in range(dataset.n_actions)], dtype=np.str_
            ),
        }
        if dataset.full_loss is not None:
            arrays["full_loss"] = dataset.full_loss
        if dataset.haptic is not None:
            arrays["haptic"] = dataset.haptic
        buffer = io.BytesIO()
        np.savez(buffer, **arrays)  # type: ignore[arg-type]
        with atomic_write(target) as handle:
            handle.write(buffer.getvalue())
        return
    if target.suffix == ".parquet":
        pa, pq = _pyarrow()
        columns = {
            "food": pa.array([dataset.food_names[i] for i in dataset.food], pa.string()),
            "action": pa.array(dataset.action, pa.int64()),
            "loss": pa.array(dataset.loss, pa.float64()),
            "propensity": pa.array(dataset.propensity, pa.float64()),
            "features": pa.FixedSizeListArray.from_arrays(
                pa.array(dataset.features.ravel(), pa.float64()), dataset.dim
            ),
        }
        if dataset.full_loss is not None:
            columns["full_loss"] = pa.FixedSizeListArray.from_arrays(
                pa.array(dataset.full_loss.ravel(), pa.float64()), dataset.n_actions
            )
        if dataset.haptic is not None:
            columns["haptic"] = pa.FixedSizeListArray.from_arrays(
                pa.array(dataset.haptic.ravel(), pa.float64()), dataset.haptic.shape[1]
            )
        meta = {
            "biteband_format_version": str(FORMAT_VERSION),
            "food_names": json.dumps(list(dataset.food_names)),
        }
        table = pa.table(columns).replace_schema_metadata(meta)
        with atomic_write(target) as handle:
            pq.write_table(table, handle)
        return
    raise DatasetError(f"unknown data set suffix {target.suffix!r}; valid: {', '.join(SUFFIXES)}")


def load_dataset(path: str | Path, n_actions: int = N_ACTIONS) -> LoggedDataset:
    """Read a logged data set from ``.npz`` or ``.parquet`` (see the module docstring).

    Raises:
        DatasetError: missing file, unknown suffix, unsupported version, missing fields, or
            any validation failure of ``LoggedDataset``.
    """
    source = Path(path)
    if not source.is_file():
        raise DatasetError(f"data set {source} does not exist")
    if source.suffix == ".npz":
        return _load_npz(source, n_actions)
    if source.suffix == ".parquet":
        return _load_parquet(source, n_actions)
    raise DatasetError(f"unknown data set suffix {source.suffix!r}; valid: {', '.join(SUFFIXES)}")


def _load_npz(source: Path, n_actions: int) -> LoggedDataset:
    try:
        with np.load(source, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
    except (OSError, ValueError) as exc:
        raise DatasetError(f"cannot read {source}: {exc}") from None
    version = int(data["format_version"]) if "format_version" in data else None
    if version != FORMAT_VERSION:
        raise DatasetError(f"{source}: format_version {version} unsupported; valid: {FORMAT_VERSION}")
    required = ("features", "food", "food_names", "action", "loss", "propensity")
    missing = [k for k in required if k not in data]
    if missing:
        raise DatasetError(f"{source}: missing fields {missing}")
    if "action_names" in data:
        _check_action_names(data["action_names"], n_actions)
    return LoggedDataset(
        data["features"],
        data["food"],
        tuple(str(s) for s in data["food_names"].tolist()),
        data["action"],
        data["loss"],
        data["propensity"],
        data.get("full_loss"),
        n_actions,
        str(source),
        haptic=data.get("haptic"),
    )


def _load_parquet(source: Path, n_actions: int) -> LoggedDataset:
    _, pq = _pyarrow()
    try:
        table = pq.read_table(source)
    except Exception as exc:  # pyarrow raises several unrelated types for a bad file
        raise DatasetError(f"cannot read {source}: {exc}") from None
    meta = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}
    if meta.get("biteband_format_version") != str(FORMAT_VERSION):
        raise DatasetError(f"{source}: biteband_format_version must be {FORMAT_VERSION}")
    required = ("features", "food", "action", "loss", "propensity")
    missing = [k for k in required if k not in table.column_names]
    if missing:
        raise DatasetError(f"{source}: missing columns {missing}")
    food_text = table.column("food").to_pylist()
    names = tuple(json.loads(meta["food_names"])) if "food_names" in meta else tuple(
        dict.fromkeys(food_text)
    )
    index = {name: i for i, name in enumerate(names)}
    try:
        food = np.array([index[f] for f in food_text], dtype=np.int64)
    except KeyError as exc:
        raise DatasetError(f"{source}: food {exc.args[0]!r} not in food_names") from None
    features = np.array(table.column("features").to_pylist(), dtype=np.float64)
    full = None
    if "full_loss" in table.column_names:
        full = np.array(table.column("full_loss").to_pylist(), dtype=np.float64)
    haptic = None
    if "haptic" in table.column_names:
        haptic = np.array(table.column("haptic").to_pylist(), dtype=np.float64)
    return LoggedDataset(
        features,
        food,
        names,
        table.column("action").to_numpy(),
        table.column("loss").to_numpy(),
        table.column("propensity").to_numpy(),
        full,
        n_actions,
        str(source),
        haptic=haptic,
    )


def _pyarrow():  # type: ignore[no-untyped-def]
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise DatasetError(
            "Parquet needs pyarrow (pip install 'pyarrow>=14'); or use the .npz format"
        ) from None
    return pa, pq
