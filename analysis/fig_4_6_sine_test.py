"""Fig. 4.6: the sine-test results of Table 4.1 with each model's |x_s/x_r|(jω).

The measured ratio is ||x_s|| / ||x_r|| over 9 s runs (§4.3.2); for a linear
model in steady state it equals |G(jω)| with G: x_r -> x_s, which is what is
drawn here (the transient-aware re-run is the rig issue's).  The N4S4 model
has no x_s output; its acceleration channel gives |x_s| = |z|/ω² in steady
state, in whatever units its accelerometer channel had (not stated).  The
model fitted to Table 4.1 by the stage fig_4_6_sine_test_rig is drawn too:
it was fitted to the 9 s ratio with its transient, so its steady-state curve
here scores a little differently from that stage's fit.

Writes figures/fig_4_6_sine_test.png and results/fig_4_6_sine_test.json.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
from matplotlib.ticker import NullFormatter

from qcar import frf, models, paths, plotting, results, standin, thesis

NAME = "fig_4_6_sine_test"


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


def main() -> None:
    p = results.params(NAME)
    table = thesis.value("sine_test.table_4_1")
    w_meas = np.array(table["frequency_rad_s"], dtype=float)
    r_meas = np.array(table["ratio"], dtype=float)
    w = np.linspace(p["w_min_rad_s"], p["w_max_rad_s"], p["n_points"])
    peaks = frf.local_maxima(w_meas, r_meas)
    resonance = max(peaks, key=lambda t: t[1])

    fig, axes = plotting.figure(nrows=1, ncols=2, figsize=(11, 4.2))
    values = {"measured": {"n_frequencies": len(w_meas), "resonance_rad_s": {"value": resonance[0],
              "note": f"largest interior local maximum of Table 4.1 ({resonance[1]:.4g} at {resonance[0]:g} rad/s)"}}}
    colors = {"mathematical": plotting.COLORS["mathematical"], "tuned": plotting.COLORS["tuned"],
              "tuned_section_4_3_2": plotting.COLORS["variant"], "n4s4": plotting.COLORS["n4s4"],
              "fitted": plotting.COLORS["variant2"]}
    for key, (label, fn) in curves().items():
        pred = fn(w_meas)
        dense = fn(w)
        in_band = (w >= w_meas[0]) & (w <= w_meas[-1])
        k = int(np.argmax(np.where(in_band, dense, -np.inf)))
        k_all = int(np.argmax(dense))
        values[key] = {
            "fit_percent": frf.fit_percent(r_meas, pred),
            "rms_log_error_dB": frf.rms_log_error_db(r_meas, pred),
            "peak_in_table_band_rad_s": float(w[k]),
            "peak_rad_s": {"value": float(w[k_all]), "note": f"{label}: |x_s/x_r| peaks at {w[k_all]:.3g} rad/s "
                           f"(value {dense[k_all]:.3g}); Table 4.1 resonance at {resonance[0]:g} rad/s"},
        }
        for ax in axes:
            ax.plot(w, dense, color=colors[key], lw=1.3,
                    label=f"{label}: fit {values[key]['fit_percent']:.0f} %, {values[key]['rms_log_error_dB']:.1f} dB rms")
    fm, ft = values["mathematical"]["fit_percent"], values["tuned"]["fit_percent"]
    em, et = values["mathematical"]["rms_log_error_dB"], values["tuned"]["rms_log_error_dB"]
    # Two metrics fixed in advance; the claim holds only where both agree.
    values["tuned_fits_better_than_mathematical"] = {
        "value": [bool(ft > fm), bool(et < em)],
        "note": f"fit to Table 4.1, [normalised fit %, rms log error]: tuned (App. B) {ft:.1f} % / {et:.1f} dB, "
                f"mathematical (App. A) {fm:.1f} % / {em:.1f} dB",
    }
    for ax in axes:
        ax.plot(w_meas, r_meas, "o", color=plotting.COLORS["measured"], ms=4, label="Table 4.1 (measured)")
        ax.set_xlabel("frequency ω [rad/s]")
        ax.set_ylabel("ratio ||x_s|| / ||x_r|| [-]")
    axes[0].set_ylim(0, 3)
    axes[0].set_title("Fig. 4.6: sine test, linear axes (as in the thesis)")
    axes[1].set_xscale("log")
    axes[1].xaxis.set_minor_formatter(NullFormatter())
    axes[1].set_yscale("log")
    axes[1].set_xlim(w_meas[0] * 0.5, w[-1])
    axes[1].set_title("same, logarithmic axes")
    axes[1].legend(loc="lower left")
    plotting.save(fig, paths.figure(NAME))
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    for k, v in values.items():
        print(k, v)


if __name__ == "__main__":
    main()
