"""Every public name is declared and documented (numpydoc), as python-control's ``docstrings_test.py``.

For each module of :mod:`qcar`:

* ``__all__`` exists and every name in it is defined;
* every public function and method of a public class (those in ``__all__``)
  has a docstring whose ``Parameters`` section names each of its parameters
  (``*args``/``**kwargs`` as written), a ``Returns`` (or ``Yields``) section
  when it returns a value, and a ``Raises`` section naming each exception
  class its own body raises;
* a class's constructor parameters (its ``__init__``, or a dataclass's
  fields) are documented in the class docstring (``Parameters`` or
  ``Attributes``) or in ``__init__``'s.

The checker reads the source with :mod:`ast` (what a function raises or
returns is what its own body says, not what it calls), so it is independent of
how the docstrings are rendered.  The parser is tested on a hand-written
counterexample below, so the test cannot pass by finding nothing.
"""

from __future__ import annotations

import ast
import dataclasses
import importlib
import inspect
import pkgutil
import re
import textwrap
from typing import Any, Callable, Iterator

import pytest

import qcar

SECTION = re.compile(r"^(?P<name>[A-Z][A-Za-z ]+)\n-{3,}\s*$", re.M)


def sections(doc: str | None) -> dict[str, str]:
    """The numpydoc sections of a docstring, by title."""
    if not doc:
        return {}
    doc = inspect.cleandoc(doc)
    found = list(SECTION.finditer(doc))
    out = {}
    for i, m in enumerate(found):
        end = found[i + 1].start() if i + 1 < len(found) else len(doc)
        out[m.group("name").strip()] = doc[m.end():end]
    return out


def documented_names(body: str) -> set[str]:
    """Parameter names listed in a Parameters/Attributes section body (``a, b : int`` lists two)."""
    names: set[str] = set()
    for line in body.splitlines():
        if not line or line[0].isspace():
            continue
        head = line.split(" : ")[0].strip() if " : " in line else line.strip()
        for part in head.split(","):
            part = part.strip()
            if re.fullmatch(r"\*{0,2}[A-Za-z_][A-Za-z_0-9]*", part):
                names.add(part)
    return names


def signature_names(fn: Callable[..., Any]) -> list[str]:
    names = []
    for p in inspect.signature(fn).parameters.values():
        if p.name in ("self", "cls"):
            continue
        prefix = {p.VAR_POSITIONAL: "*", p.VAR_KEYWORD: "**"}.get(p.kind, "")
        names.append(prefix + p.name)
    return names


def _own_body(fn: Callable[..., Any]) -> ast.FunctionDef | None:
    try:
        src = textwrap.dedent(inspect.getsource(fn))
    except (OSError, TypeError):
        return None
    tree = ast.parse(src)
    node = tree.body[0]
    return node if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) else None


def _walk_own(node: ast.AST) -> Iterator[ast.AST]:
    """Nodes of a function's own body, not of functions or classes nested in it."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
            continue
        yield child
        yield from _walk_own(child)


def returns_value(node: ast.FunctionDef) -> bool:
    if node.returns is not None and ast.unparse(node.returns) in ("None", "NoReturn", "Never"):
        return False
    return any(isinstance(n, ast.Return) and n.value is not None and
               not (isinstance(n.value, ast.Constant) and n.value.value is None) for n in _walk_own(node))


def yields(node: ast.FunctionDef) -> bool:
    return any(isinstance(n, (ast.Yield, ast.YieldFrom)) for n in _walk_own(node))


def raised(node: ast.FunctionDef) -> set[str]:
    """Names of the exception classes a function's own body raises (``raise X(...)``, ``raise X``)."""
    out = set()
    for n in _walk_own(node):
        if isinstance(n, ast.Raise) and n.exc is not None:
            exc = n.exc.func if isinstance(n.exc, ast.Call) else n.exc
            name = ast.unparse(exc).split(".")[-1]
            if name[:1].isupper():          # a class, not a caught instance re-raised by name
                out.add(name)
    return out


def problems_of_function(fn: Callable[..., Any], where: str, *, is_property: bool = False) -> list[str]:
    doc = inspect.getdoc(fn)
    if not doc:
        return [f"{where}: no docstring"]
    secs = sections(doc)
    out = []
    node = _own_body(fn)
    if not is_property:
        missing = [n for n in signature_names(fn) if n not in documented_names(secs.get("Parameters", ""))]
        if missing:
            out.append(f"{where}: parameters not in its Parameters section: {missing}")
    if node is not None:
        if not is_property and returns_value(node) and not yields(node) and "Returns" not in secs:
            out.append(f"{where}: returns a value but has no Returns section")
        if yields(node) and "Yields" not in secs and "Returns" not in secs:
            out.append(f"{where}: yields but has no Yields section")
        undocumented = sorted(e for e in raised(node) if e not in secs.get("Raises", ""))
        if undocumented:
            out.append(f"{where}: raises {undocumented} not named in a Raises section")
    return out


