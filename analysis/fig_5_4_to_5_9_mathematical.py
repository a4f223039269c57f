"""Figs. 5.4-5.9 (§5.2.1): road tests of the mathematical design, open loop against closed loop.

The published controller and the one re-synthesised by the tab_5_synthesis
stage, on both road profiles of §5.2, on the linear model (the published one
also without saturation, to show the force it demands) and, for designs with
physical states, on the MuJoCo rig with force limit and stroke stops on;
actuator figures against the XTB38 data of §4.1.1 (qcar.repro.roadtests.stage).

Writes the overview grid figures/fig_5_4_to_5_9_mathematical.png, results/fig_5_4_to_5_9_mathematical.json, and
each thesis figure's data (results/fig_5_<n>_mathematical_input<road>_<signal>.json
and .csv), from which the fig_5_4_to_5_27 stage draws one file per figure.
"""

from qcar.repro import plotting, roadtests

if __name__ == "__main__":
    plotting.use_pipeline_backend()
    v = roadtests.stage("fig_5_4_to_5_9_mathematical", "mathematical", "5.4-5.9")
    print(v["published_peak_force"])
