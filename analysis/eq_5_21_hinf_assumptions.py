"""§5.1.2: the assumptions the thesis says must hold for the Riccati H∞ solution (before eq. 5.21), per Appendix plant.

For each published plant (Appendix A, B, and C's filtered N4S4 plant, the one
its controller was designed on), arranged as P: [road; force] -> [z; deflection],
qcar.science.synthesis.section_5_1_2_assumptions checks the five bullets of §5.1.2:
stabilisability/detectability through u and y, and through w and z; D12'D12
and D21D21' of full rank; and the two jω-axis rank conditions (decided from the
invariant zeros, listed for P12 and P21).

Writes results/eq_5_21_hinf_assumptions.json.
"""

from __future__ import annotations

import math

import numpy as np

from qcar.science import models, plant, precision, printed, synthesis

from qcar.repro import paths, results

NAME = "eq_5_21_hinf_assumptions"
SEED = 0
N_SAMPLES, N_VERTICES = 160, 64     # members on which the five bullets are evaluated in full
SEARCH = {"n_samples": 128, "n_vertices": 32, "n_refine": 2, "refine_evaluations": 200}
# the printed parts that make up each plant (Appendix C's filtered plant: the N4S4 model and the filter)
PARTS = {"mathematical": ("plant",), "tuned": ("plant",), "n4s4": ("plant", "filter")}
PLANTS = {
    "mathematical": ("Appendix A", lambda: plant.generalized_plant(models.appendix_a())),
    "tuned": ("Appendix B", lambda: plant.generalized_plant(models.appendix_b())),
    "n4s4": ("Appendix C, filtered N4S4 plant",
             lambda: plant.generalized_plant(models.appendix_c_n4s4_filtered(), performance=[models.FILTERED_ACCELERATION])),
}


def _zeros(z: list) -> str:
    # a multiple zero at s = 0 comes back split by ~1e-8: print it as the 0 it is
    return ", ".join("0" if abs(complex(re, im)) < 1e-5 else f"{im:+.4g}j" if abs(re) < 1e-9 else f"{re:.3g}{im:+.4g}j"
                     for re, im in z) or "none"


def member_plant(key: str, m: dict):
    """The generalized plant of a rounding-set member, arranged as :data:`PLANTS` arranges the printed one."""
    G = printed.members(key, m).design_plant
    if key == "n4s4":
        return plant.generalized_plant(G, performance=[models.FILTERED_ACCELERATION])
    return plant.generalized_plant(G)


def axis_distance(P, which: str) -> float:
    """Smallest |Re z| over the finite invariant zeros of P12 or P21, in units of the on-axis tolerance.

    ``synthesis`` puts a zero on the jω axis when ``|Re z| <= AXIS_ZERO_RTOL max(||A||, 1)``; this is |Re z|
    of the zero nearest the axis divided by that tolerance, so the bullet fails exactly where it is <= 1.
    """
    m = synthesis.partition(P, 1, 1)
    B, C, D = (m["B2"], m["C1"], m["D12"]) if which == "P12" else (m["B1"], m["C2"], m["D21"])
    z = synthesis.invariant_zeros(m["A"], B, C, D)
    tol = synthesis.AXIS_ZERO_RTOL * max(np.linalg.norm(m["A"]), 1.0)
    return float(np.min(np.abs(z.real)) / tol) if z.size else math.inf


def nearest_zero_re(P, which: str) -> float:
    """Re z (signed) of the finite invariant zero of P12 or P21 nearest the jω axis."""
    m = synthesis.partition(P, 1, 1)
    B, C, D = (m["B2"], m["C1"], m["D12"]) if which == "P12" else (m["B1"], m["C2"], m["D21"])
    z = synthesis.invariant_zeros(m["A"], B, C, D)
    return float(z[np.argmin(np.abs(z.real))].real) if z.size else math.nan


