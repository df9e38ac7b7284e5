"""What the wrist camera sees: the seeded visual domain, RGBD rendering, the detection box, the
crop and the item's pose estimated from depth (``ContextPerceiver`` runs them in order).

``__all__`` is the public surface, imported on first use (``_lazy.lazy_exports``).
"""

from __future__ import annotations

from biteband_sim._lazy import lazy_exports

_EXPORTS: dict[str, str] = {
    "PerceptionConfig": "biteband_sim.perception.config",
    "PerceivedContext": "biteband_sim.perception.context",
    "undetected_context": "biteband_sim.perception.context",
    "Domain": "biteband_sim.perception.domain",
    "apply_domain": "biteband_sim.perception.domain",
    "sample_domain": "biteband_sim.perception.domain",
    "ContextPerceiver": "biteband_sim.perception.perceive",
    "Perception": "biteband_sim.perception.perceive",
    "RGBDFrame": "biteband_sim.perception.render",
    "WristRGBDRenderer": "biteband_sim.perception.render",
    "detect_box": "biteband_sim.perception.detect",
    "ItemEstimate": "biteband_sim.perception.localize",
    "localize": "biteband_sim.perception.localize",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
