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
from typing import Any, Callable, Iterable

import numpy as np
import yaml

from pathlib import Path

__all__ = [
    "THESIS_DATA", "ThesisKeyError", "load", "load_printed", "node", "printed", "printed_format",
    "exact_entries", "value", "source", "matrix", "keys_read", "note_reads", "READ_HOOKS",
]


#: The transcription file, shipped as package data.
THESIS_DATA = Path(__file__).resolve().parent.parent / "data" / "thesis.yaml"


class ThesisKeyError(KeyError):
    """A key path that does not exist in the transcription."""


#: Called with every key path the accessors below read (``""`` for the whole
#: file), after it is added to :func:`keys_read`.  The reproduction tooling
#: registers here to record a pipeline stage's reads, from which the stage's DVC
#: ``params:`` are written; so a read that bypasses these accessors would go
#: unrecorded.
READ_HOOKS: list[Callable[[str], None]] = []

# Every key path read in this process, so that a recorder started late (after
# modules that read the transcription at import) still sees the earlier reads.
_READ: set[str] = set()


def _note(path: str) -> None:
    _READ.add(path)
    for hook in READ_HOOKS:
        hook(path)


def note_reads(keys: Iterable[str]) -> None:
    """Count key paths read elsewhere (a worker process of this one) as read here.

    Parameters
    ----------
    keys : iterable of str
        Dotted key paths, as :func:`keys_read` gives them; each is passed to
        :data:`READ_HOOKS` as a read of this process would be.
    """
    for key in keys:
        _note(str(key))


def keys_read() -> frozenset[str]:
    """Every key path this process has read through the accessors of this module so far.

    Returns
    -------
    frozenset of str
        Dotted key paths (``""``: the whole transcription, by :func:`load`).

    Examples
    --------
    >>> _ = value("hinf_norms.tuned.open_loop")
    >>> "hinf_norms.tuned.open_loop" in keys_read()
    True
    """
    return frozenset(_READ)


