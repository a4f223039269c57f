"""The experiment API: one definition, the same samples on every backend, recordings that survive a crash."""

from __future__ import annotations

import json
import os

import control as ct
import numpy as np
import pytest
from scipy.signal import cont2discrete, dlsim

from qcar.sim import backends, catalog, experiment, recording, rig, runner, signals
from qcar.sim.sensors import SensorModel

from qcar.science import models

from qcar.repro import results
from qcar.sim.controller import DiscreteController
from qcar.sim.experiment import Experiment, ExperimentError, Limits


@pytest.fixture(scope="module")
def cfg() -> rig.RigConfig:
    return rig.RigConfig.from_params(results.params("rig"))


def _stable_controller(dt: float) -> DiscreteController:
    # A spring and a filtered damper across the suspension, u = -(200 + 50 s / (s/100 + 1)^2) y:
    # second order with a direct term, and a stable loop on the §4.3.2 rig (poles checked below).
    K = ct.ss(ct.tf([-50.0, 0.0], [1 / 100**2, 2 / 100, 1.0])) + ct.ss([], [], [], [[-200.0]])
    K = ct.ss(K.A, K.B, K.C, K.D, inputs=[models.DEFLECTION], outputs=[models.FORCE], name="K_test")
    return DiscreteController.from_continuous(K, dt)


def _road(seed=5, duration=4.0, fs=1000.0):
    t = signals.time_vector(duration, fs)
    return signals.road_profile(t, seed=seed, n_sines=20, band_rad_s=(1.0, 100.0), peak_m=0.01)[0]


def test_open_loop_same_samples_on_linear_and_mujoco(cfg):
    # 3 N peak: the §4.3.2 rig is soft (k_s = 100 N/m), larger forces reach the stroke stops.
    exp = catalog.sine_sum(duration_s=3.0, sample_rate_Hz=1000.0, seed=2, n_sines=10, band_rad_s=(1.0, 60.0),
                           road_peak_m=0.01, force_peak_N=3.0)
    a = runner.run(exp, backends.LinearBackend.from_params(cfg.params, cfg.force_limit_N))
    b = runner.run(exp, backends.MujocoBackend(cfg))
    assert set(a.signals) == set(b.signals) == set(experiment.ALL_SIGNALS)
    for s in a.signals:
        scale = max(np.max(np.abs(a.signals[s])), 1e-300)
        assert np.max(np.abs(a.signals[s] - b.signals[s])) / scale < 1e-8, s


def test_batch_path_gives_the_per_sample_samples(cfg):
    runs = catalog.sine_test(amplitude_m=0.005, sample_rate_Hz=1000.0, seed=1, frequencies_rad_s=[4.0, 30.0])
    sm = SensorModel(noise_std={models.DEFLECTION: 1e-5, models.ACCELERATION: 0.01},
                                quantum={models.BODY_DISPLACEMENT: 1e-6})
    for backend in (backends.LinearBackend.from_params(cfg.params, cfg.force_limit_N), backends.MujocoBackend(cfg),
                    backends.LinearBackend.from_params(cfg.params, cfg.force_limit_N, sensors=sm),
                    backends.MujocoBackend(cfg, sensors=sm)):
        batch = runner.run_many(runs, backend)
        for exp, rb in zip(runs[:2], batch[:2]):
            rs = runner.run(exp, backend)
            for s in rs.signals:
                np.testing.assert_allclose(rb.signals[s], rs.signals[s], rtol=0, atol=1e-14 * max(1, np.max(np.abs(rs.signals[s]))))


