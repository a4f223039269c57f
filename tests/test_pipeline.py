"""dvc.yaml's deps and params against the stages' imports and recorded reads (qcar.repro.pipeline, qcar.repro.reads)."""

from __future__ import annotations

import ast
import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import yaml

from qcar.repro import paths, pipeline, reads, results
from qcar.repro.report import placeholders
from qcar.science import thesis

ROOT = paths.ROOT
SRC = ROOT / "src"
STAGES = yaml.safe_load(paths.DVC_YAML.read_text(encoding="utf-8"))["stages"]


def test_dvc_yaml_is_what_the_generator_writes():
    problems = pipeline.check(ROOT)
    assert not problems, "run `python -m qcar.repro.pipeline --write`:\n" + "\n".join(problems)
    assert pipeline.generate(ROOT) == paths.DVC_YAML.read_text(encoding="utf-8")


def _package(tmp_path: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(textwrap.dedent(text), encoding="utf-8")
    return tmp_path


def test_closure_follows_submodule_from_imports_function_imports_and_relative_imports(tmp_path):
    src = _package(tmp_path, {
        "qcar/__init__.py": "",
        "qcar/a/__init__.py": "",
        "qcar/a/b.py": "def f():\n    from . import c\n    return c\n",
        "qcar/a/c.py": "import qcar.d.e as e\n",
        "qcar/d/__init__.py": "",
        "qcar/d/e.py": "from qcar.a import CONSTANT  # an attribute, not a module\n",
        "qcar/unused.py": "",
        "script.py": "import numpy\nfrom qcar.a import b\n",
    })
    found = pipeline.module_closure([src / "script.py"], src)
    assert found == {"qcar", "qcar.a", "qcar.a.b", "qcar.a.c", "qcar.d", "qcar.d.e"}


def test_relative_import_in_a_script_is_refused(tmp_path):
    src = _package(tmp_path, {"qcar/__init__.py": "", "script.py": "from . import x\n"})
    with pytest.raises(ValueError, match="relative import"):
        pipeline.imported_modules(src / "script.py", src)


@pytest.mark.parametrize("stage", ["tab_5_norm_reduction", "fig_4_11_sine_sum_inputs"])
def test_static_deps_cover_what_importing_the_script_loads(stage):
    """Importing the script (not running it) loads a subset of the static closure; the rest is function-level."""
    script = ROOT / "analysis" / f"{stage}.py"
    code = ("import importlib.util, json, sys\n"
            f"spec = importlib.util.spec_from_file_location('s', {str(script)!r})\n"
            "spec.loader.exec_module(importlib.util.module_from_spec(spec))\n"
            "print(json.dumps(sorted(m for m in sys.modules if m == 'qcar' or m.startswith('qcar.'))))\n")
    env = {k: v for k, v in os.environ.items() if k != reads.STAGE_ENV}
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    loaded = set(json.loads(out.stdout))
    declared = {d for d in STAGES[stage]["deps"] if d.startswith("src/qcar/")}
    files = {pipeline.module_file(m, SRC).relative_to(ROOT).as_posix() for m in loaded}
    assert files <= declared, sorted(files - declared)
    assert "src/qcar/hardware/emulator.py" not in declared


def test_no_stage_depends_on_the_whole_library_or_the_transcription_file():
    for name, stage in STAGES.items():
        deps = stage.get("do", stage)["deps"]       # a foreach stage's deps are in its "do" template
        assert "src/qcar" not in deps and reads.THESIS_FILE not in deps and "params.yaml" not in deps, name


def test_every_module_reading_files_beside_itself_is_listed_in_module_data():
    for file in sorted((SRC / "qcar").rglob("*.py")):
        tree = ast.parse(file.read_text(encoding="utf-8"))
        if any(isinstance(n, ast.Name) and n.id == "__file__" for n in ast.walk(tree)):
            name = ".".join(file.relative_to(SRC).with_suffix("").parts).removesuffix(".__init__")
            assert name in pipeline.MODULE_DATA, f"{name} reads files located from __file__: list them in MODULE_DATA"
    assert "tests/data/SB10FD.dat" in STAGES["tab_5_synthesis"]["deps"] or not any(
        "hinf_problems" in d for d in STAGES["tab_5_synthesis"]["deps"])


def test_accessors_record_the_key_they_read():
    with reads.recording() as r:
        thesis.value("hinf_norms.tuned.open_loop")
        thesis.printed_format("appendix_b.plant.A")        # inherited from the block
        thesis.printed_format("hinf_norms.tuned.open_loop")  # none on the path: the node itself
        thesis.source("appendix_b.plant.A")
        results.params("rig")
    assert thesis.READ_HOOKS == [] and results.PARAM_HOOKS == []
    fmt_at = next(".".join(["appendix_b", "plant", "A"][:d] + ["printed_format"]) for d in (3, 2, 1)
                  if "printed_format" in thesis._walk(thesis._load(), ".".join(["appendix_b", "plant", "A"][:d])))
    src_at = next(".".join(["appendix_b", "plant", "A"][:d] + ["source"]) for d in (3, 2, 1)
                  if "source" in thesis._walk(thesis._load(), ".".join(["appendix_b", "plant", "A"][:d])))
    assert r.thesis == {"hinf_norms.tuned.open_loop", fmt_at, src_at}
    assert r.params == {"rig"}


def test_report_placeholders_record_their_keys():
    src = placeholders.Sources()
    with reads.recording() as r:
        placeholders.resolve("thesis:hinf_norms.tuned.open_loop", src)
        placeholders.resolve("params:rig.gravity_m_s2", src)
    assert r.thesis == {"hinf_norms.tuned.open_loop"} and r.params == {"rig.gravity_m_s2"}


def test_normalise_keeps_the_outermost_paths():
    assert reads.normalise(["a.b.c", "a.b", "a.bc", "d"]) == ["a.b", "a.bc", "d"]
    assert reads.normalise(["a", ""]) == [""]


def test_claims_stage_declares_every_thesis_ref_of_the_ledger():
    ledger = yaml.safe_load(paths.CLAIMS_YAML.read_text(encoding="utf-8"))
    refs = {c["thesis_ref"] for c in (ledger["claims"] if isinstance(ledger, dict) else ledger) if c.get("thesis_ref")}
    declared = next(e[reads.THESIS_FILE] for e in STAGES["claims"]["params"] if isinstance(e, dict))
    uncovered = [r for r in refs if not any(r == k or r.startswith(k + ".") for k in declared)]
    assert refs and not uncovered, uncovered


def _declared(stage: str) -> dict[str, list[str]]:
    out = {reads.PARAMS_FILE: [], reads.THESIS_FILE: []}
    for entry in STAGES[stage].get("params", []):
        if isinstance(entry, str):
            out[reads.PARAMS_FILE].append(entry)
        else:
            out.update(entry)
    return out


@pytest.mark.parametrize("stage", ["eq_5_21_hinf_assumptions", "claims"])
def test_a_recorded_run_reads_what_dvc_yaml_declares(stage, tmp_path):
    """Run the stage as DVC would (DVC_STAGE set) in a copy of the inputs; its reads equal the declared params."""
    for rel in ("dvc.yaml", "params.yaml", "paper/claims.yaml", "results"):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (shutil.copytree if (ROOT / rel).is_dir() else shutil.copy)(ROOT / rel, tmp_path / rel)
    shutil.rmtree(tmp_path / "results" / "reads")
    env = {**os.environ, reads.STAGE_ENV: stage, "QCAR_ROOT": str(tmp_path), "PYTHONPATH": str(SRC)}
    env.pop("QCAR_READS_NESTED", None)
    python, script, *args = STAGES[stage]["cmd"].split()
    assert python == "python"
    subprocess.run([sys.executable, str(ROOT / script), *args], cwd=tmp_path, env=env, check=True, capture_output=True)
    recorded = reads.read_file(reads.reads_path(stage, tmp_path))
    assert recorded == _declared(stage)
    assert recorded[reads.THESIS_FILE] or recorded[reads.PARAMS_FILE]
    for out in STAGES[stage]["outs"]:
        rel = next(iter(out))
        assert (tmp_path / rel).read_bytes() == (ROOT / rel).read_bytes(), f"{rel} differs when recorded"


def test_matrix_and_foreach_stages_get_their_items_reads_and_keep_their_shape(tmp_path):
    root = _package(tmp_path, {
        "src/qcar/__init__.py": "",
        "src/qcar/m.py": "",
        "analysis/fig.py": "from qcar import m\n",
        "dvc.yaml": """\
            # top comment
            stages:
              # per figure
              figs:
                matrix:
                  fig: [a, b]
                cmd: python analysis/fig.py ${item.fig}
                deps:
                  - analysis/fig.py
                  - src/qcar
                  - results/x.json
                outs:
                  - figures/${item.fig}.png: {cache: false}

              each:
                foreach: [c, d]
                do:
                  cmd: python analysis/fig.py ${item}
                  deps:
                    - analysis/fig.py
                  outs:
                    - figures/${item}.png
            """,
        "results/reads/figs@a.json": json.dumps({"params.yaml": ["s"], "src/qcar/data/thesis.yaml": ["k.a"]}),
        "results/reads/figs@b.json": json.dumps({"params.yaml": ["s"], "src/qcar/data/thesis.yaml": ["k.b"]}),
    })
    text = pipeline.generate(root)
    assert text.startswith("# top comment\nstages:\n  # per figure\n  figs:\n")
    figs = yaml.safe_load(text)["stages"]["figs"]
    assert figs["matrix"] == {"fig": ["a", "b"]} and figs["cmd"] == "python analysis/fig.py ${item.fig}"
    assert figs["deps"] == ["analysis/fig.py", "src/qcar/__init__.py", "src/qcar/m.py", "results/x.json"]
    assert figs["params"] == ["s", {reads.THESIS_FILE: ["k.a", "k.b"]}]
    assert figs["outs"] == [{"figures/${item.fig}.png": {"cache": False, "persist": True}},
                            {"results/reads/figs@${key}.json": {"cache": False, "persist": True}}]
    each = yaml.safe_load(text)["stages"]["each"]
    assert each["foreach"] == ["c", "d"] and each["do"]["outs"][0] == {"figures/${item}.png": {"persist": True}}
    assert each["do"]["deps"] == ["analysis/fig.py", "src/qcar/__init__.py", "src/qcar/m.py"]
    (root / "dvc.yaml").write_text(text)
    assert pipeline.generate(root) == text
    assert pipeline.check(root) == ["each: no recorded reads in results/reads/ (run the stage)"]


def test_every_output_is_persistent_and_check_flags_one_that_is_not(tmp_path):
    for name, stage in STAGES.items():
        for out in stage.get("do", stage)["outs"]:
            assert isinstance(out, dict) and next(iter(out.values())).get("persist") is True, (name, out)
    root = _package(tmp_path, {
        "src/qcar/__init__.py": "",
        "analysis/s.py": "import qcar\n",
        "dvc.yaml": """\
            stages:
              s:
                cmd: python analysis/s.py
                deps:
                  - analysis/s.py
                  - src/qcar/__init__.py
                outs:
                  - results/s.json: {cache: false}
                  - results/reads/s.json: {cache: false, persist: true}
            """,
        "results/reads/s.json": json.dumps({"params.yaml": [], "src/qcar/data/thesis.yaml": []}),
    })
    assert pipeline.check(root) == ["s: outs not declared persist: true (DVC would delete them before the stage "
                                    "runs): ['results/s.json']"]
    (root / "dvc.yaml").write_text(pipeline.generate(root))
    assert pipeline.check(root) == []
