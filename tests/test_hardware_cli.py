"""``python -m qcar run ... --backend hardware`` and ``python -m qcar emulate``: same recordings as the simulated runs."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import numpy as np
import pytest
import yaml

from qcar import cli

from qcar.science import models

from qcar.sim import recording

from qcar.repro import standin
from qcar.hardware import config, conformance, emulator


def _rig_yaml(tmp_path, rig_port, name="rig.yaml", **emu):
    d = yaml.safe_load(config.EXAMPLE_PATH.read_text())
    d["rig"]["port"] = rig_port
    d["safety"]["watchdog_s"] = 0.25   # generous: this shared 2-core machine can stall a process for ~0.1 s
    d["emulator"].update(emu)
    path = tmp_path / name
    path.write_text(yaml.safe_dump(d))
    return path


@pytest.fixture
def emu():
    with emulator.Emulator(standin.rig_config(models.QuarterCarParams.tuned()), sensors=standin.sensors(),
                           speed=0.0, target_watchdog_s=0.5) as e:
        yield e


def test_example_rig_config_is_valid_and_states_a_source_for_every_limit():
    cfg = config.load(config.EXAMPLE_PATH)
    assert cfg.rig_address[0] == cfg.host_bind[0] == "127.0.0.1" and not cfg.allow_remote
    assert set(cfg.safety.sources) == set(cfg.safety.limits) and all(cfg.safety.sources.values())


def test_the_adapter_takes_fitted_parameters_from_its_caller_and_reads_no_pipeline_output(tmp_path):
    d = yaml.safe_load(config.EXAMPLE_PATH.read_text())
    d["dry_run"]["parameters"] = "fitted"
    (tmp_path / "rig.yaml").write_text(yaml.safe_dump(d))
    cfg = config.load(tmp_path / "rig.yaml")
    with pytest.raises(config.RigFileError, match=r"dry_run.parameters: 'fitted' needs the fitted parameters"):
        cfg.nominal_params()
    fitted = models.QuarterCarParams(m_s=21.0, m_u=9.0, k_s=4000.0, k_t=9000.0, c=40.0)
    assert cfg.nominal_params(fitted) is fitted
    assert config.load(config.EXAMPLE_PATH).nominal_params(fitted) == models.QuarterCarParams.tuned()


def test_no_simulation_or_hardware_module_imports_the_reproduction_layer():
    import ast
    import pathlib

    import qcar

    root = pathlib.Path(qcar.__file__).parent
    offenders = []
    for layer in ("sim", "hardware"):
        for path in sorted((root / layer).glob("*.py")):
            if path.name == "roadtest.py":   # its figure and results part is on its way out of the layer
                continue
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                         [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
                offenders += [f"{layer}/{path.name}: {n}" for n in names if n == "qcar.repro" or n.startswith("qcar.repro.")]
    assert not offenders


def test_dry_run_only_predicts_and_sends_nothing(emu, tmp_path, capsys):
    (tmp_path / "s.yaml").write_text("duration_s: 2.0\n")
    assert cli.main(["run", "sine_sum", "--backend", "hardware", "--rig-config", str(_rig_yaml(tmp_path, emu.address[1])),
                     "--config", str(tmp_path / "s.yaml"), "--dry-run-only", "--out", str(tmp_path / "r")]) == 0
    out = capsys.readouterr().out
    assert "within limits" in out and "predicted peak upper_force_N: 3 (effective limit 109.6)" in out
    assert not (tmp_path / "r").exists() and emu.transport.stats["received"] == 0


def test_hardware_step_recording_has_the_simulated_format_and_samples(emu, tmp_path, capsys):
    (tmp_path / "step.yaml").write_text("duration_s: 1.0\nrise_s: 0.01\n")
    common = ["run", "step", "--config", str(tmp_path / "step.yaml")]
    assert cli.main(common + ["--backend", "hardware", "--rig-config", str(_rig_yaml(tmp_path, emu.address[1])),
                              "--out", str(tmp_path / "hw")]) == 0
    err = capsys.readouterr().err
    assert re.search(r"bad=0, late=\d+, lost=0, skipped=\d+", err)          # the live packet summary
    assert cli.main(common + ["--backend", "mujoco", "--out", str(tmp_path / "sim"), "--no-progress"]) == 0
    hw, sim = recording.read(tmp_path / "hw" / "step"), recording.read(tmp_path / "sim" / "step")
    assert hw.meta["columns"] == sim.meta["columns"] and hw.meta["format"] == sim.meta["format"]
    assert hw.meta["backend"]["backend"] == "hardware" and sim.meta["backend"]["backend"] == "mujoco"
    assert set(sim.meta) - set(hw.meta) == set()      # every field a simulated recording has
    assert hw.meta["status"] == "complete" and hw.meta["settings"] == sim.meta["settings"]
    # The step is zero during the 0.2 s ramp-in, so the commands are the simulated ones: the same samples.
    for s in sim.signals:
        np.testing.assert_array_equal(hw.signals[s], sim.signals[s], err_msg=s)


def test_the_ideal_step_is_refused_by_the_dry_run_and_a_rate_limited_one_passes(emu, tmp_path, capsys):
    """The §4.3.1 step jumps 1 cm in one sample (10 m/s): more than the road motor's limit in the example config."""
    rig_yaml = str(_rig_yaml(tmp_path, emu.address[1]))
    (tmp_path / "ideal.yaml").write_text("duration_s: 1.0\n")
    assert cli.main(["run", "step", "--backend", "hardware", "--rig-config", rig_yaml, "--config",
                     str(tmp_path / "ideal.yaml"), "--dry-run-only", "--no-progress"]) == 2
    assert "road_velocity_m_s" in capsys.readouterr().err
    (tmp_path / "ramped.yaml").write_text("duration_s: 1.0\nrise_s: 0.01\n")
    assert cli.main(["run", "step", "--backend", "hardware", "--rig-config", rig_yaml, "--config",
                     str(tmp_path / "ramped.yaml"), "--dry-run-only", "--no-progress"]) == 0
    assert "within limits" in capsys.readouterr().out
    assert emu.transport.stats["received"] == 0


