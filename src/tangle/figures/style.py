"""Shared look of tangle's figures."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams.update({
    "figure.dpi": 100,
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "axes.spines.top": False,
    "axes.spines.right": False,
})


def suptitle(fig, text: str, synthetic: bool = False, simulated: bool = False) -> None:
    """Figure title; says 'synthetic input' or 'simulation' so nobody mistakes it for the paper's data."""
    tag = " (synthetic input, not the paper's data)" if synthetic else (" (simulation)" if simulated else "")
    fig.suptitle(text + tag, fontsize=11)


def panel_label(ax, letter: str) -> None:
    ax.text(-0.12, 1.05, letter, transform=ax.transAxes, fontsize=12, fontweight="bold", va="bottom")


def equal_3d(ax, lo, hi, unit: str, min_half: float = 1.0) -> None:
    """Cube-shaped 3D view around the box [lo, hi] with equal scales and axis labels in ``unit``."""
    import numpy as np

    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    centre, half = 0.5 * (lo + hi), max(0.5 * float(np.max(hi - lo)), min_half)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    for axis in ("x", "y", "z"):
        getattr(ax, f"set_{axis}label")(f"{axis} ({unit})", labelpad=-9)
