"""The hardware backend: the experiment API's Backend protocol over the rig protocol.

:class:`HardwareBackend` turns ``reset``/``feedback``/``step`` into HELLO,
one COMMAND per sample and the MEASUREMENT stream of PROTOCOL.md; the target
is the clock master and the host answers each tick.  :func:`run_experiment`
is the whole safe path: checks and dry run (nothing sent), handshake, the
run streamed to a recording, then ramp-out and STOP whatever happened.

Timing and equality with the direct MuJoCo run
----------------------------------------------
``feedback()`` at sample k is the tick-k deflection (sampled at t_k, before
command k).  ``step()`` sends command k and returns sample k as the target
took it right after command k took effect (MEASUREMENT k+1's ``prev`` group;
``prev2`` of k+2 if k+1 was lost).  That is the convention of
:mod:`qcar.sim.backends` (positions at t_k, the accelerometer's direct term of
command k), so against the emulator without faults every recorded sample is
bit-identical to :class:`qcar.sim.backends.MujocoBackend` given the same
commands (float64 travels unchanged).

Robustness
----------
Only packets of the current session, of the expected type and with a
sequence number above the last accepted one are used; the others are counted
(``describe()["counts"]``, so they land in the recording's metadata):
``malformed`` (any :class:`~qcar.hardware.protocol.ProtocolError`),
``stale_session``, ``duplicate``, ``out_of_order``, ``unexpected_type``.  A
sample whose packets k+1 and k+2 were both lost is recorded as NaN and
counted in ``lost_samples``; a command for a tick the target has already
passed is not sent (``skipped_commands``; the target held the previous one).
Ticks the target passed without a command of the host are counted
(``missed_deadlines``, whatever the cause: a stall of the host is seen here
even when no command is sent at all); ``max_missed_commands`` of them in a
row stop the run.  ``force_clamped_by_target`` counts the measurements that
report FORCE_CLAMPED.

Target faults
-------------
A measurement with a fault bit (drive fault, limit switch, the target's
e-stop, its watchdog) or a STOP from the target ends the run, but the sample
that packet carries is kept: the fault is raised at the next ``feedback`` or
``step``.  From then on the host sends no command with ENABLE: no ramp-out,
only zero-force ESTOP commands (ENABLE clear) and STOP (PROTOCOL.md, Faults).
"""

from __future__ import annotations

import errno
import math
import os
import queue
import secrets
import threading
import time
import zlib
from pathlib import Path
from typing import Any, Callable

import numpy as np

from qcar.sim import backends, experiment, recording, runner

from qcar.science import models
from qcar.hardware import controllers, protocol as P
from qcar.hardware.config import RigAdapterConfig
from qcar.hardware.realtime import loop_settings
from qcar.hardware.safety import DryRunRefused, EmergencyStop, EmergencyStopped, Guard, SafetyStop, dry_run, ramp_out
from qcar.hardware.transport import Transport, UdpTransport

SIGNALS = (models.ROAD, models.DEFLECTION, models.ACCELERATION, models.FORCE, models.BODY_DISPLACEMENT,
           models.UNSPRUNG_DISPLACEMENT)   # protocol.SAMPLE_FIELDS order
HANDSHAKE_TRIES = 3    # HELLOs sent in all within handshake_timeout_s while no HELLO_ACK has come
TARGET_WATCHDOG_FACTOR = 2.0   # a target watchdog longer than this × the host's is refused (PROTOCOL.md)
MIN_TARGET_WATCHDOG_PERIODS = 2   # ... and one shorter than this many sample periods
ZERO_STOP_REPEATS = 3  # zero-force ESTOP commands, then STOPs, sent when the host cannot ramp (UDP may lose one)
STOP_ACK_TIMEOUT_S = 0.2
STOP_ATTEMPTS = 3      # STOPs sent (one per STOP_ACK_TIMEOUT_S / STOP_ATTEMPTS) until the target acknowledges
# Flag bits as plain ints for the per-sample path (enum flag arithmetic costs microseconds a call).
_PREV, _PREV2 = int(P.Valid.PREV), int(P.Valid.PREV2)
_LATE, _FAULTS, _CLAMPED = int(P.Status.COMMAND_LATE), int(P.Status.faults()), int(P.Status.FORCE_CLAMPED)


class HardwareError(RuntimeError):
    """The rig link or the target failed (the message says how); the run stops and is marked aborted."""


class HandshakeError(HardwareError):
    """No or a refusing HELLO_ACK, or a target that does not fit the experiment."""


class WatchdogTripped(HardwareError):
    """No valid measurement within the watchdog time: zero force and STOP were sent."""


class RigFault(HardwareError):
    """The target reported a fault (drive, limit switch, its own e-stop or watchdog) or stopped the session."""


def _now_ns() -> int:
    return time.monotonic_ns()


