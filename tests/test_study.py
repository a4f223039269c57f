"""The Monte Carlo study: the vectorised linear path against python-control, seeds, chunks on Dask, resume."""

from __future__ import annotations

import math

import control as ct
import numpy as np
import pytest

from qcar.repro import results
from qcar.science import models
from qcar.sim import study
from qcar.sim.sensors import SensorModel

FS = 1000.0
P = models.QuarterCarParams.tuned()
BASE = np.array([P.m_s, P.m_u, P.k_s, P.k_t, P.c])
# a lag on the deflection: adds stiffness and damping through a controller state of its own
K_LAG = ct.ss([[-30.0]], [[1.0]], [[-3000.0]], [[-20.0]], inputs=[models.DEFLECTION], outputs=[models.FORCE], name="K")
SENSORS = SensorModel(noise_std={models.DEFLECTION: 2e-5, models.ACCELERATION: 0.02},
                      quantum={models.DEFLECTION: 1e-6})


def _roads(n: int) -> tuple[tuple[str, np.ndarray], ...]:
    t = np.arange(n) / FS
    return (("sine", 0.01 * np.sin(7.0 * t)), ("chirp", 0.005 * np.sin(2.0 * t + 3.0 * t**2)))


def _draws(n: int, seed: int = 5, spread: float = 0.3) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return BASE * np.exp(spread * rng.standard_normal((n, 5)))


def _reference(row: np.ndarray, K: ct.StateSpace, road: np.ndarray) -> dict[str, np.ndarray]:
    """Per draw: the sampled loop built and simulated by python-control (ZOH plant, Tustin controller)."""
    plant = models.physical_model(study.params_of(row), outputs=[models.ACCELERATION, models.DEFLECTION], name="P")
    Pd = ct.c2d(plant, 1 / FS, method="zoh")
    Kd = ct.c2d(K, 1 / FS, method="tustin")
    cl = ct.interconnect([Pd, Kd], inplist=[models.ROAD], outlist=[models.ACCELERATION, models.DEFLECTION, models.FORCE])
    T = np.arange(road.size) / FS
    y = ct.forced_response(cl, T, road).outputs
    return {"acc": y[0], "defl": y[1], "force": y[2], "radius": float(np.max(np.abs(np.linalg.eigvals(cl.A))))}


def test_linear_path_matches_per_draw_forced_response():
    roads = _roads(3000)
    draws = _draws(4)
    spec = study.StudySpec(K_LAG, roads, FS, study_seed=1)
    res = study.linear_chunk(spec, draws, 0, keep_signals=True)
    for i, row in enumerate(draws):
        for j, (_, road) in enumerate(roads):
            ref = _reference(row, K_LAG, road)
            assert res["spectral_radius"][i] == pytest.approx(ref["radius"], rel=1e-9)
            scale = np.max(np.abs(ref["defl"]))
            np.testing.assert_allclose(res["signals_deflection"][i, j], ref["defl"], rtol=0, atol=1e-9 * scale)
            np.testing.assert_allclose(res["signals_acceleration"][i, j], ref["acc"], rtol=0,
                                       atol=1e-9 * np.max(np.abs(ref["acc"])))
            np.testing.assert_allclose(res["signals_force"][i, j], ref["force"], rtol=0,
                                       atol=1e-9 * np.max(np.abs(ref["force"])))
            assert res["deflection_peak_m"][i, j] == pytest.approx(scale, rel=1e-9)


def test_unstable_draw_is_flagged_with_the_reference_radius():
    # positive stiffness feedback above k_s: the spring rate goes negative, the loop diverges
    K = ct.ss([], [], [], [[3.0 * P.k_s]], inputs=[models.DEFLECTION], outputs=[models.FORCE])
    roads = _roads(400)
    spec = study.StudySpec(K, roads, FS)
    res = study.linear_chunk(spec, BASE[None, :], 0)
    ref = _reference(BASE, K, roads[0][1])
    assert ref["radius"] > 1.0
    assert not res["stable"][0] and res["spectral_radius"][0] == pytest.approx(ref["radius"], rel=1e-9)
    s = study.summary(res, [n for n, _ in roads], force_limit_N=137.0)
    assert s["n_unstable"] == 1 and s["roads"]["sine"]["p_force_exceeds"] == 1.0


def test_results_do_not_depend_on_chunking():
    roads = _roads(800)
    draws = _draws(4, spread=0.1)
    spec = study.StudySpec(K_LAG, roads, FS, study_seed=9, sensors=SENSORS)
    whole = study.linear_chunk(spec, draws, 0, keep_signals=True)
    parts = [study.linear_chunk(spec, draws[a:b], a, keep_signals=True) for a, b in study.chunk_bounds(4, 3)]
    for k in whole:
        np.testing.assert_array_equal(whole[k], np.concatenate([p[k] for p in parts]))


