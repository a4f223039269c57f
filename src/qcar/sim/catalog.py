"""The thesis's experiments as :class:`qcar.sim.experiment.Experiment` definitions.

Each factory takes the experiment's own settings as keyword arguments and
returns experiments that run unchanged on any backend; each experiment's
``params.yaml`` section has exactly one constructor taking the section
(:func:`sine_test_from`, :func:`step_test_from`, :func:`sine_sum_from`,
:func:`road_test_from`), which the pipeline stages and the command line
(through :data:`qcar.sim.registry.EXPERIMENTS`) both use.  Thesis numbers (the 48 frequencies, five repeats, 9 s, 20 sines,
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

from typing import Any, Mapping

import numpy as np

from qcar.sim import experiment, signals
from qcar.sim.controller import DiscreteController

from qcar.science import thesis
from qcar.sim.experiment import Experiment, Limits

__all__ = ["sine_test", "sine_test_from", "ratio_2norm", "sine_test_table", "steady_state_table", "step",
           "step_test_from", "sine_sum", "sine_sum_from", "road_profiles", "road_profiles_from", "road_test",
           "road_test_from"]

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
    """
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
    """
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
    """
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
    """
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
    ExperimentError
        If ``profile`` is not 1 or 2.
    """
    if profile not in (1, 2):
        raise experiment.ExperimentError(f"road_test: 'profile' must be 1 or 2, got {profile!r}")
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
