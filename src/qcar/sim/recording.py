"""Recordings: open, streamable on-disk formats with units and metadata.

Two layouts share ``meta.json`` (experiment definition, backend, parameters,
seed, software versions, ``status`` "running" | "complete" | "aborted" and
``reason``).  :func:`read` and :func:`read_runs` read both; ``meta.json``'s
``format`` says which one a folder holds.

``qcar-recording/1`` (:data:`FORMAT`; :class:`Writer`): one run (the
real-time and hardware path, and ``python -m qcar run`` for an experiment of
one run)::

    <name>/
      meta.json     ..., columns ["time_s", <signal>, ...], n_samples
      samples.csv   a header row "time_s,<signal>,..." (units are in the signal
                    names, e.g. body_acceleration_m_s2), then one row per sample,
                    every number in its shortest round-trip decimal form

``qcar-recording/2`` (:data:`SERIES_FORMAT`; :class:`SeriesWriter`): every run
of one experiment (the 240 runs of the simulated sine test) in one folder,
columnar, units in the schema::

    <name>/
      meta.json         ..., sample_rate_Hz, n_runs, n_samples, columns (name,
                        unit, dtype), runs (index, chunk, n_samples, status and
                        each run's own metadata), chunks (file, runs, n_samples,
                        per-column encoding)
      chunk-00000.npz   runs 0 .. k-1 of the series, back to back, one array per
                        signal (np.load reads it), written whole and renamed

Time is not stored in a series: sample k of every run is at
t_k = k · (1 / sample_rate_Hz), as :attr:`~qcar.sim.experiment.Experiment.time_s`.
A signal whose sensor quantises it (``quantum`` q in its column entry) is
stored as the integer counts c of its values q·c (int32, or int64 if needed),
any other as float64: the values read back are the ones written, bit for bit.
Each array is stored as byte planes (``uint8``, shape (itemsize, n): byte i
of every value in row i), which deflate compresses far better than
interleaved bytes; ``planes.T.copy().view(dtype).ravel()`` undoes it
(:func:`read_runs` does).  The 240-run sine test takes about 28 MB this way,
against 257 MB of 17-digit CSV in 240 folders (``benchmarks/recording.py``).

Both writers stream: ``meta.json`` is written before the first sample and
rewritten atomically (temporary file + rename) at every flush or chunk and when
the run ends, so a crash leaves status "running" with every sample flushed so
far; an exception or Ctrl-C inside a writer marks it "aborted" with the reason.
A write that fails (a full disk: ``reason`` "disk full: ...") ends the
recording the same way, the samples file cut back to the last complete block,
so ``n_samples`` equals what is on disk.  A folder that exists is never reused.

:func:`read` refuses a damaged recording with a :class:`RecordingError` that
names the file and the fault: unreadable ``meta.json``, an empty samples file,
a cell that is not a number, fewer rows than ``meta.json`` counts, a last row
cut short in a complete recording, a time column that is not increasing or
whose rate differs from the experiment's ``sample_rate_Hz``.

Examples
--------
>>> import tempfile, pathlib, numpy as np
>>> from qcar.sim import recording
>>> root = pathlib.Path(tempfile.mkdtemp())
>>> with recording.Writer(root / "run1", ["road_displacement_m"], {"experiment": "demo"}) as w:
...     w.append(np.array([0.0, 0.001]), {"road_displacement_m": np.array([0.0, 0.5])})
>>> rec = recording.read(root / "run1")
>>> rec.meta["status"], rec.signals["road_displacement_m"].tolist()
('complete', [0.0, 0.5])
>>> (root / "run1" / "samples.csv").read_text().splitlines()[-1]
'0.001,0.5'
"""

from __future__ import annotations

import csv
import errno
import io
import json
import math
import os
import platform
import zipfile
from dataclasses import dataclass
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

