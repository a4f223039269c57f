"""Shared fixtures."""

from __future__ import annotations

import importlib.util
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
