"""The finished trials of a study in progress, kept beside its ``--out`` so it can be resumed.

While ``success-table`` or ``stress`` runs with ``--out OUT``, every trial that finishes is
appended to ``OUT.partial.jsonl`` (JSON lines, flushed and synced one by one): a header line
(format, command, the run's configuration and its sha256, the code that runs it:
``biteband_sim.code_version``), then one line ``{"trial": KEY, "result": ...}`` per trial, KEY
being the trial's identity (food, action, background, trial index for the table; the attempt
index for the stress test). The file goes once OUT is written. Policy, checked before any work:

* no partial file: the run starts one (``--resume`` too: there is nothing to resume);
* a partial file and neither ``resume`` nor ``force``: refused, naming both;
* ``force``: the partial file is deleted and every trial runs;
* ``resume``: a file of another configuration is refused (start over with ``force``, or use
  another ``--out``); a file other code wrote is refused unless ``any_code`` (the header then
  lists that code under ``resumed_from_code``); otherwise its trials are reused and only the
  rest run. A torn last line (the process died while writing it) is dropped; the file is
  rewritten atomically without it before new lines are appended.

Temp files of atomic writes of OUT or of the partial file that a killed run left
(``.NAME.*.tmp``) are deleted when the next run opens the file.

A trial is a pure function of its identity and the configuration, so the resumed study's
result is the one an undisturbed run gives.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TypeVar

from biteband_sim.atomic import atomic_write, remove_temp_files
from biteband_sim.code_version import CodeIdentity, code_identity
from biteband_sim.errors import BitebandError
from biteband_sim.worker_pool import LOCAL, Backend, map_trials

T = TypeVar("T")
R = TypeVar("R")

FORMAT_NAME = "biteband-partial-results"
FORMAT_VERSION = 1
SUFFIX = ".partial.jsonl"
CODE_FIELD = "code"
EARLIER_CODE_FIELD = "resumed_from_code"


class PartialResultsError(BitebandError):
    """A partial-results file that may not be resumed or overwritten as asked."""


def partial_path(out: Path) -> Path:
    """``OUT.partial.jsonl``: where the finished trials of a run writing ``out`` are kept."""
    out = Path(out)
    return out.with_name(out.name + SUFFIX)


def config_key(command: str, config: dict[str, Any]) -> str:
    """The sha256 of the canonical JSON of (command, result-determining configuration)."""
    text = json.dumps({"command": command, "config": config}, sort_keys=True,
                      separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


class PartialResults:
    """The partial-results file of one run: ``open`` it (the policy above), ``append`` each
    finished trial, ``remove`` it once the output is written.

    Attributes:
        path: the file (``partial_path(out)``).
        done: trial key -> result (JSON value) of the trials found on ``open``.
    """

    def __init__(self, out: Path, command: str, config: dict[str, Any]) -> None:
        self.out = Path(out)
        self.path = partial_path(out)
        self.command = command
        self.config = config
        self.key = config_key(command, config)
        self.done: dict[str, Any] = {}

    def open(self, resume: bool, force: bool, any_code: bool = False) -> dict[str, Any]:
        """Apply the policy, (re)write the file's header and valid lines; returns ``done``.

        Temp files that a killed atomic write of the output or of this file left are deleted.

        Raises:
            PartialResultsError: see the module docstring; an unreadable file.
        """
        for path in (self.out, self.path):
            remove_temp_files(path)
        header = self._header({})
        if self.path.exists() and force:
            self.path.unlink()
        elif self.path.exists():
            if not resume:
                raise PartialResultsError(
                    f"{self.path} holds the finished trials of an interrupted run: pass "
                    "--resume to finish it or --force to start over")
            old, self.done = self._read()
            self._check_config(old)
            header = self._header(self._check_code(old, any_code))
        self._rewrite(header)
        return self.done

    def append(self, trial: str, result: Any) -> None:
        """Add one finished trial: one line, flushed and synced before returning (a process
        killed meanwhile leaves at most a torn last line)."""
        with open(self.path, "a", encoding="utf-8") as handle:
            handle.write(json.dumps({"trial": trial, "result": result}) + "\n")
            handle.flush()
            os.fsync(handle.fileno())

    def remove(self) -> None:
        """Delete the file (the run's output is written)."""
        self.path.unlink(missing_ok=True)

    def _header(self, code_fields: dict[str, Any]) -> dict[str, Any]:
        return {"format": FORMAT_NAME, "format_version": FORMAT_VERSION,
                "command": self.command, "config_key": self.key, "config": self.config,
                CODE_FIELD: code_identity().to_json_dict(), **code_fields}

    def _rewrite(self, header: dict[str, Any]) -> None:
        with atomic_write(self.path, "w") as handle:
            handle.write(json.dumps(header) + "\n")
            for trial, result in self.done.items():
                handle.write(json.dumps({"trial": trial, "result": result}) + "\n")

    def _read(self) -> tuple[dict[str, Any], dict[str, Any]]:
        """(header, trial key -> result) of the file; a torn last line is dropped."""
        try:
            lines = self.path.read_text(encoding="utf-8").split("\n")
        except (OSError, UnicodeDecodeError) as exc:
            raise PartialResultsError(f"cannot read {self.path}: {exc}; pass --force to start over") from None
        records = []
        for i, line in enumerate(lines):
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError:
                if i < len(lines) - 1:
                    raise PartialResultsError(
                        f"{self.path} line {i + 1} is not JSON (edited?); pass --force to start over") from None
        if not records or not isinstance(records[0], dict) or records[0].get("format") != FORMAT_NAME:
            raise PartialResultsError(f"{self.path} is not a {FORMAT_NAME} file; pass --force to start over")
        done = {r["trial"]: r["result"] for r in records[1:]
                if isinstance(r, dict) and isinstance(r.get("trial"), str) and "result" in r}
        return records[0], done

    def _check_config(self, old: dict[str, Any]) -> None:
        if old.get("config_key") != self.key:
            raise PartialResultsError(
                f"{self.path} holds the trials of a different {old.get('command')} run (config "
                f"{str(old.get('config'))[:120]}); pass --force to start over, or use another --out")

    def _check_code(self, old: dict[str, Any], any_code: bool) -> dict[str, Any]:
        """The ``resumed_from_code`` field of the rewritten header ({} when none is due);
        refuses other code unless ``any_code``."""
        current = code_identity()
        earlier = old.get(EARLIER_CODE_FIELD)
        earlier = list(earlier) if isinstance(earlier, list) else []
        recorded = CodeIdentity.from_json_dict(old.get(CODE_FIELD))
        if recorded is not None and recorded.same_code(current):
            return {EARLIER_CODE_FIELD: earlier} if earlier else {}
        label = "unknown code" if recorded is None else recorded.label()
        if not any_code:
            raise PartialResultsError(
                f"{self.path} was written by other code, {label}, this is {current.label()}: "
                "pass --resume-any-code to mix their trials anyway, or --force to rerun")
        earlier.append(recorded.to_json_dict() if recorded is not None
                       else {"package_version": None, "source_sha256": None})
        return {EARLIER_CODE_FIELD: earlier}


def map_resumable(fn: Callable[[T], R], items: Sequence[T], keys: Sequence[str],
                  store: PartialResults | None, encode: Callable[[R], Any],
                  decode: Callable[[Any], R], workers: int, desc: str, progress: bool = True,
                  backend: Backend = LOCAL) -> list[R]:
    """``map_trials(fn, items, ...)``, reusing the results ``store`` holds under ``keys`` (one
    per item) and appending each fresh one to it as it arrives; None: no store."""
    done = {} if store is None else store.done
    todo = [i for i, key in enumerate(keys) if key not in done]

    def save(j: int, result: R) -> None:
        if store is not None:
            store.append(keys[todo[j]], encode(result))

    fresh = map_trials(fn, [items[i] for i in todo], workers, desc, progress, on_result=save,
                       backend=backend)
    by_index = dict(zip(todo, fresh))
    return [by_index[i] if i in by_index else decode(done[keys[i]]) for i in range(len(items))]


__all__ = ["FORMAT_NAME", "PartialResults", "PartialResultsError", "SUFFIX", "config_key",
           "map_resumable", "partial_path"]
