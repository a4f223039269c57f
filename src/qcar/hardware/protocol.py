"""The rig wire protocol, version 1 (document 1.1): one little-endian datagram per message.

The normative description, with byte tables and test vectors, is
``PROTOCOL.md`` next to this file; this module is its reference
implementation and the tests assert the two agree.

Every packet is ``header (24 bytes) | payload | CRC32 (4 bytes)``:

======  ====  =================  ==================================================
offset  size  field              meaning
======  ====  =================  ==================================================
0       4     magic              ``b"QCAR"``
4       1     version            :data:`VERSION` (1)
5       1     type               :class:`PacketType`
6       2     payload_length     bytes of payload (fixed per type)
8       4     session            chosen by the host in HELLO, echoed on every packet
12      4     sequence           sample index k for COMMAND/MEASUREMENT, else 0
16      8     timestamp_ns       sender's monotonic clock [ns] (target: sampling instant)
24      n     payload            per type, below
24+n    4     crc32              zlib/IEEE CRC-32 of bytes 0 .. 24+n-1
======  ====  =================  ==================================================

Examples
--------
>>> from qcar.hardware import protocol as p
>>> data = p.encode(p.Command(road_position_m=0.001, upper_force_N=2.5, flags=p.CommandFlag.ENABLE),
...                 session=7, sequence=3, timestamp_ns=1000)
>>> len(data), p.decode(data)[1].upper_force_N
(56, 2.5)
"""

from __future__ import annotations

import enum
import math
import struct
import zlib
from dataclasses import dataclass, fields
from typing import ClassVar, Union

__all__ = ["MAGIC", "VERSION", "DOCUMENT_VERSION", "HEADER", "CRC", "NAME_BYTES", "MAX_DATAGRAM", "SAMPLE_FIELDS", "MESSAGES",
           "TEST_VECTORS", "BAD_TEST_VECTORS", "CRC_CHECK", "TAIL_LIMIT_S", "max_session_ticks", "Message", "ProtocolError", "PacketType", "CommandFlag", "Status", "Valid", "Capability",
           "StopReason", "Hello", "HelloAck", "Command", "Measurement", "Stop", "Header", "packet_size", "encode",
           "decode"]

MAGIC = b"QCAR"
VERSION = 1
DOCUMENT_VERSION = "1.1"   # PROTOCOL.md's version of wire version 1
HEADER = struct.Struct("<4sBBHIIQ")
CRC = struct.Struct("<I")
NAME_BYTES = 32          # fixed-size UTF-8 text fields, NUL padded
MAX_DATAGRAM = 512       # every version-1 packet is smaller; receivers may reject larger
CRC_CHECK = (b"123456789", 0xCBF43926)   # the CRC-32 check value: a target's CRC routine must give this
TAIL_LIMIT_S = 5.0       # ticks after sample n-1 (ramp-out and STOP) are bounded by this much time


def max_session_ticks(n_samples: int, sample_rate_Hz: float) -> int:
    """The last tick a target runs in a session, plus one: ``n_samples + ceil(TAIL_LIMIT_S * fs)``.

    A target ends a session that reaches this tick (zero force, STOP with
    reason FAULT); the host's ramp-out and STOP fit well within it.

    Parameters
    ----------
    n_samples : int
        HELLO.n_samples (samples of the experiment proper).
    sample_rate_Hz : float
        HELLO.sample_rate_Hz [Hz].

    Returns
    -------
    int
        The number of ticks 0 .. N-1 the session may run.

    Raises
    ------
    ValueError
        ``sample_rate_Hz`` is not a finite number > 0 or ``n_samples`` is negative.
    """
    if not (isinstance(sample_rate_Hz, (int, float)) and math.isfinite(sample_rate_Hz) and sample_rate_Hz > 0):
        raise ValueError(f"sample_rate_Hz: expected a finite number > 0, got {sample_rate_Hz!r}")
    if n_samples < 0:
        raise ValueError(f"n_samples: expected an integer >= 0, got {n_samples!r}")
    return int(n_samples) + int(math.ceil(TAIL_LIMIT_S * sample_rate_Hz))


