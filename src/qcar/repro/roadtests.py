"""The Figs. 5.4-5.27 stages: road-test runs to results, the overview grids, one file per thesis figure.

The simulation (runs, metrics, rounding sets) is :mod:`qcar.sim.roadtest`;
this module reads the pipeline's parameters and saved controllers, writes the
results and draws the figures.

Each road-test stage draws an overview grid (rows: deflection, performance
output, control signal; columns: the two roads) from the full records, and
writes what each thesis figure of the grid shows to
``results/fig_5_<n>_<what>.json`` (the thesis caption, the curves' labels and
styles) and ``results/fig_5_<n>_<what>.csv`` (the curves).  A 20 s record at
1 kHz is 20 000 samples a curve, more than a figure has pixels across, so the
CSV keeps each curve's minimum and maximum over every :data:`BUCKET`
samples: the envelope a line drawn at the figure's resolution covers, peaks
included.  :func:`draw_thesis_figure` draws one figure from those two files,
so a figure is rebuilt without re-running the road tests.

Examples
--------
>>> thesis_figure_names("fig_5_4_to_5_9_mathematical")[:2]
['fig_5_4_mathematical_input1_deflection', 'fig_5_5_mathematical_input1_performance']
"""

from __future__ import annotations

import re
import textwrap
from pathlib import Path
from typing import Any

import control as ct
import numpy as np

from qcar.repro import paths, plotting, results, series
from qcar.science import models, printed, thesis
from qcar.sim import roadtest

__all__ = ["SYNTHESIS_STAGE", "BUCKET", "SIGNAL_LABELS", "ROWS", "GROUPS", "signal_label", "saved_controller",
           "synthesised_controller", "stage", "axis_label", "group_figure", "plot_group", "thesis_figure_names",
           "figure_curves", "envelope", "figure_data", "write_thesis_figures"]

SYNTHESIS_STAGE = "tab_5_synthesis"

# Samples per envelope bucket: 25 ms at 1 kHz, about one pixel column of a
# 20 s record drawn by draw_thesis_figure.
BUCKET = 25

# What a signal is called on an axis, and its SI unit.  The performance output
# z of the generalized plant is the body (upper mass) acceleration and the
# control signal u the actuator force (qcar.science.plant.generalized_plant's
# defaults, thesis §5.1: "the upper mass acceleration is taken as the
# performance output").
SIGNAL_LABELS = {
    models.DEFLECTION: ("suspension deflection y = x_s − x_u", "m"),
    models.ACCELERATION: ("performance output z = body acceleration", "m/s²"),
    models.FORCE: ("control signal u = actuator force", "N"),
    models.ROAD: ("road displacement x_r", "m"),
    models.BODY_DISPLACEMENT: ("body displacement x_s", "m"),
}


def signal_label(signal: str, unit: str | None = None) -> str:
    """The axis label of a signal: what it is and, in brackets, its unit.

    Parameters
    ----------
    signal : str
        A signal name of :mod:`qcar.science.models` (a key of :data:`SIGNAL_LABELS`).
    unit : str, optional
        The unit, if not the SI one (a black-box model's data-acquisition units).

    Returns
    -------
    str
        E.g. ``"control signal u = actuator force [N]"``.

    Raises
    ------
    KeyError
        If the signal has no label.
    """
    if signal not in SIGNAL_LABELS:
        raise KeyError(f"signal {signal!r} has no axis label; labelled: {sorted(SIGNAL_LABELS)}")
    words, si = SIGNAL_LABELS[signal]
    return f"{words} [{unit or si}]"


# The grid's rows, each a thesis figure: signal, axis label (SI), the figure name's suffix.
ROWS = ((models.DEFLECTION, signal_label(models.DEFLECTION), "deflection"),
        (models.ACCELERATION, signal_label(models.ACCELERATION), "performance"),
        (models.FORCE, signal_label(models.FORCE), "control"))

# The designs whose road tests run on a black-box model, in its data-acquisition units rather than SI.
_DAQ_UNIT_DESIGNS = ("n4s4",)

