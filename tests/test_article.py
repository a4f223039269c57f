"""The PDF article: it opens, has the template's sections, states the ledger's counts and verdicts, and is byte-stable.

The PDF is built twice from the committed template and results (into a
temporary folder) and read back with pypdf; the references are the
template's own headings and ``results/claims.json``.
"""

from __future__ import annotations

import json
import re
from collections import Counter

import pytest

from qcar.repro import claims, paths
from qcar.repro.report import article
from qcar.repro.report.placeholders import ReportError

pypdf = pytest.importorskip("pypdf", reason="pypdf (the dev extra) reads the PDF back")
pytest.importorskip("typst", reason="the typst wheel (the repro extra) typesets the PDF")

TEMPLATE = paths.PAPER / "replication.md"
# The ReScience C sections the article must have (the template's headings, by a word each).
REQUIRED_SECTIONS = ("Summary", "original work", "replicated and how", "Results", "Figures", "Errata",
                     "needs the hardware", "How to reproduce")
VERDICT_AT_END = re.compile(r"\b(" + "|".join(sorted(claims.VERDICTS, key=len, reverse=True)) + r")$")


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    folder = tmp_path_factory.mktemp("article")
    first = article.build_pdf(TEMPLATE, folder / "a.pdf").read_bytes()
    second = article.build_pdf(TEMPLATE, folder / "b.pdf").read_bytes()
    reader = pypdf.PdfReader(folder / "a.pdf")
    text = "\n".join(p.extract_text() for p in reader.pages).replace("\u200b", "")
    return {"bytes": (first, second), "reader": reader, "text": text}


@pytest.fixture(scope="module")
def ledger():
    return json.loads((paths.RESULTS / "claims.json").read_text(encoding="utf-8"))


def _plain(title: str) -> str:
    """A heading without its section number, code marks or zero-width break points."""
    return re.sub(r"^[\d.]+\s+", "", title.replace("\u200b", "")).replace("`", "").strip()


def test_two_builds_give_the_same_bytes_and_no_date_or_local_path(built):
    first, second = built["bytes"]
    assert first[:5] == b"%PDF-" and first == second
    assert b"/CreationDate" not in first and b"/ModDate" not in first
    for local in {str(paths.ROOT), str(paths.ROOT.resolve()), "/tmp/"}:
        assert local.encode() not in first
        assert local not in built["text"]


def test_only_the_fonts_inside_the_typst_wheel_are_used(built):
    # PostScript names of the wheel's embedded families (Libertinus Serif, New Computer Modern, DejaVu Sans
    # Mono): a system font here would make the PDF depend on the machine.
    wheel = ("LibertinusSerif", "NewCM", "DejaVuSansMono")
    used = set()
    for page in built["reader"].pages:
        fonts = page.get("/Resources", {}).get("/Font", {})
        used |= {str(fonts[k].get("/BaseFont")).lstrip("/").split("+", 1)[-1] for k in fonts}
    assert used and all(name.startswith(wheel) for name in used), sorted(used)


def test_sections_are_the_templates_headings(built):
    template_h2 = [_plain(h) for h in re.findall(r"^## (.+)$", TEMPLATE.read_text(encoding="utf-8"), re.M)]
    outline = [_plain(o.title) for o in built["reader"].outline if not isinstance(o, list)]
    assert outline == template_h2
    for word in REQUIRED_SECTIONS:
        assert any(word in h for h in outline), f"no section with {word!r} in {outline}"
    first_page = built["reader"].pages[0].extract_text()
    title = re.search(r"^# (.+)$", TEMPLATE.read_text(encoding="utf-8"), re.M).group(1)
    assert " ".join(title.split()[:6]) in " ".join(first_page.split())
    assert built["reader"].metadata.title == title


def test_verdict_table_equals_the_ledgers_counts(built, ledger):
    text = built["text"]
    start = text.index("verdict claims of the thesis replication checks")
    table = text[start:start + 600]
    for v in claims.VERDICTS:
        m = re.search(rf"^{v} (\d+) (\d+)$", table, re.M)
        assert m, f"no row for {v} in the verdict table"
        assert (int(m.group(1)), int(m.group(2))) == (ledger["counts"][v], ledger["check_counts"][v]), v
    assert re.search(rf"^total {ledger['total']} {ledger['total_checks']}$", table, re.M)


def _cards(text: str, ids: set[str]) -> dict[str, str]:
    """Claim id -> the verdict on its card: the first line that starts with the id, up to the line ending in a verdict."""
    lines, found = text.splitlines(), {}
    for i, line in enumerate(lines):
        head = line.split(" ", 1)[0]
        if head in ids and head not in found:
            for follow in lines[i:i + 4]:   # a long source wraps onto the next lines before the verdict
                m = VERDICT_AT_END.search(follow.strip())
                if m:
                    found[head] = m.group(1)
                    break
    return found


def test_every_claim_has_its_card_with_its_verdict(built, ledger):
    text = built["text"]
    results_part = text[text.index("Results, claim by claim"):text.index("Replication checks.")]
    ids = {r["id"] for r in ledger["claims"]}
    for cid in ids:
        assert cid in text, cid
    cards = _cards(results_part, ids)
    thesis_rows = {r["id"]: r["verdict"] for r in ledger["claims"] if r["category"] == "thesis"}
    assert cards.keys() == thesis_rows.keys()
    assert cards == thesis_rows
    counted = Counter(cards.values())
    assert {v: counted.get(v, 0) for v in claims.VERDICTS} == ledger["counts"]
    checks_part = text[text.index("Replication checks."):]
    check_rows = {r["id"]: r["verdict"] for r in ledger["claims"] if r["category"] == "check"}
    assert _cards(checks_part, set(check_rows)) == check_rows


def test_every_figure_of_the_template_is_in_the_pdf(built):
    names = re.findall(r"\{\{\s*figure:([a-z0-9_]+)", TEMPLATE.read_text(encoding="utf-8"))
    assert names
    # Image XObjects counted from the pages' resources (not decoded: that would take seconds).
    images = set()
    for page in built["reader"].pages:
        xobjects = page.get("/Resources", {}).get("/XObject", {})
        images |= {xobjects.raw_get(k).idnum for k in xobjects if xobjects[k].get("/Subtype") == "/Image"}
    assert len(images) == len(names)
    for name in names:
        assert f"figures/{name}.png" in built["text"], name


def test_escaping_keeps_markup_characters_as_text(tmp_path):
    text = "# T\n\nlead\n\n## S\n\nA *b* and `c_d` with 1/2 # $x$ @y a < b > c [w] ~ = + - 'q' \"r\"; (s)\n"
    src = article.render_typst(text)
    pdf = article.compile_pdf(src)
    (tmp_path / "x.pdf").write_bytes(pdf)
    page = pypdf.PdfReader(tmp_path / "x.pdf").pages[0].extract_text()
    assert "A b and c_d with 1/2 # $x$ @y a < b > c [w] ~ = + - 'q' \"r\"; (s)" in page


def test_an_unresolved_placeholder_names_key_and_line():
    with pytest.raises(ReportError, match=r"x\.md:3: placeholder \{\{ r:nosuch:value \}\}"):
        article.render_typst("# T\n\n{{ r:nosuch:value }}\n", "x.md")