class ProtocolError(ValueError):
    """A datagram is not a valid version-1 packet; ``field`` names what is wrong.

    Parameters
    ----------
    field : str
        The header or payload field that failed its check (``"crc32"``,
        ``"length"``, a payload field name, ...); kept as :attr:`field`.
    message : str
        What is wrong with it; the exception text is ``"<field>: <message>"``.
    """

    def __init__(self, field: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field = field


class PacketType(enum.IntEnum):
    """The header's ``type`` byte: which message the payload holds."""

    HELLO = 1
    HELLO_ACK = 2
    COMMAND = 3
    MEASUREMENT = 4
    STOP = 5


class CommandFlag(enum.IntFlag):
    """COMMAND.flags bits."""

    ENABLE = 1 << 0        # drives enabled; without it the target applies zero force and holds the road
    RAMP = 1 << 1          # informational: this command is part of a ramp-in/ramp-out
    ESTOP = 1 << 2         # emergency stop requested by the host: zero force at once, then wait for STOP
    ROAD_FORCE = 1 << 3    # the road motor is force-controlled (road_force_N), not position-controlled


class Status(enum.IntFlag):
    """MEASUREMENT.status bits (target state at the sampling instant)."""

    DRIVE_FAULT = 1 << 0
    LIMIT_SWITCH = 1 << 1
    ESTOP = 1 << 2             # the target's own emergency stop (button) is pressed
    WATCHDOG_TRIPPED = 1 << 3  # no valid command within the target watchdog time: force is zero
    COMMAND_LATE = 1 << 4      # command k-1 did not arrive before t_k: the previous one was held
    FORCE_CLAMPED = 1 << 5     # the target clamped command k-1 to its own force limit

    @classmethod
    def faults(cls) -> "Status":
        """Bits after which the host must stop the run.

        Returns
        -------
        Status
            ``DRIVE_FAULT | LIMIT_SWITCH | ESTOP | WATCHDOG_TRIPPED`` (status bits 0-3).
        """
        return cls.DRIVE_FAULT | cls.LIMIT_SWITCH | cls.ESTOP | cls.WATCHDOG_TRIPPED


class Valid(enum.IntFlag):
    """MEASUREMENT.valid bits: which optional fields hold data (others are sent as 0.0)."""

    BODY_POSITION = 1 << 0       # x_s fields are measured
    UNSPRUNG_POSITION = 1 << 1   # x_u fields are measured
    PREV = 1 << 2                # sample group k-1 is present (k >= 1)
    PREV2 = 1 << 3               # sample group k-2 is present (k >= 2)


class Capability(enum.IntFlag):
    """HELLO_ACK.capabilities bits."""

    POST_COMMAND_SAMPLE = 1 << 0   # sample groups are taken right after the command took effect
    BODY_POSITION = 1 << 1
    UNSPRUNG_POSITION = 1 << 2
    ROAD_FORCE = 1 << 3            # the road motor accepts force commands
    EMULATED = 1 << 4              # no physical rig: an emulator or a test plant (a lab's real target clears it)


class StopReason(enum.IntEnum):
    """STOP.reason codes (also HELLO_ACK.status when a session is refused)."""

    COMPLETE = 0
    HOST_ABORT = 1
    EMERGENCY_STOP = 2
    WATCHDOG = 3
    FAULT = 4
    REFUSED = 5

    @classmethod
    def of(cls, code: int) -> "StopReason":
        """The reason for a received code; an unknown code is FAULT (PROTOCOL.md, STOP).

        Parameters
        ----------
        code : int
            STOP.reason as received.

        Returns
        -------
        StopReason
            The code's reason, or :attr:`FAULT` for a code this version does not define.
        """
        try:
            return cls(code)
        except ValueError:
            return cls.FAULT


def _text(value: str, field: str) -> bytes:
    raw = value.encode("utf-8")
    if len(raw) > NAME_BYTES:
        raise ProtocolError(field, f"at most {NAME_BYTES} UTF-8 bytes, got {len(raw)}")
    return raw.ljust(NAME_BYTES, b"\0")


def _untext(raw: bytes, field: str) -> str:
    try:
        return raw.rstrip(b"\0").decode("utf-8")
    except UnicodeDecodeError:
        raise ProtocolError(field, "not valid UTF-8") from None


@dataclass(frozen=True)
class _Message:
    """Base of the payload classes: a struct format and field order per type."""

    TYPE: ClassVar[PacketType]
    FORMAT: ClassVar[struct.Struct]
    TEXT: ClassVar[tuple[str, ...]] = ()

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """Field names in wire order (cached: this runs twice per sample).

        Returns
        -------
        tuple of str
            The dataclass field names, in the order of :attr:`FORMAT`.
        """
        cached = cls.__dict__.get("_names")
        if cached is None:
            cached = tuple(f.name for f in fields(cls))
            setattr(cls, "_names", cached)
        return cached

    def pack(self) -> bytes:
        """The payload bytes of this message (no header, no CRC).

        Returns
        -------
        bytes
            ``FORMAT.size`` bytes, text fields NUL-padded to :data:`NAME_BYTES`.

        Raises
        ------
        ProtocolError
            A real field is not finite, a text field is longer than
            :data:`NAME_BYTES` UTF-8 bytes, or a field does not fit its
            wire type.
        """
        values = []
        for name in self.names():
            v = getattr(self, name)
            if name in self.TEXT:
                v = _text(v, name)
            elif isinstance(v, float) and not math.isfinite(v):
                raise ProtocolError(name, f"must be finite, got {v!r}")
            values.append(v)
        try:
            return self.FORMAT.pack(*values)
        except struct.error as exc:
            raise ProtocolError(self.TYPE.name, f"cannot pack ({exc})") from None

    @classmethod
    def unpack(cls, payload: bytes) -> "_Message":
        """The message held by ``payload``.

        Parameters
        ----------
        payload : bytes
            Exactly ``FORMAT.size`` bytes (the caller checks the length).

        Returns
        -------
        _Message
            An instance of ``cls``.

        Raises
        ------
        ProtocolError
            A real field is not finite, or a text field is not valid UTF-8.
        """
        raw = cls.FORMAT.unpack(payload)
        if not cls.TEXT and all(map(math.isfinite, raw)):   # the per-sample fast path
            return cls(*raw)
        values = dict(zip(cls.names(), raw))
        for name, v in values.items():
            if name in cls.TEXT:
                values[name] = _untext(v, name)
            elif isinstance(v, float) and not math.isfinite(v):
                raise ProtocolError(name, f"must be finite, got {v!r}")
        return cls(**values)


@dataclass(frozen=True)
class Hello(_Message):
    """Host → target: start a session (the session id is in the header).

    Parameters
    ----------
    sample_rate_Hz : float
        The tick rate the host expects [Hz].
    n_samples : int
        Samples of the experiment proper (ramp-out commands may follow).
    seed : int
        Seed of simulated sensor noise (emulators only; a rig ignores it).
    host_watchdog_s : float
        Informational: the host stops after this long without a measurement [s].
    upper_force_limit_N : float
        The host's effective force limit [N]; the target clamps to the smaller
        of this and its own.
    flags : int
        :attr:`CommandFlag.ROAD_FORCE` if the road motor will be force-commanded, else 0.
    experiment_id : str
        The experiment's name, at most :data:`NAME_BYTES` UTF-8 bytes.
    """

    TYPE = PacketType.HELLO
    FORMAT = struct.Struct("<dIQddI32s")
    TEXT = ("experiment_id",)
    sample_rate_Hz: float = 1000.0
    n_samples: int = 0              # samples of the experiment proper (ramp-out commands may follow)
    seed: int = 0                   # seed of simulated sensor noise (emulators only; a rig ignores it)
    host_watchdog_s: float = 0.05   # informational: the host stops after this long without a measurement
    upper_force_limit_N: float = 0.0  # the host's effective limit; the target clamps to min(own, this)
    flags: int = 0                  # CommandFlag.ROAD_FORCE if the road motor will be force-commanded
    experiment_id: str = ""


@dataclass(frozen=True)
class HelloAck(_Message):
    """Target → host: accept (status 0) or refuse a session, and state the target's limits.

    Parameters
    ----------
    status : int
        0 accepted, else a :class:`StopReason` code (``REFUSED``; a STOP with
        the reason text follows).
    capabilities : int
        :class:`Capability` bits.
    sample_rate_Hz : float
        The tick rate the target will run [Hz] (must equal HELLO's).
    upper_force_limit_N : float
        The target's own force clamp [N].
    upper_stroke_m : float
        The target's stroke limit of x_s - x_u [m] (informational).
    road_stroke_m : float
        The road motor's travel limit [m] (informational; 0 if the target has none to state).
    target_watchdog_s : float
        The target's command watchdog [s].
    target_name : str
        The target's name, at most :data:`NAME_BYTES` UTF-8 bytes.
    """

    TYPE = PacketType.HELLO_ACK
    FORMAT = struct.Struct("<IIddddd32s")
    TEXT = ("target_name",)
    status: int = 0                 # 0 accepted, else a StopReason (REFUSED) code
    capabilities: int = 0
    sample_rate_Hz: float = 1000.0
    upper_force_limit_N: float = 0.0
    upper_stroke_m: float = 0.0
    road_stroke_m: float = 0.0
    target_watchdog_s: float = 0.0
    target_name: str = ""


@dataclass(frozen=True)
class Command(_Message):
    """Host → target, once per sample k (sequence = k): hold these over [t_k, t_{k+1}).

    Parameters
    ----------
    road_position_m : float
        Road-motor position set-point x_r [m] (deviation from rest).
    road_force_N : float
        Road-motor force [N], used only with :attr:`CommandFlag.ROAD_FORCE`.
    upper_force_N : float
        Upper-motor force [N]; positive pushes the body up and the unsprung mass down.
    flags : int
        :class:`CommandFlag` bits (without ``ENABLE`` the target applies zero
        force and holds the road).
    """

    TYPE = PacketType.COMMAND
    FORMAT = struct.Struct("<dddI")
    road_position_m: float = 0.0
    road_force_N: float = 0.0
    upper_force_N: float = 0.0
    flags: int = 0


SAMPLE_FIELDS = ("road_position_m", "deflection_m", "body_acceleration_m_s2", "applied_force_N",
                 "body_position_m", "unsprung_position_m")
_GROUP_NAMES = {g: tuple(f"{g}_{name}" for name in SAMPLE_FIELDS) for g in ("prev", "prev2")}


@dataclass(frozen=True)
class Measurement(_Message):
    """Target → host at every tick k (sequence = k).

    ``tick_*``: the position sensors at t_k, before command k is applied (the
    host's feedback).  ``prev_*``: sample k-1 as the recording holds it,
    sampled right after command k-1 took effect (``Capability.POST_COMMAND_SAMPLE``),
    with the force applied over [t_{k-1}, t_k).  ``prev2_*``: sample k-2 again,
    so one lost packet loses no recorded sample.

    Parameters
    ----------
    tick_road_position_m, tick_deflection_m : float
        Road position and upper-motor encoder deflection x_s - x_u at t_k [m];
        the deflection is the host's feedback for command k.
    tick_body_position_m, tick_unsprung_position_m : float
        x_s and x_u at t_k [m] (0 if not measured, see ``valid``).
    prev_road_position_m, prev_deflection_m : float
        Sample group k-1: road position and deflection [m].
    prev_body_acceleration_m_s2 : float
        Sample group k-1: body acceleration [m/s²], gravity removed (0 at rest).
    prev_applied_force_N : float
        Sample group k-1: the upper-motor force held over [t_{k-1}, t_k) [N].
    prev_body_position_m, prev_unsprung_position_m : float
        Sample group k-1: x_s and x_u [m].
    prev2_road_position_m, prev2_deflection_m : float
        Sample group k-2: road position and deflection [m].
    prev2_body_acceleration_m_s2 : float
        Sample group k-2: body acceleration [m/s²], gravity removed.
    prev2_applied_force_N : float
        Sample group k-2: the upper-motor force held over [t_{k-2}, t_{k-1}) [N].
    prev2_body_position_m, prev2_unsprung_position_m : float
        Sample group k-2: x_s and x_u [m].
    status : int
        :class:`Status` bits (target state at the sampling instant).
    valid : int
        :class:`Valid` bits: which optional fields and sample groups hold data.
    """

    TYPE = PacketType.MEASUREMENT
    FORMAT = struct.Struct("<4d6d6dII")
    tick_road_position_m: float = 0.0
    tick_deflection_m: float = 0.0
    tick_body_position_m: float = 0.0
    tick_unsprung_position_m: float = 0.0
    prev_road_position_m: float = 0.0
    prev_deflection_m: float = 0.0
    prev_body_acceleration_m_s2: float = 0.0
    prev_applied_force_N: float = 0.0
    prev_body_position_m: float = 0.0
    prev_unsprung_position_m: float = 0.0
    prev2_road_position_m: float = 0.0
    prev2_deflection_m: float = 0.0
    prev2_body_acceleration_m_s2: float = 0.0
    prev2_applied_force_N: float = 0.0
    prev2_body_position_m: float = 0.0
    prev2_unsprung_position_m: float = 0.0
    status: int = 0
    valid: int = 0

    def group(self, which: str) -> tuple[float, ...]:
        """The six sample-group values ``which`` ("prev" or "prev2") in :data:`SAMPLE_FIELDS` order.

        Parameters
        ----------
        which : str
            ``"prev"`` (sample k-1) or ``"prev2"`` (sample k-2).

        Returns
        -------
        tuple of float
            Road position [m], deflection [m], body acceleration [m/s²],
            applied force [N], body position [m], unsprung position [m].
        """
        return tuple(getattr(self, name) for name in _GROUP_NAMES[which])


@dataclass(frozen=True)
class Stop(_Message):
    """Either direction: end the session (the target ramps nothing: it zeroes force and answers STOP).

    Parameters
    ----------
    reason : int
        A :class:`StopReason` code.
    text : str
        Short human-readable reason, at most :data:`NAME_BYTES` UTF-8 bytes.
    """

    TYPE = PacketType.STOP
    FORMAT = struct.Struct("<I32s")
    TEXT = ("text",)
    reason: int = 0
    text: str = ""


Message = Union[Hello, HelloAck, Command, Measurement, Stop]
MESSAGES: dict[PacketType, type] = {m.TYPE: m for m in (Hello, HelloAck, Command, Measurement, Stop)}


@dataclass(frozen=True)
class Header:
    """The decoded header fields of a packet (magic, version and length are checked, not kept).

    Parameters
    ----------
    type : PacketType
        Which message the payload holds.
    session : int
        Session id chosen by the host in HELLO.
    sequence : int
        Sample index k for COMMAND and MEASUREMENT, else 0.
    timestamp_ns : int
        Sender's monotonic clock [ns] (a MEASUREMENT's: the sampling instant,
        counted from HELLO_ACK).
    """

    type: PacketType
    session: int
    sequence: int
    timestamp_ns: int


def packet_size(kind: PacketType) -> int:
    """The size of a whole datagram of type ``kind``.

    Parameters
    ----------
    kind : PacketType
        The packet type.

    Returns
    -------
    int
        Header + payload + CRC [bytes] (e.g. 56 for a COMMAND).
    """
    return HEADER.size + MESSAGES[kind].FORMAT.size + CRC.size


def encode(msg: Message, *, session: int, sequence: int, timestamp_ns: int) -> bytes:
    """One datagram for ``msg``: header, payload and CRC-32.

    Parameters
    ----------
    msg : Message
        The payload.
    session : int
        Session id, in [0, 2**32).
    sequence : int
        Sample index k (COMMAND, MEASUREMENT) or 0, in [0, 2**32).
    timestamp_ns : int
        Sender's monotonic clock [ns], in [0, 2**64).

    Returns
    -------
    bytes
        The datagram, :func:`packet_size` bytes.

    Raises
    ------
    ProtocolError
        A header field is not an integer in its range, or (from
        ``msg.pack``) a payload field is non-finite or oversized.
    """
    payload = msg.pack()
    for name, v, bits in (("session", session, 32), ("sequence", sequence, 32), ("timestamp_ns", timestamp_ns, 64)):
        if not isinstance(v, int) or not 0 <= v < 2 ** bits:
            raise ProtocolError(name, f"must be an integer in [0, 2**{bits}), got {v!r}")
    head = HEADER.pack(MAGIC, VERSION, int(msg.TYPE), len(payload), session, sequence, timestamp_ns)
    body = head + payload
    return body + CRC.pack(zlib.crc32(body))


def decode(data: bytes) -> tuple[Header, Message]:
    """Parse one datagram; every check names the field it failed on (see :class:`ProtocolError`).

    Parameters
    ----------
    data : bytes
        One received datagram.

    Returns
    -------
    tuple of (Header, Message)
        The header fields and the payload message.

    Raises
    ------
    ProtocolError
        The length, magic, version, type, payload_length or crc32 check
        fails, a real field is not finite or a text field is not UTF-8.
    """
    if len(data) < HEADER.size + CRC.size:
        raise ProtocolError("length", f"{len(data)} bytes is shorter than header + CRC ({HEADER.size + CRC.size})")
    if len(data) > MAX_DATAGRAM:
        raise ProtocolError("length", f"{len(data)} bytes exceeds the {MAX_DATAGRAM}-byte maximum")
    magic, version, kind, n, session, seq, ts = HEADER.unpack_from(data)
    if magic != MAGIC:
        raise ProtocolError("magic", f"expected {MAGIC!r}, got {magic!r}")
    if version != VERSION:
        raise ProtocolError("version", f"this host speaks version {VERSION}, got {version}")
    try:
        kind = PacketType(kind)
    except ValueError:
        raise ProtocolError("type", f"unknown packet type {kind}; expected one of {[int(t) for t in PacketType]}") from None
    cls = MESSAGES[kind]
    if n != cls.FORMAT.size:
        raise ProtocolError("payload_length", f"{kind.name} payload is {cls.FORMAT.size} bytes, header says {n}")
    if len(data) != HEADER.size + n + CRC.size:
        raise ProtocolError("length", f"{kind.name} packet is {HEADER.size + n + CRC.size} bytes, got {len(data)}")
    (crc,) = CRC.unpack_from(data, HEADER.size + n)
    if crc != zlib.crc32(data[:HEADER.size + n]):
        raise ProtocolError("crc32", f"checksum 0x{crc:08x} does not match the packet (0x{zlib.crc32(data[:HEADER.size + n]):08x})")
    msg = cls.unpack(data[HEADER.size:HEADER.size + n])
    return Header(kind, session, seq, ts), msg


# Example packets whose bytes PROTOCOL.md lists as test vectors (asserted by the tests).
TEST_VECTORS: dict[str, tuple[Message, dict[str, int]]] = {
    "hello": (Hello(sample_rate_Hz=1000.0, n_samples=9000, seed=20150, host_watchdog_s=0.05,
                    upper_force_limit_N=109.6, flags=0, experiment_id="sine_test_w3_r1"),
              {"session": 0x2A, "sequence": 0, "timestamp_ns": 0}),
    "hello_ack": (HelloAck(status=0, capabilities=int(Capability.POST_COMMAND_SAMPLE | Capability.BODY_POSITION
                                                       | Capability.UNSPRUNG_POSITION),
                           sample_rate_Hz=1000.0, upper_force_limit_N=137.0, upper_stroke_m=0.05, road_stroke_m=0.05,
                           target_watchdog_s=0.05, target_name="qcar-emulator"),
                  {"session": 0x2A, "sequence": 0, "timestamp_ns": 0}),
    "command": (Command(road_position_m=0.001, road_force_N=0.0, upper_force_N=-2.5, flags=int(CommandFlag.ENABLE)),
                {"session": 0x2A, "sequence": 3, "timestamp_ns": 3_000_123}),
    "measurement": (Measurement(tick_road_position_m=0.001, tick_deflection_m=-0.25e-3, tick_body_position_m=0.5e-3,
                                tick_unsprung_position_m=0.75e-3,
                                prev_road_position_m=0.001, prev_deflection_m=-0.25e-3,
                                prev_body_acceleration_m_s2=0.125, prev_applied_force_N=-2.5,
                                prev_body_position_m=0.5e-3, prev_unsprung_position_m=0.75e-3,
                                status=0,
                                valid=int(Valid.BODY_POSITION | Valid.UNSPRUNG_POSITION | Valid.PREV)),
                    {"session": 0x2A, "sequence": 1, "timestamp_ns": 1_000_000}),
    # Command 4 missed t_5: sample 4 holds command 3's force (-1.5 N, as sample 3) and MEASUREMENT 5 says so.
    "measurement_late": (Measurement(tick_road_position_m=0.002, tick_deflection_m=-0.5e-3, tick_body_position_m=1.0e-3,
                                     tick_unsprung_position_m=1.5e-3,
                                     prev_road_position_m=0.002, prev_deflection_m=-0.5e-3,
                                     prev_body_acceleration_m_s2=-0.25, prev_applied_force_N=-1.5,
                                     prev_body_position_m=1.0e-3, prev_unsprung_position_m=1.5e-3,
                                     prev2_road_position_m=0.00175, prev2_deflection_m=-0.375e-3,
                                     prev2_body_acceleration_m_s2=0.5, prev2_applied_force_N=-1.5,
                                     prev2_body_position_m=0.75e-3, prev2_unsprung_position_m=1.125e-3,
                                     status=int(Status.COMMAND_LATE),
                                     valid=int(Valid.BODY_POSITION | Valid.UNSPRUNG_POSITION | Valid.PREV | Valid.PREV2)),
                         {"session": 0x2A, "sequence": 5, "timestamp_ns": 5_000_000}),
    "hello_ack_refused": (HelloAck(status=int(StopReason.REFUSED), capabilities=0, sample_rate_Hz=1.0e6,
                                   upper_force_limit_N=0.0, upper_stroke_m=0.0, road_stroke_m=0.0,
                                   target_watchdog_s=0.05, target_name="qcar-target"),
                          {"session": 0x2A, "sequence": 0, "timestamp_ns": 0}),
    "stop_refused": (Stop(reason=int(StopReason.REFUSED), text="sample rate not supported"),
                     {"session": 0x2A, "sequence": 0, "timestamp_ns": 0}),
    # The host's watchdog: zero force with ESTOP, for the tick after the last one it saw (11).
    "command_estop": (Command(road_position_m=0.001, road_force_N=0.0, upper_force_N=0.0, flags=int(CommandFlag.ESTOP)),
                      {"session": 0x2A, "sequence": 12, "timestamp_ns": 12_250_000}),
    "stop_watchdog": (Stop(reason=int(StopReason.WATCHDOG), text="target watchdog"),
                      {"session": 0x2A, "sequence": 0, "timestamp_ns": 0}),
    "stop": (Stop(reason=int(StopReason.COMPLETE), text="done"), {"session": 0x2A, "sequence": 0, "timestamp_ns": 0}),
}


def _bad_crc_command() -> bytes:
    good = bytearray(encode(TEST_VECTORS["command"][0], **TEST_VECTORS["command"][1]))
    good[47] ^= 0x80   # the sign bit of upper_force_N flips (-2.5 N becomes 2.5 N); the CRC is left as it was
    return bytes(good)


# Datagrams a receiver must drop, each with the field :func:`decode` names (PROTOCOL.md lists their bytes).
BAD_TEST_VECTORS: dict[str, tuple[bytes, str]] = {
    "command_bad_crc": (_bad_crc_command(), "crc32"),
}
