"""Saving and loading policies (file format: ``policy_file.py``).

``save_policy(policy, path)`` is ``policy.save(path)``; ``load_policy(path)`` rebuilds the
policy a file holds, looking its class up in ``policy.REGISTRY``. A loaded policy makes exactly
the decisions (and draws) the saved one would have made. A newer version or a foreign file
raises ``PolicyFileError``.

Imports point one way: this module imports ``policy`` and ``policy_file``; ``policy`` imports
only ``policy_file``.
"""

from __future__ import annotations

from pathlib import Path

from biteband_sim.bandit.errors import PolicyFileError
from biteband_sim.bandit.policy import REGISTRY, Policy
from biteband_sim.bandit.policy_file import (FORMAT_NAME, FORMAT_VERSION, SUPPORTED_VERSIONS,
                                             model_state, read_policy_file, restore_generator)
from biteband_sim.bandit.ridge import IncrementalRidge
from biteband_sim.errors import BitebandError


def save_policy(policy: Policy, path: str | Path) -> None:
    """Write ``policy`` to ``path`` (any suffix; ``.npz`` recommended) atomically.

    Raises:
        OutputPathError: the folder is missing or unwritable.
    """
    policy.save(path)


def load_policy(path: str | Path) -> Policy:
    """Read a policy written by ``save_policy``; it continues exactly where the saved one was.

    Raises:
        PolicyFileError: missing/unreadable file, another format, an unsupported version, an
            unknown kind, or inconsistent arrays. Config values are re-validated on load
            (``ConfigError`` is re-raised as ``PolicyFileError``).
    """
    header, arrays = read_policy_file(path)
    kind = header.get("kind")
    if kind not in REGISTRY:
        raise PolicyFileError(f"{path}: unknown policy kind {kind!r}; valid: {', '.join(REGISTRY)}")
    cls = REGISTRY[kind]
    try:
        config = cls.config_type(**header["config"])
        policy = cls.from_config(config, restore_generator(header["rng"]))
        policy.rounds = int(header["rounds"])
        models = [
            IncrementalRidge.from_state(
                config.dim,
                float(config.lam),
                config.resolved_refactor_every,
                config.resolved_dual_limit,
                model_state(arrays, a),
            )
            for a in range(config.n_actions)
        ]
    except PolicyFileError:
        raise
    except (BitebandError, KeyError, TypeError, ValueError) as exc:
        raise PolicyFileError(f"{path}: corrupt {FORMAT_NAME} file: {exc}") from None
    policy.oracle.models = models
    return policy


# The names: ``policy.save(path)`` and ``load(path)``.
load = load_policy
save = save_policy

__all__ = ["FORMAT_NAME", "FORMAT_VERSION", "SUPPORTED_VERSIONS", "load", "load_policy", "save",
           "save_policy"]
