"""Which N4SID to use: the `nfoursid` package against the project's own, on a system with known truth.

The truth is the rig's own linear model (parameters fitted to Table 4.1),
simulated exactly (zero-order hold, qcar.sim.backends.LinearBackend) under the
§4.4 two-input sine-sum experiment, noise-free and with the rig's sensor
noise and quantisation, decimated as the model-comparison stage does.  Both
implementations get the same records, horizon and order; nfoursid is run on
the raw signals (as its documentation shows) and on unit-variance signals (the
normalisation the project's implementation does inside), so that the
comparison is of the algorithms.  Scored on the recovered continuous poles,
the peak error over the excited band against the sampled truth (and the H∞
norm of the continuous error system) and the fit % on a separate validation
record.

nfoursid forms the state sequence through a full SVD of an (i·l)×(N−i+1)
matrix, whose right factor alone takes 8 (N−i+1)² bytes: the record length
here is kept short enough for it (``n4sid_implementation_choice.duration_s``),
and that memory is reported from the formula, not measured (measurements vary
between runs; benchmarks/ident.py measures time and peak memory).

Writes results/n4sid_implementation_choice.json and .md.
"""

from __future__ import annotations

import warnings

import control as ct
import numpy as np

from qcar.sim import backends, catalog, runner
from qcar.sim.sensors import SensorModel

from qcar.science import ident, models, norms

from qcar.repro import paths, results, standin

NAME = "n4sid_implementation_choice"
INPUTS = [models.ROAD, models.FORCE]
OUTPUTS = [models.ACCELERATION, models.DEFLECTION]


def record(p: dict, truth: models.QuarterCarParams, sensors: SensorModel | None, seed: int):
    exp = catalog.sine_sum_from(p, seed)
    backend = backends.LinearBackend.from_params(truth, force_limit_N=np.inf, sensors=sensors)
    rec = runner.run_many([exp], backend)[0]
    u = np.column_stack([rec.signals[s] for s in INPUTS])
    y = np.column_stack([rec.signals[s] for s in OUTPUTS])
    return ident.decimate(u, p["decimate"]), ident.decimate(y, p["decimate"])


def score(model: ident.IdentifiedModel, truth_ss: ct.StateSpace, u_va: np.ndarray, y_va: np.ndarray,
          p: dict) -> dict:
    if np.max(np.abs(np.linalg.eigvals(model.A))) >= 1.0:
        return {"stable": False, "max_relative_pole_error": None, "error_system_hinf_relative": None,
                "sampled_band_error_relative": None, "validation_fit_percent": None}
    # A discrete pole on the negative real axis has no real continuous equivalent of the same
    # order: the error system then uses MATLAB d2c's order-increasing one, and the pole error
    # compares such a pole as a mode at the Nyquist frequency (the result says so).
    try:
        Gc, negative_real = model.continuous(), False
    except ident.IdentificationError:
        Gc, negative_real = model.continuous(negative_real="augment"), True
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ident.IdentificationWarning)
        pole_err, _ = ident.pole_error(model, truth_ss)
    err = norms.hinf_norm(truth_ss - ct.ss(Gc.A, Gc.B, Gc.C, Gc.D), what="error system").value
    ref = norms.hinf_norm(truth_ss, what="truth").value
    sysd = model.ss()
    yhat = ident.simulate(sysd, u_va, ident.initial_state(sysd, u_va, y_va))
    band = ident.sampled_band_error(model, truth_ss, 1.0 / p["sample_rate_Hz"],
                                    np.geomspace(*p["band_rad_s"], p["error_band_points"]))
    return {"stable": True, "negative_real_discrete_poles": negative_real,
            "max_relative_pole_error": pole_err, "error_system_hinf_relative": err / ref,
            "sampled_band_error_relative": band["relative"], "validation_fit_percent": ident.fit_percent(y_va, yhat)}


