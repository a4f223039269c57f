"""The replication report: placeholders, the claim table against claims.json, embedding, determinism."""

from __future__ import annotations

import re
from html.parser import HTMLParser

import pytest
import yaml

from qcar.repro import claims, paths, results
from qcar.repro.report import blocks, document, figures, placeholders, tables
from qcar.repro.report.placeholders import ReportError, fmt, resolve
from qcar.repro.report.sources import Sources
from qcar.science import thesis

TEMPLATE_TEXT = document.TEMPLATE.read_text(encoding="utf-8")


class _Page(HTMLParser):
    """Claim blocks of every claim list (by list id), <img> sources, figure names and links of a report page."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: dict[str, list[tuple[str, str, dict[str, str]]]] = {}
        self.imgs: list[str] = []
        self.figures: list[str] = []
        self.figure_numbers: list[tuple[str, str]] = []
        self.panels: list[tuple[str, str]] = []
        self.hrefs: list[str] = []
        self.ids: list[str] = []
        self.external: list[str] = []
        self._list: str | None = None
        self._depth = 0
        self._claim: dict | None = None
        self._field: list | None = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.append(a["id"])
        if tag == "div" and "claims" in (a.get("class") or "").split():
            self._list, self._depth = a["id"], 0
            self.tables[self._list] = []
        if tag == "div" and self._list:
            self._depth += 1
        if tag == "article" and self._list and "data-claim" in a:
            self._claim = {"id": a["data-claim"], "verdict": a["data-verdict"], "anchor": a.get("id"), "fields": {}}
        elif self._claim is not None and "data-field" in a:
            self._field = [a["data-field"], []]
        if tag == "img":
            self.imgs.append(a.get("src", ""))
        elif tag == "figure":
            self.figures.append(a.get("data-figure", ""))
            self.figure_numbers.append((a.get("data-figure", ""), a.get("data-numbers", "")))
        elif tag == "a":
            self.hrefs.append(a.get("href", ""))
            if "data-panel" in a:
                self.panels.append((a["data-panel"], a.get("href", "")))
        if tag in ("link", "iframe") or (tag == "script" and "src" in a) or \
                (tag in ("img", "source") and not a.get("src", "").startswith("data:")):
            self.external.append(f"<{tag} {a}>")

    def handle_data(self, data):
        if self._field is not None:
            self._field[1].append(data)

    def handle_endtag(self, tag):
        if self._field is not None and tag in ("span", "code", "p", "dd"):
            self._claim["fields"][self._field[0]] = "".join(self._field[1])
            self._field = None
        elif tag == "article" and self._claim is not None:
            c = self._claim
            self.tables[self._list].append((c["id"], c["verdict"], c["fields"], c["anchor"]))
            self._claim = None
        elif tag == "div" and self._list:
            self._depth -= 1
            if self._depth == 0:
                self._list = None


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
        # Grouped by chapter: the same claims, each once, in the ledger's order within a chapter.
        assert sorted(i for i, *_ in rows) == sorted(r["id"] for r in wanted)
        by_id = {r["id"]: r for r in wanted}
        for cid, verdict, fields, anchor in rows:
            r = by_id[cid]
            assert verdict == r["verdict"] and anchor == f"claim-{cid}", cid
            # The visible text, not just the attributes.
            assert fields["id"] == cid and fields["verdict"] == r["verdict"], cid
            assert fields["statement"] == r["statement"] and fields["source"] == r["source"], cid
            assert fields["unit"] == r["unit"] and fields.get("note", "") == r["note"], cid
            for key in ("thesis", "reproduced"):
                v = r[f"{key}_value"]
                assert fields[key] == ("—" if v is None else claims._short(v)), cid
            assert ("range" in fields) == (r.get("reproduced_range") is not None), cid
            if r.get("surrogate_value") is not None:
                assert fields["reproduced"] == "—" and fields["surrogate"] == claims._short(r["surrogate_value"]), cid
            else:
                assert "surrogate" not in fields, cid
        order = [i for i, *_ in rows]
        for chapter in {tables.chapter_of(r["source"]) for r in wanted}:
            members = [r["id"] for r in wanted if tables.chapter_of(r["source"]) == chapter]
            assert [i for i in order if i in members] == members, chapter


def test_claim_table_is_claims_json_row_for_row(page):
    _check_claim_table(_parse(page), results.read_json(paths.CLAIMS_JSON))


def test_committed_report_matches_claims_json():
    """Like the README's verdict block: the committed HTML must be rebuilt when claims.json changes."""
    committed = document.HTML_OUT.read_text(encoding="utf-8")
    _check_claim_table(_parse(committed), results.read_json(paths.CLAIMS_JSON))


def test_hardware_table_lists_exactly_the_needs_hardware_claims(page):
    ledger = results.read_json(paths.CLAIMS_JSON)
    rows = _parse(page).tables["claims-needs_hardware"]
    assert sorted(i for i, *_ in rows) == sorted(r["id"] for r in ledger["claims"] if r["verdict"] == "needs_hardware")
    assert all(anchor is None for *_, anchor in rows), "the filtered lists link to the full list's anchors"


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


def test_figures_are_in_the_thesis_order(page):
    """Ordered by the first thesis figure each stands for (read off the name for figures of no thesis figure)."""
    order = []
    for name, numbers in _parse(page).figure_numbers:
        first = numbers.split()[0] if numbers else figures.figure_numbers_from_name(name)[0]
        order.append(tuple(int(x) for x in first.split(".")))
    assert len(order) > 20 and order == sorted(order), order


