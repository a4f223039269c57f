"""Fig. 4.7: Bode diagram of the tuned model, x_r -> x_s, linear frequency axis.

The thesis draws the tuned model "that includes dissipation effects (see
Appendix-b)" with absolute magnitude on a linear frequency axis.  Three
damping values are in the thesis for the same model (§4.3.2: c = 20,
Appendix B: c = 27, eq. 4.46-4.49: c = 2), so all three are drawn.

Writes figures/fig_4_7_bode_tuned.png and results/fig_4_7_bode_tuned.json.
"""

from __future__ import annotations

import numpy as np

from qcar.science import frf, models

from qcar.repro import paths, plotting, results

NAME = "fig_4_7_bode_tuned"


def main() -> None:
    p = results.params(NAME)
    w = np.linspace(p["w_min_rad_s"], p["w_max_rad_s"], p["n_points"])
    tuned = models.QuarterCarParams.tuned()
    variants = {
        "appendix_b_c27": ("Appendix B (c = 27 N s/m)", models.appendix_b(), plotting.COLORS["tuned"]),
        "section_4_3_2_c20": ("§4.3.2 parameters (c = 20 N s/m)",
                              models.physical_model(tuned, outputs=[models.BODY_DISPLACEMENT]), plotting.COLORS["variant"]),
        "eq_4_46_c2": ("eq. 4.46-4.49 denominator (c = 2 N s/m)",
                       models.physical_model(tuned.replace(c=2.0), outputs=[models.BODY_DISPLACEMENT]),
                       plotting.COLORS["variant2"]),
    }
    fig, (ax_m, ax_p) = plotting.figure(nrows=2, ncols=1, sharex=True, figsize=(7, 6))
    values = {}
    for key, (label, sys, color) in variants.items():
        if key == "appendix_b_c27":
            sys = models.body_displacement(sys)  # Appendix B's outputs are [z; y]
        h = frf.response(sys, w, models.BODY_DISPLACEMENT, models.ROAD)
        mag = np.abs(h)
        peaks = frf.local_maxima(w, mag)
        values[key] = {"peaks": [{"w_rad_s": a, "magnitude": b} for a, b in peaks],
                       "dc_gain": float(mag[0]), "modes": models.modes(sys)}
        ax_m.plot(w, mag, color=color, label=label)
        ax_p.plot(w, np.degrees(np.unwrap(np.angle(h))), color=color)
    ax_m.set_ylabel("|x_s / x_r| [-]")
    ax_m.set_title("Fig. 4.7: tuned model, road displacement → body displacement")
    ax_m.legend()
    ax_p.set_ylabel("phase [deg]")
    ax_p.set_xlabel("frequency ω [rad/s] (linear axis, as in the thesis)")
    plotting.save(fig, paths.figure(NAME))
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    for k, v in values.items():
        print(k, v["peaks"])


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
