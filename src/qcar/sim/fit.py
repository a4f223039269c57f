"""Grey-box least-squares fit of the physical parameters to the sine test (Table 4.1).

The thesis tuned (m_s, m_u, k_s, k_t, c) by hand (§4.3.2).  Here they are
fitted by least squares on log ratios, with the model's ratio computed the
way the thesis defines the measurement: ||x_s|| / ||x_r|| over a 9 s run
from rest (transient included), on the exact discretisation of the §4.2
model.

A transmissibility x_s/x_r is unchanged when every mass, stiffness and damping
is multiplied by the same factor, so at most four combinations are
identifiable; the caller fixes at least m_s (``free`` names what is fitted).

Examples
--------
>>> import numpy as np
>>> from qcar.sim import fit
>>> from qcar.science import models
>>> p = models.QuarterCarParams(m_s=20, m_u=10, k_s=2000, k_t=6000, c=60)
>>> w = np.array([5.0, 10.0, 15.0, 20.0, 30.0, 45.0, 60.0, 80.0])
>>> r = fit.sine_test_ratios(p, w, duration_s=9.0, sample_rate_Hz=1000.0)
>>> res = fit.fit_sine_test(w, r, start=p.replace(k_s=1500, k_t=8000, c=30), duration_s=9.0,
...                         sample_rate_Hz=1000.0, free=("k_s", "k_t", "c"), grid=(0.5, 2.0))
>>> bool(np.allclose([res.params.k_s, res.params.k_t, res.params.c], [2000, 6000, 60], rtol=1e-6))
True
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np
from scipy.optimize import least_squares

from qcar.sim import backends, catalog, experiment, parallel, signals

from qcar.science import models

__all__ = ["FREE", "BOUND_FACTORS", "sine_test_ratios", "transmissibility", "FitResult", "fit_sine_test",
           "fit_sine_test_grid", "identifiability"]

FREE = ("m_u", "k_s", "k_t", "c")
BOUND_FACTORS = (1e-4, 1e6)   # search box for each free parameter, relative to the start


def sine_test_ratios(p: models.QuarterCarParams, frequencies_rad_s: np.ndarray, *, duration_s: float,
                     sample_rate_Hz: float) -> np.ndarray:
    """The model's ||x_s|| / ||x_r|| for a sine run from rest at each frequency (noise-free).

    Each run is a unit-amplitude road sine on the exact discretisation of the
    linear model (:class:`~qcar.sim.backends.LinearBackend`, no force limit).

    Parameters
    ----------
    p : QuarterCarParams
        Model parameters: masses [kg], stiffnesses [N/m], damping [N s/m].
    frequencies_rad_s : numpy.ndarray
        Sine frequencies [rad/s].
    duration_s : float
        Length of each run [s].
    sample_rate_Hz : float
        Sample rate [Hz].

    Returns
    -------
    numpy.ndarray
        Ratio of 2-norms ||x_s|| / ||x_r|| (dimensionless), one per frequency.
    """
    exps = _sine_experiments(float(duration_s), float(sample_rate_Hz),
                             tuple(float(w) for w in np.asarray(frequencies_rad_s, dtype=float)))
    lin = backends.LinearBackend.from_params(p, force_limit_N=np.inf)
    runs = lin.run_batch(exps)
    return np.array([catalog.ratio_2norm(r[models.BODY_DISPLACEMENT], r[models.ROAD]) for r in runs])


@functools.lru_cache(maxsize=8)
def _sine_experiments(duration_s: float, sample_rate_Hz: float,
                      frequencies_rad_s: tuple[float, ...]) -> tuple[experiment.Experiment, ...]:
    # A fit evaluates the same unit sine runs hundreds of times with other parameters; the roads are read-only
    # so that no caller can alter the cached runs.
    t = signals.time_vector(duration_s, sample_rate_Hz)
    exps = []
    for w in frequencies_rad_s:
        e = experiment.Experiment(f"w{w:g}", sample_rate_Hz, road_m=signals.sine(t, 1.0, w),
                                  record=(models.ROAD, models.BODY_DISPLACEMENT))
        for a in (e.road_m, e.force_N):
            a.setflags(write=False)
        exps.append(e)
    return tuple(exps)


def transmissibility(p: models.QuarterCarParams, frequencies_rad_s: np.ndarray) -> np.ndarray:
    """Steady-state |x_s / x_r|(jω) of the passive §4.2 model (eq. 4.17), in closed form.

    Parameters
    ----------
    p : QuarterCarParams
        Model parameters: masses [kg], stiffnesses [N/m], damping [N s/m].
    frequencies_rad_s : numpy.ndarray
        Frequencies ω [rad/s].

    Returns
    -------
    numpy.ndarray
        The gain |x_s / x_r| (dimensionless) at each frequency.
    """
    s = 1j * np.asarray(frequencies_rad_s, dtype=float)
    num = p.k_t * (p.c * s + p.k_s)
    den = (p.m_s * s**2 + p.c * s + p.k_s) * (p.m_u * s**2 + p.c * s + p.k_s + p.k_t) - (p.c * s + p.k_s) ** 2
    return np.abs(num / den)


@dataclass
class FitResult:
    """Fitted parameters, their uncertainty and what the data could identify.

    Attributes
    ----------
    params : QuarterCarParams
        The fitted parameters (the fixed ones as in the start).
    free : tuple of str
        Names of the fitted parameters.
    rel_std : dict of str to float
        1-σ relative standard deviation of each free parameter (the σ of its
        logarithm; dimensionless).
    correlation : numpy.ndarray
        Correlation matrix of the log-parameters, in the order of ``free``.
    singular_values : numpy.ndarray
        Singular values of the Jacobian of the log-residuals with respect to
        the log-parameters.
    rms_log_residual : float
        RMS log-residual of the sine-test objective (transient included).
    rms_log_residual_steady_state : float
        RMS log-residual of the steady-state transmissibility at the optimum.
    predicted : numpy.ndarray
        Sine-test ratios of the fitted model (dimensionless), one per frequency.
    n_starts : int
        Number of starts (:func:`fit_sine_test`: starts that ended finite;
        :func:`fit_sine_test_grid`: grid points).
    distinct_optima : int
        Local optima found: of the steady-state objective from the start grid
        (:func:`fit_sine_test`), or grid points below all their grid neighbours
        (:func:`fit_sine_test_grid`).
    """

    params: models.QuarterCarParams
    free: tuple[str, ...]
    rel_std: dict[str, float]        # 1-σ relative standard deviation of each free parameter
    correlation: np.ndarray          # of the log-parameters
    singular_values: np.ndarray      # of the Jacobian of log-residuals w.r.t. log-parameters
    rms_log_residual: float          # of the sine-test objective (transient included)
    rms_log_residual_steady_state: float
    predicted: np.ndarray            # sine-test ratios of the fitted model
    n_starts: int
    distinct_optima: int             # local optima (of the steady-state objective) found from the start grid

    def describe(self) -> dict[str, Any]:
        """The result for a JSON record (without ``predicted``).

        Returns
        -------
        dict of str to Any
            ``params`` (as a dictionary), ``free``, ``rel_std``, ``correlation``,
            ``jacobian_singular_values``, both RMS log-residuals, ``n_starts``
            and ``distinct_optima``.
        """
        return {
            "params": vars(self.params), "free": list(self.free), "rel_std": self.rel_std,
            "correlation": self.correlation, "jacobian_singular_values": self.singular_values,
            "rms_log_residual": self.rms_log_residual,
            "rms_log_residual_steady_state": self.rms_log_residual_steady_state,
            "n_starts": self.n_starts, "distinct_optima": self.distinct_optima,
        }


def fit_sine_test(frequencies_rad_s: Sequence[float], ratio: Sequence[float], *, start: models.QuarterCarParams,
                  duration_s: float, sample_rate_Hz: float, free: Sequence[str] = FREE,
                  grid: Sequence[float] = (0.1, 1.0, 10.0, 100.0, 1000.0)) -> FitResult:
    """Least squares on log(ratio) over log-parameters.

    Two steps: (1) the steady-state transmissibility, cheap in closed form,
    from every start in ``start × grid^len(free)`` (the problem is not convex),
    then (2) the best optimum polished on the sine-test objective itself (the
    ratio of 2-norms over a run from rest).  Uncertainties come from the
    Jacobian at the optimum, σ² (JᵀJ)⁻¹ with σ² = RSS / (n - p).

    Parameters
    ----------
    frequencies_rad_s : sequence of float
        Sine test frequencies [rad/s].
    ratio : sequence of float
        Measured ||x_s|| / ||x_r|| at each frequency (dimensionless, > 0).
    start : QuarterCarParams
        Start point; the parameters not in ``free`` keep its values.
    duration_s : float
        Length of each sine run [s].
    sample_rate_Hz : float
        Sample rate of the runs [Hz].
    free : sequence of str
        Parameters to fit, from ``m_s``, ``m_u``, ``k_s``, ``k_t``, ``c``.
    grid : sequence of float
        Factors on the start value of each free parameter; every combination
        is a start of step (1).

    Returns
    -------
    FitResult
        The polished optimum and its uncertainties.

    Raises
    ------
    ValueError
        If ``free`` names an unknown parameter, or a free parameter's start value is not > 0.
    """
    w = np.asarray(frequencies_rad_s, dtype=float)
    y = np.log(np.asarray(ratio, dtype=float))
    free = tuple(free)
    for name in free:
        if name not in ("m_s", "m_u", "k_s", "k_t", "c"):
            raise ValueError(f"free: unknown parameter {name!r}")
    base = np.array([getattr(start, n) for n in free], dtype=float)
    if np.any(base <= 0):
        raise ValueError("fit_sine_test: start values of the free parameters must be > 0 (fitted in log space)")

    def params(theta: np.ndarray) -> models.QuarterCarParams:
        return start.replace(**{n: float(v) for n, v in zip(free, np.exp(theta))})

    def resid_ss(theta: np.ndarray) -> np.ndarray:
        return np.log(transmissibility(params(theta), w)) - y

    # Bounds keep the starts of the grid from wandering into overflow.
    lo, hi = np.log(base) + np.log(BOUND_FACTORS[0]), np.log(base) + np.log(BOUND_FACTORS[1])

    def resid(theta: np.ndarray) -> np.ndarray:
        return np.log(sine_test_ratios(params(theta), w, duration_s=duration_s, sample_rate_Hz=sample_rate_Hz)) - y

    optima = []
    for factors in itertools.product(grid, repeat=len(free)):
        x0 = np.clip(np.log(base * np.array(factors)), lo + 1e-9, hi - 1e-9)
        sol = least_squares(resid_ss, x0, bounds=(lo, hi), method="trf", xtol=1e-12, ftol=1e-12)
        if np.isfinite(sol.cost):
            optima.append((float(sol.cost), sol.x))
    optima.sort(key=lambda c: c[0])
    distinct = []
    for cost, x in optima:
        if all(np.max(np.abs(x - d)) > 0.05 for _, d in distinct):  # 5 % apart in some parameter
            distinct.append((cost, x))
    best = least_squares(resid, optima[0][1], bounds=(lo, hi), method="trf", diff_step=1e-6, xtol=1e-10, ftol=1e-10, max_nfev=100)
    return _result(best, y, free, params, resid_ss, n_starts=len(optima), distinct_optima=len(distinct))


def _result(best: Any, y: np.ndarray, free: tuple[str, ...], params: Any, resid_ss: Any, *,
            n_starts: int, distinct_optima: int) -> FitResult:
    """A :class:`FitResult` from the polished optimum, with σ² (JᵀJ)⁻¹ uncertainties (σ² = RSS / (n - p))."""
    J = best.jac
    dof = max(1, y.size - len(free))
    s2 = 2.0 * best.cost / dof
    sv = np.linalg.svd(J, compute_uv=False)
    cov = s2 * np.linalg.pinv(J.T @ J)
    sd = np.sqrt(np.diag(cov))
    corr = cov / np.outer(sd, sd)
    return FitResult(
        params=params(best.x), free=free,
        rel_std={n: float(v) for n, v in zip(free, sd)},   # σ of log θ ≈ relative σ of θ
        correlation=corr, singular_values=sv, rms_log_residual=float(np.sqrt(np.mean(best.fun ** 2))),
        rms_log_residual_steady_state=float(np.sqrt(np.mean(resid_ss(best.x) ** 2))),
        predicted=np.exp(best.fun + y), n_starts=n_starts, distinct_optima=distinct_optima,
    )


def fit_sine_test_grid(frequencies_rad_s: Sequence[float], ratio: Sequence[float], *, start: models.QuarterCarParams,
                       free: Sequence[str], values: Sequence[Sequence[float]], duration_s: float,
                       sample_rate_Hz: float) -> FitResult:
    """Least squares on log(ratio) from the best point of a grid of the sine-test objective itself.

    For a model whose steady-state transmissibility is no guide to the sine
    test, :func:`fit_sine_test`'s closed-form multistart is not either: the
    undamped model (c = 0) has infinite peaks, so each start settles on its own
    spike.  Here the objective the thesis's measurement defines (ratio of
    2-norms over a run from rest) is evaluated on the Cartesian grid ``values``
    (one sequence of trial values per name in ``free``), and the best grid
    point is polished by least squares on the same objective.

    ``n_starts`` of the result is the grid size, ``distinct_optima`` the number
    of grid points lower than all their grid neighbours.

    Without damping, x_s/x_r depends on (k_s, k_t) only through k_s k_t and
    m_s (k_s + k_t) + m_u k_s, so two stiffness pairs give the same curve: here
    (2000, 6000) and (4000, 3000) N/m, both on the grid.

    Parameters
    ----------
    frequencies_rad_s : sequence of float
        Sine test frequencies [rad/s].
    ratio : sequence of float
        Measured ||x_s|| / ||x_r|| at each frequency (dimensionless, > 0).
    start : QuarterCarParams
        The parameters not in ``free`` keep its values.
    free : sequence of str
        Parameters to fit, from ``m_s``, ``m_u``, ``k_s``, ``k_t``, ``c``.
    values : sequence of sequence of float
        Trial values of each free parameter, in its SI unit (kg, N/m, N s/m), all > 0.
    duration_s : float
        Length of each sine run [s].
    sample_rate_Hz : float
        Sample rate of the runs [Hz].

    Returns
    -------
    FitResult
        The polished optimum and its uncertainties.

    Raises
    ------
    ValueError
        If ``values`` does not have one sequence per free parameter, ``free``
        names an unknown parameter, or a sequence of values is empty or not all > 0.

    Examples
    --------
    >>> import numpy as np
    >>> from qcar.sim import fit
    >>> from qcar.science import models
    >>> p = models.QuarterCarParams(m_s=20, m_u=10, k_s=2000, k_t=6000, c=0.0)
    >>> w = np.array([5.0, 8.0, 12.0, 20.0, 30.0, 45.0])
    >>> r = fit.sine_test_ratios(p, w, duration_s=2.0, sample_rate_Hz=200.0)
    >>> res = fit.fit_sine_test_grid(w, r, start=p, free=("k_s", "k_t"), duration_s=2.0, sample_rate_Hz=200.0,
    ...                              values=(np.geomspace(1e3, 4e3, 5), np.geomspace(3e3, 1.2e4, 5)))
    >>> bool(res.rms_log_residual < 1e-9), (round(res.params.k_s), round(res.params.k_t)) in {(2000, 6000), (4000, 3000)}
    (True, True)
    """
    w = np.asarray(frequencies_rad_s, dtype=float)
    y = np.log(np.asarray(ratio, dtype=float))
    free = tuple(free)
    if len(values) != len(free):
        raise ValueError(f"values: one sequence of trial values per free parameter {free}, got {len(values)}")
    for name, vals in zip(free, values):
        if name not in ("m_s", "m_u", "k_s", "k_t", "c"):
            raise ValueError(f"free: unknown parameter {name!r}")
        if len(vals) < 1 or np.any(np.asarray(vals, dtype=float) <= 0):
            raise ValueError(f"values for {name!r} must be a non-empty sequence of numbers > 0 (fitted in log space)")
    axes = [np.log(np.asarray(v, dtype=float)) for v in values]

    def params(theta: np.ndarray) -> models.QuarterCarParams:
        return start.replace(**{n: float(v) for n, v in zip(free, np.exp(theta))})

    def resid(theta: np.ndarray) -> np.ndarray:
        return np.log(sine_test_ratios(params(theta), w, duration_s=duration_s, sample_rate_Hz=sample_rate_Hz)) - y

    def resid_ss(theta: np.ndarray) -> np.ndarray:
        return np.log(transmissibility(params(theta), w)) - y

    shape = tuple(a.size for a in axes)
    cost = np.empty(shape)
    grid = list(itertools.product(*(range(n) for n in shape)))
    # the grid points are independent runs: shared among the cores, collected in grid order
    rs = parallel.ordered_map(lambda idx: resid(np.array([a[i] for a, i in zip(axes, idx)])), grid)
    for idx, r in zip(grid, rs):
        cost[idx] = float(np.sum(r ** 2)) if np.all(np.isfinite(r)) else np.inf
    local = np.ones(shape, dtype=bool)
    for ax in range(len(shape)):
        for step in (1, -1):
            nb = np.roll(cost, step, axis=ax)
            edge = [slice(None)] * len(shape)
            edge[ax] = 0 if step == 1 else -1
            nb[tuple(edge)] = np.inf        # no wrap-around neighbour
            local &= cost < nb
    best_idx = np.unravel_index(int(np.argmin(cost)), shape)
    x0 = np.array([a[i] for a, i in zip(axes, best_idx)])
    lo = np.array([a.min() for a in axes]) + np.log(BOUND_FACTORS[0])
    hi = np.array([a.max() for a in axes]) + np.log(BOUND_FACTORS[1])
    best = least_squares(resid, x0, bounds=(lo, hi), method="trf", diff_step=1e-6, xtol=1e-10, ftol=1e-10, max_nfev=100)
    return _result(best, y, free, params, resid_ss, n_starts=int(cost.size), distinct_optima=int(np.sum(local)))


def identifiability(p: models.QuarterCarParams, frequencies_rad_s: np.ndarray, step: float = 1e-6) -> dict[str, Any]:
    """What a transmissibility curve can tell about (m_s, m_u, k_s, k_t, c) near ``p``.

    Singular values and right singular vectors of the Jacobian of log|x_s/x_r|
    with respect to the log-parameters (central differences).  A zero singular
    value is an unidentifiable direction: the common scaling of all five
    parameters is one, exactly; small ones are combinations the data barely
    constrain.

    Parameters
    ----------
    p : QuarterCarParams
        Point of linearization: masses [kg], stiffnesses [N/m], damping [N s/m] (all > 0).
    frequencies_rad_s : numpy.ndarray
        Frequencies of the transmissibility curve [rad/s].
    step : float
        Central-difference step in each log-parameter (dimensionless).

    Returns
    -------
    dict of str to Any
        ``parameters`` (the five names, in column order), ``singular_values``,
        ``directions`` (right singular vectors, one per row) and
        ``relative_singular_values`` (divided by the largest).
    """
    names = ("m_s", "m_u", "k_s", "k_t", "c")
    base = np.log([getattr(p, n) for n in names])
    w = np.asarray(frequencies_rad_s, dtype=float)

    def f(theta: np.ndarray) -> np.ndarray:
        return np.log(transmissibility(models.QuarterCarParams(**dict(zip(names, np.exp(theta)))), w))

    J = np.column_stack([(f(base + step * e) - f(base - step * e)) / (2 * step) for e in np.eye(len(names))])
    _, sv, Vt = np.linalg.svd(J, full_matrices=False)
    return {"parameters": list(names), "singular_values": sv, "directions": Vt,
            "relative_singular_values": sv / sv[0]}
