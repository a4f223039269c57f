"""Monte Carlo study of the §5.2 closed-loop road tests over drawn plant parameters, chunked and resumable.

A study runs one controller, in closed loop u = K y on the suspension
deflection, on every draw of the physical parameters (an ``(n, 5)`` array in
:data:`qcar.science.uncertain.PARAMETERS` order) and every road of a road set
(the two §5.2 profiles and an ISO 8608 road, :func:`road_set`), and keeps per
draw and road: the discrete loop's spectral radius (stable when below 1), peak
and RMS suspension deflection, body acceleration, its ISO 2631-1 W_k
weighted RMS (:func:`qcar.science.iso2631.weighted_rms`'s filter) and the
actuator force, set against a force limit (the XTB38's continuous force).

Two paths:

``linear``
    The physical model (eq. 4.24) of each draw, discretised exactly (zero-order
    hold), with the controller discretised as the runner does (Tustin,
    :meth:`~qcar.sim.controller.DiscreteController.from_continuous`); the
    draws × roads closed loops advance together, one sample at a time, with
    row-wise arithmetic (a row's result does not depend on the other rows, so
    not on how draws are chunked).  The force is not saturated unless a limit
    is given, so the force figures are what the controller demands.
``mujoco``
    The MJCF rig of each draw's parameters (saturation and stroke stops on),
    one :func:`qcar.sim.runner.run` per draw and road: the rig's closed loop
    steps MuJoCo once a sample from Python, so batching draws in one process
    gains nothing (MuJoCo's step dominates); the scale-out is over processes.

Randomness: the sensors (noise, quantisation, :class:`~qcar.sim.sensors.SensorModel`)
of draw i on road j are seeded by :func:`draw_seed` from the study seed and
(i, j) alone, so a draw's result does not depend on the chunking, the number
of workers or the order in which chunks finish.  The metrics are of the
signals as the sensors report them (what the rig would record).

:func:`run_study` splits the draws into chunks, runs the missing ones on
Dask distributed (a ``LocalCluster`` by default, or an existing scheduler)
and writes each chunk to ``chunk_<k>.npz`` as it finishes, next to a
``manifest.json`` that fixes what the study is; a rerun on the same folder
skips the chunks already there (an interrupted study resumes).  The chunk
files are written deterministically (fixed zip timestamps), so the same study
gives byte-identical files on any number of workers.

Examples
--------
>>> import numpy as np, control as ct
>>> from qcar.science import models
>>> from qcar.sim import study
>>> p = models.QuarterCarParams.tuned()
>>> draws = np.array([[p.m_s, p.m_u, p.k_s, p.k_t, p.c]])
>>> K = ct.ss([], [], [], [[-50.0]], inputs=[models.DEFLECTION], outputs=[models.FORCE])
>>> t = np.arange(500) / 1000.0
>>> spec = study.StudySpec(K, (("sine", 0.01 * np.sin(10 * t)),), 1000.0, study_seed=1)
>>> r = study.linear_chunk(spec, draws, 0)
>>> bool(r["stable"][0]), r["deflection_peak_m"].shape
(True, (1, 1))
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import math
import os
import time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping, Sequence

import control as ct
import numpy as np
from scipy import signal

from qcar.science import iso2631, models, uncertain

from qcar.sim import backends, catalog, recording, rig, runner, signals
from qcar.sim.controller import DiscreteController
from qcar.sim.sensors import SensorModel

__all__ = ["PATHS", "METRICS", "StudyError", "StudySpec", "road_set", "draw_seed", "params_of", "closed_loop_radius",
           "linear_chunk", "mujoco_chunk", "run_chunk", "chunk_bounds", "write_npz", "read_chunks", "cluster", "run_study",
           "summary", "worst_draws", "WorstCase", "worst_case", "record_draw"]

PATHS = ("linear", "mujoco")
# Per draw and road, in SI units; the force is the applied one (the demand when unsaturated).
METRICS = ("deflection_peak_m", "deflection_rms_m", "acceleration_peak_m_s2", "acceleration_rms_m_s2",
           "iso2631_weighted_rms_m_s2", "force_peak_N", "force_rms_N")
_BLOCK = 1000          # samples a block of the linear path keeps in memory before reducing it
_FIXED_ZIP_TIME = (1980, 1, 1, 0, 0, 0)     # the earliest a zip can carry: no wall clock in the files
MANIFEST = "manifest.json"


class StudyError(ValueError):
    """A study's inputs or folder are not what is expected."""


