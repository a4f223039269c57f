"""System identification: subspace N4SID, B/D/x0 by least squares, and the model-comparison figures of merit.

Subspace step (Van Overschee & De Moor, *Subspace Identification for Linear
Systems*, 1996, §4.3; Verhaegen, Automatica 30, 1994, PO-MOESP): block Hankel
matrices of past and future inputs and outputs with ``horizon`` block rows;
the LQ factorisation of [U_f; W_p; Y_f]; the block L32 (future outputs
explained by past data with the future inputs removed) has the column space
of the extended observability matrix, whose SVD gives Γ = U₁ S₁^½ of the
chosen order (the oblique projection of N4SID has the same column space but
needs the inverse of the nearly singular past-data block).  A and C follow
from Γ's shift invariance.  B, D and the initial state then solve
a linear least-squares problem in the output error (y is linear in them for
fixed A, C), which is more robust than reading them off the projection.

Pitfalls kept in mind: a K-tone sine sum excites 2K directions, so
``horizon · n_inputs`` must stay well below 2K (checked); data are decimated
before identification (1 kHz is far above the rig's dynamics).

Examples
--------
>>> import numpy as np, control as ct
>>> from qcar import ident
>>> rng = np.random.default_rng(0)
>>> G = ct.c2d(ct.ss(ct.tf([1.0], [1.0, 0.4, 4.0])), 0.05)
>>> u = rng.normal(size=(2000, 1))
>>> _, y = ct.forced_response(G, U=u[:, 0])[:2]
>>> m = ident.n4sid(u, np.atleast_2d(y).T, order=2, horizon=10, dt=0.05)
>>> bool(np.allclose(np.sort_complex(np.linalg.eigvals(m.A)), np.sort_complex(np.linalg.eigvals(G.A)), atol=1e-8))
True
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import control as ct
import numpy as np
from scipy import linalg, optimize, signal

# Above this eigenvector condition number the modal simulation could lose digits
# (a nearly defective A); the state recursion is used instead.
MODAL_COND_MAX = 1e6


class IdentificationError(ValueError):
    """Identification data or settings do not fit (the message names the field)."""


def _hankel(x: np.ndarray, start: int, rows: int, cols: int) -> np.ndarray:
    """Block Hankel matrix with ``rows`` block rows of x[start + i + j]."""
    m = x.shape[1]
    H = np.empty((rows * m, cols))
    for i in range(rows):
        H[i * m:(i + 1) * m] = x[start + i:start + i + cols].T
    return H


@dataclass
class IdentifiedModel:
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    x0: np.ndarray
    dt: float
    singular_values: np.ndarray
    info: dict[str, Any] = field(default_factory=dict)

    def ss(self, inputs: list[str] | None = None, outputs: list[str] | None = None) -> ct.StateSpace:
        kw = {}
        if inputs:
            kw["inputs"] = inputs
        if outputs:
            kw["outputs"] = outputs
        return ct.ss(self.A, self.B, self.C, self.D, self.dt, **kw)

    def continuous(self, inputs: list[str] | None = None, outputs: list[str] | None = None) -> ct.StateSpace:
        """The continuous model whose zero-order-hold discretisation this is (matrix logarithm)."""
        n = self.A.shape[0]
        Ac = np.real(linalg.logm(self.A)) / self.dt
        Bc = np.linalg.solve(self.A - np.eye(n), Ac @ self.B)
        kw = {}
        if inputs:
            kw["inputs"] = inputs
        if outputs:
            kw["outputs"] = outputs
        return ct.ss(Ac, Bc, self.C, self.D, **kw)


def n4sid(u: np.ndarray, y: np.ndarray, *, order: int, horizon: int, dt: float, feedthrough: bool = True,
          n_tones: int | None = None) -> IdentifiedModel:
    """Identify a discrete state-space model of ``order`` from samples u (N×m), y (N×l).

    ``n_tones``, if the input is a sum of sines, checks the excitation pitfall.
    """
    u = np.atleast_2d(np.asarray(u, dtype=float))
    y = np.atleast_2d(np.asarray(y, dtype=float))
    if u.shape[0] != y.shape[0]:
        raise IdentificationError(f"u has {u.shape[0]} samples and y {y.shape[0]}")
    N, m = u.shape
    ell = y.shape[1]
    i = int(horizon)
    if i * ell <= order:
        raise IdentificationError(f"horizon {i} × {ell} outputs must exceed the order {order}")
    if n_tones is not None and i * m >= 2 * n_tones:
        raise IdentificationError(f"horizon {i} × {m} inputs must stay below 2 × {n_tones} tones (the excitation)")
    j = N - 2 * i + 1
    if j < 10 * i * (m + ell):
        raise IdentificationError(f"{N} samples are too few for horizon {i}")
    # Unit-variance signals: unweighted N4SID otherwise sees only the largest channel
    # (road in mm against force in tens of N); undone on B, C, D below.
    su, sy = u.std(axis=0), y.std(axis=0)
    if np.any(su == 0) or np.any(sy == 0):
        raise IdentificationError("a constant input or output channel carries no information")
    u_raw, y_raw = u, y
    u, y = u / su, y / sy
    Up, Uf = _hankel(u, 0, i, j), _hankel(u, i, i, j)
    Yp, Yf = _hankel(y, 0, i, j), _hankel(y, i, i, j)
    Wp = np.vstack([Up, Yp])
    # LQ factorisation of [U_f; W_p; Y_f] (QR of the transpose).  The part of Y_f that W_p
    # explains once U_f is removed, L32, spans the extended observability matrix; taking its
    # SVD directly (the PO-MOESP form of the projection) avoids inverting the nearly singular
    # block of lagged smooth inputs that the oblique projection would need.
    H = np.vstack([Uf, Wp, Yf]) / np.sqrt(j)
    Rq = np.linalg.qr(H.T, mode="r")
    L = Rq.T
    a, b = Uf.shape[0], Uf.shape[0] + Wp.shape[0]
    L32 = L[b:, a:b]
    U, s, _ = np.linalg.svd(L32, full_matrices=False)
    Gam = U[:, :order] * np.sqrt(s[:order])
    A = np.linalg.lstsq(Gam[:-ell], Gam[ell:], rcond=None)[0]
    rho = float(np.max(np.abs(np.linalg.eigvals(A))))
    if rho >= 1.0:
        raise IdentificationError(f"the identified A is unstable (spectral radius {rho:.4g}); try another order or horizon")
    C = Gam[:ell] * sy[:, None]
    B, D, x0 = _bdx0(A, C, u_raw, y_raw, feedthrough)
    return IdentifiedModel(A=A, B=B, C=C, D=D, x0=x0, dt=float(dt), singular_values=s[: 2 * order + 2])


def nfoursid_model(u: np.ndarray, y: np.ndarray, *, horizon: int, order: int, dt: float,
                   normalise: bool = False) -> IdentifiedModel:
    """The same identification by the ``nfoursid`` package (for comparison; the pipeline uses :func:`n4sid`).

    ``normalise`` scales every channel to unit variance first (what
    :func:`n4sid` does inside) and undoes it on B, C, D.  x0 is fitted by
    least squares as for :func:`n4sid`.
    """
    import pandas as pd
    from nfoursid.nfoursid import NFourSID

    u = np.atleast_2d(np.asarray(u, dtype=float))
    y = np.atleast_2d(np.asarray(y, dtype=float))
    su = u.std(axis=0) if normalise else np.ones(u.shape[1])
    sy = y.std(axis=0) if normalise else np.ones(y.shape[1])
    cols_u, cols_y = [f"u{k}" for k in range(u.shape[1])], [f"y{k}" for k in range(y.shape[1])]
    df = pd.DataFrame(np.column_stack([u / su, y / sy]), columns=cols_u + cols_y)
    nf = NFourSID(df, output_columns=cols_y, input_columns=cols_u, num_block_rows=horizon)
    nf.subspace_identification()
    model, _ = nf.system_identification(rank=order)
    A, B, C, D = model.a, model.b / su, model.c * sy[:, None], model.d * sy[:, None] / su
    x0 = initial_state(ct.ss(A, B, C, D, dt), u, y)
    return IdentifiedModel(A=A, B=B, C=C, D=D, x0=x0, dt=float(dt), singular_values=np.array([]),
                           info={"method": "nfoursid " + ("(normalised signals)" if normalise else "(raw signals)")})


def _free_response(A: np.ndarray, C: np.ndarray, N: int) -> np.ndarray:
    """C A^k for k = 0..N-1, shape (N, l, n)."""
    n = A.shape[0]
    out = np.empty((N, C.shape[0], n))
    M = C.copy()
    for k in range(N):
        out[k] = M
        M = M @ A
    return out


def _bdx0(A: np.ndarray, C: np.ndarray, u: np.ndarray, y: np.ndarray, feedthrough: bool):
    """B, D, x0 minimising ||y - ŷ|| for fixed A, C (ŷ is linear in them)."""
    N, m = u.shape
    ell, n = C.shape
    cols = []
    # x0 columns: C A^k e_p
    F = _free_response(A, C, N)
    for p in range(n):
        cols.append(F[:, :, p])
    # B columns: response to u_q through state p, zero initial state: x+ = A x + e_p u_q, y = C x
    for q in range(m):
        for p in range(n):
            Bpq = np.zeros((n, 1))
            Bpq[p, 0] = 1.0
            cols.append(simulate_matrices(A, Bpq, C, np.zeros((ell, 1)), u[:, q:q + 1]))
    if feedthrough:
        for q in range(m):
            for r in range(ell):
                col = np.zeros((N, ell))
                col[:, r] = u[:, q]
                cols.append(col)
    Phi = np.column_stack([c.reshape(-1) for c in cols])
    theta, *_ = np.linalg.lstsq(Phi, y.reshape(-1), rcond=None)
    x0 = theta[:n]
    B = theta[n:n + n * m].reshape(m, n).T
    D = theta[n + n * m:].reshape(m, ell).T if feedthrough else np.zeros((ell, m))
    return B, D, x0


def simulate_matrices(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, u: np.ndarray,
                      x0: np.ndarray | None = None) -> np.ndarray:
    """Outputs (N×l) of x⁺ = A x + B u, y = C x + D u from x0, for inputs u (N×m).

    In modal coordinates each mode is a first-order recursion that
    ``scipy.signal.lfilter`` runs in C (about 50× faster than ``dlsim``'s
    Python loop on 4 states); a nearly defective A (eigenvector condition
    number above :data:`MODAL_COND_MAX`) takes the plain state recursion.

    Examples
    --------
    >>> import numpy as np
    >>> A = np.array([[0.9, 0.2], [-0.2, 0.9]]); B = np.array([[1.0], [0.0]])
    >>> C = np.array([[1.0, 1.0]]); D = np.array([[0.5]])
    >>> u = np.random.default_rng(0).normal(size=(50, 1))
    >>> from scipy import signal
    >>> ref = signal.dlsim((A, B, C, D, 1.0), u, x0=[1.0, -1.0])[1]
    >>> bool(np.allclose(simulate_matrices(A, B, C, D, u, np.array([1.0, -1.0])), ref, atol=1e-12))
    True
    """
    u = np.asarray(u, dtype=float).reshape(len(u), -1)
    n = A.shape[0]
    x0 = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float)
    lam, V = np.linalg.eig(A)
    if n and np.linalg.cond(V) < MODAL_COND_MAX:
        Vi = np.linalg.inv(V)
        W = u @ (Vi @ B).T                      # modal input, N×n
        z0 = Vi @ x0
        Z = np.empty_like(W)
        for j in range(n):
            Z[:, j] = signal.lfilter([0.0, 1.0], [1.0, -lam[j]], W[:, j], zi=[z0[j]])[0]
        y = np.real(Z @ (C @ V).T) + u @ D.T
        return y
    _, y, _ = signal.dlsim((A, B, C, D, 1.0), u, x0=x0)
    return np.atleast_2d(y).reshape(len(u), -1)


def simulate(sys: ct.StateSpace, u: np.ndarray, x0: np.ndarray | None = None) -> np.ndarray:
    """Outputs (N×l) of a discrete model for inputs u (N×m) from x0."""
    return simulate_matrices(np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.C), np.asarray(sys.D), u, x0)


def oe_refine(model: IdentifiedModel, u: np.ndarray, y: np.ndarray, *, nfev_per_parameter: int = 60,
              feedthrough: bool = True) -> IdentifiedModel:
    """Output-error (prediction error with no noise model) refinement of a discrete model.

    Minimises ||y - ŷ(θ)||² over all entries of A, B, C, D and x0 (the
    "free" parameterisation MATLAB's ``pem``/``oe`` use, started from the
    subspace estimate as there) by Levenberg-Marquardt, on unit-variance
    signals so that both outputs weigh alike.  With white measurement noise
    this is the maximum-likelihood estimate, which the subspace step is not.
    The redundancy of the state basis (any similarity transform gives the
    same outputs) is harmless for the damped Gauss-Newton steps.

    The result is checked before it is returned: A must stay stable and the
    output error recomputed by ``scipy.signal.dlsim`` (independent of the
    modal simulator used inside) must not exceed the starting one; otherwise
    :class:`IdentificationError`.  ``info`` holds both costs and the solver's
    report.
    """
    u = np.atleast_2d(np.asarray(u, dtype=float))
    y = np.atleast_2d(np.asarray(y, dtype=float))
    if u.shape[0] != y.shape[0]:
        raise IdentificationError(f"u has {u.shape[0]} samples and y {y.shape[0]}")
    n, m, ell = model.A.shape[0], model.B.shape[1], model.C.shape[0]
    if u.shape[1] != m or y.shape[1] != ell:
        raise IdentificationError(f"model has {m} inputs and {ell} outputs, data {u.shape[1]} and {y.shape[1]}")
    su, sy = u.std(axis=0), y.std(axis=0)
    un, yn = u / su, y / sy
    sizes = [n * n, n * m, ell * n, ell * m if feedthrough else 0, n]

    def unpack(th: np.ndarray):
        a, b, c, d, _ = np.cumsum(sizes)
        A = th[:a].reshape(n, n)
        B = th[a:b].reshape(n, m)
        C = th[b:c].reshape(ell, n)
        D = th[c:d].reshape(ell, m) if feedthrough else np.zeros((ell, m))
        return A, B, C, D, th[d:]

    def residual(th: np.ndarray) -> np.ndarray:
        A, B, C, D, x0 = unpack(th)
        # A trial step may leave A unstable and the simulation overflow; a large finite
        # residual makes Levenberg-Marquardt reject the step and shorten it.
        with np.errstate(all="ignore"):
            r = (yn - simulate_matrices(A, B, C, D, un, x0)).ravel()
        return np.nan_to_num(r, nan=1e6, posinf=1e6, neginf=-1e6)

    # the model in normalised signals: B diag(su), diag(1/sy) C, diag(1/sy) D diag(su)
    th0 = np.concatenate([model.A.ravel(), (model.B * su).ravel(), (model.C / sy[:, None]).ravel(),
                          (model.D * su / sy[:, None]).ravel() if feedthrough else [], model.x0])
    r0 = residual(th0)
    sol = optimize.least_squares(residual, th0, method="lm", x_scale="jac", max_nfev=nfev_per_parameter * th0.size)
    A, B, C, D, x0 = unpack(sol.x)
    B, C, D = B / su, C * sy[:, None], D / su * sy[:, None]
    rho = float(np.max(np.abs(np.linalg.eigvals(A))))
    if rho >= 1.0:
        raise IdentificationError(f"output-error refinement left A unstable (spectral radius {rho:.4g})")

    def cost(A_, B_, C_, D_, x0_) -> float:
        yhat = np.atleast_2d(signal.dlsim((A_, B_, C_, D_, 1.0), u, x0=x0_)[1])
        return float(np.sum(((y - yhat) / sy) ** 2))

    before = cost(model.A, model.B, model.C, model.D, model.x0)
    after = cost(A, B, C, D, x0)
    if not after <= before * (1 + 1e-9):
        raise IdentificationError(f"output-error refinement raised the checked cost from {before:.6g} to {after:.6g}")
    info = dict(model.info, method="output error (Levenberg-Marquardt, free parameterisation)",
                cost_start=before, cost_refined=after, cost_internal_start=float(r0 @ r0),
                nfev=int(sol.nfev), status=int(sol.status), message=str(sol.message))
    return IdentifiedModel(A=A, B=B, C=C, D=D, x0=x0, dt=model.dt, singular_values=model.singular_values, info=info)


def initial_state(sys: ct.StateSpace, u: np.ndarray, y: np.ndarray) -> np.ndarray:
    """x0 minimising ||y - ŷ|| for a fixed discrete model (MATLAB compare's 'estimate')."""
    y_forced = simulate(sys, u)
    F = _free_response(np.asarray(sys.A), np.asarray(sys.C), u.shape[0])
    Phi = F.reshape(-1, sys.nstates)
    x0, *_ = np.linalg.lstsq(Phi, (y - y_forced).reshape(-1), rcond=None)
    return x0


def average_abs_error(y: np.ndarray, yhat: np.ndarray) -> np.ndarray:
    """Mean absolute error per output: the reading of §4.4's 'average errors ... calculating the absolute values'."""
    return np.mean(np.abs(np.asarray(y) - np.asarray(yhat)), axis=0)


def fit_percent(y: np.ndarray, yhat: np.ndarray) -> np.ndarray:
    """MATLAB compare's normalised fit, 100 (1 - ||y - ŷ|| / ||y - ȳ||), per output."""
    y, yhat = np.asarray(y), np.asarray(yhat)
    return 100.0 * (1.0 - np.linalg.norm(y - yhat, axis=0) / np.linalg.norm(y - y.mean(axis=0), axis=0))


def decimate(x: np.ndarray, q: int) -> np.ndarray:
    """Anti-aliased, zero-phase decimation by q along axis 0 (FIR)."""
    return signal.decimate(np.asarray(x, dtype=float), q, ftype="fir", zero_phase=True, axis=0)


# --------------------------------------------------------------------------
# Non-parametric estimates (MATLAB etfe / spa counterparts)


def etfe(u: np.ndarray, y: np.ndarray, fs: float) -> tuple[np.ndarray, np.ndarray]:
    """Empirical transfer function estimate Y(ω)/U(ω) at the DFT frequencies [rad/s] (SISO columns).

    Meaningful only where U(ω) carries power (the tones of a sine sum);
    elsewhere it is noise over noise.
    """
    u, y = np.asarray(u, dtype=float), np.asarray(y, dtype=float)
    U, Y = np.fft.rfft(u), np.fft.rfft(y)
    w = 2 * np.pi * np.fft.rfftfreq(u.size, 1.0 / fs)
    with np.errstate(divide="ignore", invalid="ignore"):
        return w, Y / U


def spectral_frf(u: np.ndarray, y: np.ndarray, fs: float, nperseg: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Welch (H1) estimate G = S_uy / S_uu and the coherence, at frequencies [rad/s] (SISO)."""
    f, Suu = signal.welch(u, fs=fs, nperseg=nperseg)
    _, Suy = signal.csd(u, y, fs=fs, nperseg=nperseg)
    _, coh = signal.coherence(u, y, fs=fs, nperseg=nperseg)
    with np.errstate(divide="ignore", invalid="ignore"):
        return 2 * np.pi * f, Suy / Suu, coh


def tone_frf(u: np.ndarray, y: np.ndarray, fs: float, tones_rad_s: np.ndarray) -> np.ndarray:
    """Y/U at known excitation frequencies by least-squares phasors (a sine sum's tones need not sit on DFT bins)."""
    t = np.arange(np.asarray(u).size) / fs
    cols = []
    for w in tones_rad_s:
        cols += [np.cos(w * t), -np.sin(w * t)]
    M = np.column_stack(cols + [np.ones_like(t)])
    cu, *_ = np.linalg.lstsq(M, u, rcond=None)
    cy, *_ = np.linalg.lstsq(M, y, rcond=None)
    au = cu[0:-1:2] + 1j * cu[1:-1:2]
    ay = cy[0:-1:2] + 1j * cy[1:-1:2]
    return ay / au


def spectral_frf_mimo(u: np.ndarray, y: np.ndarray, fs: float, nperseg: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Welch H1 estimate G(ω) = S_yu S_uu⁻¹ for several simultaneous inputs, and the multiple coherence.

    The counterpart of MATLAB's ``spa``/``spafdr`` for the two-input sine-sum
    experiment: a SISO ratio S_yu/S_uu would count the other input's
    response as noise.  Returns frequencies [rad/s], G (F×l×m) and the
    multiple coherence of each output (F×l), which is near 1 where the
    inputs excite and the output noise is small; elsewhere S_uu is singular
    and G is set to NaN.
    """
    u = np.atleast_2d(np.asarray(u, dtype=float).T).T
    y = np.atleast_2d(np.asarray(y, dtype=float).T).T
    m, ell = u.shape[1], y.shape[1]
    f, _ = signal.welch(u[:, 0], fs=fs, nperseg=nperseg)
    F = f.size
    Suu = np.empty((F, m, m), complex)
    Syu = np.empty((F, ell, m), complex)
    Syy = np.empty((F, ell))
    for a in range(m):
        for b in range(m):
            # csd(x, y) estimates E[conj(X) Y]; S_uu[a, b] = E[U_a conj(U_b)]
            Suu[:, a, b] = signal.csd(u[:, b], u[:, a], fs=fs, nperseg=nperseg)[1]
    for r in range(ell):
        Syy[:, r] = signal.welch(y[:, r], fs=fs, nperseg=nperseg)[1]
        for a in range(m):
            Syu[:, r, a] = signal.csd(u[:, a], y[:, r], fs=fs, nperseg=nperseg)[1]
    G = np.full((F, ell, m), np.nan + 0j)
    coh = np.zeros((F, ell))
    scale = np.trace(Suu, axis1=1, axis2=2).real
    ok = np.linalg.cond(Suu) < 1e8
    ok &= scale > 1e-12 * scale.max()
    G[ok] = Syu[ok] @ np.linalg.inv(Suu[ok])
    for r in range(ell):
        explained = np.einsum("fa,fab,fb->f", G[ok, r, :], Suu[ok], G[ok, r, :].conj()).real
        coh[ok, r] = explained / Syy[ok, r]
    return 2 * np.pi * f, G, coh


def pole_error(model: IdentifiedModel, truth: ct.StateSpace) -> tuple[float, np.ndarray]:
    """Largest relative distance from a true (continuous) pole to the nearest identified one.

    Returns that error and the identified model's continuous poles
    (:meth:`IdentifiedModel.continuous`).

    Examples
    --------
    >>> import control as ct, numpy as np
    >>> G = ct.ss(ct.tf([1.0], [1.0, 0.4, 4.0]))
    >>> Gd = ct.c2d(G, 0.01)
    >>> m = IdentifiedModel(np.asarray(Gd.A), np.asarray(Gd.B), np.asarray(Gd.C), np.asarray(Gd.D), np.zeros(2), 0.01,
    ...                     np.array([]))
    >>> err, poles = pole_error(m, G)
    >>> bool(err < 1e-12)
    True
    """
    got = np.linalg.eigvals(np.asarray(model.continuous().A))
    true = np.linalg.eigvals(np.asarray(truth.A))
    return float(max(np.min(np.abs(got - z)) / abs(z) for z in true)), got


def sampled_band_error(model: IdentifiedModel, truth: ct.StateSpace, source_dt: float,
                       w_rad_s: np.ndarray) -> dict[str, Any]:
    """Peak relative error of an identified discrete model against the sampled truth over a band.

    The data of a sampled experiment come from the truth under a zero-order
    hold at the *source* rate (``source_dt``; the rig's 1 kHz), then
    zero-phase anti-alias decimation, so below the decimated Nyquist rate the
    exact discrete equivalent is the ZOH model at the source rate evaluated at
    the same physical frequencies.  Comparing there, rather than converting
    the identified model to continuous time under a ZOH assumption at the
    decimated rate (:meth:`IdentifiedModel.continuous`), keeps the
    intersample assumption out of the error.  Returns the peak over ``w`` of
    σ̄(H_id − G_sampled) relative to the peak of σ̄(G_sampled), and where it is.
    """
    w = np.asarray(w_rad_s, dtype=float)
    if np.any(w * model.dt >= np.pi):
        raise IdentificationError(f"w_rad_s reaches the decimated Nyquist rate {np.pi / model.dt:.4g} rad/s")
    Gs = ct.c2d(ct.ss(truth.A, truth.B, truth.C, truth.D), source_dt, method="zoh")
    Hid = ct.ss(model.A, model.B, model.C, model.D, model.dt)
    err = np.empty(w.size)
    ref = np.empty(w.size)
    for k, x in enumerate(w):
        g = np.asarray(Gs(np.exp(1j * x * source_dt)), dtype=complex)
        h = np.asarray(Hid(np.exp(1j * x * model.dt)), dtype=complex)
        err[k] = np.linalg.norm(h - g, 2)
        ref[k] = np.linalg.norm(g, 2)
    k = int(np.argmax(err))
    return {"relative": float(err[k] / ref.max()), "at_rad_s": float(w[k]),
            "band_rad_s": [float(w.min()), float(w.max())]}
