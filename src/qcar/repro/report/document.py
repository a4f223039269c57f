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

__all__ = ["CSS", "HTML_OUT", "LINKED_ROOTS", "SCRIPT", "TEMPLATE", "build", "link_references", "render", "slug"]

TEMPLATE = paths.PAPER / "replication.md"
HTML_OUT = paths.PAPER / "replication.html"

CSS = """
body{margin:0;background:#fafafa;color:#1d1d1f;font:16px/1.55 Georgia,'Times New Roman',serif}
main{max-width:58rem;margin:0 auto;padding:2rem 1.5rem 4rem;background:#fff;overflow-wrap:break-word}
h1,h2,h3,h4{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;line-height:1.25}
h1{font-size:1.8rem;margin-top:0}h2{margin-top:2.4rem;border-bottom:1px solid #ddd;padding-bottom:.2rem}
h4{font-size:1rem;margin:1.6rem 0 .3rem}h4 .count{font-weight:normal;color:#555}
a{color:#0b5394}a:hover{text-decoration:underline}
code,pre{font:.88em/1.4 ui-monospace,SFMono-Regular,Menlo,Consolas,monospace;background:#f3f3f3}
code{padding:0 .2em;overflow-wrap:anywhere}pre{padding:.7rem;overflow-x:auto;white-space:pre-wrap}
pre code{padding:0;background:none}
table{border-collapse:collapse;margin:1rem 0;font:.8rem/1.35 system-ui,-apple-system,'Segoe UI',sans-serif}
th,td{border:1px solid #d6d6d6;padding:.25rem .4rem;vertical-align:top;text-align:left;overflow-wrap:anywhere}
th{background:#f0f0f0}td.num{text-align:right}.wide{max-width:100%;overflow-x:auto}
figure{margin:1.5rem 0;text-align:center}figure img{max-width:100%;height:auto}
figcaption{font-size:.9rem;text-align:left;color:#333}figcaption ul{margin:.2rem 0}
.v-reproduced{background:#e3f4e1}.v-partially{background:#fff4d6}.v-not_reproduced{background:#fbe2e2}
.v-inconclusive{background:#efe6f7}.v-needs_hardware{background:#e3ecf8}.v-not_attempted{background:#eee}
.badge,.verdict{display:inline-block;padding:0 .45em;border-radius:.6em;font:600 .78rem/1.5 system-ui,-apple-system,'Segoe UI',sans-serif;white-space:nowrap;color:#1d1d1f}
.claims{font:.88rem/1.45 system-ui,-apple-system,'Segoe UI',sans-serif}
.claims .counts{margin:.2rem 0 .6rem}.filter{margin:.6rem 0;display:flex;flex-wrap:wrap;gap:.3rem;align-items:center}
.filter[hidden]{display:none}.filter button{font:inherit;font-size:.8rem;border:1px solid #bbb;border-radius:.3rem;background:#fff;padding:.1rem .5rem;cursor:pointer}
.filter button[aria-pressed=true]{background:#1d1d1f;color:#fff}
article.claim{border:1px solid #ddd;border-left:.4rem solid #bbb;border-radius:.25rem;padding:.45rem .7rem;margin:.5rem 0;background:#fff}
article.claim.v-reproduced{border-left-color:#3c9a3c}article.claim.v-partially{border-left-color:#d9a300}
article.claim.v-not_reproduced{border-left-color:#c73a3a}article.claim.v-inconclusive{border-left-color:#8a5cb8}
article.claim.v-needs_hardware{border-left-color:#3f6fb5}article.claim.v-not_attempted{border-left-color:#999}
article.claim:target{outline:2px solid #0b5394}
article.claim header{display:flex;flex-wrap:wrap;gap:.2rem .6rem;align-items:baseline}
article.claim .cid{color:inherit;text-decoration:none}article.claim .source{color:#555}
article.claim .statement{margin:.3rem 0;font:1rem/1.45 Georgia,'Times New Roman',serif}
dl.values{display:grid;grid-template-columns:repeat(auto-fill,minmax(10rem,1fr));gap:.1rem 1rem;margin:.3rem 0}
dl.values div{min-width:0}dl.values dt{font-size:.72rem;color:#666;text-transform:uppercase;letter-spacing:.03em}
dl.values dd{margin:0;font-variant-numeric:tabular-nums;overflow-wrap:anywhere}
article.claim .note{margin:.3rem 0 0;color:#333;overflow-wrap:anywhere}
nav.toc{font-size:.9rem}blockquote{border-left:3px solid #ccc;margin-left:0;padding-left:1rem;color:#444}
@media (max-width:40rem){main{padding:1rem .8rem 3rem}}
@media print{
@page{margin:15mm 14mm}
body{background:#fff;font-size:10pt}main{max-width:none;padding:0}
*{-webkit-print-color-adjust:exact;print-color-adjust:exact}
nav.toc,.filter{display:none!important}
article.claim[hidden],section.chapter[hidden]{display:block!important}
article.claim,figure,tr,dl.values{break-inside:avoid}h2,h3,h4{break-after:avoid}
a{color:inherit;text-decoration:none}
figure img{max-height:22cm}dl.values{grid-template-columns:repeat(auto-fill,minmax(7.5rem,1fr))}
}
""".strip()

