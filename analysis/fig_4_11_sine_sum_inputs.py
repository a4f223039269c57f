"""Fig. 4.11 "Sine sum input scheme": the §4.4 identification inputs on both motors.

"The inputs are chosen as sums of sine signals and are applied by each of the
two motors": the road displacement (lower motor) and the force (upper motor)
of the identification record that stage fig_4_3_to_4_15_model_comparison runs
(qcar.sim.catalog.sine_sum_from with params.yaml's ``identification`` settings
and their identification seed): a time window of each, and its tones (frequency and
amplitude, from the experiment's own record of them).

Writes figures/fig_4_11_sine_sum_inputs.png and results/fig_4_11_sine_sum_inputs.json.
"""

from __future__ import annotations

import numpy as np

from qcar.sim import catalog

from qcar.repro import paths, plotting, results

NAME = "fig_4_11_sine_sum_inputs"
SOURCE = "identification"


def main() -> None:
    p = results.params(NAME)
    s = results.params(SOURCE)
    exp = catalog.sine_sum_from(s, s["seed_identification"])
    t = np.arange(exp.n_samples) / exp.sample_rate_Hz
    road, force = np.asarray(exp.road_m), np.asarray(exp.force_N)
    tones = {"road": (np.array(exp.meta["road"]["frequency_rad_s"]), np.array(exp.meta["road"]["amplitude_m"])),
             "force": (np.array(exp.meta["force"]["frequency_rad_s"]),
                       np.array(exp.meta["force"]["amplitude"]) * exp.meta["force"]["scale_N"])}
    win = t < float(p["plot_span_s"])
    fig, axes = plotting.figure(nrows=2, ncols=2, figsize=(12, 6), gridspec_kw={"width_ratios": [2.2, 1]},
                                constrained_layout=True)
    rows = (("road", road * 1e3, "road x_r [mm]\n(lower motor)", plotting.COLORS["tuned"], 1e3),
            ("force", force, "force F [N]\n(upper motor)", plotting.COLORS["n4s4"], 1.0))
    for (key, x, label, color, scale), (ax_t, ax_f) in zip(rows, axes):
        ax_t.plot(t[win], x[win], color=color, lw=0.9)
        ax_t.set(xlabel="time [s]", ylabel=label, xlim=(0, p["plot_span_s"]))
        w, a = tones[key]
        ax_f.vlines(w, 0, a * scale, color=color, lw=1.4)
        ax_f.set(xlabel="tone frequency [rad/s]", ylabel="amplitude [" + label.split("[")[1].split("]")[0] + "]",
                 xlim=(0, s["band_rad_s"][1] * 1.05), ylim=(0, None))
    fig.suptitle(f"Fig. 4.11 regenerated: {s['n_sines']}-tone sine sums on both motors, "
                 f"tones in {s['band_rad_s'][0]:g}-{s['band_rad_s'][1]:g} rad/s")
    axes[0, 0].set_title(f"first {p['plot_span_s']:g} s of the {s['duration_s']:g} s identification record", fontsize=9)
    axes[0, 1].set_title("tones (random frequency, phase and amplitude)", fontsize=9)
    values = {
        "experiment": exp.name, "seed": int(s["seed_identification"]), "duration_s": float(s["duration_s"]),
        "sample_rate_Hz": float(exp.sample_rate_Hz), "n_sines": int(s["n_sines"]), "band_rad_s": s["band_rad_s"],
        "road": {"peak_m": float(np.max(np.abs(road))), "rms_m": float(np.sqrt(np.mean(road**2))),
                 "frequency_rad_s": tones["road"][0], "amplitude_m": tones["road"][1]},
        "force": {"peak_N": float(np.max(np.abs(force))), "rms_N": float(np.sqrt(np.mean(force**2))),
                  "frequency_rad_s": tones["force"][0], "amplitude_N": tones["force"][1]},
        "figure": str(plotting.save(fig, paths.figure(NAME)).relative_to(paths.ROOT)),
    }
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    print(f"road peak {values['road']['peak_m']:.4g} m, force peak {values['force']['peak_N']:.4g} N")


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