def test_every_link_resolves(page):
    parsed = _parse(page)
    ids = set(parsed.ids)
    local = [h for h in parsed.hrefs if not h.startswith("#")]
    assert not [h for h in local if "://" in h or h.startswith("//")], "links leave the checkout"
    missing = [h for h in local if not (paths.PAPER / h.split("#")[0]).exists()]
    assert local and not missing, f"links to files that do not exist: {missing}"
    dangling = [h for h in parsed.hrefs if h.startswith("#") and h[1:] not in ids]
    assert not dangling, f"links to anchors that do not exist: {dangling[:10]}"


def test_claim_ids_and_paths_in_the_prose_are_links(page):
    ledger = results.read_json(paths.CLAIMS_JSON)
    ids = {r["id"] for r in ledger["claims"]}
    named = set(re.findall(r"`([^`\s]+)`", TEMPLATE_TEXT)) & ids
    assert len(named) > 10   # the errata cite the claims they rest on
    hrefs = set(_parse(page).hrefs)
    assert {f"#claim-{i}" for i in named} <= hrefs, sorted(named - {h[len("#claim-"):] for h in hrefs})
    for path in ("results/tab_5_synthesis.md", "src/qcar/data/thesis.yaml", "mjcf/README.md"):
        assert f'<a class="path" href="../{path}"><code>{path}</code></a>' in page, path
    # The verdict words of the Summary link to the claim they are the verdict of.
    cid = "hinf.mathematical.closed_loop_stable"
    assert f'<a class="claimref" href="#claim-{cid}">{next(r["verdict"] for r in ledger["claims"] if r["id"] == cid)}</a>' in page


def test_link_references_leaves_links_and_other_code_alone():
    body = ('<p><code>a.b</code> <a href="x"><code>a.b</code></a> <code>results/x.md</code> '
            '<code>results/*.json</code> <code>G(s) = 1</code> <code>paper/claims.yaml</code></p>')
    out = document.link_references(body, {"a.b"})
    assert out == ('<p><a class="claimref" href="#claim-a.b"><code>a.b</code></a> <a href="x"><code>a.b</code></a> '
                   '<a class="path" href="../results/x.md"><code>results/x.md</code></a> <code>results/*.json</code> '
                   '<code>G(s) = 1</code> <a class="path" href="claims.yaml"><code>paper/claims.yaml</code></a></p>')


def test_claims_are_grouped_by_chapter_with_their_counts(page):
    ledger = results.read_json(paths.CLAIMS_JSON)
    thesis_rows = [r for r in ledger["claims"] if r["category"] == "thesis"]
    start = page.index('<div class="claims" id="claim-table"')
    block = page[start:page.index('<div class="claims" id="check-table"')]
    sections = re.findall(r'<section class="chapter" id="claim-table-ch(\d+)"><h4>(.*?)</h4>'
                          r'<p class="counts">(.*?)</p>(.*?)</section>', block)
    assert [int(n) for n, *_ in sections] == sorted({tables.chapter_of(r["source"])[0] for r in thesis_rows})
    for n, head, counts, body in sections:
        rows = [r for r in thesis_rows if tables.chapter_of(r["source"])[0] == int(n)]
        assert body.count("<article ") == len(rows) and f"({len(rows)} claim" in head, head
        for v in claims.VERDICTS:
            k = sum(r["verdict"] == v for r in rows)
            assert (f">{k} {v}<" in counts) == bool(k), (head, v)
    # The filter offers each verdict that occurs, with its count.
    for v, k in ledger["counts"].items():
        assert (f'data-show="{v}">{v} ({k})</button>' in block) == bool(k), v


@pytest.mark.parametrize("source,chapter", [
    ("§5.2.1, Appendix A", 5), ("Appendix B vs §4.3.2 and eq. 4.24", 4), ("Table 4.2, §4.4", 4),
    ("eq. 4.46-4.49 vs Appendix B", 4), ("Appendix C", 7), ("Abstract; §5.2", 5),
    ("replication check: two synthesis methods", 9), ("§2.1.3, eq. 2.13 (vs eq. 2.9-2.11)", 2)])
def test_chapter_of_a_source(source, chapter):
    assert tables.chapter_of(source)[0] == chapter


def test_figure_captions_link_the_claims_they_bear_on(page):
    ledger = results.read_json(paths.CLAIMS_JSON)
    fig = page[page.index('<figure id="fig_4_6_sine_test"'):]
    caption = fig[:fig.index("</figure>")]
    wanted = [r["id"] for r in ledger["claims"]
              if r["stage"] == "fig_4_6_sine_test" or "Fig. 4.6" in r["source"]]
    assert wanted and re.findall(r'href="#claim-([^"]+)"', caption) == wanted
    assert figures.cited_figures("§4.3.2, Fig. 4.3-4.4 and 4.8-4.9") == ["4.3", "4.4", "4.8", "4.9"]


def test_versions_table_states_the_python_series_not_the_patch_release(page):
    import platform

    series = tables.python_series(platform.python_version())
    assert re.fullmatch(r"\d+\.\d+\.x", series) and series.startswith(platform.python_version()[:3])
    assert f"<td>Python</td><td>{series}</td>" in page
    assert platform.python_version() not in re.search(r'<table class="versions">.*?</table>', page).group(0)
    with pytest.raises(ValueError, match="python version"):
        tables.python_series("unknown")


def test_limitations_section_is_there(page):
    section = page[page.index('<h2 id="limitations">'):page.index('<h2 id="how-to-reproduce">')]
    for part in ("What the MuJoCo stand-in can say", "What it cannot say", "What needs the rig",
                 "Which readings were chosen"):
        assert part in section, part
    assert f'<a href="#limitations">Limitations</a>' in page   # in the contents


def test_page_carries_a_print_style_and_only_an_inline_script(page):
    assert "@media print" in document.CSS and "@media print" in page
    scripts = re.findall(r"<script([^>]*)>", page)
    assert scripts == [""], scripts   # one inline script, no src
