"""The MuJoCo scene: the static MJCF in ``assets/`` (table, plate, fork + F/T sensor + wrist camera),
dm_control's JACO attached in code, and what each attempt generates (the food item, the lettuce
bed), composed as one ``MjSpec`` and compiled.

``__all__`` is the public surface, imported on first use (``_lazy.lazy_exports``).
"""

from __future__ import annotations

from biteband_sim._lazy import lazy_exports

_EXPORTS: dict[str, str] = {
    "PHYSICS_TIMESTEP_S": "biteband_sim.scene.compose",
    "Scene": "biteband_sim.scene.compose",
    "SceneNames": "biteband_sim.scene.compose",
    "SceneSpec": "biteband_sim.scene.compose",
    "build_scene": "biteband_sim.scene.compose",
    "compose_scene": "biteband_sim.scene.compose",
    "BACKGROUNDS": "biteband_sim.scene.background",
    "BackgroundLayout": "biteband_sim.scene.background",
    "check_background": "biteband_sim.scene.background",
    "place_item": "biteband_sim.scene.background",
    "sample_layout": "biteband_sim.scene.background",
    "CameraIntrinsics": "biteband_sim.scene.camera",
    "d415_intrinsics": "biteband_sim.scene.camera",
    "ForceTorqueSensor": "biteband_sim.scene.ft_sensor",
    "asset_path": "biteband_sim.scene.assets",
    "assets_dir": "biteband_sim.scene.assets",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