@dataclass(frozen=True)
class StudySpec:
    """What one study runs, apart from the parameter draws.

    Parameters
    ----------
    controller : control.StateSpace
        Continuous SISO controller, suspension deflection [m] in, force [N] out (u = +K y).
    roads : sequence of (str, numpy.ndarray)
        Named road displacement records [m], all of the same length.
    sample_rate_Hz : float
        Sample rate of the roads and the loop [Hz].
    path : str
        ``"linear"`` or ``"mujoco"``.
    study_seed : int
        Seed from which every draw's sensor seed is derived (:func:`draw_seed`).
    sensors : SensorModel
        Sensor noise and quantisation (exact if empty).
    force_limit_N : float
        Force the linear path saturates at (``inf``: none, the demand is reported).
    rig_section : dict, optional
        The ``rig`` section of params.yaml (``mujoco`` path only).

    Raises
    ------
    StudyError
        If the path is unknown, a road is not a finite 1-D record, the roads differ
        in length, the sample rate is not a positive number, the controller is not
        a continuous SISO system, or the mujoco path lacks ``rig_section``.
    """

    controller: ct.StateSpace
    roads: tuple[tuple[str, np.ndarray], ...]
    sample_rate_Hz: float
    path: str = "linear"
    study_seed: int = 0
    sensors: SensorModel = field(default_factory=SensorModel)
    force_limit_N: float = math.inf
    rig_section: Mapping[str, Any] | None = None

    def __post_init__(self) -> None:
        if self.path not in PATHS:
            raise StudyError(f"StudySpec.path must be one of {PATHS}, got {self.path!r}")
        if not self.roads:
            raise StudyError("StudySpec.roads: expected at least one (name, record) pair")
        n = None
        for name, r in self.roads:
            r = np.asarray(r)
            if r.ndim != 1 or r.size < 2 or not np.all(np.isfinite(r)):
                raise StudyError(f"StudySpec.roads[{name!r}]: expected a finite 1-D record of >= 2 samples")
            if n is not None and r.size != n:
                raise StudyError(f"StudySpec.roads[{name!r}]: {r.size} samples, the first road has {n}")
            n = r.size
        if not (isinstance(self.sample_rate_Hz, (int, float)) and self.sample_rate_Hz > 0):
            raise StudyError(f"StudySpec.sample_rate_Hz must be a number > 0, got {self.sample_rate_Hz!r}")
        K = self.controller
        if not isinstance(K, ct.StateSpace) or K.dt not in (0, None) or K.ninputs != 1 or K.noutputs != 1:
            raise StudyError("StudySpec.controller: expected a continuous-time SISO control.StateSpace")
        if self.path == "mujoco" and self.rig_section is None:
            raise StudyError("StudySpec.rig_section: the mujoco path needs the rig section of params.yaml")

    @property
    def n_samples(self) -> int:
        """Samples per road."""
        return int(np.asarray(self.roads[0][1]).size)

    def fingerprint(self) -> str:
        """SHA-256 of everything that determines the results (not the draws), the code and its packages included.

        Returns
        -------
        str
            Hex digest.
        """
        h = hashlib.sha256()
        K = self.controller
        for M in (K.A, K.B, K.C, K.D):
            h.update(np.ascontiguousarray(np.asarray(M, dtype=float)).tobytes())
        for name, r in self.roads:
            h.update(name.encode())
            h.update(np.ascontiguousarray(np.asarray(r, dtype=float)).tobytes())
        h.update(json.dumps({"fs": float(self.sample_rate_Hz), "path": self.path, "seed": int(self.study_seed),
                             "noise": dict(self.sensors.noise_std), "quantum": dict(self.sensors.quantum),
                             "limit": repr(float(self.force_limit_N)), "rig": self.rig_section},
                            sort_keys=True, default=str).encode())
        h.update(_code_sha256().encode())
        return h.hexdigest()


def road_set(section: Mapping[str, Any], duration_s: float | None = None) -> tuple[tuple[str, np.ndarray], ...]:
    """The two §5.2 road profiles and the ISO 8608 road of the ``road_test`` settings.

    Parameters
    ----------
    section : mapping
        The ``road_test`` section of params.yaml (its ``iso_8608`` entry for the third road).
    duration_s : float, optional
        Keep only the first ``duration_s`` seconds of each road (all of it if None).

    Returns
    -------
    tuple of (str, numpy.ndarray)
        ``("road_1", ...)``, ``("road_2", ...)``, ``("iso_8608_<class>", ...)``, displacement [m].

    Raises
    ------
    StudyError
        If ``duration_s`` is not a positive number of at most the roads' duration.
    """
    fs = float(section["sample_rate_Hz"])
    out = [(f"road_{i + 1}", r) for i, (r, _) in enumerate(catalog.road_profiles_from(section))]
    iso = section["iso_8608"]
    t = np.arange(out[0][1].size) / fs
    x, _ = signals.iso_8608(t, road_class=iso["road_class"], speed_m_s=iso["speed_m_s"], seed=iso["seed"],
                            n_waves=iso["n_waves"])
    out.append((f"iso_8608_{iso['road_class']}", x))
    if duration_s is not None:
        n = int(round(float(duration_s) * fs))
        if not 2 <= n <= t.size:
            raise StudyError(f"duration_s must be between {2 / fs:g} and {t.size / fs:g} s, got {duration_s!r}")
        out = [(name, r[:n]) for name, r in out]
    return tuple(out)


def draw_seed(study_seed: int, draw: int, road: int) -> int:
    """The sensor seed of draw ``draw`` on road ``road``: a function of the three integers only.

    Parameters
    ----------
    study_seed : int
        The study's seed.
    draw : int
        Index of the draw in the whole study (not in its chunk).
    road : int
        Index of the road.

    Returns
    -------
    int
        A 63-bit seed (``numpy.random.SeedSequence`` with spawn key ``(draw, road)``).
    """
    ss = np.random.SeedSequence(int(study_seed), spawn_key=(int(draw), int(road)))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))


def params_of(row: np.ndarray) -> models.QuarterCarParams:
    """A :class:`~qcar.science.models.QuarterCarParams` from one row in PARAMETERS order.

    Parameters
    ----------
    row : numpy.ndarray
        (m_s, m_u, k_s, k_t, c) [SI].

    Returns
    -------
    QuarterCarParams
        The parameters.
    """
    return models.QuarterCarParams(**{k: float(v) for k, v in zip(uncertain.PARAMETERS, row)})


def _check_draws(draws: np.ndarray) -> np.ndarray:
    d = np.asarray(draws, dtype=float)
    if d.ndim != 2 or d.shape[1] != len(uncertain.PARAMETERS):
        raise StudyError(f"draws: expected an (n, {len(uncertain.PARAMETERS)}) array in {uncertain.PARAMETERS} "
                         f"order, got shape {d.shape}")
    if not np.all(np.isfinite(d)) or np.any(d[:, :2] <= 0) or np.any(d[:, 2:] < 0):
        raise StudyError("draws: masses must be finite and > 0, stiffnesses and damping finite and >= 0")
    return d


