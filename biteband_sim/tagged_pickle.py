"""A Python object kept in a file with a tag, read back only under the same tag.

Work that a long run keeps so an interrupted run can resume (finished trials, pretrained
oracles) is written as a pickle of ``{"format": ..., "tag": ..., "value": ...}``, atomically
(``atomic.atomic_write``: a reader never sees half a file). ``read_tagged`` returns the value
only when the format name and the tag are the ones asked for and the value is of the expected
type; a missing, truncated, unreadable or foreign file reads as None, so the caller makes the
work afresh. Pickles execute code when loaded: read only files this package wrote into a folder
the user claimed for it.
"""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import TypeVar

from biteband_sim.atomic import atomic_write

T = TypeVar("T")

_UNREADABLE = (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError,
               ValueError, TypeError)


def write_tagged(path: str | Path, format_name: str, tag: object, value: object) -> None:
    """Keep ``value`` in ``path`` under ``format_name`` and ``tag`` (the folder is made)."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    with atomic_write(target, "wb") as handle:
        pickle.dump({"format": format_name, "tag": tag, "value": value}, handle,
                    protocol=pickle.HIGHEST_PROTOCOL)


def read_tagged(path: str | Path, format_name: str, tag: object, kind: type[T]) -> T | None:
    """The ``kind`` value ``path`` keeps under ``format_name`` and ``tag``; None when the file
    is missing, unreadable, of another format or tag, or holds another type."""
    try:
        with open(path, "rb") as handle:
            payload = pickle.load(handle)
    except _UNREADABLE:
        return None
    if not isinstance(payload, dict) or payload.get("format") != format_name \
            or payload.get("tag") != tag or not isinstance(payload.get("value"), kind):
        return None
    return payload["value"]


__all__ = ["read_tagged", "write_tagged"]
