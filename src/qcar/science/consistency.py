"""Consistency checks between the thesis's parameters, matrices and formulas.

The §4.2 model has a fixed structure (eq. 4.24), so its matrices determine the
physical ratios; these functions invert that structure and evaluate the
thesis's closed-form formulas, so that the analysis stages can compare what
the thesis prints in different places.
"""

from __future__ import annotations

import math

import numpy as np

from qcar.science.models import QuarterCarParams

__all__ = [
    "implied_ratios", "parameters_from_matrices", "damping_from_denominator",
    "natural_frequencies_eq_2_27_as_printed", "natural_frequencies_corrected",
]


def implied_ratios(A: np.ndarray, B: np.ndarray) -> dict[str, float]:
    """Physical ratios read off matrices with the structure of eq. 4.24.

    ``B`` has the road column first and, if present, the force column second.
    Where the structure determines a ratio twice (the mass ratio from the
    springs and from the damping), both readings are returned.

    Parameters
    ----------
    A : numpy.ndarray
        4×4 state matrix, states ``(x_s, x_u, v_s, v_u)`` as in eq. 4.24.
    B : numpy.ndarray
        4×1 or 4×2 input matrix: road displacement column, then (optionally)
        the actuator force column.

    Returns
    -------
    dict of str to float
        Ratio name -> value.  Always ``"k_s/m_s"``, ``"k_s/m_u"``,
        ``"(k_s+k_t)/m_u"``, ``"c/m_s"``, ``"c/m_u"`` [1/s² or 1/s],
        ``"k_t/m_u (from B)"``, ``"k_t/m_u (from A)"`` [1/s²] and the two
        mass ratios ``"m_u/m_s (from springs)"``, ``"m_u/m_s (from damping)"``
        (NaN when ``c/m_u`` is zero); with a force column also
        ``"1/m_s (from B)"`` and ``"-1/m_u (from B)"`` [1/kg].

    Examples
    --------
    >>> from qcar.science import models
    >>> p = models.QuarterCarParams.tuned()
    >>> A, B = models.physical_model(p).A, models.physical_model(p).B
    >>> r = implied_ratios(A, B)
    >>> bool(abs(r["m_u/m_s (from springs)"] - p.m_u / p.m_s) < 1e-12)
    True
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    r = {
        "k_s/m_s": -A[2, 0],
        "k_s/m_u": A[3, 0],
        "(k_s+k_t)/m_u": -A[3, 1],
        "c/m_s": -A[2, 2],
        "c/m_u": A[3, 2],
        "k_t/m_u (from B)": B[3, 0],
        "k_t/m_u (from A)": -A[3, 1] - A[3, 0],
    }
    r["m_u/m_s (from springs)"] = r["k_s/m_s"] / r["k_s/m_u"]
    r["m_u/m_s (from damping)"] = r["c/m_s"] / r["c/m_u"] if r["c/m_u"] else math.nan
    if B.shape[1] > 1:
        r["1/m_s (from B)"] = B[2, 1]
        r["-1/m_u (from B)"] = B[3, 1]
    return {k: float(v) for k, v in r.items()}


def parameters_from_matrices(A: np.ndarray, B: np.ndarray) -> QuarterCarParams:
    """The unique (m_s, m_u, k_s, k_t, c) that a full eq. 4.24 (A, B) pair encodes.

    Masses come from the force column, stiffnesses and damping from A; any
    inconsistency inside the matrices shows when the rebuilt model is compared
    with them.

    Parameters
    ----------
    A : numpy.ndarray
        4×4 state matrix with the structure of eq. 4.24.
    B : numpy.ndarray
        4×2 input matrix: road displacement column, then actuator force column.

    Returns
    -------
    QuarterCarParams
        ``m_s = 1/B[2, 1]``, ``m_u = -1/B[3, 1]`` [kg], ``k_s = -A[2, 0] m_s``,
        ``k_t = B[3, 0] m_u`` [N/m] and ``c = -A[2, 2] m_s`` [N·s/m].

    Raises
    ------
    ValueError
        If ``B`` has no force column, or its 1/m_s or -1/m_u entry is zero.
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    if B.shape[1] < 2 or B[2, 1] == 0 or B[3, 1] == 0:
        raise ValueError("B: need a force column with nonzero 1/m_s and -1/m_u entries to recover the masses")
    m_s = 1.0 / B[2, 1]
    m_u = -1.0 / B[3, 1]
    return QuarterCarParams(m_s=m_s, m_u=m_u, k_s=-A[2, 0] * m_s, k_t=B[3, 0] * m_u, c=-A[2, 2] * m_s)


