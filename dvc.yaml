# deps and params are written by `python -m qcar.repro.pipeline --write`
# (tests/test_pipeline.py fails when they are out of date).  A stage depends on
# its script, the qcar modules it imports (followed statically, transitively)
# and the files those read, and its own data; its params are the params.yaml
# sections and the transcription keys (src/qcar/data/thesis.yaml) it read on
# its last run, recorded in results/reads/<stage>.json.  So an edit reruns
# only the stages it can affect.  Every output is `cache: false`: results and
# figures are small and committed to git, so a reader sees them without running
# anything, and CI checks that a forced rebuild reproduces them byte for byte.
stages:
  tab_5_hinf_norms:
    cmd: python analysis/tab_5_hinf_norms.py
    deps:
      - analysis/tab_5_hinf_norms.py
      - src/qcar
    outs:
      - results/tab_5_hinf_norms.json: {cache: false}
      - results/tab_5_hinf_norms.md: {cache: false}

  app_ab_model_consistency:
    cmd: python analysis/app_ab_model_consistency.py
    deps:
      - analysis/app_ab_model_consistency.py
      - src/qcar
    outs:
      - results/app_ab_model_consistency.json: {cache: false}
      - results/app_ab_model_consistency.md: {cache: false}

  eq_4_46_transfer_functions:
    cmd: python analysis/eq_4_46_transfer_functions.py
    deps:
      - analysis/eq_4_46_transfer_functions.py
      - src/qcar
    outs:
      - results/eq_4_46_transfer_functions.json: {cache: false}
      - results/eq_4_46_transfer_functions.md: {cache: false}

  app_c_filter:
    cmd: python analysis/app_c_filter.py
    deps:
      - analysis/app_c_filter.py
      - src/qcar
    params:
      - app_c_filter
    outs:
      - results/app_c_filter.json: {cache: false}

  fig_4_6_sine_test:
    cmd: python analysis/fig_4_6_sine_test.py
    deps:
      - analysis/fig_4_6_sine_test.py
      - src/qcar
      - results/fig_4_6_sine_test_rig.json
    params:
      - fig_4_6_sine_test
    outs:
      - figures/fig_4_6_sine_test.png: {cache: false}
      - results/fig_4_6_sine_test.json: {cache: false}

  fig_4_7_bode_tuned:
    cmd: python analysis/fig_4_7_bode_tuned.py
    deps:
      - analysis/fig_4_7_bode_tuned.py
      - src/qcar
    params:
      - fig_4_7_bode_tuned
    outs:
      - figures/fig_4_7_bode_tuned.png: {cache: false}
      - results/fig_4_7_bode_tuned.json: {cache: false}

  mjcf_quarter_car:
    cmd: python analysis/mjcf_quarter_car.py
    deps:
      - analysis/mjcf_quarter_car.py
      - src/qcar
    params:
      - rig
      - mjcf_quarter_car
    outs:
      - mjcf/quarter_car.xml: {cache: false}
      - mjcf/quarter_car_servo_road.xml: {cache: false}
      - mjcf/scene.xml: {cache: false}
      - mjcf/scene_servo_road.xml: {cache: false}
      - mjcf/README.md: {cache: false}
      - results/mjcf_quarter_car.json: {cache: false}

  # The rendering needs a headless OpenGL (EGL or OSMesa); without one the
  # script keeps the committed picture, which `persist` stops DVC deleting.
  fig_rig:
    cmd: python analysis/fig_rig.py
    deps:
      - analysis/fig_rig.py
      - mjcf/quarter_car.xml
      - mjcf/scene.xml
    params:
      - fig_rig
    outs:
      - figures/fig_rig.png: {cache: false, persist: true}

  fig_4_6_sine_test_rig:
    cmd: python analysis/fig_4_6_sine_test_rig.py
    deps:
      - analysis/fig_4_6_sine_test_rig.py
      - src/qcar
      - data/recordings
    params:
      - rig
      - sensors
      - fig_4_6_sine_test_rig
    outs:
      - figures/fig_4_6_sine_test_rig.png: {cache: false}
      - results/fig_4_6_sine_test_rig.json: {cache: false}

  fig_4_5_transient_response:
    cmd: python analysis/fig_4_5_transient_response.py
    deps:
      - analysis/fig_4_5_transient_response.py
      - src/qcar
      - results/fig_4_6_sine_test_rig.json
    params:
      - rig
      - sensors
      - fig_4_5_transient_response
    outs:
      - figures/fig_4_5_transient_response.png: {cache: false}
      - results/fig_4_5_transient_response.json: {cache: false}

  fig_5_3_road_profiles:
    cmd: python analysis/fig_5_3_road_profiles.py
    deps:
      - analysis/fig_5_3_road_profiles.py
      - src/qcar
    params:
      - fig_5_3_road_profiles
    outs:
      - figures/fig_5_3_road_profiles.png: {cache: false}
      - results/fig_5_3_road_profiles.json: {cache: false}

  tab_5_synthesis:
    cmd: python analysis/tab_5_synthesis.py
    deps:
      - analysis/tab_5_synthesis.py
      - src/qcar
      - results/tab_5_hinf_norms.json
    params:
      - tab_5_synthesis
    outs:
      - results/tab_5_synthesis.json: {cache: false}
      - results/tab_5_synthesis.md: {cache: false}

  fig_5_4_to_5_9_mathematical:
    cmd: python analysis/fig_5_4_to_5_9_mathematical.py
    deps:
      - analysis/fig_5_4_to_5_9_mathematical.py
      - src/qcar
      - results/tab_5_synthesis.json
    params:
      - rig
      - fig_5_3_road_profiles
    outs:
      - figures/fig_5_4_to_5_9_mathematical.png: {cache: false}
      - results/fig_5_4_to_5_9_mathematical.json: {cache: false}

  fig_5_10_to_5_15_tuned:
    cmd: python analysis/fig_5_10_to_5_15_tuned.py
    deps:
      - analysis/fig_5_10_to_5_15_tuned.py
      - src/qcar
      - results/tab_5_synthesis.json
    params:
      - rig
      - fig_5_3_road_profiles
    outs:
      - figures/fig_5_10_to_5_15_tuned.png: {cache: false}
      - results/fig_5_10_to_5_15_tuned.json: {cache: false}

  fig_5_16_to_5_21_n4s4:
    cmd: python analysis/fig_5_16_to_5_21_n4s4.py
    deps:
      - analysis/fig_5_16_to_5_21_n4s4.py
      - src/qcar
      - results/tab_5_synthesis.json
    params:
      - rig
      - fig_5_3_road_profiles
    outs:
      - figures/fig_5_16_to_5_21_n4s4.png: {cache: false}
      - results/fig_5_16_to_5_21_n4s4.json: {cache: false}

  fig_5_22_to_5_27_real_system:
    cmd: python analysis/fig_5_22_to_5_27_real_system.py
    deps:
      - analysis/fig_5_22_to_5_27_real_system.py
      - src/qcar
      - data/recordings
      - results/fig_4_6_sine_test_rig.json
    params:
      - rig
      - sensors
      - fig_5_3_road_profiles
      - fig_5_22_to_5_27_real_system
    outs:
      - figures/fig_5_22_to_5_27_real_system.png: {cache: false}
      - figures/fig_5_22_to_5_27_rig_recordings.png: {cache: false}
      - results/fig_5_22_to_5_27_real_system.json: {cache: false}

  tab_6_2_controller_comparison:
    cmd: python analysis/tab_6_2_controller_comparison.py
    deps:
      - analysis/tab_6_2_controller_comparison.py
      - src/qcar
      - results/fig_4_6_sine_test_rig.json
      - results/fig_5_22_to_5_27_real_system.json
    params:
      - rig
      - sensors
      - fig_5_3_road_profiles
      - fig_5_22_to_5_27_real_system
      - tab_6_2_controller_comparison
    outs:
      - results/tab_6_2_controller_comparison.json: {cache: false}
      - results/tab_6_2_controller_comparison.md: {cache: false}

  fig_4_3_to_4_15_model_comparison:
    cmd: python analysis/fig_4_3_to_4_15_model_comparison.py
    deps:
      - analysis/fig_4_3_to_4_15_model_comparison.py
      - src/qcar
      - results/fig_4_6_sine_test_rig.json
      - data/recordings
    params:
      - rig
      - sensors
      - identification
    outs:
      - figures/fig_4_3_mathematical_deflection.png: {cache: false}
      - figures/fig_4_4_mathematical_acceleration.png: {cache: false}
      - figures/fig_4_8_tuned_deflection.png: {cache: false}
      - figures/fig_4_9_tuned_acceleration.png: {cache: false}
      - figures/fig_4_12_n4s4_deflection.png: {cache: false}
      - figures/fig_4_13_n4s4_acceleration.png: {cache: false}
      - figures/fig_4_14_all_acceleration.png: {cache: false}
      - figures/fig_4_15_all_deflection.png: {cache: false}
      - results/fig_4_3_to_4_15_model_comparison.json: {cache: false}
      - results/fig_4_3_to_4_15_model_comparison.md: {cache: false}

  fig_3_1_nonparametric_frf:
    cmd: python analysis/fig_3_1_nonparametric_frf.py
    deps:
      - analysis/fig_3_1_nonparametric_frf.py
      - src/qcar
      - results/fig_4_6_sine_test_rig.json
      - data/recordings
    params:
      - rig
      - sensors
      - identification
    outs:
      - figures/fig_3_1_nonparametric_frf.png: {cache: false}
      - results/fig_3_1_nonparametric_frf.json: {cache: false}

  eq_2_13_to_4_40_formulas:
    cmd: python analysis/eq_2_13_to_4_40_formulas.py
    deps:
      - analysis/eq_2_13_to_4_40_formulas.py
      - src/qcar
    params:
      - eq_2_13_to_4_40_formulas
    outs:
      - results/eq_2_13_to_4_40_formulas.json: {cache: false}
      - results/eq_2_13_to_4_40_formulas.md: {cache: false}

  eq_2_8_to_2_26_formulas:
    cmd: python analysis/eq_2_8_to_2_26_formulas.py
    deps:
      - analysis/eq_2_8_to_2_26_formulas.py
      - src/qcar
    params:
      - eq_2_8_to_2_26_formulas
    outs:
      - results/eq_2_8_to_2_26_formulas.json: {cache: false}

  eq_5_21_to_5_30_synthesis_formulas:
    cmd: python analysis/eq_5_21_to_5_30_synthesis_formulas.py
    deps:
      - analysis/eq_5_21_to_5_30_synthesis_formulas.py
      - src/qcar
    params:
      - eq_5_21_to_5_30_synthesis_formulas
    outs:
      - results/eq_5_21_to_5_30_synthesis_formulas.json: {cache: false}

  # The notebooks (jupytext .py sources) executed, with outputs, as .ipynb and
  # HTML; they read the results and figures below rather than recompute them.
  notebooks:
    cmd: python analysis/notebooks.py
    deps:
      - analysis/notebooks.py
      - src/qcar
      - notebooks/01_modelling.py
      - notebooks/02_identification.py
      - notebooks/03_hinf_control.py
      - notebooks/04_mujoco_rig.py
      - mjcf/quarter_car.xml
      - results/claims.json
      - results/eq_2_13_to_4_40_formulas.json
      - results/app_ab_model_consistency.json
      - results/fig_4_5_transient_response.json
      - results/fig_4_6_sine_test_rig.json
      - results/fig_3_1_nonparametric_frf.json
      - results/fig_4_3_to_4_15_model_comparison.json
      - results/tab_5_hinf_norms.json
      - results/tab_5_synthesis.json
      - results/mjcf_quarter_car.json
      - figures/fig_rig.png
      - figures/fig_4_14_all_acceleration.png
      - figures/fig_4_15_all_deflection.png
      - figures/fig_5_10_to_5_15_tuned.png
    params:
      - rig
      - sine_sum
      - mjcf_quarter_car
      - fig_4_7_bode_tuned
      - fig_4_5_transient_response
      - fig_4_6_sine_test_rig
      - tab_5_synthesis
      - eq_2_13_to_4_40_formulas
    outs:
      - notebooks/executed/01_modelling.ipynb: {cache: false}
      - notebooks/executed/01_modelling.html: {cache: false}
      - notebooks/executed/02_identification.ipynb: {cache: false}
      - notebooks/executed/02_identification.html: {cache: false}
      - notebooks/executed/03_hinf_control.ipynb: {cache: false}
      - notebooks/executed/03_hinf_control.html: {cache: false}
      - notebooks/executed/04_mujoco_rig.ipynb: {cache: false}
      - notebooks/executed/04_mujoco_rig.html: {cache: false}

  fig_4_6_identifiability:
    cmd: python analysis/fig_4_6_identifiability.py
    deps:
      - analysis/fig_4_6_identifiability.py
      - src/qcar
      - results/fig_4_6_sine_test_rig.json
    outs:
      - figures/fig_4_6_identifiability.png: {cache: false}

  n4sid_implementation_choice:
    cmd: python analysis/n4sid_implementation_choice.py
    deps:
      - analysis/n4sid_implementation_choice.py
      - src/qcar
      - results/fig_4_6_sine_test_rig.json
    params:
      - sensors
      - n4sid_implementation_choice
      - identification
    outs:
      - results/n4sid_implementation_choice.json: {cache: false}
      - results/n4sid_implementation_choice.md: {cache: false}

  # Statements of Chapters 2, 4, 5 and 6 checked from values, and Figs. 2.4, 2.5, 4.11.
  fig_2_4_amplitude_peaks:
    cmd: python analysis/fig_2_4_amplitude_peaks.py
    deps:
      - analysis/fig_2_4_amplitude_peaks.py
      - src/qcar
    params:
      - fig_2_4_amplitude_peaks
    outs:
      - figures/fig_2_4_amplitude_peaks.png: {cache: false}
      - results/fig_2_4_amplitude_peaks.json: {cache: false}

  fig_2_5_suspension_peaks:
    cmd: python analysis/fig_2_5_suspension_peaks.py
    deps:
      - analysis/fig_2_5_suspension_peaks.py
      - src/qcar
      - results/fig_4_6_sine_test_rig.json
    params:
      - fig_2_5_suspension_peaks
    outs:
      - figures/fig_2_5_suspension_peaks.png: {cache: false}
      - results/fig_2_5_suspension_peaks.json: {cache: false}

  fig_4_11_sine_sum_inputs:
    cmd: python analysis/fig_4_11_sine_sum_inputs.py
    deps:
      - analysis/fig_4_11_sine_sum_inputs.py
      - src/qcar
    params:
      - fig_4_11_sine_sum_inputs
      - identification
    outs:
      - figures/fig_4_11_sine_sum_inputs.png: {cache: false}
      - results/fig_4_11_sine_sum_inputs.json: {cache: false}

  tab_4_1_phase:
    cmd: python analysis/tab_4_1_phase.py
    deps:
      - analysis/tab_4_1_phase.py
      - src/qcar
      - results/fig_4_6_sine_test_rig.json
    params:
      - tab_4_1_phase
    outs:
      - results/tab_4_1_phase.json: {cache: false}

  eq_4_24_vs_4_28_dissipation:
    cmd: python analysis/eq_4_24_vs_4_28_dissipation.py
    deps:
      - analysis/eq_4_24_vs_4_28_dissipation.py
      - src/qcar
      - results/fig_4_6_sine_test_rig.json
      - data/recordings
    params:
      - rig
      - sensors
      - fig_4_6_sine_test_rig
      - identification
      - eq_4_24_vs_4_28_dissipation
    outs:
      - results/eq_4_24_vs_4_28_dissipation.json: {cache: false}

  eq_5_21_hinf_assumptions:
    cmd: python analysis/eq_5_21_hinf_assumptions.py
    deps:
      - analysis/eq_5_21_hinf_assumptions.py
      - src/qcar
    outs:
      - results/eq_5_21_hinf_assumptions.json: {cache: false}

  app_b_controller_realisability:
    cmd: python analysis/app_b_controller_realisability.py
    deps:
      - analysis/app_b_controller_realisability.py
      - src/qcar
    params:
      - rig
      - sensors
      - app_b_controller_realisability
    outs:
      - results/app_b_controller_realisability.json: {cache: false}

  tab_5_norm_reduction:
    cmd: python analysis/tab_5_norm_reduction.py
    deps:
      - analysis/tab_5_norm_reduction.py
      - src/qcar
    outs:
      - results/tab_5_norm_reduction.json: {cache: false}

  claims:
    cmd: python analysis/claims.py
    deps:
      - analysis/claims.py
      - paper/claims.yaml
      - src/qcar
      - results/tab_5_hinf_norms.json
      - results/app_ab_model_consistency.json
      - results/eq_4_46_transfer_functions.json
      - results/app_c_filter.json
      - results/fig_4_6_sine_test.json
      - results/fig_4_7_bode_tuned.json
      - results/mjcf_quarter_car.json
      - results/fig_4_6_sine_test_rig.json
      - results/fig_4_5_transient_response.json
      - results/fig_5_3_road_profiles.json
      - results/tab_5_synthesis.json
      - results/fig_5_4_to_5_9_mathematical.json
      - results/fig_5_10_to_5_15_tuned.json
      - results/fig_5_16_to_5_21_n4s4.json
      - results/fig_5_22_to_5_27_real_system.json
      - results/tab_6_2_controller_comparison.json
      - results/fig_4_3_to_4_15_model_comparison.json
      - results/eq_2_13_to_4_40_formulas.json
      - results/eq_2_8_to_2_26_formulas.json
      - results/eq_5_21_to_5_30_synthesis_formulas.json
      - results/tab_4_1_phase.json
      - results/eq_4_24_vs_4_28_dissipation.json
      - results/eq_5_21_hinf_assumptions.json
      - results/app_b_controller_realisability.json
      - results/tab_5_norm_reduction.json
    outs:
      - results/claims.json: {cache: false}
      - results/claims.md: {cache: false}

  # The replication report: the template's placeholders read these results and
  # figures (tests/test_report.py checks that the list covers them).  A PDF is
  # written beside the HTML only where a toolchain exists; it is not an output.
  paper:
    cmd: python analysis/paper.py
    deps:
      - analysis/paper.py
      - src/qcar
      - paper/replication.md
      - requirements.lock
      - results/claims.json
      - results/app_ab_model_consistency.json
      - results/app_c_filter.json
      - results/eq_2_13_to_4_40_formulas.json
      - results/eq_2_8_to_2_26_formulas.json
      - results/eq_5_21_to_5_30_synthesis_formulas.json
      - results/eq_4_46_transfer_functions.json
      - results/fig_3_1_nonparametric_frf.json
      - results/fig_4_3_to_4_15_model_comparison.json
      - results/fig_4_5_transient_response.json
      - results/fig_4_6_sine_test.json
      - results/fig_4_6_sine_test_rig.json
      - results/fig_4_7_bode_tuned.json
      - results/fig_5_3_road_profiles.json
      - results/fig_5_4_to_5_9_mathematical.json
      - results/fig_5_10_to_5_15_tuned.json
      - results/fig_5_16_to_5_21_n4s4.json
      - results/fig_5_22_to_5_27_real_system.json
      - results/mjcf_quarter_car.json
      - results/n4sid_implementation_choice.json
      - results/tab_5_hinf_norms.json
      - results/tab_5_synthesis.json
      - results/tab_6_2_controller_comparison.json
      - results/fig_2_4_amplitude_peaks.json
      - results/fig_2_5_suspension_peaks.json
      - results/fig_4_11_sine_sum_inputs.json
      - figures/fig_rig.png
      - figures/fig_2_4_amplitude_peaks.png
      - figures/fig_2_5_suspension_peaks.png
      - figures/fig_4_11_sine_sum_inputs.png
      - figures/fig_3_1_nonparametric_frf.png
      - figures/fig_4_3_mathematical_deflection.png
      - figures/fig_4_4_mathematical_acceleration.png
      - figures/fig_4_5_transient_response.png
      - figures/fig_4_6_sine_test.png
      - figures/fig_4_6_sine_test_rig.png
      - figures/fig_4_6_identifiability.png
      - figures/fig_4_7_bode_tuned.png
      - figures/fig_4_8_tuned_deflection.png
      - figures/fig_4_9_tuned_acceleration.png
      - figures/fig_4_12_n4s4_deflection.png
      - figures/fig_4_13_n4s4_acceleration.png
      - figures/fig_4_14_all_acceleration.png
      - figures/fig_4_15_all_deflection.png
      - figures/fig_5_3_road_profiles.png
      - figures/fig_5_4_to_5_9_mathematical.png
      - figures/fig_5_10_to_5_15_tuned.png
      - figures/fig_5_16_to_5_21_n4s4.png
      - figures/fig_5_22_to_5_27_real_system.png
      - figures/fig_5_22_to_5_27_rig_recordings.png
    params:
      - rig
      - fig_5_3_road_profiles
      - tab_5_synthesis
    outs:
      - paper/replication.html: {cache: false}
