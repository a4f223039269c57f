"""Reading and writing the pipeline's result files, deterministically.

Result files are JSON with sorted keys and floats rounded to 10 significant
digits, so that last-bit differences between BLAS builds do not change the
bytes DVC hashes.  Infinite values are written as the string ``"inf"`` (strict
JSON has no infinity); NaN is refused, since a NaN result is a bug.

Every output is written aside and renamed into place (:func:`output_file`);
inside a DVC stage the renames wait for the stage's process to end without an
error (:func:`hold_outputs`), so a failed stage leaves the committed outputs
as they were.  ``params.yaml`` is read through :func:`params`, which checks
the whole file against :data:`PARAMS_SCHEMA` first.
"""

from __future__ import annotations

import atexit
import contextlib
import itertools
import json
import math
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterator

import numpy as np
import yaml

from qcar.repro import paths

__all__ = ["SIGNIFICANT_DIGITS", "PARAM_HOOKS", "PARAMS_SCHEMA", "ONE_LINE_ERRORS", "ParamsError", "Spec", "StageError",
           "as_float", "check_params", "current", "hold_outputs", "markdown_table", "note_param_read", "output_file",
           "params", "read_json", "write_bytes", "write_json", "write_text"]

SIGNIFICANT_DIGITS = 10

#: Called with every ``params.yaml`` key path read (a section, or ``""`` for
#: the whole file).  Empty except while :mod:`qcar.repro.pipeline` records a
#: pipeline stage's reads, from which the stage's DVC ``params:`` are written.
PARAM_HOOKS: list[Callable[[str], None]] = []


def note_param_read(path: str) -> None:
    """Tell the recorders in :data:`PARAM_HOOKS` that ``params.yaml``'s ``path`` was read.

    For readers that take ``params.yaml`` apart themselves (the report's
    ``params:`` placeholders) rather than through :func:`params`.

    Parameters
    ----------
    path : str
        Dotted key path into ``params.yaml`` (``""``: the whole file).
    """
    for hook in PARAM_HOOKS:
        hook(path)


def _clean(obj: Any, where: str = "$") -> Any:
    if isinstance(obj, dict):
        return {str(k): _clean(v, f"{where}.{k}") for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v, f"{where}[{i}]") for i, v in enumerate(obj)]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist(), where)
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        x = float(obj)
        if math.isnan(x):
            raise ValueError(f"refusing to write NaN at {where}")
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return float(f"{x:.{SIGNIFICANT_DIGITS}g}")
    if isinstance(obj, complex):
        raise TypeError(f"complex value at {where}: store real and imaginary parts separately")
    return obj


def write_json(path: Path, payload: dict[str, Any]) -> Path:
    """Write ``payload`` as stable JSON (sorted keys, 10 significant digits, ``"inf"``), creating the folder.

    Parameters
    ----------
    path : Path
        The file to write.
    payload : dict
        The content: nested dicts, lists, numbers (NumPy ones too), strings, booleans, None.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ValueError
        If the payload holds a NaN (the message names where).
    TypeError
        If it holds a complex number (raised while cleaning the payload).
    """
    text = json.dumps(_clean(payload), indent=2, sort_keys=True, ensure_ascii=False) + "\n"
    return write_bytes(path, text.encode("utf-8"))


def read_json(path: Path) -> dict[str, Any]:
    """Read a result file written by :func:`write_json`.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    dict
        Its content (infinities stay the strings ``"inf"``/``"-inf"``; see :func:`as_float`).
    """
    with open(current(path), encoding="utf-8") as fh:
        return json.load(fh)


def write_text(path: Path, text: str) -> Path:
    """Write a text result (Markdown table) with exactly one trailing newline, creating the folder.

    Parameters
    ----------
    path : Path
        The file to write.
    text : str
        The text.

    Returns
    -------
    Path
        ``path``.
    """
    return write_bytes(path, (text.rstrip("\n") + "\n").encode("utf-8"))


