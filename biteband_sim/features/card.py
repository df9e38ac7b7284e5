"""Model cards: ``models/NAME.md`` (for people) and ``models/NAME.json`` (for scripts) next to
the checkpoint ``models/NAME.pt``; both written atomically from the training report."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from biteband_sim.atomic import atomic_write

CARD_FORMAT = "biteband-featurizer-card"
CARD_VERSION = 1


def card_paths(checkpoint: str | Path) -> tuple[Path, Path]:
    """(markdown, json) paths of a checkpoint's model card."""
    path = Path(checkpoint)
    return path.with_suffix(".md"), path.with_suffix(".json")


def _fmt(value: Any, digits: int = 3) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return str(value)


def card_markdown(card: dict[str, Any]) -> str:
    """The human-readable card."""
    data, timing = card["data"], card["timing"]
    cfg = card["train_config"]
    lines = [
        f"# Featurizer `{card['name']}`",
        "",
        "SPANet-like RGBD CNN (see `docs/featurizer.md`); its penultimate layer "
        f"(d = {card['dim']}, ReLU) is the bandit's context phi(x).",
        "",
        "| field | value |",
        "| --- | --- |",
        f"| checkpoint | `{card['checkpoint']}` ({card['checkpoint_bytes'] / 1e6:.2f} MB, sha256 `{card['checkpoint_sha256'][:16]}`) |",
        f"| data set | `{data['path']}`: {data['n_rows']} attempts, {data['n_usable']} with an outcome |",
        f"| excluded foods | {', '.join(card['excluded_foods']) or '(none)'} |",
        f"| included foods | {', '.join(card['included_foods'])} |",
        f"| train / val / excluded-eval contexts | {data['n_train']} / {data['n_val']} / {data['n_excluded_eval']} |",
        f"| d | {card['dim']} |",
        f"| parameters | {card['model']['n_parameters']:,} |",
        f"| epochs, batch, lr, weight decay | {cfg['epochs']}, {cfg['batch_size']}, {cfg['learning_rate']}, {cfg['weight_decay']} |",
        f"| final train / val loss (masked MSE on DR targets) | {_fmt(card['train_loss'], 4)} / {_fmt(card['val_loss'], 4)} "
        f"(untrained val loss {_fmt(card.get('initial_val_loss'), 4)}) |",
        f"| training wall time | {timing['wall_time_s']:.1f} s ({timing['s_per_epoch']:.1f} s/epoch, "
        f"{timing['s_per_epoch_per_1000']:.1f} s/epoch per 1000 contexts, {timing['num_threads']} threads) |",
        f"| seed | {card['seed']} |",
        f"| torch | {card['versions']['torch']} |",
        "",
        "## Greedy success per food (doubly robust estimate)",
        "",
        "Held-out contexts of the training foods, then every attempt of the excluded foods. "
        "`greedy`: success of the network's argmax action; `random`: uniform action; `best`: the "
        "best fixed action for that food. DR values are unbiased but noisy (they leave [0, 1]).",
        "",
        "| food | split | n | greedy (DR) | random (DR) | best action (DR) | greedy (true) |",
        "| --- | --- | ---: | ---: | ---: | --- | ---: |",
    ]
    for split in ("validation", "excluded"):
        for food, v in card[split]["per_food"].items():
            lines.append(
                f"| {food} | {split} | {v['n']} | {_fmt(v['greedy_success_dr'])} | "
                f"{_fmt(v['random_success_dr'])} | {v['best_action_dr']} {_fmt(v['best_success_dr'])} | "
                f"{_fmt(v.get('greedy_success_true'))} |"
            )
    lines += ["", "## Loss per epoch", "", "| epoch | train | val | wall [s] |", "| ---: | ---: | ---: | ---: |"]
    for h in card["history"]:
        lines.append(f"| {h['epoch']} | {h['train_loss']:.4f} | {h['val_loss']:.4f} | {h['train_wall_s']:.1f} |")
    return "\n".join(lines) + "\n"


def write_model_card(report: dict[str, Any], checkpoint: str | Path) -> tuple[Path, Path]:
    """Write the card of ``checkpoint`` (which must exist) from a training report."""
    path = Path(checkpoint)
    blob = path.read_bytes()
    card = {
        "format": CARD_FORMAT,
        "version": CARD_VERSION,
        "name": path.stem,
        "checkpoint": path.name,
        "checkpoint_bytes": len(blob),
        "checkpoint_sha256": hashlib.sha256(blob).hexdigest(),
        **report,
    }
    md_path, json_path = card_paths(path)
    with atomic_write(json_path, "w") as handle:
        json.dump(card, handle, indent=1, sort_keys=False)
        handle.write("\n")
    with atomic_write(md_path, "w") as handle:
        handle.write(card_markdown(card))
    return md_path, json_path