def test_linear_batch_path_keeps_its_per_sample_products(cfg):
    # run_batch makes its input products up front; every sample must still be bit-identical to the
    # recurrence x_{k+1} = x_k Ad' + u_k Bd' made one sample at a time (road and force both nonzero,
    # the force clamped, runs of several counts).
    lin = backends.LinearBackend.from_params(cfg.params, force_limit_N=2.0)
    rng = np.random.default_rng(8)
    for n_runs in (1, 3, 7):
        exps = [Experiment(f"r{i}", 1000.0, road_m=_road(seed=i, duration=1.5), force_N=rng.normal(0.0, 2.0, 1500))
                for i in range(n_runs)]
        got = lin.run_batch(exps)
        road = np.stack([e.road_m for e in exps])
        force = np.clip(np.stack([e.force_N for e in exps]), -2.0, 2.0)
        U = np.stack([road, force], axis=-1)
        X = np.zeros((n_runs, 1500, 4))
        x = np.zeros((n_runs, 4))
        for k in range(1500):
            X[:, k] = x
            x = x @ lin.Ad.T + U[:, k] @ lin.Bd.T
        Y = X @ lin.C.T + U @ lin.D.T
        for i, sig in enumerate(got):
            assert np.array_equal(sig[models.FORCE], force[i]) and np.array_equal(sig[models.ROAD], road[i])
            for j, name in enumerate(lin.outputs):
                assert np.array_equal(sig[name], Y[i, :, j]), (n_runs, name)
        assert np.sum(np.abs(force) == 2.0) > 10


def test_closed_loop_on_the_linear_backend_equals_the_discrete_interconnection(cfg):
    # Independent reference: plant ZOH (scipy) and the discrete controller assembled into one
    # discrete closed loop and simulated by scipy.signal.dlsim.
    fs, dt = 1000.0, 1e-3
    K = _stable_controller(dt)
    road = _road()
    exp = Experiment("cl", fs, road_m=road, controller=K)
    rec = runner.run(exp, backends.LinearBackend.from_params(cfg.params, force_limit_N=1e9))
    G = models.physical_model(cfg.params, outputs=[models.ACCELERATION, models.DEFLECTION])
    Ad, Bd, Cd, Dd, _ = cont2discrete((np.asarray(G.A), np.asarray(G.B), np.asarray(G.C), np.asarray(G.D)), dt)
    Ak, Bk, Ck, Dk = K.A, K.B, K.C, K.D
    # u = Ck xk + Dk (C_y x); plant x+ = Ad x + Bd_r r + Bd_u u; controller xk+ = Ak xk + Bk C_y x
    Cy = Cd[1:2]
    Acl = np.block([[Ad + Bd[:, 1:2] @ Dk @ Cy, Bd[:, 1:2] @ Ck], [Bk @ Cy, Ak]])
    Bcl = np.vstack([Bd[:, :1], np.zeros((Ak.shape[0], 1))])
    Ccl = np.vstack([np.hstack([Cy, np.zeros((1, Ak.shape[0]))]), np.hstack([Dk @ Cy, Ck])])
    _, y, _ = dlsim((Acl, Bcl, Ccl, np.zeros((2, 1)), dt), road)
    assert np.max(np.abs(np.linalg.eigvals(Acl))) < 1.0
    np.testing.assert_allclose(rec.signals[models.DEFLECTION], y[:, 0], atol=1e-12 * np.max(np.abs(y[:, 0])))
    np.testing.assert_allclose(rec.signals[models.FORCE], y[:, 1], atol=1e-9 * np.max(np.abs(y[:, 1])))
    assert np.max(np.abs(y[:, 1])) > 0.1   # the controller does act (0.18 N peak here)


def test_tight_mujoco_loop_equals_the_generic_step_path(cfg):
    # run() takes MujocoBackend.run_block; the Backend protocol's feedback()/step() must give the same samples.
    class Generic(backends.Backend):   # the sample-by-sample interface only: no block or batch path
        name = "generic"
        def __init__(self, inner):
            self.inner = inner
        def reset(self, experiment):
            self.inner.reset(experiment)
        def feedback(self):
            return self.inner.feedback()
        def step(self, road_m, force_N):
            return self.inner.step(road_m, force_N)
        def describe(self):
            return self.inner.describe()
    sm = SensorModel(noise_std={models.DEFLECTION: 1e-5}, quantum={models.DEFLECTION: 1e-6})
    exp = Experiment("cl", 1000.0, road_m=_road(duration=2.0), controller=_stable_controller(1e-3), seed=4)
    fast = runner.run(exp, backends.MujocoBackend(cfg, sensors=sm))
    slow = runner.run(exp, Generic(backends.MujocoBackend(cfg, sensors=sm)))
    for s in fast.signals:
        np.testing.assert_array_equal(fast.signals[s], slow.signals[s])


