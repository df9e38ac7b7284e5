"""How far an arched item gives under one tine at its crown, before that tine's skin fails.

A pepper strip lies skin side up on its two long cut edges, and celery's C-section on the tips
of the C: each bridges the gap between its supports like a beam across its width. A tine
pressing the crown with force ``P`` deflects it by about that of a simply supported beam of span
``w`` (the distance between the supports), width ``b ~ w`` and thickness ``t`` (the wall),
carrying a central load (Roark, "Formulas for Stress and Strain", table 8.1, case 1e):

    delta = P w^3 / (48 E I),  I = b t^3 / 12,  b = w   =>   delta = P w^2 / (4 E t^3)

with ``E`` the flesh's modulus. At the skin's puncture force (``P = puncture_force_n``) this is
how much lower a neighbouring tine's point of contact may lie and still be pressing when the
first tip pierces: on a pepper strip's arch (radius 30-45 mm) the outer tines of a row across it
meet the wall 0.9-1.4 mm lower than the middle ones. The curved shell is stiffer than a
straight beam (arch action), so this is an upper estimate. Items resting on their underside
give nothing here: only their tips indent (``physics.skewer.INDENT_AT_PUNCTURE_M``).
"""

from __future__ import annotations

import numpy as np

from biteband_sim.foods import geometry

# A vertex within this height of the item's lowest point touches the plate [m].
SUPPORT_TOLERANCE_M = 0.0003


def support_span_m(vertices_m: np.ndarray) -> float:
    """Distance across the item (item-frame y) between its outermost points on the plate."""
    v = np.asarray(vertices_m)
    on_plate = v[v[:, 2] <= v[:, 2].min() + SUPPORT_TOLERANCE_M]
    return float(np.ptp(on_plate[:, 1]))


def crown_give_m(vertices_m: np.ndarray, faces: np.ndarray, load_n: float,
                 modulus_pa: float) -> float:
    """Deflection [m] of the item's crown (the item-frame origin's vertical) under ``load_n``
    as a beam across its support span; 0 where the vertical there misses the item."""
    wall = geometry.vertical_chord_m(vertices_m, faces, 0.0, 0.0)
    if wall <= 0.0:
        return 0.0
    span = support_span_m(vertices_m)
    return load_n * span**2 / (4.0 * modulus_pa * wall**3)


__all__ = ["SUPPORT_TOLERANCE_M", "crown_give_m", "support_span_m"]