@lru_cache(maxsize=1)
def _load() -> dict[str, Any]:
    with open(THESIS_DATA, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def load() -> dict[str, Any]:
    """The whole transcription as nested dictionaries (cached, do not mutate).

    A read of every key (for the recorded reads of :data:`READ_HOOKS`);
    prefer the accessors below, which name what they read.

    Returns
    -------
    dict of str to Any
        ``data/thesis.yaml`` parsed by ``yaml.safe_load`` (numbers as int or
        float); the same object on every call.

    Raises
    ------
    FileNotFoundError
        If the transcription file is missing.
    """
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
    """The transcription with numbers as printed strings (``"1.0000"``, ``"-0"``); cached.

    Returns
    -------
    dict of str to Any
        The same tree as :func:`load` with every int and float scalar kept as
        the text it was written as; the same object on every call.

    Raises
    ------
    FileNotFoundError
        If the transcription file is missing.
    """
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
    """The raw node at a dotted key path, e.g. ``"appendix_b.plant.A"``.

    Parameters
    ----------
    path : str
        Dotted key path into the transcription, e.g. ``"appendix_b.plant.A"``.

    Returns
    -------
    Any
        The node as parsed: a leaf's dictionary (``value``, ``source``, ...), a
        block, a list or a scalar.

    Raises
    ------
    ThesisKeyError
        If a key on the path does not exist (the message lists the keys at
        that level).

    Examples
    --------
    >>> node("tuned_parameters.m_s_kg")
    {'value': 20, 'source': '§4.3.2'}
    """
    _note(path)
    return _walk(_load(), path)


def printed(path: str) -> Any:
    """The value at ``path`` with its numbers as the strings printed in the thesis.

    Parameters
    ----------
    path : str
        Dotted key path into the transcription, e.g. ``"appendix_b.plant.A"``.

    Returns
    -------
    Any
        The ``value`` field of a leaf (or the node itself), with strings for
        numbers.

    Raises
    ------
    ThesisKeyError
        If a key on the path does not exist (the message lists the keys at
        that level).

    Examples
    --------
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

    Parameters
    ----------
    path : str
        Dotted key path into the transcription, e.g. ``"appendix_b.plant.A"``.

    Returns
    -------
    str
        One of :data:`qcar.science.precision.FORMATS` (``"%.4g"``, ``"%.4f"``,
        ``"literal"``).

    Raises
    ------
    ThesisKeyError
        If a key on the path does not exist (the message lists the keys at
        that level).

    Examples
    --------
    >>> printed_format("appendix_b.plant.A"), printed_format("hinf_norms.tuned.open_loop")
    ('%.4f', 'literal')
    """
    fmt = _nearest(path, "printed_format")
    if fmt is None:
        return "literal"
    return str(fmt["style"] if isinstance(fmt, dict) else fmt)


def exact_entries(path: str) -> list[list[int]]:
    """Indices of ``path``'s entries that are exact by construction (``exact_entries`` of its block).

    Parameters
    ----------
    path : str
        Dotted key path into the transcription, e.g. ``"appendix_b.plant.A"``.

    Returns
    -------
    list of list of int
        ``[row, column]`` of each entry listed under the last key in the
        ``exact_entries`` of the enclosing block (e.g. the structural 0 and 1
        of a state matrix); empty when none are listed.

    Raises
    ------
    ThesisKeyError
        If a key on the path does not exist (the message lists the keys at
        that level).

    Examples
    --------
    >>> exact_entries("appendix_b.plant.A")[:2]
    [[0, 2], [1, 3]]
    """
    parts = path.split(".")
    block = _walk(_load(), ".".join(parts[:-1])) if len(parts) > 1 else None
    if isinstance(block, dict) and isinstance(block.get("exact_entries"), dict):
        _note(".".join([*parts[:-1], "exact_entries"]))
        return [list(ix) for ix in block["exact_entries"].get(parts[-1], [])]
    _note(path)
    return []


def value(path: str) -> Any:
    """The value at a key path: the ``value`` field of a leaf, or the node itself.

    Parameters
    ----------
    path : str
        Dotted key path into the transcription, e.g. ``"appendix_b.plant.A"``.

    Returns
    -------
    Any
        Numbers as parsed (int or float), lists of them for matrices.

    Raises
    ------
    ThesisKeyError
        If a key on the path does not exist (the message lists the keys at
        that level).

    Examples
    --------
    >>> value("tuned_parameters.m_s_kg")
    20
    """
    item = node(path)
    if isinstance(item, dict) and "value" in item:
        return item["value"]
    return item


def source(path: str) -> str:
    """Where in the thesis the number at ``path`` comes from.

    The nearest ``source`` field on the path is returned, so a matrix inherits
    the source of the appendix block it sits in.

    Parameters
    ----------
    path : str
        Dotted key path into the transcription, e.g. ``"appendix_b.plant.A"``.

    Returns
    -------
    str
        The section, equation, table or appendix, as transcribed.

    Raises
    ------
    ThesisKeyError
        If a key on the path does not exist, or no ``source`` is recorded on
        or above it.

    Examples
    --------
    >>> source("appendix_b.plant.A")
    "Appendix B, 'Tuned mathematical model and its controller'"
    """
    found = _nearest(path, "source")
    if found is None:
        raise ThesisKeyError(f"no source recorded on or above {path!r}")
    return str(found)


def matrix(path: str) -> np.ndarray:
    """A transcribed matrix as a 2-D float array (exactly the printed digits).

    Parameters
    ----------
    path : str
        Dotted key path into the transcription, e.g. ``"appendix_b.plant.A"``.

    Returns
    -------
    numpy.ndarray
        The matrix, dtype float.

    Raises
    ------
    ThesisKeyError
        If a key on the path does not exist.
    ValueError
        If the value there is not two-dimensional.
    """
    raw = value(path)
    arr = np.array(raw, dtype=float)
    if arr.ndim != 2:
        raise ValueError(f"{path!r} is not a matrix (got shape {arr.shape})")
    return arr
