"""experiments/regenerate.py: which steps a --from / --to range runs (dry runs only)."""

from __future__ import annotations

import pytest
from script_loader import load_script


def _script():
    return load_script("regenerate")


def _dry_run(capsys, *argv: str) -> tuple[int, list[str], str]:
    rc = _script().main(["--data", "D", "--runs", "R", "--dry-run", *argv])
    out, err = capsys.readouterr()
    return rc, [line.split(":", 1)[0] for line in out.splitlines()], err


def test_the_whole_chain_runs_in_order_without_a_range(capsys):
    names = [s.name for s in _script().plan("D", "R", 30, 2)]
    rc, ran, _ = _dry_run(capsys)
    assert rc == 0 and ran == names
    assert names[0] == "collect" and names[-1] == "results"
    assert names.index("best-sets") < names.index("exp1")
    assert max(i for i, n in enumerate(names) if n.startswith("export-")) \
        < names.index("generalization") < names.index("exp1")


def test_experiment_2_runs_the_post_hoc_learner_and_experiment_1_does_not():
    steps = {s.name: s.argv for s in _script().plan("D", "R", 30, 2)}
    for food in ("banana", "carrot"):
        learners = steps[f"exp2-{food}"][steps[f"exp2-{food}"].index("--learners") + 1]
        assert learners.split(",")[-1] == "posthoc" and "linucb" in learners.split(",")
    assert "--learners" not in steps["exp1"]
    assert steps["generalization"][-4:] == ("--epochs", "2", "--workers", "2")


def test_to_stops_after_its_step_and_from_resumes_at_its_own(capsys):
    names = [s.name for s in _script().plan("D", "R", 30, 2)]
    last_export = max(i for i, n in enumerate(names) if n.startswith("export-"))
    rc, ran, _ = _dry_run(capsys, "--to", names[last_export])
    assert rc == 0 and ran == names[:last_export + 1]
    rc, ran, _ = _dry_run(capsys, "--from", "exp1")
    assert rc == 0 and ran == names[names.index("exp1"):]
    rc, ran, _ = _dry_run(capsys, "--from", "best-sets", "--to", "best-sets")
    assert rc == 0 and ran == ["best-sets"]


@pytest.mark.parametrize("argv, message", [
    (("--to", "exp9"), "--to: unknown step 'exp9'; valid: collect, "),
    (("--from", "nope"), "--from: unknown step 'nope'; valid: collect, "),
    (("--from", "exp1", "--to", "collect"), "--to collect comes before --from exp1"),
])
def test_a_bad_range_is_refused_in_one_line_before_anything_runs(capsys, argv, message):
    rc, ran, err = _dry_run(capsys, *argv)
    assert rc == 2 and ran == []
    assert message in err and len(err.strip().splitlines()) == 1
