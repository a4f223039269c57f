"""Appendix A-C matrices against the §4.2 structure and the §4.3.2 parameters.

Checks, each reported with the numbers it compares:
* Appendix B against eq. 4.24/4.38 built from the tuned parameters of §4.3.2;
* the damping constant each source implies (§4.3.2, Appendix B, eq. 4.46-4.49);
* Appendix A's internal consistency (mass ratio, B_u, C_1 against A);
* Appendix C: the filtered plant contains the N4S4 model unchanged;
* eq. 2.27-2.28 (natural frequencies) against the eigenvalues;
* §4.3.1's damping-ratio statement against the tuned model's modes.

Every compared quantity computed from printed numbers carries its range over
what those numbers stand for (``qcar.science.precision``): the §4.3.2 parameters typed
as integers (literal reading: ±0.5 each), Appendix A's typed entries, Appendix
B's four decimals and eq. 4.46-4.49's typed coefficients.  Where the thesis
side and the reproduced side are computed from the same inputs (eq. 2.27-2.28
against the eigenvalues) their ratio is bounded jointly (``qcar.science.printed_inputs``).

Writes results/app_ab_model_consistency.json and .md.
"""

from __future__ import annotations

import numpy as np

from qcar.science import consistency, models, precision, printed, printed_inputs, thesis

from qcar.repro import paths, results

NAME = "app_ab_model_consistency"
SEED = 0
PARAMS = list(printed_inputs.TUNED_PARAMETERS.values())
DENOMINATOR = "transfer_functions.denominator"


def entry_name(name: str) -> str:
    """A rounding-set entry's name, without the index of a one-number block."""
    return name[:-3] if name.endswith("[0]") and name.count("[") == 1 else name


def dominant(node: dict | precision.Range, k: int = 2) -> str:
    """The entries that dominate a scalar range's spread, with their shares."""
    pairs = (node.dominant if isinstance(node, precision.Range)
             else [(d["entry"], d["share"]) for d in node["dominant_entries"]])
    return ", ".join(f"{entry_name(n)} ({s:.0%})" for n, s in pairs[:k]) or "none"


def disjoint_elements(thesis_path: str, node: dict) -> list[str]:
    """Elements (1-based) whose range misses the thesis entry's rounding interval, as text."""
    texts = np.array(thesis.printed(thesis_path), dtype=object)
    fmt = thesis.printed_format(thesis_path)
    lo, hi = (np.array(x, dtype=float) for x in node["range"])
    out = []
    for ix in np.ndindex(texts.shape):
        a, b = precision.interval(str(texts[ix]), fmt)
        if precision.verdict_from_sets((a, b), (lo[ix], hi[ix])) == "not_reproduced":
            where = ",".join(str(i + 1) for i in ix)
            dom = node["dominant_entries"]
            for i in ix:
                dom = dom[i]
            by = f", spread from {dominant({'dominant_entries': dom})}" if dom else ""
            out.append(f"[{where}] {lo[ix]:.4g} to {hi[ix]:.4g} (printed {texts[ix]}{by})")
    return out


def scalar_node(r: precision.Range, note: str) -> dict:
    """A scalar result node: the printed-digit value, its range over the printed digits and a note."""
    out = r.as_result()
    out.pop("quantiles", None)
    out["note"] = note
    return out


def parameter_ranges() -> dict:
    """Ranges over the §4.3.2 parameters' digits (and eq. 4.46's, for the damping it implies)."""
    P = printed_inputs.rounding_set(PARAMS)
    built = lambda m: models.physical_model(printed_inputs.tuned_params(m))  # noqa: E731
    out = {key: printed_inputs.array_range(lambda m, key=key: np.asarray(getattr(built(m), key)), P, seed=SEED)
           for key in "ABCD"}
    PD = printed_inputs.rounding_set([DENOMINATOR, *PARAMS])
    c_of = lambda m, which: consistency.damping_from_denominator(  # noqa: E731
        m[DENOMINATOR], printed_inputs.tuned_params(m))[which]
    out["c_eq_4_46_s3"] = precision.value_range(lambda m: c_of(m, "from_s3"), PD, seed=SEED)
    out["c_eq_4_46_s1"] = precision.value_range(lambda m: c_of(m, "from_s1"), PD, seed=SEED)
    for i, key in enumerate(("wn1", "wn2")):
        out[key] = printed_inputs.paired_range(
            lambda m, i=i: consistency.natural_frequencies_eq_2_27_as_printed(printed_inputs.tuned_params(m))[i],
            lambda m, i=i: models.undamped_natural_frequencies(printed_inputs.tuned_params(m))[i], P, seed=SEED)
    return out


