"""Physical model builder: structure, physics, and the transcribed models."""

from __future__ import annotations

import numpy as np
import pytest

from qcar.science import consistency, frf, models, thesis


@pytest.fixture
def tuned():
    return models.QuarterCarParams.tuned()


def test_named_signals_and_units(tuned):
    G = models.physical_model(tuned)
    assert G.input_labels == [models.ROAD, models.FORCE]
    assert G.output_labels == [models.ACCELERATION, models.DEFLECTION]
    assert all(name in models.UNITS for name in G.input_labels + G.output_labels)


def test_static_road_displacement_moves_both_masses_equally(tuned):
    G = models.physical_model(tuned, outputs=[models.BODY_DISPLACEMENT, models.DEFLECTION, models.ACCELERATION])
    h = frf.response(G, np.array([1e-6]), models.BODY_DISPLACEMENT, models.ROAD)
    assert abs(h[0]) == pytest.approx(1.0, rel=1e-6)
    assert abs(frf.response(G, np.array([1e-6]), models.DEFLECTION, models.ROAD)[0]) < 1e-9


def test_static_force_compresses_springs_by_newton(tuned):
    # A static force F between the masses stretches the suspension by F/k_s.
    G = models.physical_model(tuned)
    h = frf.response(G, np.array([0.0]), models.DEFLECTION, models.FORCE)
    assert h[0].real == pytest.approx(1.0 / tuned.k_s, rel=1e-9)


def test_acceleration_is_second_derivative_of_body_displacement(tuned):
    w = np.array([0.7, 3.0, 11.0])
    G = models.physical_model(tuned, outputs=[models.ACCELERATION, models.BODY_DISPLACEMENT])
    for inp in (models.ROAD, models.FORCE):
        acc = frf.response(G, w, models.ACCELERATION, inp)
        pos = frf.response(G, w, models.BODY_DISPLACEMENT, inp)
        np.testing.assert_allclose(acc, -(w**2) * pos, rtol=1e-10)


def test_undamped_model_conserves_energy(tuned):
    A = np.asarray(models.physical_model(tuned, dissipation=False).A)
    assert np.max(np.abs(np.linalg.eigvals(A).real)) < 1e-12


def test_natural_frequencies_corrected_formula_equals_eigenvalues():
    for p in (models.QuarterCarParams.tuned(), models.QuarterCarParams(m_s=3, m_u=1, k_s=800, k_t=5000)):
        assert consistency.natural_frequencies_corrected(p) == pytest.approx(
            models.undamped_natural_frequencies(p), rel=1e-12)


def test_appendix_b_is_eq_4_24_with_c_27(tuned):
    """Transcription check: Appendix B equals the builder for c = 27 (not §4.3.2's c = 20)."""
    built = models.physical_model(tuned.replace(c=27.0))
    app_b = models.appendix_b()
    np.testing.assert_allclose(app_b.A, built.A, atol=5e-5)
    np.testing.assert_allclose(app_b.B, built.B, atol=5e-5)
    np.testing.assert_allclose(app_b.C, built.C, atol=5e-5)
    assert not np.allclose(app_b.A, models.physical_model(tuned).A, atol=5e-5)


def test_parameters_from_matrices_round_trip():
    p = models.QuarterCarParams(m_s=2.5, m_u=0.8, k_s=310.0, k_t=1900.0, c=4.2)
    G = models.physical_model(p)
    q = consistency.parameters_from_matrices(G.A, G.B)
    for f in ("m_s", "m_u", "k_s", "k_t", "c"):
        assert getattr(q, f) == pytest.approx(getattr(p, f), rel=1e-12), f


@pytest.mark.parametrize("field,value", [("m_s", 0.0), ("m_u", -1.0), ("k_s", -5.0), ("c", float("nan"))])
def test_bad_parameters_name_the_field(field, value):
    kw = dict(m_s=1.0, m_u=1.0, k_s=1.0, k_t=1.0, c=0.0)
    kw[field] = value
    with pytest.raises(ValueError, match=field):
        models.QuarterCarParams(**kw)


def test_unknown_output_is_named(tuned):
    with pytest.raises(ValueError, match="tyre_force"):
        models.physical_model(tuned, outputs=["tyre_force"])


def test_thesis_models_have_the_published_dimensions():
    assert models.appendix_a().nstates == 4
    assert models.appendix_c_n4s4_filtered().nstates == thesis.value("n4s4_design.filtered_plant_order")
    assert models.appendix_c_controller().nstates == thesis.value("n4s4_design.controller_order")


def test_body_displacement_of_appendix_b_equals_builder_with_c_27(tuned):
    w = np.array([0.5, 1.5, 4.8])
    a = frf.response(models.body_displacement(models.appendix_b()), w, models.BODY_DISPLACEMENT, models.ROAD)
    b = frf.response(models.physical_model(tuned.replace(c=27.0), outputs=[models.BODY_DISPLACEMENT]),
                     w, models.BODY_DISPLACEMENT, models.ROAD)
    np.testing.assert_allclose(a, b, rtol=1e-9)
    with pytest.raises(ValueError, match="C must be"):
        models.with_outputs(models.appendix_b(), [[1.0, 0.0]], [[0.0, 0.0]], ["x"])
