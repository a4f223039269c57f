"""Figure conventions: the non-interactive ``agg`` backend and byte-stable PNGs."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "figure.figsize": (7.0, 4.2),
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "font.size": 10,
    "legend.fontsize": 8,
    "svg.hashsalt": "qcar",
}

# One colour per model, following the thesis's figure legends (Fig. 4.14-4.15:
# blue mathematical, red tuned, green N4S4, black real system).
COLORS = {"mathematical": "tab:blue", "tuned": "tab:red", "n4s4": "tab:green",
          "measured": "black", "variant": "tab:orange", "variant2": "tab:purple"}


def figure(**kwargs):
    """A new figure and axes with the project style."""
    with plt.rc_context(STYLE):
        return plt.subplots(**kwargs)


def save(fig, path: Path) -> Path:
    """Save without the metadata that would change the bytes between runs."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with plt.rc_context(STYLE):
        fig.savefig(path, metadata={"Software": None}, bbox_inches="tight")
    plt.close(fig)
    return path
