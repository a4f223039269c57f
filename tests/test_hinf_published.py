"""General H∞ synthesis against published problems (qcar.science.hinf_problems), each controller verified.

Independent references: the published values (sources in qcar.science.hinf_problems), SLICOT's SB10AD through
python-control (a third implementation), the two norm methods, and an extended-precision evaluation of
the frequency response written here (Gaussian elimination in np.longdouble).
"""

from __future__ import annotations

import math
import warnings

import control as ct
import numpy as np
import pytest

from qcar.science import hinf_problems as hp
from qcar.science import lmi, models, norms, plant, synthesis, verify

warnings.filterwarnings("ignore", category=FutureWarning)


def _checked(P, K, gamma):
    """Closed loop stable, both norm methods agree to 1e-6 and are <= γ (1 + 1e-3); returns the norm."""
    CL = plant.close_loop(P, K)
    assert CL.dt == P.dt
    assert norms.is_stable(CL)
    out = verify.checked_norm(CL, stable_only=True, what="published problem")
    assert out["value"] <= gamma * (1 + synthesis.ACCEPT_RTOL) + synthesis.NORM_ZERO_ATOL
    return out["value"]


SP = [(hp.sp_example_2_11, 1), (hp.sp_example_2_11, 2), (hp.sp_example_3_8, 1), (hp.sp_example_3_8, 2),
      (hp.sp_example_3_8, 3)]


@pytest.mark.parametrize("make,design", SP)
def test_skogestad_postlethwaite_mixed_sensitivity(make, design):
    p = make(design)
    ric = synthesis.hinf_riccati(p.P, p.nmeas, p.ncon)
    _checked(p.P, ric.K, ric.gamma)
    lo, hi = ric.info["gamma_lower"], ric.gamma
    assert hi - lo <= 1e-4 * hi
    sl = synthesis.slicot_hinfsyn(p.P, p.nmeas, p.ncon, cpu_limit_s=30.0)
    assert sl["status"] == "ok" and sl["closed_loop_stable"]
    # SB10AD's γ (its own bisection) brackets with ours to its tolerance
    assert sl["reported_gamma"] == pytest.approx(ric.gamma, rel=2e-3)
    if p.name in ("S&P Ex. 2.11 design 2", "S&P Ex. 3.8 design 3"):
        # Published 2.21 and 6.73; our Riccati iteration (2.1842, 6.7233) and SB10AD agree with each
        # other to 1e-4 but not with the book (1.2 % and 0.1 % below).  For design 2 python-control's
        # example notes that the book's weight does not reproduce the book's figure either.  Not tuned.
        assert abs(ric.gamma - p.published_gamma) <= 0.015 * p.published_gamma
    else:
        assert abs(ric.gamma - p.published_gamma) <= p.published_tolerance
    lm = lmi.hinf_lmi(p.P, p.nmeas, p.ncon)
    assert lm.info["gamma_lmi"] == pytest.approx(ric.gamma, rel=0.01)
    assert lm.info["optimality"].startswith("within")
    _checked(p.P, lm.K, lm.gamma)


def test_lmi_level_is_independent_of_the_realization():
    # The same transfer function in a badly scaled, non-diagonal realization: the old A-only balancing
    # gave γ 12-128 times the optimum on such mixed-sensitivity plants.
    p = hp.sp_example_2_11(1)
    rng = np.random.default_rng(7)
    n = p.P.nstates
    # (with cond(T) ~ 1e6, uniform(-3, 3) exponents, Clarabel still fails in every coordinate choice
    # tried: a known limitation, reported as a SynthesisError, never as a wrong γ)
    T = np.diag(10.0 ** rng.uniform(-1.5, 1.5, n)) @ (np.eye(n) + 0.3 * rng.normal(size=(n, n)))
    Ti = np.linalg.inv(T)
    P2 = ct.ss(Ti @ p.P.A @ T, Ti @ p.P.B, p.P.C @ T, p.P.D)
    ric = synthesis.hinf_riccati(p.P, 1, 1).gamma
    lm = lmi.hinf_lmi(P2, 1, 1)
    assert lm.info["gamma_lmi"] == pytest.approx(ric, rel=0.01)
    _checked(P2, lm.K, lm.gamma)


