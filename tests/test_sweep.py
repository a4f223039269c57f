"""The stepped-sine sweep measures the H∞ norm the way the rig would, checked against the exact norm."""

from __future__ import annotations

import numpy as np
import pytest

from qcar.sim import backends, rig, sweep
from qcar.sim.controller import DiscreteController

from qcar.science import models, norms, plant, verify


PARAMS = models.QuarterCarParams(m_s=20, m_u=10, k_s=2300, k_t=1.2e5, c=200)


def test_measured_open_loop_norm_equals_the_exact_norm():
    lin = backends.LinearBackend.from_params(PARAMS, force_limit_N=np.inf)
    m = sweep.refined_peak(lin, np.geomspace(20, 300, 16), amplitude_m=1e-3, sample_rate_Hz=1000.0,
                           settle_s=3.0, n_fine=31)
    exact = verify.open_loop_norm(models.physical_model(PARAMS))
    assert m["measured_norm"] == pytest.approx(exact["value"], rel=2e-3)
    assert m["measured_norm"] <= exact["value"] * (1 + 1e-3)      # a sweep estimates from below
    assert m["peak_frequency_rad_s"] == pytest.approx(exact["peak_frequency_rad_s"], rel=0.02)


def test_closed_loop_sweep_on_mujoco_matches_the_closed_loop_response():
    # A spring + damper controller; the MuJoCo rig's closed-loop gain at two frequencies
    # equals the model's closed-loop frequency response.
    import control as ct
    K = ct.ss([], [], [], [[-500.0]])
    cfg = rig.RigConfig(params=PARAMS, force_limit_N=1e6, stroke_m=1.0)
    ctrl = DiscreteController(np.zeros((1, 1)), np.zeros((1, 1)), np.zeros((1, 1)), [[-500.0]], 1e-3)
    m = sweep.stepped_sine(backends.MujocoBackend(cfg), [10.0, 60.0], amplitude_m=1e-3, sample_rate_Hz=1000.0,
                           controller=ctrl, settle_s=3.0)
    CL = plant.close_loop(plant.generalized_plant(models.physical_model(PARAMS)), K)
    exact = norms.frequency_response(CL, np.array([10.0, 60.0]))[:, 0, 0]
    np.testing.assert_allclose(np.abs(m["gain"]), np.abs(exact), rtol=2e-3)


def test_phasor_fit_recovers_amplitude_and_phase():
    t = np.arange(0, 2, 1e-3)
    y = 0.3 * np.cos(7 * t + 0.4) + 0.05
    a = sweep.fit_phasor(t[: int(round(2 * np.pi / 7 * 2 / 1e-3))], y[: int(round(2 * np.pi / 7 * 2 / 1e-3))], 7.0)
    assert abs(a) == pytest.approx(0.3, rel=1e-3) and np.angle(a) == pytest.approx(0.4, abs=1e-3)
