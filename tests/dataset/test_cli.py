"""``biteband collect`` / ``dataset info`` / ``dataset bias`` on the command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from biteband_sim.cli import main
from biteband_sim.dataset import AttemptDataset


def test_info_counts_match_the_table(synthetic_dir: Path, capsys: pytest.CaptureFixture) -> None:
    assert main(["dataset", "info", str(synthetic_dir), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    t = AttemptDataset.open(synthetic_dir).table
    assert info["total"] == len(t) == 2 * 2 * 35
    assert info["discarded"] == int((t["outcome"] == "discarded").sum())
    assert info["per_food"] == {"apple": 70, "banana": 70}
    assert info["per_background"] == {"isolated": 70, "wall": 70}
    assert sum(info["per_action"].values()) == len(t)
    assert info["per_action"] == {a: int(n) for a, n in t["action"].value_counts().items()
                                  if n}
    assert sum(info["per_outcome"].values()) == len(t)
    assert info["attempts"] == 6 * len(t) and info["all_actions"]
    assert main(["dataset", "info", str(synthetic_dir)]) == 0
    assert "rows 140" in capsys.readouterr().out


@pytest.mark.slow
def test_info_of_the_physical_collection(physical_dir: Path, capsys: pytest.CaptureFixture) -> None:
    assert main(["dataset", "info", str(physical_dir), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["total"] == 6 and info["per_food"] == {"banana": 6}
    assert info["wall_time_s"] > 0


@pytest.mark.slow
def test_collect_resumes_from_the_command_line(physical_dir: Path,
                                               capsys: pytest.CaptureFixture) -> None:
    args = ["collect", "--foods", "banana", "--attempts-per-action", "1", "--seed", "7",
            "--out", str(physical_dir), "--no-progress"]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "0 new units" in out and "6 of 6 units were already committed" in out


@pytest.mark.slow
def test_collect_into_a_data_set_of_other_code_needs_resume_any_code(
        physical_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    import shutil

    from biteband_sim.code_version import code_identity

    root = tmp_path / "ds"
    shutil.copytree(physical_dir, root)
    manifest = json.loads((root / "manifest.json").read_text())
    manifest["code"] = {**manifest["code"], "source_sha256": "ab" * 32}
    (root / "manifest.json").write_text(json.dumps(manifest))
    args = ["collect", "--foods", "banana", "--attempts-per-action", "1", "--seed", "7",
            "--out", str(root), "--no-progress"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "collected by other code" in err
    assert "(source abababababab)" in err and code_identity().label() in err
    assert main([*args, "--resume-any-code"]) == 0
    assert "6 of 6 units were already committed" in capsys.readouterr().out


@pytest.mark.slow
@pytest.mark.parametrize("argv, message", [
    (["collect", "--foods", "appel", "--attempts-per-action", "1"], "unknown food 'appel'"),
    (["collect", "--foods", "apple", "--attempts-per-action", "0"], "attempts per action"),
    (["collect", "--foods", "apple", "--attempts-per-action", "1", "--backgrounds", "moon"],
     "unknown background 'moon'"),
    (["collect", "--foods", "apple", "--attempts-per-action", "1", "--seed", "8"],
     "holds a different data set"),
    (["collect", "--foods", "apple", "--attempts-per-action", "1", "--out", "FILE"], "is a file"),
    (["dataset", "info", "MISSING"], "does not exist"),
    (["dataset", "info", "FILE"], "does not exist or is not a directory"),
    (["dataset", "bias", "PHYSICAL"], "without --all-actions"),
])
def test_bad_input_is_one_line_and_exit_2(argv: list[str], message: str, physical_dir: Path,
                                          tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    (tmp_path / "file").write_text("x")
    subst = {"FILE": str(tmp_path / "file"), "MISSING": str(tmp_path / "missing"),
             "PHYSICAL": str(physical_dir)}
    argv = [subst.get(a, a) for a in argv]
    if argv[0] == "collect" and "--out" not in argv:
        argv += ["--out", str(physical_dir)]
    assert main(argv + ["--no-progress"] if argv[0] == "collect" else argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and "Traceback" not in err


def test_bias_prints_both_estimators(synthetic_dir: Path, capsys: pytest.CaptureFixture) -> None:
    assert main(["dataset", "bias", str(synthetic_dir), "--json", "--replicates", "20"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert set(report["estimators"]) == {"herding", "dr"} and report["replicates"] == 20
