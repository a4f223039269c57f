# Pipeline parameters.  Numbers from the thesis are NOT here (they live in
# src/qcar/data/thesis.yaml); these are choices made by this replication.

fig_4_6_sine_test:
  # Dense grid on which model curves are drawn [rad/s].
  w_min_rad_s: 0.5
  w_max_rad_s: 90.0
  n_points: 2000
  # §4.3.2 "The peak frequency locations are seen on lower frequencies", read as: at most the lowest
  # quarter of the tested band (3-85 rad/s) on Fig. 4.6's linear axis, i.e. below 23.5 rad/s.
  low_end_fraction: 0.25

fig_4_7_bode_tuned:
  w_min_rad_s: 0.0
  w_max_rad_s: 12.0
  n_points: 2400

app_c_filter:
  # Search grid for the filter's half-power band [Hz].
  f_min_Hz: 0.01
  f_max_Hz: 100.0
  n_points: 200001

# ---------------------------------------------------------------- the MuJoCo rig
# Choices of this replication; none of these numbers is in the thesis except
# where a comment points to the transcription.
rig:
  parameters: tuned_section_4_3_2   # m_s, m_u, k_s, k_t, c of §4.3.2 (src/qcar/data/thesis.yaml)
  force_limit: continuous           # XTB38 continuous force, lower end (137 N, §4.1.1); see qcar.sim.rig.force_limit
  stroke_m: 0.05                    # ± travel of the upper motor; not stated in the thesis
  timestep_s: 0.001                 # one RK4 step per 1 kHz sample
  integrator: RK4
  gravity_m_s2: 9.80665
  frictionloss_N: 0.0               # optional Coulomb friction on the upper rod, off
  servo_road:                       # the lower motor as a position servo (hardware-like runs)
    plate_mass_kg: 2.0
    kp_N_m: 400000.0
    kv_N_s_m: 1250.0
    force_limit_N: 1860.0

# Sensor model of the simulated rig (assumed; the thesis gives no noise or
# resolution figures): white noise std and quantisation step, SI units.
sensors:
  noise_std:
    road_displacement_m: 2.0e-5
    suspension_deflection_m: 2.0e-5
    body_displacement_m: 2.0e-5
    body_acceleration_m_s2: 0.02
  quantum:
    road_displacement_m: 1.0e-6
    suspension_deflection_m: 1.0e-6
    body_displacement_m: 1.0e-6

mjcf_quarter_car:
  # time-domain check against the exact discretisation
  check_duration_s: 10.0
  check_sample_rate_Hz: 1000.0
  check_seed: 3
  check_n_sines: 12
  check_band_rad_s: [1.0, 100.0]
  check_road_peak_m: 0.01
  check_force_peak_N: 20.0
  linearization_step: 1.0e-5

fig_rig:
  width_px: 720
  height_px: 720
  camera: front

sine_test:
  amplitude_m: 0.005                # road sine amplitude; not stated in the thesis
  sample_rate_Hz: 1000.0
  seed: 20150
  fit_grid: [0.1, 1.0, 10.0, 100.0, 1000.0]

step_test:
  amplitude_m: 0.01                 # "shortened unit step" read as a 1 cm step (see qcar.sim.signals.step)
  start_s: 0.5
  duration_s: 12.0
  sample_rate_Hz: 1000.0
  seed: 45
  rise_s: 0.0                       # the ideal step of the thesis; on a real road motor use e.g. 0.01 (peak 1.6 m/s for 1 cm)
  zeta_range_sigmas: 2              # the fitted rig's ζ is reported with ±2 σ of the Table 4.1 fit
  zeta_mc_samples: 4000             # Monte Carlo cross-check of the delta-method σ (seeded with `seed`)

road_test:
  duration_s: 20.0
  sample_rate_Hz: 1000.0
  seeds: [1, 2]
  band_rad_s: [1.0, 100.0]          # §5.2: suspensions are inspected around 10-100 rad/s
  peak_m: 0.045                     # middle of the thesis's 4-5 cm
  iso_8608: {road_class: C, speed_m_s: 10.0, seed: 8608, n_waves: 200}

