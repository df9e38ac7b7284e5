"""Gymnasium is an optional dependency: the one place that imports it, or says how to get it."""

from __future__ import annotations

import importlib
from types import ModuleType

from biteband_sim.errors import ConfigError

INSTALL_HINT = "pip install -e '.[gym]'"


def import_gymnasium() -> ModuleType:
    """The ``gymnasium`` module.

    Raises:
        ConfigError: gymnasium is not installed (one line, naming the extra that installs it).
    """
    try:
        return importlib.import_module("gymnasium")
    except ImportError:
        raise ConfigError(f"the Gymnasium environment needs gymnasium: {INSTALL_HINT}") from None


__all__ = ["INSTALL_HINT", "import_gymnasium"]
