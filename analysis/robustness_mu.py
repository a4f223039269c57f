"""Beyond the thesis: how robust is each controller to what the data allow the rig to be?

For every controller of the pipeline that reads the suspension deflection and
commands the force — the re-synthesised H∞ controllers of tab_5_synthesis, the
comfort-only design of the real-system stage, the §6.2 multi-objective,
static and first-order designs of tab_6_2_controller_comparison, and the
published Appendix A–C controllers — and for the nominals it is meant for
(its design model, and the rig stand-in fitted to Table 4.1), with the
uncertainty of :func:`qcar.repro.uncertainty.description`:

1. nominal stability of the loop with the physical model (the published
   controllers are skipped where it fails, and the result says so);
2. :func:`qcar.science.robust.stability`: upper and lower bounds on
   sup_ω μ over the parameter box, their gap and the robust stability
   margin k_m (every ‖δ‖∞ < k_m keeps the loop stable; the box is ‖δ‖∞ ≤ 1);
3. :func:`qcar.science.robust.worst_case_hinf`: the largest road → body
   acceleration H∞ norm found over the box;
4. the worst cases simulated.  The destabilising direction δ* is run on the
   linear model and on the MuJoCo rig (force limit and stroke stops lifted,
   so that a linear instability shows as one) on both sides of the
   boundary: beyond it, scaled until the predicted growth over a road test is
   at least ``params.yaml: robustness_mu.growth_factor``, and inside the
   certified margin, at half of it.  The first must diverge, the second not.
   The same δ beyond the boundary is also run on the rig as it is (137 N,
   stroke stops), which is what a lab would see.  The worst-norm parameters
   are checked by a stepped sine at the norm's peak frequency on the MuJoCo
   rig against the same sine at the nominal's peak: the measured gain must be
   larger; both §5.2 road tests at those parameters give the ISO 2631
   weighted RMS a rider would feel.

The μ upper bound is checked on SLICOT's published AB13MD example in the
tests (tests/test_mu.py); the stage records the same check.

Writes results/robustness_mu.json and figures/fig_6_2_robustness_mu.png (named like the report's other figures
of no thesis figure, by the section it belongs to, §6.2's future work; μ upper bound
against frequency per controller and nominal, the lower bound marked).
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any

import control as ct
import numpy as np

from qcar.sim import backends, parallel, roadtest, sweep
from qcar.sim.controller import DiscreteController

from qcar.science import iso2631, models, mu, norms, robust, uncertain, verify

from qcar.repro import paths, plotting, results, roadtests, standin, uncertainty

NAME = "robustness_mu"
FIGURE = "fig_6_2_robustness_mu"
SYNTHESIS_STAGE = "tab_5_synthesis"
REAL_SYSTEM_STAGE = "fig_5_22_to_5_27_real_system"
COMPARISON_STAGE = "tab_6_2_controller_comparison"

# SLICOT's documentation example for AB13MD and its published μ ("0.4174753408D+02").
AB13MD_ROWS = [[-1 + 6j, 2 - 3j, 3 + 8j, 3 + 8j, -5 - 9j, -6 + 2j],
               [4 + 2j, -2 + 5j, -6 - 7j, -4 + 11j, 8 - 7j, 12 - 1j],
               [5 - 4j, -4 - 8j, 1 - 3j, -6 + 14j, 2 - 5j, 4 + 16j]]
AB13MD_PUBLISHED = 41.74753408


def controllers() -> list[dict[str, Any]]:
    """Every controller analysed: key, label, where it comes from, the system and the nominals to test it on."""
    def syn(path: str, key: str) -> ct.StateSpace:
        return roadtests.saved_controller(SYNTHESIS_STAGE, path, key)

    def cmp(key: str) -> ct.StateSpace:
        return roadtests.saved_controller(COMPARISON_STAGE, f"controllers.{key}.controller", key)

    out = [
        ("resynthesised_physical_4_3_2", "H∞, §4.3.2 physical model", "tab_5_synthesis: physical_section_4_3_2",
         syn("physical_section_4_3_2.controller", "K_physical"), ("tuned", "fitted")),
        ("resynthesised_tuned", "H∞, Appendix B plant", "tab_5_synthesis: tuned",
         syn("tuned.controller", "K_tuned"), ("physical", "fitted")),
        ("resynthesised_mathematical", "H∞, Appendix A plant", "tab_5_synthesis: mathematical (its plant encodes no "
         "parameter set: the force column acts on one mass; taken as SI on the rig)",
         syn("mathematical.controller", "K_mathematical"), ("fitted",)),
        ("resynthesised_n4s4", "H∞ + pole region, N4S4 plant", "tab_5_synthesis: n4s4.region_design (N4S4 units "
         "taken as SI on the rig)", syn("n4s4.region_design.controller", "K_n4s4"), ("fitted",)),
        ("comfort_only", "H∞ comfort, fitted rig", f"{REAL_SYSTEM_STAGE}: designed_controller",
         roadtests.saved_controller(REAL_SYSTEM_STAGE, "designed_controller", "K_comfort"), ("fitted",)),
        ("multi_objective_full_order", "§6.2 multi-objective, full order", f"{COMPARISON_STAGE}",
         cmp("multi_objective_full_order"), ("fitted",)),
        ("static", "§6.2 static output feedback", f"{COMPARISON_STAGE} (qcar.science.loworder)", cmp("static"),
         ("fitted",)),
        ("first_order", "§6.2 first-order output feedback", f"{COMPARISON_STAGE} (qcar.science.loworder)",
         cmp("first_order"), ("fitted",)),
        ("published_appendix_a", "published, Appendix A", "Appendix A controller as printed",
         models.appendix_a_controller(), uncertainty.NOMINALS),
        ("published_appendix_b", "published, Appendix B", "Appendix B controller as printed",
         models.appendix_b_controller(), uncertainty.NOMINALS),
        ("published_appendix_c", "published, Appendix C", "Appendix C controller as printed (N4S4 units as SI)",
         models.appendix_c_controller(), uncertainty.NOMINALS),
    ]
    return [{"key": k, "label": lab, "source": src, "K": K, "nominals": list(noms)} for k, lab, src, K, noms in out]


def _physical(values: dict[str, float]) -> models.QuarterCarParams | None:
    """The parameters as a rig, or None if they are not physical (a mass ≤ 0, a stiffness ≤ 0, c < 0)."""
    try:
        p = models.QuarterCarParams(**values)
    except ValueError:
        return None
    return p if p.k_s > 0 and p.k_t > 0 else None


def _loop_abscissa(p: models.QuarterCarParams, K: ct.StateSpace) -> float:
    """Largest real part of the closed-loop poles on the physical model at p [1/s]."""
    box = uncertain.ParametricUncertainty(p, {})
    return robust.spectral_abscissa(robust.perturbed_loop(box, K, []))


def growth_rate(x: np.ndarray, fs: float, start_s: float, window_s: float, bound_m: float,
                floor_m: float) -> float | None:
    """Exponential rate of a response's envelope after ``start_s`` [1/s], from simulation alone (None: too short).

    The envelope is the peak |x| in consecutive windows, while it stays inside [floor_m, bound_m]:
    past the bound the MuJoCo rig's geometry stops being linear, below the floor a decaying motion
    reaches the simulation's resolution about its equilibrium.  The rate is the least-squares slope
    of the envelope's logarithm over the later half of those windows, where the dominant mode has taken over.
    """
    x = np.asarray(x, dtype=float)[int(round(start_s * fs)):]
    over = np.flatnonzero(~(np.abs(x) <= bound_m))   # also stops at a non-finite value
    x = x[:over[0]] if over.size else x
    n = int(round(window_s * fs))
    k = x.size // n
    peaks = np.max(np.abs(x[:k * n].reshape(k, n)), axis=1) if k else np.zeros(0)
    low = np.flatnonzero(peaks < floor_m)
    peaks = peaks[:low[0]] if low.size else peaks
    k = peaks.size
    if k < 4:
        return None
    t = (np.arange(k) + 0.5) * window_s
    half = slice(k // 2, k)
    return float(np.polyfit(t[half], np.log(peaks[half]), 1)[0])


def sampled_rate(q: models.QuarterCarParams, K: ct.StateSpace, fs: float) -> float:
    """fs · ln of the largest |eigenvalue| of the loop as the backends run it [1/s].

    The plant discretised exactly (zero-order hold on the force), the controller by Tustin
    (:meth:`qcar.sim.controller.DiscreteController.from_continuous`), u_k from y_k with no delay.
    """
    G = models.physical_model(q)
    Ad, Bd = models.zoh(G, 1.0 / fs)
    bF = Bd[:, [list(G.input_labels).index(models.FORCE)]]
    cy = np.asarray(G.C)[[list(G.output_labels).index(models.DEFLECTION)]]
    c = DiscreteController.from_continuous(K, 1.0 / fs)
    Ak, Bk, Ck, Dk = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (c.A, c.B, c.C, c.D))
    n = Ak.shape[0]
    top = np.hstack([Ad + bF @ Dk @ cy, bF @ Ck]) if n else Ad + bF @ Dk @ cy
    M = np.vstack([top, np.hstack([Bk @ cy, Ak])]) if n else top
    return float(fs * np.log(np.max(np.abs(np.linalg.eigvals(M)))))


def _unconstrained(cfg, p: dict[str, Any]):
    return dataclasses.replace(cfg, force_limit_N=float(p["unconstrained_force_limit_N"]),
                               stroke_m=float(p["unconstrained_stroke_m"]))


def _slowest_period_s(p: models.QuarterCarParams, K: ct.StateSpace) -> float:
    box = uncertain.ParametricUncertainty(p, {})
    lam = np.linalg.eigvals(np.asarray(robust.perturbed_loop(box, K, []).A))
    top = lam[np.argmax(lam.real)]
    return 2 * math.pi / abs(top.imag) if abs(top.imag) > 0 else 0.0


def confirm_destabilising(box, K: ct.StateSpace, st: robust.StabilityResult, road: np.ndarray, fs: float,
                          p: dict[str, Any]) -> dict[str, Any]:
    """δ* beyond the boundary and inside the certified margin: the growth rate measured in simulation.

    Each run is the §5.2 road profile, scaled by ``confirmation_road_scale`` so that a growing motion
    stays in the rig's linear range for longer, followed by a free tail (road at rest) long enough for
    the predicted growth ``growth_factor``.  The envelope's rate in the tail, on the linear model and
    on the MuJoCo rig with the force limit and stops lifted, is set against the rate of the loop as
    the backends run it (sampled, :func:`sampled_rate`); the continuous loop's rightmost pole is
    recorded beside it, and whether sampling changes the verdict.
    """
    d = np.asarray(st.worst_delta, dtype=float)
    norm = float(np.max(np.abs(d)))
    G = float(p["growth_factor"])
    max_tail = float(p["max_tail_s"])
    beyond = None
    for s in p["beyond_scales"]:
        q = _physical({n: getattr(box.nominal, n) * (1 + box.radii.get(n, 0.0) * s * d[box.names.index(n)])
                       for n in uncertain.PARAMETERS})
        if q is None:
            break
        beyond = (float(s), q, _loop_abscissa(q, K))
        if beyond[2] >= math.log(G) / max_tail:
            break
    if beyond is None or beyond[2] < math.log(G) / max_tail:
        why = ("δ* and its multiples leave the physical parameters (a mass, stiffness or the damping ≤ 0)"
               if beyond is None else
               f"the largest physical multiple tried ({beyond[0]:g} δ*) grows at only {beyond[2]:.3g} 1/s, "
               f"too slowly to multiply by {G:g} within {max_tail:g} s")
        return {"simulated": False, "note": why + ": confirmed by the eigenvalues only",
                **({} if beyond is None else {"beyond_scale": beyond[0], "beyond_abscissa_1_s": beyond[2]})}
    tail_s = math.log(G) / beyond[2]
    run = np.concatenate([road * float(p["confirmation_road_scale"]), np.zeros(int(round(tail_s * fs)))])
    inside = box.perturbed(list(0.5 * st.margin_lower / norm * d))
    out: dict[str, Any] = {"simulated": True, "beyond_scale": beyond[0], "beyond_parameters": vars(beyond[1]),
                           "inside_scale": 0.5 * st.margin_lower / norm, "inside_parameters": vars(inside),
                           "tail_s": tail_s, "road_scale": float(p["confirmation_road_scale"])}
    rtol = float(p["growth_rate_rtol"])
    bound = float(p["linear_range_m"])
    ok = []
    for label, q in (("beyond", beyond[1]), ("inside", inside)):
        a, a_s = _loop_abscissa(q, K), sampled_rate(q, K, fs)
        window = max(float(p["envelope_window_s"]), 2 * _slowest_period_s(q, K))
        lin = roadtest.run(backends.LinearBackend(models.physical_model(q), math.inf), run, fs, K, f"{label}_linear")
        mj = roadtest.run(backends.MujocoBackend(_unconstrained(standin.rig_config(q), p)), run, fs, K,
                          f"{label}_mujoco")
        floor = float(p["resolution_floor_m"])
        rates = {}
        for b, sig in (("linear", lin), ("mujoco_unconstrained", mj)):
            # the free tail, unless a fast growth reached the bound during the road profile already
            r = growth_rate(sig[models.DEFLECTION], fs, road.size / fs, window, bound, floor)
            rates[b] = r if r is not None else growth_rate(sig[models.DEFLECTION], fs, 0.0, window, bound, floor)
        if label == "beyond" or a_s >= 0:   # growing: at the sampled loop's rate
            agree = {b: r is not None and bool(abs(r - a_s) <= rtol * abs(a_s)) for b, r in rates.items()}
        else:                                # decaying: not growing (other modes blur the slowest one's rate)
            agree = {b: r is not None and bool(r < 0) for b, r in rates.items()}
        out[label] = {"abscissa_1_s": a, "sampled_rate_1_s": a_s, "measured_rate_1_s": rates,
                      "measured_agrees_with_sampled": agree, "sampling_keeps_the_verdict": bool((a < 0) == (a_s < 0)),
                      "envelope_window_s": window}
        ok += list(agree.values())
    rig_as_is = roadtest.run(backends.MujocoBackend(standin.rig_config(beyond[1]), sensors=standin.sensors()),
                             road, fs, K, "beyond_rig")
    out["beyond_on_the_rig"] = roadtest.metrics(rig_as_is, fs)
    out["confirmed"] = bool(all(ok) and out["beyond"]["sampled_rate_1_s"] > 0)
    return out


def confirm_worst_norm(box, K: ct.StateSpace, wc: robust.WorstCase, st_nominal_peak: float, roads: list,
                       fs: float, p: dict[str, Any]) -> dict[str, Any]:
    """The worst-norm parameters against the nominal: a sine at each one's peak, and both road tests."""
    worst = models.QuarterCarParams(**wc.parameters)
    ctrl = DiscreteController.from_continuous(K, 1.0 / fs)
    out: dict[str, Any] = {}
    for label, q, w in (("nominal", box.nominal, st_nominal_peak), ("worst", worst, wc.peak_frequency_rad_s)):
        a = _loop_abscissa(q, K)
        needed = max(float(p["sine_settle_s"]), float(p["settle_time_constants"]) / abs(a))
        settle = min(needed, float(p["sine_settle_max_s"]))
        be = backends.MujocoBackend(standin.rig_config(q))
        sw = sweep.stepped_sine(be, [w], amplitude_m=float(p["sine_amplitude_m"]), sample_rate_Hz=fs,
                                controller=ctrl, settle_s=settle)
        runs = []
        for road, _ in roads:
            sig = roadtest.run(backends.MujocoBackend(standin.rig_config(q), sensors=standin.sensors()), road, fs, K,
                               f"{label}_road")
            m = roadtest.metrics(sig, fs)
            if "aborted" not in sig:
                m["iso2631_weighted_rms_m_s2"] = iso2631.weighted_rms(sig[models.ACCELERATION], fs)
            runs.append(m)
        out[label] = {"parameters": vars(q), "peak_frequency_rad_s": w, "settle_s": settle,
                      "settled": bool(settle >= needed),
                      "measured_gain": sw["peak_gain"], "roads": runs}
    out["model_norm"] = {"nominal": wc.nominal, "worst": wc.value}
    out["measured_over_model"] = {"nominal": out["nominal"]["measured_gain"] / wc.nominal,
                                  "worst": out["worst"]["measured_gain"] / wc.value}
    out["settled"] = bool(out["nominal"]["settled"] and out["worst"]["settled"])
    # Unsettled (a closed-loop time constant beyond sine_settle_max_s / settle_time_constants): not judged.
    out["confirmed"] = (bool(out["worst"]["measured_gain"] > out["nominal"]["measured_gain"])
                        if out["settled"] else None)
    return out


