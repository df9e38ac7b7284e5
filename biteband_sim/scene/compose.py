"""Compose the whole scene in code: world + JACO arm + forque + wrist camera + one food item.

``build_scene`` returns a compiled ``mujoco.MjModel`` and a ``SceneNames`` record with the
fully qualified names of everything callers look up; callers never use raw indices.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import mujoco
import numpy as np

from biteband_sim.foods.base import FoodItem
from biteband_sim.physics.hold import WELD_SOLIMP, weld_solref
from biteband_sim.scene import camera as camera_mod
from biteband_sim.scene import collision
from biteband_sim.scene.arm import build_arm
from biteband_sim.scene.background import BackgroundLayout, add_background
from biteband_sim.scene.environment import build_environment
from biteband_sim.scene.fork import TOOL_Z_M, build_fork

PHYSICS_TIMESTEP_S = 0.002  # 500 Hz
# MuJoCo's default torsional and rolling friction lengths for items that do not roll [m].
FOOD_TORSIONAL_FRICTION_M = 0.005
FOOD_ROLLING_FRICTION_M = 0.0001
FOOD_BODY = "food"
SKEWER_WELD = "skewer_weld"  # equality constraint: the flesh holding the tines
# Friction coefficient of a tine tip on flesh it indents [-]: high enough that the tip does not
# slide over the surface (an indenting tip is interlocked with its dimple); the flesh's friction
# on the steel of an inserted shank is the food's ``friction_steel`` (physics/skewer.py).
TIP_INDENT_FRICTION = 1.0
FOOD_JOINT = "food_free"
# Camera placement in the fork (sensor) frame: 6 cm off the handle on the fork's back side,
# 2 cm behind the sensor face, aimed at the fork axis 25 cm ahead (near the tips and the food).
CAMERA_POS_IN_FORK_M = (0.0, -0.06, 0.02)
CAMERA_AIM_IN_FORK_M = (0.0, 0.0, 0.25)
# Joint posture the arm starts from and the IK's posture task pulls towards: wrist above the
# plate centre 0.2 m above the table, fork pointing down, tine row along world y (solved
# with mink from random restarts; elbow up).
HOME_QPOS_RAD = (-0.149, 3.723, 1.345, -0.234, 0.89, -0.383)


@dataclass(frozen=True)
class SceneNames:
    """Fully qualified MJCF names (as compiled) of what the simulator needs."""

    arm_joints: tuple[str, ...]
    arm_actuators: tuple[str, ...]
    fork_body: str
    ft_site: str
    tool_site: str
    force_sensor: str
    torque_sensor: str
    tine_geoms: tuple[tuple[str, ...], ...]
    camera: str
    food_body: str
    food_joint: str
    food_geoms: tuple[str, ...]
    plate_body: str
    support_geoms: tuple[str, ...]
    plate_geoms: tuple[str, ...]
    # Supports that give under a tine (the lettuce bed's leaves); the plate and table do not.
    soft_support_geoms: tuple[str, ...] = ()


@dataclass(frozen=True)
class Scene:
    model: mujoco.MjModel
    names: SceneNames
    item: FoodItem | None
    plate_surface_z_m: float
    plate_centre_xy_m: tuple[float, float]
    home_qpos_rad: np.ndarray  # (6,)
    background: BackgroundLayout = BackgroundLayout("isolated")


def _camera_xyaxes() -> tuple[float, ...]:
    pos = np.asarray(CAMERA_POS_IN_FORK_M)
    look = np.asarray(CAMERA_AIM_IN_FORK_M) - pos
    look /= np.linalg.norm(look)
    z_cam = -look  # MuJoCo cameras look along their -z
    x_cam = np.array([1.0, 0.0, 0.0])
    y_cam = np.cross(z_cam, x_cam)
    return tuple(np.concatenate([x_cam, y_cam]))


def _add_food(spec: mujoco.MjSpec, item: FoodItem, plate_surface_z_m: float,
              plate_xy: tuple[float, float]) -> list[str]:
    """Add the item as a free body with one mesh geom per convex part (and a visual mesh)."""
    half_yaw = 0.5 * item.yaw_rad
    body = spec.worldbody.add_body(
        name=FOOD_BODY,
        pos=[plate_xy[0] + item.pos_m[0], plate_xy[1] + item.pos_m[1],
             plate_surface_z_m + item.pos_m[2] + 0.0005],
        quat=[np.cos(half_yaw), 0.0, 0.0, np.sin(half_yaw)],
    )
    body.add_freejoint(name=FOOD_JOINT)
    mat = item.material
    # Round items roll: rolling friction needs MuJoCo's condim 6 (Hertz patch x hysteresis).
    rolling = mat.rolling_friction_m
    condim = 6 if rolling is not None else 4
    friction = [mat.friction_plate, FOOD_TORSIONAL_FRICTION_M, rolling or FOOD_ROLLING_FRICTION_M]
    # With a visual mesh the convex collision parts are hidden (group 3 is not rendered).
    collision_group = 3 if item.visual is not None else 0
    names = []
    for k, part in enumerate(item.parts):
        name = f"food_part{k}"
        spec.add_mesh(name=name, uservert=part.vertices_m.ravel().tolist(),
                      userface=part.faces.ravel().tolist())
        body.add_geom(
            name=name, type=mujoco.mjtGeom.mjGEOM_MESH, meshname=name,
            density=mat.density_kg_m3, rgba=list(item.rgba), friction=friction, priority=1,
            group=collision_group, solref=list(mat.solref), solimp=list(mat.solimp),
            condim=condim, contype=collision.FOOD_MASKS[0], conaffinity=collision.FOOD_MASKS[1],
        )
        names.append(name)
    if item.visual is not None:
        spec.add_mesh(name="food_visual", uservert=item.visual.vertices_m.ravel().tolist(),
                      userface=item.visual.faces.ravel().tolist())
        # Render-only: no collision, no mass (the parts carry the item's inertia).
        body.add_geom(name="food_visual", type=mujoco.mjtGeom.mjGEOM_MESH,
                      meshname="food_visual", rgba=list(item.rgba), contype=0, conaffinity=0,
                      group=1, density=0.0, mass=0.0)
    return names


@dataclass(frozen=True)
class _Base:
    """The scene without food, parsed once per process (composing it in dm_control's MJCF
    takes ~0.1 s; copying the parsed spec and adding an item takes a few ms)."""

    spec: mujoco.MjSpec
    names: SceneNames
    plate_surface_z_m: float
    plate_centre_xy_m: tuple[float, float]


_BASE: list[_Base] = []


def _base() -> _Base:
    if not _BASE:
        env = build_environment()
        root = env.mjcf_root
        root.option.timestep = PHYSICS_TIMESTEP_S
        root.option.integrator = "implicitfast"
        root.option.cone = "pyramidal"
        root.option.impratio = 10
        arm = build_arm()
        fork = build_fork()
        fork.mjcf_root.find("body", fork.sensor_body).add(
            "camera", name="wrist_rgbd", pos=CAMERA_POS_IN_FORK_M, xyaxes=_camera_xyaxes(),
            fovy=camera_mod.D415_FOVY_DEG)
        arm.mjcf_root.find("site", arm.wrist_site_name).attach(fork.mjcf_root)
        # The JACO's zero posture reaches along its base's -x; turn the base to face the plate.
        root.worldbody.attach(arm.mjcf_root).euler = (0.0, 0.0, np.pi)
        spec = mujoco.MjSpec.from_string(root.to_xml_string(), assets=root.get_assets())
        # dm_control's Kinova model disables MuJoCo's native convex collision (GJK/EPA) in
        # favour of libccd's MPR, and attaching the arm carries that flag into the scene. MPR
        # returns *a* penetration, not the smallest: a thin leaf part landing on the plate was
        # given a 36 mm deep, nearly horizontal contact and thrown off at 60 m/s. GJK/EPA gives
        # the minimal penetration (docs/physics.md, "Known limits").
        spec.option.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_NATIVECCD)
        a, f = f"{arm.mjcf_root.model}/", f"{arm.mjcf_root.model}/{fork.mjcf_root.model}/"
        names = SceneNames(
            arm_joints=tuple(a + j for j in arm.joint_names),
            arm_actuators=tuple(a + n for n in arm.actuator_names),
            fork_body=f + fork.fork_body,
            ft_site=f + fork.ft_site,
            tool_site=f + fork.tool_site,
            force_sensor=f + fork.force_sensor,
            torque_sensor=f + fork.torque_sensor,
            tine_geoms=tuple(tuple(f + g for g in tine) for tine in fork.tine_geoms),
            camera=f + "wrist_rgbd",
            food_body="",
            food_joint="",
            food_geoms=(),
            plate_body=env.plate_body,
            support_geoms=env.support_geoms,
            plate_geoms=env.plate_geoms,
        )
        _BASE.append(_Base(spec, names, env.plate_surface_z_m, env.plate_centre_xy_m))
    return _BASE[0]


def build_scene(item: FoodItem | None, background: BackgroundLayout | None = None) -> Scene:
    """Compile the full scene around ``item`` (None: no food, e.g. for arm-only tests).

    ``background`` adds its static geoms (lettuce leaves) as support geoms; None: isolated.
    The item is placed where ``item.pos_m`` says (see ``scene.background.place_item``).
    """
    base = _base()
    spec = base.spec.copy()
    names = base.names
    background = background or BackgroundLayout("isolated")
    extra_supports = add_background(spec, background, base.plate_surface_z_m,
                                    base.plate_centre_xy_m)
    if extra_supports:
        names = replace(names, support_geoms=names.support_geoms + extra_supports,
                        soft_support_geoms=extra_supports)
    if item is not None:
        food_geoms = _add_food(spec, item, base.plate_surface_z_m, base.plate_centre_xy_m)
        names = replace(names, food_body=FOOD_BODY, food_joint=FOOD_JOINT,
                        food_geoms=tuple(food_geoms))
        # The flesh's hold on inserted tines (physics/hold.py): off until a tine pierces.
        spec.add_equality(name=SKEWER_WELD, type=mujoco.mjtEq.mjEQ_WELD,
                          objtype=mujoco.mjtObj.mjOBJ_BODY, name1=names.fork_body,
                          name2=FOOD_BODY, active=False, solref=list(weld_solref(item.mass_kg)),
                          solimp=list(WELD_SOLIMP))
    model = spec.compile()
    if item is not None:
        # Tine-item contacts (before a puncture) do not slide: a tip pressing the flesh sits in
        # the dimple it indents, so it drags the surface along with its motion (tines and item
        # have equal priority, and MuJoCo takes the larger friction of the two).
        for tine in names.tine_geoms:
            for geom in tine:
                model.geom_friction[model.geom(geom).id] = (TIP_INDENT_FRICTION, 0.005, 0.0001)
    return Scene(model, names, item, base.plate_surface_z_m, base.plate_centre_xy_m,
                 np.asarray(HOME_QPOS_RAD, dtype=float), background)


__all__ = ["PHYSICS_TIMESTEP_S", "Scene", "SceneNames", "TOOL_Z_M", "build_scene"]
