"""Backends: what runs an :class:`~qcar.sim.experiment.Experiment`, with their capabilities declared by type.

Every backend subclasses :class:`Backend`, the sample-by-sample interface a
real-time rig can implement (the hardware adapter streams one command packet
per sample and receives one measurement packet back):

``reset(experiment)``
    bring the plant to rest at t = 0;
``feedback()``
    the position-level measurements at the current sample t_k, available before
    the command is chosen (no direct feed-through from the command);
``step(road_m, force_N)``
    hold the commands over [t_k, t_{k+1}) and return every measured signal of
    sample k;
``after_sample(k, measured)``
    called by the runner once sample k is stored (does nothing unless overridden);
``describe()``
    what the backend is, for the recording.

Faster paths are capabilities a backend declares by subclassing, never
discovered from its attributes: a :class:`BlockBackend` runs a block of
samples (controller included) in one tight loop, a :class:`BatchBackend` runs
several open-loop experiments at once.  The runner
(:mod:`qcar.sim.runner`) takes them only from a backend that is an instance
of these classes, so a wrapper that subclasses :class:`Backend` alone (the
hardware safety guard) always goes sample by sample through its own
``step``, whatever the backend it wraps can do.

Timing convention, the same on every simulated backend: sample k holds the
positions at t_k and the body acceleration just after command k takes effect
(y_k = C x_k + D u_k, the accelerometer's direct force term included).  A
real rig samples its accelerometer before it applies command k; the hardware
protocol documents that one-sample offset of the direct term.

Backends here: :class:`LinearBackend` (exact zero-order-hold discretisation of
a state-space model; a block and batch backend) and :class:`MujocoBackend` (the MJCF
rig; a block and batch backend, the batch path in C through
``mujoco.rollout`` on all cores).

Examples
--------
>>> from qcar.sim import backends, experiment, runner, signals
>>> from qcar.science import models
>>> p = models.QuarterCarParams.tuned()
>>> t = signals.time_vector(2.0, 1000.0)
>>> exp = experiment.Experiment("demo", 1000.0, road_m=signals.sine(t, 0.01, 5.0))
>>> lin = backends.LinearBackend.from_params(p, force_limit_N=137.0)
>>> isinstance(lin, backends.BatchBackend), isinstance(lin, backends.BlockBackend)
(True, True)
>>> rec = runner.run(exp, lin)
>>> len(rec), sorted(rec.signals)[:2]
(2000, ['actuator_force_N', 'body_acceleration_m_s2'])
"""

from __future__ import annotations

import abc
import math
from typing import Any, NamedTuple, Sequence

import control as ct
import mujoco
import numpy as np

from qcar.science import models

from qcar.sim import parallel, rig
from qcar.sim.controller import DiscreteController
from qcar.sim.experiment import Experiment, ExperimentError
from qcar.sim.sensors import SensorModel, SimulatedSensors

__all__ = ["Backend", "BlockBackend", "BatchBackend", "BlockResult", "LinearBackend", "MujocoBackend",
           "check_batch"]


