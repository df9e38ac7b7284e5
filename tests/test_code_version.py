"""biteband_sim.code_version: a stable hash over the package's source and shipped data."""

from __future__ import annotations

import shutil

import biteband_sim
from biteband_sim.code_version import (PACKAGE_ROOT, checkout_asset_files, code_identity,
                                       source_files, source_sha256)


def _tree(tmp_path):
    root = tmp_path / "pkg"
    (root / "sub" / "__pycache__").mkdir(parents=True)
    (root / "__init__.py").write_text("x = 1\n")
    (root / "sub" / "mod.py").write_text("y = 2\n")
    (root / "sub" / "table.csv").write_text("a,b\n")
    return root


def test_the_identity_is_this_packages_version_and_is_computed_once():
    ident = code_identity()
    assert ident.package_version == biteband_sim.__version__
    assert len(ident.source_sha256) == 64 and ident.files == len(source_files()) + len(checkout_asset_files())
    assert code_identity() is ident
    assert ident.label() == f"biteband-sim {ident.package_version} (source {ident.source_sha256[:12]})"


def test_the_hash_covers_modules_and_shipped_data_but_not_caches():
    names = {p.relative_to(PACKAGE_ROOT).as_posix() for p in source_files()}
    assert {"__init__.py", "code_version.py", "py.typed", "online/data/best_sets.json"} <= names
    assert any(n.startswith("calibration/data/") for n in names)
    assert not any("__pycache__" in n or n.endswith(".pyc") for n in names)


def test_the_hash_does_not_depend_on_where_the_tree_lives(tmp_path):
    root = _tree(tmp_path)
    copy = tmp_path / "elsewhere" / "pkg"
    shutil.copytree(root, copy)
    assert source_sha256(root) == source_sha256(copy)
    assert source_sha256(root)[1] == 3


def test_any_edit_rename_or_new_file_changes_the_hash_but_caches_and_temp_files_do_not(tmp_path):
    root = _tree(tmp_path)
    base, _ = source_sha256(root)
    (root / "sub" / "__pycache__" / "mod.cpython-311.pyc").write_bytes(b"\0")
    (root / "sub" / ".mod.py.tmp").write_text("partial")
    (root / "stray.pyc").write_bytes(b"\0")
    assert source_sha256(root)[0] == base
    (root / "sub" / "mod.py").write_text("y = 2  # a comment\n")
    edited, _ = source_sha256(root)
    assert edited != base
    (root / "sub" / "mod.py").rename(root / "sub" / "other.py")
    assert source_sha256(root)[0] not in (base, edited)
    (root / "sub" / "other.py").rename(root / "sub" / "mod.py")
    assert source_sha256(root)[0] == edited
    (root / "new.json").write_text("{}")
    assert source_sha256(root)[0] != edited


def test_the_scene_assets_beside_a_checkout_count_as_source_under_their_wheel_names(tmp_path):
    root = _tree(tmp_path)
    assets = tmp_path / "assets" / "forque"
    assets.mkdir(parents=True)
    (assets / "forque.xml").write_text("<mujoco/>")
    (assets.parent / "scene.xml").write_text("<mujoco/>")
    checkout, n = source_sha256(root)
    assert n == 5 and set(checkout_asset_files(root)) == {"assets/scene.xml", "assets/forque/forque.xml"}
    (assets / "forque.xml").write_text("<mujoco model='edited'/>")
    assert source_sha256(root)[0] != checkout
    (assets / "forque.xml").write_text("<mujoco/>")
    wheel = tmp_path / "wheel" / "pkg"  # a wheel carries the same files inside the package
    shutil.copytree(root, wheel)
    shutil.copytree(tmp_path / "assets", wheel / "assets")
    assert checkout_asset_files(wheel) == {} and source_sha256(wheel) == (checkout, 5)


def test_a_compiled_library_is_not_source(tmp_path):
    from biteband_sim.code_version import source_files

    (tmp_path / "module.py").write_text("x = 1\n")
    (tmp_path / "kernel.c").write_text("int x;\n")
    (tmp_path / "_kernel.cpython-311-x86_64-linux-gnu.so").write_bytes(b"\x7fELF")
    assert [p.name for p in source_files(tmp_path)] == ["kernel.c", "module.py"]