def _discrete_plants(draws: np.ndarray, dt: float) -> tuple[np.ndarray, ...]:
    """Ad, Bd (road, force), C, D (acceleration, deflection) per draw."""
    outs = [models.ACCELERATION, models.DEFLECTION]
    Ad, Bd, C, D = [], [], [], []
    for row in draws:
        sys = models.physical_model(params_of(row), outputs=outs, name="draw")
        a, b = models.zoh(sys, dt)
        Ad.append(a), Bd.append(b), C.append(np.asarray(sys.C)), D.append(np.asarray(sys.D))
    return np.array(Ad), np.array(Bd), np.array(C), np.array(D)


def closed_loop_radius(draws: np.ndarray, controller: ct.StateSpace, sample_rate_Hz: float) -> np.ndarray:
    """Spectral radius of each draw's sampled closed loop (plant ZOH, controller Tustin); < 1 is stable.

    Parameters
    ----------
    draws : numpy.ndarray
        (n, 5) parameters in PARAMETERS order [SI].
    controller : control.StateSpace
        Continuous controller, deflection in, force out.
    sample_rate_Hz : float
        Loop rate [Hz].

    Returns
    -------
    numpy.ndarray
        (n,) max |eigenvalue| of the closed loop's state matrix.

    Raises
    ------
    StudyError
        If ``draws`` is not an (n, 5) array of admissible parameters.
    """
    d = _check_draws(draws)
    Ad, Bd, C, _ = _discrete_plants(d, 1.0 / sample_rate_Hz)
    return _radius(Ad, Bd, C, DiscreteController.from_continuous(controller, 1.0 / sample_rate_Hz))


def _radius(Ad: np.ndarray, Bd: np.ndarray, C: np.ndarray, K: DiscreteController) -> np.ndarray:
    n, nk = Ad.shape[0], K.order
    cy = C[:, 1, :]                                   # deflection row, (n, 4)
    bf = Bd[:, :, 1]                                  # force column, (n, 4)
    top = np.concatenate([Ad + bf[:, :, None] * K.D[0, 0] * cy[:, None, :],
                          bf[:, :, None] * K.C[None, :, :]], axis=2)
    bot = np.concatenate([K.B[None, :, :] * cy[:, None, :], np.broadcast_to(K.A, (n, nk, nk))], axis=2)
    Acl = np.concatenate([top, bot], axis=1)
    return np.max(np.abs(np.linalg.eigvals(Acl)), axis=1)


def _metrics(defl: Sequence[np.ndarray], acc: Sequence[np.ndarray], force: Sequence[np.ndarray],
             fs: float) -> dict[str, np.ndarray]:
    """Row-wise metrics of equal-length records; rows that are not finite throughout give nan."""
    sections = iso2631.sos(fs)
    out = {k: np.full(len(defl), np.nan) for k in METRICS}
    for i, (d, ac, f) in enumerate(zip(defl, acc, force)):
        if not (np.all(np.isfinite(d)) and np.all(np.isfinite(ac)) and np.all(np.isfinite(f))):
            continue
        out["deflection_peak_m"][i] = np.max(np.abs(d))
        out["deflection_rms_m"][i] = np.sqrt(np.mean(d**2))
        out["acceleration_peak_m_s2"][i] = np.max(np.abs(ac))
        out["acceleration_rms_m_s2"][i] = np.sqrt(np.mean(ac**2))
        out["iso2631_weighted_rms_m_s2"][i] = np.sqrt(np.mean(signal.sosfilt(sections, ac) ** 2))
        out["force_peak_N"][i] = np.max(np.abs(f))
        out["force_rms_N"][i] = np.sqrt(np.mean(f**2))
    return out


