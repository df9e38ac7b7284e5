"""A bad environment argument fails at construction, naming what is valid."""

from pathlib import Path

import pytest

from biteband_sim.envs.config import EnvConfig, check_foods
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.foods import FOOD_NAMES

CHECKPOINT = str(Path(__file__).resolve().parents[2] / "models" / "spanet_no_banana.pt")


def test_the_defaults_are_every_food_on_the_bare_plate_as_crops():
    cfg = EnvConfig()
    assert cfg.foods == FOOD_NAMES and cfg.background == "isolated"
    assert cfg.observation == "crop" and cfg.food_order == "random" and cfg.checkpoint is None


def test_one_food_name_is_one_food():
    assert check_foods("carrot") == ("carrot",)
    assert check_foods(["banana", "carrot"]) == ("banana", "carrot")


def test_an_unknown_food_names_the_modelled_ones():
    with pytest.raises(InvalidChoice, match="unknown food 'pizza'; valid: .*carrot"):
        EnvConfig(foods=("carrot", "pizza"))


def test_no_food_or_a_repeated_one_is_refused():
    with pytest.raises(ConfigError, match="at least one food"):
        EnvConfig(foods=())
    with pytest.raises(ConfigError, match="repeat"):
        EnvConfig(foods=("carrot", "carrot"))


@pytest.mark.parametrize(("field", "value", "valid"), [
    ("background", "moon", "isolated, wall, lettuce"),
    ("observation", "pixels", "crop, context"),
    ("food_order", "shuffled", "random, cycle"),
])
def test_an_unknown_choice_names_the_valid_ones(field, value, valid):
    with pytest.raises(InvalidChoice, match=f"valid: {valid}"):
        EnvConfig(**{field: value})


def test_context_needs_a_checkpoint_file():
    with pytest.raises(ConfigError, match="needs checkpoint=PATH"):
        EnvConfig(observation="context")
    with pytest.raises(ConfigError, match="is not a file"):
        EnvConfig(observation="context", checkpoint="models/none.pt")


def test_a_checkpoint_without_context_is_refused():
    with pytest.raises(ConfigError, match="only used with observation='context'"):
        EnvConfig(checkpoint=CHECKPOINT)


def test_stuck_discards_is_a_positive_integer():
    with pytest.raises(ConfigError, match="stuck_discards"):
        EnvConfig(stuck_discards=0)
