"""The §5.1.2 assumption list (qcar.science.synthesis.section_5_1_2_assumptions) on plants whose answers are known."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest
import scipy.signal

from qcar.science import models, plant, synthesis


def _plant(A, B1, B2, C1, C2, D11=0.0, D12=1.0, D21=1.0, D22=0.0) -> ct.StateSpace:
    A = np.atleast_2d(A)
    B = np.hstack([np.atleast_2d(B1).reshape(-1, 1), np.atleast_2d(B2).reshape(-1, 1)])
    C = np.vstack([np.atleast_2d(C1), np.atleast_2d(C2)])
    return ct.ss(A, B, C, [[D11, D12], [D21, D22]])


def test_textbook_plant_satisfies_all_five():
    # unstable integrator-like plant, z = x + u, y = x + w (Zhou, Doyle & Glover's standard problem)
    P = _plant([[1.0]], [0.5], [2.0], [[1.0]], [[1.0]])
    r = synthesis.section_5_1_2_assumptions(P, 1, 1)
    assert r["bullets"] == [True] * 5
    assert r["evidence"]["P12_methods_agree"] and r["evidence"]["P21_methods_agree"]


def test_each_bullet_fails_on_a_plant_built_to_break_it():
    base = dict(A=[[1.0, 0.0], [0.0, -1.0]], B1=[1.0, 1.0], B2=[1.0, 1.0], C1=[[1.0, 1.0]], C2=[[1.0, 1.0]])
    assert synthesis.section_5_1_2_assumptions(_plant(**base), 1, 1)["bullets"][:2] == [True, True]
    # the unstable mode not reached by u: bullet 1
    r = synthesis.section_5_1_2_assumptions(_plant(**{**base, "B2": [0.0, 1.0]}), 1, 1)
    assert not r["bullets"][0] and not r["checks"]["A_Bu_stabilizable"]
    # the unstable mode not seen by z: bullet 2 (and only its detectability half)
    r = synthesis.section_5_1_2_assumptions(_plant(**{**base, "C1": [[0.0, 1.0]]}), 1, 1)
    assert not r["bullets"][1] and r["checks"]["A_Bw_stabilizable"] and not r["checks"]["Cz_A_detectable"]
    # no control weight and a noise-free measurement (the thesis's D = 0): bullet 3
    r = synthesis.section_5_1_2_assumptions(_plant(**base, D12=0.0, D21=0.0), 1, 1)
    assert not r["bullets"][2] and not r["checks"]["D12tD12_full_rank"] and not r["checks"]["D21D21t_full_rank"]


def test_an_undamped_transmission_zero_on_the_axis_is_found_where_a_grid_steps_over_it():
    # z/u = (s² + 3) / (s + 1)²: zeros ±j√3, between the points of a frequency grid
    num, den = [1.0, 0.0, 3.0], [1.0, 2.0, 1.0]
    A, B2, C1, D12 = scipy.signal.tf2ss(num, den)
    n = A.shape[0]
    P = ct.ss(A, np.hstack([np.ones((n, 1)), B2]), np.vstack([C1, np.ones((1, n))]), [[0.0, D12[0, 0]], [1.0, 0.0]])
    r = synthesis.section_5_1_2_assumptions(P, 1, 1)
    zeros = sorted(complex(*z).imag for z in r["evidence"]["P12_zeros_on_axis"])
    assert zeros == pytest.approx([-np.sqrt(3), np.sqrt(3)], rel=1e-10)
    assert not r["bullets"][3]
    assert r["evidence"]["P12_check_assumptions_says_full_rank"] is False and r["evidence"]["P12_methods_agree"]
    # The grid alone (kept only as a fallback) steps over them.
    m = synthesis.partition(P, 1, 1)
    pencil = lambda s: np.block([[m["A"] - s * np.eye(n), m["B2"]], [m["C1"], m["D12"]]])  # noqa: E731
    assert synthesis._imag_axis_rank(pencil, n + 1, m["A"], 1.0)[0] is True


def test_invariant_zeros_are_the_numerator_roots_of_a_siso_channel():
    G = models.appendix_b()
    A, B, C, D = (np.asarray(m) for m in (G.A, G.B, G.C, G.D))
    num, _ = scipy.signal.ss2tf(A, B[:, 1:], C[:1], D[:1, 1:])   # force -> acceleration: 0.15 s² + 0.5 (eq. 4.49)
    roots = np.roots(np.trim_zeros(np.round(num[0], 12), "f"))
    z = synthesis.invariant_zeros(A, B[:, 1:], C[:1], D[:1, 1:])
    assert np.sort_complex(z) == pytest.approx(np.sort_complex(roots), abs=1e-9)
    with pytest.raises(ValueError, match="square"):
        synthesis.invariant_zeros(A, B, C[:1], D[:1])


def test_the_tuned_plant_fails_the_rank_conditions_at_the_zeros_of_eq_4_49_and_eq_4_46():
    # eq. 4.49: F -> acceleration has zeros s² = -0.5/0.15; eq. 4.46: road -> deflection has a double zero at 0
    r = synthesis.section_5_1_2_assumptions(plant.generalized_plant(models.appendix_b()), 1, 1)
    w = sorted(abs(complex(*z)) for z in r["evidence"]["P12_zeros_on_axis"])
    assert w == pytest.approx([np.sqrt(0.5 / 0.15)] * 2, rel=1e-9)
    assert all(abs(complex(*z)) < 1e-6 for z in r["evidence"]["P21_zeros_on_axis"])
    assert r["bullets"] == [True, True, False, False, False]
