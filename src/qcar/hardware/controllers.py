"""Controller files, validated before a controller is allowed near hardware.

Format ``qcar-controller/1``, as YAML (``.yaml``/``.yml``) or NumPy ``.npz``
with the same keys:

``format``       ``"qcar-controller/1"``
``time``         ``"continuous"`` or ``"discrete"``
``dt_s``         sample period [s] (discrete only; must equal the experiment's)
``method``       discretisation of a continuous controller (default ``"tustin"``)
``input``        ``"suspension_deflection_m"`` (the only feedback signal)
``output``       ``"actuator_force_N"``
``A, B, C, D``   state-space matrices, u = C x + D y, x' = A x + B y (positive feedback u = +K y)
``description``  free text (optional)

:func:`validate` checks, in order: finite entries, one input and one output
with the right names, consistent dimensions, the sample period, and the
stability of the discrete closed loop with the nominal plant (the exact
zero-order-hold discretisation of :func:`qcar.science.models.physical_model`, loop
u = K y as in :mod:`qcar.science.verify`).  Any failure raises
:class:`ControllerFileError` naming the field.

Examples
--------
>>> import tempfile, pathlib
>>> import control as ct
>>> from qcar.science import models
>>> from qcar.hardware import controllers
>>> folder, p = pathlib.Path(tempfile.mkdtemp()), models.QuarterCarParams.tuned()
>>> spring_damper = ct.ss(ct.tf([-50.0, 0.0], [1e-4, 0.02, 1.0])) + ct.ss([], [], [], [[-200.0]])
>>> controllers.save(folder / "K.yaml", spring_damper, description="spring and filtered damper")
>>> K, report = controllers.load(folder / "K.yaml", dt_s=1e-3, params=p)
>>> K.order, report["stable"]
(2, True)
>>> controllers.save(folder / "B.yaml", models.appendix_b_controller())   # printed App. B: unstable loop
>>> controllers.load(folder / "B.yaml", dt_s=1e-3, params=p)  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
qcar.hardware.controllers.ControllerFileError: ...B.yaml: the closed loop with the nominal plant is unstable (spectral radius 1.00023 >= 1; ...
"""

from __future__ import annotations

import math
from dataclasses import asdict
from pathlib import Path
from typing import Any, Mapping

import control as ct
import numpy as np
import yaml

from qcar.sim.controller import DiscreteController

from qcar.science import models

__all__ = ["FORMAT", "STABILITY_RADIUS", "ControllerFileError", "save", "load", "validate", "nominal_plant",
           "closed_loop_poles"]

FORMAT = "qcar-controller/1"
# Spectral-radius bound of the discrete closed loop; 1 - 1e-9 keeps round-off on the unit circle out.
STABILITY_RADIUS = 1.0 - 1e-9


class ControllerFileError(ValueError):
    """A controller file is unreadable or fails validation (the message names the file and field)."""


def save(path: Path, K: ct.StateSpace | DiscreteController, description: str = "") -> None:
    """Write a controller file (YAML; floats in repr so the file carries the exact doubles).

    Parameters
    ----------
    path : Path
        The file to write (overwritten if it exists).
    K : control.StateSpace or DiscreteController
        A continuous controller (written with ``method: tustin``, input
        deflection, output force) or a discrete one (written with its
        ``dt_s`` and signal names).
    description : str
        Free text stored in the file's ``description`` field.
    """
    if isinstance(K, DiscreteController):
        d: dict[str, Any] = {"time": "discrete", "dt_s": K.dt_s, "A": K.A, "B": K.B, "C": K.C, "D": K.D,
                             "input": K.input_name, "output": K.output_name}
    else:
        d = {"time": "continuous", "method": "tustin", "A": K.A, "B": K.B, "C": K.C, "D": K.D,
             "input": models.DEFLECTION, "output": models.FORCE}
    d = {"format": FORMAT, "description": description, **{k: (np.asarray(v, float).tolist()
                                                             if k in "ABCD" else v) for k, v in d.items()}}
    Path(path).write_text(yaml.safe_dump(d, sort_keys=False), encoding="utf-8")