def as_float(x: Any) -> float:
    """Inverse of the JSON encoding for numbers (``"inf"`` -> ``math.inf``).

    Parameters
    ----------
    x : Any
        A number, or ``"inf"``/``"-inf"``, or anything :class:`float` accepts.

    Returns
    -------
    float
        The number.
    """
    if isinstance(x, str) and x in ("inf", "-inf"):
        return math.inf if x == "inf" else -math.inf
    return float(x)


# ---------------------------------------------------------------------------
# params.yaml: its schema, checked whenever it is read


class ParamsError(ValueError):
    """``params.yaml`` does not fit :data:`PARAMS_SCHEMA` (the one-line message names ``section.key``)."""


@dataclass(frozen=True)
class Spec:
    """What one ``params.yaml`` key must hold.

    Attributes
    ----------
    expected : str
        The requirement in words, for messages ("a number > 0").
    test : callable
        Returns whether a value meets it.
    optional : bool
        Whether the key may be absent (the code reading it has a default).
    """

    expected: str
    test: Callable[[Any], bool]
    optional: bool = False


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _bounds_text(lo: float | None, hi: float | None, lo_open: bool) -> str:
    parts = []
    if lo is not None:
        parts.append(f"{'>' if lo_open else '≥'} {lo:g}")
    if hi is not None:
        parts.append(f"≤ {hi:g}")
    return (" " + " and ".join(parts)) if parts else ""


def _in_bounds(x: float, lo: float | None, hi: float | None, lo_open: bool) -> bool:
    return ((lo is None or (x > lo if lo_open else x >= lo)) and (hi is None or x <= hi))


def _number(lo: float | None = None, hi: float | None = None, lo_open: bool = False, optional: bool = False) -> Spec:
    return Spec(f"a number{_bounds_text(lo, hi, lo_open)}",
                lambda x: _is_number(x) and _in_bounds(float(x), lo, hi, lo_open), optional)


def _positive(optional: bool = False) -> Spec:
    return _number(0.0, lo_open=True, optional=optional)


def _integer(lo: int | None = None) -> Spec:
    return Spec(f"an integer{_bounds_text(lo, None, False)}",
                lambda x: isinstance(x, int) and not isinstance(x, bool) and (lo is None or x >= lo))


def _text(*choices: str) -> Spec:
    if choices:
        return Spec(f"one of {list(choices)}", lambda x: isinstance(x, str) and x in choices)
    return Spec("a non-empty string", lambda x: isinstance(x, str) and x != "")


def _numbers(length: int | None = None, lo: float | None = None, lo_open: bool = False, integer: bool = False,
             increasing: bool = False, optional: bool = False) -> Spec:
    what = "integers" if integer else "numbers"
    size = f"{length} " if length else "non-empty list of "
    order = ", increasing" if increasing else ""
    expected = (f"a list of {size}{what}{_bounds_text(lo, None, lo_open)}{order}" if length
                else f"a {size}{what}{_bounds_text(lo, None, lo_open)}{order}")

    def test(x: Any) -> bool:
        if not isinstance(x, list) or not x or (length is not None and len(x) != length):
            return False
        item = (lambda v: isinstance(v, int) and not isinstance(v, bool)) if integer else _is_number
        if not all(item(v) and _in_bounds(float(v), lo, None, lo_open) for v in x):
            return False
        return not increasing or all(a < b for a, b in zip(x, x[1:]))
    return Spec(expected, test, optional)


_SEED = _integer(0)
_COUNT = _integer(1)
_RATE = _positive()
_BAND = _numbers(2, 0.0, lo_open=True, increasing=True)

