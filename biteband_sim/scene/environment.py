"""The static world: table, anti-slip mat, plate, lights, floor.

World frame: z up, origin at the arm's base on the table top, x towards the plate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from dm_control import mjcf

from biteband_sim.scene import collision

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
PLATE_RIM_SLOPE_RAD = np.deg2rad(25.0)
PLATE_RIM_SEGMENTS = 24
PLATE_FRICTION = 0.4  # glazed ceramic; the food sets its own pair friction via its geoms
PLATE_SURFACE_Z_M = MAT_SIZE_M[2] + PLATE_BASE_THICKNESS_M
# Sides of the well's polygonal prism; its inscribed circle is the well's radius.
PLATE_WELL_SIDES = 48


def _well_prism_vertices() -> np.ndarray:
    """Vertices (2N, 3) of the well: a regular N-gon prism from the plate's underside (z 0) to
    its surface, whose sides touch the circle of the well's radius."""
    n = PLATE_WELL_SIDES
    r = PLATE_WELL_RADIUS_M / np.cos(np.pi / n)
    phi = 2.0 * np.pi * (np.arange(n) + 0.5) / n
    ring = np.stack([r * np.cos(phi), r * np.sin(phi)], axis=1)
    return np.concatenate([np.column_stack([ring, np.zeros(n)]),
                           np.column_stack([ring, np.full(n, PLATE_BASE_THICKNESS_M)])])


@dataclass(frozen=True)
class EnvironmentModel:
    mjcf_root: mjcf.RootElement
    plate_body: str
    support_geoms: tuple[str, ...]  # geoms an item can rest on (plate, mat, table)
    plate_geoms: tuple[str, ...]
    plate_surface_z_m: float
    plate_centre_xy_m: tuple[float, float]


def build_environment() -> EnvironmentModel:
    """Table, mat, plate and lights as an MJCF root (the arm and food are attached later)."""
    root = mjcf.RootElement(model="biteband_scene")
    root.visual.headlight.ambient = (0.35, 0.35, 0.35)
    root.visual.headlight.diffuse = (0.4, 0.4, 0.4)
    root.visual.headlight.specular = (0.05, 0.05, 0.05)
    getattr(root.visual, "global").offwidth = 1280
    getattr(root.visual, "global").offheight = 720
    root.visual.quality.shadowsize = 2048
    root.asset.add("texture", name="grid", type="2d", builtin="checker", rgb1=(0.82, 0.8, 0.76),
                   rgb2=(0.78, 0.76, 0.72), width=256, height=256)
    root.asset.add("material", name="floor", texture="grid", texrepeat=(8, 8))
    root.asset.add("material", name="table", rgba=(0.62, 0.48, 0.34, 1.0))
    root.asset.add("material", name="mat", rgba=(0.22, 0.45, 0.62, 1.0))
    root.asset.add("material", name="ceramic", rgba=(0.96, 0.96, 0.94, 1.0), specular=0.4,
                   shininess=0.6)
    env_masks = dict(contype=collision.ENV_MASKS[0], conaffinity=collision.ENV_MASKS[1])
    root.worldbody.add("light", name="ceiling", pos=(0.4, 0.0, 1.6), dir=(0, 0, -1),
                       directional=False, diffuse=(0.6, 0.6, 0.6), specular=(0.2, 0.2, 0.2),
                       castshadow=True, cutoff=60, attenuation=(1, 0, 0))
    root.worldbody.add("light", name="fill", pos=(-0.6, 0.8, 1.2), dir=(0.5, -0.6, -0.7),
                       directional=True, diffuse=(0.25, 0.25, 0.25), castshadow=False)
    root.worldbody.add("geom", name="floor", type="plane", size=(3, 3, 0.1),
                       pos=(0, 0, -TABLE_HEIGHT_M), material="floor", **env_masks)
    tx, ty, tz = TABLE_SIZE_M
    root.worldbody.add("geom", name="table", type="box", size=(0.5 * tx, 0.5 * ty, 0.5 * tz),
                       pos=(0.3, 0.0, -0.5 * tz), material="table", friction=(TABLE_FRICTION, 0.005, 0.0001),
                       **env_masks)
    cx, cy = PLATE_CENTRE_XY_M
    mx, my, mz = MAT_SIZE_M
    root.worldbody.add("geom", name="mat", type="box", size=(0.5 * mx, 0.5 * my, 0.5 * mz),
                       pos=(cx, cy, 0.5 * mz), material="mat", friction=(MAT_FRICTION, 0.005, 0.0001),
                       **env_masks)
    plate = root.worldbody.add("body", name="plate", pos=(cx, cy, mz))
    # The well is a polygonal prism (a convex mesh), not a cylinder: MuJoCo's GJK/EPA, exact on
    # polytopes, was seen to report a thin item part 93 mm deep in the flat 0.1 m x 6 mm
    # cylinder (through its side) and throw it off the plate (docs/physics.md, leaves).
    root.asset.add("mesh", name="plate_well", vertex=_well_prism_vertices().ravel())
    plate_geoms = [plate.add(
        "geom", name="plate_well", type="mesh", mesh="plate_well", material="ceramic",
        friction=(PLATE_FRICTION, 0.005, 0.0001), **env_masks).name]
    # The rim: flat segments tilted up by the rim slope, tangent to the well's edge.
    seg_len = 2 * np.pi * (PLATE_WELL_RADIUS_M + 0.5 * PLATE_RIM_WIDTH_M) / PLATE_RIM_SEGMENTS
    thickness = 0.004
    for k in range(PLATE_RIM_SEGMENTS):
        phi = 2 * np.pi * k / PLATE_RIM_SEGMENTS
        r = PLATE_WELL_RADIUS_M + 0.5 * PLATE_RIM_WIDTH_M * np.cos(PLATE_RIM_SLOPE_RAD)
        z = PLATE_BASE_THICKNESS_M + 0.5 * PLATE_RIM_WIDTH_M * np.sin(PLATE_RIM_SLOPE_RAD) \
            - 0.5 * thickness
        # segment frame: x radial (tilted up), y tangential
        c, s = np.cos(phi), np.sin(phi)
        radial = np.array([c, s, 0.0])
        tangent = np.array([-s, c, 0.0])
        up = np.array([0.0, 0.0, 1.0])
        x_axis = np.cos(PLATE_RIM_SLOPE_RAD) * radial + np.sin(PLATE_RIM_SLOPE_RAD) * up
        z_axis = np.cross(x_axis, tangent)
        rot = np.stack([x_axis, tangent, z_axis], axis=1)
        quat = _quat_from_matrix(rot)
        plate_geoms.append(plate.add(
            "geom", name=f"plate_rim{k}", type="box",
            size=(0.5 * PLATE_RIM_WIDTH_M, 0.5 * seg_len * 1.02, 0.5 * thickness),
            pos=(r * c, r * s, z), quat=quat, material="ceramic",
            friction=(PLATE_FRICTION, 0.005, 0.0001), **env_masks).name)
    supports = tuple(plate_geoms) + ("mat", "table", "floor")
    return EnvironmentModel(root, "plate", supports, tuple(plate_geoms), PLATE_SURFACE_Z_M,
                            PLATE_CENTRE_XY_M)


def _quat_from_matrix(rot: np.ndarray) -> np.ndarray:
    """wxyz quaternion of a rotation matrix."""
    import mujoco

    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rot).ravel())
    return quat
