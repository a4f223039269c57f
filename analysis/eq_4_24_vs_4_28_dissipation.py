"""§4.2 "the best fitting model is the one that includes the dissipation effects": models with c against models without.

The thesis compares the active model with damping (eq. 4.24) and without
(eq. 4.28) "with the real system by outputs".  Three pairs, each the same
model with and without c:

* Appendix A (the known parameters; its ratios, damping entries of A zeroed
  for the undamped one);
* the §4.3.2 tuned parameters, c = 20 and c = 0;
* each structure at its best: the Table 4.1 fit with c (stage
  fig_4_6_sine_test_rig: k_s, k_t, c free, masses of §4.3.2) and the best
  undamped fit (k_s, k_t free, c = 0; qcar.sim.fit.fit_sine_test_grid, since the
  undamped transmissibility has infinite peaks that defeat the closed-form
  multistart).

Two comparisons:

* on the thesis's own data, Table 4.1: rms of log(model ratio / measured
  ratio), the model's ratio computed as the thesis defines the measurement
  (2-norms over a 9 s run from rest);
* "by outputs" (needs the rig; surrogate): mean |error| of each model's
  acceleration and deflection on the validation record of the §4.4 sine-sum
  experiment on the MuJoCo rig fitted to Table 4.1 (or a lab's recordings,
  qcar.repro.datasource), simulated as stage fig_4_3_to_4_15_model_comparison does.
  The stand-in has damping, so the third pair's outcome is close to built in.

Writes results/eq_4_24_vs_4_28_dissipation.json.
"""

from __future__ import annotations

import control as ct
import numpy as np

from qcar.sim import backends, catalog, fit, runner

from qcar.science import consistency, ident, models, precision, printed, printed_inputs, thesis

from qcar.repro import datasource, paths, results, standin

NAME = "eq_4_24_vs_4_28_dissipation"
SEED = 0
# Each member costs two 9 s sine-test simulations at 48 frequencies (about 0.5 s), hence small budgets; the
# rms difference is smooth in the five physical parameters, and every end found is attained by a member.
SEARCH = {"n_samples": 8, "n_vertices": 16, "n_refine": 1, "refine_evaluations": 25}
COMPARISON = "identification"   # the §4.4 experiment's settings and the error measure
INPUTS = [models.ROAD, models.FORCE]
OUTPUTS = [models.ACCELERATION, models.DEFLECTION]


def appendix_a_params() -> models.QuarterCarParams:
    """The physical parameters Appendix A's matrices encode (m_s = 1/B_u(3) as printed; m_u from the springs)."""
    pre = "appendix_a.plant."
    r = consistency.implied_ratios(thesis.matrix(pre + "A"), thesis.matrix(pre + "Bw"))
    m_s = 1.0 / float(thesis.matrix(pre + "Bu")[2, 0])
    m_u = m_s * r["m_u/m_s (from springs)"]
    return models.QuarterCarParams(m_s=m_s, m_u=m_u, k_s=r["k_s/m_s"] * m_s, k_t=r["k_t/m_u (from B)"] * m_u,
                                   c=r["c/m_s"] * m_s)


def undamped_appendix_a() -> ct.StateSpace:
    """Appendix A with the damping entries of A zeroed (eq. 4.28 with its ratios; its C_1 has none)."""
    G = models.appendix_a()
    A = np.asarray(G.A, dtype=float).copy()
    A[2:, 2:] = 0.0
    return ct.ss(A, G.B, G.C, G.D, inputs=list(G.input_labels), outputs=list(G.output_labels),
                 states=list(G.state_labels), name="appendix_a_undamped")


def appendix_a_params_of(m: dict) -> models.QuarterCarParams:
    """:func:`appendix_a_params` of a member of Appendix A's plant rounding set."""
    pre = "appendix_a.plant."
    r = consistency.implied_ratios(m[pre + "A"], m[pre + "Bw"])
    m_s = 1.0 / float(m[pre + "Bu"][2, 0])
    m_u = m_s * r["m_u/m_s (from springs)"]
    return models.QuarterCarParams(m_s=m_s, m_u=m_u, k_s=r["k_s/m_s"] * m_s, k_t=r["k_t/m_u (from B)"] * m_u,
                                   c=r["c/m_s"] * m_s)


def log_ratio_rounding(measured_texts_path: str = "sine_test.table_4_1.ratio") -> float:
    """Largest |log r' - log r| over Table 4.1's rounding set: what its printed digits can move an rms log residual.

    ``|rms(a) - rms(b)| <= rms(a - b) <= max|a - b|`` (the triangle inequality of the rms), so a model's
    residual, and the minimum of a family's (a best fit), moves by at most this; a difference of two by twice it.
    """
    rs = printed_inputs.rounding_set([measured_texts_path])
    lo, hi = rs.bounds(measured_texts_path)
    r = rs.nominal[measured_texts_path]
    return float(max(np.max(np.log(hi / r)), np.max(np.log(r / lo))))


