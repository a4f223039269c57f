"""Fig. 4.5: the road-step response of the passive rig, on the MuJoCo rig (§4.3.1).

The thesis applied "a shortened unit step" as road input to the passive rig
and read the response x_s as underdamped, "damping ratio between 0 and 1,
much closer to 1".  Here the step (height and timing from params.yaml) runs on
the MuJoCo rig, with the sensor model, for the §4.3.2 tuned parameters and
for the parameters fitted to Table 4.1 (from the fig_4_6_sine_test_rig
stage); ζ and ω_n are read off the recorded x_s (overshoot and logarithmic
decrement, qcar.science.transient) and compared with the model's modes.

How firmly the fitted rig's ζ answers "much closer to 1" depends on how well
Table 4.1 fixes the parameters.  The fit (qcar.sim.fit) reports the covariance of
the fitted log-parameters (Jacobian at the optimum, σ² (JᵀJ)⁻¹); it is
propagated to the slow mode's ζ by the delta method (central differences of
the model's ζ with respect to the log-parameters) and checked by seeded
Monte Carlo sampling of the same Gaussian.  The range written beside the
read-off ζ is ±n σ (params.yaml), and the stage reports the cut-offs at which
the verdict on 0.5 < ζ < 1 would change.

Writes figures/fig_4_5_transient_response.png,
results/fig_4_5_transient_response.json and
results/fig_4_5_transient_response.csv (the step responses, for `dvc plots show`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from qcar.sim import backends, catalog, runner

from qcar.science import models, thesis, transient

from qcar.repro import paths, plotting, results, series, standin

NAME = "fig_4_5_transient_response"
SECTION = "step_test"


def slow_mode_zeta(params: models.QuarterCarParams) -> float:
    """ζ of the model's lowest-frequency mode (the body bounce the step shows)."""
    return models.modes(models.physical_model(params))[0]["zeta"]


def zeta_uncertainty(fit: dict[str, Any], *, n_samples: int, seed: int, step: float = 1e-5) -> dict[str, Any]:
    """σ of the slow mode's ζ from the Table 4.1 fit's log-parameter covariance.

    Parameters
    ----------
    fit : dict
        The ``fit`` node of results/fig_4_6_sine_test_rig.json (``params``,
        ``free``, ``rel_std`` = σ of each log-parameter, ``correlation``).
    n_samples : int
        Monte Carlo samples for the cross-check.
    seed : int
        Seed of the Monte Carlo sampling.
    step : float
        Central-difference step in the log-parameters.

    Returns
    -------
    dict
        ``zeta`` (at the fit), ``sigma`` (delta method), ``gradient`` (dζ/dlog θ),
        ``monte_carlo`` (mean, σ, 2.275 % and 97.725 % quantiles).
    """
    free = list(fit["free"])
    base = models.QuarterCarParams(**fit["params"])
    sd = np.array([fit["rel_std"][n] for n in free], dtype=float)
    cov = np.asarray(fit["correlation"], dtype=float) * np.outer(sd, sd)
    theta = np.log([getattr(base, n) for n in free])

    def zeta_at(t: np.ndarray) -> float:
        return slow_mode_zeta(base.replace(**{n: float(v) for n, v in zip(free, np.exp(t))}))

    grad = np.array([(zeta_at(theta + step * e) - zeta_at(theta - step * e)) / (2 * step) for e in np.eye(len(free))])
    sigma = float(np.sqrt(grad @ cov @ grad))
    rng = np.random.default_rng(seed)
    draws = np.array([zeta_at(t) for t in rng.multivariate_normal(theta, cov, size=n_samples)])
    return {"zeta": zeta_at(theta), "sigma": sigma, "gradient": dict(zip(free, grad)),
            "monte_carlo": {"n_samples": n_samples, "seed": seed, "mean": float(draws.mean()),
                            "sigma": float(draws.std(ddof=1)),
                            "quantiles_2sigma": [float(q) for q in np.quantile(draws, [0.02275, 0.97725])]}}


