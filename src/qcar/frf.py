"""Frequency responses of single channels, transfer-function coefficients, fit metrics.

Examples
--------
>>> import numpy as np
>>> from qcar import frf
>>> frf.fit_percent(np.array([1.0, 2.0, 3.0]), np.array([1.0, 2.0, 3.0]))
100.0
"""

from __future__ import annotations

import control as ct
import numpy as np
import scipy.signal

from . import norms


def channel(sys: ct.StateSpace, output: str, input: str) -> ct.StateSpace:
    """The SISO channel ``input -> output`` selected by signal name."""
    if output not in sys.output_labels:
        raise ValueError(f"output: {output!r} is not one of {sys.output_labels}")
    if input not in sys.input_labels:
        raise ValueError(f"input: {input!r} is not one of {sys.input_labels}")
    return sys[output, input]


def response(sys: ct.StateSpace, w_rad_s: np.ndarray, output: str, input: str) -> np.ndarray:
    """Complex frequency response of one channel at ``w_rad_s`` [rad/s]."""
    return norms.frequency_response(channel(sys, output, input), w_rad_s)[:, 0, 0]


def tf_coefficients(sys: ct.StateSpace, output: str, input: str) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and monic denominator (descending powers of s) of one channel.

    The numerator is padded to the denominator's length, so index ``k`` of both
    refers to the same power of s.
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
    """Left-pad a coefficient list with zeros to ``length`` (same powers of s)."""
    c = np.asarray(coeffs, dtype=float)
    if len(c) > length:
        raise ValueError(f"coefficient list of length {len(c)} longer than {length}")
    return np.concatenate([np.zeros(length - len(c)), c])


def fit_percent(measured: np.ndarray, predicted: np.ndarray) -> float:
    """Normalised fit, ``100 (1 - ||m - p|| / ||m - mean(m)||)`` (MATLAB ``compare``)."""
    m = np.asarray(measured, dtype=float)
    p = np.asarray(predicted, dtype=float)
    if m.shape != p.shape:
        raise ValueError(f"measured and predicted differ in shape: {m.shape} vs {p.shape}")
    return float(100.0 * (1.0 - np.linalg.norm(m - p) / np.linalg.norm(m - m.mean())))


def rms_log_error_db(measured: np.ndarray, predicted: np.ndarray) -> float:
    """RMS of ``20 log10(p / m)`` [dB]: a scale-free misfit of magnitude curves."""
    m = np.asarray(measured, dtype=float)
    p = np.asarray(predicted, dtype=float)
    if np.any(m <= 0) or np.any(p <= 0):
        raise ValueError("rms_log_error_db needs strictly positive magnitudes")
    return float(np.sqrt(np.mean((20.0 * np.log10(p / m)) ** 2)))


def local_maxima(x: np.ndarray, y: np.ndarray) -> list[tuple[float, float]]:
    """Interior local maxima ``(x_k, y_k)`` of a sampled curve, in order of x."""
    y = np.asarray(y, dtype=float)
    return [(float(x[k]), float(y[k])) for k in range(1, len(y) - 1) if y[k] > y[k - 1] and y[k] > y[k + 1]]
