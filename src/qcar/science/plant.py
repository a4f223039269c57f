"""Generalized plant and closed loop, in the convention of MATLAB's ``hinfsyn``/``lft``.

Convention
----------
The generalized plant ``P`` maps ``[w; u]`` to ``[z; y]``: exogenous inputs
``w`` first, control inputs ``u`` last; performance outputs ``z`` first,
measurements ``y`` last.  ``hinfsyn(P, nmeas, ncon)`` takes the *last* ``nmeas``
outputs as ``y`` and the *last* ``ncon`` inputs as ``u``.

The controller closes the loop with **positive feedback**, ``u = K y``, exactly
as ``lft(P, K)`` does in MATLAB.  A controller from ``hinfsyn`` is therefore
used as printed; closing it with ``feedback(P, K)`` (negative feedback) flips
its sign and, for the Appendix controllers, destabilises the loop.

Examples
--------
>>> from qcar.science import models, plant
>>> P = plant.generalized_plant(models.appendix_c_n4s4_filtered(),
...                             performance=[models.FILTERED_ACCELERATION])
>>> CL = plant.close_loop(P, models.appendix_c_controller())
>>> CL.nstates, CL.input_labels
(12, ['road_displacement_m'])
"""

from __future__ import annotations

from typing import Sequence

import control as ct
import numpy as np

from qcar.science import models

__all__ = [
    "IllPosedLoopError", "NonFiniteModelError", "check_finite", "generalized_plant", "common_dt", "close_loop",
    "open_loop", "bilinear_to_continuous", "bilinear_to_discrete", "without_d22", "restore_d22",
    "multi_objective_plant",
]


class IllPosedLoopError(ValueError):
    """The interconnection has no unique solution (I - D_K D_22 singular)."""


class NonFiniteModelError(ValueError):
    """A state-space matrix has a NaN or infinite entry (the message names the system, matrix and entry)."""


def check_finite(sys: ct.StateSpace, what: str = "system") -> None:
    """Refuse a system with a NaN or infinite entry in A, B, C or D, naming the first one.

    Every rank, stability and norm test would otherwise misreport it (an
    infinite B entry reads as a rank defect elsewhere, a NaN as a bare numpy
    error), so the builders and the synthesis check this first.

    Parameters
    ----------
    sys : control.StateSpace
        The system.
    what : str
        Its name in the message ("P", "K", "model").

    Raises
    ------
    NonFiniteModelError
        If an entry of A, B, C or D is NaN or ±∞.

    Examples
    --------
    >>> import numpy as np, control as ct
    >>> check_finite(ct.ss([[-1.0]], [[np.inf]], [[1.0]], [[0.0]]), "P")
    Traceback (most recent call last):
    ...
    qcar.science.plant.NonFiniteModelError: P: B[0, 0] is inf; every entry of a state-space matrix must be finite
    """
    for name in ("A", "B", "C", "D"):
        m = np.asarray(getattr(sys, name), dtype=float)
        bad = np.argwhere(~np.isfinite(m))
        if bad.size:
            i, j = (int(v) for v in bad[0])
            more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
            raise NonFiniteModelError(f"{what}: {name}[{i}, {j}] is {m[i, j]}{more}; every entry of a state-space "
                                      "matrix must be finite")


def _index(labels: Sequence[str], wanted: Sequence[str], what: str) -> list[int]:
    idx = []
    for name in wanted:
        if name not in labels:
            raise ValueError(f"{what}: signal {name!r} is not one of the model's {what} {list(labels)}")
        idx.append(list(labels).index(name))
    return idx