class HardwareBackend(backends.Backend):
    """The Backend interface (:class:`qcar.sim.backends.Backend`) over a :class:`~qcar.hardware.transport.Transport`; see the module docstring.

    Parameters
    ----------
    transport : Transport
        Link to the target (its peer address is the only one accepted).
    sample_rate_Hz : float
        The target's tick rate; experiments at another rate are refused.
    watchdog_s : float
        No valid measurement for this long: zero force, STOP, :class:`WatchdogTripped`.
    force_limit_N : float
        The effective upper-force limit [N], told to the target in HELLO.
    handshake_timeout_s : float
        How long :meth:`reset` waits for HELLO_ACK [s] (HELLO is sent
        :data:`HANDSHAKE_TRIES` times within it).
    estop : EmergencyStop, optional
        Checked while waiting for each measurement.
    rig_name : str
        The rig's name, reported by :meth:`describe`.
    max_missed_commands : int, optional
        Stop the run (:class:`HardwareError`) once this many ticks in a row
        passed without a command of the host; None: count only.
    on_handshake : callable, optional
        ``on_handshake(ack)``, called once HELLO_ACK has been accepted and
        checked, before the first command; it may raise to refuse the target
        (STOP is then sent, no command).

    Attributes
    ----------
    session : int or None
        The current session id (None before the first :meth:`reset`).
    ack : HelloAck or None
        The target's HELLO_ACK of the current session.
    counts : dict of str to int
        Packet and sample counters (see the module docstring).
    link_down : bool
        True once nothing more will be applied by the target (watchdog, target STOP or fault).
    target_fault : str or None
        What the target reported (a fault bit or its STOP), once it did: no
        command with ENABLE is sent after it.
    shutdown : dict
        How the session was ended (:meth:`finish`, or the watchdog).
    """

    name = "hardware"

    def __init__(self, transport: Transport, *, sample_rate_Hz: float, watchdog_s: float, force_limit_N: float,
                 handshake_timeout_s: float = 1.0, estop: EmergencyStop | None = None, rig_name: str = "",
                 max_missed_commands: int | None = None,
                 on_handshake: Callable[[P.HelloAck], None] | None = None) -> None:
        self.transport = transport
        self.sample_rate_Hz, self.watchdog_s = float(sample_rate_Hz), float(watchdog_s)
        self.force_limit_N, self.handshake_timeout_s = float(force_limit_N), float(handshake_timeout_s)
        self.estop, self.rig_name = estop, rig_name
        self.max_missed_commands, self.on_handshake = max_missed_commands, on_handshake
        self.target_fault: str | None = None
        self._pending: HardwareError | None = None
        self.session: int | None = None
        self.ack: P.HelloAck | None = None
        self.counts = dict.fromkeys(("malformed", "stale_session", "duplicate", "out_of_order", "unexpected_type",
                                     "lost_samples", "recovered_from_prev2", "skipped_commands",
                                     "late_commands_reported", "force_clamped_by_target", "missed_deadlines",
                                     "commands_sent"), 0)
        self.link_down = False
        self.shutdown: dict[str, Any] = {}
        self._turnaround_ns: list[int] = []

    # ------------------------------------------------------------------ receiving
    def _send(self, msg: P.Message, seq: int = 0) -> None:
        self.transport.send(P.encode(msg, session=self.session or 0, sequence=seq, timestamp_ns=_now_ns()))

    def _accept(self, data: bytes) -> bool:
        """Process one datagram; True if it was a new measurement."""
        try:
            head, msg = P.decode(data)
        except P.ProtocolError:
            self.counts["malformed"] += 1
            return False
        if head.session != self.session:
            self.counts["stale_session"] += 1
            return False
        if head.type == P.PacketType.STOP:
            self.link_down = True  # the target has ended the session: nothing more will be applied
            why = f"the target stopped the session: {msg.text!r} (reason {P.StopReason.of(msg.reason).name})"  # type: ignore[union-attr]
            self.target_fault = self.target_fault or why
            self._fail(RigFault(why))
            return False
        if head.type != P.PacketType.MEASUREMENT:
            self.counts["unexpected_type"] += 1
            return False
        if head.sequence == self._tick:
            self.counts["duplicate"] += 1
            return False
        if head.sequence < self._tick:
            self.counts["out_of_order"] += 1
            return False
        m: P.Measurement = msg  # type: ignore[assignment]
        self._tick, self._latest, self._tick_recv_ns = head.sequence, m, _now_ns()
        self._last_valid_ns = self._tick_recv_ns
        if m.valid & _PREV:
            self._groups[head.sequence - 1] = m.group("prev")
        if m.valid & _PREV2 and head.sequence - 2 >= self._k and head.sequence - 2 not in self._groups:
            self._groups[head.sequence - 2] = m.group("prev2")
            self.counts["recovered_from_prev2"] += 1
        if m.status & _LATE:
            self.counts["late_commands_reported"] += 1
        if m.status & _CLAMPED:
            self.counts["force_clamped_by_target"] += 1
        if m.status & _FAULTS:
            fault = P.Status(m.status) & P.Status.faults()
            if fault & P.Status.WATCHDOG_TRIPPED:
                self.link_down = True
            why = f"tick {head.sequence}: the target reports {fault!r}"
            self.target_fault = self.target_fault or why
            # The samples this packet carries are kept: the fault stops the run at the next feedback or step.
            self._fail(RigFault(why))
        return True

    def _fail(self, exc: HardwareError) -> None:
        if self._pending is None:
            self._pending = exc

    def _raise_pending(self) -> None:
        if self._pending is not None:
            exc, self._pending = self._pending, None
            raise exc

    def _wait(self, until: Callable[[], bool], what: str, timeout_s: float | None = None) -> None:
        """Receive until ``until()`` holds; the watchdog (or ``timeout_s``) bounds each wait."""
        while not until():
            self._raise_pending()
            if self.estop is not None:
                self.estop.check()
            limit_ns = self._last_valid_ns + int((timeout_s or self.watchdog_s) * 1e9)
            remaining = (limit_ns - _now_ns()) / 1e9
            if remaining <= 0:
                self._trip(what, timeout_s or self.watchdog_s)
            data = self.transport.recv(min(remaining, 0.01))
            if data is not None:
                self._accept(data)

    def _drain(self) -> None:
        """Take every datagram already waiting, so the tick is current before a command is chosen."""
        while (data := self.transport.recv(0.0)) is not None:
            self._accept(data)

    def _zero_and_stop(self, reason: P.StopReason, text: str) -> str:
        """Zero force without ENABLE, then STOP: ``ZERO_STOP_REPEATS`` ESTOP commands, then as many STOPs.

        ESTOP is obeyed whatever its sequence, so the tick after the last one
        seen will do; UDP may lose a packet, hence the repeats.  Returns what
        was sent, for :attr:`shutdown`; a send error is reported there, not
        raised (the target's own watchdog is what stops the rig then).
        """
        sent = {"ESTOP": 0, "STOP": 0}
        errors: list[str] = []
        for what, msg, seq in (("ESTOP", P.Command(upper_force_N=0.0, road_position_m=self._last_cmd[0],
                                                   flags=int(P.CommandFlag.ESTOP)), max(self._tick + 1, 0)),
                               ("STOP", P.Stop(reason=int(reason), text=text[:P.NAME_BYTES]), 0)):
            for _ in range(ZERO_STOP_REPEATS):
                try:
                    self._send(msg, seq=seq)
                    sent[what] += 1
                except OSError as exc:
                    errors.append(str(exc))
        how = (f"zero force (ESTOP, ENABLE clear) sent {sent['ESTOP']} times, then STOP ({reason.name}) "
               f"{sent['STOP']} times")
        if errors:
            how += f"; {len(errors)} send error(s): {errors[0]}"
        return how

    def _trip(self, what: str, after_s: float) -> None:
        how = self._zero_and_stop(P.StopReason.WATCHDOG, "host watchdog")
        self.link_down = True
        self.shutdown = {"how": f"watchdog: {how}", "sent_ns": _now_ns()}
        raise WatchdogTripped(f"no valid measurement for {after_s} s while waiting for {what} "
                              f"(last tick {self._tick}); zero force and STOP sent")

    # ------------------------------------------------------------------ Backend protocol
    def reset(self, exp: experiment.Experiment) -> None:
        """Open a new session for ``exp``: HELLO (with a fresh random session id) until HELLO_ACK, then tick 0.

        Parameters
        ----------
        exp : Experiment
            The experiment; its sample rate must be the rig's.

        Raises
        ------
        HandshakeError
            The experiment's sample rate differs from the rig's, no HELLO
            could be sent, no HELLO_ACK came within ``handshake_timeout_s``,
            the target answered in another protocol version, refused the
            session (a non-zero status or a STOP), ticks at another rate, or
            states a target watchdog of 0, of fewer than
            :data:`MIN_TARGET_WATCHDOG_PERIODS` periods or of more than
            :data:`TARGET_WATCHDOG_FACTOR` × the host's ``watchdog_s``.
            (:class:`WatchdogTripped` if the first measurement does not
            follow; ``on_handshake`` may raise its own.)
        """
        if not math.isclose(exp.sample_rate_Hz, self.sample_rate_Hz, rel_tol=1e-12):
            raise HandshakeError(f"experiment {exp.name!r}: sample_rate_Hz {exp.sample_rate_Hz} differs from the "
                                 f"rig's {self.sample_rate_Hz} (rig config sample_rate_Hz)")
        self.session = secrets.randbits(32) or 1
        self.ack = None
        self._tick, self._k, self._commanded = -1, 0, -1
        self._groups: dict[int, tuple[float, ...]] = {}
        self._latest: P.Measurement | None = None
        self._last_cmd = (0.0, 0.0)
        self._turnaround_ns = []
        self.link_down = False
        self.shutdown = {}
        self.target_fault, self._pending = None, None
        self._accounted, self._missed_run, self._sent_ticks = -1, 0, set()
        hello = P.Hello(sample_rate_Hz=float(exp.sample_rate_Hz), n_samples=exp.n_samples, seed=int(exp.seed) % 2**64,
                        host_watchdog_s=self.watchdog_s, upper_force_limit_N=self.force_limit_N,
                        experiment_id=exp.name.encode("utf-8")[:P.NAME_BYTES].decode("utf-8", "ignore"))
        deadline = _now_ns() + int(self.handshake_timeout_s * 1e9)
        sent, errors = 0, []
        for _ in range(HANDSHAKE_TRIES):
            try:
                self._send(hello)
                sent += 1
            except OSError as exc:   # an unreachable address: said so, never counted as a HELLO sent
                errors.append(exc)
            until = min(deadline, _now_ns() + int(self.handshake_timeout_s / HANDSHAKE_TRIES * 1e9))
            while self.ack is None or self._ack_session != self.session:
                remaining = (until - _now_ns()) / 1e9
                if remaining <= 0:
                    break
                data = self.transport.recv(remaining)
                if data is None:
                    break
                self._handshake_packet(data)
            if self.ack is not None and self._ack_session == self.session:
                break
        else:
            if sent == 0:
                raise HandshakeError(f"no HELLO could be sent to the rig {self._peer()}: {errors[-1]}")
            failed = f"; {len(errors)} could not be sent: {errors[-1]}" if errors else ""
            raise HandshakeError(f"no HELLO_ACK from the rig {self._peer()} within {self.handshake_timeout_s} s "
                                 f"(handshake_timeout_s; HELLO sent {sent} time(s){failed})")
        ack = self.ack
        if ack.status != 0:
            raise HandshakeError(f"the target {ack.target_name!r} refused the session (status {ack.status})")
        if not math.isclose(ack.sample_rate_Hz, exp.sample_rate_Hz, rel_tol=1e-12):
            raise HandshakeError(f"the target ticks at {ack.sample_rate_Hz} Hz, the experiment needs {exp.sample_rate_Hz}")
        twd, bound = ack.target_watchdog_s, TARGET_WATCHDOG_FACTOR * self.watchdog_s
        if not MIN_TARGET_WATCHDOG_PERIODS / self.sample_rate_Hz <= twd <= bound:
            raise HandshakeError(
                f"the target {ack.target_name!r} states target_watchdog_s {twd:g} s; expected at least "
                f"{MIN_TARGET_WATCHDOG_PERIODS} sample periods ({MIN_TARGET_WATCHDOG_PERIODS / self.sample_rate_Hz:g} s) "
                f"and at most {TARGET_WATCHDOG_FACTOR:g} × the host's watchdog_s {self.watchdog_s:g} s = {bound:g} s "
                "(the target must zero the force about as soon as the host would)")
        if self.on_handshake is not None:
            self.on_handshake(ack)
        self._last_valid_ns = _now_ns()
        self._wait(lambda: self._tick >= 0, "the first measurement", timeout_s=max(self.watchdog_s, 0.5))

    def _peer(self) -> str:
        peer = getattr(self.transport, "peer", None)
        return f"{peer[0]}:{peer[1]}" if peer else "(no address)"

    def _handshake_packet(self, data: bytes) -> None:
        try:
            head, msg = P.decode(data)
        except P.ProtocolError as exc:
            # An intact packet of another version is a target this host cannot talk to: say so.
            if exc.field == "version" and len(data) >= 8 and \
                    zlib.crc32(data[:-P.CRC.size]) == P.CRC.unpack_from(data, len(data) - P.CRC.size)[0]:
                raise HandshakeError(f"the target answered in another protocol version ({exc})") from None
            self.counts["malformed"] += 1
            return
        if head.session != self.session:
            self.counts["stale_session"] += 1
        elif head.type == P.PacketType.HELLO_ACK:
            self.ack, self._ack_session = msg, head.session  # type: ignore[assignment]
        elif head.type == P.PacketType.STOP:
            raise HandshakeError(f"the target refused the session: {msg.text!r}")  # type: ignore[union-attr]
        else:
            self.counts["unexpected_type"] += 1

    _ack_session: int | None = None

    def feedback(self) -> dict[str, float]:
        """The controller's input for sample k: the deflection at t_k, before command k.

        Returns
        -------
        dict of str to float
            ``{models.DEFLECTION: x_s - x_u [m]}``: the tick-k reading (the
            newest one received), or sample k's own reading of t_k if
            measurement k was lost and k+1 brought it.

        Raises
        ------
        RigFault
            The target reported a fault or stopped the session (the samples
            before it are recorded).
        """
        self._drain()
        self._raise_pending()
        k = self._k
        if self._tick > k and k in self._groups:
            return {models.DEFLECTION: self._groups[k][1]}   # tick k was lost; sample k's reading of t_k
        # Normally the tick-k reading; if tick k and sample k are both missing, the newest reading there is
        # (the command it leads to is not sent anyway: the target has passed tick k).
        return {models.DEFLECTION: self._latest.tick_deflection_m}  # type: ignore[union-attr]

    def step(self, road_m: float, force_N: float) -> dict[str, float]:
        """Send command k (unless the target has passed tick k) and wait for sample k.

        Parameters
        ----------
        road_m : float
            Road-motor position command [m].
        force_N : float
            Upper-motor force command [N].

        Returns
        -------
        dict of str to float
            Sample k by signal name (:data:`SIGNALS`, SI units): NaN
            everywhere if measurements k+1 and k+2 were both lost, NaN for
            the body and unsprung displacements if the target does not
            measure them.  (:class:`WatchdogTripped` while waiting stops the run.)

        Raises
        ------
        RigFault
            The target reported a fault or stopped the session: no command is sent.
        HardwareError
            ``max_missed_commands`` ticks in a row passed without a command.
        """
        k = self._k
        self._drain()
        self._raise_pending()   # after a target fault no command with ENABLE goes out
        if self._tick == k:
            self._send(P.Command(road_position_m=road_m, upper_force_N=force_N, flags=int(P.CommandFlag.ENABLE)), seq=k)
            self._commanded = k
            self._sent_ticks.add(k)
            self._turnaround_ns.append(_now_ns() - self._tick_recv_ns)
            self.counts["commands_sent"] += 1
        else:
            self.counts["skipped_commands"] += 1  # the target passed tick k and held the previous command
        self._last_cmd = (road_m, force_N)
        self._count_missed()
        self._wait(lambda: k in self._groups or self._tick >= k + 2, f"sample {k}")
        group = self._groups.pop(k, None)
        for j in [j for j in self._groups if j < k]:
            del self._groups[j]
        self._k = k + 1
        if group is None:
            self.counts["lost_samples"] += 1
            group = (math.nan,) * len(SIGNALS)
        out = dict(zip(SIGNALS, group))
        # A rig without x_s / x_u sensors keeps the columns (the recording format does not depend on the
        # rig) but records NaN; describe()["rig"]["capabilities"] says why.
        caps = self.ack.capabilities if self.ack else 0
        if not caps & P.Capability.BODY_POSITION:
            out[models.BODY_DISPLACEMENT] = math.nan
        if not caps & P.Capability.UNSPRUNG_POSITION:
            out[models.UNSPRUNG_DISPLACEMENT] = math.nan
        return out

    def _count_missed(self) -> None:
        """Account for every tick whose deadline has passed (the next tick has come): had it a command?"""
        for j in range(self._accounted + 1, self._tick):
            if j in self._sent_ticks:
                self._sent_ticks.discard(j)
                self._missed_run = 0
            else:
                self.counts["missed_deadlines"] += 1
                self._missed_run += 1
                if self.max_missed_commands is not None and self._missed_run >= self.max_missed_commands:
                    self._accounted = j
                    raise HardwareError(f"the host missed the command deadline of {self._missed_run} ticks in a row "
                                        f"(ticks {j - self._missed_run + 1} to {j}; safety.max_missed_commands "
                                        f"{self.max_missed_commands}): the host stalled or cannot keep up")
        self._accounted = max(self._accounted, self._tick - 1)

    # ------------------------------------------------------------------ ending
    def finish(self, ramp_s: float, reason: P.StopReason = P.StopReason.COMPLETE, text: str = "done",
               estop_ramp_s: float | None = None) -> dict[str, Any]:
        """Ramp the last command to zero over ``ramp_s`` (one command per tick), then STOP.

        Nothing is ramped if the link is already down (the host watchdog, a
        target STOP): zero force and STOP were sent then.  After a target
        fault nothing with ENABLE is sent: zero-force ESTOP commands and STOP
        (:data:`ZERO_STOP_REPEATS` of each).  The ramp is not cut short by a
        raised emergency stop; one raised during the ramp (Ctrl-C, SIGTERM,
        a stop key while a finished run ramps out) shortens what is left of
        it to ``estop_ramp_s``, ends with STOP reason EMERGENCY_STOP and is
        recorded (``shutdown["interrupted"]``).  If the ramp is interrupted
        otherwise (the link or the target fails), zero force (ESTOP) and STOP
        are sent.  STOP is resent up to :data:`STOP_ATTEMPTS` times within
        :data:`STOP_ACK_TIMEOUT_S` until the target answers it.

        Parameters
        ----------
        ramp_s : float
            Ramp duration [s] (a ramp has at least one command).
        reason : StopReason
            The STOP's reason code.
        text : str
            The STOP's text (its first :data:`~qcar.hardware.protocol.NAME_BYTES` characters are sent).
        estop_ramp_s : float, optional
            The ramp an emergency stop raised during this ramp shortens it to [s]; None: ``ramp_s``.

        Returns
        -------
        dict
            What was done, for the metadata (also kept as :attr:`shutdown`):
            ``how`` and ``sent_ns``, after a completed ramp
            ``stop_acknowledged`` and ``stop_sent``, and ``interrupted``
            (the emergency stop's reason) if one was raised during the ramp.
        """
        if self.session is None:
            return self.shutdown
        if self.target_fault is not None:
            # The target has faulted (it latches the fault and ignores ENABLE): no ramp, nothing with ENABLE.
            how = self._zero_and_stop(reason, text)
            self.shutdown = {"how": f"target fault ({self.target_fault}): no ramp-out; {how}", "sent_ns": _now_ns()}
            self.link_down = True
            return self.shutdown
        if self.link_down:
            return self.shutdown
        if self._tick < 0:  # the handshake did not complete: no command was ever sent
            self._send(P.Stop(reason=int(reason), text=text[:P.NAME_BYTES]))
            self.shutdown = {"how": "STOP sent (no session was running)", "sent_ns": _now_ns()}
            return self.shutdown
        n_tail = max(1, int(math.ceil(ramp_s * self.sample_rate_Hz)))
        road0, force0 = self._last_cmd
        sent = 0
        # The ramp-out is the answer to an emergency stop: the (still raised) e-stop flag must not cut it short.
        estop, self.estop = self.estop, None
        raised_before = estop is not None and estop.event.is_set()
        interrupted: str | None = None
        weights = list(ramp_out(n_tail))
        try:
            i = 0
            while i < len(weights):
                if interrupted is None and not raised_before and estop is not None and estop.event.is_set():
                    # Stopped by the operator during the ramp: what is left goes to zero over the e-stop ramp.
                    interrupted = estop.reason
                    reason, text = P.StopReason.EMERGENCY_STOP, "emergency stop"
                    w_now = weights[i - 1] if i else 1.0
                    n_e = max(1, int(math.ceil((ramp_s if estop_ramp_s is None else estop_ramp_s) * self.sample_rate_Hz)))
                    if n_e < len(weights) - i:
                        weights = weights[:i] + list(w_now * ramp_out(n_e))
                w = weights[i]
                # One command per tick: answer the current tick unless it has been answered already.
                self._drain()
                if self._tick <= self._commanded and self.target_fault is None:
                    target = self._commanded + 1
                    self._wait(lambda: self._tick >= target, "a ramp-out tick")
                if self.target_fault is not None:   # nothing with ENABLE after a target fault
                    self._pending = None
                    self.shutdown = {"how": f"ramp-out stopped after {sent} of {len(weights)} commands: target "
                                            f"fault ({self.target_fault}); " + self._zero_and_stop(reason, text),
                                     "sent_ns": _now_ns()}
                    self.link_down = True
                    return self.shutdown
                self._send(P.Command(road_position_m=road0 * w, upper_force_N=force0 * w,
                                     flags=int(P.CommandFlag.ENABLE | P.CommandFlag.RAMP)), seq=self._tick)
                self._commanded = self._tick
                sent += 1
                i += 1
        except (HardwareError, EmergencyStopped, OSError) as exc:   # OSError: the socket itself failed
            self._pending = None
            self.shutdown = {"how": f"ramp-out interrupted after {sent} of {len(weights)} commands: "
                                    f"{type(exc).__name__}: {exc}", "sent_ns": _now_ns()}
            if interrupted is not None:
                self.shutdown["interrupted"] = interrupted
            if not self.link_down or self.target_fault is not None:
                self.shutdown["how"] += "; " + self._zero_and_stop(reason, text)
                self.link_down = True
            return self.shutdown
        finally:
            self.estop = estop
        # UDP may lose the STOP: resend it until the target acknowledges (the watchdog path sends three too).
        acked, attempts = False, 0
        while not acked and attempts < STOP_ATTEMPTS:
            self._send(P.Stop(reason=int(reason), text=text[:P.NAME_BYTES]))
            attempts += 1
            deadline = _now_ns() + int(STOP_ACK_TIMEOUT_S / STOP_ATTEMPTS * 1e9)
            while not acked and (remaining := (deadline - _now_ns()) / 1e9) > 0:
                data = self.transport.recv(remaining)
                if data is None:
                    break
                try:
                    head, msg = P.decode(data)
                except P.ProtocolError:
                    self.counts["malformed"] += 1
                    continue
                acked = head.type == P.PacketType.STOP and head.session == self.session
        self.shutdown = {"how": f"ramp-out over {len(weights)} samples ({ramp_s} s"
                                + (f", shortened by the emergency stop" if interrupted else "")
                                + f") from road {float(road0):.6g} m, force {float(force0):.6g} N, then STOP "
                                  f"({P.StopReason.of(reason).name})",
                         "stop_acknowledged": acked, "stop_sent": attempts, "sent_ns": _now_ns()}
        if interrupted is not None:
            self.shutdown["interrupted"] = interrupted
        return self.shutdown

    def target_identity(self) -> dict[str, Any] | None:
        """Who answered the handshake, for every recording's ``meta["target"]``.

        Returns
        -------
        dict or None
            ``name``, ``emulated`` (the EMULATED capability: an emulator or a
            test plant, not a rig), ``capabilities`` (names) and
            ``protocol_version`` (the document's, ``"1.1"``); None before a HELLO_ACK.
        """
        ack = self.ack
        if ack is None:
            return None
        return {"name": ack.target_name, "emulated": bool(ack.capabilities & P.Capability.EMULATED),
                "capabilities": [c.name for c in P.Capability if ack.capabilities & c],
                "protocol_version": P.DOCUMENT_VERSION}

    def describe(self) -> dict[str, Any]:
        """The backend's account of the session, for the recording's metadata.

        Returns
        -------
        dict
            ``backend``, ``protocol_version``, ``session``, ``rig`` (name,
            target name, capabilities, the target's limits), ``sample_rate_Hz``,
            ``watchdog_s``, ``transport``, ``counts``, ``timing`` (what the
            acceleration samples mean; host turnaround p50, p99 and max [µs])
            and ``shutdown``.
        """
        ack = self.ack
        t = np.asarray(self._turnaround_ns, dtype=float) / 1e3
        return {
            "backend": self.name, "protocol_version": P.VERSION, "session": self.session,
            "rig": {"name": self.rig_name,
                    "target_name": ack.target_name if ack else None,
                    "capabilities": [c.name for c in P.Capability if ack and ack.capabilities & c],
                    "target_limits": None if ack is None else {
                        "upper_force_limit_N": ack.upper_force_limit_N, "upper_stroke_m": ack.upper_stroke_m,
                        "road_stroke_m": ack.road_stroke_m, "target_watchdog_s": ack.target_watchdog_s}},
            "sample_rate_Hz": self.sample_rate_Hz, "watchdog_s": self.watchdog_s,
            "transport": self.transport.describe(), "counts": dict(self.counts),
            "timing": {"acceleration": ("sampled right after command k took effect (experiment convention)"
                                        if ack and ack.capabilities & P.Capability.POST_COMMAND_SAMPLE else
                                        "sampled at t_k before command k: direct term of command k-1 "
                                        "(one-sample offset, PROTOCOL.md Timing)"),
                       "host_turnaround_us_p50_p99_max": ([float(np.percentile(t, 50)), float(np.percentile(t, 99)),
                                                           float(t.max())] if t.size else None)},
            "shutdown": self.shutdown,
        }


