"""Safety enforced by the adapter, not left to the controller.

* :class:`SafetyConfig`: force, velocity and stroke limits (each with its
  source) and a margin; every field must be stated, a missing one is an
  error that names it, before anything is sent to the rig.
* :func:`envelope`: the ramp-in applied to every command (road position and
  total upper-motor force); :func:`ramp_out` the tail that takes the last
  command to zero after the run or on an emergency stop.
* :class:`Guard`: a Backend wrapper that applies the envelope, clamps the
  force to the effective limit and stops the run (:class:`SafetyStop`) when
  a measured stroke or stroke velocity exceeds its effective limit: in the
  controller's input of each tick (checked before the controller sees it)
  and in each recorded sample.  It keeps the peak force asked for and the
  peak force sent (after the clamp).  The same
  wrapper runs the dry run on the linear model, so the prediction includes
  the ramp and the clamp.
* :func:`dry_run`: the experiment on :class:`qcar.sim.backends.LinearBackend`
  first; :class:`DryRunRefused` if the predicted force, stroke or velocity
  exceeds a limit with margin.
* :class:`EmergencyStop`: Ctrl-C (SIGINT), SIGTERM, SIGHUP and, on a tty,
  the keys ``q``, space or Esc set a flag that the hardware loop checks
  every sample.

Bounds: ``watchdog_s`` at most :data:`MAX_WATCHDOG_S`; ``ramp_out_s`` and
``estop_ramp_s`` at most :data:`MAX_RAMP_S` (half the protocol's bound on a
session's tail, so a ramp-out and its STOP always fit in it);
``max_missed_commands`` an integer >= 1.

Effective limit = stated limit × (1 − margin).

Examples
--------
>>> from qcar.hardware import safety
>>> cfg = safety.SafetyConfig.from_mapping(safety.EXAMPLE)
>>> round(cfg.effective("upper_force_N"), 6)
109.6
>>> safety.SafetyConfig.from_mapping({k: v for k, v in safety.EXAMPLE.items() if k != "margin"})
Traceback (most recent call last):
...
qcar.hardware.safety.SafetyConfigError: safety: missing field 'margin' (a fraction in [0, 1) taken off every limit)
"""

from __future__ import annotations

import math
import os
import signal
import sys
import threading
from dataclasses import asdict, dataclass, field
from typing import Any, Mapping

import numpy as np

from qcar.sim import backends, experiment, runner

from qcar.science import models
from qcar.hardware.protocol import TAIL_LIMIT_S

__all__ = ["LIMITS", "TIMES", "MAX_WATCHDOG_S", "MAX_RAMP_S", "EXAMPLE", "SafetyConfigError", "SafetyStop", "DryRunRefused", "EmergencyStopped",
           "SafetyConfig", "envelope", "ramp_out", "check_experiment", "Guard", "dry_run", "SIGNALS", "EmergencyStop"]

LIMITS = {
    "upper_force_N": "largest upper-motor force command magnitude [N]",
    "upper_stroke_m": "largest measured |x_s - x_u| [m]",
    "upper_velocity_m_s": "largest |d(x_s - x_u)/dt| [m/s], from successive samples",
    "road_stroke_m": "largest road-motor position command |x_r| [m]",
    "road_velocity_m_s": "largest road-motor command velocity |dx_r/dt| [m/s]",
}
TIMES = {
    "ramp_in_s": "raised-cosine ramp of every command from zero at the start [s] (>= 0)",
    "ramp_out_s": "raised-cosine ramp from the last command to zero after the run [s] (> 0)",
    "estop_ramp_s": "ramp to zero after an emergency stop [s] (> 0, short)",
    "watchdog_s": "no valid measurement for this long: zero force, STOP, recording aborted [s] (> 0)",
}
MAX_WATCHDOG_S = 0.5            # a host watchdog longer than this leaves a dead link unanswered too long
MAX_RAMP_S = TAIL_LIMIT_S / 2   # a ramp-out and its STOP must fit well within the target's session bound

