"""Collection: resume, append, crash safety (a scripted unit runner), determinism (physics)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from biteband_sim.actions import ACTIONS
from biteband_sim.bandit.errors import DatasetError
from biteband_sim.dataset import AttemptDataset, attempts, chunk_io
from biteband_sim.dataset.collect import CollectConfig, collect
from biteband_sim.dataset.columns import NONDETERMINISTIC_COLUMNS
from biteband_sim.dataset.rows import make_row
from biteband_sim.errors import ConfigError, InvalidChoice, OutputPathError

from .conftest import PHYSICAL

CALLS: list[tuple[str, str, int]] = []


def scripted_unit(unit: Any, config: Any, config_hash: str, all_actions: bool) -> Any:
    """A deterministic stand-in for the physical unit: outcome and crop from the unit's seed."""
    CALLS.append((unit.food, unit.background, unit.k))
    rng = np.random.default_rng(unit.seed)
    outcomes = rng.choice(["success", "failure", "discarded"], size=6, p=[0.45, 0.45, 0.1])
    recs = [SimpleNamespace(action=a.name, action_id=a.action_id, outcome=str(outcomes[a.action_id]),
                            reason="scripted", tines_touched=4, tines_pierced=2,
                            peak_force_n=float(rng.random()), food_mass_kg=0.01, sim_time_s=1.0)
            for a in ACTIONS]
    ctx = SimpleNamespace(detected=True, box_px=(1, 2, 3, 4), centre_m=np.zeros(3), top_z_m=0.0,
                          yaw_rad=0.0)
    row = make_row(unit, ctx, recs[unit.action_id], 0.01, config_hash,
                   recs if all_actions else None)
    return attempts.UnitResult(row, rng.integers(0, 256, (144, 144, 3), dtype=np.uint8),
                               rng.integers(0, 999, (144, 144), dtype=np.uint16))


@pytest.fixture
def scripted(monkeypatch: pytest.MonkeyPatch) -> list[tuple[str, str, int]]:
    monkeypatch.setattr(attempts, "run_unit", scripted_unit)
    CALLS.clear()
    return CALLS


def _config(n: int, foods: tuple[str, ...] = ("apple", "kiwi"), **kw: Any) -> CollectConfig:
    return CollectConfig(foods=foods, backgrounds=("isolated", "wall"), attempts_per_action=n,
                         seed=11, chunk_units=5, **kw)


def _table(root: Path) -> Any:
    return AttemptDataset.open(root).table.drop(columns=list(NONDETERMINISTIC_COLUMNS))


def test_rerun_with_the_same_arguments_collects_nothing(tmp_path: Path, scripted: list) -> None:
    report = collect(tmp_path / "ds", _config(1), progress=False)
    assert report.units_collected == 24 and report.chunks == 8 and len(scripted) == 24
    again = collect(tmp_path / "ds", _config(1), progress=False)
    assert again.units_collected == 0 and again.units_skipped == 24 and len(scripted) == 24


@pytest.mark.slow
def test_append_with_larger_n_and_more_foods_adds_only_new_units(tmp_path: Path,
                                                                  scripted: list) -> None:
    collect(tmp_path / "ds", _config(1), progress=False)
    first = AttemptDataset.open(tmp_path / "ds")
    scripted.clear()
    collect(tmp_path / "ds", _config(2, foods=("apple", "kiwi", "grape")), progress=False)
    assert sorted(scripted) == sorted(
        [(f, b, k) for f in ("apple", "kiwi") for b in ("isolated", "wall") for k in range(6, 12)]
        + [("grape", b, k) for b in ("isolated", "wall") for k in range(12)])
    after = AttemptDataset.open(tmp_path / "ds")
    assert len(after) == 3 * 2 * 12 and not after.table["row_id"].duplicated().any()
    old = after.table[after.table["row_id"].isin(first.table["row_id"])].reset_index(drop=True)
    assert old.drop(columns="wall_time_s").equals(first.table.drop(columns="wall_time_s"))
    fresh = tmp_path / "fresh"
    collect(fresh, _config(2, foods=("apple", "kiwi", "grape")), progress=False)
    assert _table(fresh).equals(_table(tmp_path / "ds"))  # append == one-shot collection


