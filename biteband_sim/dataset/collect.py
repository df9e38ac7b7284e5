"""``collect``: make the logged attempts a data set still lacks, chunk by chunk, resumably.

The directory's manifest fixes the collection (seed, AttemptConfig, ``--all-actions``); the
arguments only say which units should exist: ``6 * attempts_per_action`` per (food,
background). Units already committed are skipped, so re-running the same command resumes an
interrupted collection, and a larger ``attempts_per_action`` or more foods / backgrounds append
only the new units. Chunks run in worker processes or Ray tasks
(``biteband_sim.worker_pool.map_trials``) and come back to this process, which commits each
(crops, then Parquet, atomically) the moment it arrives: the workers need no shared file system.
"""

from __future__ import annotations

import contextlib
import dataclasses
import fcntl
import os
import time
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from biteband_sim import __version__
from biteband_sim.atomic import remove_temp_files
from biteband_sim.bandit.errors import DatasetError
from biteband_sim.code_version import PACKAGE_NAME, CodeIdentity, code_identity
from biteband_sim.dataset.attempts import ChunkJob, ChunkSummary, commit_chunk, run_chunk
from biteband_sim.dataset.layout import (CROPS_DIR, CROPS_SUFFIX, MANIFEST_FILE, MAX_UNITS,
                                         TABLE_DIR, ChunkId, committed_chunks, manifest_path,
                                         table_path)
from biteband_sim.dataset.manifest import Manifest, read_manifest, write_manifest
from biteband_sim.dataset.names import BACKGROUNDS, N_ACTIONS
from biteband_sim.dataset.units import CHUNK_UNITS, plan_chunks
from biteband_sim.errors import ConfigError, InvalidChoice, OutputPathError
from biteband_sim.worker_pool import LOCAL, Backend, map_trials
from biteband_sim.foods import FOOD_NAMES
from biteband_sim.primitives.types import Outcome

LOCK_FILE = ".collect.lock"


@dataclass(frozen=True)
class CollectConfig:
    """Which units a collection should hold and how to run them.

    Attributes:
        foods: foods to collect (``FOOD_NAMES`` names, no repeats).
        backgrounds: backgrounds to collect (``BACKGROUNDS`` names, no repeats).
        attempts_per_action: N; each (food, background) gets ``6 * N`` units, k = 0..6N-1.
        seed: the collection seed (fixed by the manifest once the directory exists).
        all_actions: also attempt the five other actions from each unit's state.
        workers: worker processes (1: in this process).
        chunk_units: units per commit.

    Raises:
        InvalidChoice: an unknown food or background.
        ConfigError: no foods or backgrounds, a repeat, N < 1, workers < 1, chunk_units < 1.
    """

    foods: tuple[str, ...]
    backgrounds: tuple[str, ...] = ("isolated",)
    attempts_per_action: int = 1
    seed: int = 0
    all_actions: bool = False
    workers: int = 1
    chunk_units: int = CHUNK_UNITS

    def __post_init__(self) -> None:
        for name, values, valid in (("food", self.foods, FOOD_NAMES),
                                    ("background", self.backgrounds, BACKGROUNDS)):
            if not values:
                raise ConfigError(f"give at least one {name}; valid: {', '.join(valid)}")
            for v in values:
                if v not in valid:
                    raise InvalidChoice(name, v, valid)
            if len(set(values)) != len(values):
                raise ConfigError(f"{name}s repeat: {', '.join(values)}")
        if not 1 <= self.attempts_per_action <= MAX_UNITS // N_ACTIONS:
            raise ConfigError(f"attempts per action must be >= 1 (and <= "
                              f"{MAX_UNITS // N_ACTIONS}), got {self.attempts_per_action}")
        if self.workers < 1:
            raise ConfigError(f"workers must be >= 1, got {self.workers}")
        if self.chunk_units < 1:
            raise ConfigError(f"chunk_units must be >= 1, got {self.chunk_units}")
        if not 0 <= self.seed < 2**63:
            raise ConfigError(f"seed must be in [0, 2**63), got {self.seed}")

    @property
    def units_wanted(self) -> int:
        return len(self.foods) * len(self.backgrounds) * N_ACTIONS * self.attempts_per_action


@dataclass(frozen=True)
class CollectReport:
    """What one ``collect`` call did.

    Attributes:
        units_wanted: units the arguments ask for.
        units_skipped: of those, already committed before this call.
        units_collected: committed by this call.
        attempts: physical attempts made (6 per unit with ``all_actions``).
        wall_time_s: wall time of this call [s].
        outcomes: outcome counts of the logged attempts made now.
    """

    root: str
    units_wanted: int
    units_skipped: int
    units_collected: int
    attempts: int
    chunks: int
    wall_time_s: float
    workers: int
    outcomes: dict[Outcome, int] = field(default_factory=dict)

    @property
    def attempts_per_s(self) -> float:
        return self.attempts / self.wall_time_s if self.wall_time_s > 0 else 0.0

    def to_json_dict(self) -> dict[str, Any]:
        return {**dataclasses.asdict(self), "attempts_per_s": self.attempts_per_s,
                "outcomes": {o.value: n for o, n in self.outcomes.items()}}


def new_manifest(config: CollectConfig, attempt_config: Any) -> Manifest:
    return Manifest(seed=config.seed, attempt_config=attempt_config.identity_dict(),
                    all_actions=config.all_actions, package_version=__version__,
                    code=code_identity().to_json_dict())


