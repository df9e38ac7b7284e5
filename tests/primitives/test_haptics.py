"""Haptic features of synthetic F/T traces (no simulator)."""

from __future__ import annotations

import numpy as np
import pytest

from biteband_sim.primitives.haptics import (HAPTIC_NAMES, N_HAPTIC, HapticTrace, HapticTraceLog,
                                             haptic_features, no_contact_features, skewer_window)
from biteband_sim.primitives.types import Observation, Phase

DOWN = np.array([0.0, 0.0, -1.0])
DT_S = 0.02


def _trace(phases: list[Phase], force_z_n: list[float], depth_m: list[float],
           lateral_n: float = 0.0) -> HapticTrace:
    n = len(phases)
    force = np.zeros((n, 3))
    force[:, 2] = -np.asarray(force_z_n)  # a tine pressed onto food reads negative z
    force[:, 0] = lateral_n
    pos = np.zeros((n, 3))
    pos[:, 2] = 0.1 - np.asarray(depth_m)
    return HapticTrace(np.arange(n) * DT_S, force, pos, tuple(phases), DOWN)


def _feature(values: np.ndarray, name: str) -> float:
    return float(values[HAPTIC_NAMES.index(name)])


# A linear push: contact at 1 N, the force grows 2 N per mm for 5 ticks, then the lift.
PHASES = [Phase.MOVE_ABOVE, Phase.DESCEND, Phase.DESCEND] + [Phase.SKEWER] * 5 + [Phase.LIFT] * 3
FORCES = [0.0, 0.2, 1.0, 3.0, 5.0, 7.0, 9.0, 11.0, 0.5, 0.5, 0.5]
DEPTHS = [0.0, 0.0, 0.0, 0.001, 0.002, 0.003, 0.004, 0.005, 0.004, 0.0, -0.01]


def test_the_vector_has_one_finite_value_per_named_feature():
    values = haptic_features(_trace(PHASES, FORCES, DEPTHS))
    assert values.shape == (N_HAPTIC,) and np.isfinite(values).all()
    assert len(set(HAPTIC_NAMES)) == N_HAPTIC


def test_a_linear_push_reads_its_contact_force_peak_stiffness_and_depth():
    values = haptic_features(_trace(PHASES, FORCES, DEPTHS))
    assert _feature(values, "contact_force_n") == pytest.approx(1.0)
    assert _feature(values, "peak_force_n") == pytest.approx(11.0)
    assert _feature(values, "mean_force_n") == pytest.approx(6.0)
    assert _feature(values, "stiffness_n_per_m") == pytest.approx(2000.0)
    assert _feature(values, "force_rate_n_per_s") == pytest.approx(2.0 / DT_S)
    assert _feature(values, "depth_m") == pytest.approx(0.005)
    assert _feature(values, "skewer_s") == pytest.approx(5 * DT_S)
    assert _feature(values, "max_drop_n") == pytest.approx(0.0)
    assert _feature(values, "lateral_fraction") == pytest.approx(0.0)
    assert _feature(values, "carried_force_n") == pytest.approx(0.5)


def test_a_puncture_shows_as_the_largest_fall_below_the_running_peak():
    forces = [0.0, 0.2, 1.0, 4.0, 8.0, 2.0, 3.0, 5.0, 0.5, 0.5, 0.5]
    values = haptic_features(_trace(PHASES, forces, DEPTHS))
    assert _feature(values, "max_drop_n") == pytest.approx(6.0)
    assert _feature(values, "peak_force_n") == pytest.approx(8.0)


def test_a_sideways_push_has_a_lateral_fraction_between_zero_and_one():
    values = haptic_features(_trace(PHASES, FORCES, DEPTHS, lateral_n=1.0))
    assert 0.0 < _feature(values, "lateral_fraction") < 1.0


def test_a_miss_without_a_skewer_tick_gives_zero_contact_features():
    phases = [Phase.MOVE_ABOVE, Phase.DESCEND, Phase.DESCEND, Phase.RETRACT]
    values = haptic_features(_trace(phases, [0.0, 0.1, 0.3, 0.0], [0.0, 0.0, 0.01, 0.0]))
    assert np.isfinite(values).all()
    assert _feature(values, "contact_force_n") == 0.0 and _feature(values, "depth_m") == 0.0
    assert _feature(values, "peak_force_n") == pytest.approx(0.3)
    assert _feature(values, "carried_force_n") == 0.0


def test_an_empty_trace_gives_the_no_contact_vector():
    empty = HapticTrace(np.zeros(0), np.zeros((0, 3)), np.zeros((0, 3)), (), DOWN)
    assert np.array_equal(haptic_features(empty), no_contact_features())


def test_a_stationary_window_has_zero_slopes_not_nan():
    phases = [Phase.DESCEND, Phase.SKEWER, Phase.SKEWER]
    values = haptic_features(_trace(phases, [1.0, 2.0, 3.0], [0.0, 0.0, 0.0]))
    assert _feature(values, "stiffness_n_per_m") == 0.0
    assert np.isfinite(values).all()


def test_the_skewer_window_starts_at_the_contact_sample():
    phases = (Phase.APPROACH, Phase.SKEWER, Phase.SKEWER, Phase.LIFT)
    assert skewer_window(phases).tolist() == [0, 1, 2]
    assert skewer_window((Phase.DESCEND, Phase.RETRACT)).size == 0


def test_the_log_keeps_the_tick_phase_and_drops_a_faulty_sample():
    log = HapticTraceLog(DOWN)
    good = Observation(0.0, np.array([0.0, 0.0, -1.0]), np.zeros(3), np.zeros(3), False, None,
                       0, 0, True, False)
    bad = Observation(0.02, np.array([np.nan, 0.0, 0.0]), np.zeros(3), np.zeros(3), False,
                      None, 0, 0, True, False)
    log.add(good, Phase.DESCEND)
    log.add(bad, Phase.SKEWER)
    trace = log.trace()
    assert trace.phase == (Phase.DESCEND,) and trace.force_n.shape == (1, 3)


def test_a_trace_of_mismatched_lengths_is_refused():
    with pytest.raises(ValueError, match="needs time_s"):
        HapticTrace(np.zeros(2), np.zeros((3, 3)), np.zeros((2, 3)), (Phase.DESCEND,) * 2, DOWN)


def test_the_features_are_a_pure_function_of_the_trace():
    trace = _trace(PHASES, FORCES, DEPTHS, lateral_n=0.3)
    assert np.array_equal(haptic_features(trace), haptic_features(trace))
