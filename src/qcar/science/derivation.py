"""The §4.2 equations of motion re-derived numerically, and Chapter 2's formulas as printed.

sympy is not a dependency, so the derivations are numerical but exact to
round-off: the energies of the Lagrangian (eq. 4.2, 4.3, 4.14, 4.19) are
quadratic in the coordinates, and a central second difference of a quadratic
is exact whatever the step.  Their Hessians give the mass, damping and
stiffness matrices of ``M q'' + C q' + K q = E_r x_r + E_F F`` with
``q = [x_s, x_u]``.  Newton's force balance (eq. 4.30, 4.32 with the element
laws 2.1 and 2.7) is a second, independent derivation: the net forces on the
two masses, differentiated with respect to positions, velocities and inputs.

The equations the thesis *prints* (eq. 4.22-4.23 from Lagrange, 4.31/4.33 and
4.34-4.35 from Newton) are written out here coefficient by coefficient, as
printed, so that the analysis stage can compare them with the derivations and
with the state space eq. 4.24/4.36 (which :func:`qcar.science.models.physical_model`
builds).  Chapter 2's one-degree-of-freedom formulas (eq. 2.9-2.13, 2.22,
2.30, 2.32) and eq. 4.40's printed output row are evaluated as printed too.

Examples
--------
>>> import numpy as np
>>> from qcar.science import derivation, models
>>> p = models.QuarterCarParams(m_s=23, m_u=7, k_s=1900, k_t=6100, c=37)
>>> A, B = derivation.state_space(derivation.lagrange(p))
>>> G = models.physical_model(p)
>>> bool(np.allclose(A, G.A, rtol=1e-9, atol=1e-9) and np.allclose(B, G.B, rtol=1e-9, atol=1e-12))
True
>>> round(derivation.zeta_eq_2_13(m=20, k=100, c=20), 6), round(derivation.zeta_eq_2_9(m=20, k=100, c=20), 6)
(0.447214, 0.223607)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from qcar.science.models import QuarterCarParams

__all__ = [
    "SecondOrder", "kinetic_energy", "potential_energy", "dissipation_energy", "active_force_term",
    "lagrange", "net_forces", "newton", "state_space", "printed_eq_4_22", "printed_eq_4_31",
    "printed_eq_4_34", "printed_z_T_eq_4_40", "zeta_eq_2_9", "zeta_eq_2_13", "zeta_eq_2_14",
    "amplitude_eq_2_22", "phase_eq_2_23", "transmissibility_eq_2_30",
    "force_transmissibility_eq_2_32",
]


@dataclass(frozen=True)
class SecondOrder:
    """``M q'' + C q' + K q = E_road x_r + E_force F`` with ``q = [x_s, x_u]``.

    Parameters
    ----------
    M : numpy.ndarray
        2×2 mass matrix [kg].
    C : numpy.ndarray
        2×2 damping matrix [N·s/m].
    K : numpy.ndarray
        2×2 stiffness matrix [N/m].
    E_road : numpy.ndarray
        Length-2 road-displacement coupling [N/m].
    E_force : numpy.ndarray
        Length-2 actuator-force coupling [-].
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    E_road: np.ndarray
    E_force: np.ndarray

    def matrices(self) -> dict[str, np.ndarray]:
        """The five coefficient arrays by name.

        Returns
        -------
        dict of str to numpy.ndarray
            ``"M"``, ``"C"``, ``"K"``, ``"E_road"``, ``"E_force"`` (the arrays
            themselves, not copies).
        """
        return {"M": self.M, "C": self.C, "K": self.K, "E_road": self.E_road, "E_force": self.E_force}


# ---------------------------------------------------------------- the Lagrangian (§4.2)


def kinetic_energy(p: QuarterCarParams, qd: np.ndarray) -> float:
    """Eq. 4.2: ``KE = ½ m_s x_s'² + ½ m_u x_u'²``.

    Parameters
    ----------
    p : QuarterCarParams
        Masses m_s, m_u [kg], stiffnesses k_s, k_t [N/m] and damping c [N·s/m].
    qd : numpy.ndarray
        Velocities ``[x_s', x_u']`` [m/s].

    Returns
    -------
    float
        Kinetic energy [J].
    """
    return 0.5 * p.m_s * qd[0] ** 2 + 0.5 * p.m_u * qd[1] ** 2


