"""Pipeline speed: per-stage wall time from a clean state, and a no-op ``dvc repro``.

Run from the repository root with the project's environment active:

    python benchmarks/pipeline.py

Each stage's command is run in ``dvc.yaml`` order (a topological order) with
its outputs deleted first; then ``dvc repro --force`` is timed as a whole and
a following no-op ``dvc repro``.  Prints a table; asserts nothing (speed goals
are read, not tested).  Note that it leaves the outputs rebuilt.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent


def run(cmd: list[str] | str) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, check=True, shell=isinstance(cmd, str),
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    stages = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    dvc = shutil.which("dvc") or str(Path(sys.executable).with_name("dvc"))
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


if __name__ == "__main__":
    main()
