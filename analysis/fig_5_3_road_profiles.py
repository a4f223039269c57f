"""Fig. 5.3: the two road profiles of §5.2, and an ISO 8608 road beyond the thesis.

§5.2: "randomized sine-sum of twenty sine-waves ... adjusted as such for the
road displacement to be around 4-5 centimeters".  The frequencies, phases and
amplitudes are drawn from fixed seeds (params.yaml) and the sum is scaled to
the peak displacement in params.yaml.  The ISO 8608 road (class and speed in
params.yaml) is synthesised by harmonic superposition (qcar.sim.signals.iso_8608).

Writes figures/fig_5_3_road_profiles.png and results/fig_5_3_road_profiles.json.
"""

from __future__ import annotations

import numpy as np

from qcar.sim import catalog, signals

from qcar.repro import paths, plotting, results

NAME = "fig_5_3_road_profiles"
SECTION = "road_test"


def main() -> None:
    p = results.params(SECTION)
    profiles = catalog.road_profiles_from(p)
    t = signals.time_vector(p["duration_s"], p["sample_rate_Hz"])
    iso = p["iso_8608"]
    x_iso, iso_info = signals.iso_8608(t, road_class=iso["road_class"], speed_m_s=iso["speed_m_s"], seed=iso["seed"],
                                       n_waves=iso["n_waves"])
    fig, axes = plotting.figure(nrows=2, ncols=1, figsize=(9, 6.4), sharex=True, layout="constrained")
    values: dict = {"profiles": []}
    # the first profile wide and behind, the second thin and in front, so both show where they cross
    looks = (("c", 2.0, 2), ("m", 0.7, 3))
    for (x, info), (color, lw, z), label in zip(profiles, looks, ("first input (cyan, wide)",
                                                                  "second input (magenta, thin)")):
        axes[0].plot(t, x * 100, color=color, lw=lw, zorder=z, label=label)
        values["profiles"].append({"seed": info["seed"], "peak_m": float(np.max(np.abs(x))),
                                   "rms_m": float(np.sqrt(np.mean(x**2))), "frequency_rad_s": info["frequency_rad_s"],
                                   "amplitude_m": info["amplitude_m"], "phase_rad": info["phase_rad"]})
    peaks = [v["peak_m"] for v in values["profiles"]]
    values["peak_m_smallest"] = {"value": min(peaks), "note": f"peaks {peaks} m; each sum is scaled to {p['peak_m']} m "
                                 "by construction, so this checks the generator, not a measurement"}
    values["iso_8608"] = dict(iso_info, rms_m=float(np.sqrt(np.mean(x_iso**2))), peak_m=float(np.max(np.abs(x_iso))))
    axes[0].set_ylabel("road x_r [cm]")
    axes[0].set_title("Fig. 5.3: road profiles, random 20-sine sums (§5.2)")
    plotting.legend_right(axes[0], fontsize=8)
    axes[1].plot(t, x_iso * 100, color="0.3", lw=1,
                 label=f"ISO 8608 class {iso['road_class']}\nat {iso['speed_m_s']:g} m/s\n(beyond the thesis)")
    axes[1].set_ylabel("road x_r [cm]")
    axes[1].set_xlabel("time [s]")
    plotting.legend_right(axes[1], fontsize=8)
    plotting.save(fig, paths.figure(NAME))
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    print("peaks [m]:", peaks, "ISO rms [m]:", values["iso_8608"]["rms_m"])


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
