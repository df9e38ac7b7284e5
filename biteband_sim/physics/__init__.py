"""The skewer contact model that acts on MuJoCo each physics step: puncture, the flesh's hold on
inserted tines (a weld this package adds to the scene's spec), slip and tearing.

``__all__`` is the public surface, imported on first use (``_lazy.lazy_exports``).
"""

from __future__ import annotations

from biteband_sim._lazy import lazy_exports

_EXPORTS: dict[str, str] = {
    "SkewerModel": "biteband_sim.physics.skewer",
    "SKEWER_WELD": "biteband_sim.physics.hold",
    "WeldHold": "biteband_sim.physics.hold",
    "add_skewer_weld": "biteband_sim.physics.hold",
    "weld_solref": "biteband_sim.physics.hold",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
