"""Result files are byte-stable and refuse garbage."""

from __future__ import annotations

import math

import numpy as np
import pytest

from qcar.repro import results


def test_json_is_deterministic_and_rounded(tmp_path):
    a = results.write_json(tmp_path / "a.json", {"b": 1 / 3, "a": np.float64(2.0) + 1e-15, "c": np.arange(3)})
    text = a.read_text()
    assert text.index('"a"') < text.index('"b"')
    assert "0.3333333333" in text and "0.33333333333" not in text
    assert results.read_json(a)["c"] == [0, 1, 2]


def test_infinity_round_trips_as_string(tmp_path):
    p = results.write_json(tmp_path / "i.json", {"x": math.inf})
    assert results.as_float(results.read_json(p)["x"]) == math.inf


def test_nan_is_refused_with_its_location(tmp_path):
    with pytest.raises(ValueError, match=r"\$\.outer\.inner"):
        results.write_json(tmp_path / "n.json", {"outer": {"inner": float("nan")}})
