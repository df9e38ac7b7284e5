"""The real data set's three backgrounds: where the item lies and what lies under it.

- ``isolated``: the item alone near the plate centre (as ``FoodType.sample`` places it).
- ``wall``: the item pushed against the plate rim, its major axis roughly along the rim.
- ``lettuce``: the item on a bed of lettuce leaves: static, low, slightly compliant domes (the
  caps of ellipsoids sunk into the plate) on the plate well, coloured and speckled like lettuce.
  The leaves are support geoms (an item resting on them is "on the support" for outcome
  classification).

A ``BackgroundLayout`` is sampled from a seeded generator (leaf sizes, positions, shades, the
wall's side) and is then a fixed part of the world; ``add_background`` puts its geoms into a
scene spec and ``place_item`` moves a sampled item to where the background wants it.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from biteband_sim.errors import InvalidChoice

if TYPE_CHECKING:  # the CLI imports this module for its names: keep mujoco out of it
    import mujoco

    from biteband_sim.foods.base import FoodItem

from biteband_sim.backgrounds import BACKGROUNDS  # the one definition, re-exported here

# Lettuce leaves: a romaine / butterhead leaf blade is ~0.3-0.5 mm thick, but a loose bed of a
# few crumpled leaves stands a few mm high; modelled as low domes LEAF_HEIGHT_M high under the
# item, with a soft contact (they give a little under the fork). Each dome is the cap of an
# ellipsoid whose centre lies LEAF_SINK_M below the plate's surface, inside the static plate.
# A thin ellipsoid lying on the plate (2.5 mm, as the leaves were) fails for a soft contact:
# a falling leaf item sinks 2 mm into it, past its mid-plane, where the smallest way out of the
# overlap is downwards, and the contacts drove the item through the plate (4 spinach leaves in
# the 5,000-attempt stress run over all backgrounds). With the mid-plane 7.5 mm below the
# plate's surface, an item above the plate is always pushed up.
LEAF_HEIGHT_M = 0.0025
LEAF_SINK_M = 0.0075
LEAF_SEMI_AXES_RANGE_M = ((0.040, 0.060), (0.026, 0.040))  # footprint (major, minor) semi-axes
N_LEAVES_RANGE = (4, 6)
LEAF_SCATTER_M = 0.03  # leaves' centres lie within this radius of the bed centre
LEAF_SOLREF = (0.03, 1.0)  # softer than the ceramic's default (0.02, 1)
LEAF_SOLIMP = (0.8, 0.95, 0.003, 0.5, 2.0)
LEAF_FRICTION = 0.6  # wet leaf on ceramic; the item's own friction wins (its geoms' priority)
# Lettuce green (RGB 0..1) with a per-leaf shade jitter; speckle marks are paler veins.
LEAF_RGB = (0.42, 0.66, 0.22)
LEAF_SHADE_JITTER = 0.08
LEAF_MARK_RGB = (0.72, 0.86, 0.48)
LEAF_TEXREPEAT = 3.0  # speckle texture repeats across a leaf
# The item sits on the bed this close to the plate centre [m].
LETTUCE_ITEM_OFFSET_M = 0.008
# Wall: gap between the item and the foot of the rim [m]; yaw spread about the rim tangent.
WALL_GAP_M = 0.001
WALL_YAW_SPREAD_RAD = 0.2
WALL_ANGLE_RANGE_RAD = (0.35 * np.pi, 1.65 * np.pi)


@dataclass(frozen=True)
class Leaf:
    """One lettuce leaf: a low dome on the plate well, the cap of a sunk ellipsoid.

    Attributes:
        centre_xy_m: (x, y) in the plate frame [m].
        yaw_rad: major axis yaw [rad].
        semi_axes_m: (a, b, c) semi-axes of the ellipsoid [m], whose centre lies
            ``LEAF_SINK_M`` below the plate's surface: c = LEAF_SINK_M + LEAF_HEIGHT_M, and
            (a, b) are stretched so that the dome it shows above the plate has the sampled
            footprint (``footprint_m``).
        rgb: colour 0..1.
    """

    centre_xy_m: tuple[float, float]
    yaw_rad: float
    semi_axes_m: tuple[float, float, float]
    rgb: tuple[float, float, float]

    @property
    def footprint_m(self) -> tuple[float, float]:
        """Semi-axes of the dome's outline on the plate's surface [m]."""
        a, b, _ = self.semi_axes_m
        return a * _FOOTPRINT_SHRINK, b * _FOOTPRINT_SHRINK


# The ellipsoid's section at the plate's surface, LEAF_SINK_M above its centre, relative to its
# equator: sqrt(1 - (sink / c)^2).
_FOOTPRINT_SHRINK = float(np.sqrt(1.0 - (LEAF_SINK_M / (LEAF_SINK_M + LEAF_HEIGHT_M)) ** 2))


def in_leaf_frame(geom_xmat: np.ndarray, geom_xpos: np.ndarray, point: np.ndarray
                  ) -> tuple[float, float, float]:
    """A world point in a bed leaf's ellipsoid frame (its geom's ``xmat`` and ``xpos``) [m]."""
    x, y, z = (geom_xmat.reshape(3, 3).T @ (point - geom_xpos)).tolist()
    return x, y, z


def in_dome(p_leaf: tuple[float, float, float], semi_axes_m: tuple[float, float, float]
            ) -> bool:
    """Whether a point (leaf frame) lies in the leaf's dome: the part of its ellipsoid above the
    plate's surface, which lies ``c - LEAF_HEIGHT_M`` above the ellipsoid's centre."""
    x, y, z = p_leaf
    a, b, c = semi_axes_m
    return z > c - LEAF_HEIGHT_M and (x / a) ** 2 + (y / b) ** 2 + (z / c) ** 2 <= 1.0


def depth_below_dome_m(p_leaf: tuple[float, float, float],
                       semi_axes_m: tuple[float, float, float]) -> float | None:
    """How far a point (leaf frame) lies below the dome's surface [m] (negative: above it);
    None where the point is outside the ellipsoid's outline."""
    x, y, z = p_leaf
    a, b, c = semi_axes_m
    inside = 1.0 - (x / a) ** 2 - (y / b) ** 2
    if inside <= 0.0:
        return None
    return c * float(np.sqrt(inside)) - z


