"""The environment's Gymnasium id, registered when ``biteband_sim.envs`` is imported.

Gymnasium 1.x loads no plugins by entry point (1.0 removed ``load_plugin_envs``), so an id is
known once the module registering it has been imported: ``import biteband_sim.envs``, or name
the module in the id, ``gymnasium.make("biteband_sim.envs:biteband/BiteAcquisition-v0")``.
"""

from __future__ import annotations

from biteband_sim.envs.requirement import import_gymnasium

ENV_ID = "biteband/BiteAcquisition-v0"
ENTRY_POINT = "biteband_sim.envs.bite_acquisition:BiteAcquisitionEnv"


def register_envs() -> None:
    """Register ``ENV_ID`` with Gymnasium (once: a second call changes nothing)."""
    gymnasium = import_gymnasium()
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point=ENTRY_POINT)


__all__ = ["ENTRY_POINT", "ENV_ID", "register_envs"]
