"""The report's placeholders ``{{ KIND:KEY | FORMAT }}``: finding them, resolving inline ones, formatting.

Inline kinds (``| FORMAT`` is an optional Python format spec applied to
numbers, element-wise to lists; ``range SPEC`` writes a pair as ``a–b``):

``r:STAGE:PATH``
    ``values.PATH`` of ``results/STAGE.json`` (a ``{value, note}`` leaf gives
    its value; ``PATH.note`` its note; list indices allowed).
``claim:ID:FIELD``
    a field of claim ``ID`` in ``results/claims.json`` (``verdict`` when
    omitted; ``thesis`` and ``reproduced`` are short for ``thesis_value`` and
    ``reproduced_value``).
``count:VERDICT``
    how many claims have that verdict (``count:total``: all).
``thesis:PATH``
    a number of the thesis, from ``src/qcar/data/thesis.yaml`` (``qcar.science.thesis``).
``params:PATH``
    a pipeline parameter from ``params.yaml``.
``caption:N``
    the thesis's caption of its Figure N (``thesis.yaml: captions``).
``version:DIST``
    the installed version of a distribution (``version:python``: the interpreter).
``calc:EXPR``
    arithmetic (``+ - * / **``, ``abs``, ``min``, ``max``, ``[i]``) over
    bracketed placeholders, e.g. ``{{ calc: [r:s:a] / [thesis:b] - 1 | .1% }}``.

The block kinds (:data:`BLOCK_KINDS`) are rendered by
:mod:`qcar.repro.report.blocks`.

Examples
--------
>>> fmt(0.4534354851, ".2f"), fmt("inf", ".4g"), fmt([1.0, 2.5], ".2g"), fmt([4, 8], "range g"), fmt(True, "")
('0.45', '∞', '[1, 2.5]', '4–8', 'yes')
>>> calc("[a] * 2 + abs(-1)", {"a": 3})
7
>>> split_placeholder("r:s:x | .3g"), placeholders("a\\n{{ r:s:x }} {{ thesis:y }}")
(('r:s:x', '.3g'), [(2, 'r:s:x'), (2, 'thesis:y')])
"""

from __future__ import annotations

import ast
import math
import operator
import re
from typing import Any

from qcar.repro import claims, results
from qcar.repro.report.sources import Sources, caption, installed_version, lookup

from qcar.science import thesis

__all__ = ["BLOCK_KINDS", "FIELD_ALIASES", "INLINE_KINDS", "PLACEHOLDER", "REF", "ReportError", "calc", "fmt",
           "placeholders", "referenced_files", "resolve", "split_placeholder"]

PLACEHOLDER = re.compile(r"\{\{\s*(.+?)\s*\}\}", re.S)
REF = re.compile(r"\[([a-z]+:[^\[\]]+)\]")
BLOCK_KINDS = ("table", "figure")
INLINE_KINDS = ("r", "claim", "count", "thesis", "params", "caption", "version", "calc")
FIELD_ALIASES = {"thesis": "thesis_value", "reproduced": "reproduced_value"}


class ReportError(ValueError):
    """A placeholder that does not resolve (the message names the key, the file and the line)."""


def fmt(value: Any, spec: str = "") -> str:
    """A value as text: numbers with ``spec``, ``inf`` as ∞, lists element-wise, booleans yes/no.

    Parameters
    ----------
    value : Any
        A number, ``"inf"``/``"-inf"`` (the JSON encoding of infinities), a
        string, a boolean, None, or a list or tuple of those.
    spec : str
        A Python format spec for numbers (``.3g``); ``range SPEC`` writes a
        list as ``a–b``; empty: ``str`` for integers, ``.6g`` for floats.

    Returns
    -------
    str
        The text (None is ``—``).
    """
    if isinstance(value, bool):
        return "yes" if value else "no"
    if value is None:
        return "—"
    if isinstance(value, (list, tuple)):
        if spec.startswith("range"):   # [a, b] -> "a–b"
            return "–".join(fmt(v, spec[5:].strip()) for v in value)
        return "[" + ", ".join(fmt(v, spec) for v in value) + "]"
    if isinstance(value, str):
        if value in ("inf", "-inf"):
            return "∞" if value == "inf" else "-∞"
        return value
    if isinstance(value, (int, float)):
        if isinstance(value, float) and math.isinf(value):
            return "∞" if value > 0 else "-∞"
        if not spec:
            return str(value) if isinstance(value, int) else f"{value:.6g}"
        return format(value, spec)
    return str(value)


_BINOPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow}
_UNOPS = {ast.USub: operator.neg, ast.UAdd: operator.pos}
_FUNCS = {"abs": abs, "min": min, "max": max, "len": len}


