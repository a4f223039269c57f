"""H∞ output-feedback synthesis, guarded: assumption checks, a verified Riccati γ-iteration,
regularisation of singular problems, and a time-limited call of SLICOT's SB10AD for comparison.

Plant convention: ``P: [w; u] -> [z; y]`` with the last ``nmeas`` outputs and
``ncon`` inputs the loop signals (:mod:`qcar.science.plant`), controllers close with
``u = K y`` (MATLAB ``hinfsyn``/``lft``).

The Riccati solution follows Glover & Doyle (1988) in the form of Zhou, Doyle
& Glover, *Robust and Optimal Control* (1996), §16-17, for D11 = 0 and
D22 = 0 with the cross terms D12ᵀC1 and B1D21ᵀ kept: u and y are first scaled
so that D12ᵀD12 = I and D21D21ᵀ = I, then

    X∞ = Ric [A - B2 D12ᵀC1,  γ⁻² B1B1ᵀ - B2B2ᵀ;  -C1ᵀ(I - D12D12ᵀ)C1,  -(A - B2 D12ᵀC1)ᵀ]
    Y∞ = Ric [(A - B1D21ᵀC2)ᵀ,  γ⁻² C1ᵀC1 - C2ᵀC2;  -B1(I - D21ᵀD21)B1ᵀ,  -(A - B1D21ᵀC2)]

and γ is admissible iff both stabilising solutions exist, are ≥ 0, and
ρ(X∞Y∞) < γ².  Every candidate controller is then verified independently
(closed loop stable, its H∞ norm by two methods ≤ γ (1 + 1e-3)) before a γ
is accepted; the returned γ is the verified one, never the solver's.

Examples
--------
>>> import control as ct, numpy as np
>>> from qcar.science import synthesis
>>> P = ct.ss([[1.0]], [[0.5, 2.0]], [[1.0], [1.0]], [[0.0, 1.0], [1.0, 0.0]])   # unstable, z = x + u, y = x + w
>>> synthesis.check_assumptions(P, nmeas=1, ncon=1)["D12_full_column_rank"]
True
>>> res = synthesis.hinf_riccati(P, nmeas=1, ncon=1)
>>> bool(res.verified and res.achieved_norm <= res.gamma * (1 + 1e-3))
True
"""

from __future__ import annotations

import ctypes
import math
import multiprocessing as mp
import os
import resource
import signal
from dataclasses import dataclass, field
from typing import Any, Callable

import control as ct
import numpy as np
from scipy import linalg

from qcar.science import norms, plant

__all__ = [
    "ACCEPT_RTOL", "NORM_ZERO_ATOL", "RANK_RTOL", "AssumptionError", "SynthesisError",
    "SolverTimeout", "partition", "invariant_zeros", "axis_rank_condition", "check_assumptions",
    "AXIS_ZERO_RTOL", "section_5_1_2_assumptions", "regularize", "system_balance", "scale_plant",
    "unscale_controller", "FixedGammaResult", "gamma_lower_bound_d11", "riccati_controller",
    "SynthesisResult", "verify_controller", "hinf_riccati", "slicot_hinfsyn",
]

ACCEPT_RTOL = 1e-3          # achieved norm may exceed γ by this fraction
# Near-optimal H∞ loops are flat (σ_max ≈ γ over wide bands), where Hamiltonian
# eigenvalues near the axis are ill-conditioned and the two norm methods agree
# only to ~1e-5..1e-4.  Verification therefore rests on a bound certificate at
# γ (1 + ACCEPT_RTOL) (norms.certify_below), and reports the larger of the two
# norm values with their difference.
NORM_ZERO_ATOL = 1e-9       # closed-loop norms below this (absolute) count as zero in verification
RANK_RTOL = 1e-9            # singular values below this fraction of the largest count as zero


class AssumptionError(ValueError):
    """A standard H∞ (DGKF) assumption fails; the message names which one and why."""


class SynthesisError(RuntimeError):
    """No verified controller was found (the message says what was tried)."""


class SolverTimeout(RuntimeError):
    """A guarded external solver call did not return within its time limit."""


def partition(P: ct.StateSpace, nmeas: int, ncon: int) -> dict[str, np.ndarray]:
    """A, B1, B2, C1, C2, D11, D12, D21, D22 of a generalized plant.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``.
    nmeas : int
        Number of measurements y (the last outputs).
    ncon : int
        Number of controls u (the last inputs).

    Returns
    -------
    dict of str to numpy.ndarray
        The blocks by name: ``B = [B1, B2]``, ``C = [C1; C2]``,
        ``D = [D11, D12; D21, D22]``.

    Raises
    ------
    AssumptionError
        If ``nmeas`` or ``ncon`` is not positive or leaves no disturbance input
        or no performance output.
    """
    A, B, C, D = (np.asarray(m, dtype=float) for m in (P.A, P.B, P.C, P.D))
    if not (0 < ncon < B.shape[1] and 0 < nmeas < C.shape[0]):
        raise AssumptionError(f"plant has {B.shape[1]} inputs and {C.shape[0]} outputs; nmeas={nmeas} and "
                              f"ncon={ncon} must leave at least one disturbance and one performance signal")
    nw, nz = B.shape[1] - ncon, C.shape[0] - nmeas
    return {"A": A, "B1": B[:, :nw], "B2": B[:, nw:], "C1": C[:nz], "C2": C[nz:],
            "D11": D[:nz, :nw], "D12": D[:nz, nw:], "D21": D[nz:, :nw], "D22": D[nz:, nw:]}


def _rank(M: np.ndarray, scale: float | None = None) -> int:
    if M.size == 0:
        return 0
    s = np.linalg.svd(M, compute_uv=False)
    ref = scale if scale is not None else (s[0] if s.size else 0.0)
    return int(np.sum(s > RANK_RTOL * max(ref, 1e-300)))


def _stabilizable(A: np.ndarray, B: np.ndarray) -> bool:
    """PBH test on the eigenvalues with Re >= 0."""
    n = A.shape[0]
    scale = max(np.linalg.norm(A), np.linalg.norm(B), 1.0)
    for lam in np.linalg.eigvals(A):
        if lam.real >= -1e-12 * scale:
            if _rank(np.hstack([A - lam * np.eye(n), B]), scale) < n:
                return False
    return True


def _imag_axis_rank(M: Callable[[complex], np.ndarray], full: int, A: np.ndarray, scale: float) -> tuple[bool, float]:
    """min over ω of the smallest singular value of M(jω), checked on a dense grid and at ω = 0.

    Only a fallback: a grid steps over isolated zeros (it reported full rank
    for the thesis's P12, which has zeros at ±44.72j and ±1.826j); see
    :func:`axis_rank_condition`.
    """
    w_max = max(10.0 * float(np.max(np.abs(np.linalg.eigvals(A)))), 1.0) if A.size else 1.0
    ws = np.concatenate([[0.0], np.geomspace(1e-4, w_max, 800)])
    worst = math.inf
    for w in ws:
        s = np.linalg.svd(M(1j * w), compute_uv=False)
        worst = min(worst, float(s[min(full, s.size) - 1]) if s.size >= full else 0.0)
    return worst > RANK_RTOL * scale, worst


