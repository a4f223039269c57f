"""Bad command-line and settings input: one line naming the key and what was expected, exit 2, nothing touched."""

from __future__ import annotations

import math
import subprocess
import sys

import control as ct
import numpy as np
import pytest

from qcar import cli

from qcar.science import models, norms, plant, synthesis

from qcar.sim import catalog, registry


def _run(tmp_path, experiment: str, config: str, *extra: str) -> list[str]:
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text(config)
    return ["run", experiment, "--backend", "linear", "--config", str(cfg), "--out", str(tmp_path / "out"),
            "--no-progress", *extra]


@pytest.fixture
def earlier(tmp_path):
    """An --out folder holding an earlier recording, which no refusal may touch."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "samples.csv").write_text("time_s\n0\n")
    return out


BAD = [
    ("sine_test", "amplitude_m: abc\n", "amplitude_m: expected a finite number > 0 [m], got 'abc'"),
    ("sine_test", "seed: abc\n",
     "seed: expected an integer >= 0 (a seed of numpy.random.default_rng), got 'abc'"),
    ("step", "seed: -1\n", "seed: expected an integer >= 0 (a seed of numpy.random.default_rng), got -1"),
    ("sine_test", "sample_rate_Hz: 0\n", "sample_rate_Hz: expected a finite number > 0 [Hz], got 0"),
    ("step", "duration_s: 0\n", "duration_s: expected a finite number > 0 [s], got 0"),
    ("sine_test", "frequencies_rad_s: []\n",
     "frequencies_rad_s: expected a non-empty list of frequencies > 0 [rad/s] (omit it for the 48 of Table 4.1), "
     "got []"),
    ("step", "start_s: 13.0\n",
     "start_s: the step at 13 s (rise 0 s) must be over before the run ends at duration_s = 12 s; "
     "expected start_s + rise_s < duration_s"),
    ("sine_test", "sample_rate_Hz: 1e9\n",
     "sample_rate_Hz: expected a finite number > 0 [Hz], got the text '1e9' (YAML reads an exponent without a dot "
     "and a sign as text: write 1.0e+9)"),
]


@pytest.mark.parametrize("experiment, config, message", BAD, ids=[c.strip() for _, c, _ in BAD])
def test_a_bad_setting_is_one_line_naming_it_and_the_earlier_recording_is_untouched(tmp_path, capsys, earlier,
                                                                                     experiment, config, message):
    before = {p.name: p.read_bytes() for p in earlier.iterdir()}
    assert cli.main(_run(tmp_path, experiment, config)) == 2
    err = capsys.readouterr().err
    assert err == f"qcar: error: --config {tmp_path / 'cfg.yaml'}: {message}\n"
    assert {p.name: p.read_bytes() for p in earlier.iterdir()} == before


def test_a_sample_rate_whose_series_would_not_fit_is_bounded_before_any_allocation(tmp_path, capsys):
    # 1e9 Hz x 240 runs x 9 s: the run used to ask numpy for 149 GiB.
    assert cli.main(_run(tmp_path, "sine_test", "sample_rate_Hz: 1.0e+9\n")) == 2
    err = capsys.readouterr().err
    n = 1e9 * 9.0 * 240
    assert err == (f"qcar: error: --config {tmp_path / 'cfg.yaml'}: sample_rate_Hz: 1e+09 Hz for 240 run(s) of 9 s is "
                   f"{n:.3g} samples, above the bound of {catalog.MAX_SERIES_SAMPLES:.3g} (about 1.9 GB in memory); "
                   "lower the sample rate or the duration\n")
    assert not (tmp_path / "out").exists()


def test_unknown_and_fitting_keys_are_refused_with_the_accepted_ones(tmp_path, capsys):
    accepted = registry.EXPERIMENTS["sine_test"].accepted()
    assert "fit_grid" not in accepted and "frequencies_rad_s" in accepted
    for key in ("fit_grid", "timestep"):
        assert cli.main(_run(tmp_path, "sine_test", f"{key}: [1.0]\n")) == 2
        assert capsys.readouterr().err == (f"qcar: error: --config {tmp_path / 'cfg.yaml'}: unknown key(s) ['{key}'] "
                                           f"for sine_test; accepted: {accepted}\n")


def test_every_accepted_key_is_read_by_its_constructor():
    # Each accepted key, set to an invalid value, must be refused naming it: so none is accepted and then ignored.
    from qcar.repro import results

    for entry in registry.EXPERIMENTS.values():
        base = dict({k: v for k, v in results.params(entry.section).items() if k in entry.settings},
                    **entry.extra_settings)
        for key in entry.accepted():
            with pytest.raises(catalog.SettingsError) as info:
                entry.build(dict(base, **{key: "not a value"}))
            assert info.value.keys[0] == key, (entry.name, key)


def test_frequencies_shorten_the_sine_test(tmp_path, capsys):
    assert cli.main(_run(tmp_path, "sine_test", "frequencies_rad_s: [4.0, 20.0]\n", "--dry-run-only")) == 0
    err = capsys.readouterr().err
    assert "10 run(s), 1.5 min of samples" in err and not (tmp_path / "out").exists()


def test_an_amplitude_past_the_stroke_is_warned_by_a_linear_dry_run(tmp_path, capsys):
    assert cli.main(_run(tmp_path, "step", "amplitude_m: 5.0\n", "--dry-run-only")) == 0
    err = capsys.readouterr().err.splitlines()
    warning = [line for line in err if line.startswith("qcar: warning:")]
    assert len(warning) == 1 and "exceeds the rig's ±0.05 m stroke" in warning[0]
    # The predicted peak is the step response's: independent check on the passive linear model.
    p = models.QuarterCarParams.tuned()
    sys_ = models.physical_model(p, active=False, outputs=[models.DEFLECTION])
    t = np.arange(12000) / 1000.0
    y = ct.forced_response(ct.c2d(sys_, 1e-3, "zoh"), T=t, U=np.where(t >= 0.5, 5.0, 0.0)).outputs
    peak = float(np.max(np.abs(y)))
    assert f"predicted peak |deflection| {peak:.4g} m (step)" in warning[0]
    assert cli.main(_run(tmp_path, "step", "amplitude_m: 0.01\n", "--dry-run-only")) == 0
    assert "warning" not in capsys.readouterr().err


def test_the_mathematical_parameters_reproduce_appendix_a_to_its_printed_digits():
    p = cli.nominal_params("mathematical")
    built, printed = models.physical_model(p), models.appendix_a()
    A, Ap = np.asarray(built.A), np.asarray(printed.A)
    # 333.3 and -2333.3 are printed to one decimal: half a unit in the last digit.
    assert np.all(np.abs(A - Ap) <= 0.05 + 1e-12)
    assert np.asarray(built.B)[3, 0] == pytest.approx(np.asarray(printed.B)[3, 0])
    assert set(cli.PARAMETERS) == set(registry.PARAMETERS.names()) >= {"tuned", "mathematical", "fitted"}


def test_run_help_shows_the_defaults_and_says_the_default_parameters_are_the_tuned_ones(capsys):
    with pytest.raises(SystemExit):
        cli.main(["run", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "(default: mujoco)" in out and "(default: tuned)" in out
    assert "By default a simulated rig has the 'tuned' parameters" in out and "not physical" in out
    for p in registry.PARAMETERS.values():
        assert f"{p.name}: {p.description}" in out


@pytest.mark.parametrize("command", ["list", "run"])
def test_a_closed_pipe_ends_quietly(tmp_path, command):
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text("duration_s: 1.0\n")
    args = ["list"] if command == "list" else ["run", "step", "--backend", "linear", "--config", str(cfg),
                                               "--out", str(tmp_path / "out"), "--no-progress"]
    proc = subprocess.Popen([sys.executable, "-m", "qcar", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    proc.stdout.close()     # the reader has gone, as after `| head -1`
    err = proc.stderr.read()
    rc = proc.wait()
    assert "Traceback" not in err and "BrokenPipeError" not in err
    assert rc == 141
    if command == "run":    # the summary could not be printed, the recording is whole
        from qcar.sim import recording

        assert len(recording.read(tmp_path / "out" / "step")) == 1000


def test_the_listing_gives_each_experiments_runs_and_duration(capsys):
    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    runs = catalog.sine_test_from({"amplitude_m": 0.005, "sample_rate_Hz": 1000.0, "seed": 1})
    minutes = len(runs) * runs[0].duration_s / 60
    assert f"{len(runs)} run(s), {minutes:.3g} min in all" in out


def test_the_readme_states_the_sine_test_duration_the_experiments_give():
    from qcar.repro import paths

    runs = cli.build_experiments("sine_test", cli._settings("sine_test", None))
    minutes = catalog.series_duration_s(runs) / 60
    for doc in ("README.md", "src/qcar/hardware/README.md"):
        text = " ".join((paths.ROOT / doc).read_text(encoding="utf-8").split())
        assert f"{len(runs)} runs of {runs[0].duration_s:g} s" in text and f"{minutes:.0f} min" in text, doc


def test_series_duration_adds_the_per_run_overhead():
    runs = catalog.sine_test(amplitude_m=0.005, sample_rate_Hz=1000.0, seed=1, frequencies_rad_s=[5.0])
    assert catalog.series_duration_s(runs, per_run_s=2.0) == pytest.approx(5 * (9.0 + 2.0))
    with pytest.raises(catalog.SettingsError, match=r"^per_run_s: expected a finite number >= 0 \[s\], got -1"):
        catalog.series_duration_s(runs, per_run_s=-1)


def test_a_time_vector_past_the_sample_bound_is_refused_not_allocated():
    from qcar.sim import signals

    with pytest.raises(signals.SignalError, match="above the bound"):
        signals.time_vector(1e4, 1e9)


@pytest.mark.parametrize("matrix, value", [("B", math.inf), ("A", math.nan)])
def test_a_non_finite_plant_entry_is_named_before_any_rank_test(matrix, value):
    m = models.appendix_b()
    mats = {k: np.array(getattr(m, k), dtype=float) for k in "ABCD"}
    mats[matrix][3, 1] = value
    bad = ct.ss(mats["A"], mats["B"], mats["C"], mats["D"], inputs=m.input_labels, outputs=m.output_labels)
    P = ct.ss(*(mats[k] for k in "ABCD"))
    want = rf"P: {matrix}\[3, 1\] is {value}; every entry of a state-space matrix must be finite"
    with pytest.raises(plant.NonFiniteModelError, match=want):
        synthesis.check_assumptions(P, 1, 1)
    with pytest.raises(plant.NonFiniteModelError, match=rf"{matrix}\[3, 1\] is {value}"):
        plant.generalized_plant(bad)
    with pytest.raises(plant.NonFiniteModelError, match=rf"^CL: {matrix}\[3, 1\]"):
        norms.hinf_norm(P, what="CL")


def test_the_details_page_lists_exactly_the_registered_parameters():
    from qcar.repro import paths

    text = (paths.ROOT / "paper" / "DETAILS.md").read_text(encoding="utf-8")
    block = text[text.index("| parameters (`--parameters`) | what |"):].split("\n\n")[0].splitlines()[2:]
    rows = [[c.strip() for c in row.strip("|").split("|")] for row in block]
    assert rows == [[f"`{p.name}`", p.description] for p in registry.PARAMETERS.values()]


def test_an_experiment_refuses_a_seed_numpy_would_refuse_later():
    from qcar.sim import experiment

    for seed in (-1, 1.5, True):
        with pytest.raises(experiment.ExperimentError, match=rf"^Experiment.seed must be an integer >= 0 .*got {seed!r}$"):
            experiment.Experiment("x", 1000.0, road_m=np.zeros(10), seed=seed)


def test_the_hardware_dry_run_says_how_long_the_series_takes_on_the_rig(tmp_path, capsys):
    from qcar.hardware import config

    cfg = tmp_path / "cfg.yaml"
    cfg.write_text("frequencies_rad_s: [3.0, 6.0]\n")
    assert cli.main(["run", "sine_test", "--backend", "hardware", "--rig-config", str(config.EXAMPLE_PATH),
                     "--config", str(cfg), "--dry-run-only", "--no-progress"]) == 0
    ramp_out_s = config.load(config.EXAMPLE_PATH).safety.ramp_out_s
    seconds = 2 * 5 * (9.0 + ramp_out_s)        # two frequencies, five repeats of 9 s, each with its ramp-out
    assert f"  time on the rig: 10 run(s), {seconds / 60:.3g} min with the ramp-outs" in capsys.readouterr().out
