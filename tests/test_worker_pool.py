"""The worker pool: input order, and finished results reported as they arrive."""

import pytest

from biteband_sim.errors import ConfigError
from biteband_sim.worker_pool import map_trials


@pytest.mark.parametrize("workers, chunksize", [(1, None), (2, None), (2, 1)])
def test_results_and_reports_come_in_input_order(workers, chunksize):
    seen = []
    out = map_trials(abs, [-3, 1, -4, 1, -5], workers, "t", progress=False,
                     on_result=lambda i, r: seen.append((i, r)), chunksize=chunksize)
    assert out == [3, 1, 4, 1, 5]
    assert seen == list(enumerate(out))


def test_no_workers_is_refused():
    with pytest.raises(ConfigError, match="workers must be >= 1"):
        map_trials(abs, [1], 0, "t", progress=False)


def test_a_backend_is_local_or_ray_and_only_ray_takes_an_address():
    from biteband_sim.errors import InvalidChoice
    from biteband_sim.worker_pool import BACKENDS, Backend

    assert BACKENDS == ("local", "ray") and Backend() == Backend("local", None)
    with pytest.raises(InvalidChoice, match="valid: local, ray"):
        Backend("dask")
    with pytest.raises(ConfigError, match="needs the ray backend"):
        Backend("local", "auto")


@pytest.mark.slow
def test_the_ray_backend_gives_the_local_results_in_input_order_and_stops_its_instance():
    import ray

    from biteband_sim.worker_pool import Backend

    seen = []
    out = map_trials(abs, [-3, 1, -4, 1, -5], 2, "t", progress=False,
                     on_result=lambda i, r: seen.append((i, r)), backend=Backend("ray"))
    assert out == [3, 1, 4, 1, 5] and seen == list(enumerate(out))
    assert not ray.is_initialized()


@pytest.mark.slow
def test_a_task_that_raises_ends_the_ray_run_with_its_error():
    from biteband_sim.worker_pool import Backend

    with pytest.raises(TypeError):
        map_trials(abs, [1, "x"], 2, "t", progress=False, backend=Backend("ray"))


def _dies_on_its_first_try(item):
    """``-x``; the first try of item 2 kills its own worker process (SIGKILL, as the OOM killer
    or an operator would), which a marker file beside the item remembers."""
    import os
    import signal
    from pathlib import Path

    x, marker = item
    if x == 2 and not Path(marker).exists():
        Path(marker).touch()
        os.kill(os.getpid(), signal.SIGKILL)
    return -x


@pytest.mark.slow
def test_a_ray_worker_killed_mid_run_is_retried_and_the_run_ends_with_the_same_results(tmp_path):
    import sys

    import ray.cloudpickle

    from biteband_sim.worker_pool import Backend

    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])  # workers cannot import tests/
    marker = str(tmp_path / "killed-once")
    items = [(x, marker) for x in range(5)]
    seen = []
    out = map_trials(_dies_on_its_first_try, items, 2, "t", progress=False,
                     on_result=lambda i, r: seen.append((i, r)), backend=Backend("ray"))
    assert (tmp_path / "killed-once").exists()  # a worker did die
    assert out == [0, -1, -2, -3, -4] and seen == list(enumerate(out))
