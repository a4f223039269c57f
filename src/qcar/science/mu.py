"""The structured singular value μ of a complex matrix: an upper bound by D/G scaling, a lower bound by search.

For a block structure **Δ** (real scalars, possibly repeated, and full complex
blocks), ``μ_Δ(M) = 1 / min{σ̄(Δ) : Δ ∈ **Δ**, det(I − MΔ) = 0}`` (0 if no
such Δ exists).  Computing μ exactly is NP-hard for real blocks, so this
module brackets it:

* **Upper bound** (Fan, Tits & Doyle 1991, in the LMI form of Young 1993):
  μ ≤ β whenever block-diagonal ``D ≻ 0`` and ``G = Gᴴ`` commuting with **Δ**
  (G zero on complex blocks) satisfy
  ``Mᴴ D M + j(G M − Mᴴ G) − β² D ⪯ 0``.  β is bisected with cvxpy (Clarabel);
  the returned bound is then *recomputed from the certificate* (D, G) as the
  largest generalised eigenvalue of that pencil, so it does not rest on the
  solver's tolerances.
* **Lower bound**: μ(M) = max over Q of ρ_R(QM) (Young, Newlin & Doyle 1995),
  with Q in **Δ**, real scalars in [−1, 1] and complex blocks unitary, and
  ρ_R the largest magnitude of a real eigenvalue.  Every Q tried is a valid
  lower bound, and the one returned is checked: ``det(I − M Q/λ) = 0``.

A gap between the bounds is a property of the problem and is reported, not
hidden.  For a single full complex block μ = σ̄(M); for one repeated complex
scalar μ = ρ(M); for one repeated real scalar μ = max |real eigenvalue|.
These cases, SLICOT's published AB13MD example and slycot's AB13MD are the
tests' independent references.

Examples
--------
>>> import numpy as np
>>> from qcar.science import mu
>>> M = np.array([[1.0, 2.0], [0.0, 1.0]])
>>> s = mu.Structure.of(("real", 1), ("real", 1))
>>> b = mu.bounds(M, s)
>>> round(b.lower, 6), b.lower <= b.upper + 1e-9
(1.0, True)
"""

from __future__ import annotations

import itertools
import warnings
from dataclasses import dataclass, field
from typing import Iterable, Sequence

import numpy as np
import scipy.linalg

__all__ = ["REAL", "COMPLEX", "Block", "Structure", "UpperBound", "LowerBound", "Bounds",
           "upper_bound", "lower_bound", "bounds", "real_spectral_radius"]

REAL = "real"
COMPLEX = "complex"


@dataclass(frozen=True)
class Block:
    """One uncertainty block.

    Parameters
    ----------
    kind : {"real", "complex"}
        ``"real"``: a real scalar times the identity (``size`` repeats);
        ``"complex"``: a full complex ``size × size`` block.
    size : int
        Rows (= columns) of the block.

    Raises
    ------
    ValueError
        If ``kind`` is not one of the two or ``size`` is not a positive integer.
    """

    kind: str
    size: int = 1

    def __post_init__(self) -> None:
        if self.kind not in (REAL, COMPLEX):
            raise ValueError(f"Block.kind must be {REAL!r} or {COMPLEX!r}, got {self.kind!r}")
        if not isinstance(self.size, (int, np.integer)) or isinstance(self.size, bool) or self.size < 1:
            raise ValueError(f"Block.size must be a positive integer, got {self.size!r}")