def invariant_zeros(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray) -> np.ndarray:
    """Finite invariant zeros of a square system.

    They are the finite generalized eigenvalues of the Rosenbrock pencil
    ``[A, B; C, D] - s [I, 0; 0, 0]``.  A grid over ω can step over such a zero
    when it sits on the jω axis; the pencil cannot.

    Parameters
    ----------
    A : numpy.ndarray
        n×n state matrix.
    B : numpy.ndarray
        n×m input matrix.
    C : numpy.ndarray
        m×n output matrix (as many outputs as inputs).
    D : numpy.ndarray
        m×m feedthrough.

    Returns
    -------
    numpy.ndarray
        Complex zeros (in the units of s, rad/s for a continuous system);
        eigenvalues of magnitude above 1e8 ‖[A, B; C, D]‖ count as infinite
        and are dropped.

    Raises
    ------
    ValueError
        If the system is not square (inputs ≠ outputs) or the pencil is
        singular (normal rank deficient: every s is a zero), which
        :func:`axis_rank_condition` reports separately.

    Examples
    --------
    >>> import numpy as np     # (s² + 1) / (s + 1)²: zeros ±j
    >>> z = invariant_zeros(np.array([[0.0, 1.0], [-1.0, -2.0]]), np.array([[0.0], [1.0]]),
    ...                     np.array([[0.0, -2.0]]), np.array([[1.0]]))
    >>> np.round(np.sort_complex(z), 12).tolist()
    [-1j, 1j]
    """
    A, B, C, D = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (A, B, C, D))
    n = A.shape[0]
    if B.shape[1] != C.shape[0]:
        raise ValueError(f"B, C: invariant_zeros needs a square system, got {B.shape[1]} inputs and "
                         f"{C.shape[0]} outputs")
    M = np.block([[A, B], [C, D]])
    N = np.zeros_like(M)
    N[:n, :n] = np.eye(n)
    alpha, beta = linalg.eig(M, N, right=False, homogeneous_eigvals=True)
    scale = max(np.linalg.norm(M), 1.0)
    if np.any((np.abs(alpha) < 1e-10 * scale) & (np.abs(beta) < 1e-10)):
        raise ValueError("the Rosenbrock pencil is singular (normal rank deficient)")
    finite = np.abs(beta) > 1e-10 * np.abs(alpha) / scale + 1e-300
    big = np.abs(alpha[finite] / beta[finite]) < 1e8 * scale
    return (alpha[finite] / beta[finite])[big]


def axis_rank_condition(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, *,
                        rows: bool, rtol: float = 1e-6) -> dict[str, Any]:
    """Does ``[A - jωI, B; C, D]`` keep full column (``rows=False``) or row rank for every real ω?

    Decided from the invariant zeros of the Rosenbrock pencil, not from a
    frequency grid: for a square pencil its finite generalized eigenvalues;
    for a non-square one those of a random square compression ``Q [...]``
    (every point where the tall pencil loses column rank is a zero of each
    compression, the spurious extra zeros are discarded by checking the
    original pencil's smallest singular value there).  A zero within
    ``rtol (1 + |z|)`` of the axis counts as on it.

    Parameters
    ----------
    A, B, C, D : numpy.ndarray
        The system ``(A, B, C, D)`` whose pencil is tested.
    rows : bool
        Test row rank (True) instead of column rank (False).
    rtol : float
        Relative distance from the imaginary axis within which a zero counts
        as on it.

    Returns
    -------
    dict
        ``"full_rank"`` (bool), ``"axis_zeros"`` (the zeros found on the axis,
        as ``jω``), ``"min_sv"`` (the pencil's smallest relevant singular value
        at ω = 0 and at those zeros) and ``"method"`` (``"square pencil"``,
        ``"random square compression, candidates checked"``,
        ``"dimensions"``, ``"singular pencil"`` or ``"grid (fallback)"``).
        A ``min_sv`` at round-off level (below ``10 (n+m+p) ε ‖pencil‖``) is
        reported as 0.0, so that results do not depend on the machine's BLAS.
    """
    A, B, C, D = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (A, B, C, D))
    if rows:                                   # row rank of M  <=>  column rank of Mᵀ
        A, B, C, D = A.T, C.T, B.T, D.T
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    scale = max(np.linalg.norm(np.block([[A, B], [C, D]])), 1e-300)

    def pencil(sv: complex) -> np.ndarray:
        return np.block([[A - sv * np.eye(n), B], [C, D]])

    def smin(sv: complex) -> float:
        sig = np.linalg.svd(pencil(sv), compute_uv=False)
        return float(sig[n + m - 1]) if sig.size >= n + m else 0.0

    if p < m:                                  # cannot have full column rank anywhere
        return {"full_rank": False, "axis_zeros": [], "min_sv": 0.0, "method": "dimensions"}
    if p == m:
        Cs, Ds, method = C, D, "square pencil"
    else:
        rng = np.random.default_rng(12345)
        Q = rng.normal(size=(m, p))
        Q /= np.linalg.norm(Q, 2)
        Cs, Ds, method = Q @ C, Q @ D, "random square compression, candidates checked"
    try:
        z = invariant_zeros(A, B, Cs, Ds)
    except ValueError:
        if p == m:
            return {"full_rank": False, "axis_zeros": [], "min_sv": 0.0, "method": "singular pencil"}
        ok, worst = _imag_axis_rank(pencil, n + m, A, scale)     # degenerate compression: grid fallback
        return {"full_rank": ok, "axis_zeros": [], "min_sv": worst, "method": "grid (fallback)"}
    on_axis = z[np.abs(z.real) <= rtol * (1.0 + np.abs(z))]
    bad = [complex(1j * zk.imag) for zk in on_axis if smin(1j * zk.imag) <= 1e-7 * scale]
    checks = [smin(0.0)] + [smin(1j * abs(zk.imag)) for zk in on_axis]
    # Below round-off the computed value is noise that differs between machines; it stands for 0.
    floor = 10 * (n + m + p) * np.finfo(float).eps * scale
    worst = float(min(checks))
    return {"full_rank": not bad, "axis_zeros": bad, "min_sv": worst if worst > floor else 0.0, "method": method}


