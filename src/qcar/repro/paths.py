"""Every path the project reads or writes, defined once.

Scripts and tests import these names instead of building paths themselves, so
that moving a folder is a one-line change (showyourwork's ``paths`` idiom).
"""

from __future__ import annotations

import os
from pathlib import Path

from qcar.science.thesis import THESIS_DATA

__all__ = ["ANALYSIS", "CLAIMS_JSON", "CLAIMS_MD", "CLAIMS_YAML", "DATA", "DVC_YAML", "FIGURES", "NOTEBOOKS",
           "NOTEBOOKS_EXECUTED", "PACKAGE", "PAPER", "PARAMS", "README", "RECORDINGS", "RESULTS", "ROOT",
           "THESIS_TEXT", "figure", "result"]

PACKAGE = THESIS_DATA.parent.parent
DATA = THESIS_DATA.parent


def _root() -> Path:
    """The checkout the pipeline runs in.

    ``QCAR_ROOT`` if set; else the nearest folder at or above the working
    directory that holds ``dvc.yaml`` and ``paper/claims.yaml``; else the
    checkout an editable install points into.  So the reproduction tooling
    works from a regular install too, run inside a checkout.
    """
    env = os.environ.get("QCAR_ROOT")
    if env:
        return Path(env).resolve()
    here = Path.cwd().resolve()
    for folder in (here, *here.parents):
        if (folder / "dvc.yaml").is_file() and (folder / "paper" / "claims.yaml").is_file():
            return folder
    return PACKAGE.parent.parent


ROOT = _root()
ANALYSIS = ROOT / "analysis"
RESULTS = ROOT / "results"
FIGURES = ROOT / "figures"
NOTEBOOKS = ROOT / "notebooks"                 # jupytext sources (*.py)
NOTEBOOKS_EXECUTED = NOTEBOOKS / "executed"    # executed .ipynb and .html, written by the notebooks stage
PAPER = ROOT / "paper"
CLAIMS_YAML = PAPER / "claims.yaml"
CLAIMS_JSON = RESULTS / "claims.json"
CLAIMS_MD = RESULTS / "claims.md"
PARAMS = ROOT / "params.yaml"
DVC_YAML = ROOT / "dvc.yaml"
README = ROOT / "README.md"
# Recordings a lab made on its own rig with the hardware backend, picked up by
# the stages that compare models with "real system" data (qcar.repro.datasource).
RECORDINGS = ROOT / "data" / "recordings"

# The thesis text is not part of the project (users do not have it); when a
# checkout sits beside the steering folder, tests cross-check the
# transcription against it.
THESIS_TEXT = ROOT.parent / "shared" / "thesis" / "thesis.txt"


def result(name: str, suffix: str = ".json") -> Path:
    """Path of an analysis stage's result file, ``results/<name><suffix>``.

    Parameters
    ----------
    name : str
        The stage name.
    suffix : str
        The file suffix (``.json``; ``.md`` for a stage's Markdown table).

    Returns
    -------
    Path
        The path (which need not exist).
    """
    return RESULTS / f"{name}{suffix}"


def figure(name: str, suffix: str = ".png") -> Path:
    """Path of a figure file, ``figures/<name><suffix>``.

    Parameters
    ----------
    name : str
        The figure's name (its stage's).
    suffix : str
        The file suffix.

    Returns
    -------
    Path
        The path (which need not exist).
    """
    return FIGURES / f"{name}{suffix}"
