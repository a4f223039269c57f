"""The report's template rendered: placeholders resolved, Markdown -> one self-contained HTML page.

The output is deterministic: no timestamps, figures embedded as base64
``data:`` URIs, software versions read from the installed distributions.
markdown-it-py (the ``repro`` extra) is imported only when a page is rendered.

Examples
--------
>>> slug("What needs the hardware?")
'what-needs-the-hardware'
"""

from __future__ import annotations

import html
import re
from pathlib import Path

from qcar.repro import paths, results
from qcar.repro.report.blocks import block
from qcar.repro.report.markup import escape as _e
from qcar.repro.report.placeholders import BLOCK_KINDS, PLACEHOLDER, ReportError, fmt, resolve, split_placeholder
from qcar.repro.report.sources import Sources

__all__ = ["CSS", "HTML_OUT", "TEMPLATE", "build", "render", "slug"]

TEMPLATE = paths.PAPER / "replication.md"
HTML_OUT = paths.PAPER / "replication.html"

CSS = """
body{margin:0;background:#fafafa;color:#1d1d1f;font:16px/1.55 Georgia,'Times New Roman',serif}
main{max-width:58rem;margin:0 auto;padding:2rem 1.5rem 4rem;background:#fff}
h1,h2,h3{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;line-height:1.25}
h1{font-size:1.8rem;margin-top:0}h2{margin-top:2.4rem;border-bottom:1px solid #ddd;padding-bottom:.2rem}
code,pre{font:.88em/1.4 ui-monospace,SFMono-Regular,Menlo,Consolas,monospace;background:#f3f3f3}
code{padding:0 .2em}pre{padding:.7rem;overflow-x:auto}pre code{padding:0;background:none}
table{border-collapse:collapse;margin:1rem 0;font:.8rem/1.35 system-ui,-apple-system,'Segoe UI',sans-serif}
th,td{border:1px solid #d6d6d6;padding:.25rem .4rem;vertical-align:top;text-align:left}
th{background:#f0f0f0}.wide{overflow-x:auto}
figure{margin:1.5rem 0;text-align:center}figure img{max-width:100%;height:auto}
figcaption{font-size:.9rem;text-align:left;color:#333}figcaption ul{margin:.2rem 0}
.v-reproduced{background:#e3f4e1}.v-partially{background:#fff4d6}.v-not_reproduced{background:#fbe2e2}
.v-needs_hardware{background:#e3ecf8}.v-not_attempted{background:#eee}
nav.toc{font-size:.9rem}blockquote{border-left:3px solid #ccc;margin-left:0;padding-left:1rem;color:#444}
""".strip()


def slug(text: str) -> str:
    """An anchor id for a heading.

    Parameters
    ----------
    text : str
        The heading's plain text.

    Returns
    -------
    str
        Lower case, punctuation dropped, runs of spaces, ``_`` and ``-`` as one ``-``.
    """
    s = re.sub(r"[^\w\s-]", "", text.lower(), flags=re.U)
    return re.sub(r"[\s_-]+", "-", s).strip("-")


def _markdown():
    from markdown_it import MarkdownIt

    return MarkdownIt("commonmark", {"html": True, "typographer": False}).enable("table")


