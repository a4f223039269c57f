"""Recordings under faults: damaged files are refused naming the file and the fault; a full disk ends a
recording cleanly with counts equal to what is on disk; the series format reads back bit for bit."""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from qcar.sim import recording

COLS = ["road_displacement_m", "body_acceleration_m_s2"]
RATE = 1000.0


def _single(folder, n=50, rate=RATE, flush_every=10):
    t = np.arange(n) / rate
    sig = {COLS[0]: np.sin(t), COLS[1]: np.cos(t) * 0.003}
    with recording.Writer(folder, COLS, {"experiment": {"sample_rate_Hz": rate}}, flush_every=flush_every) as w:
        w.append(t, sig)
    return t, sig


def test_csv_holds_shortest_round_trip_floats_and_reads_back_exactly(tmp_path):
    t, sig = _single(tmp_path / "r")
    text = (tmp_path / "r" / "samples.csv").read_text()
    assert "0.0030000000000000001" not in text and "\n0.001," in text    # repr(0.001), not '%.17g'
    rec = recording.read(tmp_path / "r")
    np.testing.assert_array_equal(rec.time_s, t)
    for c in COLS:
        np.testing.assert_array_equal(rec.signals[c], sig[c])


def _rewrite_csv(folder, edit):
    p = folder / "samples.csv"
    p.write_text(edit(p.read_text()))


@pytest.mark.parametrize("edit, match", [
    (lambda s: "\n".join(s.split("\n")[:26]) + "\n", r"samples.csv: 25 rows, but meta.json \(status 'complete'\) counts 50"),
    (lambda s: s[:-4], r"samples.csv: the last row \(row 51\) is cut short"),
    (lambda s: s.replace("\n0.002,", "\nabc,", 1), r"samples.csv: row 4, column 'time_s': 'abc' is not a number"),
    (lambda s: s.replace("\n0.003,", "\n0.0015,", 1), r"column 'time_s' is not increasing at row 5"),
    (lambda s: "", r"samples.csv: empty file; expected the header row"),
])
def test_damaged_csv_is_refused_naming_the_file_and_the_fault(tmp_path, edit, match):
    _single(tmp_path / "r")
    _rewrite_csv(tmp_path / "r", edit)
    with pytest.raises(recording.RecordingError, match=match) as err:
        recording.read(tmp_path / "r")
    assert str(tmp_path / "r") in str(err.value) and "\n" not in str(err.value)


def test_time_at_another_rate_than_meta_is_refused(tmp_path):
    t = np.arange(20) / 500.0           # written at 500 Hz under a meta.json that says 1000 Hz
    with recording.Writer(tmp_path / "r", COLS[:1], {"experiment": {"sample_rate_Hz": 1000.0}}) as w:
        w.append(t, {COLS[0]: t})
    with pytest.raises(recording.RecordingError, match=r"steps by 0.002 s at row 3, but meta.json's sample_rate_Hz "
                                                       r"1000.0 gives 0.001 s"):
        recording.read(tmp_path / "r")


def test_corrupt_meta_json_is_refused_naming_it(tmp_path):
    _single(tmp_path / "r")
    (tmp_path / "r" / "meta.json").write_text('{"format": "qcar-recording/1", "status": ')
    with pytest.raises(recording.RecordingError, match=r"meta.json: not readable as JSON"):
        recording.read(tmp_path / "r")


def test_a_crashed_runs_unfinished_last_line_is_dropped_not_refused(tmp_path):
    w = recording.Writer(tmp_path / "r", COLS[:1], {"experiment": {"sample_rate_Hz": RATE}}, flush_every=10)
    w.append(np.arange(20) / RATE, {COLS[0]: np.ones(20)})
    os.close(w._fd)                     # the process "dies"; then a half row reaches the disk
    with open(tmp_path / "r" / "samples.csv", "a") as fh:
        fh.write("0.02,1.")
    rec = recording.read(tmp_path / "r")
    assert rec.meta["status"] == "running" and len(rec) == 20


