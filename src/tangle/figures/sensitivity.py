"""The sensitivity study (issue 18): readings of the trees' push-and-jiggle protocol, and the SEM
stand-in's coordination numbers, generator knobs, segmentation error and caging.

Reads ``readings`` (one row per reading: L0_units, L0_se, reject_share, reject_se and the
conclusions' ``*_holds``), ``s4`` (reading, kicks_per_cycle, cycle, mean_closest_so_far_units),
``blocks`` (side_um, branches, mean_z, interior_mean_z), ``knobs`` (knobs, mean_z, share_z2,
within_morphology), ``errors`` (replicate, true_mean_z, pred_mean_z) and ``caging``
(d_eff_over_d0 per target). Paper values come from :func:`tangle.paper.reported`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from tangle.figures.context import FigureContext
from tangle.figures.style import panel_label, plt
from tangle.paper import reported

SYMBOLS = ("L0: mean closest centre-of-mass (COM) distance of pairs grown apart, pushed and jiggled "
           "(simulation units; one growth step = 1 unit); uphill: a kick that would grow the overlap "
           "measure (for hard rejection: that collides); error bars: one standard error.  z: "
           "coordination number (other branches' convex hulls a branch enters) on the TRUE partition of "
           "the SYNTHETIC stand-in; D_eff/D0: effective over free diffusion constant.")
CONCLUSIONS = (("grown_closer_holds", "grown closer\nthan agitated"),
               ("control_holds", "control ~\nagitated"), ("kicks_holds", "100 kicks no\nbetter than 25"))


def _bars(ax, r: pd.DataFrame, col: str, se: str, paper: float, xlabel: str) -> None:
    y = np.arange(len(r))
    for yi, (_, row) in zip(y, r.iterrows(), strict=True):
        ax.errorbar(row[col], yi, xerr=row[se], fmt="o", capsize=3,
                    color="tab:green" if row["both_reproduced"] else "0.3")
    ax.axvline(paper, color="tab:red", lw=1.5, label=f"paper {paper:g}")
    ax.grid(axis="x", lw=0.3)
    ax.set_yticks(y, r["reading"])
    ax.invert_yaxis()
    ax.set_xlabel(xlabel)
    ax.legend(frameon=False, loc="lower right")


def _s4(ax, s4: pd.DataFrame) -> None:
    kicks = sorted(s4["kicks_per_cycle"].unique())
    for i, (reading, grp) in enumerate(s4.groupby("reading", sort=False)):
        for k, ls in zip(kicks, ("-", "--"), strict=False):
            g = grp[grp["kicks_per_cycle"] == k]
            ax.plot(g["cycle"], g["mean_closest_so_far_units"], ls=ls, color=f"C{i % 10}",
                    label=reading if k == kicks[0] else None, lw=1.2)
    ax.set_xlabel(f"cycle (solid: {kicks[0]} kicks, dashed: {kicks[-1]})")
    ax.set_ylabel("mean closest-so-far COM distance (units)")
    ax.legend(frameon=False, fontsize=6.5, ncol=2)


def _conclusions(ax, r: pd.DataFrame) -> None:
    grid = np.array([[bool(v) for v in r[c]] for c, _ in CONCLUSIONS]).T.astype(float)
    ax.imshow(grid, cmap="RdYlGn", vmin=0, vmax=1, aspect="auto")
    for (i, j), v in np.ndenumerate(grid):
        ax.text(j, i, "holds" if v else "fails", ha="center", va="center", fontsize=7)
    ax.set_xticks(range(len(CONCLUSIONS)), [label for _, label in CONCLUSIONS], fontsize=7)
    ax.set_yticks(range(len(r)), r["reading"])
    ax.set_title("the paper's conclusions per reading")


def _blocks(ax, blocks: pd.DataFrame) -> None:
    ax.plot(blocks["side_um"], blocks["mean_z"], "o-", label="all branches")
    if "interior_mean_z" in blocks:
        ax.plot(blocks["side_um"], blocks["interior_mean_z"], "s--", label="not cut by the faces")
    ax.axhline(reported("fig2f_mean_z").value, color="tab:red", lw=1.2, label="paper <z>")
    ax.set_xlabel("sub-volume side (um)")
    ax.set_ylabel("mean z")
    ax2 = ax.twinx()
    ax2.plot(blocks["side_um"], blocks["branches"], "k:", label="branches")
    ax2.axhline(reported("fig2f_n_branches").value, color="k", lw=0.8, ls="-.")
    ax2.set_ylabel("branches (dotted; dash-dot: paper's 38)")
    ax.legend(frameon=False, fontsize=7, loc="upper left")
    ax.set_title("z against the block (synthetic, true partition)")


def _knobs(ax, knobs: pd.DataFrame) -> None:
    inside = knobs["within_morphology"].astype(bool)
    for chosen, colour, label in ((inside, "tab:blue", "packing within the published range"),
                                  (~inside, "0.6", "packing outside it")):
        if chosen.any():
            ax.scatter(knobs.loc[chosen, "mean_z"], knobs.loc[chosen, "share_z2"], c=colour, label=label)
    placed = []
    for _, k in knobs.sort_values(["share_z2", "mean_z"]).iterrows():
        x, y = k["mean_z"], k["share_z2"]
        crowd = sum(abs(x - px) < 0.8 and abs(y - py) < 0.004 for px, py in placed)  # labels stacked
        placed.append((x, y))
        ax.annotate(k["knobs"], (x, y), xytext=(4, 3 - 8 * crowd), textcoords="offset points", fontsize=6)
    ax.plot(reported("fig2f_mean_z").value, reported("fig2f_share_z2").value, "r*", ms=12, label="paper")
    ax.set_xlabel("mean z")
    ax.set_ylabel("share with z >= 2")
    ax.legend(frameon=False, fontsize=7, loc="lower right")
    ax.set_title("generator knobs p<packing>_b<cells/branch>")


def _errors(ax, errors: pd.DataFrame) -> None:
    if "pred_mean_z" in errors:
        ax.plot(errors["true_mean_z"], errors["pred_mean_z"], "o")
    lim = [0, 1.1 * np.nanmax(errors[[c for c in ("true_mean_z", "pred_mean_z") if c in errors]].to_numpy())]
    ax.plot(lim, lim, "k:", lw=0.8)
    ax.set_xlabel("mean z, true partition")
    ax.set_ylabel("mean z, recovered partition")
    ax.set_title(f"segmentation error ({len(errors)} quality stacks)")


def _caging(ax, caging: pd.DataFrame) -> None:
    bound = reported("fig2e_caged").rule.bound
    d = caging["d_eff_over_d0"].to_numpy(float)
    if len(d):
        ax.hist(d, bins=np.linspace(0, max(1.0, d.max()), 21), color="0.5")
    ax.axvline(bound, color="tab:red", label=f"caged: D_eff/D0 <= {bound:g}")
    ax.set_xlabel("D_eff/D0 with the two deepest neighbours")
    ax.set_ylabel("targets")
    ax.legend(frameon=False)
    ax.set_title(f"caging over {len(d)} Figure-2-like targets")


def draw(tables: dict, context: FigureContext):
    """The study in eight panels (see the module docstring for the tables)."""
    r = tables["readings"]
    fig, axes = plt.subplots(2, 4, figsize=(19, 8.5))
    a = axes.ravel()
    _bars(a[0], r, "L0_units", "L0_se", reported("fig3_L0").value, "L0 (units)")
    a[0].set_title("L0 per reading (green: L0 and the 64% both reproduced)", fontsize=9)
    _bars(a[1], r, "reject_share", "reject_se", reported("fig3_anneal_reject").value,
          "share of uphill kicks rejected")
    a[1].set_title("uphill rejection share")
    _s4(a[2], tables["s4"])
    a[2].set_title("Figure S4 per reading")
    _conclusions(a[3], r)
    _blocks(a[4], tables["blocks"])
    _knobs(a[5], tables["knobs"])
    _errors(a[6], tables["errors"])
    _caging(a[7], tables["caging"])
    for ax, letter in zip(a, "abcdefgh", strict=True):
        panel_label(ax, letter)
    fig.text(0.01, 0.005, SYMBOLS, fontsize=7.5, va="bottom", wrap=True)
    context.suptitle(fig, "Sensitivity: protocol readings (trees, simulation) and the SEM stand-in "
                          "(panels e-h, synthetic)")
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    return fig
