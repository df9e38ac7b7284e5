"""Deferred imports of heavy dependencies (PEP 451 ``LazyLoader``).

``trimesh = lazy_import("trimesh")`` binds a module whose code runs on first attribute access,
so importing the package (for ``biteband --help``, say) does not pay for trimesh until a mesh
is actually built. ``lazy_exports`` does the same for a subpackage's public names: its
``__init__.py`` lists them, and each module is imported when one of its names is first used.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from collections.abc import Callable, Mapping
from types import ModuleType
from typing import Any


def lazy_import(name: str) -> ModuleType:
    """The module ``name``, loaded when one of its attributes is first used."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.find_spec(name)
    if spec is None or spec.loader is None:
        raise ModuleNotFoundError(f"No module named {name!r}", name=name)
    loader = importlib.util.LazyLoader(spec.loader)
    spec.loader = loader
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    loader.exec_module(module)
    return module


def lazy_exports(package: str, exports: Mapping[str, str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` for ``package``: ``name`` is read from the module
    ``exports[name]``, imported on first use (PEP 562).

    Raises:
        AttributeError: (from the returned function) a name that is not exported.
    """

    def __getattr__(name: str) -> Any:
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(importlib.import_module(exports[name]), name)

    return __getattr__
