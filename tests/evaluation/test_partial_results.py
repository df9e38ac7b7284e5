"""The partial-results file: trials kept as they finish, read back on resume, refused when foreign."""

import json

import pytest

from biteband_sim.code_version import code_identity
from biteband_sim.evaluation.partial_results import (PartialResults, PartialResultsError,
                                                     map_resumable, partial_path)

CONFIG = {"foods": ["apple"], "trials": 3, "seed": 0}


def _store(tmp_path, config=CONFIG):
    return PartialResults(tmp_path / "table.json", "success-table", config)


def test_the_file_lies_beside_the_output():
    from pathlib import Path

    assert partial_path(Path("runs/table.json")) == Path("runs/table.json.partial.jsonl")


def test_finished_trials_are_read_back_on_resume(tmp_path):
    store = _store(tmp_path)
    assert store.open(resume=False, force=False) == {}
    store.append("a", ["success", "ok"])
    store.append("b", ["failure", "slip"])
    again = _store(tmp_path)
    assert again.open(resume=True, force=False) == {"a": ["success", "ok"], "b": ["failure", "slip"]}
    header = json.loads(store.path.read_text().splitlines()[0])
    assert header["code"] == code_identity().to_json_dict() and header["config"] == CONFIG


def test_a_partial_file_is_refused_without_resume_and_deleted_by_force(tmp_path):
    store = _store(tmp_path)
    store.open(resume=False, force=False)
    store.append("a", 1)
    with pytest.raises(PartialResultsError, match="--resume to finish it or --force to start over"):
        _store(tmp_path).open(resume=False, force=False)
    assert _store(tmp_path).open(resume=False, force=True) == {}
    assert len(store.path.read_text().splitlines()) == 1  # the header alone
    store.remove()
    assert not store.path.exists()


def test_a_torn_last_line_is_dropped_and_the_file_rewritten_without_it(tmp_path):
    store = _store(tmp_path)
    store.open(resume=False, force=False)
    store.append("a", 1)
    with open(store.path, "a") as handle:
        handle.write('{"trial": "b", "res')  # killed while writing
    again = _store(tmp_path)
    assert again.open(resume=True, force=False) == {"a": 1}
    again.append("c", 3)
    assert _store(tmp_path).open(resume=True, force=False) == {"a": 1, "c": 3}


def test_a_corrupt_line_before_the_last_is_refused(tmp_path):
    store = _store(tmp_path)
    store.open(resume=False, force=False)
    with open(store.path, "a") as handle:
        handle.write("garbage\n")
    store.append("a", 1)
    with pytest.raises(PartialResultsError, match="line 2 is not JSON"):
        _store(tmp_path).open(resume=True, force=False)


def test_resuming_another_configuration_is_refused_in_one_line(tmp_path):
    _store(tmp_path).open(resume=False, force=False)
    with pytest.raises(PartialResultsError, match="different success-table run") as info:
        _store(tmp_path, {**CONFIG, "seed": 1}).open(resume=True, force=False)
    assert "--force" in str(info.value) and "\n" not in str(info.value)


def test_resuming_trials_of_other_code_needs_resume_any_code_and_is_recorded(tmp_path):
    store = _store(tmp_path)
    store.open(resume=False, force=False)
    store.append("a", 1)
    lines = store.path.read_text().splitlines()
    header = json.loads(lines[0])
    other = {**header["code"], "source_sha256": "ab" * 32}
    store.path.write_text("\n".join([json.dumps({**header, "code": other}), *lines[1:]]) + "\n")
    with pytest.raises(PartialResultsError, match="written by other code") as info:
        _store(tmp_path).open(resume=True, force=False)
    assert code_identity().label() in str(info.value) and "--resume-any-code" in str(info.value)
    assert _store(tmp_path).open(resume=True, force=False, any_code=True) == {"a": 1}
    header = json.loads(store.path.read_text().splitlines()[0])
    assert header["code"] == code_identity().to_json_dict() and header["resumed_from_code"] == [other]


def test_a_resumed_map_runs_only_the_missing_items_and_saves_each(tmp_path):
    _store(tmp_path).open(resume=False, force=False)
    _store(tmp_path).append("1", 1)  # item 1 finished earlier; a stale value proves reuse
    store = _store(tmp_path)
    store.open(resume=True, force=False)
    seen = []

    def fn(x):
        seen.append(x)
        return -x

    out = map_resumable(fn, [10, 11, 12], ["0", "1", "2"], store, int, int, 1, "t", False)
    assert out == [-10, 1, -12] and seen == [10, 12]
    assert _store(tmp_path).open(resume=True, force=False) == {"1": 1, "0": -10, "2": -12}
    assert map_resumable(abs, [-1, -2], ["x", "y"], None, int, int, 1, "t", False) == [1, 2]