# Each road-test stage: its first thesis figure and the word its figure names carry.
# The thesis numbers a stage's figures road by road, three a road (Figs. 5.4-5.6 road 1, 5.7-5.9 road 2).
GROUPS = {"fig_5_4_to_5_9_mathematical": (4, "mathematical"), "fig_5_10_to_5_15_tuned": (10, "tuned"),
          "fig_5_16_to_5_21_n4s4": (16, "n4s4"), "fig_5_22_to_5_27_real_system": (22, "real_system")}

# Two captions of Figs. 5.22-5.27 name the other input than their place in
# the sequence (5.23 "second input" among the first experiment's, 5.25 "first
# input" among the second's); the figures follow the sequence.
_CAPTION_NOTES = {
    23: "the caption says 'second input'; the figure sits among the first experiment's (Figs. 5.22-5.24)",
    25: "the caption says 'first input'; the figure sits among the second experiment's (Figs. 5.25-5.27)",
}


def saved_controller(stage_name: str, path: str, name: str) -> ct.StateSpace:
    """A verified controller {A, B, C, D} that a stage saved in its results.

    Parameters
    ----------
    stage_name : str
        The stage whose ``results/<stage_name>.json`` holds the controller.
    path : str
        Dotted path of the controller's ``{A, B, C, D}`` under ``values``.
    name : str
        Name of the returned system.

    Returns
    -------
    control.StateSpace
        The controller, deflection in, force out.
    """
    m: Any = results.read_json(paths.result(stage_name))["values"]
    for part in path.split("."):
        m = m[part]
    return ct.ss(np.array(m["A"]), np.array(m["B"]), np.array(m["C"]), np.array(m["D"]),
                 inputs=[models.DEFLECTION], outputs=[models.FORCE], name=name)


def synthesised_controller(key: str) -> ct.StateSpace:
    """The verified controller the tab_5_synthesis stage saved for a design (N4S4: the pole-region one).

    Parameters
    ----------
    key : str
        Design key of :data:`qcar.science.models.DESIGNS`.

    Returns
    -------
    control.StateSpace
        The re-synthesised controller.
    """
    path = f"{key}.region_design.controller" if key == "n4s4" else f"{key}.controller"
    return saved_controller(SYNTHESIS_STAGE, path, f"K_{key}_resynthesised")


def stage(name: str, key: str, figures: str) -> dict[str, Any]:
    """The body of each Figs. 5.x figure-group stage: runs, overview grid, figure data, results file.

    Parameters
    ----------
    name : str
        Stage name (a key of :data:`GROUPS`); names the grid and the results file.
    key : str
        Design key of :data:`qcar.science.models.DESIGNS`.
    figures : str
        The thesis figures the grid covers, for its title (``"5.4-5.9"``).

    Returns
    -------
    dict
        The values written to ``results/<name>.json``.
    """
    road_section = results.params("road_test")
    limit = roadtest.xtb38_limits()["continuous_force_N"]
    values, panels, t = roadtest.design_runs(key, synthesised_controller(key), road_section, results.params("rig"),
                                             limit)
    pub = [r["published_unsaturated"] for r in values["roads"]]
    values["published_peak_force"] = {"value": max(r["force_peak_N"] for r in pub),
                                      "note": "largest |u| the published controller demands on the linear model over both "
                                              f"roads (no saturation); XTB38 continuous {limit:g} N"}
    rr = roadtest.rounding_set_forces(key, road_section, limit)
    values["rounding_set_force"] = rr
    stable = bool(printed.spectral_abscissa(printed.closed_loop(models.DESIGNS[key].evaluation_plant(),
                                                                 models.DESIGNS[key].controller())) < 0)
    record = (f"the printed loop is {'stable' if stable else 'unstable'}; its {road_section['duration_s']:g} s records "
              f"peak at {values['published_peak_force']['value']:.4g}")
    unit = "N" if key in ("mathematical", "tuned") else "(the model's input units)"
    note = f"{record} {unit}; {roadtest.rounding_note(rr, values['design'], unit)}"
    lo, hi = rr["exceeds_range"]
    values["published_exceeds_continuous_force"] = {
        "value": bool(not all(r["within_continuous_force"] for r in pub)), "range": [lo, hi],
        "fraction": rr["exceeds_fraction"], "printed_loop_stable": stable, "note": note}
    values["published_within_continuous_force"] = {
        "value": bool(all(r["within_continuous_force"] for r in pub)), "range": [not hi, not lo],
        "fraction": 1.0 - rr["exceeds_fraction"], "printed_loop_stable": stable, "note": note}
    plot_group(paths.figure(name), f"Figs. {figures}, {values['design']}", t, panels, group=name)
    write_thesis_figures(name, values["design"], t, panels)
    results.write_json(paths.result(name), {"stage": name, "values": values})
    return values


