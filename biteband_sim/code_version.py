"""Which code is running: the package version plus a hash of the package's source.

    from biteband_sim.code_version import code_identity
    code_identity().label()   # 'biteband-sim 0.1.0 (source 3f2a9c01b7de)'

The source hash is the sha256 over every file of the installed ``biteband_sim`` package tree:
its ``.py`` modules and the data files it ships (calibration tables, the best-set table, ...),
in sorted order of their paths relative to the package, each entry being the path, a NUL and
the sha256 of the file's bytes. Left out: ``__pycache__`` folders (bytecode, numba caches),
``.pyc`` / ``.pyo`` files and hidden files (names starting with ``.``, e.g. the temp files of an
atomic write). The hash does not depend on where the package lives, on file times or on the
file system's listing order, so the same source tree gives the same hash on any machine. Any
edit of any module (or of a shipped data file) changes it, comments included.

Run folders record it (``online/run_folder.py``) so that resuming a run with other code is
caught. Computed once per process (about 150 small files).
"""

from __future__ import annotations

import functools
import hashlib
from dataclasses import dataclass
from pathlib import Path

from biteband_sim import __version__

PACKAGE_NAME = "biteband-sim"
PACKAGE_ROOT = Path(__file__).resolve().parent
_SKIPPED_DIRS = frozenset({"__pycache__"})
_SKIPPED_SUFFIXES = frozenset({".pyc", ".pyo"})
SHORT_HASH_CHARS = 12  # hex digits shown in messages (48 bits: collisions are not a concern)


@dataclass(frozen=True)
class CodeIdentity:
    """The version and source hash of one copy of the package.

    Attributes:
        package_version: ``biteband_sim.__version__``.
        source_sha256: 64 hex digits, see the module docstring.
        files: how many files the hash covers.
    """

    package_version: str
    source_sha256: str
    files: int

    @property
    def short_hash(self) -> str:
        return self.source_sha256[:SHORT_HASH_CHARS]

    def label(self) -> str:
        """``biteband-sim VERSION (source SHORTHASH)``, for one-line messages."""
        return f"{PACKAGE_NAME} {self.package_version} (source {self.short_hash})"

    def to_json_dict(self) -> dict[str, object]:
        return {"package_version": self.package_version, "source_sha256": self.source_sha256,
                "files": self.files}

    @classmethod
    def from_json_dict(cls, data: object) -> CodeIdentity | None:
        """The identity ``to_json_dict`` wrote, or None when ``data`` is not one (missing,
        malformed or partial: unknown code)."""
        if not isinstance(data, dict):
            return None
        version, sha, files = data.get("package_version"), data.get("source_sha256"), data.get("files")
        if not (isinstance(version, str) and isinstance(sha, str) and len(sha) == 64
                and isinstance(files, int) and not isinstance(files, bool)):
            return None
        return cls(version, sha, files)

    def same_code(self, other: CodeIdentity) -> bool:
        """Same version and source hash (the file count follows from the hash)."""
        return (self.package_version, self.source_sha256) == (other.package_version, other.source_sha256)


def source_files(root: Path = PACKAGE_ROOT) -> list[Path]:
    """The files the source hash covers, sorted by their path relative to ``root``."""
    files = []
    for path in root.rglob("*"):
        rel = path.relative_to(root)
        if any(part in _SKIPPED_DIRS or part.startswith(".") for part in rel.parts):
            continue
        if path.suffix in _SKIPPED_SUFFIXES or not path.is_file():
            continue
        files.append(path)
    return sorted(files, key=lambda p: p.relative_to(root).as_posix())


def source_sha256(root: Path = PACKAGE_ROOT) -> tuple[str, int]:
    """(sha256 hex digest, number of files) of the tree at ``root``; see the module docstring."""
    digest = hashlib.sha256()
    files = source_files(root)
    for path in files:
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(b"\0")
        digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest(), len(files)


@functools.cache
def code_identity() -> CodeIdentity:
    """The identity of the code running in this process (computed once, then cached)."""
    sha, n = source_sha256()
    return CodeIdentity(__version__, sha, n)