def rms_difference_range(rset: precision.RoundingSet, params_of, w: np.ndarray, measured: np.ndarray, *,
                         duration_s: float, sample_rate_Hz: float) -> precision.Range:
    """Range of rms log residual with c minus without c over a set of parameters (memoised per parameter set)."""
    cache: dict = {}

    def rms(q: models.QuarterCarParams) -> float:
        key = tuple(float(x) for x in vars(q).values())
        if key not in cache:
            ratios = fit.sine_test_ratios(q, w, duration_s=duration_s, sample_rate_Hz=sample_rate_Hz)
            cache[key] = float(np.sqrt(np.mean(np.log(ratios / measured) ** 2)))
        return cache[key]

    def diff(m: dict) -> float:
        q = params_of(m)
        return rms(q) - rms(q.replace(c=0.0))
    return precision.value_range(diff, rset, seed=SEED, **SEARCH)


def output_errors(G: ct.StateSpace, rec, q: int) -> tuple[np.ndarray, np.ndarray]:
    """Mean |error| and fit % per output of a continuous model on a record, as the Table 4.2 stage computes them."""
    u = np.column_stack([rec.signals[s] for s in INPUTS])
    y = np.column_stack([rec.signals[s] for s in OUTPUTS])
    rate = float(rec.meta["experiment"]["sample_rate_Hz"])
    sysd = ct.c2d(ct.ss(G.A, G.B, G.C, G.D), 1.0 / rate, method="zoh")
    yhat = ident.decimate(ident.simulate(sysd, u, ident.initial_state(sysd, u, y)), q)
    yq = ident.decimate(y, q)
    return ident.average_abs_error(yq, yhat), np.asarray(ident.fit_percent(yq, yhat))


