"""The hardware backend against the loopback emulator: the direct MuJoCo run's samples, and safe behaviour under faults.

Most runs are in lockstep (the emulator waits for each command, so results do
not depend on this machine's load); one is paced in real time.  Every run is
checked against the emulator's own log: each recorded sample is the one the
emulator measured, bit for bit, and lost samples are exactly those whose two
carrying packets were both dropped.
"""

from __future__ import annotations

import dataclasses
import math
import time

import control as ct
import numpy as np
import pytest

from qcar.sim import backends, catalog, experiment, recording, runner, signals
from qcar.sim.controller import DiscreteController

from qcar.science import models

from qcar.repro import standin
from qcar.hardware import backend as hb, config, emulator, faults, protocol as P, safety

FS = 1000.0
SENSORS = standin.sensors()
HOST_WATCHDOG_S = 0.25   # generous: this shared 2-core machine can stall a process for ~0.1 s
TARGET_WATCHDOG_S = 0.5
LOCKSTEP_TIMEOUT_S = 0.01


@pytest.fixture(scope="module")
def rig_cfg():
    return standin.rig_config(models.QuarterCarParams.tuned())


def _adapter_cfg(address, **safety_changes):
    cfg = config.load(config.EXAMPLE_PATH)
    s = dataclasses.replace(cfg.safety, **{"watchdog_s": HOST_WATCHDOG_S, "ramp_in_s": 0.0, "ramp_out_s": 0.02,
                                           **safety_changes})
    return dataclasses.replace(cfg, rig_address=address, safety=s)


def _stable_controller():
    # test_experiment's spring and filtered damper: u = -(200 + 50 s / (s/100 + 1)^2) y, a stable loop on the rig.
    K = ct.ss(ct.tf([-50.0, 0.0], [1 / 100**2, 2 / 100, 1.0])) + ct.ss([], [], [], [[-200.0]])
    K = ct.ss(K.A, K.B, K.C, K.D, inputs=[models.DEFLECTION], outputs=[models.FORCE], name="K_test")
    return DiscreteController.from_continuous(K, 1 / FS)


def _closed_loop(duration_s=0.6, seed=11):
    t = signals.time_vector(duration_s, FS)
    return experiment.Experiment("cl", FS, road_m=signals.sine(t, 0.005, 20.0), controller=_stable_controller(), seed=seed)


def _run(rig_cfg, exp, tmp_path, *, speed=0.0, fault=None, **safety_changes):
    emu = emulator.Emulator(rig_cfg, sensors=SENSORS, speed=speed, faults=fault, target_watchdog_s=TARGET_WATCHDOG_S,
                            lockstep_timeout_s=LOCKSTEP_TIMEOUT_S).start()
    folder = tmp_path / f"rec{len(list(tmp_path.iterdir()))}"
    err = None
    try:
        hb.run_experiment(exp, _adapter_cfg(emu.address, **safety_changes), folder)
    except (hb.HardwareError, safety.SafetyStop) as exc:
        err = exc
    finally:
        assert emu.sessions and emu.sessions[-1].done.wait(2.0)
        emu.stop()
    return recording.read(folder), emu.sessions[-1], err


def _assert_matches_log(rec, log):
    """Every recorded sample is the emulator's; NaN rows are lost samples, and only those whose packets k+1, k+2 both dropped."""
    fate = {k: f for k, _, f in log.sent}
    lost = [k for k in range(len(rec)) if fate.get(k + 1) == "dropped" and fate.get(k + 2) == "dropped"]
    nan_rows = [k for k in range(len(rec)) if np.isnan(rec.signals[models.DEFLECTION][k])]
    assert nan_rows == lost
    assert rec.meta["backend"]["counts"]["lost_samples"] == len(lost)
    for name, values in rec.signals.items():
        want = np.array([log.samples[k][name] if k not in lost else np.nan for k in range(len(rec))])
        np.testing.assert_array_equal(values, want, err_msg=name)


