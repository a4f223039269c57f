"""What the report's placeholders read: result files, the claims ledger, params.yaml, the thesis, versions.

:class:`Sources` reads (and caches) the pipeline's outputs from folders that
tests can override; :func:`lookup` follows a dotted path through a result's
values; :func:`caption` and :func:`installed_version` read the thesis's
figure captions and the installed software's versions.

Examples
--------
>>> lookup({"a": {"b.c": [{"value": 1, "note": "n"}, 2]}}, "a.b.c.0", "example")
1
>>> lookup({"a": {"value": [5, 6], "note": "n"}}, "a.1", "example")
6
"""

from __future__ import annotations

import importlib.metadata
import platform
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from qcar.repro import paths, results

from qcar.science import thesis

__all__ = ["Sources", "caption", "installed_version", "lookup"]


def lookup(node: Any, path: str, what: str) -> Any:
    """Follow a dotted path; a dict key that itself contains dots is matched whole (longest first).

    Parameters
    ----------
    node : Any
        The nested dicts and lists to look into.
    path : str
        Dotted keys and list indices (``a.b.0``); a ``{value, note}`` leaf on
        the way is indexed through its value.
    what : str
        What ``node`` is, for the error message (e.g. ``results/x.json values``).

    Returns
    -------
    Any
        The value at ``path`` (a ``{value, note}`` leaf gives its value).

    Raises
    ------
    KeyError
        If the path does not exist; the message names ``what``, the path, the
        failing part and (some of) the keys that are there.
    """
    current, parts, i = node, path.split("."), 0
    while i < len(parts):
        part = parts[i]
        if isinstance(current, dict):
            j = next((j for j in range(len(parts), i, -1) if ".".join(parts[i:j]) in current), None)
            if j is not None:
                current, i = current[".".join(parts[i:j])], j
                continue
            if "value" in current:   # a {value, note} leaf: index into its value
                current = current["value"]
                continue
        elif isinstance(current, list) and part.lstrip("-").isdigit() and -len(current) <= int(part) < len(current):
            current, i = current[int(part)], i + 1
            continue
        known = sorted(current)[:12] if isinstance(current, dict) else type(current).__name__
        raise KeyError(f"{what} has no {path!r} (failed at {part!r}; there: {known})")
    if isinstance(current, dict) and "value" in current:
        return current["value"]
    return current


def installed_version(dist: str) -> str:
    """Version of an installed distribution (or of the interpreter for ``python``).

    Parameters
    ----------
    dist : str
        A distribution name (``numpy``), or ``python``.

    Returns
    -------
    str
        Its version, or ``"not installed"``.
    """
    if dist == "python":
        return platform.python_version()
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def caption(number: str) -> str:
    """The thesis's caption of its Figure ``number`` (from the transcription).

    Parameters
    ----------
    number : str
        A figure number such as ``"5.4"``.

    Returns
    -------
    str
        The caption as transcribed in ``thesis.yaml: captions``.

    Raises
    ------
    qcar.science.thesis.ThesisKeyError
        If the transcription has no caption for that figure (raised by
        :func:`qcar.science.thesis.value`).
    """
    return str(thesis.value(f"captions.fig_{number.replace('.', '_')}"))


@dataclass
class Sources:
    """Where the placeholders read from (folders overridable for tests).

    Attributes
    ----------
    results_dir : Path
        The folder of the stages' result files (``results/``).
    figures_dir : Path
        The folder of the figures (``figures/``).
    params_path : Path
        The pipeline parameters (``params.yaml``).
    """

    results_dir: Path = paths.RESULTS
    figures_dir: Path = paths.FIGURES
    params_path: Path = paths.PARAMS
    _cache: dict[str, Any] = field(default_factory=dict, repr=False, init=False)

    def result(self, stage: str) -> dict[str, Any]:
        """The result file of a stage, read once.

        Parameters
        ----------
        stage : str
            The stage name (``results/<stage>.json``).

        Returns
        -------
        dict
            The file's content.

        Raises
        ------
        KeyError
            If the stage has no result file.
        """
        if stage not in self._cache:
            path = self.results_dir / f"{stage}.json"
            if not path.exists():
                raise KeyError(f"no result file {path.name} (stage {stage!r})")
            self._cache[stage] = results.read_json(path)
        return self._cache[stage]

    def ledger(self) -> dict[str, Any]:
        """The claims ledger, ``results/claims.json``.

        Returns
        -------
        dict
            The ledger (``claims``, ``counts``, ``total``, ...).
        """
        return self.result("claims")

    def claim(self, cid: str) -> dict[str, Any]:
        """One row of the claims ledger.

        Parameters
        ----------
        cid : str
            The claim's id.

        Returns
        -------
        dict
            The claim's row in ``results/claims.json``.

        Raises
        ------
        KeyError
            If the ledger has no claim with that id.
        """
        for row in self.ledger()["claims"]:
            if row["id"] == cid:
                return row
        raise KeyError(f"results/claims.json has no claim {cid!r}")

    def params(self) -> dict[str, Any]:
        """The pipeline parameters, read once.

        Returns
        -------
        dict
            The content of ``params.yaml``.
        """
        if "__params__" not in self._cache:
            with open(self.params_path, encoding="utf-8") as fh:
                self._cache["__params__"] = yaml.safe_load(fh)
        return self._cache["__params__"]
