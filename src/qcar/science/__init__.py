"""The science layer: the thesis's models, interconnections, norms and H∞ synthesis, and the tools that check them.

Depends on nothing else in :mod:`qcar`.  Modules, one concept each:

``thesis``            the transcription of the thesis's numbers (``data/thesis.yaml``)
``precision``         printed entries as intervals, rounding sets, value ranges and verdicts over them
``printed_inputs``    the printed blocks of the transcription as rounding sets
``printed``           the printed designs' plant/controller members and their closed loops
``printed_formulas``  the thesis's formulas (Ch. 2, §5.1.2) evaluated as printed
``models``            §4.2 physical models and the Appendix A-C state-space models
``derivation``        §4.2's equations of motion re-derived, Chapter 2's formulas as printed
``consistency``       parameters, matrices and formulas of the thesis compared with each other
``plant``             generalized plant P: [w; u] -> [z; y] and the lower LFT (MATLAB ``lft``)
``norms``             H∞ norm (two independent methods) with a stability guard
``synthesis``         H∞ assumption checks, verified Riccati γ-iteration, regularisation, guarded SB10AD
``lmi``               H∞ synthesis by LMIs (cvxpy + Clarabel) with a pole region
``loworder``          static and first-order H∞ output feedback by direct search
``verify``            closed-loop verification: poles, stability, the norm by two methods
``hinf_problems``     published H∞ problems with their published results
``realisability``     whether a controller can run on the rig's sampled, quantised hardware
``frf``               frequency responses of single channels and fit figures of merit
``ident``             subspace identification (N4SID / PO-MOESP) and Table 4.2's figures of merit
``order``             model-order selection from the Hankel singular values
``transient``         damping ratio and natural frequency read off a step response
``iso2631``           ISO 2631-1 W_k comfort weighting and weighted RMS
"""

# Nothing is re-exported: import the submodules by name (``from qcar.science import norms``).
__all__: list[str] = []
