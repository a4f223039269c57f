"""The target side of the rig protocol on loopback, with the MuJoCo rig behind it.

The emulator is what a lab's real-time target does (PROTOCOL.md), with
:class:`qcar.sim.backends.MujocoBackend` as the rig: it answers HELLO, then
ticks at the sample rate (real time × ``speed``; ``speed=0`` is lockstep,
each tick waiting for its command), sends a MEASUREMENT at every tick, applies
each COMMAND over its sample, and keeps its own watchdog (no valid command
for ``target_watchdog_s`` → zero force, STOP).  Physics and sensor noise are
the backend's own (``reset``/``feedback``/``step``), so the samples it sends
are those of a direct MuJoCo run given the same commands.

It logs everything it did (:class:`SessionLog`: each sample it measured, each
command it received with its arrival time, each command it applied and the
fate of each packet), so tests check a run against the emulator's own
account, and it injects the faults of :class:`~qcar.hardware.faults.FaultConfig`.

Run it in a thread (:meth:`Emulator.start`, a context manager) or as
``python -m qcar emulate --rig-config rig.yaml``.
"""

from __future__ import annotations

import heapq
import math
import threading
import time
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from qcar.sim import backends, experiment, rig
from qcar.sim.sensors import SensorModel

from qcar.science import models
from qcar.hardware import protocol as P
from qcar.hardware.backend import SIGNALS as _SAMPLE_SIGNALS   # the signals of a sample group, in protocol.SAMPLE_FIELDS order
from qcar.hardware.faults import TARGET_FAULTS, FaultConfig, FaultPlan
from qcar.hardware.realtime import loop_settings
from qcar.hardware.transport import Transport, UdpTransport

__all__ = ["TARGET_NAME", "SessionLog", "Emulator", "log_summary"]

TARGET_NAME = "qcar-emulator"


def _now_ns() -> int:
    return time.monotonic_ns()


@dataclass
class SessionLog:
    """What the emulator did in one session (times: ``time.monotonic_ns``).

    Parameters
    ----------
    session : int
        The session id of the HELLO.
    hello : Hello
        The HELLO that opened the session.
    samples : dict of int to dict
        Sample k as sent (signal name → value, SI units; spikes included).
    applied : list of (int, float, float, str)
        Per tick: k, road position [m] and upper force [N] applied, and how:
        ``"ok"``, ``"disabled"`` (no ENABLE, or ESTOP: zero force), ``"held"``
        (no command in time: the previous one kept), ``"watchdog"`` (zero
        force) or ``"stop"`` (STOP from the host: zero force).
    commands : list of (int, int, int, Command)
        Each COMMAND accepted: arrival time [ns], the host's timestamp [ns],
        its sequence number and the command.
    sent : list of (int, int, str)
        Each MEASUREMENT: k, time [ns] and fate (``"sent"``, ``"duplicated"``,
        ``"held back"``, ``"dropped"``).
    tick_ns : list of int
        When tick k was sampled [ns].
    spikes : list of int
        Samples that carry an injected spike.
    events : list of str
        Stalls, a dead link, the target watchdog, in order.
    counts : dict of str to int
        ``malformed``, ``stale_commands``, ``late_commands``,
        ``dropped_commands`` and ``foreign_session`` packets, and
        ``repeated_hello`` (HELLOs of this session answered again).
    end_reason : str
        How the session ended (empty while it runs).
    watchdog_tick : int or None
        The tick at which the target watchdog tripped, if it did.
    done : threading.Event
        Set when the session has ended.
    """

    session: int
    hello: P.Hello
    samples: dict[int, dict[str, float]] = field(default_factory=dict)     # sample k as sent (spikes included)
    applied: list[tuple[int, float, float, str]] = field(default_factory=list)  # (k, road, force, how)
    commands: list[tuple[int, int, int, P.Command]] = field(default_factory=list)  # (recv_ns, host_ts_ns, seq, cmd)
    sent: list[tuple[int, int, str]] = field(default_factory=list)         # (k, send_ns, fate)
    tick_ns: list[int] = field(default_factory=list)                       # when tick k was sampled
    spikes: list[int] = field(default_factory=list)
    events: list[str] = field(default_factory=list)
    counts: dict[str, int] = field(default_factory=lambda: {"malformed": 0, "stale_commands": 0, "late_commands": 0,
                                                           "dropped_commands": 0, "foreign_session": 0,
                                                           "repeated_hello": 0})
    end_reason: str = ""
    watchdog_tick: int | None = None
    done: threading.Event = field(default_factory=threading.Event)



