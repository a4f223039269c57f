"""Rounding sets of printed numbers, ranges over them, and the verdicts they give.

The references are independent of the code under test: Python's own
formatting decides what "prints the same" means, ranges are checked against
closed forms, and the stability test uses a triangular matrix, whose
eigenvalues are its diagonal whatever the other entries are.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np
import pytest

from qcar.science import precision, printed, thesis
from qcar.science.precision import interval, verdict_from_sets

APPENDIX_BLOCKS = [p for parts in printed.BLOCKS.values() for paths in parts.values() for p in paths]


@pytest.mark.parametrize("text, fmt", [("996.8", "%.4g"), ("-4.769e+05", "%.4g"), ("1", "%.4g"),
                                       ("-0.000367", "%.4g"), ("192", "%.4g"), ("1000", "%.4g"),
                                       ("-5.0000", "%.4f"), ("0.2380", "%.4f")])
def test_interval_is_exactly_the_values_that_print_the_same(text, fmt):
    lo, hi = interval(text, fmt)
    width = hi - lo
    inside = np.linspace(lo, hi, 2001)[1:-1]
    assert all(format(x, fmt[1:]) == text for x in inside)
    # Just outside either end the printed text changes.
    assert format(lo - 1e-3 * width, fmt[1:]) != text
    assert format(hi + 1e-3 * width, fmt[1:]) != text


def test_interval_literal_is_half_a_unit_in_the_last_digit():
    assert interval("333.3", "literal") == pytest.approx((333.25, 333.35))
    assert interval("20", "literal") == (19.5, 20.5)
    assert interval("0.29725", "literal") == pytest.approx((0.297245, 0.297255))
    assert interval("2.5e-3", "literal") == pytest.approx((2.45e-3, 2.55e-3))


def test_zero_is_exact_but_printed_decimals_of_zero_are_not():
    for fmt in precision.FORMATS:
        assert interval("0", fmt) == (0.0, 0.0)
        assert interval("-0", fmt) == (0.0, 0.0)
    assert interval("0.0000", "%.4f") == pytest.approx((0.0, 5e-5))


def test_bad_entries_name_the_problem():
    with pytest.raises(precision.PrecisionError, match="not a decimal number"):
        interval("1,5", "literal")
    with pytest.raises(precision.PrecisionError, match="print back"):
        interval("2333.3", "%.4g")        # five significant digits: not a %.4g entry
    with pytest.raises(precision.PrecisionError, match="printed_format"):
        interval("1", "%.5g")


@pytest.mark.parametrize("path", APPENDIX_BLOCKS)
def test_every_appendix_entry_fits_the_format_its_block_declares(path):
    """The declared display format is evidence, not a choice: every printed entry must print back to itself."""
    fmt = thesis.printed_format(path)
    texts = np.array(thesis.printed(path), dtype=object)
    for t in texts.ravel():
        lo, hi = interval(str(t), fmt)      # raises when an entry does not fit
        assert lo <= float(t) <= hi
    assert np.array_equal(texts.astype(float), thesis.matrix(path))


def test_printed_text_keeps_trailing_zeros_and_negative_zero():
    assert thesis.printed("appendix_b.plant.B")[3] == ["10.0000", "-0.1000"]
    assert thesis.printed("appendix_a.plant.Bu")[3] == ["-0"]
    assert thesis.printed("sine_test.table_4_1.ratio")[0] == "1.3240"


def test_range_of_a_product_is_the_analytic_one():
    rs = precision.RoundingSet({"k": ([["4.2", "0.35"]], "literal", ())})
    r = precision.value_range(lambda m: float(m["k"][0, 0] * m["k"][0, 1]), rs, n_samples=32, n_vertices=8)
    assert r.lo == pytest.approx(4.15 * 0.345, rel=1e-12)
    assert r.hi == pytest.approx(4.25 * 0.355, rel=1e-12)


def test_range_of_a_first_order_lag_norm_is_k_over_a():
    """‖k/(s + a)‖∞ = k/a, so over the box the range is [k_lo/a_hi, k_hi/a_lo]."""
    rs = precision.RoundingSet({"k": ([["2.5"]], "literal", ()), "a": ([["0.8"]], "literal", ())})
    r = precision.value_range(lambda m: printed.fast_peak(ct.ss([[-m["a"][0, 0]]], [[1.0]], [[m["k"][0, 0]]], [[0.0]])),
                              rs, n_samples=16, n_vertices=4)
    assert r.lo == pytest.approx(2.45 / 0.85, rel=1e-7)
    assert r.hi == pytest.approx(2.55 / 0.75, rel=1e-7)


def test_a_rounding_set_that_holds_only_stable_members():
    """Upper triangular: the eigenvalues are the diagonal, all in [-1.05, -0.95] or below."""
    texts = [["-1.0", "3.7", "-8.2"], ["0", "-2.4", "5.5"], ["0", "0", "-1.0"]]
    rs = precision.RoundingSet({"A": (texts, "literal", ())})
    abscissa = lambda m: float(np.max(np.linalg.eigvals(m["A"]).real))  # noqa: E731
    r = precision.value_range(abscissa, rs, n_samples=200, n_vertices=50)
    assert r.hi <= -0.95 + 1e-9 and r.lo >= -2.45 - 1e-9
    assert precision.fraction(lambda m: abscissa(m) < 0, rs, n=500) == 1.0


def test_a_rounding_set_that_straddles_the_stability_boundary():
    """x' = a x with a printed as 0.0 (±0.05): half the members are stable."""
    rs = precision.RoundingSet({"a": ([["0.0"]], "literal", ())})
    r = precision.value_range(lambda m: float(m["a"][0, 0]), rs, n_samples=64, n_vertices=4)
    assert r.lo == pytest.approx(-0.05) and r.hi == pytest.approx(0.05)
    frac = precision.fraction(lambda m: m["a"][0, 0] < 0, rs, n=4000, seed=3)
    assert abs(frac - 0.5) < 4 * math.sqrt(0.25 / 4000)


