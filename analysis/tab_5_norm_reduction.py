"""§6.1 "Between the two, the performance of the N4S4 controller is higher": the thesis's own numbers compared.

"The two" are the tuned model's and the N4S4 controllers (the ones whose
control signals §6.1 finds within the actuator limits).  The thesis does not
say by what measure the N4S4 one performs better; the readings computed:

* norm reduction (the measure §5.2 reports): the closed- to open-loop ratio of
  the quoted road-to-acceleration H∞ norms, §5.2.2 and §5.2.3 (smaller is a
  larger reduction), with the mathematical model's §5.2.1 ratio beside them;
* closed-loop norm itself: 8.4951 against 18.6001 (not a meaningful
  comparison: the N4S4 model is in its DAQ's units, the tuned one in SI);
* speed of the dynamic response, §5.2.3's stated aim ("making the dynamic
  response faster"): the slowest closed-loop decay rate, -max Re λ, of each
  published controller on its model (Appendix B; Appendix C on the unfiltered
  N4S4 model, the loop the filter only observes).

Writes results/tab_5_norm_reduction.json.
"""

from __future__ import annotations

import math

import numpy as np

from qcar.science import models, norms, plant, precision, printed, printed_inputs, thesis

from qcar.repro import paths, results

NAME = "tab_5_norm_reduction"
KEYS = ("mathematical", "tuned", "n4s4")
# The closed-loop decay over the printed digits is searched exactly as the stage tab_5_hinf_norms searches
# its spectral abscissa (same set, function, seed and budgets), so the two stages report one range.
SEED = 20150429
SPECTRAL_SEARCH = {"n_samples": 512, "n_vertices": 128, "n_refine": 3, "refine_evaluations": 400}
RANGE_PARTS = {"tuned": ("plant", "controller"), "n4s4": ("plant", "filter", "controller")}


def loop_poles(model, controller) -> np.ndarray:
    """Closed-loop poles of u = K y on a model's road/force -> acceleration/deflection arrangement."""
    return norms.poles(plant.close_loop(model, controller))


def ratio_interval(key: str) -> tuple[float, float]:
    """Closed/open-loop ratio over the printed digits of the two quoted norms (exact interval arithmetic)."""
    cl = precision.interval(str(thesis.printed(f"hinf_norms.{key}.closed_loop")),
                            thesis.printed_format(f"hinf_norms.{key}.closed_loop"))
    ol = precision.interval(str(thesis.printed(f"hinf_norms.{key}.open_loop")),
                            thesis.printed_format(f"hinf_norms.{key}.open_loop"))
    if ol[0] <= 0:
        raise precision.PrecisionError(f"hinf_norms.{key}.open_loop: the printed norm's interval reaches 0")
    return cl[0] / ol[1], cl[1] / ol[0]


def below(a: tuple[float, float], b: tuple[float, float]) -> list[bool]:
    """[min, max] of ``x < y`` over independent x in ``a`` and y in ``b``."""
    return [bool(a[1] < b[0]), bool(a[0] < b[1])]


def spectral_abscissa_range(key: str) -> dict:
    """max Re λ of the published loop on its evaluation plant over the plant's and controller's printed digits."""
    return printed.design_range(
        key, RANGE_PARTS[key],
        lambda M: printed.spectral_abscissa(printed.closed_loop(M.evaluation_plant, M.controller)),
        seed=SEED, **SPECTRAL_SEARCH)


