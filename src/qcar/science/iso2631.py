"""ISO 2631-1 frequency weighting W_k (vertical whole-body vibration) and the weighted RMS.

W_k is the product of a band limit (second-order high-pass at f1 and low-pass
at f2, Butterworth, Q = 1/√2), an acceleration-velocity transition
(f3, f4, Q4) and an upward step (f5, Q5, f6, Q6), with the parameters of
ISO 2631-1:1997, Annex A, Table A.2 (and its amendment 2010):
f1 = 0.4 Hz, f2 = 100 Hz, f3 = f4 = 12.5 Hz, Q4 = 0.63, f5 = 2.37 Hz,
Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91.  Beyond the thesis: the comfort figure
of the controller comparison (§6.2's future work).

Examples
--------
>>> import numpy as np
>>> from qcar.science import iso2631
>>> W = iso2631.wk()
>>> g = iso2631.gain(W, np.array([0.1, 5.0, 1000.0]))
>>> bool(g[0] < 0.1 and 0.9 < g[1] < 1.2 and g[2] < 0.01)
True
"""

from __future__ import annotations

import math

import control as ct
import numpy as np
from scipy import signal

__all__ = [
    "WK", "SOURCE", "wk", "wk_sections", "sos", "gain", "weighted_rms",
]

WK = {"f1_Hz": 0.4, "f2_Hz": 100.0, "f3_Hz": 12.5, "f4_Hz": 12.5, "Q4": 0.63,
      "f5_Hz": 2.37, "Q5": 0.91, "f6_Hz": 3.35, "Q6": 0.91}
SOURCE = "ISO 2631-1:1997, Annex A, Table A.2 (weighting W_k)"


def wk_sections(params: dict[str, float] = WK) -> list[tuple[list[float], list[float]]]:
    """W_k's factors, each as (numerator, denominator) coefficients in s, highest power first.

    Parameters
    ----------
    params : dict of str to float
        As :func:`wk`.

    Returns
    -------
    list of (list of float, list of float)
        High-pass, low-pass, acceleration-velocity transition, upward step (with its
        gain (f5/f6)²); their product is W_k(s).

    Raises
    ------
    KeyError
        If ``params`` lacks one of the corner frequencies or quality factors.
    """
    w = {k: 2 * math.pi * v for k, v in params.items() if k.endswith("_Hz")}
    w1, w2, w3, w4, w5, w6 = (w[f"f{i}_Hz"] for i in range(1, 7))
    q1 = q2 = 1 / math.sqrt(2)
    q4, q5, q6 = params["Q4"], params["Q5"], params["Q6"]
    return [([1.0, 0.0, 0.0], [1.0, w1 / q1, w1**2]),
            ([0.0, 0.0, w2**2], [1.0, w2 / q2, w2**2]),
            ([0.0, w4**2 / w3, w4**2], [1.0, w4 / q4, w4**2]),
            ([1.0, w5 / q5, w5**2], [1.0, w6 / q6, w6**2])]


def sos(sample_rate_Hz: float, W: ct.TransferFunction | None = None) -> np.ndarray:
    """The discrete weighting (Tustin) as second-order sections, for :func:`scipy.signal.sosfilt`.

    W_k's poles sit close to z = 1 at the sample rates of a rig (0.998 at 1 kHz): as
    one polynomial ratio its eighth-order denominator's rounded coefficients move
    those poles, and the weighted RMS of a road test came out 2e-4 too large.  Each
    factor discretised on its own keeps the filter to the rounding of its own
    coefficients.

    Parameters
    ----------
    sample_rate_Hz : float
        Sample rate [Hz].
    W : control.TransferFunction, optional
        Another SISO weighting (factored through its poles and zeros); :func:`wk`'s
        factors when None.

    Returns
    -------
    numpy.ndarray
        (n, 6) sections.

    Examples
    --------
    >>> import numpy as np
    >>> from scipy import signal
    >>> from qcar.science import iso2631
    >>> w, h = signal.sosfreqz(iso2631.sos(1000.0), worN=[2 * np.pi * 5.0 / 1000.0])
    >>> g = iso2631.gain(iso2631.wk(), np.array([1000.0 / np.pi * np.tan(np.pi * 5.0 / 1000.0)]))  # Tustin's warp
    >>> bool(abs(abs(h[0]) / g[0] - 1) < 1e-9)
    True
    """
    if W is None:
        rows = [np.concatenate(signal.bilinear(b, a, fs=sample_rate_Hz)) for b, a in wk_sections()]
        return np.array(rows)
    z, p, k = signal.tf2zpk(np.asarray(W.num[0][0], dtype=float), np.asarray(W.den[0][0], dtype=float))
    return signal.zpk2sos(*signal.bilinear_zpk(z, p, k, fs=sample_rate_Hz))


