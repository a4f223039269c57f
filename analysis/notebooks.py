"""Execute the notebooks of ``notebooks/`` and write them with their outputs, as .ipynb and .html.

Each jupytext source ``notebooks/<name>.py`` is run in a fresh kernel (full
variant, ``QCAR_NOTEBOOK_FAST=0``) from the repository root, normalised so that
two runs give the same bytes (``qcar.repro.notebooks.normalise``), and written to
``notebooks/executed/<name>.ipynb`` and ``<name>.html``.  Wall times are
printed, not stored.

``python analysis/notebooks.py NAME ...`` runs only the named notebooks (for
editing); the DVC stage runs them all.
"""

from __future__ import annotations

import sys
import time

from qcar.repro import notebooks, paths


def main(only: list[str]) -> None:
    srcs = notebooks.sources()
    if only:
        srcs = [s for s in srcs if s.stem in only]
    for src in srcs:
        t0 = time.perf_counter()
        nb = notebooks.normalise(notebooks.execute(notebooks.read(src), fast_variant=False), name=src.stem)
        out = paths.NOTEBOOKS_EXECUTED
        notebooks.write(nb, out / f"{src.stem}.ipynb", out / f"{src.stem}.html", title=notebooks.title(src))
        print(f"{src.stem}: {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main(sys.argv[1:])
