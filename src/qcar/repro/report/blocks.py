"""The report's block placeholders (alone in their paragraph): generated tables and embedded figures.

``table:claims``, ``table:checks``, ``table:claims:VERDICT[,VERDICT]``, ``table:needs_hardware``, ``table:counts``, ``table:versions``
    generated tables (the claim table is ``results/claims.json``, row for row;
    :mod:`qcar.repro.report.tables`).
``figure:NAME[:N[,N...]]``
    ``figures/NAME.png`` embedded, with the thesis's captions of Figures N
    (``5.4-5.9`` is a range within a chapter; ``-`` for none; without ``:N``
    the numbers are read off the name, ``fig_5_4_to_5_9_...``;
    :mod:`qcar.repro.report.figures`).
"""

from __future__ import annotations

from qcar.repro import claims
from qcar.repro.report.figures import expand_figure_numbers, figure_block, figure_numbers_from_name
from qcar.repro.report.sources import Sources
from qcar.repro.report.tables import claims_table, counts_table, versions_table

from qcar.science import thesis

__all__ = ["block"]


def block(key: str, src: Sources) -> str:
    """The HTML of a block placeholder.

    Parameters
    ----------
    key : str
        The placeholder's key (``table:...`` or ``figure:...``).
    src : Sources
        Where the ledger and the figures are read from.

    Returns
    -------
    str
        The block's HTML.

    Raises
    ------
    KeyError
        If the kind, the table, a verdict, the figure or a caption is unknown.
    """
    kind, _, rest = key.partition(":")
    if kind == "table":
        if rest == "claims":
            return claims_table(src.ledger())
        if rest == "checks":
            return claims_table(src.ledger(), category="check")
        if rest == "needs_hardware":
            return claims_table(src.ledger(), only=("needs_hardware",))
        if rest.startswith("claims:"):
            only = tuple(v.strip() for v in rest[len("claims:"):].split(","))
            bad = [v for v in only if v not in claims.VERDICTS]
            if bad:
                raise KeyError(f"unknown verdict(s) {bad}; verdicts: {claims.VERDICTS}")
            return claims_table(src.ledger(), only=only)
        if rest == "counts":
            return counts_table(src.ledger())
        if rest == "versions":
            return versions_table()
        raise KeyError(f"unknown table {rest!r}; tables: claims, checks, needs_hardware, counts, versions")
    if kind == "figure":
        name, sep, nums = rest.partition(":")
        try:
            numbers = expand_figure_numbers(nums) if sep else figure_numbers_from_name(name.strip())
            return figure_block(name.strip(), numbers, src)
        except thesis.ThesisKeyError as exc:
            raise KeyError(str(exc)) from None
    raise KeyError(f"unknown block kind {kind!r}")
