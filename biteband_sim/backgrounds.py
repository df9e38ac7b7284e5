"""The backgrounds an item can lie on: the one definition of their names.

``isolated`` is the bare plate, ``wall`` puts the item against the plate's rim, ``lettuce`` on a
bed of leaves (the SPANet data set's three conditions). The scene builds them
(``biteband_sim.scene.background``, which re-exports ``BACKGROUNDS``); the real-robot data, the
studies and the CLIs name them from here, so a name list never needs the scene (or MuJoCo).
"""

from __future__ import annotations

from biteband_sim.errors import InvalidChoice

BACKGROUNDS: tuple[str, ...] = ("isolated", "wall", "lettuce")


def check_background(name: str) -> str:
    """``name`` if it is a background, else ``InvalidChoice`` naming the valid ones."""
    if name not in BACKGROUNDS:
        raise InvalidChoice("background", name, BACKGROUNDS)
    return name


__all__ = ["BACKGROUNDS", "check_background"]
