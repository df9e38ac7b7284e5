"""Importing biteband_sim.envs registers biteband/BiteAcquisition-v0 with Gymnasium."""

import gymnasium
from gymnasium.envs.registration import load_env_creator

import biteband_sim.envs
from biteband_sim.envs.registration import ENTRY_POINT, ENV_ID, register_envs


def test_the_id_is_registered_on_import():
    assert biteband_sim.envs.ENV_ID == ENV_ID == "biteband/BiteAcquisition-v0"
    assert gymnasium.spec(ENV_ID).entry_point == ENTRY_POINT


def test_the_entry_point_is_the_environment_class():
    assert load_env_creator(ENTRY_POINT) is biteband_sim.envs.BiteAcquisitionEnv


def test_registering_again_keeps_the_one_spec():
    spec = gymnasium.spec(ENV_ID)
    register_envs()
    assert gymnasium.spec(ENV_ID) is spec


def test_make_builds_the_environment_without_a_world():
    env = gymnasium.make(ENV_ID, foods="carrot", seed=3)
    try:
        assert isinstance(env.unwrapped, biteband_sim.envs.BiteAcquisitionEnv)
        assert env.unwrapped.config.foods == ("carrot",)
        assert env.unwrapped._worlds is None  # worlds are built by reset()
    finally:
        env.close()
