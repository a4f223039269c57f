"""Robust stability and worst-case performance of a loop with real parametric uncertainty.

Given a :class:`~qcar.science.uncertain.ParametricUncertainty` and a controller,

* :func:`stability` brackets the peak over frequency of μ(M(jω)), M the
  closed loop from the uncertainty channels w to z, and so the **robust
  stability margin** k_m = 1/sup μ: every normalised perturbation with
  ‖δ‖∞ < k_m keeps the loop stable, and some δ with ‖δ‖∞ equal to the upper
  end destabilises it.

  - Upper bound on μ: the D/G-scaling bound at every grid frequency (SLICOT
    AB13MD, each certificate re-checked by its generalised eigenvalues), the
    peak refined between grid points, and the LMI bound (cvxpy) at the peak
    as a second method.
  - Lower bound: a search in parameter space for the smallest box
    ``‖δ‖∞ ≤ s`` holding a δ at which the closed loop, rebuilt from
    :func:`qcar.science.models.physical_model` of the perturbed parameters (not
    from the LFT), has a pole in the closed right half-plane; 1/s is a lower
    bound on sup μ.  The matrix lower bound at the peak frequency is taken too.

* :func:`worst_case_hinf` searches the uncertainty box for the largest H∞
  norm of the road-to-performance loop (a lower bound on the worst case,
  attained by the parameters it returns).

The frequency grid is a stated limitation: between grid points only the
refined peak is searched, and a purely real μ can jump.

Examples
--------
>>> from qcar.science import models, robust, uncertain
>>> import control as ct
>>> u = uncertain.ParametricUncertainty(models.QuarterCarParams.tuned(), {"k_s": 0.5, "c": 0.5})
>>> r = robust.stability(u, ct.ss([], [], [], [[0.0]]), n_frequencies=60)

The passive car loses stability only when k_s or c reaches 0, at δ = −1/0.5, so sup μ = 0.5:

>>> r.nominally_stable, round(r.mu_lower, 4), round(r.mu_upper, 4), r.robustly_stable
(True, 0.5, 0.5, True)
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Sequence

import control as ct
import numpy as np
from scipy.optimize import minimize, minimize_scalar

from qcar.science import models, mu, norms, plant, uncertain

__all__ = ["StabilityResult", "WorstCase", "perturbed_loop", "spectral_abscissa", "stability", "worst_case_hinf"]


@dataclass(frozen=True)
class StabilityResult:
    """Bounds on sup_ω μ and the robust stability margin.

    Parameters
    ----------
    names : list of str
        The uncertain parameters, in δ's order.
    nominally_stable : bool
        The loop at δ = 0 is stable (μ analysis says nothing otherwise).
    mu_upper : float
        Upper bound on sup μ over the grid and the refined peak.
    mu_upper_lmi : float
        The LMI bound at the same frequency (a second method; equal within solver accuracy).
    peak_frequency_rad_s : float
        Where the upper bound peaks [rad/s].
    mu_lower : float
        Lower bound on sup μ: 1/s of the smallest destabilising box found, or the
        matrix lower bound at the peak, whichever is larger; 0 if none was found.
    worst_delta : list of float or None
        The destabilising normalised perturbation found (‖δ‖∞ = 1/mu_lower), or None.
    worst_parameters : dict or None
        The parameters at ``worst_delta`` [kg, N/m, N s/m] (possibly non-physical: μ allows any real δ).
    worst_abscissa_1_s : float or None
        Largest real part of the closed-loop poles there [1/s] (≥ 0: unstable; ∞: ill-posed), rebuilt
        from the physical model (or, for non-physical parameters, the open-loop LFT).
    search_limit : float
        The largest ‖δ‖∞ searched.
    frequencies_rad_s : numpy.ndarray
        The grid.
    mu_upper_grid : numpy.ndarray
        The upper bound at each grid frequency.
    """

    names: list[str]
    nominally_stable: bool
    mu_upper: float
    mu_upper_lmi: float
    peak_frequency_rad_s: float
    mu_lower: float
    worst_delta: list[float] | None
    worst_parameters: dict[str, float] | None
    worst_abscissa_1_s: float | None
    search_limit: float
    frequencies_rad_s: np.ndarray = field(repr=False)
    mu_upper_grid: np.ndarray = field(repr=False)

    @property
    def margin_lower(self) -> float:
        """k_m ≥ this: 1/mu_upper (∞ when μ is 0)."""
        return 1.0 / self.mu_upper if self.mu_upper > 0 else float("inf")

    @property
    def margin_upper(self) -> float:
        """k_m ≤ this: 1/mu_lower (∞ when no destabilising δ was found)."""
        return 1.0 / self.mu_lower if self.mu_lower > 0 else float("inf")

    @property
    def robustly_stable(self) -> bool | None:
        """True if k_m > 1 is proven, False if a destabilising δ in the unit box was found, else None."""
        if not self.nominally_stable:
            return False
        if self.margin_lower > 1.0:
            return True
        if self.margin_upper <= 1.0:
            return False
        return None


@dataclass(frozen=True)
class WorstCase:
    """The largest H∞ norm found over the uncertainty box.

    Parameters
    ----------
    value : float
        The norm at ``delta`` (a lower bound on the worst case over the box).
    nominal : float
        The norm at δ = 0.
    delta : list of float
        The normalised perturbation attaining it.
    parameters : dict
        The physical parameters there.
    peak_frequency_rad_s : float
        Where that norm peaks [rad/s].
    unstable : bool
        Some δ in the box destabilises the loop (then ``value`` is ∞).
    """

    value: float
    nominal: float
    delta: list[float]
    parameters: dict[str, float]
    peak_frequency_rad_s: float
    unstable: bool


def perturbed_loop(u: uncertain.ParametricUncertainty, K: ct.StateSpace, delta: Sequence[float], *,
                   measurement: str = models.DEFLECTION,
                   performance: Sequence[str] = (models.ACCELERATION,)) -> ct.StateSpace:
    """The closed loop road → performance at a perturbation, built from the physical model (not the LFT).

    Parameters
    ----------
    u : ParametricUncertainty
        Nominal parameters and radii.
    K : control.StateSpace
        Controller ``measurement → force`` (``u = K y``).
    delta : sequence of float
        δ in ``u.names`` order.
    measurement : str
        The controller's input.
    performance : sequence of str
        Outputs of the loop.

    Returns
    -------
    control.StateSpace
        The closed loop.
    """
    p = u.perturbed(list(delta))
    outs = list(dict.fromkeys(list(performance) + [measurement]))
    Pm = models.physical_model(p, outputs=outs)
    P = plant.generalized_plant(Pm, performance=list(performance), measurement=[measurement])
    return plant.close_loop(P, K)


def spectral_abscissa(sys: ct.StateSpace) -> float:
    """Largest real part of the system's poles [1/s] (−∞ for a static system).

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system.

    Returns
    -------
    float
        ``max Re λ(A)``.
    """
    A = np.asarray(sys.A, dtype=float)
    return float(np.max(np.linalg.eigvals(A).real)) if A.size else float("-inf")


ILL_POSED = 1e6  # [1/s] stands for "I − D11 Δ singular" in the search: a destabilising perturbation


def _rebuilt_abscissa(u: uncertain.ParametricUncertainty, K: ct.StateSpace, d: np.ndarray, measurement: str) -> float:
    """The loop's spectral abscissa at δ, rebuilt without the closed-loop LFT (∞ if ill-posed)."""
    try:
        return spectral_abscissa(perturbed_loop(u, K, d, measurement=measurement))
    except ValueError:  # non-physical parameters: close the open-loop LFT with Δ, then the controller
        try:
            P = uncertain.close_upper(uncertain.lft_model(u, outputs=[models.ACCELERATION, measurement]
                                                          if measurement != models.ACCELERATION
                                                          else [models.ACCELERATION]), d, len(d))
        except ValueError:
            return float("inf")
        G = plant.generalized_plant(P, performance=[models.ACCELERATION], measurement=[measurement])
        return spectral_abscissa(plant.close_loop(G, K))


