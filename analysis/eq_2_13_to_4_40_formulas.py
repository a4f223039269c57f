"""Chapter 2 and §4.2 formulas checked against the models they describe.

* eq. 2.13 (damping ratio ζ_s = c_s/sqrt(m_s k_s)) against the eigenvalue damping
  ratio of eq. 2.10's oscillator m x'' + c x' + k x = 0, and against eq. 2.9-2.11;
* eq. 2.27-2.28 (two natural frequencies) evaluated as printed with Appendix A's
  ratios (k_s != k_t, where the printed k_t/m_s typo matters) against the
  eigenvalues of Appendix A's undamped A, both over Appendix A's printed digits
  (the two sides come from the same entries, so their ratio is bounded jointly,
  ``qcar.science.printed_inputs.paired_range``);
* eq. 2.30 / 2.32 (displacement and force transmissibility) against the frequency
  response of the single-degree-of-freedom model ``qcar.science.models.single_dof``, and
  §2.1.5's two statements about r = √2 and r > √2;
* eq. 4.22-4.23 (Lagrange), 4.31/4.33 and 4.34-4.35 (Newton) as printed, and the
  state space eq. 4.24/4.36 (``qcar.science.models.physical_model``), against the
  Lagrangian of eq. 4.2, 4.3, 4.14, 4.19 and Newton's force balance, each
  differentiated numerically (``qcar.science.derivation``);
* eq. 4.40's printed output row z_T against x_s'' + (x_s - x_u) of the damped model.

Writes results/eq_2_13_to_4_40_formulas.json and .md.
"""

from __future__ import annotations

import numpy as np

from qcar.science import consistency, derivation, models, printed, printed_inputs, thesis

from qcar.repro import paths, results

NAME = "eq_2_13_to_4_40_formulas"
SEED = 0


def appendix_a_params(A: np.ndarray, Bw: np.ndarray, Bu: np.ndarray) -> models.QuarterCarParams:
    """Parameters with Appendix A's ratios; m_s = 1/B_u(3) fixes the scale (eq. 2.27-2.28 use only ratios)."""
    ratios = consistency.implied_ratios(A, Bw)
    m_s = 1.0 / Bu[2, 0]
    m_u = m_s * ratios["m_u/m_s (from springs)"]
    return models.QuarterCarParams(m_s=m_s, m_u=m_u, k_s=ratios["k_s/m_s"] * m_s,
                                   k_t=ratios["k_t/m_u (from B)"] * m_u)


def undamped_frequencies(A: np.ndarray) -> np.ndarray:
    """ω_n1, ω_n2 [rad/s] of a quarter-car A with its damping columns zeroed."""
    A_und = np.array(A, dtype=float)
    A_und[2:, 2:] = 0.0
    return np.sort(np.abs(np.linalg.eigvals(A_und).imag))[::2]


def frequency_ranges() -> dict:
    """Eq. 2.27-2.28 as printed and the eigenfrequencies, jointly over Appendix A's printed plant."""
    rs = printed.rounding_set("mathematical", ("plant",))
    k = "appendix_a.plant."
    pa = lambda m: appendix_a_params(m[k + "A"], m[k + "Bw"], m[k + "Bu"])  # noqa: E731
    return {i: printed_inputs.paired_range(
        lambda m, i=i: consistency.natural_frequencies_eq_2_27_as_printed(pa(m))[i],
        lambda m, i=i: float(undamped_frequencies(m[k + "A"])[i]), rs, seed=SEED) for i in (0, 1)}


def flat_ab(A: np.ndarray, B: np.ndarray) -> list[float]:
    """[A; B] entries, row by row (A first), for element-wise comparison."""
    return np.concatenate([np.ravel(A), np.ravel(B)]).tolist()