def potential_energy(p: QuarterCarParams, q: np.ndarray, x_r: float) -> float:
    """Eq. 4.3: ``PE = ½ k_s (x_s - x_u)² + ½ k_t (x_u - x_r)²``.

    Parameters
    ----------
    p : QuarterCarParams
        Masses m_s, m_u [kg], stiffnesses k_s, k_t [N/m] and damping c [N·s/m].
    q : numpy.ndarray
        Positions ``[x_s, x_u]`` [m].
    x_r : float
        Road displacement [m].

    Returns
    -------
    float
        Potential energy stored in the suspension spring and the tyre [J].
    """
    return 0.5 * p.k_s * (q[0] - q[1]) ** 2 + 0.5 * p.k_t * (q[1] - x_r) ** 2


def dissipation_energy(p: QuarterCarParams, qd: np.ndarray) -> float:
    """Rayleigh's function ``DE = ½ c (x_s' - x_u')²``, whose gradient is eq. 4.14.

    Parameters
    ----------
    p : QuarterCarParams
        Masses m_s, m_u [kg], stiffnesses k_s, k_t [N/m] and damping c [N·s/m].
    qd : numpy.ndarray
        Velocities ``[x_s', x_u']`` [m/s].

    Returns
    -------
    float
        Rayleigh dissipation function [W], half the dissipated power.
    """
    return 0.5 * p.c * (qd[0] - qd[1]) ** 2


def active_force_term(q: np.ndarray, F: float) -> float:
    """The term eq. 4.19 adds to KE: ``F (x_s - x_u)``; ``-∂/∂q`` of it enters eq. 4.1.

    Parameters
    ----------
    q : numpy.ndarray
        Positions ``[x_s, x_u]`` [m].
    F : float
        Actuator force [N].

    Returns
    -------
    float
        ``F (x_s - x_u)`` [J].
    """
    return F * (q[0] - q[1])


def _hessian(f: Callable[[np.ndarray], float], n: int, h: float) -> np.ndarray:
    """Central second differences of ``f`` at 0 (exact for a quadratic form)."""
    H = np.zeros((n, n))
    E = np.eye(n) * h
    for i in range(n):
        for j in range(n):
            H[i, j] = (f(E[i] + E[j]) - f(E[i] - E[j]) - f(-E[i] + E[j]) + f(-E[i] - E[j])) / (4 * h * h)
    return H


def lagrange(p: QuarterCarParams, h: float = 1e-3) -> SecondOrder:
    """The equations of motion from eq. 4.1 with the energies eq. 4.2, 4.3, 4.14, 4.19.

    ``d/dt ∂KE/∂q' - ∂KE/∂q + ∂PE/∂q + ∂DE/∂q' = 0`` with the quadratic
    energies gives ``M = ∂²KE/∂q'²``, ``C = ∂²DE/∂q'²``, ``K = ∂²PE/∂q²``,
    road coupling ``-∂²PE/∂q∂x_r`` and force coupling ``∂²(F(x_s-x_u))/∂q∂F``
    (the active term sits in KE, so ``-∂KE/∂q`` moves it to the right-hand
    side with a plus sign).  Every derivative is a finite difference of the
    scalar energy functions above, not a formula typed in.

    Parameters
    ----------
    p : QuarterCarParams
        Masses m_s, m_u [kg], stiffnesses k_s, k_t [N/m] and damping c [N·s/m].
    h : float
        Finite-difference step (in the coordinates' own units, m or m/s); any
        step is exact up to round-off because the energies are quadratic.

    Returns
    -------
    SecondOrder
        The derived ``M``, ``C``, ``K``, ``E_road``, ``E_force``.
    """
    M = _hessian(lambda v: kinetic_energy(p, v), 2, h)
    C = _hessian(lambda v: dissipation_energy(p, v), 2, h)
    K = _hessian(lambda v: potential_energy(p, v, 0.0), 2, h)
    # Mixed derivatives with respect to (q, x_r) and (q, F): Hessians over the extended variable.
    Hr = _hessian(lambda v: potential_energy(p, v[:2], v[2]), 3, h)
    HF = _hessian(lambda v: active_force_term(v[:2], v[2]), 3, h)
    return SecondOrder(M=M, C=C, K=K, E_road=-Hr[:2, 2], E_force=HF[:2, 2])


