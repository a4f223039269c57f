"""§5.2.2 "controller gain is too high to be realized in the real system": the Appendix B controller measured.

The thesis gives no measure; qcar.science.realisability computes, for the published
controllers (Appendix B, and Appendix A and C for comparison), run on a DAQ
at the rig's sample rate (params.yaml rig.timestep_s, also the hardware
config's rate) with the stand-in rig's deflection sensor (params.yaml
sensors: quantisation step and white-noise std, assumed, not from the
thesis):

* the peak gain sup |K(jω)| [N/m], the high-frequency gain (|D|, |K(jω_N)|);
* the force one quantisation step commands at the worst frequency, and
  noise_sigmas × the rms force the sensor noise commands, each against the
  XTB38's continuous force (lower end of §4.1.1's range, qcar.sim.rig.force_limit);
* the fastest controller pole against the Nyquist frequency.

Each criterion is one boolean.  Appendix C's controller maps the N4S4 model's
deflection signal to its force signal in the identification data's units,
read here as m and N (as the actuator claims do).

Writes results/app_b_controller_realisability.json.
"""

from __future__ import annotations

import numpy as np

from qcar.science import models, norms, printed, realisability

from qcar.repro import paths, results

from qcar.sim import rig

NAME = "app_b_controller_realisability"
SEED = 0
SEARCH = {"n_samples": 128, "n_vertices": 32, "n_refine": 2, "refine_evaluations": 200}
# The noise force's integral on a coarser frequency grid for the search; the ends found are re-evaluated
# on realisability's own grid.
SEARCH_NOISE_POINTS = 4001
CONTROLLERS = {"mathematical": models.appendix_a_controller, "tuned": models.appendix_b_controller,
               "n4s4": models.appendix_c_controller}


def _hull(r: dict) -> tuple[float, float]:
    """The search's attained ends joined with the linearised ones (an outer estimate where f is nearly affine)."""
    lo, hi = r["range"]
    f = r.get("range_first_order", [lo, hi])
    return min(lo, f[0]), max(hi, f[1])


def rounding_ranges(key: str, *, sample_rate_Hz: float, quantum_m: float, noise_std_m: float, force_limit_N: float,
                    noise_sigmas: float) -> dict:
    """The three criteria's quantities and booleans over the controller's printed digits (Appendix A-C)."""
    rate = sample_rate_Hz
    q_force = printed.design_range(
        key, ("controller",), lambda M: quantum_m * printed.fast_peak(M.controller),
        verify=lambda M: quantum_m * norms.peak_gain(M.controller, what="rounding-set member").value, seed=SEED, **SEARCH)
    noise = printed.design_range(
        key, ("controller",),
        lambda M: noise_sigmas * realisability.noise_force_rms(M.controller, sample_rate_Hz=rate, noise_std_m=noise_std_m,
                                                               n_points=SEARCH_NOISE_POINTS),
        verify=lambda M: noise_sigmas * realisability.noise_force_rms(M.controller, sample_rate_Hz=rate,
                                                                      noise_std_m=noise_std_m),
        seed=SEED, **SEARCH)
    fastest = printed.design_range(
        key, ("controller",), lambda M: float(np.max(np.abs(np.linalg.eigvals(np.asarray(M.controller.A, dtype=float))))),
        seed=SEED, **SEARCH)
    limits = (force_limit_N, force_limit_N, float(np.pi * rate))
    quantities = (q_force, noise, fastest)
    hulls = [_hull(r) for r in quantities]
    lo_true = [bool(h[0] > lim) for h, lim in zip(hulls, limits)]     # exceeds for every member
    hi_true = [bool(h[1] > lim) for h, lim in zip(hulls, limits)]     # exceeds for some member
    return {"quantisation_step_force_N": q_force, "noise_force_N": noise, "fastest_pole_rad_s": fastest,
            "limits": list(limits), "too_high": [lo_true, hi_true],
            "realisable": [[not x for x in hi_true], [not x for x in lo_true]],
            # factor by which a criterion's quantity would have to change to flip (1: it flips inside the set)
            "flip_factors": [max(lim / h[1] if h[1] > 0 else float("inf"), h[0] / lim, 1.0) for h, lim in zip(hulls, limits)]}


def main() -> None:
    p = results.params(NAME)
    sample_rate_Hz = 1.0 / float(results.params("rig")["timestep_s"])
    sensors = results.params("sensors")
    q = float(sensors["quantum"][models.DEFLECTION])
    sigma = float(sensors["noise_std"][models.DEFLECTION])
    limit = rig.force_limit("continuous")
    values: dict = {"sample_rate_Hz": sample_rate_Hz, "quantum_m": q, "noise_std_m": sigma, "force_limit_N": limit,
                    "noise_sigmas": float(p["noise_sigmas"]), "criteria": list(realisability.CRITERIA)}
    for key, make in CONTROLLERS.items():
        r = realisability.assess(make(), sample_rate_Hz=sample_rate_Hz, quantum_m=q, noise_std_m=sigma,
                                 force_limit_N=limit, noise_sigmas=float(p["noise_sigmas"]))
        summary = (f"peak |K| {r['peak_gain_N_per_m']:.4g} N/m; one {q:g} m step -> {r['quantisation_step_force_N']:.3g} N; "
                   f"{p['noise_sigmas']:g}σ noise force {r['noise_force_N']:.3g} N (σ = {sigma:g} m); against {limit:g} N; "
                   f"fastest pole {r['fastest_pole_rad_s']:.4g} rad/s against Nyquist {r['nyquist_rad_s']:.4g} rad/s "
                   f"at {sample_rate_Hz:g} Hz")
        values[key] = dict(r, too_high={"value": r["too_high"], "note": f"[{', '.join(realisability.CRITERIA)}]: {summary}"},
                           realisable={"value": r["realisable"], "note": f"negations of too_high: {summary}"})
        rr = rounding_ranges(key, sample_rate_Hz=sample_rate_Hz, quantum_m=q, noise_std_m=sigma, force_limit_N=limit,
                             noise_sigmas=float(p["noise_sigmas"]))
        spread = (f"over the controller's printed digits ({rr['fastest_pole_rad_s']['dim']} entries): step force "
                  f"{rr['quantisation_step_force_N']['range'][0]:.3g} to {rr['quantisation_step_force_N']['range'][1]:.3g} N, "
                  f"noise force {rr['noise_force_N']['range'][0]:.3g} to {rr['noise_force_N']['range'][1]:.3g} N, "
                  f"fastest pole {rr['fastest_pole_rad_s']['range'][0]:.4g} to {rr['fastest_pole_rad_s']['range'][1]:.4g} "
                  f"rad/s; each criterion would need its quantity changed by a factor "
                  f"{', '.join(f'{x:.3g}' for x in rr['flip_factors'])} to flip")
        dominated = "; most spread from " + ", ".join(
            f"{name}: {rr[name]['dominant_entries'][0]['entry']}" for name in
            ("quantisation_step_force_N", "noise_force_N", "fastest_pole_rad_s") if rr[name]["dominant_entries"])
        flips = ("no criterion flips in the set" if rr["too_high"][0] == rr["too_high"][1]
                 else "a criterion flips inside the set")
        values[key]["rounding_set"] = rr
        values[key]["too_high"].update(range=rr["too_high"])
        values[key]["too_high"]["note"] += f"; {spread}{dominated}: {flips}"
        values[key]["realisable"].update(range=rr["realisable"])
        values[key]["realisable"]["note"] += f"; {spread}{dominated}: {flips}"
        print(key, summary, r["too_high"], rr["too_high"])
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})


if __name__ == "__main__":
    main()
