"""The thesis's printed designs (Appendices A-C) as rounding sets.

Each appendix prints a plant and a controller to a few digits
(:mod:`qcar.science.precision`).  This module turns a design's printed blocks into one
:class:`~qcar.science.precision.RoundingSet` and a member of that set back into the
state-space objects the rest of the library uses, so that a stage can compute
a closed-loop quantity over every plant and controller that print as the
appendix does.

The N4S4 design prints the same identified model twice, alone and inside the
filtered plant; the two copies are one set of true values, so the filtered
plant's copy is tied to the model's (its duplicated entries are not free).

Examples
--------
>>> from qcar.science import printed
>>> rs = printed.rounding_set("tuned", ("controller",))
>>> rs.dim                      # 24 nonzero controller entries, none exact
24
>>> m = printed.members("tuned", rs.at(np.zeros(rs.dim)))
>>> m.controller.nstates, m.evaluation_plant.nstates
(4, 4)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import control as ct
import numpy as np
import scipy.optimize

from qcar.science import models, norms, plant, precision, printed_inputs, thesis

__all__ = ["BLOCKS", "TIES", "Members", "rounding_set", "members", "fast_peak", "closed_loop", "open_loop",
           "spectral_abscissa", "hinf_or_inf", "design_range"]

# The printed blocks of each design, by part.
BLOCKS: dict[str, dict[str, list[str]]] = {
    "mathematical": {
        "plant": [f"appendix_a.plant.{k}" for k in ("A", "Bw", "Bu", "C1", "C2", "D")],
        "controller": [f"appendix_a.controller.{k}" for k in "ABCD"],
    },
    "tuned": {
        "plant": [f"appendix_b.plant.{k}" for k in "ABCD"],
        "controller": [f"appendix_b.controller.{k}" for k in "ABCD"],
    },
    "n4s4": {
        "plant": [f"appendix_c.n4s4.{k}" for k in "ABCD"],
        "filter": [f"appendix_c.n4s4_filtered.{k}" for k in "ABCD"],
        "controller": [f"appendix_c.controller.{k}" for k in "ABCD"],
    },
}

# Entries eq. 4.24 prints as one quantity in two places (target, source, sign):
# each spring and damper acts with opposite signs on its two states' rows, and
# the performance row z repeats A's sprung-mass row (Appendix A's C1 without
# the damping terms).  The entry-wise box lets the two copies round apart; the
# tied set (``rounding_set(..., tied=True)``) keeps them one number.
TIES: dict[str, list[tuple[str, tuple[int, int], str, tuple[int, int], float]]] = {
    "mathematical": [
        ("appendix_a.plant.A", (2, 1), "appendix_a.plant.A", (2, 0), -1.0),     # k_s/m_s
        ("appendix_a.plant.A", (2, 3), "appendix_a.plant.A", (2, 2), -1.0),     # c/m_s
        ("appendix_a.plant.A", (3, 3), "appendix_a.plant.A", (3, 2), -1.0),     # c/m_u
        ("appendix_a.plant.C1", (0, 0), "appendix_a.plant.A", (2, 0), 1.0),     # z repeats A's row 3
        ("appendix_a.plant.C1", (0, 1), "appendix_a.plant.A", (2, 0), -1.0),
    ],
    "tuned": [
        ("appendix_b.plant.A", (2, 1), "appendix_b.plant.A", (2, 0), -1.0),
        ("appendix_b.plant.A", (2, 3), "appendix_b.plant.A", (2, 2), -1.0),
        ("appendix_b.plant.A", (3, 3), "appendix_b.plant.A", (3, 2), -1.0),
        ("appendix_b.plant.C", (0, 0), "appendix_b.plant.A", (2, 0), 1.0),
        ("appendix_b.plant.C", (0, 1), "appendix_b.plant.A", (2, 0), -1.0),
        ("appendix_b.plant.C", (0, 2), "appendix_b.plant.A", (2, 2), 1.0),
        ("appendix_b.plant.C", (0, 3), "appendix_b.plant.A", (2, 2), -1.0),
    ],
    "n4s4": [],      # black-box states: no structure to tie
}

_N = 4  # states of the identified model inside the filtered plant
# Entries of the filtered plant that repeat the N4S4 model (tied, not free).
_TIED = {
    "appendix_c.n4s4_filtered.A": [(i, j) for i in range(_N) for j in range(_N)],
    "appendix_c.n4s4_filtered.B": [(i, j) for i in range(_N) for j in range(2)],
    "appendix_c.n4s4_filtered.C": [(1, j) for j in range(_N)],
}


def rounding_set(key: str, parts: Sequence[str] = ("plant", "controller"), *,
                 tied: bool = False) -> precision.RoundingSet:
    """The rounding set of some parts of a design.

    Parameters
    ----------
    key : str
        A key of :data:`qcar.science.models.DESIGNS` (``"mathematical"``, ``"tuned"``, ``"n4s4"``).
    parts : sequence of str
        Which printed parts vary: ``"plant"``, ``"controller"`` and, for N4S4,
        ``"filter"`` (the weight's entries of the filtered plant).  Parts not
        named stay at their printed values.
    tied : bool
        Keep the entries eq. 4.24 prints as one quantity tied (:data:`TIES`);
        the tied set is a subset of the entry-wise one.

    Returns
    -------
    qcar.science.precision.RoundingSet
        One coordinate per free entry of the varying parts.

    Raises
    ------
    KeyError
        For an unknown design or part (the message lists the known ones).
    """
    if key not in BLOCKS:
        raise KeyError(f"design {key!r}: expected one of {sorted(BLOCKS)}")
    blocks = printed_inputs.blocks(p for paths in BLOCKS[key].values() for p in paths)
    for part, paths in BLOCKS[key].items():
        for path in paths:
            texts, fmt, exact = blocks[path]
            # Parts that do not vary are exact throughout; the N4S4 copies inside the filtered plant follow the model.
            exact = (list(exact) + list(_TIED.get(path, [])) if part in parts
                     else list(np.ndindex(np.array(texts, dtype=object).shape)))
            blocks[path] = (texts, fmt, exact)
    unknown = set(parts) - set(BLOCKS[key])
    if unknown:
        raise KeyError(f"design {key!r} has no part(s) {sorted(unknown)}; parts: {sorted(BLOCKS[key])}")
    ties = TIES[key] if tied and "plant" in parts else []
    return precision.RoundingSet(blocks, ties)


@dataclass(frozen=True)
class Members:
    """One member of a design's rounding set as state-space objects (see :class:`qcar.science.models.Design`).

    Parameters
    ----------
    design_plant : control.StateSpace
        The plant the controller was designed on (for N4S4 the filtered plant).
    evaluation_plant : control.StateSpace
        The plant the thesis evaluates the loop on (for N4S4 the unfiltered
        model; otherwise the design plant itself).
    controller : control.StateSpace
        The controller ``DEFLECTION -> FORCE`` (``u = K y``).
    """

    design_plant: ct.StateSpace
    evaluation_plant: ct.StateSpace
    controller: ct.StateSpace


def _ss(m: dict[str, np.ndarray], pre: str, **kw) -> ct.StateSpace:
    return ct.ss(m[pre + ".A"], m[pre + ".B"], m[pre + ".C"], m[pre + ".D"], **kw)


def members(key: str, m: dict[str, np.ndarray]) -> Members:
    """The plants and controller of a member ``m`` of :func:`rounding_set` (labels as :mod:`qcar.science.models`).

    For N4S4 the identified model's copy inside the filtered plant is replaced
    by the member's model, so the two stay one set of values.

    Parameters
    ----------
    key : str
        The design: ``"mathematical"``, ``"tuned"`` or ``"n4s4"``.
    m : dict of str to numpy.ndarray
        A member, as :meth:`qcar.science.precision.RoundingSet.at` returns it
        (every block of the design, by transcription key path).

    Returns
    -------
    Members
        The design plant, evaluation plant and controller, continuous, with
        the signal names of :mod:`qcar.science.models`.

    Raises
    ------
    KeyError
        For an unknown design, or a member without one of its blocks.

    Examples
    --------
    >>> rs = rounding_set("mathematical", ("controller",))
    >>> members("mathematical", rs.at(np.zeros(rs.dim))).design_plant.input_labels
    ['road_displacement_m', 'actuator_force_N']
    """
    io = {"inputs": [models.ROAD, models.FORCE], "outputs": [models.ACCELERATION, models.DEFLECTION]}
    kio = {"inputs": [models.DEFLECTION], "outputs": [models.FORCE]}
    if key == "mathematical":
        pre = "appendix_a.plant."
        G = ct.ss(m[pre + "A"], np.hstack([m[pre + "Bw"], m[pre + "Bu"]]),
                  np.vstack([m[pre + "C1"], m[pre + "C2"]]), m[pre + "D"], states=list(models.STATES), **io)
        return Members(G, G, _ss(m, "appendix_a.controller", **kio))
    if key == "tuned":
        G = _ss(m, "appendix_b.plant", states=list(models.STATES), **io)
        return Members(G, G, _ss(m, "appendix_b.controller", **kio))
    if key == "n4s4":
        G = _ss(m, "appendix_c.n4s4", **io)
        f = "appendix_c.n4s4_filtered."
        A, B, C = m[f + "A"].copy(), m[f + "B"].copy(), m[f + "C"].copy()
        A[:_N, :_N], B[:_N], C[1, :_N] = G.A, G.B, G.C[1]
        Gf = ct.ss(A, B, C, m[f + "D"], inputs=io["inputs"],
                   outputs=[models.FILTERED_ACCELERATION, models.DEFLECTION])
        return Members(Gf, G, _ss(m, "appendix_c.controller", **kio))
    raise KeyError(f"design {key!r}: expected one of {sorted(BLOCKS)}")


def closed_loop(plant_model: ct.StateSpace, K: ct.StateSpace, *, both_outputs: bool = False) -> ct.StateSpace:
    """Road → performance output (``both_outputs``: → [z; y]) with ``u = K y`` (:func:`qcar.science.plant.close_loop`).

    Parameters
    ----------
    plant_model : control.StateSpace
        A design or evaluation plant of :class:`Members` (inputs ``[ROAD,
        FORCE]``, performance output first, deflection second).
    both_outputs : bool
        Keep both outputs ``[z; y]`` instead of the performance output only.
    K : control.StateSpace
        The controller.

    Returns
    -------
    control.StateSpace
        The closed loop, input ``ROAD``.

    Raises
    ------
    ValueError
        If the plant lacks the road or force input or the deflection output, or ``K`` is not SISO.
    IllPosedLoopError
        If the loop is ill-posed.
    """
    # The arithmetic of plant.close_loop(plant.generalized_plant(...), K), in the same order on the
    # same arrays, without building the generalized plant: a rounding-set search closes the loop of
    # tens of thousands of members, and a StateSpace object costs more than the products.
    perf, A, B, C, D = _generalized(plant_model, both_outputs)
    if K.ninputs != 1 or K.noutputs != 1:
        raise ValueError(f"K has {K.ninputs} inputs and {K.noutputs} outputs; expected nmeas=1, ncon=1")
    Ak, Bk, Ck, Dk = (np.asarray(m, dtype=float) for m in (K.A, K.B, K.C, K.D))
    nz = len(perf)
    B1, B2 = B[:, :1], B[:, 1:]
    C1, C2 = C[:nz], C[nz:]
    D11, D12, D21, D22 = D[:nz, :1], D[:nz, 1:], D[nz:, :1], D[nz:, 1:]
    I_minus = np.eye(1) - Dk @ D22
    if np.linalg.cond(I_minus) > 1e12:
        raise plant.IllPosedLoopError("I - D_K D_22 is singular: the loop u = K y has no unique solution")
    M = np.linalg.inv(I_minus)
    Ux, Uk, Uw = M @ Dk @ C2, M @ Ck, M @ Dk @ D21      # u = Ux x + Uk xk + Uw w
    Yx, Yk, Yw = C2 + D22 @ Ux, D22 @ Uk, D21 + D22 @ Uw  # y = Yx x + Yk xk + Yw w
    Acl = np.block([[A + B2 @ Ux, B2 @ Uk], [Bk @ Yx, Ak + Bk @ Yk]])
    Bcl = np.vstack([B1 + B2 @ Uw, Bk @ Yw])
    Ccl = np.hstack([C1 + D12 @ Ux, D12 @ Uk])
    Dcl = D11 + D12 @ Uw
    states = list(plant_model.state_labels) + [f"K.{s}" for s in K.state_labels]
    return ct.ss(Acl, Bcl, Ccl, Dcl, plant.common_dt(plant_model, K), inputs=[models.ROAD], outputs=perf,
                 states=states, name=f"Fl(P[{plant_model.name}],{K.name})")


def _generalized(plant_model: ct.StateSpace, both_outputs: bool) -> tuple[list[str], np.ndarray, np.ndarray,
                                                                          np.ndarray, np.ndarray]:
    """The performance outputs and the matrices of ``plant.generalized_plant(plant_model, performance=...)``.

    Parameters
    ----------
    plant_model : control.StateSpace
        A plant of :class:`Members`.
    both_outputs : bool
        Performance outputs [z; y] instead of z alone.

    Returns
    -------
    perf : list of str
        The performance output names.
    A, B, C, D : numpy.ndarray
        The generalized plant's matrices, inputs [ROAD, FORCE], outputs perf + [DEFLECTION].

    Raises
    ------
    ValueError
        If the plant lacks one of those inputs or outputs.
    """
    outs, ins = list(plant_model.output_labels), list(plant_model.input_labels)
    perf = outs if both_outputs else [outs[0]]
    for what, labels, wanted in (("outputs", outs, perf + [models.DEFLECTION]),
                                 ("inputs", ins, [models.ROAD, models.FORCE])):
        for name in wanted:
            if name not in labels:
                raise ValueError(f"{what}: signal {name!r} is not one of the model's {what} {labels}")
    out_idx = [outs.index(n) for n in perf + [models.DEFLECTION]]
    in_idx = [ins.index(models.ROAD), ins.index(models.FORCE)]
    A, B, C, D = (np.asarray(m, dtype=float) for m in (plant_model.A, plant_model.B, plant_model.C, plant_model.D))
    return perf, A, B[:, in_idx], C[out_idx, :], D[np.ix_(out_idx, in_idx)]


def open_loop(plant_model: ct.StateSpace, *, both_outputs: bool = False) -> ct.StateSpace:
    """Road → performance output (``both_outputs``: → [z; y]) with ``u = 0``.

    Parameters
    ----------
    plant_model : control.StateSpace
        A design or evaluation plant of :class:`Members` (inputs ``[ROAD,
        FORCE]``, performance output first, deflection second).
    both_outputs : bool
        Keep both outputs ``[z; y]`` instead of the performance output only.

    Returns
    -------
    control.StateSpace
        The plant's road channel(s).

    Raises
    ------
    ValueError
        If the plant lacks the road or force input or the deflection output.
    """
    # plant.open_loop(plant.generalized_plant(...)) without building the generalized plant.
    perf, A, B, C, D = _generalized(plant_model, both_outputs)
    nz = len(perf)
    return ct.ss(A, B[:, :1], C[:nz], D[:nz, :1], getattr(plant_model, "dt", 0), inputs=[models.ROAD], outputs=perf,
                 states=list(plant_model.state_labels), name=f"open(P[{plant_model.name}])")


def fast_peak(sys: ct.StateSpace, *, n_grid: int = 300) -> float:
    """Peak of σ_max(G(jω)) of a continuous system, for searching a rounding set.

    A modal frequency response on a logarithmic grid seeded at every pole's
    frequency, refined at the best sample by a bounded scalar search.  It
    trades the certified accuracy of :func:`qcar.science.norms.hinf_norm` for speed
    (about 100 times faster); stages re-evaluate the members it picks as
    extremes with the two checked methods of :mod:`qcar.science.verify`.
    No stability check: for an unstable system it is the L∞ peak.

    Parameters
    ----------
    sys : control.StateSpace
        A continuous-time system.
    n_grid : int
        Number of logarithmic grid frequencies, from 1e-3 rad/s to ten times
        the largest pole magnitude.

    Returns
    -------
    float
        The largest σ_max found (at least σ_max(D)), a lower estimate of the
        peak.

    Examples
    --------
    >>> round(fast_peak(ct.ss(ct.tf([100], [1, 2, 100]))), 6)   # ζ = 0.1: 1/(2ζ sqrt(1-ζ²))
    5.025189
    """
    A, B, C, D = (np.asarray(x, dtype=float) for x in (sys.A, sys.B, sys.C, sys.D))
    lam, V = np.linalg.eig(A)
    if np.linalg.cond(V) > 1e10:        # nearly defective: modal form is unreliable
        return norms.peak_gain(sys, method="grid", rtol=1e-8).value
    Ct, Bt = C @ V, np.linalg.solve(V, B)

    def mag(w: float | np.ndarray) -> np.ndarray:
        w = np.atleast_1d(np.asarray(w, dtype=float))
        G = np.einsum("ik,wk,kj->wij", Ct, 1.0 / (1j * w[:, None] - lam[None, :]), Bt) + D[None]
        if G.shape[1] == 1 or G.shape[2] == 1:
            return np.sqrt(np.sum(np.abs(G) ** 2, axis=(1, 2)))
        return np.linalg.svd(G, compute_uv=False)[:, 0]

    scale = np.abs(lam)
    top = max(float(np.max(scale)) * 10, 1.0)
    w = np.unique(np.concatenate([np.logspace(-3, np.log10(top), n_grid), scale[scale > 0], np.abs(lam.imag)]))
    g = mag(w)
    i = int(np.argmax(g))
    best = float(g[i])
    lo, hi = w[max(i - 1, 0)], w[min(i + 1, w.size - 1)]
    if hi > lo:
        res = scipy.optimize.minimize_scalar(lambda x: -float(mag(x)[0]), bounds=(lo, hi), method="bounded",
                                             options={"xatol": 1e-9 * hi})
        best = max(best, -float(res.fun))
    return max(best, float(np.linalg.norm(D, 2)))


def spectral_abscissa(sys: ct.StateSpace) -> float:
    """Largest real part of the poles (< 0 iff a continuous system is stable).

    Parameters
    ----------
    sys : control.StateSpace
        A continuous-time system.

    Returns
    -------
    float
        max Re λ(A) [rad/s].
    """
    return float(np.max(np.linalg.eigvals(np.asarray(sys.A, dtype=float)).real))


def hinf_or_inf(sys: ct.StateSpace) -> float:
    """:func:`fast_peak` for a stable system, ``math.inf`` otherwise (the H∞ norm).

    Parameters
    ----------
    sys : control.StateSpace
        A continuous-time system.

    Returns
    -------
    float
        The estimated H∞ norm, or ``math.inf`` when a pole has Re λ ≥ 0.
    """
    return fast_peak(sys) if spectral_abscissa(sys) < 0 else math.inf


def design_range(key: str, parts: Sequence[str], fn, *, verify=None, seed: int = 0, tied: bool = False,
                 ends: list | None = None, **search) -> dict:
    """Range of ``fn(members)`` over the rounding set of some parts of a design.

    Parameters
    ----------
    key : str
        The design (see :func:`rounding_set`).
    parts : sequence of str
        The printed parts that vary.
    fn : callable
        ``Members -> float`` for the search (fast; ``math.inf`` allowed).
    verify : callable, optional
        ``Members -> float``, a slower checked evaluation; the range ends are
        re-evaluated with it at the members the search found (finite ends only).
    seed : int
        Seed of the search's sampling.
    tied : bool
        Search the tied set (see :func:`rounding_set`).
    ends : list, optional
        If given, the :class:`Members` at the lower and the upper end are
        appended to it (to evaluate another quantity there).
    **search
        Passed to :func:`qcar.science.precision.value_range`.

    Returns
    -------
    dict
        :meth:`qcar.science.precision.Range.as_result` plus ``parts`` and ``dim``;
        with ``verify``, ``value`` and ``range`` are the checked values and
        ``search_range`` the search's own ends.

    Raises
    ------
    KeyError
        For an unknown design or part.
    PrecisionError
        From :func:`qcar.science.precision.value_range` (``fn`` returned NaN,
        or no member gave a finite value with ``finite_only``).
    """
    rs = rounding_set(key, parts, tied=tied)
    r = precision.value_range(lambda m: fn(members(key, m)), rs, seed=seed, **search)
    out = r.as_result()
    if verify is not None:
        checked = []
        for end, u in ((r.lo, r.lo_at), (r.hi, r.hi_at)):
            checked.append(float(verify(members(key, rs.at(u)))) if math.isfinite(end) else end)
        out["value"] = float(verify(members(key, rs.at(np.zeros(rs.dim))))) if math.isfinite(r.nominal) else r.nominal
        if r.finite_only and not math.isfinite(out["value"]):
            out["range"] = checked                   # the nominal member is one of the infinite ones
        else:
            out["range"] = [min(checked[0], out["value"]), max(checked[1], out["value"])]
        out["search_range"] = [r.lo, r.hi]
    out["parts"] = list(parts)
    out["dim"] = rs.dim
    if ends is not None:
        ends.extend([members(key, rs.at(r.lo_at)), members(key, rs.at(r.hi_at))])
    return out