@dataclass(frozen=True)
class BackgroundLayout:
    """A sampled background.

    Attributes:
        name: one of ``BACKGROUNDS``.
        leaves: the lettuce leaves (empty unless ``lettuce``).
        wall_angle_rad: for ``wall``, the direction (plate frame) of the rim the item lies
            against.
    """

    name: str
    leaves: tuple[Leaf, ...] = ()
    wall_angle_rad: float = 0.0

    @property
    def bed_height_m(self) -> float:
        """Height of the support surface under the item above the plate well [m]."""
        return LEAF_HEIGHT_M if self.leaves else 0.0


def check_background(name: str) -> str:
    """``name`` if it is a background, else ``InvalidChoice`` naming the valid ones."""
    if name not in BACKGROUNDS:
        raise InvalidChoice("background", name, BACKGROUNDS)
    return name


def sample_layout(name: str, rng: np.random.Generator) -> BackgroundLayout:
    """Draw the background ``name``'s layout from ``rng``.

    Raises:
        InvalidChoice: for an unknown background.
    """
    check_background(name)
    if name == "isolated":
        return BackgroundLayout(name)
    if name == "wall":
        # Any side but the far rim beyond the plate centre (angle 0 points away from the arm's
        # base), where the tilted strategies run out of reach.
        angle = float(rng.uniform(*WALL_ANGLE_RANGE_RAD))
        return BackgroundLayout(name, wall_angle_rad=angle)
    n = int(rng.integers(N_LEAVES_RANGE[0], N_LEAVES_RANGE[1] + 1))
    leaves = []
    for k in range(n):
        # The first leaf lies under the item (the bed's centre); the others scatter around it.
        r = 0.0 if k == 0 else LEAF_SCATTER_M * np.sqrt(rng.random())
        phi = rng.uniform(0.0, 2.0 * np.pi)
        a = rng.uniform(*LEAF_SEMI_AXES_RANGE_M[0])
        b = rng.uniform(*LEAF_SEMI_AXES_RANGE_M[1])
        shade = 1.0 + rng.uniform(-LEAF_SHADE_JITTER, LEAF_SHADE_JITTER)
        rgb = tuple(float(np.clip(c * shade, 0.0, 1.0)) for c in LEAF_RGB)
        leaves.append(Leaf((float(r * np.cos(phi)), float(r * np.sin(phi))),
                           float(rng.uniform(0.0, np.pi)),
                           (float(a / _FOOTPRINT_SHRINK), float(b / _FOOTPRINT_SHRINK),
                            LEAF_SINK_M + LEAF_HEIGHT_M), rgb))  # type: ignore[arg-type]
    return BackgroundLayout(name, leaves=tuple(leaves))


