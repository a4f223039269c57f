"""The replication report as a PDF article: ``paper/replication.md`` -> Typst markup -> ``paper/replication.pdf``.

The article is typeset from the same template and the same numbers as the
HTML report: placeholders are resolved by
:mod:`qcar.repro.report.placeholders` (an unresolved one is the same
:class:`~qcar.repro.report.placeholders.ReportError`), the Markdown is parsed
by markdown-it-py and each node is written as Typst markup, and the block
placeholders become Typst tables and figures.  The compiler is the ``typst``
wheel (the ``repro`` extra), so nothing on the machine besides the pinned
packages takes part: it is given only the fonts embedded in the wheel (no
system fonts), the figures under the repository root (``/figures/NAME.png``,
no absolute path reaches the PDF), and ``date: none`` (the PDF carries no
creation date).  Two builds give the same bytes.

The layout follows ReScience C: a title block with the replicated work and
how the article was made, then the template's sections (summary, the work,
methods, results with the claim table, figures, errata, limitations, what
needs the hardware, how to reproduce with the software versions).

Examples
--------
>>> escape("a*b_c #1 [x] 1/2")
'a\\\\*b\\\\_c \\\\#1 \\\\[x\\\\] 1\\\\/2'
>>> string('say "hi" \\\\ bye')
'"say \\\\"hi\\\\" \\\\\\\\ bye"'
"""

from __future__ import annotations

import re
import struct
from pathlib import Path
from typing import Any

from qcar.repro import claims, paths
from qcar.repro.report.figures import expand_figure_numbers, figure_numbers_from_name
from qcar.repro.report.placeholders import BLOCK_KINDS, PLACEHOLDER, ReportError, fmt, resolve, split_placeholder
from qcar.repro.report.sources import Sources, caption, installed_version
from qcar.repro.report.tables import DISTRIBUTIONS

from qcar.science import thesis

__all__ = ["PDF_OUT", "PREAMBLE", "block", "build_pdf", "claim_cards", "compile_pdf", "counts_table", "escape", "figure",
           "render_typst", "string", "versions_table"]

PDF_OUT = paths.PAPER / "replication.pdf"

# Verdict -> (background, accent): the HTML report's colours, and a darker stripe for the claim cards.
_VERDICT_COLOURS = {
    "reproduced": ("#e3f4e1", "#3c8d3a"), "partially": ("#fff4d6", "#c08a00"),
    "not_reproduced": ("#fbe2e2", "#b83232"), "inconclusive": ("#efe6f7", "#7b4fa8"),
    "needs_hardware": ("#e3ecf8", "#3867a8"), "not_attempted": ("#eeeeee", "#777777"),
}

# Figures are drawn at one dpi, so one scale for all (pixels per text width) keeps their lettering
# the same size on every page; the widest fill the text block, and none is taller than this
# fraction of its width (an overview of six panels would otherwise run off the page).
_FIGURE_PX_PER_TEXT_WIDTH = 1550
_MAX_FIGURE_WIDTH = 0.96
_MAX_FIGURE_HEIGHT_PER_WIDTH = 1.2

