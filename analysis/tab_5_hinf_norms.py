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

from qcar.science import models, norms, plant, precision, printed, printed_inputs, thesis, verify

from qcar.sim import parallel

from qcar.repro import paths, results

NAME = "tab_5_hinf_norms"
SEED = 20150429          # the thesis's approval date; any fixed seed would do
N_FRACTION = 2000        # uniform members for the stable fraction (resolution 0.05 %)


def _parts(key: str) -> tuple[str, ...]:
    return ("plant", "filter", "controller") if key == "n4s4" else ("plant", "controller")


def _checked(sys: ct.StateSpace, *, stable_only: bool) -> float:
    if stable_only and not bool(np.all(np.linalg.eigvals(np.asarray(sys.A)).real < 0)):
        return math.inf
    try:
        return verify.checked_norm(sys, stable_only=stable_only, what="rounding-set member")["value"]
    except norms.UnstableSystemError:     # a member with poles on the imaginary axis: unbounded peak
        return math.inf


def _bool_range(lo_true: bool, hi_true: bool) -> list[bool]:
    return [bool(lo_true), bool(hi_true)]


def rounding_ranges(key: str) -> dict:
    """Every §5.2 quantity of one design over the rounding set of its printed digits."""
    parts = _parts(key)
    ol = lambda M, both=False: printed.open_loop(M.evaluation_plant, both_outputs=both)  # noqa: E731
    cl = lambda M, both=False: printed.closed_loop(M.evaluation_plant, M.controller, both_outputs=both)  # noqa: E731
    search = {"n_samples": 128, "n_vertices": 32, "n_refine": 2, "refine_evaluations": 200}
    out: dict = {}
    out["open_loop"] = printed.design_range(
        key, ("plant",), lambda M: printed.hinf_or_inf(ol(M)),
        verify=lambda M: _checked(ol(M), stable_only=True), seed=SEED, **search)
    out["open_loop_z_and_y"] = printed.design_range(
        key, ("plant",), lambda M: printed.hinf_or_inf(ol(M, True)),
        verify=lambda M: _checked(ol(M, True), stable_only=True), seed=SEED, **search)
    stability = {"n_samples": 512, "n_vertices": 128, "n_refine": 3, "refine_evaluations": 400}
    stable = lambda m: printed.spectral_abscissa(cl(printed.members(key, m))) < 0  # noqa: E731
    out["spectral_abscissa"] = printed.design_range(
        key, parts, lambda M: printed.spectral_abscissa(cl(M)), seed=SEED, **stability)
    out["stable_fraction"] = precision.fraction(stable, printed.rounding_set(key, parts), n=N_FRACTION, seed=SEED)
    # Norms of the stable members; the unstable ones (∞) are flagged beside the range.
    out["closed_loop"] = printed.design_range(
        key, parts, lambda M: printed.hinf_or_inf(cl(M)),
        verify=lambda M: _checked(cl(M), stable_only=True), seed=SEED, finite_only=True, **search)
    out["closed_loop_z_and_y"] = printed.design_range(
        key, parts, lambda M: printed.hinf_or_inf(cl(M, True)),
        verify=lambda M: _checked(cl(M, True), stable_only=True), seed=SEED, finite_only=True,
        **{**search, "n_refine": 4, "refine_evaluations": 600})
    # The peak of a loop near its stability boundary is far from affine in the
    # entries: more local searches than for the other quantities.
    out["closed_loop_peak_gain"] = printed.design_range(
        key, parts, lambda M: printed.fast_peak(cl(M)),
        verify=lambda M: _checked(cl(M), stable_only=False), seed=SEED, ends=(peak_ends := []),
        **{**search, "n_refine": 4, "refine_evaluations": 600})
    # A stable member where the frequency-response peak is largest has that peak as its norm:
    # it can raise the stable members' searched upper end.
    # And the stable members' norms are bounded by the largest peak of any member.
    out["closed_loop"]["range_outer"] = [out["closed_loop"]["range"][0], out["closed_loop_peak_gain"]["range"][1]]
    top = peak_ends[1]
    if printed.spectral_abscissa(cl(top)) < 0:
        v = _checked(cl(top), stable_only=True)
        if v > out["closed_loop"]["range"][1]:
            out["closed_loop"]["range"][1] = v
            out["closed_loop"]["raised_by_peak_gain_member"] = True
    out["reduction_ratio"] = printed.design_range(
        key, parts, lambda M: printed.hinf_or_inf(cl(M)) / printed.hinf_or_inf(ol(M)), seed=SEED, **search)
    if printed.TIES[key]:
        # The reading in which eq. 4.24's paired entries are one printed number each.
        tied = printed.design_range(key, parts, lambda M: printed.spectral_abscissa(cl(M)), seed=SEED, tied=True,
                                    **stability)
        tied["stable_fraction"] = precision.fraction(stable, printed.rounding_set(key, parts, tied=True),
                                                     n=N_FRACTION, seed=SEED)
        out["spectral_abscissa_tied"] = tied
    if key == "n4s4":
        region = verify.PoleRegion(thesis.value("n4s4_design.pole_region_max_real_part"),
                                   thesis.value("n4s4_design.pole_region_radius"))

        def margin(M: printed.Members) -> float:
            p = np.linalg.eigvals(np.asarray(printed.closed_loop(M.design_plant, M.controller).A))
            return float(max(np.max(p.real) - region.max_real, np.max(np.abs(p)) - region.radius))
        out["region_margin"] = printed.design_range(key, parts, margin, seed=SEED, n_samples=512, n_vertices=128)
        out["closed_loop_design_plant"] = printed.design_range(
            key, parts, lambda M: printed.hinf_or_inf(printed.closed_loop(M.design_plant, M.controller)),
            verify=lambda M: _checked(printed.closed_loop(M.design_plant, M.controller), stable_only=True),
            seed=SEED, **search)
    return out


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


