"""The report as a PDF, optionally: made when an HTML -> PDF toolchain is on the machine, skipped (with the reason) otherwise."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

from qcar.repro import paths
from qcar.repro.report.document import HTML_OUT

__all__ = ["PDF_OUT", "build_pdf", "pdf_toolchain"]

PDF_OUT = paths.PAPER / "replication.pdf"


def pdf_toolchain() -> tuple[str, list[str]] | None:
    """The first available HTML -> PDF route.

    Tried in order: the Python package weasyprint; pandoc with a LaTeX engine
    or wkhtmltopdf; wkhtmltopdf; a headless Chromium or Chrome.

    Returns
    -------
    tuple of (str, list of str) or None
        ``(name, argv template)`` with ``{html}`` and ``{pdf}`` in the argv
        (an empty argv: weasyprint, called in-process); None if there is none.
    """
    try:
        import weasyprint  # noqa: F401
        return ("weasyprint (Python)", [])
    except Exception:  # noqa: BLE001 - absent or broken (missing system libraries): not available
        pass
    if shutil.which("pandoc"):
        for engine in ("xelatex", "lualatex", "pdflatex", "tectonic"):
            if shutil.which(engine):
                return (f"pandoc + {engine}", ["pandoc", "{html}", "-o", "{pdf}", f"--pdf-engine={engine}"])
        if shutil.which("wkhtmltopdf"):
            return ("pandoc + wkhtmltopdf", ["pandoc", "{html}", "-o", "{pdf}", "--pdf-engine=wkhtmltopdf"])
    if shutil.which("wkhtmltopdf"):
        return ("wkhtmltopdf", ["wkhtmltopdf", "--quiet", "{html}", "{pdf}"])
    for browser in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(browser):
            return (browser, [browser, "--headless", "--disable-gpu", "--no-sandbox", "--no-pdf-header-footer",
                             "--print-to-pdf={pdf}", "{html}"])
    return None


def build_pdf(html_path: Path = HTML_OUT, pdf_path: Path = PDF_OUT, timeout_s: float = 300) -> str:
    """Make the PDF if a toolchain is on this machine (never raises).

    Parameters
    ----------
    html_path : Path
        The rendered report.
    pdf_path : Path
        The PDF to write.
    timeout_s : float
        Time limit for an external converter, in seconds.

    Returns
    -------
    str
        A one-line message: ``PDF written with ...`` or ``PDF skipped: <why>``.
    """
    chain = pdf_toolchain()
    if chain is None:
        return ("PDF skipped: no HTML-to-PDF toolchain found (looked for the Python package weasyprint, "
                "pandoc with xelatex/lualatex/pdflatex/tectonic, wkhtmltopdf, chromium); "
                f"the HTML report {html_path.name} is complete without it")
    name, argv = chain
    try:
        if not argv:
            import weasyprint
            weasyprint.HTML(filename=str(html_path)).write_pdf(str(pdf_path))
        else:
            with tempfile.TemporaryDirectory() as tmp:
                cmd = [a.format(html=str(html_path), pdf=str(pdf_path)) for a in argv]
                subprocess.run(cmd, check=True, capture_output=True, timeout=timeout_s, cwd=tmp)
    except Exception as exc:  # noqa: BLE001 - the PDF is optional; say why and go on
        return f"PDF skipped: {name} failed ({type(exc).__name__}: {str(exc).strip()[:200]})"
    return f"PDF written with {name}: {pdf_path.relative_to(paths.ROOT) if pdf_path.is_relative_to(paths.ROOT) else pdf_path}"
