"""The ``biteband attempt`` command: bad input, JSON output, determinism, recording.

Bad-input cases call ``main()`` in-process with the simulator replaced by a tripwire, so they also
prove that nothing is simulated. Real attempts run in fresh processes (``python -m biteband_sim``)
because determinism has to hold across processes, not just within one.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from biteband_sim.actions import ACTION_NAMES
from biteband_sim.cli import main
from biteband_sim.foods import FOOD_NAMES

REPO_ROOT = Path(__file__).resolve().parents[1]
REQUIRED_KEYS = {
    "food", "action", "seed", "outcome", "reason", "tines_touched", "peak_force_n",
    "food_mass_kg", "hold_force_n", "sim_time_s", "wall_time_s",
}
OUTCOMES = {"success", "failure", "discarded"}
# A short attempt (TV-0 on seed 0 ends after about 5 s simulated, the others after about 9 s):
# three real attempts run in this file, one of them rendering the wrist camera.
FAST_ARGS = ["attempt", "--food", "apple", "--action", "TV-0", "--seed", "0"]
PROCESS_TIMEOUT_S = 120


def _biteband(*argv: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, MUJOCO_GL="egl")
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO_ROOT), env.get("PYTHONPATH")) if p)
    return subprocess.run(
        [sys.executable, "-m", "biteband_sim", *argv],
        cwd=cwd, env=env, capture_output=True, text=True, timeout=PROCESS_TIMEOUT_S,
    )


@pytest.fixture
def no_simulation(monkeypatch: pytest.MonkeyPatch) -> None:
    """Make any Simulator construction fail the test."""

    def tripwire(*args: object, **kwargs: object) -> None:
        raise AssertionError("a simulation was started")

    monkeypatch.setattr("biteband_sim.runner.simulator.Simulator", tripwire)


@pytest.fixture(scope="module")
def first_json_run(tmp_path_factory: pytest.TempPathFactory) -> dict[str, object]:
    proc = _biteband(*FAST_ARGS, "--json", cwd=tmp_path_factory.mktemp("run1"))
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert len(lines) == 1, f"expected one JSON line on stdout, got {proc.stdout!r}"
    return json.loads(lines[0])


@pytest.fixture(scope="module")
def recorded_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, subprocess.CompletedProcess[str]]:
    """The same attempt again, in a fresh process, with ``--json --record``."""
    folder = tmp_path_factory.mktemp("run2")
    target = folder / "attempt.rrd"
    proc = _biteband(*FAST_ARGS, "--json", "--record", str(target), cwd=folder)
    assert proc.returncode == 0, proc.stderr
    return target, proc


def _one_line(err: str) -> str:
    assert err.count("\n") == 1 and err.endswith("\n"), f"expected one stderr line, got {err!r}"
    assert "Traceback" not in err
    return err


def test_unknown_food_exits_2_naming_the_valid_foods(capsys, no_simulation):
    code = main(["attempt", "--food", "durian", "--action", "VS-0"])
    err = _one_line(capsys.readouterr().err)
    assert code == 2
    assert "durian" in err and all(name in err for name in FOOD_NAMES)


@pytest.mark.parametrize("bad", ["XX-0", "6", "-1", ""])
def test_unknown_action_exits_2_naming_the_valid_actions(capsys, no_simulation, bad):
    code = main(["attempt", "--food", "apple", "--action", bad])
    err = _one_line(capsys.readouterr().err)
    assert code == 2
    assert all(f"{i} {name}" in err for i, name in enumerate(ACTION_NAMES))


@pytest.mark.parametrize("action", ["ta-90", "5"])
def test_action_accepts_a_name_or_an_id(action, monkeypatch, capsys):
    seen = []

    class FakeSim:
        def __init__(self, food, seed, config=None, background="isolated"):
            pass

        def attempt(self, a, recorder=None):
            seen.append(a.name)
            raise SystemExit(0)

    monkeypatch.setattr("biteband_sim.runner.simulator.Simulator", FakeSim)
    with pytest.raises(SystemExit):
        main(["attempt", "--food", "apple", "--action", action])
    assert seen == ["TA-90"]


@pytest.mark.parametrize("path", ["/nonexistent/dir/x.rrd", "{tmp}/x.txt", "{tmp}"])
def test_unwritable_record_path_fails_before_simulating(capsys, no_simulation, tmp_path, path):
    target = Path(path.format(tmp=tmp_path))
    code = main([*FAST_ARGS, "--record", str(target)])
    err = _one_line(capsys.readouterr().err)
    assert code == 2
    assert err.startswith("biteband: error: ") and str(target) in err
    assert not Path("/nonexistent/dir/x.rrd").exists()
    assert list(tmp_path.iterdir()) == []


def test_attempt_help_lists_action_ids_and_names(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["attempt", "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert all(f"{i} {name}" in out for i, name in enumerate(ACTION_NAMES))
    assert all(name in out for name in FOOD_NAMES)


@pytest.mark.slow
def test_attempt_json_is_one_object_with_the_required_keys(first_json_run):
    assert REQUIRED_KEYS <= first_json_run.keys()
    assert first_json_run["outcome"] in OUTCOMES
    assert (first_json_run["food"], first_json_run["action"], first_json_run["seed"]) == ("apple", "TV-0", 0)
    assert 0 <= first_json_run["tines_touched"] <= 4
    assert first_json_run["sim_time_s"] > 0 and first_json_run["wall_time_s"] > 0


@pytest.mark.slow
def test_same_seed_gives_the_same_json_apart_from_wall_time(first_json_run, recorded_run):
    # The second run also records: recording only reads the simulation, so it must not change it.
    second = json.loads(recorded_run[1].stdout)
    strip = lambda d: {k: v for k, v in d.items() if k != "wall_time_s"}  # noqa: E731
    assert strip(second) == strip(first_json_run)


def _rerun_executable() -> Path | None:
    candidate = Path(sys.executable).parent / ("rerun.exe" if os.name == "nt" else "rerun")
    if candidate.is_file():
        return candidate
    found = shutil.which("rerun")
    return Path(found) if found else None


@pytest.mark.slow
def test_record_writes_an_rrd_that_rerun_verifies(recorded_run):
    target, _ = recorded_run
    assert [p.name for p in target.parent.iterdir()] == [target.name]  # no temporary file left
    rerun = _rerun_executable()
    if rerun is None:
        pytest.skip("no `rerun` executable next to the interpreter or on PATH (rerun-sdk CLI)")
    verify = subprocess.run([str(rerun), "rrd", "verify", str(target)], capture_output=True, text=True,
                            timeout=PROCESS_TIMEOUT_S)
    assert verify.returncode == 0, verify.stdout + verify.stderr


def test_attempt_without_json_prints_a_short_summary(capsys, monkeypatch):
    from biteband_sim.runner.simulator import AttemptRecord

    record = AttemptRecord(
        food="apple", action="TA-90", action_id=5, seed=3, attempt_index=0, outcome="failure",
        reason="not_pierced", tines_touched=2, tines_pierced=0, peak_force_n=12.5, food_mass_kg=0.016,
        hold_force_n=0.0, sim_time_s=4.0, wall_time_s=0.4, physics_steps=2000, item_replaced=False,
    )

    class FakeSim:
        def __init__(self, food, seed, config=None, background="isolated"):
            pass

        def attempt(self, action, recorder=None):
            return record

        def warnings(self):
            return {}

    monkeypatch.setattr("biteband_sim.runner.simulator.Simulator", FakeSim)
    assert main(["attempt", "--food", "apple", "--action", "TA-90", "--seed", "3"]) == 0
    out = capsys.readouterr().out
    assert "TA-90" in out and "failure (not_pierced)" in out and len(out.splitlines()) <= 5


def test_attempt_refuses_an_unknown_background_in_one_line(capsys):
    assert main(["attempt", "--food", "apple", "--action", "VS-0", "--background", "moon"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "isolated, wall, lettuce" in err[0]


def test_attempt_refuses_a_negative_seed_in_one_line_before_simulating(capsys, no_simulation):
    assert main(["attempt", "--food", "apple", "--action", "VS-0", "--seed", "-1"]) == 2
    assert "seed must be an integer >= 0, got -1" in _one_line(capsys.readouterr().err)
