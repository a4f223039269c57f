"""A failed stage leaves every committed output as it was; a successful one replaces them all.

Stages are run as DVC runs them (``DVC_STAGE`` set, in a copy of the
checkout given by ``QCAR_ROOT``), and their outputs compared byte for byte.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import yaml

from qcar.repro import paths, reads, results

ROOT = paths.ROOT
SRC = ROOT / "src"


def _checkout(tmp_path: Path, change=None) -> Path:
    """A copy of params.yaml and results/ (and a figure) to run stages in; ``change`` edits params.yaml."""
    shutil.copy(ROOT / "params.yaml", tmp_path / "params.yaml")
    shutil.copytree(ROOT / "results", tmp_path / "results")
    (tmp_path / "figures").mkdir()
    shutil.copy(ROOT / "figures" / "fig_4_6_sine_test_rig.png", tmp_path / "figures")
    if change is not None:
        data = yaml.safe_load((tmp_path / "params.yaml").read_text(encoding="utf-8"))
        change(data)
        (tmp_path / "params.yaml").write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return tmp_path


def _snapshot(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def _run(root: Path, stage: str, script: Path, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, reads.STAGE_ENV: stage, "QCAR_ROOT": str(root), "PYTHONPATH": str(SRC)}
    for var in ("QCAR_READS_NESTED", "QCAR_READS_CHILDREN"):
        env.pop(var, None)
    return subprocess.run([sys.executable, str(script), *args], cwd=root, env=env, capture_output=True, text=True,
                          timeout=600)


def test_an_empty_fit_grid_fails_in_one_line_and_keeps_the_committed_outputs(tmp_path):
    root = _checkout(tmp_path, lambda d: d["sine_test"].update(fit_grid=[]))
    before = _snapshot(root)
    proc = _run(root, "fig_4_6_sine_test_rig", ROOT / "analysis" / "fig_4_6_sine_test_rig.py")
    assert proc.returncode == 1
    assert proc.stderr.strip().splitlines() == [
        "fig_4_6_sine_test_rig: params.yaml: sine_test.fit_grid is an empty list; expected a non-empty list of "
        "numbers > 0 (nothing written: the outputs of its last successful run are in place)"]
    after = _snapshot(root)
    assert after == before
    assert "results/fig_4_6_sine_test_rig.json" in after and "results/reads/fig_4_6_sine_test_rig.json" in after


STAGE = """
import sys
from qcar.repro import paths, plotting, results

plotting.use_pipeline_backend()
results.params("sine_test")
results.write_json(paths.result("fig_4_6_sine_test_rig"), {"stage": "new", "values": {"x": 1.0}})
assert results.read_json(paths.result("fig_4_6_sine_test_rig"))["stage"] == "new"   # a stage reads its own writes
fig, ax = plotting.figure()
ax.plot([0, 1], [0, 1])
ax.set(xlabel="x [m]", ylabel="y [m]")   # plotting.save refuses an axis without a unit
plotting.save(fig, paths.figure("fig_4_6_sine_test_rig"))
results.write_text(paths.result("extra", ".md"), "a new table")
if sys.argv[1] == "raise":
    raise RuntimeError("the fit diverged")
if sys.argv[1] == "interrupt":
    raise KeyboardInterrupt
if sys.argv[1] == "recording":
    from qcar.sim import recording
    raise recording.RecordingError("data/recordings/sine_test/run1: samples.csv has 3 complete row(s)")
"""


@pytest.mark.parametrize("how", ["raise", "interrupt", "recording"])
def test_a_stage_failing_after_writing_changes_nothing(tmp_path, how):
    root = _checkout(tmp_path)
    script = tmp_path / "stage.py"
    script.write_text(textwrap.dedent(STAGE), encoding="utf-8")
    before = _snapshot(root)
    proc = _run(root, "fig_4_6_sine_test_rig", script, how)
    assert proc.returncode != 0
    assert _snapshot(root) == before            # same files, same bytes: no new file, no partial file left
    last = proc.stderr.strip().splitlines()[-1]
    if how == "recording":
        assert proc.stderr.strip().splitlines() == [
            "fig_4_6_sine_test_rig: data/recordings/sine_test/run1: samples.csv has 3 complete row(s) (nothing "
            "written: the outputs of its last successful run are in place)"]
    else:
        assert last == ("fig_4_6_sine_test_rig: failed (nothing written: the outputs of its last successful run are "
                        "in place)")


def test_a_successful_stage_replaces_its_outputs_and_its_reads(tmp_path):
    root = _checkout(tmp_path)
    script = tmp_path / "stage.py"
    script.write_text(textwrap.dedent(STAGE), encoding="utf-8")
    before = _snapshot(root)
    proc = _run(root, "fig_4_6_sine_test_rig", script, "ok")
    assert proc.returncode == 0, proc.stderr
    after = _snapshot(root)
    changed = sorted(k for k in after if after[k] != before.get(k))
    assert changed == ["figures/fig_4_6_sine_test_rig.png", "results/extra.md", "results/fig_4_6_sine_test_rig.json",
                       "results/reads/fig_4_6_sine_test_rig.json"]
    assert results.read_json(root / "results/reads/fig_4_6_sine_test_rig.json")[reads.PARAMS_FILE] == ["sine_test"]
    assert not [k for k in after if ".partial" in k or "children" in k]


CHILD_READS = """
import subprocess, sys
from qcar.repro import paths, results

