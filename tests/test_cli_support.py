"""The pieces every ``biteband`` subcommand shares: one-line errors, exit codes, name lists."""

import pytest

from biteband_sim.actions import ACTION_NAMES
from biteband_sim.cli_support import (EXIT_OK, EXIT_USAGE, OneLineParser, action_list, add_seed,
                                      add_workers, choice_list, csv_list, fail)
from biteband_sim.errors import InvalidChoice


def test_fail_prints_one_line_and_returns_the_usage_status(capsys):
    assert fail("unknown food 'durian'; valid: apple", prog="biteband tune") == EXIT_USAGE == 2
    assert capsys.readouterr().err == "biteband tune: error: unknown food 'durian'; valid: apple\n"
    assert EXIT_OK == 0


def test_a_usage_error_is_one_line_with_exit_status_2(capsys):
    parser = OneLineParser(prog="biteband")
    add_seed(parser)
    add_workers(parser)
    with pytest.raises(SystemExit) as exc:
        parser.parse_args(["--seed", "x"])
    assert exc.value.code == EXIT_USAGE
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("biteband: error: argument --seed")
    assert parser.parse_args([]).seed == 0 and parser.parse_args([]).workers == 1


def test_a_list_drops_blanks_and_checks_every_name():
    assert csv_list(" apple, ,banana ") == ("apple", "banana")
    assert choice_list("banana,apple", "food", ("apple", "banana")) == ("banana", "apple")
    assert choice_list(None, "food", ("apple", "banana")) == ("apple", "banana")
    assert choice_list("all", "food", ("apple",), allow_all=True) == ("apple",)
    with pytest.raises(InvalidChoice, match="unknown food 'all'; valid: apple"):
        choice_list("all", "food", ("apple",))


def test_actions_are_taken_by_name_or_id_and_returned_in_table_order():
    assert action_list("ta-90,0") == ("VS-0", "TA-90")
    assert action_list(None) == ACTION_NAMES
    with pytest.raises(InvalidChoice, match="0 VS-0"):
        action_list("XX-0")


@pytest.mark.parametrize("argv, message", [
    (["success-table", "--backend", "dask"], "unknown backend 'dask'; valid: local, ray"),
    (["stress", "--attempts", "1", "--ray-address", "auto"], "a Ray address needs the ray backend"),
    (["collect", "--foods", "apple", "--attempts-per-action", "1", "--out", "x", "--backend", "dask"],
     "unknown backend 'dask'"),
])
def test_a_bad_backend_is_refused_in_one_line_before_anything_runs(argv, message, capsys, tmp_path,
                                                                   monkeypatch):
    from biteband_sim.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(argv) == EXIT_USAGE
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1
    assert not (tmp_path / "x").exists()
