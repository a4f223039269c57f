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
    outs:
      - results/claims.json: {cache: false}
      - results/claims.md: {cache: false}
