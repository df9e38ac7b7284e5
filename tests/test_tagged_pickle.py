"""tagged_pickle: a value read back only under the format and tag it was written with."""

from __future__ import annotations

import pickle

from biteband_sim.tagged_pickle import read_tagged, write_tagged


def test_a_value_comes_back_only_under_its_format_tag_and_type(tmp_path):
    path = tmp_path / "deep" / "fit.pkl"
    write_tagged(path, "biteband-x", ("key", 1), {"a": [1.5, 2.0]})
    assert read_tagged(path, "biteband-x", ("key", 1), dict) == {"a": [1.5, 2.0]}
    assert read_tagged(path, "biteband-y", ("key", 1), dict) is None
    assert read_tagged(path, "biteband-x", ("key", 2), dict) is None
    assert read_tagged(path, "biteband-x", ("key", 1), list) is None
    assert [p.name for p in path.parent.iterdir()] == ["fit.pkl"]  # no temporary left


def test_missing_truncated_and_foreign_files_read_as_none(tmp_path):
    assert read_tagged(tmp_path / "none.pkl", "f", "t", int) is None
    path = tmp_path / "fit.pkl"
    write_tagged(path, "f", "t", 7)
    path.write_bytes(path.read_bytes()[:-3])
    assert read_tagged(path, "f", "t", int) is None
    path.write_bytes(b"not a pickle")
    assert read_tagged(path, "f", "t", int) is None
    path.write_bytes(pickle.dumps([("format", "f")]))
    assert read_tagged(path, "f", "t", int) is None
