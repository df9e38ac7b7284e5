"""A run folder: ``config.json``, ``attempts.parquet``, ``summary.json``, figures.

A folder is claimed by its ``config.json`` (format ``biteband-online-run``), whose
``experiment_key`` is the sha256 of the result-determining configuration (the experiment
config plus the sha256 of the checkpoint, the logged data set and the best-set table; not the
number of workers or the recording folder). Policy, checked before any work:

* a missing or empty folder is used (temp files of atomic writes a killed run left count as
  empty; ``remove_debris`` deletes them);
* a folder whose config.json has another key holds a DIFFERENT experiment: refused;
* a folder with the same key already holds this run: refused unless ``force`` (then rewritten)
  or ``resume`` (its finished trials, kept under ``trials/`` while a run is in progress, are
  reused and only the rest run);
* a non-empty folder without a run config.json: refused (it is not ours to fill);
* ``resume`` of a folder that other code wrote is refused unless ``any_code``: config.json's
  ``code`` field records the package version and source hash (``biteband_sim.code_version``)
  of the code that wrote it, and a resumed run would otherwise mix trials of two code versions
  (a folder written before the field existed counts as other code). ``force`` needs no check:
  it reruns everything with the code at hand.

The experiment key stays the configuration's identity only: the same experiment run by other
code is still "this experiment", so ``--force`` reruns it in place.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from biteband_sim.atomic import atomic_write
from biteband_sim.code_version import PACKAGE_NAME, CodeIdentity, code_identity
from biteband_sim.errors import OutputPathError
from biteband_sim.online.errors import RunFolderError

FORMAT_NAME = "biteband-online-run"
FORMAT_VERSION = 1
CODE_FIELD = "code"  # config.json: the CodeIdentity of the code that wrote the folder
EARLIER_CODE_FIELD = "resumed_from_code"  # config.json: other code a --resume-any-code resume kept trials of


def check_run_folder(out: Path, key: str, force: bool, resume: bool = False,
                     any_code: bool = False) -> dict[str, Any]:
    """Apply the policy above; create the folder when missing.

    Returns:
        The code fields of the config.json to write: ``code`` (this process's identity) and,
        when a resumed folder holds trials of other code, ``resumed_from_code`` (the list of
        those codes' identities, oldest first; ``source_sha256`` None where unknown).

    Raises:
        RunFolderError: the folder holds another experiment, this one (without ``force`` or
            ``resume``), unrelated files, or (``resume`` without ``force`` or ``any_code``) a run
            written by other code.
        OutputPathError: the folder cannot be created.
    """
    fields: dict[str, Any] = {CODE_FIELD: code_identity().to_json_dict()}
    if out.exists() and not out.is_dir():
        raise OutputPathError(f"--out {out} is a file; give a folder")
    config_path = out / "config.json"
    if out.is_dir() and any(not _is_debris(p) for p in out.iterdir()):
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
        if not force:
            fields.update(_check_code(out, old, any_code))
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputPathError(f"cannot create --out {out}: {exc.strerror}") from None
    return fields


def _check_code(out: Path, old: dict[str, Any], any_code: bool) -> dict[str, Any]:
    """The ``resumed_from_code`` field for resuming the folder whose config.json is ``old``
    ({} when none is due); refuses other code unless ``any_code``."""
    current = code_identity()
    earlier = old.get(EARLIER_CODE_FIELD)
    earlier = list(earlier) if isinstance(earlier, list) else []
    recorded = CodeIdentity.from_json_dict(old.get(CODE_FIELD))
    if recorded is None:
        version = old.get("package_version")
        written_by = f"{PACKAGE_NAME} {version}" if isinstance(version, str) else "an unknown version"
        if not any_code:
            raise RunFolderError(
                f"--out {out} predates code hashing (its config.json names no source hash; "
                f"written by {written_by}, source unknown), this is "
                f"{current.label()}: pass --resume-any-code to resume it anyway, or --force to rerun")
        earlier.append({"package_version": version, "source_sha256": None})
    elif not recorded.same_code(current):
        if not any_code:
            raise RunFolderError(
                f"--out {out} was written by other code, {recorded.label()}, this is "
                f"{current.label()}: pass --resume-any-code to mix their trials anyway, or "
                "--force to rerun")
        earlier.append(recorded.to_json_dict())
    return {EARLIER_CODE_FIELD: earlier} if earlier else {}


def _is_debris(path: Path) -> bool:
    """A temp file of an atomic write (``.NAME.*.tmp``) whose process died before the rename."""
    return path.name.startswith(".") and path.name.endswith(".tmp") and path.is_file()


def remove_debris(folder: Path) -> list[Path]:
    """Delete the temp files that atomic writes of a killed run left in ``folder`` (the run
    folder, or its trials); returns what was removed. Call it once the folder is ours
    (``check_run_folder`` passed)."""
    removed = [p for p in folder.iterdir() if _is_debris(p)] if folder.is_dir() else []
    for path in removed:
        path.unlink(missing_ok=True)
    return removed


def write_json(path: Path, payload: dict[str, Any]) -> None:
    """Write ``payload`` as indented JSON atomically."""
    with atomic_write(path, "w") as handle:
        json.dump(payload, handle, indent=1, sort_keys=False, allow_nan=False)
        handle.write("\n")