PREAMBLE = r"""
#set document(title: __TITLE__, author: "qcar replication", date: none)
#set page(paper: "a4", margin: (x: 2.1cm, top: 2.2cm, bottom: 2.2cm),
  header: context { if counter(page).get().first() > 1 [
    #set text(size: 7.5pt, fill: luma(90)); #__SHORT__ #h(1fr) ReScience C-style replication ] },
  footer: context [ #set text(size: 8pt); #h(1fr) #counter(page).display("1 / 1", both: true) #h(1fr) ])
#set text(font: "Libertinus Serif", size: 10pt, lang: "en", hyphenate: true)
#set par(justify: true, leading: 0.58em, spacing: 0.9em)
#show raw: set text(font: "DejaVu Sans Mono", size: 0.82em)
#show raw.where(block: true): block.with(fill: luma(244), inset: 6pt, radius: 2pt, width: 100%)
#set heading(numbering: "1.1")
#show heading.where(level: 1): it => { v(0.9em); set text(size: 13pt); it; v(0.3em) }
#show heading.where(level: 2): it => { v(0.5em); set text(size: 11pt); it; v(0.15em) }
#set list(indent: 0.6em, spacing: 0.65em)
#set table(stroke: 0.4pt + luma(190), inset: (x: 4pt, y: 3pt))
#show table: set text(size: 8.5pt)
#show table: set par(justify: false)
#set figure(numbering: none)
#show figure.caption: set text(size: 8.5pt)
#show figure.caption: set par(justify: false)
#show link: set text(fill: rgb("#1f4e8c"))

#let verdict-colours = (__COLOURS__)
#let badge(v) = box(fill: rgb(verdict-colours.at(v).at(0)), inset: (x: 3pt, y: 1.5pt), radius: 2pt,
  text(size: 7.5pt, font: "DejaVu Sans Mono", v))
#let field(name, body) = if body != none [#text(fill: luma(90), size: 7.5pt, name) #body]
// One claim of the ledger: id and verdict, the sentence, the values side by side, the note below.
#let claim(id: "", source: [], verdict: "", statement: [], thesis: [], reproduced: [], range: none,
           surrogate: none, unit: none, note: none, anchor: none, target: none) = {
  let body = block(width: 100%, breakable: false, inset: (left: 6pt, y: 3pt), above: 0.5em, below: 0.5em,
    stroke: (left: 2.2pt + rgb(verdict-colours.at(verdict).at(1))), {
    set par(justify: false, spacing: 0.45em)
    set text(size: 8.5pt)
    grid(columns: (1fr, auto), column-gutter: 6pt,
      [#let shown = text(weight: "bold", raw(id))
       #if target != none { link(label(target), shown) } else { shown } #h(0.4em) #text(fill: luma(80), source)],
      badge(verdict))
    statement
    linebreak()
    field("thesis", thesis); h(1em); field("reproduced", reproduced)
    if range != none { h(1em); field("range over the inputs", range) }
    if surrogate != none { h(1em); field("simulated surrogate", surrogate) }
    if unit != none { h(1em); field("unit", unit) }
    if note != none { linebreak(); text(size: 7.8pt, fill: luma(60), note) }
  })
  if anchor != none [#body #label(anchor)] else { body }
}
"""

# Typst markup's special characters; each is written with a backslash so that template text stays text.
_SPECIAL = re.compile(r"([\\*_#$@<>\[\]~`=+\-/'\";])")


def escape(text: str) -> str:
    """Plain text as Typst markup that typesets exactly that text.

    Parameters
    ----------
    text : str
        The text.

    Returns
    -------
    str
        Every character Typst's markup gives a meaning (``* _ # $ @ < > [ ] ~ ` = + - / ' " ; \\``)
        escaped with a backslash, and a leading ``N.`` (an enumeration in Typst) too.
    """
    out = _SPECIAL.sub(r"\\\1", text)
    return re.sub(r"^(\s*\d+)\.", r"\1\\.", out)


def string(text: str) -> str:
    """A Python string as a Typst string literal.

    Parameters
    ----------
    text : str
        The text.

    Returns
    -------
    str
        The quoted literal, with backslashes, quotes and newlines escaped.
    """
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _content(markup: str) -> str:
    return f"[{markup}]"


def _code(text: str, breakable: bool = True) -> str:
    # Long file paths and keys would overrun the line: allow a break after / . _ (zero-width spaces;
    # not in headings, whose text is also the PDF's outline).
    shown = re.sub(r"([/._])", "\\1\u200b", text) if breakable and len(text) > 24 else text
    return f"#raw({string(shown)});"   # the ";" ends the expression: text after it stays text


# ---------------------------------------------------------------------------
# the generated blocks


def _value(v: Any) -> str:
    return escape(claims._short(v))


def _claim_link(cid: str, shown: str) -> str:
    return f"#link(label({string('claim-' + cid)}), {shown});"


def _claim_card(row: dict[str, Any], full: bool, linked: bool = False) -> str:
    surrogate = row.get("surrogate_value")
    rng = claims.range_text(row)
    args = [f"id: {string(row['id'])}", f"source: {_content(escape(row['source']))}",
            f"verdict: {string(row['verdict'])}", f"statement: {_content(escape(row['statement']))}",
            f"thesis: {_content(_value(row['thesis_value']))}",
            f"reproduced: {_content(_value(row['reproduced_value']))}"]
    if rng not in ("-", ""):
        args.append(f"range: {_content(escape(rng))}")
    if surrogate is not None:
        args.append(f"surrogate: {_content(_value(surrogate))}")
    if row.get("unit") and row["unit"] != "-":
        args.append(f"unit: {_content(escape(row['unit']))}")
    if linked:
        args.append(f"target: {string('claim-' + row['id'])}")
    if full:
        args += [f"note: {_content(escape(row['note']))}" if row.get("note") else "note: none",
                 f"anchor: {string('claim-' + row['id'])}"]
    return "#claim(" + ", ".join(args) + ")"


