"""The figures' layout: legends off the data, units on the axes, no colliding or clipped text.

The checker (qcar.repro.plotting.layout_problems, which plotting.save
enforces) is tested on figures built to have each fault, then the project's
figures are built through the library and the cheap stage scripts and must
pass it.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from qcar.repro import panels, plotting, results, roadtests, series  # noqa: E402
from qcar.science import models  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _dense_axes(label: str = "y [m]"):
    """An axes filled edge to edge by a fast sine: any legend inside it covers part of it."""
    fig, ax = plotting.figure(figsize=(6, 3), layout="constrained")
    t = np.linspace(0, 10, 4000)
    ax.plot(t, np.sin(2 * np.pi * 3 * t), label="a curve")
    ax.set(xlabel="time [s]", ylabel=label, xlim=(0, 10))
    return fig, ax


# --- the checker finds each fault it is meant to find, and only then ---------------------------------------------

def test_a_legend_inside_a_filled_axes_is_reported():
    fig, ax = _dense_axes()
    ax.legend(loc="upper right")
    assert any("covers" in p for p in plotting.layout_problems(fig))


def test_a_legend_over_a_line_between_its_points_is_reported():
    # two points far apart, the legend between them: only the segment joining them passes under it
    fig, ax = plotting.figure(figsize=(6, 3))
    ax.plot([0, 10], [0.5, 0.5], label="a long line")
    ax.set(xlim=(0, 10), ylim=(0, 1), xlabel="x [m]", ylabel="y [m]")
    ax.legend(loc="center")
    assert any("covers" in p for p in plotting.layout_problems(fig))


def test_a_legend_below_the_axes_is_clean():
    fig, ax = _dense_axes()
    plotting.legend_below(ax)
    assert plotting.layout_problems(fig) == []


def test_a_legend_in_an_empty_corner_is_clean():
    fig, ax = plotting.figure(figsize=(6, 3))
    t = np.linspace(0, 1, 200)
    ax.plot(t, t, label="rising")            # lower left to upper right: the upper left corner is empty
    ax.set(xlim=(0, 1), ylim=(0, 1), xlabel="x [m]", ylabel="y [m]")
    ax.legend(loc="upper left")
    assert plotting.layout_problems(fig) == []


@pytest.mark.parametrize("label, ok", [("deflection", False), ("ratio ||x_s|| / ||x_r||", False),
                                       ("deflection [m]", True), ("singular value / largest (dimensionless)", True)])
def test_an_axis_needs_a_unit(label, ok):
    fig, ax = _dense_axes(label)
    plotting.legend_below(ax)
    assert any("no unit" in p for p in plotting.layout_problems(fig)) != ok


@pytest.mark.parametrize("label, ok", [(f"|{models.ACCELERATION} / road| [-]", False), ("x_s − x_u [m]", True),
                                       ("ω_n [rad/s]", True)])
def test_code_identifiers_are_reported_and_subscripts_are_not(label, ok):
    fig, ax = _dense_axes(label)
    plotting.legend_below(ax)
    assert any("code identifier" in p for p in plotting.layout_problems(fig)) != ok


def test_colliding_and_clipped_annotations_are_reported():
    fig, ax = _dense_axes()
    plotting.legend_below(ax)
    ax.text(5, 0, "one label", fontsize=9)
    ax.text(5.05, 0.02, "another label", fontsize=9)
    ax.text(9.9, 0.5, "runs off the edge", fontsize=9)
    problems = plotting.layout_problems(fig)
    assert any("overlap" in p for p in problems)
    assert any("outside its axes" in p for p in problems)


def test_a_log_axis_with_two_tick_labels_is_reported_until_ticks_are_added():
    fig, ax = plotting.figure(figsize=(5, 3))
    w = np.geomspace(0.5, 90, 100)
    ax.loglog(w, 1 / w)
    ax.set(xlim=(0.5, 90), xlabel="ω [rad/s]", ylabel="gain [-]")
    assert any("labelled x ticks" in p for p in plotting.layout_problems(fig))
    plotting.log_ticks(ax.xaxis)
    assert plotting.layout_problems(fig) == []


def test_save_refuses_a_faulty_figure_and_writes_nothing(tmp_path):
    fig, ax = _dense_axes()
    ax.legend(loc="center")
    with pytest.raises(ValueError, match="covers"):
        plotting.save(fig, tmp_path / "bad.png")
    assert not (tmp_path / "bad.png").exists()


# --- Chapter 5: the signals' units, and the figures drawn through the library ------------------------------------

def test_chapter_5_axis_units_follow_the_models_units():
    # the unit in brackets is the signal's SI unit of qcar.science.models.UNITS (written there with ^2)
    for key, _, _ in roadtests.ROWS:
        label = roadtests.axis_label("fig_5_4_to_5_9_mathematical", key)
        assert label.endswith(f"[{models.UNITS[key].replace('^2', '²')}]"), label
    assert "performance output z = body acceleration" in roadtests.axis_label("fig_5_10_to_5_15_tuned",
                                                                              models.ACCELERATION)
    assert "control signal u = actuator force" in roadtests.axis_label("fig_5_10_to_5_15_tuned", models.FORCE)
    # the black-box design runs in its model's units, not SI
    assert roadtests.axis_label("fig_5_16_to_5_21_n4s4", models.FORCE).endswith("[DAQ units]")
    with pytest.raises(KeyError, match="not a road-test stage"):
        roadtests.axis_label("fig_9_9", models.FORCE)


def _synthetic_panels(t: np.ndarray) -> list[dict]:
    """Two roads: an open loop, a loop that diverges (grows to 1e21), and one that stops early."""
    rng = np.random.default_rng(5)
    out = []
    for road in range(2):
        base = {models.DEFLECTION: 0.01 * np.sin(7 * t + road), models.ACCELERATION: 5 * np.sin(30 * t),
                models.FORCE: np.zeros_like(t)}
        good = {k: 0.5 * v + 0.001 * rng.standard_normal(t.size) for k, v in base.items()}
        good[models.FORCE] = 40 * np.sin(11 * t)
        blow = {k: np.sin(13 * t) * np.exp(t * 2.4) for k in base}
        n = t.size // 3
        stopped = {k: v[:n] * 3 for k, v in good.items()}
        stopped.update(aborted=True, aborted_at_s=float(t[n]))
        out.append({"road": road, "curves": [("open loop (linear)", "black", "-", base),
                                             ("closed loop, diverging", "tab:red", "-", blow),
                                             ("closed loop, good", "tab:green", "-", good),
                                             ("closed loop, stopped", "tab:orange", "--", stopped)]})
    return out


@pytest.mark.parametrize("group", ["fig_5_4_to_5_9_mathematical", "fig_5_16_to_5_21_n4s4"])
def test_every_chapter_5_figure_is_clean(group):
    t = np.arange(20000) / 1000.0
    data = roadtests.figure_data(group, "a design", t, _synthetic_panels(t))
    assert list(data) == roadtests.thesis_figure_names(group)
    for name, (meta, columns) in data.items():
        fig = panels.thesis_figure(meta, columns)
        assert plotting.layout_problems(fig) == [], name
        ax = fig.axes[0]
        assert ax.get_ylabel() == roadtests.axis_label(group, meta["signal"])
        # the diverging loop is clipped, so the open loop still spans a readable part of the axis
        lo, hi = ax.get_ylim()
        assert np.max(np.abs(columns["open_loop_linear_max"])) > 0.05 * (hi - lo) or meta["signal"] == models.FORCE
        plt.close(fig)


def test_the_overview_grid_is_clean():
    t = np.arange(20000) / 1000.0
    fig = roadtests.group_figure("Figs. 5.4-5.9, a design", t, _synthetic_panels(t), "fig_5_4_to_5_9_mathematical")
    assert plotting.layout_problems(fig) == []
    # the control row is scaled to the well-behaved loops, not to the diverging one's 1e21
    assert max(abs(v) for v in fig.axes[2].get_ylim()) < 1e4


def test_a_thesis_figure_names_a_missing_column():
    t = np.arange(2000) / 1000.0
    name, (meta, columns) = next(iter(roadtests.figure_data("fig_5_4_to_5_9_mathematical", "d", t,
                                                            _synthetic_panels(t)).items()))
    del columns[meta["curves"][0]["column"] + "_min"]
    with pytest.raises(KeyError, match="no column"):
        panels.thesis_figure(meta, columns)


# --- the stage scripts' figures ------------------------------------------------------------------------------------

CHEAP_STAGES = ["fig_2_4_amplitude_peaks", "fig_2_5_suspension_peaks", "fig_4_6_identifiability", "fig_4_6_sine_test",
                "fig_4_7_bode_tuned", "fig_4_11_sine_sum_inputs", "fig_5_3_road_profiles"]


@pytest.mark.parametrize("stage", CHEAP_STAGES)
def test_stage_figures_are_clean(stage, load_stage, monkeypatch):
    """Run the stage with its writers stubbed out (the checkout is not touched) and check what it draws."""
    drawn = []

    def capture(fig, path):
        drawn.append((path.name, plotting.layout_problems(fig)))
        plt.close(fig)
        return path

    monkeypatch.setattr(plotting, "save", capture)
    monkeypatch.setattr(results, "write_json", lambda path, *a, **k: path)
    monkeypatch.setattr(results, "write_text", lambda path, *a, **k: path)
    monkeypatch.setattr(series, "write_csv", lambda path, *a, **k: path)
    load_stage(stage).main()
    assert drawn, f"{stage} drew no figure"
    for name, problems in drawn:
        assert problems == [], name


def test_an_axis_multiplier_apart_from_the_label_is_reported():
    fig, ax = _dense_axes("residual [m]")
    plotting.legend_below(ax)
    ax.lines[0].set_ydata(1e-5 * ax.lines[0].get_ydata())
    ax.relim()
    ax.autoscale_view()
    assert any("multiplier" in p for p in plotting.layout_problems(fig))
