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
needs_hardware
    The thesis value is a measurement on the rig (``kind: hardware``); a
    simulated surrogate may be shown beside it, but cannot confirm it.
not_attempted
    No stage checks the claim yet (``planned_in`` says which issue will).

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

from . import paths, results, thesis

VERDICTS = ("reproduced", "partially", "not_reproduced", "needs_hardware", "not_attempted")
KINDS = ("scalar", "vector", "polynomial", "boolean", "interval", "hardware")
REQUIRED = ("id", "source", "statement", "unit", "kind")


class LedgerError(ValueError):
    """A malformed claim in paper/claims.yaml (the message names the claim and field)."""


@dataclass(frozen=True)
class Claim:
    """One entry of ``paper/claims.yaml`` (see the module docstring)."""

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


def load(path: Path = paths.CLAIMS_YAML) -> list[Claim]:
    """Parse and validate the ledger; raise :class:`LedgerError` on the first problem."""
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
        if "verdict" in item:
            raise LedgerError(f"{where}: verdicts are computed, not written in the ledger")
        if bool(item.get("thesis_ref")) == bool(item.get("thesis_result")):
            raise LedgerError(f"{where}: give exactly one of 'thesis_ref' or 'thesis_result'")
        if item.get("thesis_result") and not item.get("stage"):
            raise LedgerError(f"{where}: 'thesis_result' needs a 'stage'")
        if item.get("stage"):
            if not item.get("result"):
                raise LedgerError(f"{where}: field 'result' is required when 'stage' is given")
            if item["kind"] in ("scalar", "vector", "polynomial"):
                tol = item.get("tolerance")
                if not isinstance(tol, dict) or not set(tol) <= {"rel", "abs"} or not tol:
                    raise LedgerError(f"{where}: field 'tolerance' must be a mapping with 'rel' and/or 'abs'")
                if not item.get("tolerance_reason"):
                    raise LedgerError(f"{where}: field 'tolerance_reason' is required with a tolerance")
        elif item["kind"] != "hardware" and not item.get("planned_in"):
            raise LedgerError(f"{where}: a claim without a stage must say 'planned_in' (which issue checks it)")
        if item.get("thesis_ref"):
            thesis.node(item["thesis_ref"])  # raises ThesisKeyError naming the bad path
        out.append(Claim(**item))
    return out


def lookup(payload: dict[str, Any], path: str, where: str) -> tuple[Any, str]:
    """Value and note at a dotted path of a stage's ``values`` (list indices allowed)."""
    current: Any = payload
    for part in path.split("."):
        if isinstance(current, dict) and part in current:
            current = current[part]
        elif isinstance(current, list) and part.lstrip("-").isdigit():
            current = current[int(part)]
        else:
            raise LedgerError(f"{where}: result path {path!r} not found (failed at {part!r})")
    if isinstance(current, dict) and "value" in current:
        return current["value"], str(current.get("note", ""))
    return current, ""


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
        # Coefficients in descending powers: align the constant terms.
        n = max(t.size, r.size)
        t, r = np.concatenate([np.zeros(n - t.size), t]), np.concatenate([np.zeros(n - r.size), r])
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


def evaluate(claim: Claim, results_dir: Path = paths.RESULTS) -> dict[str, Any]:
    """One row of ``results/claims.json``."""
    row: dict[str, Any] = {
        "id": claim.id, "source": claim.source, "statement": claim.statement, "unit": claim.unit,
        "kind": claim.kind, "stage": claim.stage, "tolerance": claim.tolerance or None,
        "tolerance_reason": claim.tolerance_reason or None,
        "reproduced_value": None, "rel_error": None, "fraction_within_tolerance": None,
    }
    note = claim.note
    payload = None
    if claim.stage:
        payload = results.read_json(results_dir / f"{claim.stage}.json")["values"]
    if claim.thesis_ref:
        row["thesis_value"] = thesis.value(claim.thesis_ref)
        row["thesis_ref"] = claim.thesis_ref
    else:
        row["thesis_value"], _ = lookup(payload, claim.thesis_result, claim.id)
        row["thesis_ref"] = f"computed by {claim.stage}: {claim.thesis_result}"
    if claim.kind == "hardware":
        row["verdict"] = "needs_hardware"
        if payload is not None and claim.result:
            row["reproduced_value"], stage_note = lookup(payload, claim.result, claim.id)
            note = "; ".join(n for n in (note, stage_note) if n)
    elif payload is None:
        row["verdict"] = "not_attempted"
        note = note or f"not checked yet; planned in {claim.planned_in}"
    else:
        value, stage_note = lookup(payload, claim.result, claim.id)
        row["reproduced_value"] = value
        verdict, err = verdict_of(claim.kind, row["thesis_value"], value, claim.tolerance)
        row["verdict"] = verdict
        if claim.kind in ("vector", "polynomial") or (claim.kind == "boolean" and err is not None):
            row["fraction_within_tolerance"] = err
        else:
            row["rel_error"] = err
        note = "; ".join(n for n in (note, stage_note) if n)
    row["note"] = note
    return row


def build(claims: list[Claim] | None = None, results_dir: Path = paths.RESULTS) -> dict[str, Any]:
    """Evaluate every claim; the content of ``results/claims.json``."""
    rows = [evaluate(c, results_dir) for c in (claims if claims is not None else load())]
    counts = {v: sum(r["verdict"] == v for r in rows) for v in VERDICTS}
    return {"claims": rows, "counts": counts, "total": len(rows)}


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


def summary_line(counts: dict[str, int]) -> str:
    """One line of verdict counts, for the README and the report."""
    total = sum(counts.values())
    return f"{total} claims: " + ", ".join(f"{counts[v]} {v}" for v in VERDICTS)


def markdown(ledger: dict[str, Any]) -> str:
    """``results/claims.md``: the claim-by-claim table."""
    rows = [[r["id"], r["source"], r["statement"], _short(r["thesis_value"]), _short(r["reproduced_value"]),
             r["unit"], r["verdict"], r["note"]] for r in ledger["claims"]]
    return ("# Claims ledger\n\nGenerated from `paper/claims.yaml` and the stage results by "
            "`analysis/claims.py`; do not edit.\n\n" + summary_line(ledger["counts"]) + "\n\n"
            + results.markdown_table(["id", "source", "claim", "thesis", "reproduced", "unit", "verdict", "note"], rows))


README_START = "<!-- verdicts:start (generated by analysis/claims.py from results/claims.json) -->"
README_END = "<!-- verdicts:end -->"


def readme_block(counts: dict[str, int]) -> str:
    """The README's generated verdict summary, between its markers."""
    lines = [README_START, "", "| verdict | claims |", "|---|---|"]
    lines += [f"| {v} | {counts[v]} |" for v in VERDICTS]
    lines += ["", f"**{sum(counts.values())} claims** — full table: [results/claims.md](results/claims.md)", "", README_END]
    return "\n".join(lines)
