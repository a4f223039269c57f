"""Where a stage's "real system" data come from: a lab's hardware recordings, else the MuJoCo rig.

The thesis's measurements are not available, so by default the stages that
compare models with measured data run the experiment on the MuJoCo rig fitted
to Table 4.1 and label it as a stand-in.  A lab that runs the experiments on
its own rig (``python -m qcar run <experiment> --backend hardware``) puts the
recording folders under ``data/recordings/<experiment>/``; the recordings
there are then used instead, and the figures and results say so.

Every folder there must be a complete, undamaged recording of that
experiment made with the hardware backend on a physical rig (not the
emulator); anything else stops the stage with a one-line error naming the
folder.  A folder holding no usable recording is never a reason to fall back
to the stand-in: only the absence of ``data/recordings/<experiment>`` is.

Examples
--------
>>> import tempfile, pathlib
>>> from qcar.repro import datasource
>>> datasource.hardware_recordings("sine_sum", root=pathlib.Path(tempfile.mkdtemp()))
[]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from qcar.repro import paths

from qcar.sim import recording

__all__ = ["HARDWARE", "MUJOCO_LABEL", "Measured", "recording_folders", "hardware_recordings", "measured"]

HARDWARE = "hardware"
MUJOCO_LABEL = "MuJoCo rig fitted to Table 4.1 (stand-in for the real system)"


@dataclass
class Measured:
    """The recordings a stage treats as the real system, and what they are.

    Attributes
    ----------
    kind : str
        ``"hardware"`` (a lab's recordings) or ``"mujoco"`` (the simulated stand-in).
    label : str
        What they are, for figure legends and results.
    recordings : list of qcar.sim.recording.Recording
        The recordings.
    folders : list of str
        The recording folders (relative to the checkout where inside it); empty for the stand-in.
    """

    kind: str                       # "hardware" or "mujoco"
    label: str                      # for figure legends and results
    recordings: list[recording.Recording]
    folders: list[str] = field(default_factory=list)

    def describe(self) -> dict[str, Any]:
        """What the data are, for a stage's result file.

        Returns
        -------
        dict
            ``kind``, ``label``, ``n_recordings`` and ``folders``.
        """
        return {"kind": self.kind, "label": self.label, "n_recordings": len(self.recordings), "folders": self.folders}


def _relative(path: Path) -> str:
    return str(path.relative_to(paths.ROOT)) if path.is_relative_to(paths.ROOT) else str(path)


def recording_folders(base: Path) -> list[Path]:
    """Every recording folder under ``base``, sorted; any other folder there is an error naming it.

    A folder holding ``meta.json`` is a recording (its contents are not
    searched further); a folder holding only folders groups recordings (e.g. one
    session's runs).  Anything else (a folder without ``meta.json`` holding
    files, or an empty one) cannot be told apart from a recording that lost its
    metadata, so it is refused instead of skipped.  Hidden entries (``.``) are
    ignored.

    Parameters
    ----------
    base : Path
        An experiment's folder, ``data/recordings/<experiment>``.

    Returns
    -------
    list of Path
        The recording folders, sorted by path.

    Raises
    ------
    qcar.sim.recording.RecordingError
        If a folder there is neither a recording nor a group of them, or
        ``base`` holds no recording at all.
    """
    found: list[Path] = []
    todo = [base]
    while todo:
        folder = todo.pop()
        if (folder / "meta.json").is_file():
            found.append(folder)
            continue
        entries = [e for e in folder.iterdir() if not e.name.startswith(".")]
        dirs = [e for e in entries if e.is_dir()]
        if folder != base and (not dirs or len(dirs) != len(entries)):
            what = "is empty" if not entries else f"holds {sorted(e.name for e in entries if not e.is_dir())}"
            raise recording.RecordingError(f"{_relative(folder)}: not a recording (no meta.json; the folder {what}); "
                                           f"every folder in {_relative(base)} must be a recording: "
                                           "restore its meta.json or move it out")
        todo.extend(dirs)
    if not found:
        raise recording.RecordingError(f"{_relative(base)}: no recording (no folder with meta.json) in it; remove the "
                                       "folder to use the MuJoCo stand-in, or add the rig's recordings")
    return sorted(found)


def _read(folder: Path) -> recording.Recording:
    """:func:`qcar.sim.recording.read`, with any failure turned into a RecordingError naming the folder."""
    name = _relative(folder)
    try:
        return recording.read(folder)
    except recording.RecordingError as exc:
        text = str(exc)
        raise recording.RecordingError(text if name in text or str(folder) in text
                                       else f"{name}: {text}") from exc
    except (ValueError, KeyError, TypeError, StopIteration, OSError) as exc:
        # An unreadable meta.json or samples.csv (bad JSON, a text cell, an empty file) of a format
        # check that predates this one: still a damaged recording, named as such.
        raise recording.RecordingError(f"{name}: damaged recording, cannot be read "
                                       f"({type(exc).__name__}: {exc})") from exc


def _target_check(folder: str, meta: dict[str, Any], base: str) -> None:
    """Refuse a recording whose target is an emulator, or does not say what it was."""
    target = meta.get("target")
    if not isinstance(target, dict):
        raise recording.RecordingError(
            f"{folder}: meta.json has no 'target' record (recorded by an older host, so it cannot be told apart "
            f"from an emulator run); re-record it on the rig, or move it out of {base}")
    emulated = target.get("emulated")
    if not isinstance(emulated, bool):
        raise recording.RecordingError(f"{folder}: field 'target.emulated' is {emulated!r}, expected true or false")
    if emulated:
        raise recording.RecordingError(f"{folder}: recorded from an emulated target ({target.get('name')!r}, "
                                       f"'target.emulated' is true); only runs on a physical rig belong in {base}")


def _count_and_rate_check(folder: str, rec: recording.Recording) -> None:
    """Rows against the experiment's sample count and meta's, the time column against the experiment's rate."""
    exp = rec.meta.get("experiment", {})
    try:
        rate_Hz = float(exp["sample_rate_Hz"])
        expected = int(exp["n_samples"])
    except (KeyError, TypeError, ValueError):
        raise recording.RecordingError(f"{folder}: meta.json's 'experiment' lacks a numeric 'sample_rate_Hz' and "
                                       "'n_samples'; cannot check the recording against its experiment") from None
    if not (np.isfinite(rate_Hz) and rate_Hz > 0):
        raise recording.RecordingError(f"{folder}: field 'experiment.sample_rate_Hz' is {rate_Hz!r}, "
                                       "expected a positive number")
    written = rec.meta.get("n_samples")
    if len(rec) != expected or written != expected:
        raise recording.RecordingError(f"{folder}: samples.csv has {len(rec)} complete row(s), meta.json's "
                                       f"'n_samples' says {written!r} and the experiment has {expected}: the recording "
                                       "is truncated or damaged; repeat the run or move it out")
    if len(rec) < 2:
        return
    step = np.diff(rec.time_s)
    dt = 1.0 / rate_Hz
    # Times are the experiment's grid k/rate (the host stamps samples by tick, not by clock), so any
    # step off by more than a rounding error is a wrong rate, a gap or a reordering.
    back = np.flatnonzero(~(step > 0))
    bad = back if back.size else np.flatnonzero(~(np.abs(step - dt) <= 1e-6 * dt))
    if bad.size:
        i = int(bad[0])
        what = ("not increasing" if step[i] <= 0 else
                f"at {1.0 / float(np.median(step)):.6g} Hz" if np.all(np.abs(step - np.median(step)) <= 1e-6 * dt)
                else "unevenly spaced")
        raise recording.RecordingError(f"{folder}: column 'time_s' is {what} (rows {i + 2} to {i + 3} of samples.csv "
                                       f"step {step[i]:.6g} s) where the experiment's "
                                       f"{rate_Hz:g} Hz needs {dt:.6g} s; repeat the run or move it out")


def hardware_recordings(experiment: str, root: Path | None = None,
                        signals: tuple[str, ...] = ()) -> list[tuple[Path, recording.Recording]]:
    """Complete hardware recordings of ``experiment`` under ``root/<experiment>``, sorted by folder name.

    Every folder there is accounted for (:func:`recording_folders`), and a
    recording that is not a complete, undamaged hardware recording from a
    physical rig is an error (the message names its folder), not silently
    skipped: a simulated, emulated, aborted or damaged run mixed into the
    lab's data would be passed off as measured.

    Parameters
    ----------
    experiment : str
        The experiment's name in :mod:`qcar.sim.catalog` (the recordings' ``experiment.inputs.kind``).
    root : Path, optional
        The folder of recordings (``data/recordings`` when None).
    signals : tuple of str
        The measured signals the caller reads: a rig without one of those
        sensors is refused, naming it.

    Returns
    -------
    list of (Path, qcar.sim.recording.Recording)
        Each recording's folder and content; empty when there is no such folder.

    Raises
    ------
    qcar.sim.recording.RecordingError
        If a folder there is not a recording, or a recording cannot be read,
        is not from the hardware backend, was recorded from an emulated target
        or by a host that does not say which target, is not complete, is of
        another experiment, has fewer or more rows than its experiment, a time
        column off the experiment's rate, has lost samples or lacks one of
        ``signals``, or if the recordings' sample rates differ.
    """
    base = (paths.RECORDINGS if root is None else Path(root)) / experiment
    if not base.exists():
        return []
    if not base.is_dir():
        raise recording.RecordingError(f"{_relative(base)}: is a file; recordings of {experiment!r} go in a folder "
                                       "of that name")
    out = []
    for folder in recording_folders(base):
        name = _relative(folder)
        rec = _read(folder)
        backend = rec.meta.get("backend", {}).get("backend")
        if backend != HARDWARE:
            raise recording.RecordingError(f"{name}: field 'backend.backend' is {backend!r}; only {HARDWARE!r} "
                                           f"recordings belong in {_relative(base)}")
        _target_check(name, rec.meta, _relative(base))
        if rec.meta.get("status") != "complete":
            raise recording.RecordingError(f"{name}: field 'status' is {rec.meta.get('status')!r} "
                                           f"(reason {rec.meta.get('reason')!r}); move aborted runs out of "
                                           f"{_relative(base)}")
        kind = rec.meta.get("experiment", {}).get("inputs", {}).get("kind")
        if kind != experiment:
            raise recording.RecordingError(f"{name}: field 'experiment.inputs.kind' is {kind!r}; only {experiment!r} "
                                           f"recordings belong in {_relative(base)}")
        _count_and_rate_check(name, rec)
        # A column that is NaN throughout is a sensor the rig does not have (the hardware backend
        # writes it so); NaN in part of a column is a sample lost on the link.
        lost = {k: int(np.count_nonzero(~np.isfinite(v))) for k, v in rec.signals.items()
                if not np.all(np.isnan(v))}
        if any(lost.values()):
            raise recording.RecordingError(f"{name}: {max(lost.values())} sample(s) lost on the link "
                                           f"(non-finite in {sorted(k for k, n in lost.items() if n)}); the analysis "
                                           "needs complete records: repeat the run or move it out")
        missing = [x for x in signals if x not in rec.signals or np.all(np.isnan(rec.signals[x]))]
        if missing:
            raise recording.RecordingError(f"{name}: the rig did not measure {missing}, which this stage needs")
        out.append((folder, rec))
    rates = {float(r.meta["experiment"]["sample_rate_Hz"]) for _, r in out}
    if len(rates) > 1:
        raise recording.RecordingError(f"{_relative(base)}: the recordings have different sample rates "
                                       f"{sorted(rates)} Hz")
    return out


def measured(experiment: str, simulate, minimum: int = 1, root: Path | None = None,
             signals: tuple[str, ...] = ()) -> Measured:
    """Hardware recordings of ``experiment`` if there are any, else ``simulate()``.

    Parameters
    ----------
    experiment : str
        The experiment's name in :mod:`qcar.sim.catalog`.
    simulate : callable
        Called without arguments when there are no hardware recordings; returns
        the stand-in's recordings (an iterable of :class:`qcar.sim.recording.Recording`).
    minimum : int
        How many recordings the stage needs (e.g. 2 for separate identification
        and validation records).
    root : Path, optional
        The folder of recordings (``data/recordings`` when None).
    signals : tuple of str
        The measured signals the stage reads (a rig without that sensor is refused, naming it).

    Returns
    -------
    Measured
        The recordings and what they are.

    Raises
    ------
    qcar.sim.recording.RecordingError
        If there are hardware recordings but fewer than ``minimum``, or one of
        them is refused (see :func:`hardware_recordings`).
    """
    found = hardware_recordings(experiment, root, signals)
    if found:
        if len(found) < minimum:
            raise recording.RecordingError(f"{(paths.RECORDINGS if root is None else Path(root)) / experiment}: "
                                           f"{len(found)} hardware recording(s), this stage needs {minimum}")
        rel = [str(p.relative_to(paths.ROOT)) if p.is_relative_to(paths.ROOT) else str(p) for p, _ in found]
        return Measured(HARDWARE, f"rig recordings ({len(found)} in data/recordings/{experiment})",
                        [r for _, r in found], rel)
    return Measured("mujoco", MUJOCO_LABEL, list(simulate()))
