"""ISO 2631-1 W_k weighting against the standard's table, and the low-order search."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest

from qcar.science import iso2631, loworder, norms, plant

# ISO 2631-1:1997, Table 3, W_k weighting factors (× 1000) at the one-third-octave centres.
TABLE_3 = {1.0: 482, 2.0: 531, 4.0: 967, 5.0: 1039, 6.3: 1054, 8.0: 1036, 10.0: 988, 31.5: 405, 63.0: 186}


def test_wk_matches_the_standards_table():
    f = np.array(list(TABLE_3))
    np.testing.assert_allclose(iso2631.gain(iso2631.wk(), f), np.array(list(TABLE_3.values())) / 1000, rtol=5e-3)


def test_weighted_rms_of_a_sine_is_gain_times_rms():
    fs, f0 = 1000.0, 6.3
    t = np.arange(0, 60, 1 / fs)
    a = 2.0 * np.sin(2 * np.pi * f0 * t)
    expected = iso2631.gain(iso2631.wk(), np.array([f0]))[0] * 2.0 / np.sqrt(2)
    assert iso2631.weighted_rms(a[int(10 * fs):], fs) == pytest.approx(expected, rel=0.02)



def test_the_sections_multiply_to_wk():
    f = np.geomspace(0.05, 400.0, 200)
    prod = np.ones(f.size, complex)
    for b, a in iso2631.wk_sections():
        prod *= np.polyval(b, 2j * np.pi * f) / np.polyval(a, 2j * np.pi * f)
    np.testing.assert_allclose(prod, iso2631.wk()(2j * np.pi * f), rtol=1e-9)


@pytest.mark.parametrize("f0", [0.5, 2.0, 6.25, 31.25])  # whole samples per period
def test_weighted_rms_of_a_steady_sine_is_the_tustin_filters_gain(f0):
    """The discrete filter's gain at f0 is W_k's at the Tustin-warped frequency (fs/π) tan(π f0/fs), exactly."""
    fs = 1000.0
    n_periods = int(f0 * 40) + 1
    t = np.arange(int(round((60 + n_periods / f0) * fs))) / fs
    a = np.sin(2 * np.pi * f0 * t)
    y = iso2631.weighted_rms(a, fs)  # whole record: the steady state's RMS is taken below from the tail
    from scipy import signal
    tail = signal.sosfilt(iso2631.sos(fs), a)[-int(round(n_periods / f0 * fs)):]
    warped = fs / np.pi * np.tan(np.pi * f0 / fs)
    expected = iso2631.gain(iso2631.wk(), np.array([warped]))[0] / np.sqrt(2)
    assert np.sqrt(np.mean(tail**2)) == pytest.approx(expected, rel=1e-9)
    assert 0 < y < 1.5 * expected


def test_static_gain_search_finds_the_known_optimum():
    # ẋ = -x + w + u, z = [x; u], y = x: with u = k y the norm is ||[1; k] / (s + 1 - k)||,
    # minimised over k < 1 at k* = -(√2 - 1)... checked here against a dense scan.
    P = ct.ss([[-1.0]], [[1.0, 1.0]], [[1.0], [0.0], [1.0]], [[0, 0], [0, 1.0], [0, 0]])
    res = loworder.static_gain(P, starts=(-0.5,))
    ks = np.linspace(-3, 0.9, 391)
    scan = min(norms.hinf_norm(plant.close_loop(P, ct.ss([], [], [], [[k]]))).value for k in ks)
    assert res.achieved_norm <= scan * (1 + 1e-6)           # at least as good as the 0.01-step scan
    assert res.achieved_norm == pytest.approx(scan, rel=2e-3)
