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

On other data: records are checked by name (:func:`as_signals`: 1-D is one
channel, NaN/inf and transposed records refused); the sample bound is SLICOT
IB01AD's (:func:`min_samples`); a discrete pole on the negative real axis has
no real continuous equivalent and :meth:`IdentifiedModel.continuous` says so
(or augments it as MATLAB's ``d2c`` does); order selection without a model
is in :mod:`qcar.science.order`.

Examples
--------
>>> import numpy as np, control as ct
>>> from qcar.science import ident
>>> rng = np.random.default_rng(0)
>>> G = ct.c2d(ct.ss(ct.tf([1.0], [1.0, 0.4, 4.0])), 0.05)
>>> u = rng.normal(size=(2000, 1))
>>> _, y = ct.forced_response(G, U=u[:, 0])[:2]
>>> m = ident.n4sid(u, np.atleast_2d(y).T, order=2, horizon=10, dt=0.05)
>>> bool(np.allclose(np.sort_complex(np.linalg.eigvals(m.A)), np.sort_complex(np.linalg.eigvals(G.A)), atol=1e-8))
True
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Any

import control as ct
import numpy as np
from scipy import linalg, optimize, signal

__all__ = [
    "MODAL_COND_MAX", "IdentificationError", "IdentificationWarning", "as_signals", "min_samples",
    "IdentifiedModel", "n4sid", "nfoursid_model", "simulate_matrices", "simulate", "oe_refine",
    "initial_state", "average_abs_error", "fit_percent", "decimate", "etfe", "spectral_frf",
    "tone_frf", "spectral_frf_mimo", "pole_error", "sampled_band_error",
]

# Above this eigenvector condition number the modal simulation could lose digits
# (a nearly defective A); the state recursion is used instead.
MODAL_COND_MAX = 1e6


class IdentificationError(ValueError):
    """Identification data or settings do not fit (the message names the field)."""


class IdentificationWarning(UserWarning):
    """A result is returned, but one of its parts needs care (the message says which)."""


def _radius_text(rho: float) -> str:
    """The spectral radius with enough digits to tell a near-integrator from 1 (a 4-digit format prints 1)."""
    return f"spectral radius {rho:.12g}, 1 {'+' if rho >= 1 else '-'} {abs(rho - 1.0):.3g}"


def as_signals(x: Any, name: str) -> np.ndarray:
    """A record as a finite float array of shape (samples, channels), or :class:`IdentificationError`.

    Parameters
    ----------
    x : array_like
        One channel as a 1-D array of N samples, or N×k (one column per channel).
    name : str
        The argument's name, for the error message.

    Returns
    -------
    numpy.ndarray
        Shape (N, k), dtype float.

    Raises
    ------
    IdentificationError
        If ``x`` is not numeric, is 0-D or has more than 2 dimensions, has
        fewer rows than columns (a record stored channel by row: pass its
        transpose), or holds NaN or ±inf (the first such sample is named).
    """
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise IdentificationError(f"{name} must be a numeric array of samples (rows) × channels (columns): {exc}") from None
    if a.ndim == 1:
        a = a[:, None]
    elif a.ndim != 2:
        raise IdentificationError(f"{name} must be 1-D (one channel) or 2-D (samples × channels); it has shape {a.shape}")
    if a.shape[0] < a.shape[1]:
        raise IdentificationError(f"{name} has shape {a.shape}: fewer samples (rows) than channels (columns); "
                                  f"a record stored one channel per row must be passed transposed ({name}.T)")
    bad = ~np.isfinite(a)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        raise IdentificationError(f"{name} holds {int(bad.sum())} NaN or infinite value(s), the first at sample {r} "
                                  f"of channel {c}; remove or interpolate them before identification")
    return a


def _io(u: Any, y: Any) -> tuple[np.ndarray, np.ndarray]:
    u, y = as_signals(u, "u"), as_signals(y, "y")
    if u.shape[0] != y.shape[0]:
        raise IdentificationError(f"u has {u.shape[0]} samples and y {y.shape[0]}")
    return u, y


def min_samples(horizon: int, n_inputs: int, n_outputs: int) -> int:
    """Fewest samples a subspace step with ``horizon`` block rows can use.

    The stacked block Hankel matrix has 2·horizon·(m + l) rows and
    N − 2·horizon + 1 columns; its LQ factor is complete only with at least as
    many columns as rows, which is SLICOT IB01AD's condition for
    non-sequential data, NSMP ≥ 2 (m + l + 1) s − 1 (SLICOT Library
    documentation of IB01AD, argument NSMP).  Records near this bound work
    (SLICOT's own power-plant demonstration identifies 200 samples with
    5 inputs, 3 outputs at s = 10) but the estimates carry the variance of
    few columns; the order and stability checks, not this bound, judge them.

    Parameters
    ----------
    horizon : int
        Block rows s.
    n_inputs, n_outputs : int
        m and l.

    Returns
    -------
    int
        2 (m + l + 1) s − 1.
    """
    return 2 * (int(n_inputs) + int(n_outputs) + 1) * int(horizon) - 1


def _subspace(u: np.ndarray, y: np.ndarray, horizon: int, normalise: bool):
    """Left singular vectors and singular values of the PO-MOESP block L32, with the channel scales."""
    N, m = u.shape
    ell = y.shape[1]
    i = int(horizon)
    if i < 1:
        raise IdentificationError(f"horizon must be a positive integer, got {horizon}")
    if N < min_samples(i, m, ell):
        raise IdentificationError(f"{N} samples are too few for horizon {i} with {m} inputs and {ell} outputs: the "
                                  f"subspace step needs at least 2 (m + l + 1) horizon - 1 = {min_samples(i, m, ell)} "
                                  f"(SLICOT IB01AD's bound); use a shorter horizon or a longer record")
    j = N - 2 * i + 1
    # Unit-variance signals: unweighted N4SID otherwise sees only the largest channel
    # (road in mm against force in tens of N); undone on B, C, D by the caller.
    su, sy = u.std(axis=0), y.std(axis=0)
    for name, sd in (("u", su), ("y", sy)):
        if np.any(sd == 0):
            raise IdentificationError(f"channel {int(np.flatnonzero(sd == 0)[0])} of {name} is constant: "
                                      "a constant input or output channel carries no information")
    if not normalise:
        su, sy = np.ones(m), np.ones(ell)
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
    return U, s, su, sy, j


def _hankel(x: np.ndarray, start: int, rows: int, cols: int) -> np.ndarray:
    """Block Hankel matrix with ``rows`` block rows of x[start + i + j]."""
    m = x.shape[1]
    H = np.empty((rows * m, cols))
    for i in range(rows):
        H[i * m:(i + 1) * m] = x[start + i:start + i + cols].T
    return H


@dataclass
class IdentifiedModel:
    """A discrete state-space model identified from data, with its initial state.

    ``x⁺ = A x + B u``, ``y = C x + D u`` at sample time ``dt``, in the units of
    the data it was identified from.

    Parameters
    ----------
    A : numpy.ndarray
        n×n state matrix.
    B : numpy.ndarray
        n×m input matrix.
    C : numpy.ndarray
        l×n output matrix.
    D : numpy.ndarray
        l×m feedthrough (zeros when identified without feedthrough).
    x0 : numpy.ndarray
        Initial state (length n) that best explains the identification record.
    dt : float
        Sample time [s].
    singular_values : numpy.ndarray
        Singular values of the subspace step (:func:`n4sid`; empty for
        :func:`nfoursid_model`).
    info : dict of str to Any
        Notes of the method: e.g. ``"spectral_radius"``, ``"method"``, and the
        costs and solver report of :func:`oe_refine`.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    x0: np.ndarray
    dt: float
    singular_values: np.ndarray
    info: dict[str, Any] = field(default_factory=dict)

    def ss(self, inputs: list[str] | None = None, outputs: list[str] | None = None) -> ct.StateSpace:
        """The model as a discrete ``control.StateSpace`` (sample time ``dt``).

        Parameters
        ----------
        inputs, outputs : list of str, optional
            Signal names for the returned system (control's defaults when None
            or empty).

        Returns
        -------
        control.StateSpace
            ``(A, B, C, D, dt)``; the initial state is not part of it.
        """
        kw = {}
        if inputs:
            kw["inputs"] = inputs
        if outputs:
            kw["outputs"] = outputs
        return ct.ss(self.A, self.B, self.C, self.D, self.dt, **kw)

    def continuous(self, inputs: list[str] | None = None, outputs: list[str] | None = None, *,
                   negative_real: str = "raise") -> ct.StateSpace:
        """The continuous model whose zero-order-hold discretisation at ``dt`` this is (matrix logarithm).

        Parameters
        ----------
        inputs, outputs : list of str, optional
            Signal names for the returned system.
        negative_real : {"raise", "augment"}
            What to do with a discrete pole on the negative real axis.  Such a
            pole z = −α has no real continuous zero-order-hold equivalent of
            the same order (a real matrix has a real logarithm only if its
            negative eigenvalues come in pairs of Jordan blocks: Culver,
            Proc. AMS 17, 1966); keeping the real part of the complex
            logarithm, as this method did before, gives a wrong pole and moves
            the frequency response.  ``"raise"`` (the default) refuses it with
            :class:`IdentificationError`.  ``"augment"`` does what MATLAB's
            ``d2c`` does ("The model order was increased to handle real
            negative poles"): each such pole becomes the 2×2 block −α I, whose
            real logarithm is the complex pair (ln α ± iπ)/dt at the Nyquist
            frequency; the order grows by one per pole, the added state is
            not excited by the input through the hold, and the zero-order-hold
            discretisation of the result is this model exactly (but such a
            continuous equivalent is not unique).

        Returns
        -------
        control.StateSpace
            Continuous (Ac, Bc, C, D) with expm(Ac dt) = A and
            ∫₀^dt expm(Ac τ) dτ Bc = B (augmented as above if asked).

        Raises
        ------
        IdentificationError
            A pole at z = 0 (its continuous equivalent lies at s = −∞), a
            negative real pole with ``negative_real="raise"``, a repeated
            negative real pole with ``"augment"``, or a logarithm that is not
            real.
        """
        if negative_real not in ("raise", "augment"):
            raise IdentificationError(f'negative_real must be "raise" or "augment", got {negative_real!r}')
        A, B, C = np.asarray(self.A, float), np.asarray(self.B, float), np.asarray(self.C, float)
        n = A.shape[0]
        lam = np.linalg.eigvals(A)
        if np.any(np.abs(lam) <= 1e-12 * max(1.0, float(np.max(np.abs(lam), initial=0.0)))):
            raise IdentificationError("the discrete model has a pole at z = 0 (a pure delay state): its zero-order-hold "
                                      "equivalent would need a pole at s = -inf; use the discrete model (ss())")
        neg = _negative_real(lam)
        augmented = bool(neg.any())
        if augmented and negative_real == "raise":
            raise IdentificationError(
                f"the discrete model has {int(neg.sum())} pole(s) on the negative real axis "
                f"(z = {', '.join(f'{z.real:.6g}' for z in lam[neg])}): no real continuous model of the same order "
                "has it as its zero-order-hold equivalent (the mode sits at the Nyquist frequency). Use the discrete "
                'model (ss(), sampled_band_error), continuous(negative_real="augment") for MATLAB d2c\'s order-'
                "increasing equivalent, or identify at another order or sample rate")
        if augmented:
            A, B, C, Ac = _augment_negative_real(A, B, C, neg)
            Ac = Ac / self.dt
        else:
            L = linalg.logm(A)
            if np.max(np.abs(np.imag(L)), initial=0.0) > 1e-8 * max(1.0, float(np.max(np.abs(L)))):
                raise IdentificationError("the matrix logarithm of A is not real (a defective or repeated pole near "
                                          "the negative real axis); no real continuous equivalent")
            Ac = np.real(L) / self.dt
        if not augmented and np.linalg.cond(A - np.eye(n)) < 1e8:
            Bc = np.linalg.solve(A - np.eye(n), Ac @ B)
        else:
            # B = Φ Bc with Φ = ∫₀^dt expm(Ac τ) dτ, the top right block of expm([[Ac, I], [0, 0]] dt);
            # Φ is regular when no eigenvalue of Ac dt is 2πik, k ≠ 0 (so also for a pole at z = 1).
            k = A.shape[0]
            M = np.zeros((2 * k, 2 * k))
            M[:k, :k], M[:k, k:] = Ac, np.eye(k)
            Phi = linalg.expm(M * self.dt)[:k, k:]
            Bc = np.linalg.solve(Phi, B)
        kw = {}
        if inputs:
            kw["inputs"] = inputs
        if outputs:
            kw["outputs"] = outputs
        return ct.ss(Ac, Bc, C, self.D, **kw)


def _negative_real(lam: np.ndarray) -> np.ndarray:
    """Which eigenvalues lie on the negative real axis (to round-off)."""
    return (np.abs(np.imag(lam)) <= 1e-9 * np.abs(lam)) & (np.real(lam) < 0)


def _augment_negative_real(A: np.ndarray, B: np.ndarray, C: np.ndarray, neg: np.ndarray):
    """Real (A, B, C) with every simple negative real pole −α doubled to the block −α I, and a real log of that A.

    Real Schur form with the negative real poles first, a Sylvester equation
    to decouple them from the rest, and their eigenvectors; the rest keeps the
    principal logarithm, each −α I block gets [[ln α, π], [−π, ln α]].
    """
    n = A.shape[0]
    T, Z, k = linalg.schur(A, output="real", sort=lambda re, im: (abs(im) <= 1e-9 * abs(complex(re, im))) & (re < 0))
    T11, T12, T22 = T[:k, :k], T[:k, k:], T[k:, k:]
    X = linalg.solve_sylvester(T11, -T22, -T12) if n > k else np.zeros((k, 0))
    lam, V = np.linalg.eig(T11)
    lam, V = np.real(lam), np.real(V)
    if np.linalg.cond(V) > MODAL_COND_MAX or np.min(np.abs(np.subtract.outer(lam, lam)) + np.eye(k)) < 1e-9 * np.max(np.abs(lam)):
        raise IdentificationError("the discrete model has a repeated negative real pole; no augmented real equivalent "
                                  "is formed for it")
    S = np.eye(n)
    S[:k, k:] = X
    W = Z @ S @ linalg.block_diag(V, np.eye(n - k))
    Bw, Cw = np.linalg.solve(W, B), C @ W
    m, ell = B.shape[1], C.shape[0]
    na = n + k
    A2, B2, C2, L2 = np.zeros((na, na)), np.zeros((na, m)), np.zeros((ell, na)), np.zeros((na, na))
    for p in range(k):
        r = 2 * p
        A2[r:r + 2, r:r + 2] = lam[p] * np.eye(2)
        L2[r:r + 2, r:r + 2] = [[np.log(-lam[p]), np.pi], [-np.pi, np.log(-lam[p])]]
        B2[r] = Bw[p]
        C2[:, r] = Cw[:, p]
    A2[2 * k:, 2 * k:] = T22
    if n > k:
        Lr = linalg.logm(T22)
        if np.max(np.abs(np.imag(Lr)), initial=0.0) > 1e-8 * max(1.0, float(np.max(np.abs(Lr)))):
            raise IdentificationError("the matrix logarithm of the rest of A is not real; no real continuous equivalent")
        L2[2 * k:, 2 * k:] = np.real(Lr)
    B2[2 * k:] = Bw[k:]
    C2[:, 2 * k:] = Cw[:, k:]
    return A2, B2, C2, L2


def n4sid(u: np.ndarray, y: np.ndarray, *, order: int, horizon: int, dt: float, feedthrough: bool = True,
          n_tones: int | None = None, normalise: bool = True, allow_unstable: bool = False) -> IdentifiedModel:
    """Identify a discrete state-space model of ``order`` from samples u (N×m), y (N×l).

    Parameters
    ----------
    u, y : array_like
        Inputs and outputs, one row per sample (a 1-D array is one channel).
        NaN or infinite samples are refused by name.
    order : int
        State dimension n; ``horizon · l`` must exceed it.
    horizon : int
        Block rows s of the Hankel matrices.  The record needs at least
        :func:`min_samples` (SLICOT IB01AD's bound) samples.
    dt : float
        Sample time [s].
    feedthrough : bool
        Estimate D (else D = 0).
    n_tones : int, optional
        If the input is a sum of sines, checks the excitation pitfall.
    normalise : bool
        Scale every channel to unit variance before the subspace step (the
        default: the rig's channels differ by orders of magnitude).  False
        gives the unweighted MOESP step of SLICOT IB01AD/IB01BD, whose
        singular values it then reproduces.
    allow_unstable : bool
        Return a model whose A has spectral radius ≥ 1 (an integrator or an
        unstable plant) instead of raising; ``info["spectral_radius"]``
        then holds it (``info`` stays empty otherwise, as before).

    Returns
    -------
    IdentifiedModel
        ``singular_values`` holds the first 2·order + 2 singular values of the
        (normalised, 1/√columns-scaled) block L32.

    Raises
    ------
    IdentificationError
        Bad data (shape, NaN, constant channel, too few samples for the
        horizon), an order the horizon cannot carry, the excitation pitfall,
        or an unstable A (unless ``allow_unstable``), with the spectral
        radius printed to 12 digits.
    """
    u, y = _io(u, y)
    N, m = u.shape
    ell = y.shape[1]
    i = int(horizon)
    if int(order) != order or order < 1:
        raise IdentificationError(f"order must be a positive integer, got {order}")
    if i * ell <= order:
        raise IdentificationError(f"horizon {i} × {ell} outputs must exceed the order {order}")
    if n_tones is not None and i * m >= 2 * n_tones:
        raise IdentificationError(f"horizon {i} × {m} inputs must stay below 2 × {n_tones} tones (the excitation)")
    U, s, su, sy, j = _subspace(u, y, i, normalise)
    Gam = U[:, :order] * np.sqrt(s[:order])
    A = np.linalg.lstsq(Gam[:-ell], Gam[ell:], rcond=None)[0]
    rho = float(np.max(np.abs(np.linalg.eigvals(A))))
    if rho >= 1.0 and not allow_unstable:
        raise IdentificationError(f"the identified A is unstable ({_radius_text(rho)}); try another order or horizon, "
                                  "or allow_unstable=True for a plant with an integrator")
    C = Gam[:ell] * sy[:, None]
    B, D, x0 = _bdx0(A, C, u, y, feedthrough)
    info = {"spectral_radius": rho} if allow_unstable else {}
    return IdentifiedModel(A=A, B=B, C=C, D=D, x0=x0, dt=float(dt), singular_values=s[: 2 * order + 2], info=info)


def nfoursid_model(u: np.ndarray, y: np.ndarray, *, horizon: int, order: int, dt: float,
                   normalise: bool = False) -> IdentifiedModel:
    """The same identification by the ``nfoursid`` package (for comparison; the pipeline uses :func:`n4sid`).

    ``normalise`` scales every channel to unit variance first (what
    :func:`n4sid` does inside) and undoes it on B, C, D.  x0 is fitted by
    least squares as for :func:`n4sid`.  The data are not checked as
    :func:`n4sid` checks them.

    Parameters
    ----------
    u : numpy.ndarray
        Inputs, samples × channels.
    y : numpy.ndarray
        Outputs, samples × channels.
    horizon : int
        Block rows of the Hankel matrices (``nfoursid``'s ``num_block_rows``).
    order : int
        State dimension n.
    dt : float
        Sample time [s].
    normalise : bool
        Scale every channel to unit variance before identification.

    Returns
    -------
    IdentifiedModel
        ``singular_values`` empty; ``info["method"]`` says whether the signals
        were normalised.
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

    Parameters
    ----------
    A : numpy.ndarray
        n×n state matrix.
    B : numpy.ndarray
        n×m input matrix.
    C : numpy.ndarray
        l×n output matrix.
    D : numpy.ndarray
        l×m feedthrough.
    u : numpy.ndarray
        Inputs, N samples × m channels (a 1-D array is one channel).
    x0 : numpy.ndarray, optional
        Initial state; zero when None.

    Returns
    -------
    numpy.ndarray
        Outputs, N × l (real).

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
    """Outputs (N×l) of a discrete model for inputs u (N×m) from x0.

    Parameters
    ----------
    sys : control.StateSpace
        Discrete model (its ``dt`` is not used: one step per sample).
    u : numpy.ndarray
        Inputs, N samples × m channels.
    x0 : numpy.ndarray, optional
        Initial state; zero when None.

    Returns
    -------
    numpy.ndarray
        Outputs, N × l, as :func:`simulate_matrices`.
    """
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

    The result is checked before it is returned: A must be stable and the
    output error recomputed by ``scipy.signal.dlsim`` (independent of the
    modal simulator used inside) must not exceed the starting one; otherwise
    :class:`IdentificationError`.  ``info`` holds both costs and the solver's
    report.

    Every parameter vector the solver evaluates is seen; if the solver ends
    with an unstable A (Levenberg-Marquardt accepts any step that lowers the
    cost, and on a finite record a slightly unstable mode can fit better),
    the stable evaluated point of lowest cost is returned instead, with
    ``info["stable_fallback"]`` True, the final point's spectral radius in
    ``info["final_spectral_radius"]`` and an :class:`IdentificationWarning`.
    When the solver's own end point is returned, ``info`` has the same keys
    as before this fallback existed.

    Parameters
    ----------
    model : IdentifiedModel
        The starting model (e.g. from :func:`n4sid`); its A must be stable.
    u, y : array_like
        The identification record, samples × channels (1-D: one channel).
    nfev_per_parameter : int
        Budget of residual evaluations per free parameter.
    feedthrough : bool
        Refine D (else D = 0).

    Returns
    -------
    IdentifiedModel

    Raises
    ------
    IdentificationError
        Data of the wrong shape or with NaN, an unstable start, or no stable
        point better than the start.
    """
    u, y = _io(u, y)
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

    best: dict[str, Any] = {"cost": np.inf, "theta": None}

    def residual(th: np.ndarray) -> np.ndarray:
        A, B, C, D, x0 = unpack(th)
        # A trial step may leave A unstable and the simulation overflow; a large finite
        # residual makes Levenberg-Marquardt reject the step and shorten it.
        with np.errstate(all="ignore"):
            r = (yn - simulate_matrices(A, B, C, D, un, x0)).ravel()
        r = np.nan_to_num(r, nan=1e6, posinf=1e6, neginf=-1e6)
        with np.errstate(over="ignore"):
            c = float(r @ r)          # may be inf on a diverging trial step: never the best
        if c < best["cost"] and np.all(np.isfinite(th)) and np.max(np.abs(np.linalg.eigvals(A))) < 1.0:
            best["cost"], best["theta"] = c, th.copy()
        return r

    # the model in normalised signals: B diag(su), diag(1/sy) C, diag(1/sy) D diag(su)
    th0 = np.concatenate([model.A.ravel(), (model.B * su).ravel(), (model.C / sy[:, None]).ravel(),
                          (model.D * su / sy[:, None]).ravel() if feedthrough else [], model.x0])
    rho0 = float(np.max(np.abs(np.linalg.eigvals(model.A))))
    if rho0 >= 1.0:
        raise IdentificationError(f"the starting model's A is unstable ({_radius_text(rho0)}); output-error "
                                  "refinement needs a stable start")
    r0 = residual(th0)
    sol = optimize.least_squares(residual, th0, method="lm", x_scale="jac", max_nfev=nfev_per_parameter * th0.size)
    theta = sol.x
    rho = float(np.max(np.abs(np.linalg.eigvals(unpack(theta)[0]))))
    fallback = rho >= 1.0
    if fallback:
        if best["theta"] is None or not best["cost"] < float(r0 @ r0):
            raise IdentificationError(f"output-error refinement left A unstable ({_radius_text(rho)}) and no stable "
                                      "point it evaluated improves on the start")
        theta = best["theta"]
        warnings.warn(f"output-error refinement ended with an unstable A ({_radius_text(rho)}); the best stable point "
                      "it evaluated is returned (info['stable_fallback'])", IdentificationWarning, stacklevel=2)
    A, B, C, D, x0 = unpack(theta)
    B, C, D = B / su, C * sy[:, None], D / su * sy[:, None]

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
    if fallback:
        info.update(stable_fallback=True, final_spectral_radius=rho,
                    spectral_radius=float(np.max(np.abs(np.linalg.eigvals(A)))))
    return IdentifiedModel(A=A, B=B, C=C, D=D, x0=x0, dt=model.dt, singular_values=model.singular_values, info=info)


def initial_state(sys: ct.StateSpace, u: np.ndarray, y: np.ndarray) -> np.ndarray:
    """x0 minimising ||y - ŷ|| for a fixed discrete model (MATLAB compare's 'estimate').

    Parameters
    ----------
    sys : control.StateSpace
        Discrete model.
    u : numpy.ndarray
        Inputs, N samples × m channels (2-D).
    y : numpy.ndarray
        Measured outputs, N × l.

    Returns
    -------
    numpy.ndarray
        The least-squares initial state (length n).
    """
    y_forced = simulate(sys, u)
    F = _free_response(np.asarray(sys.A), np.asarray(sys.C), u.shape[0])
    Phi = F.reshape(-1, sys.nstates)
    x0, *_ = np.linalg.lstsq(Phi, (y - y_forced).reshape(-1), rcond=None)
    return x0


def average_abs_error(y: np.ndarray, yhat: np.ndarray) -> np.ndarray:
    """Mean absolute error per output: the reading of §4.4's 'average errors ... calculating the absolute values'.

    Parameters
    ----------
    y : numpy.ndarray
        Measured outputs, samples × channels.
    yhat : numpy.ndarray
        Predicted outputs, same shape.

    Returns
    -------
    numpy.ndarray
        ``mean |y - ŷ|`` over samples, one per output, in the outputs' units.
    """
    return np.mean(np.abs(np.asarray(y) - np.asarray(yhat)), axis=0)


def fit_percent(y: np.ndarray, yhat: np.ndarray) -> np.ndarray:
    """MATLAB compare's normalised fit, 100 (1 - ||y - ŷ|| / ||y - ȳ||), per output.

    Parameters
    ----------
    y : numpy.ndarray
        Measured outputs, samples × channels.
    yhat : numpy.ndarray
        Predicted outputs, same shape.

    Returns
    -------
    numpy.ndarray
        Fit [%] per output: 100 for a perfect prediction, 0 for the mean.

    Examples
    --------
    >>> import numpy as np
    >>> y = np.array([[1.0], [2.0], [3.0]])
    >>> fit_percent(y, y)
    array([100.])
    """
    y, yhat = np.asarray(y), np.asarray(yhat)
    return 100.0 * (1.0 - np.linalg.norm(y - yhat, axis=0) / np.linalg.norm(y - y.mean(axis=0), axis=0))


def decimate(x: np.ndarray, q: int) -> np.ndarray:
    """Anti-aliased, zero-phase decimation by q along axis 0 (FIR).

    Parameters
    ----------
    x : numpy.ndarray
        Samples along axis 0.
    q : int
        Decimation factor.

    Returns
    -------
    numpy.ndarray
        ``scipy.signal.decimate(x, q, ftype="fir", zero_phase=True, axis=0)``:
        every q-th sample of the low-pass filtered record.
    """
    return signal.decimate(np.asarray(x, dtype=float), q, ftype="fir", zero_phase=True, axis=0)


# --------------------------------------------------------------------------
# Non-parametric estimates (MATLAB etfe / spa counterparts)


def etfe(u: np.ndarray, y: np.ndarray, fs: float) -> tuple[np.ndarray, np.ndarray]:
    """Empirical transfer function estimate Y(ω)/U(ω) at the DFT frequencies [rad/s] (SISO columns).

    Meaningful only where U(ω) carries power (the tones of a sine sum);
    elsewhere it is noise over noise.

    Parameters
    ----------
    u : numpy.ndarray
        Input record (1-D).
    y : numpy.ndarray
        Output record, same length.
    fs : float
        Sample rate [Hz].

    Returns
    -------
    w : numpy.ndarray
        DFT frequencies [rad/s], 0 to the Nyquist rate.
    G : numpy.ndarray
        Complex ``Y/U`` at ``w`` (inf or NaN where U is zero).
    """
    u, y = np.asarray(u, dtype=float), np.asarray(y, dtype=float)
    U, Y = np.fft.rfft(u), np.fft.rfft(y)
    w = 2 * np.pi * np.fft.rfftfreq(u.size, 1.0 / fs)
    with np.errstate(divide="ignore", invalid="ignore"):
        return w, Y / U


def spectral_frf(u: np.ndarray, y: np.ndarray, fs: float, nperseg: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Welch (H1) estimate G = S_uy / S_uu and the coherence, at frequencies [rad/s] (SISO).

    Parameters
    ----------
    u : numpy.ndarray
        Input record (1-D).
    y : numpy.ndarray
        Output record, same length.
    fs : float
        Sample rate [Hz].
    nperseg : int
        Samples per Welch segment.

    Returns
    -------
    w : numpy.ndarray
        Frequencies [rad/s].
    G : numpy.ndarray
        Complex H1 estimate at ``w``.
    coherence : numpy.ndarray
        Magnitude-squared coherence at ``w``, in [0, 1].
    """
    f, Suu = signal.welch(u, fs=fs, nperseg=nperseg)
    _, Suy = signal.csd(u, y, fs=fs, nperseg=nperseg)
    _, coh = signal.coherence(u, y, fs=fs, nperseg=nperseg)
    with np.errstate(divide="ignore", invalid="ignore"):
        return 2 * np.pi * f, Suy / Suu, coh


def tone_frf(u: np.ndarray, y: np.ndarray, fs: float, tones_rad_s: np.ndarray) -> np.ndarray:
    """Y/U at known excitation frequencies by least-squares phasors (a sine sum's tones need not sit on DFT bins).

    Both records are fitted by a constant plus a cosine and a sine at every
    tone; the ratio of the output's and the input's phasors is the estimate.

    Parameters
    ----------
    u : numpy.ndarray
        Input record (1-D).
    y : numpy.ndarray
        Output record, same length.
    fs : float
        Sample rate [Hz].
    tones_rad_s : numpy.ndarray
        The excitation frequencies [rad/s].

    Returns
    -------
    numpy.ndarray
        Complex Y/U, one per tone.
    """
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
    response as noise.

    Parameters
    ----------
    u : numpy.ndarray
        Inputs, samples × m (a 1-D array is one input).
    y : numpy.ndarray
        Outputs, samples × l (a 1-D array is one output).
    fs : float
        Sample rate [Hz].
    nperseg : int
        Samples per Welch segment.

    Returns
    -------
    w : numpy.ndarray
        Frequencies [rad/s], F of them.
    G : numpy.ndarray
        Complex F×l×m estimate; NaN where S_uu is singular (condition number
        ≥ 1e8) or carries no power.
    coherence : numpy.ndarray
        Multiple coherence of each output, F×l: near 1 where the inputs excite
        and the output noise is small, 0 where G is NaN.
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


def pole_error(model: IdentifiedModel, truth: ct.StateSpace, *,
               floor_rad_s: float | None = None) -> tuple[float, np.ndarray]:
    """Largest relative distance from a true (continuous) pole to the nearest identified one.

    Parameters
    ----------
    model : IdentifiedModel
        The discrete model; its poles are mapped to s = ln(z)/dt.
    truth : control.StateSpace
        A continuous model (dt 0 or None).
    floor_rad_s : float, optional
        Divide each distance by max(|s_true|, floor_rad_s) instead of
        |s_true|.  Needed when the truth has a pole at s = 0 (an integrator),
        where a relative error is undefined.

    Returns
    -------
    float
        max over true poles s of min |ŝ − s| / |s| (or the floored divisor).
    numpy.ndarray
        The identified model's continuous poles: the eigenvalues of
        :meth:`IdentifiedModel.continuous` where that exists.  A discrete pole
        on the negative real axis, which has no real continuous equivalent,
        maps to the pair (ln|z| ± iπ)/dt (a mode at the Nyquist frequency)
        with an :class:`IdentificationWarning`; both members are candidates
        for the nearest pole and both are returned.

    Raises
    ------
    IdentificationError
        A discrete ``truth``, or a true pole at s = 0 without ``floor_rad_s``.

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
    if not ct.isctime(truth):
        raise IdentificationError(f"truth must be a continuous model (dt 0), got dt = {truth.dt}")
    if floor_rad_s is not None and not floor_rad_s > 0:
        raise IdentificationError(f"floor_rad_s must be positive, got {floor_rad_s}")
    z = np.linalg.eigvals(np.asarray(model.A))
    neg = _negative_real(z)
    if not neg.any() and np.all(np.abs(z) > 0):
        got = np.linalg.eigvals(np.asarray(model.continuous().A))
    else:
        with np.errstate(divide="ignore"):
            s = np.log(z.astype(complex)) / model.dt
        s[neg] = (np.log(np.abs(z[neg])) + 1j * np.pi) / model.dt
        got = np.concatenate([s, np.conj(s[neg])])
        if neg.any():
            warnings.warn(f"identified discrete pole(s) z = {', '.join(f'{x.real:.6g}' for x in z[neg])} lie on the "
                          "negative real axis: no real continuous equivalent exists; compared as (ln|z| ± iπ)/dt, a mode "
                          "at the Nyquist frequency", IdentificationWarning, stacklevel=2)
    true = np.linalg.eigvals(np.asarray(truth.A))
    at_zero = np.abs(true) <= 1e-12 * max(1.0, float(np.max(np.abs(true), initial=0.0)))
    if at_zero.any() and floor_rad_s is None:
        raise IdentificationError("truth has a pole at s = 0 (an integrator), where a relative pole error is undefined; "
                                  "pass floor_rad_s (e.g. the lowest frequency of interest) to divide by "
                                  "max(|s|, floor_rad_s)")
    def den(p: complex) -> float:
        return abs(p) if floor_rad_s is None else max(abs(p), floor_rad_s)

    return float(max(np.min(np.abs(got - p)) / den(p) for p in true)), got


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
    intersample assumption out of the error.

    Parameters
    ----------
    model : IdentifiedModel
        The identified discrete model (sample time ``model.dt``).
    truth : control.StateSpace
        The continuous true system.
    source_dt : float
        Sample time of the recording before decimation [s].
    w_rad_s : numpy.ndarray
        Frequencies of the band [rad/s], all below π/``model.dt``.

    Returns
    -------
    dict of str to Any
        ``"relative"``: the peak over ``w`` of σ̄(H_id − G_sampled) divided by
        the peak of σ̄(G_sampled); ``"at_rad_s"``: where the error peaks;
        ``"band_rad_s"``: ``[min(w), max(w)]``.

    Raises
    ------
    IdentificationError
        If a frequency reaches the decimated Nyquist rate π/``model.dt``.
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
