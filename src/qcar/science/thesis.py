"""Read access to the transcription of the thesis (``data/thesis.yaml``).

Every number the project takes from the thesis lives in that one file with its
source; this module only reads it.  Values are addressed by dotted key paths,
the same paths the claims ledger uses in its ``thesis_ref`` field.

Examples
--------
>>> from qcar.science import thesis
>>> thesis.value("hinf_norms.tuned.open_loop")
18.7455
>>> thesis.source("hinf_norms.tuned.open_loop")
"§5.2.2: 'reduced from 18.7455 to 8.4951'"
>>> thesis.matrix("appendix_b.plant.B").shape
(4, 2)
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any, Callable

import numpy as np
import yaml

from pathlib import Path


#: The transcription file, shipped as package data.
THESIS_DATA = Path(__file__).resolve().parent.parent / "data" / "thesis.yaml"


class ThesisKeyError(KeyError):
    """A key path that does not exist in the transcription."""


#: Called with every key path the accessors below read (``""`` for the whole
#: file).  Empty except while :mod:`qcar.repro.pipeline` records a pipeline
#: stage's reads, from which the stage's DVC ``params:`` are written; so a read
#: that bypasses these accessors would go unrecorded.
READ_HOOKS: list[Callable[[str], None]] = []


def _note(path: str) -> None:
    for hook in READ_HOOKS:
        hook(path)


@lru_cache(maxsize=1)
def _load() -> dict[str, Any]:
    with open(THESIS_DATA, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def load() -> dict[str, Any]:
    """The whole transcription as nested dictionaries (cached, do not mutate)."""
    _note("")
    return _load()


class _TextLoader(yaml.SafeLoader):
    """A YAML loader that keeps every number as the text it was written as."""


def _as_text(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> str:
    return str(node.value)


_TextLoader.add_constructor("tag:yaml.org,2002:int", _as_text)
_TextLoader.add_constructor("tag:yaml.org,2002:float", _as_text)


@lru_cache(maxsize=1)
def load_printed() -> dict[str, Any]:
    """The transcription with numbers as printed strings (``"1.0000"``, ``"-0"``); cached."""
    with open(THESIS_DATA, encoding="utf-8") as fh:
        return yaml.load(fh, Loader=_TextLoader)  # noqa: S506 - a SafeLoader subclass


def _walk(root: Any, path: str) -> Any:
    current: Any = root
    walked = []
    for part in path.split("."):
        walked.append(part)
        if isinstance(current, dict) and part in current:
            current = current[part]
        else:
            known = sorted(current) if isinstance(current, dict) else []
            raise ThesisKeyError(
                f"thesis transcription has no key {'.'.join(walked)!r} "
                f"(full path {path!r}); keys at that level: {known}"
            )
    return current


def node(path: str) -> Any:
    """The raw node at a dotted key path, e.g. ``"appendix_b.plant.A"``."""
    _note(path)
    return _walk(_load(), path)


def printed(path: str) -> Any:
    """The value at ``path`` with its numbers as the strings printed in the thesis.

    >>> printed("appendix_b.plant.A")[0]
    ['0', '0', '1.0000', '0']
    """
    _note(path)
    item = _walk(load_printed(), path)
    if isinstance(item, dict) and "value" in item:
        return item["value"]
    return item


def _nearest(path: str, key: str) -> Any:
    parts = path.split(".")
    for depth in range(len(parts), 0, -1):
        item = _walk(_load(), ".".join(parts[:depth]))
        if isinstance(item, dict) and key in item:
            _note(".".join([*parts[:depth], key]))
            return item[key]
    # Nothing found: what was read is the node itself (an absent key cannot be
    # a DVC parameter, so a `key` added above `path` later is not noticed).
    _note(path)
    return None


def printed_format(path: str) -> str:
    """How the numbers at ``path`` were printed: the nearest ``printed_format`` on the path.

    A block without one was typed in the text (``"literal"``: half a unit in
    the last printed digit); see :mod:`qcar.science.precision`.

    >>> printed_format("appendix_b.plant.A"), printed_format("hinf_norms.tuned.open_loop")
    ('%.4f', 'literal')
    """
    fmt = _nearest(path, "printed_format")
    if fmt is None:
        return "literal"
    return str(fmt["style"] if isinstance(fmt, dict) else fmt)


def exact_entries(path: str) -> list[list[int]]:
    """Indices of ``path``'s entries that are exact by construction (``exact_entries`` of its block)."""
    parts = path.split(".")
    block = _walk(_load(), ".".join(parts[:-1])) if len(parts) > 1 else None
    if isinstance(block, dict) and isinstance(block.get("exact_entries"), dict):
        _note(".".join([*parts[:-1], "exact_entries"]))
        return [list(ix) for ix in block["exact_entries"].get(parts[-1], [])]
    _note(path)
    return []


def value(path: str) -> Any:
    """The value at a key path: the ``value`` field of a leaf, or the node itself."""
    item = node(path)
    if isinstance(item, dict) and "value" in item:
        return item["value"]
    return item


def source(path: str) -> str:
    """Where in the thesis the number at ``path`` comes from.

    The nearest ``source`` field on the path is returned, so a matrix inherits
    the source of the appendix block it sits in.
    """
    found = _nearest(path, "source")
    if found is None:
        raise ThesisKeyError(f"no source recorded on or above {path!r}")
    return str(found)


def matrix(path: str) -> np.ndarray:
    """A transcribed matrix as a 2-D float array (exactly the printed digits)."""
    raw = value(path)
    arr = np.array(raw, dtype=float)
    if arr.ndim != 2:
        raise ValueError(f"{path!r} is not a matrix (got shape {arr.shape})")
    return arr
