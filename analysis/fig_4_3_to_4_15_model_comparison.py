"""Figs. 4.3-4.4, 4.8-4.9, 4.12-4.15 and Table 4.2: each model against "real system" data, and N4SID.

The real data are not available, so the "real system" is the MuJoCo rig with
the parameters fitted to Table 4.1 (stage fig_4_6_sine_test_rig), sensor
noise and quantisation on: clearly a surrogate.  The §4.4 experiment (random
sine sums on both motors, qcar.catalog.sine_sum) is run twice with different
seeds, for identification and for validation; both are decimated before use.

* N4S4 re-identified: a 4th-order, two-input (road, force), two-output
  (acceleration, deflection) model by the project's N4SID (qcar.ident) from
  the identification record; its poles against the rig's.
* Table 4.2 on the validation record: the mean absolute error per output
  (the reading of §4.4's "average errors ... calculating the absolute values")
  and MATLAB compare's fit %, each model simulated from its least-squares
  initial state.  Models: Appendix A (mathematical), Appendix B (tuned),
  Appendix C's N4S4 (in the thesis's DAQ units, not SI: shown, not meaningful),
  and the re-identified N4S4.

Writes figures/fig_4_3_to_4_15_model_comparison.png and
results/fig_4_3_to_4_15_model_comparison.json and .md.
"""

from __future__ import annotations

import control as ct
import numpy as np

from qcar import catalog, experiment, ident, models, norms, paths, plotting, results, rig, standin

NAME = "fig_4_3_to_4_15_model_comparison"
INPUTS = [models.ROAD, models.FORCE]
OUTPUTS = [models.ACCELERATION, models.DEFLECTION]


def record(p: dict, cfg: rig.RigConfig, sensors: experiment.SensorModel, seed: int) -> tuple[np.ndarray, ...]:
    """(u, y) decimated for identification, and (u, y) at the rig's own 1 kHz."""
    exp = catalog.sine_sum(duration_s=p["duration_s"], sample_rate_Hz=p["sample_rate_Hz"], seed=seed,
                           n_sines=p["n_sines"], band_rad_s=tuple(p["band_rad_s"]), road_peak_m=p["road_peak_m"],
                           force_peak_N=p["force_peak_N"])
    rec = experiment.run_many([exp], experiment.MujocoBackend(cfg, sensors=sensors))[0]
    u = np.column_stack([rec.signals[s] for s in INPUTS])
    y = np.column_stack([rec.signals[s] for s in OUTPUTS])
    q = int(p["decimate"])
    return ident.decimate(u, q), ident.decimate(y, q), u, y


