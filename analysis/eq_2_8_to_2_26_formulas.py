"""Eq. 2.8 (viscous damper energy) and eq. 2.20 with eq. 2.24-2.26 (phase angle), evaluated as printed.

* Eq. 2.8, ``E = c ∫ ẋ² dx``, over one cycle of ``x = X sin ωt`` through the
  §4.3.2 damper, against the work of the damper force ``∮ F dx = π c ω X²``
  (and the corrected ``c ∫ ẋ² dt``);
* eq. 2.20, ``φ = tan⁻¹(cω / (k - mω²))``, for the body on its suspension
  (§4.3.2 values) at ω = 0, ω_n and "∞" (a large multiple of ω_n), against
  eq. 2.24-2.26 and the phase of the oscillator's frequency response.

Writes results/eq_2_8_to_2_26_formulas.json.
"""

from __future__ import annotations

import math

import numpy as np

from qcar.science import models, thesis

from qcar.repro import paths, results
from qcar.science import printed_formulas as pf

NAME = "eq_2_8_to_2_26_formulas"


def main() -> None:
    p = results.params(NAME)
    tuned = models.QuarterCarParams.tuned()
    m, k, c = tuned.m_s, tuned.k_s, tuned.c
    wn = math.sqrt(k / m)
    X = float(p["amplitude_m"])
    e = pf.damper_energy_per_cycle(c, X, wn)
    values: dict = {
        "damper_energy": {
            "eq_2_8_as_printed": {"value": e["eq_2_8_as_printed"],
                                  "note": f"c ∮ ẋ² dx = c ∫ ẋ³ dt vanishes over a cycle (X = {X:g} m, ω = ω_n = "
                                  f"{wn:.4g} rad/s, c = {c:g} N s/m) and has units N m²/s, not J; "
                                  f"c ∫ ẋ² dt = {e['corrected']:.6g} J"},
            "corrected_J": e["corrected"],
            "work_of_damper_force_J": {"value": e["work_of_damper_force"],
                                       "note": f"π c ω X², the area of the force-displacement loop of F = c ẋ (c ∫ ẋ² dt: "
                                       f"{e['corrected']:.6g} J); eq. 2.8 as printed, c ∮ ẋ² dx = c ∫ ẋ³ dt, vanishes over "
                                       "a cycle and has units N m²/s, not J"},
        },
    }
    w = np.array([0.0, wn, float(p["infinity_factor"]) * wn])
    printed = pf.phase_eq_2_20_deg(m, k, c, w)
    model = pf.phase_oscillator_deg(m, k, c, w)
    principal_inf = math.degrees(math.atan(c * w[2] / (k - m * w[2] ** 2)))
    values["phase"] = {
        "omega_rad_s": w,
        "eq_2_20_deg": printed,
        "oscillator_deg": model,
        "eq_2_24_to_2_26_deg": [0.0, float(thesis.value("phase_angle.at_natural_frequency_deg")),
                                float(thesis.value("phase_angle.at_infinity_deg"))],
        "eq_2_20_at_natural_frequency_deg": {
            "value": float(printed[1]),
            "note": f"tan⁻¹(cω/(k - mω²)) → tan⁻¹(+∞) at ω_n = {wn:.4g} rad/s; the oscillator's x lags f by "
                    f"{-model[1]:.6g}° (phase {model[1]:.6g}°, as eq. 2.25); toward ∞ eq. 2.20 gives "
                    f"{printed[2]:.4g}° on its continuous branch ({principal_inf:.2g}° on the principal one), "
                    f"eq. 2.26 and the oscillator {model[2]:.4g}°"},
        "oscillator_at_natural_frequency_deg": float(model[1]),
    }
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    print(values)


if __name__ == "__main__":
    main()