def linear_chunk(spec: StudySpec, draws: np.ndarray, first: int,
                 keep_signals: bool = False) -> dict[str, np.ndarray]:
    """The linear path on ``draws`` (rows ``first`` .. of the study), every road, vectorised over draws × roads.

    Per sample k (the timing of :class:`~qcar.sim.backends.LinearBackend`):
    y_k = C_defl x_k as the sensor reports it, u_k from the controller, the
    force clamped to ``spec.force_limit_N``, outputs C x_k + D [r_k, f_k],
    x_{k+1} = Ad x_k + Bd [r_k, f_k].

    Parameters
    ----------
    spec : StudySpec
        The study.
    draws : numpy.ndarray
        (m, 5) parameters [SI].
    first : int
        Study index of ``draws[0]`` (seeds the sensors, :func:`draw_seed`).
    keep_signals : bool
        Also return the full records (for tests and recordings; memory m × roads × samples).

    Returns
    -------
    dict of str to numpy.ndarray
        ``index`` (m,), ``params`` (m, 5), ``spectral_radius`` and ``stable`` (m,), each of
        :data:`METRICS` as (m, roads) (nan for a run that diverges), and with ``keep_signals``
        ``signals_deflection``, ``signals_acceleration``, ``signals_force`` (m, roads, samples).

    Raises
    ------
    StudyError
        If ``draws`` is not an (m, 5) array of admissible parameters.
    """
    d = _check_draws(draws)
    m, R, n = d.shape[0], len(spec.roads), spec.n_samples
    dt = 1.0 / spec.sample_rate_Hz
    Ad, Bd, C, D = _discrete_plants(d, dt)
    K = DiscreteController.from_continuous(spec.controller, dt)
    radius = _radius(Ad, Bd, C, K)
    rows = m * R                                        # row = draw * R + road
    rep = lambda M: np.repeat(M, R, axis=0)             # noqa: E731
    Ad_r, Bd_r, C_r, D_r = rep(Ad), rep(Bd), rep(C), rep(D)
    road = np.tile(np.stack([np.asarray(r, float) for _, r in spec.roads]), (m, 1))    # (rows, n)
    noise = np.zeros((rows, n))
    sensors = spec.sensors
    dq = sensors.quantum.get(models.DEFLECTION, 0.0)
    seeds = [draw_seed(spec.study_seed, first + i, j) for i in range(m) for j in range(R)]
    # drawn as the runner draws them (every noisy signal, in a fixed order) so a replay has the same noise;
    # only the two signals used here are kept
    kept = (models.DEFLECTION, models.ACCELERATION)
    noise_runs = [{k: v for k, v in sensors.draw(n, s).items() if k in kept} if sensors.active else {} for s in seeds]
    if sensors.noise_std.get(models.DEFLECTION, 0.0):
        noise = np.stack([nr[models.DEFLECTION] for nr in noise_runs])
    # The loop's state z = [x; x_K] advances by one per-row matrix product a sample:
    # z_{k+1} = M z_k + N_r r_k + N_y y_k, with u_k = K_C x_K + K_D y_k and y_k the reported deflection.
    # Stacked matmul multiplies each row's matrices alone, so a row's bits do not depend on the others.
    ns, nk = Ad.shape[1], K.order
    lim = float(spec.force_limit_N)
    bf = Bd_r[:, :, 1]
    M = np.zeros((rows, ns + nk, ns + nk))
    M[:, :ns, :ns] = Ad_r
    M[:, ns:, ns:] = K.A
    if not math.isfinite(lim):
        M[:, :ns, ns:] = bf[:, :, None] * K.C[0][None, None, :]
    kd = float(K.D[0, 0])
    # with no saturation the force's y_k term folds into N_y; with it the applied force enters explicitly
    Ny = np.concatenate([bf * (kd if not math.isfinite(lim) else 0.0), np.broadcast_to(K.B[:, 0], (rows, nk))], axis=1)
    Nr = np.concatenate([Bd_r[:, :, 0], np.zeros((rows, nk))], axis=1)
    Nf = np.concatenate([bf, np.zeros((rows, nk))], axis=1)
    cy = np.concatenate([C_r[:, 1, :], np.zeros((rows, nk))], axis=1)
    ca = np.concatenate([C_r[:, 0, :], np.zeros((rows, nk))], axis=1)
    dar, daf = D_r[:, 0, 0], D_r[:, 0, 1]
    kc = np.concatenate([np.zeros(ns), K.C[0]])
    z = np.zeros((rows, ns + nk))
    defl_true, acc_true, f_all = np.empty((rows, n)), np.empty((rows, n)), np.empty((rows, n))
    with np.errstate(over="ignore", invalid="ignore"):
        for k in range(n):
            yt = (cy * z).sum(axis=1)
            y = yt + noise[:, k]
            if dq:
                y = dq * np.round(y / dq)
            f = (kc * z).sum(axis=1) + kd * y
            if math.isfinite(lim):
                f = np.clip(f, -lim, lim)
            r = road[:, k]
            defl_true[:, k], f_all[:, k] = yt, f
            acc_true[:, k] = (ca * z).sum(axis=1) + dar * r + daf * f
            z = (M @ z[:, :, None])[:, :, 0] + Nr * r[:, None] + Ny * y[:, None]
            if math.isfinite(lim):
                z += Nf * f[:, None]
        # the signals as reported (noise then quantisation), element by element as SensorModel.measure does
        acc = np.stack([sensors.measure(models.ACCELERATION, acc_true[i], noise_runs[i], slice(0, n))
                        for i in range(rows)]) if sensors.active else acc_true
        defl = np.stack([sensors.measure(models.DEFLECTION, defl_true[i], noise_runs[i], slice(0, n))
                         for i in range(rows)]) if sensors.active else defl_true
        met = _metrics(defl, acc, f_all, spec.sample_rate_Hz)
    res: dict[str, np.ndarray] = {"index": np.arange(first, first + m, dtype=np.int64), "params": d,
                                  "spectral_radius": radius, "stable": radius < 1.0}
    res.update({k: v.reshape(m, R) for k, v in met.items()})
    if keep_signals:
        res.update(signals_deflection=defl.reshape(m, R, n), signals_acceleration=acc.reshape(m, R, n),
                   signals_force=f_all.reshape(m, R, n))
    return res


def _mujoco_run(spec: StudySpec, row: np.ndarray, draw: int, j: int,
                writer_folder: Path | None = None) -> recording.Recording:
    cfg = rig.RigConfig.from_params(dict(spec.rig_section or {}), params=params_of(row))
    be = backends.MujocoBackend(cfg, sensors=spec.sensors, nthread=1)
    return _run_one(spec, be, draw, j, writer_folder)


def _run_one(spec: StudySpec, be: backends.Backend, draw: int, j: int,
             writer_folder: Path | None) -> recording.Recording:
    dt = 1.0 / spec.sample_rate_Hz
    name, road = spec.roads[j]
    exp = catalog.road_test(np.asarray(road, float), sample_rate_Hz=spec.sample_rate_Hz,
                            controller=DiscreteController.from_continuous(spec.controller, dt),
                            name=f"montecarlo_draw{draw}_{name}", seed=draw_seed(spec.study_seed, draw, j),
                            meta={"road": name, "draw": int(draw), "study_seed": int(spec.study_seed)})
    writer = None
    if writer_folder is not None:
        writer = recording.Writer(writer_folder, [c for c in exp.record], {"experiment": exp.name, "draw": int(draw),
                                                                            "road": name, "path": spec.path,
                                                                            "backend": be.describe()})
    # a diverging loop is stopped by the runner at its first non-finite command; the overflow before it is expected
    with np.errstate(over="ignore", invalid="ignore"):
        return runner.run(exp, be, writer=writer, keep_partial=True)


