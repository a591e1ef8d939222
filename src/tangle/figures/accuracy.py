"""The accuracy-vs-cost figure: one panel per accuracy study, error against cost for every knob."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pandas as pd
from matplotlib.ticker import NullFormatter

from tangle.accuracy import check_table
from tangle.figures.context import FigureContext
from tangle.figures.style import plt


def draw(tables: dict, context: FigureContext):
    """Draw every panel of every accuracy table (``tables["tables"]``, a list); the default setting
    of each knob is a large star."""
    tables = tables["tables"]
    for t in tables:
        check_table(t)
    table = pd.concat(tables, ignore_index=True)
    panels = list(dict.fromkeys(table["panel"]))
    ncols = min(3, len(panels))
    nrows = math.ceil(len(panels) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.8 * ncols, 4.6 * nrows), squeeze=False,
                             layout="constrained")
    for ax, panel in zip(axes.flat, panels, strict=False):
        group = table[table["panel"] == panel]
        for i, (knob, curve) in enumerate(group.groupby("knob", sort=False)):
            curve = curve.sort_values("cost")
            color = f"C{i}"
            ok = curve[np.isfinite(curve["error"]) & (curve["error"] > 0)]
            ax.plot(ok["cost"], ok["error"], "o-", color=color, label=knob, ms=4)
            for r in ok.itertuples():
                ax.annotate(f"{r.knob_value:g}", (r.cost, r.error), textcoords="offset points",
                            xytext=(3, 3), fontsize=6, color=color)
            default = ok[ok["is_default"].astype(bool)]
            ax.plot(default["cost"], default["error"], "*", color=color, ms=14, mec="k")
            for r in curve[~np.isfinite(curve["error"])].itertuples():
                ax.axvline(r.cost, color=color, ls=":", lw=0.8)
        ax.plot([], [], "*", color="w", mec="k", ms=12, label="default setting")
        ax.set_xscale("log")
        if (group["error"] > 0).any():
            ax.set_yscale("log")
        _minor_labels(ax, group)
        ax.set_xlabel(group["cost_label"].iloc[0])
        ax.set_ylabel(textwrap.fill(group["error_label"].iloc[0], 40))
        ax.set_title(textwrap.fill(panel, 45), fontsize=9)
        _legend(ax, group["knob"].nunique())
        ax.grid(True, which="major", alpha=0.3)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    context.suptitle(fig, "tangle: what accuracy costs (numbers beside points: knob values; dotted: failed)")
    return fig


def _legend(ax, n_knobs: int) -> None:
    """The panel's legend: inside for a few knobs, below the axes for many (the engine's variants,
    the looks of the SEM study), where it would hide the points."""
    if n_knobs <= 3:
        ax.legend(loc="best", fontsize=7)
    else:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), fontsize=6, frameon=False)


def _minor_labels(ax, group: pd.DataFrame) -> None:
    """No labels on minor ticks (they crowd), but on a log axis whose points span under a decade,
    which would otherwise show one label or none."""
    for axis, values in ((ax.xaxis, group["cost"]), (ax.yaxis, group["error"])):
        positive = values[np.isfinite(values) & (values > 0)]
        if len(positive) and np.log10(positive.max() / positive.min()) >= 1.0:
            axis.set_minor_formatter(NullFormatter())
        else:
            axis.set_tick_params(which="minor", labelsize=6)
