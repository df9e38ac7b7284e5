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


def lazy_exports(package: str, exports: Mapping[str, str]
                 ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A package's ``__getattr__`` and ``__dir__`` (PEP 562) for a public surface of names
    imported on first use: ``exports`` maps each name to the module that defines it.

    ``__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)`` in an ``__init__.py`` lets a
    caller import one light module of the package without its heavy siblings (mujoco, say).
    """
    namespace = sys.modules[package].__dict__

    def __getattr__(name: str) -> Any:
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(exports[name]), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(exports))

    return __getattr__, __dir__
