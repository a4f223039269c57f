"""The host's safety against a target that faults, glitches, stalls or answers oddly (emulator, C target, scripted)."""

from __future__ import annotations

import dataclasses
import errno
import json
import os
import signal
import socket
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from qcar.sim import experiment, recording, signals
from qcar.sim.controller import DiscreteController

from qcar.science import models

from qcar.repro import standin
from qcar.hardware import backend as hb, config, emulator, faults, protocol as P, safety
from qcar.hardware.transport import MemoryTransport, Transport, TransportError, UdpTransport

FS = 200.0                  # 5 ms ticks: room for a Python host on a loaded machine (and for the C target)
HOST_WATCHDOG_S = 0.25      # generous: this shared machine can stall a process for ~0.1 s
TARGET_DIR = Path(hb.__file__).with_name("target")


@pytest.fixture(scope="module")
def rig_cfg():
    return standin.rig_config(models.QuarterCarParams.tuned())


def _cfg(address, **safety_changes):
    cfg = config.load(config.EXAMPLE_PATH)
    s = dataclasses.replace(cfg.safety, **{"watchdog_s": HOST_WATCHDOG_S, "ramp_in_s": 0.0, **safety_changes})
    return dataclasses.replace(cfg, rig_address=address, sample_rate_Hz=FS, safety=s)


def _open_loop(n=400, force_N=3.0):
    t = np.arange(n) / FS
    return experiment.Experiment("hs", FS, road_m=signals.sine(t, 0.002, 10.0), force_N=force_N * np.sin(7 * t))


class _Spy(Transport):
    """A UDP link that keeps every datagram it sent (decoded), to check what the host put on the wire."""

    def __init__(self, peer):
        self.inner = UdpTransport(peer=peer)
        self.sent: list[tuple[P.Header, P.Message]] = []
        self.stats = self.inner.stats

    def send(self, data):
        self.sent.append(P.decode(data))
        self.inner.send(data)

    def recv(self, timeout_s):
        return self.inner.recv(timeout_s)

    def close(self):
        self.inner.close()

    def describe(self):
        return self.inner.describe()


def _commands(spy):
    return [(h.sequence, m) for h, m in spy.sent if h.type == P.PacketType.COMMAND]


def _assert_nothing_enabled_after(spy, fault_tick):
    cmds = _commands(spy)
    enabled = [seq for seq, c in cmds if c.flags & P.CommandFlag.ENABLE]
    assert enabled and max(enabled) < fault_tick               # ran normally up to the fault, nothing with ENABLE after
    assert not any(c.flags & P.CommandFlag.RAMP for _, c in cmds)   # no ramp-out
    after = [c for seq, c in cmds if seq >= fault_tick]
    assert len(after) == hb.ZERO_STOP_REPEATS and all(c.flags == P.CommandFlag.ESTOP and c.upper_force_N == 0.0
                                                      for c in after)
    stops = [i for i, (h, _) in enumerate(spy.sent) if h.type == P.PacketType.STOP]
    last_cmd = max(i for i, (h, _) in enumerate(spy.sent) if h.type == P.PacketType.COMMAND)
    assert len(stops) == hb.ZERO_STOP_REPEATS and min(stops) > last_cmd   # ESTOPs first, then STOPs


# --------------------------------------------------------------------------
# Target faults: latched on the target, nothing with ENABLE from the host, the faulting packet's sample kept


@pytest.mark.parametrize("fault, reason", [("drive_fault", "FAULT"), ("limit_switch", "FAULT"),
                                           ("estop", "EMERGENCY_STOP")])
