"""Figure 5: (a) three two-colour clusters classed entangled, (b) n_e per condition with the control
band and the z-tests' stars, beside the sweep of n_e over the pixel-fraction threshold, (c, d)
mean group diameter (standard error) of the strains with the factors and t.

Reads tables only (written by the ``images_colour`` and ``images_sizes`` rules):
- ``examples``: long-form RGB crops (example, row, col, red, green, blue, pixel_um);
- ``counts``: per condition N_r, N_g, N_e, N, n_e and its 95% binomial interval;
- ``tests``: the two-proportion z-tests (first, second, comparison, z, p, stars);
- ``sweep``: n_e per condition against the pixel-fraction threshold, with the truth where known;
- ``summary``: per strain n, mean_um, se_um; ``comparisons``: factor and pooled t per figure.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from tangle.figures.context import FigureContext
from tangle.figures.style import panel_label, plt
from tangle.paper import reported

ORDER = ("50 rpm", "150 rpm", "250 rpm", "saline small", "saline large", "control")
PAPER_NE = {"50 rpm": "fig5b_50rpm", "150 rpm": "fig5b_150rpm", "control": "fig5b_control"}
SIZE_KEYS = {"fig5c": ("fig5c_mac_factor", "fig5c_t"), "fig5d": ("fig5d_rsr1_mac_factor", "fig5d_t")}
SYMBOLS = (
    "n_e = N_e / min(N_r, N_g): clusters classed both red and green (entangled) over the rarer single "
    "colour;  d = 2 sqrt(A / pi): equivalent diameter of a group's area A;  t: pooled two-sample "
    "Student t (df = n1 + n2 - 2);  stars: two-proportion z-test of N_e / N, *** p < 0.001"
)


def _examples(axes, examples: pd.DataFrame) -> None:
    groups = list(examples.groupby("example")) if len(examples) else []
    for k, ax in enumerate(axes):
        ax.set_xticks([]), ax.set_yticks([])
        if k >= len(groups):
            ax.text(0.5, 0.5, "no cluster\nclassed both", ha="center", va="center", transform=ax.transAxes)
            continue
        g = groups[k][1]
        shape = (int(g["row"].max()) + 1, int(g["col"].max()) + 1)
        rgb = np.stack([g[c].to_numpy().reshape(shape) for c in ("red", "green", "blue")], axis=-1)
        ax.imshow(rgb, interpolation="nearest")
        bar_px = 50.0 / float(g["pixel_um"].iloc[0])
        ax.plot([4, 4 + bar_px], [shape[0] - 6] * 2, color="w", lw=2.5)
        ax.text(4, shape[0] - 10, "50 um", color="w", fontsize=8)
        ax.set_title(f"example {k + 1}: red and green overlap", fontsize=8)


def _stars(ax, x: float, top: float, tests: pd.DataFrame, condition: str) -> None:
    """The weaker of a growth condition's two tests against the saline controls."""
    mine = tests[(tests["first"] == condition) & (tests["comparison"] == "growth vs saline")]
    if len(mine):
        worst = mine.loc[mine["p"].idxmax()]
        ax.text(x, top, worst["stars"], ha="center", va="bottom", fontsize=10)


def _ne_panel(ax, counts: pd.DataFrame, tests: pd.DataFrame) -> None:
    by = counts.set_index("condition")
    names = [c for c in ORDER if c in by.index]
    x = np.arange(len(names))
    ne = by.loc[names, "n_e"].to_numpy(float)
    control = float(by.at["control", "n_e"]) if "control" in by.index else np.nan
    colours = ["tab:purple" if "rpm" in n else "0.65" for n in names]
    err = control if np.isfinite(control) else None
    ax.bar(
        x,
        ne,
        color=colours,
        yerr=err,
        capsize=3,
        error_kw={"lw": 0.9},
        width=0.6,
        label="bars: n_e, error bar: ± control n_e (the paper's)",
    )
    low, high = by.loc[names, "n_e_low"].to_numpy(float), by.loc[names, "n_e_high"].to_numpy(float)
    ax.errorbar(
        x + 0.22,
        ne,
        yerr=[ne - low, high - ne],
        fmt="none",
        ecolor="k",
        lw=0.9,
        capsize=2,
        label="95% binomial interval (tangle's)",
    )
    if np.isfinite(control):
        ax.axhspan(0, control, color="0.85", zorder=0)
        ax.axhline(
            control, color="k", ls="--", lw=0.9, label=f"control (algorithm error): n_e = {control:.3f}"
        )
    paper = [k for k, n in enumerate(names) if n in PAPER_NE]
    ax.plot(
        paper,
        [reported(PAPER_NE[names[k]]).value for k in paper],
        "x",
        color="tab:red",
        ms=7,
        mew=2,
        ls="none",
        label="paper's n_e",
    )
    for k, name in enumerate(names):
        _stars(ax, k, max(high[k], ne[k] + (err or 0)) + 0.01, tests, name)
        if ne[k] == 0:  # a bar of height zero, told from a missing one
            ax.text(k - 0.12, 0.0, "0", ha="center", va="bottom", fontsize=7)
    ax.set_xticks(x, [f"{n.replace(' ', chr(10))}\n(N = {int(by.at[n, 'N'])})" for n in names], fontsize=7)
    ax.set_ylabel("entangled share n_e (dimensionless)")
    # head room above the stars for the legend (upper right)
    ax.set_ylim(0, 1.4 * max(0.4, float(np.nanmax(np.maximum(high, ne + (err or 0)))) + 0.04))
    ax.legend(fontsize=6.5, loc="upper right", frameon=False)
    ax.set_title("growth (purple) vs saline and control (grey)", fontsize=9)


