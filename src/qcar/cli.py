"""Command line: run any of the thesis's experiments on any backend and record it.

Usage::

    python -m qcar list
    python -m qcar run sine_test --backend mujoco
    python -m qcar run step --backend linear --config my_step.yaml --out recordings/step1
    python -m qcar run road_test --backend mujoco --config road.yaml   # controller: appendix_b

The experiment's settings default to its ``params.yaml`` section (see
:data:`DEFAULTS`); ``--config`` is a YAML mapping that overrides some of them
(unknown keys are refused).  ``--parameters`` picks the rig's physical
parameters: ``tuned`` (§4.3.2) or ``fitted`` (the Table 4.1 fit of the
``fig_4_6_sine_test_rig`` stage).  Every run is written as a recording
(:mod:`qcar.recording`) under ``--out``, which must not exist yet.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import sys
from pathlib import Path
from typing import Any, Sequence

import yaml

from . import catalog, experiment, models, paths, recording, results, rig, standin

DEFAULTS = {
    "sine_test": "fig_4_6_sine_test_rig",
    "step": "fig_4_5_transient_response",
    "sine_sum": "sine_sum",
    "road_test": "fig_5_3_road_profiles",
}
BACKENDS = ("linear", "mujoco", "mujoco_servo_road")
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
                             sample_rate_Hz=s["sample_rate_Hz"], hold_s=s.get("hold_s"), seed=s["seed"])]
    if name == "sine_sum":
        return [catalog.sine_sum(duration_s=s["duration_s"], sample_rate_Hz=s["sample_rate_Hz"], seed=s["seed"],
                                 n_sines=s["n_sines"], band_rad_s=tuple(s["band_rad_s"]), road_peak_m=s["road_peak_m"],
                                 force_peak_N=s["force_peak_N"])]
    if name == "road_test":
        if s["profile"] not in (1, 2):
            raise CliError(f"road_test: 'profile' must be 1 or 2, got {s['profile']!r}")
        if s["controller"] not in CONTROLLERS:
            raise CliError(f"road_test: 'controller' must be one of {sorted(CONTROLLERS)}, got {s['controller']!r}")
        road, info = catalog.road_profiles(duration_s=s["duration_s"], sample_rate_Hz=s["sample_rate_Hz"],
                                           seeds=tuple(s["seeds"]), band_rad_s=tuple(s["band_rad_s"]),
                                           peak_m=s["peak_m"])[s["profile"] - 1]
        make = CONTROLLERS[s["controller"]]
        ctrl = None if make is None else experiment.DiscreteController.from_continuous(make(), 1.0 / s["sample_rate_Hz"])
        return [catalog.road_test(road, sample_rate_Hz=s["sample_rate_Hz"], controller=ctrl,
                                  name=f"road_test_profile{s['profile']}_{s['controller']}",
                                  meta={"road": info, "controller": s["controller"]})]
    raise CliError(f"unknown experiment {name!r}; expected one of {list(DEFAULTS)}")


def make_backend(name: str, parameters: str) -> experiment.LinearBackend | experiment.MujocoBackend:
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
        return experiment.LinearBackend.from_params(params, cfg.force_limit_N, sensors=sensors)
    if name == "mujoco":
        return experiment.MujocoBackend(cfg, sensors=sensors)
    if name == "mujoco_servo_road":
        return experiment.MujocoBackend(cfg.with_road("servo"), sensors=sensors)
    raise CliError(f"--backend must be one of {BACKENDS}, got {name!r}")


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
    recs = experiment.run_many(exps, backend, progress=progress)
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
    args = ap.parse_args(argv)
    if args.command == "list":
        print("experiments:", ", ".join(f"{k} (defaults: params.yaml {v})" for k, v in DEFAULTS.items()))
        print("backends:", ", ".join(BACKENDS))
        print("road_test controllers:", ", ".join(CONTROLLERS))
        return 0
    try:
        run(args.experiment, args.backend, args.config, args.out, args.parameters, progress=not args.no_progress)
    except (CliError, experiment.ExperimentError, rig.RigConfigError, recording.RecordingError) as exc:
        print(f"qcar: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
