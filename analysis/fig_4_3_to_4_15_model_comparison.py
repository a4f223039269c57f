"""Figs. 4.3-4.4, 4.8-4.9, 4.12-4.15 and Table 4.2: each model against "real system" data, and N4SID.

The real data are not available, so unless a lab has put hardware recordings
in data/recordings/sine_sum (qcar.repro.datasource), the "real system" is the MuJoCo
rig with the parameters fitted to Table 4.1 (stage fig_4_6_sine_test_rig),
sensor noise and quantisation on: clearly a surrogate.  The §4.4 experiment
(random sine sums on both motors, qcar.sim.catalog.sine_sum) is run twice with
different seeds, for identification and for validation; both are decimated
before use.

* N4S4 re-identified: a 4th-order, two-input (road, force), two-output
  (acceleration, deflection) model by the project's N4SID (qcar.science.ident) from
  the identification record; its poles against the rig's.  Then the
  output-error refinement of the same model (qcar.science.ident.oe_refine, what the
  thesis's toolbox does after N4SID with pem), from the same record.
* Table 4.2 on the validation record: the mean absolute error per output
  (the reading of §4.4's "average errors ... calculating the absolute values")
  and MATLAB compare's fit %, each model simulated from its least-squares
  initial state.  Models: Appendix A (mathematical), Appendix B (tuned),
  Appendix C's N4S4 (in the thesis's DAQ units, not SI: shown, not meaningful),
  the re-identified N4S4 and its refinement.

The thesis's own Table 4.2 is checked against its prose too: §4.3.2 says the
tuned model "is much more consistent with the real system" than the
mathematical one (comparing Fig. 4.3 with 4.8 and 4.4 with 4.9, the same
records Table 4.2 scores), and §6.1 that the N4SID model is the better
fitting one.  Those checks read only the transcribed table; the same
comparisons on this stage's records are the rig's surrogate values.

Writes one figure per thesis figure (FIGURES) and
results/fig_4_3_to_4_15_model_comparison.json and Table 4.2 as results/tab_4_2_model_errors.md.
"""

from __future__ import annotations

import control as ct
import numpy as np

from qcar.sim import backends, catalog, rig, runner
from qcar.sim.sensors import SensorModel

from qcar.repro import datasource, paths, plotting, results, standin

from qcar.science import ident, models, norms, precision, thesis

NAME = "fig_4_3_to_4_15_model_comparison"
TABLE_4_2 = "tab_4_2_model_errors"          # Table 4.2 re-run, a file of its own
INPUTS = [models.ROAD, models.FORCE]
OUTPUTS = [models.ACCELERATION, models.DEFLECTION]


FIGURES = {  # thesis figure -> (output column, models drawn, file stem); captions in the thesis's list of figures
    "4.3": (1, ("mathematical",), "fig_4_3_mathematical_deflection"),
    "4.4": (0, ("mathematical",), "fig_4_4_mathematical_acceleration"),
    "4.8": (1, ("tuned",), "fig_4_8_tuned_deflection"),
    "4.9": (0, ("tuned",), "fig_4_9_tuned_acceleration"),
    "4.12": (1, ("n4s4_reidentified", "n4s4_output_error"), "fig_4_12_n4s4_deflection"),
    "4.13": (0, ("n4s4_reidentified", "n4s4_output_error"), "fig_4_13_n4s4_acceleration"),
    "4.14": (0, ("mathematical", "tuned", "n4s4_reidentified"), "fig_4_14_all_acceleration"),
    "4.15": (1, ("mathematical", "tuned", "n4s4_reidentified"), "fig_4_15_all_deflection"),
}
STYLE = {"mathematical": (plotting.COLORS["mathematical"], "-"), "tuned": (plotting.COLORS["tuned"], "-"),
         "n4s4_reidentified": (plotting.COLORS["n4s4"], "--"), "n4s4_output_error": (plotting.COLORS["variant"], ":")}
YLABEL = {0: "upper mass acceleration [m/s²]", 1: "suspension deflection [m]"}
# Figures whose models track the record too closely to tell apart by eye: a second panel shows each model's
# residual, its prediction minus the record.
RESIDUAL_FIGURES = ("4.12", "4.13")
RESIDUAL_UNIT = {0: "m/s²", 1: "m"}
PREFIXES = {0: "", -3: "m", -6: "µ", -9: "n"}


def si_scaled(y: np.ndarray, unit: str) -> tuple[np.ndarray, str]:
    """``y`` in the SI-prefixed unit that puts its largest magnitude in [1, 1000), so the axis needs no multiplier."""
    peak = float(np.max(np.abs(y)))
    k = min(max(3 * int(np.floor(np.log10(peak) / 3)), -9), 0) if peak > 0 else 0
    return y / 10.0**k, PREFIXES[k] + unit