def fitted_zeta_sensitivity(fitted: dict[str, Any], p: dict[str, Any]) -> dict[str, Any]:
    """The read-off ζ of the fitted rig with its range and the cut-offs where the verdict changes."""
    fit = results.read_json(paths.result(standin.FIT_STAGE))["values"]["fit"]
    u = zeta_uncertainty(fit, n_samples=p["zeta_mc_samples"], seed=p["seed"])
    z = fitted["zeta_from_response"]["value"]
    n = float(p["zeta_range_sigmas"])
    # σ is the model ζ's; the read-off differs from the model's ζ by the read-off method, not by the parameters
    lo, hi = z - n * u["sigma"], z + n * u["sigma"]
    cut = float(thesis.value("statements.step_response_damping_ratio")[0])
    verdict_at = "inside" if lo > cut else ("outside" if hi < cut else "straddling")
    return {**u, "read_off_zeta": z, "n_sigma": n, "range": [lo, hi],
            "cutoffs": {"ledger_cutoff": cut, "nominal_flips_at": z, "range_above_cutoff_below": lo,
                        "range_below_cutoff_above": hi, "range_vs_ledger_cutoff": verdict_at,
                        "note": f"the project's cut-off for 'much closer to 1' is ζ > {cut:g}; the read-off value "
                                f"{z:.3g} passes any cut-off below {z:.3g}, the ±{n:g} σ range lies wholly above "
                                f"cut-offs below {lo:.3g} and wholly below cut-offs above {hi:.3g}, so at {cut:g} "
                                f"the fit's uncertainty {'decides it' if verdict_at != 'straddling' else 'cannot decide'}"
                                f" (σ_ζ = {u['sigma']:.3g}; Monte Carlo σ {u['monte_carlo']['sigma']:.3g}). The "
                                "covariance treats the fit's residuals (model misfit, not measurement noise) as "
                                "independent errors"}}


def main() -> None:
    p = results.params(SECTION)
    sensors = standin.sensors()
    cases = {"tuned": ("§4.3.2 tuned parameters", models.QuarterCarParams.tuned()),
             "fitted": ("fitted to Table 4.1", standin.fitted_params())}
    exp = catalog.step_test_from(p)
    fig, ax = plotting.figure(figsize=(8, 5.0), layout="constrained")
    ax.plot(exp.time_s, exp.road_m * 100, color="0.5", lw=1, ls="--", label="road step x_r")
    colors = {"tuned": plotting.COLORS["tuned"], "fitted": plotting.COLORS["variant"]}
    values: dict = {"step": exp.describe()["inputs"]}
    # every 5th sample (200 Hz) of the 1 kHz records: the rig's fast mode (110 rad/s) at 11 samples a period
    step_curves = {"time_s": exp.time_s[::5], "road_m": exp.road_m[::5]}
    for key, (label, params) in cases.items():
        cfg = standin.rig_config(params)
        rec = runner.run(exp, backends.MujocoBackend(cfg, sensors=sensors))
        xs = rec.signals[models.BODY_DISPLACEMENT]
        step_curves[f"body_{key}_m"] = xs[::5]
        m = transient.step_metrics(rec.time_s, xs, start_s=p["start_s"], final=p["amplitude_m"])
        model_modes = models.modes(models.physical_model(params))
        slow = model_modes[0]
        values[key] = {
            "params": vars(params), "metrics": m, "model_modes": model_modes,
            "zeta_from_response": {"value": m["zeta_log_decrement"],
                                   "note": f"{label}: ζ read off the MuJoCo step (log decrement {m['zeta_log_decrement']}, "
                                           f"overshoot {m['zeta_overshoot']}); model's slow mode ζ = {slow['zeta']:.3g} at "
                                           f"{slow['wn_rad_s']:.3g} rad/s"},
            "zeta_model_slow_mode": slow["zeta"],
            "underdamped": bool(m["overshoot"] > 0),
        }
        z = m["zeta_log_decrement"]
        spread = ""
        if key == "fitted":
            values[key]["zeta_uncertainty"] = sens = fitted_zeta_sensitivity(values[key], p)
            spread = f" (±{sens['n_sigma']:g} σ of the fit: {sens['range'][0]:.2f}-{sens['range'][1]:.2f})"
        ax.plot(rec.time_s, xs * 100, color=colors[key], lw=1.3,
                label=f"x_s, MuJoCo rig, {label}: ζ ≈ {z:.2f}{spread}, ω_n ≈ {m['wn_rad_s']:.3g} rad/s")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("displacement [cm]")
    ax.set_title("Fig. 4.5 re-run: road step into the passive rig")
    plotting.legend_below(ax, fontsize=8)
    plotting.save(fig, paths.figure(NAME))
    sens = values["fitted"]["zeta_uncertainty"]
    node = values["fitted"]["zeta_from_response"]
    node["range"] = sens["range"]
    node["note"] += (f"; ±{sens['n_sigma']:g} σ of the Table 4.1 fit (delta method on its parameter covariance): "
                     f"[{sens['range'][0]:.3g}, {sens['range'][1]:.3g}]; " + sens["cutoffs"]["note"])
    series.write_csv(paths.result(NAME, ".csv"), step_curves, digits=6)
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    for key in cases:
        print(key, values[key]["zeta_from_response"])


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
