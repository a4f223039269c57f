# Transcription of every number this project takes from the thesis
#
#   C. Belgütay, "H-infinity Control and Mathematical Modeling of a Quarter-Car
#   System via Non-Parametric Approach", MSc thesis, Yildiz Technical University,
#   Istanbul, 2015 (adviser A. Delibasi).
#
# Rules: each number appears here once, exactly as printed (same digits, same
# signs, including a printed "-0"), with the place it comes from.  Code reads it
# through `qcar.science.thesis`; the claims ledger refers to it by key path
# (`thesis_ref`).  Nothing is corrected here: inconsistencies are findings and
# are computed by the analysis stages.  Units are the thesis's (SI) unless a
# field says otherwise.

actuator_xtb38:
  source: "§4.1.1 'Motors' (Copley Controls SERVOTUBE XTB38, serial winding)"
  continuous_force_N: {value: [137, 276], source: "§4.1.1: 'continuous force varying between 137 N to 276 N'"}
  peak_force_N: {value: [744, 1860], source: "§4.1.1: '744 N to 1860 N peak force'"}
  peak_acceleration_m_s2: {value: 244, source: "§4.1.1: '244 m/s^2 peak acceleration'"}
  max_velocity_m_s: {value: 6.2, source: "§4.1.1: 'up to 6.2 m/s velocity without payload'"}

tuned_parameters:
  source: "§4.3.2, sentence after Fig. 4.6: 'Tuned values are determined as ...'"
  m_s_kg: {value: 20, source: "§4.3.2"}
  m_u_kg: {value: 10, source: "§4.3.2"}
  k_s_N_m: {value: 100, source: "§4.3.2"}
  k_t_N_m: {value: 100, source: "§4.3.2"}
  c_N_s_m: {value: 20, source: "§4.3.2"}

# Appendix A.  The printed B is split into Bw (road) and Bu (force); C into C1
# (performance z) and C2 (measurement y).  Signals: w = x_r, u = F, z = body
# acceleration, y = suspension deflection (§4.2, Fig. 5.1).
appendix_a:
  source: "Appendix A, 'Mathematical model and its controller'"
  plant:
    # No single display format: -2333.3 has five significant digits, 333.3 four,
    # so the matrices were typed, and each entry stands for half a unit in its
    # last printed digit.  Rows 1-2 of A and C2 are the state definition
    # (x3 = dx1/dt, x4 = dx2/dt, y = x1 - x2, eq. 4.24-4.25), exact.
    printed_format: {style: literal, evidence: "entries with 4 and 5 significant digits side by side (333.3, -2333.3)"}
    exact_entries: {A: [[0, 2], [1, 3]], C2: [[0, 0], [0, 1]]}
    A:
      - [0, 0, 1, 0]
      - [0, 0, 0, 1]
      - [-500, 500, -3, 3]
      - [333.3, -2333.3, 2, -2]
    Bw: [[0], [0], [0], [2000]]
    Bu: [[0], [0], [1], [-0]]
    C1: [[-500, 500, 0, 0]]
    C2: [[1, -1, 0, 0]]
    D: [[0, 0], [0, 0]]
  controller:
    printed_format: {style: "%.4g", evidence: "no entry has more than 4 significant digits; -4.769e+05 and 0.0001081-style entries are exactly what %.4g prints"}
    matlab_call: "[K,CL,GAM,INFO] = hinfsyn(P,1,1)"
    A:
      - [-996.8, 996.8, 1, 0]
      - [997.8, -997.8, 0, 1]
      - [-4.769e+05, 3.724e+05, -1006, -1.192e+04]
      - [1.996e+06, -1.998e+06, 2, -2]
    B: [[996.8], [-997.8], [-5984], [-1.995e+06]]
    C: [[-4.824e+05, 3.779e+05, -1003, -1.193e+04]]
    D: [[0]]