def analyse(item: tuple[dict[str, Any], str]) -> dict[str, Any]:
    """One controller on one nominal: nominal stability, μ bounds, worst case, and their simulations."""
    c, nominal = item
    t0 = time.process_time()
    p = results.params(NAME)
    road_section = results.params("road_test")
    fs = float(road_section["sample_rate_Hz"])
    desc = uncertainty.description(nominal)
    box, K = desc.box, c["K"]
    a0 = _loop_abscissa(box.nominal, K)
    node: dict[str, Any] = {"controller": c["key"], "nominal": nominal, "order": int(K.nstates),
                            "nominal_abscissa_1_s": a0, "nominally_stable": bool(a0 < 0),
                            "radii": dict(box.radii)}
    # K(0) against the suspension spring: a controller with K(0) ≈ k_s cancels it (u = K y, y the deflection).
    k0 = float(np.real(np.asarray(ct.dcgain(K))))
    node["static_gain_N_m"] = k0 if math.isfinite(k0) else math.inf
    node["static_gain_over_k_s"] = node["static_gain_N_m"] / box.nominal.k_s
    if a0 >= 0:
        node["note"] = (f"{c['label']} on the {nominal} physical model: unstable at the nominal parameters "
                        f"(rightmost pole {a0:.4g} 1/s); μ says nothing about it")
        return node
    st = robust.stability(box, K, n_frequencies=int(p["n_frequencies"]), search_limit=float(p["search_limit"]),
                          lmi_points=int(p["lmi_points"]), seed=int(p["seed"]),
                          search_starts=int(p["search_starts"]))
    node["mu"] = {"upper": st.mu_upper, "upper_lmi": st.mu_upper_lmi, "lower": st.mu_lower,
                  "gap": st.mu_upper - st.mu_lower, "relative_gap": (st.mu_upper - st.mu_lower) / st.mu_upper,
                  "peak_frequency_rad_s": st.peak_frequency_rad_s, "margin_lower": st.margin_lower,
                  "margin_upper": st.margin_upper, "robustly_stable": st.robustly_stable,
                  "worst_delta": st.worst_delta, "worst_parameters": st.worst_parameters,
                  "worst_abscissa_1_s": st.worst_abscissa_1_s,
                  "frequencies_rad_s": st.frequencies_rad_s, "upper_grid": st.mu_upper_grid}
    tol = float(p["bracket_rtol"])
    node["mu"]["bracket"] = bool(st.mu_lower <= st.mu_upper * (1 + tol))
    if st.worst_parameters is not None:
        q = _physical(st.worst_parameters)
        node["mu"]["worst_physical"] = q is not None
        # An eigenvalue computation independent of the search: the physical model at δ*, or the LFT if non-physical.
        node["mu"]["worst_abscissa_physical_model_1_s"] = _loop_abscissa(q, K) if q is not None else None
    road, _ = roadtest.roads(road_section)[0]
    if st.worst_delta is not None:
        node["destabilising_simulation"] = confirm_destabilising(box, K, st, road, fs, p)
    nominal_peak = norms.hinf_norm(robust.perturbed_loop(box, K, [0.0] * len(box.names)),
                                          what="nominal loop").peak_frequency_rad_s
    wc = robust.worst_case_hinf(box, K, seed=int(p["seed"]), starts=int(p["worst_case_starts"]))
    node["worst_case_hinf"] = {"value": wc.value, "nominal": wc.nominal, "ratio": wc.value / wc.nominal,
                               "delta": wc.delta, "parameters": wc.parameters,
                               "peak_frequency_rad_s": None if wc.unstable else wc.peak_frequency_rad_s,
                               "unstable_in_box": wc.unstable}
    if not wc.unstable:
        node["worst_norm_simulation"] = confirm_worst_norm(box, K, wc, nominal_peak, roadtest.roads(road_section),
                                                           fs, p)
    print(f"{c['key']} on {nominal}: {time.process_time() - t0:.1f} s CPU", flush=True)
    return node


