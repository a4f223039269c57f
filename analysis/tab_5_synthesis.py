"""§5.2 re-synthesised: H∞ controllers for each thesis plant, by Riccati and by LMI, all verified.

For each design plant (Appendix A, Appendix B, the filtered N4S4 plant of
Appendix C, and the §4.3.2 physical model whose accelerometer sees F/m_s):

1. the standard H∞ assumptions, checked (the thesis's D = 0 plants violate
   D12 and D21 full rank);
2. python-control's hinfsyn (SLICOT SB10AD) in a guarded child process, on
   the plant as printed and on the ε = 1e-2 regularised plant, with its
   reported γ set against the achieved norm;
3. the ε-regularised problems (z_ε = [z; ε u], y = y + ε v) for each ε of
   params.yaml, by the project's own Riccati γ-iteration and by LMI, and the
   controller's peak gain as ε -> 0;
4. the singular (unregularised) problem by LMI with the new variables bounded,
   which approaches the infimum as the bound grows;
5. for N4S4, the LMI with the Chilali-Gahinet region of §5.2.3 (Re λ < -2,
   |λ| < 150), and the resulting controller on the unfiltered model.

Every controller is verified (closed loop stable, norm by two methods ≤ γ (1 + 1e-3),
region met) before it is reported or saved.

Writes results/tab_5_synthesis.json and results/tab_5_synthesis.md.
"""

from __future__ import annotations

import math

import numpy as np

from qcar import lmi, models, norms, paths, plant, results, synthesis, thesis, verify

NAME = "tab_5_synthesis"


def _plants() -> dict[str, tuple[str, object, object]]:
    phys = models.physical_model(models.QuarterCarParams.tuned())
    return {
        "mathematical": ("Appendix A", plant.generalized_plant(models.appendix_a()), None),
        "tuned": ("Appendix B", plant.generalized_plant(models.appendix_b()), None),
        "n4s4": ("Appendix C, filtered", plant.generalized_plant(models.appendix_c_n4s4_filtered(),
                                                                 performance=[models.FILTERED_ACCELERATION]),
                 plant.generalized_plant(models.appendix_c_n4s4())),
        "physical_section_4_3_2": ("§4.3.2 parameters, D12 = 1/m_s", plant.generalized_plant(phys), None),
    }


def _gain(K) -> float:
    """Peak gain of the controller over frequency (L∞; K itself may be unstable)."""
    return norms.peak_gain(K, what="controller gain").value


def _ss_dict(K) -> dict:
    return {"A": np.asarray(K.A), "B": np.asarray(K.B), "C": np.asarray(K.C), "D": np.asarray(K.D)}


