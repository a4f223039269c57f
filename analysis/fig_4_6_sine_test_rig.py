"""Table 4.1 / Fig. 4.6 re-run: the §4.3.2 sine test on the MuJoCo rig.

The experiment is the thesis's: a road sine at each of the 48 frequencies of
Table 4.1, five repeats of 9 s each, ratio ||x_s|| / ||x_r|| of the 2-norms
over the run (transient included), averaged over the repeats.  It runs on the
MuJoCo rig, with the sensor model of params.yaml (so repeats differ), for

* the §4.3.2 tuned parameters (the thesis's model), and
* the parameters fitted to Table 4.1 by least squares (qcar.sim.fit): masses held
  at the §4.3.2 values, since a transmissibility fixes only ratios of
  parameters, and k_s, k_t, c fitted on log ratios.

The noise-free linear model's ratio is computed too, as a cross-check of the
rig run.

The §4.3.2 parameters are typed as integers, each standing for ±0.5 (literal
reading).  The tuned case's ratios carry their range over those digits: a
MuJoCo run per member is too slow for the search, so the relative spread is
taken from the noise-free linear model on the same measure (9 s sine from
rest, 2-norm ratio, transient included; ``qcar.sim.fit.sine_test_ratios``) and
applied to the rig's mean.  The steady-state gain would not do: beyond the
resonances the 9 s ratio is the start-up transient's, not the steady state's.

Writes figures/fig_4_6_sine_test_rig.png and
results/fig_4_6_sine_test_rig.json.
"""

from __future__ import annotations

import time

import numpy as np

from qcar.sim import backends, catalog, fit, rig, runner

from qcar.repro import datasource, paths, plotting, results, standin

from qcar.science import frf, models, printed_inputs, thesis

NAME = "fig_4_6_sine_test_rig"
SECTION = "sine_test"
FREE = ("k_s", "k_t", "c")
# One linear sine test (48 frequencies x 9 s) per member: a vertex-and-sample
# search without local refinement (the ratios are smooth in five ±2.5 % parameters).
RANGE_SEARCH = {"n_samples": 32, "n_vertices": 64, "n_refine": 0}


def tuned_ratio_range(w: np.ndarray, duration_s: float, sample_rate_Hz: float, seed: int) -> dict:
    """The linear sine-test ratios' element-wise range over the §4.3.2 parameters' printed digits."""
    rs = printed_inputs.rounding_set(printed_inputs.TUNED_PARAMETERS.values())
    return printed_inputs.array_range(
        lambda m: fit.sine_test_ratios(printed_inputs.tuned_params(m), w, duration_s=duration_s,
                                       sample_rate_Hz=sample_rate_Hz), rs, seed=seed, **RANGE_SEARCH)


