"""Damaged, emulated or unaccounted-for recordings in data/recordings are refused, naming the folder.

The recordings here are written by hand in the on-disk format of
:mod:`qcar.sim.recording` (``meta.json`` + ``samples.csv``), so each test
controls exactly what is damaged.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from qcar.repro import datasource
from qcar.sim import recording

RATE_HZ = 100.0
N = 50
COLUMNS = ["time_s", "road_displacement_m", "body_acceleration_m_s2"]
RIG = {"name": "lab rig", "emulated": False, "capabilities": ["accelerometer"], "protocol_version": "1.1"}


def _meta(**changes) -> dict:
    meta = {"format": recording.FORMAT, "status": "complete", "reason": None, "columns": COLUMNS, "n_samples": N,
            "backend": {"backend": "hardware"}, "target": dict(RIG),
            "experiment": {"name": "sine_sum_seed1", "sample_rate_Hz": RATE_HZ, "n_samples": N,
                           "inputs": {"kind": "sine_sum"}}}
    meta.update(changes)
    return meta


def _rows(n: int = N, rate_Hz: float = RATE_HZ) -> list[str]:
    k = np.arange(n)
    t = (k / rate_Hz).tolist()
    return [f"{ti!r},{0.001 * np.sin(ti).item()!r},{0.1 * np.cos(ti).item()!r}" for ti in t]


def write(folder: Path, meta: dict | None = None, rows: list[str] | None = None, text: str | None = None) -> Path:
    """A recording folder written by hand; ``text`` replaces samples.csv's content."""
    folder.mkdir(parents=True)
    (folder / "meta.json").write_text(json.dumps(_meta() if meta is None else meta), encoding="utf-8")
    body = ",".join(COLUMNS) + "\n" + "\n".join(_rows() if rows is None else rows) + "\n"
    (folder / "samples.csv").write_text(body if text is None else text, encoding="utf-8")
    return folder


def refused(root: Path, experiment: str = "sine_sum") -> str:
    with pytest.raises(recording.RecordingError) as info:
        datasource.measured(experiment, lambda: pytest.fail("a damaged lab folder must not fall back"), root=root)
    message = str(info.value)
    assert "\n" not in message
    return message


def test_a_good_hand_made_recording_is_used(tmp_path):
    write(tmp_path / "sine_sum" / "run1")
    got = datasource.measured("sine_sum", lambda: pytest.fail("must not simulate"), root=tmp_path)
    assert got.kind == "hardware" and len(got.recordings[0]) == N
    np.testing.assert_array_equal(got.recordings[0].time_s, np.arange(N) / RATE_HZ)


def test_a_truncated_samples_file_is_refused_against_meta_and_experiment(tmp_path):
    write(tmp_path / "sine_sum" / "run1", rows=_rows()[:23])
    msg = refused(tmp_path)
    assert msg == (f"{tmp_path}/sine_sum/run1: samples.csv has 23 complete row(s), meta.json's 'n_samples' says "
                   f"{N} and the experiment has {N}: the recording is truncated or damaged; repeat the run or move "
                   "it out")


def test_a_number_cut_short_in_the_last_row_is_refused(tmp_path):
    rows = _rows()
    rows[-1] = rows[-1][: rows[-1].index(",") + 3]          # the row ends inside its second field
    write(tmp_path / "sine_sum" / "run1", rows=rows)
    msg = refused(tmp_path)
    assert msg.startswith(f"{tmp_path}/sine_sum/run1: ")


def test_a_time_column_at_half_the_rate_is_refused(tmp_path):
    write(tmp_path / "sine_sum" / "run1", rows=_rows(rate_Hz=RATE_HZ / 2))
    msg = refused(tmp_path)
    assert msg == (f"{tmp_path}/sine_sum/run1: column 'time_s' is at 50 Hz (rows 2 to 3 of samples.csv step 0.02 s) "
                   "where the experiment's 100 Hz needs 0.01 s; repeat the run or move it out")


