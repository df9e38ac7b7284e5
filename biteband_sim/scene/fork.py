"""The instrumented fork ("forque"), as ``assets/forque/forque.xml`` builds it: holder, 6-axis
F/T sensor, dinner fork with 4 tines. The XML is the model; these constants mirror the numbers
the code needs (the skewer model, the tool offset) and ``tests/scene/test_assets.py`` checks each
against the XML.

Frames: the fork body's frame is the sensor's measurement frame (tool side of the ATI Nano25);
its z axis points along the tines from handle to tips, x along the row of tines. The tool site
``tool`` sits at the centre of the four tine tips with the same orientation.
"""

from __future__ import annotations

import numpy as np

from biteband_sim.scene import collision

# ATI Nano25: 25 mm diameter, 21.6 mm tall, 63.4 g (ATI Nano25 datasheet).
NANO25_RADIUS_M = 0.0125
NANO25_HEIGHT_M = 0.0216
NANO25_MASS_KG = 0.0634
# 3D-printed holder clamping the fork handle (ADA's custom holder, ~PLA).
HOLDER_SIZE_M = (0.016, 0.012, 0.030)  # full extents
HOLDER_MASS_KG = 0.018
# Stainless dinner fork, handle and neck (measured on a common 18/10 table fork).
HANDLE_LENGTH_M = 0.100
HANDLE_WIDTH_M = 0.010
HANDLE_THICKNESS_M = 0.003
HEAD_LENGTH_M = 0.012
HEAD_WIDTH_M = 0.024
FORK_MASS_KG = 0.040  # handle + head + tines
# Tines: 4 tines, 30 mm long (25 mm shank + 5 mm taper), 2.0 x 1.5 mm cross-section,
# 6.5 mm centre spacing, tips tapered to 0.4 x 0.4 mm.
N_TINES = collision.N_TINES
TINE_SHANK_LENGTH_M = 0.025
TINE_TIP_LENGTH_M = 0.005
TINE_WIDTH_M = 0.0020
TINE_THICKNESS_M = 0.0015
TINE_TIP_SIZE_M = 0.0004
TINE_SPACING_M = 0.0065
TINE_LENGTH_M = TINE_SHANK_LENGTH_M + TINE_TIP_LENGTH_M
STEEL_FRICTION = 0.3  # dry stainless steel on most foods/plates; the food sets its own value

HOLDER_Z0_M = 0.0
HANDLE_Z0_M = 0.010  # handle starts inside the holder
HEAD_Z0_M = HANDLE_Z0_M + HANDLE_LENGTH_M
TINES_Z0_M = HEAD_Z0_M + HEAD_LENGTH_M
TOOL_Z_M = TINES_Z0_M + TINE_LENGTH_M  # tine tips, in the fork (sensor) frame

STEEL_RGBA = (0.78, 0.79, 0.82, 1.0)
HOLDER_RGBA = (0.15, 0.35, 0.75, 1.0)
SENSOR_RGBA = (0.55, 0.55, 0.58, 1.0)


# Names in assets/forque/forque.xml: per tine (shank box, tapered tip mesh).
TINE_GEOMS: tuple[tuple[str, str], ...] = tuple(
    (f"tine{i}_shank", f"tine{i}_tip") for i in range(N_TINES))


def tine_offsets_x_m() -> np.ndarray:
    """x positions of the 4 tine centrelines in the fork frame. (4,)"""
    return (np.arange(N_TINES) - 0.5 * (N_TINES - 1)) * TINE_SPACING_M


def tine_tips_in_fork_m() -> np.ndarray:
    """The four tine tips in the fork (sensor) frame. (4, 3)"""
    return np.stack([tine_offsets_x_m(), np.zeros(N_TINES), np.full(N_TINES, TOOL_Z_M)], axis=1)
