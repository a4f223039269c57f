"""H∞ norm: analytic cases, two methods against each other, python-control's SLICOT routine."""

from __future__ import annotations

import math

import control as ct
import numpy as np
import pytest

from qcar.science import models, norms, plant


def second_order(zeta: float, wn: float) -> ct.TransferFunction:
    return ct.tf([wn**2], [1, 2 * zeta * wn, wn**2])


@pytest.mark.parametrize("method", ["hamiltonian", "grid"])
@pytest.mark.parametrize("zeta,wn", [(0.1, 10.0), (0.01, 3.0), (0.3, 250.0), (0.005, 1.0)])
def test_second_order_peak_is_analytic(method, zeta, wn):
    r = norms.hinf_norm(second_order(zeta, wn), method=method)
    assert r.value == pytest.approx(1 / (2 * zeta * math.sqrt(1 - zeta**2)), rel=1e-9)
    assert r.peak_frequency_rad_s == pytest.approx(wn * math.sqrt(1 - 2 * zeta**2), rel=1e-5)


@pytest.mark.parametrize("method", ["hamiltonian", "grid"])
def test_first_order_peaks_at_dc(method):
    r = norms.hinf_norm(ct.tf([3.0], [1.0, 0.5]), method=method)
    assert r.value == pytest.approx(6.0, rel=1e-10)
    assert r.peak_frequency_rad_s == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("method", ["hamiltonian", "grid"])
def test_feedthrough_dominated_peak_at_infinity(method):
    # (s + 1)/(s + 10) rises monotonically from 0.1 at DC to 1 as ω → ∞.
    r = norms.hinf_norm(ct.tf([1.0, 1.0], [1.0, 10.0]), method=method)
    assert r.value == pytest.approx(1.0, rel=1e-9)
    assert r.peak_frequency_rad_s == math.inf


@pytest.mark.parametrize("method", ["hamiltonian", "grid"])
def test_mimo_diagonal_is_largest_channel(method):
    g = ct.append(ct.ss(second_order(0.2, 5.0)), ct.ss(second_order(0.05, 40.0)))
    r = norms.hinf_norm(g, method=method)
    assert r.value == pytest.approx(1 / (2 * 0.05 * math.sqrt(1 - 0.05**2)), rel=1e-9)


def test_static_gain_is_largest_singular_value():
    D = np.array([[1.0, 2.0], [0.5, -1.0]])
    assert norms.hinf_norm(ct.ss([], [], [], D)).value == pytest.approx(np.linalg.norm(D, 2), rel=1e-12)


@pytest.mark.parametrize("method", ["hamiltonian", "grid"])
def test_discrete_time_matches_direct_evaluation(method):
    gd = ct.c2d(second_order(0.05, 20.0), 0.01, "zoh")
    r = norms.hinf_norm(gd, method=method)
    w = np.linspace(0.0, math.pi / 0.01, 200001)
    direct = np.abs(norms.frequency_response(gd, w)[:, 0, 0])
    assert r.value == pytest.approx(direct.max(), rel=1e-6)
    assert r.value >= direct.max() * (1 - 1e-12)


@pytest.mark.parametrize("seed", range(120))
def test_methods_agree_on_random_stable_systems(seed):
    # ct.rss draws from numpy's global generator: seed it for a repeatable case.
    # Its systems include repeated poles, the hard case for the Hamiltonian test.
    np.random.seed(seed)
    sys = ct.rss(np.random.randint(1, 9), np.random.randint(1, 3), np.random.randint(1, 3))
    a = norms.hinf_norm(sys, method="hamiltonian").value
    b = norms.hinf_norm(sys, method="grid").value
    assert b == pytest.approx(a, rel=1e-6)


def test_against_slicot_ab13dd():
    for key, d in models.DESIGNS.items():
        ol = plant.open_loop(plant.generalized_plant(d.evaluation_plant()))
        ref = float(ct.linfnorm(ol)[0])  # SLICOT AB13DD, an independent implementation
        assert norms.hinf_norm(ol).value == pytest.approx(ref, rel=1e-6), key


def test_unstable_system_raises_and_names_poles():
    with pytest.raises(norms.UnstableSystemError) as exc:
        norms.hinf_norm(ct.tf([1.0], [1.0, -2.0, 5.0]), what="test plant")
    msg = str(exc.value)
    assert "test plant" in msg and "1+2j" in msg.replace(" ", "")
    assert exc.value.poles.size == 2


def test_peak_gain_of_unstable_system_is_finite_and_matches_linfnorm():
    g = ct.ss(ct.tf([1.0], [1.0, -0.2, 4.0]))
    assert norms.peak_gain(g).value == pytest.approx(float(ct.linfnorm(g)[0]), rel=1e-6)


def test_imaginary_axis_pole_is_refused_even_for_peak_gain():
    with pytest.raises(norms.UnstableSystemError):
        norms.peak_gain(ct.tf([1.0], [1.0, 0.0, 4.0]))


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="method"):
        norms.hinf_norm(ct.tf([1], [1, 1]), method="bisect")
    with pytest.raises(ValueError, match="rtol"):
        norms.hinf_norm(ct.tf([1], [1, 1]), rtol=0.5)