#: The schema of ``params.yaml``, the one place that says what it may hold:
#: each section's keys (a nested dict is a nested mapping) and what each must
#: hold.  :func:`params` checks the whole file against it on every read, so an
#: unknown key, a missing one, a string for a number or an empty list stops a
#: stage with one line naming ``section.key``; a key added to params.yaml is
#: added here too.
PARAMS_SCHEMA: dict[str, dict[str, Any]] = {
    "fig_4_6_sine_test": {"w_min_rad_s": _positive(), "w_max_rad_s": _positive(), "n_points": _integer(2),
                          "low_end_fraction": _number(0.0, 1.0, lo_open=True)},
    "fig_4_7_bode_tuned": {"w_min_rad_s": _number(0.0), "w_max_rad_s": _positive(), "n_points": _integer(2)},
    "app_c_filter": {"f_min_Hz": _positive(), "f_max_Hz": _positive(), "n_points": _integer(2)},
    "rig": {"parameters": _text("tuned_section_4_3_2"), "force_limit": _text("continuous", "peak"),
            "stroke_m": _positive(), "timestep_s": _positive(), "integrator": _text(),
            "gravity_m_s2": _number(0.0, optional=True), "frictionloss_N": _number(0.0),
            "servo_road": {"plate_mass_kg": _positive(), "kp_N_m": _positive(), "kv_N_s_m": _number(0.0),
                           "force_limit_N": _positive()}},
    "sensors": {"noise_std": {"road_displacement_m": _number(0.0), "suspension_deflection_m": _number(0.0),
                              "body_displacement_m": _number(0.0), "body_acceleration_m_s2": _number(0.0)},
                "quantum": {"road_displacement_m": _number(0.0), "suspension_deflection_m": _number(0.0),
                            "body_displacement_m": _number(0.0)}},
    "mjcf_quarter_car": {"check_duration_s": _positive(), "check_sample_rate_Hz": _RATE, "check_seed": _SEED,
                         "check_n_sines": _COUNT, "check_band_rad_s": _BAND, "check_road_peak_m": _positive(),
                         "check_force_peak_N": _positive(), "linearization_step": _positive()},
    "fig_rig": {"width_px": _COUNT, "height_px": _COUNT, "camera": _text()},
    "sine_test": {"amplitude_m": _positive(), "sample_rate_Hz": _RATE, "seed": _SEED,
                  "frequencies_rad_s": _numbers(lo=0.0, lo_open=True, optional=True),
                  "fit_grid": _numbers(lo=0.0, lo_open=True)},
    "step_test": {"amplitude_m": _number(), "start_s": _number(0.0), "duration_s": _positive(),
                  "sample_rate_Hz": _RATE, "seed": _SEED, "hold_s": _positive(optional=True),
                  "rise_s": _number(0.0, optional=True), "zeta_range_sigmas": _positive(), "zeta_mc_samples": _COUNT},
    "road_test": {"duration_s": _positive(), "sample_rate_Hz": _RATE, "seeds": _numbers(2, 0, integer=True),
                  "band_rad_s": _BAND, "peak_m": _positive(),
                  "iso_8608": {"road_class": _text(*"ABCDEFGH"), "speed_m_s": _positive(), "seed": _SEED,
                               "n_waves": _COUNT}},
    "sine_sum": {"duration_s": _positive(), "sample_rate_Hz": _RATE, "seed": _SEED, "n_sines": _COUNT,
                 "band_rad_s": _BAND, "road_peak_m": _positive(), "force_peak_N": _positive()},
    "tab_5_synthesis": {"eps": _numbers(lo=0.0, lo_open=True), "slicot_eps": _positive(),
                        "lmi_bounds": _numbers(lo=0.0, lo_open=True), "cpu_limit_s": _positive(),
                        "range_samples": _COUNT, "range_samples_tied": _COUNT, "range_fd_step": _positive(),
                        "first_order_max_mismatch": _positive(), "region_samples": _COUNT,
                        "hinfsyn_tolgam": _positive()},
    "fig_5_22_to_5_27_real_system": {"eps_u": _positive(), "eps_y": _positive(), "sweep_w_min_rad_s": _positive(),
                                     "sweep_w_max_rad_s": _positive(), "sweep_n": _integer(2),
                                     "sweep_n_fine": _integer(2), "sweep_amplitude_m": _positive(),
                                     "sweep_settle_s": _number(0.0), "seed": _SEED},
    "tab_6_2_controller_comparison": {"a_ref_m_s2": _positive(), "eps_u": _positive(), "eps_y": _positive(),
                                      "low_order_sacrifice_rel": _number(0.0, 1.0),
                                      "meaningful_reduction_rel": _number(0.0, 1.0)},
    "identification": {"duration_s": _positive(), "sample_rate_Hz": _RATE, "seed_identification": _SEED,
                       "seed_validation": _SEED, "n_sines": _COUNT, "band_rad_s": _BAND, "road_peak_m": _positive(),
                       "force_peak_N": _positive(), "decimate": _COUNT, "order": _COUNT,
                       "error_band_points": _integer(2), "horizon": _COUNT, "welch_segment_s": _positive(),
                       "welch_min_coherence": _number(0.0, 1.0), "oe_nfev_per_parameter": _COUNT,
                       "plot_from_s": _number(0.0), "plot_span_s": _positive()},
    "eq_2_13_to_4_40_formulas": {"generic": {"m_s": _positive(), "m_u": _positive(), "k_s": _positive(),
                                             "k_t": _positive(), "c": _number(0.0)},
                                 "finite_difference_step": _positive(), "r_grid": _numbers(lo=0.0, lo_open=True),
                                 "zetas": _numbers(lo=0.0), "r_above": _numbers(lo=0.0, lo_open=True)},
    "n4sid_implementation_choice": {"duration_s": _positive(), "sample_rate_Hz": _RATE, "decimate": _COUNT,
                                    "seed_identification": _SEED, "seed_validation": _SEED, "n_sines": _COUNT,
                                    "band_rad_s": _BAND, "road_peak_m": _positive(), "force_peak_N": _positive(),
                                    "error_band_points": _integer(2), "horizon": _COUNT, "order": _COUNT},
    "eq_5_21_to_5_30_synthesis_formulas": {"eps": _positive(), "gamma_min": _positive(), "gamma_max": _positive(),
                                           "n_grid": _integer(2), "rtol": _positive(), "margin": _number(0.0),
                                           "test_zeta": _number(0.0, 0.7071, lo_open=True),
                                           "test_wn_rad_s": _positive(), "bisection_eps": _positive()},
    "eq_2_8_to_2_26_formulas": {"amplitude_m": _positive(), "infinity_factor": _positive()},
    "fig_2_4_amplitude_peaks": {"zetas": _numbers(lo=0.0), "r_max": _positive(), "n_points": _integer(2),
                                "y_max": _positive()},
    "fig_2_5_suspension_peaks": {"w_min_rad_s": _positive(), "w_max_rad_s": _positive(), "n_points": _integer(2)},
    "fig_4_11_sine_sum_inputs": {"plot_span_s": _positive()},
    "tab_4_1_phase": {"w_min_rad_s": _positive(), "w_max_rad_s": _positive(), "n_points": _integer(2)},
    "app_b_controller_realisability": {"noise_sigmas": _positive()},
    "eq_4_24_vs_4_28_dissipation": {"grid_k_s_N_m": _numbers(3, 0.0, lo_open=True),
                                    "grid_k_t_N_m": _numbers(3, 0.0, lo_open=True)},
    "uncertainty": {"box_sigmas": _positive()},
    "montecarlo_roadtests": {"study_seed": _SEED, "linear_draws": _COUNT, "linear_chunk": _COUNT,
                             "mujoco_draws": _COUNT, "mujoco_chunk": _COUNT, "mujoco_duration_s": _positive(),
                             "workers": _COUNT, "worst_recordings": _integer(0)},
    "robustness_mu": {"n_frequencies": _integer(2), "search_limit": _positive(), "lmi_points": _integer(0),
                      "search_starts": _integer(1), "seed": _SEED, "worst_case_starts": _integer(1),
                      "bracket_rtol": _number(0.0), "growth_factor": _number(1.0, lo_open=True),
                      "max_tail_s": _positive(), "beyond_scales": _numbers(lo=1.0, lo_open=True, increasing=True),
                      "confirmation_road_scale": _positive(), "linear_range_m": _positive(),
                      "resolution_floor_m": _positive(), "envelope_window_s": _positive(),
                      "growth_rate_rtol": _positive(), "unconstrained_force_limit_N": _positive(),
                      "unconstrained_stroke_m": _positive(), "sine_amplitude_m": _positive(),
                      "sine_settle_s": _number(0.0), "settle_time_constants": _positive(),
                      "sine_settle_max_s": _positive()},
}


