"""§4.3.2 "one can deduce the location of φ values which are around -90°": the phase of x_s/x_r at the resonances.

Table 4.1 holds magnitudes only, so the statement needs the rig.  Read with
eq. 2.25 (ω = ω_n -> φ = -90°): the sine test locates the resonance, where the
phase of body displacement against road displacement is -90°.  Computed as
a surrogate:

* for the §4.3.2 tuned model and the model fitted to Table 4.1: the phase of
  x_s/x_r at each peak of |x_s/x_r|, the frequencies where the phase passes
  -90° and -270°, and the undamped natural frequencies (eq. 2.27-2.28 corrected);
* on the MuJoCo rig's sine test (stage fig_4_6_sine_test_rig, the steady-state
  phasor fit of each run): the phase at the tested frequency of largest gain
  and where the measured phase passes -90°.

Writes results/tab_4_1_phase.json.
"""

from __future__ import annotations

import numpy as np

from qcar.science import consistency, frf, models, norms

from qcar.repro import paths, results, standin

NAME = "tab_4_1_phase"


def crossings(w: np.ndarray, phase_deg: np.ndarray, level: float) -> list[float]:
    """Frequencies where a sampled (unwrapped) phase curve passes ``level``, by linear interpolation."""
    d = np.asarray(phase_deg, dtype=float) - level
    out = []
    for i in range(d.size):
        if d[i] == 0.0 and 0 < i < d.size - 1 and d[i - 1] * d[i + 1] < 0:   # passes exactly at a sample
            out.append(float(w[i]))
        elif i < d.size - 1 and d[i] * d[i + 1] < 0:
            out.append(float(w[i] - d[i] * (w[i + 1] - w[i]) / (d[i + 1] - d[i])))
    return out


def model_phase(p: models.QuarterCarParams, w: np.ndarray) -> dict:
    G = models.physical_model(p, active=False, outputs=(models.BODY_DISPLACEMENT,))
    H = norms.frequency_response(G, w)[:, 0, 0]
    ph = np.degrees(np.unwrap(np.angle(H)))
    peaks = frf.local_maxima(w, np.abs(H))
    wn = consistency.natural_frequencies_corrected(p)
    return {
        "params": vars(p),
        "peaks": [{"w_rad_s": wp, "magnitude": mp, "phase_deg": float(np.interp(wp, w, ph))} for wp, mp in peaks],
        "minus_90_deg_at_rad_s": crossings(w, ph, -90.0),
        "minus_270_deg_at_rad_s": crossings(w, ph, -270.0),
        "undamped_natural_frequencies_rad_s": list(wn),
        "phase_at_undamped_natural_frequencies_deg": [float(np.interp(x, w, ph)) for x in wn],
        "modes": models.modes(models.physical_model(p)),
    }


def rig_phase(steady: dict) -> dict:
    w = np.asarray(steady["frequency_rad_s"], dtype=float)
    gain = np.asarray(steady["gain_mean"], dtype=float)
    ph = np.degrees(np.unwrap(np.radians(np.asarray(steady["phase_deg_mean"], dtype=float))))
    k = int(np.argmax(gain))
    return {"frequency_rad_s": w, "phase_deg_unwrapped": ph, "largest_gain_at_rad_s": float(w[k]),
            "largest_gain": float(gain[k]), "phase_at_largest_gain_deg": float(ph[k]),
            "largest_gain_at_band_edge": bool(k in (0, w.size - 1)),
            "minus_90_deg_at_rad_s": crossings(w, ph, -90.0)}


def main() -> None:
    p = results.params(NAME)
    w = np.geomspace(p["w_min_rad_s"], p["w_max_rad_s"], int(p["n_points"]))
    rig_run = results.read_json(paths.result(standin.FIT_STAGE))["values"]
    values: dict = {"tuned": model_phase(models.QuarterCarParams.tuned(), w),
                    "fitted": model_phase(standin.fitted_params(), w)}
    for key in ("tuned", "fitted"):
        values[f"rig_{key}"] = rig_phase(rig_run[key]["steady_state"])
    rt = values["rig_tuned"]
    first = [values["tuned"]["peaks"][0]["phase_deg"], values["fitted"]["peaks"][0]["phase_deg"],
             values["rig_fitted"]["phase_at_largest_gain_deg"]]
    values["phase_at_first_resonance_deg"] = {
        "value": first,
        "note": (f"phase of x_s/x_r at the first peak of |x_s/x_r|: tuned model {first[0]:.1f}° at "
                 f"{values['tuned']['peaks'][0]['w_rad_s']:.3g} rad/s (passes -90° at "
                 f"{values['tuned']['minus_90_deg_at_rad_s'][0]:.3g}), model fitted to Table 4.1 {first[1]:.1f}° at "
                 f"{values['fitted']['peaks'][0]['w_rad_s']:.3g} rad/s (passes -90° only at "
                 f"{values['fitted']['minus_90_deg_at_rad_s'][0]:.3g} rad/s), MuJoCo sine test on the fitted rig "
                 f"{first[2]:.1f}° at its largest-gain frequency {values['rig_fitted']['largest_gain_at_rad_s']:g} rad/s "
                 f"(measured phase passes -90° at {values['rig_fitted']['minus_90_deg_at_rad_s'][0]:.3g} rad/s); "
                 f"the tuned rig's peak lies below the tested band (largest gain at the band edge "
                 f"{rt['largest_gain_at_rad_s']:g} rad/s)")}
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    print(values["phase_at_first_resonance_deg"])


if __name__ == "__main__":
    main()
