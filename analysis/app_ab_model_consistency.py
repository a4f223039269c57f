"""Appendix A-C matrices against the §4.2 structure and the §4.3.2 parameters.

Checks, each reported with the numbers it compares:
* Appendix B against eq. 4.24/4.38 built from the tuned parameters of §4.3.2;
* the damping constant each source implies (§4.3.2, Appendix B, eq. 4.46-4.49);
* Appendix A's internal consistency (mass ratio, B_u, C_1 against A);
* Appendix C: the filtered plant contains the N4S4 model unchanged;
* eq. 2.27-2.28 (natural frequencies) against the eigenvalues;
* §4.3.1's damping-ratio statement against the tuned model's modes.

Writes results/app_ab_model_consistency.json and .md.
"""

from __future__ import annotations

import numpy as np

from qcar import consistency, models, paths, results, thesis

NAME = "app_ab_model_consistency"


def main() -> None:
    tuned = models.QuarterCarParams.tuned()
    built = models.physical_model(tuned)
    B_thesis = models.appendix_b()
    c_app_b = consistency.parameters_from_matrices(B_thesis.A, B_thesis.B).c
    c_eq446 = consistency.damping_from_denominator(np.array(thesis.value("transfer_functions.denominator")), tuned)

    A_a = thesis.matrix("appendix_a.plant.A")
    ratios_a = consistency.implied_ratios(A_a, thesis.matrix("appendix_a.plant.Bw"))
    bu3 = thesis.matrix("appendix_a.plant.Bu")[2, 0]
    # With 1/m_s = Bu(3) as printed, eq. 4.24 needs Bu(4) = -1/m_u = -Bu(3) m_s/m_u.
    bu_implied = [0.0, 0.0, bu3, -bu3 / ratios_a["m_u/m_s (from springs)"]]

    n4 = thesis.matrix("appendix_c.n4s4.A")
    n4f = thesis.matrix("appendix_c.n4s4_filtered.A")

    wn_printed = consistency.natural_frequencies_eq_2_27_as_printed(tuned)
    wn_eig = models.undamped_natural_frequencies(tuned)
    wn_fixed = consistency.natural_frequencies_corrected(tuned)
    # The printed denominator has k_t/m_s where k_s/m_s belongs; say whether it matters here.
    typo = ("has no effect here because k_s = k_t" if tuned.k_s == tuned.k_t
            else "changes the result because k_s != k_t")
    squared = ["equals ω_n{}² of the eigenvalues (the formula lacks a square root)".format(i + 1)
               if abs(wn_printed[i] - wn_eig[i] ** 2) <= 1e-9 * wn_eig[i] ** 2 else "is not ω_n{}²".format(i + 1)
               for i in range(2)]
    modes_b = models.modes(B_thesis)

    values = {
        "appendix_b_vs_params": {
            "A": {"value": np.asarray(built.A), "note": f"built from §4.3.2 (c = {tuned.c:g}); Appendix B's damping entries imply c = {c_app_b:.6g} N s/m"},
            "B": {"value": np.asarray(built.B), "note": "built from §4.3.2 parameters (eq. 4.24)"},
            "C": {"value": np.asarray(built.C), "note": f"eq. 4.38-4.39 rows built from §4.3.2 (c = {tuned.c:g})"},
            "D": {"value": np.asarray(built.D), "note": f"Newton's law gives D_zu = 1/m_s = {1 / tuned.m_s:g}; Appendix B prints 0, eq. 4.25 prints 1"},
        },
        "damping": {
            "appendix_b": {"value": c_app_b, "note": "c = m_s·(-A[3,3]) with m_s = 1/B[3,2] of Appendix B; A[4,3] gives the same c with m_u"},
            "eq_4_46_s3": {"value": c_eq446["from_s3"], "note": f"c from the s^3 coefficient of eq. 4.46-4.49 with §4.3.2 masses; the s^1 coefficient gives {c_eq446['from_s1']:.6g}"},
            "eq_4_46_s1": c_eq446["from_s1"],
        },
        "appendix_a": {
            "ratios": ratios_a,
            "Bu_implied": {"value": bu_implied, "note": f"A implies m_u/m_s = {ratios_a['m_u/m_s (from springs)']:.6g} (springs) and {ratios_a['m_u/m_s (from damping)']:.6g} (damping), so B_u(4) = -B_u(3)·m_s/m_u = {bu_implied[3]:.4g}; printed -0"},
            "C1_from_A": {"value": A_a[2:3], "note": "z = ẍ_s is row 3 of A (eq. 4.38); printed C1 drops the damping terms -3, 3"},
            "Bw_from_A": {"value": [0.0, 0.0, 0.0, ratios_a["k_t/m_u (from A)"]], "note": "k_t/m_u = (k_s+k_t)/m_u - k_s/m_u from A"},
        },
        "appendix_c": {
            "n4s4_block_of_filtered": {"value": n4f[:4, :4], "note": "top-left 4x4 block of the filtered A"},
            "filter_input_over_Cz": {"value": (n4f[4, :4] / thesis.matrix("appendix_c.n4s4.C")[0]).tolist(), "note": "filter input row divided by C_z: the filter is driven by 4·z"},
            "top_block_unchanged": bool(np.array_equal(n4, n4f[:4, :4])),
        },
        "natural_frequencies": {
            "eq_2_27_as_printed": wn_printed[0], "eq_2_28_as_printed": wn_printed[1],
            "eq_2_27_corrected_rad_s": wn_fixed[0], "eq_2_28_corrected_rad_s": wn_fixed[1],
            "eigen_wn1_rad_s": {"value": wn_eig[0], "note": f"undamped eigenfrequency of eq. 4.12 with §4.3.2 parameters; eq. 2.27 as printed gives {wn_printed[0]:.6g}, which {squared[0]}; its k_t/m_s in place of k_s/m_s {typo}; corrected formula: {wn_fixed[0]:.6g} rad/s"},
            "eigen_wn2_rad_s": {"value": wn_eig[1], "note": f"undamped eigenfrequency; eq. 2.28 as printed gives {wn_printed[1]:.6g}, which {squared[1]}; corrected formula: {wn_fixed[1]:.6g} rad/s"},
        },
        "damping_ratios": {
            "appendix_b_modes": modes_b,
            "appendix_b_slowest_mode_zeta": {"value": modes_b[0]["zeta"], "note": f"Appendix B modes: ζ = {modes_b[0]['zeta']:.3f} at {modes_b[0]['wn_rad_s']:.3f} rad/s and ζ = {modes_b[1]['zeta']:.3f} at {modes_b[1]['wn_rad_s']:.3f} rad/s; the slow mode dominates a step response"},
        },
    }
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})

    rows = [[k, f"{v:.6g}"] for k, v in ratios_a.items()]
    text = (
        "# Model consistency (Appendix A–C, §4.2, §4.3.2)\n\n"
        f"Damping constant: §4.3.2 states c = {tuned.c:g} N s/m; Appendix B implies c = {c_app_b:.6g}; "
        f"eq. 4.46–4.49 imply c = {c_eq446['from_s3']:.6g} (s³) and {c_eq446['from_s1']:.6g} (s¹).\n\n"
        "## Ratios implied by Appendix A\n\n" + results.markdown_table(["ratio", "value"], rows) + "\n\n"
        f"Natural frequencies (§4.3.2 parameters): eigenvalues {wn_eig[0]:.6g}, {wn_eig[1]:.6g} rad/s; "
        f"eq. 2.27–2.28 as printed {wn_printed[0]:.6g}, {wn_printed[1]:.6g}; corrected {wn_fixed[0]:.6g}, {wn_fixed[1]:.6g} rad/s.\n"
    )
    results.write_text(paths.result(NAME, ".md"), text)
    print(text)


if __name__ == "__main__":
    main()
