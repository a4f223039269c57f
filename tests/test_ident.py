"""Identification on systems with known truth, and the figures of merit of Table 4.2."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest

from qcar.sim import backends, catalog, runner
from qcar.sim.sensors import SensorModel

from qcar.science import ident, models


PARAMS = models.QuarterCarParams(m_s=20, m_u=10, k_s=2300, k_t=1.2e5, c=200)


def _data(seed: int, noise: float):
    exp = catalog.sine_sum(duration_s=60.0, sample_rate_Hz=1000.0, seed=seed, n_sines=40, band_rad_s=(1.0, 150.0),
                           road_peak_m=0.005, force_peak_N=30.0)
    sm = SensorModel(noise_std={models.ACCELERATION: noise * 1.0, models.DEFLECTION: noise * 1e-3})
    backend = backends.LinearBackend.from_params(PARAMS, force_limit_N=np.inf, sensors=sm)
    rec = runner.run_many([exp], backend)[0]
    u = np.column_stack([rec.signals[models.ROAD], rec.signals[models.FORCE]])
    y = np.column_stack([rec.signals[models.ACCELERATION], rec.signals[models.DEFLECTION]])
    return ident.decimate(u, 2), ident.decimate(y, 2)


def _pole_error(m) -> float:
    return ident.pole_error(m, models.physical_model(PARAMS))[0]


def test_noise_free_two_input_two_output_quarter_car_is_recovered():
    u, y = _data(1, 0.0)
    m = ident.n4sid(u, y, order=4, horizon=15, dt=0.002, n_tones=40)
    assert _pole_error(m) < 0.005
    # frequency response road -> acceleration where the road excites it well
    from qcar.science import frf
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
    from qcar.sim import signals as sg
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


def test_modal_simulation_equals_the_state_recursion_including_a_defective_a():
    from scipy import signal
    rng = np.random.default_rng(11)
    G = ct.c2d(ct.rss(5, 2, 3), 0.01)
    u = rng.normal(size=(400, 3))
    x0 = rng.normal(size=5)
    ref = signal.dlsim((G.A, G.B, G.C, G.D, 1.0), u, x0=x0)[1]
    np.testing.assert_allclose(ident.simulate(G, u, x0), ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())
    # a Jordan block has no eigenvector basis: the fallback recursion must be taken and be right
    A = np.array([[0.9, 1.0], [0.0, 0.9]])
    B, C, D = np.array([[0.0], [1.0]]), np.array([[1.0, 0.0]]), np.zeros((1, 1))
    ref = signal.dlsim((A, B, C, D, 1.0), u[:, :1], x0=[1.0, 0.5])[1]
    np.testing.assert_allclose(ident.simulate_matrices(A, B, C, D, u[:, :1], np.array([1.0, 0.5])), ref, atol=1e-12)


def test_output_error_refinement_recovers_what_noise_costs_the_subspace_step():
    """White output noise: N4SID's poles are biased by several %, the output-error (ML) fit is not."""
    u, y = _data(2, 0.1)
    m = ident.n4sid(u, y, order=4, horizon=15, dt=0.002, n_tones=40)
    r = ident.oe_refine(m, u, y)
    assert _pole_error(m) > 0.03          # the subspace estimate is visibly off at this noise
    assert _pole_error(r) < 2e-3
    assert r.info["cost_refined"] < 0.5 * r.info["cost_start"]
    from qcar.science import frf
    G = models.physical_model(PARAMS)
    w = np.array([10.0, 30.0, 110.0])
    names = ([models.ROAD, models.FORCE], [models.ACCELERATION, models.DEFLECTION])
    # 2 %: the noise-free refinement is itself 0.8 % off at 10 rad/s (the decimated 1 kHz
    # input is not a zero-order hold at 500 Hz, which continuous() assumes); noise adds < 0.3 %.
    for out, inp in ((models.ACCELERATION, models.ROAD), (models.DEFLECTION, models.FORCE)):
        exact = frf.response(G, w, out, inp)
        got = frf.response(r.continuous(*names), w, out, inp)
        np.testing.assert_allclose(np.abs(got), np.abs(exact), rtol=0.02)
    # ... where the subspace estimate from the same data is off by more than 10 %
    sub = frf.response(m.continuous(*names), w, models.DEFLECTION, models.FORCE)
    assert np.max(np.abs(np.abs(sub) / np.abs(frf.response(G, w, models.DEFLECTION, models.FORCE)) - 1)) > 0.1