class Backend(abc.ABC):
    """The sample-by-sample interface every backend implements (see the module docstring).

    Subclass it to make a backend; the abstract methods must be overridden.

    Attributes
    ----------
    name : str
        Short name of the backend (recorded in the metadata).
    """

    name: str = "backend"

    @abc.abstractmethod
    def reset(self, experiment: Experiment) -> None:
        """Bring the plant to rest at t = 0 for ``experiment``.

        Parameters
        ----------
        experiment : Experiment
            The run about to start.
        """

    @abc.abstractmethod
    def feedback(self) -> dict[str, float]:
        """The position-level measurements at the current sample t_k, before its command is chosen.

        Returns
        -------
        dict of str to float
            At least the controller's input signal (the deflection).
        """

    @abc.abstractmethod
    def step(self, road_m: float, force_N: float) -> dict[str, float]:
        """Hold the commands over [t_k, t_{k+1}) and return sample k.

        Parameters
        ----------
        road_m : float
            Road displacement command x_r [m].
        force_N : float
            Upper-motor force command [N] (already clamped to the experiment's limit).

        Returns
        -------
        dict of str to float
            Every signal the backend measures at sample k.
        """

    def after_sample(self, k: int, measured: dict[str, float]) -> None:
        """Called by the runner once sample k is stored; does nothing unless a backend overrides it.

        An exception raised here stops the run with sample k kept (the
        hardware safety guard checks the measured stroke this way).

        Parameters
        ----------
        k : int
            Index of the sample just stored.
        measured : dict of str to float
            What :meth:`step` returned for it.
        """

    @abc.abstractmethod
    def describe(self) -> dict[str, Any]:
        """What the backend is, JSON-ready, for the recording's metadata.

        Returns
        -------
        dict
            At least ``{"backend": name}``.
        """


class BlockResult(NamedTuple):
    """How a :meth:`BlockBackend.run_block` call ended.

    Attributes
    ----------
    end : int
        Index after the last sample run (and measured).
    diverged : bool
        The command of sample ``end`` was not finite; that sample was not run.
    stroke_exceeded : bool
        The deflection of sample ``end - 1`` exceeded the abort limit.
    """

    end: int
    diverged: bool = False
    stroke_exceeded: bool = False


class BlockBackend(Backend):
    """A backend that can also run a block of samples, controller included, in one tight loop.

    The samples must be the ones :meth:`~Backend.feedback` and
    :meth:`~Backend.step` give sample by sample; :meth:`~Backend.after_sample`
    is not called on this path.
    """

    @abc.abstractmethod
    def run_block(self, ctrl: DiscreteController | None, commanded: np.ndarray, a: int, b: int,
                  force_cap: float, stroke_abort: float | None) -> BlockResult:
        """Run samples a .. b-1 of the experiment given to :meth:`~Backend.reset`.

        Parameters
        ----------
        ctrl : DiscreteController or None
            The experiment's controller (already reset), or None for open loop.
        commanded : array
            The run's commanded force per sample [N], filled in for a .. b-1 (before clamping).
        a, b : int
            First sample and the sample after the last.
        force_cap : float
            Force clamp [N] (the experiment's limit; infinite if none).
        stroke_abort : float or None
            Stop after the first sample whose |deflection| exceeds this [m].

        Returns
        -------
        BlockResult
            Where the block ended and why.
        """

    @abc.abstractmethod
    def block_signals(self, a: int, b: int) -> dict[str, np.ndarray]:
        """Named, sensor-modelled signals of samples a .. b-1 run by :meth:`run_block`.

        Parameters
        ----------
        a, b : int
            First sample and the sample after the last.

        Returns
        -------
        dict of str to array
            One array of b - a samples per signal.
        """


