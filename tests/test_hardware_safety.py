"""Safety before and during a hardware run: limits stated in full, ramps, dry run, controller files, e-stop.

"Nothing sent to the rig" is checked on a live emulator: it must not have
received a single datagram.
"""

from __future__ import annotations

import copy
import dataclasses
import os
import signal
import time

import control as ct
import numpy as np
import pytest
import yaml

from qcar.sim import backends, catalog, experiment, recording, runner, signals
from qcar.sim.controller import DiscreteController

from qcar.science import models

from qcar.repro import standin
from qcar.hardware import backend as hb, config, controllers, emulator, safety

FS = 1000.0
P0 = models.QuarterCarParams.tuned()


@pytest.fixture(scope="module")
def rig_cfg():
    return standin.rig_config(P0)


@pytest.fixture
def emu(rig_cfg):
    with emulator.Emulator(rig_cfg, speed=0.0, target_watchdog_s=0.5) as e:
        yield e


def _cfg(address, **changes):
    changes.setdefault("watchdog_s", 0.25)   # generous: this shared 2-core machine can stall a process for ~0.1 s
    cfg = config.load(config.EXAMPLE_PATH)
    return dataclasses.replace(cfg, rig_address=address, safety=dataclasses.replace(cfg.safety, **changes))


def _nothing_received(e):
    assert e.transport.stats["received"] == 0 and not e.sessions


def _spring_damper(dt=1 / FS):
    K = ct.ss(ct.tf([-50.0, 0.0], [1 / 100**2, 2 / 100, 1.0])) + ct.ss([], [], [], [[-200.0]])
    return ct.ss(K.A, K.B, K.C, K.D, inputs=[models.DEFLECTION], outputs=[models.FORCE], name="K")


# --------------------------------------------------------------------------
# The safety section: every field stated


def _drop(d, path):
    d = copy.deepcopy(d)
    node = d
    for key in path[:-1]:
        node = node[key]
    del node[path[-1]]
    return d


@pytest.mark.parametrize("path", [("margin",), ("limits",), ("ramp_in_s",), ("ramp_out_s",), ("estop_ramp_s",),
                                  ("watchdog_s",)] + [("limits", name) for name in safety.LIMITS]
                         + [("limits", "upper_force_N", "source")])
def test_a_missing_safety_field_is_named(path):
    with pytest.raises(safety.SafetyConfigError, match=repr(path[-1]) if path[-1] != "source" else "source"):
        safety.SafetyConfig.from_mapping(_drop(safety.EXAMPLE, path))


@pytest.mark.parametrize("path,value,match", [
    (("margin",), 1.0, "margin"), (("margin",), -0.1, "margin"), (("watchdog_s",), 0.0, "watchdog_s"),
    (("limits", "upper_force_N", "value"), float("nan"), "upper_force_N"),
    (("limits", "road_stroke_m", "value"), True, "road_stroke_m"),
])
def test_a_bad_safety_value_is_named(path, value, match):
    d = copy.deepcopy(safety.EXAMPLE)
    node = d
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    with pytest.raises(safety.SafetyConfigError, match=match):
        safety.SafetyConfig.from_mapping(d)


def test_a_rig_config_without_limits_sends_nothing(emu, tmp_path):
    d = yaml.safe_load(config.EXAMPLE_PATH.read_text())
    d["rig"]["port"] = emu.address[1]
    del d["safety"]["limits"]["upper_velocity_m_s"]
    path = tmp_path / "rig.yaml"
    path.write_text(yaml.safe_dump(d))
    with pytest.raises(config.RigFileError, match="missing field 'upper_velocity_m_s'"):
        config.load(path)
    from qcar import cli

    assert cli.main(["run", "step", "--backend", "hardware", "--rig-config", str(path), "--out", str(tmp_path / "r"),
                     "--no-progress"]) == 2
    assert not (tmp_path / "r").exists()
    _nothing_received(emu)


# --------------------------------------------------------------------------
# Ramps and the guard


def test_ramp_in_starts_at_zero_with_zero_slope_and_ramp_out_ends_at_zero():
    w = safety.envelope(1000, FS, 0.2)
    assert w[0] == 0.0 and np.all(np.diff(w) >= 0) and np.all(w[200:] == 1.0)
    assert w[1] < 1e-3 and np.all(np.diff(w[:201]) < np.pi / 2 / 200 + 1e-12)   # raised cosine: gentle at both ends
    tail = safety.ramp_out(50)
    assert tail[-1] == 0.0 and 0.99 < tail[0] < 1.0 and np.all(np.diff(tail) < 0)
    np.testing.assert_array_equal(safety.envelope(10, FS, 0.0), np.ones(10))