def main() -> None:
    values: dict = {}
    for key in KEYS:
        ol = float(thesis.value(f"hinf_norms.{key}.open_loop"))
        cl = float(thesis.value(f"hinf_norms.{key}.closed_loop"))
        values[key] = {"open_loop": ol, "closed_loop": cl, "ratio": cl / ol, "reduction_dB": 20 * math.log10(cl / ol),
                       "source": [thesis.source(f"hinf_norms.{key}.open_loop"),
                                  thesis.source(f"hinf_norms.{key}.closed_loop")]}
    rt, rn = values["tuned"]["ratio"], values["n4s4"]["ratio"]
    values["n4s4_reduction_ratio_smaller"] = {
        "value": bool(rn < rt),
        "note": f"closed/open-loop H∞ ratios from the thesis's numbers: N4S4 {rn:.4f} (§5.2.3), tuned {rt:.4f} "
                f"(§5.2.2), mathematical {values['mathematical']['ratio']:.4f} (§5.2.1); the N4S4 controller removes "
                f"{1 - rn:.1%} of the peak, the tuned one {1 - rt:.1%}"}
    iv = {k: ratio_interval(k) for k in KEYS}
    for k in KEYS:
        values[k]["ratio_range"] = list(iv[k])
    rng = below(iv["n4s4"], iv["tuned"])
    values["n4s4_reduction_ratio_smaller"]["range"] = rng
    values["n4s4_reduction_ratio_smaller"]["note"] += (
        f"; over the printed digits of the four norms the ratios lie in N4S4 [{iv['n4s4'][0]:.6f}, "
        f"{iv['n4s4'][1]:.6f}] and tuned [{iv['tuned'][0]:.6f}, {iv['tuned'][1]:.6f}] (exact interval "
        "arithmetic): " + ("the intervals are disjoint, so the verdict cannot flip" if rng[0] == rng[1]
                           else "the intervals overlap, so the print cannot decide"))
    values["n4s4_closed_loop_norm_smaller"] = {
        "value": bool(values["n4s4"]["closed_loop"] < values["tuned"]["closed_loop"]),
        "note": "absolute closed-loop norms, not comparable: the N4S4 model's signals are in its DAQ's units"}

    loops = {"tuned": (models.appendix_b(), models.appendix_b_controller(), "Appendix B model and controller"),
             "n4s4": (models.appendix_c_n4s4(), models.appendix_c_controller(),
                      "Appendix C controller on the unfiltered N4S4 model"),
             "n4s4_design_plant": (models.appendix_c_n4s4_filtered(), models.appendix_c_controller(),
                                   "Appendix C controller on the filtered plant it was designed on")}
    decay = {}
    for key, (G, K, label) in loops.items():
        p = loop_poles(G, K)
        decay[key] = -float(np.max(p.real))
        values[f"{key}_loop"] = {"label": label, "poles": [[z.real, z.imag] for z in p],
                                 "max_real_part": float(np.max(p.real)), "slowest_decay_rate_1_s": decay[key],
                                 "stable": bool(np.all(p.real < 0))}
    values["n4s4_loop_decays_faster"] = {
        "value": bool(decay["n4s4"] > decay["tuned"]),
        "note": f"slowest closed-loop decay rate -max Re λ: N4S4 {decay['n4s4']:.4g} 1/s "
                f"(on the filtered design plant {decay['n4s4_design_plant']:.4g}), tuned {decay['tuned']:.4g} 1/s"
                + (" (the tuned loop is unstable: it does not decay at all)" if decay["tuned"] < 0 else "")}
    sa = {k: spectral_abscissa_range(k) for k in RANGE_PARTS}
    for k in RANGE_PARTS:
        values[f"{k}_loop"]["max_real_part_rounding_set"] = sa[k]
    # n4s4 decays faster iff its max Re λ is below the tuned loop's; the two sets are independent
    speed = below(tuple(sa["n4s4"]["range"]), tuple(sa["tuned"]["range"]))
    # the search's ends are attained (an inner estimate); the linearised ends estimate from outside
    hull = {k: (min(sa[k]["range"][0], sa[k].get("range_first_order", sa[k]["range"])[0]),
                max(sa[k]["range"][1], sa[k].get("range_first_order", sa[k]["range"])[1])) for k in sa}
    if below(hull["n4s4"], hull["tuned"]) != speed:
        speed = [False, True]
    node = values["n4s4_loop_decays_faster"]
    node["range"] = speed
    lo_t, hi_t = sa["tuned"]["range"]
    lo_n, hi_n = sa["n4s4"]["range"]
    dom = {k: printed_inputs.dominant_text(sa[k]) for k in sa}
    node["note"] += (
        f"; over the printed digits max Re λ runs from {lo_t:.4g} to {hi_t:.4g} 1/s for the tuned loop "
        f"({'stable and unstable members' if lo_t < 0 <= hi_t else 'stable throughout' if hi_t < 0 else 'unstable throughout'}; "
        f"most from {dom['tuned']}) and from {lo_n:.4g} to {hi_n:.4g} 1/s for the N4S4 loop "
        f"({'stable throughout' if hi_n < 0 else 'not stable throughout'}; most from {dom['n4s4']}): "
        + (f"even the tuned set's fastest member decays at {-lo_t:.4g} 1/s, slower than the N4S4 set's slowest "
           f"{-hi_n:.4g} 1/s (also with the linearised ends, {hull['tuned'][0]:.4g} and {hull['n4s4'][1]:.4g} 1/s), "
           "so the verdict cannot flip" if speed[0] == speed[1] and speed[0]
           else "the two sets overlap, so the print cannot decide" if speed[0] != speed[1]
           else "the N4S4 loop is slower for every pair of members"))
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    for k in ("n4s4_reduction_ratio_smaller", "n4s4_closed_loop_norm_smaller", "n4s4_loop_decays_faster"):
        print(k, values[k])


if __name__ == "__main__":
    main()
