"""``biteband scene --xml OUT.xml --food NAME [--background NAME] [--seed N]``: the assembled scene
as one MJCF file for MuJoCo's viewer (``python -m mujoco.viewer --mjcf OUT.xml``).

``register(subparsers)`` adds the subcommand; its handler is ``args.func(args) -> exit status``.
The scene written holds the arm, the fork, the item and the background that ``biteband attempt``
with the same food, seed and background starts from (drawn from the same seed streams as the
simulator's first world, ``world_item``), in the nominal lighting of ``assets/scene.xml``: the
per-world lighting and plate tint (perception) and the skewer weld (physics) are added by the
simulator, above this layer. The arm's mesh files are copied into ``OUT_meshes/`` beside the XML
(the item's meshes are inline), so the two travel together. MuJoCo's XML writer prints 6
significant digits: the file is a faithful picture of the scene, not a bit-exact copy of the
simulated model (which is compiled from the spec in memory).
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from biteband_sim.atomic import atomic_write
from biteband_sim.cli_support import EXIT_OK, add_seed, fail
from biteband_sim.errors import BitebandError, OutputPathError
from biteband_sim.foods import FOOD_NAMES, get_food
from biteband_sim.scene.background import (BACKGROUNDS, BackgroundLayout, check_background,
                                           place_item, sample_layout)
from biteband_sim.seed import check_seed

if TYPE_CHECKING:
    import mujoco

    from biteband_sim.foods.base import FoodItem, FoodType

_CLASSED_ELEMENTS = ("geoms", "joints", "sites", "cameras", "lights", "meshes",
                     "materials", "textures", "actuators", "equalities", "tendons")


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add ``scene`` to ``subparsers``."""
    p = subparsers.add_parser(
        "scene",
        help="write the assembled scene (arm, fork, food, background) as one MJCF file",
        description=(
            "Write the scene that `biteband attempt` with the same food, seed and background "
            "starts from as one MJCF file that MuJoCo's viewer opens "
            "(python -m mujoco.viewer --mjcf OUT.xml). The arm's meshes go into OUT_meshes/ "
            "beside it."
        ),
    )
    p.add_argument("--xml", required=True, type=Path, metavar="OUT.xml",
                   help="the MJCF file to write (its folder must exist)")
    p.add_argument("--food", required=True, metavar="NAME",
                   help=f"food item on the plate; one of: {', '.join(FOOD_NAMES)}")
    p.add_argument("--background", default="isolated", metavar="NAME",
                   help=f"what surrounds the item: {', '.join(BACKGROUNDS)} (default %(default)s)")
    add_seed(p, "seed of the item and background draws, as in `biteband attempt`")
    p.set_defaults(func=run)


def _check_xml_path(path: Path) -> Path:
    if path.suffix.lower() != ".xml":
        raise OutputPathError(f"--xml must name a .xml file, got {str(path)!r}")
    if path.is_dir():
        raise OutputPathError(f"--xml {str(path)!r} is a folder")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise OutputPathError(f"cannot write {path}: folder {parent} does not exist")
    return path


def world_item(food: FoodType, seed: int, background: str) -> tuple[FoodItem, BackgroundLayout]:
    """The item and background layout of the simulator's first world for ``seed``: the same
    draws from the same child streams of ``SeedSequence(seed)`` as ``runner.Simulator`` (the
    item stream is the first of four children, the background's the first child of the fourth;
    ``tests/scene/test_cli.py`` checks it against the simulator)."""
    item_seq, _noise, _aim, perception_seq = np.random.SeedSequence(seed).spawn(4)
    domain_seq, _sensor = perception_seq.spawn(2)
    item_rng = np.random.default_rng(item_seq)
    domain_rng = np.random.default_rng(domain_seq)
    item = food.sample(item_rng)
    layout = sample_layout(background, domain_rng)
    return place_item(item, layout, domain_rng), layout


def write_scene_xml(spec: mujoco.MjSpec, model: mujoco.MjModel, path: Path) -> list[Path]:
    """Write ``spec`` (compiled into ``model``) to ``path`` with its mesh files copied into
    ``<stem>_meshes/`` beside it; returns the files written (the XML last, each atomically)."""
    mesh_dir = path.parent / f"{path.stem}_meshes"
    sources = {}
    for i in range(model.nmesh):
        adr = int(model.mesh_pathadr[i])
        if adr >= 0:
            source = Path(model.paths[adr:].split(b"\0", 1)[0].decode())
            sources[source.name] = source
    written = []
    if sources:
        mesh_dir.mkdir(exist_ok=True)
        for name, source in sorted(sources.items()):
            with atomic_write(mesh_dir / name) as out, open(source, "rb") as src:
                shutil.copyfileobj(src, out)
            written.append(mesh_dir / name)
    spec = spec.copy()
    spec.meshdir = f"{mesh_dir.name}/"
    # Every element already holds its resolved attribute values. MuJoCo's writer nests an
    # attached part's default classes under the parent's with unprefixed asset names (the
    # forque's classes inherit the JACO's material "dark_gray", not "jaco/dark_gray"), so every
    # element is written against the main class: attributes in full, no class lookups.
    for kind in _CLASSED_ELEMENTS:
        for element in getattr(spec, kind):
            element.classname = spec.default
    xml = spec.to_xml()
    with atomic_write(path, "w") as out:
        out.write(xml)
    written.append(path)
    return written


def run(args: argparse.Namespace) -> int:
    """Handler of ``biteband scene``; every input is checked before anything is built."""
    try:
        food = get_food(args.food)
        background = check_background(args.background)
        seed = check_seed(args.seed)
        path = _check_xml_path(args.xml)
        from biteband_sim.scene.compose import compose_scene  # mujoco: only now

        item, layout = world_item(food, seed, background)
        composed = compose_scene(item, layout)
        write_scene_xml(composed.spec, composed.compile().model, path)
    except BitebandError as exc:
        return fail(exc)
    except OSError as exc:
        return fail(f"cannot write {args.xml}: {exc.strerror or exc}")
    print(f"wrote {path} (open it with: python -m mujoco.viewer --mjcf {path})")
    return EXIT_OK


__all__ = ["register", "run", "world_item", "write_scene_xml"]
