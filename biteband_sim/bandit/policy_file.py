"""The policy file format: a versioned ``.npz`` archive, written atomically.

Format ``biteband-bandit-policy`` version 1, a NumPy ``.npz`` archive (no pickles; read with
``allow_pickle=False``) holding:

* ``header``: UTF-8 JSON bytes (uint8 array) with ``format``, ``version``, ``kind`` (a key of
  ``policy.REGISTRY``: ``greedy``, ``epsilon_greedy``, ``linucb``, ``uniform``, ``lints``,
  ``squarecb``, ``posthoc_linucb``), ``config`` (the frozen config's fields), ``rounds`` (learn calls so far) and
  ``rng`` (the generator's ``bit_generator.state``, ints kept exact by JSON).
* per action ``a``, arrays ``a{a}.counters`` (int64: updates, updates since the last
  refactorisation, 1 if in dual form, dual sample count) and ``a{a}.last_drift``, then either the
  dual arrays ``a{a}.U`` (n, dim), ``.y`` (n,), ``.C`` (n, n), ``.beta`` (n,) or the primal arrays
  ``a{a}.A`` (dim, dim), ``.A_inv`` (dim, dim), ``.b`` (dim,), ``.theta`` (dim,); see
  ``ridge.py``.

Every float is stored bit-exact. This module knows the file, not the policy classes: ``Policy.save``
writes through it, and ``persistence.load_policy`` reads through it and rebuilds the policy (so
the policy module never imports the module that imports it).
"""

from __future__ import annotations

import io
import json
import zipfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from biteband_sim.atomic import atomic_write
from biteband_sim.bandit.errors import PolicyFileError

FORMAT_NAME = "biteband-bandit-policy"
FORMAT_VERSION = 1
SUPPORTED_VERSIONS = (1,)
# Bit generators a file may name (all of NumPy's; no arbitrary attribute lookup from a file).
_BIT_GENERATORS = ("PCG64", "PCG64DXSM", "MT19937", "Philox", "SFC64")


def write_policy_file(path: str | Path, kind: str, config: Mapping[str, Any], rounds: int,
                      rng_state: Mapping[str, Any],
                      model_states: Sequence[Mapping[str, Any]]) -> None:
    """Write one policy's file to ``path`` atomically.

    Args:
        kind: the policy's ``REGISTRY`` key.
        config: the config's fields (``dataclasses.asdict``).
        rounds: learn calls so far.
        rng_state: the generator's ``bit_generator.state``.
        model_states: per action, ``IncrementalRidge.state()``.

    Raises:
        OutputPathError: the folder is missing or unwritable.
    """
    header = {
        "format": FORMAT_NAME,
        "version": FORMAT_VERSION,
        "kind": kind,
        "config": dict(config),
        "rounds": rounds,
        "rng": rng_state,
    }
    arrays: dict[str, np.ndarray] = {
        "header": np.frombuffer(json.dumps(header).encode("utf-8"), dtype=np.uint8)
    }
    for a, state in enumerate(model_states):
        for key, value in state.items():
            arrays[f"a{a}.{key}"] = np.asarray(value)
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)  # type: ignore[arg-type]
    with atomic_write(path) as handle:
        handle.write(buffer.getvalue())


def read_policy_file(path: str | Path) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """``(header, arrays)`` of a policy file whose format and version are supported.

    Raises:
        PolicyFileError: missing/unreadable file, another format or an unsupported version.
    """
    try:
        with np.load(Path(path), allow_pickle=False) as archive:
            arrays = {key: archive[key] for key in archive.files}
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise PolicyFileError(f"cannot read policy file {path}: {exc}") from None
    try:
        header = json.loads(arrays["header"].tobytes().decode("utf-8"))
    except (KeyError, UnicodeDecodeError, json.JSONDecodeError):
        raise PolicyFileError(f"{path} is not a {FORMAT_NAME} file (no valid header)") from None
    if not isinstance(header, dict) or header.get("format") != FORMAT_NAME:
        raise PolicyFileError(f"{path} is not a {FORMAT_NAME} file")
    version = header.get("version")
    if version not in SUPPORTED_VERSIONS:
        supported = ", ".join(str(v) for v in SUPPORTED_VERSIONS)
        raise PolicyFileError(f"{path}: format version {version!r} unsupported; valid: {supported}")
    return header, arrays


def model_state(arrays: Mapping[str, np.ndarray], action: int) -> dict[str, np.ndarray]:
    """Action ``action``'s ``IncrementalRidge`` state arrays, keys without their prefix."""
    prefix = f"a{action}."
    return {k[len(prefix) :]: v for k, v in arrays.items() if k.startswith(prefix)}


def restore_generator(state: Any) -> np.random.Generator:
    """The generator whose ``bit_generator.state`` is ``state`` (one of NumPy's bit generators).

    Raises:
        PolicyFileError: an unknown bit generator.
    """
    name = state.get("bit_generator") if isinstance(state, dict) else None
    if name not in _BIT_GENERATORS:
        raise PolicyFileError(f"unknown bit generator {name!r}; valid: {', '.join(_BIT_GENERATORS)}")
    bit_generator = getattr(np.random, name)()
    bit_generator.state = state
    return np.random.Generator(bit_generator)


__all__ = ["FORMAT_NAME", "FORMAT_VERSION", "SUPPORTED_VERSIONS", "model_state",
           "read_policy_file", "restore_generator", "write_policy_file"]
