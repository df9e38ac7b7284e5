"""Typed errors of the online experiments (one line each, naming what is valid)."""

from __future__ import annotations

from biteband_sim.errors import BitebandError


class RunFolderError(BitebandError):
    """An output folder that holds another experiment, or a run that exists without --force."""


class ExperimentInputError(BitebandError, ValueError):
    """A missing checkpoint, logged data set or best-set table, or inputs that do not fit
    together (feature dimensions, foods missing from a table)."""