def test_exact_entries_do_not_vary():
    rs = precision.RoundingSet({"A": ([["1", "2.5"]], "literal", [(0, 0)])})
    assert rs.dim == 1 and rs.entries[0].name == "A[0,1]"
    with pytest.raises(precision.PrecisionError, match="outside shape"):
        precision.RoundingSet({"A": ([["1"]], "literal", [(0, 3)])})


def test_nan_inside_the_set_is_an_error():
    rs = precision.RoundingSet({"a": ([["1.0"]], "literal", ())})
    with pytest.raises(precision.PrecisionError, match="NaN"):
        precision.value_range(lambda m: math.nan, rs, n_samples=2, n_vertices=1, n_refine=0)


def test_verdicts_over_sets():
    assert verdict_from_sets((2923.5, 2924.5), (2900.0, 2950.0)) == "reproduced"      # thesis value allowed
    assert verdict_from_sets((0.715, 0.725), (0.7201, 0.7203)) == "reproduced"       # every member prints so
    assert verdict_from_sets((11180.5, 11181.5), (6571.0, 10554.0)) == "not_reproduced"
    assert verdict_from_sets((8.49505, 8.49515), (8.3, 8.4951)) == "inconclusive"    # straddles the edge
    assert verdict_from_sets((2923.5, 2924.5), (2733.0, math.inf)) == "inconclusive"  # unbounded: stability undecided
    assert verdict_from_sets((10.0, 11.0), (12.0, math.inf)) == "not_reproduced"      # every member misses
    assert precision.combine_verdicts(["reproduced", "inconclusive"]) == "inconclusive"
    assert precision.combine_verdicts(["not_reproduced", "inconclusive"]) == "inconclusive"
    assert precision.combine_verdicts(["not_reproduced", "inconclusive", "reproduced"]) == "partially"
    assert precision.combine_verdicts(["reproduced"] * 3) == "reproduced"