# The §4.4 identification experiment (used by the CLI now and by the
# identification stages): random sine sums on both motors.
sine_sum:
  duration_s: 60.0
  sample_rate_Hz: 1000.0
  seed: 44
  n_sines: 30
  band_rad_s: [1.0, 150.0]
  road_peak_m: 0.01
  force_peak_N: 3.0                 # the §4.3.2 rig is soft (k_s = 100 N/m): 3 N deflects ~3 cm

tab_5_synthesis:
  eps: [0.1, 0.01, 0.001]           # regularisation weights on u (in z) and sensor noise (in y)
  slicot_eps: 0.01                  # where SB10AD's reported γ is checked
  lmi_bounds: [100.0, 1000.0]       # bounds on the LMI's new variables for the singular problem (scaled units)
  cpu_limit_s: 10.0                 # SB10AD is stopped after this much CPU time (it loops on the filtered N4S4 plant)
  # γ* over the printed plant's rounding set: each member is one LMI synthesis (~0.3 s), so a
  # central-difference gradient (its first-order vertices) plus a small seeded sample.
  range_samples: 16                 # uniform members of the entry-wise box
  range_samples_tied: 8             # uniform members of the tied (eq. 4.24) set, which is near affine
  range_fd_step: 0.05               # gradient step in the unit box (the LMI's γ is accurate to ~1e-7)
  first_order_max_mismatch: 0.1     # linear model kept as an outer estimate only if its vertices land this close
  region_samples: 10                # uniform members for the N4S4 region design (~1 s each)
  hinfsyn_tolgam: 0.01              # MATLAB hinfsyn's default relative γ tolerance (Robust Control Toolbox docs; not checked against R2015)

fig_5_22_to_5_27_real_system:
  eps_u: 0.01                       # weight on u in z for the design on the fitted rig [per N]
  eps_y: 0.001                      # sensor-noise weight in y [m] (1e-4 defeats the Riccati solver; the LMI still solves)
  sweep_w_min_rad_s: 2.0
  sweep_w_max_rad_s: 300.0          # the fitted rig's wheel-hop mode is at 110 rad/s
  sweep_n: 24
  sweep_n_fine: 25                  # around the coarse peak
  sweep_amplitude_m: 0.002
  sweep_settle_s: 4.0               # the fitted rig's slowest mode decays at ~5 1/s
  seed: 522

tab_6_2_controller_comparison:
  a_ref_m_s2: 1.0                   # comfort normalisation (ISO 2631-1 weighted m/s²)
  eps_u: 0.001                      # on top of the effort weight u / F_max
  eps_y: 0.001                      # sensor-noise weight [m]
  low_order_sacrifice_rel: 0.05     # "performance sacrifice kept low" read as: the best low-order design attains
                                    # at least 95 % of the full-order design's reduction of the H∞ norm
  meaningful_reduction_rel: 0.05    # a design must lower the H∞ norm by >= 5 % for "sacrifice" to be measurable

identification:
  duration_s: 120.0
  sample_rate_Hz: 1000.0
  seed_identification: 41
  seed_validation: 42
  n_sines: 40
  band_rad_s: [1.0, 150.0]
  road_peak_m: 0.005
  force_peak_N: 30.0                # deflection ~1.3 cm on the fitted rig: clear of the 5 cm stroke stops
  decimate: 2                       # 1 kHz -> 500 Hz: 100 Hz would leave the 24 Hz input content 2x oversampled, and no hold assumption fits it
  order: 4
  error_band_points: 400            # frequencies over band_rad_s for the sampled model error
  horizon: 15                       # with the 1e-3 projection cut-off; 10 and 15 both recover both modes
  welch_segment_s: 20.0             # fig_3_1's Welch estimate: 0.31 rad/s resolution, 11 segments over the 115 s used
  welch_min_coherence: 0.9
  oe_nfev_per_parameter: 60         # output-error refinement: cap on Levenberg-Marquardt evaluations, per parameter
  plot_from_s: 20.0
  plot_span_s: 5.0