def _responses(N: ct.StateSpace, w: np.ndarray) -> np.ndarray:
    """Frequency responses, complex (len(w), outputs, inputs), with ω = 0 solved directly."""
    A, B, C, D = (np.asarray(m, dtype=float) for m in (N.A, N.B, N.C, N.D))
    out = np.empty((w.size, D.shape[0], D.shape[1]), dtype=complex)
    for i, wi in enumerate(w):
        out[i] = D + C @ np.linalg.solve(1j * wi * np.eye(A.shape[0]) - A, B) if A.size else D
    return out


def _upper_at(N: ct.StateSpace, nw: int, structure: mu.Structure, w: float) -> float:
    M = _responses(N, np.array([w]))[0][:nw, :nw]
    return mu.upper_bound(M, structure, method="slicot").value


def _crossing_frequency(N: ct.StateSpace, nw: int, d: np.ndarray) -> float | None:
    """|Im| of the rightmost pole of the loop closed with Δ = diag(d) [rad/s] (None if ill-posed)."""
    A, B, C, D = (np.asarray(m, dtype=float) for m in (N.A, N.B, N.C, N.D))
    Dl = np.diag(d)
    K = np.eye(nw) - D[:nw, :nw] @ Dl
    if np.linalg.cond(K) > 1e12:
        return None
    lam = np.linalg.eigvals(A + B[:, :nw] @ Dl @ np.linalg.solve(K, C[:nw]))
    return float(abs(lam[np.argmax(lam.real)].imag))


