"""experiments/bench_blas_threads.py: learners timed with and without a BLAS thread limit."""

from __future__ import annotations

from script_loader import load_script


def test_a_worker_reports_its_time_per_round_and_a_digest_of_what_it_learned():
    s = load_script("bench_blas_threads")
    runs = [s.run_once(dim=8, rows=3, rounds=4, workers=2, limited=limited)
            for limited in (False, True)]
    for run in runs:
        assert len(run) == 2 and all(seconds > 0 for seconds, _ in run)
        assert run[0][1] == run[1][1]  # the same inputs learn the same state
    assert runs[0][0][1] == runs[1][0][1]  # too small for BLAS to thread: the same bits


def test_bad_arguments_are_refused_in_one_line(capsys):
    assert load_script("bench_blas_threads").main(["--rounds", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--rounds" in err[0]
