"""The robustness stage: μ bounds that bracket, worst cases confirmed independently, every controller present."""

from __future__ import annotations

import math

import control as ct
import numpy as np
import pytest

from qcar.science import models, robust, uncertain

from qcar.repro import paths, results, roadtests, uncertainty

NAME = "robustness_mu"


@pytest.fixture(scope="module")
def stage(load_stage):
    return load_stage(NAME)


@pytest.fixture(scope="module")
def values() -> dict:
    return results.read_json(paths.result(NAME))["values"]


@pytest.fixture(scope="module")
def ctrls(stage) -> dict:
    return {c["key"]: c for c in stage.controllers()}


def _loop_matrix(p: models.QuarterCarParams, K: ct.StateSpace) -> np.ndarray:
    """The closed loop u = K y written out by hand (y the deflection, u the force): no library loop code."""
    G = models.physical_model(p)
    A, B, C = (np.asarray(m, dtype=float) for m in (G.A, G.B, G.C))
    bF = B[:, [list(G.input_labels).index(models.FORCE)]]
    cy = C[[list(G.output_labels).index(models.DEFLECTION)]]
    Ak, Bk, Ck, Dk = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (K.A, K.B, K.C, K.D))
    if Ak.size == 0:
        return A + bF @ Dk @ cy
    return np.block([[A + bF @ Dk @ cy, bF @ Ck], [Bk @ cy, Ak]])


def test_every_controller_and_nominal_is_in_the_result(values, ctrls):
    assert set(values["controllers"]) == set(ctrls)
    for key, c in ctrls.items():
        node = values["controllers"][key]
        assert set(node["nominals"]) == set(c["nominals"])
        for nm, n in node["nominals"].items():
            a = np.max(np.linalg.eigvals(_loop_matrix(uncertainty.description(nm).nominal, c["K"])).real)
            assert n["nominally_stable"] == bool(a < 0), (key, nm)
            assert ("mu" in n) == n["nominally_stable"], (key, nm)
            if not n["nominally_stable"]:
                assert "unstable" in n["note"]


def test_published_controllers_are_unstable_on_every_physical_nominal(values):
    for key in ("published_appendix_a", "published_appendix_b", "published_appendix_c"):
        assert not any(n["nominally_stable"] for n in values["controllers"][key]["nominals"].values())


def test_bounds_bracket_and_lower_never_exceeds_upper(values):
    rtol = results.params(NAME)["bracket_rtol"]
    analysed = [n for c in values["controllers"].values() for n in c["nominals"].values() if "mu" in n]
    assert len(analysed) >= 5
    for n in analysed:
        m = n["mu"]
        assert 0 < m["lower"] <= m["upper"] * (1 + rtol), (n["controller"], n["nominal"])
        assert m["margin_lower"] == pytest.approx(1 / m["upper"]) and m["margin_upper"] == pytest.approx(1 / m["lower"])
        assert m["upper_lmi"] == pytest.approx(m["upper"], rel=rtol)   # two methods, one bound
    assert values["checks"]["bounds_bracket"]["value"] is True
    ex = values["published_example"]
    assert ex["upper"] == pytest.approx(ex["published"], rel=1e-6)


def test_destabilising_parameters_are_unstable_by_an_independent_eigenvalue_computation(values, ctrls):
    checked = 0
    for key, c in values["controllers"].items():
        for nm, n in c["nominals"].items():
            if "mu" not in n or not n["mu"].get("worst_physical"):
                continue
            box = uncertainty.description(nm).box
            d = np.asarray(n["mu"]["worst_delta"])
            p = box.perturbed(list(d))
            # at δ*, a pole on the imaginary axis (the search stops at the boundary, to its tolerance) ...
            lam = np.linalg.eigvals(_loop_matrix(p, ctrls[key]["K"]))
            assert lam.real.max() >= -1e-6 * max(1.0, np.abs(lam).max()), (key, nm)
            # ... and inside the certified margin, none in the right half-plane
            inside = box.perturbed(list(0.9 * n["mu"]["margin_lower"] / np.max(np.abs(d)) * d))
            assert np.linalg.eigvals(_loop_matrix(inside, ctrls[key]["K"])).real.max() < 0, (key, nm)
            checked += 1
    assert checked >= 3


