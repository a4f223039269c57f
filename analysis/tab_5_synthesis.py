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
   |λ| < 150), and the resulting controller on the unfiltered model;
6. the ranges of γ* (Appendices A, B) and of the region design (N4S4) over
   the rounding set of the printed plant (qcar.science.printed), and the readings of
   the thesis's §5.2 closed-loop numbers they allow: optimal γ, or the
   printed loop's norm (ranges read from results/tab_5_hinf_norms.json).

γ* off the printed structure
----------------------------
The printed Appendix A and B plants put the two ends of each spring and
damper as one number with two signs (eq. 4.24: -c/m_s and c/m_s, c/m_u and
-c/m_u), and the performance row repeats A's sprung-mass row.  With those ties
the force → acceleration channel P12 keeps its imaginary-axis zeros (±44.7j
for Appendix A, the wheel-hop invariant point; ±1.83j for Appendix B) and the
road → deflection channel P21 its double zero at s = 0; these set γ*.  The
entry-wise rounding box also holds plants that break the ties; there the zeros
leave the axis, γ* drops, and for zeros moving left the infimum is reached only
with unbounded controller gains, so the bounded-variable LMI's value depends
on its bound.  Both sets are reported: the box (``range``) and the tied set
(``structured``).

Every controller is verified (closed loop stable, norm by two methods ≤ γ (1 + 1e-3),
region met) before it is reported or saved.

Writes results/tab_5_synthesis.json and results/tab_5_synthesis.md.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np

from qcar.science import lmi, models, norms, plant, precision, printed, printed_inputs, synthesis, thesis, verify

from qcar.repro import paths, results

NAME = "tab_5_synthesis"
SEED = 20150429          # the thesis's approval date; any fixed seed would do
NORMS_STAGE = "tab_5_hinf_norms"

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


def _box_point(box: precision.RoundingSet, m: dict[str, np.ndarray]) -> list[float]:
    """The point u of ``box`` whose member is ``m`` (``m`` must lie in the box)."""
    u = []
    for e in box.entries:
        x = float(m[e.block][e.index])
        u.append((x - e.nominal) / (e.hi - e.nominal) if x >= e.nominal else (x - e.nominal) / (e.nominal - e.lo))
    if np.any(np.abs(u) > 1 + 1e-9):
        raise ValueError("a tied member left the rounding box")
    return [float(np.clip(x, -1.0, 1.0)) for x in u]


def _gamma_of_member(key: str, bounds: list[float]) -> Callable[[dict], float]:
    """Member -> γ* of its singular problem (the verified achieved norm; largest LMI bound first)."""
    def fn(m: dict[str, np.ndarray]) -> float:
        P = plant.generalized_plant(printed.members(key, m).design_plant)
        errors = []
        for b in sorted(bounds, reverse=True):
            try:
                return lmi.hinf_lmi(P, 1, 1, bound=b).achieved_norm
            except synthesis.SynthesisError as exc:
                errors.append(f"bound {b:g}: {exc}")
        raise results.StageError(f"{key}: no verified controller for a rounding-set member ({'; '.join(errors)})")
    return fn


def _first_order_mismatch(r: precision.Range) -> float:
    """How far the first-order range's ends are from the attained ones, as a share of its width.

    The search evaluates the vertices the linear model points to; for an affine
    function those values are the first-order ends themselves, so a large
    mismatch shows the linear model (and its outer estimate) does not hold.
    """
    lo1, hi1 = r.first_order
    if not (math.isfinite(lo1) and math.isfinite(hi1)) or hi1 <= lo1:
        return math.inf
    return max(abs(lo1 - r.lo), abs(hi1 - r.hi)) / (hi1 - lo1)


def _range_node(r: precision.Range, rs: precision.RoundingSet, max_mismatch: float) -> dict[str, Any]:
    node = r.as_result()
    node["dim"] = rs.dim
    node["lo_at"], node["hi_at"] = r.lo_at.tolist(), r.hi_at.tolist()
    mismatch = _first_order_mismatch(r)
    node["first_order_mismatch"] = mismatch
    if mismatch > max_mismatch and "range_first_order" in node:
        # Not affine over the set: the linear model's range is no outer estimate; kept under another name.
        node["range_first_order_rejected"] = node.pop("range_first_order")
    return node


