"""Figs. 5.22-5.27 and §5.3: the "real system" experiments, on the MuJoCo rig as the stand-in.

The thesis ran the N4S4 controller on the rig with both road profiles and
quotes a closed-loop norm of 0.33 against 0.72 open loop.  Here the rig is the
MuJoCo model with the parameters fitted to Table 4.1 (the thesis's own rig
data; stage fig_4_6_sine_test_rig), sensors on, force limit and stroke stops
on.  Two controllers run on it:

* the published Appendix C controller, taken as if its signals were SI (the
  N4S4 model's units are those of the identification data, not stated);
* an H∞ controller designed here for the fitted rig's own model (road ->
  body acceleration with the accelerometer's direct force term, y = deflection,
  sensor-noise weight ε as params.yaml), by the verified Riccati γ-iteration.

The norm is measured the way one would on the rig: a stepped-sine sweep of
road -> body acceleration (qcar.sim.sweep), open and closed loop, next to the
model's exact norm.  Road-test recordings a lab made on its own rig with
the hardware backend (data/recordings/road_test, qcar.repro.datasource) are scored
with the same metrics and drawn in figures/fig_5_22_to_5_27_rig_recordings.png
(which says so when there are none).  Writes the overview grid
figures/fig_5_22_to_5_27_real_system.png,
results/fig_5_22_to_5_27_real_system.json, and each thesis figure's data
(results/fig_5_<n>_real_system_input<road>_<signal>.json and .csv), from
which the fig_5_4_to_5_27 stage draws one file per figure.
"""

from __future__ import annotations

import numpy as np

from qcar.repro import datasource, plotting, paths, results, roadtests, standin

from qcar.sim import backends, roadtest, sweep
from qcar.sim.controller import DiscreteController

from qcar.science import models, plant, synthesis, verify

NAME = "fig_5_22_to_5_27_real_system"
RECORDINGS_FIGURE = "fig_5_22_to_5_27_rig_recordings"


