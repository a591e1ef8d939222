"""Synthetic branches of ellipsoidal cells (snowflake-yeast-like), for tests, accuracy studies
and benchmarks of the rigid-body engine. Lengths in um.

A branch grows from one cell: each new cell buds from the distal pole of a random earlier cell with
fewer than ``max_children`` buds, its long axis turned by ``bud_angle_deg`` (+- 15 degrees) from
the parent's at a uniform azimuth, overlapping the parent by ``neck_fraction`` of a cell length.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class BranchShape:
    """Cell count and cell size (um) of a synthetic branch, and its budding geometry."""

    n_cells: int = 20
    cell_length_um: float = 12.8
    cell_width_um: float = 6.4
    bud_angle_deg: float = 40.0
    neck_fraction: float = 0.1
    max_children: int = 2

    def __post_init__(self) -> None:
        if int(self.n_cells) != self.n_cells or self.n_cells < 1:
            raise ValueError(f"n_cells must be a positive integer, got {self.n_cells!r}")
        if not 0 < self.cell_width_um <= self.cell_length_um:
            raise ValueError("need 0 < cell_width_um <= cell_length_um, got "
                             f"{self.cell_width_um!r}, {self.cell_length_um!r}")
        if not 0 <= self.neck_fraction < 0.5:
            raise ValueError(f"neck_fraction must be in [0, 0.5), got {self.neck_fraction!r}")
        if int(self.max_children) != self.max_children or self.max_children < 1:
            raise ValueError(f"max_children must be an integer >= 1, got {self.max_children!r}")


def _frame(axis: np.ndarray) -> np.ndarray:
    """A rotation matrix whose first column is the unit vector ``axis``."""
    helper = np.array([1.0, 0, 0]) if abs(axis[0]) < 0.9 else np.array([0, 1.0, 0])
    b = np.cross(axis, helper)
    b /= np.linalg.norm(b)
    return np.column_stack([axis, b, np.cross(axis, b)])


def synthetic_branch(shape: BranchShape, rng: np.random.Generator):
    """(centres (n, 3), semi_axes (n, 3), rotations (n, 3, 3)) of one branch, first cell at 0."""
    a = 0.5 * shape.cell_length_um
    b = 0.5 * shape.cell_width_um
    axes = [np.array([1.0, 0.0, 0.0])]
    centres = [np.zeros(3)]
    children = [0]
    while len(centres) < shape.n_cells:
        free = [i for i, c in enumerate(children) if c < shape.max_children]
        p = free[int(rng.integers(len(free)))]
        theta = np.deg2rad(shape.bud_angle_deg + rng.uniform(-15.0, 15.0))
        phi = rng.uniform(0, 2 * np.pi)
        f = _frame(axes[p])
        d = f @ np.array([np.cos(theta), np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi)])
        pole = centres[p] + a * axes[p]
        centres.append(pole + (a - shape.neck_fraction * shape.cell_length_um) * d)
        axes.append(d)
        children[p] += 1
        children.append(0)
    c = np.array(centres)
    rots = np.array([_frame(ax) for ax in axes])
    return c, np.tile([a, b, b], (len(c), 1)), rots


def posed_cells(cells, rot: np.ndarray, t: np.ndarray):
    """The cells (centres, semi_axes, rotations) moved by x -> rot x + t."""
    c, ax, r = cells
    return c @ rot.T + t, ax, np.einsum("ij,njk->nik", rot, r)