def _box_abscissa(N: ct.StateSpace, nw: int, s: float, rng: np.random.Generator,
                  starts: int = 6) -> tuple[float, np.ndarray]:
    """max over ‖δ‖∞ ≤ s of the closed loop's spectral abscissa (vertices, then a local search)."""
    A, B, C, D = (np.asarray(m, dtype=float) for m in (N.A, N.B, N.C, N.D))
    B1, C1, D11 = B[:, :nw], C[:nw], D[:nw, :nw]

    def absc(d: np.ndarray) -> float:
        if not np.all(np.isfinite(d)):
            return -ILL_POSED
        Dl = np.diag(np.clip(d, -s, s))
        K = np.eye(nw) - D11 @ Dl
        if np.linalg.cond(K) > 1e12:
            return ILL_POSED  # finite, so that the local search's gradients stay defined
        return float(np.max(np.linalg.eigvals(A + B1 @ Dl @ np.linalg.solve(K, C1)).real))

    pts = [s * np.array(v) for v in itertools.product((-1.0, 1.0), repeat=nw)] if nw <= 10 else []
    pts += [rng.uniform(-s, s, size=nw) for _ in range(8)]
    scored = sorted(((absc(x), i) for i, x in enumerate(pts)), reverse=True)
    best_val, best_x = scored[0][0], pts[scored[0][1]]
    for _, i in scored[:starts]:
        res = minimize(lambda x: -absc(x), pts[i], method="L-BFGS-B", bounds=[(-s, s)] * nw)
        if -res.fun > best_val:
            best_val, best_x = -res.fun, np.clip(res.x, -s, s)
    return best_val, best_x


