"""The layers of :mod:`qcar` import only downwards, and the core runs without the reproduction extras.

Layers, lowest first: ``science`` <- ``sim`` <- ``hardware`` <- ``repro``;
``cli`` (with ``__main__``) is the application on top.  A layer may import the
layers below it, never one above; nothing in the library imports the
application (``qcar.cli``) but ``qcar.__main__``.

Three views of the same rule, since each misses what the others see:

* at run time: a fresh interpreter imports every module of a layer and
  ``sys.modules`` must then hold no module of a higher layer;
* statically: every ``import`` statement of a layer's files, including those
  inside functions (a lazy import is a dependency all the same), names no
  module of a higher layer;
* packaging: with the reproduction extras made unimportable, every module of
  the core (science, sim, hardware, the cli) imports and ``python -m qcar
  --help`` runs; ``pyproject.toml``'s core dependencies hold none of the
  extras, and every third-party import of a layer is a declared dependency.
"""

from __future__ import annotations

import ast
import functools
import importlib.metadata as md
import json
import os
import re
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement

import qcar

PACKAGE = Path(qcar.__file__).parent
SRC = PACKAGE.parent
PYPROJECT = SRC.parent / "pyproject.toml"

ORDER = {"science": 0, "sim": 1, "hardware": 2, "repro": 3, "cli": 4}
LAYERS = tuple(ORDER)
CORE = ("science", "sim", "hardware", "cli")
# Named here as well as read off pyproject's extra, so that the blocking test
# cannot pass by blocking nothing if the extra were emptied or renamed.
REPRO_IMPORTS = ("nbclient", "nbformat", "ipykernel", "markdown_it", "mdit_py_plugins", "pygments", "jupytext")
# Imported only where present and skipped with a message otherwise (none at present).
OPTIONAL_IMPORTS: set[str] = set()


def layer_of(module: str) -> str | None:
    """The layer of a ``qcar`` module name (None for the root package and non-qcar names)."""
    parts = module.split(".")
    if parts[0] != "qcar" or len(parts) < 2:
        return None
    if parts[1] in ("cli", "__main__"):
        return "cli"
    return parts[1] if parts[1] in ORDER else None


def forbidden(layer: str) -> set[str]:
    """The layers ``layer`` must not import: every layer above it (the cli is above all)."""
    return {other for other, rank in ORDER.items() if rank > ORDER[layer]}


def files_of(layer: str) -> list[Path]:
    if layer == "cli":
        return [PACKAGE / "cli.py", PACKAGE / "__main__.py"]
    return sorted((PACKAGE / layer).rglob("*.py"))


def module_name(path: Path) -> str:
    rel = path.relative_to(SRC).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imported_names(path: Path, text: str | None = None) -> list[tuple[int, str, ast.stmt]]:
    """(line, module name, statement) of every import in a file, nested ones included.

    ``from a.b import c`` yields ``a.b`` and ``a.b.c`` (``c`` may be a
    module); relative imports are made absolute.  ``text``: the file's text
    (read from ``path`` when None).
    """
    text = path.read_text(encoding="utf-8") if text is None else text
    tree = ast.parse(text, filename=str(path))
    here = module_name(path)
    package = here if path.name == "__init__.py" else here.rpartition(".")[0]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name, node) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            out.append((node.lineno, mod, node))
            out += [(node.lineno, f"{mod}.{a.name}", node) for a in node.names if a.name != "*"]
    return out


