"""A short Experiment 1 end to end in the physics: run folder, determinism, worker count."""

import json
from pathlib import Path

import pytest

from biteband_sim.cli import main
from biteband_sim.code_version import code_identity
from biteband_sim.online.config import exp1_config
from biteband_sim.online.experiment import run_experiment
from biteband_sim.online.table import WALL_TIME_COLUMNS, read_attempts


def _config(ckpt, best, **kw):
    return exp1_config(cycles=1, learners=("greedy", "linucb"), seeds=1, checkpoint=str(ckpt),
                       best_sets=str(best), **kw)


@pytest.fixture(scope="module")
def run_a(tiny_checkpoint, best_sets_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("exp1") / "a"
    summary = run_experiment(_config(tiny_checkpoint, best_sets_file), out, workers=1, progress=False)
    return out, summary


@pytest.mark.slow
def test_the_run_folder_holds_config_table_summary_and_figure(run_a, tiny_checkpoint):
    out, summary = run_a
    assert {p.name for p in out.iterdir()} == {"config.json", "attempts.parquet", "summary.json",
                                              "fig6_cumulative_loss.png"}
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["inputs"]["checkpoint"]["dim"] == 8 and len(cfg["inputs"]["checkpoint"]["sha256"]) == 64
    assert cfg["schedule"] == ["apple", "banana", "grape"] and cfg["config"]["params"]["lam"] == 100.0
    assert cfg["code"] == code_identity().to_json_dict() and "resumed_from_code" not in cfg
    assert "Wilson" in summary["best_set_definition"]
    rows = read_attempts(out / "attempts.parquet")
    for learner in ("greedy", "linucb"):
        counted = [r for r in rows if r["learner"] == learner and r["counted"]]
        assert [r["food"] for r in counted] == ["apple", "banana", "grape"]
        assert summary["learners"][learner]["cumulative_loss"]["mean"] == sum(r["loss"] for r in counted)
    for r in rows:
        assert (r["loss"] is None) == (not r["counted"]) == (r["outcome"] == "discarded")
        assert r["replaced"] in ("", "success", "left_plate", "stuck")
        assert (r["replaced"] == "success") == (r["outcome"] == "success")
        assert len(r["probs"]) == 6 and (r["cost_lower_bounds"] is None) == (r["learner"] != "linucb")
        assert 0 < r["propensity"] <= r["probs"][r["action"]] + 1e-12  # a tie-break only lowers it
    first = next(r for r in rows if r["learner"] == "greedy" and r["step"] == 0)
    assert first["propensity"] == pytest.approx(1 / 6)  # untrained: all six tied
    assert {t["a"] + "/" + t["b"] for t in summary["paired_tests"]} == {"greedy/linucb"}


@pytest.mark.slow
def test_recordings_hold_the_learners_estimates(tiny_checkpoint, best_sets_file, tmp_path):
    from biteband_sim.online.config import ExperimentConfig

    cfg = ExperimentConfig("exp1", (("banana", 1),), learners=("linucb",), seeds=1,
                           checkpoint=str(tiny_checkpoint), best_sets=str(best_sets_file))
    (tmp_path / "rec").mkdir()
    run_experiment(cfg, tmp_path / "run", progress=False, record_dir=tmp_path / "rec")
    rows = read_attempts(tmp_path / "run" / "attempts.parquet")
    files = sorted((tmp_path / "rec").glob("*.rrd"))
    assert [f.name for f in files] == [f"linucb_seed000_try{r['step']:03d}_banana.rrd" for r in rows]
    from rerun.chunk import RrdReader

    paths = {chunk.entity_path for chunk in RrdReader(files[-1]).stream().to_chunks()}
    assert "/learner/success_ucb/TA-90" in paths and "/learner/cost_estimate/VS-0" in paths


@pytest.mark.slow
def test_same_seed_same_table_whatever_the_number_of_workers(run_a, tiny_checkpoint, best_sets_file, tmp_path):
    out_a, _ = run_a
    run_experiment(_config(tiny_checkpoint, best_sets_file), tmp_path / "b", workers=2, progress=False)

    def strip(rows):
        return [{k: v for k, v in r.items() if k not in WALL_TIME_COLUMNS} for r in rows]

    assert strip(read_attempts(out_a / "attempts.parquet")) == strip(read_attempts(tmp_path / "b" / "attempts.parquet"))


@pytest.mark.slow
def test_cli_refuses_a_folder_with_a_different_experiment(run_a, tiny_checkpoint, best_sets_file, capsys):
    out, _ = run_a
    base = ["exp1", "--cycles", "1", "--learners", "greedy,linucb", "--seeds", "1",
            "--checkpoint", str(tiny_checkpoint), "--best-sets", str(best_sets_file),
            "--out", str(out), "--no-progress"]
    assert main([*base, "--seed", "7"]) == 2
    err = capsys.readouterr().err.strip()
    assert "different experiment" in err and len(err.splitlines()) == 1
    assert main(base) == 2
    assert "--force" in capsys.readouterr().err


@pytest.mark.slow
def test_cli_resume_refuses_a_run_of_other_code_unless_resume_any_code(run_a, tiny_checkpoint,
                                                                       best_sets_file, tmp_path, capsys):
    import shutil

    out = tmp_path / "run"
    shutil.copytree(run_a[0], out)
    argv = ["exp1", "--cycles", "1", "--learners", "greedy,linucb", "--seeds", "1",
            "--checkpoint", str(tiny_checkpoint), "--best-sets", str(best_sets_file),
            "--out", str(out), "--no-progress", "--json"]
    assert main([*argv, "--resume"]) == 0  # the same code: resumed (complete, nothing to run)
    assert json.loads(capsys.readouterr().out) == json.loads((out / "summary.json").read_text())
    cfg = json.loads((out / "config.json").read_text())
    for code, message in (({"package_version": "0.0.9", "source_sha256": "ab" * 32, "files": 3},
                           "written by other code, biteband-sim 0.0.9 (source abababababab)"),
                          (None, "predates code hashing")):
        (out / "config.json").write_text(json.dumps({**cfg, "code": code}))
        assert main([*argv, "--resume"]) == 2
        err = capsys.readouterr().err.strip()
        assert message in err and code_identity().label() in err and "--resume-any-code" in err
        assert len(err.splitlines()) == 1
        assert main([*argv, "--resume-any-code"]) == 0
        assert json.loads(capsys.readouterr().out) == json.loads((out / "summary.json").read_text())


@pytest.mark.parametrize("argv, message", [
    (["exp1", "--learners", "greedy,thompson"], "unknown learner 'thompson'; valid: greedy"),
    (["exp2", "--food", "kiwi"], "unknown Experiment 2 food 'kiwi'; valid: banana, carrot"),
    (["exp1", "--checkpoint", "missing/nothing.pt"], "checkpoint missing/nothing.pt does not exist"),
    (["exp2", "--food", "banana", "--checkpoint", "missing/x.pt"], "checkpoint missing/x.pt does not exist"),
])
def test_bad_input_is_one_line_and_exit_2(argv, message, tmp_path, capsys):
    assert main([*argv, "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_exp2_without_its_logged_data_is_refused(tiny_checkpoint, best_sets_file, tmp_path, capsys):
    argv = ["exp2", "--food", "banana", "--checkpoint", str(tiny_checkpoint), "--logged",
            str(tmp_path / "none.npz"), "--best-sets", str(best_sets_file), "--out", str(tmp_path / "o")]
    assert main(argv) == 2
    assert "logged data set" in capsys.readouterr().err


def _logged(tmp_path, n):
    """A random logged data set of ``n`` rows over the paper's 16 foods, d = 8."""
    import numpy as np

    from biteband_sim.bandit import LoggedDataset, save_dataset
    from biteband_sim.online.defaults import PAPER_16

    rng = np.random.default_rng(0)
    logged = tmp_path / "logged.npz"
    save_dataset(LoggedDataset(features=rng.random((n, 8)), food=np.arange(n) % 16, food_names=PAPER_16,
                               action=rng.integers(0, 6, n), loss=rng.integers(0, 2, n).astype(float),
                               propensity=np.full(n, 1 / 6)), logged)
    return logged


@pytest.mark.slow
def test_a_short_experiment_2_pretrains_and_draws_figures_7_and_8(tiny_checkpoint, best_sets_file, tmp_path):
    import numpy as np

    from biteband_sim.online.config import exp2_config
    from biteband_sim.online.defaults import PAPER_16

    n = 120
    logged = _logged(tmp_path, n)
    cfg = exp2_config("banana", blocks=(("banana", 1), ("grape", 1), ("banana", 1)), learners=("linucb",),
                      linucb_alphas=(0.01, 3.0), seeds=1, checkpoint=str(tiny_checkpoint),
                      logged=str(logged), best_sets=str(best_sets_file))
    summary = run_experiment(cfg, tmp_path / "run", progress=False)
    rows = int(np.sum(np.arange(n) % 16 != PAPER_16.index("banana")))
    assert summary["pretrain_rows"] == rows
    warm = summary["warm_start"]
    assert warm["mode"] == "bandit" and warm["rounds"] == rows and "bandit-feedback" in warm["label"]
    assert set(warm["action_counts"]) == {"linucb", "linucb_a3"}
    assert sum(warm["action_counts"]["linucb_a3"]) == rows
    assert [(s["alpha"], s["learner"]) for s in summary["linucb_alpha_sweep"]] == [(0.01, "linucb"),
                                                                                  (3.0, "linucb_a3")]
    written = json.loads((tmp_path / "run" / "config.json").read_text())["config"]
    assert (written["warm_start"], written["pretrain_rounds"]) == ("bandit", None)
    assert {"fig7_cumulative_loss.png", "fig8_ucb_per_pitch.png"} <= {p.name for p in (tmp_path / "run").iterdir()}
    assert [b["food"] for b in summary["learners"]["linucb"]["blocks"]] == ["banana", "grape", "banana"]
    ucb = summary["fig8"]["success_ucb_per_pitch"]
    assert set(ucb) == {"VS", "TV", "TA"} and all(len(v) == 3 for v in ucb.values())


@pytest.mark.slow
def test_an_interrupted_run_resumes_from_its_finished_trials(run_a, tiny_checkpoint, best_sets_file,
                                                             tmp_path, monkeypatch):
    import biteband_sim.online.experiment as experiment
    from biteband_sim.online.trial import run_trial

    def interrupted(job):
        if job.learner == "linucb":
            raise KeyboardInterrupt
        return run_trial(job)

    out = tmp_path / "run"
    monkeypatch.setattr(experiment, "run_trial", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run_experiment(_config(tiny_checkpoint, best_sets_file), out, workers=1, progress=False)
    assert [p.name for p in (out / "trials").iterdir()] == ["greedy-seed000.pkl"]
    assert not (out / "attempts.parquet").exists()

    def only_linucb(job):
        assert job.learner == "linucb", "a finished trial was run again"
        return run_trial(job)

    monkeypatch.setattr(experiment, "run_trial", only_linucb)
    # Written by other code: refused, unless resume_any_code (then config.json names that code).
    cfg = json.loads((out / "config.json").read_text())
    other = {**cfg["code"], "source_sha256": "ab" * 32}
    (out / "config.json").write_text(json.dumps({**cfg, "code": other}))
    from biteband_sim.online.errors import RunFolderError

    with pytest.raises(RunFolderError, match="written by other code"):
        run_experiment(_config(tiny_checkpoint, best_sets_file), out, workers=1, progress=False,
                       resume=True)
    summary = run_experiment(_config(tiny_checkpoint, best_sets_file), out, workers=1,
                             progress=False, resume=True, resume_any_code=True)
    assert summary["timing"]["resumed_trials"] == 1
    assert not (out / "trials").exists()
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["code"] == code_identity().to_json_dict() and cfg["resumed_from_code"] == [other]

    def strip(rows):
        return [{k: v for k, v in r.items() if k not in WALL_TIME_COLUMNS} for r in rows]

    assert strip(read_attempts(out / "attempts.parquet")) == \
        strip(read_attempts(run_a[0] / "attempts.parquet"))
    # Resuming a finished run does no work and returns its summary.
    monkeypatch.setattr(experiment, "run_trial", None)
    again = run_experiment(_config(tiny_checkpoint, best_sets_file), out, workers=1,
                           progress=False, resume=True)
    assert again == json.loads((out / "summary.json").read_text())


def _same_run_folder(out, reference):
    """The same files (no trials/, no temp file), attempts (wall times aside), summary (timing
    aside), config (the command line aside) and figures."""
    def files(root):
        return sorted(str(p.relative_to(root)) for p in root.rglob("*"))

    def without(path, key):
        return {k: v for k, v in json.loads(path.read_text()).items() if k != key}

    def strip(rows):
        return [{k: v for k, v in r.items() if k not in WALL_TIME_COLUMNS} for r in rows]

    assert files(out) == files(reference)
    assert strip(read_attempts(out / "attempts.parquet")) == \
        strip(read_attempts(reference / "attempts.parquet"))
    assert without(out / "summary.json", "timing") == without(reference / "summary.json", "timing")
    assert without(out / "config.json", "command") == without(reference / "config.json", "command")
    for png in out.glob("*.png"):
        assert png.read_bytes() == (reference / png.name).read_bytes()


def _kill_after_the_first_trial(kill_when, argv, out):
    kill_when(argv, lambda: any((out / "trials").glob("*.pkl")))
    assert len(list((out / "trials").glob("*.pkl"))) == 1
    assert not (out / "attempts.parquet").exists() and not (out / "summary.json").exists()


@pytest.mark.slow
def test_an_experiment_1_whose_driver_is_killed_resumes_to_the_undisturbed_run_folder(
        run_a, tiny_checkpoint, best_sets_file, tmp_path, kill_when, capsys):
    out = tmp_path / "run"
    argv = ["exp1", "--cycles", "1", "--learners", "greedy,linucb", "--seeds", "1",
            "--checkpoint", str(tiny_checkpoint), "--best-sets", str(best_sets_file),
            "--out", str(out), "--no-progress", "--json"]
    _kill_after_the_first_trial(kill_when, argv, out)
    for debris in (out / ".summary.json.x1.tmp", out / "trials" / ".linucb-seed000.pkl.x2.tmp"):
        debris.write_text("{")  # as if killed mid-way through an atomic write: removed on resume
    assert main([*argv, "--resume"]) == 0
    assert json.loads(capsys.readouterr().out)["timing"]["resumed_trials"] == 1
    _same_run_folder(out, run_a[0])


@pytest.mark.slow
def test_an_experiment_2_whose_driver_is_killed_resumes_to_the_undisturbed_run_folder(
        tiny_checkpoint, best_sets_file, tmp_path, kill_when, capsys):
    logged = _logged(tmp_path, 60)
    argv = ["exp2", "--food", "banana", "--blocks", "1,1,1", "--learners", "greedy,linucb",
            "--linucb-alphas", "none", "--seeds", "1", "--checkpoint", str(tiny_checkpoint), "--logged", str(logged),
            "--best-sets", str(best_sets_file), "--no-progress", "--json", "--out"]
    out = tmp_path / "run"
    _kill_after_the_first_trial(kill_when, [*argv, str(out)], out)
    assert main([*argv, str(out), "--resume"]) == 0
    assert json.loads(capsys.readouterr().out)["timing"]["resumed_trials"] == 1
    assert main([*argv, str(tmp_path / "whole")]) == 0
    _same_run_folder(out, tmp_path / "whole")


def test_exp2_blocks_take_three_counts(capsys):
    assert main(["exp2", "--food", "banana", "--blocks", "20,5"]) == 2
    assert "--blocks takes 3 integers >= 1 (e.g. 20,5,5), got '20,5'" in capsys.readouterr().err
    assert main(["exp2", "--food", "kiwi", "--blocks", "1,1,1"]) == 2
    assert "unknown Experiment 2 food 'kiwi'" in capsys.readouterr().err


@pytest.mark.slow
def test_experiment_2_pretrains_each_learner_once_and_its_table_is_the_one_worker_table(
        tiny_checkpoint, best_sets_file, tmp_path, monkeypatch):
    from biteband_sim.online import experiment as experiment_module
    from biteband_sim.online.config import exp2_config

    cfg = exp2_config("banana", blocks=(("banana", 1), ("grape", 1), ("banana", 1)),
                      learners=("greedy", "linucb"), linucb_alphas=(), seeds=2,
                      checkpoint=str(tiny_checkpoint), logged=str(_logged(tmp_path, 60)),
                      best_sets=str(best_sets_file))
    made = []
    real_map = experiment_module.map_trials

    def recording_map(fn, items, *args, **kwargs):
        if fn is experiment_module.run_pretraining:
            made.extend((job.learner, Path(job.pretrain_store).name) for job in items)
        return real_map(fn, items, *args, **kwargs)

    monkeypatch.setattr(experiment_module, "map_trials", recording_map)
    run_experiment(cfg, tmp_path / "two", workers=2, progress=False)
    assert made == [("greedy", "greedy.pkl"), ("linucb", "linucb.pkl")]
    assert not (tmp_path / "two" / "trials").exists()  # the stored fits go with the trials
    run_experiment(cfg, tmp_path / "one", workers=1, progress=False)
    _same_run_folder(tmp_path / "two", tmp_path / "one")


def test_a_resumed_run_leaves_the_stores_already_on_disk_to_its_trials(tmp_path, monkeypatch):
    from types import SimpleNamespace

    from biteband_sim.online import experiment as experiment_module

    kept = tmp_path / "greedy.pkl"
    kept.write_bytes(b"a fit")
    jobs = [SimpleNamespace(learner=name, pretrain_store=str(tmp_path / f"{name}.pkl"))
            for name in ("greedy", "linucb", "greedy")] + \
        [SimpleNamespace(learner="uniform", pretrain_store=None)]
    made = []
    monkeypatch.setattr(experiment_module, "map_trials",
                        lambda fn, items, *a, **k: made.extend(j.learner for j in items))
    experiment_module._pretrain_first(SimpleNamespace(experiment="exp2"), jobs, 2, False, None)
    assert made == ["linucb"]
    kept.unlink()
    made.clear()
    experiment_module._pretrain_first(SimpleNamespace(experiment="exp2"), jobs, 2, False, None)
    assert made == ["greedy", "linucb"]


def test_the_posthoc_learner_loads_linucbs_stored_pretraining_and_full_fits_share_one(tmp_path):
    from biteband_sim.online import experiment as experiment_module
    from biteband_sim.online.config import exp2_config
    from biteband_sim.online.trial_cache import TrialCache

    cache = TrialCache(tmp_path, "key")
    kw = {"checkpoint": "c.pt", "logged": "l.npz", "best_sets": "b.json"}
    bandit = exp2_config("banana", learners=("linucb", "posthoc"), linucb_alphas=(), **kw)
    store = experiment_module._pretrain_store
    assert store(bandit, cache, "posthoc") == store(bandit, cache, "linucb") == \
        str(tmp_path / "trials" / "pretrain" / "linucb.pkl")
    full = exp2_config("banana", learners=("greedy", "lints"), warm_start="full", **kw)
    assert store(full, cache, "greedy") == store(full, cache, "lints") == \
        str(tmp_path / "trials" / "pretrain" / "full.pkl")
    assert store(exp1_config(), cache, "greedy") is None
