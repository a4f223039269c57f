"""Figs. 5.4-5.27, one file each: a thesis figure drawn from the data its road-test stage saved.

The road-test stages (fig_5_4_to_5_9_mathematical, fig_5_10_to_5_15_tuned,
fig_5_16_to_5_21_n4s4, fig_5_22_to_5_27_real_system) run the simulations and
write each figure's curves to results/<figure>.json and .csv; this script
draws one of them (qcar.repro.panels.draw_thesis_figure), so
``dvc repro fig_5_4_to_5_27@fig_5_7`` rebuilds Fig. 5.7 without re-running
the road tests.

Usage: ``python analysis/fig_5_4_to_5_27.py <figure name>``, e.g.
``fig_5_7_mathematical_input2_deflection``; writes figures/<figure name>.png.
"""

import sys

from qcar.repro import panels, plotting

if __name__ == "__main__":
    plotting.use_pipeline_backend()
    if len(sys.argv) != 2:
        sys.exit(f"usage: {sys.argv[0]} <figure name>, one of "
                 f"{panels.saved_figures()}")
    print(panels.draw_thesis_figure(sys.argv[1]))
