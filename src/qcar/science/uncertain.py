"""The physical quarter-car model with real parametric uncertainty, as a linear fractional transformation.

Each uncertain parameter is ``p = p₀ (1 + r δ)`` with a relative radius r and
a normalised real δ ∈ [−1, 1].  The model is pulled apart at the parameters
(Zhou, Doyle & Glover 1996, §10.2; Skogestad & Postlethwaite 2005, §7.4) so
that ``w = Δ z`` with ``Δ = diag(δ)`` closes the uncertainty channels:

* stiffness and damping, ``f = p₀ q + w`` with ``z = p₀ r q`` (q the spring's
  deflection or the damper's velocity);
* a mass, ``m₀ a = N + w`` with ``z = −r (N + w)`` (N the net force), which
  gives exactly ``a = N / (m₀(1 + rδ))`` without inverting the mass.

Closing the channels with Δ gives :func:`qcar.science.models.physical_model`
of the perturbed parameters exactly; the tests check this matrix by matrix.

Examples
--------
>>> from qcar.science import models, uncertain
>>> u = uncertain.ParametricUncertainty(models.QuarterCarParams.tuned(), {"k_s": 0.2, "m_s": 0.1})
>>> P = uncertain.lft_model(u)
>>> P.input_labels[:2], P.output_labels[:2]
(['w:m_s', 'w:k_s'], ['z:m_s', 'z:k_s'])
>>> u.perturbed({"k_s": 1.0, "m_s": -1.0})
QuarterCarParams(m_s=18.0, m_u=10, k_s=120.0, k_t=100, c=20)
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Mapping, Sequence

import control as ct
import numpy as np

from qcar.science import models
from qcar.science.mu import Structure

__all__ = ["PARAMETERS", "MASSES", "ParametricUncertainty", "lft_model", "close_upper", "uncertain_loop"]

PARAMETERS = ("m_s", "m_u", "k_s", "k_t", "c")
MASSES = ("m_s", "m_u")


@dataclass(frozen=True)
class ParametricUncertainty:
    """Nominal parameters and each uncertain parameter's relative radius.

    Parameters
    ----------
    nominal : QuarterCarParams
        p₀.
    radii : mapping of str to float
        ``{name: r}`` for the uncertain parameters (names of :data:`PARAMETERS`),
        ``p = p₀(1 + r δ)``; a mass needs r < 1 so that it stays positive.
    sources : mapping of str to str
        Where each radius comes from (free text, kept with the result).

    Raises
    ------
    ValueError
        If a name is not a parameter, a radius is not finite and ≥ 0, a mass radius is ≥ 1,
        or the nominal value of an uncertain parameter is 0 (a relative radius means nothing).
    """

    nominal: models.QuarterCarParams
    radii: Mapping[str, float]
    sources: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name, r in self.radii.items():
            if name not in PARAMETERS:
                raise ValueError(f"radii: {name!r} is not a parameter; expected one of {list(PARAMETERS)}")
            if not isinstance(r, (int, float, np.floating)) or not np.isfinite(r) or r < 0:
                raise ValueError(f"radii.{name} must be a finite number >= 0, got {r!r}")
            if name in MASSES and r >= 1:
                raise ValueError(f"radii.{name} must be < 1 so that the mass stays positive, got {r!r}")
            if getattr(self.nominal, name) == 0:
                raise ValueError(f"radii.{name}: the nominal value is 0, so a relative radius is meaningless")
        # Canonical order, so that Δ's diagonal does not depend on how the mapping was written.
        object.__setattr__(self, "radii", {n: float(self.radii[n]) for n in PARAMETERS if n in self.radii})

    @property
    def names(self) -> list[str]:
        """The uncertain parameters, in Δ's order."""
        return list(self.radii)

    def structure(self) -> Structure:
        """One real scalar block per uncertain parameter.

        Returns
        -------
        Structure
            The structure of Δ.
        """
        return Structure.of(*[("real", 1)] * len(self.radii))

    def perturbed(self, delta: Mapping[str, float] | Sequence[float]) -> models.QuarterCarParams:
        """The parameters at a normalised perturbation.

        Parameters
        ----------
        delta : mapping of str to float, or sequence of float
            δ per uncertain parameter (by name, or in :attr:`names` order).

        Returns
        -------
        QuarterCarParams
            ``p₀(1 + r δ)`` for the uncertain parameters, p₀ for the others.

        Raises
        ------
        ValueError
            If a name is not uncertain here, or the sequence has the wrong length.
        """
        if not isinstance(delta, Mapping):
            delta = list(delta)
            if len(delta) != len(self.radii):
                raise ValueError(f"delta: expected {len(self.radii)} values ({self.names}), got {len(delta)}")
            delta = dict(zip(self.names, delta))
        changes = {}
        for name, d in delta.items():
            if name not in self.radii:
                raise ValueError(f"delta: {name!r} is not uncertain here; the uncertain parameters are {self.names}")
            changes[name] = getattr(self.nominal, name) * (1.0 + self.radii[name] * float(d))
        return self.nominal.replace(**changes)


