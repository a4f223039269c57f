"""The replication report: a Markdown template with placeholders -> one self-contained HTML file.

``paper/replication.md`` is the article's source.  It types no number: every
value is a placeholder ``{{ KIND:KEY | FORMAT }}`` resolved here from the
pipeline's outputs (or from the transcription of the thesis), and a key that
does not resolve is a :class:`ReportError` naming the key, the file and the
line.  The output is deterministic: no timestamps, figures embedded as base64
``data:`` URIs, software versions read from the installed distributions.

Placeholders (inline; ``| FORMAT`` is an optional Python format spec applied
to numbers, element-wise to lists; ``range SPEC`` writes a pair as ``a–b``)

``r:STAGE:PATH``
    ``values.PATH`` of ``results/STAGE.json`` (a ``{value, note}`` leaf gives
    its value; ``PATH.note`` its note; list indices allowed).
``claim:ID:FIELD``
    a field of claim ``ID`` in ``results/claims.json`` (``verdict`` when
    omitted; ``thesis`` and ``reproduced`` are short for ``thesis_value`` and
    ``reproduced_value``).
``count:VERDICT``
    how many claims have that verdict (``count:total``: all).
``thesis:PATH``
    a number of the thesis, from ``src/qcar/data/thesis.yaml`` (``qcar.science.thesis``).
``params:PATH``
    a pipeline parameter from ``params.yaml``.
``caption:N``
    the thesis's caption of its Figure N (``thesis.yaml: captions``).
``version:DIST``
    the installed version of a distribution (``version:python``: the interpreter).
``calc:EXPR``
    arithmetic (``+ - * / **``, ``abs``, ``min``, ``max``, ``[i]``) over
    bracketed placeholders, e.g. ``{{ calc: [r:s:a] / [thesis:b] - 1 | .1% }}``.

Blocks (a placeholder alone in its paragraph)

``table:claims``, ``table:checks``, ``table:claims:VERDICT[,VERDICT]``, ``table:needs_hardware``, ``table:counts``, ``table:versions``
    generated tables (the claim table is ``results/claims.json``, row for row).
``figure:NAME[:N[,N...]]``
    ``figures/NAME.png`` embedded, with the thesis's captions of Figures N
    (``5.4-5.9`` is a range within a chapter; ``-`` for none; without ``:N``
    the numbers are read off the name, ``fig_5_4_to_5_9_...``).

Examples
--------
>>> fmt(0.4534354851, ".2f"), fmt("inf", ".4g"), fmt([1.0, 2.5], ".2g"), fmt([4, 8], "range g"), fmt(True, "")
('0.45', '∞', '[1, 2.5]', '4–8', 'yes')
>>> calc("[a] * 2 + abs(-1)", {"a": 3})
7
"""

from __future__ import annotations

import ast
import base64
import io
import html
import importlib.metadata
import math
import operator
import platform
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from qcar.repro import claims, paths, results

from qcar.science import thesis

TEMPLATE = paths.PAPER / "replication.md"
HTML_OUT = paths.PAPER / "replication.html"
PDF_OUT = paths.PAPER / "replication.pdf"

PLACEHOLDER = re.compile(r"\{\{\s*(.+?)\s*\}\}", re.S)
REF = re.compile(r"\[([a-z]+:[^\[\]]+)\]")
BLOCK_KINDS = ("table", "figure")
INLINE_KINDS = ("r", "claim", "count", "thesis", "params", "caption", "version", "calc")
FIELD_ALIASES = {"thesis": "thesis_value", "reproduced": "reproduced_value"}

# The distributions whose versions the report states (the pinned environment's).
DISTRIBUTIONS = ("qcar", "numpy", "scipy", "control", "slycot", "cvxpy", "clarabel", "mujoco",
                 "matplotlib", "pyyaml", "markdown-it-py", "dvc", "pytest")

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


class ReportError(ValueError):
    """A placeholder that does not resolve (the message names the key, the file and the line)."""