def _read(path: Path) -> Mapping[str, Any]:
    path = Path(path)
    try:
        if path.suffix == ".npz":
            with np.load(path, allow_pickle=False) as z:
                return {k: (z[k].item() if z[k].ndim == 0 else z[k]) for k in z.files}
        if path.suffix in (".yaml", ".yml"):
            d = yaml.safe_load(path.read_text(encoding="utf-8"))
            if not isinstance(d, Mapping):
                raise ControllerFileError(f"{path}: expected a mapping of fields, got {type(d).__name__}")
            return d
    except (OSError, ValueError, yaml.YAMLError) as exc:
        if isinstance(exc, ControllerFileError):
            raise
        raise ControllerFileError(f"{path}: cannot read ({exc})") from None
    raise ControllerFileError(f"{path}: expected a .yaml, .yml or .npz controller file")


def _matrix(d: Mapping[str, Any], name: str, where: str) -> np.ndarray:
    if name not in d:
        raise ControllerFileError(f"{where}: missing field {name!r}")
    try:
        m = np.asarray(d[name], dtype=float)
    except (TypeError, ValueError):
        raise ControllerFileError(f"{where}.{name}: expected a matrix of numbers") from None
    if m.ndim == 0 and m.size == 1 and name == "D":
        m = m.reshape(1, 1)
    if m.ndim != 2:
        raise ControllerFileError(f"{where}.{name}: expected a 2-D matrix, got {m.ndim} dimension(s)")
    if not np.all(np.isfinite(m)):
        raise ControllerFileError(f"{where}.{name}: every entry must be finite")
    return m


