"""A scripted host that drives any rig target through the obligations of PROTOCOL.md.

:func:`run_conformance` opens a handful of short sessions with the target at
an address and checks, from the wire alone, what the document requires of a
target: the handshake (a repeated HELLO gets the same HELLO_ACK, a HELLO of
another session is ignored), tick timing and timestamps, commands taking
effect and late ones being held, the k-2 group, the STOP reply (and a
repeated STOP), a new session right after a STOP, commands for past and
future ticks being discarded, clamping, the ESTOP latch, the target watchdog
(silence, and late-only commands), fault latching, bad datagrams being
dropped (and counted, where the target's counters can be read), and a
refusal.  Each check is reported passed, failed or skipped, with a one-line
reason (:class:`Check`, :class:`ConformanceReport`).

A rig fault (drive fault, limit switch, the target's e-stop button) cannot be
caused from the wire: ``run_conformance(..., fault_session=True)`` runs one
session instead, commanding with ENABLE until the target reports a fault
(the operator presses the e-stop button, or a test plant injects one), and
checks that the fault is latched, the force is zero from then on whatever
ENABLE says, and the session ends with STOP reason 4 (2 for the button).

It moves the rig: the forces it commands are ``force_N`` and a few times
that (clamped to ``2 * force_N`` by the limit it states in HELLO); run it
with the rig in a safe state.  Timing checks compare medians with generous
tolerances, so a loaded host does not fail a good target; a check that a
command took effect only uses ticks whose command arrived in time (the
target says so with COMMAND_LATE).

``python -m qcar conformance --rig-config rig.yaml`` calls
:func:`main_conformance` (the rig address, local bind address and sample
rate come from the rig configuration).

Examples
--------
>>> from qcar.hardware.conformance import Check, ConformanceReport
>>> print(ConformanceReport([Check("hello_ack", True, "status 0")], target_name="t").table())
check      result  reason
---------  ------  --------
hello_ack  pass    status 0
"""

from __future__ import annotations

import json
import math
import secrets
import struct
import sys
import time
import zlib
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

from qcar.hardware import protocol as P
from qcar.hardware.transport import LOOPBACK, UdpTransport

__all__ = ["CHECKS", "Check", "ConformanceReport", "run_conformance", "main_conformance"]

# Every check, in the order they are reported, with what it asserts.
CHECKS: dict[str, str] = {
    "hello_ack": "HELLO is answered with HELLO_ACK status 0 at the rate asked for",
    "measurement_0": "MEASUREMENT 0 follows, with no sample groups and no fault",
    "repeated_hello": "a repeat of the session's HELLO gets the same HELLO_ACK, and the ticks go on",
    "foreign_hello_ignored": "a HELLO of another session during a session gets no answer",
    "tick_sequence": "MEASUREMENT sequence numbers count up by one",
    "tick_rate": "measurements arrive at the sample rate (mean over the session, within -25 % / +100 %)",
    "timestamps": "MEASUREMENT timestamps start near 0, never decrease and are never a period early",
    "commands_take_effect": "a command that arrived in time is sample k's applied force",
    "late_command_held": "when COMMAND_LATE is reported, the previous force was held",
    "prev2_group": "the k-2 group repeats the k-1 group of the previous measurement",
    "stop_reply": "STOP is answered with a STOP of the session echoing the reason",
    "repeated_stop": "a repeated STOP is answered again with the same STOP",
    "no_ticks_after_stop": "no measurement follows the STOP reply, even when commands do",
    "new_session_after_stop": "a new session is accepted right after a STOP",
    "future_command_discarded": "a command for a future tick is not applied",
    "late_command_discarded": "a command for a past tick is not applied",
    "force_clamped": "forces beyond the HELLO's limit are clamped and FORCE_CLAMPED is reported",
    "estop_latched": "after an ESTOP command, later ENABLE commands apply zero force",
    "watchdog_stop": "silence for the target watchdog time ends the session with STOP reason 3",
    "fault_latched": "a fault bit, once reported, is reported in every later measurement",
    "commands_after_fault_ignored": "after a watchdog STOP, commands of the session start nothing",
    "new_session_clears_faults": "the next session starts without fault bits",
    "late_commands_do_not_feed_watchdog": "commands for past ticks only still end the session by the watchdog",
    "bad_datagrams_dropped": "bad CRC, wrong version, NaN and truncated datagrams are not applied, ticks go on",
    "bad_datagrams_counted": "the target counts the malformed datagrams (needs its counters)",
    "refusal": "a HELLO at an unsupported rate gets HELLO_ACK status 5, then STOP reason 5",
    "rig_fault_latched": "a rig fault (drive, limit switch, e-stop button) is latched: zero force despite ENABLE, "
                         "STOP reason 4 (2 for the button), no tick after it (fault session only)",
}
_RIG_FAULTS = int(P.Status.DRIVE_FAULT | P.Status.LIMIT_SWITCH | P.Status.ESTOP)

