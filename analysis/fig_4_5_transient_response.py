"""Fig. 4.5: the road-step response of the passive rig, on the MuJoCo rig (§4.3.1).

The thesis applied "a shortened unit step" as road input to the passive rig
and read the response x_s as underdamped, "damping ratio between 0 and 1,
much closer to 1".  Here the step (height and timing from params.yaml) runs on
the MuJoCo rig, with the sensor model, for the §4.3.2 tuned parameters and
for the parameters fitted to Table 4.1 (from the fig_4_6_sine_test_rig
stage); ζ and ω_n are read off the recorded x_s (overshoot and logarithmic
decrement, qcar.transient) and compared with the model's modes.

Writes figures/fig_4_5_transient_response.png and
results/fig_4_5_transient_response.json.
"""

from __future__ import annotations


from qcar import catalog, experiment, models, paths, plotting, results, standin, transient

NAME = "fig_4_5_transient_response"


def main() -> None:
    p = results.params(NAME)
    sensors = standin.sensors()
    cases = {"tuned": ("§4.3.2 tuned parameters", models.QuarterCarParams.tuned()),
             "fitted": ("fitted to Table 4.1", standin.fitted_params())}
    exp = catalog.step(amplitude_m=p["amplitude_m"], start_s=p["start_s"], duration_s=p["duration_s"],
                       sample_rate_Hz=p["sample_rate_Hz"], seed=p["seed"], rise_s=p["rise_s"])
    fig, ax = plotting.figure(figsize=(8, 4.2))
    ax.plot(exp.time_s, exp.road_m * 100, color="0.5", lw=1, ls="--", label="road step x_r")
    colors = {"tuned": plotting.COLORS["tuned"], "fitted": plotting.COLORS["variant"]}
    values: dict = {"step": exp.describe()["inputs"]}
    for key, (label, params) in cases.items():
        cfg = standin.rig_config(params)
        rec = experiment.run(exp, experiment.MujocoBackend(cfg, sensors=sensors))
        xs = rec.signals[models.BODY_DISPLACEMENT]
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
        ax.plot(rec.time_s, xs * 100, color=colors[key], lw=1.3,
                label=f"x_s, MuJoCo rig, {label}: ζ ≈ {z:.2f}, ω_n ≈ {m['wn_rad_s']:.3g} rad/s")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("displacement [cm]")
    ax.set_title("Fig. 4.5 re-run: road step into the passive rig")
    ax.legend(loc="lower right")
    plotting.save(fig, paths.figure(NAME))
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    for key in cases:
        print(key, values[key]["zeta_from_response"])


if __name__ == "__main__":
    main()