def axis_label(group: str, key: str) -> str:
    """The y label of one signal's axis in a road-test stage's figures, with the unit its runs are in.

    Parameters
    ----------
    group : str
        The road-test stage (a key of :data:`GROUPS`).
    key : str
        The signal (a :data:`ROWS` entry).

    Returns
    -------
    str
        The label; SI units, except for a black-box design's runs, which are
        in its model's data-acquisition units.

    Raises
    ------
    KeyError
        If ``group`` is not a road-test stage.
    """
    if group not in GROUPS:
        raise KeyError(f"{group!r} is not a road-test stage; known: {sorted(GROUPS)}")
    return signal_label(key, "DAQ units" if GROUPS[group][1] in _DAQ_UNIT_DESIGNS else None)


def group_figure(title: str, t: np.ndarray, panels: list[dict[str, Any]], group: str | None = None):
    """The overview grid. Rows: deflection, performance output, control signal; columns: the two roads.

    Curves that leave the open loop's range (an unstable loop) are clipped and
    said so.  Each column's legend sits under it, where it hides no data.  The
    one-file-per-figure versions are :func:`qcar.repro.panels.draw_thesis_figure`'s.

    Parameters
    ----------
    title : str
        The figure's title.
    t : numpy.ndarray
        Sample times [s].
    panels : list of dict
        One per column: ``road`` (index) and ``curves``, a list of
        ``(label, color, style, signals)``.
    group : str, optional
        The road-test stage, for the units of its axes (:func:`axis_label`); SI if not given.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not saved).
    """
    fig, axes = plotting.figure(nrows=3, ncols=len(panels), figsize=(5.6 * len(panels), 9.0), sharex=True,
                                layout="constrained")
    axes = np.atleast_2d(axes).reshape(3, len(panels))
    for j, panel in enumerate(panels):
        base = {_slug(label): label for label, *_ in panel["curves"]}
        notes: dict[str, list[str]] = {}
        for i, (key, ylabel, _) in enumerate(ROWS):
            ax = axes[i, j]
            curves = figure_curves(panel, key)
            # the widest curve (a diverging loop) at the back, so that it does not cover the others
            spans = [float(np.max(np.abs(c["y"]))) for c in curves]
            for rank, k in enumerate(sorted(range(len(curves)), key=lambda k: -spans[k])):
                c = curves[k]
                label = base[c["column"]]
                for extra in c["label"][len(label):].strip()[1:-1].split(") ("):
                    if extra.startswith("leaves"):
                        notes.setdefault(label, []).append(f"{ROWS[i][2]} clipped at {extra.split()[1].rstrip(':')}")
                    elif extra:
                        notes.setdefault(label, []).append(extra)
                ax.plot(t[: c["y"].size], c["y"], c["style"], color=c["color"], lw=0.9, label=label, zorder=2 + rank)
            # wrapped: a row of the grid is shorter than the label
            ax.set_ylabel(textwrap.fill(ylabel if group is None else axis_label(group, key), 28), fontsize=8)
            if i == 0:
                ax.set_title(f"road {panel['road'] + 1}")
            if i == 2:
                ax.set_xlabel("time [s]")
        # one legend a column, under its bottom axes: the same runs are drawn in every row
        drawn = {}
        for ax in axes[:, j]:
            for h, lb in zip(*ax.get_legend_handles_labels()):
                drawn.setdefault(lb, h)
        entries = {lb: drawn[lb] for lb in base.values() if lb in drawn}   # in the panel's order
        labels = [lb + (f" ({'; '.join(dict.fromkeys(notes[lb]))})" if lb in notes else "") for lb in entries]
        plotting.legend_below(axes[2, j], handles=list(entries.values()), labels=[textwrap.fill(lb, 90) for lb in labels],
                              fontsize=6.5)
    fig.suptitle(title)
    return fig