def generalized_plant(
    model: ct.StateSpace,
    *,
    performance: Sequence[str] = (models.ACCELERATION,),
    measurement: Sequence[str] = (models.DEFLECTION,),
    disturbance: Sequence[str] = (models.ROAD,),
    control: Sequence[str] = (models.FORCE,),
) -> ct.StateSpace:
    """Arrange a model as ``P: [w; u] -> [z; y]`` by signal name.

    Parameters
    ----------
    model : control.StateSpace
        A model with named inputs and outputs (see :mod:`qcar.science.models`).
    performance, measurement : sequence of str
        Output names for z and y.  The same signal may appear in both (eq.
        4.39: z_2 = y).
    disturbance, control : sequence of str
        Input names for w and u.

    Returns
    -------
    control.StateSpace
        The rearranged system; its last ``len(measurement)`` outputs and last
        ``len(control)`` inputs are the loop signals.  Signals are renamed
        ``"z:<name>"``, ``"y:<name>"``, ``"w:<name>"``, ``"u:<name>"``; states
        and sampling time are the model's.

    Raises
    ------
    ValueError
        If a signal name is not one of the model's inputs or outputs.
    NonFiniteModelError
        If a matrix of ``model`` has a NaN or infinite entry.
    """
    check_finite(model, f"model {model.name!r}")
    out_idx = _index(model.output_labels, list(performance) + list(measurement), "outputs")
    in_idx = _index(model.input_labels, list(disturbance) + list(control), "inputs")
    A, B, C, D = (np.asarray(m, dtype=float) for m in (model.A, model.B, model.C, model.D))
    outs = [f"z:{n}" for n in performance] + [f"y:{n}" for n in measurement]
    ins = [f"w:{n}" for n in disturbance] + [f"u:{n}" for n in control]
    return ct.ss(A, B[:, in_idx], C[out_idx, :], D[np.ix_(out_idx, in_idx)], _dt(model),
                 inputs=ins, outputs=outs, states=list(model.state_labels),
                 name=f"P[{model.name}]")


def _dt(sys) -> float | bool | None:
    """The sampling time of ``sys`` as python-control stores it (0: continuous)."""
    return getattr(sys, "dt", 0)


def common_dt(P, K) -> float | bool | None:
    """Sampling time of an interconnection of P and K.

    A system without states (a static gain) adopts the other's time base;
    otherwise both must agree (``None`` means "unspecified" and adopts the
    other's).

    Parameters
    ----------
    P : control.StateSpace
        The plant.
    K : control.StateSpace
        The controller.

    Returns
    -------
    float or bool or None
        The common sampling time as python-control stores it: 0 continuous,
        a positive number of seconds, ``True`` (discrete, unspecified period),
        or None (unspecified).

    Raises
    ------
    ValueError
        If both have states and their sampling times differ (e.g. a continuous
        controller closed on a discrete plant); the message names both.

    Examples
    --------
    >>> import control as ct
    >>> common_dt(ct.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.01), ct.ss([], [], [], [[2.0]]))
    0.01
    """
    dp, dk = _dt(P), _dt(K)
    if dp == dk:
        return dp
    if K.nstates == 0 or dk is None:
        return dp
    if P.nstates == 0 or dp is None:
        return dk
    raise ValueError(f"dt: the plant has sampling time {dp!r} and the controller {dk!r}; "
                     "they must be the same (0 = continuous)")


def _strip(label: str) -> str:
    return label.split(":", 1)[1] if ":" in label else label


def close_loop(P: ct.StateSpace, K: ct.StateSpace, *, nmeas: int | None = None,
               ncon: int | None = None) -> ct.StateSpace:
    """Lower LFT ``F_l(P, K)`` with positive feedback ``u = K y`` (MATLAB ``lft``).

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``.
    K : control.StateSpace
        Controller ``y -> u``.
    nmeas, ncon : int, optional
        Number of measurements and controls; default ``K.ninputs`` and
        ``K.noutputs``.

    Returns
    -------
    control.StateSpace
        ``w -> z`` with states ``[x_P; x_K]``.

    Raises
    ------
    ValueError
        If the dimensions of P and K do not match, or their sampling times
        differ (the closed loop keeps the common ``dt``; see :func:`common_dt`).
    IllPosedLoopError
        If ``I - D_K D_22`` is singular.
    NonFiniteModelError
        If a matrix of ``P`` or ``K`` has a NaN or infinite entry.

    Notes
    -----
    With ``M = (I - D_K D_22)^{-1}`` the loop solves to
    ``u = M (D_K C_2 x + C_K x_K + D_K D_21 w)``, from which the closed-loop
    matrices follow.  For D_22 = 0 this is eq. 5.13-5.14 of the thesis.
    """
    check_finite(P, "P")
    check_finite(K, "K")
    ny = K.ninputs if nmeas is None else nmeas
    nu = K.noutputs if ncon is None else ncon
    if K.ninputs != ny or K.noutputs != nu:
        raise ValueError(f"K has {K.ninputs} inputs and {K.noutputs} outputs; expected nmeas={ny}, ncon={nu}")
    if ny >= P.noutputs or nu >= P.ninputs:
        raise ValueError(f"P has {P.noutputs} outputs and {P.ninputs} inputs: too few for nmeas={ny}, ncon={nu} "
                         "plus at least one performance output and one exogenous input")
    A, B, C, D = (np.asarray(m, dtype=float) for m in (P.A, P.B, P.C, P.D))
    Ak, Bk, Ck, Dk = (np.asarray(m, dtype=float) for m in (K.A, K.B, K.C, K.D))
    nw, nz = P.ninputs - nu, P.noutputs - ny
    B1, B2 = B[:, :nw], B[:, nw:]
    C1, C2 = C[:nz], C[nz:]
    D11, D12, D21, D22 = D[:nz, :nw], D[:nz, nw:], D[nz:, :nw], D[nz:, nw:]

    I_minus = np.eye(nu) - Dk @ D22
    if np.linalg.cond(I_minus) > 1e12:
        raise IllPosedLoopError("I - D_K D_22 is singular: the loop u = K y has no unique solution")
    M = np.linalg.inv(I_minus)
    Ux, Uk, Uw = M @ Dk @ C2, M @ Ck, M @ Dk @ D21      # u = Ux x + Uk xk + Uw w
    Yx, Yk, Yw = C2 + D22 @ Ux, D22 @ Uk, D21 + D22 @ Uw  # y = Yx x + Yk xk + Yw w

    Acl = np.block([[A + B2 @ Ux, B2 @ Uk], [Bk @ Yx, Ak + Bk @ Yk]])
    Bcl = np.vstack([B1 + B2 @ Uw, Bk @ Yw])
    Ccl = np.hstack([C1 + D12 @ Ux, D12 @ Uk])
    Dcl = D11 + D12 @ Uw
    states = list(P.state_labels) + [f"K.{s}" for s in K.state_labels]
    return ct.ss(Acl, Bcl, Ccl, Dcl, common_dt(P, K),
                 inputs=[_strip(s) for s in P.input_labels[:nw]],
                 outputs=[_strip(s) for s in P.output_labels[:nz]],
                 states=states, name=f"Fl({P.name},{K.name})")


