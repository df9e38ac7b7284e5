"""The hyper-parameter sweep of Gordon et al. 2020, Sec. IV-A and Fig. 5, on the DR environment.

For each value of one swept parameter (``lambda``, ``epsilon``, ``alpha`` or ``dim``) and each
seed, it fits ``pi*`` on the unseen foods and runs the relevant policies for ``horizon``
rounds from ``theta = 0`` (or warm-started on the seen foods):

=========  ==========================================  ============================
param      policies run (other parameters at defaults)  figure
=========  ==========================================  ============================
lambda     greedy, epsilon-greedy, LinUCB                pi* loss vs lambda (Fig. 5a)
epsilon    epsilon-greedy (epsilon = 0 is greedy)       cumulative loss (Fig. 5b)
alpha      LinUCB                                        cumulative loss (Fig. 5c)
dim        greedy, epsilon-greedy, LinUCB                pi* loss vs d
=========  ==========================================  ============================

Seeds use common random numbers: seed index ``s`` gets the same environment generator for
every value and policy, so differences between values are not sampling noise of the contexts.
Results are the same for any number of workers.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from biteband_sim.bandit._validate import require_int, require_real
from biteband_sim.bandit.comparator import fit_pi_star
from biteband_sim.bandit.environment import BiteEnvironment, CostSource, pool_costs
from biteband_sim.bandit.epsilon_greedy import EpsilonGreedy, EpsilonGreedyConfig, Greedy
from biteband_sim.bandit.features import project_features
from biteband_sim.bandit.linucb import LinUCB, LinUCBConfig
from biteband_sim.bandit.logged_bites import LoggedDataset
from biteband_sim.bandit.policy import Policy
from biteband_sim.bandit.run import run_policy
from biteband_sim.stats import mean_ci95
from biteband_sim.bandit.warm_start import warm_start
from biteband_sim.errors import ConfigError, InvalidChoice
from biteband_sim.worker_pool import LOCAL, Backend, map_trials

PARAMS: tuple[str, ...] = ("lambda", "epsilon", "alpha", "dim")
DEFAULT_VALUES: dict[str, tuple[float, ...]] = {
    "lambda": (1.0, 10.0, 100.0, 1000.0, 10000.0),
    "epsilon": (0.0, 0.01, 0.05, 0.1, 0.2, 0.4, 0.7),
    "alpha": (0.0, 0.001, 0.01, 0.1, 1.0, 10.0),
    "dim": (2.0, 4.0, 8.0, 16.0, 32.0),
}
DEFAULT_UNSEEN: tuple[str, ...] = ("banana", "apple", "grape")
# The paper's chosen values (Sec. IV-A), the defaults for the parameters not swept.
PAPER_LAMBDA = 100.0
PAPER_EPSILON = 0.1
PAPER_ALPHA = 0.01
_POLICIES_FOR: dict[str, tuple[str, ...]] = {
    "lambda": ("greedy", "epsilon_greedy", "linucb"),
    "epsilon": ("epsilon_greedy",),
    "alpha": ("linucb",),
    "dim": ("greedy", "epsilon_greedy", "linucb"),
}


@dataclass(frozen=True)
class SweepConfig:
    """One sweep.

    Attributes:
        param: one of ``PARAMS``.
        values: the values tried (validated per param: lambda > 0, epsilon in [0, 1),
            alpha >= 0, dim an integer in [1, data set dim]).
        unseen: foods served by the environment (excluded from any warm start).
        seeds: independent runs per value (>= 1).
        horizon: rounds per run (>= 1).
        lam, epsilon, alpha: values of the parameters not swept.
        dim: feature dimension when not swept (None: the data set's).
        cost_source: ``auto`` / ``dr`` / ``full`` (see ``environment.py``).
        warm_start: pre-fit every policy on the seen foods (DR estimate), as Experiment 2.
        base_seed: root of every generator in the sweep (>= 0).
    """

    param: str
    values: tuple[float, ...] = ()
    unseen: tuple[str, ...] = DEFAULT_UNSEEN
    seeds: int = 8
    horizon: int = 150
    lam: float = PAPER_LAMBDA
    epsilon: float = PAPER_EPSILON
    alpha: float = PAPER_ALPHA
    dim: int | None = None
    cost_source: CostSource = "auto"
    warm_start: bool = False
    base_seed: int = 0

    def __post_init__(self) -> None:
        if self.param not in PARAMS:
            raise InvalidChoice("param", self.param, PARAMS)
        if not self.values:
            object.__setattr__(self, "values", DEFAULT_VALUES[self.param])
        object.__setattr__(self, "values", tuple(float(v) for v in self.values))
        object.__setattr__(self, "unseen", tuple(self.unseen))
        if not self.unseen:
            raise ConfigError("unseen must name at least one food")
        for v in self.values:
            _check_value(self.param, v)
        require_int(self.seeds, "seeds", 1)
        require_int(self.horizon, "horizon", 1)
        require_int(self.base_seed, "base_seed", 0)
        require_real(self.lam, "lam", low=0.0, low_open=True)
        require_real(self.epsilon, "epsilon", low=0.0, high=1.0)
        require_real(self.alpha, "alpha", low=0.0)
        if self.dim is not None:
            require_int(self.dim, "dim", 1)

    @property
    def policies(self) -> tuple[str, ...]:
        return _POLICIES_FOR[self.param]


def _check_value(param: str, value: float) -> None:
    if param == "lambda":
        require_real(value, "lambda", low=0.0, low_open=True)
    elif param == "epsilon":
        require_real(value, "epsilon", low=0.0, high=1.0)
    elif param == "alpha":
        require_real(value, "alpha", low=0.0)
    elif not (math.isfinite(value) and value == int(value) and value >= 1):
        raise ConfigError(f"dim must be an integer >= 1, got {value}")


@dataclass(frozen=True)
class _Setting:
    lam: float
    epsilon: float
    alpha: float
    dim: int


def _setting(config: SweepConfig, value: float, data_dim: int) -> _Setting:
    s = _Setting(config.lam, config.epsilon, config.alpha, config.dim or data_dim)
    if config.param == "lambda":
        return _Setting(value, s.epsilon, s.alpha, s.dim)
    if config.param == "epsilon":
        return _Setting(s.lam, value, s.alpha, s.dim)
    if config.param == "alpha":
        return _Setting(s.lam, s.epsilon, value, s.dim)
    return _Setting(s.lam, s.epsilon, s.alpha, int(value))


def _make_policy(kind: str, s: _Setting, n_actions: int, rng: np.random.Generator) -> Policy:
    if kind == "greedy":
        return Greedy.from_config(EpsilonGreedyConfig(n_actions, s.dim, s.lam, epsilon=0.0), rng)
    if kind == "epsilon_greedy":
        cfg = EpsilonGreedyConfig(n_actions, s.dim, s.lam, epsilon=s.epsilon)
        cls = Greedy if s.epsilon == 0.0 else EpsilonGreedy
        return cls.from_config(cfg, rng)
    return LinUCB.from_config(LinUCBConfig(n_actions, s.dim, s.lam, alpha=s.alpha), rng)


@dataclass(frozen=True, eq=False)
class _Job:
    config: SweepConfig
    value_index: int
    seed_index: int
    features: np.ndarray  # (n, dim) already projected
    pool_mask: np.ndarray  # (n,)
    costs: np.ndarray  # (m, K)
    binary: bool
    seen: LoggedDataset | None  # seen-food rows (projected) for warm start
    setting: _Setting


def _run_job(job: _Job) -> dict[str, Any]:
    """Every policy of one (value, seed); a module-level function so it pickles to workers."""
    cfg = job.config
    pool_x = job.features[job.pool_mask]
    pi_star = fit_pi_star(pool_x, job.costs, job.setting.lam)
    out: dict[str, Any] = {}
    for p_index, kind in enumerate(cfg.policies):
        # Common random numbers: the environment stream depends on the seed index only.
        env_rng = np.random.default_rng(np.random.SeedSequence([cfg.base_seed, job.seed_index, 0]))
        pol_rng = np.random.default_rng(
            np.random.SeedSequence([cfg.base_seed, job.seed_index, 1, p_index])
        )
        env = BiteEnvironment(pool_x, job.costs, job.binary, env_rng)
        policy = _make_policy(kind, job.setting, job.costs.shape[1], pol_rng)
        if job.seen is not None:
            warm_start(policy, job.seen, "dr")
        result = run_policy(policy, env, cfg.horizon, pi_star)
        out[kind] = (result.cumulative_loss, result.regret)
    return {"pi_star": pi_star, "runs": out, "vi": job.value_index, "si": job.seed_index}


@dataclass(frozen=True, eq=False)
class SweepResult:
    """Summary of a sweep, JSON-ready through ``to_dict``.

    ``rows[i]`` is value ``config.values[i]``: ``pi_star`` (mean, ci_low, ci_high per attempt),
    and per policy the final cumulative loss and regret over seeds (mean, 95 % t-interval,
    per-seed values) with the mean cumulative-loss and regret curves (horizon,).
    """

    config: SweepConfig
    dataset_source: str
    cost_kind: str
    pool_size: int
    rows: list[dict[str, Any]] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {
            "config": asdict(self.config),
            "dataset": self.dataset_source,
            "costs": self.cost_kind,
            "pool_size": self.pool_size,
            "rows": self.rows,
        }


def run_sweep(dataset: LoggedDataset, config: SweepConfig, workers: int = 1,
              backend: Backend = LOCAL) -> SweepResult:
    """Run ``config`` on ``dataset`` with ``workers`` processes (1: in this process), or on
    ``backend``.

    Raises:
        InvalidChoice: an unseen food not in the data set.
        ConfigError: a dim above the data set's, or ``workers < 1``.
    """
    workers = require_int(workers, "workers", 1)
    dims = [int(v) for v in config.values] if config.param == "dim" else [config.dim or dataset.dim]
    if max(dims) > dataset.dim:
        raise ConfigError(f"dim must be in [1, {dataset.dim}] for this data set, got {max(dims)}")
    pool_mask, costs, binary = pool_costs(dataset, config.unseen, config.cost_source)
    projected = {d: project_features(dataset.features, d) for d in sorted(set(dims))}
    jobs = []
    for vi, value in enumerate(config.values):
        setting = _setting(config, value, dataset.dim)
        X = projected[setting.dim]
        seen = dataset.with_features(X).subset(~pool_mask) if config.warm_start else None
        for si in range(config.seeds):
            jobs.append(_Job(config, vi, si, X, pool_mask, costs, binary, seen, setting))
    outputs = map_trials(_run_job, jobs, workers, "tune", progress=False, unit="run",
                         backend=backend)
    result = SweepResult(config, dataset.source, "full" if binary else "dr", int(costs.shape[0]))
    for vi, value in enumerate(config.values):
        mine = sorted((o for o in outputs if o["vi"] == vi), key=lambda o: o["si"])
        ps = mine[0]["pi_star"]  # deterministic given the value: identical for every seed
        row: dict[str, Any] = {
            "value": value,
            "pi_star": {"mean": ps.mean_loss, "ci_low": ps.ci_low, "ci_high": ps.ci_high},
            "pi_star_cumulative": ps.mean_loss * config.horizon,
            "policies": {},
        }
        for kind in config.policies:
            cum = np.stack([o["runs"][kind][0] for o in mine])  # (seeds, T)
            reg = np.stack([o["runs"][kind][1] for o in mine])
            m, lo, hi = mean_ci95(cum[:, -1])
            rm, rlo, rhi = mean_ci95(reg[:, -1])
            row["policies"][kind] = {
                "cumulative_loss": {"mean": m, "ci_low": lo, "ci_high": hi},
                "regret": {"mean": rm, "ci_low": rlo, "ci_high": rhi},
                "per_seed_cumulative_loss": cum[:, -1].tolist(),
                "mean_cumulative_curve": cum.mean(axis=0).tolist(),
                "mean_regret_curve": reg.mean(axis=0).tolist(),
            }
        result.rows.append(row)
    return result
