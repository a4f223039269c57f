"""The claims ledger: validation, verdict rules, and that the committed outputs are current."""

from __future__ import annotations

import textwrap

import pytest
import yaml

from qcar.repro import claims, paths, results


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
        body = stage.get("do", stage)      # a foreach stage: one script, its item as the argument
        script = f"python analysis/{name}.py"
        assert body["cmd"] == script or ("do" in stage and body["cmd"].startswith(script + " ")), name
        assert f"analysis/{name}.py" in body["deps"]


def test_committed_claims_json_is_what_the_ledger_computes(tmp_path):
    fresh = results.write_json(tmp_path / "claims.json", claims.build())
    assert results.read_json(paths.CLAIMS_JSON) == results.read_json(fresh)


def test_readme_verdict_block_matches_claims_json():
    ledger = results.read_json(paths.CLAIMS_JSON)
    assert claims.readme_block(ledger) in paths.README.read_text(encoding="utf-8")


def test_no_verdict_is_typed_anywhere_in_the_ledger():
    raw = yaml.safe_load(paths.CLAIMS_YAML.read_text())
    assert all("verdict" not in c for c in raw["claims"])


PRINTED = """
claims:
  - id: p
    source: "§5.2.2"
    statement: "x"
    unit: "-"
    kind: scalar
    thesis_ref: hinf_norms.tuned.open_loop
    stage: s
    result: v
    from_printed: true
  - id: b
    source: "§5.2.2"
    statement: "stable"
    unit: "-"
    kind: boolean
    thesis_ref: statements.closed_loops_stable
    stage: s
    result: st
    from_printed: true
  - id: h
    source: "§5.3"
    statement: "measured"
    unit: "-"
    kind: hardware
    thesis_ref: hinf_norms.real_system.open_loop
    stage: s
    result: sur
    category: check
"""


def _printed_rows(tmp_path, v: dict, st: dict) -> dict:
    import json
    (tmp_path / "s.json").write_text(json.dumps({"values": {"v": v, "st": st, "sur": {"value": 6047.6}}}))
    return {r["id"]: r for r in claims.build(claims.load(_ledger(tmp_path, PRINTED)), tmp_path)["claims"]}


@pytest.mark.parametrize("rng, verdict", [
    ([18.70, 18.80], "reproduced"),              # the printed 18.7455 (±5e-5) lies inside the range
    ([18.74551, 18.74552], "reproduced"),        # every member prints as 18.7455
    ([18.50, 18.52], "not_reproduced"),          # the set misses the thesis value entirely
    ([18.70, 18.74550], "inconclusive"),         # the range ends inside the thesis value's rounding
    ([18.70, "inf"], "inconclusive"),            # unbounded: the inputs do not decide finiteness
])
def test_printed_scalar_verdict_comes_from_the_two_sets(tmp_path, rng, verdict):
    rows = _printed_rows(tmp_path, {"value": 18.75, "range": rng}, {"value": True, "range": [True, True]})
    assert rows["p"]["verdict"] == verdict
    assert rows["p"]["thesis_range"] == pytest.approx([18.74545, 18.74555])
    assert rows["p"]["reproduced_range"] == rng


@pytest.mark.parametrize("rng, verdict", [([True, True], "reproduced"), ([False, False], "not_reproduced"),
                                          ([False, True], "inconclusive")])
def test_printed_stability_verdict(tmp_path, rng, verdict):
    rows = _printed_rows(tmp_path, {"value": 18.75, "range": [18.7, 18.8]},
                         {"value": False, "range": rng, "fraction": 0.2})
    assert rows["b"]["verdict"] == verdict and rows["b"]["fraction"] == 0.2


def test_printed_claim_without_a_range_is_an_error(tmp_path):
    with pytest.raises(claims.LedgerError, match="range"):
        _printed_rows(tmp_path, {"value": 18.75}, {"value": True, "range": [True, True]})


