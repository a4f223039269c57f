"""The thesis's science: transcription, models, plant, H∞ norms and synthesis, identification.

Layer rule: imports no other part of qcar (``tests/test_layers.py``).

Modules
-------
``thesis``            read access to the transcription of the thesis (``data/thesis.yaml``)
``precision``         what a printed number stands for: rounding sets, ranges over them, verdicts
``models``            §4.2 physical models and the Appendix A-C state-space models
``plant``             generalized plant and closed loop (MATLAB ``hinfsyn``/``lft`` convention)
``norms``             H∞ norm (two independent methods) with a stability guard
``verify``            independent verification of a plant-controller pair
``synthesis``         H∞ assumption checks, verified Riccati γ-iteration, guarded SB10AD
``lmi``               H∞ synthesis by LMIs (cvxpy + Clarabel) with a pole region
``loworder``          static and first-order H∞ output feedback by direct search
``hinf_problems``     published H∞ synthesis problems with their published results
``printed``           the thesis's printed designs (Appendices A-C) as rounding sets
``printed_formulas``  formulas of §2.1 and §5.1.2 evaluated as printed, beside their standard forms
``printed_inputs``    rounding sets of the other printed inputs, and ranges over them
``ident``             subspace identification (N4SID / PO-MOESP) and Table 4.2's figures of merit
``order``             model-order selection for the subspace identification
``frf``               frequency responses, transfer-function coefficients, fit figures of merit
``transient``         damping ratio and natural frequency read off a step response
``iso2631``           ISO 2631-1 W_k comfort weighting and weighted RMS
``derivation``        the §4.2 equations of motion re-derived, Chapter 2's formulas as printed
``consistency``       consistency checks between the thesis's parameters, matrices and formulas
``realisability``     whether a controller can be realised on a sampled rig
"""

__all__: list[str] = []
