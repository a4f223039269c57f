"""The command-line entry point: runs, records, and refuses bad input without touching old recordings."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from qcar import cli

from qcar.science import models

from qcar.sim import recording


def test_run_step_on_the_linear_backend_writes_a_complete_recording(tmp_path, capsys):
    cfg = tmp_path / "step.yaml"
    cfg.write_text("duration_s: 1.5\namplitude_m: 0.002\n")
    assert cli.main(["run", "step", "--backend", "linear", "--config", str(cfg), "--out", str(tmp_path / "r"),
                     "--no-progress"]) == 0
    rec = recording.read(tmp_path / "r" / "step")
    assert rec.meta["status"] == "complete" and len(rec) == 1500
    assert rec.meta["settings"]["amplitude_m"] == 0.002 and rec.meta["backend"]["backend"] == "linear"
    assert np.median(rec.signals[models.ROAD][-500:]) == pytest.approx(0.002, abs=1e-5)   # sensor noise on
    assert "1 recording(s)" in capsys.readouterr().out


def test_closed_loop_road_test_on_mujoco(tmp_path):
    cfg = tmp_path / "road.yaml"
    cfg.write_text("duration_s: 1.0\ncontroller: appendix_b\nprofile: 2\n")
    assert cli.main(["run", "road_test", "--backend", "mujoco", "--config", str(cfg), "--out", str(tmp_path / "r"),
                     "--no-progress"]) == 0
    rec = recording.read(tmp_path / "r" / "road_test_profile2_appendix_b")
    assert rec.meta["experiment"]["controller"]["order"] == 4
    assert np.any(rec.signals[models.FORCE] != 0)


def test_bad_config_key_is_named_and_nothing_is_written(tmp_path, capsys):
    cfg = tmp_path / "bad.yaml"
    cfg.write_text("amplitude: 0.01\n")
    assert cli.main(["run", "step", "--config", str(cfg), "--out", str(tmp_path / "r"), "--no-progress"]) == 2
    assert "unknown key(s) ['amplitude']" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_existing_output_folder_is_refused(tmp_path, capsys):
    (tmp_path / "r").mkdir()
    (tmp_path / "r" / "keep.txt").write_text("earlier run")
    assert cli.main(["run", "step", "--backend", "linear", "--out", str(tmp_path / "r"), "--no-progress"]) == 2
    assert "never overwritten" in capsys.readouterr().err
    assert (tmp_path / "r" / "keep.txt").read_text() == "earlier run"


def test_python_dash_m_entry_point_lists_experiments():
    out = subprocess.run([sys.executable, "-m", "qcar", "list"], capture_output=True, text=True, check=True).stdout
    for name in cli.DEFAULTS:
        assert name in out
