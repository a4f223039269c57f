"""§6.2 future work, done: low-order and multi-objective H∞ controllers against the full-order one.

All on the rig stand-in of the fig_5_22_to_5_27_real_system stage (the MuJoCo
rig with the parameters fitted to Table 4.1).  The multi-objective design
weights comfort, rattle space and effort in one H∞ problem:

    z = [W_k(s) ẍ_s / a_ref;  (x_s - x_u) / stroke;  u / F_max],   w = [x_r; ε v],   y = x_s - x_u + ε v,

with W_k the ISO 2631-1 comfort weighting (qcar.science.iso2631), a_ref, the stroke
and F_max from params.yaml and the rig.  Controllers: the full-order
multi-objective design (Riccati, verified), the best static and first-order
output feedback for the same z (qcar.science.loworder), and the comfort-only design of
the real-system stage.  Each runs both road profiles on the MuJoCo rig with
saturation and stroke stops on; the table gives the ISO 2631-1 weighted RMS
acceleration, RMS and peak deflection and force, and each controller's H∞
norm on the multi-objective z.

§6.2 says a low-order controller keeps "performance sacrifice ... low".  What
is measured here is each design's reduction of the multi-objective H∞ norm
from the open loop, and the share of the full-order design's reduction that
the best low-order design attains.  How much any controller could reduce
that norm is bounded too: a force acting between the two masses cannot change
the body acceleration at the wheel-hop frequency ω₁ = sqrt(k_t/m_u), where
m_s ẍ_s = k_t x_r whatever the force (the invariant point of the quarter car,
Hedrick & Butsuen 1990), so no design gets below |W_k(jω₁)| k_t / (m_s a_ref);
the Riccati bisection's last infeasible γ is a second lower bound on the
optimal level.  Where those bounds leave almost nothing to gain, "small
sacrifice" is true of every design and says nothing.

Writes results/tab_6_2_controller_comparison.json (with each design's controller) and .md.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np

from qcar.sim import backends, roadtest

from qcar.science import iso2631, loworder, models, norms, plant, synthesis

from qcar.repro import paths, results, roadtests, standin

NAME = "tab_6_2_controller_comparison"
RS_STAGE = "fig_5_22_to_5_27_real_system"


def norm_reduction(controllers: dict, params: models.QuarterCarParams, p: dict, Pe: ct.StateSpace,
                   ctrls: dict, *, gamma_lower: float) -> dict:
    """Each design's relative reduction of the multi-objective norm, and bounds on any design's.

    The invariant point is checked, not assumed: every closed loop's comfort
    channel at ω₁ must equal the open loop's there (to 1e-6 relative).
    """
    ol = controllers["open_loop"]["multi_objective_hinf"]
    rel = {k: 1.0 - c["multi_objective_hinf"] / ol for k, c in controllers.items() if k != "open_loop"}
    w1 = math.sqrt(params.k_t / params.m_u)
    wk_gain = float(np.abs(ct.ss(iso2631.wk())(1j * w1)))
    bound = wk_gain * params.k_t / (params.m_s * p["a_ref_m_s2"])
    at_w1 = {}
    for key, K in ctrls.items():
        CL = plant.open_loop(Pe) if K is None else plant.close_loop(Pe, K)
        at_w1[key] = float(np.abs(CL(1j * w1)[0, 0]))   # road -> comfort
    spread = max(abs(v - bound) for v in at_w1.values()) / bound
    if spread > 1e-6:
        raise RuntimeError(f"invariant point check failed: |road -> comfort| at ω₁ differs by {spread:.3g} "
                           f"between the loops ({at_w1}) and k_t |W_k| / (m_s a_ref) = {bound:.6g}")
    full, low = rel["multi_objective_full_order"], max(rel["static"], rel["first_order"])
    return {
        "open_loop": ol, "relative": rel,
        "low_order_share_of_full_order": low / full if full > 0 else math.nan,
        "invariant_point": {"w_rad_s": w1, "wk_gain": wk_gain, "bound": bound, "closed_loops_at_w1": at_w1,
                            "max_relative_spread": spread},
        "riccati_gamma_lower": gamma_lower,
        "achievable_reduction_bound": 1.0 - bound / ol,
        "riccati_reduction_bound": 1.0 - gamma_lower / ol,
        "note": (f"On this plant no controller can lower the norm by more than {1.0 - bound / ol:.3%}: it is pinned at "
                 f"the wheel-hop invariant point (ω₁ = sqrt(k_t/m_u) = {w1:.4g} rad/s), where the open loop already "
                 "peaks. So every design, low order or full, is within that margin of the open loop, and the "
                 "comparison cannot say whether a low-order controller costs performance where a controller has "
                 "performance to gain; it says only that the static and first-order designs reach the same "
                 "pinned level as the full-order one."),
    }


def main() -> None:
    p = results.params(NAME)
    road_section = results.params("road_test")
    fs = float(road_section["sample_rate_Hz"])
    params = standin.fitted_params()
    cfg = standin.rig_config(params)
    sensors = standin.sensors()
    G = models.physical_model(params)
    P = plant.multi_objective_plant(G, p["a_ref_m_s2"], cfg.stroke_m, cfg.force_limit_N)
    Pe = synthesis.regularize(P, 1, 1, p["eps_u"], p["eps_y"])
    full = synthesis.hinf_riccati(Pe, 1, 1)
    static = loworder.static_gain(Pe)
    first = loworder.first_order(Pe)
    # the comfort-only design of the real-system stage, as that stage verified and saved it
    comfort_only = roadtests.saved_controller(RS_STAGE, "designed_controller", "K_comfort_only")
    ctrls = {"open_loop": None, "multi_objective_full_order": full.K, "static": static.K, "first_order": first.K,
             "comfort_only_full_order": comfort_only}
    rows, values = [], {"weights": {"a_ref_m_s2": p["a_ref_m_s2"], "stroke_m": cfg.stroke_m,
                                    "force_limit_N": cfg.force_limit_N, "eps_u": p["eps_u"], "eps_y": p["eps_y"],
                                    "wk_source": iso2631.SOURCE}, "controllers": {}}
    profiles = roadtest.roads(road_section)
    for key, K in ctrls.items():
        if K is None:
            hinf = verify_norm = norms.hinf_norm(plant.open_loop(Pe)).value
            order = 0
        else:
            ok, verify_norm, _, why = synthesis.verify_controller(Pe, K, math.inf, what=key)
            hinf, order = verify_norm, int(K.nstates)
        per_road = []
        for road, _ in profiles:
            sig = roadtest.run(backends.MujocoBackend(cfg, sensors=sensors), road, fs, K, key)
            m = roadtest.metrics(sig, fs)
            if "aborted" not in sig:
                m["iso2631_weighted_rms_m_s2"] = iso2631.weighted_rms(sig[models.ACCELERATION], fs)
            per_road.append(m)
        values["controllers"][key] = {"order": order, "multi_objective_hinf": hinf, "roads": per_road}
        if K is not None:   # saved, verified, for the stages that analyse the designs further (robustness)
            values["controllers"][key]["controller"] = {"A": K.A, "B": K.B, "C": K.C, "D": K.D}
        r0 = per_road[0]
        rows.append([key, order, hinf, r0.get("iso2631_weighted_rms_m_s2", math.nan), r0.get("deflection_rms_m", math.nan),
                     r0.get("deflection_peak_m", math.nan), r0.get("force_rms_N", math.nan), r0.get("force_peak_N", math.nan)])
        print(key, order, hinf, r0.get("iso2631_weighted_rms_m_s2"))
    ol = values["controllers"]["open_loop"]["roads"]
    mo = values["controllers"]["multi_objective_full_order"]["roads"]
    values["multi_objective_improves_comfort"] = bool(all(m["iso2631_weighted_rms_m_s2"] < o["iso2631_weighted_rms_m_s2"]
                                                         for m, o in zip(mo, ol)))
    values["norm_reduction"] = reduction = norm_reduction(values["controllers"], params, p, Pe, ctrls,
                                                          gamma_lower=full.info["gamma_lower"])
    keep = 1.0 - p["low_order_sacrifice_rel"]
    values["low_order_sacrifice"] = {
        "value": bool(reduction["low_order_share_of_full_order"] >= keep),
        "note": f"norm reduction from the open loop {reduction['open_loop']:.6g}: full order "
                f"{reduction['relative']['multi_objective_full_order']:.3%}, static "
                f"{reduction['relative']['static']:.3%}, first order {reduction['relative']['first_order']:.3%}; "
                f"the best low-order design attains {reduction['low_order_share_of_full_order']:.1%} of the "
                f"full-order reduction (claim: at least {keep:.0%}). " + reduction["note"]}
    values["comparison_power"] = {
        "achievable_reduction": {
            "value": reduction["achievable_reduction_bound"],
            "note": f"no controller acting between the masses can lower this norm by more than "
                    f"{reduction['achievable_reduction_bound']:.3%} (invariant point at ω₁ = "
                    f"{reduction['invariant_point']['w_rad_s']:.4g} rad/s, |z_comfort| = "
                    f"{reduction['invariant_point']['bound']:.6g}); the Riccati bound on the optimal level allows "
                    f"{reduction['riccati_reduction_bound']:.3%}"},
        "meaningful_reduction": {"value": [p["meaningful_reduction_rel"], 1.0],
                                 "note": f"a comparison of sacrifices needs a design that lowers the norm by at least "
                                         f"{p['meaningful_reduction_rel']:.0%} (params.yaml)"},
    }
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    md = ("# §6.2 future work: low-order and multi-objective controllers\n\nGenerated by "
          "`analysis/tab_6_2_controller_comparison.py`.  MuJoCo rig fitted to Table 4.1, road profile 1, saturation "
          "and stroke stops on.  H∞ norm: of the weighted multi-objective closed loop (comfort W_k / a_ref, rattle / "
          "stroke, effort / F_max, ε-regularised).\n\n"
          + results.markdown_table(["controller", "order", "H∞ (multi-objective z)", "ISO 2631 weighted RMS acc [m/s²]",
                                    "RMS deflection [m]", "peak deflection [m]", "RMS force [N]", "peak force [N]"], rows)
          + "\n")
    results.write_text(paths.result(NAME, ".md"), md)


if __name__ == "__main__":
    main()
