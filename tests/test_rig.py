"""The MJCF rig: it loads and steps cleanly, matches the §4.2 model, and its accessors mean what they say."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from qcar.sim import backends, rig, runner

from qcar.science import models

from qcar.repro import mjcfdoc, paths, results

MJCF_DIR = paths.ROOT / "mjcf"
MODEL_FILES = sorted(MJCF_DIR.glob("*.xml"))


@pytest.fixture(scope="module")
def cfg() -> rig.RigConfig:
    return rig.RigConfig.from_params(results.params("rig"))


def _random_params(rng: np.random.Generator) -> models.QuarterCarParams:
    return models.QuarterCarParams(m_s=rng.uniform(5, 50), m_u=rng.uniform(2, 20), k_s=rng.uniform(50, 5e4),
                                   k_t=rng.uniform(50, 2e5), c=rng.uniform(0, 300))


def test_every_committed_model_loads_and_steps_without_warnings():
    assert {f.name for f in MODEL_FILES} == {"quarter_car.xml", "scene.xml", "quarter_car_servo_road.xml",
                                            "scene_servo_road.xml"}
    for path in MODEL_FILES:
        m = mujoco.MjModel.from_xml_path(str(path))
        d = mujoco.MjData(m)
        d.ctrl[:] = 0.5 * m.actuator_ctrlrange[:, 1]   # push every actuator, not only rest
        mujoco.mj_step(m, d, nstep=2000)
        warnings = {mujoco.mjtWarning(i).name: int(d.warning[i].number) for i in range(len(d.warning))
                    if d.warning[i].number}
        assert not warnings, f"{path.name}: MuJoCo warnings {warnings}"
        assert np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qacc))


def test_committed_mjcf_is_what_params_yaml_generates(cfg):
    # The MJCF never drifts from the parameters the state-space models use.
    assert (MJCF_DIR / "quarter_car.xml").read_text() == rig.mjcf(cfg.with_road("mocap"))
    assert (MJCF_DIR / "quarter_car_servo_road.xml").read_text() == rig.mjcf(cfg.with_road("servo"))
    assert (MJCF_DIR / "scene.xml").read_text() == rig.scene("quarter_car.xml")
    assert (MJCF_DIR / "README.md").read_text() == mjcfdoc.readme(cfg)


def test_every_joint_actuator_and_sensor_is_named(cfg):
    for road in ("mocap", "servo"):
        m = rig.model(cfg.with_road(road))
        for kind, count in ((mujoco.mjtObj.mjOBJ_JOINT, m.njnt), (mujoco.mjtObj.mjOBJ_ACTUATOR, m.nu),
                            (mujoco.mjtObj.mjOBJ_SENSOR, m.nsensor), (mujoco.mjtObj.mjOBJ_TENDON, m.ntendon)):
            names = [mujoco.mj_id2name(m, kind, i) for i in range(count)]
            assert all(names), f"{road}: unnamed {kind.name} in {names}"


@pytest.mark.parametrize("seed", range(4))
def test_linearization_equals_the_state_space_model(cfg, seed):
    rng = np.random.default_rng(seed)
    p = models.QuarterCarParams.tuned() if seed == 0 else _random_params(rng)
    c = rig.RigConfig(params=p, force_limit_N=cfg.force_limit_N, stroke_m=cfg.stroke_m)
    lin = rig.linearize(c)
    ref = models.physical_model(p)
    for name in "ABCD":
        assert rig.relative_mismatch(np.asarray(getattr(lin, name)), np.asarray(getattr(ref, name))) <= 1e-6, name


def test_mismatch_measure_detects_a_wrong_parameter(cfg):
    # The check can fail: a rig built with another k_t does not pass against the model.
    lin = rig.linearize(rig.RigConfig(params=cfg.params.replace(k_t=cfg.params.k_t * 1.001)))
    ref = models.physical_model(cfg.params)
    assert rig.relative_mismatch(np.asarray(lin.B), np.asarray(ref.B)) > 1e-4


def test_gravity_is_preloaded_and_removed_from_the_accelerometer(cfg):
    r = rig.Rig(cfg)
    mujoco.mj_step(r.model, r.data, nstep=3000)       # 3 s at rest
    assert np.max(np.abs(r.state())) < 1e-12           # qpos = 0 is the static equilibrium
    assert r.sensor(rig.SENSOR_ACCELEROMETER)[2] == pytest.approx(cfg.gravity_m_s2, abs=1e-9)
    assert r.body_acceleration() == pytest.approx(0.0, abs=1e-9)


def test_accelerometer_reads_newtons_law_for_a_force(cfg):
    r = rig.Rig(cfg)
    r.set_force(10.0)
    r.forward()
    assert r.body_acceleration() == pytest.approx(10.0 / cfg.params.m_s, rel=1e-9)
    assert r.unsprung_acceleration() == pytest.approx(-10.0 / cfg.params.m_u, rel=1e-9)
    assert r.applied_force() == pytest.approx(10.0)


def test_force_is_clamped_at_the_actuator_limit(cfg):
    r = rig.Rig(cfg)
    r.set_force(10 * cfg.force_limit_N)
    r.forward()
    assert r.applied_force() == pytest.approx(cfg.force_limit_N)
    assert cfg.force_limit_N == 137.0   # lower end of the XTB38 continuous range, §4.1.1


def test_stroke_limit_stops_the_deflection(cfg):
    # A static force that would deflect 2x the stroke on the linear model is held near the stop.
    c = rig.RigConfig(params=cfg.params, force_limit_N=1000.0, stroke_m=0.01)
    r = rig.Rig(c)
    k_s = c.params.k_s                                 # static: k_s (x_s - x_u) = F
    r.set_force(2 * c.stroke_m * k_s)
    mujoco.mj_step(r.model, r.data, nstep=20000)
    assert r.deflection() == pytest.approx(c.stroke_m, rel=0.05)
    free = rig.Rig(rig.RigConfig(params=cfg.params, force_limit_N=1000.0, stroke_m=1.0))
    free.set_force(2 * c.stroke_m * k_s)
    mujoco.mj_step(free.model, free.data, nstep=20000)
    assert free.deflection() > 1.5 * c.stroke_m


def test_mocap_road_gives_the_exact_prescribed_displacement(cfg):
    # A road held at x_r moves the unsprung mass as k_t x_r / m_u from rest, as in eq. 4.24.
    r = rig.Rig(cfg)
    r.set_road(0.01)
    r.forward()
    assert r.road_displacement() == pytest.approx(0.01, abs=1e-15)   # Z_ROAD + x_r - Z_ROAD rounds
    assert r.unsprung_acceleration() == pytest.approx(cfg.params.k_t * 0.01 / cfg.params.m_u, rel=1e-12)
    assert float(r.sensor(rig.SENSOR_ROAD)[2]) - rig.Z_ROAD == pytest.approx(0.01, abs=1e-15)


def test_servo_road_tracks_a_slow_command(cfg):
    r = rig.Rig(cfg.with_road("servo"))
    r.set_road(0.01)
    mujoco.mj_step(r.model, r.data, nstep=20000)       # 20 s: the slow body mode has settled enough
    assert r.road_displacement() == pytest.approx(0.01, abs=1e-4)


def test_frictionloss_is_off_by_default_and_holds_the_masses_when_on(cfg):
    # Coulomb friction larger than the spring force (k_s x = 1 N here) holds a deflection,
    # which no viscous damping can do; without it the deflection oscillates away.
    assert cfg.frictionloss_N == 0.0
    def deflection_after(friction):
        r = rig.Rig(rig.RigConfig(params=cfg.params, frictionloss_N=friction))
        r.set_state(np.array([0.01, 0.0, 0.0, 0.0]))
        mujoco.mj_step(r.model, r.data, nstep=5000)
        return r.deflection()
    assert deflection_after(5.0) == pytest.approx(0.01, rel=0.1)
    assert abs(deflection_after(0.0)) < 0.5 * 0.01


@pytest.mark.parametrize("field,value,match", [
    ("force_limit_N", -1.0, "force_limit_N"),
    ("stroke_m", math.nan, "stroke_m"),
    ("integrator", "Verlet", "integrator"),
    ("road", "conveyor", "road"),
])
def test_bad_rig_config_names_the_field(field, value, match):
    with pytest.raises(rig.RigConfigError, match=match):
        rig.RigConfig(params=models.QuarterCarParams.tuned(), **{field: value})


def test_params_section_missing_field_is_named():
    section = dict(results.params("rig"))
    del section["stroke_m"]
    with pytest.raises(rig.RigConfigError, match="stroke_m"):
        rig.RigConfig.from_params(section)
    with pytest.raises(rig.RigConfigError, match="force_limit"):
        rig.force_limit("nominal")


def test_time_domain_matches_exact_discretisation_within_the_rk4_bound(cfg):
    from qcar.sim import catalog
    exp = catalog.sine_sum(duration_s=3.0, sample_rate_Hz=1000.0, seed=11, n_sines=8, band_rad_s=(1.0, 80.0),
                           road_peak_m=0.01, force_peak_N=30.0)
    a = runner.run(exp, backends.LinearBackend.from_params(cfg.params, cfg.force_limit_N))
    b = runner.run(exp, backends.MujocoBackend(cfg))
    rho = float(np.max(np.abs(np.linalg.eigvals(np.asarray(models.physical_model(cfg.params).A)))))
    tol = 10 * exp.n_samples * ((rho * cfg.timestep_s) ** 5 / 120 + np.finfo(float).eps)
    for s in (models.DEFLECTION, models.ACCELERATION, models.BODY_DISPLACEMENT):
        err = np.max(np.abs(a.signals[s] - b.signals[s])) / np.max(np.abs(a.signals[s]))
        assert err <= tol, (s, err, tol)


def test_euler_integrator_is_measurably_worse_than_the_bound(cfg):
    # The bound is tight enough to tell integrators apart (so the test above can fail).
    from qcar.sim import catalog
    exp = catalog.sine_sum(duration_s=3.0, sample_rate_Hz=1000.0, seed=11, n_sines=8, band_rad_s=(1.0, 80.0),
                           road_peak_m=0.01, force_peak_N=30.0)
    euler = rig.RigConfig(params=cfg.params, integrator="Euler")
    a = runner.run(exp, backends.LinearBackend.from_params(cfg.params, cfg.force_limit_N))
    b = runner.run(exp, backends.MujocoBackend(euler))
    err = np.max(np.abs(a.signals[models.DEFLECTION] - b.signals[models.DEFLECTION])) / np.max(np.abs(a.signals[models.DEFLECTION]))
    assert err > 1e-5