def check_assumptions(P: ct.StateSpace, nmeas: int, ncon: int, *, raise_on_failure: bool = False) -> dict[str, Any]:
    """The standard assumptions of the Riccati (DGKF) H∞ solution, each checked.

    A1 (A, B2) stabilizable and (C2, A) detectable; A2 D12 full column rank and
    D21 full row rank; A3 [A - jωI, B2; C1, D12] full column rank for all ω;
    A4 [A - jωI, B1; C2, D21] full row rank for all ω.  Ranks use a relative
    threshold :data:`RANK_RTOL`, never a 0/0 test; A3 and A4 are decided from
    invariant zeros (:func:`axis_rank_condition`), not a frequency grid.
    D11 ≠ 0 and D22 ≠ 0 are allowed (reported as ``D11_zero``, ``D22_zero``).
    A discrete plant is checked on its bilinear image (the unit circle maps
    to the imaginary axis).

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``.
    nmeas : int
        Number of measurements y (the last outputs).
    ncon : int
        Number of controls u (the last inputs).
    raise_on_failure : bool
        Raise on the first violated assumption instead of only reporting it.

    Returns
    -------
    dict of str to Any
        Booleans ``A_B2_stabilizable``, ``C2_A_detectable``,
        ``D12_full_column_rank``, ``D21_full_row_rank``,
        ``no_imag_axis_zeros_P12``, ``no_imag_axis_zeros_P21``, ``D11_zero``,
        ``D22_zero``; the evidence ``D12_singular_values``,
        ``D21_singular_values``, ``P12_min_sv``, ``P21_min_sv``,
        ``P12_axis_zero_frequencies_rad_s``, ``P21_axis_zero_frequencies_rad_s``
        and ``axis_rank_method``.

    Raises
    ------
    AssumptionError
        With ``raise_on_failure``, naming the first violated assumption (and
        suggesting :func:`regularize` or the LMI method for a rank-deficient
        D12 or D21); always, from :func:`partition`, if nmeas and ncon leave
        no w or z.

    Examples
    --------
    The thesis's plants have D = 0, so A2 fails:

    >>> from qcar.science import models, plant
    >>> P = plant.generalized_plant(models.appendix_b())
    >>> a = check_assumptions(P, 1, 1)
    >>> a["A_B2_stabilizable"], a["D12_full_column_rank"], a["D21_full_row_rank"]
    (True, False, False)
    """
    if plant._dt(P):
        P = plant.bilinear_to_continuous(P)
    m = partition(P, nmeas, ncon)
    A, B1, B2, C1, C2, D12, D21 = (m[k] for k in ("A", "B1", "B2", "C1", "C2", "D12", "D21"))
    scale = max(np.linalg.norm(np.asarray(P.A)), np.linalg.norm(np.asarray(P.B)), np.linalg.norm(np.asarray(P.C)),
                np.linalg.norm(np.asarray(P.D)), 1e-300)
    sv12 = np.linalg.svd(D12, compute_uv=False)
    sv21 = np.linalg.svd(D21, compute_uv=False)
    out: dict[str, Any] = {
        "A_B2_stabilizable": _stabilizable(A, B2),
        "C2_A_detectable": _stabilizable(A.T, C2.T),
        "D12_full_column_rank": bool(_rank(D12, scale) == D12.shape[1]),
        "D21_full_row_rank": bool(_rank(D21, scale) == D21.shape[0]),
        "D12_singular_values": sv12.tolist(),
        "D21_singular_values": sv21.tolist(),
        "D11_zero": bool(np.all(m["D11"] == 0)),
        "D22_zero": bool(np.all(m["D22"] == 0)),
    }
    r3 = axis_rank_condition(A, B2, C1, D12, rows=False)
    r4 = axis_rank_condition(A, B1, C2, D21, rows=True)
    out.update(no_imag_axis_zeros_P12=r3["full_rank"], no_imag_axis_zeros_P21=r4["full_rank"],
               P12_min_sv=r3["min_sv"], P21_min_sv=r4["min_sv"],
               # On the axis, so their frequencies say it all (and JSON has no complex numbers).
               P12_axis_zero_frequencies_rad_s=sorted(z.imag for z in r3["axis_zeros"]),
               P21_axis_zero_frequencies_rad_s=sorted(z.imag for z in r4["axis_zeros"]),
               axis_rank_method=[r3["method"], r4["method"]])
    if raise_on_failure:
        reasons = {
            "A_B2_stabilizable": "(A, B2) is not stabilizable: no controller can stabilise the plant",
            "C2_A_detectable": "(C2, A) is not detectable: the measurement does not see an unstable mode",
            "D12_full_column_rank": f"D12 (z <- u) is not of full column rank (singular values {sv12.tolist()}): "
                                    "the control effort is not penalised; regularise (see regularize) or use the LMI method",
            "D21_full_row_rank": f"D21 (y <- w) is not of full row rank (singular values {sv21.tolist()}): "
                                 "the measurement is noise-free; regularise (see regularize) or use the LMI method",
            "no_imag_axis_zeros_P12": f"P12 = (A, B2, C1, D12) loses rank on the imaginary axis "
                                      f"(zeros {r3['axis_zeros']}, min σ {r3['min_sv']:.3g})",
            "no_imag_axis_zeros_P21": f"P21 = (A, B1, C2, D21) loses rank on the imaginary axis "
                                      f"(zeros {r4['axis_zeros']}, min σ {r4['min_sv']:.3g})",
        }
        for key, msg in reasons.items():
            if not out[key]:
                raise AssumptionError(f"H∞ assumption violated: {msg}")
    return out


AXIS_ZERO_RTOL = 1e-6       # |Re z| below this fraction of max(||A||, 1) puts an invariant zero on the jω axis


def _axis_zeros(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray) -> list[complex]:
    z = invariant_zeros(A, B, C, D)
    # A multiple zero (e.g. the double zero at s = 0 of road -> deflection) is perturbed by
    # ~sqrt(eps) ||A||, hence a tolerance on the scale of A rather than of |z|.
    tol = AXIS_ZERO_RTOL * max(np.linalg.norm(A), 1.0)
    return [complex(x) for x in z if abs(x.real) <= tol]


def section_5_1_2_assumptions(P: ct.StateSpace, nmeas: int, ncon: int) -> dict[str, Any]:
    """The five assumptions §5.1.2 of the thesis lists for the Riccati solution, each checked.

    The bullets, in the thesis's order and notation (P of eq. 5.6: w -> z through
    B_w, C_z; u -> y through B_u, C_y):

    1. (A, B_u) stabilizable and (C_y, A) detectable;
    2. (A, B_w) stabilizable and (C_z, A) detectable (the form of Doyle et al. 1989);
    3. D12ᵀD12 and D21D21ᵀ of full rank;
    4. [A - jωI, B_u; C_z, D12] of full column rank for all real ω;
    5. [A - jωI, B_w; C_y, D21] of full column rank for all real ω (printed "column";
       the standard condition is row rank; the two coincide for square P21).

    Bullets 1, 3 and the jω-axis conditions of 4-5 come from
    :func:`check_assumptions` (:func:`axis_rank_condition`).  For square
    P12 / P21 the zeros on the axis are also listed from the invariant zeros
    with a tolerance on the scale of A (a multiple zero is perturbed by about
    sqrt(eps) ||A||); a condition holds only if both say so, and
    ``methods_agree`` records whether they did.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``.
    nmeas : int
        Number of measurements y (the last outputs).
    ncon : int
        Number of controls u (the last inputs).

    Returns
    -------
    dict
        ``bullets`` (five booleans, the order above), ``names`` (their keys),
        ``checks`` (every elementary check), and the evidence: singular values,
        the zeros found on the axis, the pencil's smallest singular values there.

    Raises
    ------
    AssumptionError
        From :func:`partition` if nmeas and ncon leave no w or z.
    """
    base = check_assumptions(P, nmeas, ncon)
    m = partition(P, nmeas, ncon)
    A = m["A"]
    checks: dict[str, Any] = {
        "A_Bu_stabilizable": bool(base["A_B2_stabilizable"]),
        "Cy_A_detectable": bool(base["C2_A_detectable"]),
        "A_Bw_stabilizable": bool(_stabilizable(A, m["B1"])),
        "Cz_A_detectable": bool(_stabilizable(A.T, m["C1"].T)),
        "D12tD12_full_rank": bool(base["D12_full_column_rank"]),
        "D21D21t_full_rank": bool(base["D21_full_row_rank"]),
    }
    evidence: dict[str, Any] = {"D12_singular_values": base["D12_singular_values"],
                                "D21_singular_values": base["D21_singular_values"]}
    for key, (B, C, D), grid_key, sv_key in (
            ("P12", (m["B2"], m["C1"], m["D12"]), "no_imag_axis_zeros_P12", "P12_min_sv"),
            ("P21", (m["B1"], m["C2"], m["D21"]), "no_imag_axis_zeros_P21", "P21_min_sv")):
        grid_ok = bool(base[grid_key])
        if B.shape[1] == C.shape[0]:
            on_axis = _axis_zeros(A, B, C, D)
            pencil_ok: bool | None = not on_axis
            # Parts below the axis tolerance are the perturbation of a multiple zero (~sqrt(eps)), which
            # differs between machines; they are recorded as 0.
            tol = AXIS_ZERO_RTOL * max(np.linalg.norm(A), 1.0)

            def snap(z: complex) -> list[float]:
                return [0.0 if abs(z.real) <= tol else z.real, 0.0 if abs(z.imag) <= tol else z.imag]

            evidence[f"{key}_zeros"] = [snap(z) for z in invariant_zeros(A, B, C, D)]
            evidence[f"{key}_zeros_on_axis"] = [snap(z) for z in on_axis]
        else:
            pencil_ok = None
        evidence[f"{key}_min_sv"] = base[sv_key]
        evidence[f"{key}_check_assumptions_says_full_rank"] = grid_ok
        evidence[f"{key}_pencil_says_full_rank"] = pencil_ok
        evidence[f"{key}_methods_agree"] = pencil_ok is None or pencil_ok == grid_ok
        checks[f"{key}_full_rank_on_axis"] = grid_ok and (pencil_ok is not False)
    names = ["stabilizable_detectable_u_y", "stabilizable_detectable_w_z", "D12_D21_full_rank",
             "P12_full_column_rank_on_axis", "P21_full_rank_on_axis"]
    bullets = [checks["A_Bu_stabilizable"] and checks["Cy_A_detectable"],
               checks["A_Bw_stabilizable"] and checks["Cz_A_detectable"],
               checks["D12tD12_full_rank"] and checks["D21D21t_full_rank"],
               checks["P12_full_rank_on_axis"], checks["P21_full_rank_on_axis"]]
    return {"bullets": bullets, "names": names, "checks": checks, "evidence": evidence}


