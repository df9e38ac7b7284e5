"""The error a calibration study raises for a folder or option it cannot use."""

from __future__ import annotations

from biteband_sim.errors import BitebandError


class CalibrationError(BitebandError):
    """A study folder that may not be resumed or overwritten as asked, or an unusable option."""


__all__ = ["CalibrationError"]