def damping_from_denominator(den: np.ndarray, p: QuarterCarParams) -> dict[str, float]:
    """The damping c implied by a printed characteristic polynomial, given the other parameters.

    For eq. 4.24 the monic denominator is
    ``s^4 + c (1/m_s + 1/m_u) s^3 + (k_s/m_s + (k_s+k_t)/m_u) s^2 + c k_t/(m_s m_u) s + k_s k_t/(m_s m_u)``,
    so c appears in two coefficients; both readings are returned.

    Parameters
    ----------
    den : numpy.ndarray
        Characteristic-polynomial coefficients, highest power first (length 5;
        need not be monic).
    p : QuarterCarParams
        Supplies m_s, m_u [kg] and k_t [N/m]; its ``c`` is not used.

    Returns
    -------
    dict of str to float
        ``"from_s3"`` and ``"from_s1"``: c [N·s/m] read off the s³ and the s¹
        coefficient.
    """
    d = np.asarray(den, dtype=float) / den[0]
    return {
        "from_s3": float(d[1] / (1.0 / p.m_s + 1.0 / p.m_u)),
        "from_s1": float(d[3] / (p.k_t / (p.m_s * p.m_u))),
    }


def natural_frequencies_eq_2_27_as_printed(p: QuarterCarParams) -> tuple[float, float]:
    """Eq. 2.27-2.28 evaluated exactly as printed.

    Printed: ω_n1,2 = ½ a (1 ∓ sqrt(1 - (4 k_s k_t/(m_s m_u)) / b²)) with
    a = (k_s+k_t)/m_u + k_s/m_s and b = (k_t+k_s)/m_u + k_t/m_s.  The correct
    expression is the same with b = a, and it yields ω², not ω.

    Parameters
    ----------
    p : QuarterCarParams
        Masses [kg] and stiffnesses [N/m]; damping is not used.

    Returns
    -------
    (float, float)
        The two values of the printed expression (lower first).  Dimensionally
        they are squared frequencies [rad²/s²] computed with the printed ``b``,
        not frequencies.

    Raises
    ------
    ValueError
        From :func:`math.sqrt` if the printed ``b`` makes the radicand negative.
    """
    a = (p.k_s + p.k_t) / p.m_u + p.k_s / p.m_s
    b = (p.k_t + p.k_s) / p.m_u + p.k_t / p.m_s
    root = math.sqrt(1.0 - (4.0 * p.k_s * p.k_t / (p.m_s * p.m_u)) / b**2)
    return 0.5 * a * (1.0 - root), 0.5 * a * (1.0 + root)


def natural_frequencies_corrected(p: QuarterCarParams) -> tuple[float, float]:
    """Eq. 2.27-2.28 with b = a and a square root: the undamped ω_n1, ω_n2 [rad/s].

    Parameters
    ----------
    p : QuarterCarParams
        Masses [kg] and stiffnesses [N/m]; damping is not used.

    Returns
    -------
    (float, float)
        ω_n1 ≤ ω_n2 [rad/s], the undamped natural frequencies of the two-mass
        system.

    Examples
    --------
    >>> from qcar.science import models
    >>> p = models.QuarterCarParams.tuned()
    >>> w1, w2 = natural_frequencies_corrected(p)
    >>> bool(w1 < w2)
    True
    """
    a = (p.k_s + p.k_t) / p.m_u + p.k_s / p.m_s
    root = math.sqrt(1.0 - (4.0 * p.k_s * p.k_t / (p.m_s * p.m_u)) / a**2)
    return math.sqrt(0.5 * a * (1.0 - root)), math.sqrt(0.5 * a * (1.0 + root))
