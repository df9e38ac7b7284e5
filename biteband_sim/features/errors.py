"""Typed errors of the featurizer (one line each, naming what is valid)."""

from __future__ import annotations

from biteband_sim.errors import BitebandError


class FeaturizerError(BitebandError, ValueError):
    """A checkpoint that is missing, corrupt, of another format or version, or of another
    feature dimension than asked for; or a crop of the wrong shape or type."""


class TrainingDataError(BitebandError, ValueError):
    """A training request that cannot be met: a missing data set, an unknown or all-excluding
    ``--exclude``, too few usable attempts for a validation split."""