def lft_model(u: ParametricUncertainty, *, outputs: Sequence[str] = (models.ACCELERATION, models.DEFLECTION),
              dissipation: bool = True) -> ct.StateSpace:
    """The physical model pulled apart at its uncertain parameters.

    Parameters
    ----------
    u : ParametricUncertainty
        Nominal parameters and radii.
    outputs : sequence of str
        Model outputs after the uncertainty channels (as :func:`qcar.science.models.physical_model`:
        ``ACCELERATION``, ``DEFLECTION``, ``BODY_DISPLACEMENT``, ``UNSPRUNG_DISPLACEMENT``).
    dissipation : bool
        Include the damper (its uncertainty needs it).

    Returns
    -------
    control.StateSpace
        Inputs ``["w:<p>" …, ROAD, FORCE]``, outputs ``["z:<p>" …, *outputs]``,
        states ``[x_s, x_u, v_s, v_u]``; SI units as the physical model.

    Raises
    ------
    ValueError
        If an output is unknown, or the damping is uncertain without dissipation.
    """
    p = u.nominal
    names = u.names
    if "c" in names and not dissipation:
        raise ValueError("radii.c: the damping is uncertain but dissipation=False removes the damper")
    k = len(names)
    nv = 4 + k + 2  # [x_s, x_u, v_s, v_u, w..., road, force]
    W = {n: 4 + i for i, n in enumerate(names)}
    ROAD, FORCE = 4 + k, 5 + k

    def e(i: int) -> np.ndarray:
        v = np.zeros(nv)
        v[i] = 1.0
        return v

    zero = np.zeros(nv)
    deflection = e(0) - e(1)
    rate = e(2) - e(3)
    tyre = e(1) - e(ROAD)
    c0 = p.c if dissipation else 0.0
    z: dict[str, np.ndarray] = {}

    def element(name: str, value: float, q: np.ndarray) -> np.ndarray:
        if name in W:
            z[name] = value * u.radii[name] * q
            return value * q + e(W[name])
        return value * q

    f_s = element("k_s", p.k_s, deflection) + (element("c", c0, rate) if dissipation else zero)
    f_t = element("k_t", p.k_t, tyre)
    net_s = -f_s + e(FORCE)
    net_u = f_s - f_t - e(FORCE)

    def accel(name: str, m: float, net: np.ndarray) -> np.ndarray:
        if name in W:
            total = net + e(W[name])
            z[name] = -u.radii[name] * total
            return total / m
        return net / m

    a_s = accel("m_s", p.m_s, net_s)
    a_u = accel("m_u", p.m_u, net_u)
    state_rows = np.vstack([e(2), e(3), a_s, a_u])
    known = {models.ACCELERATION: a_s, models.DEFLECTION: deflection,
             models.BODY_DISPLACEMENT: e(0), models.UNSPRUNG_DISPLACEMENT: e(1)}
    out_rows = []
    for o in outputs:
        if o not in known:
            raise ValueError(f"outputs: unknown output {o!r}; expected one of {list(known)}")
        out_rows.append(known[o])
    out = np.vstack([z[n] for n in names] + out_rows)
    inputs = [f"w:{n}" for n in names] + [models.ROAD, models.FORCE]
    A, B = state_rows[:, :4], state_rows[:, 4:]
    C, D = out[:, :4], out[:, 4:]
    return ct.ss(A, B, C, D, inputs=inputs, outputs=[f"z:{n}" for n in names] + list(outputs),
                 states=list(models.STATES), name="physical model, uncertain")