appendix_b:
  source: "Appendix B, 'Tuned mathematical model and its controller'"
  plant:
    # MATLAB `format short`: four decimals (1.0000, -1.3500, 0.0500).  Rows 1-2
    # of A and row 2 of C are the state definition, exact.
    printed_format: {style: "%.4f", evidence: "every nonzero entry has exactly four decimals"}
    exact_entries: {A: [[0, 2], [1, 3]], C: [[1, 0], [1, 1]]}
    A:
      - [0, 0, 1.0000, 0]
      - [0, 0, 0, 1.0000]
      - [-5.0000, 5.0000, -1.3500, 1.3500]
      - [10.0000, -20.0000, 2.7000, -2.7000]
    B:
      - [0, 0]
      - [0, 0]
      - [0, 0.0500]
      - [10.0000, -0.1000]
    C:
      - [-5.0000, 5.0000, -1.3500, 1.3500]
      - [1.0000, -1.0000, 0, 0]
    D: [[0, 0], [0, 0]]
  controller:
    printed_format: {style: "%.4g", evidence: "no entry has more than 4 significant digits (-0.000367, 0.0001081, 1.012e+04, 192)"}
    matlab_call: "[K,CL,GAM,INFO] = hinfsyn(P,1,1)"
    A:
      - [-98.63, 98.63, 1, -0.000367]
      - [38.75, -38.75, 0.0001081, 0.9999]
      - [-64.89, 98.66, -96.03, 55.24]
      - [1.012e+04, -1.02e+04, 192, -110.4]
    B: [[420.6], [-165.2], [-790.8], [-4.102e+04]]
    C: [[-1151, 1309, -444.1, 252.7]]
    D: [[0]]

appendix_c:
  source: "Appendix C, 'N4S4 model and its controller'"
  n4s4:
    printed_format: {style: "%.4g", evidence: "no entry has more than 4 significant digits (-0.6211, 0.05301, -0.04572, 26)"}
    A:
      - [-19.77, 25.66, -40.66, 26]
      - [-4.196, -10.46, -34.72, -39.71]
      - [-9.902, -0.6211, -41.41, -11.23]
      - [7.581, 9.314, 23.54, 8.804]
    B:
      - [-69.31, 0.2581]
      - [40.01, 0.2074]
      - [52.84, 0.1746]
      - [-29.99, -0.04572]
    C:
      - [19.73, 3.805, 29.58, -27.52]
      - [0.05301, -0.5588, 1.233, 0.687]
    D: [[0, 0], [0, 0]]
  n4s4_filtered:
    source: "Appendix C, 'N4S4 model with the filter'"
    printed_format: {style: "%.4g", evidence: "as the N4S4 model (78.9, -27.11, 0.9365)"}
    A:
      - [-19.77, 25.66, -40.66, 26, 0, 0]
      - [-4.196, -10.46, -34.72, -39.71, 0, 0]
      - [-9.902, -0.6211, -41.41, -11.23, 0, 0]
      - [7.581, 9.314, 23.54, 8.804, 0, 0]
      - [78.9, 15.22, 118.3, -110.1, -27.11, -42.56]
      - [0, 0, 0, 0, 32, 0]
    B:
      - [-69.31, 0.2581]
      - [40.01, 0.2074]
      - [52.84, 0.1746]
      - [-29.99, -0.04572]
      - [0, 0]
      - [0, 0]
    C:
      - [4.855, 0.9365, 7.281, -6.773, 4.908, -2.619]
      - [0.05301, -0.5588, 1.233, 0.687, 0, 0]
    D: [[0, 0], [0, 0]]
  controller:
    printed_format: {style: "%.4f", evidence: "every nonzero entry has exactly four decimals (0.2380, -223.4820)"}
    matlab_call: "[K,CL,GAM,INFO] = hinfsyn(P,1,1)0"   # printed with a trailing 0
    A:
      - [-92.9837, -1.6365, 86.1223, 31.8634, 1.5626, 1.3972]
      - [196.1473, 5.1502, -167.5197, -69.9679, -4.6389, -4.9312]
      - [-14.4805, 10.6889, -70.4462, -22.6472, -2.4327, -1.6763]
      - [-1.9922, 0.8193, 4.1429, -1.4461, 5.8888, 0.0353]
      - [326.3466, 57.3257, -538.9062, -202.6529, -11.0149, 3.0366]
      - [-0.1525, -0.0293, 0.2601, 0.0918, -0.0119, -108.1223]
    B: [[123.6929], [-286.5754], [8.4183], [3.0304], [-510.4033], [0.2380]]
    C: [[688.0257, 38.5847, -558.8781, -223.4820, -13.3304, -12.8027]]
    D: [[-905.1656]]