def test_the_guard_ramps_every_command_and_clamps_force_to_the_effective_limit():
    cfg = safety.SafetyConfig.from_mapping(dict(safety.EXAMPLE, ramp_in_s=0.1))
    t = signals.time_vector(0.5, FS)
    exp = experiment.Experiment("g", FS, road_m=np.full_like(t, 0.001), force_N=np.full_like(t, 500.0))
    guard = safety.Guard(backends.LinearBackend.from_params(P0, force_limit_N=1e9), cfg)
    with pytest.raises(safety.SafetyStop):   # the unclamped demand would push the rig past its stroke: stopped
        runner.run(exp, guard)
    w = safety.envelope(exp.n_samples, FS, 0.1)
    rec = runner.run(exp, safety.Guard(backends.LinearBackend.from_params(P0, force_limit_N=1e9), cfg,
                                           enforce=False))
    np.testing.assert_allclose(rec.signals[models.ROAD], 0.001 * w, rtol=0, atol=1e-18)
    np.testing.assert_allclose(rec.signals[models.FORCE], np.minimum(500.0 * w, 137.0 * 0.8), rtol=1e-12)


def test_the_guard_clamps_a_block_and_batch_backend_sample_by_sample():
    # The MuJoCo backend has a tight block loop and a batch path that never call step(); wrapped in a
    # guard, the run must still go through the guard's ramp and clamp (109.6 N), not the rig's own
    # actuator limit (137 N) that its fast paths would leave in place.
    cfg = safety.SafetyConfig.from_mapping(dict(safety.EXAMPLE, ramp_in_s=0.05))
    inner = backends.MujocoBackend(standin.rig_config(P0))
    assert isinstance(inner, backends.BlockBackend) and isinstance(inner, backends.BatchBackend)
    guard = safety.Guard(inner, cfg, enforce=False)
    assert not isinstance(guard, (backends.BlockBackend, backends.BatchBackend))
    t = signals.time_vector(0.3, FS)
    exp = experiment.Experiment("clamp", FS, road_m=np.zeros_like(t), force_N=np.full_like(t, 130.0))
    w = safety.envelope(exp.n_samples, FS, 0.05)
    expected = np.minimum(130.0 * w, 137.0 * 0.8)
    for rec in (runner.run(exp, guard), runner.run_many([exp, exp], guard)[1]):
        np.testing.assert_allclose(rec.signals[models.FORCE], expected, rtol=1e-12, atol=1e-12)
        assert np.max(rec.signals[models.FORCE]) == pytest.approx(109.6, rel=1e-12)
    assert guard.counts["force_clamped"] == int(np.sum(130.0 * w > 109.6))
    unguarded = runner.run(exp, inner)
    assert np.max(unguarded.signals[models.FORCE]) == pytest.approx(130.0)   # what the fast path alone applies


def test_the_guard_refuses_an_object_that_is_not_a_backend():
    with pytest.raises(TypeError, match="must be a qcar.sim.backends.Backend"):
        safety.Guard(object(), safety.SafetyConfig.from_mapping(safety.EXAMPLE))


# --------------------------------------------------------------------------
# Dry run


def test_dry_run_refuses_a_force_beyond_the_limit_and_sends_nothing(emu, tmp_path):
    exp = catalog.sine_sum(duration_s=1.0, sample_rate_Hz=FS, seed=2, n_sines=5, band_rad_s=(1.0, 60.0),
                           road_peak_m=0.001, force_peak_N=120.0)
    with pytest.raises(safety.DryRunRefused, match=r"upper_force_N: predicted peak 120 exceeds .* = 109\.6"):
        hb.run_experiment(exp, _cfg(emu.address), tmp_path / "r")
    assert not (tmp_path / "r").exists()
    _nothing_received(emu)


def test_dry_run_refuses_a_predicted_stroke_beyond_the_limit(emu, tmp_path):
    t = signals.time_vector(3.0, FS)
    exp = experiment.Experiment("push", FS, road_m=np.zeros_like(t), force_N=np.full_like(t, 5.0))   # 5 N on 100 N/m
    with pytest.raises(safety.DryRunRefused, match="upper_stroke_m: predicted peak"):
        hb.run_experiment(exp, _cfg(emu.address), tmp_path / "r")
    _nothing_received(emu)


