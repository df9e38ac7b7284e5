"""Atomic file output: write a sibling temp file, flush it to disk, then ``os.replace``.

A reader never sees a half-written file, and a crash leaves the old file (if any) intact.
"""

from __future__ import annotations

import contextlib
import glob
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from biteband_sim.errors import OutputPathError


def publish_permissions(path: str | Path) -> None:
    """Give a finished temporary file the permissions a plain ``open`` would have (mkstemp's
    0600 would hide the output from other users)."""
    os.chmod(path, 0o666 & ~_current_umask())


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_write(path: str | Path, mode: str = "wb") -> Iterator[IO]:  # type: ignore[type-arg]
    """Yield a file object whose content replaces ``path`` only if the block succeeds.

    Raises:
        OutputPathError: the parent folder is missing or not writable.
    """
    target = Path(path)
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise OutputPathError(f"cannot write {target}: folder {parent} does not exist")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=parent)
    except OSError as exc:
        raise OutputPathError(f"cannot write {target}: {exc.strerror}") from None
    try:
        with os.fdopen(fd, mode) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        publish_permissions(tmp)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def temp_files(path: str | Path) -> list[Path]:
    """The temp files that atomic writes of ``path`` killed before their rename left beside
    it (``.NAME.*.tmp``, as ``atomic_write`` names them)."""
    target = Path(path)
    parent = target.parent if str(target.parent) else Path(".")
    return sorted(parent.glob(f".{glob.escape(target.name)}.*.tmp"))


def remove_temp_files(path: str | Path) -> list[Path]:
    """Delete ``temp_files(path)``; returns what was removed."""
    removed = temp_files(path)
    for tmp in removed:
        tmp.unlink(missing_ok=True)
    return removed


def write_text_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically (see ``atomic_write``)."""
    with atomic_write(path, "w") as handle:
        handle.write(text)


def check_output_file(path: Path | None, suffix: str | None = None) -> None:
    """Fail before any work if ``path`` cannot be written as ``--out`` (a wrong ``suffix``, a
    missing or read-only folder, a folder in its place); None passes."""
    if path is None:
        return
    path = Path(path)
    if suffix is not None and path.suffix != suffix:
        raise OutputPathError(f"--out {path} must end in {suffix}")
    folder = path.parent if str(path.parent) else Path(".")
    if path.is_dir():
        raise OutputPathError(f"--out {path} is a folder; give a file path")
    if not folder.is_dir():
        raise OutputPathError(f"--out {path}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise OutputPathError(f"--out {path}: folder {folder} is not writable")