def main() -> None:
    p = results.params(NAME)
    rig_stage = results.params("sine_test")
    table = thesis.value("sine_test.table_4_1")
    w = np.array(table["frequency_rad_s"], dtype=float)
    measured = np.array(table["ratio"], dtype=float)
    duration = float(thesis.value("sine_test.duration_s"))
    rate = float(rig_stage["sample_rate_Hz"])
    tuned = models.QuarterCarParams.tuned()
    fitted = standin.fitted_params()

    # The undamped objective is rugged (several optima of similar cost): two searches, the better one kept.
    grid = [np.geomspace(*p[k][:2], int(p[k][2])) for k in ("grid_k_s_N_m", "grid_k_t_N_m")]
    searches = {
        "objective_grid": fit.fit_sine_test_grid(w, measured, start=tuned.replace(c=0.0), free=("k_s", "k_t"),
                                                 values=grid, duration_s=duration, sample_rate_Hz=rate),
        "closed_form_multistart": fit.fit_sine_test(w, measured, start=tuned.replace(c=0.0), free=("k_s", "k_t"),
                                                    duration_s=duration, sample_rate_Hz=rate,
                                                    grid=tuple(rig_stage["fit_grid"])),
    }
    chosen = min(searches, key=lambda k: searches[k].rms_log_residual)
    undamped_fit = searches[chosen]
    pairs = {
        "appendix_a": ("Appendix A", appendix_a_params(), appendix_a_params().replace(c=0.0)),
        "tuned": ("§4.3.2 tuned", tuned, tuned.replace(c=0.0)),
        "best_fit": ("best fit to Table 4.1", fitted, undamped_fit.params),
    }
    values: dict = {"undamped_fit": dict(
        undamped_fit.describe(), search=chosen, grid_k_s_N_m=grid[0], grid_k_t_N_m=grid[1],
        searches={k: {"params": vars(r.params), "rms_log_residual": r.rms_log_residual, "distinct_optima": r.distinct_optima}
                  for k, r in searches.items()},
        note=f"k_s, k_t fitted with c = 0, masses of §4.3.2; the better of a grid of the sine-test objective "
             f"(fit_sine_test_grid) and fit_sine_test's closed-form multistart: {chosen}")}
    table_rows, table_better = {}, []
    for key, (label, with_c, without_c) in pairs.items():
        rms = [float(np.sqrt(np.mean(np.log(fit.sine_test_ratios(q, w, duration_s=duration, sample_rate_Hz=rate)
                                            / measured) ** 2))) for q in (with_c, without_c)]
        table_rows[key] = {"label": label, "with_c": vars(with_c), "without_c": vars(without_c),
                           "rms_log_residual_with_c": rms[0], "rms_log_residual_without_c": rms[1]}
        table_better.append(bool(rms[0] < rms[1]))
    # Over the printed inputs: the parameters' rounding sets (Appendix A's plant; §4.3.2's typed values) by
    # search, Table 4.1's printed ratios by the rms bound (they shift every residual by at most delta).
    delta = log_ratio_rounding()
    sets = {"appendix_a": (printed.rounding_set("mathematical", ("plant",)), appendix_a_params_of),
            "tuned": (printed_inputs.rounding_set(printed_inputs.TUNED_PARAMETERS.values()), printed_inputs.tuned_params)}
    diff_ranges = {}
    for key, (rset, params_of) in sets.items():
        r = rms_difference_range(rset, params_of, w, measured, duration_s=duration, sample_rate_Hz=rate)
        lo, hi = min(r.lo, r.first_order[0]) - 2 * delta, max(r.hi, r.first_order[1]) + 2 * delta
        diff_ranges[key] = {"range": [r.lo, r.hi], "range_first_order": list(r.first_order),
                            "with_table_rounding": [lo, hi], "n_evaluations": r.n_evaluations,
                            "dominant_entries": [{"entry": n, "share": sh} for n, sh in r.dominant]}
    d_best = table_rows["best_fit"]["rms_log_residual_with_c"] - table_rows["best_fit"]["rms_log_residual_without_c"]
    # the best fits depend on the printed ratios only, through minima that each move by at most delta
    diff_ranges["best_fit"] = {"range": [d_best, d_best], "with_table_rounding": [d_best - 2 * delta, d_best + 2 * delta],
                               "note": "bound, not search: each optimum's residual moves by at most delta"}
    order = ("appendix_a", "tuned", "best_fit")
    bool_range = [[bool(diff_ranges[k]["with_table_rounding"][1] < 0) for k in order],
                  [bool(diff_ranges[k]["with_table_rounding"][0] < 0) for k in order]]
    if bool_range[0] != table_better and bool_range[0] == bool_range[1]:
        raise RuntimeError("the printed-digit verdict lies outside its own rounding-set range")
    values["table_4_1"] = dict(table_rows, with_c_fits_better={
        "range": bool_range,
        "rms_difference_with_minus_without": dict(diff_ranges, delta_log_ratio=delta),
        "value": table_better,
        "note": "rms log(model/measured) of the Table 4.1 ratios, with c vs without, [Appendix A, §4.3.2 tuned, best "
                "fits]: " + "; ".join(f"{r['label']} {r['rms_log_residual_with_c']:.3g} vs {r['rms_log_residual_without_c']:.3g}"
                                       for r in table_rows.values())
                + "; over the printed inputs (Appendix A's plant entries and the §4.3.2 parameters by search, Table "
                f"4.1's ratios by the rms bound 2 × {delta:.2g}) rms with c minus without runs "
                + "; ".join(f"{table_rows[k]['label']} {diff_ranges[k]['with_table_rounding'][0]:.3g} to "
                            f"{diff_ranges[k]['with_table_rounding'][1]:.3g}"
                            + (f" (most from {', '.join(d['entry'] for d in diff_ranges[k]['dominant_entries'][:2])})"
                               if diff_ranges[k].get("dominant_entries") else "") for k in order)
                + (": no difference changes sign, so no element flips" if bool_range[0] == bool_range[1]
                   else ": a difference changes sign inside the set, so the print cannot decide that element")})

    s = results.params(COMPARISON)
    q = int(s["decimate"])
    cfg = standin.rig_config(fitted)
    source = datasource.measured(
        "sine_sum", lambda: runner.run_many([catalog.sine_sum_from(s, s["seed_validation"])],
                                                backends.MujocoBackend(cfg, sensors=standin.sensors())),
        signals=tuple(INPUTS + OUTPUTS))
    # on a lab's recordings the comparison stage validates on its second record; the same here
    rec = source.recordings[1] if len(source.recordings) > 1 else source.recordings[0]
    model_pairs = {
        "appendix_a": (models.appendix_a(), undamped_appendix_a()),
        "tuned": (models.physical_model(tuned), models.physical_model(tuned, dissipation=False)),
        "best_fit": (models.physical_model(fitted), models.physical_model(undamped_fit.params, dissipation=False)),
    }
    rig_rows, rig_better = {}, []
    for key, (Gc, G0) in model_pairs.items():
        (ec, fc), (e0, f0) = output_errors(Gc, rec, q), output_errors(G0, rec, q)
        rig_rows[key] = {"label": pairs[key][0], "mean_abs_error_with_c": ec, "mean_abs_error_without_c": e0,
                         "fit_percent_with_c": fc, "fit_percent_without_c": f0}
        rig_better += [bool(ec[0] < e0[0]), bool(ec[1] < e0[1])]
    values["rig"] = dict(rig_rows, data=source.describe(), with_c_fits_better={
        "value": rig_better,
        "note": f"mean |error| on {source.label}, with c vs without, [acceleration, deflection] for Appendix A, §4.3.2 "
                "tuned, best fits: " + "; ".join(
                    f"{r['label']} {r['mean_abs_error_with_c'][0]:.3g}/{r['mean_abs_error_with_c'][1]:.3g} vs "
                    f"{r['mean_abs_error_without_c'][0]:.3g}/{r['mean_abs_error_without_c'][1]:.3g}"
                    for r in rig_rows.values())})
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    print(values["table_4_1"]["with_c_fits_better"])
    print(values["rig"]["with_c_fits_better"])


if __name__ == "__main__":
    main()