# Only a verdict filter for the claim lists; the page reads completely without it (and without any script).
SCRIPT = """
document.querySelectorAll('.claims .filter').forEach(function (bar) {
  var list = bar.parentNode;
  function show(v) {
    bar.querySelectorAll('button').forEach(function (b) { b.setAttribute('aria-pressed', String(b.dataset.show === v)); });
    list.querySelectorAll('article.claim').forEach(function (a) { a.hidden = v !== 'all' && a.dataset.verdict !== v; });
    list.querySelectorAll('section.chapter').forEach(function (s) { s.hidden = !s.querySelector('article.claim:not([hidden])'); });
  }
  bar.addEventListener('click', function (ev) { var b = ev.target.closest('button'); if (b) show(b.dataset.show); });
  window.addEventListener('hashchange', function () {
    var t = document.getElementById(decodeURIComponent(location.hash.slice(1)));
    if (t && list.contains(t) && t.hidden) { show('all'); t.scrollIntoView(); }
  });
  bar.hidden = false;
  show('all');
});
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


# Code spans naming a path under these (or one of these files) link to it, relative to paper/.
LINKED_ROOTS = ("analysis/", "benchmarks/", "data/", "figures/", "mjcf/", "notebooks/", "paper/", "results/", "src/",
                "tests/", "README.md", "dvc.yaml", "params.yaml", "requirements.lock", "pyproject.toml")

_OUTSIDE_LINKS = re.compile(r"(<a\b[^>]*>.*?</a>)", re.S)
_CODE = re.compile(r"<code>([^<]+)</code>")


def link_references(body: str, claim_ids: set[str]) -> str:
    """Code spans that name a claim link to its block; those that name a repository path link to the file.

    Parameters
    ----------
    body : str
        The page's HTML body.
    claim_ids : set of str
        The ids of ``results/claims.json``: ``<code>ID</code>`` becomes a link to ``#claim-ID``.

    Returns
    -------
    str
        The body, with spans already inside a link left alone.  Paths are
        linked relative to ``paper/`` (``results/x.md`` -> ``../results/x.md``);
        paths with wildcards or spaces are not.
    """
    def code(m: re.Match) -> str:
        text = html.unescape(m.group(1))
        if text in claim_ids:
            return f'<a class="claimref" href="#claim-{_e(text)}">{m.group(0)}</a>'
        if text.startswith(LINKED_ROOTS) and not re.search(r"[\s*?<>]", text) and ".." not in text:
            href = text[len("paper/"):] if text.startswith("paper/") else "../" + text
            return f'<a class="path" href="{_e(href)}">{m.group(0)}</a>'
        return m.group(0)

    parts = _OUTSIDE_LINKS.split(body)
    # Odd parts are whole <a>...</a> elements (the split's captured group): a link inside a link is not allowed.
    return "".join(p if i % 2 else _CODE.sub(code, p) for i, p in enumerate(parts))


def _markdown():
    from markdown_it import MarkdownIt

    return MarkdownIt("commonmark", {"html": True, "typographer": False}).enable("table")


def _verdict_of(key: str, src: Sources) -> str | None:
    """The claim id when ``key`` is a claim's verdict (``claim:ID``, ``claim:ID:verdict``, ``claim:ID.verdict``)."""
    kind, _, rest = key.partition(":")
    if kind != "claim":
        return None
    rest = rest.strip()
    for suffix in (":verdict", ".verdict"):
        rest = rest.removesuffix(suffix)
    ids = {r["id"] for r in src.ledger()["claims"]}
    return rest if rest in ids else None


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
                    text = html.escape(fmt(value, spec), quote=False)
                except (ValueError, TypeError) as exc:
                    raise fail(line, key, f"format {spec!r} does not apply to {value!r}: {exc}") from None
                cid = _verdict_of(key, src)
                inline.append(f'<a class="claimref" href="#claim-{_e(cid)}">{text}</a>' if cid else text)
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
            plain = re.sub(r"<[^>]+>|[`*_]", "", plain)
            anchor = slug(plain)
            tok.attrSet("id", anchor)
            if tok.tag == "h1" and title == "Replication report":
                title = plain
            elif tok.tag == "h2":
                toc.append((anchor, plain))
    body = md.renderer.render(tokens, md.options, {})
    body = re.sub(r"<p>qcarblock(\d{4})x</p>", lambda mm: blocks[int(mm.group(1))], body)
    body = re.sub(r"qcarinline(\d{4})x", lambda mm: inline[int(mm.group(1))], body)
    body = link_references(body, {r["id"] for r in src.ledger()["claims"]})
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
            f"{body}</main>\n<script>\n{SCRIPT}\n</script>\n</body>\n</html>\n")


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
