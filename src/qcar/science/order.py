"""Model-order selection for the subspace identification of :mod:`qcar.science.ident`, before (and without) fixing a model.

The singular values of the subspace step's block L32 (those of SLICOT IB01AD
with ``normalise=False``) drop after the true order when the data are
noise-free; with noise they fall to a floor instead.  The rules offered:

``gap``
    the largest logarithmic gap s_n / s_(n+1): SLICOT IB01OD's rule for
    TOL < 0.  It undercounts when a weakly excited or weakly observed mode
    gives a singular value between the dominant ones and the floor (the
    largest gap then lies before it).
``noise_floor``
    the number of singular values above ``floor_factor`` times a noise floor,
    the median of the singular values past ``max_order`` (which must leave
    some: ``max_order < horizon · outputs``).  A heuristic, stated as such.
``aic``, ``bic``
    information criteria of the identified models of order 1 … max_order on
    the identification record (Ljung, *System Identification*, 2nd ed. 1999,
    §16.4): N ln det Σ̂(n) + 2 d(n) (Akaike) and N ln det Σ̂(n) + d(n) ln N
    (Schwarz/Rissanen's MDL), Σ̂ the output-error residual covariance and
    d(n) = n (m + l) + m l + n the number of free parameters (a
    pseudo-canonical output-error state-space form, Ljung §4.3, with D and
    the initial state).  Orders whose subspace A is unstable are skipped.
``cv``
    cross-validation: the order of best mean fit (:func:`qcar.science.ident.fit_percent`,
    initial state estimated) on a separate validation record, if given.

Examples
--------
>>> import numpy as np, control as ct
>>> from qcar.science import ident, order
>>> G = ct.c2d(ct.ss(ct.tf([1.0], [1.0, 0.4, 4.0])), 0.05)
>>> u = np.random.default_rng(0).normal(size=(1000, 1))
>>> y = ident.simulate(G, u)
>>> order.select_order(u, y, horizon=10, dt=0.05, max_order=6).recommended["gap"]
2
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from qcar.science import ident

__all__ = [
    "RULES", "OrderSelection", "hankel_singular_values", "select_order", "plot_order_selection",
]

RULES = ("gap", "noise_floor", "aic", "bic", "cv")


@dataclass
class OrderSelection:
    """Singular values, each rule's recommended order and the criteria behind it.

    Attributes
    ----------
    singular_values : numpy.ndarray
        All horizon·l singular values of the subspace step.
    recommended : dict of str to int
        Order per rule (a rule that could not be applied is absent).
    criteria : dict of str to numpy.ndarray
        Per-order values of the model-based rules (index n − 1 for order n;
        NaN where the order was skipped).
    noise_floor : float or None
        The floor the ``noise_floor`` rule used.
    max_order : int
        The largest order the rules considered.
    notes : list of str
        What was skipped and why.
    """

    singular_values: np.ndarray
    recommended: dict[str, int]
    criteria: dict[str, np.ndarray] = field(default_factory=dict)
    noise_floor: float | None = None
    max_order: int = 0
    notes: list[str] = field(default_factory=list)


def hankel_singular_values(u: Any, y: Any, *, horizon: int, normalise: bool = True,
                           scale: str = "columns") -> np.ndarray:
    """Singular values of the subspace step's block L32, without identifying a model.

    Parameters
    ----------
    u, y : array_like
        Inputs and outputs, samples × channels (1-D: one channel).
    horizon : int
        Block rows s.
    normalise : bool
        Unit-variance channels first, as :func:`qcar.science.ident.n4sid` does by default.
    scale : {"columns", "none"}
        ``"columns"`` divides by √(columns), as ``n4sid`` stores them;
        ``"none"`` gives the unscaled values SLICOT IB01AD prints.

    Returns
    -------
    numpy.ndarray
        The horizon·l singular values, descending.

    Raises
    ------
    IdentificationError
        If ``scale`` is not one of the two options, or the record is bad or
        too short for ``horizon`` (as for :func:`qcar.science.ident.n4sid`).
    """
    if scale not in ("columns", "none"):
        raise ident.IdentificationError(f'scale must be "columns" or "none", got {scale!r}')
    u, y = ident._io(u, y)
    _, s, _, _, j = ident._subspace(u, y, horizon, normalise)
    return s if scale == "columns" else s * np.sqrt(j)


def _gap(s: np.ndarray, max_order: int) -> int:
    with np.errstate(divide="ignore"):
        g = np.log(s[:max_order]) - np.log(s[1:max_order + 1])
    return int(np.argmax(g)) + 1


def select_order(u: Any, y: Any, *, horizon: int, dt: float = 1.0, max_order: int | None = None,
                 rules: tuple[str, ...] = ("gap", "noise_floor", "aic", "bic"), floor_factor: float = 3.0,
                 validation: tuple[Any, Any] | None = None, normalise: bool = True,
                 feedthrough: bool = True) -> OrderSelection:
    """Recommend a model order by the rules of the module docstring.

    Parameters
    ----------
    u, y : array_like
        The identification record.
    horizon : int
        Block rows s.
    dt : float
        Sample time [s] (only passed to the identified models).
    max_order : int, optional
        Largest order considered; default ⌊horizon·l / 2⌋ (leaving singular
        values past it for the noise floor).
    rules : tuple of str
        Any of ``"gap"``, ``"noise_floor"``, ``"aic"``, ``"bic"``, ``"cv"``.
        ``"cv"`` needs ``validation``, and is added when that is given.
    floor_factor : float
        Multiple of the noise floor a singular value must exceed.
    validation : (u_val, y_val), optional
        A separate record for cross-validation.
    normalise, feedthrough : bool
        As for :func:`qcar.science.ident.n4sid`.

    Returns
    -------
    OrderSelection
        The singular values, each applied rule's order, the per-order
        criteria of the model-based rules and notes on what was skipped.

    Raises
    ------
    IdentificationError
        An unknown rule, ``max_order`` outside 1 … horizon·l − 1, ``"cv"``
        without ``validation``, a validation record with other channel
        counts, or a bad record (as for :func:`qcar.science.ident.n4sid`).
    """
    bad = [r for r in rules if r not in RULES]
    if bad:
        raise ident.IdentificationError(f"rules {bad} unknown; expected some of {RULES}")
    u, y = ident._io(u, y)
    N, m = u.shape
    ell = y.shape[1]
    s = hankel_singular_values(u, y, horizon=horizon, normalise=normalise)
    top = horizon * ell - 1
    if max_order is None:
        max_order = max(1, (horizon * ell) // 2)
    if not 1 <= max_order <= top:
        raise ident.IdentificationError(f"max_order must lie in 1 … horizon·outputs − 1 = {top}, got {max_order}")
    rules = tuple(rules) + (("cv",) if validation is not None and "cv" not in rules else ())
    out = OrderSelection(singular_values=s, recommended={}, max_order=max_order)
    if "gap" in rules:
        out.recommended["gap"] = _gap(s, max_order)
    if "noise_floor" in rules:
        tail = s[max_order:]
        if tail.size < 2:
            out.notes.append("noise_floor: fewer than 2 singular values past max_order; not applied")
        else:
            out.noise_floor = float(np.median(tail))
            out.recommended["noise_floor"] = int(max(1, min(max_order, np.sum(s > floor_factor * out.noise_floor))))
    model_rules = [r for r in ("aic", "bic", "cv") if r in rules]
    if "cv" in model_rules and validation is None:
        raise ident.IdentificationError("rule 'cv' needs validation=(u_val, y_val)")
    if model_rules:
        if validation is not None:
            uv, yv = ident._io(*validation)
            if uv.shape[1] != m or yv.shape[1] != ell:
                raise ident.IdentificationError(f"validation has {uv.shape[1]} inputs and {yv.shape[1]} outputs, "
                                                f"the record {m} and {ell}")
        crit = {r: np.full(max_order, np.nan) for r in model_rules}
        for n in range(1, max_order + 1):
            try:
                mod = ident.n4sid(u, y, order=n, horizon=horizon, dt=dt, feedthrough=feedthrough, normalise=normalise)
            except ident.IdentificationError as exc:
                out.notes.append(f"order {n}: {exc}")
                continue
            e = y - ident.simulate(mod.ss(), u, mod.x0)
            Sigma = np.atleast_2d(e.T @ e / N)
            sign, logdet = np.linalg.slogdet(Sigma)
            d = n * (m + ell) + (m * ell if feedthrough else 0) + n
            if sign > 0:
                if "aic" in crit:
                    crit["aic"][n - 1] = N * logdet + 2 * d
                if "bic" in crit:
                    crit["bic"][n - 1] = N * logdet + d * np.log(N)
            if "cv" in crit:
                sysd = mod.ss()
                yhat = ident.simulate(sysd, uv, ident.initial_state(sysd, uv, yv))
                crit["cv"][n - 1] = float(np.mean(ident.fit_percent(yv, yhat)))
        for r, c in crit.items():
            out.criteria[r] = c
            if np.all(np.isnan(c)):
                out.notes.append(f"{r}: no order gave a stable model; not applied")
                continue
            out.recommended[r] = int(np.nanargmax(c) if r == "cv" else np.nanargmin(c)) + 1
    return out


def plot_order_selection(sel: OrderSelection, ax: Any) -> Any:
    """Draw the singular values and each rule's recommended order onto a Matplotlib Axes.

    Parameters
    ----------
    sel : OrderSelection
        From :func:`select_order`.
    ax : matplotlib.axes.Axes
        Drawn on; no pyplot state is touched.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``.
    """
    s = sel.singular_values
    k = np.arange(1, s.size + 1)
    ax.semilogy(k, s, "o-", color="0.2", label="singular values")
    if sel.noise_floor is not None:
        ax.axhline(sel.noise_floor, color="0.5", ls=":", label="noise floor (median past max order)")
    styles = {"gap": "C0", "noise_floor": "C1", "aic": "C2", "bic": "C3", "cv": "C4"}
    for j, (rule, n) in enumerate(sorted(sel.recommended.items())):
        ax.axvline(n + 0.04 * (j - 2), color=styles.get(rule, "k"), ls="--", lw=1.2, label=f"{rule}: order {n}")
    ax.set_xlabel("index (model order)")
    ax.set_ylabel("singular value")
    ax.set_xlim(0.5, s.size + 0.5)
    ax.legend(fontsize="small")
    return ax
