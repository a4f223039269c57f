"""qcar: replication library for Belgütay (YTU, 2015), quarter-car H∞ control.

The library is four layers and an application on top.  A layer imports only
the layers listed before it (``tests/test_layers.py`` checks it, lazy imports
included), and nothing in the library imports the application:

``qcar.science``
    The thesis's science: its transcription, the models, the generalized plant,
    H∞ norms and synthesis, identification, what a printed number stands for.
    Imports no other part of qcar.
``qcar.sim``
    The simulated rig and the experiments run on it.  Imports ``science``.
``qcar.hardware``
    The adapter that runs the same experiments on a real rig, and its loopback
    emulator.  Imports ``science`` and ``sim``.
``qcar.repro``
    The reproduction tooling: the pipeline's paths and result files, the claims
    ledger, the report, the notebooks, the figures.  Imports the layers below.
    Its third-party needs beyond the core are the ``repro`` extra.
``qcar.cli`` (and ``qcar.__main__``)
    ``python -m qcar``: run any of the thesis's experiments on any backend.

The thin per-stage scripts under ``analysis/`` call the library.

Modules
-------
``qcar.science``:

science.thesis            read access to the transcription of the thesis (``data/thesis.yaml``)
science.precision         what a printed number stands for: rounding sets, ranges over them, verdicts
science.models            §4.2 physical models and the Appendix A-C state-space models
science.plant             generalized plant P: [w; u] -> [z; y] and the lower LFT (MATLAB ``lft``)
science.norms             H∞ norm (two independent methods) with a stability guard
science.verify            independent verification of a plant-controller pair
science.synthesis         H∞ assumption checks, verified Riccati γ-iteration, regularisation, guarded SB10AD
science.lmi               H∞ synthesis by LMIs (cvxpy + Clarabel) with a pole region
science.loworder          static and first-order H∞ output feedback by direct search
science.hinf_problems     published H∞ synthesis problems with their published results
science.printed           the thesis's printed designs (Appendices A-C) as rounding sets
science.printed_formulas  formulas of §2.1 and §5.1.2 evaluated as printed, beside their standard forms
science.printed_inputs    rounding sets of the other printed inputs, and ranges over them
science.ident             subspace identification (N4SID / PO-MOESP) and Table 4.2's figures of merit
science.order             model-order selection for the subspace identification
science.frf               frequency responses, transfer-function coefficients, fit figures of merit
science.transient         damping ratio and natural frequency read off a step response
science.iso2631           ISO 2631-1 W_k comfort weighting and weighted RMS
science.derivation        the §4.2 equations of motion re-derived, Chapter 2's formulas as printed
science.consistency       consistency checks between the thesis's parameters, matrices and formulas
science.realisability     whether a controller can be realised on a sampled rig (DAQ, sensor, actuator)
science.mu                the structured singular value: D/G-scaling upper bound (LMI, AB13MD), lower bound
science.uncertain         the physical model with real parametric uncertainty as an LFT
science.robust            robust stability margin and worst-case H∞ norm over a parameter box

``qcar.sim``:

sim.rig          the MuJoCo model of the rig, generated from parameters; named accessors, linearization
sim.experiment   the experiment definition, run unchanged on every backend
sim.controller   the discrete LTI controller closing an experiment's loop
sim.sensors      the simulated backends' sensor models (seeded noise, quantisation)
sim.backends     the backends an experiment runs on (linear model, MuJoCo rig), capabilities by type
sim.runner       running experiments on a backend, sample by sample or in blocks
sim.registry     the registries of experiments, controllers and backends
sim.catalog      the thesis's experiments (sine test, step, sine sum, road test)
sim.signals      sines, steps, random sine sums, road profiles, ISO 8608 roads
sim.recording    the on-disk recording format (CSV + JSON metadata, crash-safe)
sim.sweep        stepped-sine measurement of a (closed-loop) frequency response and norm
sim.fit          grey-box least-squares fit of the sine test (Table 4.1)
sim.roadtest     the closed-loop road tests of §5.2-5.3 and the actuator figures
sim.parallel     an ordered map over forked processes, bit-identical to the serial loop

``qcar.hardware``:

hardware.protocol     the versioned wire protocol (``PROTOCOL.md`` is its specification)
hardware.transport    the datagram link (UDP on loopback by default; in-memory for tests)
hardware.config       the rig configuration file (addresses, sample rate, safety, emulator)
hardware.safety       limits with margin, ramps, watchdog settings, dry run, emergency stop
hardware.controllers  controller files, validated before use
hardware.backend      the hardware backend: the experiments' Backend protocol over a transport
hardware.realtime     interpreter settings for a soft real-time loop, held while a run lasts
hardware.faults       deterministic fault injection for the emulator
hardware.emulator     the target side of the protocol with the MuJoCo rig behind it
hardware.conformance  a scripted host that checks any target against PROTOCOL.md

``qcar.repro``:

repro.paths        every path the project reads or writes, defined once
repro.results      the pipeline's result files (deterministic JSON) and ``params.yaml``
repro.claims       the claims ledger (``paper/claims.yaml`` -> ``results/claims.json``)
repro.standin      the simulated stand-ins for the lab rig that the stages share
repro.datasource   where a stage's "real system" data come from: a lab's recordings, else the MuJoCo rig
repro.plotting     figure conventions: the ``agg`` backend and byte-stable PNGs
repro.series       curves as deterministic CSV, the data behind the figures
repro.metrics      the pipeline's DVC metrics (``results/metrics.json``): verdict counts, headline values
repro.notebooks    executing and rendering the jupytext notebooks, reproducibly
repro.report       the replication report, ``paper/replication.md`` -> ``paper/replication.html``:
repro.report.sources       what the placeholders read (results, ledger, params, captions, versions)
repro.report.placeholders  the placeholder syntax, resolution of the inline kinds, number formatting
repro.report.markup        escaped HTML text and the table frame
repro.report.tables        the generated tables (claims ledger, verdict counts, versions)
repro.report.figures       figures palette-compressed and embedded, with the thesis's captions
repro.report.blocks        the block placeholders (tables and figures)
repro.report.document      template -> self-contained HTML page, and the file written
repro.report.article       the same template as a PDF article (Typst), ``paper/replication.pdf``
repro.mjcfdoc      the documentation of the MuJoCo rig's files (``mjcf/README.md``)
repro.roadtests    the road-test stages (Figs. 5.4-5.27): runs to results and figures
repro.panels       one thesis figure of Figs. 5.4-5.27 drawn from the data its stage saved
repro.pipeline     dvc.yaml's deps from imports and its params from the stages' recorded reads
repro.reads        what a DVC stage reads from the transcription and params.yaml, recorded as it runs
repro.uncertainty  what the data allow the rig to be: parameter uncertainty, sensors, force limit, with sources

The application:

cli        ``python -m qcar``: run any experiment on any backend, on the rig or its emulator
"""

__all__ = ["__version__"]

__version__ = "0.1.0"