# A complete, deliberately conservative safety section for doctests and tests (rig.example.yaml holds the
# emulator's own numbers, with their sources).
EXAMPLE: dict[str, Any] = {
    "margin": 0.2,
    "limits": {
        "upper_force_N": {"value": 137.0, "source": "XTB38 continuous force, lower end (§4.1.1)"},
        "upper_stroke_m": {"value": 0.05, "source": "params.yaml rig.stroke_m"},
        "upper_velocity_m_s": {"value": 1.0, "source": "assumed"},
        "road_stroke_m": {"value": 0.05, "source": "assumed"},
        "road_velocity_m_s": {"value": 0.5, "source": "assumed"},
    },
    "ramp_in_s": 0.2, "ramp_out_s": 0.5, "estop_ramp_s": 0.05, "watchdog_s": 0.05, "max_missed_commands": 10,
}


class SafetyConfigError(ValueError):
    """A safety setting is missing or out of range (the message names it and says what is expected)."""


class SafetyStop(RuntimeError):
    """The adapter stopped a run to keep the rig safe (the message gives the reason and sample)."""


class DryRunRefused(SafetyStop):
    """The linear-model prediction exceeds a limit: the experiment is not started on hardware."""


class EmergencyStopped(KeyboardInterrupt):
    """The operator stopped the run (Ctrl-C or a stop key); a KeyboardInterrupt so nothing swallows it."""


