"""Do BLAS threads slow the learners down when every core already runs a worker?

    python experiments/bench_blas_threads.py [--dim 2048] [--rows 1300] [--rounds 200]
        [--workers 2] [--repeats 2]

The studies run one worker process per core (``--workers 2`` on 2 cores), and each worker's
numpy calls OpenBLAS, which by default starts a thread per core of its own. Once an action's
regression holds more than d/2 rows, LinUCB's update is O(d^2) BLAS work (Experiment 2, after
its warm start; the warm start itself), so the workers' BLAS threads compete for the same
cores. This script runs ``--workers`` processes at once, each a LinUCB at ``--dim`` whose six
actions are first given ``--rows`` rows (untimed) and which then chooses and learns for
``--rounds`` rounds (timed), once with the BLAS thread count left as it is and once with it set
to 1 (``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS``, ``MKL_NUM_THREADS`` in the workers'
environment), alternating ``--repeats`` times, and prints the mean time per round of each and
their ratio. It also checks that both settings learn the same matrices to the bit (a digest of
each worker's final state): a thread limit must not change an outcome.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import statistics
import subprocess
import sys
from collections.abc import Sequence

THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")

WORKER = r"""
import hashlib, sys, time
import numpy as np
from biteband_sim.bandit import LinUCB
dim, rows, rounds = (int(v) for v in sys.argv[1:4])
rng = np.random.default_rng(0)
policy = LinUCB(dim=dim, seed=0, alpha=0.01)
for _ in range(rows):
    x = np.maximum(rng.normal(size=dim), 0.0)
    for a in range(policy.n_actions):
        policy.learn(x, a, float(rng.random() < 0.5), 1.0)
contexts = np.maximum(rng.normal(size=(rounds, dim)), 0.0)
t0 = time.perf_counter()
for x in contexts:
    a, probs = policy.choose(x)
    policy.learn(x, int(a), float(rng.random() < 0.5), float(probs[a]))
elapsed = time.perf_counter() - t0
digest = hashlib.sha256(np.concatenate([policy.theta.ravel(),
                                        policy.lower_bounds(contexts[0])]).tobytes())
print(elapsed / rounds, digest.hexdigest())
"""


def run_once(dim: int, rows: int, rounds: int, workers: int, limited: bool) -> list[tuple[float, str]]:
    """``workers`` processes at once; each worker's (seconds per round, state digest)."""
    env = dict(os.environ)
    for name in THREAD_VARIABLES:
        if limited:
            env[name] = "1"
    procs = [subprocess.Popen([sys.executable, "-c", WORKER, str(dim), str(rows), str(rounds)],
                              stdout=subprocess.PIPE, text=True, env=env)
             for _ in range(workers)]
    out = []
    for proc in procs:
        stdout, _ = proc.communicate()
        if proc.returncode != 0:
            raise SystemExit(f"error: a worker failed with status {proc.returncode}")
        seconds, digest = stdout.split()
        out.append((float(seconds), digest))
    return out


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dim", type=int, default=2048)
    ap.add_argument("--rows", type=int, default=1300, help="rows per action before the timing")
    ap.add_argument("--rounds", type=int, default=200)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args(argv)
    if min(args.dim, args.rounds, args.workers, args.repeats) < 1 or args.rows < 0:
        print("error: --dim, --rounds, --workers and --repeats must be >= 1, --rows >= 0",
              file=sys.stderr)
        return 2
    times: dict[bool, list[float]] = {False: [], True: []}
    digests: dict[bool, set[str]] = {False: set(), True: set()}
    for _ in range(args.repeats):
        for limited in (False, True):
            for seconds, digest in run_once(args.dim, args.rows, args.rounds, args.workers,
                                            limited):
                times[limited].append(seconds)
                digests[limited].add(digest)
    default, one = statistics.mean(times[False]), statistics.mean(times[True])
    print(f"{args.workers} workers at once, d = {args.dim}, {args.rows} rows per action, "
          f"{args.rounds} rounds, {args.repeats} repeats")
    print(f"  BLAS threads as they are: {1e3 * default:.1f} ms per round")
    print(f"  BLAS threads set to 1:    {1e3 * one:.1f} ms per round")
    print(f"  ratio (as they are / 1):  {default / one:.2f}")
    same = digests[False] == digests[True] and len(digests[False]) == 1
    print(f"  the same learned state to the bit: {'yes' if same else 'NO'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
