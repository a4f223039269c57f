"""Rounding sets of printed thesis inputs other than the appendix designs, and ranges over them.

:mod:`qcar.science.printed` turns the Appendix A-C designs into rounding sets; the
consistency stages also compute from numbers typed in the text: the §4.3.2
tuned parameters (``m_s = 20`` kg ... ``c = 20`` N s/m, each standing for half
a unit in its last digit under the literal reading), the coefficients of
eq. 4.46-4.49 and Table 4.1's ratios.  This module

* builds a :class:`~qcar.science.precision.RoundingSet` from any transcription paths
  (:func:`rounding_set`), a scalar entry becoming a one-element block;
* turns a member back into :class:`~qcar.science.models.QuarterCarParams`
  (:func:`tuned_params`);
* bounds every element of an array-valued quantity (:func:`array_range`), the
  elements sharing one memoised evaluation per member;
* bounds a pair of quantities computed from the *same* inputs, e.g. a formula
  as printed and the eigenvalue it should equal (:func:`paired_range`): the
  two are correlated, so what decides is their ratio over the one set, and the
  result nodes are built so that the ledger's set comparison gives the verdict
  the ratio gives.

Examples
--------
>>> from qcar.science import printed_inputs as pi
>>> rs = pi.rounding_set(pi.TUNED_PARAMETERS.values())
>>> rs.dim
5
>>> r = pi.array_range(lambda m: [-pi.tuned_params(m).c / pi.tuned_params(m).m_s], rs)
>>> [round(x, 6) for x in (r["range"][0][0], r["range"][1][0])]   # -20.5/19.5, -19.5/20.5
[-1.051282, -0.95122]
"""

from __future__ import annotations

import math
from typing import Any, Callable, Iterable, Mapping

import numpy as np

from qcar.science import models, precision, thesis

__all__ = ["TUNED_PARAMETERS", "ROUNDOFF_RTOL", "blocks", "rounding_set", "tuned_params", "array_range",
           "paired_range", "dominant_text", "spread_text"]

# Field of QuarterCarParams -> its entry in the transcription (§4.3.2).
TUNED_PARAMETERS: dict[str, str] = {
    "m_s": "tuned_parameters.m_s_kg",
    "m_u": "tuned_parameters.m_u_kg",
    "k_s": "tuned_parameters.k_s_N_m",
    "k_t": "tuned_parameters.k_t_N_m",
    "c": "tuned_parameters.c_N_s_m",
}

# Two numerical methods for one exact quantity (a closed form and an eigenvalue
# solver) agree to round-off, not exactly; below this relative difference a
# ratio counts as 1.  It is a property of floating point, not of the print.
ROUNDOFF_RTOL = 1e-9


def blocks(paths: Iterable[str]) -> dict[str, tuple[Any, str, list]]:
    """The :class:`~qcar.science.precision.RoundingSet` blocks of some transcription paths.

    A scalar entry (``"20"``) becomes a one-element block (``["20"]``), so its
    member value is ``m[path][0]``.

    Parameters
    ----------
    paths : iterable of str
        Transcription key paths of numbers or arrays of numbers (e.g.
        ``"appendix_b.plant.A"``, ``"tuned_parameters.m_s_kg"``).

    Returns
    -------
    dict of str to (list, str, list)
        Per path: the printed texts, the printed format
        (:func:`qcar.science.thesis.printed_format`) and the exact entries
        (:func:`qcar.science.thesis.exact_entries`).

    Raises
    ------
    PrecisionError
        If a path holds a block of entries rather than a number or an array.
    ThesisKeyError
        If a path does not exist in the transcription.
    """
    out: dict[str, tuple[Any, str, list]] = {}
    for p in paths:
        texts = thesis.printed(p)
        if isinstance(texts, dict):
            raise precision.PrecisionError(f"{p}: is a block of entries, not a number or an array of numbers")
        if not isinstance(texts, list):
            texts = [texts]
        out[p] = (texts, thesis.printed_format(p), thesis.exact_entries(p))
    return out


def rounding_set(paths: Iterable[str]) -> precision.RoundingSet:
    """The rounding set of the printed numbers at some transcription paths.

    Parameters
    ----------
    paths : iterable of str
        Transcription key paths of numbers or arrays of numbers (e.g.
        ``"appendix_b.plant.A"``, ``"tuned_parameters.m_s_kg"``).

    Returns
    -------
    qcar.science.precision.RoundingSet
        One block per path, no ties.

    Examples
    --------
    >>> rs = rounding_set(TUNED_PARAMETERS.values())
    >>> tuned_params(rs.at(np.zeros(rs.dim)))
    QuarterCarParams(m_s=20.0, m_u=10.0, k_s=100.0, k_t=100.0, c=20.0)
    """
    return precision.RoundingSet(blocks(paths))