def regularize(P: ct.StateSpace, nmeas: int, ncon: int, eps_u: float, eps_y: float) -> ct.StateSpace:
    """P with ε-weights: z_ε = [z; eps_u u], w_ε = [w; v], y = y + eps_y v.

    The added rows and columns make D12 full column rank and D21 full row rank
    (the well-posed problem the thesis's D = 0 plants lack).  The performance
    channel w -> z keeps its meaning; the norm is now that of [z; ε u] from
    [w; v].

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``.
    nmeas : int
        Number of measurements y (the last outputs).
    ncon : int
        Number of controls u (the last inputs).
    eps_u : float
        Weight of the control effort in the added performance outputs (units
        of z per unit of u), > 0.
    eps_y : float
        Gain from the added sensor-noise inputs v to y, > 0.

    Returns
    -------
    control.StateSpace
        The regularised plant: ``nmeas`` noise inputs ``"w:sensor_noise_<i>"``
        before u, ``ncon`` outputs ``"z:eps_control_<i>"`` before y; states and
        sampling time kept.

    Raises
    ------
    ValueError
        If ``eps_u`` or ``eps_y`` is not positive.
    AssumptionError
        From :func:`partition` if nmeas and ncon leave no w or z.

    Examples
    --------
    >>> from qcar.science import models, plant
    >>> P = regularize(plant.generalized_plant(models.appendix_b()), 1, 1, 1e-3, 1e-3)
    >>> a = check_assumptions(P, 1, 1)
    >>> a["D12_full_column_rank"], a["D21_full_row_rank"]
    (True, True)
    """
    if eps_u <= 0 or eps_y <= 0:
        raise ValueError(f"eps_u and eps_y must be > 0, got {eps_u!r} and {eps_y!r}")
    m = partition(P, nmeas, ncon)
    n = m["A"].shape[0]
    nw, nz = m["B1"].shape[1], m["C1"].shape[0]
    B1 = np.hstack([m["B1"], np.zeros((n, nmeas))])
    C1 = np.vstack([m["C1"], np.zeros((ncon, n))])
    D11 = np.block([[m["D11"], np.zeros((nz, nmeas))], [np.zeros((ncon, nw + nmeas))]])
    D12 = np.vstack([m["D12"], eps_u * np.eye(ncon)])
    D21 = np.hstack([m["D21"], eps_y * np.eye(nmeas)])
    B = np.hstack([B1, m["B2"]])
    C = np.vstack([C1, m["C2"]])
    D = np.block([[D11, D12], [D21, m["D22"]]])
    ins = list(P.input_labels[:nw]) + [f"w:sensor_noise_{i}" for i in range(nmeas)] + list(P.input_labels[nw:])
    outs = list(P.output_labels[:nz]) + [f"z:eps_control_{i}" for i in range(ncon)] + list(P.output_labels[nz:])
    return ct.ss(m["A"], B, C, D, plant._dt(P), inputs=ins, outputs=outs, states=list(P.state_labels),
                 name=f"{P.name}_eps")


def system_balance(A: np.ndarray, B: np.ndarray, C: np.ndarray, *, max_ratio: float = 1e4,
                   max_sweeps: int = 50) -> np.ndarray:
    """Diagonal state scaling that balances the whole system matrix ``[A, B; C, 0]``.

    The idea of SLICOT's TB01ID: for each state, the norm of its row
    (off-diagonal A and B) and of its column (off-diagonal A and C) are made
    equal by a power of 2, sweeping until nothing changes.  Unlike balancing
    A alone this sees how each state is driven and observed, so a weight with
    a pole near zero (a state whose A row is tiny but whose B row is not) is
    not rescaled by 10⁵.

    Parameters
    ----------
    A : numpy.ndarray
        n×n state matrix.
    B : numpy.ndarray
        n×m input matrix.
    C : numpy.ndarray
        p×n output matrix.
    max_ratio : float
        The factors are clipped to ``[max_ratio⁻¹, max_ratio]``.
    max_sweeps : int
        Largest number of sweeps over the states.

    Returns
    -------
    numpy.ndarray
        The diagonal of T (states x = T x̃), powers of 2; ones for n = 0.
    """
    n = A.shape[0]
    d = np.ones(n)
    if n == 0:
        return d
    A = np.array(A, dtype=float)
    B = np.array(B, dtype=float)
    C = np.array(C, dtype=float)
    for _ in range(max_sweeps):
        changed = False
        for i in range(n):
            Ai = A[i].copy()
            Ai[i] = 0.0
            Aci = A[:, i].copy()
            Aci[i] = 0.0
            r = math.hypot(np.linalg.norm(Ai), np.linalg.norm(B[i]))
            c = math.hypot(np.linalg.norm(Aci), np.linalg.norm(C[:, i]))
            if r == 0.0 or c == 0.0:
                continue
            f = 2.0 ** round(0.5 * math.log2(r / c))   # x_i = f x̃_i: row * 1/f, column * f
            if f == 1.0 or not (1 / max_ratio <= d[i] * f <= max_ratio):
                continue
            d[i] *= f
            A[i] /= f
            A[:, i] *= f
            B[i] /= f
            C[:, i] *= f
            changed = True
        if not changed:
            break
    return d


def scale_plant(P: ct.StateSpace, nmeas: int, ncon: int) -> tuple[ct.StateSpace, np.ndarray, np.ndarray, np.ndarray]:
    """Balance the states and normalise u and y; returns (P̃, T, S_u, S_y).

    P̃ has states x̃ = T⁻¹x (diagonal T from :func:`system_balance`, which
    balances A together with B and C), inputs u = S_u ũ, outputs ỹ = S_y y.
    The w -> z problem is unchanged; a controller K̃ for P̃ is K = S_u K̃ S_y
    for P (:func:`unscale_controller`).  The sampling time is kept.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``.
    nmeas : int
        Number of measurements y (the last outputs).
    ncon : int
        Number of controls u (the last inputs).

    Returns
    -------
    P_scaled : control.StateSpace
        P̃ (signal names kept, state names not).
    T : numpy.ndarray
        Diagonal state scaling (n×n).
    Su : numpy.ndarray
        Diagonal input scaling (ncon×ncon): each u column of [B2; D12] gets
        unit norm.
    Sy : numpy.ndarray
        Diagonal output scaling (nmeas×nmeas): each y row of [C2, D21] gets
        unit norm.

    Raises
    ------
    AssumptionError
        From :func:`partition` if nmeas and ncon leave no w or z.
    """
    m = partition(P, nmeas, ncon)
    scale = system_balance(m["A"], np.asarray(P.B, dtype=float), np.asarray(P.C, dtype=float))
    T = np.diag(scale)
    Ti = np.diag(1.0 / scale)
    A, B, C = Ti @ np.asarray(P.A) @ T, Ti @ np.asarray(P.B), np.asarray(P.C) @ T
    D = np.asarray(P.D, dtype=float).copy()
    nw, nz = m["B1"].shape[1], m["C1"].shape[0]
    B2, C2 = B[:, nw:], C[nz:]
    su = np.array([1.0 / max(math.hypot(np.linalg.norm(B2[:, j]), np.linalg.norm(D[:nz, nw + j])), 1e-300)
                   for j in range(ncon)])
    sy = np.array([1.0 / max(math.hypot(np.linalg.norm(C2[i]), np.linalg.norm(D[nz + i, :nw])), 1e-300)
                   for i in range(nmeas)])
    Su, Sy = np.diag(su), np.diag(sy)
    B[:, nw:] = B2 @ Su
    D[:, nw:] = D[:, nw:] @ Su
    C[nz:] = Sy @ C2
    D[nz:] = Sy @ D[nz:]
    return ct.ss(A, B, C, D, plant._dt(P), inputs=list(P.input_labels), outputs=list(P.output_labels)), T, Su, Sy


