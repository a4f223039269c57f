"""H∞ synthesis: assumption checks, no hangs, independent verification, Riccati against LMI, pole regions."""

from __future__ import annotations

import math
import time

import control as ct
import numpy as np
import pytest

from qcar.science import lmi, models, norms, plant, synthesis, verify


def _random_plant(rng: np.random.Generator, n: int = 3) -> ct.StateSpace:
    """A well-posed plant: D12 full column rank, D21 full row rank, D11 = D22 = 0."""
    A = rng.normal(size=(n, n))
    B1, B2 = rng.normal(size=(n, 1)), rng.normal(size=(n, 1))
    C1, C2 = rng.normal(size=(1, n)), rng.normal(size=(1, n))
    B = np.hstack([B1, np.zeros((n, 1)), B2])
    C = np.vstack([C1, np.zeros((1, n)), C2])
    D = np.zeros((3, 3))
    D[1, 2] = 1.0    # z2 = u
    D[2, 1] = 1.0    # y = C2 x + w2
    return ct.ss(A, B, C, D)


def test_thesis_plants_violate_the_rank_assumptions_and_the_error_names_them():
    P = plant.generalized_plant(models.appendix_b())
    a = synthesis.check_assumptions(P, 1, 1)
    assert not a["D12_full_column_rank"] and not a["D21_full_row_rank"]
    assert a["A_B2_stabilizable"] and a["C2_A_detectable"]
    with pytest.raises(synthesis.AssumptionError, match="D12"):
        synthesis.hinf_riccati(P, 1, 1)


def test_physical_model_has_full_rank_d12_because_the_accelerometer_sees_the_force():
    P = plant.generalized_plant(models.physical_model(models.QuarterCarParams.tuned()))
    a = synthesis.check_assumptions(P, 1, 1)
    assert a["D12_full_column_rank"] and a["D12_singular_values"][0] == pytest.approx(1 / 20)
    with pytest.raises(synthesis.AssumptionError, match="D21"):
        synthesis.hinf_riccati(P, 1, 1)


def test_imaginary_axis_zero_is_detected():
    # [A - jωI, B1; C2, D21] = [1 - jω, 1; 1, 1] is singular at ω = 0.
    P = ct.ss([[1.0]], [[1.0, 2.0]], [[1.0], [1.0]], [[0.0, 1.0], [1.0, 0.0]])
    with pytest.raises(synthesis.AssumptionError, match="imaginary axis"):
        synthesis.hinf_riccati(P, 1, 1)


def test_guarded_sb10ad_returns_within_its_time_limit():
    # SB10AD loops on the filtered N4S4 plant; the guard kills it and says so.
    P = plant.generalized_plant(models.appendix_c_n4s4_filtered(), performance=[models.FILTERED_ACCELERATION])
    t0 = time.perf_counter()
    out = synthesis.slicot_hinfsyn(P, 1, 1, cpu_limit_s=2.0)
    assert time.perf_counter() - t0 < 40.0           # the wall-clock backstop (20 × the CPU limit)
    assert out["status"] == "timeout" and "CPU time" in out["message"], out


def test_guarded_sb10ad_wall_clock_backstop_and_bad_limits():
    P = plant.generalized_plant(models.appendix_c_n4s4_filtered(), performance=[models.FILTERED_ACCELERATION])
    out = synthesis.slicot_hinfsyn(P, 1, 1, cpu_limit_s=30.0, wall_limit_s=0.5)
    assert out["status"] == "timeout" and "wall-clock" in out["message"], out
    with pytest.raises(ValueError, match="cpu_limit_s"):
        synthesis.slicot_hinfsyn(P, 1, 1, cpu_limit_s=0.0)


def test_sb10ad_reported_gamma_is_not_a_bound_but_ours_is():
    P = synthesis.regularize(plant.generalized_plant(models.appendix_b()), 1, 1, 1e-2, 1e-2)
    s = synthesis.slicot_hinfsyn(P, 1, 1, cpu_limit_s=20.0)
    assert s["status"] == "ok" and s["closed_loop_stable"]
    assert s["achieved_norm"] > 10 * s["reported_gamma"]          # seen: 2.42 reported, 451.7 achieved
    ours = synthesis.hinf_riccati(P, 1, 1)
    assert ours.achieved_norm <= ours.gamma * (1 + synthesis.ACCEPT_RTOL)
    assert norms.hinf_norm(plant.close_loop(P, ours.K)).value == pytest.approx(ours.achieved_norm, rel=1e-4)