class _SampleBySample(backends.Backend):
    """The sample-by-sample interface of a backend only: the runner cannot take its block or batch path."""

    name = "sample_by_sample"

    def __init__(self, inner):
        self.inner = inner

    def reset(self, experiment):
        self.inner.reset(experiment)

    def feedback(self):
        return self.inner.feedback()

    def step(self, road_m, force_N):
        return self.inner.step(road_m, force_N)

    def describe(self):
        return self.inner.describe()


def test_linear_block_path_is_bit_identical_to_the_step_path(cfg):
    # Closed loop, saturated (the 1 N clamp binds: checked below), noisy and quantised sensors, a
    # block size that does not divide the run: run() takes LinearBackend.run_block; feedback()/step()
    # must give exactly the same samples, not merely close ones.
    sm = SensorModel(noise_std={models.DEFLECTION: 1e-5, models.ACCELERATION: 0.02, models.FORCE: 0.01},
                     quantum={models.DEFLECTION: 1e-6, models.BODY_DISPLACEMENT: 1e-6})
    exp = Experiment("cl", 1000.0, road_m=_road(duration=2.0), controller=_stable_controller(1e-3), seed=4,
                     force_N=1.5 * np.sin(np.arange(2000) / 50.0))
    fast_backend = backends.LinearBackend.from_params(cfg.params, force_limit_N=1.0, sensors=sm)
    assert isinstance(fast_backend, backends.BlockBackend)
    fast = runner.run(exp, fast_backend, block=300)
    slow = runner.run(exp, _SampleBySample(backends.LinearBackend.from_params(cfg.params, force_limit_N=1.0,
                                                                              sensors=sm)))
    assert list(fast.signals) == list(slow.signals)
    for s in fast.signals:
        assert np.array_equal(fast.signals[s], slow.signals[s]), s
    assert fast.meta["force_peak_commanded_N"] == slow.meta["force_peak_commanded_N"] > 1.0
    true_force = np.abs(fast.signals[models.FORCE] - sm.draw(exp.n_samples, exp.seed)[models.FORCE])
    assert np.sum(true_force > 1.0 - 1e-12) > 10          # saturated samples
    assert np.max(true_force) <= 1.0 + 1e-12
    # ... and so does the open loop, and a run stopped by its stroke limit in the middle of a block.
    stopped = Experiment("stroke", 1000.0, road_m=np.zeros(1000), force_N=np.full(1000, 1.0),
                         controller=_stable_controller(1e-3), limits=Limits(force_N=100.0, stroke_m=0.002, abort=True))
    for e in (Experiment("ol", 1000.0, road_m=_road(duration=1.0), seed=2), stopped):
        fast = runner.run(e, backends.LinearBackend.from_params(cfg.params, 137.0, sensors=sm), keep_partial=True)
        slow = runner.run(e, _SampleBySample(backends.LinearBackend.from_params(cfg.params, 137.0, sensors=sm)),
                          keep_partial=True)
        assert fast.meta.get("aborted") == slow.meta.get("aborted")
        for s in fast.signals:
            assert np.array_equal(fast.signals[s], slow.signals[s]), s
    assert "stroke limit" in fast.meta["aborted"] and 0 < len(fast) < stopped.n_samples


def test_block_path_stops_at_a_stroke_violation_on_the_last_sample_of_a_block(cfg):
    # With block=1 every sample is the last of its block: the block path must still stop at the
    # first violating sample, the one the sample-by-sample path stops at.
    t = signals.time_vector(1.0, 1000.0)
    exp = Experiment("stroke", 1000.0, road_m=np.zeros_like(t), force_N=np.full_like(t, 1.0),
                     limits=Limits(force_N=100.0, stroke_m=0.002, abort=True))
    stops = []
    for backend, block in ((backends.MujocoBackend(cfg), 1), (backends.MujocoBackend(cfg), 1000),
                           (backends.LinearBackend.from_params(cfg.params, cfg.force_limit_N), 1)):
        rec = runner.run(exp, backend, block=block, keep_partial=True)
        assert "stroke limit" in rec.meta["aborted"]
        stops.append(len(rec))
    assert stops[0] == stops[1] == stops[2] < exp.n_samples
    assert abs(rec.signals[models.DEFLECTION][-1]) > 0.002 >= np.max(np.abs(rec.signals[models.DEFLECTION][:-1]))