def test_tied_entries_of_the_filtered_n4s4_plant_follow_the_model():
    rs = printed.rounding_set("n4s4", ("plant", "filter", "controller"))
    rng = np.random.default_rng(0)
    m = printed.members("n4s4", rs.at(rs.sample(rng, 1)[0]))
    assert np.array_equal(m.design_plant.A[:4, :4], m.evaluation_plant.A)
    assert np.array_equal(m.design_plant.B[:4], m.evaluation_plant.B)
    assert np.array_equal(m.design_plant.C[1, :4], m.evaluation_plant.C[1])
    names = {e.block for e in rs.entries}
    assert "appendix_c.n4s4_filtered.A" in names          # the filter's own entries vary
    assert not any(e.block == "appendix_c.n4s4_filtered.A" and e.index[0] < 4 and e.index[1] < 4 for e in rs.entries)


def test_fast_peak_agrees_with_the_checked_norm_on_the_printed_loops():
    from qcar.science import verify
    for key in printed.BLOCKS:
        rs = printed.rounding_set(key, ())
        M = printed.members(key, rs.at(np.zeros(0)))
        cl = printed.closed_loop(M.evaluation_plant, M.controller)
        ref = verify.checked_norm(cl, stable_only=False, what=key)["value"]
        assert printed.fast_peak(cl) == pytest.approx(ref, rel=1e-7)


def test_printed_decimal_zeros_keep_their_sign():
    assert interval("-0.0000", "%.4f") == pytest.approx((-5e-5, 0.0))
    assert interval("0.0000", "%.4f") == pytest.approx((0.0, 5e-5))


def test_combine_verdicts_refuses_what_is_not_an_element_verdict():
    with pytest.raises(precision.PrecisionError):
        precision.combine_verdicts([])
    with pytest.raises(precision.PrecisionError):
        precision.combine_verdicts(["partially"])


def test_an_infinite_member_found_only_by_the_search_is_flagged():
    rs = precision.RoundingSet({"a": ([["0.0"]], "literal", ())})
    # Infinite only at the very end of the box: uniform samples almost never land there.
    r = precision.value_range(lambda m: math.inf if m["a"][0, 0] >= 0.05 else 1.0, rs, n_samples=16,
                              n_vertices=4, finite_only=True)
    assert r.as_result()["infinite_members"] is True and r.hi == 1.0


@pytest.mark.parametrize("key", ["mathematical", "tuned", "n4s4"])
def test_printed_loops_are_bit_identical_to_the_generalized_plant_route(key):
    # printed.closed_loop / open_loop skip building the generalized plant; the matrices, signal names
    # and time base must be exactly those of plant.close_loop / plant.open_loop on plant.generalized_plant.
    from qcar.science import plant
    rs = printed.rounding_set(key, printed.BLOCKS[key])
    rng = np.random.default_rng(3)
    for u in [np.zeros(rs.dim), *rs.sample(rng, 3)]:
        M = printed.members(key, rs.at(u))
        for G in (M.design_plant, M.evaluation_plant):
            for both in (False, True):
                perf = list(G.output_labels) if both else [G.output_labels[0]]
                P = plant.generalized_plant(G, performance=perf)
                for fast, ref in ((printed.closed_loop(G, M.controller, both_outputs=both), plant.close_loop(P, M.controller)),
                                  (printed.open_loop(G, both_outputs=both), plant.open_loop(P))):
                    for a, b in zip((fast.A, fast.B, fast.C, fast.D), (ref.A, ref.B, ref.C, ref.D)):
                        assert a.shape == b.shape and np.array_equal(a, b) and a.flags.c_contiguous == b.flags.c_contiguous
                    assert (fast.input_labels, fast.output_labels, fast.state_labels, fast.name, fast.dt) == \
                        (ref.input_labels, ref.output_labels, ref.state_labels, ref.name, ref.dt)