@pytest.mark.parametrize("seed", range(4))
def test_riccati_and_lmi_agree_and_match_slicot_on_well_posed_plants(seed):
    rng = np.random.default_rng(100 + seed)
    P = _random_plant(rng)
    ric = synthesis.hinf_riccati(P, 1, 1)
    lm = lmi.hinf_lmi(P, 1, 1)
    assert lm.info["gamma_lmi"] == pytest.approx(ric.gamma, rel=0.01)
    s = synthesis.slicot_hinfsyn(P, 1, 1, cpu_limit_s=20.0)
    if s["status"] == "ok" and s["reported_gamma_is_bound"]:
        # a third, independent implementation (where its γ is honest)
        assert s["achieved_norm"] == pytest.approx(ric.achieved_norm, rel=0.02)


def test_riccati_gamma_is_optimal_for_a_first_order_problem():
    # ẋ = -x + w + u, z = [x; u], y = x + v: the optimum is below the open-loop value 1 and a
    # controller of gain -k gives ||[1/(s+1+k); -k/(s+1+k)]||, which bounds γ from above.
    P = ct.ss([[-1.0]], [[1.0, 0.0, 1.0]], [[1.0], [0.0], [1.0]],
              [[0, 0, 0], [0, 0, 1.0], [0, 1.0, 0]])
    r = synthesis.hinf_riccati(P, 1, 1)
    best_static = min(norms.hinf_norm(plant.close_loop(P, ct.ss([], [], [], [[-k]]))).value
                      for k in np.linspace(0, 3, 301))
    assert r.gamma <= best_static * (1 + 1e-3)
    assert r.gamma > 0.5


def test_verification_rejects_a_destabilising_and_a_too_weak_controller():
    P = plant.generalized_plant(models.appendix_b())
    ok, value, poles, why = synthesis.verify_controller(P, models.appendix_b_controller(), 100.0, what="App B")
    assert not ok and "unstable" in why and math.isinf(value)
    K0 = ct.ss([], [], [], [[0.0]])
    ok, value, _, why = synthesis.verify_controller(P, K0, 1.0, what="no control")
    assert not ok and "exceeds" in why and value > 18


def test_lmi_pole_region_is_met_and_changes_the_design():
    P = synthesis.regularize(plant.generalized_plant(models.appendix_b()), 1, 1, 0.1, 0.1)
    free = lmi.hinf_lmi(P, 1, 1)
    region = verify.PoleRegion(max_real=-2.0, radius=150.0)
    assert not region.contains(free.closed_loop_poles)        # the slow body mode stays near -0.1
    placed = lmi.hinf_lmi(P, 1, 1, region=region)
    assert region.contains(placed.closed_loop_poles)
    assert placed.gamma >= free.info["gamma_lmi"] * (1 - 1e-3)  # a constraint cannot improve the optimum


def test_regularised_gamma_decreases_and_the_controller_gain_grows_as_eps_shrinks():
    P = plant.generalized_plant(models.appendix_b())
    res = [synthesis.hinf_riccati(synthesis.regularize(P, 1, 1, e, e), 1, 1) for e in (0.1, 0.03, 0.01)]
    gammas = [r.gamma for r in res]
    gains = [norms.peak_gain(r.K).value for r in res]
    assert gammas[0] > gammas[1] > gammas[2]
    assert gains[0] < gains[1] < gains[2]


def test_scaling_leaves_the_problem_unchanged():
    P = plant.generalized_plant(models.appendix_a())
    Ps, T, Su, Sy = synthesis.scale_plant(P, 1, 1)
    K = ct.ss([[-50.0]], [[3.0]], [[2.0]], [[-1.0]])
    Ks = ct.ss(K.A, K.B @ np.linalg.inv(Sy), np.linalg.inv(Su) @ K.C, np.linalg.inv(Su) @ K.D @ np.linalg.inv(Sy))
    a = norms.peak_gain(plant.close_loop(P, K)).value
    b = norms.peak_gain(plant.close_loop(Ps, Ks)).value
    assert b == pytest.approx(a, rel=1e-9)


