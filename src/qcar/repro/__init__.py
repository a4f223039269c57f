"""The reproduction tooling: the pipeline's paths and result files, the claims ledger, the report, notebooks, figures.

Layer rule: on top of the library, it may import :mod:`qcar.science`,
:mod:`qcar.sim` and :mod:`qcar.hardware`, but not the application
(:mod:`qcar.cli`) (``tests/test_layers.py``).  Third-party packages only this
layer needs are the ``repro`` extra of ``pyproject.toml``; its modules import
them where they are used, so that the rest of qcar runs without them.

Modules
-------
``paths``        every path the project reads or writes, defined once
``results``      the pipeline's result files (deterministic JSON) and ``params.yaml``
``claims``       the claims ledger (``paper/claims.yaml`` -> ``results/claims.json``)
``standin``      the simulated stand-ins for the lab rig that the stages share
``datasource``   where a stage's "real system" data come from: a lab's recordings, else the MuJoCo rig
``plotting``     figure conventions: the ``agg`` backend and byte-stable PNGs
``notebooks``    executing and rendering the jupytext notebooks, reproducibly
``report``       the replication report (a package: sources, placeholders, markup, tables, figures,
                 blocks, document, pdf)
``mjcfdoc``      the README of the MuJoCo rig's files (parameter table, modifications)
``roadtests``    the road-test stages (Figs. 5.4-5.27): runs, overview grids, each figure's data
``panels``       one thesis figure of Figs. 5.4-5.27 drawn from its saved data
``series``       small deterministic CSV files of figure data (``dvc plots``)
``metrics``      the verdict counts and headline values for ``dvc metrics``
``pipeline``     ``dvc.yaml``'s deps from the stages' imports, its params from their recorded reads
``reads``        what a DVC stage reads from the transcription and ``params.yaml``, recorded as it runs
"""

__all__: list[str] = []

import os as _os

if _os.environ.get("DVC_STAGE"):
    # Inside a DVC stage: record what it reads, for its declared params (qcar.repro.reads).  The
    # transcription keeps what was read before this import, so the order of a script's imports is free.
    from qcar.repro import reads as _reads, results as _results

    # Outputs held first, so that they are put in place after the reads file is written at exit.
    _results.hold_outputs(_os.environ["DVC_STAGE"])
    _reads.record_stage(_os.environ["DVC_STAGE"])
