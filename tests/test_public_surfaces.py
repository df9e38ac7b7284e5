"""Every subpackage of biteband_sim has an ``__init__.py`` whose ``__all__`` is its public surface."""

from __future__ import annotations

import importlib
import subprocess
import sys
from pathlib import Path

import pytest

import biteband_sim
from biteband_sim._lazy import lazy_exports

PACKAGE_DIR = Path(biteband_sim.__file__).parent
SUBPACKAGES = sorted(p.name for p in PACKAGE_DIR.iterdir()
                     if p.is_dir() and any(p.glob("*.py")) and p.name != "__pycache__")
LAZY = ("control", "perception", "physics", "runner", "scene")


@pytest.mark.parametrize("name", SUBPACKAGES)
def test_each_subpackage_has_an_init_whose_all_names_resolve(name):
    assert (PACKAGE_DIR / name / "__init__.py").is_file()
    package = importlib.import_module(f"biteband_sim.{name}")
    assert package.__all__, f"biteband_sim.{name} has an empty __all__"
    for attr in package.__all__:
        assert getattr(package, attr) is not None, f"biteband_sim.{name}.{attr}"


def test_a_light_module_of_a_lazy_package_does_not_import_mujoco():
    code = ("import sys, biteband_sim.scene.background, biteband_sim.perception.config, "
            "biteband_sim.runner, biteband_sim.physics; print('mujoco' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("name", LAZY)
def test_lazy_surfaces_list_their_names_and_refuse_others(name):
    package = importlib.import_module(f"biteband_sim.{name}")
    assert set(package.__all__) <= set(dir(package))
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        package.nope  # noqa: B018


def test_lazy_exports_binds_a_name_once_it_is_used(monkeypatch):
    module = type(sys)("fake_pkg")
    monkeypatch.setitem(sys.modules, "fake_pkg", module)
    getattr_, dir_ = lazy_exports("fake_pkg", {"sqrt": "math"})
    assert "sqrt" in dir_() and "sqrt" not in vars(module)
    assert getattr_("sqrt")(9.0) == 3.0 and vars(module)["sqrt"] is getattr_("sqrt")