def test_crash_between_crops_and_parquet_leaves_no_row(tmp_path: Path, scripted: list,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    real = chunk_io.atomic_write
    written = []

    def failing(path: Any, mode: str = "wb") -> Any:
        if str(path).endswith(".parquet") and len(written) == 2:
            raise KeyboardInterrupt  # killed after the third chunk's crops
        if str(path).endswith(".parquet"):
            written.append(path)
        return real(path, mode)

    monkeypatch.setattr(chunk_io, "atomic_write", failing)
    root = tmp_path / "ds"
    with pytest.raises(KeyboardInterrupt):
        collect(root, _config(1), progress=False)
    assert len(AttemptDataset.open(root)) == 6  # chunks k 0-5 and 5-6, no half record
    assert len(list((root / "crops").glob("*.npz"))) == 3  # the orphan crops
    monkeypatch.setattr(chunk_io, "atomic_write", real)
    report = collect(root, _config(1), progress=False)
    assert report.units_collected == 18
    assert len(list((root / "crops").glob("*.npz"))) == len(list((root / "table").glob("*")))
    collect(tmp_path / "fresh", _config(1), progress=False)
    assert _table(root).equals(_table(tmp_path / "fresh"))
    assert not [p for p in root.rglob(".*.tmp")]


def test_killed_mid_chunk_resumes_without_duplicates(tmp_path: Path, scripted: list,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    def dies_at_unit_7(unit: Any, *args: Any) -> Any:
        if unit.food == "apple" and unit.background == "isolated" and unit.k == 7:
            raise KeyboardInterrupt
        return scripted_unit(unit, *args)

    monkeypatch.setattr(attempts, "run_unit", dies_at_unit_7)
    root = tmp_path / "ds"
    with pytest.raises(KeyboardInterrupt):
        collect(root, _config(2), progress=False)
    assert list(AttemptDataset.open(root).table["unit"]) == [0, 1, 2, 3, 4]
    monkeypatch.setattr(attempts, "run_unit", scripted_unit)
    collect(root, _config(2), progress=False)
    ds = AttemptDataset.open(root)
    assert len(ds) == 48 and not ds.table["row_id"].duplicated().any()
    collect(tmp_path / "fresh", _config(2), progress=False)
    assert _table(root).equals(_table(tmp_path / "fresh"))


def test_a_different_collection_is_refused(tmp_path: Path, scripted: list) -> None:
    root = tmp_path / "ds"
    collect(root, _config(1), progress=False)
    for other in (dataclasses.replace(_config(1), seed=12),
                  dataclasses.replace(_config(1), all_actions=True)):
        with pytest.raises(DatasetError, match="holds a different data set"):
            collect(root, other, progress=False)
    from biteband_sim.runner.simulator import AttemptConfig

    with pytest.raises(DatasetError, match="attempt config"):
        collect(root, _config(1), AttemptConfig(aim_noise_m=0.004), progress=False)
    (tmp_path / "file").write_text("x")
    with pytest.raises(OutputPathError):
        collect(tmp_path / "file", _config(1), progress=False)
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "x.txt").write_text("x")
    with pytest.raises(DatasetError, match="without manifest.json"):
        collect(tmp_path / "junk", _config(1), progress=False)


def test_bad_config_is_refused() -> None:
    with pytest.raises(InvalidChoice, match="valid: apple"):
        CollectConfig(foods=("appel",))
    with pytest.raises(InvalidChoice, match="valid: isolated, wall, lettuce"):
        CollectConfig(foods=("apple",), backgrounds=("moon",))
    with pytest.raises(ConfigError):
        CollectConfig(foods=("apple",), attempts_per_action=0)
    with pytest.raises(ConfigError):
        CollectConfig(foods=("apple", "apple"))


@pytest.mark.slow
def test_physical_collection_is_reproducible(physical_dir: Path, tmp_path: Path) -> None:
    ds = AttemptDataset.open(physical_dir)
    assert len(ds) == 6 and len(ds.chunks) == 2
    assert set(ds.table["outcome"]) <= {"success", "failure", "discarded"}
    # same seed, another chunking: the same table (wall times aside) and the same crops
    again = dataclasses.replace(PHYSICAL, chunk_units=6)
    collect(tmp_path / "again", again, progress=False)
    assert _table(tmp_path / "again").equals(_table(physical_dir))
    other = AttemptDataset.open(tmp_path / "again")
    for a, b in zip(ds.crops(range(6)), other.crops(range(6))):
        assert np.array_equal(a, b)


@pytest.mark.slow
def test_a_collection_on_ray_tasks_equals_the_local_one(physical_dir: Path, tmp_path: Path) -> None:
    from biteband_sim.worker_pool import Backend

    # The tasks return their chunks; this process writes them (no shared file system needed).
    report = collect(tmp_path / "ray", dataclasses.replace(PHYSICAL, workers=2), progress=False,
                     backend=Backend("ray"))
    assert report.units_collected == 6 and report.chunks == 2
    assert _table(tmp_path / "ray").equals(_table(physical_dir))
    on_ray, local = AttemptDataset.open(tmp_path / "ray"), AttemptDataset.open(physical_dir)
    for a, b in zip(local.crops(range(6)), on_ray.crops(range(6))):
        assert np.array_equal(a, b)


def _rewrite_code(root: Path, code: Any) -> None:
    import json

    path = root / "manifest.json"
    data = json.loads(path.read_text())
    if code is None:
        data.pop("code", None)
    else:
        data["code"] = code
    path.write_text(json.dumps(data))


def test_the_manifest_records_the_code_and_the_same_code_may_add_rows(tmp_path: Path,
                                                                      scripted: list) -> None:
    from biteband_sim.code_version import code_identity

    root, one = tmp_path / "ds", ("apple",)
    collect(root, _config(1, one), progress=False)
    manifest = AttemptDataset.open(root).manifest
    assert manifest.code == code_identity().to_json_dict() and manifest.resumed_from_code == ()
    assert collect(root, _config(2, one), progress=False).units_collected == 12


OTHER_CODE = {"package_version": "0.0.9", "source_sha256": "ab" * 32, "files": 3}


@pytest.mark.parametrize("code, message", [
    (OTHER_CODE, "was collected by other code, biteband-sim 0.0.9 (source abababababab)"),
    (None, "predates code hashing"),
])
def test_other_code_may_add_rows_only_with_resume_any_code(tmp_path: Path, scripted: list,
                                                           code: Any, message: str) -> None:
    from biteband_sim.code_version import code_identity

    root, one = tmp_path / "ds", ("apple",)
    collect(root, _config(1, one), progress=False)
    _rewrite_code(root, code)
    scripted.clear()
    with pytest.raises(DatasetError, match="--resume-any-code") as info:
        collect(root, _config(2, one), progress=False)
    assert message in str(info.value) and code_identity().label() in str(info.value)
    assert len(str(info.value).splitlines()) == 1 and scripted == []
    report = collect(root, _config(2, one), progress=False, any_code=True)
    assert report.units_collected == 12
    manifest = AttemptDataset.open(root).manifest
    old = OTHER_CODE if code else {"package_version": manifest.package_version, "source_sha256": None}
    assert manifest.code == code_identity().to_json_dict() and manifest.resumed_from_code == (old,)
    assert collect(root, _config(2, one), progress=False).units_collected == 0  # now this code's


# A collection of two chunks (one per background), for the driver-kill tests: one command line.
TWO_CHUNKS = CollectConfig(foods=("banana",), backgrounds=("isolated", "wall"),
                           attempts_per_action=1, seed=7)
TWO_CHUNKS_ARGS = ["collect", "--foods", "banana", "--backgrounds", "isolated,wall",
                   "--attempts-per-action", "1", "--seed", "7", "--no-progress", "--out"]


@pytest.fixture(scope="module")
def two_chunks_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("two_chunks") / "ds"
    collect(root, TWO_CHUNKS, progress=False)
    return root


def _same_data_set(root: Path, reference: Path) -> None:
    """Same files (no temp file, no orphan crops), manifest, rows (wall time aside) and crops."""
    def files(r: Path) -> list[str]:
        return sorted(str(p.relative_to(r)) for p in r.rglob("*") if p.is_file())

    assert files(root) == files(reference)
    assert (root / "manifest.json").read_text() == (reference / "manifest.json").read_text()
    assert _table(root).equals(_table(reference))
    got, want = AttemptDataset.open(root), AttemptDataset.open(reference)
    assert not got.table["row_id"].duplicated().any()
    for a, b in zip(got.crops(range(len(want))), want.crops(range(len(want)))):
        assert np.array_equal(a, b)


@pytest.mark.slow
@pytest.mark.parametrize("backend", [
    pytest.param([], id="local"),
    pytest.param(["--backend", "ray"], id="ray"),  # one CPU: the chunks run one after the other
])
def test_a_collection_whose_driver_is_killed_resumes_to_the_undisturbed_data_set(
        tmp_path: Path, two_chunks_dir: Path, kill_when: Any, backend: list[str]) -> None:
    from biteband_sim.cli import main

    root = tmp_path / "ds"
    kill_when([*TWO_CHUNKS_ARGS, str(root), *backend],
              lambda: any((root / "table").glob("*.parquet")))
    assert len(AttemptDataset.open(root)) == 6  # one chunk committed, the other lost
    assert main([*TWO_CHUNKS_ARGS, str(root)]) == 0  # the same command resumes
    _same_data_set(root, two_chunks_dir)


def test_a_collection_killed_before_its_manifest_was_written_starts_afresh(
        tmp_path: Path, scripted: list) -> None:
    root = tmp_path / "ds"
    root.mkdir()
    for debris in (".collect.lock", ".manifest.json.ab12.tmp"):  # the lock, a torn manifest
        (root / debris).write_text("{")
    assert collect(root, _config(1, ("apple",)), progress=False).units_collected == 12
    assert not list(root.glob("*.tmp")) and not list(root.glob(".*.tmp"))
