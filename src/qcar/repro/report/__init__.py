"""The replication report: a Markdown template with placeholders -> one self-contained HTML file.

``paper/replication.md`` is the article's source.  It types no number: every
value is a placeholder ``{{ KIND:KEY | FORMAT }}`` resolved from the
pipeline's outputs (or from the transcription of the thesis), and a key that
does not resolve is a :class:`~qcar.repro.report.placeholders.ReportError`
naming the key, the file and the line.  The output is deterministic: no
timestamps, figures embedded as base64 ``data:`` URIs, software versions read
from the installed distributions.

Modules, one concern each:

``sources``       what placeholders read: result files, the claims ledger, params.yaml, captions, versions
``placeholders``  the placeholder syntax, the inline kinds and their resolution, number formatting
``markup``        escaped HTML text and the table frame
``tables``        the generated tables (the claims ledger as blocks by chapter, verdict counts, versions)
``figures``       figures palette-compressed and embedded, with the thesis's captions
``blocks``        the block placeholders (``table:...``, ``figure:...``)
``document``      template -> HTML page (Markdown, contents, links, CSS with a print style) and the file written
``article``       the same template as a PDF article, typeset by the ``typst`` wheel

The names the pipeline stage uses are re-exported here: :func:`build`,
:func:`render`, :func:`build_pdf`, :class:`Sources`, :class:`ReportError`,
:data:`TEMPLATE`, :data:`HTML_OUT`, :data:`PDF_OUT`.
"""

from __future__ import annotations

from qcar.repro.report.placeholders import ReportError
from qcar.repro.report.document import HTML_OUT, TEMPLATE, build, render
from qcar.repro.report.article import PDF_OUT, build_pdf
from qcar.repro.report.sources import Sources

__all__ = ["HTML_OUT", "PDF_OUT", "TEMPLATE", "ReportError", "Sources", "build", "build_pdf", "render"]
