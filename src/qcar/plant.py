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
>>> from qcar import models, plant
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

from . import models


class IllPosedLoopError(ValueError):
    """The interconnection has no unique solution (I - D_K D_22 singular)."""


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
        A model with named inputs and outputs (see :mod:`qcar.models`).
    performance, measurement : sequence of str
        Output names for z and y.  The same signal may appear in both (eq.
        4.39: z_2 = y).
    disturbance, control : sequence of str
        Input names for w and u.

    Returns
    -------
    control.StateSpace
        The rearranged system; its last ``len(measurement)`` outputs and last
        ``len(control)`` inputs are the loop signals.
    """
    out_idx = _index(model.output_labels, list(performance) + list(measurement), "outputs")
    in_idx = _index(model.input_labels, list(disturbance) + list(control), "inputs")
    A, B, C, D = (np.asarray(m, dtype=float) for m in (model.A, model.B, model.C, model.D))
    outs = [f"z:{n}" for n in performance] + [f"y:{n}" for n in measurement]
    ins = [f"w:{n}" for n in disturbance] + [f"u:{n}" for n in control]
    return ct.ss(A, B[:, in_idx], C[out_idx, :], D[np.ix_(out_idx, in_idx)],
                 inputs=ins, outputs=outs, states=list(model.state_labels),
                 name=f"P[{model.name}]")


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
        If the dimensions of P and K do not match.
    IllPosedLoopError
        If ``I - D_K D_22`` is singular.

    Notes
    -----
    With ``M = (I - D_K D_22)^{-1}`` the loop solves to
    ``u = M (D_K C_2 x + C_K x_K + D_K D_21 w)``, from which the closed-loop
    matrices follow.  For D_22 = 0 this is eq. 5.13-5.14 of the thesis.
    """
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
    return ct.ss(Acl, Bcl, Ccl, Dcl,
                 inputs=[_strip(s) for s in P.input_labels[:nw]],
                 outputs=[_strip(s) for s in P.output_labels[:nz]],
                 states=states, name=f"Fl({P.name},{K.name})")


def open_loop(P: ct.StateSpace, *, nmeas: int = 1, ncon: int = 1) -> ct.StateSpace:
    """The ``w -> z`` block of P, i.e. the loop with ``u = 0``."""
    nw, nz = P.ninputs - ncon, P.noutputs - nmeas
    A, B, C, D = (np.asarray(m, dtype=float) for m in (P.A, P.B, P.C, P.D))
    return ct.ss(A, B[:, :nw], C[:nz], D[:nz, :nw],
                 inputs=[_strip(s) for s in P.input_labels[:nw]],
                 outputs=[_strip(s) for s in P.output_labels[:nz]],
                 states=list(P.state_labels), name=f"open({P.name})")
