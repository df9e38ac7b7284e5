"""``BiteAcquisitionEnv``: the skewering problem as a Gymnasium environment, one attempt a step.

A contextual bandit as one-step episodes. ``reset()`` draws a food (see ``EnvConfig.food_order``),
moves the arm to the view pose over that food's plate and perceives its current item (the wrist
camera: render, detect, crop); ``step(action)`` runs one skewering attempt with ``ACTIONS[action]``
on what was perceived, and the episode terminates.

- Observation: the (4, 144, 144) float32 RGBD crop, or with ``observation="context"`` the
  featurizer's phi(x) (``envs.observation``). The terminal observation of ``step`` is a copy of
  the one the action was chosen on; the next item is perceived by the next ``reset()``.
- Action: ``Discrete(6)`` in the project's order, ``actions.ACTIONS``: 0 VS-0, 1 VS-90, 2 TV-0,
  3 TV-90, 4 TA-0, 5 TA-90 (a name such as ``"TA-90"`` is accepted too).
- Reward: 1.0 for ``Outcome.SUCCESS``, 0.0 for ``Outcome.FAILURE`` and 0.0 for
  ``Outcome.DISCARDED`` (fewer than 2 tines touched the item, a planning or sensor error, or an
  undetected item: the experiments do not count such an attempt), with ``info["discarded"]``
  True, so an agent can leave it out of its learning as the paper does.
- Worlds persist as in the experiments (``online.worlds.FoodWorlds``): each food keeps its plate
  and item; a failed item stays wherever it ended, a success (or an item off the plate) brings a
  fresh one, and ``stuck_discards`` discards in a row re-place it on a fresh plate.
- Seeding: ``reset(seed=s)`` seeds ``np_random`` (the food draws) and rebuilds every world from
  ``s``: food f's worlds are those of trial 0 of an experiment run with ``--seed s``
  (``online.seeding.world_seed``). The constructor's ``seed`` is used by the first ``reset()``
  that gives none; with neither, the worlds' seed is drawn from ``np_random``. Same seed and
  actions, same observations, rewards and infos.
- Render: ``render_mode="rgb_array"`` returns the wrist camera's (360, 640, 3) uint8 colour image
  that the last observation was cropped from.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from biteband_sim.actions import ACTIONS, parse_action
from biteband_sim.envs.config import EnvConfig, check_foods
from biteband_sim.envs.observation import make_encoder
from biteband_sim.envs.requirement import import_gymnasium
from biteband_sim.envs.schedule import draw_food
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.online.worlds import FoodWorlds
from biteband_sim.perception.context import PerceivedContext
from biteband_sim.primitives.types import Outcome
from biteband_sim.runner.attempt import AttemptConfig, AttemptRecord
from biteband_sim.seed import check_seed

gymnasium = import_gymnasium()

RENDER_MODES: tuple[str, ...] = ("rgb_array",)
RENDER_FPS = 1  # one perceived frame per episode
SEED_SPAN = 2**32  # worlds' root seed drawn from np_random when no seed is given
TRIAL_INDEX = 0  # the env's worlds are an experiment's first trial's


def reward_of(outcome: Outcome) -> float:
    """1.0 for a success, 0.0 for a failure or a discarded attempt."""
    return 1.0 if outcome is Outcome.SUCCESS else 0.0


def check_action(action: Any) -> int:
    """``action`` as an id 0..5 (an integer, numpy's included, or a strategy's name such as
    ``"TA-90"``; ``actions.parse_action``).

    Raises:
        InvalidChoice: naming every valid id and name.
    """
    return parse_action(action).action_id


@dataclass(frozen=True)
class _Episode:
    """The item perceived by ``reset()``, waiting for its one action."""

    food: str
    item: int
    sim: Any  # the food's runner.simulator.Simulator
    context: PerceivedContext


def step_info(episode: _Episode, record: AttemptRecord, replaced: str) -> dict[str, Any]:
    """The ``info`` of a step: outcome (its string), reason, food, discarded, and how the item
    fared; only values that the seed fixes (no wall-clock time)."""
    return {
        "outcome": record.outcome.value, "reason": record.reason, "food": episode.food,
        "discarded": record.outcome is Outcome.DISCARDED, "action_name": record.action,
        "item": episode.item, "replaced": replaced, "tines_touched": int(record.tines_touched),
        "tines_pierced": int(record.tines_pierced), "peak_force_n": float(record.peak_force_n),
        "world_seed": int(episode.sim.seed),
    }


def reset_info(episode: _Episode, background: str) -> dict[str, Any]:
    """The ``info`` of a reset: which food and item, whether the camera found it."""
    return {"food": episode.food, "item": episode.item, "detected": bool(episode.context.detected),
            "background": background, "world_seed": int(episode.sim.seed)}


class BiteAcquisitionEnv(gymnasium.Env):
    """One skewering attempt per step, on the foods of ``config`` (module docstring).

    Args:
        foods: food names (a name, or several; None: all of ``foods.FOOD_NAMES``).
        seed: the seed of the first ``reset()`` that gives none (None: drawn).
        background: ``backgrounds.BACKGROUNDS``; default the bare plate, "isolated".
        observation: "crop" or "context" (then ``checkpoint``: a featurizer checkpoint's path).
        food_order: "random" (drawn with ``np_random``) or "cycle" (in the order of ``foods``).
        render_mode: None or "rgb_array".
        attempt_config: the attempts' parameters (default ``AttemptConfig()``).

    Raises:
        InvalidChoice: an unknown food, background, observation, food order or render mode.
        ConfigError: a bad seed; "context" without a checkpoint file; no foods.
    """

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": RENDER_FPS}

    def __init__(self, foods: str | Iterable[str] | None = None, seed: int | None = None,
                 background: str = "isolated", observation: str = "crop",
                 checkpoint: str | Path | None = None, food_order: str = "random",
                 render_mode: str | None = None,
                 attempt_config: AttemptConfig | None = None) -> None:
        self.config = EnvConfig(foods=check_foods(foods), background=background,
                                observation=observation, checkpoint=checkpoint,
                                food_order=food_order)
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise InvalidChoice("render mode", render_mode, (None, *RENDER_MODES))
        self.render_mode = render_mode
        self.attempt_config = attempt_config or AttemptConfig()
        self._pending_seed = None if seed is None else check_seed(seed)
        self._encoder = make_encoder(self.config)
        self.observation_space = self._encoder.space
        self.action_space = gymnasium.spaces.Discrete(len(ACTIONS))
        self._worlds: FoodWorlds | None = None
        self._turn = 0
        self._episode: _Episode | None = None
        self._last_sim: Any = None

    # -- episodes ------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Perceive the next episode's item. ``options={"food": name}`` picks the food (one of
        ``foods``) instead of drawing it.

        Raises:
            ConfigError: a bad seed. InvalidChoice: an ``options`` food not among ``foods``.
        """
        if seed is None and self._pending_seed is not None:
            seed = self._pending_seed
        self._pending_seed = None
        seed = None if seed is None else check_seed(seed)
        super().reset(seed=seed)
        if seed is not None or self._worlds is None:
            self._new_worlds(seed)
        food = self._episode_food(options)
        assert self._worlds is not None
        sim = self._worlds.sim(food)
        item = self._worlds.item_index(food)
        self._episode = _Episode(food, item, sim, sim.observe_context())
        self._last_sim = sim
        return self._encoder.encode(self._episode.context), reset_info(self._episode,
                                                                       self.config.background)

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Run one attempt of ``action`` on the item ``reset()`` perceived; the episode ends.

        Raises:
            InvalidChoice: an action that is not 0..5 (or a strategy's name).
            ConfigError: no episode is open (call ``reset()`` first).
        """
        action_id = check_action(action)
        episode = self._episode
        if episode is None:
            raise ConfigError("no open episode: call reset() before step() (each episode is "
                              "one attempt)")
        assert self._worlds is not None
        self._episode = None
        record = episode.sim.attempt(ACTIONS[action_id], context=episode.context)
        replaced = self._worlds.after_attempt(episode.food, record)
        observation = self._encoder.encode(episode.context)
        return (observation, reward_of(record.outcome), True, False,
                step_info(episode, record, replaced))

    def render(self) -> np.ndarray | None:
        """The wrist camera's (360, 640, 3) uint8 colour frame of the last observation (a copy),
        with ``render_mode="rgb_array"``; None without a render mode or before any reset."""
        if self.render_mode is None or self._last_sim is None:
            return None
        perception = self._last_sim.last_perception
        return None if perception is None else np.array(perception.frame.rgb, dtype=np.uint8)

    def close(self) -> None:
        """Free every world's renderer."""
        if self._worlds is not None:
            self._worlds.close()
        super().close()

    # -- internals -----------------------------------------------------------------------------
    def _new_worlds(self, seed: int | None) -> None:
        """Fresh worlds of root seed ``seed`` (None: drawn from ``np_random``)."""
        if self._worlds is not None:
            self._worlds.close()
        root = int(self.np_random.integers(SEED_SPAN)) if seed is None else seed
        self._worlds = FoodWorlds(root, TRIAL_INDEX, self.config.stuck_discards,
                                  background=self.config.background, make_sim=self._make_sim)
        self._turn = 0
        self._last_sim = None

    def _make_sim(self, food: str, seed: int) -> Any:
        from biteband_sim.runner.simulator import Simulator  # mujoco: only when a world is built

        return Simulator(food, seed, self.attempt_config, background=self.config.background)

    def _episode_food(self, options: dict[str, Any] | None) -> str:
        foods = self.config.foods
        chosen = (options or {}).get("food")
        if chosen is not None:
            if chosen not in foods:
                raise InvalidChoice("food", chosen, foods)
        else:
            chosen = draw_food(foods, self.config.food_order, self.np_random, self._turn)
        self._turn += 1
        return chosen


__all__ = ["BiteAcquisitionEnv", "RENDER_MODES", "check_action", "reset_info", "reward_of",
           "step_info"]