def wk(params: dict[str, float] = WK) -> ct.TransferFunction:
    """W_k(s) as a continuous transfer function (acceleration in, weighted acceleration out).

    Parameters
    ----------
    params : dict of str to float
        Corner frequencies ``f1_Hz`` ... ``f6_Hz`` [Hz] and quality factors
        ``Q4``, ``Q5``, ``Q6`` [-]; the default :data:`WK` is the standard's.

    Returns
    -------
    control.TransferFunction
        Dimensionless W_k(s) (band limit × transition × step, minimal
        realisation), 1 near 5 Hz.

    Raises
    ------
    KeyError
        If ``params`` lacks one of the corner frequencies or quality factors.
    """
    w = {k: 2 * math.pi * v for k, v in params.items() if k.endswith("_Hz")}
    w1, w2, w3, w4, w5, w6 = (w[f"f{i}_Hz"] for i in range(1, 7))
    q1 = q2 = 1 / math.sqrt(2)
    s = ct.tf("s")
    hp = s**2 / (s**2 + w1 / q1 * s + w1**2)
    lp = 1 / (1 + s / (q2 * w2) + (s / w2) ** 2)
    tr = (1 + s / w3) / (1 + s / (params["Q4"] * w4) + (s / w4) ** 2)
    st = ((1 + s / (params["Q5"] * w5) + (s / w5) ** 2) / (1 + s / (params["Q6"] * w6) + (s / w6) ** 2)) * (w5 / w6) ** 2
    return ct.minreal(hp * lp * tr * st, verbose=False)


def gain(W: ct.TransferFunction, f_Hz: np.ndarray) -> np.ndarray:
    """|W(j 2π f)|.

    Parameters
    ----------
    W : control.TransferFunction
        A continuous weighting, e.g. :func:`wk`.
    f_Hz : numpy.ndarray
        Frequencies [Hz].

    Returns
    -------
    numpy.ndarray
        Magnitude of W at ``f_Hz`` [-], same shape.
    """
    return np.abs(np.asarray(W(1j * 2 * math.pi * np.asarray(f_Hz, dtype=float))))


def weighted_rms(acc_m_s2: np.ndarray, sample_rate_Hz: float, W: ct.TransferFunction | None = None) -> float:
    """RMS of the W_k-weighted acceleration [m/s²] (filter discretised by Tustin as second-order sections, from rest).

    Parameters
    ----------
    acc_m_s2 : numpy.ndarray
        Vertical acceleration record [m/s²], uniformly sampled.
    sample_rate_Hz : float
        Sample rate of the record [Hz].
    W : control.TransferFunction, optional
        SISO weighting filter; :func:`wk` when None.

    Returns
    -------
    float
        Root mean square of the weighted acceleration over the whole record
        [m/s²].

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0, 20, 1e-3)
    >>> a = np.sin(2 * np.pi * 5.0 * t)          # 1 m/s² amplitude at 5 Hz, where |W_k| is about 1
    >>> bool(0.6 < weighted_rms(a, 1000.0) < 0.85)
    True
    """
    y = signal.sosfilt(sos(sample_rate_Hz, W), np.asarray(acc_m_s2, dtype=float))
    return float(np.sqrt(np.mean(y**2)))
