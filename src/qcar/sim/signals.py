"""Input signals of the thesis's experiments, sampled, deterministic.

Every random signal takes an explicit seed (``numpy.random.default_rng``); the
same seed gives the same samples on every machine.

Examples
--------
>>> import numpy as np
>>> from qcar.sim import signals
>>> t = signals.time_vector(duration_s=1.0, sample_rate_Hz=1000.0)
>>> t.size, float(t[1])
(1000, 0.001)
>>> x = signals.sine(t, amplitude_m=0.01, frequency_rad_s=10.0)
>>> round(float(np.max(np.abs(x))), 4)
0.01
>>> road, info = signals.road_profile(t, seed=1, n_sines=20, band_rad_s=(1.0, 100.0), peak_m=0.045)
>>> round(float(np.max(np.abs(road))), 6), len(info["frequency_rad_s"])
(0.045, 20)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["SignalError", "MAX_SAMPLES", "time_vector", "sine", "step", "sine_sum", "scale_to_peak", "road_profile",
           "ISO_8608_GD_N0_M3", "ISO_8608_N0_CYCLES_M", "ISO_8608_BAND_CYCLES_M", "iso_8608"]


class SignalError(ValueError):
    """A signal parameter is out of range (the message names it)."""


#: Most samples a time vector may have: a run keeps six float64 signals of this length (about 1.9 GB),
#: so a mistyped sample rate is refused here instead of failing in numpy with a MemoryError.
MAX_SAMPLES = 40_000_000


def _positive(name: str, v: float) -> float:
    if not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(v) or v <= 0:
        raise SignalError(f"{name} must be a finite number > 0, got {v!r}")
    return float(v)


def _band(name: str, band: tuple[float, float]) -> tuple[float, float]:
    try:
        lo, hi = (float(b) for b in band)
    except (TypeError, ValueError):
        raise SignalError(f"{name} must be a pair (low, high), got {band!r}") from None
    if not (0 < lo < hi and math.isfinite(hi)):
        raise SignalError(f"{name} must satisfy 0 < low < high, got {band!r}")
    return lo, hi


def time_vector(duration_s: float, sample_rate_Hz: float) -> np.ndarray:
    """Sample times k / fs for k = 0 .. round(duration * fs) - 1 [s].

    Parameters
    ----------
    duration_s : float
        Length of the record [s], > 0.
    sample_rate_Hz : float
        Sample rate fs [Hz], > 0.

    Returns
    -------
    numpy.ndarray
        Sample times [s].

    Raises
    ------
    SignalError
        If ``duration_s`` or ``sample_rate_Hz`` is not a finite number > 0, or
        their product rounds to no sample or to more than :data:`MAX_SAMPLES`.
    """
    n = int(round(_positive("duration_s", duration_s) * _positive("sample_rate_Hz", sample_rate_Hz)))
    if n < 1:
        raise SignalError(f"duration_s * sample_rate_Hz must give at least one sample, got {n}")
    if n > MAX_SAMPLES:
        raise SignalError(f"duration_s * sample_rate_Hz = {n:.3g} samples, above the bound of {MAX_SAMPLES:.3g} "
                          "(about 1.9 GB for a run's six signals); lower the sample rate or the duration")
    return np.arange(n) / float(sample_rate_Hz)


def sine(t: np.ndarray, amplitude_m: float, frequency_rad_s: float, phase_rad: float = 0.0) -> np.ndarray:
    """A sin(ω t + φ): the road of the sine test (§4.3.2).

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    amplitude_m : float
        Amplitude A [m].
    frequency_rad_s : float
        Frequency ω [rad/s], > 0.
    phase_rad : float
        Phase φ [rad].

    Returns
    -------
    numpy.ndarray
        Road displacement [m] at each time of ``t``.

    Raises
    ------
    SignalError
        If ``frequency_rad_s`` is not a finite number > 0.
    """
    return float(amplitude_m) * np.sin(_positive("frequency_rad_s", frequency_rad_s) * t + float(phase_rad))


def step(t: np.ndarray, amplitude_m: float, start_s: float, hold_s: float | None = None,
         rise_s: float = 0.0) -> np.ndarray:
    """A road step of height ``amplitude_m`` at ``start_s``, back to 0 after ``hold_s`` if given.

    The thesis's "shortened unit step" (§4.3.1) is read here as a step of
    reduced height (a 1 m step exceeds the rig's travel); ``hold_s`` allows the
    other reading, a step of finite duration.  ``rise_s`` > 0 replaces each
    jump by a raised-cosine transition of that duration, whose peak speed
    π·amplitude/(2·rise_s) a real road motor can follow (the ideal step asks
    amplitude × sample rate for one sample).

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    amplitude_m : float
        Step height [m].
    start_s : float
        Time of the step up [s] (start of the transition when ``rise_s`` > 0).
    hold_s : float or None
        Time from the step up to the step back down [s], > 0; ``None`` keeps the step.
    rise_s : float
        Duration of each raised-cosine transition [s]; 0 gives ideal jumps.

    Returns
    -------
    numpy.ndarray
        Road displacement [m] at each time of ``t``.

    Raises
    ------
    ValueError
        If ``rise_s`` is negative or not finite (a :class:`SignalError`, itself
        a ValueError, if ``hold_s`` is given and not a finite number > 0).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0, 1, 0.001)
    >>> x = step(t, 0.01, 0.2, rise_s=0.02)
    >>> [round(float(v), 6) for v in (x[199], x[210], x[220])]
    [0.0, 0.005, 0.01]
    >>> round(float(np.max(np.diff(x)) / 0.001), 2)     # peak speed [m/s], π 0.01 / (2 0.02) = 0.785
    0.78
    """
    rise = float(rise_s)
    if rise < 0 or not np.isfinite(rise):
        raise ValueError(f"rise_s must be a finite duration >= 0 [s], got {rise_s!r}")

    def edge(t0: float) -> np.ndarray:
        if rise == 0.0:
            return np.where(t >= t0, 1.0, 0.0)
        s = np.clip((t - t0) / rise, 0.0, 1.0)
        return 0.5 - 0.5 * np.cos(np.pi * s)

    x = float(amplitude_m) * edge(float(start_s))
    if hold_s is not None:
        x = x - float(amplitude_m) * edge(float(start_s) + _positive("hold_s", hold_s))
    return x


def sine_sum(t: np.ndarray, *, seed: int, n_sines: int, band_rad_s: tuple[float, float],
             random_amplitudes: bool = True) -> tuple[np.ndarray, dict[str, Any]]:
    """A sum of sines with random frequencies (uniform in the band), phases and amplitudes.

    This is the input of §3.2.1/§4.4 ("random numbers determine and randomize
    the frequency and phase values") and of the road profiles of §5.2.  The
    sum is returned unscaled (each amplitude in (0, 1]); scale it with
    :func:`scale_to_peak`.  A K-tone sum excites 2K directions only, which
    bounds the order an identification method can recover from it.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    seed : int
        Seed of ``numpy.random.default_rng``.
    n_sines : int
        Number of sines, >= 1.
    band_rad_s : tuple of float
        (low, high) frequency band [rad/s], 0 < low < high.
    random_amplitudes : bool
        Amplitudes uniform in [0.2, 1) if true, all 1 if false.

    Returns
    -------
    x : numpy.ndarray
        The sum at each time of ``t`` (unscaled, in units of the amplitudes).
    info : dict of str to Any
        ``seed``, ``frequency_rad_s`` (sorted), ``phase_rad`` and ``amplitude`` of the sines.

    Raises
    ------
    SignalError
        If ``n_sines`` is not a positive integer or ``band_rad_s`` is not a valid band.
    """
    if not isinstance(n_sines, int) or n_sines < 1:
        raise SignalError(f"n_sines must be a positive integer, got {n_sines!r}")
    lo, hi = _band("band_rad_s", band_rad_s)
    rng = np.random.default_rng(seed)
    w = np.sort(rng.uniform(lo, hi, n_sines))
    phase = rng.uniform(0.0, 2.0 * np.pi, n_sines)
    amp = rng.uniform(0.2, 1.0, n_sines) if random_amplitudes else np.ones(n_sines)
    x = (amp[:, None] * np.sin(w[:, None] * t[None, :] + phase[:, None])).sum(axis=0)
    return x, {"seed": int(seed), "frequency_rad_s": w.tolist(), "phase_rad": phase.tolist(), "amplitude": amp.tolist()}


def scale_to_peak(x: np.ndarray, peak: float) -> tuple[np.ndarray, float]:
    """x scaled so that max |x| = peak; returns the signal and the factor.

    Parameters
    ----------
    x : numpy.ndarray
        Signal, not all zero.
    peak : float
        Wanted max |x|, > 0, in the unit of the result (e.g. m).

    Returns
    -------
    scaled : numpy.ndarray
        ``x * factor``.
    factor : float
        ``peak / max |x|``.

    Raises
    ------
    SignalError
        If ``x`` is all zero (or ``peak`` is not a finite number > 0).
    """
    m = float(np.max(np.abs(x)))
    if m == 0:
        raise SignalError("cannot scale an all-zero signal")
    k = _positive("peak", peak) / m
    return x * k, k


def road_profile(t: np.ndarray, *, seed: int, n_sines: int, band_rad_s: tuple[float, float],
                 peak_m: float) -> tuple[np.ndarray, dict[str, Any]]:
    """A road of §5.2: a random ``n_sines``-sine sum scaled to a peak displacement [m].

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    seed : int
        Seed of ``numpy.random.default_rng``.
    n_sines : int
        Number of sines, >= 1.
    band_rad_s : tuple of float
        (low, high) frequency band [rad/s], 0 < low < high.
    peak_m : float
        Peak road displacement max |x_r| [m], > 0.

    Returns
    -------
    x_r : numpy.ndarray
        Road displacement [m] at each time of ``t``.
    info : dict of str to Any
        That of :func:`sine_sum`, plus ``amplitude_m`` (scaled amplitudes [m]) and ``peak_m``.
    """
    x, info = sine_sum(t, seed=seed, n_sines=n_sines, band_rad_s=band_rad_s)
    x, k = scale_to_peak(x, peak_m)
    info = dict(info, amplitude_m=(np.array(info["amplitude"]) * k).tolist(), peak_m=float(peak_m))
    return x, info


# ISO 8608:2016 road classes: displacement PSD G_d(n0) at n0 = 0.1 cycles/m,
# geometric mean of each class [m³], waviness w = 2, spatial band
# 0.011-2.83 cycles/m (ISO 8608:2016, Table 1 / Annex; also Agostinacchio,
# Ciampa & Olita, Eur. Transp. Res. Rev. 6 (2014) 267, Table 1).
ISO_8608_GD_N0_M3 = {"A": 16e-6, "B": 64e-6, "C": 256e-6, "D": 1024e-6,
                     "E": 4096e-6, "F": 16384e-6, "G": 65536e-6, "H": 262144e-6}
ISO_8608_N0_CYCLES_M = 0.1
ISO_8608_BAND_CYCLES_M = (0.011, 2.83)


def iso_8608(t: np.ndarray, *, road_class: str, speed_m_s: float, seed: int,
             n_waves: int = 200) -> tuple[np.ndarray, dict[str, Any]]:
    """A road of ISO 8608 class ``road_class`` driven at ``speed_m_s``, by harmonic superposition.

    x_r(t) = Σ sqrt(2 G_d(n_i) Δn) cos(2π n_i v t + φ_i) with n_i evenly spaced
    over the ISO band and φ_i uniform; its variance equals the integral of the
    PSD over the band (to the discretisation of Δn).  Beyond the thesis.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    road_class : str
        ISO 8608 class, ``"A"`` to ``"H"``.
    speed_m_s : float
        Driving speed v [m/s], > 0.
    seed : int
        Seed of the random phases (``numpy.random.default_rng``).
    n_waves : int
        Number of spatial frequencies n_i, >= 2.

    Returns
    -------
    x_r : numpy.ndarray
        Road displacement [m] at each time of ``t``.
    info : dict of str to Any
        ``road_class``, ``speed_m_s``, ``seed``, ``n_waves``, ``variance_m2``
        (Σ G_d(n_i) Δn [m²]) and ``band_cycles_m``.

    Raises
    ------
    SignalError
        If ``road_class`` is unknown or ``n_waves`` is not an integer >= 2
        (or ``speed_m_s`` is not a finite number > 0).
    """
    if road_class not in ISO_8608_GD_N0_M3:
        raise SignalError(f"road_class must be one of {sorted(ISO_8608_GD_N0_M3)}, got {road_class!r}")
    v = _positive("speed_m_s", speed_m_s)
    if not isinstance(n_waves, int) or n_waves < 2:
        raise SignalError(f"n_waves must be an integer >= 2, got {n_waves!r}")
    lo, hi = ISO_8608_BAND_CYCLES_M
    dn = (hi - lo) / n_waves
    n = lo + dn * (np.arange(n_waves) + 0.5)
    gd = ISO_8608_GD_N0_M3[road_class] * (n / ISO_8608_N0_CYCLES_M) ** -2.0
    amp = np.sqrt(2.0 * gd * dn)
    phase = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, n_waves)
    x = (amp[:, None] * np.cos(2.0 * np.pi * n[:, None] * v * t[None, :] + phase[:, None])).sum(axis=0)
    info = {"road_class": road_class, "speed_m_s": v, "seed": int(seed), "n_waves": n_waves,
            "variance_m2": float(np.sum(gd * dn)), "band_cycles_m": [lo, hi]}
    return x, info
