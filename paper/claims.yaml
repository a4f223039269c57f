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
    from_printed: true

  - id: hinf.mathematical.closed_loop
    source: "§5.2.1, Appendix A"
    statement: "With the Appendix A controller the road-to-acceleration H∞ norm drops to 2924."
    unit: "(m/s²)/m"
    kind: scalar
    thesis_ref: hinf_norms.mathematical.closed_loop
    stage: tab_5_hinf_norms
    result: mathematical.closed_loop_hinf
    from_printed: true

  - id: hinf.mathematical.closed_loop_peak_gain
    source: "§5.2.1, Appendix A"
    statement: "The printed closed loop's frequency-response peak (L∞ norm, what the thesis may have computed) is 2924."
    unit: "(m/s²)/m"
    kind: scalar
    thesis_ref: hinf_norms.mathematical.closed_loop
    stage: tab_5_hinf_norms
    result: mathematical.closed_loop_peak_gain
    from_printed: true

  - id: hinf.mathematical.closed_loop_stable
    source: "§5.2.1, Appendix A"
    statement: "The Appendix A controller stabilises the mathematical model (u = K y, as hinfsyn/lft)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.closed_loops_stable
    stage: tab_5_hinf_norms
    result: mathematical.closed_loop_stable
    from_printed: true

  - id: hinf.tuned.open_loop
    source: "§5.2.2, Appendix B"
    statement: "The tuned model's road-to-body-acceleration H∞ norm is 18.7455."
    unit: "(m/s²)/m"
    kind: scalar
    thesis_ref: hinf_norms.tuned.open_loop
    stage: tab_5_hinf_norms
    result: tuned.open_loop
    from_printed: true

  - id: hinf.tuned.closed_loop
    source: "§5.2.2, Appendix B"
    statement: "With the Appendix B controller the road-to-acceleration H∞ norm drops to 8.4951."
    unit: "(m/s²)/m"
    kind: scalar
    thesis_ref: hinf_norms.tuned.closed_loop
    stage: tab_5_hinf_norms
    result: tuned.closed_loop_hinf
    from_printed: true

  - id: hinf.tuned.closed_loop_peak_gain
    source: "§5.2.2, Appendix B"
    statement: "The printed tuned closed loop's frequency-response peak (L∞ norm) is 8.4951."
    unit: "(m/s²)/m"
    kind: scalar
    thesis_ref: hinf_norms.tuned.closed_loop
    stage: tab_5_hinf_norms
    result: tuned.closed_loop_peak_gain
    from_printed: true

  - id: hinf.tuned.closed_loop_stable
    source: "§5.2.2, Appendix B"
    statement: "The Appendix B controller stabilises the tuned model (u = K y)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.closed_loops_stable
    stage: tab_5_hinf_norms
    result: tuned.closed_loop_stable
    from_printed: true

  - id: hinf.n4s4.open_loop
    source: "§5.2.3, Appendix C"
    statement: "The N4S4 model's road-to-acceleration H∞ norm is 38.9257."
    unit: "(accelerometer units)/(road units)"
    kind: scalar
    thesis_ref: hinf_norms.n4s4.open_loop
    stage: tab_5_hinf_norms
    result: n4s4.open_loop
    from_printed: true

  - id: hinf.n4s4.closed_loop
    source: "§5.2.3, Appendix C"
    statement: "With the Appendix C controller the N4S4 road-to-acceleration H∞ norm drops to 18.6001 (evaluated on the unfiltered model, the output the open-loop 38.9257 refers to)."
    unit: "(accelerometer units)/(road units)"
    kind: scalar
    thesis_ref: hinf_norms.n4s4.closed_loop
    stage: tab_5_hinf_norms
    result: n4s4.closed_loop_hinf
    from_printed: true

  - id: hinf.n4s4.closed_loop_stable
    source: "§5.2.3, Appendix C"
    statement: "The Appendix C controller stabilises the N4S4 model (u = K y)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.closed_loops_stable
    stage: tab_5_hinf_norms
    result: n4s4.closed_loop_stable
    from_printed: true

  - id: hinf.n4s4.open_loop_z_and_y
    source: "§5.2.3, Appendix C"
    statement: "Read as the norm from the road to both outputs [z; y], the N4S4 model's open-loop H∞ norm is 38.9257."
    unit: "(accelerometer and deflection units)/(road units)"
    kind: scalar
    thesis_ref: hinf_norms.n4s4.open_loop
    stage: tab_5_hinf_norms
    result: n4s4.rounding_set.open_loop_z_and_y
    from_printed: true
    note: "a second reading of §5.2.3's numbers: road to [z; y] (MATLAB's norm of P(:, 1) with u = 0)"

  - id: hinf.n4s4.closed_loop_z_and_y
    source: "§5.2.3, Appendix C"
    statement: "Read as the norm from the road to both outputs [z; y] of the unfiltered model, the Appendix C loop's H∞ norm is 18.6001."
    unit: "(accelerometer and deflection units)/(road units)"
    kind: scalar
    thesis_ref: hinf_norms.n4s4.closed_loop
    stage: tab_5_hinf_norms
    result: n4s4.rounding_set.closed_loop_z_and_y
    from_printed: true
    note: "a second reading of §5.2.3's numbers: road to [z; y] with u = K y"

  - id: hinf.mathematical.closed_loop_z_and_y
    source: "§5.2.1, Appendix A"
    statement: "Read as the norm from the road to both outputs [z; y], the Appendix A loop's H∞ norm is 2924."
    unit: "mixed: (m/s²)/m and m/m"
    kind: scalar
    thesis_ref: hinf_norms.mathematical.closed_loop
    stage: tab_5_hinf_norms
    result: mathematical.rounding_set.closed_loop_z_and_y
    from_printed: true
    note: "a second reading of §5.2.1's number: road to [z; y] with u = K y; the range is over the stable members"

  - id: hinf.tuned.closed_loop_z_and_y
    source: "§5.2.2, Appendix B"
    statement: "Read as the norm from the road to both outputs [z; y], the Appendix B loop's H∞ norm is 8.4951."
    unit: "mixed: (m/s²)/m and m/m"
    kind: scalar
    thesis_ref: hinf_norms.tuned.closed_loop
    stage: tab_5_hinf_norms
    result: tuned.rounding_set.closed_loop_z_and_y
    from_printed: true
    note: "a second reading of §5.2.2's number: road to [z; y] with u = K y; the range is over the stable members"

  - id: hinf.peaks_reduced
    source: "Abstract; §5.2"
    statement: "In the simulations the H∞ controller reduces the peak of the road-to-performance-output gain for each of the three models (closed-loop H∞ norm below the open-loop one; mathematical, tuned, N4S4)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.peaks_reduced_each_model
    stage: tab_5_hinf_norms
    result: peaks_reduced
    from_printed: true
    note: "each check needs a stable loop; over the printed digits of plant and controller"

  - id: n4s4.pole_region
    source: "§5.2.3"
    statement: "All closed-loop poles of the N4S4 design lie in Re λ < -2, |λ| < 150."
    unit: "-"
    kind: boolean
    thesis_ref: statements.n4s4_poles_in_region
    stage: tab_5_hinf_norms
    result: n4s4.pole_region
    from_printed: true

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
    note: "surrogate shown: stepped-sine sweep on the MuJoCo rig fitted to Table 4.1, in m/s² per m (the thesis's units are those of its DAQ); the real rig runs through the hardware adapter (src/qcar/hardware)"

  - id: hinf.real_system.closed_loop
    source: "§5.3"
    statement: "On the real rig the N4S4 controller reduces that norm to 0.33."
    unit: "as measured on the rig"
    kind: hardware
    thesis_ref: hinf_norms.real_system.closed_loop
    stage: fig_5_22_to_5_27_real_system
    result: closed_loop_measured
    note: "surrogate shown: the same sweep with an H∞ controller designed for the fitted rig (the N4S4 controller's units are unknown); the real rig runs through the hardware adapter (src/qcar/hardware)"

  # ---------------------------------------------------------------- §5.2.3 filter
  - id: filter.band
    source: "§5.2.3, Appendix C"
    statement: "The performance filter is a band-pass for 4-8 Hz (half-power band of the band-pass part n1 s/(s² + a1 s + a0) of the filter reconstructed from Appendix C)."
    unit: "Hz"
    kind: vector
    thesis_ref: n4s4_design.filter_band_Hz
    stage: app_c_filter
    result: band_pass_part.half_power_band_Hz
    from_printed: true
    note: "the typed '4-8 Hz' stands for [3.5, 4.5] and [7.5, 8.5] Hz (its last digit; the former 0.5 Hz tolerance said the same and is dropped); the edges' range is over the printed filter entries' digits; read on the band-pass part, whose band its poles set, since the statement is about the band-pass that was designed; the whole realised filter also has a high-frequency floor (filter.high_frequency_rolloff), which widens its own half-power band (results/app_c_filter.json: half_power_band_Hz)"

  - id: filter.high_frequency_rolloff
    source: "§5.2.3, §6.1, Appendix C"
    statement: "The filter of the filtered N4S4 plant is a band-pass: its gain tends to zero at high frequency."
    unit: "-"
    kind: boolean
    thesis_ref: statements.filter_is_band_pass
    stage: app_c_filter
    result: rolls_off_at_high_frequency
    from_printed: true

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
    from_printed: true

  - id: appendix_b.B_from_parameters
    source: "Appendix B vs §4.3.2 and eq. 4.24"
    statement: "Appendix B's B is eq. 4.24 with the tuned parameters of §4.3.2."
    unit: "SI"
    kind: vector
    thesis_ref: appendix_b.plant.B
    stage: app_ab_model_consistency
    result: appendix_b_vs_params.B
    from_printed: true

  - id: appendix_b.C_from_parameters
    source: "Appendix B vs §4.3.2 and eq. 4.38-4.39"
    statement: "Appendix B's C is eq. 4.38-4.39 with the tuned parameters of §4.3.2."
    unit: "SI"
    kind: vector
    thesis_ref: appendix_b.plant.C
    stage: app_ab_model_consistency
    result: appendix_b_vs_params.C
    from_printed: true

  - id: appendix_b.D_from_parameters
    source: "Appendix B vs eq. 4.25 and Newton's law"
    statement: "Appendix B's D equals the physical feed-through of the active model (F/m_s reaches the accelerometer)."
    unit: "SI"
    kind: vector
    thesis_ref: appendix_b.plant.D
    stage: app_ab_model_consistency
    result: appendix_b_vs_params.D
    from_printed: true

  - id: damping.appendix_b
    source: "§4.3.2 vs Appendix B"
    statement: "The tuned damping constant is c = 20 N s/m (as implied by Appendix B's matrices)."
    unit: "N s/m"
    kind: scalar
    thesis_ref: tuned_parameters.c_N_s_m
    stage: app_ab_model_consistency
    result: damping.appendix_b
    from_printed: true

  - id: damping.eq_4_46
    source: "§4.3.2 vs eq. 4.46-4.49"
    statement: "The tuned damping constant is c = 20 N s/m (as implied by the denominator of eq. 4.46-4.49)."
    unit: "N s/m"
    kind: scalar
    thesis_ref: tuned_parameters.c_N_s_m
    stage: app_ab_model_consistency
    result: damping.eq_4_46_s3
    from_printed: true

  # ---------------------------------------------------------------- models: Appendix A, C internal
  - id: appendix_a.Bu_consistent
    source: "Appendix A vs eq. 4.24"
    statement: "Appendix A's B_u is [0, 0, 1/m_s, -1/m_u] for the masses its A implies."
    unit: "1/kg"
    kind: vector
    thesis_ref: appendix_a.plant.Bu
    stage: app_ab_model_consistency
    result: appendix_a.Bu_implied
    from_printed: true

  - id: appendix_a.C1_consistent
    source: "Appendix A vs eq. 4.38"
    statement: "Appendix A's C_1 is the body-acceleration row of its A (eq. 4.38)."
    unit: "SI"
    kind: vector
    thesis_ref: appendix_a.plant.C1
    stage: app_ab_model_consistency
    result: appendix_a.C1_from_A
    from_printed: true

  - id: appendix_a.Bw_consistent
    source: "Appendix A vs eq. 4.24"
    statement: "Appendix A's B_w equals k_t/m_u as implied by its A."
    unit: "1/s²"
    kind: vector
    thesis_ref: appendix_a.plant.Bw
    stage: app_ab_model_consistency
    result: appendix_a.Bw_from_A
    from_printed: true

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
    note: "An exact textual identity: both blocks print the same digits, which stand for one set of true values (the rounding sets tie them), so there is no range to compare; not from_printed."

  # ---------------------------------------------------------------- Chapter 2 formulas
  - id: eq_2_27.first_natural_frequency
    source: "§2.1.4, eq. 2.27"
    statement: "Eq. 2.27 gives the first natural frequency of the quarter car (tuned parameters)."
    unit: "rad/s"
    kind: scalar
    thesis_result: natural_frequencies.eq_2_27_as_printed_range
    stage: app_ab_model_consistency
    result: natural_frequencies.eigen_wn1_rad_s
    from_printed: true

  - id: eq_2_28.second_natural_frequency
    source: "§2.1.4, eq. 2.28"
    statement: "Eq. 2.28 gives the second natural frequency of the quarter car (tuned parameters)."
    unit: "rad/s"
    kind: scalar
    thesis_result: natural_frequencies.eq_2_28_as_printed_range
    stage: app_ab_model_consistency
    result: natural_frequencies.eigen_wn2_rad_s
    from_printed: true

  - id: damping_ratio.tuned_model
    source: "§4.3.1"
    statement: "The response to a road step is underdamped with damping ratio much closer to 1 than to 0 (here: the tuned model's dominant mode has 0.5 < ζ < 1)."
    unit: "-"
    kind: interval
    thesis_ref: statements.step_response_damping_ratio
    stage: app_ab_model_consistency
    result: damping_ratios.appendix_b_slowest_mode_zeta
    from_printed: true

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
    range_from: fit_uncertainty
    note: "'much closer to 1' read as ζ > 0.5, the project's cut-off (the thesis gives none). The range is the read-off ζ ± 2 σ, σ from the Table 4.1 fit's parameter covariance (delta method, checked by Monte Carlo); the stage's note gives the cut-offs at which the verdict would change"

  # ---------------------------------------------------------------- eq. 4.46-4.49
  - id: eq_4_46.denominator
    source: "eq. 4.46-4.49 vs Appendix B"
    statement: "The common denominator of eq. 4.46-4.49 is the tuned model's characteristic polynomial."
    unit: "SI"
    kind: polynomial
    thesis_ref: transfer_functions.denominator.value
    stage: eq_4_46_transfer_functions
    result: appendix_b_denominator
    from_printed: true

  - id: eq_4_46.TF11
    source: "eq. 4.46 vs Appendix B"
    statement: "Eq. 4.46 is the tuned model's road → suspension deflection numerator."
    unit: "SI"
    kind: polynomial
    thesis_ref: transfer_functions.TF11.numerator
    stage: eq_4_46_transfer_functions
    result: tf.TF11.numerator_appendix_b
    from_printed: true

  - id: eq_4_47.TF21
    source: "eq. 4.47 vs Appendix B"
    statement: "Eq. 4.47 is the tuned model's force → suspension deflection numerator."
    unit: "SI"
    kind: polynomial
    thesis_ref: transfer_functions.TF21.numerator
    stage: eq_4_46_transfer_functions
    result: tf.TF21.numerator_appendix_b
    from_printed: true

  - id: eq_4_48.TF12
    source: "eq. 4.48 vs Appendix B"
    statement: "Eq. 4.48 is the tuned model's road → body acceleration numerator."
    unit: "SI"
    kind: polynomial
    thesis_ref: transfer_functions.TF12.numerator
    stage: eq_4_46_transfer_functions
    result: tf.TF12.numerator_appendix_b
    from_printed: true

  - id: eq_4_49.TF22
    source: "eq. 4.49 vs Appendix B"
    statement: "Eq. 4.49 is the tuned model's force → body acceleration numerator (strictly proper part, D = 0 as in Appendix B)."
    unit: "SI"
    kind: polynomial
    thesis_ref: transfer_functions.TF22.numerator
    stage: eq_4_46_transfer_functions
    result: tf.TF22.numerator_appendix_b
    from_printed: true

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
    note: "surrogate shown: the same sine test on the MuJoCo rig with the §4.3.2 tuned parameters; real data need the hardware adapter (src/qcar/hardware)"

  - id: table_4_1.rig_tuned
    source: "§4.3.2, Table 4.1, Fig. 4.6"
    statement: "The §4.3.2 tuned model, put through the thesis's sine test (5 × 9 s per frequency, ratio of 2-norms) on the MuJoCo rig, gives the ratios of Table 4.1."
    unit: "-"
    kind: vector
    thesis_ref: sine_test.table_4_1.ratio
    stage: fig_4_6_sine_test_rig
    result: tuned.ratio_mean
    from_printed: true
    tolerance: {rel: 0.1}
    tolerance_reason: "a model is taken as consistent with a measured ratio within 10 % (fixed before the run; the thesis gives no spread); a measurement-vs-model tolerance, not the rounding of the printed digits, which the range over the §4.3.2 parameters and Table 4.1's four decimals carry"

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

  - id: table_4_1.peak_at_low_frequencies
    source: "§4.3.2, after Fig. 4.6; Table 4.1"
    statement: "'The peak frequency locations are seen on lower frequencies': Table 4.1's largest ratio lies at the low end of the tested 3-85 rad/s band (here: within its lowest quarter on Fig. 4.6's linear axis, or below the band)."
    unit: "rad/s"
    kind: interval
    thesis_result: measured.low_end_rad_s
    stage: fig_4_6_sine_test
    result: measured.max_ratio_rad_s
    from_printed: true
    note: "the thesis names no resonance frequency; the largest ratio is at the lowest frequency tested, so any reading of 'lower frequencies' that includes the band's first frequency gives the same verdict"

  - id: table_4_1.tuned_peak_at_low_frequencies
    source: "§4.3.2 (tuning from the peak locations of Fig. 4.6), Appendix B"
    statement: "The tuned model (Appendix B) has its transmissibility peak at the lower frequencies where Table 4.1's ratios are largest (the same low-end interval; the peak located exactly, not on a grid)."
    unit: "rad/s"
    kind: interval
    thesis_result: measured.low_end_rad_s
    stage: fig_4_6_sine_test
    result: tuned.peak_rad_s
    from_printed: true
    note: "the tuned peak lies below the tested band, where Table 4.1 can neither show nor rule out a peak; under the stricter reading 'a peak seen inside the tested band' the verdict would flip. The model's ratio at the band's low end, against Table 4.1's, is in the stage's note"

  - id: table_4_1.tuned_fits_sine_test_better
    source: "§4.3.2, Table 4.1 (the project's reading)"
    statement: "The project's reading, not a sentence of the thesis: the tuned model, tuned on the sine test, fits Table 4.1 better than the mathematical model (by normalised fit and by rms log error)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.tuned_fits_better_than_mathematical
    stage: fig_4_6_sine_test
    result: tuned_fits_sine_test_better_than_mathematical
    from_printed: true
    note: "the thesis's sentence compares time records and is checked by table_4_2.tuned_more_consistent; this reading is kept because §4.3.2 tuned the model on the sine test's peak locations, and the two metrics disagree on it"

  # ---------------------------------------------------------------- Table 4.2 (rig data)
  - id: table_4_2.tuned_more_consistent
    source: "§4.3.2, after eq. 4.49; Table 4.2"
    statement: "'Evaluating the comparisons, Figure 4.3 with Figure 4.8 and Figure 4.4 with Figure 4.9, ... the tuned model is much more consistent with the real system compared to the previous mathematical model': in the thesis's own Table 4.2 the tuned model's average error is below the mathematical model's, for both outputs."
    unit: "-"
    kind: boolean
    thesis_ref: statements.tuned_fits_better_than_mathematical
    stage: fig_4_3_to_4_15_model_comparison
    result: thesis_table_4_2.tuned_below_mathematical
    from_printed: true
    note: "reads only the transcribed Table 4.2, which scores the records of Fig. 4.3-4.4 and 4.8-4.9: the prose checked against the thesis's own numbers; 'much' is not tested"

  - id: table_4_2.tuned_more_consistent_on_rig
    source: "§4.3.2, Fig. 4.3-4.4 and 4.8-4.9"
    statement: "On the rig's records, the tuned model's mean absolute error is below the mathematical model's, for both outputs."
    unit: "-"
    kind: hardware
    thesis_ref: statements.tuned_fits_better_than_mathematical
    stage: fig_4_3_to_4_15_model_comparison
    result: tuned_better_than_mathematical
    note: "surrogate shown: [acceleration, deflection] on a validation record of the MuJoCo rig fitted to Table 4.1"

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

  # ---------------------------------------------------------------- Chapter 5: actuator limits, road profiles
  - id: actuator.mathematical_controller_exceeds
    source: "§5.2.1, Abstract"
    statement: "The mathematical model's controller demands more than the XTB38 can deliver on the road profiles."
    unit: "-"
    kind: boolean
    thesis_ref: statements.mathematical_controller_exceeds_actuator_limits
    stage: fig_5_4_to_5_9_mathematical
    result: published_exceeds_continuous_force
    from_printed: true
    note: "over the printed plant's and controller's digits: unstable members (most of the set) demand a force that grows without bound; the stable members, sampled, demand several times the 137 N continuous force on the linear model (rounding_set_force)"

  - id: actuator.tuned_controller_within
    source: "§5.2.2, §6.1"
    statement: "The tuned model's controller stays within the actuator's saturation limits."
    unit: "-"
    kind: boolean
    thesis_ref: statements.tuned_controller_within_actuator_limits
    stage: fig_5_10_to_5_15_tuned
    result: published_within_continuous_force
    from_printed: true
    note: "the printed Appendix B loop has an unstable pole (+0.231) that 20 s of road barely excites; over the printed digits the stable members, sampled, stay far within 137 N and the unstable members (most of the set) exceed any limit in time, so the printed digits do not decide the statement (rounding_set_force)"

  - id: actuator.n4s4_controller_within
    source: "§5.2.3, Abstract"
    statement: "The N4S4 controller stays within the actuator's force limits."
    unit: "-"
    kind: boolean
    thesis_ref: statements.n4s4_controller_within_actuator_limits
    stage: fig_5_16_to_5_21_n4s4
    result: published_within_continuous_force
    from_printed: true
    note: "the N4S4 model's input is in the identification data's units, which the thesis does not state; compared with 137 as if N; every sampled member of the printed digits' set is stable and stays within (rounding_set_force)"

  - id: road_profiles.amplitude
    category: check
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
    thesis_result: readings.mathematical.thesis_optimal_gamma_set
    stage: tab_5_synthesis
    result: mathematical.optimal_gamma
    from_printed: true
    note: "the thesis's set is the γ* its printed 2924 allows as hinfsyn's reported level: the bisection stops when (γ_u − γ_l)/γ_l ≤ TOLGAM and reports γ_u ≥ γ*, so γ* lies in [2924/(1 + TOLGAM), 2924]; TOLGAM = 0.01 is the default in the Robust Control Toolbox documentation as we know it (not checked here against the 2015 release; the thesis calls hinfsyn(P,1,1) with the defaults and describes the stopping rule in §5.1.2). The range is over the printed plant's digits entry by entry; members that break eq. 4.24's ties reach lower γ (bound-limited), see optimal_gamma.structured for the tied set (readings.mathematical)"

  - id: synthesis.tuned.optimal_gamma
    source: "§5.2.2, Appendix B"
    statement: "The closed-loop norm 8.4951 of §5.2.2 is the optimal H∞ level of the Appendix B plant, as hinfsyn's γ-iteration reports it."
    unit: "m/s² per m"
    kind: scalar
    thesis_result: readings.tuned.thesis_optimal_gamma_set
    stage: tab_5_synthesis
    result: tuned.optimal_gamma
    from_printed: true
    note: "the thesis's set is the γ* its printed 8.4951 allows as hinfsyn's reported level, [8.4951/(1 + TOLGAM), 8.4951] with TOLGAM = 0.01 (as synthesis.mathematical.optimal_gamma); the range is over the printed plant's digits entry by entry, the tied (eq. 4.24) set in optimal_gamma.structured; whether 8.4951 is a loop norm instead: readings.tuned"

  - id: synthesis.n4s4.region_design_norm
    source: "§5.2.3, Appendix C"
    statement: "An H∞ design on the filtered N4S4 plant with the §5.2.3 pole region (Re λ < -2, |λ| < 150) brings the unfiltered road → acceleration norm to 18.6001."
    unit: "(N4S4 units)"
    kind: scalar
    thesis_ref: hinf_norms.n4s4.closed_loop
    stage: tab_5_synthesis
    result: n4s4.region_design.unfiltered_closed_loop_norm
    from_printed: true
    note: "range over the printed N4S4 model's and filter's digits; the thesis's weights and γ bounds are not known, so this compares one reasonable design (no tolerance: the former 1 % stood in for input rounding, and hinfsyn's TOLGAM bounds the filtered γ, not this unfiltered norm)"

  - id: synthesis.n4s4.region_met
    source: "§5.2.3"
    statement: "An H∞ controller for the filtered N4S4 plant can place the closed-loop poles left of -2 inside a radius of 150."
    unit: "-"
    kind: boolean
    thesis_ref: statements.n4s4_poles_in_region
    stage: tab_5_synthesis
    result: n4s4.region_design.in_region
    from_printed: true

  - id: future_work.low_order_sacrifice
    source: "§6.2"
    statement: "A low-order output-feedback controller keeps the performance sacrifice low (here: on the rig fitted to Table 4.1 with the multi-objective weights, the best static or first-order design attains at least 95 % of the full-order design's reduction of the H∞ norm from the open loop)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.low_order_small_sacrifice
    stage: tab_6_2_controller_comparison
    result: low_order_sacrifice
    note: "on this plant no design can move the norm by more than a fraction of a per cent (future_work.norm_reducible), so the comparison shows only that the low-order designs reach the same level as the full-order one; it cannot say whether low order costs performance where a controller has performance to gain"

  - id: future_work.norm_reducible
    category: check
    source: "§6.2 (what the comparison of future_work.low_order_sacrifice can resolve)"
    statement: "On the plant of that comparison some controller acting between the masses could lower the multi-objective H∞ norm meaningfully (here: by at least 5 % of the open loop), so that a sacrifice would show."
    unit: "-"
    kind: interval
    thesis_result: comparison_power.meaningful_reduction
    stage: tab_6_2_controller_comparison
    result: comparison_power.achievable_reduction
    note: "the bound is analytic: at the wheel-hop frequency sqrt(k_t/m_u) the body acceleration of a quarter car does not depend on a force between the masses (invariant point), and the open loop already peaks there; the stage checks the invariance on every loop it builds"

  # ---------------------------------------------------------------- the replication's own checks
  - id: replication.mjcf_linearization
    category: check
    source: "replication check: MJCF rig vs the §4.2 state-space model"
    statement: "The MuJoCo rig, linearized by central differences of mj_forward, has the A, B, C, D of the §4.2 model built from the same parameters (max relative mismatch <= 1e-6)."
    unit: "-"
    kind: scalar
    thesis_result: linearization.expected_mismatch
    stage: mjcf_quarter_car
    result: linearization.max_mismatch
    tolerance: {abs: 1.0e-6}
    tolerance_reason: "the replication's acceptance bound for the MuJoCo rig; central differences of a linear model are exact to round-off"

  - id: replication.mjcf_time_domain
    category: check
    source: "replication check: MJCF rig vs the exact discretisation"
    statement: "A two-input sine-sum run on the MuJoCo rig (RK4) equals the exact zero-order-hold discretisation of the §4.2 model (max error relative to each signal's peak <= 1e-6)."
    unit: "-"
    kind: scalar
    thesis_result: time_domain.expected_error
    stage: mjcf_quarter_car
    result: time_domain.max_relative_error
    tolerance: {abs: 1.0e-6}
    tolerance_reason: "the replication's acceptance bound; the stage also checks the tighter bound N (ρh)^5/5! derived from the dynamics"

  - id: replication.n4sid_poles
    category: check
    source: "replication check: N4SID on data with known truth"
    statement: "The project's N4SID, run on the §4.4 sine-sum experiment on the MuJoCo rig (noise and quantisation on, decimated to 500 Hz), recovers the rig's four poles within 5 %."
    unit: "-"
    kind: scalar
    thesis_result: n4sid.expected_pole_error
    stage: fig_4_3_to_4_15_model_comparison
    result: n4sid.max_relative_pole_error
    tolerance: {abs: 0.05}
    tolerance_reason: "noisy, quantised, finite data (params.yaml sensors): a few per cent is what a 4th-order subspace fit can resolve"

  - id: replication.n4sid_frequency_response
    category: check
    source: "replication check: N4SID on data with known truth"
    statement: "Over the excited band (1-150 rad/s), the N4SID model's two-input, two-output frequency response is within 1 % of the rig's peak gain, comparing both as sampled systems."
    unit: "-"
    kind: scalar
    thesis_result: n4sid.expected_pole_error
    stage: fig_4_3_to_4_15_model_comparison
    result: n4sid.sampled_band_error.relative
    tolerance: {abs: 0.01}
    tolerance_reason: "the replication's acceptance bound for a model used in H∞ design; the noise-free known-truth test (tests/test_ident.py) reaches 1e-2 with margin, and the continuous-time comparison is not used because the decimated data obey no hold at 500 Hz"

  - id: replication.output_error_poles
    category: check
    source: "replication check: output-error refinement after N4SID (what pem does in the thesis's toolbox)"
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
    statement: "On the rig's records the N4S4 model fits better than the tuned model, and the tuned better than the mathematical one, for both outputs (mean absolute error)."
    unit: "-"
    kind: hardware
    thesis_ref: statements.table_4_2_ranking
    stage: fig_4_3_to_4_15_model_comparison
    result: ranking_as_table_4_2
    note: "surrogate shown: [acceleration, deflection] on the MuJoCo rig fitted to Table 4.1, with the N4S4 re-identified from it"

  - id: table_4_2.ranking_in_thesis_table
    source: "§6.1, §4.3.2; Table 4.2"
    statement: "The thesis's own Table 4.2 bears out its prose (§4.3.2: the tuned model is 'much more consistent' than the mathematical one; §6.1: system identification finds 'a better fitting model', 'the N4S4 model describes the system accurately'): the errors fall from the mathematical to the tuned to the N4S4 model, for both outputs."
    unit: "-"
    kind: boolean
    thesis_ref: statements.table_4_2_ranking
    stage: fig_4_3_to_4_15_model_comparison
    result: thesis_table_4_2.ranking
    from_printed: true
    note: "reads only the transcribed Table 4.2"

  - id: replication.riccati_lmi_agreement
    category: check
    source: "replication check: two synthesis methods"
    statement: "On the regularised (well-posed) plants, the optimal γ of the project's Riccati γ-iteration and of the LMI synthesis agree within 1 %."
    unit: "-"
    kind: scalar
    thesis_result: riccati_lmi_expected_difference
    stage: tab_5_synthesis
    result: riccati_lmi_max_rel_difference
    tolerance: {abs: 0.01}
    tolerance_reason: "the replication's acceptance bound for two synthesis methods: 1 %"

  # ---------------------------------------------------------------- Chapter 2 and §4.2 formulas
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
    thesis_result: natural_frequencies_appendix_a.eq_2_27_as_printed_range
    stage: eq_2_13_to_4_40_formulas
    result: natural_frequencies_appendix_a.eigen_wn1_rad_s
    from_printed: true

  - id: eq_2_28.appendix_a_second_natural_frequency
    source: "§2.1.4, eq. 2.28, with Appendix A"
    statement: "Eq. 2.28 gives the second natural frequency of the mathematical model (Appendix A ratios, where k_s != k_t)."
    unit: "rad/s"
    kind: scalar
    thesis_result: natural_frequencies_appendix_a.eq_2_28_as_printed_range
    stage: eq_2_13_to_4_40_formulas
    result: natural_frequencies_appendix_a.eigen_wn2_rad_s
    from_printed: true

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

  # ---------------------------------------------------------------- §2.1 and §5.1.2 formulas, run as printed
  - id: eq_2_8.damper_energy
    source: "§2.1.2, eq. 2.8"
    statement: "Eq. 2.8, E = c ∫ ẋ² dx, is the energy a viscous damper dissipates (one cycle of x = X sin ωt, §4.3.2 damper)."
    unit: "J"
    kind: scalar
    thesis_result: damper_energy.eq_2_8_as_printed
    stage: eq_2_8_to_2_26_formulas
    result: damper_energy.work_of_damper_force_J
    tolerance: {rel: 1.0e-9}
    tolerance_reason: "quadrature against a closed form: round-off"

  - id: eq_2_20.phase_at_natural_frequency
    source: "§2.1.4, eq. 2.20 vs eq. 2.25"
    statement: "Eq. 2.20 gives the phase angle -90° at ω = ω_n that eq. 2.25 states (§4.3.2 body on its suspension)."
    unit: "deg"
    kind: scalar
    thesis_ref: phase_angle.at_natural_frequency_deg
    stage: eq_2_8_to_2_26_formulas
    result: phase.eq_2_20_at_natural_frequency_deg
    tolerance: {abs: 1.0e-6}
    tolerance_reason: "a closed form at ω = ω_n: round-off"

  - id: eq_5_21.gamma_test
    source: "§5.1.2, eq. 5.21-5.25"
    statement: "The γ-test with eq. 5.21's H as printed (B_u and B_w in each other's places) admits the same smallest γ as the standard test of Doyle et al. (1989) (ε-regularised Appendix B plant)."
    unit: "(m/s²)/m"
    kind: scalar
    thesis_result: gamma_test.printed_h.gamma_opt
    stage: eq_5_21_to_5_30_synthesis_formulas
    result: gamma_test.standard.gamma_opt
    tolerance: {rel: 1.0e-5}
    tolerance_reason: "both γ are bisected to a relative bracket of 1e-6 (params.yaml)"

  - id: eq_5_22.controller_meets_gamma
    source: "§5.1.2, eq. 5.22-5.30"
    statement: "With eq. 5.22's J as printed (-B_u B_uᵀ where -B_w B_wᵀ belongs), the controller of eq. 5.26-5.30 at an admissible γ stabilises the loop and meets the bound γ (ε-regularised Appendix B plant)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.riccati_controller_meets_gamma
    stage: eq_5_21_to_5_30_synthesis_formulas
    result: gamma_test.controllers.printed_j.meets_bound

  - id: bisection.section_5_1_2
    source: "§5.1.2, γ-iteration steps 1-5"
    statement: "The γ-iteration bisection of §5.1.2, run as printed, returns the H∞ norm of a second-order test system whose norm is known in closed form (params.yaml)."
    unit: "-"
    kind: scalar
    thesis_result: bisection.as_printed_estimate
    stage: eq_5_21_to_5_30_synthesis_formulas
    result: bisection.analytic_norm
    tolerance: {rel: 1.0e-6}
    tolerance_reason: "the iteration stops when (γ_u - γ_l)/γ_l ≤ ε = 1e-6 (params.yaml), so a correct one is within ε of the norm"

  - id: appendix_c.controller_structure
    source: "Appendix C vs §5.1.2, eq. 5.26"
    statement: "The Appendix C controller, printed as computed by hinfsyn, has the structure of eq. 5.26's central controller (D = 0)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.n4s4_controller_from_riccati_synthesis
    stage: eq_5_21_to_5_30_synthesis_formulas
    result: controller_structure.appendix_c_strictly_proper

  # ---- statements added: Chapters 2, 4, 5, 6
  - id: performance.n4s4_vs_tuned.norm_reduction
    source: "§6.1, with §5.2.2 and §5.2.3"
    statement: "Of the tuned model's and the N4S4 controllers, the N4S4 one performs better, read as: it reduces its model's road-to-acceleration H∞ norm by the larger factor (closed/open-loop ratio of the norms the thesis quotes, §5.2.3 against §5.2.2)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.n4s4_controller_performs_better_than_tuned
    stage: tab_5_norm_reduction
    result: n4s4_reduction_ratio_smaller
    from_printed: true
    note: "the thesis's own numbers (hinf_norms.* of the transcription); the closed-loop norms themselves (N4S4 larger) are not compared, the N4S4 model being in its DAQ's units; the mathematical model's ratio is in the stage's results"

  - id: performance.n4s4_vs_tuned.response_speed
    source: "§6.1, with §5.2.3 ('The main aim is making the dynamic response faster')"
    statement: "Of the tuned model's and the N4S4 controllers, the N4S4 one performs better, read as §5.2.3's aim: its closed loop decays faster (slowest decay rate -max Re λ of the published controller on its model; Appendix C's on the unfiltered N4S4 model)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.n4s4_controller_performs_better_than_tuned
    stage: tab_5_norm_reduction
    result: n4s4_loop_decays_faster
    from_printed: true

  - id: controller_gain.tuned_too_high
    source: "§5.2.2, Appendix B"
    statement: "The Appendix B controller's gain is too high to be realised on the rig, checked three ways on a DAQ at the rig's sample rate (params.yaml rig.timestep_s) with the stand-in's deflection sensor (params.yaml sensors): [one quantisation step at the controller's peak gain commands more than the XTB38's continuous force (lower end, §4.1.1); three standard deviations of the force the sensor noise commands exceed it; the fastest controller pole lies beyond the Nyquist frequency]."
    unit: "-"
    kind: boolean
    thesis_ref: statements.tuned_controller_gain_too_high
    stage: app_b_controller_realisability
    result: tuned.too_high
    from_printed: true
    note: "the sensor's quantisation step and noise are this replication's assumptions, not the thesis's (results give the step and noise at which each criterion would flip); the Appendix A controller fails two of the criteria (stage results); the Appendix B controller has an unstable pole, which is not a matter of gain"

  - id: controller_gain.n4s4_realisable
    source: "§5.2.3 ('The controller can be tested on the real system'), §5.3, Appendix C"
    statement: "The Appendix C controller can be realised on the rig by the same three criteria as controller_gain.tuned_too_high (all three within their limits)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.n4s4_controller_realisable
    stage: app_b_controller_realisability
    result: n4s4.realisable
    from_printed: true
    note: "the controller maps the N4S4 model's deflection signal to its force signal in the identification data's units, read here as m and N (as the actuator claims do); sensor figures assumed (params.yaml)"

  - id: dissipation.fits_best.table_4_1
    source: "§4.2, after eq. 4.29; Table 4.1"
    statement: "The model with dissipation (eq. 4.24) fits the thesis's own measurements, Table 4.1, better than the same model without (eq. 4.28): rms log error of the sine-test ratios for [Appendix A's parameters, the §4.3.2 tuned parameters, each structure fitted to Table 4.1 (k_s, k_t and c, or k_s and k_t with c = 0; masses of §4.3.2)]."
    unit: "-"
    kind: boolean
    thesis_ref: statements.dissipation_model_fits_best
    stage: eq_4_24_vs_4_28_dissipation
    result: table_4_1.with_c_fits_better
    from_printed: true
    note: "the thesis compares the models' outputs with the rig's in the time domain, which needs the rig (dissipation.fits_best.rig); Table 4.1 is the rig data the thesis prints"

  - id: dissipation.fits_best.rig
    source: "§4.2, after eq. 4.29"
    statement: "Compared with the real system by outputs, the model with dissipation fits better than the same model without, for both outputs and the same three pairs as dissipation.fits_best.table_4_1."
    unit: "-"
    kind: hardware
    thesis_ref: statements.dissipation_model_fits_best
    stage: eq_4_24_vs_4_28_dissipation
    result: rig.with_c_fits_better
    note: "surrogate shown: [acceleration, deflection] × [Appendix A, tuned, fitted] mean |error| comparisons on the §4.4 validation record of the MuJoCo rig fitted to Table 4.1, which has damping by construction"

  - id: phase.minus_90_at_resonance
    source: "§4.3.2, before Table 4.1, with eq. 2.25"
    statement: "The sine test locates the frequencies where the phase of x_s against x_r is about -90°, read with eq. 2.25 as: at the resonance peak of |x_s/x_r| the phase is about -90°."
    unit: "deg"
    kind: hardware
    thesis_ref: statements.sine_test_locates_minus_90_phase
    stage: tab_4_1_phase
    result: phase_at_first_resonance_deg
    note: "Table 4.1 has magnitudes only; surrogate shown: phase at the first peak of [the §4.3.2 tuned model, the model fitted to Table 4.1, the MuJoCo sine test on the fitted rig (steady-state phasor fit, at its largest-gain test frequency)]"

  - id: assumptions.mathematical
    source: "§5.1.2, Appendix A"
    statement: "The Appendix A plant ([road; force] -> [acceleration; deflection]) satisfies the five assumptions §5.1.2 lists for the Riccati solution: [(A, B_u) stabilizable and (C_y, A) detectable; (A, B_w) stabilizable and (C_z, A) detectable; D12'D12 and D21D21' of full rank; the P12 and the P21 jω-axis rank conditions]."
    unit: "-"
    kind: boolean
    thesis_ref: statements.riccati_assumptions_hold
    stage: eq_5_21_hinf_assumptions
    result: mathematical.bullets
    from_printed: true

  - id: assumptions.tuned
    source: "§5.1.2, Appendix B"
    statement: "The Appendix B plant satisfies the five assumptions §5.1.2 lists for the Riccati solution (as assumptions.mathematical)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.riccati_assumptions_hold
    stage: eq_5_21_hinf_assumptions
    result: tuned.bullets
    from_printed: true

  - id: assumptions.n4s4
    source: "§5.1.2, Appendix C"
    statement: "Appendix C's filtered N4S4 plant (the one its controller was designed on, z = filtered acceleration) satisfies the five assumptions §5.1.2 lists for the Riccati solution (as assumptions.mathematical)."
    unit: "-"
    kind: boolean
    thesis_ref: statements.riccati_assumptions_hold
    stage: eq_5_21_hinf_assumptions
    result: n4s4.bullets
    from_printed: true

  # ---------------------------------------------------------------- robustness (beyond the thesis)
  - id: robustness.mu_bounds_bracket
    category: check
    source: "replication check: μ upper and lower bounds (analysis/robustness_mu.py)"
    statement: "For every controller whose loop with the physical model is nominally stable, the μ lower bound (a destabilising parameter perturbation, confirmed on the physical model) does not exceed the upper bound (D/G scaling, AB13MD and LMI), and the upper bound on SLICOT's published AB13MD example equals its published value."
    unit: "-"
    kind: boolean
    thesis_result: checks.expected
    stage: robustness_mu
    result: checks.bounds_bracket

  - id: robustness.worst_cases_confirmed
    category: check
    source: "replication check: worst cases simulated (analysis/robustness_mu.py)"
    statement: "Beyond the boundary the destabilising parameters grow in simulation (linear model and MuJoCo rig) at the rate the sampled loop's eigenvalues give; inside the certified margin they decay (or, where sampling at the road test's rate itself destabilises the loop, grow at its rate); and the worst-norm parameters give a larger measured sine gain on the MuJoCo rig than the nominal."
    unit: "-"
    kind: boolean
    thesis_result: checks.expected
    stage: robustness_mu
    result: checks.worst_cases_confirmed

  - id: robustness.worst_comfort_confirmed
    category: check
    source: "replication check: worst ISO 2631 weighted RMS over the fitted box (analysis/montecarlo_roadtests.py)"
    statement: "On each §5.2 road and the ISO 8608 road, the worst ISO 2631 weighted RMS body acceleration that the search finds over the fitted rig's box (re-synthesised Appendix B controller, linear model) is a local optimum, is at least that of the worst Monte Carlo draws inside the box (re-simulated without sensor noise), and is the largest of the three on the MuJoCo rig (against the nominal and that draw)."
    unit: "-"
    kind: boolean
    thesis_result: checks.expected
    stage: montecarlo_roadtests
    result: checks.worst_case_confirmed

  - id: robustness.prediction.real_system_closed_loop
    source: "§5.3 (a prediction from the data, not a measurement)"
    statement: "On the real rig the N4S4 controller lowers the acceleration norm from the open loop's (to 0.33, §5.3). Predicted here: is an N4S4 controller stable over every rig the Table 4.1 fit allows, with a worst-case norm below the open loop's?"
    unit: "-"
    kind: hardware
    thesis_ref: hinf_norms.real_system.closed_loop
    stage: robustness_mu
    result: prediction_section_5_3
    note: "shown beside the measurement it predicts; only the rig can confirm or refute it"
