"""Closed-loop formula against python-control's own interconnections."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest

from qcar.science import models, norms, plant


def _random_plant(rng, n=4, nw=2, nu=1, nz=2, ny=1, d22=True):
    sys = ct.rss(n, nz + ny, nw + nu)
    D = np.asarray(sys.D).copy()
    D += rng.normal(size=D.shape)
    if not d22:
        D[nz:, nw:] = 0
    return ct.ss(sys.A, sys.B, sys.C, D)


def test_close_loop_equals_statespace_lft(rng):
    for _ in range(10):
        P = _random_plant(rng)
        K = ct.rss(3, 1, 1)
        K = ct.ss(K.A, K.B, K.C, 0.3 * rng.normal(size=(1, 1)))
        mine = plant.close_loop(P, K)
        ref = P.lft(K, nu=1, ny=1)  # python-control's LFT (positive feedback)
        w = np.logspace(-2, 2, 50)
        np.testing.assert_allclose(norms.frequency_response(mine, w), norms.frequency_response(ref, w),
                                   rtol=1e-8, atol=1e-10)


def test_close_loop_equals_named_interconnect():
    """u = K y built from signal names with interconnect, no matrix algebra of ours."""
    G = models.appendix_c_n4s4_filtered()
    K = models.appendix_c_controller()
    Kn = ct.ss(K.A, K.B, K.C, K.D, inputs=["ymeas"], outputs=["uforce"], name="K")
    Gn = ct.ss(G.A, G.B, G.C, G.D, inputs=["w", "u"], outputs=["z", "y"], name="G")
    ic = ct.interconnect([Gn, Kn], connections=[["G.u", "K.uforce"], ["K.ymeas", "G.y"]],
                         inplist=["G.w"], outlist=["G.z"])
    P = plant.generalized_plant(G, performance=[models.FILTERED_ACCELERATION])
    w = np.logspace(-1, 3, 80)
    np.testing.assert_allclose(norms.frequency_response(plant.close_loop(P, K), w),
                               norms.frequency_response(ic, w), rtol=1e-9, atol=1e-12)


def test_thesis_feedback_formula_eq_5_13():
    """For D = 0 the closed loop is eq. 5.13-5.14: [[A + Bu Dc Cy, Bu Cc], [Bc Cy, Ac]]."""
    P = plant.generalized_plant(models.appendix_b())
    K = models.appendix_b_controller()
    CL = plant.close_loop(P, K)
    A, B = np.asarray(P.A), np.asarray(P.B)
    Bu, Cy = B[:, 1:], np.asarray(P.C)[1:]
    Ac, Bc, Cc, Dc = (np.asarray(m) for m in (K.A, K.B, K.C, K.D))
    np.testing.assert_allclose(CL.A, np.block([[A + Bu @ Dc @ Cy, Bu @ Cc], [Bc @ Cy, Ac]]))


def test_negative_feedback_is_not_the_convention():
    """feedback(G, K) (negative) on the N4S4 design is unstable; lft (positive) is stable."""
    P = plant.generalized_plant(models.appendix_c_n4s4_filtered(), performance=[models.FILTERED_ACCELERATION])
    K = models.appendix_c_controller()
    assert norms.is_stable(plant.close_loop(P, K))
    assert not norms.is_stable(plant.close_loop(P, -K))


def test_dimension_and_name_errors():
    P = plant.generalized_plant(models.appendix_b())
    with pytest.raises(ValueError, match="nmeas"):
        plant.close_loop(P, ct.rss(2, 2, 1))
    with pytest.raises(ValueError, match="no_such_signal"):
        plant.generalized_plant(models.appendix_b(), performance=["no_such_signal"])


def test_ill_posed_loop_is_refused():
    P = ct.ss([[-1.0]], [[1.0, 1.0]], [[1.0], [1.0]], [[0.0, 0.0], [0.0, 1.0]])
    with pytest.raises(plant.IllPosedLoopError):
        plant.close_loop(P, ct.ss([], [], [], [[1.0]]))
