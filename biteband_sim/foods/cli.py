"""``biteband foods [--json]``: every food type with its parameters, units and sources.

``register(subparsers)`` adds the subcommand; its handler is ``args.func(args) -> exit status``.
Values are the nominal (mid-ripeness) item's; per-item values vary with ripeness and size.
Builds no geometry (no coacd), so it is fast.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from biteband_sim.cli_support import EXIT_OK
from biteband_sim.foods import FOOD_TYPES, scaling


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``foods`` to ``subparsers``."""
    p = subparsers.add_parser(
        "foods",
        help="list the food types with their physical parameters, units and sources",
        description=(
            "List every modelled food type with its nominal (mid-ripeness) physical parameters, "
            "their units and one-line sources. Per-tine forces are derived from the literature "
            "figures by the scaling in biteband_sim/foods/scaling.py (see docs/foods.md)."
        ),
    )
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=run)


def describe_all() -> dict[str, Any]:
    """Every type's ``describe()`` plus the tine-scaling constants, JSON-ready."""
    return {
        "foods": {name: t.describe() for name, t in FOOD_TYPES.items()},
        "tine_scaling": {
            "tip_area_m2": scaling.TIP_AREA_M2,
            "tip_perimeter_m": scaling.TIP_PERIMETER_M,
            "shank_perimeter_m": scaling.SHANK_PERIMETER_M,
            "bourne_shear_ratio_m": scaling.BOURNE_SHEAR_RATIO_M,
            "cutting_coeff": scaling.CUTTING_COEFF,
            "grip_coeff": scaling.GRIP_COEFF,
            "tear_coeff": scaling.TEAR_COEFF,
        },
    }


def _fmt(value: Any) -> str:
    if value is None:
        return "None"
    if isinstance(value, list):
        return "(" + ", ".join(_fmt(v) for v in value) + ")"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def run(args: argparse.Namespace) -> int:
    data = describe_all()
    if args.json:
        json.dump(data, sys.stdout, indent=2)
        sys.stdout.write("\n")
        return EXIT_OK
    out = []
    for name, d in data["foods"].items():
        out.append(f"{name}  ({d['cut']}; ripeness: {d['ripeness']}; "
                   f"{'coacd parts' if d['decomposed'] else 'one convex part'})")
        for key, p in d["parameters"].items():
            out.append(f"  {key:20s} {_fmt(p['value']):>28s} {p['unit']:16s} {p['source']}")
        out.append("")
    sc = data["tine_scaling"]
    out.append("tine scaling: tip {:.2g} m^2, perimeter {:.2g} m; shank perimeter {:.2g} m; "
               "Bourne Ks/Kc {:.2g} m; cutting/grip/tear coefficients {:.3g} / {:.3g} / {:.3g} "
               "(anchored on the apple)".format(sc["tip_area_m2"], sc["tip_perimeter_m"],
                                                sc["shank_perimeter_m"], sc["bourne_shear_ratio_m"],
                                                sc["cutting_coeff"], sc["grip_coeff"], sc["tear_coeff"]))
    print("\n".join(out))
    return EXIT_OK
