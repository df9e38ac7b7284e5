"""``AttemptDataset``: read a logged-attempt data set (see ``biteband_sim.dataset.layout``).

>>> ds = AttemptDataset.open("data/attempts")
>>> ds.table                      # pandas DataFrame, one row per committed attempt
>>> rgb, depth_mm = ds.crops([0, 5, 7])
>>> logged = ds.to_logged(features)   # features (len(ds), d) -> bandit LoggedDataset
>>> ds.has_haptic, ds.haptic()       # the post hoc haptic features (n, H), NaN where unknown

A data set collected before the haptic columns reads as before, ``has_haptic`` False; in one
that mixes such chunks with newer ones, the older rows read NaN in the haptic columns.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from biteband_sim.bandit.errors import DatasetError
from biteband_sim.dataset.chunk_io import read_chunk_crops, read_chunk_table
from biteband_sim.dataset.columns import FULL_COLUMNS, HAPTIC_COLUMNS, columns
from biteband_sim.dataset.layout import ChunkId, committed_chunks
from biteband_sim.dataset.manifest import Manifest, read_manifest
from biteband_sim.dataset.names import CROP_SIZE_PX, N_ACTIONS
from biteband_sim.foods import FOOD_NAMES


class AttemptDataset:
    """The committed rows of a data set, their crops on demand.

    Attributes:
        root: the data set directory.
        manifest: its ``Manifest``.
        table: pandas DataFrame of every committed row, ordered by food (``FOOD_NAMES``
            order), background (``BACKGROUNDS`` order) and unit k; index 0..n-1 ("positions").
    """

    def __init__(self, root: Path, manifest: Manifest, table: Any, chunk_of_row: np.ndarray,
                 chunks: list[ChunkId]) -> None:
        self.root = root
        self.manifest = manifest
        self.table = table
        self._chunk_of_row = chunk_of_row  # (n,) index into self._chunks
        self._chunks = chunks

    @classmethod
    def open(cls, path: str | Path) -> AttemptDataset:
        """Read the manifest and every committed chunk's table (crops stay on disk).

        Raises:
            DatasetError: not a directory, no or invalid manifest, a corrupt Parquet file, a
                chunk of another schema, duplicate row ids or a config hash that is not the
                manifest's.
        """
        import pandas as pd
        import pyarrow as pa

        root = Path(path)
        if not root.is_dir():
            raise DatasetError(f"data set {root} does not exist or is not a directory")
        manifest = read_manifest(root)
        chunks = committed_chunks(root)
        tables, owner = [], []
        for i, chunk in enumerate(chunks):
            t = _with_haptic_columns(read_chunk_table(root, chunk), chunk, manifest.all_actions)
            tables.append(t)
            owner.append(np.full(t.num_rows, i, dtype=np.int64))
        if tables:
            df = pa.concat_tables(tables).to_pandas()
            chunk_of_row = np.concatenate(owner)
        else:
            from biteband_sim.dataset.columns import schema

            df = schema(manifest.all_actions).empty_table().to_pandas()
            chunk_of_row = np.zeros(0, dtype=np.int64)
        if df["row_id"].duplicated().any():
            dup = int(df.loc[df["row_id"].duplicated(), "row_id"].iloc[0])
            raise DatasetError(f"{root}: row id {dup} is committed twice (overlapping chunks)")
        bad = df["config_hash"] != manifest.config_hash
        if bad.any():
            raise DatasetError(f"{root}: {int(bad.sum())} rows have a config hash that is not "
                               f"the manifest's {manifest.config_hash}")
        order = np.argsort(df["row_id"].to_numpy(), kind="stable")  # food, background, k
        df = df.iloc[order].reset_index(drop=True)
        return cls(root, manifest, df, chunk_of_row[order], chunks)

    @property
    def has_haptic(self) -> bool:
        """Some row carries the post hoc haptic features (collected by code that logs them)."""
        return bool(self.haptic_positions().size)

    def haptic(self) -> np.ndarray:
        """The haptic features of every row, (n, H) in ``HAPTIC_COLUMNS`` order, NaN where the
        row's chunk predates them."""
        if len(self) == 0:
            return np.zeros((0, len(HAPTIC_COLUMNS)))
        return self.table[list(HAPTIC_COLUMNS)].to_numpy(np.float64)

    def haptic_positions(self) -> np.ndarray:
        """Table positions whose haptic features are all known (finite)."""
        return np.flatnonzero(np.isfinite(self.haptic()).all(axis=1))

    @property
    def chunks(self) -> tuple[ChunkId, ...]:
        """The committed chunks, in storage order."""
        return tuple(self._chunks)

    def __len__(self) -> int:
        return len(self.table)

    @property
    def food_names(self) -> tuple[str, ...]:
        """Foods present, in ``FOOD_NAMES`` order."""
        present = set(self.table["food"])
        return tuple(f for f in FOOD_NAMES if f in present)

    def crops(self, rows: Sequence[int] | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The crops of the given table positions, in that order.

        Each chunk's ``.npz`` is read once per call, however many of its rows are asked for.

        Returns:
            rgb (n, 144, 144, 3) uint8 and depth_mm (n, 144, 144) uint16 (0 = invalid).

        Raises:
            DatasetError: a position outside [0, len), a missing or corrupt crops file, or a
                crops file that lacks one of its chunk's rows.
        """
        pos = np.asarray(rows, dtype=np.int64).reshape(-1)
        n = len(self)
        if pos.size and (pos.min() < 0 or pos.max() >= n):
            raise DatasetError(f"row positions must be in [0, {n}), got "
                               f"{int(pos.min())}..{int(pos.max())}")
        size = CROP_SIZE_PX
        rgb = np.empty((pos.size, size, size, 3), np.uint8)
        depth = np.empty((pos.size, size, size), np.uint16)
        row_ids = self.table["row_id"].to_numpy()
        owners = self._chunk_of_row[pos]
        for c in np.unique(owners):
            chunk = self._chunks[int(c)]
            c_rgb, c_depth, c_ids = read_chunk_crops(self.root, chunk)
            where = {int(r): i for i, r in enumerate(c_ids)}
            out = np.flatnonzero(owners == c)
            try:
                src = np.array([where[int(row_ids[pos[j]])] for j in out], dtype=np.int64)
            except KeyError as exc:
                raise DatasetError(f"crops of chunk {chunk.name} lack row {exc.args[0]}") from None
            rgb[out] = c_rgb[src]
            depth[out] = c_depth[src]
        return rgb, depth

    def full_loss(self) -> np.ndarray:
        """The counterfactual loss matrix (n, 6), NaN where that action was discarded.

        Raises:
            DatasetError: a data set collected without ``--all-actions``.
        """
        if not self.manifest.all_actions:
            raise DatasetError(f"{self.root} was collected without --all-actions: no full_loss")
        if len(self) == 0:
            return np.zeros((0, N_ACTIONS))
        return np.stack(self.table["full_loss"].to_numpy()).astype(np.float64)

    def logged_positions(self, with_full_loss: bool = False) -> np.ndarray:
        """Table positions a ``LoggedDataset`` keeps: the non-discarded rows, and with
        ``with_full_loss`` only those whose six counterfactual attempts were none discarded."""
        keep = ~self.table["discarded"].to_numpy(dtype=bool)
        if with_full_loss:
            keep &= np.isfinite(self.full_loss()).all(axis=1)
        return np.flatnonzero(keep)

    def to_logged(self, features: np.ndarray, with_full_loss: bool | None = None) -> Any:
        """The bandit's ``LoggedDataset`` of the non-discarded rows.

        Args:
            features: (len(self), d) one feature row per table position (all rows; the
                discarded ones are dropped here), or (len(logged_positions(...)), d) already
                restricted to the kept rows.
            with_full_loss: carry ``full_loss``; default: when the data set has it. Rows with
                a discarded counterfactual attempt are then dropped too (``full_loss`` must be
                finite); ``logged_positions(True)`` says which rows remain.

        Raises:
            DatasetError: features of another length, or no row left.
        """
        from biteband_sim.bandit.logged_bites import LoggedDataset

        if with_full_loss is None:
            with_full_loss = self.manifest.all_actions
        keep = self.logged_positions(with_full_loss)
        X = np.asarray(features, dtype=np.float64)
        if X.ndim != 2 or X.shape[0] not in (len(self), keep.size):
            raise DatasetError(f"features must have shape ({len(self)}, d) or ({keep.size}, d), "
                               f"got {X.shape}")
        if X.shape[0] == len(self):
            X = X[keep]
        if keep.size == 0:
            raise DatasetError(f"{self.root}: no non-discarded rows to log")
        t = self.table.iloc[keep]
        names = tuple(f for f in FOOD_NAMES if f in set(t["food"]))
        index = {f: i for i, f in enumerate(names)}
        food = np.array([index[f] for f in t["food"]], dtype=np.int64)
        full = self.full_loss()[keep] if with_full_loss else None
        haptic = self.haptic()[keep] if self.has_haptic else None
        return LoggedDataset(X, food, names, t["action_id"].to_numpy(np.int64),
                             t["loss"].to_numpy(np.float64), t["propensity"].to_numpy(np.float64),
                             full, N_ACTIONS, str(self.root), haptic=haptic)


def _with_haptic_columns(table: Any, chunk: ChunkId, all_actions: bool) -> Any:
    """A chunk's table with the haptic columns: as written, or NaN-filled for a chunk of the
    format before them.

    Raises:
        DatasetError: columns that are neither format's.
    """
    import pyarrow as pa

    names = tuple(table.column_names)
    if names == columns(all_actions, haptic=True):
        return table
    if names != columns(all_actions, haptic=False):
        raise DatasetError(f"chunk {chunk.name}: columns {list(names)} are not this data set's "
                           f"{list(columns(all_actions, haptic=True))}")
    nan = pa.array(np.full(table.num_rows, np.nan), pa.float64())
    at = len(names) - (len(FULL_COLUMNS) if all_actions else 0)  # before the --all-actions ones
    for offset, name in enumerate(HAPTIC_COLUMNS):
        table = table.add_column(at + offset, name, nan)
    return table