__all__ = ["FORMAT", "SERIES_FORMAT", "TIME", "PACKAGES", "RecordingError", "software_versions", "unit_of",
           "Recording", "Writer", "SeriesWriter", "read", "read_runs"]

FORMAT = "qcar-recording/1"
SERIES_FORMAT = "qcar-recording/2"
TIME = "time_s"
PACKAGES = ("numpy", "scipy", "control", "mujoco", "qcar")
# Unit suffixes of the signal names (longest first), for the series schema.
_UNITS = (("_m_s2", "m/s^2"), ("_m_s", "m/s"), ("_rad_s", "rad/s"), ("_Hz", "Hz"), ("_N", "N"), ("_m", "m"),
          ("_s", "s"))
# Runs of a time column whose steps differ from 1 / sample_rate_Hz by more than this fraction are refused.
_RATE_TOLERANCE = 1e-6


class RecordingError(ValueError):
    """A recording cannot be written or read (the message names the file and field)."""


def software_versions() -> dict[str, str]:
    """Versions of Python and the packages that shape a recording.

    Returns
    -------
    dict of str to str
        ``python`` and each package of :data:`PACKAGES`, by name (``"not installed"`` when absent).
    """
    out = {"python": platform.python_version()}
    for pkg in PACKAGES:
        try:
            out[pkg] = importlib_metadata.version(pkg)
        except importlib_metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    return out


def unit_of(name: str) -> str:
    """The SI unit a signal name ends in (``body_acceleration_m_s2`` → ``m/s^2``).

    Parameters
    ----------
    name : str
        A signal name with its unit suffix.

    Returns
    -------
    str
        The unit, or ``"1"`` for a name without a known suffix.
    """
    for suffix, unit in _UNITS:
        if name.endswith(suffix):
            return unit
    return "1"


