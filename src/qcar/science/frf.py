"""Frequency responses of single channels, transfer-function coefficients, fit metrics.

Examples
--------
>>> import numpy as np
>>> from qcar.science import frf
>>> frf.fit_percent(np.array([1.0, 2.0, 3.0]), np.array([1.0, 2.0, 3.0]))
100.0
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import control as ct
import numpy as np
import scipy.optimize
import scipy.signal

from qcar.science import norms

__all__ = [
    "channel", "response", "tf_coefficients", "pad", "fit_percent", "rms_log_error_db",
    "local_maxima", "Peak", "peak",
]


def channel(sys: ct.StateSpace, output: str, input: str) -> ct.StateSpace:
    """The SISO channel ``input -> output`` selected by signal name.

    Parameters
    ----------
    sys : control.StateSpace
        A labelled system (``input_labels``/``output_labels``).
    output : str
        Output signal name, e.g. ``models.ACCELERATION``.
    input : str
        Input signal name, e.g. ``models.ROAD``.

    Returns
    -------
    control.StateSpace
        The 1×1 subsystem ``sys[output, input]`` (same states, same ``dt``).

    Raises
    ------
    ValueError
        If ``output`` or ``input`` is not one of the system's signal names.

    Examples
    --------
    >>> from qcar.science import models
    >>> G = models.physical_model(models.QuarterCarParams.tuned())
    >>> channel(G, models.ACCELERATION, models.ROAD).output_labels
    ['body_acceleration_m_s2']
    """
    if output not in sys.output_labels:
        raise ValueError(f"output: {output!r} is not one of {sys.output_labels}")
    if input not in sys.input_labels:
        raise ValueError(f"input: {input!r} is not one of {sys.input_labels}")
    return sys[output, input]


def response(sys: ct.StateSpace, w_rad_s: np.ndarray, output: str, input: str) -> np.ndarray:
    """Complex frequency response of one channel at ``w_rad_s`` [rad/s].

    Parameters
    ----------
    sys : control.StateSpace
        A labelled system (``input_labels``/``output_labels``).
    output : str
        Output signal name, e.g. ``models.ACCELERATION``.
    input : str
        Input signal name, e.g. ``models.ROAD``.
    w_rad_s : numpy.ndarray
        Frequencies [rad/s].

    Returns
    -------
    numpy.ndarray
        Complex ``G(jω)`` (or ``G(e^{jωdt})`` for a discrete system), one per
        frequency, in the units of output per unit of input.

    Raises
    ------
    ValueError
        From :func:`channel` for an unknown signal name.
    """
    return norms.frequency_response(channel(sys, output, input), w_rad_s)[:, 0, 0]


def tf_coefficients(sys: ct.StateSpace, output: str, input: str) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and monic denominator (descending powers of s) of one channel.

    The numerator is padded to the denominator's length, so index ``k`` of both
    refers to the same power of s.  Numerator coefficients below ``1e-12`` times
    the largest are set to zero (``scipy.signal.ss2tf`` leaves round-off where
    they are structurally zero).

    Parameters
    ----------
    sys : control.StateSpace
        A labelled system (``input_labels``/``output_labels``).
    output : str
        Output signal name, e.g. ``models.ACCELERATION``.
    input : str
        Input signal name, e.g. ``models.ROAD``.

    Returns
    -------
    num : numpy.ndarray
        Numerator coefficients, highest power first, same length as ``den``.
    den : numpy.ndarray
        Monic denominator coefficients, highest power first (length n + 1 for n
        states).

    Raises
    ------
    ValueError
        From :func:`channel` for an unknown signal name.
    """
    g = channel(sys, output, input)
    num, den = scipy.signal.ss2tf(np.asarray(g.A, float), np.asarray(g.B, float),
                                  np.asarray(g.C, float), np.asarray(g.D, float))
    num = np.atleast_2d(num)[0]
    lead = den[0]
    num, den = num / lead, den / lead
    num = np.concatenate([np.zeros(len(den) - len(num)), num])
    # ss2tf leaves round-off where coefficients are structurally zero.
    scale = max(np.max(np.abs(num)), 1e-300)
    num[np.abs(num) < 1e-12 * scale] = 0.0
    return num, den


def pad(coeffs, length: int) -> np.ndarray:
    """Left-pad a coefficient list with zeros to ``length`` (same powers of s).

    Parameters
    ----------
    coeffs : array_like
        Polynomial coefficients, highest power first.
    length : int
        Length wanted.

    Returns
    -------
    numpy.ndarray
        Float array of length ``length`` ending with ``coeffs``.

    Raises
    ------
    ValueError
        If ``coeffs`` is longer than ``length``.

    Examples
    --------
    >>> pad([1, 2], 4)
    array([0., 0., 1., 2.])
    """
    c = np.asarray(coeffs, dtype=float)
    if len(c) > length:
        raise ValueError(f"coefficient list of length {len(c)} longer than {length}")
    return np.concatenate([np.zeros(length - len(c)), c])


def fit_percent(measured: np.ndarray, predicted: np.ndarray) -> float:
    """Normalised fit, ``100 (1 - ||m - p|| / ||m - mean(m)||)`` (MATLAB ``compare``).

    Parameters
    ----------
    measured : numpy.ndarray
        Measured signal or curve.
    predicted : numpy.ndarray
        Model prediction, same shape.

    Returns
    -------
    float
        Fit [%]: 100 for a perfect prediction, 0 for one no better than the
        mean, negative for worse.

    Raises
    ------
    ValueError
        If the two arrays differ in shape.
    """
    m = np.asarray(measured, dtype=float)
    p = np.asarray(predicted, dtype=float)
    if m.shape != p.shape:
        raise ValueError(f"measured and predicted differ in shape: {m.shape} vs {p.shape}")
    return float(100.0 * (1.0 - np.linalg.norm(m - p) / np.linalg.norm(m - m.mean())))