def _number(value: Any, where: str, *, positive: bool) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or \
            (value <= 0 if positive else value < 0):
        raise SafetyConfigError(f"{where}: expected a finite number {'> 0' if positive else '>= 0'}, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class SafetyConfig:
    """Limits (stated values and sources), margin, ramps and watchdog; see the module docstring.

    Build it with :meth:`from_mapping`, which validates every field.

    Parameters
    ----------
    limits : Mapping[str, float]
        Stated limit per name of :data:`LIMITS` (SI units as in the name: N, m, m/s).
    sources : Mapping[str, str]
        Where each limit's number comes from, per name of :data:`LIMITS`.
    margin : float
        Fraction in [0, 1) taken off every limit (effective = stated × (1 − margin)).
    ramp_in_s : float
        Raised-cosine ramp of every command from zero at the start [s] (>= 0).
    ramp_out_s : float
        Ramp from the last command to zero after the run [s] (> 0).
    estop_ramp_s : float
        Ramp to zero after an emergency stop [s] (> 0).
    watchdog_s : float
        The host watchdog: no valid measurement for this long stops the run [s] (> 0, <= :data:`MAX_WATCHDOG_S`).
    max_missed_commands : int
        This many ticks in a row without a command of the host (a stalled
        host, or one too slow for the rate) stop the run (>= 1).
    """

    limits: Mapping[str, float]
    sources: Mapping[str, str]
    margin: float
    ramp_in_s: float
    ramp_out_s: float
    estop_ramp_s: float
    watchdog_s: float
    max_missed_commands: int

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any], where: str = "safety") -> "SafetyConfig":
        """Validate a ``safety`` section (see :data:`EXAMPLE`); no field has a default.

        Parameters
        ----------
        d : Mapping[str, Any]
            ``margin``, ``limits`` (each ``{value, source}``) and the times of :data:`TIMES`.
        where : str
            Prefix of error messages (the section's place in its file).

        Returns
        -------
        SafetyConfig
            The validated configuration.

        Raises
        ------
        SafetyConfigError
            ``d`` is not a mapping, a field is missing or unknown, a limit has
            no source, or a number is out of range.
        """
        if not isinstance(d, Mapping):
            raise SafetyConfigError(f"{where}: expected a mapping, got {type(d).__name__}")
        if "margin" not in d:
            raise SafetyConfigError(f"{where}: missing field 'margin' (a fraction in [0, 1) taken off every limit)")
        margin = _number(d["margin"], f"{where}.margin", positive=False)
        if margin >= 1:
            raise SafetyConfigError(f"{where}.margin: expected a fraction in [0, 1), got {margin!r}")
        lim = d.get("limits")
        if not isinstance(lim, Mapping):
            raise SafetyConfigError(f"{where}: missing field 'limits' (a mapping with {sorted(LIMITS)})")
        unknown = sorted(set(lim) - set(LIMITS))
        if unknown:
            raise SafetyConfigError(f"{where}.limits: unknown field(s) {unknown}; expected {sorted(LIMITS)}")
        values, sources = {}, {}
        for name, what in LIMITS.items():
            if name not in lim:
                raise SafetyConfigError(f"{where}.limits: missing field {name!r} ({what}; "
                                        "give {value: ..., source: ...})")
            entry = lim[name]
            if not isinstance(entry, Mapping) or "value" not in entry or not entry.get("source"):
                raise SafetyConfigError(f"{where}.limits.{name}: expected {{value: <number>, source: <text>}} "
                                        f"(where the number comes from), got {entry!r}")
            values[name] = _number(entry["value"], f"{where}.limits.{name}.value", positive=True)
            sources[name] = str(entry["source"])
        times = {}
        for name, what in TIMES.items():
            if name not in d:
                raise SafetyConfigError(f"{where}: missing field {name!r} ({what})")
            times[name] = _number(d[name], f"{where}.{name}", positive=name != "ramp_in_s")
        if times["watchdog_s"] > MAX_WATCHDOG_S:
            raise SafetyConfigError(f"{where}.watchdog_s: expected at most {MAX_WATCHDOG_S} s (a dead link must stop "
                                    f"the run quickly), got {times['watchdog_s']!r}")
        for name in ("ramp_out_s", "estop_ramp_s"):
            if times[name] > MAX_RAMP_S:
                raise SafetyConfigError(f"{where}.{name}: expected at most {MAX_RAMP_S:g} s (half the protocol's "
                                        f"{TAIL_LIMIT_S:g} s bound on a session's tail), got {times[name]!r}")
        if "max_missed_commands" not in d:
            raise SafetyConfigError(f"{where}: missing field 'max_missed_commands' (ticks in a row without a host "
                                    "command that stop the run, an integer >= 1)")
        missed = d["max_missed_commands"]
        if isinstance(missed, bool) or not isinstance(missed, int) or missed < 1:
            raise SafetyConfigError(f"{where}.max_missed_commands: expected an integer >= 1, got {missed!r}")
        unknown = sorted(set(d) - {"margin", "limits", "max_missed_commands", *TIMES})
        if unknown:
            raise SafetyConfigError(f"{where}: unknown field(s) {unknown}")
        return cls(limits=values, sources=sources, margin=margin, max_missed_commands=missed, **times)

    def effective(self, name: str) -> float:
        """The limit ``name`` with the margin taken off.

        Parameters
        ----------
        name : str
            A name of :data:`LIMITS`.

        Returns
        -------
        float
            ``limits[name] × (1 − margin)``, in the limit's unit.
        """
        return self.limits[name] * (1.0 - self.margin)

    def describe(self) -> dict[str, Any]:
        """Every setting and the effective limits, for a recording's metadata.

        Returns
        -------
        dict
            ``margin``, ``limits``, ``sources``, ``effective_limits``,
            ``max_missed_commands`` and the times of :data:`TIMES`.
        """
        return {"margin": self.margin, "limits": dict(self.limits), "sources": dict(self.sources),
                "effective_limits": {k: self.effective(k) for k in self.limits},
                "max_missed_commands": self.max_missed_commands, **{k: getattr(self, k) for k in TIMES}}


def envelope(n: int, sample_rate_Hz: float, ramp_s: float) -> np.ndarray:
    """Ramp-in weights w_k = (1 - cos(π t_k / ramp_s)) / 2 for t_k < ramp_s, else 1.

    A raised cosine has zero slope at both ends, so neither motor sees a
    velocity step; w_0 = 0 (the first command is zero) unless ``ramp_s`` is 0.

    Parameters
    ----------
    n : int
        Number of samples.
    sample_rate_Hz : float
        Sample rate [Hz]; t_k = k / sample_rate_Hz.
    ramp_s : float
        Ramp duration [s]; 0 (or less) gives all ones.

    Returns
    -------
    numpy.ndarray
        The ``n`` weights, in [0, 1].
    """
    t = np.arange(n) / float(sample_rate_Hz)
    if ramp_s <= 0:
        return np.ones(n)
    return np.where(t < ramp_s, 0.5 * (1.0 - np.cos(np.pi * np.minimum(t, ramp_s) / ramp_s)), 1.0)