def _direct(rig_cfg, exp):
    return runner.run(exp, backends.MujocoBackend(rig_cfg, sensors=SENSORS))


# --------------------------------------------------------------------------
# Equality with the direct MuJoCo backend


def test_sine_test_subset_equals_the_direct_mujoco_run_bit_for_bit(rig_cfg, tmp_path):
    runs = catalog.sine_test(amplitude_m=0.005, sample_rate_Hz=FS, seed=20150, frequencies_rad_s=[3.0, 60.0])
    for exp in (runs[0], runs[5]):
        exp = dataclasses.replace(exp, road_m=exp.road_m[:800], force_N=None)
        rec, log, err = _run(rig_cfg, exp, tmp_path)
        ref = _direct(rig_cfg, exp)
        assert err is None and rec.meta["status"] == "complete" and len(rec) == exp.n_samples
        assert set(rec.signals) == set(ref.signals) == set(experiment.ALL_SIGNALS)
        for s in ref.signals:
            np.testing.assert_array_equal(rec.signals[s], ref.signals[s], err_msg=s)   # tolerance: zero
        _assert_matches_log(rec, log)
        assert rec.meta["backend"]["backend"] == "hardware" and rec.meta["backend"]["counts"]["lost_samples"] == 0


def test_closed_loop_appendix_b_equals_the_direct_mujoco_run_bit_for_bit(rig_cfg):
    # The printed Appendix B controller (its loop with the tuned plant is slowly unstable, +0.23 /s:
    # run_experiment's check would refuse it, so this drives the backend directly for 1 s).
    K = DiscreteController.from_continuous(models.appendix_b_controller(), 1 / FS)
    road = catalog.road_profiles(duration_s=1.0, sample_rate_Hz=FS, seeds=(1, 2), band_rad_s=(1.0, 100.0),
                                 peak_m=0.045)[1][0]
    exp = catalog.road_test(road, sample_rate_Hz=FS, controller=K, name="road_test_profile2_appendix_b", seed=3)
    ref = _direct(rig_cfg, exp)
    with emulator.Emulator(rig_cfg, sensors=SENSORS, speed=0.0) as emu:
        cfg = _adapter_cfg(emu.address)
        # Profile 2 starts at x_r = 1.5 cm: without a ramp-in its first command is a 15 m/s road step, which the
        # example limit refuses (see the CLI test); the emulator's road follows it, so lift that one limit here.
        cfg = dataclasses.replace(cfg, safety=dataclasses.replace(
            cfg.safety, limits={**cfg.safety.limits, "road_velocity_m_s": 100.0}))
        from qcar.hardware.transport import UdpTransport
        with UdpTransport(peer=emu.address) as tr:
            hw = hb.HardwareBackend(tr, sample_rate_Hz=FS, watchdog_s=HOST_WATCHDOG_S,
                                    force_limit_N=cfg.safety.effective("upper_force_N"))
            rec = runner.run(exp, safety.Guard(hw, cfg.safety))
            hw.finish(0.01)
    assert np.max(np.abs(ref.signals[models.FORCE])) > 1.0     # the controller acts
    for s in ref.signals:
        np.testing.assert_array_equal(rec.signals[s], ref.signals[s], err_msg=s)
    assert rec.meta["force_peak_commanded_N"] == ref.meta["force_peak_commanded_N"]