def main() -> None:
    p = results.params(SECTION)
    table = thesis.value("sine_test.table_4_1")
    w = np.array(table["frequency_rad_s"], dtype=float)
    measured = np.array(table["ratio"], dtype=float)
    duration = float(thesis.value("sine_test.duration_s"))
    rig_section = results.params("rig")
    tuned = models.QuarterCarParams.tuned()

    fitted = fit.fit_sine_test(w, measured, start=tuned, duration_s=duration, sample_rate_Hz=p["sample_rate_Hz"],
                               free=FREE, grid=tuple(p["fit_grid"]))
    cases = {"tuned": ("§4.3.2 tuned parameters", tuned), "fitted": ("fitted to Table 4.1", fitted.params)}
    ident = fit.identifiability(fitted.params, w)
    values: dict = {"frequency_rad_s": w, "thesis_ratio": measured,
                    "fit": dict(fitted.describe(), note="masses fixed at §4.3.2; k_s, k_t, c fitted on log ratios"),
                    "identifiability": dict(ident, note="Jacobian of log|x_s/x_r| at the Table 4.1 frequencies w.r.t. "
                                            "log(m_s, m_u, k_s, k_t, c) at the fitted point; the smallest singular value "
                                            "is the common scaling (exactly unidentifiable)")}
    runs = catalog.sine_test_from(p)
    fig, axes = plotting.figure(nrows=1, ncols=2, figsize=(11, 5.4), layout="constrained")
    colors = {"tuned": plotting.COLORS["tuned"], "fitted": plotting.COLORS["variant"]}
    dense = np.geomspace(1.0, 100.0, 800)
    for key, (label, params) in cases.items():
        cfg = rig.RigConfig.from_params(rig_section, params=params)
        backend = backends.MujocoBackend(cfg, sensors=standin.sensors())
        t0 = time.perf_counter()
        recs = runner.run_many(runs, backend)
        elapsed = time.perf_counter() - t0
        tab = catalog.sine_test_table(recs)
        steady = catalog.steady_state_table(recs)
        mean = np.array(tab["ratio_mean"])
        linear = fit.sine_test_ratios(params, w, duration_s=duration, sample_rate_Hz=p["sample_rate_Hz"])
        ratio_node = {"value": mean, "note": f"MuJoCo rig, {label}, mean of 5 noisy repeats"}
        if key == "tuned":
            lr = tuned_ratio_range(w, duration, p["sample_rate_Hz"], p["seed"])
            lin0, lo, hi = (np.asarray(x, dtype=float) for x in (lr["value"], *lr["range"]))
            assert np.allclose(lin0, linear, rtol=1e-12, atol=0)
            rel_lo, rel_hi = lo / lin0, hi / lin0
            widest = int(np.argmax(rel_hi - rel_lo))
            ratio_node = {
                "value": mean, "range": [mean * rel_lo, mean * rel_hi],
                "linear_range": lr["range"], "dominant_entries": lr["dominant_entries"],
                "note": (f"MuJoCo rig, {label}, mean of 5 noisy repeats; range over the §4.3.2 parameters' printed "
                         f"digits (±0.5 each): the rig's mean times the noise-free linear sine test's relative "
                         f"range ({rel_lo.min() - 1:+.1%} to {rel_hi.max() - 1:+.1%}, widest at {w[widest]:g} rad/s, "
                         f"spread there from " + ", ".join(f"{d['entry']} ({d['share']:.0%})"
                                                           for d in lr["dominant_entries"][widest]) + ")")}
        values[key] = {
            "params": vars(params),
            "ratio_mean": ratio_node,
            "ratio_std": tab["ratio_std"],
            "steady_state": {**steady, "model_gain": fit.transmissibility(params, w),
                             "note": "phasor fit over the second half of each run; against the model's steady-state gain"},
            "linear_noise_free_ratio": linear,
            "rig_vs_linear_max_rel_difference": float(np.max(np.abs(mean - linear) / linear)),
            "fit_percent": frf.fit_percent(measured, mean),
            "rms_log_error_dB": frf.rms_log_error_db(measured, mean),
            "modes": models.modes(models.physical_model(params)),
        }
        # wall time is printed, not stored: results must be byte-stable (benchmarks/rig.py measures speed)
        print(f"{key}: {elapsed:.1f} s, fit {values[key]['fit_percent']:.1f} %, {values[key]['rms_log_error_dB']:.2f} dB")
        for ax in axes:
            ax.errorbar(w, mean, yerr=tab["ratio_std"], fmt="s", ms=3.5, color=colors[key], capsize=2,
                        label=f"MuJoCo rig, {label}: fit {values[key]['fit_percent']:.0f} %, "
                              f"{values[key]['rms_log_error_dB']:.1f} dB rms")
            ax.plot(dense, fit.transmissibility(params, dense), color=colors[key], lw=1, alpha=0.6)
    # a lab's own sine test (hardware backend, data/recordings/sine_test), drawn beside the thesis's
    recorded = datasource.hardware_recordings("sine_test", signals=(models.ROAD, models.BODY_DISPLACEMENT))
    values["rig_recordings"] = None
    if recorded:
        tab = catalog.sine_test_table([rec for _, rec in recorded])
        values["rig_recordings"] = {"n_runs": len(recorded), "frequency_rad_s": tab["frequency_rad_s"],
                                    "ratio_mean": tab["ratio_mean"], "ratio_std": tab["ratio_std"]}
        for ax in axes:
            ax.errorbar(tab["frequency_rad_s"], tab["ratio_mean"], yerr=tab["ratio_std"], fmt="D", ms=3.5,
                        color="tab:brown", capsize=2, label=f"your rig: {len(recorded)} recorded runs "
                                                            "(data/recordings/sine_test)")
    for ax in axes:
        ax.plot(w, measured, "o", color=plotting.COLORS["measured"], ms=4, label="Table 4.1 (measured on the real rig)")
        ax.set_xlabel("frequency ω [rad/s]")
        ax.set_ylabel("ratio ||x_s|| / ||x_r|| [-]")
    axes[0].set_xlim(0, 90)
    axes[0].set_ylim(0, 1.8)
    axes[0].set_title("Fig. 4.6 re-run on the MuJoCo rig (5 repeats, ±1 σ)")
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    plotting.log_ticks(axes[1].xaxis)
    axes[1].set_ylim(5e-3, 20)
    axes[1].set_title("same, log axes; lines: steady-state |x_s/x_r|")
    plotting.legend_under_figure(fig, axes[1], ncol=1)
    plotting.save(fig, paths.figure(NAME))
    values["fitted_beats_tuned"] = bool(values["fitted"]["rms_log_error_dB"] < values["tuned"]["rms_log_error_dB"])
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    print("fitted parameters:", fitted.params, "relative σ:", fitted.rel_std)


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
