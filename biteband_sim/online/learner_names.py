"""Learner names: the six kinds, LinUCB at a given alpha (Experiment 2's alpha sweep) and the
opt-in ``posthoc`` (LinUCB learning from post hoc haptic context, ``bandit.posthoc``).

A name is one of ``defaults.LEARNERS`` (built with ``LearnerParams``'s hyper-parameters) or
``linucb_a<alpha>`` (LinUCB with that confidence width, ``alpha >= 0``, written as Python's
``f"{alpha:g}"``: ``linucb_a0.01``, ``linucb_a1``, ``linucb_a10``). A sweep member is a LinUCB:
it shares LinUCB's random streams (``seeding``), so the sweep compares the alphas on common
random numbers. ``posthoc`` chooses as LinUCB at ``LearnerParams.alpha`` and shares LinUCB's
streams too (its bandit warm start is LinUCB's), so it meets LinUCB on common random numbers.
Torch-free and mujoco-free, so the CLI parser can use it.
"""

from __future__ import annotations

import math
import re

from biteband_sim.errors import InvalidChoice
from biteband_sim.online.defaults import LEARNERS, OPT_IN_LEARNERS, POSTHOC

SWEEP_PREFIX = "linucb_a"
SWEEP_PATTERN = f"{SWEEP_PREFIX}<alpha>"
_NUMBER = re.compile(r"^[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?$")


def sweep_name(alpha: float) -> str:
    """The sweep learner of LinUCB at ``alpha``: ``linucb_a{alpha:g}``."""
    return f"{SWEEP_PREFIX}{float(alpha):g}"


def sweep_alpha(name: str) -> float | None:
    """The alpha of a sweep name; None for any other name (a kind, or not a learner)."""
    if not name.startswith(SWEEP_PREFIX):
        return None
    text = name[len(SWEEP_PREFIX):]
    if not _NUMBER.match(text) or not math.isfinite(float(text)):
        return None
    return float(text)


def canonical_learner(name: str) -> str:
    """``name`` itself for a kind, the canonical spelling for a sweep name (``linucb_a1.0`` ->
    ``linucb_a1``).

    Raises:
        InvalidChoice: neither a kind nor ``linucb_a<alpha>`` with a number ``alpha >= 0``.
    """
    if name in LEARNERS or name in OPT_IN_LEARNERS:
        return name
    alpha = sweep_alpha(name)
    if alpha is None:
        raise InvalidChoice("learner", name, (*LEARNERS, *OPT_IN_LEARNERS, SWEEP_PATTERN))
    return sweep_name(alpha)


def learner_kind(name: str) -> str:
    """The kind whose random streams a learner name uses: ``"linucb"`` for a sweep name and
    for ``posthoc``."""
    if sweep_alpha(name) is not None or name == POSTHOC:
        return "linucb"
    return canonical_learner(name)


def pretrain_learner(name: str) -> str:
    """The learner whose bandit warm start ``name`` starts from: ``"linucb"`` for ``posthoc``
    (the doubly robust environment has no haptic trace to learn from), else ``name``."""
    return "linucb" if name == POSTHOC else name


def linucb_sweep(alphas: tuple[float, ...], linucb_alpha: float) -> tuple[str, ...]:
    """The learners that report LinUCB at each of ``alphas``: ``"linucb"`` for the alpha the
    ``linucb`` learner already runs at (``linucb_alpha``), ``linucb_a<alpha>`` for the others."""
    return tuple("linucb" if float(a) == float(linucb_alpha) else sweep_name(a) for a in alphas)