_FAULTS = int(P.Status.faults())
_LATE, _CLAMPED = int(P.Status.COMMAND_LATE), int(P.Status.FORCE_CLAMPED)


@dataclass(frozen=True)
class Check:
    """The outcome of one named check.

    Parameters
    ----------
    name : str
        A key of :data:`CHECKS`.
    passed : bool or None
        True passed, False failed, None skipped (not observable, or not reached).
    reason : str
        One line: what was seen.
    """

    name: str
    passed: bool | None
    reason: str

    @property
    def result(self) -> str:
        """``"pass"``, ``"fail"`` or ``"skip"``."""
        return {True: "pass", False: "fail", None: "skip"}[self.passed]


@dataclass
class ConformanceReport:
    """The checks of one run against one target.

    Parameters
    ----------
    checks : list of Check
        In :data:`CHECKS` order.
    target_name : str
        The name the target gave in HELLO_ACK ("" if it never answered).
    """

    checks: list[Check]
    target_name: str = ""

    @property
    def passed(self) -> bool:
        """True if no check failed (skipped ones do not count against the target)."""
        return all(c.passed is not False for c in self.checks)

    def failed(self) -> list[Check]:
        """The failed checks.

        Returns
        -------
        list of Check
            Those with ``passed`` False.
        """
        return [c for c in self.checks if c.passed is False]

    def table(self) -> str:
        """A plain-text table: check, result, reason.

        Returns
        -------
        str
            One row per check under a header row.
        """
        rows = [("check", "result", "reason")] + [(c.name, c.result, c.reason) for c in self.checks]
        widths = [max(len(r[i]) for r in rows) for i in range(3)]
        lines = ["  ".join(v.ljust(w) for v, w in zip(r, widths)).rstrip() for r in rows]
        lines.insert(1, "  ".join("-" * w for w in widths))
        return "\n".join(lines)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form.

        Returns
        -------
        dict
            ``target_name``, ``passed`` and ``checks`` (name, result, reason).
        """
        return {"target_name": self.target_name, "passed": self.passed,
                "checks": [{"name": c.name, "result": c.result, "reason": c.reason} for c in self.checks]}


class _Record:
    """Everything received in one session, and the commands sent for it."""

    def __init__(self, sid: int, hello: P.Hello) -> None:
        self.sid, self.hello = sid, hello
        self.acks: list[tuple[int, P.HelloAck]] = []
        self.meas: dict[int, tuple[int, P.Header, P.Measurement]] = {}
        self.order: list[int] = []                     # measurement sequence numbers in arrival order
        self.stops: list[tuple[int, P.Stop]] = []
        self.sent: dict[int, float] = {}               # tick -> upper force of the command sent for it (ENABLE)

    def group(self, j: int) -> tuple[float, ...] | None:
        """Sample group j, from MEASUREMENT j+1 (or j+2)."""
        if j + 1 in self.meas and self.meas[j + 1][2].valid & P.Valid.PREV:
            return self.meas[j + 1][2].group("prev")
        if j + 2 in self.meas and self.meas[j + 2][2].valid & P.Valid.PREV2:
            return self.meas[j + 2][2].group("prev2")
        return None

    def status(self, k: int) -> int | None:
        return self.meas[k][2].status if k in self.meas else None

    @property
    def last(self) -> int:
        return max(self.meas, default=-1)


class _Host:
    """The scripted host: one UDP socket, packets filed by session."""

    def __init__(self, address: tuple[str, int], bind: tuple[str, int], allow_remote: bool, reply_timeout_s: float
                 ) -> None:
        self.link = UdpTransport(bind, peer=address, allow_remote=allow_remote)
        self.records: dict[int, _Record] = {}
        self.malformed = self.unknown = 0
        self.reply_timeout_s = reply_timeout_s

    def close(self) -> None:
        self.link.close()

    def send(self, msg: P.Message, sid: int, seq: int = 0) -> None:
        self.link.send(P.encode(msg, session=sid, sequence=seq, timestamp_ns=time.monotonic_ns()))

    def poll(self, timeout_s: float) -> tuple[_Record, P.Header, Any] | None:
        data = self.link.recv(max(0.0, timeout_s))
        if data is None:
            return None
        now = time.monotonic_ns()
        try:
            head, msg = P.decode(data)
        except P.ProtocolError:
            self.malformed += 1
            return None
        rec = self.records.get(head.session)
        if rec is None:
            self.unknown += 1
            return None
        if head.type == P.PacketType.HELLO_ACK:
            rec.acks.append((now, msg))
        elif head.type == P.PacketType.MEASUREMENT:
            if head.sequence not in rec.meas:
                rec.meas[head.sequence] = (now, head, msg)
                rec.order.append(head.sequence)
        elif head.type == P.PacketType.STOP:
            rec.stops.append((now, msg))
        return rec, head, msg

    def listen(self, duration_s: float) -> None:
        end = time.monotonic() + duration_s
        while (left := end - time.monotonic()) > 0:
            self.poll(left)

    def wait(self, until: Callable[[], bool], timeout_s: float) -> bool:
        end = time.monotonic() + timeout_s
        while not until():
            left = end - time.monotonic()
            if left <= 0:
                return False
            self.poll(min(left, 0.01))
        return True

    def open(self, hello: P.Hello, tries: int = 3) -> _Record:
        """HELLO (resent up to ``tries`` times) until HELLO_ACK; the record whatever came back."""
        sid = secrets.randbits(32) or 1
        rec = self.records[sid] = _Record(sid, hello)
        for _ in range(tries):
            self.send(hello, sid)
            if self.wait(lambda: bool(rec.acks or rec.stops), self.reply_timeout_s / tries):
                break
        return rec

    def drive(self, rec: _Record, policy: Callable[[int], list[tuple[Any, int]]], until_tick: int,
              timeout_s: float) -> str:
        """Answer each new tick k with ``policy(k)`` (messages or raw datagrams, with their sequence).

        Returns "ticks" once tick ``until_tick`` was seen, "stop" on a STOP from the target, "timeout" otherwise.
        """
        answered = rec.last
        if answered >= 0:
            answered -= 1   # a tick received before driving started is still to be answered
        end = time.monotonic() + timeout_s
        while True:
            if rec.stops:
                return "stop"
            k = rec.last
            if k > answered:
                answered = k
                for item, seq in policy(k):
                    if isinstance(item, bytes):
                        self.link.send(item)
                    else:
                        self.send(item, rec.sid, seq)
                        if isinstance(item, P.Command) and item.flags == P.CommandFlag.ENABLE and seq == k:
                            rec.sent[k] = item.upper_force_N
                if k >= until_tick:
                    return "ticks"
            left = end - time.monotonic()
            if left <= 0:
                return "timeout"
            self.poll(min(left, 0.01))

    def stop(self, rec: _Record, reason: P.StopReason = P.StopReason.COMPLETE) -> P.Stop | None:
        """STOP (three times, as the host does) until the target's STOP; the reply or None."""
        before = len(rec.stops)
        for _ in range(3):
            self.send(P.Stop(reason=int(reason), text="conformance"), rec.sid)
            if self.wait(lambda: len(rec.stops) > before, self.reply_timeout_s / 3):
                return rec.stops[before][1]
        return None


