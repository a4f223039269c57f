"""The closed-loop road tests of §5.2-5.3 (Figs. 5.3-5.27): runs and actuator figures.

A road test applies one of the two §5.2 road profiles to a plant, open loop
and with a controller u = K y running at the sample rate, on the linear model
(without saturation, to see the force a controller demands, and with it) and
on the MuJoCo rig (saturation and stroke stops on).  The actuator figures are
set against the XTB38 data of §4.1.1.

Examples
--------
>>> from qcar.sim import roadtest
>>> sorted(roadtest.xtb38_limits())
['continuous_force_N', 'max_velocity_m_s', 'peak_acceleration_m_s2', 'peak_force_N']
"""

from __future__ import annotations

import math
from typing import Any

import control as ct
import numpy as np

from qcar.sim import backends, catalog, parallel, rig, runner
from qcar.sim.controller import DiscreteController

from qcar.science import models, printed, thesis

__all__ = ["SEED", "xtb38_limits", "roads", "run", "metrics", "rig_params_of", "mujoco_backend",
           "linear_backend", "design_runs", "linear_peak_force", "stable_members", "rounding_set_forces",
           "rounding_note"]

SEED = 20150429          # the thesis's approval date; any fixed seed would do


def xtb38_limits() -> dict[str, float]:
    """The lower ends of the XTB38 ranges of §4.1.1 (the thesis does not name the variant).

    Returns
    -------
    dict
        Continuous and peak force [N], peak acceleration [m/s²], maximum velocity [m/s].
    """
    return {
        "continuous_force_N": float(min(thesis.value("actuator_xtb38.continuous_force_N"))),
        "peak_force_N": float(min(thesis.value("actuator_xtb38.peak_force_N"))),
        "peak_acceleration_m_s2": float(thesis.value("actuator_xtb38.peak_acceleration_m_s2")),
        "max_velocity_m_s": float(thesis.value("actuator_xtb38.max_velocity_m_s")),
    }


def roads(section: dict[str, Any]) -> list[tuple[np.ndarray, dict[str, Any]]]:
    """The two §5.2 road profiles from the ``road_test`` settings (:func:`qcar.sim.catalog.road_profiles_from`).

    Parameters
    ----------
    section : dict
        The ``road_test`` section of params.yaml.

    Returns
    -------
    list of (numpy.ndarray, dict)
        Each profile's road displacement [m] and its description.
    """
    return catalog.road_profiles_from(section)


def run(backend: backends.LinearBackend | backends.MujocoBackend, road: np.ndarray, fs: float,
        K: ct.StateSpace | None, name: str) -> dict[str, np.ndarray]:
    """One road test: ``road`` into ``backend``, open loop or with ``K`` discretised at ``fs``.

    Parameters
    ----------
    backend : LinearBackend or MujocoBackend
        The plant to run.
    road : numpy.ndarray
        Road displacement [m] per sample.
    fs : float
        Sample rate [Hz].
    K : control.StateSpace or None
        Continuous controller (deflection in, force out); None for open loop.
    name : str
        Name of the experiment.

    Returns
    -------
    dict
        The recorded signals; a diverged run's keep their samples up to the
        stop and add ``aborted`` (why) and ``aborted_at_s``.
    """
    ctrl = None if K is None else DiscreteController.from_continuous(K, 1.0 / fs)
    exp = catalog.road_test(road, sample_rate_Hz=fs, controller=ctrl, name=name)
    # A published loop can diverge; the runner stops it at the first non-finite command, so
    # the overflow on the way there is expected, not an error.
    with np.errstate(over="ignore", invalid="ignore"):
        rec = runner.run(exp, backend, keep_partial=True)
    out = dict(rec.signals)
    if "aborted" in rec.meta:
        out["aborted"] = rec.meta["aborted"]
        out["aborted_at_s"] = len(rec) / fs
    return out