def unscale_controller(K: ct.StateSpace, Su: np.ndarray, Sy: np.ndarray) -> ct.StateSpace:
    """K = S_u K̃ S_y (see :func:`scale_plant`).

    Parameters
    ----------
    K : control.StateSpace
        Controller K̃ designed on the scaled plant.
    Su : numpy.ndarray
        Input scaling of :func:`scale_plant`.
    Sy : numpy.ndarray
        Output scaling of :func:`scale_plant`.

    Returns
    -------
    control.StateSpace
        The controller for the unscaled plant, with K̃'s sampling time.
    """
    return ct.ss(np.asarray(K.A), np.asarray(K.B) @ Sy, Su @ np.asarray(K.C), Su @ np.asarray(K.D) @ Sy, plant._dt(K))


# --------------------------------------------------------------------------
# Riccati solution


def _ric(H: np.ndarray) -> np.ndarray | None:
    """Stabilising solution X of the Riccati equation of Hamiltonian H, or None.

    None when H has eigenvalues on (or numerically at) the imaginary axis, when
    the stable subspace is not a graph (U11 singular), or when X is not
    symmetric to working precision.
    """
    n = H.shape[0] // 2
    scale = max(np.linalg.norm(H, 1), 1e-300)
    ev = np.linalg.eigvals(H)
    if np.min(np.abs(ev.real)) <= 1e-9 * scale:
        return None
    T, U, sdim = linalg.schur(H, sort="lhp")
    if sdim != n:
        return None
    U11, U21 = U[:n, :n], U[n:, :n]
    if np.linalg.cond(U11) > 1e12:
        return None
    X = np.linalg.solve(U11.T, U21.T).T
    if np.linalg.norm(X - X.T) > 1e-6 * max(np.linalg.norm(X), 1.0):
        return None
    return 0.5 * (X + X.T)


@dataclass
class FixedGammaResult:
    """Outcome of the Riccati test at one γ (:func:`riccati_controller`).

    Parameters
    ----------
    feasible : bool
        Whether γ is admissible (both Riccati solutions exist, are positive
        semidefinite and ρ(X∞Y∞) < γ²) and the controller is realisable.
    reason : str
        ``"admissible"``, or why not.
    K : control.StateSpace or None
        The central controller (``u = K y``) when feasible.
    X : numpy.ndarray or None
        X∞ (of the normalised continuous plant) when feasible.
    Y : numpy.ndarray or None
        Y∞ (of the normalised continuous plant) when feasible.
    """

    feasible: bool
    reason: str
    K: ct.StateSpace | None = None
    X: np.ndarray | None = None
    Y: np.ndarray | None = None


def gamma_lower_bound_d11(P: ct.StateSpace, nmeas: int, ncon: int) -> float:
    """The γ below which no controller exists because of D11 alone (ZDG Thm 17.1 / Parrott).

    ``max(σ̄[D1111, D1112], σ̄[D1111ᵀ, D1121ᵀ])`` in the coordinates where
    D12 = [0; I] and D21 = [0, I]; 0 when D11 = 0.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``.
    nmeas : int
        Number of measurements y (the last outputs).
    ncon : int
        Number of controls u (the last inputs).

    Returns
    -------
    float
        The bound, in the units of z per unit of w.

    Raises
    ------
    AssumptionError
        If D12 or D21 is rank deficient, or nmeas and ncon leave no w or z.
    """
    nm = _normalize(partition(P, nmeas, ncon))
    return nm["gamma_d"]


def _orth_complete(Q: np.ndarray) -> np.ndarray:
    """[Q⊥, Q]: an orthogonal matrix whose last columns are the orthonormal columns Q."""
    full, _ = np.linalg.qr(Q, mode="complete")
    perp = full[:, Q.shape[1]:]
    # re-orthogonalise the complement against Q (QR of Q alone fixes only its span)
    perp = perp - Q @ (Q.T @ perp)
    perp, _ = np.linalg.qr(perp) if perp.size else (perp, None)
    return np.hstack([perp, Q])


def _normalize(m: dict[str, np.ndarray]) -> dict[str, Any]:
    """Coordinates in which D12 = [0; I] and D21 = [0, I] (ZDG §17.1).

    ``u = Su ũ``, ``ỹ = Sy y`` (Su = (D12ᵀD12)^-½, Sy = (D21D21ᵀ)^-½) and the
    orthogonal ``z̃ = Θzᵀ z``, ``w = Θw w̃``, which leave every norm unchanged.
    """
    D12, D21 = m["D12"], m["D21"]
    try:
        Su = np.linalg.inv(linalg.sqrtm(D12.T @ D12).real)
        Sy = np.linalg.inv(linalg.sqrtm(D21 @ D21.T).real)
    except (np.linalg.LinAlgError, ValueError):
        raise AssumptionError("D12 or D21 is rank deficient; call check_assumptions first") from None
    if not (np.all(np.isfinite(Su)) and np.all(np.isfinite(Sy))):
        raise AssumptionError("D12 or D21 is rank deficient; call check_assumptions first")
    Tz = _orth_complete(D12 @ Su)          # p1 x p1
    Tw = _orth_complete((Sy @ D21).T)      # m1 x m1
    A = m["A"]
    B1, B2 = m["B1"] @ Tw, m["B2"] @ Su
    C1, C2 = Tz.T @ m["C1"], Sy @ m["C2"]
    D11 = Tz.T @ m["D11"] @ Tw
    p1, m1 = D11.shape
    m2, p2 = B2.shape[1], C2.shape[0]
    D12n = np.vstack([np.zeros((p1 - m2, m2)), np.eye(m2)])
    D21n = np.hstack([np.zeros((p2, m1 - p2)), np.eye(p2)])
    a, b = p1 - m2, m1 - p2
    D1111, D1112, D1121, D1122 = D11[:a, :b], D11[:a, b:], D11[a:, :b], D11[a:, b:]
    g1 = np.linalg.norm(np.hstack([D1111, D1112]), 2) if a and m1 else 0.0
    g2 = np.linalg.norm(np.hstack([D1111.T, D1121.T]), 2) if b and p1 else 0.0
    return {"A": A, "B1": B1, "B2": B2, "C1": C1, "C2": C2, "D11": D11, "D12": D12n, "D21": D21n,
            "Su": Su, "Sy": Sy, "Tz": Tz, "Tw": Tw, "gamma_d": float(max(g1, g2)),
            "blocks": (D1111, D1112, D1121, D1122)}