def ramp_out(n_tail: int) -> np.ndarray:
    """Weights of the ramp-out tail, from just below 1 to exactly 0 at its last sample.

    w_k = (1 + cos(π k / n_tail)) / 2 for k = 1 .. n_tail (a raised cosine).

    Parameters
    ----------
    n_tail : int
        Number of ramp-out samples; below 1 gives an empty tail.

    Returns
    -------
    numpy.ndarray
        The ``n_tail`` weights.
    """
    if n_tail < 1:
        return np.zeros(0)
    k = np.arange(1, n_tail + 1)
    return 0.5 * (1.0 + np.cos(np.pi * k / n_tail))


def check_experiment(exp: experiment.Experiment, cfg: SafetyConfig) -> list[str]:
    """Road-command limits known before the run (stroke and velocity of road_m, ramp applied).

    Also checks the road velocity of the ramps that end a run: the ramp-out
    from the last road command, and the emergency-stop ramp from the
    largest road excursion.

    Parameters
    ----------
    exp : Experiment
        The experiment (its road profile and sample rate).
    cfg : SafetyConfig
        The limits, margin and ramps.

    Returns
    -------
    list of str
        One message per exceeded effective limit; empty if none is.
    """
    w = envelope(exp.n_samples, exp.sample_rate_Hz, cfg.ramp_in_s)
    road = exp.road_m * w
    vel = np.abs(np.diff(road, prepend=0.0)) * exp.sample_rate_Hz
    problems = []
    for name, value in (("road_stroke_m", float(np.max(np.abs(road)))), ("road_velocity_m_s", float(np.max(vel)))):
        if value > cfg.effective(name):
            problems.append(f"{name}: the road command reaches {value:.4g}, above the limit {cfg.limits[name]:g} "
                            f"× (1 - margin {cfg.margin:g}) = {cfg.effective(name):.4g}")
    # The ramps that end a run move the road too: the ramp-out from the last command, and an
    # emergency stop's ramp from wherever the road is then (worst case: its largest excursion).
    for what, start_m, ramp_s in (("ramp-out (ramp_out_s)", float(road[-1]) if road.size else 0.0, cfg.ramp_out_s),
                                  ("emergency-stop ramp (estop_ramp_s)", float(np.max(np.abs(road), initial=0.0)),
                                   cfg.estop_ramp_s)):
        n = max(1, int(math.ceil(ramp_s * exp.sample_rate_Hz)))
        speed = float(np.max(np.abs(np.diff(start_m * ramp_out(n), prepend=start_m)))) * exp.sample_rate_Hz
        if speed > cfg.effective("road_velocity_m_s"):
            problems.append(f"road_velocity_m_s: the {what} of {ramp_s:g} s from {start_m:.4g} m moves the road at "
                            f"{speed:.4g} m/s, above the limit {cfg.limits['road_velocity_m_s']:g} × (1 - margin "
                            f"{cfg.margin:g}) = {cfg.effective('road_velocity_m_s'):.4g}; lengthen the ramp")
    return problems