def test_record_draw_replays_the_vectorised_run(tmp_path):
    roads = _roads(800)
    draws = _draws(3, spread=0.1)
    spec = study.StudySpec(K_LAG, roads, FS, study_seed=9, sensors=SENSORS)
    res = study.linear_chunk(spec, draws, 0, keep_signals=True)
    rec = study.record_draw(spec, draws[2], 2, 1, tmp_path / "worst")
    assert (tmp_path / "worst").is_dir()
    np.testing.assert_allclose(rec.signals[models.DEFLECTION], res["signals_deflection"][2, 1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(rec.signals[models.FORCE], res["signals_force"][2, 1], rtol=0, atol=1e-9)
    # another draw's seed gives other noise
    assert not np.array_equal(rec.signals[models.DEFLECTION], res["signals_deflection"][1, 1])


def test_mujoco_path_agrees_with_the_linear_model_for_small_motions():
    roads = tuple((n, r[:1500]) for n, r in _roads(1500))
    spec_lin = study.StudySpec(K_LAG, roads, FS)
    spec_mj = study.StudySpec(K_LAG, roads, FS, path="mujoco", rig_section=results.params("rig"))
    row = BASE[None, :]
    lin, mj = study.linear_chunk(spec_lin, row, 0), study.mujoco_chunk(spec_mj, row, 0)
    assert not mj["diverged"].any() and not mj["stroke_hit"].any() and not mj["force_saturated"].any()
    np.testing.assert_allclose(mj["deflection_peak_m"], lin["deflection_peak_m"], rtol=2e-2)
    np.testing.assert_allclose(mj["force_peak_N"], lin["force_peak_N"], rtol=2e-2)


def test_a_saturated_rig_run_counts_as_exceeding_the_force_limit():
    # the tuned design's re-synthesised controller on the rig stand-in demands more than the XTB38 gives
    from qcar.repro import roadtests, standin

    K = roadtests.synthesised_controller("tuned")
    p = standin.fitted_params()
    row = np.array([[p.m_s, p.m_u, p.k_s, p.k_t, p.c]])
    roads = study.road_set(results.params("road_test"), duration_s=1.0)[:1]
    rig_section = results.params("rig")
    limit = study.rig.RigConfig.from_params(rig_section, params=p).force_limit_N
    lin = study.linear_chunk(study.StudySpec(K, roads, FS), row, 0)
    mj = study.mujoco_chunk(study.StudySpec(K, roads, FS, path="mujoco", rig_section=rig_section), row, 0)
    assert lin["force_peak_N"][0, 0] > limit            # the demand, unsaturated
    assert mj["force_saturated"][0, 0] and mj["force_peak_N"][0, 0] == pytest.approx(limit, rel=1e-9)
    s = study.summary(mj, [n for n, _ in roads], force_limit_N=limit)
    assert s["roads"]["road_1"]["p_force_exceeds"] == 1.0 and s["roads"]["road_1"]["p_force_saturated"] == 1.0


def test_bad_inputs_are_named():
    with pytest.raises(study.StudyError, match="draws"):
        study.linear_chunk(study.StudySpec(K_LAG, _roads(10), FS), np.ones((2, 4)), 0)
    with pytest.raises(study.StudyError, match="path"):
        study.StudySpec(K_LAG, _roads(10), FS, path="gpu")
    with pytest.raises(study.StudyError, match="rig_section"):
        study.StudySpec(K_LAG, _roads(10), FS, path="mujoco")
    with pytest.raises(study.StudyError, match="chunk_size"):
        study.chunk_bounds(10, 0)


def _files(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_one_and_two_workers_give_byte_identical_files_and_a_study_resumes(tmp_path):
    roads = _roads(300)
    draws = _draws(6, spread=0.4)
    spec = study.StudySpec(K_LAG, roads, FS, study_seed=4, sensors=SENSORS)
    one, two, cut = tmp_path / "one", tmp_path / "two", tmp_path / "cut"
    r1 = study.run_study(one, spec, draws, chunk_size=2, n_workers=1, timeout_s=120, log=lambda s: None)
    r2 = study.run_study(two, spec, draws, chunk_size=2, n_workers=2, timeout_s=120, log=lambda s: None)
    assert r1["computed"] == r2["computed"] == [0, 1, 2]
    f1, f2 = _files(one), _files(two)
    assert sorted(f1) == ["chunk_000000.npz", "chunk_000001.npz", "chunk_000002.npz", "manifest.json"]
    assert f1 == f2
    np.testing.assert_array_equal(study.read_chunks(one)["deflection_peak_m"],
                                  study.linear_chunk(spec, draws, 0)["deflection_peak_m"])

    class Stop(Exception):
        pass

    def stop(k):
        raise Stop(k)

    with pytest.raises(Stop):
        study.run_study(cut, spec, draws, chunk_size=2, n_workers=1, timeout_s=120, on_chunk=stop, log=lambda s: None)
    done = [p.name for p in cut.glob("chunk_*.npz")]
    assert len(done) == 1
    with pytest.raises(study.StudyError, match="missing"):
        study.read_chunks(cut)
    r3 = study.run_study(cut, spec, draws, chunk_size=2, n_workers=1, timeout_s=120, log=lambda s: None)
    assert len(r3["reused"]) == 1 and len(r3["computed"]) == 2
    assert _files(cut) == f1
    # a different study in the same folder is refused, nothing overwritten
    with pytest.raises(study.StudyError, match="different study"):
        study.run_study(cut, spec, draws[:4], chunk_size=2, log=lambda s: None)
    assert _files(cut) == f1


def test_cli_montecarlo_runs_resumes_and_refuses_bad_options(tmp_path, capsys):
    from qcar import cli

    argv = ["montecarlo", "--case", "tuned", "--draws", "4", "--chunk", "2", "--duration-s", "0.5", "--workers", "1",
            "--out", str(tmp_path), "--worst", "1", "--no-progress"]
    assert cli.main(argv) == 0
    out = capsys.readouterr().out
    assert "4 draws" in out and "P(unstable)" in out and "chunks computed 2, reused 0" in out
    (folder,) = [p for p in tmp_path.iterdir() if p.is_dir()]
    assert len(list((folder / "worst").iterdir())) == 1
    assert cli.main(argv) == 0
    assert "chunks computed 0, reused 2" in capsys.readouterr().out
    assert cli.main(["montecarlo", "--draws", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--draws" in err


def test_an_existing_scheduler_is_used_by_address_and_by_dask_configuration(tmp_path):
    import dask

    roads = _roads(200)
    draws = _draws(4, spread=0.2)
    spec = study.StudySpec(K_LAG, roads, FS, study_seed=2)
    with study.cluster(1, timeout_s=120) as client:
        address = client.scheduler.address
        logged = []
        study.run_study(tmp_path / "a", spec, draws, chunk_size=2, scheduler=address, timeout_s=120, log=logged.append)
        assert address in logged[0] and "dashboard" in logged[0]
        with dask.config.set({"scheduler-address": address}):
            logged = []
            study.run_study(tmp_path / "b", spec, draws, chunk_size=2, timeout_s=120, log=logged.append)
            assert address in logged[0]
    assert _files(tmp_path / "a") == _files(tmp_path / "b")


def _grid_rows(box, axis_values):
    from itertools import product

    from qcar.science import uncertain
    rows = []
    for d in product(axis_values, repeat=len(box.names)):
        p = box.perturbed(list(d))
        rows.append([getattr(p, k) for k in uncertain.PARAMETERS])
    return np.array(rows)


def test_worst_case_search_beats_a_brute_force_grid_and_its_value_is_the_reference_simulation():
    from qcar.science import iso2631, uncertain

    road = _roads(3000)[1]
    spec = study.StudySpec(K_LAG, (road,), FS)
    box = uncertain.ParametricUncertainty(P, {"k_s": 0.3, "c": 0.4})
    wc = study.worst_case(spec, box, road="chirp", metric="iso2631_weighted_rms_m_s2")
    grid = study.linear_chunk(spec, _grid_rows(box, np.linspace(-1.0, 1.0, 9)), 0)
    assert wc.local_optimum and np.all(grid["stable"])
    assert wc.value >= grid["iso2631_weighted_rms_m_s2"].max() * (1 - 1e-12)
    assert wc.value > wc.nominal
    # the value at the parameters found, from python-control's simulation and the ISO 2631 filter
    row = np.array([wc.parameters[k] for k in uncertain.PARAMETERS])
    ref = _reference(row, K_LAG, road[1])
    expect = iso2631.weighted_rms(ref["acc"], FS)
    assert wc.value == pytest.approx(expect, rel=1e-6)


def test_worst_case_is_infinite_where_the_box_holds_an_unstable_loop_and_bad_inputs_are_named():
    from qcar.science import uncertain

    spec = study.StudySpec(ct.ss([], [], [], [[0.95 * P.k_s]], inputs=[models.DEFLECTION], outputs=[models.FORCE]),
                           _roads(500), FS)
    # u = +0.95 k_s y nearly cancels the spring: with k_s ± 10 % the net stiffness k_s (1 + 0.1 δ) - 0.95 k_s
    # is positive at the nominal and negative at δ = -1
    box = uncertain.ParametricUncertainty(P, {"k_s": 0.1})
    wc = study.worst_case(spec, box, road="sine", metric="deflection_peak_m")
    assert math.isfinite(wc.nominal) and math.isinf(wc.value) and wc.delta == [-1.0] and not wc.local_optimum
    with pytest.raises(study.StudyError, match="road must be one of"):
        study.worst_case(spec, box, road="nope")
    with pytest.raises(study.StudyError, match="metric must be one of"):
        study.worst_case(spec, box, road="sine", metric="comfort")
    with pytest.raises(study.StudyError, match="min_step <= step"):
        study.worst_case(spec, box, road="sine", step=0.1, min_step=0.2)