def differing_entries(A1, B1, A2, B2, tol: float = 1e-9) -> list[str]:
    """Names of the (A|B)[i,j] entries (1-based) where two state spaces differ."""
    out = []
    for name, X, Y in (("A", A1, A2), ("B", B1, B2)):
        for i, j in zip(*np.nonzero(~np.isclose(X, Y, rtol=tol, atol=tol))):
            out.append(f"{name}[{i + 1},{j + 1}]: {X[i, j]:.6g} vs {Y[i, j]:.6g}")
    return out


def main() -> None:
    cfg = results.params(NAME)
    h = float(cfg["finite_difference_step"])
    generic = models.QuarterCarParams(**cfg["generic"])
    tuned = models.QuarterCarParams.tuned()
    values: dict = {"generic_params": vars(generic)}

    # ------------------------------------------------ eq. 2.13 vs eq. 2.9-2.11 and the eigenvalues
    m, k, c = tuned.m_s, tuned.k_s, tuned.c
    osc = models.single_dof(m, k, c)
    lam = np.linalg.eigvals(osc.A)
    zeta_eig = float(-lam[0].real / abs(lam[0]))
    z213 = derivation.zeta_eq_2_13(m, k, c)
    z29 = derivation.zeta_eq_2_9(m, k, c)
    modes_tuned = models.modes(models.physical_model(tuned))
    values["damping_ratio"] = {
        "eq_2_13_tuned": z213,
        "eq_2_9_tuned": z29,
        "eq_2_14_zeta_u": derivation.zeta_eq_2_14(tuned.m_s, tuned.m_u, c, 0.0, z213),
        "oscillator_eigen_zeta": {
            "value": zeta_eig,
            "note": (f"eq. 2.10 oscillator with the §4.3.2 body values (m_s, k_s, c) = ({m:g}, {k:g}, {c:g}): "
                     f"ζ = -Re λ/|λ| = {zeta_eig:.6g}, equal to eq. 2.9-2.11 ({z29:.6g}); eq. 2.13 as printed gives "
                     f"{z213:.6g} = {z213 / zeta_eig:.6g} × that (its 2 in c_c = 2 sqrt(k m) is missing); "
                     f"the two-mass model's modes have ζ = {modes_tuned[0]['zeta']:.4g} and {modes_tuned[1]['zeta']:.4g}"),
        },
        "tuned_model_modes": modes_tuned,
    }

    # ------------------------------------------------ eq. 2.27-2.28 with Appendix A's ratios
    A_a = thesis.matrix("appendix_a.plant.A")
    # The formulas use only ratios; m_s = 1 kg (Appendix A's B_u(3) = 1/m_s = 1) fixes the scale.
    pa = appendix_a_params(A_a, thesis.matrix("appendix_a.plant.Bw"), thesis.matrix("appendix_a.plant.Bu"))
    formula = consistency.natural_frequencies_eq_2_27_as_printed(pa)
    corrected = consistency.natural_frequencies_corrected(pa)
    w_eig = undamped_frequencies(A_a)
    fr = frequency_ranges()
    nodes = {}
    for i in (0, 1):
        p = fr[i]
        assert p["thesis"]["value"] == formula[i] and p["reproduced"]["value"] == w_eig[i]
        q_lo, q_hi = p["ratio"]["range"]
        nodes[i] = (
            {**p["thesis"], "note": (f"eq. 2.{27 + i} as printed over Appendix A's printed digits: "
                                     f"{printed_inputs.spread_text(p['thesis'])} (spread from {printed_inputs.dominant_text(p['thesis'])})")},
            f"; over Appendix A's printed digits ω_n{i + 1} runs from {printed_inputs.spread_text(p['reproduced'])} "
            f"rad/s (spread from {printed_inputs.dominant_text(p['reproduced'])}) and the printed formula from "
            f"{printed_inputs.spread_text(p['thesis'])}; both come from the same entries, so their ratio was bounded "
            f"jointly: ω_n{i + 1} / formula from {q_lo:.6g} to {q_hi:.6g} at the same members "
            f"({p['representation']} ranges give the ratio's verdict, {p['joint_verdict']})")
    b_vs_a = ((pa.k_t + pa.k_s) / pa.m_u + pa.k_t / pa.m_s, (pa.k_s + pa.k_t) / pa.m_u + pa.k_s / pa.m_s)
    values["natural_frequencies_appendix_a"] = {
        "params_from_ratios": vars(pa),
        "eq_2_27_as_printed": formula[0], "eq_2_28_as_printed": formula[1],
        "eq_2_27_as_printed_range": nodes[0][0], "eq_2_28_as_printed_range": nodes[1][0],
        "corrected_rad_s": list(corrected),
        "eigen_wn_squared": (w_eig**2).tolist(),
        "eigen_wn1_rad_s": {**fr[0]["reproduced"], "value": float(w_eig[0]), "note": (
            f"undamped Appendix A (damping columns of A zeroed): ω_n1 = {w_eig[0]:.6g} rad/s (ω² = {w_eig[0] ** 2:.6g}); "
            f"eq. 2.27 as printed gives {formula[0]:.6g}: it yields ω², not ω, and its k_t/m_s in place of "
            f"k_s/m_s (b = {b_vs_a[0]:.6g} instead of {b_vs_a[1]:.6g}) moves even ω²; corrected: {corrected[0]:.6g} rad/s"
            + nodes[0][1])},
        "eigen_wn2_rad_s": {**fr[1]["reproduced"], "value": float(w_eig[1]), "note": (
            f"ω_n2 = {w_eig[1]:.6g} rad/s (ω² = {w_eig[1] ** 2:.6g}); eq. 2.28 as printed gives {formula[1]:.6g}; "
            f"corrected: {corrected[1]:.6g} rad/s" + nodes[1][1])},
    }

    # ------------------------------------------------ eq. 2.30 / 2.32 against the 1-DOF frequency response
    r = np.array(cfg["r_grid"], dtype=float)
    wn = float(np.sqrt(k / m))
    tr_formula, tr_model, trf_formula, trf_model = [], [], [], []
    for zeta in cfg["zetas"]:
        G = models.single_dof(m, k, 2.0 * zeta * np.sqrt(k * m))
        rr = r[r != 1.0] if zeta == 0 else r
        H = np.array([complex(G(1j * wn * x)[0, 0]) for x in rr])
        tr_formula += derivation.transmissibility_eq_2_30(rr, zeta).tolist()
        tr_model += np.abs(H).tolist()
        # transmitted force m x'' relative to k Y: m ω² |x/y| / k = r² |x/y|
        trf_formula += derivation.force_transmissibility_eq_2_32(rr, zeta).tolist()
        trf_model += (rr**2 * np.abs(H)).tolist()
    zetas_pos = [z for z in cfg["zetas"]]
    at_sqrt2 = [float(derivation.transmissibility_eq_2_30(np.sqrt(2.0), z)) for z in zetas_pos]
    r_above = np.array(cfg["r_above"], dtype=float)
    grows = [bool(np.all(np.diff([derivation.transmissibility_eq_2_30(x, z) for z in sorted(zetas_pos)]) > 0))
             for x in r_above]
    values["transmissibility"] = {
        "eq_2_30": tr_formula,
        "model": {"value": tr_model, "note": (
            f"|x/y|(jω) of models.single_dof with (m, k) = ({m:g}, {k:g}) and c = 2ζ sqrt(km), ζ in {cfg['zetas']}, "
            f"r = ω/ω_n in {cfg['r_grid']} (r = 1 dropped for ζ = 0)")},
        "eq_2_32": trf_formula,
        "model_force": {"value": trf_model, "note": "transmitted force m|x''| over k|y| of the same model: r²|x/y|"},
        "at_sqrt2": at_sqrt2,
        "unity_at_sqrt2": {"value": bool(np.allclose(at_sqrt2, 1.0, rtol=0, atol=1e-12)), "note": (
            f"TR_d(√2) for ζ in {zetas_pos}: " + ", ".join(f"{v:.12g}" for v in at_sqrt2)
            + "; equal to 1 for every ζ, not only ζ = 0")},
        "grows_with_damping_above_sqrt2": {"value": grows, "note": f"TR_d increasing in ζ at r = {cfg['r_above']}"},
    }

    # ------------------------------------------------ §4.2: Lagrange and Newton
    A_lag, B_lag = derivation.state_space(derivation.lagrange(generic, h))
    A_new, B_new = derivation.state_space(derivation.newton(generic, h))
    G = models.physical_model(generic)
    A_mod, B_mod = np.asarray(G.A), np.asarray(G.B)
    eqs = {"eq_4_22": derivation.printed_eq_4_22(generic), "eq_4_31": derivation.printed_eq_4_31(generic),
           "eq_4_34": derivation.printed_eq_4_34(generic)}
    derivations: dict = {
        "lagrangian": {"value": flat_ab(A_lag, B_lag), "note": (
            "[A; B] (row by row) from finite differences of the energies eq. 4.2, 4.3, 4.14, 4.19 in eq. 4.1, "
            f"generic parameters {vars(generic)}; max |Lagrange - Newton| = "
            f"{max(np.abs(A_lag - A_new).max(), np.abs(B_lag - B_new).max()):.2g}")},
        "newton": {"value": flat_ab(A_new, B_new), "note": "[A; B] from Newton's force balance (eq. 4.30, 4.32 with eq. 2.1, 2.7)"},
        "eq_4_24_state_space": flat_ab(A_mod, B_mod),
    }
    for key, eom in eqs.items():
        A_p, B_p = derivation.state_space(eom)
        diff = differing_entries(A_p, B_p, A_new, B_new)
        derivations[key] = {"value": flat_ab(A_p, B_p), "note": (
            "agrees with the derivation entry by entry" if not diff
            else "differs from the derivation in " + "; ".join(diff) + " (printed vs derived)")}
    derivations["eq_4_24_note"] = {"value": bool(not differing_entries(A_mod, B_mod, A_lag, B_lag)),
                                   "note": "eq. 4.24/4.36 (qcar.science.models.physical_model) equals the Lagrangian result"}
    values["derivations"] = derivations

    # ------------------------------------------------ eq. 4.40
    zT = derivation.printed_z_T_eq_4_40(tuned)
    row = np.asarray(models.physical_model(tuned, outputs=[models.ACC_PLUS_DEFLECTION]).C)[0]
    values["eq_4_40"] = {
        "printed": zT,
        "model_row": {"value": row, "note": (
            f"x_s'' + (x_s - x_u) of eq. 4.24 with §4.3.2 parameters: C row {np.round(row, 6).tolist()}, "
            f"D = [0, 1/m_s]; eq. 4.40 prints {zT.tolist()} (the damping terms -c/m_s, c/m_s and the D term are "
            "dropped: it is the undamped model's row)")},
    }

    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    lines = [
        "# Chapter 2 and §4.2 formulas",
        "",
        f"* eq. 2.13: ζ_s = {z213:.6g}; eq. 2.9-2.11 and the eigenvalues: {zeta_eig:.6g} (§4.3.2 body values).",
        f"* eq. 2.27-2.28 with Appendix A ratios: printed {formula[0]:.6g}, {formula[1]:.6g}; "
        f"eigenvalues ω = {w_eig[0]:.6g}, {w_eig[1]:.6g} rad/s (ω² = {w_eig[0] ** 2:.6g}, {w_eig[1] ** 2:.6g}).",
        f"* eq. 2.30/2.32 against the 1-DOF frequency response: max difference "
        f"{np.max(np.abs(np.array(tr_formula) - tr_model)):.2g} / {np.max(np.abs(np.array(trf_formula) - trf_model)):.2g}.",
    ]
    for key in eqs:
        lines.append(f"* eq. {key[3:].replace('_', '.')}: {derivations[key]['note']}.")
    lines.append(f"* eq. 4.40: {values['eq_4_40']['model_row']['note']}.")
    text = "\n".join(lines)
    results.write_text(paths.result(NAME, ".md"), text)
    print(text)


if __name__ == "__main__":
    main()
