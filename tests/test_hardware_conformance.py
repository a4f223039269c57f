"""The conformance suite: the emulator and the C reference target pass it; a target that breaks a rule fails it."""

from __future__ import annotations

import re
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from qcar.science import models

from qcar.repro import standin
from qcar.hardware import conformance, emulator

FS = 200.0                 # 5 ms ticks: room for a Python host on a loaded machine
TARGET_WATCHDOG_S = 0.3


@pytest.fixture(scope="module")
def rig_cfg():
    return standin.rig_config(models.QuarterCarParams.tuned())


def _counters(emu: emulator.Emulator):
    return lambda: {"malformed": emu.counts["malformed"] + sum(s.counts["malformed"] for s in emu.sessions)}


def _report_text(report: conformance.ConformanceReport) -> str:
    return "\n" + report.table()


def test_the_emulator_passes(rig_cfg):
    emu = emulator.Emulator(rig_cfg, speed=1.0, target_watchdog_s=TARGET_WATCHDOG_S).start()
    try:
        report = conformance.run_conformance(emu.address, sample_rate_Hz=FS, counters=_counters(emu))
    finally:
        emu.stop()
    assert [c.name for c in report.checks] == list(conformance.CHECKS)
    assert report.passed, _report_text(report)
    results = {c.name: c.result for c in report.checks}
    # Only what cannot be seen from this emulator may be skipped: it sends no MEASUREMENT with a fault bit
    # (its watchdog sends STOP at once), and a command is late only under load.
    assert {n for n, r in results.items() if r == "skip"} <= {"fault_latched", "late_command_held",
                                                               "rig_fault_latched"}, _report_text(report)
    assert results["bad_datagrams_counted"] == "pass"
    assert report.target_name == emulator.TARGET_NAME


def test_a_target_that_breaks_the_rules_fails_the_checks_it_breaks(rig_cfg, monkeypatch):
    """An emulator that forgets the ESTOP latch and ignores a repeated HELLO fails exactly those checks."""
    emu = emulator.Emulator(rig_cfg, speed=1.0, target_watchdog_s=TARGET_WATCHDOG_S)
    original = emu._await_command

    def forgetful(log, k, deadline_ns, dead, tf):
        cmd, seq, stop = original(log, k, deadline_ns, dead, tf)
        if cmd is not None and cmd.flags & 4:   # ESTOP: treated as a one-off zero-force command, not latched
            cmd = type(cmd)(road_position_m=cmd.road_position_m, upper_force_N=0.0, flags=1)
        return cmd, seq, stop

    monkeypatch.setattr(emu, "_await_command", forgetful)
    monkeypatch.setattr(emu.transport, "send", _drop_repeated_acks(emu.transport.send))
    emu.start()
    try:
        report = conformance.run_conformance(emu.address, sample_rate_Hz=FS)
    finally:
        emu.stop()
    failed = {c.name for c in report.failed()}
    assert failed == {"estop_latched", "repeated_hello"}, _report_text(report)


def _drop_repeated_acks(send):
    seen: set[bytes] = set()

    def wrapped(data: bytes) -> None:
        if data[5] == 2:   # HELLO_ACK: only the first of a session goes out
            if data[8:12] in seen:
                return
            seen.add(data[8:12])
        send(data)
    return wrapped


TARGET_DIR = Path(conformance.__file__).with_name("target")


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_the_c_reference_target_passes(c_target):
    port = _free_port()
    proc = subprocess.Popen([str(c_target), "--port", str(port), "--watchdog", str(TARGET_WATCHDOG_S)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(0.1)
        assert proc.poll() is None, proc.communicate()[1]
        report = conformance.run_conformance(("127.0.0.1", port), sample_rate_Hz=FS)
    finally:
        proc.terminate()
        try:
            out, err = proc.communicate(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, err = proc.communicate()
    assert report.passed, _report_text(report) + "\n" + err
    results = {c.name: c.result for c in report.checks}
    assert {n for n, r in results.items() if r == "skip"} <= {"late_command_held", "bad_datagrams_counted",
                                                               "rig_fault_latched"}, \
        _report_text(report)
    assert results["fault_latched"] == "pass"   # this target reports WATCHDOG_TRIPPED before its STOP
    assert report.target_name == "qcar-c-target"
    # Its counters are on stderr, one line per session: the bad-datagram session counted the four it was sent.
    assert re.search(r"ended after \d+ ticks: STOP from the host; malformed 4,", err), err
    assert proc.returncode == 0, err


@pytest.mark.parametrize("fault, reason", [("drive_fault", "FAULT"), ("estop", "EMERGENCY_STOP")])
def test_the_fault_session_passes_on_an_emulator_fault_and_fails_a_target_that_re_enables(rig_cfg, monkeypatch,
                                                                                         fault, reason):
    from qcar.hardware import faults

    fc = faults.FaultConfig(target_fault=fault, target_fault_at_sample=30)
    with emulator.Emulator(rig_cfg, speed=1.0, target_watchdog_s=TARGET_WATCHDOG_S, faults=fc) as emu:
        report = conformance.run_conformance(emu.address, sample_rate_Hz=FS, fault_session=True, fault_wait_s=2.0)
    results = {c.name: c for c in report.checks}
    assert results["rig_fault_latched"].result == "pass", _report_text(report)
    assert f"(want {int(getattr(conformance.P.StopReason, reason))})" in results["rig_fault_latched"].reason
    assert all(c.result == "skip" for n, c in results.items() if n != "rig_fault_latched")
    # A target that reports the fault but keeps applying ENABLE commands (no latch) fails the check.
    emu = emulator.Emulator(rig_cfg, speed=1.0, target_watchdog_s=TARGET_WATCHDOG_S)
    original = emu._ticks

    def unlatched(log, hello, n):   # reports DRIVE_FAULT on every measurement from tick 30, applies commands anyway
        send = emu._send_measurement

        def flagged(lg, k, data, tf):
            if k >= 30:
                head, m = conformance.P.decode(data)
                m = conformance.P.Measurement(**{**m.__dict__, "status": m.status | 1})
                data = conformance.P.encode(m, session=head.session, sequence=k, timestamp_ns=head.timestamp_ns)
            send(lg, k, data, tf)
        monkeypatch.setattr(emu, "_send_measurement", flagged)
        hello = conformance.P.Hello(**{**hello.__dict__, "n_samples": 60})
        return original(log, hello, 60)

    monkeypatch.setattr(emu, "_ticks", unlatched)
    emu.start()
    try:
        report = conformance.run_conformance(emu.address, sample_rate_Hz=FS, fault_session=True, fault_wait_s=1.0)
    finally:
        emu.stop()
    assert {c.name for c in report.failed()} == {"rig_fault_latched"}, _report_text(report)


def test_the_fault_session_passes_on_the_c_target_with_an_injected_fault(c_target):
    port = _free_port()
    proc = subprocess.Popen([str(c_target), "--port", str(port), "--watchdog", str(TARGET_WATCHDOG_S),
                             "--fault-at-tick", "30", "--fault", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    try:
        time.sleep(0.1)
        assert proc.poll() is None, proc.communicate()[1]
        report = conformance.run_conformance(("127.0.0.1", port), sample_rate_Hz=FS, fault_session=True,
                                             fault_wait_s=2.0)
    finally:
        proc.terminate()
        err = proc.communicate(timeout=5)[1]
    check = {c.name: c for c in report.checks}["rig_fault_latched"]
    assert check.result == "pass" and "LIMIT_SWITCH" in check.reason, _report_text(report) + err