def test_after_an_emulator_fault_the_host_sends_no_enable_and_keeps_the_sample_of_the_faulting_packet(
        rig_cfg, tmp_path, fault, reason):
    k_fault = 150
    fc = faults.FaultConfig(target_fault=fault, target_fault_at_sample=k_fault)
    with emulator.Emulator(rig_cfg, speed=0.0, faults=fc, target_watchdog_s=0.5) as e:
        spy = _Spy(e.address)
        with pytest.raises(hb.RigFault, match=fault.upper()):
            hb.run_experiment(_open_loop(), _cfg(e.address), tmp_path / "r", transport=spy)
        log = e.sessions[-1]
        assert log.done.wait(2.0)
        spy.close()
    rec = recording.read(tmp_path / "r")
    # MEASUREMENT k_fault carries the fault and sample k_fault - 1: that sample is recorded.
    assert rec.meta["status"] == "aborted" and len(rec) == k_fault
    assert rec.signals[models.DEFLECTION][k_fault - 1] == log.samples[k_fault - 1][models.DEFLECTION]
    _assert_nothing_enabled_after(spy, k_fault)
    assert "no ramp-out" in rec.meta["backend"]["shutdown"]["how"]
    assert log.end_reason == f"target fault {fault}"
    stop = [s for s in (P.decode(d)[1] for d in [e._ended[2]])][0]
    assert P.StopReason(stop.reason).name == reason


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start_c_target(c_target, *args):
    port = _free_port()
    proc = subprocess.Popen([str(c_target), "--port", str(port), "--watchdog", "0.3", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(0.1)
    assert proc.poll() is None, proc.communicate()[1]
    return proc, ("127.0.0.1", port)


def _end(proc):
    proc.terminate()
    try:
        return proc.communicate(timeout=5)[1]
    except subprocess.TimeoutExpired:
        proc.kill()
        return proc.communicate()[1]


def test_after_a_c_target_drive_fault_the_host_sends_no_enable_and_keeps_the_sample(c_target, tmp_path):
    k_fault = 120
    proc, address = _start_c_target(c_target, "--fault-at-tick", str(k_fault), "--fault", "1")
    try:
        spy = _Spy(address)
        with pytest.raises(hb.RigFault, match="DRIVE_FAULT"):
            hb.run_experiment(_open_loop(), _cfg(address), tmp_path / "r", transport=spy)
        spy.close()
    finally:
        err = _end(proc)
    rec = recording.read(tmp_path / "r")
    assert rec.meta["status"] == "aborted" and len(rec) == k_fault, err
    assert np.all(np.isfinite(rec.signals[models.FORCE][k_fault - 5:]))
    _assert_nothing_enabled_after(spy, k_fault)
    # The C test plant is not a rig: it says so, and the recording carries it.
    assert rec.meta["target"] == {"name": "qcar-c-target", "emulated": True,
                                  "capabilities": ["POST_COMMAND_SAMPLE", "BODY_POSITION", "UNSPRUNG_POSITION",
                                                   "EMULATED"], "protocol_version": "1.1"}


# --------------------------------------------------------------------------
# A scripted target on a memory link, for what no honest target does


class _Script:
    """A target in a thread: answers HELLO with ``ack``, then ticks as ``tick(k, session, cmd_prev)`` says."""

    def __init__(self, ack=None, tick=None, n_ticks=40, answer=True):
        self.host, self.target = MemoryTransport.pair()
        self.ack = ack if ack is not None else P.HelloAck(sample_rate_Hz=FS, capabilities=7, upper_force_limit_N=500.0,
                                                        target_watchdog_s=0.05)
        self.tick, self.n_ticks, self.answer = tick, n_ticks, answer
        self.received: list[tuple[P.Header, P.Message]] = []
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _recv(self, timeout_s):
        data = self.target.recv(timeout_s)
        if data is None:
            return None
        h, m = P.decode(data)
        self.received.append((h, m))
        return h, m

    def _run(self):
        got = self._recv(2.0)
        if got is None or not self.answer:
            while self._recv(0.5) is not None:
                pass
            return
        s = got[0].session
        self.session = s
        self.target.send(P.encode(self.ack, session=s, sequence=0, timestamp_ns=0))
        for k in range(self.n_ticks):
            out = self.tick(k, s) if self.tick else [_meas(k, s)]
            for d in out:
                self.target.send(d)
            t_end = time.monotonic() + 0.05
            while time.monotonic() < t_end:   # wait for command k (or anything)
                got = self._recv(0.01)
                if got and got[0].type == P.PacketType.COMMAND and got[0].sequence == k:
                    break
        while self._recv(0.2) is not None:
            pass


def _meas(k, s, tick_defl=0.0, status=0, defl=0.0):
    return P.encode(P.Measurement(tick_deflection_m=tick_defl, prev_deflection_m=defl, prev2_deflection_m=defl,
                                  status=status, valid=(4 if k else 0) | (8 if k > 1 else 0)),
                    session=s, sequence=k, timestamp_ns=k)


def _backend(script, **kw):
    kw.setdefault("watchdog_s", HOST_WATCHDOG_S)
    kw.setdefault("force_limit_N", 100.0)
    return hb.HardwareBackend(script.host, sample_rate_Hz=FS, handshake_timeout_s=0.6, **kw)


def _gain_controller(gain_N_m=-2000.0):
    return DiscreteController(np.zeros((1, 1)), np.zeros((1, 1)), np.zeros((1, 1)), np.array([[gain_N_m]]),
                              1 / FS, models.DEFLECTION, models.FORCE)


def test_a_one_tick_glitch_of_the_controller_input_stops_the_run_before_any_command_uses_it():
    # The glitch is in the tick-5 reading only (what the controller reads), never in a recorded sample.
    script = _Script(tick=lambda k, s: [_meas(k, s, tick_defl=0.08 if k == 5 else 0.001, defl=0.001)])
    cfg = dataclasses.replace(config.load(config.EXAMPLE_PATH).safety, ramp_in_s=0.0)
    guard = safety.Guard(_backend(script), cfg)
    exp = experiment.Experiment("glitch", FS, road_m=np.zeros(30), controller=_gain_controller())
    from qcar.sim import runner
    with pytest.raises(safety.SafetyStop, match=r"sample 5: the controller's input: upper_stroke_m 0.08 exceeds"):
        runner.run(exp, guard)
    guard.inner.finish(0.02)
    sent = [(h.sequence, m.upper_force_N) for h, m in script.received if h.type == P.PacketType.COMMAND
            and m.flags & P.CommandFlag.ENABLE and not m.flags & P.CommandFlag.RAMP]
    assert [k for k, _ in sent] == list(range(5))                      # command 5 was never sent
    assert max(abs(f) for _, f in sent) == pytest.approx(2000.0 * 0.001)
    # The force sent is reported, not what was asked for: both are 2 N here, and the clamp never acted.
    assert guard.describe()["safety"]["peaks_sent"]["upper_force_N"] == pytest.approx(2.0)


def test_the_peak_force_reported_is_the_one_sent_after_the_clamp():
    script = _Script(tick=lambda k, s: [_meas(k, s, tick_defl=0.02, defl=0.02)])
    cfg = dataclasses.replace(config.load(config.EXAMPLE_PATH).safety, ramp_in_s=0.0)
    guard = safety.Guard(_backend(script), cfg)
    exp = experiment.Experiment("clamp", FS, road_m=np.zeros(20), controller=_gain_controller(-20000.0))
    from qcar.sim import runner
    runner.run(exp, guard)
    guard.inner.finish(0.02)
    d = guard.describe()["safety"]
    sent = max(abs(m.upper_force_N) for h, m in script.received if h.type == P.PacketType.COMMAND)
    assert d["peaks"]["upper_force_N"] == pytest.approx(400.0)            # asked for: 20 000 N/m × 2 cm
    assert d["peaks_sent"]["upper_force_N"] == sent == cfg.effective("upper_force_N")


def test_the_cli_prints_the_peak_force_sent(rig_cfg, tmp_path, capsys):
    from qcar import cli

    d = yaml.safe_load(config.EXAMPLE_PATH.read_text())
    d["safety"]["watchdog_s"] = HOST_WATCHDOG_S
    with emulator.Emulator(rig_cfg, speed=0.0, target_watchdog_s=0.5) as e:
        d["rig"]["port"] = e.address[1]
        (tmp_path / "rig.yaml").write_text(yaml.safe_dump(d))
        (tmp_path / "step.yaml").write_text("rise_s: 0.01\nstart_s: 0.05\nduration_s: 0.3\n")
        assert cli.main(["run", "step", "--backend", "hardware", "--rig-config", str(tmp_path / "rig.yaml"),
                         "--config", str(tmp_path / "step.yaml"), "--out", str(tmp_path / "out"), "--no-progress"]) == 0
    out = capsys.readouterr().out
    rec = recording.read(next((tmp_path / "out").iterdir()))
    sent = rec.meta["backend"]["safety"]["peaks_sent"]["upper_force_N"]
    assert f"peak force sent {sent:.3g} N" in out


def test_a_target_fault_during_the_ramp_out_ends_it_with_no_enable_after_the_fault():
    k_fault = 15   # the run is samples 0 .. 9; the ramp-out answers ticks 10 .. and meets the fault at tick 15
    script = _Script(tick=lambda k, s: [_meas(k, s, status=int(P.Status.DRIVE_FAULT) if k == k_fault else 0)]
                     if k <= k_fault else [], n_ticks=k_fault + 2)
    hw = _backend(script)
    from qcar.sim import runner
    runner.run(experiment.Experiment("x", FS, road_m=np.zeros(10), force_N=np.full(10, 1.0)), hw)
    shutdown = hw.finish(0.2)
    script.thread.join(3.0)
    cmds = [(h.sequence, m) for h, m in script.received if h.type == P.PacketType.COMMAND]
    assert max(seq for seq, c in cmds if c.flags & P.CommandFlag.ENABLE) == k_fault - 1
    assert [c.flags for seq, c in cmds if seq > k_fault - 1] == [int(P.CommandFlag.ESTOP)] * hb.ZERO_STOP_REPEATS
    assert "target fault" in shutdown["how"] and hw.link_down


def test_an_unknown_stop_reason_from_the_target_is_a_fault():
    script = _Script(tick=lambda k, s: [_meas(k, s)] if k < 3 else
                     [P.encode(P.Stop(reason=99, text="?"), session=s, sequence=0, timestamp_ns=0)], n_ticks=4)
    hw = _backend(script)
    exp = experiment.Experiment("x", FS, road_m=np.zeros(20))
    from qcar.sim import runner
    with pytest.raises(hb.RigFault, match=r"reason FAULT"):
        runner.run(exp, hw)
    assert P.StopReason.of(99) is P.StopReason.FAULT and P.StopReason.of(2) is P.StopReason.EMERGENCY_STOP


def test_force_clamped_reports_are_counted():
    clamped = {3, 4, 9}
    script = _Script(tick=lambda k, s: [_meas(k, s, status=int(P.Status.FORCE_CLAMPED) if k in clamped else 0)])
    hw = _backend(script)
    from qcar.sim import runner
    runner.run(experiment.Experiment("x", FS, road_m=np.zeros(15)), hw)
    hw.finish(0.02)
    assert hw.counts["force_clamped_by_target"] == len(clamped)


def test_ticks_without_a_host_command_are_counted_and_stop_the_run_over_the_threshold():
    # Ticks 10 .. 39 pass with no command of the host (seen from the host: a stall); 10 in a row stop it.
    script = _Script(tick=lambda k, s: [_meas(k, s)] if k < 10 else ([_meas(40, s)] if k == 10 else []), n_ticks=12)
    hw = _backend(script, max_missed_commands=10)
    from qcar.sim import runner
    with pytest.raises(hb.HardwareError, match=r"missed the command deadline of 10 ticks in a row.*max_missed_commands"):
        runner.run(experiment.Experiment("x", FS, road_m=np.zeros(60)), hw)
    assert hw.counts["missed_deadlines"] == 10
    hw.finish(0.02)


# --------------------------------------------------------------------------
# Handshake


def test_hello_is_sent_three_times_in_all_as_the_document_says():
    script = _Script(answer=False)
    hw = _backend(script)
    with pytest.raises(hb.HandshakeError, match=r"HELLO sent 3 time\(s\)"):
        hw.reset(experiment.Experiment("x", FS, road_m=np.zeros(5)))
    script.thread.join(3.0)
    assert sum(h.type == P.PacketType.HELLO for h, _ in script.received) == hb.HANDSHAKE_TRIES == 3
    text = " ".join(TARGET_DIR.with_name("PROTOCOL.md").read_text().split())
    assert "sent up to three times in all" in text


def test_a_hello_ack_of_another_version_is_reported_not_counted_as_malformed():
    host, target = MemoryTransport.pair()
    hw = hb.HardwareBackend(host, sample_rate_Hz=FS, watchdog_s=HOST_WATCHDOG_S, force_limit_N=100.0,
                            handshake_timeout_s=0.6)

    def answer():
        h, _ = P.decode(target.recv(2.0))
        data = bytearray(P.encode(P.HelloAck(sample_rate_Hz=FS, target_watchdog_s=0.05), session=h.session,
                                  sequence=0, timestamp_ns=0))
        data[4] = 2
        data[-4:] = P.CRC.pack(__import__("zlib").crc32(bytes(data[:-4])))
        target.send(bytes(data))

    threading.Thread(target=answer, daemon=True).start()
    with pytest.raises(hb.HandshakeError, match=r"version: this host speaks version 1, got 2"):
        hw.reset(experiment.Experiment("x", FS, road_m=np.zeros(5)))
    assert hw.counts["malformed"] == 0


@pytest.mark.parametrize("target_watchdog_s", [0.0, 0.001, 10.0])
def test_a_target_watchdog_out_of_bounds_is_refused_and_no_command_is_sent(target_watchdog_s):
    script = _Script(ack=P.HelloAck(sample_rate_Hz=FS, capabilities=7, target_watchdog_s=target_watchdog_s),
                     n_ticks=3)
    hw = _backend(script)
    with pytest.raises(hb.HandshakeError, match=r"target_watchdog_s .* expected at least 2 sample periods .* at most 2 "):
        hw.reset(experiment.Experiment("x", FS, road_m=np.zeros(5)))
    hw.finish(0.02)
    script.thread.join(3.0)
    kinds = [h.type for h, _ in script.received]
    assert P.PacketType.COMMAND not in kinds and kinds[-1] == P.PacketType.STOP


def test_a_lower_target_force_limit_is_the_dry_runs_limit(rig_cfg, tmp_path):
    # The emulated rig clamps at 2 N: an experiment predicted to ask 3 N is refused after the handshake.
    low = dataclasses.replace(rig_cfg, force_limit_N=2.0)
    with emulator.Emulator(low, speed=0.0, target_watchdog_s=0.5) as e:
        with pytest.raises(safety.DryRunRefused, match=r"target's force limit 2 N"):
            hb.run_experiment(_open_loop(force_N=3.0), _cfg(e.address), tmp_path / "r")
        log = e.sessions[-1]
        assert log.done.wait(2.0)
    assert not log.commands and "STOP from host" in log.end_reason
    rec = recording.read(tmp_path / "r")
    assert rec.meta["status"] == "aborted" and rec.meta["dry_run"]["target_force_limit_N"] == 2.0
    # Below the target's limit the run goes, and the guard clamps at it.
    with emulator.Emulator(low, speed=0.0, target_watchdog_s=0.5) as e:
        rec = hb.run_experiment(_open_loop(n=100, force_N=1.5), _cfg(e.address), tmp_path / "r2")
    assert rec.meta["backend"]["safety"]["force_limit_N"] == 2.0 and rec.meta["dry_run"]["force_limit_N"] == 2.0


# --------------------------------------------------------------------------
# Addresses and send errors


class _Unreachable(Transport):
    def __init__(self):
        self.stats = {"sent": 0, "received": 0, "foreign_dropped": 0}
        self.peer = ("192.0.2.1", 47601)

    def send(self, data):
        raise TransportError("cannot send to 192.0.2.1:47601: Network is unreachable")

    def recv(self, timeout_s):
        time.sleep(min(timeout_s, 0.05))

    def close(self):
        pass


def test_an_unreachable_rig_address_is_reported_as_such_not_as_hellos_sent():
    hw = hb.HardwareBackend(_Unreachable(), sample_rate_Hz=FS, watchdog_s=HOST_WATCHDOG_S, force_limit_N=100.0,
                            handshake_timeout_s=0.3)
    with pytest.raises(hb.HandshakeError, match=r"no HELLO could be sent to the rig 192.0.2.1:47601: .*unreachable"):
        hw.reset(experiment.Experiment("x", FS, road_m=np.zeros(5)))


def test_a_real_send_error_is_raised_not_swallowed():
    # A loopback-bound socket cannot reach an outside address: the OS refuses the send.
    with UdpTransport(("127.0.0.1", 0), peer=("192.0.2.1", 47601), allow_remote=True) as tr:
        with pytest.raises(TransportError, match=r"cannot send to 192.0.2.1:47601"):
            tr.send(b"x")
        assert tr.stats["sent"] == 0


@pytest.mark.parametrize("address, match", [("10.1.2.3", r"rig.address: 10.1.2.3 is not loopback; set host.allow_remote"),
                                            ("localhost", r"rig.address: expected the target's IPv4 address"),
                                            ("rig.lab.example", r"rig.address: expected the target's IPv4 address")])
def test_the_rig_address_must_be_ipv4_and_loopback_unless_allow_remote(tmp_path, address, match):
    d = yaml.safe_load(config.EXAMPLE_PATH.read_text())
    d["rig"]["address"] = address
    with pytest.raises(config.RigFileError, match=match):
        config.from_mapping(d)
    d["host"]["allow_remote"] = True
    if address[0].isdigit():
        assert config.from_mapping(d).rig_address == (address, 47601)
    with pytest.raises(TransportError, match="IPv4"):
        UdpTransport(peer=("localhost", 1))
    with pytest.raises(TransportError, match="not loopback"):
        UdpTransport(peer=("10.1.2.3", 1))


@pytest.mark.parametrize("where, value, match", [
    (("safety", "watchdog_s"), 5.0, r"safety.watchdog_s: expected at most 0.5 s"),
    (("safety", "watchdog_s"), 0.001, r"safety.watchdog_s: expected at least two sample periods"),
    (("safety", "ramp_out_s"), 3.0, r"safety.ramp_out_s: expected at most 2.5 s"),
    (("safety", "estop_ramp_s"), 4.0, r"safety.estop_ramp_s: expected at most 2.5 s"),
    (("safety", "max_missed_commands"), 0, r"safety.max_missed_commands: expected an integer >= 1"),
    (("emulator", "target_watchdog_s"), 10.0, r"emulator.target_watchdog_s: expected between two sample periods"),
])
def test_watchdog_ramp_and_missed_command_bounds_are_checked_in_the_config(where, value, match):
    d = yaml.safe_load(config.EXAMPLE_PATH.read_text())
    d[where[0]][where[1]] = value
    with pytest.raises(config.RigFileError, match=match):
        config.from_mapping(d)


def test_a_refused_bind_address_says_nothing_ran(tmp_path, capsys):
    from qcar import cli

    d = yaml.safe_load(config.EXAMPLE_PATH.read_text())
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as busy:
        busy.bind(("127.0.0.1", 0))
        d["host"]["port"] = busy.getsockname()[1]   # the port is in use
        (tmp_path / "rig.yaml").write_text(yaml.safe_dump(d))
        (tmp_path / "step.yaml").write_text("rise_s: 0.01\nstart_s: 0.05\nduration_s: 0.2\n")
        code = cli.main(["run", "step", "--backend", "hardware", "--rig-config", str(tmp_path / "rig.yaml"),
                         "--config", str(tmp_path / "step.yaml"), "--out", str(tmp_path / "out"), "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2 and "cannot bind UDP" in err and "nothing ran, no recording was made" in err
    assert "samples so far are kept" not in err and not (tmp_path / "out").exists()


# --------------------------------------------------------------------------
# Signals, the ramp-out, and what a crash leaves on disk


@pytest.mark.parametrize("sig, name", [(signal.SIGTERM, "SIGTERM"), (signal.SIGHUP, "SIGHUP")])
def test_sigterm_and_sighup_ramp_to_zero_stop_and_keep_the_samples(rig_cfg, tmp_path, sig, name):
    exp = _open_loop(n=int(3 * FS))
    with emulator.Emulator(rig_cfg, speed=1.0, target_watchdog_s=0.5) as e:
        def interrupt():
            while len(e.sessions) == 0 or len(e.sessions[-1].samples) < 100:
                time.sleep(0.005)
            os.kill(os.getpid(), sig)

        with safety.EmergencyStop() as estop:
            threading.Thread(target=interrupt, daemon=True).start()
            with pytest.raises(safety.EmergencyStopped, match=name):
                hb.run_experiment(exp, _cfg(e.address), tmp_path / "r", estop=estop)
        log = e.sessions[-1]
        assert log.done.wait(2.0)
    rec = recording.read(tmp_path / "r")
    assert rec.meta["status"] == "aborted" and f"emergency stop: {name}" in rec.meta["reason"]
    assert 100 <= len(rec) < exp.n_samples
    ramp = [c for _, _, _, c in log.commands if c.flags & P.CommandFlag.RAMP]
    assert ramp and ramp[-1].upper_force_N == 0.0 and log.end_reason.startswith("STOP from host")
    for k in range(len(rec)):
        assert rec.signals[models.DEFLECTION][k] == log.samples[k][models.DEFLECTION]


def test_ctrl_c_during_the_ramp_out_shortens_it_and_the_run_is_not_marked_complete(rig_cfg, tmp_path):
    exp = _open_loop(n=100)
    with emulator.Emulator(rig_cfg, speed=1.0, target_watchdog_s=0.5) as e:
        estop = safety.EmergencyStop()
        seen = []

        def progress(n, counts):   # once every sample is in, Ctrl-C 0.1 s into the 2 s ramp-out
            seen.append(n)
            if sum(seen) == exp.n_samples:
                threading.Timer(0.1, estop.trigger, args=("SIGINT (Ctrl-C)",)).start()

        with pytest.raises(safety.EmergencyStopped, match="during the ramp-out"):
            hb.run_experiment(exp, _cfg(e.address, ramp_out_s=2.0), tmp_path / "r", estop=estop, progress=progress,
                              block=50)
        log = e.sessions[-1]
        assert log.done.wait(2.0)
    rec = recording.read(tmp_path / "r")
    assert len(rec) == exp.n_samples and rec.meta["status"] == "aborted"
    assert "during the ramp-out: SIGINT" in rec.meta["reason"]
    assert rec.meta["backend"]["shutdown"]["interrupted"] == "SIGINT (Ctrl-C)"
    ramp = [c for _, _, _, c in log.commands if c.flags & P.CommandFlag.RAMP]
    # Shortened: far fewer than 2 s of ramp commands, ending at zero force, then STOP reason EMERGENCY_STOP.
    assert len(ramp) < 0.5 * 2.0 * FS and ramp[-1].upper_force_N == 0.0
    assert "reason 2" in log.end_reason


def test_meta_json_carries_the_session_target_and_timing_as_soon_as_the_handshake_completes(rig_cfg, tmp_path):
    exp = _open_loop(n=300)
    snapshots = []
    with emulator.Emulator(rig_cfg, speed=0.0, target_watchdog_s=0.5, post_command_sample=False) as e:
        def progress(n, counts):   # what a crash now would leave (the first block is not on disk yet)
            if not snapshots:
                deadline = time.monotonic() + 1.0
                while time.monotonic() < deadline:
                    meta = json.loads((tmp_path / "r" / "meta.json").read_text())
                    if meta["target"] is not None:
                        break
                    time.sleep(0.01)
                snapshots.append(meta)

        hb.run_experiment(exp, _cfg(e.address), tmp_path / "r", progress=progress, block=50)
        session = e.sessions[-1].session
    meta = snapshots[0]
    assert meta["status"] == "running" and meta["backend"]["session"] == session
    assert meta["target"] == {"name": emulator.TARGET_NAME, "emulated": True,
                              "capabilities": ["BODY_POSITION", "UNSPRUNG_POSITION", "EMULATED"],
                              "protocol_version": "1.1"}
    assert meta["backend"]["rig"]["capabilities"] == meta["target"]["capabilities"]
    assert "one-sample offset" in meta["backend"]["timing"]["acceleration"]   # right for this target
    final = recording.read(tmp_path / "r").meta
    assert final["status"] == "complete" and final["target"] == meta["target"]


def test_a_full_disk_stops_the_rig_and_ends_the_recording_aborted_with_matching_counts(rig_cfg, tmp_path,
                                                                                       monkeypatch):
    """Writes fail with ENOSPC after two blocks; meta.json writes too, until the writer frees its reserve."""
    full = threading.Event()
    real_append, real_dump = recording.Writer.append, recording._dump_meta
    blocks = []

    def append(self, t, sig):
        if len(blocks) >= 2:
            full.set()
        if full.is_set():
            raise OSError(errno.ENOSPC, "No space left on device")
        blocks.append(len(t))
        real_append(self, t, sig)

    def dump(path, meta):
        if full.is_set() and (path.parent / ".reserve").exists():
            path.with_suffix(".json.tmp").write_text("")    # what a full disk leaves: an empty file
            raise OSError(errno.ENOSPC, "No space left on device")
        real_dump(path, meta)

    monkeypatch.setattr(recording.Writer, "append", append)
    monkeypatch.setattr(recording, "_dump_meta", dump)
    exp = _open_loop(n=400)
    with emulator.Emulator(rig_cfg, speed=0.0, target_watchdog_s=0.5) as e:
        with pytest.raises(recording.RecordingError, match=r"r: disk full: .*No space left on device; the rig was "
                                                           r"stopped"):
            hb.run_experiment(exp, _cfg(e.address), tmp_path / "r", block=50)
        log = e.sessions[-1]
        assert log.done.wait(2.0)
    assert "STOP from host" in log.end_reason and log.applied[-1][2] == 0.0   # the rig is at rest
    folder = tmp_path / "r"
    meta = json.loads((folder / "meta.json").read_text())
    rows = (folder / "samples.csv").read_text().count("\n") - 1
    assert meta["status"] == "aborted" and meta["reason"].startswith("disk full")
    assert meta["n_samples"] == rows == sum(blocks) == 100
    assert not (folder / "meta.json.tmp").exists() and not (folder / ".reserve").exists()
