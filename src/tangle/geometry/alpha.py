"""Alpha shapes of point sets (the union of Delaunay tetrahedra with circumradius <= alpha).

``alpha`` is a radius in the points' length unit, as in MATLAB's ``alphaShape`` (which the paper
used): alpha -> infinity gives the convex hull, small alpha carves crevices. An alpha shape of a
branch's surface points with alpha near a cell radius fills the necks between cells, so its volume
exceeds the union of cells; :func:`alpha_shape_body` makes it a :class:`Body` so a scene can choose
either representation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import Delaunay, QhullError

from tangle.geometry.bodies import Body
from tangle.geometry.solid import solid_from_mask_function


def _circumradii(pts: np.ndarray, tets: np.ndarray) -> np.ndarray:
    p = pts[tets]
    a = p[:, 1] - p[:, 0]
    b = p[:, 2] - p[:, 0]
    c = p[:, 3] - p[:, 0]
    num = (np.sum(a * a, 1)[:, None] * np.cross(b, c) + np.sum(b * b, 1)[:, None] * np.cross(c, a)
           + np.sum(c * c, 1)[:, None] * np.cross(a, b))
    den = 2.0 * np.einsum("ij,ij->i", a, np.cross(b, c))
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.linalg.norm(num, axis=1) / np.abs(den)
    return np.where(np.isfinite(r), r, np.inf)


@dataclass(frozen=True, eq=False)  # holds arrays: identity comparison
class AlphaShape:
    """Kept Delaunay tetrahedra of ``points`` for radius ``alpha`` (length units)."""

    points: np.ndarray
    alpha: float
    delaunay: Delaunay
    kept: np.ndarray

    @property
    def volume(self) -> float:
        p = self.points[self.delaunay.simplices[self.kept]]
        return float(np.abs(np.linalg.det(p[:, 1:] - p[:, :1])).sum() / 6.0)

    def contains(self, query) -> np.ndarray:
        """Boolean per query point: inside a kept tetrahedron."""
        q = np.asarray(query, dtype=np.float64).reshape(-1, 3)
        s = self.delaunay.find_simplex(q)
        out = s >= 0
        out[out] = self.kept[s[out]]
        return out


def alpha_shape(points, alpha: float) -> AlphaShape:
    """The alpha shape of ``points`` ((n, 3), not all coplanar) for radius ``alpha`` > 0."""
    p = np.ascontiguousarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 4:
        raise ValueError(f"points must have shape (n, 3) with n >= 4, got {p.shape}")
    if not np.isfinite(alpha) or alpha <= 0:
        raise ValueError(f"alpha must be a positive length, got {alpha!r}")
    try:
        d = Delaunay(p)
    except QhullError as err:
        raise ValueError("points are coplanar or degenerate: an alpha shape has no volume") from err
    kept = _circumradii(p, d.simplices) <= alpha
    return AlphaShape(p, float(alpha), d, kept)


def alpha_shape_body(points, alpha: float, spacing, supersample: int = 2,
                     name: str = "alpha shape") -> Body:
    """A :class:`Body` whose solid is the alpha shape of ``points``, voxelised at ``spacing``
    with ``supersample^3`` inside tests per voxel."""
    shape = alpha_shape(points, alpha)
    if not shape.kept.any():
        raise ValueError(f"alpha={alpha!r} keeps no tetrahedron; choose a larger alpha")
    p = shape.points
    solid = solid_from_mask_function(shape.contains, p.min(axis=0), p.max(axis=0), spacing,
                                     supersample)
    return Body(solid, p, name)