def test_dry_run_report_is_in_the_recording(emu, tmp_path):
    exp = catalog.step(amplitude_m=0.002, start_s=0.1, duration_s=0.3, sample_rate_Hz=FS)
    rec = hb.run_experiment(exp, _cfg(emu.address, ramp_out_s=0.01), tmp_path / "r")
    meta = recording.read(tmp_path / "r").meta
    assert meta["dry_run"]["passed"] and meta["dry_run"]["predicted_peaks"]["upper_stroke_m"] == pytest.approx(
        rec.meta["dry_run"]["predicted_peaks"]["upper_stroke_m"])
    assert meta["backend"]["safety"]["effective_limits"]["upper_force_N"] == pytest.approx(109.6)
    assert meta["status"] == "complete" and meta["backend"]["shutdown"]["stop_acknowledged"]


# --------------------------------------------------------------------------
# Controller files


def _write(tmp_path, name, **fields):
    d = {"format": controllers.FORMAT, "time": "continuous", "input": models.DEFLECTION, "output": models.FORCE}
    d.update(fields)
    path = tmp_path / name
    path.write_text(yaml.safe_dump(d))
    return path


@pytest.mark.parametrize("fields,match", [
    ({"A": [[-1.0, 0.0], [0.0, -1.0]], "B": [[1.0], [1.0]], "C": [[1.0, 1.0]], "D": [[0.0, 0.0]]}, r"\.D: shape \(1, 2\)"),
    ({"A": [[-1.0]], "B": [[1.0, 1.0]], "C": [[1.0]], "D": [[0.0]]}, r"\.B: shape \(1, 2\), expected \(1, 1\)"),
    ({"A": [[-1.0, 0.0]], "B": [[1.0]], "C": [[1.0]], "D": [[0.0]]}, r"\.A: shape \(1, 2\)"),
    ({"A": [[-1.0]], "B": [[1.0]], "C": [[1.0]], "D": [[float("nan")]]}, r"\.D: every entry must be finite"),
    ({"A": [[-1.0]], "B": [[1.0]], "C": [[1.0]], "D": [[0.0]], "input": "body_acceleration_m_s2"}, r"\.input: expected"),
    ({"A": [[-1.0]], "B": [[1.0]], "C": [[1.0]], "D": [[0.0]], "time": "discrete", "dt_s": 0.002}, r"\.dt_s"),
    ({"A": [[-1.0]], "B": [[1.0]], "C": [[1.0]]}, r"missing field 'D'"),
    ({"A": [[-1.0]], "B": [[1.0]], "C": [[1.0]], "D": [[0.0]], "format": "v0"}, r"field 'format'"),
])
def test_a_bad_controller_file_is_named(tmp_path, fields, match):
    with pytest.raises(controllers.ControllerFileError, match=match):
        controllers.load(_write(tmp_path, "K.yaml", **fields), 1 / FS, P0)


def test_an_unstable_closed_loop_is_refused_and_a_stable_one_accepted(tmp_path):
    # Positive feedback of the deflection (u = +2000 y) is a negative spring stiffer than k_s: unstable.
    with pytest.raises(controllers.ControllerFileError, match=r"unstable \(spectral radius 1\.0\d+"):
        controllers.load(_write(tmp_path, "pos.yaml", A=[[-1.0]], B=[[0.0]], C=[[0.0]], D=[[2000.0]]), 1 / FS, P0)
    controllers.save(tmp_path / "sd.yaml", _spring_damper())
    K, report = controllers.load(tmp_path / "sd.yaml", 1 / FS, P0)
    assert report["stable"] and report["spectral_radius"] < 1 and K.order == 2
    ref = DiscreteController.from_continuous(_spring_damper(), 1 / FS)
    for m in "ABCD":
        np.testing.assert_array_equal(getattr(K, m), getattr(ref, m))   # the file carries the exact doubles
    # npz holds the same fields
    np.savez(tmp_path / "sd.npz", format=controllers.FORMAT, time="discrete", dt_s=1 / FS, input=models.DEFLECTION,
             output=models.FORCE, A=ref.A, B=ref.B, C=ref.C, D=ref.D)
    Kz, _ = controllers.load(tmp_path / "sd.npz", 1 / FS, P0)
    np.testing.assert_array_equal(Kz.D, ref.D)


