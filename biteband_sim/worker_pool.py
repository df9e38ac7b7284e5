"""Run trials in worker processes with a progress bar; results come back in input order.

The one worker pool of the package. It sits in the base layer (it imports only ``errors``), so
the studies (``dataset``, ``evaluation``, ``online``) and the tuning sweep (``bandit.tuning``)
all use it without importing one another.

Two backends (``Backend``): ``local``, a process pool on this machine (no server), and ``ray``,
tasks on a Ray cluster: a local Ray instance started and stopped around the run, or, with an
address, the cluster the run joins (``docs/cluster.md``). Each item is a pure function of its
spec, so both give the same results for the same seed on the same machine. A Ray task whose
worker dies is retried (``RAY_MAX_RETRIES``).
"""

from __future__ import annotations

import multiprocessing as mp
import sys
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any, TypeVar

from biteband_sim.errors import ConfigError, InvalidChoice

T = TypeVar("T")
R = TypeVar("R")

BACKENDS = ("local", "ray")
# Retries of a Ray task whose worker process died (killed, out of memory); a task that raises
# is not retried: its error ends the run, as with the local pool.
RAY_MAX_RETRIES = 3


@dataclass(frozen=True)
class Backend:
    """Where the trials run.

    Attributes:
        kind: ``local`` (a process pool here) or ``ray``.
        address: with ``ray``, the cluster to join (e.g. ``ray://head:10001`` or ``auto``);
            None starts a local Ray instance for the run and stops it after.
    """

    kind: str = "local"
    address: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in BACKENDS:
            raise InvalidChoice("backend", self.kind, BACKENDS)
        if self.address is not None and self.kind != "ray":
            raise ConfigError(f"a Ray address needs the ray backend, got backend {self.kind!r}")


LOCAL = Backend()


def map_trials(fn: Callable[[T], R], items: Sequence[T], workers: int, desc: str,
               progress: bool = True, unit: str = "attempt",
               on_result: Callable[[int, R], None] | None = None,
               chunksize: int | None = None, backend: Backend = LOCAL) -> list[R]:
    """``[fn(x) for x in items]``, spread over ``workers`` processes (1 and local: in this
    process), or over Ray tasks (``backend``).

    ``fn`` must be a module-level function (it is pickled). The progress bar goes to stderr and
    counts ``unit``s (one per item). ``on_result(i, result)``, if given, is called in this
    process as each result arrives, in input order (e.g. to save finished work). Items go to the
    workers (or into Ray tasks) ``chunksize`` at a time (default: a few per worker's share, for
    short items); a chunk's results arrive together. On a local Ray instance ``workers`` is its
    number of CPUs; a cluster runs as many tasks at once as it has CPUs.
    """
    if workers < 1:
        raise ConfigError(f"workers must be >= 1, got {workers}")
    from tqdm import tqdm

    bar = tqdm(total=len(items), desc=desc, unit=unit, file=sys.stderr,
               disable=not progress, dynamic_ncols=True)
    try:
        out: list[R] = []
        for result in _results(fn, items, workers, chunksize, backend):
            out.append(result)
            if on_result is not None:
                on_result(len(out) - 1, result)
            bar.update(1)
        return out
    finally:
        bar.close()


def _results(fn: Callable[[T], R], items: Sequence[T], workers: int, chunksize: int | None,
             backend: Backend) -> Iterator[R]:
    """The results of ``fn`` over ``items`` in input order, from the chosen backend."""
    chunk = chunksize or max(1, min(16, len(items) // (workers * 8) or 1))
    if backend.kind == "ray":
        yield from _ray_results(fn, items, workers, backend.address, chunk)
    elif workers == 1:
        yield from (fn(x) for x in items)
    else:
        ctx = mp.get_context("spawn")  # no inherited MuJoCo/GL state; same on every platform
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
            yield from pool.map(fn, items, chunksize=chunk)


def _ray_results(fn: Callable[[T], R], items: Sequence[T], workers: int,
                 address: str | None, chunk: int) -> Iterator[R]:
    """The items in Ray tasks of ``chunk`` items each (as the local pool hands them out: a
    task costs Ray a few milliseconds of its own), all submitted at once, results taken in
    input order. A task whose worker died is retried whole."""
    ray = _import_ray()
    started = not ray.is_initialized()
    if started:
        options: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
        if address is None:
            options["num_cpus"] = workers
        ray.init(address=address, **options)
    try:
        task = ray.remote(max_retries=RAY_MAX_RETRIES)(_apply)
        refs = [task.remote(fn, items[i:i + chunk]) for i in range(0, len(items), chunk)]
        for ref in refs:
            yield from ray.get(ref)
    finally:
        if started:
            ray.shutdown()


def _apply(fn: Callable[[T], R], chunk: Sequence[T]) -> list[R]:
    """One Ray task: ``fn`` over a chunk of items (a plain function, so any picklable ``fn``
    works, builtins included)."""
    return [fn(item) for item in chunk]


def _import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise ConfigError("the ray backend needs Ray: pip install -e '.[ray]'") from None
    return ray


__all__ = ["BACKENDS", "LOCAL", "RAY_MAX_RETRIES", "Backend", "map_trials"]
