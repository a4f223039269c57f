"""Figure conventions: the project style, legends that hide no data, a layout check, byte-stable PNGs.

Importing this module leaves matplotlib's backend alone (a notebook keeps its
own); the pipeline's stage scripts call :func:`use_pipeline_backend` first.

:func:`save` refuses a figure that :func:`layout_problems` finds fault with
(a legend over plotted data, an axis without a unit, colliding or clipped
text), so a stage cannot write such a figure unnoticed.
"""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
from matplotlib import ticker, transforms

from qcar.repro import results

__all__ = ["STYLE", "COLORS", "use_pipeline_backend", "figure", "legend_below",
           "legend_right", "legend_under_figure", "log_ticks", "layout_problems", "save"]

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

# A unit on an axis label: "[...]" or the word for none.
_UNIT = re.compile(r"\[[^\]]+\]|\(dimensionless\)")
# A code identifier such as body_acceleration_m_s2: two words of two or more
# letters joined by an underscore (a subscript, x_s or ω_n, has one letter before it).
_IDENTIFIER = re.compile(r"[A-Za-z]{2,}_[A-Za-z0-9]{2,}")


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


def _below_offset_pt(ax) -> float:
    """How far below the axes its x tick labels and x label reach [pt], at the project's font size."""
    tick_labels_shown = ax.xaxis.get_tick_params().get("labelbottom", True)
    return 6.0 + (20.0 if tick_labels_shown else 0.0) + (18.0 if ax.get_xlabel() else 0.0)


def legend_below(ax, ncol: int = 1, fontsize: float = 7, **kwargs):
    """A legend under the axes, beneath its x label, where it covers no data.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes (its x label set first, so the legend goes beneath it).
    ncol : int
        Columns of entries.
    fontsize : float
        Entry font size [pt].
    **kwargs
        Passed to :meth:`matplotlib.axes.Axes.legend`.

    Returns
    -------
    matplotlib.legend.Legend
        The legend.
    """
    anchor = transforms.offset_copy(ax.transAxes, fig=ax.figure, y=-_below_offset_pt(ax), units="points")
    return ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0), bbox_transform=anchor, ncol=ncol,
                     fontsize=fontsize, frameon=False, **kwargs)


def legend_right(ax, fontsize: float = 7, **kwargs):
    """A legend right of the axes, level with its top, where it covers no data.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes.
    fontsize : float
        Entry font size [pt].
    **kwargs
        Passed to :meth:`matplotlib.axes.Axes.legend`.

    Returns
    -------
    matplotlib.legend.Legend
        The legend.
    """
    return ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=fontsize, frameon=False, **kwargs)


def legend_under_figure(fig, ax, ncol: int = 2, fontsize: float = 8, **kwargs):
    """One legend for the whole figure, under all its axes, for curves every axes shares.

    The figure must use the ``constrained`` layout, which makes room for it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    ax : matplotlib.axes.Axes
        The axes whose curves the legend lists.
    ncol : int
        Columns of entries.
    fontsize : float
        Entry font size [pt].
    **kwargs
        Passed to :meth:`matplotlib.figure.Figure.legend`.

    Returns
    -------
    matplotlib.legend.Legend
        The legend.

    Raises
    ------
    ValueError
        If the figure does not use the constrained layout.
    """
    if fig.get_layout_engine() is None or "Constrained" not in type(fig.get_layout_engine()).__name__:
        raise ValueError("legend_under_figure: the figure must be made with layout='constrained'")
    handles, labels = ax.get_legend_handles_labels()
    return fig.legend(handles, labels, loc="outside lower center", ncol=ncol, fontsize=fontsize, frameon=False,
                      **kwargs)


def log_ticks(axis, subs: tuple[float, ...] = (1.0, 2.0, 5.0)) -> None:
    """Label a logarithmic axis at 1, 2 and 5 of each decade in plain numbers, for an axis spanning few decades.

    Parameters
    ----------
    axis : matplotlib.axis.Axis
        ``ax.xaxis`` or ``ax.yaxis``, on a log scale.
    subs : tuple of float
        The multiples of each power of ten that get a labelled tick.
    """
    axis.set_major_locator(ticker.LogLocator(base=10.0, subs=subs))
    axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(ticker.NullFormatter())


