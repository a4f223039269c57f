"""Road tests: a diverging loop is stopped and kept, the implied rig parameters, the actuator figures."""

from __future__ import annotations

import numpy as np
import pytest

from qcar.science import models

from qcar.sim import roadtest, signals


def test_diverging_published_loop_is_stopped_with_its_samples_kept():
    # Appendix A's controller destabilises its plant (poles 2.53 ± 2.02j): on a saturated
    # MuJoCo rig the controller state runs off to infinity, and the run stops there.
    model = models.appendix_a()
    params = roadtest.rig_params_of(model)
    from qcar.repro import results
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


def _assembled_loop(M) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Plant and controller matrices, and the continuous loop road → u with u = K y, assembled by hand."""
    G, K = M.evaluation_plant, M.controller
    A, B, C = (np.asarray(x, dtype=float) for x in (G.A, G.B, G.C))
    iy = list(G.output_labels).index(models.DEFLECTION)
    Ak, Bk, Ck, Dk = (np.asarray(x, dtype=float) for x in (K.A, K.B, K.C, K.D))
    Br, Bu, Cy = B[:, :1], B[:, 1:2], C[iy:iy + 1]
    Acl = np.block([[A + Bu @ Dk @ Cy, Bu @ Ck], [Bk @ Cy, Ak]])
    Bcl = np.vstack([Br, np.zeros((Ak.shape[0], 1))])
    Ccl = np.hstack([Dk @ Cy, Ck])
    return Acl, Bcl, Ccl, A, B, Cy


def _sampled_peak(M, road: np.ndarray, fs: float) -> float:
    """The 1 kHz loop by hand: ZOH plant, bilinear (Tustin) controller, u_k from y_k = C_y x_k."""
    import scipy.signal
    G, K = M.evaluation_plant, M.controller
    _, _, _, A, B, Cy = _assembled_loop(M)
    Ad, Bd, *_ = scipy.signal.cont2discrete((A, B, np.asarray(G.C), np.asarray(G.D)), 1 / fs, method="zoh")
    Akd, Bkd, Ckd, Dkd, _ = scipy.signal.cont2discrete(tuple(np.asarray(x, dtype=float) for x in (K.A, K.B, K.C, K.D)),
                                                       1 / fs, method="bilinear")
    Bud, Brd = Bd[:, 1:2], Bd[:, :1]
    Ad_cl = np.block([[Ad + Bud @ Dkd @ Cy, Bud @ Ckd], [Bkd @ Cy, Akd]])
    Bd_cl = np.vstack([Brd, np.zeros((Akd.shape[0], 1))])
    Cu = np.hstack([Dkd @ Cy, Ckd])
    _, u, _ = scipy.signal.dlsim((Ad_cl, Bd_cl, Cu, np.zeros((1, 1)), 1 / fs), road)
    return float(np.max(np.abs(u)))


@pytest.mark.parametrize("key", ["mathematical", "tuned", "n4s4"])
def test_members_drawn_as_stable_are_stable_and_their_force_matches_direct_simulations(key):
    import scipy.linalg
    import scipy.signal
    from qcar.repro import results
    kept, draws = roadtest.stable_members(key, 1, seed=11)
    assert draws >= 1
    _, M = kept[0]
    Acl, Bcl, Ccl, *_ = _assembled_loop(M)
    assert np.max(scipy.linalg.eigvals(Acl).real) < 0
    sec = results.params("road_test")
    fs = float(sec["sample_rate_Hz"])
    profile = roadtest.roads(sec)[:1]
    road = profile[0][0]
    peak = roadtest.linear_peak_force(M.evaluation_plant, M.controller, profile, fs)
    # The same sampled loop written out by hand: equal to round-off.
    assert peak == pytest.approx(_sampled_peak(M, road, fs), rel=1e-6)
    # The continuous loop: the 1 kHz implementation (hold, Tustin) shifts the peak by up to 2 %
    # for Appendix A's 1400 rad/s closed-loop poles, far less for the slower loops.
    t = np.arange(road.size) / fs
    _, y, _ = scipy.signal.lsim((Acl, Bcl, Ccl, np.zeros((1, 1))), road, t)
    assert peak == pytest.approx(float(np.max(np.abs(y))), rel=0.03 if key == "mathematical" else 0.01)


def test_rounding_set_forces_count_unstable_members_as_exceeding():
    from qcar.repro import results
    sec = dict(results.params("road_test"), duration_s=2.0)
    rr = roadtest.rounding_set_forces("tuned", sec, 137.0, n_stable=2, seed=5)
    assert rr["n_stable"] == 2 and rr["n_draws"] > 2            # Appendix B: about a fifth of the set is stable
    assert rr["exceeds_range"] == [False, True]                  # stable members within, unstable beyond
    assert rr["exceeds_fraction"] == pytest.approx((rr["n_draws"] - 2) / rr["n_draws"])
    assert rr["stable_peak_force_N"]["range"][1] < 137.0
