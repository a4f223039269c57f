# Pipeline parameters.  Numbers from the thesis are NOT here (they live in
# src/qcar/data/thesis.yaml); these are choices made by this replication.

fig_4_6_sine_test:
  # Dense grid on which model curves are drawn [rad/s].
  w_min_rad_s: 0.5
  w_max_rad_s: 90.0
  n_points: 2000

fig_4_7_bode_tuned:
  w_min_rad_s: 0.0
  w_max_rad_s: 12.0
  n_points: 2400

app_c_filter:
  # Search grid for the filter's half-power band [Hz].
  f_min_Hz: 0.01
  f_max_Hz: 100.0
  n_points: 200001
