"""MuJoCo rig throughput: the project's experiment paths against the bare C step loop.

Run from the repository root with the project's environment active:

    python benchmarks/rig.py

All rates are physics steps (= samples at 1 kHz, one RK4 step per sample)
per second on the same model, single-threaded unless marked, best of three:

* bare:        ``mujoco.mj_step(m, d, nstep=N)``, no Python per step;
* open loop:   an experiment through ``experiment.run_many`` (``mujoco.rollout``);
* open loop, per-sample path: ``experiment.run`` (what a streamed rig run does);
* closed loop: ``experiment.run`` with a 6th-order discrete controller in the loop;
* sine test:   the whole §4.3.2 test (48 × 5 × 9 s at 1 kHz), all cores.

Goals: open loop >= 0.8x and closed loop >= 0.6x the bare rate; the
sine test under 10 s on a 2-core machine.  Prints; asserts nothing.
"""

from __future__ import annotations

import os
import time

import control as ct
import mujoco
import numpy as np

from qcar.sim import backends, catalog, experiment, rig, runner, signals
from qcar.sim.controller import DiscreteController

from qcar.science import models

from qcar.repro import results


def best(fn, repeats: int = 3) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def controller(dt: float) -> DiscreteController:
    # Spring + filtered damper across the suspension, with four extra lags: 6 states like App. C.
    K = ct.ss(ct.tf([-50.0, 0.0], [1 / 100**2, 2 / 100, 1.0]) * ct.tf([1.0], [1 / 400, 1.0]) ** 4) + \
        ct.ss([], [], [], [[-200.0]])
    K = ct.ss(K.A, K.B, K.C, K.D, inputs=[models.DEFLECTION], outputs=[models.FORCE], name="K_bench")
    return DiscreteController.from_continuous(K, dt)


def main() -> None:
    cfg = rig.RigConfig.from_params(results.params("rig"))
    fs = 1.0 / cfg.timestep_s
    r = rig.Rig(cfg)
    n = 200_000
    bare = n / best(lambda: mujoco.mj_step(r.model, r.data, nstep=n))

    t = signals.time_vector(9.0, fs)
    runs = [experiment.Experiment(f"s{i}", fs, road_m=signals.sine(t, 0.005, 3.0 + i)) for i in range(20)]
    single = backends.MujocoBackend(cfg, nthread=1)
    open_batch = 20 * t.size / best(lambda: runner.run_many(runs, single))
    open_sample = t.size / best(lambda: runner.run(runs[0], single))

    K = controller(1.0 / fs)
    closed = experiment.Experiment("cl", fs, road_m=runs[5].road_m, controller=K)
    rec = runner.run(closed, single)
    assert np.all(np.isfinite(rec.signals[models.FORCE]))
    closed_rate = t.size / best(lambda: runner.run(closed, single))

    sine = catalog.sine_test(amplitude_m=0.005, sample_rate_Hz=fs, seed=1)
    allcores = backends.MujocoBackend(cfg)
    sine_time = best(lambda: runner.run_many(sine, allcores), repeats=2)
    ncpu = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()

    print(f"model: {cfg.integrator}, dt = {cfg.timestep_s} s, nv = {r.model.nv}, {r.model.ntendon} tendons; {ncpu} cores")
    print(f"{'path':48s} {'steps/s':>12s} {'x bare':>8s}  goal")
    for label, rate, goal in (
        ("bare mj_step(m, d, nstep=N)", bare, ""),
        ("open loop, run_many (mujoco.rollout, 1 thread)", open_batch, ">= 0.8"),
        ("open loop, run (per-sample Python loop)", open_sample, ""),
        ("closed loop, run, 6th-order controller", closed_rate, ">= 0.6"),
    ):
        print(f"{label:48s} {rate:12.0f} {rate / bare:8.2f}  {goal}")
    steps = len(sine) * sine[0].n_samples
    print(f"sine test, {len(sine)} runs x {sine[0].n_samples} samples, all cores: {sine_time:.2f} s "
          f"({steps / sine_time:.0f} steps/s, {steps / sine_time / bare:.2f}x bare; goal < 10 s)")


if __name__ == "__main__":
    main()