def check_output_dir(root: Path, manifest: Manifest) -> bool:
    """Check that ``root`` can receive this collection's rows; True when it already holds
    this data set, False when it is to be created (absent or an empty directory).

    Raises:
        OutputPathError: ``root`` is a file, or its parent folder does not exist.
        DatasetError: ``root`` holds a different data set, or files that are not a data set
            (a lock file and temp files of a collection killed before its manifest do not count).
    """
    if root.exists() and not root.is_dir():
        raise OutputPathError(f"--out {root} is a file; give a data set directory")
    if not root.exists():
        parent = root.parent if str(root.parent) else Path(".")
        if not parent.is_dir():
            raise OutputPathError(f"--out {root}: folder {parent} does not exist")
        return False
    if not (root / MANIFEST_FILE).exists():
        if any(not _is_debris(p) for p in root.iterdir()):
            raise DatasetError(f"--out {root} is a non-empty directory without {MANIFEST_FILE}; "
                               "give a new or empty directory, or an existing data set")
        return False
    read_manifest(root).check_same_collection(manifest, root)
    return True


def _is_debris(path: Path) -> bool:
    """What a collection killed before its manifest was written leaves: its lock file, the
    temp file of the manifest's atomic write."""
    return path.name == LOCK_FILE or (path.name.startswith(".") and path.name.endswith(".tmp"))


def check_code(root: Path, any_code: bool) -> Manifest | None:
    """Check that the data set at ``root`` was collected by this code; returns None when it
    was, else (``any_code``) its manifest as rewritten to record the mix: ``code`` this code,
    the old code appended to ``resumed_from_code``.

    Raises:
        DatasetError: other code (or unknown code: a data set from before code hashing)
            without ``any_code``, in one line naming both.
    """
    old = read_manifest(root)
    current = code_identity()
    recorded = CodeIdentity.from_json_dict(old.code)
    if recorded is not None and recorded.same_code(current):
        return None
    if recorded is None:
        other = f"predates code hashing (collected by {PACKAGE_NAME} {old.package_version}, source unknown)"
        entry: dict[str, Any] = {"package_version": old.package_version, "source_sha256": None}
    else:
        other = f"was collected by other code, {recorded.label()}"
        entry = recorded.to_json_dict()
    if not any_code:
        raise DatasetError(f"data set {root} {other}, this is {current.label()}: pass "
                           "--resume-any-code to add rows of this code anyway, or use a new --out")
    return dataclasses.replace(old, code=current.to_json_dict(),
                               resumed_from_code=(*old.resumed_from_code, entry))


@contextlib.contextmanager
def _exclusive(root: Path) -> Iterator[None]:
    """Hold an advisory lock on ``root`` (released by the OS if this process dies)."""
    fd = os.open(root / LOCK_FILE, os.O_CREAT | os.O_RDWR, 0o666)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise DatasetError(f"another collect is writing to {root}; wait for it") from None
        yield
    finally:
        os.close(fd)


def remove_debris(root: Path) -> list[Path]:
    """Delete what an interrupted collection can leave: crops without their Parquet (a crash
    between the two writes) and temp files of atomic writes. Returns what was removed."""
    removed = remove_temp_files(manifest_path(root))
    crops = root / CROPS_DIR
    for folder in (root / TABLE_DIR, crops):
        if not folder.is_dir():
            continue
        for path in folder.iterdir():
            orphan = False
            if path.name.startswith(".") and path.name.endswith(".tmp"):
                orphan = True
            elif folder == crops and path.suffix == CROPS_SUFFIX:
                chunk = ChunkId.parse(path.stem)
                orphan = chunk is not None and not table_path(root, chunk).exists()
            if orphan:
                path.unlink(missing_ok=True)
                removed.append(path)
    return removed


def collect(root: str | Path, config: CollectConfig, attempt_config: Any = None,
            progress: bool = True, any_code: bool = False,
            backend: Backend = LOCAL) -> CollectReport:
    """Collect the units of ``config`` that ``root`` lacks; return what was done.

    Args:
        root: the data set directory (created with its manifest when new).
        attempt_config: the ``AttemptConfig`` (default: the defaults).
        progress: show a tqdm bar on stderr (one step per committed chunk).
        any_code: add to a data set that other code collected (see ``check_code``).

    Raises:
        OutputPathError, DatasetError: see ``check_output_dir`` and ``check_code``; another
            collect holds the lock.
    """
    from biteband_sim.runner.simulator import AttemptConfig

    out = Path(root)
    attempt_config = attempt_config or AttemptConfig()
    manifest = new_manifest(config, attempt_config)
    exists = check_output_dir(out, manifest)
    if not exists:
        out.mkdir(exist_ok=True)
    wall0 = time.perf_counter()
    with _exclusive(out):
        if not exists:
            write_manifest(out, manifest)
        mixed = check_code(out, any_code) if exists else None
        remove_debris(out)
        plans = plan_chunks(config.foods, config.backgrounds, config.attempts_per_action,
                            config.seed, committed_chunks(out), config.chunk_units)
        if mixed is not None and plans:
            write_manifest(out, mixed)  # before any row of this code is committed
        jobs = [ChunkJob(str(out), p, attempt_config, manifest.config_hash, config.all_actions)
                for p in plans]
        workers = max(1, min(config.workers, len(jobs)))
        summaries: list[ChunkSummary] = []
        map_trials(run_chunk, jobs, workers, desc=f"collect ({len(jobs)} chunks)",
                   progress=progress, unit="chunk", backend=backend,
                   on_result=lambda _, data: summaries.append(commit_chunk(out, data)))
    collected = sum(s.rows for s in summaries)
    outcomes: Counter[Outcome] = Counter()
    for s in summaries:
        outcomes.update(s.outcomes)
    return CollectReport(
        root=str(out), units_wanted=config.units_wanted,
        units_skipped=config.units_wanted - collected, units_collected=collected,
        attempts=sum(s.attempts for s in summaries), chunks=len(summaries),
        wall_time_s=time.perf_counter() - wall0, workers=config.workers,
        outcomes=dict(sorted(outcomes.items())))
