"""μ bounds against published values, an independent implementation and analytic cases."""

from __future__ import annotations

import warnings

import control as ct
import numpy as np
import pytest
import slycot

from qcar.science import models, mu, robust, uncertain

# SLICOT's documentation example for AB13MD (SLICOT-Reference, doc/AB13MD.html, "Program Data" and
# "Program Results"): a 6×6 complex matrix, blocks 1,1,2,1,1 of types real, real, complex, complex,
# complex.  Published result: "The value of the structured singular value is 0.4174753408D+02".
AB13MD_ROWS = [
    [-1 + 6j, 2 - 3j, 3 + 8j, 3 + 8j, -5 - 9j, -6 + 2j],
    [4 + 2j, -2 + 5j, -6 - 7j, -4 + 11j, 8 - 7j, 12 - 1j],
    [5 - 4j, -4 - 8j, 1 - 3j, -6 + 14j, 2 - 5j, 4 + 16j],
]
AB13MD_Z = np.array(AB13MD_ROWS * 2)
AB13MD_STRUCTURE = mu.Structure.of(("real", 1), ("real", 1), ("complex", 2), ("complex", 1), ("complex", 1))
AB13MD_PUBLISHED = 41.74753408  # printed with 10 significant digits (D17.10)


@pytest.fixture(autouse=True)
def _quiet_cvxpy():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        yield


def test_published_ab13md_example_upper_bound():
    ub = mu.upper_bound(AB13MD_Z, AB13MD_STRUCTURE)
    # The bisection stops at rtol = 1e-7 of the bracket; the value is then recomputed from the certificate,
    # so it is a valid bound within that width above the optimum and never below it.
    assert ub.value == pytest.approx(AB13MD_PUBLISHED, rel=2e-7)
    assert ub.value >= AB13MD_PUBLISHED * (1 - 5e-10 / 41.7)


def test_published_ab13md_example_lower_bound_closes_the_gap():
    low = mu.lower_bound(AB13MD_Z, AB13MD_STRUCTURE, upper=AB13MD_PUBLISHED)
    assert low.value <= AB13MD_PUBLISHED * (1 + 1e-9)
    assert low.value >= AB13MD_PUBLISHED * (1 - 1e-6)  # this example has no gap between the bounds
    # Independent check of the certificate: Δ = Q/μ_lb is in the structure and makes I − MΔ singular.
    Delta = low.delta
    assert np.linalg.norm(Delta, 2) == pytest.approx(1 / low.value, rel=1e-9)
    off = Delta.copy()
    for sl in AB13MD_STRUCTURE.slices():
        off[sl, sl] = 0
    assert np.abs(off).max() == 0
    assert np.abs(Delta[0, 0].imag) == 0 and np.abs(Delta[1, 1].imag) == 0  # real blocks stay real
    sv = np.linalg.svd(np.eye(6) - AB13MD_Z @ Delta, compute_uv=False)
    assert sv[-1] < 1e-8 * sv[0]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_lmi_agrees_with_slicot_ab13md(seed):
    rng = np.random.default_rng(seed)
    M = rng.normal(size=(5, 5)) + 1j * rng.normal(size=(5, 5))
    s = mu.Structure.of(("real", 1), ("complex", 1), ("real", 1), ("complex", 2))
    ours = mu.upper_bound(M, s).value
    theirs = slycot.ab13md(M, np.array([1, 1, 1, 2]), np.array([1, 2, 1, 2]))[0]
    assert ours == pytest.approx(theirs, rel=1e-5)
    # Our slicot path re-derives the bound from AB13MD's own (D, G): equal to what it reports within its
    # iteration's accuracy, and never below it by more than rounding.
    rechecked = mu.upper_bound(M, s, method="slicot").value
    assert rechecked == pytest.approx(theirs, rel=1e-7)
    assert rechecked >= theirs * (1 - 1e-12)


def test_full_complex_block_is_the_largest_singular_value():
    rng = np.random.default_rng(5)
    M = rng.normal(size=(4, 4)) + 1j * rng.normal(size=(4, 4))
    b = mu.bounds(M, mu.Structure.of(("complex", 4)))
    sigma = np.linalg.norm(M, 2)
    assert b.upper == pytest.approx(sigma, rel=1e-7)
    assert b.lower == pytest.approx(sigma, rel=1e-7)


def test_repeated_real_scalar_is_the_largest_real_eigenvalue():
    rng = np.random.default_rng(7)
    M = rng.normal(size=(4, 4))
    lam = np.linalg.eigvals(M)
    expected = np.max(np.abs(lam[np.abs(lam.imag) < 1e-12].real))
    b = mu.bounds(M, mu.Structure.of(("real", 4)))
    assert b.lower == pytest.approx(expected, rel=1e-9)
    assert b.upper >= expected * (1 - 1e-7)


def test_rank_one_complex_scalars_analytic():
    # μ(a bᴴ) = Σ|a_i||b_i| for complex scalar blocks (Packard & Doyle 1993, rank-one case); the
    # D-scaling bound is exact there.
    rng = np.random.default_rng(11)
    a = rng.normal(size=4) + 1j * rng.normal(size=4)
    b = rng.normal(size=4) + 1j * rng.normal(size=4)
    M = np.outer(a, b.conj())
    s = mu.Structure.of(*[("complex", 1)] * 4)
    expected = float(np.sum(np.abs(a) * np.abs(b)))
    got = mu.bounds(M, s)
    assert got.upper == pytest.approx(expected, rel=1e-6)
    assert got.lower == pytest.approx(expected, rel=1e-6)


