"""The thin adapter from MuJoCo state to the state machine's plain ``Observation``."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from biteband_sim.physics.skewer import SkewerModel
from biteband_sim.primitives.types import Observation
from biteband_sim.scene.compose import Scene

# The item has left the plate when its centre is this far beyond the well's radius in xy, or
# this far below the plate surface.
PLATE_ESCAPE_RADIUS_M = 0.135
PLATE_ESCAPE_DROP_M = 0.01


class SceneObserver:
    """Reads contacts and poses of one scene by name; builds ``Observation``s."""

    def __init__(self, scene: Scene, skewer: SkewerModel) -> None:
        m = scene.model
        n = scene.names
        self._skewer = skewer
        self._tool_site = m.site(n.tool_site).id
        self._food = m.body(n.food_body).id
        self._food_geoms = frozenset(m.geom(g).id for g in n.food_geoms)
        self._support_geoms = frozenset(m.geom(g).id for g in n.support_geoms)
        self._plate_centre = tuple(float(v) for v in scene.plate_centre_xy_m)
        self._plate_z = scene.plate_surface_z_m

    def item_on_support(self, data: mujoco.MjData) -> bool:
        """The item touches the plate, the mat, the table or the floor."""
        ncon = data.ncon
        if ncon == 0:
            return False
        for g1, g2 in data.contact.geom[:ncon].tolist():
            if (g1 in self._food_geoms and g2 in self._support_geoms) or (
                    g2 in self._food_geoms and g1 in self._support_geoms):
                return True
        return False

    def item_left_plate(self, data: mujoco.MjData) -> bool:
        x, y, z = data.xpos[self._food].tolist()
        cx, cy = self._plate_centre
        # sqrt of the sum of squares, as np.linalg.norm computes a 2-vector's length
        off_xy = math.sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy)) > PLATE_ESCAPE_RADIUS_M
        return bool(off_xy or z < self._plate_z - PLATE_ESCAPE_DROP_M)

    def tool_pos_m(self, data: mujoco.MjData) -> np.ndarray:
        return data.site_xpos[self._tool_site].copy()

    def observe(self, data: mujoco.MjData, wrench: np.ndarray, target_reached: bool,
                planning_error: str | None) -> Observation:
        touching = self._skewer.tines_touching
        pierced = self._skewer.tines_pierced
        return Observation(
            time_s=float(data.time),
            force_n=wrench[:3].copy(),
            torque_nm=wrench[3:].copy(),
            tool_pos_m=self.tool_pos_m(data),
            target_reached=target_reached,
            planning_error=planning_error,
            tines_touched=self._skewer.tines_touched,
            tines_pierced=pierced,
            item_on_support=self.item_on_support(data),
            item_on_fork=(touching + pierced) > 0,
            item_left_plate=self.item_left_plate(data),
        )