class Emulator:
    """A target that speaks the protocol on ``transport``; see the module docstring.

    Parameters
    ----------
    cfg : rig.RigConfig
        The MuJoCo rig (``standin.rig_config(params)`` for the project's).
    sensors : SensorModel, optional
        Simulated sensors, seeded per session by HELLO.seed.
    transport : Transport, optional
        Default: UDP on ``bind``.  A transport without a fixed peer is locked
        to each session's host (the HELLO's sender) while that session lasts.
    bind : (str, int)
        Address and port of the default UDP transport (port 0: any free one;
        see :attr:`address`); ignored when ``transport`` is given.
    speed : float
        1 real time, 2 twice as fast, 0 lockstep.
    faults : FaultConfig, optional
        Faults to inject; default none.
    target_watchdog_s : float
        Zero force and STOP after this long without a valid command.
    lockstep_timeout_s : float
        Lockstep: how long a tick waits for its command before holding the last one.
    post_command_sample : bool
        Take sample group k right after command k took effect (the experiment
        convention; bit-exact with MujocoBackend), or emulate a target that
        samples once per tick, whose acceleration of sample k carries the direct
        term of command k-1 (PROTOCOL.md, Timing).
    name : str
        Target name sent in HELLO_ACK.

    Raises
    ------
    ValueError
        ``speed`` is negative or not finite.
    """

    def __init__(self, cfg: rig.RigConfig, sensors: SensorModel | None = None,
                 transport: Transport | None = None, bind: tuple[str, int] = ("127.0.0.1", 0),
                 speed: float = 1.0, faults: FaultConfig | None = None, target_watchdog_s: float = 0.05,
                 lockstep_timeout_s: float = 0.05, name: str = TARGET_NAME, post_command_sample: bool = True) -> None:
        if not math.isfinite(speed) or speed < 0:
            raise ValueError(f"Emulator.speed: expected a finite number >= 0, got {speed!r}")
        self.cfg, self.sensors = cfg, sensors or SensorModel()
        self.transport = transport if transport is not None else UdpTransport(bind, peer=None)
        self.speed, self.faults = float(speed), faults or FaultConfig()
        self.target_watchdog_s, self.lockstep_timeout_s = float(target_watchdog_s), float(lockstep_timeout_s)
        self.name = name
        self.post_command_sample = bool(post_command_sample)
        self._scratch: mujoco.MjData | None = None
        self.sessions: list[SessionLog] = []
        self.counts = {"malformed": 0, "ignored_idle": 0, "stop_repeated": 0}
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._outq: list[tuple[int, int, bytes]] = []   # (due_ns, order, datagram)
        self._order = 0
        self._held: bytes | None = None                  # a packet held back by the reorder fault
        self._ack: bytes = b""                           # the HELLO_ACK of the running session, resent to a repeated HELLO
        # The state "ended" of PROTOCOL.md: the last session, its host and the STOP that ended it (resent to a repeat).
        self._ended: tuple[int, Any, bytes] | None = None
        # A transport without a fixed peer locks onto each session's host and is released after it.
        self._relock = isinstance(self.transport, UdpTransport) and self.transport.peer is None
        self.backend = backends.MujocoBackend(cfg, sensors=self.sensors)

    # ------------------------------------------------------------------ lifecycle
    @property
    def address(self) -> tuple[str, int]:
        """The address and port the emulator's transport is bound to (a UDP transport only)."""
        return self.transport.local_address  # type: ignore[attr-defined]

    def start(self) -> "Emulator":
        """Run :meth:`serve` in a daemon thread.

        Returns
        -------
        Emulator
            This emulator (so ``with Emulator(...).start()`` and ``emu = Emulator(...).start()`` work).
        """
        self._thread = threading.Thread(target=self.serve, name="qcar-emulator", daemon=True)
        self._thread.start()
        return self

    def stop(self, timeout_s: float = 5.0) -> None:
        """End :meth:`serve` (a running session stops at its next tick) and close the transport.

        Parameters
        ----------
        timeout_s : float
            Longest wait for the serving thread to finish [s].
        """
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout_s)
        self.transport.close()

    def __enter__(self) -> "Emulator":
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def serve(self, max_sessions: int | None = None) -> None:
        """Answer HELLOs and run sessions until :meth:`stop` (or ``max_sessions``).

        Packets other than HELLO between sessions are counted
        (``counts["ignored_idle"]``, or ``counts["malformed"]``) and dropped,
        except a repeated STOP of the session that has just ended, which is
        answered with the STOP that ended it (``counts["stop_repeated"]``).

        Parameters
        ----------
        max_sessions : int or None
            Return once this many sessions (:attr:`sessions`) have been run; None: until :meth:`stop`.
        """
        while not self._stop.is_set() and (max_sessions is None or len(self.sessions) < max_sessions):
            data = self.transport.recv(0.05)
            if data is None:
                continue
            try:
                head, msg = P.decode(data)
            except P.ProtocolError:
                self.counts["malformed"] += 1
                continue
            if head.type == P.PacketType.STOP and self._answer_repeated_stop(head.session):
                continue
            if head.type != P.PacketType.HELLO:
                self.counts["ignored_idle"] += 1   # commands or STOPs of a finished session
                continue
            if (self._ended is not None and head.session == self._ended[0]
                    and P.decode(self._ended[2])[1].reason != P.StopReason.REFUSED):  # type: ignore[union-attr]
                self.counts["ignored_idle"] += 1   # a late resend of the HELLO of a session that has run and ended
                continue
            if self._relock:
                self.transport.lock_peer(self.transport.last_sender)  # type: ignore[attr-defined]
            host = getattr(self.transport, "peer", None)
            try:
                self._session(head, msg)  # type: ignore[arg-type]
            finally:
                if self._ended is not None and self._ended[0] == head.session:
                    self._ended = (head.session, host, self._ended[2])
                if self._relock:
                    self.transport.lock_peer(None)  # type: ignore[attr-defined]

    def _answer_repeated_stop(self, session: int) -> bool:
        """Resend the STOP that ended ``session`` (its host lost the first one); False if it is not the last session."""
        ended = self._ended
        if ended is None or ended[0] != session:
            return False
        if self._relock:
            if self.transport.last_sender != ended[1]:  # type: ignore[attr-defined]
                return False
            self.transport.lock_peer(ended[1])  # type: ignore[attr-defined]
        try:
            self.transport.send(ended[2])
        finally:
            if self._relock:
                self.transport.lock_peer(None)  # type: ignore[attr-defined]
        self.counts["stop_repeated"] += 1
        return True

    def _end(self, session: int, stop: P.Stop) -> None:
        """Send the STOP that ends ``session`` and remember it for a repeated STOP."""
        data = P.encode(stop, session=session, sequence=0, timestamp_ns=_now_ns())
        self._ended = (session, None, data)
        self.transport.send(data)

    # ------------------------------------------------------------------ sending
    def _send(self, msg: P.Message, session: int, seq: int, ts_ns: int) -> None:
        self.transport.send(P.encode(msg, session=session, sequence=seq, timestamp_ns=ts_ns))

    def _queue(self, data: bytes, due_ns: int) -> None:
        heapq.heappush(self._outq, (due_ns, self._order, data))
        self._order += 1

    def _flush(self) -> None:
        now = _now_ns()
        while self._outq and self._outq[0][0] <= now:
            self.transport.send(heapq.heappop(self._outq)[2])

    def _next_due_ns(self) -> int | None:
        return self._outq[0][0] if self._outq else None

    # ------------------------------------------------------------------ a session
    def _refuse(self, head: P.Header, why: str) -> None:
        self._send(P.HelloAck(status=int(P.StopReason.REFUSED), target_name=self.name), head.session, 0, _now_ns())
        self._end(head.session, P.Stop(reason=int(P.StopReason.REFUSED), text=why[:P.NAME_BYTES]))

    def _session(self, head: P.Header, hello: P.Hello) -> None:
        fs = hello.sample_rate_Hz
        log = SessionLog(session=head.session, hello=hello)
        self.sessions.append(log)
        n = max(1, int(hello.n_samples))
        self._held = None   # nothing held over from an earlier session
        try:
            exp = experiment.Experiment("emulated", fs, road_m=np.zeros(n), seed=int(hello.seed))
            self.backend.sensors = self.sensors
            self.backend.reset(exp)
        except experiment.ExperimentError as exc:
            log.end_reason = f"refused: {exc}"
            self._refuse(head, "sample rate not supported")
            log.done.set()
            return
        # EMULATED: recordings of this target are never taken for rig data.
        caps = P.Capability.BODY_POSITION | P.Capability.UNSPRUNG_POSITION | P.Capability.EMULATED
        if self.post_command_sample:
            caps |= P.Capability.POST_COMMAND_SAMPLE
        self._ack = P.encode(P.HelloAck(status=0, capabilities=int(caps), sample_rate_Hz=fs,
                                        upper_force_limit_N=self.cfg.force_limit_N, upper_stroke_m=self.cfg.stroke_m,
                                        # the MuJoCo road (a mocap plate, or a servo without end stops) has no travel limit
                                        road_stroke_m=0.0, target_watchdog_s=self.target_watchdog_s,
                                        target_name=self.name), session=head.session, sequence=0, timestamp_ns=_now_ns())
        self._ended = None
        self.transport.send(self._ack)
        try:
            with loop_settings():
                self._ticks(log, hello, n)
        finally:
            self._outq.clear()
            log.done.set()

    def _ticks(self, log: SessionLog, hello: P.Hello, n: int) -> None:
        fs, session = hello.sample_rate_Hz, log.session
        period_ns = 0 if self.speed == 0 else int(round(1e9 / (fs * self.speed)))
        limit = min(self.cfg.force_limit_N, hello.upper_force_limit_N or math.inf)
        faults, plan = self.faults, FaultPlan(self.faults)
        b, r = self.backend, self.backend.rig
        road_cmd = force_cmd = 0.0
        status = 0
        estopped = False   # an ESTOP command latches zero force for the rest of the session (PROTOCOL.md)
        n_ticks = P.max_session_ticks(n, fs)
        last_valid_cmd_ns = t0 = _now_ns()
        stall_shift_ns = 0
        k = 0
        while not self._stop.is_set():
            if faults.stall_at_sample is not None and k == faults.stall_at_sample and faults.stall_s > 0:
                log.events.append(f"stall {faults.stall_s} s before tick {k}")
                time.sleep(faults.stall_s)  # a frozen target: no ticks, no physics
                stall_shift_ns += int(faults.stall_s * 1e9)
                last_valid_cmd_ns += int(faults.stall_s * 1e9)  # its watchdog clock froze with it
            if period_ns:
                due = t0 + stall_shift_ns + k * period_ns
                while (wait := due - _now_ns()) > 0:
                    self._poll_sends(wait)
            dead = faults.dead_after_samples is not None and k >= faults.dead_after_samples
            if dead and k == faults.dead_after_samples:
                log.events.append(f"link dead from tick {k}")
            if k == n:
                b.sensors = SensorModel()  # the ramp-out tail beyond the experiment is noise-free
            if k >= n_ticks:   # the host should have sent STOP long ago: end the session (the force is zeroed)
                r.set_force(0.0)
                log.events.append(f"session bound of {n_ticks} ticks reached")
                log.end_reason = "session too long"
                if not dead:
                    self._end(session, P.Stop(reason=int(P.StopReason.FAULT), text="session too long"))
                return
            tf = plan.at(k)
            if faults.target_fault is not None and k == faults.target_fault_at_sample:
                # The target's own fault: zero force, drive disabled, the bit latched for the rest of the session.
                status |= TARGET_FAULTS[faults.target_fault]
                force_cmd = 0.0
                r.set_force(0.0)
                log.events.append(f"target fault {faults.target_fault} at tick {k}: force set to zero")
            # --- tick k: sample the position sensors (before command k)
            t_tick = _now_ns()
            log.tick_ns.append(t_tick)
            defl = b.feedback()[models.DEFLECTION]
            if not self.post_command_sample:
                pre_accel = self._accelerometer_now(k)
            if tf.spike and faults.spike_signal == models.DEFLECTION:
                defl += faults.spike_size
            valid = int(P.Valid.BODY_POSITION | P.Valid.UNSPRUNG_POSITION)
            groups: dict[str, tuple[float, ...]] = {}
            for tag, j, bit in (("prev", k - 1, P.Valid.PREV), ("prev2", k - 2, P.Valid.PREV2)):
                s = log.samples.get(j)
                if s is not None:
                    valid |= int(bit)
                    groups[tag] = tuple(s[name] for name in _SAMPLE_SIGNALS)
                else:
                    groups[tag] = (0.0,) * 6
            meas = P.Measurement(tick_road_position_m=r.road_displacement(), tick_deflection_m=defl,
                                 tick_body_position_m=r.body_displacement(),
                                 tick_unsprung_position_m=r.unsprung_displacement(),
                                 **{f"{tag}_{f}": v for tag in ("prev", "prev2")
                                    for f, v in zip(P.SAMPLE_FIELDS, groups[tag])},
                                 status=status, valid=valid)
            if not dead:
                self._send_measurement(log, k, P.encode(meas, session=session, sequence=k,
                                                        timestamp_ns=max(0, t_tick - t0)), tf)
            status &= ~int(P.Status.COMMAND_LATE | P.Status.FORCE_CLAMPED)
            if status & int(P.Status.DRIVE_FAULT | P.Status.LIMIT_SWITCH | P.Status.ESTOP):
                # The fault bit has gone out with this tick's MEASUREMENT (and sample k-1): end the session.
                log.end_reason = f"target fault {faults.target_fault}"
                if not dead:
                    self._end(session, P.Stop(reason=int(P.StopReason.EMERGENCY_STOP if status & int(P.Status.ESTOP)
                                                         else P.StopReason.FAULT), text="rig fault"))
                return
            # --- wait for command k
            # Command k must arrive within one period of the tick actually sent: an emulator tick that
            # started late (Python on a busy OS) must not eat into the host's window.  Ticks then
            # catch up with the nominal schedule (their sleep is skipped while behind).
            deadline = (max(t0 + stall_shift_ns + (k + 1) * period_ns, t_tick + period_ns) if period_ns
                        else _now_ns() + int(self.lockstep_timeout_s * 1e9))
            got, got_seq, stop = self._await_command(log, k, deadline, dead, tf)
            if stop is not None:
                force_cmd = 0.0
                log.applied.append((k, road_cmd, 0.0, "stop"))
                log.end_reason = f"STOP from host: {stop.text!r} (reason {stop.reason})"
                r.set_force(0.0)
                self._end(session, P.Stop(reason=stop.reason, text="ack"))
                return
            how = "ok"
            now = _now_ns()
            if got is not None:
                estopped = estopped or bool(got.flags & P.CommandFlag.ESTOP)
                if got_seq == k and not got.flags & P.CommandFlag.ESTOP:
                    last_valid_cmd_ns = now   # only a command that takes effect for its own tick feeds the watchdog
                enabled = bool(got.flags & P.CommandFlag.ENABLE) and not estopped
                if enabled:
                    road_cmd = got.road_position_m
                force_cmd = got.upper_force_N if enabled else 0.0   # disabled: zero force, the road held where it is
                if not enabled:
                    how = "disabled"
            else:
                log.counts["late_commands"] += 1
                status |= int(P.Status.COMMAND_LATE)
                how = "held"
            tripped = now - last_valid_cmd_ns > self.target_watchdog_s * 1e9
            if tripped:
                force_cmd, how = 0.0, "watchdog"
                status |= int(P.Status.WATCHDOG_TRIPPED)
            if abs(force_cmd) > limit:
                force_cmd = math.copysign(limit, force_cmd)
                status |= int(P.Status.FORCE_CLAMPED)
            # --- apply command k over [t_k, t_{k+1}) and take sample k right after it took effect
            sample = b.step(road_cmd, force_cmd)
            if not self.post_command_sample:
                # A target that samples once per tick: its accelerometer reading of sample k is the one taken
                # at t_k, before command k (positions and the applied force are the same either way).
                sample[models.ACCELERATION] = pre_accel
            if tf.spike and faults.spike_signal != models.DEFLECTION:
                sample[faults.spike_signal] += faults.spike_size
            if tf.spike:
                log.spikes.append(k)
                if faults.spike_signal == models.DEFLECTION:
                    sample[models.DEFLECTION] = defl   # the same reading as the tick's
            log.samples[k] = sample
            log.applied.append((k, road_cmd, force_cmd, how))
            k += 1
            if tripped:
                log.watchdog_tick = k - 1
                log.events.append(f"target watchdog tripped at tick {k - 1}: force set to zero")
                log.end_reason = "target watchdog"
                if not dead:
                    self._end(session, P.Stop(reason=int(P.StopReason.WATCHDOG), text="target watchdog"))
                return

    def _accelerometer_now(self, k: int) -> float:
        """The body acceleration at the current state with the command still held (u_{k-1}), as sensed.

        Computed on a scratch copy so the rig's own data, and so its samples, are untouched.
        """
        r = self.backend.rig
        if self._scratch is None:
            self._scratch = mujoco.MjData(r.model)
        d, src = self._scratch, r.data
        d.qpos[:], d.qvel[:], d.ctrl[:], d.mocap_pos[:] = src.qpos, src.qvel, src.ctrl, src.mocap_pos
        d.time = src.time
        mujoco.mj_forward(r.model, d)
        a = float(d.sensordata[r.sensor_slices[rig.SENSOR_ACCELEROMETER]][2] - r.cfg.gravity_m_s2)
        noise = self.backend.sensor_noise()
        if self.backend.sensors.active and k < len(next(iter(noise.values()), [])):
            a = float(self.backend.sensors.measure(models.ACCELERATION, a, noise, k))
        return a

    def _poll_sends(self, wait_ns: int) -> None:
        due = self._next_due_ns()
        if due is not None:
            wait_ns = min(wait_ns, max(0, due - _now_ns()))
        time.sleep(wait_ns / 1e9)
        self._flush()

    def _send_measurement(self, log: SessionLog, k: int, data: bytes, tf: Any) -> None:
        now = _now_ns()
        if tf.drop:
            log.sent.append((k, now, "dropped"))
            return
        due = now + int(self.faults.delay_s * 1e9)
        held = self._held
        if tf.reorder and held is None:
            self._held = data  # goes out after the next packet
            log.sent.append((k, now, "held back"))
            return
        self._queue(data, due)
        if tf.duplicate:
            self._queue(data, due)
        if held is not None:
            self._queue(held, due)
            self._held = None
        log.sent.append((k, now, "duplicated" if tf.duplicate else "sent"))
        self._flush()

    def _await_command(self, log: SessionLog, k: int, deadline_ns: int, dead: bool, tf: Any
                       ) -> tuple[P.Command | None, int, P.Stop | None]:
        while True:
            self._flush()
            now = _now_ns()
            if now >= deadline_ns or self._stop.is_set():
                return None, -1, None
            wait = deadline_ns - now
            due = self._next_due_ns()
            if due is not None:
                wait = min(wait, max(0, due - now))
            data = self.transport.recv(wait / 1e9)
            if data is None or dead:
                continue
            recv_ns = _now_ns()
            try:
                head, msg = P.decode(data)
            except P.ProtocolError:
                log.counts["malformed"] += 1
                continue
            if head.session != log.session:
                log.counts["foreign_session"] += 1
                continue
            if head.type == P.PacketType.STOP:
                return None, -1, msg  # type: ignore[return-value]
            if head.type == P.PacketType.HELLO:
                # Its HELLO_ACK was lost: the same answer again (the session goes on, ticks do not restart).
                log.counts["repeated_hello"] += 1
                self.transport.send(self._ack)
                continue
            if head.type != P.PacketType.COMMAND:
                log.counts["stale_commands"] += 1
                continue
            if head.sequence == k and tf.drop_command:
                log.counts["dropped_commands"] += 1
                continue
            log.commands.append((recv_ns, head.timestamp_ns, head.sequence, msg))  # type: ignore[arg-type]
            # An ESTOP command (zero force) is obeyed whatever its sequence number: the host sends it
            # when it has lost track of the target's tick (watchdog), see PROTOCOL.md.
            if head.sequence == k or msg.flags & P.CommandFlag.ESTOP:  # type: ignore[union-attr]
                return msg, head.sequence, None  # type: ignore[return-value]
            log.counts["stale_commands"] += 1   # for a tick already past: too late to apply




def log_summary(log: SessionLog) -> dict[str, Any]:
    """A session log as JSON-ready data (times in ns of ``time.monotonic_ns``, comparable across processes).

    Parameters
    ----------
    log : SessionLog
        The session's log.

    Returns
    -------
    dict
        ``session``, ``experiment_id``, ``n_samples`` (samples measured),
        ``end_reason``, ``events``, ``counts``, ``spikes``, ``tick_ns``,
        ``sent``, ``commands`` (arrival ns, host timestamp ns, sequence,
        upper force [N]), ``applied`` and ``watchdog_tick``.
    """
    return {"session": log.session, "experiment_id": log.hello.experiment_id, "n_samples": len(log.samples),
            "end_reason": log.end_reason, "events": log.events, "counts": log.counts, "spikes": log.spikes,
            "tick_ns": log.tick_ns, "sent": log.sent,
            "commands": [(recv, host_ts, seq, c.upper_force_N) for recv, host_ts, seq, c in log.commands],
            "applied": log.applied, "watchdog_tick": log.watchdog_tick}
