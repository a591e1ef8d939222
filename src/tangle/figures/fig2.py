"""Figure 2 (panels b-f): entangled branches of an SEM stack, their drag and agitation, and their
coordination numbers.

Reads tables only (written by the ``sem_*`` and ``confinement_*`` rules):
- ``coordination``: one row per branch (``branch``, ``cells``, ``z``);
- ``selection``: the branches of panel b (``branch``, ``role`` in target/partner/third, ``mesh``);
- ``meshes``: the folder of branch surface meshes (PLY, um);
- ``quality``: the chain's quality on synthetic stacks with ground truth (one row per stack).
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
from tangle.figures.style import equal_3d, panel_label, suptitle

ROLE_COLOURS = {"target": "0.6", "partner": "tab:blue", "third": "tab:orange"}
PAPER_MEAN_Z, PAPER_SD_Z, PAPER_SHARE_Z2 = 4.2, 2.7, 0.92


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


def draw(
    coordination: pd.DataFrame,
    selection: pd.DataFrame,
    meshes: Path,
    quality: pd.DataFrame,
    confinement: dict[str, pd.DataFrame],
    synthetic: bool,
) -> plt.Figure:
    """Panels b(i-iii), c, d, e and f, plus the chain's measured quality on synthetic ground truth.

    ``confinement`` holds the drag and agitation tables: ``contacts`` and ``example`` (panel c),
    ``msd`` (panel d) and ``diffusion`` (panel e), see :mod:`tangle.figures.confinement`.
    """
    fig = plt.figure(figsize=(13, 13))
    gs = GridSpec(3, 3, figure=fig, height_ratios=[1.15, 1.0, 1.0], hspace=0.35, wspace=0.28)
    roles = dict(zip(selection.role, selection.branch, strict=True))
    sel = [roles[r] for r in ("target", "partner", "third") if r in roles]
    views = [(sel[:2], "(i) two entangled branches"), (sel[:3], "(ii) a third branch joins")]
    for k, (branches, title) in enumerate(views):
        ax = fig.add_subplot(gs[0, k], projection="3d")
        colours = [ROLE_COLOURS[r] for r in ("target", "partner", "third")][: len(branches)]
        render_branches(ax, [_mesh(meshes, b) for b in branches], colours, title)
        if k == 0:
            ax.text2D(-0.05, 1.02, "b", transform=ax.transAxes, fontsize=12, fontweight="bold")
    ax = fig.add_subplot(gs[0, 2], projection="3d")
    palette = [c for k, c in enumerate(plt.get_cmap("tab20").colors) if k not in (14, 15)]  # no greys
    all_b = coordination.branch.to_numpy()
    colours = ["0.6" if b == roles.get("target") else palette[i % len(palette)] for i, b in enumerate(all_b)]
    render_branches(
        ax,
        [_mesh(meshes, b) for b in all_b],
        colours,
        f"(iii) all {len(all_b)} branches (colour = branch)",
    )

    ax = fig.add_subplot(gs[1, 0])
    drag_cdf(ax, confinement["contacts"], confinement["example"])
    ax.set_title("drag the grey branch away from its neighbours")
    panel_label(ax, "c")
    ax = fig.add_subplot(gs[1, 1])
    msd_curves(ax, confinement["msd"])
    ax.set_title("agitation of the grey branch")
    panel_label(ax, "d")
    sub = gs[1, 2].subgridspec(2, 1, hspace=0.6)
    top, bottom = fig.add_subplot(sub[0]), fig.add_subplot(sub[1])
    diffusion_bars(top, bottom, confinement["diffusion"])
    panel_label(top, "e")

    ax = fig.add_subplot(gs[2, 0:2])
    z = coordination.z.to_numpy()
    bins = np.arange(-0.5, max(int(z.max()), 10) + 1.5)
    ax.hist(z, bins=bins, color="tab:blue", edgecolor="white", label=f"tangle, {len(z)} branches")
    mean, sd = float(z.mean()), float(z.std(ddof=1)) if len(z) > 1 else float("nan")
    ax.axvline(
        mean,
        color="k",
        lw=1.5,
        label=f"mean z = {mean:.1f} ± {sd:.1f} (sd); z ≥ 2: {np.mean(z >= 2):.0%}",
    )
    ax.axvline(
        PAPER_MEAN_Z,
        color="tab:red",
        ls="--",
        lw=1.5,
        label=f"paper: mean z = {PAPER_MEAN_Z} ± {PAPER_SD_Z}, z ≥ 2: {PAPER_SHARE_Z2:.0%}",
    )
    ax.set_xlabel("coordination number z (other branches' convex hulls penetrated)")
    ax.set_ylabel("branches")
    ax.yaxis.set_major_locator(plt.MaxNLocator(integer=True))
    ax.legend(loc="upper right")
    panel_label(ax, "f")

    ax = fig.add_subplot(gs[2, 2])
    ax.axis("off")
    q = quality
    lines = [f"chain vs ground truth, {len(q)} synthetic stacks", "(mean, min-max)", ""]
    for col, name in (
        ("ap50", "cells AP@0.5"),
        ("adapted_rand_error", "cells adapted Rand err."),
        ("bond_precision", "bond precision"),
        ("bond_recall", "bond recall"),
        ("ari", "branch partition ARI"),
        ("branches_exact_share", "branches exact"),
        ("z_within_one_share", "branches with |dz| <= 1"),
    ):
        lines.append(f"{name}: {q[col].mean():.2f} ({q[col].min():.2f}-{q[col].max():.2f})")
    exact = int(q.partition_exact.astype(bool).sum())
    lines.append(f"stacks with exact partition: {exact} of {len(q)}")
    ax.text(0.0, 1.0, "\n".join(lines), va="top", family="monospace", fontsize=8, transform=ax.transAxes)
    suptitle(
        fig,
        "Figure 2: entangled branches of an SEM stack resist drag and agitation",
        synthetic=synthetic,
    )
    return fig
