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
