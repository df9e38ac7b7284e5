"""Apple: kept for callers of the attempt issue; the type itself is in the catalogue.

``APPLE_MATERIAL`` is the apple at mid ripeness: the attempt issue's values (puncture 2.2 N,
cutting 0.8 N, grip 45 N/m, tear 300 N/m, 840 kg/m^3, friction 0.35 / 0.25, solref 4 ms), which
the tine scaling in ``scaling.py`` is anchored on; the grip is that anchor times the calibration
factor ``scaling.GRIP_CALIBRATION`` (18 N/m).
"""

from __future__ import annotations

from biteband_sim.foods.catalogue import APPLE as APPLE_SPEC
from biteband_sim.foods.library import LibraryFood

APPLE_MATERIAL = APPLE_SPEC.material_for(0.5)


class Apple(LibraryFood):
    """The apple slice food type (its spec is a class attribute: subclasses need no __init__)."""

    spec = APPLE_SPEC
    name = APPLE_SPEC.name

    def __init__(self) -> None:
        super().__init__(APPLE_SPEC)


__all__ = ["APPLE_MATERIAL", "Apple"]