def _central_controller(nm: dict[str, Any], gamma: float) -> FixedGammaResult:
    """Glover & Doyle (1988) central controller for the normalised plant, any D11, D22 = 0.

    In the form of Zhou, Doyle & Glover (1996), Theorem 17.1 (p. 450-451):
    with D1• = [D11 D12], D•1 = [D11; D21],
    R = D1•ᵀD1• - diag(γ²I, 0), R̃ = D•1D•1ᵀ - diag(γ²I, 0),
    X∞ = Ric([A, 0; -C1ᵀC1, -Aᵀ] - [B; -C1ᵀD1•] R⁻¹ [D1•ᵀC1, Bᵀ]),
    Y∞ = Ric([Aᵀ, 0; -B1B1ᵀ, -A] - [Cᵀ; -B1D•1ᵀ] R̃⁻¹ [D•1B1ᵀ, C]);
    γ is admissible iff γ > max(σ̄[D1111, D1112], σ̄[D1111ᵀ, D1121ᵀ]), X∞ ≥ 0,
    Y∞ ≥ 0 and ρ(X∞Y∞) < γ².  For D11 = 0 this reduces to the formulas of
    the module docstring.
    """
    A, B1, B2, C1, C2, D11 = (nm[k] for k in ("A", "B1", "B2", "C1", "C2", "D11"))
    D12, D21 = nm["D12"], nm["D21"]
    D1111, D1112, D1121, D1122 = nm["blocks"]
    n = A.shape[0]
    p1, m1 = D11.shape
    m2, p2 = B2.shape[1], C2.shape[0]
    g2 = gamma * gamma
    if gamma <= nm["gamma_d"] * (1 + 1e-12):
        return FixedGammaResult(False, f"γ = {gamma:.6g} is not above the D11 bound {nm['gamma_d']:.6g}")
    B = np.hstack([B1, B2])
    C = np.vstack([C1, C2])
    D1d = np.hstack([D11, D12])            # D1•
    Dd1 = np.vstack([D11, D21])            # D•1
    R = D1d.T @ D1d - np.diag(np.r_[np.full(m1, g2), np.zeros(m2)])
    Rt = Dd1 @ Dd1.T - np.diag(np.r_[np.full(p1, g2), np.zeros(p2)])
    try:
        Ri = np.linalg.inv(R)
        Rti = np.linalg.inv(Rt)
    except np.linalg.LinAlgError:
        return FixedGammaResult(False, "R or R̃ is singular at this γ")
    Hx = (np.block([[A, np.zeros((n, n))], [-C1.T @ C1, -A.T]])
          - np.vstack([B, -C1.T @ D1d]) @ Ri @ np.hstack([D1d.T @ C1, B.T]))
    Hy = (np.block([[A.T, np.zeros((n, n))], [-B1 @ B1.T, -A]])
          - np.vstack([C.T, -B1 @ Dd1.T]) @ Rti @ np.hstack([Dd1 @ B1.T, C]))
    X = _ric(Hx)
    if X is None:
        return FixedGammaResult(False, "X∞ Riccati equation has no stabilising solution")
    Y = _ric(Hy)
    if Y is None:
        return FixedGammaResult(False, "Y∞ Riccati equation has no stabilising solution")
    tol = 1e-9 * max(np.linalg.norm(X), np.linalg.norm(Y), 1.0)
    if np.min(np.linalg.eigvalsh(X)) < -tol:
        return FixedGammaResult(False, "X∞ is not positive semidefinite")
    if np.min(np.linalg.eigvalsh(Y)) < -tol:
        return FixedGammaResult(False, "Y∞ is not positive semidefinite")
    rho = float(np.max(np.abs(np.linalg.eigvals(X @ Y)))) if n else 0.0
    if rho >= g2 * (1 - 1e-9):
        return FixedGammaResult(False, f"spectral radius of X∞Y∞ ({rho:.6g}) >= γ² ({g2:.6g})")
    F = -Ri @ (D1d.T @ C1 + B.T @ X)
    L = -(B1 @ Dd1.T + Y @ C.T) @ Rti
    b = m1 - p2
    a = p1 - m2
    F12, F2 = F[b:m1], F[m1:]
    L12, L2 = L[:, a:p1], L[:, p1:]
    Zi = np.eye(n) - Y @ X / g2
    if np.linalg.cond(Zi) > 1e12:
        return FixedGammaResult(False, f"I - γ⁻²Y∞X∞ is numerically singular (cond {np.linalg.cond(Zi):.3g})")
    Z = np.linalg.inv(Zi)
    G1 = np.linalg.inv(g2 * np.eye(a) - D1111 @ D1111.T) if a else np.zeros((0, 0))
    G2 = np.linalg.inv(g2 * np.eye(b) - D1111.T @ D1111) if b else np.zeros((0, 0))
    Dh11 = -D1121 @ D1111.T @ G1 @ D1112 - D1122
    try:
        Dh12 = np.linalg.cholesky(np.eye(m2) - D1121 @ G2 @ D1121.T)             # lower: Dh12 Dh12ᵀ
        Dh21 = np.linalg.cholesky(np.eye(p2) - D1112.T @ G1 @ D1112).T           # upper: Dh21ᵀ Dh21
    except np.linalg.LinAlgError:
        return FixedGammaResult(False, "D̂12 D̂12ᵀ or D̂21ᵀ D̂21 is not positive definite at this γ")
    Bh2 = Z @ (B2 + L12) @ Dh12
    Ch2 = -Dh21 @ (C2 + F12)
    Bh1 = -Z @ L2 + Bh2 @ np.linalg.solve(Dh12, Dh11)
    Ch1 = F2 + Dh11 @ np.linalg.solve(Dh21, Ch2)
    Ah = A + B @ F + Bh1 @ np.linalg.solve(Dh21, Ch2)
    K = ct.ss(Ah, Bh1, Ch1, Dh11)
    return FixedGammaResult(True, "admissible", K=K, X=X, Y=Y)


def riccati_controller(P: ct.StateSpace, nmeas: int, ncon: int, gamma: float) -> FixedGammaResult:
    """The central H∞ controller for a fixed γ, or the reason γ is not admissible.

    General plants: D11 ≠ 0 by the γ-dependent formulas of Glover & Doyle
    (1988) (:func:`_central_controller`), D22 ≠ 0 by loop shifting
    (:func:`qcar.science.plant.without_d22`), and discrete-time plants through the
    bilinear transform, which maps the problem onto a continuous one with the
    same γ (:func:`qcar.science.plant.bilinear_to_continuous`).  Only D12 of full
    column rank and D21 of full row rank (of the continuous image) are needed.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``, continuous or discrete.
    nmeas, ncon : int
        Number of measurements (last outputs) and controls (last inputs).
    gamma : float
        Level to test, > 0.

    Returns
    -------
    FixedGammaResult
        ``K`` closes ``u = K y`` on ``P`` itself (same ``dt``).  Not feasible
        (with the reason) when γ is at or below the D11 bound, a Riccati
        equation has no stabilising solution, X∞ or Y∞ is not positive
        semidefinite, ρ(X∞Y∞) ≥ γ², or the controller is not realisable.
        The controller is *not* verified here (:func:`hinf_riccati` does).

    Raises
    ------
    ValueError
        If ``gamma`` is not a finite number > 0, or a discrete plant has a
        pole at z = -1 (no bilinear image).
    AssumptionError
        If D12 or D21 is rank deficient.

    Examples
    --------
    >>> import control as ct
    >>> P = ct.ss([[1.0]], [[0.5, 2.0]], [[1.0], [1.0]], [[0.0, 1.0], [1.0, 0.0]])
    >>> riccati_controller(P, 1, 1, 2.0).feasible, riccati_controller(P, 1, 1, 0.5).reason
    (True, 'Y∞ is not positive semidefinite')
    """
    if not (isinstance(gamma, (int, float, np.floating)) and math.isfinite(gamma) and gamma > 0):
        raise ValueError(f"gamma: expected a finite number > 0, got {gamma!r}")
    dt = plant._dt(P)
    Pc = plant.bilinear_to_continuous(P) if dt else P
    P0, D22 = plant.without_d22(Pc, nmeas, ncon)
    nm = _normalize(partition(P0, nmeas, ncon))
    r = _central_controller(nm, float(gamma))
    if not r.feasible:
        return r
    Kn = r.K
    K0 = ct.ss(np.asarray(Kn.A), np.asarray(Kn.B) @ nm["Sy"], nm["Su"] @ np.asarray(Kn.C),
               nm["Su"] @ np.asarray(Kn.D) @ nm["Sy"])
    try:
        K = plant.restore_d22(K0, D22)
        if dt:
            K = plant.bilinear_to_discrete(K, dt)
    except ValueError as exc:
        return FixedGammaResult(False, f"controller not realisable: {exc}")
    return FixedGammaResult(True, "admissible", K=K, X=r.X, Y=r.Y)


@dataclass
class SynthesisResult:
    """A verified controller and how it was found.

    Parameters
    ----------
    K : control.StateSpace
        The controller, ``u = K y`` on the plant it was designed for (same
        ``dt``).
    gamma : float
        The verified bound: ‖F_l(P, K)‖∞ ≤ γ (1 + :data:`ACCEPT_RTOL`),
        certified by :func:`qcar.science.norms.certify_below`.
    achieved_norm : float
        ‖F_l(P, K)‖∞, the larger of the two norm methods' values.
    method : str
        How the controller was found (e.g. ``"riccati (own, bisection)"``).
    verified : bool
        Whether the independent verification passed (True for every result
        this package returns; a failed verification raises instead).
    closed_loop_poles : numpy.ndarray
        Poles of the closed loop [rad/s, or z-plane for a discrete loop].
    history : list of dict
        The γ levels tried, in order, with their outcome.
    info : dict of str to Any
        Method-specific details (bracket, iterations, solver status, ...).
    """

    K: ct.StateSpace
    gamma: float                    # verified bound: ||F_l(P, K)||∞ <= gamma (1 + ACCEPT_RTOL)
    achieved_norm: float            # ||F_l(P, K)||∞, two methods agreeing
    method: str
    verified: bool
    closed_loop_poles: np.ndarray
    history: list[dict[str, Any]] = field(default_factory=list)
    info: dict[str, Any] = field(default_factory=dict)


