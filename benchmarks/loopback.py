"""Rig protocol on loopback at 1 kHz: loop jitter and command-to-measurement latency.

Run from the repository root with the project's environment active:

    python benchmarks/loopback.py [--duration 10] [--in-process]

Starts ``python -m qcar emulate`` in its own process (as a real target is its
own machine; ``--in-process`` runs it in a thread instead), paced in real time
at 1 kHz with the MuJoCo rig behind it, and runs a closed-loop experiment on
it through the hardware backend (``run_experiment``: dry run, recording,
ramp-out and all).  Both sides use ``time.monotonic_ns``, one clock on one
machine, so the emulator's log and the host's packet timestamps combine into:

* tick period: time between successive ticks of the target (jitter = period − 1 ms);
* round trip at the target: MEASUREMENT k sent → COMMAND k received (must be < 1 ms,
  else the target holds the previous command);
* one way host → target: COMMAND k sent by the host → received by the target;
* host turnaround: MEASUREMENT k received → COMMAND k sent (controller, safety, bookkeeping).

Prints percentiles in µs; asserts nothing.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import control as ct
import numpy as np
import yaml

from qcar.sim import experiment, signals
from qcar.sim.controller import DiscreteController

from qcar.science import models

from qcar.repro import standin
from qcar.hardware import backend, config, emulator

FS = 1000.0


def controller() -> DiscreteController:
    # A spring and a filtered damper across the suspension (stable on the §4.3.2 rig).
    K = ct.ss(ct.tf([-50.0, 0.0], [1 / 100**2, 2 / 100, 1.0])) + ct.ss([], [], [], [[-200.0]])
    K = ct.ss(K.A, K.B, K.C, K.D, inputs=[models.DEFLECTION], outputs=[models.FORCE], name="K_bench")
    return DiscreteController.from_continuous(K, 1 / FS)


def pct(x: np.ndarray) -> str:
    p = np.percentile(x, [1, 50, 90, 99, 99.9])
    return "  ".join(f"{v:8.1f}" for v in p) + f"  {np.max(x):9.1f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=10.0, help="experiment length [s]")
    ap.add_argument("--in-process", action="store_true", help="emulator in a thread of this process")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="qcar-loopback-"))
    d = yaml.safe_load(config.EXAMPLE_PATH.read_text())
    d["emulator"].update(port=0, speed=1.0, sensors="standin")
    (tmp / "emu.yaml").write_text(yaml.safe_dump(d))
    t = signals.time_vector(args.duration, FS)
    exp = experiment.Experiment("loopback", FS, road_m=signals.sine(t, 0.005, 20.0), controller=controller(), seed=1)

    if args.in_process:
        emu = emulator.Emulator(standin.rig_config(models.QuarterCarParams.tuned()), sensors=standin.sensors(),
                                speed=1.0).start()
        port = emu.address[1]
    else:
        proc = subprocess.Popen([sys.executable, "-m", "qcar", "emulate", "--rig-config", str(tmp / "emu.yaml"),
                                 "--sessions", "1", "--log", str(tmp / "emu.json")], stdout=subprocess.PIPE, text=True)
        port = int(re.search(r":(\d+) ", proc.stdout.readline()).group(1))
    cfg = dataclasses.replace(config.load(config.EXAMPLE_PATH), rig_address=("127.0.0.1", port))
    t0 = time.monotonic()
    rec = backend.run_experiment(exp, cfg, tmp / "rec")
    wall = time.monotonic() - t0
    if args.in_process:
        emu.sessions[-1].done.wait(5.0)
        emu.stop()
        log = emulator.log_summary(emu.sessions[-1])
    else:
        proc.wait(timeout=30)
        log = json.loads((tmp / "emu.json").read_text())[0]

    n = exp.n_samples
    tick = np.asarray(log["tick_ns"][:n], dtype=np.int64)
    recv = {}
    one_way = []
    for recv_ns, host_ts, seq, _ in log["commands"]:
        if seq < n and seq not in recv:
            recv[seq] = recv_ns
            one_way.append(recv_ns - host_ts)
    ks = np.array(sorted(recv))
    rtt = (np.array([recv[k] for k in ks]) - tick[ks]) / 1e3
    period = np.diff(tick) / 1e3
    c = rec.meta["backend"]["counts"]
    turn = rec.meta["backend"]["timing"]["host_turnaround_us_p50_p99_max"]
    held = sum(1 for a in log["applied"][:n] if a[3] != "ok")
    print(f"loopback benchmark: {n} samples at {FS:g} Hz ({args.duration:g} s, wall {wall:.2f} s incl. handshake, "
          f"dry run, ramp-out), emulator {'in-process' if args.in_process else 'in its own process'}")
    print(f"{'[µs]':36s}{'p1':>8s}  {'p50':>8s}  {'p90':>8s}  {'p99':>8s}  {'p99.9':>8s}  {'max':>9s}")
    print(f"{'tick period (nominal 1000)':36s}{pct(period)}")
    print(f"{'|jitter| = |period - 1000|':36s}{pct(np.abs(period - 1e6 / FS))}")
    print(f"{'target round trip meas k -> cmd k':36s}{pct(rtt)}")
    print(f"{'one way host -> target (command)':36s}{pct(np.asarray(one_way) / 1e3)}")
    print(f"host turnaround meas k received -> cmd k sent: p50 {turn[0]:.1f}, p99 {turn[1]:.1f}, max {turn[2]:.1f} µs")
    print(f"commands on time {n - held} / {n} (held by the target: {held}); host counters: lost {c['lost_samples']}, "
          f"late {c['late_commands_reported']}, skipped {c['skipped_commands']}, malformed {c['malformed']}")


if __name__ == "__main__":
    main()