def plot_group(path: Path, title: str, t: np.ndarray, panels: list[dict[str, Any]], group: str | None = None) -> None:
    """Draw the overview grid (:func:`group_figure`) to a PNG.

    Parameters
    ----------
    path : pathlib.Path
        The PNG to write.
    title : str
        The figure's title.
    t : numpy.ndarray
        Sample times [s].
    panels : list of dict
        One per column (see :func:`group_figure`).
    group : str, optional
        The road-test stage, for the units of its axes.
    """
    plotting.save(group_figure(title, t, panels, group), path)


def thesis_figure_names(group: str) -> list[str]:
    """The names of the thesis figures a road-test stage covers, in the thesis's order.

    Parameters
    ----------
    group : str
        A key of :data:`GROUPS`.

    Returns
    -------
    list of str
        ``fig_5_<n>_<design>_input<road>_<signal>``, road by road.

    Raises
    ------
    KeyError
        If ``group`` is not a road-test stage.
    """
    if group not in GROUPS:
        raise KeyError(f"{group!r} is not a road-test stage; known: {sorted(GROUPS)}")
    first, word = GROUPS[group]
    return [f"fig_5_{first + 3 * road + i}_{word}_input{road + 1}_{suffix}"
            for road in range(2) for i, (_, _, suffix) in enumerate(ROWS)]