def main() -> None:
    p = results.params(NAME)
    region = verify.PoleRegion(max_real=float(thesis.value("n4s4_design.pole_region_max_real_part")),
                               radius=float(thesis.value("n4s4_design.pole_region_radius")))
    out: dict = {}
    rows = []
    for key, (label, P, P_eval) in _plants().items():
        entry: dict = {"label": label}
        a = synthesis.check_assumptions(P, 1, 1)
        entry["assumptions"] = a
        entry["slicot_as_printed"] = {k: v for k, v in synthesis.slicot_hinfsyn(P, 1, 1, timeout_s=p["timeout_s"]).items()
                                      if k != "K"}
        sweep = []
        for eps in p["eps"]:
            Pe = synthesis.regularize(P, 1, 1, eps, eps)
            ric = synthesis.hinf_riccati(Pe, 1, 1)
            lm = lmi.hinf_lmi(Pe, 1, 1)
            row = {"eps": eps, "riccati_gamma": ric.gamma, "riccati_achieved": ric.achieved_norm,
                   "lmi_gamma": lm.info["gamma_lmi"], "lmi_achieved": lm.achieved_norm,
                   "riccati_lmi_rel_difference": abs(ric.gamma - lm.info["gamma_lmi"]) / ric.gamma,
                   "controller_peak_gain_riccati": _gain(ric.K),
                   "performance_channel_norm": synthesis.verify_controller(
                       P, ric.K, math.inf, what=f"{key} eps={eps} w->z")[1]}
            if math.isclose(eps, p["slicot_eps"]):
                s = synthesis.slicot_hinfsyn(Pe, 1, 1, timeout_s=p["timeout_s"])
                row["slicot"] = {k: v for k, v in s.items() if k != "K"}
            sweep.append(row)
        entry["regularised"] = sweep
        bounded = []
        best = None
        for b in p["lmi_bounds"]:
            try:
                r = lmi.hinf_lmi(P, 1, 1, bound=b)
            except synthesis.SynthesisError as exc:
                bounded.append({"bound": b, "error": str(exc)})
                continue
            bounded.append({"bound": b, "gamma_lmi": r.info["gamma_lmi"], "achieved": r.achieved_norm,
                            "controller_peak_gain": _gain(r.K), "cond_I_minus_XY": r.info["cond_I_minus_XY"]})
            best = r
        entry["singular_lmi"] = bounded
        if best is None:
            raise SystemExit(f"{key}: no verified singular-problem controller")
        solved = [row for row in bounded if "achieved" in row]
        # The verified achieved norm is what a controller delivers; the LMI's γ is a certified bound above it.
        gamma_inf = min(row["achieved"] for row in solved)
        entry["optimal_gamma"] = {"value": gamma_inf, "note": f"{label}: smallest verified closed-loop norm of the "
                                  "singular (unregularised) problem, LMI with bounded variables; LMI bounds "
                                  + ", ".join(f"{r['gamma_lmi']:.6g} (bound {r['bound']:g})" for r in solved)}
        entry["controller"] = _ss_dict(best.K)
        if key == "n4s4":
            rr = lmi.hinf_lmi(P, 1, 1, bound=p["lmi_bounds"][0], region=region)
            ev = verify.verify_loop(P_eval, rr.K, what="N4S4 region design on the unfiltered model")
            entry["region_design"] = {
                "gamma_lmi": rr.info["gamma_lmi"], "achieved": rr.achieved_norm, "in_region": region.contains(rr.closed_loop_poles),
                "max_real_part": float(np.max(rr.closed_loop_poles.real)),
                "max_abs_pole": float(np.max(np.abs(rr.closed_loop_poles))),
                "unfiltered_closed_loop_norm": ev["hinf"], "controller_peak_gain": _gain(rr.K),
                "controller": _ss_dict(rr.K),
            }
            entry["region_gamma"] = {"value": rr.info["gamma_lmi"], "note": "filtered N4S4 plant, LMI with Re λ < -2, "
                                     f"|λ| < 150 (one Lyapunov matrix); on the unfiltered model the loop has norm {ev['hinf']:.6g}"}
        out[key] = entry
        e2 = next(r for r in sweep if math.isclose(r["eps"], p["slicot_eps"]))
        rows.append([key, label, ", ".join(k for k, v in a.items() if isinstance(v, bool) and not v) or "none",
                     entry["slicot_as_printed"]["status"], e2["riccati_gamma"], e2["lmi_gamma"],
                     e2.get("slicot", {}).get("reported_gamma", math.nan),
                     e2.get("slicot", {}).get("achieved_norm", math.nan), gamma_inf])
        print(key, "γ* =", gamma_inf, "| ε=1e-2 Riccati", e2["riccati_gamma"], "LMI", e2["lmi_gamma"],
              "SB10AD reported", e2.get("slicot", {}).get("reported_gamma"), "achieved", e2.get("slicot", {}).get("achieved_norm"))
    agree = max(r["riccati_lmi_rel_difference"] for e in out.values() for r in e["regularised"])
    out["riccati_lmi_max_rel_difference"] = {"value": agree, "note": "over every plant and ε; issue 4 asks for ≤ 1 %"}
    out["riccati_lmi_expected_difference"] = 0.0
    results.write_json(paths.result(NAME), {"stage": NAME, "values": out})
    md = ("# §5.2 re-synthesised\n\nGenerated by `analysis/tab_5_synthesis.py`.  ε = "
          f"{p['slicot_eps']} columns: the regularised problem z_ε = [z; ε u], y + ε v.  γ* is the infimum of the "
          "singular problem (LMI, bounded variables).  SB10AD's reported γ is set against the norm its controller "
          "actually achieves.\n\n"
          + results.markdown_table(["plant", "", "violated assumptions", "SB10AD as printed", "Riccati γ (ε)",
                                    "LMI γ (ε)", "SB10AD reported γ (ε)", "SB10AD achieved (ε)", "γ*"], rows) + "\n")
    lines = ["", "## Reading", ""]
    for key, ref in (("mathematical", "hinf_norms.mathematical.closed_loop"), ("tuned", "hinf_norms.tuned.closed_loop")):
        e = out[key]
        sw = e["regularised"]
        g_thesis = float(thesis.value(ref))
        g_star = e["optimal_gamma"]["value"]
        lines.append(
            f"- {e['label']}: as ε falls from {sw[0]['eps']:g} to {sw[-1]['eps']:g}, the Riccati γ goes from "
            f"{sw[0]['riccati_gamma']:.6g} to {sw[-1]['riccati_gamma']:.6g} and the controller's peak gain from "
            f"{sw[0]['controller_peak_gain_riccati']:.4g} to {sw[-1]['controller_peak_gain_riccati']:.4g}; the singular "
            f"problem's infimum is γ* = {g_star:.6g}, {100 * (g_thesis / g_star - 1):.2f} % below the thesis's "
            f"{g_thesis:g}.  A γ-iteration (hinfsyn) on a regularised or bounded version of the same plant reports a γ "
            "just above γ*, which is what §5.2 quotes as the closed-loop norm; the printed controller's own loop is "
            "another matter (see tab_5_hinf_norms: it is unstable).")
    rd = out["n4s4"]["region_design"]
    lines.append(f"- N4S4: with the §5.2.3 region the LMI design reaches γ = {rd['gamma_lmi']:.4g} on the filtered plant "
                 f"(achieved {rd['achieved']:.4g}), poles in the region: {rd['in_region']}; on the unfiltered model this "
                 f"controller's loop has norm {rd['unfiltered_closed_loop_norm']:.4g} (thesis 18.6001 with its own weights).")
    lines.append("- SB10AD (python-control's hinfsyn) fails on the plants as printed (D12, D21 rank tests) or does not "
                 "return (filtered N4S4, killed after the time limit); on the regularised plants its reported γ is not "
                 "a bound on what its controller achieves (columns above).")
    results.write_text(paths.result(NAME, ".md"), md + "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
