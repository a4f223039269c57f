"""§5.1.2's synthesis formulas (eq. 5.21-5.30) and γ-iteration, run as printed and as in the literature.

* Eq. 5.21-5.25, the γ-test: on the ε-regularised Appendix B plant (the
  well-posed problem :mod:`qcar.science.synthesis` solves and verifies) the smallest
  admissible γ of the test with the printed H (B_u and B_w swapped), the
  printed J (-B_u B_uᵀ for -B_w B_wᵀ), both, and neither; the standard one is
  set against qcar's verified Riccati synthesis.  The central controller of
  eq. 5.26-5.30 is built from each pair of Riccati solutions at a γ the
  standard test admits, and at a γ below the optimum that the printed test
  admits, and its loop is verified independently.
* The γ-iteration bisection of §5.1.2 for ||G||∞, with step 2's estimate and
  step 5's update as printed and corrected, on a second-order system whose
  norm is known in closed form (and checked by ``qcar.science.norms``).
* Eq. 5.26's D = 0 against the controllers Appendices A-C print.

Writes results/eq_5_21_to_5_30_synthesis_formulas.json.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np

from qcar.science import models, norms, plant, synthesis, thesis

from qcar.repro import paths, results
from qcar.science import printed_formulas as pf

NAME = "eq_5_21_to_5_30_synthesis_formulas"
VARIANTS = {            # (form of H, eq. 5.21; form of J, eq. 5.22)
    "standard": ("standard", "standard"),
    "printed_h": ("printed", "standard"),
    "printed_j": ("standard", "printed"),
    "printed": ("printed", "printed"),
}


def loop_check(P: ct.StateSpace, nf: pf.NormalForm, gamma: float, h_form: str, j_form: str,
               what: str) -> dict:
    """The eq. 5.26 controller from one variant's X, Y at γ, and whether its loop meets γ."""
    t = pf.gamma_test(nf, gamma, h_form=h_form, j_form=j_form)
    if not t.admissible:
        return {"gamma": gamma, "admissible": False, "reason": t.reason,
                "meets_bound": {"value": False, "note": f"γ = {gamma:.6g} not admissible ({t.reason})"}}
    K = pf.central_controller(nf, t)
    ok, value, poles, why = synthesis.verify_controller(P, K, gamma, what=what)
    return {"gamma": gamma, "admissible": True, "stable": bool(norms.is_stable(plant.close_loop(P, K))),
            "closed_loop_norm": value, "max_real_pole": float(np.max(poles.real)),
            "meets_bound": {"value": bool(ok), "note": f"{what}: controller of eq. 5.26-5.30 at γ = {gamma:.6g}: {why}"}}


def gamma_tests(p: dict) -> dict:
    eps = float(p["eps"])
    P = synthesis.regularize(plant.generalized_plant(models.appendix_b()), 1, 1, eps, eps)
    nf = pf.normal_form(P, 1, 1)
    grid = {"gamma_min": p["gamma_min"], "gamma_max": p["gamma_max"], "n_grid": p["n_grid"], "rtol": p["rtol"]}
    out: dict = {"eps": eps, "plant": f"Appendix B, ε-regularised (ε = {eps:g}: z_ε = [z; ε u], y + ε v), u and y scaled to D12ᵀD12 = I, D21D21ᵀ = I"}
    for key, (h, j) in VARIANTS.items():
        out[key] = pf.optimal_gamma(nf, h_form=h, j_form=j, **grid)
    ref = synthesis.hinf_riccati(P, 1, 1)
    g_std = out["standard"]["gamma_opt"]
    out["qcar_verified_gamma"] = {"value": ref.gamma, "note": f"qcar.science.synthesis.hinf_riccati: verified γ (closed loop "
                                  f"stable, norm {ref.achieved_norm:.6g} by two methods)"}
    out["standard_vs_qcar_rel_difference"] = abs(g_std - ref.gamma) / ref.gamma
    g_h, g_p = out["printed_h"]["gamma_opt"], out["printed"]["gamma_opt"]
    g_margin = (1.0 + float(p["margin"])) * g_std
    g_below = math.sqrt(g_p * g_std)      # admitted by the printed test, below the optimum
    out["controllers"] = {key: loop_check(P, nf, g_margin, h, j, f"{key} (H {h}, J {j})")
                          for key, (h, j) in VARIANTS.items()}
    out["printed_below_optimum"] = loop_check(P, nf, g_below, "printed", "printed",
                                              "printed H and J, γ between their γ_opt and the true optimum")
    c = out["controllers"]
    out["standard"]["gamma_opt"] = {
        "value": g_std,
        "note": f"standard H and J: γ_opt = {g_std:.6g} (qcar's verified synthesis: {ref.gamma:.6g}); with eq. 5.21's H as "
                f"printed the test admits γ down to {g_h:.6g}, below this optimum, which no stabilising controller beats; "
                f"at γ = {g_margin:.6g} the eq. 5.26 controller from the printed H gives a loop of norm "
                f"{c['printed_h']['closed_loop_norm']:.4g}, from the standard H and J {c['standard']['closed_loop_norm']:.6g}"}
    for key in ("printed_h", "printed_j", "printed"):
        out[key]["gamma_opt"] = {"value": out[key]["gamma_opt"], "note": f"smallest γ the test with {key} admits"}
    return out