def bullet_ranges(key: str, names: list[str]) -> dict:
    """Each bullet over the plant's rounding set: on sampled members and vertices, with proofs where one exists.

    * bullets 1-2: if A is stable for every member found (its spectral abscissa's range, with the linearised
      ends, below 0), every pair is stabilisable and detectable;
    * bullet 3: D12 and D21 are printed as bare zeros, which are exact, so their rank is that of the print;
    * bullets 4-5: the distance of the nearest zero of P12 / P21 from the axis (in units of the on-axis
      tolerance) is bounded over the set; members on both sides of 1 make the bullet both hold and fail.
    """
    rs = printed.rounding_set(key, PARTS[key])
    rng = np.random.default_rng(SEED)
    pts = [np.zeros(rs.dim)] + list(rs.sample(rng, N_SAMPLES)) + [rng.choice([-1.0, 1.0], size=rs.dim)
                                                                  for _ in range(N_VERTICES)]
    evaluated = np.array([synthesis.section_5_1_2_assumptions(member_plant(key, rs.at(u)), 1, 1)["bullets"]
                          for u in pts], dtype=bool)
    lo, hi = evaluated.min(axis=0).tolist(), evaluated.max(axis=0).tolist()
    frac = evaluated[1:1 + N_SAMPLES].mean(axis=0).tolist()
    sa = precision.value_range(lambda m: float(np.max(np.linalg.eigvals(member_plant(key, m).A).real)), rs,
                               seed=SEED, **SEARCH)
    stable_all = max(sa.hi, sa.first_order[1] if math.isfinite(sa.first_order[1]) else sa.hi) < 0
    if stable_all:
        lo[0] = lo[1] = hi[0] = hi[1] = True
    zeros = {}
    for k, which in ((3, "P12"), (4, "P21")):
        r = precision.value_range(lambda m, w=which: axis_distance(member_plant(key, m), w), rs, seed=SEED, **SEARCH)
        zeros[which] = {"range_in_tolerances": [r.lo, r.hi], "nominal_in_tolerances": r.nominal,
                        "dominant_entries": [{"entry": n, "share": sh} for n, sh in r.dominant[:3]],
                        "tolerance": synthesis.AXIS_ZERO_RTOL * max(np.linalg.norm(member_plant(key, rs.at(
                            np.zeros(rs.dim))).A), 1.0)}
        zeros[which]["range_re"] = [x * zeros[which]["tolerance"] for x in (r.lo, r.hi)]
        sr = precision.value_range(lambda m, w=which: nearest_zero_re(member_plant(key, m), w), rs, seed=SEED, **SEARCH)
        # Re z of the nearest zero taking both signs: the zeros move continuously, so some member has one on the axis
        zeros[which]["nearest_re_signed_range"] = [sr.lo, sr.hi]
        if r.lo <= 1.0:          # a member with a zero on the axis: the bullet fails there
            lo[k] = False
        if r.hi > 1.0 and evaluated[:, k].any():
            hi[k] = True
    status = ["all" if a else "none" if not b else "some" for a, b in zip(lo, hi)]
    return {"range": [lo, hi], "holds_for": dict(zip(names, status)), "sampled_fraction": dict(zip(names, frac)),
            "n_members_evaluated": len(pts), "dim": rs.dim, "parts": list(PARTS[key]),
            "plant_spectral_abscissa": {"range": [sa.lo, sa.hi], "range_first_order": list(sa.first_order)},
            "bullets_1_2_proved_by_stable_A": bool(stable_all), "axis_zeros": zeros}


def main() -> None:
    values: dict = {}
    for key, (label, make) in PLANTS.items():
        r = synthesis.section_5_1_2_assumptions(make(), nmeas=1, ncon=1)
        ev = r["evidence"]
        failed = [n for n, ok in zip(r["names"], r["bullets"]) if not ok]
        note = (f"{label}: bullets [{', '.join(r['names'])}]; failed: {', '.join(failed) or 'none'}; "
                f"D12 singular values {ev['D12_singular_values']}, D21 {ev['D21_singular_values']}; "
                f"jω-axis zeros of P12: {_zeros(ev.get('P12_zeros_on_axis', []))}, of P21: "
                f"{_zeros(ev.get('P21_zeros_on_axis', []))}")
        disagree = [k for k in ("P12", "P21") if not ev[f"{k}_methods_agree"]]
        if disagree:
            note += (f"; check_assumptions and the listed invariant zeros disagree on {', '.join(disagree)} "
                     "(the condition is taken to fail)")
        br = bullet_ranges(key, r["names"])
        z12, z21 = br["axis_zeros"]["P12"], br["axis_zeros"]["P21"]
        note += (f"; over the printed digits of the {' and '.join(br['parts'])} ({br['dim']} entries; "
                 f"{br['n_members_evaluated']} members evaluated in full, seeded samples and vertices): bullets hold for "
                 + ", ".join(f"{n} {s}" for n, s in br["holds_for"].items())
                 + (" (bullets 1-2 for every member: A is stable throughout, max Re λ up to "
                    f"{br['plant_spectral_abscissa']['range'][1]:.4g})" if br["bullets_1_2_proved_by_stable_A"] else "")
                 + "; D12 and D21 are exact zeros, so bullet 3 cannot change; the zero nearest the jω axis has |Re z| "
                 f"{z12['range_re'][0]:.3g} to {z12['range_re'][1]:.3g} for P12 (most from "
                 f"{', '.join(d['entry'] for d in z12['dominant_entries'][:2]) or 'none'}) and {z21['range_re'][0]:.3g} to "
                 f"{z21['range_re'][1]:.3g} for P21 (most from "
                 f"{', '.join(d['entry'] for d in z21['dominant_entries'][:2]) or 'none'}), against the on-axis "
                 f"tolerance {z12['tolerance']:.2g}"
                 + "".join(f"; the {w} zero nearest the axis has Re z from {z['nearest_re_signed_range'][0]:.3g} to "
                           f"{z['nearest_re_signed_range'][1]:.3g}: it crosses the axis inside the set"
                           for w, z in (("P12", z12), ("P21", z21))
                           if z["nearest_re_signed_range"][0] < 0 < z["nearest_re_signed_range"][1]))
        values[key] = {"label": label, "bullets": {"value": r["bullets"], "range": br["range"], "note": note},
                       "rounding_set": br, "names": r["names"],
                       "checks": r["checks"], "evidence": ev, "all_hold": all(r["bullets"])}
        print(key, r["bullets"], note)
    results.write_json(paths.result(NAME), {"stage": NAME, "values": values})


if __name__ == "__main__":
    main()
