"""The stress test: many attempts with random foods, strategies, sizes and poses.

Each attempt is watched at every control tick for non-finite state, MuJoCo warnings, an item
that tunnelled through the plate (or, on the lettuce bed, deep into one of the bed's leaves),
and tine tips that ended up inside the plate; a crash (any exception) is caught and counted with its
message. Each attempt is still classified with the simulator's own outcome and reason. The
attempts run on the bare plate unless more backgrounds are named: then each attempt draws one.
"""

from __future__ import annotations

import traceback
from dataclasses import asdict, dataclass, field
from typing import Any

import mujoco
import numpy as np

from biteband_sim.actions import ACTIONS, N_ACTIONS
from biteband_sim.errors import ConfigError
from biteband_sim.evaluation.partial_results import PartialResults, map_resumable
from biteband_sim.foods import FOOD_NAMES
from biteband_sim.primitives.types import Outcome
from biteband_sim.runner.simulator import AttemptConfig, Simulator
from biteband_sim.scene.background import check_background, depth_below_dome_m, in_leaf_frame
from biteband_sim.scene.environment import PLATE_WELL_RADIUS_M
from biteband_sim.scene.fork import tine_tips_in_fork_m
from biteband_sim.seed import check_seed
from biteband_sim.worker_pool import LOCAL, Backend

# A tip or an item centre deeper than this below the plate's surface, inside the well, is in
# the ceramic: contact penetration of a few tenths of a mm is normal, a millimetre is not.
PLATE_PENETRATION_LIMIT_M = 0.001
STRESS_AIM_NOISE_M = 0.004  # poorer perception than the default, to reach odd contacts


@dataclass(frozen=True)
class StressConfig:
    attempts: int
    seed: int = 0
    workers: int = 1
    foods: tuple[str, ...] = FOOD_NAMES
    backgrounds: tuple[str, ...] = ("isolated",)

    def __post_init__(self) -> None:
        if self.attempts < 1 or self.workers < 1:
            raise ConfigError("attempts and workers must be >= 1")
        check_seed(self.seed)
        if not self.backgrounds:
            raise ConfigError("backgrounds must name at least one background")
        for b in self.backgrounds:
            check_background(b)


@dataclass
class StressResult:
    index: int
    food: str
    action: str
    seed: int
    background: str = "isolated"
    outcome: Outcome | None = None  # None: the attempt crashed
    reason: str = ""
    non_finite: bool = False
    warnings: dict[str, int] = field(default_factory=dict)
    item_tunnelled: bool = False
    tines_in_plate: bool = False
    max_tip_depth_m: float = 0.0
    crash: str | None = None

    def to_json_dict(self) -> dict[str, object]:
        """JSON-ready fields; the outcome as its string ("" for a crash)."""
        out = asdict(self)
        out["outcome"] = "" if self.outcome is None else self.outcome.value
        return out

    @classmethod
    def from_json_dict(cls, data: dict[str, Any]) -> StressResult:
        """The result ``to_json_dict`` wrote (as a partial-results file keeps it)."""
        fields = dict(data)
        fields["outcome"] = Outcome(fields["outcome"]) if fields["outcome"] else None
        return cls(**fields)


class _Monitor:
    """Checks the state at every control tick; renders nothing."""

    wants_images = False

    def __init__(self, sim: Simulator) -> None:
        m = sim.model
        self.sim = sim
        n = sim.scene.names
        self._food = m.body(n.food_body).id
        self._fork = m.body(n.fork_body).id
        self._tips_fork = tine_tips_in_fork_m()  # (4, 3)
        self._centre = np.asarray(sim.scene.plate_centre_xy_m)
        self._surface = sim.scene.plate_surface_z_m
        # The lettuce bed's leaves: (geom, its ellipsoid's semi-axes), fixed geoms.
        self._bed: list[tuple[int, tuple[float, float, float]]] = []
        for g in n.soft_support_geoms:
            gid = m.geom(g).id
            a, b, c = (float(v) for v in m.geom_size[gid])
            self._bed.append((gid, (a, b, c)))
        self.non_finite = False
        self.item_tunnelled = False
        self.tines_in_plate = False
        self.max_tip_depth_m = 0.0

    def _in_plate(self, p: np.ndarray, depth_m: float) -> bool:
        inside = np.linalg.norm(p[:2] - self._centre) < PLATE_WELL_RADIUS_M - 0.005
        return bool(inside and p[2] < self._surface - depth_m)

    def log_step(self, data: mujoco.MjData, wrench: np.ndarray, phase: str) -> None:
        if not (np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()
                and np.isfinite(wrench).all()):
            self.non_finite = True
        if self._in_plate(data.xpos[self._food], PLATE_PENETRATION_LIMIT_M) or \
                self._in_bed_leaf(data, data.xpos[self._food]):
            self.item_tunnelled = True
        self.max_tip_depth_m = max(self.max_tip_depth_m, self._deepest_tip_m(data))
        if self.max_tip_depth_m > PLATE_PENETRATION_LIMIT_M:
            self.tines_in_plate = True

    def _in_bed_leaf(self, data: mujoco.MjData, p: np.ndarray) -> bool:
        """The item's centre deeper than the plate's limit below the surface of one of the
        lettuce bed's leaves (a dome that gives a little: a leaf item pressed onto it sinks
        into its soft contact by about a millimetre, as into the plate)."""
        for gid, semi_axes in self._bed:
            depth = depth_below_dome_m(in_leaf_frame(data.geom_xmat[gid], data.geom_xpos[gid], p),
                                       semi_axes)
            if depth is not None and depth > PLATE_PENETRATION_LIMIT_M:
                return True
        return False

    def _deepest_tip_m(self, data: mujoco.MjData) -> float:
        """Deepest tine tip below the plate surface, inside the well [m] (<= 0: none below)."""
        R = data.xmat[self._fork].reshape(3, 3)
        tips = data.xpos[self._fork] + self._tips_fork @ R.T
        inside = np.linalg.norm(tips[:, :2] - self._centre, axis=1) < PLATE_WELL_RADIUS_M - 0.005
        if not inside.any():
            return 0.0
        return float(np.max(self._surface - tips[inside, 2]))

    def log_images(self, *args: object, **kwargs: object) -> None:
        pass

    def log_outcome(self, time_s: float, result: dict[str, object]) -> None:
        pass


