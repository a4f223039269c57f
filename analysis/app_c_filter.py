"""Appendix C's performance-output filter, reconstructed from the printed matrices.

The filtered plant's extra states x5, x6 are driven by a multiple of the
N4S4 acceleration output z, and the filtered output mixes z with them.  The
filter F(s) from z to the filtered output follows from the printed rows:
    x5' = g z + a55 x5 + a56 x6,  x6' = a65 x5,  z_f = d z + c5 x5 + c6 x6,
with g and d read as the ratios of the printed rows to C_z (their spread is
the printing precision).  Its poles, peak and half-power band are compared
with the thesis's "4-8 Hz".

F(s) = (n2 s² + n1 s + n0)/(s² + a1 s + a0) is a band-pass n1 s/(s² + a1 s + a0)
(the form of a second-order band-pass, whose half-power band is set by its
poles alone: ω = (±a1 + sqrt(a1² + 4 a0))/2) plus a high-pass n2 s²/(...)
whose gain n2 = d is the filter's floor at high frequency; n0 is the
printing residue (DC gain n0/a0).  The band-pass part's band is what "a
band-pass filter designed for 4-8 Hz" states; the floor is what makes the
realised filter something other than a band-pass.

Writes results/app_c_filter.json.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np

from qcar.science import frf, precision, printed, thesis, verify

from qcar.repro import paths, results

NAME = "app_c_filter"


def floor_range() -> dict:
    """The high-frequency floor d over the rounding set of the filter's printed entries.

    ``d`` is read as the stage reads it, the mean ratio of the filtered output's row to C_z, at every
    member of ``printed.rounding_set("n4s4", ("filter",))`` (the N4S4 model's own entries stay as printed).
    """
    rs = printed.rounding_set("n4s4", ("filter",))

    def ratios(m: dict) -> np.ndarray:
        return m["appendix_c.n4s4_filtered.C"][0, :4] / m["appendix_c.n4s4.C"][0]
    mean = precision.value_range(lambda m: float(np.mean(ratios(m))), rs, seed=0)
    smallest = precision.value_range(lambda m: float(np.min(np.abs(ratios(m)))), rs, seed=0)
    out = mean.as_result()
    out.pop("quantiles", None)
    out["smallest_entry_ratio_range"] = [smallest.lo, smallest.hi]
    out["dim"] = rs.dim
    return out


def band_pass_edges_Hz(A6: np.ndarray) -> tuple[float, float]:
    """Half-power edges of the band-pass part n1 s/(s² + a1 s + a0), from the filter block of the filtered A.

    s² + a1 s + a0 is the characteristic polynomial of A6[4:, 4:]; the edges
    depend on it alone (n1 only scales the gain).
    """
    _, a1, a0 = np.poly(np.asarray(A6, dtype=float)[4:, 4:]).real
    r = math.sqrt(a1**2 + 4 * a0)
    return (-a1 + r) / (4 * math.pi), (a1 + r) / (4 * math.pi)


def band_edge_ranges(nominal_Hz: list[float]) -> dict:
    """The band-pass part's edges over the rounding set of the printed filter entries (%.4g)."""
    rs = printed.rounding_set("n4s4", ("filter",))
    key = "appendix_c.n4s4_filtered.A"
    mine = band_pass_edges_Hz(rs.at(np.zeros(rs.dim))[key])
    if not np.allclose(mine, nominal_Hz, rtol=1e-9, atol=0):
        raise results.StageError(f"band-pass edges from the filter block {mine} differ from the stage's {nominal_Hz}")
    ends = [precision.value_range(lambda m, i=i: band_pass_edges_Hz(m[key])[i], rs, seed=0) for i in (0, 1)]
    return {
        "range": [[r.lo for r in ends], [r.hi for r in ends]],
        "range_first_order": [[r.first_order[0] for r in ends], [r.first_order[1] for r in ends]],
        "range_dominant_entries": [[{"entry": n, "share": sh} for n, sh in r.dominant] for r in ends],
        "range_note": (f"over the printed filter entries' digits (%.4g, {rs.dim} entries) the lower edge runs "
                       f"{ends[0].lo:.5g}–{ends[0].hi:.5g} Hz and the upper {ends[1].lo:.5g}–{ends[1].hi:.5g} Hz, "
                       "set by the poles' entries alone ("
                       + ", ".join(dict.fromkeys(n for r in ends for n, _ in r.dominant)) + ")"),
    }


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
    # The band-pass part n1 s/den: its half-power band in closed form, checked on the same grid.
    n1, a1, a0 = float(num[1]), float(den[1]), float(den[2])
    edges = [(-a1 + math.sqrt(a1**2 + 4 * a0)) / 2, (a1 + math.sqrt(a1**2 + 4 * a0)) / 2]
    bp = np.abs(n1 * 2j * np.pi * f / ((2j * np.pi * f) ** 2 + a1 * 2j * np.pi * f + a0))
    bp_band = f[bp >= bp.max() / math.sqrt(2)]
    values["band_pass_part"] = {
        "gain_at_centre": n1 / a1,
        "centre_Hz": math.sqrt(a0) / (2 * math.pi),
        "half_power_band_grid_Hz": [float(bp_band[0]), float(bp_band[-1])],
        "half_power_band_Hz": {"value": [e / (2 * math.pi) for e in edges],
                               "note": f"band-pass part {n1:.4g} s/(s² + {a1:.4g} s + {a0:.5g}) of F(s): centre "
                               f"{math.sqrt(a0) / (2 * math.pi):.3g} Hz, gain {n1 / a1:.3g} there, half-power band "
                               f"{edges[0] / (2 * math.pi):.3g}–{edges[1] / (2 * math.pi):.3g} Hz (set by the poles); the "
                               f"whole filter F(s) adds the high-pass {d:.3g} s²/(...), whose floor widens its half-power "
                               f"band to {band[0]:.3g}–{band[-1]:.3g} Hz"},
    }
    # A band-pass passes nothing at high frequency: d must be 0 to within the printing spread.
    values["rolls_off_at_high_frequency"] = {
        "value": bool(abs(d) <= float(np.ptp(d_ratios))),
        "note": f"|F(j∞)| = d = {d:.4g} (read from the printed C row to within {float(np.ptp(d_ratios)):.1g}): the filtered "
                f"output passes {d:.3g} z straight through, so the filter is a band-pass plus a floor",
    }
    fr = floor_range()
    node = values["rolls_off_at_high_frequency"]
    node["floor_range"] = fr
    # the gain tends to zero for a member only if its floor is zero (0 inside the floor's range)
    node["range"] = [bool(fr["range"][0] == fr["range"][1] == 0.0), bool(fr["range"][0] <= 0.0 <= fr["range"][1])]
    node["note"] += (f"; over the printed digits of the filter's entries ({fr['dim']} entries) the floor d runs from "
                     f"{fr['range'][0]:.5g} to {fr['range'][1]:.5g} (most from "
                     f"{', '.join(e['entry'] for e in fr['dominant_entries'][:2])}), and no single entry's ratio falls "
                     f"below {fr['smallest_entry_ratio_range'][0]:.4g}: "
                     + ("0 is outside the range, so no member rolls off and the verdict cannot flip"
                        if not node["range"][1] else "0 is inside the range, so the print cannot decide"))
    values["band_pass_part"]["half_power_band_Hz"].update(
        band_edge_ranges(values["band_pass_part"]["half_power_band_Hz"]["value"]))
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    print(values)


if __name__ == "__main__":
    main()
