"""What the data allow the rig to be: one uncertainty description, with a source for each part.

Every robustness analysis (μ, worst case, Monte Carlo) uses :func:`description`.
It has three nominals, and each part of the description says where it comes from
(:attr:`UncertaintyDescription.sources`, tabulated in ``paper/DETAILS.md``):

``"fitted"`` (default) — the rig stand-in, the physical parameters fitted to Table 4.1
    by the ``fig_4_6_sine_test_rig`` stage (:func:`qcar.repro.standin.fitted_params`).

    * k_s, k_t, c: **the fit's parameter covariance.**  The fit works on log-parameters
      and reports their covariance σ²(JᵀJ)⁻¹ from the Jacobian at the optimum
      (:mod:`qcar.sim.fit`; ``rel_std`` and ``correlation`` in
      ``results/fig_4_6_sine_test_rig.json``).  The draws are log-normal with that
      log-covariance, so every draw is positive; ``mean`` and ``covariance`` are the
      log-normal's exact moments in SI units (E θᵢ = θ̂ᵢ exp(Σᵢᵢ/2),
      Cov θᵢθⱼ = E θᵢ E θⱼ (exp Σᵢⱼ − 1)).  The covariance treats the fit's residuals
      (model misfit, not only measurement noise) as independent errors.
    * m_s, m_u: the fit holds them at the §4.3.2 values, which the thesis types as
      "20 kg" and "10 kg": **their print precision**, half a unit in the last digit
      (:func:`qcar.science.precision.interval`, ``literal``), drawn uniformly.

``"tuned"`` — the §4.3.2 tuned values, and ``"physical"`` — the parameters the printed
Appendix B plant encodes (:func:`qcar.science.consistency.parameters_from_matrices`;
its damping is 27 N s/m, not the 20 of §4.3.2).  Both nominals share one distribution:

    * **the spread between the thesis's own parameter sets**, each with **its print
      precision**: §4.3.2's sentence (literal), the Appendix B plant (``%.4f``; the
      extremes over the corners of the entries each parameter is read from, since each
      is a monotone product of them) and the common denominator of eq. 4.46–4.49
      (literal; it fixes c twice, from its s³ and its s¹ coefficient, with §4.3.2's
      masses and k_t).  Each parameter is uniform over the hull of every interval
      the sets allow for it: the thesis's numbers do not say which of its sets is the
      rig, so none is preferred.  The sets agree on the masses and stiffnesses and
      disagree on the damping (about 2, 20 and 27 N s/m).

For every nominal:

* **the box** for μ and the worst case, :attr:`UncertaintyDescription.box`: the
  relative radius of a parameter is the farthest its range reaches from the
  nominal, ``r = max(|a − p₀|, |b − p₀|) / p₀``, where the range [a, b] is the
  support of a uniform parameter and ``[θ̂ e^(−nσ), θ̂ e^(nσ)]`` for a log-normal one
  (n = ``params.yaml: uncertainty.box_sigmas``, σ the log-parameter's standard
  deviation).  The box is symmetric about p₀, so it contains the range.
* **sensor noise and quantisation** of the rig stand-in (``params.yaml: sensors``,
  :func:`qcar.repro.standin.sensors`): the accelerometer's noise standard deviation
  and the suspension-deflection sensor's quantisation step.
* **the force limit**: the XTB38's continuous force, the lower end of the range §4.1.1
  prints (:func:`qcar.sim.roadtest.xtb38_limits`, as the road tests use it).

Examples
--------
>>> import numpy as np
>>> from qcar.repro import uncertainty
>>> d = uncertainty.description("tuned")
>>> d.draw(np.random.default_rng(0), 3).shape
(3, 5)
>>> sorted(d.box.radii) == sorted(uncertain.PARAMETERS)
True
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from qcar.sim import roadtest

from qcar.science import consistency, models, precision, thesis, uncertain

from qcar.repro import paths, results, standin

__all__ = ["NOMINALS", "Distribution", "UncertaintyDescription", "description", "thesis_sets", "table"]

NOMINALS = ("fitted", "tuned", "physical")
PARAMETERS = uncertain.PARAMETERS
SECTION = "uncertainty"
_TUNED_KEYS = {"m_s": "m_s_kg", "m_u": "m_u_kg", "k_s": "k_s_N_m", "k_t": "k_t_N_m", "c": "c_N_s_m"}


@dataclass(frozen=True)
class Distribution:
    """How the parameters are drawn: some uniformly, the others jointly log-normal.

    Parameters
    ----------
    uniform : dict of str to (float, float)
        ``{name: (a, b)}``, drawn independently and uniformly on [a, b] (0 < a ≤ b) [SI].
    lognormal : tuple of str
        The jointly log-normal parameters, in :data:`PARAMETERS` order.
    median : numpy.ndarray
        Their medians θ̂ (exp of the log mean) [SI].
    log_covariance : numpy.ndarray
        Covariance of their logarithms (dimensionless).

    Raises
    ------
    ValueError
        If a parameter is missing, given twice or unknown, a uniform range is not
        0 < a ≤ b, a median is not > 0, or the log-covariance is not symmetric
        positive semi-definite of the right size.
    """

    uniform: dict[str, tuple[float, float]]
    lognormal: tuple[str, ...] = ()
    median: np.ndarray = field(default_factory=lambda: np.zeros(0))
    log_covariance: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))

    def __post_init__(self) -> None:
        names = list(self.uniform) + list(self.lognormal)
        if sorted(names) != sorted(PARAMETERS):
            raise ValueError(f"Distribution: the uniform and log-normal parameters together must be each of "
                             f"{list(PARAMETERS)} once, got {names}")
        for n, (a, b) in self.uniform.items():
            if not (np.isfinite(a) and np.isfinite(b) and 0 < a <= b):
                raise ValueError(f"Distribution.uniform.{n}: expected finite 0 < a <= b, got ({a!r}, {b!r})")
        k = len(self.lognormal)
        med = np.asarray(self.median, dtype=float)
        cov = np.asarray(self.log_covariance, dtype=float)
        if med.shape != (k,) or not np.all(med > 0):
            raise ValueError(f"Distribution.median: expected {k} values > 0, got {med!r}")
        if cov.shape != (k, k) or not np.allclose(cov, cov.T) or (k and np.linalg.eigvalsh(cov).min() < -1e-12):
            raise ValueError(f"Distribution.log_covariance: expected a symmetric positive semi-definite {k}×{k} "
                             f"matrix, got shape {cov.shape}")
        object.__setattr__(self, "median", med)
        object.__setattr__(self, "log_covariance", cov)

    def moments(self) -> tuple[np.ndarray, np.ndarray]:
        """Exact mean [SI] and covariance [SI²] of the parameters, in :data:`PARAMETERS` order.

        Returns
        -------
        tuple of numpy.ndarray
            ``(mean (5,), covariance (5, 5))``.
        """
        mean = np.zeros(len(PARAMETERS))
        cov = np.zeros((len(PARAMETERS), len(PARAMETERS)))
        for n, (a, b) in self.uniform.items():
            i = PARAMETERS.index(n)
            mean[i], cov[i, i] = 0.5 * (a + b), (b - a) ** 2 / 12.0
        idx = [PARAMETERS.index(n) for n in self.lognormal]
        S = self.log_covariance
        m = self.median * np.exp(0.5 * np.diag(S))
        mean[idx] = m
        cov[np.ix_(idx, idx)] = np.outer(m, m) * np.expm1(S)
        return mean, cov

    def ranges(self, n_sigma: float) -> dict[str, tuple[float, float]]:
        """Each parameter's range: the support of a uniform one, ``θ̂ e^(±nσ)`` for a log-normal one [SI].

        Parameters
        ----------
        n_sigma : float
            Standard deviations of the logarithm a log-normal range spans on each side.

        Returns
        -------
        dict of str to (float, float)
            ``{name: (a, b)}`` in :data:`PARAMETERS` order.
        """
        out = dict(self.uniform)
        for i, n in enumerate(self.lognormal):
            s = float(np.sqrt(self.log_covariance[i, i]))
            out[n] = (float(self.median[i] * np.exp(-n_sigma * s)), float(self.median[i] * np.exp(n_sigma * s)))
        return {n: out[n] for n in PARAMETERS}

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` parameter vectors (n, 5) [SI], in :data:`PARAMETERS` order.

        Parameters
        ----------
        rng : numpy.random.Generator
            The source of randomness (its state advances; same state, same draws).
        n : int
            Number of draws.

        Returns
        -------
        numpy.ndarray
            The draws, all > 0.
        """
        out = np.empty((n, len(PARAMETERS)))
        for name in PARAMETERS:           # a fixed order of calls on rng: deterministic per its state
            if name in self.uniform:
                a, b = self.uniform[name]
                out[:, PARAMETERS.index(name)] = rng.uniform(a, b, size=n)
        k = len(self.lognormal)
        if k:
            # Eigen-factor (not Cholesky) so that a singular log-covariance is accepted as it is.
            w, V = np.linalg.eigh(self.log_covariance)
            L = V * np.sqrt(np.clip(w, 0.0, None))
            z = rng.standard_normal((n, k))
            out[:, [PARAMETERS.index(x) for x in self.lognormal]] = self.median * np.exp(z @ L.T)
        return out


