"""Shared fixtures."""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
from pathlib import Path
from types import ModuleType
from typing import Callable

import numpy as np
import pytest

from qcar.repro import paths


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20150429)  # the thesis's defence date


@pytest.fixture(scope="session")
def load_stage() -> Callable[[str], ModuleType]:
    """Import an analysis script as a module, without running its ``main``."""
    def load(name: str) -> ModuleType:
        spec = importlib.util.spec_from_file_location(f"stage_{name}", paths.ANALYSIS / f"{name}.py")
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return mod
    return load


@pytest.fixture(scope="session")
def c_target(tmp_path_factory) -> Path:
    """The C reference rig target (``qcar/hardware/target/qcar_target.c``), built once per session."""
    from qcar.hardware import conformance

    cc = shutil.which(os.environ.get("CC", "cc"))
    if cc is None:
        pytest.skip("no C compiler (cc) on PATH: the C reference target cannot be built")
    out = tmp_path_factory.mktemp("qcar_target") / "qcar_target"
    source = Path(conformance.__file__).with_name("target") / "qcar_target.c"
    build = subprocess.run([cc, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", str(out),
                            str(source), "-lm"], capture_output=True, text=True, timeout=120)
    assert build.returncode == 0, build.stderr
    return out
