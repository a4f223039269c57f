"""Command line: run any of the thesis's experiments on any backend and record it.

Usage::

    python -m qcar list
    python -m qcar run sine_test --backend mujoco
    python -m qcar run step --backend linear --config my_step.yaml --out recordings/step1
    python -m qcar run road_test --backend mujoco --config road.yaml   # controller: appendix_b
    python -m qcar emulate --rig-config src/qcar/hardware/rig.example.yaml          # a loopback rig
    python -m qcar run step --backend hardware --rig-config rig.yaml [--dry-run-only]
    python -m qcar run road_test --backend hardware --rig-config rig.yaml --controller-file K.yaml

The experiment's settings default to its ``params.yaml`` section (see
:data:`DEFAULTS`); ``--config`` is a YAML mapping that overrides some of them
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
emergency stop.  ``emulate`` serves the rig protocol on loopback with the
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

from qcar.sim import backends, catalog, experiment, recording, rig, runner
from qcar.sim.controller import DiscreteController

from qcar.science import models

from qcar.repro import paths, results, standin

DEFAULTS = {
    "sine_test": "fig_4_6_sine_test_rig",
    "step": "fig_4_5_transient_response",
    "sine_sum": "sine_sum",
    "road_test": "fig_5_3_road_profiles",
}
BACKENDS = ("linear", "mujoco", "mujoco_servo_road", "hardware")
SIMULATED = BACKENDS[:3]
CONTROLLERS = {"none": None, "appendix_a": models.appendix_a_controller, "appendix_b": models.appendix_b_controller,
               "appendix_c": models.appendix_c_controller}


class CliError(ValueError):
    """Bad command-line input (the message names the option or config key)."""


def _settings(name: str, config: Path | None) -> dict[str, Any]:
    section = dict(results.params(DEFAULTS[name]))
    if name == "road_test":
        section.update(profile=1, controller="none")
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
    """The experiment(s) ``name`` with settings ``s``."""
    if name == "sine_test":
        return catalog.sine_test(amplitude_m=s["amplitude_m"], sample_rate_Hz=s["sample_rate_Hz"], seed=s["seed"],
                                 frequencies_rad_s=s.get("frequencies_rad_s"))
    if name == "step":
        return [catalog.step(amplitude_m=s["amplitude_m"], start_s=s["start_s"], duration_s=s["duration_s"],
                             sample_rate_Hz=s["sample_rate_Hz"], hold_s=s.get("hold_s"), seed=s["seed"],
                             rise_s=s.get("rise_s", 0.0))]
    if name == "sine_sum":
        return [catalog.sine_sum_from(s, s["seed"])]
    if name == "road_test":
        if s["profile"] not in (1, 2):
            raise CliError(f"road_test: 'profile' must be 1 or 2, got {s['profile']!r}")
        if s["controller"] not in CONTROLLERS:
            raise CliError(f"road_test: 'controller' must be one of {sorted(CONTROLLERS)}, got {s['controller']!r}")
        road, info = catalog.road_profiles(duration_s=s["duration_s"], sample_rate_Hz=s["sample_rate_Hz"],
                                           seeds=tuple(s["seeds"]), band_rad_s=tuple(s["band_rad_s"]),
                                           peak_m=s["peak_m"])[s["profile"] - 1]
        make = CONTROLLERS[s["controller"]]
        ctrl = None if make is None else DiscreteController.from_continuous(make(), 1.0 / s["sample_rate_Hz"])
        return [catalog.road_test(road, sample_rate_Hz=s["sample_rate_Hz"], controller=ctrl,
                                  name=f"road_test_profile{s['profile']}_{s['controller']}",
                                  meta={"road": info, "controller": s["controller"]})]
    raise CliError(f"unknown experiment {name!r}; expected one of {list(DEFAULTS)}")


def make_backend(name: str, parameters: str) -> backends.LinearBackend | backends.MujocoBackend:
    if parameters == "tuned":
        params = models.QuarterCarParams.tuned()
    elif parameters == "fitted":
        try:
            params = standin.fitted_params()
        except FileNotFoundError as exc:
            raise CliError(f"--parameters fitted: {exc}") from None
    else:
        raise CliError(f"--parameters must be 'tuned' or 'fitted', got {parameters!r}")
    cfg = standin.rig_config(params)
    sensors = standin.sensors()
    if name == "linear":
        return backends.LinearBackend.from_params(params, cfg.force_limit_N, sensors=sensors)
    if name == "mujoco":
        return backends.MujocoBackend(cfg, sensors=sensors)
    if name == "mujoco_servo_road":
        return backends.MujocoBackend(cfg.with_road("servo"), sensors=sensors)
    raise CliError(f"--backend must be one of {SIMULATED} (hardware runs through run_hardware), got {name!r}")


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
                          hw_cfg: Any) -> list[experiment.Experiment]:
    from qcar.hardware import controllers

    exps = build_experiments(name, settings)
    if controller_file is None:
        return exps
    if name != "road_test":
        raise CliError(f"--controller-file: only road_test runs a controller, not {name}")
    if settings.get("controller", "none") != "none":
        raise CliError("--controller-file and the config key 'controller' both name a controller; give one")
    K, report = controllers.load(controller_file, 1.0 / settings["sample_rate_Hz"], hw_cfg.nominal_params())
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
    """``run <experiment> --backend hardware``: checks and dry runs first, then each experiment on the rig."""
    from qcar.hardware import backend as hw_backend, config as hw_config, safety, transport

    hw_cfg = hw_config.load(rig_config)
    settings = _settings(name, config)
    exps = _hardware_experiments(name, settings, controller_file, hw_cfg)
    checks = [hw_backend.preflight(e, hw_cfg) for e in exps]   # raises before anything is sent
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
    link = transport.UdpTransport(hw_cfg.host_bind, peer=hw_cfg.rig_address, allow_remote=hw_cfg.allow_remote)
    with link, safety.EmergencyStop() as estop:
        for exp in exps:
            bar = runner.progress_bar(exp.n_samples, progress, exp.name)
            try:
                recs.append(hw_backend.run_experiment(
                    exp, hw_cfg, out / exp.name, transport=link, progress=_live(bar) if progress else None,
                    estop=estop, extra_meta={"settings": settings, "parameters": hw_cfg.dry_run_parameters}))
            finally:
                bar.close()
    print(f"{len(recs)} recording(s) in {out}")
    print(_summary(recs))
    for r in recs[:6]:
        c = r.meta["backend"]["counts"]
        print(f"  {r.meta['experiment']['name']}: lost {c['lost_samples']}, late {c['late_commands_reported']}, "
              f"skipped {c['skipped_commands']}, malformed {c['malformed']}, stale {c['stale_session']}")
    return recs


def emulate(rig_config: Path, speed: float | None, faults: Path | None, port: int | None, sessions: int | None,
            log: Path | None) -> int:
    """``emulate``: serve the rig protocol with the MuJoCo rig until Ctrl-C (or ``sessions`` sessions)."""
    from qcar.hardware import config as hw_config, emulator, faults as hw_faults, transport

    cfg = hw_config.load(rig_config)
    e = cfg.emulator
    params = models.QuarterCarParams.tuned() if e.parameters == "tuned" else standin.fitted_params()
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


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="qcar", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="list experiments and backends")
    r = sub.add_parser("run", help="run an experiment on a backend and record it")
    r.add_argument("experiment", choices=list(DEFAULTS))
    r.add_argument("--backend", default="mujoco", choices=BACKENDS)
    r.add_argument("--config", type=Path, help="YAML overriding the experiment's params.yaml settings")
    r.add_argument("--out", type=Path, help="recording folder (must not exist)")
    r.add_argument("--parameters", default="tuned", choices=("tuned", "fitted"))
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
    args = ap.parse_args(argv)
    if args.command == "list":
        print("experiments:", ", ".join(f"{k} (defaults: params.yaml {v})" for k, v in DEFAULTS.items()))
        print("backends:", ", ".join(BACKENDS))
        print("road_test controllers:", ", ".join(CONTROLLERS))
        return 0
    from qcar.hardware import backend as hw_backend, config as hw_config, controllers, faults, safety, transport

    bad_input = (CliError, experiment.ExperimentError, rig.RigConfigError, recording.RecordingError,
                 hw_config.RigFileError, controllers.ControllerFileError, safety.SafetyConfigError,
                 faults.FaultConfigError)
    try:
        if args.command == "emulate":
            return emulate(args.rig_config, args.speed, args.faults, args.port, args.sessions, args.log)
        if args.backend == "hardware":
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