def test_the_cli_refuses_an_unstable_controller_file_and_sends_nothing(emu, tmp_path):
    from qcar import cli

    controllers.save(tmp_path / "B.yaml", models.appendix_b_controller())
    rig_yaml = tmp_path / "rig.yaml"
    d = yaml.safe_load(config.EXAMPLE_PATH.read_text())
    d["rig"]["port"] = emu.address[1]
    rig_yaml.write_text(yaml.safe_dump(d))
    (tmp_path / "road.yaml").write_text("duration_s: 1.0\n")
    args = ["run", "road_test", "--backend", "hardware", "--rig-config", str(rig_yaml), "--config",
            str(tmp_path / "road.yaml"), "--out", str(tmp_path / "r"), "--no-progress"]
    assert cli.main(args + ["--controller-file", str(tmp_path / "B.yaml")]) == 2
    (tmp_path / "road_b.yaml").write_text("duration_s: 1.0\ncontroller: appendix_b\n")   # the built-in one too
    args[args.index(str(tmp_path / "road.yaml"))] = str(tmp_path / "road_b.yaml")
    assert cli.main(args) == 2
    assert not (tmp_path / "r").exists()
    _nothing_received(emu)


# --------------------------------------------------------------------------
# Emergency stop


def test_sigint_during_a_run_ramps_to_zero_stops_and_keeps_the_samples(rig_cfg, tmp_path):
    import threading

    t = signals.time_vector(2.0, FS)
    exp = experiment.Experiment("estop", FS, road_m=signals.sine(t, 0.002, 10.0), force_N=2.0 * np.sin(7 * t))
    with emulator.Emulator(rig_cfg, speed=1.0, target_watchdog_s=0.5) as e:
        cfg = _cfg(e.address, ramp_in_s=0.0)
        def interrupt():   # a real SIGINT once the run is well under way
            while len(e.sessions) == 0 or len(e.sessions[-1].samples) < 300:
                time.sleep(0.005)
            os.kill(os.getpid(), signal.SIGINT)

        with safety.EmergencyStop() as estop:
            threading.Thread(target=interrupt, daemon=True).start()
            with pytest.raises(safety.EmergencyStopped, match="SIGINT"):
                hb.run_experiment(exp, cfg, tmp_path / "r", estop=estop)
        log = e.sessions[-1]
        assert log.done.wait(2.0)
    rec = recording.read(tmp_path / "r")
    assert rec.meta["status"] == "aborted" and "emergency stop: SIGINT" in rec.meta["reason"]
    assert 300 <= len(rec) < exp.n_samples
    ramp = [c for _, _, _, c in log.commands if c.flags & 2]
    assert len(ramp) == int(0.05 * FS) and ramp[-1].upper_force_N == 0.0 and abs(ramp[0].upper_force_N) > 0
    assert log.end_reason.startswith("STOP from host") and "EMERGENCY_STOP" in rec.meta["backend"]["shutdown"]["how"]
    for k in range(len(rec)):   # every sample kept is the emulator's
        assert rec.signals[models.DEFLECTION][k] == log.samples[k][models.DEFLECTION]


def test_a_stop_key_on_a_terminal_triggers_the_emergency_stop(monkeypatch):
    import sys
    import termios

    master, slave = os.openpty()
    stdin = os.fdopen(slave, "r")
    monkeypatch.setattr(sys, "stdin", stdin)
    before = termios.tcgetattr(slave)
    try:
        with safety.EmergencyStop() as estop:
            estop.check()                      # nothing pressed yet
            os.write(master, b"x")             # not a stop key
            os.write(master, b"q")
            assert estop.event.wait(2.0)
            with pytest.raises(safety.EmergencyStopped, match="key 'q' pressed"):
                estop.check()
        assert termios.tcgetattr(slave) == before   # the terminal mode is restored
    finally:
        stdin.close()
        os.close(master)


def test_the_ending_ramps_are_checked_against_the_road_velocity_limit():
    """A road held at 4 cm, ended by a 0.05 s emergency-stop ramp: π 0.04 / (2 0.05) = 1.26 m/s > 0.4 m/s effective."""
    t = signals.time_vector(0.5, FS)
    exp = experiment.Experiment("held", FS, road_m=np.full_like(t, 0.04))
    cfg = safety.SafetyConfig.from_mapping(dict(safety.EXAMPLE, ramp_in_s=0.5, ramp_out_s=1.0))
    problems = safety.check_experiment(exp, cfg)
    assert len(problems) == 1 and "emergency-stop ramp (estop_ramp_s)" in problems[0] and "1.256 m/s" in problems[0]
    slow = safety.SafetyConfig.from_mapping(dict(safety.EXAMPLE, ramp_in_s=0.5, ramp_out_s=1.0, estop_ramp_s=0.2))
    assert safety.check_experiment(exp, slow) == []
    fast_out = safety.SafetyConfig.from_mapping(dict(safety.EXAMPLE, ramp_in_s=0.5, ramp_out_s=0.05, estop_ramp_s=0.2))
    assert "ramp-out (ramp_out_s)" in safety.check_experiment(exp, fast_out)[0]
