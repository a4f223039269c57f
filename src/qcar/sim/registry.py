"""The registries of experiments, controllers and backends (one list each, like dm_control's ``SUITE``).

Everything that offers a choice of them (the command line's choices,
``python -m qcar list`` and its help, the hardware dry run, the docs) reads
these registries; nothing else lists them.

* :data:`EXPERIMENTS`: name -> the ``params.yaml`` section of its settings,
  a one-line description and the constructor taking those settings
  (:mod:`qcar.sim.catalog`);
* :data:`CONTROLLERS`: name -> a factory of the continuous controller (or
  none, open loop);
* :data:`BACKENDS`: name -> a factory of the backend from the rig's physical
  parameters, and whether it is simulated (the hardware backend is not built
  here: it runs through :mod:`qcar.hardware`);
* :data:`PARAMETERS`: name -> the rig's physical parameters a simulated run
  uses (the command line's ``--parameters``): the tuned values, the
  mathematical model's, or the fit to Table 4.1 (resolved by the caller,
  which reads pipeline results).

Examples
--------
>>> from qcar.sim import registry
>>> registry.EXPERIMENTS.names()
['sine_test', 'step', 'sine_sum', 'road_test']
>>> registry.EXPERIMENTS["step"].section
'step_test'
>>> registry.BACKENDS["warp"]
Traceback (most recent call last):
...
qcar.sim.registry.RegistryError: unknown backend 'warp'; registered: ['linear', 'mujoco', 'mujoco_servo_road', 'hardware']
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Generic, Iterator, Mapping, TypeVar

import control as ct

from qcar.science import models

from qcar.sim import catalog, rig
from qcar.sim.backends import Backend, LinearBackend, MujocoBackend
from qcar.sim.controller import DiscreteController
from qcar.sim.experiment import Experiment, ExperimentError
from qcar.sim.sensors import SensorModel

__all__ = ["RegistryError", "Registry", "ExperimentEntry", "ControllerEntry", "BackendEntry", "ParametersEntry",
           "appendix_a_params", "EXPERIMENTS", "CONTROLLERS", "BACKENDS", "PARAMETERS"]

E = TypeVar("E")


class RegistryError(ValueError):
    """A name that is not registered (the message lists the registered ones)."""


class Registry(Generic[E]):
    """Named entries in registration order; looking up an unknown name is a :class:`RegistryError`.

    Parameters
    ----------
    what : str
        What the entries are ("experiment", "backend", ...), for error messages.
    entries : iterable
        Entries with a ``name`` attribute, in the order they are listed.

    Raises
    ------
    ValueError
        If two entries have the same name.
    """

    def __init__(self, what: str, entries: list[E]) -> None:
        self.what = what
        self._entries: dict[str, E] = {}
        for e in entries:
            name = e.name  # type: ignore[attr-defined]
            if name in self._entries:
                raise ValueError(f"{what} {name!r} is registered twice")
            self._entries[name] = e

    def names(self) -> list[str]:
        """The registered names, in order.

        Returns
        -------
        list of str
            The names.
        """
        return list(self._entries)

    def __getitem__(self, name: str) -> E:
        try:
            return self._entries[name]
        except KeyError:
            raise RegistryError(f"unknown {self.what} {name!r}; registered: {self.names()}") from None

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def values(self) -> list[E]:
        """The entries, in order.

        Returns
        -------
        list
            The entries.
        """
        return list(self._entries.values())


@dataclass(frozen=True)
class ExperimentEntry:
    """A registered experiment.

    Parameters
    ----------
    name : str
        Name on the command line and in recordings.
    section : str
        The ``params.yaml`` section of its settings.
    description : str
        One line, for ``list`` and the docs.
    build : callable
        ``build(settings) -> list[Experiment]``, settings being the section
        (with ``extra_settings`` and overrides merged in).
    extra_settings : mapping
        Settings that are not in the section, with their defaults (e.g. which
        road profile and controller a road test runs).
    settings : tuple of str
        The section's keys ``build`` reads (:data:`qcar.sim.catalog.SETTINGS`);
        the section's other keys belong to other consumers (a fit, a stage).
    """

    name: str
    section: str
    description: str
    build: Callable[[Mapping[str, Any]], list[Experiment]]
    extra_settings: Mapping[str, Any] = field(default_factory=dict)
    settings: tuple[str, ...] = ()

    def accepted(self) -> list[str]:
        """Every setting the experiment takes: the section's keys ``build`` reads, then the extra ones.

        Returns
        -------
        list of str
            The names.
        """
        return [*self.settings, *self.extra_settings]


@dataclass(frozen=True)
class ControllerEntry:
    """A registered controller.

    Parameters
    ----------
    name : str
        Name in a road test's ``controller`` setting.
    description : str
        One line, for ``list`` and the docs.
    make : callable or None
        ``make() -> control.StateSpace``, the continuous controller; None for open loop.
    """

    name: str
    description: str
    make: Callable[[], ct.StateSpace] | None

    def discrete(self, sample_rate_Hz: float) -> DiscreteController | None:
        """The controller discretised (Tustin) at ``sample_rate_Hz``, or None for open loop.

        Parameters
        ----------
        sample_rate_Hz : float
            The experiment's sample rate.

        Returns
        -------
        DiscreteController or None
            The discrete controller.
        """
        if self.make is None:
            return None
        return DiscreteController.from_continuous(self.make(), 1.0 / sample_rate_Hz)


@dataclass(frozen=True)
class BackendEntry:
    """A registered backend.

    Parameters
    ----------
    name : str
        Name on the command line (``--backend``).
    description : str
        One line, for ``list`` and the docs.
    simulated : bool
        True for a simulation built by ``make``; False for a real rig (run through :mod:`qcar.hardware`).
    make : callable or None
        ``make(params, rig_config, sensors) -> Backend`` for a simulated backend; None otherwise.
    """

    name: str
    description: str
    simulated: bool
    make: Callable[[models.QuarterCarParams, rig.RigConfig, SensorModel], Backend] | None = None


@dataclass(frozen=True)
class ParametersEntry:
    """A registered set of the rig's physical parameters.

    Parameters
    ----------
    name : str
        Name on the command line (``--parameters``).
    description : str
        One line, for ``list``, the help and the docs.
    make : callable or None
        ``make() -> QuarterCarParams``; None when only the caller can resolve
        them (the fit is a pipeline result, read by :mod:`qcar.repro.standin`).
    """

    name: str
    description: str
    make: Callable[[], models.QuarterCarParams] | None


def appendix_a_params() -> models.QuarterCarParams:
    """The physical parameters of Appendix A's mathematical model, read off its printed A, B_w and B_u.

    Eq. 4.24's structure: row 3 of A is ``[-k_s, k_s, -c, c] / m_s`` and
    B_u's row 3 is ``1 / m_s``; row 4 of A ends ``[c, -c] / m_u`` and B_w's
    row 4 is ``k_t / m_u``.  Only those entries are used (A's 333.3 and
    -2333.3 are rounded; they agree to their printed digits, see the tests).
    Appendix A's B_u prints ``-0`` where eq. 4.24 has ``-1 / m_u``: the
    physical model built from these parameters has the force's reaction on the
    unsprung mass, the printed model does not.

    Returns
    -------
    QuarterCarParams
        m_s, m_u [kg], k_s, k_t [N/m], c [N s/m].
    """
    P = models.appendix_a()
    A, Bw, Bu = P.A, P.B[:, 0], P.B[:, 1]
    m_s = 1.0 / float(Bu[2])
    c = -float(A[2, 2]) * m_s
    m_u = -c / float(A[3, 3])
    return models.QuarterCarParams(m_s=m_s, m_u=m_u, k_s=-float(A[2, 0]) * m_s, k_t=float(Bw[3]) * m_u, c=c)


def _road_test(settings: Mapping[str, Any]) -> list[Experiment]:
    profile, name = settings["profile"], settings["controller"]
    if not isinstance(name, str) or name not in CONTROLLERS:
        raise catalog.SettingsError("controller", f"expected one of {CONTROLLERS.names()}, got {name!r}")
    ctrl = CONTROLLERS[name].discrete(settings["sample_rate_Hz"])
    return [catalog.road_test_from(settings, profile=profile, controller=ctrl, controller_name=name)]


EXPERIMENTS: Registry[ExperimentEntry] = Registry("experiment", [
    ExperimentEntry("sine_test", "sine_test", "§4.3.2: a road sine at each Table 4.1 frequency, five repeats of 9 s",
                    catalog.sine_test_from, settings=catalog.SETTINGS["sine_test_from"]),
    ExperimentEntry("step", "step_test", "§4.3.1, Fig. 4.5: the passive rig under a road step",
                    lambda s: [catalog.step_test_from(s)], settings=catalog.SETTINGS["step_test_from"]),
    ExperimentEntry("sine_sum", "sine_sum", "§4.4, Fig. 4.11: random sums of sines on both motors",
                    lambda s: [catalog.sine_sum_from(s)], settings=catalog.SETTINGS["sine_sum_from"]),
    ExperimentEntry("road_test", "road_test", "§5.2-5.3: a road profile, open loop or with a controller",
                    _road_test, extra_settings={"profile": 1, "controller": "none"},
                    settings=catalog.SETTINGS["road_test_from"]),
])

CONTROLLERS: Registry[ControllerEntry] = Registry("controller", [
    ControllerEntry("none", "open loop (no upper-motor force)", None),
    ControllerEntry("appendix_a", "Appendix A: the H∞ controller of the mathematical model",
                    models.appendix_a_controller),
    ControllerEntry("appendix_b", "Appendix B: the H∞ controller of the tuned model", models.appendix_b_controller),
    ControllerEntry("appendix_c", "Appendix C: the H∞ controller of the identified N4S4 model (filtered plant)", models.appendix_c_controller),
])

BACKENDS: Registry[BackendEntry] = Registry("backend", [
    BackendEntry("linear", "the physical model, exact zero-order-hold discretisation", True,
                 lambda p, cfg, sensors: LinearBackend.from_params(p, cfg.force_limit_N, sensors=sensors)),
    BackendEntry("mujoco", "the MuJoCo rig, the road prescribed exactly (mocap plate)", True,
                 lambda p, cfg, sensors: MujocoBackend(cfg, sensors=sensors)),
    BackendEntry("mujoco_servo_road", "the MuJoCo rig, the lower motor as a PD position servo", True,
                 lambda p, cfg, sensors: MujocoBackend(cfg.with_road("servo"), sensors=sensors)),
    BackendEntry("hardware", "a real-time rig through the hardware adapter (--rig-config)", False),
])

PARAMETERS: Registry[ParametersEntry] = Registry("parameters", [
    ParametersEntry("tuned", "§4.3.2's tuned values, the thesis's simulation model (the report finds them "
                             "not physical: they would sag metres under gravity)", models.QuarterCarParams.tuned),
    ParametersEntry("mathematical", "Appendix A's mathematical model, read off its printed matrices (the plant "
                                    "the Appendix A controller was designed for)", appendix_a_params),
    ParametersEntry("fitted", "the Table 4.1 fit of the fig_4_6_sine_test_rig stage (the closest stand-in for "
                              "the real rig)", None),
])