def open_loop(P: ct.StateSpace, *, nmeas: int = 1, ncon: int = 1) -> ct.StateSpace:
    """The ``w -> z`` block of P, i.e. the loop with ``u = 0``.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``.
    nmeas : int
        Number of measurements (the last outputs), dropped.
    ncon : int
        Number of controls (the last inputs), dropped.

    Returns
    -------
    control.StateSpace
        ``(A, B1, C1, D11)`` with P's states and sampling time; the ``"w:"`` and
        ``"z:"`` prefixes are stripped from the signal names.

    Raises
    ------
    NonFiniteModelError
        If a matrix of ``P`` has a NaN or infinite entry.
    """
    check_finite(P, "P")
    nw, nz = P.ninputs - ncon, P.noutputs - nmeas
    A, B, C, D = (np.asarray(m, dtype=float) for m in (P.A, P.B, P.C, P.D))
    return ct.ss(A, B[:, :nw], C[:nz], D[:nz, :nw], _dt(P),
                 inputs=[_strip(s) for s in P.input_labels[:nw]],
                 outputs=[_strip(s) for s in P.output_labels[:nz]],
                 states=list(P.state_labels), name=f"open({P.name})")


# --------------------------------------------------------------------------
# transformations that leave the H∞ problem unchanged


def bilinear_to_continuous(P: ct.StateSpace) -> ct.StateSpace:
    """Continuous image of a discrete system under ``z = (1 + s)/(1 - s)``.

    The map sends the unit circle onto the imaginary axis (``e^{jθ} ↦
    j tan(θ/2)``) and the open unit disc onto the open left half-plane, so
    stability, every H∞ norm and every lower LFT are preserved:
    ``F_l(P, K)`` maps to ``F_l(P_c, K_c)``.  This is the map
    :mod:`qcar.science.norms` uses.

    Parameters
    ----------
    P : control.StateSpace
        A discrete system (any sampling time; the map does not use it).

    Returns
    -------
    control.StateSpace
        The continuous image ``((A + I)⁻¹(A - I), √2 (A + I)⁻¹B, √2 C(A + I)⁻¹,
        D - C(A + I)⁻¹B)``, without signal names; its frequency ``tan(θ/2)``
        is dimensionless (θ = ω dt).

    Raises
    ------
    ValueError
        If ``P`` is continuous (``dt`` is 0) or A has an eigenvalue at
        z = -1 (the point the map sends to s = ∞).
    """
    dt = _dt(P)
    if not dt:
        raise ValueError(f"dt: bilinear_to_continuous needs a discrete system, got dt={dt!r}")
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (P.A, P.B, P.C, P.D))
    n = P.nstates
    if n == 0:
        return ct.ss([], [], [], D)
    E = A + np.eye(n)
    if np.min(np.abs(np.linalg.eigvals(A) + 1.0)) <= 1e-10 * (1.0 + np.linalg.norm(A, 1)):
        raise ValueError("A: the discrete system has an eigenvalue at z = -1, which the bilinear map sends to "
                         "infinity; shift the sampling or remove the Nyquist pole")
    Ei = np.linalg.inv(E)
    r2 = np.sqrt(2.0)
    return ct.ss(Ei @ (A - np.eye(n)), r2 * Ei @ B, r2 * C @ Ei, D - C @ Ei @ B)


