"""Every path the project reads or writes, defined once.

Scripts and tests import these names instead of building paths themselves, so
that moving a folder is a one-line change (showyourwork's ``paths`` idiom).
"""

from __future__ import annotations

from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
DATA = PACKAGE / "data"
THESIS_DATA = DATA / "thesis.yaml"

# The repository root: src/qcar/paths.py -> src/qcar -> src -> root.  Only
# meaningful for an editable install inside the checkout, which is what the
# README's set-up command makes.
ROOT = PACKAGE.parent.parent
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
# the stages that compare models with "real system" data (qcar.datasource).
RECORDINGS = ROOT / "data" / "recordings"

# The thesis text is not part of the project (users do not have it); when a
# checkout sits beside the steering folder, tests cross-check the
# transcription against it.
THESIS_TEXT = ROOT.parent / "shared" / "thesis" / "thesis.txt"


def result(name: str, suffix: str = ".json") -> Path:
    """Path of an analysis stage's result file, ``results/<name><suffix>``."""
    return RESULTS / f"{name}{suffix}"


def figure(name: str, suffix: str = ".png") -> Path:
    """Path of a figure file, ``figures/<name><suffix>``."""
    return FIGURES / f"{name}{suffix}"
