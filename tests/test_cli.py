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
    assert "1 run(s) in the recording" in capsys.readouterr().out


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
    from qcar.sim import registry

    for name in registry.EXPERIMENTS:
        assert name in out


def test_a_bad_name_is_refused_with_the_registered_names(tmp_path, capsys):
    from qcar.sim import registry

    with pytest.raises(registry.RegistryError, match=r"unknown experiment 'nope'; registered: \['sine_test', 'step'"):
        cli.build_experiments("nope", {})
    cfg = tmp_path / "road.yaml"
    cfg.write_text("duration_s: 0.5\ncontroller: appendix_z\n")
    assert cli.main(["run", "road_test", "--backend", "linear", "--config", str(cfg), "--out", str(tmp_path / "r"),
                     "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "appendix_z" in err and all(name in err for name in registry.CONTROLLERS.names())
    assert not (tmp_path / "r").exists()


def test_the_choices_and_the_listing_come_from_the_registries(capsys):
    from qcar.sim import registry

    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    for reg in (registry.EXPERIMENTS, registry.BACKENDS, registry.CONTROLLERS):
        for entry in reg.values():
            assert f"  {entry.name}: {entry.description}" in out
    with pytest.raises(SystemExit):
        cli.main(["run", "sine_test", "--backend", "warp"])
    err = capsys.readouterr().err
    assert all(repr(name) in err for name in registry.BACKENDS.names())


def test_every_experiment_section_exists_and_its_constructor_accepts_it():
    from qcar.repro import results
    from qcar.sim import registry

    for entry in registry.EXPERIMENTS.values():
        section = dict(results.params(entry.section), **entry.extra_settings)
        if "duration_s" in section:
            section["duration_s"] = 1.0   # the constructors only (the step at 0.5 s inside); runs are tested elsewhere
        exps = entry.build(section)
        assert exps and all(e.sample_rate_Hz == section["sample_rate_Hz"] for e in exps)


def test_the_details_page_lists_exactly_the_registered_experiments_backends_and_controllers():
    from qcar.repro import paths
    from qcar.sim import registry

    text = (paths.ROOT / "paper" / "DETAILS.md").read_text(encoding="utf-8")

    def table(header: str) -> list[list[str]]:
        block = text[text.index(header):].split("\n\n")[0].splitlines()[2:]
        return [[c.strip() for c in row.strip("|").split("|")] for row in block]

    assert table("| experiment | params.yaml section | what |") == [
        [f"`{e.name}`", f"`{e.section}`", e.description] for e in registry.EXPERIMENTS.values()]
    assert table("| backend | simulated | what |") == [
        [f"`{b.name}`", "yes" if b.simulated else "no", b.description] for b in registry.BACKENDS.values()]
    assert table("| road-test controller | what |") == [
        [f"`{c.name}`", c.description] for c in registry.CONTROLLERS.values()]