def place_item(item: "FoodItem", layout: BackgroundLayout, rng: np.random.Generator) -> "FoodItem":
    """Move ``item`` to where ``layout`` puts it (isolated: unchanged)."""
    if layout.name == "isolated":
        return item
    if layout.name == "lettuce":
        offset = rng.uniform(-LETTUCE_ITEM_OFFSET_M, LETTUCE_ITEM_OFFSET_M, 2)
        pos = np.array([offset[0], offset[1], item.pos_m[2] + layout.bed_height_m])
        return replace(item, pos_m=pos)
    from biteband_sim.scene.environment import PLATE_WELL_RADIUS_M

    phi = layout.wall_angle_rad
    yaw = phi + 0.5 * np.pi + float(rng.normal(0.0, WALL_YAW_SPREAD_RAD))
    radial = np.array([np.cos(phi), np.sin(phi)])
    verts = np.concatenate([p.vertices_m for p in item.parts])[:, :2]
    c, s = np.cos(yaw), np.sin(yaw)
    verts_plate = verts @ np.array([[c, s], [-s, c]])  # item xy rotated by yaw
    reach = float(np.max(verts_plate @ radial))
    r = PLATE_WELL_RADIUS_M - reach - WALL_GAP_M
    pos = np.array([r * radial[0], r * radial[1], item.pos_m[2]])
    return replace(item, pos_m=pos, yaw_rad=float(yaw))


def add_background(spec: "mujoco.MjSpec", layout: BackgroundLayout, plate_surface_z_m: float,
                   plate_xy_m: tuple[float, float]) -> tuple[str, ...]:
    """Add the layout's static geoms to ``spec``'s world body; returns their names (supports)."""
    import mujoco

    from biteband_sim.scene import collision

    if not layout.leaves:
        return ()
    spec.add_texture(name="lettuce_speckle", type=mujoco.mjtTexture.mjTEXTURE_2D,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_FLAT, mark=mujoco.mjtMark.mjMARK_RANDOM,
                     random=0.25, rgb1=[1.0, 1.0, 1.0], rgb2=[1.0, 1.0, 1.0],
                     markrgb=[m / c for m, c in zip(LEAF_MARK_RGB, LEAF_RGB)], width=64,
                     height=64)
    # The texture spans the whole ellipsoid: repeat it more, so the dome shows the speckle of
    # the leaf it models.
    repeat = LEAF_TEXREPEAT / _FOOTPRINT_SHRINK
    material = spec.add_material(name="lettuce", texrepeat=[repeat, repeat], specular=0.3,
                                 shininess=0.4)
    material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "lettuce_speckle"
    names = []
    for k, leaf in enumerate(layout.leaves):
        a, b, c = leaf.semi_axes_m
        half = 0.5 * leaf.yaw_rad
        # The dome's top LEAF_HEIGHT_M above the plate, the rest of the ellipsoid inside the
        # static plate (static geoms do not collide). Each leaf a hair higher than the last, so
        # overlapping leaves do not z-fight.
        z = plate_surface_z_m + LEAF_HEIGHT_M - c + 1e-5 * k
        name = f"lettuce_leaf{k}"
        spec.worldbody.add_geom(
            name=name, type=mujoco.mjtGeom.mjGEOM_ELLIPSOID, size=[a, b, c],
            pos=[plate_xy_m[0] + leaf.centre_xy_m[0], plate_xy_m[1] + leaf.centre_xy_m[1], z],
            quat=[np.cos(half), 0.0, 0.0, np.sin(half)], material="lettuce",
            rgba=[*leaf.rgb, 1.0], friction=[LEAF_FRICTION, 0.005, 0.0001],
            solref=list(LEAF_SOLREF), solimp=list(LEAF_SOLIMP),
            contype=collision.ENV_MASKS[0], conaffinity=collision.ENV_MASKS[1])
        names.append(name)
    return tuple(names)


__all__ = ["BACKGROUNDS", "BackgroundLayout", "Leaf", "add_background", "check_background",
           "depth_below_dome_m", "in_dome", "in_leaf_frame", "place_item", "sample_layout"]
