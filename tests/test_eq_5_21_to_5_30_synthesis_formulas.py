"""§5.1.2's γ-test (eq. 5.21-5.25), central controller (eq. 5.26-5.30) and bisection, against references.

The references are independent of :mod:`qcar.science.printed_formulas`: the scalar H∞
problem's Riccati equations solved in closed form, the project's own verified
synthesis (:mod:`qcar.science.synthesis`), the closed-form norm of a second-order
system and :mod:`qcar.science.norms`.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np
import pytest
from scipy.optimize import brentq

from qcar.science import models, norms, plant, synthesis

from qcar.repro import paths, results
from qcar.science import printed_formulas as pf

A_SCALAR, B_SCALAR = 1.0, 2.0      # unstable plant, disturbance weight != control weight so a swap shows


def scalar_plant(a: float = A_SCALAR, b: float = B_SCALAR) -> ct.StateSpace:
    """x' = a x + b w + u, z = [x; u], y = x + v: already in the normal form of Doyle et al."""
    return ct.ss([[a]], [[b, 0.0, 1.0]], [[1.0], [0.0], [1.0]], [[0, 0, 0], [0, 0, 1], [0, 1, 0]])


def scalar_gamma_opt(swapped: bool, a: float = A_SCALAR, b: float = B_SCALAR) -> float:
    """Smallest γ with X Y = γ², X and Y the stabilising roots of the scalar Riccati equations.

    Standard: (1 - b²/γ²) X² - 2aX - 1 = 0 and (1 - 1/γ²) Y² - 2aY - b² = 0.
    Printed (B_u and B_w swapped in H, -B_u B_uᵀ in J): (b² - 1/γ²) X² - 2aX - 1 = 0 and
    (1 - 1/γ²) Y² - 2aY - 1 = 0.
    """
    def f(g: float) -> float:
        qx = (b * b - 1 / g**2) if swapped else (1 - b * b / g**2)
        qy = 1 - 1 / g**2
        X = (a + math.sqrt(a * a + qx)) / qx
        Y = (a + math.sqrt(a * a + qy * (1.0 if swapped else b * b))) / qy
        return X * Y - g * g
    lowest = (max(1.0, 1.0 / b) if swapped else max(1.0, b)) * (1 + 1e-12)
    return brentq(f, lowest, 1e3, xtol=1e-14)


def test_standard_gamma_test_gives_the_closed_form_optimum_and_qcar_agrees():
    nf = pf.normal_form(scalar_plant(), 1, 1)
    g = pf.optimal_gamma(nf)
    assert g["transitions"] == 1
    assert g["gamma_opt"] == pytest.approx(scalar_gamma_opt(False), rel=2e-6)
    assert g["gamma_opt"] == pytest.approx(1 + math.sqrt(6), rel=2e-6)   # a = 1, b = 2 in closed form
    ref = synthesis.hinf_riccati(scalar_plant(), 1, 1)
    assert ref.verified and ref.gamma == pytest.approx(g["gamma_opt"], rel=2e-3)


def test_printed_hamiltonians_give_the_closed_form_of_the_swapped_problem():
    nf = pf.normal_form(scalar_plant(), 1, 1)
    printed = pf.optimal_gamma(nf, h_form="printed", j_form="printed")["gamma_opt"]
    assert printed == pytest.approx(scalar_gamma_opt(True), rel=2e-6)
    assert printed < 0.9 * pf.optimal_gamma(nf)["gamma_opt"]


def test_hamiltonian_blocks_as_printed_and_standard():
    nf = pf.normal_form(scalar_plant(), 1, 1)
    g = 3.0
    np.testing.assert_allclose(pf.hamiltonian_h(nf, g), [[A_SCALAR, B_SCALAR**2 / g**2 - 1], [-1, -A_SCALAR]])
    np.testing.assert_allclose(pf.hamiltonian_h(nf, g, "printed"), [[A_SCALAR, 1 / g**2 - B_SCALAR**2], [-1, -A_SCALAR]])
    np.testing.assert_allclose(pf.hamiltonian_j(nf, g), [[A_SCALAR, 1 / g**2 - 1], [-B_SCALAR**2, -A_SCALAR]])
    np.testing.assert_allclose(pf.hamiltonian_j(nf, g, "printed"), [[A_SCALAR, 1 / g**2 - 1], [-1, -A_SCALAR]])
    with pytest.raises(ValueError, match="form"):
        pf.hamiltonian_h(nf, g, "swapped")


def regularised_tuned(eps: float = 0.01) -> ct.StateSpace:
    return synthesis.regularize(plant.generalized_plant(models.appendix_b()), 1, 1, eps, eps)


def test_central_controller_is_qcars_riccati_controller_and_meets_gamma():
    P = regularised_tuned()
    nf = pf.normal_form(P, 1, 1)
    g = 1.01 * pf.optimal_gamma(nf)["gamma_opt"]
    K = pf.central_controller(nf, pf.gamma_test(nf, g))
    ref = synthesis.riccati_controller(P, 1, 1, g)
    assert ref.feasible
    w = np.geomspace(1e-2, 1e3, 200)
    np.testing.assert_allclose(norms.frequency_response(K, w), norms.frequency_response(ref.K, w), rtol=1e-6)
    ok, value, _, why = synthesis.verify_controller(P, K, g, what="central controller")
    assert ok, why
    assert np.all(np.asarray(K.D) == 0)       # eq. 5.26: strictly proper


