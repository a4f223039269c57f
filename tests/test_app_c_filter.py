"""The Appendix C filter's band-pass part and high-frequency floor, checked from the stage's own polynomials."""

from __future__ import annotations

import math

import numpy as np
import pytest

from qcar.repro import paths, results

pytestmark = pytest.mark.skipif(not paths.result("app_c_filter").exists(), reason="stage not run")


@pytest.fixture(scope="module")
def v() -> dict:
    return results.read_json(paths.result("app_c_filter"))["values"]


def test_band_pass_part_edges_are_its_half_power_points(v):
    n2, n1, n0 = v["numerator"]
    _, a1, a0 = v["denominator"]
    lo, hi = v["band_pass_part"]["half_power_band_Hz"]["value"]

    def gain(f_Hz: float) -> float:
        s = 2j * math.pi * f_Hz
        return abs(n1 * s / (s * s + a1 * s + a0))

    peak = gain(math.sqrt(a0) / (2 * math.pi))
    assert peak == pytest.approx(n1 / a1, rel=1e-9)
    for edge in (lo, hi):
        assert gain(edge) == pytest.approx(peak / math.sqrt(2), rel=1e-8)
    # The stage's grid search (independent of the closed form) lands within a grid step of each edge.
    p = results.params("app_c_filter")
    grid_step = (p["f_max_Hz"] - p["f_min_Hz"]) / (p["n_points"] - 1)
    np.testing.assert_allclose(v["band_pass_part"]["half_power_band_grid_Hz"], [lo, hi], atol=grid_step)


def test_filter_is_band_pass_plus_floor(v):
    n2, n1, n0 = v["numerator"]
    _, a1, a0 = v["denominator"]
    assert n2 == pytest.approx(v["high_frequency_gain"], rel=1e-9)
    s = 2j * math.pi * np.geomspace(0.1, 1e3, 50)
    den = s * s + a1 * s + a0
    whole = np.polyval([n2, n1, n0], s) / den
    np.testing.assert_allclose(whole, n1 * s / den + n2 * s * s / den + n0 / den, rtol=1e-12)
    assert abs(whole[-1]) == pytest.approx(n2, rel=1e-3)          # the floor at 1 kHz
    assert v["rolls_off_at_high_frequency"]["value"] is (abs(n2) <= v["feedthrough"]["spread"])
    # The floor widens the whole filter's half-power band beyond the band-pass part's.
    assert v["half_power_band_Hz"]["value"][1] > v["band_pass_part"]["half_power_band_Hz"]["value"][1]


def test_band_edge_ranges_are_the_corners_of_the_pole_entries_intervals(v):
    # The band-pass part's edges (-a1 ± sqrt(a1² + 4 a0))/2 with a1 = -A[4,4], a0 = -A[4,5] A[5,4]: the
    # lower edge falls with a1 and rises with a0, the upper rises with both, so over the printed
    # digits' box their extremes sit at corners computed here from the entries' own intervals.
    from qcar.science import precision, thesis
    A = thesis.printed("appendix_c.n4s4_filtered.A")
    fmt = thesis.printed_format("appendix_c.n4s4_filtered.A")
    a44, a45, a54 = (precision.interval(A[i][j], fmt) for i, j in ((4, 4), (4, 5), (5, 4)))
    a1 = (-a44[1], -a44[0])
    a0 = (-a45[1] * a54[0], -a45[0] * a54[1])

    def edges(x1: float, x0: float) -> tuple[float, float]:
        r = math.sqrt(x1 * x1 + 4 * x0)
        return (-x1 + r) / (4 * math.pi), (x1 + r) / (4 * math.pi)

    lo_expected = [edges(a1[1], a0[0])[0], edges(a1[0], a0[0])[1]]
    hi_expected = [edges(a1[0], a0[1])[0], edges(a1[1], a0[1])[1]]
    lo, hi = v["band_pass_part"]["half_power_band_Hz"]["range"]
    np.testing.assert_allclose(lo, lo_expected, rtol=1e-9)
    np.testing.assert_allclose(hi, hi_expected, rtol=1e-9)