def nominal_plant(params: models.QuarterCarParams, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact ZOH of the physical model from the force to the deflection: (Ad, Bd_force, C_deflection).

    Parameters
    ----------
    params : QuarterCarParams
        Physical parameters of :func:`qcar.science.models.physical_model`.
    dt_s : float
        Sample period [s].

    Returns
    -------
    tuple of (numpy.ndarray, numpy.ndarray, numpy.ndarray)
        The discrete state matrix (n × n), the column of the discrete input
        matrix for the actuator force (n × 1) and the deflection output row (1 × n).
    """
    G = models.physical_model(params, outputs=[models.DEFLECTION])
    Ad, Bd = models.zoh(G, dt_s)
    iu = list(G.input_labels).index(models.FORCE)
    return Ad, Bd[:, iu:iu + 1], np.asarray(G.C)


def closed_loop_poles(K: DiscreteController, params: models.QuarterCarParams) -> np.ndarray:
    """Eigenvalues of the discrete loop plant (ZOH) + K, u = +K y (the runner's sign).

    Parameters
    ----------
    K : DiscreteController
        The controller, deflection in, force out; its ``dt_s`` sets the plant's discretisation.
    params : QuarterCarParams
        Physical parameters of the nominal plant.

    Returns
    -------
    numpy.ndarray
        The closed-loop eigenvalues (complex), plant states first.
    """
    Ad, Bu, Cy = nominal_plant(params, K.dt_s)
    Acl = np.block([[Ad + Bu @ K.D @ Cy, Bu @ K.C], [K.B @ Cy, K.A]])
    return np.linalg.eigvals(Acl)


def validate(K: DiscreteController, params: models.QuarterCarParams, where: str = "controller") -> dict[str, Any]:
    """Finite, SISO deflection → force, and a stable discrete closed loop with the nominal plant.

    Parameters
    ----------
    K : DiscreteController
        The controller to check.
    params : QuarterCarParams
        Physical parameters of the nominal plant.
    where : str
        Prefix of error messages (the file or experiment the controller comes from).

    Returns
    -------
    dict
        ``stable`` (True), ``spectral_radius`` (largest closed-loop
        eigenvalue magnitude), ``order``, ``dt_s`` [s], ``plant`` (text) and
        ``params`` (the parameters as a dict).

    Raises
    ------
    ControllerFileError
        An entry is not finite, the input or output is not deflection →
        force, or the spectral radius is not below :data:`STABILITY_RADIUS`.
    """
    for name in "ABCD":
        if not np.all(np.isfinite(getattr(K, name))):
            raise ControllerFileError(f"{where}.{name}: every entry must be finite")
    if K.input_name != models.DEFLECTION or K.output_name != models.FORCE:
        raise ControllerFileError(f"{where}: expected input {models.DEFLECTION!r} and output {models.FORCE!r}, "
                                  f"got {K.input_name!r} → {K.output_name!r}")
    poles = closed_loop_poles(K, params)
    radius = float(np.max(np.abs(poles)))
    report = {"stable": radius < STABILITY_RADIUS, "spectral_radius": radius, "order": K.order, "dt_s": K.dt_s,
              "plant": "models.physical_model, exact ZOH", "params": asdict(params)}
    if not report["stable"]:
        bad = sorted((complex(p) for p in poles if abs(p) >= STABILITY_RADIUS), key=abs, reverse=True)
        raise ControllerFileError(
            f"{where}: the closed loop with the nominal plant is unstable (spectral radius {radius:.6g} >= 1; "
            f"poles outside the unit circle: {', '.join(f'{p.real:.6g}{p.imag:+.6g}j' for p in bad[:4])}); "
            "the controller is not allowed near the rig")
    return report


def load(path: Path, dt_s: float, params: models.QuarterCarParams) -> tuple[DiscreteController, dict[str, Any]]:
    """Read, discretise if continuous, and :func:`validate` a controller file.

    Parameters
    ----------
    path : Path
        A ``.yaml``, ``.yml`` or ``.npz`` controller file (format in the module docstring).
    dt_s : float
        The experiment's sample period [s]; a continuous controller is
        discretised at it, a discrete one must have it.
    params : QuarterCarParams
        Physical parameters of the nominal plant of the stability check.

    Returns
    -------
    tuple of (DiscreteController, dict)
        The controller, and :func:`validate`'s report with ``file`` added.

    Raises
    ------
    ControllerFileError
        The file cannot be read, or a field is missing or wrong (format,
        matrices, shapes, signal names, time, dt_s, method), or the check of
        :func:`validate` fails.
    """
    where = str(path)
    d = _read(Path(path))
    if d.get("format") != FORMAT:
        raise ControllerFileError(f"{where}: field 'format' is {d.get('format')!r}, expected {FORMAT!r}")
    A, B, C, D = (_matrix(d, n, where) for n in "ABCD")
    n = A.shape[0]
    expected = {"A": (n, n), "B": (n, 1), "C": (1, n), "D": (1, 1)}
    for name, m in zip("ABCD", (A, B, C, D)):
        if m.shape != expected[name]:
            raise ControllerFileError(f"{where}.{name}: shape {m.shape}, expected {expected[name]} for an order-{n} "
                                      "controller with one input (deflection) and one output (force)")
    for key, want in (("input", models.DEFLECTION), ("output", models.FORCE)):
        if d.get(key) != want:
            raise ControllerFileError(f"{where}.{key}: expected {want!r}, got {d.get(key)!r}")
    time_kind = d.get("time")
    desc = str(d.get("description", "")) or Path(path).name
    if time_kind == "continuous":
        method = d.get("method", "tustin")
        sys = ct.ss(A, B, C, D, inputs=[models.DEFLECTION], outputs=[models.FORCE], name=Path(path).stem)
        try:
            K = DiscreteController.from_continuous(sys, dt_s, method=method, description=desc)
        except ValueError as exc:
            raise ControllerFileError(f"{where}.method: {exc}") from None
    elif time_kind == "discrete":
        file_dt = d.get("dt_s")
        if not isinstance(file_dt, (int, float)) or not math.isclose(float(file_dt), dt_s, rel_tol=1e-12):
            raise ControllerFileError(f"{where}.dt_s: the controller samples at {file_dt!r} s, the experiment at {dt_s} s")
        K = DiscreteController(A, B, C, D, dt_s, description=desc)
    else:
        raise ControllerFileError(f"{where}.time: expected 'continuous' or 'discrete', got {time_kind!r}")
    return K, {"file": str(path), **validate(K, params, where)}
