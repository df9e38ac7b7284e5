"""Which code is running: the package version plus a hash of the package's source.

    from biteband_sim.code_version import code_identity
    code_identity().label()   # 'biteband-sim 0.1.0 (source 3f2a9c01b7de)'

The source hash is the sha256 over every file of the installed ``biteband_sim`` package tree:
its ``.py`` modules and the data files it ships (calibration tables, the best-set table, ...),
in sorted order of their paths relative to the package, each entry being the path, a NUL and
the sha256 of the file's bytes. Left out: ``__pycache__`` folders (bytecode, numba caches),
``.pyc`` / ``.pyo`` files, compiled libraries (``.so``: the hot loop, built from the C sources
in ``physics/csrc``, which count) and hidden files (names starting with ``.``, e.g. the temp
files of an atomic write). The hash does not depend on where the package lives, on file times or on the
file system's listing order, so the same source tree gives the same hash on any machine. Any
edit of any module (or of a shipped data file) changes it, comments included.

The scene's MJCF assets count as source too, wherever they live (``checkout_asset_files``).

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
# Compiled files: the hot loop's library is built from ``physics/csrc``, whose sources count.
_SKIPPED_SUFFIXES = frozenset({".pyc", ".pyo", ".so", ".pyd", ".dylib"})
# The static scene's MJCF: inside the package in a wheel (``biteband_sim/assets``, covered by the
# package walk), beside it in a checkout or an editable install (the repository's ``assets/``),
# hashed under the same relative name and with the same file patterns that setup.py ships.
ASSETS_DIR = "assets"
ASSET_PATTERNS = ("*.xml", "*.md", "*.png")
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


def checkout_asset_files(root: Path = PACKAGE_ROOT) -> dict[str, Path]:
    """The repository's scene assets beside a package ``root`` that carries none (a checkout
    or an editable install), keyed by the path a wheel gives them inside the package; empty
    for a wheel (its ``assets/`` is part of the package walk) or without the folder."""
    outside = root.parent / ASSETS_DIR
    if (root / ASSETS_DIR).is_dir() or not outside.is_dir():
        return {}
    return {f"{ASSETS_DIR}/{p.relative_to(outside).as_posix()}": p
            for pattern in ASSET_PATTERNS for p in outside.rglob(pattern) if p.is_file()}


def source_sha256(root: Path = PACKAGE_ROOT) -> tuple[str, int]:
    """(sha256 hex digest, number of files) of the tree at ``root`` and of the scene assets
    beside it (``checkout_asset_files``); see the module docstring."""
    entries = {p.relative_to(root).as_posix(): p for p in source_files(root)}
    entries.update(checkout_asset_files(root))
    digest = hashlib.sha256()
    for rel in sorted(entries):
        digest.update(rel.encode())
        digest.update(b"\0")
        digest.update(hashlib.sha256(entries[rel].read_bytes()).digest())
    return digest.hexdigest(), len(entries)


@functools.cache
def code_identity() -> CodeIdentity:
    """The identity of the code running in this process (computed once, then cached)."""
    sha, n = source_sha256()
    return CodeIdentity(__version__, sha, n)
