"""Low-order output feedback (static and first order) by direct search on the H∞ norm, verified.

§6.2 proposes "a low-order output feedback controller" as future work.  The
fixed-order H∞ problem is non-convex; here it is solved the plain way:
Nelder-Mead on the closed-loop H∞ norm over a positive parametrisation, from
several starts, unstable loops penalised, the best result verified
independently (:func:`qcar.science.synthesis.verify_controller`).

K_static(s) = k;  K_first(s) = k (s + a) / (s + b), a, b > 0.

Examples
--------
>>> import control as ct
>>> from qcar.science import loworder
>>> P = ct.ss([[1.0]], [[0.5, 2.0]], [[1.0], [1.0]], [[0.0, 1.0], [1.0, 0.0]])
>>> res = loworder.static_gain(P, starts=(-1.0,))
>>> res.verified and res.achieved_norm < 2.0
True
"""

from __future__ import annotations

import math
from typing import Sequence

import control as ct
import numpy as np
from scipy.optimize import minimize

from qcar.science import norms, plant, synthesis
from qcar.science.synthesis import SynthesisError, SynthesisResult

__all__ = [
    "PENALTY", "static_gain", "first_order",
]

PENALTY = 1e12


def _norm(P: ct.StateSpace, K: ct.StateSpace) -> float:
    CL = plant.close_loop(P, K)
    if not norms.is_stable(CL, margin=1e-6):
        return PENALTY
    try:
        return norms.hinf_norm(CL).value
    except Exception:
        return PENALTY


def _best(P: ct.StateSpace, make, starts: Sequence[np.ndarray], what: str) -> SynthesisResult:
    best = None
    for x0 in starts:
        sol = minimize(lambda x: _norm(P, make(x)), np.asarray(x0, dtype=float), method="Nelder-Mead",
                       options={"xatol": 1e-4, "fatol": 1e-6, "maxiter": 600, "maxfev": 600})
        if best is None or sol.fun < best.fun:
            best = sol
    if best is None or best.fun >= PENALTY:
        raise SynthesisError(f"{what}: no stabilising controller found from {len(starts)} starts")
    K = make(best.x)
    ok, value, poles, why = synthesis.verify_controller(P, K, best.fun, what=what)
    if not ok:
        raise SynthesisError(f"{what}: verification failed: {why}")
    return SynthesisResult(K=K, gamma=best.fun, achieved_norm=value, method=f"{what} (Nelder-Mead)",
                           verified=True, closed_loop_poles=poles, info={"x": best.x.tolist(), "nfev": int(best.nfev)})


def static_gain(P: ct.StateSpace, starts: Sequence[float] = (-10.0, -100.0, -1000.0, 10.0)) -> SynthesisResult:
    """The best static output feedback u = k y.

    Nelder-Mead on the closed-loop H∞ norm from each start; an unstable loop
    (or one whose norm cannot be computed) costs :data:`PENALTY`.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]`` with one measurement (last
        output) and one control (last input).
    starts : sequence of float
        Initial gains k (in the units of u per unit of y).

    Returns
    -------
    SynthesisResult
        The verified controller ``K``, ``gamma`` and ``achieved_norm`` (the
        closed-loop H∞ norm of the best start), the closed-loop poles, and
        ``info["x"]`` (the optimiser's parameters) and ``info["nfev"]``.

    Raises
    ------
    SynthesisError
        If no start reaches a stabilising controller, or the best one fails the
        independent verification.
    """
    return _best(P, lambda x: ct.ss([], [], [], [[x[0]]]), [np.array([s]) for s in starts], "static output feedback")


def first_order(P: ct.StateSpace, starts: Sequence[tuple[float, float, float]] = ((-100.0, 1.0, 10.0),
                                                                                  (-1000.0, 10.0, 100.0),
                                                                                  (-100.0, 10.0, 1.0))) -> SynthesisResult:
    """The best K(s) = k (s + a) / (s + b) with a, b > 0 (parametrised by log a, log b).

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]`` with one measurement (last
        output) and one control (last input).
    starts : sequence of (float, float, float)
        Initial ``(k, a, b)``: gain (units of u per unit of y) and the zero and
        pole ``-a``, ``-b`` [rad/s], a, b > 0.

    Returns
    -------
    SynthesisResult
        The verified controller ``K``, ``gamma`` and ``achieved_norm`` (the
        closed-loop H∞ norm of the best start), the closed-loop poles, and
        ``info["x"]`` (the optimiser's parameters) and ``info["nfev"]``.

    Raises
    ------
    SynthesisError
        If no start reaches a stabilising controller, or the best one fails the
        independent verification.
    """
    def make(x):
        k, a, b = x[0], math.exp(x[1]), math.exp(x[2])
        return ct.ss([[-b]], [[1.0]], [[k * (a - b)]], [[k]])
    return _best(P, make, [np.array([k, math.log(a), math.log(b)]) for k, a, b in starts], "first-order output feedback")
