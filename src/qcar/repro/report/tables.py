"""The report's generated tables: the claims ledger row for row, the verdict counts, the software versions."""

from __future__ import annotations

from typing import Any

from qcar.repro import claims
from qcar.repro.report.markup import escape as _e, html_table
from qcar.repro.report.sources import installed_version

__all__ = ["DISTRIBUTIONS", "claims_table", "counts_table", "versions_table"]

# The distributions whose versions the report states (the pinned environment's).
DISTRIBUTIONS = ("qcar", "numpy", "scipy", "control", "slycot", "cvxpy", "clarabel", "mujoco",
                 "matplotlib", "pyyaml", "markdown-it-py", "dvc", "pytest")


def claims_table(ledger: dict[str, Any], only: tuple[str, ...] | None = None, category: str = "thesis") -> str:
    """The claim-by-claim table of one category, one row per claim, in the ledger's order.

    Parameters
    ----------
    ledger : dict
        The claims ledger (``results/claims.json``).
    only : tuple of str, optional
        Only the claims with these verdicts (all when None).  The full table
        alone carries the ``claim-ID`` anchors, so ids stay unique.
    category : str
        ``"thesis"`` (claims of the thesis) or ``"check"`` (replication checks).

    Returns
    -------
    str
        The HTML table (id ``claim-table``/``check-table``, or
        ``claims-VERDICT-...`` when filtered).
    """
    rows, attrs = [], []
    for r in ledger["claims"]:
        if r["category"] != category or (only and r["verdict"] not in only):
            continue
        v = r["verdict"]
        surrogate = claims._short(r["surrogate_value"]) if r.get("surrogate_value") is not None else "-"
        rows.append([f"<td><code>{_e(r['id'])}</code></td>", f"<td>{_e(r['source'])}</td>",
                     f"<td>{_e(r['statement'])}</td>", f"<td>{_e(claims._short(r['thesis_value']))}</td>",
                     f"<td>{_e(claims._short(r['reproduced_value']))}</td>", f"<td>{_e(claims.range_text(r))}</td>",
                     f"<td>{_e(surrogate)}</td>", f"<td>{_e(r['unit'])}</td>",
                     f'<td class="verdict v-{_e(v)}">{_e(v)}</td>', f"<td>{_e(r['note'])}</td>"])
        anchor = "" if only else f' id="claim-{_e(r["id"])}"'   # anchors in the full table only (unique ids)
        attrs.append(f'{anchor} data-claim="{_e(r["id"])}" data-verdict="{_e(v)}"')
    prefix = "claim" if category == "thesis" else "check"
    table_id = f"{prefix}-table" if not only else f"{prefix}s-" + "-".join(only)
    header = ["id", "source", "claim", "thesis", "reproduced", "range the inputs allow",
              "simulated surrogate", "unit", "verdict", "note"]
    return html_table(header, rows, "claims", attrs).replace("<table", f'<table id="{table_id}"', 1)


def counts_table(ledger: dict[str, Any]) -> str:
    """Verdict counts: claims of the thesis and replication checks side by side.

    Parameters
    ----------
    ledger : dict
        The claims ledger (``results/claims.json``).

    Returns
    -------
    str
        The HTML table (id ``count-table``), one row per verdict and a total.
    """
    checks = ledger.get("check_counts", {})
    rows = [[f'<td class="v-{v}">{v}</td>', f"<td>{ledger['counts'].get(v, 0)}</td>", f"<td>{checks.get(v, 0)}</td>"]
            for v in claims.VERDICTS]
    rows.append(["<td><b>total</b></td>", f"<td><b>{ledger['total']}</b></td>",
                 f"<td><b>{ledger.get('total_checks', 0)}</b></td>"])
    return html_table(["verdict", "claims of the thesis", "replication checks"], rows,
                      "counts").replace("<table", '<table id="count-table"', 1)


def versions_table() -> str:
    """The installed versions of Python and of :data:`DISTRIBUTIONS`.

    Returns
    -------
    str
        The HTML table.
    """
    rows = [["<td>Python</td>", f"<td>{_e(installed_version('python'))}</td>"]]
    rows += [[f"<td>{_e(d)}</td>", f"<td>{_e(installed_version(d))}</td>"] for d in DISTRIBUTIONS]
    return html_table(["software", "version"], rows, "versions")
