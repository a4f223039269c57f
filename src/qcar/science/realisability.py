"""Can a controller be realised on a sampled rig?  Gains and rates against a DAQ, a sensor and an actuator.

§5.2.2 says of the tuned model's controller that its "gain is too high to be
realized in the real system" without saying by what measure.  This module
puts numbers on the readings a control engineer would check for a controller
``K: deflection [m] -> force [N]`` run on a DAQ at ``sample_rate_Hz``:

* its peak gain ``sup |K(jω)|`` and high-frequency gain (``|D|`` and
  ``|K(jω_N)|`` at the Nyquist frequency ``ω_N = π f_s``);
* the force a deflection signal of one sensor quantisation step commands at the
  controller's worst frequency, ``q sup |K(jω)|``;
* the rms force the sensor's white noise (std σ per sample) commands through
  the controller discretised with a zero-order hold,
  ``σ_F² = σ² (1/π) ∫_0^π |K_d(e^{jθ})|² dθ`` (for a stable controller the
  stationary variance; for an unstable one a formal value: the loop, not the
  controller alone, would have to keep it bounded);
* the fastest controller pole against the Nyquist frequency, beyond which the
  sampled controller cannot represent it.

Examples
--------
>>> import control as ct
>>> r = assess(ct.ss([], [], [], [[2000.0]]), sample_rate_Hz=1000.0, quantum_m=1e-6, noise_std_m=2e-5,
...            force_limit_N=137.0)
>>> r["peak_gain_N_per_m"], round(r["noise_force_rms_N"], 9), r["too_high"]
(2000.0, 0.04, [False, False, False])
"""

from __future__ import annotations

import math
from typing import Any

import control as ct
import numpy as np

from qcar.science import models, norms

__all__ = [
    "CRITERIA", "zoh_controller", "noise_force_rms", "assess",
]

CRITERIA = ("quantisation_step_force_exceeds_limit", "noise_force_exceeds_limit", "fastest_pole_beyond_nyquist")


def zoh_controller(K: ct.StateSpace, sample_rate_Hz: float) -> ct.StateSpace:
    """K discretised with a zero-order hold at ``sample_rate_Hz`` (what a DAQ running it computes).

    Parameters
    ----------
    K : control.StateSpace
        Continuous-time controller.
    sample_rate_Hz : float
        Sample rate [Hz]; the sample time is its inverse.

    Returns
    -------
    control.StateSpace
        ``(Ad, Bd, C, D)`` with ``dt = 1/sample_rate_Hz`` (:func:`qcar.science.models.zoh`);
        signal names are not kept.
    """
    dt = 1.0 / float(sample_rate_Hz)
    if K.nstates == 0:
        return ct.ss([], [], [], np.asarray(K.D, dtype=float), dt)
    Ad, Bd = models.zoh(K, dt)
    return ct.ss(Ad, Bd, np.asarray(K.C, dtype=float), np.asarray(K.D, dtype=float), dt)


def noise_force_rms(K: ct.StateSpace, *, sample_rate_Hz: float, noise_std_m: float, n_points: int = 200001) -> float:
    """RMS force [N] of the ZOH-discretised K driven by white measurement noise of std ``noise_std_m`` per sample.

    ``σ_F = σ sqrt((1/π) ∫_0^π |K_d(e^{jθ})|² dθ)`` by the trapezoidal rule on
    ``n_points`` frequencies (Parseval: the sum of the squared impulse
    response when K_d is stable).

    Parameters
    ----------
    K : control.StateSpace
        Continuous-time SISO controller, deflection [m] -> force [N].
    sample_rate_Hz : float
        The DAQ's sample rate [Hz].
    noise_std_m : float
        Standard deviation of the sensor noise per sample [m].
    n_points : int
        Number of frequencies of the trapezoidal rule on [0, π], at least 3.

    Returns
    -------
    float
        RMS force [N] (a formal value for an unstable K, see the module
        docstring).

    Raises
    ------
    ValueError
        If ``n_points`` is below 3.

    Examples
    --------
    >>> import control as ct
    >>> round(noise_force_rms(ct.ss([], [], [], [[100.0]]), sample_rate_Hz=1000.0, noise_std_m=1e-3), 12)
    0.1
    """
    if n_points < 3:
        raise ValueError(f"n_points must be >= 3, got {n_points!r}")
    Kd = zoh_controller(K, sample_rate_Hz)
    theta = np.linspace(0.0, np.pi, int(n_points))
    H = norms.frequency_response(Kd, theta * float(sample_rate_Hz))[:, 0, 0]
    return float(noise_std_m) * math.sqrt(float(np.trapezoid(np.abs(H) ** 2, theta)) / np.pi)


