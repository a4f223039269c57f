"""Fig. 2.4 "Amplitude peaks with various damping ratios": the magnification factor of eq. 2.22.

x k / f_0 = 1 / sqrt((1 - r²)² + (2 ζ r)²) against r = ω/ω_n for several ζ
(params.yaml), with each curve's peak marked.  The curves are eq. 2.22 in
closed form (qcar.science.derivation); the peak of each is also located on the
single-degree-of-freedom state-space model (qcar.science.models.single_dof, force
channel times k) by the Hamiltonian L∞ norm, a second method, and both are
compared with the textbook peak r = sqrt(1 - 2ζ²), height 1/(2ζ sqrt(1 - ζ²))
(ζ < 1/√2; no peak above r = 0 otherwise).

Writes figures/fig_2_4_amplitude_peaks.png and results/fig_2_4_amplitude_peaks.json.
"""

from __future__ import annotations

import math

import numpy as np

from qcar.science import derivation, models, norms

from qcar.repro import paths, plotting, results

NAME = "fig_2_4_amplitude_peaks"
M_KG, K_N_M = 1.0, 1.0          # eq. 2.22 is dimensionless: any m, k with ω_n = 1 rad/s


def textbook_peak(zeta: float) -> tuple[float, float] | None:
    """(r, height) of the peak of eq. 2.22 for 0 < ζ < 1/√2, else None (maximum at r = 0, or infinite at ζ = 0)."""
    if not 0 < zeta < 1 / math.sqrt(2):
        return None
    return math.sqrt(1 - 2 * zeta**2), 1 / (2 * zeta * math.sqrt(1 - zeta**2))


def main() -> None:
    p = results.params(NAME)
    r = np.linspace(0.0, float(p["r_max"]), int(p["n_points"]))
    wn = math.sqrt(K_N_M / M_KG)
    fig, ax = plotting.figure(figsize=(7.5, 4.6))
    rows = []
    values: dict = {"r": {"max": float(p["r_max"]), "n_points": int(p["n_points"])}, "curves": []}
    for zeta in p["zetas"]:
        zeta = float(zeta)
        with np.errstate(divide="ignore"):
            y = derivation.amplitude_eq_2_22(r, zeta)
        ref = textbook_peak(zeta)
        entry: dict = {"zeta": zeta, "textbook_peak": None if ref is None else {"r": ref[0], "height": ref[1]}}
        if zeta > 0:
            G = models.single_dof(M_KG, K_N_M, 2 * zeta * math.sqrt(K_N_M * M_KG))[models.MASS_DISPLACEMENT, models.FORCE]
            peak = norms.hinf_norm(G, what=f"single dof ζ={zeta:g}")
            k = int(np.argmax(y))
            entry.update(grid_peak={"r": float(r[k]), "height": float(y[k])},
                         state_space_peak={"r": peak.peak_frequency_rad_s / wn, "height": peak.value * K_N_M},
                         state_space_vs_eq_2_22_max_rel_difference=float(np.max(np.abs(
                             np.abs(norms.frequency_response(G, r * wn)[:, 0, 0]) * K_N_M - y) / y)))
            if ref is not None:
                rows.append([zeta, ref[0], entry["state_space_peak"]["r"], ref[1], entry["state_space_peak"]["height"]])
                ax.plot([ref[0]], [ref[1]], "o", ms=4, color="black")
        values["curves"].append(entry)
        ax.plot(r, np.minimum(y, 10 * p["y_max"]), lw=1.3, label=f"ζ = {zeta:g}")
    if rows:
        ax.plot([], [], "o", ms=4, color="black", label="peak r = √(1-2ζ²), 1/(2ζ√(1-ζ²))")
    ax.set(xlim=(0, p["r_max"]), ylim=(0, p["y_max"]), xlabel="frequency ratio ω/ω_n [-]",
           ylabel="magnification x k / f₀ [-]", title="Fig. 2.4 regenerated: eq. 2.22 for several damping ratios")
    ax.legend(loc="upper right", fontsize=8)
    values["figure"] = str(plotting.save(fig, paths.figure(NAME)).relative_to(paths.ROOT))
    with_ref = [c for c in values["curves"] if c["textbook_peak"]]
    values["max_peak_r_error"] = max(abs(c["state_space_peak"]["r"] - c["textbook_peak"]["r"]) for c in with_ref)
    values["max_peak_height_rel_error"] = max(abs(c["state_space_peak"]["height"] / c["textbook_peak"]["height"] - 1)
                                              for c in with_ref)
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    print(results.markdown_table(["ζ", "r textbook", "r state space", "height textbook", "height state space"], rows))


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
