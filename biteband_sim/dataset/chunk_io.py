"""Write and read one chunk: its crops (``.npz``) and its table rows (``.parquet``).

``write_chunk`` writes the crops first and the Parquet last, both atomically, so the Parquet is
the commit point: an interruption at any moment leaves either a committed chunk or no rows.
"""

from __future__ import annotations

import io
import zipfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from biteband_sim.atomic import atomic_write
from biteband_sim.bandit.errors import DatasetError
from biteband_sim.dataset.columns import schema
from biteband_sim.dataset.layout import CROPS_DIR, TABLE_DIR, ChunkId, crops_path, table_path
from biteband_sim.dataset.names import CROP_SIZE_PX


def write_chunk(root: Path, chunk: ChunkId, rows: Sequence[dict[str, Any]], rgb: np.ndarray,
                depth_mm: np.ndarray, all_actions: bool, haptic: bool = True) -> None:
    """Commit ``rows`` (one dict per column of ``columns.schema``) and their crops
    (``haptic=False``: in the format before the haptic columns, for tests of older data sets).

    Args:
        rgb: (n, 144, 144, 3) uint8, row i's colour crop.
        depth_mm: (n, 144, 144) uint16, row i's depth crop in [mm], 0 where invalid.

    Raises:
        DatasetError: crops whose shape or dtype does not match the rows.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    n = len(rows)
    size = CROP_SIZE_PX
    if rgb.shape != (n, size, size, 3) or rgb.dtype != np.uint8:
        raise DatasetError(f"rgb crops must be uint8 ({n}, {size}, {size}, 3), got "
                           f"{rgb.dtype} {rgb.shape}")
    if depth_mm.shape != (n, size, size) or depth_mm.dtype != np.uint16:
        raise DatasetError(f"depth crops must be uint16 ({n}, {size}, {size}), got "
                           f"{depth_mm.dtype} {depth_mm.shape}")
    ids = np.array([r["row_id"] for r in rows], dtype=np.int64)
    for folder in (TABLE_DIR, CROPS_DIR):
        (root / folder).mkdir(parents=True, exist_ok=True)
    buffer = io.BytesIO()
    np.savez_compressed(buffer, rgb=rgb, depth_mm=depth_mm, row_id=ids)
    with atomic_write(crops_path(root, chunk)) as handle:
        handle.write(buffer.getvalue())
    table = pa.Table.from_pylist(list(rows), schema=schema(all_actions, haptic))
    with atomic_write(table_path(root, chunk)) as handle:
        pq.write_table(table, handle)


def read_chunk_table(root: Path, chunk: ChunkId) -> Any:
    """The chunk's rows as a pyarrow Table.

    Raises:
        DatasetError: an unreadable or corrupt Parquet file.
    """
    import pyarrow.parquet as pq

    path = table_path(root, chunk)
    try:
        return pq.read_table(path)
    except Exception as exc:  # pyarrow raises several unrelated types for a bad file
        raise DatasetError(f"cannot read {path}: {_one_line(exc)}") from None


def read_chunk_crops(root: Path, chunk: ChunkId) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The chunk's ``(rgb (n,144,144,3) uint8, depth_mm (n,144,144) uint16, row_id (n,))``.

    Raises:
        DatasetError: the crops file is missing, corrupt, or of the wrong shapes or dtypes.
    """
    path = crops_path(root, chunk)
    if not path.is_file():
        raise DatasetError(f"crops of committed chunk {chunk.name} missing: {path}")
    try:
        with np.load(path, allow_pickle=False) as z:
            rgb, depth, ids = z["rgb"], z["depth_mm"], z["row_id"]
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        raise DatasetError(f"cannot read {path}: {_one_line(exc)}") from None
    n = ids.shape[0] if ids.ndim == 1 else -1
    size = CROP_SIZE_PX
    if (n < 0 or rgb.shape != (n, size, size, 3) or rgb.dtype != np.uint8
            or depth.shape != (n, size, size) or depth.dtype != np.uint16
            or ids.dtype != np.int64):
        raise DatasetError(f"{path}: crops of unexpected shape or dtype "
                           f"(rgb {rgb.dtype} {rgb.shape}, depth_mm {depth.dtype} {depth.shape})")
    return rgb, depth, ids


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__
