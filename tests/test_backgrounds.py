"""One list of background names, shared by the scene, the real-robot data and the CLIs."""

import pytest

from biteband_sim.backgrounds import BACKGROUNDS, check_background
from biteband_sim.calibration import BACKGROUNDS as REAL_BACKGROUNDS
from biteband_sim.errors import InvalidChoice
from biteband_sim.scene import background as scene_background


def test_the_scene_and_the_real_data_name_the_same_backgrounds():
    assert BACKGROUNDS == ("isolated", "wall", "lettuce")
    assert scene_background.BACKGROUNDS is BACKGROUNDS and REAL_BACKGROUNDS is BACKGROUNDS


def test_an_unknown_background_is_refused_naming_the_valid_ones():
    assert check_background("wall") == "wall"
    with pytest.raises(InvalidChoice, match="unknown background 'moon'; valid: isolated, wall, lettuce"):
        check_background("moon")