def appendix_ranges() -> dict:
    """Ranges over Appendix A's and Appendix B's printed plant entries."""
    rs_b = printed.rounding_set("tuned", ("plant",))
    b = lambda m, k: m[f"appendix_b.plant.{k}"]  # noqa: E731
    out = {
        "c_appendix_b": precision.value_range(
            lambda m: consistency.parameters_from_matrices(b(m, "A"), b(m, "B")).c, rs_b, seed=SEED),
        "zeta_slowest": precision.value_range(
            lambda m: models.modes(printed.members("tuned", m).evaluation_plant)[0]["zeta"], rs_b, seed=SEED),
    }
    rs_a = printed.rounding_set("mathematical", ("plant",))
    a = lambda m, k: m[f"appendix_a.plant.{k}"]  # noqa: E731

    def bu_implied(m: dict) -> list[float]:
        r = consistency.implied_ratios(a(m, "A"), a(m, "Bw"))
        bu3 = a(m, "Bu")[2, 0]
        return [0.0, 0.0, bu3, -bu3 / r["m_u/m_s (from springs)"]]

    out["Bu"] = printed_inputs.array_range(bu_implied, rs_a, seed=SEED)
    out["C1"] = printed_inputs.array_range(lambda m: a(m, "A")[2:3], rs_a, seed=SEED)
    out["Bw"] = printed_inputs.array_range(
        lambda m: [0.0, 0.0, 0.0, consistency.implied_ratios(a(m, "A"), a(m, "Bw"))["k_t/m_u (from A)"]],
        rs_a, seed=SEED)
    return out


