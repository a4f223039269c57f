"""The claims ledger: validation, verdict rules, and that the committed outputs are current."""

from __future__ import annotations

import textwrap

import pytest
import yaml

from qcar import claims, paths, results


def test_verdict_rules():
    assert claims.verdict_of("scalar", 100.0, 100.05, {"rel": 1e-3}) == ("reproduced", pytest.approx(5e-4))
    assert claims.verdict_of("scalar", 100.0, 101.0, {"rel": 1e-3})[0] == "not_reproduced"
    assert claims.verdict_of("scalar", 100.0, "inf", {"rel": 1e-3}) == ("not_reproduced", None)
    assert claims.verdict_of("scalar", 0.0, 0.2, {"abs": 0.5})[0] == "reproduced"
    assert claims.verdict_of("vector", [1, 2, 3], [1, 2, 3.5], {"abs": 0.1}) == ("partially", pytest.approx(2 / 3))
    assert claims.verdict_of("vector", [1, 2], [5, 6], {"abs": 0.1})[0] == "not_reproduced"
    # Structural zeros earn no partial credit for a polynomial.
    assert claims.verdict_of("polynomial", [1, 50, 0, 0], [0, -10, 0, 0], {"rel": 1e-3})[0] == "not_reproduced"
    assert claims.verdict_of("polynomial", [1, 50], [0, 0, 1, 50], {"rel": 1e-3})[0] == "reproduced"
    assert claims.verdict_of("boolean", True, [True, False], {}) == ("partially", 0.5)
    assert claims.verdict_of("boolean", True, False, {})[0] == "not_reproduced"
    assert claims.verdict_of("interval", [0.5, 1.0], 0.07, {})[0] == "not_reproduced"
    assert claims.verdict_of("interval", [0.5, 1.0], 0.7, {})[0] == "reproduced"


def _ledger(tmp_path, body: str):
    path = tmp_path / "claims.yaml"
    path.write_text(textwrap.dedent(body))
    return path


GOOD = """
claims:
  - id: a
    source: "§5.2.2"
    statement: "x"
    unit: "-"
    kind: scalar
    thesis_ref: hinf_norms.tuned.open_loop
    stage: s
    result: v
    tolerance: {rel: 1.0e-3}
    tolerance_reason: "why"
"""


@pytest.mark.parametrize("edit,field", [
    (("tolerance_reason: \"why\"", ""), "tolerance_reason"),
    (("kind: scalar", "kind: fuzzy"), "kind"),
    (("thesis_ref: hinf_norms.tuned.open_loop", "thesis_ref: hinf_norms.tuned.nope"), "nope"),
    (("    unit: \"-\"\n", ""), "unit"),
    (("    result: v\n", ""), "result"),
    (("tolerance_reason: \"why\"", "tolerance_reason: \"why\"\n    verdict: reproduced"), "verdict"),
])
def test_malformed_claims_are_refused_with_the_field_named(tmp_path, edit, field):
    path = _ledger(tmp_path, GOOD.replace(*edit))
    with pytest.raises(Exception, match=field):
        claims.load(path)


def test_good_claim_is_evaluated_from_values(tmp_path):
    (tmp_path / "s.json").write_text('{"values": {"v": {"value": 18.5096, "note": "computed"}}}')
    row = claims.evaluate(claims.load(_ledger(tmp_path, GOOD))[0], tmp_path)
    assert row["verdict"] == "not_reproduced" and row["thesis_value"] == 18.7455
    assert row["note"] == "computed"


def test_ledger_size_and_fields():
    ledger = claims.load()
    assert len(ledger) >= 30
    for c in ledger:
        assert c.stage or c.planned_in, c.id


def test_every_claim_stage_exists_and_every_analysis_script_is_a_stage():
    stages = yaml.safe_load(paths.DVC_YAML.read_text())["stages"]
    for c in claims.load():
        if c.stage:
            assert c.stage in stages, f"{c.id} names stage {c.stage!r}, not in dvc.yaml"
    scripts = {p.stem for p in paths.ANALYSIS.glob("*.py")}
    assert scripts == set(stages), "analysis scripts and DVC stages must correspond one to one"
    for name, stage in stages.items():
        assert stage["cmd"] == f"python analysis/{name}.py"
        assert f"analysis/{name}.py" in stage["deps"]


def test_committed_claims_json_is_what_the_ledger_computes(tmp_path):
    fresh = results.write_json(tmp_path / "claims.json", claims.build())
    assert results.read_json(paths.CLAIMS_JSON) == results.read_json(fresh)


def test_readme_verdict_block_matches_claims_json():
    counts = results.read_json(paths.CLAIMS_JSON)["counts"]
    assert claims.readme_block(counts) in paths.README.read_text(encoding="utf-8")


def test_no_verdict_is_typed_anywhere_in_the_ledger():
    raw = yaml.safe_load(paths.CLAIMS_YAML.read_text())
    assert all("verdict" not in c for c in raw["claims"])