def mujoco_chunk(spec: StudySpec, draws: np.ndarray, first: int) -> dict[str, np.ndarray]:
    """The MuJoCo path on ``draws``: one closed-loop rig run per draw and road.

    Parameters
    ----------
    spec : StudySpec
        The study (``path`` ``"mujoco"``, with ``rig_section``).
    draws : numpy.ndarray
        (m, 5) parameters [SI].
    first : int
        Study index of ``draws[0]``.

    Returns
    -------
    dict of str to numpy.ndarray
        As :func:`linear_chunk` (``spectral_radius`` and ``stable`` of the linear
        sampled loop of the same parameters), plus ``diverged`` (the run stopped at
        a non-finite command), ``stroke_hit`` (|deflection| reached the stroke) and
        ``force_saturated`` (the force reached the actuator's limit), (m, roads).

    Raises
    ------
    StudyError
        If ``draws`` is not an (m, 5) array of admissible parameters.
    """
    d = _check_draws(draws)
    m, R = d.shape[0], len(spec.roads)
    stroke = float((spec.rig_section or {})["stroke_m"])
    defl, acc, force, diverged, hit = [], [], [], np.zeros((m, R), bool), np.zeros((m, R), bool)
    saturated = np.zeros((m, R), bool)
    for i, row in enumerate(d):
        limit = rig.RigConfig.from_params(dict(spec.rig_section or {}), params=params_of(row)).force_limit_N
        for j in range(R):
            rec = _mujoco_run(spec, row, first + i, j)
            s = rec.signals
            diverged[i, j] = "aborted" in rec.meta
            dd = np.asarray(s[models.DEFLECTION], float)
            defl.append(dd if not diverged[i, j] else np.array([np.nan]))
            acc.append(np.asarray(s[models.ACCELERATION], float) if not diverged[i, j] else np.array([np.nan]))
            force.append(np.asarray(s[models.FORCE], float) if not diverged[i, j] else np.array([np.nan]))
            hit[i, j] = bool(dd.size and np.max(np.abs(dd)) >= stroke * (1 - 1e-3))
            ff = np.asarray(s[models.FORCE], float)
            # the actuator clamps at its limit: a run that reaches it demanded at least that much
            saturated[i, j] = bool(ff.size and np.max(np.abs(ff)) >= limit * (1 - 1e-9))
    met = _metrics(defl, acc, force, spec.sample_rate_Hz)
    radius = closed_loop_radius(d, spec.controller, spec.sample_rate_Hz)
    res: dict[str, np.ndarray] = {"index": np.arange(first, first + m, dtype=np.int64), "params": d,
                                  "spectral_radius": radius, "stable": radius < 1.0, "diverged": diverged,
                                  "stroke_hit": hit, "force_saturated": saturated}
    res.update({k: v.reshape(m, R) for k, v in met.items()})
    return res


def run_chunk(spec: StudySpec, draws: np.ndarray, first: int) -> dict[str, np.ndarray]:
    """One chunk on the spec's path (:func:`linear_chunk` or :func:`mujoco_chunk`).

    Parameters
    ----------
    spec : StudySpec
        The study.
    draws : numpy.ndarray
        (m, 5) parameters [SI].
    first : int
        Study index of ``draws[0]``.

    Returns
    -------
    dict of str to numpy.ndarray
        The chunk's results.
    """
    return linear_chunk(spec, draws, first) if spec.path == "linear" else mujoco_chunk(spec, draws, first)


def chunk_bounds(n: int, chunk_size: int) -> list[tuple[int, int]]:
    """``[first, stop)`` of each chunk of ``n`` draws.

    Parameters
    ----------
    n : int
        Draws in the study, >= 1.
    chunk_size : int
        Draws per chunk, >= 1 (the last chunk may be shorter).

    Returns
    -------
    list of (int, int)
        The chunks in order.

    Raises
    ------
    StudyError
        If ``n`` or ``chunk_size`` is not a positive integer.
    """
    for name, v in (("n", n), ("chunk_size", chunk_size)):
        if not isinstance(v, (int, np.integer)) or v < 1:
            raise StudyError(f"{name} must be a positive integer, got {v!r}")
    return [(a, min(a + chunk_size, n)) for a in range(0, n, chunk_size)]


def write_npz(path: Path, arrays: Mapping[str, np.ndarray]) -> None:
    """Write ``arrays`` as an .npz whose bytes depend only on the arrays (sorted names, fixed timestamps).

    Written to a temporary name and renamed, so a reader never sees half a file.

    Parameters
    ----------
    path : pathlib.Path
        The file to write.
    arrays : mapping of str to numpy.ndarray
        The arrays.
    """
    path = Path(path)
    tmp = path.with_name(path.name + ".partial")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_STORED) as z:
        for name in sorted(arrays):
            buf = io.BytesIO()
            np.lib.format.write_array(buf, np.ascontiguousarray(arrays[name]), allow_pickle=False)
            z.writestr(zipfile.ZipInfo(f"{name}.npy", date_time=_FIXED_ZIP_TIME), buf.getvalue())
    os.replace(tmp, path)


def _chunk_path(folder: Path, k: int) -> Path:
    return folder / f"chunk_{k:06d}.npz"


def _code_sha256() -> str:
    """Hash of the modules a chunk's numbers come from and of the numerical packages' versions.

    A study folder made by other code is not resumed (its chunks could differ from what this code computes).
    """
    import sys

    h = hashlib.sha256()
    for mod in (__name__, backends.__name__, rig.__name__, runner.__name__, catalog.__name__,
                "qcar.sim.sensors", "qcar.sim.controller", "qcar.sim.experiment", models.__name__, iso2631.__name__):
        h.update(Path(sys.modules[mod].__file__).read_bytes())
    h.update(json.dumps(recording.software_versions(), sort_keys=True).encode())
    return h.hexdigest()


def _manifest(spec: StudySpec, draws: np.ndarray, chunk_size: int) -> dict[str, Any]:
    return {"format": "qcar-montecarlo-1", "path": spec.path, "n_draws": int(draws.shape[0]),
            "code_sha256": _code_sha256(),
            "chunk_size": int(chunk_size), "study_seed": int(spec.study_seed),
            "spec_sha256": spec.fingerprint(),
            "draws_sha256": hashlib.sha256(np.ascontiguousarray(draws).tobytes()).hexdigest(),
            "roads": [name for name, _ in spec.roads], "parameters": list(uncertain.PARAMETERS),
            "metrics": list(METRICS)}