def test_tustin_discretised_problem_keeps_gamma_and_dt():
    # Tustin maps the imaginary axis onto the unit circle: the optimal γ is that of the continuous problem.
    p, pc = hp.sp_example_2_11_discrete(0.01), hp.sp_example_2_11(1)
    ric = synthesis.hinf_riccati(p.P, 1, 1)
    assert ric.K.dt == 0.01
    assert ric.gamma == pytest.approx(synthesis.hinf_riccati(pc.P, 1, 1).gamma, rel=2e-4)
    assert abs(ric.gamma - p.published_gamma) <= p.published_tolerance
    _checked(p.P, ric.K, ric.gamma)
    lm = lmi.hinf_lmi(p.P, 1, 1)
    assert lm.K.dt == 0.01 and lm.info["gamma_lmi"] == pytest.approx(ric.gamma, rel=0.01)
    _checked(p.P, lm.K, lm.gamma)


def test_slicot_sb10fd_central_controller_reproduces_the_printed_closed_loop_poles():
    # D11 ≠ 0 and D22 ≠ 0: the Glover-Doyle central controller at γ = 15 is unique, so the closed-loop
    # poles must match SB10FD.res to its printed 5 digits.
    p = hp.slicot_sb10fd()
    r = synthesis.riccati_controller(p.P, p.nmeas, p.ncon, p.fixed_gamma)
    assert r.feasible
    ev = np.sort_complex(np.linalg.eigvals(plant.close_loop(p.P, r.K).A))
    pub = np.sort_complex(p.extra["closed_loop_poles"])
    np.testing.assert_allclose(ev, pub, rtol=1e-4, atol=1e-3)
    _checked(p.P, r.K, p.fixed_gamma)
    ric = synthesis.hinf_riccati(p.P, p.nmeas, p.ncon)
    assert ric.gamma < p.fixed_gamma
    _checked(p.P, ric.K, ric.gamma)
    sl = synthesis.slicot_hinfsyn(p.P, p.nmeas, p.ncon, cpu_limit_s=30.0)
    assert sl["status"] == "ok" and sl["reported_gamma"] == pytest.approx(ric.gamma, rel=2e-3)
    lm = lmi.hinf_lmi(p.P, p.nmeas, p.ncon)
    assert lm.info["gamma_lmi"] == pytest.approx(ric.gamma, rel=0.01)
    _checked(p.P, lm.K, lm.gamma)


def test_slicot_sb10dd_discrete_example_gamma_is_the_optimum():
    # SB10DD's example γ = 111.294 turns out to be the optimum rounded up: our bisection on the
    # discrete plant (through the bilinear map) brackets γ_opt = 111.2932 just below it.
    p = hp.slicot_sb10dd()
    ric = synthesis.hinf_riccati(p.P, p.nmeas, p.ncon, rtol=1e-6)
    assert ric.K.dt == p.P.dt
    assert ric.info["gamma_lower"] < p.fixed_gamma and ric.gamma == pytest.approx(p.fixed_gamma, rel=1e-4)
    _checked(p.P, ric.K, ric.gamma)
    fixed = synthesis.riccati_controller(p.P, p.nmeas, p.ncon, p.fixed_gamma)
    assert fixed.feasible
    _checked(p.P, fixed.K, p.fixed_gamma)
    # The printed controller (4 decimals) stabilises the loop but its norm is 111.875, 0.5 % above its
    # γ, by both methods and by a dense sweep of the unit circle: at the optimum the controller is so
    # sensitive that four printed decimals do not carry the bound (SB10DD's documentation warns of
    # ill-conditioning near the minimum γ).
    CLp = plant.close_loop(p.P, p.extra["controller"])
    v = verify.checked_norm(CLp, stable_only=True, what="SB10DD printed")["value"]
    th = np.linspace(0, math.pi, 20001)
    sweep = float(np.max(np.linalg.norm(norms.frequency_response(CLp, th), 2, axis=(1, 2))))
    assert sweep <= v * (1 + 1e-9) and sweep == pytest.approx(v, rel=1e-5)
    assert v == pytest.approx(111.875, abs=1e-3)
    lm = lmi.hinf_lmi(p.P, p.nmeas, p.ncon)
    assert lm.K.dt == p.P.dt and lm.info["gamma_lmi"] == pytest.approx(ric.gamma, rel=0.01)
    _checked(p.P, lm.K, lm.gamma)


