"""qcar: replication library for Belgütay (YTU, 2015), quarter-car H∞ control.

The package keeps the models, norms, interconnections and the claims ledger;
the thin per-figure scripts under ``analysis/`` call it.

Modules
-------
thesis   : the transcription of the thesis's numbers (``data/thesis.yaml``)
models   : §4.2 physical models and the Appendix A-C state-space models
plant    : generalized plant P: [w; u] -> [z; y] and the lower LFT (MATLAB ``lft``)
norms    : H∞ norm (two independent methods) with a stability guard
frf      : frequency responses and fit figures of merit
rig      : the MJCF rig generated from parameters, named accessors, linearization
experiment : experiment definition, linear and MuJoCo backends, the runner
catalog  : the thesis's experiments (sine test, step, sine sum, road test)
signals  : sines, steps, random sine sums, road profiles, ISO 8608 roads
recording: the on-disk recording format (CSV + JSON metadata, crash-safe)
fit      : grey-box least-squares fit of the sine test (Table 4.1)
transient: damping ratio and natural frequency read off a step response
cli      : ``python -m qcar``: run any experiment on any backend
synthesis: H∞ assumption checks, verified Riccati γ-iteration, regularisation, guarded SB10AD
lmi      : H∞ synthesis by LMIs (cvxpy + Clarabel) with a pole region
roadtest : the closed-loop road tests of §5.2-5.3 and the actuator figures
sweep    : stepped-sine measurement of a (closed-loop) frequency response and norm
iso2631  : ISO 2631-1 W_k comfort weighting and weighted RMS
loworder : static and first-order H∞ output feedback by direct search
ident    : subspace identification (N4SID / PO-MOESP) and Table 4.2's figures of merit
claims   : the claims ledger (``paper/claims.yaml`` -> ``results/claims.json``)
"""

__version__ = "0.1.0"

import os as _os

if _os.environ.get("DVC_STAGE"):
    # Inside a DVC stage: record what it reads, for its declared params (qcar.repro.reads).
    from qcar.repro import reads as _reads

    _reads.record_stage(_os.environ["DVC_STAGE"])
