"""A run folder: ``config.json``, ``attempts.parquet``, ``summary.json``, figures.

A folder is claimed by its ``config.json`` (format ``biteband-online-run``), whose
``experiment_key`` is the sha256 of the result-determining configuration (the experiment
config plus the sha256 of the checkpoint, the logged data set and the best-set table; not the
number of workers or the recording folder). Policy, checked before any work:

* a missing or empty folder is used;
* a folder whose config.json has another key holds a DIFFERENT experiment: refused;
* a folder with the same key already holds this run: refused unless ``force`` (then rewritten)
  or ``resume`` (its finished trials, kept under ``trials/`` while a run is in progress, are
  reused and only the rest run);
* a non-empty folder without a run config.json: refused (it is not ours to fill).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from biteband_sim.atomic import atomic_write
from biteband_sim.errors import OutputPathError
from biteband_sim.online.errors import RunFolderError

FORMAT_NAME = "biteband-online-run"
FORMAT_VERSION = 1


def check_run_folder(out: Path, key: str, force: bool, resume: bool = False) -> None:
    """Apply the policy above; create the folder when missing.

    Raises:
        RunFolderError: the folder holds another experiment, this one (without ``force`` or
            ``resume``), or unrelated files.
        OutputPathError: the folder cannot be created.
    """
    if out.exists() and not out.is_dir():
        raise OutputPathError(f"--out {out} is a file; give a folder")
    config_path = out / "config.json"
    if out.is_dir() and any(out.iterdir()):
        if not config_path.is_file():
            raise RunFolderError(f"--out {out} is not empty and holds no run config.json; give a new or empty folder")
        try:
            old = json.loads(config_path.read_text())
            old_key, old_fmt = old.get("experiment_key"), old.get("format")
        except (ValueError, OSError, AttributeError):
            old_key, old_fmt = None, None
        if old_fmt != FORMAT_NAME:
            raise RunFolderError(f"--out {out} holds a config.json that is not a {FORMAT_NAME} run; give a new folder")
        if old_key != key:
            what = f"{old.get('config', {}).get('experiment')} (key {str(old_key)[:12]})"
            raise RunFolderError(f"--out {out} already holds a different experiment, {what}; give a new folder")
        if not (force or resume):
            raise RunFolderError(f"--out {out} already holds this experiment (key {key[:12]}); pass --resume to finish it or --force to rerun it")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputPathError(f"cannot create --out {out}: {exc.strerror}") from None


def write_json(path: Path, payload: dict[str, Any]) -> None:
    """Write ``payload`` as indented JSON atomically."""
    with atomic_write(path, "w") as handle:
        json.dump(payload, handle, indent=1, sort_keys=False, allow_nan=False)
        handle.write("\n")