class Guard(backends.Backend):
    """Enforce a :class:`SafetyConfig` around any backend.

    The guard is a :class:`qcar.sim.backends.Backend` of the sample-by-sample
    interface only (not a block or batch backend), so the runner always goes
    through its :meth:`step` and :meth:`after_sample`, whatever fast paths the
    wrapped backend has: every command is ramped and clamped here.
    ``enforce=False`` (the dry run) applies envelope and clamp but only
    records the peaks instead of stopping.

    Parameters
    ----------
    backend : qcar.sim.backends.Backend
        The backend that runs the guarded commands.
    cfg : SafetyConfig
        Limits, margin and ramps.
    enforce : bool
        Stop runs that exceed a limit (False: only record the peaks).
    estop : EmergencyStop, optional
        Checked before every command.

    Raises
    ------
    TypeError
        If ``backend`` is not a :class:`qcar.sim.backends.Backend`.
    """

    def __init__(self, backend: backends.Backend, cfg: SafetyConfig, enforce: bool = True,
                 estop: "EmergencyStop | None" = None) -> None:
        if not isinstance(backend, backends.Backend):
            raise TypeError(f"Guard: backend must be a qcar.sim.backends.Backend, got {type(backend).__name__}")
        self.inner, self.cfg, self.enforce, self.estop = backend, cfg, enforce, estop
        self.name = backend.name
        self.counts: dict[str, int] = {}
        self.peaks: dict[str, float] = {}
        self.sent_peaks: dict[str, float] = {}
        self.force_limit_N = cfg.effective("upper_force_N")

    def reset(self, exp: experiment.Experiment) -> None:
        """Check the experiment's road commands, start the ramp, reset the inner backend.

        Parameters
        ----------
        exp : qcar.sim.experiment.Experiment
            The run about to start.

        Raises
        ------
        SafetyStop
            If the road commands exceed a limit (when enforcing).
        """
        problems = check_experiment(exp, self.cfg)
        if problems and self.enforce:
            raise SafetyStop(f"experiment {exp.name!r} refused before start: " + "; ".join(problems))
        self._w = envelope(exp.n_samples, exp.sample_rate_Hz, self.cfg.ramp_in_s)
        self._fs = float(exp.sample_rate_Hz)
        self._k = 0
        self._prev_defl: tuple[int, float] | None = None   # (sample, deflection) of the last finite one
        self._prev_input: tuple[int, float] | None = None  # the same for the controller's input
        self.counts = {"force_clamped": 0}
        self.peaks = {"upper_force_N": 0.0, "upper_stroke_m": 0.0, "upper_velocity_m_s": 0.0}
        self.sent_peaks = {"upper_force_N": 0.0}
        self.force_limit_N = self.cfg.effective("upper_force_N")
        self.last_command = (0.0, 0.0)
        self.inner.reset(exp)

    def limit_force(self, limit_N: float) -> None:
        """Clamp the force to ``limit_N`` from now on if that is below the effective limit (a target's own limit).

        Parameters
        ----------
        limit_N : float
            The force limit [N] (the smaller of it and the effective one applies).
        """
        self.force_limit_N = min(self.force_limit_N, float(limit_N))

    def feedback(self) -> dict[str, float]:
        """The inner backend's feedback, checked against the stroke and velocity limits before the controller reads it.

        A one-tick glitch of the sensor would otherwise become a full-limit
        force command before any recorded sample showed it.

        Returns
        -------
        dict of str to float
            The measurements at the current sample, unchanged.

        Raises
        ------
        SafetyStop
            The deflection is not finite, or it or its velocity since the last
            reading exceeds its effective limit (when enforcing).
        """
        fb = self.inner.feedback()
        d = fb.get(models.DEFLECTION)
        if d is not None:
            if not math.isfinite(d):
                if self.enforce:
                    raise SafetyStop(f"sample {self._k}: the controller's input {models.DEFLECTION} is {d!r}")
            else:
                self._prev_input = self._check_measured(self._k, d, self._prev_input, "the controller's input")
        return fb

    def _check_measured(self, k: int, d: float, prev: tuple[int, float] | None, what: str) -> tuple[int, float]:
        """Peaks of |d| and its velocity since ``prev``; SafetyStop over a limit (when enforcing)."""
        stroke = abs(d)
        vel = abs(d - prev[1]) * self._fs / (k - prev[0]) if prev is not None and k > prev[0] else 0.0
        self.peaks["upper_stroke_m"] = max(self.peaks["upper_stroke_m"], stroke)
        self.peaks["upper_velocity_m_s"] = max(self.peaks["upper_velocity_m_s"], vel)
        if self.enforce:
            for name, value in (("upper_stroke_m", stroke), ("upper_velocity_m_s", vel)):
                if value > self.cfg.effective(name):
                    raise SafetyStop(f"sample {k}: {what}: {name} {value:.4g} exceeds the limit "
                                     f"{self.cfg.limits[name]:g} × (1 - margin {self.cfg.margin:g}) = "
                                     f"{self.cfg.effective(name):.4g}")
        return (k, d) if prev is None or k > prev[0] else prev

    def step(self, road_m: float, force_N: float) -> dict[str, float]:
        """Ramp both commands, clamp the force to the effective limit, then step the inner backend.

        Parameters
        ----------
        road_m : float
            Road displacement command [m].
        force_N : float
            Upper-motor force command [N].

        Returns
        -------
        dict of str to float
            The inner backend's sample.
        """
        if self.estop is not None:
            self.estop.check()
        k, w = self._k, self._w[self._k]
        road, force = road_m * w, force_N * w
        self.peaks["upper_force_N"] = max(self.peaks["upper_force_N"], abs(force))
        limit = self.force_limit_N
        if abs(force) > limit:
            force = math.copysign(limit, force)
            self.counts["force_clamped"] += 1
        self.sent_peaks["upper_force_N"] = max(self.sent_peaks["upper_force_N"], abs(force))
        self.last_command = (road, force)
        out = self.inner.step(road, force)
        self._k += 1
        return out

    def after_sample(self, k: int, measured: dict[str, float]) -> None:
        """Measured stroke and stroke velocity of sample k against their limits.

        Called by :func:`qcar.sim.runner.run` once sample k is stored, so the
        sample that tripped a limit is in the recording; the inner backend's
        own ``after_sample`` runs first.

        Parameters
        ----------
        k : int
            Index of the sample just stored.
        measured : dict of str to float
            What :meth:`step` returned for it.

        Raises
        ------
        SafetyStop
            If the stroke or its velocity exceeds its effective limit (when enforcing).
        """
        self.inner.after_sample(k, measured)
        d = measured.get(models.DEFLECTION)
        if d is None or not math.isfinite(d):
            return   # a lost sample: nothing measured to check
        self._prev_defl = self._check_measured(k, d, self._prev_defl, "measured")

    def describe(self) -> dict[str, Any]:
        """The inner backend's description with the safety settings, counts and peaks added.

        Returns
        -------
        dict
            JSON-ready description: ``safety`` adds the settings, ``counts``,
            ``peaks`` (force asked for before the clamp; stroke and velocity
            measured, controller inputs included), ``peaks_sent`` (the force
            sent, after the clamp) and ``force_limit_N`` (the clamp applied).
        """
        d = dict(self.inner.describe())
        d["safety"] = {**self.cfg.describe(), "counts": dict(self.counts), "peaks": dict(self.peaks),
                       "peaks_sent": dict(self.sent_peaks), "force_limit_N": self.force_limit_N}
        return d