def calc(expr: str, refs: dict[str, Any]) -> Any:
    """Evaluate ``expr`` whose ``[name]`` parts are looked up in ``refs`` (arithmetic only).

    Parameters
    ----------
    expr : str
        The expression: numbers, ``[name]`` references, ``+ - * / **``,
        unary ``-``/``+``, ``abs``, ``min``, ``max``, ``len``, indexing, lists.
    refs : dict
        The value of each bracketed name (``"inf"`` strings are read as floats).

    Returns
    -------
    Any
        The value of the expression.

    Raises
    ------
    ValueError
        If the expression holds anything else (names, attributes, other calls).
    """
    names: dict[str, Any] = {}

    def sub(m: re.Match) -> str:
        key = f"_v{len(names)}"
        names[key] = refs[m.group(1)]
        return key

    tree = ast.parse(re.sub(r"\[([^\[\]]+)\]", sub, expr).strip(), mode="eval")

    def ev(node: ast.AST) -> Any:
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return node.value
        if isinstance(node, ast.Name) and node.id in names:
            v = names[node.id]
            return results.as_float(v) if isinstance(v, str) else v
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            return _BINOPS[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _UNOPS:
            return _UNOPS[type(node.op)](ev(node.operand))
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in _FUNCS:
            return _FUNCS[node.func.id](*(ev(a) for a in node.args))
        if isinstance(node, ast.Subscript):
            return ev(node.value)[ev(node.slice)]
        if isinstance(node, (ast.List, ast.Tuple)):
            return [ev(e) for e in node.elts]
        raise ValueError(f"not allowed in calc: {ast.dump(node)[:60]}")

    return ev(tree)


def resolve(key: str, src: Sources) -> Any:
    """The raw value of an inline placeholder key (``KIND:...``).

    Parameters
    ----------
    key : str
        The placeholder's key, without ``| FORMAT`` (see the module's list of kinds).
    src : Sources
        Where the values are read from.

    Returns
    -------
    Any
        The value, unformatted (format it with :func:`fmt`).

    Raises
    ------
    KeyError
        If the kind is unknown or the key does not resolve; the message says why.
    """
    kind, _, rest = key.partition(":")
    rest = rest.strip()
    if kind not in INLINE_KINDS or not rest:
        raise KeyError(f"unknown placeholder kind {kind!r}; inline kinds: {INLINE_KINDS}, blocks: {BLOCK_KINDS}")
    if kind == "r":
        stage, _, path = rest.partition(":")
        if not path:
            raise KeyError("r: needs STAGE:PATH")
        return lookup(src.result(stage)["values"], path, f"results/{stage}.json values")
    if kind == "claim":
        cid, _, fld = rest.partition(":")
        if not fld:   # also accept ID.FIELD with the longest claim id that matches
            ids = sorted((r["id"] for r in src.ledger()["claims"]), key=len, reverse=True)
            match = next((i for i in ids if rest == i or rest.startswith(i + ".")), None)
            if match is None:
                raise KeyError(f"results/claims.json has no claim {rest!r}")
            cid, fld = match, rest[len(match) + 1:] or "verdict"
        row = src.claim(cid)
        fld = FIELD_ALIASES.get(fld, fld)
        if fld not in row:
            raise KeyError(f"claim {cid!r} has no field {fld!r}; fields: {sorted(row)}")
        return row[fld]
    if kind == "count":
        ledger = src.ledger()
        if rest == "total":
            return ledger["total"]
        if rest == "checks":
            return ledger["total_checks"]
        if rest.startswith("checks."):
            return ledger["check_counts"][rest[len("checks."):]]
        if rest not in ledger["counts"]:
            raise KeyError(f"no verdict {rest!r}; verdicts: {claims.VERDICTS}")
        return ledger["counts"][rest]
    if kind == "thesis":
        try:
            return thesis.value(rest)
        except thesis.ThesisKeyError as exc:
            raise KeyError(str(exc)) from None
    if kind == "params":
        results.note_param_read(rest)
        return lookup(src.params(), rest, "params.yaml")
    if kind == "caption":
        try:
            return caption(rest)
        except thesis.ThesisKeyError as exc:
            raise KeyError(str(exc)) from None
    if kind == "version":
        return installed_version(rest)
    # calc
    refs = {m.group(1): resolve(m.group(1).strip(), src) for m in REF.finditer(rest)}
    try:
        return calc(rest, refs)
    except (ValueError, TypeError, ZeroDivisionError, SyntaxError, IndexError) as exc:
        raise KeyError(f"calc expression {rest!r} failed: {exc}") from None


def split_placeholder(body: str) -> tuple[str, str]:
    """A placeholder's body split into key and format: ``"r:s:x | .3g"`` -> ``("r:s:x", ".3g")``.

    Parameters
    ----------
    body : str
        The text between ``{{`` and ``}}``.

    Returns
    -------
    key : str
        The key, stripped.
    spec : str
        The format spec, stripped (empty when there is none).
    """
    key, _, spec = body.partition("|")
    return key.strip(), spec.strip()


def placeholders(text: str) -> list[tuple[int, str]]:
    """Every placeholder in a template text.

    Parameters
    ----------
    text : str
        The template.

    Returns
    -------
    list of (int, str)
        (line number, body) of each placeholder, in order.
    """
    return [(text.count("\n", 0, m.start()) + 1, m.group(1)) for m in PLACEHOLDER.finditer(text)]


def referenced_files(template_text: str) -> set[str]:
    """Repository paths a template reads through its placeholders (for the DVC stage's deps).

    Parameters
    ----------
    template_text : str
        The template.

    Returns
    -------
    set of str
        ``results/*.json`` and ``figures/*.png`` paths, relative to the checkout.
    """
    found = {"results/claims.json"} if re.search(r"\{\{\s*(claim|count|table:(claims|counts|needs))", template_text) else set()
    for _, body in placeholders(template_text):
        key, _ = split_placeholder(body)
        for k in [key] + [m.group(1) for m in REF.finditer(key)]:
            kind, _, rest = k.partition(":")
            if kind == "r":
                found.add(f"results/{rest.partition(':')[0].strip()}.json")
            elif kind in ("claim", "count"):
                found.add("results/claims.json")
            elif kind == "figure":
                found.add(f"figures/{rest.partition(':')[0].strip()}.png")
    return found
