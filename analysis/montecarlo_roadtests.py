"""Beyond the thesis: Monte Carlo of the §5.2 road tests over what the data allow the rig to be.

The tuned design's re-synthesised H∞ controller (tab_5_synthesis) in closed
loop on draws of the uncertainty description (qcar.repro.uncertainty) around
the §4.3.2 values and around the rig stand-in (the Table 4.1 fit), on both
§5.2 roads and an ISO 8608 road: the linear model for every draw, the MuJoCo
rig (saturation, stroke stops) for the first draws of the stand-in.  Per
case: the probability that the sampled loop is unstable, the distributions of
deflection, body acceleration, its ISO 2631 weighted RMS and the force
against the XTB38 continuous force.  The published Appendix controllers are
unstable on their own physical plants at the nominal and are not run
(``published_nominal_radius``).  The worst ISO 2631 weighted RMS over the
fitted box is searched per road on the linear model and run on the MuJoCo
rig (``worst_case_iso2631``, checked in ``checks``).  The Dask scale-out is qcar.sim.study; the
study folders (chunks, worst runs as recordings) are under build/montecarlo/.

Writes results/montecarlo_roadtests.json and figures/fig_6_2_montecarlo_roadtests.png (named, like the
μ figure, by the section of the thesis whose open question it answers).
"""

from __future__ import annotations

import numpy as np

from qcar.sim import roadtest, study

from qcar.repro import montecarlo, paths, plotting, results

NAME = "montecarlo_roadtests"
FIGURE = "fig_6_2_montecarlo_roadtests"
#: how each road is named in the figure (the study's road keys are identifiers)
ROAD_LABELS = {"iso_8608_C": "ISO 8608 class C road"}


def _road_label(name: str) -> str:
    return ROAD_LABELS.get(name, name.replace("_", " "))


def _hist(ax, res, key, names, scale, xlabel, label_prefix="", style="-", vline=None):
    stable = np.asarray(res["stable"], bool)
    for j, (name, color) in enumerate(zip(names, ("c", "m", "0.3"))):
        v = np.asarray(res[key])[:, j][stable] * scale
        v = v[np.isfinite(v)]
        if v.size:
            # each histogram sums to 1, so the rig's fewer draws compare with the linear model's
            ax.hist(v, bins=40, histtype="step", color=color, ls=style, weights=np.full(v.size, 1.0 / v.size),
                    label=f"{label_prefix}{_road_label(name)}")
    if vline is not None:
        ax.axvline(vline, color="r", lw=1, ls=":", label="XTB38 continuous force")
    ax.set_xlabel(xlabel)