def test_simulated_growth_rates_match_the_sampled_loop(values):
    rtol = results.params(NAME)["growth_rate_rtol"]
    sims = [n["destabilising_simulation"] for c in values["controllers"].values() for n in c["nominals"].values()
            if n.get("destabilising_simulation", {}).get("simulated")]
    assert sims
    for s in sims:
        b = s["beyond"]
        assert b["sampled_rate_1_s"] > 0
        for r in b["measured_rate_1_s"].values():
            assert r == pytest.approx(b["sampled_rate_1_s"], rel=rtol)
    assert values["checks"]["worst_cases_confirmed"]["value"] is True


def test_worst_norm_is_at_least_the_nominal_and_is_attained(values, ctrls):
    for key, c in values["controllers"].items():
        for nm, n in c["nominals"].items():
            w = n.get("worst_case_hinf")
            if not w or w["unstable_in_box"]:
                continue
            assert w["value"] >= w["nominal"]
            box = uncertainty.description(nm).box
            loop = robust.perturbed_loop(box, ctrls[key]["K"], w["delta"])
            # the norm is attained there: the loop's gain at the reported peak frequency equals it
            g = abs(complex(np.squeeze(loop(1j * w["peak_frequency_rad_s"]))))
            assert g == pytest.approx(w["value"], rel=1e-3), (key, nm)


def test_the_grid_holds_the_lightly_damped_pole_so_the_bounds_bracket():
    # The §4.3.2 design on its own model has a closed-loop pole at Re λ ≈ −0.01 1/s: μ peaks within
    # ~0.01 rad/s of it, which a coarse logarithmic grid misses (the upper bound then fell below the
    # lower bound found by the search).
    K = roadtests.saved_controller("tab_5_synthesis", "physical_section_4_3_2.controller", "K")
    u = uncertainty.description("tuned").box
    r = robust.stability(u, K, n_frequencies=20, lmi_points=2, search_starts=2)
    assert r.mu_lower > 1 and r.mu_lower <= r.mu_upper * (1 + 1e-3)


def test_growth_rate_reads_an_exponential_envelope_within_bound_and_floor(stage):
    fs = 1000.0
    t = np.arange(0, 60, 1 / fs)
    x = 1e-6 * np.exp(0.3 * t) * np.sin(7.0 * t)
    assert stage.growth_rate(x, fs, 0.0, 1.0, 0.1, 1e-12) == pytest.approx(0.3, rel=0.02)
    # past the bound nothing counts: a clipped signal still reads the rate before the clip
    assert stage.growth_rate(np.clip(x, -0.1, 0.1), fs, 0.0, 1.0, 0.05, 1e-12) == pytest.approx(0.3, rel=0.02)
    y = 1e-3 * np.exp(-0.5 * t) * np.cos(3.0 * t) + 1e-10   # decays onto a resolution floor
    assert stage.growth_rate(y, fs, 0.0, 2 * 2 * np.pi / 3.0, 1.0, 1e-8) == pytest.approx(-0.5, rel=0.03)  # 2 periods
    assert stage.growth_rate(x[:2000], fs, 0.0, 1.0, 1.0, 1e-12) is None


def test_sampled_rate_tends_to_the_continuous_abscissa(stage, values, ctrls):
    p = uncertainty.description("tuned").nominal
    K = roadtests.saved_controller("tab_5_synthesis", "tuned.controller", "K")
    a = robust.spectral_abscissa(robust.perturbed_loop(uncertain.ParametricUncertainty(p, {}), K, []))
    assert stage.sampled_rate(p, K, 1e5) == pytest.approx(a, rel=1e-3)
    # A loop with a margin of 1e-4 of the box is not robust to its own sampling either: stable in
    # continuous time, unstable at the road test's rate, stable again when sampled fast enough.
    s = values["controllers"]["multi_objective_full_order"]["nominals"]["fitted"]["destabilising_simulation"]
    q = models.QuarterCarParams(**s["inside_parameters"])
    K = ctrls["multi_objective_full_order"]["K"]
    fs = results.params("road_test")["sample_rate_Hz"]
    a_q = float(np.max(np.linalg.eigvals(_loop_matrix(q, K)).real))
    assert a_q < 0 < stage.sampled_rate(q, K, fs)
    # sampling errors shrink as (ωT)², but this loop amplifies them by its 1/margin (μ in the thousands)
    assert abs(stage.sampled_rate(q, K, 1e4 * fs) - a_q) < abs(stage.sampled_rate(q, K, 1e3 * fs) - a_q) < 0.1 * abs(a_q)
    assert stage.sampled_rate(q, K, 1e4 * fs) == pytest.approx(a_q, rel=1e-2)