def main() -> None:
    p = results.params(NAME)
    truth = standin.fitted_params()
    G = models.physical_model(truth)
    truth_ss = ct.ss(G.A, G.B, G.C, G.D)
    dt = p["decimate"] / p["sample_rate_Hz"]
    cases = {"noise_free": None, "rig_sensors": standin.sensors()}
    values: dict = {"truth_parameters": vars(truth), "sample_time_s": dt, "horizon": p["horizon"], "order": p["order"]}
    rows = []
    for case, sensors in cases.items():
        u_id, y_id = record(p, truth, sensors, p["seed_identification"])
        u_va, y_va = record(p, truth, sensors, p["seed_validation"])
        j = u_id.shape[0] - p["horizon"] + 1
        fits = {
            "qcar_n4sid": ident.n4sid(u_id, y_id, order=p["order"], horizon=p["horizon"], dt=dt, n_tones=p["n_sines"]),
            "nfoursid_raw": ident.nfoursid_model(u_id, y_id, horizon=p["horizon"], order=p["order"], dt=dt, normalise=False),
            "nfoursid_normalised": ident.nfoursid_model(u_id, y_id, horizon=p["horizon"], order=p["order"], dt=dt, normalise=True),
        }
        values[case] = {"n_samples": int(u_id.shape[0]),
                        "nfoursid_svd_right_factor_bytes": 8 * j * j,
                        "qcar_lq_bytes": 8 * (2 * p["horizon"] * 4) ** 2}
        for key, mod in fits.items():
            sc = score(mod, truth_ss, u_va, y_va, p)
            values[case][key] = sc
            fmt = (lambda v: "unstable" if v is None else f"{v:.3g}")
            fit = sc["validation_fit_percent"]
            rows.append([case, key, fmt(sc["max_relative_pole_error"]), fmt(sc["sampled_band_error_relative"]),
                         fmt(sc["error_system_hinf_relative"]),
                         "–" if fit is None else f"{fit[0]:.2f} / {fit[1]:.2f}"])
    best = {c: min((k for k in ("qcar_n4sid", "nfoursid_raw", "nfoursid_normalised") if values[c][k]["stable"]),
                   key=lambda k: values[c][k]["sampled_band_error_relative"]) for c in cases}
    values["best_by_error_system"] = best
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    mb = values["rig_sensors"]["nfoursid_svd_right_factor_bytes"] / 2**20
    full = results.params("identification")
    n_full = int(full["duration_s"] * full["sample_rate_Hz"] / full["decimate"])
    md = ("# N4SID: nfoursid against the project's implementation\n\nGenerated by "
          "`analysis/n4sid_implementation_choice.py`. Truth: the rig's linear model (Table 4.1 fit), exact "
          f"zero-order-hold simulation of the §4.4 sine sum, {p['duration_s']:g} s decimated to {1 / dt:g} Hz; "
          f"horizon {p['horizon']}, order {p['order']}; scored on a separate validation record.\n\n"
          + results.markdown_table(["data", "implementation", "max rel. pole error",
                                    "sampled error over the band / peak", "‖G − Ĝ_c‖∞ / ‖G‖∞ (ZOH at 500 Hz assumed)",
                                    "validation fit % (acc. / defl.)"], rows)
          + "\n\nThe sampled error compares each discrete model with the truth's 1 kHz zero-order-hold response "
          f"over the excited band {p['band_rad_s']} rad/s (qcar.science.ident.sampled_band_error); the continuous error "
          "system also carries the mismatch of assuming a hold at the decimated rate. "
          f"Best by the sampled error: {best}. nfoursid's full SVD holds a {mb:.0f} MiB right factor for this "
          f"record alone and grows with the square of its length (the model-comparison stage's 120 s record "
          f"would need {8 * (n_full - full['horizon'] + 1) ** 2 / 2**30:.0f} GiB); the project's LQ form needs "
          "memory linear in the record length. nfoursid recovers a 6-state system exactly from white-noise input "
          "(tests/test_ident.py), so the wrapper is right; on the sine sum its pseudo-inverse of the nearly singular "
          "past-data block (smooth, lagged inputs) ruins the state estimate, the pitfall the project's PO-MOESP "
          "form avoids. The pipeline therefore uses `qcar.science.ident.n4sid`.\n")
    results.write_text(paths.result(NAME, ".md"), md)
    print(md)


if __name__ == "__main__":
    main()