def verify_controller(P: ct.StateSpace, K: ct.StateSpace, gamma: float, *, what: str,
                      region: Any = None) -> tuple[bool, float, np.ndarray, str]:
    """Independent check: closed loop stable, norm (two methods) <= γ (1 + 1e-3), region met.

    In order: the closed loop ``F_l(P, K)`` is stable; the larger of the
    Hamiltonian and the grid norm is at most ``max(γ (1 + ACCEPT_RTOL),
    NORM_ZERO_ATOL)``; for finite γ, :func:`qcar.science.norms.certify_below`
    certifies that level; the poles lie in ``region`` if one is given.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``.
    K : control.StateSpace
        Controller ``y -> u`` (positive feedback, ``u = K y``).
    gamma : float
        The level to verify (units of z per unit of w).
    what : str
        Name of the loop in messages.
    region : PoleRegion, optional
        Closed-loop pole region (:class:`qcar.science.verify.PoleRegion`).

    Returns
    -------
    ok : bool
        Whether every check passed.
    value : float
        The achieved norm (``math.inf`` for an unstable loop).
    poles : numpy.ndarray
        The closed-loop poles.
    why : str
        ``"verified"`` or the first failed check.

    Raises
    ------
    IllPosedLoopError
        From :func:`qcar.science.plant.close_loop` if the loop is ill-posed.
    ValueError
        From :func:`qcar.science.plant.close_loop` if the dimensions or
        sampling times of P and K do not match.
    """
    CL = plant.close_loop(P, K)
    p = norms.poles(CL)
    if not norms.is_stable(CL):
        return False, math.inf, p, f"closed loop unstable (max Re λ = {np.max(p.real):.4g})"
    a = norms.hinf_norm(CL, method="hamiltonian", what=what).value
    b = norms.hinf_norm(CL, method="grid", what=what).value
    value = max(a, b)
    level = max(gamma * (1 + ACCEPT_RTOL), NORM_ZERO_ATOL)   # a numerically zero loop meets any γ >= 0
    if value > level:
        return False, value, p, f"achieved norm {value:.6g} exceeds γ = {gamma:.6g}"
    if math.isfinite(gamma) and not norms.certify_below(CL, level, what=what):
        return False, value, p, f"no Hamiltonian certificate that the norm is below γ (1 + {ACCEPT_RTOL:g})"
    if region is not None and not region.contains(p):
        return False, value, p, "closed-loop poles outside the requested region"
    return True, value, p, "verified"


def hinf_riccati(P: ct.StateSpace, nmeas: int, ncon: int, *, rtol: float = 1e-4, gamma_max: float = 1e8,
                 max_iter: int = 200, scale: bool = True) -> SynthesisResult:
    """Bisection on γ over :func:`riccati_controller`, each accepted γ verified independently.

    Any D11 and D22 (as MATLAB's ``hinfsyn`` and SLICOT's SB10AD), continuous
    or discrete plants (a discrete plant is solved on its bilinear image,
    which has the same γ, and the controller is mapped back and verified on
    the discrete loop itself).  Checks the assumptions first (raises
    :class:`AssumptionError` naming the violated one).  The doubling and the
    bisection are bounded (``gamma_max``, ``max_iter``); the verification
    phase takes at most 40 steps up, each to the next admissible level
    (itself searched for at most ``max_iter`` steps and up to ``gamma_max``),
    so the search cannot loop for ever.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]`` (MATLAB/SLICOT convention: the
        last ``nmeas`` outputs are y, the last ``ncon`` inputs u), continuous or
        discrete.
    nmeas : int
        Number of measurements y.
    ncon : int
        Number of controls u.
    rtol : float
        Relative width of the final bracket [γ_lower, γ], in (0, 1).
    gamma_max : float
        Largest γ the search for an admissible upper level tries (it doubles
        from 1e-3, or from twice the D11 bound).
    max_iter : int
        Largest number of fixed-γ Riccati tests in the doubling and bisection
        phases.
    scale : bool
        Balance the plant first (:func:`scale_plant`).

    Returns
    -------
    SynthesisResult
        ``K`` closes ``u = K y`` on ``P`` itself (same ``dt``).  ``gamma`` is
        the verified bound, ``info['gamma_lower']`` the largest level found
        infeasible (or the D11 bound); the optimum lies between.  A bracket
        narrowed to 0 (optimum γ = 0, e.g. a loop that can cancel the
        disturbance exactly) ends when γ falls below ``1e-9`` times the
        open-loop norm scale, with ``gamma_lower`` 0.  ``info`` also holds
        ``gamma_d11_bound``, ``iterations`` and ``discrete_via_bilinear``;
        ``history`` every γ tried and every verification.

    Raises
    ------
    ValueError
        If ``rtol`` is not in (0, 1).
    AssumptionError
        If an H∞ assumption fails (:func:`check_assumptions` with
        ``raise_on_failure``): e.g. D12 or D21 rank deficient, as in the
        thesis's D = 0 plants (use :func:`regularize` or
        :func:`qcar.science.lmi.hinf_lmi`).
    SynthesisError
        If no admissible γ is found up to ``gamma_max`` within ``max_iter``
        tests, or no γ passes the verification after 40 steps up from the
        bisection's bound.

    See Also
    --------
    riccati_controller : the test at one γ.
    verify_controller : the independent check each accepted γ passes.
    qcar.science.lmi.hinf_lmi : LMI synthesis, for singular (D = 0) plants.
    slicot_hinfsyn : SLICOT's SB10AD, guarded, for comparison.

    Notes
    -----
    The returned γ is the verified one, never the solver's: it can exceed the
    bisection's upper level by a few steps of ``1 + 10 rtol`` where a
    near-optimal controller fails the certificate.

    Examples
    --------
    S&P Example 2.11 (design 1), whose published optimum is γ = 1.37:

    >>> from qcar.science import hinf_problems
    >>> p = hinf_problems.sp_example_2_11(design=1)
    >>> res = hinf_riccati(p.P, p.nmeas, p.ncon)
    >>> round(res.gamma, 2), res.verified
    (1.37, True)
    >>> bool(res.info["gamma_lower"] <= res.achieved_norm <= res.gamma * (1 + 1e-3))
    True

    A plant with D = 0 (no control penalty, noise-free measurement) is
    refused with the reason:

    >>> from qcar.science import models, plant
    >>> hinf_riccati(plant.generalized_plant(models.appendix_b()), 1, 1)
    Traceback (most recent call last):
        ...
    qcar.science.synthesis.AssumptionError: H∞ assumption violated: D12 (z <- u) is not of full column rank (singular values [0.0]): the control effort is not penalised; regularise (see regularize) or use the LMI method
    """
    if not (0 < rtol < 1):
        raise ValueError(f"rtol: expected a relative tolerance in (0, 1), got {rtol!r}")
    dt = plant._dt(P)
    Pd = P
    if dt:
        P = plant.bilinear_to_continuous(P)
    check_assumptions(P, nmeas, ncon, raise_on_failure=True)
    P0, D22 = plant.without_d22(P, nmeas, ncon)
    Ps, T, Su, Sy = scale_plant(P0, nmeas, ncon) if scale else (P0, None, np.eye(ncon), np.eye(nmeas))
    g_d = gamma_lower_bound_d11(Ps, nmeas, ncon)
    history: list[dict[str, Any]] = []

    def attempt(g: float) -> FixedGammaResult:
        r = riccati_controller(Ps, nmeas, ncon, g)
        history.append({"gamma": g, "feasible": r.feasible, "reason": r.reason})
        return r

    def final(Kt: ct.StateSpace) -> ct.StateSpace:
        K = plant.restore_d22(unscale_controller(Kt, Su, Sy), D22)
        return plant.bilinear_to_discrete(K, dt) if dt else K

    # upper bound: double from a small value (or from just above the D11 bound) until admissible
    hi = 1e-3 if g_d == 0 else 2.0 * g_d
    r_hi = attempt(hi)
    while not r_hi.feasible:
        hi *= 2.0
        if hi > gamma_max or len(history) > max_iter:
            raise SynthesisError(f"no admissible γ up to {gamma_max:g}: last reason: {r_hi.reason}")
        r_hi = attempt(hi)
    lo = max(hi / 2.0, g_d) if len(history) > 1 else g_d
    floor = 1e-9 * max(np.linalg.norm(np.asarray(P.D)), 1.0)
    while hi - lo > rtol * hi and len(history) < max_iter and hi > floor:
        mid = 0.5 * (lo + hi)
        r = attempt(mid)
        if r.feasible:
            hi, r_hi = mid, r
        else:
            lo = mid
    # accept only a verified γ: step up from the bisection's bound if the check fails
    for _ in range(40):
        K = final(r_hi.K)
        ok, value, p, why = verify_controller(Pd, K, hi, what=f"{Pd.name or 'plant'} Riccati γ={hi:.6g}")
        history.append({"gamma": hi, "verification": why, "achieved_norm": value})
        if ok:
            return SynthesisResult(K=K, gamma=hi, achieved_norm=value, method="riccati (own, bisection)",
                                   verified=True, closed_loop_poles=p, history=history,
                                   info={"gamma_lower": lo, "gamma_d11_bound": g_d,
                                         "iterations": len(history), "discrete_via_bilinear": bool(dt)})
        hi *= 1.0 + 10 * rtol
        r_hi = attempt(hi)
        steps = 0
        while not r_hi.feasible:
            # γ above a feasible one is feasible in exact arithmetic; bounded, as numerics may disagree
            steps += 1
            if hi > gamma_max or steps > max_iter:
                raise SynthesisError(f"no admissible γ above the verified-candidate bound up to {gamma_max:g} "
                                     f"within {max_iter} steps: last reason: {r_hi.reason}")
            hi *= 1.0 + 10 * rtol
            r_hi = attempt(hi)
    raise SynthesisError(f"no γ could be verified; last: {history[-1]}")


