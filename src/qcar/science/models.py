"""Quarter-car models: the §4.2 physical model and the thesis's Appendix A-C models.

All models are python-control ``StateSpace`` objects with named signals; the
names carry the SI unit.  Inputs are ordered ``[w; u]`` = [road displacement,
actuator force] and the two standard outputs ``[z; y]`` = [body acceleration,
suspension deflection], the order MATLAB's ``hinfsyn(P, 1, 1)`` expects.

Sign conventions (§4.2, eq. 4.30-4.37): x_s and x_u are the sprung (body) and
unsprung (suspension) mass positions, upwards positive; the actuator force F
pushes the body up and the unsprung mass down.

Examples
--------
>>> from qcar.science import models
>>> p = models.QuarterCarParams(m_s=20, m_u=10, k_s=100, k_t=100, c=20)
>>> G = models.physical_model(p)
>>> G.input_labels
['road_displacement_m', 'actuator_force_N']
>>> G.output_labels
['body_acceleration_m_s2', 'suspension_deflection_m']
>>> round(float(G.D[0, 1]), 6)    # F / m_s reaches the accelerometer directly
0.05
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Callable, Sequence

import control as ct
import numpy as np
from scipy.linalg import expm

from qcar.science import thesis

__all__ = [
    "ROAD", "FORCE", "ACCELERATION", "DEFLECTION", "BODY_DISPLACEMENT", "UNSPRUNG_DISPLACEMENT",
    "ACC_PLUS_DEFLECTION", "FILTERED_ACCELERATION", "STATES", "UNITS", "QuarterCarParams",
    "physical_model", "appendix_a", "appendix_b", "appendix_c_n4s4", "appendix_c_n4s4_filtered",
    "appendix_a_controller", "appendix_b_controller", "appendix_c_controller", "Design", "DESIGNS",
    "with_outputs", "body_displacement", "modes", "undamped_natural_frequencies", "BASE",
    "MASS_DISPLACEMENT", "single_dof", "zoh",
]

# Signal names, with their unit in the name.
ROAD = "road_displacement_m"
FORCE = "actuator_force_N"
ACCELERATION = "body_acceleration_m_s2"
DEFLECTION = "suspension_deflection_m"
BODY_DISPLACEMENT = "body_displacement_m"
UNSPRUNG_DISPLACEMENT = "unsprung_displacement_m"
# eq. 4.40: acceleration plus deflection, a mixed-unit weighted sum (weights 1).
ACC_PLUS_DEFLECTION = "acceleration_plus_deflection_mixed"
FILTERED_ACCELERATION = "filtered_body_acceleration"

STATES = ["x_s_m", "x_u_m", "v_s_m_s", "v_u_m_s"]

UNITS = {
    ROAD: "m",
    FORCE: "N",
    ACCELERATION: "m/s^2",
    DEFLECTION: "m",
    BODY_DISPLACEMENT: "m",
    UNSPRUNG_DISPLACEMENT: "m",
    ACC_PLUS_DEFLECTION: "m/s^2 + m (eq. 4.40, unit weights)",
    FILTERED_ACCELERATION: "as body acceleration, through the Appendix C filter",
}


@dataclass(frozen=True)
class QuarterCarParams:
    """Physical parameters of the two-mass rig (§4.2, Fig. 4.2).

    Parameters
    ----------
    m_s : float
        Sprung (body, upper) mass [kg].
    m_u : float
        Unsprung (suspension, middle) mass [kg].
    k_s : float
        Suspension stiffness, the three upper springs together [N/m].
    k_t : float
        "Tyre" stiffness, the three lower springs together [N/m].
    c : float
        Viscous damping between the masses standing in for rod friction [N s/m].

    Raises
    ------
    ValueError
        If a parameter is not a finite number, a mass is not positive, or a
        stiffness or the damping is negative (the message names the field).
    """

    m_s: float
    m_u: float
    k_s: float
    k_t: float
    c: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if not isinstance(v, (int, float, np.floating, np.integer)) or not np.isfinite(v):
                raise ValueError(f"QuarterCarParams.{f.name} must be a finite number, got {v!r}")
        for name in ("m_s", "m_u"):
            if getattr(self, name) <= 0:
                raise ValueError(f"QuarterCarParams.{name} is a mass and must be > 0 kg, got {getattr(self, name)!r}")
        for name, unit in (("k_s", "N/m"), ("k_t", "N/m"), ("c", "N s/m")):
            if getattr(self, name) < 0:
                raise ValueError(f"QuarterCarParams.{name} must be >= 0 {unit}, got {getattr(self, name)!r}")

    @classmethod
    def tuned(cls) -> "QuarterCarParams":
        """The tuned values of §4.3.2 (m_s=20, m_u=10, k_s=k_t=100, c=20).

        Read from the transcription (``tuned_parameters`` in ``data/thesis.yaml``),
        not typed here.

        Returns
        -------
        QuarterCarParams
            The tuned masses [kg], stiffnesses [N/m] and damping [N s/m].

        Examples
        --------
        >>> QuarterCarParams.tuned()
        QuarterCarParams(m_s=20, m_u=10, k_s=100, k_t=100, c=20)
        """
        t = "tuned_parameters."
        return cls(
            m_s=thesis.value(t + "m_s_kg"),
            m_u=thesis.value(t + "m_u_kg"),
            k_s=thesis.value(t + "k_s_N_m"),
            k_t=thesis.value(t + "k_t_N_m"),
            c=thesis.value(t + "c_N_s_m"),
        )

    def replace(self, **changes: float) -> "QuarterCarParams":
        """A copy with some parameters changed.

        Parameters
        ----------
        **changes : float
            New values by field name (``m_s``, ``m_u`` [kg], ``k_s``, ``k_t`` [N/m],
            ``c`` [N s/m]).

        Returns
        -------
        QuarterCarParams
            The copy, validated as a new instance.

        Raises
        ------
        TypeError
            If a name is not a field.
        ValueError
            If a new value is invalid (see the class).

        Examples
        --------
        >>> QuarterCarParams.tuned().replace(c=0.0).c
        0.0
        """
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return QuarterCarParams(**values)


def _state_matrices(p: QuarterCarParams, dissipation: bool) -> tuple[np.ndarray, np.ndarray]:
    """A and the full input matrix [B_road, B_force] of eq. 4.24/4.28."""
    c = p.c if dissipation else 0.0
    A = np.array(
        [
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [-p.k_s / p.m_s, p.k_s / p.m_s, -c / p.m_s, c / p.m_s],
            [p.k_s / p.m_u, -(p.k_s + p.k_t) / p.m_u, c / p.m_u, -c / p.m_u],
        ]
    )
    B = np.array(
        [
            [0.0, 0.0],
            [0.0, 0.0],
            [0.0, 1.0 / p.m_s],
            [p.k_t / p.m_u, -1.0 / p.m_u],
        ]
    )
    return A, B


def physical_model(
    p: QuarterCarParams,
    *,
    active: bool = True,
    dissipation: bool = True,
    outputs: Sequence[str] = (ACCELERATION, DEFLECTION),
    name: str | None = None,
) -> ct.StateSpace:
    """State-space model of §4.2 from physical parameters.

    Parameters
    ----------
    p : QuarterCarParams
        Masses, stiffnesses and damping.
    active : bool
        Include the actuator force input (eq. 4.24/4.28); otherwise the road is
        the only input (eq. 4.12/4.17).
    dissipation : bool
        Include the viscous term c (eq. 4.17/4.24) or not (eq. 4.12/4.28).
    outputs : sequence of str
        Any of ``ACCELERATION`` (eq. 4.38), ``DEFLECTION`` (eq. 4.39),
        ``ACC_PLUS_DEFLECTION`` (eq. 4.40), ``BODY_DISPLACEMENT``,
        ``UNSPRUNG_DISPLACEMENT``.
    name : str, optional
        System name.

    Returns
    -------
    control.StateSpace
        States ``[x_s, x_u, v_s, v_u]``; inputs ``[ROAD]`` or ``[ROAD, FORCE]``.

    Raises
    ------
    ValueError
        If an output name is not one of those above.

    Notes
    -----
    The acceleration row is Newton's law: z = row 3 of A times x plus
    ``F / m_s``.  The thesis prints this feed-through as ``[0 1]`` (eq. 4.25,
    4.37, 4.38), which equals ``1/m_s`` only for m_s = 1 kg, and its appendix
    models set D = 0.  This builder keeps the physics; the difference is a
    ledger finding, not a choice made here.
    """
    A, B_full = _state_matrices(p, dissipation)
    B = B_full if active else B_full[:, :1]
    rows: list[np.ndarray] = []
    drows: list[np.ndarray] = []
    d_acc = np.array([0.0, 1.0 / p.m_s])[: B.shape[1]]
    for out in outputs:
        if out == ACCELERATION:
            rows.append(A[2].copy())
            drows.append(d_acc)
        elif out == DEFLECTION:
            rows.append(np.array([1.0, -1.0, 0.0, 0.0]))
            drows.append(np.zeros(B.shape[1]))
        elif out == ACC_PLUS_DEFLECTION:
            rows.append(A[2] + np.array([1.0, -1.0, 0.0, 0.0]))
            drows.append(d_acc)
        elif out == BODY_DISPLACEMENT:
            rows.append(np.array([1.0, 0.0, 0.0, 0.0]))
            drows.append(np.zeros(B.shape[1]))
        elif out == UNSPRUNG_DISPLACEMENT:
            rows.append(np.array([0.0, 1.0, 0.0, 0.0]))
            drows.append(np.zeros(B.shape[1]))
        else:
            known = [ACCELERATION, DEFLECTION, ACC_PLUS_DEFLECTION, BODY_DISPLACEMENT, UNSPRUNG_DISPLACEMENT]
            raise ValueError(f"outputs: unknown output {out!r}; expected one of {known}")
    inputs = [ROAD, FORCE] if active else [ROAD]
    return ct.ss(
        A, B, np.array(rows), np.array(drows),
        inputs=inputs, outputs=list(outputs), states=list(STATES), name=name,
    )


# --------------------------------------------------------------------------
# The thesis's printed models (Appendix A-C)


def _ss(prefix: str, *, inputs: list[str], outputs: list[str], name: str,
        states: list[str] | None = None) -> ct.StateSpace:
    A = thesis.matrix(prefix + ".A")
    B = thesis.matrix(prefix + ".B")
    C = thesis.matrix(prefix + ".C")
    D = thesis.matrix(prefix + ".D")
    kwargs = {"states": states} if states is not None else {}
    return ct.ss(A, B, C, D, inputs=inputs, outputs=outputs, name=name, **kwargs)


def appendix_a() -> ct.StateSpace:
    """The mathematical model of Appendix A, ``[x_r; F] -> [z; y]``, as printed.

    Returns
    -------
    control.StateSpace
        Continuous, ``B = [Bw, Bu]``, ``C = [C1; C2]``: 4 states, inputs ``[ROAD, FORCE]``, outputs ``[ACCELERATION, DEFLECTION]``. States are the physical ``STATES``.

    Raises
    ------
    ThesisKeyError
        If the transcription lacks one of its matrices.
    """
    pre = "appendix_a.plant."
    B = np.hstack([thesis.matrix(pre + "Bw"), thesis.matrix(pre + "Bu")])
    C = np.vstack([thesis.matrix(pre + "C1"), thesis.matrix(pre + "C2")])
    return ct.ss(
        thesis.matrix(pre + "A"), B, C, thesis.matrix(pre + "D"),
        inputs=[ROAD, FORCE], outputs=[ACCELERATION, DEFLECTION], states=list(STATES),
        name="appendix_a_mathematical",
    )


def appendix_b() -> ct.StateSpace:
    """The tuned mathematical model of Appendix B, ``[x_r; F] -> [z; y]``, as printed.

    Returns
    -------
    control.StateSpace
        Continuous: 4 states, inputs ``[ROAD, FORCE]``, outputs ``[ACCELERATION, DEFLECTION]``. States are the physical ``STATES`` (Appendix B has the structure of eq. 4.24).

    Raises
    ------
    ThesisKeyError
        If the transcription lacks one of its matrices.
    """
    # Physical states: Appendix B has the structure of eq. 4.24.
    return _ss("appendix_b.plant", inputs=[ROAD, FORCE], outputs=[ACCELERATION, DEFLECTION],
               name="appendix_b_tuned", states=list(STATES))


def appendix_c_n4s4() -> ct.StateSpace:
    """The 4th-order N4SID model of Appendix C (black-box states, DAQ units).

    Returns
    -------
    control.StateSpace
        Continuous: 4 states, inputs ``[ROAD, FORCE]``, outputs ``[ACCELERATION, DEFLECTION]``. The signal names are those of the physical models; the values are in the units of the
        thesis's data acquisition, not SI.

    Raises
    ------
    ThesisKeyError
        If the transcription lacks one of its matrices.
    """
    return _ss("appendix_c.n4s4", inputs=[ROAD, FORCE], outputs=[ACCELERATION, DEFLECTION],
               name="appendix_c_n4s4")


def appendix_c_n4s4_filtered() -> ct.StateSpace:
    """Appendix C's N4S4 model with the band-pass weight on the performance output.

    Returns
    -------
    control.StateSpace
        Continuous (the identified model and the weight): 6 states, inputs ``[ROAD, FORCE]``, outputs ``[FILTERED_ACCELERATION, DEFLECTION]``.

    Raises
    ------
    ThesisKeyError
        If the transcription lacks one of its matrices.
    """
    return _ss("appendix_c.n4s4_filtered", inputs=[ROAD, FORCE],
               outputs=[FILTERED_ACCELERATION, DEFLECTION], name="appendix_c_n4s4_filtered")


def _controller(prefix: str, name: str) -> ct.StateSpace:
    return _ss(prefix, inputs=[DEFLECTION], outputs=[FORCE], name=name)


def appendix_a_controller() -> ct.StateSpace:
    """The 4th-order H∞ controller of Appendix A, ``y -> u`` (u = K y).

    Returns
    -------
    control.StateSpace
        Continuous: 4 states, inputs ``[DEFLECTION]``, outputs ``[FORCE]``.

    Raises
    ------
    ThesisKeyError
        If the transcription lacks one of its matrices.
    """
    return _controller("appendix_a.controller", "K_appendix_a")


def appendix_b_controller() -> ct.StateSpace:
    """The 4th-order H∞ controller of Appendix B, ``y -> u`` (u = K y).

    Returns
    -------
    control.StateSpace
        Continuous: 4 states, inputs ``[DEFLECTION]``, outputs ``[FORCE]``.

    Raises
    ------
    ThesisKeyError
        If the transcription lacks one of its matrices.
    """
    return _controller("appendix_b.controller", "K_appendix_b")


def appendix_c_controller() -> ct.StateSpace:
    """The 6th-order H∞ controller of Appendix C, designed on the filtered plant.

    Returns
    -------
    control.StateSpace
        Continuous, ``u = K y``: 6 states, inputs ``[DEFLECTION]``, outputs ``[FORCE]``.

    Raises
    ------
    ThesisKeyError
        If the transcription lacks one of its matrices.
    """
    return _controller("appendix_c.controller", "K_appendix_c")


@dataclass(frozen=True)
class Design:
    """A thesis model with its published controller.

    ``plant`` is the model the controller was designed on (for N4S4 the filtered
    plant); ``evaluation_plant`` is the model whose road-to-acceleration norm the
    thesis quotes in §5.2 (for N4S4 the unfiltered model, see the norms stage).

    Parameters
    ----------
    key : str
        Short name, the key in :data:`DESIGNS` (``"mathematical"``, ``"tuned"``,
        ``"n4s4"``).
    label : str
        Human-readable name for figures and tables.
    plant : callable
        No-argument builder of the design plant (e.g. :func:`appendix_a`).
    controller : callable
        No-argument builder of the printed controller.
    evaluation_plant : callable
        No-argument builder of the model the thesis evaluates the loop on.
    source : str
        Where the thesis prints them (appendix and section).
    """

    key: str
    label: str
    plant: Callable[[], ct.StateSpace]
    controller: Callable[[], ct.StateSpace]
    evaluation_plant: Callable[[], ct.StateSpace]
    source: str


DESIGNS: dict[str, Design] = {
    "mathematical": Design("mathematical", "Mathematical model (Appendix A)",
                           appendix_a, appendix_a_controller, appendix_a, "Appendix A, §5.2.1"),
    "tuned": Design("tuned", "Tuned mathematical model (Appendix B)",
                    appendix_b, appendix_b_controller, appendix_b, "Appendix B, §5.2.2"),
    "n4s4": Design("n4s4", "N4S4 model with 4-8 Hz filter (Appendix C)",
                   appendix_c_n4s4_filtered, appendix_c_controller, appendix_c_n4s4,
                   "Appendix C, §5.2.3"),
}


def with_outputs(sys: ct.StateSpace, C: np.ndarray, D: np.ndarray, outputs: Sequence[str]) -> ct.StateSpace:
    """The same dynamics and inputs with other output rows (e.g. x_s of Appendix B).

    For models with the physical states of eq. 4.24, ``C = [[1, 0, 0, 0]]``
    reads the body displacement.

    Parameters
    ----------
    sys : control.StateSpace
        The model whose A, B, inputs, states and name are kept.
    C : numpy.ndarray
        New output matrix, ``len(outputs)`` × nstates (a 1-D row is one output).
    D : numpy.ndarray
        New feedthrough, ``len(outputs)`` × ninputs.
    outputs : sequence of str
        Names of the new outputs.

    Returns
    -------
    control.StateSpace
        ``(A, B, C, D)`` with the new output names.

    Raises
    ------
    ValueError
        If ``C`` or ``D`` has the wrong shape.
    """
    C = np.atleast_2d(np.asarray(C, dtype=float))
    D = np.atleast_2d(np.asarray(D, dtype=float))
    if C.shape != (len(outputs), sys.nstates) or D.shape != (len(outputs), sys.ninputs):
        raise ValueError(f"C must be {len(outputs)}x{sys.nstates} and D {len(outputs)}x{sys.ninputs}; "
                         f"got {C.shape} and {D.shape}")
    return ct.ss(sys.A, sys.B, C, D, inputs=list(sys.input_labels), outputs=list(outputs),
                 states=list(sys.state_labels), name=sys.name)


def body_displacement(sys: ct.StateSpace) -> ct.StateSpace:
    """x_s of a model with the physical states [x_s, x_u, v_s, v_u] (eq. 4.24).

    Parameters
    ----------
    sys : control.StateSpace
        A model with the physical states (e.g. :func:`physical_model`,
        :func:`appendix_b`); the black-box N4S4 states would give a meaningless
        output.

    Returns
    -------
    control.StateSpace
        Same dynamics and inputs, one output ``BODY_DISPLACEMENT`` [m].

    Raises
    ------
    ValueError
        If the model does not have four states.
    """
    return with_outputs(sys, [[1.0, 0.0, 0.0, 0.0]], np.zeros((1, sys.ninputs)), [BODY_DISPLACEMENT])


# --------------------------------------------------------------------------
# Modal quantities


def modes(sys: ct.StateSpace) -> list[dict[str, float]]:
    """Natural frequency [rad/s] and damping ratio of each pole (one per conjugate pair).

    Sorted by natural frequency.  Real poles are reported with damping ratio 1
    (or -1 if unstable).

    Parameters
    ----------
    sys : control.StateSpace
        A continuous model (the eigenvalues of its A are taken as s-plane poles).

    Returns
    -------
    list of dict
        One dict per mode: ``"wn_rad_s"`` |λ| [rad/s], ``"zeta"`` -Re λ / |λ|
        [-], ``"pole_real"`` and ``"pole_imag"`` (the pole with Im λ ≥ 0)
        [rad/s].

    Examples
    --------
    >>> G = physical_model(QuarterCarParams.tuned())
    >>> [round(m["wn_rad_s"], 3) for m in modes(G)]
    [1.498, 4.722]
    """
    poles = np.linalg.eigvals(np.asarray(sys.A, dtype=float))
    out = []
    for lam in poles:
        if lam.imag < 0:
            continue
        wn = float(abs(lam))
        zeta = float(-lam.real / wn) if wn > 0 else 1.0
        out.append({"wn_rad_s": wn, "zeta": zeta, "pole_real": float(lam.real), "pole_imag": float(lam.imag)})
    return sorted(out, key=lambda m: m["wn_rad_s"])


def undamped_natural_frequencies(p: QuarterCarParams) -> tuple[float, float]:
    """The two undamped natural frequencies [rad/s] from the eigenvalues of eq. 4.12.

    The undamped model's A has eigenvalues ±j ω_n1, ±j ω_n2 with ω² the roots of
    ω⁴ - (k_s/m_s + (k_s+k_t)/m_u) ω² + k_s k_t / (m_s m_u) = 0.

    Parameters
    ----------
    p : QuarterCarParams
        Masses [kg] and stiffnesses [N/m]; the damping is not used.

    Returns
    -------
    (float, float)
        ω_n1 ≤ ω_n2 [rad/s].
    """
    A, _ = _state_matrices(p, dissipation=False)
    w = np.sort(np.abs(np.linalg.eigvals(A).imag))[::2]
    return float(w[0]), float(w[1])


# --------------------------------------------------------------------------
# Chapter 2: the single-degree-of-freedom oscillator

BASE = "base_displacement_m"
MASS_DISPLACEMENT = "mass_displacement_m"


def single_dof(m: float, k: float, c: float) -> ct.StateSpace:
    """The oscillator of §2.1.3-2.1.5: ``m x'' + c (x' - y') + k (x - y) = f``.

    Inputs ``[BASE, FORCE]`` (base displacement y, force f on the mass),
    output ``MASS_DISPLACEMENT`` x.  The base velocity is kept out of the
    input by the state ``w = x' - (c/m) y``, so ``x/y = (c s + k)/(m s² + c s + k)``
    (the transmissibility of eq. 2.30) and ``x/f = 1/(m s² + c s + k)`` (eq. 2.21).

    Parameters
    ----------
    m : float
        Mass [kg].
    k : float
        Stiffness [N/m].
    c : float
        Viscous damping [N s/m].

    Returns
    -------
    control.StateSpace
        States ``["x_m", "w_m_s"]``, inputs ``[BASE, FORCE]``, output
        ``[MASS_DISPLACEMENT]``.

    Examples
    --------
    >>> G = single_dof(m=2.0, k=8.0, c=1.0)
    >>> round(abs(complex(G(2j)[0, 1])), 6)        # at ω_n = 2 rad/s: 1/(c ω_n)
    0.5
    """
    A = np.array([[0.0, 1.0], [-k / m, -c / m]])
    B = np.array([[c / m, 0.0], [k / m - (c / m) ** 2, 1.0 / m]])
    return ct.ss(A, B, np.array([[1.0, 0.0]]), np.zeros((1, 2)),
                 inputs=[BASE, FORCE], outputs=[MASS_DISPLACEMENT], states=["x_m", "w_m_s"],
                 name="single_dof")


def zoh(sys: ct.StateSpace, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation (Ad, Bd) of a continuous model, by one matrix exponential.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous model (only A and B are used).
    dt_s : float
        Sample time [s].

    Returns
    -------
    Ad : numpy.ndarray
        ``expm(A dt_s)``.
    Bd : numpy.ndarray
        ``∫₀^dt_s expm(A τ) dτ B``.

    Examples
    --------
    >>> import numpy as np, control as ct
    >>> Ad, Bd = zoh(ct.ss([[-2.0]], [[1.0]], [[1.0]], [[0.0]]), 0.1)
    >>> bool(np.isclose(Ad[0, 0], np.exp(-0.2)) and np.isclose(Bd[0, 0], (1 - np.exp(-0.2)) / 2))
    True
    """
    A, B = np.asarray(sys.A), np.asarray(sys.B)
    n, m = B.shape
    E = expm(np.block([[A, B], [np.zeros((m, n + m))]]) * dt_s)
    return E[:n, :n], E[:n, n:]