@dataclass(frozen=True)
class Structure:
    """A block-diagonal uncertainty structure, blocks in order along the diagonal.

    Parameters
    ----------
    blocks : tuple of Block
        The blocks.
    """

    blocks: tuple[Block, ...]

    @classmethod
    def of(cls, *blocks: tuple[str, int] | Block) -> "Structure":
        """Build from ``(kind, size)`` pairs or :class:`Block` s.

        Parameters
        ----------
        *blocks : tuple of (str, int) or Block
            The blocks in order.

        Returns
        -------
        Structure
            The structure.

        Raises
        ------
        ValueError
            If there is no block.
        """
        if not blocks:
            raise ValueError("Structure needs at least one block")
        return cls(tuple(b if isinstance(b, Block) else Block(*b) for b in blocks))

    @property
    def n(self) -> int:
        """Rows of a Δ of this structure (the sum of the block sizes)."""
        return sum(b.size for b in self.blocks)

    def slices(self) -> list[slice]:
        """Each block's rows/columns in Δ.

        Returns
        -------
        list of slice
            One slice per block, in order.
        """
        out, i = [], 0
        for b in self.blocks:
            out.append(slice(i, i + b.size))
            i += b.size
        return out

    def check(self, M: np.ndarray) -> np.ndarray:
        """M as a complex square matrix matching the structure.

        Parameters
        ----------
        M : array_like
            The matrix.

        Returns
        -------
        numpy.ndarray
            M, complex, shape (n, n).

        Raises
        ------
        ValueError
            If M is not square of the structure's size or holds a NaN or ∞.
        """
        M = np.asarray(M, dtype=complex)
        if M.ndim != 2 or M.shape != (self.n, self.n):
            raise ValueError(f"M must be {self.n}×{self.n} for this structure, got shape {M.shape}")
        if not np.all(np.isfinite(M)):
            i, j = np.argwhere(~np.isfinite(M))[0]
            raise ValueError(f"M[{i}, {j}] is not finite ({M[i, j]})")
        return M

    def assemble(self, parts: Sequence[np.ndarray | complex | float]) -> np.ndarray:
        """The block-diagonal Δ from one value per block.

        Parameters
        ----------
        parts : sequence
            A scalar for a real block, a ``size × size`` matrix for a complex one.

        Returns
        -------
        numpy.ndarray
            Δ, complex (n, n).
        """
        Q = np.zeros((self.n, self.n), dtype=complex)
        for b, sl, p in zip(self.blocks, self.slices(), parts):
            Q[sl, sl] = p * np.eye(b.size) if b.kind == REAL else np.asarray(p).reshape(b.size, b.size)
        return Q


@dataclass(frozen=True)
class UpperBound:
    """An upper bound on μ with its certificate.

    Parameters
    ----------
    value : float
        β with μ ≤ β, recomputed from (D, G) as sqrt of the largest eigenvalue of the pencil.
    D : numpy.ndarray
        The scaling, Hermitian positive definite, block structure commuting with Δ.
    G : numpy.ndarray
        The real-block scaling, Hermitian, zero on complex blocks.
    iterations : int
        Bisection steps taken.
    """

    value: float
    D: np.ndarray
    G: np.ndarray
    iterations: int


@dataclass(frozen=True)
class LowerBound:
    """A lower bound on μ with the perturbation that attains it.

    Parameters
    ----------
    value : float
        r with μ ≥ r: a real eigenvalue of magnitude r of ``Q M``.
    Q : numpy.ndarray
        The structured Q (real scalars in [−1, 1], complex blocks unitary).
    residual : float
        ``|det(I − M Δ)|`` at ``Δ = Q / λ`` scaled by the product of singular values (0 ideally).
    """

    value: float
    Q: np.ndarray
    residual: float

    @property
    def delta(self) -> np.ndarray:
        """The destabilising perturbation Δ = Q / λ (σ̄(Δ) = 1/value), zero if value is 0."""
        return self.Q / self.value if self.value > 0 else np.zeros_like(self.Q)


@dataclass(frozen=True)
class Bounds:
    """Lower and upper bounds on μ.

    Parameters
    ----------
    lower : float
        A value μ is at least.
    upper : float
        A value μ is at most.
    lower_detail : LowerBound
        Its perturbation.
    upper_detail : UpperBound
        Its certificate.
    """

    lower: float
    upper: float
    lower_detail: LowerBound = field(repr=False)
    upper_detail: UpperBound = field(repr=False)

    @property
    def gap(self) -> float:
        """``upper / lower − 1`` (∞ if the lower bound is 0)."""
        return self.upper / self.lower - 1.0 if self.lower > 0 else float("inf")


def _pencil_bound(M: np.ndarray, D: np.ndarray, G: np.ndarray) -> float:
    """The smallest β with Mᴴ D M + j(GM − MᴴG) ⪯ β² D, from the generalized eigenvalues."""
    H = M.conj().T @ D @ M + 1j * (G @ M - M.conj().T @ G)
    H = 0.5 * (H + H.conj().T)
    lam = scipy.linalg.eigh(H, 0.5 * (D + D.conj().T), eigvals_only=True)
    return float(np.sqrt(max(lam[-1], 0.0)))