def stability(u: uncertain.ParametricUncertainty, K: ct.StateSpace, *, measurement: str = models.DEFLECTION,
              w_min: float = 1e-2, w_max: float = 1e4, n_frequencies: int = 300, seed: int = 0,
              search_limit: float = 10.0, lmi_points: int = 40, search_starts: int = 6) -> StabilityResult:
    """Bracket sup_ω μ of the loop's uncertainty channels, and find a destabilising perturbation.

    Parameters
    ----------
    u : ParametricUncertainty
        Nominal parameters and radii.
    K : control.StateSpace
        Controller ``measurement → force`` (positive feedback).
    measurement : str
        The controller's input.
    w_min, w_max : float
        Frequency range of the logarithmic grid [rad/s]; ω = 0 is added to it.
    n_frequencies : int
        Logarithmically spaced grid points.
    seed : int
        Seed of the parameter search's random starts.
    search_limit : float
        Largest ‖δ‖∞ the destabilisation search tries (beyond it, ``mu_lower`` can only be
        the matrix lower bound).
    lmi_points : int
        Most grid frequencies at which the LMI bound is computed too (always at the current
        maximum, until the maximum is an LMI value); the smaller of the two valid bounds is kept.
    search_starts : int
        Local searches (from the best vertices and random points) per box size of the
        destabilisation search; fewer is faster, and the δ found is confirmed either way.

    Returns
    -------
    StabilityResult
        The bounds, the margin and the worst perturbation found.

    Raises
    ------
    ValueError
        If there is no uncertain parameter, or the frequency range is not 0 < w_min < w_max.
    """
    if not u.names:
        raise ValueError("stability: no parameter is uncertain (radii is empty)")
    if not 0 < w_min < w_max:
        raise ValueError(f"stability: need 0 < w_min < w_max, got {w_min!r}, {w_max!r}")
    rng = np.random.default_rng(seed)
    nw = len(u.names)
    structure = u.structure()
    N = uncertain.uncertain_loop(u, K, measurement=measurement)
    nominal = spectral_abscissa(perturbed_loop(u, K, [0.0] * nw, measurement=measurement))
    # ω = 0 is on the grid on purpose: real μ can be discontinuous there (a real pole crossing the
    # origin, e.g. a stiffness reaching zero, is seen at ω = 0 and at no ω > 0).
    w = np.concatenate([[0.0], np.logspace(np.log10(w_min), np.log10(w_max), n_frequencies)])
    # A lightly damped closed-loop pole λ makes μ peak within about |Re λ| of Im λ: where that is
    # narrower than the logarithmic grid's spacing, the pole's frequency and half-widths join the grid.
    poles = np.linalg.eigvals(np.asarray(N.A, dtype=float)) if N.nstates else np.zeros(0)
    spacing = 10 ** ((np.log10(w_max) - np.log10(w_min)) / max(n_frequencies - 1, 1)) - 1.0
    near = [lam.imag + k * abs(lam.real) for lam in poles if lam.imag > 0 and 2 * abs(lam.real) < spacing * lam.imag
            for k in (-1.0, -0.5, 0.0, 0.5, 1.0)]
    w = np.unique(np.concatenate([w, [x for x in near if x > 0]]))
    # μ asks for any real δ, physical or not: the search box goes beyond the parameters' positivity
    # (a mass at δ = −1/r makes the loop ill-posed, which counts as destabilising, as it does for μ).
    limit = float(search_limit)
    if nominal >= 0:
        empty = np.full(w.size, np.nan)
        return StabilityResult(u.names, False, float("inf"), float("inf"), float("nan"), float("inf"),
                               None, None, nominal, limit, w, empty)
    H = _responses(N, w)
    grid = np.array([mu.upper_bound(H[i][:nw, :nw], structure, method="slicot").value for i in range(w.size)])
    # AB13MD's iteration can stop short of the LMI optimum; both are valid bounds, so the smaller is
    # kept.  The LMI is computed lazily at the current maximum until the maximum is an LMI value.
    checked = np.zeros(w.size, dtype=bool)
    for _ in range(lmi_points):
        i = int(np.argmax(grid))
        if checked[i] or grid[i] <= 0:
            break
        grid[i] = min(grid[i], mu.upper_bound(H[i][:nw, :nw], structure, method="lmi").value)
        checked[i] = True
    i = int(np.argmax(grid))
    lo, hi = w[max(i - 1, 1)], w[min(i + 1, w.size - 1)]
    peak_w, peak = w[i], grid[i]
    if i > 0 and hi > lo:
        res = minimize_scalar(lambda lw: -_upper_at(N, nw, structure, 10 ** lw),
                              bounds=(np.log10(lo), np.log10(hi)), method="bounded", options={"xatol": 1e-6})
        if -res.fun > peak:
            M_try = _responses(N, np.array([10 ** res.x]))[0][:nw, :nw]
            refined = min(-res.fun, mu.upper_bound(M_try, structure, method="lmi").value)
            if refined > peak:
                peak, peak_w = float(refined), float(10 ** res.x)
    # Parameter search: the smallest box holding a destabilising δ (bisection on the box size).
    worst = None
    top_val, top_x = _box_abscissa(N, nw, limit, rng, search_starts)
    if top_val >= 0:
        lo_s, hi_s, worst = 0.0, limit, top_x
        for _ in range(40):
            mid = 0.5 * (lo_s + hi_s)
            val, x = _box_abscissa(N, nw, mid, rng, search_starts)
            if val >= 0:
                hi_s, worst = mid, x
            else:
                lo_s = mid
            if hi_s - lo_s < 1e-6 * hi_s:
                break
    search_lower = 0.0
    worst_params = worst_abs = None
    if worst is not None:
        # Confirm independently of the bisection's LFT: on the physical model when the parameters are
        # physical, else on the upper LFT of the open-loop model closed with K.  Nudge outward until
        # the rebuilt loop is unstable (the bisection stops within its tolerance of the boundary).
        d = np.asarray(worst, dtype=float)
        for scale in (1.0, 1 + 1e-6, 1 + 1e-4, 1 + 1e-3):
            dd = np.clip(d * scale, -limit, limit)
            a = _rebuilt_abscissa(u, K, dd, measurement)
            if a >= 0:
                worst, worst_abs = dd, a
                search_lower = 1.0 / float(np.max(np.abs(dd)))
                worst_params = {n: float(getattr(u.nominal, n) * (1 + u.radii.get(n, 0.0) *
                                                                   (dd[u.names.index(n)] if n in u.names else 0.0)))
                                for n in uncertain.PARAMETERS}
                break
    if worst_abs is not None and np.isfinite(worst_abs) and search_lower > peak:
        # The grid missed the peak: the destabilising δ puts a pole on the imaginary axis at ω_c, where
        # μ(M(jω_c)) ≥ 1/‖δ‖∞, so the upper bound is taken there too (only then: at ω_c itself the D/G
        # bound of a real perturbation can be a little more conservative than at the grid's peak).
        w_c = _crossing_frequency(N, nw, np.asarray(worst, dtype=float))
        if w_c is not None:
            M_c = _responses(N, np.array([w_c]))[0][:nw, :nw]
            at_c = min(mu.upper_bound(M_c, structure, method="slicot").value,
                       mu.upper_bound(M_c, structure, method="lmi").value)
            if at_c > peak:
                peak, peak_w = float(at_c), float(w_c)
    M_peak = _responses(N, np.array([peak_w]))[0][:nw, :nw]
    lmi = mu.upper_bound(M_peak, structure, method="lmi").value if peak > 0 else 0.0
    matrix_lower = mu.lower_bound(M_peak, structure, seed=seed).value if peak > 0 else 0.0
    lower = max(search_lower, matrix_lower)
    return StabilityResult(u.names, True, float(peak), float(lmi), float(peak_w), float(lower),
                           None if worst_params is None else [float(x) for x in worst], worst_params,
                           worst_abs, float(limit), w, grid)


