"""An ordered map over forked worker processes, for independent, deterministic evaluations.

A stage runs alone under ``dvc repro``, so the machine's other cores sit idle
while it loops over independent runs (rounding-set members, grid points).
:func:`ordered_map` spreads such a loop over forked copies of the process:
each item is evaluated by the same code on the same inputs as in the serial
loop, so every result is bit-identical to it, and results come back in the
order of the items.  The transcription keys a worker reads
(:func:`qcar.science.thesis.keys_read`) are added to this process's.

``QCAR_PROCESSES=1`` in the environment turns the forking off (serial loop).
"""

from __future__ import annotations

import multiprocessing as mp
import os
import pickle
from typing import Any, Callable, Iterable, TypeVar

from qcar.science import thesis

__all__ = ["ordered_map", "processes", "cores"]

T = TypeVar("T")
R = TypeVar("R")

_IN_WORKER = False      # a worker runs its share serially: no forks of forks


def processes() -> int:
    """Worker processes :func:`ordered_map` uses: ``QCAR_PROCESSES`` if set, else the cores this process may run on.

    Returns
    -------
    int
        At least 1.

    Raises
    ------
    ValueError
        If ``QCAR_PROCESSES`` is not a positive integer.
    """
    env = os.environ.get("QCAR_PROCESSES")
    if env is not None:
        try:
            n = int(env)
        except ValueError:
            n = 0
        if n < 1:
            raise ValueError(f"QCAR_PROCESSES must be a positive integer, got {env!r}")
        return n
    return cores()


def cores() -> int:
    """The cores this process may run on (its CPU affinity where the platform has one).

    Returns
    -------
    int
        At least 1.
    """
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:   # not on every platform (macOS)
        return os.cpu_count() or 1


def _worker(fn: Callable[[Any], Any], items: list, conn: Any) -> None:
    global _IN_WORKER
    _IN_WORKER = True
    out: list = []
    try:
        for x in items:
            out.append(fn(x))
        conn.send_bytes(pickle.dumps(("ok", out, sorted(thesis.keys_read())), protocol=pickle.HIGHEST_PROTOCOL))
    except BaseException:         # the parent re-runs the failing item itself, to raise the real exception
        conn.send_bytes(pickle.dumps(("error", len(out), []), protocol=pickle.HIGHEST_PROTOCOL))
    finally:
        conn.close()


def ordered_map(fn: Callable[[T], R], items: Iterable[T], *, n_processes: int | None = None) -> list[R]:
    """``[fn(x) for x in items]``, with the items shared among forked processes.

    Parameters
    ----------
    fn : callable
        A deterministic function of its item alone; side effects in the
        workers are lost (only the returned values come back, pickled).
    items : iterable
        The inputs, in the order of the results.
    n_processes : int, optional
        Processes, this one included; default :func:`processes`.

    Returns
    -------
    list
        The results in the order of ``items``.

    Raises
    ------
    Exception
        Whatever ``fn`` raises on the first failing item of a share (re-raised
        by evaluating that item in this process).
    RuntimeError
        If a worker failed on items that all succeed when evaluated here.
    """
    items = list(items)
    n = min(n_processes or processes(), len(items))
    if n <= 1 or _IN_WORKER or "fork" not in mp.get_all_start_methods():
        return [fn(x) for x in items]
    ctx = mp.get_context("fork")
    shares = [items[j::n] for j in range(n)]         # interleaved: neighbouring items often cost alike
    workers = []
    for j in range(1, n):
        recv, send = ctx.Pipe(duplex=False)
        proc = ctx.Process(target=_worker, args=(fn, shares[j], send), daemon=True)
        proc.start()
        send.close()
        workers.append((proc, recv))
    try:
        results = [[fn(x) for x in shares[0]]]
        for j, (proc, recv) in enumerate(workers, start=1):
            try:
                status, payload, keys = pickle.loads(recv.recv_bytes())
            except EOFError:
                status, payload, keys = "error", 0, []
            # What the worker read from the transcription counts as read here (a stage's recorded reads).
            thesis.note_reads(keys)
            if status != "ok":
                for x in shares[j][payload:]:   # raises where the worker failed (or finishes its share)
                    fn(x)
                raise RuntimeError("ordered_map: a worker failed on an item that succeeds here")
            results.append(payload)
    finally:
        for proc, recv in workers:
            recv.close()
            proc.join(timeout=5.0)
            if proc.is_alive():
                proc.kill()
                proc.join()
    out: list = [None] * len(items)
    for j, share in enumerate(results):
        out[j::n] = share
    return out
