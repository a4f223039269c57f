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
                 blocks, document, article)
``mjcfdoc``      the README of the MuJoCo rig's files (parameter table, modifications)
``roadtests``    the road-test stages (Figs. 5.4-5.27): runs, overview grids, each figure's data
``panels``       one thesis figure of Figs. 5.4-5.27 drawn from its saved data
``series``       small deterministic CSV files of figure data (``dvc plots``)
``metrics``      the verdict counts and headline values for ``dvc metrics``
``pipeline``     ``dvc.yaml``'s deps from the stages' imports, its params from their recorded reads
``reads``        what a DVC stage reads from the transcription and ``params.yaml``, recorded as it runs
"""

__all__ = ["PINNED_KERNELS"]

import os as _os
import platform as _platform
import sys as _sys

#: CPU-dispatched numerical kernels a pipeline stage runs with.  OpenBLAS and numpy pick their kernels
#: by CPU at load time, and kernels differ in the last bits (FMA order, vector widths); a saturated or
#: diverging closed loop amplifies those bits into visibly different results, so the committed outputs
#: would then hold only on one CPU model.  Pinned to the AVX2 ("Haswell", x86-64-v3) level that every
#: current x86-64 server has, outputs are the same on Intel and AMD machines with or without AVX-512.
PINNED_KERNELS = {"OPENBLAS_CORETYPE": "Haswell", "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR"}

if (_os.environ.get("DVC_STAGE") and _platform.machine().lower() in ("x86_64", "amd64")
        and any(_os.environ.get(k) != v for k, v in PINNED_KERNELS.items())):
    # The kernels are chosen when the libraries load, which may have happened before this import: the
    # stage starts again in a fresh interpreter with the pinned environment (once: the check above).
    _sys.stdout.flush()
    _sys.stderr.flush()
    _os.execve(_sys.executable, [_sys.executable, *_sys.orig_argv[1:]], {**_os.environ, **PINNED_KERNELS})

if _os.environ.get("DVC_STAGE"):
    # Inside a DVC stage: record what it reads, for its declared params (qcar.repro.reads).  The
    # transcription keeps what was read before this import, so the order of a script's imports is free.
    from qcar.repro import reads as _reads, results as _results

    # Outputs held first, so that they are put in place after the reads file is written at exit.
    _results.hold_outputs(_os.environ["DVC_STAGE"])
    _reads.record_stage(_os.environ["DVC_STAGE"])