def _python(code: str, *args: str, timeout_s: float = 300) -> subprocess.CompletedProcess:
    """Run ``code`` in a fresh interpreter that imports this checkout's qcar."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(SRC), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep))
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, env=env,
                          cwd=SRC.parent, timeout=timeout_s)


# Imports every module of the layers given as arguments (walking the packages
# as pkgutil does, import errors reported, not skipped) and prints, as JSON,
# the modules imported, the import failures and the qcar modules then loaded.
IMPORT_ALL = textwrap.dedent("""
    import importlib, json, pkgutil, sys, traceback

    def onerror(name):
        raise

    names, failures = [], {}
    for layer in sys.argv[1:]:
        if layer == "cli":
            names.append("qcar.cli")
            continue
        pkg = importlib.import_module("qcar." + layer)
        names.append(pkg.__name__)
        names += [m.name for m in pkgutil.walk_packages(pkg.__path__, prefix=pkg.__name__ + ".", onerror=onerror)]
    for name in names:
        try:
            importlib.import_module(name)
        except Exception as exc:
            failures[name] = "".join(traceback.format_exception_only(exc)).strip()
    loaded = sorted(m for m in sys.modules if m == "qcar" or m.startswith("qcar."))
    print(json.dumps({"imported": names, "failures": failures, "loaded": loaded}))