def upper_bound(M: np.ndarray, structure: Structure, *, method: str = "lmi", rtol: float = 1e-7,
                max_iter: int = 80) -> UpperBound:
    """The D/G-scaling upper bound on μ, by bisection over β with an LMI feasibility problem.

    Parameters
    ----------
    M : array_like
        Complex (n, n) matrix.
    structure : Structure
        The uncertainty structure.
    method : {"lmi", "slicot"}
        ``"lmi"``: cvxpy + Clarabel, any structure.  ``"slicot"``: SLICOT's
        AB13MD through slycot (the same bound by a different algorithm, about
        a thousand times faster; real blocks must not be repeated).  Either
        way the value returned is recomputed from the certificate.
    rtol : float
        Relative width of the final bisection bracket.
    max_iter : int
        Most bisection steps.

    Returns
    -------
    UpperBound
        The bound, recomputed from the certificate (D, G), and the certificate.

    Raises
    ------
    ValueError
        If M does not match the structure (see :meth:`Structure.check`).
    ValueError
        If ``method`` is unknown, or is ``"slicot"`` with a repeated real block.
    RuntimeError
        If the solver fails on every β, including σ̄(M) where (I, 0) is feasible.

    Notes
    -----
    The LMI is homogeneous in (D, G), so D ⪰ I fixes the scale.  Each
    feasibility problem is a cvxpy problem with β² as a parameter, compiled once.
    """
    M = structure.check(M)
    if method == "slicot":
        return _upper_slicot(M, structure)
    if method != "lmi":
        raise ValueError(f"upper_bound: method must be 'lmi' or 'slicot', got {method!r}")
    import cvxpy as cp

    n = structure.n
    smax = float(np.linalg.norm(M, 2))
    best = UpperBound(smax, np.eye(n, dtype=complex), np.zeros((n, n), dtype=complex), 0)
    if smax == 0.0:
        return best
    Ms = M / smax  # the LMI is scale-invariant; this keeps the solver's numbers near 1
    D, G = 0, 0
    for b, sl in zip(structure.blocks, structure.slices()):
        E = np.zeros((b.size, n))  # places a block on Δ's diagonal: E.T @ X @ E
        E[:, sl] = np.eye(b.size)
        if b.kind == REAL:
            D = D + E.T @ cp.Variable((b.size, b.size), hermitian=True) @ E
            G = G + E.T @ cp.Variable((b.size, b.size), hermitian=True) @ E
        else:
            D = D + cp.Variable(nonneg=True) * (E.T @ E)
    beta2 = cp.Parameter(nonneg=True)
    Mh = Ms.conj().T
    L = Mh @ D @ Ms - beta2 * D + (1j * (G @ Ms - Mh @ G) if not isinstance(G, int) else 0)
    L = 0.5 * (L + L.H)
    prob = cp.Problem(cp.Minimize(0), [L << 0, D >> np.eye(n)])

    def feasible(b2: float) -> tuple[np.ndarray, np.ndarray] | None:
        beta2.value = b2
        try:
            with warnings.catch_warnings():
                # "inaccurate" answers are accepted only after the pencil re-check below
                warnings.simplefilter("ignore", UserWarning)
                prob.solve(solver=cp.CLARABEL)
        except cp.error.SolverError:
            return None
        if prob.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
            return None
        Gv = np.zeros((n, n)) if isinstance(G, int) else G.value
        return np.asarray(D.value, dtype=complex), np.asarray(Gv, dtype=complex)

    lo, hi = 0.0, 1.0
    cert = (np.eye(n, dtype=complex), np.zeros((n, n), dtype=complex))
    it = 0
    while it < max_iter and hi - lo > rtol * hi:
        it += 1
        mid = 0.5 * (lo + hi)
        got = feasible(mid * mid)
        if got is None:
            lo = mid
            continue
        b = _pencil_bound(Ms, *got)
        if b <= hi:
            hi, cert = max(b, lo), got
        else:  # the solver's "feasible" did not hold up; treat it as infeasible
            lo = mid
    value = _pencil_bound(Ms, *cert) * smax
    if value > smax * (1 + 1e-12):
        raise RuntimeError("upper_bound: the certificate is worse than σ̄(M); the solver failed")
    return UpperBound(min(value, smax), cert[0], cert[1] * smax, it)


