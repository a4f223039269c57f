"""qcar.science.derivation: the numerical Lagrange and Newton derivations, and Chapter 2's formulas."""

from __future__ import annotations

import numpy as np
import pytest

from qcar.science import derivation, models

PARAMS = [models.QuarterCarParams(m_s=23, m_u=7, k_s=1900, k_t=6100, c=37),
          models.QuarterCarParams.tuned(),
          models.QuarterCarParams(m_s=1.0, m_u=1.5, k_s=500, k_t=3000, c=0.0)]


@pytest.mark.parametrize("p", PARAMS)
def test_lagrange_newton_and_the_model_agree(p):
    G = models.physical_model(p)
    for eom in (derivation.lagrange(p), derivation.newton(p), derivation.printed_eq_4_22(p)):
        A, B = derivation.state_space(eom)
        np.testing.assert_allclose(A, G.A, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(B, G.B, rtol=1e-9, atol=1e-12)


def test_the_finite_differences_do_not_depend_on_the_step():
    p = PARAMS[0]
    for h in (1e-1, 1e-3, 1.0):
        A, B = derivation.state_space(derivation.lagrange(p, h=h))
        np.testing.assert_allclose(A, models.physical_model(p).A, rtol=1e-9, atol=1e-8)


def test_printed_newton_lines_differ_where_the_signs_are_flipped():
    p = PARAMS[0]
    A, B = derivation.state_space(derivation.newton(p))
    A34, B34 = derivation.state_space(derivation.printed_eq_4_34(p))
    np.testing.assert_allclose(A34, A, atol=1e-9)
    np.testing.assert_allclose(B34[:, 0], B[:, 0], atol=1e-12)
    np.testing.assert_allclose(B34[:, 1], -B[:, 1], atol=1e-12)       # the actuator force sign
    A31, _ = derivation.state_space(derivation.printed_eq_4_31(p))
    assert not np.allclose(A31[2:, :2], A[2:, :2])                     # the spring force sign
    np.testing.assert_allclose(A31[2:, 2:], A[2:, 2:], atol=1e-9)       # damping as derived


def test_single_dof_matches_the_chapter_2_formulas():
    m, k, zeta = 3.0, 50.0, 0.3
    c = 2 * zeta * np.sqrt(k * m)
    G = models.single_dof(m, k, c)
    wn = np.sqrt(k / m)
    r = np.array([0.2, 0.9, 1.0, 1.5, 3.0])
    H = np.array([np.asarray(G(1j * wn * x))[0] for x in r])
    np.testing.assert_allclose(np.abs(H[:, 0]), derivation.transmissibility_eq_2_30(r, zeta), rtol=1e-12)
    np.testing.assert_allclose(np.abs(H[:, 1]) * k, derivation.amplitude_eq_2_22(r, zeta), rtol=1e-12)
    np.testing.assert_allclose(np.angle(H[:, 1]), derivation.phase_eq_2_23(r, zeta), atol=1e-12)
    assert derivation.zeta_eq_2_9(m, k, c) == pytest.approx(zeta)
    assert derivation.zeta_eq_2_13(m, k, c) == pytest.approx(2 * zeta)
    lam = np.linalg.eigvals(G.A)
    assert -lam[0].real / abs(lam[0]) == pytest.approx(zeta)
