"""Fig. 4.6: the sine-test results of Table 4.1 with each model's |x_s/x_r|(jω).

The measured ratio is ||x_s|| / ||x_r|| over 9 s runs (§4.3.2); for a linear
model in steady state it equals |G(jω)| with G: x_r -> x_s, which is what is
drawn here (the transient-aware re-run is the stage fig_4_6_sine_test_rig).
The N4S4 model has no x_s output; its acceleration channel gives
|x_s| = |z|/ω² in steady state, in whatever units its accelerometer channel
had (not stated).  The model fitted to Table 4.1 by the stage
fig_4_6_sine_test_rig is drawn too: it was fitted to the 9 s ratio with its
transient, so its steady-state curve here scores a little differently from
that stage's fit.

What §4.3.2 says about the curve is only "The peak frequency locations are
seen on lower frequencies"; it names no resonance.  The stage records where
Table 4.1 is largest, the low end of the tested band as params.yaml reads
"lower frequencies", and where each model's |x_s/x_r| peaks, located exactly
(qcar.science.frf.peak: the dense grid brackets the maximum, a bounded scalar search
finds it; the H∞ norm's Hamiltonian method checks the value).

Writes figures/fig_4_6_sine_test.png, results/fig_4_6_sine_test.json and
results/fig_4_6_sine_test_table_4_1.csv (Table 4.1 beside each model at its
frequencies, for `dvc plots show`).
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from qcar.science import frf, models, norms, precision, printed, printed_inputs, thesis

from qcar.repro import paths, plotting, results, series, standin

NAME = "fig_4_6_sine_test"
RATIO = "sine_test.table_4_1.ratio"
SEED = 0
# Budgets of the searches over the rounding sets: the quantities are smooth and nearly affine over
# boxes this small, and each end found is attained by a member.
SEARCH = {"n_samples": 128, "n_vertices": 32, "n_refine": 2, "refine_evaluations": 200}


def curves() -> dict[str, tuple[str, Callable[[np.ndarray], np.ndarray]]]:
    """Label and |x_s/x_r|(ω) function for each model."""
    def body(sys):
        g = models.body_displacement(sys)
        return lambda w: np.abs(frf.response(g, w, models.BODY_DISPLACEMENT, models.ROAD))

    n4 = models.appendix_c_n4s4()
    return {
        "mathematical": ("Mathematical (App. A)", body(models.appendix_a())),
        "tuned": ("Tuned (App. B, c = 27)", body(models.appendix_b())),
        "tuned_section_4_3_2": ("Tuned (§4.3.2, c = 20)", body(models.physical_model(models.QuarterCarParams.tuned()))),
        "n4s4": ("N4S4 (App. C), |z|/ω²", lambda w: np.abs(frf.response(n4, w, models.ACCELERATION, models.ROAD)) / w**2),
        # the least-squares fit to Table 4.1 (stage fig_4_6_sine_test_rig, fitted on the 9 s ratio itself)
        "fitted": ("Fitted to Table 4.1 (k_s, k_t, c)", body(models.physical_model(standin.fitted_params()))),
    }


def x_s_channels() -> dict[str, object]:
    """The x_r -> x_s channel of each model that has one, for the H∞-norm check of its peak."""
    return {"mathematical": models.appendix_a(), "tuned": models.appendix_b(),
            "tuned_section_4_3_2": models.physical_model(models.QuarterCarParams.tuned()),
            "fitted": models.physical_model(standin.fitted_params())}


def xs_ratio(A: np.ndarray, b_road: np.ndarray, w_rad_s: np.ndarray) -> np.ndarray:
    """|x_s/x_r|(jω) of a model with the physical states [x_s, x_u, v_s, v_u], by batched linear solves.

    The same quantity as ``frf.response`` of :func:`qcar.science.models.body_displacement`, without building a
    state-space object per member of a rounding set.
    """
    A = np.asarray(A, dtype=float)
    w = np.asarray(w_rad_s, dtype=float)
    n = A.shape[0]
    M = 1j * w[:, None, None] * np.eye(n)[None] - A[None]
    rhs = np.broadcast_to(np.asarray(b_road, dtype=float).reshape(n), (w.size, n))[..., None].astype(complex)
    return np.abs(np.linalg.solve(M, rhs)[:, 0, 0])


def peak_frequency_rad_s(A: np.ndarray, b_road: np.ndarray, w_grid_rad_s: np.ndarray) -> float:
    """Where |x_s/x_r| peaks (``frf.peak`` on the grid, refined); the peak must be interior to the grid."""
    pk = frf.peak(lambda w: xs_ratio(A, b_road, w), w_grid_rad_s)
    if not pk.interior:
        raise precision.PrecisionError(f"|x_s/x_r| peaks at the grid's end ({pk.w_rad_s:g} rad/s) for a member")
    return float(pk.w_rad_s)


def table_argmax_range(w_meas: np.ndarray) -> dict:
    """Location of Table 4.1's maximum over the rounding set of its printed ratios.

    An entry can be the maximum for some member iff its upper end reaches the largest lower end of the
    others; the test frequencies are the experiment's integer set-points and are taken as exact.
    """
    rs = printed_inputs.rounding_set([RATIO])
    lo, hi = (x.ravel() for x in rs.bounds(RATIO))
    cand = [i for i in range(lo.size) if hi[i] >= np.max(np.delete(lo, i))]
    order = np.argsort(-rs.nominal[RATIO].ravel())
    gap = float(rs.nominal[RATIO].ravel()[order[0]] - rs.nominal[RATIO].ravel()[order[1]])
    return {"range": [float(min(w_meas[cand])), float(max(w_meas[cand]))], "candidates_rad_s": [float(w_meas[i]) for i in cand],
            "decided": len(cand) == 1, "top_two_gap": gap, "rounding_width": float(hi[order[0]] - lo[order[0]])}


def _design_blocks(key: str) -> dict:
    """Blocks of one design with its plant free and every other part at its printed value."""
    out = {}
    for part, block_paths in printed.BLOCKS[key].items():
        for path in block_paths:
            texts = thesis.printed(path)
            exact = (list(thesis.exact_entries(path)) if part == "plant"
                     else list(np.ndindex(np.array(texts, dtype=object).shape)))
            out[path] = (texts, thesis.printed_format(path), exact)
    return out


def _plant_ab(key: str, m: dict) -> tuple[np.ndarray, np.ndarray]:
    G = printed.members(key, m).design_plant
    return np.asarray(G.A, dtype=float), np.asarray(G.B, dtype=float)[:, 0]


def peak_ranges(w: np.ndarray) -> dict:
    """The tuned models' peak frequency over their printed inputs: Appendix B's plant, the §4.3.2 parameters."""
    rs_b = printed.rounding_set("tuned", ("plant",))
    app_b = precision.value_range(lambda m: peak_frequency_rad_s(*_plant_ab("tuned", m), w), rs_b, seed=SEED, **SEARCH)
    rs_p = printed_inputs.rounding_set(printed_inputs.TUNED_PARAMETERS.values())

    def params_peak(m: dict) -> float:
        G = models.physical_model(printed_inputs.tuned_params(m))
        return peak_frequency_rad_s(np.asarray(G.A, dtype=float), np.asarray(G.B, dtype=float)[:, 0], w)
    sec = precision.value_range(params_peak, rs_p, seed=SEED, **SEARCH)
    return {"appendix_b_plant": app_b, "section_4_3_2_parameters": sec}


def fit_comparison_ranges(w_meas: np.ndarray) -> dict:
    """[fit % tuned - mathematical, rms log error tuned - mathematical] over the joint set of their printed inputs.

    The two metrics read Table 4.1's ratios and the Appendix A and B plants, so the set is the product of
    the three rounding sets (the controllers do not enter).
    """
    blocks = {**_design_blocks("mathematical"), **_design_blocks("tuned"), **printed_inputs.blocks([RATIO])}
    rs = precision.RoundingSet(blocks)

    def diffs(m: dict) -> list[float]:
        r = np.ravel(m[RATIO])
        pa, pb = xs_ratio(*_plant_ab("mathematical", m), w_meas), xs_ratio(*_plant_ab("tuned", m), w_meas)
        return [frf.fit_percent(r, pb) - frf.fit_percent(r, pa), frf.rms_log_error_db(r, pb) - frf.rms_log_error_db(r, pa)]
    out = printed_inputs.array_range(diffs, rs, seed=SEED, **SEARCH)
    out["dim"] = rs.dim
    return out


def main() -> None:
    p = results.params(NAME)
    table = thesis.value("sine_test.table_4_1")
    w_meas = np.array(table["frequency_rad_s"], dtype=float)
    r_meas = np.array(table["ratio"], dtype=float)
    band_lo, band_hi = (float(x) for x in thesis.value("sine_test.band_rad_s"))
    w = np.linspace(p["w_min_rad_s"], p["w_max_rad_s"], p["n_points"])
    k_max = int(np.argmax(r_meas))
    interior = max(frf.local_maxima(w_meas, r_meas), key=lambda t: t[1])
    # "lower frequencies" (§4.3.2), read on Fig. 4.6's linear axis as the lowest part of the tested band;
    # the lower bound is 0, not the band's edge, since a peak below the band also lies at "lower frequencies"
    low_end_hi = band_lo + p["low_end_fraction"] * (band_hi - band_lo)

    fig, axes = plotting.figure(nrows=1, ncols=2, figsize=(11, 5.4), layout="constrained")
    values: dict = {"measured": {
        "n_frequencies": len(w_meas),
        "max_ratio": float(r_meas[k_max]),
        "max_ratio_rad_s": {"value": float(w_meas[k_max]),
                            "note": f"Table 4.1's largest ratio, {r_meas[k_max]:.4g}, is at {w_meas[k_max]:g} rad/s"
                                    + (f", the lowest frequency tested (band {band_lo:g}-{band_hi:g} rad/s): the "
                                       f"curve's maximum lies below the next frequency, {w_meas[1]:g} rad/s, and "
                                       "may lie below the band" if k_max == 0 else "")},
        "largest_interior_local_maximum_rad_s": {
            "value": interior[0],
            "note": f"largest interior local maximum of Table 4.1 ({interior[1]:.4g} at {interior[0]:g} rad/s); "
                    "a bump of the data, not a resonance the thesis states"},
        "low_end_rad_s": {"value": [0.0, low_end_hi],
                          "note": f"'lower frequencies' read as up to the lowest {100 * p['low_end_fraction']:g} % "
                                  f"of the tested {band_lo:g}-{band_hi:g} rad/s band on Fig. 4.6's linear axis "
                                  f"(params.yaml)"},
    }}
    table_vs_models = {"frequency_rad_s": w_meas, "table_4_1": r_meas}
    colors = {"mathematical": plotting.COLORS["mathematical"], "tuned": plotting.COLORS["tuned"],
              "tuned_section_4_3_2": plotting.COLORS["variant"], "n4s4": plotting.COLORS["n4s4"],
              "fitted": plotting.COLORS["variant2"]}
    channels = x_s_channels()
    for key, (label, fn) in curves().items():
        pred = fn(w_meas)
        dense = fn(w)
        table_vs_models[key] = pred
        in_band = frf.peak(fn, w[(w >= w_meas[0]) & (w <= w_meas[-1])])
        pk = frf.peak(fn, w)
        values[key] = {
            "fit_percent": frf.fit_percent(r_meas, pred),
            "rms_log_error_dB": frf.rms_log_error_db(r_meas, pred),
            "ratio_at_lowest_table_frequency": float(pred[0]),
            "peak_in_table_band_rad_s": in_band.w_rad_s,
        }
        if pk.interior:
            entry = {"value": pk.w_rad_s, "magnitude": pk.magnitude,
                     "note": f"{label}: |x_s/x_r| peaks at {pk.w_rad_s:.4g} rad/s (value {pk.magnitude:.4g}; "
                             f"located exactly, the {w.size}-point grid brackets it), "
                             f"{'below' if pk.w_rad_s < band_lo else 'inside' if pk.w_rad_s <= band_hi else 'above'} "
                             f"the tested {band_lo:g}-{band_hi:g} rad/s; at {w_meas[0]:g} rad/s the model gives "
                             f"{pred[0]:.4g} where Table 4.1 has {r_meas[0]:.4g}"}
            if key in channels:
                # a second method: the H∞ norm of the x_r -> x_s channel is the same peak
                g = frf.channel(models.body_displacement(channels[key]), models.BODY_DISPLACEMENT, models.ROAD)
                h = norms.hinf_norm(g, what=f"{key} x_r -> x_s")
                entry["hinf_check"] = {"value": h.value, "peak_frequency_rad_s": h.peak_frequency_rad_s,
                                       "rel_difference": abs(h.value - pk.magnitude) / h.value}
        else:
            entry = {"value": None, "note": f"{label}: no peak in {w[0]:g}-{w[-1]:g} rad/s, the curve is largest "
                                            f"at the grid's end ({pk.w_rad_s:g} rad/s)"}
        values[key]["peak_rad_s"] = entry
        for ax in axes:
            ax.plot(w, dense, color=colors[key], lw=1.3,
                    label=f"{label}: fit {values[key]['fit_percent']:.0f} %, {values[key]['rms_log_error_dB']:.1f} dB rms")
    # Over the printed digits of each quantity's inputs (qcar.science.precision).
    am = table_argmax_range(w_meas)
    node = values["measured"]["max_ratio_rad_s"]
    node["range"] = am["range"]
    node["argmax"] = am
    node["note"] += (f"; over Table 4.1's rounding set (ratios ±{am['rounding_width'] / 2:.0e}; test frequencies "
                     f"exact set-points) " + (f"the maximum is at {am['range'][0]:g} rad/s for every member: the top "
                                              f"two printed ratios differ by {am['top_two_gap']:.4f}, more than the "
                                              f"rounding" if am["decided"] else
                                              f"several entries can be largest: {am['candidates_rad_s']} rad/s"))
    pr = peak_ranges(w)
    for key, r, what in (("tuned", pr["appendix_b_plant"], "Appendix B plant's printed entries"),
                         ("tuned_section_4_3_2", pr["section_4_3_2_parameters"], "§4.3.2 parameters (each ±0.5)")):
        entry = values[key]["peak_rad_s"]
        entry["range"] = [r.lo, r.hi]
        entry["range_first_order"] = list(r.first_order)
        entry["dominant_entries"] = [{"entry": n, "share": sh} for n, sh in r.dominant]
        entry["note"] += (f"; over the {what} the peak lies at {printed_inputs.spread_text(r, '.7g')} rad/s "
                          f"(most from {', '.join(n for n, _ in r.dominant[:2])})"
                          + (", below the tested band for every member" if r.hi < band_lo else ""))
    fm, ft = values["mathematical"]["fit_percent"], values["tuned"]["fit_percent"]
    em, et = values["mathematical"]["rms_log_error_dB"], values["tuned"]["rms_log_error_dB"]
    # The project's reading, not the thesis's sentence (which compares time records, Fig. 4.3-4.4 with
    # 4.8-4.9): does the model tuned on the sine test fit the sine test better?  Two metrics fixed in
    # advance; the claim holds only where both agree.
    values["tuned_fits_sine_test_better_than_mathematical"] = {
        "value": [bool(ft > fm), bool(et < em)],
        "note": f"fit to Table 4.1, [normalised fit %, rms log error]: tuned (App. B) {ft:.1f} % / {et:.1f} dB, "
                f"mathematical (App. A) {fm:.1f} % / {em:.1f} dB",
    }
    fc = fit_comparison_ranges(w_meas)
    (d_fit_lo, d_rms_lo), (d_fit_hi, d_rms_hi) = fc["range"]
    node = values["tuned_fits_sine_test_better_than_mathematical"]
    node["range"] = [[bool(d_fit_lo > 0), bool(d_rms_hi < 0)], [bool(d_fit_hi > 0), bool(d_rms_lo < 0)]]
    node["differences"] = dict(fc, quantities=["fit % tuned - mathematical", "rms log error tuned - mathematical [dB]"])
    dom = [", ".join(f"{d['entry']} ({d['share']:.0%})" for d in e) for e in fc["dominant_entries"]]
    node["note"] += (f"; over the joint rounding set of Table 4.1's ratios and the Appendix A and B plants "
                     f"({fc['dim']} entries) tuned - mathematical runs {d_fit_lo:.1f} to {d_fit_hi:.1f} points of fit "
                     f"(most from {dom[0]}) and {d_rms_lo:.2f} to {d_rms_hi:.2f} dB rms (most from {dom[1]}): "
                     + ("neither metric changes sign in the set, so neither boolean flips"
                        if node["range"][0] == node["range"][1] else "a metric changes sign inside the set"))
    axes[0].axvspan(0.0, low_end_hi, color="0.9", zorder=0)
    axes[0].text(low_end_hi / 2, 2.9, "'lower frequencies'\n(as read here)", ha="center", va="top", fontsize=8)
    for ax in axes:
        ax.plot(w_meas, r_meas, "o", color=plotting.COLORS["measured"], ms=4, label="Table 4.1 (measured)")
        ax.set_xlabel("frequency ω [rad/s]")
        ax.set_ylabel("ratio ||x_s|| / ||x_r|| [-]")
    axes[0].set_ylim(0, 3)
    axes[0].set_title("Fig. 4.6: sine test, linear axes (as in the thesis)")
    axes[1].set_xscale("log")
    plotting.log_ticks(axes[1].xaxis)
    axes[1].set_yscale("log")
    axes[1].set_xlim(w[0], w[-1])  # from the grid's start, so that peaks below the tested band show
    axes[1].set_title("same, logarithmic axes")
    plotting.legend_under_figure(fig, axes[1])
    plotting.save(fig, paths.figure(NAME))
    series.write_csv(paths.result(NAME + "_table_4_1", ".csv"), table_vs_models)
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    for k, v in values.items():
        print(k, v)


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
