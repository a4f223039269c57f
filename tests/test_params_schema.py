"""params.yaml is checked against one schema whenever it is read: one line naming ``section.key``."""

from __future__ import annotations

import copy

import pytest
import yaml

from qcar.repro import paths, results

COMMITTED = yaml.safe_load(paths.PARAMS.read_text(encoding="utf-8"))


@pytest.fixture
def params_file(tmp_path, monkeypatch):
    """Write a changed copy of the committed params.yaml and point the reader at it."""
    def write(change) -> None:
        data = copy.deepcopy(COMMITTED)
        change(data)
        path = tmp_path / "params.yaml"
        path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
        monkeypatch.setattr(paths, "PARAMS", path)
    return write


def refused(section: str | None = None) -> str:
    with pytest.raises(results.ParamsError) as info:
        results.params(section)
    message = str(info.value)
    assert "\n" not in message
    return message


def _leaves(schema, where=""):
    for key, spec in schema.items():
        path = f"{where}.{key}" if where else key
        if isinstance(spec, dict):
            yield from _leaves(spec, path)
        else:
            yield path, spec


def test_the_committed_file_fits_the_schema_and_the_schema_has_no_stale_key():
    results.check_params(COMMITTED)
    for path, spec in _leaves(results.PARAMS_SCHEMA):
        node = COMMITTED
        for part in path.split("."):
            node = node.get(part) if isinstance(node, dict) else None
        assert node is not None or spec.optional, f"{path}: in the schema as required but not in params.yaml"


@pytest.mark.parametrize("path, spec", list(_leaves(results.PARAMS_SCHEMA)))
def test_every_key_refuses_a_value_of_the_wrong_kind(path, spec):
    for wrong in (None, [], {"a": 1}, True):
        assert not spec.test(wrong), f"{path} accepts {wrong!r}"
    if not spec.expected.startswith(("a non-empty string", "one of")):
        assert not spec.test("abc"), path


def test_an_unknown_key_lists_the_keys_the_section_accepts(params_file):
    params_file(lambda d: d["rig"].update(timestep=0.002))
    assert refused("rig") == ("params.yaml: rig.timestep is not a known key; section 'rig' accepts: force_limit, "
                              "frictionloss_N, gravity_m_s2, integrator, parameters, servo_road, stroke_m, timestep_s")


def test_an_unknown_key_in_another_section_stops_every_read(params_file):
    params_file(lambda d: d["rig"]["servo_road"].update(kd_N_s_m=3.0))
    assert refused("sine_test") == ("params.yaml: rig.servo_road.kd_N_s_m is not a known key; section "
                                    "'rig.servo_road' accepts: force_limit_N, kp_N_m, kv_N_s_m, plate_mass_kg")


def test_an_unknown_section_is_refused(params_file):
    params_file(lambda d: d.update(fig_9_9={"n_points": 3}))
    assert refused().startswith("params.yaml: fig_9_9 is not a known key; the file accepts: app_b_controller_")


def test_a_string_for_a_number(params_file):
    params_file(lambda d: d["sine_test"].update(amplitude_m="abc"))
    assert refused("sine_test") == "params.yaml: sine_test.amplitude_m is 'abc'; expected a number > 0"


def test_an_exponent_yaml_reads_as_text_gets_a_hint(params_file):
    params_file(lambda d: d["mjcf_quarter_car"].update(linearization_step="1e-5"))
    assert refused() == ("params.yaml: mjcf_quarter_car.linearization_step is '1e-5'; expected a number > 0 (YAML "
                         "reads it as text: write it with a decimal point and a signed exponent, e.g. 1.0e-5)")


def test_a_missing_key(params_file):
    params_file(lambda d: d["fig_4_6_sine_test"].pop("n_points"))
    assert refused("fig_4_6_sine_test") == "params.yaml: fig_4_6_sine_test.n_points is missing; expected an integer ≥ 2"


def test_a_missing_optional_key_is_fine(params_file):
    params_file(lambda d: d["rig"].pop("gravity_m_s2"))
    assert "gravity_m_s2" not in results.params("rig")


def test_an_empty_list(params_file):
    params_file(lambda d: d["sine_test"].update(fit_grid=[]))
    assert refused("sine_test") == ("params.yaml: sine_test.fit_grid is an empty list; expected a non-empty list of "
                                    "numbers > 0")


@pytest.mark.parametrize("section, key, value, expected", [
    ("road_test", "seeds", [1], "a list of 2 integers ≥ 0"),
    ("sine_sum", "band_rad_s", [150.0, 1.0], "a list of 2 numbers > 0, increasing"),
    ("identification", "order", 4.0, "an integer ≥ 1"),
    ("rig", "force_limit", "huge", "one of ['continuous', 'peak']"),
    ("sine_sum", "sample_rate_Hz", 0.0, "a number > 0"),
    ("sine_test", "seed", -1, "an integer ≥ 0"),
])
def test_values_out_of_their_kind(params_file, section, key, value, expected):
    params_file(lambda d: d[section].update({key: value}))
    assert refused(section) == f"params.yaml: {section}.{key} is {value!r}; expected {expected}"


def test_a_section_the_file_lacks_is_a_params_error(params_file):
    params_file(lambda d: None)
    assert refused("nope").startswith("params.yaml has no section 'nope'; sections: ['app_b_controller_")


def test_a_yaml_syntax_error_is_one_line(tmp_path, monkeypatch):
    path = tmp_path / "params.yaml"
    path.write_text("rig:\n  stroke_m: [0.05\n", encoding="utf-8")
    monkeypatch.setattr(paths, "PARAMS", path)
    assert refused("rig").startswith("params.yaml: not valid YAML (")
