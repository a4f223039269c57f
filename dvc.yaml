# Each stage depends on its script and the whole library (src/qcar, including
# the transcription data/thesis.yaml), so no library change can leave a stale
# result.  Every output is `cache: false`: results and figures are small and committed
# to git, so a reader sees them without running anything, and CI checks that
# a forced rebuild reproduces them byte for byte.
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
      - results/fig_4_6_sine_test_rig.json
    params:
      - rig
      - sensors
      - fig_5_3_road_profiles
      - fig_5_22_to_5_27_real_system
    outs:
      - figures/fig_5_22_to_5_27_real_system.png: {cache: false}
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
    params:
      - rig
      - sensors
      - fig_4_3_to_4_15_model_comparison
    outs:
      - figures/fig_4_3_to_4_15_model_comparison.png: {cache: false}
      - results/fig_4_3_to_4_15_model_comparison.json: {cache: false}
      - results/fig_4_3_to_4_15_model_comparison.md: {cache: false}

  fig_3_1_nonparametric_frf:
    cmd: python analysis/fig_3_1_nonparametric_frf.py
    deps:
      - analysis/fig_3_1_nonparametric_frf.py
      - src/qcar
      - results/fig_4_6_sine_test_rig.json
    params:
      - rig
      - sensors
      - fig_4_3_to_4_15_model_comparison
    outs:
      - figures/fig_3_1_nonparametric_frf.png: {cache: false}
      - results/fig_3_1_nonparametric_frf.json: {cache: false}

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
    outs:
      - results/claims.json: {cache: false}
      - results/claims.md: {cache: false}
