"""Running experiments on backends: :func:`run` (sample by sample, or in blocks) and :func:`run_many`.

The runner dispatches on the capabilities a backend declares by type
(:mod:`qcar.sim.backends`): a :class:`~qcar.sim.backends.BlockBackend` runs
each block in its own tight loop, a :class:`~qcar.sim.backends.BatchBackend`
takes open-loop batches at once; every other :class:`~qcar.sim.backends.Backend`
goes through ``feedback``/``step``/``after_sample`` sample by sample.

Examples
--------
>>> from qcar.sim import backends, experiment, runner, signals
>>> from qcar.science import models
>>> t = signals.time_vector(1.0, 1000.0)
>>> exp = experiment.Experiment("demo", 1000.0, road_m=signals.sine(t, 0.01, 5.0))
>>> lin = backends.LinearBackend.from_params(models.QuarterCarParams.tuned(), force_limit_N=137.0)
>>> [len(r) for r in runner.run_many([exp, exp], lin)]
[1000, 1000]
"""

from __future__ import annotations

import math
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from qcar.science import models

from qcar.sim import recording
from qcar.sim.backends import Backend, BatchBackend, BlockBackend
from qcar.sim.experiment import Experiment, ExperimentError, LimitExceeded

__all__ = ["run", "run_many", "progress_bar"]


def _finish(exp: Experiment, backend: Backend, sig: dict[str, np.ndarray], extra: dict[str, Any]) -> recording.Recording:
    keep = {k: np.asarray(v, dtype=float) for k, v in sig.items() if k in exp.record}
    meta = {"experiment": exp.describe(), "backend": backend.describe(), **extra}
    return recording.Recording(time_s=exp.time_s[: len(next(iter(keep.values())))], signals=keep, meta=meta)


def _limit_counts(exp: Experiment, sig: Mapping[str, np.ndarray], commanded: np.ndarray) -> dict[str, Any]:
    out: dict[str, Any] = {"force_peak_commanded_N": float(np.max(np.abs(commanded))) if commanded.size else 0.0}
    if models.DEFLECTION in sig:
        out["deflection_peak_m"] = float(np.max(np.abs(sig[models.DEFLECTION])))
    if exp.limits is not None:
        out["force_limit_exceedances"] = int(np.sum(np.abs(commanded) > exp.limits.force_N))
        if models.DEFLECTION in sig:
            out["stroke_limit_exceedances"] = int(np.sum(np.abs(sig[models.DEFLECTION]) > exp.limits.stroke_m))
    return out


def _require_backend(backend: object, where: str) -> None:
    if not isinstance(backend, Backend):
        raise ExperimentError(f"{where}: backend must be a qcar.sim.backends.Backend subclass instance, "
                              f"got {type(backend).__name__}")


