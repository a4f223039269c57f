"""What Table 4.1 can and cannot tell about the five physical parameters (the grey-box fit's identifiability).

Reads the Jacobian SVD that the stage fig_4_6_sine_test_rig computed at the
fitted point (log|x_s/x_r| at the Table 4.1 frequencies w.r.t. the
log-parameters) and draws its singular values and right singular vectors:
each column of the right panel is a parameter combination, its bar on the
left how strongly the sine-test curve responds to it.  The last one is the
common scaling of all five parameters, exactly invisible in a
transmissibility curve; the one before it (m_u and k_t against m_s, k_s and c,
0.4 % of the largest) is barely constrained, which is why the fit holds the
masses.

Writes figures/fig_4_6_identifiability.png.
"""

from __future__ import annotations

import numpy as np

from qcar.repro import paths, plotting, results

NAME = "fig_4_6_identifiability"
SOURCE = "fig_4_6_sine_test_rig"


def main() -> None:
    ide = results.read_json(paths.result(SOURCE))["values"]["identifiability"]
    rel = np.asarray(ide["relative_singular_values"])
    V = np.asarray(ide["directions"])            # rows: right singular vectors
    names = ide["parameters"]
    fig, (ax0, ax1) = plotting.figure(nrows=1, ncols=2, figsize=(10.5, 4.0), gridspec_kw={"width_ratios": [1, 1.3]},
                                      layout="constrained")
    k = np.arange(1, rel.size + 1)
    ax0.semilogy(k, rel, "o-", color=plotting.COLORS["n4s4"])
    # each value left of its point and a little above it: the last point sits at the right edge and the
    # first at the top, so a label right of or above them would leave the axes
    for x, v in zip(k, rel):
        ax0.annotate(f"{v:.2g}", (x, v), textcoords="offset points", xytext=(-6, 4), ha="right", va="bottom",
                     fontsize=7)
    # a decade of room above the largest value and below the smallest, for the labels
    ax0.set(xticks=k, xlim=(0.4, rel.size + 0.3), ylim=(rel.min() / 10, 10 * rel.max()), xlabel="direction",
            ylabel="singular value / largest (dimensionless)", title="Sensitivity of the Table 4.1 curve")
    im = ax1.imshow(V.T, cmap="RdBu_r", vmin=-1, vmax=1, aspect="auto")
    ax1.set(xticks=k - 1, xticklabels=[str(i) for i in k], yticks=range(len(names)),
            yticklabels=[f"log {n}" for n in names], xlabel="direction", title="Parameter combinations")
    for i in range(V.shape[0]):
        for j in range(V.shape[1]):
            ax1.text(i, j, f"{V[i, j]:+.2f}", ha="center", va="center", fontsize=7)
    ax1.grid(False)
    fig.colorbar(im, ax=ax1, shrink=0.8)
    plotting.save(fig, paths.figure(NAME))
    print(f"relative singular values: {np.array2string(rel, precision=3)}")


if __name__ == "__main__":
    plotting.use_pipeline_backend()
    main()