def _upper_slicot(M: np.ndarray, structure: Structure) -> UpperBound:
    import slycot

    if any(b.kind == REAL and b.size > 1 for b in structure.blocks):
        raise ValueError("upper_bound: method 'slicot' (AB13MD) takes real blocks of size 1 only")
    nblock = np.array([b.size for b in structure.blocks], dtype=int)
    itype = np.array([1 if b.kind == REAL else 2 for b in structure.blocks], dtype=int)
    smax = float(np.linalg.norm(M, 2))
    if smax == 0.0:
        return UpperBound(0.0, np.eye(structure.n, dtype=complex), np.zeros((structure.n,) * 2, dtype=complex), 0)
    try:
        _, d, g, _ = slycot.ab13md(M / smax, nblock, itype)
    except slycot.exceptions.SlycotError:
        # AB13MD's internal eigenvalue or SVD step can fail on some matrices (seen at ω = 0 with
        # some BLAS kernels): the LMI bound is the second method, and certificate-checked as well
        return upper_bound(M, structure, method="lmi")
    D = np.diag(np.asarray(d, dtype=float) ** 2).astype(complex)
    G = np.diag(np.asarray(g, dtype=float)).astype(complex)
    value = min(_pencil_bound(M / smax, D, G), 1.0) * smax
    return UpperBound(value, D, G * smax, 0)


def real_spectral_radius(A: np.ndarray, *, tol: float = 1e-9) -> tuple[float, complex]:
    """The largest magnitude of a real eigenvalue of A.

    Parameters
    ----------
    A : array_like
        Square matrix.
    tol : float
        An eigenvalue counts as real when ``|Im λ| ≤ tol · max(1, |λ|)``.

    Returns
    -------
    tuple of (float, complex)
        ``(ρ_R, λ)``; ``(0.0, 0)`` if A has no real eigenvalue.
    """
    lam = np.linalg.eigvals(np.asarray(A, dtype=complex))
    real = lam[np.abs(lam.imag) <= tol * np.maximum(1.0, np.abs(lam))]
    if real.size == 0:
        return 0.0, 0j
    k = int(np.argmax(np.abs(real)))
    return float(abs(real[k])), complex(real[k].real)


def _complex_power(M: np.ndarray, sizes: Sequence[int], rng: np.random.Generator, starts: int,
                   iters: int = 150) -> tuple[float, np.ndarray]:
    """Packard–Doyle power iteration for full complex blocks: (ρ(QM), Q) of the best start.

    Any Q whose blocks have σ̄ ≤ 1 gives the valid bound ρ(QM), whether the
    iteration converged or not; the iteration only steers towards a good Q.
    """
    n = M.shape[0]
    sl, i = [], 0
    for m in sizes:
        sl.append(slice(i, i + m))
        i += m
    U, _, Vh = np.linalg.svd(M)
    best, bestQ = 0.0, np.eye(n, dtype=complex)
    for k in range(starts):
        b = Vh[0].conj() if k == 0 else rng.normal(size=n) + 1j * rng.normal(size=n)
        w = U[:, 0].copy() if k == 0 else rng.normal(size=n) + 1j * rng.normal(size=n)
        for _ in range(iters):
            a = M @ b
            a /= np.linalg.norm(a) or 1.0
            z = np.zeros(n, dtype=complex)
            for s_ in sl:
                na = np.linalg.norm(a[s_])
                z[s_] = (np.linalg.norm(w[s_]) / na) * a[s_] if na > 0 else 0.0
            w = M.conj().T @ z
            w /= np.linalg.norm(w) or 1.0
            b_new = np.zeros(n, dtype=complex)
            for s_ in sl:
                nw = np.linalg.norm(w[s_])
                b_new[s_] = (np.linalg.norm(a[s_]) / nw) * w[s_] if nw > 0 else 0.0
            if np.linalg.norm(b_new - b) < 1e-11 * max(np.linalg.norm(b), 1.0):
                b = b_new
                break
            b = b_new
        Q = np.zeros((n, n), dtype=complex)
        for s_ in sl:
            na, nw = np.linalg.norm(a[s_]), np.linalg.norm(w[s_])
            Q[s_, s_] = np.outer(w[s_], a[s_].conj()) / (na * nw) if na > 0 and nw > 0 else np.eye(s_.stop - s_.start)
        r = float(np.max(np.abs(np.linalg.eigvals(Q @ M))))
        if r > best:
            best, bestQ = r, Q
    return best, bestQ