def rms_log_error_db(measured: np.ndarray, predicted: np.ndarray) -> float:
    """RMS of ``20 log10(p / m)`` [dB]: a scale-free misfit of magnitude curves.

    Parameters
    ----------
    measured : numpy.ndarray
        Measured magnitudes (strictly positive).
    predicted : numpy.ndarray
        Model magnitudes (strictly positive), broadcastable against ``measured``.

    Returns
    -------
    float
        Root-mean-square log-magnitude error [dB].

    Raises
    ------
    ValueError
        If any magnitude is zero or negative.

    Examples
    --------
    >>> import numpy as np
    >>> round(rms_log_error_db(np.ones(3), 10 * np.ones(3)), 12)
    20.0
    """
    m = np.asarray(measured, dtype=float)
    p = np.asarray(predicted, dtype=float)
    if np.any(m <= 0) or np.any(p <= 0):
        raise ValueError("rms_log_error_db needs strictly positive magnitudes")
    return float(np.sqrt(np.mean((20.0 * np.log10(p / m)) ** 2)))


def local_maxima(x: np.ndarray, y: np.ndarray) -> list[tuple[float, float]]:
    """Interior local maxima ``(x_k, y_k)`` of a sampled curve, in order of x.

    A sample is a maximum when it is strictly larger than both neighbours; the
    end samples never are.

    Parameters
    ----------
    x : numpy.ndarray
        Abscissae (e.g. frequencies [rad/s]).
    y : numpy.ndarray
        Ordinates, same length.

    Returns
    -------
    list of (float, float)
        ``(x_k, y_k)`` of each strict interior local maximum.
    """
    y = np.asarray(y, dtype=float)
    return [(float(x[k]), float(y[k])) for k in range(1, len(y) - 1) if y[k] > y[k - 1] and y[k] > y[k + 1]]


@dataclass(frozen=True)
class Peak:
    """The largest maximum of a magnitude curve over a frequency interval.

    Attributes
    ----------
    w_rad_s : float
        Where it is attained [rad/s].
    magnitude : float
        The magnitude there.
    interior : bool
        False when the maximum is at an end of the interval (the curve still
        rises there, so the interval does not contain the peak).
    """

    w_rad_s: float
    magnitude: float
    interior: bool


def peak(magnitude: Callable[[np.ndarray], np.ndarray], w_grid_rad_s: np.ndarray, *,
         xtol_rad_s: float = 1e-10) -> Peak:
    """Largest maximum of ``magnitude(ω)`` over ``[w_grid[0], w_grid[-1]]``, located exactly.

    The grid only brackets the maximum: the sample with the largest value and
    its two neighbours bound an interval on which a bounded Brent search
    (``scipy.optimize.minimize_scalar``) finds the maximiser to ``xtol_rad_s``.
    A grid that misses a peak narrower than its spacing misses it here too.

    Parameters
    ----------
    magnitude : callable
        Vectorised ``ω -> |G(jω)|`` (any non-negative scalar curve).
    w_grid_rad_s : array
        Increasing frequencies [rad/s] (at least three).
    xtol_rad_s : float
        Absolute tolerance on the maximiser [rad/s].

    Returns
    -------
    Peak
        The maximiser [rad/s] and the value there.  When the largest grid
        sample is an end of the grid, that sample with ``interior=False``.

    Raises
    ------
    ValueError
        If the grid is not one-dimensional, increasing and at least three long,
        or ``magnitude`` does not return one finite value per grid frequency.

    Examples
    --------
    >>> import numpy as np
    >>> wn, z = 2.0, 0.1   # |wn² / (s² + 2 ζ wn s + wn²)| peaks at wn sqrt(1 - 2 ζ²)
    >>> g = lambda w: np.abs(wn**2 / ((1j * w) ** 2 + 2 * z * wn * 1j * w + wn**2))
    >>> p = peak(g, np.linspace(0.1, 5.0, 50))
    >>> bool(abs(p.w_rad_s - wn * np.sqrt(1 - 2 * z**2)) < 1e-8), p.interior
    (True, True)
    """
    w = np.asarray(w_grid_rad_s, dtype=float)
    if w.ndim != 1 or w.size < 3 or np.any(np.diff(w) <= 0):
        raise ValueError("w_grid_rad_s: expected at least three increasing frequencies")
    y = np.asarray(magnitude(w), dtype=float)
    if y.shape != w.shape or not np.all(np.isfinite(y)):
        raise ValueError("magnitude: expected finite values, one per grid frequency")
    k = int(np.argmax(y))
    if k in (0, w.size - 1):
        return Peak(w_rad_s=float(w[k]), magnitude=float(y[k]), interior=False)
    res = scipy.optimize.minimize_scalar(lambda x: -float(np.asarray(magnitude(np.array([x])))[0]),
                                         bounds=(float(w[k - 1]), float(w[k + 1])), method="bounded",
                                         options={"xatol": xtol_rad_s})
    # Brent never returns worse than its best evaluation, but keep the grid sample if it is (flat top)
    if -res.fun < y[k]:
        return Peak(w_rad_s=float(w[k]), magnitude=float(y[k]), interior=True)
    return Peak(w_rad_s=float(res.x), magnitude=float(-res.fun), interior=True)
