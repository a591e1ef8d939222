"""Finite-volume grid in r on [0, radius]: N equal cells, spherical volumes, Laplacian weights."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np


@dataclass(frozen=True)
class RadialGrid:
    """``n_cells`` equal cells of width radius/n_cells on [0, ``radius``] (length units)."""

    radius: float
    n_cells: int

    def __post_init__(self):
        if not (
            isinstance(self.radius, (int, float)) and math.isfinite(self.radius) and self.radius > 0
        ):
            raise ValueError(f"radius must be a finite number > 0, got {self.radius!r}")
        if (
            isinstance(self.n_cells, bool)
            or not isinstance(self.n_cells, (int, np.integer))
            or not 3 <= self.n_cells <= 10**7
        ):
            raise ValueError(f"n_cells must be an integer in [3, 1e7], got {self.n_cells!r}")

    @property
    def h(self) -> float:
        """Cell width (length units)."""
        return self.radius / self.n_cells

    @cached_property
    def faces(self) -> np.ndarray:
        """The n_cells + 1 cell faces r_{j-1/2}, from 0 to radius."""
        return np.linspace(0.0, self.radius, self.n_cells + 1)

    @cached_property
    def centres(self) -> np.ndarray:
        """Cell centres r_j (length units)."""
        return 0.5 * (self.faces[1:] + self.faces[:-1])

    @cached_property
    def volumes(self) -> np.ndarray:
        """Cell volumes / (4 pi): (r_{j+1/2}^3 - r_{j-1/2}^3) / 3."""
        return np.diff(self.faces**3) / 3.0

    @cached_property
    def laplacian_weights(self) -> tuple[np.ndarray, np.ndarray]:
        """(w_lo, w_hi): A_{j-1/2}/(h V_j) and A_{j+1/2}/(h V_j), zero at r = 0 and at the outer
        radius (regularity and no flux)."""
        area = self.faces**2
        w_lo = area[:-1] / (self.h * self.volumes)
        w_hi = area[1:] / (self.h * self.volumes)
        w_hi[-1] = 0.0
        return np.ascontiguousarray(w_lo), np.ascontiguousarray(w_hi)

    def shell_average(self, inner: float, outer: float) -> np.ndarray:
        """Cell averages of the indicator of the shell inner <= r <= outer (volume fractions in
        [0, 1]; exact for shells narrower than a cell)."""
        if not (0 <= inner <= outer):
            raise ValueError(f"need 0 <= inner <= outer, got inner={inner!r}, outer={outer!r}")
        lo = np.clip(self.faces[:-1], inner, outer)
        hi = np.clip(self.faces[1:], inner, outer)
        return (hi**3 - lo**3) / 3.0 / self.volumes

    def probe(self, r: float) -> tuple[int, int, float]:
        """(cell_a, cell_b, weight_b) interpolating linearly in r between cell centres at ``r``."""
        if not (0 <= r <= self.radius):
            raise ValueError(f"probe radius must be in [0, {self.radius}], got {r!r}")
        x = r / self.h - 0.5
        a = int(min(max(math.floor(x), 0), self.n_cells - 1))
        b = min(a + 1, self.n_cells - 1)
        w = float(min(max(x - a, 0.0), 1.0)) if b != a else 0.0
        return a, b, w
