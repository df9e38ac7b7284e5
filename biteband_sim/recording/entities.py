"""Entity paths of an attempt recording (the recorder writes them, the blueprint shows them).

No rerun import here. Per-series leaves (a joint's name, a tine's index) are added below these.
"""

from __future__ import annotations

WORLD = "world"
CAMERA = "world/camera"  # Transform3D (pose in the world) and Pinhole (intrinsics)
CAMERA_RGB = f"{CAMERA}/rgb"
CAMERA_DEPTH = f"{CAMERA}/depth"
PLAN_PATH = "world/plan/path"  # LineStrips3D through the plan's key tool positions
PLAN_KEY_POSITIONS = "world/plan/key_positions"  # Points3D, labelled
PLAN_TOOL_AXES = "world/plan/tool_axes"  # Arrows3D: the tool orientation the plan holds
SETPOINT = "world/setpoint"  # Points3D: the tool's Cartesian set-point, per tick

WRENCH_FORCE = "wrench/force"  # x, y, z, norm, threshold
WRENCH_TORQUE = "wrench/torque"  # x, y, z
FORCE_THRESHOLD = f"{WRENCH_FORCE}/threshold"

PERCEPTION_VIEW = "perception/view"
PERCEPTION_BOX = f"{PERCEPTION_VIEW}/box"
PERCEPTION_CROP_RGB = "perception/crop_rgb"
PERCEPTION_CROP_DEPTH = "perception/crop_depth"

JOINTS = "joints"  # joints/<joint>/{measured,command} [rad]
TOOL = "tool"  # tool/{x,y,z}/{setpoint,measured,target} [m]
TINES = "tines"  # tines/{touching,pierced}/<k> (0/1), tines/inside_mm/<k>
HOLD = "hold"  # hold/force/..., hold/torque/...: the weld's load and the flesh's caps

EVENTS = "events"
PHASE_LOG = f"{EVENTS}/phase"
TINE_LOG = f"{EVENTS}/tines"
PLAN_LOG = f"{EVENTS}/plan"
OUTCOME_LOG = f"{EVENTS}/outcome"
RECORDER_LOG = f"{EVENTS}/recorder"
OUTCOME = "outcome"  # TextDocument: the full outcome record

LEARNER = "learner"  # online recordings only (biteband_sim.online.recording)
