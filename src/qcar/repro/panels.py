"""One thesis figure of Figs. 5.4-5.27 drawn from the data its road-test stage saved.

The road-test stages (:mod:`qcar.repro.roadtests`) write each figure's
curves to ``results/<figure>.json`` (caption, labels, styles) and ``.csv``
(bucket envelopes); drawing needs only those files, so this module imports
no simulation and a figure's stage reruns only when its data or its drawing
changes.
"""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Any

import numpy as np

from qcar.repro import paths, plotting, results, series

__all__ = ["saved_figures", "thesis_figure", "draw_thesis_figure"]


def saved_figures() -> list[str]:
    """The figures whose data a road-test stage has saved.

    Returns
    -------
    list of str
        File stems ``fig_5_<n>_...`` with a ``results/<stem>.json`` and
        ``.csv``, in the thesis's order.
    """
    found = [p.stem for p in paths.RESULTS.glob("fig_5_*.json")
             if p.with_suffix(".csv").exists() and "_to_" not in p.stem]
    return sorted(found, key=lambda stem: int(stem.split("_")[2]))


def thesis_figure(meta: dict[str, Any], data: dict[str, np.ndarray]):
    """One thesis figure of Figs. 5.4-5.27 from its description and curves.

    Each curve is drawn through its bucket minima and maxima in turn, which
    covers what the full record's line covers at this resolution; the widest
    curve is drawn at the back.  The legend sits below the axes, so it hides
    no data.

    Parameters
    ----------
    meta : dict
        The figure's description, as a road-test stage writes it
        (:func:`qcar.repro.roadtests.figure_data`).
    data : dict of str to numpy.ndarray
        Its curves: ``time_s`` and each curve's ``<column>_min`` and ``_max``.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not saved).

    Raises
    ------
    KeyError
        If ``data`` lacks a column a curve of ``meta`` names.
    """
    for c in meta["curves"]:
        for end in ("_min", "_max"):
            if c["column"] + end not in data:
                raise KeyError(f"figure {meta['figure']}: no column {c['column'] + end!r} for curve {c['label']!r}; "
                               f"columns: {sorted(data)}")
    t = data["time_s"]
    half = 0.5 * meta["bucket_samples"] / meta["sample_rate_Hz"]
    x = np.column_stack([t, t + half]).ravel()
    fig, ax = plotting.figure(figsize=(8.0, 3.8))
    ys = [np.column_stack([data[c["column"] + "_min"], data[c["column"] + "_max"]]).ravel() for c in meta["curves"]]
    # the widest curve (a diverging loop) at the back, so that it does not cover the others
    spans = [float(np.nanmax(np.abs(y))) if np.any(np.isfinite(y)) else 0.0 for y in ys]
    order = {j: rank for rank, j in enumerate(sorted(range(len(ys)), key=lambda j: -spans[j]))}
    for j, (c, y) in enumerate(zip(meta["curves"], ys)):
        ax.plot(x, y, c["style"], color=c["color"], lw=0.8, label=c["label"], zorder=2 + order[j])
    ax.set_xlim(0.0, meta["record_s"])
    ax.set_xlabel("time [s]")
    ax.set_ylabel(meta["ylabel"])
    ax.ticklabel_format(axis="y", style="plain", useOffset=False)
    title = f"Fig. {meta['figure']} re-run: {meta['design']}, road {meta['road']}"
    caption = "thesis: " + meta["caption"] + (f" ({meta['caption_note']})" if "caption_note" in meta else "")
    ax.set_title(title + "\n" + textwrap.fill(caption, 110), fontsize=8.5)
    plotting.legend_below(ax, ncol=2)
    return fig


def draw_thesis_figure(name: str) -> Path:
    """Draw one thesis figure from its saved data (:func:`thesis_figure`), ``figures/<name>.png``.

    Parameters
    ----------
    name : str
        The figure (one of :func:`saved_figures`).

    Returns
    -------
    pathlib.Path
        The PNG written.

    Raises
    ------
    FileNotFoundError
        If the road-test stage has not written the figure's data.
    """
    meta_path = paths.result(name)
    if not (meta_path.exists() and meta_path.with_suffix(".csv").exists()):
        raise FileNotFoundError(f"no saved data for figure {name!r} ({meta_path.name} and .csv): run its road-test "
                                f"stage first; figures with data: {saved_figures()}")
    meta = results.read_json(meta_path)["values"]
    return plotting.save(thesis_figure(meta, series.read_csv(paths.ROOT / meta["data"])), paths.figure(name))
