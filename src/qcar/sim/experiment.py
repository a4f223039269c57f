"""One experiment definition, run unchanged on several backends.

An :class:`Experiment` says what is applied (road displacement and upper-motor
force, sample by sample, and optionally a discrete controller closing the loop
from the suspension deflection), at what sample rate, what is recorded and
the safety limits.  A backend is anything with the small sample-by-sample
interface of :class:`Backend`, which is what a real-time rig can implement
(the hardware adapter streams one command packet per sample and receives one
measurement packet back):

``reset(experiment)``
    bring the plant to rest at t = 0;
``feedback()``
    the position-level measurements at the current sample t_k, available before
    the command is chosen (no direct feed-through from the command);
``step(road_m, force_N)``
    hold the commands over [t_k, t_{k+1}) and return every measured signal of
    sample k.

Timing convention, the same on every simulated backend: sample k holds the
positions at t_k and the body acceleration just after command k takes effect
(y_k = C x_k + D u_k, the accelerometer's direct force term included).  A
real rig samples its accelerometer before it applies command k; the hardware
protocol documents that one-sample offset of the direct term.

Backends here: :class:`LinearBackend` (exact zero-order-hold discretisation of
a state-space model) and :class:`MujocoBackend` (the MJCF rig).  Open-loop
experiments without per-sample logic also have a batch path
(``run_batch``), which the MuJoCo backend runs in C through
``mujoco.rollout`` on all cores.

Examples
--------
>>> import numpy as np
>>> from qcar.sim import experiment, signals
>>> from qcar.science import models
>>> p = models.QuarterCarParams.tuned()
>>> t = signals.time_vector(2.0, 1000.0)
>>> exp = experiment.Experiment("demo", 1000.0, road_m=signals.sine(t, 0.01, 5.0))
>>> lin = experiment.LinearBackend.from_params(p, force_limit_N=137.0)
>>> rec = experiment.run(exp, lin)
>>> len(rec), sorted(rec.signals)[:2]
(2000, ['actuator_force_N', 'body_acceleration_m_s2'])
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Protocol, Sequence

import control as ct
import mujoco
import numpy as np

from qcar.science import models

from qcar.sim import recording, rig

ALL_SIGNALS = (models.ROAD, models.FORCE, models.DEFLECTION, models.ACCELERATION,
               models.BODY_DISPLACEMENT, models.UNSPRUNG_DISPLACEMENT)
FEEDBACK_SIGNALS = (models.DEFLECTION,)


class ExperimentError(ValueError):
    """An experiment definition or a backend does not fit (the message names the field)."""


class LimitExceeded(RuntimeError):
    """A safety limit was exceeded in an experiment that aborts on violation."""


@dataclass(frozen=True)
class Limits:
    """Safety limits of an experiment.

    ``force_N``: largest commanded force magnitude [N] (commands beyond are
    clamped and counted); ``stroke_m``: largest |x_s - x_u| [m];
    ``abort``: stop the run (recording marked aborted) at the first stroke
    violation instead of counting.
    """

    force_N: float
    stroke_m: float
    abort: bool = False

    def __post_init__(self) -> None:
        for name in ("force_N", "stroke_m"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise ExperimentError(f"Limits.{name} must be a finite number > 0, got {v!r}")


class DiscreteController:
    """A discrete LTI controller u_k = C x_k + D y_k, x_{k+1} = A x_k + B y_k.

    Built from a continuous controller by :meth:`from_continuous` (Tustin by
    default: the usual digital implementation of an analogue design, exact in
    its frequency warping at DC).  Input and output names say what it reads
    and drives; the loop sign is u = +K y (MATLAB ``lft``/``hinfsyn``).
    """

    def __init__(self, A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, dt_s: float,
                 input_name: str = models.DEFLECTION, output_name: str = models.FORCE,
                 description: str = "") -> None:
        self.A, self.B = np.atleast_2d(np.asarray(A, float)), np.atleast_2d(np.asarray(B, float))
        self.C, self.D = np.atleast_2d(np.asarray(C, float)), np.atleast_2d(np.asarray(D, float))
        n = self.A.shape[0]
        if self.A.shape != (n, n) or self.B.shape != (n, 1) or self.C.shape != (1, n) or self.D.shape != (1, 1):
            raise ExperimentError("DiscreteController: expected a SISO controller, A n×n, B n×1, C 1×n, D 1×1; got "
                                  f"{self.A.shape}, {self.B.shape}, {self.C.shape}, {self.D.shape}")
        if input_name not in FEEDBACK_SIGNALS:
            raise ExperimentError(f"DiscreteController.input_name must be one of {FEEDBACK_SIGNALS}, got {input_name!r}")
        self.dt_s = float(dt_s)
        self.input_name, self.output_name = input_name, output_name
        self.description = description
        # One matrix product per sample: [x_{k+1}; u_k] = M [x_k; y_k].
        self._M = np.block([[self.A, self.B], [self.C, self.D]])
        self._z = np.zeros(n + 1)
        self.x = np.zeros(n)

    @classmethod
    def from_continuous(cls, K: ct.StateSpace, dt_s: float, method: str = "tustin", **kw: Any) -> "DiscreteController":
        if not isinstance(K, ct.StateSpace) or K.dt not in (0, None):
            raise ExperimentError("DiscreteController.from_continuous: K must be a continuous-time StateSpace")
        Kd = ct.c2d(K, dt_s, method=method)
        kw.setdefault("description", f"{K.name}, discretised by {method} at {dt_s} s")
        return cls(Kd.A, Kd.B, Kd.C, Kd.D, dt_s, **kw)

    @property
    def order(self) -> int:
        return self.A.shape[0]

    def reset(self) -> None:
        self.x = np.zeros(self.order)

    def update(self, y: float) -> float:
        self._z[:-1] = self.x
        self._z[-1] = y
        out = self._M @ self._z
        self.x = out[:-1]
        return float(out[-1])

    def describe(self) -> dict[str, Any]:
        return {"order": self.order, "dt_s": self.dt_s, "input": self.input_name, "output": self.output_name,
                "description": self.description, "A": self.A, "B": self.B, "C": self.C, "D": self.D}


@dataclass
class Experiment:
    """What is applied, for how long, at what rate, what is recorded, and the limits.

    Parameters
    ----------
    name : str
        Identifier, used in recordings.
    sample_rate_Hz : float
        Command and measurement rate.
    road_m : array
        Road displacement x_r per sample [m]; its length sets the duration.
    force_N : array, optional
        Feed-forward upper-motor force per sample [N] (zero if omitted).
    controller : DiscreteController, optional
        Closes the loop u_k = force_N[k] + K(y_k), at the sample rate.
    record : sequence of str
        Signals to keep (names from :mod:`qcar.science.models`).
    limits : Limits, optional
        Safety limits; backends clamp force to their own actuator limit too.
    seed : int
        Seed of everything random in the run (sensor noise on simulated backends).
    meta : dict
        How the inputs were made (their generator's parameters), for the record.
    """

    name: str
    sample_rate_Hz: float
    road_m: np.ndarray
    force_N: np.ndarray | None = None
    controller: DiscreteController | None = None
    record: Sequence[str] = ALL_SIGNALS
    limits: Limits | None = None
    seed: int = 0
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ExperimentError(f"Experiment.name must be a non-empty string, got {self.name!r}")
        fs = self.sample_rate_Hz
        if not isinstance(fs, (int, float)) or not math.isfinite(fs) or fs <= 0:
            raise ExperimentError(f"Experiment.sample_rate_Hz must be a finite number > 0, got {fs!r}")
        self.road_m = np.asarray(self.road_m, dtype=float)
        if self.road_m.ndim != 1 or self.road_m.size < 1 or not np.all(np.isfinite(self.road_m)):
            raise ExperimentError(f"Experiment.road_m must be a finite 1-D array of samples, got shape {self.road_m.shape}")
        if self.force_N is None:
            self.force_N = np.zeros_like(self.road_m)
        self.force_N = np.asarray(self.force_N, dtype=float)
        if self.force_N.shape != self.road_m.shape or not np.all(np.isfinite(self.force_N)):
            raise ExperimentError(f"Experiment.force_N must be finite with the shape of road_m {self.road_m.shape}, "
                                  f"got {self.force_N.shape}")
        unknown = [s for s in self.record if s not in ALL_SIGNALS]
        if unknown or not self.record:
            raise ExperimentError(f"Experiment.record: unknown signal(s) {unknown}; expected a subset of {ALL_SIGNALS}")
        if self.controller is not None and not math.isclose(self.controller.dt_s, 1.0 / fs, rel_tol=1e-12):
            raise ExperimentError(f"Experiment.controller runs at dt = {self.controller.dt_s} s, "
                                  f"but the experiment samples at {fs} Hz")
        self.record = tuple(self.record)

    @property
    def n_samples(self) -> int:
        return int(self.road_m.size)

    @property
    def dt_s(self) -> float:
        return 1.0 / float(self.sample_rate_Hz)

    @property
    def duration_s(self) -> float:
        return self.n_samples * self.dt_s

    @property
    def time_s(self) -> np.ndarray:
        return np.arange(self.n_samples) * self.dt_s

    def describe(self) -> dict[str, Any]:
        """The definition, JSON-ready (the input arrays are summarised, not copied)."""
        return {
            "name": self.name, "sample_rate_Hz": float(self.sample_rate_Hz), "n_samples": self.n_samples,
            "duration_s": self.duration_s, "record": list(self.record), "seed": int(self.seed),
            "limits": None if self.limits is None else vars(self.limits),
            "controller": None if self.controller is None else self.controller.describe(),
            "inputs": self.meta,
            "road_peak_m": float(np.max(np.abs(self.road_m))),
            "force_peak_N": float(np.max(np.abs(self.force_N))),
        }


@dataclass(frozen=True)
class SensorModel:
    """Additive white noise (std, seeded) and quantisation (step) per signal, in SI units.

    Used by the simulated backends; a real rig brings its own.  Zero means off.
    """

    noise_std: Mapping[str, float] = field(default_factory=dict)
    quantum: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for what, table in (("noise_std", self.noise_std), ("quantum", self.quantum)):
            for name, v in table.items():
                if name not in ALL_SIGNALS:
                    raise ExperimentError(f"SensorModel.{what}: unknown signal {name!r}; expected one of {ALL_SIGNALS}")
                if not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                    raise ExperimentError(f"SensorModel.{what}[{name!r}] must be a finite number >= 0, got {v!r}")

    @property
    def active(self) -> bool:
        return any(self.noise_std.values()) or any(self.quantum.values())

    def draw(self, n: int, seed: int) -> dict[str, np.ndarray]:
        """The run's noise, per signal, drawn up front from ``seed`` in a fixed order.

        Drawing it once per run makes the noise independent of how the run is
        executed (batch, sample by sample, in blocks) and lets the deflection
        a controller reads at sample k be exactly the one recorded.
        """
        rng = np.random.default_rng(seed)
        return {name: rng.normal(0.0, self.noise_std[name], size=n)
                for name in ALL_SIGNALS if self.noise_std.get(name, 0.0)}

    def measure(self, name: str, x: np.ndarray | float, noise: dict[str, np.ndarray],
                index: slice | int) -> np.ndarray | float:
        """True value(s) x of signal ``name`` at ``index`` as the sensor reports them."""
        if name in noise:
            x = x + noise[name][index]
        q = self.quantum.get(name, 0.0)
        if q:
            x = q * np.round(np.asarray(x) / q)
            if np.ndim(x) == 0:
                x = float(x)
        return x

    def apply(self, signals: dict[str, np.ndarray], seed: int) -> dict[str, np.ndarray]:
        """Whole recorded runs (arrays from sample 0) as the sensors report them."""
        if not self.active:
            return signals
        n = len(next(iter(signals.values())))
        noise = self.draw(n, seed)
        return {k: (self.measure(k, np.asarray(v, dtype=float), noise, slice(0, n)) if k in ALL_SIGNALS else v)
                for k, v in signals.items()}


class _SimulatedSensors:
    """Sensor noise for simulated backends, drawn per run (see :meth:`SensorModel.draw`)."""

    sensors: SensorModel
    _noise: dict[str, np.ndarray]
    _k: int

    def _start_sensors(self, experiment: "Experiment") -> None:
        self._noise = self.sensors.draw(experiment.n_samples, experiment.seed) if self.sensors.active else {}
        self._k = 0

    def _feedback(self, y: float) -> dict[str, float]:
        if self.sensors.active:
            y = float(self.sensors.measure(models.DEFLECTION, y, self._noise, self._k))
        return {models.DEFLECTION: y}

    def _measured(self, out: dict[str, float]) -> dict[str, float]:
        if self.sensors.active:
            out = {k: float(self.sensors.measure(k, v, self._noise, self._k)) for k, v in out.items()}
        self._k += 1
        return out

    def _measured_batch(self, sig: dict[str, np.ndarray], seed: int) -> dict[str, np.ndarray]:
        return self.sensors.apply(sig, seed)


class Backend(Protocol):
    """The sample-by-sample interface every backend implements (see the module docstring)."""

    name: str

    def reset(self, experiment: Experiment) -> None: ...

    def feedback(self) -> dict[str, float]: ...

    def step(self, road_m: float, force_N: float) -> dict[str, float]: ...

    def describe(self) -> dict[str, Any]: ...


class LinearBackend(_SimulatedSensors):
    """A linear state-space model, discretised exactly (zero-order hold on the inputs).

    ``sys`` maps [x_r, F] to outputs that include :data:`FEEDBACK_SIGNALS`;
    the applied force is clamped to ``force_limit_N``.  Outputs the model
    does not have are absent from its recordings (the N4S4 model has no x_s).
    """

    name = "linear"

    def __init__(self, sys: ct.StateSpace, force_limit_N: float, sensors: SensorModel | None = None,
                 label: str | None = None) -> None:
        if list(sys.input_labels) != [models.ROAD, models.FORCE]:
            raise ExperimentError(f"LinearBackend: inputs must be [{models.ROAD}, {models.FORCE}], got {sys.input_labels}")
        if models.DEFLECTION not in sys.output_labels:
            raise ExperimentError(f"LinearBackend: the model needs a {models.DEFLECTION!r} output for feedback")
        self.sys = sys
        self.force_limit_N = float(force_limit_N)
        self.sensors = sensors or SensorModel()
        self.label = label or sys.name
        self.outputs = list(sys.output_labels)
        self._iy = self.outputs.index(models.DEFLECTION)
        if np.any(np.asarray(sys.D)[self._iy] != 0):
            raise ExperimentError("LinearBackend: the deflection output must have no direct feed-through")
        self._dt = None

    @classmethod
    def from_params(cls, p: models.QuarterCarParams, force_limit_N: float, **kw: Any) -> "LinearBackend":
        outs = [models.ACCELERATION, models.DEFLECTION, models.BODY_DISPLACEMENT, models.UNSPRUNG_DISPLACEMENT]
        return cls(models.physical_model(p, outputs=outs, name="physical_model"), force_limit_N, **kw)

    def _discretise(self, dt: float) -> None:
        if self._dt == dt:
            return
        self.Ad, self.Bd = models.zoh(self.sys, dt)
        self.C, self.D = np.asarray(self.sys.C), np.asarray(self.sys.D)
        self._dt = dt

    def describe(self) -> dict[str, Any]:
        return {"backend": self.name, "model": self.label, "force_limit_N": self.force_limit_N,
                "discretisation": "exact zero-order hold (matrix exponential)",
                "A": self.sys.A, "B": self.sys.B, "C": self.sys.C, "D": self.sys.D,
                "sensors": {"noise_std": dict(self.sensors.noise_std), "quantum": dict(self.sensors.quantum)}}

    def reset(self, experiment: Experiment) -> None:
        self._discretise(experiment.dt_s)
        self.x = np.zeros(self.sys.nstates)
        self._start_sensors(experiment)

    def feedback(self) -> dict[str, float]:
        return self._feedback(float(self.C[self._iy] @ self.x))

    def step(self, road_m: float, force_N: float) -> dict[str, float]:
        f = min(max(force_N, -self.force_limit_N), self.force_limit_N)
        u = np.array([road_m, f])
        y = self.C @ self.x + self.D @ u
        self.x = self.Ad @ self.x + self.Bd @ u
        out = {models.ROAD: float(road_m), models.FORCE: f}
        out.update({name: float(v) for name, v in zip(self.outputs, y)})
        return self._measured(out)

    def run_batch(self, experiments: Sequence[Experiment]) -> list[dict[str, np.ndarray]]:
        """All open-loop runs at once (vectorised over runs); same samples as :meth:`step`."""
        _check_batch(experiments)
        exp0 = experiments[0]
        self._discretise(exp0.dt_s)
        road = np.stack([e.road_m for e in experiments])        # (runs, n)
        force = np.clip(np.stack([e.force_N for e in experiments]), -self.force_limit_N, self.force_limit_N)
        U = np.stack([road, force], axis=-1)                      # (runs, n, 2)
        n_runs, n = road.shape
        X = np.zeros((n_runs, n, self.sys.nstates))
        x = np.zeros((n_runs, self.sys.nstates))
        AdT, BdT = self.Ad.T, self.Bd.T
        for k in range(n):
            X[:, k] = x
            x = x @ AdT + U[:, k] @ BdT
        Y = X @ self.C.T + U @ self.D.T
        out = []
        for i, e in enumerate(experiments):
            sig = {models.ROAD: road[i], models.FORCE: force[i]}
            sig.update({name: Y[i, :, j] for j, name in enumerate(self.outputs)})
            out.append(self._measured_batch(sig, e.seed))
        return out


class MujocoBackend(_SimulatedSensors):
    """The MJCF rig of :mod:`qcar.sim.rig`, one physics step (or several) per sample."""

    name = "mujoco"

    def __init__(self, cfg: rig.RigConfig, sensors: SensorModel | None = None, nthread: int | None = None) -> None:
        self.cfg = cfg
        self.rig = rig.Rig(cfg)
        self.sensors = sensors or SensorModel()
        self.nthread = nthread

    def describe(self) -> dict[str, Any]:
        return {"backend": self.name, "rig": self.cfg.describe(), "mujoco": mujoco.__version__,
                "sensors": {"noise_std": dict(self.sensors.noise_std), "quantum": dict(self.sensors.quantum)}}

    def _substeps(self, experiment: Experiment) -> int:
        ratio = experiment.dt_s / self.cfg.timestep_s
        n = int(round(ratio))
        if n < 1 or abs(ratio - n) > 1e-9 * ratio:
            raise ExperimentError(f"MujocoBackend: the sample period {experiment.dt_s} s is not a multiple of the "
                                  f"physics time step {self.cfg.timestep_s} s")
        return n

    def reset(self, experiment: Experiment) -> None:
        self.nsub = self._substeps(experiment)
        mujoco.mj_resetData(self.rig.model, self.rig.data)
        self.rig.set_road(0.0)
        self._start_sensors(experiment)
        self._exp = experiment
        self._raw = np.empty((experiment.n_samples, self.rig.model.nsensordata))

    def run_block(self, ctrl: "DiscreteController | None", commanded: np.ndarray, a: int, b: int,
                  force_cap: float, stroke_abort: float | None) -> int:
        """Samples a .. b-1 in one tight loop: the runner's fast path, same samples as :meth:`step`.

        Returns the index after the last sample run; less than ``b`` when the
        deflection of that sample exceeded ``stroke_abort``.
        """
        r, exp = self.rig, self._exp
        self.diverged_at = None
        m, d = r.model, r.data
        qpos, ctrl_arr, sensordata, raw = d.qpos, d.ctrl, d.sensordata, self._raw
        road, ff, nsub = exp.road_m, exp.force_N, self.nsub
        iqs, iqu, iact = r._qs, r._qu, r._act
        noisy = self.sensors.active
        servo = r.servo
        road_slot = (r._road_act if servo else r._mocap)
        mocap = d.mocap_pos
        i_defl = r.sensor_slices[rig.SENSOR_DEFLECTION].start
        step = mujoco.mj_step
        for k in range(a, b):
            u = ff[k]
            if ctrl is not None:
                y = qpos[iqs] - qpos[iqu]
                if noisy:
                    y = float(self.sensors.measure(models.DEFLECTION, y, self._noise, k))
                u += ctrl.update(y)
            commanded[k] = u
            if not math.isfinite(u):
                self.diverged_at = k
                return k
            u = force_cap if u > force_cap else (-force_cap if u < -force_cap else u)
            if servo:
                ctrl_arr[road_slot] = road[k]
            else:
                mocap[road_slot, 2] = rig.Z_ROAD + road[k]
            ctrl_arr[iact] = u
            step(m, d, nsub)
            raw[k] = sensordata
            if stroke_abort is not None and abs(sensordata[i_defl]) > stroke_abort:
                return k + 1
        return b

    def block_signals(self, a: int, b: int) -> dict[str, np.ndarray]:
        """Named, sensor-modelled signals of samples a .. b-1 run by :meth:`run_block`."""
        sig = rig.signals_from_sensordata(self.rig, self._raw[a:b])
        if not self.rig.servo:
            sig[models.ROAD] = self._exp.road_m[a:b].copy()
        if self.sensors.active:
            sig = {k: np.asarray(self.sensors.measure(k, v, self._noise, slice(a, b))) for k, v in sig.items()}
        return sig

    def feedback(self) -> dict[str, float]:
        return self._feedback(self.rig.deflection())

    def step(self, road_m: float, force_N: float) -> dict[str, float]:
        r = self.rig
        r.set_road(road_m)
        r.set_force(force_N)
        mujoco.mj_step(r.model, r.data, nstep=self.nsub)
        out = rig.signals_from_sensordata(r, r.data.sensordata[None, :])
        if not r.servo:
            out[models.ROAD] = float(road_m)  # the mocap sensor reads exactly this; avoid the subtraction's rounding
        return self._measured(out)  # type: ignore[arg-type]

    def run_batch(self, experiments: Sequence[Experiment]) -> list[dict[str, np.ndarray]]:
        """All open-loop runs through ``mujoco.rollout`` (C loop, one thread per core)."""
        from mujoco import rollout

        _check_batch(experiments)
        nsub = self._substeps(experiments[0])
        r = self.rig
        m = r.model
        mujoco.mj_resetData(m, r.data)
        r.set_road(0.0)
        spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
        s0 = np.zeros(mujoco.mj_stateSize(m, spec))
        mujoco.mj_getState(m, r.data, s0, spec)
        cspec = mujoco.mjtState.mjSTATE_CTRL | (0 if r.servo else mujoco.mjtState.mjSTATE_MOCAP_POS)
        n_runs, n = len(experiments), experiments[0].n_samples
        control = np.zeros((n_runs, n * nsub, mujoco.mj_stateSize(m, cspec)))
        road = np.stack([e.road_m for e in experiments])
        force = np.stack([e.force_N for e in experiments])
        # The control vector is [ctrl (nu), mocap_pos (3 per mocap body)], held over each sample's substeps.
        control[:, :, r._act] = np.repeat(force, nsub, axis=1)
        if r.servo:
            control[:, :, r._road_act] = np.repeat(road, nsub, axis=1)
        else:
            control[:, :, m.nu + 3 * r._mocap + 2] = rig.Z_ROAD + np.repeat(road, nsub, axis=1)
        nthread = self.nthread or max(1, min(n_runs, _cpu_count()))
        datas = [mujoco.MjData(m) for _ in range(nthread)]
        _, sens = rollout.rollout(m, datas, np.tile(s0, (n_runs, 1)), control, control_spec=cspec)
        sens = sens[:, ::nsub]  # sensors at the first substep of each sample: t_k
        sig = rig.signals_from_sensordata(r, sens)
        out = []
        for i in range(n_runs):
            d = {k: v[i] for k, v in sig.items()}
            if not r.servo:
                d[models.ROAD] = road[i]
            out.append(self._measured_batch(d, experiments[i].seed))
        return out


def _cpu_count() -> int:
    import os
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def _check_batch(experiments: Sequence[Experiment]) -> None:
    if not experiments:
        raise ExperimentError("run_batch: no experiments given")
    e0 = experiments[0]
    for e in experiments:
        if e.controller is not None:
            raise ExperimentError(f"run_batch: experiment {e.name!r} has a controller; closed loops run sample by sample")
        if e.n_samples != e0.n_samples or e.sample_rate_Hz != e0.sample_rate_Hz:
            raise ExperimentError("run_batch: every experiment of a batch needs the same length and sample rate")


# --------------------------------------------------------------------------
# Running


def _finish(exp: Experiment, backend: Backend, sig: dict[str, np.ndarray], extra: dict[str, Any]) -> recording.Recording:
    keep = {k: np.asarray(v, dtype=float) for k, v in sig.items() if k in exp.record}
    meta = {"experiment": exp.describe(), "backend": backend.describe(), **extra}
    return recording.Recording(time_s=exp.time_s[: len(next(iter(keep.values())))], signals=keep, meta=meta)


def _limit_counts(exp: Experiment, sig: Mapping[str, np.ndarray], commanded: np.ndarray) -> dict[str, Any]:
    out: dict[str, Any] = {"force_peak_commanded_N": float(np.max(np.abs(commanded))) if commanded.size else 0.0}
    if models.DEFLECTION in sig:
        out["deflection_peak_m"] = float(np.max(np.abs(sig[models.DEFLECTION])))
    if exp.limits is not None:
        out["force_limit_exceedances"] = int(np.sum(np.abs(commanded) > exp.limits.force_N))
        if models.DEFLECTION in sig:
            out["stroke_limit_exceedances"] = int(np.sum(np.abs(sig[models.DEFLECTION]) > exp.limits.stroke_m))
    return out


def run(exp: Experiment, backend: Backend, writer: recording.Writer | None = None,
        progress: Callable[[int], None] | None = None, block: int = 1000,
        keep_partial: bool = False) -> recording.Recording:
    """Run one experiment sample by sample (the path a real-time rig takes).

    Samples are kept in memory and, if ``writer`` is given, streamed to it in
    blocks of ``block`` samples; an exception (or Ctrl-C) flushes what was
    measured and marks the recording aborted before re-raising.  A
    non-finite controller output (a diverging loop) stops the run like a
    limit violation; with ``keep_partial`` a :class:`LimitExceeded` returns
    the samples up to the stop (meta ``aborted`` gives the reason) instead of
    raising.  Backends with a ``run_block`` method (MuJoCo) run each block in
    one tight loop; the samples are the same as through ``step``.  A backend
    with an ``after_sample(k, measured)`` method has it called after sample k
    is stored (per-sample path); an exception from it stops the run with
    sample k kept.
    """
    n = exp.n_samples
    backend.reset(exp)
    ctrl = exp.controller
    if ctrl is not None:
        ctrl.reset()
    buf: dict[str, np.ndarray] = {}
    commanded = np.zeros(n)
    limit_force = exp.limits.force_N if exp.limits else math.inf
    stroke_abort = exp.limits.stroke_m if (exp.limits is not None and exp.limits.abort) else None
    fast = hasattr(backend, "run_block")
    # Optional backend hook, called with each stored sample (the hardware safety guard stops runs from it).
    after_sample = getattr(backend, "after_sample", None)
    written = have = 0   # samples streamed to the writer / measured so far
    status, reason = "complete", None

    def store(a: int, sig: Mapping[str, np.ndarray | float]) -> None:
        nonlocal buf
        if not buf:
            buf = {name: np.full(n, np.nan) for name in sig}
        for name, v in sig.items():
            buf[name][a:a + np.size(v)] = v

    def stroke_exceeded(k: int) -> None:
        raise LimitExceeded(f"sample {k}: |deflection| = {abs(buf[models.DEFLECTION][k]):.4g} m exceeds the "
                            f"stroke limit {exp.limits.stroke_m} m")  # type: ignore[union-attr]

    try:
        while have < n:
            b = min(n, have + block)
            if fast:
                done = backend.run_block(ctrl, commanded, have, b, limit_force, stroke_abort)  # type: ignore[attr-defined]
                if done > have:
                    store(have, backend.block_signals(have, done))  # type: ignore[attr-defined]
                start, have = have, done
                if getattr(backend, "diverged_at", None) is not None:
                    raise LimitExceeded(f"sample {done}: the force command is not finite (the loop diverged)")
                if done < b:
                    stroke_exceeded(done - 1)
            else:
                start = have
                for k in range(have, b):
                    u = exp.force_N[k]
                    if ctrl is not None:
                        u += ctrl.update(backend.feedback()[ctrl.input_name])
                    commanded[k] = u
                    if not math.isfinite(u):
                        raise LimitExceeded(f"sample {k}: the force command is not finite (the loop diverged)")
                    meas = backend.step(float(exp.road_m[k]), min(max(u, -limit_force), limit_force))
                    store(k, meas)
                    have = k + 1
                    if stroke_abort is not None and abs(meas.get(models.DEFLECTION, 0.0)) > stroke_abort:
                        stroke_exceeded(k)
                    if after_sample is not None:
                        after_sample(k, meas)  # may raise to stop the run; sample k is kept
            if writer is not None:
                writer.append(exp.time_s[written:have], {c: buf[c][written:have] for c in writer.columns})
                written = have
            if progress is not None:
                progress(have - start)
    except BaseException as exc:
        status, reason = "aborted", f"{type(exc).__name__}: {exc}"
        if not (keep_partial and isinstance(exc, LimitExceeded)):
            raise
    finally:
        if writer is not None:
            if have > written and buf:
                writer.append(exp.time_s[written:have], {c: buf[c][written:have] for c in writer.columns})
            writer.close(status, reason)
    if status == "aborted":
        buf = {k: v[:have] for k, v in buf.items()}
        rec = _finish(exp, backend, buf, _limit_counts(exp, buf, commanded[:have]))
        rec.meta["aborted"] = reason
        return rec
    return _finish(exp, backend, buf, _limit_counts(exp, buf, commanded))


def run_many(experiments: Sequence[Experiment], backend: Backend, progress: bool = False) -> list[recording.Recording]:
    """Run several experiments; open-loop batches take the backend's batch path when it has one."""
    bar = _progress_bar(sum(e.n_samples for e in experiments), progress, f"{len(experiments)} runs on {backend.name}")
    try:
        batchable = hasattr(backend, "run_batch") and all(e.controller is None for e in experiments) and \
            len({(e.n_samples, e.sample_rate_Hz) for e in experiments}) == 1
        if batchable:
            sigs = backend.run_batch(experiments)  # type: ignore[attr-defined]
            out = [_finish(e, backend, s, _limit_counts(e, s, e.force_N)) for e, s in zip(experiments, sigs)]
            bar.update(sum(e.n_samples for e in experiments))
            return out
        return [run(e, backend, progress=bar.update) for e in experiments]
    finally:
        bar.close()


class _NoBar:
    def update(self, n: int) -> None:
        pass

    def close(self) -> None:
        pass


def _progress_bar(total: int, enabled: bool, desc: str):
    if not enabled:
        return _NoBar()
    from tqdm import tqdm
    return tqdm(total=total, desc=desc, unit="sample", unit_scale=True, mininterval=0.5)