def _one(args: tuple[int, int, tuple[str, ...], tuple[str, ...]]) -> StressResult:
    index, study_seed, foods, backgrounds = args
    rng = np.random.default_rng(np.random.SeedSequence(study_seed, spawn_key=(index,)))
    food = foods[int(rng.integers(len(foods)))]
    action = ACTIONS[int(rng.integers(N_ACTIONS))]
    seed = int(rng.integers(2**31))
    # Drawn after the rest, and only when there is a choice: a bare-plate run draws as before.
    background = backgrounds[int(rng.integers(len(backgrounds)))] if len(backgrounds) > 1 \
        else backgrounds[0]
    res = StressResult(index, food, action.name, seed, background)
    try:
        sim = Simulator(food, seed, AttemptConfig(aim_noise_m=STRESS_AIM_NOISE_M), background)
        monitor = _Monitor(sim)
        record = sim.attempt(action, recorder=monitor)
        res.outcome, res.reason = Outcome(record.outcome), record.reason
        res.non_finite = monitor.non_finite
        res.item_tunnelled = monitor.item_tunnelled
        res.tines_in_plate = monitor.tines_in_plate
        res.max_tip_depth_m = monitor.max_tip_depth_m
        res.warnings = sim.warnings()
    except Exception as exc:  # a crash is what this test counts, with its message
        res.crash = f"{type(exc).__name__}: {exc} | {traceback.format_exc(limit=3)[-300:]}"
    return res


def partial_config(config: StressConfig) -> dict[str, object]:
    """What determines the attempts (the worker count does not)."""
    return {k: v for k, v in asdict(config).items() if k != "workers"}


def run_stress(config: StressConfig, progress: bool = True, backend: Backend = LOCAL,
               partial: PartialResults | None = None) -> dict[str, object]:
    """Run the attempts (on ``backend``); return counts and the offending attempts
    (JSON-ready). With ``partial`` (opened), the attempts it holds (keyed by their index) are
    reused and each fresh one is appended to it as it finishes."""
    items = [(i, config.seed, config.foods, config.backgrounds) for i in range(config.attempts)]
    results = map_resumable(_one, items, [str(i) for i in range(config.attempts)], partial,
                            StressResult.to_json_dict, StressResult.from_json_dict,
                            config.workers, "stress", progress, backend)
    bad = [r.to_json_dict() for r in results if r.crash or r.non_finite or r.warnings
           or r.item_tunnelled or r.tines_in_plate or not r.reason]
    outcomes: dict[str, int] = {}
    by_background: dict[str, dict[str, int]] = {b: {} for b in config.backgrounds}
    for r in results:
        key = "crash" if r.outcome is None else r.outcome.value
        outcomes[key] = outcomes.get(key, 0) + 1
        counts = by_background[r.background]
        counts[key] = counts.get(key, 0) + 1
    return {
        "config": asdict(config),
        "attempts": len(results),
        "non_finite": sum(r.non_finite for r in results),
        "mujoco_warnings": sum(bool(r.warnings) for r in results),
        "item_tunnelled": sum(r.item_tunnelled for r in results),
        "tines_in_plate": sum(r.tines_in_plate for r in results),
        "crashes": sum(r.crash is not None for r in results),
        "unclassified": sum(not r.reason for r in results if r.crash is None),
        "outcomes": outcomes,
        "outcomes_by_background": by_background,
        "problems": bad,
    }
