"""The Gymnasium environment ``biteband/BiteAcquisition-v0``: one skewering attempt per step.

    import gymnasium
    import biteband_sim.envs  # registers the id
    env = gymnasium.make("biteband/BiteAcquisition-v0", foods=("banana", "carrot"), seed=0)

Importing this package registers the id (``registration``); it needs the optional dependency
gymnasium (``pip install -e '.[gym]'``; without it, a ConfigError saying so). Modules, one
concept each: ``requirement`` (the import of gymnasium), ``config`` (``EnvConfig``),
``schedule`` (each episode's food), ``observation`` (crop or featurizer context),
``bite_acquisition`` (the environment). See ``docs/gymnasium.md``. The environment's module,
which imports MuJoCo, is imported on first use (``_lazy.lazy_exports``).
"""

from __future__ import annotations

from biteband_sim._lazy import lazy_exports
from biteband_sim.envs.registration import ENV_ID, register_envs

_EXPORTS: dict[str, str] = {
    "BiteAcquisitionEnv": "biteband_sim.envs.bite_acquisition",
    "reward_of": "biteband_sim.envs.bite_acquisition",
    "EnvConfig": "biteband_sim.envs.config",
    "FOOD_ORDERS": "biteband_sim.envs.config",
    "OBSERVATIONS": "biteband_sim.envs.config",
    "draw_food": "biteband_sim.envs.schedule",
}

register_envs()

__all__ = sorted([*_EXPORTS, "ENV_ID", "register_envs"])
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
