"""dvc.yaml's ``deps:`` and ``params:`` written from what each stage imports and reads.

A stage's code dependencies are its script (and any other Python source it
lists, such as the notebooks' jupytext sources) plus the transitive closure of
the :mod:`qcar` modules those import, found statically with :mod:`ast`:
``import qcar.a.b``, ``from qcar.a import b`` where ``b`` may be a submodule,
relative imports, and imports inside functions all count, as does every
package ``__init__`` on the way.  To these come the non-Python files the
modules read (:data:`MODULE_DATA`) and the stage's own data dependencies
(upstream results, recordings, templates), kept as dvc.yaml has them.

A stage's ``params:`` are the key paths of ``params.yaml`` and of the
transcription ``src/qcar/data/thesis.yaml`` it read on its last run, as
:mod:`qcar.repro.reads` recorded them in ``results/reads/<stage>.json`` (a
declared output of every stage that imports :mod:`qcar`).  The transcription
is therefore not a file dependency: DVC compares the values at the listed
keys, so one changed number reruns only the stages that read it.

Run from the repository root::

    python -m qcar.repro.pipeline --write   # rewrite dvc.yaml
    python -m qcar.repro.pipeline --check   # exit 1 and list what is out of date

The stage order, commands, outputs and comments of dvc.yaml are kept;
``foreach``/``matrix`` stages get the union of their items' reads.

Every output is declared ``persist: true``: DVC then leaves it in place
while the stage runs instead of deleting it first (which, with ``cache:
false``, nothing could undo), and the stage's process puts its new outputs in
place only when it ends successfully (:func:`qcar.repro.results.hold_outputs`).
So a failed stage leaves the committed outputs as they were, and DVC records
nothing for it: the next ``dvc repro`` runs it again.  DVC decides whether to
run a stage from its deps, params and outs' hashes, not from ``persist``, so an
unchanged pipeline still runs nothing and ``dvc repro --force`` still runs
every stage and replaces its outputs.

When an edit changes what a stage reads, ``dvc repro`` records the new reads;
``--write`` then declares them and ``dvc commit`` accepts the declaration
without a second run (the outputs were made with exactly those reads).
DVC compares parameter values, not text: an edit that keeps a number's value
but changes its printed digits (``1.0000`` to ``1.000``) reruns nothing.
"""

from __future__ import annotations

import ast
import shlex
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

import yaml

from qcar.repro import paths
from qcar.repro.reads import PARAMS_FILE, THESIS_FILE, normalise, read_file

__all__ = ["MODULE_DATA", "PACKAGE", "StageText", "imported_modules", "module_closure",
           "module_file", "stage_entry_points", "stage_deps", "stage_params", "stage_outs",
           "generate", "parse", "check", "main"]

#: The top-level package whose modules are followed.
PACKAGE = "qcar"

#: Non-Python files a module reads, as repository-relative globs.  The
#: transcription and params.yaml are absent on purpose: they are tracked
#: key by key as ``params:``.  ``test_pipeline`` checks that every module
#: building a path from its own location is listed here.
MODULE_DATA: dict[str, tuple[str, ...]] = {
    "qcar.hardware.config": ("src/qcar/hardware/rig.example.yaml",),
    "qcar.science.hinf_problems": ("tests/data/*.dat",),
    "qcar.science.thesis": (),     # data/thesis.yaml, as params
}

_STAGE_BODY_KEYS = ("cmd", "deps", "params", "outs")
_READS_DIR = "results/reads"


# ---------------------------------------------------------------------------
# the import graph


def module_file(name: str, src: Path) -> Path | None:
    """The source file of module ``name`` under ``src``, or None if there is none.

    Parameters
    ----------
    name : str
        Dotted module name, e.g. ``"qcar.science.norms"``.
    src : Path
        The folder holding the top-level package (``<root>/src``).

    Returns
    -------
    Path or None
        ``a/b.py`` or, for a package, ``a/b/__init__.py``.
    """
    base = src.joinpath(*name.split("."))
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _parents(name: str) -> list[str]:
    parts = name.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts) + 1)]


