"""The rig wire protocol: exact round trips, the documented test vectors, and every malformed field named."""

from __future__ import annotations

import re
import struct
import zlib
from pathlib import Path

import pytest

from qcar.hardware import protocol as P

PROTOCOL_MD = Path(P.__file__).with_name("PROTOCOL.md")


def _vectors_in_doc(kind: str = "test-vector") -> dict[str, bytes]:
    text = PROTOCOL_MD.read_text(encoding="utf-8")
    blocks = re.findall(rf"<!-- {kind}: (\w+) -->\s*```text\n(.*?)```", text, flags=re.S)
    return {name: bytes.fromhex("".join(body.split())) for name, body in blocks}


def test_the_document_lists_every_test_vector_and_each_equals_the_encoder():
    doc = _vectors_in_doc()
    assert len(doc) == len(re.findall("<!-- test-vector:", PROTOCOL_MD.read_text(encoding="utf-8")))
    assert sorted(doc) == sorted(P.TEST_VECTORS)
    for name, (msg, head) in P.TEST_VECTORS.items():
        assert P.encode(msg, **head) == doc[name], name
        h, back = P.decode(doc[name])
        assert back == msg and (h.session, h.sequence, h.timestamp_ns) == (head["session"], head["sequence"],
                                                                            head["timestamp_ns"])


def test_documented_packet_sizes():
    sizes = {t: P.packet_size(t) for t in P.PacketType}
    assert sizes == {P.PacketType.HELLO: 100, P.PacketType.HELLO_ACK: 108, P.PacketType.COMMAND: 56,
                     P.PacketType.MEASUREMENT: 164, P.PacketType.STOP: 64}
    assert "HELLO 100, HELLO_ACK 108, COMMAND 56, MEASUREMENT 164, STOP 64" in PROTOCOL_MD.read_text()


def test_float64_travels_bit_exact(rng):
    values = rng.normal(size=16) * 10.0 ** rng.integers(-12, 6, size=16)
    names = [f"{g}_{f}" for g in ("prev", "prev2") for f in P.SAMPLE_FIELDS]
    m = P.Measurement(tick_road_position_m=5e-324, tick_deflection_m=-0.0, tick_body_position_m=1.7976931348623157e308,
                      tick_unsprung_position_m=float(values[0]), **dict(zip(names, map(float, values[4:]))),
                      status=int(P.Status.COMMAND_LATE), valid=0xF)
    _, back = P.decode(P.encode(m, session=1, sequence=2**32 - 1, timestamp_ns=2**64 - 1))
    assert back == m and struct.pack("<d", back.tick_deflection_m) == struct.pack("<d", -0.0)


def _refresh_crc(data: bytes) -> bytes:
    body = data[:-4]
    return body + struct.pack("<I", zlib.crc32(body))


GOOD = P.encode(*P.TEST_VECTORS["command"][:1], **P.TEST_VECTORS["command"][1])


@pytest.mark.parametrize("mutate,field", [
    (lambda d: d[:20], "length"),
    (lambda d: d + b"\0", "length"),
    (lambda d: d + b"\0" * 600, "length"),
    (lambda d: _refresh_crc(b"QCAX" + d[4:]), "magic"),
    (lambda d: _refresh_crc(d[:4] + bytes([2]) + d[5:]), "version"),
    (lambda d: _refresh_crc(d[:5] + bytes([9]) + d[6:]), "type"),
    (lambda d: _refresh_crc(d[:6] + struct.pack("<H", 20) + d[8:]), "payload_length"),
    (lambda d: d[:30] + bytes([d[30] ^ 1]) + d[31:], "crc32"),
    (lambda d: d[:-1] + bytes([d[-1] ^ 0x80]), "crc32"),
    (lambda d: _refresh_crc(d[:40] + struct.pack("<d", float("nan")) + d[48:]), "upper_force_N"),
    (lambda d: _refresh_crc(d[:24] + struct.pack("<d", float("inf")) + d[32:]), "road_position_m"),
])
def test_malformed_packets_name_the_field(mutate, field):
    with pytest.raises(P.ProtocolError) as info:
        P.decode(mutate(GOOD))
    assert info.value.field == field and str(info.value).startswith(field)