def net_forces(p: QuarterCarParams, q: np.ndarray, qd: np.ndarray, x_r: float, F: float) -> np.ndarray:
    """Newton (eq. 4.30, 4.32): the net force on the body and on the unsprung mass.

    Element laws: spring ``k (x_2 - x_1)`` (eq. 2.1), damper ``c (x_2' - x_1')``
    (eq. 2.7), both acting to restore; the actuator pushes the body up (+F)
    and the unsprung mass down (-F), as in eq. 4.30-4.32.

    Parameters
    ----------
    p : QuarterCarParams
        Masses m_s, m_u [kg], stiffnesses k_s, k_t [N/m] and damping c [N·s/m].
    q : numpy.ndarray
        Positions ``[x_s, x_u]`` [m].
    qd : numpy.ndarray
        Velocities ``[x_s', x_u']`` [m/s].
    x_r : float
        Road displacement [m].
    F : float
        Actuator force [N].

    Returns
    -------
    numpy.ndarray
        ``[force on the body, force on the unsprung mass]`` [N].
    """
    spring = p.k_s * (q[0] - q[1])
    damper = p.c * (qd[0] - qd[1])
    tyre = p.k_t * (q[1] - x_r)
    return np.array([-spring - damper + F, spring + damper - tyre - F])


def newton(p: QuarterCarParams, h: float = 1e-3) -> SecondOrder:
    """The equations of motion from Newton's second law, ``M q'' = net_forces``.

    The net force is linear, so central first differences give its Jacobians
    exactly: ``K = -∂f/∂q``, ``C = -∂f/∂q'``, ``E_road = ∂f/∂x_r``,
    ``E_force = ∂f/∂F``; ``M = diag(m_s, m_u)`` (point masses).

    Parameters
    ----------
    p : QuarterCarParams
        Masses m_s, m_u [kg], stiffnesses k_s, k_t [N/m] and damping c [N·s/m].
    h : float
        Finite-difference step (m, m/s or N by coordinate); exact up to
        round-off for any step because the forces are linear.

    Returns
    -------
    SecondOrder
        The derived ``M``, ``C``, ``K``, ``E_road``, ``E_force``.
    """
    z2 = np.zeros(2)

    def jac(fun: Callable[[np.ndarray], np.ndarray], n: int) -> np.ndarray:
        E = np.eye(n) * h
        return np.column_stack([(fun(E[i]) - fun(-E[i])) / (2 * h) for i in range(n)])

    K = -jac(lambda v: net_forces(p, v, z2, 0.0, 0.0), 2)
    C = -jac(lambda v: net_forces(p, z2, v, 0.0, 0.0), 2)
    E_road = jac(lambda v: net_forces(p, z2, z2, v[0], 0.0), 1)[:, 0]
    E_force = jac(lambda v: net_forces(p, z2, z2, 0.0, v[0]), 1)[:, 0]
    return SecondOrder(M=np.diag([p.m_s, p.m_u]), C=C, K=K, E_road=E_road, E_force=E_force)


def state_space(eom: SecondOrder) -> tuple[np.ndarray, np.ndarray]:
    """``(A, B)`` with states ``[x_s, x_u, x_s', x_u']`` and inputs ``[x_r, F]`` (eq. 4.24).

    Parameters
    ----------
    eom : SecondOrder
        Equations of motion; ``M`` must be invertible.

    Returns
    -------
    A : numpy.ndarray
        4×4 state matrix ``[[0, I], [-M⁻¹K, -M⁻¹C]]``.
    B : numpy.ndarray
        4×2 input matrix ``[[0], [M⁻¹ [E_road, E_force]]]``.

    Raises
    ------
    numpy.linalg.LinAlgError
        If ``M`` is singular.
    """
    Minv = np.linalg.inv(eom.M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ eom.K, -Minv @ eom.C]])
    B = np.vstack([np.zeros((2, 2)), Minv @ np.column_stack([eom.E_road, eom.E_force])])
    return A, B


# ---------------------------------------------------------------- the equations as printed