def claim_cards(ledger: dict[str, Any], only: tuple[str, ...] | None = None, category: str = "thesis",
                linked: bool = False) -> str:
    """The claims of one category as cards, in the ledger's order.

    Parameters
    ----------
    ledger : dict
        The claims ledger (``results/claims.json``).
    only : tuple of str, optional
        Only the claims with these verdicts (all when None).  Only the full
        list carries the notes and the ``claim-ID`` labels; a filtered one
        is the short form (the note is in the full list).
    category : str
        ``"thesis"`` or ``"check"``.
    linked : bool
        Whether a filtered list's ids link to the full list's cards (only
        when the document has the full list).

    Returns
    -------
    str
        Typst markup.
    """
    rows = [r for r in ledger["claims"] if r["category"] == category and (not only or r["verdict"] in only)]
    return "\n".join(_claim_card(r, full=not only, linked=linked and bool(only)) for r in rows) + "\n"


def counts_table(ledger: dict[str, Any]) -> str:
    """The verdict counts, claims of the thesis and replication checks side by side.

    Parameters
    ----------
    ledger : dict
        The claims ledger.

    Returns
    -------
    str
        A Typst table: one row per verdict and a total.
    """
    checks = ledger.get("check_counts", {})
    cells = ["table.header([*verdict*], [*claims of the thesis*], [*replication checks*])"]
    for v in claims.VERDICTS:
        cells += [f"table.cell(fill: rgb({string(_VERDICT_COLOURS[v][0])}), raw({string(v)}))",
                  f"[{ledger['counts'].get(v, 0)}]", f"[{checks.get(v, 0)}]"]
    cells += ["[*total*]", f"[*{ledger['total']}*]", f"[*{ledger.get('total_checks', 0)}*]"]
    return "#align(center, table(columns: 3, align: (left, right, right),\n  " + ",\n  ".join(cells) + "))\n"


def versions_table() -> str:
    """The installed versions of Python, of the report's distributions and of the typesetter.

    Returns
    -------
    str
        A Typst table in three column pairs.
    """
    items = [("Python", installed_version("python"))] + [(d, installed_version(d)) for d in (*DISTRIBUTIONS, "typst")]
    cells = ["table.header(" + ", ".join(["[*software*], [*version*]"] * 3) + ")"]
    cells += [f"raw({string(name)}), [{escape(ver)}]" for name, ver in items]
    cells += ["[], []"] * (-len(items) % 3)
    return "#align(center, table(columns: 6, " + ",\n  ".join(cells) + "))\n"


def _png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        raise KeyError(f"{path.name} is not a PNG file")
    return struct.unpack(">II", head[16:24])


def figure(name: str, numbers: list[str], src: Sources) -> str:
    """One figure from ``figures/`` with the thesis's captions of the figures it regenerates.

    Parameters
    ----------
    name : str
        The figure's file stem in ``src.figures_dir``.
    numbers : list of str
        The thesis figures it regenerates.
    src : Sources
        Where the figure is read from; it must lie under the repository root
        (Typst reads it as ``/figures/NAME.png`` relative to that root).

    Returns
    -------
    str
        A Typst ``figure``.

    Raises
    ------
    KeyError
        If the figure file does not exist, is not a PNG or lies outside the repository root.
    """
    path = src.figures_dir / f"{name}.png"
    if not path.exists():
        raise KeyError(f"no figure {path.name} in {src.figures_dir}")
    w, h = _png_size(path)
    width = min(_MAX_FIGURE_WIDTH, w / _FIGURE_PX_PER_TEXT_WIDTH, _MAX_FIGURE_HEIGHT_PER_WIDTH * w / h)
    try:
        rel = path.resolve().relative_to(paths.ROOT.resolve()).as_posix()
    except ValueError:
        raise KeyError(f"figure {path} is not under the repository root {paths.ROOT} (Typst reads figures from there)") from None
    caps = "".join(f" Thesis Fig. {escape(n)}: “{escape(caption(n))}”." for n in numbers)
    cap = _code(rel) + (" —" + caps if caps else " — no figure of the thesis corresponds.")
    return (f"#figure(image({string('/' + rel)}, width: {width * 100:.1f}%), placement: none,\n"
            f"  caption: [{cap}]) #label({string('fig-' + name)})\n")


