"""The evaluated points of a study: parameters, per-cell counts and log-likelihoods, on disk.

Each evaluation is one line of ``evaluations.jsonl`` in the study folder, appended (flushed and
synced) the moment it finishes: its index (0, 1, ... in the order evaluated), the optimizer's
trial number, every parameter's value, the total log-likelihood, the MAE, and per cell
``[food, background, action, real k, real n, sim successes, sim counted, log-likelihood]``.
A cross-validation reads these cells back and never simulates. A torn last line (the process
died while writing it) is dropped when the file is read. ``evaluations.csv`` is the same table
without the cells (one row per evaluation), rewritten atomically after each one.
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from biteband_sim.atomic import write_text_atomic
from biteband_sim.fitting.cells import Cell
from biteband_sim.fitting.errors import CalibrationError
from biteband_sim.fitting.scores import figures, log_likelihoods


@dataclass(frozen=True)
class Evaluation:
    """One evaluated point.

    Attributes:
        index: its place in the study (0 = first evaluated).
        trial: the optimizer's trial number (differs from ``index`` after a failed trial).
        params: every physics parameter's value at the point (fitted and fixed).
        cells: the point's cells (real and simulated counts).
    """

    index: int
    trial: int
    params: dict[str, float]
    cells: tuple[Cell, ...]

    @property
    def log_likelihood(self) -> float:
        return float(log_likelihoods(self.cells).sum())

    @property
    def mae(self) -> float | None:
        return figures(self.cells).mae

    def food_log_likelihoods(self) -> dict[str, float]:
        """Per food, the sum over its cells (all backgrounds)."""
        out: dict[str, float] = {}
        for cell, ll in zip(self.cells, log_likelihoods(self.cells)):
            out[cell.food] = out.get(cell.food, 0.0) + float(ll)
        return out

    def to_json_dict(self) -> dict[str, object]:
        lls = log_likelihoods(self.cells)
        return {"index": self.index, "trial": self.trial, "params": self.params,
                "log_likelihood": self.log_likelihood, "mae": self.mae,
                "cells": [[c.food, c.background, c.action, c.real_successes, c.real_trials,
                           c.sim_successes, c.sim_counted, float(ll)]
                          for c, ll in zip(self.cells, lls)]}

    @classmethod
    def from_json_dict(cls, data: dict[str, object]) -> Evaluation:
        cells = tuple(Cell(str(f), str(b), str(a), int(k), int(n), int(s), int(m))
                      for f, b, a, k, n, s, m, _ in data["cells"])  # type: ignore[attr-defined]
        params = {str(k): float(v) for k, v in data["params"].items()}  # type: ignore[attr-defined]
        return cls(int(data["index"]), int(data["trial"]), params, cells)  # type: ignore[arg-type]


def append_evaluation(path: Path, evaluation: Evaluation) -> None:
    """Add one line to ``path``, flushed and synced before returning."""
    with open(path, "a", encoding="utf-8") as handle:
        handle.write(json.dumps(evaluation.to_json_dict()) + "\n")
        handle.flush()
        os.fsync(handle.fileno())


def read_evaluations(path: Path) -> list[Evaluation]:
    """The evaluations of ``path`` (none when it does not exist); a torn last line is dropped
    and the file rewritten without it.

    Raises:
        CalibrationError: a line other than the last is not an evaluation (edited?).
    """
    if not path.exists():
        return []
    lines = path.read_text(encoding="utf-8").split("\n")
    out = []
    for i, line in enumerate(lines):
        try:
            out.append(Evaluation.from_json_dict(json.loads(line)))
        except (json.JSONDecodeError, KeyError, TypeError, ValueError):
            if i < len(lines) - 1:
                raise CalibrationError(f"{path} line {i + 1} is not an evaluation (edited?); "
                                       "pass --force to start over") from None
    if len(out) != sum(1 for line in lines if line):
        write_text_atomic(path, "".join(json.dumps(e.to_json_dict()) + "\n" for e in out))
    if [e.index for e in out] != list(range(len(out))):
        raise CalibrationError(f"{path} does not hold evaluations 0..{len(out) - 1} in order")
    return out


def evaluations_csv(evaluations: Sequence[Evaluation]) -> str:
    """One row per evaluation: index, trial, each parameter, log-likelihood, MAE."""
    names = list(evaluations[0].params) if evaluations else []
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["index", "trial", *names, "log_likelihood", "mae"])
    for e in evaluations:
        mae = e.mae
        writer.writerow([e.index, e.trial, *(repr(e.params[n]) for n in names),
                         repr(e.log_likelihood), "" if mae is None else repr(mae)])
    return buffer.getvalue()


def best_evaluation(evaluations: Sequence[Evaluation]) -> Evaluation:
    """The evaluation of largest log-likelihood (the first of equals).

    Raises:
        CalibrationError: no evaluation.
    """
    if not evaluations:
        raise CalibrationError("the study has no evaluation yet")
    return max(evaluations, key=lambda e: (e.log_likelihood, -e.index))


__all__ = ["Evaluation", "append_evaluation", "best_evaluation", "evaluations_csv",
           "read_evaluations"]
