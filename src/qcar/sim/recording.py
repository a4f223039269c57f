"""Recordings: an open, streamable on-disk format with units and metadata.

A recording is a folder::

    <name>/
      meta.json     experiment definition, backend, parameters, seed, software
                    versions, status ("running" | "complete" | "aborted") and reason
      samples.csv   one header row "time_s,<signal>,..." (units are in the signal
                    names, e.g. body_acceleration_m_s2), then one row per sample

``meta.json`` is written before the first sample and rewritten atomically
(temporary file + rename) when the run ends, so a crash leaves status
"running" with every sample flushed so far; an exception or Ctrl-C inside
:class:`Writer` marks it "aborted" with the reason.  A folder that exists is
never reused.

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
"""

from __future__ import annotations

import csv
import io
import json
import os
import platform
from dataclasses import dataclass
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

__all__ = ["FORMAT", "TIME", "PACKAGES", "RecordingError", "software_versions", "Recording", "Writer", "read"]

FORMAT = "qcar-recording/1"
TIME = "time_s"
PACKAGES = ("numpy", "scipy", "control", "mujoco", "qcar")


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
        The contents of ``meta.json``.
    """

    time_s: np.ndarray
    signals: dict[str, np.ndarray]
    meta: dict[str, Any]

    def __len__(self) -> int:
        return int(self.time_s.size)


def _dump_meta(path: Path, meta: Mapping[str, Any]) -> None:
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(meta, indent=2, sort_keys=True, default=_jsonable) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, np.bool_):
        return bool(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


class Writer:
    """Stream samples into a new recording folder; see the module docstring.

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
        Rows appended so far.
    closed : bool
        Whether :meth:`close` has run.

    Raises
    ------
    RecordingError
        If ``folder`` exists, or ``columns`` has duplicates or contains ``time_s``.
    """

    def __init__(self, folder: Path, columns: Sequence[str], meta: Mapping[str, Any], flush_every: int = 1000) -> None:
        folder = Path(folder)
        if folder.exists():
            raise RecordingError(f"{folder}: a recording (or file) already exists there; recordings are never overwritten")
        if len(set(columns)) != len(columns) or TIME in columns:
            raise RecordingError(f"columns must be unique signal names without {TIME!r}, got {list(columns)}")
        folder.mkdir(parents=True)
        self.folder = folder
        self.columns = list(columns)
        self.meta = dict(meta)
        self.meta.update(format=FORMAT, status="running", columns=[TIME] + self.columns,
                         software=software_versions(), n_samples=0)
        self._meta_path = folder / "meta.json"
        _dump_meta(self._meta_path, self.meta)
        self._fh = open(folder / "samples.csv", "w", encoding="utf-8", newline="")
        self._fh.write(",".join([TIME] + self.columns) + "\n")
        self._fh.flush()
        self._since_flush = 0
        self.flush_every = int(flush_every)
        self.n_samples = 0
        self.closed = False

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
            If the writer is closed, a column is missing, or a signal's length differs from ``time_s``'s.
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
        buf = io.StringIO()
        # repr-exact floats: a recording read back equals what was measured.
        np.savetxt(buf, np.column_stack(cols), delimiter=",", fmt="%.17g")
        self._fh.write(buf.getvalue())
        self.n_samples += t.size
        self._since_flush += t.size
        if self._since_flush >= self.flush_every:
            self.flush()

    def flush(self) -> None:
        """Write buffered rows to disk (with fsync) and rewrite ``meta.json`` with the sample count."""
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self._since_flush = 0
        self.meta["n_samples"] = self.n_samples
        _dump_meta(self._meta_path, self.meta)

    def close(self, status: str = "complete", reason: str | None = None, **extra: Any) -> None:
        """Flush and finish; ``status`` is "complete" or "aborted" (with a reason).

        A second call does nothing.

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
            If ``status`` is neither.
        """
        if self.closed:
            return
        if status not in ("complete", "aborted"):
            raise RecordingError(f"status must be 'complete' or 'aborted', got {status!r}")
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self._fh.close()
        self.meta.update(extra)
        self.meta.update(status=status, reason=reason, n_samples=self.n_samples)
        _dump_meta(self._meta_path, self.meta)
        self.closed = True

    def __enter__(self) -> "Writer":
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: Any) -> None:
        if exc_type is None:
            self.close("complete")
        else:
            self.close("aborted", reason=f"{exc_type.__name__}: {exc}")


def read(folder: Path) -> Recording:
    """Read a recording folder (any status); the last incomplete line of a crashed run is dropped.

    Parameters
    ----------
    folder : pathlib.Path
        The recording folder (with ``meta.json`` and ``samples.csv``).

    Returns
    -------
    Recording
        Times, signals and metadata.

    Raises
    ------
    RecordingError
        If a file is missing, ``meta.json``'s ``format`` is not :data:`FORMAT`,
        or the CSV header differs from ``meta.json``'s ``columns``.
    """
    folder = Path(folder)
    meta_path, csv_path = folder / "meta.json", folder / "samples.csv"
    for p in (meta_path, csv_path):
        if not p.exists():
            raise RecordingError(f"{folder}: missing {p.name}")
    meta = json.loads(meta_path.read_text(encoding="utf-8"))
    if meta.get("format") != FORMAT:
        raise RecordingError(f"{meta_path}: field 'format' is {meta.get('format')!r}, expected {FORMAT!r}")
    with open(csv_path, encoding="utf-8", newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        if header != meta["columns"]:
            raise RecordingError(f"{csv_path}: header {header} differs from meta.json columns {meta['columns']}")
        rows = [r for r in reader if len(r) == len(header)]
    data = np.array(rows, dtype=float).reshape(-1, len(header))
    return Recording(time_s=data[:, 0], signals={h: data[:, i] for i, h in enumerate(header) if i > 0}, meta=meta)
