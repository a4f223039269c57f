"""Formulas of §2.1 and §5.1.2 evaluated as printed, beside their standard forms.

:mod:`qcar.science.derivation` covers the equations of motion and most of Chapter 2;
this module holds the ones whose printed form is checked against a reference
by running it:

* eq. 2.8, the energy of a viscous damper, printed ``E = c ∫ ẋ² dx``, against
  the work of the damper force ``∮ F dx = c ∫ ẋ² dt``;
* eq. 2.20, the phase angle ``φ = tan⁻¹(cω / (k - mω²))``, against the phase
  of the forced oscillator's response and eq. 2.24-2.26;
* eq. 5.21-5.22, the Hamiltonians of the H∞ γ-test, printed with B_u and B_w
  in each other's places (H) and with -B_u B_uᵀ for -B_w B_wᵀ (J), against the
  Doyle-Glover-Khargonekar-Francis (1989) forms
  ``H∞ = [A, γ⁻² B1B1ᵀ - B2B2ᵀ; -C1ᵀC1, -Aᵀ]``,
  ``J∞ = [Aᵀ, γ⁻² C1ᵀC1 - C2ᵀC2; -B1B1ᵀ, -A]`` (B1 = B_w, B2 = B_u), and the
  central controller of eq. 5.26-5.30 built from either;
* the γ-iteration bisection of §5.1.2 for the H∞ norm, with its step 2
  estimate ``(γ_u - γ_l)/2`` and its step 5 update (imaginary-axis eigenvalues
  make γ the new *upper* bound) as printed or corrected (``(γ_u + γ_l)/2``;
  imaginary-axis eigenvalues mean γ < ||G||∞, so γ is a *lower* bound).

The γ-test needs a plant in the normal form of Doyle et al. (D11 = 0, D22 = 0,
D12ᵀ[C1 D12] = [0 I], D21[B1ᵀ D21ᵀ] = [0 I]); :func:`normal_form` scales u and
y of a regularised plant (:func:`qcar.science.synthesis.regularize`) into it and
refuses a plant that is not, naming the condition that fails.

Examples
--------
>>> import control as ct
>>> from qcar.science import printed_formulas as pf
>>> G = ct.ss(ct.tf([100], [1, 2, 100]))          # ||G||∞ = 5.025189
>>> lo, hi = pf.norm_bracket(G)
>>> round(pf.bisection_section_5_1_2(G, lo, hi, 1e-6)["estimate"], 5)
5.02519
>>> pf.bisection_section_5_1_2(G, lo, hi, 1e-6, printed_estimate=True, printed_update=True)["estimate"] < 1e-4
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import control as ct
import numpy as np
from scipy import integrate, linalg

from qcar.science import synthesis

__all__ = [
    "FORMS", "AXIS_RTOL", "damper_energy_per_cycle", "phase_eq_2_20_deg", "phase_oscillator_deg",
    "NormalForm", "normal_form", "hamiltonian_h", "hamiltonian_j", "GammaTest", "gamma_test",
    "central_controller", "optimal_gamma", "norm_hamiltonian", "has_imaginary_axis_eigenvalue",
    "norm_bracket", "bisection_section_5_1_2",
]

FORMS = ("standard", "printed")
AXIS_RTOL = 1e-8      # |Re λ| below this fraction of |λ| counts as on the imaginary axis


# ---------------------------------------------------------------- §2.1: eq. 2.8 and 2.20


def damper_energy_per_cycle(c_N_s_m: float, amplitude_m: float, omega_rad_s: float) -> dict[str, float]:
    """Energy over one cycle of ``x = X sin ωt`` through a viscous damper, three ways.

    Parameters
    ----------
    c_N_s_m : float
        Damping coefficient [N·s/m], > 0.
    amplitude_m : float
        Displacement amplitude X [m], > 0.
    omega_rad_s : float
        Frequency ω [rad/s], > 0.

    Returns
    -------
    dict
        ``eq_2_8_as_printed``: ``c ∮ ẋ² dx = c ∫₀ᵀ ẋ³ dt`` (quadrature; zero
        over a full cycle, reported as exactly 0.0 below round-off);
        ``corrected``: ``c ∫₀ᵀ ẋ² dt`` (quadrature);
        ``work_of_damper_force``: ``∮ F dx = π c ω X²``, the area of the
        force-displacement ellipse of ``F = c ẋ`` (closed form, the reference).
        All in J, except the printed form, whose unit is N·m²/s.

    Raises
    ------
    ValueError
        If an argument is not a finite number > 0 (the message names it).

    Examples
    --------
    >>> import math
    >>> e = damper_energy_per_cycle(20.0, 0.01, 3.0)
    >>> e["eq_2_8_as_printed"], math.isclose(e["corrected"], e["work_of_damper_force"], rel_tol=1e-10)
    (0.0, True)
    """
    for name, v in (("c_N_s_m", c_N_s_m), ("amplitude_m", amplitude_m), ("omega_rad_s", omega_rad_s)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"damper_energy_per_cycle: {name} must be a positive number, got {v!r}")
    period = 2 * math.pi / omega_rad_s

    def xdot(t: float) -> float:
        return amplitude_m * omega_rad_s * math.cos(omega_rad_s * t)

    scale3 = (amplitude_m * omega_rad_s) ** 3 * period
    scale2 = (amplitude_m * omega_rad_s) ** 2 * period
    printed = c_N_s_m * integrate.quad(lambda t: xdot(t) ** 3, 0.0, period, epsabs=1e-12 * scale3,
                                       epsrel=1e-12, limit=200)[0]
    # The quadrature's residue of an integral that is zero depends on the libm's last bits; below
    # round-off of the integrand's scale it is reported as the 0 it is, so results stay byte-stable.
    if abs(printed) <= 1e3 * np.finfo(float).eps * c_N_s_m * scale3:
        printed = 0.0
    corrected = c_N_s_m * integrate.quad(lambda t: xdot(t) ** 2, 0.0, period, epsabs=1e-13 * scale2,
                                         epsrel=1e-12, limit=200)[0]
    return {"eq_2_8_as_printed": printed, "corrected": corrected,
            "work_of_damper_force": math.pi * c_N_s_m * omega_rad_s * amplitude_m**2}


def phase_eq_2_20_deg(m_kg: float, k_N_m: float, c_N_s_m: float, omega_rad_s: np.ndarray) -> np.ndarray:
    """Eq. 2.20 as printed, ``φ = tan⁻¹(cω / (k - mω²))`` [deg], on its continuous branch.

    The branch is the one through eq. 2.24's 0° at ω = 0 (``atan2``), so that
    ω = ω_n (a zero denominator) is +90° rather than a division by zero.

    Parameters
    ----------
    m_kg : float
        Mass [kg].
    k_N_m : float
        Stiffness [N/m].
    c_N_s_m : float
        Viscous damping [N·s/m].
    omega_rad_s : numpy.ndarray
        Forcing frequencies [rad/s].

    Returns
    -------
    numpy.ndarray
        φ in [0°, 180°] [deg], same shape as ``omega_rad_s``: the printed
        formula has the opposite sign of the response's phase lag.
    """
    w = np.asarray(omega_rad_s, dtype=float)
    return np.degrees(np.arctan2(c_N_s_m * w, k_N_m - m_kg * w**2))


def phase_oscillator_deg(m_kg: float, k_N_m: float, c_N_s_m: float, omega_rad_s: np.ndarray) -> np.ndarray:
    """Phase of x relative to the force f for ``m ẍ + c ẋ + k x = f`` [deg], from its state space.

    Parameters
    ----------
    m_kg : float
        Mass [kg].
    k_N_m : float
        Stiffness [N/m].
    c_N_s_m : float
        Viscous damping [N·s/m].
    omega_rad_s : numpy.ndarray
        Forcing frequencies [rad/s].

    Returns
    -------
    numpy.ndarray
        Phase of X/F in (-180°, 0°] [deg], one per frequency (the reference
        for :func:`phase_eq_2_20_deg`).

    Examples
    --------
    >>> import numpy as np
    >>> np.round(phase_oscillator_deg(1.0, 4.0, 0.5, np.array([2.0])), 6)   # at ω_n: -90°
    array([-90.])
    """
    sys = ct.ss([[0.0, 1.0], [-k_N_m / m_kg, -c_N_s_m / m_kg]], [[0.0], [1.0 / m_kg]], [[1.0, 0.0]], [[0.0]])
    w = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
    h = np.array([complex(np.squeeze(sys(1j * x))) for x in w])
    # Im h < 0 for every ω > 0, so the principal angle is already continuous in (-180°, 0°].
    return np.degrees(np.angle(h))


# ---------------------------------------------------------------- §5.1.2: eq. 5.21-5.30


@dataclass(frozen=True)
class NormalForm:
    """A plant in the normal form of Doyle et al. (1989) and the scalings that took it there.

    ``u = S_u ũ`` and ``ỹ = S_y y``; :attr:`B2` and :attr:`C2` are those of ũ, ỹ.

    Parameters
    ----------
    A : numpy.ndarray
        State matrix.
    B1 : numpy.ndarray
        Disturbance input matrix (B_w).
    B2 : numpy.ndarray
        Scaled control input matrix (B_u S_u).
    C1 : numpy.ndarray
        Performance output matrix (C_z).
    C2 : numpy.ndarray
        Scaled measurement matrix (S_y C_y).
    S_u : numpy.ndarray
        Control scaling ``(D12ᵀD12)^-½``.
    S_y : numpy.ndarray
        Measurement scaling ``(D21D21ᵀ)^-½``.
    """

    A: np.ndarray
    B1: np.ndarray
    B2: np.ndarray
    C1: np.ndarray
    C2: np.ndarray
    S_u: np.ndarray
    S_y: np.ndarray


def normal_form(P: ct.StateSpace, nmeas: int, ncon: int, *, rtol: float = 1e-9) -> NormalForm:
    """Scale u and y of ``P`` so that D12ᵀD12 = I and D21D21ᵀ = I; check the rest of the normal form.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]`` (e.g. regularised by
        :func:`qcar.science.synthesis.regularize`).
    nmeas : int
        Number of measurements (the last outputs).
    ncon : int
        Number of controls (the last inputs).
    rtol : float
        Tolerance of the conditions, relative to the largest norm of A, B1,
        B2, C1, C2 (or 1).

    Returns
    -------
    NormalForm
        The scaled matrices and the scalings.

    Raises
    ------
    ValueError
        Naming the condition that fails: D11 = 0, D22 = 0, D12 full column
        rank, D21 full row rank, D12ᵀC1 = 0, B1D21ᵀ = 0.
    AssumptionError
        From :func:`qcar.science.synthesis.partition` if nmeas and ncon leave
        no w or z.
    """
    m = synthesis.partition(P, nmeas, ncon)
    scale = max(1.0, *(float(np.linalg.norm(m[k])) for k in ("A", "B1", "B2", "C1", "C2")))
    for key in ("D11", "D22"):
        if np.linalg.norm(m[key]) > rtol * scale:
            raise ValueError(f"normal_form: {key} must be 0 (it is {m[key].tolist()})")
    R1, R2 = m["D12"].T @ m["D12"], m["D21"] @ m["D21"].T
    for key, R in (("D12 (full column rank)", R1), ("D21 (full row rank)", R2)):
        if np.min(np.linalg.eigvalsh(R)) <= rtol * max(np.max(np.abs(R)), 1e-300):
            raise ValueError(f"normal_form: {key} fails; regularise the plant first (qcar.science.synthesis.regularize)")
    S_u = np.linalg.inv(linalg.sqrtm(R1).real)
    S_y = np.linalg.inv(linalg.sqrtm(R2).real)
    D12, D21 = m["D12"] @ S_u, S_y @ m["D21"]
    if np.linalg.norm(D12.T @ m["C1"]) > rtol * scale:
        raise ValueError("normal_form: D12ᵀC1 must be 0 (the control effort and the performance output are cross-weighted)")
    if np.linalg.norm(m["B1"] @ D21.T) > rtol * scale:
        raise ValueError("normal_form: B1D21ᵀ must be 0 (the disturbance and the sensor noise are correlated)")
    return NormalForm(A=m["A"], B1=m["B1"], B2=m["B2"] @ S_u, C1=m["C1"], C2=S_y @ m["C2"], S_u=S_u, S_y=S_y)


def _form(form: str, what: str) -> str:
    if form not in FORMS:
        raise ValueError(f"{what}: form must be one of {FORMS}, got {form!r}")
    return form


def hamiltonian_h(nf: NormalForm, gamma: float, form: str = "standard") -> np.ndarray:
    """Eq. 5.21: ``[A, γ⁻² B_w B_wᵀ - B_u B_uᵀ; -C_zᵀC_z, -Aᵀ]`` (standard) or with B_u, B_w swapped (printed).

    Parameters
    ----------
    nf : NormalForm
        The plant in normal form (:func:`normal_form`).
    gamma : float
        The level γ > 0.
    form : {"standard", "printed"}
        Which of the two forms (see the module docstring).

    Returns
    -------
    numpy.ndarray
        The 2n×2n Hamiltonian H.

    Raises
    ------
    ValueError
        If ``form`` is not one of :data:`FORMS`.
    """
    g2 = gamma**-2
    BwBw, BuBu = nf.B1 @ nf.B1.T, nf.B2 @ nf.B2.T
    R = g2 * BwBw - BuBu if _form(form, "hamiltonian_h") == "standard" else g2 * BuBu - BwBw
    return np.block([[nf.A, R], [-nf.C1.T @ nf.C1, -nf.A.T]])


def hamiltonian_j(nf: NormalForm, gamma: float, form: str = "standard") -> np.ndarray:
    """Eq. 5.22: ``[Aᵀ, γ⁻² C_zᵀC_z - C_yᵀC_y; -B_w B_wᵀ, -A]`` (standard) or with -B_u B_uᵀ below (printed).

    Parameters
    ----------
    nf : NormalForm
        The plant in normal form (:func:`normal_form`).
    gamma : float
        The level γ > 0.
    form : {"standard", "printed"}
        Which of the two forms (see the module docstring).

    Returns
    -------
    numpy.ndarray
        The 2n×2n Hamiltonian J.

    Raises
    ------
    ValueError
        If ``form`` is not one of :data:`FORMS`.
    """
    lower = nf.B1 @ nf.B1.T if _form(form, "hamiltonian_j") == "standard" else nf.B2 @ nf.B2.T
    return np.block([[nf.A.T, gamma**-2 * nf.C1.T @ nf.C1 - nf.C2.T @ nf.C2], [-lower, -nf.A]])


@dataclass
class GammaTest:
    """Eq. 5.23-5.25 at one γ: admissible or the first condition that fails.

    Parameters
    ----------
    gamma : float
        The level tested.
    admissible : bool
        Whether every condition holds.
    reason : str
        ``"admissible"`` or the first failed condition.
    X : numpy.ndarray or None
        Ric(H) when it exists.
    Y : numpy.ndarray or None
        Ric(J) when it exists (and X does).
    """

    gamma: float
    admissible: bool
    reason: str
    X: np.ndarray | None = None
    Y: np.ndarray | None = None


def gamma_test(nf: NormalForm, gamma: float, *, h_form: str = "standard", j_form: str = "standard") -> GammaTest:
    """Eq. 5.23-5.25: H, J in dom(Ric), X = Ric(H) ≥ 0, Y = Ric(J) ≥ 0, ρ(XY) < γ².

    Parameters
    ----------
    nf : NormalForm
        The plant in normal form (:func:`normal_form`).
    gamma : float
        The level γ, finite and > 0.
    h_form : {"standard", "printed"}
        Form of H (eq. 5.21).
    j_form : {"standard", "printed"}
        Form of J (eq. 5.22).

    Returns
    -------
    GammaTest
        The outcome, with X and Y where they were computed.

    Raises
    ------
    ValueError
        If ``gamma`` is not a finite number > 0, or a form is unknown.
    """
    if not (math.isfinite(gamma) and gamma > 0):
        raise ValueError(f"gamma_test: gamma must be a positive number, got {gamma!r}")
    X = synthesis._ric(hamiltonian_h(nf, gamma, h_form))
    if X is None:
        return GammaTest(gamma, False, "H not in dom(Ric)")
    Y = synthesis._ric(hamiltonian_j(nf, gamma, j_form))
    if Y is None:
        return GammaTest(gamma, False, "J not in dom(Ric)", X=X)
    for name, M in (("X", X), ("Y", Y)):
        if np.min(np.linalg.eigvalsh(M)) < -1e-9 * max(np.linalg.norm(M), 1.0):
            return GammaTest(gamma, False, f"{name} not positive semidefinite", X=X, Y=Y)
    rho = float(np.max(np.abs(np.linalg.eigvals(X @ Y))))
    if rho >= gamma**2:
        return GammaTest(gamma, False, f"ρ(XY) = {rho:.6g} ≥ γ²", X=X, Y=Y)
    return GammaTest(gamma, True, "admissible", X=X, Y=Y)


def central_controller(nf: NormalForm, test: GammaTest) -> ct.StateSpace:
    """Eq. 5.26-5.30 from an admissible test's X, Y, for the plant's own u and y (``u = K y``).

    ``A∞ = A + γ⁻² B1B1ᵀX + B2F + ZLC2``, ``F = -B2ᵀX``, ``L = -YC2ᵀ``,
    ``Z = (I - γ⁻² YX)⁻¹``, ``K = [A∞, -ZL; F, 0]``; then ``K = S_u K̃ S_y``.

    Parameters
    ----------
    nf : NormalForm
        The plant in normal form (:func:`normal_form`).
    test : GammaTest
        An admissible result of :func:`gamma_test` on ``nf``.

    Returns
    -------
    control.StateSpace
        The central controller (continuous, D = 0), for the unscaled u and y.

    Raises
    ------
    ValueError
        If ``test`` is not admissible.
    """
    if not test.admissible:
        raise ValueError(f"central_controller: γ = {test.gamma:.6g} is not admissible ({test.reason})")
    g2, X, Y = test.gamma**-2, test.X, test.Y
    F = -nf.B2.T @ X
    L = -Y @ nf.C2.T
    Z = np.linalg.inv(np.eye(nf.A.shape[0]) - g2 * Y @ X)
    A_inf = nf.A + g2 * nf.B1 @ nf.B1.T @ X + nf.B2 @ F + Z @ L @ nf.C2
    return ct.ss(A_inf, -Z @ L @ nf.S_y, nf.S_u @ F, np.zeros((nf.S_u.shape[0], nf.S_y.shape[0])))


def optimal_gamma(nf: NormalForm, *, h_form: str = "standard", j_form: str = "standard",
                  gamma_min: float = 1e-3, gamma_max: float = 1e5, n_grid: int = 161,
                  rtol: float = 1e-6) -> dict[str, Any]:
    """Smallest γ the test of eq. 5.23-5.25 admits, with the shape of its admissible set.

    A geometric grid on [gamma_min, gamma_max] shows whether the admissible
    set is an interval [γ_opt, gamma_max] (``transitions`` = 1, as the
    theory says it is for the standard forms); the lowest grid point from
    which every larger one is admissible is then bisected to ``rtol``.

    Parameters
    ----------
    nf : NormalForm
        The plant in normal form (:func:`normal_form`).
    h_form, j_form : {"standard", "printed"}
        Forms of H and J.
    gamma_min, gamma_max : float
        Ends of the grid, 0 < gamma_min < gamma_max.
    n_grid : int
        Number of grid points, at least 3.
    rtol : float
        Relative width of the final bisection bracket, in (0, 1e-2).

    Returns
    -------
    dict
        ``"gamma_opt"`` (the upper end of the final bracket; ``math.inf`` when
        ``gamma_max`` is not admissible), ``"transitions"`` (changes of
        admissibility along the grid) and ``"admissible_at_gamma_max"``.

    Raises
    ------
    ValueError
        If the settings are out of range, or every grid γ is admissible (lower
        ``gamma_min``).
    """
    if not (0 < gamma_min < gamma_max and n_grid >= 3 and 0 < rtol < 1e-2):
        raise ValueError(f"optimal_gamma: need 0 < gamma_min < gamma_max, n_grid >= 3 and 0 < rtol < 1e-2; "
                         f"got {gamma_min!r}, {gamma_max!r}, {n_grid!r}, {rtol!r}")
    grid = np.geomspace(gamma_min, gamma_max, n_grid)
    ok = [gamma_test(nf, float(g), h_form=h_form, j_form=j_form).admissible for g in grid]
    transitions = int(sum(a != b for a, b in zip(ok[:-1], ok[1:])))
    if not ok[-1]:
        return {"gamma_opt": math.inf, "transitions": transitions, "admissible_at_gamma_max": False}
    k = len(ok) - 1
    while k > 0 and ok[k - 1]:
        k -= 1
    if k == 0:
        raise ValueError(f"optimal_gamma: every grid γ down to gamma_min = {gamma_min:g} is admissible; lower it")
    lo, hi = float(grid[k - 1]), float(grid[k])
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        if gamma_test(nf, mid, h_form=h_form, j_form=j_form).admissible:
            hi = mid
        else:
            lo = mid
    return {"gamma_opt": hi, "transitions": transitions, "admissible_at_gamma_max": True}


# ---------------------------------------------------------------- §5.1.2: the bisection for ||G||∞


def _matrices(sys: ct.StateSpace) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    if sys.dt not in (0, None):
        raise ValueError("the §5.1.2 bisection is for continuous-time systems")
    return tuple(np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D))


def norm_hamiltonian(sys: ct.StateSpace, gamma: float) -> np.ndarray:
    """H_γ of the norm test (Zhou, Doyle & Glover 1996, Lemma 4.7), γ > σ̄(D).

    ``H_γ = [A + BR⁻¹DᵀC, BR⁻¹Bᵀ; -Cᵀ(I + DR⁻¹Dᵀ)C, -(A + BR⁻¹DᵀC)ᵀ]``,
    ``R = γ²I - DᵀD``; for stable G it has an imaginary-axis eigenvalue iff
    γ ≤ ||G||∞.

    Parameters
    ----------
    sys : control.StateSpace
        A continuous-time system G.
    gamma : float
        The level γ, above σ̄(D).

    Returns
    -------
    numpy.ndarray
        The 2n×2n Hamiltonian.

    Raises
    ------
    ValueError
        If ``gamma`` ≤ σ̄(D), or ``sys`` is discrete.
    """
    A, B, C, D = _matrices(sys)
    if D.size and gamma <= np.linalg.norm(D, 2):
        raise ValueError(f"norm_hamiltonian: gamma = {gamma!r} must exceed σ̄(D) = {np.linalg.norm(D, 2):.6g}")
    Ri = np.linalg.inv(gamma**2 * np.eye(B.shape[1]) - D.T @ D)
    Ah = A + B @ Ri @ D.T @ C
    return np.block([[Ah, B @ Ri @ B.T], [-C.T @ (np.eye(C.shape[0]) + D @ Ri @ D.T) @ C, -Ah.T]])


def has_imaginary_axis_eigenvalue(H: np.ndarray, rtol: float = AXIS_RTOL) -> bool:
    """``λ(H) ∩ C⁰ ≠ ∅`` to a relative tolerance.

    Parameters
    ----------
    H : numpy.ndarray
        A square matrix (a Hamiltonian).
    rtol : float
        An eigenvalue with |Re λ| ≤ rtol · max(1, |λ|) counts as on the axis.

    Returns
    -------
    bool
        Whether any eigenvalue is on the imaginary axis.
    """
    lam = np.linalg.eigvals(H)
    return bool(np.any(np.abs(lam.real) <= rtol * np.maximum(1.0, np.abs(lam))))


def norm_bracket(sys: ct.StateSpace) -> tuple[float, float]:
    """Step 1's bracket: γ_l = max(σ̄(D), σ̄(G(0))), γ_u = σ̄(D) + 2 Σ Hankel singular values.

    Both are standard bounds on ||G||∞ of a stable G (the upper one is Enns'
    and Glover's); the system must be stable.

    Parameters
    ----------
    sys : control.StateSpace
        A continuous-time system G.

    Returns
    -------
    (float, float)
        γ_l ≤ ||G||∞ ≤ γ_u.

    Raises
    ------
    ValueError
        If ``sys`` is discrete or not stable.
    """
    A, B, C, D = _matrices(sys)
    if np.max(np.linalg.eigvals(A).real) >= 0:
        raise ValueError("norm_bracket: the system must be stable")
    Wc = linalg.solve_continuous_lyapunov(A, -B @ B.T)
    Wo = linalg.solve_continuous_lyapunov(A.T, -C.T @ C)
    hsv = np.sqrt(np.abs(np.linalg.eigvals(Wc @ Wo)))
    sd = float(np.linalg.norm(D, 2)) if D.size else 0.0
    g0 = float(np.linalg.svd(C @ np.linalg.solve(-A, B) + D, compute_uv=False)[0])
    return max(sd, g0), sd + 2.0 * float(np.sum(hsv))


def bisection_section_5_1_2(sys: ct.StateSpace, gamma_l: float, gamma_u: float, eps: float, *,
                            printed_estimate: bool = False, printed_update: bool = False,
                            max_iter: int = 500) -> dict[str, Any]:
    """Steps 1-5 of §5.1.2's γ-iteration for ||G||∞, as printed or corrected.

    Step 2: stop when ``(γ_u - γ_l)/γ_l ≤ eps``; the estimate is
    ``(γ_u - γ_l)/2`` as printed or ``(γ_u + γ_l)/2`` corrected.  Step 5: when
    H_γ has an imaginary-axis eigenvalue the printed text sets ``[γ_l γ]``
    (γ the new upper bound), otherwise ``[γ γ_max]``; corrected, the first
    case makes γ the new lower bound and the second the new upper bound.
    ``γ_max`` is read as the current upper end: on every path the printed
    update can take it has not changed since step 1 when it is used.

    Parameters
    ----------
    sys : control.StateSpace
        A continuous-time system G.
    gamma_l, gamma_u : float
        Initial bracket, 0 < gamma_l < gamma_u (e.g. :func:`norm_bracket`).
    eps : float
        Relative stopping width, in (0, 1).
    printed_estimate : bool
        Use step 2's printed estimate ``(γ_u - γ_l)/2``.
    printed_update : bool
        Use step 5's printed update.
    max_iter : int
        Largest number of bisection steps.

    Returns
    -------
    dict
        ``"estimate"``, ``"bracket"`` (the final ``[γ_l, γ_u]``) and
        ``"iterations"``.

    Raises
    ------
    ValueError
        If the bracket or ``eps`` is out of range, or ``sys`` is discrete.
    RuntimeError
        If the bracket has not narrowed to ``eps`` after ``max_iter`` steps.
    """
    if not (0 < gamma_l < gamma_u and 0 < eps < 1):
        raise ValueError(f"bisection_section_5_1_2: need 0 < gamma_l < gamma_u and 0 < eps < 1; "
                         f"got {gamma_l!r}, {gamma_u!r}, {eps!r}")
    lo, hi = float(gamma_l), float(gamma_u)
    it = 0
    while (hi - lo) / lo > eps:
        if it >= max_iter:
            raise RuntimeError(f"bisection_section_5_1_2: no convergence in {max_iter} iterations")
        g = 0.5 * (lo + hi)
        crossing = has_imaginary_axis_eigenvalue(norm_hamiltonian(sys, g))
        if crossing:
            lo, hi = (lo, g) if printed_update else (g, hi)
        else:
            lo, hi = (g, hi) if printed_update else (lo, g)
        it += 1
    estimate = (hi - lo) / 2.0 if printed_estimate else (hi + lo) / 2.0
    return {"estimate": estimate, "bracket": [lo, hi], "iterations": it}