def published_example() -> dict[str, Any]:
    """μ's upper bound on SLICOT's published AB13MD example against its published value."""
    Z = np.array(AB13MD_ROWS * 2)
    s = mu.Structure.of(("real", 1), ("real", 1), ("complex", 2), ("complex", 1), ("complex", 1))
    ub = mu.upper_bound(Z, s).value
    lb = mu.lower_bound(Z, s, upper=ub).value
    return {"published": AB13MD_PUBLISHED, "upper": ub, "lower": lb,
            "relative_error": abs(ub - AB13MD_PUBLISHED) / AB13MD_PUBLISHED,
            "source": "SLICOT Reference, AB13MD documentation example ('0.4174753408D+02')"}


def figure(nodes: list[dict[str, Any]], labels: dict[str, str]) -> None:
    """μ's upper bound against frequency, one panel per nominal; ω = 0 is drawn at the left edge."""
    shown = [n for n in nodes if "mu" in n]
    noms = [nm for nm in uncertainty.NOMINALS if any(n["nominal"] == nm for n in shown)]
    fig, axes = plotting.figure(ncols=len(noms), figsize=(5.4 * len(noms), 5.6), squeeze=False, sharey=True)
    cmap = {k: f"C{i}" for i, k in enumerate(dict.fromkeys(n["controller"] for n in shown))}
    w_left = min(float(np.min(np.asarray(n["mu"]["frequencies_rad_s"])[1:])) for n in shown) / 3
    for ax, nm in zip(axes[0], noms):
        for n in (n for n in shown if n["nominal"] == nm):
            w = np.asarray(n["mu"]["frequencies_rad_s"])
            g = np.asarray(n["mu"]["upper_grid"])
            col = cmap[n["controller"]]
            ax.loglog(w[1:], g[1:], color=col, lw=1.3,
                      label=f"{labels[n['controller']]}: μ ∈ [{n['mu']['lower']:.3g}, {n['mu']['upper']:.3g}]")
            ax.plot([w_left], [g[0]], "<", color=col, ms=6)
            if n["mu"]["lower"] > 0:
                w_lo = n["mu"]["peak_frequency_rad_s"] or w_left
                ax.plot([w_lo], [n["mu"]["lower"]], "v", color=col, ms=8, mfc="none", mew=1.5)
        ax.axhline(1.0, color="0.3", ls="--", lw=1)
        ax.set_title(f"nominal: {nm}", fontsize=9)
        ax.set_xlabel("ω [rad/s]   (◀ at the left edge: ω = 0)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=1, frameon=False)
    for i, ax in enumerate(axes[0]):
        ax.set_ylabel("μ upper bound over the parameter box (dimensionless)" if i == 0 else "μ (dimensionless)")
    fig.suptitle("Robust stability over each nominal's uncertainty box: stable for the whole box where "
                 "μ < 1 at every ω (dashed); ▽ lower bound on sup μ from a destabilising δ", fontsize=9)
    fig.subplots_adjust(bottom=0.36, top=0.9, wspace=0.08)
    plotting.save(fig, paths.figure(FIGURE))


def main() -> None:
    p = results.params(NAME)
    ctrls = controllers()
    items = [(c, nm) for c in ctrls for nm in c["nominals"]]
    nodes = parallel.ordered_map(analyse, items)
    labels = {c["key"]: c["label"] for c in ctrls}
    per_controller: dict[str, Any] = {}
    for c in ctrls:
        per_controller[c["key"]] = {"label": c["label"], "source": c["source"], "order": int(c["K"].nstates),
                                    "nominals": {n["nominal"]: n for n in nodes if n["controller"] == c["key"]}}
    analysed = [n for n in nodes if "mu" in n]
    brackets = all(n["mu"]["bracket"] for n in analysed)
    destab = [n["destabilising_simulation"] for n in analysed if n.get("destabilising_simulation", {}).get("simulated")]
    destab_eig = [f"{n['controller']} on {n['nominal']}" for n in analysed
                  if "destabilising_simulation" in n and not n["destabilising_simulation"]["simulated"]]
    flips = sum(1 for d in destab for side in ("beyond", "inside") if not d[side]["sampling_keeps_the_verdict"])
    worst = [n["worst_norm_simulation"] for n in analysed
             if "worst_norm_simulation" in n and n["worst_norm_simulation"]["confirmed"] is not None]
    unsettled = sum(1 for n in analysed if n.get("worst_norm_simulation", {}).get("confirmed", False) is None)
    ex = published_example()
    # The passive rig over the same box: how much of a controller's worst case the rig's uncertainty sets.
    d_fit = uncertainty.description("fitted")
    passive = robust.worst_case_hinf(d_fit.box, ct.ss([], [], [], [[0.0]]), seed=int(p["seed"]),
                                     starts=int(p["worst_case_starts"]))
    rig_nodes = {n["controller"]: n for n in nodes if n["nominal"] == "fitted"}
    n4 = [rig_nodes[k] for k in ("published_appendix_c", "resynthesised_n4s4")]
    improves = [bool(n.get("mu", {}).get("robustly_stable")) and
                n.get("worst_case_hinf", {}).get("value", math.inf) < open_loop_norm() for n in n4]
    values = {
        "uncertainty": {nm: {"nominal": vars(d.nominal), "radii": dict(d.box.radii), "sources": d.sources}
                        for nm, d in ((nm, uncertainty.description(nm)) for nm in uncertainty.NOMINALS)},
        "controllers": per_controller,
        "published_example": ex,
        "open_loop": {"worst_case_hinf": {"value": passive.value, "nominal": passive.nominal,
                                          "ratio": passive.value / passive.nominal, "delta": passive.delta,
                                          "parameters": passive.parameters,
                                          "peak_frequency_rad_s": passive.peak_frequency_rad_s},
                      "note": "the passive rig (no controller) over the fitted box"},
        "checks": {
            "expected": {"value": True, "note": "what each check must give"},
            "bounds_bracket": {"value": bool(brackets and ex["relative_error"] <= float(p["bracket_rtol"])),
                               "note": f"lower ≤ upper (1 + {p['bracket_rtol']:g}) for the {len(analysed)} analysed "
                                       "loops, and the upper bound on SLICOT's published AB13MD example equals "
                                       f"{AB13MD_PUBLISHED} within that tolerance ({ex['upper']:.10g})"},
            "worst_cases_confirmed": {
                "value": bool(destab and worst and all(d["confirmed"] for d in destab)
                              and all(w["confirmed"] for w in worst)),
                "note": f"{sum(d['confirmed'] for d in destab)} of {len(destab)} destabilising directions simulated "
                        "grow beyond the boundary at the rate the sampled loop's eigenvalues give (within "
                        f"{p['growth_rate_rtol']:g} relative) and decay inside the certified margin, on the linear "
                        "model and on the MuJoCo rig with limit and stops lifted; sampling at the road test's rate "
                        f"changes the stability verdict for {flips} of them "
                        f"({len(destab_eig)} more confirmed on the eigenvalues only: {'; '.join(destab_eig)}); "
                        f"{sum(w['confirmed'] for w in worst)} of {len(worst)} worst-norm parameter sets give a "
                        "larger measured sine gain on the MuJoCo rig than the nominal "
                        f"({unsettled} more not judged: their loops settle slower than the sine allows)"},
        },
        "prediction_section_5_3": {
            "value": bool(any(improves)),
            "note": "PREDICTION from the data, not a measurement: whether an N4S4 controller (the published Appendix C "
                    "one, or the re-synthesised pole-region design, N4S4 units read as SI) is stable over the whole "
                    "box of the rig the Table 4.1 fit allows and keeps its worst-case norm below the open loop's: "
                    + "; ".join(f"{k}: " + (f"unstable at the fitted parameters (pole {n['nominal_abscissa_1_s']:.3g} 1/s)"
                                            if not n["nominally_stable"] else
                                            f"μ ≤ {n['mu']['upper']:.3g}, worst norm {n['worst_case_hinf']['value']:.4g}")
                                for k, n in zip(("Appendix C", "re-synthesised"), n4))},
    }
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})
    figure(nodes, labels)
    for n in nodes:
        m = n.get("mu")
        print(f"{n['controller']:30s} {n['nominal']:9s} stable={n['nominally_stable']!s:5s} " +
              (f"μ ∈ [{m['lower']:.4g}, {m['upper']:.4g}] k_m ≥ {m['margin_lower']:.3g}" if m else ""))


def open_loop_norm() -> float:
    """The fitted rig's open-loop road → body acceleration H∞ norm."""
    return float(verify.open_loop_norm(models.physical_model(standin.fitted_params()))["value"])


if __name__ == "__main__":
    main()