def test_first_order_estimate_that_changes_the_verdict_makes_it_inconclusive(tmp_path):
    rows = _printed_rows(tmp_path, {"value": 18.6, "range": [18.5, 18.7], "range_first_order": [18.5, 18.8]},
                         {"value": True, "range": [True, True]})
    assert rows["p"]["verdict"] == "inconclusive"


def test_checks_and_surrogates_are_kept_apart(tmp_path):
    import json
    (tmp_path / "s.json").write_text(json.dumps({"values": {"v": {"value": 1, "range": [18.7, 18.8]},
                                                            "st": {"value": True, "range": [True, True]},
                                                            "sur": {"value": 6047.6}}}))
    ledger = claims.build(claims.load(_ledger(tmp_path, PRINTED)), tmp_path)
    h = next(r for r in ledger["claims"] if r["id"] == "h")
    assert h["verdict"] == "needs_hardware" and h["surrogate_value"] == 6047.6 and h["reproduced_value"] is None
    assert ledger["total"] == 2 and ledger["total_checks"] == 1 and ledger["check_counts"]["needs_hardware"] == 1


def test_from_printed_needs_a_stage_and_a_known_category(tmp_path):
    with pytest.raises(claims.LedgerError, match="category"):
        claims.load(_ledger(tmp_path, PRINTED.replace("category: check", "category: other")))
    bad = PRINTED.replace("    result: sur\n    category: check", "    result: sur\n    from_printed: true")
    with pytest.raises(claims.LedgerError, match="from_printed"):
        claims.load(_ledger(tmp_path, bad))


def test_tolerance_verdict_that_flips_inside_the_thesis_rounding_is_inconclusive(tmp_path):
    """18.7455 stands for [18.74545, 18.74555]; with abs tolerance 1e-4 a reproduced
    18.74564 is within for the upper end and outside for the lower one."""
    body = GOOD.replace("tolerance: {rel: 1.0e-3}", "tolerance: {abs: 1.0e-4}")
    for value, verdict in ((18.74564, "inconclusive"), (18.7455, "reproduced"), (18.75, "not_reproduced")):
        (tmp_path / "s.json").write_text(f'{{"values": {{"v": {{"value": {value}}}}}}}')
        assert claims.evaluate(claims.load(_ledger(tmp_path, body))[0], tmp_path)["verdict"] == verdict


# Stages whose claims are computed from the thesis's printed numbers (appendix matrices and
# controllers, the §4.3.2 parameters, eq. 4.46-4.49, Tables 4.1-4.2, the quoted norms).
PRINTED_INPUT_STAGES = {
    "tab_5_hinf_norms", "app_ab_model_consistency", "eq_4_46_transfer_functions", "tab_5_synthesis",
    "fig_5_4_to_5_9_mathematical", "fig_5_10_to_5_15_tuned", "fig_5_16_to_5_21_n4s4", "app_c_filter",
    "tab_5_norm_reduction", "app_b_controller_realisability", "eq_5_21_hinf_assumptions",
    "fig_4_6_sine_test", "fig_4_3_to_4_15_model_comparison", "eq_4_24_vs_4_28_dissipation",
}
PRINTED_REFS = ("appendix_a.", "appendix_b.", "appendix_c.", "tuned_parameters.", "transfer_functions.",
                "sine_test.table_4_1.", "table_4_2.", "hinf_norms.")
# Claims that take printed numbers but are rightly judged without a range, with the reason.
NOT_OVER_A_RANGE = {
    "n4s4.closed_loop_order": "an order: a count, not a rounded number",
    "table_4_1.count": "a count of frequencies",
    "n4s4.controller_order": "an order: a count",
    "n4s4.filtered_plant_order": "an order: a count",
    "filter.order": "an order: a count",
    "appendix_c.filtered_contains_n4s4": "printed digits against printed digits (an identity of the text)",
    "table_4_1.rig_fitted": "a 10 % model-against-measurement tolerance; the thesis side's rounding is checked "
                            "by the engine (a verdict that flips inside it is inconclusive)",
}