# ---------------------------------------------------------------------------
# values and formatting


def fmt(value: Any, spec: str = "") -> str:
    """A value as text: numbers with ``spec``, ``inf`` as ∞, lists element-wise, booleans yes/no."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if value is None:
        return "—"
    if isinstance(value, (list, tuple)):
        if spec.startswith("range"):   # [a, b] -> "a–b"
            return "–".join(fmt(v, spec[5:].strip()) for v in value)
        return "[" + ", ".join(fmt(v, spec) for v in value) + "]"
    if isinstance(value, str):
        if value in ("inf", "-inf"):
            return "∞" if value == "inf" else "-∞"
        return value
    if isinstance(value, (int, float)):
        if isinstance(value, float) and math.isinf(value):
            return "∞" if value > 0 else "-∞"
        if not spec:
            return str(value) if isinstance(value, int) else f"{value:.6g}"
        return format(value, spec)
    return str(value)


_BINOPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow}
_UNOPS = {ast.USub: operator.neg, ast.UAdd: operator.pos}
_FUNCS = {"abs": abs, "min": min, "max": max, "len": len}


def calc(expr: str, refs: dict[str, Any]) -> Any:
    """Evaluate ``expr`` whose ``[name]`` parts are looked up in ``refs`` (arithmetic only)."""
    names: dict[str, Any] = {}

    def sub(m: re.Match) -> str:
        key = f"_v{len(names)}"
        names[key] = refs[m.group(1)]
        return key

    tree = ast.parse(re.sub(r"\[([^\[\]]+)\]", sub, expr).strip(), mode="eval")

    def ev(node: ast.AST) -> Any:
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return node.value
        if isinstance(node, ast.Name) and node.id in names:
            v = names[node.id]
            return results.as_float(v) if isinstance(v, str) else v
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            return _BINOPS[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _UNOPS:
            return _UNOPS[type(node.op)](ev(node.operand))
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in _FUNCS:
            return _FUNCS[node.func.id](*(ev(a) for a in node.args))
        if isinstance(node, ast.Subscript):
            return ev(node.value)[ev(node.slice)]
        if isinstance(node, (ast.List, ast.Tuple)):
            return [ev(e) for e in node.elts]
        raise ValueError(f"not allowed in calc: {ast.dump(node)[:60]}")

    return ev(tree)


def _walk(node: Any, path: str, what: str) -> Any:
    """Follow a dotted path; a dict key that itself contains dots is matched whole (longest first)."""
    current, parts, i = node, path.split("."), 0
    while i < len(parts):
        part = parts[i]
        if isinstance(current, dict):
            j = next((j for j in range(len(parts), i, -1) if ".".join(parts[i:j]) in current), None)
            if j is not None:
                current, i = current[".".join(parts[i:j])], j
                continue
            if "value" in current:   # a {value, note} leaf: index into its value
                current = current["value"]
                continue
        elif isinstance(current, list) and part.lstrip("-").isdigit() and -len(current) <= int(part) < len(current):
            current, i = current[int(part)], i + 1
            continue
        known = sorted(current)[:12] if isinstance(current, dict) else type(current).__name__
        raise KeyError(f"{what} has no {path!r} (failed at {part!r}; there: {known})")
    if isinstance(current, dict) and "value" in current:
        return current["value"]
    return current


def installed_version(dist: str) -> str:
    """Version of an installed distribution (or of the interpreter for ``python``)."""
    if dist == "python":
        return platform.python_version()
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def expand_figure_numbers(spec: str) -> list[str]:
    """``"4.3,4.8-4.9"`` -> ``['4.3', '4.8', '4.9']`` (ranges within one chapter).

    >>> expand_figure_numbers("5.4-5.6,4.1")
    ['5.4', '5.5', '5.6', '4.1']
    """
    out: list[str] = []
    for part in filter(None, (p.strip() for p in spec.split(","))):
        if part == "-":
            continue
        if "-" in part:
            a, b = part.split("-")
            (ca, na), (cb, nb) = a.split("."), b.split(".")
            if ca != cb or int(nb) < int(na):
                raise ValueError(f"figure range {part!r} must stay within one chapter")
            out += [f"{ca}.{n}" for n in range(int(na), int(nb) + 1)]
        else:
            out.append(part)
    return out


def figure_numbers_from_name(name: str) -> list[str]:
    """The thesis figures a file regenerates, read off its name (``fig_5_4_to_5_9_...``).

    >>> figure_numbers_from_name("fig_5_4_to_5_9_mathematical"), figure_numbers_from_name("fig_4_12_n4s4")
    (['5.4', '5.5', '5.6', '5.7', '5.8', '5.9'], ['4.12'])
    >>> figure_numbers_from_name("fig_rig")
    []
    """
    m = re.match(r"fig_(\d+)_(\d+)(?:_to_(\d+)_(\d+))?(?:_|$)", name)
    if not m:
        return []
    a = f"{m.group(1)}.{m.group(2)}"
    return expand_figure_numbers(f"{a}-{m.group(3)}.{m.group(4)}" if m.group(3) else a)


@dataclass
class Sources:
    """Where the placeholders read from (folders overridable for tests)."""

    results_dir: Path = paths.RESULTS
    figures_dir: Path = paths.FIGURES
    params_path: Path = paths.PARAMS
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    def result(self, stage: str) -> dict[str, Any]:
        if stage not in self._cache:
            path = self.results_dir / f"{stage}.json"
            if not path.exists():
                raise KeyError(f"no result file {path.name} (stage {stage!r})")
            self._cache[stage] = results.read_json(path)
        return self._cache[stage]

    def ledger(self) -> dict[str, Any]:
        return self.result("claims")

    def claim(self, cid: str) -> dict[str, Any]:
        for row in self.ledger()["claims"]:
            if row["id"] == cid:
                return row
        raise KeyError(f"results/claims.json has no claim {cid!r}")

    def params(self) -> dict[str, Any]:
        if "__params__" not in self._cache:
            with open(self.params_path, encoding="utf-8") as fh:
                self._cache["__params__"] = yaml.safe_load(fh)
        return self._cache["__params__"]


def caption(number: str) -> str:
    """The thesis's caption of its Figure ``number`` (from the transcription)."""
    return str(thesis.value(f"captions.fig_{number.replace('.', '_')}"))


