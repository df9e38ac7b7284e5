from __future__ import annotations

import numpy as np
import pytest

from biteband_sim.features.errors import FeaturizerError
from biteband_sim.features.inputs import check_crops, depth_mm_to_m, to_tensor


def test_depth_mm_becomes_metres_and_zero_stays_invalid():
    d = depth_mm_to_m(np.array([[0, 324, 65535]], dtype=np.uint16))
    assert d.dtype == np.float32
    np.testing.assert_allclose(d, [[0.0, 0.324, 65.535]], rtol=1e-6)


def test_single_crops_are_promoted_and_tensor_is_channels_first():
    rgb = np.zeros((144, 144, 3), np.uint8)
    rgb[..., 1] = 7
    depth = np.full((144, 144), 0.3, np.float32)
    r, d = check_crops(rgb, depth)
    assert r.shape == (1, 144, 144, 3) and d.shape == (1, 144, 144)
    x = to_tensor(r, d)
    assert tuple(x.shape) == (1, 4, 144, 144)
    assert float(x[0, 1, 0, 0]) == 7.0 and float(x[0, 3, 0, 0]) == pytest.approx(0.3)


def test_mismatched_batch_sizes_are_refused():
    with pytest.raises(FeaturizerError, match="depth crops must have shape"):
        check_crops(np.zeros((2, 144, 144, 3), np.uint8), np.zeros((3, 144, 144), np.float32))
