"""Controller realisability figures against closed forms (qcar.science.realisability)."""

from __future__ import annotations

import math

import control as ct
import numpy as np
import pytest
from scipy import linalg

from qcar.science import realisability

FS = 1000.0


def _assess(K, **kw):
    args = dict(sample_rate_Hz=FS, quantum_m=1e-6, noise_std_m=2e-5, force_limit_N=137.0)
    args.update(kw)
    return realisability.assess(K, **args)


def test_noise_force_of_a_first_order_lowpass_is_the_closed_form_variance():
    # K = g a / (s + a), held at 1 kHz: K_d(z) = g (1 - p) / (z - p), p = exp(-a h); white input of variance σ²
    # gives output variance g² (1 - p)² / (1 - p²) σ² (geometric series of the impulse response).
    g, a, sigma = 3000.0, 200.0, 2e-5
    p = math.exp(-a / FS)
    expected = g * sigma * math.sqrt((1 - p) ** 2 / (1 - p**2))
    K = ct.ss([[-a]], [[a]], [[g]], [[0.0]])
    assert realisability.noise_force_rms(K, sample_rate_Hz=FS, noise_std_m=sigma) == pytest.approx(expected, rel=1e-6)


def test_noise_force_of_a_stable_controller_equals_the_discrete_lyapunov_variance():
    K = ct.ss(ct.tf([400.0, 2.0e4], [1.0, 30.0, 2.5e4]))
    Kd = realisability.zoh_controller(K, FS)
    Ad, Bd, Cd, Dd = (np.asarray(m) for m in (Kd.A, Kd.B, Kd.C, Kd.D))
    P = linalg.solve_discrete_lyapunov(Ad, Bd @ Bd.T)
    expected = 1e-5 * math.sqrt(float((Cd @ P @ Cd.T + Dd @ Dd.T)[0, 0]))
    assert realisability.noise_force_rms(K, sample_rate_Hz=FS, noise_std_m=1e-5) == pytest.approx(expected, rel=1e-6)


def test_peak_gain_pole_speed_and_criteria_of_a_resonant_controller():
    # k ω0² / (s² + 2ζω0 s + ω0²): peak k / (2ζ sqrt(1 - ζ²)) at ω0 sqrt(1 - 2ζ²)
    k, w0, zeta = 1.0e6, 5000.0, 0.1
    K = ct.ss(ct.tf([k * w0**2], [1.0, 2 * zeta * w0, w0**2]))
    r = _assess(K)
    assert r["peak_gain_N_per_m"] == pytest.approx(k / (2 * zeta * math.sqrt(1 - zeta**2)), rel=1e-8)
    assert r["peak_frequency_rad_s"] == pytest.approx(w0 * math.sqrt(1 - 2 * zeta**2), rel=1e-6)
    assert r["fastest_pole_rad_s"] == pytest.approx(w0, rel=1e-12)
    # 5000 rad/s > π 1000 rad/s; one 1 µm step commands ~5 N, below 137 N
    assert r["too_high"] == [False, bool(3 * r["noise_force_rms_N"] > 137.0), True]
    assert r["quantisation_step_force_N"] == pytest.approx(1e-6 * r["peak_gain_N_per_m"])
    # the margins are where the criteria flip
    flip = _assess(K, quantum_m=r["quantum_at_limit_m"] * 1.001)
    assert flip["too_high"][0] and not _assess(K, quantum_m=r["quantum_at_limit_m"] * 0.999)["too_high"][0]
    assert _assess(K, sample_rate_Hz=r["sample_rate_at_limit_Hz"] * 1.001)["too_high"][2] is False


def test_bad_inputs_name_the_field():
    K = ct.ss([], [], [], [[1.0]])
    with pytest.raises(ValueError, match="noise_std_m"):
        _assess(K, noise_std_m=-1.0)
    with pytest.raises(ValueError, match="SISO"):
        realisability.assess(ct.ss([], [], [], np.eye(2)), sample_rate_Hz=FS, quantum_m=1e-6, noise_std_m=1e-5,
                             force_limit_N=1.0)
