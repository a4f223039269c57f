"""A stepped-sine sweep: the closed-loop gain measured the way one would on the rig.

The settling time must cover the slowest closed-loop decay (a few times
1/min|Re λ|); the caller knows the loop and chooses it.

At each frequency the road is a sine; after a settling time the steady-state
amplitude and phase of the road and of an output are fitted by least squares
at that frequency (sine, cosine and a constant), over whole periods.  The
ratio is the frequency response G(jω) from road to the output; its largest
magnitude over the sweep estimates the H∞ norm from below (the estimate
converges to the norm as the grid around the peak is refined).

Examples
--------
>>> import numpy as np
>>> from qcar.sim import experiment, sweep
>>> from qcar.science import models, frf
>>> p = models.QuarterCarParams(m_s=20, m_u=10, k_s=2300, k_t=1.2e5, c=200)   # slowest decay 5 1/s
>>> lin = backends.LinearBackend.from_params(p, force_limit_N=np.inf)
>>> res = sweep.stepped_sine(lin, [5.0, 20.0], amplitude_m=0.001, sample_rate_Hz=1000.0)
>>> G = models.physical_model(p)
>>> exact = np.abs(frf.response(G, np.array([5.0, 20.0]), models.ACCELERATION, models.ROAD))
>>> bool(np.allclose(np.abs(res["gain"]), exact, rtol=1e-3))
True
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from qcar.sim import backends, runner, signals

from qcar.science import models
from qcar.sim.controller import DiscreteController
from qcar.sim.experiment import Experiment

__all__ = ["fit_phasor", "stepped_sine", "refined_peak"]

def fit_phasor(t: np.ndarray, y: np.ndarray, w: float) -> complex:
    """Complex amplitude a of y ≈ Re(a e^{jωt}) + c, by least squares.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    y : numpy.ndarray
        Samples at ``t`` (any unit).
    w : float
        Frequency ω [rad/s].

    Returns
    -------
    complex
        The phasor a, in the unit of ``y``.
    """
    M = np.column_stack([np.cos(w * t), -np.sin(w * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(M, y, rcond=None)
    return complex(coef[0], coef[1])


def stepped_sine(backend: Any, frequencies_rad_s: Sequence[float], *, amplitude_m: float, sample_rate_Hz: float,
                 controller: DiscreteController | None = None, output: str = models.ACCELERATION,
                 settle_s: float = 6.0, cycles: int = 10, seed: int = 0) -> dict[str, Any]:
    """Frequency response road -> ``output`` at each frequency, open or closed loop.

    Each frequency is one run from rest of ``settle_s`` plus ``cycles`` periods;
    the phasors are fitted over the whole periods after the settling time.

    Parameters
    ----------
    backend : Any
        A backend :func:`qcar.sim.runner.run` accepts (e.g.
        :class:`~qcar.sim.backends.LinearBackend`, :class:`~qcar.sim.backends.MujocoBackend`).
    frequencies_rad_s : sequence of float
        Sine frequencies [rad/s].
    amplitude_m : float
        Road sine amplitude [m].
    sample_rate_Hz : float
        Sample rate of the runs [Hz].
    controller : DiscreteController or None
        Closes the loop if given; open loop if ``None``.
    output : str
        Recorded signal to measure (a name of :mod:`qcar.science.models`).
    settle_s : float
        Settling time before the measurement [s].
    cycles : int
        Periods run after the settling time.
    seed : int
        Seed of the first run (the i-th frequency uses ``seed + i``).

    Returns
    -------
    dict of str to Any
        ``frequency_rad_s``, ``gain`` (complex G(jω) in the unit of ``output``
        per metre of road), ``peak_gain`` (largest |G|) and ``peak_frequency_rad_s``.
    """
    gains = []
    for i, w in enumerate(frequencies_rad_s):
        w = float(w)
        period = 2 * math.pi / w
        n_meas = max(1, int(round(cycles * period * sample_rate_Hz)))
        n_settle = int(round(settle_s * sample_rate_Hz))
        t = np.arange(n_settle + n_meas) / sample_rate_Hz
        exp = Experiment(f"sweep_{w:g}", sample_rate_Hz, road_m=signals.sine(t, amplitude_m, w),
                         controller=controller, seed=seed + i)
        rec = runner.run(exp, backend)
        # whole periods only, so the fit's regressors are orthogonal
        k_periods = int(math.floor((t[-1] - t[n_settle]) / period))
        sel = slice(n_settle, n_settle + max(2, int(round(k_periods * period * sample_rate_Hz))))
        a_out = fit_phasor(t[sel], rec.signals[output][sel], w)
        a_in = fit_phasor(t[sel], rec.signals[models.ROAD][sel], w)
        gains.append(a_out / a_in)
    g = np.array(gains)
    k = int(np.argmax(np.abs(g)))
    return {"frequency_rad_s": np.asarray(frequencies_rad_s, dtype=float), "gain": g,
            "peak_gain": float(np.abs(g[k])), "peak_frequency_rad_s": float(frequencies_rad_s[k])}


def refined_peak(backend: Any, coarse: Sequence[float], *, amplitude_m: float, sample_rate_Hz: float,
                 controller: DiscreteController | None = None, output: str = models.ACCELERATION,
                 n_fine: int = 9, **kw: Any) -> dict[str, Any]:
    """A coarse sweep, then a fine one around its peak; the measured norm is the largest gain seen.

    The fine sweep has ``n_fine`` geometrically spaced frequencies between the
    coarse peak's neighbours.

    Parameters
    ----------
    backend : Any
        A backend :func:`qcar.sim.runner.run` accepts.
    coarse : sequence of float
        Coarse frequencies [rad/s], ascending.
    amplitude_m : float
        Road sine amplitude [m].
    sample_rate_Hz : float
        Sample rate of the runs [Hz].
    controller : DiscreteController or None
        Closes the loop if given; open loop if ``None``.
    output : str
        Recorded signal to measure (a name of :mod:`qcar.science.models`).
    n_fine : int
        Number of fine frequencies.
    **kw : Any
        Passed to :func:`stepped_sine` (``settle_s``, ``cycles``, ``seed``).

    Returns
    -------
    dict of str to Any
        ``frequency_rad_s`` and ``gain`` of both sweeps sorted by frequency,
        ``measured_norm`` (largest |G|) and ``peak_frequency_rad_s``.
    """
    c = stepped_sine(backend, coarse, amplitude_m=amplitude_m, sample_rate_Hz=sample_rate_Hz,
                     controller=controller, output=output, **kw)
    w = np.asarray(coarse, dtype=float)
    k = int(np.argmax(np.abs(c["gain"])))
    lo, hi = w[max(k - 1, 0)], w[min(k + 1, w.size - 1)]
    fine_w = np.geomspace(lo, hi, n_fine)
    f = stepped_sine(backend, fine_w, amplitude_m=amplitude_m, sample_rate_Hz=sample_rate_Hz,
                     controller=controller, output=output, **kw)
    allw = np.concatenate([w, fine_w])
    allg = np.concatenate([c["gain"], f["gain"]])
    order = np.argsort(allw)
    j = int(np.argmax(np.abs(allg)))
    return {"frequency_rad_s": allw[order], "gain": allg[order], "measured_norm": float(np.abs(allg[j])),
            "peak_frequency_rad_s": float(allw[j])}
