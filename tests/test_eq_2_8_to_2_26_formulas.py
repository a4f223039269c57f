"""Eq. 2.8 and eq. 2.20 as printed, against closed forms and the oscillator's frequency response."""

from __future__ import annotations

import math

import numpy as np
import pytest

from qcar.repro import paths, results

from qcar.science import thesis
from qcar.science import printed_formulas as pf


@pytest.mark.parametrize("c,X,w", [(20.0, 0.01, math.sqrt(5.0)), (37.0, 0.2, 13.0), (1.5, 3.0, 0.4)])
def test_damper_energy_corrected_is_the_ellipse_area_and_printed_vanishes(c, X, w):
    e = pf.damper_energy_per_cycle(c, X, w)
    assert e["work_of_damper_force"] == pytest.approx(math.pi * c * w * X**2, rel=1e-12)
    assert e["corrected"] == pytest.approx(e["work_of_damper_force"], rel=1e-9)
    assert e["eq_2_8_as_printed"] == 0.0


def test_bad_damper_input_names_the_field():
    with pytest.raises(ValueError, match="amplitude_m"):
        pf.damper_energy_per_cycle(20.0, -0.01, 1.0)


def test_eq_2_20_is_minus_the_oscillator_phase():
    m, k, c = 20.0, 100.0, 20.0
    w = np.concatenate([[0.0], np.geomspace(1e-2, 1e3, 300)])
    np.testing.assert_allclose(pf.phase_eq_2_20_deg(m, k, c, w), -pf.phase_oscillator_deg(m, k, c, w), atol=1e-9)
    wn = math.sqrt(k / m)
    assert pf.phase_eq_2_20_deg(m, k, c, np.array([wn]))[0] == pytest.approx(90.0, abs=1e-9)
    assert pf.phase_oscillator_deg(m, k, c, np.array([wn]))[0] == pytest.approx(
        thesis.value("phase_angle.at_natural_frequency_deg"), abs=1e-9)


@pytest.mark.skipif(not paths.result("eq_2_8_to_2_26_formulas").exists(), reason="stage not run")
def test_stage_results():
    v = results.read_json(paths.result("eq_2_8_to_2_26_formulas"))["values"]
    assert v["damper_energy"]["eq_2_8_as_printed"]["value"] == 0.0
    assert v["phase"]["oscillator_deg"] == pytest.approx(v["phase"]["eq_2_24_to_2_26_deg"], abs=1e-3)
    assert v["phase"]["eq_2_20_at_natural_frequency_deg"]["value"] == pytest.approx(90.0)
