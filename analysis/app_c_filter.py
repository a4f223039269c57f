"""Appendix C's performance-output filter, reconstructed from the printed matrices.

The filtered plant's extra states x5, x6 are driven by a multiple of the
N4S4 acceleration output z, and the filtered output mixes z with them.  The
filter F(s) from z to the filtered output follows from the printed rows:
    x5' = g z + a55 x5 + a56 x6,  x6' = a65 x5,  z_f = d z + c5 x5 + c6 x6,
with g and d read as the ratios of the printed rows to C_z (their spread is
the printing precision).  Its poles, peak and half-power band are compared
with the thesis's "4-8 Hz".

Writes results/app_c_filter.json.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np

from qcar import frf, paths, results, thesis, verify

NAME = "app_c_filter"


def main() -> None:
    p = results.params(NAME)
    A6 = thesis.matrix("appendix_c.n4s4_filtered.A")
    C6 = thesis.matrix("appendix_c.n4s4_filtered.C")
    Cz = thesis.matrix("appendix_c.n4s4.C")[0]
    g_ratios = A6[4, :4] / Cz
    d_ratios = C6[0, :4] / Cz
    g, d = float(np.mean(g_ratios)), float(np.mean(d_ratios))
    F = ct.ss(A6[4:, 4:], [[g], [0.0]], C6[:1, 4:], [[d]])
    num, den = frf.tf_coefficients(ct.ss(F.A, F.B, F.C, F.D, inputs=["z"], outputs=["zf"]), "zf", "z")
    f = np.linspace(p["f_min_Hz"], p["f_max_Hz"], p["n_points"])
    mag = np.abs(frf.response(ct.ss(F.A, F.B, F.C, F.D, inputs=["z"], outputs=["zf"]), 2 * np.pi * f, "zf", "z"))
    k = int(np.argmax(mag))
    band = f[mag >= mag[k] / math.sqrt(2)]
    poles = np.linalg.eigvals(F.A)
    wn = float(np.sqrt(np.prod(np.abs(poles))))
    values = {
        "input_gain": {"value": g, "spread": float(np.ptp(g_ratios))},
        "feedthrough": {"value": d, "spread": float(np.ptp(d_ratios))},
        "numerator": num, "denominator": den,
        "poles": verify.pole_list(poles),
        "natural_frequency_Hz": wn / (2 * math.pi),
        "damping_ratio": float(-poles.real.mean() / wn),
        "peak_Hz": float(f[k]), "peak_gain": float(mag[k]),
        "high_frequency_gain": d,
        "half_power_band_Hz": {"value": [float(band[0]), float(band[-1])], "note": f"F(s) = ({num[0]:.4g} s² + {num[1]:.4g} s + {num[2]:.2g})/(s² + {den[1]:.4g} s + {den[2]:.5g}); peak {mag[k]:.3g} at {f[k]:.3g} Hz; gain → {d:.3g} at high frequency, so a band-pass with a high-frequency floor; half-power band {band[0]:.3g}–{band[-1]:.3g} Hz around the peak at {f[k]:.3g} Hz; poles at ω_n = {wn / (2 * math.pi):.3g} Hz, ζ = {-poles.real.mean() / wn:.3g}"},
        "order": int(F.nstates),
    }
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    print(values)


if __name__ == "__main__":
    main()
