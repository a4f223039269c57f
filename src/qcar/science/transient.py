"""Transient-response analysis (§2, §4.3.1): damping ratio and natural frequency read off a step.

Two classical readings of an underdamped step response e(t) = y(t) - y(∞):

* overshoot: ζ = -ln(OS) / sqrt(π² + ln²(OS)), OS = first peak / final value;
* logarithmic decrement over the successive extrema: |e| decays as exp(-σ t)
  and the extrema are half a damped period π/ω_d apart, so
  ζ = σ / sqrt(σ² + ω_d²), ω_n = sqrt(σ² + ω_d²).

Both assume one dominant second-order mode; on a two-mass rig the second mode
shows up as ripple, which the amplitude threshold filters out.

Examples
--------
>>> import numpy as np
>>> from qcar.science import transient
>>> t = np.linspace(0, 10, 20001)
>>> z, wn = 0.2, 4.0
>>> wd = wn * np.sqrt(1 - z**2)
>>> y = 1 - np.exp(-z * wn * t) * (np.cos(wd * t) + z / np.sqrt(1 - z**2) * np.sin(wd * t))
>>> m = transient.step_metrics(t, y, start_s=0.0, final=1.0)
>>> round(m["zeta_overshoot"], 4), round(m["zeta_log_decrement"], 4), round(m["wn_rad_s"], 3)
(0.2, 0.2, 4.0)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = [
    "step_metrics",
]


def _extrema(t: np.ndarray, e: np.ndarray, band: float) -> tuple[np.ndarray, np.ndarray]:
    """The largest |e| in each half-cycle, half-cycles separated by crossings of ±band.

    The hysteresis band makes noise and a faster mode's ripple invisible: a
    new half-cycle starts only when e has crossed to the other side of the band.
    """
    sign = np.where(e > band, 1, np.where(e < -band, -1, 0))
    nz = np.nonzero(sign)[0]
    if nz.size == 0:
        return np.array([]), np.array([])
    s = sign[nz]
    starts = np.concatenate([[0], np.nonzero(np.diff(s))[0] + 1])
    ends = np.concatenate([starts[1:], [s.size]])
    tt, ee = [], []
    for a, b in zip(starts, ends):
        seg = nz[a:b]
        i = seg[np.argmax(np.abs(e[seg]))]
        if 0 < i < e.size - 1:
            # parabola through three samples refines the peak of a smooth response
            y0, y1, y2 = e[i - 1], e[i], e[i + 1]
            den = y0 - 2 * y1 + y2
            off = 0.5 * (y0 - y2) / den if den != 0 else 0.0
            off = float(np.clip(off, -0.5, 0.5))
            tt.append(t[i] + off * (t[1] - t[0]))
            ee.append(y1 - 0.25 * (y0 - y2) * off)
        else:
            tt.append(t[i])
            ee.append(e[i])
    return np.array(tt), np.array(ee)


def step_metrics(t: np.ndarray, y: np.ndarray, *, start_s: float, final: float,
                 threshold: float = 0.02) -> dict[str, Any]:
    """Overshoot, ζ (two ways), ω_d and ω_n of a step response.

    Parameters
    ----------
    t, y : arrays
        Time [s] (uniformly sampled) and response.
    start_s : float
        Time of the step [s]; samples before it are ignored.
    final : float
        Final value y(∞) (for a road step into x_s: the step height).
    threshold : float
        Hysteresis band, as a fraction of |final|: excursions inside it are
        noise or ripple, not the mode.

    Returns
    -------
    dict of str to Any
        ``"n_extrema"``, ``"extrema_t_s"`` (times after the step [s]) and
        ``"extrema"`` (values of y - final at them) of the half-cycle extrema;
        ``"overshoot"`` (first overshoot / final, 0.0 without one) and
        ``"zeta_overshoot"`` (None without an overshoot); with at least two
        extrema ``"zeta_log_decrement"``, ``"wd_rad_s"``, ``"wn_rad_s"`` [rad/s]
        and ``"decay_rate_1_s"`` σ [1/s], otherwise None each.

    Raises
    ------
    ValueError
        If ``final`` is zero or not finite.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if final == 0 or not math.isfinite(final):
        raise ValueError(f"final must be a finite non-zero value, got {final!r}")
    keep = t >= start_s
    tt, e = t[keep] - start_s, y[keep] - final
    te, ee = _extrema(tt, e, threshold * abs(final))
    # The first half-cycle starts at the step (e = -final), not at an extremum.
    if te.size and np.sign(ee[0]) != np.sign(final) and abs(ee[0]) >= (1 - 1e-9) * abs(final):
        te, ee = te[1:], ee[1:]
    out: dict[str, Any] = {"n_extrema": int(te.size), "extrema_t_s": te.tolist(), "extrema": ee.tolist()}
    over = [x for x in ee if np.sign(x) == np.sign(final)]
    if over:
        os_ = over[0] / final
        ln = math.log(os_)
        out["overshoot"] = float(os_)
        out["zeta_overshoot"] = float(-ln / math.sqrt(math.pi**2 + ln**2))
    else:
        out["overshoot"] = 0.0
        out["zeta_overshoot"] = None   # no overshoot: ζ >= 1 or a non-oscillatory response
    if te.size >= 2:
        sigma = -np.polyfit(te, np.log(np.abs(ee)), 1)[0]
        wd = math.pi / float(np.mean(np.diff(te)))
        wn = math.sqrt(sigma**2 + wd**2)
        out.update(zeta_log_decrement=float(sigma / wn), wd_rad_s=wd, wn_rad_s=wn, decay_rate_1_s=float(sigma))
    else:
        out.update(zeta_log_decrement=None, wd_rad_s=None, wn_rad_s=None, decay_rate_1_s=None)
    return out