# Eq. 4.46-4.49, "the tuned mathematical model ... in a transfer function
# structure".  Coefficients in descending powers of s; `input`/`output` are the
# thesis's labels, kept as printed.
transfer_functions:
  source: "§4.3.2, eq. 4.46-4.49"
  # Typed in the text (literal: "0.3" stands for [0.25, 0.35]; an omitted
  # coefficient, "s", for a printed 1).  The denominator is a characteristic
  # polynomial det(sI - A), monic by construction, so its leading s^4 is exact.
  exact_entries: {denominator: [[0]]}
  denominator: {value: [1, 0.3, 25, 1, 50], source: "eq. 4.46-4.49 (common denominator)"}
  TF11: {input: road_displacement, output: suspension_deflection, numerator: [1, 50, 0, 0], source: "eq. 4.46"}
  TF21: {input: actuator_force, output: suspension_deflection, numerator: [-0.015, -0.75, -0.5, -2.5], source: "eq. 4.47"}
  TF12: {input: road_displacement, output: body_acceleration, numerator: [-10, 0, 0], source: "eq. 4.48"}
  TF22: {input: actuator_force, output: body_acceleration, numerator: [0.15, 0, 0.5], source: "eq. 4.49"}

sine_test:
  source: "§4.3.2 and Table 4.1 'Sine test results'"
  repeats: {value: 5, source: "§4.3.2: 'repeated five times'"}
  n_frequencies: {value: 48, source: "§4.3.2: 'for every forty-eight frequency value'"}
  duration_s: {value: 9, source: "§4.3.2: 'The experiments take nine seconds each'"}
  band_rad_s: {value: [3, 85], source: "§4.3.2: 'limited around 3-85 rad/s'"}
  table_4_1:
    source: "Table 4.1 (ratio = ||x_s|| / ||x_r||, 2-norms over a 9 s run, mean of five)"
    frequency_rad_s: [3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18,
                      19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 35,
                      37, 39, 41, 43, 45, 47, 49, 53, 57, 61, 65, 69, 73, 75, 77, 81]
    ratio: [1.3240, 1.2881, 1.2450, 1.1850, 1.0733, 1.0387, 1.0632, 1.0026,
            1.0046, 1.0214, 1.0508, 1.0953, 1.1238, 1.1905, 1.1002, 1.2282,
            1.0703, 0.9816, 0.7546, 0.7079, 0.6164, 0.5828, 0.5444, 0.4845,
            0.4289, 0.4082, 0.4651, 0.4143, 0.3831, 0.3944, 0.3990, 0.3261,
            0.3526, 0.2969, 0.2968, 0.2456, 0.2166, 0.2356, 0.1734, 0.1598,
            0.1718, 0.2102, 0.2237, 0.2594, 0.2912, 0.3135, 0.3066, 0.3202]

table_4_2:
  source: "Table 4.2 'Average errors of the models' (§4.4: 'founded by calculating the absolute values')"
  mathematical: {body_acceleration: 1.611, suspension_deflection: 0.29725}
  tuned: {body_acceleration: 0.84, suspension_deflection: 0.11271}
  n4s4: {body_acceleration: 0.243, suspension_deflection: 0.00547}
  n4s4_text:
    source: "§4.4, N4S4 paragraph: 'Average errors are 0.00547 for the y output and 0.243 for the z output'"
    body_acceleration: 0.243
    suspension_deflection: 0.00547

hinf_norms:
  mathematical:
    open_loop: {value: 11181, source: "§5.2.1: 'Systems infinity norm is reduced from 11181 to 2924'"}
    closed_loop: {value: 2924, source: "§5.2.1"}
  tuned:
    open_loop: {value: 18.7455, source: "§5.2.2: 'reduced from 18.7455 to 8.4951'"}
    closed_loop: {value: 8.4951, source: "§5.2.2"}
  n4s4:
    open_loop: {value: 38.9257, source: "§5.2.3: 'reduced from 38.9257 to 18.6001'"}
    closed_loop: {value: 18.6001, source: "§5.2.3"}
  real_system:
    open_loop: {value: 0.72, source: "§5.3: 'reduced from 0.72 to 0.33'"}
    closed_loop: {value: 0.33, source: "§5.3"}