def bilinear_to_discrete(Pc: ct.StateSpace, dt: float) -> ct.StateSpace:
    """Inverse of :func:`bilinear_to_continuous`, with sampling time ``dt``.

    Parameters
    ----------
    Pc : control.StateSpace
        A continuous system (the image of a discrete one).
    dt : float or True
        Sampling time of the result [s] (``True`` is accepted, as in
        python-control).

    Returns
    -------
    control.StateSpace
        The discrete system ``((I - A)⁻¹(I + A), √2 (I - A)⁻¹B, √2 C(I - A)⁻¹,
        D + C(I - A)⁻¹B)`` with sampling time ``dt``, without signal names.

    Raises
    ------
    ValueError
        If ``Pc`` has a pole at s = 1 (sent to z = ∞) or ``dt`` is not a
        positive number or ``True``.

    Examples
    --------
    >>> import control as ct, numpy as np
    >>> Pd = ct.ss([[0.5]], [[1.0]], [[1.0]], [[0.0]], 0.1)
    >>> back = bilinear_to_discrete(bilinear_to_continuous(Pd), 0.1)
    >>> bool(np.allclose(back.A, Pd.A) and np.allclose(back.D, Pd.D))
    True
    """
    if not (dt is True or (isinstance(dt, (int, float)) and dt > 0)):
        raise ValueError(f"dt: expected a sampling time > 0, got {dt!r}")
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (Pc.A, Pc.B, Pc.C, Pc.D))
    n = Pc.nstates
    if n == 0:
        return ct.ss([], [], [], D, dt)
    E = np.eye(n) - A
    if np.min(np.abs(np.linalg.eigvals(A) - 1.0)) <= 1e-10 * (1.0 + np.linalg.norm(A, 1)):
        raise ValueError("A: the continuous system has a pole at s = 1, which the bilinear map sends to z = ∞")
    Ei = np.linalg.inv(E)
    r2 = np.sqrt(2.0)
    return ct.ss(Ei @ (np.eye(n) + A), r2 * Ei @ B, r2 * C @ Ei, D + C @ Ei @ B, dt)


def without_d22(P: ct.StateSpace, nmeas: int, ncon: int) -> tuple[ct.StateSpace, np.ndarray]:
    """Loop shifting of D22: the plant with ``y₀ = y - D22 u`` and D22.

    A controller ``K₀`` for the returned plant becomes one for ``P`` by
    :func:`restore_d22`; the closed loops are identical.

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant ``[w; u] -> [z; y]``.
    nmeas : int
        Number of measurements (the last outputs).
    ncon : int
        Number of controls (the last inputs).

    Returns
    -------
    P0 : control.StateSpace
        P with its D22 block set to zero (names, states and sampling time kept).
    D22 : numpy.ndarray
        The removed ``nmeas × ncon`` block.
    """
    D = np.array(P.D, dtype=float)
    nz = P.noutputs - nmeas
    nw = P.ninputs - ncon
    D22 = D[nz:, nw:].copy()
    D[nz:, nw:] = 0.0
    return ct.ss(np.asarray(P.A), np.asarray(P.B), np.asarray(P.C), D, _dt(P),
                 inputs=list(P.input_labels), outputs=list(P.output_labels), states=list(P.state_labels),
                 name=P.name), D22


