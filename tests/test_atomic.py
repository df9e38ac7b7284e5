"""Atomic writes leave nothing half-written; the temp files of a killed one are found by name."""

from biteband_sim.atomic import remove_temp_files, temp_files, write_text_atomic


def test_a_write_replaces_the_file_and_leaves_no_temp_file(tmp_path):
    path = tmp_path / "out.json"
    write_text_atomic(path, "old")
    write_text_atomic(path, "new")
    assert path.read_text() == "new" and [p.name for p in tmp_path.iterdir()] == ["out.json"]


def test_the_temp_files_of_a_killed_write_are_those_of_that_file_only(tmp_path):
    path = tmp_path / "t[1].json"
    for name in (".t[1].json.ab12.tmp", ".t[1].json.cd34.tmp", ".other.json.ef56.tmp", "t[1].json"):
        (tmp_path / name).write_text("{")
    assert [p.name for p in temp_files(path)] == [".t[1].json.ab12.tmp", ".t[1].json.cd34.tmp"]
    assert len(remove_temp_files(path)) == 2 and temp_files(path) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == [".other.json.ef56.tmp", "t[1].json"]
