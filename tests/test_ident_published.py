"""The identification tools against published examples (SLICOT, DaISy via SLICOT's toolbox, MATLAB documentation).

Data files are in tests/data/ident (sources and licences in its README).
Printed published values carry 4 decimals; tolerances follow from that.
"""

from __future__ import annotations

from pathlib import Path

import control as ct
import numpy as np
import pytest
from scipy import signal

from qcar.science import ident, order

DATA = Path(__file__).parent / "data" / "ident"


def _ib01() -> tuple[np.ndarray, np.ndarray]:
    """SLICOT IB01AD/IB01BD/IB01CD example data: 1000 inputs, then 1000 outputs (one input, one output)."""
    d = np.loadtxt(DATA / "IB01AD.dat", skiprows=2)
    return d[:1000], d[1000:]


# SLICOT-Reference examples/results/IB01AD.res (NOBR = 15, METH = 'M', TOL = -1)
IB01AD_SV = [69.8841, 14.9963, 3.6675, 1.9677, 0.3000, 0.2078, 0.1651, 0.1373, 0.1133, 0.1059, 0.0856, 0.0784,
             0.0733, 0.0678, 0.0571]
# SLICOT-Reference examples/results/IB01BD.res and IB01CD.res (n = 4, A and C by MOESP)
IB01_A = np.array([[0.8924, 0.3887, 0.1285, 0.1716], [-0.0837, 0.6186, -0.6273, -0.4582],
                   [0.0052, 0.1307, 0.6685, -0.6755], [0.0055, 0.0734, -0.2148, 0.4788]])
IB01_C = np.array([[-0.4442, 0.6663, 0.3961, 0.4102]])
# IB01CD.res: B, D and x0 by least squares for the A, C above (JOB 'D', COMUSE 'C', JOBX0 'X')
IB01CD_B = np.array([[-0.2150], [-0.1962], [0.0511], [0.0373]])
IB01CD_D = np.array([[-0.0018]])
IB01CD_X0 = np.array([-11.4329, -0.6767, 0.0472, 0.3600])


def test_slicot_ib01ad_singular_values_and_order():
    """IB01AD's 15 printed singular values are those of the unnormalised L32 (without the 1/√columns scale)."""
    u, y = _ib01()
    s = order.hankel_singular_values(u, y, horizon=15, normalise=False, scale="none")
    np.testing.assert_allclose(s, IB01AD_SV, rtol=0, atol=5.1e-5)   # printed to 4 decimals
    # IB01OD with TOL < 0 takes the largest logarithmic gap: printed order 4
    sel = order.select_order(u, y, horizon=15, rules=("gap",), normalise=False)
    assert sel.recommended["gap"] == 4
    # a SISO record's singular values only scale with the output's variance: normalising keeps the ratios
    s_n = order.hankel_singular_values(u, y, horizon=15)
    np.testing.assert_allclose(s_n / s_n[0], s / s[0], rtol=1e-10)


def test_slicot_ib01bd_poles():
    """The order-4 A of IB01BD (MOESP) has the eigenvalues of ours, within the printed 4 decimals."""
    u, y = _ib01()
    ref = np.sort_complex(np.linalg.eigvals(IB01_A))
    for normalise in (False, True):
        m = ident.n4sid(u, y, order=4, horizon=15, dt=1.0, normalise=normalise)
        got = np.sort_complex(np.linalg.eigvals(m.A))
        # a 5e-5 rounding of each of 16 entries moves an eigenvalue by up to ~ 4·5e-5 times the eigenvector condition
        np.testing.assert_allclose(got, ref, atol=4e-4)


def test_slicot_ib01cd_b_d_and_initial_state():
    """B, D, x0 by least squares (IB01CD) agree with ours as basis-free quantities: Markov parameters and free response."""
    u, y = _ib01()
    m = ident.n4sid(u, y, order=4, horizon=15, dt=1.0, normalise=False)
    k = np.arange(60)
    h_ref = np.array([(IB01_C @ np.linalg.matrix_power(IB01_A, i) @ IB01CD_B).item() for i in k])
    h_got = np.array([(m.C @ np.linalg.matrix_power(m.A, i) @ m.B).item() for i in k])
    f_ref = np.array([(IB01_C @ np.linalg.matrix_power(IB01_A, i) @ IB01CD_X0).item() for i in k])
    f_got = np.array([(m.C @ np.linalg.matrix_power(m.A, i) @ m.x0).item() for i in k])
    # the printed A, B, C carry 5e-5 rounding each: ~1e-3 of the peak Markov parameter over 60 steps
    np.testing.assert_allclose(h_got, h_ref, atol=2e-3 * np.abs(h_ref).max())
    np.testing.assert_allclose(f_got, f_ref, atol=2e-3 * np.abs(f_ref).max())
    assert m.D.item() == pytest.approx(IB01CD_D.item(), abs=2e-4)


def _powerplant():
    d = np.loadtxt(DATA / "powerplant.txt")
    return d[:, 1:6], d[:, 6:9]


