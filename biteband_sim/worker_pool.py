"""Run trials in worker processes with a progress bar; results come back in input order.

The one worker pool of the package. It sits in the base layer (it imports only ``errors``), so
the studies (``dataset``, ``evaluation``, ``online``) and the tuning sweep (``bandit.tuning``)
all use it without importing one another.
"""

from __future__ import annotations

import multiprocessing as mp
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import TypeVar

from biteband_sim.errors import ConfigError

T = TypeVar("T")
R = TypeVar("R")


def map_trials(fn: Callable[[T], R], items: Sequence[T], workers: int, desc: str,
               progress: bool = True, unit: str = "attempt",
               on_result: Callable[[int, R], None] | None = None,
               chunksize: int | None = None) -> list[R]:
    """``[fn(x) for x in items]``, spread over ``workers`` processes (1: in this process).

    ``fn`` must be a module-level function (it is pickled). The progress bar goes to stderr and
    counts ``unit``s (one per item). ``on_result(i, result)``, if given, is called in this
    process as each result arrives, in input order (e.g. to save finished work). Items go to the
    workers ``chunksize`` at a time (default: a few per worker's share, for short items); a
    chunk's results arrive together.
    """
    if workers < 1:
        raise ConfigError(f"workers must be >= 1, got {workers}")
    from tqdm import tqdm

    bar = tqdm(total=len(items), desc=desc, unit=unit, file=sys.stderr,
               disable=not progress, dynamic_ncols=True)
    try:
        if workers == 1:
            out = []
            for x in items:
                out.append(fn(x))
                if on_result is not None:
                    on_result(len(out) - 1, out[-1])
                bar.update(1)
            return out
        chunk = chunksize or max(1, min(16, len(items) // (workers * 8) or 1))
        ctx = mp.get_context("spawn")  # no inherited MuJoCo/GL state; same on every platform
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
            out = []
            for result in pool.map(fn, items, chunksize=chunk):
                out.append(result)
                if on_result is not None:
                    on_result(len(out) - 1, result)
                bar.update(1)
            return out
    finally:
        bar.close()

