"""Curves as deterministic CSV: the data behind figures, for ``dvc plots`` and for redrawing.

One header row of column names, one row per point; numbers rounded to a
fixed number of significant digits (so last-bit differences between BLAS
builds do not change the bytes DVC hashes), an empty cell where a curve has
no value (a run stopped early).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from qcar.repro import results

__all__ = ["write_csv", "read_csv"]


def write_csv(path: Path, columns: dict[str, np.ndarray], digits: int = results.SIGNIFICANT_DIGITS) -> Path:
    """Write equally long columns as CSV, NaN as an empty cell.

    Parameters
    ----------
    path : pathlib.Path
        The file (its folder is created).
    columns : dict of str to array_like
        Column name → values, all of one length.
    digits : int
        Significant digits written.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError
        If the columns differ in length, or a value is infinite.
    """
    arrays = {k: np.asarray(v, dtype=float).ravel() for k, v in columns.items()}
    lengths = {k: a.size for k, a in arrays.items()}
    if len(set(lengths.values())) > 1:
        raise ValueError(f"{path.name}: columns of different lengths {lengths}")
    for k, a in arrays.items():
        if np.any(np.isinf(a)):
            raise ValueError(f"{path.name}: infinite value in column {k!r}")
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(arrays)
    for row in zip(*arrays.values()):
        w.writerow("" if np.isnan(v) else f"{v:.{digits}g}" for v in row)
    return results.write_text(path, buf.getvalue())


def read_csv(path: Path) -> dict[str, np.ndarray]:
    """Read a file written by :func:`write_csv`, empty cells as NaN.

    Parameters
    ----------
    path : pathlib.Path
        The file.

    Returns
    -------
    dict of str to numpy.ndarray
        Column name → values.
    """
    with open(path, encoding="utf-8", newline="") as fh:
        rows = list(csv.reader(fh))
    head, body = rows[0], rows[1:]
    return {h: np.array([float(r[j]) if r[j] else np.nan for r in body]) for j, h in enumerate(head)}
