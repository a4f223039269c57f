"""H∞ norm of LTI systems, with a stability guard and two independent methods.

python-control's ``norm(sys, 'inf')`` and ``linfnorm`` compute the *L∞* norm
(the peak of the frequency response), which is finite for an unstable system
without imaginary-axis poles.  The H∞ norm is only that peak for a stable
system, so :func:`hinf_norm` checks stability first and raises
:class:`UnstableSystemError` naming the offending poles.  :func:`peak_gain`
returns the L∞ peak without that check, for reporting what a printed (possibly
unstable) loop's frequency response shows.

Two methods are implemented so that one can check the other:

* ``"hamiltonian"`` - the Boyd-Balakrishnan / Bruinsma-Steinbuch two-step
  algorithm: a lower bound from frequency-response evaluations, improved until
  the Hamiltonian H(γ) at γ = (1 + 2 rtol)·lower bound has no imaginary-axis
  eigenvalue, which would certify γ as an upper bound in exact arithmetic.
  In floating point, crossings closer together than the eigenvalue accuracy
  (repeated or nearly repeated poles) can escape the test, so the result is
  polished by a local search and, in :mod:`qcar.science.verify`, always checked
  against the grid method (agreement 1e-6 relative is what is guaranteed;
  on random systems the two agree to ~1e-7 in the worst cases seen).
* ``"grid"`` - a dense frequency grid seeded at every pole's frequency, each
  local maximum refined by repeated sampling and shrinking (:func:`_zoom`).
  It uses nothing but frequency-response evaluations.

Discrete-time systems are mapped to continuous time by the bilinear transform
``s = (z - 1)/(z + 1)``, which maps the unit circle onto the imaginary axis and
so preserves the norm; the peak frequency is mapped back.

Examples
--------
>>> import control as ct
>>> from qcar.science.norms import hinf_norm
>>> r = hinf_norm(ct.tf([100], [1, 2, 100]))       # ζ = 0.1, ω_n = 10
>>> round(r.value, 6), round(r.peak_frequency_rad_s, 4)
(5.025189, 9.8995)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control as ct
import numpy as np
import scipy.linalg

from qcar.science import plant

__all__ = [
    "hinf_norm", "peak_gain", "NormResult", "UnstableSystemError", "certify_below",
    "frequency_response", "poles", "is_stable", "check_stable",
]


class UnstableSystemError(ValueError):
    """The H∞ norm is infinite: the system has poles outside the stability region.

    Also raised when an L∞ peak is asked of a system with poles on the stability
    boundary (imaginary axis, unit circle), where the response is unbounded.

    Parameters
    ----------
    message : str
        The error message (names the system and lists the poles).
    poles : numpy.ndarray
        The offending poles.

    Attributes
    ----------
    poles : numpy.ndarray
        The offending poles, as passed.
    """

    def __init__(self, message: str, poles: np.ndarray):
        super().__init__(message)
        self.poles = poles


@dataclass(frozen=True)
class NormResult:
    """An H∞ (or L∞) norm with the frequency at which it is attained.

    Attributes
    ----------
    value : float
        The norm (largest singular value of the frequency response).
    peak_frequency_rad_s : float
        Frequency of the peak [rad/s]; ``math.inf`` when the supremum is
        approached as ω → ∞ (continuous) and π/dt at Nyquist (discrete).
    method : str
        ``"hamiltonian"`` or ``"grid"``.
    rtol : float
        Relative accuracy the method guarantees (hamiltonian) or aims for (grid).
    note : str
        Empty, or what the method had to do to keep its accuracy (the
        Hamiltonian method says so when its eigenvalues were unreliable and a
        sweep supplemented them).
    """

    value: float
    peak_frequency_rad_s: float
    method: str
    rtol: float
    note: str = ""

    def __float__(self) -> float:
        return self.value


# --------------------------------------------------------------------------
# helpers


def _matrices(sys, what: str = "system") -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    ss = ct.ss(sys)
    plant.check_finite(ss, what)   # before any eigenvalue or rank test, which would misreport a NaN or ∞
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (ss.A, ss.B, ss.C, ss.D))
    if A.size == 0:
        A = np.zeros((0, 0))
        B = np.zeros((0, D.shape[1]))
        C = np.zeros((D.shape[0], 0))
    dt = 0.0 if ss.dt in (None, 0) else (1.0 if ss.dt is True else float(ss.dt))
    return A, B, C, D, dt


def poles(sys) -> np.ndarray:
    """Eigenvalues of the state matrix.

    Parameters
    ----------
    sys : control.LTI
        Any python-control LTI system (``StateSpace`` or ``TransferFunction``),
        continuous or discrete time (``dt=True`` counts as a sample time of 1 s).

    Returns
    -------
    numpy.ndarray
        Complex eigenvalues of A of a state-space realisation (``control.ss``
        of ``sys``), in LAPACK's order; empty for a static gain.  In rad/s for a
        continuous system, dimensionless z-plane values for a discrete one.

    Examples
    --------
    >>> import control as ct
    >>> import numpy as np
    >>> np.sort(poles(ct.tf([1], [1, 3, 2])).real)
    array([-2., -1.])
    """
    A = _matrices(sys)[0]
    return np.linalg.eigvals(A) if A.size else np.zeros(0, dtype=complex)


def is_stable(sys, *, margin: float = 0.0) -> bool:
    """True if every pole satisfies Re λ < -margin (continuous) or |λ| < 1 - margin (discrete).

    Parameters
    ----------
    sys : control.LTI
        Any python-control LTI system (``StateSpace`` or ``TransferFunction``),
        continuous or discrete time (``dt=True`` counts as a sample time of 1 s).
    margin : float
        Stability margin: a decay rate [1/s] for a continuous system, a
        distance inside the unit circle [-] for a discrete one.  0 tests plain
        asymptotic stability.

    Returns
    -------
    bool
        Whether all poles lie strictly inside the region; True for a static
        gain.

    Examples
    --------
    >>> import control as ct
    >>> G = ct.tf([1], [1, 3, 2])                    # poles -1, -2
    >>> is_stable(G), is_stable(G, margin=1.5)
    (True, False)
    """
    p = poles(sys)
    dt = _matrices(sys)[4]
    if p.size == 0:
        return True
    return bool(np.all(np.abs(p) < 1.0 - margin)) if dt else bool(np.all(p.real < -margin))


def check_stable(sys, what: str = "system") -> None:
    """Raise :class:`UnstableSystemError` listing the poles that are not stable.

    Parameters
    ----------
    sys : control.LTI
        Any python-control LTI system (``StateSpace`` or ``TransferFunction``),
        continuous or discrete time (``dt=True`` counts as a sample time of 1 s).
    what : str
        Name of the system in the message.

    Raises
    ------
    UnstableSystemError
        If a pole has Re λ ≥ 0 (continuous) or |λ| ≥ 1 (discrete); the message
        and the ``poles`` attribute list those poles.

    Examples
    --------
    >>> import control as ct
    >>> check_stable(ct.tf([1], [1, 1]))             # stable: returns None
    >>> check_stable(ct.tf([1], [1, -1]), "G")
    Traceback (most recent call last):
        ...
    qcar.science.norms.UnstableSystemError: G is not stable, so its H∞ norm is infinite: 1 pole(s) with Re(s) >= 0: 1+0j
    """
    if is_stable(sys):
        return
    p = poles(sys)
    dt = _matrices(sys)[4]
    bad = p[np.abs(p) >= 1.0] if dt else p[p.real >= 0]
    listed = ", ".join(f"{z.real:.6g}{z.imag:+.6g}j" for z in bad)
    region = "|z| >= 1" if dt else "Re(s) >= 0"
    raise UnstableSystemError(
        f"{what} is not stable, so its H∞ norm is infinite: {bad.size} pole(s) with {region}: {listed}",
        bad,
    )


def _balance(A: np.ndarray, B: np.ndarray, C: np.ndarray):
    """Diagonal similarity that balances A; leaves the transfer function unchanged."""
    if A.size == 0:
        return A, B, C
    _, (scale, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
    Ti = 1.0 / scale
    return (Ti[:, None] * A) * scale[None, :], Ti[:, None] * B, C * scale[None, :]


def _to_continuous(A, B, C, D):
    """Inverse bilinear map of a stable discrete system (no eigenvalue at -1)."""
    n = A.shape[0]
    if n == 0:
        return A, B, C, D
    Ai = np.linalg.inv(A + np.eye(n))
    r2 = math.sqrt(2.0)
    return Ai @ (A - np.eye(n)), r2 * Ai @ B, r2 * C @ Ai, D - C @ Ai @ B


REFINE_STEPS = 2     # steps of mixed-precision iterative refinement in _sigma


def _sigma(A, B, C, D, w: np.ndarray) -> np.ndarray:
    """Largest singular value of C (jωI - A)^{-1} B + D at each ω (continuous).

    The solve is refined in extended precision (residual ``B - (jωI - A) X``
    and the product ``C X + D`` in ``np.longdouble``, corrections solved in
    double): near-optimal H∞ loops have realizations with cond(jωI - A) up to
    1e19, where a plain double solve made both norm methods overshoot by
    ~3e-6 (relative); refined values agree with a pure extended-precision
    elimination to ~3e-9 there (tests/test_norms_accuracy.py).
    """
    w = np.atleast_1d(np.asarray(w, dtype=float))
    n = A.shape[0]
    out = np.empty(w.size)
    if D.size == 0:
        return np.zeros(w.size)
    fin = np.isfinite(w)
    if np.any(~fin):
        out[~fin] = np.linalg.norm(D, 2)
    wf = w[fin]
    if wf.size == 0:
        return out
    if n == 0:
        out[fin] = np.linalg.norm(D, 2)
        return out
    M = 1j * wf[:, None, None] * np.eye(n)[None] - A[None]
    Bc = np.broadcast_to(B.astype(complex), (wf.size,) + B.shape)
    X = np.linalg.solve(M, Bc)
    Ml = (1j * wf.astype(np.longdouble))[:, None, None] * np.eye(n, dtype=np.longdouble)[None] - A.astype(np.longdouble)[None]
    Xl = X.astype(np.clongdouble)
    Bl = B.astype(np.longdouble)[None]
    for _ in range(REFINE_STEPS):
        R = Bl - Ml @ Xl
        Xl = Xl + np.linalg.solve(M, R.astype(complex)).astype(np.clongdouble)
    G = (C.astype(np.longdouble)[None] @ Xl + D.astype(np.longdouble)[None]).astype(complex)
    out[fin] = np.linalg.norm(G, 2, axis=(1, 2))
    return out


def frequency_response(sys, w) -> np.ndarray:
    """Complex frequency response, shape ``(len(w), noutputs, ninputs)``.

    ``w`` in rad/s; for a discrete system evaluated at ``z = exp(j ω dt)``.
    The realisation is balanced (a diagonal similarity) before the solves; no
    stability is required.

    Parameters
    ----------
    sys : control.LTI
        Any python-control LTI system (``StateSpace`` or ``TransferFunction``),
        continuous or discrete time (``dt=True`` counts as a sample time of 1 s).
    w : array_like
        Frequencies [rad/s] (a scalar is one frequency).

    Returns
    -------
    numpy.ndarray
        Complex ``G(jω)`` (or ``G(e^{jω dt})``), one ``noutputs × ninputs``
        matrix per frequency.

    Raises
    ------
    numpy.linalg.LinAlgError
        If a frequency is exactly at a pole.

    Examples
    --------
    >>> import control as ct
    >>> frequency_response(ct.tf([1], [1, 1]), [0.0, 1.0])[:, 0, 0]
    array([1. +0.j , 0.5-0.5j])
    """
    A, B, C, D, dt = _matrices(sys)
    w = np.atleast_1d(np.asarray(w, dtype=float))
    n = A.shape[0]
    s = np.exp(1j * w * dt) if dt else 1j * w
    if n == 0:
        return np.broadcast_to(D.astype(complex), (w.size,) + D.shape).copy()
    A, B, C = _balance(A, B, C)
    M = s[:, None, None] * np.eye(n)[None] - A[None]
    X = np.linalg.solve(M, np.broadcast_to(B.astype(complex), (w.size,) + B.shape))
    return C[None] @ X + D[None]


# --------------------------------------------------------------------------
# the two methods on a continuous-time realisation


def _imag_axis_poles(A: np.ndarray) -> bool:
    if A.size == 0:
        return False
    lam = np.linalg.eigvals(A)
    return bool(np.any(np.abs(lam.real) <= 1e-12 * np.maximum(1.0, np.abs(lam))))


def _seed_frequencies(A: np.ndarray) -> np.ndarray:
    lam = np.linalg.eigvals(A) if A.size else np.zeros(0)
    mags = np.abs(lam)
    return np.unique(np.concatenate([[0.0], mags[mags > 0], np.abs(lam.imag)[np.abs(lam.imag) > 0]]))


AXIS_TOL = 1e-5


SYMMETRY_TOL = 1e-6    # relative: a Hamiltonian spectrum less symmetric than this is not trusted


def _symmetry_defect(lam: np.ndarray) -> float:
    """How far the spectrum is from its mirror image -λ̄ (relative): 0 for an exact Hamiltonian."""
    if lam.size == 0:
        return 0.0
    d = np.abs(lam[:, None] + np.conj(lam)[None, :]).min(axis=1)
    return float(np.max(d / np.maximum(1.0, np.abs(lam))))


def _hamiltonian(A, B, C, D, rtol: float, max_iter: int = 200) -> tuple[float, float, str]:
    """Two-step Hamiltonian iteration, guarded: returns (norm, peak frequency, note).

    The spectrum of a Hamiltonian matrix is symmetric about the imaginary axis.
    On badly conditioned realizations (near-optimal H∞ loops reach
    cond(jωI - A) ≈ 1e19) the computed spectrum is not, its imaginary-axis
    crossings cannot be trusted, and the iteration stops early below the
    norm.  When the symmetry defect exceeds :data:`SYMMETRY_TOL` the result is
    supplemented by a dense sweep of refined evaluations (:func:`_grid`) and
    the note says so.
    """
    val, w, defect = _hamiltonian_core(A, B, C, D, rtol, max_iter)
    if defect > SYMMETRY_TOL:
        v2, w2 = _grid(A, B, C, D, rtol)
        why = ("iteration did not converge within max_iter steps" if math.isinf(defect) else
               f"Hamiltonian spectrum not symmetric to {defect:.1e} (ill-conditioned realization)")
        note = (f"{why}: "
                f"supplemented by a dense sweep ({'raised the value by ' + format((v2 - val) / val, '.1e') if v2 > val else 'no change'})")
        if v2 > val:
            val, w = v2, w2
        return val, w, note
    return val, w, ""


def _hamiltonian_core(A, B, C, D, rtol: float, max_iter: int = 200) -> tuple[float, float, float]:
    defect = 0.0
    n = A.shape[0]
    m, p = B.shape[1], C.shape[0]
    cand = np.concatenate([_seed_frequencies(A), [np.inf]])
    sig = _sigma(A, B, C, D, cand)
    k = int(np.argmax(sig))
    lb, w_peak = float(sig[k]), float(cand[k])
    if n == 0 or lb == 0.0:
        return lb, w_peak, defect
    for _ in range(max_iter):
        g = (1.0 + 2.0 * rtol) * lb
        R = D.T @ D - g * g * np.eye(m)
        S = D @ D.T - g * g * np.eye(p)
        Ri = np.linalg.inv(R)
        Si = np.linalg.inv(S)
        H = np.block([
            [A - B @ Ri @ D.T @ C, -g * B @ Ri @ B.T],
            [g * C.T @ Si @ C, -A.T + C.T @ D @ Ri @ B.T],
        ])
        lam = np.linalg.eigvals(H)
        defect = max(defect, _symmetry_defect(lam))
        # Repeated plant poles make H's eigenvalues ill-conditioned (errors ~ sqrt(eps)),
        # so the test is generous: a false candidate only costs an evaluation below.
        on_axis = np.abs(lam.real) <= AXIS_TOL * np.maximum(1.0, np.abs(lam))
        wi = np.sort(np.unique(np.round(np.abs(lam[on_axis].imag), 14)))
        if wi.size == 0:
            # Near-optimal H∞ loops are flat: their crossing eigenvalues are so
            # ill-conditioned that they may sit visibly off the axis (seen:
            # a peak 3.6e-4 above the returned bound).  Every eigenvalue near
            # the axis is a candidate frequency; evaluating there can only raise
            # the lower bound, and the iteration resumes if it does.
            val, wk = _near_axis_candidates(A, B, C, D, lam, rtol)
            if val > lb * (1.0 + 0.5 * rtol):
                lb, w_peak = val, wk
                continue
            # Polish: crossings closer than the eigenvalue accuracy can hide a
            # sliver of peak above lb; a local search around the peak finds it.
            if math.isfinite(w_peak):
                val, wk = _polish(A, B, C, D, w_peak, rtol)
                if val > lb:
                    return val, wk, defect
            return lb, w_peak, defect
        if wi.size == 1:
            mids = wi
        else:
            mids = np.concatenate([(wi[:-1] + wi[1:]) / 2.0, wi])
        s = _sigma(A, B, C, D, mids)
        k = int(np.argmax(s))
        if s[k] <= lb * (1.0 + 1e-15):
            # No progress at the midpoints: polish around each crossing, which
            # settles near-axis eigenvalues that are artefacts of round-off.
            polished = [_polish(A, B, C, D, x, rtol) for x in wi]
            val, wk = max(polished)
            if val <= lb * (1.0 + rtol):
                return lb, w_peak, defect
            lb, w_peak = val, wk
            continue
        lb, w_peak = float(s[k]), float(mids[k])
    # No convergence (each step raised the bound by a sliver): report it through the defect, so
    # that the caller supplements the bound with a sweep and says so.
    return lb, w_peak, math.inf


NEAR_AXIS = 0.05          # |Re λ| <= NEAR_AXIS |λ|: a Hamiltonian eigenvalue worth evaluating at
MAX_CANDIDATES = 8


def _near_axis_candidates(A, B, C, D, lam: np.ndarray, rtol: float) -> tuple[float, float]:
    """Largest σ_max at (and, for the best few, zoomed around) the frequencies of near-axis eigenvalues."""
    near = lam[np.abs(lam.real) <= NEAR_AXIS * np.maximum(np.abs(lam), 1e-300)]
    w = np.unique(np.abs(near.imag))
    if w.size == 0:
        return -1.0, 0.0
    pos = w[w > 0]
    if pos.size >= 2:
        # a flat loop crosses the level along a band: sample the whole band too
        w = np.unique(np.concatenate([w, np.geomspace(pos.min(), pos.max(), 400)]))
    v = _sigma(A, B, C, D, w)
    order = np.argsort(-v)[:MAX_CANDIDATES]
    best_val, best_w = float(v[order[0]]), float(w[order[0]])
    for i in order:
        # bracket: the neighbouring samples, or the eigenvalue's own uncertainty (|Re λ|), at least ±0.1 %
        half = max(abs(float(near[np.argmin(np.abs(np.abs(near.imag) - w[i]))].real)), 1e-3 * w[i], 1e-12)
        a = min(max(w[i] - 2 * half, 0.0), w[max(i - 1, 0)])
        b = max(w[i] + 2 * half, w[min(i + 1, w.size - 1)])
        val, wk = _zoom(A, B, C, D, a, b, rtol)
        if val > best_val:
            best_val, best_w = val, wk
    return best_val, best_w


def certify_below(sys, gamma: float, *, axis_tol: float = 1e-6, what: str = "system") -> bool:
    """True if ‖sys‖∞ < gamma is certified.

    Certified means: stable, σ_max(D) < γ, the Hamiltonian at γ has no
    eigenvalue within ``axis_tol`` (relative) of the imaginary axis, and no
    frequency-response evaluation reaches γ.

    The evaluations (at the frequencies of the Hamiltonian's near-axis
    eigenvalues, zoomed, at the poles' frequencies and on a logarithmic grid)
    are lower bounds of the norm; they guard the eigenvalue test where it is
    fooled by ill-conditioning (flat near-optimal loops).  Discrete systems
    are tested on their bilinear image, which has the same norm.

    Parameters
    ----------
    sys : control.LTI
        Any python-control LTI system (``StateSpace`` or ``TransferFunction``),
        continuous or discrete time (``dt=True`` counts as a sample time of 1 s).
    gamma : float
        The level to certify, finite and > 0 (units of the outputs per unit
        of the inputs).
    axis_tol : float
        An eigenvalue λ of the Hamiltonian with |Re λ| ≤ axis_tol · max(1, |λ|)
        counts as on the imaginary axis (and refuses the certificate).
    what : str
        Name of the system (kept for a uniform signature with
        :func:`hinf_norm`; the result is a bool, so no message uses it).

    Returns
    -------
    bool
        True only if every test passes; False for an unstable system and for
        any level at or below the norm.  False can also mean "not certified"
        for a level a hair above the norm.

    Raises
    ------
    ValueError
        If ``gamma`` is not a finite number > 0.

    Examples
    --------
    >>> import control as ct
    >>> certify_below(ct.tf([1], [1, 1]), 1.01), certify_below(ct.tf([1], [1, 1]), 0.99)
    (True, False)
    """
    if not (isinstance(gamma, (int, float, np.floating)) and gamma > 0 and math.isfinite(gamma)):
        raise ValueError(f"gamma: expected a finite number > 0, got {gamma!r}")
    A, B, C, D, dt = _matrices(sys)
    if not is_stable(sys):
        return False
    if dt and A.size:
        A, B, C, D = _to_continuous(A, B, C, D)      # norm-preserving (see the module docstring)
    m, p = B.shape[1], C.shape[0]
    if D.size and np.linalg.norm(D, 2) >= gamma:
        return False
    if A.size == 0:
        return True
    A, B, C = _balance(A, B, C)
    g = float(gamma)
    Ri = np.linalg.inv(D.T @ D - g * g * np.eye(m))
    Si = np.linalg.inv(D @ D.T - g * g * np.eye(p))
    H = np.block([[A - B @ Ri @ D.T @ C, -g * B @ Ri @ B.T],
                  [g * C.T @ Si @ C, -A.T + C.T @ D @ Ri @ B.T]])
    lam = np.linalg.eigvals(H)
    if np.any(np.abs(lam.real) <= axis_tol * np.maximum(1.0, np.abs(lam))):
        return False
    # Soundness: an eigenvalue test alone passed a level 2.5e-4 below the true
    # norm of a flat near-optimal loop.  A level is certified only if σ_max is
    # also below it at every frequency a lower bound can be found at: the
    # near-axis eigenvalues of H (zoomed), the poles' frequencies and a grid.
    w = np.concatenate([_seed_frequencies(A), np.geomspace(1e-4, 1e4, 400) * max(_pole_scale(A), 1e-12)])
    lower = max(float(np.max(_sigma(A, B, C, D, w))), _near_axis_candidates(A, B, C, D, lam, 1e-8)[0])
    return lower < g


def _pole_scale(A: np.ndarray) -> float:
    """Geometric mean of the smallest and largest nonzero pole magnitude (1 if none)."""
    lam = np.abs(np.linalg.eigvals(A)) if A.size else np.zeros(0)
    lam = lam[lam > 0]
    return float(math.sqrt(lam.min() * lam.max())) if lam.size else 1.0


def _zoom(A, B, C, D, a: float, b: float, rtol: float, n: int = 41) -> tuple[float, float]:
    """Maximise σ_max on [a, b] by repeated sampling and shrinking around the best sample.

    Unlike a unimodal line search this keeps working where two singular values
    cross inside the bracket (σ_max then has a kink and may have two maxima).
    """
    best_val, best_w = -1.0, a
    for _ in range(200):
        x = np.linspace(a, b, n)
        v = _sigma(A, B, C, D, x)
        k = int(np.argmax(v))
        if v[k] > best_val:
            best_val, best_w = float(v[k]), float(x[k])
        a, b = x[max(k - 1, 0)], x[min(k + 1, n - 1)]
        if b - a <= rtol * 1e-2 * max(abs(best_w), 1e-12):
            break
    return best_val, best_w


def _polish(A, B, C, D, w0: float, rtol: float) -> tuple[float, float]:
    """:func:`_zoom` on ±0.1 % around ``w0`` (the offset keeps the bracket open at ω = 0)."""
    return _zoom(A, B, C, D, w0 * (1 - 1e-3), w0 * (1 + 1e-3) + 1e-12, rtol)


MAX_REFINED_MAXIMA = 25


def _grid(A, B, C, D, rtol: float, n_grid: int = 4000) -> tuple[float, float]:
    lam = np.linalg.eigvals(A) if A.size else np.zeros(0, dtype=complex)
    mags = np.abs(lam[np.abs(lam) > 0])
    lo = (mags.min() if mags.size else 1.0) * 1e-4
    hi = (mags.max() if mags.size else 1.0) * 1e4
    grid = [np.geomspace(lo, hi, n_grid), [0.0]]
    # Lightly damped poles have peaks of width ~|Re λ|; sample across each one.
    for z in lam:
        if abs(z.imag) > 0:
            grid.append(np.abs(z.imag) + abs(z.real) * np.linspace(-4, 4, 33))
    w = np.unique(np.concatenate(grid))
    w = w[w >= 0]
    s = _sigma(A, B, C, D, w)
    best_val, best_w = float(s.max()), float(w[int(np.argmax(s))])
    # Refine every local maximum within a factor 2 of the best one.
    idx = [i for i in range(len(w)) if s[i] >= best_val / 2
           and (i == 0 or s[i] >= s[i - 1]) and (i == len(w) - 1 or s[i] >= s[i + 1])]
    # A flat response (a static loop) makes every sample a local maximum: refine the
    # highest few only, or the grid method takes thousands of zooms.
    idx = sorted(idx, key=lambda i: -s[i])[:MAX_REFINED_MAXIMA]
    for i in idx:
        # Three samples either side: near-duplicate samples must not shrink the bracket.
        val, wk = _zoom(A, B, C, D, w[max(i - 3, 0)], w[min(i + 3, len(w) - 1)], rtol)
        if val > best_val:
            best_val, best_w = val, wk
    d_inf = float(np.linalg.norm(D, 2)) if D.size else 0.0
    if d_inf > best_val:
        best_val, best_w = d_inf, math.inf
    return best_val, best_w


def _compute(sys, method: str, rtol: float, *, require_stable: bool, what: str) -> NormResult:
    if method not in ("hamiltonian", "grid"):
        raise ValueError(f"method: expected 'hamiltonian' or 'grid', got {method!r}")
    if not (0 < rtol < 1e-2):
        raise ValueError(f"rtol: expected a relative tolerance in (0, 1e-2), got {rtol!r}")
    A, B, C, D, dt = _matrices(sys, what)
    if require_stable:
        check_stable(sys, what)
    if dt:
        if A.size and np.any(np.abs(np.linalg.eigvals(A) + 1.0) < 1e-12):
            raise UnstableSystemError(f"{what} has a pole at z = -1 (on the unit circle)", np.array([-1.0]))
        if A.size and np.any(np.abs(np.abs(np.linalg.eigvals(A)) - 1.0) < 1e-12):
            raise UnstableSystemError(f"{what} has poles on the unit circle: its L∞ norm is infinite",
                                      np.linalg.eigvals(A))
        A, B, C, D = _to_continuous(A, B, C, D)
    elif _imag_axis_poles(A):
        raise UnstableSystemError(f"{what} has poles on the imaginary axis: its L∞ norm is infinite",
                                  np.linalg.eigvals(A))
    A, B, C = _balance(A, B, C)
    if method == "hamiltonian":
        value, w, note = _hamiltonian(A, B, C, D, rtol)
    else:
        (value, w), note = _grid(A, B, C, D, rtol), ""
    if dt:
        w = 2.0 * math.atan(w) / dt if math.isfinite(w) else math.pi / dt
    return NormResult(value=value, peak_frequency_rad_s=w, method=method, rtol=rtol, note=note)


def hinf_norm(sys, *, method: str = "hamiltonian", rtol: float = 1e-10, what: str = "system") -> NormResult:
    """H∞ norm of a stable LTI system and the frequency of its peak.

    The H∞ norm ‖G‖∞ = sup_ω σ_max(G(jω)) (continuous) or sup over the unit
    circle (discrete) is the worst-case RMS gain of a stable system.  It is
    computed only after stability is checked: an unstable system has an infinite
    H∞ norm even where its frequency response has a finite peak (for that peak
    use :func:`peak_gain`).

    Parameters
    ----------
    sys : control.LTI
        Any python-control LTI system (``StateSpace`` or ``TransferFunction``),
        continuous or discrete time (``dt=True`` counts as a sample time of 1 s).
    method : {"hamiltonian", "grid"}
        Algorithm (see the module docstring): ``"hamiltonian"``, the two-step
        Hamiltonian iteration with a local polish, or ``"grid"``, a pole-seeded
        frequency grid with every local maximum refined.  Independent of each
        other; :mod:`qcar.science.verify` requires them to agree to 1e-6.
    rtol : float
        Relative accuracy, in (0, 1e-2).  The Hamiltonian method stops when the
        Hamiltonian at (1 + 2 rtol) times its lower bound has no imaginary-axis
        eigenvalue; the grid method shrinks its brackets to rtol/100 of the
        peak frequency.
    what : str
        Name of the system in error messages (e.g. ``"Appendix A closed loop"``).

    Returns
    -------
    NormResult
        ``value`` is σ_max of the frequency response at ``peak_frequency_rad_s``
        (an attained value, so a lower bound of the supremum up to round-off;
        ‖D‖₂ with ``peak_frequency_rad_s = inf`` when the supremum is approached
        as ω → ∞), in the units of the outputs per unit of the inputs.  For a
        discrete system the peak frequency is mapped back from the bilinear
        image, in rad/s, ``π/dt`` at Nyquist.  ``note`` is empty unless the
        Hamiltonian eigenvalues were unreliable and a dense sweep supplemented
        them (it then says by how much the value rose).

    Raises
    ------
    UnstableSystemError
        If a pole is outside the open left half-plane (unit disc); the message
        lists the poles.
    ValueError
        If ``method`` is not one of the two, or ``rtol`` is outside (0, 1e-2).

    See Also
    --------
    peak_gain : the same peak without the stability check.
    certify_below : a yes/no certificate that the norm is below a level.
    qcar.science.verify.checked_norm : both methods, refused unless they agree.

    Notes
    -----
    Discrete systems are mapped to continuous time by the bilinear transform
    ``s = (z - 1)/(z + 1)``, which maps the unit circle onto the imaginary axis
    and so preserves the norm.  Frequency responses are evaluated with
    mixed-precision iterative refinement, which keeps near-optimal closed loops
    (cond(jωI - A) up to 1e19) accurate to ~1e-9.

    Examples
    --------
    A lightly damped second-order system (ζ = 0.1, ω_n = 10 rad/s) peaks at
    1/(2ζ sqrt(1 - ζ²)) at ω_n sqrt(1 - 2ζ²):

    >>> import control as ct, math
    >>> G = ct.tf([100], [1, 2, 100])
    >>> r = hinf_norm(G)
    >>> round(r.value, 6), round(r.peak_frequency_rad_s, 4)
    (5.025189, 9.8995)
    >>> bool(abs(r.value - 1 / (0.2 * math.sqrt(0.99))) < 1e-9)
    True

    The grid method agrees, and so does the Tustin discretisation (whose peak
    frequency is warped):

    >>> abs(hinf_norm(G, method="grid").value - r.value) < 1e-9 * r.value
    True
    >>> abs(hinf_norm(ct.c2d(G, 0.01, method="tustin")).value - r.value) < 1e-9 * r.value
    True

    An unstable system is refused:

    >>> hinf_norm(ct.tf([1], [1, -1]), what="G")
    Traceback (most recent call last):
        ...
    qcar.science.norms.UnstableSystemError: G is not stable, so its H∞ norm is infinite: 1 pole(s) with Re(s) >= 0: 1+0j
    """
    return _compute(sys, method, rtol, require_stable=True, what=what)


def peak_gain(sys, *, method: str = "hamiltonian", rtol: float = 1e-10, what: str = "system") -> NormResult:
    """L∞ norm (peak of σ_max over frequency) without requiring stability.

    Equals :func:`hinf_norm` for stable systems.  For an unstable system it is
    what a frequency-response plot shows, not a bound on any signal.

    Parameters
    ----------
    sys : control.LTI
        Any python-control LTI system (``StateSpace`` or ``TransferFunction``),
        continuous or discrete time (``dt=True`` counts as a sample time of 1 s).
    method : {"hamiltonian", "grid"}
        Algorithm (see the module docstring): ``"hamiltonian"``, the two-step
        Hamiltonian iteration with a local polish, or ``"grid"``, a pole-seeded
        frequency grid with every local maximum refined.  Independent of each
        other; :mod:`qcar.science.verify` requires them to agree to 1e-6.
    rtol : float
        Relative accuracy, in (0, 1e-2).  The Hamiltonian method stops when the
        Hamiltonian at (1 + 2 rtol) times its lower bound has no imaginary-axis
        eigenvalue; the grid method shrinks its brackets to rtol/100 of the
        peak frequency.
    what : str
        Name of the system in error messages (e.g. ``"Appendix A closed loop"``).

    Returns
    -------
    NormResult
        ``value`` is σ_max of the frequency response at ``peak_frequency_rad_s``
        (an attained value, so a lower bound of the supremum up to round-off;
        ‖D‖₂ with ``peak_frequency_rad_s = inf`` when the supremum is approached
        as ω → ∞), in the units of the outputs per unit of the inputs.  For a
        discrete system the peak frequency is mapped back from the bilinear
        image, in rad/s, ``π/dt`` at Nyquist.  ``note`` is empty unless the
        Hamiltonian eigenvalues were unreliable and a dense sweep supplemented
        them (it then says by how much the value rose).

    Raises
    ------
    UnstableSystemError
        If a pole lies on the imaginary axis (continuous) or the unit circle
        (discrete), where the response is unbounded and the L∞ norm infinite.
    ValueError
        If ``method`` is not one of the two, or ``rtol`` is outside (0, 1e-2).

    Examples
    --------
    >>> import control as ct
    >>> peak_gain(ct.tf([1], [1, -1])).value          # |1/(jω - 1)| peaks at ω = 0
    1.0
    """
    return _compute(sys, method, rtol, require_stable=False, what=what)