def read_chunks(folder: Path) -> dict[str, np.ndarray]:
    """The study's results, every chunk concatenated in draw order.

    Parameters
    ----------
    folder : pathlib.Path
        A study folder written by :func:`run_study`.

    Returns
    -------
    dict of str to numpy.ndarray
        Each result array over all draws.

    Raises
    ------
    StudyError
        If the manifest is missing or a chunk is missing.
    """
    folder = Path(folder)
    if not (folder / MANIFEST).is_file():
        raise StudyError(f"{folder}: no {MANIFEST}; not a study folder")
    man = json.loads((folder / MANIFEST).read_text())
    parts = []
    for k, _ in enumerate(chunk_bounds(man["n_draws"], man["chunk_size"])):
        p = _chunk_path(folder, k)
        if not p.is_file():
            raise StudyError(f"{folder}: chunk {k} missing ({p.name}); run the study again to finish it")
        with np.load(p) as z:
            parts.append({name: z[name] for name in z.files})
    return {name: np.concatenate([p[name] for p in parts]) for name in parts[0]}


@contextlib.contextmanager
def cluster(n_workers: int = 1, scheduler: str | None = None, timeout_s: float = 600.0) -> Iterator[Any]:
    """A Dask client: on an existing scheduler if one is named (or configured), else on a new ``LocalCluster``.

    The local cluster listens on localhost only, has ``n_workers`` single-threaded
    worker processes (a chunk holds the GIL) and a dashboard on a free port; it is
    closed when the block ends, however it ends.

    Parameters
    ----------
    n_workers : int
        Worker processes of the local cluster (ignored with a scheduler).
    scheduler : str, optional
        ``tcp://host:port`` of a running scheduler; Dask's ``scheduler-address``
        configuration (``DASK_SCHEDULER_ADDRESS``) when None; a local cluster if neither.
    timeout_s : float
        Longest wait for the cluster to start or the scheduler to answer [s].

    Yields
    ------
    distributed.Client
        The client.

    Raises
    ------
    StudyError
        If ``n_workers`` is not a positive integer.
    """
    import dask
    from distributed import Client, LocalCluster

    if not isinstance(n_workers, int) or n_workers < 1:
        raise StudyError(f"n_workers must be a positive integer, got {n_workers!r}")
    address = scheduler or dask.config.get("scheduler-address", None)
    local = None
    if address:
        client = Client(address, timeout=timeout_s)
    else:
        local = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                             dashboard_address="127.0.0.1:0", timeout=timeout_s)
        client = Client(local, timeout=timeout_s)
    try:
        yield client
    finally:
        client.close()
        if local is not None:
            local.close()


def run_study(folder: Path, spec: StudySpec, draws: np.ndarray, *, chunk_size: int, n_workers: int = 1,
              scheduler: str | None = None, progress: bool = False, timeout_s: float = 600.0,
              on_chunk: Callable[[int], None] | None = None, log: Callable[[str], None] = print,
              client: Any = None) -> dict[str, Any]:
    """Run (or finish) a study: the chunks not yet in ``folder`` on Dask, each written as it completes.

    Parameters
    ----------
    folder : pathlib.Path
        Study folder; created with its manifest, or an existing one of the same study to resume.
    spec : StudySpec
        The study.
    draws : numpy.ndarray
        (n, 5) parameters in PARAMETERS order [SI].
    chunk_size : int
        Draws per task.
    n_workers : int
        Worker processes of the local cluster (ignored with a scheduler).
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://host:port``); Dask's
        ``scheduler-address`` configuration if None, else a ``LocalCluster``.
    progress : bool
        Show a progress bar of the chunks.
    timeout_s : float
        Longest wait for the cluster to start and for each chunk [s].
    on_chunk : callable, optional
        Called with a chunk's index once its file is written.
    log : callable
        Where the dashboard address and a summary line go.
    client : distributed.Client, optional
        Run on this client (``n_workers`` and ``scheduler`` then unused); else
        :func:`cluster` makes one for this study.

    Returns
    -------
    dict
        ``computed`` and ``reused`` chunk indices, ``wall_s``, ``dashboard`` (or None).

    Raises
    ------
    StudyError
        If ``folder`` holds a different study, ``n_workers`` is not a positive
        integer, or ``draws`` is not an (n, 5) array of admissible parameters.
    TimeoutError
        If the cluster does not start or a chunk does not finish within ``timeout_s``.
    """
    from distributed import as_completed

    d = _check_draws(draws)
    if not isinstance(n_workers, int) or n_workers < 1:
        raise StudyError(f"n_workers must be a positive integer, got {n_workers!r}")
    bounds = chunk_bounds(d.shape[0], chunk_size)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    man = _manifest(spec, d, chunk_size)
    mpath = folder / MANIFEST
    if mpath.exists():
        old = json.loads(mpath.read_text())
        if old != man:
            diff = sorted(k for k in set(old) | set(man) if old.get(k) != man.get(k))
            raise StudyError(f"{folder}: holds a different study (differs in {diff}); use a new folder")
    else:
        mpath.write_text(json.dumps(man, indent=1, sort_keys=True) + "\n")
    todo = [k for k in range(len(bounds)) if not _chunk_path(folder, k).is_file()]
    reused = [k for k in range(len(bounds)) if k not in todo]
    t0 = time.perf_counter()
    dashboard = None
    if todo:
        with contextlib.ExitStack() as stack:
            if client is None:
                client = stack.enter_context(cluster(n_workers, scheduler, timeout_s))
            dashboard = client.dashboard_link
            log(f"dask: {len(todo)} chunk(s) of {chunk_size} draws on {client.scheduler.address}; dashboard {dashboard}")
            spec_f = client.scatter(spec, broadcast=True)
            futs = {client.submit(run_chunk, spec_f, d[a:b], a, key=f"montecarlo-{man['spec_sha256'][:12]}-{k}",
                                  pure=False): k for k in todo for a, b in [bounds[k]]}
            if progress:
                from tqdm import tqdm
                bar = tqdm(total=len(bounds), desc="montecarlo", unit="chunk")
            else:
                bar = runner.progress_bar(len(bounds), False, "montecarlo")
            bar.update(len(reused))
            try:
                for fut in as_completed(list(futs), timeout=timeout_s):
                    k = futs[fut]
                    write_npz(_chunk_path(folder, k), fut.result())
                    bar.update(1)
                    if on_chunk is not None:
                        on_chunk(k)
            finally:
                bar.close()
                for fut in futs:
                    fut.cancel()
    return {"computed": todo, "reused": reused, "wall_s": time.perf_counter() - t0, "dashboard": dashboard}


