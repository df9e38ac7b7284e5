import argparse
import json

import pytest

from biteband_sim.bandit.cli import register


def _main(argv):
    parser = argparse.ArgumentParser(prog="biteband")
    register(parser.add_subparsers(required=True))
    args = parser.parse_args(argv)
    return args.func(args)


@pytest.mark.slow
def test_tune_writes_json_and_figures(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "run"
    code = _main(["tune", "--dataset", "synthetic", "--param", "alpha", "--values", "0,0.1",
                  "--seeds", "2", "--horizon", "20", "--json", "--out", str(out)])
    assert code == 0
    payload = json.loads(capsys.readouterr().out)
    assert [r["value"] for r in payload["rows"]] == [0.0, 0.1]
    assert json.loads((out / "results.json").read_text())["rows"] == payload["rows"]
    assert json.loads((out / "config.json").read_text())["param"] == "alpha"
    for name in ("tune_alpha.png", "curves_alpha.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temp files left


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--param", "epsilon", "--values", "1.5"], "epsilon must be in [0, 1)"),
        (["--param", "alpha", "--unseen", "durian"], "valid: apple, banana"),
        (["--param", "alpha", "--values", "x"], "--values must be numbers"),
        (["--param", "alpha", "--dataset", "/nonexistent.npz"], "does not exist"),
        (["--param", "alpha", "--seeds", "0"], "seeds must be an integer >= 1"),
    ],
)
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, argv, message):
    code = _main(["tune", "--dataset", "synthetic", "--out", str(tmp_path), *argv])
    err = capsys.readouterr().err
    assert code == 2
    assert message in err and err.count("\n") == 1


def test_unknown_param_is_an_argparse_error(capsys):
    with pytest.raises(SystemExit) as exc:
        _main(["tune", "--param", "gamma"])
    assert exc.value.code == 2
    assert "lambda" in capsys.readouterr().err
