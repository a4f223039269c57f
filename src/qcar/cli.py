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

Experiments, backends and road-test controllers are those of the registries
of :mod:`qcar.sim.registry` (``python -m qcar list`` prints them).  The
experiment's settings default to its ``params.yaml`` section (named in its
registry entry); ``--config`` is a YAML mapping that overrides some of them
(unknown keys are refused).  ``--parameters`` picks the rig's physical
parameters: ``tuned`` (§4.3.2) or ``fitted`` (the Table 4.1 fit of the
``fig_4_6_sine_test_rig`` stage).  Every run is written as a recording
(:mod:`qcar.sim.recording`) under ``--out``, which must not exist yet.

``--backend hardware`` runs on a rig through :mod:`qcar.hardware` (the rig
configuration ``--rig-config`` gives its address, sample rate and safety
limits): every controller is validated and every experiment is dry-run on the
linear model first, and nothing is sent to the rig unless all pass;
``--dry-run-only`` stops there.  Each experiment is streamed to its
recording as it runs; Ctrl-C (or q, space, Esc on a terminal) is an
emergency stop.  ``conformance`` drives a rig target through the obligations
of the protocol document and prints a pass/fail table
(:mod:`qcar.hardware.conformance`).  ``emulate`` serves the rig protocol on loopback with the
MuJoCo rig behind it (see ``src/qcar/hardware/README.md``).
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime as _dt
import json
import sys
from pathlib import Path
from typing import Any, Sequence

import yaml

from qcar.sim import backends, catalog, experiment, recording, registry, rig, runner

from qcar.science import models

from qcar.repro import paths, results, standin

__all__ = ["CliError", "nominal_params", "build_experiments", "make_backend", "run", "run_hardware", "emulate",
           "main"]

PARAMETERS = ("tuned", "fitted")


class CliError(ValueError):
    """Bad command-line input (the message names the option or config key)."""


def _settings(name: str, config: Path | None) -> dict[str, Any]:
    entry = registry.EXPERIMENTS[name]
    section = dict(results.params(entry.section))
    section.update(entry.extra_settings)
    if config is not None:
        try:
            override = yaml.safe_load(Path(config).read_text(encoding="utf-8")) or {}
        except (OSError, yaml.YAMLError) as exc:
            raise CliError(f"--config {config}: cannot read YAML ({exc})") from None
        if not isinstance(override, dict):
            raise CliError(f"--config {config}: expected a mapping of settings, got {type(override).__name__}")
        unknown = sorted(set(override) - set(section))
        if unknown:
            raise CliError(f"--config {config}: unknown key(s) {unknown} for {name}; known: {sorted(section)}")
        section.update(override)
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
    """
    return registry.EXPERIMENTS[name].build(s)


def nominal_params(parameters: str) -> models.QuarterCarParams:
    """The physical parameters named ``parameters``: ``tuned`` (§4.3.2) or ``fitted`` (the Table 4.1 fit).

    Parameters
    ----------
    parameters : str
        ``"tuned"`` or ``"fitted"``.

    Returns
    -------
    QuarterCarParams
        The parameters.

    Raises
    ------
    CliError
        If the name is neither, or the fit's results file is missing.
    """
    if parameters == "tuned":
        return models.QuarterCarParams.tuned()
    if parameters == "fitted":
        try:
            return standin.fitted_params()
        except FileNotFoundError as exc:
            raise CliError(f"--parameters fitted: {exc}") from None
    raise CliError(f"--parameters must be one of {list(PARAMETERS)}, got {parameters!r}")


def make_backend(name: str, parameters: str) -> backends.Backend:
    """A simulated backend of :data:`qcar.sim.registry.BACKENDS` with the project's rig and sensors.

    Parameters
    ----------
    name : str
        The backend's registered name.
    parameters : str
        ``"tuned"`` or ``"fitted"`` (see :func:`nominal_params`).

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


def run(name: str, backend_name: str, config: Path | None, out: Path | None, parameters: str,
        progress: bool = True) -> list[recording.Recording]:
    """``run <experiment> --backend <simulated>``: build, run, and write the recordings.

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
        ``"tuned"`` or ``"fitted"``.
    progress : bool
        Show a progress bar.

    Returns
    -------
    list of Recording
        The recordings, in run order.

    Raises
    ------
    CliError
        ``out`` exists (and, from the helpers, a bad ``--config``,
        ``--parameters`` or backend name).
    """
    settings = _settings(name, config)
    exps = build_experiments(name, settings)
    backend = make_backend(backend_name, parameters)
    if out is None:
        stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
        out = paths.ROOT / "recordings" / f"{name}-{backend_name}-{stamp}"
    if out.exists():
        raise CliError(f"--out {out}: exists; recordings are never overwritten")
    recs = runner.run_many(exps, backend, progress=progress)
    for exp, rec in zip(exps, recs):
        w = recording.Writer(out / exp.name, list(rec.signals), dict(rec.meta, settings=settings, parameters=parameters))
        w.append(rec.time_s, rec.signals)
        w.close("complete")
    print(f"{len(recs)} recording(s) in {out}")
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


def _listing() -> str:
    lines = ["experiments:"]
    lines += [f"  {e.name}: {e.description} (settings: params.yaml {e.section})" for e in registry.EXPERIMENTS.values()]
    lines.append("backends:")
    lines += [f"  {b.name}: {b.description}"
              for b in registry.BACKENDS.values()]
    lines.append("road_test controllers:")
    lines += [f"  {c.name}: {c.description}" for c in registry.CONTROLLERS.values()]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m qcar``: parse the command line and run ``list``, ``run``, ``conformance`` or ``emulate``.

    Errors are printed to stderr as one line, not raised.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after the program name; None: ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit status: 0 done, 2 bad input or a refused dry run, 3 a
        hardware run stopped (link, rig fault, safety limit), 130 an emergency stop.

    Raises
    ------
    CliError
        On bad options (caught here and reported with status 2).
    """
    ap = argparse.ArgumentParser(prog="qcar", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=_listing())
    sub = ap.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="list experiments, backends and road-test controllers")
    r = sub.add_parser("run", help="run an experiment on a backend and record it",
                       formatter_class=argparse.RawDescriptionHelpFormatter, epilog=_listing())
    r.add_argument("experiment", choices=registry.EXPERIMENTS.names())
    r.add_argument("--backend", default="mujoco", choices=registry.BACKENDS.names())
    r.add_argument("--config", type=Path, help="YAML overriding the experiment's params.yaml settings")
    r.add_argument("--out", type=Path, help="recording folder (must not exist)")
    r.add_argument("--parameters", default="tuned", choices=PARAMETERS)
    r.add_argument("--no-progress", action="store_true")
    r.add_argument("--rig-config", type=Path, help="hardware: the rig configuration (see src/qcar/hardware/rig.example.yaml)")
    r.add_argument("--dry-run-only", action="store_true", help="hardware: checks and dry run only, nothing sent")
    r.add_argument("--controller-file", type=Path, help="hardware road_test: a validated controller file (YAML/npz)")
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
    args = ap.parse_args(argv)
    if args.command == "list":
        print(_listing())
        return 0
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
            if args.dry_run_only:
                raise CliError("--dry-run-only is for --backend hardware only")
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


if __name__ == "__main__":
    sys.exit(main())