def resolve(key: str, src: Sources) -> Any:
    """The raw value of an inline placeholder key (``KIND:...``); KeyError if it does not resolve."""
    kind, _, rest = key.partition(":")
    rest = rest.strip()
    if kind not in INLINE_KINDS or not rest:
        raise KeyError(f"unknown placeholder kind {kind!r}; inline kinds: {INLINE_KINDS}, blocks: {BLOCK_KINDS}")
    if kind == "r":
        stage, _, path = rest.partition(":")
        if not path:
            raise KeyError("r: needs STAGE:PATH")
        return _walk(src.result(stage)["values"], path, f"results/{stage}.json values")
    if kind == "claim":
        cid, _, fld = rest.partition(":")
        if not fld:   # also accept ID.FIELD with the longest claim id that matches
            ids = sorted((r["id"] for r in src.ledger()["claims"]), key=len, reverse=True)
            match = next((i for i in ids if rest == i or rest.startswith(i + ".")), None)
            if match is None:
                raise KeyError(f"results/claims.json has no claim {rest!r}")
            cid, fld = match, rest[len(match) + 1:] or "verdict"
        row = src.claim(cid)
        fld = FIELD_ALIASES.get(fld, fld)
        if fld not in row:
            raise KeyError(f"claim {cid!r} has no field {fld!r}; fields: {sorted(row)}")
        return row[fld]
    if kind == "count":
        ledger = src.ledger()
        if rest == "total":
            return ledger["total"]
        if rest == "checks":
            return ledger["total_checks"]
        if rest.startswith("checks."):
            return ledger["check_counts"][rest[len("checks."):]]
        if rest not in ledger["counts"]:
            raise KeyError(f"no verdict {rest!r}; verdicts: {claims.VERDICTS}")
        return ledger["counts"][rest]
    if kind == "thesis":
        try:
            return thesis.value(rest)
        except thesis.ThesisKeyError as exc:
            raise KeyError(str(exc)) from None
    if kind == "params":
        results.note_param_read(rest)
        return _walk(src.params(), rest, "params.yaml")
    if kind == "caption":
        try:
            return caption(rest)
        except thesis.ThesisKeyError as exc:
            raise KeyError(str(exc)) from None
    if kind == "version":
        return installed_version(rest)
    # calc
    refs = {m.group(1): resolve(m.group(1).strip(), src) for m in REF.finditer(rest)}
    try:
        return calc(rest, refs)
    except (ValueError, TypeError, ZeroDivisionError, SyntaxError, IndexError) as exc:
        raise KeyError(f"calc expression {rest!r} failed: {exc}") from None


