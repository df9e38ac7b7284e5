"""PNG figures in the style of Gordon et al. 2020, Figs. 6, 7 and 8 (matplotlib, Agg).

* ``fig6_cumulative_loss.png`` (Experiment 1): mean cumulative loss per learner with its
  bootstrap 95 % band, and a dashed vertical line per learner at the mean counted attempt after
  which every choice lay in its food's best set (all foods at once).
* ``fig7_cumulative_loss.png`` (Experiment 2): the same curves, the seen-food block shaded.
* ``fig8_ucb_per_pitch.png`` (Experiment 2, banana): LinUCB's success UCB per pitch (max over
  the rolls) before each counted attempt of one trial.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np

from biteband_sim.atomic import atomic_write
from biteband_sim.online.config import ExperimentConfig
from biteband_sim.online.learners import label

def _plt():  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: Path) -> Path:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=130, bbox_inches="tight")
    with atomic_write(path) as handle:
        handle.write(buffer.getvalue())
    return path


def _curves(ax: Any, config: ExperimentConfig, summary: dict[str, Any]) -> dict[str, Any]:
    colours = {}
    x = np.arange(1, len(config.schedule) + 1)
    for learner in config.learners:
        c = summary["learners"][learner]["curve"]
        mean = np.array([np.nan if v is None else v for v in c["mean"]], float)
        low = np.array([np.nan if v is None else v for v in c["ci_low"]], float)
        high = np.array([np.nan if v is None else v for v in c["ci_high"]], float)
        (line,) = ax.plot(x, mean, label=label(learner), lw=1.8)
        ax.fill_between(x, low, high, color=line.get_color(), alpha=0.18, lw=0)
        colours[learner] = line.get_color()
    ax.set_xlabel("counted attempt")
    ax.set_ylabel("cumulative loss (failures)")
    ax.set_xlim(0, len(config.schedule) + 1)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    return colours


def fig6(config: ExperimentConfig, summary: dict[str, Any], out: Path) -> Path:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 4.8))
    colours = _curves(ax, config, summary)
    for learner in config.learners:
        step = summary["learners"][learner]["convergence_all_foods"]["counted_step"]["mean"]
        ax.axvline(step, color=colours[learner], ls="--", lw=1.2, alpha=0.9)
    handles, labels = ax.get_legend_handles_labels()
    handles.append(plt.Line2D([], [], color="k", ls="--", lw=1.2))
    labels.append("converged on all foods (mean)")
    ax.legend(handles, labels, fontsize=8, loc="upper left")
    ax.set_title(f"Experiment 1: cumulative loss, mean and bootstrap 95 % band over {config.seeds} seeds")
    fig.tight_layout()
    path = _save(fig, out / "fig6_cumulative_loss.png")
    plt.close(fig)
    return path


def fig7(config: ExperimentConfig, summary: dict[str, Any], out: Path) -> Path:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 4.8))
    _curves(ax, config, summary)
    start = 0
    for bi, (food, n) in enumerate(config.blocks):
        if bi % 2 == 1:
            ax.axvspan(start + 0.5, start + n + 0.5, color="grey", alpha=0.15, lw=0)
        ax.text(start + n / 2 + 0.5, 0.98, food, transform=ax.get_xaxis_transform(), ha="center",
                va="top", fontsize=9)
        start += n
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0, 0.93))
    ax.set_title(f"Experiment 2 ({config.food}): cumulative loss, mean and 95 % band over "
                 f"{config.seeds} seeds\ntheta_0: {config.warm_start_label}", fontsize=10)
    fig.tight_layout()
    path = _save(fig, out / "fig7_cumulative_loss.png")
    plt.close(fig)
    return path


def fig8(config: ExperimentConfig, summary: dict[str, Any], out: Path) -> Path | None:
    data = summary.get("fig8")
    if not data:
        return None
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 4))
    series = data["success_ucb_per_pitch"]
    x = np.arange(1, len(data["foods"]) + 1)
    for pitch, values in series.items():
        ax.plot(x, values, marker="o", ms=3, label=pitch)
    start = 0
    for bi, (food, n) in enumerate(config.blocks):
        if bi % 2 == 1:
            ax.axvspan(start + 0.5, start + n + 0.5, color="grey", alpha=0.15, lw=0)
        start += n
    ax.set_xlabel("counted attempt")
    ax.set_ylabel("UCB of success (max over rolls)")
    ax.set_title(f"Experiment 2 ({config.food}): LinUCB's estimate per fork pitch, seed "
                 f"{data['seed']}\ntheta_0: {config.warm_start_label}", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = _save(fig, out / "fig8_ucb_per_pitch.png")
    plt.close(fig)
    return path


def write_figures(config: ExperimentConfig, summary: dict[str, Any], out: Path) -> list[Path]:
    """Write the experiment's figures into ``out``; return their paths."""
    if config.experiment == "exp1":
        return [fig6(config, summary, out)]
    paths = [fig7(config, summary, out)]
    p8 = fig8(config, summary, out)
    return paths + ([p8] if p8 is not None else [])