def _full_after(monkeypatch, budget):
    """The disk fills after ``budget`` more bytes: that write lands in part, then fails with ENOSPC once.

    Later writes succeed, as they do once the writer has cut the partial block back (freeing its space).
    """
    real = recording._write_all
    left = {"n": budget, "failed": False}

    def write(fd, data):
        if not left["failed"] and len(data) > left["n"]:
            left["failed"] = True
            real(fd, bytes(data[:left["n"]]))
            left["n"] = 0
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        if not left["failed"]:
            left["n"] -= len(data)
        real(fd, data)
    monkeypatch.setattr(recording, "_write_all", write)
    return left


def test_full_disk_ends_a_single_run_recording_with_matching_counts(tmp_path, monkeypatch):
    w = recording.Writer(tmp_path / "r", COLS[:1], {"experiment": {"sample_rate_Hz": RATE}}, flush_every=10)
    t = np.arange(100) / RATE
    w.append(t[:40], {COLS[0]: t[:40]})
    left = _full_after(monkeypatch, 300)
    with pytest.raises(recording.RecordingError, match=r"samples.csv: disk full: \[Errno 28\] .*; \d+ samples kept "
                                                       r"\(recording marked aborted\)") as err:
        for a in range(40, 100, 10):
            w.append(t[a:a + 10], {COLS[0]: t[a:a + 10]})
    assert left["n"] == 0                              # the last block was written in part, then failed
    monkeypatch.undo()
    meta = json.loads((tmp_path / "r" / "meta.json").read_text())
    assert meta["status"] == "aborted" and meta["reason"].startswith("disk full")
    rec = recording.read(tmp_path / "r")               # the partial block was cut back: rows == meta's count
    n = len(rec)
    assert f"; {n} samples kept" in str(err.value) and meta["n_samples"] == n and 40 <= n < 100 and n % 10 == 0
    np.testing.assert_array_equal(rec.signals[COLS[0]], t[:n])
    assert not list((tmp_path / "r").glob("*.tmp"))
    w.close("aborted", "later", extra_field=1)         # the run's own close later adds fields, keeps the reason
    meta = json.loads((tmp_path / "r" / "meta.json").read_text())
    assert meta["reason"].startswith("disk full") and meta["extra_field"] == 1


def _runs(n_runs, n=300, seed=0):
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n_runs):
        q = 1e-6 * np.round(rng.normal(0, 0.005, n) / 1e-6)
        out.append(recording.Recording(np.arange(n) * (1 / RATE), {COLS[0]: q, COLS[1]: rng.normal(0, 0.02, n)},
                                       {"experiment": {"name": f"run{i}"}}))
    return out


def test_series_round_trip_is_bit_exact_and_stores_counts(tmp_path):
    runs = _runs(7)
    w = recording.SeriesWriter(tmp_path / "s", COLS, {"backend": {"backend": "x"}}, RATE, quantum={COLS[0]: 1e-6})
    w.add_runs(runs[:4])
    w.add_runs(runs[4:])
    w.close("complete")
    back = recording.read_runs(tmp_path / "s")
    assert [r.meta["experiment"]["name"] for r in back] == [f"run{i}" for i in range(7)]
    for a, b in zip(runs, back):
        np.testing.assert_array_equal(b.time_s, np.arange(300) * (1 / RATE))
        for c in COLS:
            np.testing.assert_array_equal(a.signals[c], b.signals[c])
    meta = json.loads((tmp_path / "s" / "meta.json").read_text())
    assert meta["chunks"][0]["columns"][COLS[0]] == {"encoding": "counts", "dtype": "<i4"}
    assert meta["chunks"][0]["columns"][COLS[1]]["encoding"] == "float64"
    assert [c["unit"] for c in meta["columns"]] == ["m", "m/s^2"]
    with pytest.raises(recording.RecordingError, match="a series of 7 runs; read it with recording.read_runs"):
        recording.read(tmp_path / "s")


