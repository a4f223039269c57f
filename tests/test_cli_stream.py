"""Simulated runs from the command line lose nothing: Ctrl-C, SIGTERM and a diverging loop keep every finished
run in the recording (status aborted, the reason recorded), print one line and no traceback; a bad --out is
refused before anything is simulated."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from qcar import cli
from qcar.sim import recording, runner

ROOT = Path(__file__).resolve().parents[1]


def _outcome(err: str) -> list[str]:
    """stderr without the dry run's prediction and warnings, which precede every simulated run."""
    return [ln for ln in err.strip().splitlines()
            if not ln.startswith(("dry run on the linear model", "qcar: warning:"))]


def _env():
    return dict(os.environ, PYTHONPATH=str(ROOT / "src"), QCAR_ROOT=str(ROOT))


def _start_sine_test(out):
    return subprocess.Popen([sys.executable, "-m", "qcar", "run", "sine_test", "--backend", "linear", "--out", str(out),
                             "--no-progress"], env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for_first_chunk(proc, folder, timeout_s=300.0):
    t0 = time.monotonic()
    while not (folder / "chunk-00000.npz").exists():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < timeout_s, "no chunk written"
        time.sleep(0.01)


@pytest.mark.parametrize("sig, code, text", [(signal.SIGINT, 130, "interrupted (Ctrl-C)"),
                                             (signal.SIGTERM, 143, "terminated (SIGTERM)")])
def test_a_signal_after_the_first_chunk_keeps_every_finished_run(tmp_path, sig, code, text):
    folder = tmp_path / "r" / "sine_test"
    proc = _start_sine_test(tmp_path / "r")
    _wait_for_first_chunk(proc, folder)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == code, err
    lines = _outcome(err)
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith(f"qcar: {text}; ") and lines[0].endswith(f"kept in {folder} (recording marked aborted)")
    meta = json.loads((folder / "meta.json").read_text())
    assert meta["status"] == "aborted" and meta["reason"] == f"{text} after {meta['n_runs']} run(s)"
    runs = recording.read_runs(folder)
    assert 1 <= len(runs) == meta["n_runs"] < 240 and f"{len(runs)} of 240 run(s)" in lines[0]
    assert not list(folder.glob("*.tmp"))
    # The first chunk kept is what the runner computes for those runs, chunked as the CLI does (the linear
    # batch's last bits depend on the batch's shape), in an independent in-process run.
    exps = cli.build_experiments("sine_test", cli._settings("sine_test", None))
    backend = cli.make_backend("linear", "tuned")
    first = meta["chunks"][0]["runs"][1]
    ref = runner.run_many(exps[:first], backend, chunk_runs=backend.chunk_runs(len(exps)))
    for got, want in zip(runs[:first], ref):
        assert got.meta["experiment"]["name"] == want.meta["experiment"]["name"]
        for c in want.signals:
            np.testing.assert_array_equal(got.signals[c], want.signals[c])


def test_a_diverging_loop_keeps_its_samples_and_names_the_backend(tmp_path):
    cfg = tmp_path / "a.yaml"
    cfg.write_text("controller: appendix_a\n")
    proc = subprocess.run([sys.executable, "-m", "qcar", "run", "road_test", "--backend", "linear", "--config",
                           str(cfg), "--out", str(tmp_path / "r"), "--no-progress"], env=_env(), capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 3, proc.stderr
    lines = _outcome(proc.stderr)
    assert len(lines) == 1 and "hardware" not in lines[0], proc.stderr
    folder = tmp_path / "r" / "road_test_profile1_appendix_a"
    assert lines[0].startswith("qcar: linear run road_test_profile1_appendix_a stopped: sample ")
    assert "the loop diverged" in lines[0] and lines[0].endswith(f"kept in {folder} (recording marked aborted)")
    rec = recording.read(folder)
    k = int(lines[0].split("stopped: sample ")[1].split(":")[0])
    assert rec.meta["status"] == "aborted" and "diverged" in rec.meta["reason"]
    assert len(rec) == rec.meta["n_samples"] == k and f"{k} samples kept" in lines[0]
    assert np.all(np.isfinite(rec.signals["actuator_force_N"])) and rec.meta["force_peak_commanded_N"] > 137.0


def test_ctrl_c_during_a_single_run_keeps_its_blocks(tmp_path):
    cfg = tmp_path / "long.yaml"
    cfg.write_text("duration_s: 600.0\n")      # long enough to be interrupted mid-run
    folder = tmp_path / "r" / "step"
    proc = subprocess.Popen([sys.executable, "-m", "qcar", "run", "step", "--backend", "mujoco", "--config", str(cfg),
                             "--out", str(tmp_path / "r"), "--no-progress"], env=_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    t0 = time.monotonic()
    while not (folder / "samples.csv").exists() or (folder / "samples.csv").stat().st_size < 200_000:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < 300
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 130 and len(_outcome(err)) == 1 and "Traceback" not in err, err
    rec = recording.read(folder)                 # refuses a truncated or cut-short file
    assert rec.meta["status"] == "aborted" and rec.meta["reason"] == "SignalReceived: interrupted (Ctrl-C)"
    assert 0 < len(rec) < 600_000 and len(rec) % 1000 == 0 and f"{len(rec)} samples kept in {folder}" in err


def test_an_out_under_a_file_is_refused_before_anything_runs(tmp_path, capsys, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("keep me")
    monkeypatch.setattr(runner, "run_many", lambda *a, **k: pytest.fail("simulated before checking --out"))
    assert cli.main(["run", "step", "--backend", "linear", "--out", str(blocker / "r"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"qcar: error: --out {blocker / 'r'}: cannot create this folder (Not a directory)"
    assert blocker.read_text() == "keep me"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_out_is_refused_before_anything_runs(tmp_path, capsys, monkeypatch):
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o500)
    monkeypatch.setattr(runner, "run_many", lambda *a, **k: pytest.fail("simulated before checking --out"))
    assert cli.main(["run", "step", "--backend", "linear", "--out", str(ro / "r"), "--no-progress"]) == 2
    assert "cannot create this folder (Permission denied)" in capsys.readouterr().err


def test_the_batch_progress_moves_chunk_by_chunk(tmp_path):
    exps = cli.build_experiments("sine_test", cli._settings("sine_test", None))[:30]
    ticks, chunks = [], []
    runner.run_many(exps, cli.make_backend("linear", "tuned"), progress=ticks.append, on_runs=chunks.append,
                    chunk_runs=8)
    assert ticks == [8 * 9000, 8 * 9000, 8 * 9000, 6 * 9000] and [len(c) for c in chunks] == [8, 8, 8, 6]


def test_mujoco_chunks_are_whole_thread_rounds_and_never_change_the_samples():
    from qcar.sim import backends, experiment, signals

    backend = cli.make_backend("mujoco", "tuned")
    backend.nthread = 2
    assert [backend.chunk_runs(n) for n in (1, 3, 240, 1000)] == [1, 2, 12, 50]
    t = signals.time_vector(0.3, 1000.0)
    exps = [experiment.Experiment(f"s{i}", 1000.0, road_m=signals.sine(t, 0.004, 5.0 + 7.0 * i), seed=i)
            for i in range(3)]
    whole = runner.run_many(exps, backend, chunk_runs=3)
    one_by_one = runner.run_many(exps, backend, chunk_runs=1)
    for a, b in zip(whole, one_by_one):
        for c in a.signals:
            np.testing.assert_array_equal(a.signals[c], b.signals[c])


def test_ctrl_c_during_the_set_up_stops_before_the_first_sample(tmp_path, monkeypatch, capsys):
    real = cli.make_backend

    def make_and_press_ctrl_c(*a, **k):
        backend = real(*a, **k)
        os.kill(os.getpid(), signal.SIGINT)     # acted on at the start of the run, not as a traceback here
        return backend
    monkeypatch.setattr(cli, "make_backend", make_and_press_ctrl_c)
    with pytest.raises(cli.RunStopped) as stop:
        cli.main(["run", "step", "--backend", "linear", "--out", str(tmp_path / "r"), "--no-progress"])
    assert stop.value.code == 130
    err = _outcome(capsys.readouterr().err)
    assert err == [f"qcar: interrupted (Ctrl-C); 0 samples kept in {tmp_path / 'r' / 'step'} (recording marked aborted)"]
    rec = recording.read(tmp_path / "r" / "step")
    assert rec.meta["status"] == "aborted" and len(rec) == 0
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler      # the handler is put back