def simulated(p: dict, cfg: rig.RigConfig, sensors: SensorModel):
    """The identification and validation records on the MuJoCo rig (seeds from params.yaml)."""
    exps = [catalog.sine_sum_from(p, seed) for seed in (p["seed_identification"], p["seed_validation"])]
    return runner.run_many(exps, backends.MujocoBackend(cfg, sensors=sensors))


def arrays(rec, q: int) -> tuple[np.ndarray, ...]:
    """(u, y) decimated for identification, and (u, y) at the record's own rate."""
    u = np.column_stack([rec.signals[s] for s in INPUTS])
    y = np.column_stack([rec.signals[s] for s in OUTPUTS])
    return ident.decimate(u, q), ident.decimate(y, q), u, y


def _printed_interval(path: str) -> tuple[float, float]:
    return precision.interval(str(thesis.printed(path)), thesis.printed_format(path))


def strictly_below(a: tuple[float, float], b: tuple[float, float]) -> list[bool]:
    """[min, max] over two rounding intervals of the boolean ``x < y`` (x in ``a``, y in ``b``).

    The inequality holds for every member iff the intervals are ordered (``a_hi < b_lo``) and for none
    iff ``a_lo >= b_hi``; interval arithmetic is exact here, the two values being independent entries.
    """
    return [bool(a[1] < b[0]), bool(a[0] < b[1])]


def descending_chain(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float]) -> list[bool]:
    """[min, max] of ``x > y > z`` over three independent rounding intervals.

    It holds for every member iff both links are ordered (``b_hi < a_lo`` and ``c_hi < b_lo``), and for
    some member iff a middle value ``y`` in ``b`` lies above some ``z`` in ``c`` and below some ``x`` in ``a``.
    """
    always = b[1] < a[0] and c[1] < b[0]
    sometimes = max(b[0], c[0]) < min(b[1], a[1]) or (b[0] == b[1] and c[0] < b[0] < a[1])
    return [bool(always), bool(sometimes)]


def thesis_table_checks() -> dict:
    """What the thesis's Table 4.2 itself says about its prose (no simulation), over its printed digits."""
    t = thesis.value("table_4_2")
    models_ = ("mathematical", "tuned", "n4s4")
    cols = {"acceleration": "body_acceleration", "deflection": "suspension_deflection"}
    row = {o: [t[m][c] for m in models_] for o, c in cols.items()}
    box = {o: [_printed_interval(f"table_4_2.{m}.{c}") for m in models_] for o, c in cols.items()}
    listing = "; ".join(f"{o}: mathematical {v[0]:g}, tuned {v[1]:g}, N4S4 {v[2]:g}" for o, v in row.items())
    sets = "; ".join(f"{o}: " + ", ".join(f"[{lo:g}, {hi:g}]" for lo, hi in b) for o, b in box.items())
    below = [strictly_below(box[o][1], box[o][0]) for o in cols]
    chain = [descending_chain(*box[o]) for o in cols]
    gaps = {o: [box[o][0][0] - box[o][1][1], box[o][1][0] - box[o][2][1]] for o in cols}
    gap_text = "; ".join(f"{o}: {g[0]:.4g} and {g[1]:.4g}" for o, g in gaps.items())
    return {
        "tuned_below_mathematical": {
            "value": [bool(row[o][1] < row[o][0]) for o in cols],
            "range": [[b[0] for b in below], [b[1] for b in below]],
            "intervals": box,
            "note": f"Table 4.2 as printed, [acceleration, deflection]: tuned error below mathematical ({listing}); "
                    f"over the printed digits (literal, half a unit in the last digit: {sets}) the intervals are "
                    + ("ordered, so the verdict cannot flip" if all(b[0] == b[1] for b in below)
                       else "not ordered for every output, so the print cannot decide")},
        "ranking": {
            "value": [bool(row[o][0] > row[o][1] > row[o][2]) for o in cols],
            "range": [[c[0] for c in chain], [c[1] for c in chain]],
            "gaps": gaps,
            "note": f"Table 4.2 as printed, [acceleration, deflection]: mathematical > tuned > N4S4 ({listing}); "
                    f"smallest gaps between neighbouring rounding intervals (mathematical-tuned, tuned-N4S4): "
                    f"{gap_text}; " + ("all positive, so the ranking holds for every member"
                                       if all(min(g) > 0 for g in gaps.values()) else
                                       "a gap is not positive, so the print cannot decide the ranking")},
    }


