"""One persistent simulated world and the attempts made in it: ``Simulator`` composes the scene,
perceives, plans, checks reach, runs the primitive's control loop and builds the record.

``__all__`` is the public surface, imported on first use (``_lazy.lazy_exports``).
"""

from __future__ import annotations

from biteband_sim._lazy import lazy_exports

_EXPORTS: dict[str, str] = {
    "AttemptConfig": "biteband_sim.runner.attempt",
    "AttemptRecord": "biteband_sim.runner.attempt",
    "Recorder": "biteband_sim.runner.recorder",
    "AttemptWorld": "biteband_sim.runner.world",
    "Simulator": "biteband_sim.runner.simulator",
    "ControlLoop": "biteband_sim.runner.control_loop",
    "SceneObserver": "biteband_sim.runner.observe",
    "check_reachable": "biteband_sim.runner.reach",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