def assess(K: ct.StateSpace, *, sample_rate_Hz: float, quantum_m: float, noise_std_m: float, force_limit_N: float,
           noise_sigmas: float = 3.0) -> dict[str, Any]:
    """Gains, noise force and pole speed of a SISO controller ``y [m] -> u [N]``, each against its limit.

    Parameters
    ----------
    K : control.StateSpace
        Continuous-time SISO controller (deflection in m to force in N).
    sample_rate_Hz : float
        The DAQ's rate; the Nyquist frequency is π ``sample_rate_Hz`` rad/s.
    quantum_m, noise_std_m : float
        The deflection sensor's quantisation step and white-noise std [m].
    force_limit_N : float
        The actuator's force limit the commanded forces are compared with.
    noise_sigmas : float
        The noise force counts as exceeding the limit when ``noise_sigmas``
        times its rms does (3: Gaussian noise exceeds 3σ 0.27 % of the time).

    Returns
    -------
    dict
        The quantities, ``too_high`` (one boolean per :data:`CRITERIA`, True
        where the controller exceeds that limit) and ``realisable`` (their negation).
        The quantities carry their unit in the key (``peak_gain_N_per_m``,
        ``noise_force_rms_N``, ``fastest_pole_rad_s``, ...), with the values
        at which each criterion would flip (``quantum_at_limit_m``,
        ``noise_std_at_limit_m``, ``sample_rate_at_limit_Hz``).

    Raises
    ------
    ValueError
        If ``K`` is not SISO, or a rate, step, std, limit or ``noise_sigmas``
        is not a finite number > 0 (the message names it).
    UnstableSystemError
        From :func:`qcar.science.norms.peak_gain` if K has a pole on the
        imaginary axis (e.g. an integrator), whose peak gain is infinite.
    """
    if K.ninputs != 1 or K.noutputs != 1:
        raise ValueError(f"K must be SISO (deflection -> force), got {K.ninputs} inputs and {K.noutputs} outputs")
    for name, v in (("sample_rate_Hz", sample_rate_Hz), ("quantum_m", quantum_m), ("noise_std_m", noise_std_m),
                    ("force_limit_N", force_limit_N), ("noise_sigmas", noise_sigmas)):
        if not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
    w_nyq = math.pi * float(sample_rate_Hz)
    poles = norms.poles(K)
    peak = norms.peak_gain(K, what=f"controller {K.name}")
    fastest = float(np.max(np.abs(poles))) if poles.size else 0.0
    noise_rms = noise_force_rms(K, sample_rate_Hz=sample_rate_Hz, noise_std_m=noise_std_m)
    q_force = float(quantum_m) * peak.value
    too_high = [bool(q_force > force_limit_N), bool(noise_sigmas * noise_rms > force_limit_N), bool(fastest > w_nyq)]
    return {
        "poles": [[float(p.real), float(p.imag)] for p in poles],
        "stable": bool(np.all(poles.real < 0)),
        "peak_gain_N_per_m": float(peak.value),
        "peak_frequency_rad_s": float(peak.peak_frequency_rad_s),
        "dc_gain_N_per_m": float(abs(norms.frequency_response(K, [0.0])[0, 0, 0])),
        "feedthrough_D_N_per_m": float(np.asarray(K.D)[0, 0]),
        "gain_at_nyquist_N_per_m": float(abs(norms.frequency_response(K, [w_nyq])[0, 0, 0])),
        "nyquist_rad_s": w_nyq,
        "fastest_pole_rad_s": fastest,
        "fastest_pole_times_sample_period": fastest / float(sample_rate_Hz),
        "quantisation_step_force_N": q_force,
        "noise_force_rms_N": noise_rms,
        "noise_force_N": noise_sigmas * noise_rms,
        "force_limit_N": float(force_limit_N),
        # where each criterion would flip: the margins behind the booleans
        "quantum_at_limit_m": float(force_limit_N) / peak.value if peak.value > 0 else math.inf,
        "noise_std_at_limit_m": (float(force_limit_N) * float(noise_std_m) / (noise_sigmas * noise_rms)
                                 if noise_rms > 0 else math.inf),
        "sample_rate_at_limit_Hz": fastest / math.pi,
        "criteria": list(CRITERIA),
        "too_high": too_high,
        "realisable": [not x for x in too_high],
    }
