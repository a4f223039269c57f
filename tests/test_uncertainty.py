"""The uncertainty description: its parts, their sources, its draws and its box."""

from __future__ import annotations

import numpy as np
import pytest

from qcar.science import models, thesis, uncertain

from qcar.repro import paths, results, standin, uncertainty

NOMINALS = uncertainty.NOMINALS


@pytest.fixture(scope="module")
def descriptions() -> dict[str, uncertainty.UncertaintyDescription]:
    return {n: uncertainty.description(n) for n in NOMINALS}


def _fit() -> dict:
    return results.read_json(paths.result(standin.FIT_STAGE))["values"]["fit"]


def _sample_covariance_with_errors(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Sample mean and covariance, with their standard errors from the draws' own moments.

    The mean's error is s/√n; a covariance entry is the mean of the products
    (xᵢ − x̄ᵢ)(xⱼ − x̄ⱼ), so its error is the products' standard deviation over √n.
    """
    n = x.shape[0]
    xc = x - x.mean(axis=0)
    prods = xc[:, :, None] * xc[:, None, :]
    return x.mean(axis=0), prods.mean(axis=0), x.std(axis=0, ddof=1) / np.sqrt(n), prods.std(axis=0, ddof=1) / np.sqrt(n)


@pytest.mark.parametrize("nominal", NOMINALS)
def test_draws_have_the_shape_are_positive_and_repeat_per_generator_state(descriptions, nominal):
    d = descriptions[nominal]
    a = d.draw(np.random.default_rng(7), 500)
    b = d.draw(np.random.default_rng(7), 500)
    assert a.shape == (500, 5) and np.all(a > 0)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, d.draw(np.random.default_rng(8), 500))
    assert d.mean.shape == (5,) and d.covariance.shape == (5, 5)
    assert d.draw(np.random.default_rng(0), 0).shape == (0, 5)


@pytest.mark.parametrize("nominal", NOMINALS)
def test_moments_of_many_draws_equal_mean_and_covariance(descriptions, nominal):
    # 5 standard errors per entry: with 20 entries a false failure has probability ~1e-5 (and the seed is fixed).
    d = descriptions[nominal]
    x = d.draw(np.random.default_rng(20150429), 200_000)
    m, S, se_m, se_S = _sample_covariance_with_errors(x)
    assert np.all(np.abs(m - d.mean) <= 5 * se_m)
    assert np.all(np.abs(S - d.covariance) <= 5 * se_S + 1e-12 * np.abs(d.covariance).max())


def test_fitted_draws_carry_the_table_4_1_fit_log_covariance(descriptions):
    # Independent reference: the fit's own record, not the module's arithmetic.
    fit = _fit()
    free = list(fit["free"])
    sd = np.array([fit["rel_std"][n] for n in free])
    cov_log = np.asarray(fit["correlation"]) * np.outer(sd, sd)
    idx = [uncertain.PARAMETERS.index(n) for n in free]
    x = np.log(descriptions["fitted"].draw(np.random.default_rng(3), 200_000)[:, idx])
    _, S, _, se_S = _sample_covariance_with_errors(x)
    assert np.all(np.abs(S - cov_log) <= 5 * se_S)
    # the medians are the fitted values
    # (a sample median's standard error is √(π/2) σ/√n; 5 of them)
    tol = 5 * np.sqrt(np.pi / 2) * sd / np.sqrt(x.shape[0])
    assert np.all(np.abs(np.median(x, axis=0) - np.log([fit["params"][n] for n in free])) <= tol)


def test_fitted_box_radii_follow_the_rule_from_the_fit_and_the_print_precision(descriptions):
    d = descriptions["fitted"]
    n_sigma = results.params("uncertainty")["box_sigmas"]
    fit = _fit()
    for name in fit["free"]:
        # θ̂ e^(±nσ) is farther above than below θ̂, so the radius is e^(nσ) − 1
        assert d.box.radii[name] == pytest.approx(np.expm1(n_sigma * fit["rel_std"][name]), rel=1e-9)
    # masses: "20 kg" and "10 kg" typed, half a unit in the last digit
    assert d.box.radii["m_s"] == pytest.approx(0.5 / thesis.value("tuned_parameters.m_s_kg"))
    assert d.box.radii["m_u"] == pytest.approx(0.5 / thesis.value("tuned_parameters.m_u_kg"))
    assert d.nominal == standin.fitted_params()


def test_tuned_box_spans_the_three_damping_values_of_the_thesis(descriptions):
    # The lowest damping the thesis allows: eq. 4.46's s¹ coefficient "1" (≥ 0.5) is c k_t/(m_s m_u).
    p = models.QuarterCarParams.tuned()
    c_low = 0.5 * p.m_s * p.m_u / p.k_t
    # The highest: Appendix B's c/m_s = 1.3500 (≤ 1.35005) with 1/m_s = 0.0500 (≥ 0.04995).
    c_high = 1.35005 / 0.04995
    for key in ("tuned", "physical"):
        d = descriptions[key]
        c0 = d.nominal.c
        assert d.box.radii["c"] == pytest.approx(max(c0 - c_low, c_high - c0) / c0, rel=1e-12)
        lo, hi = d.nominal.c * (1 - d.box.radii["c"]), d.nominal.c * (1 + d.box.radii["c"])
        x = d.draw(np.random.default_rng(1), 20_000)[:, uncertain.PARAMETERS.index("c")]
        assert lo - 1e-9 <= x.min() and x.max() <= hi + 1e-9
        assert x.min() < 1.1 * c_low and x.max() > 0.99 * c_high   # the draws reach both ends
    assert descriptions["tuned"].nominal == models.QuarterCarParams.tuned()
    assert descriptions["physical"].nominal.c == pytest.approx(27.0)


def test_the_appendix_b_set_rebuilds_the_printed_plant():
    sets = uncertainty.thesis_sets()
    p = models.QuarterCarParams(**sets["appendix_b"]["values"])
    sys = models.physical_model(p)
    np.testing.assert_allclose(np.asarray(sys.A), thesis.matrix("appendix_b.plant.A"), atol=1e-12)
    np.testing.assert_allclose(np.asarray(sys.B), thesis.matrix("appendix_b.plant.B"), atol=1e-12)
    for name, (lo, hi) in sets["appendix_b"]["intervals"].items():
        assert lo < sets["appendix_b"]["values"][name] < hi


@pytest.mark.parametrize("nominal", NOMINALS)
def test_every_part_has_a_source(descriptions, nominal):
    d = descriptions[nominal]
    for key in (*uncertain.PARAMETERS, "box", "nominal", "accelerometer_noise_m_s2", "position_quantum_m",
                "force_limit_N"):
        assert d.sources.get(key, "").strip(), key
    assert d.force_limit_N == min(thesis.value("actuator_xtb38.continuous_force_N"))
    s = results.params("sensors")
    assert d.accelerometer_noise_m_s2 == s["noise_std"][models.ACCELERATION]
    assert d.position_quantum_m == s["quantum"][models.DEFLECTION]
    assert set(d.box.radii) == set(uncertain.PARAMETERS)
    rows = uncertainty.table(d).splitlines()[2:]
    assert [r.split("|")[1].strip() for r in rows] == [*uncertain.PARAMETERS, "accelerometer_noise_m_s2",
                                                         "position_quantum_m", "force_limit_N"]


def test_without_a_distribution_the_draws_are_a_normal_truncated_to_positive_values(descriptions):
    d = descriptions["tuned"]
    wide = uncertainty.UncertaintyDescription(d.nominal, d.box, d.mean, np.diag((0.6 * d.mean) ** 2), d.sources,
                                              0.0, 0.0, 1.0)
    x = wide.draw(np.random.default_rng(0), 5000)
    assert x.shape == (5000, 5) and np.all(x > 0)
    # a normal with σ = 0.6 μ puts 4.8 % below zero per parameter: the truncation really removed draws
    assert x.mean(axis=0)[0] > d.mean[0]


def test_bad_input_is_refused_with_the_field_named(descriptions):
    with pytest.raises(ValueError, match="nominal"):
        uncertainty.description("measured")
    with pytest.raises(ValueError, match="draw: n"):
        descriptions["tuned"].draw(np.random.default_rng(0), -1)
    d = descriptions["tuned"]
    with pytest.raises(ValueError, match="covariance"):
        uncertainty.UncertaintyDescription(d.nominal, d.box, d.mean, np.zeros((4, 4)), d.sources, 0.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="force_limit_N"):
        uncertainty.UncertaintyDescription(d.nominal, d.box, d.mean, d.covariance, d.sources, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="uniform.m_s"):
        uncertainty.Distribution(uniform={"m_s": (0.0, 1.0), "m_u": (1, 2), "k_s": (1, 2), "k_t": (1, 2),
                                          "c": (1, 2)})