def test_daisy_power_plant_short_record_and_published_stability():
    """DaISy 96-003 (200 samples, 5 inputs, 3 outputs) at s = 10, as SLICOT's slidemo5.m.

    The demo says: 'A 6-order model is good enough' and, for orders 4 to 9,
    'The system is unstable for n = 4 and n = 5'.  The old sample rule
    (columns ≥ 10·s·(m + l) = 800 of 181) refused this record.
    """
    u, y = _powerplant()
    assert 200 - 2 * 10 + 1 < 10 * 10 * (5 + 3)
    assert ident.min_samples(10, 5, 3) <= 200
    for n in (4, 5):
        with pytest.raises(ident.IdentificationError, match="unstable"):
            ident.n4sid(u, y, order=n, horizon=10, dt=1228.8, normalise=False)
    for n in (6, 7, 8, 9):
        m = ident.n4sid(u, y, order=n, horizon=10, dt=1228.8, normalise=False)
        assert np.max(np.abs(np.linalg.eigvals(m.A))) < 1
    with pytest.raises(ident.IdentificationError, match="too few"):
        ident.n4sid(u, y, order=6, horizon=12, dt=1228.8)     # 2 (5 + 3 + 1) 12 - 1 = 215 > 200


def test_daisy_robot_arm_order_four():
    """DaISy 96-009 flexible robot arm, s = 20: SLICOT's slidemo1.m takes the default order estimate ('A 4-order model is good enough')."""
    d = np.loadtxt(DATA / "robot_arm.txt")
    sel = order.select_order(d[:, 0], d[:, 1], horizon=20, max_order=10, rules=("gap",), normalise=False)
    assert sel.recommended["gap"] == 4
    m = ident.n4sid(d[:, 0], d[:, 1], order=4, horizon=20, dt=1.0)
    assert ident.fit_percent(d[:, 1:], ident.simulate(m.ss(), d[:, :1], m.x0))[0] > 90


def test_daisy_cd_player_arm_order_eight_and_gap_undercount():
    """DaISy CD-player arm (2048 samples, 2 inputs, 2 outputs, detrended, s = 15), order 8 in SLICOT's cmp_ident.m
    (the order used by Sima, Sima & Van Huffel, J. Comput. Appl. Math. 170, 2004).

    The largest-gap rule gives 1 (the first singular value stands out); both information criteria give 8.
    """
    d = np.loadtxt(DATA / "CD_player_arm.txt")
    u, y = signal.detrend(d[:, :2], axis=0), signal.detrend(d[:, 2:], axis=0)
    sel = order.select_order(u, y, horizon=15, max_order=12, rules=("gap", "aic", "bic"))
    assert sel.recommended["gap"] == 1
    assert sel.recommended["aic"] == 8 and sel.recommended["bic"] == 8


def test_matlab_d2c_example():
    """MATLAB d2c documentation: H = tf([1 -1],[1 1 0.3],0.1) gives Hc = (121.7 s + 3.668e-12)/(s^2 + 12.04 s + 776.7)."""
    H = ct.ss(ct.tf([1.0, -1.0], [1.0, 1.0, 0.3], 0.1))
    m = ident.IdentifiedModel(np.asarray(H.A), np.asarray(H.B), np.asarray(H.C), np.asarray(H.D), np.zeros(2), 0.1,
                              np.array([]))
    tf = ct.tf(m.continuous())
    num, den = np.ravel(tf.num[0][0]), np.ravel(tf.den[0][0])
    num, den = num / den[0], den / den[0]
    np.testing.assert_allclose(den, [1.0, 12.04, 776.7], rtol=5e-4)
    assert num[-2] == pytest.approx(121.7, rel=5e-4) and abs(num[-1]) < 1e-6 * num[-2]


def test_matlab_d2c_negative_real_pole_example():
    """MATLAB's 'Convert Discrete-Time System to Continuous Time': G = zpk(-0.5, [-2, 5], 1, 0.1) has the real
    negative pole -2; d2c warns 'The model order was increased to handle real negative poles' and prints
    Gcz = 2.6663 (s^2 + 14.28 s + 780.9) / ((s - 16.09)(s^2 - 13.86 s + 1035)).
    """
    G = ct.ss(ct.zpk([-0.5], [-2.0, 5.0], 1.0, 0.1))
    m = ident.IdentifiedModel(np.asarray(G.A), np.asarray(G.B), np.asarray(G.C), np.asarray(G.D), np.zeros(2), 0.1,
                              np.array([]))
    with pytest.raises(ident.IdentificationError, match="negative real axis"):
        m.continuous()
    Gc = m.continuous(negative_real="augment")
    assert Gc.nstates == 3
    ref = ct.tf(2.6663 * np.array([1.0, 14.28, 780.9]), np.polymul([1.0, -16.09], [1.0, -13.86, 1035.0]))
    w = np.array([0.5, 5.0, 20.0, 30.0])
    np.testing.assert_allclose([complex(Gc(1j * x)) for x in w], [complex(ref(1j * x)) for x in w], rtol=2e-3)
