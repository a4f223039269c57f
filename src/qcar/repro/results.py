"""Reading and writing the pipeline's result files, deterministically.

Result files are JSON with sorted keys and floats rounded to 10 significant
digits, so that last-bit differences between BLAS builds do not change the
bytes DVC hashes.  Infinite values are written as the string ``"inf"`` (strict
JSON has no infinity); NaN is refused, since a NaN result is a bug.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Callable

import numpy as np
import yaml

from qcar.repro import paths

__all__ = ["SIGNIFICANT_DIGITS", "PARAM_HOOKS", "as_float", "markdown_table", "note_param_read", "params", "read_json",
           "write_json", "write_text"]

SIGNIFICANT_DIGITS = 10

#: Called with every ``params.yaml`` key path read (a section, or ``""`` for
#: the whole file).  Empty except while :mod:`qcar.repro.pipeline` records a
#: pipeline stage's reads, from which the stage's DVC ``params:`` are written.
PARAM_HOOKS: list[Callable[[str], None]] = []


def note_param_read(path: str) -> None:
    """Tell the recorders in :data:`PARAM_HOOKS` that ``params.yaml``'s ``path`` was read.

    For readers that take ``params.yaml`` apart themselves (the report's
    ``params:`` placeholders) rather than through :func:`params`.

    Parameters
    ----------
    path : str
        Dotted key path into ``params.yaml`` (``""``: the whole file).
    """
    for hook in PARAM_HOOKS:
        hook(path)


def _clean(obj: Any, where: str = "$") -> Any:
    if isinstance(obj, dict):
        return {str(k): _clean(v, f"{where}.{k}") for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v, f"{where}[{i}]") for i, v in enumerate(obj)]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist(), where)
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        x = float(obj)
        if math.isnan(x):
            raise ValueError(f"refusing to write NaN at {where}")
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return float(f"{x:.{SIGNIFICANT_DIGITS}g}")
    if isinstance(obj, complex):
        raise TypeError(f"complex value at {where}: store real and imaginary parts separately")
    return obj


def write_json(path: Path, payload: dict[str, Any]) -> Path:
    """Write ``payload`` as stable JSON (sorted keys, 10 significant digits, ``"inf"``), creating the folder.

    Parameters
    ----------
    path : Path
        The file to write.
    payload : dict
        The content: nested dicts, lists, numbers (NumPy ones too), strings, booleans, None.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ValueError
        If the payload holds a NaN (the message names where).
    TypeError
        If it holds a complex number (raised while cleaning the payload).
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(_clean(payload), indent=2, sort_keys=True, ensure_ascii=False) + "\n"
    path.write_text(text, encoding="utf-8")
    return path


def read_json(path: Path) -> dict[str, Any]:
    """Read a result file written by :func:`write_json`.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    dict
        Its content (infinities stay the strings ``"inf"``/``"-inf"``; see :func:`as_float`).
    """
    with open(path, encoding="utf-8") as fh:
        return json.load(fh)


def write_text(path: Path, text: str) -> Path:
    """Write a text result (Markdown table) with exactly one trailing newline, creating the folder.

    Parameters
    ----------
    path : Path
        The file to write.
    text : str
        The text.

    Returns
    -------
    Path
        ``path``.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text.rstrip("\n") + "\n", encoding="utf-8")
    return path


def as_float(x: Any) -> float:
    """Inverse of the JSON encoding for numbers (``"inf"`` -> ``math.inf``).

    Parameters
    ----------
    x : Any
        A number, or ``"inf"``/``"-inf"``, or anything :class:`float` accepts.

    Returns
    -------
    float
        The number.
    """
    if isinstance(x, str) and x in ("inf", "-inf"):
        return math.inf if x == "inf" else -math.inf
    return float(x)


def params(section: str | None = None) -> dict[str, Any]:
    """The pipeline parameters from ``params.yaml`` (one section, or all).

    Parameters
    ----------
    section : str, optional
        The top-level section (all of the file when None).

    Returns
    -------
    dict
        The section's (or the file's) content.

    Raises
    ------
    KeyError
        If ``params.yaml`` has no such section (the message lists those it has).
    """
    note_param_read(section or "")
    with open(paths.PARAMS, encoding="utf-8") as fh:
        data = yaml.safe_load(fh)
    if section is None:
        return data
    if section not in data:
        raise KeyError(f"params.yaml has no section {section!r}; sections: {sorted(data)}")
    return data[section]


def markdown_table(header: list[str], rows: list[list[Any]]) -> str:
    """A GitHub-flavoured Markdown table.

    Parameters
    ----------
    header : list of str
        Column titles (``|`` escaped).
    rows : list of list
        Cells; floats are written with 6 significant digits (∞ for infinities),
        anything else with ``str`` and ``|`` escaped.

    Returns
    -------
    str
        The table, without a trailing newline.
    """
    def fmt(v: Any) -> str:
        if isinstance(v, float):
            return "∞" if math.isinf(v) else f"{v:.6g}"
        return str(v).replace("|", "\\|")
    lines = ["| " + " | ".join(fmt(h) for h in header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(fmt(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)