def summary(res: Mapping[str, np.ndarray], road_names: Sequence[str], force_limit_N: float,
            marginal_tol: float = 1e-6) -> dict[str, Any]:
    """Probability of instability and each metric's distribution per road, with the force-limit exceedance.

    Parameters
    ----------
    res : mapping of str to numpy.ndarray
        A study's results (:func:`read_chunks`).
    road_names : sequence of str
        Names of the roads, in the study's order.
    force_limit_N : float
        Limit the peak force is compared with [N].
    marginal_tol : float
        Draws whose spectral radius is within this of 1 are counted as ``n_marginal``
        (their stability verdict rests on digits a slightly different plant would change).

    Returns
    -------
    dict
        ``n_draws``, ``n_unstable``, ``n_marginal``, ``p_unstable`` with its binomial standard error, and per
        road per metric the quantiles (5, 50, 95 %), minimum and maximum over the stable draws, and
        ``p_force_exceeds`` (unstable draws count as exceeding, and on the rig a run saturated at
        the limit); with the mujoco path's flags, ``p_diverged``, ``p_stroke_hit``, ``p_force_saturated``.
    """
    n = int(res["stable"].size)
    stable = np.asarray(res["stable"], bool)
    n_u = int(np.sum(~stable))
    p = n_u / n
    n_m = int(np.sum(np.abs(np.asarray(res["spectral_radius"], float) - 1.0) < marginal_tol))
    out: dict[str, Any] = {"n_draws": n, "n_unstable": n_u, "n_marginal": n_m, "p_unstable": p,
                           "p_unstable_standard_error": math.sqrt(p * (1 - p) / n), "roads": {}}
    for j, name in enumerate(road_names):
        r: dict[str, Any] = {}
        for k in METRICS:
            v = np.asarray(res[k])[:, j][stable]
            v = v[np.isfinite(v)]
            r[k] = ({"q05": float(np.quantile(v, 0.05)), "q50": float(np.quantile(v, 0.5)),
                     "q95": float(np.quantile(v, 0.95)), "min": float(v.min()), "max": float(v.max()),
                     "n": int(v.size)} if v.size else {"n": 0})
        fp = np.asarray(res["force_peak_N"])[:, j]
        exceeds = ~stable | ~np.isfinite(fp) | (fp > force_limit_N)
        if "force_saturated" in res:
            # a saturated actuator reports its limit, not the demand, which then was at least as large
            exceeds |= np.asarray(res["force_saturated"])[:, j] & (fp >= force_limit_N * (1 - 1e-9))
        r["p_force_exceeds"] = float(np.mean(exceeds))
        for flag in ("diverged", "stroke_hit", "force_saturated"):
            if flag in res:
                r[f"p_{flag}"] = float(np.mean(np.asarray(res[flag])[:, j]))
        out["roads"][name] = r
    return out


def worst_draws(res: Mapping[str, np.ndarray], k: int, metric: str = "iso2631_weighted_rms_m_s2") -> list[tuple[int, int]]:
    """The ``k`` worst (draw, road) pairs: unstable draws first (largest spectral radius), then by ``metric``.

    Parameters
    ----------
    res : mapping of str to numpy.ndarray
        A study's results.
    k : int
        How many.
    metric : str
        One of :data:`METRICS` (larger is worse).

    Returns
    -------
    list of (int, int)
        Study draw index and road index, worst first.

    Raises
    ------
    StudyError
        If ``metric`` is not one of :data:`METRICS`.
    """
    if metric not in METRICS:
        raise StudyError(f"metric must be one of {METRICS}, got {metric!r}")
    v = np.asarray(res[metric], float)
    rad = np.asarray(res["spectral_radius"], float)
    m, R = v.shape
    # unstable (or non-finite) runs rank above every finite one, among themselves by how unstable
    score = np.where(np.isfinite(v) & (rad[:, None] < 1.0), v, np.inf)
    keys = sorted(((-score[i, j], -rad[i], i, j) for i in range(m) for j in range(R)))
    return [(int(np.asarray(res["index"])[i]), int(j)) for _, _, i, j in keys[:k]]


@dataclass(frozen=True)
class WorstCase:
    """The largest value of a road-test metric found over a box of parameters.

    Parameters
    ----------
    metric : str
        The metric (a key of :data:`METRICS`) and its unit, as in a study's results.
    road : str
        The road it is measured on.
    value : float
        Its value at ``delta`` (a lower bound on the worst case over the box; ``inf`` if a
        destabilising δ was found).
    nominal : float
        Its value at δ = 0.
    delta : list of float
        The normalised perturbation attaining it, in the box's ``names`` order.
    parameters : dict of str to float
        The physical parameters there [SI].
    evaluations : int
        Parameter sets simulated.
    local_optimum : bool
        No step of the final pattern (``± min_step`` along each parameter, inside the box)
        increases the value.
    """

    metric: str
    road: str
    value: float
    nominal: float
    delta: list[float]
    parameters: dict[str, float]
    evaluations: int
    local_optimum: bool


