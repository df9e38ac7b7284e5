"""Names the data set's rows use: backgrounds, crop size, action names (re-exported)."""

from __future__ import annotations

from biteband_sim.actions import ACTION_NAMES, N_ACTIONS
from biteband_sim.backgrounds import BACKGROUNDS
from biteband_sim.perception.context import CROP_SIZE_PX

# Depth is stored in whole millimetres; 0 marks an invalid pixel (as in the crop's 0.0 m).
DEPTH_MM_PER_M = 1000.0
MAX_DEPTH_MM = 65535

__all__ = ["ACTION_NAMES", "BACKGROUNDS", "CROP_SIZE_PX", "DEPTH_MM_PER_M", "MAX_DEPTH_MM",
           "N_ACTIONS"]
