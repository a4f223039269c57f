"""Monte Carlo study throughput (qcar.sim.study): per worker, 1 → 2 workers, Dask's per-task cost, a projection.

Run from the repository root with the project's environment active (needs
results/tab_5_synthesis.json, the controller):

    python benchmarks/montecarlo.py [--linear-draws 100] [--mujoco-draws 4]

Measures, on the stage's roads (params.yaml road_test; the MuJoCo path on the
first montecarlo_roadtests.mujoco_duration_s seconds, as the stage runs it):

* draws per second of one worker on the linear and the MuJoCo path (one chunk in
  this process, no Dask);
* the speed-up of the same linear study from 1 to 2 local-cluster workers (the
  ratio of wall times, cluster start-up excluded);
* Dask's overhead per task (round trip of tasks that do nothing, on one worker);
* the projected wall time of 10⁶ draws on 100 workers from these numbers:
  ``N / (100 · r₁ · e) + ⌈N / chunk⌉ / 100 · t_task``, with r₁ the one-worker rate,
  e = S₂ / 2 the parallel efficiency measured from 1 to 2 workers (assumed to hold
  at 100: an optimistic extrapolation from two points) and t_task the per-task overhead.

Prints; asserts nothing.
"""

from __future__ import annotations

import argparse
import math
import shutil
import tempfile
import time
from pathlib import Path

from qcar.sim import study

from qcar.repro import montecarlo, results


def _noop(i: int) -> int:
    return i


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--linear-draws", type=int, default=100)
    ap.add_argument("--mujoco-draws", type=int, default=4)
    ap.add_argument("--tasks", type=int, default=200, help="empty tasks for the per-task overhead")
    args = ap.parse_args()
    p = results.params(montecarlo.SECTION)
    seed = int(p["study_seed"])
    lin = montecarlo.spec("linear", seed)
    mj = montecarlo.spec("mujoco", seed, float(p["mujoco_duration_s"]))
    d_lin = montecarlo.draws("fitted", args.linear_draws, seed)
    d_mj = d_lin[: args.mujoco_draws]

    t0 = time.perf_counter()
    study.run_chunk(lin, d_lin, 0)
    r_lin = args.linear_draws / (time.perf_counter() - t0)
    t0 = time.perf_counter()
    study.run_chunk(mj, d_mj, 0)
    r_mj = args.mujoco_draws / (time.perf_counter() - t0)
    print(f"one worker, linear path: {r_lin:.1f} draws/s ({len(lin.roads)} roads of {lin.n_samples / lin.sample_rate_Hz:g} s)")
    print(f"one worker, MuJoCo path: {r_mj:.2f} draws/s ({len(mj.roads)} roads of {mj.n_samples / mj.sample_rate_Hz:g} s)")

    chunk = max(1, args.linear_draws // 8)
    walls = {}
    tmp = Path(tempfile.mkdtemp(prefix="qcar-montecarlo-bench-"))
    try:
        for workers in (1, 2):
            with study.cluster(workers, timeout_s=120) as client:
                client.gather(client.map(_noop, range(workers * 4)))     # workers warm
                if workers == 1:
                    t0 = time.perf_counter()
                    client.gather(client.map(_noop, range(args.tasks), pure=False))
                    t_task = (time.perf_counter() - t0) / args.tasks
                r = study.run_study(tmp / f"w{workers}", lin, d_lin, chunk_size=chunk, client=client, log=lambda s: None)
                walls[workers] = r["wall_s"]
                print(f"{workers} worker(s): {args.linear_draws} linear draws in chunks of {chunk}: {r['wall_s']:.2f} s"
                      + (f"; dashboard {r['dashboard']}" if workers == 1 else ""))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    speedup = walls[1] / walls[2]
    eff = speedup / 2
    print(f"speed-up 1 → 2 workers: {speedup:.2f} (parallel efficiency {eff:.2f})")
    print(f"Dask overhead per task: {t_task * 1e3:.2f} ms")
    n, w = 1_000_000, 100
    for name, rate, ch in (("linear", r_lin, 1000), ("MuJoCo", r_mj, 50)):
        wall = n / (w * rate * eff) + math.ceil(n / ch) / w * t_task
        print(f"projected: 10⁶ {name} draws on {w} workers (chunks of {ch}): {wall:.0f} s = {wall / 3600:.2f} h")


if __name__ == "__main__":
    main()