def main() -> None:
    p = results.params("identification")
    sensors = standin.sensors()
    params = standin.fitted_params()
    cfg = standin.rig_config(params)
    q = int(p["decimate"])
    source = datasource.measured("sine_sum", lambda: simulated(p, cfg, sensors), minimum=2,
                                 signals=tuple(INPUTS + OUTPUTS))
    rate = float(source.recordings[0].meta["experiment"]["sample_rate_Hz"])
    dt = q / rate
    u_id, y_id, _, _ = arrays(source.recordings[0], q)
    u_va, y_va, u_va_raw, y_va_raw = arrays(source.recordings[1], q)
    m = ident.n4sid(u_id, y_id, order=p["order"], horizon=p["horizon"], dt=dt, n_tones=p["n_sines"])
    m_oe = ident.oe_refine(m, u_id, y_id, nfev_per_parameter=p["oe_nfev_per_parameter"])
    truth = models.physical_model(params)
    poles_true = np.linalg.eigvals(np.asarray(truth.A))
    candidates = {
        "mathematical": ("Mathematical (App. A)", models.appendix_a()),
        "tuned": ("Tuned (App. B)", models.appendix_b()),
        "n4s4_appendix_c": ("N4S4 (App. C, DAQ units)", models.appendix_c_n4s4()),
        "n4s4_reidentified": ("N4S4 re-identified here (N4SID)", m),
        "n4s4_output_error": ("N4S4 + output-error refinement", m_oe),
        "rig_model": ("Rig's own model (fitted parameters)", truth),
    }
    truth_ss = ct.ss(truth.A, truth.B, truth.C, truth.D)
    # Pole and frequency-response errors need a known truth: the stand-in's own model.  On a lab's
    # recordings that is only the Table 4.1 fit, not the measured rig, and the results say so.
    reference = ("the MuJoCo rig's" if source.kind == "mujoco" else
                 "the Table 4.1 fit's model (NOT the recorded rig: its true poles are unknown)")
    truth_norm = norms.hinf_norm(truth_ss, what="rig model").value
    values: dict = {"data": source.describe(), "rig_parameters": vars(params), "sample_time_s": dt,
                    "error_reference": reference}
    for key in ("n4s4_reidentified", "n4s4_output_error"):
        mod = candidates[key][1]
        err, poles_id = ident.pole_error(mod, truth)
        Gid = mod.continuous()
        err_norm = norms.hinf_norm(truth_ss - ct.ss(Gid.A, Gid.B, Gid.C, Gid.D), what=f"{key} error system").value
        values["n4sid" if key == "n4s4_reidentified" else "output_error"] = {
            "order": p["order"], "horizon": p["horizon"], "singular_values": m.singular_values,
            "poles_identified": [[z.real, z.imag] for z in poles_id], "poles_rig": [[z.real, z.imag] for z in poles_true],
            "max_relative_pole_error": {"value": err, "note": f"{candidates[key][0]}: continuous poles vs {reference}"},
            "error_system_hinf": {"value": err_norm, "relative": err_norm / truth_norm,
                                  "note": "||G_rig - G_identified||∞ over both inputs and outputs, the identified model "
                                          "made continuous under a zero-order hold at the decimated rate (an intersample "
                                          "assumption the decimated data do not meet; see sampled_band_error)"},
            "sampled_band_error": dict(
                ident.sampled_band_error(mod, truth, 1.0 / rate, np.geomspace(*p["band_rad_s"], p["error_band_points"])),
                note="peak σ̄ of the discrete model's error against the rig's 1 kHz zero-order-hold response over the "
                     "excited band, relative to the rig's peak"),
            "expected_pole_error": 0.0, **({"refinement": mod.info} if mod.info else {})}
    # kept at the old key for the ledger: the subspace model's error system
    values["error_system_hinf"] = values["n4sid"]["error_system_hinf"]
    preds, rows = {}, []
    for key, (label, mod) in candidates.items():
        if isinstance(mod, ident.IdentifiedModel):
            sysd = mod.ss()
            x0 = ident.initial_state(sysd, u_va, y_va)
            yhat = ident.simulate(sysd, u_va, x0)
        else:
            # a continuous model sees the rig's own input: zero-order hold at its rate, decimated like the data
            sysd = ct.c2d(ct.ss(mod.A, mod.B, mod.C, mod.D), 1.0 / rate, method="zoh")
            x0 = ident.initial_state(sysd, u_va_raw, y_va_raw)
            yhat = ident.decimate(ident.simulate(sysd, u_va_raw, x0), q)
        err = ident.average_abs_error(y_va, yhat)
        fitp = ident.fit_percent(y_va, yhat)
        preds[key] = yhat
        values[key] = {"label": label,
                       "acceleration": {"value": float(err[0]), "note": f"{label}: mean |error| on the validation "
                                        f"record ({source.label}) [m/s²]; fit {fitp[0]:.1f} %"},
                       "deflection": {"value": float(err[1]), "note": f"{label}: mean |error| [m]; fit {fitp[1]:.1f} %"},
                       "fit_percent": fitp}
        rows.append([label, float(err[0]), float(err[1]), float(fitp[0]), float(fitp[1])])
    values["thesis_table_4_2"] = thesis_table_checks()
    values["tuned_better_than_mathematical"] = {
        "value": [bool(values["tuned"][o]["value"] < values["mathematical"][o]["value"]) for o in ("acceleration", "deflection")],
        "note": f"tuned (App. B) mean |error| below mathematical (App. A), [acceleration, deflection], on {source.label}: "
                f"{values['tuned']['acceleration']['value']:.3g} vs {values['mathematical']['acceleration']['value']:.3g} m/s², "
                f"{values['tuned']['deflection']['value']:.3g} vs {values['mathematical']['deflection']['value']:.3g} m"}
    order = ("mathematical", "tuned", "n4s4_reidentified")
    values["ranking_as_table_4_2"] = {
        "value": [bool(values[order[0]][o]["value"] > values[order[1]][o]["value"] > values[order[2]][o]["value"])
                  for o in ("acceleration", "deflection")],
        "note": f"mathematical > tuned > N4S4 in mean |error|, [acceleration, deflection], on {source.label}"}
    t = np.arange(y_va.shape[0]) * dt
    w = (t >= p["plot_from_s"]) & (t < p["plot_from_s"] + p["plot_span_s"])
    figures = {}
    for number, (j, keys, stem) in FIGURES.items():
        residual = number in RESIDUAL_FIGURES
        if residual:
            fig, (ax, ax_r) = plotting.figure(nrows=2, figsize=(8, 5.8), sharex=True, layout="constrained",
                                              gridspec_kw={"height_ratios": [1.6, 1]})
        else:
            fig, ax = plotting.figure(figsize=(8, 4.2), layout="constrained")
        ax.plot(t[w], y_va[w, j], color=plotting.COLORS["measured"], lw=2.2, label=source.label)
        for key in keys:
            c, ls = STYLE[key]
            ax.plot(t[w], preds[key][w, j], color=c, lw=1.0, ls=ls, label=candidates[key][0])
        ax.set(ylabel=YLABEL[j], title=f"Fig. {number} re-run on the validation record")
        bottom = ax
        if residual:
            ax_r.axhline(0.0, color=plotting.COLORS["measured"], lw=1.0)
            res, unit = si_scaled(np.column_stack([preds[key][w, j] - y_va[w, j] for key in keys]), RESIDUAL_UNIT[j])
            for col, key in enumerate(keys):
                c, ls = STYLE[key]
                ax_r.plot(t[w], res[:, col], color=c, lw=1.0, ls=ls)
            ax_r.set(ylabel=f"model − rig [{unit}]", title="residual: each model's prediction minus the record")
            ax_r.title.set_fontsize(9)
            bottom = ax_r
        bottom.set_xlabel("time [s]")
        plotting.legend_under_figure(fig, ax, ncol=1, fontsize=7)
        figures[number] = str(plotting.save(fig, paths.figure(stem)).relative_to(paths.ROOT))
    values["figures"] = figures
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    md = ("# Table 4.2 re-run\n\nGenerated by `analysis/fig_4_3_to_4_15_model_comparison.py`. "
          f"Data: {source.label}; the §4.4 sine-sum experiment, one record for identification and one for "
          f"validation, decimated to {1 / dt:g} Hz; each model simulated from its least-squares initial state. "
          f"N4SID poles: max relative error {values['n4sid']['max_relative_pole_error']['value']:.3g} against the "
          f"rig's; after the output-error refinement {values['output_error']['max_relative_pole_error']['value']:.3g}. "
          f"Frequency-response error over the excited band against the sampled rig: "
          f"{values['n4sid']['sampled_band_error']['relative']:.3g} and "
          f"{values['output_error']['sampled_band_error']['relative']:.3g} of the rig's peak."
          "\n\n" + results.markdown_table(["model", "mean |error| acceleration [m/s²]", "mean |error| deflection [m]",
                                            "fit % acceleration", "fit % deflection"], rows) + "\n")
    results.write_text(paths.result(TABLE_4_2, ".md"), md)
    print(md)


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