def bisection(p: dict) -> dict:
    zeta, wn = float(p["test_zeta"]), float(p["test_wn_rad_s"])
    if not 0 < zeta < 1 / math.sqrt(2):
        raise ValueError(f"params {NAME}.test_zeta must be in (0, 1/√2) for the closed-form norm, got {zeta!r}")
    G = ct.ss(ct.tf([wn**2], [1.0, 2 * zeta * wn, wn**2]))
    exact = 1.0 / (2 * zeta * math.sqrt(1 - zeta**2))
    w_peak = wn * math.sqrt(1 - 2 * zeta**2)
    ref = norms.hinf_norm(G, what="bisection test system")
    lo, hi = pf.norm_bracket(G)
    eps = float(p["bisection_eps"])
    runs = {}
    for key, est, upd in (("as_printed", True, True), ("estimate_printed", True, False),
                          ("update_printed", False, True), ("corrected", False, False)):
        runs[key] = pf.bisection_section_5_1_2(G, lo, hi, eps, printed_estimate=est, printed_update=upd)
    return {
        "system": f"G(s) = ω_n²/(s² + 2ζω_n s + ω_n²), ζ = {zeta:g}, ω_n = {wn:g} rad/s",
        "test_zeta": zeta, "test_wn_rad_s": wn,
        "analytic_norm": {"value": exact, "note": f"{exact:.7g} = 1/(2ζ sqrt(1 - ζ²)) at ω_n sqrt(1 - 2ζ²) = {w_peak:.5g} rad/s "
                          f"(qcar.science.norms: {ref.value:.7g} at {ref.peak_frequency_rad_s:.5g} rad/s); as printed, from "
                          f"[{lo:.4g}, {hi:.4g}] the bracket collapses onto [{runs['as_printed']['bracket'][0]:.7g}, "
                          f"{runs['as_printed']['bracket'][1]:.7g}] (the initial upper bound) and step 2 reports "
                          f"(γ_u - γ_l)/2 = {runs['as_printed']['estimate']:.3g}; corrected, the iteration gives "
                          f"{runs['corrected']['estimate']:.7g}"},
        "analytic_peak_rad_s": w_peak,
        "qcar_norm": ref.value,
        "initial_bracket": [lo, hi],
        "eps": eps,
        **runs,
        "as_printed_estimate": runs["as_printed"]["estimate"],
    }


def controller_structure() -> dict:
    out = {}
    for key in ("appendix_a", "appendix_b", "appendix_c"):
        D = thesis.matrix(f"{key}.controller.D")
        out[key] = {"D": D, "strictly_proper": bool(np.all(D == 0))}
    dc = float(out["appendix_c"]["D"][0, 0])
    out["appendix_c_strictly_proper"] = {
        "value": out["appendix_c"]["strictly_proper"],
        "note": f"Appendix C prints K.d = {dc:.7g}; eq. 5.26's central controller has D = 0 (so do Appendices A and B, "
                f"strictly proper: {out['appendix_a']['strictly_proper']}, {out['appendix_b']['strictly_proper']})"}
    return out


def main() -> None:
    p = results.params(NAME)
    values = {"gamma_test": gamma_tests(p), "bisection": bisection(p), "controller_structure": controller_structure()}
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    g = values["gamma_test"]
    print({k: g[k]["gamma_opt"]["value"] for k in VARIANTS}, "qcar", g["qcar_verified_gamma"]["value"])
    print({k: (v["meets_bound"]["value"], v.get("closed_loop_norm")) for k, v in g["controllers"].items()})
    print("bisection", {k: values["bisection"][k]["estimate"] for k in ("as_printed", "estimate_printed",
                                                                         "update_printed", "corrected")})


if __name__ == "__main__":
    main()