_DISK_FULL = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG}
RESERVE_BYTES = 256 * 1024   # kept free on the recording's disk for the final meta.json of a full disk


def _is_disk_full(exc: BaseException | None) -> bool:
    while exc is not None:
        if isinstance(exc, OSError) and exc.errno in _DISK_FULL:
            return True
        exc = exc.__cause__ or exc.__context__
    return False


class _HardwareWriter(recording.Writer):
    """A recording writer for the real-time loop: disk I/O in a thread, final metadata from the backend.

    ``append`` only queues a copy of the block; a worker thread formats,
    writes and fsyncs it (``Writer.flush_every``), so a slow disk cannot stall
    the loop past the target's watchdog.  ``close`` drains the queue first,
    so the recording holds every sample handed over; a write error is raised
    on the next ``append`` (which stops the run: the rig is ramped to rest)
    and the recording ends aborted with the reason (``"disk full: …"`` for a
    full disk).  ``close`` (what ``experiment.run`` calls) only records the
    status: the files are finished by ``finalize`` once the rig has been
    ramped to rest.  The final meta.json carries the backend's end-of-run
    account (counters, shutdown).  :meth:`update_meta` (the handshake's
    account) is written by the worker too, in order with the samples.

    A file of :data:`RESERVE_BYTES` (``.reserve``) holds space on the
    recording's disk; it is removed when the recording is finished, first of
    all on a full disk, so the final meta.json can still be written.
    """

    def __init__(self, *args: Any, describe: Callable[[], dict[str, Any]], **kw: Any) -> None:
        super().__init__(*args, **kw)
        self._describe = describe
        self._queue: queue.Queue[tuple[str, Any] | None] = queue.Queue()
        self._error: BaseException | None = None
        self._write_failed: BaseException | None = None   # kept after it was raised, for the final reason
        self._ended: tuple[str, str | None, dict[str, Any]] | None = None
        self._reserve = Path(self.folder) / ".reserve"
        try:
            with open(self._reserve, "wb") as fh:
                fh.write(bytes(RESERVE_BYTES))
                fh.flush()
                os.fsync(fh.fileno())
        except OSError:
            self._release_reserve()   # no room even for this: the run still goes, meta.json may not be final
        self._worker = threading.Thread(target=self._work, name="qcar-recording-writer", daemon=True)
        self._worker.start()

    def _release_reserve(self) -> None:
        try:
            self._reserve.unlink()
        except FileNotFoundError:
            pass

    def _work(self) -> None:
        while (item := self._queue.get()) is not None:
            if self._error is None:
                try:
                    kind, payload = item
                    if kind == "rows":
                        super().append(*payload)
                    else:
                        self.meta.update(payload)
                        self._dump()
                except BaseException as exc:  # kept for the loop's thread to raise
                    self._error = self._write_failed = exc

    def _dump(self) -> None:
        """meta.json, atomically; a failed write leaves no ``meta.json.tmp`` behind."""
        try:
            recording._dump_meta(self._meta_path, self.meta)
        except BaseException:
            self._meta_path.with_suffix(".json.tmp").unlink(missing_ok=True)
            raise

    def _raise_pending(self) -> None:
        if self._error is not None:
            err, self._error = self._error, None
            raise err

    def append(self, time_s: np.ndarray, signals: dict[str, np.ndarray]) -> None:  # type: ignore[override]
        self._raise_pending()
        self._queue.put(("rows", (np.array(time_s, dtype=float),
                                  {c: np.array(signals[c], dtype=float) for c in self.columns})))

    def update_meta(self, **fields: Any) -> None:
        """Queue fields for meta.json (written by the worker, so the loop never waits for the disk).

        Parameters
        ----------
        **fields : Any
            JSON-serialisable metadata fields (replacing ones of the same name).
        """
        self._queue.put(("meta", dict(fields)))

    def close(self, status: str = "complete", reason: str | None = None, **extra: Any) -> None:
        """Remember how the run ended; :meth:`finalize` writes it after the ramp-out.

        ``experiment.run`` closes its writer as soon as the samples end.
        Draining the queue, fsync and meta.json then would hold the last
        command on the rig for as long as the disk takes; the ramp-out to
        rest must come first.

        Parameters
        ----------
        status : str
            ``"complete"`` or ``"aborted"``.
        reason : str or None
            Why the run was aborted.
        **extra : Any
            More metadata fields.
        """
        if self._ended is None:
            self._ended = (status, reason, extra)

    def end_as(self, status: str, reason: str | None) -> None:
        """Replace the remembered status (an emergency stop during the ramp-out ends a finished run aborted).

        Parameters
        ----------
        status : str
            ``"complete"`` or ``"aborted"``.
        reason : str or None
            Why.
        """
        extra = self._ended[2] if self._ended else {}
        self._ended = (status, reason, extra)

    @property
    def ended(self) -> bool:
        return self._ended is not None

    def finalize(self, **more: Any) -> None:
        """Drain the queue, then close the recording with the remembered status and the backend's account.

        Parameters
        ----------
        **more : Any
            More metadata fields for the final meta.json.

        Raises
        ------
        RecordingError
            A sample block or meta.json could not be written (a full disk
            says ``disk full``); the recording is closed aborted first if the
            disk allows it at all.
        """
        status, reason, extra = self._ended or ("aborted", "the run ended without closing its recording", {})
        extra = {**extra, **more}
        if self._worker.is_alive():
            self._queue.put(None)
            self._worker.join()
        failed = self._write_failed
        if failed is not None:
            status = "aborted"
            reason = (f"disk full: {failed}" if _is_disk_full(failed) else f"recording write failed: {failed!r}")
            self._release_reserve()   # room for the final meta.json
        try:
            try:
                super().close(status, reason, backend=self._describe(), **extra)
            except OSError as exc:
                # The disk filled up while the file was being finished: meta.json says so, with the rows on disk.
                self._release_reserve()
                reason = f"disk full: {exc}" if _is_disk_full(exc) else f"recording write failed: {exc!r}"
                failed = failed or exc
                try:
                    self._fh.close()
                except OSError:
                    pass
                self.meta.update(extra, backend=self._describe(), status="aborted", reason=reason,
                                 n_samples=self._rows_on_disk())
                self.closed = True
                self._dump()
        finally:
            self._release_reserve()
        if failed is not None:
            raise recording.RecordingError(f"{self.folder}: {reason}; the rig was stopped and the recording "
                                           f"marked aborted with {self.meta.get('n_samples')} samples") from failed

    def _rows_on_disk(self) -> int:
        """Complete sample rows in the data file (the header and a cut last line do not count)."""
        data = Path(self.folder) / "samples.csv"
        try:
            text = data.read_bytes()
        except OSError:
            return 0
        return max(0, text.count(b"\n") - 1)

    def amend(self, **extra: Any) -> None:
        """Add fields to a closed recording's meta.json (atomically), keeping status and reason.

        Parameters
        ----------
        **extra : Any
            JSON-serialisable metadata fields.
        """
        self.meta.update(extra)
        self._dump()


