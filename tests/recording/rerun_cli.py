"""The rerun command line the recording tests verify files with."""

from __future__ import annotations

import pathlib
import shutil
import sys


def rerun_cli() -> list[str]:
    """The rerun executable next to this Python, else the one on PATH, else `python -m rerun`."""
    beside_python = pathlib.Path(sys.executable).parent / "rerun"
    if beside_python.exists():
        return [str(beside_python)]
    on_path = shutil.which("rerun")
    return [on_path] if on_path else [sys.executable, "-m", "rerun"]
