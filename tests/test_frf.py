"""qcar.science.frf.peak against closed-form peaks."""

from __future__ import annotations

import numpy as np
import pytest

from qcar.science import frf, models, norms


def sdof(wn: float, zeta: float):
    """|wn² / (s² + 2 ζ wn s + wn²)|, whose peak is at wn sqrt(1 - 2ζ²), height 1 / (2ζ sqrt(1 - ζ²))."""
    return lambda w: np.abs(wn**2 / ((1j * w) ** 2 + 2 * zeta * wn * 1j * w + wn**2))


@pytest.mark.parametrize("wn, zeta", [(1.5, 0.05), (10.0, 0.3), (110.0, 0.6)])
def test_peak_matches_closed_form_far_below_grid_spacing(wn, zeta):
    # a coarse grid: the sample nearest the peak is several per cent off; the refined peak is not
    grid = np.linspace(0.05 * wn, 3.0 * wn, 37)
    p = frf.peak(sdof(wn, zeta), grid)
    w_exact = wn * np.sqrt(1 - 2 * zeta**2)
    assert p.interior
    assert p.w_rad_s == pytest.approx(w_exact, rel=1e-7)
    assert p.magnitude == pytest.approx(1 / (2 * zeta * np.sqrt(1 - zeta**2)), rel=1e-12)


def test_peak_at_the_end_of_the_interval_is_flagged():
    # ζ > 1/√2: no resonance, |G| decreases from ω = 0, so the grid's first sample is largest
    p = frf.peak(sdof(5.0, 0.8), np.linspace(0.5, 20.0, 100))
    assert not p.interior and p.w_rad_s == 0.5


def test_tuned_model_peak_agrees_with_hinf_norm():
    # the H∞ norm of the x_r -> x_s channel is the same peak, found by an independent (Hamiltonian) method
    g = frf.channel(models.body_displacement(models.appendix_b()), models.BODY_DISPLACEMENT, models.ROAD)
    p = frf.peak(lambda w: np.abs(frf.response(g, w, models.BODY_DISPLACEMENT, models.ROAD)),
                 np.linspace(0.5, 90.0, 2000))
    h = norms.hinf_norm(g)
    assert p.magnitude == pytest.approx(h.value, rel=1e-9)
    assert p.w_rad_s == pytest.approx(h.peak_frequency_rad_s, rel=1e-6)


@pytest.mark.parametrize("grid", [np.array([1.0, 2.0]), np.array([1.0, 3.0, 2.0]), np.ones((3, 2))])
def test_bad_grid_is_refused(grid):
    with pytest.raises(ValueError, match="w_grid_rad_s"):
        frf.peak(sdof(1.0, 0.1), grid)