def preflight(exp: experiment.Experiment, cfg: RigAdapterConfig,
              fitted: models.QuarterCarParams | None = None) -> dict[str, Any]:
    """Every check that needs no rig: sample rate, controller (dimensions, closed-loop stability), dry run.

    Raises (:class:`HandshakeError`, :class:`~qcar.hardware.controllers.ControllerFileError`,
    :class:`~qcar.hardware.safety.DryRunRefused`) before anything is sent.

    Parameters
    ----------
    exp : qcar.sim.experiment.Experiment
        The experiment to check.
    cfg : RigAdapterConfig
        The rig configuration.
    fitted : QuarterCarParams, optional
        The fitted parameters, when the configuration's dry run uses them
        (see :meth:`RigAdapterConfig.nominal_params`).

    Returns
    -------
    dict
        ``dry_run`` (:func:`~qcar.hardware.safety.dry_run`'s report) and, for
        an experiment with a controller, ``controller_check``
        (:func:`~qcar.hardware.controllers.validate`'s report).

    Raises
    ------
    HandshakeError
        The experiment's sample rate differs from the rig configuration's.
        (:class:`~qcar.hardware.controllers.ControllerFileError` and
        :class:`~qcar.hardware.safety.DryRunRefused` come from the checks it
        calls.)  Nothing has been sent when any of them is raised.
    """
    if not math.isclose(exp.sample_rate_Hz, cfg.sample_rate_Hz, rel_tol=1e-12):
        raise HandshakeError(f"experiment {exp.name!r}: sample_rate_Hz {exp.sample_rate_Hz} differs from the rig "
                             f"config's sample_rate_Hz {cfg.sample_rate_Hz}")
    params = cfg.nominal_params(fitted)
    out: dict[str, Any] = {}
    if exp.controller is not None:
        out["controller_check"] = controllers.validate(exp.controller, params, where=f"experiment {exp.name!r} controller")
    out["dry_run"] = dry_run(exp, cfg.safety, params)
    return out


