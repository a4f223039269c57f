"""Pipeline speed: per-stage wall time from a clean state, a no-op ``dvc repro``, and what an edit reruns.

Run from the repository root with the project's environment active:

    python benchmarks/pipeline.py                       # everything below
    python benchmarks/pipeline.py --cases number,hardware,core --no-stage-table

The stage table: each stage's command is run in ``dvc.yaml`` order (a
topological order) with its outputs deleted first; then ``dvc repro --force``
is timed as a whole and a following no-op ``dvc repro``.  This part runs in
the checkout and leaves the outputs rebuilt.

The edit cases run in a scratch ``git clone`` of the checkout's HEAD (the
checkout itself is not touched), whose committed outputs are taken as up to
date (``dvc commit --force``).  Each case makes one edit, times ``dvc repro``
and counts the stages it ran, then resets the clone:

* ``number``: one transcribed number in ``src/qcar/data/thesis.yaml`` that a
  single stage reads (stages downstream of it rerun if its outputs change);
* ``hardware``: a comment added to ``qcar/hardware/emulator.py``, which no stage imports;
* ``core``: a comment added to ``qcar/science/norms.py``;
* ``cold``: ``dvc repro --force`` of everything.

With ``--dry`` the edits are listed, not run (``dvc repro --dry``: the stages
an edit makes out of date directly, without those whose inputs it changes in
turn).  Prints tables; asserts nothing (speed goals are read, not tested).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
THESIS = "src/qcar/data/thesis.yaml"
CASES = ("number", "hardware", "core", "cold")


def run(cmd: list[str] | str, cwd: Path = ROOT, env: dict[str, str] | None = None) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=cwd, check=True, shell=isinstance(cmd, str), env=env,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def dvc_exe() -> str:
    return shutil.which("dvc") or str(Path(sys.executable).with_name("dvc"))


def stage_table() -> None:
    stages = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    dvc = dvc_exe()
    rows = []
    for name, stage in stages.items():
        for out in stage.get("outs", []):
            (ROOT / (next(iter(out)) if isinstance(out, dict) else out)).unlink(missing_ok=True)
        rows.append((name, run(stage["cmd"])))
    total = sum(t for _, t in rows)
    forced = run([dvc, "repro", "--force", "-q"])
    noop = run([dvc, "repro", "-q"])
    width = max(len(n) for n, _ in rows)
    print(f"{'stage'.ljust(width)}  wall [s]")
    for name, t in rows:
        print(f"{name.ljust(width)}  {t:7.2f}")
    print(f"{'sum of stages'.ljust(width)}  {total:7.2f}")
    print(f"{'dvc repro --force'.ljust(width)}  {forced:7.2f}   (DVC overhead ratio {forced / total:.2f})")
    print(f"{'dvc repro (no-op)'.ljust(width)}  {noop:7.2f}   (ratio to forced {noop / forced:.2f})")


# ---------------------------------------------------------------------------
# edits in a scratch clone


_NUMBER = re.compile(r"-?\d+(\.\d*)?([eE][-+]?\d+)?")
_KEY_LINE = re.compile(r"^(\s*)([A-Za-z0-9_]+):\s*(.*)$")


def _bumped(number: str) -> str:
    mantissa, _, exp = number.partition("e") if "e" in number else number.partition("E")
    exp = f"e{exp}" if exp else ""
    return f"{mantissa}1{exp}" if "." in mantissa else f"{int(mantissa) + 1}{exp}"


def bump_number(text: str, key: str) -> str | None:
    """``text`` with the number at ``key`` (``key: 5`` or ``key: {value: 5, ...}``) given one more digit, else None."""
    stack: list[tuple[int, str]] = []
    lines = text.split("\n")
    for i, line in enumerate(lines):
        m = _KEY_LINE.match(line)
        if not m or line.lstrip().startswith("#"):
            continue
        indent = len(m.group(1))
        while stack and stack[-1][0] >= indent:
            stack.pop()
        stack.append((indent, m.group(2)))
        path = ".".join(k for _, k in stack)
        if path not in (key, f"{key}.value"):
            continue
        rest = m.group(3)
        plain = _NUMBER.fullmatch(rest.split("#")[0].strip())
        flow = re.match(r"\{\s*value:\s*(" + _NUMBER.pattern + r")[,}]", rest)
        if plain:
            start, end = m.start(3), m.start(3) + len(rest.split("#")[0].strip())
        elif flow:
            start, end = m.start(3) + flow.start(1), m.start(3) + flow.end(1)
        else:
            return None
        lines[i] = line[:start] + _bumped(line[start:end]) + line[end:]
        return "\n".join(lines)
    return None


def _declared_keys(stage: dict) -> list[str]:
    return [k for e in stage.get("params", []) if isinstance(e, dict) for k in (e.get(THESIS) or [])]


def number_edit(clone: Path) -> tuple[str, list[str]]:
    """Bump one transcribed number that a single stage reads (counting readers of its ancestors)."""
    stages = yaml.safe_load((clone / "dvc.yaml").read_text())["stages"]
    declared = {name: _declared_keys(stage) for name, stage in stages.items()}

    def readers(path: str) -> list[str]:
        return [n for n, keys in declared.items() if any(path == k or path.startswith(k + ".") for k in keys)]

    text = (clone / THESIS).read_text(encoding="utf-8")
    for key in sorted({k for keys in declared.values() for k in keys}):
        if len(readers(key)) == 1 and len(readers(key + ".value")) == 1:
            edited = bump_number(text, key)
            if edited is not None:
                (clone / THESIS).write_text(edited, encoding="utf-8")
                return key, readers(key)
    raise RuntimeError("no transcribed number is read by exactly one stage")


def repro(clone: Path, env: dict[str, str], *args: str) -> tuple[list[str], float]:
    """Run ``dvc repro`` in the clone; the stages it ran and the wall time."""
    t0 = time.perf_counter()
    out = subprocess.run([dvc_exe(), "repro", *args], cwd=clone, env=env, check=True,
                         capture_output=True, text=True).stdout
    return re.findall(r"Running stage '([^']+)'", out), time.perf_counter() - t0


def edit_cases(cases: list[str], dry: bool = False) -> None:
    scratch = Path(tempfile.mkdtemp(prefix="qcar-pipeline-bench-"))
    clone = scratch / "clone"
    try:
        subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
        env = {**os.environ, "PYTHONPATH": str(clone / "src"),
               "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
        env.pop("DVC_STAGE", None)
        total = len(yaml.safe_load((clone / "dvc.yaml").read_text())["stages"])

        def baseline() -> None:
            subprocess.run(["git", "checkout", "-q", "--", "."], cwd=clone, check=True)
            subprocess.run([dvc_exe(), "commit", "--force", "-q"], cwd=clone, env=env, check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

        extra = ["--dry"] if dry else []
        print(f"\nedits in a scratch clone ({total} stages{'; dvc repro --dry: the stages an edit reruns directly' if dry else ''}):",
              flush=True)
        for case in cases:
            baseline()
            if case == "number":
                key, reader = number_edit(clone)
                what = f"{THESIS} {key} (read by {reader[0]})"
                ran, dt = repro(clone, env, *extra)
            elif case in ("hardware", "core"):
                rel = "src/qcar/hardware/emulator.py" if case == "hardware" else "src/qcar/science/norms.py"
                with open(clone / rel, "a", encoding="utf-8") as fh:
                    fh.write("\n# an edited comment\n")
                what = f"comment in {rel}"
                ran, dt = repro(clone, env, *extra)
            elif case == "cold":
                what = "dvc repro --force"
                ran, dt = repro(clone, env, "--force", *extra)
            else:
                raise SystemExit(f"unknown case {case!r}; cases: {', '.join(CASES)}")
            print(f"{case:9s} {len(ran):3d} stages {dt:8.1f} s   {what}", flush=True)
            if ran and len(ran) < total:
                print(f"{'':9s} ran: {', '.join(ran)}", flush=True)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", default=",".join(CASES), help=f"comma-separated, of {', '.join(CASES)}")
    ap.add_argument("--no-stage-table", action="store_true", help="skip the per-stage table (run in the checkout)")
    ap.add_argument("--dry", action="store_true", help="list what each edit would rerun (dvc repro --dry), not run it")
    args = ap.parse_args()
    if not args.no_stage_table:
        stage_table()
    cases = [c for c in args.cases.split(",") if c]
    if cases:
        edit_cases(cases, dry=args.dry)


if __name__ == "__main__":
    main()
