"""Every default of the online experiments, in one place (checkpoints, data, constants).

A torch-free, mujoco-free module: the CLI shows these in ``--help`` without heavy imports.
Checkpoint and logged-data paths are relative to the current folder (the repository root in
the README's commands) and can be overridden on the command line.
"""

from __future__ import annotations

from pathlib import Path

# -- checkpoints and logged data sets (Gordon et al. 2020, Sec. IV-B) ------------------------
# Experiment 1: featurizer trained without the three test foods.
EXP1_FOODS: tuple[str, ...] = ("apple", "banana", "grape")
EXP1_CHECKPOINT = "models/spanet_no_apple_banana_grape.pt"
EXP1_CYCLES = 20  # apple, banana, grape cycled 20 times: 60 counted attempts
# Experiment 2: one checkpoint and logged data set per unseen food.
EXP2_CHECKPOINTS: dict[str, str] = {
    "banana": "models/spanet_no_banana.pt",
    "carrot": "models/spanet_no_carrot_apple_bell_pepper_celery.pt",
}
EXP2_LOGGED: dict[str, str] = {
    "banana": "data/logged/spanet_no_banana.npz",
    "carrot": "data/logged/spanet_no_carrot_apple_bell_pepper_celery.npz",
}
# Foods held out of each Experiment 2 featurizer (and so of its pretraining data).
EXP2_EXCLUDED: dict[str, tuple[str, ...]] = {
    "banana": ("banana",),
    "carrot": ("carrot", "apple", "bell_pepper", "celery"),
}
# Schedules: (food, counted attempts) blocks; the middle block is a previously seen food.
EXP2_SCHEDULES: dict[str, tuple[tuple[str, int], ...]] = {
    "banana": (("banana", 20), ("grape", 5), ("banana", 5)),
    "carrot": (("carrot", 20), ("banana", 5), ("carrot", 5)),
}
# Pretraining rows: None = every row of the allowed foods; an int = a deterministic subsample
# drawn from the experiment seed (the paper: ~8,000 attempts for banana, ~3,000 for carrot).
EXP2_PRETRAIN_ROWS: dict[str, int | None] = {"banana": None, "carrot": 3000}
EXP2_FOODS: tuple[str, ...] = tuple(EXP2_SCHEDULES)
# How theta is pretrained (bandit.warm_start): "bandit", each learner run in the doubly robust
# environment over the pretraining rows with its own choices (the default, the paper's
# simulated environment), or "full", every action fitted on every row's DR loss vector.
WARM_STARTS: tuple[str, ...] = ("bandit", "full")
EXP2_WARM_START = "bandit"
# Bandit warm start rounds: None = one pass, every pretraining row served once in a seeded order.
EXP2_PRETRAIN_ROUNDS: int | None = None
# Experiment 2 reports LinUCB at each of these alphas (issue 31; the paper found LinUCB flat over
# orders of magnitude of alpha and ran 0.01, Sec. IV-A).
EXP2_LINUCB_ALPHAS: tuple[float, ...] = (0.01, 0.1, 1.0, 3.0, 10.0)

# The 16 food types of Feng et al. 2019's SPANet data set, which the paper's Experiment 2
# pretrained on: the 18 modelled foods minus pineapple and red grape (added later for the
# realistic-plate study, not part of the 16-type set).
PAPER_16: tuple[str, ...] = (
    "apple", "banana", "bell_pepper", "broccoli", "cantaloupe", "carrot", "cauliflower",
    "celery", "cherry_tomato", "grape", "honeydew", "kale", "kiwi", "lettuce", "spinach",
    "strawberry",
)

# -- learners and their hyper-parameters ---------------------------------------------------
LEARNERS: tuple[str, ...] = ("greedy", "epsilon_greedy", "linucb", "lints", "squarecb", "uniform")
# Learners run only when named (--learners): "posthoc" is LinUCB plus post hoc haptic
# pseudo-observations (bandit.posthoc), and needs a logged data set with haptic features.
POSTHOC = "posthoc"
OPT_IN_LEARNERS: tuple[str, ...] = (POSTHOC,)
# The paper's choices (Sec. IV-A, Fig. 5), the same values as biteband_sim.bandit.tuning.PAPER_*
# (a test keeps them equal; not imported here, so the CLI parser stays free of scipy).
LAMBDA = 100.0
EPSILON = 0.1
ALPHA = 0.01
LINTS_V = 0.1  # LinTS posterior scale: biteband_sim.bandit.lints default (not tuned in the paper)
SQUARECB_GAMMA_SCALE = 10.0  # SquareCB defaults (biteband_sim.bandit.squarecb; not in the paper)
SQUARECB_GAMMA_EXPONENT = 0.5
HYPERPARAMETER_SOURCE = (
    "Gordon et al. 2020 Sec. IV-A (lambda=100, epsilon=0.1, alpha=0.01), as recorded in "
    "biteband_sim.bandit.tuning.PAPER_*; LinTS v and SquareCB gamma: biteband_sim.bandit defaults"
)

# -- the loop -------------------------------------------------------------------------------
MAX_TRIES_FACTOR = 3  # at most 3 x the counted attempts are tried (discards included)
STUCK_DISCARDS = 3  # consecutive discards on one item before the experimenter re-places it

# -- best sets --------------------------------------------------------------------------------
BEST_SETS_PATH = Path(__file__).parent / "data" / "best_sets.json"
BEST_SET_FOODS: tuple[str, ...] = ("apple", "banana", "grape", "carrot")
BEST_SET_TRIALS = 30

# -- statistics --------------------------------------------------------------------------------
BOOTSTRAP_RESAMPLES = 10_000
PERMUTATION_RESAMPLES = 20_000
DEFAULT_SEEDS = 3  # the README run; at least 30 for reported results
DEFAULT_OUT = {"exp1": "runs/exp1", "exp2": "runs/exp2_{food}"}