def test_full_disk_ends_a_series_with_the_chunks_on_disk(tmp_path, monkeypatch):
    runs = _runs(6)
    w = recording.SeriesWriter(tmp_path / "s", COLS, {}, RATE, quantum={COLS[0]: 1e-6})
    w.add_runs(runs[:3])
    _full_after(monkeypatch, 100)
    with pytest.raises(recording.RecordingError, match=r"chunk-00001.npz: disk full: .*; 3 run\(s\) of 900 samples "
                                                       r"kept \(recording marked aborted\)"):
        w.add_runs(runs[3:])
    monkeypatch.undo()
    meta = json.loads((tmp_path / "s" / "meta.json").read_text())
    assert meta["status"] == "aborted" and meta["reason"].startswith("disk full")
    assert sorted(p.name for p in (tmp_path / "s").iterdir()) == ["chunk-00000.npz", "meta.json"]
    back = recording.read_runs(tmp_path / "s")
    assert len(back) == meta["n_runs"] == 3 and sum(map(len, back)) == meta["n_samples"]
    np.testing.assert_array_equal(back[2].signals[COLS[1]], runs[2].signals[COLS[1]])


def test_a_damaged_series_chunk_is_refused_naming_it(tmp_path):
    w = recording.SeriesWriter(tmp_path / "s", COLS, {}, RATE)
    w.add_runs(_runs(2))
    w.close()
    chunk = tmp_path / "s" / "chunk-00000.npz"
    chunk.write_bytes(chunk.read_bytes()[:200])
    with pytest.raises(recording.RecordingError, match=r"chunk-00000.npz: not a readable chunk of this recording"):
        recording.read_runs(tmp_path / "s")


def test_file_size_limit_in_a_subprocess_ends_the_recording_cleanly(tmp_path):
    # A real failing write (RLIMIT_FSIZE: EFBIG), not a patched one.
    code = textwrap.dedent(f"""
        import resource, numpy as np
        from qcar.sim import recording
        resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000))
        w = recording.Writer({str(tmp_path / 'r')!r}, ['road_displacement_m'],
                             {{'experiment': {{'sample_rate_Hz': 1000.0}}}}, flush_every=100)
        t = np.arange(5000) / 1000.0
        try:
            for a in range(0, 5000, 100):
                w.append(t[a:a + 100], {{'road_displacement_m': np.sin(t[a:a + 100])}})
        except recording.RecordingError as exc:
            print(exc)
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "file size limit reached" in out.stdout and "(recording marked aborted)" in out.stdout
    meta = json.loads((tmp_path / "r" / "meta.json").read_text())
    rec = recording.read(tmp_path / "r")
    assert meta["status"] == "aborted" and 0 < len(rec) == meta["n_samples"] < 5000
    assert not list((tmp_path / "r").glob("*.tmp"))


def test_full_disk_on_the_hardware_writer_keeps_the_backends_account(tmp_path, monkeypatch):
    from qcar.hardware.backend import _HardwareWriter

    w = _HardwareWriter(tmp_path / "hw", COLS[:1], {"experiment": {"sample_rate_Hz": RATE}}, flush_every=10,
                        describe=lambda: {"backend": "hardware", "shutdown": {"reason": "host abort"}})
    t = np.arange(100) / RATE
    w.append(t[:50], {COLS[0]: t[:50]})
    deadline = time.monotonic() + 60
    while w.n_samples < 50:                   # the writer thread has the first block on disk
        assert time.monotonic() < deadline
        time.sleep(0.001)
    _full_after(monkeypatch, 0)
    w.append(t[50:], {COLS[0]: t[50:]})
    w.close("complete")                       # the loop's close only remembers; finalize writes
    with pytest.raises(recording.RecordingError, match="disk full"):
        w.finalize()
    monkeypatch.undo()
    meta = json.loads((tmp_path / "hw" / "meta.json").read_text())
    rec = recording.read(tmp_path / "hw")
    assert meta["status"] == "aborted" and meta["reason"].startswith("disk full")
    assert meta["backend"]["shutdown"] == {"reason": "host abort"}       # the end-of-run account still lands
    assert len(rec) == meta["n_samples"] == 50 and not list((tmp_path / "hw").glob("*.tmp"))