def close_upper(P: ct.StateSpace, delta: np.ndarray, nw: int) -> ct.StateSpace:
    """Upper LFT ``F_u(P, Δ)``: close the first ``nw`` inputs with ``w = Δ z`` from the first ``nw`` outputs.

    Parameters
    ----------
    P : control.StateSpace
        A system whose first ``nw`` inputs and outputs are the uncertainty channels.
    delta : array_like
        Δ (nw × nw), or its diagonal.
    nw : int
        Number of uncertainty channels.

    Returns
    -------
    control.StateSpace
        The remaining inputs to the remaining outputs, with P's labels.

    Raises
    ------
    ValueError
        If ``I − D₁₁Δ`` is singular (the perturbation is not admissible).
    """
    Dl = np.asarray(delta, dtype=float)
    Dl = np.diag(Dl) if Dl.ndim == 1 else Dl
    A, B, C, D = (np.asarray(m, dtype=float) for m in (P.A, P.B, P.C, P.D))
    B1, B2, C1, C2 = B[:, :nw], B[:, nw:], C[:nw], C[nw:]
    D11, D12, D21, D22 = D[:nw, :nw], D[:nw, nw:], D[nw:, :nw], D[nw:, nw:]
    K = np.eye(nw) - D11 @ Dl
    if np.linalg.cond(K) > 1e12:
        raise ValueError("close_upper: I − D11 Δ is singular; the perturbation is outside the admissible set")
    L = Dl @ np.linalg.inv(K)  # w = L (C1 x + D12 v)
    return ct.ss(A + B1 @ L @ C1, B2 + B1 @ L @ D12, C2 + D21 @ L @ C1, D22 + D21 @ L @ D12,
                 inputs=list(P.input_labels[nw:]), outputs=list(P.output_labels[nw:]),
                 states=list(P.state_labels))


def uncertain_loop(u: ParametricUncertainty, K: ct.StateSpace, *, measurement: str = models.DEFLECTION,
                   performance: Sequence[str] = (models.ACCELERATION,)) -> ct.StateSpace:
    """The closed loop with the uncertainty channels left open: ``[w; road] → [z; performance]``.

    Parameters
    ----------
    u : ParametricUncertainty
        Nominal parameters and radii.
    K : control.StateSpace
        Controller ``measurement → force`` (positive feedback ``u = K y``, as
        :func:`qcar.science.plant.close_loop`).
    measurement : str
        The signal the controller reads.
    performance : sequence of str
        Outputs kept after the uncertainty channels.

    Returns
    -------
    control.StateSpace
        Inputs ``["w:<p>" …, ROAD]``, outputs ``["z:<p>" …, *performance]``; the
        block from w to z is the M of robust stability.

    Raises
    ------
    ValueError
        If K is not single-input single-output or is discrete-time.
    """
    from qcar.science import plant

    if K.ninputs != 1 or K.noutputs != 1:
        raise ValueError(f"K must map one measurement to the force, got {K.ninputs} inputs and {K.noutputs} outputs")
    if K.dt not in (0, None):
        raise ValueError(f"K must be continuous-time, got dt={K.dt!r}")
    P = lft_model(u, outputs=list(dict.fromkeys(list(performance) + [measurement])))
    Pg = plant.generalized_plant(P, performance=[f"z:{n}" for n in u.names] + list(performance),
                                 measurement=[measurement],
                                 disturbance=[f"w:{n}" for n in u.names] + [models.ROAD],
                                 control=[models.FORCE])
    return plant.close_loop(Pg, K)
