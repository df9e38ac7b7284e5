"""The force-threshold stop: a low-pass filtered F/T signal watched against a force threshold.

ADA's force-threshold controller watches the F/T sensor at sensor rate and stops the arm the
moment the (filtered, tared) force reaches the strategy's threshold. ``ForceGuard`` is that
watch, in plain numpy: the caller reads the sensor after each physics step, feeds the raw
wrench to ``update`` and, when it reports a trip, freezes the servo targets itself.

The filter is first order, ``y += gain * (x - y)`` with ``gain = min(1, dt / tau)``, seeded
with the first sample after a ``reset``; its state carries over from one watch window (one
control tick) to the next, so a sustained push builds up across ticks.
"""

from __future__ import annotations

import numpy as np

# Time constant of the F/T signal's first-order low-pass filter that the force threshold
# watches [s]: a 5 Hz cutoff, within the range of the Nano25's Net F/T filter settings (ATI Net
# F/T manual: 2.9 Hz to 838 Hz), and the same time constant as the skin's response
# (``physics.skewer.SKIN_RESPONSE_TIME_S``): an impact spike of a few milliseconds neither
# stops the arm nor pierces the skin, a sustained push does either.
FT_FILTER_TIME_S = 0.030


class ForceGuard:
    """First-order filter of a wrench (fx, fy, fz, tx, ty, tz), peak tracking and the trip test.

    Use: ``reset()`` whenever the force is not watched (the filter forgets); ``watch(...)`` at
    the start of each guarded window; ``update(raw)`` after every sensor sample of the window.

    Args:
        time_constant_s: the filter's time constant in [s].
    """

    def __init__(self, time_constant_s: float = FT_FILTER_TIME_S) -> None:
        self.time_constant_s = time_constant_s
        self._filtered: np.ndarray | None = None  # (6,)
        self._gain = 1.0
        self._threshold_n = np.inf
        self._peak: np.ndarray | None = None
        self._peak_n2 = -1.0
        self._tripped = False

    def reset(self) -> None:
        """Forget the filter state: the next sample seeds it."""
        self._filtered = None

    def watch(self, threshold_n: float, timestep_s: float) -> None:
        """Start a window: the threshold in [N], the sample period in [s]; no peak, not tripped."""
        self._gain = min(1.0, float(timestep_s) / self.time_constant_s)
        self._threshold_n = threshold_n
        self._peak, self._peak_n2, self._tripped = None, -1.0, False

    def update(self, raw: np.ndarray) -> bool:
        """Filter one raw wrench sample (6,); True when this sample trips the guard.

        The guard trips once per window, on the first filtered sample whose force magnitude
        reaches the threshold.
        """
        if self._filtered is None:
            self._filtered = raw.copy()
        else:
            self._filtered += self._gain * (raw - self._filtered)
        wrench = self._filtered.copy()
        f2 = float(wrench[0] ** 2 + wrench[1] ** 2 + wrench[2] ** 2)
        if f2 > self._peak_n2:
            self._peak, self._peak_n2 = wrench, f2
        if not self._tripped and f2 >= self._threshold_n**2:
            self._tripped = True
            return True
        return False

    @property
    def filtered(self) -> np.ndarray | None:
        """The current filtered wrench (6,) (a copy), None before the first sample."""
        return None if self._filtered is None else self._filtered.copy()

    @property
    def peak(self) -> np.ndarray | None:
        """The window's filtered sample of largest force magnitude (6,), None before a sample."""
        return self._peak

    @property
    def tripped(self) -> bool:
        """The force reached the threshold in this window."""
        return self._tripped