def test_bad_text_and_non_finite_values_are_refused_when_encoding_and_decoding():
    stop = bytearray(P.encode(P.Stop(text="ok"), session=1, sequence=0, timestamp_ns=0))
    stop[28:30] = b"\xff\xfe"                      # invalid UTF-8 inside the text field
    with pytest.raises(P.ProtocolError, match="^text"):
        P.decode(_refresh_crc(bytes(stop)))
    with pytest.raises(P.ProtocolError, match="^upper_force_N: must be finite"):
        P.encode(P.Command(upper_force_N=float("nan")), session=1, sequence=0, timestamp_ns=0)
    with pytest.raises(P.ProtocolError, match="^experiment_id"):
        P.encode(P.Hello(experiment_id="x" * 33), session=1, sequence=0, timestamp_ns=0)
    with pytest.raises(P.ProtocolError, match="^sequence"):
        P.encode(P.Command(), session=1, sequence=-1, timestamp_ns=0)


def test_fault_status_bits_are_the_documented_four():
    assert P.Status.faults() == P.Status.DRIVE_FAULT | P.Status.LIMIT_SWITCH | P.Status.ESTOP | P.Status.WATCHDOG_TRIPPED
    assert not P.Status.faults() & (P.Status.COMMAND_LATE | P.Status.FORCE_CLAMPED)


def test_the_documents_bad_datagrams_are_refused_naming_the_documented_field():
    doc = _vectors_in_doc("bad-vector")
    assert sorted(doc) == sorted(P.BAD_TEST_VECTORS)
    text = PROTOCOL_MD.read_text(encoding="utf-8")
    for name, (data, field) in P.BAD_TEST_VECTORS.items():
        assert doc[name] == data, name
        assert f"<!-- bad-vector: {name} -->" in text and f"`{field}`" in text
        with pytest.raises(P.ProtocolError) as info:
            P.decode(data)
        assert info.value.field == field
    # The bad CRC vector is the command vector with one payload bit flipped and its CRC kept.
    good = P.encode(*P.TEST_VECTORS["command"][:1], **P.TEST_VECTORS["command"][1])
    bad = P.BAD_TEST_VECTORS["command_bad_crc"][0]
    assert len(bad) == len(good) and sum(bin(a ^ b).count("1") for a, b in zip(good, bad)) == 1
    assert bad[-4:] == good[-4:]


def test_the_documented_crc_check_value():
    data, check = P.CRC_CHECK
    assert (data, check) == (b"123456789", 0xCBF43926) and zlib.crc32(data) == check
    assert "0xCBF43926" in PROTOCOL_MD.read_text(encoding="utf-8")


def test_the_documented_vectors_tell_a_consistent_story():
    """The examples obey the document's own rules (a held command repeats its force; ESTOP carries zero force)."""
    m, head = P.TEST_VECTORS["measurement"]
    assert not m.status & P.Status.COMMAND_LATE and m.valid & P.Valid.PREV and not m.valid & P.Valid.PREV2
    late, head = P.TEST_VECTORS["measurement_late"]
    assert late.status & P.Status.COMMAND_LATE and late.valid & P.Valid.PREV2
    assert late.prev_applied_force_N == late.prev2_applied_force_N   # command 4 never took effect: 3's was held
    estop, head = P.TEST_VECTORS["command_estop"]
    assert estop.flags == P.CommandFlag.ESTOP and estop.upper_force_N == 0.0
    refused, _ = P.TEST_VECTORS["hello_ack_refused"]
    assert refused.status == P.StopReason.REFUSED
    assert P.TEST_VECTORS["stop_refused"][0].reason == P.StopReason.REFUSED
    assert P.TEST_VECTORS["stop_watchdog"][0].reason == P.StopReason.WATCHDOG


def test_session_bound():
    assert P.max_session_ticks(9000, 1000.0) == 9000 + 5000
    assert P.max_session_ticks(0, 200.0) == 1000
    with pytest.raises(ValueError, match="^sample_rate_Hz"):
        P.max_session_ticks(10, 0.0)
