"""Identification on systems with known truth, and the figures of merit of Table 4.2."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest

from qcar import catalog, experiment, ident, models


PARAMS = models.QuarterCarParams(m_s=20, m_u=10, k_s=2300, k_t=1.2e5, c=200)


def _data(seed: int, noise: float):
    exp = catalog.sine_sum(duration_s=60.0, sample_rate_Hz=1000.0, seed=seed, n_sines=40, band_rad_s=(1.0, 150.0),
                           road_peak_m=0.005, force_peak_N=30.0)
    sm = experiment.SensorModel(noise_std={models.ACCELERATION: noise * 1.0, models.DEFLECTION: noise * 1e-3})
    backend = experiment.LinearBackend.from_params(PARAMS, force_limit_N=np.inf, sensors=sm)
    rec = experiment.run_many([exp], backend)[0]
    u = np.column_stack([rec.signals[models.ROAD], rec.signals[models.FORCE]])
    y = np.column_stack([rec.signals[models.ACCELERATION], rec.signals[models.DEFLECTION]])
    return ident.decimate(u, 2), ident.decimate(y, 2)


def _pole_error(m) -> float:
    truth = np.linalg.eigvals(np.asarray(models.physical_model(PARAMS).A))
    got = np.linalg.eigvals(np.asarray(m.continuous().A))
    return float(max(np.min(np.abs(got - z)) / abs(z) for z in truth))


def test_noise_free_two_input_two_output_quarter_car_is_recovered():
    u, y = _data(1, 0.0)
    m = ident.n4sid(u, y, order=4, horizon=15, dt=0.002, n_tones=40)
    assert _pole_error(m) < 0.005
    # frequency response road -> acceleration where the road excites it well
    from qcar import frf
    G = models.physical_model(PARAMS)
    w = np.array([10.0, 30.0, 110.0])
    exact = np.abs(frf.response(G, w, models.ACCELERATION, models.ROAD))
    got = np.abs(frf.response(m.continuous([models.ROAD, models.FORCE], [models.ACCELERATION, models.DEFLECTION]),
                              w, models.ACCELERATION, models.ROAD))
    np.testing.assert_allclose(got, exact, rtol=0.05)


def test_noisy_data_still_give_the_poles_within_a_few_percent():
    u, y = _data(2, 0.02)
    m = ident.n4sid(u, y, order=4, horizon=15, dt=0.002, n_tones=40)
    assert _pole_error(m) < 0.05


def test_excitation_pitfall_is_refused():
    u, y = _data(1, 0.0)
    with pytest.raises(ident.IdentificationError, match="tones"):
        ident.n4sid(u, y, order=4, horizon=30, dt=0.002, n_tones=20)


def test_initial_state_and_figures_of_merit():
    G = ct.c2d(ct.ss(ct.tf([1.0], [1.0, 0.5, 9.0])), 0.02)
    rng = np.random.default_rng(3)
    u = rng.normal(size=(800, 1))
    x0 = np.array([0.7, -0.2])
    y = ident.simulate(G, u, x0)
    assert ident.initial_state(G, u, y) == pytest.approx(x0, abs=1e-9)
    assert ident.fit_percent(y, y)[0] == 100.0
    assert ident.fit_percent(y, np.full_like(y, y.mean()))[0] == pytest.approx(0.0, abs=1e-12)
    assert ident.average_abs_error(np.array([[1.0], [-1.0]]), np.zeros((2, 1)))[0] == 1.0


def test_nonparametric_estimates_match_the_model_where_excited():
    from qcar import signals as sg
    fs = 500.0
    t = sg.time_vector(200.0, fs)
    x, info = sg.sine_sum(t, seed=5, n_sines=30, band_rad_s=(2.0, 150.0))
    G = ct.c2d(ct.ss(ct.tf([1.2e5 * 200 / 200, 1.2e5 * 2300 / 200], [1.0, 30.0, 1.2e4])), 1 / fs)
    y = ident.simulate(G, x[:, None])[:, 0]
    x, y = x[5000:], y[5000:]          # 10 s: the transient from rest (decay rate 15 1/s) is gone
    tones = np.array(info["frequency_rad_s"])
    Gt = np.array([G(np.exp(1j * w / fs)) for w in tones]).ravel()
    np.testing.assert_allclose(ident.tone_frf(x, y, fs, tones), Gt, rtol=1e-3)
    # Welch/coherence wants a broadband input (between a sine sum's tones it sees leakage only)
    rng = np.random.default_rng(8)
    x = rng.normal(size=t.size)
    y = ident.simulate(G, x[:, None])[:, 0]
    w, H, coh = ident.spectral_frf(x, y, fs, nperseg=4096)
    sel = coh > 0.99
    assert sel.sum() > 10
    Gw = np.array([G(np.exp(1j * wi / fs)) for wi in w[sel]]).ravel()
    assert np.median(np.abs(H[sel] / Gw - 1)) < 0.05
