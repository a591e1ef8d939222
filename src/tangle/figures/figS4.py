"""Figure S4: push-and-jiggle convergence, with two kick counts per cycle.

Reads ``trajectories`` (kicks_per_cycle, replicate, cycle, distance_units: the centre-of-mass
distance after the push of each cycle; cycle 0 is the first contact) and ``closest``
(kicks_per_cycle, replicate, distance_units: the closest distance of each run).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.ticker import MaxNLocator

from tangle.figures.context import FigureContext
from tangle.figures.style import panel_label, plt

SYMBOLS = ("COM: centre of mass;  one cycle: the given number of annealed kicks (a small random "
           "translation and rotation each), then a push until contact;  units: simulation units "
           "(one growth step = 1 unit)")


def _trajectories(ax, sub: pd.DataFrame, kicks: int, ylim) -> None:
    wide = sub.pivot(index="cycle", columns="replicate", values="distance_units")
    ax.plot(wide.index, wide.to_numpy(), color="0.6", lw=0.6, alpha=min(0.5, 30 / wide.shape[1]))
    ax.plot([], [], color="0.6", lw=0.6, label=f"trajectories, one line each (N = {wide.shape[1]})")
    ax.plot(wide.index, wide.mean(axis=1), color="k", lw=2, label="mean")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylim(*ylim)
    ax.set_xlabel("push-and-jiggle cycle (0: first contact)")
    ax.set_ylabel("pair COM distance (units)")
    ax.set_title(f"{kicks} kicks per cycle")
    ax.legend(frameon=False, fontsize=8, loc="upper right")


def draw(tables: dict, context: FigureContext):
    """Trajectories per kick count, then the distributions of the closest distance, from
    ``trajectories`` and ``closest`` (see the module docstring)."""
    trajectories, closest = tables["trajectories"], tables["closest"]
    kicks = sorted(trajectories["kicks_per_cycle"].unique())
    fig, axes = plt.subplots(1, len(kicks) + 1, figsize=(4.6 * (len(kicks) + 1), 4.2))
    d = trajectories["distance_units"]
    pad = 0.05 * (d.max() - d.min() + 1)
    for ax, k, letter in zip(axes, kicks, "abc", strict=False):
        _trajectories(ax, trajectories[trajectories["kicks_per_cycle"] == k], k,
                      (d.min() - pad, d.max() + 3 * pad))
        panel_label(ax, letter)
    ax = axes[-1]
    lo, hi = closest["distance_units"].min(), closest["distance_units"].max()
    bins = np.linspace(lo - 1, hi + 1, 30)
    for i, k in enumerate(kicks):
        v = closest.loc[closest["kicks_per_cycle"] == k, "distance_units"]
        ax.hist(v, bins=bins, histtype="step", lw=2.0 if i == 0 else 1.3, ls="-" if i == 0 else "--",
                label=f"{k} kicks/cycle: mean {v.mean():.1f} units (N = {len(v)})")
    ax.set_xlabel("closest pair COM distance of a trajectory (units)")
    ax.set_ylabel("trajectories")
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylim(0, 1.4 * ax.get_ylim()[1])
    ax.legend(frameon=False, fontsize=8, loc="upper left")
    panel_label(ax, "abcd"[len(kicks)])
    fig.text(0.01, 0.01, SYMBOLS, fontsize=7.5, va="bottom")
    context.suptitle(fig, "Figure S4: pushing and jiggling trees as close as possible")
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    return fig
