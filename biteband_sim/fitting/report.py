"""The cross-validation report of a study folder: ``cv.json`` and ``cv.md`` (atomic writes)."""

from __future__ import annotations

import json
from pathlib import Path

from biteband_sim.atomic import write_text_atomic
from biteband_sim.fitting.cross_validation import CrossValidation
from biteband_sim.fitting.floor import FIGURES, FigureFloor

_LABELS = {"log_likelihood": "log-likelihood (sum over cells)", "mae": "MAE",
           "spearman": "Spearman rho (cell rates)", "best_agree": "best strategy agrees (foods)"}


def report_json(cv: CrossValidation, floor: dict[str, FigureFloor],
                scheme: str) -> dict[str, object]:
    return {"scheme": scheme, "evaluations": cv.evaluations,
            "cross_validated": cv.cross_validated.to_json_dict(),
            "in_sample": {**cv.in_sample.to_json_dict(), "evaluation": cv.in_sample_best},
            "noise_floor": {name: f.to_json_dict() for name, f in floor.items()},
            "folds": [f.to_json_dict() for f in cv.folds]}


def _value(value: object) -> str:
    if value is None:
        return "-"
    return f"{value:.3f}" if isinstance(value, float) else str(value)


def report_markdown(cv: CrossValidation, floor: dict[str, FigureFloor], scheme: str) -> str:
    """A table of the figures (cross-validated, in-sample, perfect simulator) and the folds."""
    foods = cv.cross_validated.foods
    lines = [f"Cross-validation over foods ({scheme}, {len(cv.folds)} folds, {cv.evaluations} "
             f"evaluated points, {cv.cross_validated.cells} cells of {foods} foods)", "",
             "| figure | cross-validated | in-sample | perfect simulator (mean, 90 %) |",
             "|---|---:|---:|---:|"]
    for name in FIGURES:
        f = floor.get(name)
        ref = "-" if f is None else f"{f.mean:.3f} ({f.q05:.3f}-{f.q95:.3f})"
        lines.append(f"| {_LABELS[name]} | {_value(getattr(cv.cross_validated, name))} | "
                     f"{_value(getattr(cv.in_sample, name))} | {ref} |")
    lines += ["", f"In-sample: the best point overall (evaluation {cv.in_sample_best}) on every "
              "cell. Cross-validated: each held-out food's cells scored by the point chosen on "
              "the other foods.", "", "| held out | chosen evaluation | held-out log-likelihood |"
              " parameters |", "|---|---:|---:|---|"]
    for fold in cv.folds:
        params = ", ".join(f"{k} {v:.3g}" for k, v in fold.params.items())
        lines.append(f"| {', '.join(fold.held_out)} | {fold.chosen} | "
                     f"{fold.held_out_log_likelihood:.3f} | {params} |")
    return "\n".join(lines) + "\n"


def write_report(root: Path, cv: CrossValidation, floor: dict[str, FigureFloor],
                 scheme: str) -> dict[str, object]:
    """``cv.json`` and ``cv.md`` in the study folder; returns the JSON document."""
    doc = report_json(cv, floor, scheme)
    write_text_atomic(Path(root) / "cv.json", json.dumps(doc, indent=1) + "\n")
    write_text_atomic(Path(root) / "cv.md", report_markdown(cv, floor, scheme))
    return doc


__all__ = ["report_json", "report_markdown", "write_report"]
