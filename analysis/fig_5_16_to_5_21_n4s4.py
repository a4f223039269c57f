"""Figs. 5.16-5.21 (§5.2.3): road tests of the n4s4 design, open loop against closed loop.

The published controller and the one re-synthesised by the tab_5_synthesis
stage, on both road profiles of §5.2, on the linear model (the published one
also without saturation, to show the force it demands) and, for designs with
physical states, on the MuJoCo rig with force limit and stroke stops on;
actuator figures against the XTB38 data of §4.1.1 (qcar.sim.roadtest.stage).

Writes figures/fig_5_16_to_5_21_n4s4.png and results/fig_5_16_to_5_21_n4s4.json.
"""

from qcar.sim import roadtest

if __name__ == "__main__":
    v = roadtest.stage("fig_5_16_to_5_21_n4s4", "n4s4", "5.16-5.21")
    print(v["published_peak_force"])