def _lower_real(M: np.ndarray, structure: Structure, rng: np.random.Generator, random_draws: int,
                refine: bool) -> tuple[float, np.ndarray]:
    """Only real blocks: the largest ρ_R(QM) over vertices, random points and a local polish."""
    from scipy.optimize import minimize

    k = len(structure.blocks)
    pts = [np.array(v) for v in itertools.product((-1.0, 1.0), repeat=k)] if k <= 12 else []
    pts += [rng.uniform(-1.0, 1.0, size=k) for _ in range(random_draws)]

    def val(x: np.ndarray) -> float:
        return real_spectral_radius(structure.assemble(list(np.clip(x, -1.0, 1.0))) @ M)[0]

    best_x, best = pts[0], -1.0
    for x in pts:
        v = val(x)
        if v > best:
            best, best_x = v, x
    if refine:
        res = minimize(lambda x: -val(x), best_x, method="Nelder-Mead",
                       options={"xatol": 1e-12, "fatol": 1e-14, "maxiter": 4000})
        if -res.fun > best:
            best, best_x = -res.fun, np.clip(res.x, -1.0, 1.0)
    Q = structure.assemble(list(np.clip(best_x, -1.0, 1.0)))
    _, lam = real_spectral_radius(Q @ M)
    # A negative real eigenvalue is reached by flipping every scalar's sign, which stays in the box.
    return max(best, 0.0), Q * (-1.0 if lam.real < 0 else 1.0)


