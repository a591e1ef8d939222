"""Figure S4: push-and-jiggle convergence, 25 against 100 kicks per cycle.

Reads ``trajectories``: kicks_per_cycle, replicate, cycle, distance_units (centre-of-mass distance
after each push of each cycle; cycle 0 is the first contact).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.ticker import MaxNLocator

from tangle.figures.style import panel_label, suptitle


def draw(trajectories: pd.DataFrame, synthetic: bool = False):
    """Trajectories per kick count, then the distributions of the closest distance (simulation)."""
    kicks = sorted(trajectories["kicks_per_cycle"].unique())
    fig, axes = plt.subplots(1, len(kicks) + 1, figsize=(4.2 * (len(kicks) + 1), 3.6))
    closest = {}
    for ax, k, letter in zip(axes, kicks, "abc", strict=False):
        sub = trajectories[trajectories["kicks_per_cycle"] == k]
        wide = sub.pivot(index="cycle", columns="replicate", values="distance_units")
        ax.plot(wide.index, wide.to_numpy(), color="0.6", lw=0.3, alpha=0.4)
        ax.plot(wide.index, wide.mean(axis=1), color="k", lw=2, label="mean")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_xlabel("push-and-jiggle cycle")
        ax.set_ylabel("centre-of-mass distance (units)")
        ax.set_title(f"{k} kicks per cycle, {wide.shape[1]} trajectories")
        ax.legend(frameon=False)
        panel_label(ax, letter)
        closest[k] = wide.min(axis=0).to_numpy()
    ax = axes[-1]
    lo = min(v.min() for v in closest.values())
    hi = max(v.max() for v in closest.values())
    bins = np.linspace(lo - 1, hi + 1, 30)
    for k, v in closest.items():
        ax.hist(v, bins=bins, histtype="step", lw=1.5,
                label=f"{k} kicks/cycle: mean {v.mean():.1f} units")
    ax.set_xlabel("closest centre-of-mass distance (units)")
    ax.set_ylabel("trajectories")
    ax.legend(frameon=False, fontsize=7)
    panel_label(ax, "abcd"[len(kicks)])
    suptitle(fig, "Figure S4: pushing and jiggling trees as close as possible",
             synthetic=synthetic, simulated=not synthetic)
    fig.tight_layout()
    return fig