eq_2_13_to_4_40_formulas:
  # A generic parameter set (m_s != m_u, k_s != k_t) for the derivation checks:
  # with the §4.3.2 values k_s = k_t an index slip between them would go unseen.
  generic: {m_s: 23.0, m_u: 7.0, k_s: 1900.0, k_t: 6100.0, c: 37.0}
  finite_difference_step: 1.0e-3    # exact for the quadratic energies whatever the step
  r_grid: [0.1, 0.5, 0.9, 1.0, 1.2, 1.5, 2.0, 3.0, 5.0]   # frequency ratios ω/ω_n for eq. 2.30/2.32
  zetas: [0.0, 0.05, 0.2, 0.5, 1.0]                   # damping ratios for eq. 2.30/2.32 (0 excludes r = 1)
  r_above: [1.5, 2.0, 3.0, 5.0]                       # r > √2: TR_d should grow with ζ (§2.1.5)

n4sid_implementation_choice:        # nfoursid vs qcar.science.ident.n4sid on the rig's own model (known truth)
  duration_s: 16.0                  # nfoursid's full SVD needs 8 (N-i+1)^2 bytes: 8000 samples -> 0.5 GB
  sample_rate_Hz: 1000.0
  decimate: 2
  seed_identification: 41
  seed_validation: 42
  n_sines: 40
  band_rad_s: [1.0, 150.0]
  road_peak_m: 0.005
  force_peak_N: 30.0
  error_band_points: 400            # frequencies over band_rad_s for the sampled model error
  horizon: 15
  order: 4

eq_5_21_to_5_30_synthesis_formulas:
  # The γ-test of eq. 5.21-5.25 on the ε-regularised Appendix B plant (z_ε = [z; ε u],
  # y + ε v), the well-posed problem qcar.science.synthesis solves; the thesis's D = 0 plant is not.
  eps: 0.01
  gamma_min: 1.0e-3                 # geometric grid on which the admissible set of each test is mapped
  gamma_max: 1.0e+5
  n_grid: 161
  rtol: 1.0e-6                      # bisection of the lowest admissible γ
  margin: 0.01                      # controllers are built at (1 + margin) x the standard test's γ_opt
  # The §5.1.2 bisection is run on G(s) = ω_n²/(s² + 2ζω_n s + ω_n²), whose H∞ norm
  # 1/(2ζ sqrt(1 - ζ²)) is known in closed form (ζ < 1/√2).
  test_zeta: 0.1
  test_wn_rad_s: 10.0
  bisection_eps: 1.0e-6             # step 2's relative tolerance ε

eq_2_8_to_2_26_formulas:
  # One cycle of x = X sin ωt through the §4.3.2 damper, at the body's natural frequency.
  amplitude_m: 0.01
  # "ω = ∞" of eq. 2.26 is evaluated at this multiple of ω_n.
  infinity_factor: 1.0e+6

# ---------------------------------------------------------------- statements of Chapters 2, 4, 5, 6
fig_2_4_amplitude_peaks:
  zetas: [0.0, 0.1, 0.15, 0.2, 0.3, 0.5, 0.6, 1.0]   # damping ratios drawn (a peak above r = 0 needs ζ < 1/√2)
  r_max: 3.0                        # frequency ratio ω/ω_n range [0, r_max]
  n_points: 30001
  y_max: 6.0                        # the ζ = 0 curve (infinite at r = 1) is cut here

fig_2_5_suspension_peaks:
  w_min_rad_s: 0.1
  w_max_rad_s: 30000.0              # eq. 2.27-2.28 as printed give ω², for the Table 4.1 fit beyond 1e4
  n_points: 6000

