"""What a calibration evaluates at each point: a model from parameters to simulated cell counts.

``CellModel.simulate(params, keys, scratch)`` returns, for every cell key (food, background,
action), the simulated ``(successes, counted attempts)`` at ``params``. The physics runs behind
it in ``physics_model.PhysicsModel``; ``SyntheticModel`` is a cheap stand-in with the same
interface (a function from parameters to per-cell success probabilities, sampled binomially
from a seed) that tests the fitting and cross-validation code fast and deterministically.

Both use common random numbers: the same trial of the same cell draws the same random numbers
at every point, so the differences between points are the parameters', not noise.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from biteband_sim.errors import ConfigError
from biteband_sim.fitting.cells import CellKey
from biteband_sim.runner.physics_params import PhysicsParams
from biteband_sim.seed import check_seed


class CellModel(Protocol):
    """Simulated cell counts as a function of the physics parameters."""

    @property
    def identity(self) -> dict[str, object]:
        """What, besides the parameters, determines the counts (a study's identity holds it)."""
        ...

    def simulate(self, params: PhysicsParams, keys: Sequence[CellKey],
                 scratch: Path | None = None) -> dict[CellKey, tuple[int, int]]:
        """``{key: (successes, counted)}`` for every key; ``scratch``: a folder where an
        interrupted evaluation keeps its finished trials (the same call resumes them)."""
        ...


ProbabilityFn = Callable[[PhysicsParams, CellKey], float]


@dataclass(frozen=True)
class SyntheticModel:
    """``trials`` Bernoulli draws per cell with probability ``probability(params, key)``.

    Trial ``t`` of a cell succeeds when its uniform draw ``u[t] < p``; the draws depend on the
    seed and the cell only (common random numbers). Nothing is discarded.

    Attributes:
        probability: the success probability of a cell at a point, in [0, 1].
        trials: attempts per cell.
        seed: the seed of the draws.
        name: what the identity records of the function.
    """

    probability: ProbabilityFn
    trials: int = 30
    seed: int = 0
    name: str = "synthetic"

    def __post_init__(self) -> None:
        check_seed(self.seed)
        if self.trials < 1:
            raise ConfigError(f"trials must be >= 1, got {self.trials}")

    @property
    def identity(self) -> dict[str, object]:
        return {"model": self.name, "trials": self.trials, "seed": self.seed}

    def uniforms(self, key: CellKey) -> np.ndarray:
        """The cell's draws, (trials,), the same at every point."""
        cell = zlib.crc32("/".join(key).encode())
        return np.random.default_rng([self.seed, cell]).random(self.trials)

    def simulate(self, params: PhysicsParams, keys: Sequence[CellKey],
                 scratch: Path | None = None) -> dict[CellKey, tuple[int, int]]:
        out = {}
        for key in keys:
            p = float(self.probability(params, key))
            if not 0.0 <= p <= 1.0:
                raise ConfigError(f"probability of {'/'.join(key)} must be in [0, 1], got {p}")
            out[key] = (int(np.sum(self.uniforms(key) < p)), self.trials)
        return out


__all__ = ["CellModel", "ProbabilityFn", "SyntheticModel"]