def split_placeholder(body: str) -> tuple[str, str]:
    """``"r:s:x | .3g"`` -> ``("r:s:x", ".3g")``."""
    key, _, spec = body.partition("|")
    return key.strip(), spec.strip()


def placeholders(text: str) -> list[tuple[int, str]]:
    """(line number, body) of every placeholder in a template text."""
    return [(text.count("\n", 0, m.start()) + 1, m.group(1)) for m in PLACEHOLDER.finditer(text)]


# ---------------------------------------------------------------------------
# generated blocks


def _e(x: Any) -> str:
    return html.escape(str(x), quote=True)


def _table(header: list[str], rows: list[list[str]], cls: str = "", row_attrs: list[str] | None = None) -> str:
    head = "".join(f"<th>{_e(h)}</th>" for h in header)
    body = []
    for i, row in enumerate(rows):
        attrs = row_attrs[i] if row_attrs else ""
        body.append(f"<tr{attrs}>" + "".join(row) + "</tr>")
    c = f' class="{cls}"' if cls else ""
    return f'<div class="wide"><table{c}><thead><tr>{head}</tr></thead><tbody>' + "".join(body) + "</tbody></table></div>"


def claims_table(ledger: dict[str, Any], only: tuple[str, ...] | None = None, category: str = "thesis") -> str:
    """The claim-by-claim table of one category (``only``: those verdicts), one row per claim."""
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
    return _table(header, rows, "claims", attrs).replace("<table", f'<table id="{table_id}"', 1)


def counts_table(ledger: dict[str, Any]) -> str:
    """Verdict counts: claims of the thesis and replication checks side by side."""
    checks = ledger.get("check_counts", {})
    rows = [[f'<td class="v-{v}">{v}</td>', f"<td>{ledger['counts'].get(v, 0)}</td>", f"<td>{checks.get(v, 0)}</td>"]
            for v in claims.VERDICTS]
    rows.append(["<td><b>total</b></td>", f"<td><b>{ledger['total']}</b></td>",
                 f"<td><b>{ledger.get('total_checks', 0)}</b></td>"])
    return _table(["verdict", "claims of the thesis", "replication checks"], rows,
                  "counts").replace("<table", '<table id="count-table"', 1)


def versions_table() -> str:
    rows = [["<td>Python</td>", f"<td>{_e(installed_version('python'))}</td>"]]
    rows += [[f"<td>{_e(d)}</td>", f"<td>{_e(installed_version(d))}</td>"] for d in DISTRIBUTIONS]
    return _table(["software", "version"], rows, "versions")


def compact_png(raw: bytes) -> bytes:
    """The figure re-encoded with a 256-colour palette (no dithering): line plots look the same at
    about 40 % of the bytes, which keeps the committed report small.  Deterministic."""
    from PIL import Image

    im = Image.open(io.BytesIO(raw)).convert("RGB")
    out = io.BytesIO()
    im.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(out, format="PNG",
                                                                                           optimize=True)
    return out.getvalue()