def test_octave_hinfsyn_plant_has_zero_optimum_and_octaves_controller():
    p = hp.octave_hinfsyn()
    ric = synthesis.hinf_riccati(p.P, 1, 1)
    assert ric.gamma < 1e-3
    w = np.array([0.0, 0.3, 1.0, 7.0])
    np.testing.assert_allclose(norms.frequency_response(ric.K, w), norms.frequency_response(p.extra["controller"], w),
                               atol=1e-3)
    # the closed-loop norm is numerically zero: verify_loop must compare with an absolute floor
    out = verify.verify_loop(p.P, p.extra["controller"], what="Octave hinfsyn")
    assert out["stable"] and out["hinf"] <= 1e-12


def test_d11_refusal_is_gone_and_d11_bound_is_enforced():
    p = hp.sp_example_2_11(1)
    assert not synthesis.check_assumptions(p.P, 1, 1)["D11_zero"]
    gd = synthesis.gamma_lower_bound_d11(p.P, 1, 1)
    assert gd == pytest.approx(1 / 1.5)        # |W_P(∞)| = 1/M: no controller changes D11 here
    assert not synthesis.riccati_controller(p.P, 1, 1, 0.99 * gd).feasible
    with pytest.raises(ValueError, match="gamma"):
        synthesis.riccati_controller(p.P, 1, 1, -1.0)


def test_thesis_plants_have_imaginary_axis_zeros_of_p12_that_the_grid_missed():
    # the issue: "P12 has zeros at ±44.72j and ±1.826j" (Appendix A and B respectively)
    for model, zeros in ((models.appendix_a(), (44.72,)), (models.appendix_b(), (1.826,))):
        P = plant.generalized_plant(model)
        m = synthesis.partition(P, 1, 1)
        r = synthesis.axis_rank_condition(m["A"], m["B2"], m["C1"], m["D12"], rows=False)
        found = sorted({round(abs(z.imag), 2) for z in r["axis_zeros"]})
        assert not r["full_rank"]
        for z in zeros:
            assert any(abs(f - z) < 0.01 * z for f in found), (found, z)
        assert not synthesis.check_assumptions(P, 1, 1)["no_imag_axis_zeros_P12"]


def test_invariant_zeros_of_a_known_square_system():
    # G(s) = (s - 2)(s + 3)/((s + 1)(s + 4)(s + 5)): zeros 2 and -3
    G = ct.ss(ct.tf(np.polymul([1, -2], [1, 3]), np.polymul(np.polymul([1, 1], [1, 4]), [1, 5])))
    z = np.sort(synthesis.invariant_zeros(G.A, G.B, G.C, G.D).real)
    np.testing.assert_allclose(z, [-3.0, 2.0], rtol=1e-9)


def test_discrete_loop_keeps_dt_and_is_declared_stable():
    p = hp.sp_example_2_11_discrete(0.05)
    K = synthesis.hinf_riccati(p.P, 1, 1).K
    CL = plant.close_loop(p.P, K)
    assert CL.dt == 0.05 and plant.open_loop(p.P).dt == 0.05
    out = verify.verify_loop(p.P, K, what="discrete")
    assert out["stable"] and math.isfinite(out["hinf"])
    with pytest.raises(ValueError, match="dt"):
        plant.close_loop(p.P, ct.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]))      # continuous K, discrete P