def worst_case_hinf(u: uncertain.ParametricUncertainty, K: ct.StateSpace, *, measurement: str = models.DEFLECTION,
                    performance: Sequence[str] = (models.ACCELERATION,), seed: int = 0,
                    starts: int = 4) -> WorstCase:
    """The largest road → performance H∞ norm found over the unit box of δ.

    Parameters
    ----------
    u : ParametricUncertainty
        Nominal parameters and radii.
    K : control.StateSpace
        Controller ``measurement → force``.
    measurement : str
        The controller's input.
    performance : sequence of str
        The loop's outputs.
    seed : int
        Seed of the random starts.
    starts : int
        Local searches started from the best vertices.

    Returns
    -------
    WorstCase
        The norm, where it is attained, and the nominal norm for comparison.

    Raises
    ------
    ValueError
        If the loop is unstable at δ = 0.
    """
    rng = np.random.default_rng(seed)
    nw = len(u.names)
    nominal_loop = perturbed_loop(u, K, [0.0] * nw, measurement=measurement, performance=performance)
    if spectral_abscissa(nominal_loop) >= 0:
        raise ValueError("worst_case_hinf: the nominal loop is unstable")
    nominal = norms.hinf_norm(nominal_loop, what="nominal loop").value

    def norm_at(d: np.ndarray) -> tuple[float, float]:
        loop = perturbed_loop(u, K, np.clip(d, -1, 1), measurement=measurement, performance=performance)
        if spectral_abscissa(loop) >= 0:
            return float("inf"), float("nan")
        r = norms.hinf_norm(loop, what="perturbed loop")
        return r.value, r.peak_frequency_rad_s

    pts = [np.array(v, dtype=float) for v in itertools.product((-1.0, 1.0), repeat=nw)] if nw <= 8 else []
    pts += [rng.uniform(-1, 1, size=nw) for _ in range(8)]
    scored = sorted(((norm_at(x)[0], i) for i, x in enumerate(pts)), reverse=True)
    best_val, best_x = scored[0][0], pts[scored[0][1]]
    if np.isfinite(best_val):
        for _, i in scored[:starts]:
            res = minimize(lambda x: -norm_at(x)[0], pts[i], method="Nelder-Mead",
                           options={"xatol": 1e-6, "fatol": 1e-9, "maxiter": 400})
            x = np.clip(res.x, -1, 1)
            v = norm_at(x)[0]
            if v > best_val:
                best_val, best_x = v, x
    val, wpk = norm_at(best_x)
    params = {n: float(getattr(u.perturbed(list(best_x)), n)) for n in uncertain.PARAMETERS}
    return WorstCase(float(val), float(nominal), [float(x) for x in best_x], params, float(wpk), not np.isfinite(val))