def test_hardware_backend_options_are_checked(tmp_path, capsys):
    assert cli.main(["run", "step", "--backend", "hardware", "--no-progress"]) == 2
    assert "--rig-config" in capsys.readouterr().err
    assert cli.main(["run", "step", "--backend", "linear", "--controller-file", str(tmp_path / "K.yaml"),
                     "--no-progress"]) == 2
    assert "hardware only" in capsys.readouterr().err
    assert cli.main(["run", "step", "--backend", "hardware", "--rig-config", str(config.EXAMPLE_PATH),
                     "--controller-file", str(tmp_path / "K.yaml"), "--no-progress"]) == 2
    assert "only road_test" in capsys.readouterr().err


def test_python_dash_m_qcar_emulate_serves_a_run(tmp_path):
    rig_yaml = _rig_yaml(tmp_path, 0, name="emu.yaml", port=0, speed=0.0, sensors="none", target_watchdog_s=0.5)
    log = tmp_path / "emu.json"
    proc = subprocess.Popen([sys.executable, "-m", "qcar", "emulate", "--rig-config", str(rig_yaml), "--sessions", "2",
                             "--log", str(log)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        port = int(re.search(r"udp://127\.0\.0\.1:(\d+)", line).group(1))
        (tmp_path / "step.yaml").write_text("duration_s: 0.5\nstart_s: 0.2\nrise_s: 0.01\n")   # the step inside the run
        for run in ("r1", "r2"):   # two hosts in turn (each binds its own port): the emulator serves both
            assert cli.main(["run", "step", "--backend", "hardware", "--rig-config", str(_rig_yaml(tmp_path, port)),
                             "--config", str(tmp_path / "step.yaml"), "--out", str(tmp_path / run),
                             "--no-progress"]) == 0
        proc.wait(timeout=20)
    finally:
        proc.kill()
    assert proc.returncode == 0, proc.stderr.read()
    sessions = json.loads(log.read_text())
    assert len(sessions) == 2 and [s["experiment_id"] for s in sessions] == ["step", "step"]
    for s, run in zip(sessions, ("r1", "r2")):
        assert len(recording.read(tmp_path / run / "step")) == 500
        assert s["end_reason"].startswith("STOP from host") and s["counts"]["malformed"] == 0


def test_conformance_command_passes_on_the_emulator_and_prints_its_table(tmp_path, capsys):
    with emulator.Emulator(standin.rig_config(models.QuarterCarParams.tuned()), speed=1.0,
                           target_watchdog_s=0.3) as e:
        rig_yaml = _rig_yaml(tmp_path, e.address[1])
        d = yaml.safe_load(rig_yaml.read_text())
        d["sample_rate_Hz"] = 200.0          # 5 ms ticks: room for a Python host on a loaded machine
        rig_yaml.write_text(yaml.safe_dump(d))
        code = cli.main(["conformance", "--rig-config", str(rig_yaml), "--json", str(tmp_path / "report.json")])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "PASS: 0 failed" in out, out
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["passed"] is True and len(report["checks"]) == len(conformance.CHECKS)
