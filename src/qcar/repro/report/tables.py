"""The report's generated tables: the claims ledger claim by claim, the verdict counts, the software versions.

The claims are not a wide table but one block per claim (verdict, id and
source on top, the statement, the thesis's and the reproduced values side by
side, the note below), grouped by the chapter of the thesis they come from, so
that a page of 800 px shows everything without scrolling sideways.

Examples
--------
>>> chapter_of("§5.2.1, Appendix A"), chapter_of("Appendix B vs eq. 4.25"), chapter_of("Table 4.2")
((5, 'Chapter 5'), (4, 'Chapter 4'), (4, 'Chapter 4'))
>>> chapter_of("Appendix C"), chapter_of("replication check: two synthesis methods")
((7, 'Appendices'), (9, 'This project’s tools'))
>>> python_series("3.11.7")
'3.11.x'
"""

from __future__ import annotations

import re
from typing import Any

from qcar.repro import claims
from qcar.repro.report.markup import escape as _e, html_table
from qcar.repro.report.sources import installed_version

__all__ = ["CHAPTER_TITLES", "DISTRIBUTIONS", "chapter_of", "claim_card", "claims_table", "counts_table",
           "python_series", "verdict_counts", "versions_table"]

# The distributions whose versions the report states (the pinned environment's).
DISTRIBUTIONS = ("qcar", "numpy", "scipy", "control", "slycot", "cvxpy", "clarabel", "mujoco",
                 "matplotlib", "pyyaml", "markdown-it-py", "dvc", "pytest")

# The thesis's chapter titles (its table of contents), for the group headings of the claims.
CHAPTER_TITLES = {1: "Introduction", 2: "Modelling of an active suspension system",
                  3: "System identification techniques", 4: "Experimental test system",
                  5: "Multi-input multi-output feedback control of the system", 6: "Results and discussion",
                  7: "the models and controllers as printed", 8: "the summary of the thesis",
                  9: "checks that cite no section of the thesis"}

# The first numbered reference of a claim's source (§5.2.1, eq. 4.25, Table 4.1, Fig. 4.5) names its chapter.
_NUMBERED = re.compile(r"(?:§|eq\.\s*|Eqs?\.\s*|Table\s+|Figs?\.\s*)(\d+)\.")


def chapter_of(source: str) -> tuple[int, str]:
    """The thesis chapter a claim's source belongs to, for grouping.

    Parameters
    ----------
    source : str
        The claim's ``source`` field (``"§5.2.1, Appendix A"``).

    Returns
    -------
    tuple of (int, str)
        A sort key and the group's name: ``(N, "Chapter N")`` for the first
        numbered section, equation, table or figure cited; ``Appendices``,
        ``Abstract`` or this project's tools when none is.
    """
    m = _NUMBERED.search(source)
    if m:
        n = int(m.group(1))
        return n, f"Chapter {n}"
    if "Appendix" in source:
        return 7, "Appendices"
    if "Abstract" in source:
        return 8, "Abstract"
    return 9, "This project’s tools"


def verdict_counts(rows: list[dict[str, Any]]) -> dict[str, int]:
    """How many of ``rows`` have each verdict (the verdicts that occur, in :data:`claims.VERDICTS` order).

    Parameters
    ----------
    rows : list of dict
        Rows of ``results/claims.json``.

    Returns
    -------
    dict
        Verdict -> count, zero counts left out.
    """
    counts = {v: sum(r["verdict"] == v for r in rows) for v in claims.VERDICTS}
    return {v: n for v, n in counts.items() if n}


def _badges(counts: dict[str, int]) -> str:
    return " ".join(f'<span class="badge v-{_e(v)}">{n} {_e(v)}</span>' for v, n in counts.items())


def _value(v: Any) -> str:
    return "—" if v is None else claims._short(v)   # None: not computed here (a claim only the rig can decide)


def claim_card(row: dict[str, Any], anchor: bool = True) -> str:
    """One claim as a block: verdict, id and source; the statement; the values; the note.

    Parameters
    ----------
    row : dict
        A row of ``results/claims.json``.
    anchor : bool
        Whether the block carries the ``claim-ID`` anchor (the full list's
        blocks do; the filtered lists link to them, so ids stay unique).

    Returns
    -------
    str
        The HTML ``<article>``; every value is in an element with a
        ``data-field`` attribute naming the ledger's field (a value that is
        not computed, None, is shown as ``—``).
    """
    cid, v = row["id"], row["verdict"]
    fields = [("thesis", "thesis", _value(row["thesis_value"])),
              ("reproduced", "reproduced", _value(row["reproduced_value"]))]
    if row.get("reproduced_range") is not None:
        fields.append(("range", "range the inputs allow", claims.range_text(row)))
    if row.get("surrogate_value") is not None:
        fields.append(("surrogate", "simulated surrogate", claims._short(row["surrogate_value"])))
    fields.append(("unit", "unit", row["unit"]))
    values = "".join(f'<div><dt>{_e(label)}</dt><dd data-field="{key}">{_e(text)}</dd></div>'
                     for key, label, text in fields)
    note = f'<p class="note" data-field="note">{_e(row["note"])}</p>' if row["note"] else ""
    ident = f' id="claim-{_e(cid)}"' if anchor else ""
    return (f'<article class="claim v-{_e(v)}"{ident} data-claim="{_e(cid)}" data-verdict="{_e(v)}">'
            f'<header><span class="verdict v-{_e(v)}" data-field="verdict">{_e(v)}</span> '
            f'<a class="cid" href="#claim-{_e(cid)}"><code data-field="id">{_e(cid)}</code></a> '
            f'<span class="source" data-field="source">{_e(row["source"])}</span></header>'
            f'<p class="statement" data-field="statement">{_e(row["statement"])}</p>'
            f'<dl class="values">{values}</dl>{note}</article>')


