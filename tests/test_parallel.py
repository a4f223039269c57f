"""qcar.sim.parallel: the forked map returns what the serial loop returns, in order, and raises its errors."""

from __future__ import annotations

import numpy as np
import pytest

from qcar.sim import parallel


def _work(i: int) -> np.ndarray:
    # a BLAS product in a recurrence, so that any difference in arithmetic would show in the bits
    rng = np.random.default_rng(i)
    A = rng.normal(size=(4, 4)) / 3.0
    x = rng.normal(size=(5, 4))
    for _ in range(50):
        x = x @ A.T + 0.1
    return x


def test_ordered_map_equals_serial_bit_for_bit():
    items = list(range(11))
    serial = [_work(i) for i in items]
    forked = parallel.ordered_map(_work, items, n_processes=3)
    assert len(forked) == len(serial)
    for a, b in zip(forked, serial):
        assert a.tobytes() == b.tobytes()


def test_ordered_map_keeps_item_order():
    assert parallel.ordered_map(lambda i: i * i, range(7), n_processes=2) == [i * i for i in range(7)]


def test_ordered_map_raises_the_item_error_from_a_worker():
    def f(i: int) -> int:
        if i == 5:                      # item 5 falls to the worker's share with 2 processes
            raise ValueError("item 5")
        return i
    with pytest.raises(ValueError, match="item 5"):
        parallel.ordered_map(f, range(8), n_processes=2)


def test_processes_rejects_a_bad_environment_value(monkeypatch):
    monkeypatch.setenv("QCAR_PROCESSES", "zero")
    with pytest.raises(ValueError, match="QCAR_PROCESSES"):
        parallel.processes()
    monkeypatch.setenv("QCAR_PROCESSES", "1")
    assert parallel.processes() == 1
    assert parallel.ordered_map(lambda i: -i, [1, 2, 3]) == [-1, -2, -3]


def test_transcription_reads_of_the_workers_count_in_the_parent():
    from qcar.science import thesis

    keys = ["hinf_norms.tuned.open_loop", "hinf_norms.tuned.closed_loop", "tuned_parameters.m_s_kg"]
    seen: list[str] = []
    thesis.READ_HOOKS.append(seen.append)
    try:
        parallel.ordered_map(thesis.value, keys, n_processes=2)
    finally:
        thesis.READ_HOOKS.remove(seen.append)
    # Item 0 is read in this process, items 1 and 2 in the worker: all three reach the hooks.
    assert set(keys) <= set(seen) and set(keys) <= thesis.keys_read()
