"""The transcription: lookups, and an independent re-reading of the thesis text.

The thesis text is not shipped with the project; where a checkout sits beside
the steering folder (as in CI) the numbers are re-parsed from it and compared
with the hand transcription.  Elsewhere these comparisons are skipped.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from qcar.repro import paths

from qcar.science import thesis

NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e[+-]?\d+)?")

needs_text = pytest.mark.skipif(not paths.THESIS_TEXT.exists(), reason="thesis text not beside this checkout")


def test_lookup_and_source():
    assert thesis.value("hinf_norms.n4s4.open_loop") == 38.9257
    assert "§5.2.3" in thesis.source("hinf_norms.n4s4.open_loop")
    assert "Appendix B" in thesis.source("appendix_b.plant.A")


def test_bad_key_names_the_path():
    with pytest.raises(thesis.ThesisKeyError, match="hinf_norms.quantum"):
        thesis.value("hinf_norms.quantum.open_loop")


def test_every_leaf_value_has_a_source():
    def walk(node, path, inherited):
        if isinstance(node, dict):
            here = inherited or ("source" in node)
            for k, v in node.items():
                if k != "source":
                    walk(v, f"{path}.{k}", here)
        else:
            assert inherited, f"{path} has no source on or above it"
    for key, node in thesis.load().items():
        walk(node, key, False)


@needs_text
def test_table_4_1_matches_text():
    text = paths.THESIS_TEXT.read_text(encoding="utf-8")
    block = text.split("Frequency (rad/s)\tRatio")[1].split("Linear graph")[0]
    pairs = []
    for line in block.strip().splitlines():
        nums = [float(x) for x in NUMBER.findall(line)]
        pairs += list(zip(nums[0::2], nums[1::2]))
    pairs.sort()
    t = thesis.value("sine_test.table_4_1")
    assert [p[0] for p in pairs] == t["frequency_rad_s"]
    assert [p[1] for p in pairs] == t["ratio"]


def _appendix_numbers(start: str, stop: str) -> list[float]:
    text = paths.THESIS_TEXT.read_text(encoding="utf-8")
    body = text.split(start, 1)[1].split(stop, 1)[0]
    body = re.sub(r"hinfsyn\(P,1,1\)0?", "", body)
    body = re.sub(r"\\(?:frac|begin|end)\{[^}]*\}|[A-Za-z]+\d?\s*=|K\.[abcd]\s*=", " ", body)
    return [float(x) for x in NUMBER.findall(body)]


def _flat(*keys: str) -> list[float]:
    return [float(v) for k in keys for v in np.ravel(thesis.value(k))]


@needs_text
def test_appendix_b_matrices_match_text():
    nums = _appendix_numbers("Tuned mathematical model state space structure:", "CURRICULUM")
    nums = nums[: nums.index(252.7) + 2]  # up to K.c and K.d
    expected = _flat("appendix_b.plant.A", "appendix_b.plant.B", "appendix_b.plant.C", "appendix_b.plant.D",
                     "appendix_b.controller.A", "appendix_b.controller.B", "appendix_b.controller.C",
                     "appendix_b.controller.D")
    assert nums == expected


@needs_text
def test_appendix_c_controller_matches_text():
    nums = _appendix_numbers("State space structured controller of the N4S4 model:", "CURRICULUM")
    expected = _flat("appendix_c.controller.A", "appendix_c.controller.B", "appendix_c.controller.C",
                     "appendix_c.controller.D")
    assert nums == expected


@needs_text
def test_quoted_norms_appear_in_text():
    text = paths.THESIS_TEXT.read_text(encoding="utf-8")
    for model in ("mathematical", "tuned", "n4s4", "real_system"):
        a = thesis.value(f"hinf_norms.{model}.open_loop")
        b = thesis.value(f"hinf_norms.{model}.closed_loop")
        assert f"from {a:g} to {b:g}" in text, model
