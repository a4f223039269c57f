"""Reader-facing outputs name none of the project's internal work items.

A reader of the results, the report, the notebooks or the READMEs has no access
to the project's work tracker, so "examined by issue 4", "hardware via issue 6"
or "a later issue checks it" tell them nothing; they need the stage, the
section or the file instead.  The scanner is tested on planted text first, so
that the repository test passing means something.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from qcar.repro import paths

# "issue 4", "issues 3-5", "issue #6", "issue#6"; "(#4)"; "ticket 12", "work item 3", "PR #7";
# "a later issue", "planned in issue ..."
PATTERNS = (
    re.compile(r"\bissues?(?:\s+#?\s*|\s*#\s*)\d+", re.IGNORECASE),
    re.compile(r"\(#\d+\)"),
    re.compile(r"\b(?:tickets?|work[- ]items?|pull requests?|milestones?)(?:\s+#?\s*|\s*#\s*)\d+", re.IGNORECASE),
    re.compile(r"\bPRs?(?:\s+#?\s*|\s*#\s*)\d+"),   # case-sensitive: base64 images hold "Pr7" and the like
    re.compile(r"\b(?:later|future|next|previous|separate|follow-up|upcoming) (?:issues?|work items?|tickets?)\b",
               re.IGNORECASE),
    re.compile(r"\bplanned (?:in|for|by) (?:an? |the )?(?:\w+ )?(?:issues?|tickets?|work items?)\b", re.IGNORECASE),
)

# What a reader sees: generated results, the report, the notebooks and their executed copies, the READMEs,
# and the ledger whose notes, sources and planned_in texts go into results/claims.json.
OUTPUT_GLOBS = ("results/*", "paper/*.md", "paper/*.html", "paper/claims.yaml", "notebooks/*.py",
                "notebooks/executed/*", "README.md", "mjcf/README.md", "src/qcar/hardware/*.md",
                "data/recordings/README.md")


def find_work_items(text: str) -> list[tuple[int, str]]:
    """(line number, matched text) of every work-item mention in ``text``."""
    hits = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        for pat in PATTERNS:
            hits += [(lineno, m.group(0)) for m in pat.finditer(line)]
    return hits


def output_files(root: Path) -> list[Path]:
    """The reader-facing text files under ``root`` (binary files, e.g. figures, are skipped)."""
    out = []
    for pattern in OUTPUT_GLOBS:
        for path in sorted(root.glob(pattern)):
            if path.is_file() and b"\0" not in path.read_bytes()[:8192]:
                out.append(path)
    return out


def scan(root: Path) -> list[str]:
    """``file:line: match`` for every work-item mention in the outputs under ``root``."""
    found = []
    for path in output_files(root):
        text = path.read_text(encoding="utf-8", errors="replace")
        found += [f"{path.relative_to(root)}:{n}: {m!r}" for n, m in find_work_items(text)]
    return found


@pytest.mark.parametrize("text", [
    "whether a controller stabilises the loop is examined by issue 4",
    "surrogate shown: ...; hardware via issue 6",
    "replication (issue 3): MJCF rig vs the §4.2 state-space model",
    "over every plant and ε; issue 4 asks for ≤ 1 %",
    "the report as one screen (Issue 7).",
    "see issues 3 and 5",
    "tracked in issue #12",
    "done in issue#2",
    "the rig adapter (#6)",
    "`not_attempted` (a later issue checks it)",
    "not checked yet; planned in issue 8",
    "not checked yet; planned for the hardware ticket",
    "see PR #41 and work item 3",
    "merged as PR 7",
])
def test_scanner_finds_planted_work_items(text):
    assert find_work_items(text), text


@pytest.mark.parametrize("text", [
    "Table 4.1 peaks at its lowest frequency (3 rad/s)",
    "§4.3.2, eq. 4.46, Fig. 4.6, Appendix B",
    "the thesis's tissue 4 of the seat",                        # 'issue' inside a word
    "the issue of conditioning is why the plant is regularised",  # the English word, no number
    "colour #333 in the stylesheet; run 2 of 5",
    "iVBORw0KGgo/Pr7AAAPr168/ticket5xyz",                     # base64 image data
    "https://github.com/python-control/python-control/issues/1042",  # an external link stays readable
])
def test_scanner_passes_clean_text(text):
    assert find_work_items(text) == []


def test_scan_reports_file_and_line_of_a_planted_output(tmp_path):
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "stage.json").write_text('{\n  "note": "hardware via issue 6"\n}\n', encoding="utf-8")
    (tmp_path / "paper").mkdir()
    (tmp_path / "paper" / "replication.md").write_text("clean prose\n", encoding="utf-8")
    (tmp_path / "results" / "figure.png").write_bytes(b"\x89PNG\0\0 issue 4 \0")   # binary: not scanned
    assert scan(tmp_path) == ["results/stage.json:2: 'issue 6'"]


def test_every_output_glob_matches_something():
    # a renamed directory must not silently shrink the scan
    for pattern in OUTPUT_GLOBS:
        assert any(p.is_file() for p in paths.ROOT.glob(pattern)), pattern


def test_outputs_name_no_work_items():
    found = scan(paths.ROOT)
    assert not found, "internal work items named in reader-facing outputs:\n" + "\n".join(found)
