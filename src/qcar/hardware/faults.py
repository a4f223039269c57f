"""Deterministic fault injection for the emulator (what a lossy link or a sick target does).

Every tick k draws the same five uniform numbers from one seeded generator,
whatever faults are switched on, so a fault pattern depends on ``seed`` and
the sample index only (never on timing) and can be compared with the
emulator's log afterwards.

Examples
--------
>>> from qcar.hardware.faults import FaultConfig, FaultPlan
>>> a = FaultPlan(FaultConfig(seed=1, loss_rate=0.5))
>>> b = FaultPlan(FaultConfig(seed=1, loss_rate=0.5, duplicate_rate=0.1))
>>> [a.at(k).drop for k in range(8)] == [b.at(k).drop for k in range(8)]   # other faults do not shift the draws
True
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from typing import Any, Mapping

import numpy as np

from qcar.sim import experiment

from qcar.science import models


__all__ = ["TARGET_FAULTS", "FaultConfigError", "FaultConfig", "TickFaults", "FaultPlan"]

# The target's own faults it can inject, by name: the MEASUREMENT status bit (protocol.Status) each reports.
TARGET_FAULTS = {"drive_fault": 1 << 0, "limit_switch": 1 << 1, "estop": 1 << 2}


class FaultConfigError(ValueError):
    """A fault setting is out of range (the message names it)."""


@dataclass(frozen=True)
class FaultConfig:
    """Faults the emulator injects; all off by default.

    Rates are probabilities per sample; times are seconds of wall clock.

    Parameters
    ----------
    seed : int
        Seed of every random decision.
    loss_rate : float
        MEASUREMENT packets dropped (target → host).
    command_loss_rate : float
        COMMAND packets dropped on arrival (host → target).
    duplicate_rate : float
        MEASUREMENT packets sent twice.
    reorder_rate : float
        MEASUREMENT packets held back and sent after the next one.
    delay_s : float
        Extra latency of every MEASUREMENT packet.
    stall_at_sample, stall_s : int or None, float
        The target freezes (no ticks, no physics) for ``stall_s`` before tick ``stall_at_sample``.
    dead_after_samples : int or None
        From this tick on the target sends nothing and ignores everything
        (a cut cable); its own watchdog then zeroes the force.
    spike_rate, spike_signal, spike_size : float, str, float
        Additive spikes of ``spike_size`` (SI units) on ``spike_signal``.
    target_fault, target_fault_at_sample : str or None, int or None
        The target's own fault (``"drive_fault"``, ``"limit_switch"`` or
        ``"estop"``: its e-stop button) from tick ``target_fault_at_sample``
        on: reported in that MEASUREMENT, force zeroed, STOP sent.

    Raises
    ------
    FaultConfigError
        A rate is not in [0, 1], a time is negative or not finite, a sample
        index is negative, ``spike_signal`` is not a signal name,
        ``spike_size`` is not finite, or ``target_fault`` is unknown or given
        without ``target_fault_at_sample`` (or the other way round).
    """

    seed: int = 0
    loss_rate: float = 0.0
    command_loss_rate: float = 0.0
    duplicate_rate: float = 0.0
    reorder_rate: float = 0.0
    delay_s: float = 0.0
    stall_at_sample: int | None = None
    stall_s: float = 0.0
    dead_after_samples: int | None = None
    spike_rate: float = 0.0
    spike_signal: str = models.ACCELERATION
    spike_size: float = 0.0
    target_fault: str | None = None
    target_fault_at_sample: int | None = None

    def __post_init__(self) -> None:
        for name in ("loss_rate", "command_loss_rate", "duplicate_rate", "reorder_rate", "spike_rate"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or not 0.0 <= v <= 1.0:
                raise FaultConfigError(f"FaultConfig.{name}: expected a probability in [0, 1], got {v!r}")
        for name in ("delay_s", "stall_s"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise FaultConfigError(f"FaultConfig.{name}: expected a finite number of seconds >= 0, got {v!r}")
        if self.target_fault is not None and self.target_fault not in TARGET_FAULTS:
            raise FaultConfigError(f"FaultConfig.target_fault: expected one of {sorted(TARGET_FAULTS)} or null, "
                                   f"got {self.target_fault!r}")
        if (self.target_fault is None) != (self.target_fault_at_sample is None):
            raise FaultConfigError("FaultConfig.target_fault and target_fault_at_sample: give both or neither, got "
                                   f"{self.target_fault!r} and {self.target_fault_at_sample!r}")
        for name in ("stall_at_sample", "dead_after_samples", "target_fault_at_sample"):
            v = getattr(self, name)
            if v is not None and (not isinstance(v, int) or v < 0):
                raise FaultConfigError(f"FaultConfig.{name}: expected a sample index >= 0 or null, got {v!r}")
        if self.spike_signal not in experiment.ALL_SIGNALS:
            raise FaultConfigError(f"FaultConfig.spike_signal: expected one of {experiment.ALL_SIGNALS}, "
                                   f"got {self.spike_signal!r}")
        if not math.isfinite(self.spike_size):
            raise FaultConfigError(f"FaultConfig.spike_size: expected a finite number, got {self.spike_size!r}")

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any]) -> "FaultConfig":
        """A fault configuration from a mapping of field names (a ``faults`` YAML section).

        Parameters
        ----------
        d : Mapping[str, Any]
            Field name → value; missing fields keep their (off) default.

        Returns
        -------
        FaultConfig
            The validated configuration.

        Raises
        ------
        FaultConfigError
            ``d`` has a field :class:`FaultConfig` does not know, or (from
            the constructor) a value out of range.
        """
        unknown = sorted(set(d) - {f.name for f in fields(cls)})
        if unknown:
            raise FaultConfigError(f"faults: unknown field(s) {unknown}; known: {[f.name for f in fields(cls)]}")
        return cls(**d)

    def describe(self) -> dict[str, Any]:
        """Every field, for a recording's or log's metadata.

        Returns
        -------
        dict
            Field name → value.
        """
        return asdict(self)


@dataclass(frozen=True)
class TickFaults:
    """The faults of one tick, as :meth:`FaultPlan.at` drew them.

    Parameters
    ----------
    drop : bool
        The tick's MEASUREMENT is not sent.
    duplicate : bool
        The tick's MEASUREMENT is sent twice.
    reorder : bool
        The tick's MEASUREMENT is held back and sent after the next one.
    spike : bool
        A spike is added to the configured signal at this sample.
    drop_command : bool
        The COMMAND for this tick is dropped on arrival.
    """

    drop: bool
    duplicate: bool
    reorder: bool
    spike: bool
    drop_command: bool


class FaultPlan:
    """The per-tick decisions of a :class:`FaultConfig`, drawn in sample order.

    Parameters
    ----------
    cfg : FaultConfig
        The rates and the seed of the generator.
    """

    def __init__(self, cfg: FaultConfig) -> None:
        self.cfg = cfg
        self._rng = np.random.default_rng(cfg.seed)
        self._drawn: list[TickFaults] = []

    def at(self, k: int) -> TickFaults:
        """The faults of tick ``k`` (drawn once, then remembered, so any order of queries agrees).

        Parameters
        ----------
        k : int
            Sample index, >= 0.

        Returns
        -------
        TickFaults
            What happens at tick ``k``.
        """
        while len(self._drawn) <= k:
            u = self._rng.random(5)
            c = self.cfg
            self._drawn.append(TickFaults(drop=bool(u[0] < c.loss_rate), duplicate=bool(u[1] < c.duplicate_rate),
                                          reorder=bool(u[2] < c.reorder_rate), spike=bool(u[3] < c.spike_rate),
                                          drop_command=bool(u[4] < c.command_loss_rate)))
        return self._drawn[k]
