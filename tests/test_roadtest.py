"""Road tests: a diverging loop is stopped and kept, the implied rig parameters, the actuator figures."""

from __future__ import annotations

import numpy as np
import pytest

from qcar import models, roadtest, signals


def test_diverging_published_loop_is_stopped_with_its_samples_kept():
    # Appendix A's controller destabilises its plant (poles 2.53 ± 2.02j): on a saturated
    # MuJoCo rig the controller state runs off to infinity, and the run stops there.
    model = models.appendix_a()
    params = roadtest.rig_params_of(model)
    from qcar import results
    mj = roadtest.mujoco_backend(params, results.params("rig"))
    t = signals.time_vector(20.0, 1000.0)
    road = signals.road_profile(t, seed=1, n_sines=20, band_rad_s=(1.0, 100.0), peak_m=0.045)[0]
    out = roadtest.run(mj, road, 1000.0, models.appendix_a_controller(), "a")
    assert "aborted" in out and "not finite" in out["aborted"]
    assert 0 < out["aborted_at_s"] < 20.0
    assert np.all(np.isfinite(out[models.DEFLECTION]))
    m = roadtest.metrics(out, 1000.0)
    assert m["finite"] is False and m["within_continuous_force"] is False


def test_implied_parameters_rebuild_appendix_b():
    p = roadtest.rig_params_of(models.appendix_b())
    assert (p.m_s, p.m_u, p.k_s, p.k_t) == pytest.approx((20, 10, 100, 100))
    assert p.c == pytest.approx(27.0)
    G = models.physical_model(p)
    np.testing.assert_allclose(np.asarray(G.A), np.asarray(models.appendix_b().A), rtol=1e-12, atol=1e-12)


def test_appendix_a_masses_come_from_the_force_column_and_the_spring_ratio():
    p = roadtest.rig_params_of(models.appendix_a())
    assert p.m_s == pytest.approx(1.0) and p.m_u == pytest.approx(1.5, rel=1e-3)
    np.testing.assert_allclose(np.asarray(models.physical_model(p).A)[:, :2], np.asarray(models.appendix_a().A)[:, :2],
                               rtol=1e-3)


def test_metrics_against_xtb38_limits():
    t = np.arange(0, 1, 1e-3)
    sig = {models.FORCE: 200 * np.sin(10 * t), models.DEFLECTION: 0.01 * np.sin(10 * t),
           models.ACCELERATION: np.zeros_like(t)}
    m = roadtest.metrics(sig, 1000.0)
    assert m["force_peak_N"] == pytest.approx(200, rel=1e-4)
    assert not m["within_continuous_force"] and m["within_peak_force"]
    assert m["deflection_rate_peak_m_s"] == pytest.approx(0.1, rel=1e-3) and m["within_velocity"]
    assert m["deflection_acceleration_peak_m_s2"] == pytest.approx(1.0, rel=1e-2) and m["within_acceleration"]
