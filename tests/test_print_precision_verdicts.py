"""Verdicts over the printed digits: Table 4.1's maximum and the tuned peak, Table 4.2's orderings, §5.1.2's zeros.

References are independent of the stage code: interval orderings worked by
hand, a brute-force grid over the corners of the §4.3.2 parameter box, and the
closed-form zeros of Appendix A's P12 and P21 (quadratics read off the
structure of eq. 4.24).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from qcar.science import models, precision, printed, printed_inputs as pi, synthesis, thesis




# ---------------------------------------------------------------- Table 4.1 and the tuned peak

@pytest.fixture(scope="module")
def sine(load_stage):
    return load_stage("fig_4_6_sine_test")


def test_table_4_1_argmax_is_decided_at_3_rad_s(sine):
    w = np.array(thesis.value("sine_test.table_4_1.frequency_rad_s"), dtype=float)
    r = sine.table_argmax_range(w)
    # by hand: 1.3240 -> [1.32395, 1.32405], next largest 1.2881 -> [1.28805, 1.28815]: disjoint
    assert r["range"] == [3.0, 3.0] and r["decided"]
    assert r["top_two_gap"] == pytest.approx(1.3240 - 1.2881)
    assert r["rounding_width"] == pytest.approx(1e-4)
    # independent: uniform members of the ratios' box never move the maximum
    rs = pi.rounding_set([sine.RATIO])
    rng = np.random.default_rng(1)
    assert all(int(np.argmax(np.ravel(rs.at(u)[sine.RATIO]))) == 0 for u in rs.sample(rng, 500))


def test_xs_ratio_matches_the_state_space_response(sine):
    from qcar.science import frf
    w = np.linspace(0.5, 90.0, 301)
    G = models.appendix_b()
    ref = np.abs(frf.response(models.body_displacement(G), w, models.BODY_DISPLACEMENT, models.ROAD))
    np.testing.assert_allclose(sine.xs_ratio(G.A, np.asarray(G.B)[:, 0], w), ref, rtol=1e-10)


def _grid_peak(p: models.QuarterCarParams, w: np.ndarray) -> float:
    G = models.physical_model(p)
    A, b = np.asarray(G.A, dtype=float), np.asarray(G.B, dtype=float)[:, 0]
    mag = [abs(np.linalg.solve(1j * x * np.eye(4) - A, b)[0]) for x in w]
    return float(w[int(np.argmax(mag))])


def test_tuned_peak_range_matches_brute_force_corners(sine):
    w = np.linspace(0.5, 90.0, 2000)
    r = sine.peak_ranges(w)["section_4_3_2_parameters"]
    fine = np.linspace(1.3, 1.7, 8001)          # 5e-5 rad/s spacing, brackets every corner's peak
    nominal = models.QuarterCarParams.tuned()
    corners = []
    for signs in itertools.product((-0.5, 0.5), repeat=5):
        p = models.QuarterCarParams(**{k: getattr(nominal, k) + s for k, s in zip(pi.TUNED_PARAMETERS, signs)})
        corners.append(_grid_peak(p, fine))
    assert min(corners) > fine[0] and max(corners) < fine[-1]
    # the peak frequency is monotone in each parameter, so the corners are its extremes
    assert r.lo == pytest.approx(min(corners), abs=1e-4)
    assert r.hi == pytest.approx(max(corners), abs=1e-4)
    assert r.hi < float(thesis.value("sine_test.band_rad_s")[0])


# ---------------------------------------------------------------- Table 4.2 orderings

@pytest.fixture(scope="module")
def comparison(load_stage):
    return load_stage("fig_4_3_to_4_15_model_comparison")


def test_table_4_2_intervals_by_hand(comparison):
    # 0.84 -> [0.835, 0.845] and 1.611 -> [1.6105, 1.6115]: ordered, tuned below for every member
    assert comparison._printed_interval("table_4_2.tuned.body_acceleration") == pytest.approx((0.835, 0.845))
    assert comparison._printed_interval("table_4_2.mathematical.body_acceleration") == pytest.approx((1.6105, 1.6115))
    assert comparison.strictly_below((0.835, 0.845), (1.6105, 1.6115)) == [True, True]
    # overlapping intervals: both outcomes occur; reversed: never
    assert comparison.strictly_below((0.835, 0.845), (0.84, 0.85)) == [False, True]
    assert comparison.strictly_below((1.6105, 1.6115), (0.835, 0.845)) == [False, False]
    # 0.00547 -> [0.005465, 0.005475] below 0.11271 -> [0.112705, 0.112715] below 0.29725 -> [0.297245, 0.297255]
    assert comparison.descending_chain((0.297245, 0.297255), (0.112705, 0.112715), (0.005465, 0.005475)) == [True, True]
    assert comparison.descending_chain((1.0, 2.0), (1.5, 2.5), (0.0, 1.0)) == [False, True]
    assert comparison.descending_chain((1.0, 2.0), (2.5, 3.0), (0.0, 1.0)) == [False, False]


def test_table_4_2_nodes_carry_the_hand_ranges(comparison):
    t = comparison.thesis_table_checks()
    assert t["tuned_below_mathematical"]["range"] == [[True, True], [True, True]]
    assert t["ranking"]["range"] == [[True, True], [True, True]]
    # smallest acceleration gap: 1.6105 - 0.845
    assert t["ranking"]["gaps"]["acceleration"][0] == pytest.approx(0.7655)


# ---------------------------------------------------------------- §5.1.2: zeros of P12 and P21

@pytest.fixture(scope="module")
def assumptions(load_stage):
    return load_stage("eq_5_21_hinf_assumptions")


def _a_entries(m: dict) -> tuple[np.ndarray, float, float]:
    pre = "appendix_a.plant."
    return m[pre + "A"], float(m[pre + "C1"][0, 0]), float(m[pre + "C1"][0, 1])


def _sorted(z: np.ndarray) -> np.ndarray:
    # by imaginary then real part; sort_complex orders by the real part first, which round-off reorders
    z = np.asarray(z, dtype=complex)
    return z[np.lexsort((z.real, np.round(z.imag, 6)))]


def test_appendix_a_zeros_are_the_structural_quadratics(assumptions):
    rs = printed.rounding_set("mathematical", ("plant",))
    rng = np.random.default_rng(3)
    for u in list(rs.sample(rng, 5)) + [np.ones(rs.dim), -np.ones(rs.dim)]:
        m = rs.at(u)
        A, c1, c2 = _a_entries(m)
        P = assumptions.member_plant("mathematical", m)
        parts = synthesis.partition(P, 1, 1)
        # u -> z = c1 x_s + c2 x_u, force on the v_s row: zeros of c1 s² + (c2 a43 - c1 a44) s + (c2 a41 - c1 a42)
        z12 = np.roots([c1, c2 * A[3, 2] - c1 * A[3, 3], c2 * A[3, 0] - c1 * A[3, 1]])
        got12 = synthesis.invariant_zeros(parts["A"], parts["B2"], parts["C1"], parts["D12"])
        np.testing.assert_allclose(_sorted(got12), _sorted(z12), rtol=1e-7, atol=1e-7)
        # road -> deflection x_s - x_u, road on the v_u row: zeros of s² - (a33 + a34) s - (a31 + a32)
        z21 = np.roots([1.0, -(A[2, 2] + A[2, 3]), -(A[2, 0] + A[2, 1])])
        got21 = synthesis.invariant_zeros(parts["A"], parts["B1"], parts["C2"], parts["D21"])
        np.testing.assert_allclose(_sorted(got21), _sorted(z21), rtol=1e-6, atol=1e-6)


def test_appendix_a_p12_zero_range_matches_corners(assumptions):
    rs = printed.rounding_set("mathematical", ("plant",))
    r = precision.value_range(lambda m: assumptions.nearest_zero_re(assumptions.member_plant("mathematical", m), "P12"),
                              rs, seed=0, **assumptions.SEARCH)
    # closed form: complex pair with Re z = -(c2 a43 - c1 a44) / (2 c1), monotone in each entry
    lo_hi = {k: precision.interval(t, "literal") for k, t in
             (("c1", "-500"), ("c2", "500"), ("a43", "2"), ("a44", "-2"))}
    vals = [-(c2 * a43 - c1 * a44) / (2 * c1) for c1, c2, a43, a44 in itertools.product(*lo_hi.values())]
    assert r.lo == pytest.approx(min(vals), abs=1e-6)
    assert r.hi == pytest.approx(max(vals), abs=1e-6)
    # it takes both signs, so a member has the pair exactly on the axis: the bullet is not decided by the print
    assert r.lo < 0 < r.hi
    assert assumptions.axis_distance(assumptions.member_plant("mathematical", rs.at(np.zeros(rs.dim))), "P12") <= 1.0
