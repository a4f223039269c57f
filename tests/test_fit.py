"""Grey-box fit of the sine test and the transient-response readings."""

from __future__ import annotations

import numpy as np
import pytest

from qcar.sim import fit

from qcar.science import frf, models, transient


def test_closed_form_transmissibility_equals_the_state_space_response():
    p = models.QuarterCarParams(m_s=20, m_u=10, k_s=2300, k_t=1.2e5, c=200)
    w = np.geomspace(0.5, 200, 50)
    ss = np.abs(frf.response(models.body_displacement(models.physical_model(p)), w,
                             models.BODY_DISPLACEMENT, models.ROAD))
    np.testing.assert_allclose(fit.transmissibility(p, w), ss, rtol=1e-10)


def test_transmissibility_fixes_only_parameter_ratios():
    # Why the fit holds the masses: scaling every parameter by 3 changes nothing.
    p = models.QuarterCarParams(m_s=20, m_u=10, k_s=2300, k_t=1.2e5, c=200)
    q = models.QuarterCarParams(m_s=60, m_u=30, k_s=6900, k_t=3.6e5, c=600)
    w = np.geomspace(1, 100, 30)
    np.testing.assert_allclose(fit.transmissibility(p, w), fit.transmissibility(q, w), rtol=1e-12)


def test_sine_test_ratio_tends_to_the_steady_state_gain_for_long_runs():
    p = models.QuarterCarParams(m_s=20, m_u=10, k_s=2300, k_t=1.2e5, c=200)
    w = np.array([8.0, 20.0, 60.0])
    long = fit.sine_test_ratios(p, w, duration_s=200.0, sample_rate_Hz=500.0)
    np.testing.assert_allclose(long, fit.transmissibility(p, w), rtol=5e-3)


def test_fit_recovers_known_parameters_from_noisy_ratios(rng):
    truth = models.QuarterCarParams(m_s=20, m_u=10, k_s=2000, k_t=60000, c=150)
    w = np.linspace(3, 81, 30)
    r = fit.sine_test_ratios(truth, w, duration_s=9.0, sample_rate_Hz=1000.0) * np.exp(rng.normal(0, 0.01, w.size))
    res = fit.fit_sine_test(w, r, start=models.QuarterCarParams.tuned(), duration_s=9.0, sample_rate_Hz=1000.0,
                            free=("k_s", "k_t", "c"))
    for name in ("k_s", "k_t", "c"):
        # within 4 of the fit's own standard deviations: the uncertainty is honest
        assert abs(np.log(getattr(res.params, name) / getattr(truth, name))) < 4 * res.rel_std[name] + 1e-9, name
    assert res.rms_log_residual == pytest.approx(0.01, rel=0.4)


def test_step_metrics_under_noise_and_ripple(rng):
    t = np.arange(0, 8, 1e-3)
    z, wn = 0.3, 6.0
    wd = wn * np.sqrt(1 - z**2)
    y = 1 - np.exp(-z * wn * t) * (np.cos(wd * t) + z / np.sqrt(1 - z**2) * np.sin(wd * t))
    y = y + 0.003 * np.sin(120 * t) * np.exp(-t) + rng.normal(0, 1e-3, t.size)
    m = transient.step_metrics(t, y, start_s=0.0, final=1.0)
    assert m["zeta_log_decrement"] == pytest.approx(z, rel=0.05)
    assert m["wn_rad_s"] == pytest.approx(wn, rel=0.02)
    assert m["zeta_overshoot"] == pytest.approx(z, rel=0.05)


def test_overdamped_step_has_no_overshoot():
    t = np.arange(0, 5, 1e-3)
    y = 1 - (1 + 4 * t) * np.exp(-4 * t)       # critically damped
    m = transient.step_metrics(t, y, start_s=0.0, final=1.0)
    assert m["overshoot"] == 0.0 and m["zeta_overshoot"] is None


def test_identifiability_finds_the_common_scaling_exactly():
    p = models.QuarterCarParams(m_s=20, m_u=10, k_s=2300, k_t=1.2e5, c=200)
    r = fit.identifiability(p, np.geomspace(3, 81, 48))
    assert r["relative_singular_values"][-1] < 1e-8
    v = r["directions"][-1]
    np.testing.assert_allclose(np.abs(v), np.full(5, 1 / np.sqrt(5)), atol=1e-6)   # all five scaled together
    assert r["relative_singular_values"][-2] > 1e-4                                  # the other four are seen
