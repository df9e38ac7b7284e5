"""Cartesian motion and joint commands: mink IK, the moving Cartesian set-point, and the F/T
force guard (low-pass filter and force-threshold stop). No scene, no physics.

``__all__`` is the public surface, imported on first use (``_lazy.lazy_exports``).
"""

from __future__ import annotations

from biteband_sim._lazy import lazy_exports

_EXPORTS: dict[str, str] = {
    "CartesianSetpoint": "biteband_sim.control.cartesian",
    "MotionLimits": "biteband_sim.control.cartesian",
    "FT_FILTER_TIME_S": "biteband_sim.control.force_guard",
    "ForceGuard": "biteband_sim.control.force_guard",
    "ArmIK": "biteband_sim.control.ik",
    "IKConfig": "biteband_sim.control.ik",
    "IKResult": "biteband_sim.control.ik",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