def _lower_mixed(M: np.ndarray, structure: Structure, rng: np.random.Generator, random_draws: int,
                 refine: bool, upper: float) -> tuple[float, np.ndarray]:
    """Real and complex blocks: fix the real scalars, bound the complex part of the LFT by power iteration.

    With Δ_r = diag(s)/r (s in [−1, 1]) fixed, det(I − MΔ) = det(I − M_rr Δ_r) ·
    det(I − F Δ_c), F the upper LFT of M over Δ_r, so a complex Δ_c with
    σ̄ ≤ 1/r zeroing the second factor exists when ρ(Q_c F) ≥ r for some Q_c.
    The largest r for which the search finds one is the bound.
    """
    from scipy.optimize import minimize

    sl = structure.slices()
    ri = np.concatenate([np.arange(sl[i].start, sl[i].stop) for i, b in enumerate(structure.blocks) if b.kind == REAL])
    ci = np.concatenate([np.arange(sl[i].start, sl[i].stop) for i, b in enumerate(structure.blocks) if b.kind == COMPLEX])
    real_blocks = [b for b in structure.blocks if b.kind == REAL]
    csizes = [b.size for b in structure.blocks if b.kind == COMPLEX]
    Mrr, Mrc, Mcr, Mcc = M[np.ix_(ri, ri)], M[np.ix_(ri, ci)], M[np.ix_(ci, ri)], M[np.ix_(ci, ci)]

    def excess(s: np.ndarray, r: float, starts: int = 2) -> tuple[float, np.ndarray | None]:
        d = np.concatenate([np.full(b.size, x / r) for b, x in zip(real_blocks, np.clip(s, -1, 1))])
        K = np.eye(len(ri)) - Mrr * d[None, :]
        try:
            F = Mcc + Mcr @ (d[:, None] * np.linalg.solve(K, Mrc))
        except np.linalg.LinAlgError:
            return 0.0, None
        beta, Qc = _complex_power(F, csizes, rng, starts)
        return beta - r, Qc

    k = len(real_blocks)
    pts = [np.array(v) for v in itertools.product((-1.0, 1.0), repeat=k)] if k <= 8 else []
    pts += [rng.uniform(-1, 1, size=k) for _ in range(max(random_draws // 50, 8))]

    def found(r: float) -> tuple[np.ndarray, np.ndarray] | None:
        scored = sorted(((excess(x, r, starts=1)[0], i) for i, x in enumerate(pts)), reverse=True)
        x = pts[scored[0][1]]
        if scored[0][0] < 0 and refine and polish[0]:
            res = minimize(lambda y: -excess(y, r, starts=1)[0], x, method="Nelder-Mead",
                           options={"xatol": 1e-9, "fatol": 1e-12, "maxiter": 200})
            x = np.clip(res.x, -1, 1)
        e, Qc = excess(x, r, starts=3)
        return (x, Qc) if e >= 0 and Qc is not None else None

    polish = [False]  # the coarse scan uses the sample points only; the bisection polishes
    best = (0.0, None)
    levels = upper * np.linspace(1.0, 0.02, 50)
    for r in levels:
        got = found(r)
        if got is not None:
            lo, hi, cert = r, min(r + upper * 0.02, upper), got
            polish[0] = True
            for _ in range(20):
                mid = 0.5 * (lo + hi)
                g = found(mid)
                if g is not None:
                    lo, cert = mid, g
                else:
                    hi = mid
            best = (lo, cert)
            break
    if best[1] is None:
        return 0.0, structure.assemble([1.0 if b.kind == REAL else np.eye(b.size) for b in structure.blocks])
    r, (s, Qc) = best
    # The perturbation itself, Δ = diag(s/r, Δ_c), with Δ_c = Q_c/λ from the reduced matrix.
    d = np.concatenate([np.full(b.size, x / r) for b, x in zip(real_blocks, s)])
    F = Mcc + Mcr @ (d[:, None] * np.linalg.solve(np.eye(len(ri)) - Mrr * d[None, :], Mrc))
    lam = np.linalg.eigvals(Qc @ F)
    lam = lam[np.argmax(np.abs(lam))]
    Delta = np.zeros_like(M)
    Delta[np.ix_(ri, ri)] = np.diag(d)
    Delta[np.ix_(ci, ci)] = Qc / lam
    size = float(np.linalg.norm(Delta, 2))
    return 1.0 / size, Delta * (1.0 / size)


def lower_bound(M: np.ndarray, structure: Structure, *, random_draws: int = 400,
                seed: int = 0, refine: bool = True, upper: float | None = None) -> LowerBound:
    """A lower bound on μ, with the structured perturbation that attains it.

    Parameters
    ----------
    M : array_like
        Complex (n, n) matrix.
    structure : Structure
        The uncertainty structure.
    random_draws : int
        Random points tried besides the vertices of the real scalars (and, for
        complex blocks, random starts of the power iteration).
    seed : int
        Seed of the random draws (the result is deterministic for a seed).
    refine : bool
        Polish the real scalars with a derivative-free local search.
    upper : float, optional
        An upper bound, where a mixed-structure search starts (σ̄(M) if not given).

    Returns
    -------
    LowerBound
        ``value`` and a Q with ``Δ = Q/value`` of σ̄ = 1/value making
        ``det(I − MΔ)`` zero; ``residual`` is that determinant's smallest
        singular value relative to the largest (checked independently).

    Raises
    ------
    ValueError
        If M does not match the structure.
    """
    M = structure.check(M)
    rng = np.random.default_rng(seed)
    kinds = {b.kind for b in structure.blocks}
    if kinds == {COMPLEX}:
        r, Q = _complex_power(M, [b.size for b in structure.blocks], rng, max(4, random_draws // 50))
        lam = np.linalg.eigvals(Q @ M)
        lam = lam[np.argmax(np.abs(lam))]
        Q = Q * (abs(lam) / lam) if lam != 0 else Q  # rotate so that the eigenvalue is real and positive
    elif kinds == {REAL}:
        r, Q = _lower_real(M, structure, rng, random_draws, refine)
    else:
        r, Q = _lower_mixed(M, structure, rng, random_draws, refine,
                            upper if upper is not None else float(np.linalg.norm(M, 2)))
    if r <= 0:
        return LowerBound(0.0, Q, 0.0)
    sv = np.linalg.svd(np.eye(structure.n) - M @ (Q / r), compute_uv=False)
    residual = float(sv[-1] / max(sv[0], 1.0))
    if residual > 1e-6:  # the claimed perturbation does not make I − MΔ singular: keep only what is proven
        return LowerBound(0.0, Q, residual)
    return LowerBound(r, Q, residual)


def bounds(M: np.ndarray, structure: Structure, *, method: str = "lmi", **lower_options: object) -> Bounds:
    """Both bounds on μ.

    Parameters
    ----------
    M : array_like
        Complex (n, n) matrix.
    structure : Structure
        The uncertainty structure.
    method : {"lmi", "slicot"}
        The upper bound's method (see :func:`upper_bound`).
    **lower_options : object
        Passed to :func:`lower_bound` (``random_draws``, ``seed``, ``refine``).

    Returns
    -------
    Bounds
        ``lower ≤ μ ≤ upper``.

    Raises
    ------
    RuntimeError
        If the lower bound exceeds the upper one by more than rounding (a defect, never expected).
    """
    up = upper_bound(M, structure, method=method)
    low = lower_bound(M, structure, upper=up.value, **lower_options)
    if low.value > up.value * (1 + 1e-6) + 1e-12:
        raise RuntimeError(f"μ bounds cross: lower {low.value!r} > upper {up.value!r}")
    return Bounds(low.value, up.value, low, up)