def gamma_ranges(key: str, p: dict) -> dict[str, Any]:
    """γ* over the entry-wise rounding box of the printed plant, and over the tied (eq. 4.24) set."""
    bounds = list(p["lmi_bounds"])
    search = {"n_vertices": 0, "n_refine": 0, "fd_step": p["range_fd_step"], "seed": SEED}
    box = printed.rounding_set(key, ("plant",))
    r = precision.value_range(_gamma_of_member(key, bounds), box, n_samples=p["range_samples"], **search)
    node = _range_node(r, box, p["first_order_max_mismatch"])
    node["parts"] = ["plant"]
    # The box's ends, re-solved with the smaller bound(s): a bound-limited end moves with the bound.
    node["bound_check"] = {
        end: {f"{b:g}": _gamma_of_member(key, [b])(box.at(u)) for b in sorted(bounds)}
        for end, u in (("lo", r.lo_at), ("hi", r.hi_at))}
    tied = printed.rounding_set(key, ("plant",), tied=True)
    rt = precision.value_range(_gamma_of_member(key, bounds), tied,
                               n_samples=p["range_samples_tied"], **search)
    st = _range_node(rt, tied, p["first_order_max_mismatch"])
    st["ties"] = [[f"{tb}[{ti[0]},{ti[1]}]", f"{sb}[{si[0]},{si[1]}]", sign] for tb, ti, sb, si, sign in printed.TIES[key]]
    # The tied extremes as points of the entry-wise box, so that they can be rebuilt with printed.rounding_set.
    for end, u in (("lo", rt.lo_at), ("hi", rt.hi_at)):
        st[f"{end}_at_box"] = _box_point(box, tied.at(u))
    node["structured"] = st
    # Tied members are members of the box too: the box's attained range covers theirs.
    node["search_range_box"] = list(node["range"])
    if st["range"][0] < node["range"][0]:
        node["range"][0], node["lo_at"] = st["range"][0], st["lo_at_box"]
    if st["range"][1] > node["range"][1]:
        node["range"][1], node["hi_at"] = st["range"][1], st["hi_at_box"]
    return node


def region_ranges(p: dict, region: verify.PoleRegion) -> dict[str, Any]:
    """The N4S4 region design over the printed filtered plant's rounding set (model and filter entries).

    One region design costs about a second, too much for a finite-difference
    gradient over 45 entries: the first-order vertices are those of two cheap
    proxies (the open-loop norms of the unfiltered model and of the filtered
    design plant), plus seeded uniform members.
    """
    rs = printed.rounding_set("n4s4", ("plant", "filter"))
    d = rs.dim
    cache: list[tuple[np.ndarray, float, bool]] = []

    def design(u: np.ndarray) -> tuple[float, bool]:
        M = printed.members("n4s4", rs.at(u))
        P = plant.generalized_plant(M.design_plant, performance=[models.FILTERED_ACCELERATION])
        rr = lmi.hinf_lmi(P, 1, 1, bound=p["lmi_bounds"][0], region=region)
        ev = verify.verify_loop(plant.generalized_plant(M.evaluation_plant), rr.K,
                                what="N4S4 region design on a rounding-set member")
        out = (float(ev["hinf"]), bool(region.contains(rr.closed_loop_poles)))
        cache.append((u, *out))
        return out

    proxies = {
        "unfiltered_open_loop": lambda M: printed.fast_peak(printed.open_loop(M.evaluation_plant)),
        "filtered_open_loop": lambda M: printed.fast_peak(printed.open_loop(M.design_plant)),
    }
    step = 1e-3
    points = [np.zeros(d)]
    for f in proxies.values():
        g = np.array([(f(printed.members("n4s4", rs.at(step * e))) - f(printed.members("n4s4", rs.at(-step * e))))
                      / (2 * step) for e in np.eye(d)])
        points += [np.sign(g), -np.sign(g)]
    points += list(rs.sample(np.random.default_rng(SEED), p["region_samples"]))
    for u in points:
        design(u)
    norms_ = np.array([c[1] for c in cache])
    met = [c[2] for c in cache]
    i_lo, i_hi = int(np.argmin(norms_)), int(np.argmax(norms_))
    samples = norms_[5:]
    return {
        "unfiltered_closed_loop_norm": {
            "value": float(norms_[0]), "range": [float(norms_[i_lo]), float(norms_[i_hi])],
            "quantiles": {k: float(np.quantile(samples, q)) for k, q in (("q05", 0.05), ("q50", 0.5), ("q95", 0.95))},
            "n_evaluations": len(cache), "dim": d, "parts": ["plant", "filter"],
            "lo_at": cache[i_lo][0].tolist(), "hi_at": cache[i_hi][0].tolist(),
            "search": "nominal, the ± first-order vertices of two proxies ("
                      + ", ".join(proxies) + f"), {p['region_samples']} seeded uniform members"},
        "in_region": {"value": met[0], "range": [min(met), max(met)], "fraction": float(np.mean(met[5:])),
                      "n_evaluations": len(cache)},
    }