fig_4_11_sine_sum_inputs:
  plot_span_s: 5.0                  # time window drawn (the record is the identification experiment's)

tab_4_1_phase:
  w_min_rad_s: 0.1
  w_max_rad_s: 500.0
  n_points: 200001

app_b_controller_realisability:
  noise_sigmas: 3.0                 # noise force compared with the limit at 3σ (exceeded 0.27 % of the time)

eq_4_24_vs_4_28_dissipation:
  # grid of the sine-test objective for the undamped (c = 0) fit to Table 4.1 [N/m]: geomspace(lo, hi, n)
  grid_k_s_N_m: [10.0, 1.0e+6, 15]
  grid_k_t_N_m: [10.0, 1.0e+6, 15]

# ---------------------------------------------------------------- robustness (beyond the thesis)
uncertainty:
  # A log-normal parameter's box for μ and the worst case spans θ̂ e^(±nσ) (n = box_sigmas);
  # 2σ holds 95.4 % of each marginal.
  box_sigmas: 2.0

# Monte Carlo of the §5.2 road tests over the uncertainty description (qcar.repro.uncertainty),
# qcar.sim.study on Dask.  Choices of this replication.
montecarlo_roadtests:
  study_seed: 20150611              # seeds every draw's parameters and sensors (by draw index)
  linear_draws: 500                 # per case: a probability resolved to 0.2 %, binomial std error <= 2.3 %
  linear_chunk: 125                 # draws per Dask task
  mujoco_draws: 64                  # x 3 roads = 192 closed-loop rig runs
  mujoco_chunk: 8
  mujoco_duration_s: 3.0            # the first 3 s of each road on the rig (a rig run steps MuJoCo from Python)
  workers: 2                        # local cluster's processes (the stage runs alone under dvc repro)
  worst_recordings: 2               # worst (draw, road) runs of each case saved for replay

robustness_mu:
  n_frequencies: 40                 # log grid 1e-2..1e4 rad/s; ω = 0 and the closed-loop pole frequencies are added
  search_limit: 10.0                # largest ‖δ‖∞ the destabilisation search tries
  lmi_points: 3                     # grid points where the LMI bound checks AB13MD's
  search_starts: 2                  # local searches per box size of the destabilisation search
  seed: 0
  worst_case_starts: 1              # local searches of the worst H∞ norm from the best vertices
  bracket_rtol: 1.0e-3              # lower ≤ upper (1 + this): the search's bisection stops at 1e-6, the LMI solver at ~1e-4
  growth_factor: 1.0e+3             # the free tail after the road test lasts until the predicted growth is this
  max_tail_s: 120.0                 # δ* is scaled (beyond_scales) until that tail fits in this
  beyond_scales: [1.05, 1.1, 1.25, 1.5, 2.0, 3.0, 5.0, 10.0]
  confirmation_road_scale: 1.0e-3   # the §5.2 road scaled down, so that growth is seen in the linear range longer
  linear_range_m: 0.1               # growth rates are fitted while |deflection| stays below this (the MuJoCo rig
                                    # follows the linear model to ~0.2 m with limit and stops lifted)
  resolution_floor_m: 1.0e-8        # ... and above this (a decaying motion meets the simulation's resolution)
  envelope_window_s: 1.0            # envelope = peak |deflection| per window (at least two periods of the mode)
  growth_rate_rtol: 0.05            # measured rate vs the rightmost pole's real part: the envelope of a sampled
                                    # oscillation and the other modes' remainder bias it by a few per cent
  unconstrained_force_limit_N: 1.0e+9   # the MuJoCo rig with the limit and stops lifted, to see a linear instability
  unconstrained_stroke_m: 1.0e+3
  sine_amplitude_m: 0.001           # stepped sine at the worst norm's peak (small: the force stays below 137 N)
  sine_settle_s: 6.0
  settle_time_constants: 5.0        # settle at least this many slowest closed-loop time constants ...
  sine_settle_max_s: 30.0           # ... but no longer than this (slower loops are not judged)