# ---- γ* over the printed plant's rounding set (the tab_5_synthesis stage's results)

def _stage_values() -> dict:
    from qcar.repro import paths, results
    if not paths.result("tab_5_synthesis").exists():
        pytest.skip("stage tab_5_synthesis not run")
    return results.read_json(paths.result("tab_5_synthesis"))["values"]


def _box_member(key: str, u: list[float]) -> tuple[dict, ct.StateSpace]:
    from qcar.science import printed
    m = printed.rounding_set(key, ("plant",)).at(np.asarray(u, dtype=float))
    return m, printed.members(key, m).design_plant


def _entry(m: dict, name: str) -> float:
    block, idx = name.rstrip("]").split("[")
    return float(m[block][tuple(int(i) for i in idx.split(","))])


def _axis_pair_real_part(G: ct.StateSpace) -> float:
    """Real part of the complex zero pair of P12 (force → performance output) nearest the imaginary axis."""
    z = np.asarray(ct.zeros(ct.ss(G[0, 1])))
    pair = z[np.abs(z.imag) > 1e-6]
    return float(pair[np.argmin(np.abs(pair.real))].real / np.abs(pair).max())


@pytest.mark.parametrize("key", ["mathematical", "tuned"])
def test_tied_gamma_extremes_keep_the_axis_zeros_and_a_riccati_design_confirms_them(key):
    st = _stage_values()[key]["optimal_gamma"]["structured"]
    for end, gamma in (("lo", st["range"][0]), ("hi", st["range"][1])):
        m, G = _box_member(key, st[f"{end}_at_box"])
        for target, source, sign in st["ties"]:
            assert _entry(m, target) == pytest.approx(sign * _entry(m, source), rel=1e-12)
        # The ties keep P12's zeros on the imaginary axis, as at the printed plant.
        assert abs(_axis_pair_real_part(G)) < 1e-8
        # On the tied set the LMI optimum is well conditioned: a fresh solve gives the stored value.
        P = plant.generalized_plant(G)
        assert lmi.hinf_lmi(P, 1, 1, bound=1000.0).achieved_norm == pytest.approx(gamma, rel=1e-6)
        # A second method: the ε-regularised Riccati design cannot beat the singular infimum, and
        # approaches it as ε -> 0 (within 0.1 % at ε = 3e-3; smaller ε is ill-conditioned here).
        ric = synthesis.hinf_riccati(synthesis.regularize(P, 1, 1, 3e-3, 3e-3), 1, 1).gamma
        assert gamma * (1 - 1e-4) <= ric <= gamma * 1.005


@pytest.mark.parametrize("key", ["mathematical", "tuned"])
def test_box_low_end_breaks_the_ties_and_is_set_by_the_lmi_bound(key):
    v = _stage_values()[key]["optimal_gamma"]
    _, G = _box_member(key, v["lo_at"])
    # Off the ties the zeros have left the axis to the left (minimum phase): high gain pays.
    assert _axis_pair_real_part(G) < -1e-6
    P = plant.generalized_plant(G)
    g100, g1000 = (lmi.hinf_lmi(P, 1, 1, bound=b).achieved_norm for b in (100.0, 1000.0))
    # Off the ties the problem is ill conditioned: a fresh solve at the (10-digit) stored point
    # lands near, not on, the stored value.
    assert g1000 == pytest.approx(v["range"][0], rel=0.05)
    assert g100 > g1000 * 1.05          # the end moves with the bound: no infimum is attained
    _, G0 = _box_member(key, [0.0] * v["dim"])
    P0 = plant.generalized_plant(G0)
    # At the printed plant it does not.  The LMI balances A, B and C before solving, so its bound
    # acts on scaled variables: 100 already constrains the design there; 1000 and 10000 do not
    # (they agree to Clarabel's accuracy at the larger bound, against the 5 % move above).
    a, b = (lmi.hinf_lmi(P0, 1, 1, bound=x).achieved_norm for x in (1000.0, 10000.0))
    assert a == pytest.approx(b, rel=1e-4)
    assert v["range"][0] <= v["value"] <= v["range"][1]