def _slug(label: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", label.lower()).strip("_")


def figure_curves(panel: dict[str, Any], key: str) -> list[dict[str, Any]]:
    """The curves one thesis figure shows: one signal of one road's runs, clipped to a readable range.

    A curve that leaves four times the reference range is clipped there and
    its label says so; the reference is the open loop's peak, or for the
    control signal (zero open loop) the second-largest peak, so that one
    diverging loop cannot flatten the others.

    Parameters
    ----------
    panel : dict
        One road's panel (see :func:`plot_group`).
    key : str
        The signal (a :data:`ROWS` entry).

    Returns
    -------
    list of dict
        ``column`` (CSV column stem), ``label``, ``color``, ``style``, ``y``
        (the clipped samples; shorter than the record for a stopped run).
    """
    shown = [(label, color, style, sig) for label, color, style, sig in panel["curves"]
             if key in sig and not ("aborted" in sig and np.size(sig[key]) < 2)]
    peaks = sorted(float(np.max(np.abs(sig[key]))) for *_, sig in shown)
    if key == models.FORCE:
        ref = peaks[-2] if len(peaks) > 1 else None
    else:
        first = panel["curves"][0][3]
        ref = float(np.max(np.abs(first[key]))) if key in first else None
    out = []
    for label, color, style, sig in shown:
        y = np.asarray(sig[key], dtype=float)
        lim = None if ref is None else 4.0 * max(ref, 1e-12)
        clipped = lim is not None and bool(np.any(np.abs(y) > lim))
        note = f" (diverged, stopped at {sig['aborted_at_s']:.2f} s)" if "aborted" in sig else ""
        out.append({"column": _slug(label), "color": color, "style": style,
                    "label": label + (f" (leaves ±{lim:.3g}: clipped)" if clipped else "") + note,
                    "y": np.clip(y, -lim, lim) if clipped else y})
    return out


def envelope(y: np.ndarray, n: int, bucket: int = BUCKET) -> tuple[np.ndarray, np.ndarray]:
    """Minimum and maximum of ``y`` over consecutive buckets of samples, NaN past its end.

    Parameters
    ----------
    y : numpy.ndarray
        Samples (a stopped run's are fewer than the record's ``n``).
    n : int
        Samples in the full record.
    bucket : int
        Samples a bucket.

    Returns
    -------
    lo, hi : numpy.ndarray
        Per bucket of the full record; NaN where ``y`` has no sample.

    Raises
    ------
    ValueError
        If ``y`` is longer than the record or ``bucket`` is not positive.
    """
    if bucket < 1:
        raise ValueError(f"bucket must be a positive number of samples, got {bucket}")
    if y.size > n:
        raise ValueError(f"{y.size} samples for a record of {n}")
    m = -(-n // bucket)
    padded = np.full(m * bucket, np.nan)
    padded[: y.size] = y
    blocks = padded.reshape(m, bucket)
    filled = ~np.all(np.isnan(blocks), axis=1)
    lo, hi = np.full(m, np.nan), np.full(m, np.nan)
    lo[filled] = np.nanmin(blocks[filled], axis=1)
    hi[filled] = np.nanmax(blocks[filled], axis=1)
    return lo, hi


def _number(name: str) -> int:
    return int(name.split("_")[2])


def figure_data(group: str, design: str, t: np.ndarray,
                panels: list[dict[str, Any]]) -> dict[str, tuple[dict[str, Any], dict[str, np.ndarray]]]:
    """What each thesis figure of a road-test stage shows: its description and its curves' envelopes.

    Parameters
    ----------
    group : str
        The road-test stage (a key of :data:`GROUPS`).
    design : str
        What the figures show, for their titles (the design's label).
    t : numpy.ndarray
        Sample times of the full record [s].
    panels : list of dict
        The two roads' panels (see :func:`group_figure`), road 1 first.

    Returns
    -------
    dict
        Figure name → ``(meta, columns)``: ``meta`` as written to
        ``results/<figure>.json`` (caption, axis label, curves' labels and
        styles), ``columns`` the CSV's (``time_s`` and each curve's
        ``<column>_min`` and ``_max``).

    Raises
    ------
    ValueError
        If there are not two panels (the thesis's two inputs).
    """
    if len(panels) != 2:
        raise ValueError(f"{group}: {len(panels)} road panels, the thesis figures have two inputs")
    names = thesis_figure_names(group)
    dt = float(t[1] - t[0])
    out = {}
    for road, panel in enumerate(panels):
        for i, (key, _, _) in enumerate(ROWS):
            name = names[3 * road + i]
            n = _number(name)
            curves = figure_curves(panel, key)
            columns = {"time_s": t[::BUCKET]}
            for c in curves:
                columns[f"{c['column']}_min"], columns[f"{c['column']}_max"] = envelope(c["y"], t.size)
            meta = {"figure": f"5.{n}", "caption": thesis.value(f"captions.fig_5_{n}"),
                    "stage": group, "design": design, "road": road + 1, "signal": key,
                    "ylabel": axis_label(group, key),
                    "sample_rate_Hz": 1.0 / dt, "bucket_samples": BUCKET, "record_s": t.size * dt,
                    "data": f"results/{name}.csv",
                    "curves": [{k: c[k] for k in ("column", "label", "color", "style")} for c in curves]}
            if n in _CAPTION_NOTES and group == "fig_5_22_to_5_27_real_system":
                meta["caption_note"] = _CAPTION_NOTES[n]
            out[name] = (meta, columns)
    return out


def write_thesis_figures(group: str, design: str, t: np.ndarray, panels: list[dict[str, Any]]) -> list[str]:
    """Write each thesis figure's data: ``results/<figure>.json`` (caption, curves) and ``.csv`` (envelopes).

    Parameters
    ----------
    group : str
        The road-test stage (a key of :data:`GROUPS`).
    design : str
        What the figures show, for their titles (the design's label).
    t : numpy.ndarray
        Sample times of the full record [s].
    panels : list of dict
        The two roads' panels (see :func:`group_figure`), road 1 first.

    Returns
    -------
    list of str
        The figure names written.
    """
    data = figure_data(group, design, t, panels)
    for name, (meta, columns) in data.items():
        # 4 significant digits: a tenth of a pixel on any axis
        series.write_csv(paths.result(name, ".csv"), columns, digits=4)
        results.write_json(paths.result(name), {"stage": group, "values": meta})
    return list(data)