# --------------------------------------------------------------------------
# SLICOT through python-control, in a child process with a time limit


def _single_threaded_blas() -> None:
    """Make this process's OpenBLAS copies run one thread.

    An idle OpenBLAS thread spins, and spins longer on a busy machine, so with
    several threads the CPU time a computation uses depends on the load; with
    one it is the computation's own.  Copies loaded later read the variable.
    """
    os.environ["OPENBLAS_NUM_THREADS"] = "1"
    try:
        with open("/proc/self/maps", encoding="utf-8") as fh:
            libs = sorted({line.split()[-1] for line in fh if "openblas" in line.rsplit("/", 1)[-1]})
    except OSError:
        return
    for lib in libs:
        try:
            handle = ctypes.CDLL(lib)
        except OSError:
            continue
        for symbol in ("scipy_openblas_set_num_threads64_", "scipy_openblas_set_num_threads",
                       "openblas_set_num_threads64_", "openblas_set_num_threads"):
            fn = getattr(handle, symbol, None)
            if fn is not None:
                fn(ctypes.c_int(1))
                break


def _hinfsyn_child(args: tuple, queue: "mp.Queue", cpu_limit_s: float) -> None:
    A, B, C, D, nmeas, ncon = args
    # A CPU-time limit, not a wall-clock one: whether SB10AD "finishes" must not depend on the machine's load.
    _single_threaded_blas()
    limit = max(1, math.ceil(cpu_limit_s))
    resource.setrlimit(resource.RLIMIT_CPU, (limit, limit + 1))
    try:
        P = ct.ss(A, B, C, D)
        K, CL, gam, rcond = ct.hinfsyn(P, nmeas, ncon)
        queue.put(("ok", (np.asarray(K.A), np.asarray(K.B), np.asarray(K.C), np.asarray(K.D)), float(gam)))
    except Exception as exc:  # the child reports; the parent decides
        queue.put(("error", f"{type(exc).__name__}: {exc}", None))


def slicot_hinfsyn(P: ct.StateSpace, nmeas: int, ncon: int, *, cpu_limit_s: float = 30.0,
                   wall_limit_s: float | None = None) -> dict[str, Any]:
    """python-control's ``hinfsyn`` (SLICOT SB10AD) in a child process with a CPU-time limit.

    The reported γ is not trusted (SB10AD only checks closed-loop stability
    during its search): the closed loop is formed and its norm computed here.
    Nothing here hangs the caller.  The child is forked, so this needs a
    platform with ``fork`` (and ``resource``, POSIX).

    The limit is on the child's CPU time (``RLIMIT_CPU``), with its BLAS on
    one thread (idle BLAS threads spin, longer on a busy machine), so the
    outcome does not depend on how busy the machine is; a wall-clock limit,
    by default twenty times the CPU limit, only backs it up.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``.
    nmeas : int
        Number of measurements y (the last outputs).
    ncon : int
        Number of controls u (the last inputs).
    cpu_limit_s : float
        CPU time the child may use [s] (rounded up to whole seconds).
    wall_limit_s : float, optional
        Wall-clock backstop [s]; default ``20 * cpu_limit_s``.

    Returns
    -------
    dict of str to Any
        ``"status"``: ``"ok"``, ``"error"`` or ``"timeout"``; ``"message"`` on
        error or timeout; on success ``"K"`` (the controller),
        ``"reported_gamma"`` (SB10AD's γ), ``"closed_loop_stable"``,
        ``"achieved_norm"`` (the H∞ norm of the closed loop, ``math.inf`` if
        unstable) and ``"reported_gamma_is_bound"`` (whether the achieved norm
        is within ``ACCEPT_RTOL`` of the reported γ or below).

    Raises
    ------
    ValueError
        If ``cpu_limit_s`` or ``wall_limit_s`` is not positive.
    """
    wall = 20.0 * cpu_limit_s if wall_limit_s is None else wall_limit_s
    if not (cpu_limit_s > 0 and wall > 0):
        raise ValueError(f"cpu_limit_s and wall_limit_s must be > 0 s, got {cpu_limit_s!r} and {wall_limit_s!r}")
    ctx = mp.get_context("fork")
    q: mp.Queue = ctx.Queue()
    args = (np.asarray(P.A), np.asarray(P.B), np.asarray(P.C), np.asarray(P.D), nmeas, ncon)
    proc = ctx.Process(target=_hinfsyn_child, args=(args, q, cpu_limit_s), daemon=True)
    proc.start()
    proc.join(wall)
    if proc.is_alive():
        proc.kill()
        proc.join()
        return {"status": "timeout", "message": f"SB10AD did not return within {wall:g} s of wall-clock time (killed)"}
    if proc.exitcode in (-signal.SIGXCPU, -signal.SIGKILL):
        return {"status": "timeout",
                "message": f"SB10AD used more than {math.ceil(cpu_limit_s):d} s of CPU time (stopped)"}
    try:
        status, payload, gam = q.get(timeout=5.0)
    except Exception:
        return {"status": "error", "message": f"child exited with code {proc.exitcode} and no result"}
    if status != "ok":
        return {"status": "error", "message": payload}
    K = ct.ss(*payload)
    CL = plant.close_loop(P, K)
    stable = norms.is_stable(CL)
    achieved = norms.hinf_norm(CL).value if stable else math.inf
    return {"status": "ok", "K": K, "reported_gamma": gam, "closed_loop_stable": stable,
            "achieved_norm": achieved,
            "reported_gamma_is_bound": bool(stable and achieved <= gam * (1 + ACCEPT_RTOL))}
