"""Input signals and the thesis's experiment definitions."""

from __future__ import annotations

import numpy as np
import pytest

from qcar.sim import catalog, signals

from qcar.science import thesis


def test_sine_sum_is_deterministic_per_seed_and_inside_its_band():
    t = signals.time_vector(2.0, 1000.0)
    a, ia = signals.sine_sum(t, seed=4, n_sines=20, band_rad_s=(10.0, 100.0))
    b, _ = signals.sine_sum(t, seed=4, n_sines=20, band_rad_s=(10.0, 100.0))
    c, _ = signals.sine_sum(t, seed=5, n_sines=20, band_rad_s=(10.0, 100.0))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert min(ia["frequency_rad_s"]) >= 10.0 and max(ia["frequency_rad_s"]) <= 100.0


def test_sine_sum_spectrum_has_its_tones_and_nothing_else():
    # An independent reading: the FFT of a 100 s record peaks at the drawn frequencies.
    fs, T = 100.0, 200.0
    t = signals.time_vector(T, fs)
    x, info = signals.sine_sum(t, seed=1, n_sines=5, band_rad_s=(2.0, 60.0), random_amplitudes=False)
    spec = np.abs(np.fft.rfft(x)) * 2 / t.size
    w = 2 * np.pi * np.fft.rfftfreq(t.size, 1 / fs)
    top = np.sort(w[np.argsort(spec)[-5:]])
    np.testing.assert_allclose(top, info["frequency_rad_s"], atol=2 * np.pi / T)


def test_iso_8608_variance_equals_the_psd_integral():
    # Σ a_i²/2 is the construction's variance; a long record's sample variance converges to it
    # with cross terms ~ 1/(T Δω): at T = 2000 s they are below 1 %.
    t = signals.time_vector(2000.0, 20.0)
    x, info = signals.iso_8608(t, road_class="C", speed_m_s=10.0, seed=1, n_waves=100)
    assert np.var(x) == pytest.approx(info["variance_m2"], rel=0.03)
    xb, ib = signals.iso_8608(t, road_class="D", speed_m_s=10.0, seed=1, n_waves=100)
    assert ib["variance_m2"] / info["variance_m2"] == pytest.approx(4.0)   # one class = 4x G_d(n0)


@pytest.mark.parametrize("call,field", [
    (lambda t: signals.sine_sum(t, seed=1, n_sines=0, band_rad_s=(1, 2)), "n_sines"),
    (lambda t: signals.sine_sum(t, seed=1, n_sines=3, band_rad_s=(5, 2)), "band_rad_s"),
    (lambda t: signals.iso_8608(t, road_class="Z", speed_m_s=10, seed=1), "road_class"),
    (lambda t: signals.sine(t, 1.0, -3.0), "frequency_rad_s"),
    (lambda t: signals.time_vector(-1.0, 1000.0), "duration_s"),
])
def test_bad_signal_parameters_name_the_field(call, field):
    with pytest.raises(signals.SignalError, match=field):
        call(np.linspace(0, 1, 11))


def test_sine_test_is_the_thesis_design():
    runs = catalog.sine_test(amplitude_m=0.01, sample_rate_Hz=1000.0, seed=0)
    freqs = thesis.value("sine_test.table_4_1")["frequency_rad_s"]
    assert len(runs) == len(freqs) * thesis.value("sine_test.repeats") == 240
    assert {r.duration_s for r in runs} == {float(thesis.value("sine_test.duration_s"))}
    assert [r.meta["frequency_rad_s"] for r in runs[::5]] == [float(w) for w in freqs]
    assert len({r.seed for r in runs}) == 240


def test_ratio_2norm_of_a_scaled_and_shifted_sine():
    t = signals.time_vector(9.0, 1000.0)
    x_r = signals.sine(t, 0.01, 10.0)
    assert catalog.ratio_2norm(0.3 * x_r, x_r) == pytest.approx(0.3, rel=1e-12)
    # a phase shift changes nothing over whole periods (9 s is 14.3 periods at 10 rad/s: ~1e-3)
    assert catalog.ratio_2norm(signals.sine(t, 0.003, 10.0, phase_rad=1.0), x_r) == pytest.approx(0.3, rel=5e-3)
    with pytest.raises(Exception, match="zero"):
        catalog.ratio_2norm(x_r, 0 * x_r)


def test_road_profiles_are_twenty_sines_at_the_requested_peak():
    profiles = catalog.road_profiles(duration_s=5.0, sample_rate_Hz=1000.0, seeds=(1, 2), band_rad_s=(1.0, 100.0),
                                     peak_m=0.045)
    assert len(profiles) == 2
    for x, info in profiles:
        assert len(info["frequency_rad_s"]) == thesis.value("road_profiles.n_sines")
        assert np.max(np.abs(x)) == pytest.approx(0.045, rel=1e-12)
    assert not np.allclose(profiles[0][0], profiles[1][0])


def test_steady_state_sine_analysis_equals_the_analytic_gain_and_phase():
    from qcar.sim import backends, fit, runner
    from qcar.science import models
    p = models.QuarterCarParams(m_s=20, m_u=10, k_s=2300, k_t=1.2e5, c=200)
    runs = catalog.sine_test(amplitude_m=0.005, sample_rate_Hz=1000.0, seed=2, frequencies_rad_s=[8.0, 40.0])
    recs = runner.run_many(runs, backends.LinearBackend.from_params(p, force_limit_N=np.inf))
    tab = catalog.steady_state_table(recs)
    w = np.array(tab["frequency_rad_s"])
    np.testing.assert_allclose(tab["gain_mean"], fit.transmissibility(p, w), rtol=2e-3)
    from qcar.science import frf
    G = models.body_displacement(models.physical_model(p))
    phase = np.degrees(np.angle(frf.response(G, w, models.BODY_DISPLACEMENT, models.ROAD)))
    # the zero-order hold adds a half-sample delay, ωT/2
    np.testing.assert_allclose(tab["phase_deg_mean"], phase - np.degrees(w * 1e-3 / 2), atol=0.05)


def test_rate_limited_step_ends_where_the_ideal_one_does_and_refuses_a_negative_rise():
    t = signals.time_vector(2.0, 1000.0)
    ideal = signals.step(t, 0.01, 0.5, hold_s=1.0)
    ramped = signals.step(t, 0.01, 0.5, hold_s=1.0, rise_s=0.05)
    away = (np.abs(t - 0.5) > 0.06) & (np.abs(t - 1.5) > 0.06)
    np.testing.assert_array_equal(ramped[away], ideal[away])
    # raised cosine: the peak sampled speed is within the sampling error of π A / (2 rise)
    assert np.max(np.abs(np.diff(ramped))) * 1000.0 == pytest.approx(np.pi * 0.01 / 0.1, rel=1e-3)
    with pytest.raises(ValueError, match="rise_s"):
        signals.step(t, 0.01, 0.5, rise_s=-0.01)
