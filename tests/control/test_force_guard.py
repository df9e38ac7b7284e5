import numpy as np
import pytest

from biteband_sim.control.force_guard import FT_FILTER_TIME_S, ForceGuard

DT_S = 0.002  # the physics step: 500 Hz


def wrench(fx=0.0, fy=0.0, fz=0.0, tx=0.0, ty=0.0, tz=0.0):
    return np.array([fx, fy, fz, tx, ty, tz])


def fed(guard, samples):
    return [guard.update(s) for s in samples]


def test_the_first_sample_after_a_reset_seeds_the_filter():
    guard = ForceGuard()
    guard.watch(10.0, DT_S)
    guard.update(wrench(fz=3.0))
    np.testing.assert_array_equal(guard.filtered, wrench(fz=3.0))


def test_the_step_response_is_first_order_with_the_filter_time_constant():
    guard = ForceGuard()
    guard.watch(1e9, DT_S)
    guard.update(wrench())
    gain = DT_S / FT_FILTER_TIME_S
    for k in range(1, 41):
        guard.update(wrench(fz=1.0))
        assert guard.filtered[2] == pytest.approx(1.0 - (1.0 - gain) ** k, rel=1e-12)
    # about one time constant (15 steps of 2 ms = 30 ms): 1 - 1/e of the step, to ~3 %
    guard.reset()
    guard.update(wrench())
    for _ in range(15):
        guard.update(wrench(fz=1.0))
    assert guard.filtered[2] == pytest.approx(1.0 - np.exp(-1.0), abs=0.03)


def test_the_update_is_the_exact_in_place_expression():
    guard = ForceGuard()
    guard.watch(1e9, DT_S)
    rng = np.random.default_rng(0)
    raws = rng.normal(0.0, 2.0, (50, 6))
    gain = min(1.0, float(DT_S) / FT_FILTER_TIME_S)
    y = raws[0].copy()
    guard.update(raws[0])
    for raw in raws[1:]:
        y += gain * (raw - y)
        guard.update(raw)
        assert guard.filtered.tobytes() == y.tobytes()


def test_a_period_longer_than_the_time_constant_passes_the_raw_signal():
    guard = ForceGuard()
    guard.watch(1e9, 1.0)
    fed(guard, [wrench(fz=1.0), wrench(fz=5.0)])
    np.testing.assert_array_equal(guard.filtered, wrench(fz=5.0))


def test_the_guard_trips_at_the_threshold_not_before():
    guard = ForceGuard(time_constant_s=DT_S)  # gain 1: the filter passes the samples through
    guard.watch(5.0, DT_S)
    trips = fed(guard, [wrench(fz=4.0), wrench(fx=3.0, fy=3.9), wrench(fx=3.0, fz=4.0),
                        wrench(fz=6.0)])
    # |(3, 3.9, 0)| < 5; |(3, 0, 4)| == 5 exactly: trips there, and only once
    assert trips == [False, False, True, False]
    assert guard.tripped


def test_torque_does_not_trip_the_guard():
    guard = ForceGuard(time_constant_s=DT_S)
    guard.watch(1.0, DT_S)
    assert fed(guard, [wrench(tx=50.0, ty=50.0, tz=50.0)]) == [False]
    assert not guard.tripped


def test_a_short_spike_is_filtered_and_does_not_trip():
    guard = ForceGuard()
    guard.watch(5.0, DT_S)
    samples = [wrench()] + [wrench(fz=20.0)] * 3 + [wrench()] * 20
    assert not any(fed(guard, samples))


def test_a_sustained_push_trips_after_the_filter_has_caught_up():
    guard = ForceGuard()
    guard.watch(5.0, DT_S)
    trips = fed(guard, [wrench()] + [wrench(fz=10.0)] * 30)
    first = trips.index(True)
    gain = DT_S / FT_FILTER_TIME_S
    # the first k with 10 (1 - (1 - gain)^k) >= 5
    expected = int(np.ceil(np.log(0.5) / np.log(1.0 - gain)))
    assert first == expected
    assert trips.count(True) == 1


def test_the_peak_is_the_filtered_sample_of_largest_force_magnitude():
    guard = ForceGuard(time_constant_s=DT_S)
    guard.watch(100.0, DT_S)
    fed(guard, [wrench(fz=1.0), wrench(fx=-4.0, tz=9.0), wrench(fy=3.0, tx=100.0),
                wrench(fz=2.0)])
    np.testing.assert_array_equal(guard.peak, wrench(fx=-4.0, tz=9.0))


def test_the_peak_is_a_copy_the_filter_does_not_overwrite():
    guard = ForceGuard()
    guard.watch(100.0, DT_S)
    fed(guard, [wrench(fz=8.0), wrench(fz=0.0)])
    np.testing.assert_array_equal(guard.peak, wrench(fz=8.0))


def test_a_new_window_forgets_peak_and_trip_but_not_the_filter():
    guard = ForceGuard(time_constant_s=DT_S)
    guard.watch(1.0, DT_S)
    fed(guard, [wrench(fz=2.0)])
    assert guard.tripped
    guard.watch(1.0, DT_S)
    assert not guard.tripped and guard.peak is None
    np.testing.assert_array_equal(guard.filtered, wrench(fz=2.0))
    assert fed(guard, [wrench(fz=3.0)]) == [True]  # trips again in the new window


def test_a_reset_forgets_the_filter():
    guard = ForceGuard()
    guard.watch(100.0, DT_S)
    fed(guard, [wrench(fz=8.0)])
    guard.reset()
    assert guard.filtered is None
    fed(guard, [wrench(fz=1.0)])
    np.testing.assert_array_equal(guard.filtered, wrench(fz=1.0))


def test_the_module_does_not_import_mujoco():
    import subprocess
    import sys

    code = ("import sys; import biteband_sim.control.force_guard; "
            "assert 'mujoco' not in sys.modules, 'mujoco imported'")
    subprocess.run([sys.executable, "-c", code], check=True)
