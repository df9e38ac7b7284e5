import numpy as np
import pytest

from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.perception.detect import box_iou, detect_box, item_mask


def test_the_box_bounds_the_item_pixels_at_full_resolution():
    seg = np.full((90, 160), -1, np.int32)
    seg[20:30, 40:70] = 7
    mask = item_mask(seg, np.array([7, 8]))
    box = detect_box(mask, 4, (640, 360), np.random.default_rng(0),
                     PerceptionConfig(box_error_frac=0.0))
    assert box == (160, 80, 280, 120)


def test_the_box_error_is_seeded_and_small():
    mask = np.zeros((90, 160), bool)
    mask[20:30, 40:70] = True
    cfg = PerceptionConfig(box_error_frac=0.04)
    a = detect_box(mask, 4, (640, 360), np.random.default_rng(3), cfg)
    b = detect_box(mask, 4, (640, 360), np.random.default_rng(3), cfg)
    c = detect_box(mask, 4, (640, 360), np.random.default_rng(4), cfg)
    assert a == b and a != c
    assert box_iou(a, (160, 80, 280, 120)) > 0.7


def test_too_few_item_pixels_detect_nothing():
    mask = np.zeros((90, 160), bool)
    mask[5, 5] = True
    assert detect_box(mask, 4, (640, 360), np.random.default_rng(0),
                      PerceptionConfig(min_box_px=30)) is None


def test_iou_of_identical_and_disjoint_boxes():
    assert box_iou((0, 0, 10, 10), (0, 0, 10, 10)) == pytest.approx(1.0)
    assert box_iou((0, 0, 10, 10), (20, 20, 30, 30)) == 0.0