def test_a_non_monotonic_time_column_is_refused(tmp_path):
    rows = _rows()
    rows[10], rows[11] = rows[11], rows[10]
    write(tmp_path / "sine_sum" / "run1", rows=rows)
    msg = refused(tmp_path)
    assert msg == (f"{tmp_path}/sine_sum/run1: column 'time_s' is not increasing (rows 12 to 13 of samples.csv step "
                   "-0.01 s) where the experiment's 100 Hz needs 0.01 s; repeat the run or move it out")
    rows = _rows()
    rows[11] = rows[10]
    (tmp_path / "b").mkdir()
    write(tmp_path / "b" / "sine_sum" / "run1", rows=rows)
    assert "column 'time_s' is not increasing (rows 12 to 13 of samples.csv step 0 s)" in refused(tmp_path / "b")
    rows = _rows()
    rows[20] = rows[20].replace(rows[20].split(",")[0], "0.2004", 1)
    (tmp_path / "c").mkdir()
    write(tmp_path / "c" / "sine_sum" / "run1", rows=rows)
    assert "column 'time_s' is unevenly spaced (rows 21 to 22 of samples.csv step 0.0104 s)" in refused(tmp_path / "c")


@pytest.mark.parametrize("damage", ["corrupt meta", "text cell", "empty samples"])
def test_unreadable_files_are_refused_naming_the_folder(tmp_path, damage):
    folder = tmp_path / "sine_sum" / "run1"
    if damage == "text cell":
        rows = _rows()
        rows[5] = rows[5].replace(rows[5].split(",")[1], "abc")
        write(folder, rows=rows)
    elif damage == "empty samples":
        write(folder, text="")
    else:
        write(folder)
        (folder / "meta.json").write_text('{"format": "qcar-recording/1", "status": "compl', encoding="utf-8")
    assert refused(tmp_path).startswith(f"{tmp_path}/sine_sum/run1: ")


def test_a_folder_without_meta_is_an_error_not_skipped(tmp_path):
    write(tmp_path / "sine_sum" / "run1")
    lost = tmp_path / "sine_sum" / "run2"
    lost.mkdir()
    (lost / "samples.csv").write_text("time_s\n0.0\n", encoding="utf-8")
    assert refused(tmp_path) == (f"{lost}: not a recording (no meta.json; the folder holds ['samples.csv']); every "
                                 f"folder in {tmp_path}/sine_sum must be a recording: restore its meta.json or move "
                                 "it out")


def test_no_meta_anywhere_is_an_error_never_the_stand_in(tmp_path):
    (tmp_path / "sine_sum" / "run1").mkdir(parents=True)
    (tmp_path / "sine_sum" / "run1" / "samples.csv").write_text("time_s\n", encoding="utf-8")
    assert "run1: not a recording (no meta.json" in refused(tmp_path)
    (tmp_path / "sine_sum" / "run1" / "samples.csv").unlink()
    (tmp_path / "sine_sum" / "run1").rmdir()
    assert refused(tmp_path) == (f"{tmp_path}/sine_sum: no recording (no folder with meta.json) in it; remove the "
                                 "folder to use the MuJoCo stand-in, or add the rig's recordings")


def test_recordings_grouped_in_session_folders_are_found(tmp_path):
    write(tmp_path / "sine_sum" / "day1" / "a")
    write(tmp_path / "sine_sum" / "day2" / "b")
    got = datasource.hardware_recordings("sine_sum", root=tmp_path)
    assert [p.relative_to(tmp_path).as_posix() for p, _ in got] == ["sine_sum/day1/a", "sine_sum/day2/b"]


def test_an_emulator_run_is_refused_as_rig_data(tmp_path):
    write(tmp_path / "sine_sum" / "run1", meta=_meta(target=dict(RIG, name="qcar emulator", emulated=True)))
    assert refused(tmp_path) == (f"{tmp_path}/sine_sum/run1: recorded from an emulated target ('qcar emulator', "
                                 f"'target.emulated' is true); only runs on a physical rig belong in "
                                 f"{tmp_path}/sine_sum")


def test_a_recording_without_a_target_record_is_refused(tmp_path):
    meta = _meta()
    del meta["target"]
    write(tmp_path / "sine_sum" / "run1", meta=meta)
    assert refused(tmp_path) == (f"{tmp_path}/sine_sum/run1: meta.json has no 'target' record (recorded by an older "
                                 "host, so it cannot be told apart from an emulator run); re-record it on the rig, "
                                 f"or move it out of {tmp_path}/sine_sum")


def test_a_good_recording_next_to_a_damaged_one_does_not_hide_it(tmp_path):
    write(tmp_path / "sine_sum" / "a_good")
    write(tmp_path / "sine_sum" / "b_bad", rows=_rows()[:-1])
    assert "b_bad: samples.csv has 49 complete row(s)" in refused(tmp_path)


def test_refusing_changes_nothing_in_the_folder(tmp_path):
    folder = write(tmp_path / "sine_sum" / "run1", rows=_rows()[:10])
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    refused(tmp_path)
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before
