"""``biteband tune``: the Fig. 5 hyper-parameter sweep on the doubly robust environment.

``register(subparsers)`` adds the subcommand to the main ``biteband`` parser. The run folder
(``--out``, default ``runs/tune/<param>``) receives ``config.json``, ``results.json`` and the
figures ``tune_<param>.png`` and ``curves_<param>.png``, each written atomically.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

from biteband_sim.atomic import atomic_write
from biteband_sim.bandit.environment import COST_SOURCES
from biteband_sim.bandit.sources import DATASET_ENV_VAR, DEFAULT_LOGGED_DATASET, resolve_dataset
from biteband_sim.bandit.tuning import DEFAULT_UNSEEN, PARAMS, SweepConfig, run_sweep
from biteband_sim.cli_support import EXIT_OK, add_seed, add_workers, backend_of, csv_list, fail
from biteband_sim.errors import BitebandError, ConfigError, OutputPathError

PROG = "biteband tune"


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``tune`` to ``subparsers``; its handler is ``args.func(args) -> exit status``."""
    p = subparsers.add_parser(
        "tune",
        help="hyper-parameter sweep on the doubly robust environment (paper Fig. 5)",
        description=(
            "Sweep one hyper-parameter on the doubly robust simulated environment and write "
            "JSON and PNG figures (pi* vs lambda/dim, cumulative loss vs epsilon/alpha)."
        ),
    )
    p.add_argument(
        "--dataset",
        default=None,
        help=(
            f"logged data set (.npz or .parquet) or 'synthetic'; default ${DATASET_ENV_VAR}, "
            f"else {DEFAULT_LOGGED_DATASET} if present, else synthetic"
        ),
    )
    p.add_argument(
        "--unseen",
        default=",".join(DEFAULT_UNSEEN),
        help="comma-separated foods the environment serves (default %(default)s)",
    )
    p.add_argument("--param", required=True, choices=PARAMS, help="the swept parameter")
    p.add_argument(
        "--values", nargs="+", default=None, help="values (space- or comma-separated)"
    )
    p.add_argument("--seeds", type=int, default=8, help="runs per value (default %(default)s)")
    p.add_argument("--horizon", type=int, default=150, help="rounds per run (default %(default)s)")
    add_workers(p)
    p.add_argument("--lam", type=float, default=100.0, help="lambda when not swept")
    p.add_argument("--epsilon", type=float, default=0.1, help="epsilon when not swept")
    p.add_argument("--alpha", type=float, default=0.01, help="alpha when not swept")
    p.add_argument("--dim", type=int, default=None, help="feature dim when not swept")
    p.add_argument("--costs", choices=COST_SOURCES, default="auto", help="cost source")
    p.add_argument("--warm-start", action="store_true", help="pre-fit on the seen foods (DR)")
    add_seed(p, "base seed of every generator")
    p.add_argument("--json", action="store_true", help="print the results JSON to stdout")
    p.add_argument("--out", type=Path, default=None, help="run folder (default runs/tune/<param>)")
    p.set_defaults(func=run_tune)


def _parse_values(raw: list[str] | None) -> tuple[float, ...]:
    if not raw:
        return ()
    out = []
    for token in ",".join(raw).split(","):
        token = token.strip()
        if not token:
            continue
        try:
            out.append(float(token))
        except ValueError:
            raise ConfigError(f"--values must be numbers, got {token!r}") from None
    return tuple(out)


def _write_json(path: Path, payload: Any) -> None:
    with atomic_write(path, "w") as handle:
        json.dump(payload, handle, indent=2)
        handle.write("\n")


def _summary_lines(result_dict: dict[str, Any]) -> list[str]:
    cfg = result_dict["config"]
    lines = [
        f"tune {cfg['param']}: {result_dict['dataset']} data, {result_dict['costs']} costs, "
        f"unseen={','.join(cfg['unseen'])} ({result_dict['pool_size']} items), "
        f"{cfg['seeds']} seeds x {cfg['horizon']} rounds"
    ]
    for row in result_dict["rows"]:
        ps = row["pi_star"]
        parts = [f"{cfg['param']}={row['value']:<8g} pi*={ps['mean']:.3f} [{ps['ci_low']:.3f}, {ps['ci_high']:.3f}]"]
        for kind, stats in row["policies"].items():
            c = stats["cumulative_loss"]
            parts.append(f"{kind}={c['mean']:.1f} [{c['ci_low']:.1f}, {c['ci_high']:.1f}]")
        lines.append("  ".join(parts))
    return lines


def run_tune(args: argparse.Namespace) -> int:
    """Handler of ``biteband tune``; returns the exit status (2 on bad input, one stderr line)."""
    try:
        config = SweepConfig(
            param=args.param,
            values=_parse_values(args.values),
            unseen=csv_list(args.unseen),
            seeds=args.seeds,
            horizon=args.horizon,
            lam=args.lam,
            epsilon=args.epsilon,
            alpha=args.alpha,
            dim=args.dim,
            cost_source=args.costs,
            warm_start=args.warm_start,
            base_seed=args.seed,
        )
        out_dir = args.out if args.out is not None else Path("runs") / "tune" / args.param
        dataset = resolve_dataset(args.dataset, synthetic_seed=args.seed)
        started = time.perf_counter()
        result = run_sweep(dataset, config, workers=args.workers, backend=backend_of(args))
        payload = result.to_dict()
        payload["elapsed_s"] = round(time.perf_counter() - started, 3)
        try:
            out_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputPathError(f"cannot create {out_dir}: {exc.strerror}") from None
        _write_json(out_dir / "config.json", payload["config"] | {"dataset": payload["dataset"]})
        _write_json(out_dir / "results.json", payload)
        from biteband_sim.bandit.plots import write_figures  # matplotlib only when plotting

        figures = write_figures(result, out_dir)
    except BitebandError as exc:
        return fail(exc, PROG)
    if args.json:
        json.dump(payload, sys.stdout)
        sys.stdout.write("\n")
    else:
        for line in _summary_lines(payload):
            print(line)
        print(f"wrote {out_dir / 'results.json'}, " + ", ".join(str(f) for f in figures))
    return EXIT_OK
