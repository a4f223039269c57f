"""Independent verification of a plant-controller pair.

Every controller the project uses, whether printed in the thesis or
synthesised here, goes through :func:`verify_loop` before its numbers are
reported: closed-loop poles and stability first, then the H∞ norm by two
methods (which must agree), and the pole region where one is asked for.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control as ct
import numpy as np

from qcar.science import models, norms, plant

__all__ = [
    "METHOD_AGREEMENT_RTOL", "METHOD_AGREEMENT_ATOL", "MethodDisagreementError", "PoleRegion",
    "checked_norm", "pole_list", "verify_loop", "open_loop_norm",
]

# Two independent norm methods must agree to this relative tolerance before a
# value is reported (the replication's 1e-6 requirement).
METHOD_AGREEMENT_RTOL = 1e-6
# ... or to this absolute amount, for norms that are numerically zero (round-off ~1e-16
# of the loop's matrices; a relative test there compares noise with noise).
METHOD_AGREEMENT_ATOL = 1e-12


class MethodDisagreementError(RuntimeError):
    """The Hamiltonian and grid norms differ by more than METHOD_AGREEMENT_RTOL."""


@dataclass(frozen=True)
class PoleRegion:
    """Chilali-Gahinet region {λ : Re λ < max_real, |λ| < radius}; either bound may be left at ∞.

    Parameters
    ----------
    max_real : float
        Upper bound on the real part of every pole [rad/s] (e.g. ``-1.0`` for
        a decay rate of at least 1/s).
    radius : float
        Upper bound on the modulus of every pole [rad/s].

    Examples
    --------
    >>> import numpy as np
    >>> PoleRegion(max_real=-1.0, radius=100.0).contains(np.array([-2 + 3j, -2 - 3j]))
    True
    """

    max_real: float = math.inf
    radius: float = math.inf

    def contains(self, poles: np.ndarray) -> bool:
        """Whether every pole lies strictly inside the region.

        Parameters
        ----------
        poles : numpy.ndarray
            Poles (complex) [rad/s].

        Returns
        -------
        bool
            True if ``Re λ < max_real`` and ``|λ| < radius`` for all of them (also
            for an empty array).
        """
        p = np.asarray(poles)
        return bool(np.all(p.real < self.max_real) and np.all(np.abs(p) < self.radius))


def checked_norm(sys: ct.StateSpace, *, stable_only: bool, what: str) -> dict:
    """Norm by both methods, refused unless they agree; peak gain if not stable_only.

    Parameters
    ----------
    sys : control.StateSpace
        The system (a closed loop, usually).
    stable_only : bool
        True: the H∞ norm (:func:`qcar.science.norms.hinf_norm`, which refuses
        an unstable system); False: the L∞ peak gain of the frequency response
        (:func:`qcar.science.norms.peak_gain`), defined for unstable systems
        without imaginary-axis poles too.
    what : str
        Name of the system in error messages.

    Returns
    -------
    dict
        ``"value"`` (the Hamiltonian method's norm, in the units of the
        channel), ``"peak_frequency_rad_s"``, ``"grid_value"`` (the grid
        method's norm) and ``"method_rel_difference"`` (their relative
        difference, at least 1e-12, to two significant digits).

    Raises
    ------
    MethodDisagreementError
        If the two methods differ by more than :data:`METHOD_AGREEMENT_RTOL`
        (relative) and :data:`METHOD_AGREEMENT_ATOL` (absolute).
    """
    fn = norms.hinf_norm if stable_only else norms.peak_gain
    a = fn(sys, method="hamiltonian", what=what)
    b = fn(sys, method="grid", what=what)
    rel = abs(a.value - b.value) / max(abs(a.value), 1e-300)
    # A numerically zero norm (e.g. a loop that cancels the disturbance) has no relative
    # accuracy: differences below the absolute floor are agreement.
    if abs(a.value - b.value) <= METHOD_AGREEMENT_ATOL:
        rel = 0.0
    if rel > METHOD_AGREEMENT_RTOL:
        raise MethodDisagreementError(f"{what}: hamiltonian {a.value!r} vs grid {b.value!r} (rel {rel:.2e})")
    # Differences below 1e-12 are round-off whose digits vary between machines.
    return {"value": a.value, "peak_frequency_rad_s": a.peak_frequency_rad_s,
            "grid_value": b.value, "method_rel_difference": float(f"{max(rel, 1e-12):.1e}")}


def pole_list(p: np.ndarray) -> list[list[float]]:
    """Poles as sorted [real, imag] pairs (JSON has no complex numbers).

    Sorted by real part, then imaginary part, both rounded to 9 decimals for
    the ordering only.

    Parameters
    ----------
    p : numpy.ndarray
        Poles (complex) [rad/s, or dimensionless for a discrete system].

    Returns
    -------
    list of [float, float]
        ``[real, imag]`` of each pole.

    Examples
    --------
    >>> import numpy as np
    >>> pole_list(np.array([-1 + 2j, -3.0, -1 - 2j]))
    [[-3.0, 0.0], [-1.0, -2.0], [-1.0, 2.0]]
    """
    p = sorted(np.asarray(p), key=lambda z: (round(z.real, 9), round(z.imag, 9)))
    return [[float(z.real), float(z.imag)] for z in p]


def verify_loop(P: ct.StateSpace, K: ct.StateSpace, *, what: str,
                region: PoleRegion | None = None) -> dict:
    """Close ``u = K y`` on P and report stability, poles, norms and region.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``.
    K : control.StateSpace
        Controller ``y -> u``; its input and output counts fix nmeas and ncon.
    what : str
        Name of the loop in error messages.
    region : PoleRegion, optional
        A pole region to check as well.

    Returns
    -------
    dict
        ``stable``, ``poles``, ``unstable_poles`` (as :func:`pole_list`),
        ``hinf`` (``math.inf`` when unstable), ``peak_gain`` (the
        :func:`checked_norm` dictionary of the L∞ peak, finite for an unstable
        loop without imaginary-axis poles), ``order``, ``max_real_part``,
        ``max_abs_pole`` and, with a region, ``in_region``.

    Raises
    ------
    MethodDisagreementError
        From :func:`checked_norm` if the two norm methods disagree.
    """
    CL = plant.close_loop(P, K)
    p = norms.poles(CL)
    stable = norms.is_stable(CL)
    out = {
        "order": int(CL.nstates),
        "stable": stable,
        "poles": pole_list(p),
        "unstable_poles": pole_list(p[p.real >= 0]),
        "max_real_part": float(np.max(p.real)),
        "max_abs_pole": float(np.max(np.abs(p))),
        "peak_gain": checked_norm(CL, stable_only=False, what=f"{what} (L∞ peak)"),
    }
    out["hinf"] = checked_norm(CL, stable_only=True, what=what)["value"] if stable else math.inf
    if region is not None:
        out["in_region"] = region.contains(p)
    return out


def open_loop_norm(model: ct.StateSpace, *, performance: str = models.ACCELERATION,
                   what: str = "open loop") -> dict:
    """Road-to-performance H∞ norm of a model with ``u = 0``.

    Parameters
    ----------
    model : control.StateSpace
        A quarter-car model with inputs ``[ROAD, FORCE]`` (see
        :mod:`qcar.science.models`).
    performance : str
        The output whose norm is taken (default the body acceleration).
    what : str
        Name of the system in error messages.

    Returns
    -------
    dict
        As :func:`checked_norm`: ``"value"`` is the H∞ norm of the road -> output
        channel (e.g. [(m/s²)/m] for the acceleration).

    Raises
    ------
    UnstableSystemError
        From :func:`qcar.science.norms.hinf_norm` if the model is unstable.
    MethodDisagreementError
        If the two norm methods disagree.

    Examples
    --------
    >>> from qcar.science import models
    >>> r = open_loop_norm(models.physical_model(models.QuarterCarParams.tuned()))
    >>> bool(r["value"] > 0 and r["method_rel_difference"] <= 1e-6)
    True
    """
    P = plant.generalized_plant(model, performance=[performance])
    return checked_norm(plant.open_loop(P), stable_only=True, what=what)