def _shown(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _hint(value: Any) -> str:
    # YAML 1.1 reads an exponent without a decimal point (1e-5) as text.
    if isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return ""
        return " (YAML reads it as text: write it with a decimal point and a signed exponent, e.g. 1.0e-5)"
    return ""


def check_params(data: Any, schema: dict[str, Any] | None = None, where: str = "") -> None:
    """Check ``params.yaml``'s content against :data:`PARAMS_SCHEMA`.

    Parameters
    ----------
    data : Any
        The parsed file (or, in the recursion, one of its mappings).
    schema : dict, optional
        The schema of ``data`` (:data:`PARAMS_SCHEMA` when None).
    where : str
        The dotted path of ``data`` in the file (``""`` at the top).

    Raises
    ------
    ParamsError
        At the first key (sections and keys in sorted order) that is unknown,
        missing or holds the wrong kind of value; the one-line message names
        ``section.key``, what it holds and what was expected (for an unknown
        key, the keys its mapping accepts).
    """
    schema = PARAMS_SCHEMA if schema is None else schema
    label = where or "the file"
    if not isinstance(data, dict):
        raise ParamsError(f"params.yaml: {label} is {_shown(data)}; expected a mapping of keys "
                          f"{sorted(schema)}")
    for key in sorted(data, key=str):
        if key not in schema:
            section = f"section {where!r}" if where else "the file"
            raise ParamsError(f"params.yaml: {where + '.' if where else ''}{key} is not a known key; {section} "
                              f"accepts: {', '.join(sorted(schema))}")
    for key in sorted(schema):
        spec, path = schema[key], f"{where}.{key}" if where else key
        if key not in data:
            if isinstance(spec, Spec) and spec.optional:
                continue
            expected = "a mapping" if isinstance(spec, dict) else spec.expected
            raise ParamsError(f"params.yaml: {path} is missing; expected {expected}")
        value = data[key]
        if isinstance(spec, dict):
            check_params(value, spec, path)
        elif not spec.test(value):
            held = "an empty list" if value == [] else _shown(value)
            raise ParamsError(f"params.yaml: {path} is {held}; expected {spec.expected}{_hint(value)}")


def params(section: str | None = None) -> dict[str, Any]:
    """The pipeline parameters from ``params.yaml`` (one section, or all), checked against :data:`PARAMS_SCHEMA`.

    The whole file is checked on every read, so a stage cannot run on a file
    another stage would refuse.

    Parameters
    ----------
    section : str, optional
        The top-level section (all of the file when None).

    Returns
    -------
    dict
        The section's (or the file's) content.

    Raises
    ------
    ParamsError
        If the file does not parse as YAML, does not fit the schema (see
        :func:`check_params`), or has no such section (the message lists
        those it has).
    """
    note_param_read(section or "")
    text = paths.PARAMS.read_text(encoding="utf-8")
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ParamsError(f"params.yaml: not valid YAML ({' '.join(str(exc).split())})") from None
    check_params(data)
    if section is None:
        return data
    if section not in data:
        raise ParamsError(f"params.yaml has no section {section!r}; sections: {sorted(data)}")
    return data[section]


# ---------------------------------------------------------------------------
# writing outputs: atomically, and inside a pipeline stage only once it has succeeded


class StageError(RuntimeError):
    """A stage cannot produce its outputs (the one-line message says why); nothing is written."""


#: Errors whose message is the whole story (bad input named by its field): a
#: failed stage prints them as one line, without a traceback.
ONE_LINE_ERRORS: tuple[type[BaseException], ...] = (ParamsError, StageError)


@dataclass
class _Pending:
    stage: str | None = None
    files: dict[Path, Path] = field(default_factory=dict)     # final path -> its new content, written aside
    failed: bool = False
    reported: bool = False


_PENDING = _Pending()
_KEPT = "nothing written: the outputs of its last successful run are in place"


_WRITES = itertools.count()


def _aside(path: Path) -> Path:
    # Hidden, in the same folder (so the rename is atomic), the suffix kept (writers pick the format by
    # it), one per write (a failed rewrite must not remove the pending content of an earlier write).
    return path.with_name(f".{path.stem}.{os.getpid()}-{next(_WRITES)}.partial{path.suffix}")


@contextlib.contextmanager
def output_file(path: Path) -> Iterator[Path]:
    """A file name to write ``path``'s new content to, put in place atomically.

    Outside a pipeline stage the file is renamed over ``path`` when the block
    ends without an exception.  Inside one (after :func:`hold_outputs`) it is
    kept aside until the stage's process ends successfully, so a stage that
    fails leaves every output of its last successful run as it was.  On an
    exception the file is removed.

    Parameters
    ----------
    path : Path
        The output (its folder is created).

    Yields
    ------
    Path
        Where to write the content (same folder and suffix as ``path``).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = _aside(path)
    try:
        yield tmp
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    if _PENDING.stage is not None:
        earlier = _PENDING.files.get(path)
        _PENDING.files[path] = tmp
        if earlier is not None:
            earlier.unlink(missing_ok=True)
    else:
        os.replace(tmp, path)


def write_bytes(path: Path, data: bytes) -> Path:
    """Write an output's bytes through :func:`output_file` (atomically; in a stage, at its successful end).

    Parameters
    ----------
    path : Path
        The file to write (its folder is created).
    data : bytes
        The content.

    Returns
    -------
    Path
        ``path``.
    """
    with output_file(path) as tmp:
        tmp.write_bytes(data)
    return path


def current(path: Path) -> Path:
    """Where ``path``'s latest content is: its pending new version inside a stage, else ``path``.

    Parameters
    ----------
    path : Path
        An output.

    Returns
    -------
    Path
        The file to read.
    """
    return _PENDING.files.get(Path(path), Path(path))


def hold_outputs(stage: str) -> None:
    """Hold this process's outputs until it ends, then put them all in place, or none if it failed.

    Called when :mod:`qcar.repro` is imported inside a DVC stage (before the
    stage's reads are recorded, so that their file is held too).  DVC declares
    the outputs ``persist: true`` (:mod:`qcar.repro.pipeline`), so it no longer
    deletes them before the stage runs; with this, a failed stage changes none
    of the committed outputs.  An exception that ends the process marks the
    stage failed (errors of :data:`ONE_LINE_ERRORS` are printed as one line);
    a stage that ends with ``SystemExit`` is not seen as failed, so stage code
    raises :class:`StageError` instead.

    Parameters
    ----------
    stage : str
        The stage's DVC name.
    """
    if _PENDING.stage is not None:
        return
    _PENDING.stage = stage
    previous = sys.excepthook

    def hook(exc_type: type[BaseException], exc: BaseException, tb: Any) -> None:
        _PENDING.failed = True
        if issubclass(exc_type, ONE_LINE_ERRORS) or _is_recording_error(exc_type):
            print(f"{stage}: {exc} ({_KEPT})", file=sys.stderr)
            _PENDING.reported = True
        else:
            previous(exc_type, exc, tb)

    sys.excepthook = hook
    atexit.register(_settle)


def _is_recording_error(exc_type: type[BaseException]) -> bool:
    # qcar.sim.recording's error, by name: importing qcar.sim here would load it into every stage.
    return any(c.__name__ == "RecordingError" and c.__module__ == "qcar.sim.recording" for c in exc_type.__mro__)


def _settle() -> None:
    files, _PENDING.files = dict(_PENDING.files), {}
    if _PENDING.failed:
        for tmp in files.values():
            tmp.unlink(missing_ok=True)
        if not _PENDING.reported:
            print(f"{_PENDING.stage}: failed ({_KEPT})", file=sys.stderr)
        return
    for path, tmp in sorted(files.items()):
        os.replace(tmp, path)


def markdown_table(header: list[str], rows: list[list[Any]]) -> str:
    """A GitHub-flavoured Markdown table.

    Parameters
    ----------
    header : list of str
        Column titles (``|`` escaped).
    rows : list of list
        Cells; floats are written with 6 significant digits (∞ for infinities),
        anything else with ``str`` and ``|`` escaped.

    Returns
    -------
    str
        The table, without a trailing newline.
    """
    def fmt(v: Any) -> str:
        if isinstance(v, float):
            return "∞" if math.isinf(v) else f"{v:.6g}"
        return str(v).replace("|", "\\|")
    lines = ["| " + " | ".join(fmt(h) for h in header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(fmt(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)
