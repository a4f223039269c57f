"""The stages that check statements of Chapters 2, 4, 5, 6 and regenerate Figs. 2.4, 2.5, 4.11, against references.

Each test recomputes a stage's key number by another route (closed forms,
polynomial roots, the printed digits of the thesis typed here) or checks a
helper of the stage on a case with a known answer.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from qcar.sim import catalog, fit

from qcar.science import derivation, models

from qcar.repro import paths, results, standin



def _values(name: str) -> dict:
    path = paths.result(name)
    if not path.exists():
        pytest.skip(f"{path.name} not built (run the stage)")
    return results.read_json(path)["values"]


# ---------------------------------------------------------------- Fig. 2.4


@pytest.mark.parametrize("zeta", [0.05, 0.2, 0.45, 0.65])
def test_eq_2_22_peaks_where_the_textbook_says(load_stage, zeta):
    r = np.linspace(0.0, 2.0, 2_000_001)
    y = derivation.amplitude_eq_2_22(r, zeta)
    k = int(np.argmax(y))
    assert r[k] == pytest.approx(math.sqrt(1 - 2 * zeta**2), abs=2e-6)
    assert y[k] == pytest.approx(1 / (2 * zeta * math.sqrt(1 - zeta**2)), rel=1e-10)
    assert load_stage("fig_2_4_amplitude_peaks").textbook_peak(zeta) == pytest.approx((r[k], y[k]), rel=1e-5)


def test_fig_2_4_stage_peaks_agree_with_the_textbook():
    v = _values("fig_2_4_amplitude_peaks")
    assert v["max_peak_r_error"] < 1e-6 and v["max_peak_height_rel_error"] < 1e-8
    assert all(c["textbook_peak"] is None for c in v["curves"] if c["zeta"] >= 1 / math.sqrt(2) or c["zeta"] == 0)


# ---------------------------------------------------------------- Fig. 2.5


def test_fig_2_5_corrected_formula_is_the_root_of_the_undamped_characteristic_polynomial():
    v = _values("fig_2_5_suspension_peaks")
    for key in ("tuned", "fitted"):
        p = v[key]["params"]
        # m_s m_u ω⁴ - (m_s (k_s + k_t) + m_u k_s) ω² + k_s k_t = 0, solved for ω² by hand
        a, b, c = p["m_s"] * p["m_u"], -(p["m_s"] * (p["k_s"] + p["k_t"]) + p["m_u"] * p["k_s"]), p["k_s"] * p["k_t"]
        w2 = sorted(((-b - math.sqrt(b * b - 4 * a * c)) / (2 * a), (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)))
        assert v[key]["eq_2_27_28_corrected_rad_s"] == pytest.approx([math.sqrt(x) for x in w2], rel=1e-9)
        # printed: with k_s = k_t (tuned) it is ω² exactly
        if p["k_s"] == p["k_t"]:
            assert v[key]["eq_2_27_28_as_printed"] == pytest.approx(w2, rel=1e-9)


def test_fig_2_5_damped_peaks_are_maxima_of_the_closed_form_transmissibility():
    v = _values("fig_2_5_suspension_peaks")
    for key in ("tuned", "fitted"):
        p = models.QuarterCarParams(**v[key]["params"])
        for peak in v[key]["peaks_damped"]:
            w = peak["w_rad_s"] * np.array([0.995, 1.0, 1.005])
            t = fit.transmissibility(p, w)
            assert t[1] == pytest.approx(peak["magnitude"], rel=1e-6) and t[1] > t[0] and t[1] > t[2]


# ---------------------------------------------------------------- Fig. 4.11


def test_fig_4_11_inputs_are_the_sum_of_their_tones_and_the_identification_record():
    v = _values("fig_4_11_sine_sum_inputs")
    s = results.params("identification")
    exp = catalog.sine_sum_from(s, s["seed_identification"])
    t = np.arange(exp.n_samples) / exp.sample_rate_Hz
    road = exp.meta["road"]
    rebuilt = sum(a * np.sin(w * t + ph) for a, w, ph in zip(road["amplitude_m"], road["frequency_rad_s"], road["phase_rad"]))
    assert np.max(np.abs(rebuilt - exp.road_m)) < 1e-12
    assert v["road"]["peak_m"] == pytest.approx(s["road_peak_m"]) and v["force"]["peak_N"] == pytest.approx(s["force_peak_N"])
    assert v["road"]["frequency_rad_s"] == pytest.approx(road["frequency_rad_s"])
    assert all(s["band_rad_s"][0] <= w <= s["band_rad_s"][1] for w in v["force"]["frequency_rad_s"])


# ---------------------------------------------------------------- §4.3.2 phase


def test_phase_crossings_helper_on_a_known_curve(load_stage):
    crossings = load_stage("tab_4_1_phase").crossings
    w = np.linspace(0.0, 10.0, 101)
    assert crossings(w, -20.0 * w, -90.0) == pytest.approx([4.5])          # exactly on a sample
    assert crossings(w, -20.0 * w, -91.0) == pytest.approx([4.55])         # between samples
    assert crossings(w, -20.0 * w, -300.0) == []
    assert crossings(w, -90.0 + (w - 5.0) ** 2, -90.0) == []               # touches without passing


def test_phase_at_the_peaks_is_the_closed_form_transfer_function_angle():
    v = _values("tab_4_1_phase")
    for key in ("tuned", "fitted"):
        p = models.QuarterCarParams(**v[key]["params"])
        peak = v[key]["peaks"][0]
        s = 1j * peak["w_rad_s"]
        T = p.k_t * (p.c * s + p.k_s) / ((p.m_s * s**2 + p.c * s + p.k_s) * (p.m_u * s**2 + p.c * s + p.k_s + p.k_t)
                                         - (p.c * s + p.k_s) ** 2)
        # the first peak lies before any -180° wrap, so the principal angle is the unwrapped one
        assert peak["phase_deg"] == pytest.approx(math.degrees(np.angle(T)), abs=1e-3)


def test_base_excited_oscillator_is_not_at_minus_90_degrees_at_resonance():
    # why the reading matters: x/y = (1 + 2jζr) / (1 - r² + 2jζr) has phase atan(2ζ) - 90° at r = 1 (eq. 2.30's phase)
    zeta, wn = 0.3, 2.0
    G = models.single_dof(1.0, wn**2, 2 * zeta * wn)
    phase = math.degrees(np.angle(complex(G(1j * wn)[0, 0])))
    assert phase == pytest.approx(math.degrees(math.atan(2 * zeta)) - 90.0, abs=1e-9)


# ---------------------------------------------------------------- §4.2 dissipation


def test_appendix_a_parameters_rebuild_appendix_a_within_its_printed_digits(load_stage):
    mod = load_stage("eq_4_24_vs_4_28_dissipation")
    p = mod.appendix_a_params()
    A = np.asarray(models.physical_model(p).A)
    A_printed = np.asarray(models.appendix_a().A)
    assert np.max(np.abs(A - A_printed)) <= 0.1          # 333.3, -2333.3 printed to one decimal
    assert np.all(np.asarray(mod.undamped_appendix_a().A)[2:, 2:] == 0)


def test_dissipation_stage_rms_of_the_fit_with_c_is_the_fit_stages_own():
    v = _values("eq_4_24_vs_4_28_dissipation")
    fit_stage = results.read_json(paths.result(standin.FIT_STAGE))["values"]["fit"]
    assert v["table_4_1"]["best_fit"]["rms_log_residual_with_c"] == pytest.approx(fit_stage["rms_log_residual"], rel=1e-6)
    u = v["undamped_fit"]
    assert u["params"]["c"] == 0 and u["rms_log_residual"] == min(r["rms_log_residual"] for r in u["searches"].values())


def test_undamped_transmissibility_has_the_two_fold_stiffness_ambiguity_fit_docs_state():
    # only k_s k_t and m_s (k_s + k_t) + m_u k_s enter: (2000, 6000) and (4000, 3000) with m_s = 20, m_u = 10
    w = np.geomspace(1.0, 100.0, 50)
    a = fit.transmissibility(models.QuarterCarParams(m_s=20, m_u=10, k_s=2000, k_t=6000), w)
    b = fit.transmissibility(models.QuarterCarParams(m_s=20, m_u=10, k_s=4000, k_t=3000), w)
    assert a == pytest.approx(b, rel=1e-12)


# ---------------------------------------------------------------- §6.1 norm ratios, §5.2.2 gain


def test_norm_ratios_are_the_printed_numbers_quotients():
    v = _values("tab_5_norm_reduction")
    # the digits as printed in §5.2.1-5.2.3, typed here independently of the transcription
    # (result files keep 10 significant digits)
    assert v["mathematical"]["ratio"] == pytest.approx(2924 / 11181, rel=1e-9)
    assert v["tuned"]["ratio"] == pytest.approx(8.4951 / 18.7455, rel=1e-9)
    assert v["n4s4"]["ratio"] == pytest.approx(18.6001 / 38.9257, rel=1e-9)
    assert v["n4s4_reduction_ratio_smaller"]["value"] is (18.6001 / 38.9257 < 8.4951 / 18.7455)


def test_loop_decay_rates_are_the_roots_of_the_characteristic_polynomial():
    # positive feedback u = K y: 1 - G_yu K = 0, i.e. den_G den_K - num_G num_K = 0
    import scipy.signal
    v = _values("tab_5_norm_reduction")
    for key, G, K in (("tuned", models.appendix_b(), models.appendix_b_controller()),
                      ("n4s4", models.appendix_c_n4s4(), models.appendix_c_controller())):
        A, B, C, D = (np.asarray(m) for m in (G.A, G.B, G.C, G.D))
        ng, dg = scipy.signal.ss2tf(A, B[:, 1:], C[1:], D[1:, 1:])
        nk, dk = scipy.signal.ss2tf(*(np.asarray(m) for m in (K.A, K.B, K.C, K.D)))
        char = np.polysub(np.polymul(dg, dk), np.polymul(ng[0], nk[0]))
        slowest = -float(np.max(np.roots(char).real))
        assert v[f"{key}_loop"]["slowest_decay_rate_1_s"] == pytest.approx(slowest, rel=1e-5, abs=1e-6)


def test_tuned_controller_margins_are_consistent_with_its_verdicts():
    v = _values("app_b_controller_realisability")
    for key in ("mathematical", "tuned", "n4s4"):
        r = v[key]
        assert r["too_high"]["value"][0] is (r["quantum_at_limit_m"] < v["quantum_m"])
        assert r["too_high"]["value"][1] is (r["noise_std_at_limit_m"] < v["noise_std_m"])
        assert r["too_high"]["value"][2] is (r["sample_rate_at_limit_Hz"] > v["sample_rate_Hz"])