""")


def _run_import_all(layers: tuple[str, ...], prelude: str = "") -> dict:
    proc = _python(prelude + IMPORT_ALL, *layers)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


# --- (a) the layer rule ---------------------------------------------------------------------------

@pytest.mark.parametrize("layer", LAYERS)
def test_importing_a_layer_loads_no_module_of_a_higher_layer(layer: str) -> None:
    found = _run_import_all((layer,))
    assert not found["failures"], found["failures"]
    assert len(found["imported"]) >= (1 if layer == "cli" else 2), found["imported"]   # the walk found modules
    higher = [m for m in found["loaded"] if layer_of(m) in forbidden(layer)]
    assert not higher, f"importing qcar.{layer} loads modules of higher layers: {higher}"


@pytest.mark.parametrize("layer", [layer for layer in LAYERS if forbidden(layer)])
def test_no_import_statement_of_a_layer_reaches_a_higher_layer(layer: str) -> None:
    files = files_of(layer)
    assert files
    bad: dict[str, list[str]] = {}
    for p in files:
        for line, name, _ in imported_names(p):
            if layer_of(name) in forbidden(layer) and not (p.name == "__main__.py" and name.startswith("qcar.cli")):
                bad.setdefault(f"{p.relative_to(SRC)}:{line}", []).append(name)
    assert not bad, "imports of higher layers (lazy ones included):\n" + \
        "\n".join(f"{where}: {', '.join(names)}" for where, names in sorted(bad.items()))


def test_the_static_check_sees_lazy_and_relative_imports() -> None:
    """The parser on a hand-written module of qcar.sim: a nested import, ``from qcar import X``, a relative one."""
    text = ("import numpy\n"
            "from qcar import repro\n"
            "def f():\n"
            "    from ..hardware import config\n"
            "    import qcar.cli\n")
    names = [n for _, n, _ in imported_names(PACKAGE / "sim" / "probe.py", text)]
    assert names == ["numpy", "qcar", "qcar.repro", "qcar.hardware", "qcar.hardware.config", "qcar.cli"], names
    assert {layer_of(n) for n in names} & forbidden("sim") == {"repro", "hardware", "cli"}
    assert forbidden("science") == {"sim", "hardware", "repro", "cli"} and forbidden("cli") == set()


# --- (b), (c) the core without the reproduction extras ----------------------------------------------

def _norm(dist: str) -> str:
    return re.sub(r"[-_.]+", "-", dist).lower()


def _pyproject() -> dict:
    with open(PYPROJECT, "rb") as fh:
        return tomllib.load(fh)["project"]


def _closure(requirements: list[str]) -> set[str]:
    """The installed distributions these requirements pull in, transitively (no extras of theirs)."""
    seen: set[str] = set()
    todo = [Requirement(r) for r in requirements]
    while todo:
        req = todo.pop()
        if req.marker is not None and not req.marker.evaluate({"extra": ""}):
            continue
        name = _norm(req.name)
        if name in seen:
            continue
        try:
            requires = md.requires(req.name) or []
        except md.PackageNotFoundError:
            continue
        seen.add(name)
        todo += [Requirement(r) for r in requires]
    return seen


@functools.cache
def _owners() -> dict[str, list[str]]:
    return md.packages_distributions()


def _top_level_of(dists: set[str]) -> set[str]:
    return {top for top, owners in _owners().items() if any(_norm(d) in dists for d in owners)}


def blocked_modules() -> set[str]:
    """Top-level modules only the ``repro`` extra brings: its distributions (and theirs) not in the core's closure.

    A distribution the core's own dependencies require (python-control
    requires matplotlib, which requires pillow) is installed with the core,
    so it is not made unimportable.
    """
    project = _pyproject()
    only_repro = _closure(project["optional-dependencies"]["repro"]) - _closure(project["dependencies"])
    return (_top_level_of(only_repro) | set(REPRO_IMPORTS)) - _top_level_of(_closure(project["dependencies"]))


BLOCKER = textwrap.dedent("""
    import importlib.abc, sys
    BLOCKED = set({blocked!r})

    class _NoExtras(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name.partition(".")[0] in BLOCKED:
                raise ModuleNotFoundError(f"No module named {{name!r}} (a reproduction extra, made unimportable)",
                                          name=name)
            return None

    sys.meta_path.insert(0, _NoExtras())
    for _m in BLOCKED:
        try:
            __import__(_m)
        except ModuleNotFoundError:
            pass
        else:
            raise SystemExit(f"{{_m}} is importable despite the blocker")
""")


def test_the_blocker_blocks_the_notebook_and_report_tooling() -> None:
    blocked = blocked_modules()
    assert set(REPRO_IMPORTS) <= blocked
    proc = _python(BLOCKER.format(blocked=sorted(blocked)) +
                   "from qcar.repro.report import document\ndocument._markdown()\n")
    assert proc.returncode != 0 and "made unimportable" in proc.stderr, proc.stderr


def test_the_core_imports_and_runs_without_the_reproduction_extras() -> None:
    blocker = BLOCKER.format(blocked=sorted(blocked_modules()))
    found = _run_import_all(CORE, prelude=blocker)
    assert len(found["imported"]) > 20, found["imported"]
    assert not found["failures"], "without the repro extra these modules do not import:\n" + \
        "\n".join(f"{k}: {v}" for k, v in found["failures"].items())
    proc = _python(blocker + "import runpy, sys\nsys.argv = ['qcar', '--help']\n"
                   "runpy.run_module('qcar', run_name='__main__', alter_sys=True)\n")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("usage:"), proc.stdout


def test_core_dependencies_hold_none_of_the_extras() -> None:
    project = _pyproject()
    core = {_norm(Requirement(r).name) for r in project["dependencies"]}
    extras = project["optional-dependencies"]
    assert {"repro", "dev"} <= set(extras)
    for name, reqs in extras.items():
        overlap = core & {_norm(Requirement(r).name) for r in reqs}
        assert not overlap, f"core dependencies also in the extra {name!r}: {sorted(overlap)}"
    assert not core & {"nbclient", "nbformat", "ipykernel", "markdown-it-py", "mdit-py-plugins", "pygments",
                       "pillow", "jupytext", "matplotlib"}, sorted(core)


@pytest.mark.parametrize("layer", LAYERS)
def test_every_third_party_import_of_a_layer_is_a_declared_dependency(layer: str) -> None:
    """Core layers import only the core's dependencies (and theirs); repro also the ``repro`` extra's."""
    project = _pyproject()
    reqs = list(project["dependencies"])
    if layer == "repro":
        reqs += project["optional-dependencies"]["repro"]
    allowed = _top_level_of(_closure(reqs))
    undeclared = set()
    for path in files_of(layer):
        for line, name, node in imported_names(path):
            if isinstance(node, ast.ImportFrom) and name != (node.module or ""):
                continue            # ``from a import b``: the module is ``a``
            top = name.partition(".")[0]
            if top in sys.stdlib_module_names or top in ("qcar", "__future__") or top in OPTIONAL_IMPORTS:
                continue
            if top not in allowed:
                undeclared.add(f"{path.relative_to(SRC)}:{line}: {top}")
    assert not undeclared, "imports of packages the layer's dependencies do not declare:\n" + \
        "\n".join(sorted(undeclared))
