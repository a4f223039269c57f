"""The Monte Carlo road-test study of the pipeline and the cli: which controller, which draws, where the files go.

Cases (:data:`CASES`): the H∞ controller the ``tab_5_synthesis`` stage
re-synthesised for the tuned model (§4.3.2), run over the draws of
:func:`qcar.repro.uncertainty.description` around

``tuned``
    the §4.3.2 values, with the spread of the thesis's own parameter sets;
``fitted``
    the rig stand-in (the Table 4.1 fit) with the fit's covariance: the
    question a lab asks, "what does the controller designed on the tuned
    model do on my rig".

The published Appendix A and B controllers are not run: their sampled loops
on the physical plants they were printed with are already unstable at the
nominal (:func:`published_nominal_radii`), so every draw would count as
unstable and the distributions say nothing.

Draw i of case c has its parameters drawn by its own generator,
``SeedSequence(study_seed, spawn_key=(c, i))``: the first n draws of a study
of N > n draws are the same n draws.  Studies live in ``build/montecarlo/``
(a rerun resumes them); the worst runs are saved there as recordings.

Examples
--------
>>> sorted(CASES)
['fitted', 'tuned']
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, Callable

import numpy as np

from qcar.science import models, uncertain
from qcar.sim import roadtest, study
from qcar.sim.sensors import SensorModel

from qcar.repro import paths, results, roadtests, standin, uncertainty

__all__ = ["SECTION", "CASES", "STUDY_ROOT", "controller", "draws", "spec", "study_folder", "run_case",
           "published_nominal_radii", "worst_case_road", "worst_cases"]

SECTION = "montecarlo_roadtests"
# case -> (uncertainty nominal, index in the draws' spawn key)
CASES = {"tuned": ("tuned", 0), "fitted": ("fitted", 1)}
STUDY_ROOT = paths.ROOT / "build" / "montecarlo"


def controller() -> Any:
    """The tuned design's re-synthesised H∞ controller (:func:`qcar.repro.roadtests.synthesised_controller`).

    Returns
    -------
    control.StateSpace
        Deflection [m] in, force [N] out.
    """
    return roadtests.synthesised_controller("tuned")


def draws(case: str, n: int, study_seed: int) -> np.ndarray:
    """``n`` parameter draws of a case, each from its own seeded generator.

    Parameters
    ----------
    case : str
        A key of :data:`CASES`.
    n : int
        Number of draws.
    study_seed : int
        The study's seed.

    Returns
    -------
    numpy.ndarray
        (n, 5) parameters in :data:`qcar.science.uncertain.PARAMETERS` order [SI].

    Raises
    ------
    ValueError
        If ``case`` is not one of :data:`CASES`.
    """
    if case not in CASES:
        raise ValueError(f"case: expected one of {sorted(CASES)}, got {case!r}")
    nominal, c = CASES[case]
    d = uncertainty.description(nominal)
    return np.concatenate([d.draw(np.random.default_rng(np.random.SeedSequence(study_seed, spawn_key=(c, i))), 1)
                           for i in range(n)])


def spec(path: str, study_seed: int, duration_s: float | None = None) -> study.StudySpec:
    """The study of one path: the re-synthesised controller, the road set, the stand-in's sensors.

    Parameters
    ----------
    path : str
        ``"linear"`` or ``"mujoco"``.
    study_seed : int
        Seed of the sensors (by draw index).
    duration_s : float, optional
        Keep the first ``duration_s`` s of each road.

    Returns
    -------
    StudySpec
        The study.
    """
    road = results.params("road_test")
    return study.StudySpec(controller(), study.road_set(road, duration_s), float(road["sample_rate_Hz"]),
                           path=path, study_seed=study_seed, sensors=standin.sensors(),
                           rig_section=results.params("rig") if path == "mujoco" else None)


def study_folder(case: str, s: study.StudySpec, n: int, root: Path = STUDY_ROOT) -> Path:
    """Where a study's chunks go: one folder per case, path, size and fingerprint.

    Parameters
    ----------
    case : str
        The case.
    s : StudySpec
        The study.
    n : int
        Number of draws.
    root : pathlib.Path
        Parent folder.

    Returns
    -------
    pathlib.Path
        The folder (not created).
    """
    return Path(root) / f"{case}-{s.path}-n{n}-{s.fingerprint()[:12]}"


def run_case(case: str, path: str, *, n: int, chunk_size: int, study_seed: int, workers: int = 1,
             scheduler: str | None = None, duration_s: float | None = None, root: Path = STUDY_ROOT,
             progress: bool = False, n_worst: int = 0, log: Callable[[str], None] = print,
             client: Any = None) -> dict[str, Any]:
    """Run (or resume) one case on one path; summarise it and save its worst runs as recordings.

    Parameters
    ----------
    case : str
        A key of :data:`CASES`.
    path : str
        ``"linear"`` or ``"mujoco"``.
    n : int
        Draws.
    chunk_size : int
        Draws per task.
    study_seed : int
        The study's seed.
    workers : int
        Local cluster's worker processes.
    scheduler : str, optional
        An existing Dask scheduler's address.
    duration_s : float, optional
        Keep the first ``duration_s`` s of each road.
    root : pathlib.Path
        Parent of the study folders.
    progress : bool
        Progress bar.
    n_worst : int
        Worst (draw, road) runs to save as recordings.
    log : callable
        Where progress lines go.
    client : distributed.Client, optional
        Run on this client (:func:`qcar.sim.study.cluster`); else a cluster for this case alone.

    Returns
    -------
    dict
        ``folder``, ``summary`` (:func:`qcar.sim.study.summary`), ``results`` (the arrays),
        ``run`` (computed/reused chunks, wall time, dashboard), ``worst`` (the saved runs, their
        ``recording`` relative to ``folder``).
    """
    s = spec(path, study_seed, duration_s)
    d = draws(case, n, study_seed)
    folder = study_folder(case, s, n, root)
    run = study.run_study(folder, s, d, chunk_size=chunk_size, n_workers=workers, scheduler=scheduler,
                          progress=progress, log=log, client=client)
    res = study.read_chunks(folder)
    names = [name for name, _ in s.roads]
    limit = roadtest.xtb38_limits()["continuous_force_N"]
    worst = []
    for i, j in study.worst_draws(res, n_worst):
        rec_folder = folder / "worst" / f"draw{i:06d}_{names[j]}"
        if not rec_folder.exists():
            study.record_draw(s, d[i], i, j, rec_folder)
        # relative to the study folder, whose name carries the code's hash: the results stay the same
        # wherever and with whatever build they are made
        worst.append({"draw": i, "road": names[j], "recording": rec_folder.relative_to(folder).as_posix(),
                      "parameters": dict(zip(uncertain.PARAMETERS, map(float, d[i]))),
                      "spectral_radius": float(res["spectral_radius"][i]),
                      "iso2631_weighted_rms_m_s2": float(res["iso2631_weighted_rms_m_s2"][i, j])})
    return {"folder": folder, "summary": study.summary(res, names, limit), "results": res, "run": run,
            "worst": worst, "roads": names, "duration_s": s.n_samples / s.sample_rate_Hz}


def published_nominal_radii() -> dict[str, float]:
    """Spectral radius of each published controller's sampled loop on its design's physical plant, at the nominal.

    Returns
    -------
    dict of str to float
        ``"mathematical"`` (Appendix A) and ``"tuned"`` (Appendix B): above 1 is unstable.
    """
    fs = float(results.params("road_test")["sample_rate_Hz"])
    out = {}
    for key in ("mathematical", "tuned"):
        p = roadtest.rig_params_of(models.DESIGNS[key].evaluation_plant())
        row = np.array([[float(getattr(p, k)) for k in uncertain.PARAMETERS]])
        out[key] = float(study.closed_loop_radius(row, models.DESIGNS[key].controller(), fs)[0])
    return out


def _in_box(box: uncertain.ParametricUncertainty, rows: np.ndarray) -> np.ndarray:
    """Which parameter rows lie in the box (``|δ| ≤ 1`` for every uncertain parameter)."""
    ok = np.ones(rows.shape[0], bool)
    for name, r in box.radii.items():
        k = uncertain.PARAMETERS.index(name)
        p0 = float(getattr(box.nominal, name))
        ok &= np.abs(rows[:, k] / p0 - 1.0) <= r * (1.0 + 1e-12) if r > 0 else rows[:, k] == p0
    return ok


def _delta(box: uncertain.ParametricUncertainty, row: np.ndarray) -> list[float]:
    return [float((row[uncertain.PARAMETERS.index(n)] / getattr(box.nominal, n) - 1.0) / r) if r > 0 else 0.0
            for n, r in box.radii.items()]


def worst_case_road(case: str, road: str, draws_done: np.ndarray, study_seed: int,
                    metric: str = "iso2631_weighted_rms_m_s2", study_values: np.ndarray | None = None,
                    n_check: int = 8) -> dict[str, Any]:
    """The worst value of ``metric`` over the case's box on one road, found by search and run on the MuJoCo rig.

    :func:`qcar.sim.study.worst_case` searches the box of
    :func:`qcar.repro.uncertainty.description` on the linear model (exact sensors,
    no saturation), started from every vertex, the nominal and the worst three of the
    study's draws that lie in the box.  The search is checked against the draws: its
    value must be at least that of the ``n_check`` worst draws in the box, simulated
    the same way (exact sensors).  Then the worst parameters, the nominal and the
    worst of those draws run the whole road on the MuJoCo rig (saturation and stroke
    stops, exact sensors): the rig confirms the worst case where it ranks the worst
    parameters above both.

    Parameters
    ----------
    case : str
        A key of :data:`CASES`.
    road : str
        One of the study's roads.
    draws_done : numpy.ndarray
        (n, 5) the study's draws [SI].
    study_seed : int
        The study's seed.
    metric : str
        One of :data:`qcar.sim.study.METRICS`.
    study_values : numpy.ndarray, optional
        (n,) the study's values of ``metric`` on this road (with its sensors), to pick the
        draws to check; None: all draws in the box are re-simulated.
    n_check : int
        How many of the worst draws in the box are re-simulated exactly.

    Returns
    -------
    dict
        ``linear`` (the search's value, nominal, δ, parameters, evaluations,
        ``local_optimum``, ``largest_in_box_draw`` and its index, ``beats_the_draws``,
        ``draws_checked``) and ``mujoco`` (the metric at the worst parameters, the nominal and
        the worst draw, ``force_saturated`` at the worst parameters, ``confirmed``).
    """
    box = uncertainty.description(CASES[case][0]).box
    full = spec("linear", study_seed)
    names = [n for n, _ in full.roads]
    j = names.index(road)
    lin = dataclasses.replace(full, roads=(full.roads[j],), sensors=SensorModel())
    inside = np.flatnonzero(_in_box(box, draws_done))
    if study_values is not None and inside.size > n_check:
        v = np.where(np.isfinite(study_values[inside]), study_values[inside], np.inf)
        inside = inside[np.sort(np.argsort(-v, kind="stable")[:n_check])]
    exact = study.linear_chunk(lin, draws_done[inside], 0) if inside.size else None
    vals = np.where(exact["stable"], exact[metric][:, 0], np.inf) if exact is not None else np.array([])
    order = np.argsort(-vals, kind="stable")[:3]
    wc = study.worst_case(lin, box, road=road, metric=metric,
                          starts=[_delta(box, draws_done[inside[i]]) for i in order])
    top = int(inside[order[0]]) if order.size else None
    rig_rows = [np.array([wc.parameters[k] for k in uncertain.PARAMETERS]),
                np.array([float(getattr(box.nominal, k)) for k in uncertain.PARAMETERS])]
    if top is not None:
        rig_rows.append(draws_done[top])
    rig_full = spec("mujoco", study_seed)
    one = dataclasses.replace(rig_full, roads=(rig_full.roads[j],), sensors=SensorModel())
    rig_res = study.mujoco_chunk(one, np.array(rig_rows), 0)
    rv = [float(x) if not d else math.inf for x, d in zip(rig_res[metric][:, 0], rig_res["diverged"][:, 0])]
    return {
        "linear": {"value": wc.value, "nominal": wc.nominal, "delta": wc.delta, "parameters": wc.parameters,
                   "evaluations": wc.evaluations, "local_optimum": wc.local_optimum,
                   "largest_in_box_draw": float(vals[order[0]]) if order.size else None,
                   "largest_in_box_draw_index": top, "draws_checked": int(inside.size),
                   "beats_the_draws": bool(not order.size or wc.value >= vals[order[0]])},
        "mujoco": {"worst": rv[0], "nominal": rv[1], "largest_in_box_draw": rv[2] if top is not None else None,
                   "force_saturated": bool(rig_res["force_saturated"][0, 0]),
                   "confirmed": bool(rv[0] > rv[1] and (top is None or rv[0] >= rv[2]))},
    }


def worst_cases(case: str, study_result: dict[str, Any], study_seed: int,
                metric: str = "iso2631_weighted_rms_m_s2", client: Any = None) -> dict[str, Any]:
    """:func:`worst_case_road` on every road of a study, one Dask task per road when a client is given.

    Parameters
    ----------
    case : str
        A key of :data:`CASES`.
    study_result : dict
        :func:`run_case`'s result for the case on the linear path (its ``results`` and ``roads``).
    study_seed : int
        The study's seed.
    metric : str
        One of :data:`qcar.sim.study.METRICS`.
    client : distributed.Client, optional
        Run the roads as tasks there; else one after the other here.

    Returns
    -------
    dict
        ``metric``, ``box_radii``, ``n_draws``, ``in_box_draws`` and ``roads`` (per road,
        :func:`worst_case_road`'s result).
    """
    res, names = study_result["results"], list(study_result["roads"])
    draws_done = np.asarray(res["params"], float)
    box = uncertainty.description(CASES[case][0]).box
    args = [(case, road, draws_done, study_seed, metric, np.asarray(res[metric], float)[:, j])
            for j, road in enumerate(names)]
    if client is not None:
        per_road = client.gather([client.submit(worst_case_road, *a, pure=False) for a in args])
    else:
        per_road = [worst_case_road(*a) for a in args]
    return {"metric": metric, "box_radii": dict(box.radii), "n_draws": int(draws_done.shape[0]),
            "in_box_draws": int(_in_box(box, draws_done).sum()), "roads": dict(zip(names, per_road))}