results.params("rig")
subprocess.run([sys.executable, "-c", "from qcar.repro import results; results.params('sensors')"], check=True)
results.write_json(paths.result("fig_4_6_sine_test_rig"), {"stage": "new"})
if sys.argv[1] == "raise":
    raise RuntimeError("after the child")
"""


def test_reads_of_a_child_process_are_merged_and_a_failure_keeps_the_old_reads(tmp_path):
    root = _checkout(tmp_path)
    script = tmp_path / "stage.py"
    script.write_text(textwrap.dedent(CHILD_READS), encoding="utf-8")
    before = _snapshot(root)
    assert _run(root, "fig_4_6_sine_test_rig", script, "raise").returncode == 1
    assert _snapshot(root) == before
    assert _run(root, "fig_4_6_sine_test_rig", script, "ok").returncode == 0
    got = results.read_json(root / "results/reads/fig_4_6_sine_test_rig.json")
    assert got[reads.PARAMS_FILE] == ["rig", "sensors"]
    assert not [p for p in (root / "results" / "reads").iterdir() if p.name.startswith(".")]


def test_outside_a_stage_a_write_is_atomic_and_an_error_inside_keeps_the_old_file(tmp_path):
    path = tmp_path / "out" / "r.json"
    results.write_json(path, {"a": 1.0})
    old = path.read_bytes()
    with pytest.raises(ValueError, match="refusing to write NaN"):
        results.write_json(path, {"a": float("nan")})
    with pytest.raises(RuntimeError):
        with results.output_file(path) as tmp:
            tmp.write_text("half", encoding="utf-8")
            raise RuntimeError("interrupted while writing")
    assert path.read_bytes() == old and sorted(p.name for p in path.parent.iterdir()) == ["r.json"]


def test_a_damaged_rig_recording_stops_the_stage_naming_the_folder_and_keeps_its_outputs(tmp_path):
    import json

    root = _checkout(tmp_path)
    for rel in ("figures/fig_3_1_nonparametric_frf.png",):
        shutil.copy(ROOT / rel, root / rel)
    folder = root / "data" / "recordings" / "sine_sum" / "run1"
    folder.mkdir(parents=True)
    columns = ["time_s", "road_displacement_m"]
    (folder / "meta.json").write_text(json.dumps({
        "format": "qcar-recording/1", "status": "complete", "columns": columns, "n_samples": 4,
        "backend": {"backend": "hardware"},
        "target": {"name": "lab rig", "emulated": False, "capabilities": [], "protocol_version": "1.1"},
        "experiment": {"sample_rate_Hz": 1000.0, "n_samples": 4, "inputs": {"kind": "sine_sum"}}}), encoding="utf-8")
    (folder / "samples.csv").write_text("time_s,road_displacement_m\n0.0,0.0\n0.001,0.1\n0.002,0.2\n", encoding="utf-8")
    before = _snapshot(root)
    proc = _run(root, "fig_3_1_nonparametric_frf", ROOT / "analysis" / "fig_3_1_nonparametric_frf.py")
    assert proc.returncode == 1
    assert proc.stderr.strip().splitlines() == [
        "fig_3_1_nonparametric_frf: data/recordings/sine_sum/run1: samples.csv: 3 rows, but meta.json (status "
        "'complete') counts 4 samples; the file is truncated or was changed; repeat the run or move it out "
        "(nothing written: the outputs of its last successful run are in place)"]
    assert _snapshot(root) == before


TWICE = """
import sys
from qcar.repro import paths, results

target = paths.result("fig_4_6_sine_test_rig")
results.write_text(target, "first")
try:
    with results.output_file(target) as tmp:
        tmp.write_text("half of the second", encoding="utf-8")
        raise OSError("disk full")
except OSError:
    pass
results.write_text(paths.result("other", ".md"), "one")
results.write_text(paths.result("other", ".md"), "two")
"""


def test_within_a_stage_the_last_complete_write_of_a_file_wins(tmp_path):
    root = _checkout(tmp_path)
    script = tmp_path / "stage.py"
    script.write_text(textwrap.dedent(TWICE), encoding="utf-8")
    proc = _run(root, "fig_4_6_sine_test_rig", script)
    assert proc.returncode == 0, proc.stderr
    assert (root / "results/fig_4_6_sine_test_rig.json").read_text(encoding="utf-8") == "first\n"
    assert (root / "results/other.md").read_text(encoding="utf-8") == "two\n"
    assert not [p for p in (root / "results").rglob(".*")]
