"""A seed is an integer >= 0: what ``check_seed`` accepts and how it refuses the rest."""

from __future__ import annotations

import numpy as np
import pytest

from biteband_sim.errors import ConfigError
from biteband_sim.seed import check_seed


@pytest.mark.parametrize("seed", [0, 7, 2**64, np.int64(3), np.uint32(5)])
def test_integers_from_zero_up_are_seeds(seed):
    got = check_seed(seed)
    assert got == int(seed) and type(got) is int
    np.random.SeedSequence(got)  # what every generator here is drawn from takes it


@pytest.mark.parametrize("seed", [-1, np.int64(-5)])
def test_a_negative_seed_is_refused_naming_the_valid_range(seed):
    with pytest.raises(ConfigError, match=r"^seed must be an integer >= 0, got -\d+$"):
        check_seed(seed)
    with pytest.raises(ValueError):  # what numpy would have raised, deep inside a world
        np.random.SeedSequence(int(seed))


@pytest.mark.parametrize("seed", [True, 1.0, "3", None])
def test_a_seed_that_is_not_an_integer_is_refused(seed):
    with pytest.raises(ConfigError, match="integer >= 0"):
        check_seed(seed)


def test_the_message_names_the_argument():
    with pytest.raises(ConfigError, match="^study seed must"):
        check_seed(-2, "study seed")


def test_seed_arg_parses_a_seed_and_refuses_the_rest_as_a_usage_error(capsys):
    import argparse

    from biteband_sim.seed import seed_arg

    parser = argparse.ArgumentParser(prog="bench")
    parser.add_argument("--seed", type=seed_arg, default=0)
    assert parser.parse_args(["--seed", "12"]).seed == 12
    for bad in ("-1", "1.5", "x"):
        with pytest.raises(SystemExit) as exc:
            parser.parse_args(["--seed", bad])
        assert exc.value.code == 2
        assert f"argument --seed: must be an integer >= 0, got '{bad}'" in capsys.readouterr().err
