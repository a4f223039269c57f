"""The notebooks teach: they compute what they show (no pipeline notes printed), end with exercises
whose answers are in a closed cell and with a check against the pipeline and the thesis, and
their code and output lines fit the page."""

from __future__ import annotations

import ast
import json
import re

import nbformat
import pytest

from qcar.repro import notebooks, paths, results

SOURCES = notebooks.sources()
NAMES = [s.stem for s in SOURCES]


def _code_cells(src):
    return [c for c in notebooks.read(src).cells if c.cell_type == "code"]


def _subscripts(code: str) -> list[str]:
    """The string keys subscripted anywhere in ``code`` (``x["note"]`` gives ``note``)."""
    keys = []
    for node in ast.walk(ast.parse(code)):
        if isinstance(node, ast.Subscript) and isinstance(node.slice, ast.Constant) \
                and isinstance(node.slice.value, str):
            keys.append(node.slice.value)
    return keys


@pytest.mark.parametrize("src", SOURCES, ids=NAMES)
def test_notebook_prints_no_precomputed_note(src):
    # a stage's "note" is its prose about a result: a notebook derives the result instead
    for i, cell in enumerate(_code_cells(src), start=1):
        assert "note" not in _subscripts(cell.source), f"code cell {i} reads a pipeline note"
    assert not any("read_json" in c.source and "claims" not in c.source for c in _code_cells(src)), \
        "a notebook reads a stage's result file instead of computing the result"


def test_the_note_finder_finds_a_note():
    assert "note" in _subscripts('print(formulas["damping"]["note"])')
    assert _subscripts('print(x.note, "note")') == []


@pytest.mark.parametrize("src", SOURCES, ids=NAMES)
def test_notebook_has_exercises_answers_closed_and_ends_with_the_check(src):
    nb = notebooks.read(src)
    md = [c.source for c in nb.cells if c.cell_type == "markdown"]
    exercises = [s for s in md if s.startswith("## Exercises")]
    assert len(exercises) == 1, "one Exercises section"
    n = len(re.findall(r"^\d+\. ", exercises[0], re.M))
    assert 3 <= n <= 4, f"{n} exercises"
    answers = [c for c in nb.cells if notebooks.ANSWERS_TAG in c.metadata.get("tags", [])]
    assert len(answers) == 1 and answers[0].cell_type == "code"
    assert answers[0].metadata.get("jupyter", {}).get("source_hidden") is True
    # every numbered exercise has a numbered answer
    assert {f"# {i}." for i in range(1, n + 1)} <= {ln[:4] for ln in answers[0].source.splitlines()}
    assert nb.cells.index(answers[0]) > nb.cells.index(next(c for c in nb.cells if c.source in exercises))
    last = nb.cells[-1]
    assert last.cell_type == "code" and "notebooks.check_table(" in last.source


@pytest.mark.parametrize("src", SOURCES, ids=NAMES)
def test_code_lines_fit_the_page(src):
    for i, cell in enumerate(_code_cells(src), start=1):
        long = [ln for ln in cell.source.splitlines() if len(ln) > notebooks.OUTPUT_WIDTH]
        assert not long, f"code cell {i}: {len(long[0])} characters: {long[0][:60]!r}"


@pytest.mark.parametrize("src", SOURCES, ids=NAMES)
def test_committed_outputs_fit_the_page(src):
    nb = nbformat.read(paths.NOTEBOOKS_EXECUTED / f"{src.stem}.ipynb", as_version=4)
    for i, cell in enumerate(nb.cells, start=1):
        for out in cell.get("outputs", []):
            text = out.get("text", "") or out.get("data", {}).get("text/plain", "")
            if "text/markdown" in out.get("data", {}):
                continue   # a table: the browser wraps its cells
            long = [ln for ln in "".join(text).splitlines() if len(ln) > notebooks.OUTPUT_WIDTH]
            assert not long, f"cell {i}: an output line of {len(long[0])} characters: {long[0][:60]!r}"


def _ledger() -> dict:
    return {r["id"]: r for r in results.read_json(paths.CLAIMS_JSON)["claims"]}


def _rows(table: str) -> dict[str, list[str]]:
    rows = {}
    for line in table.splitlines()[2:]:
        cells = [c.strip() for c in line.strip("|").split(" | ")]
        rows[re.search(r"`([^`]+)`", cells[0]).group(1)] = cells
    return rows


def test_check_table_compares_with_the_pipeline_and_keeps_the_ledgers_verdict():
    ledger = _ledger()
    scalar = next(k for k, r in ledger.items() if r["kind"] == "scalar" and isinstance(r["reproduced_value"], float)
                  and r["reproduced_value"] > 0 and r.get("surrogate_value") is None)
    vector = next(k for k, r in ledger.items() if r["kind"] == "vector" and len(r["reproduced_value"]) > 3)
    x = ledger[scalar]["reproduced_value"]
    table = notebooks.check_table({scalar: x, vector: ledger[vector]["reproduced_value"], "table_4_1.count": None})
    rows = _rows(table)
    assert table.splitlines()[0] == "| claim | thesis | pipeline | here | here vs pipeline | verdict |"
    assert list(rows) == [scalar, vector, "table_4_1.count"]
    assert rows[scalar][4] == "=" and rows[vector][4] == "=" and rows["table_4_1.count"][3:5] == ["–", "–"]
    for cid, cells in rows.items():
        assert cells[5] == f"**{ledger[cid]['verdict']}**"
    # off by 3 %: the relative difference is shown, not a match
    assert _rows(notebooks.check_table({scalar: 1.03 * x}))[scalar][4] == "0.03"
    flipped = [not v for v in [True, False]]
    assert "≠" in notebooks.check_table({"table_4_2.ranking_in_thesis_table": flipped})
    with pytest.raises(KeyError, match="nosuch.claim"):
        notebooks.check_table({"nosuch.claim": 1.0})


def test_an_answers_cell_renders_closed_and_keeps_its_state_through_normalise():
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# t"),
                                         nbformat.v4.new_code_cell("x = 1"),
                                         nbformat.v4.new_code_cell("print(42)")])
    nb.cells[2].metadata = {"tags": [notebooks.ANSWERS_TAG], "jupyter": {"source_hidden": True},
                            "execution": {"iopub.execute_input": "2026-01-01T00:00:00Z"}}
    nb.cells[2].outputs = [nbformat.v4.new_output("stream", name="stdout", text="42\n")]
    clean = notebooks.normalise(nb, name="t")
    assert dict(clean.cells[2].metadata) == {"tags": [notebooks.ANSWERS_TAG], "jupyter": {"source_hidden": True}}
    assert dict(clean.cells[1].metadata) == {}
    page = notebooks.to_html(clean, title="t")
    closed = re.findall(r"<details class=\"answers\">(.*?)</details>", page, re.S)
    assert len(closed) == 1 and "42" in closed[0] and "x = 1" not in closed[0]
    assert "<details open" not in page