def block(key: str, src: Sources, linked: bool = False) -> str:
    """The Typst markup of a block placeholder (the same keys as the HTML report's).

    Parameters
    ----------
    key : str
        The placeholder's key (``table:...`` or ``figure:...``).
    src : Sources
        Where the ledger and the figures are read from.
    linked : bool
        Whether filtered claim lists link their ids to the full list's cards.

    Returns
    -------
    str
        Typst markup.

    Raises
    ------
    KeyError
        If the kind, the table, a verdict, the figure or a caption is unknown.
    """
    kind, _, rest = key.partition(":")
    if kind == "table":
        if rest == "claims":
            return claim_cards(src.ledger())
        if rest == "checks":
            return claim_cards(src.ledger(), category="check")
        if rest == "needs_hardware":
            return claim_cards(src.ledger(), only=("needs_hardware",), linked=linked)
        if rest.startswith("claims:"):
            only = tuple(v.strip() for v in rest[len("claims:"):].split(","))
            bad = [v for v in only if v not in claims.VERDICTS]
            if bad:
                raise KeyError(f"unknown verdict(s) {bad}; verdicts: {claims.VERDICTS}")
            return claim_cards(src.ledger(), only=only, linked=linked)
        if rest == "counts":
            return counts_table(src.ledger())
        if rest == "versions":
            return versions_table()
        raise KeyError(f"unknown table {rest!r}; tables: claims, checks, needs_hardware, counts, versions")
    if kind == "figure":
        name, sep, nums = rest.partition(":")
        try:
            numbers = expand_figure_numbers(nums) if sep else figure_numbers_from_name(name.strip())
            return figure(name.strip(), numbers, src)
        except thesis.ThesisKeyError as exc:
            raise KeyError(str(exc)) from None
    raise KeyError(f"unknown block kind {kind!r}")


# ---------------------------------------------------------------------------
# Markdown -> Typst


_INLINE = re.compile(r"qcarinline(\d{4})x")
_BLOCK = re.compile(r"qcarblock(\d{4})x")


