"""HTML fragments shared by the report's generated blocks: escaped text and the table frame.

Examples
--------
>>> escape('a "b" <c>')
'a &quot;b&quot; &lt;c&gt;'
>>> html_table(["x"], [["<td>1</td>"]], "counts")
'<div class="wide"><table class="counts"><thead><tr><th>x</th></tr></thead><tbody><tr><td>1</td></tr></tbody></table></div>'
"""

from __future__ import annotations

import html
from typing import Any

__all__ = ["escape", "html_table"]


def escape(x: Any) -> str:
    """Text (or any value's ``str``) escaped for HTML content and attribute values.

    Parameters
    ----------
    x : Any
        The value; ``str(x)`` is escaped, quotes included.

    Returns
    -------
    str
        The escaped text.
    """
    return html.escape(str(x), quote=True)


def html_table(header: list[str], rows: list[list[str]], cls: str = "", row_attrs: list[str] | None = None) -> str:
    """A table in a horizontally scrolling ``<div class="wide">``.

    Parameters
    ----------
    header : list of str
        Column titles (plain text; escaped here).
    rows : list of list of str
        Each row's cells as ready HTML (``<td>...</td>``), not escaped here.
    cls : str
        The table's ``class`` attribute (none when empty).
    row_attrs : list of str, optional
        Per row, attribute text inserted into its ``<tr>`` (with a leading space).

    Returns
    -------
    str
        The HTML of the table.
    """
    head = "".join(f"<th>{escape(h)}</th>" for h in header)
    body = []
    for i, row in enumerate(rows):
        attrs = row_attrs[i] if row_attrs else ""
        body.append(f"<tr{attrs}>" + "".join(row) + "</tr>")
    c = f' class="{cls}"' if cls else ""
    return f'<div class="wide"><table{c}><thead><tr>{head}</tr></thead><tbody>' + "".join(body) + "</tbody></table></div>"