def run(exp: Experiment, backend: Backend, writer: recording.Writer | None = None,
        progress: Callable[[int], None] | None = None, block: int = 1000,
        keep_partial: bool = False,
        on_abort: Callable[[recording.Recording], None] | None = None) -> recording.Recording:
    """Run one experiment sample by sample (the path a real-time rig takes).

    Samples are kept in memory and, if ``writer`` is given, streamed to it in
    blocks of ``block`` samples; an exception (or Ctrl-C) flushes what was
    measured and marks the recording aborted before re-raising.  A
    non-finite controller output (a diverging loop) stops the run like a
    limit violation.  A :class:`~qcar.sim.backends.BlockBackend` (MuJoCo,
    linear) runs each block in one tight loop; the samples are the same as
    through ``step``.  Any other backend goes sample by sample and has its
    ``after_sample(k, measured)`` called after sample k is stored; an
    exception from it stops the run with sample k kept.

    Parameters
    ----------
    exp : Experiment
        What to run.
    backend : Backend
        Where to run it.
    writer : recording.Writer, optional
        Streams the samples to a recording as they come.
    progress : callable, optional
        Called with the number of samples of each finished block.
    block : int
        Samples per block (writer flush, progress, the block path).
    keep_partial : bool
        On a :class:`~qcar.sim.experiment.LimitExceeded`, return the samples up
        to the stop (meta ``aborted`` gives the reason) instead of raising.
    on_abort : callable, optional
        Called with the samples up to the stop (meta ``aborted`` gives the
        reason) when the run ends in an exception that is re-raised (Ctrl-C,
        an exception from ``progress``, a limit without ``keep_partial``), so
        a caller without a writer still keeps what was computed.

    Returns
    -------
    recording.Recording
        The recorded signals and metadata (experiment, backend, limit counts).

    Raises
    ------
    ExperimentError
        If ``backend`` is not a :class:`~qcar.sim.backends.Backend`.
    LimitExceeded
        If the loop diverges or the stroke exceeds an aborting limit (unless ``keep_partial``).
    """
    _require_backend(backend, "run")
    n = exp.n_samples
    backend.reset(exp)
    ctrl = exp.controller
    if ctrl is not None:
        ctrl.reset()
    buf: dict[str, np.ndarray] = {}
    commanded = np.zeros(n)
    limit_force = exp.limits.force_N if exp.limits else math.inf
    stroke_abort = exp.limits.stroke_m if (exp.limits is not None and exp.limits.abort) else None
    written = have = 0   # samples streamed to the writer / measured so far
    status, reason = "complete", None

    def store(a: int, sig: Mapping[str, np.ndarray | float]) -> None:
        nonlocal buf
        if not buf:
            buf = {name: np.full(n, np.nan) for name in sig}
        for name, v in sig.items():
            buf[name][a:a + np.size(v)] = v

    def stroke_exceeded(k: int) -> None:
        raise LimitExceeded(f"sample {k}: |deflection| = {abs(buf[models.DEFLECTION][k]):.4g} m exceeds the "
                            f"stroke limit {exp.limits.stroke_m} m")  # type: ignore[union-attr]

    try:
        while have < n:
            b = min(n, have + block)
            if isinstance(backend, BlockBackend):
                res = backend.run_block(ctrl, commanded, have, b, limit_force, stroke_abort)
                if res.end > have:
                    store(have, backend.block_signals(have, res.end))
                start, have = have, res.end
                if res.diverged:
                    raise LimitExceeded(f"sample {res.end}: the force command is not finite (the loop diverged)")
                if res.stroke_exceeded:
                    stroke_exceeded(res.end - 1)
            else:
                start = have
                for k in range(have, b):
                    u = exp.force_N[k]
                    if ctrl is not None:
                        u += ctrl.update(backend.feedback()[ctrl.input_name])
                    commanded[k] = u
                    if not math.isfinite(u):
                        raise LimitExceeded(f"sample {k}: the force command is not finite (the loop diverged)")
                    meas = backend.step(float(exp.road_m[k]), min(max(u, -limit_force), limit_force))
                    store(k, meas)
                    have = k + 1
                    if stroke_abort is not None and abs(meas.get(models.DEFLECTION, 0.0)) > stroke_abort:
                        stroke_exceeded(k)
                    backend.after_sample(k, meas)  # may raise to stop the run; sample k is kept
            if writer is not None:
                writer.append(exp.time_s[written:have], {c: buf[c][written:have] for c in writer.columns})
                written = have
            if progress is not None:
                progress(have - start)
    except BaseException as exc:
        status, reason = "aborted", f"{type(exc).__name__}: {exc}"
        if not (keep_partial and isinstance(exc, LimitExceeded)):
            if on_abort is not None:
                on_abort(_partial(exp, backend, buf, commanded, have, reason))
            raise
    finally:
        if writer is not None:
            if have > written and buf:
                writer.append(exp.time_s[written:have], {c: buf[c][written:have] for c in writer.columns})
            writer.close(status, reason)
    if status == "aborted":
        return _partial(exp, backend, buf, commanded, have, reason)
    return _finish(exp, backend, buf, _limit_counts(exp, buf, commanded))


def _partial(exp: Experiment, backend: Backend, buf: dict[str, np.ndarray], commanded: np.ndarray, have: int,
             reason: str | None) -> recording.Recording:
    """The first ``have`` samples of a run that stopped, with the reason in meta ``aborted``."""
    if not buf:   # stopped before its first sample: no signal arrays exist yet
        buf = {name: np.zeros(0) for name in exp.record}
    buf = {k: v[:have] for k, v in buf.items()}
    rec = _finish(exp, backend, buf, _limit_counts(exp, buf, commanded[:have]))
    rec.meta["aborted"] = reason
    return rec


