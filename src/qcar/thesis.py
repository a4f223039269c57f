"""Read access to the transcription of the thesis (``data/thesis.yaml``).

Every number the project takes from the thesis lives in that one file with its
source; this module only reads it.  Values are addressed by dotted key paths,
the same paths the claims ledger uses in its ``thesis_ref`` field.

Examples
--------
>>> from qcar import thesis
>>> thesis.value("hinf_norms.tuned.open_loop")
18.7455
>>> thesis.source("hinf_norms.tuned.open_loop")
"§5.2.2: 'reduced from 18.7455 to 8.4951'"
>>> thesis.matrix("appendix_b.plant.B").shape
(4, 2)
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np
import yaml

from . import paths


class ThesisKeyError(KeyError):
    """A key path that does not exist in the transcription."""


@lru_cache(maxsize=1)
def load() -> dict[str, Any]:
    """The whole transcription as nested dictionaries (cached, do not mutate)."""
    with open(paths.THESIS_DATA, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def node(path: str) -> Any:
    """The raw node at a dotted key path, e.g. ``"appendix_b.plant.A"``."""
    current: Any = load()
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
    parts = path.split(".")
    for depth in range(len(parts), 0, -1):
        item = node(".".join(parts[:depth]))
        if isinstance(item, dict) and "source" in item:
            return str(item["source"])
    raise ThesisKeyError(f"no source recorded on or above {path!r}")


def matrix(path: str) -> np.ndarray:
    """A transcribed matrix as a 2-D float array (exactly the printed digits)."""
    raw = value(path)
    arr = np.array(raw, dtype=float)
    if arr.ndim != 2:
        raise ValueError(f"{path!r} is not a matrix (got shape {arr.shape})")
    return arr
