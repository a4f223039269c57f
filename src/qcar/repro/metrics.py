"""The pipeline's DVC metrics: verdict counts and a few headline values, ``results/metrics.json``.

``dvc metrics show`` and ``dvc metrics diff`` read this file; every number in
it is copied from a stage's results (the claims ledger's counts, the H∞
norms of tab_5_hinf_norms, the damping ratio read off the fitted rig's step
in fig_4_5_transient_response), so an experiment that changes a parameter
shows here which verdicts and values moved.
"""

from __future__ import annotations

from typing import Any

from qcar.repro import paths, results

__all__ = ["METRICS_JSON", "DESIGNS", "headline_values", "build", "write"]

METRICS_JSON = paths.RESULTS / "metrics.json"

DESIGNS = ("mathematical", "tuned", "n4s4")


def headline_values() -> dict[str, Any]:
    """The headline values, read from the stages' results.

    Returns
    -------
    dict
        ``hinf_open_loop`` and ``hinf_closed_loop`` per design (the printed
        loop's road → body-acceleration norm; ``"inf"`` for an unstable loop)
        and ``zeta_fitted_rig_step`` (ζ of the step response of the rig fitted
        to Table 4.1).
    """
    hinf = results.read_json(paths.result("tab_5_hinf_norms"))["values"]
    step = results.read_json(paths.result("fig_4_5_transient_response"))["values"]
    return {"hinf_open_loop": {d: hinf[d]["open_loop"]["value"] for d in DESIGNS},
            "hinf_closed_loop": {d: hinf[d]["closed_loop_hinf"]["value"] for d in DESIGNS},
            "zeta_fitted_rig_step": step["fitted"]["zeta_from_response"]["value"]}


def build(ledger: dict[str, Any]) -> dict[str, Any]:
    """The metrics: the ledger's verdict counts and :func:`headline_values`.

    Parameters
    ----------
    ledger : dict
        The claims ledger (:func:`qcar.repro.claims.build`), with ``counts``
        (thesis claims) and ``check_counts`` (the replication's checks).

    Returns
    -------
    dict
        ``claims`` and ``checks`` (verdict → count, with ``total``) and ``values``.
    """
    return {"claims": {**ledger["counts"], "total": ledger["total"]},
            "checks": {**ledger["check_counts"], "total": ledger["total_checks"]},
            "values": headline_values()}


def write(ledger: dict[str, Any]) -> dict[str, Any]:
    """Write :func:`build`'s metrics to :data:`METRICS_JSON`.

    Parameters
    ----------
    ledger : dict
        The claims ledger.

    Returns
    -------
    dict
        The metrics written.
    """
    m = build(ledger)
    results.write_json(METRICS_JSON, m)
    return m