def imported_modules(path: Path, src: Path, module: str | None = None) -> set[str]:
    """The :data:`PACKAGE` modules that the file at ``path`` imports, anywhere in its body.

    Every package on a module's dotted path is included (importing
    ``qcar.a.b`` runs ``qcar/__init__.py`` and ``qcar/a/__init__.py``), and
    ``from qcar.a import b`` counts ``qcar.a.b`` when that is a module.

    Parameters
    ----------
    path : Path
        A Python source file.
    src : Path
        The folder holding the top-level package.
    module : str, optional
        The file's own dotted name, needed to resolve relative imports; a
        script outside the package has none.

    Returns
    -------
    set of str
        Dotted names of modules and packages that exist under ``src``.

    Raises
    ------
    ValueError
        If a relative import appears in a file given no ``module`` name.
    """
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found: set[str] = set()

    def add(name: str) -> None:
        if name.split(".")[0] != PACKAGE:
            return
        for parent in _parents(name):
            if module_file(parent, src) is not None:
                found.add(parent)

    is_package = path.name == "__init__.py"
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                add(alias.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if module is None:
                    raise ValueError(f"{path}: relative import outside a package")
                here = module.split(".") if is_package else module.split(".")[:-1]
                base_parts = here[: len(here) - (node.level - 1)]
                base = ".".join(base_parts + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            add(base)
            for alias in node.names:
                if alias.name != "*" and module_file(f"{base}.{alias.name}", src) is not None:
                    add(f"{base}.{alias.name}")
    return found


def module_closure(entry_points: Iterable[Path], src: Path) -> set[str]:
    """Every :data:`PACKAGE` module reachable by imports from the given files.

    Parameters
    ----------
    entry_points : iterable of Path
        Scripts (not themselves modules of the package).
    src : Path
        The folder holding the top-level package.

    Returns
    -------
    set of str
        Dotted module names.
    """
    todo: list[str] = []
    for script in entry_points:
        todo.extend(imported_modules(script, src))
    seen: set[str] = set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        file = module_file(name, src)
        if file is not None:
            todo.extend(imported_modules(file, src, name) - seen)
    return seen


# ---------------------------------------------------------------------------
# one stage


def _body(stage: dict[str, Any]) -> dict[str, Any]:
    """The mapping holding cmd/deps/params/outs (a foreach stage's ``do``)."""
    return stage["do"] if "foreach" in stage else stage


def _commands(body: dict[str, Any]) -> list[str]:
    cmd = body.get("cmd", [])
    return [cmd] if isinstance(cmd, str) else list(cmd)


def _entry(dep: Any) -> str:
    return dep if isinstance(dep, str) else next(iter(dep))


def stage_entry_points(name: str, stage: dict[str, Any], root: Path) -> list[str]:
    """The Python sources a stage runs: scripts named in ``cmd`` and ``.py`` files it lists as deps.

    Parameters
    ----------
    name : str
        The stage's name (for messages).
    stage : dict
        The stage's dvc.yaml entry.
    root : Path
        The repository root.

    Returns
    -------
    list of str
        Repository-relative paths, the command's scripts first.

    Raises
    ------
    ValueError
        If the command names no script (``python path.py`` or ``python -m module``),
        or a script that does not exist.
    """
    body = _body(stage)
    scripts: list[str] = []
    for cmd in _commands(body):
        words = shlex.split(cmd)
        for i, word in enumerate(words):
            if word.endswith(".py"):
                scripts.append(word)
            elif word == "-m" and i + 1 < len(words):
                file = module_file(words[i + 1], root / "src")
                if file is not None:
                    scripts.append(file.relative_to(root).as_posix())
    if not scripts:
        raise ValueError(f"stage {name!r}: its cmd names no Python script: {body.get('cmd')!r}")
    for script in scripts:
        if "${" not in script and not (root / script).is_file():
            raise ValueError(f"stage {name!r}: script {script!r} does not exist")
    listed = [_entry(d) for d in body.get("deps", [])]
    extra = [d for d in listed if d.endswith(".py") and not d.startswith("src/") and d not in scripts]
    return list(dict.fromkeys(scripts + extra))


def _generated(dep: str, root: Path) -> bool:
    """Whether a dep is one this module writes (library code or data a module reads)."""
    if dep == "src/qcar" or dep.startswith("src/qcar/"):
        return True
    return any(Path(dep).match(pattern) for globs in MODULE_DATA.values() for pattern in globs)


def stage_deps(name: str, stage: dict[str, Any], root: Path) -> list[str]:
    """A stage's ``deps:``: scripts, imported module files, the files they read, its data deps.

    Parameters
    ----------
    name : str
        The stage's name.
    stage : dict
        The stage's dvc.yaml entry (its data deps are kept in their order).
    root : Path
        The repository root.

    Returns
    -------
    list of str
        Repository-relative paths.
    """
    scripts = stage_entry_points(name, stage, root)
    src = root / "src"
    modules = module_closure([root / s for s in scripts if "${" not in s], src)
    files = sorted(module_file(m, src).relative_to(root).as_posix() for m in modules)  # type: ignore[union-attr]
    data = sorted({p.relative_to(root).as_posix()
                   for m in modules for pattern in MODULE_DATA.get(m, ()) for p in root.glob(pattern)})
    own = [_entry(d) for d in _body(stage).get("deps", [])]
    kept = [d for d in own if d not in scripts and not _generated(d, root)]
    return list(dict.fromkeys([scripts[0], *files, *data, *scripts[1:], *kept]))


def _reads_files(name: str, stage: dict[str, Any], root: Path) -> list[Path]:
    folder = root / _READS_DIR
    if "foreach" in stage or "matrix" in stage:
        return sorted(folder.glob(f"{name}@*.json"))
    path = folder / f"{name}.json"
    return [path] if path.exists() else []


def stage_params(name: str, stage: dict[str, Any], root: Path) -> list[Any] | None:
    """A stage's ``params:`` from its recorded reads; None when it has no reads file yet.

    Parameters
    ----------
    name : str
        The stage's name.
    stage : dict
        The stage's dvc.yaml entry (params of other files are kept).
    root : Path
        The repository root.

    Returns
    -------
    list or None
        ``params.yaml`` keys as plain entries, then
        ``{"src/qcar/data/thesis.yaml": [keys]}``; entries naming other
        params files are kept as they are.
    """
    files = _reads_files(name, stage, root)
    if not files:
        return None
    thesis_keys: set[str] = set()
    param_keys: set[str] = set()
    for file in files:
        got = read_file(file)
        param_keys.update(got.get(PARAMS_FILE, []))
        thesis_keys.update(got.get(THESIS_FILE, []))
    out: list[Any] = []
    params_keys = normalise(param_keys)
    out += [{PARAMS_FILE: None}] if params_keys == [""] else params_keys
    thesis_list = normalise(thesis_keys)
    if thesis_list:
        out.append({THESIS_FILE: None if thesis_list == [""] else thesis_list})
    for entry in _body(stage).get("params", []) or []:
        if isinstance(entry, dict) and not set(entry) & {PARAMS_FILE, THESIS_FILE}:
            out.append(entry)
    return out


def stage_outs(name: str, stage: dict[str, Any], records: bool = True) -> list[Any]:
    """A stage's ``outs:``, with its reads file added if it is not listed yet.

    Parameters
    ----------
    name : str
        The stage's name.
    stage : dict
        The stage's dvc.yaml entry.
    records : bool
        Whether the stage imports the package, so that its run writes a reads
        file (one that does not gets none).

    Returns
    -------
    list
        The outputs in their order, ``results/reads/<stage>.json`` (or
        ``<stage>@${key}.json`` for a foreach/matrix stage) last, each
        declared ``persist: true``.
    """
    outs = list(_body(stage).get("outs", []) or [])
    key = f"{name}@${{key}}" if ("foreach" in stage or "matrix" in stage) else name
    reads = f"{_READS_DIR}/{key}.json"
    outs = [o for o in outs if records or _entry(o) != reads]
    if records and reads not in [_entry(o) for o in outs]:
        outs.append({reads: {"cache": False}})
    return [_persistent(o) for o in outs]


def _persistent(out: Any) -> dict[str, Any]:
    """An ``outs:`` entry with ``persist: true`` (see the module docstring)."""
    path = _entry(out)
    flags = {} if isinstance(out, str) else dict(out[path] or {})
    flags["persist"] = True
    return {path: flags}


# ---------------------------------------------------------------------------
# dvc.yaml as text


@dataclass
class StageText:
    """One stage of dvc.yaml with the comment lines written above it.

    Attributes
    ----------
    name : str
        The stage's name.
    stage : dict
        Its parsed entry.
    comments : list of str
        The comment lines directly above it, as written.
    """

    name: str
    stage: dict[str, Any]
    comments: list[str]


def parse(text: str) -> tuple[str, list[StageText], str]:
    """Split dvc.yaml into the text up to ``stages:``, its stages with their comments, and what follows.

    Parameters
    ----------
    text : str
        dvc.yaml's contents.

    Returns
    -------
    head : str
        Everything before the ``stages:`` line (top comments, ``vars``).
    stages : list of StageText
        In file order.
    tail : str
        The top-level sections after the stages (``plots:``, with the
        comments above them), kept as written; empty if there are none.

    Raises
    ------
    ValueError
        If there is no top-level ``stages:`` mapping, or a stage's body holds
        comments (which would be lost).
    """
    data = yaml.safe_load(text) or {}
    if not isinstance(data.get("stages"), dict):
        raise ValueError("dvc.yaml has no 'stages:' mapping")
    lines = text.splitlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.rstrip() == "stages:")
    except StopIteration:
        raise ValueError("dvc.yaml: 'stages:' must be a top-level line of its own") from None
    head = "\n".join(lines[:start])
    # The stages end at the next top-level key; the column-0 comments right above it go with it.
    end = next((i for i in range(start + 1, len(lines)) if lines[i][:1] not in ("", " ", "#")), len(lines))
    tail_start = end
    while tail_start > start + 1 and lines[tail_start - 1].startswith("#"):
        tail_start -= 1
    tail = "\n".join(lines[tail_start:]).strip("\n")
    comments: dict[str, list[str]] = {}
    pending: list[str] = []
    for line in lines[start + 1:tail_start]:
        stripped = line.strip()
        if line.startswith("  #"):
            pending.append(line.rstrip())
        elif line.startswith("  ") and not line.startswith("   ") and stripped.endswith(":"):
            comments[stripped[:-1].strip("'\"")] = pending
            pending = []
        elif stripped.startswith("#"):
            raise ValueError(f"dvc.yaml: a comment inside a stage would be lost: {line.strip()!r}")
        elif stripped:
            pending = []
    stages = [StageText(name, stage, comments.get(name, [])) for name, stage in data["stages"].items()]
    return head, stages, tail


def _scalar(value: Any) -> str:
    dumped = yaml.safe_dump(value, width=10**6, allow_unicode=True)
    return dumped.removesuffix("\n").removesuffix("\n...").strip()


def _flow(mapping: dict[str, Any]) -> str:
    return "{" + ", ".join(f"{k}: {_scalar(v)}" for k, v in mapping.items()) + "}"


def _list_lines(key: str, items: list[Any], indent: str) -> list[str]:
    out = [f"{indent}{key}:"]
    for item in items:
        if isinstance(item, str):
            out.append(f"{indent}  - {_scalar(item)}")
            continue
        (path, value), = item.items()
        if value is None:
            out.append(f"{indent}  - {_scalar(path)}:")
        elif isinstance(value, dict):
            out.append(f"{indent}  - {_scalar(path)}: {_flow(value)}")
        else:
            out.append(f"{indent}  - {_scalar(path)}:")
            out += [f"{indent}      - {_scalar(v)}" for v in value]
    return out


def _other_lines(key: str, value: Any, indent: str) -> list[str]:
    if not isinstance(value, (dict, list)):
        return [f"{indent}{key}: {_scalar(value)}"]
    dumped = yaml.safe_dump({key: value}, default_flow_style=None, sort_keys=False, width=10**6)
    return [indent + line for line in dumped.rstrip("\n").splitlines()]


def _body_lines(body: dict[str, Any], indent: str) -> list[str]:
    out: list[str] = []
    for key in ("cmd", "wdir", "desc"):
        if key in body:
            out += _other_lines(key, body[key], indent)
    for key in ("deps", "params", "outs"):
        if body.get(key):
            out += _list_lines(key, body[key], indent)
    for key, value in body.items():
        if key not in ("cmd", "wdir", "desc", "deps", "params", "outs"):
            out += _other_lines(key, value, indent)
    return out


def _stage_lines(item: StageText) -> list[str]:
    out = [*item.comments, f"  {item.name}:"]
    stage = item.stage
    for key in ("foreach", "matrix"):
        if key in stage:
            out += _other_lines(key, stage[key], "    ")
    if "foreach" in stage:
        out.append("    do:")
        out += _body_lines(stage["do"], "      ")
        rest = {k: v for k, v in stage.items() if k not in ("foreach", "do")}
    else:
        out += _body_lines({k: v for k, v in stage.items() if k != "matrix"}, "    ")
        rest = {}
    for key, value in rest.items():
        out += _other_lines(key, value, "    ")
    return out


def _updated(item: StageText, root: Path) -> StageText:
    stage = {k: v for k, v in item.stage.items()}
    body = dict(_body(stage))
    body["deps"] = stage_deps(item.name, item.stage, root)
    params = stage_params(item.name, item.stage, root)
    if params is not None:
        body["params"] = params
    elif "params" in body:
        body["params"] = body["params"]
    records = any(d.startswith(f"src/{PACKAGE}/") for d in body["deps"])
    body["outs"] = stage_outs(item.name, item.stage, records)
    ordered = {k: body[k] for k in _STAGE_BODY_KEYS if k in body}
    ordered.update({k: v for k, v in body.items() if k not in ordered})
    if "foreach" in stage:
        stage["do"] = ordered
    else:
        stage = {**({"matrix": stage["matrix"]} if "matrix" in stage else {}), **ordered}
    return StageText(item.name, stage, item.comments)


def generate(root: Path | None = None) -> str:
    """dvc.yaml as it should be: every stage's deps, params and reads output brought up to date.

    Parameters
    ----------
    root : Path, optional
        The repository root; :data:`qcar.repro.paths.ROOT` by default.

    Returns
    -------
    str
        The new dvc.yaml text.
    """
    root = paths.ROOT if root is None else root
    head, stages, tail = parse((root / "dvc.yaml").read_text(encoding="utf-8"))
    blocks = ["\n".join(_stage_lines(_updated(item, root))) for item in stages]
    text = (head + "\n" if head else "") + "stages:\n" + "\n\n".join(blocks) + "\n"
    return text + ("\n" + tail + "\n" if tail else "")


def _as_set(items: list[Any] | None) -> set[str]:
    out: set[str] = set()
    for item in items or []:
        if isinstance(item, str):
            out.add(f"{PARAMS_FILE}:{item}")
        else:
            (path, value), = item.items()
            if isinstance(value, list):
                out.update(f"{path}:{v}" for v in value)
            else:
                out.add(f"{path}:" if value is None or not isinstance(value, dict) else path)
    return out


def check(root: Path | None = None) -> list[str]:
    """What in dvc.yaml disagrees with the stages' imports and recorded reads.

    Parameters
    ----------
    root : Path, optional
        The repository root; :data:`qcar.repro.paths.ROOT` by default.

    Returns
    -------
    list of str
        One line per stage and field that differs, naming what is missing
        and what is extra; empty when dvc.yaml is up to date.
    """
    root = paths.ROOT if root is None else root
    _, stages, _ = parse((root / "dvc.yaml").read_text(encoding="utf-8"))
    problems = []
    for item in stages:
        want = _updated(item, root)
        have_body, want_body = _body(item.stage), _body(want.stage)
        if stage_params(item.name, item.stage, root) is None:
            problems.append(f"{item.name}: no recorded reads in {_READS_DIR}/ (run the stage)")
        for key in ("deps", "params", "outs"):
            have = _as_set(have_body.get(key)) if key == "params" else {_entry(d) for d in have_body.get(key) or []}
            need = _as_set(want_body.get(key)) if key == "params" else {_entry(d) for d in want_body.get(key) or []}
            if have != need:
                problems.append(f"{item.name}: {key} missing {sorted(need - have)}, extra {sorted(have - need)}")
        deleted = [_entry(o) for o in have_body.get("outs") or []
                   if isinstance(o, str) or not (o[_entry(o)] or {}).get("persist")]
        if deleted:
            problems.append(f"{item.name}: outs not declared persist: true (DVC would delete them before the stage "
                            f"runs): {deleted}")
    return problems


def main(argv: list[str] | None = None) -> int:
    """``--write`` rewrites dvc.yaml; ``--check`` lists what is out of date and returns 1 if anything is.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (``sys.argv[1:]`` by default).

    Returns
    -------
    int
        The exit status.

    Raises
    ------
    SystemExit
        With a usage message for anything but one of the two flags.
    """
    args = sys.argv[1:] if argv is None else argv
    if args == ["--write"]:
        target = paths.ROOT / "dvc.yaml"
        target.write_text(generate(), encoding="utf-8")
        print(f"wrote {target.relative_to(paths.ROOT)}")
        return 0
    if args == ["--check"]:
        problems = check()
        print("\n".join(problems) if problems else "dvc.yaml is up to date")
        return 1 if problems else 0
    raise SystemExit("usage: python -m qcar.repro.pipeline --write | --check")


if __name__ == "__main__":
    sys.exit(main())