def dry_run(exp: experiment.Experiment, cfg: SafetyConfig, params: models.QuarterCarParams) -> dict[str, Any]:
    """Predict the run on the nominal linear model; raise :class:`DryRunRefused` if a limit would be exceeded.

    The linear backend gets no force clamp of its own, so the prediction
    shows what the commands ask for, not what an actuator would deliver.
    The run goes through :class:`Guard` (ramp-in and force clamp applied,
    the force peak taken before the clamp, nothing stopped), after :func:`check_experiment`.

    Parameters
    ----------
    exp : Experiment
        The experiment to predict.
    cfg : SafetyConfig
        The limits, margin and ramps.
    params : QuarterCarParams
        Physical parameters of the nominal linear model.

    Returns
    -------
    dict
        ``model``, ``params``, ``predicted_peaks`` (upper force [N], stroke
        [m], stroke velocity [m/s]), ``effective_limits`` and ``passed``
        (True); stored in the recording's metadata.

    Raises
    ------
    DryRunRefused
        A road-command limit is exceeded, the linear prediction stopped
        early, or a predicted peak exceeds its effective limit.
    """
    problems = check_experiment(exp, cfg)
    guard = Guard(backends.LinearBackend.from_params(params, force_limit_N=math.inf), cfg, enforce=False)
    rec = runner.run(exp, guard, keep_partial=True)
    peaks = dict(guard.peaks)
    if "aborted" in rec.meta:
        problems.append(f"the linear prediction stopped: {rec.meta['aborted']}")
    for name in ("upper_force_N", "upper_stroke_m", "upper_velocity_m_s"):
        if peaks[name] > cfg.effective(name):
            problems.append(f"{name}: predicted peak {peaks[name]:.4g} exceeds the limit {cfg.limits[name]:g} "
                            f"× (1 - margin {cfg.margin:g}) = {cfg.effective(name):.4g}")
    report = {"model": "models.physical_model (exact zero-order hold)", "params": asdict(params), "predicted_peaks": peaks,
              "effective_limits": {k: cfg.effective(k) for k in cfg.limits}, "passed": not problems}
    if problems:
        raise DryRunRefused(f"dry run of {exp.name!r} refused (nothing was sent to the rig): " + "; ".join(problems))
    return report