def test_printed_test_admits_gamma_below_the_optimum_whose_controller_misses_it():
    P = regularised_tuned()
    nf = pf.normal_form(P, 1, 1)
    g_std = pf.optimal_gamma(nf)["gamma_opt"]
    g_prt = pf.optimal_gamma(nf, h_form="printed")["gamma_opt"]
    assert g_prt < g_std
    g = math.sqrt(g_std * g_prt)
    assert not pf.gamma_test(nf, g).admissible
    t = pf.gamma_test(nf, g, h_form="printed")
    assert t.admissible
    ok, value, _, _ = synthesis.verify_controller(P, pf.central_controller(nf, t), g, what="printed H")
    assert not ok and value > g


def test_normal_form_refuses_plants_outside_it_naming_the_condition():
    with pytest.raises(ValueError, match="D12"):
        pf.normal_form(plant.generalized_plant(models.appendix_b()), 1, 1)      # D = 0
    phys = plant.generalized_plant(models.physical_model(models.QuarterCarParams.tuned()))
    with pytest.raises(ValueError, match="D12ᵀC1"):
        pf.normal_form(synthesis.regularize(phys, 1, 1, 0.01, 0.01), 1, 1)     # z sees F/m_s


def second_order(zeta: float = 0.1, wn: float = 10.0) -> ct.StateSpace:
    return ct.ss(ct.tf([wn**2], [1, 2 * zeta * wn, wn**2]))


def test_norm_hamiltonian_crosses_at_the_norm():
    G = second_order()
    exact = 1 / (2 * 0.1 * math.sqrt(1 - 0.01))
    assert pf.has_imaginary_axis_eigenvalue(pf.norm_hamiltonian(G, 0.999 * exact))
    assert not pf.has_imaginary_axis_eigenvalue(pf.norm_hamiltonian(G, 1.001 * exact))


@pytest.mark.parametrize("zeta,wn", [(0.1, 10.0), (0.3, 2.0), (0.05, 50.0)])
def test_corrected_bisection_returns_the_closed_form_norm(zeta, wn):
    G = second_order(zeta, wn)
    exact = 1 / (2 * zeta * math.sqrt(1 - zeta**2))
    lo, hi = pf.norm_bracket(G)
    assert lo <= exact <= hi
    r = pf.bisection_section_5_1_2(G, lo, hi, 1e-7)
    assert r["estimate"] == pytest.approx(exact, rel=1e-7)
    printed = pf.bisection_section_5_1_2(G, lo, hi, 1e-7, printed_estimate=True, printed_update=True)
    assert printed["estimate"] < 1e-6 * hi                  # (γ_u - γ_l)/2 of a collapsed bracket
    assert min(abs(printed["bracket"][0] - lo), abs(printed["bracket"][1] - hi)) < 1e-6 * hi   # onto an end


def test_corrected_bisection_agrees_with_qcar_norms_on_a_mimo_system_with_feedthrough():
    rng = np.random.default_rng(5212)
    A = rng.standard_normal((5, 5))
    A -= (np.max(np.linalg.eigvals(A).real) + 0.5) * np.eye(5)
    G = ct.ss(A, rng.standard_normal((5, 3)), rng.standard_normal((2, 5)), 0.3 * rng.standard_normal((2, 3)))
    lo, hi = pf.norm_bracket(G)
    est = pf.bisection_section_5_1_2(G, lo, hi, 1e-8)["estimate"]
    assert est == pytest.approx(norms.hinf_norm(G).value, rel=1e-7)


def test_bad_bisection_input_is_refused():
    with pytest.raises(ValueError, match="gamma_l"):
        pf.bisection_section_5_1_2(second_order(), 5.0, 1.0, 1e-6)
    with pytest.raises(ValueError, match="stable"):
        pf.norm_bracket(ct.ss(ct.tf([1], [1, -1])))


@pytest.mark.skipif(not paths.result("eq_5_21_to_5_30_synthesis_formulas").exists(), reason="stage not run")
def test_stage_results_read_as_the_report_says():
    v = results.read_json(paths.result("eq_5_21_to_5_30_synthesis_formulas"))["values"]
    g = v["gamma_test"]
    std = g["standard"]["gamma_opt"]["value"]
    assert std == pytest.approx(g["qcar_verified_gamma"]["value"], rel=2e-3)
    assert g["printed_h"]["gamma_opt"]["value"] < std
    assert g["controllers"]["standard"]["meets_bound"]["value"] is True
    assert g["controllers"]["printed_j"]["meets_bound"]["value"] is False
    b = v["bisection"]
    assert b["corrected"]["estimate"] == pytest.approx(b["analytic_norm"]["value"], rel=b["eps"])
    assert v["controller_structure"]["appendix_c_strictly_proper"]["value"] is False
