"""What a seed may be: an integer >= 0.

Every generator in the project is drawn from a ``numpy.random.SeedSequence``, which takes no
negative entropy; a negative seed would otherwise surface as numpy's ``ValueError`` from deep
inside a world, often in a worker process. Inputs are checked here, before anything runs.
"""

from __future__ import annotations

import argparse
import numbers

from biteband_sim.errors import ConfigError


def check_seed(seed: object, what: str = "seed") -> int:
    """``seed`` as an int; ConfigError naming the valid range if it is not an integer >= 0."""
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral):
        raise ConfigError(f"{what} must be an integer >= 0, got {seed!r}")
    if seed < 0:
        raise ConfigError(f"{what} must be an integer >= 0, got {int(seed)}")
    return int(seed)


def seed_arg(text: str) -> int:
    """argparse ``type=`` for a seed option: an integer >= 0, else argparse's usage error."""
    try:
        return check_seed(int(text))
    except ValueError as exc:  # int() of a non-integer, or check_seed's ConfigError
        raise argparse.ArgumentTypeError(f"must be an integer >= 0, got {text!r}") from exc


__all__ = ["check_seed", "seed_arg"]