def tuned_params(member: Mapping[str, np.ndarray]) -> models.QuarterCarParams:
    """The :class:`~qcar.science.models.QuarterCarParams` of a member holding the §4.3.2 entries.

    Parameters
    ----------
    member : mapping of str to numpy.ndarray
        A member of a rounding set built from (at least) the paths of
        :data:`TUNED_PARAMETERS`.

    Returns
    -------
    QuarterCarParams
        Masses [kg], stiffnesses [N/m] and damping [N s/m] of the member.

    Raises
    ------
    KeyError
        If the member lacks one of the §4.3.2 entries.
    ValueError
        If a value is not a valid parameter (see :class:`~qcar.science.models.QuarterCarParams`).
    """
    missing = [p for p in TUNED_PARAMETERS.values() if p not in member]
    if missing:
        raise KeyError(f"member has no §4.3.2 parameter(s) {missing}; build the set from TUNED_PARAMETERS")
    return models.QuarterCarParams(**{k: float(np.ravel(member[p])[0]) for k, p in TUNED_PARAMETERS.items()})


def _memoised(fn: Callable[[dict[str, np.ndarray]], Any]) -> Callable[[dict[str, np.ndarray]], np.ndarray]:
    cache: dict[bytes, np.ndarray] = {}

    def wrapped(member: dict[str, np.ndarray]) -> np.ndarray:
        key = b"".join(np.ascontiguousarray(member[k], dtype=float).tobytes() for k in sorted(member))
        if key not in cache:
            cache[key] = np.asarray(fn(member), dtype=float)
        return cache[key]

    wrapped.cache = cache  # type: ignore[attr-defined]
    return wrapped


def array_range(fn: Callable[[dict[str, np.ndarray]], Any], rset: precision.RoundingSet, *,
                seed: int = 0, **search) -> dict[str, Any]:
    """Element-wise range of an array-valued quantity over a rounding set.

    Each element is bounded by :func:`qcar.science.precision.value_range` with the same
    seed, so the elements' searches share their sample points and one
    memoised evaluation of ``fn`` serves them all.

    Parameters
    ----------
    fn : callable
        Member -> array (any shape, the same at every member).
    rset : qcar.science.precision.RoundingSet
        The set.
    seed : int
        Seed of the searches.
    **search
        Passed to :func:`qcar.science.precision.value_range` (budgets).

    Returns
    -------
    dict
        ``value`` (the array at the printed digits), ``range`` = ``[lo, hi]``
        (arrays of the same shape), ``dominant_entries`` (per element, the two
        entries with the largest first-order share of its spread as
        ``{"entry", "share"}``, an empty list where the element does not
        vary), ``n_evaluations`` (distinct members evaluated).
    """
    f = _memoised(fn)
    nominal = f(rset.at(np.zeros(rset.dim)))
    lo, hi = np.empty(nominal.shape), np.empty(nominal.shape)
    dominant = np.empty(nominal.shape, dtype=object)
    for ix in np.ndindex(nominal.shape):
        r = precision.value_range(lambda m, ix=ix: float(f(m)[ix]), rset, seed=seed, **search)
        lo[ix], hi[ix] = r.lo, r.hi
        dominant[ix] = [{"entry": n, "share": sh} for n, sh in r.dominant[:2]]
    return {"value": nominal.tolist(), "range": [lo.tolist(), hi.tolist()],
            "dominant_entries": dominant.tolist(),
            "n_evaluations": len(f.cache)}  # type: ignore[attr-defined]


def _node(r: precision.Range) -> dict[str, Any]:
    out = r.as_result()
    out.pop("quantiles", None)
    return out