def main() -> None:
    p = results.params(NAME)
    road_section = results.params("road_test")
    fs = float(road_section["sample_rate_Hz"])
    params = standin.fitted_params()
    cfg = standin.rig_config(params)
    sensors = standin.sensors()
    model = models.physical_model(params)
    P = plant.generalized_plant(model)
    design = synthesis.hinf_riccati(synthesis.regularize(P, 1, 1, p["eps_u"], p["eps_y"]), 1, 1)
    K_ours = design.K
    K_pub = models.appendix_c_controller()
    checks = {"published_appendix_c": verify.verify_loop(P, K_pub, what="App. C K on the fitted rig model"),
              "designed_here": verify.verify_loop(P, K_ours, what="designed K on the fitted rig model")}
    values: dict = {"rig_parameters": vars(params), "design_gamma": design.gamma,
                    "designed_controller": {"A": K_ours.A, "B": K_ours.B, "C": K_ours.C, "D": K_ours.D},
                    "design_achieved_on_regularised_plant": design.achieved_norm,
                    "model_open_loop_norm": verify.open_loop_norm(model)["value"],
                    "loop_checks": {k: {kk: v[kk] for kk in ("stable", "hinf", "max_real_part", "order")}
                                    for k, v in checks.items()}}
    w = np.geomspace(p["sweep_w_min_rad_s"], p["sweep_w_max_rad_s"], p["sweep_n"])
    dt = 1.0 / fs
    controllers = {"open_loop": None, "designed_here": K_ours}
    if checks["published_appendix_c"]["stable"]:
        controllers["published_appendix_c"] = K_pub
    measured = {}
    for key, K in controllers.items():
        backend = backends.MujocoBackend(cfg, sensors=sensors)
        ctrl = None if K is None else DiscreteController.from_continuous(K, dt)
        m = sweep.refined_peak(backend, w, amplitude_m=p["sweep_amplitude_m"], sample_rate_Hz=fs, controller=ctrl,
                               settle_s=p["sweep_settle_s"], seed=p["seed"], n_fine=p["sweep_n_fine"])
        measured[key] = {"measured_norm": m["measured_norm"], "peak_frequency_rad_s": m["peak_frequency_rad_s"],
                         "frequency_rad_s": m["frequency_rad_s"], "gain_abs": np.abs(m["gain"])}
    exact_cl = checks["designed_here"]["hinf"]
    values["sweep"] = measured
    values["open_loop_measured"] = {"value": measured["open_loop"]["measured_norm"],
                                    "note": "MuJoCo rig (fitted parameters), stepped-sine sweep, road -> body acceleration "
                                            f"[m/s² per m]; model norm {values['model_open_loop_norm']:.4g}"}
    values["closed_loop_measured"] = {"value": measured["designed_here"]["measured_norm"],
                                      "note": "same sweep with the controller designed here; its model closed-loop norm "
                                              f"is {exact_cl:.4g}; the published App. C controller on this rig: "
                                              f"{'stable' if checks['published_appendix_c']['stable'] else 'unstable'} "
                                              "(taken as SI)"}
    profiles = roadtest.roads(road_section)
    panels, road_metrics = [], []
    for i, (road, _) in enumerate(profiles):
        runs = {"open_loop": roadtest.run(backends.MujocoBackend(cfg, sensors=sensors), road, fs, None, "open"),
                "published_appendix_c": roadtest.run(backends.MujocoBackend(cfg, sensors=sensors), road, fs, K_pub, "pub"),
                "designed_here": roadtest.run(backends.MujocoBackend(cfg, sensors=sensors), road, fs, K_ours, "ours")}
        road_metrics.append({k: roadtest.metrics(v, fs) for k, v in runs.items()})
        panels.append({"road": i, "curves": [
            ("open loop (MuJoCo rig, fitted)", "black", "-", runs["open_loop"]),
            ("closed loop, App. C K as if SI", "tab:red", "-", runs["published_appendix_c"]),
            ("closed loop, K designed for the fitted rig", "tab:green", "-", runs["designed_here"])]})
    values["roads"] = road_metrics
    t = np.arange(profiles[0][0].size) / fs
    roadtests.plot_group(paths.figure(NAME), "Figs. 5.22-5.27 re-run: the MuJoCo rig (fitted to Table 4.1) as the real system",
                         t, panels, group=NAME)
    roadtests.write_thesis_figures(NAME, "the MuJoCo rig fitted to Table 4.1 as the real system", t, panels)
    recorded = datasource.hardware_recordings(
        "road_test", signals=(models.FORCE, models.DEFLECTION, models.ACCELERATION))
    values["rig_recordings"] = [{"folder": str(folder.relative_to(paths.ROOT)) if folder.is_relative_to(paths.ROOT)
                                 else str(folder), "controller": _controller(rec), "profile": _profile(rec),
                                 "metrics": roadtest.metrics(rec.signals, float(rec.meta["experiment"]["sample_rate_Hz"]))}
                                for folder, rec in recorded]
    plot_recordings(recorded)
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    print({k: v["measured_norm"] for k, v in measured.items()}, "model open", values["model_open_loop_norm"],
          "model closed", exact_cl)


def _controller(rec) -> str:
    """The controller a road test ran with: a catalogue name or the controller file (the CLI stores either)."""
    return str(rec.meta["experiment"]["inputs"].get("controller", "none"))


def _profile(rec):
    return rec.meta.get("settings", {}).get("profile")


def plot_recordings(recorded: list) -> None:
    """The lab's own road tests, one column each (a placeholder figure when there are none)."""
    if not recorded:
        fig, ax = plotting.figure(figsize=(6, 1.6))
        ax.axis("off")
        ax.text(0.5, 0.5, "No rig recordings in data/recordings/road_test:\nFigs. 5.22-5.27 use the MuJoCo stand-in "
                "(fig_5_22_to_5_27_real_system.png)", ha="center", va="center", fontsize=9)
        plotting.save(fig, paths.figure(RECORDINGS_FIGURE))
        return
    n = min(len(rec) for _, rec in recorded)
    # plot_group titles a column "road <road + 1>": the recorded profile where the settings say it
    panels = [{"road": (int(_profile(rec)) - 1) if _profile(rec) in (1, 2) else i,
               "curves": [(f"rig recording {folder.name}: road profile {_profile(rec)}, controller "
                                      f"{_controller(rec)}", "black", "-", {k: v[:n] for k, v in rec.signals.items()})]}
              for i, (folder, rec) in enumerate(recorded)]
    t = recorded[0][1].time_s[:n]
    roadtests.plot_group(paths.figure(RECORDINGS_FIGURE), "Road tests recorded on the lab's rig "
                         "(data/recordings/road_test)", t, panels)


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