def test_scaling_is_homogeneous():
    rng = np.random.default_rng(3)
    M = rng.normal(size=(3, 3)) + 1j * rng.normal(size=(3, 3))
    s = mu.Structure.of(("real", 1), ("complex", 2))
    assert mu.upper_bound(7.5 * M, s).value == pytest.approx(7.5 * mu.upper_bound(M, s).value, rel=1e-6)


@pytest.mark.parametrize("bad, match", [
    (dict(M=np.zeros((3, 3)), s=mu.Structure.of(("real", 1), ("complex", 1))), r"M must be 2×2"),
    (dict(M=np.array([[np.nan, 0], [0, 1]]), s=mu.Structure.of(("real", 1), ("real", 1))), r"M\[0, 0\] is not finite"),
])
def test_bad_matrix_is_named(bad, match):
    with pytest.raises(ValueError, match=match):
        mu.upper_bound(bad["M"], bad["s"])


def test_bad_block_is_named():
    with pytest.raises(ValueError, match=r"Block.kind must be 'real' or 'complex', got 'imaginary'"):
        mu.Block("imaginary", 1)
    with pytest.raises(ValueError, match=r"Block.size must be a positive integer, got 0"):
        mu.Block("real", 0)
    with pytest.raises(ValueError, match=r"'slicot' \(AB13MD\) takes real blocks of size 1 only"):
        mu.upper_bound(np.eye(2), mu.Structure.of(("real", 2)), method="slicot")


# --- the uncertain physical model -------------------------------------------------------------

ALL = {"m_s": 0.2, "m_u": 0.2, "k_s": 0.3, "k_t": 0.3, "c": 0.5}


@pytest.mark.parametrize("delta", [[0.0] * 5, [0.5, -0.7, 0.3, -0.2, 0.9], [-1, 1, -1, 1, -1]])
def test_lft_closed_with_delta_is_the_physical_model(delta):
    u = uncertain.ParametricUncertainty(models.QuarterCarParams.tuned(), ALL)
    closed = uncertain.close_upper(uncertain.lft_model(u), np.array(delta, dtype=float), 5)
    ref = models.physical_model(u.perturbed(delta))
    for a, b in zip((closed.A, closed.B, closed.C, closed.D), (ref.A, ref.B, ref.C, ref.D)):
        np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=1e-12, atol=1e-12)


def test_uncertainty_input_errors_name_the_field():
    p = models.QuarterCarParams.tuned()
    with pytest.raises(ValueError, match=r"radii: 'mass' is not a parameter"):
        uncertain.ParametricUncertainty(p, {"mass": 0.1})
    with pytest.raises(ValueError, match=r"radii.m_s must be < 1"):
        uncertain.ParametricUncertainty(p, {"m_s": 1.0})
    with pytest.raises(ValueError, match=r"radii.k_s must be a finite number >= 0"):
        uncertain.ParametricUncertainty(p, {"k_s": float("nan")})


def test_passive_car_margin_is_the_damper_reaching_zero():
    # With no controller, the loop loses stability first when the damping reaches 0 (δ_c = −1/r_c),
    # where the undamped modes sit on the imaginary axis: sup μ = r_c = 0.5 exactly (analytic).
    u = uncertain.ParametricUncertainty(models.QuarterCarParams.tuned(), ALL)
    r = robust.stability(u, ct.ss([], [], [], [[0.0]]), n_frequencies=80)
    assert r.nominally_stable
    assert r.mu_lower <= 0.5 + 1e-9 <= r.mu_upper + 2e-9
    assert r.mu_lower == pytest.approx(0.5, rel=1e-5)
    # The grid holds the lightly damped mode's frequency (ζ ≈ 0.05, a peak narrower than the grid's
    # spacing); there the D/G bound of a real perturbation is itself a little above μ, so the upper
    # bound on sup μ is that bound, computed here independently of the grid (the solver's accuracy).
    N = uncertain.uncertain_loop(u, ct.ss([], [], [], [[0.0]]))
    lam = np.linalg.eigvals(np.asarray(N.A))
    w_mode = float(lam[np.argmax(lam.real)].imag)
    M = np.asarray(N(1j * w_mode))[:len(ALL), :len(ALL)]
    at_mode = mu.upper_bound(M, u.structure(), method="lmi").value
    assert r.mu_upper == pytest.approx(max(0.5, at_mode), rel=5e-4)
    assert r.robustly_stable is True
    assert r.worst_abscissa_1_s >= 0


def test_destabilising_perturbation_found_for_a_high_gain_loop():
    # A large positive force-on-deflection gain acts as a negative spring: the search must find the
    # stiffness at which the loop goes unstable, and the physical model there must confirm it.
    p = models.QuarterCarParams.tuned()
    u = uncertain.ParametricUncertainty(p, {"k_s": 0.5, "k_t": 0.5})
    gain = 0.8 * p.k_s * p.k_t / (p.k_s + p.k_t) * 2  # pushes the series stiffness past zero within the box
    K = ct.ss([], [], [], [[gain]])
    r = robust.stability(u, K, n_frequencies=80)
    assert r.nominally_stable
    assert 0 < r.mu_lower <= r.mu_upper * (1 + 1e-6)
    # Analytic: the loop adds a spring of −gain in parallel with k_s, so the static stiffness reaches zero
    # at k_s = gain, i.e. δ_ks = (gain/k_s − 1)/r, a real pole crossing at ω = 0.
    expected = 1 / abs((gain / p.k_s - 1) / 0.5)
    assert r.mu_lower == pytest.approx(expected, rel=1e-5)
    assert r.mu_upper == pytest.approx(expected, rel=1e-5)
    assert r.peak_frequency_rad_s == 0.0
    loop = robust.perturbed_loop(u, K, r.worst_delta)
    assert robust.spectral_abscissa(loop) >= -1e-9