def test_output_error_refinement_refuses_data_of_the_wrong_shape():
    u, y = _data(1, 0.0)
    m = ident.n4sid(u, y, order=4, horizon=15, dt=0.002, n_tones=40)
    with pytest.raises(ident.IdentificationError, match="2 inputs"):
        ident.oe_refine(m, u[:, :1], y)


def test_two_input_welch_estimate_separates_simultaneous_inputs():
    """Two independent noise inputs into a known 1-output system: H1 per input within the Welch variance."""
    fs, n = 200.0, 200_000
    rng = np.random.default_rng(9)
    u = rng.normal(size=(n, 2))
    G1 = ct.c2d(ct.ss(ct.tf([4.0], [1.0, 0.8, 4.0])), 1 / fs)
    G2 = ct.c2d(ct.ss(ct.tf([1.0, 0.0], [1.0, 2.0])), 1 / fs)
    y = ident.simulate(G1, u[:, :1]) + ident.simulate(G2, u[:, 1:]) + 1e-3 * rng.normal(size=(n, 1))
    w, G, coh = ident.spectral_frf_mimo(u, y, fs, nperseg=4096)
    band = (w > 1.0) & (w < 50)         # resolution 0.3 rad/s resolves the 2 rad/s, ζ = 0.2 mode
    exact1 = np.array([complex(np.asarray(G1(np.exp(1j * x / fs))).squeeze()) for x in w[band]])
    exact2 = np.array([complex(np.asarray(G2(np.exp(1j * x / fs))).squeeze()) for x in w[band]])
    # ~97 averaged segments (Hann, 50 % overlap) at coherence > 0.99: relative error ~ 1 %
    assert np.median(np.abs(G[band, 0, 0] / exact1 - 1)) < 0.03
    assert np.median(np.abs(G[band, 0, 1] / exact2 - 1)) < 0.03
    assert np.median(coh[band, 0]) > 0.99      # dips only at the resonance, where the window leaks
    # the SISO ratio on input 1 alone sees input 2's response as noise
    _, _, coh_siso = ident.spectral_frf(u[:, 0], y[:, 0], fs, nperseg=4096)
    assert np.median(coh_siso[band]) < 0.9


def test_nfoursid_wrapper_recovers_a_system_from_white_noise_input():
    """The comparison stage's nfoursid wrapper is right where nfoursid's assumptions hold (white input)."""
    Gc = ct.minreal(ct.ss(ct.tf([[[1], [1, 0]], [[2], [1]]], [[[1, 0.4, 4], [1, 2]], [[1, 1, 9], [1, 3]]])),
                    verbose=False)
    Gd = ct.c2d(Gc, 0.05)
    u = np.random.default_rng(0).normal(size=(3000, 2))
    y = ident.simulate(Gd, u)
    for normalise in (False, True):
        m = ident.nfoursid_model(u, y, horizon=10, order=Gd.nstates, dt=0.05, normalise=normalise)
        np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(m.A)), np.sort_complex(np.linalg.eigvals(Gd.A)),
                                   atol=1e-8)
        np.testing.assert_allclose(ident.simulate(m.ss(), u, m.x0), y, atol=1e-8 * np.abs(y).max())


def test_sampled_band_error_separates_identification_error_from_the_hold_assumption():
    """Noise-free N4SID: the continuous conversion shows a few % at the wheel-hop peak, the sampled comparison not."""
    u, y = _data(1, 0.0)
    m = ident.n4sid(u, y, order=4, horizon=15, dt=0.002, n_tones=40)
    G = models.physical_model(PARAMS)
    w = np.geomspace(1.0, 150.0, 300)
    sampled = ident.sampled_band_error(m, G, 0.001, w)
    Gc = m.continuous()
    E = ct.ss(G.A, G.B, G.C, G.D) - ct.ss(Gc.A, Gc.B, Gc.C, Gc.D)
    cont = max(np.linalg.norm(np.asarray(E(1j * x)), 2) for x in w) / max(np.linalg.norm(np.asarray(G(1j * x)), 2) for x in w)
    assert cont > 0.02
    assert sampled["relative"] < 0.01
    with pytest.raises(ident.IdentificationError, match="Nyquist"):
        ident.sampled_band_error(m, G, 0.001, np.array([2000.0]))
