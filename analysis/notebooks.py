"""Execute the notebooks of ``notebooks/`` and write them with their outputs, as .ipynb and .html.

Each jupytext source ``notebooks/<name>.py`` is run in a fresh kernel (full
variant, ``QCAR_NOTEBOOK_FAST=0``) from the repository root, normalised so that
two runs give the same bytes (``qcar.repro.notebooks.normalise``), and written to
``notebooks/executed/<name>.ipynb`` and ``<name>.html``, with the formulas as
MathML.  Wall times are printed, not stored.

``python analysis/notebooks.py NAME ...`` runs only the named notebooks (for
editing); a name that is not a notebook is an error (exit code 2) before
anything runs.  The DVC stage runs them all.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from qcar.repro import notebooks, paths


def select(srcs: list[Path], only: list[str]) -> list[Path]:
    """The sources named in ``only`` (all of them if it is empty), in name order.

    Parameters
    ----------
    srcs : list of Path
        The notebook sources (:func:`qcar.repro.notebooks.sources`).
    only : list of str
        Notebook names (the file stems, e.g. ``01_modelling``), or empty.

    Returns
    -------
    list of Path
        The selected sources.

    Raises
    ------
    ValueError
        If a name in ``only`` is not one of the notebooks; the message names it
        and lists the known ones.
    """
    known = [s.stem for s in srcs]
    unknown = [n for n in only if n not in known]
    if unknown:
        raise ValueError(f"no notebook named {', '.join(map(repr, unknown))} in {paths.NOTEBOOKS}; "
                         f"known: {', '.join(known)}")
    return [s for s in srcs if not only or s.stem in only]


def main(only: list[str]) -> int:
    """Execute and write the selected notebooks.

    Parameters
    ----------
    only : list of str
        Notebook names to run; empty for all.

    Returns
    -------
    int
        The exit code: 0, or 2 if a name is not a notebook (the error is
        printed to stderr).
    """
    try:
        srcs = select(notebooks.sources(), only)
    except ValueError as exc:
        print(f"notebooks.py: error: {exc}", file=sys.stderr)
        return 2
    for src in srcs:
        t0 = time.perf_counter()
        nb = notebooks.normalise(notebooks.execute(notebooks.read(src), fast_variant=False), name=src.stem)
        out = paths.NOTEBOOKS_EXECUTED
        notebooks.write(nb, out / f"{src.stem}.ipynb", out / f"{src.stem}.html", title=notebooks.title(src))
        print(f"{src.stem}: {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