def test_run_refuses_an_object_that_is_not_a_backend():
    exp = Experiment("x", 1000.0, road_m=np.zeros(10))
    with pytest.raises(ExperimentError, match="run: backend must be a qcar.sim.backends.Backend"):
        runner.run(exp, object())
    with pytest.raises(ExperimentError, match="run_many: backend must be"):
        runner.run_many([exp], object())


def test_closed_loop_same_on_linear_and_mujoco(cfg):
    exp = Experiment("cl", 1000.0, road_m=_road(), controller=_stable_controller(1e-3))
    a = runner.run(exp, backends.LinearBackend.from_params(cfg.params, cfg.force_limit_N))
    b = runner.run(exp, backends.MujocoBackend(cfg))
    for s in (models.DEFLECTION, models.FORCE, models.ACCELERATION):
        assert np.max(np.abs(a.signals[s] - b.signals[s])) / np.max(np.abs(a.signals[s])) < 1e-8, s


def test_saturation_is_the_same_on_both_backends(cfg):
    t = signals.time_vector(1.0, 1000.0)
    exp = Experiment("sat", 1000.0, road_m=np.zeros_like(t), force_N=400.0 * np.sin(10 * t))
    a = runner.run(exp, backends.LinearBackend.from_params(cfg.params, cfg.force_limit_N))
    b = runner.run(exp, backends.MujocoBackend(cfg))
    assert np.max(np.abs(a.signals[models.FORCE])) == pytest.approx(cfg.force_limit_N)
    np.testing.assert_allclose(a.signals[models.FORCE], b.signals[models.FORCE], atol=1e-12)
    assert a.meta["force_peak_commanded_N"] == pytest.approx(400.0, rel=1e-4)


def test_sensor_noise_is_seeded_and_differs_between_seeds(cfg):
    sm = SensorModel(noise_std={models.BODY_DISPLACEMENT: 1e-4}, quantum={models.DEFLECTION: 1e-5})
    backend = backends.MujocoBackend(cfg, sensors=sm)
    runs = catalog.sine_test(amplitude_m=0.005, sample_rate_Hz=1000.0, seed=3, frequencies_rad_s=[10.0])[:2]
    r1, r2 = runner.run_many(runs, backend), runner.run_many(runs, backend)
    np.testing.assert_array_equal(r1[0].signals[models.BODY_DISPLACEMENT], r2[0].signals[models.BODY_DISPLACEMENT])
    assert not np.array_equal(r1[0].signals[models.BODY_DISPLACEMENT], r1[1].signals[models.BODY_DISPLACEMENT])
    q = r1[0].signals[models.DEFLECTION] / 1e-5
    np.testing.assert_allclose(q, np.round(q), atol=1e-6)
    noise = r1[0].signals[models.BODY_DISPLACEMENT] - runner.run_many(runs[:1], backends.MujocoBackend(cfg))[0].signals[models.BODY_DISPLACEMENT]
    assert np.std(noise) == pytest.approx(1e-4, rel=0.05)   # 9000 samples: the std estimate is within ~1.5 %


def test_controller_sees_the_recorded_noisy_deflection(cfg):
    sm = SensorModel(noise_std={models.DEFLECTION: 1e-4})
    K = DiscreteController(np.zeros((1, 1)), np.zeros((1, 1)), np.zeros((1, 1)), [[-100.0]], 1e-3)   # u = -100 y
    exp = Experiment("p", 1000.0, road_m=_road(duration=1.0), controller=K)
    rec = runner.run(exp, backends.LinearBackend.from_params(cfg.params, 1e9, sensors=sm))
    np.testing.assert_allclose(rec.signals[models.FORCE], -100.0 * rec.signals[models.DEFLECTION], rtol=1e-12)


@pytest.mark.parametrize("kwargs,field", [
    ({"force_N": np.zeros(5)}, "force_N"),
    ({"road_m": np.array([0.0, np.nan, 0.0])}, "road_m"),
    ({"record": ("body_acceleration_g",)}, "record"),
    ({"sample_rate_Hz": 0.0}, "sample_rate_Hz"),
    ({"controller": DiscreteController(np.zeros((1, 1)), np.zeros((1, 1)), np.zeros((1, 1)), [[1.0]], 0.01)}, "controller"),
])
def test_bad_experiment_names_the_field(kwargs, field):
    base = {"name": "x", "sample_rate_Hz": 1000.0, "road_m": np.zeros(10)}
    base.update(kwargs)
    with pytest.raises(ExperimentError, match=field):
        Experiment(**base)