n4s4_design:
  source: "§5.2.3"
  pole_region_max_real_part: {value: -2, source: "§5.2.3: 'poles are placed in the left side of -2 real value'"}
  pole_region_radius: {value: 150, source: "§5.2.3: 'in a circle with radius:150'"}
  filter_band_Hz: {value: [4, 8], source: "§5.2.3: 'a band-pass filter is designed for the frequencies between 4-8 Hz'"}
  filter_order: {value: 2, source: "§5.2.3: 'Since it is second degree'; §6.1: 'second order band pass filter'"}
  filtered_plant_order: {value: 6, source: "§6.1: 'makes it sixth order'"}
  controller_order: {value: 6, source: "§6.2: 'the appropriate controller for the N4S4 ... [is] sixth order'"}
  closed_loop_order: {value: 12, source: "§6.2: 'the closed loop system has twelfth order'"}

road_profiles:
  source: "§5.2 and Fig. 5.3"
  n_sines: {value: 20, source: "§5.2: 'randomized sine-sum of twenty sine-waves'"}
  amplitude_m: {value: [0.04, 0.05], source: "§5.2: 'road displacement to be around 4-5 centimeters'"}

# Statements without a number that the ledger still checks; the value is what
# the sentence asserts, as a boolean or an interval.
statements:
  closed_loops_stable:
    value: true
    source: "§5.2.1-5.2.3: each controller 'reduces' the infinity norm, which presumes a stable closed loop"
  tuned_fits_better_than_mathematical:
    value: true
    source: "§4.3.2: 'the tuned model is much more consistent with the real system compared to the previous mathematical model'"
  step_response_damping_ratio:
    value: [0.5, 1.0]
    source: "§4.3.1: 'the damping ratio is between 0 and 1, much closer to 1' (read here as 0.5 < zeta < 1)"
  peaks_reduced_each_model:
    value: true
    source: "Abstract: 'In the simulations, it is seen that the H_∞ controller successfully reduce the peaks of the performance output for each model'; §5.2.1-5.2.3 give the reduced norms"
  n4s4_poles_in_region:
    value: true
    source: "§5.2.3: 'the poles are placed in the left side of -2 real value in a circle with radius:150'"
  mathematical_controller_exceeds_actuator_limits:
    value: true
    source: "§5.2.1: 'the control input amplitude values reach very high levels to be used in the real system'"
  tuned_controller_within_actuator_limits:
    value: true
    source: "§5.2.2: 'Control input being low, the actuator saturation limits are ensured. However controller gain is too high to be realized in the real system' (also §6.1; the Abstract's 'two of the calculated controllers clearly override' the 'mechanical and electronic limitations' counts this controller through its gain)"
  n4s4_controller_within_actuator_limits:
    value: true
    source: "§5.2.3: 'control input amplitudes do not override system actuator's psychical limits'"
  low_order_small_sacrifice:
    value: true
    source: "§6.2: 'a low-order output feedback controller design may be considered. This way while the applicability level of the controller is getting higher, performance sacrifice is being kept low'"
  table_4_2_ranking:
    value: true
    source: "§6.1: 'the well-known parametric system identification techniques are also used to find a better fitting model ... It is shown in Chapter 4 that the N4S4 model describes the system accurately', with §4.3.2's tuned model 'much more consistent' than the mathematical one: the N4S4 model fits the rig best, then the tuned, then the mathematical model (measured in Table 4.2, for both outputs)"
  transmissibility_unity_at_sqrt2:
    value: true
    source: "§2.1.5, after eq. 2.32: 'In case there is no dissipation force and ζ = 0, the transmissibility ratio is 1 and r is equal to √2. When r = √2 (and TR_d = 1), the transmitted force is equal to input force'"
  transmissibility_grows_with_damping_above_sqrt2:
    value: true
    source: "§2.1.5, after eq. 2.32: 'for r > √2, TR_d < 1 the force transmissibility increases as the damping ratio increases'"
  filter_is_band_pass:
    value: true
    source: "§5.2.3: 'a band-pass filter is designed for the frequencies between 4-8 Hz'; §6.1: 'the second order band pass filter' (a band-pass passes nothing at high frequency)"
  n4s4_controller_from_riccati_synthesis:
    value: true
    source: "Appendix C: '[K,CL,GAM,INFO] = hinfsyn(P,1,1)0' with §5.1.2: 'H∞ controllers are designed with this synthesis by using MATLAB's hinfsyn function', i.e. the central controller of eq. 5.26, whose D is 0 (§5.2.3 instead names the LMI pole-placement method of [41])"
  riccati_controller_meets_gamma:
    value: true
    source: "§5.1.2, eq. 5.23-5.26: 'As these conditions are ensured, the controller is given by' eq. 5.26 (a controller achieving the norm bound γ)"
  n4s4_controller_performs_better_than_tuned:
    value: true
    source: "§6.1: 'the control signals for the tuned mathematical model and the N4S4 model are in the saturation limits of the actuator. Between the two, the performance of the N4S4 controller is higher and it is decided to be tested on the real system'"
  tuned_controller_gain_too_high:
    value: true
    source: "§5.2.2: 'However controller gain is too high to be realized in the real system.'"
  n4s4_controller_realisable:
    value: true
    source: "§5.2.3: 'Fortunately control input amplitudes do not override system actuator's psychical limits. The controller can be tested on the real system.' (and §5.3 runs it on the rig)"
  dissipation_model_fits_best:
    value: true
    source: "§4.2, after eq. 4.29: 'the models are compared with the real system by outputs and it is seen that the best fitting model is the one that includes the dissipations effects'"
  sine_test_locates_minus_90_phase:
    value: true
    source: "§4.3.2, before Table 4.1: 'By interpreting the results of the experiments, one can deduce the location of φ values which are around -90°' (with eq. 2.25: 'ω = ω_n → φ = -90°')"
  riccati_assumptions_hold:
    value: true
    source: "§5.1.2: 'For a solution to exist, the following assumptions must be satisfied' (five bullets), and §5.2.1-5.2.3 / Appendix A-C: each controller was found with this synthesis ('hinfsyn')"

