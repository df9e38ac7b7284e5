"""The 6-DoF Kinova JACO arm shipped inside dm_control, actuated by joint position servos.

The MJCF (meshes, masses, joint ranges, armature, friction loss) is loaded with ``MjSpec`` from
the installed ``dm_control`` package (``dm_control/third_party/kinova/jaco_arm.xml``; BSD-3
licence, Kinova, modified by the dm_control authors); nothing is copied. We add what a real,
physically driven arm needs, as edits of the spec: position servos with torque limits, realistic
reflected rotor inertia, gravity compensation (the Kinova firmware compensates gravity).
"""

from __future__ import annotations

import importlib.util
import os

import mujoco
import numpy as np

# Found as dm_control's own ``kinova/assets_path.py`` finds it, without importing dm_control
# (its package pulls in the composer and PyMJCF, which the scene does not use).
_DM_CONTROL_SPEC = importlib.util.find_spec("dm_control")
if _DM_CONTROL_SPEC is None or _DM_CONTROL_SPEC.origin is None:
    raise ImportError("dm-control is not installed: the JACO arm model ships with it")
KINOVA_ROOT = os.path.join(os.path.dirname(_DM_CONTROL_SPEC.origin), "third_party", "kinova")
JACO_ARM_XML = os.path.join(KINOVA_ROOT, "jaco_arm.xml")
JOINT_NAMES: tuple[str, ...] = ("joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6")
LARGE_JOINTS = JOINT_NAMES[:3]
WRIST_SITE = "wristsite"
WRIST_BODY = "b_6"
BASE_BODY = "b_base"

# Peak torques of the Kinova KA-75+ (large) and KA-58 (small) actuators, from Kinova's actuator
# datasheet as quoted by dm_control's jaco_arm.py.
LARGE_JOINT_MAX_TORQUE_NM = 30.5
SMALL_JOINT_MAX_TORQUE_NM = 6.8
# Reflected rotor inertia. dm_control's MJCF uses 4 and 2 kg m^2, placeholders that give the
# tool an effective mass of ~20 kg, so a fork touching the plate at 3 cm/s hits it like a
# hammer. A KA-75+ / KA-58 rotor (~1-2e-5 kg m^2) behind their 100:1 and 160:1 harmonic drives
# reflects roughly 0.2-0.5 kg m^2; we use 0.5 and 0.25 (tool effective mass ~3.6 kg).
LARGE_JOINT_ARMATURE_KG_M2 = 0.5
SMALL_JOINT_ARMATURE_KG_M2 = 0.25
# Servo gains: stiff enough that a 25 N tool force deflects the tool by a few mm (the JACO is a
# compliant arm); damping near critical for the armature plus link inertia.
LARGE_JOINT_KP_NM_PER_RAD = 2000.0
SMALL_JOINT_KP_NM_PER_RAD = 600.0
LARGE_JOINT_KV_NMS_PER_RAD = 2.0 * np.sqrt(LARGE_JOINT_KP_NM_PER_RAD * 1.0)
SMALL_JOINT_KV_NMS_PER_RAD = 2.0 * np.sqrt(SMALL_JOINT_KP_NM_PER_RAD * 0.3)
# Continuous joints (1, 4, 5, 6) get a servo range of +-2 turns; the IK keeps them near home.
CONTINUOUS_JOINT_RANGE_RAD = (-4.0 * np.pi, 4.0 * np.pi)


def actuator_name(joint_name: str) -> str:
    """The servo of ``joint_name`` (unprefixed)."""
    return f"servo_{joint_name}"


def arm_spec() -> mujoco.MjSpec:
    """dm_control's JACO as an ``MjSpec``, with position servos and gravity compensation added.

    The servos' control range is the joint's range where the joint is limited, else
    ``CONTINUOUS_JOINT_RANGE_RAD``; their force range the actuator's peak torque.
    """
    spec = mujoco.MjSpec.from_file(JACO_ARM_XML)
    for joint_name in JOINT_NAMES:
        joint = spec.joint(joint_name)
        large = joint_name in LARGE_JOINTS
        max_torque = LARGE_JOINT_MAX_TORQUE_NM if large else SMALL_JOINT_MAX_TORQUE_NM
        kp = LARGE_JOINT_KP_NM_PER_RAD if large else SMALL_JOINT_KP_NM_PER_RAD
        kv = LARGE_JOINT_KV_NMS_PER_RAD if large else SMALL_JOINT_KV_NMS_PER_RAD
        joint.armature = LARGE_JOINT_ARMATURE_KG_M2 if large else SMALL_JOINT_ARMATURE_KG_M2
        if joint.limited == mujoco.mjtLimited.mjLIMITED_TRUE:
            ctrlrange = tuple(joint.range)
        else:
            ctrlrange = CONTINUOUS_JOINT_RANGE_RAD
        act = spec.add_actuator(name=actuator_name(joint_name), target=joint_name,
                                trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=kp, kv=kv)
        act.ctrlrange = ctrlrange
        act.forcerange = (-max_torque, max_torque)
    for body in spec.bodies:
        if body != spec.worldbody:
            body.gravcomp = 1.0
    return spec


__all__ = ["JACO_ARM_XML", "JOINT_NAMES", "WRIST_SITE", "actuator_name", "arm_spec"]