def test_backend_refuses_a_sample_period_that_is_not_a_multiple_of_the_step(cfg):
    exp = Experiment("x", 300.0, road_m=np.zeros(10))
    with pytest.raises(ExperimentError, match="multiple"):
        runner.run(exp, backends.MujocoBackend(cfg))


def test_stroke_limit_abort_keeps_the_samples(cfg, tmp_path):
    t = signals.time_vector(5.0, 1000.0)
    exp = Experiment("push", 1000.0, road_m=np.zeros_like(t), force_N=np.full_like(t, 100.0),
                     limits=Limits(force_N=137.0, stroke_m=0.02, abort=True))
    w = recording.Writer(tmp_path / "rec", list(exp.record), {"experiment": exp.describe()}, flush_every=100)
    with pytest.raises(experiment.LimitExceeded, match="stroke"):
        runner.run(exp, backends.LinearBackend.from_params(cfg.params, 137.0), writer=w)
    rec = recording.read(tmp_path / "rec")
    assert rec.meta["status"] == "aborted" and "stroke" in rec.meta["reason"]
    assert 0 < len(rec) < exp.n_samples
    assert np.max(np.abs(rec.signals[models.DEFLECTION][:-1])) <= 0.02 < abs(rec.signals[models.DEFLECTION][-1])


def test_recording_round_trip_is_exact_and_never_overwrites(cfg, tmp_path):
    exp = catalog.step(amplitude_m=0.01, start_s=0.1, duration_s=2.5, sample_rate_Hz=1000.0)
    folder = tmp_path / "step"
    w = recording.Writer(folder, list(exp.record), {"experiment": exp.describe()}, flush_every=500)
    rec = runner.run(exp, backends.MujocoBackend(cfg), writer=w)
    back = recording.read(folder)
    assert back.meta["status"] == "complete" and back.meta["n_samples"] == exp.n_samples
    for s in exp.record:
        np.testing.assert_array_equal(back.signals[s], rec.signals[s])
    before = (folder / "samples.csv").read_bytes()
    with pytest.raises(recording.RecordingError, match="never overwritten"):
        recording.Writer(folder, list(exp.record), {})
    assert (folder / "samples.csv").read_bytes() == before


def test_a_crashed_run_keeps_every_flushed_sample(tmp_path):
    w = recording.Writer(tmp_path / "crash", ["road_displacement_m"], {"experiment": "x"}, flush_every=10)
    for k in range(5):
        w.append(np.arange(10) * 1e-3 + k * 1e-2, {"road_displacement_m": np.full(10, float(k))})
    # no close(): the process "dies" here
    rec = recording.read(tmp_path / "crash")
    assert rec.meta["status"] == "running" and len(rec) == 50 and rec.meta["n_samples"] == 50
    os.close(w._fd)


def test_ctrl_c_marks_the_recording_aborted(tmp_path):
    with pytest.raises(KeyboardInterrupt):
        with recording.Writer(tmp_path / "int", ["road_displacement_m"], {}) as w:
            w.append([0.0], {"road_displacement_m": [1.0]})
            raise KeyboardInterrupt()
    meta = json.loads((tmp_path / "int" / "meta.json").read_text())
    assert meta["status"] == "aborted" and meta["reason"].startswith("KeyboardInterrupt") and meta["n_samples"] == 1


def test_recording_metadata_names_backend_parameters_and_software(cfg, tmp_path):
    exp = catalog.step(amplitude_m=0.01, start_s=0.1, duration_s=0.2, sample_rate_Hz=1000.0, seed=9)
    backend = backends.MujocoBackend(cfg)
    w = recording.Writer(tmp_path / "m", list(exp.record), {"experiment": exp.describe(), "backend": backend.describe()})
    runner.run(exp, backend, writer=w)
    meta = recording.read(tmp_path / "m").meta
    assert meta["backend"]["rig"]["params"]["k_t"] == cfg.params.k_t
    assert meta["experiment"]["seed"] == 9 and meta["software"]["mujoco"] != "not installed"
    assert meta["columns"][0] == "time_s" and all(c.endswith(("_m", "_N", "_m_s2")) for c in meta["columns"][1:])
