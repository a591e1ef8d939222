"""Figure 2 (panels b-f): entangled branches of an SEM stack, their drag and agitation, and their
coordination numbers.

Reads tables only (written by the ``sem_*`` and ``confinement_*`` rules):
- ``coordination``: one row per branch (``branch``, ``cells``, ``z``);
- ``selection``: the branches of panel b (``branch``, ``role`` in target/partner/third, ``mesh``);
- ``meshes``: the folder of branch surface meshes (PLY, um);
- ``quality``: the chain's quality on synthetic stacks with ground truth (one row per stack);
- ``contacts``, ``example`` (panel c), ``msd`` (panel d), ``diffusion`` (panel e): the drag and
  agitation tables, see :mod:`tangle.figures.confinement`;
- optional ``group_sizes`` and ``group_summary`` (panel a), see :mod:`tangle.figures.fig2a`.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import trimesh
from matplotlib.gridspec import GridSpec
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from tangle.figures.confinement import diffusion_bars, drag_cdf, msd_curves
from tangle.figures.context import FigureContext
from tangle.figures.style import equal_3d, panel_label
from tangle.paper import reported

ROLE_COLOURS = {"target": "0.6", "partner": "tab:blue", "third": "tab:orange"}


def _mesh(folder: Path, branch: int) -> trimesh.Trimesh:
    return trimesh.load(folder / f"branch_{int(branch):04d}.ply", process=False)


def render_branches(ax, meshes: list[trimesh.Trimesh], colours, title: str) -> None:
    """Shaded triangle meshes (um) with equal axis scales."""
    lo = np.min([m.vertices.min(0) for m in meshes], axis=0)
    hi = np.max([m.vertices.max(0) for m in meshes], axis=0)
    light = np.array([0.3, 0.4, 0.87])
    for mesh, colour in zip(meshes, colours, strict=True):
        shade = 0.55 + 0.45 * np.abs(mesh.face_normals @ light)
        rgb = np.array(plt.matplotlib.colors.to_rgb(colour))
        coll = Poly3DCollection(mesh.vertices[mesh.faces], facecolors=shade[:, None] * rgb, linewidths=0)
        ax.add_collection3d(coll)
    equal_3d(ax, lo, hi, "um")
    ax.tick_params(labelsize=6, pad=-2)
    ax.set_title(title)


def _branch_views(fig, cells, tables: dict) -> None:
    """Panel b: (i) target and partner, (ii) with the third, (iii) every branch."""
    meshes, selection, coordination = tables["meshes"], tables["selection"], tables["coordination"]
    roles = dict(zip(selection.role, selection.branch, strict=True))
    sel = [roles[r] for r in ("target", "partner", "third") if r in roles]
    views = [(sel[:2], "(i) two entangled branches"), (sel[:3], "(ii) a third branch joins")]
    for k, (branches, title) in enumerate(views):
        ax = fig.add_subplot(cells[k], projection="3d")
        colours = [ROLE_COLOURS[r] for r in ("target", "partner", "third")][: len(branches)]
        render_branches(ax, [_mesh(meshes, b) for b in branches], colours, title)
        if k == 0:
            ax.text2D(-0.05, 1.02, "b", transform=ax.transAxes, fontsize=12, fontweight="bold")
    ax = fig.add_subplot(cells[2], projection="3d")
    palette = [c for k, c in enumerate(plt.get_cmap("tab20").colors) if k not in (14, 15)]  # no greys
    all_b = coordination.branch.to_numpy()
    colours = ["0.6" if b == roles.get("target") else palette[i % len(palette)] for i, b in enumerate(all_b)]
    render_branches(ax, [_mesh(meshes, b) for b in all_b], colours,
                    f"(iii) all {len(all_b)} branches (colour = branch)")


def _coordination_panel(ax, coordination: pd.DataFrame) -> None:
    """Panel f: histogram of coordination numbers, tangle's mean and the paper's."""
    z = coordination.z.to_numpy()
    bins = np.arange(-0.5, max(int(z.max()), 10) + 1.5)
    ax.hist(z, bins=bins, color="tab:blue", edgecolor="white", label=f"tangle, {len(z)} branches")
    mean, sd = float(z.mean()), float(z.std(ddof=1)) if len(z) > 1 else float("nan")
    ax.axvline(mean, color="k", lw=1.5,
               label=f"tangle: mean z = {mean:.1f} ± {sd:.1f} (sd); z ≥ 2: {np.mean(z >= 2):.0%}")
    paper_z = reported("fig2f_mean_z")
    ax.axvline(paper_z.value, color="tab:red", ls="--", lw=1.5,
               label=f"paper: mean z = {paper_z.value} ± {paper_z.uncertainty} (sd, "
                     f"{paper_z.n} branches), z ≥ 2: {reported('fig2f_share_z2').value:.0%}")
    ax.set_xlabel("coordination number z (convex hulls of other branches that a branch penetrates)")
    ax.set_ylabel("branches (count)")
    ax.yaxis.set_major_locator(plt.MaxNLocator(integer=True))
    ax.set_ylim(top=ax.get_ylim()[1] * 1.4)  # headroom: the legend sits above the bars
    ax.legend(loc="upper right", fontsize=8)
    panel_label(ax, "f")


def _quality_text(ax, quality: pd.DataFrame) -> None:
    """How well the chain recovers the ground truth of synthetic stacks (mean, min-max)."""
    ax.axis("off")
    q = quality
    lines = [f"SEM chain vs ground truth on {len(q)}", "synthetic stacks (mean, min-max)", ""]
    for col, name in (("ap50", "cells AP@0.5"), ("adapted_rand_error", "cells adapted Rand err."),
                      ("bond_precision", "bond precision"), ("bond_recall", "bond recall"),
                      ("ari", "branch partition ARI"), ("branches_exact_share", "branches exact"),
                      ("z_within_one_share", "branches with |dz| <= 1")):
        lines.append(f"{name}: {q[col].mean():.2f} ({q[col].min():.2f}-{q[col].max():.2f})")
    exact = int(q.partition_exact.astype(bool).sum())
    lines.append(f"stacks with exact partition: {exact} of {len(q)}")
    ax.text(0.0, 1.0, "\n".join(lines), va="top", family="monospace", fontsize=8, transform=ax.transAxes)


def draw(tables: dict, context: FigureContext) -> plt.Figure:
    """Figure 2: panels (a,) b(i-iii), c, d, e and f, and the chain's quality on synthetic truth.

    ``tables`` holds the tables named in the module docstring; panel a is drawn when
    ``group_sizes`` is among them.
    """
    with_a = "group_sizes" in tables
    fig = plt.figure(figsize=(13, 12.5))
    gs = GridSpec(3, 4 if with_a else 3, figure=fig, height_ratios=[1.1, 1.0, 0.9], hspace=0.38,
                  wspace=0.3, top=0.93, bottom=0.05, left=0.06, right=0.98)
    if with_a:
        from tangle.figures import fig2a

        fig2a.draw_panel(fig.add_subplot(gs[0, 0]), tables["group_sizes"], tables["group_summary"])
    _branch_views(fig, [gs[0, k + with_a] for k in range(3)], tables)
    ax = fig.add_subplot(gs[1, 0])
    drag_cdf(ax, tables["contacts"], tables["example"])
    ax.set_title("c  drag the grey branch away", loc="left", fontsize=9)
    ax = fig.add_subplot(gs[1, 1])
    msd_curves(ax, tables["msd"])
    ax.set_title("d  agitation of the grey branch", loc="left", fontsize=9)
    sub = gs[1, 2:].subgridspec(2, 1, hspace=0.7)
    top, bottom = fig.add_subplot(sub[0]), fig.add_subplot(sub[1])
    diffusion_bars(top, bottom, tables["diffusion"])
    top.set_title("e", loc="left", fontsize=12, fontweight="bold")
    _coordination_panel(fig.add_subplot(gs[2, 0:2]), tables["coordination"])
    _quality_text(fig.add_subplot(gs[2, 2:]), tables["quality"])
    context.suptitle(fig, "Figure 2: entangled branches of an SEM stack resist drag and agitation")
    return fig