def _data_points(ax) -> np.ndarray:
    """Display coordinates of everything plotted in ``ax`` that lies inside it, lines sampled every few pixels."""
    box = ax.get_window_extent()
    pts = []
    for line in ax.lines:
        if not line.get_visible():
            continue
        xy = line.get_transform().transform(np.column_stack(line.get_data(orig=False)).astype(float))
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        if line.get_linestyle() not in ("None", "", " ") and len(xy) > 1:
            # the segments between the points too, every 2 px, so a line crossing a box is seen
            seg = np.diff(xy, axis=0)
            n = np.clip(np.ceil(np.hypot(seg[:, 0], seg[:, 1]) / 2.0).astype(int), 1, 2000)
            i = np.repeat(np.arange(len(seg)), n)
            frac = np.arange(i.size) - np.repeat(np.cumsum(n) - n, n)
            xy = np.vstack([xy[i] + seg[i] * (frac / n[i])[:, None], xy[-1:]])
        pts.append(xy)
    for coll in ax.collections:
        if not coll.get_visible():
            continue
        offsets = np.asarray(coll.get_offsets(), dtype=float)
        if offsets.size and hasattr(coll, "get_sizes") and len(coll.get_sizes()):
            pts.append(coll.get_offset_transform().transform(offsets))
        for seg in getattr(coll, "get_segments", lambda: [])():
            pts.append(coll.get_transform().transform(np.asarray(seg, dtype=float)))
    if not pts:
        return np.empty((0, 2))
    xy = np.concatenate(pts)
    inside = (xy[:, 0] >= box.x0) & (xy[:, 0] <= box.x1) & (xy[:, 1] >= box.y0) & (xy[:, 1] <= box.y1)
    return xy[inside]


def _drawn_ticklabels(ax, renderer, which: str) -> list:
    """The tick labels of one axis that are drawn: visible, not empty, and level with the axes (a locator also
    returns ticks just beyond the view, which are not drawn)."""
    box = ax.get_window_extent(renderer)
    axis = ax.xaxis if which == "x" else ax.yaxis
    out = []
    for t in axis.get_ticklabels(which="both"):
        if not (t.get_visible() and t.get_text().strip()):
            continue
        e = t.get_window_extent(renderer)
        c = (e.x0 + e.x1) / 2 if which == "x" else (e.y0 + e.y1) / 2
        lo, hi = (box.x0, box.x1) if which == "x" else (box.y0, box.y1)
        if lo - 1 <= c <= hi + 1:
            out.append(t)
    return out


def _texts(fig, renderer) -> list[tuple[str, object, object]]:
    """(description, owner, window extent) of every visible, non-empty text of the figure outside legends."""
    out = []
    for t in fig.texts:
        if t.get_visible() and t.get_text():
            out.append((f"figure text {t.get_text()!r}", fig, t.get_window_extent(renderer)))
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        items = [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label, *ax.texts]
        if ax.axison:
            items += _drawn_ticklabels(ax, renderer, "x") + _drawn_ticklabels(ax, renderer, "y")
        for t in items:
            if t.get_visible() and t.get_text().strip():
                out.append((repr(t.get_text()), ax, t.get_window_extent(renderer)))
    return out


def _plots_data(ax) -> bool:
    return ax.axison and not ax.images and ax.get_label() != "<colorbar>" and bool(ax.lines or ax.collections)


