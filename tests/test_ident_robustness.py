"""Identification on data a student or lab may bring: the cases that used to give a silently wrong answer."""

from __future__ import annotations

import warnings
from pathlib import Path

import control as ct
import matplotlib
import numpy as np
import pytest
from scipy import linalg

from qcar.science import ident, order

matplotlib.use("Agg")
DATA = Path(__file__).parent / "data" / "ident"


def _model(sys: ct.StateSpace) -> ident.IdentifiedModel:
    return ident.IdentifiedModel(np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.C), np.asarray(sys.D),
                                 np.zeros(sys.nstates), float(sys.dt), np.array([]))


# A discrete model with a pole at z = -0.0666 beside a lightly damped pair (dt = 0.01 s)
DT = 0.01
_G2 = ct.c2d(ct.ss(ct.tf([100.0], [1.0, 2.0, 100.0])), DT)
NEG = _model(ct.ss(ct.parallel(_G2, ct.ss(ct.tf([0.3], [1.0, 0.0666], DT)))))


def test_negative_real_pole_is_refused_where_the_real_part_of_logm_was_wrong():
    z = np.linalg.eigvals(NEG.A)
    assert np.any(np.isclose(z, -0.0666))
    # what continuous() returned before: the real part of the principal logarithm, whose
    # zero-order-hold discretisation is not the model (the pole at -0.0666 comes back elsewhere)
    old = np.real(linalg.logm(NEG.A)) / DT
    back = np.linalg.eigvals(linalg.expm(old * DT))
    assert np.min(np.abs(back - (-0.0666))) > 0.1
    with pytest.raises(ident.IdentificationError, match=r"negative real axis \(z = -0.0666\)"):
        NEG.continuous()
    with pytest.raises(ident.IdentificationError, match="negative_real"):
        NEG.continuous(negative_real="real_part")


def test_augmented_equivalent_discretises_back_to_the_model_exactly():
    Gc = NEG.continuous(negative_real="augment")
    assert Gc.nstates == NEG.A.shape[0] + 1
    Gd = ct.c2d(Gc, DT)
    w = np.geomspace(0.1, 0.99 * np.pi / DT, 50)
    H = ct.ss(NEG.A, NEG.B, NEG.C, NEG.D, DT)
    h1 = np.array([complex(H(np.exp(1j * x * DT))) for x in w])
    h2 = np.array([complex(Gd(np.exp(1j * x * DT))) for x in w])
    np.testing.assert_allclose(h2, h1, rtol=1e-9)
    s = np.linalg.eigvals(np.asarray(Gc.A))
    nyq = s[np.abs(np.abs(s.imag) - np.pi / DT) < 1e-6]
    np.testing.assert_allclose(nyq.real, np.log(0.0666) / DT, rtol=1e-10)


def test_continuous_of_an_integrator_uses_the_hold_integral():
    """A pole at z = 1 makes A − I singular; the zero-order-hold integral gives Bc exactly (1/s and a lag)."""
    Gc = ct.ss(ct.tf([[[1.0], [2.0]]], [[[1.0, 0.0], [1.0, 3.0]]]))
    m = _model(ct.c2d(Gc, 0.05))
    back = m.continuous()
    w = np.array([0.3, 3.0, 30.0])
    np.testing.assert_allclose([np.asarray(back(1j * x)) for x in w], [np.asarray(Gc(1j * x)) for x in w], rtol=1e-9)


def test_pole_error_with_a_negative_real_pole_warns_and_measures_the_nyquist_mode():
    truth = ct.ss(ct.tf([100.0], [1.0, 2.0, 100.0]))
    with pytest.warns(ident.IdentificationWarning, match="negative real axis"):
        err, poles = ident.pole_error(NEG, truth)
    # the pair is recovered exactly; the extra mode does not pull it
    assert err < 1e-9
    assert np.sum(np.isclose(poles, (np.log(0.0666) + 1j * np.pi) / DT)) == 1
    assert np.sum(np.isclose(poles, (np.log(0.0666) - 1j * np.pi) / DT)) == 1
    # a truth whose nearest identified pole is the Nyquist mode: its distance, not a real-part artefact
    nyq = ct.ss(ct.tf([1.0], np.poly([(np.log(0.05) + 1j * np.pi) / DT, (np.log(0.05) - 1j * np.pi) / DT]).real))
    with pytest.warns(ident.IdentificationWarning):
        err2, _ = ident.pole_error(NEG, nyq)
    p = (np.log(0.05) + 1j * np.pi) / DT
    assert err2 == pytest.approx(abs(p - (np.log(0.0666) + 1j * np.pi) / DT) / abs(p), rel=1e-9)


def test_pole_error_with_a_true_integrator():
    truth = ct.ss(ct.tf([1.0], [1.0, 2.0, 0.0]))
    m = _model(ct.c2d(truth, 0.01))
    with pytest.raises(ident.IdentificationError, match="s = 0"):
        ident.pole_error(m, truth)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        err, _ = ident.pole_error(m, truth, floor_rad_s=0.1)
    assert np.isfinite(err) and err < 1e-8
    with pytest.raises(ident.IdentificationError, match="continuous"):
        ident.pole_error(m, ct.c2d(truth, 0.01), floor_rad_s=0.1)


def _siso_data(n: int = 600, seed: int = 1):
    G = ct.c2d(ct.ss(ct.tf([1.0], [1.0, 0.4, 4.0])), 0.05)
    u = np.random.default_rng(seed).normal(size=(n, 1))
    return G, u, ident.simulate(G, u)