# §2.1.4, the phase of the forced oscillator's response, eq. 2.24-2.26 (degrees).
phase_angle:
  source: "§2.1.4, 'Interpreting the following formulas', eq. 2.24-2.26"
  at_natural_frequency_deg: {value: -90, source: "eq. 2.25: 'ω = ω_n → φ = -90°'"}
  at_infinity_deg: {value: -180, source: "eq. 2.26: 'ω = ∞ → φ = -180°'"}

# Figure captions, as printed under each figure in the body text (the list of
# figures abbreviates some).  Keys are fig_<chapter>_<number>; the report shows
# them beside the regenerated figures.
captions:
  source: "captions under the figures in the body text (Chapters 2, 4-5)"
  fig_2_4: {value: "Amplitude peaks with various damping ratios.[27]", source: "Figure 2.4 caption, §2.1.4 (printed with its reference [27])"}
  fig_2_5: {value: "Amplitude peaks of a suspension", source: "Figure 2.5 caption, §2.1.4 (the list of figures reads 'of an active suspension')"}
  fig_4_1: {value: "The system in the laboratory", source: "Figure 4.1 caption"}
  fig_4_2: {value: "Drawn scheme and states of the system", source: "Figure 4.2 caption"}
  fig_4_3: {value: "Suspension deflection output comparison (blue – mathematical model output, black – real system data)", source: "Figure 4.3 caption"}
  fig_4_4: {value: "Upper mass acceleration output comparison of the mathematical model (blue – mathematical model output, black – real system data)", source: "Figure 4.4 caption"}
  fig_4_5: {value: "Transient response", source: "Figure 4.5 caption"}
  fig_4_6: {value: "Drawn graph of the sine test results", source: "Figure 4.6 caption"}
  fig_4_7: {value: "Bode diagram of the tuned mathematical model that includes the dissipation effects", source: "Figure 4.7 caption"}
  fig_4_8: {value: "Suspension deflection output comparison (red – tuned mathematical model, black – real system data)", source: "Figure 4.8 caption"}
  fig_4_9: {value: "Upper mass acceleration output comparison (red – tuned mathematical model, black – real system data)", source: "Figure 4.9 caption"}
  fig_4_11: {value: "Sine sum input scheme", source: "Figure 4.11 caption, §4.4"}
  fig_4_12: {value: "Suspension deflection output comparison (green – N4S4 model, black – real system)", source: "Figure 4.12 caption"}
  fig_4_13: {value: "Upper mass acceleration output comparison (green – N4S4 model, black – real system)", source: "Figure 4.13 caption"}
  fig_4_14: {value: "Upper mass acceleration output comparison (blue – mathematical model, red – tuned mathematical model, green – N4S4 model, black – real system data)", source: "Figure 4.14 caption"}
  fig_4_15: {value: "Suspension deflection output comparison (blue – mathematical model, red – tuned mathematical model, green – N4S4 model, black – real system data)", source: "Figure 4.15 caption"}
  fig_5_3: {value: "Inputs that are used in the simulations (cyan – first input, magenta – second input)", source: "Figure 5.3 caption"}
  fig_5_4: {value: "Mathematical model, first input – upper mass deflection output (black – open loop, red – closed loop)", source: "Figure 5.4 caption"}
  fig_5_5: {value: "Mathematical model, first input – Performance output (black – open loop, red – closed loop)", source: "Figure 5.5 caption"}
  fig_5_6: {value: "Control signal of the first simulation of the mathematical model", source: "Figure 5.6 caption"}
  fig_5_7: {value: "Mathematical model, second input – upper mass deflection output (black – open loop, red – closed loop)", source: "Figure 5.7 caption"}
  fig_5_8: {value: "Mathematical model, second input – Performance output (black – open loop, red – closed loop)", source: "Figure 5.8 caption"}
  fig_5_9: {value: "Control signal of the second simulation of the mathematical model", source: "Figure 5.9 caption"}
  fig_5_10: {value: "Tuned mathematical model, first input – upper mass deflection output (black – open loop, red – closed loop)", source: "Figure 5.10 caption"}
  fig_5_11: {value: "Tuned mathematical model, first input – performance output (black – open loop, red – closed loop)", source: "Figure 5.11 caption"}
  fig_5_12: {value: "Control signal of the first simulation of the tuned model", source: "Figure 5.12 caption"}
  fig_5_13: {value: "Tuned mathematical model, second input – upper mass deflection output (black – open loop, red – closed loop)", source: "Figure 5.13 caption"}
  fig_5_14: {value: "Tuned mathematical model, second input – performance output (black – open loop, red – closed loop)", source: "Figure 5.14 caption"}
  fig_5_15: {value: "Control signal of the second simulation of the tuned model", source: "Figure 5.15 caption"}
  fig_5_16: {value: "N4S4 model, first input – upper mass deflection output (black – open loop, red – closed loop)", source: "Figure 5.16 caption"}
  fig_5_17: {value: "N4S4 model, first input – performance output (black – open loop, red – closed loop)", source: "Figure 5.17 caption"}
  fig_5_18: {value: "Control signal of the first simulation of the N4S4 model", source: "Figure 5.18 caption"}
  fig_5_19: {value: "N4S4 model, second input – upper mass deflection output (black – open loop, red – closed loop)", source: "Figure 5.19 caption"}
  fig_5_20: {value: "N4S4 model, second input – performance output (black – open loop, red – closed loop)", source: "Figure 5.20 caption"}
  fig_5_21: {value: "Control signal of the second simulation of the N4S4 model", source: "Figure 5.21 caption"}
  fig_5_22: {value: "Real system, first input – upper mass deflection output (black – open loop, red – closed loop)", source: "Figure 5.22 caption"}
  fig_5_23: {value: "Real system, second input – performance output (black – open loop, red – closed loop)", source: "Figure 5.23 caption"}
  fig_5_24: {value: "Control signal of the first experiment on the real system", source: "Figure 5.24 caption"}
  fig_5_25: {value: "Real system, first input – upper mass deflection output (black – open loop, red – closed loop)", source: "Figure 5.25 caption"}
  fig_5_26: {value: "Real system, second input – performance output (black – open loop, red – closed loop)", source: "Figure 5.26 caption"}
  fig_5_27: {value: "Control signal of the second experiment on the real system", source: "Figure 5.27 caption"}