def render(template_text: str, template_name: str = "paper/replication.md", src: Sources | None = None) -> str:
    """The report's HTML page for a template text.

    Parameters
    ----------
    template_text : str
        The Markdown template with placeholders.
    template_name : str
        The template's name in error messages.
    src : Sources, optional
        Where the placeholders read from (the checkout's folders when None).

    Returns
    -------
    str
        The self-contained HTML page.

    Raises
    ------
    ReportError
        On any placeholder that does not resolve (naming the key, the file and
        the line), on unbalanced braces, or on a block placeholder that is not
        alone in its paragraph.
    """
    src = src or Sources()
    inline: list[str] = []
    blocks: list[str] = []

    def fail(line: int, key: str, why: str) -> ReportError:
        return ReportError(f"{template_name}:{line}: placeholder {{{{ {key} }}}} does not resolve: {why}")

    out, pos = [], 0
    for m in PLACEHOLDER.finditer(template_text):
        line = template_text.count("\n", 0, m.start()) + 1
        key, spec = split_placeholder(m.group(1))
        out.append(template_text[pos:m.start()])
        pos = m.end()
        kind = key.partition(":")[0]
        try:
            if kind in BLOCK_KINDS:
                line_start = template_text.rfind("\n", 0, m.start()) + 1
                line_end = template_text.find("\n", m.end())
                line_end = len(template_text) if line_end < 0 else line_end
                if template_text[line_start:m.start()].strip() or template_text[m.end():line_end].strip():
                    raise fail(line, key, "a block placeholder must stand alone on its line")
                blocks.append(block(key, src))
                out.append(f"\n\nqcarblock{len(blocks) - 1:04d}x\n\n")
            else:
                value = resolve(key, src)
                try:
                    inline.append(html.escape(fmt(value, spec), quote=False))
                except (ValueError, TypeError) as exc:
                    raise fail(line, key, f"format {spec!r} does not apply to {value!r}: {exc}") from None
                out.append(f"qcarinline{len(inline) - 1:04d}x")
        except KeyError as exc:
            raise fail(line, key, exc.args[0] if exc.args else str(exc)) from None
    out.append(template_text[pos:])
    text = "".join(out)
    if "{{" in text or "}}" in text:
        line = text.count("\n", 0, text.find("{{" if "{{" in text else "}}")) + 1
        raise ReportError(f"{template_name}: unbalanced '{{{{' or '}}}}' near output line {line}")

    md = _markdown()
    tokens = md.parse(text)
    title, toc = "Replication report", []
    for i, tok in enumerate(tokens):
        if tok.type == "heading_open":
            content = tokens[i + 1].content
            plain = re.sub(r"qcarinline(\d{4})x", lambda mm: html.unescape(inline[int(mm.group(1))]), content)
            plain = re.sub(r"[`*_]", "", plain)
            anchor = slug(plain)
            tok.attrSet("id", anchor)
            if tok.tag == "h1" and title == "Replication report":
                title = plain
            elif tok.tag == "h2":
                toc.append((anchor, plain))
    body = md.renderer.render(tokens, md.options, {})
    body = re.sub(r"<p>qcarblock(\d{4})x</p>", lambda mm: blocks[int(mm.group(1))], body)
    body = re.sub(r"qcarinline(\d{4})x", lambda mm: inline[int(mm.group(1))], body)
    if "qcarblock" in body:
        raise ReportError(f"{template_name}: a block placeholder ended up inside a paragraph or list")
    nav = ('<nav class="toc"><b>Contents</b><ol>'
           + "".join(f'<li><a href="#{_e(a)}">{_e(t)}</a></li>' for a, t in toc) + "</ol></nav>")
    first_h2 = body.find("<h2")
    if first_h2 >= 0:
        body = body[:first_h2] + nav + "\n" + body[first_h2:]
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            f"<title>{_e(title)}</title>\n<style>\n{CSS}\n</style>\n</head>\n<body>\n<main>\n"
            f"{body}</main>\n</body>\n</html>\n")


def build(template: Path = TEMPLATE, out: Path = HTML_OUT, src: Sources | None = None) -> Path:
    """Render ``template`` into ``out`` (UTF-8, LF).

    Parameters
    ----------
    template : Path
        The Markdown template (``paper/replication.md``).
    out : Path
        The HTML file to write (its folder is created).
    src : Sources, optional
        Where the placeholders read from (the checkout's folders when None).

    Returns
    -------
    Path
        ``out``.
    """
    try:
        name = str(template.resolve().relative_to(paths.ROOT))
    except ValueError:
        name = str(template)
    page = render(template.read_text(encoding="utf-8"), name, src)
    return results.write_bytes(out, page.encode("utf-8"))
