"""The replication report: placeholders, the claim table against claims.json, embedding, determinism."""

from __future__ import annotations

import re
from html.parser import HTMLParser

import pytest
import yaml

from qcar.repro import paths, results
from qcar.repro.report import blocks, document, placeholders
from qcar.repro.report.placeholders import ReportError, fmt, resolve
from qcar.repro.report.sources import Sources
from qcar.science import thesis

TEMPLATE_TEXT = document.TEMPLATE.read_text(encoding="utf-8")


class _Page(HTMLParser):
    """Rows of every claim table (by table id), <img> sources, and figure names of a report page."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: dict[str, list[tuple[str, str, list[str]]]] = {}
        self.imgs: list[str] = []
        self.figures: list[str] = []
        self.panels: list[tuple[str, str]] = []
        self.external: list[str] = []
        self._table: str | None = None
        self._row: dict | None = None
        self._cell: list[str] | None = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table" and "claims" in (a.get("class") or ""):
            self._table = a["id"]
            self.tables[self._table] = []
        elif tag == "tr" and self._table and "data-claim" in a:
            self._row = {"id": a["data-claim"], "verdict": a["data-verdict"], "cells": []}
        elif tag == "td" and self._row is not None:
            self._cell = []
        elif tag == "img":
            self.imgs.append(a.get("src", ""))
        elif tag == "figure":
            self.figures.append(a.get("data-figure", ""))
        elif tag == "a" and "data-panel" in a:
            self.panels.append((a["data-panel"], a.get("href", "")))
        if tag in ("script", "link", "iframe") or (tag in ("img", "source") and not a.get("src", "").startswith("data:")):
            self.external.append(f"<{tag} {a}>")

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            self._row["cells"].append("".join(self._cell))
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.tables[self._table].append((self._row["id"], self._row["verdict"], self._row["cells"]))
            self._row = None
        elif tag == "table":
            self._table = None


def _parse(page: str) -> _Page:
    p = _Page()
    p.feed(page)
    return p


@pytest.fixture(scope="module")
def page() -> str:
    return document.render(TEMPLATE_TEXT)


def _check_claim_table(parsed: _Page, ledger: dict) -> None:
    for table, category in (("claim-table", "thesis"), ("check-table", "check")):
        rows = parsed.tables[table]
        wanted = [r for r in ledger["claims"] if r["category"] == category]
        assert [(i, v) for i, v, _ in rows] == [(r["id"], r["verdict"]) for r in wanted]
        for (cid, verdict, cells), r in zip(rows, wanted):
            assert cells[0] == cid and cells[8] == verdict, cid   # the visible cells, not just the attributes
            assert cells[2] == r["statement"], cid
            if r.get("surrogate_value") is not None:
                assert cells[4] == "None" and cells[6] != "-", cid   # surrogates in their own column


def test_claim_table_is_claims_json_row_for_row(page):
    _check_claim_table(_parse(page), results.read_json(paths.CLAIMS_JSON))


def test_committed_report_matches_claims_json():
    """Like the README's verdict block: the committed HTML must be rebuilt when claims.json changes."""
    committed = document.HTML_OUT.read_text(encoding="utf-8")
    _check_claim_table(_parse(committed), results.read_json(paths.CLAIMS_JSON))


def test_hardware_table_lists_exactly_the_needs_hardware_claims(page):
    ledger = results.read_json(paths.CLAIMS_JSON)
    rows = _parse(page).tables["claims-needs_hardware"]
    assert [i for i, _, _ in rows] == [r["id"] for r in ledger["claims"] if r["verdict"] == "needs_hardware"]


def test_every_placeholder_of_the_template_resolves():
    src = Sources()
    found = placeholders.placeholders(TEMPLATE_TEXT)
    assert len(found) > 100
    for line, body in found:
        key, spec = placeholders.split_placeholder(body)
        if key.partition(":")[0] in placeholders.BLOCK_KINDS:
            assert blocks.block(key, src), (line, key)
        else:
            fmt(resolve(key, src), spec)   # raises with the key named


@pytest.mark.parametrize("body,named", [
    ("{{ r:tab_5_hinf_norms:mathematical.no_such_value }}", "mathematical.no_such_value"),
    ("{{ r:no_such_stage:x }}", "no_such_stage"),
    ("{{ claim:no.such.claim:verdict }}", "no.such.claim"),
    ("{{ thesis:hinf_norms.quantum }}", "hinf_norms.quantum"),
    ("{{ caption:9.99 }}", "9.99"),
    ("{{ nonsense:x }}", "nonsense"),
    ("{{ figure:fig_does_not_exist }}", "fig_does_not_exist"),
    ("{{ table:nope }}", "nope"),
])
def test_unknown_key_is_an_error_naming_key_file_and_line(body, named):
    text = "# T\n\nline one\n\nvalue " + body + "\n" if not body.startswith(("{{ figure", "{{ table")) else "# T\n\nline one\n\n" + body + "\n"
    with pytest.raises(ReportError) as exc:
        document.render(text, "paper/some_template.md")
    msg = str(exc.value)
    assert named in msg and "paper/some_template.md:5" in msg, msg