def _cmd(force: float, flags: int = int(P.CommandFlag.ENABLE)) -> P.Command:
    return P.Command(road_position_m=0.0, road_force_N=0.0, upper_force_N=float(force), flags=flags)


def _close(a: float, b: float, tol: float) -> bool:
    return abs(a - b) <= tol


def run_conformance(address: tuple[str, int], *, sample_rate_Hz: float = 1000.0,
                    bind: tuple[str, int] = (LOOPBACK, 0), allow_remote: bool = False, force_N: float = 1.0,
                    force_tolerance_N: float = 1e-6, refused_rate_Hz: float = 1.0e6, reply_timeout_s: float = 1.0,
                    counters: Callable[[], Mapping[str, int]] | None = None, fault_session: bool = False,
                    fault_wait_s: float = 30.0) -> ConformanceReport:
    """Drive the target at ``address`` through the obligations of PROTOCOL.md (see the module docstring).

    Parameters
    ----------
    address : (str, int)
        The target's IPv4 address and UDP port.
    sample_rate_Hz : float
        The rate asked for in every HELLO but the refusal's; the target must run it.
    bind : (str, int)
        Local address and port of the host's socket (loopback by default).
    allow_remote : bool
        Permit a non-loopback ``bind`` (a rig on a lab network).
    force_N : float
        The upper force commanded [N] (> 0); the HELLO limit is ``2 * force_N``
        and the clamping check commands ``3 * force_N``.
    force_tolerance_N : float
        How close an applied force must be to the expected one [N] (a target
        that sends measured force needs its sensor's resolution here).
    refused_rate_Hz : float
        A sample rate the target cannot run, for the refusal check.
    reply_timeout_s : float
        How long to wait for HELLO_ACK or a STOP reply [s] (generous; only a
        failing target makes the run wait this long).
    counters : callable, optional
        Returns the target's packet counters (a mapping with ``malformed``)
        when the target's counts can be read from outside (the emulator);
        without it the counting check is skipped.
    fault_session : bool
        Run only the rig-fault session (``rig_fault_latched``; every other
        check is skipped); without it that check is skipped.
    fault_wait_s : float
        Fault session: how long to wait for the target to report a rig fault [s].

    Returns
    -------
    ConformanceReport
        Every check of :data:`CHECKS`, in order.

    Raises
    ------
    ValueError
        ``sample_rate_Hz``, ``force_N``, ``force_tolerance_N`` or
        ``reply_timeout_s`` is not a finite number > 0 (tolerance: >= 0).
    """
    for name, v, low_ok in (("sample_rate_Hz", sample_rate_Hz, False), ("force_N", force_N, False),
                            ("force_tolerance_N", force_tolerance_N, True), ("reply_timeout_s", reply_timeout_s, False)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and (v >= 0 if low_ok else v > 0)):
            raise ValueError(f"run_conformance.{name}: expected a finite number {'>=' if low_ok else '>'} 0, got {v!r}")
    host = _Host(address, bind, allow_remote, reply_timeout_s)
    try:
        if fault_session:
            return _run_fault(host, float(sample_rate_Hz), float(force_N), float(force_tolerance_N), float(fault_wait_s))
        return _run(host, float(sample_rate_Hz), float(force_N), float(force_tolerance_N), float(refused_rate_Hz),
                    counters)
    finally:
        host.close()


