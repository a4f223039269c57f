"""The claims ledger: every checkable statement of the thesis with a computed verdict.

``paper/claims.yaml`` lists the claims.  Each one names where its thesis
value comes from (``thesis_ref``, a key path into the transcription, or
``thesis_result`` for a value the thesis defines only through a formula or a
table that a stage evaluates) and where its reproduced value comes from
(``stage`` and ``result``, a key path into ``results/<stage>.json``).  The
verdict is computed here from those two values and the claim's tolerance;
nothing in the YAML can set it.

Verdicts
--------
reproduced
    Within tolerance (all elements of a vector claim; booleans equal;
    interval claims inside the interval).
partially
    A vector claim with some, but not all, elements within tolerance, or a
    boolean claim checked several ways that holds in some of them.  (A
    polynomial is all or nothing.)
not_reproduced
    Outside tolerance.
inconclusive
    The claim is computed from printed numbers (``from_printed: true``), or
    from a quantity with a stated uncertainty (``range_from``, e.g. a fit's
    parameter covariance), and the verdict flips inside that set: a stability claim
    whose rounding set holds stable and unstable loops, a value whose range
    overlaps the thesis value's rounding interval only at an edge, or an
    unbounded range (see :func:`qcar.science.precision.verdict_from_sets`).
needs_hardware
    The thesis value is a measurement on the rig (``kind: hardware``); a
    simulated surrogate may be shown beside it (``surrogate_value``), but
    cannot confirm it.
not_attempted
    No stage checks the claim yet (``planned_in`` says where it will be).

Claims from printed numbers
---------------------------
With ``from_printed: true`` the stage's result node carries a ``range`` (the
values the quantity takes over the rounding set of its printed inputs, see
:mod:`qcar.science.precision`), and the thesis value stands for its own rounding
interval (read from how the transcription holds it).  The verdict compares the
two sets; a claim tolerance, if given, widens the thesis's set and needs its
own reason.  The row records ``reproduced_range`` (and ``fraction`` where the
stage gives one, e.g. the share of stable members).

Categories
----------
``category: thesis`` (the default) is a statement of the thesis.
``category: check`` is a replication check: a test of the project's own
tools, or a property true by construction.  Checks are counted apart.

Examples
--------
>>> verdict, rel = verdict_of("scalar", 2.0, 2.001, {"rel": 1e-3})
>>> verdict, round(rel, 6)
('reproduced', 0.0005)
>>> verdict_of("vector", [1.0, 2.0], [1.0, 3.0], {"rel": 1e-6})
('partially', 0.5)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from qcar.repro import paths, results

from qcar.science import precision, thesis

__all__ = ["CATEGORIES", "KINDS", "README_END", "README_START", "RANGE_SOURCES", "REQUIRED", "SEARCH_MARGIN",
           "VERDICTS", "Claim", "LedgerError", "build", "evaluate", "load", "lookup", "lookup_node",
           "markdown", "printed_verdict", "range_text", "readme_block", "summary_line", "verdict_of"]

VERDICTS = ("reproduced", "partially", "not_reproduced", "inconclusive", "needs_hardware", "not_attempted")
KINDS = ("scalar", "vector", "polynomial", "boolean", "interval", "hardware")
CATEGORIES = ("thesis", "check")
# What a result's "range" may stand for, besides the printed digits (from_printed).
RANGE_SOURCES = ("fit_uncertainty",)
REQUIRED = ("id", "source", "statement", "unit", "kind")


class LedgerError(ValueError):
    """A malformed claim in paper/claims.yaml (the message names the claim and field)."""


@dataclass(frozen=True)
class Claim:
    """One entry of ``paper/claims.yaml`` (see the module docstring).

    Attributes
    ----------
    id : str
        Unique id (dotted, e.g. ``hinf.tuned.closed_loop``).
    source : str
        Where the thesis says it (section, figure, table, equation).
    statement : str
        The claim in words.
    unit : str
        The unit of its values (SI), or ``-``.
    kind : str
        One of :data:`KINDS`: how the values are compared.
    thesis_ref : str or None
        Key path of the thesis value in the transcription (``thesis.yaml``).
    thesis_result : str or None
        Instead: the path of the thesis value in the stage's result (a value the
        thesis defines only through a formula or a table).
    stage : str or None
        The stage whose ``results/<stage>.json`` holds the reproduced value.
    result : str or None
        Its path in the stage's ``values``.
    tolerance : dict
        ``rel`` and/or ``abs`` (required for numerical kinds with a stage,
        unless ``from_printed``).
    tolerance_reason : str
        Why that tolerance (required with one).
    planned_in : str or None
        For a claim without a stage: where it will be checked.
    note : str
        Free text shown in the ledger.
    category : str
        One of :data:`CATEGORIES`: a claim of the thesis, or a replication check.
    from_printed : bool
        Judge the thesis's rounding set against the range the stage computed
        over the rounding set of its printed inputs.
    range_from : str or None
        One of :data:`RANGE_SOURCES`: the stage's ``range`` stands for that
        uncertainty instead.
    """

    id: str
    source: str
    statement: str
    unit: str
    kind: str
    thesis_ref: str | None = None
    thesis_result: str | None = None
    stage: str | None = None
    result: str | None = None
    tolerance: dict[str, float] = field(default_factory=dict)
    tolerance_reason: str = ""
    planned_in: str | None = None
    note: str = ""
    category: str = "thesis"
    from_printed: bool = False
    range_from: str | None = None


def load(path: Path = paths.CLAIMS_YAML) -> list[Claim]:
    """Parse and validate the ledger.

    Parameters
    ----------
    path : Path
        The ledger (``paper/claims.yaml``).

    Returns
    -------
    list of Claim
        The claims, in the file's order.

    Raises
    ------
    LedgerError
        On the first malformed claim (the message names the claim and the field).
    qcar.science.thesis.ThesisKeyError
        If a ``thesis_ref`` is not in the transcription.
    """
    with open(path, encoding="utf-8") as fh:
        raw = yaml.safe_load(fh)
    if not isinstance(raw, dict) or not isinstance(raw.get("claims"), list):
        raise LedgerError(f"{path}: expected a mapping with a list under 'claims'")
    allowed = {f for f in Claim.__dataclass_fields__}
    seen: set[str] = set()
    out = []
    for i, item in enumerate(raw["claims"]):
        where = f"{path.name}: claim #{i + 1} ({item.get('id', '?') if isinstance(item, dict) else '?'})"
        if not isinstance(item, dict):
            raise LedgerError(f"{where}: expected a mapping")
        for key in REQUIRED:
            if key not in item or item[key] in (None, ""):
                raise LedgerError(f"{where}: missing required field {key!r}")
        unknown = set(item) - allowed
        if unknown:
            raise LedgerError(f"{where}: unknown field(s) {sorted(unknown)}; allowed: {sorted(allowed)}")
        if item["id"] in seen:
            raise LedgerError(f"{where}: duplicate id {item['id']!r}")
        seen.add(item["id"])
        if item["kind"] not in KINDS:
            raise LedgerError(f"{where}: field 'kind' is {item['kind']!r}; expected one of {KINDS}")
        if item.get("category", "thesis") not in CATEGORIES:
            raise LedgerError(f"{where}: field 'category' is {item['category']!r}; expected one of {CATEGORIES}")
        if not isinstance(item.get("from_printed", False), bool):
            raise LedgerError(f"{where}: field 'from_printed' must be true or false")
        if item.get("from_printed") and (item["kind"] == "hardware" or not item.get("stage")):
            raise LedgerError(f"{where}: 'from_printed' needs a stage and a kind other than hardware")
        if item.get("range_from") is not None:
            if item["range_from"] not in RANGE_SOURCES:
                raise LedgerError(f"{where}: field 'range_from' is {item['range_from']!r}; expected one of {RANGE_SOURCES}")
            if item.get("from_printed") or item["kind"] == "hardware" or not item.get("stage"):
                raise LedgerError(f"{where}: 'range_from' needs a stage, a kind other than hardware, "
                                  "and no 'from_printed' (which already judges over a range)")
        if "verdict" in item:
            raise LedgerError(f"{where}: verdicts are computed, not written in the ledger")
        if bool(item.get("thesis_ref")) == bool(item.get("thesis_result")):
            raise LedgerError(f"{where}: give exactly one of 'thesis_ref' or 'thesis_result'")
        if item.get("thesis_result") and not item.get("stage"):
            raise LedgerError(f"{where}: 'thesis_result' needs a 'stage'")
        if item.get("stage"):
            if not item.get("result"):
                raise LedgerError(f"{where}: field 'result' is required when 'stage' is given")
            tol = item.get("tolerance")
            needs_tol = item["kind"] in ("scalar", "vector", "polynomial") and not item.get("from_printed")
            if needs_tol or tol is not None:
                if not isinstance(tol, dict) or not set(tol) <= {"rel", "abs"} or not tol:
                    raise LedgerError(f"{where}: field 'tolerance' must be a mapping with 'rel' and/or 'abs'")
                if not item.get("tolerance_reason"):
                    raise LedgerError(f"{where}: field 'tolerance_reason' is required with a tolerance")
        elif item["kind"] != "hardware" and not item.get("planned_in"):
            raise LedgerError(f"{where}: a claim without a stage must say 'planned_in' (where it will be checked)")
        if item.get("thesis_ref"):
            thesis.node(item["thesis_ref"])  # raises ThesisKeyError naming the bad path
        out.append(Claim(**item))
    return out


def lookup(payload: dict[str, Any], path: str, where: str) -> tuple[Any, str]:
    """Value and note at a dotted path of a stage's ``values`` (list indices allowed).

    Parameters
    ----------
    payload : dict
        A result file's ``values``.
    path : str
        The dotted path.
    where : str
        The claim id, for the error message.

    Returns
    -------
    value : Any
        The value (a ``{value, note}`` leaf's value).
    note : str
        The leaf's note (empty when there is none).

    Raises
    ------
    LedgerError
        If the path does not exist (raised by :func:`lookup_node`).
    """
    current = lookup_node(payload, path, where)
    if isinstance(current, dict) and "value" in current:
        return current["value"], str(current.get("note", ""))
    return current, ""


def lookup_node(payload: dict[str, Any], path: str, where: str) -> Any:
    """The node at a dotted path of a stage's ``values`` (a ``{value, note, range}`` leaf stays whole).

    Parameters
    ----------
    payload : dict
        A result file's ``values``.
    path : str
        The dotted path (list indices allowed).
    where : str
        The claim id, for the error message.

    Returns
    -------
    Any
        The node.

    Raises
    ------
    LedgerError
        If the path does not exist (the message names the failing part).
    """
    current: Any = payload
    for part in path.split("."):
        if isinstance(current, dict) and part in current:
            current = current[part]
        elif isinstance(current, list) and part.lstrip("-").isdigit():
            current = current[int(part)]
        else:
            raise LedgerError(f"{where}: result path {path!r} not found (failed at {part!r})")
    return current


def _align_powers(*coefficients: np.ndarray) -> list[np.ndarray]:
    """Polynomial coefficients in descending powers, zero-padded in front to one length (constant terms aligned)."""
    n = max(c.size for c in coefficients)
    return [np.concatenate([np.zeros(n - c.size), c]) for c in coefficients]


def _flat(x: Any) -> np.ndarray:
    return np.array([results.as_float(v) for v in np.ravel(np.array(x, dtype=object))], dtype=float)


def _within(t: np.ndarray, r: np.ndarray, tol: dict[str, float]) -> np.ndarray:
    bound = tol.get("abs", 0.0) + tol.get("rel", 0.0) * np.abs(t)
    with np.errstate(invalid="ignore"):
        return np.isfinite(r) & (np.abs(r - t) <= bound)


def verdict_of(kind: str, thesis_value: Any, reproduced: Any, tol: dict[str, float]) -> tuple[str, float | None]:
    """Verdict and relative error for one claim's values.

    The relative error is ``|r - t| / |t|`` for scalars (``None`` when t = 0 or
    r is infinite), the largest element-wise one for vectors, and the fraction
    of elements within tolerance is what decides a vector's verdict.

    Parameters
    ----------
    kind : str
        The claim's kind (``scalar``, ``vector``, ``polynomial``, ``boolean``, ``interval``).
    thesis_value : Any
        The thesis value (an ``[lo, hi]`` pair for ``interval``).
    reproduced : Any
        The reproduced value (a list of booleans: one statement checked several ways).
    tol : dict
        ``rel`` and/or ``abs``.

    Returns
    -------
    verdict : str
        One of :data:`VERDICTS`.
    error : float or None
        The scalar's relative error, or the fraction of elements within
        tolerance (vectors, polynomials, booleans checked several ways).

    Raises
    ------
    LedgerError
        If the thesis and reproduced values have different numbers of elements.
    """
    if kind == "boolean":
        # A list of booleans is one statement checked several ways (e.g. two metrics).
        checks = [bool(x) == bool(thesis_value) for x in np.ravel(np.array(reproduced, dtype=object))]
        frac = float(np.mean(checks))
        verdict = "reproduced" if frac == 1.0 else ("not_reproduced" if frac == 0.0 else "partially")
        return verdict, (None if len(checks) == 1 else frac)
    if kind == "interval":
        lo, hi = (float(v) for v in thesis_value)
        r = results.as_float(reproduced)
        return ("reproduced" if lo < r < hi else "not_reproduced"), None
    t, r = _flat(thesis_value), _flat(reproduced)
    if kind == "polynomial":
        t, r = _align_powers(t, r)
    if t.shape != r.shape:
        raise LedgerError(f"thesis value has {t.size} elements, reproduced value {r.size}")
    ok = _within(t, r, tol)
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where((t != 0) & np.isfinite(r), np.abs(r - t) / np.abs(t), np.nan)
    if kind == "scalar":
        rel_error = None if math.isnan(rel[0]) else float(rel[0])
        return ("reproduced" if ok[0] else "not_reproduced"), rel_error
    frac = float(np.mean(ok))
    if kind == "polynomial":
        # A polynomial is one object: matching structural zeros earns no partial credit.
        return ("reproduced" if frac == 1.0 else "not_reproduced"), frac
    verdict = "reproduced" if frac == 1.0 else ("not_reproduced" if frac == 0.0 else "partially")
    return verdict, frac


def _printed_set(ref: str) -> tuple[np.ndarray, np.ndarray]:
    """The thesis value at ``ref`` as the rounding interval of its printed digits (element-wise)."""
    texts = np.array(thesis.printed(ref), dtype=object)
    fmt = thesis.printed_format(ref)
    exact = {tuple(ix) for ix in thesis.exact_entries(ref)}
    lo, hi = np.empty(texts.shape), np.empty(texts.shape)
    for ix in np.ndindex(texts.shape):
        if isinstance(texts[ix], bool) or str(texts[ix]).lower() in ("true", "false"):
            raise LedgerError(f"{ref}: a boolean has no rounding interval")
        lo[ix], hi[ix] = precision.interval(str(texts[ix]), fmt)
        if ix in exact:
            lo[ix] = hi[ix] = float(texts[ix])
    return lo.ravel(), hi.ravel()


def _range_pair(node: Any, where: str) -> tuple[np.ndarray, np.ndarray]:
    if not (isinstance(node, dict) and isinstance(node.get("range"), list) and len(node["range"]) == 2):
        raise LedgerError(f"{where}: a claim with 'from_printed: true' needs a result with 'range': [lo, hi]")
    lo, hi = node["range"]
    return _flat(lo), _flat(hi)


# A range found by search is attained, so the true range can only be wider; near its ends a
# multi-start search can fall short (local searches from different starts were seen to end
# about 1 % of the range's width apart).  A thesis value closer to a searched end than this
# share of the range's width is not called missed.
SEARCH_MARGIN = 0.05


def _search_margin(result_node: Any, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    if isinstance(result_node, dict) and result_node.get("range_exact"):
        return np.zeros_like(lo)     # interval arithmetic, not a search
    width = np.where(np.isfinite(hi - lo), hi - lo, 0.0)
    return SEARCH_MARGIN * width


def printed_verdict(claim: Claim, thesis_value: Any, thesis_node: Any, result_node: Any) -> str:
    """Verdict of a ``from_printed`` (or ``range_from``) claim from the thesis's set and the reproduced range.

    Parameters
    ----------
    claim : Claim
        The claim.
    thesis_value : Any
        The thesis value.
    thesis_node : Any
        The thesis value's node in the stage's result (for ``thesis_result``
        claims; it may carry its own ``range``), else None.
    result_node : Any
        The reproduced value's node, with its ``range`` (and optionally
        ``range_exact``, ``range_first_order``, ``range_outer``, ``infinite_members``).

    Returns
    -------
    str
        One of :data:`VERDICTS`.

    Raises
    ------
    LedgerError
        If the node has no ``range``, or the thesis's and the reproduced sets
        differ in size.
    """
    r_lo, r_hi = _range_pair(result_node, claim.id)
    infinite = bool(isinstance(result_node, dict) and result_node.get("infinite_members"))
    if claim.kind == "boolean":
        t = [bool(x) for x in np.ravel(np.array(thesis_value, dtype=object))]
        t = t * r_lo.size if len(t) == 1 else t
        if len(t) != r_lo.size:
            raise LedgerError(f"{claim.id}: {len(t)} thesis booleans against a range of {r_lo.size}")
        # A boolean's range is [False, True] when both occur in the set.
        out = ["reproduced" if (lo == hi == float(ti)) else
               ("not_reproduced" if lo == hi else "inconclusive") for ti, lo, hi in zip(t, r_lo, r_hi)]
        return precision.combine_verdicts(out)
    if claim.kind == "interval":
        a, b = sorted(float(v) for v in thesis_value)
        lo, hi = float(r_lo[0]), float(r_hi[0])
        if (hi <= a or lo >= b) and not infinite:
            return "not_reproduced"
        return "reproduced" if (a < lo and hi < b and not infinite) else "inconclusive"
    if isinstance(thesis_node, dict) and "range" in thesis_node:
        t_lo, t_hi = _range_pair(thesis_node, claim.id)
    elif claim.thesis_ref:
        t_lo, t_hi = _printed_set(claim.thesis_ref)
    else:
        t_lo = t_hi = _flat(thesis_value)
    if claim.kind == "polynomial":
        t_lo, t_hi, r_lo, r_hi = _align_powers(t_lo, t_hi, r_lo, r_hi)
    if t_lo.shape != r_lo.shape:
        raise LedgerError(f"{claim.id}: thesis value has {t_lo.size} elements, reproduced range {r_lo.size}")
    widen = claim.tolerance.get("abs", 0.0) + claim.tolerance.get("rel", 0.0) * np.maximum(np.abs(t_lo), np.abs(t_hi))
    out = [precision.verdict_from_sets((a - w, b + w), (c, d))
           for a, b, c, d, w in zip(t_lo, t_hi, r_lo, r_hi, widen)]
    margin = _search_margin(result_node, r_lo, r_hi)
    out = ["inconclusive" if v == "not_reproduced" and
           precision.verdict_from_sets((a - w, b + w), (c - m, d + m)) != "not_reproduced" else v
           for v, a, b, c, d, w, m in zip(out, t_lo, t_hi, r_lo, r_hi, widen, margin)]
    for key in ("range_first_order", "range_outer"):
        if claim.kind != "scalar" or not isinstance(result_node.get(key), list):
            continue
        # The search's range is attained (inside the true range); the linearised one, or a bound
        # from another quantity (``range_outer``), estimates it from outside.  A verdict that
        # differs between them is not decided by the search.
        f_lo, f_hi = (results.as_float(x) for x in result_node[key])
        hull = (min(float(r_lo[0]), f_lo), max(float(r_hi[0]), f_hi))
        m = SEARCH_MARGIN * (hull[1] - hull[0]) if math.isfinite(hull[1] - hull[0]) else 0.0
        outer = precision.verdict_from_sets((t_lo[0] - widen[0] - m, t_hi[0] + widen[0] + m), hull)
        if outer != out[0]:
            out = ["inconclusive"]
    if infinite and any(v != "not_reproduced" for v in out):
        # The range bounds the finite members (stable loops); the others are ∞ and never give the
        # thesis value, so a thesis value inside the range holds for some members only.
        out = ["inconclusive" if v != "not_reproduced" else v for v in out]
    if claim.kind == "polynomial":
        # One object: a coefficient that misses decides it, whatever the others do.
        return "not_reproduced" if "not_reproduced" in out else precision.combine_verdicts(out)
    return out[0] if claim.kind == "scalar" else precision.combine_verdicts(out)


def _flips_inside_thesis_rounding(claim: Claim, reproduced: Any) -> bool:
    """Whether a tolerance verdict changes as the thesis value moves inside its printed rounding.

    For claims judged by a tolerance against a printed thesis value (not an
    exact-equality claim, ``tolerance: {abs: 0}``, which compares counts or
    printed digits themselves): an element is decided when every value the printed digits stand for gives the
    same within/outside answer.  The within-set of a point is an interval, so
    the two ends and the point of the rounding interval nearest to the
    reproduced value decide it.
    """
    if claim.kind not in ("scalar", "vector", "polynomial") or not claim.thesis_ref:
        return False
    if claim.tolerance == {"abs": 0} or claim.tolerance == {"abs": 0.0}:
        return False    # exact equality: counts, orders, or printed digits against printed digits
    try:
        t_lo, t_hi = _printed_set(claim.thesis_ref)
    except (LedgerError, precision.PrecisionError, ValueError, TypeError):
        return False    # not a printed number (a formula's value, a label)
    r = _flat(reproduced)
    if claim.kind == "polynomial":
        t_lo, t_hi, r = _align_powers(t_lo, t_hi, r)
    if t_lo.shape != r.shape:
        return False
    near = np.clip(r, t_lo, t_hi)
    answers = np.array([_within(t, r, claim.tolerance) for t in (t_lo, t_hi, near)])
    undecided = ~(np.all(answers, axis=0) | ~np.any(answers, axis=0))
    if not np.any(undecided):
        return False
    best = np.where(undecided, True, answers[2])
    worst = np.where(undecided, False, answers[2])
    verdict = lambda ok: "reproduced" if ok.all() else ("not_reproduced" if not ok.any() else "partially")  # noqa: E731
    return verdict(best) != verdict(worst)


def evaluate(claim: Claim, results_dir: Path = paths.RESULTS) -> dict[str, Any]:
    """One row of ``results/claims.json``: the claim's values, verdict and note.

    Parameters
    ----------
    claim : Claim
        The claim.
    results_dir : Path
        The folder of the stages' result files.

    Returns
    -------
    dict
        The row.
    """
    row: dict[str, Any] = {
        "id": claim.id, "category": claim.category, "source": claim.source, "statement": claim.statement,
        "unit": claim.unit, "kind": claim.kind, "stage": claim.stage, "tolerance": claim.tolerance or None,
        "tolerance_reason": claim.tolerance_reason or None, "from_printed": claim.from_printed,
        "reproduced_value": None, "reproduced_range": None, "thesis_range": None, "fraction": None,
        "surrogate_value": None, "rel_error": None, "fraction_within_tolerance": None,
    }
    note = claim.note
    payload = None
    if claim.stage:
        payload = results.read_json(results_dir / f"{claim.stage}.json")["values"]
    thesis_node = None
    if claim.thesis_ref:
        row["thesis_value"] = thesis.value(claim.thesis_ref)
        row["thesis_ref"] = claim.thesis_ref
    else:
        thesis_node = lookup_node(payload, claim.thesis_result, claim.id)
        row["thesis_value"], _ = lookup(payload, claim.thesis_result, claim.id)
        row["thesis_ref"] = f"computed by {claim.stage}: {claim.thesis_result}"
    if claim.kind == "hardware":
        row["verdict"] = "needs_hardware"
        if payload is not None and claim.result:
            row["surrogate_value"], stage_note = lookup(payload, claim.result, claim.id)
            note = "; ".join(n for n in (note, stage_note) if n)
    elif payload is None:
        row["verdict"] = "not_attempted"
        note = note or f"not checked yet; planned in {claim.planned_in}"
    else:
        value, stage_note = lookup(payload, claim.result, claim.id)
        row["reproduced_value"] = value
        verdict, err = verdict_of(claim.kind, row["thesis_value"], value, claim.tolerance)
        if claim.from_printed or claim.range_from:
            node = lookup_node(payload, claim.result, claim.id)
            verdict = printed_verdict(claim, row["thesis_value"], thesis_node, node)
            row["reproduced_range"] = node["range"]
            row["fraction"] = node.get("fraction")
            if claim.thesis_ref and claim.kind not in ("boolean", "interval"):
                lo, hi = _printed_set(claim.thesis_ref)
                row["thesis_range"] = ([float(lo[0]), float(hi[0])] if lo.size == 1
                                       else [lo.tolist(), hi.tolist()])
            elif isinstance(thesis_node, dict) and "range" in thesis_node:
                row["thesis_range"] = thesis_node["range"]
        if not (claim.from_printed or claim.range_from) and _flips_inside_thesis_rounding(claim, value):
            verdict = "inconclusive"
            stage_note = "; ".join(n for n in (stage_note, "the verdict flips inside the thesis value's printed "
                                               "precision") if n)
        row["verdict"] = verdict
        if claim.kind in ("vector", "polynomial") or (claim.kind == "boolean" and err is not None):
            row["fraction_within_tolerance"] = err
        else:
            row["rel_error"] = err
        note = "; ".join(n for n in (note, stage_note) if n)
    row["note"] = note
    return row


def build(claims: list[Claim] | None = None, results_dir: Path = paths.RESULTS) -> dict[str, Any]:
    """Evaluate every claim: the content of ``results/claims.json``.

    Parameters
    ----------
    claims : list of Claim, optional
        The claims (the ledger's, :func:`load`, when None).
    results_dir : Path
        The folder of the stages' result files.

    Returns
    -------
    dict
        ``claims`` (the rows), ``counts`` and ``total`` of the thesis's claims
        by verdict, ``check_counts`` and ``total_checks`` of the replication checks.
    """
    rows = [evaluate(c, results_dir) for c in (claims if claims is not None else load())]
    counts = {v: sum(r["verdict"] == v and r["category"] == "thesis" for r in rows) for v in VERDICTS}
    checks = {v: sum(r["verdict"] == v and r["category"] == "check" for r in rows) for v in VERDICTS}
    return {"claims": rows, "counts": counts, "total": sum(counts.values()),
            "check_counts": checks, "total_checks": sum(checks.values())}


def _short(v: Any) -> str:
    if isinstance(v, list):
        flat = np.ravel(np.array(v, dtype=object))
        body = ", ".join(f"{results.as_float(x):.4g}" if not isinstance(x, bool) else str(x) for x in flat[:6])
        return f"[{body}{', …' if flat.size > 6 else ''}]"
    if isinstance(v, bool) or v is None:
        return str(v)
    if isinstance(v, (int, float, str)):
        try:
            x = results.as_float(v)
        except ValueError:
            return str(v)
        return "∞" if math.isinf(x) else f"{x:.6g}"
    return str(v)


def range_text(row: dict[str, Any]) -> str:
    """The reproduced range (and the fraction, where given) of a row, short.

    Parameters
    ----------
    row : dict
        A row of ``results/claims.json``.

    Returns
    -------
    str
        ``[lo, hi]`` (or the set of booleans, or the number of element ranges),
        with the fraction in brackets; ``-`` without a range.
    """
    r = row.get("reproduced_range")
    if r is None:
        return "-"
    lo, hi = r
    if isinstance(lo, list):
        text = f"{np.size(lo)} element ranges"
    elif isinstance(lo, bool) or isinstance(hi, bool):
        text = "{" + ", ".join(sorted({str(lo), str(hi)})) + "}"
    else:
        text = f"[{_short(lo)}, {_short(hi)}]"
    frac = row.get("fraction")
    if isinstance(frac, (int, float)) and not isinstance(frac, bool):
        text += f" ({frac:.1%} true)" if row["kind"] == "boolean" else f" ({frac:.1%})"
    return text


def summary_line(counts: dict[str, int], noun: str = "claims") -> str:
    """One line of verdict counts, for the README and the report.

    Parameters
    ----------
    counts : dict
        Count per verdict (every one of :data:`VERDICTS`).
    noun : str
        What is counted (``claims``, ``checks``).

    Returns
    -------
    str
        E.g. ``"99 claims: 32 reproduced, ..."`` (``not_attempted`` only when non-zero).
    """
    total = sum(counts.values())
    return f"{total} {noun}: " + ", ".join(f"{counts[v]} {v}" for v in VERDICTS if counts[v] or v != "not_attempted")


_HEADER = ["id", "source", "claim", "thesis", "reproduced", "range the inputs allow",
           "simulated surrogate", "unit", "verdict", "note"]


def _rows(ledger: dict[str, Any], category: str) -> list[list[str]]:
    return [[r["id"], r["source"], r["statement"], _short(r["thesis_value"]), _short(r["reproduced_value"]),
             range_text(r), _short(r["surrogate_value"]) if r.get("surrogate_value") is not None else "-",
             r["unit"], r["verdict"], r["note"]] for r in ledger["claims"] if r["category"] == category]


def markdown(ledger: dict[str, Any]) -> str:
    """``results/claims.md``: the claim-by-claim tables (thesis claims, then replication checks).

    Parameters
    ----------
    ledger : dict
        The content of ``results/claims.json`` (:func:`build`).

    Returns
    -------
    str
        The Markdown document.
    """
    return ("# Claims ledger\n\nGenerated from `paper/claims.yaml` and the stage results by "
            "`analysis/claims.py`; do not edit.\n\n"
            "## Claims of the thesis\n\n" + summary_line(ledger["counts"]) + "\n\n"
            + results.markdown_table(_HEADER, _rows(ledger, "thesis"))
            + "\n\n## Replication checks\n\nTests of this project's own tools and properties true by "
            "construction; they are not claims of the thesis.\n\n"
            + summary_line(ledger["check_counts"], "checks") + "\n\n"
            + results.markdown_table(_HEADER, _rows(ledger, "check")))


README_START = "<!-- verdicts:start (generated by analysis/claims.py from results/claims.json) -->"
README_END = "<!-- verdicts:end -->"


def readme_block(ledger: dict[str, Any]) -> str:
    """The README's generated verdict summary, between its markers.

    Parameters
    ----------
    ledger : dict
        The content of ``results/claims.json`` (:func:`build`).

    Returns
    -------
    str
        The block, :data:`README_START` to :data:`README_END` included.
    """
    counts, checks = ledger["counts"], ledger["check_counts"]
    lines = [README_START, "", "| verdict | claims of the thesis | replication checks |", "|---|---|---|"]
    lines += [f"| {v} | {counts[v]} | {checks[v]} |" for v in VERDICTS]
    lines += ["", f"**{ledger['total']} claims** of the thesis and **{ledger['total_checks']} replication checks** "
              "— full table: [results/claims.md](results/claims.md)"]
    undecided = [r for r in ledger["claims"] if r["verdict"] == "inconclusive"]
    if undecided:
        lines += ["", "Not decided by the precision of the thesis's printed numbers (or a stated uncertainty): "
                  + "; ".join(f"`{r['id']}` ({r['source']})" for r in undecided) + "."]
    lines += ["", README_END]
    return "\n".join(lines)
