"""One experiment definition, run unchanged on several backends.

An :class:`Experiment` says what is applied (road displacement and upper-motor
force, sample by sample, and optionally a discrete controller closing the loop
from the suspension deflection), at what sample rate, what is recorded and
the safety limits.  The rest of the simulation layer is split by concern:

* :mod:`qcar.sim.controller`: :class:`~qcar.sim.controller.DiscreteController`;
* :mod:`qcar.sim.sensors`: the sensor model of the simulated backends;
* :mod:`qcar.sim.backends`: the backend interface (declared capabilities) and
  the linear and MuJoCo backends;
* :mod:`qcar.sim.runner`: :func:`~qcar.sim.runner.run` and
  :func:`~qcar.sim.runner.run_many`.

Examples
--------
>>> from qcar.sim import experiment, signals
>>> t = signals.time_vector(2.0, 1000.0)
>>> exp = experiment.Experiment("demo", 1000.0, road_m=signals.sine(t, 0.01, 5.0))
>>> exp.n_samples, exp.duration_s
(2000, 2.0)
>>> experiment.Limits(force_N=-1.0, stroke_m=0.05)
Traceback (most recent call last):
...
qcar.sim.experiment.ExperimentError: Limits.force_N must be a finite number > 0, got -1.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from qcar.science import models

if TYPE_CHECKING:
    from qcar.sim.controller import DiscreteController

__all__ = ["ALL_SIGNALS", "FEEDBACK_SIGNALS", "ExperimentError", "LimitExceeded", "Limits", "Experiment"]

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

    Parameters
    ----------
    force_N : float
        Largest commanded force magnitude [N]; commands beyond are clamped and counted.
    stroke_m : float
        Largest |x_s - x_u| [m].
    abort : bool
        Stop the run (recording marked aborted) at the first stroke violation
        instead of counting.

    Raises
    ------
    ExperimentError
        If a limit is not a finite number > 0.
    """

    force_N: float
    stroke_m: float
    abort: bool = False

    def __post_init__(self) -> None:
        for name in ("force_N", "stroke_m"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise ExperimentError(f"Limits.{name} must be a finite number > 0, got {v!r}")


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

    Raises
    ------
    ExperimentError
        If a field is out of range (the message names it).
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
        if not isinstance(self.seed, (int, np.integer)) or isinstance(self.seed, bool) or self.seed < 0:
            raise ExperimentError(f"Experiment.seed must be an integer >= 0 (numpy.random.default_rng), got {self.seed!r}")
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
        """Number of samples (the length of ``road_m``)."""
        return int(self.road_m.size)

    @property
    def dt_s(self) -> float:
        """Sample period [s]."""
        return 1.0 / float(self.sample_rate_Hz)

    @property
    def duration_s(self) -> float:
        """Duration [s]: samples times the sample period."""
        return self.n_samples * self.dt_s

    @property
    def time_s(self) -> np.ndarray:
        """Sample times t_k = k dt [s]."""
        return np.arange(self.n_samples) * self.dt_s

    def describe(self) -> dict[str, Any]:
        """The definition, JSON-ready (the input arrays are summarised, not copied).

        Returns
        -------
        dict
            Name, rate, length, recorded signals, seed, limits, controller,
            input metadata and the input peaks.
        """
        return {
            "name": self.name, "sample_rate_Hz": float(self.sample_rate_Hz), "n_samples": self.n_samples,
            "duration_s": self.duration_s, "record": list(self.record), "seed": int(self.seed),
            "limits": None if self.limits is None else vars(self.limits),
            "controller": None if self.controller is None else self.controller.describe(),
            "inputs": self.meta,
            "road_peak_m": float(np.max(np.abs(self.road_m))),
            "force_peak_N": float(np.max(np.abs(self.force_N))),
        }
