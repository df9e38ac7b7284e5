"""Without gymnasium the environment fails with one line that says how to install it."""

import subprocess
import sys

import pytest

from biteband_sim.envs.requirement import INSTALL_HINT, import_gymnasium
from biteband_sim.errors import ConfigError


def test_gymnasium_is_imported_when_installed():
    assert import_gymnasium().__name__ == "gymnasium"


def test_a_missing_gymnasium_is_a_config_error_naming_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "gymnasium", None)  # what an absent package imports as
    with pytest.raises(ConfigError, match=r"pip install -e '\.\[gym\]'") as caught:
        import_gymnasium()
    assert "\n" not in str(caught.value) and INSTALL_HINT in str(caught.value)


def test_importing_the_package_without_gymnasium_raises_that_error():
    code = ("import sys; sys.modules['gymnasium'] = None\n"
            "from biteband_sim.errors import ConfigError\n"
            "try:\n    import biteband_sim.envs\nexcept ConfigError as e:\n    print(e)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip().endswith(INSTALL_HINT)
