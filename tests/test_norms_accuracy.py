"""Norm accuracy on ill-conditioned near-optimal loops, against an extended-precision evaluation."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from qcar.science import hinf_problems as hp
from qcar.science import norms, plant, synthesis

warnings.filterwarnings("ignore", category=FutureWarning)


def _G_longdouble(A, B, C, D, w):
    """C (jωI - A)⁻¹ B + D by Gaussian elimination with partial pivoting in np.clongdouble."""
    n = A.shape[0]
    M = (1j * np.longdouble(w)) * np.eye(n, dtype=np.clongdouble) - A.astype(np.clongdouble)
    X = B.astype(np.clongdouble).copy()
    for k in range(n):
        piv = k + int(np.argmax(np.abs(M[k:, k])))
        M[[k, piv]], X[[k, piv]] = M[[piv, k]], X[[piv, k]]
        for i in range(k + 1, n):
            f = M[i, k] / M[k, k]
            M[i, k:] -= f * M[k, k:]
            X[i] -= f * X[k]
    for k in range(n - 1, -1, -1):
        X[k] = (X[k] - M[k, k + 1:] @ X[k + 1:]) / M[k, k]
    return np.asarray(C.astype(np.clongdouble) @ X + D, dtype=complex)


def _reference_norm(sys) -> float:
    """Dense log sweep then repeated zooming, every evaluation in extended precision."""
    A, B, C, D = (np.asarray(m, float) for m in (sys.A, sys.B, sys.C, sys.D))
    sig = lambda w: float(np.linalg.norm(_G_longdouble(A, B, C, D, w), 2))
    ws = np.geomspace(1e-4, 1e4, 1500)
    v = [sig(w) for w in ws]
    k = int(np.argmax(v))
    best = v[k]
    lo, hi = ws[max(k - 2, 0)], ws[min(k + 2, ws.size - 1)]
    for _ in range(12):
        x = np.linspace(lo, hi, 25)
        vx = [sig(w) for w in x]
        j = int(np.argmax(vx))
        best = max(best, vx[j])
        lo, hi = x[max(j - 1, 0)], x[min(j + 1, x.size - 1)]
    return best


@pytest.fixture(scope="module")
def near_optimal_loop():
    # A near-optimal Riccati controller (γ within 1e-7 of the optimum) on S&P Ex. 2.11: σ_max is flat
    # over a decade and cond(jωI - A) reaches 1e19; plain double evaluation overshot by 2.5e-6 (grid)
    # and the Hamiltonian iteration's eigenvalues lost their symmetry.
    p = hp.sp_example_2_11(1)
    g = synthesis.hinf_riccati(p.P, 1, 1, rtol=1e-7).gamma
    r = synthesis.riccati_controller(p.P, 1, 1, g)
    return plant.close_loop(p.P, r.K)


def test_both_methods_meet_the_documented_1e6_on_a_near_optimal_loop(near_optimal_loop):
    ref = _reference_norm(near_optimal_loop)
    for method in ("hamiltonian", "grid"):
        v = norms.hinf_norm(near_optimal_loop, method=method).value
        assert v == pytest.approx(ref, rel=1e-6), method


def test_certificate_is_sound_on_the_near_optimal_loop(near_optimal_loop):
    ref = _reference_norm(near_optimal_loop)
    assert not norms.certify_below(near_optimal_loop, ref * (1 - 2.5e-4))
    assert not norms.certify_below(near_optimal_loop, ref * (1 - 1e-6))
    assert norms.certify_below(near_optimal_loop, ref * (1 + 1e-3))


def test_certificate_works_in_discrete_time():
    import control as ct
    G = ct.ss(ct.tf([0.5], [1, -0.5], 1.0))      # peak 1 at z = 1
    assert norms.certify_below(G, 1.001) and not norms.certify_below(G, 0.999)