class _Writer:
    """Markdown syntax tree -> Typst markup, with the resolved placeholders put back."""

    def __init__(self, inline: list[str], blocks: list[str], anchored: set[str] = frozenset()):
        self.inline, self.blocks, self.anchored = inline, blocks, anchored
        self.title: str | None = None
        self.lead: str | None = None
        self.in_heading = False

    def text(self, s: str) -> str:
        parts = _INLINE.split(s)   # odd items are placeholder indices
        return "".join(escape(p) if i % 2 == 0 else escape(self.inline[int(p)]) for i, p in enumerate(parts))

    def plain(self, s: str) -> str:
        return _INLINE.sub(lambda m: self.inline[int(m.group(1))], s)

    def inlines(self, node) -> str:
        out = []
        for c in node.children:
            t = c.type
            if t == "text":
                out.append(self.text(c.content))
            elif t == "code_inline":
                code = self.plain(c.content)
                shown = _code(code, breakable=not self.in_heading)
                # A claim id in the text links to its card (where the document has the full list).
                linkable = code in self.anchored and not self.in_heading
                out.append(_claim_link(code, shown[1:-1]) if linkable else shown)
            elif t in ("softbreak", "hardbreak"):
                out.append(" " if t == "softbreak" else " \\\n")
            elif t == "em":
                out.append(f"#emph[{self.inlines(c)}];")
            elif t == "strong":
                out.append(f"#strong[{self.inlines(c)}];")
            elif t == "link":
                href = c.attrs.get("href", "")
                inner = self.inlines(c)
                # Links into the repository mean nothing in a PDF on its own: the text stays, with the path.
                out.append(f"#link({string(href)})[{inner}];" if re.match(r"https?:", href) else inner)
            elif t == "image":
                out.append(self.text(c.content))
            elif t == "html_inline":
                continue
            else:
                out.append(self.inlines(c) if c.children else self.text(c.content))
        return "".join(out)

    def blocks_of(self, node, tight: bool = False) -> str:
        return "\n\n".join(filter(None, (self.block(c, tight) for c in node.children)))

    def block(self, node, tight: bool = False) -> str:
        t = node.type
        if t == "heading":
            level = int(node.tag[1])
            self.in_heading = True
            inner = self.inlines(node.children[0])
            self.in_heading = False
            if level == 1 and self.title is None:
                self.title = self.plain(node.children[0].content)
                return ""
            return "=" * (level - 1) + " " + inner
        if t == "paragraph":
            raw = node.children[0].content if node.children else ""
            m = _BLOCK.fullmatch(raw.strip())
            if m:
                return self.blocks[int(m.group(1))]
            inner = self.inlines(node.children[0])
            if self.title is not None and self.lead is None and not tight:
                self.lead = inner   # the paragraph under the title: the replicated work, in the title block
                return ""
            return inner
        if t in ("bullet_list", "ordered_list"):
            items = [f"[{self.blocks_of(li, tight=True)}]" for li in node.children]
            if t == "bullet_list":
                return "#list(\n  " + ",\n  ".join(items) + ")"
            start = int(node.attrs.get("start", 1))
            return f"#enum(start: {start},\n  " + ",\n  ".join(items) + ")"
        if t in ("fence", "code_block"):
            lang = (node.info or "").strip().split(" ")[0] if t == "fence" else ""
            return (f"#raw(block: true, lang: {string(lang)}, {string(self.plain(node.content).rstrip())})"
                    if lang else f"#raw(block: true, {string(self.plain(node.content).rstrip())})")
        if t == "blockquote":
            return f"#quote(block: true)[{self.blocks_of(node)}]"
        if t == "table":
            rows = [tr for part in node.children for tr in part.children]
            ncol = max(len(tr.children) for tr in rows)
            head = node.children[0].type == "thead"
            cells = []
            for i, tr in enumerate(rows):
                row = [f"[{self.inlines(td.children[0]) if td.children else ''}]" for td in tr.children]
                row += ["[]"] * (ncol - len(row))
                if i == 0 and head:
                    cells.append("table.header(" + ", ".join(f"strong({c})" for c in row) + ")")
                else:
                    cells += row
            return f"#align(center, table(columns: {ncol},\n  " + ",\n  ".join(cells) + "))"
        if t == "hr":
            return "#line(length: 100%, stroke: 0.4pt + luma(160))"
        if t in ("html_block",):
            return ""
        return self.blocks_of(node)


def _substitute(template_text: str, template_name: str, src: Sources,
                linked: bool = False) -> tuple[str, list[str], list[str]]:
    """The template with each placeholder replaced by a marker, and the resolved values and blocks.

    Inline values are formatted as the HTML report formats them (:func:`fmt`);
    block placeholders must stand alone on their line, as there.
    """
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
        try:
            if key.partition(":")[0] in BLOCK_KINDS:
                line_start = template_text.rfind("\n", 0, m.start()) + 1
                line_end = template_text.find("\n", m.end())
                line_end = len(template_text) if line_end < 0 else line_end
                if template_text[line_start:m.start()].strip() or template_text[m.end():line_end].strip():
                    raise fail(line, key, "a block placeholder must stand alone on its line")
                blocks.append(block(key, src, linked))
                out.append(f"\n\nqcarblock{len(blocks) - 1:04d}x\n\n")
            else:
                value = resolve(key, src)
                try:
                    inline.append(fmt(value, spec))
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
    return text, inline, blocks


