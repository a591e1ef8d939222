"""Figure S3: grown-vs-pushed distances when colliding tips die or deflect by 45 degrees.

Reads ``distances`` (the Figure S3 table: rule, kind 'A' | 'G' | 'control', distance_units,
distance_over_L0; 'A' pairs are grown apart, so the collision rule plays no part for them) and
``fig3_distances`` (Figure 3d's table, whose grown pairs carry Figure 3's rule, which this figure
leaves out).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.ticker import MaxNLocator

from tangle.figures.context import FigureContext
from tangle.figures.style import panel_label, plt

TITLES = {"die": "colliding tips die", "deflect45": "colliding tips deflect by 45°",
          "deflect90": "colliding tips deflect by 90°"}
SYMBOLS = (r"COM: centre of mass;  $L_0$: mean closest COM distance of the pairs grown apart, "
           "pushed and jiggled (grey; the same in every panel);  units: simulation units "
           "(one growth step = 1 unit)")


def _panel(ax, distances: pd.DataFrame, rule: str, bins) -> None:
    agitated = distances.loc[distances["kind"] == "A", "distance_over_L0"]
    g = distances[(distances["rule"] == rule) & (distances["kind"] == "G")]["distance_over_L0"]
    c = distances[(distances["rule"] == rule) & (distances["kind"] == "control")]["distance_over_L0"]
    ax.hist(agitated, bins=bins, color="0.6", alpha=0.8,
            label=f"grown apart, pushed + jiggled (N = {len(agitated)})")
    ax.hist(g, bins=bins, color="tab:blue", alpha=0.7, label=f"grown nearby (N = {len(g)})")
    if len(c):
        ax.hist(c, bins=bins, histtype="step", color="k", lw=1.4,
                label=f"grown nearby, separated, pushed + jiggled again (N = {len(c)})")
    ax.set_title(TITLES.get(rule, rule))
    ax.set_xlabel("pair COM distance / $L_0$")
    ax.set_ylabel("pairs")
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylim(0, 1.45 * ax.get_ylim()[1])  # head room for the legend
    ax.legend(frameon=False, fontsize=7, loc="upper left")


def draw(tables: dict, context: FigureContext):
    """One histogram panel per collision rule other than Figure 3's, from ``distances`` and
    ``fig3_distances`` (see the module docstring)."""
    distances = tables["distances"]
    main = set(tables["fig3_distances"]["rule"]) - {"none"}
    rules = [r for r in dict.fromkeys(distances["rule"]) if r != "none" and r not in main]
    if not rules:
        raise ValueError(f"no collision rule besides Figure 3's {sorted(main)} in the table; "
                         "add one to trees.rules")
    fig, axes = plt.subplots(1, len(rules), figsize=(5.5 * len(rules), 4.2), squeeze=False)
    values = distances["distance_over_L0"]
    bins = np.linspace(min(0.3, values.min() - 0.05), max(1.5, values.max() + 0.05), 37)
    for ax, rule, letter in zip(axes[0], rules, "abcd", strict=False):
        _panel(ax, distances, rule, bins)
        panel_label(ax, letter)
    fig.text(0.01, 0.01, SYMBOLS, fontsize=7.5, va="bottom")
    context.suptitle(fig, "Figure S3: grown pairs stay closer than pushed ones for other collision rules")
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    return fig