def main() -> None:
    p = results.params(NAME)
    sensors = standin.sensors()
    params = standin.fitted_params()
    cfg = standin.rig_config(params)
    dt = p["decimate"] / p["sample_rate_Hz"]
    u_id, y_id, _, _ = record(p, cfg, sensors, p["seed_identification"])
    u_va, y_va, u_va_raw, y_va_raw = record(p, cfg, sensors, p["seed_validation"])
    q = int(p["decimate"])
    m = ident.n4sid(u_id, y_id, order=p["order"], horizon=p["horizon"], dt=dt, n_tones=p["n_sines"])
    n4_own = m.ss(INPUTS, OUTPUTS)
    truth = models.physical_model(params)
    poles_true = np.linalg.eigvals(np.asarray(truth.A))
    poles_id = np.linalg.eigvals(np.asarray(m.continuous().A))
    # each rig pole against the nearest identified one
    pole_err = float(max(np.min(np.abs(poles_id - z)) / abs(z) for z in poles_true))
    candidates = {
        "mathematical": ("Mathematical (App. A)", models.appendix_a()),
        "tuned": ("Tuned (App. B)", models.appendix_b()),
        "n4s4_appendix_c": ("N4S4 (App. C, DAQ units)", models.appendix_c_n4s4()),
        "n4s4_reidentified": ("N4S4 re-identified here", None),
        "rig_model": ("Rig's own model (fitted parameters)", truth),
    }
    Gid = m.continuous(INPUTS, OUTPUTS)
    err_sys = ct.ss(truth.A, truth.B, truth.C, truth.D) - ct.ss(Gid.A, Gid.B, Gid.C, Gid.D)
    err_norm = norms.hinf_norm(err_sys, what="identification error system").value
    truth_norm = norms.hinf_norm(ct.ss(truth.A, truth.B, truth.C, truth.D), what="rig model").value
    values: dict = {"rig_parameters": vars(params), "sample_time_s": dt,
                    "error_system_hinf": {"value": err_norm, "relative": err_norm / truth_norm,
                                          "note": "||G_rig - G_identified||∞ over both inputs and outputs (continuous)"},
                    "n4sid": {"order": p["order"], "horizon": p["horizon"], "singular_values": m.singular_values,
                              "poles_identified": [[z.real, z.imag] for z in poles_id],
                              "poles_rig": [[z.real, z.imag] for z in poles_true],
                              "max_relative_pole_error": {"value": pole_err,
                                                          "note": "continuous poles of the identified model vs the rig's"},
                              "expected_pole_error": 0.0}}
    preds, rows = {}, []
    for key, (label, sysc) in candidates.items():
        if sysc is None:
            x0 = ident.initial_state(n4_own, u_va, y_va)
            yhat = ident.simulate(n4_own, u_va, x0)
        else:
            # a continuous model sees the rig's own input: zero-order hold at 1 kHz, decimated like the data
            sysd = ct.c2d(ct.ss(sysc.A, sysc.B, sysc.C, sysc.D), 1.0 / p["sample_rate_Hz"], method="zoh")
            x0 = ident.initial_state(sysd, u_va_raw, y_va_raw)
            yhat = ident.decimate(ident.simulate(sysd, u_va_raw, x0), q)
        err = ident.average_abs_error(y_va, yhat)
        fitp = ident.fit_percent(y_va, yhat)
        preds[key] = yhat
        values[key] = {"label": label,
                       "acceleration": {"value": float(err[0]), "note": f"{label}: mean |error| on the MuJoCo validation "
                                        f"record [m/s²]; fit {fitp[0]:.1f} %"},
                       "deflection": {"value": float(err[1]), "note": f"{label}: mean |error| [m]; fit {fitp[1]:.1f} %"},
                       "fit_percent": fitp}
        rows.append([label, float(err[0]), float(err[1]), float(fitp[0]), float(fitp[1])])
    order = ("mathematical", "tuned", "n4s4_reidentified")
    values["ranking_as_table_4_2"] = {
        "value": [bool(values[order[0]][o]["value"] > values[order[1]][o]["value"] > values[order[2]][o]["value"])
                  for o in ("acceleration", "deflection")],
        "note": "mathematical > tuned > N4S4 in mean |error|, [acceleration, deflection], on the MuJoCo surrogate"}
    t = np.arange(y_va.shape[0]) * dt
    w = (t >= p["plot_from_s"]) & (t < p["plot_from_s"] + p["plot_span_s"])
    fig, axes = plotting.figure(nrows=2, ncols=1, figsize=(10, 6.5), sharex=True)
    colors = {"mathematical": plotting.COLORS["mathematical"], "tuned": plotting.COLORS["tuned"],
              "n4s4_reidentified": plotting.COLORS["n4s4"]}
    for ax, j, ylabel in ((axes[0], 1, "suspension deflection [m]"), (axes[1], 0, "upper mass acceleration [m/s²]")):
        ax.plot(t[w], y_va[w, j], color="black", lw=2.4, label="MuJoCo rig, fitted to Table 4.1 (stand-in for the real system)")
        for key, c in colors.items():
            ax.plot(t[w], preds[key][w, j], color=c, lw=0.9, ls="--" if key == "n4s4_reidentified" else "-",
                    label=candidates[key][0])
        ax.set_ylabel(ylabel)
        ax.legend(loc="upper right", fontsize=7)
    axes[0].set_title("Figs. 4.3-4.4, 4.8-4.9, 4.12-4.15 re-run on validation data")
    axes[1].set_xlabel("time [s]")
    plotting.save(fig, paths.figure(NAME))
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    md = ("# Table 4.2 re-run on the MuJoCo rig\n\nGenerated by `analysis/fig_4_3_to_4_15_model_comparison.py`. "
          "Validation record of the §4.4 sine-sum experiment on the MuJoCo rig fitted to Table 4.1 (a surrogate for the "
          f"real system), decimated to {1 / dt:g} Hz; each model simulated from its least-squares initial state. "
          f"N4SID poles: max relative error {pole_err:.3g} against the rig's.\n\n"
          + results.markdown_table(["model", "mean |error| acceleration [m/s²]", "mean |error| deflection [m]",
                                    "fit % acceleration", "fit % deflection"], rows) + "\n")
    results.write_text(paths.result(NAME, ".md"), md)
    print(md)


if __name__ == "__main__":
    main()
