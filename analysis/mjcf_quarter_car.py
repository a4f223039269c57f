"""The MJCF rig: generate mjcf/*.xml from params.yaml and check it against the §4.2 model.

1. Writes mjcf/quarter_car.xml (exact mocap road), mjcf/quarter_car_servo_road.xml
   (lower motor as position servo), their scene.xml files and mjcf/README.md.
2. Linearization: (A, B, C, D) of the MJCF by central differences of
   mj_forward, against qcar.science.models.physical_model with the same parameters;
   the mismatch of each matrix is max|ΔM| / max|M|.
3. Time domain: a two-input sine-sum run on the MuJoCo rig against the exact
   zero-order-hold discretisation.  RK4 with the inputs held over a step has
   a local error of about (ρ h)^5 / 5! of the state (ρ = spectral radius of A),
   so after N steps the tolerance is N (ρ h)^5 / 5! plus N machine epsilons,
   times 10 for the constants the estimate leaves out.
4. The servo road's tracking of a sine sum (how far a hardware-like road is
   from the exact one).

Writes mjcf/*.xml and results/mjcf_quarter_car.json.
"""

from __future__ import annotations

import math

import numpy as np

from qcar.sim import backends, catalog, experiment, rig, runner

from qcar.science import models

from qcar.repro import mjcfdoc, paths, results

NAME = "mjcf_quarter_car"
MJCF_DIR = paths.ROOT / "mjcf"


def main() -> None:
    p = results.params(NAME)
    cfg = rig.RigConfig.from_params(results.params("rig"))
    files = rig.write_files(cfg, MJCF_DIR)
    files["README.md"] = mjcfdoc.write_readme(cfg, MJCF_DIR)

    lin = rig.linearize(cfg, step=p["linearization_step"])
    ref = models.physical_model(cfg.params)
    mismatch = {m: rig.relative_mismatch(np.asarray(getattr(lin, m)), np.asarray(getattr(ref, m))) for m in "ABCD"}
    worst = max(mismatch.values())

    exp = catalog.sine_sum(duration_s=p["check_duration_s"], sample_rate_Hz=p["check_sample_rate_Hz"],
                           seed=p["check_seed"], n_sines=p["check_n_sines"], band_rad_s=tuple(p["check_band_rad_s"]),
                           road_peak_m=p["check_road_peak_m"], force_peak_N=p["check_force_peak_N"])
    lin_backend = backends.LinearBackend.from_params(cfg.params, force_limit_N=cfg.force_limit_N)
    mj_backend = backends.MujocoBackend(cfg)
    a = runner.run(exp, lin_backend)
    b = runner.run(exp, mj_backend)
    errors = {}
    for s in (models.DEFLECTION, models.ACCELERATION, models.BODY_DISPLACEMENT, models.UNSPRUNG_DISPLACEMENT):
        scale = float(np.max(np.abs(a.signals[s])))
        errors[s] = float(np.max(np.abs(a.signals[s] - b.signals[s]))) / scale
    rho = float(np.max(np.abs(np.linalg.eigvals(np.asarray(ref.A)))))
    h, n = cfg.timestep_s, exp.n_samples
    tol = 10.0 * (n * (rho * h) ** 5 / math.factorial(5) + n * np.finfo(float).eps)
    time_err = max(errors.values())

    servo = backends.MujocoBackend(cfg.with_road("servo"))
    road_only = experiment.Experiment("servo_tracking", exp.sample_rate_Hz, road_m=exp.road_m, seed=exp.seed)
    c = runner.run(road_only, servo)
    track = c.signals[models.ROAD] - road_only.road_m
    d = runner.run(road_only, mj_backend)

    m = mj_backend.rig.model
    values = {
        "files": sorted(f.name for f in files.values()),
        "model": {"nq": int(m.nq), "nv": int(m.nv), "nu": int(m.nu), "ntendon": int(m.ntendon),
                  "nsensor": int(m.nsensor), "timestep_s": cfg.timestep_s, "integrator": cfg.integrator,
                  "force_limit_N": cfg.force_limit_N, "stroke_m": cfg.stroke_m},
        "linearization": {
            "mismatch": mismatch,
            "max_mismatch": {"value": worst, "note": "max over A, B, C, D of max|ΔM|/max|M|, MJCF (central "
                             f"differences of mj_forward, step {p['linearization_step']}) vs qcar.science.models.physical_model"},
            "expected_mismatch": 0.0,
            "A": lin.A, "B": lin.B, "C": lin.C, "D": lin.D,
        },
        "time_domain": {
            "relative_error": errors,
            "max_relative_error": {"value": time_err, "note": f"{n} samples of a 2-input sine sum, MuJoCo RK4 vs exact "
                                   f"ZOH; bound from the dynamics {tol:.3g} (spectral radius {rho:.4g} rad/s)"},
            "tolerance_from_dynamics": tol,
            "within_tolerance": bool(time_err <= tol),
            "expected_error": 0.0,
        },
        "servo_road": {
            "tracking_error_peak_m": float(np.max(np.abs(track))),
            "tracking_error_rms_m": float(np.sqrt(np.mean(track**2))),
            "road_peak_m": float(np.max(np.abs(road_only.road_m))),
            "body_displacement_difference_peak_m": float(np.max(np.abs(c.signals[models.BODY_DISPLACEMENT]
                                                                        - d.signals[models.BODY_DISPLACEMENT]))),
        },
    }
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    print(f"linearization mismatch {mismatch}; time-domain error {time_err:.3g} (tolerance {tol:.3g}); "
          f"servo tracking peak {values['servo_road']['tracking_error_peak_m']:.3g} m")


if __name__ == "__main__":
    main()
