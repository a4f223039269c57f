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
claims   : the claims ledger (``paper/claims.yaml`` -> ``results/claims.json``)
"""

__version__ = "0.1.0"
