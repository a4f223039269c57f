"""The rig configuration file (``qcar-rig/1``, YAML): where the target is, how fast, and how safe.

``rig.example.yaml`` next to this module is a complete, commented example
(the emulator on loopback).  Sections:

``rig``       the target: ``address`` (an IPv4 address, loopback unless ``host.allow_remote: true``),
              ``port`` (measurements are accepted from here only), ``name``
``host``      this computer: ``bind_address`` (IPv4, loopback unless ``allow_remote: true``), ``port`` (0: any)
``sample_rate_Hz``       the rate the target ticks at; every experiment must use it
``handshake_timeout_s``  how long to wait for HELLO_ACK (HELLO is sent up to three times in all in that window)
``safety``    :class:`qcar.hardware.safety.SafetyConfig` (no defaults: every field must be stated)
``dry_run``   ``parameters``: ``tuned`` or ``fitted``, the nominal model of the dry run and controller check
``emulator``  settings of ``python -m qcar emulate`` (ignored by a real rig)

Examples
--------
>>> from qcar.hardware import config
>>> cfg = config.load(config.EXAMPLE_PATH)
>>> cfg.rig_address, cfg.sample_rate_Hz, cfg.safety.effective("upper_force_N") < cfg.safety.limits["upper_force_N"]
(('127.0.0.1', 47601), 1000.0, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import yaml

from qcar.science import models
from qcar.hardware.safety import SafetyConfig, SafetyConfigError
from qcar.hardware.transport import ipv4

__all__ = ["FORMAT", "EXAMPLE_PATH", "RigFileError", "EmulatorSettings", "RigAdapterConfig", "from_mapping", "load"]

FORMAT = "qcar-rig/1"
EXAMPLE_PATH = Path(__file__).with_name("rig.example.yaml")


class RigFileError(ValueError):
    """The rig configuration is missing a field or has a bad value (the message names it)."""


def _get(d: Mapping[str, Any], key: str, where: str, kind: type | tuple[type, ...], what: str) -> Any:
    if not isinstance(d, Mapping) or key not in d:
        raise RigFileError(f"{where}: missing field {key!r} ({what})")
    v = d[key]
    kinds = kind if isinstance(kind, tuple) else (kind,)
    # YAML true/false are ints to Python; refuse them where a number is expected.
    if not isinstance(v, kinds) or (isinstance(v, bool) and bool not in kinds):
        raise RigFileError(f"{where}.{key}: expected {what}, got {v!r}")
    return v


def _port(d: Mapping[str, Any], where: str) -> int:
    p = _get(d, "port", where, int, "a UDP port number 0..65535")
    if not 0 <= p <= 65535:
        raise RigFileError(f"{where}.port: expected a UDP port number 0..65535, got {p!r}")
    return p


@dataclass(frozen=True)
class EmulatorSettings:
    """The ``emulator`` section: settings of ``python -m qcar emulate`` (a real rig ignores them).

    Parameters
    ----------
    bind_address : str
        Address the emulator binds.
    port : int
        UDP port the emulator listens on, 0..65535.
    speed : float
        Tick rate relative to real time: 1 real time, 2 twice as fast, 0
        lockstep (each tick waits for its command, as fast as the host answers).
    parameters : str
        Physical parameters of the emulated rig: ``"tuned"`` or ``"fitted"``.
    sensors : str
        ``"standin"`` (the params.yaml sensor noise, seeded by the
        experiment's seed) or ``"none"`` (noise-free).
    post_command_sample : bool
        Sample groups taken right after each command took effect
        (PROTOCOL.md, Timing); false emulates a target that samples once per tick.
    target_watchdog_s : float
        The emulator's command watchdog [s], > 0.
    lockstep_timeout_s : float
        Lockstep only: how long a tick waits for its command before holding
        the previous one [s], > 0.

    Raises
    ------
    RigFileError
        A field has a bad value (the message names ``rig config emulator.<field>``).
    """

    bind_address: str = "127.0.0.1"
    port: int = 47601
    speed: float = 1.0                 # 1: real time; 0: lockstep (as fast as the host answers)
    parameters: str = "tuned"
    sensors: str = "standin"           # "standin" (params.yaml sensors) or "none"
    post_command_sample: bool = True
    target_watchdog_s: float = 0.05
    lockstep_timeout_s: float = 0.05   # lockstep only: how long to wait for command k before holding k-1

    def __post_init__(self) -> None:
        where = "rig config emulator"
        for name in ("speed", "target_watchdog_s", "lockstep_timeout_s"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0 or \
                    (v == 0 and name != "speed"):
                raise RigFileError(f"{where}.{name}: expected a finite number {'>= 0' if name == 'speed' else '> 0'}, "
                                   f"got {v!r}")
        if self.parameters not in ("tuned", "fitted"):
            raise RigFileError(f"{where}.parameters: expected 'tuned' or 'fitted', got {self.parameters!r}")
        if self.sensors not in ("standin", "none"):
            raise RigFileError(f"{where}.sensors: expected 'standin' or 'none', got {self.sensors!r}")
        if not isinstance(self.post_command_sample, bool):
            raise RigFileError(f"{where}.post_command_sample: expected true or false, got {self.post_command_sample!r}")
        if not isinstance(self.port, int) or isinstance(self.port, bool) or not 0 <= self.port <= 65535:
            raise RigFileError(f"{where}.port: expected a UDP port number 0..65535, got {self.port!r}")


@dataclass(frozen=True)
class RigAdapterConfig:
    """A validated rig configuration file (:func:`load`, :func:`from_mapping`).

    Parameters
    ----------
    path : str
        Where the configuration was read from (used in messages and metadata).
    rig_name : str
        The ``rig.name`` field (may be empty).
    rig_address : (str, int)
        The target's address and UDP port; measurements are accepted from here only.
    host_bind : (str, int)
        Address and UDP port this computer binds (port 0: any free one).
    allow_remote : bool
        ``host.allow_remote``: whether ``host_bind`` may be a non-loopback address.
    sample_rate_Hz : float
        The rate the target ticks at [Hz]; every experiment must use it.
    handshake_timeout_s : float
        How long to wait for HELLO_ACK [s].
    safety : SafetyConfig
        Limits, margin, ramps and watchdog.
    dry_run_parameters : str
        Nominal model of the dry run and controller check: ``"tuned"`` or ``"fitted"``.
    emulator : EmulatorSettings
        Settings of ``python -m qcar emulate``.
    """

    path: str
    rig_name: str
    rig_address: tuple[str, int]
    host_bind: tuple[str, int]
    allow_remote: bool
    sample_rate_Hz: float
    handshake_timeout_s: float
    safety: SafetyConfig
    dry_run_parameters: str
    emulator: EmulatorSettings = field(default_factory=EmulatorSettings)

    def nominal_params(self, fitted: models.QuarterCarParams | None = None) -> models.QuarterCarParams:
        """The nominal physical parameters of the dry run and the controller check.

        The adapter reads no pipeline output: with ``dry_run.parameters:
        fitted`` the caller passes the fitted parameters in (the command line
        takes them from :func:`qcar.repro.standin.fitted_params`).

        Parameters
        ----------
        fitted : QuarterCarParams, optional
            The fitted parameters; needed when ``dry_run_parameters`` is ``"fitted"``.

        Returns
        -------
        QuarterCarParams
            The §4.3.2 tuned parameters, or ``fitted``.

        Raises
        ------
        RigFileError
            If the configuration asks for fitted parameters and none are given.
        """
        if self.dry_run_parameters == "tuned":
            return models.QuarterCarParams.tuned()
        if fitted is None:
            raise RigFileError(f"{self.path}.dry_run.parameters: 'fitted' needs the fitted parameters passed in "
                               "(the command line reads them from the sine-test fit)")
        return fitted

    def describe(self) -> dict[str, Any]:
        """The link and timing settings, for a recording's metadata (the safety section is described by the guard).

        Returns
        -------
        dict
            ``path``, ``rig_name``, ``rig_address``, ``host_bind``,
            ``sample_rate_Hz``, ``handshake_timeout_s`` and ``dry_run_parameters``.
        """
        return {"path": self.path, "rig_name": self.rig_name, "rig_address": list(self.rig_address),
                "host_bind": list(self.host_bind), "sample_rate_Hz": self.sample_rate_Hz,
                "handshake_timeout_s": self.handshake_timeout_s, "dry_run_parameters": self.dry_run_parameters}


def from_mapping(d: Mapping[str, Any], path: str = "rig config") -> RigAdapterConfig:
    """Validate a parsed rig configuration; every error names the field.

    Parameters
    ----------
    d : Mapping[str, Any]
        The parsed YAML document (``format: qcar-rig/1``).
    path : str
        Name of the source, used in messages and kept as :attr:`RigAdapterConfig.path`.

    Returns
    -------
    RigAdapterConfig
        The validated configuration.

    Raises
    ------
    RigFileError
        ``d`` is not a mapping, has the wrong ``format``, misses a field, has
        an unknown field or a bad value (including a bad ``safety`` section),
        an address is not an IPv4 address or not loopback without
        ``host.allow_remote``, ``safety.watchdog_s`` is shorter than two
        sample periods, or the emulator's ``target_watchdog_s`` is not
        between two periods and twice ``safety.watchdog_s``.
    """
    if not isinstance(d, Mapping):
        raise RigFileError(f"{path}: expected a mapping, got {type(d).__name__}")
    if d.get("format") != FORMAT:
        raise RigFileError(f"{path}: field 'format' is {d.get('format')!r}, expected {FORMAT!r}")
    rig = _get(d, "rig", path, dict, "the target's address, port and name")
    host = _get(d, "host", path, dict, "this computer's bind_address and port")
    fs = _get(d, "sample_rate_Hz", path, (int, float), "the target's tick rate in Hz, a number > 0")
    if not math.isfinite(fs) or fs <= 0:
        raise RigFileError(f"{path}.sample_rate_Hz: expected a number > 0, got {fs!r}")
    hs = _get(d, "handshake_timeout_s", path, (int, float), "seconds to wait for HELLO_ACK, > 0")
    if not math.isfinite(hs) or hs <= 0:
        raise RigFileError(f"{path}.handshake_timeout_s: expected a number > 0, got {hs!r}")
    if "safety" not in d:
        raise RigFileError(f"{path}: missing field 'safety' (limits with sources, margin, ramps, watchdog); "
                           "nothing is sent to a rig without it")
    try:
        safety = SafetyConfig.from_mapping(d["safety"], where=f"{path}: safety")
    except SafetyConfigError as exc:
        raise RigFileError(str(exc)) from None
    dry = _get(d, "dry_run", path, dict, "the dry run's nominal model")
    params = _get(dry, "parameters", f"{path}.dry_run", str, "'tuned' or 'fitted'")
    if params not in ("tuned", "fitted"):
        raise RigFileError(f"{path}.dry_run.parameters: expected 'tuned' or 'fitted', got {params!r}")
    emu = d.get("emulator", {}) or {}
    known = set(EmulatorSettings.__dataclass_fields__)
    unknown = sorted(set(emu) - known)
    if unknown:
        raise RigFileError(f"{path}.emulator: unknown field(s) {unknown}; known: {sorted(known)}")
    unknown = sorted(set(d) - {"format", "rig", "host", "sample_rate_Hz", "handshake_timeout_s", "safety",
                               "dry_run", "emulator"})
    if unknown:
        raise RigFileError(f"{path}: unknown field(s) {unknown}")
    allow_remote = host.get("allow_remote", False)
    if not isinstance(allow_remote, bool):
        raise RigFileError(f"{path}.host.allow_remote: expected true or false, got {allow_remote!r}")
    addresses = {}
    for sec, key, what in ((rig, "rig.address", "the target's IPv4 address"),
                           (host, "host.bind_address", "an IPv4 address to bind, e.g. 127.0.0.1")):
        value = _get(sec, key.split(".")[1], f"{path}.{key.split('.')[0]}", str, what)
        try:
            ip = ipv4(value)
        except ValueError:
            raise RigFileError(f"{path}.{key}: expected {what} (dotted quad, no host name), got {value!r}") from None
        if not ip.is_loopback and not allow_remote:
            raise RigFileError(f"{path}.{key}: {value} is not loopback; set host.allow_remote: true to use a lab "
                               "network (a rig on a network is a deliberate choice, never a default)")
        addresses[key] = value
    T = 1.0 / float(fs)
    if safety.watchdog_s < 2 * T:
        raise RigFileError(f"{path}: safety.watchdog_s: expected at least two sample periods ({2 * T:g} s), "
                           f"got {safety.watchdog_s!r}")
    emulator = EmulatorSettings(**emu)
    if not 2 * T <= emulator.target_watchdog_s <= 2 * safety.watchdog_s:
        raise RigFileError(f"{path}.emulator.target_watchdog_s: expected between two sample periods ({2 * T:g} s) "
                           f"and twice safety.watchdog_s ({2 * safety.watchdog_s:g} s), got "
                           f"{emulator.target_watchdog_s!r}")
    return RigAdapterConfig(
        path=path,
        rig_name=str(rig.get("name", "")),
        rig_address=(addresses["rig.address"], _port(rig, f"{path}.rig")),
        host_bind=(addresses["host.bind_address"], _port(host, f"{path}.host")),
        allow_remote=allow_remote, sample_rate_Hz=float(fs), handshake_timeout_s=float(hs), safety=safety,
        dry_run_parameters=params, emulator=emulator)


def load(path: Path | str) -> RigAdapterConfig:
    """Read and validate a rig configuration file.

    Parameters
    ----------
    path : Path or str
        The YAML file (see :data:`EXAMPLE_PATH`).

    Returns
    -------
    RigAdapterConfig
        The validated configuration.

    Raises
    ------
    RigFileError
        The file cannot be read or parsed as YAML, or (from
        :func:`from_mapping`) its content is invalid.
    """
    path = Path(path)
    try:
        d = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise RigFileError(f"{path}: cannot read YAML ({exc})") from None
    return from_mapping(d, str(path))