def test_real_time_run_is_paced_and_records_what_the_rig_did(rig_cfg, tmp_path):
    exp = _closed_loop(duration_s=0.4)
    t0 = time.monotonic()
    rec, log, err = _run(rig_cfg, exp, tmp_path, speed=1.0)
    wall = time.monotonic() - t0
    assert err is None and rec.meta["status"] == "complete"
    ticks = np.diff(log.tick_ns[:exp.n_samples]) / 1e9
    assert wall >= exp.duration_s and np.mean(ticks) == pytest.approx(1 / FS, rel=0.05)   # paced, not faster
    _assert_matches_log(rec, log)
    # The emulator's account replayed on the direct backend: the rig did exactly what was logged.  On a busy
    # machine a few commands may miss their tick (the target holds the last one); without that, the run equals
    # the direct closed loop too.
    applied = log.applied[:exp.n_samples]
    replay = experiment.Experiment("replay", FS, road_m=[a[1] for a in applied], force_N=[a[2] for a in applied],
                                   seed=exp.seed)
    ref = _direct(rig_cfg, replay)
    for s in rec.signals:
        np.testing.assert_array_equal(rec.signals[s], ref.signals[s], err_msg=s)
    held = [a for a in applied if a[3] != "ok"]
    # every held command is reported late by the target (the last one may fall after the final measurement)
    assert rec.meta["backend"]["counts"]["late_commands_reported"] + 1 >= len(held)
    if not held:
        direct = _direct(rig_cfg, exp)
        np.testing.assert_array_equal(rec.signals[models.DEFLECTION], direct.signals[models.DEFLECTION])


# --------------------------------------------------------------------------
# Faults


def test_measurement_loss_loses_only_doubly_dropped_samples(rig_cfg, tmp_path):
    rec, log, err = _run(rig_cfg, _closed_loop(), tmp_path, fault=faults.FaultConfig(seed=4, loss_rate=0.15))
    assert err is None and rec.meta["status"] == "complete" and len(rec) == 600
    dropped = sum(f == "dropped" for _, _, f in log.sent)
    c = rec.meta["backend"]["counts"]
    assert dropped > 50 and c["recovered_from_prev2"] > 0 and 0 < c["lost_samples"] < 0.05 * 600
    _assert_matches_log(rec, log)


def test_command_loss_is_held_by_the_target_and_recorded_as_applied(rig_cfg, tmp_path):
    rec, log, err = _run(rig_cfg, _closed_loop(), tmp_path, fault=faults.FaultConfig(seed=5, command_loss_rate=0.1))
    assert err is None and rec.meta["status"] == "complete"
    _assert_matches_log(rec, log)
    held = [k for k, _, _, how in log.applied if how == "held"]
    assert len(held) == log.counts["dropped_commands"] > 20
    assert rec.meta["backend"]["counts"]["late_commands_reported"] >= len(held) - 1
    # A held sample applied the previous command's force, and the recording says so.
    k = held[0]
    assert rec.signals[models.FORCE][k] == log.applied[k - 1][2]


@pytest.mark.parametrize("fault,counter", [
    (faults.FaultConfig(seed=6, duplicate_rate=0.1), "duplicate"),
    (faults.FaultConfig(seed=7, reorder_rate=0.1), "out_of_order"),
])
def test_duplicated_and_reordered_packets_are_ignored_and_counted(rig_cfg, tmp_path, fault, counter):
    rec, log, err = _run(rig_cfg, _closed_loop(), tmp_path, fault=fault)
    assert err is None and rec.meta["status"] == "complete"
    _assert_matches_log(rec, log)
    if counter == "duplicate":
        n = sum(f == "duplicated" for _, _, f in log.sent)
    else:   # a held-back packet goes out after the next one sent (the last of a session may never go out)
        sent_after = [k for k, _, f in log.sent if f in ("sent", "duplicated")]
        n = sum(f == "held back" and any(j > k for j in sent_after) for k, _, f in log.sent)
    assert n > 20 and rec.meta["backend"]["counts"][counter] == n
    assert rec.meta["backend"]["counts"]["lost_samples"] == 0


def test_delay_and_a_short_stall_keep_the_run_going(rig_cfg, tmp_path):
    fault = faults.FaultConfig(delay_s=0.0005, stall_at_sample=300, stall_s=0.5 * HOST_WATCHDOG_S)
    rec, log, err = _run(rig_cfg, _closed_loop(), tmp_path, fault=fault)
    assert err is None and rec.meta["status"] == "complete" and len(rec) == 600
    assert any("stall" in e for e in log.events)
    _assert_matches_log(rec, log)


