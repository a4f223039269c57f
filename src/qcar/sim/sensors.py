"""The sensor model of the simulated backends: seeded white noise and quantisation per signal.

A real rig brings its own sensors; the simulated backends of
:mod:`qcar.sim.backends` apply a :class:`SensorModel` through the
:class:`SimulatedSensors` mixin.

Examples
--------
>>> import numpy as np
>>> from qcar.sim.sensors import SensorModel
>>> sm = SensorModel(quantum={"suspension_deflection_m": 1e-3})
>>> sm.apply({"suspension_deflection_m": np.array([0.0012, -0.0026])}, seed=0)["suspension_deflection_m"]
array([ 0.001, -0.003])
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Mapping

import numpy as np

from qcar.science import models

from qcar.sim.experiment import ALL_SIGNALS, ExperimentError

if TYPE_CHECKING:
    from qcar.sim.experiment import Experiment

__all__ = ["SensorModel", "SimulatedSensors"]


@dataclass(frozen=True)
class SensorModel:
    """Additive white noise (std, seeded) and quantisation (step) per signal, in SI units.

    Used by the simulated backends; a real rig brings its own.  Zero means off.

    Parameters
    ----------
    noise_std : mapping of str to float
        Standard deviation of the additive noise per signal name.
    quantum : mapping of str to float
        Quantisation step per signal name.

    Raises
    ------
    ExperimentError
        If a signal name is unknown or a value is not a finite number >= 0.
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
        """Whether any noise or quantisation is on."""
        return any(self.noise_std.values()) or any(self.quantum.values())

    def draw(self, n: int, seed: int) -> dict[str, np.ndarray]:
        """The run's noise, per signal, drawn up front from ``seed`` in a fixed order.

        Drawing it once per run makes the noise independent of how the run is
        executed (batch, sample by sample, in blocks) and lets the deflection
        a controller reads at sample k be exactly the one recorded.

        Parameters
        ----------
        n : int
            Number of samples.
        seed : int
            Seed of the run.

        Returns
        -------
        dict of str to array
            Noise samples of each signal that has noise.
        """
        rng = np.random.default_rng(seed)
        return {name: rng.normal(0.0, self.noise_std[name], size=n)
                for name in ALL_SIGNALS if self.noise_std.get(name, 0.0)}

    def measure(self, name: str, x: np.ndarray | float, noise: dict[str, np.ndarray],
                index: slice | int) -> np.ndarray | float:
        """True value(s) x of signal ``name`` at ``index`` as the sensor reports them.

        Parameters
        ----------
        name : str
            Signal name.
        x : float or array
            True value(s).
        noise : dict of str to array
            The run's noise (:meth:`draw`).
        index : int or slice
            Sample index (or indices) of ``x``.

        Returns
        -------
        float or array
            The reported value(s): noise added, then quantised.
        """
        if name in noise:
            x = x + noise[name][index]
        q = self.quantum.get(name, 0.0)
        if q:
            x = q * np.round(np.asarray(x) / q)
            if np.ndim(x) == 0:
                x = float(x)
        return x

    def apply(self, signals: dict[str, np.ndarray], seed: int) -> dict[str, np.ndarray]:
        """Whole recorded runs (arrays from sample 0) as the sensors report them.

        Parameters
        ----------
        signals : dict of str to array
            True signals of one run, from sample 0.
        seed : int
            Seed of the run.

        Returns
        -------
        dict of str to array
            The reported signals (the input itself when the model is inactive).
        """
        if not self.active:
            return signals
        n = len(next(iter(signals.values())))
        noise = self.draw(n, seed)
        return {k: (self.measure(k, np.asarray(v, dtype=float), noise, slice(0, n)) if k in ALL_SIGNALS else v)
                for k, v in signals.items()}


class SimulatedSensors:
    """Mixin of the simulated backends: the run's sensor noise, drawn per run (see :meth:`SensorModel.draw`).

    A subclass sets ``sensors`` (a :class:`SensorModel`) and calls
    :meth:`start_sensors` in its ``reset``; :meth:`sensed_feedback` and
    :meth:`sensed` then report sample k as the sensors do, and
    :meth:`sensed_batch` a whole run.

    Attributes
    ----------
    sensors : SensorModel
        The sensors of the backend.
    """

    sensors: SensorModel
    _noise: dict[str, np.ndarray]
    _k: int

    def start_sensors(self, experiment: Experiment) -> None:
        """Draw the noise of a run and start at sample 0.

        Parameters
        ----------
        experiment : Experiment
            The run about to start (its length and seed).
        """
        self._noise = self.sensors.draw(experiment.n_samples, experiment.seed) if self.sensors.active else {}
        self._k = 0

    def sensor_noise(self) -> dict[str, np.ndarray]:
        """The noise of the current run (empty when the sensors are exact).

        Returns
        -------
        dict of str to array
            Noise per signal, as drawn by :meth:`start_sensors`.
        """
        return self._noise

    def sensed_feedback(self, y: float) -> dict[str, float]:
        """The feedback measurement of the current sample as the sensors report it.

        Parameters
        ----------
        y : float
            True deflection x_s - x_u at t_k [m].

        Returns
        -------
        dict of str to float
            ``{DEFLECTION: reported value}``.
        """
        if self.sensors.active:
            y = float(self.sensors.measure(models.DEFLECTION, y, self._noise, self._k))
        return {models.DEFLECTION: y}

    def sensed(self, out: dict[str, float]) -> dict[str, float]:
        """The current sample's true signals as reported, then on to the next sample.

        Parameters
        ----------
        out : dict of str to float
            True signals of the current sample.

        Returns
        -------
        dict of str to float
            The reported signals.
        """
        if self.sensors.active:
            out = {k: float(self.sensors.measure(k, v, self._noise, self._k)) for k, v in out.items()}
        self._k += 1
        return out

    def sensed_batch(self, sig: dict[str, np.ndarray], seed: int) -> dict[str, np.ndarray]:
        """A whole run's true signals as reported (:meth:`SensorModel.apply`).

        Parameters
        ----------
        sig : dict of str to array
            True signals from sample 0.
        seed : int
            Seed of the run.

        Returns
        -------
        dict of str to array
            The reported signals.
        """
        return self.sensors.apply(sig, seed)