def run_many(experiments: Sequence[Experiment], backend: Backend, progress: bool | Callable[[int], None] = False,
             on_runs: Callable[[list[recording.Recording]], None] | None = None,
             chunk_runs: int | None = None) -> list[recording.Recording]:
    """Run several experiments; open-loop batches take the batch path of a :class:`~qcar.sim.backends.BatchBackend`.

    The batch path runs in chunks of ``chunk_runs`` runs
    (:meth:`~qcar.sim.backends.BatchBackend.chunk_runs` if None and there is
    a progress bar, callable or ``on_runs``; one batch otherwise); each chunk's
    recordings go to ``on_runs`` and its samples to the progress as soon as
    it is done, so a caller streams them to disk and a stop between chunks
    keeps every finished one.  Other runs go one by one through :func:`run`,
    each passed to ``on_runs`` when it ends; a run that stops with an
    exception is passed with the samples it has (meta ``aborted`` says why)
    before the exception is re-raised.

    Parameters
    ----------
    experiments : sequence of Experiment
        What to run.
    backend : Backend
        Where to run them.
    progress : bool or callable
        Show a progress bar (tqdm); or a callable given the number of samples
        of each finished block or chunk (an exception from it stops the runs).
    on_runs : callable, optional
        Given each finished chunk's (or run's) list of recordings, in order.
    chunk_runs : int, optional
        Runs per batch chunk.

    Returns
    -------
    list of recording.Recording
        One recording per experiment, in order.

    Raises
    ------
    ExperimentError
        If ``backend`` is not a :class:`~qcar.sim.backends.Backend`, or ``chunk_runs`` is not an integer >= 1.
    """
    _require_backend(backend, "run_many")
    if chunk_runs is not None and (isinstance(chunk_runs, bool) or not isinstance(chunk_runs, int) or chunk_runs < 1):
        raise ExperimentError(f"run_many: chunk_runs must be an integer >= 1, got {chunk_runs!r}")
    if callable(progress):
        bar, tick = _NoBar(), progress
    else:
        bar = progress_bar(sum(e.n_samples for e in experiments), progress, f"{len(experiments)} runs on {backend.name}")
        tick = bar.update
    emit = on_runs or (lambda recs: None)
    out: list[recording.Recording] = []
    try:
        batchable = isinstance(backend, BatchBackend) and all(e.controller is None for e in experiments) and \
            len({(e.n_samples, e.sample_rate_Hz) for e in experiments}) == 1
        if batchable:
            # Chunks only when someone watches: a caller with neither progress nor on_runs gets the one batch
            # it always had (the linear batch's last bits depend on its shape).
            step = chunk_runs or (backend.chunk_runs(len(experiments)) if (progress or on_runs) else len(experiments))
            for a in range(0, len(experiments), step):
                chunk = experiments[a:a + step]
                sigs = backend.run_batch(chunk)
                recs = [_finish(e, backend, s, _limit_counts(e, s, e.force_N)) for e, s in zip(chunk, sigs)]
                out += recs
                emit(recs)
                tick(sum(e.n_samples for e in chunk))
            return out
        for e in experiments:
            rec = run(e, backend, progress=tick, on_abort=lambda r: emit([r]))
            out.append(rec)
            emit([rec])
        return out
    finally:
        bar.close()


class _NoBar:
    def update(self, n: int) -> None:
        pass

    def close(self) -> None:
        pass


def progress_bar(total: int, enabled: bool, desc: str) -> Any:
    """A progress bar over ``total`` samples (tqdm), or a silent one.

    Parameters
    ----------
    total : int
        Samples in all.
    enabled : bool
        Show the bar; if False, return one that does nothing.
    desc : str
        Label of the bar.

    Returns
    -------
    object
        A bar with ``update(n)`` and ``close()``.
    """
    if not enabled:
        return _NoBar()
    from tqdm import tqdm
    return tqdm(total=total, desc=desc, unit="sample", unit_scale=True, mininterval=0.5)