def problems_of_class(cls: type, where: str) -> list[str]:
    doc = inspect.getdoc(cls)
    if not doc:
        return [f"{where}: no docstring"]
    out = []
    secs = sections(doc)
    listed = documented_names(secs.get("Parameters", "")) | documented_names(secs.get("Attributes", ""))
    init = cls.__dict__.get("__init__")
    if dataclasses.is_dataclass(cls):
        ctor = [f.name for f in dataclasses.fields(cls) if f.init]
        ctor_doc = listed
    elif init is not None and not _is_protocol(cls):
        ctor = signature_names(init)
        ctor_doc = listed | documented_names(sections(inspect.getdoc(init)).get("Parameters", ""))
    else:
        ctor, ctor_doc = [], set()
    missing = [n for n in ctor if n not in ctor_doc]
    if missing:
        out.append(f"{where}: constructor parameters not documented: {missing}")
    if not issubclass(cls, BaseException):
        for name, member in vars(cls).items():
            if name.startswith("_"):
                continue
            if isinstance(member, property):
                if member.fget is not None and not inspect.getdoc(member.fget):
                    out.append(f"{where}.{name}: property without a docstring")
                continue
            fn = member.__func__ if isinstance(member, (staticmethod, classmethod)) else member
            if inspect.isfunction(fn):
                out.extend(problems_of_function(fn, f"{where}.{name}"))
    return out


def _is_protocol(cls: type) -> bool:
    return bool(getattr(cls, "_is_protocol", False))


def modules() -> list[str]:
    names = [qcar.__name__]
    names += [m.name for m in pkgutil.walk_packages(qcar.__path__, prefix="qcar.")]
    return sorted(n for n in names if not n.endswith("__main__"))


def module_problems(name: str) -> list[str]:
    mod = importlib.import_module(name)
    if not hasattr(mod, "__all__"):
        return [f"{name}: no __all__"]
    out = []
    for public in mod.__all__:
        if not hasattr(mod, public):
            out.append(f"{name}.__all__ lists {public!r}, which the module does not define")
            continue
        obj = getattr(mod, public)
        if inspect.ismodule(obj):
            continue
        if getattr(obj, "__module__", name) != name:
            continue            # re-exported: checked where it is defined
        where = f"{name}.{public}"
        if inspect.isclass(obj):
            out.extend(problems_of_class(obj, where))
        elif inspect.isfunction(obj):
            out.extend(problems_of_function(obj, where))
    undeclared = sorted(n for n, v in vars(mod).items()
                        if not n.startswith("_") and (inspect.isfunction(v) or inspect.isclass(v))
                        and getattr(v, "__module__", None) == name and n not in mod.__all__)
    if undeclared:
        out.append(f"{name}: public names defined here but not in __all__ (make them private or declare them): "
                   f"{undeclared}")
    return out


@pytest.mark.parametrize("name", modules())
def test_module_declares_and_documents_its_public_names(name: str) -> None:
    found = module_problems(name)
    assert not found, f"{len(found)} problem(s):\n" + "\n".join(found)


def test_package_docstring_lists_every_module() -> None:
    doc = qcar.__doc__ or ""
    missing = [n for n in modules() if n != "qcar" and n.split(".", 1)[1] not in doc]
    assert not missing, f"qcar/__init__.py's module list misses {missing}"


# --- the checker itself, on known good and bad docstrings --------------------------------------------

def _bad(x: int, *args: Any, flag: bool = False) -> int:
    """Does something.

    Parameters
    ----------
    x : int
        A number.
    """
    if flag:
        raise ValueError("no")
    return x


def _good(x: int, y: int, *args: Any, flag: bool = False) -> int:
    """Does something.

    Parameters
    ----------
    x, y : int
        Numbers.
    *args : Any
        More.
    flag : bool
        Whether to raise.

    Returns
    -------
    int
        ``x``.

    Raises
    ------
    ValueError
        If ``flag``.
    """
    if flag:
        raise ValueError("no")
    return x


def test_checker_finds_the_missing_parameters_returns_and_raises() -> None:
    found = problems_of_function(_bad, "_bad")
    assert any("['*args', 'flag']" in p for p in found), found
    assert any("no Returns section" in p for p in found), found
    assert any("['ValueError']" in p for p in found), found
    assert problems_of_function(_good, "_good") == []


def test_checker_reads_dataclass_fields_as_constructor_parameters() -> None:
    @dataclasses.dataclass
    class Point:
        """A point.

        Attributes
        ----------
        x : float
            Abscissa.
        """

        x: float
        y: float

    assert problems_of_class(Point, "Point") == ["Point: constructor parameters not documented: ['y']"]