def claims_table(ledger: dict[str, Any], only: tuple[str, ...] | None = None, category: str = "thesis") -> str:
    """The claims of one category, one block per claim, grouped by chapter with their verdict counts.

    Parameters
    ----------
    ledger : dict
        The claims ledger (``results/claims.json``).
    only : tuple of str, optional
        Only the claims with these verdicts (all when None).  The full list
        alone carries the ``claim-ID`` anchors, so ids stay unique.
    category : str
        ``"thesis"`` (claims of the thesis) or ``"check"`` (replication checks).

    Returns
    -------
    str
        The HTML ``<div class="claims">`` (id ``claim-table``/``check-table``,
        or ``claims-VERDICT-...`` when filtered), in the ledger's order within
        each chapter, with a verdict filter that its inline script shows.
    """
    rows = [r for r in ledger["claims"] if r["category"] == category and (not only or r["verdict"] in only)]
    prefix = "claim" if category == "thesis" else "check"
    list_id = f"{prefix}-table" if not only else f"{prefix}s-" + "-".join(only)
    groups: dict[tuple[int, str], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault(chapter_of(r["source"]), []).append(r)
    sections = []
    for (n, name), members in sorted(groups.items()):
        title = f"{name}: {CHAPTER_TITLES[n]}"
        count = f"{len(members)} claim{'s' if len(members) != 1 else ''}" if prefix == "claim" else (
            f"{len(members)} check{'s' if len(members) != 1 else ''}")
        sections.append(f'<section class="chapter" id="{list_id}-ch{n}"><h4>{_e(title)} '
                        f'<span class="count">({count})</span></h4><p class="counts">{_badges(verdict_counts(members))}</p>'
                        + "".join(claim_card(r, anchor=not only) for r in members) + "</section>")
    buttons = "".join(f'<button type="button" data-show="{_e(v)}">{_e(v)} ({n})</button>'
                      for v, n in [("all", len(rows))] + list(verdict_counts(rows).items()))
    # Hidden until the inline script wires it up, so a page without scripts shows no dead buttons.
    bar = f'<div class="filter" hidden><span>Show:</span> {buttons}</div>' if len(verdict_counts(rows)) > 1 else ""
    return f'<div class="claims" id="{list_id}" data-category="{_e(category)}">{bar}{"".join(sections)}</div>'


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
    rows = [[f'<td><span class="badge v-{v}">{v}</span></td>', f'<td class="num">{ledger["counts"].get(v, 0)}</td>',
             f'<td class="num">{checks.get(v, 0)}</td>'] for v in claims.VERDICTS]
    rows.append(["<td><b>total</b></td>", f'<td class="num"><b>{ledger["total"]}</b></td>',
                 f'<td class="num"><b>{ledger.get("total_checks", 0)}</b></td>'])
    return html_table(["verdict", "claims of the thesis", "replication checks"], rows,
                      "counts").replace("<table", '<table id="count-table"', 1)


def python_series(version: str) -> str:
    """The interpreter's release series, ``3.11.7`` -> ``3.11.x``.

    The report states the series and not the patch release, so that it is
    byte-identical after a fresh install on any patch release of that series.

    Parameters
    ----------
    version : str
        ``platform.python_version()``.

    Returns
    -------
    str
        ``MAJOR.MINOR.x``.

    Raises
    ------
    ValueError
        If ``version`` does not start with ``MAJOR.MINOR``.
    """
    m = re.match(r"(\d+)\.(\d+)", version)
    if not m:
        raise ValueError(f"python version: expected MAJOR.MINOR[.PATCH], got {version!r}")
    return f"{m.group(1)}.{m.group(2)}.x"


def versions_table() -> str:
    """The installed versions of Python (its release series) and of :data:`DISTRIBUTIONS`.

    Returns
    -------
    str
        The HTML table.
    """
    rows = [["<td>Python</td>", f"<td>{_e(python_series(installed_version('python')))}</td>"]]
    rows += [[f"<td>{_e(d)}</td>", f"<td>{_e(installed_version(d))}</td>"] for d in DISTRIBUTIONS]
    return html_table(["software", "version"], rows, "versions")