def _run(host: _Host, fs: float, F: float, tol: float, refused_rate_Hz: float,
         counters: Callable[[], Mapping[str, int]] | None) -> ConformanceReport:
    T = 1.0 / fs
    out: dict[str, Check] = {}

    def put(name: str, ok: bool | None, reason: str) -> None:
        out[name] = Check(name, ok, reason)

    limit = 2.0 * F
    hello = P.Hello(sample_rate_Hz=fs, n_samples=60, seed=1, host_watchdog_s=0.25, upper_force_limit_N=limit,
                    experiment_id="conformance")
    run_s = lambda ticks: ticks * T + 2.0   # noqa: E731  generous: ticks may run late on a loaded machine

    # ---------------------------------------------------------------- session 1: handshake, ticks, STOP
    r1 = host.open(hello)
    if not r1.acks:
        put("hello_ack", False, f"no HELLO_ACK within {host.reply_timeout_s} s (3 HELLOs sent)")
        return ConformanceReport(_finish(out), "")
    ack = r1.acks[0][1]
    name = ack.target_name
    ok = ack.status == 0 and math.isclose(ack.sample_rate_Hz, fs, rel_tol=1e-12) and ack.target_watchdog_s > 0
    put("hello_ack", ok, f"status {ack.status}, {ack.sample_rate_Hz} Hz, watchdog {ack.target_watchdog_s} s, "
                         f"force limit {ack.upper_force_limit_N} N, {name!r}")
    if ack.status != 0:
        return ConformanceReport(_finish(out), name)
    watchdog_s = ack.target_watchdog_s
    host.wait(lambda: 0 in r1.meas, max(1.0, 20 * T))
    if 0 in r1.meas:
        m0 = r1.meas[0][2]
        put("measurement_0", not m0.valid & (P.Valid.PREV | P.Valid.PREV2) and not m0.status & _FAULTS,
            f"valid 0x{m0.valid:x}, status 0x{m0.status:x}")
    else:
        put("measurement_0", False, f"no MEASUREMENT 0 (first seen: {r1.order[:1]})")

    forces = [F if k % 2 else -F for k in range(200)]
    plain = lambda k: [(_cmd(forces[k % 200]), k)]   # noqa: E731
    foreign = secrets.randbits(32) or 2
    host.records[foreign] = _Record(foreign, hello)
    state: dict[str, Any] = {}

    def handshake_policy(k: int) -> list[tuple[Any, int]]:
        items = plain(k)
        if k == 5:
            state["acks"], state["k_hello"] = len(r1.acks), k
            items.append((hello, 0))
        if k == 10:
            host.send(hello, foreign)
        return items

    end = host.drive(r1, handshake_policy, 100, run_s(100))
    if "acks" in state and len(r1.acks) > state["acks"]:
        again = r1.acks[state["acks"]][1]
        later = [s for s in r1.order if s > state["k_hello"]]
        put("repeated_hello", again == ack and bool(later) and min(later) > state["k_hello"],
            f"same HELLO_ACK: {again == ack}; ticks after it: {later[:1]} .. {later[-1:]}")
    else:
        put("repeated_hello", False, "no HELLO_ACK for the repeated HELLO" if "acks" in state else f"not reached ({end})")
    fr = host.records.pop(foreign)
    put("foreign_hello_ignored", not fr.acks and not fr.stops and end == "ticks",
        f"answers to the foreign HELLO: {len(fr.acks)} HELLO_ACK, {len(fr.stops)} STOP; session {end}")
    _tick_checks(r1, T, put)
    _effect_checks(r1, tol, put)
    if end != "ticks":
        put("stop_reply", None, f"session 1 ended early ({end})")
        return ConformanceReport(_finish(out), name)

    reply = host.stop(r1, P.StopReason.COMPLETE)
    put("stop_reply", reply is not None and reply.reason == P.StopReason.COMPLETE,
        "no STOP reply" if reply is None else f"reason {reply.reason}, text {reply.text!r}")
    n_before = len(r1.stops)
    host.send(P.Stop(reason=int(P.StopReason.COMPLETE), text="again"), r1.sid)
    host.wait(lambda: len(r1.stops) > n_before, host.reply_timeout_s)
    second = r1.stops[n_before][1] if len(r1.stops) > n_before else None
    put("repeated_stop", second is not None and reply is not None and second.reason == reply.reason,
        "no answer to the repeated STOP" if second is None else f"reason {second.reason}, text {second.text!r}")
    last = r1.last
    for j in range(1, 4):
        host.send(_cmd(F), r1.sid, last + j)
    host.listen(max(0.2, 20 * T))
    after = [s for s in r1.order if s > last]
    put("no_ticks_after_stop", not after, f"measurements after the STOP reply: {after[:5]}")

    # ---------------------------------------------------------------- session 2: discarded commands, clamp, ESTOP
    r2 = host.open(hello)
    a2 = r2.acks[0][1] if r2.acks else None
    put("new_session_after_stop", a2 is not None and a2.status == 0,
        "no HELLO_ACK" if a2 is None else f"HELLO_ACK status {a2.status}")
    if a2 is not None and a2.status == 0:
        a = 10
        F_fut, F_late, big = 0.5 * F, 0.25 * F, 3.0 * F

        # Tick a: a command for tick a+4 (four periods ahead, so a host running late cannot make it current),
        # then nothing until tick a+5, which gets only a command for tick a+4 (past by then).
        fut, b = a + 4, a + 6

        def policy2(k: int) -> list[tuple[Any, int]]:
            if k == a:
                return [(_cmd(F_fut), fut)]
            if a < k < a + 5:
                return []
            if k == a + 5:
                return [(_cmd(F_late), fut)]
            if b <= k < b + 10:
                return [(_cmd(big if k % 2 else -big), k)]
            if k == b + 10:
                return [(_cmd(0.0, int(P.CommandFlag.ESTOP)), k)]
            return [(_cmd(F), k)]

        end2 = host.drive(r2, policy2, b + 28, run_s(b + 28))
        held = r2.group(a - 1)
        seen = {j: r2.group(j) for j in range(a, a + 6)}
        if held is None or any(g is None for g in seen.values()) or end2 != "ticks":
            for c in ("future_command_discarded", "late_command_discarded"):
                put(c, False, f"samples {a - 1}..{a + 5} not all received (session {end2})")
        else:
            h = held[3]
            applied = [seen[j][3] for j in range(a, a + 6)]  # type: ignore[index]
            put("future_command_discarded", all(_close(f, h, tol) for f in applied[:5]),
                f"samples {a}..{a + 4} applied {sorted(set(applied[:5]))} N with {h:.6g} N held and "
                f"{F_fut:.6g} N sent for tick {fut} at tick {a}")
            put("late_command_discarded", _close(applied[5], h, tol),
                f"applied {applied[5]:.6g} N with {h:.6g} N held and {F_late:.6g} N sent for a past tick")
        lim = min(limit, a2.upper_force_limit_N)
        clamp = [(j, r2.group(j), r2.status(j + 1)) for j in range(b, b + 10)]
        timely = [(j, g, s) for j, g, s in clamp if g is not None and s is not None and not s & _LATE]
        bad = [j for j, g, s in clamp if g is not None and abs(g[3]) > lim + tol]
        wrong = [j for j, g, s in timely if not (_close(abs(g[3]), lim, tol) and s & _CLAMPED)]
        put("force_clamped", bool(timely) and not bad and not wrong,
            f"limit {lim:.6g} N, {3 * F:.6g} N commanded; {len(timely)} in time, over the limit: {bad}, "
            f"not clamped or not flagged: {wrong}")
        # The ESTOP may arrive after its tick (a host running late): from the first zero-force sample on
        # (within three ticks of it), the ENABLE commands that follow must all apply zero.
        est = [(j, g) for j in range(b + 10, b + 27) if (g := r2.group(j)) is not None]
        zero = [j for j, g in est if _close(g[3], 0.0, tol)]
        first = zero[0] if zero else None
        nonzero = [j for j, g in est if first is not None and j > first and not _close(g[3], 0.0, tol)]
        put("estop_latched", first is not None and first <= b + 13 and len(est) >= 8 and not nonzero
            and end2 == "ticks",
            f"ESTOP at tick {b + 10}, zero force from sample {first}, then ENABLE {F:.6g} N: "
            f"non-zero force at {nonzero[:5]}")
        host.stop(r2)
    else:
        for c in ("future_command_discarded", "late_command_discarded", "force_clamped", "estop_latched"):
            put(c, None, "no second session")

    # ---------------------------------------------------------------- session 3: the watchdog, fault latching
    wd_limit_s = 2.0 * watchdog_s + 0.5
    r3 = host.open(hello)
    if r3.acks and r3.acks[0][1].status == 0:
        end3 = host.drive(r3, lambda k: plain(k) if k < 5 else [], 10 ** 9, 5 * T + wd_limit_s + 2.0)
        quiet_from = min((r3.meas[k][0] for k in r3.meas if k >= 5), default=None)
        if end3 == "stop" and r3.stops:
            t_stop, s = r3.stops[0]
            after_s = (t_stop - quiet_from) / 1e9 if quiet_from is not None else math.nan
            put("watchdog_stop", s.reason == P.StopReason.WATCHDOG and after_s <= wd_limit_s,
                f"STOP reason {s.reason} {s.text!r} {after_s:.3f} s after the last command "
                f"(target watchdog {watchdog_s} s)")
        else:
            put("watchdog_stop", False, f"no STOP after silence ({end3})")
        flagged = [k for k in sorted(r3.meas) if r3.meas[k][2].status & _FAULTS]
        if flagged:
            first = flagged[0]
            lost = [k for k in sorted(r3.meas) if k > first and not r3.meas[k][2].status & _FAULTS]
            put("fault_latched", not lost, f"fault first reported at tick {first}; later without it: {lost[:5]}")
        else:
            put("fault_latched", None, "the target sent no measurement with a fault bit before its STOP")
        n_stops = len(r3.stops)
        last = r3.last
        for j in range(1, 4):
            host.send(_cmd(F), r3.sid, last + j)
        host.send(P.Stop(reason=int(P.StopReason.WATCHDOG), text="host watchdog"), r3.sid)
        host.listen(max(0.2, 20 * T))
        after = [k for k in r3.order if k > last]
        again = r3.stops[n_stops][1] if len(r3.stops) > n_stops else None
        put("commands_after_fault_ignored", not after,
            f"measurements after the STOP: {after[:5]}; the repeated STOP answered with "
            f"{'nothing' if again is None else f'reason {again.reason}'}")
    else:
        for c in ("watchdog_stop", "fault_latched", "commands_after_fault_ignored"):
            put(c, False, "no HELLO_ACK for the watchdog session")

    # ---------------------------------------------------------------- session 4: faults cleared; late-only commands
    r4 = host.open(hello)
    if r4.acks and r4.acks[0][1].status == 0:
        host.wait(lambda: 0 in r4.meas, max(1.0, 20 * T))
        st = r4.status(0)
        put("new_session_clears_faults", st is not None and not st & _FAULTS,
            "no MEASUREMENT 0" if st is None else f"MEASUREMENT 0 status 0x{st:x}")
        end4 = host.drive(r4, lambda k: plain(k) if k < 5 else [(_cmd(F), k - 3)], 10 ** 9,
                          5 * T + wd_limit_s + 2.0)
        quiet_from = min((r4.meas[k][0] for k in r4.meas if k >= 5), default=None)
        if end4 == "stop" and r4.stops and quiet_from is not None:
            t_stop, s = r4.stops[0]
            after_s = (t_stop - quiet_from) / 1e9
            put("late_commands_do_not_feed_watchdog", s.reason == P.StopReason.WATCHDOG and after_s <= wd_limit_s,
                f"STOP reason {s.reason} {after_s:.3f} s after the last command in time")
        else:
            put("late_commands_do_not_feed_watchdog", False, f"no STOP while only late commands came ({end4})")
        host.stop(r4, P.StopReason.WATCHDOG)
    else:
        put("new_session_clears_faults", False, "no HELLO_ACK")
        put("late_commands_do_not_feed_watchdog", None, "no session")

    # ---------------------------------------------------------------- session 5: bad datagrams
    before = dict(counters()) if counters is not None else None
    r5 = host.open(hello)
    if r5.acks and r5.acks[0][1].status == 0:
        c = 8

        def bad(k: int) -> list[bytes]:
            good = bytearray(P.encode(_cmd(0.5 * F), session=r5.sid, sequence=k, timestamp_ns=0))
            crc = bytearray(good)
            crc[47] ^= 0x80                                               # payload changed, CRC kept
            version = bytearray(good)
            version[4] = 2
            version[-4:] = struct.pack("<I", zlib.crc32(bytes(version[:-4])))
            nan = bytearray(good)
            nan[40:48] = struct.pack("<d", math.nan)
            nan[-4:] = struct.pack("<I", zlib.crc32(bytes(nan[:-4])))
            return [bytes(crc), bytes(version), bytes(nan), bytes(good[:30])]

        end5 = host.drive(r5, lambda k: [(d, k) for d in bad(k)] if k == c else plain(k), c + 10, run_s(c + 10))
        h, g = r5.group(c - 1), r5.group(c)
        st = r5.status(c + 1)
        if h is None or g is None or st is None:
            put("bad_datagrams_dropped", False, f"samples {c - 1}, {c} or MEASUREMENT {c + 1} missing ({end5})")
        else:
            put("bad_datagrams_dropped", _close(g[3], h[3], tol) and bool(st & _LATE) and end5 == "ticks",
                f"applied {g[3]:.6g} N with {h[3]:.6g} N held; COMMAND_LATE {bool(st & _LATE)}; ticks {end5}")
        host.stop(r5)
        if counters is None:
            put("bad_datagrams_counted", None, "the target's counters are not readable from the wire")
        else:
            now = counters()
            grew = now.get("malformed", 0) - (before or {}).get("malformed", 0)
            put("bad_datagrams_counted", grew >= 4, f"malformed count grew by {grew} (4 sent)")
    else:
        put("bad_datagrams_dropped", False, "no HELLO_ACK")
        put("bad_datagrams_counted", None, "no session")

    # ---------------------------------------------------------------- session 6: refusal
    r6 = host.open(P.Hello(sample_rate_Hz=refused_rate_Hz, n_samples=10, seed=1, host_watchdog_s=0.25,
                           upper_force_limit_N=limit, experiment_id="conformance refusal"))
    host.wait(lambda: bool(r6.stops) or bool(r6.meas), host.reply_timeout_s)
    a6 = r6.acks[0][1] if r6.acks else None
    s6 = r6.stops[0][1] if r6.stops else None
    if a6 is not None and a6.status == 0:
        host.stop(r6, P.StopReason.HOST_ABORT)
    put("refusal", a6 is not None and a6.status == P.StopReason.REFUSED and s6 is not None
        and s6.reason == P.StopReason.REFUSED and not r6.meas,
        f"{refused_rate_Hz} Hz: HELLO_ACK status {None if a6 is None else a6.status}, "
        f"STOP {None if s6 is None else (s6.reason, s6.text)}, {len(r6.meas)} measurements")
    return ConformanceReport(_finish(out), name)


