"""Haptic post hoc context: features of an attempt's F/T trace, as a real robot would have them.

After an attempt the robot knows more than its binary loss: how the food pushed back while the
fork went in (Gordon, Ghosh, Kumar and Srinivasa, "Leveraging Post Hoc Context for Faster
Learning in Bandit Settings with Applications in Robot-Assisted Feeding", ICRA 2021). The trace
holds only what ADA has: the tared F/T reading the state machine saw at each control tick, the
tool position from the arm's kinematics, the phase the tick ran in (the state machine's own
log) and the planned approach direction. No simulator state (tines inside the item, contact
lists) enters it: a puncture is seen, as on the robot, as a drop of the pushing force.

``HapticTraceLog`` collects the samples tick by tick; ``haptic_features(trace)`` turns a trace
into ``len(HAPTIC_FEATURES)`` numbers (pure functions, no mujoco). Windows, in tick order:

* the *contact sample*: the tick at which the state machine declared contact (the last sample
  before the first SKEWER tick);
* the *skewer window*: the contact sample and every SKEWER tick after it;
* the *push*: every APPROACH, DESCEND and SKEWER tick;
* the *carry*: every LIFT and HOLD tick.

A window that is empty (no contact: a miss, an abort before the food) gives 0 for the features
over it, so the vector is always finite.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from biteband_sim.primitives.types import Observation, Phase

# (name, unit, meaning): the vector's order. Forces are magnitudes of the tared force [N].
HAPTIC_FEATURES: tuple[tuple[str, str, str], ...] = (
    ("contact_force_n", "N", "force when the state machine declared contact"),
    ("peak_force_n", "N", "largest force over the push (approach, descend, skewer)"),
    ("mean_force_n", "N", "mean force over the skewer window"),
    ("stiffness_n_per_m", "N/m", "least-squares slope of force against depth past contact"),
    ("force_rate_n_per_s", "N/s", "least-squares slope of force against time in the window"),
    ("depth_m", "m", "travel along the approach direction from contact to the end of skewer"),
    ("skewer_s", "s", "time from contact to the end of skewer"),
    ("max_drop_n", "N", "largest fall of the force below its running peak in the window "
                        "(a puncture, or the food giving way)"),
    ("lateral_fraction", "1", "mean of |F_xy| / |F| in the window (0: along the tines)"),
    ("carried_force_n", "N", "mean force over the lift and hold (the item's weight on the fork)"),
)
HAPTIC_NAMES: tuple[str, ...] = tuple(name for name, _, _ in HAPTIC_FEATURES)
N_HAPTIC = len(HAPTIC_FEATURES)

_PUSH = frozenset({Phase.APPROACH, Phase.DESCEND, Phase.SKEWER})
_CARRY = frozenset({Phase.LIFT, Phase.HOLD})
# Slopes need at least this spread of depth [m] / time [s] to be more than sensor noise.
MIN_DEPTH_SPAN_M = 1e-4
MIN_TIME_SPAN_S = 1e-3
_TINY_FORCE_N = 1e-9


@dataclass(frozen=True)
class HapticTrace:
    """One attempt's samples, one per control tick (n ticks).

    Attributes:
        time_s: tick times [s]. (n,)
        force_n: tared force on the fork in the fork frame (z along the tines) [N]. (n, 3)
        tool_pos_m: tool position in world from the arm's kinematics [m]. (n, 3)
        phase: the phase each tick ran in (the command the motion before it followed).
        approach_dir: unit vector of the planned descent in world. (3,)
    """

    time_s: np.ndarray  # (n,)
    force_n: np.ndarray  # (n, 3)
    tool_pos_m: np.ndarray  # (n, 3)
    phase: tuple[Phase, ...]
    approach_dir: np.ndarray  # (3,)

    def __post_init__(self) -> None:
        n = len(self.phase)
        if np.shape(self.time_s) != (n,) or np.shape(self.force_n) != (n, 3) \
                or np.shape(self.tool_pos_m) != (n, 3) or np.shape(self.approach_dir) != (3,):
            raise ValueError(f"a trace of {n} phases needs time_s ({n},), force_n and "
                             f"tool_pos_m ({n}, 3) and approach_dir (3,)")


@dataclass
class HapticTraceLog:
    """Collects a trace tick by tick: ``add(obs, phase)`` with the phase the tick ran in."""

    approach_dir: np.ndarray  # (3,)
    _time: list[float] = field(default_factory=list)
    _force: list[np.ndarray] = field(default_factory=list)
    _pos: list[np.ndarray] = field(default_factory=list)
    _phase: list[Phase] = field(default_factory=list)

    def add(self, obs: Observation, phase: Phase) -> None:
        """One tick's observation; a non-finite force or position (a sensor fault) is kept
        out, as the robot would drop a bad sample."""
        force = np.asarray(obs.force_n, dtype=np.float64).reshape(3)
        pos = np.asarray(obs.tool_pos_m, dtype=np.float64).reshape(3)
        if not (np.isfinite(force).all() and np.isfinite(pos).all() and np.isfinite(obs.time_s)):
            return
        self._time.append(float(obs.time_s))
        self._force.append(force)
        self._pos.append(pos)
        self._phase.append(phase)

    def trace(self) -> HapticTrace:
        n = len(self._phase)
        return HapticTrace(np.array(self._time, dtype=np.float64),
                           np.array(self._force, dtype=np.float64).reshape(n, 3),
                           np.array(self._pos, dtype=np.float64).reshape(n, 3),
                           tuple(self._phase), np.asarray(self.approach_dir, dtype=np.float64))


def skewer_window(phase: tuple[Phase, ...]) -> np.ndarray:
    """Sample indices of the skewer window: the contact sample and the SKEWER ticks after it
    (empty without a SKEWER tick). (m,) int"""
    skewer = [i for i, p in enumerate(phase) if p is Phase.SKEWER]
    if not skewer:
        return np.zeros(0, dtype=np.int64)
    first = skewer[0]
    contact = [first - 1] if first > 0 else []
    return np.array(contact + skewer, dtype=np.int64)


def _slope(x: np.ndarray, y: np.ndarray, min_span: float) -> float:
    """Least-squares slope of y on x; 0 when x spans less than ``min_span``."""
    if x.size < 2 or float(np.ptp(x)) < min_span:
        return 0.0
    xc = x - x.mean()
    return float(np.dot(xc, y - y.mean()) / np.dot(xc, xc))


def _mean_over(magnitude: np.ndarray, phase: tuple[Phase, ...], phases: frozenset[Phase]) -> float:
    mask = np.array([p in phases for p in phase], dtype=bool)
    return float(magnitude[mask].mean()) if mask.any() else 0.0


def _window_features(trace: HapticTrace, magnitude: np.ndarray, w: np.ndarray) -> list[float]:
    """contact force, mean, stiffness, rate, depth, duration, drop and lateral fraction."""
    if w.size == 0:
        return [0.0] * 8
    f, t = magnitude[w], trace.time_s[w]
    depth = (trace.tool_pos_m[w] - trace.tool_pos_m[w[0]]) @ trace.approach_dir
    drop = float(np.max(np.maximum.accumulate(f) - f))
    lateral = np.linalg.norm(trace.force_n[w, :2], axis=1) / np.maximum(f, _TINY_FORCE_N)
    return [float(f[0]), float(f.mean()), _slope(depth, f, MIN_DEPTH_SPAN_M),
            _slope(t, f, MIN_TIME_SPAN_S), float(depth[-1]), float(t[-1] - t[0]), drop,
            float(np.mean(np.where(f > _TINY_FORCE_N, lateral, 0.0)))]


def haptic_features(trace: HapticTrace) -> np.ndarray:
    """The trace's features in ``HAPTIC_FEATURES`` order (units there), all finite. (N_HAPTIC,)"""
    magnitude = np.linalg.norm(trace.force_n, axis=1) if len(trace.phase) else np.zeros(0)
    contact, mean, stiffness, rate, depth, duration, drop, lateral = _window_features(
        trace, magnitude, skewer_window(trace.phase))
    push = np.array([p in _PUSH for p in trace.phase], dtype=bool)
    peak = float(magnitude[push].max()) if push.any() else 0.0
    carried = _mean_over(magnitude, trace.phase, _CARRY)
    return np.array([contact, peak, mean, stiffness, rate, depth, duration, drop, lateral,
                     carried], dtype=np.float64)


def no_contact_features() -> np.ndarray:
    """The features of an attempt that never moved (no item detected): all 0. (N_HAPTIC,)"""
    return np.zeros(N_HAPTIC, dtype=np.float64)


__all__ = ["HAPTIC_FEATURES", "HAPTIC_NAMES", "N_HAPTIC", "HapticTrace", "HapticTraceLog",
           "haptic_features", "no_contact_features", "skewer_window"]
