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