def _zero_force_within_watchdog(log, last_measurement_ns):
    """The host's ESTOP zero-force command, as the emulator received it, was sent within the watchdog time."""
    zero = [(host_ts, cmd) for _, host_ts, _, cmd in log.commands if cmd.flags & P.CommandFlag.ESTOP]
    assert zero and all(cmd.upper_force_N == 0.0 for _, cmd in zero)
    delay_s = (zero[0][0] - last_measurement_ns) / 1e9
    assert HOST_WATCHDOG_S <= delay_s <= HOST_WATCHDOG_S + 0.1, delay_s


def test_a_long_stall_trips_the_host_watchdog_zero_force_stop_and_aborted_recording(rig_cfg, tmp_path):
    fault = faults.FaultConfig(stall_at_sample=250, stall_s=3 * HOST_WATCHDOG_S)
    rec, log, err = _run(rig_cfg, _closed_loop(), tmp_path, fault=fault)
    assert isinstance(err, hb.WatchdogTripped)
    assert rec.meta["status"] == "aborted" and "WatchdogTripped" in rec.meta["reason"]
    assert len(rec) == 249 and rec.meta["n_samples"] == 249       # samples 0..248 came in packets up to 249
    _assert_matches_log(rec, log)
    last_sent = max(t for k, t, _ in log.sent if k == 249)
    _zero_force_within_watchdog(log, last_sent)
    assert "STOP from host" in log.end_reason and log.applied[-1][2] == 0.0
    assert rec.meta["backend"]["shutdown"]["how"].startswith("watchdog")


def test_a_dead_link_keeps_every_sample_and_both_watchdogs_zero_the_force(rig_cfg, tmp_path):
    rec, log, err = _run(rig_cfg, _closed_loop(), tmp_path, fault=faults.FaultConfig(dead_after_samples=200))
    assert isinstance(err, hb.WatchdogTripped) and rec.meta["status"] == "aborted"
    assert len(rec) == 199
    _assert_matches_log(rec, log)
    # The target's own watchdog: force zero within target_watchdog_s (+ one lockstep wait) of the last command.
    last_cmd_ns = max(recv for recv, _, seq, _ in log.commands)
    k = log.watchdog_tick
    assert log.applied[k][3] == "watchdog" and log.applied[k][2] == 0.0
    assert all(abs(f) > 0 for _, _, f, how in log.applied[190:k] if how == "ok")
    assert (log.tick_ns[k] - last_cmd_ns) / 1e9 <= TARGET_WATCHDOG_S + LOCKSTEP_TIMEOUT_S + 0.1


def test_acceleration_spikes_are_recorded_as_measured(rig_cfg, tmp_path):
    fault = faults.FaultConfig(seed=8, spike_rate=0.02, spike_signal=models.ACCELERATION, spike_size=50.0)
    rec, log, err = _run(rig_cfg, _closed_loop(), tmp_path, fault=fault)
    assert err is None and rec.meta["status"] == "complete"
    _assert_matches_log(rec, log)
    ref = _direct(rig_cfg, _closed_loop())
    diff = rec.signals[models.ACCELERATION] - ref.signals[models.ACCELERATION]
    spiked = [k for k in log.spikes if k < 600]
    assert len(spiked) > 5 and np.flatnonzero(diff).tolist() == spiked   # a spike changes nothing else
    np.testing.assert_allclose(diff[spiked], 50.0, rtol=1e-9)


def test_a_deflection_spike_beyond_the_stroke_stops_the_run_safely(rig_cfg, tmp_path):
    fault = faults.FaultConfig(seed=9, spike_rate=0.01, spike_signal=models.DEFLECTION, spike_size=0.2)
    rec, log, err = _run(rig_cfg, _closed_loop(), tmp_path, fault=fault)
    first = log.spikes[0]
    # The spike is in the tick reading the controller takes: the run stops before command `first` uses it.
    assert isinstance(err, safety.SafetyStop) and "upper_stroke_m" in str(err) and f"sample {first}" in str(err)
    assert "the controller's input" in str(err)
    assert rec.meta["status"] == "aborted" and len(rec) == first
    assert not [seq for _, _, seq, c in log.commands if seq >= first and c.flags & P.CommandFlag.ENABLE
                and not c.flags & P.CommandFlag.RAMP]
    _assert_matches_log(rec, log)
    # Ramped to zero over estop_ramp_s, then STOP: the last command the rig received has zero force.
    last = [cmd for _, _, seq, cmd in log.commands if cmd.flags & P.CommandFlag.RAMP]
    assert len(last) == math.ceil(0.05 * FS) and last[-1].upper_force_N == 0.0
    assert "STOP from host" in log.end_reason and rec.meta["backend"]["shutdown"]["stop_acknowledged"]


