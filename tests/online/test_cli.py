"""``biteband exp2``'s warm-start, rounds and alpha-sweep options: what they build, and the
one-line refusals that name the valid values."""

import json

import pytest

from biteband_sim.cli import main


@pytest.fixture
def built(monkeypatch):
    """The (config, out) ``biteband exp2`` would run, without running it."""
    import biteband_sim.online.experiment as experiment

    seen = {}

    def fake_run(config, out, *args, **kw):
        seen["config"] = config
        return {"config": config.to_dict()}

    monkeypatch.setattr(experiment, "run_experiment", fake_run)
    return seen


def _exp2(*extra, out):
    return main(["exp2", "--food", "banana", "--json", "--no-progress", "--out", str(out), *extra])


def test_exp2_defaults_to_the_bandit_warm_start_and_the_alpha_sweep(built, tmp_path, capsys):
    assert _exp2(out=tmp_path / "o") == 0
    cfg = built["config"]
    assert (cfg.warm_start, cfg.pretrain_rounds) == ("bandit", None)
    assert [n for n in cfg.learners if n.startswith("linucb")] == [
        "linucb", "linucb_a0.1", "linucb_a1", "linucb_a3", "linucb_a10"]
    assert json.loads(capsys.readouterr().out)["config"]["warm_start"] == "bandit"


def test_exp2_takes_the_full_warm_start_rounds_and_other_alphas(built, tmp_path):
    assert _exp2("--warm-start", "full", "--linucb-alphas", "none", out=tmp_path / "o") == 0
    assert built["config"].warm_start == "full" and "linucb_a1" not in built["config"].learners
    assert _exp2("--pretrain-rounds", "2500", "--linucb-alphas", "0.5,2", "--learners", "greedy",
                 out=tmp_path / "p") == 0
    assert built["config"].pretrain_rounds == 2500
    assert built["config"].learners == ("greedy", "linucb_a0.5", "linucb_a2")


@pytest.mark.parametrize("extra, message", [
    (["--warm-start", "ips"], "unknown --warm-start mode 'ips'; valid: bandit, full"),
    (["--pretrain-rounds", "0"], "--pretrain-rounds takes an integer >= 1"),
    (["--pretrain-rounds", "many"], "--pretrain-rounds takes an integer >= 1"),
    (["--warm-start", "full", "--pretrain-rounds", "5"],
     "pretraining rounds apply to the bandit warm start only, not --warm-start full"),
    (["--linucb-alphas", "0.1,x"], "--linucb-alphas takes numbers >= 0 (e.g. 0.01,0.1,1,3,10) or none"),
    (["--linucb-alphas", "-1"], "--linucb-alphas takes numbers >= 0"),
    (["--learners", "linucb_afast"], "unknown learner 'linucb_afast'; valid: greedy"),
])
def test_bad_warm_start_options_are_one_line_and_exit_2(built, extra, message, tmp_path, capsys):
    assert _exp2(*extra, out=tmp_path / "o") == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert "config" not in built
