"""Where a stage's "real system" data come from: a lab's hardware recordings, else the MuJoCo rig.

The thesis's measurements are not available, so by default the stages that
compare models with measured data run the experiment on the MuJoCo rig fitted
to Table 4.1 and label it as a stand-in.  A lab that runs the experiments on
its own rig (``python -m qcar run <experiment> --backend hardware``) puts the
recording folders under ``data/recordings/<experiment>/``; every complete
recording there whose ``meta.json`` names the hardware backend is then used
instead, and the figures and results say so.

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

__all__ = ["HARDWARE", "MUJOCO_LABEL", "Measured", "hardware_recordings", "measured"]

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


def hardware_recordings(experiment: str, root: Path | None = None,
                        signals: tuple[str, ...] = ()) -> list[tuple[Path, recording.Recording]]:
    """Complete hardware recordings of ``experiment`` under ``root/<experiment>``, sorted by folder name.

    A folder there that is not a complete hardware recording is an error (the
    message names it), not silently skipped: a simulated or aborted run mixed
    into the lab's data would be passed off as measured.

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
        If a recording there is not from the hardware backend, not complete, of
        another experiment, has lost samples or lacks one of ``signals``, or if
        the recordings' sample rates differ.
    """
    base = (paths.RECORDINGS if root is None else Path(root)) / experiment
    if not base.is_dir():
        return []
    out = []
    for meta in sorted(base.rglob("meta.json")):
        rec = recording.read(meta.parent)
        backend = rec.meta.get("backend", {}).get("backend")
        if backend != HARDWARE:
            raise recording.RecordingError(f"{meta}: field 'backend.backend' is {backend!r}; only {HARDWARE!r} "
                                           f"recordings belong in {base}")
        if rec.meta.get("status") != "complete":
            raise recording.RecordingError(f"{meta}: field 'status' is {rec.meta.get('status')!r} "
                                           f"(reason {rec.meta.get('reason')!r}); move aborted runs out of {base}")
        kind = rec.meta.get("experiment", {}).get("inputs", {}).get("kind")
        if kind != experiment:
            raise recording.RecordingError(f"{meta}: field 'experiment.inputs.kind' is {kind!r}; only {experiment!r} "
                                           f"recordings belong in {base}")
        # A column that is NaN throughout is a sensor the rig does not have (the hardware backend
        # writes it so); NaN in part of a column is a sample lost on the link.
        lost = {k: int(np.count_nonzero(~np.isfinite(v))) for k, v in rec.signals.items()
                if not np.all(np.isnan(v))}
        if any(lost.values()):
            raise recording.RecordingError(f"{meta.parent}: {max(lost.values())} sample(s) lost on the link "
                                           f"(non-finite in {sorted(k for k, n in lost.items() if n)}); the analysis "
                                           "needs complete records: repeat the run or move it out")
        missing = [x for x in signals if x not in rec.signals or np.all(np.isnan(rec.signals[x]))]
        if missing:
            raise recording.RecordingError(f"{meta.parent}: the rig did not measure {missing}, which this stage needs")
        out.append((meta.parent, rec))
    rates = {float(r.meta["experiment"]["sample_rate_Hz"]) for _, r in out}
    if len(rates) > 1:
        raise recording.RecordingError(f"{base}: the recordings have different sample rates {sorted(rates)} Hz")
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