def figure_block(name: str, numbers: list[str], src: Sources) -> str:
    """One figure as an embedded PNG with the thesis's captions of the figures it regenerates."""
    path = src.figures_dir / f"{name}.png"
    if not path.exists():
        raise KeyError(f"no figure {path.name} in {src.figures_dir}")
    data = base64.b64encode(compact_png(path.read_bytes())).decode("ascii")
    caps = [f"<li>Thesis Fig. {_e(n)}: “{_e(caption(n))}”</li>" for n in numbers]
    thesis_part = (f"<ul>{''.join(caps)}</ul>" if caps else " (no figure of the thesis corresponds)")
    return (f'<figure id="{_e(name)}" data-figure="{_e(name)}">'
            f'<img alt="figures/{_e(name)}.png" src="data:image/png;base64,{data}">'
            f"<figcaption><code>figures/{_e(name)}.png</code>{thesis_part}</figcaption></figure>")


def block(key: str, src: Sources) -> str:
    """The HTML of a block placeholder."""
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


# ---------------------------------------------------------------------------
# rendering


def slug(text: str) -> str:
    """An anchor id for a heading.

    >>> slug("What needs the hardware?")
    'what-needs-the-hardware'
    """
    s = re.sub(r"[^\w\s-]", "", text.lower(), flags=re.U)
    return re.sub(r"[\s_-]+", "-", s).strip("-")


def _markdown():
    from markdown_it import MarkdownIt

    return MarkdownIt("commonmark", {"html": True, "typographer": False}).enable("table")


def render(template_text: str, template_name: str = "paper/replication.md", src: Sources | None = None) -> str:
    """The report's HTML for a template text (raises :class:`ReportError` on any unresolved key)."""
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
                    raise KeyError("a block placeholder must stand alone on its line")
                blocks.append(block(key, src))
                out.append(f"\n\nqcarblock{len(blocks) - 1:04d}x\n\n")
            else:
                value = resolve(key, src)
                try:
                    inline.append(html.escape(fmt(value, spec), quote=False))
                except (ValueError, TypeError) as exc:
                    raise KeyError(f"format {spec!r} does not apply to {value!r}: {exc}") from None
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
    """Render ``template`` into ``out`` (UTF-8, LF); return the path."""
    try:
        name = str(template.resolve().relative_to(paths.ROOT))
    except ValueError:
        name = str(template)
    page = render(template.read_text(encoding="utf-8"), name, src)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(page.encode("utf-8"))
    return out


def referenced_files(template_text: str) -> set[str]:
    """Repository paths a template reads through its placeholders (for the DVC stage's deps)."""
    found = {"results/claims.json"} if re.search(r"\{\{\s*(claim|count|table:(claims|counts|needs))", template_text) else set()
    for _, body in placeholders(template_text):
        key, _ = split_placeholder(body)
        for k in [key] + [m.group(1) for m in REF.finditer(key)]:
            kind, _, rest = k.partition(":")
            if kind == "r":
                found.add(f"results/{rest.partition(':')[0].strip()}.json")
            elif kind in ("claim", "count"):
                found.add("results/claims.json")
            elif kind == "figure":
                found.add(f"figures/{rest.partition(':')[0].strip()}.png")
    return found


# ---------------------------------------------------------------------------
# optional PDF


def pdf_toolchain() -> tuple[str, list[str]] | None:
    """The first available HTML -> PDF route: ``(name, argv template)``, or None."""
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
            return (browser, [browser, "--headless", "--disable-gpu", "--no-sandbox", "--print-to-pdf={pdf}", "{html}"])
    return None


def build_pdf(html_path: Path = HTML_OUT, pdf_path: Path = PDF_OUT, timeout_s: float = 300) -> str:
    """Make the PDF if a toolchain is on this machine; return a one-line message either way (never raises)."""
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
