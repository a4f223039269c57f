# The claims ledger.
#
# One entry per quantitative (or checkable) statement of the thesis.  Fields:
#   id, source, statement (our words), unit, kind (scalar | vector | polynomial
#   | boolean | interval | hardware)
#   thesis_ref:    key path into src/qcar/data/thesis.yaml (the transcription), or
#   thesis_result: key path into the stage's result, for values the thesis
#                  defines by a formula or a table that the stage evaluates
#   stage, result: the DVC stage and the key path into results/<stage>.json
#   tolerance:     {rel: r} and/or {abs: a}; an element is within tolerance when
#                  |reproduced - thesis| <= a + r |thesis|
#   tolerance_reason: why that tolerance
#   planned_in:    for claims no stage checks yet (verdict not_attempted)
#   note:          optional context; the stage adds the computed explanation
# No verdicts here: analysis/claims.py computes them into results/claims.json.

claims:

  # ---------------------------------------------------------------- §5.2 H∞ norms
  - id: hinf.mathematical.open_loop
    source: "§5.2.1, Appendix A"
    statement: "The mathematical model's road-to-body-acceleration H∞ norm is 11181."
    unit: "(m/s²)/m"
    kind: scalar
    thesis_ref: hinf_norms.mathematical.open_loop
    stage: tab_5_hinf_norms
    result: mathematical.open_loop
    tolerance: {rel: 1.0e-3}
    tolerance_reason: "matrices printed to 4 significant digits (half-unit rounding <= 5e-4 relative); 1e-3 allows a sensitivity of 2 of the peak to them"

  - id: hinf.mathematical.closed_loop
    source: "§5.2.1, Appendix A"
    statement: "With the Appendix A controller the road-to-acceleration H∞ norm drops to 2924."
    unit: "(m/s²)/m"
    kind: scalar
    thesis_ref: hinf_norms.mathematical.closed_loop
    stage: tab_5_hinf_norms
    result: mathematical.closed_loop_hinf
    tolerance: {rel: 1.0e-3}
    tolerance_reason: "as for the open-loop norm: printed matrices to 4 significant digits"

  - id: hinf.mathematical.closed_loop_peak_gain
    source: "§5.2.1, Appendix A"
    statement: "The printed closed loop's frequency-response peak (L∞ norm, what the thesis may have computed) is 2924."
    unit: "(m/s²)/m"
    kind: scalar
    thesis_ref: hinf_norms.mathematical.closed_loop
    stage: tab_5_hinf_norms
    result: mathematical.closed_loop_peak_gain
    tolerance: {rel: 1.0e-3}
    tolerance_reason: "printed matrices to 4 significant digits"

  - id: hinf.mathematical.closed_loop_stable
    source: "§5.2.1, Appendix A"
    statement: "The Appendix A controller stabilises the mathematical model (u = K y, as hinfsyn/lft)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.closed_loops_stable
    stage: tab_5_hinf_norms
    result: mathematical.closed_loop_stable
    note: "whether a controller within the printed rounding of Appendix matrices stabilises the loop is examined by issue 4"

  - id: hinf.tuned.open_loop
    source: "§5.2.2, Appendix B"
    statement: "The tuned model's road-to-body-acceleration H∞ norm is 18.7455."
    unit: "(m/s²)/m"
    kind: scalar
    thesis_ref: hinf_norms.tuned.open_loop
    stage: tab_5_hinf_norms
    result: tuned.open_loop
    tolerance: {rel: 1.0e-3}
    tolerance_reason: "Appendix B entries are exact short decimals (e.g. 1.35 = 27/20); 1e-3 covers the printed 6 digits and any rounding"

  - id: hinf.tuned.closed_loop
    source: "§5.2.2, Appendix B"
    statement: "With the Appendix B controller the road-to-acceleration H∞ norm drops to 8.4951."
    unit: "(m/s²)/m"
    kind: scalar
    thesis_ref: hinf_norms.tuned.closed_loop
    stage: tab_5_hinf_norms
    result: tuned.closed_loop_hinf
    tolerance: {rel: 1.0e-3}
    tolerance_reason: "controller printed to 4 significant digits"

  - id: hinf.tuned.closed_loop_peak_gain
    source: "§5.2.2, Appendix B"
    statement: "The printed tuned closed loop's frequency-response peak (L∞ norm) is 8.4951."
    unit: "(m/s²)/m"
    kind: scalar
    thesis_ref: hinf_norms.tuned.closed_loop
    stage: tab_5_hinf_norms
    result: tuned.closed_loop_peak_gain
    tolerance: {rel: 1.0e-3}
    tolerance_reason: "controller printed to 4 significant digits"

  - id: hinf.tuned.closed_loop_stable
    source: "§5.2.2, Appendix B"
    statement: "The Appendix B controller stabilises the tuned model (u = K y)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.closed_loops_stable
    stage: tab_5_hinf_norms
    result: tuned.closed_loop_stable
    note: "whether a controller within the printed rounding of Appendix matrices stabilises the loop is examined by issue 4"

  - id: hinf.n4s4.open_loop
    source: "§5.2.3, Appendix C"
    statement: "The N4S4 model's road-to-acceleration H∞ norm is 38.9257."
    unit: "(accelerometer units)/(road units)"
    kind: scalar
    thesis_ref: hinf_norms.n4s4.open_loop
    stage: tab_5_hinf_norms
    result: n4s4.open_loop
    tolerance: {rel: 1.0e-3}
    tolerance_reason: "matrices printed to 4 significant digits"

  - id: hinf.n4s4.closed_loop
    source: "§5.2.3, Appendix C"
    statement: "With the Appendix C controller the N4S4 road-to-acceleration H∞ norm drops to 18.6001 (evaluated on the unfiltered model, the output the open-loop 38.9257 refers to)."
    unit: "(accelerometer units)/(road units)"
    kind: scalar
    thesis_ref: hinf_norms.n4s4.closed_loop
    stage: tab_5_hinf_norms
    result: n4s4.closed_loop_hinf
    tolerance: {rel: 1.0e-3}
    tolerance_reason: "controller printed to 4 decimals (6-7 significant digits)"

  - id: hinf.n4s4.closed_loop_stable
    source: "§5.2.3, Appendix C"
    statement: "The Appendix C controller stabilises the N4S4 model (u = K y)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.closed_loops_stable
    stage: tab_5_hinf_norms
    result: n4s4.closed_loop_stable

  - id: n4s4.pole_region
    source: "§5.2.3"
    statement: "All closed-loop poles of the N4S4 design lie in Re λ < -2, |λ| < 150."
    unit: "-"
    kind: boolean
    thesis_ref: statements.n4s4_poles_in_region
    stage: tab_5_hinf_norms
    result: n4s4.closed_loop_design_plant.in_region

  - id: n4s4.closed_loop_order
    source: "§6.2"
    statement: "The N4S4 closed loop (filtered plant with its controller) is of twelfth order."
    unit: "states"
    kind: scalar
    thesis_ref: n4s4_design.closed_loop_order
    stage: tab_5_hinf_norms
    result: n4s4.closed_loop_design_plant.order
    tolerance: {abs: 0}
    tolerance_reason: "an integer"

  - id: n4s4.controller_order
    source: "§6.2"
    statement: "The N4S4 controller is of sixth order."
    unit: "states"
    kind: scalar
    thesis_ref: n4s4_design.controller_order
    stage: tab_5_hinf_norms
    result: n4s4.controller_order
    tolerance: {abs: 0}
    tolerance_reason: "an integer"

  - id: n4s4.filtered_plant_order
    source: "§6.1"
    statement: "Adding the second-order filter makes the N4S4 plant sixth order."
    unit: "states"
    kind: scalar
    thesis_ref: n4s4_design.filtered_plant_order
    stage: tab_5_hinf_norms
    result: n4s4.design_plant_order
    tolerance: {abs: 0}
    tolerance_reason: "an integer"

  - id: hinf.real_system.open_loop
    source: "§5.3"
    statement: "On the real rig the open-loop H∞ norm of the acceleration performance output is 0.72."
    unit: "as measured on the rig"
    kind: hardware
    thesis_ref: hinf_norms.real_system.open_loop
    stage: fig_5_22_to_5_27_real_system
    result: open_loop_measured
    note: "surrogate shown: stepped-sine sweep on the MuJoCo rig fitted to Table 4.1, in m/s² per m (the thesis's units are those of its DAQ); hardware via issue 6"

  - id: hinf.real_system.closed_loop
    source: "§5.3"
    statement: "On the real rig the N4S4 controller reduces that norm to 0.33."
    unit: "as measured on the rig"
    kind: hardware
    thesis_ref: hinf_norms.real_system.closed_loop
    stage: fig_5_22_to_5_27_real_system
    result: closed_loop_measured
    note: "surrogate shown: the same sweep with an H∞ controller designed for the fitted rig (the N4S4 controller's units are unknown); hardware via issue 6"

  # ---------------------------------------------------------------- §5.2.3 filter
  - id: filter.band
    source: "§5.2.3, Appendix C"
    statement: "The performance filter is a band-pass for 4-8 Hz (half-power band of the filter reconstructed from Appendix C)."
    unit: "Hz"
    kind: vector
    thesis_ref: n4s4_design.filter_band_Hz
    stage: app_c_filter
    result: half_power_band_Hz
    tolerance: {abs: 0.5}
    tolerance_reason: "the band is stated to the nearest hertz"

  - id: filter.order
    source: "§5.2.3, §6.1"
    statement: "The filter is second order."
    unit: "states"
    kind: scalar
    thesis_ref: n4s4_design.filter_order
    stage: app_c_filter
    result: order
    tolerance: {abs: 0}
    tolerance_reason: "an integer"

  # ---------------------------------------------------------------- models: Appendix B vs §4.3.2
  - id: appendix_b.A_from_parameters
    source: "Appendix B vs §4.3.2 and eq. 4.24"
    statement: "Appendix B's A is eq. 4.24 with the tuned parameters of §4.3.2."
    unit: "SI (1/s², 1/s)"
    kind: vector
    thesis_ref: appendix_b.plant.A
    stage: app_ab_model_consistency
    result: appendix_b_vs_params.A
    tolerance: {abs: 5.0e-5}
    tolerance_reason: "Appendix B prints four decimals"

  - id: appendix_b.B_from_parameters
    source: "Appendix B vs §4.3.2 and eq. 4.24"
    statement: "Appendix B's B is eq. 4.24 with the tuned parameters of §4.3.2."
    unit: "SI"
    kind: vector
    thesis_ref: appendix_b.plant.B
    stage: app_ab_model_consistency
    result: appendix_b_vs_params.B
    tolerance: {abs: 5.0e-5}
    tolerance_reason: "Appendix B prints four decimals"

  - id: appendix_b.C_from_parameters
    source: "Appendix B vs §4.3.2 and eq. 4.38-4.39"
    statement: "Appendix B's C is eq. 4.38-4.39 with the tuned parameters of §4.3.2."
    unit: "SI"
    kind: vector
    thesis_ref: appendix_b.plant.C
    stage: app_ab_model_consistency
    result: appendix_b_vs_params.C
    tolerance: {abs: 5.0e-5}
    tolerance_reason: "Appendix B prints four decimals"

  - id: appendix_b.D_from_parameters
    source: "Appendix B vs eq. 4.25 and Newton's law"
    statement: "Appendix B's D equals the physical feed-through of the active model (F/m_s reaches the accelerometer)."
    unit: "SI"
    kind: vector
    thesis_ref: appendix_b.plant.D
    stage: app_ab_model_consistency
    result: appendix_b_vs_params.D
    tolerance: {abs: 5.0e-5}
    tolerance_reason: "Appendix B prints four decimals"

  - id: damping.appendix_b
    source: "§4.3.2 vs Appendix B"
    statement: "The tuned damping constant is c = 20 N s/m (as implied by Appendix B's matrices)."
    unit: "N s/m"
    kind: scalar
    thesis_ref: tuned_parameters.c_N_s_m
    stage: app_ab_model_consistency
    result: damping.appendix_b
    tolerance: {abs: 0.5}
    tolerance_reason: "c is stated as an integer"

  - id: damping.eq_4_46
    source: "§4.3.2 vs eq. 4.46-4.49"
    statement: "The tuned damping constant is c = 20 N s/m (as implied by the denominator of eq. 4.46-4.49)."
    unit: "N s/m"
    kind: scalar
    thesis_ref: tuned_parameters.c_N_s_m
    stage: app_ab_model_consistency
    result: damping.eq_4_46_s3
    tolerance: {abs: 0.5}
    tolerance_reason: "c is stated as an integer"

  # ---------------------------------------------------------------- models: Appendix A, C internal
  - id: appendix_a.Bu_consistent
    source: "Appendix A vs eq. 4.24"
    statement: "Appendix A's B_u is [0, 0, 1/m_s, -1/m_u] for the masses its A implies."
    unit: "1/kg"
    kind: vector
    thesis_ref: appendix_a.plant.Bu
    stage: app_ab_model_consistency
    result: appendix_a.Bu_implied
    tolerance: {abs: 0.5}
    tolerance_reason: "B_u is printed without decimals ('1', '-0')"

  - id: appendix_a.C1_consistent
    source: "Appendix A vs eq. 4.38"
    statement: "Appendix A's C_1 is the body-acceleration row of its A (eq. 4.38)."
    unit: "SI"
    kind: vector
    thesis_ref: appendix_a.plant.C1
    stage: app_ab_model_consistency
    result: appendix_a.C1_from_A
    tolerance: {abs: 0.5}
    tolerance_reason: "C_1 is printed as integers"

  - id: appendix_a.Bw_consistent
    source: "Appendix A vs eq. 4.24"
    statement: "Appendix A's B_w equals k_t/m_u as implied by its A."
    unit: "1/s²"
    kind: vector
    thesis_ref: appendix_a.plant.Bw
    stage: app_ab_model_consistency
    result: appendix_a.Bw_from_A
    tolerance: {abs: 0.1}
    tolerance_reason: "A is printed to one decimal (333.3, 2333.3): the difference carries ±0.1"

  - id: appendix_c.filtered_contains_n4s4
    source: "Appendix C"
    statement: "The filtered plant's first four states are the N4S4 model unchanged."
    unit: "1/s"
    kind: vector
    thesis_ref: appendix_c.n4s4.A
    stage: app_ab_model_consistency
    result: appendix_c.n4s4_block_of_filtered
    tolerance: {abs: 0}
    tolerance_reason: "the same printed numbers"

  # ---------------------------------------------------------------- Chapter 2 formulas
  - id: eq_2_27.first_natural_frequency
    source: "§2.1.4, eq. 2.27"
    statement: "Eq. 2.27 gives the first natural frequency of the quarter car (tuned parameters)."
    unit: "rad/s"
    kind: scalar
    thesis_result: natural_frequencies.eq_2_27_as_printed
    stage: app_ab_model_consistency
    result: natural_frequencies.eigen_wn1_rad_s
    tolerance: {rel: 1.0e-9}
    tolerance_reason: "a closed-form formula and an eigenvalue solver agree to round-off"

  - id: eq_2_28.second_natural_frequency
    source: "§2.1.4, eq. 2.28"
    statement: "Eq. 2.28 gives the second natural frequency of the quarter car (tuned parameters)."
    unit: "rad/s"
    kind: scalar
    thesis_result: natural_frequencies.eq_2_28_as_printed
    stage: app_ab_model_consistency
    result: natural_frequencies.eigen_wn2_rad_s
    tolerance: {rel: 1.0e-9}
    tolerance_reason: "a closed-form formula and an eigenvalue solver agree to round-off"

  - id: damping_ratio.tuned_model
    source: "§4.3.1"
    statement: "The response to a road step is underdamped with damping ratio much closer to 1 than to 0 (here: the tuned model's dominant mode has 0.5 < ζ < 1)."
    unit: "-"
    kind: interval
    thesis_ref: statements.step_response_damping_ratio
    stage: app_ab_model_consistency
    result: damping_ratios.appendix_b_slowest_mode_zeta

  - id: damping_ratio.measured_step
    source: "§4.3.1, Fig. 4.5"
    statement: "The measured road-step response of the rig is underdamped with ζ much closer to 1."
    unit: "-"
    kind: hardware
    thesis_ref: statements.step_response_damping_ratio
    stage: fig_4_5_transient_response
    result: tuned.zeta_from_response
    note: "surrogate shown: ζ read off the step on the MuJoCo rig with the §4.3.2 tuned parameters"

  - id: damping_ratio.fitted_to_table_4_1
    source: "§4.3.1, Fig. 4.5, Table 4.1"
    statement: "The rig described by the thesis's own sine-test data (the model fitted to Table 4.1) has a step response with ζ much closer to 1 (here 0.5 < ζ < 1), read off a simulated step."
    unit: "-"
    kind: interval
    thesis_ref: statements.step_response_damping_ratio
    stage: fig_4_5_transient_response
    result: fitted.zeta_from_response

  # ---------------------------------------------------------------- eq. 4.46-4.49
  - id: eq_4_46.denominator
    source: "eq. 4.46-4.49 vs Appendix B"
    statement: "The common denominator of eq. 4.46-4.49 is the tuned model's characteristic polynomial."
    unit: "SI"
    kind: polynomial
    thesis_ref: transfer_functions.denominator.value
    stage: eq_4_46_transfer_functions
    result: appendix_b_denominator
    tolerance: {rel: 1.0e-3}
    tolerance_reason: "the coefficients are short exact decimals; 1e-3 allows a rounded last digit"

  - id: eq_4_46.TF11
    source: "eq. 4.46 vs Appendix B"
    statement: "Eq. 4.46 is the tuned model's road → suspension deflection numerator."
    unit: "SI"
    kind: polynomial
    thesis_ref: transfer_functions.TF11.numerator
    stage: eq_4_46_transfer_functions
    result: tf.TF11.numerator_appendix_b
    tolerance: {rel: 1.0e-3, abs: 1.0e-9}
    tolerance_reason: "short exact decimals; abs for the structural zeros"

  - id: eq_4_47.TF21
    source: "eq. 4.47 vs Appendix B"
    statement: "Eq. 4.47 is the tuned model's force → suspension deflection numerator."
    unit: "SI"
    kind: polynomial
    thesis_ref: transfer_functions.TF21.numerator
    stage: eq_4_46_transfer_functions
    result: tf.TF21.numerator_appendix_b
    tolerance: {rel: 1.0e-3, abs: 1.0e-9}
    tolerance_reason: "short exact decimals; abs for the structural zeros"

  - id: eq_4_48.TF12
    source: "eq. 4.48 vs Appendix B"
    statement: "Eq. 4.48 is the tuned model's road → body acceleration numerator."
    unit: "SI"
    kind: polynomial
    thesis_ref: transfer_functions.TF12.numerator
    stage: eq_4_46_transfer_functions
    result: tf.TF12.numerator_appendix_b
    tolerance: {rel: 1.0e-3, abs: 1.0e-9}
    tolerance_reason: "short exact decimals; abs for the structural zeros"

  - id: eq_4_49.TF22
    source: "eq. 4.49 vs Appendix B"
    statement: "Eq. 4.49 is the tuned model's force → body acceleration numerator (strictly proper part, D = 0 as in Appendix B)."
    unit: "SI"
    kind: polynomial
    thesis_ref: transfer_functions.TF22.numerator
    stage: eq_4_46_transfer_functions
    result: tf.TF22.numerator_appendix_b
    tolerance: {rel: 1.0e-3, abs: 1.0e-9}
    tolerance_reason: "short exact decimals; abs for the structural zeros"

  # ---------------------------------------------------------------- Table 4.1 / Fig. 4.6
  - id: table_4_1.count
    source: "§4.3.2, Table 4.1"
    statement: "The sine test covers forty-eight frequencies."
    unit: "frequencies"
    kind: scalar
    thesis_ref: sine_test.n_frequencies
    stage: fig_4_6_sine_test
    result: measured.n_frequencies
    tolerance: {abs: 0}
    tolerance_reason: "an integer"

  - id: table_4_1.measured
    source: "Table 4.1"
    statement: "The measured transmissibility ratios ||x_s||/||x_r|| of the sine test."
    unit: "-"
    kind: hardware
    thesis_ref: sine_test.table_4_1.ratio
    stage: fig_4_6_sine_test_rig
    result: tuned.ratio_mean
    note: "surrogate shown: the same sine test on the MuJoCo rig with the §4.3.2 tuned parameters; real data need the hardware adapter (issue 6)"

  - id: table_4_1.rig_tuned
    source: "§4.3.2, Table 4.1, Fig. 4.6"
    statement: "The §4.3.2 tuned model, put through the thesis's sine test (5 × 9 s per frequency, ratio of 2-norms) on the MuJoCo rig, gives the ratios of Table 4.1."
    unit: "-"
    kind: vector
    thesis_ref: sine_test.table_4_1.ratio
    stage: fig_4_6_sine_test_rig
    result: tuned.ratio_mean
    tolerance: {rel: 0.1}
    tolerance_reason: "a model is taken as consistent with a measured ratio within 10 % (fixed before the run; the thesis gives no spread)"

  - id: table_4_1.rig_fitted
    source: "§4.3.2, Table 4.1"
    statement: "A two-mass model of the §4.2 structure, fitted to Table 4.1 (masses of §4.3.2, k_s, k_t, c by least squares) and put through the same sine test on the MuJoCo rig, gives the ratios of Table 4.1."
    unit: "-"
    kind: vector
    thesis_ref: sine_test.table_4_1.ratio
    stage: fig_4_6_sine_test_rig
    result: fitted.ratio_mean
    tolerance: {rel: 0.1}
    tolerance_reason: "as table_4_1.rig_tuned: 10 %, fixed before the run"

  - id: table_4_1.tuned_fits_better
    source: "§4.3.2, Fig. 4.6-4.9"
    statement: "The tuned model fits the sine-test data better than the mathematical model (by normalised fit and by rms log error)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.tuned_fits_better_than_mathematical
    stage: fig_4_6_sine_test
    result: tuned_fits_better_than_mathematical

  - id: table_4_1.tuned_resonance
    source: "§4.3.2, Table 4.1"
    statement: "The tuned model's transmissibility peak sits at the measured resonance of Table 4.1."
    unit: "rad/s"
    kind: scalar
    thesis_result: measured.resonance_rad_s
    stage: fig_4_6_sine_test
    result: tuned.peak_rad_s
    tolerance: {abs: 1.0}
    tolerance_reason: "Table 4.1 samples every 1 rad/s around its resonance"

  # ---------------------------------------------------------------- Table 4.2 (rig data)
  - id: table_4_2.mathematical.acceleration
    source: "Table 4.2"
    statement: "Average absolute error of the mathematical model, body acceleration, against the rig."
    unit: "m/s²"
    kind: hardware
    thesis_ref: table_4_2.mathematical.body_acceleration
    stage: fig_4_3_to_4_15_model_comparison
    result: mathematical.acceleration
    note: "surrogate shown: mean |error| on a validation record of the MuJoCo rig fitted to Table 4.1"

  - id: table_4_2.mathematical.deflection
    source: "Table 4.2"
    statement: "Average absolute error of the mathematical model, suspension deflection, against the rig."
    unit: "rig units (not stated)"
    kind: hardware
    thesis_ref: table_4_2.mathematical.suspension_deflection
    stage: fig_4_3_to_4_15_model_comparison
    result: mathematical.deflection
    note: "surrogate shown: mean |error| on a validation record of the MuJoCo rig fitted to Table 4.1"

  - id: table_4_2.tuned.acceleration
    source: "Table 4.2"
    statement: "Average absolute error of the tuned model, body acceleration, against the rig."
    unit: "m/s²"
    kind: hardware
    thesis_ref: table_4_2.tuned.body_acceleration
    stage: fig_4_3_to_4_15_model_comparison
    result: tuned.acceleration
    note: "surrogate shown: mean |error| on a validation record of the MuJoCo rig fitted to Table 4.1"

  - id: table_4_2.tuned.deflection
    source: "Table 4.2"
    statement: "Average absolute error of the tuned model, suspension deflection, against the rig."
    unit: "rig units (not stated)"
    kind: hardware
    thesis_ref: table_4_2.tuned.suspension_deflection
    stage: fig_4_3_to_4_15_model_comparison
    result: tuned.deflection
    note: "surrogate shown: mean |error| on a validation record of the MuJoCo rig fitted to Table 4.1"

  - id: table_4_2.n4s4.acceleration
    source: "Table 4.2, §4.4"
    statement: "Average absolute error of the N4S4 model, body acceleration, against the rig."
    unit: "m/s²"
    kind: hardware
    thesis_ref: table_4_2.n4s4.body_acceleration
    stage: fig_4_3_to_4_15_model_comparison
    result: n4s4_reidentified.acceleration
    note: "surrogate shown: mean |error| on a validation record of the MuJoCo rig fitted to Table 4.1; the model is the N4S4 re-identified from the rig, not Appendix C (whose units are not SI)"

  - id: table_4_2.n4s4.deflection
    source: "Table 4.2, §4.4"
    statement: "Average absolute error of the N4S4 model, suspension deflection, against the rig."
    unit: "rig units (not stated)"
    kind: hardware
    thesis_ref: table_4_2.n4s4.suspension_deflection
    stage: fig_4_3_to_4_15_model_comparison
    result: n4s4_reidentified.deflection
    note: "surrogate shown: mean |error| on a validation record of the MuJoCo rig fitted to Table 4.1; the model is the N4S4 re-identified from the rig, not Appendix C (whose units are not SI)"

  # ---------------------------------------------------------------- later issues
  - id: actuator.mathematical_controller_exceeds
    source: "§5.2.1, Abstract"
    statement: "The mathematical model's controller demands more than the XTB38 can deliver on the road profiles."
    unit: "-"
    kind: boolean
    thesis_ref: statements.mathematical_controller_exceeds_actuator_limits
    stage: fig_5_4_to_5_9_mathematical
    result: published_exceeds_continuous_force
    note: "the published Appendix A loop is unstable, so the demanded force grows without bound (see published_peak_force)"

  - id: actuator.tuned_controller_within
    source: "§5.2.2 (contradicted by the Abstract)"
    statement: "The tuned model's controller stays within the actuator's saturation limits."
    unit: "-"
    kind: boolean
    thesis_ref: statements.tuned_controller_within_actuator_limits
    stage: fig_5_10_to_5_15_tuned
    result: published_within_continuous_force
    note: "the Appendix B loop has an unstable pole (+0.231) that 20 s of road barely excites"

  - id: actuator.n4s4_controller_within
    source: "§5.2.3, Abstract"
    statement: "The N4S4 controller stays within the actuator's force limits."
    unit: "-"
    kind: boolean
    thesis_ref: statements.n4s4_controller_within_actuator_limits
    stage: fig_5_16_to_5_21_n4s4
    result: published_within_continuous_force
    note: "the N4S4 model's input is in the identification data's units, which the thesis does not state; compared with 137 as if N"

  - id: road_profiles.amplitude
    source: "§5.2, Fig. 5.3"
    statement: "The two 20-sine road profiles reach 4-5 cm of road displacement."
    unit: "m"
    kind: interval
    thesis_ref: road_profiles.amplitude_m
    stage: fig_5_3_road_profiles
    result: peak_m_smallest

  # ---------------------------------------------------------------- §5.2 re-synthesised
  - id: synthesis.mathematical.optimal_gamma
    source: "§5.2.1, Appendix A"
    statement: "The closed-loop norm 2924 of §5.2.1 is the optimal H∞ level of the Appendix A plant (road → body acceleration, y = deflection), as hinfsyn's γ-iteration reports it."
    unit: "m/s² per m"
    kind: scalar
    thesis_ref: hinf_norms.mathematical.closed_loop
    stage: tab_5_synthesis
    result: mathematical.optimal_gamma
    tolerance: {rel: 0.01}
    tolerance_reason: "hinfsyn's γ bisection stops within its relative tolerance TOLGAM, whose default is 0.01 in the Robust Control Toolbox documentation as we know it (not checked here against the 2015 release; the thesis does not state the setting)"

  - id: synthesis.tuned.optimal_gamma
    source: "§5.2.2, Appendix B"
    statement: "The closed-loop norm 8.4951 of §5.2.2 is the optimal H∞ level of the Appendix B plant, as hinfsyn's γ-iteration reports it."
    unit: "m/s² per m"
    kind: scalar
    thesis_ref: hinf_norms.tuned.closed_loop
    stage: tab_5_synthesis
    result: tuned.optimal_gamma
    tolerance: {rel: 0.01}
    tolerance_reason: "as synthesis.mathematical.optimal_gamma (TOLGAM default 0.01)"

  - id: synthesis.n4s4.region_design_norm
    source: "§5.2.3, Appendix C"
    statement: "An H∞ design on the filtered N4S4 plant with the §5.2.3 pole region (Re λ < -2, |λ| < 150) brings the unfiltered road → acceleration norm to 18.6001."
    unit: "(N4S4 units)"
    kind: scalar
    thesis_ref: hinf_norms.n4s4.closed_loop
    stage: tab_5_synthesis
    result: n4s4.region_design.unfiltered_closed_loop_norm
    tolerance: {rel: 0.01}
    tolerance_reason: "as the other synthesis claims; the thesis's weights and γ bounds are not known, so this compares one reasonable design"

  - id: synthesis.n4s4.region_met
    source: "§5.2.3"
    statement: "An H∞ controller for the filtered N4S4 plant can place the closed-loop poles left of -2 inside a radius of 150."
    unit: "-"
    kind: boolean
    thesis_ref: statements.n4s4_poles_in_region
    stage: tab_5_synthesis
    result: n4s4.region_design.in_region

  - id: future_work.low_order_sacrifice
    source: "§6.2"
    statement: "A low-order output-feedback controller costs little H∞ performance (here: static or first-order within 5 % of the full-order multi-objective design, on the rig fitted to Table 4.1)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.low_order_small_sacrifice
    stage: tab_6_2_controller_comparison
    result: low_order_sacrifice

  # ---------------------------------------------------------------- the replication's own checks
  - id: replication.mjcf_linearization
    source: "replication (issue 3): MJCF rig vs the §4.2 state-space model"
    statement: "The MuJoCo rig, linearized by central differences of mj_forward, has the A, B, C, D of the §4.2 model built from the same parameters (max relative mismatch <= 1e-6)."
    unit: "-"
    kind: scalar
    thesis_result: linearization.expected_mismatch
    stage: mjcf_quarter_car
    result: linearization.max_mismatch
    tolerance: {abs: 1.0e-6}
    tolerance_reason: "acceptance bound of the replication (issue 3); central differences of a linear model are exact to round-off"

  - id: replication.mjcf_time_domain
    source: "replication (issue 3): MJCF rig vs the exact discretisation"
    statement: "A two-input sine-sum run on the MuJoCo rig (RK4) equals the exact zero-order-hold discretisation of the §4.2 model (max error relative to each signal's peak <= 1e-6)."
    unit: "-"
    kind: scalar
    thesis_result: time_domain.expected_error
    stage: mjcf_quarter_car
    result: time_domain.max_relative_error
    tolerance: {abs: 1.0e-6}
    tolerance_reason: "the replication's acceptance bound; the stage also checks the tighter bound N (ρh)^5/5! derived from the dynamics"

  - id: replication.n4sid_poles
    source: "replication (issue 5): N4SID on data with known truth"
    statement: "The project's N4SID, run on the §4.4 sine-sum experiment on the MuJoCo rig (noise and quantisation on, decimated to 500 Hz), recovers the rig's four poles within 5 %."
    unit: "-"
    kind: scalar
    thesis_result: n4sid.expected_pole_error
    stage: fig_4_3_to_4_15_model_comparison
    result: n4sid.max_relative_pole_error
    tolerance: {abs: 0.05}
    tolerance_reason: "noisy, quantised, finite data (params.yaml sensors): a few per cent is what a 4th-order subspace fit can resolve"

  - id: replication.n4sid_frequency_response
    source: "replication (issue 5): N4SID on data with known truth"
    statement: "Over the excited band (1-150 rad/s), the N4SID model's two-input, two-output frequency response is within 1 % of the rig's peak gain, comparing both as sampled systems."
    unit: "-"
    kind: scalar
    thesis_result: n4sid.expected_pole_error
    stage: fig_4_3_to_4_15_model_comparison
    result: n4sid.sampled_band_error.relative
    tolerance: {abs: 0.01}
    tolerance_reason: "the replication's acceptance bound for a model used in H∞ design; the noise-free known-truth test (tests/test_ident.py) reaches 1e-2 with margin, and the continuous-time comparison is not used because the decimated data obey no hold at 500 Hz"

  - id: replication.output_error_poles
    source: "replication (issue 5): output-error refinement after N4SID (what pem does in the thesis's toolbox)"
    statement: "Refining the N4SID model by output error on the same identification record recovers the rig's four poles within 0.5 %."
    unit: "-"
    kind: scalar
    thesis_result: output_error.expected_pole_error
    stage: fig_4_3_to_4_15_model_comparison
    result: output_error.max_relative_pole_error
    tolerance: {abs: 0.005}
    tolerance_reason: "with white measurement noise the output-error fit is the maximum-likelihood estimate; the known-truth test (tests/test_ident.py) bounds its pole error by 2e-3 at five times this stage's noise"

  - id: table_4_2.ranking
    source: "Table 4.2, §4.4"
    statement: "The N4S4 model fits the rig better than the tuned model, and the tuned better than the mathematical one, for both outputs (mean absolute error)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.table_4_2_ranking
    stage: fig_4_3_to_4_15_model_comparison
    result: ranking_as_table_4_2
    note: "on the MuJoCo surrogate of the rig, with the N4S4 re-identified from it"

  - id: replication.riccati_lmi_agreement
    source: "replication (issue 4): two synthesis methods"
    statement: "On the regularised (well-posed) plants, the optimal γ of the project's Riccati γ-iteration and of the LMI synthesis agree within 1 %."
    unit: "-"
    kind: scalar
    thesis_result: riccati_lmi_expected_difference
    stage: tab_5_synthesis
    result: riccati_lmi_max_rel_difference
    tolerance: {abs: 0.01}
    tolerance_reason: "the acceptance bound of issue 4"

  # ---------------------------------------------------------------- Chapter 2 and §4.2 formulas (issue 7)
  - id: eq_2_13.damping_ratio
    source: "§2.1.3, eq. 2.13 (vs eq. 2.9-2.11)"
    statement: "Eq. 2.13, ζ_s = c_s/sqrt(m_s k_s), is the damping ratio of the body on its suspension (§4.3.2 values m_s = 20, k_s = 100, c = 20)."
    unit: "-"
    kind: scalar
    thesis_result: damping_ratio.eq_2_13_tuned
    stage: eq_2_13_to_4_40_formulas
    result: damping_ratio.oscillator_eigen_zeta
    tolerance: {rel: 1.0e-9}
    tolerance_reason: "a closed-form formula and an eigenvalue solver agree to round-off"

  - id: eq_2_27.appendix_a_first_natural_frequency
    source: "§2.1.4, eq. 2.27, with Appendix A"
    statement: "Eq. 2.27 gives the first natural frequency of the mathematical model (Appendix A ratios, where k_s != k_t)."
    unit: "rad/s"
    kind: scalar
    thesis_result: natural_frequencies_appendix_a.eq_2_27_as_printed
    stage: eq_2_13_to_4_40_formulas
    result: natural_frequencies_appendix_a.eigen_wn1_rad_s
    tolerance: {rel: 1.0e-3}
    tolerance_reason: "Appendix A's A is printed to 4 significant digits"

  - id: eq_2_28.appendix_a_second_natural_frequency
    source: "§2.1.4, eq. 2.28, with Appendix A"
    statement: "Eq. 2.28 gives the second natural frequency of the mathematical model (Appendix A ratios, where k_s != k_t)."
    unit: "rad/s"
    kind: scalar
    thesis_result: natural_frequencies_appendix_a.eq_2_28_as_printed
    stage: eq_2_13_to_4_40_formulas
    result: natural_frequencies_appendix_a.eigen_wn2_rad_s
    tolerance: {rel: 1.0e-3}
    tolerance_reason: "Appendix A's A is printed to 4 significant digits"

  - id: eq_2_30.displacement_transmissibility
    source: "§2.1.5, eq. 2.30-2.31"
    statement: "Eq. 2.30 is the displacement transmissibility |x/y| of the base-excited single-degree-of-freedom oscillator."
    unit: "-"
    kind: vector
    thesis_result: transmissibility.eq_2_30
    stage: eq_2_13_to_4_40_formulas
    result: transmissibility.model
    tolerance: {rel: 1.0e-9}
    tolerance_reason: "closed form against a state-space frequency response: round-off"

  - id: eq_2_32.force_transmissibility
    source: "§2.1.5, eq. 2.32"
    statement: "Eq. 2.32, TR_f = TR_d r², is the force transmitted to the mass relative to k times the base amplitude."
    unit: "-"
    kind: vector
    thesis_result: transmissibility.eq_2_32
    stage: eq_2_13_to_4_40_formulas
    result: transmissibility.model_force
    tolerance: {rel: 1.0e-9}
    tolerance_reason: "closed form against a state-space frequency response: round-off"

  - id: eq_2_30.unity_at_sqrt2
    source: "§2.1.5"
    statement: "At r = √2 the displacement transmissibility is 1 (the thesis says so for ζ = 0; checked for every ζ of the grid)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.transmissibility_unity_at_sqrt2
    stage: eq_2_13_to_4_40_formulas
    result: transmissibility.unity_at_sqrt2

  - id: eq_2_30.grows_with_damping_above_sqrt2
    source: "§2.1.5"
    statement: "For r > √2 the transmissibility increases with the damping ratio."
    unit: "-"
    kind: boolean
    thesis_ref: statements.transmissibility_grows_with_damping_above_sqrt2
    stage: eq_2_13_to_4_40_formulas
    result: transmissibility.grows_with_damping_above_sqrt2

  - id: eq_4_24.from_lagrangian
    source: "§4.2, eq. 4.1-4.3, 4.14, 4.19, 4.24"
    statement: "The state space eq. 4.24 follows from the Lagrangian (energies eq. 4.2, 4.3, 4.14, 4.19 in eq. 4.1)."
    unit: "[A; B] entries, SI"
    kind: vector
    thesis_result: derivations.eq_4_24_state_space
    stage: eq_2_13_to_4_40_formulas
    result: derivations.lagrangian
    tolerance: {rel: 1.0e-9, abs: 1.0e-9}
    tolerance_reason: "central differences of quadratic energies are exact up to round-off"
    note: "generic parameters (params.yaml), so that k_s/k_t or m_s/m_u slips would show"

  - id: eq_4_22.lagrange_equations
    source: "§4.2, eq. 4.22-4.23"
    statement: "The printed Lagrange equations of the active damped model, eq. 4.22-4.23, are the Euler-Lagrange equations of the stated energies."
    unit: "[A; B] entries, SI"
    kind: vector
    thesis_result: derivations.eq_4_22
    stage: eq_2_13_to_4_40_formulas
    result: derivations.lagrangian
    tolerance: {rel: 1.0e-9, abs: 1.0e-9}
    tolerance_reason: "central differences of quadratic energies are exact up to round-off"

  - id: eq_4_31.newton_first_form
    source: "§4.2, eq. 4.31 and 4.33"
    statement: "Eq. 4.31 and 4.33 are Newton's force balance (eq. 4.30, 4.32) written out."
    unit: "[A; B] entries, SI"
    kind: vector
    thesis_result: derivations.eq_4_31
    stage: eq_2_13_to_4_40_formulas
    result: derivations.newton
    tolerance: {rel: 1.0e-9, abs: 1.0e-9}
    tolerance_reason: "Newton's force balance is linear: central differences are exact up to round-off"

  - id: eq_4_34.newton_collected
    source: "§4.2, eq. 4.34-4.35"
    statement: "Eq. 4.34-4.35 are Newton's force balance collected term by term (and give eq. 4.36)."
    unit: "[A; B] entries, SI"
    kind: vector
    thesis_result: derivations.eq_4_34
    stage: eq_2_13_to_4_40_formulas
    result: derivations.newton
    tolerance: {rel: 1.0e-9, abs: 1.0e-9}
    tolerance_reason: "Newton's force balance is linear: central differences are exact up to round-off"

  - id: eq_4_36.newton_equals_lagrange
    source: "§4.2, eq. 4.36: 'The same mathematical equations and state space representations can be found by using Newton equations'"
    statement: "Newton's second law gives the same state space as the Lagrange method (eq. 4.36 = eq. 4.24)."
    unit: "[A; B] entries, SI"
    kind: vector
    thesis_result: derivations.eq_4_24_state_space
    stage: eq_2_13_to_4_40_formulas
    result: derivations.newton
    tolerance: {rel: 1.0e-9, abs: 1.0e-9}
    tolerance_reason: "Newton's force balance is linear: central differences are exact up to round-off"

  - id: eq_4_40.combined_output_row
    source: "§4.2, eq. 4.40"
    statement: "Eq. 4.40's row z_T is the output x_s'' + (x_s - x_u) of the damped model used for control (§4.3.2 parameters)."
    unit: "C-row entries, SI"
    kind: vector
    thesis_result: eq_4_40.printed
    stage: eq_2_13_to_4_40_formulas
    result: eq_4_40.model_row
    tolerance: {rel: 1.0e-9, abs: 1.0e-9}
    tolerance_reason: "exact arithmetic on the §4.3.2 parameters"