def main() -> None:
    tuned = models.QuarterCarParams.tuned()
    built = models.physical_model(tuned)
    B_thesis = models.appendix_b()
    c_app_b = consistency.parameters_from_matrices(B_thesis.A, B_thesis.B).c
    c_eq446 = consistency.damping_from_denominator(np.array(thesis.value(DENOMINATOR)), tuned)
    pr, ar = parameter_ranges(), appendix_ranges()

    A_a = thesis.matrix("appendix_a.plant.A")
    ratios_a = consistency.implied_ratios(A_a, thesis.matrix("appendix_a.plant.Bw"))
    bu3 = thesis.matrix("appendix_a.plant.Bu")[2, 0]
    # With 1/m_s = Bu(3) as printed, eq. 4.24 needs Bu(4) = -1/m_u = -Bu(3) m_s/m_u.
    bu_implied = [0.0, 0.0, bu3, -bu3 / ratios_a["m_u/m_s (from springs)"]]
    bu4_lo, bu4_hi = ar["Bu"]["range"][0][3], ar["Bu"]["range"][1][3]
    # "-0" read as a negative number rounded to an integer (rather than the exact zero of the engine).
    bu4_alt = precision.verdict_from_sets((-0.5, 0.0), (bu4_lo, bu4_hi))

    n4 = thesis.matrix("appendix_c.n4s4.A")
    n4f = thesis.matrix("appendix_c.n4s4_filtered.A")

    wn_printed = consistency.natural_frequencies_eq_2_27_as_printed(tuned)
    wn_eig = models.undamped_natural_frequencies(tuned)
    wn_fixed = consistency.natural_frequencies_corrected(tuned)
    # The printed denominator has k_t/m_s where k_s/m_s belongs; say whether it matters here.
    typo = ("has no effect at the printed digits because k_s = k_t" if tuned.k_s == tuned.k_t
            else "changes the result because k_s != k_t")
    squared = ["equals ω_n{}² of the eigenvalues (the formula lacks a square root)".format(i + 1)
               if abs(wn_printed[i] - wn_eig[i] ** 2) <= 1e-9 * wn_eig[i] ** 2 else "is not ω_n{}²".format(i + 1)
               for i in range(2)]
    modes_b = models.modes(B_thesis)

    digits = "over the §4.3.2 parameters' printed digits (each integer ±0.5)"
    mat = {}
    for key, note in (
            ("A", f"built from §4.3.2 (c = {tuned.c:g}); Appendix B's damping entries imply c = {c_app_b:.6g} N s/m"),
            ("B", "built from §4.3.2 parameters (eq. 4.24)"),
            ("C", f"eq. 4.38-4.39 rows built from §4.3.2 (c = {tuned.c:g})"),
            ("D", f"Newton's law gives D_zu = 1/m_s = {1 / tuned.m_s:g}; Appendix B prints 0, eq. 4.25 prints 1")):
        node = pr[key]
        assert np.allclose(node["value"], np.asarray(getattr(built, key)), rtol=0, atol=0)
        miss = disjoint_elements(f"appendix_b.plant.{key}", node)
        note += (f"; {digits}, the entries whose range misses Appendix B's four-decimal interval: "
                 + ("; ".join(miss) if miss else "none"))
        mat[key] = {**node, "note": note}

    wn_nodes = {}
    for i, key in enumerate(("wn1", "wn2")):
        p = pr[key]
        t_node, r_node = p["thesis"], p["reproduced"]
        eq = ("2.27", "2.28")[i]
        t_node["note"] = (f"eq. {eq} as printed, {digits}: {printed_inputs.spread_text(t_node)} "
                          f"(spread dominated by {dominant(t_node)})")
        r_lo, r_hi = p["ratio"]["range"]
        r_node["note"] = (
            f"undamped eigenfrequency of eq. 4.12 with §4.3.2 parameters; eq. {eq} as printed gives {wn_printed[i]:.6g}, "
            f"which {squared[i]}"
            + (f"; its k_t/m_s in place of k_s/m_s {typo}; corrected formula: {wn_fixed[0]:.6g} rad/s" if i == 0
               else f"; corrected formula: {wn_fixed[1]:.6g} rad/s")
            + f". Both sides are computed from the same parameters, so they were bounded jointly: {digits} the "
              f"eigenfrequency runs from {printed_inputs.spread_text(r_node)} rad/s (dominated by {dominant(r_node)}), "
              f"the printed formula from {printed_inputs.spread_text(t_node)}, and eigenfrequency / formula from "
              f"{r_lo:.6g} to {r_hi:.6g} at the same members ({p['representation']} ranges give the ratio's "
              f"verdict, {p['joint_verdict']})")
        wn_nodes[key] = (t_node, r_node)

    c_b, c_s3, c_s1 = ar["c_appendix_b"], pr["c_eq_4_46_s3"], pr["c_eq_4_46_s1"]
    z = ar["zeta_slowest"]
    values = {
        "appendix_b_vs_params": mat,
        "damping": {
            "appendix_b": scalar_node(c_b, (
                "c = m_s·(-A[3,3]) with m_s = 1/B[3,2] of Appendix B; A[4,3] gives the same c with m_u; over Appendix "
                f"B's printed digits (four decimals) c runs from {printed_inputs.spread_text(c_b)} N s/m, dominated by "
                f"{dominant(c_b)} (0.0500 has the fewest significant digits)")),
            "eq_4_46_s3": scalar_node(c_s3, (
                f"c from the s^3 coefficient of eq. 4.46-4.49 with §4.3.2 masses; the s^1 coefficient gives "
                f"{c_eq446['from_s1']:.6g}; over the printed digits (0.3 stands for [0.25, 0.35], the masses for ±0.5 kg) "
                f"c runs from {printed_inputs.spread_text(c_s3)} N s/m (s^1 reading: {printed_inputs.spread_text(c_s1)}), "
                f"dominated by {dominant(c_s3)}")),
            "eq_4_46_s1": c_eq446["from_s1"],
            "eq_4_46_s1_range": scalar_node(c_s1, f"the s^1 reading over the printed digits, dominated by {dominant(c_s1)}"),
        },
        "appendix_a": {
            "ratios": ratios_a,
            "Bu_implied": {**ar["Bu"], "note": (
                f"A implies m_u/m_s = {ratios_a['m_u/m_s (from springs)']:.6g} (springs) and "
                f"{ratios_a['m_u/m_s (from damping)']:.6g} (damping), so B_u(4) = -B_u(3)·m_s/m_u = {bu_implied[3]:.4g}; "
                f"printed -0. Over Appendix A's printed digits B_u(4) runs from {bu4_lo:.4g} to {bu4_hi:.4g}, dominated "
                f"by {dominant({'dominant_entries': ar['Bu']['dominant_entries'][3]})} (B_u(3) = '1' stands for [0.5, 1.5]); the "
                "printed -0 is an exact zero (a zero is a missing term), which the range misses; read instead as a "
                f"negative number rounded to an integer, [-0.5, 0], it would be {bu4_alt.replace('_', ' ')}. B_u(3) "
                "is compared with itself (the same printed entry)")},
            "C1_from_A": {**ar["C1"], "note": (
                "z = ẍ_s is row 3 of A (eq. 4.38); printed C1 drops the damping terms -3, 3; over A's printed digits "
                f"they stand for {ar['C1']['range'][0][0][2]:.4g} to {ar['C1']['range'][1][0][2]:.4g} and "
                f"{ar['C1']['range'][0][0][3]:.4g} to {ar['C1']['range'][1][0][3]:.4g}, not 0")},
            "Bw_from_A": {**ar["Bw"], "note": (
                "k_t/m_u = (k_s+k_t)/m_u - k_s/m_u from A; over A's printed digits (2333.3 and 333.3, ±0.05 each) "
                f"{ar['Bw']['range'][0][3]:.6g} to {ar['Bw']['range'][1][3]:.6g}, inside the printed 2000's [1999.5, 2000.5]")},
        },
        "appendix_c": {
            "n4s4_block_of_filtered": {"value": n4f[:4, :4], "note": (
                "top-left 4x4 block of the filtered A; the same printed digits as the N4S4 model's A, an exact "
                "textual identity (no rounding set: both prints stand for one set of true values)")},
            "filter_input_over_Cz": {"value": (n4f[4, :4] / thesis.matrix("appendix_c.n4s4.C")[0]).tolist(), "note": "filter input row divided by C_z: the filter is driven by 4·z"},
            "top_block_unchanged": bool(np.array_equal(n4, n4f[:4, :4])),
        },
        "natural_frequencies": {
            "eq_2_27_as_printed": wn_printed[0], "eq_2_28_as_printed": wn_printed[1],
            "eq_2_27_as_printed_range": wn_nodes["wn1"][0], "eq_2_28_as_printed_range": wn_nodes["wn2"][0],
            "eq_2_27_corrected_rad_s": wn_fixed[0], "eq_2_28_corrected_rad_s": wn_fixed[1],
            "eigen_wn1_rad_s": wn_nodes["wn1"][1],
            "eigen_wn2_rad_s": wn_nodes["wn2"][1],
        },
        "damping_ratios": {
            "appendix_b_modes": modes_b,
            "appendix_b_slowest_mode_zeta": scalar_node(z, (
                f"Appendix B modes: ζ = {modes_b[0]['zeta']:.3f} at {modes_b[0]['wn_rad_s']:.3f} rad/s and "
                f"ζ = {modes_b[1]['zeta']:.3f} at {modes_b[1]['wn_rad_s']:.3f} rad/s; the slow mode dominates a step "
                f"response; over Appendix B's printed digits the slow mode's ζ runs from {printed_inputs.spread_text(z, '.4g')}")),
        },
    }
    assert abs(values["damping"]["appendix_b"]["value"] - c_app_b) <= 1e-12 * c_app_b
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})

    rows = [[k, f"{v:.6g}"] for k, v in ratios_a.items()]
    text = (
        "# Model consistency (Appendix A–C, §4.2, §4.3.2)\n\n"
        f"Damping constant: §4.3.2 states c = {tuned.c:g} N s/m; Appendix B implies c = {c_app_b:.6g} "
        f"({printed_inputs.spread_text(c_b)} over its printed digits); "
        f"eq. 4.46–4.49 imply c = {c_eq446['from_s3']:.6g} (s³; {printed_inputs.spread_text(c_s3)}) and "
        f"{c_eq446['from_s1']:.6g} (s¹; {printed_inputs.spread_text(c_s1)}).\n\n"
        "## Ratios implied by Appendix A\n\n" + results.markdown_table(["ratio", "value"], rows) + "\n\n"
        f"Natural frequencies (§4.3.2 parameters): eigenvalues {wn_eig[0]:.6g}, {wn_eig[1]:.6g} rad/s; "
        f"eq. 2.27–2.28 as printed {wn_printed[0]:.6g}, {wn_printed[1]:.6g}; corrected {wn_fixed[0]:.6g}, {wn_fixed[1]:.6g} rad/s.\n"
    )
    results.write_text(paths.result(NAME, ".md"), text)
    print(text)


if __name__ == "__main__":
    main()
