"""Hardware recordings are picked up by the analysis stages, and nothing else is passed off as measured."""

from __future__ import annotations

import numpy as np
import pytest

from qcar.sim import backends, catalog, recording, runner

from qcar.repro import datasource

from qcar.science import models


def _write(folder, backend_name: str, status: str = "complete", seed: int = 0, lose: int | None = None,
           unmeasured: str | None = None, rate: float = 200.0) -> None:
    exp = catalog.sine_sum(duration_s=1.0, sample_rate_Hz=rate, seed=seed, n_sines=5, band_rad_s=(2.0, 50.0),
                           road_peak_m=0.005, force_peak_N=10.0)
    rec = runner.run(exp, backends.LinearBackend.from_params(models.QuarterCarParams.tuned(), 137.0))
    meta = dict(rec.meta, backend={"backend": backend_name},
                target={"name": "lab rig", "emulated": False, "capabilities": [], "protocol_version": "1.1"})
    if lose is not None:
        rec.signals[models.ACCELERATION][lose] = np.nan
    if unmeasured is not None:
        rec.signals[unmeasured][:] = np.nan
    w = recording.Writer(folder, list(rec.signals), meta)
    w.append(rec.time_s, rec.signals)
    w.close(status, None if status == "complete" else "watchdog: no measurement for 0.05 s")


def test_no_recordings_falls_back_to_the_simulation_and_says_so(tmp_path):
    got = datasource.measured("sine_sum", lambda: ["simulated"], root=tmp_path)
    assert got.kind == "mujoco" and got.recordings == ["simulated"] and "stand-in" in got.label


def test_hardware_recordings_are_used_in_folder_order(tmp_path):
    _write(tmp_path / "sine_sum" / "b_validation", "hardware", seed=2)
    _write(tmp_path / "sine_sum" / "a_identification", "hardware", seed=1)
    got = datasource.measured("sine_sum", lambda: pytest.fail("must not simulate"), minimum=2, root=tmp_path)
    assert got.kind == "hardware" and len(got.recordings) == 2
    assert [f.rsplit("/", 1)[-1] for f in got.folders] == ["a_identification", "b_validation"]
    assert got.recordings[0].meta["experiment"]["seed"] == 1
    assert np.isfinite(got.recordings[1].signals[models.ACCELERATION]).all()


@pytest.mark.parametrize("backend, status, match", [("mujoco", "complete", "backend.backend"),
                                                     ("hardware", "aborted", "status")])
def test_simulated_or_aborted_runs_among_the_lab_data_are_refused(tmp_path, backend, status, match):
    _write(tmp_path / "sine_sum" / "run1", "hardware")
    _write(tmp_path / "sine_sum" / "run2", backend, status)
    with pytest.raises(recording.RecordingError, match=match):
        datasource.measured("sine_sum", lambda: [], root=tmp_path)


def test_too_few_recordings_for_the_stage_is_an_error_naming_the_folder(tmp_path):
    _write(tmp_path / "sine_sum" / "only", "hardware")
    with pytest.raises(recording.RecordingError, match="needs 2"):
        datasource.measured("sine_sum", lambda: [], minimum=2, root=tmp_path)


def test_a_record_with_samples_lost_on_the_link_is_refused(tmp_path):
    _write(tmp_path / "sine_sum" / "run1", "hardware", lose=17)
    with pytest.raises(recording.RecordingError, match="1 sample"):
        datasource.hardware_recordings("sine_sum", root=tmp_path)


def test_a_sensor_the_rig_lacks_is_allowed_unless_the_stage_needs_it(tmp_path):
    _write(tmp_path / "sine_sum" / "run1", "hardware", unmeasured=models.BODY_DISPLACEMENT)
    got = datasource.measured("sine_sum", lambda: [], root=tmp_path, signals=(models.ACCELERATION,))
    assert got.kind == "hardware"
    with pytest.raises(recording.RecordingError, match="did not measure"):
        datasource.measured("sine_sum", lambda: [], root=tmp_path, signals=(models.BODY_DISPLACEMENT,))


def test_a_recording_of_another_experiment_or_rate_is_refused(tmp_path):
    _write(tmp_path / "sine_test" / "run1", "hardware")          # a sine sum filed as a sine test
    with pytest.raises(recording.RecordingError, match="experiment.inputs.kind"):
        datasource.hardware_recordings("sine_test", root=tmp_path)
    _write(tmp_path / "sine_sum" / "a", "hardware")
    _write(tmp_path / "sine_sum" / "b", "hardware", rate=400.0)
    with pytest.raises(recording.RecordingError, match="different sample rates"):
        datasource.hardware_recordings("sine_sum", root=tmp_path)