def _rows(p: QuarterCarParams, rows: list[dict[str, list[float] | float]]) -> SecondOrder:
    return SecondOrder(
        M=np.array([r["M"] for r in rows], dtype=float), C=np.array([r["C"] for r in rows], dtype=float),
        K=np.array([r["K"] for r in rows], dtype=float),
        E_road=np.array([r["E_road"] for r in rows], dtype=float),
        E_force=np.array([r["E_force"] for r in rows], dtype=float))


def printed_eq_4_22(p: QuarterCarParams) -> SecondOrder:
    """Eq. 4.22-4.23 (Lagrange, active, with damping), as printed.

    4.22: ``m_s x_s'' + c x_s' - c x_u' - k_s x_u + k_s x_s - F = 0``;
    4.23: ``m_u x_u'' + c x_u' - c x_s' - k_t x_r + (k_s+k_t) x_u - k_s x_s + F = 0``.

    Parameters
    ----------
    p : QuarterCarParams
        Masses m_s, m_u [kg], stiffnesses k_s, k_t [N/m] and damping c [N·s/m].

    Returns
    -------
    SecondOrder
        The printed coefficients moved to ``M q'' + C q' + K q = E_road x_r + E_force F``.
    """
    s, u, ks, kt, c = p.m_s, p.m_u, p.k_s, p.k_t, p.c
    return _rows(p, [
        {"M": [s, 0], "C": [c, -c], "K": [ks, -ks], "E_road": 0.0, "E_force": 1.0},
        {"M": [0, u], "C": [-c, c], "K": [-ks, ks + kt], "E_road": kt, "E_force": -1.0},
    ])


def printed_eq_4_31(p: QuarterCarParams) -> SecondOrder:
    """Eq. 4.31 and 4.33 (Newton, first written out), as printed.

    4.31: ``m_s x_s'' = k_s (x_s - x_u) - c (x_s' - x_u') + F``;
    4.33: ``m_u x_u'' = k_s (x_u - x_s) - c (x_u' - x_s') - k_t (x_u - x_r) - F``.
    Moved to the form ``M q'' + C q' + K q = ...``.

    Parameters
    ----------
    p : QuarterCarParams
        Masses m_s, m_u [kg], stiffnesses k_s, k_t [N/m] and damping c [N·s/m].

    Returns
    -------
    SecondOrder
        The printed coefficients, sign errors included.
    """
    s, u, ks, kt, c = p.m_s, p.m_u, p.k_s, p.k_t, p.c
    return _rows(p, [
        {"M": [s, 0], "C": [c, -c], "K": [-ks, ks], "E_road": 0.0, "E_force": 1.0},
        {"M": [0, u], "C": [-c, c], "K": [ks, -ks + kt], "E_road": kt, "E_force": -1.0},
    ])


def printed_eq_4_34(p: QuarterCarParams) -> SecondOrder:
    """Eq. 4.34-4.35 (Newton, collected), as printed.

    4.34: ``m_s x_s'' = -c x_s' + c x_u' - k_s x_s + k_s x_u - F``;
    4.35: ``m_u x_u'' = c x_s' - c x_u' + k_s x_s - (k_s+k_t) x_u + k_t x_r + F``.

    Parameters
    ----------
    p : QuarterCarParams
        Masses m_s, m_u [kg], stiffnesses k_s, k_t [N/m] and damping c [N·s/m].

    Returns
    -------
    SecondOrder
        The printed coefficients moved to ``M q'' + C q' + K q = E_road x_r + E_force F``.
    """
    s, u, ks, kt, c = p.m_s, p.m_u, p.k_s, p.k_t, p.c
    return _rows(p, [
        {"M": [s, 0], "C": [c, -c], "K": [ks, -ks], "E_road": 0.0, "E_force": -1.0},
        {"M": [0, u], "C": [-c, c], "K": [-ks, ks + kt], "E_road": kt, "E_force": 1.0},
    ])


def printed_z_T_eq_4_40(p: QuarterCarParams) -> np.ndarray:
    """Eq. 4.40's output row for ``x_s'' + (x_s - x_u)``, as printed: ``[(-k_s+m_s)/m_s, (k_s-m_s)/m_s, 0, 0]``.

    Parameters
    ----------
    p : QuarterCarParams
        Uses m_s [kg] and k_s [N/m].

    Returns
    -------
    numpy.ndarray
        Length-4 row over the states ``[x_s, x_u, x_s', x_u']``.
    """
    return np.array([(-p.k_s + p.m_s) / p.m_s, (p.k_s - p.m_s) / p.m_s, 0.0, 0.0])