# Signals that stop a hardware run like Ctrl-C (ramp to zero, STOP, samples written, reason recorded).
SIGNALS: dict[int, str] = {signal.SIGINT: "SIGINT (Ctrl-C)", signal.SIGTERM: "SIGTERM"}
if hasattr(signal, "SIGHUP"):
    SIGNALS[signal.SIGHUP] = "SIGHUP (terminal closed)"


@dataclass
class EmergencyStop:
    """A flag raised by SIGINT or a stop key; :meth:`check` raises :class:`EmergencyStopped` once it is set.

    Use as a context manager around a hardware run: it installs handlers of
    :data:`SIGNALS` (SIGINT, SIGTERM, SIGHUP; main thread only) and, if stdin is a tty, a key reader thread,
    and restores both on exit.

    Parameters
    ----------
    keys : str
        Characters that trigger the stop when typed on the terminal
        (default ``q``, space and Esc).
    event : threading.Event
        The flag; set once the stop is triggered.
    reason : str
        What triggered the stop (empty until then).
    """

    keys: str = "q \x1b"
    event: threading.Event = field(default_factory=threading.Event)
    reason: str = ""

    def trigger(self, reason: str) -> None:
        """Raise the flag (the first reason is kept; later triggers change nothing).

        Parameters
        ----------
        reason : str
            What triggered the stop, e.g. ``"SIGINT (Ctrl-C)"``.
        """
        if not self.event.is_set():
            self.reason = reason
            self.event.set()

    def check(self) -> None:
        """Raise :class:`EmergencyStopped` if the flag is set, else return.

        Raises
        ------
        EmergencyStopped
            The stop was triggered; the message gives the reason.
        """
        if self.event.is_set():
            raise EmergencyStopped(f"emergency stop: {self.reason}")

    def __enter__(self) -> "EmergencyStop":
        self._old: dict[int, Any] = {}
        if threading.current_thread() is threading.main_thread():
            for sig, what in SIGNALS.items():
                self._old[sig] = signal.signal(sig, lambda *_, what=what: self.trigger(what))
        self._tty = None
        if sys.stdin is not None and sys.stdin.isatty():
            self._start_keys()
        return self

    def _start_keys(self) -> None:
        import termios
        import tty

        fd = sys.stdin.fileno()
        self._tty = (fd, termios.tcgetattr(fd))
        tty.setcbreak(fd)  # keys arrive one by one, Ctrl-C still sends SIGINT
        self._stop_keys = threading.Event()

        def read() -> None:
            import select

            while not self._stop_keys.is_set():
                ready, _, _ = select.select([fd], [], [], 0.1)
                if ready:
                    ch = os.read(fd, 1).decode(errors="replace")
                    if ch in self.keys:
                        self.trigger(f"key {ch!r} pressed")

        self._key_thread = threading.Thread(target=read, name="qcar-estop-keys", daemon=True)
        self._key_thread.start()

    def __exit__(self, *exc: object) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)
        if self._tty is not None:
            import termios

            self._stop_keys.set()
            self._key_thread.join(1.0)   # it polls every 0.1 s; stdin must outlive it
            termios.tcsetattr(self._tty[0], termios.TCSADRAIN, self._tty[1])

