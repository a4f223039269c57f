"""§5.2-5.3 H∞ norms: open and closed loop for each Appendix model and controller.

For each design the published controller is closed on its own plant (for
N4S4 the filtered plant it was designed on) with u = K y; stability comes
first, then the norm by two methods.  The norm the thesis quotes is road to
body acceleration; for N4S4 its open-loop value (38.9257) is that of the
unfiltered model, so the closed loop is also evaluated on the unfiltered
model.  Variants of the interconnection are tabulated to locate where the
thesis's numbers come from.

Writes results/tab_5_hinf_norms.json and .md.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np

from qcar import models, paths, plant, results, thesis, verify

NAME = "tab_5_hinf_norms"


def variant_norms() -> dict[str, dict]:
    """Norms of alternative readings of the open-loop problem."""
    A = models.appendix_a()
    Ad = np.asarray(A.A)
    with_damping = ct.ss(Ad, np.asarray(A.B)[:, :1], Ad[2:3], 0)   # eq. 4.38 row incl. -c/m_s, c/m_s
    B = models.appendix_b()
    tuned_c20 = models.physical_model(models.QuarterCarParams.tuned())
    out = {
        "mathematical.printed_C1": verify.open_loop_norm(A, what="App. A, printed C1"),
        "mathematical.C1_with_damping_terms": verify.checked_norm(with_damping, stable_only=True, what="App. A, C1 from A"),
        "mathematical.z_and_y_from_road": verify.checked_norm(A[:, models.ROAD], stable_only=True, what="App. A [z;y]"),
        "mathematical.full_P": verify.checked_norm(A, stable_only=True, what="App. A full P"),
        "tuned.printed": verify.open_loop_norm(B, what="App. B"),
        "tuned.z_and_y_from_road": verify.checked_norm(B[:, models.ROAD], stable_only=True, what="App. B [z;y]"),
        "tuned.section_4_3_2_parameters_c20": verify.open_loop_norm(tuned_c20, what="§4.3.2 params"),
        "n4s4.unfiltered": verify.open_loop_norm(models.appendix_c_n4s4(), what="N4S4"),
        "n4s4.filtered": verify.open_loop_norm(models.appendix_c_n4s4_filtered(),
                                               performance=models.FILTERED_ACCELERATION, what="N4S4 filtered"),
    }
    return out


def main() -> None:
    region = verify.PoleRegion(thesis.value("n4s4_design.pole_region_max_real_part"),
                               thesis.value("n4s4_design.pole_region_radius"))
    values: dict = {}
    rows = []
    for key, d in models.DESIGNS.items():
        K = d.controller()
        design_plant = d.plant()
        P_design = plant.generalized_plant(design_plant, performance=[design_plant.output_labels[0]])
        P_eval = plant.generalized_plant(d.evaluation_plant())
        own = verify.verify_loop(P_design, K, what=f"{key} closed loop (design plant)",
                                 region=region if key == "n4s4" else None)
        ev = verify.verify_loop(P_eval, K, what=f"{key} closed loop (road to acceleration)")
        ol = verify.open_loop_norm(d.evaluation_plant(), what=f"{key} open loop")
        poles_txt = ", ".join(f"{a:.4g}{b:+.4g}j" for a, b in ev["unstable_poles"])
        values[key] = {
            "open_loop": ol,
            "closed_loop_hinf": {"value": ev["hinf"], "note": (
                f"stable loop, peak at {ev['peak_gain']['peak_frequency_rad_s']:.4g} rad/s"
                + (f"; the same K on the filtered design plant gives {own['hinf']:.6g} (filtered output)"
                   if d.plant is not d.evaluation_plant else "") if ev["stable"] else
                f"the printed loop is unstable (poles {poles_txt}), so its H∞ norm is infinite")},
            "closed_loop_peak_gain": {"value": ev["peak_gain"]["value"], "note": (
                f"peak of |T(jω)| at {ev['peak_gain']['peak_frequency_rad_s']:.4g} rad/s"
                + ("" if ev["stable"] else "; an L∞ peak of an unstable loop bounds no signal"))},
            "closed_loop_stable": {"value": ev["stable"], "note": (
                f"{ev['order']} closed-loop poles, max Re λ = {ev['max_real_part']:.4g}"
                + ("" if ev["stable"] else f"; unstable: {poles_txt}"))},
            "controller_order": int(K.nstates),
            "design_plant_order": int(design_plant.nstates),
            "closed_loop_design_plant": own,
            "closed_loop_acceleration": ev,
            "controller_poles": verify.pole_list(np.linalg.eigvals(np.asarray(K.A))),
            "controller_stable": bool(np.all(np.linalg.eigvals(np.asarray(K.A)).real < 0)),
        }
        t_ol = thesis.value(f"hinf_norms.{key}.open_loop")
        t_cl = thesis.value(f"hinf_norms.{key}.closed_loop")
        rows.append([d.label, t_ol, ol["value"], t_cl, ev["hinf"], ev["peak_gain"]["value"],
                     "yes" if ev["stable"] else f"no ({len(ev['unstable_poles'])} RHP poles)",
                     own["hinf"] if key == "n4s4" else "same"])
    values["variants"] = variant_norms()
    for key in models.DESIGNS:
        t = thesis.value(f"hinf_norms.{key}.open_loop")
        mine = {k: v["value"] for k, v in values["variants"].items() if k.startswith(key + ".")}
        best = min(mine, key=lambda k: abs(mine[k] - t))
        ol = values[key]["open_loop"]
        ol["note"] = (f"road→acceleration peak at {ol['peak_frequency_rad_s']:.4g} rad/s (two methods agree to "
                      f"≤ {ol['method_rel_difference']:.0e}); closest of {len(mine)} variants to {t:g}: "
                      f"{best} = {mine[best]:.6g}")

    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    header = ["model", "thesis open", "open ‖·‖∞", "thesis closed", "closed ‖·‖∞",
              "closed L∞ peak", "closed loop stable", "closed ‖·‖∞ on design plant"]
    var_rows = [[k, v["value"], v["peak_frequency_rad_s"]] for k, v in values["variants"].items()]
    text = (
        "# H∞ norms, road displacement → body acceleration (§5.2–5.3)\n\n"
        "Published controllers closed with u = K y (MATLAB `lft`). ‖·‖∞ is ∞ for an unstable loop; "
        "the L∞ peak is the peak of its frequency response.\n\n"
        + results.markdown_table(header, rows)
        + "\n\n## Open-loop variants\n\n"
        + results.markdown_table(["variant", "‖·‖∞", "peak frequency [rad/s]"], var_rows)
        + "\n"
    )
    results.write_text(paths.result(NAME, ".md"), text)
    print(text)
    assert all(math.isfinite(v["open_loop"]["value"]) for k, v in values.items() if k != "variants")


if __name__ == "__main__":
    main()
