"""Finished trials of a run in progress, kept so an interrupted run can be resumed.

While an experiment runs, every trial that finishes is written to
``<run folder>/trials/<learner>-seed<NNN>.pkl`` (``tagged_pickle``: atomically, tagged with the
run's experiment key). ``exp1/exp2 --resume`` reuses the trials found there and runs only the others; a trial is
a pure function of its job, so the resumed run's table is the one an uninterrupted run writes.
Experiment 2's pretrained oracles wait in ``trials/pretrain/`` (``online.pretrain``) for the
trials that load them. The folder is removed once ``attempts.parquet`` and ``summary.json`` are
written. Pickles keep exact types and floats; only files this package wrote into a run folder
that the user claimed are read.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from biteband_sim.online.trial import TrialJob, TrialResult
from biteband_sim.tagged_pickle import read_tagged, write_tagged

FORMAT_NAME = "biteband-trial"
FOLDER_NAME = "trials"


class TrialCache:
    """The ``trials/`` folder of one run (experiment key ``key``)."""

    def __init__(self, run_folder: Path, key: str) -> None:
        self.folder = Path(run_folder) / FOLDER_NAME
        self.key = key

    def path(self, job: TrialJob) -> Path:
        return self.folder / f"{job.learner}-seed{job.seed_index:03d}.pkl"

    def load(self, job: TrialJob) -> TrialResult | None:
        """The job's finished trial, or None when it is missing, unreadable or from another run."""
        result = read_tagged(self.path(job), FORMAT_NAME, self.key, TrialResult)
        if result is None or (result.learner, result.seed_index) != (job.learner, job.seed_index):
            return None
        return result

    def save(self, job: TrialJob, result: TrialResult) -> None:
        write_tagged(self.path(job), FORMAT_NAME, self.key, result)

    def clear(self) -> None:
        shutil.rmtree(self.folder, ignore_errors=True)
