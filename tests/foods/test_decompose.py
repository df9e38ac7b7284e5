import numpy as np
import pytest

from biteband_sim.foods import decompose as dec
from biteband_sim.foods import get_food
from biteband_sim.foods.library import LibraryFood


def _fresh(name):
    return LibraryFood(get_food(name).spec)  # no in-process memo


def test_the_cache_lives_under_the_env_var(tmp_path, monkeypatch):
    monkeypatch.setenv(dec.CACHE_ENV_VAR, str(tmp_path))
    assert dec.cache_dir() == tmp_path / "coacd"


@pytest.mark.slow
def test_a_second_build_reads_the_cache_and_gives_the_same_parts(tmp_path, monkeypatch):
    monkeypatch.setenv(dec.CACHE_ENV_VAR, str(tmp_path))
    misses0 = dec.STATS.misses
    first = _fresh("celery").shape_variant(0)[0]
    assert dec.STATS.misses == misses0 + 1
    assert len(list((tmp_path / "coacd").glob("*.npz"))) == 1
    hits0 = dec.STATS.hits
    second = _fresh("celery").shape_variant(0)[0]
    assert dec.STATS.hits == hits0 + 1 and dec.STATS.misses == misses0 + 1
    assert all(a.vertices_m.tobytes() == b.vertices_m.tobytes() for a, b in zip(first, second))


@pytest.mark.slow
def test_a_corrupt_cache_file_is_rebuilt(tmp_path, monkeypatch):
    monkeypatch.setenv(dec.CACHE_ENV_VAR, str(tmp_path))
    good = _fresh("bell_pepper").shape_variant(1)[0]
    (entry,) = (tmp_path / "coacd").glob("*.npz")
    entry.write_bytes(b"not a zip file")
    corrupt0, misses0 = dec.STATS.rebuilt_corrupt, dec.STATS.misses
    again = _fresh("bell_pepper").shape_variant(1)[0]
    assert dec.STATS.rebuilt_corrupt == corrupt0 + 1 and dec.STATS.misses == misses0 + 1
    assert all(a.vertices_m.tobytes() == b.vertices_m.tobytes() for a, b in zip(good, again))
    assert np.load(entry)["n_parts"] == len(good)  # rewritten whole


@pytest.mark.slow
def test_coacd_is_deterministic_for_a_mesh(tmp_path, monkeypatch):
    monkeypatch.setenv(dec.CACHE_ENV_VAR, str(tmp_path))
    mesh = _fresh("spinach").shape_variant(2)[1]
    a = dec._run_coacd(mesh, dec.DEFAULT_SETTINGS)
    b = dec._run_coacd(mesh, dec.DEFAULT_SETTINGS)
    assert [p.vertices_m.tobytes() for p in a] == [p.vertices_m.tobytes() for p in b]


def test_the_key_changes_with_the_mesh_and_the_settings():
    mesh = _fresh("kale").shape_variant(0)[1]
    k = dec.cache_key(mesh, dec.DEFAULT_SETTINGS)
    assert k != dec.cache_key(mesh, dec.CoacdSettings(threshold=0.05))
    moved = mesh.copy()
    moved.apply_translation([1e-6, 0.0, 0.0])
    assert k != dec.cache_key(moved, dec.DEFAULT_SETTINGS)
