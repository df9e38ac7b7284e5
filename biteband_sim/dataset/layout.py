"""The on-disk layout of a logged-attempt data set (format ``biteband-attempts`` version 1).

A data set is a directory::

    DIR/manifest.json          format name/version, collection seed, AttemptConfig, versions
    DIR/table/<chunk>.parquet  one row per attempt (the columns of ``biteband_sim.dataset.columns``)
    DIR/crops/<chunk>.npz      rgb uint8 (n, 144, 144, 3), depth_mm uint16 (n, 144, 144),
                               row_id int64 (n,): the perceived crops of the chunk's rows

A chunk holds consecutive work units ``k0 <= k < k1`` of one (food, background) and is named
``<food>__<background>__<k0:06d>-<k1:06d>``. Its crops are written first, then its Parquet,
each atomically (temp file + rename): the Parquet file is the commit point. A crops file without
its Parquet is debris of an interrupted collection and is ignored by readers (and removed by
the next ``collect``).

Row ids are stable integers: ``food_index << 40 | background_index << 32 | k`` with the
indices into ``FOOD_NAMES`` and ``BACKGROUNDS``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from biteband_sim.dataset.names import BACKGROUNDS
from biteband_sim.foods import FOOD_NAMES

FORMAT_NAME = "biteband-attempts"
FORMAT_VERSION = 1
MANIFEST_FILE = "manifest.json"
TABLE_DIR = "table"
CROPS_DIR = "crops"
TABLE_SUFFIX = ".parquet"
CROPS_SUFFIX = ".npz"

# Bits of a row id: k in the low 32, the background index above it, the food index on top.
_K_BITS = 32
_BACKGROUND_BITS = 8
MAX_UNITS = 1 << _K_BITS

_CHUNK_RE = re.compile(r"^(?P<food>[a-z_]+?)__(?P<background>[a-z_]+?)__(?P<k0>\d{6,})-(?P<k1>\d{6,})$")


def row_id(food: str, background: str, k: int) -> int:
    """The stable integer id of work unit (food, background, k)."""
    return ((FOOD_NAMES.index(food) << _BACKGROUND_BITS | BACKGROUNDS.index(background))
            << _K_BITS) | int(k)


@dataclass(frozen=True, order=True)
class ChunkId:
    """Consecutive work units ``k0 <= k < k1`` of one (food, background)."""

    food: str
    background: str
    k0: int
    k1: int

    @property
    def name(self) -> str:
        return f"{self.food}__{self.background}__{self.k0:06d}-{self.k1:06d}"

    @property
    def units(self) -> range:
        return range(self.k0, self.k1)

    @classmethod
    def parse(cls, name: str) -> ChunkId | None:
        """The chunk a file stem names, or None for a name that is not a chunk's."""
        m = _CHUNK_RE.match(name)
        if m is None:
            return None
        food, background = m["food"], m["background"]
        k0, k1 = int(m["k0"]), int(m["k1"])
        if food not in FOOD_NAMES or background not in BACKGROUNDS or not 0 <= k0 < k1:
            return None
        return cls(food, background, k0, k1)


def manifest_path(root: Path) -> Path:
    return root / MANIFEST_FILE


def table_path(root: Path, chunk: ChunkId) -> Path:
    return root / TABLE_DIR / f"{chunk.name}{TABLE_SUFFIX}"


def crops_path(root: Path, chunk: ChunkId) -> Path:
    return root / CROPS_DIR / f"{chunk.name}{CROPS_SUFFIX}"


def committed_chunks(root: Path) -> list[ChunkId]:
    """Every committed chunk (its Parquet exists), sorted by food, background, k0.

    Temp files of atomic writes (dot-prefixed) and foreign files are ignored.
    """
    folder = root / TABLE_DIR
    if not folder.is_dir():
        return []
    out = []
    for path in folder.iterdir():
        if path.name.startswith(".") or path.suffix != TABLE_SUFFIX:
            continue
        chunk = ChunkId.parse(path.stem)
        if chunk is not None:
            out.append(chunk)
    return sorted(out, key=chunk_sort_key)


def chunk_sort_key(chunk: ChunkId) -> tuple[int, int, int]:
    """Order of chunks (and rows) in a data set: food, background, then k."""
    return FOOD_NAMES.index(chunk.food), BACKGROUNDS.index(chunk.background), chunk.k0
