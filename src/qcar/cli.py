"""Command line: run any of the thesis's experiments on any backend and record it.

Usage::

    python -m qcar list
    python -m qcar run sine_test --backend mujoco
    python -m qcar run step --backend linear --config my_step.yaml --out recordings/step1
    python -m qcar run road_test --backend mujoco --config road.yaml   # controller: appendix_b
    python -m qcar emulate --rig-config src/qcar/hardware/rig.example.yaml          # a loopback rig
    python -m qcar conformance --rig-config rig.yaml                                # check a rig target first
    python -m qcar run step --backend hardware --rig-config rig.yaml [--dry-run-only]
    python -m qcar run road_test --backend hardware --rig-config rig.yaml --controller-file K.yaml
    python -m qcar montecarlo --case fitted --draws 2000 --workers 2            # or --scheduler tcp://host:8786

Experiments, backends and road-test controllers are those of the registries
of :mod:`qcar.sim.registry` (``python -m qcar list`` prints them).  The
experiment's settings default to the keys of its ``params.yaml`` section
that its constructor reads (named in its registry entry); ``--config`` is a
YAML mapping that overrides some of them.  Every value is checked before
anything runs, and a bad one is one line naming the key and what was expected
(exit status 2): an unknown key (the accepted ones are listed), a text for a
number, a negative seed, a sample rate whose runs would not fit in memory,
an empty frequency list, a step that starts after the run ends.
``--parameters`` picks the rig's physical parameters from
:data:`qcar.sim.registry.PARAMETERS`: ``tuned`` (§4.3.2, the default; the
report finds them not physical), ``mathematical`` (Appendix A's model, the
plant of its controller) or ``fitted`` (the Table 4.1 fit of the
``fig_4_6_sine_test_rig`` stage).  A simulated series is first predicted on
the linear model with those parameters, and a warning names a run that would
exceed the rig's stroke or force limit (``--dry-run-only`` stops there).
Every run is written as a recording (:mod:`qcar.sim.recording`) under
``--out``, which must not exist yet.  Output cut short by its reader
(``| head``) ends the command quietly.

``--backend hardware`` runs on a rig through :mod:`qcar.hardware` (the rig
configuration ``--rig-config`` gives its address, sample rate and safety
limits): every controller is validated and every experiment is dry-run on the
linear model first, and nothing is sent to the rig unless all pass;
``--dry-run-only`` stops there.  Each experiment is streamed to its
recording as it runs; Ctrl-C (or q, space, Esc on a terminal) is an
emergency stop.  ``conformance`` drives a rig target through the obligations
of the protocol document and prints a pass/fail table
(:mod:`qcar.hardware.conformance`).  ``emulate`` serves the rig protocol on loopback with the
MuJoCo rig behind it (see ``src/qcar/hardware/README.md``).  ``montecarlo``
runs the road tests over draws of the uncertainty description on Dask
(:mod:`qcar.repro.montecarlo`, :mod:`qcar.sim.study`): a local cluster, or the
scheduler ``--scheduler`` (or Dask's configuration) names; rerun with the same
options to resume an interrupted study.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime as _dt
import json
import os
import signal
import sys
import threading
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import yaml

from qcar.sim import backends, catalog, experiment, recording, registry, rig, runner
from qcar.sim.sensors import SensorModel

from qcar.science import models

from qcar.repro import paths, results, standin

__all__ = ["CliError", "RunStopped", "SignalReceived", "nominal_params", "build_experiments", "make_backend", "run",
           "run_hardware", "emulate", "run_help", "montecarlo", "main"]

PARAMETERS = tuple(registry.PARAMETERS.names())


class CliError(ValueError):
    """Bad command-line input (the message names the option or config key)."""


def _settings(name: str, config: Path | None) -> dict[str, Any]:
    # The experiment's settings: its params.yaml keys that the constructor reads, the extra ones, then --config.
    # They are checked here by building the experiments once, so that a bad value is reported against where
    # it came from (--config or params.yaml) before anything runs.
    entry = registry.EXPERIMENTS[name]
    accepted = entry.accepted()
    defaults = results.params(entry.section)
    section = {k: defaults[k] for k in entry.settings if k in defaults}
    section.update(entry.extra_settings)
    override: dict[str, Any] = {}
    if config is not None:
        try:
            override = yaml.safe_load(Path(config).read_text(encoding="utf-8")) or {}
        except (OSError, yaml.YAMLError) as exc:
            msg = " ".join(str(exc).split())
            raise CliError(f"--config {config}: cannot read YAML ({msg})") from None
        if not isinstance(override, dict):
            raise CliError(f"--config {config}: expected a mapping of settings, got {type(override).__name__}")
        unknown = sorted(map(str, set(override) - set(accepted)))
        if unknown:
            raise CliError(f"--config {config}: unknown key(s) {unknown} for {name}; accepted: {accepted}")
        section.update(override)
    try:
        entry.build(section)
    except catalog.SettingsError as exc:
        where = f"--config {config}" if any(k in override for k in exc.keys) else f"params.yaml {entry.section}"
        raise CliError(f"{where}: {exc}") from None
    return section


def build_experiments(name: str, s: dict[str, Any]) -> list[experiment.Experiment]:
    """The experiment(s) ``name`` with settings ``s``, by the registry's constructor.

    Parameters
    ----------
    name : str
        A name of :data:`qcar.sim.registry.EXPERIMENTS`.
    s : dict
        Its settings (the params.yaml section with any overrides).

    Returns
    -------
    list of Experiment
        The experiments to run.

    Raises
    ------
    CliError
        If a setting is missing or out of range (the message names it).
    """
    try:
        return registry.EXPERIMENTS[name].build(s)
    except catalog.SettingsError as exc:
        raise CliError(f"{name} settings: {exc}") from None


def nominal_params(parameters: str) -> models.QuarterCarParams:
    """The physical parameters registered as ``parameters`` in :data:`qcar.sim.registry.PARAMETERS`.

    Parameters
    ----------
    parameters : str
        ``"tuned"`` (§4.3.2), ``"mathematical"`` (Appendix A) or ``"fitted"``
        (the Table 4.1 fit, read from its stage's results).

    Returns
    -------
    QuarterCarParams
        The parameters.

    Raises
    ------
    CliError
        If the name is not registered, or the fit's results file is missing.
    """
    if parameters not in registry.PARAMETERS:
        raise CliError(f"--parameters must be one of {list(PARAMETERS)}, got {parameters!r}")
    make = registry.PARAMETERS[parameters].make
    if make is not None:
        return make()
    try:
        return standin.fitted_params()
    except FileNotFoundError as exc:
        raise CliError(f"--parameters {parameters}: {exc}") from None


def make_backend(name: str, parameters: str) -> backends.Backend:
    """A simulated backend of :data:`qcar.sim.registry.BACKENDS` with the project's rig and sensors.

    Parameters
    ----------
    name : str
        The backend's registered name.
    parameters : str
        A name of :data:`qcar.sim.registry.PARAMETERS` (see :func:`nominal_params`).

    Returns
    -------
    Backend
        The backend.

    Raises
    ------
    CliError
        If the backend is not simulated (the hardware runs through :func:`run_hardware`).
    """
    entry = registry.BACKENDS[name]
    if not entry.simulated or entry.make is None:
        simulated = [b.name for b in registry.BACKENDS.values() if b.simulated]
        raise CliError(f"--backend must be one of {simulated} here (hardware runs through run_hardware), got {name!r}")
    params = nominal_params(parameters)
    return entry.make(params, standin.rig_config(params), standin.sensors())


def _summary(recs: list[recording.Recording]) -> str:
    lines = []
    for r in recs[:6]:
        m = r.meta
        lines.append(f"  {m['experiment']['name']}: {len(r)} samples, peak force {m['force_peak_commanded_N']:.3g} N, "
                     f"peak |deflection| {m.get('deflection_peak_m', float('nan')):.3g} m")
    if len(recs) > 6:
        lines.append(f"  ... and {len(recs) - 6} more")
    return "\n".join(lines)


class RunStopped(SystemExit):
    """A simulated run stopped early (Ctrl-C, SIGTERM, a diverging loop): its one-line message is printed.

    A :class:`SystemExit` with the exit status (130 Ctrl-C, 143 SIGTERM, 3 a
    limit), so ``python -m qcar`` ends with it and no traceback.

    Parameters
    ----------
    code : int
        The exit status.
    message : str
        What happened and what was kept.

    Attributes
    ----------
    message : str
        The message as printed (without the ``qcar: `` prefix).
    """

    def __init__(self, code: int, message: str) -> None:
        super().__init__(code)
        self.message = message


class SignalReceived(Exception):
    """A stop requested by a signal, raised between chunks or blocks so the finished ones are kept.

    Parameters
    ----------
    signame : str
        ``"SIGINT"`` or ``"SIGTERM"``.

    Attributes
    ----------
    code : int
        The exit status (130, 143); the exception's text says what happened ("interrupted (Ctrl-C)").
    """

    def __init__(self, signame: str) -> None:
        text, self.code = _SIGNAL_TEXT[signame]
        super().__init__(text)


_SIGNAL_TEXT = {"SIGINT": ("interrupted (Ctrl-C)", 130), "SIGTERM": ("terminated (SIGTERM)", 143)}


class _StopOnSignal:
    """SIGINT/SIGTERM set a flag that the runner's progress calls turn into :class:`SignalReceived`.

    Raising at the next block or chunk boundary, never inside a write, keeps
    every finished sample; a second signal stops at once (KeyboardInterrupt).
    """

    def __init__(self) -> None:
        self.received: str | None = None
        self._previous: dict[int, Any] = {}

    def _handle(self, signum: int, frame: Any) -> None:
        if self.received is not None:
            raise KeyboardInterrupt
        self.received = signal.Signals(signum).name

    def check(self) -> None:
        if self.received is not None:
            raise SignalReceived(self.received)

    def __enter__(self) -> "_StopOnSignal":
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc: Any) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)


def _precheck_out(out: Path) -> None:
    """Refuse an ``--out`` that exists or could not be created, without creating it (before the dry run)."""
    if out.exists():
        raise CliError(f"--out {out}: exists; recordings are never overwritten")
    parent = out.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise CliError(f"--out {out}: cannot create this folder (Not a directory)")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise CliError(f"--out {out}: cannot create this folder ({parent} is not writable)")


def _check_out(out: Path) -> None:
    """Refuse an ``--out`` that exists or cannot be created, before anything is simulated."""
    if out.exists():
        raise CliError(f"--out {out}: exists; recordings are never overwritten")
    try:
        out.mkdir(parents=True)
    except OSError as exc:
        raise CliError(f"--out {out}: cannot create this folder ({exc.strerror})") from None
    if not os.access(out, os.W_OK | os.X_OK):
        out.rmdir()
        raise CliError(f"--out {out}: the folder is not writable")


def run(name: str, backend_name: str, config: Path | None, out: Path | None, parameters: str,
        progress: bool = True) -> list[recording.Recording]:
    """``run <experiment> --backend <simulated>``: build, run, and stream the runs to one recording.

    ``--out`` is created first (so a bad path fails before anything runs);
    the runs go to one series recording (:class:`qcar.sim.recording.SeriesWriter`),
    ``<out>/<experiment>`` (the run's own name for an experiment of one run), chunk by
    chunk as they finish.  Ctrl-C or SIGTERM stops at the next block or chunk,
    a diverging loop or an aborting limit at its sample; what was computed is
    kept, the recording marked "aborted" with the reason, and one line says so.

    Parameters
    ----------
    name : str
        A registered experiment.
    backend_name : str
        A registered simulated backend.
    config : Path or None
        YAML overrides of the experiment's settings.
    out : Path or None
        The recordings' folder (must not exist; a time-stamped one under ``recordings/`` if None).
    parameters : str
        A name of :data:`qcar.sim.registry.PARAMETERS` (``"tuned"``, ``"mathematical"``, ``"fitted"``).
    progress : bool
        Show a progress bar.

    Returns
    -------
    list of Recording
        The recordings, in run order.

    Raises
    ------
    CliError
        ``out`` exists or cannot be created (and, from the helpers, a bad
        ``--config``, ``--parameters`` or backend name).
    RunStopped
        Ctrl-C (status 130), SIGTERM (143) or a limit or divergence (3); the
        message, printed to stderr, says what was kept where.
    """
    with _StopOnSignal() as stop:
        try:
            return _run_simulated(name, backend_name, config, out, parameters, progress, stop)
        except KeyboardInterrupt:   # a second Ctrl-C before the run started (the first is acted on at the start)
            msg = "interrupted (Ctrl-C twice) before the first sample; nothing was simulated"
            print(f"qcar: {msg}", file=sys.stderr, flush=True)
            raise RunStopped(130, msg) from None


def _run_simulated(name: str, backend_name: str, config: Path | None, out: Path | None, parameters: str,
                   progress: bool, stop: _StopOnSignal) -> list[recording.Recording]:
    settings = _settings(name, config)
    exps = build_experiments(name, settings)
    if not exps:
        raise CliError(f"{name}: the settings give no run to make")
    backend = make_backend(backend_name, parameters)
    if out is None:
        stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
        out = paths.ROOT / "recordings" / f"{name}-{backend_name}-{stamp}"
    if len({(tuple(e.record), e.sample_rate_Hz) for e in exps}) != 1:
        raise CliError(f"{name}: its runs differ in recorded signals or sample rate; one recording cannot hold them")
    from qcar.hardware.backend import SIGNALS   # the rig's column order, so a simulated and a rig run line up

    columns = [c for c in SIGNALS if c in exps[0].record] + [c for c in exps[0].record if c not in SIGNALS]
    _check_out(out)
    folder = out / (exps[0].name if len(exps) == 1 else name)
    common = {"backend": backend.describe(), "settings": settings, "parameters": parameters}
    single = len(exps) == 1
    if single:
        # One run: the single-run format of the hardware path, streamed block by block as the rig's is.
        writer: recording.Writer | recording.SeriesWriter = recording.Writer(
            folder, columns, dict(common, experiment=exps[0].describe()))
    else:
        writer = recording.SeriesWriter(folder, columns, dict(common, experiment_name=name),
                                        sample_rate_Hz=exps[0].sample_rate_Hz,
                                        quantum=(getattr(backend, "sensors", None) or SensorModel()).quantum)
    bar = runner.progress_bar(sum(e.n_samples for e in exps), progress, f"{name}: {len(exps)} run(s) on {backend_name}")
    partial: list[recording.Recording] = []

    def tick(n: int) -> None:
        bar.update(n)
        stop.check()

    def keep(recs: list[recording.Recording]) -> None:
        if single:
            partial[:] = recs    # the samples are on disk already; the run's summary goes to meta.json at the end
            return
        runs = [recording.Recording(r.time_s, {c: r.signals[c] for c in columns},
                                    {k: v for k, v in r.meta.items() if k != "backend"}) for r in recs]
        writer.add_runs(runs, status="aborted" if recs and "aborted" in recs[-1].meta else "complete")

    def summary_fields() -> dict[str, Any]:
        if not (single and partial):
            return {}
        return {k: v for k, v in partial[0].meta.items() if k not in ("experiment", "backend", "aborted")}

    def stopped(code: int, what: str, reason: str) -> RunStopped:
        writer.close("aborted", reason, **summary_fields())
        bar.close()
        kept = f"{writer.n_samples} samples" if single else \
            f"{writer.n_runs} of {len(exps)} run(s), {writer.n_samples} samples"
        msg = f"{what}; {kept} kept in {folder} (recording marked aborted)"
        print(f"qcar: {msg}", file=sys.stderr, flush=True)
        return RunStopped(code, msg)

    def run_all() -> list[recording.Recording]:
        if single:
            rec = runner.run(exps[0], backend, writer=writer, progress=tick, on_abort=lambda r: keep([r]))
            keep([rec])
            return [rec]
        return runner.run_many(exps, backend, progress=tick, on_runs=keep)

    try:
        # A diverging loop overflows before its command turns non-finite; the runner reports that in one line.
        with np.errstate(over="ignore", invalid="ignore"):
            stop.check()    # a signal during the set-up stops here, with an empty recording marked aborted
            recs = run_all()
    except SignalReceived as exc:
        done = "" if single else f" after {writer.n_runs} run(s)"
        raise stopped(exc.code, str(exc), f"{exc}{done}") from None
    except KeyboardInterrupt:
        raise stopped(130, "interrupted (Ctrl-C twice)", "interrupted (Ctrl-C twice)") from None
    except experiment.LimitExceeded as exc:
        at = len(partial) - 1 if single else writer.n_runs - 1
        raise stopped(3, f"{backend_name} run {exps[max(at, 0)].name} stopped: {exc}", f"LimitExceeded: {exc}") from None
    except BaseException as exc:
        writer.close("aborted", f"{type(exc).__name__}: {exc}")
        raise
    finally:
        bar.close()
    writer.close("complete", **summary_fields())
    print(f"{len(recs)} run(s) in the recording {folder}")
    print(_summary(recs))
    if name == "sine_test":
        tab = catalog.sine_test_table(recs)
        print("  ω [rad/s]  ratio (mean ± std of repeats)")
        for w_, m_, s_ in zip(tab["frequency_rad_s"], tab["ratio_mean"], tab["ratio_std"]):
            print(f"  {w_:8.3g}  {m_:.4f} ± {s_:.4f}")
    return recs


# --------------------------------------------------------------------------
# Hardware


def _hardware_experiments(name: str, settings: dict[str, Any], controller_file: Path | None,
                          nominal: models.QuarterCarParams) -> list[experiment.Experiment]:
    from qcar.hardware import controllers

    exps = build_experiments(name, settings)
    if controller_file is None:
        return exps
    if name != "road_test":
        raise CliError(f"--controller-file: only road_test runs a controller, not {name}")
    if settings.get("controller", "none") != "none":
        raise CliError("--controller-file and the config key 'controller' both name a controller; give one")
    K, report = controllers.load(controller_file, 1.0 / settings["sample_rate_Hz"], nominal)
    return [dataclasses.replace(e, controller=K, name=f"road_test_profile{settings['profile']}_{Path(controller_file).stem}",
                                meta=dict(e.meta, controller=str(controller_file), closed_loop=True))
            for e in exps]


def _live(bar: Any) -> Any:
    def update(n: int, counts: dict[str, int]) -> None:
        bar.update(n)
        bar.set_postfix(lost=counts["lost_samples"], late=counts["late_commands_reported"],
                        skipped=counts["skipped_commands"], bad=counts["malformed"] + counts["stale_session"]
                        + counts["duplicate"] + counts["out_of_order"], refresh=False)
    return update


def run_hardware(name: str, config: Path | None, out: Path | None, rig_config: Path, dry_run_only: bool,
                 controller_file: Path | None = None, progress: bool = True) -> list[recording.Recording]:
    """``run <experiment> --backend hardware``: checks and dry runs first, then each experiment on the rig.

    Every experiment passes :func:`qcar.hardware.backend.preflight` before
    anything is sent; the series then runs over one UDP link, one session per
    experiment, with an emergency stop armed (Ctrl-C; q, space, Esc on a terminal).
    The dry run's nominal parameters (the rig config's ``dry_run.parameters``)
    are resolved here and passed to the adapter, which reads no pipeline output.

    Parameters
    ----------
    name : str
        A registered experiment.
    config : Path or None
        YAML overrides of the experiment's settings.
    out : Path or None
        The recordings' folder (must not exist; a time-stamped one under ``recordings/`` if None).
    rig_config : Path
        The rig configuration file.
    dry_run_only : bool
        Stop after the checks and dry runs (nothing is sent).
    controller_file : Path, optional
        A controller file for a road test.
    progress : bool
        Show a progress bar with the packet counters.

    Returns
    -------
    list of Recording
        The recordings (empty with ``dry_run_only``).

    Raises
    ------
    CliError
        ``out`` exists, or the UDP link cannot be opened (bind address
        refused, port in use: nothing ran, no recording was made); from the
        helpers, a bad ``--config`` or ``--controller-file``.  The errors of
        the rig configuration, the checks and the run itself come from
        :mod:`qcar.hardware`.
    """
    from qcar.hardware import backend as hw_backend, config as hw_config, safety, transport

    hw_cfg = hw_config.load(rig_config)
    nominal = nominal_params(hw_cfg.dry_run_parameters)
    settings = _settings(name, config)
    exps = _hardware_experiments(name, settings, controller_file, nominal)
    checks = [hw_backend.preflight(e, hw_cfg, nominal) for e in exps]   # raises before anything is sent
    worst = {k: max(c["dry_run"]["predicted_peaks"][k] for c in checks) for k in checks[0]["dry_run"]["predicted_peaks"]}
    print(f"dry run on the linear model ({hw_cfg.dry_run_parameters} parameters): {len(exps)} experiment(s) within limits")
    for k, v in worst.items():
        print(f"  predicted peak {k}: {v:.4g} (effective limit {hw_cfg.safety.effective(k):.4g})")
    print(f"  time on the rig: {len(exps)} run(s), "
          f"{_duration(catalog.series_duration_s(exps, per_run_s=hw_cfg.safety.ramp_out_s))} with the ramp-outs")
    if dry_run_only:
        return []
    if out is None:
        stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
        out = paths.ROOT / "recordings" / f"{name}-hardware-{stamp}"
    if out.exists():
        raise CliError(f"--out {out}: exists; recordings are never overwritten")
    recs = []
    # One link for the whole series (one session per experiment), bound once: the target sees one host address.
    try:
        link = transport.UdpTransport(hw_cfg.host_bind, peer=hw_cfg.rig_address, allow_remote=hw_cfg.allow_remote)
    except transport.TransportError as exc:
        raise CliError(f"{rig_config}: {exc} (nothing ran, no recording was made)") from None
    with link, safety.EmergencyStop() as estop:
        for exp in exps:
            bar = runner.progress_bar(exp.n_samples, progress, exp.name)
            try:
                recs.append(hw_backend.run_experiment(
                    exp, hw_cfg, out / exp.name, transport=link, progress=_live(bar) if progress else None,
                    estop=estop, extra_meta={"settings": settings, "parameters": hw_cfg.dry_run_parameters},
                    fitted=nominal))
            finally:
                bar.close()
    print(f"{len(recs)} recording(s) in {out}")
    for r in recs[:6]:
        c, sent = r.meta["backend"]["counts"], r.meta["backend"]["safety"]["peaks_sent"]
        # The force actually sent (after the clamp), not what the controller asked for.
        print(f"  {r.meta['experiment']['name']}: {len(r)} samples, peak force sent {sent['upper_force_N']:.3g} N, "
              f"peak |deflection| {r.meta.get('deflection_peak_m', float('nan')):.3g} m; lost {c['lost_samples']}, "
              f"late {c['late_commands_reported']}, skipped {c['skipped_commands']}, missed deadlines "
              f"{c['missed_deadlines']}, clamped by the target {c['force_clamped_by_target']}, malformed "
              f"{c['malformed']}, stale {c['stale_session']}")
    if len(recs) > 6:
        print(f"  ... and {len(recs) - 6} more")
    return recs


def emulate(rig_config: Path, speed: float | None, faults: Path | None, port: int | None, sessions: int | None,
            log: Path | None) -> int:
    """``emulate``: serve the rig protocol with the MuJoCo rig until Ctrl-C (or ``sessions`` sessions).

    Prints the address, then one line per session at the end.

    Parameters
    ----------
    rig_config : Path
        ``--rig-config``: the rig configuration; its ``emulator`` section sets the emulator up.
    speed : float or None
        ``--speed``: overrides ``emulator.speed`` (1 real time, 0 lockstep).
    faults : Path or None
        ``--faults``: YAML of :class:`qcar.hardware.faults.FaultConfig` fields.
    port : int or None
        ``--port``: overrides ``emulator.port``.
    sessions : int or None
        ``--sessions``: return after this many sessions; None: until Ctrl-C.
    log : Path or None
        ``--log``: write the session logs (:func:`qcar.hardware.emulator.log_summary`) to this JSON file.

    Returns
    -------
    int
        The exit status, 0.

    Raises
    ------
    CliError
        The ``--faults`` file cannot be read as YAML.
    """
    from qcar.hardware import config as hw_config, emulator, faults as hw_faults, transport

    cfg = hw_config.load(rig_config)
    e = cfg.emulator
    params = nominal_params(e.parameters)
    fault_cfg = hw_faults.FaultConfig()
    if faults is not None:
        try:
            fault_cfg = hw_faults.FaultConfig.from_mapping(yaml.safe_load(Path(faults).read_text(encoding="utf-8")) or {})
        except (OSError, yaml.YAMLError) as exc:
            raise CliError(f"--faults {faults}: cannot read YAML ({exc})") from None
    tr = transport.UdpTransport((e.bind_address, e.port if port is None else port), peer=None,
                                allow_remote=cfg.allow_remote)
    emu = emulator.Emulator(standin.rig_config(params), sensors=standin.sensors() if e.sensors == "standin" else None,
                            transport=tr, speed=e.speed if speed is None else speed, faults=fault_cfg,
                            target_watchdog_s=e.target_watchdog_s, lockstep_timeout_s=e.lockstep_timeout_s,
                            post_command_sample=e.post_command_sample)
    host, p = emu.address
    print(f"qcar emulator on udp://{host}:{p} (speed {emu.speed:g}, {e.parameters} parameters, sensors {e.sensors}); "
          "Ctrl-C stops it", flush=True)
    try:
        emu.serve(max_sessions=sessions)
    except KeyboardInterrupt:
        pass
    finally:
        tr.close()
    for s in emu.sessions:
        print(f"  session {s.session:#010x} {s.hello.experiment_id!r}: {len(s.samples)} samples, {s.end_reason}; "
              f"{s.counts}")
    if log is not None:
        Path(log).write_text(json.dumps([emulator.log_summary(s) for s in emu.sessions]), encoding="utf-8")
    return 0


def montecarlo(args: argparse.Namespace) -> int:
    """``python -m qcar montecarlo``: one case of the road-test Monte Carlo, on Dask, resumable.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options (``case``, ``path``, ``draws``, ``chunk``, ``workers``,
        ``scheduler``, ``seed``, ``duration_s``, ``out``, ``worst``, ``no_progress``).

    Returns
    -------
    int
        0.

    Raises
    ------
    CliError
        If ``--draws``, ``--chunk`` or ``--workers`` is not a positive integer.
    """
    from qcar.repro import montecarlo as mc

    for opt in ("draws", "chunk", "workers"):
        if getattr(args, opt) < 1:
            raise CliError(f"--{opt}: expected a positive integer, got {getattr(args, opt)}")
    section = results.params(mc.SECTION)
    seed = section["study_seed"] if args.seed is None else args.seed
    r = mc.run_case(args.case, args.path, n=args.draws, chunk_size=args.chunk, study_seed=seed, workers=args.workers,
                    scheduler=args.scheduler, duration_s=args.duration_s, root=args.out or mc.STUDY_ROOT,
                    progress=not args.no_progress, n_worst=args.worst)
    s = r["summary"]
    print(f"{args.case} on the {args.path} path: {s['n_draws']} draws in {r['folder']}")
    print(f"  P(unstable) = {s['p_unstable']:.4f} ± {s['p_unstable_standard_error']:.4f} "
          f"({s['n_unstable']} unstable, {s['n_marginal']} with spectral radius within 1e-6 of 1)")
    for road, v in s["roads"].items():
        w = v["iso2631_weighted_rms_m_s2"]
        q = f"median {w['q50']:.4g}, 95 % {w['q95']:.4g} m/s²" if w.get("n") else "no stable draw"
        print(f"  {road}: ISO 2631 weighted RMS {q}; P(peak force > XTB38 continuous) = {v['p_force_exceeds']:.3f}")
    for w in r["worst"]:
        print(f"  worst: draw {w['draw']} on {w['road']}, recording {r['folder'] / w['recording']}")
    print(f"  chunks computed {len(r['run']['computed'])}, reused {len(r['run']['reused'])}, "
          f"{r['run']['wall_s']:.1f} s")
    return 0


def _duration(seconds: float) -> str:
    return f"{seconds / 60:.3g} min" if seconds >= 60 else f"{seconds:.3g} s"


def _listing(durations: bool = False) -> str:
    lines = ["experiments:"]
    for e in registry.EXPERIMENTS.values():
        where = f"settings {', '.join(e.accepted())}; defaults in params.yaml {e.section}"
        if durations:   # built from the settings, so the length a lab plans for is the one that runs
            exps = build_experiments(e.name, _settings(e.name, None))
            where += f"; {len(exps)} run(s), {_duration(catalog.series_duration_s(exps))} in all"
        lines.append(f"  {e.name}: {e.description} ({where})")
    lines.append("backends:")
    lines += [f"  {b.name}: {b.description}"
              for b in registry.BACKENDS.values()]
    lines.append("road_test controllers:")
    lines += [f"  {c.name}: {c.description}" for c in registry.CONTROLLERS.values()]
    lines.append("parameters (--parameters):")
    lines += [f"  {p.name}: {p.description}" for p in registry.PARAMETERS.values()]
    return "\n".join(lines)


def _simulated_dry_run(name: str, config: Path | None, parameters: str, out: Path | None = None) -> list[str]:
    """Predict the series on the linear model with ``parameters``; print what it predicts, return the warnings.

    The settings are checked first, then ``out`` (when given), so that neither a bad value nor a bad
    folder waits for the prediction.
    """
    exps = build_experiments(name, _settings(name, config))
    if out is not None:
        _precheck_out(out)
    params = nominal_params(parameters)
    cfg = standin.rig_config(params)
    report = catalog.linear_dry_run(exps, params, stroke_m=cfg.stroke_m, force_limit_N=cfg.force_limit_N)
    print(f"dry run on the linear model ({parameters} parameters): {len(exps)} run(s), "
          f"{_duration(catalog.series_duration_s(exps))} of samples; predicted peak |deflection| "
          f"{report['deflection_peak_m']:.4g} m (stroke ±{cfg.stroke_m:g} m), peak force "
          f"{report['force_peak_N']:.4g} N (limit {cfg.force_limit_N:g} N)", file=sys.stderr)
    for w in report["warnings"]:
        print(f"qcar: warning: {w}", file=sys.stderr)
    return report["warnings"]


class _HelpFormatter(argparse.RawDescriptionHelpFormatter, argparse.ArgumentDefaultsHelpFormatter):
    """The listing in the epilog kept as written, and every option's default shown (unless it is none or a flag)."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        if action.default in (None, False):
            return action.help
        return super()._get_help_string(action)


def _quiet_broken_pipe() -> None:
    # The reader (| head) has gone: point stdout at /dev/null so that the interpreter's final flush is quiet.
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m qcar``: parse the command line and run ``list``, ``run``, ``conformance``, ``emulate`` or ``montecarlo``.

    Errors are printed to stderr as one line, not raised.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after the program name; None: ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit status: 0 done, 2 bad input or a refused dry run, 3 a
        hardware run stopped (link, rig fault, safety limit), 130 an emergency
        stop, 141 the output's reader went away (``| head``).

    Raises
    ------
    CliError
        On bad options (caught here and reported with status 2).
    """
    try:
        status = _main(argv)
        sys.stdout.flush()
    except BrokenPipeError:
        _quiet_broken_pipe()
        return 141      # as a shell reports a command stopped by SIGPIPE
    return status


def _main(argv: Sequence[str] | None) -> int:
    ap = argparse.ArgumentParser(prog="qcar", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=_listing())
    sub = ap.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="list experiments (with their runs and duration), backends, controllers, parameters")
    run_doc = run_help()
    r = sub.add_parser("run", help="run an experiment on a backend and record it", description=run_doc,
                       formatter_class=_HelpFormatter, epilog=_listing())
    r.add_argument("experiment", choices=registry.EXPERIMENTS.names(), help="what to run (see the list below)")
    r.add_argument("--backend", default="mujoco", choices=registry.BACKENDS.names(), help="where to run it")
    r.add_argument("--config", type=Path, default=None,
                   help="YAML mapping overriding some of the experiment's settings (the accepted keys are the ones its "
                        "params.yaml section's constructor reads; an unknown key is refused with the list)")
    r.add_argument("--out", type=Path, default=None,
                   help="recording folder, must not exist (default: recordings/<experiment>-<backend>-<UTC time>)")
    r.add_argument("--parameters", default="tuned", choices=PARAMETERS,
                   help="the rig's physical parameters for a simulated backend: "
                        + "; ".join(f"{p.name}: {p.description}" for p in registry.PARAMETERS.values()))
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    r.add_argument("--rig-config", type=Path, default=None,
                   help="hardware: the rig configuration (see src/qcar/hardware/rig.example.yaml)")
    r.add_argument("--dry-run-only", action="store_true",
                   help="checks and the dry run on the linear model only: nothing is simulated or sent to a rig")
    r.add_argument("--controller-file", type=Path, default=None,
                   help="hardware road_test: a validated controller file (YAML/npz)")
    e = sub.add_parser("emulate", help="serve the rig protocol on loopback with the MuJoCo rig behind it")
    e.add_argument("--rig-config", type=Path, required=True)
    e.add_argument("--speed", type=float, help="override emulator.speed (1 real time, 0 lockstep)")
    e.add_argument("--port", type=int, help="override emulator.port")
    e.add_argument("--faults", type=Path, help="YAML of qcar.hardware.faults.FaultConfig fields")
    e.add_argument("--sessions", type=int, help="exit after this many sessions")
    e.add_argument("--log", type=Path, help="write the session logs (timing, counters) to this JSON file at exit")
    c = sub.add_parser("conformance", help="drive a rig target through the protocol's obligations (pass/fail table)")
    c.add_argument("--rig-config", type=Path, required=True, help="the rig configuration (target address, rate)")
    c.add_argument("--force-N", dest="force_N", type=float,
                   help="test force [N] (default 1 N, at most a tenth of the force limit)")
    c.add_argument("--force-tolerance-N", dest="force_tolerance_N", type=float,
                   help="allowed difference of the echoed force [N] (default 1e-6)")
    c.add_argument("--json", type=Path, help="also write the report to this JSON file")
    c.add_argument("--fault-session", dest="fault_session", action="store_true",
                   help="also run the session in which the target raises a rig fault (needs a target that can "
                        "inject one, as the emulator and the C reference target can), to check that it latches")
    m = sub.add_parser("montecarlo", help="the road tests over draws of the uncertainty description, on Dask")
    m.add_argument("--case", default="fitted", choices=("tuned", "fitted"),
                   help="nominal of the uncertainty description (qcar.repro.montecarlo.CASES)")
    m.add_argument("--path", default="linear", choices=("linear", "mujoco"))
    m.add_argument("--draws", type=int, default=500)
    m.add_argument("--chunk", type=int, default=125, help="draws per Dask task")
    m.add_argument("--workers", type=int, default=2, help="worker processes of the local cluster")
    m.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://host:8786 "
                                       "(default: Dask's scheduler-address configuration, else a local cluster)")
    m.add_argument("--seed", type=int, help="study seed (default: params.yaml montecarlo_roadtests.study_seed)")
    m.add_argument("--duration-s", dest="duration_s", type=float, help="keep the first seconds of each road")
    m.add_argument("--out", type=Path, help="parent of the study folder (default build/montecarlo)")
    m.add_argument("--worst", type=int, default=2, help="worst runs saved as recordings")
    m.add_argument("--no-progress", action="store_true")
    args = ap.parse_args(argv)
    if args.command == "list":
        try:
            print(_listing(durations=True))
        except (CliError, registry.RegistryError, experiment.ExperimentError) as exc:
            print(f"qcar: error: {exc}", file=sys.stderr)
            return 2
        return 0
    if args.command == "montecarlo":
        from qcar.sim import study

        try:
            return montecarlo(args)
        except (CliError, study.StudyError, results.ParamsError) as exc:
            print(f"qcar: error: {exc}", file=sys.stderr)
            return 2
    from qcar.hardware import backend as hw_backend, config as hw_config, controllers, faults, safety, transport

    bad_input = (CliError, registry.RegistryError, experiment.ExperimentError, rig.RigConfigError, recording.RecordingError,
                 hw_config.RigFileError, controllers.ControllerFileError, safety.SafetyConfigError,
                 faults.FaultConfigError)
    try:
        if args.command == "conformance":
            from qcar.hardware import conformance

            return conformance.main_conformance(args)
        if args.command == "emulate":
            return emulate(args.rig_config, args.speed, args.faults, args.port, args.sessions, args.log)
        if not registry.BACKENDS[args.backend].simulated:
            if args.rig_config is None:
                raise CliError("--backend hardware needs --rig-config (see src/qcar/hardware/rig.example.yaml)")
            if args.parameters != "tuned":
                raise CliError("--parameters: the hardware backend is the rig itself; the dry run's nominal model "
                               "is the rig config's dry_run.parameters")
            run_hardware(args.experiment, args.config, args.out, args.rig_config, args.dry_run_only,
                         args.controller_file, progress=not args.no_progress)
        else:
            for opt in ("rig_config", "controller_file"):
                if getattr(args, opt) is not None:
                    raise CliError(f"--{opt.replace('_', '-')} is for --backend hardware only")
            _simulated_dry_run(args.experiment, args.config, args.parameters,
                               None if args.dry_run_only else args.out)
            if args.dry_run_only:
                return 0
            run(args.experiment, args.backend, args.config, args.out, args.parameters, progress=not args.no_progress)
    except bad_input as exc:
        print(f"qcar: error: {exc}", file=sys.stderr)
        return 2
    except safety.DryRunRefused as exc:
        print(f"qcar: refused: {exc}", file=sys.stderr)
        return 2
    except (hw_backend.HardwareError, safety.SafetyStop, experiment.LimitExceeded, transport.TransportError) as exc:
        print(f"qcar: hardware run stopped: {exc} (samples so far are kept, recording marked aborted)",
              file=sys.stderr)
        return 3
    except safety.EmergencyStopped as exc:
        print(f"qcar: {exc}; ramped to zero and stopped (samples so far are kept, recording marked aborted)",
              file=sys.stderr)
        return 130
    return 0


def run_help() -> str:
    """The description of ``run --help``: what the command does, with the defaults it runs on.

    Returns
    -------
    str
        Paragraphs of plain text.
    """
    default = registry.PARAMETERS["tuned"]
    return ("Run an experiment on a backend and write it as recordings under --out (never overwritten).\n\n"
            "The settings are those of the experiment's params.yaml section, with --config overriding some; every "
            "value is checked first, and a bad one is one line naming the key (exit status 2).  A simulated series "
            "is first predicted on the linear model (printed; a warning names a run past the rig's stroke or force "
            "limit); --dry-run-only stops there.  On --backend hardware every experiment is dry-run and checked "
            "before anything is sent (--rig-config is required).\n\n"
            f"By default a simulated rig has the '{default.name}' parameters: {default.description}.  "
            "--parameters mathematical runs Appendix A's plant (e.g. with the Appendix A controller: "
            "a --config with 'controller: appendix_a'), --parameters fitted the Table 4.1 fit.")


if __name__ == "__main__":
    sys.exit(main())