def metrics(sig: dict[str, np.ndarray], fs: float) -> dict[str, Any]:
    """Peak and RMS of force, acceleration, deflection and its rate and acceleration, against the XTB38 limits.

    The motor's velocity and acceleration are those of its rod in the stator:
    the first and second differences of the deflection (noise in the
    deflection is amplified by them; the figures are upper estimates).

    Parameters
    ----------
    sig : dict
        Signals of a run (:func:`run`).
    fs : float
        Sample rate [Hz].

    Returns
    -------
    dict
        Peaks and RMS values in SI units and ``within_*`` flags against
        :func:`xtb38_limits`; only ``finite: False`` and the flags for a
        stopped run.
    """
    lim = xtb38_limits()
    if "aborted" in sig:
        return {"finite": False, "aborted": sig["aborted"], "aborted_at_s": sig["aborted_at_s"],
                "within_continuous_force": False, "within_peak_force": False, "within_velocity": False,
                "within_acceleration": False}
    f = sig[models.FORCE]
    defl = sig[models.DEFLECTION]
    rate = np.gradient(defl, 1.0 / fs)
    rod_acc = np.gradient(rate, 1.0 / fs)   # the upper motor's rod relative to its stator
    acc = sig.get(models.ACCELERATION)
    finite = bool(np.all(np.isfinite(f)) and np.all(np.isfinite(defl)))
    out = {
        "finite": finite,
        "force_peak_N": float(np.max(np.abs(f))), "force_rms_N": float(np.sqrt(np.mean(f**2))),
        "deflection_peak_m": float(np.max(np.abs(defl))), "deflection_rms_m": float(np.sqrt(np.mean(defl**2))),
        "deflection_rate_peak_m_s": float(np.max(np.abs(rate))),
        "deflection_acceleration_peak_m_s2": float(np.max(np.abs(rod_acc))),
    }
    if acc is not None:
        out.update(acceleration_peak_m_s2=float(np.max(np.abs(acc))), acceleration_rms_m_s2=float(np.sqrt(np.mean(acc**2))))
    out["within_continuous_force"] = bool(out["force_peak_N"] <= lim["continuous_force_N"])
    out["within_peak_force"] = bool(out["force_peak_N"] <= lim["peak_force_N"])
    out["within_velocity"] = bool(out["deflection_rate_peak_m_s"] <= lim["max_velocity_m_s"])
    out["within_acceleration"] = bool(out["deflection_acceleration_peak_m_s2"] <= lim["peak_acceleration_m_s2"])
    return out


def rig_params_of(model: ct.StateSpace) -> models.QuarterCarParams:
    """Physical parameters a printed eq. 4.24-structured model implies.

    m_s from the force column (1/m_s), m_u from k_s/m_u, k_t from the road column;
    Appendix A prints its B_u(4) as "-0", so 1/m_u is not read from B.

    Parameters
    ----------
    model : control.StateSpace
        A plant with the eq. 4.24 structure (inputs road, force).

    Returns
    -------
    QuarterCarParams
        m_s, m_u, k_s, k_t, c.
    """
    A, B = np.asarray(model.A), np.asarray(model.B)
    m_s = 1.0 / B[2, 1]
    k_s = -A[2, 0] * m_s
    m_u = k_s / A[3, 0]
    return models.QuarterCarParams(m_s=m_s, m_u=m_u, k_s=k_s, k_t=B[3, 0] * m_u, c=-A[2, 2] * m_s)


def mujoco_backend(params: models.QuarterCarParams, rig_section: dict[str, Any]) -> backends.MujocoBackend:
    """The MuJoCo rig with physical parameters ``params``.

    Parameters
    ----------
    params : QuarterCarParams
        Masses, stiffnesses and damping.
    rig_section : dict
        The ``rig`` section of params.yaml (force limit, stroke, integrator).

    Returns
    -------
    MujocoBackend
        A fresh rig.
    """
    return backends.MujocoBackend(rig.RigConfig.from_params(rig_section, params=params))


def linear_backend(model: ct.StateSpace, force_limit_N: float = math.inf) -> backends.LinearBackend:
    """The linear ``model`` as a backend, its force saturated at ``force_limit_N``.

    Parameters
    ----------
    model : control.StateSpace
        The plant.
    force_limit_N : float
        Saturation of the force input (inf: none).

    Returns
    -------
    LinearBackend
        A fresh backend.
    """
    return backends.LinearBackend(model, force_limit_N=force_limit_N)


