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
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
      - src/qcar/science/verify.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/parallel.py
    params:
      - src/qcar/data/thesis.yaml:
          - appendix_a.controller.A
          - appendix_a.controller.B
          - appendix_a.controller.C
          - appendix_a.controller.D
          - appendix_a.controller.printed_format
          - appendix_a.plant.A
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.C2
          - appendix_a.plant.D
          - appendix_a.plant.exact_entries
          - appendix_a.plant.printed_format
          - appendix_b.controller.A
          - appendix_b.controller.B
          - appendix_b.controller.C
          - appendix_b.controller.D
          - appendix_b.controller.printed_format
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_b.plant.exact_entries
          - appendix_b.plant.printed_format
          - appendix_c.controller.A
          - appendix_c.controller.B
          - appendix_c.controller.C
          - appendix_c.controller.D
          - appendix_c.controller.printed_format
          - appendix_c.n4s4.A
          - appendix_c.n4s4.B
          - appendix_c.n4s4.C
          - appendix_c.n4s4.D
          - appendix_c.n4s4.printed_format
          - appendix_c.n4s4_filtered.A
          - appendix_c.n4s4_filtered.B
          - appendix_c.n4s4_filtered.C
          - appendix_c.n4s4_filtered.D
          - appendix_c.n4s4_filtered.printed_format
          - hinf_norms.mathematical.closed_loop
          - hinf_norms.mathematical.open_loop
          - hinf_norms.n4s4.closed_loop
          - hinf_norms.n4s4.open_loop
          - hinf_norms.tuned.closed_loop
          - hinf_norms.tuned.open_loop
          - n4s4_design.pole_region_max_real_part
          - n4s4_design.pole_region_radius
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - results/tab_5_hinf_norms.json: {cache: false, persist: true}
      - results/tab_5_hinf_norms.md: {cache: false, persist: true}
      - results/reads/tab_5_hinf_norms.json: {cache: false, persist: true}

  app_ab_model_consistency:
    cmd: python analysis/app_ab_model_consistency.py
    deps:
      - analysis/app_ab_model_consistency.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/consistency.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
    params:
      - src/qcar/data/thesis.yaml:
          - appendix_a.controller.A
          - appendix_a.controller.B
          - appendix_a.controller.C
          - appendix_a.controller.D
          - appendix_a.controller.printed_format
          - appendix_a.plant.A
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.C2
          - appendix_a.plant.D
          - appendix_a.plant.exact_entries
          - appendix_a.plant.printed_format
          - appendix_b.controller.A
          - appendix_b.controller.B
          - appendix_b.controller.C
          - appendix_b.controller.D
          - appendix_b.controller.printed_format
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_b.plant.exact_entries
          - appendix_b.plant.printed_format
          - appendix_c.n4s4.A
          - appendix_c.n4s4.C
          - appendix_c.n4s4_filtered.A
          - transfer_functions.denominator
          - transfer_functions.exact_entries
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - results/app_ab_model_consistency.json: {cache: false, persist: true}
      - results/app_ab_model_consistency.md: {cache: false, persist: true}
      - results/reads/app_ab_model_consistency.json: {cache: false, persist: true}

  eq_4_46_transfer_functions:
    cmd: python analysis/eq_4_46_transfer_functions.py
    deps:
      - analysis/eq_4_46_transfer_functions.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/consistency.py
      - src/qcar/science/frf.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
    params:
      - src/qcar/data/thesis.yaml:
          - appendix_b.controller.A
          - appendix_b.controller.B
          - appendix_b.controller.C
          - appendix_b.controller.D
          - appendix_b.controller.printed_format
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_b.plant.exact_entries
          - appendix_b.plant.printed_format
          - transfer_functions.TF11
          - transfer_functions.TF12
          - transfer_functions.TF21
          - transfer_functions.TF22
          - transfer_functions.denominator
          - transfer_functions.exact_entries
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - results/eq_4_46_transfer_functions.json: {cache: false, persist: true}
      - results/eq_4_46_transfer_functions.md: {cache: false, persist: true}
      - results/reads/eq_4_46_transfer_functions.json: {cache: false, persist: true}

  app_c_filter:
    cmd: python analysis/app_c_filter.py
    deps:
      - analysis/app_c_filter.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/frf.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
      - src/qcar/science/verify.py
    params:
      - app_c_filter
      - src/qcar/data/thesis.yaml:
          - appendix_c.controller.A
          - appendix_c.controller.B
          - appendix_c.controller.C
          - appendix_c.controller.D
          - appendix_c.controller.printed_format
          - appendix_c.n4s4.A
          - appendix_c.n4s4.B
          - appendix_c.n4s4.C
          - appendix_c.n4s4.D
          - appendix_c.n4s4.printed_format
          - appendix_c.n4s4_filtered.A
          - appendix_c.n4s4_filtered.B
          - appendix_c.n4s4_filtered.C
          - appendix_c.n4s4_filtered.D
          - appendix_c.n4s4_filtered.printed_format
    outs:
      - results/app_c_filter.json: {cache: false, persist: true}
      - results/reads/app_c_filter.json: {cache: false, persist: true}

  fig_4_6_sine_test:
    cmd: python analysis/fig_4_6_sine_test.py
    deps:
      - analysis/fig_4_6_sine_test.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/series.py
      - src/qcar/repro/standin.py
      - src/qcar/science/__init__.py
      - src/qcar/science/frf.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/sensors.py
      - results/fig_4_6_sine_test_rig.json
    params:
      - fig_4_6_sine_test
      - src/qcar/data/thesis.yaml:
          - appendix_a.controller.A
          - appendix_a.controller.B
          - appendix_a.controller.C
          - appendix_a.controller.D
          - appendix_a.controller.printed_format
          - appendix_a.plant.A
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.C2
          - appendix_a.plant.D
          - appendix_a.plant.exact_entries
          - appendix_a.plant.printed_format
          - appendix_b.controller.A
          - appendix_b.controller.B
          - appendix_b.controller.C
          - appendix_b.controller.D
          - appendix_b.controller.printed_format
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_b.plant.exact_entries
          - appendix_b.plant.printed_format
          - appendix_c.n4s4.A
          - appendix_c.n4s4.B
          - appendix_c.n4s4.C
          - appendix_c.n4s4.D
          - sine_test.band_rad_s
          - sine_test.table_4_1
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - figures/fig_4_6_sine_test.png: {cache: false, persist: true}
      - results/fig_4_6_sine_test.json: {cache: false, persist: true}
      - results/fig_4_6_sine_test_table_4_1.csv: {cache: false, persist: true}
      - results/reads/fig_4_6_sine_test.json: {cache: false, persist: true}

  fig_4_7_bode_tuned:
    cmd: python analysis/fig_4_7_bode_tuned.py
    deps:
      - analysis/fig_4_7_bode_tuned.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/frf.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/thesis.py
    params:
      - fig_4_7_bode_tuned
      - src/qcar/data/thesis.yaml:
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - figures/fig_4_7_bode_tuned.png: {cache: false, persist: true}
      - results/fig_4_7_bode_tuned.json: {cache: false, persist: true}
      - results/reads/fig_4_7_bode_tuned.json: {cache: false, persist: true}

  mjcf_quarter_car:
    cmd: python analysis/mjcf_quarter_car.py
    deps:
      - analysis/mjcf_quarter_car.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/mjcfdoc.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/models.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
    params:
      - mjcf_quarter_car
      - rig
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - mjcf/quarter_car.xml: {cache: false, persist: true}
      - mjcf/quarter_car_servo_road.xml: {cache: false, persist: true}
      - mjcf/scene.xml: {cache: false, persist: true}
      - mjcf/scene_servo_road.xml: {cache: false, persist: true}
      - mjcf/README.md: {cache: false, persist: true}
      - results/mjcf_quarter_car.json: {cache: false, persist: true}
      - results/reads/mjcf_quarter_car.json: {cache: false, persist: true}

  # The rendering needs a headless OpenGL (EGL or OSMesa); without one the
  # script keeps the committed picture, which `persist` stops DVC deleting.
  fig_rig:
    cmd: python analysis/fig_rig.py
    deps:
      - analysis/fig_rig.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/thesis.py
      - mjcf/quarter_car.xml
      - mjcf/scene.xml
    params:
      - fig_rig
    outs:
      - figures/fig_rig.png: {cache: false, persist: true}
      - results/reads/fig_rig.json: {cache: false, persist: true}

  fig_4_6_sine_test_rig:
    cmd: python analysis/fig_4_6_sine_test_rig.py
    deps:
      - analysis/fig_4_6_sine_test_rig.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/datasource.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/standin.py
      - src/qcar/science/__init__.py
      - src/qcar/science/frf.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/fit.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
      - data/recordings
    params:
      - rig
      - sensors
      - sine_test
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - sine_test.duration_s
          - sine_test.repeats
          - sine_test.table_4_1
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - figures/fig_4_6_sine_test_rig.png: {cache: false, persist: true}
      - results/fig_4_6_sine_test_rig.json: {cache: false, persist: true}
      - results/reads/fig_4_6_sine_test_rig.json: {cache: false, persist: true}

  fig_4_5_transient_response:
    cmd: python analysis/fig_4_5_transient_response.py
    deps:
      - analysis/fig_4_5_transient_response.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/series.py
      - src/qcar/repro/standin.py
      - src/qcar/science/__init__.py
      - src/qcar/science/models.py
      - src/qcar/science/thesis.py
      - src/qcar/science/transient.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
      - results/fig_4_6_sine_test_rig.json
    params:
      - rig
      - sensors
      - step_test
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - statements.step_response_damping_ratio
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - figures/fig_4_5_transient_response.png: {cache: false, persist: true}
      - results/fig_4_5_transient_response.json: {cache: false, persist: true}
      - results/fig_4_5_transient_response.csv: {cache: false, persist: true}
      - results/reads/fig_4_5_transient_response.json: {cache: false, persist: true}

  fig_5_3_road_profiles:
    cmd: python analysis/fig_5_3_road_profiles.py
    deps:
      - analysis/fig_5_3_road_profiles.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/models.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
    params:
      - road_test
      - src/qcar/data/thesis.yaml:
          - road_profiles.n_sines
    outs:
      - figures/fig_5_3_road_profiles.png: {cache: false, persist: true}
      - results/fig_5_3_road_profiles.json: {cache: false, persist: true}
      - results/reads/fig_5_3_road_profiles.json: {cache: false, persist: true}

  tab_5_synthesis:
    cmd: python analysis/tab_5_synthesis.py
    deps:
      - analysis/tab_5_synthesis.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/lmi.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/synthesis.py
      - src/qcar/science/thesis.py
      - src/qcar/science/verify.py
      - results/tab_5_hinf_norms.json
    params:
      - tab_5_synthesis
      - src/qcar/data/thesis.yaml:
          - appendix_a.controller.A
          - appendix_a.controller.B
          - appendix_a.controller.C
          - appendix_a.controller.D
          - appendix_a.controller.printed_format
          - appendix_a.plant.A
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.C2
          - appendix_a.plant.D
          - appendix_a.plant.exact_entries
          - appendix_a.plant.printed_format
          - appendix_b.controller.A
          - appendix_b.controller.B
          - appendix_b.controller.C
          - appendix_b.controller.D
          - appendix_b.controller.printed_format
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_b.plant.exact_entries
          - appendix_b.plant.printed_format
          - appendix_c.controller.A
          - appendix_c.controller.B
          - appendix_c.controller.C
          - appendix_c.controller.D
          - appendix_c.controller.printed_format
          - appendix_c.n4s4.A
          - appendix_c.n4s4.B
          - appendix_c.n4s4.C
          - appendix_c.n4s4.D
          - appendix_c.n4s4.printed_format
          - appendix_c.n4s4_filtered.A
          - appendix_c.n4s4_filtered.B
          - appendix_c.n4s4_filtered.C
          - appendix_c.n4s4_filtered.D
          - appendix_c.n4s4_filtered.printed_format
          - hinf_norms.mathematical.closed_loop
          - hinf_norms.n4s4.closed_loop
          - hinf_norms.tuned.closed_loop
          - n4s4_design.pole_region_max_real_part
          - n4s4_design.pole_region_radius
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - results/tab_5_synthesis.json: {cache: false, persist: true}
      - results/tab_5_synthesis.md: {cache: false, persist: true}
      - results/reads/tab_5_synthesis.json: {cache: false, persist: true}

  fig_5_4_to_5_9_mathematical:
    cmd: python analysis/fig_5_4_to_5_9_mathematical.py
    deps:
      - analysis/fig_5_4_to_5_9_mathematical.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/roadtests.py
      - src/qcar/repro/series.py
      - src/qcar/science/__init__.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/roadtest.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
      - results/tab_5_synthesis.json
    params:
      - rig
      - road_test
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - actuator_xtb38.max_velocity_m_s
          - actuator_xtb38.peak_acceleration_m_s2
          - actuator_xtb38.peak_force_N
          - appendix_a.controller.A
          - appendix_a.controller.B
          - appendix_a.controller.C
          - appendix_a.controller.D
          - appendix_a.controller.printed_format
          - appendix_a.plant.A
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.C2
          - appendix_a.plant.D
          - appendix_a.plant.exact_entries
          - appendix_a.plant.printed_format
          - captions.fig_5_4
          - captions.fig_5_5
          - captions.fig_5_6
          - captions.fig_5_7
          - captions.fig_5_8
          - captions.fig_5_9
          - road_profiles.n_sines
    outs:
      - figures/fig_5_4_to_5_9_mathematical.png: {cache: false, persist: true}
      - results/fig_5_4_to_5_9_mathematical.json: {cache: false, persist: true}
      - results/fig_5_4_mathematical_input1_deflection.json: {cache: false, persist: true}
      - results/fig_5_4_mathematical_input1_deflection.csv: {cache: false, persist: true}
      - results/fig_5_5_mathematical_input1_performance.json: {cache: false, persist: true}
      - results/fig_5_5_mathematical_input1_performance.csv: {cache: false, persist: true}
      - results/fig_5_6_mathematical_input1_control.json: {cache: false, persist: true}
      - results/fig_5_6_mathematical_input1_control.csv: {cache: false, persist: true}
      - results/fig_5_7_mathematical_input2_deflection.json: {cache: false, persist: true}
      - results/fig_5_7_mathematical_input2_deflection.csv: {cache: false, persist: true}
      - results/fig_5_8_mathematical_input2_performance.json: {cache: false, persist: true}
      - results/fig_5_8_mathematical_input2_performance.csv: {cache: false, persist: true}
      - results/fig_5_9_mathematical_input2_control.json: {cache: false, persist: true}
      - results/fig_5_9_mathematical_input2_control.csv: {cache: false, persist: true}
      - results/reads/fig_5_4_to_5_9_mathematical.json: {cache: false, persist: true}

  fig_5_10_to_5_15_tuned:
    cmd: python analysis/fig_5_10_to_5_15_tuned.py
    deps:
      - analysis/fig_5_10_to_5_15_tuned.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/roadtests.py
      - src/qcar/repro/series.py
      - src/qcar/science/__init__.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/roadtest.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
      - results/tab_5_synthesis.json
    params:
      - rig
      - road_test
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - actuator_xtb38.max_velocity_m_s
          - actuator_xtb38.peak_acceleration_m_s2
          - actuator_xtb38.peak_force_N
          - appendix_b.controller.A
          - appendix_b.controller.B
          - appendix_b.controller.C
          - appendix_b.controller.D
          - appendix_b.controller.printed_format
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_b.plant.exact_entries
          - appendix_b.plant.printed_format
          - captions.fig_5_10
          - captions.fig_5_11
          - captions.fig_5_12
          - captions.fig_5_13
          - captions.fig_5_14
          - captions.fig_5_15
          - road_profiles.n_sines
    outs:
      - figures/fig_5_10_to_5_15_tuned.png: {cache: false, persist: true}
      - results/fig_5_10_to_5_15_tuned.json: {cache: false, persist: true}
      - results/fig_5_10_tuned_input1_deflection.json: {cache: false, persist: true}
      - results/fig_5_10_tuned_input1_deflection.csv: {cache: false, persist: true}
      - results/fig_5_11_tuned_input1_performance.json: {cache: false, persist: true}
      - results/fig_5_11_tuned_input1_performance.csv: {cache: false, persist: true}
      - results/fig_5_12_tuned_input1_control.json: {cache: false, persist: true}
      - results/fig_5_12_tuned_input1_control.csv: {cache: false, persist: true}
      - results/fig_5_13_tuned_input2_deflection.json: {cache: false, persist: true}
      - results/fig_5_13_tuned_input2_deflection.csv: {cache: false, persist: true}
      - results/fig_5_14_tuned_input2_performance.json: {cache: false, persist: true}
      - results/fig_5_14_tuned_input2_performance.csv: {cache: false, persist: true}
      - results/fig_5_15_tuned_input2_control.json: {cache: false, persist: true}
      - results/fig_5_15_tuned_input2_control.csv: {cache: false, persist: true}
      - results/reads/fig_5_10_to_5_15_tuned.json: {cache: false, persist: true}

  fig_5_16_to_5_21_n4s4:
    cmd: python analysis/fig_5_16_to_5_21_n4s4.py
    deps:
      - analysis/fig_5_16_to_5_21_n4s4.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/roadtests.py
      - src/qcar/repro/series.py
      - src/qcar/science/__init__.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/roadtest.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
      - results/tab_5_synthesis.json
    params:
      - rig
      - road_test
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - actuator_xtb38.max_velocity_m_s
          - actuator_xtb38.peak_acceleration_m_s2
          - actuator_xtb38.peak_force_N
          - appendix_c.controller.A
          - appendix_c.controller.B
          - appendix_c.controller.C
          - appendix_c.controller.D
          - appendix_c.controller.printed_format
          - appendix_c.n4s4.A
          - appendix_c.n4s4.B
          - appendix_c.n4s4.C
          - appendix_c.n4s4.D
          - appendix_c.n4s4.printed_format
          - appendix_c.n4s4_filtered.A
          - appendix_c.n4s4_filtered.B
          - appendix_c.n4s4_filtered.C
          - appendix_c.n4s4_filtered.D
          - appendix_c.n4s4_filtered.printed_format
          - captions.fig_5_16
          - captions.fig_5_17
          - captions.fig_5_18
          - captions.fig_5_19
          - captions.fig_5_20
          - captions.fig_5_21
          - road_profiles.n_sines
    outs:
      - figures/fig_5_16_to_5_21_n4s4.png: {cache: false, persist: true}
      - results/fig_5_16_to_5_21_n4s4.json: {cache: false, persist: true}
      - results/fig_5_16_n4s4_input1_deflection.json: {cache: false, persist: true}
      - results/fig_5_16_n4s4_input1_deflection.csv: {cache: false, persist: true}
      - results/fig_5_17_n4s4_input1_performance.json: {cache: false, persist: true}
      - results/fig_5_17_n4s4_input1_performance.csv: {cache: false, persist: true}
      - results/fig_5_18_n4s4_input1_control.json: {cache: false, persist: true}
      - results/fig_5_18_n4s4_input1_control.csv: {cache: false, persist: true}
      - results/fig_5_19_n4s4_input2_deflection.json: {cache: false, persist: true}
      - results/fig_5_19_n4s4_input2_deflection.csv: {cache: false, persist: true}
      - results/fig_5_20_n4s4_input2_performance.json: {cache: false, persist: true}
      - results/fig_5_20_n4s4_input2_performance.csv: {cache: false, persist: true}
      - results/fig_5_21_n4s4_input2_control.json: {cache: false, persist: true}
      - results/fig_5_21_n4s4_input2_control.csv: {cache: false, persist: true}
      - results/reads/fig_5_16_to_5_21_n4s4.json: {cache: false, persist: true}

  fig_5_22_to_5_27_real_system:
    cmd: python analysis/fig_5_22_to_5_27_real_system.py
    deps:
      - analysis/fig_5_22_to_5_27_real_system.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/datasource.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/roadtests.py
      - src/qcar/repro/series.py
      - src/qcar/repro/standin.py
      - src/qcar/science/__init__.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/synthesis.py
      - src/qcar/science/thesis.py
      - src/qcar/science/verify.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/roadtest.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
      - data/recordings
      - results/fig_4_6_sine_test_rig.json
    params:
      - fig_5_22_to_5_27_real_system
      - rig
      - road_test
      - sensors
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - actuator_xtb38.max_velocity_m_s
          - actuator_xtb38.peak_acceleration_m_s2
          - actuator_xtb38.peak_force_N
          - appendix_c.controller.A
          - appendix_c.controller.B
          - appendix_c.controller.C
          - appendix_c.controller.D
          - captions.fig_5_22
          - captions.fig_5_23
          - captions.fig_5_24
          - captions.fig_5_25
          - captions.fig_5_26
          - captions.fig_5_27
          - road_profiles.n_sines
    outs:
      - figures/fig_5_22_to_5_27_real_system.png: {cache: false, persist: true}
      - figures/fig_5_22_to_5_27_rig_recordings.png: {cache: false, persist: true}
      - results/fig_5_22_to_5_27_real_system.json: {cache: false, persist: true}
      - results/fig_5_22_real_system_input1_deflection.json: {cache: false, persist: true}
      - results/fig_5_22_real_system_input1_deflection.csv: {cache: false, persist: true}
      - results/fig_5_23_real_system_input1_performance.json: {cache: false, persist: true}
      - results/fig_5_23_real_system_input1_performance.csv: {cache: false, persist: true}
      - results/fig_5_24_real_system_input1_control.json: {cache: false, persist: true}
      - results/fig_5_24_real_system_input1_control.csv: {cache: false, persist: true}
      - results/fig_5_25_real_system_input2_deflection.json: {cache: false, persist: true}
      - results/fig_5_25_real_system_input2_deflection.csv: {cache: false, persist: true}
      - results/fig_5_26_real_system_input2_performance.json: {cache: false, persist: true}
      - results/fig_5_26_real_system_input2_performance.csv: {cache: false, persist: true}
      - results/fig_5_27_real_system_input2_control.json: {cache: false, persist: true}
      - results/fig_5_27_real_system_input2_control.csv: {cache: false, persist: true}
      - results/reads/fig_5_22_to_5_27_real_system.json: {cache: false, persist: true}

  # Figs. 5.4-5.27, one file each, drawn from the data the four road-test
  # stages above saved (``dvc repro fig_5_4_to_5_27@fig_5_7`` draws Fig. 5.7
  # alone); the stages' grids stay as overviews.
  fig_5_4_to_5_27:
    foreach: {fig_5_4: mathematical_input1_deflection, fig_5_5: mathematical_input1_performance, fig_5_6: mathematical_input1_control, fig_5_7: mathematical_input2_deflection, fig_5_8: mathematical_input2_performance, fig_5_9: mathematical_input2_control, fig_5_10: tuned_input1_deflection, fig_5_11: tuned_input1_performance, fig_5_12: tuned_input1_control, fig_5_13: tuned_input2_deflection, fig_5_14: tuned_input2_performance, fig_5_15: tuned_input2_control, fig_5_16: n4s4_input1_deflection, fig_5_17: n4s4_input1_performance, fig_5_18: n4s4_input1_control, fig_5_19: n4s4_input2_deflection, fig_5_20: n4s4_input2_performance, fig_5_21: n4s4_input2_control, fig_5_22: real_system_input1_deflection, fig_5_23: real_system_input1_performance, fig_5_24: real_system_input1_control, fig_5_25: real_system_input2_deflection, fig_5_26: real_system_input2_performance, fig_5_27: real_system_input2_control}
    do:
      cmd: python analysis/fig_5_4_to_5_27.py ${key}_${item}
      deps:
        - analysis/fig_5_4_to_5_27.py
        - src/qcar/__init__.py
        - src/qcar/repro/__init__.py
        - src/qcar/repro/panels.py
        - src/qcar/repro/paths.py
        - src/qcar/repro/plotting.py
        - src/qcar/repro/reads.py
        - src/qcar/repro/results.py
        - src/qcar/repro/series.py
        - src/qcar/science/__init__.py
        - src/qcar/science/thesis.py
        - results/${key}_${item}.json
        - results/${key}_${item}.csv
      outs:
        - figures/${key}_${item}.png: {cache: false, persist: true}
        - results/reads/fig_5_4_to_5_27@${key}.json: {cache: false, persist: true}

  tab_6_2_controller_comparison:
    cmd: python analysis/tab_6_2_controller_comparison.py
    deps:
      - analysis/tab_6_2_controller_comparison.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/roadtests.py
      - src/qcar/repro/series.py
      - src/qcar/repro/standin.py
      - src/qcar/science/__init__.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/loworder.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/synthesis.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/roadtest.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
      - results/fig_4_6_sine_test_rig.json
      - results/fig_5_22_to_5_27_real_system.json
    params:
      - rig
      - road_test
      - sensors
      - tab_6_2_controller_comparison
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - actuator_xtb38.max_velocity_m_s
          - actuator_xtb38.peak_acceleration_m_s2
          - actuator_xtb38.peak_force_N
          - road_profiles.n_sines
    outs:
      - results/tab_6_2_controller_comparison.json: {cache: false, persist: true}
      - results/tab_6_2_controller_comparison.md: {cache: false, persist: true}
      - results/reads/tab_6_2_controller_comparison.json: {cache: false, persist: true}

  robustness_mu:
    cmd: python analysis/robustness_mu.py
    deps:
      - analysis/robustness_mu.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/roadtests.py
      - src/qcar/repro/series.py
      - src/qcar/repro/standin.py
      - src/qcar/repro/uncertainty.py
      - src/qcar/science/__init__.py
      - src/qcar/science/consistency.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/mu.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/robust.py
      - src/qcar/science/thesis.py
      - src/qcar/science/uncertain.py
      - src/qcar/science/verify.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/roadtest.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
      - results/fig_4_6_sine_test_rig.json
      - results/tab_5_synthesis.json
      - results/fig_5_22_to_5_27_real_system.json
      - results/tab_6_2_controller_comparison.json
    params:
      - rig
      - road_test
      - robustness_mu
      - sensors
      - uncertainty
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - actuator_xtb38.max_velocity_m_s
          - actuator_xtb38.peak_acceleration_m_s2
          - actuator_xtb38.peak_force_N
          - appendix_a.controller.A
          - appendix_a.controller.B
          - appendix_a.controller.C
          - appendix_a.controller.D
          - appendix_b.controller.A
          - appendix_b.controller.B
          - appendix_b.controller.C
          - appendix_b.controller.D
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.printed_format
          - appendix_c.controller.A
          - appendix_c.controller.B
          - appendix_c.controller.C
          - appendix_c.controller.D
          - road_profiles.n_sines
          - transfer_functions.denominator
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - figures/fig_6_2_robustness_mu.png: {cache: false, persist: true}
      - results/robustness_mu.json: {cache: false, persist: true}
      - results/reads/robustness_mu.json: {cache: false, persist: true}

  fig_4_3_to_4_15_model_comparison:
    cmd: python analysis/fig_4_3_to_4_15_model_comparison.py
    deps:
      - analysis/fig_4_3_to_4_15_model_comparison.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/datasource.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/standin.py
      - src/qcar/science/__init__.py
      - src/qcar/science/ident.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
      - results/fig_4_6_sine_test_rig.json
      - data/recordings
    params:
      - identification
      - rig
      - sensors
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - appendix_a.plant.A
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.C2
          - appendix_a.plant.D
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_c.n4s4.A
          - appendix_c.n4s4.B
          - appendix_c.n4s4.C
          - appendix_c.n4s4.D
          - table_4_2
    outs:
      - figures/fig_4_3_mathematical_deflection.png: {cache: false, persist: true}
      - figures/fig_4_4_mathematical_acceleration.png: {cache: false, persist: true}
      - figures/fig_4_8_tuned_deflection.png: {cache: false, persist: true}
      - figures/fig_4_9_tuned_acceleration.png: {cache: false, persist: true}
      - figures/fig_4_12_n4s4_deflection.png: {cache: false, persist: true}
      - figures/fig_4_13_n4s4_acceleration.png: {cache: false, persist: true}
      - figures/fig_4_14_all_acceleration.png: {cache: false, persist: true}
      - figures/fig_4_15_all_deflection.png: {cache: false, persist: true}
      - results/fig_4_3_to_4_15_model_comparison.json: {cache: false, persist: true}
      - results/tab_4_2_model_errors.md: {cache: false, persist: true}
      - results/reads/fig_4_3_to_4_15_model_comparison.json: {cache: false, persist: true}

  fig_3_1_nonparametric_frf:
    cmd: python analysis/fig_3_1_nonparametric_frf.py
    deps:
      - analysis/fig_3_1_nonparametric_frf.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/datasource.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/standin.py
      - src/qcar/science/__init__.py
      - src/qcar/science/frf.py
      - src/qcar/science/ident.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
      - results/fig_4_6_sine_test_rig.json
      - data/recordings
    params:
      - identification
      - rig
      - sensors
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
    outs:
      - figures/fig_3_1_nonparametric_frf.png: {cache: false, persist: true}
      - results/fig_3_1_nonparametric_frf.json: {cache: false, persist: true}
      - results/reads/fig_3_1_nonparametric_frf.json: {cache: false, persist: true}

  eq_2_13_to_4_40_formulas:
    cmd: python analysis/eq_2_13_to_4_40_formulas.py
    deps:
      - analysis/eq_2_13_to_4_40_formulas.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/consistency.py
      - src/qcar/science/derivation.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
    params:
      - eq_2_13_to_4_40_formulas
      - src/qcar/data/thesis.yaml:
          - appendix_a.controller.A
          - appendix_a.controller.B
          - appendix_a.controller.C
          - appendix_a.controller.D
          - appendix_a.controller.printed_format
          - appendix_a.plant.A
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.C2
          - appendix_a.plant.D
          - appendix_a.plant.exact_entries
          - appendix_a.plant.printed_format
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - results/eq_2_13_to_4_40_formulas.json: {cache: false, persist: true}
      - results/eq_2_13_to_4_40_formulas.md: {cache: false, persist: true}
      - results/reads/eq_2_13_to_4_40_formulas.json: {cache: false, persist: true}

  eq_2_8_to_2_26_formulas:
    cmd: python analysis/eq_2_8_to_2_26_formulas.py
    deps:
      - analysis/eq_2_8_to_2_26_formulas.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/printed_formulas.py
      - src/qcar/science/synthesis.py
      - src/qcar/science/thesis.py
    params:
      - eq_2_8_to_2_26_formulas
      - src/qcar/data/thesis.yaml:
          - phase_angle.at_infinity_deg
          - phase_angle.at_natural_frequency_deg
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - results/eq_2_8_to_2_26_formulas.json: {cache: false, persist: true}
      - results/reads/eq_2_8_to_2_26_formulas.json: {cache: false, persist: true}

  eq_5_21_to_5_30_synthesis_formulas:
    cmd: python analysis/eq_5_21_to_5_30_synthesis_formulas.py
    deps:
      - analysis/eq_5_21_to_5_30_synthesis_formulas.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/printed_formulas.py
      - src/qcar/science/synthesis.py
      - src/qcar/science/thesis.py
    params:
      - eq_5_21_to_5_30_synthesis_formulas
      - src/qcar/data/thesis.yaml:
          - appendix_a.controller.D
          - appendix_b.controller.D
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_c.controller.D
    outs:
      - results/eq_5_21_to_5_30_synthesis_formulas.json: {cache: false, persist: true}
      - results/reads/eq_5_21_to_5_30_synthesis_formulas.json: {cache: false, persist: true}

  # The notebooks (jupytext .py sources) executed, with outputs, as .ipynb and
  # HTML; they read the results and figures below rather than recompute them.
  notebooks:
    cmd: python analysis/notebooks.py
    deps:
      - analysis/notebooks.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/claims.py
      - src/qcar/repro/montecarlo.py
      - src/qcar/repro/notebooks.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/roadtests.py
      - src/qcar/repro/series.py
      - src/qcar/repro/standin.py
      - src/qcar/repro/uncertainty.py
      - src/qcar/science/__init__.py
      - src/qcar/science/consistency.py
      - src/qcar/science/derivation.py
      - src/qcar/science/frf.py
      - src/qcar/science/ident.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/lmi.py
      - src/qcar/science/models.py
      - src/qcar/science/mu.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/robust.py
      - src/qcar/science/synthesis.py
      - src/qcar/science/thesis.py
      - src/qcar/science/transient.py
      - src/qcar/science/uncertain.py
      - src/qcar/science/verify.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/fit.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/roadtest.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/study.py
      - src/qcar/sim/sweep.py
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
      - results/robustness_mu.json
      - results/montecarlo_roadtests.json
      - figures/fig_rig.png
      - figures/fig_4_14_all_acceleration.png
      - figures/fig_4_15_all_deflection.png
      - figures/fig_5_10_to_5_15_tuned.png
      - figures/fig_6_2_robustness_mu.png
      - figures/fig_6_2_montecarlo_roadtests.png
      - figures/fig_5_22_to_5_27_real_system.png
    params:
      - eq_2_13_to_4_40_formulas
      - fig_4_7_bode_tuned
      - identification
      - mjcf_quarter_car
      - montecarlo_roadtests
      - rig
      - road_test
      - sensors
      - sine_sum
      - sine_test
      - step_test
      - tab_5_synthesis
      - uncertainty
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - actuator_xtb38.max_velocity_m_s
          - actuator_xtb38.peak_acceleration_m_s2
          - actuator_xtb38.peak_force_N
          - appendix_a.controller.A
          - appendix_a.controller.B
          - appendix_a.controller.C
          - appendix_a.controller.D
          - appendix_a.controller.printed_format
          - appendix_a.plant.A
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.C2
          - appendix_a.plant.D
          - appendix_a.plant.exact_entries
          - appendix_a.plant.printed_format
          - appendix_b.controller.A
          - appendix_b.controller.B
          - appendix_b.controller.C
          - appendix_b.controller.D
          - appendix_b.controller.printed_format
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_b.plant.exact_entries
          - appendix_b.plant.printed_format
          - appendix_c.controller.A
          - appendix_c.controller.B
          - appendix_c.controller.C
          - appendix_c.controller.D
          - appendix_c.controller.printed_format
          - appendix_c.n4s4.A
          - appendix_c.n4s4.B
          - appendix_c.n4s4.C
          - appendix_c.n4s4.D
          - appendix_c.n4s4.printed_format
          - appendix_c.n4s4_filtered.A
          - appendix_c.n4s4_filtered.B
          - appendix_c.n4s4_filtered.C
          - appendix_c.n4s4_filtered.D
          - appendix_c.n4s4_filtered.printed_format
          - hinf_norms.mathematical.closed_loop
          - hinf_norms.mathematical.open_loop
          - hinf_norms.n4s4.closed_loop
          - hinf_norms.n4s4.open_loop
          - hinf_norms.tuned.closed_loop
          - hinf_norms.tuned.open_loop
          - road_profiles.n_sines
          - sine_test.duration_s
          - sine_test.table_4_1
          - statements.step_response_damping_ratio.source
          - table_4_2.mathematical
          - table_4_2.n4s4
          - table_4_2.tuned
          - transfer_functions.denominator
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - notebooks/executed/01_modelling.ipynb: {cache: false, persist: true}
      - notebooks/executed/01_modelling.html: {cache: false, persist: true}
      - notebooks/executed/02_identification.ipynb: {cache: false, persist: true}
      - notebooks/executed/02_identification.html: {cache: false, persist: true}
      - notebooks/executed/03_hinf_control.ipynb: {cache: false, persist: true}
      - notebooks/executed/03_hinf_control.html: {cache: false, persist: true}
      - notebooks/executed/04_mujoco_rig.ipynb: {cache: false, persist: true}
      - notebooks/executed/04_mujoco_rig.html: {cache: false, persist: true}
      - results/reads/notebooks.json: {cache: false, persist: true}

  fig_4_6_identifiability:
    cmd: python analysis/fig_4_6_identifiability.py
    deps:
      - analysis/fig_4_6_identifiability.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/thesis.py
      - results/fig_4_6_sine_test_rig.json
    outs:
      - figures/fig_4_6_identifiability.png: {cache: false, persist: true}
      - results/reads/fig_4_6_identifiability.json: {cache: false, persist: true}

  n4sid_implementation_choice:
    cmd: python analysis/n4sid_implementation_choice.py
    deps:
      - analysis/n4sid_implementation_choice.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/standin.py
      - src/qcar/science/__init__.py
      - src/qcar/science/ident.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
      - results/fig_4_6_sine_test_rig.json
    params:
      - identification
      - n4sid_implementation_choice
      - sensors
    outs:
      - results/n4sid_implementation_choice.json: {cache: false, persist: true}
      - results/n4sid_implementation_choice.md: {cache: false, persist: true}
      - results/reads/n4sid_implementation_choice.json: {cache: false, persist: true}

  # Statements of Chapters 2, 4, 5 and 6 checked from values, and Figs. 2.4, 2.5, 4.11.
  fig_2_4_amplitude_peaks:
    cmd: python analysis/fig_2_4_amplitude_peaks.py
    deps:
      - analysis/fig_2_4_amplitude_peaks.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/derivation.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/thesis.py
    params:
      - fig_2_4_amplitude_peaks
    outs:
      - figures/fig_2_4_amplitude_peaks.png: {cache: false, persist: true}
      - results/fig_2_4_amplitude_peaks.json: {cache: false, persist: true}
      - results/reads/fig_2_4_amplitude_peaks.json: {cache: false, persist: true}

  fig_2_5_suspension_peaks:
    cmd: python analysis/fig_2_5_suspension_peaks.py
    deps:
      - analysis/fig_2_5_suspension_peaks.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/standin.py
      - src/qcar/science/__init__.py
      - src/qcar/science/consistency.py
      - src/qcar/science/frf.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/sensors.py
      - results/fig_4_6_sine_test_rig.json
    params:
      - fig_2_5_suspension_peaks
      - src/qcar/data/thesis.yaml:
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - figures/fig_2_5_suspension_peaks.png: {cache: false, persist: true}
      - results/fig_2_5_suspension_peaks.json: {cache: false, persist: true}
      - results/reads/fig_2_5_suspension_peaks.json: {cache: false, persist: true}

  fig_4_11_sine_sum_inputs:
    cmd: python analysis/fig_4_11_sine_sum_inputs.py
    deps:
      - analysis/fig_4_11_sine_sum_inputs.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/models.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
    params:
      - fig_4_11_sine_sum_inputs
      - identification
    outs:
      - figures/fig_4_11_sine_sum_inputs.png: {cache: false, persist: true}
      - results/fig_4_11_sine_sum_inputs.json: {cache: false, persist: true}
      - results/reads/fig_4_11_sine_sum_inputs.json: {cache: false, persist: true}

  tab_4_1_phase:
    cmd: python analysis/tab_4_1_phase.py
    deps:
      - analysis/tab_4_1_phase.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/standin.py
      - src/qcar/science/__init__.py
      - src/qcar/science/consistency.py
      - src/qcar/science/frf.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/sensors.py
      - results/fig_4_6_sine_test_rig.json
    params:
      - tab_4_1_phase
      - src/qcar/data/thesis.yaml:
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - results/tab_4_1_phase.json: {cache: false, persist: true}
      - results/reads/tab_4_1_phase.json: {cache: false, persist: true}

  eq_4_24_vs_4_28_dissipation:
    cmd: python analysis/eq_4_24_vs_4_28_dissipation.py
    deps:
      - analysis/eq_4_24_vs_4_28_dissipation.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/datasource.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/standin.py
      - src/qcar/science/__init__.py
      - src/qcar/science/consistency.py
      - src/qcar/science/ident.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/fit.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/sweep.py
      - results/fig_4_6_sine_test_rig.json
      - data/recordings
    params:
      - eq_4_24_vs_4_28_dissipation
      - identification
      - rig
      - sensors
      - sine_test
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - appendix_a.controller.A
          - appendix_a.controller.B
          - appendix_a.controller.C
          - appendix_a.controller.D
          - appendix_a.controller.printed_format
          - appendix_a.plant.A
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.C2
          - appendix_a.plant.D
          - appendix_a.plant.exact_entries
          - appendix_a.plant.printed_format
          - sine_test.duration_s
          - sine_test.table_4_1
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - results/eq_4_24_vs_4_28_dissipation.json: {cache: false, persist: true}
      - results/reads/eq_4_24_vs_4_28_dissipation.json: {cache: false, persist: true}

  eq_5_21_hinf_assumptions:
    cmd: python analysis/eq_5_21_hinf_assumptions.py
    deps:
      - analysis/eq_5_21_hinf_assumptions.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/synthesis.py
      - src/qcar/science/thesis.py
    params:
      - src/qcar/data/thesis.yaml:
          - appendix_a.controller.A
          - appendix_a.controller.B
          - appendix_a.controller.C
          - appendix_a.controller.D
          - appendix_a.controller.printed_format
          - appendix_a.plant.A
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.C2
          - appendix_a.plant.D
          - appendix_a.plant.exact_entries
          - appendix_a.plant.printed_format
          - appendix_b.controller.A
          - appendix_b.controller.B
          - appendix_b.controller.C
          - appendix_b.controller.D
          - appendix_b.controller.printed_format
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_b.plant.exact_entries
          - appendix_b.plant.printed_format
          - appendix_c.controller.A
          - appendix_c.controller.B
          - appendix_c.controller.C
          - appendix_c.controller.D
          - appendix_c.controller.printed_format
          - appendix_c.n4s4.A
          - appendix_c.n4s4.B
          - appendix_c.n4s4.C
          - appendix_c.n4s4.D
          - appendix_c.n4s4.printed_format
          - appendix_c.n4s4_filtered.A
          - appendix_c.n4s4_filtered.B
          - appendix_c.n4s4_filtered.C
          - appendix_c.n4s4_filtered.D
          - appendix_c.n4s4_filtered.printed_format
    outs:
      - results/eq_5_21_hinf_assumptions.json: {cache: false, persist: true}
      - results/reads/eq_5_21_hinf_assumptions.json: {cache: false, persist: true}

  app_b_controller_realisability:
    cmd: python analysis/app_b_controller_realisability.py
    deps:
      - analysis/app_b_controller_realisability.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/realisability.py
      - src/qcar/science/thesis.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/rig.py
    params:
      - app_b_controller_realisability
      - rig
      - sensors
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - appendix_a.controller.A
          - appendix_a.controller.B
          - appendix_a.controller.C
          - appendix_a.controller.D
          - appendix_a.controller.printed_format
          - appendix_a.plant.A
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.C2
          - appendix_a.plant.D
          - appendix_a.plant.exact_entries
          - appendix_a.plant.printed_format
          - appendix_b.controller.A
          - appendix_b.controller.B
          - appendix_b.controller.C
          - appendix_b.controller.D
          - appendix_b.controller.printed_format
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_b.plant.exact_entries
          - appendix_b.plant.printed_format
          - appendix_c.controller.A
          - appendix_c.controller.B
          - appendix_c.controller.C
          - appendix_c.controller.D
          - appendix_c.controller.printed_format
          - appendix_c.n4s4.A
          - appendix_c.n4s4.B
          - appendix_c.n4s4.C
          - appendix_c.n4s4.D
          - appendix_c.n4s4.printed_format
          - appendix_c.n4s4_filtered.A
          - appendix_c.n4s4_filtered.B
          - appendix_c.n4s4_filtered.C
          - appendix_c.n4s4_filtered.D
          - appendix_c.n4s4_filtered.printed_format
    outs:
      - results/app_b_controller_realisability.json: {cache: false, persist: true}
      - results/reads/app_b_controller_realisability.json: {cache: false, persist: true}

  tab_5_norm_reduction:
    cmd: python analysis/tab_5_norm_reduction.py
    deps:
      - analysis/tab_5_norm_reduction.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
    params:
      - src/qcar/data/thesis.yaml:
          - appendix_b.controller.A
          - appendix_b.controller.B
          - appendix_b.controller.C
          - appendix_b.controller.D
          - appendix_b.controller.printed_format
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_b.plant.exact_entries
          - appendix_b.plant.printed_format
          - appendix_c.controller.A
          - appendix_c.controller.B
          - appendix_c.controller.C
          - appendix_c.controller.D
          - appendix_c.controller.printed_format
          - appendix_c.n4s4.A
          - appendix_c.n4s4.B
          - appendix_c.n4s4.C
          - appendix_c.n4s4.D
          - appendix_c.n4s4.printed_format
          - appendix_c.n4s4_filtered.A
          - appendix_c.n4s4_filtered.B
          - appendix_c.n4s4_filtered.C
          - appendix_c.n4s4_filtered.D
          - appendix_c.n4s4_filtered.printed_format
          - hinf_norms.mathematical.closed_loop
          - hinf_norms.mathematical.open_loop
          - hinf_norms.n4s4.closed_loop
          - hinf_norms.n4s4.open_loop
          - hinf_norms.tuned.closed_loop
          - hinf_norms.tuned.open_loop
    outs:
      - results/tab_5_norm_reduction.json: {cache: false, persist: true}
      - results/reads/tab_5_norm_reduction.json: {cache: false, persist: true}

  # Beyond the thesis: Monte Carlo of the road tests over the uncertainty description, on Dask
  # (a local cluster; the chunks and the worst runs as recordings in build/montecarlo/, not committed).
  montecarlo_roadtests:
    cmd: python analysis/montecarlo_roadtests.py
    deps:
      - analysis/montecarlo_roadtests.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/montecarlo.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/plotting.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/repro/roadtests.py
      - src/qcar/repro/series.py
      - src/qcar/repro/standin.py
      - src/qcar/repro/uncertainty.py
      - src/qcar/science/__init__.py
      - src/qcar/science/consistency.py
      - src/qcar/science/iso2631.py
      - src/qcar/science/models.py
      - src/qcar/science/mu.py
      - src/qcar/science/norms.py
      - src/qcar/science/plant.py
      - src/qcar/science/precision.py
      - src/qcar/science/printed.py
      - src/qcar/science/printed_inputs.py
      - src/qcar/science/thesis.py
      - src/qcar/science/uncertain.py
      - src/qcar/sim/__init__.py
      - src/qcar/sim/backends.py
      - src/qcar/sim/catalog.py
      - src/qcar/sim/controller.py
      - src/qcar/sim/experiment.py
      - src/qcar/sim/parallel.py
      - src/qcar/sim/recording.py
      - src/qcar/sim/rig.py
      - src/qcar/sim/roadtest.py
      - src/qcar/sim/runner.py
      - src/qcar/sim/sensors.py
      - src/qcar/sim/signals.py
      - src/qcar/sim/study.py
      - src/qcar/sim/sweep.py
      - results/tab_5_synthesis.json
      - results/fig_4_6_sine_test_rig.json
    params:
      - montecarlo_roadtests
      - rig
      - road_test
      - sensors
      - uncertainty
      - src/qcar/data/thesis.yaml:
          - actuator_xtb38.continuous_force_N
          - actuator_xtb38.max_velocity_m_s
          - actuator_xtb38.peak_acceleration_m_s2
          - actuator_xtb38.peak_force_N
          - appendix_a.controller.A
          - appendix_a.controller.B
          - appendix_a.controller.C
          - appendix_a.controller.D
          - appendix_a.plant.A
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.C2
          - appendix_a.plant.D
          - appendix_b.controller.A
          - appendix_b.controller.B
          - appendix_b.controller.C
          - appendix_b.controller.D
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_b.plant.printed_format
          - road_profiles.n_sines
          - transfer_functions.denominator
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - figures/fig_6_2_montecarlo_roadtests.png: {cache: false, persist: true}
      - results/montecarlo_roadtests.json: {cache: false, persist: true}
      - results/reads/montecarlo_roadtests.json: {cache: false, persist: true}

  # The claims ledger; its metrics (verdict counts, headline values) are for `dvc metrics show`/`diff`.
  claims:
    cmd: python analysis/claims.py
    deps:
      - analysis/claims.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/claims.py
      - src/qcar/repro/metrics.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/precision.py
      - src/qcar/science/thesis.py
      - paper/claims.yaml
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
      - results/robustness_mu.json
      - results/montecarlo_roadtests.json
      - results/fig_4_3_to_4_15_model_comparison.json
      - results/eq_2_13_to_4_40_formulas.json
      - results/eq_2_8_to_2_26_formulas.json
      - results/eq_5_21_to_5_30_synthesis_formulas.json
      - results/tab_4_1_phase.json
      - results/eq_4_24_vs_4_28_dissipation.json
      - results/eq_5_21_hinf_assumptions.json
      - results/app_b_controller_realisability.json
      - results/tab_5_norm_reduction.json
    params:
      - src/qcar/data/thesis.yaml:
          - appendix_a.plant.Bu
          - appendix_a.plant.Bw
          - appendix_a.plant.C1
          - appendix_a.plant.exact_entries
          - appendix_a.plant.printed_format
          - appendix_b.plant.A
          - appendix_b.plant.B
          - appendix_b.plant.C
          - appendix_b.plant.D
          - appendix_b.plant.exact_entries
          - appendix_b.plant.printed_format
          - appendix_c.n4s4.A
          - hinf_norms.mathematical.closed_loop
          - hinf_norms.mathematical.open_loop
          - hinf_norms.n4s4.closed_loop
          - hinf_norms.n4s4.open_loop
          - hinf_norms.real_system.closed_loop
          - hinf_norms.real_system.open_loop
          - hinf_norms.tuned.closed_loop
          - hinf_norms.tuned.open_loop
          - n4s4_design.closed_loop_order
          - n4s4_design.controller_order
          - n4s4_design.filter_band_Hz
          - n4s4_design.filter_order
          - n4s4_design.filtered_plant_order
          - phase_angle.at_natural_frequency_deg
          - road_profiles.amplitude_m
          - sine_test.n_frequencies
          - sine_test.table_4_1.ratio
          - statements.closed_loops_stable
          - statements.dissipation_model_fits_best
          - statements.filter_is_band_pass
          - statements.low_order_small_sacrifice
          - statements.mathematical_controller_exceeds_actuator_limits
          - statements.n4s4_controller_from_riccati_synthesis
          - statements.n4s4_controller_performs_better_than_tuned
          - statements.n4s4_controller_realisable
          - statements.n4s4_controller_within_actuator_limits
          - statements.n4s4_poles_in_region
          - statements.peaks_reduced_each_model
          - statements.riccati_assumptions_hold
          - statements.riccati_controller_meets_gamma
          - statements.sine_test_locates_minus_90_phase
          - statements.step_response_damping_ratio
          - statements.table_4_2_ranking
          - statements.transmissibility_grows_with_damping_above_sqrt2
          - statements.transmissibility_unity_at_sqrt2
          - statements.tuned_controller_gain_too_high
          - statements.tuned_controller_within_actuator_limits
          - statements.tuned_fits_better_than_mathematical
          - table_4_2.mathematical.body_acceleration
          - table_4_2.mathematical.suspension_deflection
          - table_4_2.n4s4.body_acceleration
          - table_4_2.n4s4.suspension_deflection
          - table_4_2.tuned.body_acceleration
          - table_4_2.tuned.suspension_deflection
          - transfer_functions.TF11.numerator
          - transfer_functions.TF12.numerator
          - transfer_functions.TF21.numerator
          - transfer_functions.TF22.numerator
          - transfer_functions.denominator.value
          - tuned_parameters.c_N_s_m
    outs:
      - results/claims.json: {cache: false, persist: true}
      - results/claims.md: {cache: false, persist: true}
      - results/reads/claims.json: {cache: false, persist: true}
    metrics:
    - results/metrics.json: {cache: false}

  # The replication report: the template's placeholders read these results and
  # figures (tests/test_report.py checks that the list covers them).  A PDF is
  # written beside the HTML only where a toolchain exists; it is not an output.
  paper:
    cmd: python analysis/paper.py
    deps:
      - analysis/paper.py
      - src/qcar/__init__.py
      - src/qcar/repro/__init__.py
      - src/qcar/repro/claims.py
      - src/qcar/repro/paths.py
      - src/qcar/repro/reads.py
      - src/qcar/repro/report/__init__.py
      - src/qcar/repro/report/article.py
      - src/qcar/repro/report/blocks.py
      - src/qcar/repro/report/document.py
      - src/qcar/repro/report/figures.py
      - src/qcar/repro/report/markup.py
      - src/qcar/repro/report/placeholders.py
      - src/qcar/repro/report/sources.py
      - src/qcar/repro/report/tables.py
      - src/qcar/repro/results.py
      - src/qcar/science/__init__.py
      - src/qcar/science/precision.py
      - src/qcar/science/thesis.py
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
      - results/robustness_mu.json
      - results/montecarlo_roadtests.json
      - results/fig_2_4_amplitude_peaks.json
      - results/fig_2_5_suspension_peaks.json
      - results/fig_4_11_sine_sum_inputs.json
      - figures/fig_6_2_robustness_mu.png
      - figures/fig_6_2_montecarlo_roadtests.png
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
      - rig.gravity_m_s2
      - rig.stroke_m
      - road_test.duration_s
      - tab_5_synthesis.hinfsyn_tolgam
      - uncertainty.box_sigmas
      - src/qcar/data/thesis.yaml:
          - captions.fig_2_4
          - captions.fig_2_5
          - captions.fig_4_1
          - captions.fig_4_11
          - captions.fig_4_12
          - captions.fig_4_13
          - captions.fig_4_14
          - captions.fig_4_15
          - captions.fig_4_2
          - captions.fig_4_3
          - captions.fig_4_4
          - captions.fig_4_5
          - captions.fig_4_6
          - captions.fig_4_7
          - captions.fig_4_8
          - captions.fig_4_9
          - captions.fig_5_10
          - captions.fig_5_11
          - captions.fig_5_12
          - captions.fig_5_13
          - captions.fig_5_14
          - captions.fig_5_15
          - captions.fig_5_16
          - captions.fig_5_17
          - captions.fig_5_18
          - captions.fig_5_19
          - captions.fig_5_20
          - captions.fig_5_21
          - captions.fig_5_22
          - captions.fig_5_23
          - captions.fig_5_24
          - captions.fig_5_25
          - captions.fig_5_26
          - captions.fig_5_27
          - captions.fig_5_3
          - captions.fig_5_4
          - captions.fig_5_5
          - captions.fig_5_6
          - captions.fig_5_7
          - captions.fig_5_8
          - captions.fig_5_9
          - hinf_norms.mathematical.closed_loop
          - hinf_norms.mathematical.open_loop
          - hinf_norms.n4s4.closed_loop
          - hinf_norms.n4s4.open_loop
          - hinf_norms.real_system.closed_loop
          - hinf_norms.real_system.open_loop
          - hinf_norms.tuned.closed_loop
          - hinf_norms.tuned.open_loop
          - n4s4_design.closed_loop_order
          - n4s4_design.filter_band_Hz
          - phase_angle.at_infinity_deg
          - phase_angle.at_natural_frequency_deg
          - road_profiles.n_sines
          - sine_test.duration_s
          - sine_test.n_frequencies
          - sine_test.repeats
          - statements.step_response_damping_ratio
          - table_4_2.mathematical.body_acceleration
          - table_4_2.mathematical.suspension_deflection
          - table_4_2.n4s4.body_acceleration
          - table_4_2.n4s4.suspension_deflection
          - table_4_2.tuned.body_acceleration
          - table_4_2.tuned.suspension_deflection
          - tuned_parameters.c_N_s_m
          - tuned_parameters.k_s_N_m
          - tuned_parameters.k_t_N_m
          - tuned_parameters.m_s_kg
          - tuned_parameters.m_u_kg
    outs:
      - paper/replication.html: {cache: false, persist: true}
      - paper/replication.pdf: {cache: false, persist: true}
      - results/reads/paper.json: {cache: false, persist: true}

# The curves a reader sets against the thesis, for `dvc plots show` / `dvc plots diff`.
plots:
  - results/fig_4_6_sine_test_table_4_1.csv:
      title: "Fig. 4.6 / Table 4.1: measured ratios and each model's at the same frequencies"
      x: frequency_rad_s
      y: [table_4_1, mathematical, tuned, tuned_section_4_3_2, n4s4, fitted]
      x_label: "frequency [rad/s]"
      y_label: "||x_s|| / ||x_r|| [-]"
  - results/fig_4_5_transient_response.csv:
      title: "Fig. 4.5: road step into the passive MuJoCo rig"
      x: time_s
      y: [road_m, body_tuned_m, body_fitted_m]
      x_label: "time [s]"
      y_label: "displacement [m]"