def restore_d22(K0: ct.StateSpace, D22: np.ndarray) -> ct.StateSpace:
    """``K = K₀ (I + D22 K₀)⁻¹``: the controller that sees y instead of ``y - D22 u``.

    From ``u = K₀ (y - D22 u)``: with ``M = (I + D_K0 D22)⁻¹``,
    ``u = M (C_K0 x_K + D_K0 y)`` and ``x_K' = A_K0 x_K + B_K0 (y - D22 u)``.

    Parameters
    ----------
    K0 : control.StateSpace
        Controller designed on the plant of :func:`without_d22`.
    D22 : numpy.ndarray
        The block :func:`without_d22` removed (``nmeas × ncon``).

    Returns
    -------
    control.StateSpace
        The controller for the original plant, with ``K0``'s sampling time;
        ``K0`` itself when D22 is zero.

    Raises
    ------
    IllPosedLoopError
        If ``I + D_K0 D22`` is singular (condition number above 1e12).
    """
    Ak, Bk, Ck, Dk = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (K0.A, K0.B, K0.C, K0.D))
    D22 = np.asarray(D22, dtype=float)
    if not np.any(D22):
        return K0
    nu = Dk.shape[0]
    E = np.eye(nu) + Dk @ D22
    if np.linalg.cond(E) > 1e12:
        raise IllPosedLoopError("I + D_K D22 is singular: the loop-shifted controller is ill-posed")
    M = np.linalg.inv(E)
    if K0.nstates == 0:
        return ct.ss([], [], [], M @ Dk, _dt(K0))
    Ak2 = Ak - Bk @ D22 @ M @ Ck
    Bk2 = Bk @ (np.eye(D22.shape[0]) - D22 @ M @ Dk)
    return ct.ss(Ak2, Bk2, M @ Ck, M @ Dk, _dt(K0))


def multi_objective_plant(G: ct.StateSpace, a_ref_m_s2: float, stroke_m: float, force_limit_N: float) -> ct.StateSpace:
    """The §6.2 comfort / rattle-space / effort problem: ``[x_r; F] → [W_k ẍ_s / a_ref; (x_s − x_u) / stroke; F / F_max; y]``.

    One copy of the model's states followed by the ISO 2631-1 W_k filter's
    (:func:`qcar.science.iso2631.wk`): ``x = [x_G; x_W]``; y is the suspension deflection.

    Parameters
    ----------
    G : control.StateSpace
        A physical model with inputs ``[ROAD, FORCE]`` and outputs including
        ``ACCELERATION`` and ``DEFLECTION`` (:func:`qcar.science.models.physical_model`).
    a_ref_m_s2 : float
        Comfort normalisation [m/s²] (weighted).
    stroke_m : float
        Rattle-space normalisation [m].
    force_limit_N : float
        Effort normalisation [N].

    Returns
    -------
    control.StateSpace
        Inputs ``["w:road_displacement_m", "u:actuator_force_N"]``, outputs
        ``["z:comfort", "z:rattle", "z:effort", "y:suspension_deflection_m"]``.

    Raises
    ------
    ValueError
        If G lacks the acceleration or deflection output.
    """
    # Imported here: scipy.signal, which iso2631 needs, changes round-off-level results of the other
    # users of this module when it is loaded with it (rank tests on singular values near 1e-16).
    from qcar.science import iso2631

    for o in (models.ACCELERATION, models.DEFLECTION):
        if o not in G.output_labels:
            raise ValueError(f"G: needs the output {o!r}, has {list(G.output_labels)}")
    W = ct.ss(iso2631.wk())
    A, B = np.asarray(G.A), np.asarray(G.B)
    ia, idf = G.output_labels.index(models.ACCELERATION), G.output_labels.index(models.DEFLECTION)
    Ca, Da = np.asarray(G.C)[ia:ia + 1], np.asarray(G.D)[ia:ia + 1]
    Cd = np.asarray(G.C)[idf:idf + 1]
    Aw, Bw, Cw, Dw = (np.asarray(m) for m in (W.A, W.B, W.C, W.D))
    n, nw = A.shape[0], Aw.shape[0]
    Abig = np.block([[A, np.zeros((n, nw))], [Bw @ Ca, Aw]])
    Bbig = np.vstack([B, Bw @ Da])
    C = np.vstack([np.hstack([Dw @ Ca, Cw]) / a_ref_m_s2,
                   np.hstack([Cd, np.zeros((1, nw))]) / stroke_m,
                   np.zeros((1, n + nw)),
                   np.hstack([Cd, np.zeros((1, nw))])])
    D = np.vstack([Dw @ Da / a_ref_m_s2, np.zeros((1, 2)), [[0.0, 1.0 / force_limit_N]], np.zeros((1, 2))])
    return ct.ss(Abig, Bbig, C, D, inputs=["w:road_displacement_m", "u:actuator_force_N"],
                 outputs=["z:comfort", "z:rattle", "z:effort", "y:suspension_deflection_m"])