def run_experiment(exp: experiment.Experiment, cfg: RigAdapterConfig, folder: Path,
                   transport: Transport | None = None,
                   progress: Callable[[int, dict[str, int]], None] | None = None,
                   estop: EmergencyStop | None = None, extra_meta: dict[str, Any] | None = None,
                   block: int = 100, fitted: models.QuarterCarParams | None = None) -> recording.Recording:
    """Preflight, then the run on the rig streamed to a new recording ``folder``, then ramp-out and STOP.

    Whatever ends the run (completion, a safety stop, Ctrl-C, the watchdog,
    a rig fault), every sample received is in the recording and its
    meta.json says how it ended (``status``, ``reason``, ``backend.shutdown``).
    ``progress(n, counts)`` is called every ``block`` samples with the
    packet counters (the CLI's live summary).

    Parameters
    ----------
    exp : qcar.sim.experiment.Experiment
        The experiment.
    cfg : RigAdapterConfig
        The rig configuration (address, rate, safety).
    folder : Path
        The new recording's folder (must not exist).
    transport : Transport, optional
        The link to the target (a UDP link from ``cfg`` is opened and closed here if omitted).
    progress : callable, optional
        ``progress(n, counts)``, called every ``block`` samples.
    estop : EmergencyStop, optional
        The operator's emergency stop, checked every sample.
    extra_meta : dict, optional
        More fields for the recording's meta.json.
    block : int
        Samples per progress call and writer block.
    fitted : QuarterCarParams, optional
        The fitted parameters, when the configuration's dry run uses them (see :func:`preflight`).

    Returns
    -------
    qcar.sim.recording.Recording
        The run, with the checks and the backend's account in its metadata.

    Raises
    ------
    RecordingError
        ``folder`` already exists.  The errors of :func:`preflight` are
        raised before anything is sent; those of the run
        (:class:`HardwareError`, :class:`SafetyStop`,
        :class:`~qcar.hardware.safety.EmergencyStopped`, ...) are re-raised
        after the ramp-out and the recording are finished.
    """
    checks = preflight(exp, cfg, fitted)
    if Path(folder).exists():
        raise recording.RecordingError(f"{folder}: a recording (or file) already exists there; "
                                       "recordings are never overwritten")
    own = transport is None
    if own:
        transport = UdpTransport(cfg.host_bind, peer=cfg.rig_address, allow_remote=cfg.allow_remote)
    host_limit_N = cfg.safety.effective("upper_force_N")
    writer: _HardwareWriter | None = None

    def handshake(ack: P.HelloAck) -> None:
        # The target clamps to the smaller of its limit and the host's: the dry run must hold for that one.
        # Below the smaller limit no command is clamped, so the prediction is unchanged and only its force
        # peak is compared again; above it the prediction was of commands the rig would not apply.
        limit = min(host_limit_N, ack.upper_force_limit_N) if ack.upper_force_limit_N > 0 else host_limit_N
        peak = checks["dry_run"]["predicted_peaks"]["upper_force_N"]
        checks["dry_run"].update(force_limit_N=limit, target_force_limit_N=ack.upper_force_limit_N)
        if peak > limit:
            checks["dry_run"]["passed"] = False
            raise DryRunRefused(f"dry run of {exp.name!r} refused after the handshake (no command was sent): the "
                                f"predicted peak upper_force_N {peak:.4g} exceeds the target's force limit "
                                f"{ack.upper_force_limit_N:.4g} N (below the host's {host_limit_N:.4g} N)")
        guard.limit_force(limit)
        if writer is not None:   # a crash from here on leaves the session, the target and its timing on disk
            writer.update_meta(target=hw.target_identity(), backend=guard.describe(), dry_run=checks["dry_run"])

    hw = HardwareBackend(transport, sample_rate_Hz=cfg.sample_rate_Hz, watchdog_s=cfg.safety.watchdog_s,
                         force_limit_N=host_limit_N, handshake_timeout_s=cfg.handshake_timeout_s, estop=estop,
                         rig_name=cfg.rig_name, max_missed_commands=cfg.safety.max_missed_commands,
                         on_handshake=handshake)
    guard = Guard(hw, cfg.safety, estop=estop)
    meta = {"experiment": exp.describe(), "backend": guard.describe(), "rig_config": cfg.describe(), **checks,
            "target": None, **(extra_meta or {})}
    try:
        # Column order of the MuJoCo backend's recordings (the protocol's sample-group order).
        writer = _HardwareWriter(folder, [c for c in SIGNALS if c in exp.record], meta, describe=guard.describe)
    except BaseException:
        if own:
            transport.close()
        raise
    ramp, reason, text = cfg.safety.ramp_out_s, P.StopReason.COMPLETE, "done"
    settings = loop_settings()
    settings.__enter__()   # GC paused, GIL hand-off 0.5 ms (see qcar.hardware.realtime) until the STOP is sent
    try:
        rec = runner.run(exp, guard, writer=writer, block=block,
                             progress=None if progress is None else (lambda n: progress(n, hw.counts)))
    except BaseException as exc:
        if isinstance(exc, EmergencyStopped):
            ramp, reason, text = cfg.safety.estop_ramp_s, P.StopReason.EMERGENCY_STOP, "emergency stop"
        else:
            ramp, reason, text = cfg.safety.estop_ramp_s, P.StopReason.HOST_ABORT, "host abort"
        if not writer.ended:   # runner.run() resets the backend (the handshake) before it guards the writer
            writer.close("aborted", f"{type(exc).__name__}: {exc}")
        raise
    finally:
        try:
            hw.finish(ramp, reason, text, estop_ramp_s=cfg.safety.estop_ramp_s)   # the rig to rest before any disk I/O
        finally:
            settings.__exit__(None, None, None)
            try:
                interrupted = hw.shutdown.get("interrupted")
                if interrupted is not None and writer._ended is not None and writer._ended[0] == "complete":
                    writer.end_as("aborted", f"EmergencyStopped: emergency stop during the ramp-out: {interrupted}")
                writer.finalize(target=hw.target_identity())
            finally:
                if own:
                    transport.close()
    if hw.shutdown.get("interrupted") is not None:
        raise EmergencyStopped(f"emergency stop during the ramp-out: {hw.shutdown['interrupted']} (the run's samples "
                               "are all recorded; the recording is marked aborted)")
    extras = {k: v for k, v in rec.meta.items() if k not in ("experiment", "backend")}
    writer.amend(**extras)
    rec.meta.update(checks, backend=guard.describe(), target=hw.target_identity())
    return rec


__all__ = ["SIGNALS", "HANDSHAKE_TRIES", "TARGET_WATCHDOG_FACTOR", "MIN_TARGET_WATCHDOG_PERIODS", "ZERO_STOP_REPEATS",
           "RESERVE_BYTES", "STOP_ACK_TIMEOUT_S", "STOP_ATTEMPTS", "HardwareBackend", "HardwareError",
           "HandshakeError", "WatchdogTripped", "RigFault", "SafetyStop", "preflight", "run_experiment"]