# --------------------------------------------------------------------------
# Bad packets reaching the host


def test_the_backend_ignores_and_counts_malformed_stale_foreign_and_out_of_order_packets():
    import threading

    from qcar.hardware.transport import MemoryTransport, UdpTransport

    host, target = MemoryTransport.pair()
    hw = hb.HardwareBackend(host, sample_rate_Hz=FS, watchdog_s=0.5, force_limit_N=100.0)
    exp = experiment.Experiment("x", FS, road_m=np.zeros(3))
    target.send(P.encode(P.HelloAck(sample_rate_Hz=FS), session=0, sequence=0, timestamp_ns=0))   # stale session

    def answer():   # a scripted target: the handshake, then good packets among bad ones
        h, _ = P.decode(target.recv(2.0))
        s = h.session
        target.send(P.encode(P.HelloAck(sample_rate_Hz=FS, capabilities=7, target_watchdog_s=0.05), session=s,
                             sequence=0, timestamp_ns=0))

        def meas(k, v):
            return P.encode(P.Measurement(tick_deflection_m=v, prev_deflection_m=v, valid=4 if k else 0),
                            session=s, sequence=k, timestamp_ns=k)

        target.send(meas(0, 0.0))
        target.send(b"garbage")                                            # length
        bad = bytearray(meas(1, 1.0))
        bad[40] ^= 1
        target.send(bytes(bad))                                            # crc32
        target.send(P.encode(P.Measurement(), session=s ^ 1, sequence=1, timestamp_ns=0))   # stale session
        target.send(P.encode(P.Command(), session=s, sequence=1, timestamp_ns=0))           # wrong type
        target.send(meas(1, 1.0))
        target.send(meas(1, 1.0))                                          # duplicate
        target.send(meas(0, 9.0))                                          # out of order
        target.send(meas(2, 2.0))
        target.send(meas(3, 3.0))

    th = threading.Thread(target=answer)
    th.start()
    hw.reset(exp)
    out = [hw.step(0.0, 0.0)[models.DEFLECTION] for _ in range(3)]
    th.join()
    assert out == [1.0, 2.0, 3.0]
    c = hw.counts
    assert (c["malformed"], c["stale_session"], c["unexpected_type"], c["duplicate"], c["out_of_order"]) == (2, 2, 1, 1, 1)

    # UDP: datagrams from anyone but the configured rig address are dropped before decoding.
    with UdpTransport(peer=("127.0.0.1", 9)) as a, UdpTransport() as stranger:
        stranger.peer = a.local_address
        stranger.send(P.encode(P.Stop(), session=1, sequence=0, timestamp_ns=0))
        assert a.recv(0.2) is None and a.stats["foreign_dropped"] == 1


def test_binding_a_non_loopback_address_needs_allow_remote():
    from qcar.hardware.transport import TransportError, UdpTransport

    with pytest.raises(TransportError, match="not loopback"):
        UdpTransport(("0.0.0.0", 0))


