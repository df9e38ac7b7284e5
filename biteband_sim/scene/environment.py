"""The static world's dimensions, as ``assets/scene.xml`` builds it: table, mat, plate, floor.

World frame: z up, origin at the arm's base on the table top, x towards the plate. The XML is
the model; these constants mirror the numbers the code needs (perception, backgrounds, outcome
rules) and ``tests/scene/test_assets.py`` checks each against the XML.
"""

from __future__ import annotations

import numpy as np

TABLE_SIZE_M = (1.2, 0.9, 0.04)  # full extents; its top is at z = 0
TABLE_HEIGHT_M = 0.74  # floor to table top
TABLE_FRICTION = 0.5  # laminate
# Anti-slip (Dycem-style) mat under the plate: 3 mm thick, high friction (~1.0 on ceramic).
MAT_SIZE_M = (0.36, 0.36, 0.003)
MAT_FRICTION = 1.0
# A 26 cm dinner plate: flat well of radius 0.10 m, 6 mm thick base, a rim rising 16 mm at ~25 deg.
PLATE_CENTRE_XY_M = (0.42, 0.0)
PLATE_WELL_RADIUS_M = 0.100
PLATE_BASE_THICKNESS_M = 0.006
PLATE_RIM_WIDTH_M = 0.030
PLATE_RIM_THICKNESS_M = 0.004
PLATE_RIM_SLOPE_RAD = np.deg2rad(25.0)
PLATE_RIM_SEGMENTS = 24
PLATE_FRICTION = 0.4  # glazed ceramic; the food sets its own pair friction via its geoms
PLATE_SURFACE_Z_M = MAT_SIZE_M[2] + PLATE_BASE_THICKNESS_M
# Sides of the well's polygonal prism; its inscribed circle is the well's radius.
PLATE_WELL_SIDES = 48

# Names in assets/scene.xml.
PLATE_BODY = "plate"
PLATE_GEOMS: tuple[str, ...] = ("plate_well",) + tuple(
    f"plate_rim{k}" for k in range(PLATE_RIM_SEGMENTS))
SUPPORT_GEOMS: tuple[str, ...] = PLATE_GEOMS + ("mat", "table", "floor")  # an item can rest on

__all__ = ["PLATE_BODY", "PLATE_CENTRE_XY_M", "PLATE_GEOMS", "PLATE_RIM_SLOPE_RAD",
           "PLATE_RIM_WIDTH_M", "PLATE_SURFACE_Z_M", "PLATE_WELL_RADIUS_M", "SUPPORT_GEOMS"]
