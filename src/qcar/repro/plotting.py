"""Figure conventions: the project style and byte-stable PNGs.

Importing this module leaves matplotlib's backend alone (a notebook keeps its
own); the pipeline's stage scripts call :func:`use_pipeline_backend` first.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt

from qcar.repro import results

__all__ = ["STYLE", "COLORS", "use_pipeline_backend", "figure", "save"]

STYLE = {
    "figure.figsize": (7.0, 4.2),
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "font.size": 10,
    "legend.fontsize": 8,
    "svg.hashsalt": "qcar",
}

# One colour per model, following the thesis's figure legends (Fig. 4.14-4.15:
# blue mathematical, red tuned, green N4S4, black real system).
COLORS = {"mathematical": "tab:blue", "tuned": "tab:red", "n4s4": "tab:green",
          "measured": "black", "variant": "tab:orange", "variant2": "tab:purple"}


def use_pipeline_backend() -> None:
    """Switch matplotlib to the non-interactive ``agg`` backend, for the pipeline's stage scripts.

    A stage draws to files only, and no display (or its absence) should
    change what it draws.
    """
    matplotlib.use("agg")


def figure(**kwargs):
    """A new figure and axes with the project style.

    Parameters
    ----------
    **kwargs
        Passed to :func:`matplotlib.pyplot.subplots`.

    Returns
    -------
    fig : matplotlib.figure.Figure
        The figure.
    axes : matplotlib.axes.Axes or numpy.ndarray of them
        Its axes.
    """
    with plt.rc_context(STYLE):
        return plt.subplots(**kwargs)


def save(fig, path: Path) -> Path:
    """Save without the metadata that would change the bytes between runs, and close the figure.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : pathlib.Path
        The file to write (its folder is created).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    with plt.rc_context(STYLE), results.output_file(path) as tmp:
        fig.savefig(tmp, metadata={"Software": None}, bbox_inches="tight")
    plt.close(fig)
    return path
