"""What a pipeline stage reads from the transcription and from ``params.yaml``, recorded as it runs.

DVC runs every stage command with ``DVC_STAGE`` set to the stage's name; when
it is set, importing :mod:`qcar` calls :func:`record_stage`, which notes every
key path read through :mod:`qcar.science.thesis`'s accessors and
:func:`qcar.repro.results.params` (and the report's ``params:``
placeholders), and at exit writes them to ``results/reads/<stage>.json``, a
declared output of the stage.  :mod:`qcar.repro.pipeline` turns these files
into the stages' DVC ``params:``, so that changing one transcribed number
reruns only the stages that read it.

Processes a stage starts (the notebooks' kernels) inherit ``DVC_STAGE`` and
add their reads to a side file, which the first process of the stage merges
into its own when it exits last; the committed reads file is only replaced
then, and only if the stage succeeded (:func:`qcar.repro.results.hold_outputs`).  The file
holds sorted key lists only, so it is the same on every run that reads the
same keys, and no result file changes.
"""

from __future__ import annotations

import atexit
import contextlib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Iterator

from qcar.repro import paths, results
from qcar.science import thesis

__all__ = ["STAGE_ENV", "THESIS_FILE", "PARAMS_FILE", "Reads", "normalise", "recording",
           "reads_path", "read_file", "record_stage"]

#: The variable DVC sets, for each stage command, to the stage's name (``name@key`` in a foreach/matrix).
STAGE_ENV = "DVC_STAGE"
# Set by a stage's first recording process, so the processes it starts merge into its file.
_NESTED_ENV = "QCAR_READS_NESTED"
# ... and the side file its processes add their reads to.
_CHILDREN_ENV = "QCAR_READS_CHILDREN"

#: The DVC params files, as dvc.yaml names them (repository-relative).
THESIS_FILE = "src/qcar/data/thesis.yaml"
PARAMS_FILE = "params.yaml"


def normalise(keys: Iterable[str]) -> list[str]:
    """The smallest sorted list of key paths covering ``keys``: a path under another is dropped.

    Parameters
    ----------
    keys : iterable of str
        Dotted key paths; ``""`` stands for the whole file.

    Returns
    -------
    list of str
        ``[""]`` if the whole file was read; else the sorted paths none of
        whose ancestors is also present (DVC tracks a key's whole subtree).
    """
    unique = set(keys)
    if "" in unique:
        return [""]
    kept = []
    for key in sorted(unique):
        parts = key.split(".")
        if not any(".".join(parts[:i]) in unique for i in range(1, len(parts))):
            kept.append(key)
    return kept


@dataclass
class Reads:
    """Key paths read from the two DVC params files.

    Attributes
    ----------
    thesis : set of str
        Dotted paths into ``src/qcar/data/thesis.yaml``.
    params : set of str
        Dotted paths into ``params.yaml``.
    """

    thesis: set[str] = field(default_factory=set)
    params: set[str] = field(default_factory=set)

    def as_dict(self) -> dict[str, list[str]]:
        """The reads as the JSON file holds them.

        Returns
        -------
        dict
            ``{params file: normalised key list}`` for both files.
        """
        return {PARAMS_FILE: normalise(self.params), THESIS_FILE: normalise(self.thesis)}

    def update(self, other: dict[str, list[str]]) -> None:
        """Add the reads of a file written by :meth:`as_dict`.

        Parameters
        ----------
        other : dict
            ``{params file: key list}``.

        Raises
        ------
        ValueError
            If ``other`` names a file other than the two params files.
        """
        unknown = set(other) - {PARAMS_FILE, THESIS_FILE}
        if unknown:
            raise ValueError(f"reads file names unknown params files {sorted(unknown)}")
        self.params.update(other.get(PARAMS_FILE, []))
        self.thesis.update(other.get(THESIS_FILE, []))


@contextlib.contextmanager
def recording() -> Iterator[Reads]:
    """Record the transcription and ``params.yaml`` reads made inside the ``with`` block.

    Yields
    ------
    Reads
        Filled while the block runs.
    """
    reads = Reads()
    thesis.READ_HOOKS.append(reads.thesis.add)
    results.PARAM_HOOKS.append(reads.params.add)
    try:
        yield reads
    finally:
        thesis.READ_HOOKS.remove(reads.thesis.add)
        results.PARAM_HOOKS.remove(reads.params.add)


def reads_path(stage: str, root: Path | None = None) -> Path:
    """The file a stage's reads are written to, ``results/reads/<stage>.json``.

    Parameters
    ----------
    stage : str
        The stage's DVC name (``name@key`` for a foreach/matrix item).
    root : Path, optional
        The checkout; :data:`qcar.repro.paths.ROOT` by default.

    Returns
    -------
    Path
    """
    base = paths.RESULTS if root is None else root / "results"
    return base / "reads" / f"{stage}.json"


def read_file(path: Path) -> dict[str, list[str]]:
    """A reads file, as written by a recorded stage.

    Parameters
    ----------
    path : Path
        ``results/reads/<stage>.json``.

    Returns
    -------
    dict
        ``{params file: key list}``.
    """
    with open(path, encoding="utf-8") as fh:
        return json.load(fh)


def _write(stage: str, reads: Reads, children: Path, nested: bool) -> None:
    if nested:
        # A process the stage started: its reads go to the side file the stage's first process merges.
        if children.exists():
            reads.update(read_file(children))
        children.parent.mkdir(parents=True, exist_ok=True)
        children.write_text(json.dumps(reads.as_dict(), sort_keys=True), encoding="utf-8")
        return
    if children.exists():
        reads.update(read_file(children))
        children.unlink()
    results.write_json(reads_path(stage), reads.as_dict())


def record_stage(stage: str) -> None:
    """Record this process's reads for ``stage`` and write them at exit (see the module docstring).

    Parameters
    ----------
    stage : str
        The stage's DVC name, from ``DVC_STAGE``.
    """
    nested = os.environ.get(_NESTED_ENV) == stage and bool(os.environ.get(_CHILDREN_ENV))
    if not nested:
        # The committed reads file is left alone (a failed stage must not change it); this run's
        # file is written from scratch, with the reads of the processes it starts from a side file.
        os.environ[_NESTED_ENV] = stage
        side = reads_path(stage).with_name(f".{stage}.{os.getpid()}.children.json")
        os.environ[_CHILDREN_ENV] = str(side)
    children = Path(os.environ[_CHILDREN_ENV])
    reads = Reads()
    reads.thesis.update(thesis.keys_read())     # what modules read at import, before this started
    thesis.READ_HOOKS.append(reads.thesis.add)
    results.PARAM_HOOKS.append(reads.params.add)
    atexit.register(_write, stage, reads, children, nested)