def test_values_and_formats():
    src = Sources()
    hinf = results.read_json(paths.result("tab_5_hinf_norms"))["values"]
    assert resolve("r:tab_5_hinf_norms:mathematical.closed_loop_peak_gain", src) == \
        hinf["mathematical"]["closed_loop_peak_gain"]["value"]
    ledger = results.read_json(paths.CLAIMS_JSON)
    first = ledger["claims"][0]
    assert resolve(f"claim:{first['id']}", src) == first["verdict"]
    assert resolve(f"claim:{first['id']}.reproduced", src) == first["reproduced_value"]
    assert resolve("count:total", src) == ledger["total"]
    assert fmt("inf", ".3g") == "∞"
    out = document.render("# T\n\nx {{ calc: [thesis:tuned_parameters.m_s_kg] / [thesis:tuned_parameters.m_u_kg] | .2f }}\n")
    assert "x 2.00" in out


def test_figures_are_embedded_and_every_figure_is_in_the_report(page):
    parsed = _parse(page)
    assert parsed.imgs and all(s.startswith("data:image/png;base64,") for s in parsed.imgs)
    assert not parsed.external
    assert not re.search(r"""(src|href)=["']https?://""", page)
    ids = re.findall(r' id="([^"]+)"', page)
    assert len(ids) == len(set(ids)), "HTML ids must be unique"
    # One-figure panels of an overview are linked beside it (relative to paper/), the rest embedded.
    for stem, href in parsed.panels:
        assert (paths.PAPER / href).resolve() == paths.figure(stem).resolve() and paths.figure(stem).exists(), href
    shown = parsed.figures + [stem for stem, _ in parsed.panels]
    assert sorted(set(shown)) == sorted(p.stem for p in paths.FIGURES.glob("*.png")), \
        "every figure in figures/ must appear in paper/replication.md (add a {{ figure:... }} block)"
    assert not set(parsed.figures) & {stem for stem, _ in parsed.panels}, "a figure is embedded and linked as a panel"


def test_build_is_deterministic(tmp_path):
    a = document.build(out=tmp_path / "a.html").read_bytes()
    b = document.build(out=tmp_path / "b.html").read_bytes()
    assert a == b
    assert b"\r\n" not in a


def test_paper_stage_depends_on_everything_the_template_reads():
    stage = yaml.safe_load(paths.DVC_YAML.read_text())["stages"]["paper"]
    deps = set(stage["deps"])
    assert {"analysis/paper.py", "src/qcar/repro/report/placeholders.py", "paper/replication.md", "requirements.lock"} <= deps  # versions table
    missing = placeholders.referenced_files(TEMPLATE_TEXT) - deps
    assert not missing, f"add to the paper stage's deps in dvc.yaml: {sorted(missing)}"
    keys = set(re.findall(r"params:([A-Za-z0-9_.]+?)\s*[|\]}]", TEMPLATE_TEXT))
    declared = [p for p in stage.get("params", []) if isinstance(p, str)]
    assert keys and all(any(k == d or k.startswith(d + ".") for d in declared) for k in keys), (keys, declared)
    assert [list(o)[0] for o in stage["outs"]] == ["paper/replication.html", "paper/replication.pdf",
                                                  "results/reads/paper.json"]


def test_template_types_no_numbers():
    """Outside placeholders, code and references (§, Fig., eq., ...), the prose holds no number."""
    s = placeholders.PLACEHOLDER.sub(" ", TEMPLATE_TEXT)
    s = re.sub(r"```.*?```", " ", s, flags=re.S)
    s = re.sub(r"`[^`]*`", " ", s)
    s = re.sub(r"\]\([^)]*\)", "]", s)
    refs = (r"(?:§|Figs?\.|Figures?|Tables?|[Ee]qs?\.|Appendix|Chapters?)\s*\d+(?:\.\d+)*"
            r"(?:\s*(?:[-–,]|and|…)\s*\d+(?:\.\d+)*)*")
    s = re.sub(refs, " ", s)
    s = re.sub(r"§\d+(?:\.\d+)*(?:[-–]\d+(?:\.\d+)*)?", " ", s)
    tokens = set(re.findall(r"[\w./²³¹₀-]*\d[\w./²³¹₀-]*", s))
    numbers = {t for t in tokens if not re.search(r"[A-Za-z_]", t)}
    # 0 and 1 as structure (D12 = 0, "prints 1", road 1), the thesis's year, Python 3.11, ISO 8608 / 2631-1.
    assert numbers <= {"0", "1", "2-norms", "2015", "3.11", "8608", "2631-1"}, sorted(numbers)


def test_readme_commands_are_the_reports_and_ci_s():
    block = re.search(r"```bash\n(.*?)```", paths.README.read_text(encoding="utf-8"), re.S).group(1)
    commands = [c for c in block.splitlines() if c.strip()]
    assert len(commands) == 2
    ci = (paths.ROOT / ".ci" / "run").read_text(encoding="utf-8")
    for c in commands:
        assert c in TEMPLATE_TEXT
        assert c in ci


@pytest.mark.skipif(not paths.THESIS_TEXT.exists(), reason="thesis text not beside this checkout")
def test_captions_are_the_thesis_captions():
    text = paths.THESIS_TEXT.read_text(encoding="utf-8")
    caps = {k: v for k, v in thesis.value("captions").items() if k != "source"}
    assert len(caps) >= 30
    for key, node in caps.items():
        number = key.removeprefix("fig_").replace("_", ".")
        assert re.search(rf"^Figure {re.escape(number)}:? {re.escape(node['value'])}\s*$", text, re.M), key