def _sweep_panel(ax, sweep: pd.DataFrame) -> None:
    """n_e against the pixel-fraction threshold per condition, truth dashed, default marked."""
    for k, (condition, g) in enumerate(sweep.groupby("condition", sort=False)):
        colour = plt.get_cmap("tab10")(k)
        ax.plot(g["fraction_threshold"], g["n_e"], "o-", color=colour, ms=3, lw=1, label=condition)
        if g["n_e_true"].notna().all():
            ax.plot(g["fraction_threshold"], g["n_e_true"], "--", color=colour, lw=0.8)
        d = g[g["is_default"]]
        ax.plot(d["fraction_threshold"], d["n_e"], "s", color=colour, mfc="none", ms=8)
    ax.set_xlabel("pixel-fraction threshold (fraction of a cluster's pixels)")
    ax.set_ylabel("n_e (dimensionless)")
    truth = sweep["n_e_true"].notna().any()
    ax.set_title(
        "threshold sweep: "
        + ("measured (solid), truth (dashed)" if truth else "measured")
        + "; square: default",
        fontsize=8,
    )
    ax.legend(fontsize=6, frameon=False, ncols=2)


def _size_panel(ax, summary: pd.DataFrame, c: pd.Series) -> None:
    by = summary.set_index("condition")
    names = [c["ancestor"], c["mutant"]]
    mean, se = by.loc[names, "mean_um"].to_numpy(float), by.loc[names, "se_um"].to_numpy(float)
    ax.bar([0, 1], mean, yerr=se, capsize=5, color=["0.65", "tab:green"], width=0.6)
    for k in (0, 1):
        ax.text(k, mean[k] + se[k], f"{mean[k]:.0f}", ha="center", va="bottom", fontsize=8)
    ax.set_xticks([0, 1], [f"{n}\n(n = {int(by.at[n, 'n'])})" for n in names], fontsize=7)
    ax.set_ylabel("mean group diameter d (um)\n± standard error")
    factor_key, t_key = SIZE_KEYS[c["figure"]]
    paper_t = reported(t_key)
    ax.set_title(
        f"factor {c['factor']:.1f} (paper {reported(factor_key).value})\n"
        f"t({c['first']} - {c['second']})\n= {c['t_pooled']:.1f}, df {c['df_pooled']:.0f}\n"
        f"(paper {paper_t.value}, df {paper_t.n - 2})",
        fontsize=7.5,
    )


def draw(tables: dict, context: FigureContext) -> plt.Figure:
    """Figure 5 from the tables named in the module docstring."""
    fig = plt.figure(figsize=(14, 9))
    grid = fig.add_gridspec(
        2, 1, height_ratios=[1, 1.25], hspace=0.35, top=0.9, bottom=0.1, left=0.05, right=0.98
    )
    top = grid[0].subgridspec(1, 3, wspace=0.05)
    a_axes = [fig.add_subplot(top[k]) for k in range(3)]
    _examples(a_axes, tables["examples"])
    panel_label(a_axes[0], "a")
    bottom = grid[1].subgridspec(1, 4, width_ratios=[1.8, 1.3, 1, 1], wspace=0.55)
    ax_b = fig.add_subplot(bottom[0])
    _ne_panel(ax_b, tables["counts"], tables["tests"])
    panel_label(ax_b, "b")
    _sweep_panel(fig.add_subplot(bottom[1]), tables["sweep"])
    comparisons = tables["comparisons"].set_index("figure", drop=False)
    for k, (figure, letter) in enumerate((("fig5c", "c"), ("fig5d", "d")), start=2):
        ax = fig.add_subplot(bottom[k])
        if figure in comparisons.index:
            _size_panel(ax, tables["summary"], comparisons.loc[figure])
        else:
            ax.text(0.5, 0.5, "no groups of\nthese strains", ha="center", va="center", transform=ax.transAxes)
        panel_label(ax, letter)
    fig.text(0.01, 0.01, SYMBOLS, fontsize=7)
    context.suptitle(fig, "Figure 5: growing branches entangle readily")
    return fig
