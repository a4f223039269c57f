"""§3.1 non-parametric identification: frequency responses read off the §4.4 sine-sum experiment.

The identification record of the model-comparison stage's settings (the
MuJoCo rig fitted to Table 4.1, sensors on) is analysed without a model: at
each excitation tone the ratio of the output and input phasors (least squares
at the known tone frequencies; the counterpart of MATLAB's etfe on a
multisine), for road → acceleration and road → deflection.  The force input
is a second, independent sine sum, so each tone is read from one input at a
time by including both inputs' tones in the regression (their frequencies
differ).  The rig's own model, in its zero-order-hold form at the sample
rate (what a sampled experiment measures), is the reference.

Writes figures/fig_3_1_nonparametric_frf.png and results/fig_3_1_nonparametric_frf.json.
"""

from __future__ import annotations

import control as ct
import numpy as np

from qcar.sim import backends, catalog, runner

from qcar.repro import datasource, paths, plotting, results, standin

from qcar.science import frf, ident, models

NAME = "fig_3_1_nonparametric_frf"
DATA = "identification"


def main() -> None:
    p = results.params(DATA)
    sensors = standin.sensors()
    params = standin.fitted_params()
    cfg = standin.rig_config(params)
    exp = catalog.sine_sum_from(p, p["seed_identification"])
    source = datasource.measured(
        "sine_sum", lambda: runner.run_many([exp], backends.MujocoBackend(cfg, sensors=sensors)),
        signals=(models.ROAD, models.FORCE, models.ACCELERATION, models.DEFLECTION))
    rec = source.recordings[0]
    meta = rec.meta["experiment"]["inputs"]
    fs = float(rec.meta["experiment"]["sample_rate_Hz"])
    skip = int(5.0 * fs)   # the transient from rest (slowest decay ~5 1/s) is left out
    road_w = np.array(meta["road"]["frequency_rad_s"])
    force_w = np.array(meta["force"]["frequency_rad_s"])
    tones = np.concatenate([road_w, force_w])
    G = models.physical_model(params)
    values: dict = {"data": source.describe(),
                    "reference": ("the rig's own model" if source.kind == "mujoco" else
                                  "the Table 4.1 fit's model, not the recorded rig (whose truth is unknown)"), "tones_road_rad_s": road_w, "tones_force_rad_s": force_w}
    # spa's counterpart: the two-input Welch H1 estimate, kept where the multiple coherence is high
    u_both = np.column_stack([rec.signals[models.ROAD], rec.signals[models.FORCE]])[skip:]
    y_both = np.column_stack([rec.signals[models.ACCELERATION], rec.signals[models.DEFLECTION]])[skip:]
    w_sp, G_sp, coh_sp = ident.spectral_frf_mimo(u_both, y_both, fs, nperseg=int(p["welch_segment_s"] * fs))
    fig, axes = plotting.figure(nrows=1, ncols=2, figsize=(11, 5.2), layout="constrained")
    # |output / road| per output: its words and unit (the road displacement is in m)
    gain_label = {models.ACCELERATION: "|body acceleration / road displacement| [(m/s²)/m]",
                  models.DEFLECTION: "|suspension deflection / road displacement| [m/m]"}
    dense = np.geomspace(1.0, 200.0, 600)
    for ax, out in zip(axes, (models.ACCELERATION, models.DEFLECTION)):
        u = rec.signals[models.ROAD][skip:]
        y = rec.signals[out][skip:]
        H = ident.tone_frf(u, y, fs, tones)[: road_w.size]
        # the rig holds each command for a sample: compare with the ZOH equivalent, whose
        # half-sample delay (ωT/2, up to 0.075 rad here) a continuous curve would miss
        Gd = ct.c2d(ct.ss(G.A, G.B, G.C, G.D), 1.0 / fs, method="zoh")
        i_out = list(G.output_labels).index(out)
        exact = np.array([np.asarray(Gd(np.exp(1j * w / fs)))[i_out, 0] for w in road_w])
        err = np.abs(H / exact - 1)
        r = (models.ACCELERATION, models.DEFLECTION).index(out)
        keep = (coh_sp[:, r] > p["welch_min_coherence"]) & (w_sp >= road_w.min()) & (w_sp <= road_w.max())
        exact_sp = np.array([np.asarray(Gd(np.exp(1j * w / fs)))[i_out, 0] for w in w_sp[keep]])
        err_sp = np.abs(G_sp[keep, r, 0] / exact_sp - 1)
        values[out] = {"tone_gain": np.abs(H), "model_gain": np.abs(exact), "median_rel_error": float(np.median(err)),
                       "max_rel_error": float(np.max(err)),
                       "welch": {"n_frequencies_kept": int(keep.sum()), "median_rel_error": float(np.median(err_sp)),
                                 "note": f"two-input Welch H1, {p['welch_segment_s']} s Hann segments, kept where the "
                                         f"multiple coherence exceeds {p['welch_min_coherence']}"}}
        ax.loglog(dense, np.abs(frf.response(G, dense, out, models.ROAD)), color="0.4", lw=1,
                  label="the rig's own model (fitted parameters)")
        ax.loglog(w_sp[keep], np.abs(G_sp[keep, r, 0]), ".", color=plotting.COLORS["variant"], ms=3,
                  label=f"two-input Welch H1, coherence > {p['welch_min_coherence']} "
                        f"(median error {100 * np.median(err_sp):.2g} %)")
        ax.loglog(road_w, np.abs(H), "o", color=plotting.COLORS["n4s4"], ms=4,
                  label=f"tone phasors (median error {100 * np.median(err):.2g} %)")
        ax.set_xlabel("frequency ω [rad/s]")
        ax.set_ylabel(gain_label[out])
        plotting.legend_below(ax)
    fig.suptitle(f"Data: {source.label}", fontsize=8)
    axes[0].set_title("§3.1 non-parametric: road → body acceleration")
    axes[1].set_title("road → suspension deflection")
    plotting.save(fig, paths.figure(NAME))
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    print({k: (v["median_rel_error"], v["welch"]["median_rel_error"]) for k, v in values.items() if k in (models.ACCELERATION, models.DEFLECTION)})


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