def paired_range(thesis_fn: Callable[[dict[str, np.ndarray]], float],
                 reproduced_fn: Callable[[dict[str, np.ndarray]], float],
                 rset: precision.RoundingSet, *, rtol: float = ROUNDOFF_RTOL, seed: int = 0,
                 **search) -> dict[str, Any]:
    """Ranges of two quantities computed from the same printed inputs, and of their ratio.

    A thesis formula evaluated at the printed inputs and the quantity it should
    equal, computed from the same inputs, move together over the rounding set.
    What decides whether they agree is ``reproduced / thesis`` at each member,
    bounded jointly over the one set.  The ledger compares two sets, so the
    nodes are built for it:

    * ``"marginal"`` (preferred): each node carries the range of its own
      quantity over the set.  It is used when comparing these two ranges gives
      the same verdict as comparing the ratio's range with 1.
    * ``"joint"``: otherwise (e.g. the ranges overlap, yet no member makes the
      two equal; or the quantities are equal at every member but the two
      searches stopped at slightly different ends).  The thesis node is the
      printed-digit value ``t0`` widened by ``rtol``, the reproduced node
      ``t0`` times the ratio's range; the set comparison then gives exactly the
      ratio's verdict.  The marginal ranges stay in ``marginal_range``.

    Parameters
    ----------
    thesis_fn, reproduced_fn : callable
        Member -> float.  ``thesis_fn`` must not vanish on the set.
    rset : qcar.science.precision.RoundingSet
        The one set both are computed from.
    rtol : float
        Relative difference that counts as numerical round-off between the two
        computations (see :data:`ROUNDOFF_RTOL`).
    seed : int
        Seed of the searches.
    **search
        Passed to :func:`qcar.science.precision.value_range`.

    Returns
    -------
    dict
        ``thesis`` and ``reproduced`` (result nodes with ``value``/``range``),
        ``ratio`` (the range of reproduced/thesis), ``marginal_verdict``,
        ``joint_verdict`` and ``representation`` (``"marginal"`` or ``"joint"``).

    Raises
    ------
    qcar.science.precision.PrecisionError
        If the thesis quantity changes sign or vanishes inside the set.
    """
    t = precision.value_range(thesis_fn, rset, seed=seed, **search)
    r = precision.value_range(reproduced_fn, rset, seed=seed, **search)
    if not (t.lo > 0 or t.hi < 0):
        raise precision.PrecisionError(f"the thesis quantity is 0 or changes sign inside the set ({t.lo}, {t.hi})")
    q = precision.value_range(lambda m: reproduced_fn(m) / thesis_fn(m), rset, seed=seed, **search)
    joint = precision.verdict_from_sets((1.0 - rtol, 1.0 + rtol), (q.lo, q.hi))
    marginal = precision.verdict_from_sets((t.lo, t.hi), (r.lo, r.hi))
    t_node, r_node = _node(t), _node(r)
    ratio = _node(q)
    if marginal == joint:
        rep = "marginal"
    else:
        rep = "joint"
        t0 = t.nominal
        t_node["marginal_range"], r_node["marginal_range"] = t_node["range"], r_node["range"]
        t_node["range"] = sorted([t0 * (1.0 - rtol), t0 * (1.0 + rtol)])
        r_node["range"] = sorted([t0 * q.lo, t0 * q.hi])
        if "range_first_order" in ratio:
            r_node["range_first_order"] = sorted(t0 * x for x in ratio["range_first_order"])
        else:
            r_node.pop("range_first_order", None)
    r_node["ratio_to_thesis_range"] = ratio["range"]
    return {"thesis": t_node, "reproduced": r_node, "ratio": ratio, "marginal_verdict": marginal,
            "joint_verdict": joint, "representation": rep}


def dominant_text(node: Mapping[str, Any], n: int = 2) -> str:
    """The ``n`` entries with the largest share of a range node's spread, as ``"entry (share %)"``.

    Parameters
    ----------
    node : mapping
        A result node with ``dominant_entries`` (``{"entry", "share"}`` each,
        largest first), as :meth:`qcar.science.precision.Range.as_result`
        writes it.
    n : int
        How many entries to name.

    Returns
    -------
    str
        Comma-separated ``"entry (share %)"``, or ``"none"`` when no entry
        moves the value.

    Examples
    --------
    >>> dominant_text({"dominant_entries": [{"entry": "a[0,0]", "share": 0.75}, {"entry": "b[1]", "share": 0.25}]})
    'a[0,0] (75%), b[1] (25%)'
    """
    return ", ".join(f"{d['entry']} ({d['share']:.0%})" for d in node["dominant_entries"][:n]) or "none"


def spread_text(node: Mapping[str, Any] | precision.Range, fmt: str = ".6g") -> str:
    """``"lo to hi"`` of a scalar range (a result node or a :class:`~qcar.science.precision.Range`).

    Parameters
    ----------
    node : mapping or Range
        A result node with a two-element ``range``, or a ``Range``.
    fmt : str
        Format specification of the two ends when both are finite.

    Returns
    -------
    str
        ``"<lo> to <hi>"``; infinite ends are written as Python prints them
        (``inf``), with the other end unformatted.

    Examples
    --------
    >>> spread_text({"range": [1.2345678, 2.0]}), spread_text({"range": [1.0, float("inf")]})
    ('1.23457 to 2', '1.0 to inf')
    """
    lo, hi = (node.lo, node.hi) if isinstance(node, precision.Range) else node["range"]
    return f"{lo:{fmt}} to {hi:{fmt}}" if math.isfinite(lo) and math.isfinite(hi) else f"{lo} to {hi}"