def render_typst(template_text: str, template_name: str = "paper/replication.md", src: Sources | None = None) -> str:
    """The article's Typst source for a template text.

    Parameters
    ----------
    template_text : str
        The Markdown template with placeholders (``paper/replication.md``).
    template_name : str
        The template's name in error messages.
    src : Sources, optional
        Where the placeholders read from (the checkout's folders when None).

    Returns
    -------
    str
        A complete Typst document (its figures are read from the repository root).

    Raises
    ------
    ReportError
        On a placeholder that does not resolve (naming the key, the file and
        the line), on unbalanced braces, on a block placeholder that is not
        alone on its line or that ended up inside a paragraph or list.
    """
    from markdown_it import MarkdownIt
    from markdown_it.tree import SyntaxTreeNode

    src = src or Sources()
    ledger = src.ledger()
    # The full lists carry the cards' labels; links may point only at cards the document has.
    full = {cat for cat, key in (("thesis", "claims"), ("check", "checks"))
            if re.search(r"\{\{\s*table:" + key + r"\s*\}\}", template_text)}
    anchored = {r["id"] for r in ledger["claims"] if r["category"] in full}
    text, inline, blocks = _substitute(template_text, template_name, src, linked="thesis" in full)
    md = MarkdownIt("commonmark", {"html": True, "typographer": False}).enable("table")
    writer = _Writer(inline, blocks, anchored)
    body = writer.blocks_of(SyntaxTreeNode(md.parse(text)))
    if "qcarblock" in body:
        raise ReportError(f"{template_name}: a block placeholder ended up inside a paragraph or list")
    title = writer.title or "Replication report"
    colours = ", ".join(f"{v}: ({string(a)}, {string(b)})" for v, (a, b) in _VERDICT_COLOURS.items())
    preamble = (PREAMBLE.replace("__TITLE__", string(title)).replace("__SHORT__", _content(escape(title)))
                .replace("__COLOURS__", colours))
    said = {"needs_hardware": "need the rig", "not_reproduced": "not reproduced", "not_attempted": "not attempted"}
    facts = [
        ("Claims", f"{ledger['total']} of the thesis ("
                   + ", ".join(f"{ledger['counts'][v]} {said.get(v, v)}" for v in claims.VERDICTS if ledger["counts"].get(v))
                   + f") and {ledger.get('total_checks', 0)} replication checks"),
        ("Typeset", escape(f"with typst {installed_version('typst')} from paper/replication.md, the template of the "
                           "HTML edition paper/replication.html (the same text and numbers)")),
    ]
    grid = ",\n  ".join(f"text(fill: luma(80), [{escape(k)}]), [{v}]" for k, v in facts)
    head = (f"#block(width: 100%, below: 1.2em, {{\n"
            f"  text(size: 8pt, fill: luma(90), tracking: 0.06em, upper[ReScience C-style replication])\n"
            f"  v(0.2em)\n  text(size: 17pt, weight: \"bold\", [{escape(title)}])\n  v(0.5em)\n"
            f"  line(length: 100%, stroke: 0.5pt)\n"
            f"  block(above: 0.6em, below: 0.7em, [{writer.lead or ''}])\n"
            f"  grid(columns: (auto, 1fr), column-gutter: 10pt, row-gutter: 5pt, inset: (y: 1pt),\n"
            f"  {grid})\n  line(length: 100%, stroke: 0.5pt)\n}})\n")
    return preamble + "\n" + head + "\n" + body + "\n"


def compile_pdf(typst_source: str, root: Path | None = None) -> bytes:
    """Typeset a Typst document with the ``typst`` wheel, using only the fonts it embeds.

    Parameters
    ----------
    typst_source : str
        The document.
    root : Path, optional
        The folder Typst resolves ``/...`` paths against (the repository root when None).

    Returns
    -------
    bytes
        The PDF.

    Raises
    ------
    ReportError
        If Typst reports an error (its message and hints are given).
    """
    import typst

    fonts = typst.Fonts(include_system_fonts=False, include_embedded_fonts=True)
    compiler = typst.Compiler(root=str(root or paths.ROOT), font_paths=fonts, ignore_system_fonts=True)
    try:
        pdf = compiler.compile(input=typst_source.encode("utf-8"), format="pdf")
    except typst.TypstError as exc:
        hints = "; ".join(getattr(exc, "hints", []) or [])
        raise ReportError(f"typst failed: {getattr(exc, 'message', exc)}{' (' + hints + ')' if hints else ''}") from None
    return pdf


def build_pdf(template: Path | None = None, out: Path = PDF_OUT, src: Sources | None = None) -> Path:
    """Render the template as a PDF article into ``out``.

    Parameters
    ----------
    template : Path, optional
        The Markdown template (``paper/replication.md`` when None).
    out : Path
        The PDF to write (its folder is created).
    src : Sources, optional
        Where the placeholders read from (the checkout's folders when None).

    Returns
    -------
    Path
        ``out``.
    """
    template = template or paths.PAPER / "replication.md"
    try:
        name = str(template.resolve().relative_to(paths.ROOT))
    except ValueError:
        name = str(template)
    pdf = compile_pdf(render_typst(template.read_text(encoding="utf-8"), name, src))
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(pdf)
    return out
