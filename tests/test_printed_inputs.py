"""Ranges over the typed thesis inputs (§4.3.2 parameters, eq. 4.46, Appendix A/B) and the verdicts they give.

References are closed forms over the rounding boxes (a ratio of two interval
quantities is extreme at the box's corners) and the ledger's own set
comparison; the stage helpers tested are the ones the stages run.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from qcar.repro import claims, paths

from qcar.sim import fit

from qcar.science import models, precision, printed_inputs as pi, thesis




@pytest.fixture(scope="module")
def params_set() -> precision.RoundingSet:
    return pi.rounding_set(pi.TUNED_PARAMETERS.values())


@pytest.fixture(scope="module")
def app_ab(load_stage):
    mod = load_stage("app_ab_model_consistency")
    return mod, mod.parameter_ranges(), mod.appendix_ranges()


def test_tuned_parameters_are_integers_standing_for_half_a_unit(params_set):
    assert params_set.dim == 5
    assert {(e.lo, e.hi) for e in params_set.entries} == {(19.5, 20.5), (9.5, 10.5), (99.5, 100.5)}
    assert pi.tuned_params(params_set.at(np.zeros(5))) == models.QuarterCarParams.tuned()
    top = pi.tuned_params(params_set.at(np.ones(5)))
    assert (top.m_s, top.m_u, top.k_s, top.k_t, top.c) == (20.5, 10.5, 100.5, 100.5, 20.5)


def test_range_of_eq_4_24_entries_is_the_analytic_one(params_set):
    r = pi.array_range(lambda m: np.asarray(models.physical_model(pi.tuned_params(m)).A), params_set)
    lo, hi = (np.array(x) for x in r["range"])
    # -c/m_s and k_t... entries are ratios of box coordinates: extreme at the corners.
    assert (lo[2, 2], hi[2, 2]) == pytest.approx((-20.5 / 19.5, -19.5 / 20.5), rel=1e-12)
    assert (lo[3, 1], hi[3, 1]) == pytest.approx((-201.0 / 9.5, -199.0 / 10.5), rel=1e-12)   # -(k_s+k_t)/m_u
    assert (lo[3, 2], hi[3, 2]) == pytest.approx((19.5 / 10.5, 20.5 / 9.5), rel=1e-12)       # c/m_u
    assert lo[0, 2] == hi[0, 2] == 1.0 and lo[0, 0] == hi[0, 0] == 0.0


def test_array_range_equals_separate_searches_and_shares_evaluations(params_set):
    fn = lambda m: [pi.tuned_params(m).k_s / pi.tuned_params(m).m_s, pi.tuned_params(m).c]  # noqa: E731
    r = pi.array_range(fn, params_set, seed=3, n_samples=32, n_vertices=16)
    for i in range(2):
        s = precision.value_range(lambda m, i=i: float(fn(m)[i]), params_set, seed=3, n_samples=32, n_vertices=16)
        assert (r["range"][0][i], r["range"][1][i]) == (s.lo, s.hi)
    assert r["range"][0][1] == 19.5 and r["range"][1][1] == 20.5
    assert r["dominant_entries"][1] == [{"entry": "tuned_parameters.c_N_s_m[0]", "share": pytest.approx(1.0)}]


def test_appendix_b_damping_is_27_over_its_digits_and_not_20(app_ab):
    _, _, ar = app_ab
    c = ar["c_appendix_b"]
    # c = (-A[3,3]) / B[3,2] with 1.3500 and 0.0500 each ±5e-5.
    assert (c.lo, c.hi) == pytest.approx((1.34995 / 0.05005, 1.35005 / 0.04995), rel=1e-9)
    assert precision.verdict_from_sets(precision.interval("20", "literal"), (c.lo, c.hi)) == "not_reproduced"


def test_eq_4_46_damping_range_and_exact_leading_coefficient(app_ab):
    assert thesis.exact_entries("transfer_functions.denominator") == [[0]]
    assert pi.rounding_set(["transfer_functions.denominator"]).dim == 4
    _, pr, _ = app_ab
    c = pr["c_eq_4_46_s3"]
    # c = d1 / (1/m_s + 1/m_u), d1 = "0.3" in [0.25, 0.35].
    assert (c.lo, c.hi) == pytest.approx((0.25 / (1 / 19.5 + 1 / 9.5), 0.35 / (1 / 20.5 + 1 / 10.5)), rel=1e-9)
    assert precision.verdict_from_sets((19.5, 20.5), (c.lo, c.hi)) == "not_reproduced"


def test_appendix_a_bu_verdict_depends_on_the_reading_of_minus_zero(app_ab):
    _, _, ar = app_ab
    lo, hi = ar["Bu"]["range"][0][3], ar["Bu"]["range"][1][3]
    # B_u(4) = -B_u(3) A[4,1] / (-A[3,1]): B_u(3) = "1" in [0.5, 1.5], 333.3 ± 0.05, 500 ± 0.5.
    assert (lo, hi) == pytest.approx((-1.5 * 333.35 / 499.5, -0.5 * 333.25 / 500.5), rel=1e-9)
    assert precision.interval("-0", "literal") == (0.0, 0.0)
    assert precision.verdict_from_sets((0.0, 0.0), (lo, hi)) == "not_reproduced"
    # Read as a negative number rounded to an integer, the printed precision cannot decide.
    assert precision.verdict_from_sets((-0.5, 0.0), (lo, hi)) == "inconclusive"


def test_appendix_a_bw_is_decided_by_the_typed_decimals(app_ab):
    _, _, ar = app_ab
    lo, hi = ar["Bw"]["range"][0][3], ar["Bw"]["range"][1][3]
    assert (lo, hi) == pytest.approx((2333.25 - 333.35, 2333.35 - 333.25), rel=1e-12)
    assert precision.verdict_from_sets(precision.interval("2000", "literal"), (lo, hi)) == "reproduced"


def test_natural_frequency_formula_is_decided_jointly(app_ab):
    _, pr, _ = app_ab
    for key in ("wn1", "wn2"):
        p = pr[key]
        assert p["joint_verdict"] == p["marginal_verdict"] == "not_reproduced"
        assert p["representation"] == "marginal"
        q_lo, q_hi = p["ratio"]["range"]
        assert q_hi < 1.0
    # At the printed digits (k_s = k_t) eq. 2.27 as printed is ω_n1²: the ratio there is 1/ω_n1.
    w1 = models.undamped_natural_frequencies(models.QuarterCarParams.tuned())[0]
    assert pr["wn1"]["ratio"]["value"] == pytest.approx(1.0 / w1, rel=1e-12)


def _verdict(thesis_node: dict, result_node: dict) -> str:
    claim = claims.Claim(id="t", source="s", statement="s", unit="-", kind="scalar", thesis_result="t",
                         stage="s", result="r", from_printed=True)
    return claims.printed_verdict(claim, thesis_node["value"], thesis_node, result_node)


def test_paired_range_identity_is_reproduced():
    rs = precision.RoundingSet({"k": (["100"], "literal", ()), "m": (["20"], "literal", ())})
    formula = lambda m: math.sqrt(m["k"][0] / m["m"][0])  # noqa: E731
    eigen = lambda m: float(np.max(np.linalg.eigvals([[0.0, 1.0], [-m["k"][0] / m["m"][0], 0.0]]).imag))  # noqa: E731
    p = pi.paired_range(formula, eigen, rs)
    assert p["joint_verdict"] == "reproduced"
    assert _verdict(p["thesis"], p["reproduced"]) == "reproduced"
    assert p["thesis"]["value"] == pytest.approx(math.sqrt(5.0), rel=1e-12)


def test_paired_range_correlated_offset_is_decided_though_the_ranges_overlap():
    rs = precision.RoundingSet({"a": ([["2.0", "3.0"]], "literal", ())})
    f = lambda m: float(m["a"][0, 0] * m["a"][0, 1])  # noqa: E731
    g = lambda m: 1.01 * f(m)  # noqa: E731
    p = pi.paired_range(f, g, rs)
    # Marginally 5.7525..6.2525 and 1.01 times that overlap; at every member g/f = 1.01.
    assert p["marginal_verdict"] == "inconclusive"
    assert p["joint_verdict"] == "not_reproduced" and p["representation"] == "joint"
    assert p["ratio"]["range"] == pytest.approx([1.01, 1.01], rel=1e-12)
    assert p["thesis"]["marginal_range"] == pytest.approx([1.95 * 2.95, 2.05 * 3.05], rel=1e-12)
    assert _verdict(p["thesis"], p["reproduced"]) == "not_reproduced"


def test_paired_range_refuses_a_thesis_quantity_that_vanishes():
    rs = precision.RoundingSet({"a": (["0.1"], "literal", ())})
    with pytest.raises(precision.PrecisionError, match="changes sign"):
        pi.paired_range(lambda m: m["a"][0] - 0.1, lambda m: 1.0, rs)


def test_blocks_name_a_bad_path():
    with pytest.raises(thesis.ThesisKeyError, match="tuned_parameters.m_x"):
        pi.rounding_set(["tuned_parameters.m_x"])
    with pytest.raises(precision.PrecisionError, match="block of entries"):
        pi.rounding_set(["tuned_parameters"])


def test_sine_test_range_follows_the_transient_not_the_steady_state(load_stage):
    mod = load_stage("fig_4_6_sine_test_rig")
    w = np.array([3.0, 81.0])
    duration, fs = float(thesis.value("sine_test.duration_s")), 200.0
    r = mod.tuned_ratio_range(w, duration, fs, seed=0)
    lin0, lo, hi = (np.asarray(x) for x in (r["value"], *r["range"]))
    assert np.all(lo <= lin0) and np.all(lin0 <= hi)
    assert lin0 == pytest.approx(fit.sine_test_ratios(models.QuarterCarParams.tuned(), w, duration_s=duration,
                                                       sample_rate_Hz=fs), rel=1e-12)
    rs = pi.rounding_set(pi.TUNED_PARAMETERS.values())
    ss = pi.array_range(lambda m: fit.transmissibility(pi.tuned_params(m), w), rs)
    ss0, ss_lo, ss_hi = (np.asarray(x) for x in (ss["value"], *ss["range"]))
    # At 81 rad/s the 9 s ratio is the start-up transient's, which moves less with c than the steady state.
    assert (hi[1] - lo[1]) / lin0[1] < 0.5 * (ss_hi[1] - ss_lo[1]) / ss0[1]


def test_ledger_claims_of_these_stages_carry_ranges_not_rounding_tolerances():
    ids = {"appendix_b.A_from_parameters", "appendix_b.B_from_parameters", "appendix_b.C_from_parameters",
           "appendix_b.D_from_parameters", "damping.appendix_b", "damping.eq_4_46", "appendix_a.Bu_consistent",
           "appendix_a.C1_consistent", "appendix_a.Bw_consistent", "eq_2_27.first_natural_frequency",
           "eq_2_28.second_natural_frequency", "damping_ratio.tuned_model", "eq_4_46.denominator", "eq_4_46.TF11",
           "eq_4_47.TF21", "eq_4_48.TF12", "eq_4_49.TF22", "eq_2_27.appendix_a_first_natural_frequency",
           "eq_2_28.appendix_a_second_natural_frequency", "table_4_1.rig_tuned"}
    found = {c.id: c for c in claims.load(paths.CLAIMS_YAML) if c.id in ids}
    assert set(found) == ids
    for c in found.values():
        assert c.from_printed, c.id
        # Only the measured-vs-model comparison keeps a tolerance.
        assert bool(c.tolerance) == (c.id == "table_4_1.rig_tuned"), c.id