def design_runs(key: str, K_ours: ct.StateSpace | None, road_section: dict[str, Any],
                rig_section: dict[str, Any], force_limit_N: float) -> tuple[dict[str, Any], list[dict[str, Any]], np.ndarray]:
    """Every road test of one thesis design: its published controller and ours, both roads.

    Linear model: open loop, published K without saturation (the force it demands),
    published K and ours with the force limit.  MuJoCo rig (for the designs with
    physical states): the same with saturation and stroke stops.

    Parameters
    ----------
    key : str
        Design key of :data:`qcar.science.models.DESIGNS`.
    K_ours : control.StateSpace or None
        The re-synthesised controller (None: published only).
    road_section : dict
        The ``road_test`` section of params.yaml.
    rig_section : dict
        The ``rig`` section of params.yaml.
    force_limit_N : float
        Force limit of the saturated linear runs.

    Returns
    -------
    values : dict
        Design, source and per road the metrics of every run.
    panels : list of dict
        Per road its index and curves ``(label, color, style, signals)``.
    t : numpy.ndarray
        Sample times [s].
    """
    d = models.DESIGNS[key]
    model = d.evaluation_plant()
    K_pub = d.controller()
    fs = float(road_section["sample_rate_Hz"])
    profiles = roads(road_section)
    physical = key in ("mathematical", "tuned")
    values: dict[str, Any] = {"design": d.label, "source": d.source, "roads": []}
    panels = []
    t = np.arange(profiles[0][0].size) / fs
    for i, (road, _) in enumerate(profiles):
        free = linear_backend(model)
        sat = linear_backend(model, force_limit_N)
        runs = {
            "open_loop": run(free, road, fs, None, "open"),
            "published_unsaturated": run(free, road, fs, K_pub, "published"),
            "published_saturated": run(sat, road, fs, K_pub, "published_sat"),
        }
        if K_ours is not None:
            runs["ours_saturated"] = run(sat, road, fs, K_ours, "ours_sat")
        if physical:
            mj = mujoco_backend(rig_params_of(model), rig_section)
            runs["mujoco_open_loop"] = run(mj, road, fs, None, "mj_open")
            runs["mujoco_published"] = run(mj, road, fs, K_pub, "mj_published")
            if K_ours is not None:
                runs["mujoco_ours"] = run(mj, road, fs, K_ours, "mj_ours")
        values["roads"].append({k: metrics(v, fs) for k, v in runs.items()})
        curves = [("open loop (linear)", "black", "-", runs["open_loop"]),
                  ("closed loop, published K (linear, no saturation)", "tab:red", "-", runs["published_unsaturated"])]
        if K_ours is not None:
            curves.append(("closed loop, re-synthesised K (linear, saturated)", "tab:green", "-", runs["ours_saturated"]))
        if physical:
            curves.append(("closed loop, published K (MuJoCo rig, saturated)", "tab:orange", "--", runs["mujoco_published"]))
        panels.append({"road": i, "curves": curves})
    return values, panels, t


def linear_peak_force(model: ct.StateSpace, K: ct.StateSpace, profiles: list[tuple[np.ndarray, dict[str, Any]]],
                      fs: float) -> float:
    """Largest |u| that ``K`` demands on the linear ``model`` over the road profiles, without saturation.

    The run is :func:`run` on a :func:`linear_backend` (the path of the
    published controllers' ``published_unsaturated`` runs); a run that
    diverges to a non-finite command gives ``math.inf``.

    Parameters
    ----------
    model : control.StateSpace
        The plant.
    K : control.StateSpace
        The controller.
    profiles : list of (numpy.ndarray, dict)
        Road profiles (:func:`roads`).
    fs : float
        Sample rate [Hz].

    Returns
    -------
    float
        Peak |u| over the profiles, or inf.
    """
    peak = 0.0
    for road, _ in profiles:
        sig = run(linear_backend(model), road, fs, K, "rounding_set_member")
        if "aborted" in sig:
            return math.inf
        peak = max(peak, float(np.max(np.abs(sig[models.FORCE]))))
    return peak


def stable_members(key: str, n: int, *, seed: int = SEED,
                   max_draws: int = 20000) -> tuple[list[tuple[np.ndarray, printed.Members]], int]:
    """``n`` members of a design's plant-and-controller rounding set whose continuous loop is stable.

    Uniform draws (seeded) are kept when every pole of the road → acceleration
    loop on the evaluation plant has a negative real part (rejection sampling).

    Parameters
    ----------
    key : str
        Design key of :data:`qcar.science.models.DESIGNS`.
    n : int
        Stable members wanted.
    seed : int
        Seed of the uniform draws.
    max_draws : int
        Draws after which to give up.

    Returns
    -------
    members : list of (u, Members)
        The kept points of the set and their state-space objects.
    n_draws : int
        Uniform draws made, kept or not (``n / n_draws`` estimates the stable share).

    Raises
    ------
    RuntimeError
        If ``max_draws`` draws give fewer than ``n`` stable members.
    """
    rs = printed.rounding_set(key, ("plant", "controller"))
    rng = np.random.default_rng(seed)
    kept: list[tuple[np.ndarray, printed.Members]] = []
    draws = 0
    while len(kept) < n:
        if draws >= max_draws:
            raise RuntimeError(f"{key}: only {len(kept)} stable members in {max_draws} uniform draws (wanted {n})")
        u = rs.sample(rng, 1)[0]
        draws += 1
        M = printed.members(key, rs.at(u))
        if printed.spectral_abscissa(printed.closed_loop(M.evaluation_plant, M.controller)) < 0:
            kept.append((u, M))
    return kept, draws


