"""The learner: importance-weighted regression oracle, exploration policies, doubly robust
tuning environment (Gordon et al., "Adaptive Robot-Assisted Feeding", IROS 2020, Sec. III-IV).

Quick start::

    from biteband_sim.bandit import LinUCB
    policy = LinUCB(n_actions=6, dim=d, lam=100.0, alpha=0.01, seed=0)
    action, probs = policy.choose(phi)
    policy.learn(phi, action, cost, probs[action])

See ``docs/bandit.md``. Heavy optional parts (matplotlib figures, Parquet, the CLI) are
imported only by the modules that need them.
"""

from biteband_sim.bandit.comparator import PiStar, fit_pi_star
from biteband_sim.bandit.doubly_robust import (
    action_means,
    dr_losses,
    herding_imputation,
    herding_losses,
)
from biteband_sim.bandit.environment import BiteEnvironment, make_environment, pool_costs
from biteband_sim.bandit.epsilon_greedy import EpsilonGreedy, EpsilonGreedyConfig, Greedy
from biteband_sim.bandit.errors import DatasetError, InvalidInput, PolicyFileError
from biteband_sim.bandit.features import project_features
from biteband_sim.bandit.haptic_model import (HapticModel, HapticModelConfig, fit_haptic_model,
                                              food_action_losses)
from biteband_sim.bandit.lints import LinTS, LinTSConfig
from biteband_sim.bandit.linucb import LinUCB, LinUCBConfig
from biteband_sim.bandit.logged_bites import LoggedDataset, load_dataset, save_dataset
from biteband_sim.bandit.oracle import OracleConfig, RegressionOracle
from biteband_sim.bandit.persistence import load, load_policy, save, save_policy
from biteband_sim.bandit.policy import REGISTRY, Policy
from biteband_sim.bandit.posthoc import PostHocConfig, PostHocLinUCB
from biteband_sim.bandit.ridge import IncrementalRidge
from biteband_sim.bandit.run import RunResult, run_policy
from biteband_sim.bandit.squarecb import SquareCB, SquareCBConfig
from biteband_sim.stats import mean_ci95
from biteband_sim.bandit.synthetic import SyntheticConfig, SyntheticLog, make_synthetic_log
from biteband_sim.bandit.uniform import UniformRandom
from biteband_sim.bandit.warm_start import warm_start, warm_start_bandit

__all__ = [
    "REGISTRY",
    "BiteEnvironment",
    "DatasetError",
    "EpsilonGreedy",
    "EpsilonGreedyConfig",
    "Greedy",
    "HapticModel",
    "HapticModelConfig",
    "IncrementalRidge",
    "InvalidInput",
    "LinTS",
    "LinTSConfig",
    "LinUCB",
    "LinUCBConfig",
    "LoggedDataset",
    "OracleConfig",
    "PiStar",
    "Policy",
    "PolicyFileError",
    "PostHocConfig",
    "PostHocLinUCB",
    "RegressionOracle",
    "RunResult",
    "SquareCB",
    "SquareCBConfig",
    "SyntheticConfig",
    "SyntheticLog",
    "UniformRandom",
    "action_means",
    "dr_losses",
    "fit_haptic_model",
    "fit_pi_star",
    "food_action_losses",
    "herding_imputation",
    "herding_losses",
    "load",
    "load_dataset",
    "load_policy",
    "make_environment",
    "make_synthetic_log",
    "mean_ci95",
    "pool_costs",
    "project_features",
    "run_policy",
    "save",
    "save_dataset",
    "save_policy",
    "warm_start",
    "warm_start_bandit",
]
