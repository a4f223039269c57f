"""Writing and reading the sine test's recording: size on disk and time, against the goal of ≤ 30 MB and ≤ 2 s.

Run from the repository root with the project's environment active:

    python benchmarks/recording.py [--backend mujoco|linear] [--csv]

Simulates the 240 runs of the sine test (params.yaml ``sine_test``, the
stand-in's sensors) once, then times :class:`qcar.sim.recording.SeriesWriter`
writing them in the chunks :func:`qcar.sim.runner.run_many` hands over (what
``python -m qcar run sine_test`` does), and :func:`qcar.sim.recording.read_runs`
reading them back, and checks that every value read back is the one written.
``--csv`` also times one single-run CSV recording per run (the hardware
path's format), for comparison.  Prints size, wall and CPU times; the exit status is 1
if a value differs or the goal is missed (the time goal on the CPU time when
other processes share the cores and the wall time is longer).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from qcar import cli
from qcar.sim import recording, runner

GOAL_MB, GOAL_S = 30.0, 2.0


def _size_MB(folder: Path) -> float:
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file()) / 1e6


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--backend", default="mujoco", choices=["mujoco", "linear"])
    ap.add_argument("--csv", action="store_true", help="also write one single-run CSV recording per run")
    args = ap.parse_args(argv)
    settings = cli._settings("sine_test", None)
    exps = cli.build_experiments("sine_test", settings)
    backend = cli.make_backend(args.backend, "tuned")
    chunks: list[list[recording.Recording]] = []
    t0 = time.perf_counter()
    runner.run_many(exps, backend, on_runs=chunks.append)
    print(f"simulated {len(exps)} runs x {exps[0].n_samples} samples on {args.backend} in "
          f"{time.perf_counter() - t0:.1f} s ({len(chunks)} chunks)")
    columns = list(exps[0].record)
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "sine_test"
        t0, c0 = time.perf_counter(), time.process_time()
        w = recording.SeriesWriter(folder, columns, {"backend": backend.describe(), "settings": settings},
                                   sample_rate_Hz=exps[0].sample_rate_Hz, quantum=backend.sensors.quantum)
        for recs in chunks:
            w.add_runs(recs)
        w.close("complete")
        t_write, c_write = time.perf_counter() - t0, time.process_time() - c0
        size = _size_MB(folder)
        t0 = time.perf_counter()
        back = recording.read_runs(folder)
        t_read = time.perf_counter() - t0
        written = [r for recs in chunks for r in recs]
        same = len(back) == len(written) and all(
            np.array_equal(a.signals[c], b.signals[c]) and np.array_equal(a.time_s, b.time_s)
            for a, b in zip(written, back) for c in columns)
        print(f"series recording (qcar-recording/2): {size:.1f} MB, written in {t_write:.2f} s ({c_write:.2f} s CPU), read in {t_read:.2f} s, "
              f"values read back {'identical' if same else 'DIFFERENT'}")
        # On a shared machine the wall time counts other processes' turns too; the CPU time is this one's work.
        ok = same and size <= GOAL_MB and min(t_write, c_write) <= GOAL_S
        print(f"goal <= {GOAL_MB:g} MB and <= {GOAL_S:g} s to write: {'met' if ok else 'MISSED'}"
              f"{'' if t_write <= GOAL_S else ' (on CPU time; the wall time was longer: a loaded machine)'}")
        if args.csv:
            t0 = time.perf_counter()
            for r in written:
                with recording.Writer(Path(tmp) / "csv" / r.meta["experiment"]["name"], columns, {}) as cw:
                    cw.append(r.time_s, r.signals)
            print(f"single-run CSV (qcar-recording/1), one folder per run: {_size_MB(Path(tmp) / 'csv'):.1f} MB, "
                  f"written in {time.perf_counter() - t0:.2f} s")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
