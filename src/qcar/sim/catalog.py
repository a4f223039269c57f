"""The thesis's experiments as :class:`qcar.sim.experiment.Experiment` definitions.

Each factory takes the experiment's own settings as keyword arguments and
returns experiments that run unchanged on any backend; each experiment's
``params.yaml`` section has exactly one constructor taking the section
(:func:`sine_test_from`, :func:`step_test_from`, :func:`sine_sum_from`,
:func:`road_test_from`), which the pipeline stages and the command line
(through :data:`qcar.sim.registry.EXPERIMENTS`) both use.  Those constructors
check every setting they read before building anything and raise
:class:`SettingsError` naming the key and what was expected (a text for a
number, a negative seed, a sample rate whose runs would not fit in memory, a
step after the end of the run, an empty frequency list); the keys each reads
are in :data:`SETTINGS`.  Thesis numbers (the 48 frequencies, five repeats, 9 s, 20 sines,
4-5 cm) come from the transcription; the rest (amplitudes, sample rate,
seeds) are this replication's choices and live in ``params.yaml``.

Examples
--------
>>> from qcar.sim import catalog
>>> runs = catalog.sine_test(amplitude_m=0.01, sample_rate_Hz=1000.0, seed=1)
>>> len(runs), runs[0].duration_s, runs[0].meta["frequency_rad_s"]
(240, 9.0, 3.0)
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

from qcar.sim import experiment, signals
from qcar.sim.controller import DiscreteController

from qcar.science import models, thesis
from qcar.sim.experiment import Experiment, Limits

__all__ = ["SettingsError", "SETTINGS", "MAX_SERIES_SAMPLES", "series_duration_s", "linear_dry_run", "sine_test", "sine_test_from", "ratio_2norm", "sine_test_table", "steady_state_table", "step",
           "step_test_from", "sine_sum", "sine_sum_from", "road_profiles", "road_profiles_from", "road_test",
           "road_test_from"]

#: The settings each section constructor reads (optional ones included), by constructor name.
SETTINGS: dict[str, tuple[str, ...]] = {
    "sine_test_from": ("amplitude_m", "sample_rate_Hz", "seed", "frequencies_rad_s"),
    "step_test_from": ("amplitude_m", "start_s", "duration_s", "sample_rate_Hz", "seed", "hold_s", "rise_s"),
    "sine_sum_from": ("duration_s", "sample_rate_Hz", "seed", "n_sines", "band_rad_s", "road_peak_m", "force_peak_N"),
    "road_test_from": ("duration_s", "sample_rate_Hz", "seeds", "band_rad_s", "peak_m"),
}

#: Most samples a series of runs may have in all (:data:`qcar.sim.signals.MAX_SAMPLES`): the batch backends
#: hold the whole series' six float64 signals in memory.
MAX_SERIES_SAMPLES = signals.MAX_SAMPLES


class SettingsError(experiment.ExperimentError):
    """A setting of an experiment is missing or out of range.

    Parameters
    ----------
    key : str
        The setting's name (``params.yaml`` / ``--config`` key).
    expected : str
        What was expected and what was given.
    also : tuple of str
        Other settings the check involves (a step time against the run's duration).

    Attributes
    ----------
    keys : tuple of str
        ``key`` then ``also``, so that a caller can say where each came from.
    """

    def __init__(self, key: str, expected: str, also: tuple[str, ...] = ()) -> None:
        super().__init__(f"{key}: {expected}")
        self.keys = (key, *also)


def _shown(v: Any) -> str:
    # PyYAML reads 1e9 (no dot) as text: say so, it is the commonest surprise.
    if isinstance(v, str):
        try:
            float(v)
        except ValueError:
            return repr(v)
        return f"the text {v!r} (YAML reads an exponent without a dot and a sign as text: write 1.0e+9)"
    return repr(v)


def _get(s: Mapping[str, Any], key: str) -> Any:
    if key not in s:
        raise SettingsError(key, "missing (expected in the settings)")
    return s[key]


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def _number(s: Mapping[str, Any], key: str, *, minimum: float = 0.0, strict: bool = True, unit: str = "") -> float:
    v = _get(s, key)
    bound = f"{'>' if strict else '>='} {minimum:g}"
    if not _is_number(v) or not math.isfinite(v) or (v <= minimum if strict else v < minimum):
        raise SettingsError(key, f"expected a finite number {bound}{f' [{unit}]' if unit else ''}, got {_shown(v)}")
    return float(v)


def _seed(key: str, v: Any) -> int:
    if not isinstance(v, (int, np.integer)) or isinstance(v, (bool, np.bool_)) or v < 0:
        raise SettingsError(key, f"expected an integer >= 0 (a seed of numpy.random.default_rng), got {_shown(v)}")
    return int(v)


def _count(s: Mapping[str, Any], key: str) -> int:
    v = _get(s, key)
    if not isinstance(v, (int, np.integer)) or isinstance(v, (bool, np.bool_)) or v < 1:
        raise SettingsError(key, f"expected an integer >= 1, got {_shown(v)}")
    return int(v)


def _band_setting(s: Mapping[str, Any], key: str) -> None:
    v = _get(s, key)
    if (not isinstance(v, (list, tuple)) or len(v) != 2 or not all(_is_number(b) and math.isfinite(b) for b in v)
            or not 0 < v[0] < v[1]):
        raise SettingsError(key, f"expected [low, high] with 0 < low < high [rad/s], got {_shown(v)}")


def _sample_budget(sample_rate_Hz: float, duration_s: float, n_runs: int, timed: bool = True) -> None:
    also = ("duration_s",) if timed else ()
    n = sample_rate_Hz * duration_s
    if round(n) < 1:
        raise SettingsError("sample_rate_Hz", f"{sample_rate_Hz:g} Hz for {duration_s:g} s gives no sample", also)
    if n * n_runs > MAX_SERIES_SAMPLES:
        raise SettingsError("sample_rate_Hz", f"{sample_rate_Hz:g} Hz for {n_runs} run(s) of {duration_s:g} s is "
                                              f"{n * n_runs:.3g} samples, above the bound of {MAX_SERIES_SAMPLES:.3g} "
                                              f"(about {MAX_SERIES_SAMPLES * 48 / 1e9:.2g} GB in memory); "
                                              "lower the sample rate or the duration", also)


def series_duration_s(experiments: Sequence[Experiment], per_run_s: float = 0.0) -> float:
    """How long a series of experiments takes on a real-time backend: the runs' lengths plus ``per_run_s`` each.

    Parameters
    ----------
    experiments : sequence of Experiment
        The series, as built by the section constructors.
    per_run_s : float
        Time each run adds to its own length [s] (on a rig: handshake, ramp-out, stop), >= 0.

    Returns
    -------
    float
        The series' duration [s].

    Raises
    ------
    SettingsError
        If ``per_run_s`` is not a finite number >= 0.

    Examples
    --------
    >>> from qcar.sim import catalog
    >>> runs = catalog.sine_test(amplitude_m=0.005, sample_rate_Hz=1000.0, seed=1)
    >>> catalog.series_duration_s(runs) / 60       # 48 frequencies x 5 repeats x 9 s
    36.0
    """
    extra = _number({"per_run_s": per_run_s}, "per_run_s", strict=False, unit="s")
    return float(sum(e.duration_s + extra for e in experiments))


def _sine_test_design() -> tuple[list[float], int, float]:
    freqs = [float(w) for w in thesis.value("sine_test.table_4_1")["frequency_rad_s"]]
    return freqs, int(thesis.value("sine_test.repeats")), float(thesis.value("sine_test.duration_s"))


def sine_test(*, amplitude_m: float, sample_rate_Hz: float, seed: int,
              frequencies_rad_s: list[float] | None = None, limits: Limits | None = None) -> list[Experiment]:
    """§4.3.2: a road sine at each Table 4.1 frequency, five repeats of 9 s each (240 runs).

    Run r of frequency i has seed ``seed + 1000 i + r`` (sensor noise differs
    between repeats, as on the rig).

    Parameters
    ----------
    amplitude_m : float
        Road sine amplitude [m].
    sample_rate_Hz : float
        Sample rate.
    seed : int
        Base seed of the runs.
    frequencies_rad_s : list of float, optional
        Frequencies [rad/s] (the 48 of Table 4.1 if omitted).
    limits : Limits, optional
        Safety limits of every run.

    Returns
    -------
    list of Experiment
        The runs, frequency by frequency, repeats together.
    """
    freqs, repeats, duration = _sine_test_design()
    if frequencies_rad_s is not None:
        freqs = [float(w) for w in frequencies_rad_s]
    t = signals.time_vector(duration, sample_rate_Hz)
    runs = []
    for i, w in enumerate(freqs):
        road = signals.sine(t, amplitude_m, w)
        for r in range(repeats):
            runs.append(Experiment(
                name=f"sine_test_w{w:g}_r{r + 1}", sample_rate_Hz=float(sample_rate_Hz), road_m=road,
                seed=int(seed) + 1000 * i + r, limits=limits,
                meta={"kind": "sine_test", "frequency_rad_s": w, "repeat": r + 1, "amplitude_m": float(amplitude_m),
                      "source": "§4.3.2"}))
    return runs


def ratio_2norm(x_s: np.ndarray, x_r: np.ndarray) -> float:
    """The thesis's sine-test ratio ||x_s||_2 / ||x_r||_2 over the whole run (§4.3.2).

    Parameters
    ----------
    x_s : array
        Body displacement [m].
    x_r : array
        Road displacement [m].

    Returns
    -------
    float
        The ratio of the 2-norms.

    Raises
    ------
    ExperimentError
        If the road signal is all zero.
    """
    den = float(np.linalg.norm(x_r))
    if den == 0:
        raise experiment.ExperimentError("ratio_2norm: the road signal is all zero")
    return float(np.linalg.norm(x_s)) / den


def sine_test_table(recordings: list[Any], signal: str = "body_displacement_m",
                    road: str = "road_displacement_m") -> dict[str, list[float]]:
    """Mean, standard deviation and repeats of the ratio at each frequency, in run order.

    Parameters
    ----------
    recordings : list of Recording
        Sine-test recordings (their metadata name the frequency).
    signal : str
        The output signal of the ratio.
    road : str
        The road signal of the ratio.

    Returns
    -------
    dict of str to list
        ``frequency_rad_s``, ``ratio_mean``, ``ratio_std`` (over repeats), ``ratio_repeats``.
    """
    by_w: dict[float, list[float]] = {}
    for rec in recordings:
        w = rec.meta["experiment"]["inputs"]["frequency_rad_s"]
        by_w.setdefault(w, []).append(ratio_2norm(rec.signals[signal], rec.signals[road]))
    ws = list(by_w)
    return {"frequency_rad_s": ws, "ratio_mean": [float(np.mean(by_w[w])) for w in ws],
            "ratio_std": [float(np.std(by_w[w], ddof=1)) if len(by_w[w]) > 1 else 0.0 for w in ws],
            "ratio_repeats": [by_w[w] for w in ws]}


def steady_state_table(recordings: list[Any], settle_fraction: float = 0.5, signal: str = "body_displacement_m",
                       road: str = "road_displacement_m") -> dict[str, list[float]]:
    """What a careful experimenter adds to §4.3.2: the steady-state gain and phase at the excitation
    frequency, from a least-squares phasor fit over whole periods after ``settle_fraction`` of each
    run (transient removed), with the spread over repeats.

    Parameters
    ----------
    recordings : list of Recording
        Sine-test recordings (their metadata name the frequency).
    settle_fraction : float
        Fraction of each run discarded as transient.
    signal : str
        The output signal.
    road : str
        The road signal.

    Returns
    -------
    dict of str to list
        ``frequency_rad_s``, ``gain_mean``, ``gain_std`` and ``phase_deg_mean`` per frequency.
    """
    from qcar.sim.sweep import fit_phasor

    by_w: dict[float, list[complex]] = {}
    for rec in recordings:
        w = rec.meta["experiment"]["inputs"]["frequency_rad_s"]
        t = rec.time_s
        start = int(settle_fraction * t.size)
        period = 2 * np.pi / w
        n_per = int(np.floor((t[-1] - t[start]) / period))
        stop = start + max(2, int(round(n_per * period / (t[1] - t[0]))))
        g = fit_phasor(t[start:stop], rec.signals[signal][start:stop], w) / \
            fit_phasor(t[start:stop], rec.signals[road][start:stop], w)
        by_w.setdefault(w, []).append(g)
    ws = list(by_w)
    return {"frequency_rad_s": ws,
            "gain_mean": [float(np.mean(np.abs(by_w[w]))) for w in ws],
            "gain_std": [float(np.std(np.abs(by_w[w]), ddof=1)) if len(by_w[w]) > 1 else 0.0 for w in ws],
            "phase_deg_mean": [float(np.degrees(np.mean(np.unwrap(np.angle(by_w[w]))))) for w in ws]}


def step(*, amplitude_m: float, start_s: float, duration_s: float, sample_rate_Hz: float,
         hold_s: float | None = None, seed: int = 0, limits: Limits | None = None,
         rise_s: float = 0.0) -> Experiment:
    """§4.3.1: the passive rig (no upper-motor force) under a road step.

    Parameters
    ----------
    amplitude_m : float
        Step height [m].
    start_s : float
        Step time [s].
    duration_s : float
        Run length [s].
    sample_rate_Hz : float
        Sample rate.
    hold_s : float, optional
        How long the step is held before the road returns (held to the end if omitted).
    seed : int
        Seed of the run.
    limits : Limits, optional
        Safety limits.
    rise_s : float
        Rise time of a rate-limited step (0: ideal step; see :func:`qcar.sim.signals.step`).

    Returns
    -------
    Experiment
        The step experiment.
    """
    t = signals.time_vector(duration_s, sample_rate_Hz)
    meta = {"kind": "step", "amplitude_m": float(amplitude_m), "start_s": float(start_s),
            "hold_s": hold_s, "source": "§4.3.1, Fig. 4.5"}
    if rise_s:
        meta["rise_s"] = float(rise_s)
    return Experiment(
        name="step", sample_rate_Hz=float(sample_rate_Hz),
        road_m=signals.step(t, amplitude_m, start_s, hold_s, rise_s=rise_s),
        seed=int(seed), limits=limits, meta=meta)


def sine_sum(*, duration_s: float, sample_rate_Hz: float, seed: int, n_sines: int,
             band_rad_s: tuple[float, float], road_peak_m: float, force_peak_N: float,
             limits: Limits | None = None) -> Experiment:
    """§4.4: random-frequency, random-phase sums of sines on both motors (Fig. 4.11).

    The road and the force get independent draws (seeds ``seed`` and ``seed + 1``).

    Parameters
    ----------
    duration_s : float
        Run length [s].
    sample_rate_Hz : float
        Sample rate.
    seed : int
        Seed of the road draw (the force's is ``seed + 1``).
    n_sines : int
        Sines per motor.
    band_rad_s : (float, float)
        Frequency band [rad/s].
    road_peak_m : float
        Road peak [m].
    force_peak_N : float
        Force peak [N].
    limits : Limits, optional
        Safety limits.

    Returns
    -------
    Experiment
        The sine-sum experiment.
    """
    t = signals.time_vector(duration_s, sample_rate_Hz)
    road, road_info = signals.road_profile(t, seed=seed, n_sines=n_sines, band_rad_s=band_rad_s, peak_m=road_peak_m)
    f, f_info = signals.sine_sum(t, seed=seed + 1, n_sines=n_sines, band_rad_s=band_rad_s)
    f, k = signals.scale_to_peak(f, force_peak_N)
    return Experiment(
        name=f"sine_sum_seed{seed}", sample_rate_Hz=float(sample_rate_Hz), road_m=road, force_N=f, seed=int(seed),
        limits=limits,
        meta={"kind": "sine_sum", "road": road_info, "force": dict(f_info, scale_N=k, peak_N=float(force_peak_N)),
              "source": "§4.4, Fig. 4.11"})


def road_profiles(*, duration_s: float, sample_rate_Hz: float, seeds: tuple[int, int],
                  band_rad_s: tuple[float, float], peak_m: float) -> list[tuple[np.ndarray, dict[str, Any]]]:
    """§5.2, Fig. 5.3: the two road profiles, random sums of twenty sines scaled to ``peak_m``.

    Parameters
    ----------
    duration_s : float
        Length [s].
    sample_rate_Hz : float
        Sample rate.
    seeds : (int, int)
        Seeds of the two profiles.
    band_rad_s : (float, float)
        Frequency band [rad/s].
    peak_m : float
        Peak of each profile [m].

    Returns
    -------
    list of (array, dict)
        Each profile [m] and how it was drawn.
    """
    n = int(thesis.value("road_profiles.n_sines"))
    t = signals.time_vector(duration_s, sample_rate_Hz)
    return [signals.road_profile(t, seed=s, n_sines=n, band_rad_s=band_rad_s, peak_m=peak_m) for s in seeds]


def sine_sum_from(settings: Mapping[str, Any], seed: int | None = None, limits: Limits | None = None) -> Experiment:
    """:func:`sine_sum` from a settings mapping (a ``params.yaml`` section).

    Parameters
    ----------
    settings : mapping
        ``duration_s``, ``sample_rate_Hz``, ``n_sines``, ``band_rad_s``,
        ``road_peak_m``, ``force_peak_N`` and, unless ``seed`` is given, ``seed``
        (the ``sine_sum`` section, or a stage's section of the same fields).
    seed : int, optional
        Seed of the draws (``settings["seed"]`` if omitted).
    limits : Limits, optional
        Safety limits of the experiment.

    Returns
    -------
    Experiment
        The sine-sum experiment.

    Raises
    ------
    SettingsError
        If a setting is missing or out of range.
    """
    duration = _number(settings, "duration_s", unit="s")
    fs = _number(settings, "sample_rate_Hz", unit="Hz")
    if seed is None:
        _seed("seed", _get(settings, "seed"))
    _count(settings, "n_sines")
    _band_setting(settings, "band_rad_s")
    _number(settings, "road_peak_m", unit="m")
    _number(settings, "force_peak_N", unit="N")
    _sample_budget(fs, duration, 1)
    return sine_sum(duration_s=settings["duration_s"], sample_rate_Hz=settings["sample_rate_Hz"],
                    seed=int(settings["seed"] if seed is None else seed),
                    n_sines=settings["n_sines"], band_rad_s=tuple(settings["band_rad_s"]),
                    road_peak_m=settings["road_peak_m"], force_peak_N=settings["force_peak_N"], limits=limits)


def sine_test_from(section: Mapping[str, Any]) -> list[Experiment]:
    """:func:`sine_test` from the ``sine_test`` section of ``params.yaml``.

    Parameters
    ----------
    section : mapping
        ``amplitude_m``, ``sample_rate_Hz``, ``seed`` and optionally ``frequencies_rad_s``
        (the Table 4.1 frequencies if absent).

    Returns
    -------
    list of Experiment
        The runs, frequency by frequency, repeats together.

    Raises
    ------
    SettingsError
        If a setting is missing or out of range: amplitude, sample rate
        (including a series too long to hold, and frequencies at or above
        the Nyquist frequency π·fs), seed, an empty or non-positive
        frequency list.
    """
    _number(section, "amplitude_m", unit="m")
    fs = _number(section, "sample_rate_Hz", unit="Hz")
    _seed("seed", _get(section, "seed"))
    freqs, repeats, duration = _sine_test_design()
    given = section.get("frequencies_rad_s")
    if given is not None:
        if (not isinstance(given, (list, tuple)) or not given
                or not all(_is_number(w) and math.isfinite(w) and w > 0 for w in given)):
            raise SettingsError("frequencies_rad_s", "expected a non-empty list of frequencies > 0 [rad/s] "
                                                     f"(omit it for the {len(freqs)} of Table 4.1), got {_shown(given)}")
        freqs = [float(w) for w in given]
    if max(freqs) >= math.pi * fs:
        raise SettingsError("frequencies_rad_s", f"{max(freqs):g} rad/s is at or above the Nyquist frequency "
                                                 f"π × {fs:g} Hz = {math.pi * fs:.4g} rad/s", ("sample_rate_Hz",))
    _sample_budget(fs, duration, repeats * len(freqs), timed=False)
    return sine_test(amplitude_m=section["amplitude_m"], sample_rate_Hz=section["sample_rate_Hz"],
                     seed=section["seed"], frequencies_rad_s=section.get("frequencies_rad_s"))


def step_test_from(section: Mapping[str, Any]) -> Experiment:
    """:func:`step` from the ``step_test`` section of ``params.yaml``.

    Parameters
    ----------
    section : mapping
        ``amplitude_m``, ``start_s``, ``duration_s``, ``sample_rate_Hz``, ``seed``
        and optionally ``hold_s`` (none) and ``rise_s`` (0, an ideal step).

    Returns
    -------
    Experiment
        The step experiment.

    Raises
    ------
    SettingsError
        If a setting is missing or out of range, including a step (and its
        rise) that does not start and finish before the run ends.
    """
    a = _get(section, "amplitude_m")
    if not _is_number(a) or not math.isfinite(a) or a == 0:
        raise SettingsError("amplitude_m", f"expected a finite number != 0 [m], got {_shown(a)}")
    t0 = _number(section, "start_s", strict=False, unit="s")
    duration = _number(section, "duration_s", unit="s")
    fs = _number(section, "sample_rate_Hz", unit="Hz")
    _seed("seed", _get(section, "seed"))
    if section.get("hold_s") is not None:
        _number(section, "hold_s", unit="s")
    rise = _number({"rise_s": section.get("rise_s", 0.0)}, "rise_s", strict=False, unit="s")
    if t0 + rise >= duration:
        raise SettingsError("start_s", f"the step at {t0:g} s (rise {rise:g} s) must be over before the run ends at "
                                       f"duration_s = {duration:g} s; expected start_s + rise_s < duration_s",
                            ("duration_s", "rise_s"))
    _sample_budget(fs, duration, 1)
    return step(amplitude_m=section["amplitude_m"], start_s=section["start_s"], duration_s=section["duration_s"],
                sample_rate_Hz=section["sample_rate_Hz"], hold_s=section.get("hold_s"), seed=section["seed"],
                rise_s=section.get("rise_s", 0.0))


def road_profiles_from(section: Mapping[str, Any]) -> list[tuple[np.ndarray, dict[str, Any]]]:
    """The two road profiles of the ``road_test`` section of ``params.yaml`` (:func:`road_profiles`).

    Parameters
    ----------
    section : mapping
        ``duration_s``, ``sample_rate_Hz``, ``seeds``, ``band_rad_s``, ``peak_m``.

    Returns
    -------
    list of (array, dict)
        Each profile [m] and how it was drawn.

    Raises
    ------
    SettingsError
        If a setting is missing or out of range (``seeds`` must be two seeds).
    """
    duration = _number(section, "duration_s", unit="s")
    fs = _number(section, "sample_rate_Hz", unit="Hz")
    seeds = _get(section, "seeds")
    if not isinstance(seeds, (list, tuple)) or len(seeds) != 2:
        raise SettingsError("seeds", f"expected two seeds [profile 1, profile 2], got {_shown(seeds)}")
    for v in seeds:
        _seed("seeds", v)
    _band_setting(section, "band_rad_s")
    _number(section, "peak_m", unit="m")
    _sample_budget(fs, duration, 1)
    return road_profiles(duration_s=section["duration_s"], sample_rate_Hz=section["sample_rate_Hz"],
                         seeds=tuple(section["seeds"]), band_rad_s=tuple(section["band_rad_s"]), peak_m=section["peak_m"])


def road_test_from(section: Mapping[str, Any], *, profile: int = 1, controller: DiscreteController | None = None,
                   controller_name: str = "none") -> Experiment:
    """:func:`road_test` on one of the road profiles of the ``road_test`` section of ``params.yaml``.

    Parameters
    ----------
    section : mapping
        The road profiles' settings (see :func:`road_profiles_from`).
    profile : int
        Which profile, 1 or 2.
    controller : DiscreteController, optional
        Closes the loop (open loop if omitted).
    controller_name : str
        Name of the controller, in the experiment's name and metadata.

    Returns
    -------
    Experiment
        The road test.

    Raises
    ------
    SettingsError
        If ``profile`` is not 1 or 2 (and, from :func:`road_profiles_from`, a bad setting).
    """
    if isinstance(profile, bool) or profile not in (1, 2):
        raise SettingsError("profile", f"expected 1 or 2 (which road profile), got {_shown(profile)}")
    road, info = road_profiles_from(section)[profile - 1]
    return road_test(road, sample_rate_Hz=section["sample_rate_Hz"], controller=controller,
                     name=f"road_test_profile{profile}_{controller_name}",
                     meta={"road": info, "controller": controller_name})


def road_test(road_m: np.ndarray, *, sample_rate_Hz: float, controller: DiscreteController | None,
              name: str, seed: int = 0, limits: Limits | None = None, meta: Mapping[str, Any] | None = None) -> Experiment:
    """§5.2/§5.3: a road profile with the H∞ controller in the loop (or open loop if None).

    Parameters
    ----------
    road_m : array
        Road profile [m].
    sample_rate_Hz : float
        Sample rate.
    controller : DiscreteController or None
        Closes the loop.
    name : str
        Name of the experiment.
    seed : int
        Seed of the run.
    limits : Limits, optional
        Safety limits.
    meta : mapping, optional
        More metadata (how the road was made).

    Returns
    -------
    Experiment
        The road test.
    """
    return Experiment(name=name, sample_rate_Hz=float(sample_rate_Hz), road_m=road_m, controller=controller,
                      seed=int(seed), limits=limits,
                      meta=dict(meta or {}, kind="road_test", closed_loop=controller is not None, source="§5.2-5.3"))


def _predict(experiments: Sequence[Experiment], lin: Any, runner: Any) -> list[tuple[str, float, float, str | None]]:
    distinct: dict[tuple[bytes, bytes, int], Experiment] = {}
    for e in experiments:
        distinct.setdefault((e.road_m.tobytes(), np.asarray(e.force_N).tobytes(), id(e.controller)), e)
    seen: list[tuple[str, float, float, str | None]] = []
    groups: dict[tuple[int, float], list[Experiment]] = {}
    for e in distinct.values():
        if e.controller is None:      # open loop: one batch per length and rate
            groups.setdefault((e.n_samples, float(e.sample_rate_Hz)), []).append(e)
        else:
            rec = runner.run(e, lin, keep_partial=True)
            seen.append((e.name, rec.meta.get("deflection_peak_m", 0.0), rec.meta["force_peak_commanded_N"],
                         rec.meta.get("aborted")))
    for group in groups.values():
        for e, sig in zip(group, lin.run_batch(group)):
            seen.append((e.name, float(np.max(np.abs(sig[models.DEFLECTION]))), float(np.max(np.abs(e.force_N))), None))
    return seen


def linear_dry_run(experiments: Sequence[Experiment], params: Any, *, stroke_m: float,
                   force_limit_N: float) -> dict[str, Any]:
    """Predict a series on the noiseless linear model and say which runs would leave the rig's travel or force.

    A simulated run does not stop at the stroke (the MuJoCo rig rests on its
    end stops, the linear model has none), so a road or force that drives
    the rig past it would otherwise go unnoticed; this is the simulated counterpart of the hardware dry run
    (:func:`qcar.hardware.safety.dry_run`), which refuses instead of warning.
    Runs with the same inputs and controller (the sine test's repeats differ
    only in sensor noise) are predicted once.

    Parameters
    ----------
    experiments : sequence of Experiment
        The series.
    params : QuarterCarParams
        Physical parameters of the linear model.
    stroke_m : float
        The rig's ± travel |x_s - x_u| [m].
    force_limit_N : float
        The upper motor's force limit [N] (the prediction itself is not clamped).

    Returns
    -------
    dict
        ``deflection_peak_m`` and ``force_peak_N`` (largest over the series),
        ``runs`` (how many distinct runs were predicted) and ``warnings``
        (one line per limit exceeded, naming the worst run; empty if none).
    """
    from qcar.sim import backends, runner

    lin = backends.LinearBackend.from_params(params, force_limit_N=math.inf)
    with np.errstate(all="ignore"):      # a diverging loop is reported in the warnings, not by numpy
        seen = _predict(experiments, lin, runner)
    worst_d = max(seen, key=lambda v: v[1])
    worst_f = max(seen, key=lambda v: v[2])
    warnings = [f"{name}: the linear prediction stopped ({why})" for name, _, _, why in seen if why]
    if worst_d[1] > stroke_m:
        warnings.append(f"predicted peak |deflection| {worst_d[1]:.4g} m ({worst_d[0]}) exceeds the rig's "
                        f"±{stroke_m:g} m stroke (the MuJoCo rig will hit its end stops; the linear model runs on past them)")
    if worst_f[2] > force_limit_N:
        warnings.append(f"predicted peak force {worst_f[2]:.4g} N ({worst_f[0]}) exceeds the force limit "
                        f"{force_limit_N:g} N; the commands will be clamped")
    return {"deflection_peak_m": float(worst_d[1]), "force_peak_N": float(worst_f[2]), "runs": len(seen),
            "warnings": warnings}