def test_one_dimensional_records_are_one_channel():
    G, u, y = _siso_data()
    m1 = ident.n4sid(u[:, 0], y[:, 0], order=2, horizon=8, dt=0.05)
    m2 = ident.n4sid(u, y, order=2, horizon=8, dt=0.05)
    np.testing.assert_array_equal(m1.A, m2.A)
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(m1.A)), np.sort_complex(np.linalg.eigvals(G.A)),
                               atol=1e-8)
    with pytest.raises(ident.IdentificationError, match=r"u has shape \(1, 600\).*u\.T"):
        ident.n4sid(u.T, y, order=2, horizon=8, dt=0.05)


def test_nan_and_inf_are_named():
    _, u, y = _siso_data()
    y = y.copy()
    y[123, 0] = np.nan
    with pytest.raises(ident.IdentificationError, match="y holds 1 NaN.*sample 123 of channel 0"):
        ident.n4sid(u, y, order=2, horizon=8, dt=0.05)
    u = u.copy()
    u[7, 0] = np.inf
    with pytest.raises(ident.IdentificationError, match="^u holds"):
        order.select_order(u, y, horizon=8)


def test_near_integrator_radius_is_printed_with_its_distance_from_one():
    """A pole at z = 1.00001: the old 4-digit format printed 'spectral radius 1'."""
    A = np.array([[1.00001, 0.0], [0.0, 0.8]])
    G = ct.ss(A, [[1.0], [1.0]], [[1.0, 1.0]], [[0.0]], 1.0)
    u = np.random.default_rng(2).normal(size=(800, 1))
    y = ident.simulate(G, u)
    with pytest.raises(ident.IdentificationError, match=r"spectral radius 1\.00001\d*, 1 \+ 1e-05"):
        ident.n4sid(u, y, order=2, horizon=8, dt=1.0)
    m = ident.n4sid(u, y, order=2, horizon=8, dt=1.0, allow_unstable=True)
    assert m.info["spectral_radius"] == pytest.approx(1.00001, abs=1e-9)


def test_sample_rule_is_slicot_ib01ad_bound():
    _, u, y = _siso_data(n=2 * (1 + 1 + 1) * 8 - 1)
    ident.n4sid(u, y, order=2, horizon=8, dt=0.05)           # exactly the bound: accepted, and exact (noise-free)
    with pytest.raises(ident.IdentificationError, match="needs at least 2 \\(m \\+ l \\+ 1\\) horizon - 1 = 47"):
        ident.n4sid(u[:-1], y[:-1], order=2, horizon=8, dt=0.05)


def test_oe_refine_keeps_the_best_stable_iterate_on_a_real_record():
    """DaISy power plant, order 7 from the unweighted subspace step: Levenberg-Marquardt ends with |z| = 1.012."""
    d = np.loadtxt(DATA / "powerplant.txt")
    u, y = d[:, 1:6], d[:, 6:9]
    m = ident.n4sid(u, y, order=7, horizon=10, dt=1228.8, normalise=False)
    with pytest.warns(ident.IdentificationWarning, match="unstable"):
        r = ident.oe_refine(m, u, y, nfev_per_parameter=20)
    assert r.info["stable_fallback"] and r.info["final_spectral_radius"] > 1
    assert np.max(np.abs(np.linalg.eigvals(r.A))) < 1
    # the returned cost is recomputed independently (dlsim) and beats the start
    assert r.info["cost_refined"] < r.info["cost_start"]
    from scipy import signal
    yhat = np.atleast_2d(signal.dlsim((r.A, r.B, r.C, r.D, 1.0), u, x0=r.x0)[1])
    assert np.sum(((y - yhat) / y.std(axis=0)) ** 2) == pytest.approx(r.info["cost_refined"], rel=1e-9)


def test_order_selection_on_a_known_fourth_order_system():
    """Van Overschee & De Moor's det_demo system (book 1996, software demo): order 4, two outputs, two inputs."""
    A = np.array([[0.603, 0.603, 0, 0], [-0.603, 0.603, 0, 0], [0, 0, -0.603, -0.603], [0, 0, 0.603, -0.603]])
    B = np.array([[1.1650, -0.6965], [0.6268, 1.6961], [0.0751, 0.0591], [0.3516, 1.7971]])
    C = np.array([[0.2641, -1.4462, 1.2460, 0.5774], [0.8717, -0.7012, -0.6390, -0.3600]])
    D = np.array([[-0.1356, -1.2704], [-1.3493, 0.9846]])
    G = ct.ss(A, B, C, D, 1.0)
    rng = np.random.default_rng(4)
    u = rng.normal(size=(1000, 2))
    y = ident.simulate(G, u) + 0.05 * rng.normal(size=(1000, 2))
    uv = rng.normal(size=(600, 2))
    yv = ident.simulate(G, uv) + 0.05 * rng.normal(size=(600, 2))
    sel = order.select_order(u, y, horizon=8, max_order=7, validation=(uv, yv))
    assert all(sel.recommended[r] == 4 for r in ("aic", "bic", "cv", "noise_floor")), sel.recommended
    m = ident.n4sid(u, y, order=4, horizon=8, dt=1.0)
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(m.A)), np.sort_complex(np.linalg.eigvals(A)),
                               atol=0.01)
    import matplotlib.figure
    fig = matplotlib.figure.Figure()
    ax = fig.add_subplot()
    assert order.plot_order_selection(sel, ax) is ax
    assert len(ax.lines) >= 1 + len(sel.recommended)
    with pytest.raises(ident.IdentificationError, match="rules"):
        order.select_order(u, y, horizon=8, rules=("elbow",))
