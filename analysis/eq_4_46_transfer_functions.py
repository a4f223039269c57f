"""Eq. 4.46-4.49: the tuned model's transfer functions, recomputed.

Each printed transfer function is compared with the channel it is labelled
as, computed from Appendix B (the tuned model the controller was designed
on).  To say where a mismatch comes from, every printed numerator is also
matched against every channel of the §4.2 model for the damping value its
denominator implies.

Appendix B prints four decimals, so each recomputed coefficient carries its
range over Appendix B's rounding set (``qcar.science.precision``); the printed
coefficients' own sets (typed: "0.3" stands for [0.25, 0.35]) come from the
transcription when the ledger compares them.

Writes results/eq_4_46_transfer_functions.json and .md.
"""

from __future__ import annotations

import numpy as np

from qcar.science import consistency, frf, models, precision, printed, printed_inputs, thesis

from qcar.repro import paths, results

NAME = "eq_4_46_transfer_functions"
SEED = 0
# Appendix B's entries are short decimals and the coefficients nearly affine in
# them over a four-decimal box: a lighter search than the default suffices.
SEARCH = {"n_samples": 128, "n_vertices": 64, "n_refine": 2, "refine_evaluations": 150}
LABELS = {"road_displacement": models.ROAD, "actuator_force": models.FORCE,
          "body_acceleration": models.ACCELERATION, "suspension_deflection": models.DEFLECTION}


def rel_mismatch(a: np.ndarray, b: np.ndarray) -> float:
    """Largest coefficient difference relative to the largest printed coefficient."""
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def spread(node: dict) -> str:
    """Each coefficient's range over the printed digits, short."""
    lo, hi = node["range"]
    return "[" + ", ".join(f"{a:.6g}" if a == b else f"{a:.6g}…{b:.6g}" for a, b in zip(lo, hi)) + "]"


def dominant(node: dict, index: int) -> str:
    """The entry with the largest share of one coefficient's spread."""
    top = node["dominant_entries"][index]
    return f"{top[0]['entry']} ({top[0]['share']:.0%})" if top else "nothing (constant)"


def main() -> None:
    tuned = models.QuarterCarParams.tuned()
    den_printed = np.array(thesis.value("transfer_functions.denominator"), dtype=float)
    c_implied = consistency.damping_from_denominator(den_printed, tuned)["from_s3"]
    app_b = models.appendix_b()
    # Same D convention as the appendix (D = 0) so that like is compared with like.
    implied = models.physical_model(tuned.replace(c=c_implied))
    implied = models.with_outputs(implied, implied.C, np.zeros_like(implied.D), implied.output_labels)

    values: dict = {"appendix_b_denominator": None, "c_implied_by_denominator": c_implied, "tf": {}}
    rs_b = printed.rounding_set("tuned", ("plant",))
    plant_of = lambda m: printed.members("tuned", m).evaluation_plant  # noqa: E731
    den_range = printed_inputs.array_range(lambda m: np.poly(m["appendix_b.plant.A"]), rs_b, seed=SEED, **SEARCH)
    rs_d = printed_inputs.rounding_set(["transfer_functions.denominator", *printed_inputs.TUNED_PARAMETERS.values()])
    c_range = precision.value_range(lambda m: consistency.damping_from_denominator(
        m["transfer_functions.denominator"], printed_inputs.tuned_params(m))["from_s3"], rs_d, seed=SEED)
    rows = []
    for key in ("TF11", "TF21", "TF12", "TF22"):
        entry = thesis.value(f"transfer_functions.{key}")
        out, inp = LABELS[entry["output"]], LABELS[entry["input"]]
        num_b, den_b = frf.tf_coefficients(app_b, out, inp)
        values["appendix_b_denominator"] = den_b
        num_range = printed_inputs.array_range(
            lambda m, o=out, i=inp: frf.tf_coefficients(plant_of(m), o, i)[0], rs_b, seed=SEED, **SEARCH)
        assert np.array_equal(np.asarray(num_range["value"]), num_b)
        num_printed = frf.pad(entry["numerator"], len(den_b))
        # Which channel of the c-implied model does the printed numerator belong to?
        matches = []
        for o in (models.ACCELERATION, models.DEFLECTION):
            for i in (models.ROAD, models.FORCE):
                n, _ = frf.tf_coefficients(implied, o, i)
                matches.append((rel_mismatch(n, num_printed), o, i))
        best = min(matches)
        n_best, _ = frf.tf_coefficients(implied, best[1], best[2])
        power = len(num_printed) - 1 - np.arange(len(num_printed))
        off = [f"s^{k}: printed {p:g}, model {q:.6g}" for k, p, q in zip(power, num_printed, n_best)
               if abs(p - q) > 1e-9 * max(np.max(np.abs(num_printed)), 1e-300)]
        # Strictly proper remainder of a channel with feed-through is what a D = 0 model prints.
        note = (f"labelled {inp} → {out}; Appendix B gives numerator {np.round(num_b, 6).tolist()}; "
                f"closest channel with c = {c_implied:.3g}: {best[2]} → {best[1]} (max coefficient mismatch {best[0]:.2g}"
                + (f"; differs at {'; '.join(off)})" if off else ", all coefficients equal)"))
        note += f"; over Appendix B's printed digits: {spread(num_range)}"
        values["tf"][key] = {
            "numerator_appendix_b": {**num_range, "note": note},
            "printed_numerator_padded": num_printed,
            "best_channel": {"output": best[1], "input": best[2], "mismatch": best[0]},
            "labelled_channel_mismatch_vs_appendix_b": rel_mismatch(num_b, num_printed),
        }
        rows.append([key, f"{inp} → {out}", str(entry["numerator"]), str(np.round(num_b, 4).tolist()),
                     f"{best[2]} → {best[1]}", f"{best[0]:.2g}"])
    assert np.allclose(den_range["value"], values["appendix_b_denominator"], rtol=1e-12, atol=0)
    values["appendix_b_denominator"] = {
        **den_range, "value": values["appendix_b_denominator"],
        "note": (f"det(sI - A) of Appendix B (c = 27); over its printed digits {spread(den_range)} (the s^3 and s^1 "
                 f"coefficients' spread from {dominant(den_range, 1)} and {dominant(den_range, 3)}); the printed "
                 f"denominator implies c = {c_implied:.6g} N s/m ({c_range.lo:.6g} to {c_range.hi:.6g} over its "
                 "typed digits and the §4.3.2 masses)"),
    }
    values["c_implied_by_denominator_range"] = {
        **{k: v for k, v in c_range.as_result().items() if k != "quantiles"},
        "note": "c from the s^3 coefficient (0.3 stands for [0.25, 0.35]) with the §4.3.2 masses (±0.5 kg)"}
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    text = (
        "# Eq. 4.46–4.49 against the tuned model\n\n"
        f"Printed denominator {den_printed.tolist()}; Appendix B: "
        f"{np.round(values['appendix_b_denominator']['value'], 6).tolist()}; the printed one implies c = {c_implied:.6g} N s/m.\n\n"
        + results.markdown_table(["eq.", "labelled channel", "printed numerator", "Appendix B numerator",
                                  f"best-matching channel (c = {c_implied:.3g})", "mismatch"], rows)
        + "\n"
    )
    results.write_text(paths.result(NAME, ".md"), text)
    print(text)


if __name__ == "__main__":
    main()