@dataclass
class Recording:
    """Samples by signal name (SI units in the names), their times and the metadata.

    ``len(recording)`` is the number of samples.

    Attributes
    ----------
    time_s : numpy.ndarray
        Sample times [s], shape (n,).
    signals : dict of str to numpy.ndarray
        Each signal's samples, shape (n,), by column name (the unit is in the name).
    meta : dict of str to Any
        The contents of ``meta.json`` (of a series: its common fields and the run's own).
    """

    time_s: np.ndarray
    signals: dict[str, np.ndarray]
    meta: dict[str, Any]

    def __len__(self) -> int:
        return int(self.time_s.size)


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, np.bool_):
        return bool(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def _write_all(fd: int, data: bytes) -> None:
    """Write every byte (os.write may write fewer); the one place samples reach the disk."""
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


def _dump_meta(path: Path, meta: Mapping[str, Any]) -> None:
    tmp = path.with_suffix(".json.tmp")
    data = (json.dumps(meta, indent=2, sort_keys=True, default=_jsonable) + "\n").encode("utf-8")
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        try:
            _write_all(fd, data)
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException:
        # A half-written temporary file is worse than none: the last complete meta.json stays.
        tmp.unlink(missing_ok=True)
        raise


def _failure_reason(exc: OSError) -> str:
    if exc.errno in (errno.ENOSPC, errno.EDQUOT):
        return f"disk full: {exc}"
    if exc.errno == errno.EFBIG:
        return f"file size limit reached: {exc}"
    return f"write failed: {exc}"


def _format_rows(cols: Sequence[np.ndarray]) -> str:
    # repr of a Python float is its shortest round-trip decimal: read back, it is the same double.
    return "".join(",".join(map(repr, row)) + "\n" for row in np.column_stack(cols).tolist())


def _new_folder(folder: Path) -> Path:
    folder = Path(folder)
    if folder.exists():
        raise RecordingError(f"{folder}: a recording (or file) already exists there; recordings are never overwritten")
    try:
        folder.mkdir(parents=True)
    except OSError as exc:
        raise RecordingError(f"{folder}: cannot create the recording folder ({exc.strerror})") from None
    return folder


class Writer:
    """Stream samples into a new single-run recording folder (``qcar-recording/1``); see the module docstring.

    Parameters
    ----------
    folder : Path
        Must not exist yet.
    columns : sequence of str
        Signal names, in column order (time is added first).
    meta : mapping
        Anything JSON-serialisable that describes the run.
    flush_every : int
        Rows between flushes to disk (and fsync).

    Attributes
    ----------
    folder : pathlib.Path
        The recording folder.
    columns : list of str
        Signal names, in column order (without time).
    meta : dict of str to Any
        The metadata as last written (``format``, ``status``, ``columns``,
        ``software``, ``n_samples`` added to the given ``meta``).
    n_samples : int
        Rows appended so far (after a failed write: the rows on disk).
    closed : bool
        Whether :meth:`close` has run (or a failed write ended the recording).

    Raises
    ------
    RecordingError
        If ``folder`` exists or cannot be created, or ``columns`` has duplicates or contains ``time_s``.
    """

    def __init__(self, folder: Path, columns: Sequence[str], meta: Mapping[str, Any], flush_every: int = 1000) -> None:
        if len(set(columns)) != len(columns) or TIME in columns:
            raise RecordingError(f"columns must be unique signal names without {TIME!r}, got {list(columns)}")
        folder = _new_folder(folder)
        self.folder = folder
        self.columns = list(columns)
        self.meta = dict(meta)
        self.meta.update(format=FORMAT, status="running", columns=[TIME] + self.columns,
                         software=software_versions(), n_samples=0)
        self._meta_path = folder / "meta.json"
        self._csv_path = folder / "samples.csv"
        self.n_samples = 0
        self.closed = False
        self._fd = -1
        try:
            _dump_meta(self._meta_path, self.meta)
            self._fd = os.open(self._csv_path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
            self._bytes = 0
            self._write((",".join([TIME] + self.columns) + "\n").encode("utf-8"), 0)
        except OSError as exc:
            self._fail(exc)
            raise RecordingError(f"{folder}: {_failure_reason(exc)} before the first sample "
                                 "(recording marked aborted)") from None
        self._since_flush = 0
        self.flush_every = int(flush_every)

    def _write(self, data: bytes, rows: int) -> None:
        """Write a whole block, or on an error cut the file back to before it (so rows == n_samples on disk)."""
        try:
            _write_all(self._fd, data)
        except BaseException:
            os.ftruncate(self._fd, self._bytes)
            raise
        self._bytes += len(data)
        self.n_samples += rows

    def _fail(self, exc: OSError) -> None:
        """End the recording after a failed write: aborted with the reason, counts as on disk."""
        if self._fd >= 0:
            try:
                os.close(self._fd)
            except OSError:
                pass
            self._fd = -1
        self.closed = True
        self.meta.update(status="aborted", reason=_failure_reason(exc), n_samples=self.n_samples)
        try:
            _dump_meta(self._meta_path, self.meta)
        except OSError:
            pass   # the last meta.json written stays; its count is at most the rows on disk

    def append(self, time_s: np.ndarray, signals: Mapping[str, np.ndarray]) -> None:
        """Append a block of samples (1-D arrays of equal length).

        Parameters
        ----------
        time_s : numpy.ndarray
            Sample times [s] (a scalar is one sample).
        signals : mapping of str to numpy.ndarray
            Samples of every column, each the shape of ``time_s``; extra keys are ignored.

        Raises
        ------
        RecordingError
            If the writer is closed, a column is missing, a signal's length
            differs from ``time_s``'s, or the write fails (the recording is
            then closed "aborted" with the reason, e.g. "disk full: ...").
        """
        if self.closed:
            raise RecordingError(f"{self.folder}: recording is closed")
        t = np.atleast_1d(np.asarray(time_s, dtype=float))
        missing = [c for c in self.columns if c not in signals]
        if missing:
            raise RecordingError(f"{self.folder}: block lacks signal(s) {missing}")
        cols = [t] + [np.atleast_1d(np.asarray(signals[c], dtype=float)) for c in self.columns]
        if any(c.shape != t.shape for c in cols):
            raise RecordingError(f"{self.folder}: every signal of a block must have {t.size} samples")
        try:
            self._write(_format_rows(cols).encode("ascii"), t.size)
            self._since_flush += t.size
            if self._since_flush >= self.flush_every:
                self.flush()
        except OSError as exc:
            self._fail(exc)
            raise RecordingError(f"{self._csv_path}: {_failure_reason(exc)}; {self.n_samples} samples kept "
                                 "(recording marked aborted)") from None

    def flush(self) -> None:
        """Write buffered rows to disk (with fsync) and rewrite ``meta.json`` with the sample count."""
        if self.closed:
            return
        os.fsync(self._fd)
        self._since_flush = 0
        self.meta["n_samples"] = self.n_samples
        _dump_meta(self._meta_path, self.meta)

    def close(self, status: str = "complete", reason: str | None = None, **extra: Any) -> None:
        """Flush and finish; ``status`` is "complete" or "aborted" (with a reason).

        A second call (or one after a failed write ended the recording) only
        adds the ``extra`` fields to ``meta.json``, keeping status and reason.

        Parameters
        ----------
        status : str
            ``"complete"`` or ``"aborted"``.
        reason : str or None
            Why the run was aborted (stored as ``meta.json``'s ``reason``).
        **extra : Any
            More metadata fields to store (JSON-serialisable).

        Raises
        ------
        RecordingError
            If ``status`` is neither, or the final write fails (the recording is then marked aborted).
        """
        if status not in ("complete", "aborted"):
            raise RecordingError(f"status must be 'complete' or 'aborted', got {status!r}")
        if self.closed:
            if extra:
                self.meta.update(extra)
                try:
                    _dump_meta(self._meta_path, self.meta)
                except OSError:
                    pass
            return
        try:
            os.fsync(self._fd)
            os.close(self._fd)
            self._fd = -1
            self.meta.update(extra)
            self.meta.update(status=status, reason=reason, n_samples=self.n_samples)
            _dump_meta(self._meta_path, self.meta)
        except OSError as exc:
            self._fail(exc)
            raise RecordingError(f"{self.folder}: {_failure_reason(exc)} while closing; {self.n_samples} samples "
                                 "kept (recording marked aborted)") from None
        self.closed = True

    def __enter__(self) -> "Writer":
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: Any) -> None:
        if exc_type is None:
            self.close("complete")
        else:
            self.close("aborted", reason=f"{exc_type.__name__}: {exc}")


def _to_planes(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a.view(np.uint8).reshape(-1, a.itemsize).T)


def _from_planes(planes: np.ndarray, dtype: str) -> np.ndarray:
    return np.ascontiguousarray(planes.T).view(np.dtype(dtype)).ravel()


def _encode(values: np.ndarray, quantum: float) -> tuple[np.ndarray, str]:
    """Integer counts if the values are exactly quantum × count, else the float64 values themselves."""
    if quantum and np.all(np.isfinite(values)):
        counts = np.round(values / quantum)
        if np.array_equal(quantum * counts, values):
            dtype = np.int32 if (counts.size == 0 or np.max(np.abs(counts)) < 2**31 - 1) else np.int64
            return counts.astype(dtype), "counts"
    return np.ascontiguousarray(values, dtype=np.float64), "float64"


class SeriesWriter:
    """Stream the runs of one experiment into a new series recording (``qcar-recording/2``); see the module docstring.

    Runs are added in chunks (:meth:`add_runs`), each chunk one file written
    whole, fsynced and renamed, then ``meta.json`` rewritten with it; a chunk
    that fails to write (a full disk) is removed and the recording closed
    "aborted" with the reason, its counts those of the chunks on disk.

    Parameters
    ----------
    folder : Path
        Must not exist yet.
    columns : sequence of str
        Signal names (SI units in the names).
    meta : mapping
        JSON-serialisable fields common to every run (backend, settings, ...).
    sample_rate_Hz : float
        The runs' sample rate (time is t_k = k / sample_rate_Hz).
    quantum : mapping of str to float, optional
        Quantisation step per signal: such a signal is stored as integer counts.
    compresslevel : int
        Deflate level of the chunk files (1 is fast and near the best for these data).

    Attributes
    ----------
    folder : pathlib.Path
        The recording folder.
    columns : list of str
        Signal names.
    meta : dict of str to Any
        The metadata as last written.
    n_runs, n_samples : int
        Runs and samples on disk so far.
    closed : bool
        Whether the recording is finished.

    Raises
    ------
    RecordingError
        If ``folder`` exists or cannot be created, ``columns`` has duplicates
        or contains ``time_s``, or ``sample_rate_Hz`` is not a finite number > 0.
    """

    def __init__(self, folder: Path, columns: Sequence[str], meta: Mapping[str, Any], sample_rate_Hz: float,
                 quantum: Mapping[str, float] | None = None, compresslevel: int = 1) -> None:
        if len(set(columns)) != len(columns) or TIME in columns or not columns:
            raise RecordingError(f"columns must be unique signal names without {TIME!r}, got {list(columns)}")
        if not isinstance(sample_rate_Hz, (int, float)) or not math.isfinite(sample_rate_Hz) or sample_rate_Hz <= 0:
            raise RecordingError(f"sample_rate_Hz must be a finite number > 0, got {sample_rate_Hz!r}")
        folder = _new_folder(folder)
        self.folder, self.columns = folder, list(columns)
        self._quantum = {c: float((quantum or {}).get(c, 0.0)) for c in self.columns}
        self.compresslevel = int(compresslevel)
        self.n_runs = self.n_samples = 0
        self.closed = False
        self.meta = dict(meta)
        self.meta.update(format=SERIES_FORMAT, status="running", reason=None, sample_rate_Hz=float(sample_rate_Hz),
                         software=software_versions(), n_runs=0, n_samples=0, runs=[], chunks=[],
                         columns=[{"name": c, "unit": unit_of(c), "quantum": self._quantum[c] or None}
                                  for c in self.columns])
        self._meta_path = folder / "meta.json"
        try:
            _dump_meta(self._meta_path, self.meta)
        except OSError as exc:
            raise RecordingError(f"{self._meta_path}: {_failure_reason(exc)} before the first run") from None

    def add_runs(self, runs: Sequence[Recording], status: str = "complete") -> None:
        """Write runs as one chunk (each ``Recording`` from sample 0 at the series' rate).

        Parameters
        ----------
        runs : sequence of Recording
            The runs, in order; each has every column.  Its ``meta`` is kept as the run's own.
        status : str
            ``"complete"``, or ``"aborted"`` for a run that stopped early (its ``meta["aborted"]`` says why).

        Raises
        ------
        RecordingError
            If the writer is closed, a run lacks a column or has signals of
            different lengths, or the write fails (the chunk is then removed
            and the recording closed "aborted" with the reason, e.g. "disk full: ...").
        """
        if self.closed:
            raise RecordingError(f"{self.folder}: recording is closed")
        if not runs:
            return
        lengths = []
        for r in runs:
            missing = [c for c in self.columns if c not in r.signals]
            if missing:
                raise RecordingError(f"{self.folder}: run {self.n_runs + len(lengths)} lacks signal(s) {missing}")
            n = {np.size(r.signals[c]) for c in self.columns}
            if len(n) != 1:
                raise RecordingError(f"{self.folder}: the signals of run {self.n_runs + len(lengths)} differ in length")
            lengths.append(n.pop())
        name = f"chunk-{len(self.meta['chunks']):05d}.npz"
        path, tmp = self.folder / name, self.folder / (name + ".tmp")
        encoding, buf = {}, io.BytesIO()
        with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED, compresslevel=self.compresslevel) as zf:
            for c in self.columns:
                values = np.concatenate([np.asarray(r.signals[c], dtype=float).ravel() for r in runs])
                stored, encoding[c] = _encode(values, self._quantum[c])
                arr = io.BytesIO()
                np.lib.format.write_array(arr, _to_planes(stored), allow_pickle=False)
                zf.writestr(c + ".npy", arr.getvalue())
                encoding[c] = {"encoding": encoding[c], "dtype": stored.dtype.str}
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
            try:
                _write_all(fd, buf.getbuffer())
                os.fsync(fd)
            finally:
                os.close(fd)
            os.replace(tmp, path)
        except OSError as exc:
            tmp.unlink(missing_ok=True)
            self.close("aborted", _failure_reason(exc))
            raise RecordingError(f"{path}: {_failure_reason(exc)}; {self.n_runs} run(s) of {self.n_samples} samples "
                                 "kept (recording marked aborted)") from None
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
        first = self.n_runs
        chunk = len(self.meta["chunks"])
        self.meta["chunks"].append({"file": name, "runs": [first, first + len(runs)], "n_samples": int(sum(lengths)),
                                    "columns": encoding})
        for i, (r, n) in enumerate(zip(runs, lengths)):
            self.meta["runs"].append({"index": first + i, "chunk": chunk, "n_samples": int(n),
                                      "status": status if i == len(runs) - 1 else "complete", "meta": r.meta})
        self.n_runs += len(runs)
        self.n_samples += int(sum(lengths))
        self.meta.update(n_runs=self.n_runs, n_samples=self.n_samples)
        try:
            _dump_meta(self._meta_path, self.meta)
        except OSError as exc:
            self.closed = True
            raise RecordingError(f"{self._meta_path}: {_failure_reason(exc)}; the chunks named in it are kept") from None

    def close(self, status: str = "complete", reason: str | None = None, **extra: Any) -> None:
        """Finish the recording; a second call does nothing.

        Parameters
        ----------
        status : str
            ``"complete"`` or ``"aborted"``.
        reason : str or None
            Why it was aborted.
        **extra : Any
            More metadata fields (JSON-serialisable).

        Raises
        ------
        RecordingError
            If ``status`` is neither.
        """
        if status not in ("complete", "aborted"):
            raise RecordingError(f"status must be 'complete' or 'aborted', got {status!r}")
        if self.closed:
            return
        self.closed = True
        self.meta.update(extra)
        self.meta.update(status=status, reason=reason, n_runs=self.n_runs, n_samples=self.n_samples)
        try:
            _dump_meta(self._meta_path, self.meta)
        except OSError:
            pass   # the last meta.json stays: status "running", counts those of the chunks on disk

    def __enter__(self) -> "SeriesWriter":
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: Any) -> None:
        if exc_type is None:
            self.close("complete")
        else:
            self.close("aborted", reason=f"{exc_type.__name__}: {exc}")


