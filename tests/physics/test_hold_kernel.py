import numpy as np
import pytest

from biteband_sim.physics.hold_kernel import (
    KEEP_ACROSS, KEEP_ALONG, N_OUT, TEARS, TORQUE_CAPS, hold_load)

# Tine tips in the fork frame: a row of four along x, 6.5 mm apart.
TIPS = np.array([[-0.00975, 0.0, 0.03], [-0.00325, 0.0, 0.03], [0.00325, 0.0, 0.03],
                 [0.00975, 0.0, 0.03]])
# grip [N/m], ring [N], tear [N/m], skin [N], scale, cutting [N], friction, min lever [m], factor
FLESH = (18.0, 0.0, 300.0, 0.0, 1.0, 0.8, 0.25, 0.0015, 3.0)


def _run(fn, inserted, inside, depth, tip_in, origin, force, torque, flesh=FLESH):
    out = np.zeros(N_OUT)
    fn(np.asarray(inserted, bool), np.asarray(inside, float), np.asarray(depth, float),
       np.asarray(tip_in, np.int64), TIPS, np.asarray(origin, float), np.asarray(force, float),
       np.asarray(torque, float), float(np.hypot(force[0], force[1])), *flesh, out)
    return out


def test_the_compiled_kernel_computes_exactly_what_its_python_source_does(monkeypatch):
    from biteband_sim.physics import hold_kernel

    _run(hold_load, [1, 0, 0, 0], [0.01] * 4, [0.01] * 4, [1] * 4, [0.0] * 3, [0.0] * 3,
         [0.0] * 3)  # compiled before its helpers are swapped for their Python source
    for helper in ("_channels_middle", "_flesh_caps", "_first_min", "_first_max"):
        monkeypatch.setattr(hold_kernel, helper, getattr(hold_kernel, helper).py_func)
    rng = np.random.default_rng(0)
    for _ in range(2000):
        inserted = rng.random(4) < 0.6
        if not inserted.any():
            inserted[rng.integers(4)] = True
        args = (inserted, rng.uniform(0.0, 0.02, 4), rng.uniform(-0.001, 0.03, 4),
                rng.integers(0, 2, 4), rng.normal(0.0, 0.01, 3), rng.normal(0.0, 0.5, 3),
                rng.normal(0.0, 0.005, 3))
        flesh = tuple(rng.uniform(0.0, 2.0) * f for f in FLESH)
        np.testing.assert_array_equal(_run(hold_load, *args, flesh=flesh),
                                      _run(hold_load.py_func, *args, flesh=flesh))


def test_a_load_within_the_caps_is_kept_whole():
    out = _run(hold_load, [1, 1, 1, 1], [0.01] * 4, [0.012] * 4, [1] * 4, [0.0, 0.0, 0.02],
               [0.0, 0.0, -0.1], [0.0, 0.0, 0.0])
    assert out[KEEP_ACROSS] == 1.0 and out[KEEP_ALONG] == 1.0 and out[TEARS] == 0.0


def test_a_lateral_load_past_the_bearing_cap_tears_down_to_it():
    # Four tines, 10 mm inside, 300 N/m: 12 N across before the flesh tears.
    out = _run(hold_load, [1, 1, 1, 1], [0.01] * 4, [0.012] * 4, [1] * 4, [0.0, 0.0, 0.02],
               [24.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    assert out[TEARS] == 1.0
    assert out[KEEP_ACROSS] == pytest.approx(0.5)


def test_a_pull_past_the_grip_slides_the_tines_out_a_push_past_grip_and_cutting_in():
    # Grip 18 N/m x 10 mm x 4 = 0.72 N out; driving in adds 0.8 N per cutting tip: 3.92 N.
    pull = _run(hold_load, [1, 1, 1, 1], [0.01] * 4, [0.012] * 4, [1] * 4, [0.0, 0.0, 0.02],
                [0.0, 0.0, -1.44], [0.0, 0.0, 0.0])
    assert pull[KEEP_ALONG] == pytest.approx(0.5)
    push = _run(hold_load, [1, 1, 1, 1], [0.01] * 4, [0.012] * 4, [1] * 4, [0.0, 0.0, 0.02],
                [0.0, 0.0, 7.84], [0.0, 0.0, 0.0])
    assert push[KEEP_ALONG] == pytest.approx(0.5)


def test_one_tine_carries_no_spin_and_the_row_carries_tilt_across_it():
    one = _run(hold_load, [1, 0, 0, 0], [0.01, 0, 0, 0], [0.012, 0, 0, 0], [1, 0, 0, 0],
               [0.0, 0.0, 0.02], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    assert one[TORQUE_CAPS][2] == 0.0  # spin about a single tine: nothing holds it
    row = _run(hold_load, [1, 1, 1, 1], [0.01] * 4, [0.012] * 4, [1] * 4, [0.0, 0.0, 0.02],
               [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    bend, tilt_y, spin = row[TORQUE_CAPS]
    assert tilt_y > bend > 0.0 and spin > 0.0