def main() -> None:
    p = results.params(montecarlo.SECTION)
    seed = int(p["study_seed"])
    limit = roadtest.xtb38_limits()["continuous_force_N"]
    values: dict = {"controller": "tuned design, re-synthesised H∞ (tab_5_synthesis)",
                    "published_nominal_radius": {
                        "value": montecarlo.published_nominal_radii(),
                        "note": "spectral radius of the published Appendix A / B controllers' 1 kHz loops on their "
                                "own physical plants at the nominal; above 1 they diverge on every draw, so they "
                                "are not run"},
                    "force_limit_N": limit, "cases": {}}
    runs = {}
    # one local cluster for the three studies (its start-up is paid once)
    with study.cluster(int(p["workers"])) as client:
        for case in montecarlo.CASES:
            runs[(case, "linear")] = montecarlo.run_case(case, "linear", n=int(p["linear_draws"]),
                                                          chunk_size=int(p["linear_chunk"]), study_seed=seed,
                                                          n_worst=int(p["worst_recordings"]), client=client)
        runs[("fitted", "mujoco")] = montecarlo.run_case("fitted", "mujoco", n=int(p["mujoco_draws"]),
                                                          chunk_size=int(p["mujoco_chunk"]), study_seed=seed,
                                                          duration_s=float(p["mujoco_duration_s"]),
                                                          n_worst=int(p["worst_recordings"]), client=client)
        # the worst comfort over the fitted box: searched on the linear model, run on the MuJoCo rig
        wc = montecarlo.worst_cases("fitted", runs[("fitted", "linear")], seed, client=client)
    values["worst_case_iso2631"] = wc
    for (case, path), r in runs.items():
        s = r["summary"]
        values["cases"].setdefault(case, {})[path] = {
            "summary": s, "duration_s": r["duration_s"], "worst": r["worst"],
            "worst_recordings_in": f"build/montecarlo/{case}-{path}-n{s['n_draws']}-<hash of the study and code>/",
            "p_unstable": {"value": s["p_unstable"], "standard_error": s["p_unstable_standard_error"],
                           "note": f"{s['n_unstable']} of {s['n_draws']} draws have a sampled loop with spectral "
                                   f"radius >= 1, {s['n_marginal']} draws within 1e-6 of 1 (the controller keeps a slow, lightly damped "
                                   "pole near the unit circle); a prediction from the uncertainty description, "
                                   "not a measurement"}}
    ok = {road: r["linear"]["beats_the_draws"] and r["linear"]["local_optimum"] and r["mujoco"]["confirmed"]
          for road, r in wc["roads"].items()}
    values["checks"] = {
        "expected": {"value": True, "note": "what each check must give"},
        "worst_case_confirmed": {
            "value": bool(all(ok.values())),
            "note": f"per road, the searched worst ISO 2631 weighted RMS over the fitted box is a local optimum of "
                    f"the search, at least that of the worst draws of the {wc['in_box_draws']} of {wc['n_draws']} that lie "
                    "in the box (re-simulated the same way), and on the MuJoCo rig (whole road, saturation and stops) "
                    "larger than both the nominal's and that draw's: "
                    + "; ".join(f"{_road_label(road)} {'yes' if ok[road] else 'no'} (linear {r['linear']['value']:.4g}, "
                                f"rig {r['mujoco']['worst']:.4g} against nominal {r['mujoco']['nominal']:.4g} and "
                                f"draw {r['mujoco']['largest_in_box_draw']:.4g} m/s²)"
                                for road, r in wc["roads"].items())}}
    fig, axes = plotting.figure(nrows=2, ncols=3, figsize=(16, 8.0), layout="constrained")
    for row, case in enumerate(montecarlo.CASES):
        lin = runs[(case, "linear")]
        s = lin["summary"]
        for col, (key, scale, xlabel) in enumerate((("iso2631_weighted_rms_m_s2", 1.0, "ISO 2631 W_k weighted RMS [m/s²]"),
                                                    ("deflection_peak_m", 100.0, "peak suspension deflection [cm]"),
                                                    ("force_peak_N", 1.0, "peak actuator force [N]"))):
            ax = axes[row, col]
            _hist(ax, lin["results"], key, lin["roads"], scale, xlabel, "linear (no saturation), ",
                  vline=limit if key == "force_peak_N" else None)
            if case == "fitted" and key == "iso2631_weighted_rms_m_s2":
                for name, color in zip(lin["roads"], ("c", "m", "0.3")):
                    ax.axvline(wc["roads"][name]["linear"]["value"], color=color, lw=1.2, ls="-.",
                               label=f"worst over the box, {_road_label(name)}")
            if case == "fitted":
                mj = runs[("fitted", "mujoco")]
                _hist(ax, mj["results"], key, mj["roads"], scale, xlabel,
                      f"MuJoCo rig (saturated, first {mj['duration_s']:g} s), ",
                      style="--")
            ax.set_ylabel("share of the stable draws (dimensionless)")
            if col == 0:
                ax.set_title(f"{case}: {s['n_draws']} draws, P(unstable) = {s['p_unstable']:.1%}", fontsize=9)
        # one legend per row, right of its last panel, where it covers no histogram
        handles, names = axes[row, 0].get_legend_handles_labels()
        limit_handles, limit_names = axes[row, 2].get_legend_handles_labels()
        extra = [(h, n) for h, n in zip(limit_handles, limit_names) if n == "XTB38 continuous force"]
        plotting.legend_right(axes[row, 2], handles=handles + [h for h, _ in extra],
                              labels=names + [n for _, n in extra], fontsize=6)
    fig.suptitle("Monte Carlo of the §5.2 road tests: re-synthesised H∞ controller (tuned design) over the "
                 "uncertainty description (stable draws)", fontsize=10)
    plotting.save(fig, paths.figure(FIGURE))
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    for (case, path), r in runs.items():
        s = r["summary"]
        print(f"{case} {path}: {s['n_draws']} draws, P(unstable) = {s['p_unstable']:.4f} ± "
              f"{s['p_unstable_standard_error']:.4f}; computed {len(r['run']['computed'])} chunk(s), "
              f"reused {len(r['run']['reused'])}")


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