def worst_case(spec: StudySpec, box: uncertain.ParametricUncertainty, *, road: str,
               metric: str = "iso2631_weighted_rms_m_s2", starts: Sequence[Sequence[float]] = (),
               step: float = 0.5, min_step: float = 1.0 / 32.0) -> WorstCase:
    """The worst value of a metric over the box, found by a batched pattern search on the linear path.

    Every vertex of the box, the nominal and ``starts`` are simulated together; from the
    worst of them a compass search moves by ``± step`` along each normalised parameter
    (clipped to the box) while that makes the metric worse, and halves the step when it
    does not, down to ``min_step``.  Each pattern is one vectorised call of
    :func:`linear_chunk`, so a search costs a few dozen simulations of the road, not
    hundreds.  An unstable sampled loop scores ``inf`` (the worst case is then
    instability).  The sensors are taken exact, so the search sees the rig's response, not
    noise.

    Parameters
    ----------
    spec : StudySpec
        The study (its controller, sample rate and force limit; its ``path`` is ignored).
    box : qcar.science.uncertain.ParametricUncertainty
        Nominal parameters and relative radii: ``p = p₀ (1 + r δ)``, ``|δ| ≤ 1``.
    road : str
        Name of one of ``spec.roads``.
    metric : str
        One of :data:`METRICS`.
    starts : sequence of sequences of float
        Further starting δ (for example a Monte Carlo study's worst draws), clipped to the box.
    step, min_step : float
        First and last step of the compass search (in δ).

    Returns
    -------
    WorstCase
        The worst value found, where, and the nominal value.

    Raises
    ------
    StudyError
        If ``road`` is not one of the study's roads, ``metric`` is not one of
        :data:`METRICS`, or the steps are not ``0 < min_step <= step``.

    Examples
    --------
    >>> import numpy as np, control as ct
    >>> from qcar.science import models, uncertain
    >>> from qcar.sim import study
    >>> t = np.arange(0, 2.0, 1e-3)
    >>> spec = study.StudySpec(ct.ss([], [], [], [[0.0]]), (("bump", 0.01 * (t > 0.1)),), 1000.0)
    >>> box = uncertain.ParametricUncertainty(models.QuarterCarParams.tuned(), {"c": 0.5})
    >>> wc = study.worst_case(spec, box, road="bump", metric="deflection_peak_m")
    >>> wc.delta, wc.value > wc.nominal
    ([-1.0], True)
    """
    names = [n for n, _ in spec.roads]
    if road not in names:
        raise StudyError(f"worst_case: road must be one of {names}, got {road!r}")
    if metric not in METRICS:
        raise StudyError(f"worst_case: metric must be one of {list(METRICS)}, got {metric!r}")
    if not (0 < min_step <= step):
        raise StudyError(f"worst_case: expected 0 < min_step <= step, got step={step!r}, min_step={min_step!r}")
    one = StudySpec(spec.controller, (spec.roads[names.index(road)],), spec.sample_rate_Hz,
                    force_limit_N=spec.force_limit_N)
    n = len(box.names)
    seen: dict[tuple[float, ...], float] = {}

    def score(deltas: list[np.ndarray]) -> list[float]:
        keys = [tuple(float(x) for x in np.clip(d, -1.0, 1.0)) for d in deltas]
        new = sorted({k for k in keys if k not in seen})
        if new:
            rows = np.array([[getattr(box.perturbed(list(k)), p) for p in uncertain.PARAMETERS] for k in new])
            res = linear_chunk(one, rows, 0)
            for k, stable, v in zip(new, res["stable"], res[metric][:, 0]):
                seen[k] = float(v) if stable and np.isfinite(v) else math.inf
        return [seen[k] for k in keys]

    nominal = score([np.zeros(n)])[0]
    pts = [np.array(v, float) for v in np.ndindex(*(2,) * n)] if n <= 8 else []
    pts = [2.0 * p - 1.0 for p in pts] + [np.zeros(n)] + [np.asarray(s, float) for s in starts]
    vals = score(pts)
    i = int(np.argmax(vals))
    best, best_val = np.clip(pts[i], -1.0, 1.0), vals[i]
    h = float(step)
    local = False
    while math.isfinite(best_val):
        moves = [best + s * h * e for e in np.eye(n) for s in (1.0, -1.0)]
        moves = [m for m in moves if not np.array_equal(np.clip(m, -1.0, 1.0), best)]
        mv = score(moves) if moves else []
        if mv and max(mv) > best_val:
            i = int(np.argmax(mv))
            best, best_val = np.clip(moves[i], -1.0, 1.0), mv[i]
        elif h / 2.0 >= min_step:
            h /= 2.0
        else:
            local = True
            break
    p = box.perturbed(list(best))
    return WorstCase(metric, road, float(best_val), float(nominal), [float(x) for x in best],
                     {k: float(getattr(p, k)) for k in uncertain.PARAMETERS}, len(seen), local)


def record_draw(spec: StudySpec, row: np.ndarray, draw: int, road: int, folder: Path) -> recording.Recording:
    """Re-run one (draw, road) of a study and save it as a recording (for replay).

    The linear path re-runs on :class:`~qcar.sim.backends.LinearBackend` of the
    draw's physical model (the runner's per-sample path, same timing and sensors
    as the vectorised one), the mujoco path on the rig.

    Parameters
    ----------
    spec : StudySpec
        The study.
    row : numpy.ndarray
        The draw's parameters (m_s, m_u, k_s, k_t, c) [SI].
    draw : int
        Its study index (seeds the sensors as in the study).
    road : int
        Road index.
    folder : pathlib.Path
        The recording folder (must not exist).

    Returns
    -------
    recording.Recording
        The run.
    """
    if spec.path == "mujoco":
        return _mujoco_run(spec, np.asarray(row, float), draw, road, writer_folder=Path(folder))
    be = backends.LinearBackend.from_params(params_of(row), force_limit_N=spec.force_limit_N, sensors=spec.sensors)
    return _run_one(spec, be, draw, road, Path(folder))