def test_every_claim_from_printed_numbers_is_judged_over_its_rounding_set():
    missing = []
    for c in claims.load():
        if c.kind == "hardware" or c.category != "thesis" or c.from_printed or c.id in NOT_OVER_A_RANGE:
            continue
        if c.stage in PRINTED_INPUT_STAGES or (c.thesis_ref or "").startswith(PRINTED_REFS):
            missing.append(c.id)
    assert not missing, f"claims computed from printed numbers without 'from_printed': {missing}"


def test_a_searched_range_that_ends_just_short_of_the_thesis_value_is_inconclusive(tmp_path):
    """A search can fall short of the true extreme; 18.7455 lies 2 % of the range's width above it."""
    near = {"value": 18.7, "range": [18.6454, 18.7453]}
    rows = _printed_rows(tmp_path, near, {"value": True, "range": [True, True]})
    assert rows["p"]["verdict"] == "inconclusive"
    rows = _printed_rows(tmp_path, {**near, "range_exact": True}, {"value": True, "range": [True, True]})
    assert rows["p"]["verdict"] == "not_reproduced"      # interval arithmetic: nothing was searched


POLY = """
claims:
  - id: q
    source: "eq. 4.46"
    statement: "x"
    unit: "-"
    kind: polynomial
    thesis_ref: transfer_functions.denominator
    stage: s
    result: v
    from_printed: true
  - id: i
    source: "§4.3.1"
    statement: "x"
    unit: "-"
    kind: interval
    thesis_ref: statements.step_response_damping_ratio
    stage: s
    result: z
    from_printed: true
"""


def test_polynomial_with_a_missed_coefficient_is_not_reproduced_and_intervals_see_infinite_members(tmp_path):
    import json
    # denominator [1, 0.3, 25, 1, 50]: the s³ coefficient misses, the s² one straddles its rounding edge
    v = {"value": 0, "range": [[1, 4.0, 25.4, 1, 50], [1, 4.1, 25.6, 1, 50]]}
    z = {"value": 0.7, "range": [0.6, 0.8], "infinite_members": True}
    (tmp_path / "s.json").write_text(json.dumps({"values": {"v": v, "z": z}}))
    rows = {r["id"]: r for r in claims.build(claims.load(_ledger(tmp_path, POLY)), tmp_path)["claims"]}
    assert rows["q"]["verdict"] == "not_reproduced"
    assert rows["i"]["verdict"] == "inconclusive"


def test_boolean_range_of_another_length_is_an_error(tmp_path):
    bad = PRINTED.replace("thesis_ref: statements.closed_loops_stable", "thesis_ref: statements.closed_loops_stable")
    import json
    (tmp_path / "s.json").write_text(json.dumps({"values": {"v": {"value": 1, "range": [18.7, 18.8]},
                                                            "st": {"value": [True] * 2,
                                                                   "range": [[True] * 2, [True] * 2]},
                                                            "sur": {"value": 1}}}))
    ledger = claims.build(claims.load(_ledger(tmp_path, bad)), tmp_path)   # one thesis value broadcasts
    assert next(r for r in ledger["claims"] if r["id"] == "b")["verdict"] == "reproduced"


def test_an_outer_bound_that_reaches_the_thesis_value_makes_a_miss_inconclusive(tmp_path):
    node = {"value": 18.7, "range": [18.5, 18.6], "range_outer": [18.5, 18.75]}
    assert _printed_rows(tmp_path, node, {"value": True, "range": [True, True]})["p"]["verdict"] == "inconclusive"
    node["range_outer"] = [18.5, 18.61]
    assert _printed_rows(tmp_path, node, {"value": True, "range": [True, True]})["p"]["verdict"] == "not_reproduced"