# ---------------------------------------------------------------- Chapter 2, one degree of freedom


def zeta_eq_2_9(m: float, k: float, c: float) -> float:
    """Eq. 2.9 with 2.11: ``ζ = c / c_c``, ``c_c = 2 m sqrt(k/m)``.

    Parameters
    ----------
    m : float
        Mass [kg].
    k : float
        Stiffness [N/m].
    c : float
        Viscous damping [N·s/m].

    Returns
    -------
    float
        Damping ratio ζ [-].
    """
    return float(c / (2.0 * m * np.sqrt(k / m)))


def zeta_eq_2_13(m: float, k: float, c: float) -> float:
    """Eq. 2.13 as printed: ``ζ_s = c_s / sqrt(m_s k_s)``.

    Parameters
    ----------
    m : float
        Mass [kg].
    k : float
        Stiffness [N/m].
    c : float
        Viscous damping [N·s/m].

    Returns
    -------
    float
        The printed ratio, twice eq. 2.9's ζ [-].
    """
    return float(c / np.sqrt(m * k))


def zeta_eq_2_14(m_s: float, m_u: float, c_s: float, c_t: float, zeta_s: float) -> float:
    """Eq. 2.14 as printed: ``ζ_u = (m_s c_t) / (m_u c_s) ζ_s``.

    Parameters
    ----------
    m_s, m_u : float
        Sprung and unsprung mass [kg].
    c_s, c_t : float
        Suspension and tyre damping [N·s/m].
    zeta_s : float
        Sprung-mass damping ratio [-].

    Returns
    -------
    float
        Unsprung-mass damping ratio ζ_u [-].
    """
    return float(m_s * c_t / (m_u * c_s) * zeta_s)


def amplitude_eq_2_22(r: np.ndarray, zeta: float) -> np.ndarray:
    """Eq. 2.22: ``x k / f_0 = 1 / sqrt((1 - r²)² + (2 ζ r)²)``.

    Parameters
    ----------
    r : numpy.ndarray
        Frequency ratio ω/ω_n [-].
    zeta : float
        Damping ratio [-].

    Returns
    -------
    numpy.ndarray
        Dimensionless amplitude ``x k / f_0``, same shape as ``r``.
    """
    r = np.asarray(r, dtype=float)
    return 1.0 / np.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2)


def phase_eq_2_23(r: np.ndarray, zeta: float) -> np.ndarray:
    """Eq. 2.23 with the lag sign of eq. 2.24-2.26: ``φ = -atan2(2 ζ r, 1 - r²)`` [rad].

    Parameters
    ----------
    r : numpy.ndarray
        Frequency ratio ω/ω_n [-].
    zeta : float
        Damping ratio [-].

    Returns
    -------
    numpy.ndarray
        Phase in (-π, 0] [rad], same shape as ``r``.
    """
    r = np.asarray(r, dtype=float)
    return -np.arctan2(2 * zeta * r, 1 - r**2)


def transmissibility_eq_2_30(r: np.ndarray, zeta: float) -> np.ndarray:
    """Eq. 2.30: ``TR_d = sqrt(1 + (2ζr)²) / sqrt((1 - r²)² + (2ζr)²)``.

    Parameters
    ----------
    r : numpy.ndarray
        Frequency ratio ω/ω_n [-].
    zeta : float
        Damping ratio [-].

    Returns
    -------
    numpy.ndarray
        Displacement transmissibility [-], same shape as ``r``.
    """
    r = np.asarray(r, dtype=float)
    return np.sqrt(1 + (2 * zeta * r) ** 2) / np.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2)


def force_transmissibility_eq_2_32(r: np.ndarray, zeta: float) -> np.ndarray:
    """Eq. 2.32: ``TR_f = TR_d r²``.

    Parameters
    ----------
    r : numpy.ndarray
        Frequency ratio ω/ω_n [-].
    zeta : float
        Damping ratio [-].

    Returns
    -------
    numpy.ndarray
        Force transmissibility [-], same shape as ``r``.
    """
    r = np.asarray(r, dtype=float)
    return transmissibility_eq_2_30(r, zeta) * r**2