def rounding_set_forces(key: str, road_section: dict[str, Any], limit_N: float, *, n_stable: int = 50,
                        seed: int = SEED) -> dict[str, Any]:
    """The force the printed controllers demand over the rounding set of their printed digits.

    A stable member's demand is its peak |u| on both roads (linear model, no
    saturation); an unstable member's force grows without bound in time, so
    it exceeds any limit, whatever a finite record of it shows.

    Parameters
    ----------
    key : str
        Design key of :data:`qcar.science.models.DESIGNS`.
    road_section : dict
        The ``road_test`` section of params.yaml.
    limit_N : float
        The force limit to compare with.
    n_stable : int
        Stable members to run.
    seed : int
        Seed of the uniform draws.

    Returns
    -------
    dict
        ``exceeds`` and ``within`` as boolean ranges ``[min, max]`` over the
        set with the share of uniform members for which they hold, the stable
        members' peak-force range, and the sample sizes.
    """
    kept, draws = stable_members(key, n_stable, seed=seed)
    fs = float(road_section["sample_rate_Hz"])
    profiles = roads(road_section)
    # independent closed-loop runs, one member each: shared among the cores (same runs, same order)
    peaks = np.array(parallel.ordered_map(lambda M: linear_peak_force(M.evaluation_plant, M.controller, profiles, fs),
                                          [M for _, M in kept]))
    stable_exceed = peaks > limit_N
    n_unstable = draws - n_stable
    # Share of uniform members exceeding: every unstable draw, and the stable ones in the proportion sampled.
    frac_exceeds = (n_unstable + n_stable * float(np.mean(stable_exceed))) / draws
    exceeds = {bool(x) for x in stable_exceed} | ({True} if n_unstable else set())
    finite = peaks[np.isfinite(peaks)]
    return {
        "n_draws": draws, "n_stable": n_stable, "stable_share": n_stable / draws, "limit_N": limit_N,
        "stable_peak_force_N": {
            "range": [float(np.min(peaks)), float(np.max(peaks))],
            "quantiles": {k: float(np.quantile(finite, q)) for k, q in (("q05", 0.05), ("q50", 0.5), ("q95", 0.95))}
            if finite.size else {},
            "n_diverged": int(np.sum(~np.isfinite(peaks))),
            "lo_at": kept[int(np.argmin(peaks))][0].tolist(), "hi_at": kept[int(np.argmax(peaks))][0].tolist()},
        "exceeds_range": [min(exceeds), max(exceeds)], "exceeds_fraction": frac_exceeds,
        "stable_exceeding": int(np.sum(stable_exceed)),
    }


def rounding_note(rr: dict[str, Any], label: str, unit: str) -> str:
    """A sentence on :func:`rounding_set_forces`'s result, for a results note.

    Parameters
    ----------
    rr : dict
        The result of :func:`rounding_set_forces`.
    label : str
        The design's label.
    unit : str
        Unit of the force.

    Returns
    -------
    str
        The note.
    """
    p = rr["stable_peak_force_N"]
    unstable = rr["n_draws"] - rr["n_stable"]
    parts = [f"over the printed digits of the {label} plant and controller: {rr['n_stable']} stable members "
             f"(rejection sampling, {rr['n_draws']} uniform draws, {rr['stable_share']:.1%} stable) demand "
             f"{p['range'][0]:.4g} to {p['range'][1]:.4g} {unit} on the linear model (no saturation), "
             f"{rr['stable_exceeding']} of them above {rr['limit_N']:g}"]
    if p["n_diverged"]:
        parts.append(f"{p['n_diverged']} of them diverge in the 1 kHz sampled loop")
    if unstable:
        parts.append(f"the {unstable} unstable draws count as exceeding any limit (their force grows without bound)")
    return "; ".join(parts)