class BatchBackend(Backend):
    """A backend that can also run several open-loop experiments of equal length and rate at once.

    The runner (:func:`qcar.sim.runner.run_many`) hands a long batch over in
    chunks of :meth:`chunk_runs` runs, so progress and recordings come chunk by chunk.
    """

    def chunk_runs(self, n_runs: int) -> int:
        """Runs per chunk for a batch of ``n_runs``: about twenty chunks, at least 8 runs each.

        Parameters
        ----------
        n_runs : int
            Runs in the batch.

        Returns
        -------
        int
            Runs per chunk (at least 1).
        """
        return max(1, min(n_runs, max(8, -(-n_runs // 20))))

    @abc.abstractmethod
    def run_batch(self, experiments: Sequence[Experiment]) -> list[dict[str, np.ndarray]]:
        """Run every experiment; the samples must equal those of a sample-by-sample run.

        Parameters
        ----------
        experiments : sequence of Experiment
            Open-loop experiments of equal length and sample rate (see :func:`check_batch`).

        Returns
        -------
        list of dict of str to array
            The measured signals of each run, in order.
        """


def check_batch(experiments: Sequence[Experiment]) -> None:
    """Refuse a batch that the batch paths cannot run.

    Parameters
    ----------
    experiments : sequence of Experiment
        The batch.

    Raises
    ------
    ExperimentError
        If it is empty, has a closed loop, or mixes lengths or sample rates.
    """
    if not experiments:
        raise ExperimentError("run_batch: no experiments given")
    e0 = experiments[0]
    for e in experiments:
        if e.controller is not None:
            raise ExperimentError(f"run_batch: experiment {e.name!r} has a controller; closed loops run sample by sample")
        if e.n_samples != e0.n_samples or e.sample_rate_Hz != e0.sample_rate_Hz:
            raise ExperimentError("run_batch: every experiment of a batch needs the same length and sample rate")


def _sensors_description(sensors: SensorModel) -> dict[str, Any]:
    return {"noise_std": dict(sensors.noise_std), "quantum": dict(sensors.quantum)}


class LinearBackend(SimulatedSensors, BlockBackend, BatchBackend):
    """A linear state-space model, discretised exactly (zero-order hold on the inputs).

    ``sys`` maps [x_r, F] to outputs that include
    :data:`~qcar.sim.experiment.FEEDBACK_SIGNALS`; the applied force is
    clamped to ``force_limit_N``.  Outputs the model does not have are absent
    from its recordings (the N4S4 model has no x_s).

    Its block path (:meth:`run_block`) does the arithmetic of
    :meth:`feedback` and :meth:`step` in the same order, so a closed loop run
    in blocks is bit-identical to one run sample by sample.

    Parameters
    ----------
    sys : control.StateSpace
        Inputs [ROAD, FORCE]; outputs named after :mod:`qcar.science.models` signals.
    force_limit_N : float
        Actuator force clamp [N] (``math.inf`` for none).
    sensors : SensorModel, optional
        Sensor noise and quantisation (exact sensors if omitted).
    label : str, optional
        Name of the model in the metadata (``sys.name`` if omitted).

    Raises
    ------
    ExperimentError
        If the inputs are not [ROAD, FORCE], there is no deflection output, or
        the deflection has a direct feed-through.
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
        """The physical model (eq. 4.24) of parameters ``p``, with every position output.

        Parameters
        ----------
        p : QuarterCarParams
            Physical parameters.
        force_limit_N : float
            Actuator force clamp [N].
        **kw
            Further constructor arguments (``sensors``, ``label``).

        Returns
        -------
        LinearBackend
            The backend.
        """
        outs = [models.ACCELERATION, models.DEFLECTION, models.BODY_DISPLACEMENT, models.UNSPRUNG_DISPLACEMENT]
        return cls(models.physical_model(p, outputs=outs, name="physical_model"), force_limit_N, **kw)

    def _discretise(self, dt: float) -> None:
        if self._dt == dt:
            return
        self.Ad, self.Bd = models.zoh(self.sys, dt)
        self.C, self.D = np.asarray(self.sys.C), np.asarray(self.sys.D)
        self._dt = dt

    def describe(self) -> dict[str, Any]:
        """The model, its clamp, discretisation and sensors.

        Returns
        -------
        dict
            JSON-ready description.
        """
        return {"backend": self.name, "model": self.label, "force_limit_N": self.force_limit_N,
                "discretisation": "exact zero-order hold (matrix exponential)",
                "A": self.sys.A, "B": self.sys.B, "C": self.sys.C, "D": self.sys.D,
                "sensors": _sensors_description(self.sensors)}

    def reset(self, experiment: Experiment) -> None:
        """Zero state, discretised at the experiment's sample period, noise drawn.

        Parameters
        ----------
        experiment : Experiment
            The run about to start.
        """
        self._discretise(experiment.dt_s)
        self.x = np.zeros(self.sys.nstates)
        self.start_sensors(experiment)
        self._exp = experiment
        # What run_block measures, before the sensor model (block_signals applies it).
        self._y = np.empty((experiment.n_samples, len(self.outputs)))
        self._f = np.empty(experiment.n_samples)

    def run_block(self, ctrl: DiscreteController | None, commanded: np.ndarray, a: int, b: int,
                  force_cap: float, stroke_abort: float | None) -> BlockResult:
        """Samples a .. b-1 in one tight loop: the runner's fast path, bit-identical to :meth:`feedback` and :meth:`step`.

        Per sample it makes the same matrix products in the same order as the
        sample-by-sample path (the feedback row ``C[i_y] @ x``, the
        controller's update, ``C @ x + D @ u``, ``Ad @ x + Bd @ u``), clamps
        the command first to ``force_cap`` and then to ``force_limit_N`` as
        the runner and :meth:`step` do, and reads the run's noise at the same
        indices; only the bookkeeping (dicts, per-sample sensor calls on the
        recorded signals) is left out.

        Parameters
        ----------
        ctrl : DiscreteController or None
            The experiment's controller (already reset), or None.
        commanded : array
            Filled with the commanded force of samples a .. b-1 [N].
        a, b : int
            First sample and the sample after the last.
        force_cap : float
            Force clamp [N] (the experiment's limit; infinite if none).
        stroke_abort : float or None
            Stop after the first sample whose reported |deflection| exceeds this [m].

        Returns
        -------
        BlockResult
            Where the block ended and why.

        Raises
        ------
        KeyError
            If the controller reads a signal other than the deflection (as :meth:`feedback` would).
        """
        if ctrl is not None and ctrl.input_name != models.DEFLECTION:
            raise KeyError(ctrl.input_name)
        exp = self._exp
        # Python floats of the same doubles: float arithmetic and comparisons give the same values.
        road, ff = exp.road_m[a:b].tolist(), exp.force_N[a:b].tolist()
        C, D, Ad, Bd = self.C, self.D, self.Ad, self.Bd
        iy = self._iy
        c_fb = C[iy]
        lim, cap = self.force_limit_N, force_cap
        sensors = self.sensors
        noisy = sensors.active
        noise = self._noise
        Y, F = self._y, self._f
        x = self.x
        uk = np.empty(2)      # [road, applied force] of the sample, read by its two products only
        defl = models.DEFLECTION
        result = BlockResult(b)
        for k in range(a, b):
            u = ff[k - a]
            if ctrl is not None:
                y = float(c_fb @ x)
                if noisy:
                    y = float(sensors.measure(defl, y, noise, k))
                u += ctrl.update(y)
            commanded[k] = u
            if not math.isfinite(u):
                result = BlockResult(k, diverged=True)
                break
            # min(max(u, -cap), cap) of the runner, then of step(), written out (max(a, b) is a unless b > a)
            u = -cap if -cap > u else u
            u = cap if cap < u else u
            f = -lim if -lim > u else u
            f = lim if lim < f else f
            uk[0] = road[k - a]
            uk[1] = f
            Y[k] = C @ x + D @ uk
            x = Ad @ x + Bd @ uk
            F[k] = f
            if stroke_abort is not None:
                d = float(Y[k, iy])
                if noisy:
                    d = float(sensors.measure(defl, d, noise, k))
                if abs(d) > stroke_abort:
                    result = BlockResult(k + 1, stroke_exceeded=True)
                    break
        self.x = x
        self._k = result.end     # the sensors' sample counter, as step() leaves it
        return result

    def block_signals(self, a: int, b: int) -> dict[str, np.ndarray]:
        """Road, applied force and every model output of samples a .. b-1 run by :meth:`run_block`, as reported.

        The sensor model acts element by element, so applying it to the
        block's arrays gives the values :meth:`step` reports sample by sample.

        Parameters
        ----------
        a, b : int
            First sample and the sample after the last.

        Returns
        -------
        dict of str to array
            One array of b - a samples per signal, in the order of :meth:`step`'s keys.
        """
        sig = {models.ROAD: np.array(self._exp.road_m[a:b], dtype=float), models.FORCE: self._f[a:b].copy()}
        sig.update({name: self._y[a:b, j].copy() for j, name in enumerate(self.outputs)})
        if self.sensors.active:
            sig = {k: np.asarray(self.sensors.measure(k, v, self._noise, slice(a, b)), dtype=float)
                   for k, v in sig.items()}
        return sig

    def feedback(self) -> dict[str, float]:
        """The deflection at t_k as the sensor reports it.

        Returns
        -------
        dict of str to float
            ``{DEFLECTION: value}``.
        """
        return self.sensed_feedback(float(self.C[self._iy] @ self.x))

    def step(self, road_m: float, force_N: float) -> dict[str, float]:
        """One sample of the discretised model.

        Parameters
        ----------
        road_m : float
            Road displacement [m].
        force_N : float
            Force command [N], clamped to ``force_limit_N``.

        Returns
        -------
        dict of str to float
            Road, applied force and every model output at sample k, as reported.
        """
        f = min(max(force_N, -self.force_limit_N), self.force_limit_N)
        u = np.array([road_m, f])
        y = self.C @ self.x + self.D @ u
        self.x = self.Ad @ self.x + self.Bd @ u
        out = {models.ROAD: float(road_m), models.FORCE: f}
        out.update({name: float(v) for name, v in zip(self.outputs, y)})
        return self.sensed(out)

    def run_batch(self, experiments: Sequence[Experiment]) -> list[dict[str, np.ndarray]]:
        """All open-loop runs at once (vectorised over runs); same samples as :meth:`step`.

        Parameters
        ----------
        experiments : sequence of Experiment
            Open-loop experiments of equal length and sample rate.

        Returns
        -------
        list of dict of str to array
            The reported signals of each run.
        """
        check_batch(experiments)
        exp0 = experiments[0]
        self._discretise(exp0.dt_s)
        road = np.stack([e.road_m for e in experiments])        # (runs, n)
        force = np.clip(np.stack([e.force_N for e in experiments]), -self.force_limit_N, self.force_limit_N)
        U = np.stack([road, force], axis=-1)                      # (runs, n, 2)
        n_runs, n = road.shape
        AdT, BdT = self.Ad.T, self.Bd.T
        # x_{k+1} = x_k Ad' + u_k Bd' with (runs × 2) @ (2 × states) input products: they do not depend on
        # the state, so they are made up front by one stacked matmul, which makes the same 2-d product
        # for each sample as the loop would (same shapes, so the same kernel and the same bits).
        UB = np.ascontiguousarray(U.transpose(1, 0, 2)) @ BdT    # (n, runs, states)
        X = np.zeros((n_runs, n, self.sys.nstates))
        x = np.zeros((n_runs, self.sys.nstates))
        for k in range(1, n):
            x = x @ AdT + UB[k - 1]
            X[:, k] = x
        Y = X @ self.C.T + U @ self.D.T
        out = []
        for i, e in enumerate(experiments):
            sig = {models.ROAD: road[i], models.FORCE: force[i]}
            sig.update({name: Y[i, :, j] for j, name in enumerate(self.outputs)})
            out.append(self.sensed_batch(sig, e.seed))
        return out


class MujocoBackend(SimulatedSensors, BlockBackend, BatchBackend):
    """The MJCF rig of :mod:`qcar.sim.rig`, one physics step (or several) per sample.

    Parameters
    ----------
    cfg : RigConfig
        The rig to compile.
    sensors : SensorModel, optional
        Sensor noise and quantisation (exact sensors if omitted).
    nthread : int, optional
        Threads of the batch path (one per core, up to the number of runs, if omitted).
    """

    name = "mujoco"

    def __init__(self, cfg: rig.RigConfig, sensors: SensorModel | None = None, nthread: int | None = None) -> None:
        self.cfg = cfg
        self.rig = rig.Rig(cfg)
        self.sensors = sensors or SensorModel()
        self.nthread = nthread
        self._datas: list[mujoco.MjData] = []

    def chunk_runs(self, n_runs: int) -> int:
        """Runs per chunk: whole rounds of the batch threads, about twenty chunks in all.

        Parameters
        ----------
        n_runs : int
            Runs in the batch.

        Returns
        -------
        int
            Runs per chunk, a multiple of the thread count (or all runs).
        """
        threads = self.nthread or max(1, parallel.cores())
        per = max(threads, -(-n_runs // 20))
        return max(1, min(n_runs, -(-per // threads) * threads))

    def describe(self) -> dict[str, Any]:
        """The rig configuration, MuJoCo version and sensors.

        Returns
        -------
        dict
            JSON-ready description.
        """
        return {"backend": self.name, "rig": self.cfg.describe(), "mujoco": mujoco.__version__,
                "sensors": _sensors_description(self.sensors)}

    def _substeps(self, experiment: Experiment) -> int:
        ratio = experiment.dt_s / self.cfg.timestep_s
        n = int(round(ratio))
        if n < 1 or abs(ratio - n) > 1e-9 * ratio:
            raise ExperimentError(f"MujocoBackend: the sample period {experiment.dt_s} s is not a multiple of the "
                                  f"physics time step {self.cfg.timestep_s} s")
        return n

    def reset(self, experiment: Experiment) -> None:
        """The rig at rest (qpos = 0 is the static equilibrium), road at 0, noise drawn.

        Parameters
        ----------
        experiment : Experiment
            The run about to start; its sample period must be a multiple of the physics step.
        """
        self.nsub = self._substeps(experiment)
        mujoco.mj_resetData(self.rig.model, self.rig.data)
        self.rig.set_road(0.0)
        self.start_sensors(experiment)
        self._exp = experiment
        self._raw = np.empty((experiment.n_samples, self.rig.model.nsensordata))

    def run_block(self, ctrl: DiscreteController | None, commanded: np.ndarray, a: int, b: int,
                  force_cap: float, stroke_abort: float | None) -> BlockResult:
        """Samples a .. b-1 in one tight loop: the runner's fast path, same samples as :meth:`step`.

        Parameters
        ----------
        ctrl : DiscreteController or None
            The experiment's controller (already reset), or None.
        commanded : array
            Filled with the commanded force of samples a .. b-1 [N].
        a, b : int
            First sample and the sample after the last.
        force_cap : float
            Force clamp [N].
        stroke_abort : float or None
            Stop after the first sample whose |deflection| exceeds this [m].

        Returns
        -------
        BlockResult
            Where the block ended and why.
        """
        r, exp = self.rig, self._exp
        m, d = r.model, r.data
        qpos, ctrl_arr, sensordata, raw = d.qpos, d.ctrl, d.sensordata, self._raw
        road, ff, nsub = exp.road_m, exp.force_N, self.nsub
        ix = r.index
        iqs, iqu, iact = ix.qpos_sprung, ix.qpos_unsprung, ix.actuator_upper
        noisy = self.sensors.active
        noise = self.sensor_noise()
        servo = r.servo
        road_slot = ix.actuator_road if servo else ix.mocap_road
        mocap = d.mocap_pos
        i_defl = ix.sensors[rig.SENSOR_DEFLECTION].start
        step = mujoco.mj_step
        for k in range(a, b):
            u = ff[k]
            if ctrl is not None:
                y = qpos[iqs] - qpos[iqu]
                if noisy:
                    y = float(self.sensors.measure(models.DEFLECTION, y, noise, k))
                u += ctrl.update(y)
            commanded[k] = u
            if not math.isfinite(u):
                return BlockResult(k, diverged=True)
            u = force_cap if u > force_cap else (-force_cap if u < -force_cap else u)
            if servo:
                ctrl_arr[road_slot] = road[k]
            else:
                mocap[road_slot, 2] = rig.Z_ROAD + road[k]
            ctrl_arr[iact] = u
            step(m, d, nsub)
            raw[k] = sensordata
            if stroke_abort is not None and abs(sensordata[i_defl]) > stroke_abort:
                return BlockResult(k + 1, stroke_exceeded=True)
        return BlockResult(b)

    def block_signals(self, a: int, b: int) -> dict[str, np.ndarray]:
        """Named, sensor-modelled signals of samples a .. b-1 run by :meth:`run_block`.

        Parameters
        ----------
        a, b : int
            First sample and the sample after the last.

        Returns
        -------
        dict of str to array
            One array of b - a samples per signal.
        """
        sig = rig.signals_from_sensordata(self.rig, self._raw[a:b])
        if not self.rig.servo:
            sig[models.ROAD] = self._exp.road_m[a:b].copy()
        if self.sensors.active:
            noise = self.sensor_noise()
            sig = {k: np.asarray(self.sensors.measure(k, v, noise, slice(a, b))) for k, v in sig.items()}
        return sig

    def feedback(self) -> dict[str, float]:
        """The encoder's deflection at t_k as the sensor reports it.

        Returns
        -------
        dict of str to float
            ``{DEFLECTION: value}``.
        """
        return self.sensed_feedback(self.rig.deflection())

    def step(self, road_m: float, force_N: float) -> dict[str, float]:
        """One sample: the commands held over the sample's physics steps.

        Parameters
        ----------
        road_m : float
            Road displacement [m] (mocap position or servo command).
        force_N : float
            Force command [N] (clamped by the actuator's ctrlrange).

        Returns
        -------
        dict of str to float
            Every sensor's signal at sample k, as reported.
        """
        r = self.rig
        r.set_road(road_m)
        r.set_force(force_N)
        mujoco.mj_step(r.model, r.data, nstep=self.nsub)
        out = rig.signals_from_sensordata(r, r.data.sensordata[None, :])
        if not r.servo:
            out[models.ROAD] = float(road_m)  # the mocap sensor reads exactly this; avoid the subtraction's rounding
        return self.sensed(out)  # type: ignore[arg-type]

    def run_batch(self, experiments: Sequence[Experiment]) -> list[dict[str, np.ndarray]]:
        """All open-loop runs through ``mujoco.rollout`` (C loop, one thread per core).

        Parameters
        ----------
        experiments : sequence of Experiment
            Open-loop experiments of equal length and sample rate.

        Returns
        -------
        list of dict of str to array
            The reported signals of each run.
        """
        from mujoco import rollout

        check_batch(experiments)
        nsub = self._substeps(experiments[0])
        r = self.rig
        m, ix = r.model, r.index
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
        control[:, :, ix.actuator_upper] = np.repeat(force, nsub, axis=1)
        if r.servo:
            control[:, :, ix.actuator_road] = np.repeat(road, nsub, axis=1)
        else:
            control[:, :, m.nu + 3 * ix.mocap_road + 2] = rig.Z_ROAD + np.repeat(road, nsub, axis=1)
        nthread = self.nthread or max(1, min(n_runs, parallel.cores()))
        if len(self._datas) != nthread:   # kept across the chunks of a long batch
            self._datas = [mujoco.MjData(m) for _ in range(nthread)]
        datas = self._datas
        _, sens = rollout.rollout(m, datas, np.tile(s0, (n_runs, 1)), control, control_spec=cspec)
        sens = sens[:, ::nsub]  # sensors at the first substep of each sample: t_k
        sig = rig.signals_from_sensordata(r, sens)
        out = []
        for i in range(n_runs):
            d = {k: v[i] for k, v in sig.items()}
            if not r.servo:
                d[models.ROAD] = road[i]
            out.append(self.sensed_batch(d, experiments[i].seed))
        return out
