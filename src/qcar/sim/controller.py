"""A discrete LTI controller closing the loop of an :class:`~qcar.sim.experiment.Experiment`.

Examples
--------
>>> import numpy as np
>>> from qcar.sim.controller import DiscreteController
>>> K = DiscreteController(np.zeros((1, 1)), np.zeros((1, 1)), np.zeros((1, 1)), [[-100.0]], 1e-3)
>>> K.update(0.01)                  # u = -100 y
-1.0
"""

from __future__ import annotations

from typing import Any

import control as ct
import numpy as np

from qcar.science import models

from qcar.sim.experiment import FEEDBACK_SIGNALS, ExperimentError

__all__ = ["DiscreteController"]


class DiscreteController:
    """A discrete LTI controller u_k = C x_k + D y_k, x_{k+1} = A x_k + B y_k.

    Built from a continuous controller by :meth:`from_continuous` (Tustin by
    default: the usual digital implementation of an analogue design, exact in
    its frequency warping at DC).  Input and output names say what it reads
    and drives; the loop sign is u = +K y (MATLAB ``lft``/``hinfsyn``).

    Parameters
    ----------
    A, B, C, D : array_like
        State-space matrices, n×n, n×1, 1×n and 1×1 (SISO).
    dt_s : float
        Sample period [s]; an experiment using the controller must sample at 1 / dt_s.
    input_name : str
        The measured signal it reads (one of :data:`~qcar.sim.experiment.FEEDBACK_SIGNALS`).
    output_name : str
        The signal it drives.
    description : str
        What it is, for the record.

    Raises
    ------
    ExperimentError
        If the matrices are not those of a SISO system or the input is not a feedback signal.
    """

    def __init__(self, A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, dt_s: float,
                 input_name: str = models.DEFLECTION, output_name: str = models.FORCE,
                 description: str = "") -> None:
        self.A, self.B = np.atleast_2d(np.asarray(A, float)), np.atleast_2d(np.asarray(B, float))
        self.C, self.D = np.atleast_2d(np.asarray(C, float)), np.atleast_2d(np.asarray(D, float))
        n = self.A.shape[0]
        if self.A.shape != (n, n) or self.B.shape != (n, 1) or self.C.shape != (1, n) or self.D.shape != (1, 1):
            raise ExperimentError("DiscreteController: expected a SISO controller, A n×n, B n×1, C 1×n, D 1×1; got "
                                  f"{self.A.shape}, {self.B.shape}, {self.C.shape}, {self.D.shape}")
        if input_name not in FEEDBACK_SIGNALS:
            raise ExperimentError(f"DiscreteController.input_name must be one of {FEEDBACK_SIGNALS}, got {input_name!r}")
        self.dt_s = float(dt_s)
        self.input_name, self.output_name = input_name, output_name
        self.description = description
        # One matrix product per sample: [x_{k+1}; u_k] = M [x_k; y_k].
        self._M = np.block([[self.A, self.B], [self.C, self.D]])
        self._z = np.zeros(n + 1)
        self.x = np.zeros(n)

    @classmethod
    def from_continuous(cls, K: ct.StateSpace, dt_s: float, method: str = "tustin", **kw: Any) -> "DiscreteController":
        """Discretise a continuous SISO controller.

        Parameters
        ----------
        K : control.StateSpace
            Continuous-time controller (y -> u).
        dt_s : float
            Sample period [s].
        method : str
            Discretisation method of :func:`control.c2d`.
        **kw
            Further constructor arguments (``input_name``, ``output_name``, ``description``).

        Returns
        -------
        DiscreteController
            The discretised controller.

        Raises
        ------
        ExperimentError
            If ``K`` is not a continuous-time StateSpace.
        """
        if not isinstance(K, ct.StateSpace) or K.dt not in (0, None):
            raise ExperimentError("DiscreteController.from_continuous: K must be a continuous-time StateSpace")
        Kd = ct.c2d(K, dt_s, method=method)
        kw.setdefault("description", f"{K.name}, discretised by {method} at {dt_s} s")
        return cls(Kd.A, Kd.B, Kd.C, Kd.D, dt_s, **kw)

    @property
    def order(self) -> int:
        """Number of controller states."""
        return self.A.shape[0]

    def reset(self) -> None:
        """Zero the controller state (the start of a run)."""
        self.x = np.zeros(self.order)

    def update(self, y: float) -> float:
        """One sample: output u_k from the measurement y_k, then advance the state.

        Parameters
        ----------
        y : float
            The measurement y_k.

        Returns
        -------
        float
            The command u_k.
        """
        self._z[:-1] = self.x
        self._z[-1] = y
        out = self._M @ self._z
        self.x = out[:-1]
        return float(out[-1])

    def describe(self) -> dict[str, Any]:
        """The controller, JSON-ready.

        Returns
        -------
        dict
            Order, sample period, signal names, description and the matrices.
        """
        return {"order": self.order, "dt_s": self.dt_s, "input": self.input_name, "output": self.output_name,
                "description": self.description, "A": self.A, "B": self.B, "C": self.C, "D": self.D}