def _inside(a: list[float], b: list[float]) -> bool:
    return b[0] <= a[0] and a[1] <= b[1]


def readings(out: dict[str, Any], tolgam: float) -> dict[str, Any]:
    """Which reading of the §5.2 closed-loop numbers the ranges allow: optimal γ, the printed loop's norm, both, neither.

    The printed loops' ranges come from the tab_5_hinf_norms stage.  The
    loop norm a stable member can have runs from that stage's smallest
    closed-loop norm to its largest peak gain over the set (a peak gain of
    a stable loop is its H∞ norm; unstable members have none).
    """
    hn = results.read_json(paths.result(NORMS_STAGE))["values"]
    f = results.as_float
    read: dict[str, Any] = {}
    for key in ("mathematical", "tuned"):
        ref = f"hinf_norms.{key}.closed_loop"
        t_set = list(precision.interval(str(thesis.printed(ref)), thesis.printed_format(ref)))
        g_set = [t_set[0] / (1 + tolgam), t_set[1]]
        g = out[key]["optimal_gamma"]
        box, tied = [f(x) for x in g["range"]], [f(x) for x in g["structured"]["range"]]
        cl, pg = hn[key]["closed_loop_hinf"], hn[key]["closed_loop_peak_gain"]
        zy = hn[key]["rounding_set"]["closed_loop_z_and_y"]["range"]
        loop = [f(cl["range"][0]), f(pg["range"][1])]
        fits_g, fits_loop = _inside(g_set, box), _inside(t_set, loop)
        reading = {(True, True): "both", (True, False): "optimal_gamma", (False, True): "loop_norm",
                   (False, False): "neither"}[(fits_g, fits_loop)]
        gap = (t_set[0] - loop[1]) / t_set[0] if t_set[0] > loop[1] else (loop[0] - t_set[1]) / t_set[1] if loop[0] > t_set[1] else 0.0
        read[key] = {
            "thesis_value": float(thesis.value(ref)), "thesis_set": t_set,
            "thesis_optimal_gamma_set": {
                "value": float(thesis.value(ref)), "range": g_set,
                "note": (f"the γ* that hinfsyn's printed level {thesis.value(ref)} allows: its bisection stops when "
                         f"(γ_u − γ_l)/γ_l ≤ TOLGAM = {tolgam:g} (§5.1.2 describes the rule; the default, not "
                         "checked against the 2015 release) and reports a level γ_u ≥ γ*, so γ* lies in "
                         "[printed/(1 + TOLGAM), printed]")},
            "optimal_gamma_range": box, "optimal_gamma_range_tied": tied,
            "fits_optimal_gamma": _inside(t_set, box), "fits_optimal_gamma_within_tolgam": fits_g,
            "fits_optimal_gamma_tied": _inside(t_set, tied), "fits_optimal_gamma_tied_within_tolgam": _inside(g_set, tied),
            "loop_norm_range": [f(x) for x in cl["range"]], "loop_stable_fraction": cl.get("fraction"),
            "loop_norm_stable_members_range": loop, "fits_loop_norm": fits_loop, "loop_norm_gap_rel": gap,
            "loop_norm_z_and_y_range": [f(x) for x in zy],
            # Unbounded only through unstable members (the z loop's stable norms stay finite): not decided here.
            "fits_loop_norm_z_and_y": (None if math.isinf(f(zy[1])) and math.isfinite(loop[1])
                                       else _inside(t_set, [f(x) for x in zy])),
            "reading": reading,
        }
        r = read[key]
        r["note"] = (
            f"thesis {r['thesis_value']:g}: optimal γ over the printed plant's digits "
            f"{box[0]:.6g} to {box[1]:.6g} (box), {tied[0]:.6g} to {tied[1]:.6g} with the eq. 4.24 ties "
            f"-> fits {'yes' if fits_g else 'no'} (γ* set {g_set[0]:.6g} to {g_set[1]:.6g}); the printed loop's "
            f"norm over the plant's and controller's digits {loop[0]:.6g} to "
            + ("∞" if math.isinf(loop[1]) else f"{loop[1]:.6g}")
            + f" for the {100 * (cl.get('fraction') or 0):.0f} % stable members (unstable members: ∞) -> fits "
            + ("yes" if fits_loop else f"no ({100 * gap:.2g} % outside, at the end of an inner estimate)")
            + (f" (road → [z; y]: from {f(zy[0]):.6g}, its stable members' upper end not computed)"
               if r["fits_loop_norm_z_and_y"] is None else "")
            + f"; reading: {reading}")
    return read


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
        entry["slicot_as_printed"] = {k: v for k, v in synthesis.slicot_hinfsyn(P, 1, 1, cpu_limit_s=p["cpu_limit_s"]).items()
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
                s = synthesis.slicot_hinfsyn(Pe, 1, 1, cpu_limit_s=p["cpu_limit_s"])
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
            raise results.StageError(f"{key}: no verified singular-problem controller")
        solved = [row for row in bounded if "achieved" in row]
        # The verified achieved norm is what a controller delivers; the LMI's γ is a certified bound above it.
        gamma_inf = min(row["achieved"] for row in solved)
        entry["optimal_gamma"] = {"value": gamma_inf, "note": f"{label}: smallest verified closed-loop norm of the "
                                  "singular (unregularised) problem, LMI with bounded variables; LMI bounds "
                                  + ", ".join(f"{r['gamma_lmi']:.6g} (bound {r['bound']:g})" for r in solved)}
        if printed.TIES.get(key):
            rng_node = gamma_ranges(key, p)
            entry["optimal_gamma"].update({k: v for k, v in rng_node.items() if k != "value"})
            st = rng_node["structured"]
            entry["optimal_gamma"]["note"] += (
                f"; over the printed plant's digits (entry by entry, {rng_node['dim']} entries) the value runs from "
                f"{rng_node['range'][0]:.6g} to {rng_node['range'][1]:.6g}, dominated by "
                + printed_inputs.dominant_text(rng_node)
                + "; members that break eq. 4.24's ties move the imaginary-axis zeros that set γ*, and where they "
                  "move left the infimum needs unbounded gain (the low end with bounds "
                + ", ".join(f"{b}: {v:.6g}" for b, v in rng_node["bound_check"]["lo"].items())
                + f"); with the ties kept ({st['dim']} free entries) {st['range'][0]:.6g} to {st['range'][1]:.6g}")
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
            rg = region_ranges(p, region)
            entry["region_design"]["unfiltered_closed_loop_norm"] = {
                **rg["unfiltered_closed_loop_norm"], "value": ev["hinf"],
                "note": (f"over the printed N4S4 model's and filter's digits the region design's unfiltered norm runs "
                         f"from {rg['unfiltered_closed_loop_norm']['range'][0]:.6g} to "
                         f"{rg['unfiltered_closed_loop_norm']['range'][1]:.6g} "
                         f"({rg['unfiltered_closed_loop_norm']['n_evaluations']} designs: "
                         f"{rg['unfiltered_closed_loop_norm']['search']})")}
            entry["region_design"]["in_region"] = {
                **rg["in_region"], "value": entry["region_design"]["in_region"],
                "note": f"poles in the region for {rg['in_region']['fraction']:.0%} of the uniform members designed"}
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
    out["riccati_lmi_max_rel_difference"] = {"value": agree, "note": "over every plant and ε; the replication's acceptance bound is 1 %"}
    out["riccati_lmi_expected_difference"] = 0.0
    out["readings"] = readings(out, float(p["hinfsyn_tolgam"]))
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
            f"{g_thesis:g} at the printed digits.  Over the rounding sets: {out['readings'][key]['note']}.")
    rd = out["n4s4"]["region_design"]
    un = rd["unfiltered_closed_loop_norm"]
    lines.append(f"- N4S4: with the §5.2.3 region the LMI design reaches γ = {rd['gamma_lmi']:.4g} on the filtered plant "
                 f"(achieved {rd['achieved']:.4g}), poles in the region: {rd['in_region']['value']}; on the unfiltered "
                 f"model this controller's loop has norm {un['value']:.4g} ({un['range'][0]:.4g} to {un['range'][1]:.4g} "
                 f"over the printed model's and filter's digits; thesis {thesis.value('hinf_norms.n4s4.closed_loop')} "
                 "with its own weights).")
    lines.append("- SB10AD (python-control's hinfsyn) fails on the plants as printed (D12, D21 rank tests) or does not "
                 "return (filtered N4S4, killed after the time limit); on the regularised plants its reported γ is not "
                 "a bound on what its controller achieves (columns above).")
    results.write_text(paths.result(NAME, ".md"), md + "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