def _tick_checks(rec: _Record, T: float, put: Callable[[str, bool | None, str], None]) -> None:
    seqs = rec.order
    steps = [b - a for a, b in zip(seqs, seqs[1:])]
    backwards = [s for s in steps if s <= 0]
    gaps = [s for s in steps if s > 1]
    put("tick_sequence", len(seqs) > 10 and not backwards and len(gaps) <= max(1, len(steps) // 50),
        f"{len(seqs)} measurements, {len(gaps)} gaps, {len(backwards)} out of order")
    # The mean over the whole session, with a wide band: a loaded host (or emulator) stalls and catches up,
    # which moves single intervals and even their median, but a target at a wrong rate is still caught.
    ks = sorted(rec.meas)
    if len(ks) >= 10:
        span = (rec.meas[ks[-1]][0] - rec.meas[ks[0]][0]) / 1e9 / (ks[-1] - ks[0])
        put("tick_rate", 0.75 * T <= span <= 2.0 * T,
            f"mean interval {span * 1e3:.3f} ms over {ks[-1] - ks[0]} ticks, period {T * 1e3:.3f} ms")
    else:
        put("tick_rate", False, f"only {len(ks)} measurements")
    ts = [rec.meas[k][1].timestamp_ns for k in ks]
    if len(ts) >= 10 and ks[0] == 0:
        mono = all(b >= a for a, b in zip(ts, ts[1:]))
        early = [k for k, t in zip(ks, ts) if t < (k - 1) * T * 1e9]    # ticks are never early by a period
        mean = ts[-1] / 1e9 / ks[-1]
        put("timestamps", ts[0] <= max(5 * T, 0.01) * 1e9 and mono and not early and mean <= 2.0 * T,
            f"MEASUREMENT 0 at {ts[0] / 1e3:.1f} µs, mean step {mean * 1e3:.4f} ms, non-decreasing {mono}, "
            f"early ticks {early[:5]}")
    else:
        put("timestamps", False, "too few measurements, or no MEASUREMENT 0")


def _effect_checks(rec: _Record, tol: float, put: Callable[[str, bool | None, str], None]) -> None:
    on_time, wrong, held_ok, held_bad = 0, [], 0, []
    for k, f in sorted(rec.sent.items()):
        g, st = rec.group(k), rec.status(k + 1)
        if g is None or st is None:
            continue
        if st & _LATE:
            prev = rec.group(k - 1)
            if prev is not None and _close(g[3], prev[3], tol):
                held_ok += 1
            elif prev is not None:
                held_bad.append(k)
        else:
            on_time += 1
            if not _close(g[3], f, tol):
                wrong.append(k)
    put("commands_take_effect", on_time >= 5 and not wrong,
        f"{on_time} commands in time, applied force differs at {wrong[:5]}")
    if held_ok or held_bad:
        put("late_command_held", not held_bad, f"{held_ok} late commands held the previous force; not held: {held_bad[:5]}")
    else:
        put("late_command_held", None, "no command was late (the discarded-command checks cover holding)")
    pairs = [(k, rec.meas[k][2], rec.meas[k - 1][2]) for k in sorted(rec.meas) if k >= 3 and k - 1 in rec.meas]
    bad = [k for k, m, p in pairs if not (m.valid & P.Valid.PREV2) or m.group("prev2") != p.group("prev")]
    put("prev2_group", len(pairs) >= 5 and not bad, f"{len(pairs)} pairs, differing at {bad[:5]}")


def _run_fault(host: _Host, fs: float, F: float, tol: float, wait_s: float) -> ConformanceReport:
    """One session commanding ENABLE and ``F`` every tick until the target reports a rig fault."""
    T = 1.0 / fs
    n = int(math.ceil(wait_s * fs))
    hello = P.Hello(sample_rate_Hz=fs, n_samples=n, seed=1, host_watchdog_s=0.25, upper_force_limit_N=2.0 * F,
                    experiment_id="conformance-fault")
    out = {c: Check(c, None, "not run (fault session only)") for c in CHECKS}

    def put(name: str, ok: bool | None, reason: str) -> None:
        out[name] = Check(name, ok, reason)

    r = host.open(hello)
    if not r.acks or r.acks[0][1].status != 0:
        put("rig_fault_latched", False, "no HELLO_ACK status 0 for the fault session")
        return ConformanceReport([out[c] for c in CHECKS], r.acks[0][1].target_name if r.acks else "")
    name = r.acks[0][1].target_name
    # ENABLE with force F for every tick, also after the fault: the target must ignore it.
    end = host.drive(r, lambda k: [(_cmd(F if k % 2 else -F), k)], 10 ** 9, wait_s + 2.0)
    flagged = [k for k in sorted(r.meas) if r.meas[k][2].status & _RIG_FAULTS]
    if not flagged:
        put("rig_fault_latched", None, f"no rig fault reported within {wait_s} s ({end})")
        host.stop(r, P.StopReason.HOST_ABORT)
        return ConformanceReport([out[c] for c in CHECKS], name)
    first = flagged[0]
    bits = r.meas[first][2].status & _RIG_FAULTS
    unlatched = [k for k in sorted(r.meas) if k > first and not r.meas[k][2].status & bits]
    forced = [j for j in range(first, r.last) if (g := r.group(j)) is not None and not _close(g[3], 0.0, tol)]
    stop = r.stops[0][1] if r.stops else None
    want = P.StopReason.EMERGENCY_STOP if bits & P.Status.ESTOP else P.StopReason.FAULT
    last = r.last
    for j in range(1, 4):   # ENABLE after the STOP: nothing may start again
        host.send(_cmd(F), r.sid, last + j)
    host.listen(max(0.2, 20 * T))
    after = [k for k in r.order if k > last]
    ok = not unlatched and not forced and stop is not None and stop.reason == want and not after
    put("rig_fault_latched", ok,
        f"{P.Status(bits)!r} first at tick {first}; later without it: {unlatched[:5]}; force after it at samples "
        f"{forced[:5]}; STOP {'none' if stop is None else f'reason {stop.reason}'} (want {int(want)}); "
        f"ticks after the STOP: {after[:5]}")
    return ConformanceReport([out[c] for c in CHECKS], name)


def _finish(out: dict[str, Check]) -> list[Check]:
    out.setdefault("rig_fault_latched", Check("rig_fault_latched", None,
                                              "needs a rig fault: run the fault session (fault_session=True)"))
    return [out.get(n, Check(n, None, "not reached")) for n in CHECKS]


def main_conformance(args: Any) -> int:
    """The ``conformance`` subcommand: run :func:`run_conformance` against the rig of a rig configuration.

    Parameters
    ----------
    args : argparse.Namespace or similar
        ``rig_config`` (path of the rig YAML: rig address, host bind
        address, ``allow_remote``, ``sample_rate_Hz``, ``handshake_timeout_s``);
        optional ``force_N`` (default 1 N, at most a tenth of the effective
        upper-force limit), ``force_tolerance_N``, ``json`` (a path to
        write the report to) and ``fault_session`` (run the rig-fault
        session only).

    Returns
    -------
    int
        0 if no check failed, 1 otherwise (the table is printed to stdout).
    """
    from qcar.hardware import config   # the configuration reader is needed here only

    cfg = config.load(args.rig_config)
    force = getattr(args, "force_N", None)
    if force is None:
        force = min(1.0, 0.1 * cfg.safety.effective("upper_force_N"))
    report = run_conformance(cfg.rig_address, sample_rate_Hz=cfg.sample_rate_Hz, bind=cfg.host_bind,
                             allow_remote=cfg.allow_remote, force_N=float(force),
                             force_tolerance_N=float(getattr(args, "force_tolerance_N", None) or 1e-6),
                             reply_timeout_s=max(1.0, cfg.handshake_timeout_s),
                             fault_session=bool(getattr(args, "fault_session", False)))
    print(f"target {report.target_name!r} at {cfg.rig_address[0]}:{cfg.rig_address[1]}, {cfg.sample_rate_Hz} Hz")
    print(report.table())
    n_fail = len(report.failed())
    print(f"{'PASS' if report.passed else 'FAIL'}: {n_fail} failed, "
          f"{sum(c.passed is None for c in report.checks)} skipped of {len(report.checks)}")
    path = getattr(args, "json", None)
    if path:
        with open(path, "w", encoding="utf-8") as fh:
            json.dump(report.as_dict(), fh, indent=1)
            fh.write("\n")
    sys.stdout.flush()
    return 0 if report.passed else 1
