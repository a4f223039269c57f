"""Fig. 2.5 "Amplitude peaks of a suspension": the two-peak response of a two-mass suspension, with eq. 2.27-2.28.

|x_s/x_r|(jω) of the passive §4.2 model (eq. 4.17) for the §4.3.2 tuned
parameters and for the parameters fitted to Table 4.1 (stage
fig_4_6_sine_test_rig), with damping and with c = 0 (whose peaks are the
natural frequencies themselves).  Marked: "the points of the peak
frequencies" by eq. 2.27-2.28 as printed (qcar.science.consistency: they give ω², and
with k_t/m_s where k_s/m_s belongs) and corrected, against the undamped
eigenfrequencies (qcar.science.models.undamped_natural_frequencies).

Writes figures/fig_2_5_suspension_peaks.png and results/fig_2_5_suspension_peaks.json.
"""

from __future__ import annotations

import numpy as np

from qcar.science import consistency, frf, models

from qcar.repro import paths, plotting, results, standin

NAME = "fig_2_5_suspension_peaks"


def main() -> None:
    p = results.params(NAME)
    w = np.geomspace(p["w_min_rad_s"], p["w_max_rad_s"], int(p["n_points"]))
    cases = {"tuned": ("§4.3.2 tuned parameters", models.QuarterCarParams.tuned(), plotting.COLORS["tuned"]),
             "fitted": ("fitted to Table 4.1", standin.fitted_params(), plotting.COLORS["variant"])}
    fig, axes = plotting.figure(nrows=1, ncols=2, figsize=(12, 5.6), layout="constrained")
    values: dict = {}
    for ax, (key, (label, q, color)) in zip(axes, cases.items()):
        damped = models.physical_model(q, active=False, outputs=(models.BODY_DISPLACEMENT,))
        undamped = models.physical_model(q, active=False, dissipation=False, outputs=(models.BODY_DISPLACEMENT,))
        H = np.abs(frf.response(damped, w, models.BODY_DISPLACEMENT, models.ROAD))
        with np.errstate(divide="ignore", invalid="ignore"):
            H0 = np.abs(frf.response(undamped, w, models.BODY_DISPLACEMENT, models.ROAD))
        printed = consistency.natural_frequencies_eq_2_27_as_printed(q)
        corrected = consistency.natural_frequencies_corrected(q)
        eigen = models.undamped_natural_frequencies(q)
        peaks = frf.local_maxima(w, H)
        values[key] = {
            "params": vars(q), "peaks_damped": [{"w_rad_s": a, "magnitude": b} for a, b in peaks],
            "eq_2_27_28_as_printed": list(printed), "eq_2_27_28_corrected_rad_s": list(corrected),
            "undamped_eigenfrequencies_rad_s": list(eigen),
            "corrected_vs_eigen_max_rel_difference": float(max(abs(c / e - 1) for c, e in zip(corrected, eigen))),
            "as_printed_over_eigen_squared": [float(a / e**2) for a, e in zip(printed, eigen)],
        }
        ax.loglog(w, H, color=color, lw=1.6, label=f"|x_s/x_r|, {label} (c = {q.c:.4g} N s/m)")
        ax.loglog(w, np.clip(H0, 1e-12, 1e4), color=color, lw=0.8, ls="--", alpha=0.7, label="same with c = 0")
        for i, (c, a) in enumerate(zip(corrected, printed)):
            ax.axvline(c, color="black", lw=1.0, label="eq. 2.27-2.28 corrected (√, k_s/m_s)" if i == 0 else None)
            ax.axvline(a, color="tab:red", lw=1.0, ls=":", label="eq. 2.27-2.28 as printed (read as rad/s)" if i == 0 else None)
        for wp, hp in peaks:
            ax.plot([wp], [hp], "o", ms=4, color=color)
        ax.set(xlim=(p["w_min_rad_s"], p["w_max_rad_s"]), ylim=(1e-4, 3e2), xlabel="frequency ω [rad/s]",
               ylabel="|x_s / x_r| [-]", title=f"{label}: peaks {', '.join(f'{a:.3g}' for a, _ in peaks)} rad/s")
        plotting.legend_below(ax, ncol=2)
    fig.suptitle("Fig. 2.5 regenerated: amplitude peaks of the two-mass suspension, and where eq. 2.27-2.28 put them")
    values["figure"] = str(plotting.save(fig, paths.figure(NAME)).relative_to(paths.ROOT))
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    for key in cases:
        v = values[key]
        print(key, "peaks", [round(x["w_rad_s"], 4) for x in v["peaks_damped"]], "printed", v["eq_2_27_28_as_printed"],
              "corrected", v["eq_2_27_28_corrected_rad_s"], "eigen", v["undamped_eigenfrequencies_rad_s"])


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