def test_no_target_is_a_handshake_error_and_an_aborted_empty_recording(tmp_path):
    from qcar.hardware.transport import UdpTransport

    with UdpTransport() as silent:   # a bound port that never answers
        cfg = dataclasses.replace(_adapter_cfg(silent.local_address), handshake_timeout_s=0.3)
        t0 = time.monotonic()
        with pytest.raises(hb.HandshakeError, match="no HELLO_ACK .* within 0.3 s"):
            hb.run_experiment(_closed_loop(), cfg, tmp_path / "r")
        assert time.monotonic() - t0 < 1.0
        hellos = [P.decode(d)[0].type for d in iter(lambda: silent.recv(0.0), None)]
    assert hellos.count(P.PacketType.HELLO) == 3 and P.PacketType.COMMAND not in hellos
    meta = recording.read(tmp_path / "r").meta
    assert meta["status"] == "aborted" and "HandshakeError" in meta["reason"] and meta["n_samples"] == 0


def test_a_target_without_post_command_sampling_gives_the_documented_one_sample_offset(rig_cfg):
    exp = _closed_loop(duration_s=0.3)
    ref = _direct(rig_cfg, exp)
    with emulator.Emulator(rig_cfg, sensors=SENSORS, speed=0.0, post_command_sample=False) as emu:
        cfg = _adapter_cfg(emu.address)
        from qcar.hardware.transport import UdpTransport
        with UdpTransport(peer=emu.address) as tr:
            hw = hb.HardwareBackend(tr, sample_rate_Hz=FS, watchdog_s=HOST_WATCHDOG_S,
                                    force_limit_N=cfg.safety.effective("upper_force_N"))
            rec = runner.run(exp, safety.Guard(hw, cfg.safety))
            hw.finish(0.01)
    assert "one-sample offset" in rec.meta["backend"]["timing"]["acceleration"]
    assert "POST_COMMAND_SAMPLE" not in rec.meta["backend"]["rig"]["capabilities"]
    for s in (models.ROAD, models.DEFLECTION, models.FORCE, models.BODY_DISPLACEMENT, models.UNSPRUNG_DISPLACEMENT):
        np.testing.assert_array_equal(rec.signals[s], ref.signals[s], err_msg=s)
    # a_k = C_a x_k + D_a u_{k-1} instead of C_a x_k + D_a u_k, with D_a = 1 / m_s
    f = ref.signals[models.FORCE]
    expected = ref.signals[models.ACCELERATION] - (f - np.concatenate([[0.0], f[:-1]])) / rig_cfg.params.m_s
    np.testing.assert_allclose(rec.signals[models.ACCELERATION], expected, rtol=0, atol=1e-12)
    assert np.max(np.abs(np.diff(f))) / rig_cfg.params.m_s > 1e-3     # the offset is visible, not vanishing


def test_a_slow_disk_does_not_delay_the_ramp_out(rig_cfg, tmp_path, monkeypatch):
    """Real time, fsync taking 0.15 s (> the target's 0.05 s watchdog): the rig is brought to rest before any disk I/O."""
    real_fsync = recording.os.fsync

    def slow_fsync(fd):
        time.sleep(0.15)
        real_fsync(fd)

    monkeypatch.setattr(recording.os, "fsync", slow_fsync)
    t = signals.time_vector(0.5, FS)
    exp = experiment.Experiment("slow_disk", FS, road_m=signals.sine(t, 0.005, 20.0), force_N=np.full(t.size, 2.0),
                                seed=1)
    emu = emulator.Emulator(rig_cfg, sensors=SENSORS, speed=1.0, target_watchdog_s=0.05).start()
    folder = tmp_path / "rec"
    try:
        hb.run_experiment(exp, _adapter_cfg(emu.address, ramp_out_s=0.2), folder)
    finally:
        assert emu.sessions and emu.sessions[-1].done.wait(2.0)
        emu.stop()
    log = emu.sessions[-1]
    tail = [(f, how) for k, _, f, how in log.applied if k >= t.size]
    assert not any(how == "watchdog" for _, how in tail), "the target's watchdog cut the force: the host went silent"
    assert abs(tail[-1][0]) < 0.05 * 2.0             # ramped to (nearly) zero, not cut
    meta = recording.read(folder).meta
    assert meta["status"] == "complete" and meta["backend"]["shutdown"]["how"].startswith("ramp-out over 200 samples")
    assert log.end_reason.startswith("STOP from host")