def layout_problems(fig) -> list[str]:
    """What makes a figure hard to read, as far as a program can tell.

    Checked: every axes that plots data has a y label with a unit (``[...]``
    or ``(dimensionless)``); no label, title or legend entry is a code
    identifier (``body_acceleration_m_s2``); no axis shows a multiplier
    (``1e-5``) apart from its label; no legend covers a plotted point or line
    of any axes; no two texts (labels, tick labels, titles,
    annotations, legends) overlap; every annotation lies inside its axes; an
    x axis shows at least three labelled ticks.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure, complete (it is drawn to lay it out).

    Returns
    -------
    list of str
        One sentence per problem; empty if none.
    """
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    problems = []
    legends = [lg for lg in [ax.get_legend() for ax in fig.axes] + list(fig.legends) if lg is not None]
    for ax in fig.axes:
        if not _plots_data(ax):
            continue
        name = ax.get_title() or ax.get_ylabel() or "an axes"
        if not _UNIT.search(ax.get_ylabel()):
            problems.append(f"axes {name!r}: y label {ax.get_ylabel()!r} has no unit in [..] or '(dimensionless)'")
        for axis in (ax.xaxis, ax.yaxis):
            offset = axis.get_offset_text()
            if offset.get_visible() and offset.get_text().strip():
                problems.append(f"axes {name!r}: a multiplier {offset.get_text()!r} apart from the axis label "
                                "(scale the data to a prefixed unit instead)")
        shown = _drawn_ticklabels(ax, renderer, "x")
        # an axis whose tick labels are hidden (a shared x axis) has none shown, and is not counted
        if 0 < len(shown) < 3:
            problems.append(f"axes {name!r}: only {len(shown)} labelled x ticks")
    for ax in fig.axes:
        texts = [ax.title, ax.xaxis.label, ax.yaxis.label]
        lg = ax.get_legend()
        texts += lg.get_texts() if lg is not None else []
        for t in texts:
            if _IDENTIFIER.search(t.get_text()):
                problems.append(f"text {t.get_text()!r} contains a code identifier")
    for lg in legends:
        box = lg.get_window_extent(renderer)
        for ax in fig.axes:
            if not _plots_data(ax):
                continue
            xy = _data_points(ax)
            hit = (xy[:, 0] > box.x0) & (xy[:, 0] < box.x1) & (xy[:, 1] > box.y0) & (xy[:, 1] < box.y1)
            if np.any(hit):
                problems.append(f"the legend {[t.get_text() for t in lg.get_texts()][:2]}... covers "
                                f"{int(hit.sum())} plotted points of axes {ax.get_title() or ax.get_ylabel()!r}")
    texts = _texts(fig, renderer) + [(f"legend {[t.get_text() for t in lg.get_texts()][:1]}", lg,
                                      lg.get_window_extent(renderer)) for lg in legends]
    for (a, _, ba), (b, _, bb) in itertools.combinations(texts, 2):
        if ba.width and bb.width and ba.overlaps(bb):
            overlap_w = min(ba.x1, bb.x1) - max(ba.x0, bb.x0)
            overlap_h = min(ba.y1, bb.y1) - max(ba.y0, bb.y0)
            if overlap_w > 1.0 and overlap_h > 1.0:
                problems.append(f"{a} and {b} overlap")
    for ax in fig.axes:
        if not ax.axison:
            continue
        box = ax.get_window_extent(renderer)
        for t in ax.texts:
            e = t.get_window_extent(renderer)
            if t.get_visible() and t.get_text() and (e.x0 < box.x0 - 1 or e.x1 > box.x1 + 1 or e.y0 < box.y0 - 1
                                                     or e.y1 > box.y1 + 1):
                problems.append(f"annotation {t.get_text()!r} reaches outside its axes")
    return problems


def save(fig, path: Path) -> Path:
    """Check the layout, save without the metadata that would change the bytes between runs, and close the figure.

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

    Raises
    ------
    ValueError
        If :func:`layout_problems` finds any (the figure is closed, nothing written).
    """
    with plt.rc_context(STYLE):
        problems = layout_problems(fig)
    if problems:
        plt.close(fig)
        raise ValueError(f"{path.name}: " + "; ".join(problems))
    with plt.rc_context(STYLE), results.output_file(path) as tmp:
        fig.savefig(tmp, metadata={"Software": None}, bbox_inches="tight")
    plt.close(fig)
    return path