@dataclass(frozen=True)
class UncertaintyDescription:
    """The nominal rig, its parameter uncertainty, its sensors and its force limit.

    Parameters
    ----------
    nominal : QuarterCarParams
        Nominal plant parameters [SI].
    box : qcar.science.uncertain.ParametricUncertainty
        Relative radius per parameter, for μ and the worst case over the box (the rule is
        in the module's docstring).
    mean : numpy.ndarray
        (5,) mean of the parameters in :data:`qcar.science.uncertain.PARAMETERS` order
        (m_s, m_u, k_s, k_t, c) [kg, kg, N/m, N/m, N s/m].
    covariance : numpy.ndarray
        (5, 5) their covariance [SI²], for Monte Carlo.
    sources : dict of str to str
        Where each part comes from: a key per parameter, ``"box"``,
        ``"accelerometer_noise_m_s2"``, ``"position_quantum_m"`` and ``"force_limit_N"``.
    accelerometer_noise_m_s2 : float
        Standard deviation of the body accelerometer's noise [m/s²].
    position_quantum_m : float
        Quantisation step of the suspension-deflection sensor [m].
    force_limit_N : float
        Largest force the actuator may apply continuously [N].
    distribution : Distribution or None
        The exact distribution :meth:`draw` samples (its moments are ``mean`` and
        ``covariance``); None: a normal distribution with ``mean`` and ``covariance``,
        truncated to positive parameters by resampling.

    Raises
    ------
    ValueError
        If ``mean`` or ``covariance`` has the wrong shape or is not finite, the
        covariance is not symmetric positive semi-definite, or a sensor or limit value
        is not a finite number ≥ 0 (> 0 for the force limit).
    """

    nominal: models.QuarterCarParams
    box: uncertain.ParametricUncertainty
    mean: np.ndarray
    covariance: np.ndarray
    sources: dict[str, str]
    accelerometer_noise_m_s2: float
    position_quantum_m: float
    force_limit_N: float
    distribution: Distribution | None = None

    def __post_init__(self) -> None:
        mean = np.asarray(self.mean, dtype=float)
        cov = np.asarray(self.covariance, dtype=float)
        if mean.shape != (5,) or not np.all(np.isfinite(mean)):
            raise ValueError(f"UncertaintyDescription.mean: expected 5 finite values, got shape {mean.shape}")
        if cov.shape != (5, 5) or not np.all(np.isfinite(cov)) or not np.allclose(cov, cov.T):
            raise ValueError(f"UncertaintyDescription.covariance: expected a finite symmetric 5×5 matrix, "
                             f"got shape {cov.shape}")
        if np.linalg.eigvalsh(cov).min() < -1e-9 * max(1.0, float(np.abs(cov).max())):
            raise ValueError("UncertaintyDescription.covariance: expected positive semi-definite")
        for name in ("accelerometer_noise_m_s2", "position_quantum_m", "force_limit_N"):
            v = getattr(self, name)
            if not isinstance(v, (int, float, np.floating)) or not np.isfinite(v) or v < 0 or \
                    (name == "force_limit_N" and v == 0):
                raise ValueError(f"UncertaintyDescription.{name}: expected a finite number "
                                 f"{'> 0' if name == 'force_limit_N' else '>= 0'}, got {v!r}")
        object.__setattr__(self, "mean", mean)
        object.__setattr__(self, "covariance", cov)

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` draws of the physical parameters.

        Parameters
        ----------
        rng : numpy.random.Generator
            The source of randomness: the same generator state gives the same draws.
        n : int
            Number of draws (≥ 0).

        Returns
        -------
        numpy.ndarray
            (n, 5) parameters [SI] in :data:`qcar.science.uncertain.PARAMETERS` order, all > 0.

        Raises
        ------
        ValueError
            If ``n`` is not an integer ≥ 0.
        """
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise ValueError(f"draw: n must be an integer >= 0, got {n!r}")
        if self.distribution is not None:
            return self.distribution.draw(rng, int(n))
        out = np.empty((0, 5))
        while out.shape[0] < n:  # truncation to the physical half-space by resampling
            x = rng.multivariate_normal(self.mean, self.covariance, size=max(n - out.shape[0], 1) * 2)
            out = np.vstack([out, x[np.all(x > 0, axis=1)]])
        return out[:n]

    def parameters(self, row: np.ndarray) -> models.QuarterCarParams:
        """One draw as parameters.

        Parameters
        ----------
        row : numpy.ndarray
            (5,) values in :data:`qcar.science.uncertain.PARAMETERS` order [SI].

        Returns
        -------
        QuarterCarParams
            The parameters.
        """
        return models.QuarterCarParams(**{n: float(v) for n, v in zip(PARAMETERS, np.asarray(row, dtype=float))})


def _interval(path: str, index: tuple[int, ...] = ()) -> tuple[float, float]:
    """The values a printed number (or one entry of a printed array) stands for."""
    text = thesis.printed(path)
    for i in index:
        text = text[i]
    return precision.interval(str(text), thesis.printed_format(path))


def thesis_sets() -> dict[str, dict[str, Any]]:
    """The thesis's own parameter sets, each with the intervals its print precision allows.

    Returns
    -------
    dict
        ``{set: {"source": str, "values": {param: float}, "intervals": {param: (lo, hi)}}}``
        for ``"tuned"`` (§4.3.2), ``"appendix_b"`` (the printed Appendix B plant) and
        ``"eq_4_46"`` (the damping of eq. 4.46–4.49's denominator, read twice: ``c_from_s3``
        and ``c_from_s1`` in ``values``; both intervals are under ``"c"`` as a list) [SI].
    """
    tuned = models.QuarterCarParams.tuned()
    out: dict[str, dict[str, Any]] = {}
    out["tuned"] = {"source": "§4.3.2 'Tuned values are determined as ...' (typed: half a unit in the last digit)",
                    "values": {n: float(getattr(tuned, n)) for n in PARAMETERS},
                    "intervals": {n: _interval(f"tuned_parameters.{_TUNED_KEYS[n]}") for n in PARAMETERS}}
    # Appendix B: m_s = 1/B[2,1], m_u = −1/B[3,1], k_s = −A[2,0] m_s, k_t = B[3,0] m_u, c = −A[2,2] m_s, each
    # monotone in its entries, so the extremes over the print intervals are at the corners.
    A, B = thesis.matrix("appendix_b.plant.A"), thesis.matrix("appendix_b.plant.B")
    B4 = B  # columns [road, force], as eq. 4.24
    entries = [("appendix_b.plant.A", (2, 0)), ("appendix_b.plant.A", (2, 2)),
               ("appendix_b.plant.B", (2, 1)), ("appendix_b.plant.B", (3, 0)), ("appendix_b.plant.B", (3, 1))]
    ivals = [_interval(p, ix) for p, ix in entries]
    corners = []
    for vals in itertools.product(*ivals):
        Ac, Bc = A.copy(), B4.copy()
        Ac[2, 0], Ac[2, 2], Bc[2, 1], Bc[3, 0], Bc[3, 1] = vals
        corners.append(consistency.parameters_from_matrices(Ac, Bc))
    pb = consistency.parameters_from_matrices(A, B4)
    out["appendix_b"] = {"source": "Appendix B plant (MATLAB %.4f), read by the structure of eq. 4.24",
                         "values": {n: float(getattr(pb, n)) for n in PARAMETERS},
                         "intervals": {n: (min(getattr(c, n) for c in corners), max(getattr(c, n) for c in corners))
                                       for n in PARAMETERS}}
    den = np.asarray(thesis.value("transfer_functions.denominator"), dtype=float)
    c2 = consistency.damping_from_denominator(den, tuned)
    lo_hi = [_interval("transfer_functions.denominator", (i,)) for i in range(den.size)]
    c_ivals = []
    for coef in (1, 3):  # s³ and s¹ coefficients; the leading 1 is exact (monic)
        ends = []
        for v in lo_hi[coef]:
            d = den.copy()
            d[coef] = v
            ends.append(consistency.damping_from_denominator(d, tuned)["from_s3" if coef == 1 else "from_s1"])
        c_ivals.append((min(ends), max(ends)))
    out["eq_4_46"] = {"source": "eq. 4.46–4.49 common denominator (typed), c from its s³ and s¹ coefficients "
                                "with §4.3.2's m_s, m_u, k_t",
                      "values": {"c_from_s3": c2["from_s3"], "c_from_s1": c2["from_s1"]},
                      "intervals": {"c": c_ivals}}
    return out


def _thesis_hull(sets: dict[str, dict[str, Any]]) -> dict[str, tuple[float, float]]:
    """Per parameter, the hull of every interval the thesis's sets allow for it."""
    hull: dict[str, tuple[float, float]] = {}
    for s in sets.values():
        for n, iv in s["intervals"].items():
            for a, b in (iv if isinstance(iv, list) else [iv]):
                lo, hi = hull.get(n, (a, b))
                hull[n] = (min(lo, a, b), max(hi, a, b))
    return {n: hull[n] for n in PARAMETERS}


def _radius(nominal: float, rng: tuple[float, float], name: str) -> float:
    r = max(abs(rng[0] - nominal), abs(rng[1] - nominal)) / nominal
    if name in uncertain.MASSES and r >= 1:
        raise ValueError(f"uncertainty: the range of {name} {rng} reaches 0 from the nominal {nominal}; "
                         "a mass's box radius must be < 1")
    return float(r)


def description(nominal: str = "fitted") -> UncertaintyDescription:
    """The uncertainty description around one nominal (sources in the module's docstring).

    Parameters
    ----------
    nominal : str
        ``"fitted"`` (the Table 4.1 fit, the rig stand-in), ``"tuned"`` (§4.3.2) or
        ``"physical"`` (the parameters the printed Appendix B plant encodes).

    Returns
    -------
    UncertaintyDescription
        Nominal, box, moments, sources, sensor noise and quantisation, force limit.

    Raises
    ------
    ValueError
        If ``nominal`` is not one of :data:`NOMINALS`.
    FileNotFoundError
        For ``"fitted"``, if the Table 4.1 fit's result file is missing.
    """
    if nominal not in NOMINALS:
        raise ValueError(f"nominal: expected one of {list(NOMINALS)}, got {nominal!r}")
    n_sigma = float(results.params(SECTION)["box_sigmas"])
    sets = thesis_sets()
    hull = _thesis_hull(sets)
    hull_src = ("uniform over the hull of the thesis's own sets with their print precision "
                "(§4.3.2 typed, Appendix B %.4f, eq. 4.46–4.49 typed; uncertainty.thesis_sets)")
    sources: dict[str, str] = {}
    if nominal == "fitted":
        p0 = standin.fitted_params()
        path = paths.result(standin.FIT_STAGE)
        fit = results.read_json(path)["values"]["fit"]
        free = [n for n in PARAMETERS if n in fit["free"]]
        order = [list(fit["free"]).index(n) for n in free]
        sd = np.array([fit["rel_std"][n] for n in free], dtype=float)
        corr = np.asarray(fit["correlation"], dtype=float)[np.ix_(order, order)]
        dist = Distribution(uniform={n: hull[n] for n in PARAMETERS if n not in free}, lognormal=tuple(free),
                            median=np.array([getattr(p0, n) for n in free], dtype=float),
                            log_covariance=corr * np.outer(sd, sd))
        for n in PARAMETERS:
            sources[n] = (f"log-normal, the Table 4.1 fit's log-parameter covariance σ²(JᵀJ)⁻¹ "
                          f"(qcar.sim.fit; rel_std and correlation in {path.relative_to(paths.ROOT)})"
                          if n in free else
                          f"held at §4.3.2's value by the Table 4.1 fit; {hull_src}")
    else:
        p0 = models.QuarterCarParams.tuned() if nominal == "tuned" else \
            models.QuarterCarParams(**sets["appendix_b"]["values"])
        dist = Distribution(uniform=hull)
        for n in PARAMETERS:
            sources[n] = hull_src
    ranges = dist.ranges(n_sigma)
    radii = {n: _radius(float(getattr(p0, n)), ranges[n], n) for n in PARAMETERS}
    sources["box"] = (f"r = max(|a − p₀|, |b − p₀|)/p₀ over each parameter's range [a, b]: a uniform one's "
                      f"support, θ̂ e^(±{n_sigma:g}σ) for a log-normal one (params.yaml: {SECTION}.box_sigmas)")
    nominal_src = {"fitted": "the Table 4.1 fit (fig_4_6_sine_test_rig stage)",
                   "tuned": "§4.3.2 tuned values",
                   "physical": "the printed Appendix B plant, read by the structure of eq. 4.24"}[nominal]
    sources["nominal"] = nominal_src
    box = uncertain.ParametricUncertainty(p0, radii, {n: sources[n] for n in PARAMETERS})
    sens = standin.sensors()
    sources["accelerometer_noise_m_s2"] = "params.yaml: sensors.noise_std.body_acceleration_m_s2 (the rig stand-in)"
    sources["position_quantum_m"] = "params.yaml: sensors.quantum.suspension_deflection_m (the rig stand-in)"
    sources["force_limit_N"] = ("XTB38 continuous force, the lower end of §4.1.1's "
                                f"{thesis.value('actuator_xtb38.continuous_force_N')} N (qcar.sim.roadtest.xtb38_limits)")
    mean, cov = dist.moments()
    return UncertaintyDescription(
        nominal=p0, box=box, mean=mean, covariance=cov, sources=sources,
        accelerometer_noise_m_s2=float(sens.noise_std[models.ACCELERATION]),
        position_quantum_m=float(sens.quantum[models.DEFLECTION]),
        force_limit_N=float(roadtest.xtb38_limits()["continuous_force_N"]), distribution=dist)


def table(d: UncertaintyDescription) -> str:
    """A Markdown table of a description: per parameter the nominal, mean, σ, box radius and source.

    Parameters
    ----------
    d : UncertaintyDescription
        The description.

    Returns
    -------
    str
        The table.
    """
    rows = []
    for i, n in enumerate(PARAMETERS):
        rows.append([n, getattr(d.nominal, n), d.mean[i], float(np.sqrt(d.covariance[i, i])), d.box.radii[n],
                     d.sources[n]])
    for key in ("accelerometer_noise_m_s2", "position_quantum_m", "force_limit_N"):
        rows.append([key, getattr(d, key), "", "", "", d.sources[key]])
    return results.markdown_table(["part", "nominal", "mean", "σ", "box radius r", "source"], rows)