def add_ranges(v: dict, rr: dict, key: str) -> None:
    """Put each quantity's range over the printed digits beside its printed-digit value."""
    v["rounding_set"] = rr
    ol, clr, sa = rr["open_loop"], rr["closed_loop"], rr["spectral_abscissa"]
    v["open_loop"]["range"] = ol["range"]
    v["open_loop"]["note"] += (f"; over the plant's printed digits {ol['range'][0]:.6g} to {ol['range'][1]:.6g} "
                               f"(dominated by {printed_inputs.dominant_text(ol)}); road → [z; y]: "
                               f"{rr['open_loop_z_and_y']['range'][0]:.6g} to {rr['open_loop_z_and_y']['range'][1]:.6g}")
    frac = rr["stable_fraction"]
    v["closed_loop_stable"]["range"] = _bool_range(sa["range"][1] < 0, sa["range"][0] < 0)
    v["closed_loop_stable"]["fraction"] = frac
    v["closed_loop_stable"]["note"] += (
        f"; over the plant's and controller's printed digits max Re λ runs from {sa['range'][0]:.4g} to "
        f"{sa['range'][1]:.4g}: {frac:.1%} of {N_FRACTION} uniform members are stable "
        f"(dominated by {printed_inputs.dominant_text(sa)})")
    if "spectral_abscissa_tied" in rr:
        t = rr["spectral_abscissa_tied"]
        v["closed_loop_stable"]["note"] += (
            f"; with eq. 4.24's paired entries kept equal, max Re λ runs from {t['range'][0]:.4g} to "
            f"{t['range'][1]:.4g} and {t['stable_fraction']:.1%} are stable")
    v["closed_loop_hinf"]["range"] = clr["range"]
    v["closed_loop_hinf"]["infinite_members"] = clr["infinite_members"]
    v["closed_loop_hinf"]["range_outer"] = clr["range_outer"]
    v["closed_loop_hinf"]["fraction"] = frac
    zy = rr["closed_loop_z_and_y"]["range"]
    fmt = lambda x: "∞" if math.isinf(x) else f"{x:.6g}"  # noqa: E731
    v["closed_loop_hinf"]["note"] += (
        f"; over the printed digits the stable loops' norms run from {fmt(clr['range'][0])} to {fmt(clr['range'][1])}"
        + ("; the unstable members' norm is ∞" if clr["infinite_members"] else "")
        + f"; road → [z; y]: {fmt(zy[0])} to {fmt(zy[1])}")
    pg = rr["closed_loop_peak_gain"]
    v["closed_loop_peak_gain"]["range"] = pg["range"]
    v["closed_loop_peak_gain"]["note"] += f"; over the printed digits {pg['range'][0]:.6g} to {pg['range'][1]:.6g}"
    ratio = rr["reduction_ratio"]["range"]
    v["peak_reduced"] = {
        "value": bool(v["closed_loop_stable"]["value"]) and v["closed_loop_hinf"]["value"] < v["open_loop"]["value"],
        "range": _bool_range(ratio[1] < 1, ratio[0] < 1),
        "note": (f"closed/open H∞ ratio over the printed digits {ratio[0]:.4g} to "
                 + ("∞" if math.isinf(ratio[1]) else f"{ratio[1]:.4g}"))}
    if key == "n4s4":
        m = rr["region_margin"]["range"]
        v["pole_region"] = {
            "value": bool(v["closed_loop_design_plant"]["in_region"]), "range": _bool_range(m[1] < 0, m[0] < 0),
            "note": (f"region margin max(max Re λ + 2, max |λ| − 150) over the printed digits: "
                     f"{m[0]:.4g} to {m[1]:.4g} (negative: inside)")}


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

    # The designs' rounding-set searches are independent and seeded: shared among the cores, same results.
    for key, rr in zip(models.DESIGNS, parallel.ordered_map(rounding_ranges, list(models.DESIGNS))):
        add_ranges(values[key], rr, key)
    values["peaks_reduced"] = {
        "value": [values[k]["peak_reduced"]["value"] for k in models.DESIGNS],
        "range": [[values[k]["peak_reduced"]["range"][0] for k in models.DESIGNS],
                  [values[k]["peak_reduced"]["range"][1] for k in models.DESIGNS]],
        "note": "; ".join(f"{k}: {values[k]['peak_reduced']['note']}" for k in models.DESIGNS)}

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
    assert all(math.isfinite(values[k]["open_loop"]["value"]) for k in models.DESIGNS)


if __name__ == "__main__":
    main()
