"""The environment: one attempt per step, rewards 1 / 0, infos that say what happened, seeded."""

import warnings
from pathlib import Path
from types import SimpleNamespace

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

from biteband_sim.actions import ACTIONS
from biteband_sim.envs import ENV_ID, BiteAcquisitionEnv
from biteband_sim.envs.bite_acquisition import check_action, reward_of, step_info
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.perception.context import undetected_context
from biteband_sim.primitives.types import Outcome
from biteband_sim.runner.attempt import AttemptRecord

CHECKPOINT = str(Path(__file__).resolve().parents[2] / "models" / "spanet_no_banana.pt")


def _record(outcome: str, reason: str, tines: int) -> AttemptRecord:
    return AttemptRecord(food="carrot", action="TA-0", action_id=4, seed=9, attempt_index=0,
                         outcome=outcome, reason=reason, tines_touched=tines, tines_pierced=0,
                         peak_force_n=1.5, food_mass_kg=0.01, hold_force_n=0.0, sim_time_s=2.0,
                         wall_time_s=0.3, physics_steps=1000, item_replaced=False)


# -- without a world -----------------------------------------------------------------------------
def test_a_success_earns_1_a_failure_or_a_discarded_attempt_0():
    assert reward_of(Outcome.SUCCESS) == 1.0
    assert reward_of(Outcome.FAILURE) == 0.0 and reward_of(Outcome.DISCARDED) == 0.0


def test_the_info_of_a_discarded_attempt_says_so_and_carries_no_wall_time():
    episode = SimpleNamespace(food="carrot", item=2, sim=SimpleNamespace(seed=9),
                              context=undetected_context("isolated"))
    info = step_info(episode, _record("discarded", "missed", 1), "")
    assert info["discarded"] is True and info["outcome"] == "discarded"
    assert info["reason"] == "missed" and info["food"] == "carrot" and info["item"] == 2
    assert info["action_name"] == "TA-0" and info["world_seed"] == 9
    assert "wall_time_s" not in info
    assert step_info(episode, _record("failure", "not_lifted", 3), "")["discarded"] is False


@pytest.mark.parametrize(("action", "action_id"), [(0, 0), (np.int64(5), 5), ("TV-90", 3)])
def test_an_action_is_an_id_of_the_projects_order_or_its_name(action, action_id):
    assert check_action(action) == action_id


@pytest.mark.parametrize("action", [6, -1, 2.5, True, "XX-0", np.array([1])])
def test_a_bad_action_names_the_valid_ones(action):
    with pytest.raises(InvalidChoice, match="valid: 0 VS-0, 1 VS-90, 2 TV-0"):
        check_action(action)


def test_the_spaces_are_six_actions_and_the_rgbd_crop():
    env = BiteAcquisitionEnv(foods="carrot")
    assert env.action_space == gymnasium.spaces.Discrete(6)
    assert env.observation_space.shape == (4, 144, 144)
    assert env.observation_space.dtype == np.float32


@pytest.mark.parametrize(("kwargs", "error", "match"), [
    ({"foods": "pizza"}, InvalidChoice, "unknown food 'pizza'"),
    ({"background": "moon"}, InvalidChoice, "valid: isolated, wall, lettuce"),
    ({"seed": -1}, ConfigError, "integer >= 0"),
    ({"observation": "context"}, ConfigError, "needs checkpoint=PATH"),
])
def test_bad_arguments_raise_the_projects_errors(kwargs, error, match):
    with pytest.raises(error, match=match):
        gymnasium.make(ENV_ID, **kwargs)


def test_an_unknown_render_mode_names_the_valid_ones():
    with pytest.raises(InvalidChoice, match="valid: None, rgb_array"):
        BiteAcquisitionEnv(foods="carrot", render_mode="human")


def test_step_before_reset_is_refused():
    with pytest.raises(ConfigError, match="call reset"):
        BiteAcquisitionEnv(foods="carrot").step(0)


def test_an_options_food_must_be_one_of_the_foods():
    env = BiteAcquisitionEnv(foods="carrot")
    with pytest.raises(InvalidChoice, match="unknown food 'banana'; valid: carrot"):
        env.reset(seed=0, options={"food": "banana"})


# -- with worlds ---------------------------------------------------------------------------------
def _episodes(env, n: int, **reset):
    out = []
    for k in range(n):
        obs, info = env.reset(**(reset if k == 0 else {}))
        frame = env.render()
        obs_end, reward, terminated, truncated, step = env.step(2)
        out.append((obs, info, frame, obs_end, reward, terminated, truncated, step))
    return out


@pytest.mark.slow
def test_it_passes_gymnasiums_env_checker_without_a_warning():
    env = gymnasium.make(ENV_ID, foods="carrot", seed=1)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            check_env(env.unwrapped)
    finally:
        env.close()


@pytest.mark.slow
def test_the_same_seed_gives_the_same_episodes_and_the_constructors_seed_is_the_first():
    envs = [gymnasium.make(ENV_ID, foods=("banana", "carrot"), food_order="cycle", seed=7,
                           render_mode="rgb_array"),
            gymnasium.make(ENV_ID, foods=("banana", "carrot"), food_order="cycle",
                           render_mode="rgb_array")]
    try:
        a, b = _episodes(envs[0], 2), _episodes(envs[1], 2, seed=7)
    finally:
        for env in envs:
            env.close()
    assert [e[1]["food"] for e in a] == ["banana", "carrot"]
    for ea, eb in zip(a, b, strict=True):
        obs, info, frame, obs_end, reward, terminated, truncated, step = ea
        np.testing.assert_array_equal(obs, eb[0])
        np.testing.assert_array_equal(frame, eb[2])
        assert info == eb[1] and step == eb[7] and reward == eb[4]
        np.testing.assert_array_equal(obs_end, obs)  # the terminal observation: the item acted on
        assert frame.shape == (360, 640, 3) and frame.dtype == np.uint8
        assert terminated is True and truncated is False and reward in (0.0, 1.0)
        assert reward == (step["outcome"] == "success")
        assert step["discarded"] == (step["outcome"] == "discarded")


@pytest.mark.slow
def test_it_runs_as_two_environments_in_separate_processes_one_attempt_a_step():
    envs = gymnasium.make_vec(ENV_ID, num_envs=2, vectorization_mode="async", foods="carrot",
                              vector_kwargs={"context": "spawn",
                                             "autoreset_mode": AutoresetMode.SAME_STEP})
    try:
        obs, info = envs.reset(seed=[3, 4])
        assert obs.shape == (2, 4, 144, 144) and list(info["food"]) == ["carrot", "carrot"]
        assert info["world_seed"][0] != info["world_seed"][1]
        for actions in ([0, 5], [1, 2]):
            obs, reward, terminated, truncated, info = envs.step(np.array(actions))
            assert terminated.all() and not truncated.any() and reward.shape == (2,)
            assert obs.shape == (2, 4, 144, 144)  # the next items, perceived by the autoreset
            assert set(info["final_info"]["outcome"]) <= {"success", "failure", "discarded"}
            assert list(info["final_info"]["action_name"]) == [ACTIONS[a].name for a in actions]
    finally:
        envs.close()


@pytest.mark.slow  # loads a featurizer checkpoint (torch)
def test_the_context_observation_is_the_featurizers_phi():
    env = gymnasium.make(ENV_ID, foods="carrot", observation="context", checkpoint=CHECKPOINT)
    try:
        obs, info = env.reset(seed=0)
        assert obs.shape == (2048,) and obs.dtype == np.float32 and obs in env.observation_space
        assert info["detected"] is True
    finally:
        env.close()