def _load_meta(folder: Path) -> dict[str, Any]:
    meta_path = folder / "meta.json"
    if not meta_path.is_file():
        raise RecordingError(f"{folder}: missing meta.json")
    try:
        meta = json.loads(meta_path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise RecordingError(f"{meta_path}: not readable as JSON ({exc})") from None
    if not isinstance(meta, dict):
        raise RecordingError(f"{meta_path}: expected a JSON object, got {type(meta).__name__}")
    if meta.get("format") not in (FORMAT, SERIES_FORMAT):
        raise RecordingError(f"{meta_path}: field 'format' is {meta.get('format')!r}, expected {FORMAT!r} "
                             f"or {SERIES_FORMAT!r}")
    return meta


def _check_time(where: Path, t: np.ndarray, rate: Any) -> None:
    if t.size > 1:
        steps = np.diff(t)
        bad = np.flatnonzero(~(steps > 0))
        if bad.size:
            k = int(bad[0]) + 1     # data index; the file's row k + 2 (the header is row 1)
            raise RecordingError(f"{where}: column {TIME!r} is not increasing at row {k + 2} "
                                 f"({float(t[k - 1])!r} then {float(t[k])!r})")
        if isinstance(rate, (int, float)) and rate > 0:
            dt = 1.0 / rate
            off = np.flatnonzero(np.abs(steps - dt) > _RATE_TOLERANCE * dt)
            if off.size:
                k = int(off[0]) + 1
                raise RecordingError(f"{where}: column {TIME!r} steps by {steps[k - 1]:.6g} s at row {k + 2}, "
                                     f"but meta.json's sample_rate_Hz {rate} gives {dt:.6g} s")


def _read_csv(folder: Path, meta: dict[str, Any]) -> Recording:
    csv_path = folder / "samples.csv"
    if not csv_path.is_file():
        raise RecordingError(f"{folder}: missing samples.csv")
    text = csv_path.read_text(encoding="utf-8", errors="replace")
    if not text:
        raise RecordingError(f"{csv_path}: empty file; expected the header row {meta.get('columns')}")
    lines = text.split("\n")
    complete_last = lines[-1] == ""     # a file that ends in a newline ends in a whole row
    if complete_last:
        lines.pop()
    header = next(csv.reader([lines[0]]))
    if header != meta.get("columns"):
        raise RecordingError(f"{csv_path}: header {header} differs from meta.json columns {meta.get('columns')}")
    rows = lines[1:]
    status = meta.get("status")
    if rows and not complete_last:
        if status == "complete":
            raise RecordingError(f"{csv_path}: the last row (row {len(rows) + 1}) is cut short "
                                 f"({rows[-1][-40:]!r} without its newline) in a recording marked complete")
        rows.pop()   # a crashed run's last, unfinished line
    width = len(header)
    data = np.empty((len(rows), width))
    for i, line in enumerate(rows):
        cells = line.split(",")
        if len(cells) != width:
            raise RecordingError(f"{csv_path}: row {i + 2} has {len(cells)} cells, the header {width}")
        try:
            data[i] = [float(c) for c in cells]
        except ValueError:
            j, cell = next((j, c) for j, c in enumerate(cells) if not _is_number(c))
            raise RecordingError(f"{csv_path}: row {i + 2}, column {header[j]!r}: {cell!r} is not a number") from None
    n_meta = meta.get("n_samples")
    if isinstance(n_meta, int):
        if len(rows) < n_meta or (status in ("complete", "aborted") and len(rows) != n_meta):
            raise RecordingError(f"{csv_path}: {len(rows)} rows, but meta.json (status {status!r}) counts "
                                 f"{n_meta} samples; the file is truncated or was changed")
    rate = (meta.get("experiment") or {}).get("sample_rate_Hz") if isinstance(meta.get("experiment"), dict) else None
    _check_time(csv_path, data[:, 0], rate)
    return Recording(time_s=data[:, 0], signals={h: data[:, i] for i, h in enumerate(header) if i > 0}, meta=meta)


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _read_series(folder: Path, meta: dict[str, Any]) -> list[Recording]:
    meta_path = folder / "meta.json"
    try:
        columns = [c["name"] for c in meta["columns"]]
        quantum = {c["name"]: c.get("quantum") or 0.0 for c in meta["columns"]}
        rate, chunks, runs = float(meta["sample_rate_Hz"]), meta["chunks"], meta["runs"]
    except (KeyError, TypeError, ValueError) as exc:
        raise RecordingError(f"{meta_path}: field {exc} is missing or malformed") from None
    common = {k: v for k, v in meta.items() if k not in ("runs", "chunks")}
    out: list[Recording] = []
    dt = 1.0 / rate
    for ci, ch in enumerate(chunks):
        path = folder / str(ch.get("file"))
        try:
            with np.load(path, allow_pickle=False) as z:
                planes = {c: z[c + ".npy" if c + ".npy" in z.files else c] for c in columns}
        except (OSError, ValueError, KeyError, zipfile.BadZipFile, EOFError) as exc:
            raise RecordingError(f"{path}: not a readable chunk of this recording ({type(exc).__name__}: {exc})") from None
        values = {}
        for c in columns:
            enc = ch["columns"][c]
            try:
                v = _from_planes(planes[c], enc["dtype"])
            except (ValueError, TypeError) as exc:
                raise RecordingError(f"{path}: column {c!r} does not decode as {enc['dtype']} ({exc})") from None
            values[c] = quantum[c] * v.astype(float) if enc["encoding"] == "counts" else v
            if v.size != ch["n_samples"]:
                raise RecordingError(f"{path}: column {c!r} has {v.size} samples, meta.json counts {ch['n_samples']}")
        a = 0
        for r in runs[ch["runs"][0]:ch["runs"][1]]:
            if r.get("chunk") != ci:
                raise RecordingError(f"{meta_path}: run {r.get('index')} is not in chunk {ci} as its range says")
            n = int(r["n_samples"])
            rmeta = dict(common, **r["meta"], run_index=r["index"], run_status=r["status"])
            out.append(Recording(time_s=np.arange(n) * dt, signals={c: values[c][a:a + n] for c in columns},
                                 meta=rmeta))
            a += n
        if a != ch["n_samples"]:
            raise RecordingError(f"{path}: its runs count {a} samples, meta.json's chunk entry {ch['n_samples']}")
    if len(out) != meta.get("n_runs") or sum(len(r) for r in out) != meta.get("n_samples"):
        raise RecordingError(f"{meta_path}: the chunks hold {len(out)} run(s) of {sum(len(r) for r in out)} samples, "
                             f"but n_runs is {meta.get('n_runs')} and n_samples {meta.get('n_samples')}")
    return out


def read_runs(folder: Path) -> list[Recording]:
    """Every run of a recording folder: the runs of a series, or the one run of a single-run recording.

    Parameters
    ----------
    folder : pathlib.Path
        The recording folder.

    Returns
    -------
    list of Recording
        The runs in order (a run's ``meta`` holds the series' common fields and its own).

    Raises
    ------
    RecordingError
        If the recording is missing, damaged or of an unknown format (see :func:`read`).
    """
    folder = Path(folder)
    meta = _load_meta(folder)
    if meta["format"] == SERIES_FORMAT:
        return _read_series(folder, meta)
    return [_read_csv(folder, meta)]


def read(folder: Path) -> Recording:
    """Read a single-run recording folder (any status); the last incomplete line of a crashed run is dropped.

    A series (``qcar-recording/2``) of one run is read as that run; use
    :func:`read_runs` for a series of several.

    Parameters
    ----------
    folder : pathlib.Path
        The recording folder (with ``meta.json`` and ``samples.csv``, or a series' chunks).

    Returns
    -------
    Recording
        Times, signals and metadata.

    Raises
    ------
    RecordingError
        If a file is missing, ``meta.json`` is not JSON or its ``format`` is
        unknown, the CSV is empty, its header differs from ``meta.json``'s
        ``columns``, a cell is not a number, rows are missing or the last one is
        cut short in a complete recording, the time column is not increasing
        or its rate is not the experiment's, or the folder is a series of
        several runs.
    """
    folder = Path(folder)
    meta = _load_meta(folder)
    if meta["format"] == SERIES_FORMAT:
        runs = _read_series(folder, meta)
        if len(runs) != 1:
            raise RecordingError(f"{folder}: a series of {len(runs)} runs; read it with recording.read_runs")
        return runs[0]
    return _read_csv(folder, meta)
