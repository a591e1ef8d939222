"""Figure S3: grown-vs-pushed distances when colliding tips die or deflect by 45 degrees.

Reads one table, ``distances``: rule, kind ('A', 'G', 'control'), distance_units,
distance_over_L0. 'A' pairs are grown apart (the collision rule plays no part for them).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from tangle.figures.style import panel_label, suptitle

TITLES = {"die": "colliding tips die", "deflect45": "colliding tips deflect by 45 deg",
          "deflect90": "colliding tips deflect by 90 deg (main text)"}


def draw(distances: pd.DataFrame, rules=("die", "deflect45"), synthetic: bool = False):
    """One histogram panel per collision rule (simulation)."""
    fig, axes = plt.subplots(1, len(rules), figsize=(5 * len(rules), 3.6), squeeze=False)
    bins = np.linspace(0.3, 1.5, 37)
    agitated = distances.loc[distances["kind"] == "A", "distance_over_L0"]
    for ax, rule, letter in zip(axes[0], rules, "abcd", strict=False):
        ax.hist(agitated, bins=bins, color="0.6", alpha=0.8,
                label=f"grown apart, pushed + jiggled (N={len(agitated)})")
        g = distances[(distances["rule"] == rule) & (distances["kind"] == "G")]["distance_over_L0"]
        c = distances[(distances["rule"] == rule) & (distances["kind"] == "control")]
        c = c["distance_over_L0"]
        ax.hist(g, bins=bins, color="tab:blue", alpha=0.7, label=f"grown nearby (N={len(g)})")
        if len(c):
            ax.hist(c, bins=bins, histtype="step", color="k", lw=1.2,
                    label=f"grown nearby, separated, re-pushed (N={len(c)})")
        ax.set_title(TITLES.get(rule, rule))
        ax.set_xlabel("centre-of-mass distance / $L_0$")
        ax.set_ylabel("pairs")
        ax.legend(frameon=False, fontsize=7, loc="upper left")
        panel_label(ax, letter)
    suptitle(fig, "Figure S3: grown pairs stay closer than pushed ones for other collision rules",
             synthetic=synthetic, simulated=not synthetic)
    fig.tight_layout()
    return fig
