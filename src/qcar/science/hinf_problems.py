"""Published H∞ synthesis problems with their published results, for tests and benchmarks.

Each problem is a :class:`Problem`: the generalized plant (MATLAB/SLICOT
convention ``[w; u] -> [z; y]``, ``u = K y``), its dimensions, the published
value with its source, and the number of digits the source gives.  The
SLICOT documentation examples are read from the example data shipped in
``tests/data`` (copied from the SLICOT-Reference example files, which are the
problems printed in the SLICOT documentation).

Sources
-------
* S. Skogestad & I. Postlethwaite, *Multivariable Feedback Control*, Wiley,
  1st ed. 1996 (S&P): Example 2.11 (SISO S/KS mixed sensitivity, designs 1
  and 2) and Example 3.8 (MIMO plant with a RHP zero at 0.5, designs 1-3).
  The values 1.37 (Ex. 2.11, design 1; also asserted by python-control's
  ``robust_test.py::testSiso``) and 2.80, 2.92, 6.73 (Ex. 3.8; quoted in
  python-control's ``examples/robust_mimo.py``) are the book's.
* SLICOT SB10FD and SB10DD documentation examples (continuous and discrete
  fixed-γ H∞ controllers with D11 ≠ 0 and D22 ≠ 0), with their printed
  results (closed-loop poles for SB10FD at γ = 15, the controller for
  SB10DD at γ = 111.294).
* The python-control / Octave ``hinfsyn`` test plant ``ss(-1, [1 1], [1; 1],
  [0 1; 1 0])`` with Octave's (SB10AD) controller ``(-3, 1, -1, 0)``; its
  optimal γ is 0 (the controller reconstructs the state exactly from y and
  cancels z; analytic).

Examples
--------
>>> from qcar.science import hinf_problems
>>> p = hinf_problems.sp_example_2_11(design=1)
>>> p.published_gamma, p.nmeas, p.ncon
(1.37, 1, 1)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import control as ct
import numpy as np

from qcar.science import plant

__all__ = [
    "DATA", "Problem", "sp_example_2_11", "sp_example_3_8", "sp_example_2_11_discrete",
    "slicot_sb10fd", "slicot_sb10dd", "octave_hinfsyn", "all_problems",
]

DATA = Path(__file__).resolve().parents[3] / "tests" / "data"


@dataclass
class Problem:
    """A published H∞ problem.

    Parameters
    ----------
    name : str
        Short label (used in test ids and benchmark tables).
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``; the last ``nmeas`` outputs are
        measurements, the last ``ncon`` inputs controls.
    nmeas : int
        Number of measured outputs y.
    ncon : int
        Number of control inputs u.
    published_gamma : float or None
        The published optimal γ (closed-loop H∞ norm of w -> z); None when the
        source prints none (fixed-γ examples).
    digits : int or None
        Decimal places of ``published_gamma`` in the source; None when not given.
    source : str
        Bibliographic source of the problem and its result.
    fixed_gamma : float or None
        The γ of a fixed-γ example (SLICOT SB10DD/FD); None otherwise.
    extra : dict of str to Any
        Further published results: ``"closed_loop_poles"`` (complex array) for
        SB10FD, ``"controller"`` (control.StateSpace) for SB10DD and Octave.
    """

    name: str
    P: ct.StateSpace
    nmeas: int
    ncon: int
    published_gamma: float | None
    digits: int | None                  # decimal places of the published γ (None: not given)
    source: str
    fixed_gamma: float | None = None    # the γ of a fixed-γ example (SLICOT SB10DD/FD)
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def published_tolerance(self) -> float:
        """Half a unit of the last published digit.

        Returns
        -------
        float
            ``0.5 * 10**-digits``, or NaN when ``digits`` is None.
        """
        return 0.5 * 10.0 ** -self.digits if self.digits is not None else float("nan")


def _s() -> ct.TransferFunction:
    return ct.tf([1, 0], [1])


def sp_example_2_11(design: int = 1) -> Problem:
    """S&P Example 2.11: G = 200/((10s+1)(0.05s+1)²), S/KS with W_u = 1.

    Design 1: W_P = (s/M + ω_B)/(s + ω_B A), M = 1.5, ω_B = 10, A = 1e-4;
    published γ = 1.37.  Design 2: W_P = (s/M^½ + ω_B)²/(s + ω_B A^½)²
    (the book's weight; python-control's example uses A instead of A^½);
    published γ = 2.21.

    Parameters
    ----------
    design : int
        1 or 2.

    Returns
    -------
    Problem
        The ``control.augw`` plant (3 states for G plus the weight's), one
        measurement, one control, with the published γ to 2 decimals.

    Raises
    ------
    ValueError
        If ``design`` is not 1 or 2.

    Examples
    --------
    >>> sp_example_2_11(design=2).published_gamma
    2.21
    """
    s = _s()
    g = 200 / (10 * s + 1) / (0.05 * s + 1) ** 2
    M, wb, A = 1.5, 10.0, 1e-4
    if design == 1:
        wp = (s / M + wb) / (s + wb * A)
        gam, digits = 1.37, 2
    elif design == 2:
        wp = (s / M ** 0.5 + wb) ** 2 / (s + wb * A ** 0.5) ** 2
        gam, digits = 2.21, 2
    else:
        raise ValueError(f"design: expected 1 or 2, got {design!r}")
    P = ct.augw(g, wp, ct.tf(1, 1))
    return Problem(f"S&P Ex. 2.11 design {design}", ct.ss(P.A, P.B, P.C, P.D), 1, 1, gam, digits,
                   "Skogestad & Postlethwaite (1996), Example 2.11")


def _sp38_weight(wb: float, m: float, a: float) -> ct.TransferFunction:
    s = _s()
    return (s / m + wb) / (s + wb * a)


def sp_example_3_8(design: int = 1) -> Problem:
    """S&P Example 3.8: G = 1/(0.2s²+1.2s+1) [1 1; 1+2s 2], S/KS with W_u = I.

    W_P = diag(w_P1, w_P2), w_Pi = (s/M + ω_Bi)/(s + ω_Bi A), M = 1.5,
    A = 1e-4; designs 1-3 use (ω_B1, ω_B2) = (0.25, 0.25), (0.25, 25),
    (25, 0.25) with published γ = 2.80, 2.92, 6.73.

    Parameters
    ----------
    design : int
        1, 2 or 3.

    Returns
    -------
    Problem
        The ``control.augw`` plant with two measurements and two controls, and
        the published γ to 2 decimals.

    Raises
    ------
    ValueError
        If ``design`` is not 1, 2 or 3.
    """
    wbs = {1: (0.25, 0.25), 2: (0.25, 25.0), 3: (25.0, 0.25)}
    gams = {1: 2.80, 2: 2.92, 3: 6.73}
    if design not in wbs:
        raise ValueError(f"design: expected 1, 2 or 3, got {design!r}")
    den = [0.2, 1.2, 1]
    g = ct.ss(ct.tf([[[1], [1]], [[2, 1], [2]]], [[den, den], [den, den]]))
    wb1, wb2 = wbs[design]
    wp = ct.append(ct.ss(_sp38_weight(wb1, 1.5, 1e-4)), ct.ss(_sp38_weight(wb2, 1.5, 1e-4)))
    wu = ct.ss([], [], [], np.eye(2))
    P = ct.augw(g, wp, wu)
    return Problem(f"S&P Ex. 3.8 design {design}", ct.ss(P.A, P.B, P.C, P.D), 2, 2, gams[design], 2,
                   "Skogestad & Postlethwaite (1996), Example 3.8")


def sp_example_2_11_discrete(dt: float = 0.01) -> Problem:
    """Design 1 of S&P Ex. 2.11 discretised by Tustin's (bilinear) rule.

    Tustin maps the imaginary axis onto the unit circle, so every closed-loop
    H∞ norm, and the optimal γ, are exactly those of the continuous problem
    (1.37), for any sampling time.

    Parameters
    ----------
    dt : float
        Sampling time [s].

    Returns
    -------
    Problem
        The discrete plant (``P.dt == dt``) with the continuous problem's
        published γ and digits.
    """
    p = sp_example_2_11(1)
    Pd = ct.c2d(p.P, dt, method="tustin")
    return Problem(f"S&P Ex. 2.11 design 1, Tustin dt={dt:g}", Pd, 1, 1, p.published_gamma, p.digits,
                   p.source + " (exact under the bilinear map)")


def _read_slicot(name: str) -> dict[str, Any]:
    """A SLICOT example data file: dimensions, A, B, C, D (read row-wise, as TSB10xx.f does), γ."""
    tokens = (DATA / f"{name}.dat").read_text().split("\n", 1)[1].split()
    vals = [float(t.replace("D", "E")) for t in tokens]
    n, m, np_, ncon, nmeas = (int(v) for v in vals[:5])
    k = 5
    out = {"n": n, "m": m, "np": np_, "ncon": ncon, "nmeas": nmeas}
    for key, (r, c) in (("A", (n, n)), ("B", (n, m)), ("C", (np_, n)), ("D", (np_, m))):
        out[key] = np.array(vals[k:k + r * c]).reshape(r, c)
        k += r * c
    out["gamma"], out["tol"] = vals[k], vals[k + 1]
    return out


def slicot_sb10fd() -> Problem:
    """SLICOT SB10FD example (continuous, n = 6, D11 ≠ 0, D22 ≠ 0), γ = 15.

    Published: the central controller at γ = 15 and the closed-loop poles
    (tests/data/SB10FD.res); no optimal γ is printed.

    Returns
    -------
    Problem
        ``published_gamma`` None, ``fixed_gamma`` 15 (read from SB10FD.dat),
        ``extra["closed_loop_poles"]`` the 12 printed closed-loop poles.

    Raises
    ------
    FileNotFoundError
        If ``tests/data/SB10FD.dat`` is not present (the data ship with the
        repository, not with an installed package).
    """
    d = _read_slicot("SB10FD")
    P = ct.ss(d["A"], d["B"], d["C"], d["D"])
    re = [-0.10731e3, -0.66556e2, -0.38269e2, -0.38269e2, -0.20089e2, -0.62557e1, -0.62557e1,
          -0.32405e1, -0.32405e1, -0.17178e1, -0.41466e1, -0.76437e1]
    im = [0.0, 0.0, 0.13114e2, -0.13114e2, 0.0, 0.12961e2, -0.12961e2, 0.67998e1, -0.67998e1, 0.0, 0.0, 0.0]
    return Problem("SLICOT SB10FD example", P, d["nmeas"], d["ncon"], None, None,
                   "SLICOT SB10FD documentation example (SB10FD.dat / SB10FD.res)", fixed_gamma=d["gamma"],
                   extra={"closed_loop_poles": np.array(re) + 1j * np.array(im)})


def slicot_sb10dd() -> Problem:
    """SLICOT SB10DD example (discrete, n = 6, D11 ≠ 0, D22 ≠ 0), γ = 111.294.

    Published: the controller (AK, BK, CK, DK) at γ = 111.294 (SB10DD.res).
    The sampling time is not part of the problem (any dt > 0; 1 here).

    Returns
    -------
    Problem
        ``published_gamma`` None, ``fixed_gamma`` 111.294 (read from
        SB10DD.dat), ``extra["controller"]`` the printed controller (dt = 1).

    Raises
    ------
    FileNotFoundError
        If ``tests/data/SB10DD.dat`` is not present.
    """
    d = _read_slicot("SB10DD")
    P = ct.ss(d["A"], d["B"], d["C"], d["D"], 1.0)
    AK = [[-18.0030, 52.0376, 26.0831, -0.4271, -40.9022, 18.0857],
          [18.8203, -57.6244, -29.0938, 0.5870, 45.3309, -19.8644],
          [-26.5994, 77.9693, 39.0368, -1.4020, -60.1129, 26.6910],
          [-21.4163, 62.1719, 30.7507, -0.9201, -48.6221, 21.8351],
          [-0.8911, 4.2787, 2.3286, -0.2424, -3.0376, 1.2169],
          [-5.3286, 16.1955, 8.4824, -0.2489, -12.2348, 5.1590]]
    BK = [[16.9788, 14.1648], [-18.9215, -15.6726], [25.2046, 21.2848], [20.1122, 16.8322],
          [1.4104, 1.2040], [5.3181, 4.5149]]
    CK = [[-9.1941, 27.5165, 13.7364, -0.3639, -21.5983, 9.6025],
          [3.6490, -10.6194, -5.2772, 0.2432, 8.1108, -3.6293]]
    DK = [[9.0317, 7.5348], [-3.4006, -2.8219]]
    K = ct.ss(np.array(AK), np.array(BK), np.array(CK), np.array(DK), 1.0)
    return Problem("SLICOT SB10DD example (discrete)", P, d["nmeas"], d["ncon"], None, None,
                   "SLICOT SB10DD documentation example (SB10DD.dat / SB10DD.res)", fixed_gamma=d["gamma"],
                   extra={"controller": K})


def octave_hinfsyn() -> Problem:
    """ẋ = -x + w + u, z = x + u, y = x + w: Octave's SB10AD controller (-3, 1, -1, 0), γ_opt = 0.

    From python-control's ``robust_test.py::testHinfsyn`` ("from Octave,
    which also uses SB10AD").  Analytic: x̂' = -x̂ + u + (y - x̂) gives
    e = x - x̂ with e' = -2e independent of w, and u = -x̂ makes z = e, so
    the w -> z map is zero and the infimum of γ is 0.

    Returns
    -------
    Problem
        ``published_gamma`` 0, ``extra["controller"]`` Octave's controller.
    """
    P = ct.ss([[-1.0]], [[1.0, 1.0]], [[1.0], [1.0]], [[0.0, 1.0], [1.0, 0.0]])
    return Problem("Octave/python-control hinfsyn test", P, 1, 1, 0.0, None,
                   "python-control robust_test.py (Octave SB10AD); analytic optimum 0",
                   extra={"controller": ct.ss([[-3.0]], [[1.0]], [[-1.0]], [[0.0]])})


def all_problems() -> list[Problem]:
    """Every problem above, in a fixed order.

    Returns
    -------
    list of Problem
        S&P 2.11 designs 1-2, S&P 3.8 designs 1-3, the Tustin S&P 2.11, SLICOT
        SB10FD and SB10DD, Octave's ``hinfsyn`` plant.

    Raises
    ------
    FileNotFoundError
        If the SLICOT example data under ``tests/data`` are not present.
    """
    return [sp_example_2_11(1), sp_example_2_11(2), sp_example_3_8(1), sp_example_3_8(2), sp_example_3_8(3),
            sp_example_2_11_discrete(), slicot_sb10fd(), slicot_sb10dd(), octave_hinfsyn()]
