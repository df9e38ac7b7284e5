"""Shared settings (headless rendering for every test process) and the driver-kill fixture."""

import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import pytest

import biteband_sim

os.environ.setdefault("MUJOCO_GL", "egl")


@pytest.fixture
def kill_when() -> Callable[..., None]:
    """``kill_when(args, ready)``: run ``python -m biteband_sim ARGS`` (this checkout's code) and
    SIGKILL it as soon as ``ready()`` holds (polled every 20 ms), as a crash or an operator's
    ``kill -9`` would; fails if the command ends first or ``ready`` never holds."""

    def run(args: list[str], ready: Callable[[], bool], timeout_s: float = 120.0) -> None:
        here = str(Path(biteband_sim.__file__).resolve().parent.parent)
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(
            p for p in (here, os.environ.get("PYTHONPATH")) if p)}
        with tempfile.TemporaryFile() as err:
            proc = subprocess.Popen([sys.executable, "-m", "biteband_sim", *args], env=env,
                                    stdout=subprocess.DEVNULL, stderr=err)
            try:
                deadline = time.monotonic() + timeout_s
                while not ready():
                    if proc.poll() is not None or time.monotonic() > deadline:
                        err.seek(0)
                        pytest.fail(f"biteband {' '.join(args)} was not killed in time (exit "
                                    f"{proc.returncode}): {err.read().decode()[-2000:]}")
                    time.sleep(0.02)
                proc.send_signal(signal.SIGKILL)
            finally:
                if proc.poll() is None:
                    proc.kill()
                proc.wait()
        assert proc.returncode == -signal.SIGKILL

    return run
